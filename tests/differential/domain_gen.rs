//! Random golog domains and programs, written as Lua source in the paper's format.
//!
//! In: a sequence of choices (numbers that proptest draws and shrinks). Out: the text of a
//! runnable domain file that declares `D_fluents`, `D_act`, `D_proc` and their tables, and
//! sets `CASE_PROGRAM`, `CASE_S`, `CASE_OPTS`, `CASE_FORMULAS`, `CASE_ATOMS`,
//! `CASE_SITUATIONS` and `CASE_PROGRAM2` for the differential harness. Invariant: the same choices give the same
//! text, and smaller choices give simpler text (a choice past the end of the sequence is 0,
//! the simplest option), so proptest's shrinking of the sequence shrinks the case.
//!
//! Programs are mostly statically valid (variables are used only where the binding rule of
//! SPEC §15 rule 13 allows), so that most cases reach the search; some are not, on purpose,
//! and then both backends must raise an error.

use std::fmt::Write;

/// Draws choices from the sequence proptest generated.
pub struct Chooser<'a> {
    choices: &'a [u16],
    position: usize,
}

impl<'a> Chooser<'a> {
    pub fn new(choices: &'a [u16]) -> Self {
        Chooser {
            choices,
            position: 0,
        }
    }

    /// A number below `n` (0 when the sequence is exhausted).
    fn below(&mut self, n: usize) -> usize {
        if n <= 1 {
            return 0;
        }
        let value = self.choices.get(self.position).copied().unwrap_or(0);
        self.position += 1;
        value as usize % n
    }

    /// True with about `percent` per cent; false when the sequence is exhausted.
    fn chance(&mut self, percent: usize) -> bool {
        self.below(100) >= 100 - percent
    }

    fn pick<'b, T>(&mut self, items: &'b [T]) -> &'b T {
        &items[self.below(items.len())]
    }
}

/// Constants: strings and numbers, `2` and `2.0` equal but of different subtypes, and `"x"`,
/// a string that is also a variable name where one is in scope.
const CONSTANTS: [&str; 6] = ["\"a\"", "\"b\"", "1", "2", "2.0", "\"x\""];
/// Names quantifiers and pi use; `v1` also names a procedure parameter (shadowing).
const QUANTIFIED: [&str; 3] = ["x", "y", "v1"];

struct Fluent {
    name: String,
    arity: usize,
}

struct Action {
    name: String,
    arity: usize,
}

struct Proc {
    name: String,
    params: Vec<String>,
}

/// Writes one domain and its checks.
struct Generator<'c, 'a> {
    chooser: &'c mut Chooser<'a>,
    fluents: Vec<Fluent>,
    actions: Vec<Action>,
    procs: Vec<Proc>,
}

pub fn generate(chooser: &mut Chooser<'_>) -> String {
    let n_fluents = 1 + chooser.below(4);
    let fluents = (0..n_fluents)
        .map(|i| Fluent {
            name: format!("f{}", i + 1),
            // The first fluent has arity >= 1 so that pi and some can always bind.
            arity: if i == 0 {
                1 + chooser.below(2)
            } else {
                chooser.below(3)
            },
        })
        .collect();
    let n_actions = 1 + chooser.below(4);
    let actions = (0..n_actions)
        .map(|i| Action {
            name: format!("a{}", i + 1),
            arity: chooser.below(3),
        })
        .collect();
    let n_procs = chooser.below(3);
    let procs = (0..n_procs)
        .map(|i| Proc {
            name: format!("p{}", i + 1),
            params: (0..chooser.below(3))
                .map(|j| format!("v{}", j + 1))
                .collect(),
        })
        .collect();
    let mut generator = Generator {
        chooser,
        fluents,
        actions,
        procs,
    };
    generator.domain_file()
}

fn quote_list(names: &[String]) -> String {
    names
        .iter()
        .map(|n| format!("\"{n}\""))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Generator<'_, '_> {
    fn domain_file(&mut self) -> String {
        let mut out = String::new();
        out.push_str(
            "-- A generated domain (tests/differential.rs); runnable with require \"golog\".\n",
        );
        let names = |v: Vec<String>| quote_list(&v);
        let _ = writeln!(
            out,
            "D_fluents = Set{{{}}}",
            names(self.fluents.iter().map(|f| f.name.clone()).collect())
        );
        let _ = writeln!(
            out,
            "D_act = Set{{{}}}",
            names(self.actions.iter().map(|a| a.name.clone()).collect())
        );
        let _ = writeln!(
            out,
            "D_proc = Set{{{}}}",
            names(self.procs.iter().map(|p| p.name.clone()).collect())
        );
        for f in 0..self.fluents.len() {
            self.fluent_declaration(f, &mut out);
        }
        for a in 0..self.actions.len() {
            self.action_declaration(a, &mut out);
        }
        for p in 0..self.procs.len() {
            let params = self.procs[p].params.clone();
            let body = self.program(3, &params);
            let _ = writeln!(
                out,
                "{} = {{name = \"{}\", {{{}}}, {}}}",
                self.procs[p].name,
                self.procs[p].name,
                quote_list(&params),
                body
            );
        }
        let program = self.program(3, &[]);
        let _ = writeln!(out, "CASE_PROGRAM = {program}");
        let s = self.situation();
        let _ = writeln!(out, "CASE_S = {s}");
        let max_steps = 40 + self.chooser.below(120);
        let max_depth = 2 + self.chooser.below(6);
        let _ = writeln!(
            out,
            "CASE_OPTS = {{max_steps = {max_steps}, max_depth = {max_depth}}}"
        );
        let formulas: Vec<String> = (0..3).map(|_| self.condition(2, &[])).collect();
        let _ = writeln!(out, "CASE_FORMULAS = {{{}}}", formulas.join(", "));
        let atoms: Vec<String> = (0..2).map(|_| self.query_atom()).collect();
        let _ = writeln!(out, "CASE_ATOMS = {{{}}}", atoms.join(", "));
        let situations: Vec<String> = (0..2).map(|_| self.situation()).collect();
        let _ = writeln!(out, "CASE_SITUATIONS = {{{}}}", situations.join(", "));
        // Drawn last, so that the choices before it give the cases they gave before it was
        // added: a second program, which the harness runs after the first in the same state.
        let second = self.program(3, &[]);
        let _ = writeln!(out, "CASE_PROGRAM2 = {second}");
        out
    }

    fn constant(&mut self) -> String {
        self.chooser.pick(&CONSTANTS).to_string()
    }

    fn tuple_of_constants(&mut self, arity: usize) -> String {
        let terms: Vec<String> = (0..arity).map(|_| self.constant()).collect();
        format!("{{{}}}", terms.join(", "))
    }

    // {============================== declarations

    fn fluent_declaration(&mut self, f: usize, out: &mut String) {
        let (name, arity) = (self.fluents[f].name.clone(), self.fluents[f].arity);
        let as_function = self.chooser.chance(30);
        let initially = if arity == 0 {
            // `nil` is a value only as a function's result: a nil field is missing.
            let n = if as_function { 3 } else { 2 };
            ["false", "true", "nil"][self.chooser.below(n)].to_string()
        } else if self.chooser.chance(15) {
            // A long value, 16 to 24 tuples whose first terms are 1..n: the native backend
            // reads an effect's prev of 16 tuples or more with a Lua loop on LuaJIT
            // (lua_host.rs, FAST_READ), and the effects here change such a prev in place.
            let n = 16 + self.chooser.below(9);
            let mut tuples = Vec::with_capacity(n);
            for k in 1..=n {
                let mut terms = vec![k.to_string()];
                terms.extend((1..arity).map(|_| self.constant()));
                tuples.push(format!("{{{}}}", terms.join(", ")));
            }
            format!("{{{}}}", tuples.join(", "))
        } else {
            let n = self.chooser.below(4);
            let tuples: Vec<String> = (0..n).map(|_| self.tuple_of_constants(arity)).collect();
            format!("{{{}}}", tuples.join(", "))
        };
        if as_function {
            let _ = writeln!(out, "{name} = {{name = \"{name}\", arity = {arity}}}");
            let _ = writeln!(out, "function {name}.initially() return {initially} end");
        } else {
            let _ = writeln!(
                out,
                "{name} = {{name = \"{name}\", arity = {arity}, initially = {initially}}}"
            );
        }
        for a in 0..self.actions.len() {
            if !self.chooser.chance(45) {
                continue;
            }
            let action_arity = self.actions[a].arity;
            let params: Vec<String> = (1..=action_arity).map(|i| format!("p{i}")).collect();
            let mut head = params.clone();
            head.push("prev".into());
            head.push("s".into());
            let body = self.effect_body(arity, action_arity, f > 0);
            let _ = writeln!(
                out,
                "function {name}.{}({}) {body} end",
                self.actions[a].name,
                head.join(", ")
            );
        }
    }

    /// A term of Lua code inside an axiom: an action parameter or a constant.
    fn axiom_term(&mut self, action_arity: usize) -> String {
        if action_arity > 0 && self.chooser.chance(60) {
            format!("p{}", 1 + self.chooser.below(action_arity))
        } else {
            self.constant()
        }
    }

    fn axiom_tuple(&mut self, arity: usize, action_arity: usize) -> String {
        let terms: Vec<String> = (0..arity).map(|_| self.axiom_term(action_arity)).collect();
        format!("{{{}}}", terms.join(", "))
    }

    /// A has_fval query on the axiom's situation `s`; free arguments are nil. `among` is how
    /// many fluents (the first ones) it may ask about.
    fn axiom_query(&mut self, action_arity: usize, among: usize) -> String {
        let f = self.chooser.below(among);
        let arity = self.fluents[f].arity;
        let args: Vec<String> = (0..arity)
            .map(|_| {
                if self.chooser.chance(30) {
                    "nil".to_string()
                } else {
                    self.axiom_term(action_arity)
                }
            })
            .collect();
        format!(
            "has_fval({{\"{}\", {{{}}}}}, s)",
            self.fluents[f].name,
            args.join(", ")
        )
    }

    /// The effect of an action on a fluent. Only the effects of the other fluents read a
    /// fluent's value in `s`, and only the first fluent's: regression (the reference) then
    /// costs O(n^2) axiom calls for n actions, where effects that read their own fluent, or
    /// each other's, cost O(2^n) and would make the reference the bottleneck.
    fn effect_body(&mut self, arity: usize, action_arity: usize, may_read: bool) -> String {
        if arity == 0 {
            return match self.chooser.below(5) {
                0 => "return true".into(),
                1 => "return false".into(),
                2 => "return not prev".into(),
                3 if may_read => format!(
                    "if {} then return true end return prev",
                    self.axiom_query(action_arity, 1)
                ),
                3 => "return prev".into(),
                _ => "return nil".into(),
            };
        }
        let simple = |g: &mut Self| -> String {
            match g.chooser.below(5) {
                0 => format!(
                    "prev[#prev + 1] = {}; return prev",
                    g.axiom_tuple(arity, action_arity)
                ),
                1 => format!(
                    "return Retract({}, prev)",
                    g.axiom_tuple(arity, action_arity)
                ),
                2 => {
                    let n = g.chooser.below(3);
                    let tuples: Vec<String> =
                        (0..n).map(|_| g.axiom_tuple(arity, action_arity)).collect();
                    format!("return {{{}}}", tuples.join(", "))
                }
                // A tuple of prev changed in place (rule 14: read again as it now is).
                3 => format!(
                    "if prev[2] then prev[2][1] = {} end return prev",
                    g.axiom_term(action_arity)
                ),
                _ => "return nil".into(),
            }
        };
        match self.chooser.below(10) {
            0..=6 => simple(self),
            7 | 8 if may_read => {
                let query = self.axiom_query(action_arity, 1);
                let then = simple(self);
                format!("if {query} then {then} end return prev")
            }
            7 | 8 => simple(self),
            // A value of the wrong shape: an error when it is met (SPEC §15 rule 21).
            _ => format!("return {{{}}}", self.axiom_tuple(arity + 1, action_arity)),
        }
    }

    fn action_declaration(&mut self, a: usize, out: &mut String) {
        let (name, arity) = (self.actions[a].name.clone(), self.actions[a].arity);
        let mut head: Vec<String> = (1..=arity).map(|i| format!("p{i}")).collect();
        head.push("s".into());
        let condition = self.poss_condition(arity, 2);
        let _ = writeln!(out, "{name} = {{name = \"{name}\"}}");
        let _ = writeln!(
            out,
            "function {name}.Poss({}) return {condition} end",
            head.join(", ")
        );
    }

    fn poss_condition(&mut self, arity: usize, depth: usize) -> String {
        let choice = self.chooser.below(if depth == 0 { 5 } else { 8 });
        match choice {
            0 => "true".into(),
            1 => self.axiom_query(arity, self.fluents.len()),
            2 => format!("#s < {}", 2 + self.chooser.below(6)),
            3 => format!("not {}", self.axiom_query(arity, self.fluents.len())),
            4 => {
                let term = self.axiom_term(arity);
                let constant = self.constant();
                let op = if self.chooser.chance(50) { "==" } else { "~=" };
                format!("{term} {op} {constant}")
            }
            5 => {
                let formula = self.condition(1, &[]);
                format!("holds({formula}, s)")
            }
            6 => format!(
                "({} and {})",
                self.poss_condition(arity, depth - 1),
                self.poss_condition(arity, depth - 1)
            ),
            _ => format!(
                "({} or {})",
                self.poss_condition(arity, depth - 1),
                self.poss_condition(arity, depth - 1)
            ),
        }
    }

    // }============================== declarations

    // {============================== programs

    /// A term in a program: a variable in scope or a constant.
    fn term(&mut self, scope: &[String]) -> String {
        if !scope.is_empty() && self.chooser.chance(60) {
            format!("\"{}\"", self.chooser.pick(scope))
        } else {
            self.constant()
        }
    }

    fn terms(&mut self, n: usize, scope: &[String]) -> String {
        let terms: Vec<String> = (0..n).map(|_| self.term(scope)).collect();
        format!("{{{}}}", terms.join(", "))
    }

    fn program(&mut self, depth: usize, scope: &[String]) -> String {
        format!("{{{}}}", self.statements(depth, scope).join(", "))
    }

    fn statements(&mut self, depth: usize, scope: &[String]) -> Vec<String> {
        let n = self.chooser.below(4);
        (0..n).map(|_| self.statement(depth, scope)).collect()
    }

    /// A statement, or now and then a program where a statement is expected (SPEC §8).
    fn body(&mut self, depth: usize, scope: &[String]) -> String {
        if self.chooser.chance(25) {
            self.program(depth, scope)
        } else {
            self.statement(depth, scope)
        }
    }

    fn statement(&mut self, depth: usize, scope: &[String]) -> String {
        let kinds = if depth == 0 { 3 } else { 11 };
        match self.chooser.below(kinds) {
            0 | 1 => self.action_statement(scope),
            2 => format!("{{\"?\", {}}}", self.condition(1, scope)),
            3 => {
                if self.procs.is_empty() {
                    self.action_statement(scope)
                } else {
                    let p = self.chooser.below(self.procs.len());
                    let args = self.terms(self.procs[p].params.len(), scope);
                    format!("{{\"{}\", {args}}}", self.procs[p].name)
                }
            }
            4 | 5 => {
                let n = self.chooser.below(4);
                let branches: Vec<String> = (0..n).map(|_| self.body(depth - 1, scope)).collect();
                let mut text = String::from("{\"#\"");
                for branch in branches {
                    text.push_str(", ");
                    text.push_str(&branch);
                }
                text.push('}');
                text
            }
            6 => {
                let (condition, body_scope) = self.witness_condition(scope);
                let then = self.body(depth - 1, &body_scope);
                if self.chooser.chance(50) {
                    let otherwise = self.body(depth - 1, scope);
                    format!("{{\"if\", {condition}, {then}, {otherwise}}}")
                } else {
                    format!("{{\"if\", {condition}, {then}}}")
                }
            }
            7 => {
                let (condition, body_scope) = self.witness_condition(scope);
                let body = self.body(depth - 1, &body_scope);
                format!("{{\"while\", {condition}, {body}}}")
            }
            8 => format!("{{\"star\", {}}}", self.body(depth - 1, scope)),
            _ => self.pi_statement(depth, scope),
        }
    }

    fn action_statement(&mut self, scope: &[String]) -> String {
        let a = self.chooser.below(self.actions.len());
        let arity = self.actions[a].arity;
        if arity == 0 && self.chooser.chance(50) {
            return format!("{{\"{}\"}}", self.actions[a].name);
        }
        let args = self.terms(arity, scope);
        format!("{{\"{}\", {args}}}", self.actions[a].name)
    }

    fn pi_statement(&mut self, depth: usize, scope: &[String]) -> String {
        let var = self.chooser.pick(&QUANTIFIED).to_string();
        let binder = self.binding_formula(1, scope, &var);
        let mut inner_scope = scope.to_vec();
        if !inner_scope.contains(&var) {
            inner_scope.push(var.clone());
        }
        let rest_items = self.statements(depth - 1, &inner_scope).join(", ");
        // The leading test, sometimes nested one program deeper (SPEC §15 rule 19).
        let separator = if rest_items.is_empty() { "" } else { ", " };
        if self.chooser.chance(30) {
            format!("{{\"pi\", {{\"{var}\"}}, {{{{{{\"?\", {binder}}}}}{separator}{rest_items}}}}}")
        } else {
            format!("{{\"pi\", {{\"{var}\"}}, {{{{\"?\", {binder}}}{separator}{rest_items}}}}}")
        }
    }

    /// An if/while condition: a `some` formula (its witness binds in the body) or a check.
    fn witness_condition(&mut self, scope: &[String]) -> (String, Vec<String>) {
        if self.chooser.chance(40) {
            let var = self.chooser.pick(&QUANTIFIED).to_string();
            let binder = self.binding_formula(1, scope, &var);
            let mut body_scope = scope.to_vec();
            if !body_scope.contains(&var) {
                body_scope.push(var.clone());
            }
            (format!("{{\"some\", {{\"{var}\"}}, {binder}}}"), body_scope)
        } else {
            (self.condition(1, scope), scope.to_vec())
        }
    }

    // }============================== programs

    // {============================== formulas

    /// What `?` accepts: a formula, or now and then a list of formulas.
    fn condition(&mut self, depth: usize, scope: &[String]) -> String {
        if self.chooser.chance(20) {
            let n = self.chooser.below(3);
            let parts: Vec<String> = (0..n).map(|_| self.check(depth, scope)).collect();
            format!("{{{}}}", parts.join(", "))
        } else {
            self.check(depth, scope)
        }
    }

    /// An atom whose arguments are bound variables or constants.
    fn ground_atom(&mut self, scope: &[String]) -> String {
        let f = self.chooser.below(self.fluents.len());
        let arity = self.fluents[f].arity;
        if arity == 0 && self.chooser.chance(50) {
            return format!("{{\"{}\"}}", self.fluents[f].name);
        }
        let args = self.terms(arity, scope);
        format!("{{\"{}\", {args}}}", self.fluents[f].name)
    }

    /// A formula with no unbound variable (a check).
    fn check(&mut self, depth: usize, scope: &[String]) -> String {
        let kinds = if depth == 0 { 4 } else { 12 };
        match self.chooser.below(kinds) {
            0 => ["true", "false"][self.chooser.below(2)].into(),
            1 | 2 => self.ground_atom(scope),
            3 => {
                let op = *self.chooser.pick(&["=", "~=", "<", "<=", ">", ">="]);
                // Order comparisons mostly between numbers (a number against a string is a
                // dynamic error, which both backends must raise alike, now and then).
                let numeric = op != "=" && op != "~=" && self.chooser.chance(75);
                let (a, b) = if numeric {
                    let numbers = ["1", "2", "2.0"];
                    (
                        self.chooser.pick(&numbers).to_string(),
                        self.chooser.pick(&numbers).to_string(),
                    )
                } else {
                    (self.term(scope), self.term(scope))
                };
                format!("{{\"{op}\", {a}, {b}}}")
            }
            4 | 5 => {
                let op = if self.chooser.chance(50) { "and" } else { "or" };
                let n = self.chooser.below(4);
                let parts: Vec<String> = (0..n).map(|_| self.check(depth - 1, scope)).collect();
                let mut text = format!("{{\"{op}\"");
                for part in parts {
                    text.push_str(", ");
                    text.push_str(&part);
                }
                text.push('}');
                text
            }
            6 => format!("{{\"not\", {}}}", self.check(depth - 1, scope)),
            7 => format!(
                "{{\"implies\", {}, {}}}",
                self.check(depth - 1, scope),
                self.check(depth - 1, scope)
            ),
            8 | 9 => {
                let var = self.chooser.pick(&QUANTIFIED).to_string();
                let binder = self.binding_formula(depth - 1, scope, &var);
                format!("{{\"some\", {{\"{var}\"}}, {binder}}}")
            }
            10 => {
                let var = self.chooser.pick(&QUANTIFIED).to_string();
                let binder = self.binding_formula(depth - 1, scope, &var);
                let mut inner = scope.to_vec();
                inner.push(var.clone());
                let consequence = self.check(depth - 1, &inner);
                format!("{{\"all\", {{\"{var}\"}}, {{\"implies\", {binder}, {consequence}}}}}")
            }
            _ => {
                // Now and then, on purpose, a variable used where it is unbound: both
                // backends must raise the static error.
                if self.chooser.chance(10) {
                    let var = self.chooser.pick(&QUANTIFIED).to_string();
                    format!("{{\"some\", {{\"{var}\"}}, {{\"not\", {{\"=\", \"{var}\", 1}}}}}}")
                } else {
                    self.ground_atom(scope)
                }
            }
        }
    }

    /// A formula that binds `var` (unbound on entry), as pi's test and some/all need.
    fn binding_formula(&mut self, depth: usize, scope: &[String], var: &str) -> String {
        let mut inner = scope.to_vec();
        inner.push(var.to_string());
        let kinds = if depth == 0 { 2 } else { 4 };
        match self.chooser.below(kinds) {
            0 | 1 => self.binding_atom(scope, var),
            2 => {
                let atom = self.binding_atom(scope, var);
                let rest = self.check(depth - 1, &inner);
                format!("{{\"and\", {atom}, {rest}}}")
            }
            _ => {
                let a = self.binding_atom(scope, var);
                let b = self.binding_atom(scope, var);
                format!("{{\"or\", {a}, {b}}}")
            }
        }
    }

    /// An atom of a fluent with arity >= 1 with `var` among its arguments.
    fn binding_atom(&mut self, scope: &[String], var: &str) -> String {
        let candidates: Vec<usize> = (0..self.fluents.len())
            .filter(|&f| self.fluents[f].arity > 0)
            .collect();
        let f = *self.chooser.pick(&candidates);
        let arity = self.fluents[f].arity;
        let position = self.chooser.below(arity);
        let args: Vec<String> = (0..arity)
            .map(|i| {
                if i == position || self.chooser.chance(15) {
                    format!("\"{var}\"")
                } else {
                    let outer: Vec<String> = scope.iter().filter(|v| *v != var).cloned().collect();
                    self.term(&outer)
                }
            })
            .collect();
        format!("{{\"{}\", {{{}}}}}", self.fluents[f].name, args.join(", "))
    }

    // }============================== formulas

    /// A situation table: a few actions with constant arguments.
    fn situation(&mut self) -> String {
        let n = self.chooser.below(4);
        let actions: Vec<String> = (0..n)
            .map(|_| {
                let a = self.chooser.below(self.actions.len());
                let args = self.tuple_of_constants(self.actions[a].arity);
                format!("{{\"{}\", {args}}}", self.actions[a].name)
            })
            .collect();
        format!("{{{}}}", actions.join(", "))
    }

    /// A has_fval atom: some arguments free (nil), the rest constants.
    fn query_atom(&mut self) -> String {
        let f = self.chooser.below(self.fluents.len());
        let arity = self.fluents[f].arity;
        let args: Vec<String> = (0..arity)
            .map(|_| {
                if self.chooser.chance(50) {
                    "nil".to_string()
                } else {
                    self.constant()
                }
            })
            .collect();
        format!("{{\"{}\", {{{}}}}}", self.fluents[f].name, args.join(", "))
    }
}
