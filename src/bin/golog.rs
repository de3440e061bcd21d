//! The command-line program: runs a domain file written the paper's way on the native
//! backend (or on the embedded reference), and optionally a procedure of it.
//!
//! In: `golog FILE.lua [--backend native|reference] [--run NAME] [--all]`. Out: the trace of
//! `Do({{NAME}}, {})` in the notation of COMPATIBILITY.md item 15, the failure flag and the
//! time taken; with `--all`, the number of executions `golog.solutions` yields. Invariant:
//! every error ends the program with a message on stderr and exit status 1.

use std::ffi::{OsStr, OsString};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use mlua::{Lua, Table, Value};

/// The pure-Lua reference, embedded so `--backend reference` needs no files.
const REFERENCE: &str = include_str!("../../lua/golog.lua");

/// Formats a situation table in the trace notation (COMPATIBILITY item 15).
const TRACE: &str = r#"
local s = ...
local parts = {}
for i = 1, #s do
  local action, args = s[i][1], s[i][2] or {}
  local shown = {}
  for j = 1, #args do shown[j] = tostring(args[j]) end
  parts[i] = #shown == 0 and tostring(action) or (tostring(action) .. "(" .. table.concat(shown, ",") .. ")")
end
return table.concat(parts, " ")
"#;

const USAGE: &str = "usage: golog FILE.lua [--backend native|reference] [--run NAME] [--all]";

/// What `--help` prints on stdout.
const HELP: &str = "\
usage: golog FILE.lua [--backend native|reference] [--run NAME] [--all]

Runs FILE.lua, a domain file in the paper's format, with `require \"golog\"` answered by
the chosen backend.

  --backend native|reference  the native backend (the default) or the embedded reference
  --run NAME                  then Do({{NAME}}, {}) and print its trace, failure flag and time
  --all                       with --run: count the executions golog.solutions yields
  -h, --help                  print this and exit";

/// What `parse_args` found: a run to make, or the help to print.
enum Command {
    Run(Args),
    Help,
}

struct Args {
    file: PathBuf,
    reference: bool,
    /// The name's bytes: an argument need not be UTF-8 (a domain written in Latin-1).
    run: Option<Vec<u8>>,
    all: bool,
}

/// An argument's bytes as the system gave them (on Unix; elsewhere its text, read lossily).
fn bytes_of(arg: &OsStr) -> Vec<u8> {
    #[cfg(unix)]
    {
        std::os::unix::ffi::OsStrExt::as_bytes(arg).to_vec()
    }
    #[cfg(not(unix))]
    {
        arg.to_string_lossy().into_owned().into_bytes()
    }
}

/// Reads the arguments as the system gave them, so that one that is not UTF-8 (a file or
/// procedure name in Latin-1) is taken, not a panic; messages quote such an argument with
/// U+FFFD in place of its bad bytes.
fn parse_args(args: impl IntoIterator<Item = OsString>) -> Result<Command, String> {
    let mut args = args.into_iter();
    let (mut file, mut reference, mut run, mut all) = (None, false, None, false);
    while let Some(arg) = args.next() {
        let shown = arg.to_string_lossy();
        match arg.to_str() {
            Some("--backend") => match args.next() {
                Some(value) => match value.to_str() {
                    Some("native") => reference = false,
                    Some("reference") => reference = true,
                    _ => {
                        let other = value.to_string_lossy();
                        return Err(format!(
                            "--backend must be native or reference, got '{other}'\n{USAGE}"
                        ));
                    }
                },
                None => return Err(format!("--backend needs native or reference\n{USAGE}")),
            },
            Some("--run") => match args.next().map(|name| bytes_of(&name)) {
                Some(name) if !name.starts_with(b"--") => run = Some(name),
                _ => return Err(format!("--run needs a procedure or action name\n{USAGE}")),
            },
            Some("--all") => all = true,
            Some("--help" | "-h") => return Ok(Command::Help),
            _ if bytes_of(&arg).starts_with(b"-") => {
                return Err(format!("unknown option '{shown}'\n{USAGE}"))
            }
            _ if file.is_none() => file = Some(PathBuf::from(arg)),
            _ => return Err(format!("one FILE.lua only, got '{shown}' too\n{USAGE}")),
        }
    }
    let file = file.ok_or_else(|| format!("no FILE.lua given\n{USAGE}"))?;
    if all && run.is_none() {
        return Err(format!("--all needs --run NAME\n{USAGE}"));
    }
    Ok(Command::Run(Args {
        file,
        reference,
        run,
        all,
    }))
}

/// An mlua error as a one-line message: the Lua error's text, without mlua's wrapping and
/// traceback.
fn message(error: mlua::Error) -> String {
    let text = match error {
        mlua::Error::RuntimeError(text) => text,
        mlua::Error::CallbackError { cause, .. } => return message((*cause).clone()),
        other => other.to_string(),
    };
    text.split("\nstack traceback:")
        .next()
        .unwrap_or_default()
        .to_string()
}

fn load_backend(lua: &Lua, reference: bool) -> mlua::Result<Table> {
    if reference {
        let module: Table = lua.load(REFERENCE).set_name("@lua/golog.lua").call(())?;
        let loaded: Table = lua.globals().get::<Table>("package")?.get("loaded")?;
        loaded.set("golog", module.clone())?;
        Ok(module)
    } else {
        golog::register(lua)
    }
}

fn run(args: &Args) -> Result<(), String> {
    let lua = Lua::new();
    let golog = load_backend(&lua, args.reference).map_err(message)?;
    let file = args.file.display();
    let source = std::fs::read(&args.file).map_err(|e| format!("cannot read {file}: {e}"))?;
    lua.load(source)
        .set_name(format!("@{file}"))
        .exec()
        .map_err(message)?;
    let Some(name) = &args.run else { return Ok(()) };
    let program = lua.create_table().map_err(message)?;
    let call = lua.create_table().map_err(message)?;
    let name = lua.create_string(name).map_err(message)?;
    call.raw_set(1, name).map_err(message)?;
    program.raw_set(1, call).map_err(message)?;
    let start = Instant::now();
    if args.all {
        let solutions: mlua::Function = golog.get("solutions").map_err(message)?;
        let next: mlua::Function = solutions
            .call((program, lua.create_table().map_err(message)?))
            .map_err(message)?;
        let mut count = 0u64;
        while !matches!(next.call::<Value>(()).map_err(message)?, Value::Nil) {
            count += 1;
        }
        println!("executions: {count}");
    } else {
        let do_fn: mlua::Function = golog.get("Do").map_err(message)?;
        let (s2, failure): (Table, bool) = do_fn
            .call((program, lua.create_table().map_err(message)?))
            .map_err(message)?;
        // The trace's bytes as they are: names need not be UTF-8 (a domain in Latin-1).
        let trace: mlua::LuaString = lua.load(TRACE).call(s2).map_err(message)?;
        let mut stdout = std::io::stdout().lock();
        stdout
            .write_all(&trace.as_bytes())
            .and_then(|()| stdout.write_all(b"\n"))
            .map_err(|e| format!("cannot write the trace: {e}"))?;
        drop(stdout);
        println!("failure: {failure}");
    }
    println!("time: {:.3} ms", start.elapsed().as_secs_f64() * 1000.0);
    Ok(())
}

fn main() -> ExitCode {
    let result = parse_args(std::env::args_os().skip(1)).and_then(|command| match command {
        Command::Run(args) => run(&args),
        Command::Help => {
            println!("{HELP}");
            Ok(())
        }
    });
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) if message.starts_with("golog: ") => {
            eprintln!("{message}");
            ExitCode::FAILURE
        }
        Err(message) => {
            eprintln!("golog: {message}");
            ExitCode::FAILURE
        }
    }
}
