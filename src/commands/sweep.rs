//! `polyroll sweep`: a 1D or 2D grid of rollouts over configuration fields, as a CSV table and
//! one map per metric.

use super::source::ConfigSource;
use anyhow::{Context, bail};
use clap::Args;
use polyroll_optimize::sweep::{self, Axis};
use std::io::IsTerminal;
use std::process::ExitCode;

/// Arguments of `polyroll sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub source: ConfigSource,
    /// The grid: `key=lo:hi:n[,key=lo:hi:n]` over any numeric config field, in its unit, e.g.
    /// `drive.omega=8:14:20,drive.r1=0.04:0.12:20` or `ground.friction=0.3:0.9:7`.
    #[arg(long, value_name = "KEY=LO:HI:N,...")]
    pub grid: String,
    /// A metric to map (a `simulate --json` key; repeatable). Default: faces_net.
    #[arg(long = "metric", value_name = "NAME")]
    pub metrics: Vec<String>,
    /// Output folder: sweep.csv (one row per point: the grid values and every metric) and
    /// map_<metric>.svg.
    #[arg(long, value_name = "DIR")]
    pub out: std::path::PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Print a summary as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

/// The result of a sweep, for the demo and for `--json`.
pub struct SweepOutcome {
    /// The axes.
    pub axes: Vec<Axis>,
    /// Points in grid order.
    pub points: Vec<sweep::SweepPoint>,
    /// Wall-clock seconds of the rollouts.
    pub wall_s: f64,
}

/// Runs the grid for `source` (no files written).
pub fn run_grid(
    source: &ConfigSource,
    axes: &[Axis],
    threads: Option<usize>,
    quiet: bool,
) -> anyhow::Result<SweepOutcome> {
    let load = |p: &[(String, f64)]| {
        let mut s = source.clone();
        s.overrides
            .extend(p.iter().map(|(k, v)| format!("{k}={v}")));
        s.load().map_err(|e| format!("{e:#}"))
    };
    let pool = super::workers::pool(threads)?;
    let total: usize = axes.iter().map(|a| a.n).product();
    let bar = (!quiet && std::io::stderr().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(total as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:30} {pos}/{len} rollouts, {elapsed} elapsed, eta {eta}",
            )
            .expect("valid template"),
        );
        b
    });
    let start = std::time::Instant::now();
    let points = pool
        .install(|| {
            sweep::run_sweep(axes, load, |done| {
                if let Some(b) = &bar {
                    b.set_position(done as u64);
                }
            })
        })
        .map_err(anyhow::Error::msg)?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    Ok(SweepOutcome {
        axes: axes.to_vec(),
        points,
        wall_s: start.elapsed().as_secs_f64(),
    })
}

/// `sweep.csv`: the grid values, then every metric, one row per point (empty metrics and the
/// error where a rollout failed).
pub fn sweep_csv(outcome: &SweepOutcome) -> String {
    let names = sweep::metric_names();
    let mut w = csv::Writer::from_writer(Vec::new());
    let mut header: Vec<String> = outcome.axes.iter().map(|a| a.key.clone()).collect();
    header.extend(names.iter().cloned());
    header.push("error".into());
    let _ = w.write_record(&header);
    for p in &outcome.points {
        let mut row: Vec<String> = p.values.iter().map(|v| format!("{v:?}")).collect();
        match &p.summary {
            Ok(s) => {
                row.extend(sweep::metrics(s).into_iter().map(|(_, v)| format!("{v:?}")));
                row.push(String::new());
            }
            Err(e) => {
                row.extend(names.iter().map(|_| String::new()));
                row.push(e.clone());
            }
        }
        let _ = w.write_record(&row);
    }
    String::from_utf8(w.into_inner().unwrap_or_default()).unwrap_or_default()
}

/// The values of `metric` per point (NaN where the rollout failed).
pub fn metric_values(outcome: &SweepOutcome, metric: &str) -> Vec<f64> {
    outcome
        .points
        .iter()
        .map(|p| match &p.summary {
            Ok(s) => sweep::metrics(s)
                .into_iter()
                .find(|(k, _)| k == metric)
                .map_or(f64::NAN, |(_, v)| v),
            Err(_) => f64::NAN,
        })
        .collect()
}

/// The map of one metric as SVG, with the design's own point from `source`.
pub fn map_svg(
    outcome: &SweepOutcome,
    source: &ConfigSource,
    metric: &str,
) -> anyhow::Result<String> {
    let base = source.load()?;
    let title = source
        .preset
        .clone()
        .or_else(|| source.config.as_ref().map(|p| p.display().to_string()))
        .unwrap_or_default();
    crate::plots::map_svg(&crate::plots::MapData {
        metric,
        axes: outcome
            .axes
            .iter()
            .map(|a| (a.key.as_str(), a.values()))
            .collect(),
        values: metric_values(outcome, metric),
        design: outcome.axes.iter().map(|a| base.value_at(&a.key)).collect(),
        title,
    })
}

/// Checks `--metric` names (default faces_net).
pub fn check_metrics(metrics: &[String]) -> anyhow::Result<Vec<String>> {
    let names = sweep::metric_names();
    if metrics.is_empty() {
        return Ok(vec!["faces_net".into()]);
    }
    for m in metrics {
        if !names.contains(m) {
            bail!(
                "--metric {m:?} is not a metric; allowed: {}",
                names.join(", ")
            );
        }
    }
    Ok(metrics.to_vec())
}

/// Runs the command.
pub fn run(args: &SweepArgs) -> anyhow::Result<ExitCode> {
    let axes = sweep::parse_grid(&args.grid).map_err(anyhow::Error::msg)?;
    let metrics = check_metrics(&args.metrics)?;
    super::output::check_dir("--out", &args.out)?;
    args.source.load()?;
    let outcome = run_grid(&args.source, &axes, args.threads, args.quiet)?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    let csv_path = args.out.join("sweep.csv");
    std::fs::write(&csv_path, sweep_csv(&outcome))
        .with_context(|| format!("writing {}", csv_path.display()))?;
    let mut maps = Vec::new();
    for m in &metrics {
        let path = args.out.join(format!("map_{m}.svg"));
        std::fs::write(&path, map_svg(&outcome, &args.source, m)?)
            .with_context(|| format!("writing {}", path.display()))?;
        maps.push(path.display().to_string());
    }
    let failed = outcome.points.iter().filter(|p| p.summary.is_err()).count();
    if args.json {
        let ranges: serde_json::Map<String, serde_json::Value> = metrics
            .iter()
            .map(|m| {
                let v: Vec<f64> = metric_values(&outcome, m)
                    .into_iter()
                    .filter(|v| v.is_finite())
                    .collect();
                let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                (m.clone(), serde_json::json!({"min": lo, "max": hi}))
            })
            .collect();
        let out = serde_json::json!({
            "points": outcome.points.len(),
            "failed": failed,
            "wall_time_s": outcome.wall_s,
            "axes": outcome.axes.iter().map(|a| serde_json::json!({"key": a.key, "lo": a.lo, "hi": a.hi, "n": a.n})).collect::<Vec<_>>(),
            "metrics": ranges,
            "csv": csv_path.display().to_string(),
            "maps": maps,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "{} rollouts in {:.1} s ({failed} failed); wrote {} and {}",
            outcome.points.len(),
            outcome.wall_s,
            csv_path.display(),
            maps.join(", ")
        );
    }
    Ok(ExitCode::SUCCESS)
}
