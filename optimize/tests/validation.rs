//! Bad input is an error naming the field, its value and the allowed range — never a panic.

use polyroll_optimize::test_functions::Sphere;
use polyroll_optimize::{
    Bounds, Budget, Checkpoint, CmaesParams, FgaParams, FnObjective, GaParams, GeneSpec,
    HybridParams, LocalMethod, Method, NelderMeadParams, Objective, OptimizeError, Optimizer,
    RunSettings, Selection, optimize,
};

fn settings() -> RunSettings {
    RunSettings::new(1, Budget::generations(3))
}

/// The error of building a run of `method` on a 3-D sphere, as text.
fn error_of(method: Method) -> String {
    let sphere = Sphere::new(3).unwrap();
    match Optimizer::new(&sphere, method, settings()) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    }
}

fn assert_names(message: &str, parts: &[&str]) {
    for part in parts {
        assert!(message.contains(part), "{message:?} lacks {part:?}");
    }
}

#[test]
fn report_ga_parameters() {
    let e = error_of(Method::Ga(GaParams {
        breeders: 300,
        ..GaParams::report()
    }));
    assert_names(
        &e,
        &[
            "ga.breeders",
            "300",
            "[1, min(start_population, child_population) = 200]",
        ],
    );
    let e = error_of(Method::Ga(GaParams {
        mutation_factor: 1.5,
        ..GaParams::report()
    }));
    assert_names(&e, &["ga.mutation_factor", "1.5", "[0, 1]"]);
    let e = error_of(Method::Ga(GaParams {
        child_population: 0,
        ..GaParams::report()
    }));
    assert_names(&e, &["ga.child_population", "0"]);
}

#[test]
fn fga_parameters() {
    let bad = |p: FgaParams| error_of(Method::Fga(p));
    let d = FgaParams::default();
    assert_names(
        &bad(FgaParams {
            mutation_rate: -0.1,
            ..d.clone()
        }),
        &["fga.mutation_rate", "-0.1", "[0, 1]"],
    );
    assert_names(
        &bad(FgaParams {
            mutation_width: 0.0,
            ..d.clone()
        }),
        &["fga.mutation_width", "0", "(0, 0.5]"],
    );
    assert_names(
        &bad(FgaParams {
            elites: 100,
            ..d.clone()
        }),
        &["fga.elites", "100", "[0, population - 1 = 99]"],
    );
    assert_names(
        &bad(FgaParams {
            selection: Selection::Tournament { size: 0 },
            ..d.clone()
        }),
        &["fga.selection.size", "0"],
    );
    assert_names(
        &bad(FgaParams { population: 1, ..d }),
        &["fga.population", "1"],
    );
}

#[test]
fn cmaes_parameters() {
    let bad = |p: CmaesParams| error_of(Method::Cmaes(p));
    let d = CmaesParams::default();
    assert_names(
        &bad(CmaesParams {
            sigma0: 0.0,
            ..d.clone()
        }),
        &["cmaes.sigma0", "(0, 1]"],
    );
    assert_names(
        &bad(CmaesParams {
            sigma0: f64::NAN,
            ..d.clone()
        }),
        &["cmaes.sigma0", "NaN"],
    );
    assert_names(
        &bad(CmaesParams {
            population: Some(1),
            ..d.clone()
        }),
        &["cmaes.population", "1"],
    );
    assert_names(
        &bad(CmaesParams {
            initial_mean: Some(vec![0.5, 0.5]),
            ..d.clone()
        }),
        &["cmaes.initial_mean", "expected 3", "got 2"],
    );
    assert_names(
        &bad(CmaesParams {
            initial_mean: Some(vec![0.5, 1.5, 0.5]),
            ..d.clone()
        }),
        &["cmaes.initial_mean[1]", "1.5", "[0, 1]"],
    );
    assert_names(
        &bad(CmaesParams { tol_x: -1.0, ..d }),
        &["cmaes.tol_x", "-1"],
    );
}

#[test]
fn nelder_mead_parameters() {
    let bad = |p: NelderMeadParams| error_of(Method::NelderMead(p));
    let d = NelderMeadParams::default();
    assert_names(
        &bad(NelderMeadParams {
            initial_step: 0.7,
            ..d.clone()
        }),
        &["nelder_mead.initial_step", "0.7", "(0, 0.5]"],
    );
    assert_names(
        &bad(NelderMeadParams {
            initial_point: Some(vec![0.1, f64::NAN, 0.1]),
            ..d.clone()
        }),
        &["nelder_mead.initial_point[1]", "NaN"],
    );
    assert_names(
        &bad(NelderMeadParams {
            f_tol: f64::INFINITY,
            ..d
        }),
        &["nelder_mead.f_tol", "inf"],
    );
}

#[test]
fn hybrid_parameters() {
    let e = error_of(Method::Hybrid(HybridParams {
        global_generations: None,
        global_evaluations: None,
        ..HybridParams::default()
    }));
    assert_names(&e, &["hybrid", "global_generations or global_evaluations"]);
    let e = error_of(Method::Hybrid(HybridParams {
        global_evaluations: Some(10),
        ..HybridParams::default()
    }));
    assert_names(&e, &["hybrid.global_evaluations", "10", ">= 200"]);
    let e = error_of(Method::Hybrid(HybridParams {
        local: LocalMethod::NelderMead(NelderMeadParams {
            initial_point: Some(vec![0.5; 3]),
            ..NelderMeadParams::default()
        }),
        ..HybridParams::default()
    }));
    assert_names(&e, &["hybrid.local.initial_point", "must be unset"]);
}

#[test]
fn budgets_and_settings() {
    let sphere = Sphere::new(3).unwrap();
    let method = || Method::Ga(GaParams::report());
    let build = |s: RunSettings| {
        Optimizer::new(&sphere, method(), s)
            .err()
            .unwrap()
            .to_string()
    };
    let none = Budget {
        max_evaluations: None,
        max_generations: None,
        target_fitness: None,
    };
    assert_names(
        &build(RunSettings::new(1, none)),
        &["budget", "max_evaluations or max_generations"],
    );
    assert_names(
        &build(RunSettings::new(1, Budget::generations(0))),
        &["budget.max_generations", "0"],
    );
    assert_names(
        &build(RunSettings::new(1, Budget::evaluations(150))),
        &["budget.max_evaluations", "150", ">= 200"],
    );
    assert_names(
        &build(settings().with_penalty(f64::NEG_INFINITY)),
        &["failure_penalty", "-inf", "finite"],
    );
    assert_names(
        &build(RunSettings::new(
            1,
            Budget::generations(3).with_target(f64::NAN),
        )),
        &["budget.target_fitness", "NaN"],
    );
}

#[test]
fn objectives_of_the_wrong_dimension() {
    let empty = FnObjective::new(0, |_: &[f64], _| Ok(0.0));
    let e = optimize(&empty, Method::Ga(GaParams::report()), settings()).unwrap_err();
    assert_names(&e.to_string(), &["objective.dimension()", "0", ">= 1"]);

    let three = Sphere::new(3).unwrap();
    let four = Sphere::new(4).unwrap();
    let mut run = Optimizer::new(&three, Method::Ga(GaParams::report()), settings()).unwrap();
    let e = run.step(&four).unwrap_err();
    assert_eq!(
        e,
        OptimizeError::DimensionMismatch {
            what: "objective.dimension()".into(),
            expected: 3,
            got: 4
        }
    );
}

#[test]
fn bad_checkpoints() {
    let sphere = Sphere::new(3).unwrap();
    let mut run = Optimizer::new(&sphere, Method::Ga(GaParams::report()), settings()).unwrap();
    run.step(&sphere).unwrap();
    let good = run.checkpoint();
    let resume_err = |c: Checkpoint| Optimizer::from_checkpoint(c).err().unwrap().to_string();

    assert_names(
        &Checkpoint::from_json("{not json").unwrap_err().to_string(),
        &["checkpoint"],
    );

    let mut c = good.clone();
    c.format = 99;
    assert_names(&resume_err(c), &["format 99"]);

    let mut c = good.clone();
    c.method = Method::Cmaes(CmaesParams::default());
    assert_names(&resume_err(c), &["does not belong to method \"cmaes\""]);

    let mut c = good.clone();
    c.dimension = 4;
    assert_names(&resume_err(c), &["ga.population[0]", "expected 4"]);

    let mut c = good.clone();
    if let polyroll_optimize::MethodState::Ga(s) = &mut c.state {
        s.population[2][1] = 1.7;
    }
    assert_names(&resume_err(c), &["ga.population[2][1]", "1.7"]);

    let mut c = good.clone();
    c.history.clear();
    assert_names(&resume_err(c), &["0 history records for 1 generations"]);

    let mut c = good;
    c.settings.failure_penalty = f64::NAN;
    assert_names(&resume_err(c), &["failure_penalty"]);
}

#[test]
fn bad_bounds() {
    let err = |genes: Vec<GeneSpec>| Bounds::new(genes).unwrap_err().to_string();
    assert_names(&err(vec![]), &["genes", "at least one gene"]);
    assert_names(
        &err(vec![GeneSpec::new("omega", 12.0, 10.0, "rad/s")]),
        &["genes[0].hi (omega)", "10", ">= lo = 12"],
    );
    assert_names(
        &err(vec![GeneSpec::new("", 0.0, 1.0, "m")]),
        &["genes[0].name"],
    );
    assert_names(
        &err(vec![GeneSpec::new("r1", f64::NAN, 1.0, "m")]),
        &["genes[0].lo (r1)", "NaN"],
    );
    assert_names(
        &err(vec![
            GeneSpec::new("r1", 0.0, 1.0, "m"),
            GeneSpec::new("r1", 0.0, 2.0, "m"),
        ]),
        &["genes[1].name", "unique", "genes[0]"],
    );
    let mut sides = GeneSpec::integer("n", 6, 10);
    sides.hi = 9.5;
    assert_names(
        &err(vec![sides]),
        &["genes[0].hi (n)", "9.5", "whole number"],
    );

    let bounds = Bounds::new(vec![GeneSpec::new("phi", 0.09, 0.2, "rad")]).unwrap();
    assert_names(
        &bounds.decode(&[1.2]).unwrap_err().to_string(),
        &["genome[0]", "1.2", "[0, 1]"],
    );
    assert_names(
        &bounds.decode(&[0.2, 0.3]).unwrap_err().to_string(),
        &["expected 1", "got 2"],
    );
    assert_names(
        &bounds.encode(&[0.3]).unwrap_err().to_string(),
        &["values[0] (phi)", "0.3", "[0.09, 0.2] rad"],
    );
}

#[test]
fn a_valid_objective_is_not_rejected() {
    // Sanity for the helpers above: the same calls with good values succeed.
    let sphere = Sphere::new(3).unwrap();
    assert_eq!(sphere.dimension(), 3);
    assert!(Optimizer::new(&sphere, Method::Fga(FgaParams::default()), settings()).is_ok());
}
