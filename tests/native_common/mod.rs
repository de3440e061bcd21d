//! Shared helpers of the native backend's tests: a Lua state with the module registered,
//! the SPEC §14 elevator, the elevator(F) generator, and the trace notation.
#![allow(dead_code)]

use mlua::{Lua, Result, Table, Value};

/// A Lua state with `require "golog"` answered by the native backend.
pub fn lua() -> Result<Lua> {
    let lua = Lua::new();
    golog::register(&lua)?;
    Ok(lua)
}

/// Formats a situation table in the trace notation (COMPATIBILITY item 15).
pub const TRACE: &str = r#"
function trace(s)
  local parts = {}
  for i = 1, #s do
    local args = s[i][2] or {}
    local shown = {}
    for j = 1, #args do shown[j] = tostring(args[j]) end
    parts[i] = #shown == 0 and s[i][1] or (s[i][1] .. "(" .. table.concat(shown, ",") .. ")")
  end
  return table.concat(parts, " ")
end
"#;

/// The elevator of SPEC §14; `calls` counts effect-axiom calls.
pub const ELEVATOR: &str = r##"
require "golog"
calls = 0
D_fluents = Set{"on", "currentFloor"}
D_act = Set{"up", "down", "turnoff", "open", "close"}
D_proc = Set{"proc_goFloor", "proc_serve", "proc_park", "proc_control"}
on = {name = "on", arity = 1}
function on.initially() return {{"3"}, {"5"}} end
function on.turnoff(N, prev_val) calls = calls + 1 return Retract({N}, prev_val) end
currentFloor = {name = "currentFloor", arity = 1}
function currentFloor.initially() return {{"4"}} end
function currentFloor.up(N) calls = calls + 1 return {{N}} end
function currentFloor.down(N) calls = calls + 1 return {{N}} end
local function current_floor(s)
  return tonumber(has_fval({"currentFloor", {nil}}, s)[1][1])
end
up = {name = "up"}
function up.Poss(N, s) return current_floor(s) < tonumber(N) end
down = {name = "down"}
function down.Poss(N, s) return current_floor(s) > tonumber(N) end
turnoff = {name = "turnoff"}
function turnoff.Poss(N, s) return has_fval({"on", {N}}, s) end
open = {name = "open"}
function open.Poss() return true end
close = {name = "close"}
function close.Poss() return true end
proc_goFloor = {name = "goFloor", {"N"},
  {{"#", {"#", {"?", {{"currentFloor", {"N"}}}}, {"up", {"N"}}}, {"down", {"N"}}}}}
proc_serve   = {name = "serve", {"N"},
  {{"proc_goFloor", {"N"}}, {"turnoff", {"N"}}, {"open", {}}, {"close", {}}}}
proc_park    = {name = "park", {},
  {{"if", {"currentFloor", {"0"}}, {"open"}, {{"down", {"0"}}, {"open"}}}}}
proc_control = {name = "control", {},
  {{"while", {"some", {"n"}, {"on", {"n"}}}, {{"proc_serve", {"n"}}}}, {"proc_park"}}}
"##;

/// A Lua state with the elevator and `trace` loaded.
pub fn elevator() -> Result<Lua> {
    let lua = lua()?;
    lua.load(TRACE).exec()?;
    lua.load(ELEVATOR).set_name("=elevator").exec()?;
    Ok(lua)
}

/// The elevator with buttons on at floors 1..F (numbers), starting at floor F/2.
pub fn elevator_floors(floors: u32) -> Result<Lua> {
    let lua = elevator()?;
    lua.load(format!(
        r#"
        local F = {floors}
        function on.initially() local t = {{}} for i = 1, F do t[i] = {{i}} end return t end
        function currentFloor.initially() return {{{{math.floor(F / 2)}}}} end
        proc_park[2][1][2][2][1] = 0
        proc_park[2][1][4][1][2][1] = 0
        "#
    ))
    .exec()?;
    Ok(lua)
}

/// Runs a chunk and returns its values.
pub fn eval<R: mlua::FromLuaMulti>(lua: &Lua, code: &str) -> Result<R> {
    lua.load(code).set_name("=test").eval()
}

/// The error message a chunk raises (panics when it does not raise).
pub fn error_of(lua: &Lua, code: &str) -> String {
    let wrapped = format!("local ok, e = pcall(function() {code} end) return ok, e");
    let (ok, e): (bool, Value) = eval(lua, &wrapped).expect("chunk runs");
    assert!(!ok, "expected an error from: {code}");
    match e {
        Value::String(s) => s.to_string_lossy(),
        other => panic!("error value is not a string: {other:?}"),
    }
}

/// The `s2` of `Do` as a trace, and the failure flag.
pub fn run_do(lua: &Lua, program: &str) -> Result<(String, bool)> {
    eval(
        lua,
        &format!("local s, f = Do({program}, {{}}) return trace(s), f"),
    )
}

pub fn global_table(lua: &Lua, name: &str) -> Result<Table> {
    lua.globals().get(name)
}

/// Runs `call` with Lua's memory limited to `margin` bytes above what the state uses after
/// two full collections (the second frees what the first's finalizers released), then lifts
/// the limit whatever `call` gave. The outer result is the harness's (collecting, setting
/// the limit), the inner one the call's.
pub fn under_limit<R>(
    lua: &Lua,
    margin: usize,
    call: impl FnOnce() -> Result<R>,
) -> Result<Result<R>> {
    lua.gc_collect()?;
    lua.gc_collect()?;
    lua.set_memory_limit(lua.used_memory() + margin)?;
    let result = call();
    lua.set_memory_limit(0)?;
    Ok(result)
}
