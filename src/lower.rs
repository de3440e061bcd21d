//! Lowering: Lua tables into the arena program and the domain, with every static check of
//! SPEC §11 and §15 and path-tagged `golog: ...` errors.
//!
//! In: the program table, `s`, `opts`, and the declarations named by `D_fluents`, `D_act`,
//! `D_proc` in `env` (`env` and `opts` read with ordinary indexing, everything else raw).
//! Out: a [`Program`], a [`Domain`], the start situation, and the axiom functions stored in
//! one Lua table (so the number of live handles stays small). Invariant: this module is the
//! only reader of table shapes; it reads each distinct (table, role, depth, scope) once
//! (memoized, so shared tables lower in linear time), it never recurses deeper than the
//! nesting limit of 200, and its checks run in the order of the reference (COMPATIBILITY.md
//! item 11), so both backends report the same first error.

use std::rc::Rc;

use ahash::{AHashMap, AHashSet};
use mlua::{Lua, Table, Value};

use crate::ast::{CmpOp, Cond, Formula, FormulaId, Operand, Program, Slot, Stmt, StmtId};
use crate::domain::{Action, AxiomId, Domain, Fluent, Initially, Named, Proc};
use crate::error::{Error, Result};
use crate::lua_host::host_error as host;
use crate::read_log::{self, Key, Read};
use crate::term::{Interner, StrId, Term};

pub const MAX_NESTING: usize = 200;
pub const MAX_ARGS: usize = 200;
pub const DEFAULT_MAX_DEPTH: u64 = 1000;

const STATEMENT_KEYWORDS: [&str; 6] = ["?", "#", "if", "while", "star", "pi"];
const FORMULA_KEYWORDS: [&str; 12] = [
    "and", "or", "not", "implies", "some", "all", "=", "~=", "<", "<=", ">", ">=",
];
const RESERVED_FIELDS: [&str; 3] = ["name", "arity", "initially"];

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

/// Lua's `tostring` of a key or number, for messages.
fn show_value(v: &Value) -> String {
    match v {
        Value::Integer(i) => i.to_string(),
        Value::Number(f) => crate::term::show_float(*f),
        Value::Boolean(b) => b.to_string(),
        Value::String(s) => s.to_string_lossy(),
        other => describe(other).to_string(),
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

fn is_keyword(name: &str) -> bool {
    STATEMENT_KEYWORDS.contains(&name) || FORMULA_KEYWORDS.contains(&name)
}

fn integer_value(v: &Value) -> Option<i64> {
    match v {
        Value::Integer(i) => Some(*i),
        Value::Number(f) if f.is_finite() && f.fract() == 0.0 => Some(*f as i64),
        _ => None,
    }
}

fn show_number_or_type(v: &Value) -> String {
    match v {
        Value::Integer(_) | Value::Number(_) if describe(v) == "number" => show_value(v),
        other => describe(other).to_string(),
    }
}

fn nest_error(path: &str) -> Error {
    Error::at(path, format!("tables nest more than {MAX_NESTING} deep"))
}

fn cycle_error(path: &str) -> Error {
    Error::at(path, "cycle: a table contains itself")
}

// Every table read below goes through these functions, which note it in the read log while
// `Do` or `solutions` lowers (`read_log.rs`: how a later call reuses the lowering).

fn raw(t: &Table, i: usize) -> Result<Value> {
    let value: Value = t.raw_get(i).map_err(host)?;
    read_log::note(|| Read::Get(t.clone(), Key::Int(i), value.clone()));
    Ok(value)
}

fn raw_field(t: &Table, key: &str) -> Result<Value> {
    let value: Value = t.raw_get(key).map_err(host)?;
    read_log::note(|| Read::Get(t.clone(), Key::Str(key.as_bytes().to_vec()), value.clone()));
    Ok(value)
}

fn raw_bytes_field(lua: &Lua, t: &Table, key: &[u8]) -> Result<Value> {
    let value: Value = t
        .raw_get(lua.create_string(key).map_err(host)?)
        .map_err(host)?;
    read_log::note(|| Read::Get(t.clone(), Key::Str(key.to_vec()), value.clone()));
    Ok(value)
}

fn raw_len(t: &Table) -> usize {
    let n = t.raw_len();
    read_log::note(|| Read::Len(t.clone(), n));
    n
}

/// Every key and value of a table, in `next` order.
fn raw_pairs(t: &Table) -> Result<Vec<(Value, Value)>> {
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

/// `env[name]`, with ordinary indexing (SPEC §15 rule 1).
fn env_get(env: &Table, name: &str) -> Result<Value> {
    let value: Value = env.get(name).map_err(host)?;
    read_log::note(|| Read::Env(name.to_string(), value.clone()));
    Ok(value)
}

/// The raw length of a list, after checking that none of its elements is nil.
fn check_list(t: &Table, path: &str) -> Result<usize> {
    let n = raw_len(t);
    for i in 1..=n {
        if raw(t, i)?.is_nil() {
            return Err(Error::at(format!("{path}[{i}]"), "nil in a list"));
        }
    }
    Ok(n)
}

fn expect_length(t: &Table, path: &str, low: usize, high: usize, shape: &str) -> Result<usize> {
    let n = check_list(t, path)?;
    if n < low || n > high {
        return Err(Error::at(path, format!("{shape}, got {n} elements")));
    }
    Ok(n)
}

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

/// `has_fval`'s atom against a domain already read (a running search's): the fluent and
/// the arguments, `None` where free (SPEC §10, §15 rule 24).
pub fn atom_query_in(
    atom: &Table,
    domain: &Domain,
    interner: &mut Interner,
) -> Result<(u32, Vec<Option<Term>>)> {
    let (len, name) = atom_name(atom, interner)?;
    let Some(Named::Fluent(fluent)) = domain.lookup(name) else {
        return Err(unknown_fluent(&interner.text(name)));
    };
    let k = domain.fluents[fluent as usize].arity;
    let args = atom_args(atom, len, k, name, interner)?;
    Ok((fluent, args))
}

fn unknown_fluent(name: &str) -> Error {
    Error::at(
        "atom[1]",
        format!("unknown fluent '{name}' (not in D_fluents)"),
    )
}

/// An atom's length (1 or 2) and fluent name.
fn atom_name(atom: &Table, interner: &mut Interner) -> Result<(usize, StrId)> {
    let len = expect_length(atom, "atom", 1, 2, "an atom is {F, {args}}")?;
    match raw(atom, 1)? {
        Value::String(s) => Ok((len, interner.intern(&s.as_bytes()))),
        other => Err(Error::at(
            "atom[1]",
            format!("a fluent name must be a string, got {}", describe(&other)),
        )),
    }
}

/// An atom's `k` arguments, `None` where nil (free); a non-nil element beyond `k` is an error.
fn atom_args(
    atom: &Table,
    len: usize,
    k: usize,
    name: StrId,
    interner: &mut Interner,
) -> Result<Vec<Option<Term>>> {
    let args_value = if len == 2 { raw(atom, 2)? } else { Value::Nil };
    let mut args = vec![None; k];
    match args_value {
        Value::Nil => {}
        Value::Table(t) => {
            for pair in t.pairs::<Value, Value>() {
                let (key, value) = pair.map_err(host)?;
                if let Some(i) = integer_value(&key) {
                    if i >= 1 && i as usize > k && !value.is_nil() {
                        return Err(Error::at(
                            format!("atom[2][{}]", show_value(&key)),
                            format!("fluent '{}' has arity {k}", interner.text(name)),
                        ));
                    }
                }
            }
            for (i, slot) in args.iter_mut().enumerate() {
                let v = raw(&t, i + 1)?;
                if v.is_nil() {
                    continue;
                }
                match to_term(&v, interner) {
                    Some(term) => *slot = Some(term),
                    None => {
                        return Err(Error::at(
                            format!("atom[2][{}]", i + 1),
                            format!("not a term ({})", describe(&v)),
                        ))
                    }
                }
            }
        }
        other => {
            return Err(Error::at(
                "atom[2]",
                format!("arguments must be a list, got {}", describe(&other)),
            ))
        }
    }
    Ok(args)
}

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

/// A visible variable: its name, its slot, whether it is bound yet.
type Var = (StrId, Slot, bool);

/// The variables visible at a point of a frame, sorted by name.
#[derive(Clone, PartialEq, Eq, Hash, Default)]
struct Scope {
    vars: Vec<Var>,
}

/// Runs one level of the lowering recursion with enough stack for it. The recursion is
/// bounded by the nesting limit (200 levels), but an unoptimized build spends over 10 KiB a
/// level, more than a 2 MiB thread (a test thread, or a robot's worker) holds; `stacker`
/// moves the rest of the recursion to a heap-allocated segment when less than 128 KiB is
/// left, so no build overflows its stack before the limit's error. The API's entry points
/// use it too (`api::entry`).
pub(crate) fn with_stack<R>(f: impl FnOnce() -> R) -> R {
    stacker::maybe_grow(128 * 1024, 4 * 1024 * 1024, f)
}

impl Scope {
    fn get(&self, name: StrId) -> Option<(Slot, bool)> {
        self.vars
            .binary_search_by_key(&name, |v| v.0)
            .ok()
            .map(|i| (self.vars[i].1, self.vars[i].2))
    }

    fn set(&mut self, name: StrId, slot: Slot, bound: bool) {
        match self.vars.binary_search_by_key(&name, |v| v.0) {
            Ok(i) => self.vars[i] = (name, slot, bound),
            Err(i) => self.vars.insert(i, (name, slot, bound)),
        }
    }

    /// The same scope with these variables (already visible) bound.
    fn binding(&self, names: &[StrId]) -> Scope {
        let mut scope = self.clone();
        for name in names {
            if let Some((slot, _)) = scope.get(*name) {
                scope.set(*name, slot, true);
            }
        }
        scope
    }
}

#[derive(Clone, Copy, PartialEq, Eq, Hash)]
enum Role {
    Body,
    Cond,
    Formula,
}

/// The result of lowering a formula: its node and the variables it newly binds (sorted).
type Lowered = (FormulaId, Rc<[StrId]>);

/// Where the declarations come from.
enum Source {
    /// Every set was read up front (`Do`, `solutions`).
    Full,
    /// Declarations are read when named (`holds`, `has_fval`: SPEC §15 rule 24).
    Lazy,
    /// The domain of a running search, not to be changed.
    Fixed,
}

/// The state of one lowering.
pub struct Lowerer<'a> {
    lua: &'a Lua,
    env: Option<Table>,
    axioms: Option<Table>,
    n_axioms: u32,
    pub interner: &'a mut Interner,
    pub program: Program,
    domain: DomainRef<'a>,
    source: Source,
    /// Names of `D_*` sets and the kind each name has (Full mode).
    kinds: AHashMap<StrId, &'static str>,
    scopes: AHashMap<Scope, u32>,
    stmt_memo: AHashMap<(usize, Role, usize, u32, u32), StmtId>,
    formula_memo: AHashMap<(usize, Role, usize, u32, u32), Lowered>,
    in_progress: AHashSet<usize>,
    /// The frame being lowered and its size so far.
    frame: u32,
    frame_size: usize,
    /// The names and slots a `some` formula binds, for `if`/`while` witnesses.
    some_vars: AHashMap<FormulaId, Vec<(StrId, Slot)>>,
    /// The fluents whose `initially` is a value (not a function), with that value.
    value_initially: Vec<(u32, Table)>,
}

/// The domain a lowering fills or reads.
pub enum DomainRef<'a> {
    Owned(Domain),
    Borrowed(&'a Domain),
}

impl DomainRef<'_> {
    fn get(&self) -> &Domain {
        match self {
            DomainRef::Owned(d) => d,
            DomainRef::Borrowed(d) => d,
        }
    }
}

fn ptr(t: &Table) -> usize {
    t.to_pointer() as usize
}

impl<'a> Lowerer<'a> {
    /// A lowering for `Do`/`solutions` (`lazy` false) or for `holds`/`has_fval` (`lazy`
    /// true) in `env`, storing axioms in `axioms`.
    pub fn new(
        lua: &'a Lua,
        env: Table,
        axioms: Table,
        interner: &'a mut Interner,
        lazy: bool,
    ) -> Lowerer<'a> {
        Lowerer {
            lua,
            env: Some(env),
            axioms: Some(axioms),
            n_axioms: 0,
            interner,
            program: Program::default(),
            domain: DomainRef::Owned(Domain::default()),
            source: if lazy { Source::Lazy } else { Source::Full },
            kinds: AHashMap::default(),
            scopes: AHashMap::default(),
            stmt_memo: AHashMap::default(),
            formula_memo: AHashMap::default(),
            in_progress: AHashSet::default(),
            frame: 0,
            frame_size: 0,
            some_vars: AHashMap::default(),
            value_initially: Vec::new(),
        }
    }

    /// A lowering of a formula against the fixed domain of a running search.
    pub fn fixed(lua: &'a Lua, domain: &'a Domain, interner: &'a mut Interner) -> Lowerer<'a> {
        let mut lowerer = Lowerer::new(lua, lua.globals(), lua.globals(), interner, false);
        lowerer.env = None;
        lowerer.axioms = None;
        lowerer.domain = DomainRef::Borrowed(domain);
        lowerer.source = Source::Fixed;
        lowerer
    }

    /// The lowered domain (for `Fixed` lowerings, an empty one).
    pub fn into_parts(self) -> (Program, Domain) {
        let domain = match self.domain {
            DomainRef::Owned(d) => d,
            DomainRef::Borrowed(_) => Domain::default(),
        };
        (self.program, domain)
    }

    /// The fluents whose `initially` is a value, with their tables (for the lowering cache).
    pub fn take_value_initially(&mut self) -> Vec<(u32, Table)> {
        std::mem::take(&mut self.value_initially)
    }

    pub fn domain(&self) -> &Domain {
        self.domain.get()
    }

    fn domain_mut(&mut self) -> Result<&mut Domain> {
        match &mut self.domain {
            DomainRef::Owned(d) => Ok(d),
            DomainRef::Borrowed(_) => Err(Error::Host("fixed domain changed".into())),
        }
    }

    fn store_axiom(&mut self, value: Value) -> Result<AxiomId> {
        self.n_axioms += 1;
        if let Some(axioms) = &self.axioms {
            axioms.raw_set(self.n_axioms, value).map_err(host)?;
        }
        Ok(self.n_axioms)
    }

    fn env(&self) -> Result<&Table> {
        self.env
            .as_ref()
            .ok_or_else(|| Error::Host("no env".into()))
    }

    fn name_text(&self, name: StrId) -> String {
        self.interner.text(name)
    }

    // {====================================================================
    // Declarations (SPEC §2, §4, §5, §6; COMPATIBILITY items 3, 4, 7)
    // =====================================================================

    fn read_set(&mut self, set_name: &str) -> Result<Vec<(Vec<u8>, StrId)>> {
        let set: Value = env_get(self.env()?, set_name)?;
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
                    format!("{set_name}.{}", String::from_utf8_lossy(&bytes)),
                    format!("a set's value must be true, got {}", describe(&value)),
                ));
            }
            let id = self.interner.intern(&bytes);
            names.push((bytes, id));
        }
        names.sort();
        Ok(names)
    }

    fn declared_table(&mut self, set_name: &str, name: &str) -> Result<(Table, String)> {
        let path = format!("{set_name}.{name}");
        if is_keyword(name) {
            return Err(Error::at(
                path,
                format!("'{name}' is a keyword and cannot be declared"),
            ));
        }
        let t: Value = env_get(self.env()?, name)?;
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
        let (t, path) = self.declared_table("D_fluents", &text)?;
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
                            String::from_utf8_lossy(action_name),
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
        let (t, path) = self.declared_table("D_act", &text)?;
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
        let domain = self.domain_mut()?;
        while domain.actions.len() <= id as usize {
            domain.actions.push(Action {
                name,
                poss: 0,
                effects: Vec::new(),
            });
        }
        domain.actions[id as usize].name = name;
        domain.actions[id as usize].poss = poss;
        domain.names.insert(name, Named::Action(id));
        Ok(())
    }

    /// Reads a procedure's declaration; returns its body table and path.
    fn read_proc(&mut self, name: StrId, id: u32) -> Result<(Value, String, Vec<StrId>)> {
        let text = self.name_text(name);
        let (t, path) = self.declared_table("D_proc", &text)?;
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
        for (set_name, kind) in [
            ("D_fluents", "fluent"),
            ("D_act", "action"),
            ("D_proc", "proc"),
        ] {
            let names = self.read_set(set_name)?;
            for (bytes, id) in &names {
                if let Some(other) = self.kinds.get(id) {
                    return Err(Error::at(
                        format!("{set_name}.{}", String::from_utf8_lossy(bytes)),
                        format!(
                            "'{}' is declared twice (also a {other})",
                            String::from_utf8_lossy(bytes)
                        ),
                    ));
                }
                self.kinds.insert(*id, kind);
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
        let set: Value = env_get(self.env()?, set_name)?;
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
    fn fluent_named(&mut self, name: StrId) -> Result<Option<u32>> {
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
    fn kind_of(&self, name: StrId) -> Result<Option<&'static str>> {
        match self.source {
            Source::Full => Ok(self.kinds.get(&name).copied()),
            Source::Fixed => Ok(self.domain.get().lookup(name).map(|n| match n {
                Named::Fluent(_) => "fluent",
                Named::Action(_) => "action",
                Named::Proc(_) => "proc",
            })),
            Source::Lazy => {
                for (set_name, kind) in [
                    ("D_fluents", "fluent"),
                    ("D_act", "action"),
                    ("D_proc", "proc"),
                ] {
                    let set: Value = env_get(self.env()?, set_name)?;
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

    // }====================================================================

    // {====================================================================
    // Situations (SPEC §9, §15 rule 11)
    // =====================================================================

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

    // }====================================================================

    // {====================================================================
    // Programs and statements (SPEC §8; §15 rules 3, 4, 6-8, 12, 13, 19)
    // =====================================================================

    /// Lowers the program of a call and then every procedure body; returns the root and the
    /// size of the root's frame.
    pub fn lower_all(
        &mut self,
        program: &Value,
        bodies: Vec<(Value, String, Vec<StrId>)>,
    ) -> Result<(StmtId, usize)> {
        self.frame = 0;
        self.frame_size = 0;
        let root = self.body(program, &Scope::default(), "program", 1)?;
        let root_frame = self.frame_size;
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
        Ok((root, root_frame))
    }

    fn scope_id(&mut self, scope: &Scope) -> u32 {
        let next = self.scopes.len() as u32;
        *self.scopes.entry(scope.clone()).or_insert(next)
    }

    fn fresh_slot(&mut self) -> Slot {
        let slot = self.frame_size as Slot;
        self.frame_size += 1;
        slot
    }

    /// The scope with fresh, unbound slots for `names` (a quantifier's or pi's variables).
    fn with_fresh(&mut self, scope: &Scope, names: &[StrId]) -> (Scope, Vec<Slot>) {
        let mut inner = scope.clone();
        let mut slots = Vec::with_capacity(names.len());
        for name in names {
            let slot = self.fresh_slot();
            inner.set(*name, slot, false);
            slots.push(slot);
        }
        (inner, slots)
    }

    fn enter(&mut self, t: &Table, path: &str, depth: usize) -> Result<usize> {
        let p = ptr(t);
        if self.in_progress.contains(&p) {
            return Err(cycle_error(path));
        }
        if depth > MAX_NESTING {
            return Err(nest_error(path));
        }
        Ok(p)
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

    fn memo_key(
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
        let head_text = String::from_utf8_lossy(&head).into_owned();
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
    fn read_names(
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

    fn term(&mut self, v: &Value, scope: &Scope, path: &str, binding: bool) -> Result<Operand> {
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
    fn terms(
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

    // }====================================================================

    // {====================================================================
    // Formulas (SPEC §7; §15 rules 10, 13)
    // =====================================================================

    /// What `?` accepts: a formula, or a list of formulas read as their conjunction.
    fn condition_binding(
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
        let Value::Table(table) = x else {
            return Err(Error::at(
                path,
                format!(
                    "a formula or a list of formulas expected, got {}",
                    describe(x)
                ),
            ));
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
        bound.sort();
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

    fn condition(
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
    fn witness_condition(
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
            .map(|b| String::from_utf8_lossy(b).into_owned())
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

    /// The fluent and arguments of a `has_fval` atom (SPEC §10, §15 rule 24): `None` for a
    /// free argument.
    pub fn atom_query(&mut self, atom: &Table) -> Result<(u32, Vec<Option<Term>>)> {
        let (len, name) = atom_name(atom, self.interner)?;
        let Some(fluent) = self.fluent_named(name)? else {
            return Err(unknown_fluent(&self.name_text(name)));
        };
        let k = self.domain.get().fluents[fluent as usize].arity;
        let args = atom_args(atom, len, k, name, self.interner)?;
        Ok((fluent, args))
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
        let head_text = String::from_utf8_lossy(&head).into_owned();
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
                    bound.sort();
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
                                let show = |names: &[StrId]| {
                                    let mut texts: Vec<String> =
                                        names.iter().map(|n| self.name_text(*n)).collect();
                                    texts.sort();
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
                let mut outer: Vec<String> = newly
                    .iter()
                    .filter(|n| !vars.contains(n))
                    .map(|n| self.name_text(*n))
                    .collect();
                outer.sort();
                if let Some(name) = outer.first() {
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
                bound.sort();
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

    // }====================================================================
}
