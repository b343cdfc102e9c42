//! Training data: the demonstrations and surface clouds a problem set holds,
//! and batches drawn from them (PROTOCOL §5).

use super::buffer::{BufferedPath, PathBuffer, PathSource};
use crate::config::Config;
use crate::demos::load_demos;
use crate::generate::set::SetError;
use crate::generate::{Env, ProblemSet, workspace_bounds};
use crate::model::Features;
use crate::model::learned_sampler::decoder_inputs;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// Clouds and paths of a set, in memory: every workspace's normalised
/// surface cloud, and a [`PathBuffer`] of paths found in them.
#[derive(Clone, Debug)]
pub struct TrainingData {
    /// The environment.
    pub env: Env,
    /// The feature mapping.
    pub features: Features,
    /// Points per cloud.
    pub points: usize,
    /// Normalised surface points of each workspace, flat.
    clouds: Vec<Vec<f32>>,
    /// The set's workspace index of each cloud.
    set_index: Vec<usize>,
    /// The paths batches are drawn from.
    pub buffer: PathBuffer,
}

/// A sampler batch: `W` clouds and `B` queries that index into them.
#[derive(Clone, Debug)]
pub struct SamplerBatch {
    /// `[W, N, point_dim]`.
    pub clouds: Vec<f32>,
    /// Clouds in the batch.
    pub cloud_count: usize,
    /// `[B]`: which cloud each query uses.
    pub cloud_index: Vec<i64>,
    /// `[B, T, token_dim]`.
    pub tokens: Vec<f32>,
    /// `[B, T, 1]`.
    pub readout: Vec<f32>,
    /// `[B, out_dim]`: the scaled offset to the next waypoint.
    pub target: Vec<f32>,
    /// `[B, 2, token_dim]`: the start and goal of each query's whole path
    /// (as oriented for this query), for the WSIL weights.
    pub ends: Vec<f32>,
    /// `[B]`: the cost of each query's whole path.
    pub cost: Vec<f32>,
    /// `[B]`: the planner that found each query's path.
    pub source: Vec<PathSource>,
}

/// A batch of single transitions (current, goal) → next, for MPNet.
#[derive(Clone, Debug)]
pub struct TransitionBatch {
    /// The workspaces (cloud indices) in the batch.
    pub workspaces: Vec<usize>,
    /// `[B]`: which of them each query uses.
    pub cloud_index: Vec<i64>,
    /// `[B, token_dim]`: the current configuration.
    pub current: Vec<f32>,
    /// `[B, token_dim]`: the goal.
    pub goal: Vec<f32>,
    /// `[B, out_dim]`: the scaled offset to the next waypoint.
    pub target: Vec<f32>,
}

/// An estimator batch.
#[derive(Clone, Debug)]
pub struct EstimatorBatch {
    /// `[W, N, point_dim]`.
    pub clouds: Vec<f32>,
    /// Clouds in the batch.
    pub cloud_count: usize,
    /// `[B]`.
    pub cloud_index: Vec<i64>,
    /// `[B, 2, token_dim]`: start, goal.
    pub tokens: Vec<f32>,
    /// `[B]`: the demonstration's cost.
    pub cost: Vec<f32>,
}

impl TrainingData {
    /// Loads every workspace of `set` that has demonstrations, with a
    /// buffer just big enough to hold them all.
    pub fn load(set: &ProblemSet) -> Result<TrainingData, SetError> {
        Self::load_with_capacity(set, None)
    }

    /// Like [`load`](Self::load), with a buffer of `capacity` paths (the
    /// newest demonstrations are kept when they do not all fit).
    pub fn load_with_capacity(
        set: &ProblemSet,
        capacity: Option<usize>,
    ) -> Result<TrainingData, SetError> {
        let env = set.manifest.env;
        let robot = env.robot();
        let features = Features::new(robot, workspace_bounds(robot.workspace_dims()));
        let mut clouds = Vec::new();
        let mut set_index = Vec::new();
        let mut paths = Vec::new();
        let mut points = 0;
        for i in set.present_workspaces() {
            let Ok(demos) = load_demos(set, i) else {
                continue;
            };
            let cloud = set.points(i)?;
            points = cloud.surface_len();
            let mut flat = Vec::with_capacity(cloud.surface.len());
            for p in cloud.surface.chunks(cloud.dims) {
                features.push_point(p, &mut flat);
            }
            let ws_paths: Vec<_> = demos
                .demos
                .into_iter()
                .filter(|d| d.path.len() >= 2)
                .map(|d| BufferedPath {
                    workspace: clouds.len(),
                    path: d.path,
                    cost: d.cost,
                    source: PathSource::Demo,
                })
                .collect();
            if !ws_paths.is_empty() && !flat.is_empty() {
                paths.extend(ws_paths);
                clouds.push(flat);
                set_index.push(i);
            }
        }
        if clouds.is_empty() {
            return Err(SetError::Format {
                path: set.dir.display().to_string(),
                message: "no workspace has demonstrations: run `silrrt demos --set` first".into(),
            });
        }
        let mut buffer = PathBuffer::new(capacity.unwrap_or(paths.len()), clouds.len());
        for p in paths {
            buffer.push(p);
        }
        Ok(TrainingData {
            env,
            features,
            points,
            clouds,
            set_index,
            buffer,
        })
    }

    /// Workspaces with a cloud.
    pub fn workspace_count(&self) -> usize {
        self.clouds.len()
    }

    /// The normalised surface cloud of workspace `ws`, flat.
    pub fn cloud(&self, ws: usize) -> &[f32] {
        &self.clouds[ws]
    }

    /// The set's workspace index of cloud `ws`.
    pub fn set_workspace(&self, ws: usize) -> usize {
        self.set_index[ws]
    }

    /// Paths in the buffer.
    pub fn path_count(&self) -> usize {
        self.buffer.len()
    }

    /// `count` distinct workspaces that hold paths, and their clouds side by side.
    fn pick_clouds(&self, rng: &mut ChaCha8Rng, count: usize) -> (Vec<usize>, Vec<f32>) {
        let chosen = self.choose_workspaces(rng, count);
        let mut clouds = Vec::new();
        for &i in &chosen {
            clouds.extend_from_slice(&self.clouds[i]);
        }
        (chosen, clouds)
    }

    /// `count` distinct workspaces that hold paths, drawn uniformly.
    fn choose_workspaces(&self, rng: &mut ChaCha8Rng, count: usize) -> Vec<usize> {
        let active = self.buffer.active_workspaces();
        let count = count.min(active.len()).max(1);
        let mut chosen = Vec::with_capacity(count);
        while chosen.len() < count {
            let i = (rng.random::<f64>() * active.len() as f64) as usize;
            let i = active[i.min(active.len() - 1)];
            if !chosen.contains(&i) {
                chosen.push(i);
            }
        }
        chosen
    }

    fn pick_path(&self, rng: &mut ChaCha8Rng, ws: usize) -> (Vec<Config>, f64, PathSource) {
        let n = self.buffer.count_in(ws);
        let j = ((rng.random::<f64>() * n as f64) as usize).min(n.saturating_sub(1));
        let (mut path, cost, source) = self
            .buffer
            .get(ws, j)
            .map(|e| (e.path.clone(), e.cost, e.source))
            .unwrap_or_default();
        if rng.random::<f64>() < 0.5 {
            path.reverse();
        }
        (path, cost, source)
    }

    /// A sampler batch of `batch` queries over `clouds` workspaces.
    pub fn sampler_batch(
        &self,
        rng: &mut ChaCha8Rng,
        batch: usize,
        clouds: usize,
        context_nodes: usize,
    ) -> SamplerBatch {
        let (chosen, cloud_data) = self.pick_clouds(rng, clouds);
        let robot = self.env.robot();
        let td = Features::token_dim(&robot);
        let mut b = SamplerBatch {
            clouds: cloud_data,
            cloud_count: chosen.len(),
            cloud_index: Vec::with_capacity(batch),
            tokens: Vec::with_capacity(batch * (context_nodes + 1) * td),
            readout: Vec::with_capacity(batch * (context_nodes + 1)),
            target: Vec::with_capacity(batch * robot.dims()),
            ends: Vec::with_capacity(batch * 2 * td),
            cost: Vec::with_capacity(batch),
            source: Vec::with_capacity(batch),
        };
        for k in 0..batch {
            let c = k % chosen.len();
            let (path, cost, source) = self.pick_path(rng, chosen[c]);
            let t =
                1 + ((rng.random::<f64>() * (path.len() - 1) as f64) as usize).min(path.len() - 2);
            let from = t.saturating_sub(context_nodes);
            let goal = path[path.len() - 1];
            decoder_inputs(
                &self.features,
                &goal,
                &path[from..t],
                context_nodes,
                td,
                &mut b.tokens,
                &mut b.readout,
            );
            b.target
                .extend(self.features.offset(&path[t - 1], &path[t]));
            b.cloud_index.push(c as i64);
            self.features.push_token(&path[0], &mut b.ends);
            self.features.push_token(&goal, &mut b.ends);
            b.cost.push(cost as f32);
            b.source.push(source);
        }
        b
    }

    /// A batch of `batch` transitions over `clouds` workspaces.
    pub fn transition_batch(
        &self,
        rng: &mut ChaCha8Rng,
        batch: usize,
        clouds: usize,
    ) -> TransitionBatch {
        let chosen = self.choose_workspaces(rng, clouds);
        let robot = self.env.robot();
        let td = Features::token_dim(&robot);
        let mut b = TransitionBatch {
            workspaces: chosen.clone(),
            cloud_index: Vec::with_capacity(batch),
            current: Vec::with_capacity(batch * td),
            goal: Vec::with_capacity(batch * td),
            target: Vec::with_capacity(batch * robot.dims()),
        };
        for k in 0..batch {
            let c = k % chosen.len();
            let (path, ..) = self.pick_path(rng, chosen[c]);
            let t = ((rng.random::<f64>() * (path.len() - 1) as f64) as usize).min(path.len() - 2);
            self.features.push_token(&path[t], &mut b.current);
            self.features.push_token(&path[path.len() - 1], &mut b.goal);
            b.target
                .extend(self.features.offset(&path[t], &path[t + 1]));
            b.cloud_index.push(c as i64);
        }
        b
    }

    /// An estimator batch of `batch` (start, goal, cost) triples.
    pub fn estimator_batch(
        &self,
        rng: &mut ChaCha8Rng,
        batch: usize,
        clouds: usize,
    ) -> EstimatorBatch {
        let (chosen, cloud_data) = self.pick_clouds(rng, clouds);
        let mut b = EstimatorBatch {
            clouds: cloud_data,
            cloud_count: chosen.len(),
            cloud_index: Vec::with_capacity(batch),
            tokens: Vec::new(),
            cost: Vec::with_capacity(batch),
        };
        for k in 0..batch {
            let c = k % chosen.len();
            let (path, cost, _) = self.pick_path(rng, chosen[c]);
            self.features.push_token(&path[0], &mut b.tokens);
            self.features
                .push_token(&path[path.len() - 1], &mut b.tokens);
            b.cost.push(cost as f32);
            b.cloud_index.push(c as i64);
        }
        b
    }
}
