//! The workbench's state, apart from any panel or window code (as in egui's
//! demo app): the scene being edited with its history and live validation
//! flags, the planner settings and the replay, and the view.

use super::edit::{self, Edit, EditError, History, Selection};
use super::run::{self, ModelCache, PlanReplay, RunSettings};
use silrrt_core::config::Config;
use silrrt_core::generate::{Env, SetKind, SetSpec, generate_workspace};
use silrrt_core::scene::{Scene, SceneParts};
use silrrt_render::view::{OrbitCamera, PanZoom};
use silrrt_render::{Frame, Layers};
use std::path::{Path, PathBuf};

/// Live validation of the scene being edited.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Flags {
    /// Why the scene itself is invalid (bounds, obstacles), if it is.
    pub scene: Option<String>,
    /// Why the start is invalid (collision, out of bounds, ...), if it is.
    pub start: Option<String>,
    /// Why the goal is invalid, if it is.
    pub goal: Option<String>,
}

impl Flags {
    /// Whether the scene can be planned on.
    pub fn ok(&self) -> bool {
        self.scene.is_none() && self.start.is_none() && self.goal.is_none()
    }
}

/// A message for the status line.
#[derive(Clone, Debug, PartialEq)]
pub struct Status {
    /// The text.
    pub text: String,
    /// Whether it reports a failure.
    pub error: bool,
}

/// Options of the random-workspace generator in the panel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GenerateOptions {
    /// Obstacles to draw.
    pub obstacles: usize,
    /// The generator's base seed.
    pub seed: u64,
}

impl Default for GenerateOptions {
    fn default() -> Self {
        GenerateOptions {
            obstacles: 10,
            seed: 1,
        }
    }
}

/// The camera state of the canvas.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ViewState {
    /// 2D pan and zoom.
    pub pan_zoom: PanZoom,
    /// 3D orbit camera.
    pub camera: OrbitCamera,
}

/// Everything the workbench knows.
pub struct Workbench {
    parts: SceneParts,
    draft: Option<Scene>,
    flags: Flags,
    /// The file the scene came from or was last saved to.
    pub file: Option<PathBuf>,
    history: History,
    gesture: Option<SceneParts>,
    /// What is selected.
    pub selection: Selection,
    /// The planner's knobs.
    pub run: RunSettings,
    /// The plan being replayed.
    pub replay: Option<PlanReplay>,
    models: ModelCache,
    /// The camera.
    pub view: ViewState,
    /// Layers to draw.
    pub layers: Layers,
    /// The status line.
    pub status: Option<Status>,
    /// The generator's options.
    pub generate: GenerateOptions,
    /// Whether the shortcut overlay is shown.
    pub show_help: bool,
    /// Set when the picture must be drawn again.
    pub dirty: bool,
    scene_revision: u64,
}

impl Workbench {
    /// A workbench editing `scene`.
    pub fn new(scene: &Scene, file: Option<PathBuf>) -> Self {
        let mut w = Workbench {
            parts: scene.parts(),
            draft: None,
            flags: Flags::default(),
            file,
            history: History::default(),
            gesture: None,
            selection: Selection::None,
            run: RunSettings::default(),
            replay: None,
            models: ModelCache::default(),
            view: ViewState::default(),
            layers: Layers::default(),
            status: None,
            generate: GenerateOptions::default(),
            show_help: false,
            dirty: true,
            scene_revision: 0,
        };
        w.revalidate();
        w
    }

    /// The workbench on a scene file.
    pub fn open(path: &Path) -> Result<Self, silrrt_core::scene::SceneError> {
        Ok(Workbench::new(
            &Scene::load(path)?,
            Some(path.to_path_buf()),
        ))
    }

    /// The scene being edited, unvalidated.
    pub fn parts(&self) -> &SceneParts {
        &self.parts
    }

    /// The scene as it can be drawn (everything valid but maybe the
    /// endpoints); `None` when the scene itself is invalid.
    pub fn draft(&self) -> Option<&Scene> {
        self.draft.as_ref()
    }

    /// The live validation flags.
    pub fn flags(&self) -> &Flags {
        &self.flags
    }

    /// Whether undo / redo have something to do.
    pub fn can_undo(&self) -> bool {
        self.history.can_undo()
    }

    /// See [`Workbench::can_undo`].
    pub fn can_redo(&self) -> bool {
        self.history.can_redo()
    }

    /// Counts changes of the scene on screen (edits, loads, a new replay),
    /// so that watchers such as the Rerun stream re-send it only then.
    pub fn scene_revision(&self) -> u64 {
        self.scene_revision
    }

    /// Shows `replay` (a new plan, or a WSIL episode) on the canvas.
    pub fn show(&mut self, replay: PlanReplay) {
        self.replay = Some(replay);
        self.scene_revision += 1;
        self.dirty = true;
    }

    fn revalidate(&mut self) {
        self.dirty = true;
        self.scene_revision += 1;
        match Scene::draft(self.parts.clone()) {
            Ok(scene) => {
                let why = |q: &Config| scene.diagnose(q).err().map(|e| e.to_string());
                self.flags = Flags {
                    scene: None,
                    start: why(&scene.start),
                    goal: why(&scene.goal),
                };
                self.draft = Some(scene);
            }
            Err(e) => {
                self.flags = Flags {
                    scene: Some(e.to_string()),
                    ..Flags::default()
                };
                self.draft = None;
            }
        }
    }

    /// Applies one edit as one undoable step; drops the replay, which no
    /// longer matches the scene.
    pub fn apply(&mut self, edit: &Edit) -> Result<(), EditError> {
        let before = self.parts.clone();
        edit::apply(&mut self.parts, edit)?;
        if self.parts != before {
            if self.gesture.is_none() {
                self.history.record(before);
            }
            self.after_edit(edit);
        }
        Ok(())
    }

    fn after_edit(&mut self, edit: &Edit) {
        self.replay = None;
        if let Edit::Delete(i) = edit {
            self.selection = match self.selection {
                Selection::Obstacle(j) if j == *i => Selection::None,
                Selection::Obstacle(j) if j > *i => Selection::Obstacle(j - 1),
                s => s,
            };
        }
        if let Edit::AddBox(_) | Edit::AddBall(_) | Edit::AddPolygon(_) = edit {
            self.selection = Selection::Obstacle(self.parts.obstacles.len() - 1);
        }
        if matches!(edit, Edit::Replace(_) | Edit::SetRobot(_)) {
            self.selection = Selection::None;
            self.view = ViewState::default();
        }
        self.revalidate();
    }

    /// Starts a drag: the edits until [`end_gesture`](Self::end_gesture)
    /// form one undo step.
    pub fn begin_gesture(&mut self) {
        if self.gesture.is_none() {
            self.gesture = Some(self.parts.clone());
        }
    }

    /// Ends a drag, recording it when it changed anything.
    pub fn end_gesture(&mut self) {
        if let Some(before) = self.gesture.take()
            && before != self.parts
        {
            self.history.record(before);
        }
    }

    /// Undoes the last edit.
    pub fn undo(&mut self) -> bool {
        self.walk_history(History::undo)
    }

    /// Redoes the last undone edit.
    pub fn redo(&mut self) -> bool {
        self.walk_history(History::redo)
    }

    fn walk_history(&mut self, step: fn(&mut History, &SceneParts) -> Option<SceneParts>) -> bool {
        self.end_gesture();
        match step(&mut self.history, &self.parts) {
            Some(parts) => {
                self.parts = parts;
                self.restore_after_history();
                true
            }
            None => false,
        }
    }

    fn restore_after_history(&mut self) {
        self.replay = None;
        if let Selection::Obstacle(i) = self.selection
            && i >= self.parts.obstacles.len()
        {
            self.selection = Selection::None;
        }
        self.revalidate();
    }

    /// Deletes the selected obstacle, if one is selected.
    pub fn delete_selected(&mut self) {
        if let Selection::Obstacle(i) = self.selection {
            let _ = self.apply(&Edit::Delete(i));
        }
    }

    /// Replaces the scene with a file's (one undoable step).
    pub fn load(&mut self, path: &Path) -> Result<(), silrrt_core::scene::SceneError> {
        let scene = Scene::load(path)?;
        let _ = self.apply(&Edit::Replace(scene.parts()));
        self.file = Some(path.to_path_buf());
        self.say(format!("loaded {}", path.display()), false);
        Ok(())
    }

    /// Saves the scene, validated by the core's loader rules, atomically.
    pub fn save(&mut self, path: &Path) -> Result<(), silrrt_core::scene::SceneError> {
        let scene = Scene::new(self.parts.clone()).map_err(|error| {
            silrrt_core::scene::SceneError::Invalid {
                file: path.display().to_string(),
                error,
            }
        })?;
        scene.save(path)?;
        self.file = Some(path.to_path_buf());
        self.say(format!("saved {}", path.display()), false);
        Ok(())
    }

    /// Replaces the scene with a random workspace from the docs/protocol.md §2
    /// generator for the current robot's environment, with a random valid
    /// start and goal.
    pub fn generate_random(&mut self) -> Result<(), silrrt_core::generate::GenerateError> {
        let env = Env::of_robot(&self.parts.robot);
        let spec = SetSpec {
            workspaces: 1,
            scenarios: 1,
            obstacles: self.generate.obstacles,
            base_seed: self.generate.seed,
        };
        let ws = generate_workspace(env, SetKind::Test, &spec, 0)?;
        if let Some(scene) = ws.scenes.first() {
            let mut parts = scene.parts();
            parts.robot = self.parts.robot;
            parts.name = format!("random {} workspace, seed {}", env.name(), spec.base_seed);
            // Keep the user's robot parameters only when the drawn
            // endpoints are still valid for them.
            if Scene::new(parts.clone()).is_err() {
                parts.robot = scene.robot;
            }
            let _ = self.apply(&Edit::Replace(parts));
            self.say(
                format!(
                    "generated a {} workspace with seed {}",
                    env.name(),
                    spec.base_seed
                ),
                false,
            );
        }
        Ok(())
    }

    /// Plans on the current scene and starts replaying it (paused when
    /// `play` is false).
    pub fn plan(&mut self, play: bool) -> bool {
        let scene = match Scene::new(self.parts.clone()) {
            Ok(s) => s,
            Err(e) => {
                self.say(format!("cannot plan: {e}"), true);
                return false;
            }
        };
        match run::plan(&scene, &self.run, &mut self.models) {
            Ok(outcome) => {
                self.say(
                    format!(
                        "{}: {} after {} samples in {:.1} ms",
                        outcome.planner,
                        if outcome.solved {
                            "solved"
                        } else {
                            "not solved"
                        },
                        outcome.samples,
                        outcome.time_ms
                    ),
                    false,
                );
                let mut replay = PlanReplay::new(scene, outcome);
                replay.playing = play;
                self.show(replay);
                true
            }
            Err(e) => {
                self.say(e.to_string(), true);
                false
            }
        }
    }

    /// Plays or pauses the replay; plans first when there is none.
    pub fn toggle_play(&mut self) {
        match &mut self.replay {
            Some(r) if r.finished() => {
                r.reset();
                r.playing = true;
            }
            Some(r) => r.playing = !r.playing,
            None => {
                self.plan(true);
            }
        }
        self.dirty = true;
    }

    /// Replays one more sample (planning first when there is no plan).
    pub fn step(&mut self) {
        if self.replay.is_none() && !self.plan(false) {
            return;
        }
        if let Some(r) = &mut self.replay {
            r.playing = false;
            r.step();
        }
        self.dirty = true;
    }

    /// Back to sample 0 of the replay.
    pub fn reset(&mut self) {
        if let Some(r) = &mut self.replay {
            r.reset();
        }
        self.dirty = true;
    }

    /// Advances a playing replay by `dt` seconds.
    pub fn tick(&mut self, dt: f32) {
        if let Some(r) = &mut self.replay
            && r.tick(dt)
        {
            self.dirty = true;
        }
    }

    /// Sets the status line.
    pub fn say(&mut self, text: impl Into<String>, error: bool) {
        self.status = Some(Status {
            text: text.into(),
            error,
        });
    }

    /// The bodies to draw: the start and goal, or poses along the shown path.
    pub fn bodies(&self) -> Vec<Config> {
        match &self.replay {
            Some(r) if !r.path_shown().is_empty() => {
                silrrt_render::frame::bodies_along(r.path_shown(), 6)
            }
            _ => vec![self.parts.start, self.parts.goal],
        }
    }

    /// What to draw now, if the scene can be drawn. `bodies` comes from
    /// [`Workbench::bodies`].
    pub fn frame<'a>(&'a self, bodies: &'a [Config]) -> Option<Frame<'a>> {
        let scene = match &self.replay {
            Some(r) => &r.scene,
            None => self.draft.as_ref()?,
        };
        Some(Frame {
            scene,
            search: self.replay.as_ref().map(|r| r.snapshot()),
            path: match &self.replay {
                Some(r) => r.path_shown(),
                None => &[],
            },
            bodies,
            layers: self.layers,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use silrrt_core::geometry::Obstacle;

    fn bench() -> Workbench {
        Workbench::open(Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/2d-two-rooms.json"
        )))
        .unwrap()
    }

    #[test]
    fn a_start_dragged_into_an_obstacle_is_flagged_live() {
        let mut w = bench();
        assert!(w.flags().ok(), "{:?}", w.flags());
        let inside = crate::edit::center_of(&w.parts().obstacles[0]);
        w.apply(&Edit::SetStart(Config::from_slice(&inside[..2]).unwrap()))
            .unwrap();
        let flag = w.flags().start.clone().expect("start in collision");
        assert!(flag.contains("obstacles[0]"), "{flag}");
        assert!(!w.plan(false), "planning refuses an invalid start");
        assert!(w.status.as_ref().unwrap().error);
        assert!(w.undo());
        assert!(w.flags().ok());
    }

    #[test]
    fn a_goal_out_of_bounds_is_flagged() {
        let mut w = bench();
        w.apply(&Edit::SetGoal(Config::from_slice(&[100.0, 5.0]).unwrap()))
            .unwrap();
        assert!(w.flags().goal.is_some());
        assert!(w.flags().start.is_none());
        assert!(w.frame(&w.bodies()).is_some(), "still drawable");
    }

    #[test]
    fn a_drag_is_one_undo_step() {
        let mut w = bench();
        w.apply(&Edit::AddBall([5.0, 5.0, 0.0])).unwrap();
        let i = w.parts().obstacles.len() - 1;
        assert_eq!(w.selection, Selection::Obstacle(i));
        w.begin_gesture();
        for k in 1..=10 {
            w.apply(&Edit::MoveObstacle(i, [5.0 + k as f64, 5.0, 0.0]))
                .unwrap();
        }
        w.end_gesture();
        assert_eq!(
            crate::edit::center_of(&w.parts().obstacles[i]),
            [15.0, 5.0, 0.0]
        );
        w.undo();
        assert_eq!(
            crate::edit::center_of(&w.parts().obstacles[i]),
            [5.0, 5.0, 0.0]
        );
        w.undo();
        assert_eq!(w.parts().obstacles.len(), i);
        assert_eq!(w.selection, Selection::None);
        w.redo();
        assert_eq!(w.parts().obstacles.len(), i + 1);
    }

    #[test]
    fn a_polygon_is_added_moved_reshaped_and_each_step_undone() {
        let mut w = bench();
        let n = w.parts().obstacles.len();
        w.apply(&Edit::AddPolygon([20.0, 8.0, 0.0])).unwrap();
        assert_eq!(w.selection, Selection::Obstacle(n));
        let vertices = |w: &Workbench| match &w.parts().obstacles[n] {
            Obstacle::Polygon2d { vertices } => vertices.clone(),
            other => panic!("{other:?}"),
        };
        let added = vertices(&w);
        assert_eq!(added.len(), 6);
        // Drag the whole polygon: one undo step, every vertex moved.
        w.begin_gesture();
        w.apply(&Edit::MoveObstacle(n, [21.0, 9.0, 0.0])).unwrap();
        w.apply(&Edit::MoveObstacle(n, [22.0, 10.0, 0.0])).unwrap();
        w.end_gesture();
        let moved = vertices(&w);
        for (a, b) in added.iter().zip(&moved) {
            assert!((b[0] - a[0] - 2.0).abs() < 1e-12 && (b[1] - a[1] - 2.0).abs() < 1e-12);
        }
        // Pull vertex 0 outwards; pushing it inside the outline is refused
        // and changes nothing.
        let out = [moved[0][0] + 1.0, moved[0][1]];
        w.apply(&Edit::MoveVertex(n, 0, out)).unwrap();
        assert_eq!(vertices(&w)[0], out);
        let dent = [22.0, 10.0];
        let err = w.apply(&Edit::MoveVertex(n, 0, dent)).unwrap_err();
        assert!(err.to_string().contains("not turn left"), "{err}");
        assert_eq!(vertices(&w)[0], out);
        assert!(w.apply(&Edit::MoveVertex(n, 9, out)).is_err());
        // The scene saved with it loads back as the same polygon.
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("p.json");
        w.save(&f).unwrap();
        assert_eq!(Workbench::open(&f).unwrap().parts(), w.parts());
        // Undo walks back: the vertex, the drag, the addition.
        w.undo();
        assert_eq!(vertices(&w), moved);
        w.undo();
        assert_eq!(vertices(&w), added);
        w.undo();
        assert_eq!(w.parts().obstacles.len(), n);
        w.redo();
        assert_eq!(vertices(&w), added);
    }

    #[test]
    fn editing_drops_the_replay_and_planning_replays() {
        let mut w = bench();
        w.step();
        assert_eq!(w.replay.as_ref().unwrap().snapshot().samples, 1);
        w.toggle_play();
        assert!(w.replay.as_ref().unwrap().playing);
        w.tick(100.0);
        assert!(w.replay.as_ref().unwrap().finished());
        w.apply(&Edit::AddBox([30.0, 30.0, 0.0])).unwrap();
        assert!(w.replay.is_none());
    }

    #[test]
    fn save_refuses_an_invalid_scene_and_keeps_the_old_file() {
        let mut w = bench();
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("s.json");
        w.save(&f).unwrap();
        let before = std::fs::read_to_string(&f).unwrap();
        w.apply(&Edit::SetGoal(Config::from_slice(&[-5.0, 5.0]).unwrap()))
            .unwrap();
        let err = w.save(&f).unwrap_err().to_string();
        assert!(err.contains("s.json") && err.contains("goal"), "{err}");
        assert_eq!(std::fs::read_to_string(&f).unwrap(), before);
        // What was saved loads back as the same scene.
        let mut back = Workbench::open(&f).unwrap();
        w.undo();
        assert_eq!(back.parts(), w.parts());
        assert!(back.load(Path::new("/nonexistent.json")).is_err());
    }

    #[test]
    fn random_workspace_follows_the_seed() {
        let mut a = bench();
        let mut b = bench();
        a.generate.seed = 7;
        b.generate.seed = 7;
        a.generate_random().unwrap();
        b.generate_random().unwrap();
        assert_eq!(a.parts(), b.parts());
        assert_eq!(a.parts().obstacles.len(), 10);
        assert!(a.flags().ok());
        b.generate.seed = 8;
        b.generate_random().unwrap();
        assert_ne!(a.parts(), b.parts());
    }
}
