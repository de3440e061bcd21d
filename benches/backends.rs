//! `cargo bench`: the native backend against the reference on the same Lua (the embedded
//! Lua 5.4), side by side in one process.
//!
//! In: the workloads of `benches/workloads/` (the paper's format; see benches/README.md),
//! each loaded into a fresh Lua state whose `require "golog"` is one backend. Out: divan's
//! table of times per case and backend; the ratio is read off the two rows of a case, which
//! this one run measured. Every case's result is checked against the workload's expected
//! first execution before it is timed: a wrong result aborts the bench.

use std::path::PathBuf;

use divan::Bencher;
use mlua::{Function, Lua, Table, Value};

fn main() {
    divan::main();
}

const REFERENCE_SOURCE: &str = include_str!("../lua/golog.lua");

/// `workload/size`: each a first execution (`Do`), small enough for the reference.
const CASES: &[&str] = &[
    "paper_elevator/1",
    "elevator/10",
    "elevator/30",
    "queens/8",
    "maze/3",
];

#[derive(Clone, Copy)]
enum Backend {
    Native,
    Reference,
}

/// A Lua state with one backend and one workload loaded, and its `Do` and program.
struct Loaded {
    _lua: Lua,
    do_function: Function,
    program: Value,
}

fn load(backend: Backend, case: &str) -> mlua::Result<Loaded> {
    let (workload, size) = case.split_once('/').expect("case is workload/size");
    let size: i64 = size.parse().expect("size is a number");
    let lua = Lua::new();
    let module: Table = match backend {
        Backend::Native => golog::register(&lua)?,
        Backend::Reference => {
            let module: Table = lua
                .load(REFERENCE_SOURCE)
                .set_name("@lua/golog.lua")
                .call(())?;
            let loaded: Table = lua.globals().get::<Table>("package")?.get("loaded")?;
            loaded.set("golog", module.clone())?;
            module
        }
    };
    lua.globals().set("GOLOG_BENCH_F", size)?;
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("benches/workloads")
        .join(format!("{workload}.lua"));
    let source = std::fs::read_to_string(&path).map_err(mlua::Error::external)?;
    let spec: Table = lua
        .load(source)
        .set_name(format!("@{}", path.display()))
        .call(())?;
    let program: Value = spec.get("program")?;
    let expected: String = spec.get("first")?;
    let do_function: Function = module.get("Do")?;
    // The result is checked once, before anything is timed.
    let trace: Function = lua
        .load(
            r#"return function(s)
                 local parts = {}
                 for i, a in ipairs(s) do
                   local args = {}
                   for j, v in ipairs(a[2]) do args[j] = tostring(v) end
                   parts[i] = #args > 0 and (a[1] .. "(" .. table.concat(args, ",") .. ")") or a[1]
                 end
                 return table.concat(parts, " ")
               end"#,
        )
        .eval()?;
    let (situation, failure): (Table, bool) = do_function.call((program.clone(), Value::Nil))?;
    let got: String = trace.call(situation)?;
    assert!(
        !failure && got == expected,
        "{case}: wrong first execution\n  expected: {expected}\n  got:      {got}"
    );
    Ok(Loaded {
        _lua: lua,
        do_function,
        program,
    })
}

fn bench(bencher: Bencher, backend: Backend, case: &str) {
    let loaded = load(backend, case).unwrap_or_else(|e| panic!("{case}: {e}"));
    bencher.bench_local(|| {
        loaded
            .do_function
            .call::<(Table, bool)>((loaded.program.clone(), Value::Nil))
            .expect("Do")
    });
}

#[divan::bench(args = CASES, sample_count = 20)]
fn native(bencher: Bencher, case: &str) {
    bench(bencher, Backend::Native, case);
}

#[divan::bench(args = CASES, sample_count = 10, sample_size = 1)]
fn reference(bencher: Bencher, case: &str) {
    bench(bencher, Backend::Reference, case);
}
