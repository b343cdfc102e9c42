//! The interactive workbench (`silrrt gui`): a winit window whose egui side
//! panel edits the scene and drives the planners, with the scene drawn by the
//! shared renderer.
//!
//! As in egui's demo app, state is kept apart from the panel code:
//! - [`edit`], [`canvas`], [`run`], [`state`], [`wsil_view`]: the logic, with
//!   no GUI types, tested headlessly;
//! - [`panel`]: the egui side panel and canvas interaction over that state;
//! - [`window`]: the winit + egui-wgpu shell (surface, textures, scripted
//!   mode, screenshots).

pub mod canvas;
pub mod edit;
pub mod panel;
pub mod run;
pub mod state;
pub mod window;
pub mod wsil_view;

pub use state::Workbench;

use silrrt_record::{Recorder, Sink, paths, search};

/// Keyboard shortcuts, as the help overlay lists them.
pub const SHORTCUTS: &[(&str, &str)] = &[
    ("Space", "run / pause the planner"),
    ("S", "step one sample"),
    ("R", "reset the replay"),
    ("F", "finish the replay"),
    ("Ctrl+Z / Ctrl+Y", "undo / redo"),
    ("Delete", "delete the selected obstacle"),
    (
        "B / O / G",
        "add a box / a ball / a polygon at the canvas centre",
    ),
    ("Ctrl+S", "save the scene"),
    ("P", "screenshot to screenshots/"),
    ("0", "reset the view"),
    ("F1 or ?", "this help"),
    (
        "drag",
        "2D: move obstacles, handles, start, goal; empty space pans. 3D: orbit",
    ),
    ("wheel", "zoom"),
];

/// What the panel asks of the window shell this frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Requests {
    /// Write a screenshot of the window.
    pub screenshot: bool,
    /// Close the window.
    pub quit: bool,
}

/// The workbench: its state, the WSIL view, the Rerun stream and the
/// panel's text fields.
pub struct App {
    /// Scene, planner and view state.
    pub workbench: Workbench,
    /// The WSIL session view.
    pub wsil: wsil_view::WsilView,
    /// The Rerun stream, when "stream to Rerun" is on.
    pub rerun: Option<Recorder>,
    /// The scene-file field of the panel.
    pub path_field: String,
    /// The model-folder field of the panel (empty: the shipped model).
    pub model_field: String,
    /// What the shell should do this frame.
    pub requests: Requests,
    /// The canvas's last size in physical pixels, for rendering the scene.
    pub canvas_px: [u32; 2],
    /// A drag in progress on the canvas.
    drag: Option<canvas::Drag>,
    /// Where each panel section's header was last drawn (title, top in
    /// points): the layout must stay still while messages and selections
    /// come and go, and tests check that it does.
    pub section_tops: Vec<(&'static str, f32)>,
    /// The scene revision and the samples count last streamed to Rerun.
    streamed: Option<(u64, u32)>,
}

impl App {
    /// The app around a workbench's state.
    pub fn new(workbench: Workbench) -> Self {
        let path_field = workbench
            .file
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "scenes/untitled.json".into());
        App {
            workbench,
            wsil: wsil_view::WsilView::default(),
            rerun: None,
            path_field,
            model_field: String::new(),
            requests: Requests::default(),
            canvas_px: [640, 640],
            drag: None,
            section_tops: Vec::new(),
            streamed: None,
        }
    }

    /// Turns streaming to a Rerun viewer (at the default local address) on or off.
    pub fn set_streaming(&mut self, on: bool) {
        if on {
            self.start_stream(&Sink::Connect(None));
        } else {
            self.stop_stream();
        }
    }

    /// Starts streaming what is on screen to `sink` (a viewer or a file).
    pub fn start_stream(&mut self, sink: &Sink) {
        if self.rerun.is_some() {
            return;
        }
        match Recorder::open("silrrt-workbench", Some(sink)) {
            Ok(r) => {
                self.rerun = Some(r);
                self.streamed = None;
                self.workbench
                    .say("streaming to Rerun (start a viewer with `rerun`)", false);
            }
            Err(e) => self.workbench.say(format!("Rerun: {e}"), true),
        }
    }

    /// Stops streaming; a file stream gets its footer and its final name.
    pub fn stop_stream(&mut self) {
        if let Some(r) = self.rerun.take() {
            match r.finish() {
                Ok(_) => self.workbench.say("stopped streaming to Rerun", false),
                Err(e) => self.workbench.say(format!("Rerun: {e}"), true),
            }
        }
    }

    /// Logs what is on screen to the Rerun stream when it changed.
    pub fn stream(&mut self) {
        let Some(rec) = &self.rerun else {
            return;
        };
        let scene = match &self.workbench.replay {
            Some(r) => &r.scene,
            None => match self.workbench.draft() {
                Some(s) => s,
                None => return,
            },
        };
        let samples = self
            .workbench
            .replay
            .as_ref()
            .map_or(0, |r| r.snapshot().samples);
        let revision = self.workbench.scene_revision();
        let scene_changed = self.streamed.is_none_or(|(r, _)| r != revision);
        if !scene_changed && self.streamed.is_some_and(|(_, n)| n == samples) {
            return;
        }
        self.streamed = Some((revision, samples));
        rec.set_step("sample", u64::from(samples));
        if scene_changed {
            search::log_scene(rec, paths::SCENE, scene, false);
        }
        if let Some(r) = &self.workbench.replay {
            search::log_snapshot(rec, paths::SEARCH, scene, r.snapshot());
            search::log_path(rec, paths::SEARCH, scene, r.path_shown());
        }
    }
}
