//! Differential memory-limit sweeps: random domains and programs (tests/differential/domain_gen.rs)
//! run on both backends with Lua's memory running out at random points of the call.
//!
//! For each case, a fresh state gives each backend's outcome without a limit, `Do` of the
//! case's first program and then of its second, and the first step of an iterator over the
//! first (`golog.solutions`), and how much Lua memory each allocated. In
//! another fresh state, each backend makes each call again and again under a memory limit
//! some bytes above what the state uses then: first bisecting to the smallest margin the call
//! succeeds within (64 bytes apart), then at [`DRAWN_MARGINS`] margins drawn evenly below it.
//! Each limited call must give its unlimited outcome or say memory ran out
//! ([`says_out_of_memory`]: `golog: ... not enough memory`; Lua's own `not enough memory`
//! only within [`EDGE`] bytes of the limit, where Lua may have no room to start the call:
//! README.md, Decisions), and leave every input as it was (the arguments, the declarations
//! and the tables they name). After the sweep, without a limit, each call must give its
//! unlimited outcome again: running out of memory left nothing behind (a half-kept
//! lowering, a state marked as inside an axiom). An iterator whose step ran out of memory
//! must give nil when called again (SPEC §15 rule 28).
//!
//! A case with a call that allocates more than [`HEAVY_BYTES`] without a limit is counted
//! and not swept (at most one case in 20 may be).
//!
//! The number of cases is `GOLOG_MEMORY_CASES` (default 300). Not run under the embedded
//! LuaJIT, which crashes under mlua's memory limit on its own (docs/luajit-memory-limit.md).

#[path = "differential/backends.rs"]
mod backends;
#[path = "differential/domain_gen.rs"]
mod domain_gen;
mod native_common;

use std::cell::Cell;

use backends::BothBackends;
use mlua::{Function, Table, Value};
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};

const CALLS_SOURCE: &str = include_str!("differential/memory_calls.lua");
const BACKENDS: [&str; 2] = ["reference", "native"];
/// The calls of a case, in memory_calls.lua's `calls`.
const CALL_NAMES: [&str; 3] = [
    "Do(CASE_PROGRAM)",
    "Do(CASE_PROGRAM2)",
    "golog.solutions(CASE_PROGRAM)'s first step",
];
/// The call in [`CALL_NAMES`] that steps an iterator.
const ITERATOR_STEP: usize = 2;
/// How far above what the state uses a call may fail with Lua's own `not enough memory`, per
/// backend. Both backends' functions are Lua functions (native's are api.lua's wrappers of
/// its C functions), and calling one may first grow Lua's stack, which the full collection
/// before each call shrank, before any `pcall` of golog catches anything: up to 1 087 bytes
/// seen on Lua 5.4, 1 528 on Lua 5.1 (without an emergency collection).
const EDGE: [usize; 2] = [2048, 2048];
const DEFAULT_CASES: u32 = 300;

fn case_count() -> u32 {
    std::env::var("GOLOG_MEMORY_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_CASES)
}

/// What one call gave.
#[derive(Clone, Debug, PartialEq)]
enum Outcome {
    /// The canonical text of the situation and flag.
    Ok(String),
    /// A `golog:` error's message.
    Error(String),
}

/// A state with both backends, the case's domain and memory_calls.lua's helpers.
struct CaseState {
    both: BothBackends,
    helpers: Table,
    calls: [Function; 3],
}

impl CaseState {
    fn new(source: &str) -> mlua::Result<CaseState> {
        let both = BothBackends::new(source)?;
        let helpers: Table = both
            .lua
            .load(CALLS_SOURCE)
            .set_name("@tests/differential/memory_calls.lua")
            .call((&both.reference, &both.native, &both.canon))?;
        let list: Table = helpers.get("calls")?;
        let calls = [list.get(1)?, list.get(2)?, list.get(3)?];
        Ok(CaseState {
            both,
            helpers,
            calls,
        })
    }

    fn use_backend(&self, backend: &str) -> mlua::Result<()> {
        self.helpers.get::<Function>("use")?.call(backend)
    }

    fn inputs(&self) -> mlua::Result<String> {
        self.helpers.get::<Function>("inputs")?.call(())
    }

    /// The outcome of a call that returned `(ok, a, b)`, made without a limit.
    fn outcome(&self, (ok, a, b): (bool, Value, Value)) -> Result<Outcome, String> {
        if ok {
            let text: String = self
                .helpers
                .get::<Function>("result")
                .and_then(|f| f.call((a, b)))
                .map_err(|e| e.to_string())?;
            return Ok(Outcome::Ok(text));
        }
        match a {
            Value::String(s) => Ok(Outcome::Error(s.to_string_lossy())),
            other => Err(format!("an error that is not a string: {other:?}")),
        }
    }

    /// Call `call` of `backend` without a limit.
    fn unlimited(&self, backend: &str, call: usize) -> Result<Outcome, String> {
        self.use_backend(backend).map_err(|e| e.to_string())?;
        let result = self.calls[call]
            .call::<(bool, Value, Value)>(())
            .map_err(|e| e.to_string())?;
        self.outcome(result)
    }
}

/// Counts across the run, so that a sweep that never reached one side would be noticed.
#[derive(Default)]
struct Coverage {
    cases: Cell<u64>,
    /// Cases skipped because the reference ran out of host stack without a limit.
    inconclusive: Cell<u64>,
    /// Cases not swept because a call allocated more than [`HEAVY_BYTES`] without a limit.
    heavy: Cell<u64>,
    /// Limited calls per backend (reference, native): that gave the unlimited outcome, that
    /// ran out of memory, and that could not start.
    same: [Cell<u64>; 2],
    out_of_memory: [Cell<u64>; 2],
    not_started: [Cell<u64>; 2],
}

fn bump(counter: &Cell<u64>) {
    counter.set(counter.get() + 1);
}

/// Whether `message` says memory ran out, as a call of the backend numbered `backend` that
/// ran out `margin` bytes above what the state used may say it. Lua's own `not enough memory`
/// counts within [`EDGE`], and anywhere on Lua 5.1, which has no emergency collection: there
/// raising the message at the caller's position (`error(message, 2)` makes a new string) can
/// itself run out while the failed call's garbage is still uncollected. The reference may also say
/// `golog: host stack exhausted` (SPEC §15 rule 29; inside an axiom, after the axiom's
/// prefix): a C function of Lua's library that finds
/// no room to grow the stack raises "stack overflow" (`table.sort` on Lua 5.1, whose
/// `lua_checkstack` in mlua's vendored copy fails without raising when memory runs out).
fn says_out_of_memory(message: &str, backend: usize, margin: usize) -> bool {
    (message.starts_with("golog: ")
        && message.ends_with("not enough memory")
        && !message.contains("internal error"))
        || (message == "not enough memory" && (margin < EDGE[backend] || cfg!(feature = "lua51")))
        || (BACKENDS[backend] == "reference"
            && message.starts_with("golog: ")
            && message.ends_with("golog: host stack exhausted"))
}

/// How a call under a limit ended, once checked.
#[derive(Clone, Copy, PartialEq)]
enum Limited {
    /// As without a limit.
    Same,
    /// With `not enough memory`.
    OutOfMemory,
    /// Lua had no room to call it at all.
    NotStarted,
}

impl CaseState {
    /// Runs `call` of `backend` (numbered `b`) under a limit `margin` bytes above what the
    /// state uses after a full collection, and checks it against `want` (the unlimited
    /// outcome) and its inputs against what they were before.
    fn limited(
        &self,
        b: usize,
        call: usize,
        margin: usize,
        want: &Outcome,
    ) -> Result<Limited, String> {
        let lua = &self.both.lua;
        let place = format!("{} {} within {margin} bytes", BACKENDS[b], CALL_NAMES[call]);
        let harness = |e: mlua::Error| format!("{place}: the harness failed: {e}");
        self.use_backend(BACKENDS[b]).map_err(harness)?;
        let before = self.inputs().map_err(harness)?;
        let result = native_common::under_limit(lua, margin, || {
            self.calls[call].call::<(bool, Value, Value)>(())
        })
        .map_err(harness)?;
        let result = match result {
            Ok(result) => result,
            // mlua's call or `pcall` itself had no room: nothing of golog ran.
            Err(mlua::Error::MemoryError(_)) => return Ok(Limited::NotStarted),
            Err(e) => return Err(format!("{place}: {e}")),
        };
        let got = self.outcome(result).map_err(|e| format!("{place}: {e}"))?;
        let ended = match &got {
            _ if got == *want => Limited::Same,
            Outcome::Error(m) if says_out_of_memory(m, b, margin) => Limited::OutOfMemory,
            _ => return Err(format!("{place}: {got:?}, without a limit {want:?}")),
        };
        if call == ITERATOR_STEP && ended == Limited::OutOfMemory {
            let again: String = self
                .helpers
                .get::<Function>("after_error")
                .and_then(|f| f.call(()))
                .map_err(harness)?;
            if again != "nil" && again != "no iterator" {
                return Err(format!(
                    "{place}: after its step ran out of memory, the iterator gave {again}"
                ));
            }
        }
        let after = self.inputs().map_err(harness)?;
        if after != before {
            return Err(format!(
                "{place}: an input changed\n  before: {before}\n  after:  {after}"
            ));
        }
        Ok(ended)
    }
}

/// What the sweep of one call needs: its unlimited outcome, and how many bytes of Lua memory
/// it allocated in a fresh state with the collector stopped (an upper bound of what it needs).
struct Expected {
    outcome: Outcome,
    allocated: usize,
}

fn check_case(
    choices: &[u16],
    fractions: &[u32],
    coverage: &Coverage,
) -> Result<(), TestCaseError> {
    bump(&coverage.cases);
    let mut chooser = domain_gen::Chooser::new(choices);
    let source = format!("require \"golog\"\n{}", domain_gen::generate(&mut chooser));
    let fail = |what: String| TestCaseError::fail(format!("{what}\n--- domain ---\n{source}"));
    let harness = |e: mlua::Error| fail(format!("the harness failed: {e}"));

    let fresh = CaseState::new(&source).map_err(harness)?;
    let mut expected = Vec::new();
    for backend in BACKENDS {
        for call in 0..CALL_NAMES.len() {
            let lua = &fresh.both.lua;
            lua.gc_collect().map_err(harness)?;
            lua.gc_stop();
            let used = lua.used_memory();
            let outcome = fresh.unlimited(backend, call).map_err(&fail)?;
            let allocated = lua.used_memory().saturating_sub(used);
            lua.gc_restart();
            if matches!(&outcome, Outcome::Error(m) if m.contains("host stack exhausted")) {
                bump(&coverage.inconclusive);
                return Ok(());
            }
            expected.push(Expected { outcome, allocated });
        }
    }
    drop(fresh);
    if expected.iter().any(|e| e.allocated > HEAVY_BYTES) {
        bump(&coverage.heavy);
        return Ok(());
    }

    // Each call in turn: the smallest margin it succeeds within (bisected to 64 bytes), then
    // margins drawn evenly below that, every attempt checked.
    let state = CaseState::new(&source).map_err(harness)?;
    for b in 0..BACKENDS.len() {
        for call in 0..CALL_NAMES.len() {
            let want = &expected[b * CALL_NAMES.len() + call];
            let attempt = |margin: usize| -> Result<Limited, TestCaseError> {
                let ended = state
                    .limited(b, call, margin, &want.outcome)
                    .map_err(&fail)?;
                bump(match ended {
                    Limited::Same => &coverage.same[b],
                    Limited::OutOfMemory => &coverage.out_of_memory[b],
                    Limited::NotStarted => &coverage.not_started[b],
                });
                Ok(ended)
            };
            let mut enough = want.allocated + 1024;
            while attempt(enough)? != Limited::Same {
                if enough > 64 * want.allocated + (1 << 20) {
                    return Err(fail(format!(
                        "{} {} fails within {enough} bytes, and allocated {} without a limit",
                        BACKENDS[b], CALL_NAMES[call], want.allocated
                    )));
                }
                enough *= 2;
            }
            let mut short = 0;
            while enough - short > 64 {
                let mid = short + (enough - short) / 2;
                if attempt(mid)? == Limited::Same {
                    enough = mid;
                } else {
                    short = mid;
                }
            }
            for &fraction in fractions {
                attempt(((enough as u64 * fraction as u64) >> 32) as usize)?;
            }
        }
    }
    for (b, backend) in BACKENDS.iter().enumerate() {
        for (call, name) in CALL_NAMES.iter().enumerate() {
            let want = &expected[b * CALL_NAMES.len() + call].outcome;
            let got = state.unlimited(backend, call).map_err(&fail)?;
            if got != *want {
                return Err(fail(format!(
                    "{backend} {name} after the sweep: {got:?}, in a fresh state {want:?}"
                )));
            }
        }
    }
    Ok(())
}

/// How many margins each call gets below the smallest that suffices.
const DRAWN_MARGINS: usize = 8;

/// A case with a call that allocates more than this without a limit is not swept: each of
/// the some 30 limited attempts of its sweep runs the whole call again. One such case (the
/// reference's `Do` allocating 552 MB in a search of 158 steps) took 78 s of a CI run alone.
/// They are counted, and must stay a small share of the cases.
const HEAVY_BYTES: usize = 32 << 20;

#[test]
fn both_backends_survive_memory_running_out_anywhere() {
    let config = Config {
        cases: case_count(),
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let coverage = Coverage::default();
    let strategy = (vec(any::<u16>(), 0..500), vec(any::<u32>(), DRAWN_MARGINS));
    let result = runner.run(&strategy, |(choices, fractions)| {
        check_case(&choices, &fractions, &coverage)
    });
    if let Err(error) = result {
        panic!("differential_memory: {error}");
    }
    for (b, backend) in BACKENDS.iter().enumerate() {
        let (same, oom, not_started) = (
            coverage.same[b].get(),
            coverage.out_of_memory[b].get(),
            coverage.not_started[b].get(),
        );
        println!(
            "differential_memory: {backend}: {same} limited calls gave the unlimited outcome, \
             {oom} ran out of memory, {not_started} could not start"
        );
        assert!(
            same > 0 && oom * 10 >= same + oom,
            "{backend}: the margins missed one side: {same} same, {oom} out of memory"
        );
    }
    let (cases, heavy) = (coverage.cases.get(), coverage.heavy.get());
    println!(
        "differential_memory: {cases} cases, {} skipped (the reference ran out of host stack), \
         {heavy} not swept (a call allocated more than {} MiB)",
        coverage.inconclusive.get(),
        HEAVY_BYTES >> 20
    );
    assert!(
        heavy * 20 <= cases,
        "differential_memory: {heavy} of {cases} cases were too heavy to sweep"
    );
}
