//! Data augmentation by the workspace's symmetries.
//!
//! A training set holds only 100 obstacle layouts, so the encoder sees few
//! distinct scenes. Every generated workspace is the cube `[0, 32]^d`, and
//! a mirror of it (or, in the plane, a quarter turn) is another workspace of
//! the same distribution: boxes stay boxes (in 3D still turned about z only),
//! balls stay balls, a valid configuration maps to a valid configuration and
//! a path to a path of the same cost. Drawing a random symmetry per cloud
//! in a batch shows the networks up to 8 (2D) or 16 (3D) variants of each
//! layout at no cost in data.

use rand::RngExt;
use silrrt_core::config::Config;
use silrrt_core::geometry::Bounds;
use silrrt_core::robot::Robot;

/// An isometry of the workspace onto itself: first swap x and y (when
/// `swap_xy`), then mirror each axis flagged in `mirror` about the
/// workspace's centre. In the plane these 8 maps are the square's symmetry
/// group (quarter turns included); in 3D, with the z mirror, 16 maps that
/// keep boxes turned about z only.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Symmetry {
    /// Exchange the x and y axes (needs equal x and y extents).
    pub swap_xy: bool,
    /// Mirror x, y, z about the centre.
    pub mirror: [bool; 3],
}

impl Symmetry {
    /// The identity map.
    pub const IDENTITY: Symmetry = Symmetry {
        swap_xy: false,
        mirror: [false; 3],
    };

    /// Every symmetry of `bounds` in this family: 8 in a square, 16 in a
    /// cube; 4 or 8 (mirrors only) when x and y differ in extent.
    pub fn group(bounds: &Bounds) -> Vec<Symmetry> {
        (0..Self::group_size(bounds))
            .map(|i| Self::nth(bounds, i))
            .collect()
    }

    /// How many maps [`group`](Self::group) has for `bounds`.
    fn group_size(bounds: &Bounds) -> usize {
        let square = (bounds.extent(0) - bounds.extent(1)).abs() < 1e-9;
        let mirrors = 1usize << bounds.dims.min(3);
        if square { 2 * mirrors } else { mirrors }
    }

    /// Map `i` of the group: the mirrors alone first, then each after a swap.
    fn nth(bounds: &Bounds, i: usize) -> Symmetry {
        let mirrors = 1usize << bounds.dims.min(3);
        let m = i % mirrors;
        Symmetry {
            swap_xy: i >= mirrors,
            mirror: [m & 1 != 0, m & 2 != 0, m & 4 != 0],
        }
    }

    /// A symmetry of `bounds` drawn uniformly (the identity included).
    pub fn random<R: rand::Rng + ?Sized>(bounds: &Bounds, rng: &mut R) -> Symmetry {
        let n = Self::group_size(bounds);
        let i = (rng.random::<f64>() * n as f64) as usize;
        Self::nth(bounds, i.min(n - 1))
    }

    /// Whether the map reverses orientation in the plane (a mirror image),
    /// which turns every relative joint angle the other way.
    pub fn reverses_plane(&self) -> bool {
        self.swap_xy ^ self.mirror[0] ^ self.mirror[1]
    }

    /// The map applied to a direction in the plane (no translation).
    fn direction(&self, v: [f64; 2]) -> [f64; 2] {
        let [mut x, mut y] = if self.swap_xy { [v[1], v[0]] } else { v };
        if self.mirror[0] {
            x = -x;
        }
        if self.mirror[1] {
            y = -y;
        }
        [x, y]
    }

    /// Maps workspace point `p` (2 or 3 coordinates) in place.
    pub fn map_point(&self, bounds: &Bounds, p: &mut [f64]) {
        if self.swap_xy && p.len() >= 2 {
            // Equal extents: swapping about the centre is swapping the
            // offsets from the lower corner.
            let (x, y) = (p[0] - bounds.min[0], p[1] - bounds.min[1]);
            p[0] = bounds.min[0] + y;
            p[1] = bounds.min[1] + x;
        }
        for (i, v) in p.iter_mut().enumerate().take(3) {
            if self.mirror[i] {
                *v = bounds.min[i] + bounds.max[i] - *v;
            }
        }
    }

    /// Maps a point already normalised to `[-1, 1]` (as the clouds are
    /// stored): the centre is the origin, so a mirror is a sign change.
    pub fn map_normalized_point(&self, p: &mut [f32]) {
        if self.swap_xy && p.len() >= 2 {
            p.swap(0, 1);
        }
        for (i, v) in p.iter_mut().enumerate().take(3) {
            if self.mirror[i] {
                *v = -*v;
            }
        }
    }

    /// Maps a configuration of `robot`: its position as a point, its
    /// heading as the direction it points in, its joints negated under a
    /// mirror image. The body at the new configuration is the image of the
    /// body at the old one.
    pub fn map_config(&self, robot: &Robot, bounds: &Bounds, q: &Config) -> Config {
        let mut out = *q;
        let wd = robot.workspace_dims();
        self.map_point(bounds, &mut out.as_mut_slice()[..wd]);
        if let Robot::Rigid2d(_) | Robot::Snake2d(_) = robot {
            let [x, y] = self.direction([q[2].cos(), q[2].sin()]);
            out[2] = y.atan2(x);
        }
        if let Robot::Snake2d(_) = robot
            && self.reverses_plane()
        {
            out[3] = -q[3];
            out[4] = -q[4];
        }
        robot.normalize(&out)
    }

    /// Maps every waypoint of a path.
    pub fn map_path(&self, robot: &Robot, bounds: &Bounds, path: &mut [Config]) {
        if *self == Self::IDENTITY {
            return;
        }
        for q in path {
            *q = self.map_config(robot, bounds, q);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use silrrt_core::generate::workspace_bounds;
    use silrrt_core::geometry::Obstacle;
    use silrrt_core::planner::path_cost;
    use silrrt_core::robot::{Rigid2d, Snake2d};
    use silrrt_core::scene::{Scene, SceneParts};

    /// The image of a 2D obstacle under `s` (tests only: training maps
    /// clouds, not obstacles).
    fn map_obstacle(s: &Symmetry, bounds: &Bounds, o: &Obstacle) -> Obstacle {
        match o.clone() {
            Obstacle::Box2d {
                center,
                half_extents,
                angle,
            } => {
                let mut c = center;
                s.map_point(bounds, &mut c);
                let [x, y] = s.direction([angle.cos(), angle.sin()]);
                Obstacle::Box2d {
                    center: c,
                    half_extents,
                    angle: y.atan2(x),
                }
            }
            Obstacle::Ball2d { center, radius } => {
                let mut c = center;
                s.map_point(bounds, &mut c);
                Obstacle::Ball2d { center: c, radius }
            }
            other => other,
        }
    }

    fn scene(robot: Robot, obstacles: Vec<Obstacle>, bounds: Bounds) -> Scene {
        let start = Config::zeros(robot.dims());
        Scene::draft(SceneParts {
            name: "t".into(),
            robot,
            bounds,
            obstacles,
            start,
            goal: start,
            goal_radius: 1.0,
            collision_resolution: 0.1,
            step_size: 2.0,
        })
        .unwrap()
    }

    #[test]
    fn the_groups_have_the_expected_sizes_and_no_repeats() {
        for (bounds, n) in [
            (workspace_bounds(2), 8),
            (workspace_bounds(3), 16),
            (
                Bounds {
                    min: [0.0; 3],
                    max: [32.0, 16.0, 0.0],
                    dims: 2,
                },
                4,
            ),
        ] {
            let g = Symmetry::group(&bounds);
            assert_eq!(g.len(), n);
            for (i, a) in g.iter().enumerate() {
                assert!(g[i + 1..].iter().all(|b| b != a));
            }
        }
    }

    #[test]
    fn points_map_the_same_raw_and_normalised() {
        let bounds = workspace_bounds(3);
        let features = crate::model::Features::new(Robot::Point3d, bounds);
        for s in Symmetry::group(&bounds) {
            let mut raw = [3.0, 20.0, 9.5];
            let mut norm = Vec::new();
            features.push_point(&raw, &mut norm);
            s.map_point(&bounds, &mut raw);
            s.map_normalized_point(&mut norm);
            let mut expected = Vec::new();
            features.push_point(&raw, &mut expected);
            for (a, b) in norm.iter().zip(&expected) {
                assert!((a - b).abs() < 1e-6, "{s:?}: {norm:?} vs {expected:?}");
            }
        }
    }

    /// The strongest check: under every symmetry, a configuration of the
    /// rectangle or the snake is valid in the mapped scene exactly when it
    /// is valid in the original, and a path keeps its cost.
    #[test]
    fn validity_and_cost_are_preserved_for_every_planar_robot() {
        let bounds = workspace_bounds(2);
        let obstacles = vec![
            Obstacle::Box2d {
                center: [10.0, 12.0],
                half_extents: [3.0, 1.0],
                angle: 0.4,
            },
            Obstacle::Box2d {
                center: [22.0, 20.0],
                half_extents: [1.5, 4.0],
                angle: 2.2,
            },
            Obstacle::Ball2d {
                center: [16.0, 5.0],
                radius: 2.5,
            },
        ];
        let robots = [
            Robot::Point2d,
            Robot::Rigid2d(Rigid2d::default()),
            Robot::Snake2d(Snake2d::default()),
        ];
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for robot in robots {
            let original = scene(robot, obstacles.clone(), bounds);
            let configs: Vec<Config> = (0..400)
                .map(|_| robot.sample_uniform(&bounds, &mut rng))
                .collect();
            let mut checker = original.checker();
            let valid: Vec<bool> = configs.iter().map(|q| checker.config_valid(q)).collect();
            // Both outcomes occur, so the comparison means something.
            assert!(valid.iter().any(|v| *v) && valid.iter().any(|v| !*v));
            for s in Symmetry::group(&bounds) {
                let mapped_obstacles = obstacles
                    .iter()
                    .map(|o| map_obstacle(&s, &bounds, o))
                    .collect();
                let mapped = scene(robot, mapped_obstacles, bounds);
                let mut checker = mapped.checker();
                for (q, v) in configs.iter().zip(&valid) {
                    let image = s.map_config(&robot, &bounds, q);
                    assert_eq!(checker.config_valid(&image), *v, "{robot:?} {s:?} {q:?}");
                }
                let mut path = configs[..10].to_vec();
                let cost = path_cost(&robot, &path);
                s.map_path(&robot, &bounds, &mut path);
                assert!((path_cost(&robot, &path) - cost).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn a_quarter_turn_turns_the_heading_and_a_mirror_flips_the_joints() {
        let bounds = workspace_bounds(2);
        let snake = Robot::Snake2d(Snake2d::default());
        let q = Config::from_slice(&[4.0, 6.0, 0.0, 0.3, -0.2]).unwrap();
        // Swap then mirror x: (x, y) -> (32 - y, x), a quarter turn.
        let turn = Symmetry {
            swap_xy: true,
            mirror: [true, false, false],
        };
        let t = turn.map_config(&snake, &bounds, &q);
        assert!(!turn.reverses_plane());
        assert!((t[0] - 26.0).abs() < 1e-12 && (t[1] - 4.0).abs() < 1e-12);
        assert!((t[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!((t[3], t[4]), (0.3, -0.2));
        let mirror = Symmetry {
            swap_xy: false,
            mirror: [false, true, false],
        };
        let m = mirror.map_config(&snake, &bounds, &q);
        assert!((m[1] - 26.0).abs() < 1e-12);
        assert_eq!((m[3], m[4]), (-0.3, 0.2));
    }
}
