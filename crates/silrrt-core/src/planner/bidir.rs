//! Bidirectional planners: BiRRT* (Jordan & Perez 2013) and RRT-Connect
//! (Kuffner & LaValle 2000).
//!
//! Both alternate: even samples extend the forward tree (rooted at the start,
//! its sampler conditioned on the goal), odd samples the backward tree
//! (rooted at the goal, conditioned on the start). After each extension the
//! other tree grows greedily towards the new node and tries to join it.
//! BiRRT* chooses parents and rewires in both trees; RRT-Connect does not.

use super::events::{SearchEvent, TreeSide};
use super::sampler::{Sampler, UniformSampler};
use super::search::Search;
use super::tree::Tree;
use super::{PlanOutcome, PlanSettings, Planner};
use crate::robot::Robot;
use crate::scene::Scene;

/// SIL-RRT\*'s default [`PlanSettings::extend_steps`]: a draw extends the
/// tree by up to two steps of 2.0 towards it, where the classic extension
/// (and docs/protocol.md §3's "max extension") is one. A documented deviation.
///
/// Why: most failures left at the cap are a tree whose end sits in a pocket
/// or before a narrow gap; a second step towards a draw that got through
/// the first carries the tree on, at the price of slightly longer first
/// paths. On the validation sets two steps solve the most, and more steps
/// lengthen the paths without solving more (docs/learned-sampler.md).
pub const SIL_EXTEND_STEPS: usize = 2;

/// SIL-Connect's default [`PlanSettings::uniform_first`] on `robot`: how
/// many draws it makes as uniform RRT-Connect before it begins its learned
/// sampler and grows as SIL-RRT\* does. A problem that uniform draws solve
/// within them never pays for the network.
///
/// Why not fewer: a uniform draw costs RRT-Connect a fraction of a
/// microsecond on the point robots and about a microsecond on the rigid
/// body and the snake, while a learned draw costs a decoder call of tens of
/// microseconds and the scene's encoding about half a millisecond. Why not
/// more: past them, the learned draws with SIL-RRT\*'s growth solve the
/// problems that uniform draws find hard sooner than uniform draws do. A
/// point's uniform draw is the cheapest, so they go on longest there; in 3D
/// and on the snake the learned growth pays only on the problems uniform
/// draws need many thousands for. Chosen on the validation-hard sets by the
/// clock's targets (docs/experiments/sil-connect.md).
pub fn sil_connect_uniform_first(robot: &Robot) -> usize {
    match robot {
        Robot::Point2d => SIL_CONNECT_UNIFORM_FIRST_2D,
        Robot::Rigid2d(_) => SIL_CONNECT_UNIFORM_FIRST_RIGID,
        Robot::Point3d => SIL_CONNECT_UNIFORM_FIRST_3D,
        Robot::Snake2d(_) => SIL_CONNECT_UNIFORM_FIRST_SNAKE,
    }
}

/// [`sil_connect_uniform_first`] for the 2D point.
pub const SIL_CONNECT_UNIFORM_FIRST_2D: usize = 10_000;
/// [`sil_connect_uniform_first`] for the rigid body.
pub const SIL_CONNECT_UNIFORM_FIRST_RIGID: usize = 3000;
/// [`sil_connect_uniform_first`] for the 3D point.
pub const SIL_CONNECT_UNIFORM_FIRST_3D: usize = 5000;
/// [`sil_connect_uniform_first`] for the snake.
pub const SIL_CONNECT_UNIFORM_FIRST_SNAKE: usize = 10_000;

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
        let growth = Growth::one_phase(true, SIL_EXTEND_STEPS);
        grow_both(self.name(), scene, sampler, settings, growth)
    }
}

/// RRT-Connect: a fast feasibility reference. Its trees grow without
/// rewiring; an anytime run goes on after the first solution with BiRRT\*'s
/// parent choice and rewiring in both trees, which shortens the path.
#[derive(Clone, Copy, Debug, Default)]
pub struct RrtConnect;

/// SIL-Connect: uniform RRT-Connect for its first
/// [`sil_connect_uniform_first`] draws, then, on the same two trees,
/// SIL-RRT\*: draws from its sampler (the learned one), parent choice and
/// rewiring, and [`SIL_EXTEND_STEPS`] steps per draw. A problem solved
/// within the uniform draws is RRT-Connect's plan, draw for draw; the
/// sampler is begun (the scene encoded) only for the others.
#[derive(Clone, Copy, Debug, Default)]
pub struct SilConnect;

impl Planner for SilConnect {
    fn name(&self) -> &'static str {
        "sil-connect"
    }

    fn plan(
        &self,
        scene: &Scene,
        sampler: &mut dyn Sampler,
        settings: &PlanSettings,
    ) -> PlanOutcome {
        let growth = Growth {
            star: false,
            steps: 1,
            uniform_first: sil_connect_uniform_first(&scene.robot),
            after_uniform: Some(Phase {
                star: true,
                steps: SIL_EXTEND_STEPS,
            }),
        };
        grow_both(self.name(), scene, sampler, settings, growth)
    }
}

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
        let growth = Growth::one_phase(true, 1);
        grow_both(self.name(), scene, sampler, settings, growth)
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
        let growth = Growth::one_phase(false, 1);
        grow_both(self.name(), scene, sampler, settings, growth)
    }
}

/// How a bidirectional planner grows its trees, by its own defaults (a
/// plan's settings may change the number of steps and of uniform draws).
#[derive(Clone, Copy)]
struct Growth {
    /// RRT\*'s parent choice and rewiring from the first draw.
    star: bool,
    /// Steps a draw may extend a tree towards it.
    steps: usize,
    /// Draws made by the fallback before the sampler's first.
    uniform_first: usize,
    /// How the trees grow once the sampler has begun after uniform draws
    /// (`None`: as before).
    after_uniform: Option<Phase>,
}

impl Growth {
    /// The same growth from the first draw to the last, the sampler begun
    /// at once.
    const fn one_phase(star: bool, steps: usize) -> Growth {
        Growth {
            star,
            steps,
            uniform_first: 0,
            after_uniform: None,
        }
    }
}

/// A growth phase: rewiring or not, and the steps per draw.
#[derive(Clone, Copy)]
struct Phase {
    star: bool,
    steps: usize,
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
    growth: Growth,
) -> PlanOutcome {
    let uniform_first = settings.uniform_first.unwrap_or(growth.uniform_first);
    // The phase after the uniform draws (the whole plan when there are none).
    let later = match growth.after_uniform {
        Some(p) => p,
        None => Phase {
            star: growth.star,
            steps: growth.steps,
        },
    };
    let first_steps = settings.extend_steps.unwrap_or(growth.steps).max(1);
    let later_steps = settings.extend_steps.unwrap_or(later.steps).max(1);
    let mut s = Search::new(scene, settings);
    // A sampler starts before the first draw it makes: at once, or when the
    // uniform draws before it are spent.
    let mut begun = uniform_first == 0;
    if begun {
        sampler.begin(scene);
    }
    if scene.in_goal(&scene.start) {
        s.record_solution(0.0);
        return s.finish(name, vec![scene.start], 1);
    }
    // An anytime run returns it too: it is the shortest path to the goal
    // itself.
    if settings.straight_line_first && s.checker.motion_valid(&scene.start, &scene.goal) {
        s.record_solution(s.robot.distance(&scene.start, &scene.goal));
        return s.finish(name, vec![scene.start, scene.goal], 2);
    }
    let mut fwd = s.tree(scene.start);
    let mut bwd = s.tree(scene.goal);
    let mut joins: Vec<Join> = Vec::new();
    let mut best = f64::INFINITY;
    while s.may_draw() {
        let side = if s.samples.is_multiple_of(2) {
            TreeSide::Forward
        } else {
            TreeSide::Backward
        };
        let (grown, other, target) = match side {
            TreeSide::Forward => (&mut fwd, &mut bwd, scene.goal),
            TreeSide::Backward => (&mut bwd, &mut fwd, scene.start),
        };
        let uniform = s.samples < uniform_first;
        let q = if uniform {
            s.draw(&mut UniformSampler, grown, side, &target).config
        } else {
            if !begun {
                sampler.begin(scene);
                begun = true;
            }
            s.draw(sampler, grown, side, &target).config
        };
        let (phase_star, steps) = if uniform {
            (growth.star, first_steps)
        } else {
            (later.star, later_steps)
        };
        // Refinement after a first solution rewires, whatever the growth.
        let star = phase_star || best.is_finite();
        let Some(new) = s.extend_steps(grown, side, &q, star, steps) else {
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
            s.record_solution(now);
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::Config;
    use crate::planner::{PlanRng, Sample, SampleRequest, UniformSampler};

    /// Always draws the same configuration.
    struct Fixed(Config);

    impl Sampler for Fixed {
        fn sample(&mut self, _: &SampleRequest<'_>, _: &mut PlanRng) -> Sample {
            Sample::unchecked(self.0, None)
        }
    }

    fn scene(ball_x: f64) -> Scene {
        scene_with_ball(ball_x, 1.0)
    }

    fn scene_with_ball(ball_x: f64, ball_y: f64) -> Scene {
        let json = format!(
            r#"{{"version": 1, "name": "t", "robot": {{"kind": "point2d"}},
            "bounds": {{"min": [0, 0], "max": [32, 32]}},
            "obstacles": [{{"ball": {{"center": [{ball_x}, {ball_y}], "radius": 0.5}}}}],
            "start": [1, 1], "goal": [30, 30]}}"#
        );
        Scene::from_json("t.json", &json).unwrap()
    }

    /// Forward-tree nodes added by the first draw's extension.
    fn first_extension(
        planner: &dyn Planner,
        scene: &Scene,
        to: [f64; 2],
        steps: Option<usize>,
    ) -> usize {
        let settings = PlanSettings {
            record_events: true,
            max_samples: 1,
            extend_steps: steps,
            ..PlanSettings::default()
        };
        let mut sampler = Fixed(Config::from_slice(&to).unwrap());
        let out = planner.plan(scene, &mut sampler, &settings);
        out.events
            .iter()
            .skip_while(|e| !matches!(e, SearchEvent::Sample { .. }))
            .skip(1)
            .take_while(|e| {
                matches!(
                    e,
                    SearchEvent::NodeAdded {
                        tree: TreeSide::Forward,
                        ..
                    }
                )
            })
            .count()
    }

    #[test]
    fn a_draw_extends_by_the_planners_number_of_steps() {
        let open = scene(28.0);
        assert_eq!(first_extension(&BiRrtStar, &open, [21.0, 1.0], None), 1);
        assert_eq!(
            first_extension(&SilRrtStar, &open, [21.0, 1.0], None),
            SIL_EXTEND_STEPS
        );
        assert_eq!(first_extension(&BiRrtStar, &open, [21.0, 1.0], Some(4)), 4);
        assert_eq!(first_extension(&RrtConnect, &open, [21.0, 1.0], Some(3)), 3);
    }

    #[test]
    fn extension_stops_at_a_blocked_step_and_at_the_draw() {
        // Steps to (3, 1) and (5, 1) are free; (5, 1) → (7, 1) crosses the ball.
        assert_eq!(
            first_extension(&BiRrtStar, &scene(6.0), [21.0, 1.0], Some(4)),
            2
        );
        // The draw is reached after two steps (to (3, 1), then (4, 1)).
        assert_eq!(
            first_extension(&BiRrtStar, &scene(28.0), [4.0, 1.0], Some(4)),
            2
        );
    }

    #[test]
    fn the_straight_line_first_returns_a_free_line_and_changes_nothing_else() {
        let with = |on: bool, scene: &Scene| {
            let settings = PlanSettings {
                straight_line_first: on,
                max_samples: 2000,
                ..PlanSettings::default()
            };
            RrtConnect.plan(scene, &mut UniformSampler, &settings)
        };
        // Start (1, 1) to goal (30, 30) clears a ball at (28, 1).
        let free = with(true, &scene(28.0));
        assert!(free.solved);
        assert_eq!(
            (free.samples, free.path.len(), free.collision_checks),
            (0, 2, 1)
        );
        // Off, the same problem grows trees.
        assert!(with(false, &scene(28.0)).samples > 0);
        // A ball on the line: the same search as without, one check more.
        let blocked = scene_with_ball(15.5, 15.5);
        let (a, b) = (with(true, &blocked), with(false, &blocked));
        assert!(a.solved && a.samples > 0);
        assert_eq!((a.path.clone(), a.samples), (b.path.clone(), b.samples));
        assert_eq!(a.collision_checks, b.collision_checks + 1);
    }
}
