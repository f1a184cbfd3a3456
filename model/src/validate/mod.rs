//! Validation: the engine against the closed forms of `docs/physics.md`, side by side
//! (`polyroll validate`).
//!
//! Every case builds an ordinary robot [`Config`] (rerunnable with `polyroll simulate`), runs
//! it in the engine at a given step size and compares what the rollouts show with a closed form
//! evaluated once. Where the quantity is a threshold (the tip-onset amplitude, the smallest
//! roll-over spin, the smallest slope for continuous rolling) it is found by [bisection](bisect()) on
//! the simulated outcome. The families, in the order they run:
//!
//! | family | file | compares |
//! |---|---|---|
//! | `static_tip` | `static_tip.rs` | mass offset at which the back edge lifts vs p_x* = e_x M / m_m (1 %) |
//! | `tip_onset` | `tip_onset.rs` | resonant oscillation amplitude at which an edge lifts vs A_f (2 %); slides or tips first around mu* |
//! | `incline` | `incline.rs` | stick / slide / tip over slopes and mu; sliding acceleration (1 %); creep while sticking |
//! | `rolling_polygon` | `rolling_polygon.rs` | rimless-wheel steady speed and impact ratio (2 %); smallest slope (± 0.3 deg) |
//! | `energy_barrier` | `energy_barrier.rs` | smallest spin about an edge that rolls a prism over (2 %) |
//! | `suspension_frequency` | `suspension_frequency.rs` | natural frequency of the moving mass, frame held and free (0.5 %) |
//!
//! Shared: [`closed_form`] (the formulas), [`scenes`] (the configurations), [`probe`] (what is
//! measured in a state), [`bisect`](mod@bisect), [`report`] (the table, JSON and CSV) and [`plot`] (the data
//! of one figure per family: analytic curves and simulated points; drawing is the CLI's).
//!
//! ```no_run
//! use polyroll_model::validate::{self, Level, Options};
//! let options = Options { steps: vec![1e-3], filters: vec!["static_tip".into()], level: Level::Quick };
//! let report = validate::run(&options, |_, _, _| {}).unwrap();
//! assert_eq!(report.failed, 0);
//! ```

pub mod bisect;
pub mod closed_form;
mod energy_barrier;
mod incline;
pub mod plot;
pub mod probe;
pub mod report;
mod rolling_polygon;
pub mod scenes;
mod static_tip;
mod suspension_frequency;
mod tip_onset;

pub use bisect::{Bisection, bisect};
pub use report::{CaseResult, Check, Report, Tolerance, ToleranceKind, Value};

use crate::config::Config;
use crate::error::ModelError;
use crate::robot::Robot;
use serde::Serialize;
use std::time::Instant;

/// The six families of cases.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// The moving mass moved slowly sideways in a resting frame.
    StaticTip,
    /// The resonant oscillation's amplitude at which the frame starts to tip; friction at onset.
    TipOnset,
    /// A frame at rest on an incline: stick, slide or tip.
    Incline,
    /// A passive prism rolling down a slope (the rimless wheel).
    RollingPolygon,
    /// The spin needed to roll a prism over an edge.
    EnergyBarrier,
    /// Natural frequency of the moving mass on its spring.
    SuspensionFrequency,
}

impl Family {
    /// Every family, in the order they run.
    pub const ALL: [Family; 6] = [
        Family::StaticTip,
        Family::TipOnset,
        Family::Incline,
        Family::RollingPolygon,
        Family::EnergyBarrier,
        Family::SuspensionFrequency,
    ];

    /// The name that starts each of its case names.
    pub fn name(&self) -> &'static str {
        match self {
            Family::StaticTip => "static_tip",
            Family::TipOnset => "tip_onset",
            Family::Incline => "incline",
            Family::RollingPolygon => "rolling_polygon",
            Family::EnergyBarrier => "energy_barrier",
            Family::SuspensionFrequency => "suspension_frequency",
        }
    }

    /// A one-line description.
    pub fn title(&self) -> &'static str {
        match self {
            Family::StaticTip => {
                "Static tip: the mass held at p tips the frame iff p_x > e_x M / m_m"
            }
            Family::TipOnset => "Tip onset under the resonant oscillation q_x = A cos wt",
            Family::Incline => "A frame at rest on an incline: stick, slide or tip",
            Family::RollingPolygon => "Rolling polygon: the rimless wheel down a slope",
            Family::EnergyBarrier => "Energy barrier: the smallest spin that rolls a prism over",
            Family::SuspensionFrequency => "Suspension: natural frequency of the moving mass",
        }
    }

    fn cases(&self, level: Level) -> Result<Vec<Case>, ModelError> {
        match self {
            Family::StaticTip => static_tip::cases(level),
            Family::TipOnset => tip_onset::cases(level),
            Family::Incline => incline::cases(level),
            Family::RollingPolygon => rolling_polygon::cases(level),
            Family::EnergyBarrier => energy_barrier::cases(level),
            Family::SuspensionFrequency => suspension_frequency::cases(level),
        }
    }
}

/// How much to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Level {
    /// A reduced set with fewer bisection steps (under 30 s in release): the test suite's.
    Quick,
    /// Every case (under 5 minutes in release).
    Full,
}

/// The step sizes of the full run when none is given: 1 ms and 1/60 s.
pub const DEFAULT_STEPS: [f64; 2] = [1e-3, 1.0 / 60.0];

/// The step sizes of the quick run when none is given: 1 ms, where every case must pass.
pub const QUICK_STEPS: [f64; 1] = [1e-3];

/// What a case's rollouts need: the step size and the level, and a count of rollouts.
#[derive(Debug)]
pub struct Context {
    /// Time step h, in s.
    pub dt: f64,
    /// Quick or full.
    pub level: Level,
    rollouts: usize,
    solver: SolverRecord,
}

/// What the contact solves of a case's rollouts reported.
#[derive(Debug, Clone, Copy, Default)]
struct SolverRecord {
    not_converged_steps: u64,
    max_cone_violation: f64,
    max_complementarity: f64,
}

impl Context {
    /// The robot of `config` at this step size (counted as one rollout).
    pub fn robot(&mut self, config: &Config) -> Result<Robot, ModelError> {
        let mut c = config.clone();
        c.sim.dt = self.dt;
        self.rollouts += 1;
        Robot::build(&c)
    }

    /// One step of `dt` of `world`, its solver statistics recorded for the case's row.
    pub fn step(
        &mut self,
        world: &mut polyroll_engine::World,
    ) -> Result<polyroll_engine::StepStats, ModelError> {
        let stats = *world.step(self.dt)?;
        let r = &mut self.solver;
        r.not_converged_steps += u64::from(stats.not_converged > 0);
        r.max_cone_violation = r.max_cone_violation.max(stats.max_cone_violation);
        r.max_complementarity = r.max_complementarity.max(stats.max_complementarity);
        Ok(stats)
    }

    /// Steps of `dt` that cover `duration` s (a quotient within 1e-9 of an integer counts as
    /// that integer: 1 s at 1/60 s is 60 steps).
    pub fn steps(&self, duration: f64) -> usize {
        (duration / self.dt - 1e-9).ceil().max(0.0) as usize
    }
}

type Runner = Box<dyn Fn(&mut Context) -> Result<Vec<Check>, ModelError> + Send + Sync>;

/// One case: a named scene, its parameters, and the rollouts that measure it.
pub struct Case {
    /// The name, starting with its family's (`energy_barrier/hexagon`).
    pub name: String,
    /// Its family.
    pub family: Family,
    /// Its parameters (SI units), for the JSON.
    pub parameters: serde_json::Value,
    /// Its scene, when it is one configuration (with what the case varies at its analytic
    /// value; `parameters.varies` names it).
    pub config: Option<Config>,
    runner: Runner,
}

impl std::fmt::Debug for Case {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Case")
            .field("name", &self.name)
            .field("family", &self.family)
            .finish_non_exhaustive()
    }
}

impl Case {
    fn new(
        family: Family,
        name: impl AsRef<str>,
        parameters: serde_json::Value,
        config: Option<Config>,
        runner: impl Fn(&mut Context) -> Result<Vec<Check>, ModelError> + Send + Sync + 'static,
    ) -> Self {
        Self {
            name: format!("{}/{}", family.name(), name.as_ref()),
            family,
            parameters,
            config,
            runner: Box::new(runner),
        }
    }

    /// Runs the case at step `dt`: one row per check, or one failing row if a rollout failed.
    pub fn run(&self, dt: f64, level: Level) -> Vec<CaseResult> {
        let mut ctx = Context {
            dt,
            level,
            rollouts: 0,
            solver: SolverRecord::default(),
        };
        let start = Instant::now();
        let checks = (self.runner)(&mut ctx);
        let wall = start.elapsed().as_secs_f64();
        let config = self.config.as_ref().map(|c| scenes::toml_at(c, dt));
        let row = |check: Check| {
            let pass = check.tolerance.accepts(&check.analytic, &check.simulated);
            let (rel, abs) = match (&check.analytic, &check.simulated) {
                (Value::Number(a), Value::Number(s)) => {
                    let d = (s - a).abs();
                    (if *a != 0.0 { Some(d / a.abs()) } else { None }, Some(d))
                }
                _ => (None, None),
            };
            let note = match (check.tolerance.reason.clone(), check.note.clone()) {
                (Some(r), Some(n)) => Some(format!("{r}; {n}")),
                (r, n) => r.or(n),
            };
            CaseResult {
                name: self.name.clone(),
                family: self.family.name().into(),
                dt,
                quantity: check.quantity,
                unit: check.unit,
                analytic: check.analytic,
                simulated: check.simulated,
                rel_error: rel,
                abs_error: abs,
                tolerance: check.tolerance.value,
                tolerance_kind: check.tolerance.kind,
                pass,
                note,
                parameters: self.parameters.clone(),
                config: config.clone(),
                rollouts: ctx.rollouts,
                solver_not_converged_steps: ctx.solver.not_converged_steps,
                max_cone_violation: ctx.solver.max_cone_violation,
                max_complementarity: ctx.solver.max_complementarity,
                wall_time_s: wall,
                plot: check.plot,
            }
        };
        match checks {
            Ok(checks) => checks.into_iter().map(row).collect(),
            Err(e) => vec![row(
                Check::outcome("rollouts", "complete", "error").noted(e.to_string())
            )],
        }
    }
}

/// Every case of `level`, family by family.
pub fn cases(level: Level) -> Result<Vec<Case>, ModelError> {
    let mut all = Vec::new();
    for f in Family::ALL {
        all.extend(f.cases(level)?);
    }
    Ok(all)
}

/// The cases of `level` whose names start with one of `filters` (all of them if `filters` is
/// empty). A filter that matches no case is an error listing the families.
pub fn select(level: Level, filters: &[String]) -> Result<Vec<Case>, ModelError> {
    let all = cases(level)?;
    if filters.is_empty() {
        return Ok(all);
    }
    for f in filters {
        if !all.iter().any(|c| c.name.starts_with(f.as_str())) {
            let families: Vec<&str> = Family::ALL.iter().map(|f| f.name()).collect();
            return Err(ModelError::Config(format!(
                "--case {f:?} matches no case{}: give a family ({}) or the start of a case \
                 name (`polyroll validate --list{}`)",
                if level == Level::Quick {
                    " of the quick set"
                } else {
                    ""
                },
                families.join(", "),
                if level == Level::Quick {
                    " --quick"
                } else {
                    ""
                },
            )));
        }
    }
    Ok(all
        .into_iter()
        .filter(|c| filters.iter().any(|f| c.name.starts_with(f.as_str())))
        .collect())
}

/// What to run.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Step sizes, s (each in [1e-5, 0.05]); empty = [`DEFAULT_STEPS`] ([`QUICK_STEPS`] for
    /// the quick level).
    pub steps: Vec<f64>,
    /// Case-name prefixes; empty = every case.
    pub filters: Vec<String>,
    /// Quick or full.
    pub level: Level,
}

/// Runs the selected cases at every step size (step sizes outermost), calling `progress` after
/// each case with the case, the step and its rows.
pub fn run(
    options: &Options,
    mut progress: impl FnMut(&Case, f64, &[CaseResult]),
) -> Result<Report, ModelError> {
    let steps: Vec<f64> = match (options.steps.is_empty(), options.level) {
        (false, _) => options.steps.clone(),
        (true, Level::Quick) => QUICK_STEPS.to_vec(),
        (true, Level::Full) => DEFAULT_STEPS.to_vec(),
    };
    for dt in &steps {
        crate::error::check_range("--dt", *dt, 1e-5, 0.05, "s")?;
    }
    let selected = select(options.level, &options.filters)?;
    let start = Instant::now();
    let mut rows = Vec::new();
    for dt in steps {
        for case in &selected {
            let r = case.run(dt, options.level);
            progress(case, dt, &r);
            rows.extend(r);
        }
    }
    Ok(Report::new(rows, start.elapsed().as_secs_f64()))
}

/// "1 ms", "1/60 s" or "{dt} s".
pub fn step_label(dt: f64) -> String {
    if (dt - 1.0 / 60.0).abs() < 1e-12 {
        "1/60 s".into()
    } else if (dt - 1.0 / 120.0).abs() < 1e-12 {
        "1/120 s".into()
    } else if dt < 0.1 && ((dt * 1e3).round() - dt * 1e3).abs() < 1e-9 {
        format!("{} ms", (dt * 1e3).round())
    } else {
        format!("{dt} s")
    }
}
