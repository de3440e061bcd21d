//! Lowering: static errors with their paths (SPEC §11, §15 rules 1-19), found before the
//! search, in every procedure reached or not; sharing, cycles and the nesting limit.

mod native_common;
use native_common::*;

use std::time::{Duration, Instant};

fn check(lua: &mlua::Lua, code: &str, parts: &[&str]) {
    let message = error_of(lua, code);
    assert!(message.contains("golog: "), "not a golog error: {message}");
    for part in parts {
        assert!(message.contains(part), "{message:?} lacks {part:?}");
    }
}

#[test]
fn unknown_names_and_shapes_name_their_path() -> mlua::Result<()> {
    let lua = elevator()?;
    check(
        &lua,
        r#"Do({{"open"}, {"nosuch"}}, {})"#,
        &["program[2]", "unknown statement 'nosuch'"],
    );
    check(
        &lua,
        r#"Do({{"?", {"on", {"x", "y"}}}}, {})"#,
        &["program[1][2]", "arity 1, got 2"],
    );
    check(
        &lua,
        r#"Do({{"up", {{}}}}, {})"#,
        &["program[1][2][1]", "not a term (table)"],
    );
    check(
        &lua,
        r#"Do({{"proc_serve"}}, {})"#,
        &["program[1]", "takes 1 argument, got 0"],
    );
    check(&lua, r#"Do({{"if"}}, {})"#, &["program[1]", "an if is"]);
    check(
        &lua,
        r##"Do({{"#", {"open"}, 3}}, {})"##,
        &["program[1][3]", "must be a table, got number"],
    );
    check(
        &lua,
        r#"Do({{"?", {"<", "x", 1}}}, {})"#,
        &["program[1][2]", "attempt to compare string with number"],
    );
    check(
        &lua,
        r#"Do({{"?", {"some", {"x"}, {"=", "x", 1}}}}, {})"#,
        &["unbound variable 'x'"],
    );
    check(
        &lua,
        r#"Do({{"pi", {"x"}, {{"open"}}}}, {})"#,
        &["program[1][3][1]", "must start with a test"],
    );
    check(
        &lua,
        r#"Do({{"?", {"all", {"x"}, {"on", {"x"}}}}}, {})"#,
        &["program[1][2][3]", "implies"],
    );
    check(
        &lua,
        r#"Do({}, {{"nosuch"}})"#,
        &["s[1][1]", "unknown action 'nosuch'"],
    );
    check(
        &lua,
        r#"Do({}, {}, {max_steps = 1.5})"#,
        &["opts.max_steps"],
    );
    check(&lua, r#"Do(nil)"#, &["bad argument #1 to 'Do'"]);
    Ok(())
}

#[test]
fn errors_are_strings_with_the_callers_position() -> mlua::Result<()> {
    let lua = elevator()?;
    let (ok, e): (bool, String) = eval(
        &lua,
        "return pcall(function()\n  Do({{\"nosuch\"}}, {})\nend)",
    )?;
    assert!(!ok);
    assert!(e.starts_with("test:2: golog: program[1]"), "{e}");
    Ok(())
}

#[test]
fn unreached_procedures_are_checked() -> mlua::Result<()> {
    let lua = elevator()?;
    lua.load(r#"D_proc.proc_unused = true; proc_unused = {name = "unused", {}, {{"nosuch", {}}}}"#)
        .exec()?;
    check(
        &lua,
        r#"Do({}, {})"#,
        &["D_proc.proc_unused[2][1]", "nosuch"],
    );
    lua.load(r#"proc_unused = {name = "unused", {"x", "x"}, {}}"#)
        .exec()?;
    check(
        &lua,
        r#"Do({}, {})"#,
        &["D_proc.proc_unused[1][2]", "occurs twice"],
    );
    Ok(())
}

#[test]
fn declarations_are_checked() -> mlua::Result<()> {
    let lua = elevator()?;
    lua.load(r#"up.Poss = nil"#).exec()?;
    check(&lua, r#"Do({}, {})"#, &["D_act.up", "missing Poss"]);
    lua.load(r#"up.Poss = function() return true end; on.open = 3"#)
        .exec()?;
    check(
        &lua,
        r#"Do({}, {})"#,
        &["D_fluents.on", "effect axiom 'open' is not a function"],
    );
    lua.load(r#"on.open = nil; D_act.open = 1"#).exec()?;
    check(
        &lua,
        r#"Do({}, {})"#,
        &["D_act.open", "a set's value must be true"],
    );
    Ok(())
}

#[test]
fn a_cycle_is_a_static_error() -> mlua::Result<()> {
    let lua = elevator()?;
    check(
        &lua,
        r##"local p = {"#", {"open"}}; p[3] = p; Do({p}, {})"##,
        &["program[1][3]", "cycle"],
    );
    Ok(())
}

#[test]
fn nesting_beyond_200_is_an_error_even_100_000_deep() -> mlua::Result<()> {
    let lua = elevator()?;
    check(
        &lua,
        r#"local p = {"open"} for i = 1, 100000 do p = {p} end Do(p, {})"#,
        &["nest more than 200 deep"],
    );
    let (s, failure): (String, bool) = eval(
        &lua,
        r#"local p = {"open"} for i = 1, 199 do p = {p} end local s, f = Do(p, {}) return trace(s), f"#,
    )?;
    assert_eq!((s.as_str(), failure), ("open", false));
    Ok(())
}

#[test]
fn a_shared_dag_lowers_in_linear_time() -> mlua::Result<()> {
    let lua = elevator()?;
    // Unshared, this program has 2^40 statements: only lowering that is linear in the
    // distinct tables reaches the error in program[2] before the time limit.
    let start = Instant::now();
    let message = error_of(
        &lua,
        r#"local p = {"?", true}
           for i = 1, 40 do p = {p, p} end
           Do({p, {"nosuch"}}, {})"#,
    );
    assert!(message.contains("program[2]"), "{message}");
    assert!(
        start.elapsed() < Duration::from_secs(2),
        "lowering took {:?}",
        start.elapsed()
    );
    Ok(())
}
