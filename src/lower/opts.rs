//! The `opts` of `Do` and `solutions` (SPEC §9; §15 rules 5, 25-27), read with ordinary
//! indexing, and the env that `holds` and `has_fval` resolve names in (rule 24).
//!
//! In: the `opts` argument and the name of the function it was given to. Out: the env and the
//! limits, or an error naming `opts.FIELD` or the argument.

use mlua::{Lua, Table, Value};

use crate::error::{Error, Result};
use crate::lua_host::host_error as host;

use super::read::{describe, integer_value, show_number_or_type};
use super::DEFAULT_MAX_DEPTH;

/// `opts` of `Do`/`solutions` (SPEC §9, §15 rules 5, 25-27).
pub struct Opts {
    pub env: Table,
    pub max_steps: Option<u64>,
    pub max_depth: u64,
}

/// Reads `opts` (argument `n` of `fname`), with ordinary indexing.
pub fn read_opts(lua: &Lua, opts: &Value, fname: &str, n: usize) -> Result<Opts> {
    let mut result = Opts {
        env: lua.globals(),
        max_steps: None,
        max_depth: DEFAULT_MAX_DEPTH,
    };
    let table = match opts {
        Value::Nil => return Ok(result),
        Value::Table(t) => t,
        other => {
            return Err(Error::Argument(format!(
                "bad argument #{n} to '{fname}' (table or nil expected, got {})",
                describe(other)
            )))
        }
    };
    match table.get::<Value>("env").map_err(host)? {
        Value::Nil => {}
        Value::Table(env) => result.env = env,
        other => {
            return Err(Error::at(
                "opts.env",
                format!("must be a table, got {}", describe(&other)),
            ))
        }
    }
    for field in ["max_steps", "max_depth"] {
        let v: Value = table.get(field).map_err(host)?;
        if v.is_nil() {
            continue;
        }
        match integer_value(&v) {
            Some(i) if i >= 0 => {
                if field == "max_steps" {
                    result.max_steps = Some(i as u64);
                } else {
                    result.max_depth = i as u64;
                }
            }
            _ => {
                return Err(Error::at(
                    format!("opts.{field}"),
                    format!("must be an integer >= 0, got {}", show_number_or_type(&v)),
                ))
            }
        }
    }
    Ok(result)
}

/// The env for `holds`/`has_fval` (SPEC §15 rule 24): `opts.env`, else `default`.
pub fn helper_env(opts: &Value, fname: &str, default: Table) -> Result<Table> {
    match opts {
        Value::Nil => Ok(default),
        Value::Table(t) => match t.get::<Value>("env").map_err(host)? {
            Value::Nil => Ok(default),
            Value::Table(env) => Ok(env),
            other => Err(Error::at(
                "opts.env",
                format!("must be a table, got {}", describe(&other)),
            )),
        },
        other => Err(Error::Argument(format!(
            "bad argument #3 to '{fname}' (table or nil expected, got {})",
            describe(other)
        ))),
    }
}
