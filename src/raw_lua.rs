//! The hot loops that read Lua tables through Lua's C API instead of mlua's handles:
//! checking and reading a fluent value an axiom returned, reading `has_fval`'s atom inside
//! an axiom, and `Retract`'s pass over a list.
//!
//! In: a value table (a list of tuples) and its fluent's arity; an atom table and the running
//! domain; for `Retract`, a list and a non-table term. Out: the value's terms, flat, or what
//! is wrong with it (the same codes the Lua `flatten` helper gave); the atom's fluent and
//! arguments, or nothing when it is unusual; the list compacted in place. Invariant: only
//! raw reads (`lua_rawgeti`, `lua_rawlen`, `lua_rawequal`, `lua_next` with the keys it gave,
//! `lua_type`, `lua_to*` on values of the matching type) and writes to keys that are
//! present, so nothing here allocates in Lua, calls a metamethod or raises a Lua error: no
//! `longjmp` can cross the Rust frames, and SPEC §15 rule 1 (values are read raw) holds by
//! construction.
//!
//! Why `unsafe` here and nowhere else, measured (valgrind's instruction counts, stock Lua 5.4,
//! `benches/profile.sh elevator 400 first`, `benches/instructions.sh`, and benches/README.md
//! "Where the time goes"): an effect axiom of elevator(F) gets and returns lists of up to F
//! tuples. Through mlua's safe API every element read costs a `Table::raw_get` (a stack
//! guard, a push, a conversion: a few hundred instructions), and through a Lua loop every
//! `type`, `rawlen` and `getmetatable` is a C-function call; the loops here read an element
//! in a few dozen. elevator(200) takes half the instructions it took with the Lua loops. The
//! unsafe surface is these loops, each documented at its `unsafe` block.

use std::os::raw::c_int;

use mlua::{ffi, Lua, Table};

use crate::domain::{Domain, Named};
use crate::term::{Interner, Term};

/// What is wrong with a value: `code` as the Lua `flatten` helper gave it (`"tuple"`: the
/// i-th element is not a table, `"length"`: it has `j` elements, `"term"`: its j-th element
/// is not a term), and the Lua type of the offending element (`"NaN"` for NaN).
#[derive(Debug, PartialEq)]
pub struct BadValue {
    pub code: &'static str,
    pub i: i64,
    pub j: i64,
    pub got: &'static str,
}

/// Lua's name for the type of the value at `index` (as `type` gives it; NaN is `"NaN"`).
///
/// # Safety
/// `state` is a valid Lua state and `index` a valid stack index in it.
unsafe fn describe_at(state: *mut ffi::lua_State, index: c_int) -> &'static str {
    match ffi::lua_type(state, index) {
        ffi::LUA_TNIL => "nil",
        ffi::LUA_TBOOLEAN => "boolean",
        ffi::LUA_TNUMBER => {
            let n = ffi::lua_tonumber(state, index);
            if n.is_nan() {
                "NaN"
            } else {
                "number"
            }
        }
        ffi::LUA_TSTRING => "string",
        ffi::LUA_TTABLE => "table",
        ffi::LUA_TFUNCTION => "function",
        ffi::LUA_TTHREAD => "thread",
        _ => "userdata",
    }
}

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
        ffi::LUA_TSTRING => {
            let mut len = 0usize;
            // A string value: lua_tolstring neither converts nor allocates.
            let bytes = ffi::lua_tolstring(state, index, &mut len) as *const u8;
            Some(Term::Str(
                interner.intern(std::slice::from_raw_parts(bytes, len)),
            ))
        }
        _ => None,
    }
}

/// The terms of a fluent value of `arity >= 1` given as a table (SPEC §15 rule 21: a list
/// of tuples, each a list of exactly `arity` terms), flat and in order, read raw.
pub fn flatten(
    lua: &Lua,
    value: &Table,
    arity: usize,
    interner: &mut Interner,
) -> mlua::Result<Result<Vec<Term>, BadValue>> {
    lua.exec_raw_lua(|raw| {
        let state = raw.state();
        // SAFETY: the table is pushed on the current thread's stack, after making room for
        // it and the two values the loop pushes above it (lua_checkstack fails without
        // raising), and the stack is restored before returning. The calls in
        // `flatten_at` cannot raise (see there), so no Lua error unwinds through here.
        unsafe {
            let top = ffi::lua_gettop(state);
            if ffi::lua_checkstack(state, 4) == 0 {
                return Err(mlua::Error::StackError);
            }
            raw.push(value)?;
            let result = flatten_at(state, top + 1, arity, interner);
            ffi::lua_settop(state, top);
            Ok(result)
        }
    })
}

/// [`flatten`] of the table at stack index `table`.
///
/// # Safety
/// `state` is a valid Lua state with a table at `table`, the top of its stack, and two free
/// stack slots. Only raw reads and type queries are made, and `lua_tolstring` only on
/// strings, none of which can raise an error; the pointer `lua_tolstring` gives is used
/// while its string is on the stack. Indices stay within the lengths `lua_rawlen` gave,
/// which fit `lua_Integer` (and `c_int` on Lua 5.1, whose tables cannot be longer).
unsafe fn flatten_at(
    state: *mut ffi::lua_State,
    table: c_int,
    arity: usize,
    interner: &mut Interner,
) -> Result<Vec<Term>, BadValue> {
    let n = ffi::lua_rawlen(state, table);
    let mut terms = Vec::with_capacity(n.saturating_mul(arity));
    for i in 1..=n {
        let bad = |code, j, got| BadValue {
            code,
            i: i as i64,
            j,
            got,
        };
        if ffi::lua_rawgeti(state, table, i as ffi::lua_Integer) != ffi::LUA_TTABLE {
            return Err(bad("tuple", 0, describe_at(state, -1)));
        }
        let len = ffi::lua_rawlen(state, -1);
        if len != arity {
            return Err(bad("length", len as i64, ""));
        }
        for j in 1..=arity {
            let kind = ffi::lua_rawgeti(state, -1, j as ffi::lua_Integer);
            match term_at(state, -1, kind, interner) {
                Some(term) => terms.push(term),
                None => return Err(bad("term", j as i64, describe_at(state, -1))),
            }
            ffi::lua_settop(state, -2);
        }
        ffi::lua_settop(state, -2);
    }
    Ok(terms)
}

/// `Retract`'s loop for a non-table `x` (SPEC §10, §15 rule 30), as a Lua C function of
/// `(list, x)` that the Lua `Retract` calls once it has checked its arguments: when
/// `list[1..n]` (n its raw length) holds a nil, returns the first such index and changes
/// nothing; otherwise removes, in place and keeping the order, every element raw-equal to
/// `x` or a table of raw length 1 holding it, and returns nothing.
///
/// # Safety
/// Called by Lua as a C function, with a table at index 1 and a value at index 2 (the Lua
/// caller checks both).
pub unsafe extern "C-unwind" fn retract_simple(state: *mut ffi::lua_State) -> c_int {
    // Every write below goes to a key of 1..n, all present (checked first), so none
    // allocates; the reads are raw; the stack grows by at most two (C functions get
    // LUA_MINSTACK free slots): nothing here can raise an error.
    ffi::lua_settop(state, 2);
    if ffi::lua_type(state, 1) != ffi::LUA_TTABLE {
        return 0; // only the Lua Retract calls this, with a table; anything else: no-op
    }
    let n = ffi::lua_rawlen(state, 1);
    for i in 1..=n {
        let present = ffi::lua_rawgeti(state, 1, i as ffi::lua_Integer) != ffi::LUA_TNIL;
        ffi::lua_settop(state, 2);
        if !present {
            ffi::lua_pushinteger(state, i as ffi::lua_Integer);
            return 1;
        }
    }
    let mut kept = 0usize;
    for i in 1..=n {
        ffi::lua_rawgeti(state, 1, i as ffi::lua_Integer); // the item, at 3
        let same = ffi::lua_rawequal(state, 3, 2) != 0
            || (ffi::lua_type(state, 3) == ffi::LUA_TTABLE && ffi::lua_rawlen(state, 3) == 1 && {
                ffi::lua_rawgeti(state, 3, 1);
                let same = ffi::lua_rawequal(state, 4, 2) != 0;
                ffi::lua_settop(state, 3);
                same
            });
        if same {
            ffi::lua_settop(state, 2);
        } else {
            kept += 1;
            ffi::lua_rawseti(state, 1, kept as ffi::lua_Integer); // pops the item
        }
    }
    for i in kept + 1..=n {
        ffi::lua_pushnil(state);
        ffi::lua_rawseti(state, 1, i as ffi::lua_Integer);
    }
    0
}

/// `retract_simple` as a Lua function.
pub fn retract_function(lua: &Lua) -> mlua::Result<mlua::Function> {
    // SAFETY: retract_simple obeys the C-function protocol and raises no error (above).
    unsafe { lua.create_c_function(retract_simple) }
}

/// `has_fval`'s atom `{F, {t1, ..., tk}}` read raw (SPEC §10, §15 rule 24): the fluent and
/// its arguments (`None` where free), or `None` when anything about it is unusual (a hole,
/// a wrong length, an unknown or non-fluent name, a non-term, a non-nil element beyond
/// `k`): then `lower::atom_query_in` reads it again and names the error.
pub fn atom_query(
    lua: &Lua,
    atom: &Table,
    domain: &Domain,
    interner: &mut Interner,
) -> Option<(u32, Vec<Option<Term>>)> {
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
) -> Option<(u32, Vec<Option<Term>>)> {
    let len = ffi::lua_rawlen(state, atom);
    if !(1..=2).contains(&len) {
        return None;
    }
    if ffi::lua_rawgeti(state, atom, 1) != ffi::LUA_TSTRING {
        return None;
    }
    let mut n = 0usize;
    let bytes = ffi::lua_tolstring(state, -1, &mut n) as *const u8;
    let name = interner.lookup(std::slice::from_raw_parts(bytes, n))?;
    let Some(Named::Fluent(fluent)) = domain.lookup(name) else {
        return None;
    };
    let k = domain.fluents[fluent as usize].arity;
    let mut args = vec![None; k];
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
