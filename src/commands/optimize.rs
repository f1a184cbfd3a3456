//! `polyroll optimize`: the report's GA, its FGA-style GA, CMA-ES, Nelder-Mead or a hybrid over
//! the analytical objective, a rollout's rolling fitness, or its worst case over scenarios.

use super::source::ConfigSource;
use anyhow::{Context, bail};
use clap::{Args, ValueEnum};
use polyroll_model::Config;
use polyroll_optimize::objectives::{AnalyticObjective, SimObjective};
use polyroll_optimize::{
    Budget, Checkpoint, GRID4_MAX_GENES, Method, Objective, Optimizer, RunSettings,
};
use std::io::IsTerminal;
use std::path::Path;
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
    /// A GA, then local search from its best.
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
    /// Print the result as one JSON object.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
}

impl OptimizeArgs {
    fn objective_kind(&self) -> ObjectiveKind {
        self.objective.unwrap_or(ObjectiveKind::Sim)
    }
    fn method_name(&self) -> MethodName {
        self.method.unwrap_or(MethodName::Cmaes)
    }
    fn seed_value(&self) -> u64 {
        self.seed.unwrap_or(1)
    }
}

/// The settings of a run, recorded in `run.json` beside its checkpoint: `--resume` takes them
/// from there and refuses any that is given again with another value.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct RunKey {
    objective: String,
    method: String,
    seed: u64,
    generations: Option<u64>,
    budget: Option<u64>,
    population: Option<usize>,
    genes: Option<String>,
    preset: Option<String>,
    config: Option<String>,
    overrides: Vec<String>,
    /// FNV-1a hash of the loaded design's TOML (none for the analytic objective).
    design: Option<String>,
}

fn value_name<T: ValueEnum>(v: &T) -> String {
    v.to_possible_value()
        .map(|p| p.get_name().to_string())
        .unwrap_or_default()
}

/// FNV-1a 64 of `text`, as 16 hex digits.
fn fnv1a(text: &str) -> String {
    let h = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    format!("{h:016x}")
}

fn run_key(args: &OptimizeArgs) -> anyhow::Result<RunKey> {
    let design = if args.objective_kind() == ObjectiveKind::Analytic {
        None
    } else {
        Some(fnv1a(&args.source.load()?.to_toml()))
    };
    Ok(RunKey {
        objective: value_name(&args.objective_kind()),
        method: value_name(&args.method_name()),
        seed: args.seed_value(),
        generations: args.generations,
        budget: args.budget,
        population: args.population,
        genes: args.genes.clone(),
        preset: args.source.preset.clone(),
        config: args.source.config.as_ref().map(|p| p.display().to_string()),
        overrides: args.source.overrides.clone(),
        design,
    })
}

/// For `--resume`: the arguments with the recorded settings filled in; a setting given with
/// another value than the run's is an error naming it.
fn resolve(args: &OptimizeArgs) -> anyhow::Result<OptimizeArgs> {
    let mut a = args.clone();
    if !args.resume {
        return Ok(a);
    }
    let path = args.out.join("run.json");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("--resume: reading {}", path.display()))?;
    let key: RunKey = serde_json::from_str(&text)
        .with_context(|| format!("--resume: {} is corrupt", path.display()))?;
    let differs = |flag: &str, given: String, recorded: String| {
        anyhow::anyhow!(
            "--resume: {flag} {given} differs from the run's {recorded} (recorded in {}); give \
             the same value or none",
            path.display()
        )
    };
    macro_rules! same {
        ($given:expr, $recorded:expr, $flag:expr) => {
            if let Some(g) = $given {
                if Some(&g) != $recorded.as_ref() {
                    let recorded = $recorded
                        .as_ref()
                        .map_or("(none)".to_string(), |r| r.to_string());
                    return Err(differs($flag, g.to_string(), recorded));
                }
            }
        };
    }
    if let Some(o) = args.objective
        && value_name(&o) != key.objective
    {
        return Err(differs(
            "--objective",
            value_name(&o),
            key.objective.clone(),
        ));
    }
    if let Some(m) = args.method
        && value_name(&m) != key.method
    {
        return Err(differs("--method", value_name(&m), key.method.clone()));
    }
    if let Some(s) = args.seed
        && s != key.seed
    {
        return Err(differs("--seed", s.to_string(), key.seed.to_string()));
    }
    same!(args.generations, key.generations, "--generations");
    same!(args.budget, key.budget, "--budget");
    same!(args.population, key.population, "--population");
    same!(args.genes.clone(), key.genes, "--genes");
    same!(args.source.preset.clone(), key.preset, "--preset");
    same!(
        args.source.config.as_ref().map(|p| p.display().to_string()),
        key.config,
        "--config"
    );
    if !args.source.overrides.is_empty() && args.source.overrides != key.overrides {
        return Err(differs(
            "--set",
            args.source.overrides.join(" "),
            key.overrides.join(" "),
        ));
    }
    a.objective = ObjectiveKind::from_str(&key.objective, true).ok();
    a.method = MethodName::from_str(&key.method, true).ok();
    a.seed = Some(key.seed);
    a.generations = key.generations;
    a.budget = key.budget;
    a.population = key.population;
    a.genes = key.genes.clone();
    a.source.preset = key.preset.clone();
    a.source.config = key.config.as_ref().map(std::path::PathBuf::from);
    a.source.overrides = key.overrides.clone();
    let now = run_key(&a)?;
    if now.design != key.design {
        bail!(
            "--resume: the design differs from the run's (its configuration changed since the \
             run started: hash {} vs {} in {})",
            now.design.unwrap_or_default(),
            key.design.unwrap_or_default(),
            path.display()
        );
    }
    Ok(a)
}

/// The objective with what it needs to write the best design back as a config.
enum Problem {
    Analytic(AnalyticObjective),
    Sim(Box<SimObjective>),
}

impl Problem {
    fn objective(&self) -> &dyn Objective {
        match self {
            Problem::Analytic(o) => o,
            Problem::Sim(o) => o.as_ref(),
        }
    }

    /// (name, value) of each decoded gene.
    fn params(&self, genes: &[f64]) -> Vec<(String, f64)> {
        match self {
            Problem::Analytic(_) => {
                let g: [f64; 12] = genes.try_into().unwrap_or([0.0; 12]);
                let v = polyroll_model::analytic::faithful::find_vars(&g);
                [
                    ("mf", v.mf),
                    ("mm", v.mm),
                    ("pox", v.pox),
                    ("poy", v.poy),
                    ("l", v.l),
                    ("n", v.n),
                    ("r1_frac", v.r1_frac),
                    ("r2_frac", v.r2_frac),
                    ("rm", v.rm),
                    ("mu", v.mu),
                    ("phi", v.phi),
                    ("omega", v.omega),
                ]
                .into_iter()
                .map(|(k, x)| (k.to_string(), x))
                .collect()
            }
            Problem::Sim(o) => o
                .genes()
                .iter()
                .zip(genes)
                .map(|(g, x)| (g.path.clone(), g.lo + (g.hi - g.lo) * x))
                .collect(),
        }
    }

    /// The best design as a loadable configuration.
    fn best_toml(&self, genes: &[f64]) -> anyhow::Result<String> {
        match self {
            Problem::Sim(o) => Ok(o.config(genes).map_err(anyhow::Error::msg)?.to_toml()),
            Problem::Analytic(_) => {
                let g: [f64; 12] = genes.try_into().context("12 genes")?;
                let v = polyroll_model::analytic::faithful::find_vars(&g);
                let c = polyroll_model::analytic::from_config::find_vars_config(&v)?;
                Ok(c.to_toml())
            }
        }
    }
}

fn build_problem(args: &OptimizeArgs) -> anyhow::Result<Problem> {
    if args.objective_kind() == ObjectiveKind::Analytic {
        if args.genes.is_some() {
            bail!("--genes applies to the sim and robust objectives (analytic has find_vars' 12)");
        }
        return Ok(Problem::Analytic(AnalyticObjective));
    }
    let base: Config = args.source.load()?;
    let objective = SimObjective::for_kind(
        base,
        &value_name(&args.objective_kind()),
        args.genes.as_deref(),
    )
    .map_err(anyhow::Error::msg)?;
    Ok(Problem::Sim(Box::new(objective)))
}

fn method(args: &OptimizeArgs, _dimension: usize) -> Method {
    Method::from_name(&value_name(&args.method_name()), args.population)
        .expect("every --method value is a method name")
}

/// grid4's cost up front: 4^d evaluations a round, refused when the rounds asked for cannot fit
/// the evaluation budget (one line with the counts), so that nothing runs for hours by surprise.
fn check_grid4_budget(args: &OptimizeArgs, dimension: usize) -> anyhow::Result<()> {
    if args.method_name() != MethodName::Grid4 {
        return Ok(());
    }
    if dimension > GRID4_MAX_GENES {
        bail!(
            "--method grid4 over {dimension} genes: 4^{dimension} evaluations a round; allowed at most {GRID4_MAX_GENES} genes"
        );
    }
    if args.population.is_some() {
        bail!("--population does not apply to grid4 (a round is every 4^d combination)");
    }
    let per_round = 4u64.pow(dimension as u32);
    let rounds = args.generations.unwrap_or(GRID4_DEFAULT_ROUNDS);
    if let Some(max) = args.budget {
        let need = per_round.saturating_mul(rounds);
        if args.generations.is_some() && need > max {
            bail!(
                "--method grid4 over {dimension} genes: {rounds} rounds x 4^{dimension} = {need} evaluations exceed --max-evaluations {max}"
            );
        }
        if per_round > max {
            bail!(
                "--method grid4 over {dimension} genes: one round is 4^{dimension} = {per_round} evaluations, above --max-evaluations {max}"
            );
        }
    }
    Ok(())
}

/// individuals.csv: its header, and one row per individual (appended generation by generation).
struct IndividualsCsv {
    file: std::io::BufWriter<std::fs::File>,
}

impl IndividualsCsv {
    /// A new file for a new run; for a resumed run, the existing file cut to the generations
    /// before the checkpoint's (a run killed after its last checkpoint appended more).
    fn open(path: &Path, header: &str, resume_at: Option<u64>) -> anyhow::Result<Self> {
        let mut text = format!("{header}\n");
        if let Some(generation) = resume_at
            && let Ok(old) = std::fs::read_to_string(path)
        {
            for line in old.lines().skip(1) {
                let g: Option<u64> = line.split(',').next().and_then(|g| g.parse().ok());
                if g.is_some_and(|g| g < generation) {
                    text.push_str(line);
                    text.push('\n');
                }
            }
        }
        std::fs::write(path, &text).with_context(|| format!("writing {}", path.display()))?;
        let file = std::fs::OpenOptions::new()
            .append(true)
            .open(path)
            .with_context(|| format!("writing {}", path.display()))?;
        Ok(Self {
            file: std::io::BufWriter::new(file),
        })
    }

    fn append(&mut self, individuals: &[polyroll_optimize::Individual]) -> anyhow::Result<()> {
        use std::io::Write;
        for i in individuals {
            let genes: Vec<String> = i.genes.iter().map(|g| g.to_string()).collect();
            writeln!(
                self.file,
                "{},{},{},{}",
                i.generation,
                i.seed,
                i.fitness,
                genes.join(",")
            )?;
        }
        Ok(())
    }
}

/// Wall seconds between checkpoint writes.
const CHECKPOINT_EVERY_S: f64 = 2.0;

/// Rounds of grid4 when neither --rounds nor --max-evaluations is given.
const GRID4_DEFAULT_ROUNDS: u64 = 3;

/// Runs the command.
pub fn run(given: &OptimizeArgs) -> anyhow::Result<ExitCode> {
    if given.threads == Some(0) {
        bail!("--threads = 0 is out of range: allowed [1, 1024]");
    }
    if !given.resume {
        super::output::check_dir("--out", &given.out)?;
    }
    let resolved = resolve(given)?;
    let args = &resolved;
    let problem = build_problem(args)?;
    let objective = problem.objective();
    let checkpoint_path = args.out.join("checkpoint.json");
    check_grid4_budget(args, objective.dimension())?;
    if let Some(p) = args.population {
        let m = args.method_name();
        if matches!(m, MethodName::NelderMead | MethodName::Hybrid) {
            bail!(
                "--population does not apply to {} (it sets its own)",
                value_name(&m)
            );
        }
        if !(2..=100_000).contains(&p) {
            bail!("--population {p} is out of range: allowed [2, 100000]");
        }
    }
    let mut optimizer = if args.resume {
        let cp = Checkpoint::load(&checkpoint_path)
            .with_context(|| format!("--resume: reading {}", checkpoint_path.display()))?;
        Optimizer::from_checkpoint(cp)?
    } else {
        let budget = match (args.generations, args.budget) {
            (Some(g), Some(e)) => Budget::generations(g).with_evaluations(e),
            (Some(g), None) => Budget::generations(g),
            (None, Some(e)) => Budget::evaluations(e),
            (None, None) if args.method_name() == MethodName::Grid4 => {
                Budget::generations(GRID4_DEFAULT_ROUNDS)
            }
            (None, None) => Budget::generations(30),
        };
        // Individuals are appended to individuals.csv as they come, not kept in the
        // checkpoint: it holds the search state and the history only.
        let settings = RunSettings::new(args.seed_value(), budget);
        Optimizer::new(objective, method(args, objective.dimension()), settings)?
    };
    // Everything is checked: only now is anything written.
    if !args.resume {
        std::fs::create_dir_all(&args.out)
            .with_context(|| format!("creating {}", args.out.display()))?;
        let key_path = args.out.join("run.json");
        std::fs::write(&key_path, serde_json::to_string_pretty(&run_key(args)?)?)
            .with_context(|| format!("writing {}", key_path.display()))?;
    }
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(t) = args.threads {
        pool = pool.num_threads(t);
    }
    let pool = pool.build().context("starting the worker threads")?;
    let bar = (!args.quiet && std::io::stderr().is_terminal()).then(|| {
        let b = indicatif::ProgressBar::new(1000);
        b.set_style(
            indicatif::ProgressStyle::with_template("{bar:30} {percent:>3}% gen {msg} eta {eta}")
                .expect("valid template"),
        );
        b
    });
    let names: Vec<String> = problem
        .params(&vec![0.5; objective.dimension()])
        .into_iter()
        .map(|(k, _)| k)
        .collect();
    let mut individuals = IndividualsCsv::open(
        &args.out.join("individuals.csv"),
        &format!("generation,seed,fitness,{}", names.join(",")),
        args.resume.then(|| optimizer.generation()),
    )?;
    let start = std::time::Instant::now();
    let mut last_save = start;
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
            individuals.append(optimizer.last_evaluated())?;
            // The checkpoint holds the whole run: write it at most every CHECKPOINT_EVERY_S of
            // wall time (a killed run loses at most that much), and always at the end.
            if last_save.elapsed().as_secs_f64() >= CHECKPOINT_EVERY_S {
                // The rows of every checkpointed generation are on disk first.
                std::io::Write::flush(&mut individuals.file)?;
                optimizer.checkpoint().save(&checkpoint_path)?;
                last_save = std::time::Instant::now();
            }
        }
        std::io::Write::flush(&mut individuals.file)?;
        optimizer.checkpoint().save(&checkpoint_path)?;
        Ok(())
    })?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let result = optimizer.result().context("no generation ran")?;
    let all_failed = result.evaluations > 0 && result.failures.total >= result.evaluations;
    write_outputs(&args.out, &problem, &result, !all_failed)?;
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
    let params = problem.params(&result.best_genes);
    if args.json {
        let out = serde_json::json!({
            "best_fitness": result.best_fitness,
            "best_genes": result.best_genes,
            "best_params": params.iter().map(|(k, v)| (k.clone(), serde_json::json!(v))).collect::<serde_json::Map<String, serde_json::Value>>(),
            "evaluations": result.evaluations,
            "generations": result.generations,
            "failures": result.failures.total,
            "wall_time_s": result.wall_s,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!(
            "best fitness {:.6} after {} evaluations in {} generations ({:.1} s)",
            result.best_fitness, result.evaluations, result.generations, result.wall_s
        );
        for (k, v) in &params {
            println!("  {k:24} {v:.6}");
        }
        println!("wrote {}", args.out.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn write_outputs(
    dir: &Path,
    problem: &Problem,
    result: &polyroll_optimize::RunResult,
    with_best: bool,
) -> anyhow::Result<()> {
    let mut h = String::from("generation,method,best,mean,stdev,evaluations,failures,wall_s\n");
    for r in &result.history {
        h.push_str(&format!(
            "{},{},{},{},{},{},{},{}\n",
            r.generation,
            r.method.name(),
            r.best,
            r.mean,
            r.stdev,
            r.evaluations,
            r.failures,
            r.wall_s
        ));
    }
    std::fs::write(dir.join("history.csv"), h)?;
    if with_best {
        std::fs::write(
            dir.join("best.toml"),
            problem.best_toml(&result.best_genes)?,
        )?;
    }
    let svg = crate::plots::history_svg(&result.history)?;
    std::fs::write(dir.join("history.svg"), svg)?;
    Ok(())
}
