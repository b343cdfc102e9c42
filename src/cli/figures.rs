//! The charts the commands write: success against sample budget and against
//! wall-clock budget (`bench`), and loss curves (`train`, `wsil`). Each is a
//! [`Chart`] written as PNG or SVG.

use anyhow::{Context, Result};
use silrrt::eval::PlanRecord;
use silrrt::eval::budget::{success_curve, time_success};
use silrrt::eval::paper;
use silrrt::generate::{Env, SetKind};
use silrrt::registry::Combination;
use silrrt::render::Format;
use silrrt::render::chart::{self, Axis, Chart, Mark, Panel, Scale, Series};
use std::path::{Path, PathBuf};

/// Writes `chart` as `<dir>/<stem>.<format>`; returns the path.
pub fn write(chart: &Chart, dir: &Path, stem: &str, format: Format) -> Result<PathBuf> {
    let path = format.apply(&dir.join(stem));
    match format {
        Format::Png => {
            let img = chart::png(chart)?;
            silrrt::render::save_png(&img, &path)
        }
        Format::Svg => silrrt::render::format::save_svg(&chart::svg(chart)?, &path),
    }
    .with_context(|| format!("writing {}", path.display()))?;
    Ok(path)
}

/// One environment's panel of success against sample budget: each
/// planner's curve to its own protocol cap, and the paper's published rate
/// at that cap where there is one.
pub fn budget_panel(
    env: Env,
    set: SetKind,
    planners: &[Combination],
    records: &[PlanRecord],
) -> Panel {
    let robot = env.robot();
    let mut panel = Panel {
        title: env.label().into(),
        ..Panel::default()
    };
    for (i, p) in planners.iter().enumerate() {
        let cap = p.protocol_cap(&robot);
        let curve = success_curve(records, &p.name(), cap);
        panel.series.push(Series {
            name: p.label(),
            points: curve
                .iter()
                .enumerate()
                .map(|(b, &v)| (b as f64, v))
                .collect(),
            color: i,
            faint: false,
        });
        if let Some(rate) = paper::success(env, set, *p) {
            panel.marks.push(Mark {
                series: i,
                at: (cap as f64, rate),
            });
        }
    }
    panel
}

/// Budgets of the wall-clock curves: 40 per decade, spanning the runs'
/// times (at least 0.01–10 ms).
fn time_grid(records: &[PlanRecord]) -> Vec<f64> {
    let times = records.iter().map(|r| r.time_ms).filter(|t| *t > 0.0);
    let (lo, hi) = times.fold((0.01f64, 10.0f64), |(lo, hi), t| (lo.min(t), hi.max(t)));
    let (a, b) = (lo.log10().floor(), hi.log10().ceil());
    let steps = ((b - a) * 40.0).round() as usize;
    (0..=steps)
        .map(|i| 10f64.powf(a + (b - a) * i as f64 / steps as f64))
        .collect()
}

/// One environment's panel of success against wall-clock budget (the time
/// to the first solution, per planner).
pub fn time_panel(env: Env, planners: &[Combination], records: &[PlanRecord]) -> Panel {
    let grid = time_grid(records);
    let refs: Vec<&PlanRecord> = records.iter().collect();
    Panel {
        title: env.label().into(),
        series: planners
            .iter()
            .enumerate()
            .map(|(i, p)| Series {
                name: p.label(),
                points: grid
                    .iter()
                    .copied()
                    .zip(time_success(&refs, &p.name(), &grid))
                    .collect(),
                color: i,
                faint: false,
            })
            .collect(),
        marks: Vec::new(),
        y_scale: None,
    }
}

/// The sample-budget chart of a bench run.
pub fn budget_chart(panels: Vec<Panel>, set: SetKind) -> Chart {
    let marks_label = paper::table(set)
        .filter(|_| panels.iter().any(|p| !p.marks.is_empty()))
        .map(|t| format!("Paper, {t}"));
    Chart {
        panels,
        x: Axis::linear("Sample budget (samples)"),
        y: Axis::success(),
        marks_label,
    }
}

/// The wall-clock chart of a bench run.
pub fn time_chart(panels: Vec<Panel>) -> Chart {
    Chart {
        panels,
        x: Axis {
            scale: Scale::Log,
            ..Axis::linear("Wall-clock budget (ms)")
        },
        y: Axis::success(),
        marks_label: None,
    }
}

/// A loss's panel: the raw values faint, their running mean over `window`
/// iterations on top (the same colours in every panel, for one legend).
pub fn loss_panel(title: &str, points: &[(f64, f64)], window: usize) -> Panel {
    let color = 0;
    let window = window.max(1);
    let mut mean = Vec::with_capacity(points.len());
    let mut sum = 0.0;
    for (i, &(x, y)) in points.iter().enumerate() {
        sum += y;
        if i >= window {
            sum -= points[i - window].1;
        }
        mean.push((x, sum / (i + 1).min(window) as f64));
    }
    let positive = points.iter().all(|p| p.1 > 0.0);
    Panel {
        title: title.into(),
        series: vec![
            Series {
                name: "per iteration".into(),
                points: points.to_vec(),
                color,
                faint: true,
            },
            Series {
                name: format!("mean of {window}"),
                points: mean,
                color,
                faint: false,
            },
        ],
        marks: Vec::new(),
        y_scale: positive.then_some(Scale::Log),
    }
}

/// A training run's chart: one panel per loss, against iterations.
pub fn loss_chart(panels: Vec<Panel>) -> Chart {
    Chart {
        panels,
        x: Axis::linear("Iteration"),
        y: Axis::linear("Loss"),
        marks_label: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(planner: &str, solved: bool, samples: usize, time_ms: f64) -> PlanRecord {
        PlanRecord {
            planner: planner.into(),
            workspace: 0,
            scenario: 0,
            seed: 0,
            solved,
            samples,
            cost: 1.0,
            time_ms,
            collision_checks: 0,
            nodes: 0,
            encode_ms: 0.0,
            decode_ms: 0.0,
            decodes: 0,
            reused_draws: 0,
            correct: None,
            progress: Vec::new(),
        }
    }

    #[test]
    fn budget_panels_mark_the_papers_rates_at_the_cap() {
        let records = vec![
            rec("rrt-star", true, 10, 1.0),
            rec("rrt-star", false, 200, 5.0),
            rec("birrt-star", true, 3, 0.1),
        ];
        let planners = [
            silrrt::registry::PlannerKind::RrtStar.combination(),
            silrrt::registry::PlannerKind::BirrtStar.combination(),
        ];
        let p = budget_panel(Env::TwoD, SetKind::Test, &planners, &records);
        assert_eq!(p.title, "2D point");
        assert_eq!(p.series[0].points.len(), 201);
        assert_eq!(p.series[0].points[9].1, 0.0);
        assert_eq!(p.series[0].points[10].1, 0.5);
        assert_eq!(p.series[1].points[3].1, 1.0);
        assert_eq!(
            p.marks,
            vec![Mark {
                series: 0,
                at: (200.0, 0.716)
            }]
        );
        let hard = budget_panel(Env::TwoD, SetKind::TestHard, &planners, &records);
        assert!(hard.marks.is_empty());
        assert_eq!(
            budget_chart(vec![hard], SetKind::TestHard).marks_label,
            None
        );
    }

    #[test]
    fn time_panels_climb_on_a_log_grid() {
        let records = vec![
            rec("birrt-star", true, 3, 0.05),
            rec("birrt-star", true, 3, 2.0),
            rec("birrt-star", false, 200, 3.0),
        ];
        let p = time_panel(
            Env::Rigid,
            &[silrrt::registry::PlannerKind::BirrtStar.combination()],
            &records,
        );
        let pts = &p.series[0].points;
        assert!((pts[0].0 - 0.01).abs() < 1e-12 && (pts.last().unwrap().0 - 10.0).abs() < 1e-9);
        assert!(pts.windows(2).all(|w| w[0].0 < w[1].0 && w[0].1 <= w[1].1));
        assert!((pts.last().unwrap().1 - 2.0 / 3.0).abs() < 1e-12);
    }

    #[test]
    fn loss_panels_smooth_with_a_running_mean() {
        let pts: Vec<(f64, f64)> = (0..10)
            .map(|i| (i as f64, if i % 2 == 0 { 0.0 } else { 2.0 }))
            .collect();
        let p = loss_panel("Sampler NLL", &pts, 2);
        assert!(p.series[0].faint && !p.series[1].faint);
        assert_eq!(p.series[1].points[0].1, 0.0);
        // A zero (or negative) loss keeps the linear axis; a positive one reads on a log axis.
        assert_eq!(p.y_scale, None);
        let positive: Vec<(f64, f64)> = pts.iter().map(|&(x, y)| (x, y + 1.0)).collect();
        assert_eq!(loss_panel("MSE", &positive, 2).y_scale, Some(Scale::Log));
        assert!(
            p.series[1].points[2..]
                .iter()
                .all(|q| (q.1 - 1.0).abs() < 1e-12)
        );
    }
}
