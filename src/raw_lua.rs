//! The hot loops over Lua tables, through Lua's C API instead of mlua's handles: building
//! an effect axiom's `prev` and `has_fval`'s result, checking and reading a fluent value an
//! axiom returned (and whether it is still that `prev`), moving a situation table, reading
//! `has_fval`'s atom inside an axiom, the lowering check's replay of its reads, and
//! `Retract`'s pass over a list.
//!
//! In: tuples to build a list of; a value table (a list of tuples) and its fluent's arity,
//! with the `prev` it may still be; a situation table and the actions to append; an atom
//! table and the running domain; the lowering check's reads list, env and steps; for `Retract`,
//! a list and a non-table term. Out: the new list; the value's tuples, or what is wrong
//! with it (the same codes the Lua `flatten` helper gave), and whether it is still ours; the
//! moved table; the atom's fluent and arguments, or nothing when it is unusual; whether every
//! read gives what it gave; the list compacted in place.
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

use mlua::{ffi, Lua, Table, Value};

use crate::domain::{Domain, Named};
use crate::protected::protected;
use crate::term::{AtomArgs, Interner, StrId, Term, Tuple};

#[cfg(test)]
mod fast_read_tests;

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

/// The tuples of a fluent value of `arity >= 1` given as a table (SPEC §15 rule 21: a list
/// of tuples, each a list of exactly `arity` terms), in order, read raw. `reuse` gives an
/// existing tuple equal to new terms, to share it.
///
/// With `given` (the `prev` an effect axiom was given, see [`Given`]), also whether the value
/// is that very list still holding only tuple tables of it: then the addresses of its tuples,
/// in order, else `None`. A tuple table of `prev` that still holds its terms gives back the
/// tuple it was made from, with no lookup.
pub fn flatten(
    lua: &Lua,
    value: &Table,
    arity: usize,
    interner: &mut Interner,
    given: Option<Given<'_>>,
    reuse: &dyn Fn(&[Term]) -> Option<Tuple>,
    room: Room,
) -> mlua::Result<Result<ReadValue, BadValue>> {
    lua.exec_raw_lua(|raw| {
        let state = raw.state();
        // SAFETY: the table is pushed on the current thread's stack, after making room for
        // it and the four values the loop pushes above it (lua_checkstack fails without
        // raising), and the stack is restored before returning. The calls in
        // `flatten_at` cannot raise (see there), so no Lua error unwinds through here.
        unsafe {
            let top = ffi::lua_gettop(state);
            if ffi::lua_checkstack(state, 14) == 0 {
                return Err(mlua::Error::StackError);
            }
            let given = given.filter(|g| g.ours.list == value.to_pointer() as usize);
            // The fast loop and its snapshot go below the value, at top + 1 and top + 2.
            let fast = given.and_then(|g| g.fast);
            let pushed = match fast {
                Some(fast) => raw
                    .push(fast.ours_prefix)
                    .and_then(|()| raw.push(fast.snapshot)),
                None => Ok(()),
            }
            .and_then(|()| raw.push(value));
            let result = pushed.map(|()| {
                let given = given.map(|given| (given, fast.map(|_| top + 1)));
                let table = ffi::lua_gettop(state);
                flatten_at(state, table, arity, interner, given, reuse, room)
            });
            ffi::lua_settop(state, top);
            result
        }
    })
}

/// Room to read a value into ([`flatten`]): vectors whose contents go and whose capacity is
/// used again, for its tuples and (when it is still ours) its tuple tables' addresses. A long
/// chain of effects on a large value (elevator(F)'s turnoffs) then does not make and free
/// vectors of its size at every call, which fragments the heap: each stays until the next
/// call, while smaller blocks are made around it.
#[derive(Default)]
pub struct Room {
    pub tuples: Vec<Tuple>,
    pub addresses: Vec<usize>,
}

/// A value read by [`flatten`]: its tuples, (when it passed the check) the addresses of the
/// tuple tables of a value that is still ours, and whether its tuples are, one for one, tuples
/// of the `prev` it was given (`Rc::ptr_eq`), in prev's order with some left out.
pub struct ReadValue {
    pub tuples: Vec<Tuple>,
    pub ours: Option<Vec<usize>>,
    pub within_prev: bool,
}

/// The `prev` list an effect axiom was given, by address: the list and its tuple tables in
/// order. After the call, a returned value is still ours when it is that list, holds only
/// those tuple tables, in their order (some may be gone), and neither the list nor a tuple has
/// a metatable or a key besides its elements. Nothing else can hold such a value (SPEC §12:
/// axioms have no side effect other than modifying their `prev`), so it may be the `prev` of
/// a later call (`LuaHost::effect`). An address compares equal only while its table is
/// alive, or to a table the call itself made, which is as fresh.
pub struct Ours {
    pub list: usize,
    pub tuples: Vec<usize>,
}

/// What [`flatten`] knows of the `prev` an effect axiom was given: its tables ([`Ours`]) and
/// the tuples they were made from, `tuples[k]` the terms of table `ours.tuples[k]`.
#[derive(Clone, Copy)]
pub struct Given<'a> {
    pub ours: &'a Ours,
    pub tuples: &'a [Tuple],
    /// On LuaJIT, for a large `prev`: the Lua loop that takes the leading elements still
    /// ours, and the snapshot of prev it compares with ([`Fast`]).
    pub fast: Option<Fast<'a>>,
}

/// The Lua loop of `api.lua` (`ours_prefix`) that walks a returned value as [`read_ours`]
/// does, for the leading elements that are, unchanged, tuple tables of `prev`, and the
/// `snapshot` it compares with: prev's tables in order, each followed by its terms, taken
/// before the axiom ran. Its tables, one per tuple of `Given::tuples`, are those of
/// `Given::ours.tuples`, in that order (`new_list` made them so, or the read that kept the
/// list found them so).
#[derive(Clone, Copy)]
pub struct Fast<'a> {
    pub ours_prefix: &'a mlua::Function,
    pub snapshot: &'a Table,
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

/// One tuple's terms while they are read: inline for the usual few.
type Terms = smallvec::SmallVec<[Term; 8]>;

/// A tuple of `terms`: an existing equal one where `reuse` finds it, else a new one.
fn tuple_of(terms: &[Term], reuse: &dyn Fn(&[Term]) -> Option<Tuple>) -> Tuple {
    reuse(terms).unwrap_or_else(|| Tuple::from(terms))
}

/// [`flatten`] of the table at stack index `table` (`given`: only when it is that list).
///
/// # Safety
/// `state` is a valid Lua state with a table at `table`, the top of its stack, and four free
/// stack slots (with a fast loop for `given`, ten, and the loop and its snapshot at the
/// stack index given with it and the one above). Only raw reads, type queries, `lua_getmetatable`, `lua_topointer` and
/// `lua_next` (through [`read_ours`]) are made, and the fast loop under `lua_pcall` (through
/// [`fast_prefix`]), and `lua_tolstring` only on strings, none of
/// which can raise an error; the pointer `lua_tolstring` gives is used while its string is on
/// the stack. Indices stay within the lengths `lua_rawlen` gave, which fit `lua_Integer` (and
/// `c_int` on Lua 5.1, whose tables cannot be longer). `reuse` makes no Lua call.
unsafe fn flatten_at(
    state: *mut ffi::lua_State,
    table: c_int,
    arity: usize,
    interner: &mut Interner,
    given: Option<(Given<'_>, Option<c_int>)>,
    reuse: &dyn Fn(&[Term]) -> Option<Tuple>,
    room: Room,
) -> Result<ReadValue, BadValue> {
    let n = ffi::lua_rawlen(state, table);
    let Room {
        mut tuples,
        addresses,
    } = room;
    tuples.clear();
    tuples.reserve(n);
    let mut terms = Terms::with_capacity(arity);
    // The elements that are still ours come first; the rest is read plainly, with the checks
    // that name what is wrong.
    let ours = match given {
        Some((given, fast)) if !has_metatable(state, table) => {
            let start = fast.and_then(|at| fast_prefix(state, table, at, arity, n, given));
            let mut into = TupleSink {
                tuples: &mut tuples,
                terms: &mut terms,
                arity,
                interner,
                reuse,
            };
            read_ours(state, table, n, given, start, &mut into, addresses)
        }
        _ => OursRead {
            read: 0,
            addresses: None,
            all_made_from: false,
        },
    };
    let read = ours.read;
    for i in read + 1..=n {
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
        terms.clear();
        for j in 1..=arity {
            let kind = ffi::lua_rawgeti(state, -1, j as ffi::lua_Integer);
            match term_at(state, -1, kind, interner) {
                Some(term) => terms.push(term),
                None => return Err(bad("term", j as i64, describe_at(state, -1))),
            }
            ffi::lua_settop(state, -2);
        }
        ffi::lua_settop(state, -2);
        tuples.push(tuple_of(&terms, reuse));
    }
    Ok(ReadValue {
        tuples,
        ours: ours.addresses,
        within_prev: ours.all_made_from && read == n,
    })
}

/// The leading elements of a value that the fast loop took: the tuples of `Given` at the
/// indices below `next` but those `passed` over (in increasing order), `read` of them, and
/// whether they were all the value's keys (`finished`).
struct Prefix {
    read: usize,
    next: usize,
    finished: bool,
    passed: Vec<usize>,
}

/// Runs the fast loop ([`Fast`]) over the list at `table` (of raw length `n`, with no
/// metatable, still `given`'s list) and reads what it took, or `None` when it failed (it
/// can only run out of memory) or gave something [`read_ours`] could not go on from.
///
/// # Safety
/// As [`read_ours`], with ten free stack slots, and the loop and its snapshot at `function`
/// and `function + 1`. The loop runs under `lua_pcall`, so no error
/// unwinds through here; it calls nothing of the domain's (`next`, `type`, `rawequal` and
/// `getmetatable` on tables with no `__metatable` it did not check for, indexing its own
/// snapshot) and changes no table but the list of passed positions it makes.
unsafe fn fast_prefix(
    state: *mut ffi::lua_State,
    table: c_int,
    function: c_int,
    arity: usize,
    n: usize,
    given: Given<'_>,
) -> Option<Prefix> {
    let len = given.tuples.len().min(given.ours.tuples.len());
    ffi::lua_pushvalue(state, function);
    ffi::lua_pushvalue(state, table);
    ffi::lua_pushvalue(state, function + 1);
    for count in [len, arity, n] {
        ffi::lua_pushinteger(state, count as ffi::lua_Integer);
    }
    if ffi::lua_pcall(state, 5, 3, 0) != 0 {
        ffi::lua_settop(state, table);
        return None;
    }
    // The position after the last one taken, 1 to len + 1; the positions passed over, from
    // 1 up, in increasing order and below it.
    let p = index_key(state, table + 1, len + 1);
    let finished = ffi::lua_toboolean(state, table + 2) != 0;
    let mut passed = Vec::new();
    let listed = table + 3;
    if ffi::lua_type(state, listed) == ffi::LUA_TTABLE {
        for i in 1..=ffi::lua_rawlen(state, listed) {
            ffi::lua_rawgeti(state, listed, i as ffi::lua_Integer);
            let position = index_key(state, -1, len);
            ffi::lua_settop(state, -2);
            match position {
                Some(r) if r > passed.last().map_or(0, |&last| last + 1) => passed.push(r - 1),
                _ => {
                    ffi::lua_settop(state, table);
                    return None;
                }
            }
        }
    }
    ffi::lua_settop(state, table);
    let next = p? - 1;
    // Every position before `next` was taken or passed over.
    let read = next.checked_sub(passed.len())?;
    let consistent = read <= n && passed.last().is_none_or(|&last| last < next);
    // `read_ours` goes on from the key `read`: `lua_next` raises an error for a key that is
    // not there, which must not unwind through Rust frames.
    let resumable = finished || read == 0 || {
        let present = ffi::lua_rawgeti(state, table, read as ffi::lua_Integer) != ffi::LUA_TNIL;
        ffi::lua_settop(state, table);
        present
    };
    (consistent && resumable).then_some(Prefix {
        read,
        next,
        finished,
        passed,
    })
}

/// What [`read_ours`] read: how many elements, their addresses when the value is still ours,
/// and whether each gave the tuple its table was made from.
struct OursRead {
    read: usize,
    addresses: Option<Vec<usize>>,
    all_made_from: bool,
}

/// Where [`read_ours`] puts what it reads: the tuples, a buffer for one tuple's terms, and
/// what makes terms and tuples of the fluent's arity.
struct TupleSink<'a, 'r> {
    tuples: &'a mut Vec<Tuple>,
    terms: &'a mut Terms,
    arity: usize,
    interner: &'a mut Interner,
    reuse: &'r dyn Fn(&[Term]) -> Option<Tuple>,
}

/// The key (or count) at `index` when it is an integer from 1 to `max` (a number key with an
/// integral value: Lua 5.4 stores a float key with one as that integer, and Lua 5.1 and LuaJIT
/// have only floats). One type query and one conversion; a string key is not converted.
///
/// # Safety
/// `state` is a valid Lua state and `index` a valid stack index in it.
unsafe fn index_key(state: *mut ffi::lua_State, index: c_int, max: usize) -> Option<usize> {
    if ffi::lua_type(state, index) != ffi::LUA_TNUMBER {
        return None;
    }
    #[cfg(feature = "lua54")]
    let key = {
        let mut is_integer = 0;
        let key = ffi::lua_tointegerx(state, index, &mut is_integer);
        usize::try_from(key).ok().filter(|_| is_integer != 0)?
    };
    #[cfg(not(feature = "lua54"))]
    let key = {
        let key = ffi::lua_tonumber(state, index);
        // Saturating; equal back only when integral and in range.
        let k = key as usize;
        (k as f64 == key).then_some(k)?
    };
    (1..=max).contains(&key).then_some(key)
}

/// Reads, with `lua_next`, the leading elements of a list (at `table`, of raw length `n`, with
/// no metatable) that are still ours ([`Given`]): tables of `given.ours.tuples`, in their
/// order, with no metatable and no key besides their `arity` terms. Walking every key also
/// proves that neither the list nor a tuple has another. Appends their tuples to
/// `into.tuples` (the one it was made from, when a table still holds its terms); returns how
/// many elements were read, their addresses when that is all `n` and the list has no other
/// key (the value is still ours), and whether each gave the tuple it was made from. Stops
/// before the first element that is not ours, which the caller reads plainly. With `start`,
/// the elements the fast loop took ([`fast_prefix`]) are the first ones, and the walk goes on
/// from the last key it took (the same walk: `lua_next` goes through a table in one order).
///
/// # Safety
/// As [`flatten_at`]: the list is at `table`, the top of the stack, with four free slots above.
/// `lua_next` is given only keys it gave (or, with `start`, the key `start.read`, which the
/// fast loop's `next` gave), over tables that are not modified.
unsafe fn read_ours(
    state: *mut ffi::lua_State,
    table: c_int,
    n: usize,
    given: Given<'_>,
    start: Option<Prefix>,
    into: &mut TupleSink<'_, '_>,
    mut addresses: Vec<usize>,
) -> OursRead {
    let base = ffi::lua_gettop(state);
    let (key, tuple) = (base + 1, base + 2);
    addresses.clear();
    addresses.reserve(n);
    let mut next = 0; // where the next tuple may be found in given.ours.tuples
    let mut read = 0;
    let mut walked_all = true;
    let mut all_made_from = true;
    // The walk goes on after the elements the fast loop took (from the key `read`), or
    // begins.
    let mut resume = true;
    match start {
        Some(prefix) => {
            // The tuples between the ones passed over, and up to `next`.
            let mut from = 0;
            for &to in prefix.passed.iter().chain([&prefix.next]) {
                into.tuples.extend_from_slice(&given.tuples[from..to]);
                addresses.extend_from_slice(&given.ours.tuples[from..to]);
                from = to + 1;
            }
            (read, next) = (prefix.read, prefix.next);
            if prefix.finished {
                resume = false;
            } else if read == 0 {
                ffi::lua_pushnil(state);
            } else {
                ffi::lua_pushinteger(state, read as ffi::lua_Integer);
            }
        }
        None => ffi::lua_pushnil(state),
    }
    while resume && ffi::lua_next(state, table) != 0 {
        let found = (index_key(state, key, n) == Some(read + 1)
            && ffi::lua_type(state, tuple) == ffi::LUA_TTABLE)
            .then(|| {
                let address = ffi::lua_topointer(state, tuple) as usize;
                let k = given
                    .ours
                    .tuples
                    .get(next..)?
                    .iter()
                    .position(|&a| a == address)?;
                Some((address, next + k))
            })
            .flatten();
        let Some((address, at)) = found else {
            walked_all = false;
            break;
        };
        if has_metatable(state, tuple) {
            walked_all = false;
            break;
        }
        // Usually the table still holds the terms it was made with: compared in place, the
        // tuple it was made from is taken with no terms read out. Otherwise it is read.
        let made_from = given.tuples.get(at);
        let value = match made_from {
            Some(made_from) if tuple_is(state, tuple, made_from, into.interner) => {
                made_from.clone()
            }
            // It no longer holds them (tuple_is reads a term as read_tuple does, so the
            // terms read are not those), or there is no tuple it was made from.
            _ => {
                if !read_tuple(state, tuple, into) {
                    walked_all = false;
                    break;
                }
                all_made_from = false;
                tuple_of(into.terms, into.reuse)
            }
        };
        into.tuples.push(value);
        next = at + 1;
        addresses.push(address);
        read += 1;
        ffi::lua_settop(state, -2); // the tuple is on top: keeps the key
    }
    ffi::lua_settop(state, base);
    OursRead {
        read,
        addresses: (walked_all && read == n).then_some(addresses),
        all_made_from,
    }
}

/// Reads into `into.terms` the terms of the tuple at `tuple` and says whether its keys are
/// exactly `1..=into.arity` and its values terms (read with `lua_next`, placed by key).
///
/// # Safety
/// As [`read_ours`], with the tuple at `tuple`, the top of the stack, and two free slots.
unsafe fn read_tuple(
    state: *mut ffi::lua_State,
    tuple: c_int,
    into: &mut TupleSink<'_, '_>,
) -> bool {
    let arity = into.arity;
    into.terms.clear();
    into.terms.resize(arity, Term::Bool(false));
    walk_tuple(state, tuple, arity, |j| {
        match term_at(state, -1, ffi::lua_type(state, -1), into.interner) {
            Some(term) => {
                into.terms[j - 1] = term;
                true
            }
            None => false,
        }
    })
}

/// Walks the tuple table at `tuple` with `lua_next` and says whether its keys are exactly
/// `1..=arity` and `visit(j)` accepts each value, visited with the value of key `j` on top of
/// the stack (in the table's order, not by key). Stops at the first key or value that is not;
/// leaves the stack as it was.
///
/// # Safety
/// As [`read_tuple`]; `visit` only reads the value on top of the stack.
unsafe fn walk_tuple(
    state: *mut ffi::lua_State,
    tuple: c_int,
    arity: usize,
    mut visit: impl FnMut(usize) -> bool,
) -> bool {
    let mut count = 0;
    ffi::lua_pushnil(state);
    while ffi::lua_next(state, tuple) != 0 {
        let accepted = index_key(state, -2, arity).is_some_and(&mut visit);
        ffi::lua_settop(state, -2); // keeps the key
        if !accepted {
            ffi::lua_settop(state, tuple);
            return false;
        }
        count += 1;
    }
    count == arity
}

/// Whether the tuple table at `tuple` has exactly the keys `1..=terms.len()` and holds
/// `terms` ([`term_is`]: as [`term_at`] would read them, with nothing interned), walked with
/// `lua_next`. Leaves the stack as it was.
///
/// # Safety
/// As [`read_tuple`].
unsafe fn tuple_is(
    state: *mut ffi::lua_State,
    tuple: c_int,
    terms: &[Term],
    interner: &Interner,
) -> bool {
    if let [term] = terms {
        // The usual one term: a table with one key and raw length 1 has that key 1 (a border
        // n >= 1 has t[n] non-nil, on every host), so the key needs no reading.
        ffi::lua_pushnil(state);
        if ffi::lua_next(state, tuple) == 0 {
            return false;
        }
        let same = term_is(state, ffi::lua_type(state, -1), *term, interner);
        ffi::lua_settop(state, -2); // keeps the key
        if !same || ffi::lua_next(state, tuple) != 0 {
            ffi::lua_settop(state, tuple);
            return false;
        }
        return ffi::lua_rawlen(state, tuple) == 1;
    }
    walk_tuple(state, tuple, terms.len(), |j| {
        term_is(state, ffi::lua_type(state, -1), terms[j - 1], interner)
    })
}

/// Pushes a term as the Lua value it was given as (rule 14): mlua's own pushes for each kind.
///
/// # Safety
/// `state` is a valid Lua state with a free stack slot, in protected mode (pushing a string
/// may allocate, and raise on running out of memory).
unsafe fn push_term(state: *mut ffi::lua_State, term: Term, interner: &Interner) {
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
fn size_hint(n: usize) -> c_int {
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
/// `prev`), built raw, with the addresses [`flatten`] checks a returned value against.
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
    // allocation inside). Three stack slots are made sure of (the list, a tuple, a term);
    // the list is left on the stack as the result. Indices are within the lengths given.
    let list = unsafe {
        protected(lua, None, |state| {
            ffi::luaL_checkstack(state, 3, std::ptr::null());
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

/// Moves a situation table (SPEC §9's layout) that holds `len` actions to one that keeps the
/// first `keep` and then holds a new `{name, args}` table per action of `actions` (its name
/// and its number of arguments, which are the next ones of `terms`), with raw writes (an
/// axiom may have given the table a metatable: SPEC §15 rule 22).
pub fn move_situation(
    lua: &Lua,
    table: &Table,
    keep: usize,
    len: usize,
    actions: &[(StrId, usize)],
    terms: &[Term],
    interner: &Interner,
) -> mlua::Result<()> {
    // SAFETY: `protected` runs the closure under lua_pcall with the table at index 1, so
    // running out of memory while a table or string is made unwinds (longjmp) to its pcall,
    // not past a Rust frame with a destructor: the closure owns nothing. Three stack slots
    // are made sure of (an entry, its arguments, a term); nothing is left on the stack.
    unsafe {
        protected(lua, Some(table), |state| {
            ffi::luaL_checkstack(state, 3, std::ptr::null());
            for i in (keep + 1..=len).rev() {
                ffi::lua_pushnil(state);
                ffi::lua_rawseti(state, 1, i as ffi::lua_Integer);
            }
            let mut rest = terms;
            for (k, &(name, n_args)) in actions.iter().enumerate() {
                let (args, after) = rest.split_at(n_args.min(rest.len()));
                rest = after;
                ffi::lua_createtable(state, 2, 0);
                push_term(state, Term::Str(name), interner);
                ffi::lua_rawseti(state, -2, 1);
                push_terms_table(state, args, interner);
                ffi::lua_rawseti(state, -2, 2);
                ffi::lua_rawseti(state, 1, (keep + k + 1) as ffi::lua_Integer);
            }
            ffi::lua_settop(state, 0);
        })?;
    }
    Ok(())
}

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
