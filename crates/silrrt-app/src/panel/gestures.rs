//! The canvas: the rendered scene and what the pointer does on it (grab,
//! drag as one undo step, pan or orbit on empty space, select on click,
//! zoom), with the selection's handles drawn on top.

use super::{BAD, HANDLE, PICK_POINTS};
use crate::App;
use crate::canvas::{self, Drag, Handle};
use crate::edit::{Edit, Selection, center_of};
use egui::{Color32, Pos2, Rect, Sense, Stroke, Ui, Vec2};
use silrrt_render::view::{View2, View3};

/// One canvas's answers to the pointer; [`Gesture::run`] is the gesture
/// flow both canvases share (grab on press, edit while dragging as one undo
/// step, camera moves on empty space, select on click).
struct Gesture<'a> {
    /// What a press at this point grabs, if anything.
    grab: &'a dyn Fn(Pos2) -> Option<Drag>,
    /// The edit a grabbed drag makes with the pointer here.
    edit: &'a dyn Fn(&Drag, Pos2) -> Option<Edit>,
    /// A drag that grabbed nothing moves the camera by this delta (points).
    free: &'a dyn Fn(&mut App, Vec2),
    /// What a click here selects.
    click: &'a dyn Fn(Pos2) -> Selection,
}

impl Gesture<'_> {
    fn run(&self, app: &mut App, ui: &Ui, response: &egui::Response) {
        // A drag picks what was under the pointer when the button went
        // down, not where it is once the drag threshold is passed.
        let press = ui
            .ctx()
            .input(|i| i.pointer.press_origin())
            .or(response.interact_pointer_pos());
        if response.drag_started()
            && let Some(p) = press
        {
            app.drag = (self.grab)(p);
            if let Some(d) = app.drag {
                app.workbench.selection = d.target;
                app.workbench.begin_gesture();
            }
        }
        if response.dragged() {
            match (app.drag, response.interact_pointer_pos()) {
                (Some(d), Some(p)) => {
                    if let Some(e) = (self.edit)(&d, p) {
                        let _ = app.workbench.apply(&e);
                    }
                }
                (None, _) => {
                    (self.free)(app, response.drag_delta());
                    app.workbench.dirty = true;
                }
                _ => {}
            }
        }
        if response.drag_stopped() {
            app.drag = None;
            app.workbench.end_gesture();
        }
        if response.clicked()
            && let Some(p) = response.interact_pointer_pos()
        {
            app.workbench.selection = (self.click)(p);
            app.workbench.dirty = true;
        }
    }
}

/// The canvas: the rendered scene, mouse editing (2D), orbit (3D), zoom.
pub(super) fn canvas_ui(app: &mut App, ui: &mut Ui, scene_texture: Option<egui::TextureId>) {
    let size = ui.available_size().max(Vec2::splat(16.0));
    let (rect, response) = ui.allocate_exact_size(size, Sense::click_and_drag());
    let ppp = ui.ctx().pixels_per_point();
    app.canvas_px = [
        (rect.width() * ppp).round().max(1.0) as u32,
        (rect.height() * ppp).round().max(1.0) as u32,
    ];
    let painter = ui.painter_at(rect);
    match scene_texture {
        Some(id) => {
            let uv = Rect::from_min_max(Pos2::ZERO, Pos2::new(1.0, 1.0));
            painter.image(id, rect, uv, Color32::WHITE);
        }
        None => {
            painter.rect_filled(rect, 0.0, Color32::from_gray(30));
            let why = app
                .workbench
                .flags()
                .scene
                .clone()
                .unwrap_or_else(|| "nothing to draw".into());
            painter.text(
                rect.center(),
                egui::Align2::CENTER_CENTER,
                why,
                egui::FontId::proportional(16.0),
                BAD,
            );
        }
    }
    let parts = app.workbench.parts().clone();
    if parts.robot.workspace_dims() == 3 {
        canvas3(app, ui, &response, rect, &painter);
        return;
    }
    let view = View2::fit(&parts.bounds, app.canvas_px).pan_zoom(app.workbench.view.pan_zoom);
    let to_world = |p: Pos2| {
        let w = view.world_of([(p.x - rect.min.x) * ppp, (p.y - rect.min.y) * ppp]);
        [w.x as f64, w.y as f64]
    };
    let to_screen = |w: [f64; 2]| {
        let px = view.px_of(glam::Vec2::new(w[0] as f32, w[1] as f32));
        Pos2::new(rect.min.x + px[0] / ppp, rect.min.y + px[1] / ppp)
    };
    let tolerance = (PICK_POINTS * ppp * view.world_per_px()) as f64;

    // Zoom about the pointer.
    if response.hovered() {
        let scroll = ui.ctx().input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0
            && let Some(p) = response.hover_pos()
        {
            let before = to_world(p);
            let pz = &mut app.workbench.view.pan_zoom;
            pz.zoom = (pz.zoom * (scroll * 0.002).exp()).clamp(0.2, 50.0);
            let v2 = View2::fit(&parts.bounds, app.canvas_px).pan_zoom(*pz);
            let after = v2.world_of([(p.x - rect.min.x) * ppp, (p.y - rect.min.y) * ppp]);
            pz.pan[0] += before[0] as f32 - after.x;
            pz.pan[1] += before[1] as f32 - after.y;
            app.workbench.dirty = true;
        }
    }

    let selected = app.workbench.selection;
    let grab = |p: Pos2| {
        let w = to_world(p);
        canvas::pick(&parts, selected, w, tolerance).map(|(target, handle)| {
            let grabbed_at = match target {
                Selection::Obstacle(i) => center_of(&parts.obstacles[i]),
                Selection::Start => [parts.start[0], parts.start[1], 0.0],
                Selection::Goal => [parts.goal[0], parts.goal[1], 0.0],
                Selection::None => [0.0; 3],
            };
            Drag {
                target,
                handle,
                from: w,
                grabbed_at,
            }
        })
    };
    let gesture = Gesture {
        grab: &grab,
        edit: &|d: &Drag, p: Pos2| {
            canvas::drag_edit(
                &parts,
                d.target,
                d.handle,
                d.from,
                to_world(p),
                d.grabbed_at,
            )
        },
        // Empty space: pan.
        free: &|app: &mut App, d: Vec2| {
            let delta = d * ppp * view.world_per_px();
            let pz = &mut app.workbench.view.pan_zoom;
            pz.pan[0] -= delta.x;
            pz.pan[1] += delta.y;
        },
        click: &|p: Pos2| {
            canvas::pick(&parts, Selection::None, to_world(p), tolerance)
                .map_or(Selection::None, |(s, _)| s)
        },
    };
    gesture.run(app, ui, &response);

    // The selection and its handles, on top of the picture.
    let stroke = Stroke::new(2.0, HANDLE);
    match app.workbench.selection {
        Selection::Obstacle(i) => {
            if let Some(o) = parts.obstacles.get(i) {
                let c = center_of(o);
                painter.circle_stroke(to_screen([c[0], c[1]]), 4.0, stroke);
                for (h, at) in canvas::handles(o) {
                    draw_handle(&painter, to_screen([c[0], c[1]]), h, to_screen(at));
                }
            }
        }
        Selection::Start | Selection::Goal => {
            let q = if app.workbench.selection == Selection::Start {
                parts.start
            } else {
                parts.goal
            };
            painter.circle_stroke(to_screen([q[0], q[1]]), 10.0, stroke);
        }
        Selection::None => {}
    }
}

/// Draws a handle at `at`: a knob on a stalk from `centre` for rotation, a
/// ring on a polygon's vertex, a square for resizing.
fn draw_handle(painter: &egui::Painter, centre: Pos2, handle: Handle, at: Pos2) {
    let stroke = Stroke::new(2.0, HANDLE);
    match handle {
        Handle::Rotate => {
            painter.line_segment([centre, at], stroke);
            painter.circle_filled(at, 6.0, HANDLE);
        }
        Handle::Vertex(_) => {
            painter.circle_stroke(at, 5.0, stroke);
        }
        Handle::Resize | Handle::Body => {
            painter.rect_filled(Rect::from_center_size(at, Vec2::splat(10.0)), 1.0, HANDLE);
        }
    }
}

/// The 3D canvas: drag an obstacle, the start or the goal to move it in
/// its horizontal plane; drag elsewhere to orbit; wheel to zoom.
fn canvas3(app: &mut App, ui: &Ui, response: &egui::Response, rect: Rect, painter: &egui::Painter) {
    let parts = app.workbench.parts().clone();
    let ppp = ui.ctx().pixels_per_point();
    let view = View3::new(&app.workbench.view.camera, &parts.bounds, app.canvas_px);
    let px = |p: Pos2| [(p.x - rect.min.x) * ppp, (p.y - rect.min.y) * ppp];
    let on_plane = |p: Pos2, z: f64| {
        view.on_plane_z(px(p), z as f32)
            .map(|w| [w.x as f64, w.y as f64])
    };
    let tolerance = PICK_POINTS * 1.5 * ppp;
    let selected = app.workbench.selection;
    let grab = |p: Pos2| {
        let (target, handle, grabbed) = canvas::pick3(&parts, selected, &view, px(p), tolerance)?;
        let grabbed_at = match (target, handle) {
            (Selection::Obstacle(i), Handle::Body) => center_of(&parts.obstacles[i]),
            _ => grabbed,
        };
        Some(Drag {
            target,
            handle,
            from: on_plane(p, grabbed[2])?,
            grabbed_at,
        })
    };
    let gesture = Gesture {
        grab: &grab,
        edit: &|d: &Drag, p: Pos2| {
            let to = on_plane(p, d.grabbed_at[2])?;
            match (d.handle, d.target) {
                (Handle::Body, _) => {
                    canvas::drag_edit(&parts, d.target, d.handle, d.from, to, d.grabbed_at)
                }
                (h, Selection::Obstacle(i)) => canvas::handle_edit3(&parts, i, h, to),
                _ => None,
            }
        },
        // Elsewhere: orbit.
        free: &|app: &mut App, d: Vec2| {
            let cam = &mut app.workbench.view.camera;
            cam.yaw -= d.x * 0.01;
            cam.pitch = (cam.pitch + d.y * 0.01).clamp(-1.5, 1.5);
        },
        click: &|p: Pos2| {
            canvas::pick3(&parts, Selection::None, &view, px(p), tolerance)
                .map_or(Selection::None, |(s, _, _)| s)
        },
    };
    gesture.run(app, ui, response);
    if response.hovered() {
        let scroll = ui.ctx().input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            let cam = &mut app.workbench.view.camera;
            cam.distance = (cam.distance * (-scroll * 0.002).exp()).clamp(0.3, 6.0);
            app.workbench.dirty = true;
        }
    }
    let selected = match app.workbench.selection {
        Selection::Obstacle(i) => parts.obstacles.get(i).map(center_of),
        Selection::Start => Some([parts.start[0], parts.start[1], parts.start[2]]),
        Selection::Goal => Some([parts.goal[0], parts.goal[1], parts.goal[2]]),
        Selection::None => None,
    };
    let screen = |c: [f64; 3]| {
        view.px_of(glam::Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32))
            .map(|at| Pos2::new(rect.min.x + at[0] / ppp, rect.min.y + at[1] / ppp))
    };
    let stroke = Stroke::new(2.0, HANDLE);
    if let Some(p) = selected.and_then(screen) {
        painter.circle_stroke(p, 8.0, stroke);
        if let Selection::Obstacle(i) = app.workbench.selection
            && let Some(o) = parts.obstacles.get(i)
        {
            for (h, at) in canvas::handles3(o) {
                if let Some(q) = screen(at) {
                    draw_handle(painter, p, h, q);
                }
            }
        }
    }
}
