//! What `--backend auto` picks, by measurement: once per process and
//! workload, the same small network is timed on the CPU (`flex`, with the
//! planner's CPU decoder) and on each hardware wgpu adapter, and the faster
//! one wins.
//!
//! - **Planning** costs one encoding and [`DRAWS_PER_PLAN`] decoder draws
//!   (the median hard rigid-body plan makes about 21 decoder calls).
//! - **Training** costs one sampler step: a batch of [`PROBE_BATCH`]
//!   queries over [`PROBE_CLOUDS`] clouds, forward, backward and Adam.
//!
//! Software adapters (Mesa lavapipe, `DeviceType::Cpu`) are not timed:
//! they run these networks hundreds of times slower than `flex`
//! (docs/learned-sampler.md, *Speed*), and timing them would cost every
//! `auto` command seconds of shader compilation. [`measure`] can time
//! them anyway.

use super::cpu_decoder::CpuDecoder;
use super::learned_sampler::read_mixture;
use super::local::push_nearest_points;
use super::{BackendKind, DecoderInput, ModelMeta, SamplerConfig};
use burn::optim::{AdamConfig, GradientsParams};
use burn::tensor::{Device, DeviceKind, Tensor, TensorData};
use std::sync::OnceLock;
use std::time::Instant;

/// Decoder draws in the planning cost model.
pub const DRAWS_PER_PLAN: usize = 30;
/// Queries in the training probe's batch.
pub const PROBE_BATCH: usize = 64;
/// Point clouds in the training probe's batch.
pub const PROBE_CLOUDS: usize = 4;

/// What a backend is being chosen for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Workload {
    /// Plans with a loaded model (plan, evaluate, bench, the workbench).
    Planning,
    /// Gradient steps (train, wsil, dagger's fine-tuning, train-mpnet).
    Training,
}

impl Workload {
    /// What one unit of the workload is, for reports.
    pub fn unit(self) -> &'static str {
        match self {
            Workload::Planning => "plan (1 encoding + 30 draws)",
            Workload::Training => "training step",
        }
    }
}

/// One backend's time, or why it was not timed.
#[derive(Clone, Debug, PartialEq)]
pub enum Timing {
    /// Milliseconds per unit of the workload.
    Measured(f64),
    /// Not timed, and why.
    Skipped(String),
}

/// The probe's result for one workload.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// The workload.
    pub workload: Workload,
    /// The CPU backend's time.
    pub cpu: Timing,
    /// The wgpu adapter's name and time, if there is an adapter.
    pub wgpu: Option<(String, Timing)>,
    /// The backend `auto` uses.
    pub choice: BackendKind,
}

impl Probe {
    /// One line for the log: the choice and the times behind it.
    pub fn describe(&self) -> String {
        let t = |t: &Timing| match t {
            Timing::Measured(ms) => format!("{ms:.3} ms"),
            Timing::Skipped(why) => format!("not timed: {why}"),
        };
        let wgpu = match &self.wgpu {
            Some((name, timing)) => format!("wgpu on {name} {}", t(timing)),
            None => "no wgpu adapter".into(),
        };
        format!(
            "backend auto: {} for {:?} (per {}: cpu {}, {wgpu})",
            self.choice.name(),
            self.workload,
            self.workload.unit(),
            t(&self.cpu)
        )
    }
}

/// The network every probe times: the 2D sampler that `silrrt train`
/// trains by default, the paper's (the time does not depend on the weights).
fn probe_config() -> SamplerConfig {
    ModelMeta::for_env(silrrt_core::generate::Env::TwoD).sampler
}

/// A deterministic cloud of 1000 2D points in [−1, 1]².
fn cloud() -> Vec<f32> {
    (0..2000)
        .map(|i| ((i * 37 % 101) as f32 / 50.0) - 1.0)
        .collect()
}

/// The median of `runs` timings of `f`, ms, after one untimed warm-up run
/// (which compiles wgpu's shaders).
fn median_ms(runs: usize, mut f: impl FnMut()) -> f64 {
    f();
    let mut ms: Vec<f64> = (0..runs.max(1))
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    ms.sort_by(f64::total_cmp);
    ms[ms.len() / 2]
}

/// One plan's network work on `device`: the encoding, and the draws as the
/// planner makes them (the CPU decoder on `flex`, burn elsewhere).
fn planning_ms(device: &Device) -> f64 {
    let c = probe_config();
    let net = c.init(device);
    let points = cloud();
    let k = c.local_points;
    let tokens: Vec<f32> = (0..3 * c.token_dim).map(|i| i as f32 / 12.0).collect();
    let at = &tokens[tokens.len() - c.token_dim..][..c.point_dim];
    let encode = || {
        let t = Tensor::<3>::from_data(TensorData::new(points.clone(), [1, 1000, 2]), device);
        let latents = net.encode(t);
        // Reading back waits for the GPU.
        let _ = latents.clone().into_data();
        latents
    };
    let latents = encode();
    let encode_ms = median_ms(3, || {
        encode();
    });
    let draw_ms = if *device == Device::flex() {
        let fast = CpuDecoder::of(&net);
        let ctx = fast.context(&latents);
        median_ms(9, || {
            for _ in 0..10 {
                let mut local = Vec::new();
                push_nearest_points(&points, c.point_dim, at, k, &mut local);
                std::hint::black_box(fast.decode(&ctx, &tokens, &local));
            }
        }) / 10.0
    } else {
        median_ms(5, || {
            let mut local = Vec::new();
            push_nearest_points(&points, c.point_dim, at, k, &mut local);
            let input = DecoderInput::from_rows(
                tokens.clone(),
                Vec::new(),
                local,
                1,
                3,
                c.token_dim,
                k,
                c.point_dim,
                device,
            );
            std::hint::black_box(read_mixture(net.decode(latents.clone(), input)));
        })
    };
    encode_ms + DRAWS_PER_PLAN as f64 * draw_ms
}

/// One sampler training step on `device` (autodiff), ms.
fn training_ms(device: &Device) -> f64 {
    let c = probe_config();
    let device = device.clone().autodiff();
    let mut net = c.init(&device);
    let mut opt = AdamConfig::new().init();
    let points = cloud();
    let (n, t, k) = (PROBE_BATCH, c.context_nodes + 1, c.local_points);
    let rows = |len: usize| -> Vec<f32> { (0..len).map(|i| (i % 17) as f32 / 17.0).collect() };
    let mut step = || {
        let clouds: Vec<f32> = (0..PROBE_CLOUDS).flat_map(|_| points.clone()).collect();
        let cloud =
            Tensor::<3>::from_data(TensorData::new(clouds, [PROBE_CLOUDS, 1000, 2]), &device);
        let index: Vec<i64> = (0..n).map(|i| (i % PROBE_CLOUDS) as i64).collect();
        let latents = net.encode(cloud).select(
            0,
            Tensor::<1, burn::tensor::Int>::from_data(TensorData::new(index, [n]), &device),
        );
        let input = DecoderInput::from_rows(
            rows(n * t * c.token_dim),
            Vec::new(),
            rows(n * k * (c.point_dim + 1)),
            n,
            t,
            c.token_dim,
            k,
            c.point_dim,
            &device,
        );
        let target = Tensor::<2>::from_data(
            TensorData::new(rows(n * c.out_dim), [n, c.out_dim]),
            &device,
        );
        let nll = net.decode(latents, input).nll(target).mean();
        let grads = GradientsParams::from_grads(nll.backward(), &net);
        net = opt.step(1e-4, net.clone(), grads);
        // Reading a weight back waits for the step.
        let _ = nll.into_data();
    };
    median_ms(3, &mut step)
}

/// Times `workload` on the CPU and on the default wgpu adapter, software
/// adapters included when `time_software` (the probe leaves them out).
pub fn measure(workload: Workload, time_software: bool) -> Probe {
    let time = |device: &Device| match workload {
        Workload::Planning => planning_ms(device),
        Workload::Training => training_ms(device),
    };
    let cpu = time(&Device::flex());
    let wgpu = super::backend::default_adapter().map(|info| {
        let name = format!("{} ({:?})", info.name, info.device_type);
        if info.device_type == wgpu::DeviceType::Cpu && !time_software {
            return (name, Timing::Skipped("a software adapter".into()));
        }
        (
            name,
            Timing::Measured(time(&Device::wgpu(DeviceKind::DefaultDevice))),
        )
    });
    let choice = match &wgpu {
        Some((_, Timing::Measured(ms))) if *ms < cpu => BackendKind::Wgpu,
        _ => BackendKind::Cpu,
    };
    Probe {
        workload,
        cpu: Timing::Measured(cpu),
        wgpu,
        choice,
    }
}

/// The probe of `workload`, measured on first use and kept for the process.
pub fn probe(workload: Workload) -> &'static Probe {
    static PLANNING: OnceLock<Probe> = OnceLock::new();
    static TRAINING: OnceLock<Probe> = OnceLock::new();
    let slot = match workload {
        Workload::Planning => &PLANNING,
        Workload::Training => &TRAINING,
    };
    slot.get_or_init(|| measure(workload, false))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_cpu_is_timed_and_a_software_adapter_is_not() {
        let p = measure(Workload::Planning, false);
        let Timing::Measured(cpu) = p.cpu else {
            panic!("{p:?}")
        };
        // An encoding and 30 draws: well under a second, above a microsecond.
        assert!(cpu > 0.001 && cpu < 1000.0, "{cpu}");
        if let Some((name, timing)) = &p.wgpu
            && name.contains("(Cpu)")
        {
            assert_eq!(*timing, Timing::Skipped("a software adapter".into()));
            assert_eq!(p.choice, BackendKind::Cpu);
        }
        assert!(p.describe().starts_with("backend auto: "));
        assert_eq!(probe(Workload::Planning).workload, Workload::Planning);
    }

    #[test]
    fn a_training_step_is_timed_on_the_cpu() {
        let p = measure(Workload::Training, false);
        assert!(
            matches!(p.cpu, Timing::Measured(ms) if ms > 0.01 && ms < 60_000.0),
            "{p:?}"
        );
    }
}
