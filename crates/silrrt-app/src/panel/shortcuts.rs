//! The keyboard: the workbench's shortcuts (listed in [`crate::SHORTCUTS`])
//! and the small actions they share with the panel's buttons.

use crate::App;
use crate::edit::Edit;
use egui::{Key, Modifiers};
use std::path::PathBuf;

pub(super) fn shortcuts(app: &mut App, ctx: &egui::Context) {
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
            Key::G,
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
    let w = &mut app.workbench;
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
        let w = &mut app.workbench;
        match k {
            Key::Space => w.toggle_play(),
            Key::S => w.step(),
            Key::R => w.reset(),
            Key::F => finish(app),
            Key::Delete => w.delete_selected(),
            Key::B => add_at_centre(app, Edit::AddBox),
            Key::O => add_at_centre(app, Edit::AddBall),
            Key::G => add_at_centre(app, Edit::AddPolygon),
            Key::P => app.requests.screenshot = true,
            Key::Num0 => {
                w.view = Default::default();
                w.dirty = true;
            }
            _ => w.show_help = !w.show_help,
        }
    }
}

pub(super) fn finish(app: &mut App) {
    if let Some(r) = &mut app.workbench.replay {
        r.finish();
        app.workbench.dirty = true;
    }
}

/// Adds the obstacle `add` makes at the workspace's centre.
pub(super) fn add_at_centre(app: &mut App, add: fn([f64; 3]) -> Edit) {
    let b = app.workbench.parts().bounds;
    let c = [
        0.5 * (b.min[0] + b.max[0]),
        0.5 * (b.min[1] + b.max[1]),
        0.5 * (b.min[2] + b.max[2]),
    ];
    if let Err(e) = app.workbench.apply(&add(c)) {
        app.workbench.say(e.to_string(), true);
    }
}

pub(super) fn save_scene(app: &mut App) {
    let path = PathBuf::from(app.path_field.trim());
    if let Err(e) = app.workbench.save(&path) {
        app.workbench.say(e.to_string(), true);
    }
}
