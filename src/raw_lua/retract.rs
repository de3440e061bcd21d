//! `Retract`'s pass over a list for a non-table term (SPEC §10, §15 rule 30), as a Lua C
//! function: on Lua 5.1 and 5.4 the Lua `Retract` of `api.lua` calls it once it has checked
//! its arguments (on LuaJIT a Lua loop, which the JIT compiles, does the same).
//!
//! In: a list and a non-table term. Out: the list compacted in place, or the index of a nil
//! within its length (then the list is as it was). Invariant: raw reads and writes to keys
//! that are present only, so it allocates nothing and raises no error.

use std::os::raw::c_int;

use mlua::{ffi, Lua};

/// `Retract`'s loop for a non-table `x` (SPEC §10, §15 rule 30), as a Lua C function of
/// `(list, x)` that the Lua `Retract` calls once it has checked its arguments: when
/// `list[1..n]` (n its raw length) holds a nil, returns the first such index and leaves the
/// list as it was; otherwise removes, in place and keeping the order, every element raw-equal
/// to `x` or a table of raw length 1 holding it, and returns nothing.
///
/// One pass reads, compares and moves: each element that stays is written where it goes
/// while it is on the stack, so it is read once (the elements before the first removed one
/// are not written at all). A nil met after some elements were moved is undone: the removed
/// elements wait on the stack (at most [`REMOVED_HELD`] of them, in the slots every C
/// function has), and the moved ones go back from the end down. Past that many removed
/// elements, the rest of the list is first checked for a nil, so that nothing needs undoing.
///
/// # Safety
/// Called by Lua as a C function, with a table at index 1 and a value at index 2 (the Lua
/// caller checks both).
pub unsafe extern "C-unwind" fn retract_simple(state: *mut ffi::lua_State) -> c_int {
    // Every write below goes to a key of 1..n, all present (checked before it is written,
    // or by `first_nil`), so none allocates; the reads are raw; the stack holds the two
    // arguments, at most REMOVED_HELD removed elements, an element and its first term
    // (C functions get LUA_MINSTACK, 20, free slots): nothing here can raise an error, and
    // no Rust value here needs dropping.
    ffi::lua_settop(state, 2);
    if ffi::lua_type(state, 1) != ffi::LUA_TTABLE {
        return 0; // only the Lua Retract calls this, with a table; anything else: no-op
    }
    let n = ffi::lua_rawlen(state, 1);
    let x = Sought::at(state, 2);
    let mut removed_at = [0usize; REMOVED_HELD];
    let mut held = 0; // removed elements on the stack, at 3..3 + held
    let mut no_nil_ahead = false;
    let mut kept = 0;
    for i in 1..=n {
        let element = 3 + held as c_int;
        let same = match ffi::lua_rawgeti(state, 1, i as ffi::lua_Integer) {
            ffi::LUA_TNIL => {
                undo_moves(state, i - 1, kept, &removed_at[..held]);
                ffi::lua_settop(state, 2);
                ffi::lua_pushinteger(state, i as ffi::lua_Integer);
                return 1;
            }
            // A table is never raw-equal to `x`, which is not one. Its first element is
            // compared first: most differ, and then its length is not needed.
            ffi::LUA_TTABLE => {
                let kind = ffi::lua_rawgeti(state, element, 1);
                let same = x.equals(state, element + 1, kind);
                ffi::lua_settop(state, -2); // the term
                same && ffi::lua_rawlen(state, element) == 1
            }
            kind => x.equals(state, element, kind),
        };
        if !same {
            kept += 1;
            if kept == i {
                ffi::lua_settop(state, element - 1);
            } else {
                ffi::lua_rawseti(state, 1, kept as ffi::lua_Integer); // pops the element
            }
            continue;
        }
        if !no_nil_ahead && held == REMOVED_HELD {
            ffi::lua_settop(state, element - 1);
            if let Some(hole) = first_nil(state, i + 1, n) {
                undo_moves(state, i - 1, kept, &removed_at[..held]);
                ffi::lua_settop(state, 2);
                ffi::lua_pushinteger(state, hole as ffi::lua_Integer);
                return 1;
            }
            no_nil_ahead = true;
            continue;
        }
        if no_nil_ahead {
            ffi::lua_settop(state, element - 1);
        } else {
            removed_at[held] = i; // the element stays on the stack
            held += 1;
        }
    }
    for i in kept + 1..=n {
        ffi::lua_pushnil(state);
        ffi::lua_rawseti(state, 1, i as ffi::lua_Integer);
    }
    ffi::lua_settop(state, 2);
    0
}

/// How many removed elements [`retract_simple`] holds on the stack to undo its moves with:
/// with the two arguments, an element and its first term, 20 slots, LUA_MINSTACK.
const REMOVED_HELD: usize = 16;

/// The first index from `from` to `n` where the list at stack index 1 holds nil.
///
/// # Safety
/// `state` is a valid Lua state with a table at index 1 and a free stack slot.
unsafe fn first_nil(state: *mut ffi::lua_State, from: usize, n: usize) -> Option<usize> {
    (from..=n).find(|&i| {
        let kind = ffi::lua_rawgeti(state, 1, i as ffi::lua_Integer);
        ffi::lua_settop(state, -2);
        kind == ffi::LUA_TNIL
    })
}

/// Puts back `list[1..=read]` (the list at stack index 1) as it was before
/// [`retract_simple`] moved its kept elements to `1..=kept`: the elements removed from the
/// indices `removed_at` are on the stack from index 3, in that order. From the end down, each
/// index gets its removed element or the kept one that moved from it; an index below the first
/// removed one never changed.
///
/// # Safety
/// `state` is a valid Lua state with the list at 1, the removed elements at `3..`, nothing
/// above them but what may be dropped, and a free slot above them. Writes go to present keys.
unsafe fn undo_moves(state: *mut ffi::lua_State, read: usize, kept: usize, removed_at: &[usize]) {
    let Some(&first) = removed_at.first() else {
        return;
    };
    ffi::lua_settop(state, 2 + removed_at.len() as c_int);
    let mut from = kept; // where the kept element of the index being restored now is
    let mut removed = removed_at.len();
    for index in (first..=read).rev() {
        if removed > 0 && removed_at[removed - 1] == index {
            removed -= 1;
            ffi::lua_pushvalue(state, 3 + removed as c_int);
        } else {
            ffi::lua_rawgeti(state, 1, from as ffi::lua_Integer);
            from -= 1;
        }
        ffi::lua_rawseti(state, 1, index as ffi::lua_Integer);
    }
}

/// The `x` of [`retract_simple`], for comparing elements with it as `lua_rawequal` does:
/// an integer (Lua 5.4) or a number (Lua 5.1) is compared in Rust, anything else by the call.
#[derive(Clone, Copy)]
enum Sought {
    #[cfg(feature = "lua54")]
    Integer(ffi::lua_Integer),
    #[cfg(not(feature = "lua54"))]
    Number(ffi::lua_Number),
    Other(c_int),
}

impl Sought {
    /// # Safety
    /// `state` is a valid Lua state and `index` a valid stack index in it.
    unsafe fn at(state: *mut ffi::lua_State, index: c_int) -> Sought {
        let kind = ffi::lua_type(state, index);
        #[cfg(feature = "lua54")]
        if kind == ffi::LUA_TNUMBER && ffi::lua_isinteger(state, index) != 0 {
            return Sought::Integer(ffi::lua_tointeger(state, index));
        }
        #[cfg(not(feature = "lua54"))]
        if kind == ffi::LUA_TNUMBER {
            return Sought::Number(ffi::lua_tonumber(state, index));
        }
        Sought::Other(kind)
    }

    /// Whether the value at `index`, of Lua type `kind`, is raw-equal to `x` (at stack index
    /// 2). Lua 5.4 compares an integer with a float by exact value (`1 == 1.0`): a float
    /// equals the integer exactly when it converts to it without loss.
    ///
    /// # Safety
    /// `state` is a valid Lua state with `x` at 2 and a value of type `kind` at `index`.
    unsafe fn equals(self, state: *mut ffi::lua_State, index: c_int, kind: c_int) -> bool {
        match self {
            #[cfg(feature = "lua54")]
            Sought::Integer(x) => {
                kind == ffi::LUA_TNUMBER && {
                    let mut exact = 0;
                    let value = ffi::lua_tointegerx(state, index, &mut exact);
                    exact != 0 && value == x
                }
            }
            #[cfg(not(feature = "lua54"))]
            Sought::Number(x) => kind == ffi::LUA_TNUMBER && ffi::lua_tonumber(state, index) == x,
            Sought::Other(x_kind) => kind == x_kind && ffi::lua_rawequal(state, index, 2) != 0,
        }
    }
}

/// `retract_simple` as a Lua function.
pub fn retract_function(lua: &Lua) -> mlua::Result<mlua::Function> {
    // SAFETY: retract_simple obeys the C-function protocol and raises no error (above).
    unsafe { lua.create_c_function(retract_simple) }
}
