//! What a run is asked for ([`RunRequest`]: `polyroll optimize`'s flags, or the keywords of
//! Python's distributed run) and what its folder records of it ([`RunKey`], `run.json`), so that
//! `--resume` takes the recorded settings and refuses any given again with another value. One
//! set of defaults and checks for the CLI and for Python.

use std::path::Path;

use crate::budget::Budget;
use crate::error::{OptimizeError, Result};
use crate::methods::{GRID4_MAX_GENES, Method};

/// The objective when none is given.
pub const DEFAULT_OBJECTIVE: &str = "sim";
/// The method when none is given.
pub const DEFAULT_METHOD: &str = "cmaes";
/// The run seed when none is given.
pub const DEFAULT_SEED: u64 = 1;
/// Generations when neither generations nor evaluations are given.
pub const DEFAULT_GENERATIONS: u64 = 30;
/// Rounds of grid4 when neither rounds nor evaluations are given.
pub const GRID4_DEFAULT_ROUNDS: u64 = 3;
/// The allowed population sizes.
pub const POPULATION_RANGE: std::ops::RangeInclusive<usize> = 2..=100_000;

/// The settings of a run as given: None (or no overrides) where not given.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunRequest {
    /// `analytic`, `sim`, `robust` or `prototype` (default `sim`).
    pub objective: Option<String>,
    /// A [`Method::NAMES`] entry (default `cmaes`).
    pub method: Option<String>,
    /// The run seed (default 1).
    pub seed: Option<u64>,
    /// Generations (grid4: rounds).
    pub generations: Option<u64>,
    /// Largest number of fitness evaluations.
    pub budget: Option<u64>,
    /// Population per generation.
    pub population: Option<usize>,
    /// Genes as `path=lo:hi,...` text (default the objective's).
    pub genes: Option<String>,
    /// The design's preset.
    pub preset: Option<String>,
    /// The design's TOML file, as given.
    pub config: Option<String>,
    /// `key=value` overrides of the design.
    pub overrides: Vec<String>,
}

/// The settings of a run, recorded in its folder's `run.json`: the request with every default
/// filled in (objective, method, seed), and the design's fingerprint.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RunKey {
    /// The settings.
    #[serde(flatten)]
    pub settings: RunRequest,
    /// FNV-1a hash of the loaded design's TOML (none for the analytic objective).
    pub design: Option<String>,
}

fn run_error(message: String) -> OptimizeError {
    OptimizeError::Run(message)
}

/// FNV-1a 64 of `text`, as 16 hex digits: the design's fingerprint in `run.json`.
pub fn design_hash(text: &str) -> String {
    let h = text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    });
    format!("{h:016x}")
}

impl RunRequest {
    /// The objective's name.
    pub fn objective(&self) -> &str {
        self.objective.as_deref().unwrap_or(DEFAULT_OBJECTIVE)
    }

    /// The method's name.
    pub fn method_name(&self) -> &str {
        self.method.as_deref().unwrap_or(DEFAULT_METHOD)
    }

    /// The run seed.
    pub fn seed(&self) -> u64 {
        self.seed.unwrap_or(DEFAULT_SEED)
    }

    /// Whether the objective runs the robot (every objective but `analytic`).
    pub fn needs_design(&self) -> bool {
        self.objective() != "analytic"
    }

    /// The key `run.json` records, with the loaded design's hash.
    pub fn key(&self, design: Option<String>) -> RunKey {
        RunKey {
            settings: RunRequest {
                objective: Some(self.objective().to_string()),
                method: Some(self.method_name().to_string()),
                seed: Some(self.seed()),
                ..self.clone()
            },
            design,
        }
    }

    /// For a resumed run: the recorded settings of `key` (read from `path`), refusing any
    /// setting given here with another value (the error names the flag and both values).
    pub fn resumed(&self, key: &RunKey, path: &Path) -> Result<RunRequest> {
        let recorded = &key.settings;
        let number = |v: Option<u64>| v.map(|v| v.to_string());
        // (flag, given, recorded), in the order the flags are checked.
        let settings = [
            (
                "--objective",
                self.objective.clone(),
                recorded.objective.clone(),
            ),
            ("--method", self.method.clone(), recorded.method.clone()),
            ("--seed", number(self.seed), number(recorded.seed)),
            (
                "--generations",
                number(self.generations),
                number(recorded.generations),
            ),
            ("--budget", number(self.budget), number(recorded.budget)),
            (
                "--population",
                number(self.population.map(|p| p as u64)),
                number(recorded.population.map(|p| p as u64)),
            ),
            ("--genes", self.genes.clone(), recorded.genes.clone()),
            ("--preset", self.preset.clone(), recorded.preset.clone()),
            ("--config", self.config.clone(), recorded.config.clone()),
        ];
        let differs = settings
            .into_iter()
            .find_map(|(flag, given, recorded)| {
                let given = given?;
                (Some(&given) != recorded.as_ref())
                    .then(|| (flag, given, recorded.unwrap_or_else(|| "(none)".into())))
            })
            .or_else(|| {
                (!self.overrides.is_empty() && self.overrides != recorded.overrides).then(|| {
                    (
                        "--set",
                        self.overrides.join(" "),
                        recorded.overrides.join(" "),
                    )
                })
            });
        if let Some((flag, given, recorded)) = differs {
            return Err(run_error(format!(
                "--resume: {flag} {given} differs from the run's {recorded} (recorded in {}); \
                 give the same value or none",
                path.display()
            )));
        }
        Ok(recorded.clone())
    }

    /// The method, with the population if given.
    pub fn method(&self) -> Result<Method> {
        let mut method =
            Method::from_name(self.method_name(), self.population).ok_or_else(|| {
                run_error(format!(
                    "--method {}: allowed {}",
                    self.method_name(),
                    Method::NAMES.join(", ")
                ))
            })?;
        if let Method::Hybrid(p) = &mut method {
            // The GA's share of the run: two thirds of its generations (or, with an evaluation
            // budget alone, of its evaluations, at least the GA's first generation), so that
            // the local search from its best has the last third.
            let budget = self.budget();
            p.global_generations = budget.max_generations.map(|g| (2 * g / 3).max(1));
            p.global_evaluations = match (budget.max_generations, budget.max_evaluations) {
                (None, Some(e)) => Some((2 * e / 3).max(p.first_generation())),
                _ => None,
            };
        }
        Ok(method)
    }

    /// The budget: the generations and/or evaluations given; without either, 3 rounds for
    /// grid4 and 30 generations otherwise.
    pub fn budget(&self) -> Budget {
        match (self.generations, self.budget) {
            (Some(g), Some(e)) => Budget::generations(g).with_evaluations(e),
            (Some(g), None) => Budget::generations(g),
            (None, Some(e)) => Budget::evaluations(e),
            (None, None) if self.method_name() == "grid4" => {
                Budget::generations(GRID4_DEFAULT_ROUNDS)
            }
            (None, None) => Budget::generations(DEFAULT_GENERATIONS),
        }
    }

    /// Checks what the method cannot take for an objective of `dimension` genes: a population
    /// for the methods that set their own or outside [2, 100000]; grid4's cost up front (4^d
    /// evaluations a round), refused when the rounds asked for cannot fit the evaluation
    /// budget, so that nothing runs for hours by surprise.
    pub fn check(&self, dimension: usize) -> Result<()> {
        let method = self.method_name();
        if method == "grid4" {
            self.check_grid4(dimension)?;
        }
        if let Some(p) = self.population {
            if matches!(method, "nelder-mead" | "hybrid") {
                return Err(run_error(format!(
                    "--population does not apply to {method} (it sets its own)"
                )));
            }
            if !POPULATION_RANGE.contains(&p) {
                return Err(run_error(format!(
                    "--population {p} is out of range: allowed [{}, {}]",
                    POPULATION_RANGE.start(),
                    POPULATION_RANGE.end()
                )));
            }
        }
        for (flag, given) in [
            ("--budget", self.budget),
            ("--generations", self.generations),
        ] {
            if given == Some(0) {
                return Err(run_error(format!("{flag} 0 is out of range: allowed >= 1")));
            }
        }
        // An evaluation budget below the first generation's evaluations would stop before any
        // generation is told (grid4's rounds are checked above).
        if let (Some(max), false) = (self.budget, method == "grid4") {
            let m = self.method()?;
            if m.validate(dimension).is_ok() {
                let first = m.max_next_evaluations(&m.init(dimension, self.seed()));
                if max < first {
                    return Err(run_error(format!(
                        "--budget {max} is below the {first} evaluations of {method}'s first \
                         generation: allowed >= {first}"
                    )));
                }
            }
        }
        Ok(())
    }

    fn check_grid4(&self, dimension: usize) -> Result<()> {
        if dimension > GRID4_MAX_GENES {
            return Err(run_error(format!(
                "--method grid4 over {dimension} genes: 4^{dimension} evaluations a round; \
                 allowed at most {GRID4_MAX_GENES} genes"
            )));
        }
        if self.population.is_some() {
            return Err(run_error(
                "--population does not apply to grid4 (a round is every 4^d combination)".into(),
            ));
        }
        let per_round = 4u64.pow(dimension as u32);
        let rounds = self.generations.unwrap_or(GRID4_DEFAULT_ROUNDS);
        if let Some(max) = self.budget {
            let need = per_round.saturating_mul(rounds);
            if self.generations.is_some() && need > max {
                return Err(run_error(format!(
                    "--method grid4 over {dimension} genes: {rounds} rounds x 4^{dimension} = \
                     {need} evaluations exceed --max-evaluations {max}"
                )));
            }
            if per_round > max {
                return Err(run_error(format!(
                    "--method grid4 over {dimension} genes: one round is 4^{dimension} = \
                     {per_round} evaluations, above --max-evaluations {max}"
                )));
            }
        }
        Ok(())
    }
}

impl RunKey {
    /// Reads `run.json` at `path`.
    pub fn load(path: &Path) -> Result<RunKey> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| run_error(format!("--resume: reading {}: {e}", path.display())))?;
        serde_json::from_str(&text)
            .map_err(|e| run_error(format!("--resume: {} is corrupt: {e}", path.display())))
    }

    /// Writes `run.json` at `path`.
    pub fn save(&self, path: &Path) -> Result<()> {
        let text =
            serde_json::to_string_pretty(self).map_err(|e| run_error(format!("run.json: {e}")))?;
        std::fs::write(path, text).map_err(|e| OptimizeError::Io {
            path: path.display().to_string(),
            message: e.to_string(),
        })
    }
}
