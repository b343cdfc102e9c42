//! The egui side: the side panel over [`super::App`]'s state, the canvas's
//! mouse handling (through [`super::canvas`]), the handle overlay, and the
//! shortcut overlay. Everything here reads and edits the state; the window
//! shell only renders.

use super::App;
use super::canvas::{self, Handle};
use super::edit::{Edit, Selection, center_of};
use super::run::PlannerChoice;
use crate::config::Config;
use crate::geometry::Obstacle;
use crate::model::BackendKind;
use crate::render::view::{View2, View3};
use crate::robot::{Rigid2d, Robot, Snake2d};
use egui::{Color32, Key, Modifiers, Pos2, Rect, Sense, Stroke, Ui, Vec2};
use std::path::PathBuf;

/// Colour of flagged problems.
const BAD: Color32 = Color32::from_rgb(220, 70, 60);
/// Colour of the selection and its handles.
const HANDLE: Color32 = Color32::from_rgb(255, 200, 40);
/// Pointer tolerance for handles, in points.
const PICK_POINTS: f32 = 9.0;

/// A drag on the canvas.
#[derive(Clone, Copy, Debug)]
pub struct Drag {
    target: Selection,
    handle: Handle,
    from: [f64; 2],
    grabbed_at: [f64; 3],
}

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
                app.bench.selection = d.target;
                app.bench.begin_gesture();
            }
        }
        if response.dragged() {
            match (app.drag, response.interact_pointer_pos()) {
                (Some(d), Some(p)) => {
                    if let Some(e) = (self.edit)(&d, p) {
                        let _ = app.bench.apply(&e);
                    }
                }
                (None, _) => {
                    (self.free)(app, response.drag_delta());
                    app.bench.dirty = true;
                }
                _ => {}
            }
        }
        if response.drag_stopped() {
            app.drag = None;
            app.bench.end_gesture();
        }
        if response.clicked()
            && let Some(p) = response.interact_pointer_pos()
        {
            app.bench.selection = (self.click)(p);
            app.bench.dirty = true;
        }
    }
}

/// Draws the whole UI for one frame: the side panel, the canvas (showing
/// `scene_texture` when there is one) and the help overlay.
pub fn ui(app: &mut App, ui: &mut Ui, scene_texture: Option<egui::TextureId>) {
    shortcuts(app, ui.ctx());
    egui::Panel::left("workbench-panel")
        .resizable(true)
        .default_size(330.0)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| side_panel(app, ui));
        });
    egui::CentralPanel::default().show(ui, |ui| canvas_ui(app, ui, scene_texture));
    help_overlay(app, ui.ctx());
    let dt = ui.ctx().input(|i| i.stable_dt).min(0.1);
    app.bench.tick(dt);
    if app.wsil.poll() {
        app.bench.dirty = true;
    }
    let animating = app.bench.replay.as_ref().is_some_and(|r| r.playing);
    if animating || app.wsil.running() {
        ui.ctx().request_repaint();
    }
}

fn shortcuts(app: &mut App, ctx: &egui::Context) {
    if ctx.egui_wants_keyboard_input() {
        return;
    }
    let (mut undo, mut redo, mut save) = (false, false, false);
    let mut keys = Vec::new();
    ctx.input_mut(|i| {
        undo = i.consume_key(Modifiers::COMMAND, Key::Z);
        redo = i.consume_key(Modifiers::COMMAND, Key::Y)
            || i.consume_key(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
        save = i.consume_key(Modifiers::COMMAND, Key::S);
        for k in [
            Key::Space,
            Key::S,
            Key::R,
            Key::F,
            Key::Delete,
            Key::B,
            Key::O,
            Key::P,
            Key::Num0,
            Key::F1,
            Key::Questionmark,
        ] {
            if i.consume_key(Modifiers::NONE, k) || i.consume_key(Modifiers::SHIFT, k) {
                keys.push(k);
            }
        }
    });
    let w = &mut app.bench;
    if undo {
        w.undo();
    }
    if redo {
        w.redo();
    }
    if save {
        save_scene(app);
    }
    for k in keys {
        let w = &mut app.bench;
        match k {
            Key::Space => w.toggle_play(),
            Key::S => w.step(),
            Key::R => w.reset(),
            Key::F => finish(app),
            Key::Delete => w.delete_selected(),
            Key::B => add_at_centre(app, false),
            Key::O => add_at_centre(app, true),
            Key::P => app.requests.screenshot = true,
            Key::Num0 => {
                w.view = Default::default();
                w.dirty = true;
            }
            _ => w.show_help = !w.show_help,
        }
    }
}

fn finish(app: &mut App) {
    if let Some(r) = &mut app.bench.replay {
        r.finish();
        app.bench.dirty = true;
    }
}

fn add_at_centre(app: &mut App, ball: bool) {
    let b = app.bench.parts().bounds;
    let c = [
        0.5 * (b.min[0] + b.max[0]),
        0.5 * (b.min[1] + b.max[1]),
        0.5 * (b.min[2] + b.max[2]),
    ];
    let e = if ball {
        Edit::AddBall(c)
    } else {
        Edit::AddBox(c)
    };
    let _ = app.bench.apply(&e);
}

fn save_scene(app: &mut App) {
    let path = PathBuf::from(app.path_field.trim());
    if let Err(e) = app.bench.save(&path) {
        app.bench.say(e.to_string(), true);
    }
}

fn side_panel(app: &mut App, ui: &mut Ui) {
    ui.heading("silrrt workbench");
    status_line(app, ui);
    ui.separator();
    type Section = fn(&mut App, &mut Ui);
    let wsil_open = app.wsil.running() || app.wsil.latest.is_some();
    let sections: [(&str, bool, Section); 8] = [
        ("Scene file", true, file_section),
        ("Robot and workspace", false, robot_section),
        ("Start and goal", true, endpoints_section),
        ("Obstacles", true, obstacles_section),
        ("Planner", true, planner_section),
        ("Layers", false, layers_section),
        ("WSIL", wsil_open, wsil_section),
        ("Output", true, output_section),
    ];
    for (title, open, body) in sections {
        egui::CollapsingHeader::new(title)
            .default_open(open)
            .show(ui, |ui| body(app, ui));
    }
}

fn status_line(app: &App, ui: &mut Ui) {
    if let Some(s) = &app.bench.status {
        if s.error {
            ui.colored_label(BAD, s.text.as_str());
        } else {
            ui.label(s.text.as_str());
        }
    }
}

fn file_section(app: &mut App, ui: &mut Ui) {
    ui.horizontal(|ui| {
        ui.label("file");
        ui.text_edit_singleline(&mut app.path_field);
    });
    ui.horizontal(|ui| {
        if ui.button("Load").clicked() {
            let path = PathBuf::from(app.path_field.trim());
            if let Err(e) = app.bench.load(&path) {
                app.bench.say(e.to_string(), true);
            }
        }
        if ui.button("Save").clicked() {
            save_scene(app);
        }
        let w = &mut app.bench;
        if ui
            .add_enabled(w.can_undo(), egui::Button::new("Undo"))
            .clicked()
        {
            w.undo();
        }
        if ui
            .add_enabled(w.can_redo(), egui::Button::new("Redo"))
            .clicked()
        {
            w.redo();
        }
    });
    ui.horizontal(|ui| {
        let g = &mut app.bench.generate;
        ui.label("random:");
        ui.add(
            egui::DragValue::new(&mut g.obstacles)
                .range(0..=40)
                .suffix(" obstacles"),
        );
        ui.add(egui::DragValue::new(&mut g.seed).prefix("seed "));
        if ui.button("Generate").clicked()
            && let Err(e) = app.bench.generate_random()
        {
            app.bench.say(e.to_string(), true);
        }
    });
}

fn robot_section(app: &mut App, ui: &mut Ui) {
    let parts = app.bench.parts().clone();
    let mut robot = parts.robot;
    egui::ComboBox::from_label("robot")
        .selected_text(robot.kind_name())
        .show_ui(ui, |ui| {
            for r in [
                Robot::Point2d,
                Robot::Rigid2d(Rigid2d::default()),
                Robot::Point3d,
                Robot::Snake2d(Snake2d::default()),
            ] {
                let same_kind = r.kind_name() == robot.kind_name();
                if ui.selectable_label(same_kind, r.kind_name()).clicked() && !same_kind {
                    robot = r;
                }
            }
        });
    match &mut robot {
        Robot::Rigid2d(r) => {
            drag_row(ui, "half extents", &mut r.half_extents, 0.05);
            drag1(ui, "angle weight", &mut r.angle_weight, 0.01);
        }
        Robot::Snake2d(s) => {
            drag1(ui, "link length", &mut s.link_length, 0.05);
            drag1(ui, "link width", &mut s.link_width, 0.01);
            drag1(ui, "joint limit (rad)", &mut s.joint_limit, 0.01);
            drag1(ui, "angle weight", &mut s.angle_weight, 0.01);
        }
        _ => {}
    }
    if robot != parts.robot {
        let _ = app.bench.apply(&Edit::SetRobot(robot));
    }
    let mut bounds = parts.bounds;
    let d = bounds.dims;
    drag_row(ui, "bounds min", &mut bounds.min[..d], 0.5);
    drag_row(ui, "bounds max", &mut bounds.max[..d], 0.5);
    if bounds != parts.bounds {
        let _ = app.bench.apply(&Edit::SetBounds(bounds));
    }
    let mut r = parts.goal_radius;
    drag1(ui, "goal radius", &mut r, 0.05);
    if r != parts.goal_radius {
        let _ = app.bench.apply(&Edit::SetGoalRadius(r.max(0.01)));
    }
}

fn drag1(ui: &mut Ui, label: &str, v: &mut f64, speed: f64) -> bool {
    ui.horizontal(|ui| {
        ui.label(label);
        ui.add(egui::DragValue::new(v).speed(speed)).changed()
    })
    .inner
}

fn drag_row(ui: &mut Ui, label: &str, v: &mut [f64], speed: f64) -> bool {
    ui.horizontal(|ui| {
        ui.label(label);
        let mut changed = false;
        for x in v.iter_mut() {
            changed |= ui.add(egui::DragValue::new(x).speed(speed)).changed();
        }
        changed
    })
    .inner
}

fn endpoints_section(app: &mut App, ui: &mut Ui) {
    let flags = app.bench.flags().clone();
    if let Some(e) = &flags.scene {
        ui.colored_label(BAD, format!("scene: {e}"));
    }
    for (name, is_start) in [("start", true), ("goal", false)] {
        let q = if is_start {
            app.bench.parts().start
        } else {
            app.bench.parts().goal
        };
        let mut v = q.as_slice().to_vec();
        if drag_row(ui, name, &mut v, 0.05)
            && let Some(q) = Config::from_slice(&v)
        {
            let e = if is_start {
                Edit::SetStart(q)
            } else {
                Edit::SetGoal(q)
            };
            let _ = app.bench.apply(&e);
        }
        let flag = if is_start { &flags.start } else { &flags.goal };
        match flag {
            Some(why) => ui.colored_label(BAD, format!("{name} is invalid: {why}")),
            None => ui.label(format!("{name} is valid")),
        };
    }
}

fn obstacles_section(app: &mut App, ui: &mut Ui) {
    ui.horizontal(|ui| {
        if ui.button("+ box").clicked() {
            add_at_centre(app, false);
        }
        if ui.button("+ ball").clicked() {
            add_at_centre(app, true);
        }
        let has = matches!(app.bench.selection, Selection::Obstacle(_));
        if ui.add_enabled(has, egui::Button::new("delete")).clicked() {
            app.bench.delete_selected();
        }
    });
    let obstacles = app.bench.parts().obstacles.clone();
    egui::ScrollArea::vertical()
        .id_salt("obstacle-list")
        .max_height(140.0)
        .show(ui, |ui| {
            for (i, o) in obstacles.iter().enumerate() {
                let c = center_of(o);
                let kind = match o {
                    Obstacle::Box2d { .. } | Obstacle::Box3d { .. } => "box",
                    _ => "ball",
                };
                let selected = app.bench.selection == Selection::Obstacle(i);
                let text = format!("{i}: {kind} at ({:.1}, {:.1})", c[0], c[1]);
                if ui.selectable_label(selected, text).clicked() {
                    app.bench.selection = Selection::Obstacle(i);
                    app.bench.dirty = true;
                }
            }
        });
    if let Selection::Obstacle(i) = app.bench.selection
        && let Some(o) = obstacles.get(i)
    {
        ui.label(format!("obstacle {i}"));
        let mut edited = *o;
        let changed = match &mut edited {
            Obstacle::Box2d {
                center,
                half_extents,
                angle,
            } => {
                drag_row(ui, "centre", center, 0.1)
                    | drag_row(ui, "half extents", half_extents, 0.05)
                    | drag1(ui, "angle (rad)", angle, 0.01)
            }
            Obstacle::Ball2d { center, radius } => {
                drag_row(ui, "centre", center, 0.1) | drag1(ui, "radius", radius, 0.05)
            }
            Obstacle::Box3d {
                center,
                half_extents,
                rotation,
            } => {
                drag_row(ui, "centre", center, 0.1)
                    | drag_row(ui, "half extents", half_extents, 0.05)
                    | drag_row(ui, "rotation XYZ", rotation, 0.01)
            }
            Obstacle::Ball3d { center, radius } => {
                drag_row(ui, "centre", center, 0.1) | drag1(ui, "radius", radius, 0.05)
            }
        };
        if changed {
            let _ = app.bench.apply(&Edit::SetObstacle(i, edited));
        }
    }
}

fn planner_section(app: &mut App, ui: &mut Ui) {
    let run = &mut app.bench.run;
    egui::ComboBox::from_label("planner")
        .selected_text(run.planner.name())
        .show_ui(ui, |ui| {
            for c in PlannerChoice::ALL {
                ui.selectable_value(&mut run.planner, c, c.name());
            }
        });
    if run.planner.needs_model() {
        ui.horizontal(|ui| {
            ui.label("model");
            ui.text_edit_singleline(&mut app.model_field)
                .on_hover_text("model folder; empty for the shipped one");
        });
        let m = app.model_field.trim();
        run.model = (!m.is_empty()).then(|| PathBuf::from(m));
        egui::ComboBox::from_label("backend")
            .selected_text(run.backend.name())
            .show_ui(ui, |ui| {
                for b in [BackendKind::Auto, BackendKind::Cpu, BackendKind::Wgpu] {
                    ui.selectable_value(&mut run.backend, b, b.name());
                }
            });
        ui.horizontal(|ui| {
            ui.label("uniform mix");
            ui.add(egui::Slider::new(&mut run.uniform_mix, 0.0..=1.0));
        });
    }
    drag1(ui, "step size", &mut run.step_size, 0.05);
    run.step_size = run.step_size.max(0.01);
    ui.horizontal(|ui| {
        ui.label("sample cap");
        ui.add(egui::DragValue::new(&mut run.max_samples).range(1..=1_000_000));
        ui.label("seed");
        ui.add(egui::DragValue::new(&mut run.seed));
    });
    ui.checkbox(&mut run.anytime, "anytime (refine until the cap)");
    ui.horizontal(|ui| {
        let playing = app.bench.replay.as_ref().is_some_and(|r| r.playing);
        if ui.button(if playing { "Pause" } else { "Run" }).clicked() {
            app.bench.toggle_play();
        }
        if ui.button("Step").clicked() {
            app.bench.step();
        }
        if ui.button("Reset").clicked() {
            app.bench.reset();
        }
        if ui.button("Finish").clicked() {
            finish(app);
        }
        if ui.button("Re-plan").clicked() {
            app.bench.plan(true);
        }
    });
    if let Some(r) = &mut app.bench.replay {
        ui.horizontal(|ui| {
            ui.label("speed");
            ui.add(
                egui::Slider::new(&mut r.samples_per_second, 1.0..=2000.0)
                    .logarithmic(true)
                    .suffix(" samples/s"),
            );
        });
        let s = r.snapshot();
        let o = &r.outcome;
        ui.label(format!(
            "samples {} / {}   nodes {} + {}",
            s.samples,
            o.samples,
            s.forward.len(),
            s.backward.len()
        ));
        ui.label(format!(
            "{}: {}, cost {}, {} collision checks, {:.2} ms",
            o.planner,
            if o.solved { "solved" } else { "not solved" },
            o.cost.map_or("-".into(), |c| format!("{c:.2}")),
            o.collision_checks,
            o.time_ms
        ));
        if let Some(g) = s.last_sample.as_ref().and_then(|l| l.gaussian.as_ref()) {
            ui.label(format!(
                "sampler: mean ({:.1}, {:.1}), σ ({:.2}, {:.2})",
                g.mean[0], g.mean[1], g.std[0], g.std[1]
            ));
        }
    }
}

fn layers_section(app: &mut App, ui: &mut Ui) {
    let l = &mut app.bench.layers;
    let before = *l;
    ui.checkbox(&mut l.trees, "trees");
    ui.checkbox(&mut l.sample, "current sample");
    ui.checkbox(&mut l.gaussian, "Gaussian ellipses");
    ui.checkbox(&mut l.path, "path");
    ui.checkbox(&mut l.bodies, "robot bodies");
    if *l != before {
        app.bench.dirty = true;
    }
}

fn path_field(ui: &mut Ui, label: &str, p: &mut PathBuf) {
    let mut s = p.display().to_string();
    ui.horizontal(|ui| {
        ui.label(label);
        if ui.text_edit_singleline(&mut s).changed() {
            *p = PathBuf::from(s.trim());
        }
    });
}

fn wsil_section(app: &mut App, ui: &mut Ui) {
    let running = app.wsil.running();
    ui.add_enabled_ui(!running, |ui| {
        let c = &mut app.wsil.config;
        path_field(ui, "train set", &mut c.data);
        path_field(ui, "base model", &mut c.base);
        path_field(ui, "output", &mut c.out);
        ui.horizontal(|ui| {
            ui.label("iterations");
            ui.add(egui::DragValue::new(&mut c.iterations).range(1..=100_000));
            ui.label("seed");
            ui.add(egui::DragValue::new(&mut c.seed));
        });
        ui.horizontal(|ui| {
            if ui.button("Run WSIL").clicked() {
                app.wsil.start();
            }
            if ui.button("Resume checkpoint").clicked()
                && let Err(e) = app.wsil.resume_checkpoint()
            {
                app.bench.say(e, true);
            }
        });
    });
    if running {
        ui.label("running...");
    }
    if let Some(done) = &app.wsil.outcome {
        match done {
            Ok(m) => ui.label(m.as_str()),
            Err(e) => ui.colored_label(BAD, e.as_str()),
        };
    }
    if let Some(t) = &app.wsil.latest {
        ui.label(format!(
            "iteration {} / {}   ε {:.3}   K {:.3}",
            t.iteration, t.iterations, t.epsilon, t.k
        ));
        ui.label(format!(
            "loss: sampler {:.3}, estimator {:.3}; buffer {}",
            t.sampler_loss, t.estimator_loss, t.buffer_len
        ));
        let hist = app.wsil.weight_histogram();
        let bars: Vec<egui_plot::Bar> = hist
            .iter()
            .enumerate()
            .map(|(i, &n)| {
                egui_plot::Bar::new((i as f64 + 0.5) / hist.len() as f64, n as f64)
                    .width(0.9 / hist.len() as f64)
            })
            .collect();
        ui.label("batch weights w");
        egui_plot::Plot::new("wsil-weights")
            .height(110.0)
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
            .show(ui, |p| p.bar_chart(egui_plot::BarChart::new("w", bars)));
    }
    let mut show = None;
    egui::ScrollArea::vertical()
        .id_salt("wsil-episodes")
        .max_height(160.0)
        .show(ui, |ui| {
            for (k, row) in app.wsil.episodes.iter().enumerate() {
                let e = &row.episode;
                let text = format!(
                    "#{} {} {} cost {} w {}",
                    row.iteration,
                    if e.by_rrt { "RRT" } else { "SIL-RRT*" },
                    if e.outcome.solved { "solved" } else { "failed" },
                    e.outcome.cost.map_or("-".into(), |c| format!("{c:.1}")),
                    e.weight.map_or("-".into(), |w| format!("{w:.3}")),
                );
                if ui.selectable_label(false, text).clicked() {
                    show = Some(k);
                }
            }
        });
    if let Some(k) = show
        && let Some(row) = app.wsil.episodes.get(k)
    {
        let e = row.episode.clone();
        let mut replay = super::run::PlanReplay::new(e.scene, e.outcome);
        replay.finish();
        app.bench.show(replay);
        app.bench.say(
            format!("showing the episode of iteration {}", row.iteration),
            false,
        );
    }
}

fn output_section(app: &mut App, ui: &mut Ui) {
    let mut on = app.rerun.is_some();
    if ui.checkbox(&mut on, "stream to a Rerun viewer").changed() {
        app.set_streaming(on);
    }
    ui.horizontal(|ui| {
        if ui.button("Screenshot").clicked() {
            app.requests.screenshot = true;
        }
        if ui.button("Help (F1)").clicked() {
            app.bench.show_help = true;
        }
    });
}

fn help_overlay(app: &mut App, ctx: &egui::Context) {
    let mut open = app.bench.show_help;
    egui::Window::new("Keyboard shortcuts")
        .open(&mut open)
        .collapsible(false)
        .show(ctx, |ui| {
            egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                for (k, what) in super::SHORTCUTS {
                    ui.strong(*k);
                    ui.label(*what);
                    ui.end_row();
                }
            });
        });
    app.bench.show_help = open;
}

/// The canvas: the rendered scene, mouse editing (2D), orbit (3D), zoom.
fn canvas_ui(app: &mut App, ui: &mut Ui, scene_texture: Option<egui::TextureId>) {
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
                .bench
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
    let parts = app.bench.parts().clone();
    if parts.robot.workspace_dims() == 3 {
        canvas3(app, ui, &response, rect, &painter);
        return;
    }
    let view = View2::fit(&parts.bounds, app.canvas_px).pan_zoom(app.bench.view.pan_zoom);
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
            let pz = &mut app.bench.view.pan_zoom;
            pz.zoom = (pz.zoom * (scroll * 0.002).exp()).clamp(0.2, 50.0);
            let v2 = View2::fit(&parts.bounds, app.canvas_px).pan_zoom(*pz);
            let after = v2.world_of([(p.x - rect.min.x) * ppp, (p.y - rect.min.y) * ppp]);
            pz.pan[0] += before[0] as f32 - after.x;
            pz.pan[1] += before[1] as f32 - after.y;
            app.bench.dirty = true;
        }
    }

    let selected = app.bench.selection;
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
            let pz = &mut app.bench.view.pan_zoom;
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
    match app.bench.selection {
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
            let q = if app.bench.selection == Selection::Start {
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
/// square for resizing.
fn draw_handle(painter: &egui::Painter, centre: Pos2, handle: Handle, at: Pos2) {
    let stroke = Stroke::new(2.0, HANDLE);
    if handle == Handle::Rotate {
        painter.line_segment([centre, at], stroke);
        painter.circle_filled(at, 6.0, HANDLE);
    } else {
        painter.rect_filled(Rect::from_center_size(at, Vec2::splat(10.0)), 1.0, HANDLE);
    }
}

/// The 3D canvas: drag an obstacle, the start or the goal to move it in
/// its horizontal plane; drag elsewhere to orbit; wheel to zoom.
fn canvas3(app: &mut App, ui: &Ui, response: &egui::Response, rect: Rect, painter: &egui::Painter) {
    let parts = app.bench.parts().clone();
    let ppp = ui.ctx().pixels_per_point();
    let view = View3::new(&app.bench.view.camera, &parts.bounds, app.canvas_px);
    let px = |p: Pos2| [(p.x - rect.min.x) * ppp, (p.y - rect.min.y) * ppp];
    let on_plane = |p: Pos2, z: f64| {
        view.on_plane_z(px(p), z as f32)
            .map(|w| [w.x as f64, w.y as f64])
    };
    let tolerance = PICK_POINTS * 1.5 * ppp;
    let selected = app.bench.selection;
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
            let cam = &mut app.bench.view.camera;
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
            let cam = &mut app.bench.view.camera;
            cam.distance = (cam.distance * (-scroll * 0.002).exp()).clamp(0.3, 6.0);
            app.bench.dirty = true;
        }
    }
    let selected = match app.bench.selection {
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
        if let Selection::Obstacle(i) = app.bench.selection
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

/// Lays out the UI once headlessly (no window, no GPU): for tests of the
/// panel, and to check that every widget builds for a state.
pub fn run_headless(app: &mut App, input: egui::RawInput) -> egui::FullOutput {
    let ctx = egui::Context::default();
    ctx.run_ui(input, |ui| self::ui(app, ui, None))
}
