//! Differential property tests: the reference and the native backend give the same results.
//!
//! In: random domains and programs (tests/differential/domain_gen.rs), written as Lua source
//! in the paper's format. Each case runs in one fresh embedded Lua state holding both
//! backends: `Do` from three situations, then `Do` of a second program (which native lowers on
//! the domain lowering the first kept), the first executions of `golog.solutions`, `holds`
//! on random formulas and `has_fval` on random atoms, each on the reference and on native
//! (tests/differential/harness.lua). Out: a failure when any pair of outcomes differs (the
//! situation and flag compared deeply, with exact number subtypes), when an error is not a
//! `golog:` string, or when an input was modified. A failing case is shrunk and printed as a
//! runnable domain file.
//!
//! The number of cases is `PROPTEST_CASES` (default 1500, a few minutes in CI);
//! `PROPTEST_CASES=100000 cargo test --release --test differential` runs a long campaign.

#[path = "differential/backends.rs"]
mod backends;
#[path = "differential/domain_gen.rs"]
mod domain_gen;

use std::cell::Cell;

use mlua::Table;
use proptest::collection::vec;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};

const HARNESS_SOURCE: &str = include_str!("differential/harness.lua");
const DEFAULT_CASES: u32 = 1500;
/// How many executions of `golog.solutions` each case compares.
const N_SOLUTIONS: u32 = 4;

fn case_count() -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(DEFAULT_CASES)
}

/// One compared call: its label and the two outcomes.
struct Row {
    label: String,
    reference: String,
    native: String,
    reference_detail: String,
    native_detail: String,
}

/// Runs a generated domain file on both backends, each call inside a coroutine when
/// `in_coroutine` says so; returns every compared call.
fn run_both(source: &str, in_coroutine: bool) -> mlua::Result<Vec<Row>> {
    let both = backends::BothBackends::new(source)?;
    let rows: Table = both
        .lua
        .load(HARNESS_SOURCE)
        .set_name("@tests/differential/harness.lua")
        .call((
            both.reference,
            both.native,
            N_SOLUTIONS,
            both.canon,
            in_coroutine,
        ))?;
    let mut result = Vec::new();
    for row in rows.sequence_values::<Table>() {
        let row = row?;
        result.push(Row {
            label: row.get(1)?,
            reference: row.get(2)?,
            native: row.get(3)?,
            reference_detail: row.get(4)?,
            native_detail: row.get(5)?,
        });
    }
    Ok(result)
}

/// Counts, across the run, how many `Do` calls succeeded on both backends, so that a
/// generator that only ever produced errors would be noticed.
struct Coverage {
    do_calls: Cell<u64>,
    do_ok: Cell<u64>,
    /// Second programs that ran to an outcome on both backends after a first `Do` that
    /// succeeded: on native, lowered on the kept domain lowering.
    second_on_domain: Cell<u64>,
    /// Cases whose calls ran inside a coroutine (the reference's own-coroutine path).
    in_coroutine: Cell<u64>,
    /// Cases generated so far, and the number of the first that failed (before shrinking).
    cases_run: Cell<u64>,
    first_failure: Cell<Option<u64>>,
}

fn check_case(choices: &[u16], coverage: &Coverage) -> Result<(), TestCaseError> {
    coverage.cases_run.set(coverage.cases_run.get() + 1);
    let result = compare_backends(choices, coverage);
    if result.is_err() && coverage.first_failure.get().is_none() {
        coverage.first_failure.set(Some(coverage.cases_run.get()));
    }
    result
}

fn compare_backends(choices: &[u16], coverage: &Coverage) -> Result<(), TestCaseError> {
    let mut chooser = domain_gen::Chooser::new(choices);
    let source = format!("require \"golog\"\n{}", domain_gen::generate(&mut chooser));
    if let Ok(dir) = std::env::var("GOLOG_DIFF_DUMP") {
        // For debugging the generator: every case as a file, newest last.
        let n = std::fs::read_dir(&dir).map(|d| d.count()).unwrap_or(0);
        let _ = std::fs::write(format!("{dir}/case-{n:06}.lua"), &source);
    }
    // Half the cases (by their first choice) run every call inside a coroutine.
    let in_coroutine = choices.first().is_some_and(|c| c % 2 == 1);
    if in_coroutine {
        coverage.in_coroutine.set(coverage.in_coroutine.get() + 1);
    }
    let mode = if in_coroutine {
        "every call inside a coroutine"
    } else {
        "every call from the main thread"
    };
    let rows = run_both(&source, in_coroutine).map_err(|e| {
        TestCaseError::fail(format!(
            "the harness failed: {e}\n--- {mode}; domain ---\n{source}"
        ))
    })?;
    let mut first_ok = false;
    for row in &rows {
        if row.label.starts_with("Do(CASE_PROGRAM, situation 1") {
            first_ok = row.native.starts_with("ok ");
        }
        if row.label.starts_with("Do(CASE_PROGRAM2") && first_ok && row.native.starts_with("ok ") {
            let n = coverage.second_on_domain.get();
            coverage.second_on_domain.set(n + 1);
        }
        if row.label.starts_with("Do(") {
            coverage.do_calls.set(coverage.do_calls.get() + 1);
            if row.reference.starts_with("ok ") && row.native.starts_with("ok ") {
                coverage.do_ok.set(coverage.do_ok.get() + 1);
            }
        }
        let inconclusive = row.reference == "INCONCLUSIVE";
        let bad = row.reference.starts_with("BAD") || row.native.starts_with("BAD");
        if bad || (!inconclusive && row.reference != row.native) {
            return Err(TestCaseError::fail(format!(
                "{}\n  reference: {} {}\n  native:    {} {}\n--- {mode}; domain (runnable) ---\n{source}",
                row.label, row.reference, row.reference_detail, row.native, row.native_detail
            )));
        }
    }
    Ok(())
}

#[test]
fn reference_and_native_agree_on_random_domains() {
    let config = Config {
        cases: case_count(),
        failure_persistence: None,
        ..Config::default()
    };
    let mut runner = TestRunner::new(config);
    let coverage = Coverage {
        do_calls: Cell::new(0),
        do_ok: Cell::new(0),
        second_on_domain: Cell::new(0),
        in_coroutine: Cell::new(0),
        cases_run: Cell::new(0),
        first_failure: Cell::new(None),
    };
    let result = runner.run(&vec(any::<u16>(), 0..500), |choices| {
        check_case(&choices, &coverage)
    });
    if let Err(error) = result {
        let first = coverage.first_failure.get().unwrap_or(0);
        panic!("differential: case {first} was the first to fail (then shrunk)\n{error}");
    }
    let (calls, ok) = (coverage.do_calls.get(), coverage.do_ok.get());
    let (cases, second) = (coverage.cases_run.get(), coverage.second_on_domain.get());
    println!("differential: {calls} Do calls compared, {ok} succeeded on both backends");
    println!("differential: {second} of {cases} second programs succeeded after a first that did");
    assert!(
        calls > 0 && ok * 5 >= calls,
        "the generator is degenerate: only {ok} of {calls} Do calls succeeded"
    );
    assert!(
        second * 10 >= cases,
        "too few second programs ran on a kept domain lowering: {second} of {cases}"
    );
    let in_coroutine = coverage.in_coroutine.get();
    println!("differential: {in_coroutine} of {cases} cases ran inside a coroutine");
    assert!(
        in_coroutine * 10 >= cases,
        "too few cases ran inside a coroutine: {in_coroutine} of {cases}"
    );
}

/// The generator itself: the same choices give the same domain, and the empty choice
/// sequence gives the simplest one, which both backends accept.
#[test]
fn generator_is_deterministic_and_shrinks_to_a_valid_case() {
    let choices: Vec<u16> = (0..300).map(|i| (i * 7919 % 65521) as u16).collect();
    let first = domain_gen::generate(&mut domain_gen::Chooser::new(&choices));
    let second = domain_gen::generate(&mut domain_gen::Chooser::new(&choices));
    assert_eq!(first, second);
    let simplest = domain_gen::generate(&mut domain_gen::Chooser::new(&[]));
    let rows = run_both(&format!("require \"golog\"\n{simplest}"), false).expect("harness runs");
    let do_row = rows
        .iter()
        .find(|r| r.label.starts_with("Do("))
        .expect("a Do row");
    assert!(
        do_row.reference.starts_with("ok ") && do_row.reference == do_row.native,
        "simplest case: {} vs {}\n{simplest}",
        do_row.reference,
        do_row.native
    );
}
