//! The `sim` and `robust` objectives: the project's rolling fitness of a rollout (net faces per
//! minute forward, times one minus the slip ratio, minus 5 per hop above 1 cm per minute; -20
//! if the mass leaves the frame), for one configuration or as the worst case over the
//! `[robust]` scenarios (every friction x step x moving-mass scale x frame-mass scale).

use super::genes::ConfigGene;
use crate::objective::Objective;
use polyroll_model::config::{MassValue, RobustConfig};
use polyroll_model::{Config, Robot, rollout};

/// How a rollout is scored.
#[derive(Debug, Clone, PartialEq)]
pub enum SimScore {
    /// One rollout of the configuration as it is.
    Nominal,
    /// The worst fitness over every scenario.
    Robust(RobustConfig),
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

    /// The genes.
    pub fn genes(&self) -> &[ConfigGene] {
        &self.genes
    }

    /// The configuration for `genes` (in [0, 1]), validated.
    pub fn config(&self, genes: &[f64]) -> Result<Config, String> {
        let mut c = self.base.clone();
        for (g, x) in self.genes.iter().zip(genes) {
            g.apply(&mut c, g.lo + (g.hi - g.lo) * x)?;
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

impl Objective for SimObjective {
    fn dimension(&self) -> usize {
        self.genes.len()
    }

    fn evaluate(&self, genes: &[f64], _rng_seed: u64) -> Result<f64, String> {
        let config = self.config(genes)?;
        match &self.score {
            SimScore::Nominal => Self::fitness(&config),
            SimScore::Robust(r) => {
                let mut worst = f64::INFINITY;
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
                                worst = worst.min(Self::fitness(&c)?);
                            }
                        }
                    }
                }
                Ok(worst)
            }
        }
    }
}
