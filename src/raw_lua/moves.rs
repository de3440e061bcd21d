//! Moving a situation table (SPEC §9's layout) to another node with raw writes (an axiom may
//! have given the table a metatable: SPEC §15 rule 22), writing over the entry tables an
//! earlier move made at the same position instead of making new ones.
//!
//! Why: a search that backtracks drops an entry and appends another at the same position
//! again and again (queens(20): 200 000 times). A new `{name, args}` pair is two tables; with
//! the garbage collector's steps they pay for, they were more than half the cost of an append
//! on LuaJIT (benches/README.md, "Where the time goes").
//!
//! In: a situation table, the axiom table (where the names are), the table's record of the
//! entries it made, and the actions to keep and to append. Out: the moved table. Invariant:
//! the only tables written are the situation table, its record and the tables the record
//! holds, which a move made (an axiom may have put any table in the situation table, even one
//! of the domain's: those are never written); the record is never handed to Lua code.

use mlua::{ffi, Lua, Table, Value};

use super::build::{push_term, size_hint};
use crate::protected::protected;
use crate::term::{Interner, Term};

/// The positions `1..=MADE_ROOM` whose entry tables a situation table's record keeps (deeper
/// ones are made anew each time: a search that deep mostly appends).
pub const MADE_ROOM: usize = 256;

/// Where a situation entry's name is: the index of the action's name in the axiom table
/// (`Action::name_value`), and its number of arguments.
pub type EntryShape = (u32, usize);

/// What a move does with a situation table's record of the entry tables moves made.
#[derive(Clone, Copy)]
pub enum Record<'a> {
    /// Keeps none (a table handed over for good: `Do`'s `s2`).
    Skip,
    /// Makes one (the table's first move).
    Make,
    /// Uses and adds to this one.
    In(&'a Table),
}

/// The tables a move works on: the situation table, the axiom table, and what to do with the
/// situation table's record of the entries moves made.
pub type MoveTables<'a> = (&'a Table, &'a Table, Record<'a>);

/// Moves a situation table that holds `len` actions to one that keeps the first `keep` and
/// then holds a `{name, args}` table per action of `actions` (its name, read raw from the axiom
/// table, and its number of arguments, which are the next ones of `terms`). The entry table
/// at a position up to `MADE_ROOM` is the one an earlier move made there, written over (its
/// arguments' table too, when it still holds as many), which the record of the entries
/// made holds at `2p - 1` and `2p` (entry and arguments); a new one otherwise, recorded.
/// Returns the record when it made it ([`Record::Make`], and something was appended). The name
/// is the string the lowering made: interning it again in Lua, which hashes it and looks it
/// up, took 520 instructions for `place` on LuaJIT, against 20 for this read.
pub fn move_situation(
    lua: &Lua,
    (table, axioms, record): MoveTables<'_>,
    (keep, len): (usize, usize),
    actions: &[EntryShape],
    terms: &[Term],
    interner: &Interner,
) -> mlua::Result<Option<Table>> {
    if actions.is_empty() {
        truncate_situation(lua, table, keep, len)?;
        return Ok(None);
    }
    let tables: &[&Table] = match record {
        Record::In(made) => &[table, axioms, made],
        Record::Skip | Record::Make => &[table, axioms],
    };
    let kept = !matches!(record, Record::Skip);
    let new_record = matches!(record, Record::Make);
    // SAFETY: `protected` runs the closure under lua_pcall with the situation table at index
    // 1, the axiom table at 2 and the record at 3 (made first for Make), so running out of
    // memory while a table or string is made unwinds (longjmp) to its pcall, not past a Rust
    // frame with a destructor: the closure owns nothing. It uses three stack slots above them
    // (an entry, its arguments, a term), within the LUA_MINSTACK free slots of the C function
    // it runs in (see `protected::run_job`); lua_rawgeti reads without a metamethod or an
    // allocation. It leaves a new record alone on the stack, nothing otherwise.
    let left = unsafe {
        protected(lua, tables, |state| {
            if new_record {
                let room = (keep + actions.len()).min(MADE_ROOM);
                ffi::lua_createtable(state, size_hint(2 * room), 0);
            }
            for i in (keep + 1..=len).rev() {
                ffi::lua_pushnil(state);
                ffi::lua_rawseti(state, 1, i as ffi::lua_Integer);
            }
            let mut rest = terms;
            for (k, &(name, n_args)) in actions.iter().enumerate() {
                let (args, after) = rest.split_at(n_args.min(rest.len()));
                rest = after;
                let at = keep + k + 1;
                push_entry(state, kept.then_some(at), args.len());
                // The entry, then its arguments' table, on top.
                ffi::lua_rawgeti(state, 2, ffi::lua_Integer::from(name));
                ffi::lua_rawseti(state, -3, 1);
                for (j, term) in args.iter().enumerate() {
                    push_term(state, *term, interner);
                    ffi::lua_rawseti(state, -2, (j + 1) as ffi::lua_Integer);
                }
                ffi::lua_rawseti(state, -2, 2);
                ffi::lua_rawseti(state, 1, at as ffi::lua_Integer);
            }
            // `run_job` returns the whole stack, of which lua_pcall keeps the first value.
            if new_record {
                ffi::lua_replace(state, 1);
                ffi::lua_settop(state, 1);
            } else {
                ffi::lua_settop(state, 0);
            }
        })?
    };
    Ok(match left {
        Value::Table(record) => Some(record),
        _ => None,
    })
}

/// Pushes the entry table for position `at`, then its arguments' table, with room for `n`
/// arguments: the ones the record (at index 3) holds for `at`, the arguments' table made anew
/// unless it holds exactly `n` (`1..=n`, nothing at `n + 1`), or two new ones; what is new is
/// recorded (up to [`MADE_ROOM`]). Two new ones, unrecorded, without a record (`at` None).
///
/// # Safety
/// `state` is in the protected job of [`move_situation`], with three free stack slots.
unsafe fn push_entry(state: *mut ffi::lua_State, at: Option<usize>, n: usize) {
    let Some(at) = at.filter(|&at| at <= MADE_ROOM) else {
        ffi::lua_createtable(state, 2, 0);
        ffi::lua_createtable(state, size_hint(n), 0);
        return;
    };
    let (entry_key, args_key) = (2 * at as ffi::lua_Integer - 1, 2 * at as ffi::lua_Integer);
    if ffi::lua_rawgeti(state, 3, entry_key) != ffi::LUA_TTABLE {
        ffi::lua_settop(state, -2);
        ffi::lua_createtable(state, 2, 0);
        ffi::lua_pushvalue(state, -1);
        ffi::lua_rawseti(state, 3, entry_key);
    }
    let fits = ffi::lua_rawgeti(state, 3, args_key) == ffi::LUA_TTABLE
        && (n == 0 || held(state, n))
        && !held(state, n + 1);
    if !fits {
        ffi::lua_settop(state, -2);
        ffi::lua_createtable(state, size_hint(n), 0);
        ffi::lua_pushvalue(state, -1);
        ffi::lua_rawseti(state, 3, args_key);
    }
}

/// Whether the table on top holds a value at `i`.
///
/// # Safety
/// A table is on top, with a free stack slot above it.
unsafe fn held(state: *mut ffi::lua_State, i: usize) -> bool {
    let held = ffi::lua_rawgeti(state, -1, i as ffi::lua_Integer) != ffi::LUA_TNIL;
    ffi::lua_settop(state, -2);
    held
}

/// Drops the entries of a situation table after `keep` (of `len`), the move back to an
/// ancestor: without a protected call (which cost about 1 100 instructions on LuaJIT, more
/// than the writes), since writing nil to a key the table holds allocates nothing. The record
/// keeps the entry tables, for the next move to write over.
fn truncate_situation(lua: &Lua, table: &Table, keep: usize, len: usize) -> mlua::Result<()> {
    super::build::on_table(lua, table, |raw| {
        let state = raw.state();
        // SAFETY: the table is on top with a free slot above it (`on_table`). lua_rawgeti
        // reads without a metamethod or an allocation; lua_rawseti writes nil only where the
        // read found a value, so the key is in the table (its array part or a node of its
        // hash part) and the write only stores (no new key, no resize, no write barrier for
        // nil): nothing can raise. An entry an axiom set to nil is nil already and is left so.
        unsafe {
            for i in (keep + 1..=len).rev() {
                let i = i as ffi::lua_Integer;
                let held = ffi::lua_rawgeti(state, -1, i) != ffi::LUA_TNIL;
                ffi::lua_settop(state, -2);
                if held {
                    ffi::lua_pushnil(state);
                    ffi::lua_rawseti(state, -2, i);
                }
            }
        }
        Ok(())
    })
}
