//! Reading Lua tables for the lowering: raw reads, lengths and walks that note each read in
//! the read log while `Do` or `solutions` lowers (`read_log.rs`: how a later call reuses the
//! lowering), values as terms, and the texts the lowering's errors share (Lua's type names,
//! nesting and cycles).
//!
//! In: tables and values of the program, the domain and `s`. Out: what each read gave, or a
//! `golog: ...` error naming the path. Invariant: every table read of the lowering goes
//! through these functions (`env` with ordinary indexing, everything else raw: SPEC §15
//! rule 1).

use mlua::{Lua, Table, Value};

use crate::error::{Error, Result};
use crate::lua_host::host_error as host;
use crate::read_log::{self, Key, Read};
use crate::term::{Interner, Term};

use super::{FORMULA_KEYWORDS, MAX_NESTING, STATEMENT_KEYWORDS};

/// Lua's `type(v)`, with NaN told apart (as the reference's messages do).
pub fn describe(v: &Value) -> &'static str {
    match v {
        Value::Nil => "nil",
        Value::Boolean(_) => "boolean",
        Value::Integer(_) => "number",
        Value::Number(f) if f.is_nan() => "NaN",
        Value::Number(_) => "number",
        Value::String(_) => "string",
        Value::Table(_) => "table",
        Value::Function(_) => "function",
        Value::Thread(_) => "thread",
        _ => "userdata",
    }
}

/// Lua's `tostring` of a key or number, for messages: a table, function, thread or userdata
/// as its type and address (`table: 0x55d0c8a3e2f0`; a `__tostring` or `__name` is not
/// consulted, COMPATIBILITY.md item 15).
pub(super) fn show_value(v: &Value) -> String {
    match v {
        Value::Integer(i) => crate::lua_number::integer_text(*i),
        Value::Number(f) => crate::lua_number::float_text(*f),
        Value::Boolean(b) => b.to_string(),
        Value::String(s) => crate::message_text::from_bytes(&s.as_bytes()),
        other => format!("{}: {:p}", describe(other), other.to_pointer()),
    }
}

/// The term a Lua value is, if it is one (SPEC §3; NaN is not a term).
pub fn to_term(v: &Value, interner: &mut Interner) -> Option<Term> {
    match v {
        Value::Boolean(b) => Some(Term::Bool(*b)),
        Value::Integer(i) => Some(Term::Int(*i)),
        Value::Number(f) if !f.is_nan() => Some(Term::Num(*f)),
        Value::String(s) => Some(Term::Str(interner.intern(&s.as_bytes()))),
        _ => None,
    }
}

pub(super) fn is_keyword(name: &str) -> bool {
    STATEMENT_KEYWORDS.contains(&name) || FORMULA_KEYWORDS.contains(&name)
}

pub(super) fn integer_value(v: &Value) -> Option<i64> {
    match v {
        Value::Integer(i) => Some(*i),
        Value::Number(f) if f.is_finite() && f.fract() == 0.0 => Some(*f as i64),
        _ => None,
    }
}

pub(super) fn show_number_or_type(v: &Value) -> String {
    match v {
        // NaN too: `tostring` writes it as the C library does (`nan`, `-nan`).
        Value::Integer(_) | Value::Number(_) => show_value(v),
        other => describe(other).to_string(),
    }
}

pub(super) fn nest_error(path: &str) -> Error {
    Error::at(path, format!("tables nest more than {MAX_NESTING} deep"))
}

pub(super) fn cycle_error(path: &str) -> Error {
    Error::at(path, "cycle: a table contains itself")
}

// Every table read below goes through these functions, which note it in the read log while
// `Do` or `solutions` lowers (`read_log.rs`: how a later call reuses the lowering).

pub(super) fn raw(t: &Table, i: usize) -> Result<Value> {
    let value: Value = t.raw_get(i).map_err(host)?;
    read_log::note(|| Read::Get(t.clone(), Key::Int(i), value.clone()));
    Ok(value)
}

pub(super) fn raw_field(t: &Table, key: &str) -> Result<Value> {
    let value: Value = t.raw_get(key).map_err(host)?;
    read_log::note(|| Read::Get(t.clone(), Key::Str(key.as_bytes().to_vec()), value.clone()));
    Ok(value)
}

pub(super) fn raw_bytes_field(lua: &Lua, t: &Table, key: &[u8]) -> Result<Value> {
    let value: Value = t
        .raw_get(lua.create_string(key).map_err(host)?)
        .map_err(host)?;
    read_log::note(|| Read::Get(t.clone(), Key::Str(key.to_vec()), value.clone()));
    Ok(value)
}

pub(super) fn raw_len(t: &Table) -> usize {
    let n = t.raw_len();
    read_log::note(|| Read::Len(t.clone(), n));
    n
}

/// Every key and value of a table, in `next` order.
pub(super) fn raw_pairs(t: &Table) -> Result<Vec<(Value, Value)>> {
    let mut pairs = Vec::new();
    for pair in t.pairs::<Value, Value>() {
        pairs.push(pair.map_err(host)?);
    }
    read_log::note(|| Read::Count(t.clone(), pairs.len()));
    for (key, value) in &pairs {
        read_log::note(|| Read::Get(t.clone(), Key::Value(key.clone()), value.clone()));
    }
    Ok(pairs)
}

/// `env[name]`, with ordinary indexing (SPEC §15 rule 1); `name` is a Lua string's bytes,
/// which need not be UTF-8.
pub(super) fn env_get(lua: &Lua, env: &Table, name: &[u8]) -> Result<Value> {
    let key = lua.create_string(name).map_err(host)?;
    let value: Value = env.get(key).map_err(host)?;
    read_log::note(|| Read::Env(name.to_vec(), value.clone()));
    Ok(value)
}

/// The raw length of a list, after checking that none of its elements is nil.
pub(super) fn check_list(t: &Table, path: &str) -> Result<usize> {
    let n = raw_len(t);
    for i in 1..=n {
        if raw(t, i)?.is_nil() {
            return Err(Error::at(format!("{path}[{i}]"), "nil in a list"));
        }
    }
    Ok(n)
}

pub(super) fn expect_length(
    t: &Table,
    path: &str,
    low: usize,
    high: usize,
    shape: &str,
) -> Result<usize> {
    let n = check_list(t, path)?;
    if n < low || n > high {
        return Err(Error::at(path, format!("{shape}, got {n} elements")));
    }
    Ok(n)
}
