//! What a planner keeps between plans while a network's weights are fixed:
//! the encoder's output by scene content, so that plans on the same
//! obstacles (the benchmark's scenarios of one workspace, `evaluate`'s
//! seeds, the workbench's re-plans) encode them once, and the network's
//! [`CpuDecoder`] and [`CpuEncoder`], copied out of burn once.
//!
//! The key is everything the encoding depends on: the network (a tag the
//! owner gives each of its networks), the robot (it fixes the
//! normalisation), the bounds and the obstacles. Entries are compared in
//! full, so two scenes never share latents by a hash collision. The owner
//! keeps the networks' weights fixed while the cache lives: the benchmark,
//! `evaluate` and the workbench hold one beside their loaded models, and
//! training and WSIL, whose weights change, plan without one.

use super::cloud_grid::CloudGrid;
use super::cpu_decoder::{CpuContext, CpuDecoder};
use super::cpu_encoder::CpuEncoder;
use super::sampler_net::SamplerNet;
use burn::tensor::Tensor;
use silrrt_core::geometry::{Bounds, Obstacle};
use silrrt_core::robot::Robot;
use silrrt_core::scene::Scene;
use std::collections::VecDeque;
use std::sync::{Arc, Mutex};

/// How many scenes a model's cache keeps by default: a benchmark set's
/// workspace at a time needs one, and the workbench a few.
pub const DEFAULT_INFERENCE_CACHE_SCENES: usize = 64;

/// What a plan needs from the encoder for one scene.
#[derive(Clone, Debug)]
pub struct SceneEncoding {
    /// `[1, L, width]`: the encoder's latents.
    pub latents: Tensor<3>,
    /// The normalised surface cloud (rows of the point dimension), which a
    /// local-points decoder searches.
    pub cloud: Vec<f32>,
    /// The cloud's grid, which finds a node's nearest points.
    pub grid: CloudGrid,
    /// The latents' keys and values for the CPU decoder, when one runs.
    pub cpu: Option<CpuContext>,
}

/// A network's CPU paths, shared by the plans that run it.
#[derive(Clone, Debug)]
pub struct CpuNetwork {
    /// The decoder, for every learned draw.
    pub decoder: Arc<CpuDecoder>,
    /// The encoder, once per scene.
    pub encoder: Arc<CpuEncoder>,
}

impl CpuNetwork {
    /// Both copied out of `net`.
    pub fn of(net: &SamplerNet) -> CpuNetwork {
        CpuNetwork {
            decoder: Arc::new(CpuDecoder::of(net)),
            encoder: Arc::new(CpuEncoder::of(net)),
        }
    }
}

/// What the encoding of a scene depends on.
#[derive(Clone, Debug, PartialEq)]
struct SceneKey {
    network: u8,
    robot: Robot,
    bounds: Bounds,
    obstacles: Vec<Obstacle>,
}

impl SceneKey {
    fn of(network: u8, scene: &Scene) -> SceneKey {
        SceneKey {
            network,
            robot: scene.robot,
            bounds: scene.bounds,
            obstacles: scene.obstacles.clone(),
        }
    }
}

/// A bounded cache of scene encodings, least recently used out first; safe
/// to share between the threads that plan in parallel.
#[derive(Debug)]
pub struct InferenceCache {
    capacity: usize,
    entries: Mutex<VecDeque<(SceneKey, Option<Arc<SceneEncoding>>)>>,
    cpu: Mutex<Vec<(u8, CpuNetwork)>>,
}

impl Default for InferenceCache {
    fn default() -> Self {
        InferenceCache::new(DEFAULT_INFERENCE_CACHE_SCENES)
    }
}

impl InferenceCache {
    /// An empty cache of at most `capacity` scenes (0 keeps none).
    pub fn new(capacity: usize) -> InferenceCache {
        InferenceCache {
            capacity,
            entries: Mutex::new(VecDeque::new()),
            cpu: Mutex::new(Vec::new()),
        }
    }

    /// The CPU decoder and encoder of the owner's network `network`
    /// (`net`), copied out on first use.
    pub fn cpu_network(&self, network: u8, net: &SamplerNet) -> CpuNetwork {
        let mut d = self.cpu.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, cpu)) = d.iter().find(|(n, _)| *n == network) {
            return cpu.clone();
        }
        let cpu = CpuNetwork::of(net);
        d.push((network, cpu.clone()));
        cpu
    }

    /// The scene's encoding by the owner's network `network` (`None` for a
    /// scene with nothing to encode), and whether it came from the cache;
    /// `encode` runs only on a miss. Two threads that miss on the same
    /// scene at once both encode it (the same result); one entry is kept.
    pub fn get_or_encode(
        &self,
        network: u8,
        scene: &Scene,
        encode: impl FnOnce() -> Option<SceneEncoding>,
    ) -> (Option<Arc<SceneEncoding>>, bool) {
        let key = SceneKey::of(network, scene);
        if let Some(hit) = self.take(&key) {
            return (hit, true);
        }
        let fresh = encode().map(Arc::new);
        self.put(key, fresh.clone());
        (fresh, false)
    }

    /// Scenes held now.
    pub fn len(&self) -> usize {
        self.lock().len()
    }

    /// Whether it holds none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, VecDeque<(SceneKey, Option<Arc<SceneEncoding>>)>> {
        // A panic elsewhere cannot leave the queue half-written: every
        // change is one push or remove.
        self.entries.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Finds an entry and moves it to the front.
    fn take(&self, key: &SceneKey) -> Option<Option<Arc<SceneEncoding>>> {
        let mut q = self.lock();
        let at = q.iter().position(|(k, _)| k == key)?;
        let entry = q.remove(at)?;
        let hit = entry.1.clone();
        q.push_front(entry);
        Some(hit)
    }

    fn put(&self, key: SceneKey, value: Option<Arc<SceneEncoding>>) {
        if self.capacity == 0 {
            return;
        }
        let mut q = self.lock();
        if q.iter().any(|(k, _)| *k == key) {
            return;
        }
        q.push_front((key, value));
        q.truncate(self.capacity);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use burn::tensor::Device;

    fn scene(obstacle_x: f64) -> Scene {
        Scene::from_json(
            "s.json",
            &format!(
                r#"{{"version": 1, "name": "s", "robot": {{"kind": "point2d"}},
                "bounds": {{"min": [0, 0], "max": [10, 10]}},
                "obstacles": [{{"box": {{"center": [{obstacle_x}, 5], "half_extents": [1, 1]}}}}],
                "start": [1, 1], "goal": [9, 9]}}"#
            ),
        )
        .unwrap()
    }

    fn encoding(v: f32) -> Option<SceneEncoding> {
        Some(SceneEncoding {
            latents: Tensor::full([1, 2, 2], v, &Device::flex()),
            cloud: vec![v],
            grid: CloudGrid::default(),
            cpu: None,
        })
    }

    #[test]
    fn the_same_obstacles_hit_and_others_miss() {
        let cache = InferenceCache::new(2);
        let (a, b, c) = (scene(5.0), scene(6.0), scene(7.0));
        assert!(!cache.get_or_encode(0, &a, || encoding(1.0)).1);
        // Another start or goal on the same obstacles is a hit.
        let mut moved = a.clone();
        moved.start[0] = 2.0;
        let (hit, was) = cache.get_or_encode(0, &moved, || panic!("must not encode"));
        assert!(was && hit.is_some_and(|h| h.cloud == vec![1.0]));
        assert!(!cache.get_or_encode(0, &b, || encoding(2.0)).1);
        // A third scene pushes out the least recently used, `a`.
        assert!(!cache.get_or_encode(0, &c, || encoding(3.0)).1);
        assert_eq!(cache.len(), 2);
        assert!(cache.get_or_encode(0, &b, || encoding(9.0)).1);
        let (again, was) = cache.get_or_encode(0, &a, || encoding(4.0));
        assert!(!was && again.is_some_and(|h| h.cloud == vec![4.0]));
        // Another network's encoding of the same scene is its own.
        assert!(!cache.get_or_encode(1, &a, || encoding(5.0)).1);
    }

    #[test]
    fn a_cache_of_no_scenes_always_encodes() {
        let cache = InferenceCache::new(0);
        let a = scene(5.0);
        assert!(!cache.get_or_encode(0, &a, || encoding(1.0)).1);
        assert!(!cache.get_or_encode(0, &a, || encoding(1.0)).1);
        assert!(cache.is_empty());
    }
}
