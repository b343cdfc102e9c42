//! The planners' collision checker: configuration and motion validity
//! through the scene's collision world, with a counter of checks.

use super::{
    Robot,
    body::{Body, Rect},
};
use crate::config::Config;
use crate::geometry::world::{Vec2, Vec3};
use crate::geometry::{Bounds, CollisionWorld};

/// How much finer than the scene's `collision_resolution` planners sample a
/// rigid or snake motion.
///
/// docs/protocol.md §1 asks that poses at steps of *at most* the resolution be valid;
/// the path validator re-checks every path at half the resolution. Sampling
/// at the resolution itself let a body corner clip an obstacle between two
/// checked poses: 1 of the first 20 random rigid/snake problems of the
/// property test in `tests/planners.rs` failed the half-resolution audit. At
/// half the resolution the planner's poses include all of the audit's.
pub const MOTION_SUBDIVISION: f64 = 2.0;

/// What a sampler's own collision tests found free while it made a draw,
/// handed to the plan's checker so that the extension which follows does not
/// test it again (see [`CollisionChecker::take_proven`]).
///
/// Why: a learned draw is tested free together with the first step towards
/// it from the tree node nearest to it, and the extension then takes exactly
/// that step, from exactly that node: the same poses, tested twice.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ProvenFree {
    /// A configuration found valid.
    pub config: Option<Config>,
    /// A motion `(from, to)` whose interior poses were found valid, as
    /// [`CollisionChecker::motion_valid`] tests them.
    pub motion: Option<(Config, Config)>,
}

/// Checks configurations and motions for one plan, counting every check.
///
/// One *check* is one configuration tested (all links of a snake count as
/// one) or one exact segment test for the point robots. A configuration or
/// motion that matches, bit for bit, the [`ProvenFree`] the checker holds is
/// answered valid without a test and counts nothing: the test was made, and
/// counted, where the proof came from.
pub struct CollisionChecker<'a> {
    robot: &'a Robot,
    bounds: &'a Bounds,
    world: &'a CollisionWorld,
    resolution: f64,
    checks: u64,
    proven: ProvenFree,
}

impl<'a> CollisionChecker<'a> {
    /// A checker with its counter at zero.
    pub fn new(
        robot: &'a Robot,
        bounds: &'a Bounds,
        world: &'a CollisionWorld,
        resolution: f64,
    ) -> Self {
        CollisionChecker {
            robot,
            bounds,
            world,
            resolution,
            checks: 0,
            proven: ProvenFree::default(),
        }
    }

    /// Holds `proven` (replacing what was held) for the tests that follow.
    /// The caller vouches that it was found with a checker of the same
    /// scene, so that a test would give the same answer.
    pub fn take_proven(&mut self, proven: ProvenFree) {
        self.proven = proven;
    }

    /// The number of checks made so far.
    pub fn checks(&self) -> u64 {
        self.checks
    }

    /// Counts `n` checks made elsewhere for this plan (a sampler's bridge
    /// tests, on a checker of its own).
    pub fn count_checks(&mut self, n: u64) {
        self.checks += n;
    }

    /// The robot being checked.
    pub fn robot(&self) -> &Robot {
        self.robot
    }

    /// Whether `q` is a valid configuration (finite, inside the bounds, within
    /// joint limits, no collision, no self-collision).
    pub fn config_valid(&mut self, q: &Config) -> bool {
        self.proven.config == Some(*q) || self.pose_valid(q)
    }

    /// [`config_valid`](Self::config_valid) without asking what was proven
    /// free: for the poses inside a motion (a proof would give the same
    /// answer, and the comparison stays off the checker's innermost loop).
    fn pose_valid(&mut self, q: &Config) -> bool {
        self.checks += 1;
        if !q.is_finite() {
            return false;
        }
        match self.robot {
            Robot::Point2d => {
                self.bounds.contains2(q[0], q[1]) && self.world.point2_free(Vec2::new(q[0], q[1]))
            }
            Robot::Point3d => {
                self.bounds.contains(q.as_slice())
                    && self.world.point3_free(Vec3::new(q[0], q[1], q[2]))
            }
            Robot::Rigid2d(_) => self.body_free(q),
            Robot::Snake2d(s) => {
                q[3].abs() <= s.joint_limit && q[4].abs() <= s.joint_limit && self.body_free(q)
            }
        }
    }

    fn body_free(&self, q: &Config) -> bool {
        let mut body = Body::EMPTY;
        if !self.robot.fill_body(q, &mut body) {
            return false;
        }
        let inside = body.rects().iter().all(|r| {
            r.corners()
                .iter()
                .all(|c| self.bounds.contains2(c[0], c[1]))
        });
        inside
            && body.rects().iter().all(|r| {
                self.world
                    .rect2_free(r.center(), r.turn(), r.half_extents())
            })
            && !snake_self_collides(&body)
    }

    /// Whether the motion from `a` to `b` is valid, given that both endpoints
    /// are valid configurations already (the tree loop has checked them).
    ///
    /// Point robots: one exact segment test. Rigid and snake: every pose
    /// interpolated at steps of at most the scene's collision resolution
    /// divided by [`MOTION_SUBDIVISION`], coarse to fine (see
    /// `coarse_to_fine`): the answer is the same in any order, and a
    /// blocked motion is found sooner.
    pub fn motion_valid(&mut self, a: &Config, b: &Config) -> bool {
        if self.proven.motion == Some((*a, *b)) {
            return true;
        }
        match self.robot {
            Robot::Point2d => {
                self.checks += 1;
                self.world
                    .segment2_free(Vec2::new(a[0], a[1]), Vec2::new(b[0], b[1]))
            }
            Robot::Point3d => {
                self.checks += 1;
                self.world
                    .segment3_free(Vec3::new(a[0], a[1], a[2]), Vec3::new(b[0], b[1], b[2]))
            }
            Robot::Rigid2d(_) | Robot::Snake2d(_) => {
                let robot = *self.robot;
                let d = robot.distance(a, b);
                let step = self.resolution / MOTION_SUBDIVISION;
                let steps = (d / step).ceil().max(1.0) as usize;
                coarse_to_fine(steps).all(|i| {
                    let q = robot.interpolate(a, b, i as f64 / steps as f64);
                    self.pose_valid(&q)
                })
            }
        }
    }
}

/// The interior poses `1..steps` of a motion, each once, coarse to fine:
/// the odd multiples of the largest power of two first, then of the next
/// one down, so the first poses checked are spread over the motion and the
/// last ones fill the gaps. An obstacle across the middle of a motion is
/// then met after a few poses instead of half of them, as with OMPL's
/// discrete motion validator.
fn coarse_to_fine(steps: usize) -> impl Iterator<Item = usize> {
    let top = steps.saturating_sub(1).next_power_of_two();
    std::iter::successors(Some(top), |&s| (s > 1).then_some(s / 2))
        .flat_map(move |s| (s..steps).step_by(2 * s))
}

/// Whether links 1 and 3 of a snake body overlap (false for other bodies).
///
/// Links whose circumscribed circles are apart cannot meet, and parry is
/// not asked: within the default joint limits (pi/4) links 1 and 3 are
/// always that far apart, and parry's test was a seventh of a snake plan.
pub fn snake_self_collides(body: &Body) -> bool {
    match body.rects() {
        [a, _, c] => !circles_apart(a, c) && rects_meet_by_parry(a, c),
        _ => false,
    }
}

/// Whether two rectangles overlap (touching counts), by parry's test alone:
/// the validator's self-collision test, which shares nothing with the
/// planners' shortcut in [`snake_self_collides`].
pub fn rects_meet_by_parry(a: &Rect, c: &Rect) -> bool {
    let ca = parry2d::shape::Cuboid::new(a.half());
    let cc = parry2d::shape::Cuboid::new(c.half());
    parry2d::query::intersection_test(&a.pose(), &ca, &c.pose(), &cc)
        .map(|r| r.intersecting)
        .unwrap_or(true)
}

/// Whether the circles circumscribing `a` and `c` are apart, with a margin
/// far above rounding, so that `true` always means the rectangles are.
fn circles_apart(a: &Rect, c: &Rect) -> bool {
    let ([ax, ay], [cx, cy]) = (a.center(), c.center());
    let radius = |r: &Rect| {
        let [hx, hy] = r.half_extents();
        (hx * hx + hy * hy).sqrt()
    };
    let reach = (radius(a) + radius(c)) * (1.0 + 1e-9) + 1e-9;
    let (dx, dy) = (cx - ax, cy - ay);
    dx * dx + dy * dy > reach * reach
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Obstacle;
    use crate::robot::{Rigid2d, Snake2d};

    fn c(v: &[f64]) -> Config {
        Config::from_slice(v).unwrap()
    }

    fn wall() -> CollisionWorld {
        CollisionWorld::build(
            2,
            &[Obstacle::Box2d {
                center: [16.0, 16.0],
                half_extents: [0.5, 10.0],
                angle: 0.0,
            }],
        )
    }

    #[test]
    fn point_edge_through_wall_is_invalid_and_counted() {
        let b = Bounds::cube(2, 0.0, 32.0);
        let w = wall();
        let r = Robot::Point2d;
        let mut ch = CollisionChecker::new(&r, &b, &w, 0.1);
        assert!(ch.config_valid(&c(&[10.0, 16.0])));
        assert!(!ch.config_valid(&c(&[16.0, 16.0])));
        assert!(!ch.config_valid(&c(&[-1.0, 16.0])));
        assert!(!ch.motion_valid(&c(&[10.0, 16.0]), &c(&[20.0, 16.0])));
        assert!(ch.motion_valid(&c(&[10.0, 30.0]), &c(&[20.0, 30.0])));
        assert_eq!(ch.checks(), 5);
    }

    #[test]
    fn rigid_body_corners_must_be_inside_bounds() {
        let b = Bounds::cube(2, 0.0, 32.0);
        let w = CollisionWorld::build(2, &[]);
        let r = Robot::Rigid2d(Rigid2d::default());
        let mut ch = CollisionChecker::new(&r, &b, &w, 0.1);
        assert!(ch.config_valid(&c(&[1.6, 5.0, 0.0])));
        assert!(!ch.config_valid(&c(&[1.4, 5.0, 0.0])));
        assert!(ch.config_valid(&c(&[1.4, 5.0, std::f64::consts::FRAC_PI_2])));
    }

    #[test]
    fn rigid_motion_sweeping_through_a_thin_wall_is_caught() {
        let b = Bounds::cube(2, 0.0, 32.0);
        let w = wall();
        let r = Robot::Rigid2d(Rigid2d::default());
        let mut ch = CollisionChecker::new(&r, &b, &w, 0.1);
        let a = c(&[13.0, 16.0, 0.0]);
        let z = c(&[19.0, 16.0, 0.0]);
        assert!(ch.config_valid(&a) && ch.config_valid(&z));
        assert!(!ch.motion_valid(&a, &z));
    }

    #[test]
    fn what_was_proven_free_is_answered_without_a_check_and_nothing_else_is() {
        let b = Bounds::cube(2, 0.0, 32.0);
        let w = wall();
        let r = Robot::Rigid2d(Rigid2d::default());
        let mut ch = CollisionChecker::new(&r, &b, &w, 0.1);
        let a = c(&[10.0, 30.0, 0.0]);
        let z = c(&[12.0, 30.0, 0.0]);
        assert!(ch.config_valid(&z) && ch.motion_valid(&a, &z));
        let tested = ch.checks();
        assert!(tested > 2, "a 2-long rigid motion tests many poses");
        ch.take_proven(ProvenFree {
            config: Some(z),
            motion: Some((a, z)),
        });
        assert!(ch.config_valid(&z) && ch.motion_valid(&a, &z));
        assert_eq!(ch.checks(), tested);
        // The reverse motion, another pose and a blocked motion are tested.
        assert!(ch.motion_valid(&z, &a));
        assert!(ch.checks() > tested + 2);
        let before = ch.checks();
        assert!(!ch.config_valid(&c(&[16.0, 16.0, 0.0])));
        assert!(!ch.motion_valid(&c(&[13.0, 16.0, 0.0]), &c(&[19.0, 16.0, 0.0])));
        assert!(ch.checks() > before + 1);
    }

    #[test]
    fn snake_self_collision_and_joint_limits() {
        let b = Bounds::cube(2, 0.0, 32.0);
        let w = CollisionWorld::build(2, &[]);
        let folded = Snake2d {
            joint_limit: 3.0,
            ..Snake2d::default()
        };
        let r = Robot::Snake2d(folded);
        let mut ch = CollisionChecker::new(&r, &b, &w, 0.1);
        assert!(ch.config_valid(&c(&[10.0, 10.0, 0.0, 0.5, 0.5])));
        // Folding both joints by 2.5 rad brings link 3 back across link 1.
        assert!(!ch.config_valid(&c(&[10.0, 10.0, 0.0, 2.5, 2.5])));
        let r = Robot::Snake2d(Snake2d::default());
        let mut ch = CollisionChecker::new(&r, &b, &w, 0.1);
        assert!(!ch.config_valid(&c(&[10.0, 10.0, 0.0, 0.9, 0.0])));
    }

    proptest::proptest! {
        /// The circle test only skips parry where parry finds the links
        /// apart: over snakes that can fold back on themselves, of every
        /// shape, both answers occur and agree.
        #[test]
        fn self_collision_agrees_with_parry(
            length in 0.2f64..4.0,
            width in 0.05f64..3.0,
            heading in -4.0f64..4.0,
            q1 in -3.2f64..3.2,
            q2 in -3.2f64..3.2,
        ) {
            let snake = Robot::Snake2d(Snake2d {
                link_length: length,
                link_width: width,
                joint_limit: 3.2,
                ..Snake2d::default()
            });
            let body = snake.body(&c(&[5.0, -3.0, heading, q1, q2])).unwrap();
            let links = body.rects();
            proptest::prop_assert_eq!(
                snake_self_collides(&body),
                rects_meet_by_parry(&links[0], &links[2])
            );
        }
    }

    #[test]
    fn coarse_to_fine_takes_every_interior_pose_once_spread_out_first() {
        assert_eq!(coarse_to_fine(0).count(), 0);
        assert_eq!(coarse_to_fine(1).count(), 0);
        assert_eq!(coarse_to_fine(5).collect::<Vec<_>>(), vec![4, 2, 1, 3]);
        assert_eq!(
            coarse_to_fine(9).collect::<Vec<_>>(),
            vec![8, 4, 2, 6, 1, 3, 5, 7]
        );
        for steps in 2..300 {
            let mut order: Vec<usize> = coarse_to_fine(steps).collect();
            // Its first poses split the motion: no gap of more than half of
            // it is left after the first two (and one pose covers a motion
            // of two steps).
            let mut seen: Vec<usize> = order.iter().take(2).copied().collect();
            seen.extend([0, steps]);
            seen.sort_unstable();
            let widest = seen.windows(2).map(|w| w[1] - w[0]).max().unwrap();
            assert!(widest * 4 <= steps * 3 || steps <= 4, "{steps}: {seen:?}");
            order.sort_unstable();
            assert_eq!(order, (1..steps).collect::<Vec<_>>(), "{steps}");
        }
    }

    #[test]
    fn circles_apart_never_hides_a_touch() {
        // Two rectangles corner to corner along their diagonal, where the
        // circles and the rectangles touch at one point: moved apart from
        // touching by less than 1e-6, the circle test must leave every case
        // that parry calls a hit to parry.
        let (mut hits, mut skipped) = (0, 0);
        for i in -1000..=1000 {
            let stretch = 1.0 + i as f64 * 1e-9;
            let a = Rect::new(0.0, 0.0, 0.0, 1.0, 0.2);
            let c = Rect::new(2.0 * stretch, 0.4 * stretch, 0.0, 1.0, 0.2);
            let parry = rects_meet_by_parry(&a, &c);
            if circles_apart(&a, &c) {
                assert!(!parry, "stretch {stretch}");
                skipped += 1;
            }
            hits += parry as usize;
        }
        assert!(hits > 100 && skipped > 100, "{hits} {skipped}");
    }
}
