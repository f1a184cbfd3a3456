//! The hardware sweep: each variant changes one thing, by the stated amount; the ideal-servo row
//! is the strings' own robust objective; a sweep runs each variant's search with the same
//! method and seed and writes one CSV row per variant.

use polyroll_model::presets::preset;
use polyroll_optimize::Objective;
use polyroll_optimize::hardware_sweep::{prototype_variants, rows_csv, sweep, variant_objective};
use polyroll_optimize::objectives::SimObjective;
use polyroll_optimize::{Budget, CmaesParams, Method, RunSettings};

#[test]
fn each_variant_changes_one_thing() {
    let base = preset("prototype-icosahedron", &[]).unwrap();
    let m = base.mass.clone().unwrap();
    let k = m.strings.clone().unwrap().spring_stiffness;
    let v = prototype_variants(k, m.mass).unwrap();
    let names: Vec<&str> = v.iter().map(|x| x.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "as-built",
            "pulley-25mm",
            "pulley-35mm",
            "pulley-50mm",
            "12V",
            "springs-x2",
            "springs-x0.5",
            "mass-0.8",
            "ax18a",
            "mx28",
            "ideal-servos"
        ]
    );
    let as_built = v[0].hardware.clone().unwrap();
    for x in &v[1..10] {
        let hw = x.hardware.clone().unwrap();
        let changed = [
            hw.servo != as_built.servo,
            hw.mapping != as_built.mapping,
            !x.overrides.is_empty(),
        ];
        assert_eq!(changed.iter().filter(|c| **c).count(), 1, "{}", x.name);
    }
    let springs = variant_objective(&base, &v[5]).unwrap();
    let s = springs
        .config(&[0.5; 6])
        .unwrap()
        .mass
        .unwrap()
        .strings
        .unwrap();
    assert!((s.spring_stiffness - 2.0 * k).abs() < 1e-9);
    let lighter = variant_objective(&base, &v[7]).unwrap();
    assert!((lighter.config(&[0.5; 6]).unwrap().mass.unwrap().mass - 0.8 * m.mass).abs() < 1e-12);
    assert_eq!(
        v[4].hardware.clone().unwrap().servo.supply_voltage_v(),
        12.0
    );
    // Ideal servos: the robust objective of the same strings design over the same genes.
    assert!(v[10].hardware.is_none());
    let short = preset("prototype-icosahedron", &["sim.duration=0.5".into()]).unwrap();
    let ideal = variant_objective(&short, &v[10]).unwrap();
    let genes = [0.3, 0.6, 0.4, 0.5, 0.5, 0.5];
    let want = SimObjective::for_kind(
        short,
        "robust",
        Some(
            "drive.omega=4:15,drive.r1=0:0.04,drive.r2=-0.04:0.04,drive.phi=-0.8:0.8,\
             drive.offset_x=-0.03:0.03,drive.offset_z=-0.03:0.03",
        ),
    )
    .unwrap()
    .evaluate(&genes, 0);
    assert_eq!(ideal.evaluate(&genes, 0), want);
}

#[test]
fn a_sweep_runs_every_variant_with_the_same_search() {
    let base = preset("prototype-icosahedron", &["sim.duration=0.3".into()]).unwrap();
    let m = base.mass.clone().unwrap();
    let all = prototype_variants(m.strings.unwrap().spring_stiffness, m.mass).unwrap();
    let variants = [all[0].clone(), all[10].clone()];
    let method = Method::Cmaes(CmaesParams {
        population: Some(4),
        ..CmaesParams::default()
    });
    let settings = RunSettings::new(3, Budget::evaluations(8));
    let mut seen = Vec::new();
    let rows = sweep(&base, &variants, &method, &settings, |i, r| {
        seen.push((i, r.name.clone()))
    })
    .unwrap();
    assert_eq!(
        seen,
        [(0, "as-built".to_string()), (1, "ideal-servos".to_string())]
    );
    for r in &rows {
        assert_eq!(r.evaluations, 8);
        assert_eq!(r.best_params.len(), 6);
        assert!(r.best_fitness.is_finite());
    }
    let csv = rows_csv(&rows);
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 3);
    assert!(lines[0].starts_with(
        "variant,change,best_worst_case_fitness,rolls,evaluations,wall_s,drive.omega"
    ));
    assert!(lines[1].starts_with("as-built,\""));
    // The same seed, the same rows (wall time aside).
    let again = sweep(&base, &variants, &method, &settings, |_, _| {}).unwrap();
    for (a, b) in rows.iter().zip(&again) {
        assert_eq!(a.best_fitness.to_bits(), b.best_fitness.to_bits());
        assert_eq!(a.best_params, b.best_params);
    }
}
