//! Reading a fluent value an axiom returned, raw (SPEC §15 rule 21): its tuples in order, or
//! what is wrong with it, and whether it is still the `prev` list the axiom was given.
//!
//! In: a value table and its fluent's arity, with what is known of the `prev` it may still be
//! ([`Given`]). Out: the value's tuples (sharing equal existing ones), or what is wrong with
//! it (the same codes the Lua `flatten` helper gave), and whether it is still ours ([`Ours`]).
//! Invariant: only the raw reads listed in the parent module's doc, so no Lua error can be
//! raised; on LuaJIT the leading elements of a large returned `prev` are taken by the Lua
//! loop `ours_prefix` of `api.lua` under `lua_pcall` ([`Fast`]), whose answer is checked before
//! it is believed, and the C API reads the rest.

use std::os::raw::c_int;

use mlua::{ffi, Lua, Table};

use super::{has_metatable, term_at, term_is};
use crate::term::{Interner, Term, Tuple};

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

/// The Lua loop of `api.lua` (`ours_prefix`) that walks a returned value as `read_ours`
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
