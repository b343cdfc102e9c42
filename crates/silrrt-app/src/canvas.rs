//! The 2D canvas's geometry: which obstacle or endpoint is under the
//! pointer, where an obstacle's handles are, and what dragging a handle does.
//! Pure math on world coordinates; the window maps pixels to world points
//! with [`silrrt_render::view::View2`].

use super::edit::{Edit, Selection, center_of};
use silrrt_core::config::Config;
use silrrt_core::geometry::Obstacle;
use silrrt_core::scene::SceneParts;
use silrrt_render::view::View3;

/// A handle of the selected obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Handle {
    /// The body: drag to move.
    Body,
    /// The corner (box) or rim point (ball): drag to resize.
    Resize,
    /// The knob beyond the box's top edge: drag to rotate.
    Rotate,
    /// A polygon's vertex, by index: drag to move it (the polygon stays
    /// convex, or the move is refused).
    Vertex(usize),
}

/// A drag in progress on the canvas: what it grabbed and where.
#[derive(Clone, Copy, Debug)]
pub struct Drag {
    /// What was grabbed.
    pub target: Selection,
    /// Which of its handles.
    pub handle: Handle,
    /// The pointer where the drag started, in world coordinates (2D).
    pub from: [f64; 2],
    /// The grabbed point in the world (3D drags move in its horizontal plane).
    pub grabbed_at: [f64; 3],
}

/// How far beyond a box's edge the rotate knob sits, world units.
pub const ROTATE_KNOB_OFFSET: f64 = 1.5;

/// `p` in the frame of a box centred at `center` and turned by `angle`.
fn to_frame(center: [f64; 2], angle: f64, p: [f64; 2]) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    let (dx, dy) = (p[0] - center[0], p[1] - center[1]);
    [c * dx + s * dy, -s * dx + c * dy]
}

/// The world point at `local` in that frame (inverse of [`to_frame`]).
fn from_frame(center: [f64; 2], angle: f64, local: [f64; 2]) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    let [x, y] = local;
    [center[0] + c * x - s * y, center[1] + s * x + c * y]
}

/// The heading that points a box's rotate knob (on its local +y axis, so
/// heading 0 points it up) from `center` towards `p`, wrapped.
fn knob_heading(center: [f64; 2], p: [f64; 2]) -> f64 {
    let a = (p[1] - center[1]).atan2(p[0] - center[0]) - std::f64::consts::FRAC_PI_2;
    silrrt_core::geometry::angle::wrap(a)
}

/// The world positions of an obstacle's resize and rotate handles (2D; a
/// ball has no rotate handle).
pub fn handles(o: &Obstacle) -> Vec<(Handle, [f64; 2])> {
    match *o {
        Obstacle::Box2d {
            center,
            half_extents: h,
            angle,
        } => {
            let local = |x: f64, y: f64| from_frame(center, angle, [x, y]);
            vec![
                (Handle::Resize, local(h[0], h[1])),
                (Handle::Rotate, local(0.0, h[1] + ROTATE_KNOB_OFFSET)),
            ]
        }
        Obstacle::Ball2d { center, radius } => {
            vec![(Handle::Resize, [center[0] + radius, center[1]])]
        }
        Obstacle::Polygon2d { ref vertices } => vertices
            .iter()
            .enumerate()
            .map(|(k, v)| (Handle::Vertex(k), *v))
            .collect(),
        _ => Vec::new(),
    }
}

/// Whether world point `p` lies inside a 2D obstacle.
pub fn contains(o: &Obstacle, p: [f64; 2]) -> bool {
    match *o {
        Obstacle::Box2d {
            center,
            half_extents: h,
            angle,
        } => {
            let [lx, ly] = to_frame(center, angle, p);
            lx.abs() <= h[0] && ly.abs() <= h[1]
        }
        Obstacle::Ball2d { center, radius } => (p[0] - center[0]).hypot(p[1] - center[1]) <= radius,
        Obstacle::Polygon2d { ref vertices } => silrrt_core::geometry::polygon::edges(vertices)
            .all(|(a, b)| silrrt_core::geometry::polygon::cross(a, b, p) >= 0.0),
        _ => false,
    }
}

/// What a press at world point `p` picks, within `tolerance` world units
/// of a handle or an endpoint: the selected obstacle's handles first, then
/// the start and goal, then the topmost (last) obstacle under the pointer.
pub fn pick(
    parts: &SceneParts,
    selected: Selection,
    p: [f64; 2],
    tolerance: f64,
) -> Option<(Selection, Handle)> {
    let near = |q: [f64; 2]| (q[0] - p[0]).hypot(q[1] - p[1]) <= tolerance;
    if let Selection::Obstacle(i) = selected
        && let Some(o) = parts.obstacles.get(i)
        && let Some((h, _)) = handles(o).into_iter().find(|(_, at)| near(*at))
    {
        return Some((selected, h));
    }
    if near([parts.start[0], parts.start[1]]) {
        return Some((Selection::Start, Handle::Body));
    }
    if near([parts.goal[0], parts.goal[1]]) {
        return Some((Selection::Goal, Handle::Body));
    }
    parts
        .obstacles
        .iter()
        .rposition(|o| contains(o, p))
        .map(|i| (Selection::Obstacle(i), Handle::Body))
}

/// The world positions of a 3D obstacle's handles, in its horizontal
/// (yaw) frame: resize at the box's top corner or the ball's rim, rotate
/// (boxes, about z) beyond the box's +y face at the centre's height.
pub fn handles3(o: &Obstacle) -> Vec<(Handle, [f64; 3])> {
    match *o {
        Obstacle::Box3d {
            center: c,
            half_extents: h,
            rotation,
        } => {
            let at = |x: f64, y: f64, z: f64| {
                let [wx, wy] = from_frame([c[0], c[1]], rotation[2], [x, y]);
                [wx, wy, c[2] + z]
            };
            vec![
                (Handle::Resize, at(h[0], h[1], h[2])),
                (Handle::Rotate, at(0.0, h[1] + ROTATE_KNOB_OFFSET, 0.0)),
            ]
        }
        Obstacle::Ball3d { center: c, radius } => {
            vec![(Handle::Resize, [c[0] + radius, c[1], c[2]])]
        }
        _ => Vec::new(),
    }
}

/// What a press picks in 3D: the target, the handle, and the world point
/// grabbed (whose height is the plane the drag moves in).
pub type Pick3 = (Selection, Handle, [f64; 3]);

/// What a press at pixel position `px` picks in a 3D view: a handle of
/// the selected obstacle, else the start, the goal or the obstacle whose
/// centre is drawn within `tolerance_px` of it, the nearest first.
pub fn pick3(
    parts: &SceneParts,
    selected: Selection,
    view: &View3,
    px: [f32; 2],
    tolerance_px: f32,
) -> Option<Pick3> {
    let q3 = |q: &Config| [q[0], q[1], if q.dims() > 2 { q[2] } else { 0.0 }];
    let mut candidates = Vec::new();
    if let Selection::Obstacle(i) = selected
        && let Some(o) = parts.obstacles.get(i)
    {
        candidates.extend(handles3(o).into_iter().map(|(h, at)| (selected, h, at)));
    }
    candidates.push((Selection::Start, Handle::Body, q3(&parts.start)));
    candidates.push((Selection::Goal, Handle::Body, q3(&parts.goal)));
    candidates.extend(
        parts
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| (Selection::Obstacle(i), Handle::Body, center_of(o))),
    );
    candidates
        .into_iter()
        .filter_map(|(sel, h, c)| {
            let at = view.px_of(glam::Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32))?;
            let d = (at[0] - px[0]).hypot(at[1] - px[1]);
            // Handles win ties with the bodies they sit on.
            let rank = if h == Handle::Body {
                d
            } else {
                d - tolerance_px
            };
            (d <= tolerance_px).then_some((rank, (sel, h, c)))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, pick)| pick)
}

/// The edit that dragging a resize or rotate handle of 3D obstacle `i`
/// makes, the pointer at `p` in the handle's horizontal plane.
pub fn handle_edit3(parts: &SceneParts, i: usize, handle: Handle, p: [f64; 2]) -> Option<Edit> {
    let o = parts.obstacles.get(i)?.clone();
    let edited = match (o, handle) {
        (
            Obstacle::Box3d {
                center: c,
                half_extents: h,
                rotation,
            },
            Handle::Resize,
        ) => {
            let [lx, ly] = to_frame([c[0], c[1]], rotation[2], p);
            Obstacle::Box3d {
                center: c,
                half_extents: [lx.abs(), ly.abs(), h[2]],
                rotation,
            }
        }
        (
            Obstacle::Box3d {
                center: c,
                half_extents,
                rotation,
            },
            Handle::Rotate,
        ) => {
            let yaw = knob_heading([c[0], c[1]], p);
            Obstacle::Box3d {
                center: c,
                half_extents,
                rotation: [rotation[0], rotation[1], yaw],
            }
        }
        (Obstacle::Ball3d { center: c, .. }, Handle::Resize) => Obstacle::Ball3d {
            center: c,
            radius: (p[0] - c[0]).hypot(p[1] - c[1]),
        },
        _ => return None,
    };
    Some(Edit::SetObstacle(i, edited))
}

/// The edit that dragging `handle` of `target` makes, the pointer now at
/// world point `p` and having started at `from` (moves keep the grab offset).
pub fn drag_edit(
    parts: &SceneParts,
    target: Selection,
    handle: Handle,
    from: [f64; 2],
    p: [f64; 2],
    grabbed_at: [f64; 3],
) -> Option<Edit> {
    let moved = |c: [f64; 3]| [c[0] + p[0] - from[0], c[1] + p[1] - from[1], c[2]];
    match target {
        Selection::None => None,
        Selection::Start | Selection::Goal => {
            let q = if target == Selection::Start {
                parts.start
            } else {
                parts.goal
            };
            let mut v = q.as_slice().to_vec();
            let to = moved(grabbed_at);
            v[0] = to[0];
            v[1] = to[1];
            let q = Config::from_slice(&v)?;
            Some(if target == Selection::Start {
                Edit::SetStart(q)
            } else {
                Edit::SetGoal(q)
            })
        }
        Selection::Obstacle(i) => {
            let o = parts.obstacles.get(i)?;
            match handle {
                Handle::Body => Some(Edit::MoveObstacle(i, moved(grabbed_at))),
                Handle::Vertex(k) => Some(Edit::MoveVertex(i, k, p)),
                Handle::Resize => Some(Edit::SetObstacle(i, resized(o, p))),
                Handle::Rotate => Some(Edit::SetObstacle(i, rotated(o, p))),
            }
        }
    }
}

/// The obstacle with its corner (box, in its own frame) or rim at `p`.
fn resized(o: &Obstacle, p: [f64; 2]) -> Obstacle {
    let c = center_of(o);
    match o.clone() {
        Obstacle::Box2d { center, angle, .. } => {
            let [lx, ly] = to_frame(center, angle, p);
            Obstacle::Box2d {
                center,
                half_extents: [lx.abs(), ly.abs()],
                angle,
            }
        }
        Obstacle::Ball2d { center, .. } => Obstacle::Ball2d {
            center,
            radius: (p[0] - c[0]).hypot(p[1] - c[1]),
        },
        other => other,
    }
}

/// The box turned so that its rotate knob points at `p`.
fn rotated(o: &Obstacle, p: [f64; 2]) -> Obstacle {
    match o.clone() {
        Obstacle::Box2d {
            center,
            half_extents,
            ..
        } => Obstacle::Box2d {
            center,
            half_extents,
            angle: knob_heading(center, p),
        },
        other => other,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use silrrt_core::scene::Scene;

    fn parts() -> SceneParts {
        let mut p = Scene::from_json("t", include_str!("../../../scenes/2d-two-rooms.json"))
            .unwrap()
            .parts();
        p.obstacles = vec![Obstacle::Box2d {
            center: [16.0, 16.0],
            half_extents: [4.0, 1.0],
            angle: 0.0,
        }];
        p
    }

    #[test]
    fn picking_prefers_handles_then_endpoints_then_bodies() {
        let p = parts();
        let sel = Selection::Obstacle(0);
        assert_eq!(
            pick(&p, sel, [20.0, 17.0], 0.3),
            Some((sel, Handle::Resize))
        );
        assert_eq!(
            pick(&p, sel, [16.0, 18.5], 0.3),
            Some((sel, Handle::Rotate))
        );
        assert_eq!(
            pick(&p, Selection::None, [15.0, 16.5], 0.3),
            Some((sel, Handle::Body))
        );
        let s = [p.start[0], p.start[1]];
        assert_eq!(
            pick(&p, Selection::None, s, 0.3),
            Some((Selection::Start, Handle::Body))
        );
        assert_eq!(pick(&p, Selection::None, [1.0, 30.0], 0.3), None);
    }

    #[test]
    fn dragging_handles_moves_resizes_and_rotates() {
        let p = parts();
        let sel = Selection::Obstacle(0);
        let grab = [16.0, 16.0, 0.0];
        let e = drag_edit(&p, sel, Handle::Body, [15.0, 16.0], [18.0, 20.0], grab);
        assert_eq!(e, Some(Edit::MoveObstacle(0, [19.0, 20.0, 0.0])));
        match drag_edit(&p, sel, Handle::Resize, [0.0; 2], [19.0, 18.0], grab) {
            Some(Edit::SetObstacle(0, Obstacle::Box2d { half_extents, .. })) => {
                assert_eq!(half_extents, [3.0, 2.0])
            }
            other => panic!("{other:?}"),
        }
        match drag_edit(&p, sel, Handle::Rotate, [0.0; 2], [10.0, 16.0], grab) {
            Some(Edit::SetObstacle(0, Obstacle::Box2d { angle, .. })) => {
                assert!(
                    (angle - std::f64::consts::FRAC_PI_2).abs() < 1e-12,
                    "{angle}"
                )
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn polygon_vertices_are_handles_and_drags_move_them() {
        let mut p = parts();
        p.obstacles = vec![Obstacle::Polygon2d {
            vertices: vec![[10.0, 10.0], [14.0, 10.0], [12.0, 14.0]],
        }];
        let sel = Selection::Obstacle(0);
        assert_eq!(
            pick(&p, Selection::None, [12.0, 11.0], 0.3),
            Some((sel, Handle::Body))
        );
        assert_eq!(pick(&p, Selection::None, [10.5, 13.0], 0.3), None);
        assert_eq!(
            pick(&p, sel, [14.1, 10.1], 0.3),
            Some((sel, Handle::Vertex(1)))
        );
        let e = drag_edit(&p, sel, Handle::Vertex(2), [0.0; 2], [12.0, 16.0], [0.0; 3]);
        assert_eq!(e, Some(Edit::MoveVertex(0, 2, [12.0, 16.0])));
    }

    #[test]
    fn picking_in_3d_finds_centres_and_handles() {
        let mut p = Scene::from_json("t", include_str!("../../../scenes/3d-window.json"))
            .unwrap()
            .parts();
        p.obstacles = vec![Obstacle::Box3d {
            center: [16.0, 16.0, 16.0],
            half_extents: [3.0, 2.0, 4.0],
            rotation: [0.0; 3],
        }];
        let view = View3::new(
            &silrrt_render::view::OrbitCamera::default(),
            &p.bounds,
            [640, 480],
        );
        let px = |c: [f64; 3]| {
            view.px_of(glam::Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32))
                .unwrap()
        };
        let c = center_of(&p.obstacles[0]);
        let at = px(c);
        let body = pick3(&p, Selection::None, &view, [at[0] + 3.0, at[1]], 10.0);
        assert_eq!(body, Some((Selection::Obstacle(0), Handle::Body, c)));
        let sel = Selection::Obstacle(0);
        let corner = [19.0, 18.0, 20.0];
        let got = pick3(&p, sel, &view, px(corner), 10.0);
        assert_eq!(got, Some((sel, Handle::Resize, corner)));
        let far = [at[0] + 300.0, at[1] + 300.0];
        assert!(pick3(&p, sel, &view, far, 10.0).is_none_or(|(s, _, _)| s != sel));
        // Resize in the corner's plane, then rotate about z.
        match handle_edit3(&p, 0, Handle::Resize, [20.0, 13.0]) {
            Some(Edit::SetObstacle(0, Obstacle::Box3d { half_extents, .. })) => {
                assert_eq!(half_extents, [4.0, 3.0, 4.0])
            }
            other => panic!("{other:?}"),
        }
        match handle_edit3(&p, 0, Handle::Rotate, [10.0, 16.0]) {
            Some(Edit::SetObstacle(0, Obstacle::Box3d { rotation, .. })) => {
                assert!((rotation[2] - std::f64::consts::FRAC_PI_2).abs() < 1e-12)
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(handle_edit3(&p, 0, Handle::Body, [0.0; 2]), None);
    }

    #[test]
    fn dragging_the_start_keeps_its_other_coordinates() {
        let p = parts();
        let grab = [p.start[0], p.start[1], 0.0];
        let e = drag_edit(
            &p,
            Selection::Start,
            Handle::Body,
            [0.0; 2],
            [1.0, 2.0],
            grab,
        );
        match e {
            Some(Edit::SetStart(q)) => {
                assert_eq!(q.dims(), p.start.dims());
                assert_eq!(q[0], p.start[0] + 1.0);
            }
            other => panic!("{other:?}"),
        }
    }
}
