//! The egui side of the workbench, over [`App`]'s state (the window shell
//! only renders):
//! - [`sections`]: the side panel's sections (scene file, robot, start and
//!   goal, obstacles, planner, layers, WSIL, output);
//! - [`shortcuts`]: the keyboard;
//! - [`gestures`]: the canvas and what the pointer does on it.
//!
//! The layout stays still: messages go to a status bar at the bottom, and a
//! selected obstacle's details fill a place of fixed height, so nothing
//! moves under the pointer between two clicks.

mod gestures;
mod sections;
mod shortcuts;

use crate::App;
use egui::{Color32, Ui};

/// Colour of flagged problems.
const BAD: Color32 = Color32::from_rgb(220, 70, 60);
/// Colour of the selection and its handles.
const HANDLE: Color32 = Color32::from_rgb(255, 200, 40);
/// Pointer tolerance for handles, in points.
const PICK_POINTS: f32 = 9.0;

/// Draws the whole UI for one frame: the side panel, the canvas (showing
/// `scene_texture` when there is one) and the help overlay.
pub fn ui(app: &mut App, ui: &mut Ui, scene_texture: Option<egui::TextureId>) {
    shortcuts::shortcuts(app, ui.ctx());
    // The status bar sits at the bottom at a fixed height, so a message
    // never moves the panel's controls.
    egui::Panel::bottom("workbench-status").show(ui, |ui| status_line(app, ui));
    egui::Panel::left("workbench-panel")
        .resizable(true)
        .default_size(330.0)
        .show(ui, |ui| {
            egui::ScrollArea::vertical().show(ui, |ui| side_panel(app, ui));
        });
    egui::CentralPanel::default().show(ui, |ui| gestures::canvas_ui(app, ui, scene_texture));
    help_overlay(app, ui.ctx());
    let dt = ui.ctx().input(|i| i.stable_dt).min(0.1);
    app.workbench.tick(dt);
    if app.wsil.poll() {
        app.workbench.dirty = true;
    }
    let animating = app.workbench.replay.as_ref().is_some_and(|r| r.playing);
    if animating || app.wsil.running() {
        ui.ctx().request_repaint();
    }
}

fn side_panel(app: &mut App, ui: &mut Ui) {
    ui.heading("silrrt workbench");
    ui.separator();
    type Section = fn(&mut App, &mut Ui);
    let wsil_open = app.wsil.running() || app.wsil.latest.is_some();
    let sections: [(&str, bool, Section); 8] = [
        ("Scene file", true, sections::file_section),
        ("Robot and workspace", false, sections::robot_section),
        ("Start and goal", true, sections::endpoints_section),
        ("Obstacles", true, sections::obstacles_section),
        ("Planner", true, sections::planner_section),
        ("Layers", false, sections::layers_section),
        ("WSIL", wsil_open, sections::wsil_section),
        ("Output", true, sections::output_section),
    ];
    app.section_tops.clear();
    for (title, open, body) in sections {
        let shown = egui::CollapsingHeader::new(title)
            .default_open(open)
            .show(ui, |ui| body(app, ui));
        app.section_tops
            .push((title, shown.header_response.rect.top()));
    }
}

fn status_line(app: &App, ui: &mut Ui) {
    // One line, always there (a space when there is nothing to say).
    ui.horizontal(|ui| match &app.workbench.status {
        Some(s) if s.error => ui.colored_label(BAD, s.text.as_str()),
        Some(s) => ui.label(s.text.as_str()),
        None => ui.label(" "),
    });
}

fn help_overlay(app: &mut App, ctx: &egui::Context) {
    let mut open = app.workbench.show_help;
    egui::Window::new("Keyboard shortcuts")
        .open(&mut open)
        .collapsible(false)
        .show(ctx, |ui| {
            egui::Grid::new("shortcuts").striped(true).show(ui, |ui| {
                for (k, what) in crate::SHORTCUTS {
                    ui.strong(*k);
                    ui.label(*what);
                    ui.end_row();
                }
            });
        });
    app.workbench.show_help = open;
}

/// Lays out the UI once headlessly (no window, no GPU): for tests of the
/// panel, and to check that every widget builds for a state.
pub fn run_headless(app: &mut App, input: egui::RawInput) -> egui::FullOutput {
    let ctx = egui::Context::default();
    ctx.run_ui(input, |ui| self::ui(app, ui, None))
}
