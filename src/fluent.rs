//! Fluent values: ordered sets of tuples, progressed along the situation tree.
//!
//! In: queries "is this tuple in F's value at node n", "the next tuple after this one",
//! "all tuples". Out: answers from a native value, computed when first needed (SPEC §15
//! rule 20) from the parent's value through the action's effect axiom.
//!
//! Each fluent has one *cursor*: its value materialized at one node, as a doubly linked list
//! of slots (the value's order) with a hash index (a ground atom is one lookup). Every node
//! whose action has an effect on the fluent keeps an `Edit` against its parent's value:
//! the slots it removed and the tuples it appended. Moving the cursor undoes edits up to the
//! common ancestor and redoes them down to the target, so memory is the size of one value
//! plus the size of the changes at the nodes the search keeps (the edits of the nodes it
//! drops on backtracking go with them), and a run of n actions makes O(n) effect-axiom calls.
//! Invariant: the state reached at a node is the same whatever path the cursor took (undo is
//! the exact reverse of redo, and slot numbers are reassigned identically), so an
//! enumeration suspended at a slot can resume there after the cursor moved away and back.

use std::cell::{Cell, RefCell};
use std::rc::Rc;

use ahash::{AHashMap, AHashSet};
use smallvec::SmallVec;

use crate::ast::FluentId;
use crate::error::{Error, Result};
use crate::situation::{NodeId, Tree};
use crate::term::{hash_state, identical, Term, Tuple};
use crate::world::{EffectValue, Host, World};

/// Up to this many tuples, an edit's removed slots and new tuples are checked for repeats by
/// a scan instead of a hash set (a robot's action changes a tuple or two: the set's hasher
/// state and allocation cost more than the scan).
pub const FEW: usize = 8;

/// Slot 0 is the sentinel of the list: `slots[0].next` is the first tuple.
const SENTINEL: u32 = 0;

#[derive(Clone)]
struct Slot {
    tuple: Tuple,
    prev: u32,
    next: u32,
}

/// A fluent's value at `node` (None: not computed at any node yet).
struct Cursor {
    node: Option<NodeId>,
    slots: Vec<Slot>,
    index: AHashMap<Tuple, u32>,
    /// For a value no action changes, of [`INDEXED_FROM`] tuples or more, made with it
    /// ([`Cursor::index_first_terms`]); empty otherwise: the slot of the first tuple with
    /// each first term (keyed by that term alone), and for each slot the next slot whose
    /// tuple has the same first term (the sentinel for none).
    first_heads: AHashMap<Tuple, u32>,
    first_next: Vec<u32>,
}

/// Values of fewer tuples than this are scanned for a first term without an index.
const INDEXED_FROM: usize = 8;

/// How an action changed a fluent's value: these slots were removed (in this order), then
/// these tuples appended. Boxed slices, exactly as long as their contents: a long execution
/// keeps one edit per action and fluent it changed (elevator(10000): 30 000).
struct Edit {
    removed: Box<[(u32, Tuple)]>,
    appended: Box<[Tuple]>,
}

impl Edit {
    /// No change (allocates nothing): what a freed entry holds.
    fn none() -> Edit {
        Edit {
            removed: Box::new([]),
            appended: Box::new([]),
        }
    }
}

impl Cursor {
    fn new() -> Cursor {
        Cursor {
            node: None,
            slots: {
                // Room for a few tuples before the list grows.
                let mut slots = Vec::with_capacity(8);
                slots.push(Slot {
                    tuple: Rc::from([]),
                    prev: SENTINEL,
                    next: SENTINEL,
                });
                slots
            },
            index: AHashMap::with_hasher(hash_state()),
            first_heads: AHashMap::with_hasher(hash_state()),
            first_next: Vec::new(),
        }
    }

    /// Makes this cursor a new one (no value computed; the sentinel only), keeping its room.
    fn reset(&mut self) {
        self.node = None;
        self.first_heads.clear();
        self.first_next.clear();
        self.slots.truncate(1);
        self.slots[SENTINEL as usize].prev = SENTINEL;
        self.slots[SENTINEL as usize].next = SENTINEL;
        self.index.clear();
    }

    fn unlink(&mut self, slot: u32) {
        debug_assert!(self.first_next.is_empty(), "an indexed value changed");
        let Slot { prev, next, .. } = self.slots[slot as usize];
        self.slots[prev as usize].next = next;
        self.slots[next as usize].prev = prev;
    }

    fn relink(&mut self, slot: u32) {
        debug_assert!(self.first_next.is_empty(), "an indexed value changed");
        let Slot { prev, next, .. } = self.slots[slot as usize];
        self.slots[prev as usize].next = slot;
        self.slots[next as usize].prev = slot;
    }

    fn append(&mut self, tuple: Tuple) {
        let slot = self.slots.len() as u32;
        let last = self.slots[SENTINEL as usize].prev;
        self.slots.push(Slot {
            tuple: tuple.clone(),
            prev: last,
            next: SENTINEL,
        });
        self.relink(slot);
        self.index.insert(tuple, slot);
    }

    fn redo(&mut self, edit: &Edit) {
        for (slot, tuple) in &edit.removed {
            self.unlink(*slot);
            self.index.remove(tuple);
        }
        for tuple in &edit.appended {
            self.append(tuple.clone());
        }
    }

    fn undo(&mut self, edit: &Edit) {
        for tuple in edit.appended.iter().rev() {
            let slot = (self.slots.len() - 1) as u32;
            self.unlink(slot);
            self.index.remove(tuple);
            self.slots.pop();
        }
        for (slot, tuple) in edit.removed.iter().rev() {
            self.relink(*slot);
            self.index.insert(tuple.clone(), *slot);
        }
    }

    /// Makes the index of first terms (`first_heads`, `first_next`) of the value, which no
    /// action changes: walked from its last tuple back, each tuple goes before the ones after
    /// it with its first term.
    fn index_first_terms(&mut self) {
        self.first_heads.clear();
        self.first_next.clear();
        self.first_next.resize(self.slots.len(), SENTINEL);
        let mut slot = self.slots[SENTINEL as usize].prev;
        while slot != SENTINEL {
            let entry = &self.slots[slot as usize];
            let prev = entry.prev;
            if let Some(first) = entry.tuple.first() {
                let key = std::slice::from_ref(first);
                match self.first_heads.get_mut(key) {
                    Some(head) => {
                        self.first_next[slot as usize] = *head;
                        *head = slot;
                    }
                    None => {
                        self.first_heads.insert(Rc::from(key), slot);
                    }
                }
            }
            slot = prev;
        }
    }

    /// The tuples after slot `after` whose first term is `first`, in the value's order, with
    /// their slots; `None` when the value has no index of first terms.
    fn with_first(&self, first: Term, after: u32) -> Option<impl Iterator<Item = (u32, &Tuple)>> {
        if self.first_next.is_empty() {
            return None;
        }
        let mut slot = self
            .first_heads
            .get(std::slice::from_ref(&first))
            .copied()
            .unwrap_or(SENTINEL);
        Some(std::iter::from_fn(move || {
            // Slots increase along a value that was only ever appended to: those up to
            // `after` come before it.
            while slot != SENTINEL && slot <= after {
                slot = self.first_next[slot as usize];
            }
            if slot == SENTINEL {
                return None;
            }
            let found = (slot, &self.slots[slot as usize].tuple);
            slot = self.first_next[slot as usize];
            Some(found)
        }))
    }

    fn iter(&self) -> impl Iterator<Item = (u32, &Tuple)> + '_ {
        self.iter_after(SENTINEL)
    }

    /// The tuples after slot `after` (after none for the sentinel), in order, with their
    /// slots.
    fn iter_after(&self, after: u32) -> impl Iterator<Item = (u32, &Tuple)> + '_ {
        let mut slot = self.slots[after as usize].next;
        std::iter::from_fn(move || {
            if slot == SENTINEL {
                return None;
            }
            let entry = &self.slots[slot as usize];
            let item = (slot, &entry.tuple);
            slot = entry.next;
            Some(item)
        })
    }

    /// The edit that turns the current value into `new` (duplicates in `new` are dropped,
    /// SPEC §4): keep the current tuples that `new` starts with, in order, remove the other
    /// current ones, append the rest of `new`. Kept tuples must be identical, not only
    /// equal (`{2}` replaces `{2.0}`: terms come back as given, rule 14); a kept one that is
    /// not the current tuple itself is replaced in `new` by it, so that `new`'s tuples are
    /// the value's. The kept tuples are distinct (they are current), so only the appended
    /// ones need checking for duplicates.
    ///
    /// `within`: `new`'s tuples are current tuples themselves (`Rc::ptr_eq`), in the current
    /// order, some left out. Then once as many were removed as `new` is shorter, the rest of
    /// the current value is the rest of `new` and is not walked (elevator(F)'s turnoff drops
    /// the first of up to F tuples).
    fn diff(&self, new: &mut [Tuple], within: bool) -> Edit {
        let mut kept = 0;
        let mut removed: SmallVec<[(u32, Tuple); FEW]> = SmallVec::new();
        let left_out = within
            .then(|| self.index.len().checked_sub(new.len()))
            .flatten();
        for (slot, tuple) in self.iter() {
            if left_out == Some(removed.len()) {
                kept = new.len();
                break;
            }
            if kept < new.len() && Rc::ptr_eq(&new[kept], tuple) {
                kept += 1;
            } else if kept < new.len() && identical(&new[kept], tuple) {
                new[kept] = tuple.clone();
                kept += 1;
            } else {
                removed.push((slot, tuple.clone()));
            }
        }
        // Slots as `usize`: the lowering's `AHashSet<usize>` is the same type, so one copy of
        // the set's code serves both (the module must stay under 1 MiB).
        let removed_slots: Option<AHashSet<usize>> = (removed.len() > FEW).then(|| {
            let mut slots = AHashSet::with_capacity_and_hasher(removed.len(), hash_state());
            slots.extend(removed.iter().map(|(slot, _)| *slot as usize));
            slots
        });
        let was_removed = |slot: u32| match &removed_slots {
            Some(slots) => slots.contains(&(slot as usize)),
            None => removed.iter().any(|(s, _)| *s == slot),
        };
        let rest = new.len() - kept;
        let mut appended: Vec<Tuple> = Vec::with_capacity(rest);
        let mut seen: Option<AHashSet<Tuple>> =
            (rest > FEW).then(|| AHashSet::with_capacity_and_hasher(rest, hash_state()));
        for tuple in new.iter().skip(kept) {
            let duplicate_of_kept = self
                .index
                .get(tuple)
                .is_some_and(|slot| !was_removed(*slot));
            if duplicate_of_kept {
                continue;
            }
            let first = match &mut seen {
                Some(seen) => seen.insert(tuple.clone()),
                None => !appended.contains(tuple),
            };
            if first {
                appended.push(tuple.clone());
            }
        }
        Edit {
            removed: removed.into_iter().collect(),
            appended: appended.into_boxed_slice(),
        }
    }
}

/// Removes tuples equal to an earlier one (SPEC §4: the value is an ordered set).
fn dedup(tuples: Vec<Tuple>) -> Vec<Tuple> {
    if tuples.len() <= FEW {
        let mut unique: Vec<Tuple> = Vec::with_capacity(tuples.len());
        for tuple in tuples {
            if !unique.contains(&tuple) {
                unique.push(tuple);
            }
        }
        return unique;
    }
    let mut seen: AHashSet<Tuple> = AHashSet::with_capacity_and_hasher(tuples.len(), hash_state());
    tuples
        .into_iter()
        .filter(|t| seen.insert(t.clone()))
        .collect()
}

/// No entry (the end of a chain).
const NO_ENTRY: u32 = u32::MAX;

/// One edit computed: the fluent, the edit, and the next entry of the same node's chain
/// (or of the chain of free entries).
struct EditEntry {
    fluent: FluentId,
    next: u32,
    edit: Edit,
}

/// Every edit computed, by node: the entries are one list (one allocation for all of them),
/// each node holding where its chain starts (usually one or two entries: a node's action
/// changes few fluents). The entries of the nodes the search drops
/// ([`FluentStore::forget_from`]) are chained as free and given to the next edits, so the
/// list is as long as the most edits that were ever kept at once.
struct Edits {
    first: Vec<u32>,
    entries: Vec<EditEntry>,
    free: u32,
}

impl Default for Edits {
    fn default() -> Edits {
        Edits {
            first: Vec::new(),
            entries: Vec::new(),
            free: NO_ENTRY,
        }
    }
}

impl Edits {
    /// Makes this list empty, as `Edits::default()`, keeping its room.
    fn reset(&mut self) {
        self.first.clear();
        self.entries.clear();
        self.free = NO_ENTRY;
    }

    fn get(&self, node: NodeId, fluent: FluentId) -> Option<&Edit> {
        let mut at = *self.first.get(node as usize)?;
        while at != NO_ENTRY {
            let entry = &self.entries[at as usize];
            if entry.fluent == fluent {
                return Some(&entry.edit);
            }
            at = entry.next;
        }
        None
    }

    fn insert(&mut self, node: NodeId, fluent: FluentId, edit: Edit) {
        let node = node as usize;
        if self.first.len() <= node {
            self.first.resize(node + 1, NO_ENTRY);
        }
        let entry = EditEntry {
            fluent,
            next: self.first[node],
            edit,
        };
        let at = if self.free == NO_ENTRY {
            self.entries.push(entry);
            (self.entries.len() - 1) as u32
        } else {
            let at = self.free;
            self.free = self.entries[at as usize].next;
            self.entries[at as usize] = entry;
            at
        };
        self.first[node] = at;
    }

    /// Drops the edits of the nodes from id `len` on, their entries chained as free.
    fn truncate(&mut self, len: NodeId) {
        let len = (len as usize).min(self.first.len());
        for first in self.first.drain(len..) {
            let mut at = first;
            while at != NO_ENTRY {
                let entry = &mut self.entries[at as usize];
                let next = entry.next;
                entry.edit = Edit::none();
                entry.next = self.free;
                self.free = at;
                at = next;
            }
        }
    }
}

/// The values of every fluent of a domain along one situation tree.
pub struct FluentStore {
    cursors: Vec<RefCell<Cursor>>,
    edits: RefCell<Edits>,
    /// Per fluent, the node of the last edit computed and the value there, when the host kept
    /// a copy of it (`Host::effect`). Every edit computed replaces it, so when it is an
    /// ancestor of (or is) a node, no edit of the fluent lies between: the value is the same,
    /// and it is the next `prev` (the cursor's own tuples, in its order).
    kept: Vec<Cell<Option<Kept>>>,
    /// An emptied vector of tuples, for the next effect's value to be read into (its capacity
    /// used again: a chain of effects on a large value would otherwise make and free vectors of
    /// its size, each living until the next call, and fragment the heap).
    spare: Cell<Vec<Tuple>>,
}

/// A value the host kept a copy of: the node of its edit and its tuples, the cursor's own.
struct Kept {
    node: NodeId,
    value: Vec<Tuple>,
}

fn busy() -> Error {
    Error::Host("fluent store re-entered".into())
}

impl FluentStore {
    pub fn new(n_fluents: usize) -> FluentStore {
        FluentStore {
            cursors: (0..n_fluents)
                .map(|_| RefCell::new(Cursor::new()))
                .collect(),
            edits: RefCell::new(Edits::default()),
            kept: (0..n_fluents).map(|_| Cell::new(None)).collect(),
            spare: Cell::new(Vec::new()),
        }
    }

    /// Makes this store what `FluentStore::new(n_fluents)` makes, keeping its room.
    pub fn reset(&mut self, n_fluents: usize) {
        if self.cursors.len() != n_fluents {
            *self = FluentStore::new(n_fluents);
            return;
        }
        for cursor in &mut self.cursors {
            cursor.get_mut().reset();
        }
        self.edits.get_mut().reset();
        for kept in &self.kept {
            kept.set(None);
        }
    }

    fn cursor_node(&self, fluent: FluentId) -> Result<Option<NodeId>> {
        Ok(self.cursors[fluent as usize]
            .try_borrow()
            .map_err(|_| busy())?
            .node)
    }

    /// Moves the fluent's cursor to `target`, computing values on the way as needed. Axioms
    /// run with no borrow held; when they moved the cursor themselves, the walk starts over.
    pub fn seek(
        &self,
        world: &World,
        host: &dyn Host,
        fluent: FluentId,
        target: NodeId,
    ) -> Result<()> {
        let cell = &self.cursors[fluent as usize];
        loop {
            let Some(current) = self.cursor_node(fluent)? else {
                let tuples = dedup(host.initially(world, fluent)?);
                let mut cursor = cell.try_borrow_mut().map_err(|_| busy())?;
                if cursor.node.is_none() {
                    for tuple in tuples {
                        cursor.append(tuple);
                    }
                    cursor.node = Some(crate::situation::ROOT);
                    if !world.domain.fluents[fluent as usize].changed
                        && cursor.index.len() >= INDEXED_FROM
                    {
                        cursor.index_first_terms();
                    }
                }
                continue;
            };
            if current == target {
                return Ok(());
            }
            if !world.domain.fluents[fluent as usize].changed {
                // No effect axiom of any action changes it (the only source of edits): its
                // value is the initial one at every node, and there is nothing to walk.
                cell.try_borrow_mut().map_err(|_| busy())?.node = Some(target);
                return Ok(());
            }
            let tree = world.tree.try_borrow().map_err(|_| busy())?;
            let common = tree.common_ancestor(current, target);
            if common != current {
                // Undo the edits from the cursor up to the common ancestor.
                let edits = self.edits.try_borrow().map_err(|_| busy())?;
                let mut cursor = cell.try_borrow_mut().map_err(|_| busy())?;
                let mut node = current;
                while node != common {
                    if let Some(edit) = edits.get(node, fluent) {
                        cursor.undo(edit);
                    }
                    node = tree.parent(node);
                }
                cursor.node = Some(common);
                continue;
            }
            let path = tree.path_down(current, target);
            drop(tree);
            for node in path {
                let action = world.tree.try_borrow().map_err(|_| busy())?.action(node).0;
                {
                    let edits = self.edits.try_borrow().map_err(|_| busy())?;
                    if let Some(edit) = edits.get(node, fluent) {
                        let mut cursor = cell.try_borrow_mut().map_err(|_| busy())?;
                        cursor.redo(edit);
                        cursor.node = Some(node);
                        continue;
                    }
                }
                let Some(axiom) = world.domain.effect(action, fluent) else {
                    cell.try_borrow_mut().map_err(|_| busy())?.node = Some(node);
                    continue;
                };
                // The arguments are copied out: no borrow of the tree is held while the axiom
                // runs.
                let (parent, kept_value, args) = {
                    let tree = world.tree.try_borrow().map_err(|_| busy())?;
                    let parent = tree.parent(node);
                    let kept_value = self.kept[fluent as usize]
                        .take()
                        .filter(|kept| tree.is_ancestor(kept.node, parent))
                        .map(|kept| kept.value);
                    let args: SmallVec<[Term; 8]> = SmallVec::from_slice(tree.action(node).1);
                    (parent, kept_value, args)
                };
                let prev_kept = kept_value.is_some();
                // The value at parent, in the cursor's order: the kept copy of it, or read
                // off the cursor.
                let read_off: SmallVec<[Tuple; FEW]>;
                let prev: &[Tuple] = match &kept_value {
                    Some(value) => value,
                    None => {
                        let cursor = cell.try_borrow().map_err(|_| busy())?;
                        // At most one slot per tuple besides the sentinel: one allocation at
                        // most (none for a few tuples).
                        let mut tuples = SmallVec::with_capacity(cursor.slots.len() - 1);
                        tuples.extend(cursor.iter().map(|(_, t)| t.clone()));
                        read_off = tuples;
                        &read_off
                    }
                };
                // A value usually comes back as prev with a few tuples removed or appended,
                // in prev's order: the prev tuples just after the last one matched are tried
                // before the index.
                let next = Cell::new(0);
                let reuse = |terms: &[Term]| -> Option<Tuple> {
                    let start = next.get();
                    for (k, tuple) in prev.iter().enumerate().skip(start).take(2) {
                        if identical(tuple, terms) {
                            next.set(k + 1);
                            return Some(tuple.clone());
                        }
                    }
                    let cursor = cell.try_borrow().ok()?;
                    let (tuple, _) = cursor.index.get_key_value(terms)?;
                    identical(tuple, terms).then(|| tuple.clone())
                };
                let EffectValue {
                    tuples: mut new,
                    kept,
                    within_prev,
                } = host.effect(
                    world,
                    fluent,
                    action,
                    axiom,
                    &args,
                    prev,
                    prev_kept,
                    parent,
                    &reuse,
                    self.spare.take(),
                )?;
                let returned = new.len();
                if self.cursor_node(fluent)? != Some(parent) {
                    // The axiom's own queries moved the cursor: bring it back (no axiom runs,
                    // every value on the way is known).
                    self.seek(world, host, fluent, parent)?;
                }
                let mut cursor = cell.try_borrow_mut().map_err(|_| busy())?;
                // prev was the cursor's value at parent, in its order.
                let edit = cursor.diff(&mut new, within_prev);
                cursor.redo(&edit);
                cursor.node = Some(node);
                // The host's copy is the value only if no duplicate was dropped from it.
                let kept = kept && cursor.index.len() == returned;
                // This edit replaces whatever was kept, also by the axiom's own queries. The
                // vector that is done with goes back as the spare: the old kept value, or the
                // new one when it is not kept.
                let mut done = if kept {
                    self.kept[fluent as usize].set(Some(Kept { node, value: new }));
                    kept_value.unwrap_or_default()
                } else {
                    self.kept[fluent as usize].set(None);
                    new
                };
                done.clear();
                self.spare.set(done);
                self.edits
                    .try_borrow_mut()
                    .map_err(|_| busy())?
                    .insert(node, fluent, edit);
            }
        }
    }

    /// Forgets every node from id `len` on, before the tree drops them: a cursor at such a
    /// node is moved up to the deepest ancestor that stays (undoing the edits on the way,
    /// as a later move would have), a kept copy made at one is no longer the host's, and
    /// their edits are dropped. Runs no axiom.
    pub fn forget_from(&self, tree: &Tree, len: NodeId) -> Result<()> {
        let mut edits = self.edits.try_borrow_mut().map_err(|_| busy())?;
        for (fluent, cell) in self.cursors.iter().enumerate() {
            let mut cursor = cell.try_borrow_mut().map_err(|_| busy())?;
            let Some(mut node) = cursor.node else {
                continue;
            };
            if node < len {
                continue;
            }
            let fluent = fluent as FluentId;
            while node >= len {
                if let Some(edit) = edits.get(node, fluent) {
                    cursor.undo(edit);
                }
                node = tree.parent(node);
            }
            cursor.node = Some(node);
        }
        for kept in &self.kept {
            let value = kept.take();
            kept.set(value.filter(|value| value.node < len));
        }
        edits.truncate(len);
        Ok(())
    }

    /// Whether `tuple` is in the fluent's value at `node`.
    pub fn contains(
        &self,
        world: &World,
        host: &dyn Host,
        fluent: FluentId,
        node: NodeId,
        tuple: &[Term],
    ) -> Result<bool> {
        Ok(self
            .cursor_at(world, host, fluent, node)?
            .index
            .contains_key(tuple))
    }

    /// The fluent's cursor, moved to `node` ([`FluentStore::seek`]).
    fn cursor_at(
        &self,
        world: &World,
        host: &dyn Host,
        fluent: FluentId,
        node: NodeId,
    ) -> Result<std::cell::Ref<'_, Cursor>> {
        self.seek(world, host, fluent, node)?;
        self.cursors[fluent as usize]
            .try_borrow()
            .map_err(|_| busy())
    }

    /// The first tuple after slot `after` (or the first of all) that `accept` takes, with
    /// its slot, in the fluent's value at `node`. `first`: the first term every tuple
    /// `accept` takes has, when known; for a fluent no action changes, the tuples with it
    /// are found by an index (`Cursor::index_first_terms`: the search of a rigid relation
    /// such as `nextRow(r, r1)` for its `r`).
    #[allow(clippy::too_many_arguments)]
    pub fn scan(
        &self,
        world: &World,
        host: &dyn Host,
        fluent: FluentId,
        node: NodeId,
        (after, first): (Option<u32>, Option<Term>),
        mut accept: impl FnMut(&[Term]) -> bool,
    ) -> Result<Option<(u32, Tuple)>> {
        let cursor = self.cursor_at(world, host, fluent, node)?;
        let after = after.unwrap_or(SENTINEL);
        if let Some(mut tuples) = first.and_then(|first| cursor.with_first(first, after)) {
            let found = tuples
                .find(|(_, tuple)| accept(tuple))
                .map(|(slot, tuple)| (slot, tuple.clone()));
            return Ok(found);
        }
        let found = cursor
            .iter_after(after)
            .find(|(_, tuple)| accept(tuple))
            .map(|(slot, tuple)| (slot, tuple.clone()));
        Ok(found)
    }

    /// Hands the first `max` tuples after slot `after` (or from the first of all) that
    /// `accept` takes, with their slots, in the fluent's value at `node`, to `visit`:
    /// [`FluentStore::scan`] repeated, each from the last one found, with one seek and no
    /// tuple handle made. How many it handed over.
    #[allow(clippy::too_many_arguments)]
    pub fn scan_each(
        &self,
        world: &World,
        host: &dyn Host,
        (fluent, node): (FluentId, NodeId),
        after: Option<u32>,
        max: usize,
        mut accept: impl FnMut(&[Term]) -> bool,
        mut visit: impl FnMut(u32, &[Term]),
    ) -> Result<usize> {
        let cursor = self.cursor_at(world, host, fluent, node)?;
        let mut count = 0;
        for (slot, tuple) in cursor.iter_after(after.unwrap_or(SENTINEL)) {
            if count == max {
                break;
            }
            if accept(tuple) {
                visit(slot, tuple);
                count += 1;
            }
        }
        Ok(count)
    }

    /// The tuples of the fluent's value at `node` that `accept` takes, in order.
    pub fn tuples_where(
        &self,
        world: &World,
        host: &dyn Host,
        fluent: FluentId,
        node: NodeId,
        mut accept: impl FnMut(&[Term]) -> bool,
    ) -> Result<SmallVec<[Tuple; FEW]>> {
        Ok(self
            .cursor_at(world, host, fluent, node)?
            .iter()
            .filter(|(_, t)| accept(t))
            .map(|(_, t)| t.clone())
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tuple(i: i64) -> Tuple {
        Rc::from([Term::Int(i)])
    }

    fn values(cursor: &Cursor) -> Vec<i64> {
        cursor
            .iter()
            .map(|(_, t)| match t[0] {
                Term::Int(i) => i,
                _ => -1,
            })
            .collect()
    }

    #[test]
    fn an_equal_tuple_of_another_subtype_replaces_the_old_one() {
        let mut cursor = Cursor::new();
        cursor.append(Rc::from([Term::Num(2.0)]));
        let edit = cursor.diff(&mut [Rc::from([Term::Int(2)])], false);
        cursor.redo(&edit);
        let values: Vec<Tuple> = cursor.iter().map(|(_, t)| t.clone()).collect();
        assert!(matches!(values[..], [ref t] if matches!(t[0], Term::Int(2))));
    }

    #[test]
    fn a_kept_tuple_of_new_becomes_the_current_one() {
        let mut cursor = Cursor::new();
        let current = tuple(2);
        cursor.append(current.clone());
        let mut new = [tuple(2), tuple(3)];
        let edit = cursor.diff(&mut new, false);
        assert!(
            Rc::ptr_eq(&new[0], &current),
            "an identical copy is replaced by the tuple"
        );
        cursor.redo(&edit);
        let now: Vec<Tuple> = cursor.iter().map(|(_, t)| t.clone()).collect();
        assert!(now.iter().zip(&new).all(|(a, b)| Rc::ptr_eq(a, b)));
    }

    #[test]
    fn a_value_within_prev_is_the_same_edit_whether_walked_or_not() {
        // `within`: new is current tuples themselves, in order, some left out. The edit must
        // be the one the full walk finds, wherever the left-out ones are.
        for left_out in [
            vec![],
            vec![0],
            vec![3],
            vec![5],
            vec![0, 1],
            vec![1, 4],
            vec![0, 1, 2, 3, 4, 5],
        ] {
            let mut cursor = Cursor::new();
            for i in 1..=6 {
                cursor.append(tuple(i));
            }
            let current: Vec<Tuple> = cursor.iter().map(|(_, t)| t.clone()).collect();
            let new: Vec<Tuple> = (0..6)
                .filter(|k| !left_out.contains(k))
                .map(|k| current[k].clone())
                .collect();
            let walked = cursor.diff(&mut new.clone(), false);
            let skipped = cursor.diff(&mut new.clone(), true);
            let slots = |edit: &Edit| {
                edit.removed
                    .iter()
                    .map(|(slot, _)| *slot)
                    .collect::<Vec<_>>()
            };
            assert_eq!(slots(&walked), slots(&skipped), "left out {left_out:?}");
            assert_eq!(slots(&skipped).len(), left_out.len());
            assert!(walked.appended.is_empty() && skipped.appended.is_empty());
            cursor.redo(&skipped);
            let expected: Vec<i64> = (1..=6)
                .filter(|i| !left_out.contains(&(*i as usize - 1)))
                .collect();
            assert_eq!(values(&cursor), expected);
        }
    }

    #[test]
    fn undo_reverses_redo() {
        let mut cursor = Cursor::new();
        for i in 1..=4 {
            cursor.append(tuple(i));
        }
        let edit = cursor.diff(
            &mut [tuple(2), tuple(4), tuple(2), tuple(1), tuple(1)],
            false,
        );
        cursor.redo(&edit);
        assert_eq!(values(&cursor), vec![2, 4, 1]);
        assert!(cursor.index.contains_key(&[Term::Int(1)][..]));
        assert!(!cursor.index.contains_key(&[Term::Int(3)][..]));
        cursor.undo(&edit);
        assert_eq!(values(&cursor), vec![1, 2, 3, 4]);
        assert!(cursor.index.contains_key(&[Term::Int(3)][..]));
    }

    fn appending(i: i64) -> Edit {
        Edit {
            removed: Box::new([]),
            appended: Box::new([tuple(i)]),
        }
    }

    fn appended(edit: Option<&Edit>) -> Option<i64> {
        match edit?.appended[..] {
            [ref t] => match t[0] {
                Term::Int(i) => Some(i),
                _ => None,
            },
            _ => None,
        }
    }

    #[test]
    fn edits_of_dropped_nodes_go_and_their_entries_are_reused() {
        let mut edits = Edits::default();
        edits.insert(1, 0, appending(10));
        edits.insert(1, 1, appending(11));
        edits.insert(3, 0, appending(30));
        edits.insert(2, 1, appending(21));
        assert_eq!(appended(edits.get(1, 0)), Some(10));
        assert_eq!(appended(edits.get(1, 1)), Some(11));
        assert_eq!(appended(edits.get(2, 1)), Some(21));
        assert!(edits.get(2, 0).is_none() && edits.get(4, 0).is_none());
        edits.truncate(2);
        assert!(edits.get(2, 1).is_none() && edits.get(3, 0).is_none());
        assert_eq!(
            appended(edits.get(1, 1)),
            Some(11),
            "a kept node keeps its edits"
        );
        // Node ids 2 and 3 are given again: their new edits take the freed entries.
        edits.insert(3, 1, appending(31));
        edits.insert(2, 0, appending(20));
        edits.insert(2, 1, appending(22));
        assert_eq!(edits.entries.len(), 5, "two entries reused, one new");
        assert_eq!(appended(edits.get(3, 1)), Some(31));
        assert!(edits.get(3, 0).is_none());
        assert_eq!(appended(edits.get(2, 0)), Some(20));
        assert_eq!(appended(edits.get(2, 1)), Some(22));
        assert_eq!(appended(edits.get(1, 0)), Some(10));
    }
}
