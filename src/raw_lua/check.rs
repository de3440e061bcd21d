//! The lowering check's replay (`lowering_cache.rs`): whether every read a kept lowering
//! made of the domain and program tables gives again what it gave, in one pass over the C
//! API, and whether a table-valued `initially` is still the value the lowering holds.
//!
//! In: the reads list, env and the steps made from the reads; a declaration table and the
//! tuples its `initially` had. Out: whether everything is the same (`None` when the pass
//! cannot decide, and the Lua loop does). Invariant: only raw reads, so no Lua code runs and
//! no Lua error can be raised.

use std::os::raw::c_int;

use mlua::{ffi, Lua, Table};

use super::{has_metatable, number_at, string_bytes, term_is};
use crate::term::{Interner, Term, Tuple};

/// What one read of the lowering check must give again (`lowering_cache.rs`): the value it
/// gave, compared raw, a number by its subtype and bits (so also by the sign of a zero).
pub enum Expected {
    Nil,
    Boolean(bool),
    /// A table, function, userdata or thread: that very object, by Lua type and address (the
    /// reads list holds it, so no other object can have the address).
    Object(c_int, usize),
    String(Box<[u8]>),
    /// A number: the same term as `number_at` reads it (the same subtype, the same bits; NaN,
    /// which is no term, never the same, as in the `unchanged` loop).
    Number(Term),
    /// Any table (a table-valued `initially`, whose contents are read again at every call).
    AnyTable,
    /// A value the check cannot compare: never the same (the call lowers afresh).
    Never,
}

/// One step of the lowering check. Slots are indices into the reads list the check is given
/// (which holds the tables, keys and names the steps name).
pub enum CheckStep {
    /// The table the steps after it read: the one at this slot.
    Table(c_int),
    /// The table's raw length.
    Len(usize),
    /// The number of keys `next` finds in the table.
    Count(usize),
    /// `rawget(table, i)`, for an `i` that fits a `c_int` (Lua 5.1's `lua_rawgeti` takes one).
    Index(c_int, Expected),
    /// `rawget(table, key)`, the key at this slot.
    Key(c_int, Expected),
    /// `env[name]`, the name at this slot (raw: env has no metatable, checked first).
    Env(c_int, Expected),
}

/// The reads of one part of a kept lowering: its reads list and the steps over its slots.
pub type CheckPart<'a> = (&'a Table, &'a [CheckStep]);

/// How many of `parts`, from the first, give again what they gave at every step (all of them:
/// `parts.len()`; the pass stops at the first that does not), in one pass over the C API with
/// no Lua code run. `None` when env has a metatable now (ordinary indexing could run its
/// metamethods: the check's Lua loop, `unchanged` in `api.lua`, decides then) or the stack
/// has no room.
pub fn reads_unchanged(lua: &Lua, parts: &[CheckPart], env: &Table) -> Option<usize> {
    lua.exec_raw_lua(|raw| {
        let state = raw.state();
        // SAFETY: room is made for a reads list, env and what `replay_at` piles above them
        // (lua_checkstack fails without raising); for each part both tables are pushed on the
        // stack as it was, and the stack is restored before returning. `replay_at` cannot
        // raise (see there).
        unsafe {
            let top = ffi::lua_gettop(state);
            if ffi::lua_checkstack(state, PILE + 6) == 0 {
                return None;
            }
            let mut unchanged = 0;
            for (reads, steps) in parts {
                ffi::lua_settop(state, top);
                if raw.push(*reads).is_err() || raw.push(env).is_err() {
                    ffi::lua_settop(state, top);
                    return None;
                }
                if unchanged == 0 && has_metatable(state, top + 2) {
                    ffi::lua_settop(state, top);
                    return None;
                }
                if !replay_at(state, top + 1, top + 2, steps) {
                    break;
                }
                unchanged += 1;
            }
            ffi::lua_settop(state, top);
            Some(unchanged)
        }
    })
}

/// How many values [`replay_at`] lets pile up above env before it drops them: a read's value
/// is left on the stack, since popping each costs a call of its own.
const PILE: c_int = 24;

/// [`reads_unchanged`] with the reads list at `reads` and env (without a metatable) at `env`,
/// the top of the stack.
///
/// # Safety
/// `state` is a valid Lua state with tables at `reads` and `env = reads + 1`, the top, and
/// [`PILE`] + 4 free stack slots. Only raw reads (`lua_rawgeti`, `lua_rawget`, `lua_rawlen`),
/// type queries, `lua_topointer`, `lua_to*` on values of the matching type and `lua_next`
/// over a table not modified, with the keys it gave, are made: none can raise an error. The
/// slots are those of the reads list the steps were made for.
// Not inlined: inlined into the loop over the parts of `reads_unchanged`, it took 750 more
// instructions per paper-elevator `Do` on Lua 5.4 (190 005 against 189 260, callgrind).
#[inline(never)]
unsafe fn replay_at(
    state: *mut ffi::lua_State,
    reads: c_int,
    env: c_int,
    steps: &[CheckStep],
) -> bool {
    // The values above env: the current table (at `table`, once a `Table` step has run) and
    // the values read since, dropped when there are PILE of them (the table is fetched again).
    let mut top = env;
    let mut table = 0;
    let mut table_slot = 0;
    for step in steps {
        if top - env >= PILE {
            ffi::lua_settop(state, env);
            top = env;
            if table != 0 {
                ffi::lua_rawgeti(state, reads, table_slot as ffi::lua_Integer);
                top += 1;
                table = top;
            }
        }
        let same = match step {
            CheckStep::Table(slot) => {
                table_slot = *slot;
                top += 1;
                table = top;
                ffi::lua_rawgeti(state, reads, *slot as ffi::lua_Integer) == ffi::LUA_TTABLE
            }
            CheckStep::Len(n) => ffi::lua_rawlen(state, table) == *n,
            CheckStep::Count(n) => {
                let mut count = 0usize;
                ffi::lua_pushnil(state);
                while ffi::lua_next(state, table) != 0 {
                    count += 1;
                    ffi::lua_settop(state, -2); // keeps the key
                }
                count == *n
            }
            CheckStep::Index(i, expected) => {
                top += 1;
                let kind = ffi::lua_rawgeti(state, table, *i as ffi::lua_Integer);
                is_expected(state, kind, expected)
            }
            CheckStep::Key(slot, expected) => {
                top += 1;
                ffi::lua_rawgeti(state, reads, *slot as ffi::lua_Integer);
                let kind = ffi::lua_rawget(state, table);
                is_expected(state, kind, expected)
            }
            CheckStep::Env(slot, expected) => {
                top += 1;
                ffi::lua_rawgeti(state, reads, *slot as ffi::lua_Integer);
                let kind = ffi::lua_rawget(state, env);
                is_expected(state, kind, expected)
            }
        };
        if !same {
            return false;
        }
    }
    true
}

/// Whether the value on top of the stack, of Lua type `kind`, is `expected`.
///
/// # Safety
/// `state` is a valid Lua state with a value of type `kind` on top.
unsafe fn is_expected(state: *mut ffi::lua_State, kind: c_int, expected: &Expected) -> bool {
    match *expected {
        Expected::Nil => kind == ffi::LUA_TNIL,
        Expected::Boolean(b) => {
            kind == ffi::LUA_TBOOLEAN && (ffi::lua_toboolean(state, -1) != 0) == b
        }
        Expected::Object(object_kind, address) => {
            kind == object_kind && ffi::lua_topointer(state, -1) as usize == address
        }
        Expected::String(ref bytes) => {
            kind == ffi::LUA_TSTRING && string_bytes(state, -1) == &bytes[..]
        }
        Expected::Number(term) => {
            kind == ffi::LUA_TNUMBER
                && number_at(state, -1).is_some_and(|read| read.identical(&term))
        }
        Expected::AnyTable => kind == ffi::LUA_TTABLE,
        Expected::Never => false,
    }
}

/// Whether `decl[key]` is, read raw, a list of exactly the tuples `tuples` (of `arity >= 1`
/// terms each, identical: the same number subtypes and signs of zero), as `flatten` would read
/// it; false when anything differs or is unusual (the caller then reads the value in full).
pub fn value_is(
    lua: &Lua,
    decl: &Table,
    key: &mlua::LuaString,
    arity: usize,
    tuples: &[Tuple],
    interner: &Interner,
) -> bool {
    if arity == 0 {
        return false;
    }
    lua.exec_raw_lua(|raw| {
        let state = raw.state();
        // SAFETY: room is made for the declaration, the key (then the value), a tuple and a
        // term (lua_checkstack fails without raising); the pushes are of existing values, and
        // the stack is restored before returning. Only raw reads, type queries and `lua_to*`
        // on values of the matching type are made (`number_at`, `lua_tolstring` on a
        // string), none of which can raise an error.
        unsafe {
            let top = ffi::lua_gettop(state);
            if ffi::lua_checkstack(state, 5) == 0 {
                return false;
            }
            if raw.push(decl).is_err() || raw.push(key).is_err() {
                ffi::lua_settop(state, top);
                return false;
            }
            let list = top + 2;
            let same = ffi::lua_rawget(state, top + 1) == ffi::LUA_TTABLE
                && ffi::lua_rawlen(state, list) == tuples.len()
                && tuples.iter().enumerate().all(|(i, tuple)| {
                    let same = ffi::lua_rawgeti(state, list, (i + 1) as ffi::lua_Integer)
                        == ffi::LUA_TTABLE
                        && ffi::lua_rawlen(state, -1) == arity
                        && tuple.len() == arity
                        && tuple.iter().enumerate().all(|(j, term)| {
                            let kind = ffi::lua_rawgeti(state, -1, (j + 1) as ffi::lua_Integer);
                            let same = term_is(state, kind, *term, interner);
                            ffi::lua_settop(state, -2);
                            same
                        });
                    ffi::lua_settop(state, list);
                    same
                });
            ffi::lua_settop(state, top);
            same
        }
    })
}

/// Whether `new` is a copy of the program `old` (`lowering_cache.rs`, `copied_entry`: a
/// control loop that writes its program in each call of `Do`): the same keys, values
/// raw-equal (numbers the same term: the same subtype, the same sign of zero), and the same
/// tables shared in the same places, that is a one-to-one pairing of the tables reached from
/// each (metatables do not count: the lowering reads raw). `None` when it cannot tell, and
/// `new` is not taken for a copy: the stack has no room, or `old` holds more keys than a kept
/// lowering can have read (`read_log::MAX_READS`).
pub fn same_program(lua: &Lua, old: &Table, new: &Table) -> Option<bool> {
    lua.exec_raw_lua(|raw| {
        let state = raw.state();
        // SAFETY: room is made for the two work slots and the first pair (lua_checkstack
        // fails without raising), and before every push in `programs_alike`; the pushes are
        // of existing values, and the stack is restored before returning. `programs_alike`
        // cannot raise (see there).
        unsafe {
            let top = ffi::lua_gettop(state);
            if ffi::lua_checkstack(state, 4) == 0 {
                return None;
            }
            ffi::lua_pushnil(state);
            ffi::lua_pushnil(state);
            if raw.push(old).is_err() || raw.push(new).is_err() {
                ffi::lua_settop(state, top);
                return None;
            }
            let alike = programs_alike(state, top + 1);
            ffi::lua_settop(state, top);
            alike
        }
    })
}

/// The tables paired so far by [`programs_alike`], by address, each way: a list while short
/// (a program is usually a call or two), then maps.
#[derive(Default)]
struct Pairing {
    list: Vec<(usize, usize)>,
    maps: Option<(ahash::AHashMap<usize, usize>, ahash::AHashMap<usize, usize>)>,
}

/// How many pairs [`Pairing`] keeps in its list before it makes its maps.
const PAIRING_LIST: usize = 32;

impl Pairing {
    /// Pairs `old` with `new`: `Some(true)` when they are paired already, `Some(false)` when
    /// they are new to each other (now paired), `None` when either is paired with another.
    fn pair(&mut self, old: usize, new: usize) -> Option<bool> {
        let (of_old, of_new) = match &self.maps {
            Some((by_old, by_new)) => (by_old.get(&old).copied(), by_new.get(&new).copied()),
            None => (
                self.list.iter().find(|p| p.0 == old).map(|p| p.1),
                self.list.iter().find(|p| p.1 == new).map(|p| p.0),
            ),
        };
        match (of_old, of_new) {
            (Some(n), Some(o)) if n == new && o == old => return Some(true),
            (None, None) => {}
            _ => return None,
        }
        match &mut self.maps {
            Some((by_old, by_new)) => {
                by_old.insert(old, new);
                by_new.insert(new, old);
            }
            None => {
                self.list.push((old, new));
                if self.list.len() > PAIRING_LIST {
                    let by_old = self.list.iter().copied().collect();
                    let by_new = self.list.iter().map(|&(o, n)| (n, o)).collect();
                    self.maps = Some((by_old, by_new));
                }
            }
        }
        Some(false)
    }
}

/// [`same_program`] with two work slots at `work` and `work + 1` and the first pair, the two
/// programs, above them (the top). Pairs waiting to be compared are kept on the stack above
/// the work slots; each is moved into the work slots, paired, and walked with `lua_next`,
/// its child tables' pairs pushed below the walk's key.
///
/// # Safety
/// `state` is a valid Lua state laid out as above. Only raw reads (`lua_next` over a table
/// that is not modified, with the keys it gave; `lua_rawget`), type queries, `lua_topointer`,
/// `lua_rawequal`, `lua_to*` on numbers and moves of values on the stack are made, after room
/// is made for each push: none can raise an error.
unsafe fn programs_alike(state: *mut ffi::lua_State, work: c_int) -> Option<bool> {
    let (w_old, w_new) = (work, work + 1);
    let mut pairing = Pairing::default();
    // A kept program was lowered with at most MAX_READS reads, one at least per key it used:
    // past that many keys the old program holds more than its lowering read (a large table
    // hanging off a key the lowering ignores, say), and a new lowering is the cheaper way.
    let mut budget = crate::read_log::MAX_READS;
    while ffi::lua_gettop(state) > w_new {
        ffi::lua_replace(state, w_new);
        ffi::lua_replace(state, w_old);
        let paired = pairing.pair(
            ffi::lua_topointer(state, w_old) as usize,
            ffi::lua_topointer(state, w_new) as usize,
        );
        match paired {
            None => return Some(false),
            Some(true) => continue,
            Some(false) => {}
        }
        let mut keys = 0usize;
        ffi::lua_pushnil(state);
        while ffi::lua_next(state, w_old) != 0 {
            keys += 1;
            budget = budget.checked_sub(1)?;
            // [pending.., key, old value]: the new table's value for the key, on top.
            if ffi::lua_checkstack(state, 3) == 0 {
                return None;
            }
            ffi::lua_pushvalue(state, -2);
            ffi::lua_rawget(state, w_new);
            let (kind_old, kind_new) = (ffi::lua_type(state, -2), ffi::lua_type(state, -1));
            if kind_old != kind_new {
                return Some(false);
            }
            if kind_old == ffi::LUA_TTABLE {
                // [pending.., old value, new value, key]: a pair more, the key on top again.
                ffi::lua_insert(state, -3);
                ffi::lua_insert(state, -3);
                continue;
            }
            let same = if kind_old == ffi::LUA_TNUMBER {
                match (number_at(state, -2), number_at(state, -1)) {
                    (Some(a), Some(b)) => a.identical(&b),
                    _ => false,
                }
            } else {
                ffi::lua_rawequal(state, -2, -1) != 0
            };
            if !same {
                return Some(false);
            }
            ffi::lua_settop(state, -3); // keeps the key
        }
        ffi::lua_pushnil(state);
        while ffi::lua_next(state, w_new) != 0 {
            ffi::lua_settop(state, -2);
            if keys == 0 {
                return Some(false); // a key the old table does not have
            }
            keys -= 1;
        }
        // Every key of the old table is in the new one (a missing one read nil, another
        // kind); the new one has no other key.
    }
    Some(true)
}
