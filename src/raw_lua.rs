//! The hot loops over Lua tables, through Lua's C API instead of mlua's handles, one
//! submodule per job:
//!
//! - `value`: reading a fluent value an axiom returned: its tuples, or what is wrong with it,
//!   and whether it is still the `prev` the axiom was given;
//! - `build`: building an effect axiom's `prev` and `has_fval`'s result;
//! - `moves`: moving a situation table, writing over the entry tables earlier moves made;
//! - `retract`: `Retract`'s pass over a list;
//! - `check`: the lowering check's replay of its reads, and comparing a table-valued
//!   `initially` with what a kept lowering holds;
//! - `atom`: reading `has_fval`'s atom inside an axiom.
//!
//! This file holds what they share: reading a term, a number or a string's bytes at a stack
//! index, comparing one with a term, and the raw metatable test.
//!
//! Invariant: the loops that read make only raw reads (`lua_rawgeti`, `lua_rawget`, `lua_rawlen`,
//! `lua_rawequal`, `lua_next` with the keys it gave, `lua_getmetatable`, `lua_topointer`,
//! `lua_type`, `lua_to*` on values of the matching type) and writes to keys that are present,
//! so they allocate nothing in Lua, call no metamethod and raise no Lua error: no `longjmp`
//! can cross the Rust frames, and SPEC §15 rule 1 (values are read raw) holds by
//! construction. The loops that allocate (`build_list`, `move_situation`) run in protected
//! mode, in closures that own nothing a `longjmp` could skip the destructor of. On LuaJIT
//! the leading elements of a large returned `prev` are taken by a Lua loop of `api.lua`
//! instead (`fast_prefix`, under `lua_pcall`), which makes the same raw reads in Lua.
//!
//! Why `unsafe` here (and in `protected.rs` and `LuaHost::call`), measured (valgrind's
//! instruction counts, stock Lua 5.4, `benches/profile.sh elevator 400 first`,
//! `benches/instructions.sh`, and benches/README.md "Where the time goes"): an effect axiom
//! of elevator(F) gets and returns lists of up to F tuples. Through mlua's safe API every
//! element read costs a `Table::raw_get` (a stack guard, a push, a conversion: a few hundred
//! instructions), and through a Lua loop every
//! `type`, `rawlen` and `getmetatable` is a C-function call; the loops here read an element
//! in a few dozen. elevator(200) takes half the instructions it took with the Lua loops. The
//! unsafe surface is these loops, each documented at its `unsafe` block.

use std::os::raw::c_int;

use mlua::ffi;

use crate::term::{Interner, Term};

mod atom;
mod build;
mod check;
mod moves;
mod retract;
mod value;

#[cfg(test)]
mod fast_read_tests;
#[cfg(test)]
mod same_program_tests;

pub use atom::atom_query;
pub use build::{fill_list, new_list, new_tuple_list};
pub use check::{reads_unchanged, same_program, value_is, CheckPart, CheckStep, Expected};
pub use moves::{move_situation, EntryShape, Record};
pub use retract::retract_function;
pub use value::{flatten, BadValue, Fast, Given, Ours, ReadValue, Room};

/// The number at `index` as a term: an integer or a float as mlua's own conversion reads it
/// (Lua 5.4's subtype; on Lua 5.1 and LuaJIT, whose numbers are floats, an integral value
/// other than -0.0 in i64 range is an integer), `None` for NaN (rule 14).
///
/// # Safety
/// `state` is a valid Lua state and `index` holds a number.
unsafe fn number_at(state: *mut ffi::lua_State, index: c_int) -> Option<Term> {
    #[cfg(feature = "lua54")]
    if ffi::lua_isinteger(state, index) != 0 {
        return Some(Term::Int(ffi::lua_tointeger(state, index)));
    }
    let n = ffi::lua_tonumber(state, index);
    #[cfg(not(feature = "lua54"))]
    {
        use crate::term::TWO_POW_63;
        let i = n as i64;
        if (-TWO_POW_63..TWO_POW_63).contains(&n) && (i as f64).to_bits() == n.to_bits() {
            return Some(Term::Int(i));
        }
    }
    (!n.is_nan()).then_some(Term::Num(n))
}

/// The bytes of the string at `index`, valid while the string stays on the stack.
///
/// # Safety
/// `state` is a valid Lua state with a string (not a number, which `lua_tolstring` would
/// convert) at `index`.
pub unsafe fn string_bytes<'a>(state: *mut ffi::lua_State, index: c_int) -> &'a [u8] {
    let mut len = 0usize;
    // A string value: lua_tolstring neither converts nor allocates.
    let bytes = ffi::lua_tolstring(state, index, &mut len) as *const u8;
    std::slice::from_raw_parts(bytes, len)
}

/// The term at `index`, whose Lua type is `kind`, or `None` when the value there is not a
/// term (SPEC §3, rule 14: a string, a boolean or a number that is not NaN).
///
/// # Safety
/// `state` is a valid Lua state, `index` a valid stack index in it, `kind` its type.
unsafe fn term_at(
    state: *mut ffi::lua_State,
    index: c_int,
    kind: c_int,
    interner: &mut Interner,
) -> Option<Term> {
    match kind {
        ffi::LUA_TBOOLEAN => Some(Term::Bool(ffi::lua_toboolean(state, index) != 0)),
        ffi::LUA_TNUMBER => number_at(state, index),
        ffi::LUA_TSTRING => Some(Term::Str(interner.intern(string_bytes(state, index)))),
        _ => None,
    }
}

/// Whether the table at `index` has a metatable (raw; nothing is left on the stack).
///
/// # Safety
/// `state` is a valid Lua state with a table at `index` and one free stack slot.
unsafe fn has_metatable(state: *mut ffi::lua_State, index: c_int) -> bool {
    if ffi::lua_getmetatable(state, index) == 0 {
        return false;
    }
    ffi::lua_settop(state, -2);
    true
}

/// Whether the value on top of the stack, of Lua type `kind`, is the term `term` (identical).
///
/// # Safety
/// `state` is a valid Lua state with a value of type `kind` on top.
unsafe fn term_is(
    state: *mut ffi::lua_State,
    kind: c_int,
    term: Term,
    interner: &Interner,
) -> bool {
    match (kind, term) {
        (ffi::LUA_TBOOLEAN, Term::Bool(b)) => (ffi::lua_toboolean(state, -1) != 0) == b,
        (ffi::LUA_TNUMBER, Term::Int(_) | Term::Num(_)) => {
            number_at(state, -1).is_some_and(|read| read.identical(&term))
        }
        (ffi::LUA_TSTRING, Term::Str(id)) => string_bytes(state, -1) == interner.bytes(id),
        _ => false,
    }
}
