//! The reads a lowering makes of Lua tables, recorded while `Do` or `solutions` lowers, so
//! that a later call with the same program and env can check in one pass that nothing it
//! read has changed, and reuse the lowering (SPEC §2 re-reads the domain at every call).
//!
//! In: each raw read (`rawget`, raw length, a `next` walk) and each ordinary read of `env`
//! that `lower/` makes while a [`Recording`] is active. Out: the list of [`Read`]s, each
//! with what it saw. Invariant: every table read `lower/` makes during `read_domain`,
//! `lower_program` and `lower_bodies` goes through the reading functions of `lower/read.rs` (`raw`, `raw_field`,
//! `raw_len`, `raw_pairs`, `env_get`), which [`note`] each read, so the log is complete: when
//! every read gives again what it gave, the lowering would be the same.

use std::cell::RefCell;

use mlua::{Table, Value};

/// A key of a raw read.
pub enum Key {
    Int(usize),
    Str(Vec<u8>),
    Value(Value),
}

/// One read and what it saw.
pub enum Read {
    /// `rawget(table, key)` gave the value.
    Get(Table, Key, Value),
    /// `rawget(table, key)` gave a table; which one does not matter (it is read again).
    AnyTable(Table, Key),
    /// The raw length of the table.
    Len(Table, usize),
    /// The number of keys `next` finds in the table (their values are `Get`s).
    Count(Table, usize),
    /// `env[name]`, ordinary indexing, gave the value (`name`: a Lua string's bytes).
    Env(Vec<u8>, Value),
}

/// The most reads one recording keeps. Each holds up to three Lua references, and Lua 5.1
/// and LuaJIT cap the references a C function may hold at about 8000; a lowering that
/// reads more is not kept (a program that large costs its lowering anyway).
pub const MAX_READS: usize = 1500;

/// The largest list [`recycle`] keeps for the next recording: a program's reads (tens) and a
/// small domain's (hundreds), 104 bytes each.
const MAX_SPARE: usize = 1024;

/// The reads of the recording in progress; `None` inside once it went past [`MAX_READS`].
struct Log {
    reads: Option<Vec<Read>>,
}

thread_local! {
    static LOG: RefCell<Option<Log>> = const { RefCell::new(None) };
    /// An empty list with room, from a finished recording, for the next one (see [`recycle`]).
    static SPARE: RefCell<Vec<Read>> = const { RefCell::new(Vec::new()) };
}

/// Notes a read if a recording is active; `read` builds it only then.
pub fn note(read: impl FnOnce() -> Read) {
    LOG.with(|log| {
        if let Some(Log { reads }) = log.borrow_mut().as_mut() {
            match reads {
                Some(list) if list.len() < MAX_READS => list.push(read()),
                // Past the limit: the references are released now, not at the end.
                Some(_) => *reads = None,
                None => {}
            }
        }
    });
}

/// Records the reads made until [`Recording::finish`] or until dropped (then discarded).
/// One recording at a time; starting one inside another keeps the outer one's reads apart.
pub struct Recording {
    outer: Option<Log>,
}

impl Recording {
    pub fn start() -> Recording {
        let list = SPARE.with(|spare| std::mem::take(&mut *spare.borrow_mut()));
        let outer = LOG.with(|log| log.borrow_mut().replace(Log { reads: Some(list) }));
        Recording { outer }
    }

    /// How many reads were made since the start: where the next one goes in the list
    /// [`Recording::finish`] gives (so that a caller can split that list by the part of the
    /// lowering that made each read).
    pub fn mark(&self) -> usize {
        LOG.with(|log| {
            log.borrow()
                .as_ref()
                .and_then(|log| log.reads.as_ref())
                .map_or(0, Vec::len)
        })
    }

    /// The reads made since the start, or `None` when there were more than [`MAX_READS`].
    pub fn finish(self) -> Option<Vec<Read>> {
        LOG.with(|log| log.borrow_mut().take())
            .and_then(|log| log.reads)
    }
}

impl Drop for Recording {
    fn drop(&mut self) {
        let outer = self.outer.take();
        LOG.with(|log| *log.borrow_mut() = outer);
    }
}

/// Gives a finished recording's list back, emptied, for the next recording to fill. A
/// lowering of a small program on a kept domain makes about 30 reads; growing a new list to
/// hold them, or making one with room, took 11 000 to 14 000 instructions of such a call (the
/// allocator's path for blocks of kilobytes, in a heap that Lua's garbage keeps busy).
pub fn recycle(mut list: Vec<Read>) {
    list.clear();
    if list.capacity() <= MAX_SPARE {
        SPARE.with(|spare| *spare.borrow_mut() = list);
    }
}

/// Runs `f` without recording its reads (the situation `s`, read at every call anyway).
pub fn unrecorded<R>(f: impl FnOnce() -> R) -> R {
    let saved = LOG.with(|log| log.borrow_mut().take());
    let result = f();
    LOG.with(|log| *log.borrow_mut() = saved);
    result
}
