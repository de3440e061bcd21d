//! The hostile-input suite (issue 4, item 4): malformed, cyclic, enormous and booby-trapped
//! inputs thrown at the native backend under the embedded Lua 5.4 (default features), and
//! under Lua 5.1 and LuaJIT builds in `scripts/test-all.sh`. The scripts are written for
//! every host: the prelude supplies what Lua 5.1 lacks (`table.unpack`, `rawlen`, `load` of
//! a string), `H.holes` makes lists with holes that every host gives the same length, and
//! the few host-bound parts (Lua 5.4's integers, its garbage-collector modes) check what the
//! host has.
//!
//! In: one Lua script per test, run after `golog::register` and `tests/hostile/prelude.lua`
//! (the helpers `H.*` and the paper's elevator in the globals). Out: pass or fail. Every
//! hostile call must raise a Lua error whose value is a string reading `golog: ...` that
//! names the place (SPEC §11), leave its input tables as they were, and leave the state
//! usable: the elevator still gives its trace afterwards.
//!
//! Isolation: each test re-runs this binary as a child process filtered to that one test, so
//! that a crash (a C stack overflow, an abort) fails that test alone and is reported with its
//! signal, and a hang is killed after `TIMEOUT` and reported as a hang. Inside the child the
//! script runs on a thread with a 2 MiB stack, the default of the test harness's threads,
//! whatever `RUST_MIN_STACK` says (`GOLOG_HOSTILE_STACK_KB` changes it). The project's
//! `[profile.test]` optimizes test builds, which shrinks the native backend's stack frames;
//! `CARGO_PROFILE_TEST_OPT_LEVEL=0 cargo test --test hostile` runs the suite against an
//! unoptimized (debug) native backend, whose frames are several times larger.
//!
//! `GOLOG_HOSTILE_BACKEND=reference` runs the same scripts against `lua/golog.lua` instead,
//! which `scripts/test-all.sh` does after `cargo test`: the oracle must survive them too; the
//! default is the native backend.

use std::alloc::{GlobalAlloc, Layout, System};
use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::sync::atomic::{AtomicI64, Ordering};
use std::time::{Duration, Instant};

use mlua::{Lua, Table};

const PRELUDE: &str = include_str!("hostile/prelude.lua");

/// Set in the child process that runs one test.
const CHILD: &str = "GOLOG_HOSTILE_CHILD";

/// How long one test may run before it counts as a hang (debug builds are slow).
const TIMEOUT: Duration = Duration::from_secs(180);

/// The stack of the thread a script runs on: the test harness's default, unless
/// `GOLOG_HOSTILE_STACK_KB` says otherwise.
fn stack_size() -> usize {
    std::env::var("GOLOG_HOSTILE_STACK_KB")
        .ok()
        .and_then(|kb| kb.parse::<usize>().ok())
        .map_or(2 * 1024 * 1024, |kb| kb * 1024)
}

/// The global allocator, counting the bytes live on the Rust heap (the embedded Lua allocates
/// through it too), so that `rust_heap_bounded` sees leaks that `collectgarbage` cannot.
struct Counting;

static LIVE_BYTES: AtomicI64 = AtomicI64::new(0);

// SAFETY: every call is forwarded to `System` unchanged; only a counter is updated.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            LIVE_BYTES.fetch_add(layout.size() as i64, Ordering::Relaxed);
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        LIVE_BYTES.fetch_sub(layout.size() as i64, Ordering::Relaxed);
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            LIVE_BYTES.fetch_add(layout.size() as i64, Ordering::Relaxed);
        }
        p
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            LIVE_BYTES.fetch_add(new_size as i64 - layout.size() as i64, Ordering::Relaxed);
        }
        p
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// A Lua state with the backend loaded as `golog` (also the global `golog`), the helpers as
/// the global `H`, and the elevator in the globals.
fn new_state() -> mlua::Result<Lua> {
    let lua = Lua::new();
    let reference = std::env::var("GOLOG_HOSTILE_BACKEND").is_ok_and(|b| b == "reference");
    if reference {
        let package: Table = lua.globals().get("package")?;
        let old: String = package.get("path")?;
        let dir = root().join("lua");
        package.set("path", format!("{}/?.lua;{old}", dir.display()))?;
        lua.load("require 'golog'").exec()?;
    } else {
        golog::register(&lua)?;
    }
    lua.load("golog = require 'golog'").exec()?;
    let heap = lua.create_function(|_, ()| Ok(LIVE_BYTES.load(Ordering::Relaxed)))?;
    lua.globals().set("rust_heap_bytes", heap)?;
    let helpers: Table = lua
        .load(PRELUDE)
        .set_name("@tests/hostile/prelude.lua")
        .eval()?;
    lua.globals().set("H", helpers)?;
    lua.load("H.elevator(_G)").exec()?;
    Ok(lua)
}

/// Runs one script in a fresh state, then checks that the elevator still works.
fn run_script(name: &str, script: &str) {
    let result = (|| -> mlua::Result<()> {
        let lua = new_state()?;
        let backend: String = lua.load("golog.backend").eval()?;
        let wanted = std::env::var("GOLOG_HOSTILE_BACKEND").unwrap_or_else(|_| "native".into());
        assert_eq!(backend, wanted, "the loaded backend");
        lua.load(script).set_name(format!("={name}")).exec()?;
        lua.load("H.usable('end of test')").exec()?;
        Ok(())
    })();
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
}

/// Runs `script` isolated: in a child process (the parent), or on a 2 MiB thread (the child).
fn isolated(name: &'static str, script: &'static str) {
    if std::env::var_os(CHILD).is_some() {
        let handle = std::thread::Builder::new()
            .name(name.into())
            .stack_size(stack_size())
            .spawn(move || run_script(name, script))
            .expect("spawn the test thread");
        if let Err(payload) = handle.join() {
            std::panic::resume_unwind(payload);
        }
        return;
    }
    let exe = std::env::current_exe().expect("the test binary");
    let mut child = Command::new(exe)
        .args([name, "--exact", "--nocapture", "--test-threads", "1"])
        .env(CHILD, "1")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run the test binary as a child");
    // Drain both pipes on threads so that a chatty child cannot block on a full pipe.
    let mut out_pipe = child.stdout.take().expect("child stdout");
    let mut err_pipe = child.stderr.take().expect("child stderr");
    let out_reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = out_pipe.read_to_string(&mut text);
        text
    });
    let err_reader = std::thread::spawn(move || {
        let mut text = String::new();
        let _ = err_pipe.read_to_string(&mut text);
        text
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().expect("wait for the child") {
            break Some(status);
        }
        if start.elapsed() > TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let out = out_reader.join().unwrap_or_default();
    let err = err_reader.join().unwrap_or_default();
    let output = format!("--- child stdout\n{out}\n--- child stderr\n{err}");
    let Some(status) = status else {
        panic!(
            "{name}: HANG: still running after {} s\n{output}",
            TIMEOUT.as_secs()
        );
    };
    #[cfg(unix)]
    {
        use std::os::unix::process::ExitStatusExt;
        if let Some(signal) = status.signal() {
            panic!("{name}: CRASH: the child died of signal {signal}\n{output}");
        }
    }
    assert!(status.success(), "{name}: FAILED ({status})\n{output}");
    // A filter that matched nothing would also exit 0.
    assert!(
        out.contains("1 passed"),
        "{name}: the child did not run the test\n{output}"
    );
}

macro_rules! hostile {
    ($(#[$meta:meta])* $name:ident, $script:expr) => {
        $(#[$meta])*
        #[test]
        fn $name() {
            isolated(stringify!($name), $script);
        }
    };
}

// {====================================================================
// Arguments and options
// =====================================================================

hostile!(
    /// Wrong types for every argument of every entry point, in lauxlib's words.
    bad_arguments,
    r###"
local P = {{"proc_control"}}
for _, f in ipairs({{"Do", Do}, {"solutions", golog.solutions}}) do
  local fname, fn = f[1], f[2]
  local function bad(n) return "bad argument #" .. n .. " to '" .. fname .. "'" end
  H.fails(fname .. "(nil)", {bad(1), "nil"}, fn, nil)
  H.fails(fname .. "(42)", {bad(1), "number"}, fn, 42)
  H.fails(fname .. "(string)", {bad(1), "string"}, fn, "proc_control")
  H.fails(fname .. "(true)", {bad(1), "boolean"}, fn, true)
  H.fails(fname .. "(function)", {bad(1), "function"}, fn, print)
  H.fails(fname .. " s=5", {bad(2), "number"}, fn, P, 5)
  H.fails(fname .. " s=string", {bad(2), "string"}, fn, P, "S0")
  H.fails(fname .. " s=false", {bad(2), "boolean"}, fn, P, false)
  H.fails(fname .. " s=function", {bad(2), "function"}, fn, P, print)
  H.fails(fname .. " opts=5", {bad(3), "number"}, fn, P, {}, 5)
  H.fails(fname .. " opts=string", {bad(3), "string"}, fn, P, {}, "fast")
  H.fails(fname .. " opts=true", {bad(3), "boolean"}, fn, P, {}, true)
end
H.fails("holds(nil)", {"bad argument #1 to 'holds'"}, holds, nil)
H.fails("holds s=5", {"bad argument #2 to 'holds'"}, holds, true, 5)
H.fails("holds opts=5", {"bad argument #3 to 'holds'"}, holds, true, {}, 5)
H.fails("holds(string)", {"formula"}, holds, "on")
H.fails("holds(number)", {"formula"}, holds, 42)
H.fails("holds(function)", {"formula"}, holds, print)
H.fails("has_fval(nil)", {"bad argument #1 to 'has_fval'"}, has_fval, nil)
H.fails("has_fval(string)", {"bad argument #1 to 'has_fval'"}, has_fval, "on")
H.fails("has_fval s=5", {"bad argument #2 to 'has_fval'"}, has_fval, {"on", {"3"}}, 5)
H.fails("has_fval opts=5", {"bad argument #3 to 'has_fval'"}, has_fval, {"on", {"3"}}, {}, 5)
H.fails("Set(nil)", {"bad argument #1 to 'Set'"}, Set, nil)
H.fails("Set(5)", {"bad argument #1 to 'Set'"}, Set, 5)
H.fails("Retract list=5", {"bad argument #2 to 'Retract'"}, Retract, 1, 5)
H.fails("Retract list=true", {"bad argument #2 to 'Retract'"}, Retract, 1, true)
H.fails("Member list=string", {"bad argument #2 to 'Member'"}, Member, 1, "abc")
H.fails("Member list=function", {"bad argument #2 to 'Member'"}, Member, 1, print)
"###
);

hostile!(
    /// `opts` fields of the wrong type or value; `opts` and `env` read with ordinary
    /// indexing (SPEC §15 rule 1), other tables raw; the limits counted exactly (rule 25).
    bad_options,
    r###"
local P = {{"proc_control"}}
local bads = {-1, 1.5, "10", 0/0, math.huge, -math.huge, {}, true, print, -0.5}
for _, bad in ipairs(bads) do
  local label = tostring(bad)
  H.fails("Do max_steps=" .. label, {"opts.max_steps"}, Do, P, {}, {max_steps = bad})
  H.fails("Do max_depth=" .. label, {"opts.max_depth"}, Do, P, {}, {max_depth = bad})
  H.fails("solutions max_steps=" .. label, {"opts.max_steps"}, golog.solutions, P, {}, {max_steps = bad})
  H.fails("solutions max_depth=" .. label, {"opts.max_depth"}, golog.solutions, P, {}, {max_depth = bad})
end
for _, bad in ipairs({5, "env", true, print}) do
  local label = tostring(bad)
  H.fails("Do env=" .. label, {"opts.env"}, Do, P, {}, {env = bad})
  H.fails("solutions env=" .. label, {"opts.env"}, golog.solutions, P, {}, {env = bad})
  H.fails("holds env=" .. label, {"opts.env"}, holds, true, {}, {env = bad})
  H.fails("has_fval env=" .. label, {"opts.env"}, has_fval, {"on", {"3"}}, {}, {env = bad})
end
-- opts and env are read with ordinary indexing.
H.fails("max_steps through __index", {"max_steps (3) exhausted"},
  Do, P, {}, setmetatable({}, {__index = {max_steps = 3}}))
local s = H.ok("env through __index", Do, P, {}, {env = setmetatable({}, {__index = _G})})
H.eq("env through __index: trace", H.trace(s), H.ELEVATOR_TRACE)
-- Exact limits: the first execution takes 11 reaches and depth 3 (rules 25, 26); 1.0 is 1.
H.ok("max_steps = 11", Do, P, {}, {max_steps = 11})
H.ok("max_steps = 11.0", Do, P, {}, {max_steps = 11.0})
H.fails("max_steps = 10", {"max_steps (10) exhausted"}, Do, P, {}, {max_steps = 10})
H.fails("max_steps = 0", {"max_steps (0) exhausted"}, Do, P, {}, {max_steps = 0})
H.ok("max_depth = 3", Do, P, {}, {max_depth = 3})
H.fails("max_depth = 2", {"max_depth (2) exceeded"}, Do, P, {}, {max_depth = 2})
H.fails("max_depth = 0", {"max_depth (0) exceeded"}, Do, P, {}, {max_depth = 0})
-- opts whose __index raises: still a golog string, with the metamethod's message.
local exploding = setmetatable({}, {__index = function() error("opts exploded") end})
local ok, e = pcall(Do, P, {}, exploding)
assert(not ok and type(e) == "string" and e:find("golog: ", 1, true) and e:find("opts exploded", 1, true),
  "opts with a raising __index: " .. tostring(e))
H.usable("after exploding opts")
local ok2, e2 = pcall(Do, P, {}, {env = exploding})
assert(not ok2 and type(e2) == "string" and e2:find("golog: ", 1, true) and e2:find("opts exploded", 1, true),
  "env with a raising __index: " .. tostring(e2))
H.usable("after exploding env")
-- Unknown keys are ignored (rule 27).
H.ok("unknown opts keys", Do, P, {}, {max_stepz = -1, [1] = "x", [{}] = print})
"###
);

// }====================================================================

// {====================================================================
// Shapes
// =====================================================================

/// Malformed programs, each run at top level and as the body of an unreached procedure
/// (checked all the same: SPEC §11), through `Do` and `solutions`.
const PROGRAM_SHAPES: &str = r###"
local cases = {
  {"string statement", {{"open"}, "open"}, {"program[2]"}},
  {"number statement", {{"open"}, 7}, {"program[2]"}},
  {"boolean head of the program", {true}, {"program: ", "name"}},
  {"function head of the program", {print}, {"program: ", "name"}},
  {"boolean after a statement", {{"open"}, true}, {"program[2]"}},
  {"number head", {{"open"}, {5}}, {"program[2]", "name"}},
  {"boolean head", {{true, {}}}, {"program[1]", "name"}},
  {"extra element in an action", {{"open", {}, {}}}, {"program[1]"}},
  {"action arguments a string", {{"up", "5"}}, {"program[1][2]"}},
  {"action argument a table", {{"up", {{"5"}}}}, {"program[1][2][1]", "term"}},
  {"action argument a function", {{"up", {print}}}, {"program[1][2][1]", "term"}},
  {"action argument NaN", {{"up", {0/0}}}, {"program[1][2][1]", "term"}},
  {"unknown name", {{"open"}, {"fly_away"}}, {"program[2]", "fly_away"}},
  {"fluent as a statement", {{"on", {"3"}}}, {"program[1]", "on"}},
  {"formula keyword as a statement", {{"and", true}}, {"program[1]", "and"}},
  {"comparison as a statement", {{"=", 1, 1}}, {"program[1]", "="}},
  {"too few procedure arguments", {{"proc_serve"}}, {"program[1]", "proc_serve"}},
  {"too many procedure arguments", {{"proc_serve", {"3", "5"}}}, {"program[1]", "proc_serve"}},
  {"procedure arguments a number", {{"proc_serve", 3}}, {"program[1][2]"}},
  {"test without a formula", {{"?"}}, {"program[1]"}},
  {"test of a string", {{"?", "on"}}, {"program[1][2]"}},
  {"test of a number", {{"?", 3}}, {"program[1][2]"}},
  {"test with two formulas", {{"?", true, true}}, {"program[1]"}},
  {"choice branch a string", {{"#", {"open"}, "close"}}, {"program[1][3]"}},
  {"choice branch a number", {{"#", 1}}, {"program[1][2]"}},
  {"if without branches", {{"if", true}}, {"program[1]"}},
  {"if with three branches", {{"if", true, {}, {}, {}}}, {"program[1]"}},
  {"if condition a string", {{"if", "yes", {}}}, {"program[1][2]"}},
  {"if branch a number", {{"if", true, 5}}, {"program[1][3]"}},
  {"while without a body", {{"while", true}}, {"program[1]"}},
  {"while body a string", {{"while", true, "open"}}, {"program[1][3]"}},
  {"star without a body", {{"star"}}, {"program[1]"}},
  {"star with two bodies", {{"star", {"open"}, {"close"}}}, {"program[1]"}},
  {"pi with no variables", {{"pi", {}, {{"?", true}}}}, {"program[1][2]"}},
  {"pi variables a string", {{"pi", "x", {{"?", {"on", {"x"}}}}}}, {"program[1][2]"}},
  {"pi variable a number", {{"pi", {1}, {{"?", true}}}}, {"program[1][2][1]"}},
  {"pi variable twice", {{"pi", {"x", "x"}, {{"?", {"on", {"x"}}}}}}, {"program[1][2][2]", "x"}},
  {"pi without a leading test", {{"pi", {"x"}, {{"open"}}}}, {"program[1]", "x"}},
  {"pi test binds nothing", {{"pi", {"x"}, {{"?", true}}}}, {"program[1]", "x"}},
  {"pi led by a call", {{"pi", {"x"}, {{"proc_park"}, {"?", {"on", {"x"}}}}}}, {"program[1]"}},
  {"pi without a body", {{"pi", {"x"}}}, {"program[1]"}},
  {"formula head a number", {{"?", {{5}}}}, {"program[1][2][1]"}},
  {"formula list holding a string", {{"?", {{"on", {"3"}}, "on"}}}, {"program[1][2][2]"}},
  {"formula list holding a function", {{"?", {print}}}, {"program[1][2][1]"}},
  {"action as a formula", {{"?", {"up", {"3"}}}}, {"program[1][2]", "up"}},
  {"procedure as a formula", {{"?", {"proc_park"}}}, {"program[1][2]", "proc_park"}},
  {"statement keyword as a formula", {{"?", {"while", true}}}, {"program[1][2]", "while"}},
  {"unknown fluent", {{"?", {"off", {"3"}}}}, {"program[1][2]", "off"}},
  {"fluent with two arguments", {{"?", {"on", {"3", "5"}}}}, {"program[1][2]", "on"}},
  {"fluent without arguments", {{"?", {"on"}}}, {"program[1][2]", "on"}},
  {"fluent arguments a string", {{"?", {"on", "3"}}}, {"program[1][2][2]"}},
  {"fluent argument a table", {{"?", {"on", {{}}}}}, {"program[1][2][2][1]"}},
  {"fluent atom with three elements", {{"?", {"on", {"3"}, {}}}}, {"program[1][2]"}},
  {"not without a part", {{"?", {"not"}}}, {"program[1][2]"}},
  {"not with two parts", {{"?", {"not", true, true}}}, {"program[1][2]"}},
  {"implies with one part", {{"?", {"implies", true}}}, {"program[1][2]"}},
  {"some without a body", {{"?", {"some", {"x"}}}}, {"program[1][2]"}},
  {"some with no variables", {{"?", {"some", {}, true}}}, {"program[1][2][2]"}},
  {"some variables a string", {{"?", {"some", "x", {"on", {"x"}}}}}, {"program[1][2][2]"}},
  {"some binds nothing", {{"?", {"some", {"x"}, true}}}, {"program[1][2]", "x"}},
  {"all without implies", {{"?", {"all", {"x"}, {"on", {"x"}}}}}, {"program[1][2]"}},
  {"comparison with one operand", {{"?", {"=", 1}}}, {"program[1][2]"}},
  {"comparison with three operands", {{"?", {"<", 1, 2, 3}}}, {"program[1][2]"}},
  {"comparison of a table", {{"?", {"=", {}, 1}}}, {"program[1][2][2]"}},
  {"comparison of NaN", {{"?", {"<", 0/0, 1}}}, {"program[1][2][2]"}},
  {"unbound variable under not", {{"pi", {"x"}, {{"?", {"not", {"on", {"x"}}}}}}}, {"program[1]", "x"}},
  {"or parts binding differently", {{"?", {"some", {"x", "y"}, {"or", {"on", {"x"}}, {"on", {"y"}}}}}},
    {"program[1][2]"}},
}
for _, case in ipairs(cases) do
  local label, program, needles = case[1], case[2], case[3]
  H.fails("Do: " .. label, needles, Do, program, {}, {max_steps = 100})
  H.fails("solutions: " .. label, needles, golog.solutions, program, {}, {max_steps = 100})
  -- The same program as the body of a procedure that nothing calls.
  local E = H.domain(function(E)
    E.D_proc.proc_broken = true
    E.proc_broken = {name = "broken", {}, program}
  end)
  local body_needles = {"D_proc.proc_broken[2]"}
  for _, n in ipairs(needles) do
    body_needles[#body_needles + 1] = (n:gsub("^program", "D_proc.proc_broken[2]"))
  end
  H.fails("body: " .. label, body_needles, Do, {{"proc_control"}}, {}, {env = E})
end
-- Aliasing is legal: the same table as program and situation.
local t = {{"open"}}
local s = H.ok("program is s", Do, t, t)
H.eq("program is s: trace", H.trace(s), "open open")
"###;

hostile!(
    /// Wrong shapes of statements, programs, formulas and argument lists (SPEC §8, §7, §15
    /// rules 6, 7, 10, 13, 19), at top level and in procedure bodies.
    bad_program_shapes,
    PROGRAM_SHAPES
);

hostile!(
    /// Malformed situations through every entry point that takes one (SPEC §15 rule 11).
    bad_situations,
    r###"
local cases = {
  {"element a string", {"open"}, {"s[1]"}},
  {"element a number", {{"open"}, 5}, {"s[2]"}},
  {"element empty", {{}}, {"s[1]"}},
  {"name a number", {{5, {}}}, {"s[1][1]"}},
  {"name a table", {{{}, {}}}, {"s[1][1]"}},
  {"name unknown", {{"fly", {}}}, {"s[1][1]", "fly"}},
  {"name a procedure", {{"proc_park", {}}}, {"s[1][1]", "proc_park"}},
  {"name a fluent", {{"on", {}}}, {"s[1][1]", "on"}},
  {"name a keyword", {{"while", {}}}, {"s[1][1]", "while"}},
  {"arguments a string", {{"up", "5"}}, {"s[1][2]"}},
  {"argument a table", {{"up", {{}}}}, {"s[1][2][1]"}},
  {"argument NaN", {{"up", {0/0}}}, {"s[1][2][1]"}},
  {"argument a function", {{"open"}, {"up", {print}}}, {"s[2][2][1]"}},
  {"three elements", {{"up", {"5"}, {}}}, {"s[1]"}},
  {"201 arguments", {{"up", H.list(201, "5")}}, {"s[1][2]", "200"}},
  {"a nil hole", H.holes{{"open"}, H.NIL, {"close"}}, {"s[2]"}},
  {"a nil hole in the arguments", {{"up", H.holes{"5", H.NIL, "6"}}}, {"s[1][2][2]"}},
}
for _, case in ipairs(cases) do
  local label, s, needles = case[1], case[2], case[3]
  H.fails("Do: " .. label, needles, Do, {}, s)
  H.fails("solutions: " .. label, needles, golog.solutions, {}, s)
  H.fails("holds: " .. label, needles, holds, true, s)
  H.fails("has_fval: " .. label, needles, has_fval, {"on", {"3"}}, s)
end
"###
);

hostile!(
    /// A `nil` among the elements of any list is an error naming its index (SPEC §15 rule 2).
    nil_holes,
    r###"
H.fails("program", {"program[2]"}, Do, H.holes{{"open"}, H.NIL, {"close"}}, {})
H.fails("choice", {"program[1][3]"}, Do, {H.holes{"#", {"open"}, H.NIL, {"close"}}}, {})
H.fails("action arguments", {"program[1][2][1]"}, Do, {{"open", H.holes{H.NIL, "x"}}}, {})
H.fails("test formulas", {"program[1][2][2]"}, Do, {{"?", H.holes{true, H.NIL, true}}}, {})
H.fails("and", {"program[1][2][3]"}, Do, {{"?", H.holes{"and", true, H.NIL, true}}}, {})
H.fails("or", {"program[1][2][3]"}, Do, {{"?", H.holes{"or", false, H.NIL, true}}}, {})
H.fails("some variables", {"program[1][2][2][1]"}, Do,
  {{"?", {"some", H.holes{H.NIL, "x"}, {"on", {"x"}}}}}, {})
H.fails("pi variables", {"program[1][2][2]"}, Do, {{"pi", H.holes{"x", H.NIL, "y"}, {{"?", {"on", {"x"}}}}}}, {})
H.fails("holds and", {"formula[3]"}, holds, H.holes{"and", true, H.NIL, true})
H.fails("holds list", {"formula[2]"}, holds, H.holes{true, H.NIL, true})
H.fails("Set", {"Set[2]"}, Set, H.holes{"a", H.NIL, "c"})
H.fails("Retract", {"Retract[2]"}, Retract, "a", H.holes{"a", H.NIL, "c"})
H.fails("Member", {"Member[2]"}, Member, "z", H.holes{"a", H.NIL, "c"})
local E = H.domain(function(E) E.proc_serve[1] = H.holes{"N", H.NIL, "M"} end)
H.fails("parameters", {"D_proc.proc_serve[1][2]"}, Do, {{"proc_control"}}, {}, {env = E})
E = H.domain(function(E) E.proc_park[2] = H.holes{{"open"}, H.NIL, {"close"}} end)
H.fails("procedure body", {"D_proc.proc_park[2][2]"}, Do, {{"proc_control"}}, {}, {env = E})
"###
);

hostile!(
    /// Tables that contain themselves, at several positions: programs, statements, formulas,
    /// argument lists, procedure bodies, situations (SPEC §11, §15 rule 3).
    cycles,
    r###"
local p = {{"open"}}; p[2] = p
H.fails("program in itself", {"program[2]", "cycle"}, Do, p, {})
H.fails("solutions: program in itself", {"program[2]", "cycle"}, golog.solutions, p, {})
local q = {{"open"}, {{"close"}}}; q[2][2] = q
H.fails("program two levels down", {"program[2][2]", "cycle"}, Do, q, {})
local st = {"#", {"open"}}; st[3] = st
H.fails("choice in itself", {"program[1][3]", "cycle"}, Do, {st}, {})
local w = {"while", true, {}}; w[3][1] = w
H.fails("while body holding the while", {"program[1][3][1]", "cycle"}, Do, {w}, {})
local i = {"if", true, {}, {}}; i[4][1] = i
H.fails("else branch holding the if", {"program[1][4][1]", "cycle"}, Do, {i}, {})
local star = {"star", {}}; star[2][1] = star
H.fails("star in itself", {"program[1][2][1]", "cycle"}, Do, {star}, {})
local f = {"and", true}; f[3] = f
H.fails("and in itself", {"program[1][2][3]", "cycle"}, Do, {{"?", f}}, {})
H.fails("holds: and in itself", {"formula[3]", "cycle"}, holds, f)
local n = {"not"}; n[2] = n
H.fails("not in itself", {"program[1][2][2]", "cycle"}, Do, {{"?", n}}, {})
H.fails("holds: not in itself", {"formula[2]", "cycle"}, holds, n)
local fl = {true}; fl[2] = fl
H.fails("formula list in itself", {"program[1][2][2]"}, Do, {{"?", fl}}, {})
local imp = {"implies", true, {"or"}}; imp[3][2] = imp
H.fails("implies through or", {"program[1][2][3][2]", "cycle"}, Do, {{"?", imp}}, {})
local some = {"some", {"x"}, {"and", {"on", {"x"}}}}; some[3][3] = some
H.fails("some through and", {"program[1][2][3][3]", "cycle"}, Do, {{"?", some}}, {})
local args = {"3"}; args[2] = args
H.fails("argument list in itself", {"program[1][2]"}, Do, {{"up", args}}, {})
H.fails("atom arguments in itself", {"formula[2]"}, holds, {"on", args})
H.fails("has_fval arguments in itself", {"atom[2]"}, has_fval, {"on", args})
local vars = {"x"}; vars[2] = vars
H.fails("variable list in itself", {"program[1][2]"}, Do, {{"pi", vars, {{"?", {"on", {"x"}}}}}}, {})
local s = {{"open", {}}}; s[2] = s
H.fails("situation in itself", {"s[2]"}, Do, {}, s)
H.fails("holds: situation in itself", {"s[2]"}, holds, true, s)
local a = {"open", {}}; a[2][1] = a
H.fails("situation action in itself", {"s[1][2][1]"}, Do, {}, {a})
-- Through procedure bodies.
local E = H.domain(function(E)
  local body = {{"open"}}; body[2] = body
  E.proc_park[2] = body
end)
H.fails("procedure body in itself", {"D_proc.proc_park[2][2]", "cycle"}, Do, {{"proc_control"}}, {}, {env = E})
E = H.domain(function(E)
  local body = {{"open"}, {"#", {"close"}}}
  body[2][3] = body
  body[3] = {"if", true, body}
  E.proc_park[2] = body
end)
H.fails("procedure body in itself twice", {"D_proc.proc_park[2]", "cycle"}, Do, {{"proc_control"}}, {}, {env = E})
E = H.domain(function(E)
  local cond = {"or", {"currentFloor", {"0"}}}; cond[3] = cond
  E.proc_park[2][1][2] = cond
end)
H.fails("procedure condition in itself", {"D_proc.proc_park[2][1][2][3]", "cycle"}, Do, {{"proc_control"}}, {}, {env = E})
-- A procedure table in its own body is not a cycle of the body, and recursion is legal:
-- this one recurses with an action each time until max_depth stops it.
E = H.domain(function(E)
  E.D_proc.proc_loop = true
  E.proc_loop = {name = "loop", {}, {{"open"}, {"proc_loop"}}}
end)
H.fails("recursion is no cycle", {"max_depth (50) exceeded"}, Do, {{"proc_loop"}}, {}, {env = E, max_depth = 50})
"###
);

hostile!(
    /// Sharing is legal and checked in time linear in the distinct tables (SPEC §15 rule 3):
    /// a 60-level DAG of 2^60 paths is checked at once, and a run of it is stopped by
    /// `max_steps`.
    shared_dags,
    r###"
local leaf = {"open"}
local p = leaf
for _ = 1, 60 do p = {p, p} end
H.fails("program DAG with an error after it", {"program[2]", "fly"}, Do, {p, {"fly"}}, {})
H.fails("program DAG run", {"max_steps (1000) exhausted"}, Do, {p, {"?", false}}, {}, {max_steps = 1000})
local f = true
for _ = 1, 60 do f = {"and", f, f} end
H.fails("formula DAG with an error after it", {"program[1][2][2]", "nosuch"}, Do,
  {{"?", {f, {"nosuch"}}}}, {})
H.fails("holds: formula DAG with an error after it", {"formula[2]", "nosuch"}, holds, {f, {"nosuch"}})
-- The same procedure body shared by many procedures, and the same argument list everywhere.
local E = H.domain(function(E)
  local body = p
  for i = 1, 50 do
    E.D_proc["proc_shared" .. i] = true
    E["proc_shared" .. i] = {{}, body}
  end
  E.D_proc.proc_zz = true
  E.proc_zz = {{}, {p, {"fly"}}}
end)
H.fails("shared procedure bodies", {"D_proc.proc_zz[2][2]", "fly"}, Do, {{"proc_control"}}, {}, {env = E})
"###
);

/// Builders shared by the deep-nesting tests (prepended to their scripts).
macro_rules! deep {
    ($body:expr) => {
        concat!(
            r###"
local N = 100000
local function wrap_program(t) return {t} end
local deep = H.nest(N, {"open"}, wrap_program)
local args = H.nest(N, "3", function(t) return {t} end)
"###,
            $body
        )
    };
}

hostile!(
    /// A program nested 10^5 deep (a list holding a list ...): a static error naming the limit
    /// 200, never a stack overflow (the script runs on a 2 MiB stack).
    deep_nesting_programs,
    deep!(
        r###"
H.fails("programs", {"program[1][1]", "200"}, Do, deep, {})
H.fails("solutions: programs", {"program[1][1]", "200"}, golog.solutions, deep, {})
"###
    )
);

hostile!(
    /// `#` choices nested 10^5 deep.
    deep_nesting_choices,
    deep!(
        r###"
H.fails("choices", {"program[1][2][2]", "200"}, Do,
  {H.nest(N, {"open"}, function(t) return {"#", t} end)}, {})
"###
    )
);

hostile!(
    /// `if` statements nested 10^5 deep in their then-branches.
    deep_nesting_ifs,
    deep!(
        r###"
H.fails("ifs", {"program[1][3][3]", "200"}, Do,
  {H.nest(N, {"open"}, function(t) return {"if", true, t} end)}, {})
"###
    )
);

hostile!(
    /// `if` statements nested 10^5 deep in their else-branches.
    deep_nesting_elses,
    deep!(
        r###"
H.fails("elses", {"program[1][4][4]", "200"}, Do,
  {H.nest(N, {"open"}, function(t) return {"if", false, {}, t} end)}, {})
"###
    )
);

hostile!(
    /// `while` statements nested 10^5 deep.
    deep_nesting_whiles,
    deep!(
        r###"
H.fails("whiles", {"program[1][3][3]", "200"}, Do,
  {H.nest(N, {"open"}, function(t) return {"while", false, t} end)}, {})
"###
    )
);

hostile!(
    /// `star` statements nested 10^5 deep.
    deep_nesting_stars,
    deep!(
        r###"
H.fails("stars", {"program[1][2][2]", "200"}, Do,
  {H.nest(N, {"open"}, function(t) return {"star", t} end)}, {})
"###
    )
);

hostile!(
    /// `pi` statements nested 10^5 deep (each led by its test).
    deep_nesting_pis,
    deep!(
        r###"
H.fails("pis", {"program[1]", "200"}, Do,
  {H.nest(N, {{"?", {"on", {"x"}}}}, function(t) return {"pi", {"x"}, {{"?", {"on", {"x"}}}, t}} end)}, {})
"###
    )
);

hostile!(
    /// `not` formulas nested 10^5 deep, in a test and through `holds`.
    deep_nesting_nots,
    deep!(
        r###"
local nots = H.nest(N, true, function(t) return {"not", t} end)
H.fails("nots", {"program[1][2][2][2]", "200"}, Do, {{"?", nots}}, {})
H.fails("holds: nots", {"formula[2][2]", "200"}, holds, nots)
"###
    )
);

hostile!(
    /// `and` formulas nested 10^5 deep.
    deep_nesting_ands,
    deep!(
        r###"
local ands = H.nest(N, true, function(t) return {"and", t} end)
H.fails("ands", {"program[1][2][2][2]", "200"}, Do, {{"?", ands}}, {})
H.fails("holds: ands", {"formula[2][2]", "200"}, holds, ands)
"###
    )
);

hostile!(
    /// `or` formulas nested 10^5 deep in their last part.
    deep_nesting_ors,
    deep!(
        r###"
local ors = H.nest(N, false, function(t) return {"or", false, t} end)
H.fails("holds: ors", {"formula[3][3]", "200"}, holds, ors)
"###
    )
);

hostile!(
    /// Lists of formulas 10^5 deep: a list holds formulas, not lists, so the second
    /// level is a formula whose head is a table.
    deep_nesting_formula_lists,
    deep!(
        r###"
local lists = H.nest(N, true, function(t) return {t} end)
H.fails("holds: formula lists", {"formula[1]", "name"}, holds, lists)
H.fails("test: formula lists", {"program[1][2][1]", "name"}, Do, {{"?", lists}}, {})
"###
    )
);

hostile!(
    /// `some` formulas nested 10^5 deep, each binding through an `and`.
    deep_nesting_somes,
    deep!(
        r###"
local somes = H.nest(N, {"on", {"x"}}, function(t) return {"some", {"x"}, {"and", {"on", {"x"}}, t}} end)
H.fails("somes", {"formula[3]", "200"}, holds, somes)
"###
    )
);

hostile!(
    /// `if` statements 10^5 deep whose conditions are formulas three levels deep.
    deep_nesting_conditions,
    deep!(
        r###"
local conds = H.nest(N, {"open"}, function(t) return {"if", {"not", {"not", {"and", true}}}, t} end)
H.fails("conditions", {"program[1]", "200"}, Do, {conds}, {})
"###
    )
);

hostile!(
    /// Argument lists whose first element is nested 10^5 deep: not a term, at the place.
    deep_nesting_arguments,
    deep!(
        r###"
H.fails("action argument", {"program[1][2][1]"}, Do, {{"up", args}}, {})
H.fails("atom argument", {"formula[2][1]"}, holds, {"on", args})
H.fails("has_fval argument", {"atom[2][1]"}, has_fval, {"on", args})
H.fails("situation argument", {"s[1][2][1]"}, Do, {}, {{"up", args}})
"###
    )
);

hostile!(
    /// A procedure body and a parameter list nested 10^5 deep.
    deep_nesting_procedures,
    deep!(
        r###"
local E = H.domain(function(E) E.proc_park[2] = deep end)
H.fails("procedure body", {"D_proc.proc_park[2][1]", "200"}, Do, {{"proc_control"}}, {}, {env = E})
E = H.domain(function(E) E.proc_park[1] = args end)
H.fails("parameter list", {"D_proc.proc_park[1][1]"}, Do, {{"proc_control"}}, {}, {env = E})
"###
    )
);

hostile!(
    /// The exact boundary of COMPATIBILITY.md item 1 for programs: the program at depth 1,
    /// each statement inside it one level deeper; depth 200 works, 201 is the static error.
    /// (On a 2 MiB stack: nesting up to the limit must not overflow it either.)
    nesting_limit_boundary_programs,
    deep!(
        r###"
local s = H.ok("199 programs around a statement (depth 200)", Do, H.nest(199, {"open"}, wrap_program), {})
H.eq("depth 200 trace", H.trace(s), "open")
H.fails("200 programs around a statement (depth 201)", {"program[1]", "200"},
  Do, H.nest(200, {"open"}, wrap_program), {})
-- The same through statements: a program holding 198 nested ifs around an action puts the
-- action at depth 200; 199 ifs put it at 201.
local function ifs(n) return H.nest(n, {"open"}, function(t) return {"if", true, t} end) end
s = H.ok("198 ifs around an action (depth 200)", Do, {ifs(198)}, {})
H.eq("198 ifs: trace", H.trace(s), "open")
H.fails("199 ifs around an action (depth 201)", {"program[1][3]", "200"}, Do, {ifs(199)}, {})
"###
    )
);

hostile!(
    /// The same boundary for formulas: 200 nested `not`s hold, 201 are the static error.
    nesting_limit_boundary_formulas,
    deep!(
        r###"
local nots200 = H.nest(200, true, function(t) return {"not", t} end)
H.eq("holds at depth 200", H.ok("holds depth 200", holds, nots200), true)
H.fails("holds at depth 201", {"formula[2]", "200"}, holds, {"not", nots200})
"###
    )
);

hostile!(
    /// 10^5-element argument, parameter and variable lists: the limit of 200 (SPEC §15
    /// rule 4) with the place named; and 201 exactly.
    huge_argument_lists,
    r###"
local N = 100000
local big = H.list(N, "3")
H.fails("action", {"program[1][2]", "200"}, Do, {{"open", big}}, {})
H.fails("action 201", {"program[1][2]", "200"}, Do, {{"open", H.list(201, "3")}}, {})
H.ok("action 200", Do, {{"open", H.list(200, "3")}}, {})
H.fails("procedure call", {"program[1]"}, Do, {{"proc_park", big}}, {})
H.fails("atom", {"program[1][2][2]"}, Do, {{"?", {"on", big}}}, {})
H.fails("holds atom", {"formula[2]"}, holds, {"on", big})
H.fails("has_fval atom", {"atom[2]"}, has_fval, {"on", big})
H.fails("situation", {"s[1][2]", "200"}, Do, {}, {{"open", big}})
local vars = H.list(N, function(i) return "v" .. i end)
local body = {{"?", {"on", {"v1"}}}}
H.fails("pi variables", {"program[1][2]", "200"}, Do, {{"pi", vars, body}}, {})
H.fails("some variables", {"formula[2]", "200"}, holds, {"some", vars, {"on", {"v1"}}})
local E = H.domain(function(E) E.proc_park[1] = vars end)
H.fails("parameters", {"D_proc.proc_park[1]", "200"}, Do, {{"proc_control"}}, {}, {env = E})
E = H.domain(function(E)
  E.D_fluents.wide = true
  E.wide = {name = "wide", arity = N, initially = {}}
end)
H.fails("arity", {"D_fluents.wide", "arity"}, Do, {{"proc_control"}}, {}, {env = E})
E = H.domain(function(E)
  E.D_fluents.wide = true
  E.wide = {name = "wide", arity = 201, initially = {}}
end)
H.fails("arity 201", {"D_fluents.wide", "arity"}, Do, {{"proc_control"}}, {}, {env = E})
"###
);

hostile!(
    /// Huge but valid inputs must work (and quickly): a flat program of 10^5 statements,
    /// a choice of 10^5 failing branches, a conjunction of 10^5 parts, a situation of 10^5
    /// actions (regression through it must not recurse on the Rust stack).
    huge_valid_inputs,
    r###"
local N = 100000
local s, failure = H.ok("10^5 tests", Do, H.list(N, {"?", true}), {})
H.eq("10^5 tests: failure", failure, false)
H.eq("10^5 tests: length", rawlen(s), 0)
local branches = H.list(N, {"?", false})
table.insert(branches, 1, "#")
s, failure = H.ok("10^5 failing branches", Do, {branches}, {})
H.eq("10^5 failing branches: failure", failure, true)
local conj = H.list(N, true)
table.insert(conj, 1, "and")
H.eq("10^5 conjuncts", H.ok("holds 10^5 conjuncts", holds, conj), true)
H.eq("10^5 formula list", H.ok("holds 10^5 list", holds, H.list(N, true)), true)
local disj = H.list(N, false)
table.insert(disj, 1, "or")
H.eq("10^5 disjuncts", H.ok("holds 10^5 disjuncts", holds, disj), false)
-- A long situation: alternating up and down, so that regression calls effect axioms 10^5 times.
local long = H.list(N, function(i) return i % 2 == 1 and {"up", {"9"}} or {"down", {"1"}} end)
H.eq("holds after 10^5 actions", H.ok("holds long", holds, {"currentFloor", {"1"}}, long), true)
H.eq("on after 10^5 actions", H.ok("holds long on", holds, {"on", {"3"}}, long), true)
local s2 = H.ok("Do on a long situation", Do, {{"open"}}, long)
H.eq("Do long: length", rawlen(s2), N + 1)
local tuples = H.ok("has_fval long", has_fval, {"currentFloor", {nil}}, long)
H.eq("has_fval long", tuples[1][1], "1")
-- A long execution: 10^4 actions (the reference promises at least that much, SPEC rule 29).
local E = H.domain(function(E)
  E.D_fluents.count = true
  E.count = {name = "count", arity = 0, initially = false}
end)
local s3 = H.ok("10^4 opens", Do, H.list(10000, {"open"}), {}, {env = E})
H.eq("10^4 opens: length", rawlen(s3), 10000)
local s4 = H.ok("star, then closes", Do, {{"star", {"open"}}, {"?", {"=", 1, 1}}, H.list(3, {"close"})}, {})
H.eq("star: first execution is zero iterations", H.trace(s4), "close close close")
"###
);

// }====================================================================

// {====================================================================
// Declarations
// =====================================================================

hostile!(
    /// D_fluents / D_act / D_proc that are not sets of names, keys that are not strings,
    /// values that are not `true`, keywords and reserved names declared, names in two sets,
    /// missing and wrong tables (SPEC §2, §15 rule 9, COMPATIBILITY.md items 3, 4).
    bad_declarations,
    r###"
local P = {{"proc_control"}}
local function poss() return true end
local cases = {
  {"D_act a number", function(E) E.D_act = 5 end, {"D_act"}},
  {"D_act a string", function(E) E.D_act = "up" end, {"D_act"}},
  {"D_fluents true", function(E) E.D_fluents = true end, {"D_fluents"}},
  {"D_proc a function", function(E) E.D_proc = print end, {"D_proc"}},
  {"D_act key 1", function(E) E.D_act[1] = true end, {"D_act", "string"}},
  {"D_act key 1.5", function(E) E.D_act[1.5] = true end, {"D_act", "string"}},
  {"D_act key true", function(E) E.D_act[true] = true end, {"D_act", "string"}},
  {"D_act key a table", function(E) E.D_act[{}] = true end, {"D_act", "string"}},
  {"D_act key a function", function(E) E.D_act[print] = true end, {"D_act", "string"}},
  {"D_fluents key 7", function(E) E.D_fluents[7] = true end, {"D_fluents", "string"}},
  {"D_proc key false", function(E) E.D_proc[false] = true end, {"D_proc", "string"}},
  {"D_act value 1", function(E) E.D_act.up = 1 end, {"D_act.up", "true"}},
  {"D_act value 'true'", function(E) E.D_act.up = "true" end, {"D_act.up", "true"}},
  {"D_act value false", function(E) E.D_act.up = false end, {"D_act.up", "true"}},
  {"D_act value a table", function(E) E.D_act.up = {} end, {"D_act.up", "true"}},
  {"D_fluents value 0", function(E) E.D_fluents.on = 0 end, {"D_fluents.on", "true"}},
  {"D_proc value 'yes'", function(E) E.D_proc.proc_park = "yes" end, {"D_proc.proc_park", "true"}},
  {"D_act read raw", function(E) E.D_act = setmetatable({}, {__index = E.D_act}) end, {"up"}},
  {"name in two sets", function(E) E.D_proc.open = true end, {"open", "twice"}},
  {"fluent also an action", function(E) E.D_act.on = true end, {"on", "twice"}},
  {"declared, no table", function(E) E.D_act.jump = true end, {"D_act.jump"}},
  {"declared, a number", function(E) E.D_act.jump = true E.jump = 5 end, {"D_act.jump"}},
  {"declared, a string", function(E) E.D_fluents.lit = true E.lit = "lit" end, {"D_fluents.lit"}},
  {"declared, a function", function(E) E.D_proc.proc_x = true E.proc_x = print end, {"D_proc.proc_x"}},
  {"missing Poss", function(E) E.open = {name = "open"} end, {"D_act.open", "Poss"}},
  {"Poss a number", function(E) E.open.Poss = 5 end, {"D_act.open", "Poss"}},
  {"Poss a string", function(E) E.open.Poss = "true" end, {"D_act.open", "Poss"}},
  {"Poss true", function(E) E.open.Poss = true end, {"D_act.open", "Poss"}},
  {"Poss a callable table", function(E)
    E.open.Poss = setmetatable({}, {__call = poss}) end, {"D_act.open", "Poss"}},
  {"Poss through __index", function(E)
    E.open = setmetatable({name = "open"}, {__index = {Poss = poss}}) end, {"D_act.open", "Poss"}},
  {"missing initially", function(E) E.on.initially = nil end, {"D_fluents.on", "initially"}},
  {"initially through __index", function(E)
    E.on = setmetatable({name = "on", arity = 1}, {__index = {initially = {}}}) end,
    {"D_fluents.on", "initially"}},
  {"missing arity", function(E) E.on.arity = nil end, {"D_fluents.on", "arity"}},
  {"arity through __index", function(E)
    local init = E.on.initially
    E.on = setmetatable({name = "on", initially = init}, {__index = {arity = 1}}) end,
    {"D_fluents.on", "arity"}},
  {"arity -1", function(E) E.on.arity = -1 end, {"D_fluents.on", "arity"}},
  {"arity 1.5", function(E) E.on.arity = 1.5 end, {"D_fluents.on", "arity"}},
  {"arity '1'", function(E) E.on.arity = "1" end, {"D_fluents.on", "arity"}},
  {"arity NaN", function(E) E.on.arity = 0/0 end, {"D_fluents.on", "arity"}},
  {"arity inf", function(E) E.on.arity = math.huge end, {"D_fluents.on", "arity"}},
  {"arity true", function(E) E.on.arity = true end, {"D_fluents.on", "arity"}},
  {"arity 2^63", function(E) E.on.arity = 2^63 end, {"D_fluents.on", "arity"}},
  {"arity mininteger", function(E) E.on.arity = math.mininteger end, {"D_fluents.on", "arity"}},
  {"effect axiom a number", function(E) E.on.turnoff = 5 end, {"D_fluents.on", "turnoff"}},
  {"effect axiom a callable table", function(E)
    E.on.turnoff = setmetatable({}, {__call = poss}) end, {"D_fluents.on", "turnoff"}},
  {"effect axiom a string", function(E) E.currentFloor.up = "up" end, {"D_fluents.currentFloor", "up"}},
  {"reserved action 'initially'", function(E)
    E.D_act.initially = true E.initially = {Poss = poss} end, {"D_act.initially", "reserved"}},
  -- With fluents, an action called 'arity' or 'name' makes their fields effect axioms that are
  -- not functions (found first); without fluents, the reserved name itself.
  {"reserved action 'arity'", function(E)
    E.D_fluents = {} E.D_act.arity = true E.arity = {Poss = poss} end, {"D_act.arity", "reserved"}},
  {"reserved action 'name'", function(E)
    E.D_fluents = {} E.D_act.name = true E.name = {Poss = poss} end, {"D_act.name", "reserved"}},
  {"action 'arity' beside fluents", function(E)
    E.D_act.arity = true E.arity = {Poss = poss} end, {"D_fluents.currentFloor", "arity"}},
  {"missing parameter list", function(E) E.proc_park[1] = nil end, {"D_proc.proc_park[1]"}},
  {"parameter list a string", function(E) E.proc_park[1] = "N" end, {"D_proc.proc_park[1]"}},
  {"parameter a number", function(E) E.proc_serve[1] = {1} end, {"D_proc.proc_serve[1][1]"}},
  {"parameter a table", function(E) E.proc_serve[1] = {{}} end, {"D_proc.proc_serve[1][1]"}},
  {"parameter twice", function(E) E.proc_serve[1] = {"N", "N"} end, {"D_proc.proc_serve[1][2]", "N"}},
  {"missing body", function(E) E.proc_park[2] = nil end, {"D_proc.proc_park[2]"}},
  {"body a string", function(E) E.proc_park[2] = "open" end, {"D_proc.proc_park[2]"}},
  {"body a number", function(E) E.proc_park[2] = 5 end, {"D_proc.proc_park[2]"}},
  {"element 3", function(E) E.proc_park[3] = {} end, {"D_proc.proc_park[3]"}},
  {"element 7", function(E) E.proc_park[7] = {} end, {"D_proc.proc_park[7]"}},
  {"procedure read raw", function(E)
    E.proc_park = setmetatable({}, {__index = E.proc_park}) end, {"D_proc.proc_park[1]"}},
  {"an unreached broken procedure", function(E)
    E.D_proc.proc_zzz = true E.proc_zzz = {{}, {{"fly"}}} end, {"D_proc.proc_zzz[2][1]", "fly"}},
}
for _, stmt in ipairs({"?", "#", "if", "while", "star", "pi"}) do
  cases[#cases + 1] = {"statement keyword '" .. stmt .. "' as an action", function(E)
    E.D_act[stmt] = true E[stmt] = {Poss = poss} end, {"D_act." .. stmt, "keyword"}}
  cases[#cases + 1] = {"statement keyword '" .. stmt .. "' as a procedure", function(E)
    E.D_proc[stmt] = true E[stmt] = {{}, {}} end, {"D_proc." .. stmt, "keyword"}}
end
for _, kw in ipairs({"and", "or", "not", "implies", "some", "all", "=", "~=", "<", "<=", ">", ">="}) do
  cases[#cases + 1] = {"formula keyword '" .. kw .. "' as a fluent", function(E)
    E.D_fluents[kw] = true E[kw] = {arity = 0, initially = false} end, {"D_fluents." .. kw, "keyword"}}
  cases[#cases + 1] = {"formula keyword '" .. kw .. "' as an action", function(E)
    E.D_act[kw] = true E[kw] = {Poss = poss} end, {"D_act." .. kw, "keyword"}}
end
for _, case in ipairs(cases) do
  local label, tweak, needles = case[1], case[2], case[3]
  local E = H.domain(tweak)
  H.fails("Do: " .. label, needles, Do, P, {}, {env = E})
  H.fails("solutions: " .. label, needles, golog.solutions, P, {}, {env = E})
end
-- holds and has_fval read only what they name (rule 24): a broken procedure or an unrelated
-- broken action does not stop them.
local E = H.domain(function(E) E.proc_park[2] = "broken" E.open = {} end)
H.eq("holds ignores unrelated declarations", H.ok("holds", holds, {"on", {"3"}}, {}, {env = E}), true)
H.eq("has_fval ignores unrelated declarations", H.ok("has_fval", has_fval, {"on", {"5"}}, {}, {env = E}), true)
-- A fluent with a keyword as its name, in has_fval.
E = H.domain(function(E) E.D_fluents["and"] = true E["and"] = {arity = 0, initially = true} end)
H.fails("has_fval: keyword fluent", {"and"}, has_fval, {"and"}, {}, {env = E})
"###
);

// }====================================================================

// {====================================================================
// Axioms
// =====================================================================

hostile!(
    /// Axioms that raise: string and non-string error values, tables with and without
    /// `__tostring`, a `__tostring` that raises or returns a non-string, errors from nested
    /// helper calls, yields across the native call (SPEC §11: `golog: turnoff.Poss(3): ...`).
    axiom_errors,
    r###"
local function raising_poss(v)
  return H.domain(function(E) E.open.Poss = function() error(v, 0) end end)
end
local P = {{"open"}}
local function expect_poss(label, v, needles)
  local E = raising_poss(v)
  table.insert(needles, 1, "open.Poss()")
  H.fails("Do: " .. label, needles, Do, P, {}, {env = E})
  local it = H.ok("solutions: " .. label .. " (the call)", golog.solutions, P, {}, {env = E})
  H.fails("iterator: " .. label, needles, it)
  H.eq("iterator after an error: " .. label, H.ok("iterator again", it), nil)
end
expect_poss("a string", "boom", {"boom"})
expect_poss("a number", 42, {"42"})
expect_poss("a float", 0.5, {"0.5"})
expect_poss("true", true, {"true"})
expect_poss("nil", nil, {"nil"})
expect_poss("a table", {}, {"table"})
expect_poss("a function", print, {"function"})
expect_poss("a table with __tostring", setmetatable({}, {__tostring = function() return "custom boom" end}),
  {"custom boom"})
expect_poss("a table whose __tostring raises",
  setmetatable({}, {__tostring = function() error("tostring exploded") end}), {})
expect_poss("a table whose __tostring returns a number",
  setmetatable({}, {__tostring = function() return 42 end}), {})
expect_poss("a table whose __tostring returns a table",
  setmetatable({}, {__tostring = function() return {} end}), {})
expect_poss("a string of 10^6 bytes", string.rep("x", 1000000), {"xxxxxxxx"})
expect_poss("a string with NUL bytes", "nul\0byte", {"nul"})
-- With the action's arguments in the origin.
local E = H.domain(function(E) E.up.Poss = function(N) error("no way up to " .. N, 0) end end)
H.fails("Poss with arguments", {"up.Poss(5)", "no way up to 5"}, Do, {{"up", {"5"}}}, {}, {env = E})
-- Effect axioms and initially.
E = H.domain(function(E) E.on.turnoff = function() error("effect boom", 0) end end)
H.fails("effect axiom", {"on.turnoff(3)", "effect boom"}, Do, {{"turnoff", {"3"}}, {"?", {"on", {"5"}}}}, {}, {env = E})
H.fails("effect axiom via holds", {"on.turnoff(3)", "effect boom"}, holds, {"on", {"5"}}, {{"turnoff", {"3"}}}, {env = E})
E = H.domain(function(E) E.on.initially = function() error(setmetatable({}, {__tostring = function() return "init boom" end})) end end)
H.fails("initially", {"on.initially()", "init boom"}, Do, {{"?", {"on", {"3"}}}}, {}, {env = E})
H.fails("initially via has_fval", {"on.initially()", "init boom"}, has_fval, {"on", {nil}}, {}, {env = E})
-- An axiom whose nested helper call is itself malformed.
E = H.domain(function(E) E.open.Poss = function(s) return holds({"nosuch"}, s) end end)
H.fails("nested holds error", {"open.Poss()", "nosuch"}, Do, P, {}, {env = E})
E = H.domain(function(E) E.open.Poss = function(s) return has_fval({"on", {{}}}, s) end end)
H.fails("nested has_fval error", {"open.Poss()", "atom[2][1]"}, Do, P, {}, {env = E})
-- An axiom that calls a missing global.
E = H.domain(function(E) E.open.Poss = function() return no_such_function() end end)
H.fails("calling nil", {"open.Poss()", "no_such_function"}, Do, P, {}, {env = E})
-- An axiom that yields, from inside a coroutine: an error, not a crash.
E = H.domain(function(E) E.open.Poss = function() coroutine.yield("sneaky") return true end end)
local co = coroutine.wrap(function() return Do(P, {}, {env = E}) end)
local ok, e = pcall(co)
assert(not ok, "a yielding Poss: expected an error, got " .. tostring(e))
assert(type(e) == "string" and e:find("golog: ", 1, true) and e:find("open.Poss()", 1, true),
  "a yielding Poss: " .. tostring(e))
H.usable("after a yielding Poss")
-- A Poss that collects garbage on every call, with a deep search behind it.
E = H.domain(function(E)
  for _, name in ipairs({"up", "down", "turnoff", "open", "close"}) do
    local poss = E[name].Poss
    E[name].Poss = function(...) collectgarbage("collect") return poss(...) end
  end
end)
local it = golog.solutions({{"proc_control"}}, {}, {env = E})
H.eq("full collection in every Poss", H.trace(it()), H.ELEVATOR_TRACE)
H.eq("full collection: second", H.trace(it()), "up(5) turnoff(5) open close down(3) turnoff(3) open close down(0) open")
H.eq("full collection: end", it(), nil)
"###
);

hostile!(
    /// Axioms that return garbage: values of the wrong shape (non-tables, tuples of the wrong
    /// length, non-terms, NaN, functions, cycles, holes, 10^5-wide tuples) from `initially`,
    /// as table-valued `initially`, and from effect axioms (SPEC §15 rule 21); `Poss` results
    /// that are merely truthy; and `prev` is never a table the domain gave.
    axiom_garbage,
    r###"
local function cyclic() local t = {} t[1] = t return t end
local function cyclic_tuple() local u = {} u[1] = u return {u} end
local garbage = {
  {"a number", 5}, {"a string", "3"}, {"true", true}, {"a function", print},
  {"a tuple that is a string", {"3"}}, {"a tuple of two", {{"3", "5"}}}, {"an empty tuple", {{}}},
  {"a table term", {{{}}}}, {"a NaN term", {{0/0}}}, {"a function term", {{print}}},
  {"a hole", {{"3"}, nil, {"5"}}}, {"a cycle", cyclic()}, {"a cyclic tuple", cyclic_tuple()},
  {"a 10^5-wide tuple", {H.list(100000, "3")}}, {"a coroutine", coroutine.create(function() end)},
}
for _, case in ipairs(garbage) do
  local label, v = case[1], case[2]
  local E = H.domain(function(E) E.on.initially = function() return v end end)
  H.fails("initially() gives " .. label, {"fluent on"}, Do, {{"?", {"on", {"3"}}}}, {}, {env = E})
  H.fails("holds: initially() gives " .. label, {"fluent on"}, holds, {"on", {"3"}}, {}, {env = E})
  H.fails("has_fval: initially() gives " .. label, {"fluent on"}, has_fval, {"on", {nil}}, {}, {env = E})
  if type(v) ~= "function" then
    E = H.domain(function(E) E.on.initially = v end)
    H.fails("initially = " .. label, {"fluent on"}, Do, {{"?", {"on", {"3"}}}}, {}, {env = E})
  end
  E = H.domain(function(E) E.on.turnoff = function() return v end end)
  H.fails("effect gives " .. label, {"fluent on"}, Do, {{"turnoff", {"3"}}, {"?", {"on", {"5"}}}}, {}, {env = E})
  -- Met only through a Poss (the elevator's up/down query currentFloor).
  E = H.domain(function(E) E.currentFloor.initially = function() return v end end)
  H.fails("currentFloor gives " .. label, {"fluent currentFloor"}, Do, {{"proc_control"}}, {}, {env = E})
end
-- Arity 0: exactly true, false or nil.
for _, case in ipairs({{"1", 1}, {"'true'", "true"}, {"{}", {}}, {"{true}", {true}}, {"NaN", 0/0}, {"print", print}}) do
  local E = H.domain(function(E)
    E.D_fluents.lit = true
    E.lit = {name = "lit", arity = 0, initially = function() return case[2] end}
  end)
  H.fails("arity 0 gives " .. case[1], {"fluent lit"}, holds, {"lit"}, {}, {env = E})
end
-- Values are read raw: a metatable cannot add tuples.
local E = H.domain(function(E)
  E.on.initially = function()
    return setmetatable({{"3"}}, {__index = function() return {"5"} end, __len = function() return 2 end})
  end
end)
H.eq("value read raw", H.ok("raw value", holds, {"on", {"5"}}, {}, {env = E}), false)
-- Truthy garbage from Poss is just truthy.
for _, case in ipairs({{"a table", {}}, {"a function", print}, {"NaN", 0/0}, {"0", 0}, {"''", ""},
                       {"a cycle", cyclic()}, {"a table with a raising __index",
                         setmetatable({}, {__index = function() error("touched") end})}}) do
  E = H.domain(function(E) E.open.Poss = function() return case[2] end end)
  local s, failure = H.ok("Poss gives " .. case[1], Do, {{"open"}}, {}, {env = E})
  H.eq("Poss gives " .. case[1] .. ": trace", H.trace(s), "open")
end
E = H.domain(function(E) E.open.Poss = function() return nil, true end end)
local s, failure = H.ok("Poss gives nil, true", Do, {{"open"}}, {}, {env = E})
H.eq("Poss gives nil, true: failure", failure, true)
-- prev is never the table initially gave (table-valued or returned each time).
local T = {{"3"}, {"5"}}
local snap = H.snapshot(T)
E = H.domain(function(E) E.on.initially = function() return T end end)
s = H.ok("initially returns a shared table", Do, {{"proc_control"}}, {}, {env = E})
H.eq("shared initially: trace", H.trace(s), H.ELEVATOR_TRACE)
assert(H.unchanged(snap), "initially's table was modified through prev")
E = H.domain(function(E) E.on.initially = T end)
s = H.ok("table-valued initially", Do, {{"proc_control"}}, {}, {env = E})
H.eq("table-valued initially: trace", H.trace(s), H.ELEVATOR_TRACE)
assert(H.unchanged(snap), "the table-valued initially was modified through prev")
-- An effect axiom that returns its situation argument (a list of actions: the wrong shape).
E = H.domain(function(E) E.on.turnoff = function(N, prev, s) return s end end)
H.fails("effect returns s", {"fluent on"}, Do, {{"open"}, {"turnoff", {"3"}}, {"?", {"on", {"5"}}}}, {}, {env = E})
"###
);

hostile!(
    /// Axioms that modify the situation table they were handed: append, remove, overwrite,
    /// put holes, cycles and metatables in it, put tables of their own in it (SPEC §15 rule
    /// 22: unspecified result, but never a crash, a hang or a modified input; a backend that
    /// writes over the entry tables it made must not write over these).
    axiom_mutates_situation,
    r###"
local planted_entry, planted_args = {"up", {1}}, {"x"}
local planted = H.snapshot({planted_entry, planted_args})
local mutations = {
  append = function(s) s[#s + 1] = {"open", {}} end,
  remove = function(s) table.remove(s) end,
  clear = function(s) for i = rawlen(s), 1, -1 do s[i] = nil end end,
  garbage = function(s) for i = 1, rawlen(s) do s[i] = "garbage" end end,
  args = function(s)
    for i = 1, rawlen(s) do
      local a = rawget(s, i)
      if type(a) == "table" then
        a[1] = 5
        if type(a[2]) == "table" then a[2][1] = {} a[2][2] = 0/0 end
      end
    end
  end,
  hole = function(s) s[1] = nil s[3] = {"open"} end,
  metatable = function(s)
    if getmetatable(s) == nil then
      setmetatable(s, {__index = function() error("boom from __index") end,
        __len = function() return 1e9 end,
        __newindex = function() error("boom from __newindex") end,
        __pairs = function() error("boom from __pairs") end})
    end
  end,
  cycle = function(s) s[#s + 1] = s end,
  far = function(s) s[1000000] = {"open"} end,
  keys = function(s) s.name = "x" s[{}] = true s[-1] = {"open"} end,
  plant = function(s)
    local n = rawlen(s)
    if n > 0 then s[n] = planted_entry end
  end,
  plant_args = function(s)
    for i = 1, rawlen(s) do
      local a = rawget(s, i)
      if type(a) == "table" then a[2] = planted_args end
    end
  end,
}
local names = {}
for name in pairs(mutations) do names[#names + 1] = name end
table.sort(names)
for _, name in ipairs(names) do
  local m = mutations[name]
  for _, when in ipairs({"before", "after"}) do
    local E = H.domain(function(E)
      for _, a in ipairs({"up", "down", "turnoff", "open", "close"}) do
        local poss = E[a].Poss
        E[a].Poss = function(...)
          local s = select(select("#", ...), ...)
          if when == "before" then m(s) end
          local r = poss(...)
          if when == "after" then m(s) end
          return r
        end
      end
      local turnoff = E.on.turnoff
      E.on.turnoff = function(N, prev, s)
        if when == "before" then m(s) end
        local r = turnoff(N, prev, s)
        if when == "after" then m(s) end
        return r
      end
    end)
    local label = "Poss and effects " .. name .. " (" .. when .. ")"
    -- A non-empty input situation, which must come back unmodified.
    local s0 = {{"close", {}}, {"open"}}
    H.survives("Do: " .. label, Do, {{"proc_control"}}, s0, {env = E, max_steps = 1000})
    local ok, it = H.survives("solutions: " .. label, golog.solutions, {{"proc_control"}}, s0, {env = E, max_steps = 1000})
    if ok then
      for _ = 1, 5 do
        local ok_step, s2 = H.survives("iterator: " .. label, it)
        if not ok_step or s2 == nil then break end
      end
    end
    H.survives("holds: " .. label, holds, {"on", {"5"}}, {{"turnoff", {"3"}}}, {env = E})
  end
end
local same, why = H.unchanged(planted)
H.eq("the tables the axioms put into s: unchanged (" .. tostring(why) .. ")", same, true)
"###
);

hostile!(
    /// Axioms that modify the program, D_proc and procedure tables while the search runs:
    /// the search works on what it read at the call (SPEC §15 rule 28). (Only what the search
    /// alone reads is changed: whether `has_fval` inside an axiom sees a changed D_act or
    /// fluent table is a separate question.)
    axiom_mutates_domain,
    r###"
local program = {{"proc_control"}}
local E
E = H.domain(function(E)
  local poss = E.open.Poss
  E.open.Poss = function(...)
    program[1] = "garbage"
    program[2] = program
    E.D_proc = 5
    E.proc_park[2] = {{"fly"}}
    E.proc_serve[1] = "junk"
    E.proc_control[2] = nil
    return poss(...)
  end
end)
local ok, s = pcall(Do, program, {}, {env = E})
assert(ok, "a domain rewritten mid-search: " .. tostring(s))
H.eq("a domain rewritten mid-search: trace", H.trace(s), H.ELEVATOR_TRACE)
H.usable("after the domain was rewritten")
-- And through solutions: the iterator keeps its snapshot of the program and procedures.
program = {{"proc_control"}}
E = H.domain()
local it = golog.solutions(program, {}, {env = E})
program[1] = 7
E.D_proc = "broken"
E.proc_control[2] = {{"fly"}}
H.eq("snapshot: first", H.trace(it()), H.ELEVATOR_TRACE)
"###
);

// }====================================================================

// {====================================================================
// Metatables on inputs
// =====================================================================

hostile!(
    /// Programs, statements, formulas, argument lists, situations, domain tables and values
    /// with metatables (`__index`, `__len`, `__pairs`, `__eq`, `__newindex`, ...): read raw, no
    /// metamethod ever called (SPEC §15 rule 1).
    metatables_on_inputs,
    r###"
local counter = {}
local function spy(t) return setmetatable(t, H.spy(counter)) end
local function no_calls(label)
  local n = H.count(counter)
  if n ~= 0 then
    local which = {}
    for k, v in pairs(counter) do which[#which + 1] = k .. "=" .. v end
    error(label .. ": " .. n .. " metamethod calls (" .. table.concat(which, ", ") .. ")", 0)
  end
end
-- An empty program whose metatable pretends it holds statements.
local s, failure = H.ok("program proxy", Do, spy({}), {})
H.eq("program proxy: length", rawlen(s), 0)
H.eq("program proxy: failure", failure, false)
no_calls("program proxy")
-- A choice of no branches (raw), whatever __index says.
s, failure = H.ok("statement proxy", Do, {spy({"#"})}, {})
H.eq("statement proxy: failure", failure, true)
no_calls("statement proxy")
-- An action whose arguments exist only through __index.
s = H.ok("action proxy", Do, {spy({"open"})}, {})
H.eq("action proxy: trace", H.trace(s), "open")
no_calls("action proxy")
s = H.ok("argument list proxy", Do, {{"open", spy({})}}, {})
H.eq("argument list proxy: trace", H.trace(s), "open")
no_calls("argument list proxy")
-- Formulas.
H.eq("or proxy", H.ok("holds or proxy", holds, spy({"or"})), false)
H.eq("and proxy", H.ok("holds and proxy", holds, spy({"and"})), true)
H.eq("formula list proxy", H.ok("holds list proxy", holds, spy({})), true)
H.eq("atom arguments proxy", H.ok("holds atom proxy", holds, {"on", spy({"3"})}), true)
H.eq("test proxy", select(2, H.ok("test proxy", Do, {{"?", spy({"or"})}}, {})), true)
H.eq("has_fval atom proxy", H.ok("has_fval proxy", has_fval, spy({"on", {"4"}})), false)
no_calls("formulas")
-- Situations.
s = H.ok("situation proxy", Do, {{"proc_control"}}, spy({}))
H.eq("situation proxy: trace", H.trace(s), H.ELEVATOR_TRACE)
s = H.ok("situation action proxy", Do, {}, {spy({"open"}), {"close", spy({})}})
H.eq("situation action proxy: trace", H.trace(s), "open close")
H.eq("holds situation proxy", H.ok("holds s proxy", holds, {"on", {"3"}}, spy({{"turnoff", {"3"}}})), false)
no_calls("situations")
-- Domain tables and sets: a spy metatable on each of them changes nothing.
local E = H.domain(function(E)
  for _, name in ipairs({"D_fluents", "D_act", "D_proc", "on", "currentFloor", "up", "down",
                         "turnoff", "open", "close", "proc_goFloor", "proc_serve", "proc_park",
                         "proc_control"}) do
    spy(E[name])
  end
  spy(E.proc_control[2])
  spy(E.proc_serve[1])
end)
s = H.ok("domain proxies", Do, {{"proc_control"}}, {}, {env = E})
H.eq("domain proxies: trace", H.trace(s), H.ELEVATOR_TRACE)
no_calls("domain proxies")
-- Values with spies: initially gives a spied list of spied tuples.
E = H.domain(function(E)
  E.on.initially = function() return spy({spy({"3"}), spy({"5"})}) end
end)
s = H.ok("value proxies", Do, {{"proc_control"}}, {}, {env = E})
H.eq("value proxies: trace", H.trace(s), H.ELEVATOR_TRACE)
no_calls("value proxies")
-- Terms: a table with __eq is still not a term.
H.fails("__eq table term", {"program[1][2][1]"}, Do, {{"open", {spy({})}}}, {})
H.fails("__eq table operand", {"program[1][2][2]"}, Do, {{"?", {"=", spy({}), 1}}}, {})
-- Proxies that forward everything to a real program: still empty when read raw.
local real = {{"open"}, {"close"}}
local proxy = setmetatable({}, {__index = real, __len = function() return #real end,
  __pairs = function() return next, real, nil end})
s = H.ok("forwarding proxy", Do, proxy, {})
H.eq("forwarding proxy: trace", H.trace(s), "")
-- Metamethods that raise if touched.
local mine = setmetatable({}, {__index = function() error("touched __index") end,
  __len = function() error("touched __len") end, __newindex = function() error("touched __newindex") end})
s = H.ok("raising metamethods", Do, mine, mine)
H.eq("raising metamethods: trace", H.trace(s), "")
s = H.ok("raising metamethods in a statement", Do, {setmetatable({"open"}, getmetatable(mine))}, {})
H.eq("raising metamethods in a statement: trace", H.trace(s), "open")
"###
);

hostile!(
    /// Finalizers (`__gc`) that call into golog while golog runs: collected garbage whose
    /// `__gc` calls `Do`, `holds` and `solutions` at whatever allocation the collector picks.
    finalizers_reenter,
    r###"
local results = {ok = 0, golog_errors = 0, other = {}}
local function note(ok, e)
  if ok then results.ok = results.ok + 1
  elseif type(e) == "string" and e:find("golog: ", 1, true) then results.golog_errors = results.golog_errors + 1
  else results.other[#results.other + 1] = tostring(e) end
end
local mt = {__gc = function()
  note(pcall(Do, {{"proc_control"}}, {}))
  note(pcall(holds, {"on", {"3"}}))
  note(pcall(Do, {{"fly"}}, {}))
  local ok, it = pcall(golog.solutions, {{"open"}}, {})
  if ok then note(pcall(it)) end
end}
-- Lua 5.4's generational mode, then back to incremental, collecting often; Lua 5.1 and
-- LuaJIT have neither mode, and only their userdata run __gc (newproxy makes one).
if pcall(collectgarbage, "generational") then
  collectgarbage("incremental", 100, 100)
else
  collectgarbage("setpause", 100)
  collectgarbage("setstepmul", 100)
end
local function finalizable()
  if newproxy then
    local u = newproxy(true)
    getmetatable(u).__gc = mt.__gc
    return u
  end
  return setmetatable({}, mt)
end
for round = 1, 20 do
  for _ = 1, 200 do finalizable() end
  local ok, s = pcall(Do, {{"proc_control"}}, {})
  assert(ok, "Do while finalizers run: " .. tostring(s))
  H.eq("Do while finalizers run", H.trace(s), H.ELEVATOR_TRACE)
  local ok2, e = pcall(Do, {{"proc_control"}, {"fly"}}, {})
  assert(not ok2 and type(e) == "string" and e:find("golog: ", 1, true), "a failing Do while finalizers run: " .. tostring(e))
end
collectgarbage("collect")
collectgarbage("collect")
assert(#results.other == 0, "finalizer calls raised non-golog errors: " .. table.concat(results.other, " | "))
assert(results.ok > 0, "no finalizer call succeeded")
"###
);

// }====================================================================

// {====================================================================
// Re-entry, limits, memory
// =====================================================================

hostile!(
    /// `Do` and `solutions` called from inside an axiom, and an iterator resumed inside one,
    /// its own search included (SPEC §15 rule 23).
    do_inside_axiom,
    r###"
local NEEDLE = "golog: Do called from inside an axiom"
local captured = {}
local E = H.domain(function(E)
  E.open.Poss = function()
    captured.Do = {pcall(Do, {{"close"}}, {})}
    captured.solutions = {pcall(golog.solutions, {{"close"}}, {})}
    return true
  end
end)
local s = H.ok("caught inside Poss", Do, {{"open"}}, {}, {env = E})
H.eq("caught inside Poss: trace", H.trace(s), "open")
for _, name in ipairs({"Do", "solutions"}) do
  local r = captured[name]
  assert(r and r[1] == false, name .. " inside Poss did not raise")
  assert(type(r[2]) == "string" and r[2]:find(NEEDLE, 1, true), name .. " inside Poss: " .. tostring(r[2]))
end
-- Uncaught: it propagates with the axiom's origin.
E = H.domain(function(E) E.open.Poss = function() return Do({{"close"}}, {}) end end)
H.fails("Do inside Poss", {NEEDLE, "open.Poss()"}, Do, {{"open"}}, {}, {env = E})
E = H.domain(function(E) E.on.initially = function() return Do({{"close"}}, {}) end end)
H.fails("Do inside initially", {NEEDLE, "on.initially()"}, Do, {{"?", {"on", {"3"}}}}, {}, {env = E})
H.fails("Do inside initially under holds", {NEEDLE, "on.initially()"}, holds, {"on", {"3"}}, {}, {env = E})
E = H.domain(function(E) E.on.turnoff = function() golog.solutions({{"close"}}, {}) return {} end end)
H.fails("solutions inside an effect", {NEEDLE, "on.turnoff(3)"}, Do, {{"turnoff", {"3"}}, {"?", {"on", {"5"}}}}, {}, {env = E})
-- An iterator made outside, resumed inside an axiom; it stays usable outside.
local outer = golog.solutions({{"close"}}, {})
E = H.domain(function(E) E.open.Poss = function() return outer() end end)
H.fails("iterator resumed inside Poss", {NEEDLE, "open.Poss()"}, Do, {{"open"}}, {}, {env = E})
H.eq("the iterator stays usable outside", H.trace(H.ok("outer iterator", outer)), "close")
-- An iterator resumed inside its own search.
local it
E = H.domain(function(E) E.open.Poss = function() return it() end end)
it = golog.solutions({{"open"}}, {}, {env = E})
H.fails("iterator resumed inside its own search", {NEEDLE, "open.Poss()"}, it)
-- holds inside an axiom inside holds is fine, and Do after all this works.
E = H.domain(function(E) E.on.initially = function() return holds({"currentFloor", {"4"}}) and {{"3"}} or {} end end)
H.eq("holds inside initially", H.ok("holds in holds", holds, {"on", {"3"}}, {}, {env = E}), true)
"###
);

/// A domain with recursive procedures (prepended to the recursion tests' scripts).
macro_rules! recursive {
    ($body:expr) => {
        concat!(
            r###"
local E = H.domain(function(E)
  E.D_proc.proc_act = true
  E.proc_act = {{}, {{"open"}, {"proc_act"}}}
  E.D_proc.proc_idle = true
  E.proc_idle = {{}, {{"proc_idle"}}}
  E.D_proc.proc_left = true
  E.proc_left = {{}, {{"#", {{"proc_left"}, {"open"}}, {"open"}}}}
  E.D_proc.proc_a = true
  E.proc_a = {{}, {{"proc_b"}}}
  E.D_proc.proc_b = true
  E.proc_b = {{}, {{"?", true}, {"proc_a"}}}
end)
"###,
            $body
        )
    };
}

hostile!(
    /// A `star` or `while` that would act forever is stopped by `max_steps` with an error
    /// naming the limit (SPEC §15 rule 25).
    limits_star_max_steps,
    r###"
H.fails("star of open, then false", {"max_steps (1000) exhausted"}, Do,
  {{"star", {"open"}}, {"?", false}}, {}, {max_steps = 1000})
"###
);

hostile!(
    /// Nested stars and a `while true` that acts, stopped by `max_steps`.
    limits_nested_loops_max_steps,
    r###"
H.fails("while true with an action", {"max_steps (300) exhausted"}, Do,
  {{"while", true, {"open"}}}, {}, {max_steps = 300})
H.fails("star in star", {"max_steps (500) exhausted"}, Do,
  {{"star", {{"star", {"open"}}, {"close"}}}, {"?", false}}, {}, {max_steps = 500})
H.fails("small star", {"max_steps (20) exhausted"}, Do,
  {{"star", {"open"}}, {"?", false}}, {}, {max_steps = 20})
"###
);

hostile!(
    /// `solutions` over an infinite star: 101 executions (0..100 opens), then the 101st reach
    /// raises, and the iterator gives `nil` afterwards (rules 25, 28).
    limits_solutions_infinite_star,
    r###"
local it = golog.solutions({{"star", {"open"}}}, {}, {max_steps = 100})
local n, ok, e = 0, true, nil
while true do
  ok, e = pcall(it)
  if not ok or e == nil then break end
  n = n + 1
  if n > 1000 then break end
end
assert(not ok, "solutions of an infinite star ended without an error after " .. n)
assert(type(e) == "string" and e:find("golog: ", 1, true) and e:find("max_steps (100) exhausted", 1, true),
  "solutions of an infinite star: " .. tostring(e))
H.eq("executions before the limit", n, 101)
H.eq("iterator after the limit", it(), nil)
"###
);

hostile!(
    /// Unbounded recursion (with and without actions, left, mutual) stops at the default
    /// `max_depth` of 1000 with an error naming it (rule 26).
    limits_recursion_max_depth,
    recursive!(
        r###"
H.fails("recursion with an action", {"max_depth (1000) exceeded"}, Do, {{"proc_act"}}, {}, {env = E})
H.fails("recursion without an action", {"max_depth (1000) exceeded"}, Do, {{"proc_idle"}}, {}, {env = E})
H.fails("left recursion", {"max_depth (1000) exceeded"}, Do, {{"proc_left"}}, {}, {env = E})
H.fails("mutual recursion", {"max_depth (1000) exceeded"}, Do, {{"proc_a"}}, {}, {env = E})
"###
    )
);

hostile!(
    /// 10^5 active procedure calls that perform no action must not exhaust the Rust stack
    /// (the evaluator never recurses on search size): the limit, not a crash.
    limits_deep_recursion,
    recursive!(
        r###"
H.fails("10^5-deep recursion", {"max_depth (100000) exceeded"}, Do, {{"proc_idle"}}, {}, {env = E, max_depth = 100000})
"###
    )
);

hostile!(
    /// The same with an action in every call: 10^5 actions and 10^5 active calls.
    limits_deep_recursion_acting,
    recursive!(
        r###"
H.fails("10^5-deep recursion with actions", {"max_depth (100000) exceeded"}, Do, {{"proc_act"}}, {}, {env = E, max_depth = 100000})
"###
    )
);

hostile!(
    /// A long continuation without procedures: 10^5 nested `#` choices of a test, each
    /// followed by more of the program, which the search must unwind (and drop) without
    /// recursing.
    limits_long_continuation,
    r###"
local p = H.list(20000, {{"#", {"?", true}, {"?", false}}, {"open"}})
p[#p + 1] = {"?", false}
local s, failure = H.ok("20000 choices and actions, then false", Do, p, {})
H.eq("long continuation: failure", failure, true)
H.eq("long continuation: longest", rawlen(s), 20000)
H.fails("the same, stopped by max_steps", {"max_steps (10000) exhausted"}, Do, p, {}, {max_steps = 10000})
"###
);

hostile!(
    /// Loops whose iterations perform no action end by themselves (SPEC §8): no hang.
    loops_without_actions_end,
    r###"
local s, failure = H.ok("while true doing nothing", Do, {{"while", true, {{"?", true}}}}, {})
H.eq("while true doing nothing: failure", failure, true)
s, failure = H.ok("star doing nothing, then false", Do, {{"star", {"?", true}}, {"?", false}}, {})
H.eq("star doing nothing: failure", failure, true)
s, failure = H.ok("nested stars doing nothing", Do, {{"star", {{"star", {"?", true}}, {"?", true}}}, {"?", false}}, {})
H.eq("nested stars doing nothing: failure", failure, true)
local count = 0
for _ in golog.solutions({{"star", {"?", true}}}, {}) do
  count = count + 1
  if count > 10 then break end
end
H.eq("solutions of a star doing nothing", count, 1)
"###
);

hostile!(
    /// Memory stays bounded over 1000 rounds of failing calls (static errors, axiom errors,
    /// exhausted limits, abandoned iterators): neither the Lua heap nor the process grows
    /// without bound.
    memory_bounded,
    r###"
local E = H.domain(function(E) E.open.Poss = function() error("boom") end end)
local deep = H.nest(1000, {"open"}, function(t) return {t} end)
local wide = H.list(2000, {"?", true})
wide[#wide + 1] = {"fly"}
local function rss_kb()
  local f = io and io.open("/proc/self/status")
  if not f then return nil end
  local text = f:read("*a")
  f:close()
  return tonumber(text:match("VmRSS:%s*(%d+)"))
end
local function round()
  pcall(Do, {{"fly"}}, {})
  pcall(Do, wide, {})
  pcall(Do, deep, {})
  pcall(Do, {{"star", {"open"}}, {"?", false}}, {}, {max_steps = 20})
  pcall(Do, {{"open"}}, {}, {env = E})
  pcall(Do, {{"proc_control"}, {"?", false}}, {})
  local it = golog.solutions({{"proc_control"}}, {})
  it()
  pcall(holds, {"nosuch"})
  pcall(has_fval, {"on", {{}}})
end
for _ = 1, 100 do round() end
collectgarbage("collect") collectgarbage("collect")
local lua_before, rss_before = collectgarbage("count"), rss_kb()
for _ = 1, 1000 do round() end
collectgarbage("collect") collectgarbage("collect")
local lua_after, rss_after = collectgarbage("count"), rss_kb()
assert(lua_after - lua_before < 1024,
  string.format("the Lua heap grew by %.0f KB over 1000 rounds (%.0f -> %.0f)", lua_after - lua_before, lua_before, lua_after))
if rss_before and rss_after then
  assert(rss_after - rss_before < 64 * 1024,
    string.format("the process grew by %d KB over 1000 rounds (%d -> %d)", rss_after - rss_before, rss_before, rss_after))
end
"###
);

// }====================================================================

hostile!(
    /// The Rust heap (which the embedded Lua 5.4 and 5.1 share; LuaJIT keeps its own) stops
    /// growing: of two windows of 2000 calls of each kind after a warm-up, the second grows
    /// by at most 64 KiB. A leak of native state per call (an `Rc` cycle, a forgotten
    /// reference) shows here even when `collectgarbage("count")` cannot see it. Each kind is
    /// measured alone.
    rust_heap_bounded,
    r###"
local E = H.domain(function(E) E.open.Poss = function() error("boom") end end)
local kinds = {
  {"Do, success", function() Do({{"proc_control"}}, {}) end},
  {"Do, failure", function() Do({{"proc_control"}, {"?", false}}, {}) end},
  {"Do, static error", function() pcall(Do, {{"fly"}}, {}) end},
  {"Do, axiom error", function() pcall(Do, {{"open"}}, {}, {env = E}) end},
  {"Do, max_steps", function() pcall(Do, {{"star", {"open"}}, {"?", false}}, {}, {max_steps = 20}) end},
  {"solutions, exhausted", function() for _ in golog.solutions({{"proc_control"}}, {}) do end end},
  {"solutions, abandoned", function() local it = golog.solutions({{"proc_control"}}, {}) it() end},
  {"solutions, never resumed", function() golog.solutions({{"proc_control"}}, {}) end},
  {"solutions, static error", function() pcall(golog.solutions, {{"fly"}}, {}) end},
  {"holds", function() holds({"on", {"3"}}, {{"turnoff", {"3"}}}) end},
  {"holds, error", function() pcall(holds, {"nosuch"}) end},
  {"has_fval", function() has_fval({"on", {nil}}) end},
}
local report, bad = {}, false
for _, kind in ipairs(kinds) do
  local label, f = kind[1], kind[2]
  -- Two windows of 2000 calls after a warm-up: a leak grows in both, while what the first
  -- may gain once and keep (a list of mlua's references sized by how many calls' values
  -- were alive at once before a collection: 700 KiB seen under LuaJIT) does not grow again.
  for _ = 1, 200 do f() end
  local grown = {}
  for w = 1, 2 do
    collectgarbage("collect") collectgarbage("collect")
    local before = rust_heap_bytes()
    for _ = 1, 2000 do f() end
    collectgarbage("collect") collectgarbage("collect")
    grown[w] = rust_heap_bytes() - before
  end
  report[#report + 1] = string.format("%s: %+d, then %+d bytes", label, grown[1], grown[2])
  if grown[2] > 64 * 1024 then bad = true end
end
if io and io.stderr then io.stderr:write("rust heap: ", table.concat(report, "; "), "\n") end
assert(not bad, "the heap grew over the second 2000 calls (limit 64 KiB each): " .. table.concat(report, "; "))
"###
);

hostile!(
    /// `has_fval` on hostile atoms (SPEC §15 rule 24): names, argument lists and elements
    /// beyond the arity.
    has_fval_hostile,
    r###"
H.fails("name a number", {"atom[1]"}, has_fval, {5, {"3"}})
H.fails("name missing", {"atom"}, has_fval, {})
H.fails("name unknown", {"atom[1]", "off"}, has_fval, {"off", {"3"}})
H.fails("name an action", {"atom[1]", "up"}, has_fval, {"up", {"3"}})
H.fails("name a keyword", {"atom[1]", "and"}, has_fval, {"and", {"3"}})
H.fails("arguments a string", {"atom[2]"}, has_fval, {"on", "3"})
H.fails("argument a table", {"atom[2][1]"}, has_fval, {"on", {{}}})
H.fails("argument NaN", {"atom[2][1]"}, has_fval, {"on", {0/0}})
H.fails("element beyond the arity", {"atom[2][2]"}, has_fval, {"on", {nil, "3"}})
H.fails("element far beyond the arity", {"atom[2][1000]"}, has_fval, {"on", {[1000] = "3"}})
H.fails("three elements", {"atom"}, has_fval, {"on", {"3"}, {}})
H.eq("missing arguments: all free", #H.ok("all free", has_fval, {"on"}), 2)
H.eq("hash keys ignored", H.ok("hash keys", has_fval, {"on", {"3", x = "y"}}), true)
-- A free variable in holds is an error naming it; a string that is no variable is a constant.
H.fails("holds: unbound variable", {"formula", "x"}, holds, {"some", {"x"}, {"not", {"on", {"x"}}}})
H.eq("holds: a constant 'x'", H.ok("constant", holds, {"on", {"x"}}), false)
"###
);

hostile!(
    /// Situation tables that axioms kept after their call returned (they are valid during the
    /// call only, SPEC §9) and hand back later, to `holds`/`has_fval` inside a later axiom and
    /// after `Do` returned: a boolean or a `golog:` error, never a crash or a wrong state.
    stale_situation_tables,
    r###"
local kept = {}
local E = H.domain(function(E)
  for _, a in ipairs({"up", "down", "turnoff", "open", "close"}) do
    local poss = E[a].Poss
    E[a].Poss = function(...)
      local s = select(select("#", ...), ...)
      kept[#kept + 1] = s
      -- Query every situation kept so far (each is stale but the newest).
      for i = 1, #kept do
        pcall(holds, {"on", {"3"}}, kept[i])
        pcall(has_fval, {"currentFloor", {nil}}, kept[i])
      end
      return poss(...)
    end
  end
end)
local s = H.ok("Do with stale situations queried", Do, {{"proc_control"}}, {}, {env = E})
H.eq("stale: trace", H.trace(s), H.ELEVATOR_TRACE)
for i = 1, #kept do
  H.survives("holds on a kept situation " .. i, holds, {"on", {"3"}}, kept[i])
  H.survives("has_fval on a kept situation " .. i, has_fval, {"currentFloor", {nil}}, kept[i])
  H.survives("Do from a kept situation " .. i, Do, {{"open"}}, kept[i])
end
"###
);

hostile!(
    /// Big fluent values: 10^5 distinct tuples (duplicates must be removed without quadratic
    /// work), 10^5 duplicates, queried through holds, has_fval and a pi.
    big_fluent_values,
    r###"
local N = 100000
local E = H.domain(function(E)
  E.on.initially = function()
    local v = {}
    for i = 1, N do v[i] = {tostring(i)} end
    return v
  end
end)
H.eq("10^5 tuples: last", H.ok("holds last", holds, {"on", {tostring(N)}}, {}, {env = E}), true)
H.eq("10^5 tuples: has_fval", #H.ok("has_fval all", has_fval, {"on", {nil}}, {}, {env = E}), N)
local s = H.ok("pi over 10^5 tuples", Do, {{"pi", {"x"}, {{"?", {"and", {"on", {"x"}}, {"=", "x", tostring(N)}}}, {"turnoff", {"x"}}}}}, {}, {env = E})
H.eq("pi over 10^5 tuples: trace", H.trace(s), "turnoff(" .. N .. ")")
E = H.domain(function(E)
  E.on.initially = function()
    local v = {}
    for i = 1, N do v[i] = {"3"} end
    return v
  end
end)
H.eq("10^5 duplicates", #H.ok("has_fval duplicates", has_fval, {"on", {nil}}, {}, {env = E}), 1)
"###
);

hostile!(
    /// An axiom's error object whose `__tostring` itself calls `Do` or raises: still a golog
    /// string naming the axiom, and the state usable.
    axiom_error_tostring_reenters,
    r###"
local E = H.domain(function(E)
  E.open.Poss = function()
    error(setmetatable({}, {__tostring = function()
      local ok, e = pcall(Do, {{"close"}}, {})
      return "tostring saw " .. tostring(ok)
    end}))
  end
end)
H.fails("__tostring calling Do", {"open.Poss()"}, Do, {{"open"}}, {}, {env = E})
E = H.domain(function(E)
  E.open.Poss = function()
    error(setmetatable({}, {__tostring = function() error(setmetatable({}, {__tostring = function() error("deeper") end})) end}))
  end
end)
local ok, e = pcall(Do, {{"open"}}, {}, {env = E})
assert(not ok and type(e) == "string" and e:find("golog: ", 1, true), "nested raising __tostring: " .. tostring(e))
H.usable("after a nested raising __tostring")
"###
);

hostile!(
    /// `max_steps` at the edges of the integers: huge values are accepted or refused with a
    /// message naming `opts.max_steps`, never wrapped around into a small limit.
    limits_huge_values,
    r###"
local P = {{"proc_control"}}
for _, v in ipairs({2^53, math.maxinteger or 2^53 + 2, 2^62, 2^63, 1e300}) do
  local ok, s = pcall(Do, P, {}, {max_steps = v, max_depth = v})
  if ok then
    H.eq("max_steps = " .. tostring(v) .. ": trace", H.trace(s), H.ELEVATOR_TRACE)
  else
    assert(type(s) == "string" and s:find("golog: ", 1, true) and (s:find("opts.max_steps", 1, true) or s:find("opts.max_depth", 1, true)),
      "max_steps = " .. tostring(v) .. ": " .. tostring(s))
  end
  H.usable("after max_steps = " .. tostring(v))
end
"###
);

hostile!(
    /// Axioms that call `holds` whose fluents' axioms call `holds` again, 300 levels deep, and
    /// an `initially` that queries its own fluent (unbounded): each level nests Lua, the native
    /// entry point and the axiom call on the C stack, so the host's C-stack limit (an error)
    /// must come before a Rust stack overflow (a crash), on a 2 MiB stack.
    axiom_recursion_through_helpers,
    r###"
local E = H.domain(function(E)
  for i = 1, 300 do
    local name = "f" .. i
    E.D_fluents[name] = true
    E[name] = {name = name, arity = 0, initially = function()
      if i == 300 then return true end
      return holds({"f" .. (i + 1)}) and true or false
    end}
  end
  E.D_fluents.selfish = true
  E.selfish = {name = "selfish", arity = 0, initially = function() return holds({"selfish"}) end}
end)
H.announce("a chain of axioms that falls back to the global table")
local ok, r = pcall(holds, {"f1"}, {}, {env = E})
assert(ok or (type(r) == "string" and r:find("golog: ", 1, true) and r:find("f1.initially()", 1, true)),
  "a 300-deep chain of axioms: " .. tostring(r))
H.usable("after a 300-deep chain")
-- Inside an axiom called by holds, nested holds use the global table (COMPATIBILITY.md item
-- 18), so the chain's env is passed explicitly here.
E.f1.initially = function() return holds({"f2"}, nil, {env = E}) end
for i = 2, 299 do
  local next_name = "f" .. (i + 1)
  E["f" .. i].initially = function() return holds({next_name}, nil, {env = E}) end
end
H.announce("a 300-deep chain of axioms with env")
ok, r = pcall(holds, {"f1"}, {}, {env = E})
assert(ok or (type(r) == "string" and r:find("golog: ", 1, true) and r:find("f1.initially()", 1, true)),
  "a 300-deep chain of axioms with env: " .. tostring(r))
H.usable("after a 300-deep chain with env")
E.selfish.initially = function() return holds({"selfish"}, nil, {env = E}) end
H.fails("an initially querying itself", {"selfish.initially()"}, holds, {"selfish"}, {}, {env = E})
H.fails("Do: an initially querying itself", {"selfish.initially()"}, Do, {{"?", {"selfish"}}}, {}, {env = E})
"###
);

hostile!(
    /// `env` and `opts` (read with ordinary indexing) whose `__index` calls `Do`, `holds` and
    /// collects garbage: a nested `Do` works (or, for a lookup made while an axiom runs,
    /// raises `Do called from inside an axiom`), and the outer call still works.
    env_index_reenters,
    r###"
local nested = {ok = 0, failed = {}, lookups = 0}
local env = setmetatable({}, {__index = function(_, k)
  -- The first 100 lookups only: a backend may read env often (the reference does).
  nested.lookups = nested.lookups + 1
  if nested.lookups > 100 then return _G[k] end
  -- A lookup made while an axiom runs (holds/has_fval inside it resolve names in env) makes
  -- the nested Do one inside an axiom, which must then raise exactly that.
  local ok, e = pcall(Do, {{"proc_control"}}, {})
  if ok then
    nested.ok = nested.ok + 1
  elseif not (type(e) == "string" and (e:find("golog: Do called from inside an axiom", 1, true)
      -- SPEC §15 rule 29: the reference (only) may run out of host stack.
      or (golog.backend == "reference" and e:find("golog: host stack exhausted", 1, true)))) then
    nested.failed[#nested.failed + 1] = tostring(e)
  end
  pcall(holds, {"on", {"3"}})
  collectgarbage("collect")
  return _G[k]
end})
local s = H.ok("env re-entering Do", Do, {{"proc_control"}}, {}, {env = env})
H.eq("env re-entering Do: trace", H.trace(s), H.ELEVATOR_TRACE)
assert(#nested.failed == 0, "Do inside env's __index failed: " .. table.concat(nested.failed, " | "))
assert(nested.ok > 0, "env's __index was never used")
local opts = setmetatable({}, {__index = function(_, k)
  pcall(Do, {{"fly"}}, {})
  if k == "env" then return env end
  return nil
end})
s = H.ok("opts re-entering Do", Do, {{"proc_control"}}, {}, opts)
H.eq("opts re-entering Do: trace", H.trace(s), H.ELEVATOR_TRACE)
local it = H.ok("solutions with a re-entering env", golog.solutions, {{"proc_control"}}, {}, {env = env})
H.eq("solutions with a re-entering env", H.trace(it()), H.ELEVATOR_TRACE)
"###
);

// {====================================================================
// Terms and helpers
// =====================================================================

hostile!(
    /// Terms come back as the very values given (SPEC §15 rules 14, 15): binary strings with
    /// NUL and invalid UTF-8, integer and float subtypes, infinities, huge strings.
    terms_round_trip,
    r###"
local long = string.rep("\255", 100000)
-- Lua 5.1 and LuaJIT: every number is a float, and the largest integers are 2^53's.
local mtype = math.type or function(x) return type(x) == "number" and "float" or nil end
local terms = {"\0", "\255\254", "a\0b", long, 3, 3.0, -0.0, math.huge, -math.huge,
  math.maxinteger or 2^53 - 1, math.mininteger or -2^53, 2^53, 0.1, true, false, ""}
local s = H.ok("binary and numeric terms", Do, {{"open", terms}}, {})
local got = s[1][2]
H.eq("term count", rawlen(got), #terms)
for i, t in ipairs(terms) do
  assert(rawequal(got[i], t), "term " .. i .. " came back as " .. tostring(got[i]))
  assert(mtype(got[i]) == mtype(t), "term " .. i .. ": subtype " .. tostring(mtype(got[i])))
end
-- As fluent values and has_fval results.
local E = H.domain(function(E)
  E.on.initially = function() return {{"\0\255"}, {3.0}, {3}, {-math.huge}} end
end)
local tuples = H.ok("has_fval binary", has_fval, {"on", {nil}}, {}, {env = E})
H.eq("has_fval tuples", rawlen(tuples), 3)
H.eq("binary value", tuples[1][1], "\0\255")
H.eq("3.0 subtype", mtype(tuples[2][1]), "float")
H.eq("binary holds", H.ok("holds binary", holds, {"on", {"\0\255"}}, {}, {env = E}), true)
H.eq("3 == 3.0 matches", H.ok("holds 3", holds, {"on", {3}}, {}, {env = E}), true)
H.eq("'3' is not 3", H.ok("holds '3'", holds, {"on", {"3"}}, {}, {env = E}), false)
-- Order comparisons between incomparable terms are dynamic errors naming the place.
H.fails("compare number with string", {"program[1][2]", "compare"}, Do, {{"?", {"<", 1, "2"}}}, {})
H.fails("compare booleans", {"program[1][2]", "compare"}, Do, {{"?", {"<", true, false}}}, {})
H.eq("= never fails to compare", H.ok("= mixed", holds, {"=", "3", 3}), false)
"###
);

hostile!(
    /// Set, Retract and Member on hostile lists (SPEC §10, §15 rule 30).
    helpers_hostile,
    r###"
H.fails("Set NaN", {"Set[2]", "NaN"}, Set, {"a", 0/0})
local cyc = {"a"}; cyc[2] = cyc
local set = H.ok("Set of a cycle", Set, cyc)
assert(set.a == true and set[cyc] == true, "Set of a cycle")
local proxy = setmetatable({}, {__index = function() return "x" end, __len = function() return 5 end})
local empty = H.ok("Set of a proxy", Set, proxy)
assert(next(empty) == nil, "Set of a proxy is not empty")
local big = H.list(100000, function(i) return i % 7 end)
H.eq("Retract big", rawlen(Retract(3, big)), 100000 - 14286)
H.eq("Member big", Member(6, big), true)
H.eq("Member cycle", Member(cyc, {cyc}), true)
H.eq("Member self", Member(cyc, cyc), true)
local list = {{"3"}, {"5"}, "3"}
Retract("3", list)
H.eq("Retract tuple and scalar", rawlen(list), 1)
-- Retract writes raw: a __newindex on the list is not called.
local calls = 0
local guarded = setmetatable({"a", "b", "a"}, {__newindex = function() calls = calls + 1 end})
Retract("a", guarded)
H.eq("Retract result", rawlen(guarded), 1)
H.eq("Retract __newindex calls", calls, 0)
-- An __eq on elements is not used.
local eqmt = {__eq = function() return true end}
H.eq("Member ignores __eq", Member(setmetatable({}, eqmt), {setmetatable({1}, eqmt)}), false)
H.eq("Retract nil list", rawlen(Retract(1, nil)), 0)
-- Only the elements after the first removed one move, and every equal one goes.
local mixed = {1, {2}, 3, 2, {4}, 2, 5}
Retract(2, mixed)
H.eq("Retract keeps the order", table.concat({mixed[1], mixed[2], mixed[3][1], mixed[4]}, " "), "1 3 4 5")
H.eq("Retract clears the tail", rawlen(mixed) == 4 and mixed[5] == nil and mixed[7] == nil, true)
-- A nil after an element to remove: the error names it, and the list is unchanged.
local holey = {"a", "b", "c", "a"}
holey[3] = nil
H.eq("a list with a hole at 3", rawlen(holey), 4)
H.fails("Retract hole after a match", {"Retract[3]", "nil in a list"}, Retract, "a", holey)
H.eq("Retract hole: list unchanged", table.concat({holey[1], holey[2], tostring(holey[3]), holey[4]}, " "), "a b nil a")
-- A nil after more elements to remove than the loop holds to undo with (16), and right after
-- the 16th: the error names it, and every element is back where it was.
local function alternating(n, hole)
  local t = {}
  for i = 1, n do t[i] = (i % 2 == 0) and {"x"} or i end
  t[hole] = nil
  local copy = {}
  for i = 1, n do copy[i] = t[i] end
  return t, copy
end
local function same_elements(t, copy, n)
  for i = 1, n do if rawget(t, i) ~= copy[i] then return "differs at " .. i end end
  return "same"
end
for _, hole in ipairs({33, 35, 37, 39}) do
  local long, copy = alternating(40, hole)
  H.fails("Retract hole after many matches " .. hole, {"Retract[" .. hole .. "]", "nil in a list"}, Retract, "x", long)
  H.eq("Retract hole after many matches: list unchanged " .. hole, same_elements(long, copy, 40), "same")
end
local sixteen = {}
for i = 1, 16 do sixteen[i] = "x" end
sixteen[17], sixteen[18] = "y", "z"
sixteen[17] = nil
H.fails("Retract hole after 16 matches", {"Retract[17]", "nil in a list"}, Retract, "x", sixteen)
H.eq("Retract hole after 16 matches: unchanged", sixteen[1] == "x" and sixteen[16] == "x" and sixteen[18] == "z", true)
-- With no nil, the many removed go and the rest keep their order.
local long = alternating(41, 42)
Retract("x", long)
H.eq("Retract many matches", rawlen(long) == 21 and long[1] == 1 and long[11] == 21 and long[21] == 41 and long[22] == nil, true)
-- Numbers are equal by value, as == says (1 == 1.0), and what stays keeps its subtype.
local numbers = {1.0, {1.0}, 1, "1", 2, {1}, 3.5, {1, 2}, 2.0}
Retract(1, numbers)
H.eq("Retract numbers: count", rawlen(numbers), 5)
H.eq("Retract numbers: kept", numbers[1] == "1" and numbers[2] == 2 and numbers[3] == 3.5 and rawlen(numbers[4]) == 2 and numbers[5] == 2, true)
if math.type then H.eq("Retract numbers: subtype", math.type(numbers[5]), "float") end
local floats = {3.5, {3.5}, 3, "3.5"}
Retract(3.5, floats)
H.eq("Retract a float", rawlen(floats) == 2 and floats[1] == 3 and floats[2] == "3.5", true)
local big = {2^63, 9007199254740993, math.maxinteger or 1}
Retract(2^63, big)
H.eq("Retract 2^63 (a float)", rawlen(big), 2)
H.eq("Member false list", Member(1, false), false)
"###
);

hostile!(
    /// The iterator of `solutions` misused: called after exhaustion, after an error, with
    /// arguments, from another coroutine.
    iterator_misuse,
    r###"
local it = golog.solutions({{"proc_control"}}, {})
H.eq("first", H.trace(it()), H.ELEVATOR_TRACE)
H.eq("second", H.trace(it("junk", {}, 5)), "up(5) turnoff(5) open close down(3) turnoff(3) open close down(0) open")
H.eq("end", it(), nil)
H.eq("after the end", it(), nil)
H.eq("after the end again", it(), nil)
local it2 = golog.solutions({{"proc_control"}}, {})
local co = coroutine.wrap(function() return it2() end)
H.eq("from a coroutine", H.trace(co()), H.ELEVATOR_TRACE)
H.eq("back outside", H.trace(it2()), "up(5) turnoff(5) open close down(3) turnoff(3) open close down(0) open")
-- Many live iterators interleaved.
local its = {}
for i = 1, 50 do its[i] = golog.solutions({{"proc_control"}}, {}) end
for i = 1, 50 do H.eq("interleaved " .. i, H.trace(its[i]()), H.ELEVATOR_TRACE) end
for i = 50, 1, -1 do its[i]() H.eq("interleaved end " .. i, its[i](), nil) end
"###
);

// }====================================================================

/// Registering twice into the same state leaves one working module.
#[test]
fn register_twice() {
    let lua = Lua::new();
    golog::register(&lua).expect("first register");
    let module = golog::register(&lua).expect("second register");
    let backend: String = module.get("backend").expect("backend");
    assert_eq!(backend, "native");
    let helpers: Table = lua.load(PRELUDE).eval().expect("prelude");
    lua.globals().set("H", helpers).expect("H");
    lua.load("H.elevator(_G) H.usable('after registering twice')")
        .exec()
        .expect("elevator");
}
