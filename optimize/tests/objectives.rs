//! The robot objectives against independent values: the analytic objective against GNU Octave's
//! fitness of the report's listing (the fixture rows), the gene mapping against values decoded by
//! hand, and the robust objective against the worst of rollouts run one by one through the model.

use polyroll_model::config::MassValue;
use polyroll_model::presets::preset;
use polyroll_model::{Robot, rollout};
use polyroll_optimize::Objective;
use polyroll_optimize::objectives::{
    AnalyticObjective, GENE_PATHS, SimObjective, SimScore, parse_genes,
};

#[test]
fn the_analytic_objective_is_octaves_fitness_of_the_listing() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../model/tests/fixtures/seed_genes.csv"
    );
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let fitness = header.iter().position(|h| *h == "fitness").unwrap();
    let mut rows = 0;
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let got = AnalyticObjective.evaluate(&v[..12], 0).unwrap();
        let want = v[fitness];
        assert!(
            (got - want).abs() <= 1e-12 * want.abs().max(1.0),
            "genes {:?}: {got} vs Octave {want}",
            &v[..12]
        );
        rows += 1;
    }
    assert_eq!(rows, 24);
    assert!(AnalyticObjective.evaluate(&[0.5; 11], 0).is_err());
}

#[test]
fn each_gene_sets_its_field_to_lo_plus_span_times_the_gene() {
    let base = preset("octagon-rolling", &[]).unwrap();
    for (path, _) in GENE_PATHS {
        let (lo, hi) = match path {
            "ground.friction" => (0.2, 1.0),
            "frame.mass" | "mass.mass" => (0.4, 2.0),
            "mass.radius" => (0.02, 0.1),
            "frame.edge_length" => (0.25, 0.35),
            _ => (0.01, 0.05),
        };
        let genes = parse_genes(&format!("{path}={lo}:{hi}")).unwrap();
        // (The switch phase times the open-loop face sequence only.)
        let base = if path == "drive.switch_phase" {
            preset("octagon-rolling", &["drive.reference=\"sequence\"".into()]).unwrap()
        } else {
            base.clone()
        };
        let objective = SimObjective::new(base, genes, SimScore::Nominal);
        let c = objective.config(&[0.25]).unwrap();
        // By hand: lo + (hi - lo) * 0.25.
        let want = lo + (hi - lo) * 0.25;
        let got = match path {
            "drive.offset_x" => c.drive.as_ref().unwrap().offset[0],
            "drive.offset_z" => c.drive.as_ref().unwrap().offset[1],
            "drive.switch_phase" => c.drive.as_ref().unwrap().switch_phase,
            "frame.mass" => match c.frame.mass {
                MassValue::Kg(m) => m,
                _ => f64::NAN,
            },
            _ => c.value_at(path).unwrap(),
        };
        assert!((got - want).abs() < 1e-12, "{path}: {got} vs {want}");
    }
}

/// Per-servo genes set string K's trim (1-based), padding the list with zero trims; an index
/// out of 1..=64 or a design without strings is refused.
#[test]
fn per_servo_genes_set_one_strings_trim() {
    let base = preset("prototype-icosahedron", &[]).unwrap();
    let genes = parse_genes(
        "mass.strings.trim_amplitude.3=-0.01:0.01,mass.strings.trim_phase.3=-1:1,\
         mass.strings.trim_phase.5=0:2",
    )
    .unwrap();
    let objective = SimObjective::new(base, genes, SimScore::Nominal);
    let c = objective.config(&[0.75, 0.25, 0.5]).unwrap();
    let trims = &c.mass.as_ref().unwrap().strings.as_ref().unwrap().trims;
    assert_eq!(trims.len(), 5);
    assert!((trims[2][0] - 0.005).abs() < 1e-12 && (trims[2][1] + 0.5).abs() < 1e-12);
    assert_eq!(trims[4], [0.0, 1.0]);
    assert_eq!(trims[0], [0.0, 0.0]);
    assert!(parse_genes("mass.strings.trim_phase.0=0:1").is_err());
    assert!(parse_genes("mass.strings.trim_phase.65=0:1").is_err());
    let body = preset("octagon-rolling", &[]).unwrap();
    let genes = parse_genes("mass.strings.trim_phase.1=0:1").unwrap();
    let e = SimObjective::new(body, genes, SimScore::Nominal)
        .config(&[0.5])
        .unwrap_err();
    assert!(e.contains("needs [mass.strings]"), "{e}");
}

#[test]
fn the_robust_objective_is_the_worst_rollout_of_its_scenarios() {
    let base = preset(
        "octagon-rolling",
        &[
            "sim.duration=2".into(),
            "robust.friction=[0.4, 0.9]".into(),
            "robust.dt=[0.001, 0.004]".into(),
            "robust.frame_mass_scale=[0.9, 1.2]".into(),
        ],
    )
    .unwrap();
    let genes = parse_genes("drive.omega=8:11").unwrap();
    let robust = base.robust.clone().unwrap();
    let objective = SimObjective::new(base.clone(), genes, SimScore::Robust(robust));
    let got = objective.evaluate(&[0.5], 0).unwrap();
    // One by one, through the model: omega = 9.5, every (mu, h, frame mass scale).
    let mut worst = f64::INFINITY;
    let mut all = Vec::new();
    for mu in ["0.4", "0.9"] {
        for dt in ["0.001", "0.004"] {
            for scale in [0.9, 1.2] {
                let MassValue::Kg(m) = base.frame.mass else {
                    panic!("a mass in kg")
                };
                let c = preset(
                    "octagon-rolling",
                    &[
                        "sim.duration=2".into(),
                        "drive.omega=9.5".into(),
                        format!("ground.friction={mu}"),
                        format!("sim.dt={dt}"),
                        format!("frame.mass={:?}", m * scale),
                    ],
                )
                .unwrap();
                let f = rollout::run(&Robot::build(&c).unwrap(), false)
                    .unwrap()
                    .summary
                    .fitness;
                all.push(f);
                worst = worst.min(f);
            }
        }
    }
    assert_eq!(got, worst, "robust {got}, scenarios {all:?}");
    assert!(
        all.iter().any(|&f| f != worst),
        "the scenarios differ: {all:?}"
    );
}

/// A distributed run evaluates each (genome, condition) apart and folds them: the fold of the
/// conditions must be the objective's own evaluation, bit for bit, for every score, and a
/// condition that fails makes the evaluation fail with its message.
#[test]
fn conditions_evaluated_apart_fold_to_the_evaluation() {
    let base = preset("octagon-rolling", &["sim.duration=3".into()]).unwrap();
    for (kind, conditions) in [("sim", 1), ("robust", 8)] {
        let o = SimObjective::for_kind(base.clone(), kind, None).unwrap();
        assert_eq!(o.conditions(), conditions, "{kind}");
        assert_eq!(o.kind(), kind);
        for genes in [
            vec![0.5; o.dimension()],
            vec![0.2, 0.9, 0.1, 0.7, 0.4, 0.6, 0.3],
        ] {
            let apart: Vec<_> = (0..conditions)
                .map(|k| o.evaluate_condition(&genes, k))
                .collect();
            let folded = o.fold(apart.clone()).unwrap();
            assert_eq!(
                folded.to_bits(),
                o.evaluate(&genes, 0).unwrap().to_bits(),
                "{kind}"
            );
            // The worst case is the least condition, not (say) the first or the mean.
            let least = apart
                .iter()
                .map(|r| *r.as_ref().unwrap())
                .fold(f64::INFINITY, f64::min);
            assert_eq!(folded, least);
        }
        let e = o.evaluate_condition(&[0.5; 7], conditions).unwrap_err();
        assert!(e.contains("out of range"), "{e}");
    }
    let o = SimObjective::for_kind(base, "robust", None).unwrap();
    let failed = o.fold([Ok(1.0), Err("diverged".to_string()), Ok(-3.0)]);
    assert_eq!(failed, Err("diverged".to_string()));
    assert_eq!(o.fold([Ok(1.0), Ok(f64::NAN), Ok(-3.0)]), Ok(-3.0));
}
