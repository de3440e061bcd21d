//! A robot program written in Rust: a Lua state with golog registered, the paper's elevator
//! domain loaded from its file, and two programs run on it.
//!
//!     cargo run --example robot

fn main() -> mlua::Result<()> {
    let golog = golog::Golog::new()?;
    golog.load_domain_file(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/elevator.lua"
    ))?;

    let control = golog.run_procedure("proc_control")?;
    println!("control: {control} (failure: {})", control.failure);

    // A program given as a Lua table constructor: serve floor 5, then park.
    let serve_five = golog.run(r#"{{"proc_serve", {"5"}}, {"proc_park"}}"#)?;
    println!("serve 5: {serve_five} (failure: {})", serve_five.failure);
    for action in &serve_five.actions {
        println!("  {} {:?}", action.name, action.args);
    }
    Ok(())
}
