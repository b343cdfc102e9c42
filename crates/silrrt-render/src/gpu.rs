//! Getting a wgpu device without a window: a real GPU, or Mesa lavapipe on a
//! machine without one.

/// Why rendering could not start or finish.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    /// No adapter at all.
    #[error(
        "no GPU adapter found (wgpu: {0}). On a machine without a GPU install Mesa's \
         software Vulkan driver: `apt-get install mesa-vulkan-drivers` (Debian/Ubuntu)"
    )]
    NoAdapter(String),
    /// The adapter refused to give a device.
    #[error("the GPU adapter `{adapter}` gave no device: {message}")]
    NoDevice {
        /// The adapter's name.
        adapter: String,
        /// wgpu's message.
        message: String,
    },
    /// Reading the rendered image back failed.
    #[error("reading the frame back from the GPU failed: {0}")]
    Readback(String),
    /// The requested size is zero or too large for the adapter.
    #[error("frame size {width}×{height} is not possible (1 to {max} pixels a side)")]
    Size {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The adapter's largest 2D texture side.
        max: u32,
    },
}

/// A device and queue for off-screen rendering.
pub struct Gpu {
    /// The wgpu device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// What the adapter is, for logs and skip messages.
    pub adapter_info: wgpu::AdapterInfo,
}

/// A wgpu instance with no display, on the backends named by `WGPU_BACKEND`
/// or else the primary ones (Vulkan, Metal, DX12). GL is left out by
/// default: probing it without a display prints EGL errors, and rerun lists
/// Mesa's GL llvmpipe as crash-prone.
pub fn headless_instance() -> wgpu::Instance {
    let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
    desc.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY);
    wgpu::Instance::new(desc)
}

impl Gpu {
    /// Opens the default adapter with no surface. Honours `WGPU_BACKEND` and
    /// `WGPU_ADAPTER_NAME` (e.g. `llvmpipe`).
    pub fn headless() -> Result<Gpu, RenderError> {
        let instance = headless_instance();
        let adapter = pollster::block_on(wgpu::util::initialize_adapter_from_env_or_default(
            &instance, None,
        ))
        .map_err(|e| RenderError::NoAdapter(e.to_string()))?;
        let adapter_info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("silrrt-render"),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| RenderError::NoDevice {
            adapter: adapter_info.name.clone(),
            message: e.to_string(),
        })?;
        Ok(Gpu {
            device,
            queue,
            adapter_info,
        })
    }

    /// Whether the adapter is a software renderer (lavapipe, llvmpipe, WARP).
    pub fn is_software(&self) -> bool {
        self.adapter_info.device_type == wgpu::DeviceType::Cpu
    }

    /// The adapter in words, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu)`.
    pub fn describe(&self) -> String {
        format!(
            "{} ({:?}, {:?})",
            self.adapter_info.name, self.adapter_info.backend, self.adapter_info.device_type
        )
    }
}
