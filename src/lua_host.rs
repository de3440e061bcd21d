//! The Lua side of axiom calls: the [`Host`] that calls `Poss`, `initially` and effect
//! axioms, and the situation tables handed to them.
//!
//! In: node ids and terms from the search and the fluent store. Out: the axioms' answers as
//! native values, checked (SPEC §15 rule 21), and their errors prefixed with the call they
//! came from (COMPATIBILITY item 14). Situation tables come from a small pool
//! (`situations.rs`): a table is moved to the node of each call by popping and pushing
//! entries, and stays unchanged while the call it was handed to runs (rule 22), so nested
//! calls take another one; the arguments' Lua strings are made once and kept (`strings.rs`).
//! Invariant:
//! the number of live mlua handles held here is a small constant plus the pool, whatever the
//! search does; every axiom call marks itself in [`Shared`] (so `Do` inside it is refused).
//!
//! An axiom call pushes its function, arguments and situation table on the Lua stack itself
//! and calls the function with `lua_pcall` (the one `unsafe` block here, see
//! `LuaHost::call`): through mlua's `Function::call` each of them took a handle made and
//! dropped per call, and a list of them, about 5 % of the instructions of a search whose
//! work is small `Poss` calls (queens(8), the paper's `Do`; `benches/instructions.sh`); a
//! Lua helper around the call (`pcall(f, ...)`: a vararg frame and a `pcall` per call) is
//! gone too.

use std::cell::{Cell, RefCell};
use std::os::raw::c_int;
use std::rc::Rc;

use mlua::{ffi, Function, Lua, RegistryKey, Table, Value, WeakLua};

use crate::ast::{ActionId, FluentId};
use crate::domain::{AxiomId, Initially};
use crate::error::{Error, Result};
use crate::lower::describe;
use crate::protected::string_at;
use crate::raw_lua;
use crate::situation::NodeId;
use crate::term::{Interner, Term, Tuple};
use crate::world::{EffectValue, Host, World};

mod situations;
mod strings;

use situations::SitTable;
pub use strings::BaseStrings;

/// An mlua error as ours: running out of memory and Lua's stack limit say so; anything else
/// is the host's failure.
pub fn host_error(e: mlua::Error) -> Error {
    match e {
        mlua::Error::MemoryError(_) => Error::OutOfMemory,
        // `lua_checkstack` failed (ours or mlua's): the stack could not grow. Lua's stack
        // limit (1 000 000 slots; 65 500 on LuaJIT) is far past what our nesting reaches (the
        // C-call limit, a "C stack overflow", comes first), so the stack's memory could not
        // be allocated (README.md, Decisions).
        mlua::Error::StackError => Error::OutOfMemory,
        // LUA_ERRERR: the error handler of one of mlua's calls (its traceback) failed. It
        // cannot allocate the traceback when memory has run out (found on LuaJIT); the
        // other cause, a stack overflow while handling a stack overflow, is past the C-call
        // limit that raises "C stack overflow" first.
        mlua::Error::RuntimeError(m) if m == "error in error handling" => Error::OutOfMemory,
        // Lua's "C stack overflow" / "stack overflow", met where the nesting hit the limit.
        mlua::Error::RuntimeError(m)
            if m.lines()
                .next()
                .is_some_and(|l| l.contains("stack overflow")) =>
        {
            Error::StackOverflow
        }
        e => Error::Host(e.to_string()),
    }
}

/// One search, host and world, while it runs (for `holds`/`has_fval` inside its axioms).
#[derive(Clone)]
pub struct Active {
    pub world: Rc<World>,
    pub host: Rc<LuaHost>,
}

/// State shared by every call in one Lua state: how many axioms run now, the envs of the
/// calls whose axioms run, and the searches running.
#[derive(Default)]
pub struct Shared {
    pub axiom_depth: Cell<u32>,
    /// Per running axiom, the env its helpers default to (`None`: the global table).
    /// Shared, so that a call pushes a reference count, not a Lua reference.
    pub axiom_envs: RefCell<Vec<Option<Rc<Table>>>>,
    pub active: RefCell<Vec<Active>>,
    /// Lowerings kept for the next calls with the same program and env.
    pub lowerings: crate::lowering_cache::LoweringCache,
    helpers: std::cell::OnceCell<Rc<Helpers>>,
}

/// The Lua helpers through which axioms are called (`api.lua`), fetched once.
pub struct Helpers {
    pub message_of: Function,
    /// `first_possible`, kept in the registry: a batch pushes it with one raw read of the
    /// registry, cheaper than moving a handle's value over from mlua's reference thread.
    pub first_possible_key: RegistryKey,
    pub unchanged: Function,
    pub snapshot: Function,
    pub ours_prefix: Function,
}

impl Shared {
    /// The helpers, fetched from the registry on first use.
    pub fn helpers(&self, lua: &Lua) -> Result<Rc<Helpers>> {
        if let Some(helpers) = self.helpers.get() {
            return Ok(helpers.clone());
        }
        let table: Table = lua
            .named_registry_value("golog.helpers")
            .map_err(host_error)?;
        let get = |name: &str| -> Result<Function> { table.raw_get(name).map_err(host_error) };
        let first_possible_key = lua
            .create_registry_value(get("first_possible")?)
            .map_err(host_error)?;
        let helpers = Rc::new(Helpers {
            message_of: get("message_of")?,
            first_possible_key,
            unchanged: get("unchanged")?,
            snapshot: get("snapshot")?,
            ours_prefix: get("ours_prefix")?,
        });
        Ok(self.helpers.get_or_init(|| helpers).clone())
    }

    /// The search and node a situation table handed to a running axiom stands for, when that
    /// search resolves names in `env`: a `holds`/`has_fval` on that table in its call's env
    /// answers in the search's own world (the call's snapshot of the domain, SPEC §15 rule
    /// 28); with another env it reads the table and the declarations afresh, as the reference
    /// does.
    pub fn recognized_in(&self, table: &Table, env: &Table) -> Option<(Active, NodeId)> {
        let active = self.active.borrow();
        for entry in active.iter().rev() {
            if let Some(node) = entry.host.node_of(table) {
                return (entry.host.env() == env).then(|| (entry.clone(), node));
            }
        }
        None
    }
}

/// Marks a search as running until dropped.
pub struct Running {
    shared: Rc<Shared>,
}

impl Running {
    pub fn start(shared: &Rc<Shared>, active: Active) -> Running {
        shared.active.borrow_mut().push(active);
        Running {
            shared: shared.clone(),
        }
    }
}

impl Drop for Running {
    fn drop(&mut self) {
        self.shared.active.borrow_mut().pop();
    }
}

/// The values the list of [`Host::first_possible`] has room for: the axiom table, the mark
/// and the most witnesses it is asked about at once, with the most arguments.
const BATCH_ROOM: usize = 2 + crate::world::BATCH * crate::world::BATCH_ARITY;

/// `lua_rawseti` at an index that fits a C int (a batch list's), called directly on Lua 5.1
/// and LuaJIT, whose C API takes an int there: mlua-sys's wrapper converts a `lua_Integer`
/// with a check first (21 M of the 5.8 G instructions of `queens_scan/first/20` on LuaJIT).
///
/// # Safety
/// As `lua_rawseti`.
#[inline(always)]
unsafe fn raw_seti(state: *mut ffi::lua_State, idx: c_int, n: c_int) {
    #[cfg(feature = "lua54")]
    ffi::lua_rawseti(state, idx, ffi::lua_Integer::from(n));
    #[cfg(not(feature = "lua54"))]
    ffi::lua_rawseti_(state, idx, n);
}

/// Whether the error value on top of the stack is a string that starts with a position in
/// api.lua (its chunk is named `=golog`): `golog:` and a digit, the prefix `error` adds at a
/// level that names a frame of api.lua's (`first_possible`'s loop, when `Poss` raised at level
/// 2). Reads the string without converting anything.
///
/// # Safety
/// `state` is a valid Lua state with a value on top.
unsafe fn positioned_in_api(state: *mut ffi::lua_State) -> bool {
    ffi::lua_type(state, -1) == ffi::LUA_TSTRING
        && crate::raw_lua::string_bytes(state, -1)
            .strip_prefix(b"golog:")
            .is_some_and(|rest| rest.first().is_some_and(u8::is_ascii_digit))
}

pub struct LuaHost {
    lua: WeakLua,
    axioms: Table,
    /// api.lua's helpers this host calls: `message_of` and `first_possible`.
    helpers: Rc<Helpers>,
    /// The list [`Host::first_possible`] hands its witnesses' arguments over in, made on
    /// first use with room for [`BATCH_ROOM`] values (so that filling it allocates nothing).
    batch_list: RefCell<Option<Table>>,
    env: Rc<Table>,
    /// A search's host (`Do`, `solutions`): its env is the default of helpers called by its
    /// axioms, and its situation tables are recognized. A helper's host (`holds`,
    /// `has_fval`) passes neither on (COMPATIBILITY item 18; its domain is partial).
    search: bool,
    shared: Rc<Shared>,
    sits: RefCell<Vec<SitTable>>,
    /// The Lua strings made so far for interned strings, by `StrId`, but for the ids `base`
    /// holds.
    strings: RefCell<Vec<Option<mlua::LuaString>>>,
    /// The Lua strings of the ids its lowering interned, shared by every call that reuses it.
    base: Option<BaseStrings>,
    /// By fluent (the first [`MAX_KEPT`]): the value an effect axiom returned, when it is
    /// still the `prev` list it was given, with only that list's tuples (`raw_lua::Ours`).
    /// The fluent store hands it back as the next `prev` of that fluent when nothing came
    /// between (`Host::effect`'s `prev_kept`), so a long chain of effects on a large value
    /// (elevator(F)'s turnoffs) does not build each `prev` anew.
    kept: RefCell<Vec<Option<KeptValue>>>,
    /// The addresses of the last `prev` read back, emptied, for the next value's
    /// (`raw_lua::Room`).
    spare_addresses: Cell<Vec<usize>>,
}

/// A fluent value the host holds as the Lua list an effect axiom returned.
struct KeptValue {
    list: Table,
    ours: raw_lua::Ours,
    /// The snapshot its read was checked with ([`FAST_READ`]): the next one is made in it.
    snapshot: Option<Table>,
}

/// What an axiom call is to give back: whether its result is truthy (`Poss`), or the result.
#[derive(Clone, Copy)]
enum Want {
    Truth,
    Value,
}

/// One axiom call: the axiom, its term arguments, then `prev` (effect axioms) and the node
/// whose situation table comes last (when the axiom can see it).
struct Call<'a> {
    axiom: AxiomId,
    args: &'a [Term],
    prev: Option<&'a Value>,
    node: Option<NodeId>,
    want: Want,
}

/// An axiom call's answer, as [`Want`] asked.
enum Got {
    Truth(bool),
    Value(Value),
}

impl Got {
    fn into_value(self) -> Value {
        match self {
            Got::Truth(b) => Value::Boolean(b),
            Got::Value(v) => v,
        }
    }
}

/// Releases a pinned situation table and the axiom mark when a call ends.
struct CallGuard<'a> {
    host: &'a LuaHost,
    sit: Option<usize>,
}

impl Drop for CallGuard<'_> {
    fn drop(&mut self) {
        let shared = &self.host.shared;
        shared
            .axiom_depth
            .set(shared.axiom_depth.get().saturating_sub(1));
        shared.axiom_envs.borrow_mut().pop();
        if let Some(i) = self.sit {
            if let Some(sit) = self.host.sits.borrow_mut().get_mut(i) {
                sit.pinned = sit.pinned.saturating_sub(1);
            }
        }
    }
}

impl LuaHost {
    pub fn new(
        lua: &Lua,
        axioms: Table,
        env: Table,
        search: bool,
        shared: Rc<Shared>,
        base: Option<BaseStrings>,
    ) -> Result<LuaHost> {
        let helpers = shared.helpers(lua)?;
        Ok(LuaHost {
            lua: lua.weak(),
            axioms,
            helpers,
            batch_list: RefCell::new(None),
            env: Rc::new(env),
            search,
            shared,
            sits: RefCell::new(Vec::new()),
            strings: RefCell::new(Vec::new()),
            base,
            kept: RefCell::new(Vec::new()),
            spare_addresses: Cell::new(Vec::new()),
        })
    }

    pub fn env(&self) -> &Table {
        &self.env
    }

    fn lua(&self) -> Result<Lua> {
        self.lua
            .try_upgrade()
            .ok_or_else(|| Error::Host("the Lua state is gone".into()))
    }

    /// Marks an axiom call as running until the guard drops: the axiom depth, the env its
    /// helpers default to, and the situation table of `node` (pinned), whose index in the
    /// pool it returns.
    fn begin_call(&self, lua: &Lua, world: &World, node: Option<NodeId>) -> Result<CallGuard<'_>> {
        let sit = match node {
            Some(node) => Some(self.pin_situation(lua, world, node)?),
            None => None,
        };
        self.shared
            .axiom_depth
            .set(self.shared.axiom_depth.get() + 1);
        {
            let mut envs = self.shared.axiom_envs.borrow_mut();
            let env = if self.search {
                Some(self.env.clone())
            } else {
                envs.last().cloned().flatten()
            };
            envs.push(env);
        }
        Ok(CallGuard { host: self, sit })
    }

    /// Calls axiom `axiom` with the terms `args`, then `prev` (if any), then the situation
    /// of `node` (if any, pinned for the call), with `lua_pcall`, pushing them on the stack
    /// directly (no handle is made for the function, the situation or the arguments, and for
    /// `Want::Truth` none for the result). An error value that is not a string becomes its
    /// message through the `message_of` helper (`tostring`, which may run `__tostring`).
    /// Errors come back prefixed with `origin`.
    fn call(&self, world: &World, call: Call<'_>, origin: impl Fn() -> String) -> Result<Got> {
        let Call {
            axiom,
            args,
            prev,
            node,
            want,
        } = call;
        let lua = self.lua()?;
        let uncached = self.strings_of(&lua, world, args)?;
        let guard = self.begin_call(&lua, world, node)?;
        let outcome = lua.exec_raw_lua(|raw| {
            // SAFETY: every push below is of a value that exists (a handle's value, moved
            // from mlua's reference thread, or a number, boolean or nil), none allocates, and
            // room for all of them is made first (lua_checkstack fails without raising), so
            // nothing raises before lua_pcall, which catches everything after. The borrows
            // of the caches end before Lua runs (an axiom may call back into this host). The
            // stack is restored to `top` on every path.
            unsafe {
                let state = raw.state();
                let top = ffi::lua_gettop(state);
                let n_args =
                    args.len() + usize::from(prev.is_some()) + usize::from(guard.sit.is_some());
                if ffi::lua_checkstack(state, (n_args + 3) as c_int) == 0 {
                    return Err(mlua::Error::StackError);
                }
                let pushed = (|| -> mlua::Result<()> {
                    self.push_axiom(raw, axiom)?;
                    let mut uncached = uncached.iter();
                    for term in args {
                        self.push_term(raw, *term, &mut uncached)?;
                    }
                    if let Some(prev) = prev {
                        raw.push_value(prev)?;
                    }
                    if let Some(i) = guard.sit {
                        self.push_situation(raw, i)?;
                    }
                    Ok(())
                })();
                if let Err(e) = pushed {
                    ffi::lua_settop(state, top);
                    return Err(e);
                }
                let status = ffi::lua_pcall(state, n_args as c_int, 1, 0);
                let outcome = if status != ffi::LUA_OK {
                    Err(self.error_message(raw))
                } else if matches!(want, Want::Truth) {
                    Ok(Got::Truth(ffi::lua_toboolean(state, -1) != 0))
                } else {
                    match raw.pop::<Value>() {
                        Ok(value) => Ok(Got::Value(value)),
                        Err(e) => {
                            ffi::lua_settop(state, top);
                            return Err(e);
                        }
                    }
                };
                ffi::lua_settop(state, top);
                Ok(outcome)
            }
        });
        drop(guard);
        match outcome.map_err(host_error)? {
            Ok(got) => Ok(got),
            Err(message) => Err(Error::Axiom {
                origin: origin(),
                message,
            }),
        }
    }

    /// The error value on top of the stack as `tostring` gives it (a string as it is),
    /// replacing it there; the stack has a free slot.
    ///
    /// # Safety
    /// Called inside `exec_raw_lua`, right after a failed `lua_pcall`.
    unsafe fn error_message(&self, raw: &mlua::state::RawLua) -> String {
        let state = raw.state();
        if ffi::lua_type(state, -1) != ffi::LUA_TSTRING
            && raw.push(&self.helpers.message_of).is_ok()
        {
            // lua_insert, not lua_rotate: on Lua 5.1 and LuaJIT mlua-sys makes lua_rotate of
            // a luaL_checkstack, which can raise (when the stack cannot grow) outside any
            // pcall.
            ffi::lua_insert(state, -2);
            ffi::lua_pcall(state, 1, 1, 0);
        }
        string_at(state, -1)
    }

    /// Pushes `term`, a string one from the caches or else the next of `uncached` (the
    /// strings [`LuaHost::strings_of`] made). Inline, so that an argument that is not a
    /// string (a batch hands over some ten per call) costs the push alone.
    ///
    /// # Safety
    /// Called inside `exec_raw_lua` with a free stack slot; pushes an existing value or a
    /// number, boolean or nil, which allocates nothing.
    #[inline(always)]
    unsafe fn push_term(
        &self,
        raw: &mlua::state::RawLua,
        term: Term,
        uncached: &mut std::slice::Iter<'_, mlua::LuaString>,
    ) -> mlua::Result<()> {
        let state = raw.state();
        match term {
            Term::Bool(b) => ffi::lua_pushboolean(state, c_int::from(b)),
            Term::Int(i) => ffi::lua_pushinteger(state, i),
            Term::Num(x) => ffi::lua_pushnumber(state, x),
            Term::Str(id) => return self.push_string(raw, id, uncached),
        }
        Ok(())
    }

    /// [`LuaHost::push_term`] of a string.
    ///
    /// # Safety
    /// As [`LuaHost::push_term`].
    #[inline(never)]
    unsafe fn push_string(
        &self,
        raw: &mlua::state::RawLua,
        id: crate::term::StrId,
        uncached: &mut std::slice::Iter<'_, mlua::LuaString>,
    ) -> mlua::Result<()> {
        let index = id.0 as usize;
        match self.cache_of(index).borrow().get(index) {
            Some(Some(s)) => raw.push(s),
            _ => match uncached.next() {
                Some(s) => raw.push(s),
                None => {
                    ffi::lua_pushnil(raw.state()); // cannot happen
                    Ok(())
                }
            },
        }
    }

    /// Makes the list [`Host::first_possible`] fills, on its first use, with the axiom table
    /// at 1 (where api.lua's `first_possible` reads `Poss`). At 1, within the list part it was
    /// made with: a key outside it (0 was tried) goes to the hash part, whose first key makes
    /// Lua 5.1 and 5.4 resize the table to the integer keys it holds, none yet, so the list
    /// part was dropped and each argument written later made a new key, allocating outside
    /// a protected call (found by `tests/differential_memory.rs`).
    fn make_batch_list(&self, lua: &Lua) -> Result<()> {
        if self.batch_list.borrow().is_none() {
            let list = lua
                .create_table_with_capacity(BATCH_ROOM, 0)
                .map_err(host_error)?;
            list.raw_set(1, &self.axioms).map_err(host_error)?;
            *self.batch_list.borrow_mut() = Some(list);
        }
        Ok(())
    }

    /// Pushes the list [`LuaHost::make_batch_list`] made (nil before).
    ///
    /// # Safety
    /// Called inside `exec_raw_lua` with a free stack slot; pushes an existing value.
    unsafe fn push_batch_list(&self, raw: &mlua::state::RawLua) -> mlua::Result<()> {
        match self.batch_list.borrow().as_ref() {
            Some(list) => raw.push(list),
            None => {
                ffi::lua_pushnil(raw.state());
                Ok(())
            }
        }
    }

    /// Pushes axiom `axiom`, read raw from the axiom table (a raw read costs less than
    /// fetching and keeping a handle for it).
    ///
    /// # Safety
    /// Called inside `exec_raw_lua` with two free stack slots; pushes an existing value.
    unsafe fn push_axiom(&self, raw: &mlua::state::RawLua, axiom: AxiomId) -> mlua::Result<()> {
        let state = raw.state();
        raw.push(&self.axioms)?;
        ffi::lua_rawgeti(state, -1, ffi::lua_Integer::from(axiom));
        ffi::lua_remove(state, -2);
        Ok(())
    }

    /// Pushes the pooled situation table at `index` (nil if there is none).
    ///
    /// # Safety
    /// Called inside `exec_raw_lua` with a free stack slot; pushes an existing value.
    unsafe fn push_situation(&self, raw: &mlua::state::RawLua, index: usize) -> mlua::Result<()> {
        match self.sits.borrow().get(index) {
            Some(sit) => raw.push(&sit.table),
            None => {
                ffi::lua_pushnil(raw.state());
                Ok(())
            }
        }
    }

    /// How a `Poss` call is named in its errors: `place.Poss(3,5)`.
    fn poss_origin(world: &World, action: ActionId, args: &[Term]) -> String {
        let name = world.domain.actions[action as usize].name;
        format!(
            "{}.Poss({})",
            Self::name(world, name),
            Self::show_args(world, args)
        )
    }

    fn show_args(world: &World, args: &[Term]) -> String {
        let interner = world.interner.borrow();
        args.iter()
            .map(|t| interner.show(*t))
            .collect::<Vec<_>>()
            .join(",")
    }

    fn name(world: &World, id: crate::term::StrId) -> String {
        world.interner.borrow().text(id)
    }
}

impl Host for LuaHost {
    fn possible(
        &self,
        world: &World,
        action: ActionId,
        args: &[Term],
        node: NodeId,
    ) -> Result<bool> {
        let decl = &world.domain.actions[action as usize];
        let origin = || Self::poss_origin(world, action, args);
        // A Poss declared without a parameter for s cannot see it: no table is moved.
        let sees_s = world.domain.sees(decl.poss, args.len() + 1);
        let node = sees_s.then_some(node);
        let call = Call {
            axiom: decl.poss,
            args,
            prev: None,
            node,
            want: Want::Truth,
        };
        match self.call(world, call, origin)? {
            Got::Truth(possible) => Ok(possible),
            Got::Value(value) => Ok(!matches!(value, Value::Nil | Value::Boolean(false))),
        }
    }

    /// The witnesses' `Poss` calls in one `lua_pcall` of the `first_possible` helper of
    /// api.lua, which calls `Poss` for each in turn from Lua: the calls `possible` would make,
    /// with the same arguments, situation table and axiom mark, without a call from Rust into
    /// Lua (the C API's entry into the VM) per witness. The helper calls `Poss` directly (so
    /// that LuaJIT compiles the return), so an error raised at level 2 names the helper's
    /// line, where the reference (which calls `Poss` through `pcall`) and `possible` name
    /// none. An error that starts with a position in api.lua is not passed on: that witness
    /// and those after it are tried again one `possible` each, whose error is then the
    /// one (SPEC §12 lets a backend call an axiom again). Any other error is passed on as is.
    fn first_possible(
        &self,
        world: &World,
        action: ActionId,
        (args, arity, count): (&[Term], usize, usize),
        node: NodeId,
    ) -> Result<Option<usize>> {
        if arity > crate::world::BATCH_ARITY || 2 + args.len() > BATCH_ROOM {
            return crate::world::each_possible(self, world, action, (args, arity, count), node);
        }
        let decl = &world.domain.actions[action as usize];
        let sees_s = world.domain.sees(decl.poss, arity + 1);
        let lua = self.lua()?;
        let uncached = self.strings_of(&lua, world, args)?;
        self.make_batch_list(&lua)?;
        let guard = self.begin_call(&lua, world, sees_s.then_some(node))?;
        let outcome = lua.exec_raw_lua(|raw| {
            // SAFETY: as in `call`: every push is of an existing value, a number, a boolean
            // or nil, with room made first, so nothing raises before lua_pcall (the helper is
            // read raw from the registry: no allocation, no metamethod). The list was made
            // with room for BATCH_ROOM values in its array part (and holds no key outside
            // it), so lua_rawseti at 2..=2 + args.len() only stores (no allocation, no
            // metamethod: raw). The borrows of the caches end before Lua runs. The stack is
            // restored to `top` on every path.
            unsafe {
                let state = raw.state();
                let top = ffi::lua_gettop(state);
                if ffi::lua_checkstack(state, 8) == 0 {
                    return Err(mlua::Error::StackError);
                }
                let pushed = (|| -> mlua::Result<()> {
                    let helper = self.helpers.first_possible_key.id();
                    ffi::lua_rawgeti(state, ffi::LUA_REGISTRYINDEX, helper.into());
                    ffi::lua_pushinteger(state, ffi::lua_Integer::from(decl.poss));
                    self.push_batch_list(raw)?;
                    // The mark: 0 until the helper's loop starts.
                    ffi::lua_pushinteger(state, 0);
                    raw_seti(state, -2, 2);
                    let mut uncached = uncached.iter();
                    for (k, term) in args.iter().enumerate() {
                        self.push_term(raw, *term, &mut uncached)?;
                        raw_seti(state, -2, (k + 3) as c_int);
                    }
                    ffi::lua_pushinteger(state, count as ffi::lua_Integer);
                    ffi::lua_pushinteger(state, arity as ffi::lua_Integer);
                    match guard.sit {
                        Some(i) => self.push_situation(raw, i)?,
                        None => ffi::lua_pushnil(state),
                    }
                    Ok(())
                })();
                if let Err(e) = pushed {
                    ffi::lua_settop(state, top);
                    return Err(e);
                }
                let status = ffi::lua_pcall(state, 5, 1, 0);
                let outcome = if status != ffi::LUA_OK {
                    let message = if positioned_in_api(state) {
                        None
                    } else {
                        Some(self.error_message(raw))
                    };
                    // Which witness raised: the helper's mark in the list (0 when its loop
                    // had not started).
                    let which = match self.push_batch_list(raw) {
                        Ok(()) => {
                            ffi::lua_rawgeti(state, -1, 2);
                            ffi::lua_tointeger(state, -1)
                        }
                        Err(_) => 0,
                    };
                    Err((which, message))
                } else {
                    Ok(ffi::lua_tointeger(state, -1))
                };
                ffi::lua_settop(state, top);
                Ok(outcome)
            }
        });
        drop(guard);
        match outcome.map_err(host_error)? {
            Ok(found) => Ok(usize::try_from(found)
                .ok()
                .filter(|&i| (1..=count).contains(&i))
                .map(|i| i - 1)),
            Err((which, message)) => {
                let i = usize::try_from(which).unwrap_or(0).clamp(1, count.max(1)) - 1;
                match message {
                    Some(message) => Err(Error::Axiom {
                        origin: Self::poss_origin(world, action, &args[i * arity..][..arity]),
                        message,
                    }),
                    // The witnesses before it did not hold.
                    None => {
                        let rest = (&args[i * arity..], arity, count - i);
                        let found = crate::world::each_possible(self, world, action, rest, node)?;
                        Ok(found.map(|k| i + k))
                    }
                }
            }
        }
    }

    fn initially(&self, world: &World, fluent: FluentId) -> Result<Vec<Tuple>> {
        let decl = &world.domain.fluents[fluent as usize];
        // Named only in an error.
        let name = || Self::name(world, decl.name);
        match &decl.initially {
            Initially::Value(value) => value.clone(),
            Initially::Function(axiom) => {
                let origin = || format!("{}.initially()", name());
                let call = Call {
                    axiom: *axiom,
                    args: &[],
                    prev: None,
                    node: None,
                    want: Want::Value,
                };
                let value = self.call(world, call, origin)?.into_value();
                let where_ = || format!("fluent {}: value", name());
                let lua = self.lua()?;
                read_value(&lua, &value, decl.arity, &where_, &world.interner, &|_| {
                    None
                })
            }
        }
    }

    fn effect(
        &self,
        world: &World,
        fluent: FluentId,
        action: ActionId,
        axiom: AxiomId,
        args: &[Term],
        prev: &[Tuple],
        prev_kept: bool,
        node: NodeId,
        reuse: &dyn Fn(&[Term]) -> Option<Tuple>,
        into: Vec<Tuple>,
    ) -> Result<EffectValue> {
        let lua = self.lua()?;
        let decl = &world.domain.fluents[fluent as usize];
        let arity = decl.arity;
        let origin = || {
            format!(
                "{}.{}({})",
                Self::name(world, decl.name),
                Self::name(world, world.domain.actions[action as usize].name),
                Self::show_args(world, args)
            )
        };
        // The kept value goes to this call or nowhere: it is stale unless it is prev.
        let kept = self
            .kept
            .borrow_mut()
            .get_mut(fluent as usize)
            .and_then(Option::take)
            .filter(|_| prev_kept);
        // An axiom declared without parameters for prev or s cannot see them: nil is passed
        // for prev and no situation table moved.
        let sees_prev = world.domain.sees(axiom, args.len() + 1);
        let sees_s = world.domain.sees(axiom, args.len() + 2);
        let (prev_value, ours, old_snapshot) = if arity == 0 {
            (Value::Boolean(!prev.is_empty()), None, None)
        } else if !sees_prev {
            (Value::Nil, None, None)
        } else if let Some(KeptValue {
            list,
            ours,
            snapshot,
        }) = kept
        {
            (Value::Table(list), Some(ours), snapshot)
        } else {
            let (list, ours) =
                raw_lua::new_list(&lua, prev, &world.interner.borrow()).map_err(host_error)?;
            (Value::Table(list), Some(ours), None)
        };
        // On LuaJIT, with its JIT on, a large prev is copied first (into the table that held
        // the last copy of a kept value), for the fast read of what comes back.
        let helpers;
        let snapshot = match (&prev_value, &ours) {
            (Value::Table(list), Some(_)) if FAST_READ && prev.len() >= FAST_READ_MIN => {
                helpers = self.shared.helpers(&lua)?;
                helpers
                    .snapshot
                    .call::<Option<Table>>((list, prev.len(), arity, old_snapshot))
                    .ok()
                    .flatten()
                    .map(|snapshot| (&helpers.ours_prefix, snapshot))
            }
            _ => None,
        };
        let call = Call {
            axiom,
            args,
            prev: Some(&prev_value),
            node: sees_s.then_some(node),
            want: Want::Value,
        };
        let value = self.call(world, call, origin)?.into_value();
        let where_ = || {
            format!(
                "fluent {}: value returned by {}",
                Self::name(world, decl.name),
                origin()
            )
        };
        let read = read_table_value(
            &lua,
            &value,
            arity,
            &where_,
            &world.interner,
            reuse,
            ours.as_ref().map(|ours| {
                let room = raw_lua::Room {
                    tuples: into,
                    addresses: self.spare_addresses.take(),
                };
                let fast = snapshot
                    .as_ref()
                    .map(|(ours_prefix, snapshot)| raw_lua::Fast {
                        ours_prefix,
                        snapshot,
                    });
                (
                    raw_lua::Given {
                        ours,
                        tuples: prev,
                        fast,
                    },
                    room,
                )
            }),
        )?;
        // The addresses of the prev just read back are done with: their vector is the spare.
        if let Some(ours) = ours {
            let mut addresses = ours.tuples;
            addresses.clear();
            self.spare_addresses.set(addresses);
        }
        let keep = match (read.ours, &value) {
            (Some(tuples), Value::Table(list)) if (fluent as usize) < MAX_KEPT => {
                let ours = raw_lua::Ours {
                    list: list.to_pointer() as usize,
                    tuples,
                };
                let mut kept = self.kept.borrow_mut();
                if kept.len() <= fluent as usize {
                    kept.resize_with(fluent as usize + 1, || None);
                }
                kept[fluent as usize] = Some(KeptValue {
                    list: list.clone(),
                    ours,
                    snapshot: snapshot.map(|(_, snapshot)| snapshot),
                });
                true
            }
            _ => false,
        };
        Ok(EffectValue {
            tuples: read.tuples,
            kept: keep,
            within_prev: read.within_prev,
        })
    }

    fn forget_from(&self, world: &World, len: NodeId) {
        let tree = world.tree.borrow();
        for sit in self.sits.borrow_mut().iter_mut() {
            // Its entries up to the ancestor's depth are the ancestor's history; the rest go
            // when the table is next moved.
            sit.node = tree.kept_ancestor(sit.node, len);
        }
    }
}

/// Whether an effect axiom's value is read, where it is still its large `prev`, by the Lua
/// loop of `api.lua` (`raw_lua::Fast`): on LuaJIT, whose JIT compiles that loop but not the C
/// API's calls, each of which `raw_lua::read_ours` makes about fifteen per tuple.
const FAST_READ: bool = cfg!(feature = "luajit");

/// The fewest tuples of a `prev` that [`FAST_READ`] copies: below, the two Lua calls cost
/// more than the C API's reading.
const FAST_READ_MIN: usize = 16;

/// How many fluents' values one host keeps as Lua lists (`LuaHost::kept`), within the
/// references Lua 5.1 and LuaJIT allow (with [`strings::MAX_CACHED`] strings).
const MAX_KEPT: usize = 256;

/// The message for a value [`raw_lua::flatten`] rejected (`code` says what is wrong).
fn value_error(where_: &str, code: &str, i: i64, j: i64, got: &str, arity: usize) -> Error {
    Error::Value(match code {
        "value" => format!("{where_}: value must be a list of tuples, got {got}"),
        "tuple" => format!("{where_}[{i}]: a tuple must be a table, got {got}"),
        "length" => format!("{where_}[{i}]: tuple has {j} elements, arity is {arity}"),
        _ => format!("{where_}[{i}][{j}]: not a term ({got})"),
    })
}

/// Checks a value that the domain gave for a fluent (SPEC §15 rule 21) and reads it into
/// tuples (raw, in [`raw_lua::flatten`]). `where_` names it in messages (`fluent on:
/// value`), made only when it is wrong; `reuse` gives an existing tuple equal to new terms,
/// to share it.
pub fn read_value(
    lua: &Lua,
    value: &Value,
    arity: usize,
    where_: &dyn Fn() -> String,
    interner: &RefCell<Interner>,
    reuse: &dyn Fn(&[Term]) -> Option<Tuple>,
) -> Result<Vec<Tuple>> {
    Ok(read_table_value(lua, value, arity, where_, interner, reuse, None)?.tuples)
}

/// [`read_value`], naming the value only when it is wrong, and with `given` (the `prev` an
/// effect axiom was given, and room to read the value into) also whether the value is still
/// ours (its tuples' addresses) and whether it is prev's own tuples ([`raw_lua::ReadValue`]).
fn read_table_value(
    lua: &Lua,
    value: &Value,
    arity: usize,
    where_: &dyn Fn() -> String,
    interner: &RefCell<Interner>,
    reuse: &dyn Fn(&[Term]) -> Option<Tuple>,
    given: Option<(raw_lua::Given<'_>, raw_lua::Room)>,
) -> Result<raw_lua::ReadValue> {
    let (given, room) = match given {
        Some((given, room)) => (Some(given), room),
        None => (None, raw_lua::Room::default()),
    };
    let plain = |tuples| raw_lua::ReadValue {
        tuples,
        ours: None,
        within_prev: false,
    };
    if arity == 0 {
        return match value {
            Value::Nil | Value::Boolean(false) => Ok(plain(Vec::new())),
            Value::Boolean(true) => Ok(plain(vec![Rc::from([])])),
            other => Err(Error::Value(format!(
                "{}: value must be true, false or nil, got {}",
                where_(),
                describe(other)
            ))),
        };
    }
    let table = match value {
        Value::Nil | Value::Boolean(false) => return Ok(plain(Vec::new())),
        Value::Table(table) => table,
        other => {
            return Err(value_error(
                &where_(),
                "value",
                0,
                0,
                describe(other),
                arity,
            ))
        }
    };
    let read = {
        let mut interner = interner
            .try_borrow_mut()
            .map_err(|_| Error::Host("interner busy".into()))?;
        raw_lua::flatten(lua, table, arity, &mut interner, given, reuse, room)
            .map_err(host_error)?
    };
    match read {
        Ok(read) => Ok(read),
        Err(bad) => Err(value_error(
            &where_(),
            bad.code,
            bad.i,
            bad.j,
            bad.got,
            arity,
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_stack_overflow_is_not_an_internal_error() {
        let overflow =
            mlua::Error::RuntimeError("C stack overflow\nstack traceback:\n\t[C]: in ?".into());
        assert_eq!(host_error(overflow), Error::StackOverflow);
        let other = mlua::Error::RuntimeError("attempt to index a nil value".into());
        assert!(matches!(host_error(other), Error::Host(_)));
        // Only the first line counts: a traceback naming a function is not an overflow.
        let named = mlua::Error::RuntimeError("boom\n\tin function 'stack overflow'".into());
        assert!(matches!(host_error(named), Error::Host(_)));
    }

    #[test]
    fn a_stack_that_cannot_grow_is_memory_running_out() {
        assert_eq!(host_error(mlua::Error::StackError), Error::OutOfMemory);
        // mlua's traceback handler that could not allocate (LUA_ERRERR).
        let handler = mlua::Error::RuntimeError("error in error handling".into());
        assert_eq!(host_error(handler), Error::OutOfMemory);
    }
}
