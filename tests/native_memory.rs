//! Running out of Lua memory while the native backend builds tables for a search (a
//! `has_fval` result list, an effect axiom's `prev`, a situation table): a `golog: ...`
//! error from `Do`, never a crash, and the Lua state stays usable (SPEC §11); the reference
//! gives the same message. The tables are
//! built under the backend's own protected call (`src/protected.rs`); mlua's memory limit
//! makes the allocation inside it fail.

mod native_common;

use mlua::{Function, Lua, Result, Table, Value};

/// A domain whose fluent `big` holds `F` tuples (a table-valued `initially`, which makes no
/// table when it is read); `look`'s Poss reads all of them with
/// `has_fval`, `grow`'s effect axiom gets them all as `prev`, and `step` makes a long
/// situation (one `{name, args}` table per action in the table handed to `Poss`).
const DOMAIN: &str = r#"
require "golog"
F = F or 20000
D_fluents = Set{"big"}
D_act = Set{"look", "grow", "step"}
D_proc = Set{}
big = {name = "big", arity = 1, initially = {}}
for i = 1, F do big.initially[i] = {i} end
function big.grow(prev) prev[#prev + 1] = {#prev + 1}; return prev end
look = {name = "look", Poss = function(s) return #has_fval({"big", {nil}}, s) == F end}
grow = {name = "grow", Poss = function() return true end}
step = {name = "step", Poss = function(s) return #s >= 0 end}
"#;

/// In a new state with [`DOMAIN`], runs `program` under a memory limit `margin` bytes above
/// what the state uses then and returns `Do`'s error message, checked by [`check_message`]
/// (`what` names the case); then lifts the limit and checks that the same call succeeds (so
/// the state was left usable).
fn fails_within(what: &str, program: &str, margin: usize) -> Result<String> {
    fails_within_on(native_common::lua()?, what, program, margin)
}

/// [`fails_within`] in the state `lua`, whose `require "golog"` gives the backend to test.
fn fails_within_on(lua: Lua, what: &str, program: &str, margin: usize) -> Result<String> {
    lua.load(DOMAIN).exec()?;
    lua.load(format!("program = {program}")).exec()?;
    // Warm up: lower once and let the initial value be read, without a limit.
    let ok: bool = lua.load("return (pcall(Do, program, {}))").eval()?;
    assert!(ok, "{program}: runs without a memory limit");
    // Only the call runs under the limit: the function and its result are made outside.
    let attempt: Function = lua
        .load("return function() return pcall(Do, program, {}) end")
        .eval()?;
    let result = native_common::under_limit(&lua, margin, || attempt.call::<(bool, Value)>(()))?;
    let (ok, error) = result?;
    assert!(!ok, "{program}: Do succeeded within {margin} more bytes");
    let message = match error {
        Value::String(s) => s.to_string_lossy(),
        other => format!("{other:?}"),
    };
    let again: bool = lua
        .load("local s = Do(program, {}) return type(s) == 'table'")
        .eval()?;
    assert!(again, "{program}: Do works again after the limit is lifted");
    check_message(what, &message);
    Ok(message)
}

fn check_message(what: &str, message: &str) {
    assert!(
        message.contains("golog: "),
        "{what}: the error names golog: {message}"
    );
    assert!(
        message.contains("golog: not enough memory"),
        "{what}: the error says memory ran out: {message}"
    );
    assert!(
        !message.contains("internal error"),
        "{what}: running out of memory is not an internal error: {message}"
    );
}

#[test]
fn a_has_fval_result_list_that_does_not_fit_is_an_error() -> Result<()> {
    // 20 000 tuples take far more than 64 KiB.
    let message = fails_within("has_fval", r#"{{"look"}}"#, 64 * 1024)?;
    assert!(
        message.contains("look.Poss()"),
        "the error comes from inside Poss: {message}"
    );
    Ok(())
}

#[test]
fn an_effect_axioms_prev_that_does_not_fit_is_an_error() -> Result<()> {
    // The test after `grow` needs `big` there: the effect axiom is called with a new `prev`
    // of 20 000 new tuples (outside any Poss, so the error has no axiom prefix).
    let message = fails_within("prev", r#"{{"grow"}, {"?", {"big", {20001}}}}"#, 64 * 1024)?;
    assert!(
        !message.contains("Poss"),
        "the error comes from the effect's prev, outside Poss: {message}"
    );
    Ok(())
}

#[test]
fn a_situation_table_that_does_not_fit_is_an_error() -> Result<()> {
    // 3000 steps, each Poss sees the situation: 3000 {name, args} pairs in the table of the
    // last call, and `s2` as long.
    let program =
        r#"(function() local p = {} for i = 1, 3000 do p[i] = {"step"} end return p end)()"#;
    fails_within("situation", program, 16 * 1024)?;
    Ok(())
}

/// A plain Lua state whose `require "golog"` finds the reference (lua/golog.lua).
fn reference_state() -> Result<Lua> {
    let lua = Lua::new();
    let package: Table = lua.globals().get("package")?;
    let path: String = package.get("path")?;
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("lua");
    package.set("path", format!("{}/?.lua;{path}", dir.display()))?;
    Ok(lua)
}

#[test]
fn the_reference_says_not_enough_memory_too() -> Result<()> {
    let lua = reference_state()?;
    let backend: String = lua.load("return require('golog').backend").eval()?;
    assert_eq!(backend, "reference");
    // Fewer tuples: the reference checks a value for duplicates in O(F^2). 2000 tuples still
    // take far more than 16 KiB.
    lua.globals().set("F", 2000)?;
    fails_within_on(lua, "reference", r#"{{"look"}}"#, 16 * 1024)?;
    Ok(())
}

/// How far above what the state uses a call may fail with Lua's own message.
const EDGE: usize = 1024;

/// Checks the error of a `Do` that failed within `margin` bytes more than the state used:
/// golog's `not enough memory` (after an axiom's prefix when the axiom's own Lua code ran
/// out, `golog: down.Poss(0): not enough memory`), or within [`EDGE`] bytes Lua's own,
/// which says golog never ran; whether it was Lua's own.
fn is_lua_own_failure(margin: usize, error: Value) -> bool {
    let message = match error {
        Value::String(s) => s.to_string_lossy(),
        other => format!("{other:?}"),
    };
    if margin < EDGE && message == "not enough memory" {
        return true;
    }
    assert!(
        message.starts_with("golog: ")
            && message.ends_with("not enough memory")
            && !message.contains("internal error"),
        "within {margin} bytes: {message}"
    );
    false
}

/// A program lowered on a kept domain lowering (src/lowering_cache.rs, `Found::Domain`), with
/// Lua's memory running out at every point of that path in turn: the limit starts at what the
/// state uses and rises 64 bytes an attempt, each attempt a new program (so none is kept
/// from the one before). Each call succeeds or raises `golog: not enough memory` (after an
/// axiom's prefix when the axiom's own code ran out); once the
/// limit is lifted, the same program table gives what it gives as a fresh state's first call.
/// Within the first [`EDGE`] bytes, Lua may have no room to start the call (mlua's callback
/// reserves a userdata for its errors) or to put the caller's position before the message:
/// Lua's own `not enough memory` is raised then, and is accepted there only (README.md,
/// Decisions).
#[test]
fn a_program_lowered_on_the_kept_domain_with_memory_running_out_anywhere() -> Result<()> {
    const PROGRAM: &str =
        "return {{'proc_goFloor', {tostring(ATTEMPT % 7)}}, {'proc_serve', {'3'}}, {'proc_park'}}";
    let lua = native_common::elevator()?;
    let _: Value = lua.load("return Do({{'proc_control'}}, {})").eval()?;
    let attempt: Function = lua
        .load("return function(program, s) return pcall(Do, program, s) end")
        .eval()?;
    let (mut failed, mut succeeded, mut not_started, mut at_the_edge) = (0, 0, 0, 0);
    for n in 0..256 {
        lua.globals().set("ATTEMPT", n)?;
        let program: Table = lua.load(PROGRAM).eval()?;
        // The call's arguments are made before the limit: only `Do` runs under it.
        let s = lua.create_table()?;
        let margin = 64 * n;
        let result = native_common::under_limit(&lua, margin, || {
            attempt.call::<(bool, Value)>((program.clone(), s))
        })?;
        let (ok, error) = match result {
            Ok(outcome) => outcome,
            // Within the smallest limits the call cannot start (mlua's call, or `pcall`
            // itself, has no room): nothing of golog ran.
            Err(mlua::Error::MemoryError(_)) => {
                not_started += 1;
                continue;
            }
            Err(other) => return Err(other),
        };
        if ok {
            succeeded += 1;
        } else {
            failed += 1;
            if is_lua_own_failure(margin, error) {
                at_the_edge += 1;
            }
        }
        lua.globals().set("program", program)?;
        let got: String = lua.load("return trace((Do(program, {})))").eval()?;
        let fresh = native_common::elevator()?;
        fresh.globals().set("ATTEMPT", n)?;
        let expected: String = fresh
            .load(format!(
                "program = (function() {PROGRAM} end)(); return trace((Do(program, {{}})))"
            ))
            .eval()?;
        assert_eq!(
            got, expected,
            "within {margin} bytes: after the limit is lifted"
        );
    }
    assert!(
        failed > 0 && succeeded > 0,
        "the limits reached both sides: {failed} failed ({at_the_edge} with Lua's own message), \
         {succeeded} succeeded ({not_started} could not start)"
    );
    Ok(())
}

/// A `pi` whose witnesses' `Poss` is asked in batches, under a memory limit that rises 32
/// bytes an attempt: each `Do` succeeds or fails with `golog: ... not enough memory` (Lua's
/// own message within [`EDGE`] bytes), and once the limit is lifted the state gives the full
/// trace again. (A batch list given a key outside its list
/// part once lost that part on Lua 5.1 and 5.4, and its arguments then allocated outside a
/// protected call: memory running out there skipped the call's cleanup, and every later `Do`
/// was refused as called from inside an axiom.)
///
/// Not run under the embedded LuaJIT: there it aborted in 2 of 100 runs with `LuaJIT ASSERT
/// lj_state.c:235: close_state: memory leak of -72 bytes`, and the same loop on the
/// reference, with no golog code in Rust, aborted so in 150 of 150 runs (2026-12-25): the
/// upstream fault of docs/luajit-memory-limit.md. cargo lists it as ignored there and
/// scripts/test-all.sh reports it as SKIPPED.
#[test]
#[cfg_attr(
    feature = "luajit",
    ignore = "the embedded LuaJIT crashes under mlua's memory limit (docs/luajit-memory-limit.md)"
)]
fn batches_of_witnesses_with_memory_running_out_anywhere() -> Result<()> {
    const DOMAIN: &str = r#"
require "golog"
D_fluents = Set{"col"}
D_act = Set{"place"}
D_proc = Set{}
col = {name = "col", arity = 1, initially = {}}
for c = 1, 20 do col.initially[c] = {c} end
place = {name = "place", Poss = function(c, s)
  for i = 1, #s do if s[i][2][1] == c or (c - s[i][2][1]) % 7 == 0 then return false end end
  return true
end}
local pick = {"pi", {"c"}, {{"?", {"col", {"c"}}}, {"place", {"c"}}}}
program = {pick, pick, pick, pick}
"#;
    let lua = native_common::lua()?;
    lua.load(native_common::TRACE).exec()?;
    lua.load(DOMAIN).exec()?;
    let expected: String = lua.load("return trace((Do(program, {})))").eval()?;
    assert_eq!(expected, "place(1) place(2) place(3) place(4)");
    let attempt: Function = lua
        .load("return function() return pcall(Do, program, {}) end")
        .eval()?;
    let (mut failed, mut succeeded) = (0, 0);
    for n in 0..768 {
        let margin = 32 * n;
        let result =
            native_common::under_limit(&lua, margin, || attempt.call::<(bool, Value)>(()))?;
        match result {
            Ok((true, _)) => succeeded += 1,
            Ok((false, error)) => {
                failed += 1;
                is_lua_own_failure(margin, error);
            }
            // The call could not start (mlua's call, or `pcall` itself, had no room).
            Err(mlua::Error::MemoryError(_)) => {}
            Err(other) => return Err(other),
        }
        let got: String = lua
            .load("local ok, s = pcall(Do, program, {}) return ok and trace(s) or s")
            .eval()?;
        assert_eq!(
            got, expected,
            "within {margin} bytes: after the limit is lifted"
        );
    }
    assert!(
        failed > 0 && succeeded > 0,
        "the limits reached both sides: {failed} failed, {succeeded} succeeded"
    );
    Ok(())
}

/// The reference under a memory limit that rises 64 bytes an attempt, from what the state
/// uses: each `Do` of the paper's program succeeds or fails, and once the limit is lifted the
/// state gives the paper's trace again. (Memory running out just after an axiom returned
/// used to leave the reference marked as inside an axiom, refusing every later `Do`.)
///
/// Not run under the embedded LuaJIT: there this loop, which runs no golog code in Rust,
/// crashed in 1 of 30 runs of the file (`LuaJIT ASSERT lj_obj.h:911: checklivetv`, a freed
/// table still referenced), the upstream crash of docs/luajit-memory-limit.md. cargo lists it
/// as ignored there and scripts/test-all.sh reports it as SKIPPED.
#[test]
#[cfg_attr(
    feature = "luajit",
    ignore = "the embedded LuaJIT crashes under mlua's memory limit (docs/luajit-memory-limit.md)"
)]
fn the_reference_stays_usable_wherever_memory_runs_out() -> Result<()> {
    let lua = reference_state()?;
    lua.load(native_common::TRACE).exec()?;
    lua.load(include_str!("../examples/elevator.lua")).exec()?;
    let backend: String = lua.load("return require('golog').backend").eval()?;
    assert_eq!(backend, "reference");
    let paper: String = lua
        .load("return trace((Do({{'proc_control'}}, {})))")
        .eval()?;
    let attempt: Function = lua
        .load("return function(program, s) return pcall(Do, program, s) end")
        .eval()?;
    let mut failed = 0;
    for n in 0..400 {
        let program: Table = lua.load("return {{'proc_control'}}").eval()?;
        let s = lua.create_table()?;
        let result = native_common::under_limit(&lua, 64 * n, || {
            attempt.call::<(bool, Value)>((program, s))
        })?;
        if !matches!(result, Ok((true, _))) {
            failed += 1;
        }
        let again: String = lua
            .load("return trace((Do({{'proc_control'}}, {})))")
            .eval()?;
        assert_eq!(again, paper, "after a limit of {} more bytes", 64 * n);
    }
    assert!(failed > 0, "no limit made a call fail");
    Ok(())
}

/// Memory running out as the reference calls `pcall` for an axiom (Lua's stack may have to
/// grow for that call) raises before that `pcall` protects anything, with the axiom depth
/// already raised. Simulated here by a `pcall` that raises once, before it calls `down.Poss`
/// (the reference keeps the global `pcall` it finds when it loads): the `Do` fails, and the
/// next one must run, not be refused as "called from inside an axiom" (found on LuaJIT by
/// tests/differential_memory.rs).
#[test]
fn the_reference_stays_usable_when_an_axiom_call_fails_before_its_pcall() -> Result<()> {
    let lua = reference_state()?;
    lua.load(native_common::TRACE).exec()?;
    lua.load(
        r#"
        local real_pcall = pcall
        pcall = function(f, ...)
          if FAIL_BEFORE ~= nil and f == FAIL_BEFORE then
            FAIL_BEFORE = nil
            error("not enough memory", 0)
          end
          return real_pcall(f, ...)
        end
        "#,
    )
    .exec()?;
    lua.load(include_str!("../examples/elevator.lua")).exec()?;
    let (first, message, again, raised): (bool, String, String, bool) = lua
        .load(
            r#"
            FAIL_BEFORE = down.Poss
            local ok, message = pcall(Do, {{"proc_control"}}, {})
            local raised = FAIL_BEFORE == nil
            return ok, message, trace((Do({{"proc_control"}}, {}))), raised
            "#,
        )
        .eval()?;
    assert!(raised, "the reference called down.Poss through pcall");
    assert!(!first, "the Do whose axiom call failed fails");
    assert_eq!(message, "golog: not enough memory");
    assert_eq!(
        again,
        "down(3) turnoff(3) open close up(5) turnoff(5) open close down(0) open"
    );
    // The same in a step of a `golog.solutions` iterator: the step fails, the iterator then
    // returns nil (SPEC §15 rule 28), and a new `Do` runs.
    let (step, after, again, raised): (bool, Value, String, bool) = lua
        .load(
            r#"
            local next_s2 = require("golog").solutions({{"proc_control"}}, {})
            FAIL_BEFORE = down.Poss
            local ok = pcall(next_s2)
            local raised = FAIL_BEFORE == nil
            return ok, next_s2(), trace((Do({{"proc_control"}}, {}))), raised
            "#,
        )
        .eval()?;
    assert!(raised && !step, "the step whose axiom call failed fails");
    assert!(
        after.is_nil(),
        "the iterator ends after its error: {after:?}"
    );
    assert_eq!(
        again,
        "down(3) turnoff(3) open close up(5) turnoff(5) open close down(0) open"
    );
    Ok(())
}
