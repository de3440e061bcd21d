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

/// The program's Lua half: loads the domain file and runs the search, each under `pcall`,
/// so that an error comes back as the Lua value it is, with its bytes (a message that names a
/// Latin-1 action keeps them), and formats a situation in the trace notation (COMPATIBILITY
/// item 15). Returns `load_file(source, chunk_name)` -> `true` or `false, message`, and
/// `search(golog, name, all)` -> `true, trace, failure` (with `all`, `true, count`) or
/// `false, message`; an error value that is not a string or a number is shown as `lua.c`
/// shows it (its `__tostring`, or `(error object is a table value)`).
const DRIVER: &str = r#"
local load = loadstring or load
local function trace(s)
  local parts = {}
  for i = 1, #s do
    local action, args = s[i][1], s[i][2] or {}
    local shown = {}
    for j = 1, #args do shown[j] = tostring(args[j]) end
    parts[i] = #shown == 0 and tostring(action) or (tostring(action) .. "(" .. table.concat(shown, ",") .. ")")
  end
  return table.concat(parts, " ")
end
local function text(e)
  local kind = type(e)
  if kind == "string" or kind == "number" then return tostring(e) end
  local mt = getmetatable(e)
  if type(mt) == "table" and rawget(mt, "__tostring") ~= nil then
    local ok, shown = pcall(tostring, e)
    if ok and type(shown) == "string" then return shown end
  end
  return "(error object is a " .. kind .. " value)"
end
local function load_file(source, chunk_name)
  local f, e = load(source, chunk_name)
  if not f then return false, "syntax error: " .. text(e) end
  local ok, e2 = pcall(f)
  if not ok then return false, text(e2) end
  return true
end
-- golog's functions are called by pcall itself, so that their errors, raised at the caller's
-- level, name no position of this chunk.
local function search(golog, name, all)
  local program = {{name}}
  if all then
    local ok, next_execution = pcall(golog.solutions, program, {})
    if not ok then return false, text(next_execution) end
    local count = 0
    while true do
      local ok2, s = pcall(next_execution)
      if not ok2 then return false, text(s) end
      if s == nil then return true, count end
      count = count + 1
    end
  end
  local ok, s2, failure = pcall(golog.Do, program, {})
  if not ok then return false, text(s2) end
  return true, trace(s2), failure
end
return load_file, search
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

/// A failure the program reports: a message of its own, or one a Lua error gave, as its bytes.
enum Failure {
    Text(String),
    Bytes(Vec<u8>),
}

impl From<String> for Failure {
    fn from(text: String) -> Failure {
        Failure::Text(text)
    }
}

/// What the driver's functions return: `true, results...`, or `false, message` (the message's
/// bytes kept).
fn driver_result<R: mlua::FromLuaMulti>(
    result: mlua::Result<(bool, mlua::MultiValue)>,
    lua: &Lua,
) -> Result<R, Failure> {
    let (ok, rest) = result.map_err(|e| Failure::Text(message(e)))?;
    if ok {
        return R::from_lua_multi(rest, lua).map_err(|e| Failure::Text(message(e)));
    }
    match rest.into_iter().next() {
        Some(Value::String(text)) => Err(Failure::Bytes(text.as_bytes().to_vec())),
        _ => Err(Failure::Text("an error without a message".into())),
    }
}

fn run(args: &Args) -> Result<(), Failure> {
    let lua = Lua::new();
    let golog = load_backend(&lua, args.reference).map_err(message)?;
    let (load_file, search): (mlua::Function, mlua::Function) = lua
        .load(DRIVER)
        .set_name("=driver")
        .call(())
        .map_err(message)?;
    let file = args.file.display();
    let source = std::fs::read(&args.file).map_err(|e| format!("cannot read {file}: {e}"))?;
    let source = lua.create_string(source).map_err(message)?;
    driver_result::<()>(load_file.call((source, format!("@{file}"))), &lua)?;
    let Some(name) = &args.run else { return Ok(()) };
    let name = lua.create_string(name).map_err(message)?;
    let start = Instant::now();
    let searched = search.call((golog, name, args.all));
    let mut out = Vec::new();
    if args.all {
        let count: u64 = driver_result(searched, &lua)?;
        out.extend_from_slice(format!("executions: {count}\n").as_bytes());
    } else {
        let (trace, failure): (mlua::LuaString, bool) = driver_result(searched, &lua)?;
        // The trace's bytes as they are: names need not be UTF-8 (a domain in Latin-1).
        out.extend_from_slice(&trace.as_bytes());
        out.extend_from_slice(format!("\nfailure: {failure}\n").as_bytes());
    }
    let elapsed = start.elapsed().as_secs_f64() * 1000.0;
    out.extend_from_slice(format!("time: {elapsed:.3} ms\n").as_bytes());
    write_out(&out)
}

/// Writes to stdout; a failure (a closed pipe) is an error of the program, not a panic as
/// `println!`'s would be.
fn write_out(bytes: &[u8]) -> Result<(), Failure> {
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(bytes)
        .and_then(|()| stdout.flush())
        .map_err(|e| Failure::Text(format!("cannot write the output: {e}")))
}

fn main() -> ExitCode {
    let result = match parse_args(std::env::args_os().skip(1)) {
        Ok(Command::Run(args)) => run(&args),
        Ok(Command::Help) => write_out(format!("{HELP}\n").as_bytes()),
        Err(text) => Err(Failure::Text(text)),
    };
    let message = match result {
        Ok(()) => return ExitCode::SUCCESS,
        Err(Failure::Text(text)) => text.into_bytes(),
        Err(Failure::Bytes(bytes)) => bytes,
    };
    // Every message starts with `golog: `, once; its bytes are written as they are.
    let mut stderr = std::io::stderr().lock();
    if !message.starts_with(b"golog: ") {
        let _ = stderr.write_all(b"golog: ");
    }
    let _ = stderr
        .write_all(&message)
        .and_then(|()| stderr.write_all(b"\n"));
    ExitCode::FAILURE
}
