//! Training data: the demonstrations and surface clouds a problem set holds,
//! and batches drawn from them (docs/protocol.md §5).

use super::augment::Symmetry;
use super::buffer::{BufferedPath, PathBuffer, PathSource};
use crate::model::Features;
use crate::model::learned_sampler::decoder_inputs;
use crate::model::local::push_local_context;
use rand::RngExt;
use rand_chacha::ChaCha8Rng;
use silrrt_core::config::Config;
use silrrt_core::demos::load_demos;
use silrrt_core::generate::set::SetError;
use silrrt_core::generate::{Env, ProblemSet, workspace_bounds};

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
    /// Which of the loaded sets each cloud came from (0 for the first).
    set_of: Vec<usize>,
    /// The paths batches are drawn from.
    pub buffer: PathBuffer,
    /// When set, every path a sampler batch draws transitions from is first
    /// subdivided so that no two consecutive waypoints are farther apart than
    /// this (see [`subdivide_path`]); `None` trains on the waypoints as stored.
    pub waypoint_spacing: Option<f64>,
    /// When true, sampler and estimator batches show each cloud, and the
    /// paths drawn for it, under a random workspace [`Symmetry`].
    pub augment: bool,
    /// When set, each of a batch's clouds comes from loaded set `k` with
    /// probability proportional to `set_weights[k]` (among the sets that
    /// still have a workspace not yet in the batch), then from a workspace
    /// of that set drawn uniformly, and once no weighted set has one left,
    /// from the other workspaces uniformly; `None` draws every workspace
    /// equally likely, whatever its set. Why: beside a large set (`train-wide`'s
    /// 1000 rigid layouts) a small one (`train-hard`'s 66 with paths) would
    /// otherwise fill few of a batch's slots. Check weights with [`check_set_weights`].
    pub set_weights: Option<Vec<f64>>,
}

/// Why set weights cannot weigh the loaded train sets.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SetWeightsError {
    /// Not one weight per set.
    #[error(
        "{weights} set weights for {sets} train sets (one per set: --data, then each --also-data)"
    )]
    Count {
        /// Weights given.
        weights: usize,
        /// Sets loaded.
        sets: usize,
    },
    /// A weight that is negative, infinite or NaN.
    #[error("a set weight must be a finite number ≥ 0, got {0}")]
    Value(f64),
    /// Every weight is 0.
    #[error("the set weights are all 0")]
    AllZero,
}

/// Checks that `weights` can weigh `sets` loaded sets: one weight per set,
/// each finite and at least 0, and not all 0.
pub fn check_set_weights(weights: &[f64], sets: usize) -> Result<(), SetWeightsError> {
    if weights.len() != sets {
        return Err(SetWeightsError::Count {
            weights: weights.len(),
            sets,
        });
    }
    if let Some(w) = weights.iter().find(|w| !(w.is_finite() && **w >= 0.0)) {
        return Err(SetWeightsError::Value(*w));
    }
    if weights.iter().all(|w| *w == 0.0) {
        return Err(SetWeightsError::AllZero);
    }
    Ok(())
}

/// `path` with its long edges split evenly, so that consecutive waypoints
/// are at most `spacing` apart in the robot's metric. The path itself (its
/// shape and cost) is unchanged: only waypoints on its edges are added.
///
/// Why: an RRT\* path's edges come from rewiring and can be many steps long
/// (the 3D demonstrations' median edge is 5.1, a refined 200-sample plan's
/// can span the workspace), while the planner extends by one step per
/// sample. A sampler trained to predict a waypoint at an unknown distance
/// along the path has to be wide along it; one trained on step-spaced
/// waypoints predicts where the next step should go.
pub fn subdivide_path(
    robot: &silrrt_core::robot::Robot,
    path: &[Config],
    spacing: f64,
) -> Vec<Config> {
    let Some(first) = path.first() else {
        return Vec::new();
    };
    let mut out = vec![*first];
    for w in path.windows(2) {
        let d = robot.distance(&w[0], &w[1]);
        let pieces = if spacing > 0.0 && d.is_finite() {
            (d / spacing).ceil().clamp(1.0, 10_000.0) as usize
        } else {
            1
        };
        for k in 1..pieces {
            out.push(robot.interpolate(&w[0], &w[1], k as f64 / pieces as f64));
        }
        out.push(w[1]);
    }
    out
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
    /// `[B, k, point_dim + 1]`: the `k` surface points nearest each query's
    /// newest node (see [`crate::model::local`]); empty when `k = 0`.
    pub local: Vec<f32>,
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
            // A workspace whose demonstrations all failed (a maze, say) keeps
            // its cloud: batches draw only from workspaces with paths, and
            // DAgger can still plan there and add labels to it.
            if !flat.is_empty() {
                paths.extend(ws_paths);
                clouds.push(flat);
                set_index.push(i);
            }
        }
        if paths.is_empty() {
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
            set_of: vec![0; clouds.len()],
            clouds,
            set_index,
            buffer,
            waypoint_spacing: None,
            augment: false,
            set_weights: None,
        })
    }

    /// Loads the demonstrations of several sets of one environment into one
    /// buffer (for example `train` and `train-hard`); their workspaces are
    /// numbered one set after the other. One set loads as [`load`](Self::load).
    pub fn load_many(sets: &[ProblemSet]) -> Result<TrainingData, SetError> {
        let (first, rest) = sets.split_first().ok_or_else(|| SetError::Format {
            path: String::new(),
            message: "no training set given".into(),
        })?;
        let mut data = Self::load(first)?;
        if rest.is_empty() {
            return Ok(data);
        }
        let mut paths: Vec<BufferedPath> = data.buffer.iter().cloned().collect();
        for (k, set) in rest.iter().enumerate() {
            if set.manifest.env != data.env {
                return Err(SetError::Format {
                    path: set.dir.display().to_string(),
                    message: format!(
                        "the set is for `{}`, the first set for `{}`",
                        set.manifest.env.name(),
                        data.env.name()
                    ),
                });
            }
            let more = Self::load(set)?;
            let offset = data.clouds.len();
            paths.extend(more.buffer.iter().cloned().map(|mut p| {
                p.workspace += offset;
                p
            }));
            data.set_of
                .extend(std::iter::repeat_n(k + 1, more.clouds.len()));
            data.clouds.extend(more.clouds);
            data.set_index.extend(more.set_index);
        }
        data.buffer = PathBuffer::new(paths.len(), data.clouds.len());
        for p in paths {
            data.buffer.push(p);
        }
        Ok(data)
    }

    /// The cloud of workspace `ws` of the `set`-th loaded set, if it was
    /// loaded (its demonstrations were run, whether or not any succeeded).
    pub fn cloud_index(&self, set: usize, ws: usize) -> Option<usize> {
        (0..self.clouds.len()).find(|&c| self.set_of[c] == set && self.set_index[c] == ws)
    }

    /// Adds `paths` to the buffer, growing it so that nothing is pushed out.
    pub fn add_paths(&mut self, paths: impl IntoIterator<Item = BufferedPath>) {
        let mut all: Vec<BufferedPath> = self.buffer.iter().cloned().collect();
        all.extend(paths);
        self.buffer = PathBuffer::new(all.len(), self.clouds.len());
        for p in all {
            self.buffer.push(p);
        }
    }

    /// Train sets loaded (one for [`load`](Self::load)).
    pub fn set_count(&self) -> usize {
        self.set_of.iter().max().map_or(1, |k| k + 1)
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

    /// `count` distinct workspaces that hold paths, their clouds side by
    /// side, and the symmetry each is shown under (the identity unless
    /// [`augment`](Self::augment) is set; only then are symmetries drawn, so
    /// that an unaugmented run draws the same batches as before).
    fn pick_clouds(
        &self,
        rng: &mut ChaCha8Rng,
        count: usize,
    ) -> (Vec<usize>, Vec<f32>, Vec<Symmetry>) {
        let chosen = self.choose_workspaces(rng, count);
        let bounds = self.features.bounds();
        let pd = Features::point_dim(&self.env.robot());
        let mut clouds = Vec::new();
        let mut symmetries = Vec::with_capacity(chosen.len());
        for &i in &chosen {
            let s = if self.augment {
                Symmetry::random(&bounds, rng)
            } else {
                Symmetry::IDENTITY
            };
            let at = clouds.len();
            clouds.extend_from_slice(&self.clouds[i]);
            if s != Symmetry::IDENTITY {
                for p in clouds[at..].chunks_mut(pd) {
                    s.map_normalized_point(p);
                }
            }
            symmetries.push(s);
        }
        (chosen, clouds, symmetries)
    }

    /// `count` distinct workspaces that hold paths, drawn uniformly, or by
    /// [`set_weights`](Self::set_weights) when they are set (and uniformly
    /// from the rest once no weighted set has a workspace left).
    fn choose_workspaces(&self, rng: &mut ChaCha8Rng, count: usize) -> Vec<usize> {
        let active = self.buffer.active_workspaces();
        let count = count.min(active.len()).max(1);
        // Weighted sets first; what they cannot fill, uniformly.
        let mut chosen = match &self.set_weights {
            Some(weights) => self.choose_by_set(rng, &active, count, weights),
            None => Vec::with_capacity(count),
        };
        while chosen.len() < count {
            let i = (rng.random::<f64>() * active.len() as f64) as usize;
            let i = active[i.min(active.len() - 1)];
            if !chosen.contains(&i) {
                chosen.push(i);
            }
        }
        chosen
    }

    /// Up to `count` distinct workspaces of `active`: for each, a set drawn
    /// by `weights` among those with a workspace left, then one of its
    /// workspaces uniformly. Fewer when the weighted sets run out.
    fn choose_by_set(
        &self,
        rng: &mut ChaCha8Rng,
        active: &[usize],
        count: usize,
        weights: &[f64],
    ) -> Vec<usize> {
        let mut left: Vec<Vec<usize>> = vec![Vec::new(); weights.len()];
        for &ws in active {
            if let Some(of_set) = left.get_mut(self.set_of[ws]) {
                of_set.push(ws);
            }
        }
        let mut chosen = Vec::with_capacity(count);
        while chosen.len() < count {
            let open = |k: &usize| !left[*k].is_empty() && weights[*k] > 0.0;
            let total: f64 = (0..weights.len()).filter(open).map(|k| weights[k]).sum();
            if total <= 0.0 {
                break;
            }
            let mut r = rng.random::<f64>() * total;
            let mut set = None;
            for k in (0..weights.len()).filter(open) {
                set = Some(k);
                if r < weights[k] {
                    break;
                }
                r -= weights[k];
            }
            let Some(k) = set else { break };
            let j = ((rng.random::<f64>() * left[k].len() as f64) as usize).min(left[k].len() - 1);
            chosen.push(left[k].swap_remove(j));
        }
        chosen
    }

    /// A random path of workspace `ws`, reversed with probability 0.5; with
    /// `subdivide`, first cut at [`waypoint_spacing`](Self::waypoint_spacing)
    /// (only sampler batches, which draw transitions from it, need that).
    fn pick_path(
        &self,
        rng: &mut ChaCha8Rng,
        ws: usize,
        subdivide: bool,
    ) -> (Vec<Config>, f64, PathSource) {
        let n = self.buffer.count_in(ws);
        let j = ((rng.random::<f64>() * n as f64) as usize).min(n.saturating_sub(1));
        let (mut path, cost, source) = self
            .buffer
            .get(ws, j)
            .map(|e| (e.path.clone(), e.cost, e.source))
            .unwrap_or_default();
        if let (true, Some(spacing)) = (subdivide, self.waypoint_spacing) {
            path = subdivide_path(&self.env.robot(), &path, spacing);
        }
        if rng.random::<f64>() < 0.5 {
            path.reverse();
        }
        (path, cost, source)
    }

    /// A sampler batch of `batch` queries over `clouds` workspaces, with
    /// `local_points` nearest surface points per query.
    pub fn sampler_batch(
        &self,
        rng: &mut ChaCha8Rng,
        batch: usize,
        clouds: usize,
        context_nodes: usize,
        local_points: usize,
    ) -> SamplerBatch {
        let (chosen, cloud_data, symmetries) = self.pick_clouds(rng, clouds);
        let mut cloud_at = Vec::with_capacity(chosen.len() + 1);
        cloud_at.push(0);
        for &i in &chosen {
            cloud_at.push(cloud_at[cloud_at.len() - 1] + self.clouds[i].len());
        }
        let robot = self.env.robot();
        let bounds = self.features.bounds();
        let td = Features::token_dim(&robot);
        let mut b = SamplerBatch {
            clouds: cloud_data,
            cloud_count: chosen.len(),
            cloud_index: Vec::with_capacity(batch),
            tokens: Vec::with_capacity(batch * (context_nodes + 1) * td),
            readout: Vec::with_capacity(batch * (context_nodes + 1)),
            target: Vec::with_capacity(batch * robot.dims()),
            local: Vec::new(),
            ends: Vec::with_capacity(batch * 2 * td),
            cost: Vec::with_capacity(batch),
            source: Vec::with_capacity(batch),
        };
        for k in 0..batch {
            let c = k % chosen.len();
            let (mut path, cost, source) = self.pick_path(rng, chosen[c], true);
            symmetries[c].map_path(&robot, &bounds, &mut path);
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
            push_local_context(
                &self.features,
                &b.clouds[cloud_at[c]..cloud_at[c + 1]],
                None,
                &path[t - 1],
                local_points,
                &mut b.local,
            );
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
            let (path, ..) = self.pick_path(rng, chosen[c], false);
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
        let (chosen, cloud_data, symmetries) = self.pick_clouds(rng, clouds);
        let (robot, bounds) = (self.env.robot(), self.features.bounds());
        let mut b = EstimatorBatch {
            clouds: cloud_data,
            cloud_count: chosen.len(),
            cloud_index: Vec::with_capacity(batch),
            tokens: Vec::new(),
            cost: Vec::with_capacity(batch),
        };
        for k in 0..batch {
            let c = k % chosen.len();
            let (path, cost, _) = self.pick_path(rng, chosen[c], false);
            let mut ends = [path[0], path[path.len() - 1]];
            symmetries[c].map_path(&robot, &bounds, &mut ends);
            for q in &ends {
                self.features.push_token(q, &mut b.tokens);
            }
            b.cost.push(cost as f32);
            b.cloud_index.push(c as i64);
        }
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use silrrt_core::generate::SetKind;
    use silrrt_core::planner::path_cost;

    fn c(v: &[f64]) -> Config {
        Config::from_slice(v).unwrap()
    }

    #[test]
    fn subdividing_keeps_the_path_and_bounds_its_edges() {
        let robot = Env::Rigid.robot();
        // A long edge across the heading's wrap-around, a short one, a long one.
        let path = vec![
            c(&[1.0, 1.0, 3.0]),
            c(&[9.0, 1.0, -3.0]),
            c(&[9.5, 1.2, -3.0]),
            c(&[9.5, 20.0, 0.5]),
        ];
        let fine = subdivide_path(&robot, &path, 2.0);
        assert!((path_cost(&robot, &fine) - path_cost(&robot, &path)).abs() < 1e-9);
        for w in fine.windows(2) {
            assert!(robot.distance(&w[0], &w[1]) <= 2.0 + 1e-9);
        }
        // Every original waypoint is still there, in order.
        let mut at = 0;
        for q in &path {
            at += fine[at..]
                .iter()
                .position(|f| f == q)
                .expect("waypoint kept");
        }
        // 8.01 → 5 pieces, 0.54 → 1, 19.0 → 10: 16 edges in all.
        assert_eq!(fine.len(), 17);
        // The heading goes the short way round: no waypoint near 0.
        assert!(fine[1..5].iter().all(|q| q[2].abs() > 2.8));
    }

    /// One workspace, an empty-looking cloud and one long 2D path.
    fn one_path_data(spacing: Option<f64>) -> TrainingData {
        let env = Env::TwoD;
        let robot = env.robot();
        let features = Features::new(robot, workspace_bounds(2));
        let mut buffer = PathBuffer::new(4, 1);
        let path = vec![c(&[1.0, 1.0]), c(&[11.0, 1.0]), c(&[11.0, 30.0])];
        let cost = silrrt_core::planner::path_cost(&robot, &path);
        buffer.push(BufferedPath {
            workspace: 0,
            path,
            cost,
            source: PathSource::Demo,
        });
        TrainingData {
            env,
            features,
            points: 4,
            clouds: vec![vec![0.0; 4 * Features::point_dim(&robot)]],
            set_index: vec![0],
            set_of: vec![0],
            buffer,
            waypoint_spacing: spacing,
            augment: false,
            set_weights: None,
        }
    }

    #[test]
    fn batches_draw_step_spaced_targets_when_asked() {
        let longest = |spacing| {
            let data = one_path_data(spacing);
            let mut rng = ChaCha8Rng::seed_from_u64(3);
            let b = data.sampler_batch(&mut rng, 64, 1, 5, 0);
            let scale = data.features.offset_scale(0);
            let longest = b
                .target
                .chunks(2)
                .map(|o| (o[0] as f64 * scale).hypot(o[1] as f64 * scale))
                .fold(0.0, f64::max);
            // The path's cost is the same whichever way it is cut.
            assert!(b.cost.iter().all(|&c| (c - 39.0).abs() < 1e-4));
            longest
        };
        assert!(longest(Some(2.0)) <= 2.0 + 1e-4);
        assert!(longest(None) > 20.0);
    }

    #[test]
    fn augmented_batches_map_the_cloud_and_the_paths_together() {
        let mut data = one_path_data(None);
        // One cloud point at normalised (0.5, -0.25).
        data.clouds = vec![vec![0.5, -0.25]];
        data.points = 1;
        let mut plain_rng = ChaCha8Rng::seed_from_u64(5);
        let plain = data.sampler_batch(&mut plain_rng, 8, 1, 5, 0);
        assert_eq!(plain.clouds, vec![0.5, -0.25]);
        data.augment = true;
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        let mut seen = std::collections::HashSet::new();
        for _ in 0..64 {
            let b = data.sampler_batch(&mut rng, 8, 1, 5, 0);
            let p = (b.clouds[0], b.clouds[1]);
            // The image of the point is one of its 8 symmetric copies.
            assert!(
                (p.0.abs() == 0.5 && p.1.abs() == 0.25) || (p.0.abs() == 0.25 && p.1.abs() == 0.5)
            );
            seen.insert((p.0.to_bits(), p.1.to_bits()));
            // The path's first edge runs along x in the data; under a
            // swap it runs along y, and the cloud is swapped with it.
            let swapped = p.0.abs() == 0.25;
            for (q, o) in b.target.chunks(2).enumerate() {
                let along_x = o[0].abs() > o[1].abs();
                let first_edge = b.readout[q * 6 + 1] == 1.0
                    && b.tokens[q * 12 + 2..q * 12 + 4]
                        .iter()
                        .all(|v| v.abs() > 0.9);
                if first_edge {
                    assert_eq!(along_x, !swapped);
                }
            }
            assert!(b.cost.iter().all(|&c| (c - 39.0).abs() < 1e-4));
        }
        assert_eq!(seen.len(), 8);
    }

    #[test]
    fn local_points_are_the_nearest_to_each_querys_newest_node() {
        let mut data = one_path_data(None);
        // Two cloud points: one at the path's start (1, 1), one far away.
        let bounds = data.features.bounds();
        let norm = |v: f64, i: usize| ((v - bounds.min[i]) / bounds.extent(i) * 2.0 - 1.0) as f32;
        data.clouds = vec![vec![norm(1.0, 0), norm(1.0, 1), 0.99, -0.99]];
        data.points = 2;
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let b = data.sampler_batch(&mut rng, 16, 1, 5, 1);
        assert_eq!(b.local.len(), 16 * 3);
        assert!(data.sampler_batch(&mut rng, 4, 1, 5, 0).local.is_empty());
        let paths = [c(&[1.0, 1.0]), c(&[11.0, 1.0]), c(&[11.0, 30.0])];
        for q in 0..16 {
            // The newest node is the token at the readout.
            let at = (0..6).position(|i| b.readout[q * 6 + i] == 1.0).unwrap();
            let tok = &b.tokens[q * 12 + at * 2..q * 12 + at * 2 + 2];
            let node = paths
                .iter()
                .find(|p| {
                    (norm(p[0], 0) - tok[0]).abs() < 1e-6 && (norm(p[1], 1) - tok[1]).abs() < 1e-6
                })
                .expect("the newest node is a waypoint");
            // From every waypoint the point at (1, 1) is nearer than the
            // one in the far corner (0.99, −0.99).
            let row = &b.local[q * 3..q * 3 + 3];
            let z = crate::model::local::LOCAL_ZOOM;
            assert!((row[0] - (norm(1.0, 0) - norm(node[0], 0)) * z).abs() < 1e-5);
            assert!((row[1] - (norm(1.0, 1) - norm(node[1], 1)) * z).abs() < 1e-5);
        }
    }

    #[test]
    fn several_sets_load_into_one_buffer() {
        let dir = tempfile::tempdir().unwrap();
        let mut sets = Vec::new();
        for (name, kind) in [("a", SetKind::Train), ("b", SetKind::TrainHard)] {
            sets.push(test_sets::with_demos(&dir.path().join(name), kind, 2, 2));
        }
        let one = TrainingData::load(&sets[0]).unwrap();
        let both = TrainingData::load_many(&sets).unwrap();
        let second = TrainingData::load(&sets[1]).unwrap();
        assert_eq!(
            both.workspace_count(),
            one.workspace_count() + second.workspace_count()
        );
        assert_eq!(both.path_count(), one.path_count() + second.path_count());
        // The second set's paths point at its own clouds, after the first's.
        let offset = one.workspace_count();
        for ws in 0..second.workspace_count() {
            assert_eq!(
                both.buffer.count_in(offset + ws),
                second.buffer.count_in(ws)
            );
            assert_eq!(both.cloud(offset + ws), second.cloud(ws));
        }
    }

    #[test]
    fn set_weights_give_each_set_its_share_of_the_batch_clouds() {
        let dir = tempfile::tempdir().unwrap();
        let small = test_sets::with_demos(&dir.path().join("a"), SetKind::Train, 1, 2);
        let large = test_sets::with_demos(&dir.path().join("b"), SetKind::TrainHard, 4, 2);
        let mut data = TrainingData::load_many(&[small, large]).unwrap();
        let from_small = |data: &TrainingData, seed: u64| {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let mut n = 0;
            for _ in 0..2000 {
                let (chosen, _, _) = data.pick_clouds(&mut rng, 1);
                n += chosen.iter().filter(|&&c| data.set_of[c] == 0).count();
            }
            n as f64 / 2000.0
        };
        // Uniform over the workspaces with paths: the small set's one in
        // as many as there are (its one, and up to 4 of the large set's).
        let active = data.buffer.active_workspaces();
        let small_active = active.iter().filter(|&&c| data.set_of[c] == 0).count();
        assert!(small_active == 1 && active.len() >= 3, "{active:?}");
        let uniform = 1.0 / active.len() as f64;
        assert!((from_small(&data, 1) - uniform).abs() < 0.04);
        data.set_weights = Some(vec![1.0, 1.0]);
        assert!((from_small(&data, 2) - 0.5).abs() < 0.04);
        data.set_weights = Some(vec![0.0, 1.0]);
        assert_eq!(from_small(&data, 3), 0.0);
        // Asked for more clouds than a set has, the batch fills from the
        // others, each workspace once.
        data.set_weights = Some(vec![1.0, 0.0]);
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let (mut chosen, _, _) = data.pick_clouds(&mut rng, 3);
        assert_eq!(chosen.len(), 3);
        chosen.sort();
        chosen.dedup();
        assert_eq!(chosen.len(), 3);
    }

    #[test]
    fn set_weights_are_checked() {
        assert!(check_set_weights(&[1.0, 2.0], 2).is_ok());
        assert!(
            check_set_weights(&[1.0], 2)
                .unwrap_err()
                .to_string()
                .contains("1 set weights")
        );
        assert!(check_set_weights(&[1.0, f64::NAN], 2).is_err());
        assert!(check_set_weights(&[1.0, -1.0], 2).is_err());
        assert!(check_set_weights(&[0.0, 0.0], 2).is_err());
    }

    #[test]
    fn a_workspace_without_demonstrations_keeps_its_cloud_but_never_joins_a_batch() {
        let dir = tempfile::tempdir().unwrap();
        let set = test_sets::with_demos(&dir.path().join("set"), SetKind::Train, 3, 2);
        test_sets::clear_demos(&set, 1);

        let data = TrainingData::load(&set).unwrap();
        assert_eq!(data.workspace_count(), 3);
        let empty = data.cloud_index(0, 1).expect("the cloud is kept");
        assert_eq!(data.buffer.count_in(empty), 0);
        assert!(!data.cloud(empty).is_empty());
        let mut rng = ChaCha8Rng::seed_from_u64(5);
        for _ in 0..50 {
            let (chosen, _, _) = data.pick_clouds(&mut rng, 3);
            assert!(!chosen.is_empty() && !chosen.contains(&empty));
        }
    }

    #[test]
    fn short_paths_and_bad_spacings_come_back_unchanged() {
        let robot = Env::TwoD.robot();
        let path = vec![c(&[0.0, 0.0]), c(&[1.0, 1.0])];
        assert_eq!(subdivide_path(&robot, &path, 2.0), path);
        assert_eq!(subdivide_path(&robot, &path, 0.0), path);
        assert_eq!(subdivide_path(&robot, &path, f64::NAN), path);
        assert!(subdivide_path(&robot, &[], 2.0).is_empty());
    }
}

/// Tiny problem sets with demonstrations, for the tests of the training
/// data and of DAgger.
#[cfg(test)]
pub(crate) mod test_sets {
    use silrrt_core::demos::{DemoOptions, run_demos};
    use silrrt_core::generate::set::generate_set;
    use silrrt_core::generate::{Env, ProblemSet, SetKind, SetSpec, Shard};
    use std::path::Path;

    /// A 2D set of `kind` in `dir`, with 300-sample demonstrations.
    pub(crate) fn with_demos(
        dir: &Path,
        kind: SetKind,
        workspaces: usize,
        scenarios: usize,
    ) -> ProblemSet {
        let spec = SetSpec {
            workspaces,
            scenarios,
            ..kind.spec()
        };
        generate_set(dir, Env::TwoD, kind, spec, Shard::ALL).unwrap();
        let set = ProblemSet::open(dir).unwrap();
        let opts = DemoOptions {
            samples: 300,
            ..DemoOptions::default()
        };
        run_demos(&set, opts).unwrap();
        set
    }

    /// Empties workspace `ws`'s demonstrations, as if every one had failed
    /// (a maze's do).
    pub(crate) fn clear_demos(set: &ProblemSet, ws: usize) {
        let file = set.workspace_dir(ws).join("demos.json");
        let mut demos: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&file).unwrap()).unwrap();
        demos["demos"] = serde_json::json!([]);
        std::fs::write(&file, demos.to_string()).unwrap();
    }
}
