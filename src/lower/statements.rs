//! Programs and statements (SPEC §8; §15 rules 3, 4, 6-8, 12, 13, 19) into the arena
//! program: the call's program, and every procedure body of `D_proc`, reached or not.
//!
//! In: program and statement tables, with the scope they are lowered in. Out: [`StmtId`]s,
//! and each frame's size. Invariant: a (table, role, depth, frame, scope) is lowered once
//! (memoized); a table being lowered that is met again is a cycle; nesting beyond
//! [`MAX_NESTING`] is an error before any deeper recursion.

use mlua::{Table, Value};

use crate::ast::{Operand, Slot, Stmt, StmtId};
use crate::domain::Named;
use crate::error::{Error, Result};
use crate::term::StrId;

use super::read::{
    check_list, cycle_error, describe, expect_length, nest_error, raw, raw_len, to_term,
};
use super::{ptr, with_stack, Lowerer, Role, Scope, FORMULA_KEYWORDS, MAX_ARGS, MAX_NESTING};

impl Lowerer<'_> {
    /// Lowers the program of a call (frame 0); returns the root and the size of its frame.
    /// A fresh lowering lowers the program before the procedure bodies ([`Self::lower_bodies`]),
    /// so that an error in both is reported from the program, as the reference does.
    pub fn lower_program(&mut self, program: &Value) -> Result<(StmtId, usize)> {
        self.frame = 0;
        self.frame_size = 0;
        let root = self.body(program, &Scope::default(), "program", 1)?;
        Ok((root, self.frame_size))
    }

    /// Lowers every procedure body of `D_proc` (frame `i + 1` for the `i`-th), reached or not,
    /// into the domain's procedures. No body shares a memo entry with the program (the frame
    /// is part of the key), so the bodies lower the same after any program.
    pub fn lower_bodies(&mut self, bodies: Vec<(Value, String, Vec<StrId>)>) -> Result<()> {
        for (i, (body, path, params)) in bodies.into_iter().enumerate() {
            self.frame = i as u32 + 1;
            self.frame_size = params.len();
            let mut scope = Scope::default();
            for (slot, name) in params.iter().enumerate() {
                scope.set(*name, slot as Slot, true);
            }
            let stmt = self.body(&body, &scope, &path, 1)?;
            let frame_size = self.frame_size;
            let decl = &mut self.domain_mut()?.procs[i];
            decl.body = stmt;
            decl.frame_size = frame_size;
        }
        Ok(())
    }

    /// A program or a statement (SPEC §8: which one a table is).
    fn body(&mut self, t: &Value, scope: &Scope, path: &str, depth: usize) -> Result<StmtId> {
        with_stack(|| self.body_here(t, scope, path, depth))
    }

    fn body_here(&mut self, t: &Value, scope: &Scope, path: &str, depth: usize) -> Result<StmtId> {
        let Value::Table(table) = t else {
            return Err(Error::at(
                path,
                format!(
                    "a program or statement must be a table, got {}",
                    describe(t)
                ),
            ));
        };
        match raw(table, 1)? {
            Value::String(_) => self.statement(table, scope, path, depth),
            Value::Table(_) => self.program_list(table, scope, path, depth),
            Value::Nil if raw_len(table) == 0 => self.program_list(table, scope, path, depth),
            Value::Nil => Err(Error::at(format!("{path}[1]"), "nil in a list")),
            other => Err(Error::at(
                path,
                format!(
                    "a statement must start with a name, got {}",
                    describe(&other)
                ),
            )),
        }
    }

    pub(super) fn memo_key(
        &mut self,
        p: usize,
        role: Role,
        depth: usize,
        scope: &Scope,
    ) -> (usize, Role, usize, u32, u32) {
        (p, role, depth, self.frame, self.scope_id(scope))
    }

    fn program_list(
        &mut self,
        t: &Table,
        scope: &Scope,
        path: &str,
        depth: usize,
    ) -> Result<StmtId> {
        let p = self.enter(t, path, depth)?;
        let key = self.memo_key(p, Role::Body, depth, scope);
        if let Some(&done) = self.stmt_memo.get(&key) {
            return Ok(done);
        }
        self.in_progress.insert(p);
        let n = check_list(t, path)?;
        let mut items = Vec::with_capacity(n);
        for i in 1..=n {
            let item_path = format!("{path}[{i}]");
            let item = raw(t, i)?;
            if !matches!(item, Value::Table(_)) {
                return Err(Error::at(
                    item_path,
                    format!("a statement must be a table, got {}", describe(&item)),
                ));
            }
            items.push(self.body(&item, scope, &item_path, depth + 1)?);
        }
        self.in_progress.remove(&p);
        let id = self.program.push_stmt(Stmt::Seq(items.into()), path);
        self.stmt_memo.insert(key, id);
        Ok(id)
    }

    fn statement(&mut self, t: &Table, scope: &Scope, path: &str, depth: usize) -> Result<StmtId> {
        let p = self.enter(t, path, depth)?;
        let key = self.memo_key(p, Role::Body, depth, scope);
        if let Some(&done) = self.stmt_memo.get(&key) {
            return Ok(done);
        }
        self.in_progress.insert(p);
        let head_value = raw(t, 1)?;
        let head = match &head_value {
            Value::String(s) => s.as_bytes().to_vec(),
            _ => Vec::new(),
        };
        let head_text = crate::message_text::from_bytes(&head);
        let sub = |i: usize| format!("{path}[{i}]");
        let stmt = match head_text.as_str() {
            "?" => {
                expect_length(t, path, 2, 2, "a test is {\"?\", formula}")?;
                let formula = self.condition(&raw(t, 2)?, scope, &sub(2), depth + 1)?;
                Stmt::Test(formula)
            }
            "#" => {
                let n = expect_length(t, path, 1, usize::MAX, "a choice is {\"#\", d1, ..., dn}")?;
                let mut branches = Vec::with_capacity(n.saturating_sub(1));
                for i in 2..=n {
                    branches.push(self.body(&raw(t, i)?, scope, &sub(i), depth + 1)?);
                }
                Stmt::Choice(branches.into())
            }
            "if" | "while" => {
                let n = if head_text == "if" {
                    expect_length(t, path, 3, 4, "an if is {\"if\", f, d1[, d2]}")?
                } else {
                    expect_length(t, path, 3, 3, "a while is {\"while\", f, d}")?
                };
                let (cond, body_scope) =
                    self.witness_condition(&raw(t, 2)?, scope, &sub(2), depth + 1)?;
                let body = self.body(&raw(t, 3)?, &body_scope, &sub(3), depth + 1)?;
                if head_text == "if" {
                    let else_branch = if n == 4 {
                        Some(self.body(&raw(t, 4)?, scope, &sub(4), depth + 1)?)
                    } else {
                        None
                    };
                    Stmt::If {
                        cond,
                        then_branch: body,
                        else_branch,
                    }
                } else {
                    Stmt::While { cond, body }
                }
            }
            "star" => {
                expect_length(t, path, 2, 2, "a star is {\"star\", d}")?;
                Stmt::Star(self.body(&raw(t, 2)?, scope, &sub(2), depth + 1)?)
            }
            "pi" => {
                expect_length(t, path, 3, 3, "a pi is {\"pi\", {vars}, d}")?;
                let vars =
                    self.read_names(&raw(t, 2)?, &sub(2), "pi variables", false, depth + 1)?;
                self.pi(&vars, &raw(t, 3)?, scope, &sub(3), depth + 1)?
            }
            name if FORMULA_KEYWORDS.contains(&name) => {
                return Err(Error::at(
                    path,
                    format!("unknown statement '{name}' (a formula keyword)"),
                ));
            }
            name => {
                let id = self.interner.intern(&head);
                let named = self.domain.get().lookup(id);
                let kind = self.kind_of(id)?;
                if !matches!(named, Some(Named::Action(_)) | Some(Named::Proc(_))) {
                    let why = if kind == Some("fluent") {
                        "a fluent, not an action or procedure"
                    } else {
                        "not in D_act or D_proc"
                    };
                    return Err(Error::at(
                        path,
                        format!("unknown statement '{name}' ({why})"),
                    ));
                }
                let n = expect_length(
                    t,
                    path,
                    1,
                    2,
                    "an action or call is {name, {args}} or {name}",
                )?;
                let args = if n == 2 {
                    self.terms(&raw(t, 2)?, scope, &sub(2), depth + 1, false)?
                } else {
                    Vec::new()
                };
                match named {
                    Some(Named::Proc(proc)) => {
                        let n_params = self.domain.get().procs[proc as usize].n_params;
                        if args.len() != n_params {
                            return Err(Error::at(
                                path,
                                format!(
                                    "procedure '{name}' takes {n_params} argument{}, got {}",
                                    if n_params == 1 { "" } else { "s" },
                                    args.len()
                                ),
                            ));
                        }
                        Stmt::Call {
                            proc,
                            args: args.into(),
                        }
                    }
                    Some(Named::Action(action)) => Stmt::Action {
                        action,
                        args: args.into(),
                    },
                    _ => return Err(Error::Host("unreachable statement kind".into())),
                }
            }
        };
        self.in_progress.remove(&p);
        let id = self.program.push_stmt(stmt, path);
        self.stmt_memo.insert(key, id);
        Ok(id)
    }

    /// `pi`'s body: the leading test, found by descending into first elements (SPEC §15
    /// rule 19), binds the variables; the statements after it run in their bindings.
    fn pi(
        &mut self,
        vars: &[StrId],
        d: &Value,
        scope: &Scope,
        path: &str,
        depth: usize,
    ) -> Result<Stmt> {
        let (test_scope, slots) = self.with_fresh(scope, vars);
        let after_scope = test_scope.binding(vars);
        let mut levels: Vec<(Table, String, usize)> = Vec::new();
        let (mut t, mut t_path, mut t_depth) = (d.clone(), path.to_string(), depth);
        let test_table = loop {
            let Value::Table(table) = &t else {
                return Err(Error::at(
                    t_path,
                    format!(
                        "a program or statement must be a table, got {}",
                        describe(&t)
                    ),
                ));
            };
            let p = ptr(table);
            if self.in_progress.contains(&p) {
                return Err(cycle_error(&t_path));
            }
            if t_depth > MAX_NESTING {
                return Err(nest_error(&t_path));
            }
            let first = raw(table, 1)?;
            match &first {
                Value::Table(_) => {
                    levels.push((table.clone(), t_path.clone(), t_depth));
                    self.in_progress.insert(p);
                    t = first;
                    t_path = format!("{t_path}[1]");
                    t_depth += 1;
                }
                Value::String(s) if s.as_bytes().as_ref() == b"?" => break table.clone(),
                _ => {
                    let names: Vec<String> = vars.iter().map(|v| self.name_text(*v)).collect();
                    return Err(Error::at(
                        t_path,
                        format!(
                            "pi's body must start with a test that binds {}",
                            names.join(", ")
                        ),
                    ));
                }
            }
        };
        expect_length(&test_table, &t_path, 2, 2, "a test is {\"?\", formula}")?;
        let p = ptr(&test_table);
        self.in_progress.insert(p);
        let (test, bound) = self.condition_binding(
            &raw(&test_table, 2)?,
            &test_scope,
            &format!("{t_path}[2]"),
            t_depth + 1,
        )?;
        self.in_progress.remove(&p);
        for name in vars {
            if !bound.contains(name) {
                return Err(Error::at(
                    t_path,
                    format!(
                        "pi variable '{}' is not bound by the leading test",
                        self.name_text(*name)
                    ),
                ));
            }
        }
        let mut rest = Vec::new();
        for (table, level_path, level_depth) in levels.iter().rev() {
            let n = check_list(table, level_path)?;
            for i in 2..=n {
                let item_path = format!("{level_path}[{i}]");
                let item = raw(table, i)?;
                if !matches!(item, Value::Table(_)) {
                    return Err(Error::at(
                        item_path,
                        format!("a statement must be a table, got {}", describe(&item)),
                    ));
                }
                rest.push(self.body(&item, &after_scope, &item_path, level_depth + 1)?);
            }
            self.in_progress.remove(&ptr(table));
        }
        let rest = self.program.push_stmt(Stmt::Seq(rest.into()), path);
        Ok(Stmt::Pi {
            vars: slots.into(),
            test,
            rest,
        })
    }

    /// A list of distinct strings: parameters (may be empty) or quantified variables.
    pub(super) fn read_names(
        &mut self,
        t: &Value,
        path: &str,
        what: &str,
        allow_empty: bool,
        depth: usize,
    ) -> Result<Vec<StrId>> {
        let Value::Table(table) = t else {
            return Err(Error::at(
                path,
                format!("{what} must be a list of names, got {}", describe(t)),
            ));
        };
        if depth > MAX_NESTING {
            return Err(nest_error(path));
        }
        let n = check_list(table, path)?;
        if n == 0 && !allow_empty {
            return Err(Error::at(path, format!("{what} must not be empty")));
        }
        if n > MAX_ARGS {
            return Err(Error::at(path, format!("more than {MAX_ARGS} {what}")));
        }
        let mut names = Vec::with_capacity(n);
        for i in 1..=n {
            let v = raw(table, i)?;
            let Value::String(s) = &v else {
                return Err(Error::at(
                    format!("{path}[{i}]"),
                    format!("{what} must be strings, got {}", describe(&v)),
                ));
            };
            let id = self.interner.intern(&s.as_bytes());
            if names.contains(&id) {
                return Err(Error::at(
                    format!("{path}[{i}]"),
                    format!("'{}' occurs twice in {what}", self.name_text(id)),
                ));
            }
            names.push(id);
        }
        Ok(names)
    }

    pub(super) fn term(
        &mut self,
        v: &Value,
        scope: &Scope,
        path: &str,
        binding: bool,
    ) -> Result<Operand> {
        if let Value::String(s) = v {
            if let Some(id) = self.interner.lookup(&s.as_bytes()) {
                if let Some((slot, bound)) = scope.get(id) {
                    if !bound && !binding {
                        return Err(Error::at(
                            path,
                            format!("unbound variable '{}'", self.name_text(id)),
                        ));
                    }
                    return Ok(Operand::Var(slot));
                }
            }
        }
        match to_term(v, self.interner) {
            Some(term) => Ok(Operand::Const(term)),
            None => Err(Error::at(path, format!("not a term ({})", describe(v)))),
        }
    }

    /// An argument list `{t1, ..., tn}`.
    pub(super) fn terms(
        &mut self,
        t: &Value,
        scope: &Scope,
        path: &str,
        depth: usize,
        binding: bool,
    ) -> Result<Vec<Operand>> {
        let Value::Table(table) = t else {
            return Err(Error::at(
                path,
                format!("arguments must be a list, got {}", describe(t)),
            ));
        };
        if self.in_progress.contains(&ptr(table)) {
            return Err(cycle_error(path));
        }
        if depth > MAX_NESTING {
            return Err(nest_error(path));
        }
        let n = check_list(table, path)?;
        if n > MAX_ARGS {
            return Err(Error::at(path, format!("more than {MAX_ARGS} arguments")));
        }
        let mut terms = Vec::with_capacity(n);
        for i in 1..=n {
            terms.push(self.term(&raw(table, i)?, scope, &format!("{path}[{i}]"), binding)?);
        }
        Ok(terms)
    }
}
