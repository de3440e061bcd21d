//! Reading `has_fval`'s atom `{F, {t1, ..., tk}}` raw inside an axiom (SPEC §10, §15 rule 24),
//! against the running search's domain.
//!
//! In: the atom table, the domain and its interner. Out: the fluent and its arguments, or
//! nothing when anything about the atom is unusual (then `lower::atom_query_in` reads it again
//! and names the error). Invariant: only raw reads, so no Lua error can be raised.

use std::os::raw::c_int;

use mlua::{ffi, Lua, Table};

use super::{string_bytes, term_at};
use crate::domain::{Domain, Named};
use crate::term::{AtomArgs, Interner};

/// `has_fval`'s atom `{F, {t1, ..., tk}}` read raw (SPEC §10, §15 rule 24): the fluent and
/// its arguments (`None` where free), or `None` when anything about it is unusual (a hole,
/// a wrong length, an unknown or non-fluent name, a non-term, a non-nil element beyond
/// `k`): then `lower::atom_query_in` reads it again and names the error.
pub fn atom_query(
    lua: &Lua,
    atom: &Table,
    domain: &Domain,
    interner: &mut Interner,
) -> Option<(u32, AtomArgs)> {
    lua.exec_raw_lua(|raw| {
        let state = raw.state();
        // SAFETY: as in `flatten`: room is made first, the atom is pushed and the stack
        // restored; `atom_query_at` cannot raise (see there).
        unsafe {
            let top = ffi::lua_gettop(state);
            if ffi::lua_checkstack(state, 6) == 0 {
                return None;
            }
            raw.push(atom).ok()?;
            let query = atom_query_at(state, top + 1, domain, interner);
            ffi::lua_settop(state, top);
            query
        }
    })
}

/// [`atom_query`] of the table at stack index `atom`.
///
/// # Safety
/// `state` is a valid Lua state with a table at `atom`, the top of its stack, and four free
/// stack slots. Only raw reads, type queries, `lua_tolstring` on strings and `lua_next` over
/// a table that is not modified, with the keys it gave, are made: none can raise an error.
unsafe fn atom_query_at(
    state: *mut ffi::lua_State,
    atom: c_int,
    domain: &Domain,
    interner: &mut Interner,
) -> Option<(u32, AtomArgs)> {
    let len = ffi::lua_rawlen(state, atom);
    if !(1..=2).contains(&len) {
        return None;
    }
    if ffi::lua_rawgeti(state, atom, 1) != ffi::LUA_TSTRING {
        return None;
    }
    let name = interner.lookup(string_bytes(state, -1))?;
    let Some(Named::Fluent(fluent)) = domain.lookup(name) else {
        return None;
    };
    let k = domain.fluents[fluent as usize].arity;
    let mut args: AtomArgs = smallvec::smallvec![None; k];
    if len == 2 {
        match ffi::lua_rawgeti(state, atom, 2) {
            ffi::LUA_TNIL => return None, // a hole: atom[2] is nil within the length
            ffi::LUA_TTABLE => {}
            _ => return None,
        }
        let list = ffi::lua_gettop(state);
        ffi::lua_pushnil(state);
        while ffi::lua_next(state, list) != 0 {
            if ffi::lua_type(state, -2) == ffi::LUA_TNUMBER {
                let i = ffi::lua_tonumber(state, -2);
                if i.fract() == 0.0 && i >= 1.0 && i > k as f64 {
                    return None; // a non-nil element beyond k
                }
            }
            ffi::lua_settop(state, -2); // keeps the key
        }
        for (i, slot) in args.iter_mut().enumerate() {
            let kind = ffi::lua_rawgeti(state, list, (i + 1) as ffi::lua_Integer);
            if kind != ffi::LUA_TNIL {
                *slot = Some(term_at(state, -1, kind, interner)?);
            }
            ffi::lua_settop(state, list);
        }
    }
    Some((fluent, args))
}
