//! The workbench's WSIL view: a short WSIL session on a background thread,
//! reporting every iteration (ε, K, losses, the batch's weights and the
//! collected episode with its weight) to the panel.

use silrrt_learn::model::BackendKind;
use silrrt_learn::train::wsil::{self, WsilOptions, WsilTick};
use std::collections::VecDeque;
use std::path::PathBuf;
use std::sync::mpsc::{Receiver, TryRecvError, channel};

/// Episodes kept for the list.
pub const EPISODES_KEPT: usize = 100;

/// Bins of the weight histogram over `[0, 1]`.
pub const WEIGHT_BINS: usize = 10;

/// Where a session reads and writes, and how long it runs.
#[derive(Clone, Debug, PartialEq)]
pub struct WsilSessionConfig {
    /// The train set with demonstrations (from `silrrt generate` + `demos`).
    pub data: PathBuf,
    /// The pretrained model to start from.
    pub base: PathBuf,
    /// Where the tuned model and its checkpoint go.
    pub out: PathBuf,
    /// Iterations to run.
    pub iterations: usize,
    /// Seed.
    pub seed: u64,
    /// Paths per batch.
    pub batch: usize,
    /// Distinct workspaces per batch.
    pub clouds_per_batch: usize,
}

impl Default for WsilSessionConfig {
    fn default() -> Self {
        WsilSessionConfig {
            data: PathBuf::from("data/sets/2d-train"),
            base: silrrt_learn::registry::default_model_dir(
                silrrt_core::generate::Env::TwoD,
                silrrt_learn::registry::ModelRole::Pretrained,
            ),
            out: PathBuf::from("out/wsil-workbench"),
            iterations: 50,
            seed: 0,
            batch: WsilOptions::default().batch,
            clouds_per_batch: WsilOptions::default().clouds_per_batch,
        }
    }
}

/// One collected episode in the list.
#[derive(Clone, Debug)]
pub struct EpisodeRow {
    /// The iteration that collected it.
    pub iteration: usize,
    /// The episode.
    pub episode: wsil::EpisodeTick,
}

enum Message {
    Tick(Box<WsilTick>),
    Done(Result<String, String>),
}

/// The view's state.
#[derive(Default)]
pub struct WsilView {
    /// The next session's settings.
    pub config: WsilSessionConfig,
    rx: Option<Receiver<Message>>,
    /// The latest iteration's report (episode taken out).
    pub latest: Option<WsilTick>,
    /// The most recent episodes, newest first.
    pub episodes: VecDeque<EpisodeRow>,
    /// How the last session ended.
    pub outcome: Option<Result<String, String>>,
}

impl WsilView {
    /// Whether a session is running.
    pub fn running(&self) -> bool {
        self.rx.is_some()
    }

    /// Starts a session with [`WsilView::config`]; resumes the checkpoint
    /// in its output folder when there is one with the same options.
    pub fn start(&mut self) {
        if self.running() {
            return;
        }
        let cfg = self.config.clone();
        let opts = WsilOptions {
            iterations: cfg.iterations.max(1),
            seed: cfg.seed,
            batch: cfg.batch.max(1),
            clouds_per_batch: cfg.clouds_per_batch.max(1),
            backend: BackendKind::Auto,
            checkpoint_every: 10,
            ..WsilOptions::default()
        };
        self.start_with(cfg, opts);
    }

    /// Continues the checkpoint in the output folder with the options it
    /// was started with; an error message when there is none.
    pub fn resume_checkpoint(&mut self) -> Result<(), String> {
        let opts = wsil::checkpoint_options(&self.config.out).ok_or_else(|| {
            format!(
                "{}: no WSIL checkpoint (checkpoint/state.json) there",
                self.config.out.display()
            )
        })?;
        let cfg = self.config.clone();
        self.start_with(cfg, opts);
        Ok(())
    }

    fn start_with(&mut self, cfg: WsilSessionConfig, opts: WsilOptions) {
        let (tx, rx) = channel();
        self.rx = Some(rx);
        self.latest = None;
        self.episodes.clear();
        self.outcome = None;
        std::thread::spawn(move || {
            let result = (|| -> Result<String, String> {
                let set = silrrt_core::generate::set::ProblemSet::open(&cfg.data)
                    .map_err(|e| e.to_string())?;
                let ticks = tx.clone();
                let mut watcher = wsil::EveryEpisode(move |t: WsilTick| {
                    let _ = ticks.send(Message::Tick(Box::new(t)));
                });
                let report = wsil::wsil(&set, &cfg.base, &cfg.out, &opts, &mut watcher)
                    .map_err(|e| e.to_string())?;
                Ok(format!(
                    "WSIL: {} iterations in {:.1} s{}; tuned model in {}",
                    report.iterations,
                    report.wall_time_s,
                    if report.resumed { " (resumed)" } else { "" },
                    cfg.out.display()
                ))
            })();
            let _ = tx.send(Message::Done(result));
        });
    }

    /// Takes the session's news; returns whether anything changed.
    pub fn poll(&mut self) -> bool {
        let Some(rx) = &self.rx else {
            return false;
        };
        let mut changed = false;
        loop {
            match rx.try_recv() {
                Ok(Message::Tick(mut t)) => {
                    if let Some(ep) = t.episode.take() {
                        self.episodes.push_front(EpisodeRow {
                            iteration: t.iteration,
                            episode: ep,
                        });
                        self.episodes.truncate(EPISODES_KEPT);
                    }
                    self.latest = Some(*t);
                    changed = true;
                }
                Ok(Message::Done(r)) => {
                    self.outcome = Some(r);
                    self.rx = None;
                    return true;
                }
                Err(TryRecvError::Empty) => return changed,
                Err(TryRecvError::Disconnected) => {
                    self.outcome = Some(Err("the WSIL thread stopped".into()));
                    self.rx = None;
                    return true;
                }
            }
        }
    }

    /// The latest batch's weights in [`WEIGHT_BINS`] bins over `[0, 1]`.
    pub fn weight_histogram(&self) -> [usize; WEIGHT_BINS] {
        histogram(self.latest.as_ref().map_or(&[], |t| &t.batch_weights))
    }
}

/// Counts of `w` in [`WEIGHT_BINS`] equal bins over `[0, 1]` (1 goes in the last).
pub fn histogram(w: &[f32]) -> [usize; WEIGHT_BINS] {
    let mut bins = [0; WEIGHT_BINS];
    for &x in w.iter().filter(|x| x.is_finite()) {
        let i = ((x.clamp(0.0, 1.0) * WEIGHT_BINS as f32) as usize).min(WEIGHT_BINS - 1);
        bins[i] += 1;
    }
    bins
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histogram_bins_weights() {
        let h = histogram(&[0.0, 0.05, 0.5, 0.99, 1.0, f32::NAN]);
        assert_eq!(h[0], 2);
        assert_eq!(h[5], 1);
        assert_eq!(h[9], 2);
        assert_eq!(h.iter().sum::<usize>(), 5);
    }

    #[test]
    fn a_session_on_a_missing_set_ends_with_its_error() {
        let mut v = WsilView::default();
        v.config.data = PathBuf::from("/nonexistent/set");
        v.start();
        assert!(v.running());
        for _ in 0..500 {
            v.poll();
            if !v.running() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        let err = v.outcome.clone().unwrap().unwrap_err();
        assert!(err.contains("/nonexistent/set"), "{err}");
    }

    #[test]
    fn resume_without_a_checkpoint_says_so() {
        let mut v = WsilView::default();
        v.config.out = PathBuf::from("/nonexistent/out");
        let err = v.resume_checkpoint().unwrap_err();
        assert!(err.contains("no WSIL checkpoint"), "{err}");
        assert!(!v.running());
    }
}
