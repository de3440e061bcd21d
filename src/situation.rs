//! Situations as one shared tree: each node is its parent plus the action performed there.
//!
//! In: the actions of the `s` a call was given, then every action the search performs.
//! Out: node ids that the search, the fluent store and the host's situation tables move
//! between, and the action history of a node, oldest first. Invariant: node 0 is S0, a
//! node's parent has a smaller id and depth one less, and nodes are never changed or freed
//! while the tree lives (branches of the search share their common prefix).

use crate::ast::ActionId;
use crate::term::Term;

pub type NodeId = u32;

pub const ROOT: NodeId = 0;

/// A node's arguments are `terms[args..args + n_args]` of its tree: one list for every
/// node's arguments, where a list per node took an allocation each (a long execution keeps
/// every node: elevator(10000) has 40 002).
#[derive(Debug)]
struct Node {
    parent: NodeId,
    depth: u32,
    action: ActionId,
    args: usize,
    n_args: u32,
}

#[derive(Debug)]
pub struct Tree {
    nodes: Vec<Node>,
    terms: Vec<Term>,
}

impl Default for Tree {
    fn default() -> Tree {
        Tree {
            nodes: vec![Node {
                parent: ROOT,
                depth: 0,
                action: 0,
                args: 0,
                n_args: 0,
            }],
            terms: Vec::new(),
        }
    }
}

impl Tree {
    /// The situation `do(action(args), parent)`, as a new node. (`args` has at most 200
    /// terms: SPEC §15 rule 4.)
    pub fn child(&mut self, parent: NodeId, action: ActionId, args: &[Term]) -> NodeId {
        let depth = self.nodes[parent as usize].depth + 1;
        let start = self.terms.len();
        self.terms.extend_from_slice(args);
        self.nodes.push(Node {
            parent,
            depth,
            action,
            args: start,
            n_args: args.len() as u32,
        });
        (self.nodes.len() - 1) as NodeId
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
        (n.action, &self.terms[n.args..n.args + n.n_args as usize])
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
    pub fn path_down(&self, top: NodeId, bottom: NodeId) -> Vec<NodeId> {
        let mut path = Vec::with_capacity((self.depth(bottom) - self.depth(top)) as usize);
        let mut node = bottom;
        while node != top {
            path.push(node);
            node = self.parent(node);
        }
        path.reverse();
        path
    }

    /// The history of `node`: its non-root ancestors and itself, oldest first.
    pub fn history(&self, node: NodeId) -> Vec<NodeId> {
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
        assert_eq!(tree.path_down(ROOT, b), vec![a, b]);
        assert_eq!(tree.history(c), vec![a, c]);
        assert!(tree.is_ancestor(a, c) && tree.is_ancestor(c, c) && tree.is_ancestor(ROOT, b));
        assert!(!tree.is_ancestor(b, c) && !tree.is_ancestor(c, a));
        assert_eq!(tree.action(a), (0, &[][..]));
        assert_eq!(tree.action(b), (0, &[Term::Int(2)][..]));
        assert_eq!(tree.action(c), (1, &[Term::Int(3), Term::Bool(true)][..]));
    }
}
