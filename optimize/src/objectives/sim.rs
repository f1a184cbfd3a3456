//! The `sim`, `robust` and `prototype` objectives: the project's rolling fitness of a rollout
//! (net faces per minute forward, times one minus the slip ratio, minus 5 per hop above 1 cm per
//! minute; -20 if the mass leaves the frame), for one configuration or as the worst case over
//! the `[robust]` scenarios (every friction x step x moving-mass scale x frame-mass scale); for
//! `prototype`, of the rollout with the servos in the loop (the schedule built from the drive,
//! executed by the servo model under the strings' load: `polyroll_hardware::cosim`), minus a
//! penalty for every limit the schedule exceeds.

use super::genes::ConfigGene;
use crate::objective::Objective;
use polyroll_hardware::servo::ServoSpec;
use polyroll_hardware::servo_model::ControlSettings;
use polyroll_hardware::{
    DrivePath, Feasibility, Schedule, ScheduleOptions, ScheduleRequest, ServoSettings,
    StringGeometry, StringMapping, co_simulate,
};
use polyroll_model::config::{MassValue, RobustConfig};
use polyroll_model::{Config, Robot, rollout};

/// How a rollout is scored.
#[derive(Debug, Clone, PartialEq)]
pub enum SimScore {
    /// One rollout of the configuration as it is.
    Nominal,
    /// The worst fitness over every scenario.
    Robust(RobustConfig),
    /// The worst fitness over every scenario of the rollout with the servos in the loop.
    Prototype(RobustConfig, PrototypeHardware),
}

/// The prototype's servos and schedule shape for the `prototype` score.
#[derive(Debug, Clone, PartialEq)]
pub struct PrototypeHardware {
    /// K, schedule steps per drive cycle (>= 2).
    pub steps_per_cycle: usize,
    /// The servo (its supply voltage sets the ceilings).
    pub servo: ServoSpec,
    /// String length to horn angle: the report's Eq. 13, or a pulley.
    pub mapping: StringMapping,
}

impl Default for PrototypeHardware {
    /// Four poses a cycle on AX-12+ servos at 11.1 V, strings mapped by Eq. 13.
    fn default() -> Self {
        Self {
            steps_per_cycle: 4,
            servo: ServoSpec::ax12(),
            mapping: StringMapping::ReportEq13,
        }
    }
}

impl PrototypeHardware {
    /// The hardware of `config`'s `[servos]` (servo, supply, pulley, poses per cycle), or the
    /// default (the prototype as built, four poses a cycle) without one.
    pub fn of(config: &Config) -> Result<Self, String> {
        if config.servos.is_none() {
            return Ok(Self::default());
        }
        let hw =
            ServoSettings::of(config, &ScheduleRequest::default()).map_err(|e| e.to_string())?;
        Ok(Self {
            steps_per_cycle: hw.steps_per_cycle,
            servo: hw.servo,
            mapping: hw.mapping,
        })
    }
}

/// Each limit is met with this margin: the speed, torque and travel a schedule needs are
/// compared with 90 % of what the servo and the mapping give.
pub const PROTOTYPE_MARGIN: f64 = 0.9;

/// Fitness lost per unit of relative excess over a limit (a schedule that needs 10 % more
/// speed than the margin allows loses 2, a tenth of a disqualified run's 20).
pub const PROTOTYPE_PENALTY: f64 = 20.0;

/// Drive samples per period when measuring the string travel a drive needs.
const TRAVEL_SAMPLES: usize = 256;

/// The `prototype` fitness of `config` (mass.suspension = "strings"): the co-simulated
/// rollout's fitness minus PROTOTYPE_PENALTY x the relative excess of the needed speed, the
/// horns' load torque and the string travel over PROTOTYPE_MARGIN of the servo's ceiling, its
/// recommended load (1/5 of stall) and the mapping's travel. A drive that has no schedule (its
/// travel beyond what the mapping holds, or any other reason `Schedule::build` refuses it)
/// scores -20 minus the larger of its travel penalty and PROTOTYPE_PENALTY.
pub fn prototype_fitness(config: &Config, hw: &PrototypeHardware) -> Result<f64, String> {
    let robot = Robot::build(config).map_err(|e| e.to_string())?;
    let geometry = StringGeometry::from_robot(&robot).map_err(|e| e.to_string())?;
    let path = DrivePath::from_robot(&robot).map_err(|e| e.to_string())?;
    let mut options = ScheduleOptions::new(geometry.string_count()).map_err(|e| e.to_string())?;
    options.steps_per_cycle = hw.steps_per_cycle;
    options.servo = hw.servo;
    options.mapping = hw.mapping;
    let excess = |need: f64, limit: f64| (need / (PROTOTYPE_MARGIN * limit) - 1.0).max(0.0);
    // String travel: the largest range of one anchor-to-exit length over a period.
    let n = geometry.string_count();
    let (mut lo, mut hi) = (vec![f64::INFINITY; n], vec![f64::NEG_INFINITY; n]);
    let mut lengths = vec![0.0; n];
    // Over the whole loop (a face sequence turns the path through N m cycles).
    let (period, samples) = (path.loop_period_s(), TRAVEL_SAMPLES * path.loop_cycles());
    for k in 0..samples {
        let t = path.start_time_s() + period * k as f64 / samples as f64;
        path.string_distances_m(&geometry, t, &mut lengths);
        for ((l, a), b) in lengths.iter().zip(&mut lo).zip(&mut hi) {
            *a = a.min(*l);
            *b = b.max(*l);
        }
    }
    let travel = lo.iter().zip(&hi).fold(0.0f64, |m, (a, b)| m.max(b - a));
    let travel_penalty = PROTOTYPE_PENALTY * excess(travel, options.mapping.string_range_m());
    let Ok(schedule) = Schedule::build(&geometry, &path, &options) else {
        return Ok(-20.0 - travel_penalty.max(PROTOTYPE_PENALTY));
    };
    let feasibility = Feasibility::of(&schedule);
    let speed = excess(
        feasibility.max_speed_units_needed,
        feasibility.speed_ceiling_units,
    );
    let run = co_simulate(
        &robot,
        &schedule,
        &hw.servo,
        ControlSettings::default(),
        None,
    )
    .map_err(|e| e.to_string())?;
    let torque = excess(run.max_load_torque_nm, hw.servo.recommended_max_load_nm());
    Ok(run.fitness - PROTOTYPE_PENALTY * (speed + torque) - travel_penalty)
}

/// Every scenario of `r` applied to `config`: each friction x step x moving-mass scale x
/// frame-mass scale, in that order.
pub fn scenarios(config: &Config, r: &RobustConfig) -> Vec<Config> {
    let mut out = Vec::new();
    for &mu in &r.friction {
        for &dt in &r.dt {
            for &ms in &r.moving_mass_scale {
                for &fs in &r.frame_mass_scale {
                    let mut c = config.clone();
                    c.ground.friction = mu;
                    c.sim.dt = dt;
                    if let Some(m) = c.mass.as_mut() {
                        m.mass *= ms;
                    }
                    if let MassValue::Kg(m) = &mut c.frame.mass {
                        *m *= fs;
                    }
                    out.push(c);
                }
            }
        }
    }
    out
}

/// A rollout objective over genes mapped onto configuration fields.
#[derive(Debug, Clone)]
pub struct SimObjective {
    base: Config,
    genes: Vec<ConfigGene>,
    score: SimScore,
}

impl SimObjective {
    /// `base` with `genes` applied; `score` nominal or robust.
    pub fn new(base: Config, genes: Vec<ConfigGene>, score: SimScore) -> Self {
        Self { base, genes, score }
    }

    /// The robot objective `kind` (`sim`, `robust` or `prototype`, as `polyroll optimize
    /// --objective` names them) of `base` over `genes` (`--genes` text; default the kind's
    /// default genes), checked: the genes against their fields' ranges, `prototype` against the
    /// suspension. The one constructor of the CLI and the Python module.
    pub fn for_kind(base: Config, kind: &str, genes: Option<&str>) -> Result<Self, String> {
        let genes = super::genes::genes_for(kind, genes)?;
        super::genes::check_genes(&base, &genes)?;
        let score = match kind {
            "sim" => SimScore::Nominal,
            "robust" => SimScore::Robust(base.robust.clone().unwrap_or_default()),
            "prototype" => {
                let suspension = base.mass.as_ref().map(|m| m.suspension.as_str());
                if suspension != Some("strings") {
                    return Err(format!(
                        "--objective prototype: mass.suspension is {:?}, it must be \"strings\" \
                         (the servos drive strings; try --preset prototype-icosahedron)",
                        suspension.unwrap_or("none")
                    ));
                }
                let reference = base
                    .drive
                    .as_ref()
                    .map_or("frame", |d| d.reference.as_str());
                if reference != "frame" && reference != "sequence" {
                    return Err(format!(
                        "--objective prototype: drive.reference is {reference:?}, it must be \
                         \"frame\" or \"sequence\" (the servos play one fixed loop: the \
                         prototype has no sensor to turn it face by face; try the robust \
                         objective)"
                    ));
                }
                SimScore::Prototype(
                    base.robust.clone().unwrap_or_default(),
                    PrototypeHardware::of(&base)?,
                )
            }
            other => {
                return Err(format!(
                    "--objective {other}: allowed sim, robust, prototype (analytic has no config)"
                ));
            }
        };
        Ok(Self::new(base, genes, score))
    }

    /// (config path, value in its unit) of each gene of `genes` (in [0, 1]).
    pub fn params(&self, genes: &[f64]) -> Vec<(String, f64)> {
        self.genes
            .iter()
            .zip(genes)
            .map(|(g, x)| (g.path.clone(), g.value(*x)))
            .collect()
    }

    /// The design the genes are applied to.
    pub fn base(&self) -> &Config {
        &self.base
    }

    /// The objective's name, as [`SimObjective::for_kind`] takes it.
    pub fn kind(&self) -> &'static str {
        match self.score {
            SimScore::Nominal => "sim",
            SimScore::Robust(_) => "robust",
            SimScore::Prototype(..) => "prototype",
        }
    }

    /// The genes.
    pub fn genes(&self) -> &[ConfigGene] {
        &self.genes
    }

    /// The configuration for `genes` (in [0, 1]), validated.
    pub fn config(&self, genes: &[f64]) -> Result<Config, String> {
        let mut c = self.base.clone();
        for (g, x) in self.genes.iter().zip(genes) {
            g.apply(&mut c, g.value(*x))?;
        }
        c.validate().map_err(|e| e.to_string())?;
        Ok(c)
    }

    fn fitness(config: &Config) -> Result<f64, String> {
        let robot = Robot::build(config).map_err(|e| e.to_string())?;
        let r = rollout::run(&robot, false).map_err(|e| e.to_string())?;
        Ok(r.summary.fitness)
    }
}

impl SimObjective {
    /// The conditions one evaluation rolls out: 1 for `sim`, one per `[robust]` scenario
    /// (the order of [`scenarios`]) otherwise. A distributed run evaluates each (genome,
    /// condition) on its own and folds them with [`SimObjective::fold`].
    pub fn conditions(&self) -> usize {
        match &self.score {
            SimScore::Nominal => 1,
            SimScore::Robust(r) | SimScore::Prototype(r, _) => {
                r.friction.len() * r.dt.len() * r.moving_mass_scale.len() * r.frame_mass_scale.len()
            }
        }
    }

    /// The fitness of `genes` under condition `k` (< [`SimObjective::conditions`]).
    pub fn evaluate_condition(&self, genes: &[f64], k: usize) -> Result<f64, String> {
        if k >= self.conditions() {
            return Err(format!(
                "condition {k} is out of range: allowed [0, {}]",
                self.conditions() - 1
            ));
        }
        let config = self.config(genes)?;
        match &self.score {
            SimScore::Nominal => Self::fitness(&config),
            SimScore::Robust(r) => Self::fitness(&scenarios(&config, r)[k]),
            SimScore::Prototype(r, hw) => prototype_fitness(&scenarios(&config, r)[k], hw),
        }
    }

    /// One evaluation's fitness from its conditions' in order: the one value for `sim`; for
    /// the worst-case scores the least (`f64::min`, so a NaN condition is passed over), or
    /// the first failure. Bit for bit what [`Objective::evaluate`] gives.
    pub fn fold(
        &self,
        conditions: impl IntoIterator<Item = Result<f64, String>>,
    ) -> Result<f64, String> {
        let mut conditions = conditions.into_iter();
        match self.score {
            SimScore::Nominal => conditions
                .next()
                .unwrap_or_else(|| Err("no condition evaluated".into())),
            _ => conditions.try_fold(f64::INFINITY, |worst, f| Ok(worst.min(f?))),
        }
    }
}

impl Objective for SimObjective {
    fn dimension(&self) -> usize {
        self.genes.len()
    }

    fn evaluate(&self, genes: &[f64], _rng_seed: u64) -> Result<f64, String> {
        let config = self.config(genes)?;
        match &self.score {
            SimScore::Nominal => self.fold([Self::fitness(&config)]),
            SimScore::Robust(r) => self.fold(scenarios(&config, r).iter().map(Self::fitness)),
            SimScore::Prototype(r, hw) => self.fold(
                scenarios(&config, r)
                    .iter()
                    .map(|c| prototype_fitness(c, hw)),
            ),
        }
    }
}
