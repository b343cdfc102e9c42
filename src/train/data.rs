//! Training data: the demonstrations and surface clouds a problem set holds,
//! and batches drawn from them (PROTOCOL §5).

use crate::config::Config;
use crate::demos::load_demos;
use crate::generate::set::SetError;
use crate::generate::{Env, ProblemSet, workspace_bounds};
use crate::model::Features;
use crate::model::learned_sampler::decoder_inputs;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;

/// One workspace's training material.
#[derive(Clone, Debug)]
struct WorkspaceData {
    /// Normalised surface points, flat.
    cloud: Vec<f32>,
    /// Demonstration paths with their costs.
    paths: Vec<(Vec<Config>, f64)>,
}

/// Demonstrations and clouds of a set, in memory.
#[derive(Clone, Debug)]
pub struct TrainingData {
    /// The environment.
    pub env: Env,
    /// The feature mapping.
    pub features: Features,
    /// Points per cloud.
    pub points: usize,
    workspaces: Vec<WorkspaceData>,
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
    /// Loads every workspace of `set` that has demonstrations.
    pub fn load(set: &ProblemSet) -> Result<TrainingData, SetError> {
        let env = set.manifest.env;
        let robot = env.robot();
        let features = Features::new(robot, workspace_bounds(robot.workspace_dims()));
        let mut workspaces = Vec::new();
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
            let paths: Vec<_> = demos
                .demos
                .into_iter()
                .filter(|d| d.path.len() >= 2)
                .map(|d| (d.path, d.cost))
                .collect();
            if !paths.is_empty() && !flat.is_empty() {
                workspaces.push(WorkspaceData { cloud: flat, paths });
            }
        }
        if workspaces.is_empty() {
            return Err(SetError::Format {
                path: set.dir.display().to_string(),
                message: "no workspace has demonstrations: run `silrrt demos --set` first".into(),
            });
        }
        Ok(TrainingData {
            env,
            features,
            points,
            workspaces,
        })
    }

    /// Workspaces with demonstrations.
    pub fn workspace_count(&self) -> usize {
        self.workspaces.len()
    }

    /// Demonstrations in all.
    pub fn path_count(&self) -> usize {
        self.workspaces.iter().map(|w| w.paths.len()).sum()
    }

    fn pick_clouds(&self, rng: &mut ChaCha8Rng, count: usize) -> (Vec<usize>, Vec<f32>) {
        let count = count.min(self.workspaces.len()).max(1);
        let mut chosen = Vec::with_capacity(count);
        while chosen.len() < count {
            let i = (rng.random::<f64>() * self.workspaces.len() as f64) as usize;
            let i = i.min(self.workspaces.len() - 1);
            if !chosen.contains(&i) {
                chosen.push(i);
            }
        }
        let mut clouds = Vec::new();
        for &i in &chosen {
            clouds.extend_from_slice(&self.workspaces[i].cloud);
        }
        (chosen, clouds)
    }

    fn pick_path(&self, rng: &mut ChaCha8Rng, ws: usize) -> (Vec<Config>, f64) {
        let paths = &self.workspaces[ws].paths;
        let j = ((rng.random::<f64>() * paths.len() as f64) as usize).min(paths.len() - 1);
        let (path, cost) = &paths[j];
        let mut path = path.clone();
        if rng.random::<f64>() < 0.5 {
            path.reverse();
        }
        (path, *cost)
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
        };
        for k in 0..batch {
            let c = k % chosen.len();
            let (path, _) = self.pick_path(rng, chosen[c]);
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
            let (path, cost) = self.pick_path(rng, chosen[c]);
            self.features.push_token(&path[0], &mut b.tokens);
            self.features
                .push_token(&path[path.len() - 1], &mut b.tokens);
            b.cost.push(cost as f32);
            b.cloud_index.push(c as i64);
        }
        b
    }
}
