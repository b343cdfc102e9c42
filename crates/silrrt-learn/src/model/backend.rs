//! Which burn backend runs a model: `flex` on the CPU, or wgpu (a real GPU,
//! or Mesa lavapipe on a CPU-only machine), or `auto`, which picks wgpu only
//! when a hardware adapter exists.

use burn::tensor::{Device, DeviceKind};
use std::sync::OnceLock;

/// The `--backend` choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BackendKind {
    /// wgpu when there is a hardware GPU adapter, else `cpu`: a software
    /// adapter (lavapipe) is about 270× slower than `flex` for models this
    /// small (`docs/learned-sampler.md`, *Speed*).
    Auto,
    /// burn's pure-Rust CPU backend (`flex`).
    Cpu,
    /// burn-wgpu on the default adapter.
    Wgpu,
}

/// Whether any wgpu adapter is a hardware one (probed once per process).
pub fn hardware_adapter_present() -> bool {
    static PRESENT: OnceLock<bool> = OnceLock::new();
    *PRESENT.get_or_init(|| {
        // No display: GL is left out, as the renderer's headless device does
        // (probing it without one prints EGL errors).
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        desc.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY);
        let instance = wgpu::Instance::new(desc);
        pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()))
            .iter()
            .any(|a| a.get_info().device_type != wgpu::DeviceType::Cpu)
    })
}

impl BackendKind {
    /// `Cpu` or `Wgpu`: `Auto` resolved by probing the adapters.
    pub fn resolve(self) -> BackendKind {
        match self {
            BackendKind::Auto if hardware_adapter_present() => BackendKind::Wgpu,
            BackendKind::Auto => BackendKind::Cpu,
            k => k,
        }
    }

    /// The burn device (without autodiff).
    pub fn device(self) -> Device {
        match self.resolve() {
            BackendKind::Wgpu => Device::wgpu(DeviceKind::DefaultDevice),
            _ => Device::flex(),
        }
    }

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            BackendKind::Auto => "auto",
            BackendKind::Cpu => "cpu",
            BackendKind::Wgpu => "wgpu",
        }
    }
}

impl silrrt_core::named::Named for BackendKind {
    const ALL: &'static [BackendKind] = &[BackendKind::Auto, BackendKind::Cpu, BackendKind::Wgpu];
    fn name(self) -> &'static str {
        BackendKind::name(self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn explicit_choices_are_kept_and_auto_resolves_to_one_of_them() {
        assert_eq!(BackendKind::Cpu.resolve(), BackendKind::Cpu);
        assert_eq!(BackendKind::Wgpu.resolve(), BackendKind::Wgpu);
        let auto = BackendKind::Auto.resolve();
        assert_eq!(auto == BackendKind::Wgpu, hardware_adapter_present());
    }
}
