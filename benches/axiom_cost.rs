//! `cargo bench --bench axiom_cost`: how the native backend's time for elevator(F) compares
//! with the number of axiom calls it makes times the cost of one Rust → Lua call, measured
//! side by side in this one process (the embedded Lua 5.4).
//!
//! In: `benches/workloads/elevator.lua` (SPEC §14's control, buttons on at 1..F). Out: one
//! table, a row per F: the median time of one `Do` (checked against the expected trace
//! before timing), the `Poss` and effect-axiom calls of one search (counted in a separate,
//! untimed run), the median cost of one call of a trivial Lua function from Rust through
//! mlua with the same kind of arguments (an integer and a table), their product, and the
//! ratio of the `Do` time to it (the measurement issue asks for at most 2). Then a floor no
//! backend can go under: the domain's own effect-axiom work, the same `on.turnoff` and
//! `currentFloor.up` calls with the same arguments in the same order, made from a Lua loop
//! (no crossing, no `Poss`), plus the calls × call product; and the ratio of `Do` to it.

use std::path::PathBuf;
use std::time::Instant;

use mlua::{Function, Lua, Table, Value};

#[path = "../tests/native_common/mod.rs"]
mod native_common;

const SIZES: &[i64] = &[10, 100, 1000];

fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(|a, b| a.partial_cmp(b).expect("no NaN times"));
    xs[xs.len() / 2]
}

/// A state with the native backend and elevator(F) loaded: `Do`, the program, the
/// expected trace.
fn load(floors: i64) -> mlua::Result<(Lua, Function, Value, String)> {
    let lua = Lua::new();
    golog::register(&lua)?;
    lua.globals().set("GOLOG_BENCH_F", floors)?;
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("benches/workloads/elevator.lua");
    let workload: Table = lua.load(path.as_path()).call(())?;
    let do_function: Function = lua.globals().get("Do")?;
    let program: Value = workload.get("program")?;
    let first: String = workload.get("first")?;
    Ok((lua, do_function, program, first))
}

/// Wraps every `Poss` and effect axiom in a counter; returns the function giving the counts.
const COUNT: &str = r#"
local poss, effects = 0, 0
for name in pairs(D_act) do
  local a = _G[name]
  local f = a.Poss
  a.Poss = function(...) poss = poss + 1; return f(...) end
end
for name in pairs(D_fluents) do
  local fl = _G[name]
  for key, f in pairs(fl) do
    if type(f) == "function" and key ~= "initially" then
      fl[key] = function(...) effects = effects + 1; return f(...) end
    end
  end
end
return function() return poss, effects end
"#;

/// The median time of one Rust → Lua call of a trivial function taking an integer and a
/// table, as `Poss(n, s)` is called.
fn call_cost(lua: &Lua) -> mlua::Result<f64> {
    let f: Function = lua.load("return function(n, s) return true end").eval()?;
    let s = lua.create_table()?;
    let mut samples = Vec::new();
    for _ in 0..15 {
        let calls = 20_000;
        let start = Instant::now();
        for i in 0..calls {
            let ok: bool = f.call((i, s.clone()))?;
            assert!(ok);
        }
        samples.push(start.elapsed().as_secs_f64() / calls as f64);
    }
    Ok(median(samples))
}

/// The domain's own effect-axiom work in one search of elevator(F), as a Lua loop: each
/// `on.turnoff(n, prev)` on the list the previous one returned (what native hands over,
/// README "Decisions"), from `on.initially()`'s list, and the `currentFloor.up(n)` of each
/// floor served. Gives a function that makes the list (untimed) and one that runs the loop
/// on it and returns how many buttons are still on. Loaded before the counters wrap them.
const AXIOMS_ALONE: &str = r#"
local F = GOLOG_BENCH_F
local turnoff, up, initially = on.turnoff, currentFloor.up, on.initially
local prev
return function() prev = initially() end, function()
  for n = 1, F do
    prev = turnoff(n, prev)
    up(n)
  end
  return #prev
end
"#;

/// The median time of the domain's own effect-axiom work (see [`AXIOMS_ALONE`]).
fn axioms_alone(lua: &Lua, runs: usize) -> mlua::Result<f64> {
    let (setup, run): (Function, Function) = lua.load(AXIOMS_ALONE).eval()?;
    let mut samples = Vec::new();
    for _ in 0..runs {
        setup.call::<()>(())?;
        lua.gc_collect()?;
        let start = Instant::now();
        let left: i64 = run.call(())?;
        samples.push(start.elapsed().as_secs_f64());
        assert_eq!(left, 0, "the turnoffs left buttons on");
    }
    Ok(median(samples))
}

fn main() -> mlua::Result<()> {
    println!("| F | one Do | Poss calls | effect calls | one Rust→Lua call | calls × call | Do / (calls × call) | effect axioms alone | floor: alone + calls × call | Do / floor |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for &floors in SIZES {
        let (lua, do_function, program, first) = load(floors)?;
        lua.load(native_common::TRACE).exec()?;
        let trace: Function = lua.globals().get("trace")?;
        let (s2, failure): (Table, bool) =
            do_function.call((program.clone(), lua.create_table()?))?;
        let got: String = trace.call(s2)?;
        assert!(
            !failure && got == first,
            "elevator({floors}): wrong first execution"
        );

        let runs = if floors >= 1000 { 5 } else { 25 };
        let mut times = Vec::new();
        for _ in 0..runs {
            let empty = lua.create_table()?;
            let start = Instant::now();
            let _: (Table, bool) = do_function.call((program.clone(), empty))?;
            times.push(start.elapsed().as_secs_f64());
        }
        let time = median(times);
        let alone = axioms_alone(&lua, runs)?;

        let counts: Function = lua.load(COUNT).eval()?;
        let _: (Table, bool) = do_function.call((program.clone(), lua.create_table()?))?;
        let (poss, effects): (u64, u64) = counts.call(())?;

        let cost = call_cost(&lua)?;
        let product = (poss + effects) as f64 * cost;
        let floor = alone + product;
        println!(
            "| {floors} | {:.3} ms | {poss} | {effects} | {:.0} ns | {:.3} ms | {:.1} | {:.3} ms | {:.3} ms | {:.1} |",
            time * 1e3,
            cost * 1e9,
            product * 1e3,
            time / product,
            alone * 1e3,
            floor * 1e3,
            time / floor
        );
    }
    Ok(())
}
