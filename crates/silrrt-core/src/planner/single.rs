//! Single-tree planners: RRT with goal bias and RRT* with k-nearest rewiring.

use super::events::{SearchEvent, TreeSide};
use super::sampler::Sampler;
use super::search::Search;
use super::{PlanOutcome, PlanSettings, Planner};
use crate::scene::Scene;
use rand::RngExt;

/// RRT (LaValle) with goal bias; stops at the first node in the goal region.
#[derive(Clone, Copy, Debug, Default)]
pub struct Rrt;

/// RRT* (Karaman & Frazzoli) with OMPL's k-nearest rule, goal bias, and a
/// first-solution or anytime mode.
#[derive(Clone, Copy, Debug, Default)]
pub struct RrtStar;

impl Planner for Rrt {
    fn name(&self) -> &'static str {
        "rrt"
    }

    fn plan(
        &self,
        scene: &Scene,
        sampler: &mut dyn Sampler,
        settings: &PlanSettings,
    ) -> PlanOutcome {
        grow(
            self.name(),
            scene,
            sampler,
            &settings.first_solution_only(),
            false,
        )
    }
}

impl Planner for RrtStar {
    fn name(&self) -> &'static str {
        "rrt-star"
    }

    fn plan(
        &self,
        scene: &Scene,
        sampler: &mut dyn Sampler,
        settings: &PlanSettings,
    ) -> PlanOutcome {
        grow(self.name(), scene, sampler, settings, true)
    }
}

fn grow(
    name: &str,
    scene: &Scene,
    sampler: &mut dyn Sampler,
    settings: &PlanSettings,
    star: bool,
) -> PlanOutcome {
    let mut s = Search::new(scene, settings);
    sampler.begin(scene);
    if scene.in_goal(&scene.start) {
        s.record_solution(0.0);
        return s.finish(name, vec![scene.start], 1);
    }
    let mut tree = s.tree(scene.start);
    let mut goal_nodes: Vec<u32> = Vec::new();
    let mut best = f64::INFINITY;
    while s.may_draw() {
        let target = if s.rng.random::<f64>() < settings.goal_bias {
            // A goal-biased draw is a sample too.
            let index = s.samples as u32;
            s.samples += 1;
            s.log.push(|| SearchEvent::Sample {
                sample: index,
                tree: TreeSide::Forward,
                config: scene.goal,
                gaussian: None,
                accepted: false,
            });
            scene.goal
        } else {
            s.draw(sampler, &tree, TreeSide::Forward, &scene.goal)
                .config
        };
        let Some(id) = s.extend(&mut tree, TreeSide::Forward, &target, star) else {
            continue;
        };
        s.log.accept_last_sample();
        if scene.in_goal(tree.config(id)) {
            goal_nodes.push(id);
            if !settings.anytime {
                break;
            }
        }
        // Rewiring can lower the cost of goal nodes found earlier.
        let now = goal_nodes
            .iter()
            .map(|&g| tree.cost(g))
            .fold(f64::INFINITY, f64::min);
        if now < best - 1e-12 {
            best = now;
            s.record_solution(now);
        }
    }
    let best_node = goal_nodes
        .iter()
        .copied()
        .min_by(|a, b| tree.cost(*a).total_cmp(&tree.cost(*b)));
    let path = best_node.map(|g| tree.branch(g)).unwrap_or_default();
    if !settings.anytime && !path.is_empty() {
        let cost = tree.cost(best_node.unwrap_or(0));
        s.record_solution(cost);
    }
    let nodes = tree.len();
    s.finish(name, path, nodes)
}
