//! `silrrt evaluate`: a model's test-set numbers against RRT* and BiRRT*
//! under docs/protocol.md §3, printed as a table and written into its provenance.

use super::plan::BackendArgs;
use anyhow::{Context, Result, bail};
use silrrt::eval::{PlanOverrides, markdown_table, run_plans, summarize};
use silrrt::generate::ProblemSet;
use silrrt::named::Named;
use silrrt::planner::draws::DrawChoice;
use silrrt::registry::{Learned, ModelRole, PlannerKind, default_model_dir, load_sampler};
use std::path::PathBuf;

/// Arguments of `silrrt evaluate`.
#[derive(clap::Args, Debug)]
pub struct EvaluateArgs {
    /// A test set folder (`silrrt generate --set test`).
    #[arg(long)]
    set: PathBuf,
    /// The sampler model folder (default: the shipped one for the set's
    /// robot, assets/models/<env>).
    #[arg(long)]
    model: Option<PathBuf>,
    #[command(flatten)]
    backend: BackendArgs,
    #[command(flatten)]
    draws: DrawChoice,
    /// Seeds per problem (docs/protocol.md §3: 3, seeds 0, 1, 2).
    #[arg(long, default_value_t = 3)]
    trials: u64,
    /// Only the first N workspaces (a quick look).
    #[arg(long)]
    workspaces: Option<usize>,
    /// Write the numbers into the model's provenance.json.
    #[arg(long)]
    update_provenance: bool,
    /// Also write every plan's record (planner, workspace, scenario, seed,
    /// solved, samples, ...) as JSON to this file, e.g. to study failures.
    #[arg(long)]
    records: Option<PathBuf>,
    /// Steps a draw may extend SIL-RRT*'s and BiRRT*'s trees (default: each
    /// planner's own, 2 for SIL-RRT* and 1 for BiRRT*).
    #[arg(long)]
    extend_steps: Option<usize>,
    /// Sample cap of every planner, in place of docs/protocol.md §3's (to see how
    /// success grows with the budget). The numbers are then not the
    /// protocol's, so it cannot be combined with `--update-provenance`.
    #[arg(long)]
    max_samples: Option<usize>,
}

pub fn run(a: EvaluateArgs) -> Result<()> {
    let set = ProblemSet::open(&a.set)?;
    let robot = set.manifest.env.robot();
    super::common::check_at_least_one("--extend-steps", a.extend_steps)?;
    super::common::check_at_least_one("--max-samples", a.max_samples)?;
    if a.max_samples.is_some() && a.update_provenance {
        bail!(
            "--max-samples replaces docs/protocol.md §3's sample caps, so its numbers do not belong in the \
             provenance; drop --max-samples or --update-provenance"
        );
    }
    let draws = a.draws.options()?;
    super::common::log_backend(a.backend.backend, silrrt::model::probe::Workload::Planning);
    let device = a.backend.backend.device();
    let dir = a
        .model
        .clone()
        .unwrap_or_else(|| default_model_dir(set.manifest.env, ModelRole::Pretrained));
    let models = load_sampler(&dir, &device, &robot)?;
    let seeds: Vec<u64> = (0..a.trials).collect();
    // A set's scenarios share their workspace's obstacles: encode each once.
    let inference_cache = silrrt::model::inference_cache::InferenceCache::default();
    let planners = [
        PlannerKind::SilRrtStar.combination(),
        PlannerKind::RrtStar.combination(),
        PlannerKind::BirrtStar.combination(),
    ];
    let records = run_plans(
        &set,
        &planners,
        &seeds,
        Some(&Learned {
            pretrained: Some(&models),
            draws,
            inference_cache: Some(&inference_cache),
            ..Learned::none(&device)
        }),
        a.workspaces,
        PlanOverrides {
            extend_steps: a.extend_steps,
            max_samples: a.max_samples,
            anytime: false,
            time_limit: None,
            uniform_first: None,
        },
    )?;
    if let Some(p) = &a.records {
        silrrt::io::write_json_atomic(p, &records)
            .with_context(|| format!("writing {}", p.display()))?;
    }
    let rows = summarize(&records);
    let table = markdown_table(&rows);
    println!("{table}");
    print!(
        "{}",
        silrrt::eval::certified::certified_report(
            &records,
            &silrrt::certify::certified_problems(&set)
        )
    );
    for r in rows.iter().filter(|r| r.planner == "sil-rrt-star") {
        println!(
            "sil-rrt-star: encoder {:.3} ms per plan, decoder {:.3} ms per call; {:.1}% of learned draws re-sampled their tree's last mixture",
            r.encode_ms,
            r.decode_ms_per_call,
            100.0 * r.reused_share
        );
    }
    if a.update_provenance {
        let p = models.dir.join("provenance.json");
        let text =
            std::fs::read_to_string(&p).with_context(|| format!("reading {}", p.display()))?;
        let mut v: serde_json::Value =
            serde_json::from_str(&text).with_context(|| format!("parsing {}", p.display()))?;
        v["test"] = serde_json::json!({
            "set": a.set.display().to_string(),
            "set_kind": set.manifest.set,
            "trials": a.trials,
            "workspaces": a.workspaces,
            "draws": a.draws.preset.name(),
            "draw": a.draws.overrides,
            "uniform_mix": draws.uniform_mix,
            "max_widening": draws.max_widening,
            "extend_steps": a.extend_steps.unwrap_or(silrrt::planner::bidir::SIL_EXTEND_STEPS),
            "stall_growth": draws.stall_growth,
            "free_draw_tries": draws.free_draw_tries,
            "mixture_draws": draws.mixture_draws,
            "backend": a.backend.backend.resolve().name(),
            "summaries": rows,
            "table": table,
        });
        silrrt::io::write_json_atomic(&p, &v)?;
        eprintln!("updated {}", p.display());
    }
    Ok(())
}
