//! The `silrrt` command line: a thin shell over the library.

mod cli;

fn main() -> std::process::ExitCode {
    quiet_mesa_device_select();
    cli::run()
}

/// Mesa's Vulkan `device_select` layer tries to reach a Wayland display when
/// wgpu lists adapters, and without one prints "error: XDG_RUNTIME_DIR is
/// invalid" though nothing is wrong. On a headless run we turn the layer off
/// (`NODEVICE_SELECT=1`) unless the user set it, or there is a display.
fn quiet_mesa_device_select() {
    let has_display = ["WAYLAND_DISPLAY", "DISPLAY", "XDG_RUNTIME_DIR"]
        .iter()
        .any(|v| std::env::var_os(v).is_some());
    if !has_display && std::env::var_os("NODEVICE_SELECT").is_none() {
        // SAFETY: this runs first thing in `main`, before any other thread
        // exists, so nothing can read the environment concurrently.
        #[allow(unsafe_code)]
        unsafe {
            std::env::set_var("NODEVICE_SELECT", "1")
        };
    }
}
