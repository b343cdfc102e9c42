//! The window shell: winit events, the wgpu surface, egui through
//! egui-winit and egui-wgpu, the scene texture drawn by the shared
//! [`silrrt_render::Offscreen`] renderer, screenshots, and the scripted mode
//! used by tests and automation.

use super::{App, panel};
use silrrt_render::renderer::read_texture;
use silrrt_render::{Gpu, Offscreen, Style};
use std::path::PathBuf;
use std::sync::Arc;
use winit::application::ApplicationHandler;
use winit::dpi::LogicalSize;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, ControlFlow, EventLoop};
use winit::window::{Window, WindowId};

/// Unattended runs: plan at once, write a screenshot, exit after N frames.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ScriptOptions {
    /// Plan and replay as soon as the window opens.
    pub autorun: bool,
    /// Write the window to this PNG before exiting (with `exit_after_frames`).
    pub screenshot: Option<PathBuf>,
    /// Close after this many frames (the replay is finished first).
    pub exit_after_frames: Option<u64>,
}

/// Why the window could not run.
#[derive(Debug, thiserror::Error)]
pub enum WindowError {
    /// No display to open a window on.
    #[error(
        "no display to open the workbench window on ({0}). Set DISPLAY to an X server \
         (or run under `xvfb-run`), or render headless frames to Rerun with \
         `silrrt record --scene FILE --out run.rrd`"
    )]
    NoDisplay(String),
    /// No GPU adapter or device for the window.
    #[error("no GPU for the window: {0} (on a machine without a GPU, install mesa-vulkan-drivers)")]
    Gpu(String),
    /// The screenshot could not be written.
    #[error("screenshot {path}: {message}")]
    Screenshot {
        /// Where it was to go.
        path: String,
        /// What failed.
        message: String,
    },
}

/// Whether the environment names a display (X11 or Wayland).
pub fn display_available() -> bool {
    ["DISPLAY", "WAYLAND_DISPLAY"]
        .iter()
        .any(|v| std::env::var_os(v).is_some_and(|s| !s.is_empty()))
}

/// Opens the window and runs the workbench until it is closed.
pub fn run(app: App, script: ScriptOptions) -> Result<(), WindowError> {
    if !display_available() {
        return Err(WindowError::NoDisplay(
            "neither DISPLAY nor WAYLAND_DISPLAY is set".into(),
        ));
    }
    let event_loop = EventLoop::new().map_err(|e| WindowError::NoDisplay(e.to_string()))?;
    let mut shell = Shell {
        app,
        script,
        gfx: None,
        frames: 0,
        error: None,
        screenshots: 0,
    };
    event_loop
        .run_app(&mut shell)
        .map_err(|e| WindowError::NoDisplay(e.to_string()))?;
    match shell.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

/// The GPU side of the window. Field order is drop order: the egui
/// renderer and state go before the surface, the device and the window
/// (egui#7369).
struct Gfx {
    egui_renderer: egui_wgpu::Renderer,
    egui_state: egui_winit::State,
    scene_texture: Option<(egui::TextureId, wgpu::Texture)>,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    offscreen: Offscreen,
    window: Arc<Window>,
}

struct Shell {
    app: App,
    script: ScriptOptions,
    gfx: Option<Gfx>,
    frames: u64,
    error: Option<WindowError>,
    screenshots: u32,
}

impl Gfx {
    fn new(el: &ActiveEventLoop) -> Result<Gfx, WindowError> {
        let attrs = Window::default_attributes()
            .with_title("silrrt workbench")
            .with_inner_size(LogicalSize::new(1280.0, 800.0));
        let window = Arc::new(
            el.create_window(attrs)
                .map_err(|e| WindowError::NoDisplay(e.to_string()))?,
        );
        let mut desc = wgpu::InstanceDescriptor::new_with_display_handle_from_env(Box::new(
            el.owned_display_handle(),
        ));
        desc.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY);
        let instance = wgpu::Instance::new(desc);
        let surface = instance
            .create_surface(window.clone())
            .map_err(|e| WindowError::Gpu(e.to_string()))?;
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            compatible_surface: Some(&surface),
            ..Default::default()
        }))
        .map_err(|e| WindowError::Gpu(e.to_string()))?;
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("silrrt-workbench"),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| WindowError::Gpu(e.to_string()))?;
        let caps = surface.get_capabilities(&adapter);
        // egui wants a gamma-space target; the scene texture is sRGB and
        // egui samples it like its own textures.
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| !f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .ok_or_else(|| WindowError::Gpu("the surface offers no format".into()))?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps
                .alpha_modes
                .first()
                .copied()
                .unwrap_or(wgpu::CompositeAlphaMode::Auto),
            view_formats: vec![],
            color_space: wgpu::SurfaceColorSpace::Auto,
        };
        surface.configure(&device, &config);
        let egui_state = egui_winit::State::new(
            figure_type_context(),
            egui::ViewportId::ROOT,
            window.as_ref(),
            Some(window.scale_factor() as f32),
            None,
            Some(device.limits().max_texture_dimension_2d as usize),
        );
        let egui_renderer =
            egui_wgpu::Renderer::new(&device, format, egui_wgpu::RendererOptions::default());
        let gpu = Gpu {
            device,
            queue,
            adapter_info: adapter.get_info(),
        };
        Ok(Gfx {
            egui_renderer,
            egui_state,
            scene_texture: None,
            surface,
            config,
            offscreen: Offscreen::new(gpu),
            window,
        })
    }

    fn resize(&mut self, w: u32, h: u32) {
        if w > 0 && h > 0 {
            self.config.width = w;
            self.config.height = h;
            self.surface
                .configure(&self.offscreen.gpu().device, &self.config);
        }
    }

    /// Draws the scene into the texture egui shows, when it changed.
    fn update_scene(&mut self, app: &mut App) {
        let size = app.canvas_px;
        let stale = self
            .scene_texture
            .as_ref()
            .is_none_or(|(_, t)| t.width() != size[0] || t.height() != size[1]);
        if !(app.workbench.dirty || stale) {
            return;
        }
        let bodies = app.workbench.bodies();
        let Some(frame) = app.workbench.frame(&bodies) else {
            return;
        };
        let style = Style {
            width: size[0].clamp(1, 4096),
            height: size[1].clamp(1, 4096),
            msaa: true,
            camera: app.workbench.view.camera,
            pan_zoom: app.workbench.view.pan_zoom,
        };
        let texture = match self.offscreen.render_texture(&frame, &style) {
            Ok(t) => t,
            Err(e) => {
                app.workbench.say(format!("render: {e}"), true);
                return;
            }
        };
        // egui treats texture bytes as gamma-encoded: show the frame through
        // its non-sRGB view so that its colours come out as rendered.
        let view = texture.create_view(&wgpu::TextureViewDescriptor {
            format: Some(texture.format().remove_srgb_suffix()),
            ..Default::default()
        });
        let device = &self.offscreen.gpu().device;
        let id = match &self.scene_texture {
            Some((id, _)) => {
                self.egui_renderer.update_egui_texture_from_wgpu_texture(
                    device,
                    &view,
                    wgpu::FilterMode::Linear,
                    *id,
                );
                *id
            }
            None => {
                self.egui_renderer
                    .register_native_texture(device, &view, wgpu::FilterMode::Linear)
            }
        };
        self.scene_texture = Some((id, texture));
        app.workbench.dirty = false;
        app.stream();
    }

    /// Runs one egui pass and presents it; returns the paint jobs and
    /// whether egui asks for another frame at once.
    fn frame(&mut self, app: &mut App) -> Result<(bool, Option<image::RgbaImage>), WindowError> {
        if self.scene_texture.is_none() {
            self.update_scene(app);
        }
        let raw = self.egui_state.take_egui_input(&self.window);
        let ctx = self.egui_state.egui_ctx().clone();
        let texture = self.scene_texture.as_ref().map(|(id, _)| *id);
        let out = ctx.run_ui(raw, |ui| panel::ui(app, ui, texture));
        self.egui_state
            .handle_platform_output(&self.window, out.platform_output);
        // The state may have changed in the pass: redraw the scene before
        // egui paints it, so what is shown is this frame's state.
        self.update_scene(app);
        let jobs = ctx.tessellate(out.shapes, out.pixels_per_point);
        let gpu = self.offscreen.gpu();
        let (device, queue) = (&gpu.device, &gpu.queue);
        for (id, deltas) in &out.textures_delta.set {
            for delta in deltas {
                self.egui_renderer.update_texture(device, queue, *id, delta);
            }
        }
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [self.config.width, self.config.height],
            pixels_per_point: out.pixels_per_point,
        };
        let surface_texture = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => Some(t),
            wgpu::CurrentSurfaceTexture::Outdated | wgpu::CurrentSurfaceTexture::Lost => {
                self.surface.configure(device, &self.config);
                None
            }
            _ => None,
        };
        let shot = if app.requests.screenshot {
            app.requests.screenshot = false;
            Some(self.paint_offscreen(&jobs, &screen)?)
        } else {
            None
        };
        if let Some(st) = surface_texture {
            let view = st.texture.create_view(&Default::default());
            self.paint(&view, &jobs, &screen);
            self.offscreen.gpu().queue.present(st);
        }
        for id in &out.textures_delta.free {
            self.egui_renderer.free_texture(id);
        }
        let again = out
            .viewport_output
            .get(&egui::ViewportId::ROOT)
            .is_some_and(|v| v.repaint_delay.is_zero());
        Ok((again, shot))
    }

    fn paint(
        &mut self,
        target: &wgpu::TextureView,
        jobs: &[egui::ClippedPrimitive],
        screen: &egui_wgpu::ScreenDescriptor,
    ) {
        let gpu = self.offscreen.gpu();
        let (device, queue) = (&gpu.device, &gpu.queue);
        let mut encoder = device.create_command_encoder(&Default::default());
        let extra = self
            .egui_renderer
            .update_buffers(device, queue, &mut encoder, jobs, screen);
        {
            let pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("egui"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: target,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::BLACK),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            self.egui_renderer
                .render(&mut pass.forget_lifetime(), jobs, screen);
        }
        queue.submit(extra.into_iter().chain([encoder.finish()]));
    }

    /// Paints the same frame into a texture and reads it back.
    fn paint_offscreen(
        &mut self,
        jobs: &[egui::ClippedPrimitive],
        screen: &egui_wgpu::ScreenDescriptor,
    ) -> Result<image::RgbaImage, WindowError> {
        let texture = self
            .offscreen
            .gpu()
            .device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some("screenshot"),
                size: wgpu::Extent3d {
                    width: self.config.width,
                    height: self.config.height,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: self.config.format,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            });
        let view = texture.create_view(&Default::default());
        self.paint(&view, jobs, screen);
        read_texture(self.offscreen.gpu(), &texture).map_err(|e| WindowError::Screenshot {
            path: "(window)".into(),
            message: e.to_string(),
        })
    }
}

/// An egui context whose proportional text is the figures' Noto Sans, so
/// that the workbench's screenshots and the figures share one typeface
/// (egui's own fonts stay behind it for the glyphs it lacks).
fn figure_type_context() -> egui::Context {
    let ctx = egui::Context::default();
    let mut fonts = egui::FontDefinitions::default();
    let name = silrrt_render::text::FAMILY.to_string();
    fonts.font_data.insert(
        name.clone(),
        std::sync::Arc::new(egui::FontData::from_static(silrrt_render::text::REGULAR)),
    );
    if let Some(family) = fonts.families.get_mut(&egui::FontFamily::Proportional) {
        family.insert(0, name);
    }
    ctx.set_fonts(fonts);
    ctx
}

impl Shell {
    fn fail(&mut self, el: &ActiveEventLoop, e: WindowError) {
        self.error = Some(e);
        el.exit();
    }

    fn redraw(&mut self, el: &ActiveEventLoop) {
        let Some(gfx) = self.gfx.as_mut() else {
            return;
        };
        self.frames += 1;
        let last = self
            .script
            .exit_after_frames
            .is_some_and(|n| self.frames >= n);
        if self.frames == 1 && self.script.autorun {
            self.app.workbench.plan(true);
        }
        if last {
            // The final frame shows the finished search.
            if let Some(r) = &mut self.app.workbench.replay {
                r.finish();
            }
            self.app.workbench.dirty = true;
            if self.script.screenshot.is_some() {
                self.app.requests.screenshot = true;
            }
        }
        let result = gfx.frame(&mut self.app);
        let (again, shot) = match result {
            Ok(r) => r,
            Err(e) => return self.fail(el, e),
        };
        if let Some(img) = shot {
            let path = match (&self.script.screenshot, last) {
                (Some(p), true) => p.clone(),
                _ => {
                    self.screenshots += 1;
                    let name = self
                        .app
                        .workbench
                        .file
                        .as_ref()
                        .and_then(|f| f.file_stem())
                        .map_or("scene".into(), |s| s.to_string_lossy().into_owned());
                    PathBuf::from("screenshots").join(format!(
                        "workbench-{name}-{}-{:03}.png",
                        std::process::id(),
                        self.screenshots
                    ))
                }
            };
            let saved = path
                .parent()
                .filter(|d| !d.as_os_str().is_empty())
                .map_or(Ok(()), std::fs::create_dir_all)
                .and_then(|_| silrrt_render::save_png(&img, &path));
            match saved {
                Ok(()) => self
                    .app
                    .workbench
                    .say(format!("screenshot {}", path.display()), false),
                Err(e) => {
                    let err = WindowError::Screenshot {
                        path: path.display().to_string(),
                        message: e.to_string(),
                    };
                    if last {
                        return self.fail(el, err);
                    }
                    self.app.workbench.say(err.to_string(), true);
                }
            }
        }
        if last || self.app.requests.quit {
            el.exit();
            return;
        }
        if (again || self.script.exit_after_frames.is_some())
            && let Some(g) = &self.gfx
        {
            g.window.request_redraw();
        }
    }
}

impl ApplicationHandler for Shell {
    fn resumed(&mut self, el: &ActiveEventLoop) {
        if self.gfx.is_some() {
            return;
        }
        match Gfx::new(el) {
            Ok(g) => {
                g.window.request_redraw();
                self.gfx = Some(g);
            }
            Err(e) => self.fail(el, e),
        }
        if self.script.exit_after_frames.is_some() {
            el.set_control_flow(ControlFlow::Poll);
        }
    }

    fn window_event(&mut self, el: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(gfx) = self.gfx.as_mut() else {
            return;
        };
        let response = gfx.egui_state.on_window_event(&gfx.window, &event);
        match event {
            WindowEvent::CloseRequested => el.exit(),
            WindowEvent::Resized(size) => {
                gfx.resize(size.width, size.height);
                gfx.window.request_redraw();
            }
            WindowEvent::RedrawRequested => self.redraw(el),
            _ => {
                if response.repaint {
                    gfx.window.request_redraw();
                }
            }
        }
    }

    fn about_to_wait(&mut self, _el: &ActiveEventLoop) {
        if let Some(g) = &self.gfx
            && (self.script.exit_after_frames.is_some()
                || self
                    .app
                    .workbench
                    .replay
                    .as_ref()
                    .is_some_and(|r| r.playing)
                || self.app.wsil.running())
        {
            g.window.request_redraw();
        }
    }
}
