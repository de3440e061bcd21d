//! Formulas and conditions (SPEC §7; §15 rules 10, 13): what `?`, `if`, `while`
//! and `holds` accept, with the static binding rule.
//!
//! In: formula tables, with the scope they are lowered in. Out: [`FormulaId`]s with the
//! variables each newly binds, and the witnesses of a `some` condition. Invariant: as for
//! statements, memoized, cycle-checked and bounded by [`MAX_NESTING`].

use std::rc::Rc;

use mlua::Value;

use crate::ast::{CmpOp, Cond, Formula, FormulaId, Operand, Slot};
use crate::error::{Error, Result};
use crate::term::StrId;

use super::read::{check_list, cycle_error, describe, expect_length, nest_error, raw};
use super::{ptr, with_stack, Lowered, Lowerer, Role, Scope, MAX_NESTING, STATEMENT_KEYWORDS};

impl Lowerer<'_> {
    /// What `?` accepts: a formula, or a list of formulas read as their conjunction.
    pub(super) fn condition_binding(
        &mut self,
        x: &Value,
        scope: &Scope,
        path: &str,
        depth: usize,
    ) -> Result<Lowered> {
        let table = match x {
            // A constant is a formula: `formula` lowers it.
            Value::Boolean(_) => return self.formula(x, scope, path, depth),
            Value::Table(table) => table,
            _ => {
                return Err(Error::at(
                    path,
                    format!(
                        "a formula or a list of formulas expected, got {}",
                        describe(x)
                    ),
                ))
            }
        };
        if matches!(raw(table, 1)?, Value::String(_)) {
            return self.formula(x, scope, path, depth);
        }
        let p = self.enter(table, path, depth)?;
        let key = self.memo_key(p, Role::Cond, depth, scope);
        if let Some(done) = self.formula_memo.get(&key) {
            return Ok(done.clone());
        }
        self.in_progress.insert(p);
        let n = check_list(table, path)?;
        let mut parts = Vec::with_capacity(n);
        let mut bound: Vec<StrId> = Vec::new();
        let mut part_scope = scope.clone();
        for i in 1..=n {
            let (part, newly) = self.formula(
                &raw(table, i)?,
                &part_scope,
                &format!("{path}[{i}]"),
                depth + 1,
            )?;
            parts.push(part);
            bound.extend(newly.iter().copied());
            part_scope = part_scope.binding(&newly);
        }
        self.in_progress.remove(&p);
        bound.sort_unstable();
        bound.dedup();
        let id = self.program.push_formula(Formula::And(parts.into()), path);
        let result: Lowered = (id, Rc::from(bound));
        self.formula_memo.insert(key, result.clone());
        Ok(result)
    }

    /// A test's condition: binds nothing (every visible variable is bound in statements).
    pub fn condition_public(&mut self, x: &Value, path: &str) -> Result<(FormulaId, usize)> {
        self.frame = 0;
        self.frame_size = 0;
        let formula = self.condition(x, &Scope::default(), path, 1)?;
        Ok((formula, self.frame_size))
    }

    pub(super) fn condition(
        &mut self,
        x: &Value,
        scope: &Scope,
        path: &str,
        depth: usize,
    ) -> Result<FormulaId> {
        let (formula, bound) = self.condition_binding(x, scope, path, depth)?;
        if let Some(name) = self.first_name(&bound) {
            return Err(Error::at(path, format!("unbound variable '{name}'")));
        }
        Ok(formula)
    }

    /// An `if`/`while` condition and the scope of its body: a single `some` formula binds
    /// its variables there (SPEC §8).
    pub(super) fn witness_condition(
        &mut self,
        x: &Value,
        scope: &Scope,
        path: &str,
        depth: usize,
    ) -> Result<(Cond, Scope)> {
        let formula = self.condition(x, scope, path, depth)?;
        if let Formula::Some { vars, body } = self.program.formula(formula) {
            let (vars, body) = (vars.clone(), *body);
            let mut body_scope = scope.clone();
            for (name, slot) in self.some_vars.get(&formula).cloned().unwrap_or_default() {
                body_scope.set(name, slot, true);
            }
            return Ok((
                Cond {
                    formula: body,
                    witnesses: Some(vars),
                },
                body_scope,
            ));
        }
        Ok((
            Cond {
                formula,
                witnesses: None,
            },
            scope.clone(),
        ))
    }

    /// The first of these names in byte order (the reference sorts names for messages).
    fn first_name(&self, names: &[StrId]) -> Option<String> {
        names
            .iter()
            .map(|n| self.interner.bytes(*n))
            .min()
            .map(crate::message_text::from_bytes)
    }

    fn require_bound(&self, newly: &[StrId], path: &str, why: &str) -> Result<()> {
        match self.first_name(newly) {
            Some(name) => Err(Error::at(
                path,
                format!("unbound variable '{name}' ({why})"),
            )),
            None => Ok(()),
        }
    }

    fn formula(&mut self, x: &Value, scope: &Scope, path: &str, depth: usize) -> Result<Lowered> {
        with_stack(|| self.formula_here(x, scope, path, depth))
    }

    fn formula_here(
        &mut self,
        x: &Value,
        scope: &Scope,
        path: &str,
        depth: usize,
    ) -> Result<Lowered> {
        if let Value::Boolean(b) = x {
            return Ok((
                self.program.push_formula(Formula::Const(*b), path),
                Rc::from([]),
            ));
        }
        let Value::Table(t) = x else {
            return Err(Error::at(
                path,
                format!(
                    "a formula must be a table or a boolean, got {}",
                    describe(x)
                ),
            ));
        };
        let p = self.enter(t, path, depth)?;
        let key = self.memo_key(p, Role::Formula, depth, scope);
        if let Some(done) = self.formula_memo.get(&key) {
            return Ok(done.clone());
        }
        self.in_progress.insert(p);
        let head_value = raw(t, 1)?;
        let Value::String(head_string) = &head_value else {
            return Err(Error::at(
                path,
                format!(
                    "a formula must start with a keyword or a fluent name, got {}",
                    describe(&head_value)
                ),
            ));
        };
        let head = head_string.as_bytes().to_vec();
        let head_text = crate::message_text::from_bytes(&head);
        let sub = |i: usize| format!("{path}[{i}]");
        let no_binding: Rc<[StrId]> = Rc::from([]);
        let (formula, bound): (Formula, Rc<[StrId]>) = match head_text.as_str() {
            "and" | "or" => {
                let n = expect_length(t, path, 1, usize::MAX, "and/or is {op, f1, ..., fn}")?;
                let mut parts = Vec::with_capacity(n.saturating_sub(1));
                if head_text == "and" {
                    let mut bound: Vec<StrId> = Vec::new();
                    let mut part_scope = scope.clone();
                    for i in 2..=n {
                        let (part, newly) =
                            self.formula(&raw(t, i)?, &part_scope, &sub(i), depth + 1)?;
                        parts.push(part);
                        bound.extend(newly.iter().copied());
                        part_scope = part_scope.binding(&newly);
                    }
                    bound.sort_unstable();
                    bound.dedup();
                    (Formula::And(parts.into()), Rc::from(bound))
                } else {
                    let mut bound: Option<Rc<[StrId]>> = None;
                    for i in 2..=n {
                        let (part, newly) = self.formula(&raw(t, i)?, scope, &sub(i), depth + 1)?;
                        parts.push(part);
                        match &bound {
                            None => bound = Some(newly),
                            Some(first) if **first == *newly => {}
                            Some(first) => {
                                // In byte order, as the reference sorts names.
                                let show = |names: &[StrId]| {
                                    let mut sorted: Vec<&[u8]> =
                                        names.iter().map(|n| self.interner.bytes(*n)).collect();
                                    sorted.sort_unstable();
                                    let texts: Vec<String> = sorted
                                        .into_iter()
                                        .map(crate::message_text::from_bytes)
                                        .collect();
                                    texts.join(", ")
                                };
                                return Err(Error::at(
                                    path,
                                    format!(
                                        "every part of an or must bind the same variables ({{{}}} in part 1, {{{}}} in part {})",
                                        show(first),
                                        show(&newly),
                                        i - 1
                                    ),
                                ));
                            }
                        }
                    }
                    let bound = bound.unwrap_or_else(|| no_binding.clone());
                    (
                        Formula::Or {
                            parts: parts.into(),
                            ground: bound.is_empty(),
                        },
                        bound,
                    )
                }
            }
            "not" => {
                expect_length(t, path, 2, 2, "a not is {\"not\", f}")?;
                let (f, newly) = self.formula(&raw(t, 2)?, scope, &sub(2), depth + 1)?;
                self.require_bound(&newly, path, "not needs its variables bound")?;
                (Formula::Not(f), no_binding)
            }
            "implies" => {
                expect_length(t, path, 3, 3, "an implies is {\"implies\", f, g}")?;
                let (f, newly_f) = self.formula(&raw(t, 2)?, scope, &sub(2), depth + 1)?;
                self.require_bound(&newly_f, path, "implies needs its variables bound")?;
                let (g, newly_g) = self.formula(&raw(t, 3)?, scope, &sub(3), depth + 1)?;
                self.require_bound(&newly_g, path, "implies needs its variables bound")?;
                (Formula::Implies(f, g), no_binding)
            }
            "some" | "all" => {
                let is_some = head_text == "some";
                expect_length(
                    t,
                    path,
                    3,
                    3,
                    &format!("{head_text} is {{\"{head_text}\", {{vars}}, f}}"),
                )?;
                let vars = self.read_names(
                    &raw(t, 2)?,
                    &sub(2),
                    &format!("{head_text} variables"),
                    false,
                    depth + 1,
                )?;
                let (inner, slots) = self.with_fresh(scope, &vars);
                let body_path = sub(3);
                let f_value = raw(t, 3)?;
                let (f, newly, f_table) = if is_some {
                    let (f, newly) = self.formula(&f_value, &inner, &body_path, depth + 1)?;
                    (f, newly, None)
                } else {
                    let f_table = match &f_value {
                        Value::Table(ft) if matches!(raw(ft, 1)?, Value::String(ref s) if s.as_bytes().as_ref() == b"implies") => {
                            ft.clone()
                        }
                        _ => {
                            return Err(Error::at(
                                body_path,
                                "the body of all must be an implies formula",
                            ))
                        }
                    };
                    if self.in_progress.contains(&ptr(&f_table)) {
                        return Err(cycle_error(&body_path));
                    }
                    if depth + 1 > MAX_NESTING {
                        return Err(nest_error(&body_path));
                    }
                    expect_length(
                        &f_table,
                        &body_path,
                        3,
                        3,
                        "an implies is {\"implies\", f, g}",
                    )?;
                    self.in_progress.insert(ptr(&f_table));
                    let (f, newly) = self.formula(
                        &raw(&f_table, 2)?,
                        &inner,
                        &format!("{body_path}[2]"),
                        depth + 2,
                    )?;
                    (f, newly, Some(f_table))
                };
                for name in &vars {
                    if !newly.contains(name) {
                        return Err(Error::at(
                            path,
                            format!(
                                "{head_text} variable '{}' is not bound by its formula",
                                self.name_text(*name)
                            ),
                        ));
                    }
                }
                let outer: Vec<StrId> = newly
                    .iter()
                    .copied()
                    .filter(|n| !vars.contains(n))
                    .collect();
                if let Some(name) = self.first_name(&outer) {
                    return Err(Error::at(
                        path,
                        format!(
                            "unbound variable '{name}' ({head_text} needs outer variables bound)"
                        ),
                    ));
                }
                if let Some(f_table) = f_table {
                    let g_scope = inner.binding(&vars);
                    let (g, newly_g) = self.formula(
                        &raw(&f_table, 3)?,
                        &g_scope,
                        &format!("{body_path}[3]"),
                        depth + 2,
                    )?;
                    self.require_bound(&newly_g, &body_path, "implies needs its variables bound")?;
                    self.in_progress.remove(&ptr(&f_table));
                    (
                        Formula::All {
                            vars: slots.into(),
                            cond: f,
                            body: g,
                        },
                        no_binding,
                    )
                } else {
                    let pairs: Vec<(StrId, Slot)> =
                        vars.iter().copied().zip(slots.iter().copied()).collect();
                    let formula = Formula::Some {
                        vars: slots.into(),
                        body: f,
                    };
                    self.in_progress.remove(&p);
                    let id = self.program.push_formula(formula, path);
                    self.some_vars.insert(id, pairs);
                    let result: Lowered = (id, no_binding);
                    self.formula_memo.insert(key, result.clone());
                    return Ok(result);
                }
            }
            "=" | "~=" | "<" | "<=" | ">" | ">=" => {
                expect_length(t, path, 3, 3, "a comparison is {op, t, u}")?;
                let op = match head_text.as_str() {
                    "=" => CmpOp::Eq,
                    "~=" => CmpOp::Ne,
                    "<" => CmpOp::Lt,
                    "<=" => CmpOp::Le,
                    ">" => CmpOp::Gt,
                    _ => CmpOp::Ge,
                };
                let left = self.term(&raw(t, 2)?, scope, &sub(2), false)?;
                let right = self.term(&raw(t, 3)?, scope, &sub(3), false)?;
                (Formula::Compare { op, left, right }, no_binding)
            }
            name if STATEMENT_KEYWORDS.contains(&name) => {
                return Err(Error::at(
                    path,
                    format!("unknown formula '{name}' (a statement keyword)"),
                ));
            }
            name => {
                let id = self.interner.intern(&head);
                let Some(fluent) = self.fluent_named(id)? else {
                    let why = match self.kind_of(id)? {
                        Some("proc") => "a procedure, not a fluent".to_string(),
                        Some("action") => "an action, not a fluent".to_string(),
                        Some(kind) => format!("a {kind}, not a fluent"),
                        None => "not in D_fluents".to_string(),
                    };
                    return Err(Error::at(path, format!("unknown formula '{name}' ({why})")));
                };
                let n = expect_length(t, path, 1, 2, "a fluent atom is {F, {args}}")?;
                let args = if n == 2 {
                    self.terms(&raw(t, 2)?, scope, &sub(2), depth + 1, true)?
                } else {
                    Vec::new()
                };
                let arity = self.domain.get().fluents[fluent as usize].arity;
                if args.len() != arity {
                    return Err(Error::at(
                        path,
                        format!(
                            "fluent '{name}' has arity {arity}, got {} argument{}",
                            args.len(),
                            if args.len() == 1 { "" } else { "s" }
                        ),
                    ));
                }
                let mut bound: Vec<StrId> = Vec::new();
                for arg in &args {
                    if let Operand::Var(slot) = arg {
                        if let Some((name, _, false)) = scope.vars.iter().find(|v| v.1 == *slot) {
                            bound.push(*name);
                        }
                    }
                }
                bound.sort_unstable();
                bound.dedup();
                (
                    Formula::Atom {
                        fluent,
                        args: args.into(),
                    },
                    Rc::from(bound),
                )
            }
        };
        self.in_progress.remove(&p);
        let id = self.program.push_formula(formula, path);
        let result: Lowered = (id, bound);
        self.formula_memo.insert(key, result.clone());
        Ok(result)
    }
}
