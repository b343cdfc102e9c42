//! The wgpu side: two pipelines over one shader, drawing a [`Mesh`] into any
//! colour target (an off-screen texture here, the window's surface in the
//! workbench), and the off-screen path that reads frames back as RGBA.

use super::draw2d;
use super::draw3d;
use super::frame::{Frame, Style};
use super::gpu::{Gpu, RenderError};
use super::mesh::{Mesh, Vertex};
use super::palette;
use super::view::{View2, View3};
use glam::{Mat4, Vec3};
use wgpu::util::DeviceExt;

/// The colour format of off-screen frames (sRGB, so readback gives sRGB bytes).
pub const OFFSCREEN_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Samples per pixel with MSAA on.
pub const MSAA_SAMPLES: u32 = 4;

#[repr(C)]
#[derive(Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    clip_from_world: [[f32; 4]; 4],
    light: [f32; 4],
}

/// A frame's geometry and camera, ready to upload.
pub struct Prepared {
    /// The triangles.
    pub mesh: Mesh,
    /// Clip space from world space.
    pub clip_from_world: Mat4,
    /// Whether the scene layer is depth-tested (3D) or painted in order (2D).
    pub depth_tested: bool,
    /// The clear colour (linear).
    pub clear: [f32; 4],
}

/// Builds the mesh and camera for `frame` at `style`'s size.
pub fn prepare(frame: &Frame, style: &Style) -> Prepared {
    let size = [style.width, style.height];
    if frame.scene.robot.workspace_dims() == 3 {
        let view = View3::new(&style.camera, &frame.scene.bounds, size);
        Prepared {
            mesh: draw3d::mesh(frame, &view),
            clip_from_world: view.clip_from_world,
            depth_tested: true,
            clear: palette::linear(palette::BACKGROUND),
        }
    } else {
        let view = View2::fit(&frame.scene.bounds, size).pan_zoom(style.pan_zoom);
        Prepared {
            mesh: draw2d::mesh(frame, &view),
            clip_from_world: view.clip_from_world(),
            depth_tested: false,
            clear: palette::linear(palette::MARGIN),
        }
    }
}

/// Where a pass draws: the colour view (multisampled when MSAA is on), its
/// resolve target, and a depth view with the same sample count.
pub struct Target<'a> {
    /// The view drawn into.
    pub color: &'a wgpu::TextureView,
    /// The single-sample view that MSAA resolves into.
    pub resolve: Option<&'a wgpu::TextureView>,
    /// Depth, same size and sample count as `color`.
    pub depth: &'a wgpu::TextureView,
}

/// Pipelines for one colour format and sample count.
pub struct SceneRenderer {
    depth_tested: wgpu::RenderPipeline,
    painted: wgpu::RenderPipeline,
    bind_layout: wgpu::BindGroupLayout,
    /// Samples per pixel the pipelines expect.
    pub sample_count: u32,
}

impl SceneRenderer {
    /// Compiles the shader and builds the pipelines.
    pub fn new(device: &wgpu::Device, format: wgpu::TextureFormat, sample_count: u32) -> Self {
        let shader = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../shaders/scene.wgsl").into()),
        });
        let bind_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("globals"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&bind_layout)],
            immediate_size: 0,
        });
        let attributes = wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x4];
        let make = |depth: bool| {
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some(if depth {
                    "scene-depth"
                } else {
                    "scene-painted"
                }),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &shader,
                    entry_point: Some("vs_main"),
                    compilation_options: Default::default(),
                    buffers: &[Some(wgpu::VertexBufferLayout {
                        array_stride: std::mem::size_of::<Vertex>() as u64,
                        step_mode: wgpu::VertexStepMode::Vertex,
                        attributes: &attributes,
                    })],
                },
                primitive: wgpu::PrimitiveState::default(),
                depth_stencil: Some(wgpu::DepthStencilState {
                    format: DEPTH_FORMAT,
                    depth_write_enabled: Some(depth),
                    depth_compare: Some(if depth {
                        wgpu::CompareFunction::Less
                    } else {
                        wgpu::CompareFunction::Always
                    }),
                    stencil: Default::default(),
                    bias: Default::default(),
                }),
                multisample: wgpu::MultisampleState {
                    count: sample_count,
                    ..Default::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module: &shader,
                    entry_point: Some("fs_main"),
                    compilation_options: Default::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        };
        SceneRenderer {
            depth_tested: make(true),
            painted: make(false),
            bind_layout,
            sample_count,
        }
    }

    /// Records a pass that clears `target` and draws `prepared`.
    pub fn encode(
        &self,
        device: &wgpu::Device,
        encoder: &mut wgpu::CommandEncoder,
        target: &Target,
        prepared: &Prepared,
    ) {
        let light = Vec3::new(0.35, -0.5, 0.8).normalize();
        let globals = Globals {
            clip_from_world: prepared.clip_from_world.to_cols_array_2d(),
            light: light.extend(0.0).to_array(),
        };
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("globals"),
            contents: bytemuck::bytes_of(&globals),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("globals"),
            layout: &self.bind_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            }],
        });
        let upload = |v: &[Vertex]| {
            (!v.is_empty()).then(|| {
                device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some("vertices"),
                    contents: bytemuck::cast_slice(v),
                    usage: wgpu::BufferUsages::VERTEX,
                })
            })
        };
        let scene = upload(&prepared.mesh.scene);
        let overlay = upload(&prepared.mesh.overlay);
        let [r, g, b, a] = prepared.clear.map(f64::from);
        let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("scene"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: target.color,
                depth_slice: None,
                resolve_target: target.resolve,
                ops: wgpu::Operations {
                    load: wgpu::LoadOp::Clear(wgpu::Color { r, g, b, a }),
                    store: wgpu::StoreOp::Store,
                },
            })],
            depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                view: target.depth,
                depth_ops: Some(wgpu::Operations {
                    load: wgpu::LoadOp::Clear(1.0),
                    store: wgpu::StoreOp::Discard,
                }),
                stencil_ops: None,
            }),
            timestamp_writes: None,
            occlusion_query_set: None,
            multiview_mask: None,
        });
        pass.set_bind_group(0, &bind, &[]);
        let draws = [
            (
                &scene,
                prepared.mesh.scene.len(),
                if prepared.depth_tested {
                    &self.depth_tested
                } else {
                    &self.painted
                },
            ),
            (&overlay, prepared.mesh.overlay.len(), &self.painted),
        ];
        for (buf, n, pipeline) in draws {
            if let Some(buf) = buf {
                pass.set_pipeline(pipeline);
                pass.set_vertex_buffer(0, buf.slice(..));
                pass.draw(0..n as u32, 0..1);
            }
        }
    }
}

/// Renders frames off-screen and reads them back; keeps its pipelines
/// between frames.
pub struct Offscreen {
    gpu: Gpu,
    msaa: Option<SceneRenderer>,
    single: Option<SceneRenderer>,
}

impl Offscreen {
    /// An off-screen renderer on `gpu`.
    pub fn new(gpu: Gpu) -> Self {
        Offscreen {
            gpu,
            msaa: None,
            single: None,
        }
    }

    /// Opens the default adapter (see [`Gpu::headless`]).
    pub fn headless() -> Result<Self, RenderError> {
        Ok(Offscreen::new(Gpu::headless()?))
    }

    /// The GPU in use.
    pub fn gpu(&self) -> &Gpu {
        &self.gpu
    }

    /// Renders `frame` and returns its RGBA pixels (sRGB, row 0 at the top).
    pub fn render(
        &mut self,
        frame: &Frame,
        style: &Style,
    ) -> Result<image::RgbaImage, RenderError> {
        let texture = self.render_texture(frame, style)?;
        read_texture(&self.gpu, &texture)
    }

    /// Renders `frame` into a new single-sample texture ([`OFFSCREEN_FORMAT`],
    /// usable as a copy source and for sampling, as the workbench shows it;
    /// it can also be viewed as the non-sRGB format to read its bytes as they are).
    pub fn render_texture(
        &mut self,
        frame: &Frame,
        style: &Style,
    ) -> Result<wgpu::Texture, RenderError> {
        let max = self.gpu.device.limits().max_texture_dimension_2d;
        if style.width == 0 || style.height == 0 || style.width > max || style.height > max {
            return Err(RenderError::Size {
                width: style.width,
                height: style.height,
                max,
            });
        }
        let prepared = prepare(frame, style);
        let device = &self.gpu.device;
        let samples = if style.msaa { MSAA_SAMPLES } else { 1 };
        let slot = if style.msaa {
            &mut self.msaa
        } else {
            &mut self.single
        };
        let renderer =
            slot.get_or_insert_with(|| SceneRenderer::new(device, OFFSCREEN_FORMAT, samples));
        let size = wgpu::Extent3d {
            width: style.width,
            height: style.height,
            depth_or_array_layers: 1,
        };
        // The frame may also be viewed without the sRGB decoding, as the
        // gamma-encoded bytes egui expects of the textures it shows.
        let gamma_view = [OFFSCREEN_FORMAT.remove_srgb_suffix()];
        let texture = |label, format, samples, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: samples,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: if format == OFFSCREEN_FORMAT && samples == 1 {
                    &gamma_view
                } else {
                    &[]
                },
            })
        };
        let out = texture(
            "frame",
            OFFSCREEN_FORMAT,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let out_view = out.create_view(&Default::default());
        let ms = (samples > 1).then(|| {
            texture(
                "frame-msaa",
                OFFSCREEN_FORMAT,
                samples,
                wgpu::TextureUsages::RENDER_ATTACHMENT,
            )
        });
        let ms_view = ms.as_ref().map(|t| t.create_view(&Default::default()));
        let depth = texture(
            "depth",
            DEPTH_FORMAT,
            samples,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let depth_view = depth.create_view(&Default::default());
        let target = match &ms_view {
            Some(v) => Target {
                color: v,
                resolve: Some(&out_view),
                depth: &depth_view,
            },
            None => Target {
                color: &out_view,
                resolve: None,
                depth: &depth_view,
            },
        };
        let mut encoder = device.create_command_encoder(&Default::default());
        renderer.encode(device, &mut encoder, &target, &prepared);
        self.gpu.queue.submit([encoder.finish()]);
        Ok(out)
    }
}

/// Reads a whole 2D texture back as RGBA8 (row 0 at the top). The texture
/// needs `COPY_SRC` and an 8-bit RGBA or BGRA format (sRGB or not); BGRA is
/// swizzled, so window screenshots come out in RGBA too.
pub fn read_texture(gpu: &Gpu, texture: &wgpu::Texture) -> Result<image::RgbaImage, RenderError> {
    use wgpu::TextureFormat as F;
    let bgra = match texture.format() {
        F::Rgba8Unorm | F::Rgba8UnormSrgb => false,
        F::Bgra8Unorm | F::Bgra8UnormSrgb => true,
        other => {
            return Err(RenderError::Readback(format!(
                "cannot read back a {other:?} texture"
            )));
        }
    };
    let (width, height) = (texture.width(), texture.height());
    let device = &gpu.device;
    let row = width * 4;
    let padded =
        row.div_ceil(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT) * wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: padded as u64 * height as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    encoder.copy_texture_to_buffer(
        texture.as_image_copy(),
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(height),
            },
        },
        texture.size(),
    );
    gpu.queue.submit([encoder.finish()]);
    let (tx, rx) = std::sync::mpsc::channel();
    buffer.map_async(wgpu::MapMode::Read, .., move |r| {
        let _ = tx.send(r);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    rx.recv()
        .map_err(|e| RenderError::Readback(e.to_string()))?
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    let mut pixels = Vec::with_capacity((row * height) as usize);
    {
        let view = buffer
            .get_mapped_range(..)
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        for r in 0..height as usize {
            let start = r * padded as usize;
            pixels.extend_from_slice(&view[start..start + row as usize]);
        }
    }
    buffer.unmap();
    if bgra {
        for px in pixels.chunks_exact_mut(4) {
            px.swap(0, 2);
        }
    }
    image::RgbaImage::from_raw(width, height, pixels)
        .ok_or_else(|| RenderError::Readback("short buffer".into()))
}
