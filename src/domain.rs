//! The domain as lowered from `D_fluents`, `D_act` and `D_proc`: what each name is.
//!
//! In: declarations checked by the lowering. Out: fluents with their arity and effect axioms,
//! actions with their `Poss`, procedures with their frame and body. Axioms are referred to
//! by index into the host's axiom table ([`AxiomId`]), never as Lua values. Invariant: ids
//! are dense (`fluents[i]` is fluent `i`), names are unique across the three kinds, and
//! `Action::effects` lists exactly the fluents with a function field named after the action.

use ahash::AHashMap;

use crate::ast::{ActionId, FluentId, ProcId, StmtId};
use crate::error::Result;
use crate::term::{StrId, Tuple};

/// Index of an axiom function (or an `initially` value, or an action's name) in the host's
/// axiom table.
pub type AxiomId = u32;

#[derive(Debug, Clone)]
pub struct Fluent {
    pub name: StrId,
    pub arity: usize,
    /// `initially`: a function to call, or a value to read.
    pub initially: Initially,
    /// Whether some action has an effect axiom on it. A fluent that none changes (a rigid
    /// one: `col` and `nextRow` of the queens) has its initial value at every node.
    pub changed: bool,
}

#[derive(Debug, Clone)]
pub enum Initially {
    Function(AxiomId),
    /// A value given directly, read when the domain was (its error, if any, is raised when
    /// the value is first needed: SPEC §15 rule 20).
    Value(Result<Vec<Tuple>>),
}

#[derive(Debug, Clone)]
pub struct Action {
    pub name: StrId,
    /// Where the axiom table holds `name` as a Lua string, which every `{name, args}` entry
    /// of a situation table of this action is given (made once, not at every entry).
    pub name_value: AxiomId,
    pub poss: AxiomId,
    /// The fluents this action changes, each with its effect axiom.
    pub effects: Vec<(FluentId, AxiomId)>,
}

#[derive(Debug, Clone)]
pub struct Proc {
    pub name: StrId,
    pub n_params: usize,
    /// Slots in a frame of this procedure's body: parameters first, then bound variables.
    pub frame_size: usize,
    pub body: StmtId,
}

/// What a declared name denotes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Named {
    Fluent(FluentId),
    Action(ActionId),
    Proc(ProcId),
}

#[derive(Debug, Clone)]
pub struct Domain {
    pub fluents: Vec<Fluent>,
    pub actions: Vec<Action>,
    pub procs: Vec<Proc>,
    pub names: AHashMap<StrId, Named>,
    /// Per axiom (by `AxiomId`), how many arguments its function can see: its declared
    /// parameters, or `u32::MAX` for a vararg or C function or when not known. An argument
    /// past them cannot be observed, so it need not be built (`prev`, the situation table).
    pub axiom_params: Vec<u32>,
}

impl Default for Domain {
    fn default() -> Domain {
        Domain {
            fluents: Vec::new(),
            actions: Vec::new(),
            procs: Vec::new(),
            names: AHashMap::with_hasher(crate::term::hash_state()),
            axiom_params: Vec::new(),
        }
    }
}

impl Domain {
    pub fn lookup(&self, name: StrId) -> Option<Named> {
        self.names.get(&name).copied()
    }

    /// Whether axiom `axiom` can see its argument at `position` (1-based).
    pub fn sees(&self, axiom: AxiomId, position: usize) -> bool {
        self.axiom_params
            .get(axiom as usize)
            .is_none_or(|&n| n as usize >= position)
    }

    /// The effect axiom of `action` on `fluent`, if it has one.
    pub fn effect(&self, action: ActionId, fluent: FluentId) -> Option<AxiomId> {
        self.actions[action as usize]
            .effects
            .iter()
            .find(|(f, _)| *f == fluent)
            .map(|(_, axiom)| *axiom)
    }
}
