//! The Rust API: a Lua state with golog registered, for robot programs written in Rust.
//!
//! In: domain files in the paper's format (Lua source) and programs (Lua table
//! constructors, or a procedure's name). Out: [`Execution`]s, the actions of the situation
//! `Do` returned and its failure flag, as plain Rust values. Invariant: this module is a thin
//! layer over the Lua surface of [`crate::api`]; every result is what `Do` gives a Lua caller.
//!
//! ```
//! let golog = golog::Golog::new()?;
//! golog.load_domain_file("examples/elevator.lua")?;
//! let execution = golog.run_procedure("proc_control")?;
//! assert!(!execution.failure);
//! assert_eq!(
//!     execution.to_string(),
//!     "down(3) turnoff(3) open close up(5) turnoff(5) open close down(0) open"
//! );
//! # Ok::<(), mlua::Error>(())
//! ```

use std::fmt;
use std::path::Path;

use mlua::{Lua, Table, Value};

/// A Lua 5.x state with the native golog module loaded (`require "golog"` finds it, and the
/// paper's globals are set).
pub struct Golog {
    lua: Lua,
    /// The module's `Do`, fetched once.
    do_function: mlua::Function,
}

/// An argument of an action, as the domain gave it. A string that is not UTF-8 (a domain
/// written in Latin-1) is read with U+FFFD in place of each bad sequence, here and in
/// [`Action::name`]; the Lua API hands the bytes over as they are.
#[derive(Clone, Debug, PartialEq)]
pub enum Arg {
    Str(String),
    Int(i64),
    Num(f64),
    Bool(bool),
}

/// One action of a situation: its name and arguments.
#[derive(Clone, Debug, PartialEq)]
pub struct Action {
    pub name: String,
    pub args: Vec<Arg>,
}

/// What `Do` returned: the situation's actions, oldest first, and the failure flag (on
/// failure, the longest situation the search reached).
#[derive(Clone, Debug, PartialEq)]
pub struct Execution {
    pub actions: Vec<Action>,
    pub failure: bool,
}

impl Golog {
    /// A new Lua state (the standard libraries) with golog registered.
    pub fn new() -> mlua::Result<Golog> {
        let lua = Lua::new();
        let module = crate::api::register(&lua)?;
        let do_function = module.get("Do")?;
        Ok(Golog { lua, do_function })
    }

    /// The Lua state, to define a domain or call `Do` directly.
    pub fn lua(&self) -> &Lua {
        &self.lua
    }

    /// Runs a domain file (the paper's format: it declares `D_fluents`, `D_act`, `D_proc`
    /// and their tables as globals). The file is Lua source in any encoding, read as bytes, as
    /// `dofile` reads it (a domain written in Latin-1 loads; see [`Arg`] for how its names
    /// come back).
    pub fn load_domain_file(&self, path: impl AsRef<Path>) -> mlua::Result<()> {
        let path = path.as_ref();
        let source = std::fs::read(path).map_err(|e| {
            mlua::Error::runtime(format!("golog: cannot read {}: {e}", path.display()))
        })?;
        self.load_chunk(&source, &path.display().to_string())
    }

    /// Runs domain source text; `chunk_name` appears in error positions.
    pub fn load_domain(&self, source: &str, chunk_name: &str) -> mlua::Result<()> {
        self.load_chunk(source.as_bytes(), chunk_name)
    }

    fn load_chunk(&self, source: &[u8], chunk_name: &str) -> mlua::Result<()> {
        self.lua
            .load(source)
            .set_name(format!("@{chunk_name}"))
            .exec()
    }

    /// `Do(program)` from S0, the program given as a Lua expression, e.g.
    /// `{{"proc_serve", {"3"}}}`.
    pub fn run(&self, program: &str) -> mlua::Result<Execution> {
        let program: Value = self
            .lua
            .load(format!("return {program}"))
            .set_name("=program")
            .eval()?;
        self.run_value(program)
    }

    /// `Do({{name}})` from S0: runs the procedure (or action) `name`.
    pub fn run_procedure(&self, name: &str) -> mlua::Result<Execution> {
        let call = self.lua.create_table()?;
        call.raw_set(1, name)?;
        let program = self.lua.create_table()?;
        program.raw_set(1, call)?;
        self.run_value(Value::Table(program))
    }

    fn run_value(&self, program: Value) -> mlua::Result<Execution> {
        let (situation, failure): (Table, bool) = self.do_function.call((program, Value::Nil))?;
        let mut actions = Vec::new();
        for action in situation.sequence_values::<Table>() {
            let action = action?;
            let name = action.raw_get::<mlua::LuaString>(1)?.to_string_lossy();
            let arg_table: Table = action.raw_get(2)?;
            let mut args = Vec::new();
            for value in arg_table.sequence_values::<Value>() {
                args.push(match value? {
                    Value::String(s) => Arg::Str(s.to_string_lossy()),
                    Value::Integer(i) => Arg::Int(i),
                    Value::Number(n) => Arg::Num(n),
                    Value::Boolean(b) => Arg::Bool(b),
                    other => {
                        return Err(mlua::Error::runtime(format!(
                            "golog: unexpected argument of type {} in a situation",
                            other.type_name()
                        )))
                    }
                });
            }
            actions.push(Action { name, args });
        }
        Ok(Execution { actions, failure })
    }
}

impl fmt::Display for Arg {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Arg::Str(s) => write!(f, "{s}"),
            Arg::Int(i) => write!(f, "{}", crate::lua_number::integer_text(*i)),
            Arg::Num(n) => write!(f, "{}", crate::lua_number::float_text(*n)),
            Arg::Bool(b) => write!(f, "{b}"),
        }
    }
}

/// The trace notation (COMPATIBILITY.md): `name(a1,a2)`, or `name` without arguments.
impl fmt::Display for Action {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.name)?;
        if !self.args.is_empty() {
            let args: Vec<String> = self.args.iter().map(ToString::to_string).collect();
            write!(f, "({})", args.join(","))?;
        }
        Ok(())
    }
}

/// The actions in the trace notation, separated by spaces.
impl fmt::Display for Execution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let actions: Vec<String> = self.actions.iter().map(ToString::to_string).collect();
        write!(f, "{}", actions.join(" "))
    }
}

#[cfg(test)]
mod tests {
    use super::Golog;

    /// A number argument reads in the trace as Lua's `tostring` writes it, on every host
    /// (on Lua 5.1 and LuaJIT mlua reads an integral float as an integer).
    #[test]
    fn a_number_argument_is_traced_as_tostring_writes_it() -> mlua::Result<()> {
        let golog = Golog::new()?;
        golog.load_domain(
            r#"
            D_fluents = Set{}
            D_act = Set{"go"}
            D_proc = Set{}
            go = {name = "go", Poss = function() return true end}
            "#,
            "domain",
        )?;
        for number in ["1e15", "2.5", "0.1 + 0.2", "-0.0", "1/0", "3", "2^53"] {
            let execution = golog.run(&format!("{{{{\"go\", {{{number}}}}}}}"))?;
            let wanted: String = golog
                .lua()
                .load(format!("return 'go(' .. tostring({number}) .. ')'"))
                .eval()?;
            assert_eq!(execution.to_string(), wanted, "{number}");
        }
        Ok(())
    }

    /// Names and string arguments that are not UTF-8 come back with U+FFFD in place of each
    /// bad byte (`Arg`'s documentation), not as an error.
    #[test]
    fn a_name_that_is_not_utf8_is_read_lossily() -> mlua::Result<()> {
        let golog = Golog::new()?;
        golog.load_domain(
            "D_fluents = Set{}\nD_act = Set{'s\\233rvir'}\nD_proc = Set{}\n\
             _G['s\\233rvir'] = {Poss = function() return true end}",
            "latin1",
        )?;
        let execution = golog.run(r#"{{"s\233rvir", {"\233t\233", 1}}}"#)?;
        assert_lossy_servir(&execution);
        Ok(())
    }

    /// A domain file in Latin-1 (not UTF-8) loads, as `dofile` would load it, and runs; a file
    /// that cannot be read is named in a `golog:` error.
    #[test]
    fn a_domain_file_that_is_not_utf8_loads() -> mlua::Result<()> {
        let dir = std::env::temp_dir().join(format!("golog-embed-{}", std::process::id()));
        std::fs::create_dir_all(&dir).map_err(mlua::Error::external)?;
        let file = dir.join("latin1.lua");
        let mut source = b"D_fluents = Set{}\nD_act = Set{'s".to_vec();
        source.extend_from_slice(b"\xe9rvir'}\nD_proc = Set{}\n_G['s\xe9rvir'] = ");
        source.extend_from_slice(b"{Poss = function() return true end}\n");
        source.extend_from_slice(b"PROGRAM = {{'s\xe9rvir', {'\xe9t\xe9', 1}}}\n");
        std::fs::write(&file, &source).map_err(mlua::Error::external)?;
        let golog = Golog::new()?;
        let loaded = golog.load_domain_file(&file);
        let missing = golog.load_domain_file(dir.join("missing.lua"));
        std::fs::remove_dir_all(&dir).map_err(mlua::Error::external)?;
        loaded?;
        let program: mlua::Value = golog.lua().globals().get("PROGRAM")?;
        assert_lossy_servir(&golog.run_value(program)?);
        let message = missing.expect_err("a missing file is an error").to_string();
        assert!(
            message.contains("golog: cannot read ") && message.contains("missing.lua"),
            "{message}"
        );
        Ok(())
    }

    /// The one action `s\233rvir("\233t\233", 1)` of the Latin-1 domains above, read lossily.
    fn assert_lossy_servir(execution: &super::Execution) {
        assert_eq!(execution.actions.len(), 1);
        assert_eq!(execution.actions[0].name, "s\u{FFFD}rvir");
        assert_eq!(
            execution.actions[0].args,
            vec![
                super::Arg::Str("\u{FFFD}t\u{FFFD}".to_string()),
                super::Arg::Int(1)
            ]
        );
    }
}
