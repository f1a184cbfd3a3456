//! `polyroll optimize`: the report's GA, its FGA-style GA, CMA-ES, Nelder-Mead or a hybrid over
//! the analytical objective, a rollout's rolling fitness, or its worst case over scenarios.

use super::source::ConfigSource;
use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use polyroll_optimize::run_files::{Finished, OpenRun, RunRequest};
use std::io::IsTerminal;
use std::process::ExitCode;

/// Which fitness is maximised.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ObjectiveKind {
    /// The report's continuous analytical test (12 genes, `find_vars` ranges).
    Analytic,
    /// A rollout's rolling fitness (net faces per minute, slip, hops, containment).
    Sim,
    /// The `sim` fitness's worst case over the config's `[robust]` scenarios.
    Robust,
    /// The prototype with its servos in the loop: the schedule built from the drive (4 poses a
    /// cycle, AX-12+ at 11.1 V) executed by the servo model under the strings' load, worst case
    /// over `[robust]`, minus 20 per unit of relative excess over 90 % of each limit (speed,
    /// load torque, string travel). Needs mass.suspension = "strings".
    Prototype,
}

/// Which optimizer runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MethodName {
    /// The report's MATLAB GA (elitist archive, per-gene crossover from the breeders).
    Ga,
    /// The FGA-style GA of the report's C++ listing.
    Fga,
    /// CMA-ES, bounded.
    Cmaes,
    /// Nelder-Mead, bounded.
    NelderMead,
    /// The GA for two thirds of the budget, then Nelder-Mead from its best.
    Hybrid,
    /// The report's shrinking 4-value grid: every combination of 4 values per gene, then each
    /// range shrinks to 2/3 (best value in the middle) or 1/3 (at an edge); 4^d evaluations a
    /// round.
    Grid4,
}

/// Arguments of `polyroll optimize`.
#[derive(Debug, Clone, Args)]
pub struct OptimizeArgs {
    /// The fitness to maximise [default: sim].
    #[arg(long, value_enum)]
    pub objective: Option<ObjectiveKind>,
    /// The optimizer [default: cmaes].
    #[arg(long, value_enum)]
    pub method: Option<MethodName>,
    #[command(flatten)]
    pub source: ConfigSource,
    /// Genes for `sim` / `robust`: `path=lo:hi,...` over config fields (units of the field), e.g.
    /// `drive.omega=6:15,drive.r1=0:0.16`. Default: the drive and the damping.
    #[arg(long, value_name = "PATH=LO:HI,...")]
    pub genes: Option<String>,
    /// Seed of the run: the same seed gives the same result on any number of threads
    /// [default: 1].
    #[arg(long)]
    pub seed: Option<u64>,
    /// Generations to run (for grid4: rounds; default 3 rounds for grid4, 30 generations
    /// otherwise).
    #[arg(long, visible_alias = "rounds")]
    pub generations: Option<u64>,
    /// Population size (per generation).
    #[arg(long)]
    pub population: Option<usize>,
    /// Largest number of fitness evaluations.
    #[arg(long, visible_alias = "max-evaluations")]
    pub budget: Option<u64>,
    /// Worker threads (default: all cores).
    #[arg(long)]
    pub threads: Option<usize>,
    /// Output folder: history.csv, individuals.csv, best.toml, checkpoint.json, history.svg.
    #[arg(long, value_name = "DIR")]
    pub out: std::path::PathBuf,
    /// Continue the run in DIR from its checkpoint.json, with the settings recorded in its
    /// run.json (any setting given again must be the same).
    #[arg(long)]
    pub resume: bool,
    /// With `--objective prototype`: instead of one search, the same search (method, seed,
    /// budget) on each hardware variant, one change at a time (pulley, 12 V, springs, moving
    /// mass, AX-18A, MX-28, ideal servos); writes hardware_sweep.csv and hardware_sweep.svg.
    #[arg(long)]
    pub hardware_sweep: bool,
    /// Print the result as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

impl OptimizeArgs {
    /// The settings as given (None where a flag is absent).
    fn request(&self) -> RunRequest {
        RunRequest {
            objective: self.objective.map(|o| value_name(&o)),
            method: self.method.map(|m| value_name(&m)),
            seed: self.seed,
            generations: self.generations,
            budget: self.budget,
            population: self.population,
            genes: self.genes.clone(),
            preset: self.source.preset.clone(),
            config: self.source.config.as_ref().map(|p| p.display().to_string()),
            overrides: self.source.overrides.clone(),
        }
    }
}

fn value_name<T: ValueEnum>(v: &T) -> String {
    v.to_possible_value()
        .map(|p| p.get_name().to_string())
        .unwrap_or_default()
}

/// The design a request names, loaded as `--preset` / `--config` / `--set` load it.
fn load_design(request: &RunRequest) -> Result<polyroll_model::Config, String> {
    polyroll_model::source::load(
        request.preset.as_deref(),
        request.config.as_deref().map(std::path::Path::new),
        &request.overrides,
    )
}

/// Runs the command.
pub fn run(given: &OptimizeArgs) -> anyhow::Result<ExitCode> {
    super::workers::check(given.threads)?;
    if !given.resume {
        super::output::check_dir("--out", &given.out)?;
    }
    if given.hardware_sweep {
        return hardware_sweep(given);
    }
    let OpenRun {
        problem,
        mut optimizer,
        mut dir,
        ..
    } = OpenRun::open(&given.request(), &given.out, given.resume, load_design)?;
    let objective = problem.objective();
    let args = given;
    let pool = super::workers::pool(args.threads)?;
    let bar = (!args.quiet && std::io::stderr().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(1000);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:30} {percent:>3}% gen {msg} eta {eta}")
                .expect("valid template"),
        );
        b
    });
    let start = std::time::Instant::now();
    pool.install(|| -> anyhow::Result<()> {
        loop {
            // Within a long generation (a grid4 round) the bar moves by the share evaluated.
            let (done_before, share) = (optimizer.fraction_done(), optimizer.next_share());
            let generation = optimizer.generation();
            let mut within = |done: u64, total: u64| {
                if let Some(b) = &bar {
                    let f = done_before + share * done as f64 / total.max(1) as f64;
                    b.set_position((f.min(1.0) * 1000.0) as u64);
                    b.set_message(format!("{generation}: evaluated {done} of {total}"));
                }
            };
            let Some(record) = optimizer.step_observing(objective, &mut within)?.cloned() else {
                break;
            };
            let rate = record.evaluations as f64 / start.elapsed().as_secs_f64().max(1e-9);
            if let Some(b) = &bar {
                b.set_position((optimizer.fraction_done() * 1000.0) as u64);
                b.set_message(format!(
                    "{} best {:.4} mean {:.4} {:.1} eval/s",
                    record.generation, record.best, record.mean, rate
                ));
            }
            tracing::info!(
                generation = record.generation,
                best = record.best,
                mean = record.mean,
                evaluations = record.evaluations,
                "generation"
            );
            dir.after_generation(&optimizer)?;
        }
        Ok(())
    })?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let Finished { result, all_failed } = dir.finish(&optimizer, &problem)?;
    if all_failed {
        eprintln!(
            "error: every one of the {} evaluations failed (first: {}); no best.toml written",
            result.evaluations,
            result
                .failures
                .first_message
                .as_deref()
                .unwrap_or("unknown")
        );
        return Ok(ExitCode::from(1));
    }
    if args.json {
        let out = result.summary_json(&problem);
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "best fitness {:.6} after {} evaluations in {} generations ({:.1} s)",
            result.best_fitness, result.evaluations, result.generations, result.wall_s
        );
        for (k, v) in &problem.params(&result.best_genes) {
            println!("  {k:24} {v:.6}");
        }
        println!("wrote {}", args.out.display());
    }
    Ok(ExitCode::SUCCESS)
}

/// `--hardware-sweep`: the prototype search on each hardware variant.
fn hardware_sweep(args: &OptimizeArgs) -> anyhow::Result<ExitCode> {
    use polyroll_optimize::hardware_sweep::{prototype_variants, rows_csv, sweep};
    let request = args.request();
    if request.objective() != "prototype" {
        bail!("--hardware-sweep needs --objective prototype");
    }
    if args.resume || args.genes.is_some() {
        bail!(
            "--hardware-sweep takes neither --resume nor --genes (it searches the prototype's drive genes anew per variant)"
        );
    }
    let base = load_design(&request).map_err(anyhow::Error::msg)?;
    // The checks of a prototype run (strings, frame reference, the method's settings).
    let check = polyroll_optimize::run_files::Problem::build(&request, Some(base.clone()))?;
    request.check(check.objective().dimension())?;
    let mass = base.mass.as_ref().context("a [mass] section")?;
    let stiffness = mass
        .strings
        .as_ref()
        .context("a [mass.strings] section")?
        .spring_stiffness;
    let variants = prototype_variants(stiffness, mass.mass)?;
    let settings = polyroll_optimize::RunSettings::new(request.seed(), request.budget());
    let method = request.method()?;
    let pool = super::workers::pool(args.threads)?;
    let quiet = args.quiet;
    let rows = pool.install(|| {
        sweep(&base, &variants, &method, &settings, |i, r| {
            if !quiet {
                eprintln!(
                    "{}/{} {}: best worst-case fitness {:.3} ({} evaluations, {:.1} s)",
                    i + 1,
                    variants.len(),
                    r.name,
                    r.best_fitness,
                    r.evaluations,
                    r.wall_s
                );
            }
        })
    })?;
    std::fs::create_dir_all(&args.out)
        .with_context(|| format!("creating {}", args.out.display()))?;
    std::fs::write(args.out.join("hardware_sweep.csv"), rows_csv(&rows))?;
    std::fs::write(
        args.out.join("hardware_sweep.svg"),
        crate::plots::hardware_sweep_svg(&rows)?,
    )?;
    if args.json {
        let out: Vec<serde_json::Value> = rows
            .iter()
            .map(|r| {
                serde_json::json!({
                    "variant": r.name,
                    "change": r.change,
                    "best_worst_case_fitness": r.best_fitness,
                    "rolls": r.rolls(),
                    "evaluations": r.evaluations,
                    "best_params": r.best_params.iter().map(|(k, v)| (k.clone(), serde_json::json!(v))).collect::<serde_json::Map<_, _>>(),
                })
            })
            .collect();
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("| variant | change | best worst-case fitness | rolls |");
        println!("|---|---|---:|---|");
        for r in &rows {
            println!(
                "| {} | {} | {:.3} | {} |",
                r.name,
                r.change,
                r.best_fitness,
                if r.rolls() { "yes" } else { "no" }
            );
        }
        println!("wrote {}", args.out.display());
    }
    Ok(ExitCode::SUCCESS)
}
