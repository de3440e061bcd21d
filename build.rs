//! Writes the copy of `src/api.lua` that the module embeds (`api.rs`, `WRAPPERS`): the same
//! chunk without its full-line comments and indentation, each line kept (empty), so that a
//! position Lua reports in it is the line of `src/api.lua`. The comments are for readers of
//! the source; embedded, they took 5 KB of a module that must stay under 1 MiB.

use std::fs;
use std::path::Path;

fn main() {
    println!("cargo:rerun-if-changed=src/api.lua");
    let source = fs::read_to_string("src/api.lua").expect("build.rs: src/api.lua is readable");
    // api.lua has no long strings or long comments (`[[`, `--[[`), so a line that starts
    // with `--` after its indentation is a comment, and indentation is not part of any string.
    assert!(
        !source.contains("[[") && !source.contains("[="),
        "build.rs: src/api.lua has a long bracket, which this stripping does not handle"
    );
    let mut stripped = String::with_capacity(source.len());
    for line in source.lines() {
        let code = line.trim_start();
        if !code.starts_with("--") {
            stripped.push_str(code);
        }
        stripped.push('\n');
    }
    let out_dir = std::env::var("OUT_DIR").expect("build.rs: cargo sets OUT_DIR");
    fs::write(Path::new(&out_dir).join("api.lua"), stripped)
        .expect("build.rs: OUT_DIR is writable");
}
