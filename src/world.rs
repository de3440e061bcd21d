//! The state one call searches in: the domain, the situation tree, the interner and the
//! fluent store, and the [`Host`] interface through which axioms are called.
//!
//! In: a lowered domain. Out: a shared place that the search, the formula solver and the
//! helpers called from inside axioms all read. Invariant: no `RefCell` in here is borrowed
//! while a [`Host`] method runs Lua code (axioms may re-enter through `holds`/`has_fval`).

use std::cell::RefCell;
use std::rc::Rc;

use crate::ast::{ActionId, FluentId};
use crate::domain::{AxiomId, Domain};
use crate::error::Result;
use crate::fluent::FluentStore;
use crate::situation::{NodeId, Tree};
use crate::term::{Interner, Term, Tuple};

/// The calls into the domain's Lua code. Implemented by the API layer; everything here
/// sees only terms, tuples and node ids.
pub trait Host {
    /// `A.Poss(args..., s)` in the situation `node`: whether the result is truthy.
    fn possible(
        &self,
        world: &World,
        action: ActionId,
        args: &[Term],
        node: NodeId,
    ) -> Result<bool>;
    /// The fluent's value in S0, checked for shape (duplicates may remain).
    fn initially(&self, world: &World, fluent: FluentId) -> Result<Vec<Tuple>>;
    /// `F.A(args..., prev, s)` where `s` is `node` (the situation before the action);
    /// `reuse` finds an existing tuple equal to given terms, so equal tuples are shared.
    /// `prev_kept`: the copy of this fluent's value that the host said it kept, on its last
    /// effect call for the fluent, is `prev` (nothing changed the fluent in between), so the
    /// host may hand that copy over instead of making one. Returns the value and whether the
    /// host keeps a copy of it.
    #[allow(clippy::too_many_arguments)]
    fn effect(
        &self,
        world: &World,
        fluent: FluentId,
        action: ActionId,
        axiom: AxiomId,
        args: &[Term],
        prev: &[Tuple],
        prev_kept: bool,
        node: NodeId,
        reuse: &dyn Fn(&[Term]) -> Option<Tuple>,
    ) -> Result<(Vec<Tuple>, bool)>;
    /// The tree is about to drop every node from id `len` on: what the host holds for such
    /// a node (a situation table) must stand for one that stays. Runs no Lua code.
    fn forget_from(&self, world: &World, len: NodeId);
}

pub struct World {
    pub domain: Rc<Domain>,
    pub tree: RefCell<Tree>,
    pub interner: RefCell<Interner>,
    pub fluents: FluentStore,
}

impl World {
    pub fn new(domain: Rc<Domain>, interner: Interner) -> World {
        let n_fluents = domain.fluents.len();
        World {
            domain,
            tree: RefCell::new(Tree::default()),
            interner: RefCell::new(interner),
            fluents: FluentStore::new(n_fluents),
        }
    }
}
