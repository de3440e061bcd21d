//! Fuzzes lowering (and whatever search follows it) with arbitrary Lua values.
//!
//! In: bytes, decoded into one Lua value: nested tables holding strings (mostly the names,
//! keywords and variables of the elevator domain), numbers (NaN and infinities among them),
//! booleans, `nil` holes, hash keys, and a few references to tables made earlier (shared
//! subtables) or still open (cycles). Out: nothing; the value goes to
//! `Do(value, {}, {max_steps = 50})`, `golog.solutions(value, {}, {max_steps = 50})`,
//! `holds(value)` and `has_fval(value)` on the paper's elevator.
//! Invariant checked: every call returns or raises a string error reading `golog: ` that is
//! not an internal error; no panic, crash or stack overflow; the elevator still gives its
//! trace every 256 inputs. Shared references are capped at 8 per input so that a DAG cannot
//! make the (legal, finite) search exponential and look like a hang.

#![no_main]

use std::cell::RefCell;

use libfuzzer_sys::fuzz_target;
use mlua::{Function, Lua, Table, Value};

const PRELUDE: &str = include_str!("../../tests/hostile/prelude.lua");

/// Runs the entry points on one value and checks what they raise.
const CHECK: &str = r#"
local value = ...
local function check(what, ok, e)
  if ok then return end
  if type(e) ~= "string" then error(what .. ": the error value is a " .. type(e), 0) end
  if not e:find("golog: ", 1, true) then error(what .. ": not a golog error: " .. e, 0) end
  if e:find("internal error", 1, true) then error(what .. ": " .. e, 0) end
end
check("Do", pcall(Do, value, {}, {max_steps = 50}))
local ok, it = pcall(golog.solutions, value, {}, {max_steps = 50})
check("solutions", ok, it)
if ok then
  for _ = 1, 3 do
    local ok_step, s = pcall(it)
    check("iterator", ok_step, s)
    if not ok_step or s == nil then break end
  end
end
check("holds", pcall(holds, value))
check("has_fval", pcall(has_fval, value))
check("Do as s", pcall(Do, {}, value))
"#;

const USABLE: &str = "H.usable('fuzz')";

/// The words strings are drawn from: what makes a value look like a program or formula.
#[rustfmt::skip]
const WORDS: &[&str] = &[
    "?", "#", "if", "while", "star", "pi", "and", "or", "not", "implies", "some", "all", "=", "~=",
    "<", "<=", ">", ">=", "up", "down", "turnoff", "open", "close", "on", "currentFloor",
    "proc_goFloor", "proc_serve", "proc_park", "proc_control", "N", "n", "x", "y", "3", "5", "0",
    "fly", "", "name", "arity", "initially", "Poss",
];

const MAX_TABLES: usize = 256;
const MAX_SHARED: usize = 8;

struct Fuzzer {
    lua: Lua,
    check: Function,
    usable: Function,
    runs: u64,
}

thread_local! {
    static FUZZER: RefCell<Option<Fuzzer>> = const { RefCell::new(None) };
}

fn setup() -> Fuzzer {
    let lua = Lua::new();
    golog::register(&lua).expect("register");
    lua.load("golog = require 'golog'").exec().expect("require");
    let helpers: Table = lua.load(PRELUDE).eval().expect("prelude");
    lua.globals().set("H", helpers).expect("H");
    lua.load("H.elevator(_G)").exec().expect("elevator");
    let check = lua.load(CHECK).into_function().expect("check");
    let usable = lua.load(USABLE).into_function().expect("usable");
    Fuzzer {
        lua,
        check,
        usable,
        runs: 0,
    }
}

/// Decodes bytes into a Lua value (see the file's doc).
struct Builder<'a> {
    lua: &'a Lua,
    bytes: &'a [u8],
    pos: usize,
    /// Every table made so far, for shared references.
    made: Vec<Table>,
    /// The tables still open, innermost last, each with its next list index.
    open: Vec<(Table, i64)>,
    shared: usize,
}

impl Builder<'_> {
    fn byte(&mut self) -> u8 {
        let b = self.bytes.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }

    fn scalar(&mut self, tag: u8) -> mlua::Result<Value> {
        Ok(match tag % 8 {
            0..=2 => {
                let w = WORDS[self.byte() as usize % WORDS.len()];
                Value::String(self.lua.create_string(w)?)
            }
            3 => Value::Integer(i64::from(self.byte() as i8)),
            4 => Value::Number(match self.byte() % 6 {
                0 => f64::NAN,
                1 => f64::INFINITY,
                2 => f64::NEG_INFINITY,
                3 => -0.0,
                4 => 3.0,
                _ => 0.5,
            }),
            5 => Value::Boolean(self.byte().is_multiple_of(2)),
            6 => {
                let n = self.byte() as usize % 8;
                let raw: Vec<u8> = (0..n).map(|_| self.byte()).collect();
                Value::String(self.lua.create_string(raw)?)
            }
            _ => Value::Nil,
        })
    }

    /// Appends v to the innermost open table (a `nil` leaves a hole).
    fn append(&mut self, v: Value) -> mlua::Result<()> {
        if let Some((t, next)) = self.open.last_mut() {
            if !v.is_nil() {
                t.raw_set(*next, v)?;
            }
            *next += 1;
        }
        Ok(())
    }

    fn build(mut self) -> mlua::Result<Value> {
        let root = self.lua.create_table()?;
        self.made.push(root.clone());
        self.open.push((root.clone(), 1));
        while self.pos < self.bytes.len() {
            let op = self.byte();
            match op % 16 {
                // Open a new table inside the current one.
                0..=3 if self.made.len() < MAX_TABLES => {
                    let t = self.lua.create_table()?;
                    self.made.push(t.clone());
                    self.append(Value::Table(t.clone()))?;
                    self.open.push((t, 1));
                }
                // Close the current table.
                4..=6 => {
                    if self.open.len() > 1 {
                        self.open.pop();
                    }
                }
                // A reference to a table made earlier: shared, or a cycle if still open.
                7 if self.shared < MAX_SHARED => {
                    self.shared += 1;
                    let i = self.byte() as usize % self.made.len();
                    let t = self.made[i].clone();
                    self.append(Value::Table(t))?;
                }
                // A hash key on the current table.
                8 => {
                    let key_tag = self.byte();
                    let key = self.scalar(key_tag)?;
                    let value_tag = self.byte();
                    let value = self.scalar(value_tag)?;
                    let ok_key = match &key {
                        Value::Nil => false,
                        Value::Number(f) => !f.is_nan(),
                        _ => true,
                    };
                    if ok_key {
                        if let Some((t, _)) = self.open.last() {
                            t.raw_set(key, value)?;
                        }
                    }
                }
                _ => {
                    let v = self.scalar(op >> 4)?;
                    self.append(v)?;
                }
            }
        }
        // The root's first element when it is the only one, else the root itself.
        let first: Value = root.raw_get(1)?;
        if root.raw_len() == 1 && matches!(first, Value::Table(_)) {
            Ok(first)
        } else {
            Ok(Value::Table(root))
        }
    }
}

fuzz_target!(|data: &[u8]| {
    FUZZER.with(|cell| {
        let mut slot = cell.borrow_mut();
        let fuzzer = slot.get_or_insert_with(setup);
        let builder = Builder {
            lua: &fuzzer.lua,
            bytes: data,
            pos: 0,
            made: Vec::new(),
            open: Vec::new(),
            shared: 0,
        };
        let value = builder.build().expect("building the value");
        if let Err(e) = fuzzer.check.call::<()>(value) {
            panic!("golog misbehaved: {e}");
        }
        fuzzer.runs += 1;
        if fuzzer.runs.is_multiple_of(256) {
            if let Err(e) = fuzzer.usable.call::<()>(()) {
                panic!("the state is no longer usable: {e}");
            }
            fuzzer.lua.gc_collect().expect("collect");
        }
    });
});
