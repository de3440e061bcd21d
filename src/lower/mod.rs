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
//!
//! The files split the lowering by what it reads: `read` (every raw read, noted in the read
//! log; values as terms; the shared error texts), `opts` (`Do`'s options, the helpers' env),
//! `declarations` (the `D_*` sets and the tables they name), `situations` (an `s` table),
//! `statements` (programs and statements), `formulas` (formulas and conditions) and `atoms`
//! (`has_fval`'s atom). This file holds the state of one lowering and its scopes.

mod atoms;
mod declarations;
mod formulas;
mod opts;
mod read;
mod situations;
mod statements;

pub use atoms::atom_query_in;
pub use declarations::initial_value;
pub use opts::{helper_env, read_opts, Opts};
pub use read::describe;

use std::rc::Rc;

use ahash::{AHashMap, AHashSet};
use mlua::{Lua, Table, Value};

use crate::ast::{FormulaId, Program, Slot, StmtId};
use crate::domain::{AxiomId, Domain, Named};
use crate::error::{Error, Result};
use crate::lua_host::host_error as host;
use crate::term::{hash_state, Interner, StrId};

use read::{cycle_error, nest_error};

pub const MAX_NESTING: usize = 200;
pub const MAX_ARGS: usize = 200;
pub const DEFAULT_MAX_DEPTH: u64 = 1000;

const STATEMENT_KEYWORDS: [&str; 6] = ["?", "#", "if", "while", "star", "pi"];
const FORMULA_KEYWORDS: [&str; 12] = [
    "and", "or", "not", "implies", "some", "all", "=", "~=", "<", "<=", ">", ">=",
];
const RESERVED_FIELDS: [&str; 3] = ["name", "arity", "initially"];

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
    /// Names of `D_*` sets and what each denotes (Full mode; `Domain::names` once read).
    kinds: AHashMap<StrId, Named>,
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
            kinds: AHashMap::with_hasher(hash_state()),
            scopes: AHashMap::with_hasher(hash_state()),
            stmt_memo: AHashMap::with_hasher(hash_state()),
            formula_memo: AHashMap::with_hasher(hash_state()),
            in_progress: AHashSet::with_hasher(hash_state()),
            frame: 0,
            frame_size: 0,
            some_vars: AHashMap::with_hasher(hash_state()),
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

    /// A lowering of a new program on a kept domain lowering (`lowering_cache`, `Found::Domain`):
    /// the program's nodes go into arenas that continue `arenas`, that lowering's, which hold
    /// the procedure bodies; names are looked up in `domain`, which is not changed. Looked up
    /// there, a name has the kind `read_domain` gave it: that lowering succeeded, so every name
    /// of the sets was declared.
    pub fn on_domain(
        lua: &'a Lua,
        domain: &'a Domain,
        interner: &'a mut Interner,
        arenas: Rc<Program>,
    ) -> Lowerer<'a> {
        let mut lowerer = Lowerer::fixed(lua, domain, interner);
        lowerer.program = Program::continuing(arenas);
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

    /// Stores the Lua string of `name` in the axiom table (an action's name, which the host
    /// writes into every situation entry of that action); its index there.
    fn store_name(&mut self, name: StrId) -> Result<AxiomId> {
        self.n_axioms += 1;
        if let Some(axioms) = &self.axioms {
            let string = self
                .lua
                .create_string(self.interner.bytes(name))
                .map_err(host)?;
            axioms.raw_set(self.n_axioms, string).map_err(host)?;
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
}
