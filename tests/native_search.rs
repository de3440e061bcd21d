//! The search: Vanilla Golog's order (SPEC §9), the failure diagnostic, max_steps counted as
//! rule 25, max_depth as rule 26, solutions as a resumable search (rule 28), deep recursion.

mod native_common;
use native_common::*;

#[test]
fn elevator_first_execution_is_the_papers_trace() -> mlua::Result<()> {
    let lua = elevator()?;
    let (trace, failure) = run_do(&lua, r#"{{"proc_control"}}"#)?;
    assert_eq!(
        trace,
        "down(3) turnoff(3) open close up(5) turnoff(5) open close down(0) open"
    );
    assert!(!failure);
    Ok(())
}

#[test]
fn solutions_follow_the_search_order_then_stop() -> mlua::Result<()> {
    let lua = elevator()?;
    let traces: Vec<String> = eval(
        &lua,
        r#"local all = {}
           local next_s = require("golog").solutions({{"proc_control"}}, {})
           for s in next_s do all[#all + 1] = trace(s) end
           assert(next_s() == nil and next_s() == nil)
           return all"#,
    )?;
    assert_eq!(
        traces,
        vec![
            "down(3) turnoff(3) open close up(5) turnoff(5) open close down(0) open",
            "up(5) turnoff(5) open close down(3) turnoff(3) open close down(0) open",
        ]
    );
    let branches: Vec<String> = eval(
        &lua,
        r##"local all = {}
           for s in require("golog").solutions({{"#", {"open"}, {{"close"}, {"open"}}, {}}}, {}) do
             all[#all + 1] = trace(s)
           end
           return all"##,
    )?;
    assert_eq!(branches, vec!["open", "close open", ""]);
    Ok(())
}

#[test]
fn star_tries_zero_iterations_first_and_each_iteration_must_act() -> mlua::Result<()> {
    let lua = elevator()?;
    let traces: Vec<String> = eval(
        &lua,
        r#"local all = {}
           for s in require("golog").solutions({{"star", {"open"}}}, {}, {max_steps = 3}) do
             all[#all + 1] = trace(s)
             if #all == 3 then break end
           end
           return all"#,
    )?;
    assert_eq!(traces, vec!["", "open", "open open"]);
    let (trace, failure) = run_do(&lua, r#"{{"star", {"?", true}}, {"?", false}}"#)?;
    assert_eq!((trace.as_str(), failure), ("", true));
    Ok(())
}

#[test]
fn pi_and_if_witnesses_come_in_value_order() -> mlua::Result<()> {
    let lua = elevator()?;
    let traces: Vec<String> = eval(
        &lua,
        r#"local all = {}
           local p = {{"pi", {"n"}, {{"?", {"on", {"n"}}}, {"turnoff", {"n"}}}}}
           for s in require("golog").solutions(p, {}) do all[#all + 1] = trace(s) end
           local q = {{"if", {"some", {"n"}, {"on", {"n"}}}, {"turnoff", {"n"}}, {"open"}}}
           for s in require("golog").solutions(q, {}) do all[#all + 1] = trace(s) end
           return all"#,
    )?;
    assert_eq!(
        traces,
        vec!["turnoff(3)", "turnoff(5)", "turnoff(3)", "turnoff(5)"]
    );
    Ok(())
}

#[test]
fn failure_returns_the_longest_situation_reached_first() -> mlua::Result<()> {
    let lua = elevator()?;
    let (trace, failure) = run_do(
        &lua,
        r##"{{"open"}, {"#", {{"up", {"9"}}, {"?", false}}, {{"close"}, {"open"}, {"?", false}}, {{"open"}, {"close"}, {"?", false}}}}"##,
    )?;
    assert_eq!((trace.as_str(), failure), ("open close open", true));
    let (trace, failure) = run_do(&lua, r#"{{"?", false}}"#)?;
    assert_eq!((trace.as_str(), failure), ("", true));
    Ok(())
}

/// The longest situation is kept when a backtrack drops its nodes (the search keeps only
/// its current path and its choice points): its actions are copied out, sharing an earlier
/// copy's prefix of the same nodes, and the situation given to `Do` comes first.
#[test]
fn failure_returns_the_longest_situation_after_its_nodes_were_dropped() -> mlua::Result<()> {
    let lua = elevator()?;
    // Inner choice: `open` (depth 3) is the longest, dropped when the inner choice takes
    // its second branch; `up(9) close` (depth 4) then is, dropped with the first `close`
    // when the outer choice takes its second branch, which fails at once. The copy keeps
    // `open close` (the same nodes) and not the dropped `open` at depth 3.
    let program = r##"{{"#", {{"close"}, {"#", {{"open"}, {"?", false}}, {{"up", {"9"}}, {"close"}, {"?", false}}}}, {{"?", false}}}}"##;
    let (trace, failure): (String, bool) = eval(
        &lua,
        &format!("local s, f = Do({program}, {{{{\"open\", {{}}}}}}) return trace(s), f"),
    )?;
    assert_eq!((trace.as_str(), failure), ("open close up(9) close", true));
    // Equally long situations: the first one reached stays the answer after both are dropped.
    let (trace, failure) = run_do(
        &lua,
        r##"{{"#", {{"#", {{"close"}, {"?", false}}, {{"open"}, {"?", false}}}}, {{"?", false}}}}"##,
    )?;
    assert_eq!((trace.as_str(), failure), ("close", true));
    Ok(())
}

#[test]
fn max_steps_counts_every_reach_of_an_action() -> mlua::Result<()> {
    let lua = elevator()?;
    let (n, failure): (usize, bool) = eval(
        &lua,
        r#"local s, f = Do({{"proc_control"}}, {}, {max_steps = 11}) return #s, f"#,
    )?;
    assert_eq!((n, failure), (10, false));
    let message = error_of(&lua, r#"Do({{"proc_control"}}, {}, {max_steps = 10})"#);
    assert!(message.contains("max_steps (10) exhausted"), "{message}");
    let count: usize = eval(
        &lua,
        r#"local n = 0
           for s in require("golog").solutions({{"proc_control"}}, {}, {max_steps = 24}) do n = n + 1 end
           return n"#,
    )?;
    assert_eq!(count, 2);
    let message = error_of(
        &lua,
        r#"for s in require("golog").solutions({{"proc_control"}}, {}, {max_steps = 23}) do end"#,
    );
    assert!(message.contains("max_steps (23) exhausted"), "{message}");
    Ok(())
}

#[test]
fn an_iterator_returns_nil_after_an_error() -> mlua::Result<()> {
    let lua = elevator()?;
    let after: bool = eval(
        &lua,
        r#"local it = require("golog").solutions({{"proc_control"}}, {}, {max_steps = 11})
           assert(it() ~= nil)
           assert(not pcall(it))
           return it() == nil"#,
    )?;
    assert!(after);
    Ok(())
}

#[test]
fn max_depth_limits_nested_calls() -> mlua::Result<()> {
    let lua = elevator()?;
    let (n, _): (usize, bool) = eval(
        &lua,
        r#"local s, f = Do({{"proc_control"}}, {}, {max_depth = 3}) return #s, f"#,
    )?;
    assert_eq!(n, 10);
    let message = error_of(&lua, r#"Do({{"proc_control"}}, {}, {max_depth = 2})"#);
    assert!(message.contains("max_depth (2) exceeded"), "{message}");
    Ok(())
}

const COUNTER: &str = r#"
D_fluents.count = true
D_act.tick = true
D_proc.proc_rec = true
count = {name = "count", arity = 1, initially = {{0}}}
function count.tick(prev) return {{prev[1][1] + 1}} end
tick = {name = "tick"}
function tick.Poss() return true end
"#;

#[test]
fn a_procedure_recursing_100_000_times_runs() -> mlua::Result<()> {
    let lua = elevator()?;
    lua.load(COUNTER).exec()?;
    lua.load(r#"proc_rec = {name = "rec", {}, {{"if", {"count", {100000}}, {}, {{"tick"}, {"proc_rec"}}}}}"#).exec()?;
    let (n, failure): (usize, bool) = eval(
        &lua,
        r#"local s, f = Do({{"proc_rec"}}, {}, {max_depth = 200000}) return #s, f"#,
    )?;
    assert_eq!((n, failure), (100_000, false));
    let message = error_of(&lua, r#"Do({{"proc_rec"}}, {})"#);
    assert!(message.contains("max_depth (1000) exceeded"), "{message}");
    // Stopped 50 000 calls deep: the abandoned continuation is dropped without recursing.
    let message = error_of(&lua, r#"Do({{"proc_rec"}}, {}, {max_depth = 50000})"#);
    assert!(message.contains("max_depth (50000) exceeded"), "{message}");
    Ok(())
}

#[test]
fn a_program_nested_100_000_statements_deep_is_refused_cleanly() -> mlua::Result<()> {
    let lua = elevator()?;
    let message = error_of(
        &lua,
        r##"local p = {"open"} for i = 1, 100000 do p = {"#", p} end Do(p, {})"##,
    );
    assert!(message.contains("nest more than 200 deep"), "{message}");
    Ok(())
}

#[test]
fn do_inside_an_axiom_is_refused() -> mlua::Result<()> {
    let lua = elevator()?;
    lua.load(r#"function open.Poss() Do({}, {}) return true end"#)
        .exec()?;
    let message = error_of(&lua, r#"Do({{"open"}}, {})"#);
    assert!(message.contains("golog: open.Poss(): "), "{message}");
    assert!(
        message.contains("golog: Do called from inside an axiom"),
        "{message}"
    );
    lua.load(r#"function open.Poss() return true end"#).exec()?;
    let (trace, _) = run_do(&lua, r#"{{"open"}}"#)?;
    assert_eq!(trace, "open");
    Ok(())
}

#[test]
fn terms_come_back_exactly_as_given() -> mlua::Result<()> {
    let lua = elevator()?;
    lua.load(r#"function open.Poss(x) return true end"#)
        .exec()?;
    let kinds: (String, String) = eval(
        &lua,
        r#"local s = Do({{"open", {3.0}}}, {{"open", {3}}})
           return math.type(s[1][2][1]), math.type(s[2][2][1])"#,
    )?;
    assert_eq!(kinds, ("integer".to_string(), "float".to_string()));
    Ok(())
}
