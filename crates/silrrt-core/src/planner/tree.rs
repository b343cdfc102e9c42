//! A search tree: nodes with parents and costs-to-root, children as intrusive
//! linked lists (so rewiring never allocates), and a k-d tree for neighbours.

use super::nn::{KdTree, SearchScratch};
use crate::config::Config;
use crate::robot::Robot;
use std::cell::Cell;

/// "No node" in parent and child links.
pub const NO_NODE: u32 = u32::MAX;

/// The number of recent branch nodes a learned sampler sees (docs/protocol.md §5).
pub const CONTEXT_NODES: usize = 5;

/// One planner tree.
#[derive(Clone, Debug)]
pub struct Tree {
    nn: KdTree,
    parent: Vec<u32>,
    cost: Vec<f64>,
    first_child: Vec<u32>,
    next_sibling: Vec<u32>,
    newest: u32,
    stack: Vec<u32>,
    /// The last nearest-node answer, for the query that asks it again: a
    /// learned draw finds its nearest node to test the first step, and the
    /// extension towards it asks the same (the tree unchanged, the answer
    /// too).
    last_nearest: Cell<Option<NearestAnswer>>,
}

/// A nearest-node query and its answer on a tree of `len` nodes.
#[derive(Clone, Copy, Debug)]
struct NearestAnswer {
    q: Config,
    len: usize,
    found: (u32, f64),
}

impl Tree {
    /// A tree holding only `root`, with room for `capacity` nodes.
    pub fn new(robot: &Robot, root: Config, capacity: usize) -> Self {
        let capacity = capacity.max(1);
        let mut t = Tree {
            nn: KdTree::new(robot.coord_kinds(), robot.dims(), capacity),
            parent: Vec::with_capacity(capacity),
            cost: Vec::with_capacity(capacity),
            first_child: Vec::with_capacity(capacity),
            next_sibling: Vec::with_capacity(capacity),
            newest: 0,
            stack: Vec::with_capacity(64),
            last_nearest: Cell::new(None),
        };
        t.push(root, NO_NODE, 0.0);
        t
    }

    fn push(&mut self, q: Config, parent: u32, cost: f64) -> u32 {
        let id = self.nn.insert(q);
        self.parent.push(parent);
        self.cost.push(cost);
        self.first_child.push(NO_NODE);
        self.next_sibling.push(NO_NODE);
        if parent != NO_NODE {
            self.link_child(parent, id);
        }
        self.newest = id;
        id
    }

    fn link_child(&mut self, parent: u32, child: u32) {
        self.next_sibling[child as usize] = self.first_child[parent as usize];
        self.first_child[parent as usize] = child;
    }

    fn unlink_child(&mut self, parent: u32, child: u32) {
        let mut cur = self.first_child[parent as usize];
        if cur == child {
            self.first_child[parent as usize] = self.next_sibling[child as usize];
            return;
        }
        while cur != NO_NODE {
            let next = self.next_sibling[cur as usize];
            if next == child {
                self.next_sibling[cur as usize] = self.next_sibling[child as usize];
                return;
            }
            cur = next;
        }
    }

    /// Adds a node under `parent` with the given cost-to-root.
    pub fn add(&mut self, q: Config, parent: u32, cost: f64) -> u32 {
        self.push(q, parent, cost)
    }

    /// Moves `node` under `new_parent`, with cost-to-root `new_cost`, and
    /// updates the costs of all its descendants.
    pub fn rewire(&mut self, node: u32, new_parent: u32, new_cost: f64) {
        let old = self.parent[node as usize];
        if old != NO_NODE {
            self.unlink_child(old, node);
        }
        self.parent[node as usize] = new_parent;
        self.link_child(new_parent, node);
        let delta = new_cost - self.cost[node as usize];
        self.cost[node as usize] = new_cost;
        let mut stack = std::mem::take(&mut self.stack);
        stack.clear();
        let mut c = self.first_child[node as usize];
        while c != NO_NODE {
            stack.push(c);
            c = self.next_sibling[c as usize];
        }
        while let Some(n) = stack.pop() {
            self.cost[n as usize] += delta;
            let mut c = self.first_child[n as usize];
            while c != NO_NODE {
                stack.push(c);
                c = self.next_sibling[c as usize];
            }
        }
        self.stack = stack;
    }

    /// The number of nodes.
    pub fn len(&self) -> usize {
        self.parent.len()
    }

    /// Always false: a tree has its root.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The configuration of a node.
    pub fn config(&self, i: u32) -> &Config {
        self.nn.point(i)
    }

    /// The parent of a node (`NO_NODE` for the root).
    pub fn parent(&self, i: u32) -> u32 {
        self.parent[i as usize]
    }

    /// The cost-to-root of a node.
    pub fn cost(&self, i: u32) -> f64 {
        self.cost[i as usize]
    }

    /// The most recently added node.
    pub fn newest(&self) -> u32 {
        self.newest
    }

    /// The nearest node and its distance.
    pub fn nearest(&mut self, q: &Config) -> (u32, f64) {
        if let Some(found) = self.answered(q) {
            return found;
        }
        let (i, d2) = self.nn.nearest(q).unwrap_or((0, 0.0));
        self.remember(q, (i, d2.sqrt()))
    }

    /// [`nearest`](Self::nearest) for a reader that holds the tree shared,
    /// with its own search buffers: the same node (see
    /// [`KdTree::nearest_shared`]).
    pub fn nearest_shared(&self, q: &Config, scratch: &mut SearchScratch) -> (u32, f64) {
        if let Some(found) = self.answered(q) {
            return found;
        }
        let (i, d2) = self.nn.nearest_shared(q, scratch).unwrap_or((0, 0.0));
        self.remember(q, (i, d2.sqrt()))
    }

    /// The remembered answer, when `q` is the last query and no node came since.
    fn answered(&self, q: &Config) -> Option<(u32, f64)> {
        self.last_nearest
            .get()
            .filter(|a| a.len == self.len() && a.q == *q)
            .map(|a| a.found)
    }

    fn remember(&self, q: &Config, found: (u32, f64)) -> (u32, f64) {
        self.last_nearest.set(Some(NearestAnswer {
            q: *q,
            len: self.len(),
            found,
        }));
        found
    }

    /// The `k` nearest nodes as (squared distance, node), closest first.
    pub fn k_nearest(&mut self, q: &Config, k: usize, out: &mut Vec<(f64, u32)>) {
        self.nn.k_nearest(q, k, out);
    }

    /// The configurations from the root to `node`, root first.
    pub fn branch(&self, node: u32) -> Vec<Config> {
        let mut out = Vec::new();
        let mut n = node;
        while n != NO_NODE {
            out.push(*self.config(n));
            n = self.parent(n);
        }
        out.reverse();
        out
    }

    /// The last (up to) [`CONTEXT_NODES`] nodes of the branch from the root to
    /// the newest node, root side first. Returns how many were written.
    pub fn recent_branch(&self, out: &mut [Config; CONTEXT_NODES]) -> usize {
        let mut n = self.newest;
        let mut len = 0;
        while n != NO_NODE && len < CONTEXT_NODES {
            out[len] = *self.config(n);
            len += 1;
            n = self.parent(n);
        }
        out[..len].reverse();
        len
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f64) -> Config {
        Config::from_slice(&[x, 0.0]).unwrap()
    }

    #[test]
    fn rewire_propagates_costs_to_descendants() {
        let r = Robot::Point2d;
        let mut t = Tree::new(&r, c(0.0), 8);
        let a = t.add(c(1.0), 0, 1.0);
        let b = t.add(c(5.0), a, 10.0);
        let d = t.add(c(6.0), b, 11.0);
        let e = t.add(c(7.0), d, 12.0);
        t.rewire(b, 0, 5.0);
        assert_eq!(t.parent(b), 0);
        assert_eq!(t.cost(b), 5.0);
        assert_eq!(t.cost(d), 6.0);
        assert_eq!(t.cost(e), 7.0);
        assert_eq!(t.branch(e).len(), 4);
        // a no longer lists b as a child: rewiring a again leaves b alone.
        t.rewire(a, 0, 0.5);
        assert_eq!(t.cost(b), 5.0);
    }

    #[test]
    fn recent_branch_is_root_side_first() {
        let r = Robot::Point2d;
        let mut t = Tree::new(&r, c(0.0), 8);
        let mut buf = [c(0.0); CONTEXT_NODES];
        assert_eq!(t.recent_branch(&mut buf), 1);
        let mut p = 0;
        for i in 1..8 {
            p = t.add(c(i as f64), p, i as f64);
        }
        assert_eq!(t.recent_branch(&mut buf), 5);
        let xs: Vec<f64> = buf.iter().map(|q| q[0]).collect();
        assert_eq!(xs, vec![3.0, 4.0, 5.0, 6.0, 7.0]);
    }
}
