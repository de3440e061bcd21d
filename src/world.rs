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

/// The most argument lists [`Host::first_possible`] is asked about at once.
pub const BATCH: usize = 16;

/// The most arguments per list [`Host::first_possible`] is asked about (the Lua host's loop
/// is written out for each count up to this).
pub const BATCH_ARITY: usize = 3;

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
    /// `A.Poss(args..., s)` for each of `count` argument lists (`args`, `arity` terms each,
    /// one after the other) in turn, in the situation `node`, until one is truthy: its index,
    /// or `None` when none is. The calls are those of [`Host::possible`] for each list up to
    /// that one, in turn; an error is that call's. A host may make them without returning to
    /// Rust in between, and may make a call again (the Lua host, after one raised: SPEC §12).
    fn first_possible(
        &self,
        world: &World,
        action: ActionId,
        (args, arity, count): (&[Term], usize, usize),
        node: NodeId,
    ) -> Result<Option<usize>> {
        each_possible(self, world, action, (args, arity, count), node)
    }
    /// The fluent's value in S0, checked for shape (duplicates may remain).
    fn initially(&self, world: &World, fluent: FluentId) -> Result<Vec<Tuple>>;
    /// `F.A(args..., prev, s)` where `s` is `node` (the situation before the action);
    /// `reuse` finds an existing tuple equal to given terms, so equal tuples are shared.
    /// `prev_kept`: the copy of this fluent's value that the host said it kept, on its last
    /// effect call for the fluent, is `prev` (nothing changed the fluent in between), so the
    /// host may hand that copy over instead of making one. `into`: an empty vector to read the
    /// value into (its capacity is used again). Returns the value, whether the
    /// host keeps a copy of it, and whether it is `prev`'s own tuples ([`EffectValue`]).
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
        into: Vec<Tuple>,
    ) -> Result<EffectValue>;
    /// The tree is about to drop every node from id `len` on: what the host holds for such
    /// a node (a situation table) must stand for one that stays. Runs no Lua code.
    fn forget_from(&self, world: &World, len: NodeId);
}

/// [`Host::first_possible`] made of one [`Host::possible`] per argument list.
pub fn each_possible<H: Host + ?Sized>(
    host: &H,
    world: &World,
    action: ActionId,
    (args, arity, count): (&[Term], usize, usize),
    node: NodeId,
) -> Result<Option<usize>> {
    for i in 0..count {
        if host.possible(world, action, &args[i * arity..(i + 1) * arity], node)? {
            return Ok(Some(i));
        }
    }
    Ok(None)
}

/// What an effect axiom gave ([`Host::effect`]).
pub struct EffectValue {
    /// The value, checked for shape (duplicates may remain).
    pub tuples: Vec<Tuple>,
    /// The host keeps a copy of it, to hand over as the next `prev` of the fluent.
    pub kept: bool,
    /// Every tuple is one of `prev`'s own (`Rc::ptr_eq`), in prev's order, some left out.
    pub within_prev: bool,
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

    /// Makes this world what `World::new(domain, interner.clone())` makes, keeping the room
    /// its lists and maps have: a robot's loop of `Do` calls reuses one world (`Spare`).
    pub fn reset(&mut self, domain: Rc<Domain>, interner: &Interner) {
        self.tree.get_mut().reset();
        self.interner.get_mut().copy_from(interner);
        self.fluents.reset(domain.fluents.len());
        self.domain = domain;
    }
}

/// The largest tree (in nodes it has room for) whose world is kept for the next call.
pub const SPARE_NODES: usize = 1024;

/// A world left by a finished `Do`, kept for the next call that reuses the same lowering:
/// shared by the copies of that lowering, empty while a call uses it (or never filled).
#[derive(Clone, Default)]
pub struct Spare(Rc<RefCell<Option<World>>>);

impl Spare {
    /// A world for a call: the kept one reset to `domain` and `interner`, or a new one.
    pub fn world(&self, domain: Rc<Domain>, interner: Interner) -> World {
        match self.0.borrow_mut().take() {
            Some(mut world) => {
                world.reset(domain, &interner);
                world
            }
            None => World::new(domain, interner),
        }
    }

    /// Keeps `world` for the next call (when none is kept already, and unless its tree grew
    /// past [`SPARE_NODES`]: the room a large search took is given back).
    pub fn keep(&self, world: World) {
        if world.tree.borrow().room() > SPARE_NODES {
            return;
        }
        let mut slot = self.0.borrow_mut();
        if slot.is_none() {
            *slot = Some(world);
        }
    }
}
