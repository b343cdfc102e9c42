//! The collision world: every obstacle of a scene as parry shapes, built once.
//!
//! Two query paths exist on purpose:
//! - the *fast* path (`*_free`) is what planners call. Points, segments
//!   (the point robots) and rectangles (the rigid body, the snake's links)
//!   go through [`ObstacleLanes`], exact tests of four obstacles at once;
//! - the *audit* path (`first_hit_*`) tests obstacles one by one with a
//!   different parry query, and is what the path validator and the scene
//!   loader's diagnostics call. Keeping them apart lets the validator catch a
//!   bug in the fast path.

use super::lanes::ObstacleLanes;
use super::obstacle::Obstacle;
use parry2d::shape::SharedShape as Shared2;
use parry3d::shape::SharedShape as Shared3;

/// A 2D pose (translation and angle), in parry's f64 types.
pub type Pose2 = parry2d::math::Pose;
/// A 3D pose, in parry's f64 types.
pub type Pose3 = parry3d::math::Pose;
/// A 2D vector.
pub type Vec2 = parry2d::math::Vector;
/// A 3D vector.
pub type Vec3 = parry3d::math::Vector;

/// Obstacles as parry shapes (the audit path), and laid out in lanes (the
/// fast path).
pub enum CollisionWorld {
    /// A 2D workspace.
    Planar {
        /// Each obstacle with its pose, in scene order.
        parts: Vec<(Pose2, Shared2)>,
        /// All obstacles, laid out for point, segment and rectangle tests.
        lanes: ObstacleLanes<2>,
    },
    /// A 3D workspace (only the point robot moves in one).
    Spatial {
        /// Each obstacle with its pose, in scene order.
        parts: Vec<(Pose3, Shared3)>,
        /// All obstacles, laid out for point and segment tests.
        lanes: ObstacleLanes<3>,
    },
}

impl CollisionWorld {
    /// Builds the world for obstacles of one dimension (`dims` is 2 or 3).
    ///
    /// The caller (the scene loader) has checked that every obstacle has that
    /// dimension and positive sizes.
    pub fn build(dims: usize, obstacles: &[Obstacle]) -> Self {
        if dims == 2 {
            let parts: Vec<(Pose2, Shared2)> = obstacles.iter().filter_map(part2).collect();
            let lanes = ObstacleLanes::build(obstacles);
            CollisionWorld::Planar { parts, lanes }
        } else {
            let parts: Vec<(Pose3, Shared3)> = obstacles.iter().filter_map(part3).collect();
            let lanes = ObstacleLanes::build(obstacles);
            CollisionWorld::Spatial { parts, lanes }
        }
    }

    /// The number of obstacles.
    pub fn len(&self) -> usize {
        match self {
            CollisionWorld::Planar { parts, .. } => parts.len(),
            CollisionWorld::Spatial { parts, .. } => parts.len(),
        }
    }

    /// Whether there are no obstacles.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn planar_parts(&self) -> &[(Pose2, Shared2)] {
        match self {
            CollisionWorld::Planar { parts, .. } => parts,
            CollisionWorld::Spatial { .. } => &[],
        }
    }

    fn spatial_parts(&self) -> &[(Pose3, Shared3)] {
        match self {
            CollisionWorld::Spatial { parts, .. } => parts,
            CollisionWorld::Planar { .. } => &[],
        }
    }

    // ---- fast path -------------------------------------------------------

    /// Whether a 2D point touches no obstacle (true in a 3D world).
    pub fn point2_free(&self, p: Vec2) -> bool {
        match self {
            CollisionWorld::Planar { lanes, .. } => lanes.point_free([p.x, p.y]),
            CollisionWorld::Spatial { .. } => true,
        }
    }

    /// Whether the 2D segment `a`–`b` touches no obstacle (exact test).
    pub fn segment2_free(&self, a: Vec2, b: Vec2) -> bool {
        match self {
            CollisionWorld::Planar { lanes, .. } => lanes.segment_free([a.x, a.y], [b.x, b.y]),
            CollisionWorld::Spatial { .. } => true,
        }
    }

    /// Whether a rectangle of half extents `half` at `pose` touches no obstacle
    /// (exact): [`CollisionWorld::rect2_free`] in parry's types.
    pub fn cuboid2_free(&self, pose: &Pose2, half: Vec2) -> bool {
        let t = pose.translation;
        let turn = (pose.rotation.im, pose.rotation.re);
        self.rect2_free([t.x, t.y], turn, [half.x, half.y])
    }

    /// Whether the rectangle with centre `center`, heading given by its
    /// `(sine, cosine)` and half extents `half` touches no obstacle (exact,
    /// through [`ObstacleLanes::rect_free`]; true in a 3D world). The
    /// checker's path for a body's rectangles, which keep their sine and
    /// cosine.
    pub fn rect2_free(&self, center: [f64; 2], turn: (f64, f64), half: [f64; 2]) -> bool {
        match self {
            CollisionWorld::Planar { lanes, .. } => lanes.rect_free(center, turn, half),
            CollisionWorld::Spatial { .. } => true,
        }
    }

    /// Whether a 3D point touches no obstacle (true in a 2D world).
    pub fn point3_free(&self, p: Vec3) -> bool {
        match self {
            CollisionWorld::Spatial { lanes, .. } => lanes.point_free([p.x, p.y, p.z]),
            CollisionWorld::Planar { .. } => true,
        }
    }

    /// Whether the 3D segment `a`–`b` touches no obstacle (exact test).
    pub fn segment3_free(&self, a: Vec3, b: Vec3) -> bool {
        match self {
            CollisionWorld::Spatial { lanes, .. } => {
                lanes.segment_free([a.x, a.y, a.z], [b.x, b.y, b.z])
            }
            CollisionWorld::Planar { .. } => true,
        }
    }

    // ---- audit path ------------------------------------------------------

    /// The first obstacle (scene index) that contains the 2D point.
    pub fn first_hit_point2(&self, p: Vec2) -> Option<usize> {
        let probe = parry2d::shape::Ball::new(0.0);
        self.first_hit2(&Pose2::from_translation(p), &probe)
    }

    /// The first obstacle that the 2D segment `a`–`b` touches.
    pub fn first_hit_segment2(&self, a: Vec2, b: Vec2) -> Option<usize> {
        let seg = parry2d::shape::Segment::new(a, b);
        self.first_hit2(&Pose2::identity(), &seg)
    }

    /// The first obstacle that a rectangle at `pose` touches.
    pub fn first_hit_cuboid2(&self, pose: &Pose2, half: Vec2) -> Option<usize> {
        self.first_hit2(pose, &parry2d::shape::Cuboid::new(half))
    }

    /// The first obstacle that contains the 3D point.
    pub fn first_hit_point3(&self, p: Vec3) -> Option<usize> {
        let probe = parry3d::shape::Ball::new(0.0);
        self.first_hit3(&Pose3::from_translation(p), &probe)
    }

    /// The first obstacle that the 3D segment `a`–`b` touches.
    pub fn first_hit_segment3(&self, a: Vec3, b: Vec3) -> Option<usize> {
        let seg = parry3d::shape::Segment::new(a, b);
        self.first_hit3(&Pose3::identity(), &seg)
    }

    fn first_hit2(&self, pose: &Pose2, shape: &dyn parry2d::shape::Shape) -> Option<usize> {
        self.planar_parts().iter().position(|(p, s)| {
            parry2d::query::intersection_test(pose, shape, p, s.as_ref())
                .map(|r| r.intersecting)
                .unwrap_or(true)
        })
    }

    fn first_hit3(&self, pose: &Pose3, shape: &dyn parry3d::shape::Shape) -> Option<usize> {
        self.spatial_parts().iter().position(|(p, s)| {
            parry3d::query::intersection_test(pose, shape, p, s.as_ref())
                .map(|r| r.intersecting)
                .unwrap_or(true)
        })
    }
}

fn part2(o: &Obstacle) -> Option<(Pose2, Shared2)> {
    match *o {
        Obstacle::Box2d {
            center,
            half_extents,
            angle,
        } => Some((
            Pose2::new(Vec2::new(center[0], center[1]), angle),
            Shared2::cuboid(half_extents[0], half_extents[1]),
        )),
        Obstacle::Ball2d { center, radius } => Some((
            Pose2::translation(center[0], center[1]),
            Shared2::ball(radius),
        )),
        Obstacle::Polygon2d { ref vertices } => {
            // The fan of triangles from vertex 0: parry's convex polygon
            // drops or refuses the thin slivers an imported mesh has, and a
            // triangle is taken as it is.
            let v = |i: usize| Vec2::new(vertices[i][0], vertices[i][1]);
            let fan = (1..vertices.len() - 1)
                .map(|i| (Pose2::identity(), Shared2::triangle(v(0), v(i), v(i + 1))))
                .collect();
            Some((Pose2::identity(), Shared2::compound(fan)))
        }
        _ => None,
    }
}

fn part3(o: &Obstacle) -> Option<(Pose3, Shared3)> {
    match *o {
        Obstacle::Box3d {
            center,
            half_extents,
            rotation,
        } => {
            let q = super::obstacle::box3d_rotation(rotation);
            Some((
                Pose3::from_parts(Vec3::new(center[0], center[1], center[2]), q),
                Shared3::cuboid(half_extents[0], half_extents[1], half_extents[2]),
            ))
        }
        Obstacle::Ball3d { center, radius } => Some((
            Pose3::translation(center[0], center[1], center[2]),
            Shared3::ball(radius),
        )),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn world2() -> CollisionWorld {
        CollisionWorld::build(
            2,
            &[
                Obstacle::Box2d {
                    center: [10.0, 10.0],
                    half_extents: [2.0, 1.0],
                    angle: std::f64::consts::FRAC_PI_2,
                },
                Obstacle::Ball2d {
                    center: [20.0, 5.0],
                    radius: 1.5,
                },
            ],
        )
    }

    #[test]
    fn fast_and_audit_paths_agree_on_points() {
        let w = world2();
        // The box is rotated a quarter turn: it spans y in [8, 12], x in [9, 11].
        for (p, hit) in [
            ((10.0, 11.5), Some(0)),
            ((11.5, 10.0), None),
            ((20.0, 6.0), Some(1)),
            ((0.0, 0.0), None),
        ] {
            let v = Vec2::new(p.0, p.1);
            assert_eq!(w.first_hit_point2(v), hit, "{p:?}");
            assert_eq!(w.point2_free(v), hit.is_none(), "{p:?}");
        }
    }

    #[test]
    fn rectangles_agree_with_the_audit_path_near_and_far() {
        let w = world2();
        // Rectangles on a grid over the scene, every heading, many of them
        // touching or just clear of the two obstacles (edges of the grid
        // fall on the obstacles' sides).
        let mut tested = (0, 0);
        for i in 0..=64 {
            for j in 0..=32 {
                for k in 0..8 {
                    let centre = Vec2::new(4.0 + i as f64 * 0.375, j as f64 * 0.375);
                    let pose = Pose2::new(centre, k as f64 * 0.4);
                    let half = Vec2::new(1.0, 0.25);
                    let hit = w.first_hit_cuboid2(&pose, half).is_some();
                    assert_eq!(w.cuboid2_free(&pose, half), !hit, "{centre:?} {k}");
                    if hit {
                        tested.0 += 1;
                    } else {
                        tested.1 += 1;
                    }
                }
            }
        }
        // Both answers occur often.
        assert!(tested.0 > 500 && tested.1 > 5000, "{tested:?}");
        // No obstacles: every rectangle is free.
        let empty = CollisionWorld::build(2, &[]);
        assert!(empty.cuboid2_free(&Pose2::new(Vec2::new(1.0, 1.0), 0.3), Vec2::new(1.0, 1.0)));
    }

    #[test]
    fn a_thin_sliver_is_where_it_is_on_both_paths() {
        // A sliver an imported mesh had, far from the origin.
        let w = CollisionWorld::build(
            2,
            &[Obstacle::Polygon2d {
                vertices: vec![
                    [2.5626, -29.9888315],
                    [1.0105, -21.7820915],
                    [2.6188, -30.2859915],
                ],
            }],
        );
        for p in [Vec2::new(0.0, 0.0), Vec2::new(1.8, -0.9)] {
            assert!(w.point2_free(p) && w.first_hit_point2(p).is_none(), "{p:?}");
            let pose = Pose2::new(p, 0.3);
            let half = Vec2::new(2.0, 2.0);
            assert!(w.cuboid2_free(&pose, half));
            assert_eq!(w.first_hit_cuboid2(&pose, half), None);
        }
        let on = Vec2::new(2.0, -27.0);
        let pose = Pose2::new(on, 0.0);
        assert!(!w.cuboid2_free(&pose, Vec2::new(1.0, 1.0)));
        assert_eq!(w.first_hit_cuboid2(&pose, Vec2::new(1.0, 1.0)), Some(0));
    }

    #[test]
    fn segments_are_exact() {
        let w = world2();
        let a = Vec2::new(0.0, 10.0);
        let b = Vec2::new(30.0, 10.0);
        assert!(!w.segment2_free(a, b));
        assert_eq!(w.first_hit_segment2(a, b), Some(0));
        // Passing just above the ball's top (y = 6.5).
        let a = Vec2::new(15.0, 6.51);
        let b = Vec2::new(25.0, 6.51);
        assert!(w.segment2_free(a, b));
        assert_eq!(w.first_hit_segment2(a, b), None);
        // Starting inside an obstacle is a hit.
        assert!(!w.segment2_free(Vec2::new(20.0, 5.0), Vec2::new(30.0, 30.0)));
    }

    #[test]
    fn rotated_3d_box() {
        let w = CollisionWorld::build(
            3,
            &[Obstacle::Box3d {
                center: [5.0, 5.0, 5.0],
                half_extents: [3.0, 0.5, 0.5],
                rotation: [0.0, 0.0, std::f64::consts::FRAC_PI_2],
            }],
        );
        assert!(!w.point3_free(Vec3::new(5.0, 7.5, 5.0)));
        assert!(w.point3_free(Vec3::new(7.5, 5.0, 5.0)));
        assert_eq!(w.first_hit_point3(Vec3::new(5.0, 7.5, 5.0)), Some(0));
        assert!(!w.segment3_free(Vec3::new(0.0, 6.0, 5.0), Vec3::new(10.0, 6.0, 5.0)));
    }
}
