//! Runs the compat corpus (`compat_tests/cases/*.lua`) through `compat_tests/driver.lua`
//! inside the embedded Lua (the crate's default features: Lua 5.4, vendored).
//!
//! The reference backend (`lua/golog.lua`) is found through `package.path`. A native variant
//! registers the native module in `package.loaded.golog` and then calls `run_corpus` with
//! impl "native" (or "preloaded").

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use mlua::{Function, Lua, Table};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Every case file, sorted by name.
fn case_files() -> Vec<PathBuf> {
    let dir = root().join("compat_tests").join("cases");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot list {}: {e}", dir.display()))
        .map(|entry| entry.expect("directory entry").path())
        .filter(|p| p.extension().is_some_and(|ext| ext == "lua"))
        .collect();
    files.sort();
    files
}

fn lua_path(p: &Path) -> String {
    p.to_str().expect("non-UTF-8 path").to_owned()
}

/// Puts `<root>/lua/?.lua` first on `package.path` and sets the global `arg`.
fn prepare(lua: &Lua) -> mlua::Result<()> {
    let package: Table = lua.globals().get("package")?;
    let old: String = package.get("path")?;
    let path = format!("{}/?.lua;{}", lua_path(&root().join("lua")), old);
    package.set("path", path)?;
    let arg = lua.create_table()?;
    arg.set(0, lua_path(&root().join("compat_tests").join("run.lua")))?;
    lua.globals().set("arg", arg)?;
    Ok(())
}

/// Runs every case with the given impl ("reference", "native" or "preloaded"); returns
/// (passed, failed) and prints the driver's output (captured by the test harness).
fn run_corpus(lua: &Lua, impl_name: &str) -> (u64, u64) {
    let result = (|| -> mlua::Result<(u64, u64, Vec<String>)> {
        let driver_path = root().join("compat_tests").join("driver.lua");
        let source = std::fs::read_to_string(&driver_path).map_err(mlua::Error::external)?;
        let run: Function = lua
            .load(source)
            .set_name(format!("@{}", lua_path(&driver_path)))
            .eval()?;

        let lines = Arc::new(Mutex::new(Vec::<String>::new()));
        let sink = Arc::clone(&lines);
        let out = lua.create_function(move |_, line: String| {
            sink.lock().expect("output lock").push(line);
            Ok(())
        })?;
        let opts = lua.create_table()?;
        opts.set("verbose", false)?;
        opts.set("out", out)?;

        let files = lua.create_table()?;
        for (i, f) in case_files().iter().enumerate() {
            files.set(i + 1, lua_path(f))?;
        }
        let (passed, failed): (u64, u64) = run.call((impl_name, files, opts))?;
        let lines = lines.lock().expect("output lock").clone();
        Ok((passed, failed, lines))
    })();
    match result {
        Ok((passed, failed, lines)) => {
            for line in &lines {
                println!("{line}");
            }
            println!("compat ({impl_name}): {passed} passed, {failed} failed");
            assert!(
                failed == 0,
                "compat corpus ({impl_name}): {failed} failed, {passed} passed; failing checks:\n{}",
                lines
                    .iter()
                    .filter(|l| l.starts_with("FAIL"))
                    .cloned()
                    .collect::<Vec<_>>()
                    .join("\n")
            );
            (passed, failed)
        }
        Err(e) => panic!("compat corpus ({impl_name}): the driver raised: {e}"),
    }
}

#[test]
fn compat_reference_embedded() -> mlua::Result<()> {
    let lua = Lua::new();
    prepare(&lua)?;
    let (passed, failed) = run_corpus(&lua, "reference");
    assert_eq!(failed, 0);
    assert!(passed >= 1, "the corpus ran no checks");
    Ok(())
}

/// The same corpus on the native backend: registered in `package.loaded.golog` before the
/// driver's `require "golog"`, which then finds it (impl "native" makes the driver check
/// `golog.backend`).
#[test]
fn compat_native_embedded() -> mlua::Result<()> {
    let lua = Lua::new();
    prepare(&lua)?;
    golog::register(&lua)?;
    let (passed, failed) = run_corpus(&lua, "native");
    assert_eq!(failed, 0);
    assert!(passed >= 1, "the corpus ran no checks");
    Ok(())
}

#[test]
fn corpus_is_present() {
    let files = case_files();
    assert!(
        files.len() >= 34,
        "expected at least 34 case files, found {}",
        files.len()
    );
}
