//! Situations as one shared tree: each node is its parent plus the action performed there.
//!
//! In: the actions of the `s` a call was given, then every action the search performs.
//! Out: node ids that the search, the fluent store and the host's situation tables move
//! between, and the action history of a node, oldest first. Invariant: node 0 is S0, a
//! node's parent has a smaller id and depth one less, and a node is never changed (branches
//! of the search share their common prefix). The search drops the nodes made after a choice
//! point when it backtracks to it ([`Tree::truncate`]): ids past the kept ones are then
//! given again, so a node is also known by its [`Tree::serial`], which never is.

use crate::ast::ActionId;
use crate::term::Term;

pub type NodeId = u32;

/// A list of nodes, such as a path down the tree: a search moves by a few nodes at a time,
/// so the first few are held inline, without a heap allocation.
pub type Path = smallvec::SmallVec<[NodeId; 8]>;

pub const ROOT: NodeId = 0;

/// A node's arguments are `terms[args..]` of its tree, up to where the next node's start:
/// one list for every node's arguments, in the order of the nodes, where a list per node
/// took an allocation each (a long execution keeps every node: elevator(10000) has 40 002).
/// 24 bytes: `args` is a `u32` (4 billion terms would be 64 GiB, far past any memory this
/// runs in) so that the serial costs no more than the argument count it replaced.
#[derive(Debug)]
struct Node {
    parent: NodeId,
    depth: u32,
    action: ActionId,
    args: u32,
    serial: u64,
}

#[derive(Debug)]
pub struct Tree {
    nodes: Vec<Node>,
    terms: Vec<Term>,
    /// The serial of the next node made.
    next_serial: u64,
}

/// The room a new tree starts with: a robot's call (the paper's elevator: 11 nodes) fits
/// without the lists growing (each growth is an allocation and a copy).
const START_NODES: usize = 16;

impl Default for Tree {
    fn default() -> Tree {
        let mut nodes = Vec::with_capacity(START_NODES);
        nodes.push(Node {
            parent: ROOT,
            depth: 0,
            action: 0,
            args: 0,
            serial: 0,
        });
        Tree {
            nodes,
            terms: Vec::with_capacity(START_NODES),
            next_serial: 1,
        }
    }
}

impl Tree {
    /// The situation `do(action(args), parent)`, as a new node. (`args` has at most 200
    /// terms: SPEC §15 rule 4.)
    pub fn child(&mut self, parent: NodeId, action: ActionId, args: &[Term]) -> NodeId {
        let depth = self.nodes[parent as usize].depth + 1;
        let start = self.terms.len() as u32;
        self.terms.extend_from_slice(args);
        self.nodes.push(Node {
            parent,
            depth,
            action,
            args: start,
            serial: self.next_serial,
        });
        self.next_serial += 1;
        (self.nodes.len() - 1) as NodeId
    }

    /// Makes this tree a new one (only the root; the next serial 1), keeping its room.
    pub fn reset(&mut self) {
        self.nodes.truncate(1);
        self.terms.clear();
        self.next_serial = 1;
    }

    /// How many nodes the tree has room for without growing.
    pub fn room(&self) -> usize {
        self.nodes.capacity()
    }

    /// How many nodes there are: ids `0..node_count()`.
    pub fn node_count(&self) -> u32 {
        self.nodes.len() as u32
    }

    /// Drops every node from id `len` on (at least the root stays). The caller moves what
    /// stands for such a node to an ancestor that stays first ([`Tree::kept_ancestor`]).
    pub fn truncate(&mut self, len: u32) {
        let len = len.max(1) as usize;
        if let Some(first_dropped) = self.nodes.get(len) {
            self.terms.truncate(first_dropped.args as usize);
            self.nodes.truncate(len);
        }
    }

    /// The deepest ancestor of `node` (or `node` itself) whose id is below `len`: what it
    /// shares with every node that stays when the tree is truncated to `len`.
    pub fn kept_ancestor(&self, mut node: NodeId, len: u32) -> NodeId {
        while node >= len.max(1) {
            node = self.parent(node);
        }
        node
    }

    /// A number that names `node` for the life of the tree: unlike ids, serials are never
    /// given twice.
    pub fn serial(&self, node: NodeId) -> u64 {
        self.nodes[node as usize].serial
    }

    pub fn depth(&self, node: NodeId) -> u32 {
        self.nodes[node as usize].depth
    }

    pub fn parent(&self, node: NodeId) -> NodeId {
        self.nodes[node as usize].parent
    }

    /// The action performed to reach `node` (not meaningful for the root).
    pub fn action(&self, node: NodeId) -> (ActionId, &[Term]) {
        let n = &self.nodes[node as usize];
        let end = self
            .nodes
            .get(node as usize + 1)
            .map_or(self.terms.len(), |next| next.args as usize);
        (n.action, &self.terms[n.args as usize..end])
    }

    /// The ancestor of `node` at `depth` (at most the node's own depth).
    pub fn ancestor_at(&self, mut node: NodeId, depth: u32) -> NodeId {
        while self.depth(node) > depth {
            node = self.parent(node);
        }
        node
    }

    /// Whether `a` is `b` or one of its ancestors.
    pub fn is_ancestor(&self, a: NodeId, b: NodeId) -> bool {
        self.depth(a) <= self.depth(b) && self.ancestor_at(b, self.depth(a)) == a
    }

    /// The deepest common ancestor of two nodes.
    pub fn common_ancestor(&self, a: NodeId, b: NodeId) -> NodeId {
        let depth = self.depth(a).min(self.depth(b));
        let (mut a, mut b) = (self.ancestor_at(a, depth), self.ancestor_at(b, depth));
        while a != b {
            a = self.parent(a);
            b = self.parent(b);
        }
        a
    }

    /// The nodes strictly below `top` down to `bottom`, top first. `top` must be an
    /// ancestor of `bottom` (or `bottom` itself, giving nothing).
    pub fn path_down(&self, top: NodeId, bottom: NodeId) -> Path {
        let mut path = Path::with_capacity((self.depth(bottom) - self.depth(top)) as usize);
        let mut node = bottom;
        while node != top {
            path.push(node);
            node = self.parent(node);
        }
        path.reverse();
        path
    }

    /// The history of `node`: its non-root ancestors and itself, oldest first.
    pub fn history(&self, node: NodeId) -> Path {
        self.path_down(ROOT, node)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn common_ancestor_of_two_branches() {
        let mut tree = Tree::default();
        let a = tree.child(ROOT, 0, &[]);
        let b = tree.child(a, 0, &[Term::Int(2)]);
        let c = tree.child(a, 1, &[Term::Int(3), Term::Bool(true)]);
        assert_eq!(tree.common_ancestor(b, c), a);
        assert_eq!(tree.path_down(ROOT, b).as_slice(), [a, b]);
        assert_eq!(tree.history(c).as_slice(), [a, c]);
        assert!(tree.is_ancestor(a, c) && tree.is_ancestor(c, c) && tree.is_ancestor(ROOT, b));
        assert!(!tree.is_ancestor(b, c) && !tree.is_ancestor(c, a));
        assert_eq!(tree.action(a), (0, &[][..]));
        assert_eq!(tree.action(b), (0, &[Term::Int(2)][..]));
        assert_eq!(tree.action(c), (1, &[Term::Int(3), Term::Bool(true)][..]));
    }

    #[test]
    fn a_node_takes_24_bytes() {
        // A long execution keeps one per action: elevator(10000) peaks near its 32 MiB goal.
        assert_eq!(std::mem::size_of::<Node>(), 24);
    }

    #[test]
    fn truncating_drops_the_later_nodes_and_their_terms() {
        let mut tree = Tree::default();
        let a = tree.child(ROOT, 0, &[Term::Int(1)]);
        let b = tree.child(a, 0, &[Term::Int(2)]);
        let c = tree.child(b, 1, &[Term::Int(3), Term::Int(4)]);
        let (serial_b, serial_c) = (tree.serial(b), tree.serial(c));
        assert_eq!(tree.kept_ancestor(c, b), a);
        assert_eq!(tree.kept_ancestor(a, b), a);
        tree.truncate(b);
        assert_eq!(tree.node_count(), 2);
        assert_eq!(tree.terms.len(), 1);
        // The id of b is given again, to a node with another serial and its own arguments.
        let d = tree.child(a, 1, &[Term::Int(5)]);
        assert_eq!(d, b);
        assert!(tree.serial(d) != serial_b && tree.serial(d) != serial_c);
        assert_eq!(tree.action(d), (1, &[Term::Int(5)][..]));
        assert_eq!(tree.history(d).as_slice(), [a, d]);
        tree.truncate(0);
        assert_eq!(tree.node_count(), 1, "the root stays");
    }
}
