//! `polyroll analyze`: the report's analytical model (its MATLAB listings), faithful or
//! corrected, with Figure 4.

use super::source::ConfigSource;
use crate::plots::{Figure4, figure4_svg};
use anyhow::Context;
use clap::Args;
use polyroll_model::analytic::{self, from_config};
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
    #[arg(
        long,
        value_name = "G1,...,G12",
        value_delimiter = ',',
        allow_hyphen_values = true
    )]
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
        // The genes are the whole design of `rolling_check_general` (always the faithful
        // listing): a configuration given beside them would be ignored.
        if args.source.is_given() {
            anyhow::bail!(
                "--seed-genes is the whole design: --config, --preset and --set do not apply"
            );
        }
        if args.faithful {
            anyhow::bail!(
                "--seed-genes runs the faithful listing already: --faithful does not apply"
            );
        }
        let genes: [f64; 12] = genes.as_slice().try_into().map_err(|_| {
            anyhow::anyhow!(
                "--seed-genes takes exactly 12 values (mf, mm, pox, poy, l, n, r1, r2, rm, mu, \
                 phi, omega), {} given",
                genes.len()
            )
        })?;
        for (i, g) in genes.iter().enumerate() {
            if !(0.0..=1.0).contains(g) {
                anyhow::bail!(
                    "--seed-genes: g{} = {g} is out of range: allowed [0, 1]",
                    i + 1
                );
            }
        }
        let r = analytic::faithful::rolling_check_general(&genes)?;
        let out = analytic::summary::general_json(&r);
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
        let out = analytic::summary::single_value_json(&r);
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
    let out = analytic::summary::corrected_json(&r);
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
