//! Which burn backend runs a model: `flex` on the CPU, or wgpu (a real GPU,
//! or Mesa lavapipe on a CPU-only machine).

use burn::tensor::{Device, DeviceKind};

/// The `--backend` choice.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum, serde::Serialize, serde::Deserialize,
)]
#[serde(rename_all = "lowercase")]
pub enum BackendKind {
    /// burn's pure-Rust CPU backend (`flex`). The default: on these machines
    /// the only wgpu adapter is a software one, about 270× slower for models
    /// this small (STACK.md).
    Cpu,
    /// burn-wgpu on the default adapter.
    Wgpu,
}

impl BackendKind {
    /// The burn device (without autodiff).
    pub fn device(self) -> Device {
        match self {
            BackendKind::Cpu => Device::flex(),
            BackendKind::Wgpu => Device::wgpu(DeviceKind::DefaultDevice),
        }
    }

    /// The name used on the command line.
    pub fn name(self) -> &'static str {
        match self {
            BackendKind::Cpu => "cpu",
            BackendKind::Wgpu => "wgpu",
        }
    }
}
