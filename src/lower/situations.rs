//! A situation table given to `Do`, `solutions`, `holds` or `has_fval` (SPEC §9, §15 rule
//! 11): each element `{name}` or `{name, args}`, `name` in `D_act`, `args` a list of terms.
//!
//! In: the `s` argument and its path for messages. Out: its actions, oldest first.

use std::rc::Rc;

use mlua::Value;

use crate::error::{Error, Result};
use crate::term::Term;

use super::read::{check_list, describe, raw, to_term};
use super::{Lowerer, MAX_ARGS};

impl Lowerer<'_> {
    /// Reads a situation table into its actions, oldest first.
    pub fn read_situation(&mut self, s: &Value, path: &str) -> Result<Vec<(u32, Rc<[Term]>)>> {
        let list = match s {
            Value::Nil => return Ok(Vec::new()),
            Value::Table(t) => t,
            _ => return Ok(Vec::new()),
        };
        let n = check_list(list, path)?;
        let mut actions = Vec::with_capacity(n);
        for i in 1..=n {
            let item_path = format!("{path}[{i}]");
            let item = match raw(list, i)? {
                Value::Table(t) => t,
                other => {
                    return Err(Error::at(
                        item_path,
                        format!(
                            "an action must be a table {{name, args}}, got {}",
                            describe(&other)
                        ),
                    ))
                }
            };
            let len = item.raw_len();
            if !(1..=2).contains(&len) {
                return Err(Error::at(
                    item_path,
                    format!("an action is {{name}} or {{name, args}}, got {len} elements"),
                ));
            }
            let name = match raw(&item, 1)? {
                Value::String(s) => self.interner.intern(&s.as_bytes()),
                other => {
                    return Err(Error::at(
                        format!("{item_path}[1]"),
                        format!("an action name must be a string, got {}", describe(&other)),
                    ))
                }
            };
            let Some(action) = self.action_named(name)? else {
                return Err(Error::at(
                    format!("{item_path}[1]"),
                    format!("unknown action '{}' (not in D_act)", self.name_text(name)),
                ));
            };
            let mut args = Vec::new();
            match raw(&item, 2)? {
                Value::Nil => {}
                Value::Table(args_table) => {
                    let args_path = format!("{item_path}[2]");
                    let count = check_list(&args_table, &args_path)?;
                    if count > MAX_ARGS {
                        return Err(Error::at(
                            args_path,
                            format!("more than {MAX_ARGS} arguments"),
                        ));
                    }
                    for j in 1..=count {
                        let v = raw(&args_table, j)?;
                        match to_term(&v, self.interner) {
                            Some(term) => args.push(term),
                            None => {
                                return Err(Error::at(
                                    format!("{args_path}[{j}]"),
                                    format!("not a term ({})", describe(&v)),
                                ))
                            }
                        }
                    }
                }
                other => {
                    return Err(Error::at(
                        format!("{item_path}[2]"),
                        format!("arguments must be a list, got {}", describe(&other)),
                    ))
                }
            }
            actions.push((action, Rc::from(args)));
        }
        Ok(actions)
    }
}
