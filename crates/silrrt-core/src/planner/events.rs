//! The event log of a search: what the renderer and the recorder replay.

use crate::config::Config;
use serde::{Deserialize, Serialize};

/// Which tree an event belongs to. Single-tree planners use `Forward`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TreeSide {
    /// The tree rooted at the start.
    Forward,
    /// The tree rooted at the goal.
    Backward,
}

impl TreeSide {
    /// The other tree.
    pub fn other(self) -> TreeSide {
        match self {
            TreeSide::Forward => TreeSide::Backward,
            TreeSide::Backward => TreeSide::Forward,
        }
    }
}

/// A diagonal Gaussian that a learned sampler drew from.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gaussian {
    /// The mean configuration.
    pub mean: Config,
    /// The standard deviation per coordinate.
    pub std: Config,
}

/// One thing that happened during a search.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum SearchEvent {
    /// The sampler was drawn from.
    Sample {
        /// 0-based sample number.
        sample: u32,
        /// The tree being extended.
        tree: TreeSide,
        /// The drawn configuration.
        config: Config,
        /// The distribution it came from, for a learned sampler.
        gaussian: Option<Gaussian>,
        /// Whether the extension towards it added a node.
        accepted: bool,
    },
    /// A node joined a tree.
    NodeAdded {
        /// The tree.
        tree: TreeSide,
        /// The node's index in its tree.
        node: u32,
        /// Its parent's index.
        parent: u32,
        /// Its configuration.
        config: Config,
        /// Its cost-to-root when added.
        cost: f64,
    },
    /// RRT* rewiring moved a node under a new parent.
    Rewired {
        /// The tree.
        tree: TreeSide,
        /// The node.
        node: u32,
        /// Its parent before.
        old_parent: u32,
        /// Its parent now.
        new_parent: u32,
    },
    /// The two trees were joined by an edge.
    Connected {
        /// The node in the forward tree.
        forward_node: u32,
        /// The node in the backward tree.
        backward_node: u32,
        /// The cost of the path through this edge when found.
        cost: f64,
    },
    /// A solution was found or improved.
    Solution {
        /// Its cost.
        cost: f64,
        /// Samples drawn when it was found.
        samples: u32,
    },
}

/// An event log that costs nothing when disabled.
#[derive(Clone, Debug, Default)]
pub struct EventLog {
    enabled: bool,
    events: Vec<SearchEvent>,
}

impl EventLog {
    /// A log that records only when `enabled`.
    pub fn new(enabled: bool) -> Self {
        EventLog {
            enabled,
            events: Vec::new(),
        }
    }

    /// Records the event built by `f`, if enabled.
    #[inline]
    pub fn push(&mut self, f: impl FnOnce() -> SearchEvent) {
        if self.enabled {
            self.events.push(f());
        }
    }

    /// Marks the most recent `Sample` event as accepted.
    pub fn accept_last_sample(&mut self) {
        if !self.enabled {
            return;
        }
        if let Some(SearchEvent::Sample { accepted, .. }) = self
            .events
            .iter_mut()
            .rev()
            .find(|e| matches!(e, SearchEvent::Sample { .. }))
        {
            *accepted = true;
        }
    }

    /// The recorded events.
    pub fn into_events(self) -> Vec<SearchEvent> {
        self.events
    }
}
