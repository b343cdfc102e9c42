//! Reference costs for path quality: the exact shortest path for the 2D
//! point robot (a visibility graph over the obstacles inflated by a tiny
//! margin, balls as fine polygons), and a long anytime BiRRT* run for the
//! other robots.

use silrrt_core::geometry::obstacle::{Obstacle, rect_corners};
use silrrt_core::geometry::world::Vec2;
use silrrt_core::planner::{PlanSettings, bidir, plan_uniform};
use silrrt_core::robot::Robot;
use silrrt_core::scene::Scene;

/// Outward margin of the inflated obstacles, in distance units.
pub const MARGIN: f64 = 1e-6;
/// Sides of the polygon that stands in for a ball.
pub const BALL_SIDES: usize = 64;
/// Samples of the anytime BiRRT* reference for the other robots.
pub const REFERENCE_SAMPLES: usize = 5000;

/// The corners of an obstacle's inflated outline, counter-clockwise.
fn inflated_outline(o: &Obstacle) -> Vec<[f64; 2]> {
    match *o {
        Obstacle::Box2d {
            center,
            half_extents,
            angle,
        } => {
            // Pushing every side out by MARGIN moves each corner along its
            // diagonal by MARGIN·√2 in the box's frame: same as growing the
            // half extents by MARGIN.
            rect_corners(
                center,
                [half_extents[0] + MARGIN, half_extents[1] + MARGIN],
                angle,
            )
            .to_vec()
        }
        Obstacle::Ball2d { center, radius } => {
            // A circumscribed polygon contains the disc; its corners lie at
            // radius / cos(π / n).
            let r = (radius + MARGIN) / (std::f64::consts::PI / BALL_SIDES as f64).cos();
            (0..BALL_SIDES)
                .map(|k| {
                    let a = std::f64::consts::TAU * k as f64 / BALL_SIDES as f64;
                    [center[0] + r * a.cos(), center[1] + r * a.sin()]
                })
                .collect()
        }
        Obstacle::Polygon2d { ref vertices } => {
            // Each side pushed out by MARGIN: a corner moves to where its two
            // sides' offset lines meet, `v + MARGIN (n1 + n2) / (1 + n1·n2)`
            // for the sides' unit outward normals.
            let n = vertices.len();
            let normal = |a: [f64; 2], b: [f64; 2]| {
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                let len = dx.hypot(dy);
                [dy / len, -dx / len]
            };
            (0..n)
                .map(|i| {
                    let v = vertices[i];
                    let n1 = normal(vertices[(i + n - 1) % n], v);
                    let n2 = normal(v, vertices[(i + 1) % n]);
                    let k = MARGIN / (1.0 + n1[0] * n2[0] + n1[1] * n2[1]);
                    [v[0] + k * (n1[0] + n2[0]), v[1] + k * (n1[1] + n2[1])]
                })
                .collect()
        }
        _ => Vec::new(),
    }
}

/// The exact shortest collision-free path length from start to goal for a
/// `point2d` scene, or `None` when the robot is another one or no path exists.
pub fn shortest_path_2d(scene: &Scene) -> Option<f64> {
    if scene.robot != Robot::Point2d {
        return None;
    }
    let world = scene.world();
    let b = &scene.bounds;
    let mut nodes = vec![
        [scene.start[0], scene.start[1]],
        [scene.goal[0], scene.goal[1]],
    ];
    for o in &scene.obstacles {
        for p in inflated_outline(o) {
            if b.contains2(p[0], p[1]) && world.point2_free(Vec2::new(p[0], p[1])) {
                nodes.push(p);
            }
        }
    }
    let n = nodes.len();
    let v = |i: usize| Vec2::new(nodes[i][0], nodes[i][1]);
    // Dijkstra on the dense visibility graph (edges tested lazily).
    let mut dist = vec![f64::INFINITY; n];
    let mut done = vec![false; n];
    dist[0] = 0.0;
    for _ in 0..n {
        let u = (0..n)
            .filter(|&i| !done[i] && dist[i].is_finite())
            .min_by(|&a, &b| dist[a].total_cmp(&dist[b]))?;
        if u == 1 {
            return Some(dist[1]);
        }
        done[u] = true;
        for w in 0..n {
            if done[w] {
                continue;
            }
            let d = dist[u] + (v(w) - v(u)).length();
            if d < dist[w] && world.segment2_free(v(u), v(w)) {
                dist[w] = d;
            }
        }
    }
    dist[1].is_finite().then_some(dist[1])
}

/// The reference cost of a scene: the exact optimum for `point2d`, else the
/// best of a BiRRT* run refined for [`REFERENCE_SAMPLES`] samples (seed 0).
pub fn reference_cost(scene: &Scene) -> Option<f64> {
    if scene.robot == Robot::Point2d {
        return shortest_path_2d(scene);
    }
    let settings = PlanSettings {
        max_samples: REFERENCE_SAMPLES,
        anytime: true,
        ..PlanSettings::default()
    };
    plan_uniform(scene, &bidir::BiRrtStar, &settings).cost
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(json: &str) -> Scene {
        Scene::from_json("t.json", json).unwrap()
    }

    #[test]
    fn straight_line_when_nothing_is_in_the_way() {
        let s = scene(
            r#"{"version":1,"name":"e","robot":{"kind":"point2d"},
            "bounds":{"min":[0,0],"max":[10,10]},"obstacles":[],
            "start":[1,1],"goal":[4,5]}"#,
        );
        assert!((shortest_path_2d(&s).unwrap() - 5.0).abs() < 1e-9);
    }

    #[test]
    fn around_a_polygon_by_its_corners() {
        // A triangle with its apex at (5, 7) and base from (3, 3) to (7, 3):
        // from (5, 1) to (5, 9) the way round goes by a base corner, from
        // which the goal is in sight (the side to the apex is steeper).
        let s = scene(
            r#"{"version":1,"name":"p","robot":{"kind":"point2d"},
            "bounds":{"min":[0,0],"max":[10,10]},
            "obstacles":[{"polygon":{"vertices":[[3,3],[7,3],[5,7]]}}],
            "start":[5,1],"goal":[5,9]}"#,
        );
        let want = 8f64.sqrt() + 40f64.sqrt();
        let got = shortest_path_2d(&s).unwrap();
        assert!((got - want).abs() < 1e-4, "{got} vs {want}");
    }

    #[test]
    fn around_a_box_by_its_corners() {
        // A 2×2 box centred at (5, 5); start and goal on the same horizontal
        // line through it: the shortest path goes over a corner pair.
        let s = scene(
            r#"{"version":1,"name":"b","robot":{"kind":"point2d"},
            "bounds":{"min":[0,0],"max":[10,10]},
            "obstacles":[{"box":{"center":[5,5],"half_extents":[1,1]}}],
            "start":[2,5],"goal":[8,5]}"#,
        );
        let want = 2.0 * (2f64 * 2.0 + 1.0).sqrt() + 2.0;
        let got = shortest_path_2d(&s).unwrap();
        assert!((got - want).abs() < 1e-4, "{got} vs {want}");
    }

    #[test]
    fn around_a_ball_close_to_the_true_arc() {
        let s = scene(
            r#"{"version":1,"name":"c","robot":{"kind":"point2d"},
            "bounds":{"min":[-10,-10],"max":[10,10]},
            "obstacles":[{"ball":{"center":[0,0],"radius":1}}],
            "start":[-3,0],"goal":[3,0]}"#,
        );
        // Tangent segments plus the arc between the tangent points.
        let d = 3.0f64;
        let tangent = (d * d - 1.0).sqrt();
        let arc = std::f64::consts::PI - 2.0 * (1.0 / d).acos();
        let want = 2.0 * tangent + arc;
        let got = shortest_path_2d(&s).unwrap();
        assert!(got >= want - 1e-6 && got < want * 1.001, "{got} vs {want}");
    }
}
