//! Rebuilding a search's state from its event log, for drawing and recording.
//!
//! The renderer and the recorder never see a planner: they see a
//! [`SearchSnapshot`], the trees as they stood after some number of samples.

use super::events::{Gaussian, SearchEvent, TreeSide};
use crate::config::Config;

/// One tree as parent links; node 0 is the root.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TreeSnapshot {
    /// Node configurations, by node index.
    pub configs: Vec<Config>,
    /// Parent of each node (`u32::MAX` for the root).
    pub parents: Vec<u32>,
}

impl TreeSnapshot {
    fn rooted(root: Config) -> Self {
        TreeSnapshot {
            configs: vec![root],
            parents: vec![u32::MAX],
        }
    }

    /// The (parent, child) configuration pairs, one per non-root node.
    pub fn edges(&self) -> impl Iterator<Item = (&Config, &Config)> + '_ {
        self.parents
            .iter()
            .zip(&self.configs)
            .filter(|(p, _)| **p != u32::MAX)
            .filter_map(|(p, c)| self.configs.get(*p as usize).map(|pc| (pc, c)))
    }

    /// Number of nodes, the root included.
    pub fn len(&self) -> usize {
        self.configs.len()
    }

    /// Whether the tree has no nodes at all.
    pub fn is_empty(&self) -> bool {
        self.configs.is_empty()
    }
}

/// The most recent draw from the sampler.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LastSample {
    /// The tree that drew it.
    pub tree: TreeSide,
    /// The drawn configuration.
    pub config: Config,
    /// The learned sampler's Gaussian, if any.
    pub gaussian: Option<Gaussian>,
    /// Whether its extension added a node.
    pub accepted: bool,
}

/// The state of a search after a prefix of its event log.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchSnapshot {
    /// The forward tree (rooted at the start).
    pub forward: TreeSnapshot,
    /// The backward tree (rooted at the goal); only its root for single-tree planners.
    pub backward: TreeSnapshot,
    /// The latest sample, if any.
    pub last_sample: Option<LastSample>,
    /// Samples drawn so far.
    pub samples: u32,
    /// Best solution cost so far.
    pub best_cost: Option<f64>,
}

impl SearchSnapshot {
    /// A search that has not drawn anything yet.
    pub fn new(start: Config, goal: Config) -> Self {
        SearchSnapshot {
            forward: TreeSnapshot::rooted(start),
            backward: TreeSnapshot::rooted(goal),
            last_sample: None,
            samples: 0,
            best_cost: None,
        }
    }

    /// The tree on `side`.
    pub fn tree(&self, side: TreeSide) -> &TreeSnapshot {
        match side {
            TreeSide::Forward => &self.forward,
            TreeSide::Backward => &self.backward,
        }
    }

    fn tree_mut(&mut self, side: TreeSide) -> &mut TreeSnapshot {
        match side {
            TreeSide::Forward => &mut self.forward,
            TreeSide::Backward => &mut self.backward,
        }
    }

    /// Applies one event.
    pub fn apply(&mut self, event: &SearchEvent) {
        match event {
            SearchEvent::Sample {
                sample,
                tree,
                config,
                gaussian,
                accepted,
            } => {
                self.samples = sample + 1;
                self.last_sample = Some(LastSample {
                    tree: *tree,
                    config: *config,
                    gaussian: *gaussian,
                    accepted: *accepted,
                });
            }
            SearchEvent::NodeAdded {
                tree,
                parent,
                config,
                ..
            } => {
                let t = self.tree_mut(*tree);
                t.configs.push(*config);
                t.parents.push(*parent);
            }
            SearchEvent::Rewired {
                tree,
                node,
                new_parent,
                ..
            } => {
                if let Some(p) = self.tree_mut(*tree).parents.get_mut(*node as usize) {
                    *p = *new_parent;
                }
            }
            SearchEvent::Connected { .. } => {}
            SearchEvent::Solution { cost, .. } => {
                self.best_cost = Some(self.best_cost.map_or(*cost, |c| c.min(*cost)));
            }
        }
    }

    /// The snapshot after the whole log.
    pub fn after_all(start: Config, goal: Config, events: &[SearchEvent]) -> Self {
        let mut s = SearchSnapshot::new(start, goal);
        for e in events {
            s.apply(e);
        }
        s
    }
}

/// Snapshots of a search every `every` samples (and once at the end), each
/// taken after all events of its last sample.
pub fn snapshots_every(
    start: Config,
    goal: Config,
    events: &[SearchEvent],
    every: u32,
) -> Vec<SearchSnapshot> {
    let every = every.max(1);
    let mut out = Vec::new();
    let mut s = SearchSnapshot::new(start, goal);
    for (i, e) in events.iter().enumerate() {
        s.apply(e);
        // A sample's events end where the next sample begins.
        let next_is_sample = events
            .get(i + 1)
            .is_none_or(|n| matches!(n, SearchEvent::Sample { .. }));
        if next_is_sample && s.samples > 0 && s.samples.is_multiple_of(every) {
            out.push(s.clone());
        }
    }
    if out.last().is_none_or(|l| l.samples != s.samples) {
        out.push(s);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f64, y: f64) -> Config {
        Config::from_slice(&[x, y]).unwrap()
    }

    fn sample(n: u32, tree: TreeSide) -> SearchEvent {
        SearchEvent::Sample {
            sample: n,
            tree,
            config: c(n as f64, 0.0),
            gaussian: None,
            accepted: true,
        }
    }

    fn added(tree: TreeSide, node: u32, parent: u32, x: f64) -> SearchEvent {
        SearchEvent::NodeAdded {
            tree,
            node,
            parent,
            config: c(x, 1.0),
            cost: 0.0,
        }
    }

    #[test]
    fn replays_nodes_rewires_and_solutions() {
        let ev = vec![
            sample(0, TreeSide::Forward),
            added(TreeSide::Forward, 1, 0, 1.0),
            sample(1, TreeSide::Backward),
            added(TreeSide::Backward, 1, 0, 2.0),
            sample(2, TreeSide::Forward),
            added(TreeSide::Forward, 2, 1, 3.0),
            SearchEvent::Rewired {
                tree: TreeSide::Forward,
                node: 2,
                old_parent: 1,
                new_parent: 0,
            },
            SearchEvent::Solution {
                cost: 5.0,
                samples: 3,
            },
        ];
        let s = SearchSnapshot::after_all(c(0.0, 0.0), c(9.0, 9.0), &ev);
        assert_eq!(s.samples, 3);
        assert_eq!(s.forward.parents, vec![u32::MAX, 0, 0]);
        assert_eq!(s.backward.len(), 2);
        assert_eq!(s.forward.edges().count(), 2);
        assert_eq!(s.best_cost, Some(5.0));
        assert_eq!(s.last_sample.unwrap().tree, TreeSide::Forward);
    }

    #[test]
    fn snapshots_fall_on_sample_boundaries() {
        let mut ev = Vec::new();
        for n in 0..7u32 {
            ev.push(sample(n, TreeSide::Forward));
            ev.push(added(TreeSide::Forward, n + 1, n, n as f64));
        }
        let snaps = snapshots_every(c(0.0, 0.0), c(9.0, 9.0), &ev, 3);
        let counts: Vec<u32> = snaps.iter().map(|s| s.samples).collect();
        assert_eq!(counts, vec![3, 6, 7]);
        // Each snapshot includes the node its last sample added.
        assert_eq!(snaps[0].forward.len(), 4);
        assert_eq!(snaps[2].forward.len(), 8);
    }
}
