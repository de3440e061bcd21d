//! Fluents: values progressed along the situation tree, each effect axiom called once per
//! node (linear in the run), lazily (rule 20), with a fresh `prev` (rule 21), and helpers
//! inside axioms answered from the native state.

mod native_common;
use native_common::*;

fn effect_calls(floors: u32) -> mlua::Result<u64> {
    let lua = elevator_floors(floors)?;
    let (n, failure, calls): (usize, bool, u64) = eval(
        &lua,
        r#"local s, f = Do({{"proc_control"}}, {}) return #s, f, calls"#,
    )?;
    assert_eq!((n, failure), (4 * floors as usize + 2, false));
    Ok(calls)
}

#[test]
fn effect_axiom_calls_grow_linearly_with_the_floors() -> mlua::Result<()> {
    let small = effect_calls(200)?;
    let large = effect_calls(400)?;
    let ratio = large as f64 / small as f64;
    assert!(
        (1.6..=2.4).contains(&ratio),
        "{small} then {large} calls: ratio {ratio}"
    );
    Ok(())
}

#[test]
fn each_node_computes_a_value_once() -> mlua::Result<()> {
    let lua = elevator()?;
    let calls: u64 = eval(&lua, r#"Do({{"proc_control"}}, {}) return calls"#)?;
    // down(3), turnoff(3), up(5), turnoff(5): one effect call each. The value after down(0)
    // is never needed (open's Poss asks nothing), so its axiom is not called (rule 20).
    assert_eq!(calls, 4);
    Ok(())
}

#[test]
fn an_effect_axiom_runs_only_when_its_value_is_needed() -> mlua::Result<()> {
    let lua = elevator()?;
    lua.load(
        r#"D_fluents.broken = true
           broken = {name = "broken", arity = 0, initially = false}
           function broken.open() error("never asked") end"#,
    )
    .exec()?;
    let (trace, failure) = run_do(&lua, r#"{{"open"}, {"close"}}"#)?;
    assert_eq!((trace.as_str(), failure), ("open close", false));
    let message = error_of(&lua, r#"Do({{"open"}, {"?", {"broken"}}}, {})"#);
    assert!(message.contains("golog: broken.open(): "), "{message}");
    assert!(message.contains("never asked"), "{message}");
    Ok(())
}

#[test]
fn every_effect_call_gets_a_fresh_prev() -> mlua::Result<()> {
    let lua = elevator()?;
    lua.load(
        r#"seen = {}
           function on.open(prev) seen[#seen + 1] = prev; prev[#prev + 1] = {"x"}; return prev end"#,
    )
    .exec()?;
    let (fresh, value): (bool, String) = eval(
        &lua,
        r#"local s = Do({{"open"}, {"open"}, {"?", {"on", {"3"}}}}, {})
           local fresh = seen[1] ~= seen[2] and #seen == 2
           local v = has_fval({"on", {nil}}, s)
           local names = {}
           for i = 1, #v do names[i] = v[i][1] end
           return fresh, table.concat(names, " ")"#,
    )?;
    assert!(fresh);
    // The ordered set ignores the second {"x"}.
    assert_eq!(value, "3 5 x");
    Ok(())
}

#[test]
fn a_bad_value_is_an_error_naming_the_fluent() -> mlua::Result<()> {
    let lua = elevator()?;
    lua.load(r#"function on.open() return {{1, 2}} end"#)
        .exec()?;
    let message = error_of(&lua, r#"Do({{"open"}, {"?", {"on", {"3"}}}}, {})"#);
    assert!(
        message.contains("fluent on: value returned by on.open()[1]: tuple has 2 elements"),
        "{message}"
    );
    Ok(())
}

#[test]
fn has_fval_and_holds_answer_in_and_out_of_a_search() -> mlua::Result<()> {
    let lua = elevator()?;
    let (all, none, one): (Vec<Vec<String>>, bool, bool) = eval(
        &lua,
        r#"return has_fval({"on", {nil}}, {}),
                  has_fval({"on", {nil}}, {{"turnoff", {"3"}}, {"turnoff", {"5"}}}),
                  holds({"some", {"n"}, {"on", {"n"}}}, {{"turnoff", {"3"}}})"#,
    )?;
    assert_eq!(all, vec![vec!["3".to_string()], vec!["5".to_string()]]);
    assert!(!none);
    assert!(one);
    Ok(())
}

#[test]
fn an_equal_value_of_another_subtype_comes_back_as_given() -> mlua::Result<()> {
    // Regression (found by tests/differential.rs): {2} replacing an equal {2.0} kept 2.0.
    let lua = elevator()?;
    lua.load(
        r#"D_fluents.level = true
           level = {name = "level", arity = 1, initially = {{2.0}}}
           function level.open() return {{2}} end"#,
    )
    .exec()?;
    let kinds: (String, String) = eval(
        &lua,
        r#"local before = has_fval({"level", {nil}}, {})
           local after = has_fval({"level", {nil}}, {{"open"}})
           return math.type(before[1][1]), math.type(after[1][1])"#,
    )?;
    assert_eq!(kinds, ("float".to_string(), "integer".to_string()));
    let inside: String = eval(
        &lua,
        r#"local seen
           function close.Poss(s) seen = has_fval({"level", {nil}}, s) return true end
           Do({{"open"}, {"close"}}, {})
           return math.type(seen[1][1])"#,
    )?;
    assert_eq!(inside, "integer");
    Ok(())
}
