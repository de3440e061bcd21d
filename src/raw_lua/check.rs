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

/// Whether every step of a lowering check gives again what it gave, in one pass over the C
/// API with no Lua code run. `None` when env has a metatable now (ordinary indexing could run
/// its metamethods: the check's Lua loop, `unchanged` in `api.lua`, decides then) or the
/// stack has no room.
pub fn reads_unchanged(lua: &Lua, reads: &Table, env: &Table, steps: &[CheckStep]) -> Option<bool> {
    lua.exec_raw_lua(|raw| {
        let state = raw.state();
        // SAFETY: room is made for the reads list, env and what `replay_at` piles above
        // them (lua_checkstack fails without raising); both tables are pushed, and the stack
        // is restored before returning. `replay_at` cannot raise (see there).
        unsafe {
            let top = ffi::lua_gettop(state);
            if ffi::lua_checkstack(state, PILE + 6) == 0 {
                return None;
            }
            if raw.push(reads).is_err() || raw.push(env).is_err() {
                ffi::lua_settop(state, top);
                return None;
            }
            let result = if has_metatable(state, top + 2) {
                None
            } else {
                Some(replay_at(state, top + 1, top + 2, steps))
            };
            ffi::lua_settop(state, top);
            result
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
