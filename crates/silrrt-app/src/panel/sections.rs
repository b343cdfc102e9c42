//! The side panel's sections, one function each, over the [`App`]'s state.

use super::BAD;
use super::shortcuts::{add_at_centre, finish, save_scene};
use crate::App;
use crate::edit::{Edit, Selection, center_of};
use egui::Ui;
use silrrt_core::config::Config;
use silrrt_core::geometry::Obstacle;
use silrrt_core::named::Named;
use silrrt_core::planner::{DrawPreset, SamplerKind};
use silrrt_core::robot::{Rigid2d, Robot, Snake2d};
use silrrt_learn::model::BackendKind;
use silrrt_learn::registry::PlannerKind;
use std::path::PathBuf;

pub(super) fn file_section(app: &mut App, ui: &mut Ui) {
    ui.horizontal(|ui| {
        ui.label("file");
        ui.text_edit_singleline(&mut app.path_field);
    });
    ui.horizontal(|ui| {
        if ui.button("Load").clicked() {
            let path = PathBuf::from(app.path_field.trim());
            if let Err(e) = app.workbench.load(&path) {
                app.workbench.say(e.to_string(), true);
            }
        }
        if ui.button("Save").clicked() {
            save_scene(app);
        }
        let w = &mut app.workbench;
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
        let g = &mut app.workbench.generate;
        ui.label("random:");
        ui.add(
            egui::DragValue::new(&mut g.obstacles)
                .range(0..=40)
                .suffix(" obstacles"),
        );
        ui.add(egui::DragValue::new(&mut g.seed).prefix("seed "));
        if ui.button("Generate").clicked()
            && let Err(e) = app.workbench.generate_random()
        {
            app.workbench.say(e.to_string(), true);
        }
    });
}

pub(super) fn robot_section(app: &mut App, ui: &mut Ui) {
    let parts = app.workbench.parts().clone();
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
        let _ = app.workbench.apply(&Edit::SetRobot(robot));
    }
    let mut bounds = parts.bounds;
    let d = bounds.dims;
    drag_row(ui, "bounds min", &mut bounds.min[..d], 0.5);
    drag_row(ui, "bounds max", &mut bounds.max[..d], 0.5);
    if bounds != parts.bounds {
        let _ = app.workbench.apply(&Edit::SetBounds(bounds));
    }
    let mut r = parts.goal_radius;
    drag1(ui, "goal radius", &mut r, 0.05);
    if r != parts.goal_radius {
        let _ = app.workbench.apply(&Edit::SetGoalRadius(r.max(0.01)));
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

pub(super) fn endpoints_section(app: &mut App, ui: &mut Ui) {
    let flags = app.workbench.flags().clone();
    if let Some(e) = &flags.scene {
        ui.colored_label(BAD, format!("scene: {e}"));
    }
    for (name, is_start) in [("start", true), ("goal", false)] {
        let q = if is_start {
            app.workbench.parts().start
        } else {
            app.workbench.parts().goal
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
            let _ = app.workbench.apply(&e);
        }
        let flag = if is_start { &flags.start } else { &flags.goal };
        match flag {
            Some(why) => ui.colored_label(BAD, format!("{name} is invalid: {why}")),
            None => ui.label(format!("{name} is valid")),
        };
    }
}

pub(super) fn obstacles_section(app: &mut App, ui: &mut Ui) {
    ui.horizontal(|ui| {
        if ui.button("+ box").clicked() {
            add_at_centre(app, Edit::AddBox);
        }
        if ui.button("+ ball").clicked() {
            add_at_centre(app, Edit::AddBall);
        }
        let planar = app.workbench.parts().robot.workspace_dims() == 2;
        if ui
            .add_enabled(planar, egui::Button::new("+ polygon"))
            .clicked()
        {
            add_at_centre(app, Edit::AddPolygon);
        }
        let has = matches!(app.workbench.selection, Selection::Obstacle(_));
        if ui.add_enabled(has, egui::Button::new("delete")).clicked() {
            app.workbench.delete_selected();
        }
    });
    let obstacles = app.workbench.parts().obstacles.clone();
    egui::ScrollArea::vertical()
        .id_salt("obstacle-list")
        .max_height(140.0)
        .show(ui, |ui| {
            for (i, o) in obstacles.iter().enumerate() {
                let c = center_of(o);
                let kind = match o {
                    Obstacle::Box2d { .. } | Obstacle::Box3d { .. } => "box",
                    Obstacle::Polygon2d { .. } => "polygon",
                    _ => "ball",
                };
                let selected = app.workbench.selection == Selection::Obstacle(i);
                let text = format!("{i}: {kind} at ({:.1}, {:.1})", c[0], c[1]);
                if ui.selectable_label(selected, text).clicked() {
                    app.workbench.selection = Selection::Obstacle(i);
                    app.workbench.dirty = true;
                }
            }
        });
    // The details take the same height whether or not an obstacle is
    // selected, so selecting one moves nothing below it.
    let row = ui.spacing().interact_size.y + ui.spacing().item_spacing.y;
    let top = ui.cursor().top();
    obstacle_details(app, ui, &obstacles);
    let used = ui.cursor().top() - top;
    ui.add_space((DETAILS_ROWS * row - used).max(0.0));
}

/// Rows a selected obstacle's details take: a title and three fields.
const DETAILS_ROWS: f32 = 4.0;

fn obstacle_details(app: &mut App, ui: &mut Ui, obstacles: &[Obstacle]) {
    let Selection::Obstacle(i) = app.workbench.selection else {
        ui.weak("select an obstacle to edit it");
        return;
    };
    if let Some(o) = obstacles.get(i) {
        ui.label(format!("obstacle {i}"));
        let mut edited = o.clone();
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
            Obstacle::Polygon2d { vertices } => {
                ui.label(format!(
                    "{} vertices: drag one on the canvas",
                    vertices.len()
                ));
                false
            }
        };
        if changed {
            let _ = app.workbench.apply(&Edit::SetObstacle(i, edited));
        }
    }
}

pub(super) fn planner_section(app: &mut App, ui: &mut Ui) {
    let scene_step = app.workbench.parts().step_size;
    let run = &mut app.workbench.run;
    egui::ComboBox::from_label("planner")
        .selected_text(run.planner.name())
        .show_ui(ui, |ui| {
            for c in PlannerKind::ALL {
                ui.selectable_value(&mut run.planner, c, c.name());
            }
        });
    let sampler_name = |s: Option<SamplerKind>| s.map_or("the preset's", |s| s.name());
    egui::ComboBox::from_label("sampler")
        .selected_text(sampler_name(run.sampler))
        .show_ui(ui, |ui| {
            ui.selectable_value(&mut run.sampler, None, sampler_name(None));
            for s in SamplerKind::ALL {
                ui.selectable_value(&mut run.sampler, Some(*s), s.name());
            }
        });
    let combination = run.request().combination();
    if let Err(e) = &combination {
        ui.colored_label(BAD, e.to_string());
    }
    if combination.is_ok_and(|c| c.model.is_some()) {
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
        let before = run.draw_preset;
        egui::ComboBox::from_label("draws")
            .selected_text(run.draw_preset.name())
            .show_ui(ui, |ui| {
                for p in DrawPreset::ALL {
                    ui.selectable_value(&mut run.draw_preset, *p, p.name());
                }
            });
        if run.draw_preset != before {
            run.draws = run.draw_preset.options();
        }
        ui.horizontal(|ui| {
            ui.label("uniform mix");
            ui.add(egui::Slider::new(&mut run.draws.uniform_mix, 0.0..=1.0));
        });
        ui.horizontal(|ui| {
            ui.label("free draw tries");
            ui.add(egui::Slider::new(&mut run.draws.free_draw_tries, 1..=50))
                .on_hover_text("configurations a learned draw may try for one that is free and reachable by a free first step (1: the paper's)");
        });
        ui.horizontal(|ui| {
            ui.label("mixture draws");
            ui.add(egui::Slider::new(&mut run.draws.mixture_draws, 1..=10))
                .on_hover_text("learned draws a tree may take from one decoded mixture while its branch goes on (1: a decoder call per changed input)");
        });
    }
    ui.horizontal(|ui| {
        let mut own = run.step_size.is_some();
        ui.checkbox(&mut own, "own step size");
        if own {
            let mut step = run.step_size.unwrap_or(scene_step);
            ui.add(egui::DragValue::new(&mut step).speed(0.05));
            run.step_size = Some(step.max(0.01));
        } else {
            ui.weak(format!("the scene's, {scene_step:.2}"));
            run.step_size = None;
        }
    });
    ui.horizontal(|ui| {
        ui.label("sample cap");
        ui.add(egui::DragValue::new(&mut run.max_samples).range(1..=1_000_000));
        ui.label("seed");
        ui.add(egui::DragValue::new(&mut run.seed));
    });
    ui.checkbox(&mut run.anytime, "anytime (refine until the cap)");
    ui.horizontal(|ui| {
        let playing = app.workbench.replay.as_ref().is_some_and(|r| r.playing);
        if ui.button(if playing { "Pause" } else { "Run" }).clicked() {
            app.workbench.toggle_play();
        }
        if ui.button("Step").clicked() {
            app.workbench.step();
        }
        if ui.button("Reset").clicked() {
            app.workbench.reset();
        }
        if ui.button("Finish").clicked() {
            finish(app);
        }
        if ui.button("Re-plan").clicked() {
            app.workbench.plan(true);
        }
    });
    if let Some(r) = &mut app.workbench.replay {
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

pub(super) fn layers_section(app: &mut App, ui: &mut Ui) {
    let l = &mut app.workbench.layers;
    let before = *l;
    ui.checkbox(&mut l.trees, "trees");
    ui.checkbox(&mut l.sample, "current sample");
    ui.checkbox(&mut l.gaussian, "Gaussian ellipses");
    ui.checkbox(&mut l.path, "path");
    ui.checkbox(&mut l.bodies, "robot bodies");
    if *l != before {
        app.workbench.dirty = true;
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

pub(super) fn wsil_section(app: &mut App, ui: &mut Ui) {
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
                app.workbench.say(e, true);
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
        let mut replay = crate::run::PlanReplay::new(e.scene, e.outcome);
        replay.finish();
        app.workbench.show(replay);
        app.workbench.say(
            format!("showing the episode of iteration {}", row.iteration),
            false,
        );
    }
}

pub(super) fn output_section(app: &mut App, ui: &mut Ui) {
    let mut on = app.rerun.is_some();
    if ui.checkbox(&mut on, "stream to a Rerun viewer").changed() {
        app.set_streaming(on);
    }
    ui.horizontal(|ui| {
        if ui.button("Screenshot").clicked() {
            app.requests.screenshot = true;
        }
        if ui.button("Help (F1)").clicked() {
            app.workbench.show_help = true;
        }
    });
}
