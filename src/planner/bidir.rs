//! Bidirectional planners: BiRRT* (Jordan & Perez 2013) and RRT-Connect
//! (Kuffner & LaValle 2000).
//!
//! Both alternate: even samples extend the forward tree (rooted at the start,
//! its sampler conditioned on the goal), odd samples the backward tree
//! (rooted at the goal, conditioned on the start). After each extension the
//! other tree grows greedily towards the new node and tries to join it.
//! BiRRT* chooses parents and rewires in both trees; RRT-Connect does not.

use super::events::{SearchEvent, TreeSide};
use super::sampler::Sampler;
use super::search::Search;
use super::tree::Tree;
use super::{PlanOutcome, PlanSettings, Planner};
use crate::scene::Scene;

/// Bidirectional RRT* with rewiring in both trees.
#[derive(Clone, Copy, Debug, Default)]
pub struct BiRrtStar;

/// SIL-RRT*: BiRRT* whose trees draw from a learned sampler (the forward
/// tree conditioned on the goal, the backward tree on the start). The
/// sampler is passed in; this type only gives the plan its name.
#[derive(Clone, Copy, Debug, Default)]
pub struct SilRrtStar;

impl Planner for SilRrtStar {
    fn name(&self) -> &'static str {
        "sil-rrt-star"
    }

    fn plan(
        &self,
        scene: &Scene,
        sampler: &mut dyn Sampler,
        settings: &PlanSettings,
    ) -> PlanOutcome {
        grow_both(self.name(), scene, sampler, settings, true)
    }
}

/// RRT-Connect: a fast feasibility reference.
#[derive(Clone, Copy, Debug, Default)]
pub struct RrtConnect;

impl Planner for BiRrtStar {
    fn name(&self) -> &'static str {
        "birrt-star"
    }

    fn plan(
        &self,
        scene: &Scene,
        sampler: &mut dyn Sampler,
        settings: &PlanSettings,
    ) -> PlanOutcome {
        grow_both(self.name(), scene, sampler, settings, true)
    }
}

impl Planner for RrtConnect {
    fn name(&self) -> &'static str {
        "rrt-connect"
    }

    fn plan(
        &self,
        scene: &Scene,
        sampler: &mut dyn Sampler,
        settings: &PlanSettings,
    ) -> PlanOutcome {
        grow_both(
            self.name(),
            scene,
            sampler,
            &settings.first_solution_only(),
            false,
        )
    }
}

/// A joining edge: forward-tree node, backward-tree node.
#[derive(Clone, Copy)]
struct Join {
    forward: u32,
    backward: u32,
}

fn join_cost(s: &Search<'_>, fwd: &Tree, bwd: &Tree, j: Join) -> f64 {
    fwd.cost(j.forward)
        + s.robot
            .distance(fwd.config(j.forward), bwd.config(j.backward))
        + bwd.cost(j.backward)
}

fn grow_both(
    name: &str,
    scene: &Scene,
    sampler: &mut dyn Sampler,
    settings: &PlanSettings,
    star: bool,
) -> PlanOutcome {
    let mut s = Search::new(scene, settings);
    sampler.begin(scene);
    if scene.in_goal(&scene.start) {
        return s.finish(name, vec![scene.start], 1);
    }
    let mut fwd = s.tree(scene.start);
    let mut bwd = s.tree(scene.goal);
    let mut joins: Vec<Join> = Vec::new();
    let mut best = f64::INFINITY;
    while s.samples < settings.max_samples {
        let side = if s.samples.is_multiple_of(2) {
            TreeSide::Forward
        } else {
            TreeSide::Backward
        };
        let (grown, other, target) = match side {
            TreeSide::Forward => (&mut fwd, &mut bwd, scene.goal),
            TreeSide::Backward => (&mut bwd, &mut fwd, scene.start),
        };
        let q = s.draw(sampler, grown, side, &target).config;
        let Some(new) = s.extend(grown, side, &q, star) else {
            continue;
        };
        s.log.accept_last_sample();
        let q_new = *grown.config(new);
        let Some(joined) = s.connect(other, side.other(), &q_new, star) else {
            continue;
        };
        let join = match side {
            TreeSide::Forward => Join {
                forward: new,
                backward: joined,
            },
            TreeSide::Backward => Join {
                forward: joined,
                backward: new,
            },
        };
        let cost = join_cost(&s, &fwd, &bwd, join);
        s.log.push(|| SearchEvent::Connected {
            forward_node: join.forward,
            backward_node: join.backward,
            cost,
        });
        joins.push(join);
        let now = joins
            .iter()
            .map(|&j| join_cost(&s, &fwd, &bwd, j))
            .fold(f64::INFINITY, f64::min);
        if now < best - 1e-12 {
            best = now;
            let samples = s.samples as u32;
            s.log.push(|| SearchEvent::Solution { cost: now, samples });
        }
        if !settings.anytime {
            break;
        }
    }
    let best_join = joins
        .iter()
        .copied()
        .min_by(|a, b| join_cost(&s, &fwd, &bwd, *a).total_cmp(&join_cost(&s, &fwd, &bwd, *b)));
    let path = match best_join {
        Some(j) => {
            let mut path = fwd.branch(j.forward);
            let mut back = bwd.branch(j.backward);
            back.reverse();
            path.extend(back);
            path
        }
        None => Vec::new(),
    };
    let nodes = fwd.len() + bwd.len();
    s.finish(name, path, nodes)
}
