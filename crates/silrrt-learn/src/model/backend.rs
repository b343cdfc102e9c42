//! Which burn backend runs a model: `flex` on the CPU, or wgpu (a real GPU,
//! or Mesa lavapipe on a CPU-only machine), or `auto`, which picks wgpu only
//! when a hardware adapter exists.

use super::probe::Workload;
use burn::tensor::{Device, DeviceKind};
use std::sync::OnceLock;

/// The `--backend` choice.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BackendKind {
    /// Whichever of `cpu` and `wgpu` a one-time measurement finds faster
    /// for the work at hand ([`super::probe`]); `cpu` when the only adapter
    /// is a software one (lavapipe is about 270× slower than `flex` for
    /// models this small, `docs/learned-sampler.md`, *Speed*).
    Auto,
    /// burn's pure-Rust CPU backend (`flex`).
    Cpu,
    /// burn-wgpu on the default adapter.
    Wgpu,
}

/// Every wgpu adapter's description (enumerated once per process).
fn adapters() -> &'static [wgpu::AdapterInfo] {
    static ADAPTERS: OnceLock<Vec<wgpu::AdapterInfo>> = OnceLock::new();
    ADAPTERS.get_or_init(|| {
        // No display: GL is left out, as the renderer's headless device does
        // (probing it without one prints EGL errors).
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        desc.backends = wgpu::Backends::from_env().unwrap_or(wgpu::Backends::PRIMARY);
        let instance = wgpu::Instance::new(desc);
        pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()))
            .iter()
            .map(|a| a.get_info())
            .collect()
    })
}

/// Whether any wgpu adapter is a hardware one.
pub fn hardware_adapter_present() -> bool {
    adapters()
        .iter()
        .any(|a| a.device_type != wgpu::DeviceType::Cpu)
}

/// The adapter `wgpu` runs on: the first hardware one, else the first.
pub fn default_adapter() -> Option<&'static wgpu::AdapterInfo> {
    let all = adapters();
    all.iter()
        .find(|a| a.device_type != wgpu::DeviceType::Cpu)
        .or(all.first())
}

impl BackendKind {
    /// `Cpu` or `Wgpu` for `workload`: `Auto` by the process's probe
    /// ([`super::probe::probe`]), measured the first time it is asked.
    pub fn resolve_for(self, workload: Workload) -> BackendKind {
        match self {
            BackendKind::Auto if !hardware_adapter_present() => BackendKind::Cpu,
            BackendKind::Auto => super::probe::probe(workload).choice,
            k => k,
        }
    }

    /// [`resolve_for`](Self::resolve_for) planning.
    pub fn resolve(self) -> BackendKind {
        self.resolve_for(Workload::Planning)
    }

    /// The burn device (without autodiff) for `workload`.
    pub fn device_for(self, workload: Workload) -> Device {
        match self.resolve_for(workload) {
            BackendKind::Wgpu => Device::wgpu(DeviceKind::DefaultDevice),
            _ => Device::flex(),
        }
    }

    /// The burn device (without autodiff) for planning.
    pub fn device(self) -> Device {
        self.device_for(Workload::Planning)
    }

    /// What `Auto` measured for `workload`, when it measured anything (a
    /// hardware adapter is present): a line for the log.
    pub fn probe_report(self, workload: Workload) -> Option<String> {
        (self == BackendKind::Auto && hardware_adapter_present())
            .then(|| super::probe::probe(workload).describe())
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
    fn explicit_choices_are_kept_and_auto_follows_the_probe() {
        for w in [Workload::Planning, Workload::Training] {
            assert_eq!(BackendKind::Cpu.resolve_for(w), BackendKind::Cpu);
            assert_eq!(BackendKind::Wgpu.resolve_for(w), BackendKind::Wgpu);
            let auto = BackendKind::Auto.resolve_for(w);
            if hardware_adapter_present() {
                assert_eq!(auto, crate::model::probe::probe(w).choice);
            } else {
                // No hardware adapter: nothing to time, and no report.
                assert_eq!(auto, BackendKind::Cpu);
                assert_eq!(BackendKind::Auto.probe_report(w), None);
            }
        }
        assert_eq!(BackendKind::Cpu.probe_report(Workload::Planning), None);
    }
}
