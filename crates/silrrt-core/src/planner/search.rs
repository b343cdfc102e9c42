//! The state and tree operations shared by every planner: extension with and
//! without RRT* rewiring, and the greedy connection of two trees.

use super::events::{EventLog, SearchEvent, TreeSide};
use super::sampler::{PlanRng, Sample, SampleRequest, Sampler};
use super::tree::{CONTEXT_NODES, Tree};
use super::{PlanOutcome, PlanSettings, path_cost, rewire_k};
use crate::config::Config;
use crate::robot::{CollisionChecker, Robot};
use crate::scene::Scene;
use rand::SeedableRng;
use std::time::Instant;

/// Trees reserve room for at most this many nodes up front and grow past it
/// when they must. Most plans end with a few dozen nodes; reserving for the
/// cap (up to 65 536 nodes, 5 MB a tree) cost a fresh mapping and its page
/// faults per plan, about a tenth of a 3D RRT-Connect plan
/// (`cargo bench --bench core -- first_solution`).
const MAX_PREALLOCATED_NODES: usize = 1 << 10;

/// Per-plan state: checker, generator, log, counters and scratch buffers.
pub(crate) struct Search<'s> {
    pub scene: &'s Scene,
    pub robot: Robot,
    pub settings: &'s PlanSettings,
    /// The largest extension: the settings' step size, else the scene's.
    pub step: f64,
    pub checker: CollisionChecker<'s>,
    pub rng: PlanRng,
    pub log: EventLog,
    pub samples: usize,
    /// (ms since the plan started, best cost) at each improvement.
    progress: Vec<(f64, f64)>,
    started: Instant,
    near: Vec<(f64, u32)>,
    order: Vec<(f64, u32)>,
    branch: [Config; CONTEXT_NODES],
}

impl<'s> Search<'s> {
    pub fn new(scene: &'s Scene, settings: &'s PlanSettings) -> Self {
        Search {
            scene,
            robot: scene.robot,
            settings,
            step: settings.step_size.unwrap_or(scene.step_size),
            checker: scene.checker(),
            rng: PlanRng::seed_from_u64(settings.seed),
            log: EventLog::new(settings.record_events),
            samples: 0,
            progress: Vec::new(),
            started: Instant::now(),
            near: Vec::with_capacity(64),
            order: Vec::with_capacity(64),
            branch: [scene.start; CONTEXT_NODES],
        }
    }

    /// A tree rooted at `root`, sized for the sample cap (up to a bound, so
    /// that a huge cap does not reserve memory it may never use).
    pub fn tree(&self, root: Config) -> Tree {
        let capacity = self
            .settings
            .max_samples
            .saturating_mul(2)
            .saturating_add(16);
        Tree::new(&self.robot, root, capacity.min(MAX_PREALLOCATED_NODES))
    }

    /// Whether the plan may draw another sample: it is under its sample cap
    /// and, when it has one, its time limit.
    pub fn may_draw(&self) -> bool {
        self.samples < self.settings.max_samples
            && self
                .settings
                .time_limit
                .is_none_or(|limit| self.started.elapsed() < limit)
    }

    /// Draws one sample for `tree`, counting it and logging it.
    pub fn draw(
        &mut self,
        sampler: &mut dyn Sampler,
        tree: &Tree,
        side: TreeSide,
        target: &Config,
    ) -> Sample {
        let len = tree.recent_branch(&mut self.branch);
        let request = SampleRequest {
            scene: self.scene,
            side,
            target,
            branch: &self.branch[..len],
            fallback: self.settings.fallback,
            step_size: self.step,
            tree: Some(tree),
        };
        let mut s = sampler.sample(&request, &mut self.rng);
        self.checker.count_checks(s.checks);
        self.checker.take_proven(s.proven);
        s.config = self.robot.normalize(&s.config);
        let index = self.samples as u32;
        self.samples += 1;
        self.log.push(|| SearchEvent::Sample {
            sample: index,
            tree: side,
            config: s.config,
            gaussian: s.gaussian,
            accepted: false,
        });
        s
    }

    /// Extends `tree` one step towards `target`: steer from the nearest node,
    /// check the new configuration and the motion, then add it — with RRT*
    /// parent choice and rewiring when `star`. Returns the new node.
    pub fn extend(
        &mut self,
        tree: &mut Tree,
        side: TreeSide,
        target: &Config,
        star: bool,
    ) -> Option<u32> {
        let (nearest, _) = tree.nearest(target);
        let q = self.robot.steer(tree.config(nearest), target, self.step);
        self.add_from(tree, side, nearest, q, star)
    }

    /// Like [`extend`](Self::extend), then up to `steps − 1` more steps
    /// from the new node towards `target`, each added as a node, stopping
    /// at the first that is blocked or when `target` is reached. Returns the
    /// last node added.
    pub fn extend_steps(
        &mut self,
        tree: &mut Tree,
        side: TreeSide,
        target: &Config,
        star: bool,
        steps: usize,
    ) -> Option<u32> {
        let mut last = self.extend(tree, side, target, star)?;
        for _ in 1..steps {
            let at = *tree.config(last);
            if self.robot.distance(&at, target) <= 1e-12 {
                break;
            }
            let next = self.robot.steer(&at, target, self.step);
            match self.add_from(tree, side, last, next, star) {
                Some(n) => last = n,
                None => break,
            }
        }
        Some(last)
    }

    /// Adds `q` to `tree` if it is valid and reachable from node `from`
    /// (checked first, as OMPL does); with `star`, picks the cheapest valid
    /// parent among the k nearest and rewires them through the new node.
    pub fn add_from(
        &mut self,
        tree: &mut Tree,
        side: TreeSide,
        from: u32,
        q: Config,
        star: bool,
    ) -> Option<u32> {
        if !self.checker.config_valid(&q) || !self.checker.motion_valid(tree.config(from), &q) {
            return None;
        }
        let via_from = tree.cost(from) + self.robot.distance(tree.config(from), &q);
        if !star {
            return Some(self.add_node(tree, side, q, from, via_from));
        }
        let k = rewire_k(tree.len() + 1, self.robot.dims());
        let mut near = std::mem::take(&mut self.near);
        tree.k_nearest(&q, k, &mut near);
        // Parent choice: candidates cheaper than going through `from`, cheapest first.
        let mut order = std::mem::take(&mut self.order);
        order.clear();
        order.extend(
            near.iter()
                .filter(|(_, n)| *n != from)
                .map(|&(d2, n)| (tree.cost(n) + d2.sqrt(), n))
                .filter(|(c, _)| *c < via_from),
        );
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let mut parent = (via_from, from);
        for &(c, n) in &order {
            if self.checker.motion_valid(tree.config(n), &q) {
                parent = (c, n);
                break;
            }
        }
        let id = self.add_node(tree, side, q, parent.1, parent.0);
        // Rewire: neighbours that get cheaper through the new node.
        for &(d2, n) in &near {
            if n == parent.1 {
                continue;
            }
            let c = parent.0 + d2.sqrt();
            if c + 1e-12 < tree.cost(n) && self.checker.motion_valid(&q, tree.config(n)) {
                let old_parent = tree.parent(n);
                tree.rewire(n, id, c);
                self.log.push(|| SearchEvent::Rewired {
                    tree: side,
                    node: n,
                    old_parent,
                    new_parent: id,
                });
            }
        }
        self.near = near;
        self.order = order;
        Some(id)
    }

    fn add_node(
        &mut self,
        tree: &mut Tree,
        side: TreeSide,
        q: Config,
        parent: u32,
        cost: f64,
    ) -> u32 {
        let id = tree.add(q, parent, cost);
        self.log.push(|| SearchEvent::NodeAdded {
            tree: side,
            node: id,
            parent,
            config: q,
            cost,
        });
        id
    }

    /// Greedily grows `tree` towards `q` (a node of the other tree) in steps,
    /// then links it to `q` from the cheapest valid node within one step.
    /// Returns the node of `tree` that joins `q`.
    pub fn connect(
        &mut self,
        tree: &mut Tree,
        side: TreeSide,
        q: &Config,
        star: bool,
    ) -> Option<u32> {
        let step = self.step;
        let (mut cur, mut d) = tree.nearest(q);
        while d > step {
            let next = self.robot.steer(tree.config(cur), q, step);
            cur = self.add_from(tree, side, cur, next, star)?;
            d = self.robot.distance(tree.config(cur), q);
        }
        if !star {
            return self
                .checker
                .motion_valid(tree.config(cur), q)
                .then_some(cur);
        }
        let k = rewire_k(tree.len() + 1, self.robot.dims());
        let mut near = std::mem::take(&mut self.near);
        tree.k_nearest(q, k, &mut near);
        let mut order = std::mem::take(&mut self.order);
        order.clear();
        order.extend(
            near.iter()
                .filter(|(d2, _)| d2.sqrt() <= step)
                .map(|&(d2, n)| (tree.cost(n) + d2.sqrt(), n)),
        );
        order.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let joined = order
            .iter()
            .find(|(_, n)| self.checker.motion_valid(tree.config(*n), q))
            .map(|&(_, n)| n);
        self.near = near;
        self.order = order;
        joined
    }

    /// Notes a new best solution: in the outcome's progress (with the time)
    /// and in the event log.
    pub fn record_solution(&mut self, cost: f64) {
        let ms = self.started.elapsed().as_secs_f64() * 1e3;
        self.progress.push((ms, cost));
        let samples = self.samples as u32;
        self.log.push(|| SearchEvent::Solution { cost, samples });
    }

    /// Builds the outcome; `path` empty means unsolved.
    pub fn finish(self, planner: &str, path: Vec<Config>, nodes: usize) -> PlanOutcome {
        let solved = !path.is_empty();
        let cost = solved.then(|| path_cost(&self.robot, &path));
        PlanOutcome {
            planner: planner.to_string(),
            solved,
            path,
            cost,
            samples: self.samples,
            collision_checks: self.checker.checks(),
            nodes,
            time_ms: self.started.elapsed().as_secs_f64() * 1e3,
            events: self.log.into_events(),
            progress: self.progress,
        }
    }
}
