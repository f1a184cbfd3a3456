//! `rollout.rs` against what a rollout must be by construction (steps = duration / dt, a sample
//! every 1 / sample_rate, the CSV columns of the README) and against two closed forms: a frame
//! resting on its face stays at rest (potential energy m g r_i), and a cube sliding on flat
//! ground stops after v0^2 / (2 mu g).

use polyroll_model::Robot;
use polyroll_model::config::from_toml_str;
use polyroll_model::engine::STANDARD_GRAVITY;
use polyroll_model::rollout::{self, TRAJECTORY_HEADER};

/// A passive cube, l = 0.2 m, 1.5 kg.
const CUBE: &str = r#"
[frame]
shape = "cube"
edge_length = 0.2
mass = 1.5
[sim]
dt = 0.001
duration = 0.1
"#;

fn cube(sets: &[&str]) -> Robot {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Robot::build(&from_toml_str(CUBE, &sets).unwrap()).unwrap()
}

/// 0.1 s at 1 ms is 100 steps; at the default 100 Hz the initial state and then a sample every
/// 10 steps, at t = 0.01 k (k = 0..10; time summed from 1 ms steps: round-off 1e-15); the
/// initial sample has no contact points and no work yet, the others the cube's 4 corners. A cube at rest on its face stays
/// there: centroid at (0, 0, l/2), identity orientation, on its bottom face, no velocity; its
/// energy is all potential, m g l/2 = 1.5 * 9.81 * 0.1 J, and nothing is unexplained. Without a
/// moving mass the mass columns are NaN.
///
/// Tolerances: the contact solve is regularised (engine docs: a contact creeps at R |lambda|,
/// R = regularization * diag(N)). Each of the 4 corners carries lambda = m g h / 4 a step, and
/// diag(N) = 1/m + |r x n|^2 / I = 1/m + 0.02 / (m l^2 / 6) for r = (+-l/2, +-l/2, -l/2), so
/// the creep speed is at most v_c = R diag(N) m g h / 4 (about 1e-9 m/s) and the centroid sinks
/// at most v_c * 0.1 s; the potential energy changes by at most m g v_c * 0.1 s. Everything else
/// is round-off (1e-12).
#[test]
fn resting_cube_samples_every_hundredth_of_a_second() {
    let r = cube(&[]);
    let out = rollout::run(&r, true).unwrap();
    let s = &out.summary;
    assert_eq!(s.steps, 100);
    assert!((s.duration_s - 0.1).abs() < 1e-14, "{}", s.duration_s);
    assert_eq!(s.dt, 0.001);
    assert_eq!(out.trajectory.len(), 11);
    let (m, l, g, h) = (1.5, 0.2, STANDARD_GRAVITY, 0.001);
    let diag_n = 1.0 / m + 2.0 * (l / 2.0f64).powi(2) / (m * l * l / 6.0);
    let v_c = r.model.contact_params().regularization * diag_n * m * g * h / 4.0;
    let (sink, de) = (v_c * 0.1, m * g * v_c * 0.1);
    let v_grav = m * g * l / 2.0;
    for (k, p) in out.trajectory.iter().enumerate() {
        assert!(
            (p.t - 0.01 * k as f64).abs() < 1e-14,
            "sample {k}: t = {}",
            p.t
        );
        let [x, y, z] = p.position;
        assert!(
            x.abs() < 1e-12 && y.abs() < 1e-12 && (z - l / 2.0).abs() <= sink,
            "{p:?}"
        );
        assert!((p.orientation[0] - 1.0).abs() < 1e-12, "{p:?}");
        assert!(p.angular_velocity.iter().all(|v| v.abs() < 1e-12), "{p:?}");
        assert!(p.velocity.iter().all(|v| v.abs() <= v_c), "{p:?}");
        assert!(p.mass.iter().all(|m| m.is_nan()));
        assert_eq!(p.face, r.geometry.bottom_face());
        assert_eq!(p.contacts, if k == 0 { 0 } else { 4 }, "sample {k}");
        let e = p.energy;
        assert!((e.gravity - v_grav).abs() <= de, "{e:?}");
        assert!(
            e.kinetic.abs() < 1e-12 && e.spring == 0.0 && e.drive_work == 0.0,
            "{e:?}"
        );
        assert!(
            e.remainder.abs() < 1e-12 && e.contact_work.abs() <= de,
            "{e:?}"
        );
    }
    assert_eq!((s.faces_net, s.face_changes, s.hops), (0, 0, 0));
    assert!(
        s.roll_angle_rad.abs() < 1e-12 && s.slip_ratio.abs() < 1e-12,
        "{s:?}"
    );
    assert_eq!(s.fitness, 0.0);
    assert!(s.mass_contained);
    assert!(rollout::run(&r, false).unwrap().trajectory.is_empty());
}

/// At dt = 1/60 s, 0.5 s is 30 steps; after the initial state, 20 Hz samples every 3 steps
/// (t = k/20), 60 Hz every step (t = k/60); `run_with` takes its own step and duration (1/120 s for 0.25 s: 30 steps).
#[test]
fn steps_and_sampling_at_one_sixtieth() {
    for (rate, every) in [(20.0, 3usize), (60.0, 1)] {
        let r = cube(&[
            "sim.dt=1/60",
            "sim.duration=0.5",
            &format!("sim.sample_rate={rate}"),
        ]);
        let out = rollout::run(&r, true).unwrap();
        assert_eq!(out.summary.steps, 30);
        assert!((out.summary.duration_s - 0.5).abs() < 1e-14);
        assert_eq!(out.trajectory.len(), 1 + 30 / every);
        for (k, p) in out.trajectory.iter().enumerate() {
            let want = (k * every) as f64 / 60.0;
            assert!(
                (p.t - want).abs() < 1e-13,
                "rate {rate}: sample {k} at {}",
                p.t
            );
        }
    }
    let r = cube(&[]);
    let out = rollout::run_with(&r, 1.0 / 120.0, 0.25, false).unwrap();
    assert_eq!(out.summary.steps, 30);
    assert_eq!(out.summary.dt, 1.0 / 120.0);
}

/// The CSV has the README's 25 columns (`t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,mass_x,mass_y,
/// mass_z,face,contacts,kinetic_j,gravity_j,spring_j,contact_work_j,drive_work_j,remainder_j`),
/// one row per sample (the initial state first), each number written so that it reads back to
/// the same f64.
#[test]
fn trajectory_csv_columns_and_values() {
    let readme = "t,x,y,z,qw,qx,qy,qz,vx,vy,vz,wx,wy,wz,mass_x,mass_y,mass_z,face,contacts,\
                  kinetic_j,gravity_j,spring_j,contact_work_j,drive_work_j,remainder_j";
    assert_eq!(TRAJECTORY_HEADER, readme);
    let r = cube(&["sim.initial_velocity=[0.3, 0.0, 0.0]", "sim.duration=0.05"]);
    let out = rollout::run(&r, true).unwrap();
    let text = rollout::trajectory_csv(&out.trajectory);
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(readme));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|x| x.parse::<f64>().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), out.trajectory.len());
    assert_eq!(rows.len(), 6);
    assert_eq!(rows[0][0], 0.0);
    for (row, p) in rows.iter().zip(&out.trajectory) {
        assert_eq!(row.len(), 25);
        let e = p.energy;
        let want: Vec<f64> = std::iter::once(p.t)
            .chain(p.position)
            .chain(p.orientation)
            .chain(p.velocity)
            .chain(p.angular_velocity)
            .chain(p.mass)
            .chain([p.face as f64, p.contacts as f64])
            .chain([
                e.kinetic,
                e.gravity,
                e.spring,
                e.contact_work,
                e.drive_work,
                e.remainder,
            ])
            .collect();
        for (i, (got, want)) in row.iter().zip(&want).enumerate() {
            assert!(
                got == want || (got.is_nan() && want.is_nan()),
                "column {i}: {got} vs {want}"
            );
        }
        assert!(row[14..17].iter().all(|m| m.is_nan()), "mass columns");
    }
}

/// A cube (l = 0.1 m) launched at v0 = 1.5 m/s along +x on flat ground with mu = 0.5 slides
/// (it would tip only for mu > e_x / r_i = 1) and stops after v0^2 / (2 mu g) = 0.2294 m,
/// within one step's travel at the end (mu g h^2 = 5e-6 m at h = 1 ms). It turns no face, so,
/// its path being longer than l, the slip ratio is |path - 0| / path = 1: pure sliding.
#[test]
fn sliding_cube_stops_after_v0_squared_over_2_mu_g() {
    let text = CUBE.replace("edge_length = 0.2", "edge_length = 0.1");
    let c = from_toml_str(
        &text,
        &[
            "ground.friction=0.5".into(),
            "sim.initial_velocity=[1.5, 0.0, 0.0]".into(),
            "sim.duration=0.5".into(),
        ],
    )
    .unwrap();
    let s = rollout::run(&Robot::build(&c).unwrap(), false)
        .unwrap()
        .summary;
    let d = 1.5f64.powi(2) / (2.0 * 0.5 * STANDARD_GRAVITY);
    assert!(
        (s.displacement_m[0] - d).abs() < 0.5 * STANDARD_GRAVITY * 1e-6,
        "slid {} m, closed form {d} m",
        s.displacement_m[0]
    );
    assert_eq!((s.faces_net, s.face_changes), (0, 0));
    assert_eq!(s.slip_ratio, 1.0);
    assert_eq!((s.hops, s.airborne_time_s), (0, 0.0));
    assert_eq!(s.fitness, 0.0);
}

/// The suspension's stability limit is 2 / w with w^2 = k (1/m_m + 1/m_f), and it is the limit
/// of the explicit step: the octagon gait with a stiff spring (k = 1e4 N/m) stepped by the
/// Euler scheme runs at a fifth of it and stops with a `Diverged` error naming the limit above
/// it (the state would otherwise run away to 1e60 m, finite, and be reported as a result). A
/// zero-step rollout (duration below half a step) is refused too.
#[test]
fn a_step_above_the_stability_limit_is_an_error_naming_it() {
    let build = |dt: f64| {
        let sets = [
            "mass.stiffness=1e4".to_string(),
            "sim.scheme=\"euler\"".to_string(),
            format!("sim.dt={dt:?}"),
            "sim.duration=2.0".to_string(),
        ];
        let c = polyroll_model::presets::preset("octagon-rolling", &sets).unwrap();
        Robot::build(&c).unwrap()
    };
    let probe = build(1e-3);
    let (m_m, _) = probe.moving_mass.unwrap();
    let limit = probe
        .drive
        .as_ref()
        .unwrap()
        .stability_limit_s(m_m, probe.frame_mass);
    let expected = 2.0 / (1e4 * (1.0 / m_m + 1.0 / probe.frame_mass)).sqrt();
    assert!(
        (limit - expected).abs() <= 1e-15 * expected,
        "{limit} vs {expected}"
    );
    let fine = build(0.2 * limit);
    assert!(rollout::run(&fine, false).is_ok());
    let coarse = build((1.4 * limit).min(0.05));
    match rollout::run(&coarse, false) {
        Err(polyroll_model::ModelError::Diverged { hint, .. }) => {
            assert!(hint.contains("stability limit"), "{hint}")
        }
        other => panic!("expected a divergence, got {:?}", other.map(|r| r.summary)),
    }
    let none = cube(&["sim.duration=0.0004"]);
    let err = rollout::run(&none, false).unwrap_err().to_string();
    assert!(err.contains("half a step"), "{err}");
}

/// The largest spring force is the one the steps applied. A cube (l = 0.3 m, 1 kg) rests on its
/// face with the seed spring (k = 200 N/m) holding a 1 kg mass at its still rest point
/// (r1 = r2 = 0); the mass starts A = 3 cm below its equilibrium, g m / k under the rest point,
/// so it oscillates vertically, x(t) = -A cos(w t), w = sqrt(k / m), and the spring pulls with
/// m g + k A cos(w t) (the frame stays down: the spring's pull on it never turns upward,
/// m g > k A). Its largest force is m g + k A = 15.81 N. The steps sample it at their
/// midpoints, within k A (1 - cos(w h / 2)) <= k A (w h)^2 / 8 of a peak, and the midpoint
/// scheme's phase and amplitude errors are O((w h)^2) too: within k A (w h)^2 of the peak at
/// h = 1 ms and at 1/60 s (w h = 0.014 and 0.24), and never above it by more than that.
#[test]
fn largest_spring_force_is_the_applied_one() {
    let text = r#"
[frame]
shape = "cube"
edge_length = 0.3
mass = 1.0
[mass]
mass = 1.0
radius = 0.05
stiffness = 200.0
suspension = "seed"
[drive]
omega = 10.0
r1 = 0.0
r2 = 0.0
[sim]
duration = 2.0
"#;
    let (m, k, a): (f64, f64, f64) = (1.0, 200.0, 0.03);
    let w = (k / m).sqrt();
    for h in [0.001, 1.0 / 60.0] {
        let config = from_toml_str(text, &[format!("sim.dt={h}")]).unwrap();
        let mut r = Robot::build(&config).unwrap();
        let mass = r.mass.unwrap().0;
        r.state.bodies[mass].position.z -= a;
        let s = rollout::run(&r, false).unwrap().summary;
        let peak = m * STANDARD_GRAVITY + k * a;
        let tol = k * a * (w * h).powi(2);
        assert!(
            (s.max_spring_force_n - peak).abs() <= tol,
            "h = {h}: largest spring force {} N, closed form {peak} N (tolerance {tol} N)",
            s.max_spring_force_n
        );
    }
}
