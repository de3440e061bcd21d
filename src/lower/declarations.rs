//! Declarations (SPEC §2, §4, §5, §6; COMPATIBILITY items 3, 4, 7): the sets `D_fluents`,
//! `D_act` and `D_proc` in `env` and the tables they name, read up front (`Do`, `solutions`)
//! or when a name is met (`holds`, `has_fval`), and a fluent's `initially` given as a value.
//!
//! In: `env`. Out: the [`Domain`](crate::domain::Domain)'s fluents, actions and procedures (with the axiom functions
//! stored in the lowering's axiom table), and the procedure bodies to lower. Invariant: a
//! name stands in one set only, and its checks run in the reference's order.

use mlua::{Lua, Table, Value};

use crate::domain::{Action, Fluent, Initially, Named, Proc};
use crate::error::{Error, Result};
use crate::lua_host::host_error as host;
use crate::read_log::{self, Key, Read};
use crate::term::{Interner, StrId};

use super::read::{
    describe, env_get, integer_value, is_keyword, raw, raw_bytes_field, raw_field, raw_pairs,
    show_number_or_type, show_value,
};
use super::{Lowerer, Source, MAX_NESTING, RESERVED_FIELDS};

/// A fluent's `initially` given as a value, checked and read (its error is kept, to be raised
/// when the value is first needed: SPEC §15 rule 20).
pub fn initial_value(
    lua: &Lua,
    value: &Value,
    arity: usize,
    fluent_name: &dyn Fn() -> String,
    interner: &mut Interner,
) -> Result<Result<Vec<crate::term::Tuple>>> {
    let where_ = || format!("fluent {}: value", fluent_name());
    let cell = std::cell::RefCell::new(std::mem::take(interner));
    let result = crate::lua_host::read_value(lua, value, arity, &where_, &cell, &|_| None);
    *interner = cell.into_inner();
    Ok(result)
}

impl Lowerer<'_> {
    fn read_set(&mut self, set_name: &str) -> Result<Vec<(Vec<u8>, StrId)>> {
        let set: Value = env_get(self.lua, self.env()?, set_name.as_bytes())?;
        let set = match set {
            Value::Nil => return Ok(Vec::new()),
            Value::Table(t) => t,
            other => {
                return Err(Error::at(
                    set_name,
                    format!("must be a set of names (a table), got {}", describe(&other)),
                ))
            }
        };
        let mut names = Vec::new();
        for (key, value) in raw_pairs(&set)? {
            let Value::String(key_string) = &key else {
                return Err(Error::at(
                    format!("{set_name}[{}]", show_value(&key)),
                    format!(
                        "a name must be a string, got {} (build sets with Set{{...}})",
                        describe(&key)
                    ),
                ));
            };
            let bytes = key_string.as_bytes().to_vec();
            if !matches!(value, Value::Boolean(true)) {
                return Err(Error::at(
                    format!("{set_name}.{}", crate::message_text::from_bytes(&bytes)),
                    format!("a set's value must be true, got {}", describe(&value)),
                ));
            }
            let id = self.interner.intern(&bytes);
            names.push((bytes, id));
        }
        // The keys of a table are distinct: the unstable sort gives the stable one's order.
        names.sort_unstable();
        Ok(names)
    }

    /// The table env names `name`, declared in `set_name`, and its path for messages.
    fn declared_table(&mut self, set_name: &str, name: StrId) -> Result<(Table, String)> {
        let bytes = self.interner.shared_bytes(name);
        let name = self.name_text(name);
        let path = format!("{set_name}.{name}");
        if is_keyword(&name) {
            return Err(Error::at(
                path,
                format!("'{name}' is a keyword and cannot be declared"),
            ));
        }
        let t: Value = env_get(self.lua, self.env()?, &bytes)?;
        match t {
            Value::Nil => Err(Error::at(path, format!("no table named '{name}'"))),
            Value::Table(t) => Ok((t, path)),
            other => Err(Error::at(
                path,
                format!("'{name}' must be a table, got {}", describe(&other)),
            )),
        }
    }

    /// Reads the fluent `name`; its effect axioms for the actions `actions` (id, name).
    fn read_fluent(&mut self, name: StrId, actions: &[(u32, Vec<u8>)]) -> Result<u32> {
        let text = self.name_text(name);
        let (t, path) = self.declared_table("D_fluents", name)?;
        let arity_value = raw_field(&t, "arity")?;
        let arity = match integer_value(&arity_value) {
            Some(a) if (0..=MAX_NESTING as i64).contains(&a) => a as usize,
            _ => {
                return Err(Error::at(
                    path,
                    format!(
                        "arity must be an integer from 0 to {MAX_NESTING}, got {}",
                        show_number_or_type(&arity_value)
                    ),
                ))
            }
        };
        // A table given as the value is logged as "a table": its contents, and which table
        // it is, are read again at every call (lowering_cache.rs), so a robot may replace it.
        let initially_value = read_log::unrecorded(|| raw_field(&t, "initially"))?;
        read_log::note(|| match &initially_value {
            Value::Table(_) => Read::AnyTable(t.clone(), Key::Str(b"initially".to_vec())),
            other => Read::Get(t.clone(), Key::Str(b"initially".to_vec()), other.clone()),
        });
        let initially = match initially_value {
            Value::Nil => return Err(Error::at(path, "missing initially")),
            Value::Function(_) => Initially::Function(self.store_axiom(initially_value)?),
            value => {
                let fluent = self.domain.get().fluents.len() as u32;
                self.value_initially.push((fluent, t.clone()));
                Initially::Value(initial_value(
                    self.lua,
                    &value,
                    arity,
                    &|| text.clone(),
                    self.interner,
                )?)
            }
        };
        let fluent = self.domain.get().fluents.len() as u32;
        let mut effects = Vec::new();
        for (action, action_name) in actions {
            let effect = raw_bytes_field(self.lua, &t, action_name)?;
            match effect {
                Value::Nil => {}
                Value::Function(_) => effects.push((*action, self.store_axiom(effect)?)),
                other => {
                    return Err(Error::at(
                        path,
                        format!(
                            "effect axiom '{}' is not a function ({})",
                            crate::message_text::from_bytes(action_name),
                            describe(&other)
                        ),
                    ))
                }
            }
        }
        let domain = self.domain_mut()?;
        domain.fluents.push(Fluent {
            name,
            arity,
            initially,
            changed: !effects.is_empty(),
        });
        domain.names.insert(name, Named::Fluent(fluent));
        for (action, axiom) in effects {
            domain.actions[action as usize]
                .effects
                .push((fluent, axiom));
        }
        Ok(fluent)
    }

    fn read_action(&mut self, name: StrId, id: u32) -> Result<()> {
        let text = self.name_text(name);
        let (t, path) = self.declared_table("D_act", name)?;
        if RESERVED_FIELDS.contains(&text.as_str()) {
            return Err(Error::at(
                path,
                "reserved name (name, arity and initially are fluent fields)",
            ));
        }
        let poss = raw_field(&t, "Poss")?;
        let poss = match poss {
            Value::Nil => return Err(Error::at(path, "missing Poss")),
            Value::Function(_) => self.store_axiom(poss)?,
            other => {
                return Err(Error::at(
                    path,
                    format!("Poss must be a function, got {}", describe(&other)),
                ))
            }
        };
        let name_value = self.store_name(name)?;
        let domain = self.domain_mut()?;
        while domain.actions.len() <= id as usize {
            domain.actions.push(Action {
                name,
                name_value: 0,
                poss: 0,
                effects: Vec::new(),
            });
        }
        domain.actions[id as usize].name = name;
        domain.actions[id as usize].name_value = name_value;
        domain.actions[id as usize].poss = poss;
        domain.names.insert(name, Named::Action(id));
        Ok(())
    }

    /// Reads a procedure's declaration; returns its body table and path.
    fn read_proc(&mut self, name: StrId, id: u32) -> Result<(Value, String, Vec<StrId>)> {
        let (t, path) = self.declared_table("D_proc", name)?;
        let params_path = format!("{path}[1]");
        let params_table = raw(&t, 1)?;
        if params_table.is_nil() {
            return Err(Error::at(params_path, "missing parameter list"));
        }
        let params = self.read_names(&params_table, &params_path, "parameters", true, 1)?;
        let body = raw(&t, 2)?;
        if body.is_nil() {
            return Err(Error::at(format!("{path}[2]"), "missing body"));
        }
        for (key, _) in raw_pairs(&t)? {
            if let Some(k) = integer_value(&key) {
                if k >= 3 {
                    return Err(Error::at(
                        format!("{path}[{}]", show_value(&key)),
                        "a procedure table holds only {params, body}",
                    ));
                }
            }
        }
        let domain = self.domain_mut()?;
        domain.procs.push(Proc {
            name,
            n_params: params.len(),
            frame_size: params.len(),
            body: 0,
        });
        domain.names.insert(name, Named::Proc(id));
        Ok((body, format!("{path}[2]"), params))
    }

    /// Reads the whole domain of `env` (Full mode); returns the procedures' bodies to lower.
    pub fn read_domain(&mut self) -> Result<Vec<(Value, String, Vec<StrId>)>> {
        let mut sets = Vec::new();
        for (k, set_name) in ["D_fluents", "D_act", "D_proc"].into_iter().enumerate() {
            let names = self.read_set(set_name)?;
            for (i, (bytes, id)) in names.iter().enumerate() {
                if let Some(&other) = self.kinds.get(id) {
                    let article = if matches!(other, Named::Action(_)) {
                        "an"
                    } else {
                        "a"
                    };
                    return Err(Error::at(
                        format!("{set_name}.{}", crate::message_text::from_bytes(bytes)),
                        format!(
                            "'{}' is declared twice (also {article} {})",
                            crate::message_text::from_bytes(bytes),
                            kind_text(other)
                        ),
                    ));
                }
                // Each set's names get their ids in this order (below).
                let i = i as u32;
                let named = [Named::Fluent(i), Named::Action(i), Named::Proc(i)][k];
                self.kinds.insert(*id, named);
            }
            sets.push(names);
        }
        let actions: Vec<(u32, Vec<u8>)> = sets[1]
            .iter()
            .enumerate()
            .map(|(i, (bytes, _))| (i as u32, bytes.clone()))
            .collect();
        {
            let domain = self.domain_mut()?;
            for (_, id) in &sets[1] {
                domain.actions.push(Action {
                    name: *id,
                    name_value: 0,
                    poss: 0,
                    effects: Vec::new(),
                });
            }
        }
        for (_, id) in sets[0].clone() {
            self.read_fluent(id, &actions)?;
        }
        for (i, (_, id)) in sets[1].clone().into_iter().enumerate() {
            self.read_action(id, i as u32)?;
        }
        let mut bodies = Vec::new();
        for (i, (_, id)) in sets[2].clone().into_iter().enumerate() {
            bodies.push(self.read_proc(id, i as u32)?);
        }
        Ok(bodies)
    }

    /// Whether `name` is in the set `set_name` of env (Lazy mode).
    fn set_has(&self, set_name: &str, name: StrId) -> Result<bool> {
        let set: Value = env_get(self.lua, self.env()?, set_name.as_bytes())?;
        let set = match set {
            Value::Nil => return Ok(false),
            Value::Table(t) => t,
            other => {
                return Err(Error::at(
                    set_name,
                    format!("must be a set of names (a table), got {}", describe(&other)),
                ))
            }
        };
        let key = self
            .lua
            .create_string(self.interner.bytes(name))
            .map_err(host)?;
        match set.raw_get::<Value>(key).map_err(host)? {
            Value::Nil => Ok(false),
            Value::Boolean(true) => Ok(true),
            other => Err(Error::at(
                format!("{set_name}.{}", self.name_text(name)),
                format!("a set's value must be true, got {}", describe(&other)),
            )),
        }
    }

    /// What a name is declared as, reading declarations on demand in Lazy mode.
    pub(super) fn fluent_named(&mut self, name: StrId) -> Result<Option<u32>> {
        if let Some(Named::Fluent(f)) = self.domain.get().lookup(name) {
            return Ok(Some(f));
        }
        if matches!(self.source, Source::Lazy) && self.set_has("D_fluents", name)? {
            let actions: Vec<(u32, Vec<u8>)> = self
                .domain
                .get()
                .actions
                .iter()
                .enumerate()
                .map(|(i, a)| (i as u32, self.interner.bytes(a.name).to_vec()))
                .collect();
            return Ok(Some(self.read_fluent(name, &actions)?));
        }
        Ok(None)
    }

    /// The action named so (Lazy mode reads its declaration).
    pub fn action_named(&mut self, name: StrId) -> Result<Option<u32>> {
        if let Some(Named::Action(a)) = self.domain.get().lookup(name) {
            return Ok(Some(a));
        }
        if matches!(self.source, Source::Lazy) && self.set_has("D_act", name)? {
            let id = self.domain.get().actions.len() as u32;
            self.read_action(name, id)?;
            return Ok(Some(id));
        }
        Ok(None)
    }

    /// The kind of a name for messages about unknown names.
    pub(super) fn kind_of(&self, name: StrId) -> Result<Option<&'static str>> {
        match self.source {
            Source::Full => Ok(self.kinds.get(&name).copied().map(kind_text)),
            Source::Fixed => Ok(self.domain.get().lookup(name).map(kind_text)),
            Source::Lazy => {
                for (set_name, kind) in [
                    ("D_fluents", "fluent"),
                    ("D_act", "action"),
                    ("D_proc", "proc"),
                ] {
                    let set: Value = env_get(self.lua, self.env()?, set_name.as_bytes())?;
                    if let Value::Table(set) = set {
                        let key = self
                            .lua
                            .create_string(self.interner.bytes(name))
                            .map_err(host)?;
                        if matches!(
                            set.raw_get::<Value>(key).map_err(host)?,
                            Value::Boolean(true)
                        ) {
                            return Ok(Some(kind));
                        }
                    }
                }
                Ok(None)
            }
        }
    }
}

/// The kind of a declared name, as messages write it.
fn kind_text(named: Named) -> &'static str {
    match named {
        Named::Fluent(_) => "fluent",
        Named::Action(_) => "action",
        Named::Proc(_) => "proc",
    }
}
