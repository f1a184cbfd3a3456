//! `polyroll analyze`: the report's analytical model (its MATLAB listings), faithful or
//! corrected, with Figure 4.

use super::source::ConfigSource;
use crate::plots::{Figure4, figure4_svg};
use anyhow::Context;
use clap::Args;
use polyroll_model::analytic::{self, from_config};
use serde_json::json;
use std::process::ExitCode;

/// Arguments of `polyroll analyze`.
#[derive(Debug, Args)]
pub struct AnalyzeArgs {
    #[command(flatten)]
    pub source: ConfigSource,
    /// Reproduce the listings exactly, unit quirks included (the single-value listing computes
    /// in l = 1 units).
    #[arg(long)]
    pub faithful: bool,
    /// The 12 genes (each in [0, 1]) of `rolling_check_general` with `find_vars`:
    /// mf, mm, pox, poy, l, n, r1, r2, rm, mu, phi, omega.
    #[arg(long, value_name = "G1,...,G12", value_delimiter = ',')]
    pub seed_genes: Option<Vec<f64>>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Write series.csv and figure4.svg to this folder.
    #[arg(long, value_name = "DIR")]
    pub out: Option<std::path::PathBuf>,
}

/// Runs the command.
pub fn run(args: &AnalyzeArgs) -> anyhow::Result<ExitCode> {
    if let Some(dir) = &args.out {
        super::output::check_dir("--out", dir)?;
    }
    if let Some(genes) = &args.seed_genes {
        let genes: [f64; 12] = genes
            .as_slice()
            .try_into()
            .context("--seed-genes takes exactly 12 values")?;
        for (i, g) in genes.iter().enumerate() {
            if !(0.0..=1.0).contains(g) {
                anyhow::bail!(
                    "--seed-genes: g{} = {g} is out of range: allowed [0, 1]",
                    i + 1
                );
            }
        }
        let r = analytic::faithful::rolling_check_general(&genes)?;
        let out = json!({
            "work": r.work, "idealness": r.idealness, "fitness": r.fitness,
            "tip_check": r.tip_check, "friction_check": r.friction_check,
            "mu_needed_max": r.mu_needed_max, "maxf": r.maxf, "maxb": r.maxb, "ampf": r.ampf,
        });
        write_out(
            args,
            &analytic::series_csv(&r),
            &r.series.t,
            &r.series.mef,
            &r.series.meb,
            &r.series.mu_needed,
            r.vars.mu,
            "rolling_check_general (faithful)",
            true,
        )?;
        print_report(args, &out)?;
        return Ok(ExitCode::SUCCESS);
    }
    let config = args.source.load()?;
    if args.faithful {
        let inputs = from_config::single_value_inputs(&config)?;
        let r = analytic::faithful::single_value(&inputs)?;
        let out = json!({
            "mode": "faithful",
            "forward_moment_max": r.forward_moment_max,
            "backward_moment_max": r.backward_moment_max,
            "tip_check": r.tip_check,
            "max_mu_needed": r.max_mu_needed,
            "friction_check": r.friction_check,
            "work": r.work,
            "delta_em_j": r.delta_em,
            "delta_ef_j": r.delta_ef,
            "energy_check": if r.energy_check_works { "works" } else { "does not work" },
            "ro": r.ro, "po": r.po, "r1": r.r1, "r2": r.r2, "k": r.k,
        });
        write_out(
            args,
            &analytic::series_csv(&r),
            &r.series.t,
            &r.series.mef,
            &r.series.meb,
            &r.series.mu_needed,
            inputs.mu,
            "single-value listing (faithful)",
            true,
        )?;
        print_report(args, &out)?;
        return Ok(ExitCode::SUCCESS);
    }
    let (geometry, inputs) = from_config::corrected_inputs(&config)?;
    let r = analytic::evaluate_corrected(geometry, inputs)?;
    let out = json!({
        "mode": "corrected",
        "min_moment_front_nm": r.min_moment_front,
        "max_moment_back_nm": r.max_moment_back,
        "tip_check": r.tip_check,
        "max_mu_needed": r.max_mu_needed,
        "friction_check": r.friction_check,
        "work": r.work,
        "min_normal_force_n": r.min_normal_force,
        "lifts_off": r.lifts_off,
        "tips_forward": r.tips_forward,
        "tips_backward": r.tips_backward,
        "slips": r.slips,
        "energy_barrier_j": r.energy_barrier,
        "delta_em_j": r.delta_em,
        "oscillator_energy_j": r.oscillator_energy,
        "energy_check_works": r.energy_check_works,
        "static_tip_limit_x_m": r.static_tip_limit_x,
        "critical_amplitude_horizontal_m": r.critical_amplitude_horizontal,
        "onset_friction": r.onset_friction,
        "idealness": r.idealness,
        "fitness": r.fitness,
    });
    write_out(
        args,
        &analytic::series_csv(&r),
        &r.series.t,
        &r.series.moment_front,
        &r.series.moment_back,
        &r.series.mu_needed,
        inputs.mu,
        "corrected model",
        false,
    )?;
    print_report(args, &out)?;
    Ok(ExitCode::SUCCESS)
}

/// Prints the report as JSON or as aligned lines.
fn print_report(args: &AnalyzeArgs, out: &serde_json::Value) -> anyhow::Result<()> {
    if args.json {
        println!("{}", serde_json::to_string_pretty(out)?);
    } else if let Some(map) = out.as_object() {
        for (k, v) in map {
            println!("  {k:32} {v}");
        }
    }
    Ok(())
}

/// Writes series.csv and figure4.svg if --out was given. The listings' series carry their own
/// sign convention (mef = -M_E); `listing_signs` converts them to moments about the edges.
#[allow(clippy::too_many_arguments)]
fn write_out(
    args: &AnalyzeArgs,
    csv: &str,
    t: &[f64],
    front: &[f64],
    back: &[f64],
    mu_needed: &[f64],
    mu: f64,
    title: &str,
    listing_signs: bool,
) -> anyhow::Result<()> {
    let Some(dir) = &args.out else {
        return Ok(());
    };
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    std::fs::write(dir.join("series.csv"), csv)?;
    let front: Vec<f64> = if listing_signs {
        front.iter().map(|m| -m).collect()
    } else {
        front.to_vec()
    };
    let svg = figure4_svg(&Figure4 {
        t,
        front: &front,
        back,
        mu_needed,
        mu,
        title: &format!("Figure 4: {title}"),
    })?;
    std::fs::write(dir.join("figure4.svg"), svg)?;
    Ok(())
}
