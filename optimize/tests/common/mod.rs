//! Objectives and method sets shared by the determinism and resume tests.
#![allow(dead_code)]

use polyroll_optimize::test_functions::Sphere;
use polyroll_optimize::{
    CmaesParams, FgaParams, GaParams, GlobalMethod, Grid4Params, HybridParams, LocalMethod, Method,
    NelderMeadParams, Objective, Selection,
};

/// Sphere in `d` genes with seeded noise (so the per-individual seeds matter) and failures of
/// every kind in corners of the box (so the failure accounting is exercised): `Err` for
/// g_0 < 0.04, NaN for g_0 > 0.97, a panic for g_1 > 0.985 (message contains "deliberate").
pub struct NoisyFailingSphere {
    sphere: Sphere,
}

impl NoisyFailingSphere {
    pub fn new(d: usize) -> Self {
        Self {
            sphere: Sphere::new(d).unwrap(),
        }
    }
}

impl Objective for NoisyFailingSphere {
    fn dimension(&self) -> usize {
        self.sphere.dimension()
    }
    fn evaluate(&self, genes: &[f64], rng_seed: u64) -> Result<f64, String> {
        if genes[0] < 0.04 {
            return Err(format!("deliberate error at g0 = {}", genes[0]));
        }
        if genes[0] > 0.97 {
            return Ok(f64::NAN);
        }
        if genes[1] > 0.985 {
            panic!("deliberate panic at g1 = {}", genes[1]);
        }
        let noise = (rng_seed >> 11) as f64 / (1u64 << 53) as f64;
        Ok(self.sphere.evaluate(genes, rng_seed)? + 1e-3 * noise)
    }
}

/// Silences the panic hook for the deliberate panics above, keeping every other message.
pub fn quiet_deliberate_panics() {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        let text = info
            .payload()
            .downcast_ref::<String>()
            .cloned()
            .or_else(|| info.payload().downcast_ref::<&str>().map(|s| s.to_string()))
            .unwrap_or_default();
        if !text.contains("deliberate") {
            previous(info);
        }
    }));
}

/// Every method, small enough to run many generations quickly, with restarts made frequent
/// (loose tolerances) so that resuming across a restart is exercised.
pub fn all_methods() -> Vec<(&'static str, Method)> {
    let small_ga = GaParams {
        start_population: 30,
        child_population: 20,
        breeders: 8,
        ..GaParams::report()
    };
    let small_fga = FgaParams {
        population: 16,
        ..FgaParams::default()
    };
    vec![
        ("ga", Method::Ga(small_ga.clone())),
        (
            "ga-listing-quirk",
            Method::Ga(GaParams {
                parents: polyroll_optimize::ParentPool::CurrentPopulationRows,
                ..small_ga.clone()
            }),
        ),
        ("fga", Method::Fga(small_fga.clone())),
        (
            "fga-roulette",
            Method::Fga(FgaParams {
                selection: Selection::Roulette,
                elites: 0,
                ..small_fga.clone()
            }),
        ),
        (
            "cmaes",
            Method::Cmaes(CmaesParams {
                tol_x: 0.02,
                ..CmaesParams::default()
            }),
        ),
        (
            "nelder-mead",
            Method::NelderMead(NelderMeadParams {
                x_tol: 0.01,
                f_tol: 0.01,
                ..NelderMeadParams::default()
            }),
        ),
        (
            "hybrid-ga-nm",
            Method::Hybrid(HybridParams {
                global: GlobalMethod::Ga(small_ga),
                global_generations: Some(4),
                global_evaluations: None,
                local: LocalMethod::NelderMead(NelderMeadParams::default()),
            }),
        ),
        (
            "hybrid-fga-cmaes",
            Method::Hybrid(HybridParams {
                global: GlobalMethod::Fga(small_fga),
                global_generations: None,
                global_evaluations: Some(64),
                local: LocalMethod::Cmaes(CmaesParams {
                    sigma0: 0.05,
                    tol_x: 0.01,
                    ..CmaesParams::default()
                }),
            }),
        ),
        ("grid4", Method::Grid4(Grid4Params::default())),
    ]
}
