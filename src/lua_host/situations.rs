//! The pool of situation tables a host hands to axioms (SPEC §9's layout): a table is moved
//! to the node of each call by popping and pushing entries (`raw_lua::move_situation`), and
//! stays unchanged while the call it was handed to runs (SPEC §15 rule 22), so a nested call
//! takes another one; `Do`'s `s2` is a pooled table taken out of the pool.
//!
//! In: nodes of the search tree. Out: a pinned table's index in the pool, or a table the
//! caller keeps. Invariant: a pinned table is not moved; the pool holds a table per call
//! running at once, so its size is the nesting of axiom calls, not the length of the search.

use mlua::{Lua, Table};
use smallvec::SmallVec;

use super::{host_error, LuaHost};
use crate::error::Result;
use crate::raw_lua::{self, Record};
use crate::situation::{NodeId, Tree};
use crate::term::Term;
use crate::world::World;

/// A pooled situation table, the node it stands for (with `len` entries), how many running
/// calls it was handed to, whether a move has dropped entries of it, and the record of the
/// entry tables its moves made, which later moves write over (`raw_lua::move_situation`;
/// made by its first move after one dropped entries: a search that only goes forward, such
/// as most of a robot's small `Do`, would pay for a record it never uses).
pub(super) struct SitTable {
    pub(super) table: Table,
    pub(super) node: NodeId,
    pub(super) len: usize,
    pub(super) pinned: u32,
    pub(super) dropped: bool,
    pub(super) made: Option<Table>,
}

/// What a move did: the table's length, whether it dropped entries, and the record it made.
struct Moved {
    len: usize,
    dropped: bool,
    made: Option<Table>,
}

/// The list room a new pooled situation table starts with (a robot's call, such as the
/// paper's elevator, reaches depth 10).
const SIT_ROOM: usize = 16;

impl LuaHost {
    /// The node a pinned situation table of this host stands for.
    pub fn node_of(&self, table: &Table) -> Option<NodeId> {
        if !self.search {
            return None;
        }
        let sits = self.sits.borrow();
        sits.iter()
            .find(|sit| sit.pinned > 0 && sit.table.to_pointer() == table.to_pointer())
            .map(|sit| sit.node)
    }

    /// A situation table for `node` that the caller keeps (`Do`'s `s2`): a free pooled table
    /// moved there and taken out of the pool, or a new one. Its entries are tables this call
    /// made; axioms handed it could use it only while their call ran (SPEC §9, rule 22).
    pub fn situation_table(&self, lua: &Lua, world: &World, node: NodeId) -> Result<Table> {
        let free = {
            let mut sits = self.sits.borrow_mut();
            let free = sits.iter().position(|sit| sit.pinned == 0);
            free.map(|i| sits.remove(i))
        };
        if let Some(sit) = free {
            let record = sit.made.as_ref().map_or(Record::Skip, Record::In);
            self.move_table(lua, world, (&sit.table, record), sit.node, sit.len, node)?;
            return Ok(sit.table);
        }
        let depth = world.tree.borrow().depth(node) as usize;
        let table = lua
            .create_table_with_capacity(depth, 0)
            .map_err(host_error)?;
        let root = crate::situation::ROOT;
        self.move_table(lua, world, (&table, Record::Skip), root, 0, node)?;
        Ok(table)
    }

    /// Moves a situation table that stands for `from` (with `len` entries) to `node`.
    fn move_table(
        &self,
        lua: &Lua,
        world: &World,
        (table, record): (&Table, Record<'_>),
        from: NodeId,
        len: usize,
        node: NodeId,
    ) -> Result<Moved> {
        let (keep, path) = {
            let tree = world.tree.borrow();
            if stands_for(&tree, from, len, node) {
                return Ok(Moved {
                    len,
                    dropped: false,
                    made: None,
                });
            }
            let common = tree.common_ancestor(from, node);
            (tree.depth(common) as usize, tree.path_down(common, node))
        };
        let made = self.fill(lua, world, (table, record), keep, len, &path)?;
        Ok(Moved {
            len: keep + path.len(),
            dropped: keep < len,
            made,
        })
    }

    /// Drops the entries of a situation table after `keep` (of `len`) and appends a
    /// `{name, args}` for each node of `path` (`raw_lua::move_situation`: new, or one an
    /// earlier move made there, written over), the name being the string the lowering stored
    /// in the axiom table; the record of its entries when it made one.
    fn fill(
        &self,
        lua: &Lua,
        world: &World,
        (table, record): (&Table, Record<'_>),
        keep: usize,
        len: usize,
        path: &[NodeId],
    ) -> Result<Option<Table>> {
        // Copied out of the tree, so that no borrow of it is held while Lua runs (inline for
        // the few actions and arguments of a usual move).
        let mut shapes: SmallVec<[raw_lua::EntryShape; 4]> = SmallVec::with_capacity(path.len());
        let mut terms: SmallVec<[Term; 8]> = SmallVec::new();
        {
            let tree = world.tree.borrow();
            for n in path {
                let (action, args) = tree.action(*n);
                shapes.push((world.domain.actions[action as usize].name_value, args.len()));
                terms.extend_from_slice(args);
            }
        }
        let interner = world.interner.borrow();
        raw_lua::move_situation(
            lua,
            (table, &self.axioms, record),
            (keep, len),
            &shapes,
            &terms,
            &interner,
        )
        .map_err(host_error)
    }

    /// A pooled situation table moved to `node` and pinned; its index in the pool.
    pub(super) fn pin_situation(&self, lua: &Lua, world: &World, node: NodeId) -> Result<usize> {
        let index = {
            let mut sits = self.sits.borrow_mut();
            match sits.iter().position(|sit| sit.pinned == 0) {
                Some(i) => i,
                None => {
                    // Room for the situation to grow without the table being resized at
                    // every new length (each resize of its list part counts its keys).
                    let depth = world.tree.borrow().depth(node) as usize;
                    let table = lua
                        .create_table_with_capacity(depth.max(SIT_ROOM), 0)
                        .map_err(host_error)?;
                    sits.push(SitTable {
                        table,
                        node: crate::situation::ROOT,
                        len: 0,
                        pinned: 0,
                        dropped: false,
                        made: None,
                    });
                    sits.len() - 1
                }
            }
        };
        let (from, len) = {
            let mut sits = self.sits.borrow_mut();
            let sit = &mut sits[index];
            sit.pinned += 1;
            // Already there (the next witness of a `pi`, tried at the same node): nothing to
            // move.
            if stands_for(&world.tree.borrow(), sit.node, sit.len, node) {
                return Ok(index);
            }
            (sit.node, sit.len)
        };
        let moved = {
            // Borrowed while the move runs, which calls none of this host's methods but
            // `node_of` (from Lua code a garbage collection step runs, through `has_fval`),
            // which borrows the pool too.
            let sits = self.sits.borrow();
            let sit = &sits[index];
            let record = match &sit.made {
                Some(made) => Record::In(made),
                None if sit.dropped => Record::Make,
                None => Record::Skip,
            };
            self.move_table(lua, world, (&sit.table, record), from, len, node)?
        };
        let mut sits = self.sits.borrow_mut();
        let sit = &mut sits[index];
        sit.node = node;
        sit.len = moved.len;
        sit.dropped |= moved.dropped;
        if moved.made.is_some() {
            sit.made = moved.made;
        }
        Ok(index)
    }
}

/// Whether a table that stands for `from` with `len` entries holds the situation of `node`
/// already. A table moved off a dropped node (`forget_from`) still holds its entries, so the
/// node alone does not tell: its length must be the node's depth too.
fn stands_for(tree: &Tree, from: NodeId, len: usize, node: NodeId) -> bool {
    from == node && len == tree.depth(node) as usize
}
