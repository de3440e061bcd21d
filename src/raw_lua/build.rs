//! Building Lua tables raw: an effect axiom's `prev` and `has_fval`'s result (a new list of
//! new tuple tables, SPEC §10, §15 rule 21), and the lowering cache's reads list.
//!
//! In: tuples, or values. Out: the new list (with the addresses of its tuple tables, for
//! `prev`), or the filled list. Invariant: every job that
//! allocates runs under `protected` (`lua_pcall`), in a closure that owns nothing with a
//! destructor, so running out of memory unwinds to the pcall and past no Rust frame.

use std::os::raw::c_int;

use mlua::{ffi, Lua, Table, Value};

use super::Ours;
use crate::protected::protected;
use crate::term::{Interner, Term, Tuple};

/// Pushes a term as the Lua value it was given as (rule 14): mlua's own pushes for each kind.
///
/// # Safety
/// `state` is a valid Lua state with a free stack slot, in protected mode (pushing a string
/// may allocate, and raise on running out of memory).
pub(super) unsafe fn push_term(state: *mut ffi::lua_State, term: Term, interner: &Interner) {
    match term {
        Term::Bool(b) => ffi::lua_pushboolean(state, c_int::from(b)),
        Term::Int(i) => ffi::lua_pushinteger(state, i),
        Term::Num(x) => ffi::lua_pushnumber(state, x),
        Term::Str(id) => {
            let bytes = interner.bytes(id);
            ffi::lua_pushlstring(state, bytes.as_ptr().cast(), bytes.len());
        }
    }
}

/// A Lua table size hint for `n` elements (a hint only: larger counts are capped).
pub(super) fn size_hint(n: usize) -> c_int {
    c_int::try_from(n).unwrap_or(c_int::MAX)
}

/// Pushes a new table whose elements `1..=n` are `terms` (a tuple, or an action's arguments).
///
/// # Safety
/// `state` is a valid Lua state with two free stack slots, in protected mode (making the
/// table and pushing a string may allocate, and raise on running out of memory).
unsafe fn push_terms_table(state: *mut ffi::lua_State, terms: &[Term], interner: &Interner) {
    ffi::lua_createtable(state, size_hint(terms.len()), 0);
    for (j, term) in terms.iter().enumerate() {
        push_term(state, *term, interner);
        ffi::lua_rawseti(state, -2, (j + 1) as ffi::lua_Integer);
    }
}

/// A new list of new tuple tables holding `tuples` (SPEC §15 rule 21: an effect axiom's
/// `prev`), built raw, with the addresses [`flatten`](super::flatten) checks a returned value against.
pub fn new_list(lua: &Lua, tuples: &[Tuple], interner: &Interner) -> mlua::Result<(Table, Ours)> {
    let mut addresses = Vec::with_capacity(tuples.len());
    let list = build_list(lua, tuples, interner, Some(&mut addresses))?;
    let list_address = list.to_pointer() as usize;
    Ok((
        list,
        Ours {
            list: list_address,
            tuples: addresses,
        },
    ))
}

/// A new list of new tuple tables holding `tuples` (SPEC §10: `has_fval`'s result), built
/// raw.
pub fn new_tuple_list(lua: &Lua, tuples: &[Tuple], interner: &Interner) -> mlua::Result<Table> {
    build_list(lua, tuples, interner, None)
}

/// The list of [`new_list`] and [`new_tuple_list`]; with `addresses` (empty, with room for
/// every tuple), also the addresses of the tuple tables, in order.
fn build_list(
    lua: &Lua,
    tuples: &[Tuple],
    interner: &Interner,
    mut addresses: Option<&mut Vec<usize>>,
) -> mlua::Result<Table> {
    debug_assert!(addresses
        .as_ref()
        .is_none_or(|a| a.is_empty() && a.capacity() >= tuples.len()));
    // SAFETY: `protected` runs the closure under lua_pcall, so running out of memory while a
    // table or string is made unwinds (longjmp) to its pcall, not past a Rust frame with a
    // destructor: the closure owns nothing, and `addresses` has room for every push (no
    // allocation inside). It uses three stack slots (the list, a tuple, a term), within the
    // LUA_MINSTACK (20) free slots Lua gives the C function it runs in (see
    // `protected::run_job`); the list is left on the stack as the result. Indices are within
    // the lengths given.
    let list = unsafe {
        protected(lua, &[], |state| {
            ffi::lua_createtable(state, size_hint(tuples.len()), 0);
            for (i, tuple) in tuples.iter().enumerate() {
                push_terms_table(state, tuple, interner);
                if let Some(addresses) = addresses.as_deref_mut() {
                    addresses.push(ffi::lua_topointer(state, -1) as usize);
                }
                ffi::lua_rawseti(state, -2, (i + 1) as ffi::lua_Integer);
            }
        })?
    };
    match list {
        Value::Table(list) => Ok(list),
        _ => Err(mlua::Error::runtime("build_list made no table")),
    }
}

/// Runs `job` with `table` pushed on top of the current stack and room for one value more
/// (lua_checkstack fails without raising; pushing the table moves an existing value), then
/// restores the stack, on every path. For jobs that cannot raise (no allocation, no
/// metamethod), which so need no protected call.
pub(super) fn on_table(
    lua: &Lua,
    table: &Table,
    job: impl FnOnce(&mlua::state::RawLua) -> mlua::Result<()>,
) -> mlua::Result<()> {
    lua.exec_raw_lua(|raw| {
        let state = raw.state();
        // SAFETY: lua_gettop, lua_checkstack and lua_settop on the current thread's stack,
        // restored to `top` whatever the job did.
        unsafe {
            let top = ffi::lua_gettop(state);
            if ffi::lua_checkstack(state, 2) == 0 {
                return Err(mlua::Error::StackError);
            }
            let result = raw.push(table).and_then(|()| job(raw));
            ffi::lua_settop(state, top);
            result
        }
    })
}

/// Writes `values` at `1..=n` of `list`, a table made with room for at least `n` elements in
/// its list part (`Lua::create_table_with_capacity`): the lowering cache's reads list, some
/// hundreds of values. Writes into that room allocate nothing, so no protected call is needed
/// for each, as mlua's `Table::raw_set` makes one: it took 450 instructions per value, the
/// lowering cache's keeping of a new lowering 52 % of a call that lowers (benches/README.md,
/// "Where the time goes").
pub fn fill_list(lua: &Lua, list: &Table, values: &[Value]) -> mlua::Result<()> {
    on_table(lua, list, |raw| {
        // SAFETY: the list is on top with a free slot above it (`on_table`); the pushes are
        // of existing values (a handle's value moved from mlua's reference thread, or a
        // number, boolean or nil), which allocate nothing, and lua_rawseti at an index within
        // the list part's room only stores (a write barrier, no allocation, no metamethod), so
        // nothing can raise.
        for (i, value) in values.iter().enumerate() {
            unsafe {
                raw.push(value)?;
                ffi::lua_rawseti(raw.state(), -2, (i + 1) as ffi::lua_Integer);
            }
        }
        Ok(())
    })
}
