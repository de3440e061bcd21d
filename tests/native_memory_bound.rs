//! A backtracking search holds memory for the nodes it can still reach, not for every node
//! it visited: a robot's search may try millions of actions in a few hundred MiB.
//!
//! In: a domain where `step(x, y)` is possible for every pair of N digits and a test after
//! it always fails, so the search visits N² nodes, each with an edit of a fluent the test
//! reads, and backtracks from every one. Out: the growth of this process's peak resident
//! memory (`VmHWM` in `/proc/self/status`, Linux only) over the whole search, against a
//! bound far below what keeping every node took (38 MiB for N = 400 in a stock lua5.4
//! process before the search dropped them). The only test in its binary, so that no other
//! test's memory counts.

#![cfg(target_os = "linux")]

mod native_common;

use mlua::{Lua, Result};

const DOMAIN: &str = r#"
require "golog"
D_fluents = Set{"count", "digit"}
D_act = Set{"step"}
D_proc = Set{}
count = {name = "count", arity = 1, initially = {{0}}}
function count.step(x, y, prev) return {{x * 1000 + y}} end
digit = {name = "digit", arity = 1, initially = {}}
for i = 1, N do digit.initially[i] = {i} end
step = {name = "step", Poss = function(x, y, s) return true end}
program = {{"pi", {"x"}, {{"?", {"digit", {"x"}}},
  {"pi", {"y"}, {{"?", {"digit", {"y"}}}, {"step", {"x", "y"}}, {"?", {"count", {-1}}}}}}}}
"#;

/// The process's peak resident memory so far, in KiB.
fn peak_kib() -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status");
    let line = status
        .lines()
        .find(|l| l.starts_with("VmHWM:"))
        .expect("a VmHWM line");
    line.split_whitespace()
        .nth(1)
        .and_then(|kib| kib.parse().ok())
        .expect("VmHWM in KiB")
}

/// Runs the search over `n` digits: its failure flag and the trace of its `s2`.
fn search(lua: &Lua, n: u32) -> Result<(bool, String)> {
    lua.globals().set("N", n)?;
    lua.load(DOMAIN).exec()?;
    lua.load(native_common::TRACE).exec()?;
    lua.load("local s, failure = Do(program, {}) return failure, trace(s)")
        .eval()
}

#[test]
fn a_search_that_backtracks_from_160_000_nodes_stays_small() -> Result<()> {
    let lua = native_common::lua()?;
    // Warm-up: the module, the lowering and the allocator's first arenas.
    assert_eq!(search(&lua, 20)?, (true, "step(1,1)".to_string()));
    let before = peak_kib();
    // The longest situation is the first one reached; every step is dropped on backtracking.
    assert_eq!(search(&lua, 400)?, (true, "step(1,1)".to_string()));
    let grown = peak_kib().saturating_sub(before);
    println!("peak resident memory grew by {grown} KiB over 160 000 visited nodes");
    assert!(
        grown < 8 * 1024,
        "peak resident memory grew by {grown} KiB: the search keeps the nodes it left"
    );
    Ok(())
}
