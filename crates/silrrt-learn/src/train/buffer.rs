//! A fixed-size buffer of solved paths, oldest out first, indexed by
//! workspace so that a batch can share one encoded cloud among several paths.
//! Supervised training fills it with the demonstrations; WSIL keeps adding
//! the paths it collects.

use serde::{Deserialize, Serialize};
use silrrt_core::config::Config;
use std::collections::VecDeque;

/// Which planner found a buffered path. WSIL's estimator predicts the cost
/// of SIL-RRT*'s paths, so it can leave out the plain-RRT episodes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PathSource {
    /// A demonstration (RRT*, docs/protocol.md §2). Checkpoints written before
    /// sources were kept read as demonstrations.
    #[default]
    Demo,
    /// A plain-RRT episode (WSIL's ε-greedy branch).
    Rrt,
    /// A SIL-RRT* episode.
    SilRrtStar,
}

/// One path and where it was found.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BufferedPath {
    /// The workspace (index into the training clouds).
    pub workspace: usize,
    /// Start to goal.
    pub path: Vec<Config>,
    /// Its cost (sum of `d`).
    pub cost: f64,
    /// The planner that found it.
    #[serde(default)]
    pub source: PathSource,
}

/// A FIFO of paths with at most `capacity` entries.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PathBuffer {
    capacity: usize,
    entries: VecDeque<BufferedPath>,
    /// Id of `entries[0]`; ids grow by one per push.
    front_id: u64,
    /// Ids of each workspace's entries, oldest first.
    by_workspace: Vec<VecDeque<u64>>,
}

impl PathBuffer {
    /// An empty buffer over `workspaces` workspaces.
    pub fn new(capacity: usize, workspaces: usize) -> Self {
        PathBuffer {
            capacity: capacity.max(1),
            entries: VecDeque::new(),
            front_id: 0,
            by_workspace: vec![VecDeque::new(); workspaces],
        }
    }

    /// Adds a path, dropping and returning the oldest one when full. Paths
    /// of an unknown workspace or with fewer than two waypoints are refused
    /// (returned as is).
    pub fn push(&mut self, p: BufferedPath) -> Option<BufferedPath> {
        if p.workspace >= self.by_workspace.len() || p.path.len() < 2 {
            return Some(p);
        }
        let evicted = if self.entries.len() == self.capacity {
            self.entries.pop_front().inspect(|old| {
                self.by_workspace[old.workspace].pop_front();
                self.front_id += 1;
            })
        } else {
            None
        };
        let id = self.front_id + self.entries.len() as u64;
        self.by_workspace[p.workspace].push_back(id);
        self.entries.push_back(p);
        evicted
    }

    /// Entries held.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether the buffer is empty.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// The most entries it holds.
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// All entries, oldest first.
    pub fn iter(&self) -> impl Iterator<Item = &BufferedPath> + '_ {
        self.entries.iter()
    }

    /// Entries of workspace `ws`.
    pub fn count_in(&self, ws: usize) -> usize {
        self.by_workspace.get(ws).map_or(0, |v| v.len())
    }

    /// The `j`-th entry (oldest first) of workspace `ws`.
    pub fn get(&self, ws: usize, j: usize) -> Option<&BufferedPath> {
        let id = *self.by_workspace.get(ws)?.get(j)?;
        self.entries.get((id - self.front_id) as usize)
    }

    /// Workspaces that hold at least one entry, in index order.
    pub fn active_workspaces(&self) -> Vec<usize> {
        (0..self.by_workspace.len())
            .filter(|&w| !self.by_workspace[w].is_empty())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(ws: usize, cost: f64) -> BufferedPath {
        let a = Config::from_slice(&[0.0, 0.0]).unwrap();
        BufferedPath {
            workspace: ws,
            path: vec![a, a],
            cost,
            source: PathSource::Demo,
        }
    }

    #[test]
    fn holds_at_most_capacity_and_drops_the_oldest() {
        let mut b = PathBuffer::new(3, 2);
        assert!(b.push(p(0, 1.0)).is_none());
        assert!(b.push(p(1, 2.0)).is_none());
        assert!(b.push(p(0, 3.0)).is_none());
        assert_eq!(b.len(), 3);
        let out = b.push(p(1, 4.0)).unwrap();
        assert_eq!(out.cost, 1.0, "the oldest leaves first");
        assert_eq!(b.len(), 3);
        let costs: Vec<f64> = b.iter().map(|e| e.cost).collect();
        assert_eq!(costs, vec![2.0, 3.0, 4.0]);
        assert_eq!(b.count_in(0), 1);
        assert_eq!(b.get(0, 0).unwrap().cost, 3.0);
        assert_eq!(b.get(1, 1).unwrap().cost, 4.0);
        assert_eq!(b.push(p(1, 5.0)).unwrap().cost, 2.0);
        assert_eq!(b.push(p(1, 6.0)).unwrap().cost, 3.0);
        assert_eq!(b.active_workspaces(), vec![1]);
        assert!(b.get(0, 0).is_none());
    }

    #[test]
    fn refuses_paths_it_cannot_train_on() {
        let mut b = PathBuffer::new(3, 1);
        assert!(b.push(p(5, 1.0)).is_some());
        let mut short = p(0, 1.0);
        short.path.truncate(1);
        assert!(b.push(short).is_some());
        assert!(b.is_empty());
    }
}
