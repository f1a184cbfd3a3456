//! The impulse solve's paths agree with each other and with closed forms: the primal lagged-cone
//! solver (Newton in the velocities) against Coulomb's law for a point mass, and against
//! clarabel on the contacts of one rigid face (whose Delassus operator is singular up to R), in
//! sticking, sliding, spinning and lifting motions.

use glam::DVec3;
use polyroll_engine::{Contact, ContactParams, ImpulseProblem, ImpulseSolver, SolvePath};

fn contact(feature: u64, mu: f64) -> Contact {
    Contact {
        pair: 0,
        body_a: 1,
        body_b: 0,
        point: DVec3::ZERO,
        normal: DVec3::Z,
        tangents: [DVec3::X, DVec3::Y],
        gap: 0.0,
        feature,
        friction: mu,
        restitution: 0.0,
    }
}

/// Only the primal lagged-cone path.
fn primal_only() -> ContactParams {
    ContactParams {
        fast_path: false,
        newton: false,
        ..ContactParams::default()
    }
}

/// Only clarabel's lagged-cone path.
fn clarabel_only() -> ContactParams {
    ContactParams {
        primal: false,
        ..primal_only()
    }
}

fn solve(problem: &ImpulseProblem, params: &ContactParams, path: SolvePath) -> Vec<f64> {
    let mut solver = ImpulseSolver::new();
    let stats = solver.solve(problem, params, &[]).expect("solve");
    assert_eq!(stats.path, path, "{stats:?}");
    assert!(stats.fixed_point_converged, "{stats:?}");
    solver.impulses().to_vec()
}

/// A point mass m on the ground, moving at `v` (m/s) into it: N = I/m, r = v. Coulomb's law:
/// lambda_n = -m v_n / (1 + eps) (it stops), and the friction stops the slip if it can
/// (|v_t| <= mu |v_n|), else it is mu lambda_n against the slip.
#[test]
fn primal_matches_coulomb_for_a_point_mass() {
    let eps = ContactParams::default().regularization;
    let m = 2.5;
    for (v, mu) in [
        (DVec3::new(0.1, -0.05, -1.0), 0.5), // sticks: |v_t| 0.11 < 0.5
        (DVec3::new(2.0, 1.0, -1.0), 0.5),   // slides
        (DVec3::new(-0.3, 0.4, -0.2), 0.8),  // slides: |v_t| 0.5 > 0.16
        (DVec3::new(0.0, 0.0, -3.0), 0.0),   // frictionless
        (DVec3::new(1.0, 0.0, 0.5), 0.7),    // separating: no impulse
    ] {
        let problem = ImpulseProblem {
            delassus: (0..9)
                .map(|k| if k % 4 == 0 { 1.0 / m } else { 0.0 })
                .collect(),
            free_velocity: vec![v.z, v.x, v.y],
            contacts: vec![contact(1, mu)],
        };
        let l = solve(&problem, &primal_only(), SolvePath::Primal);
        let ln = (-m * v.z / (1.0 + eps)).max(0.0);
        let vt = v.x.hypot(v.y);
        let stick_t = m * vt / (1.0 + eps);
        let lt = if stick_t <= mu * ln { stick_t } else { mu * ln };
        let expected = if vt > 0.0 {
            [ln, -lt * v.x / vt, -lt * v.y / vt]
        } else {
            [ln, 0.0, 0.0]
        };
        for k in 0..3 {
            assert!(
                (l[k] - expected[k]).abs() <= 1e-7 * (1.0 + ln),
                "v {v}, mu {mu}: lambda {l:?}, Coulomb {expected:?}"
            );
        }
    }
}

/// The contact points of a triangular face, m from the centre of mass (15 cm below it).
const TRIANGLE: [DVec3; 3] = [
    DVec3::new(0.2, 0.0, -0.15),
    DVec3::new(-0.1, 0.17, -0.15),
    DVec3::new(-0.1, -0.17, -0.15),
];

/// The Delassus operator of `points` (m, from the centre of mass) of one rigid body of mass m
/// and inertia diag(i_diag) on the ground: N_ab = d_a.d_b / m + (p_a x d_a).I^-1 (p_b x d_b)
/// with d = (z, x, y) per contact.
fn rigid_delassus(points: &[DVec3], m: f64, i_diag: DVec3) -> Vec<f64> {
    let dirs = [DVec3::Z, DVec3::X, DVec3::Y];
    let rows: Vec<(DVec3, DVec3)> = points
        .iter()
        .flat_map(|p| dirs.iter().map(move |d| (*d, p.cross(*d))))
        .collect();
    let dim = rows.len();
    let mut n = vec![0.0; dim * dim];
    for (a, (da, ra)) in rows.iter().enumerate() {
        for (b, (db, rb)) in rows.iter().enumerate() {
            n[b * dim + a] = da.dot(*db) / m + (*ra / i_diag).dot(*rb);
        }
    }
    n
}

/// Free contact velocities of `points` for a body moving at (v, w).
fn rigid_free_velocity(points: &[DVec3], v: DVec3, w: DVec3) -> Vec<f64> {
    points
        .iter()
        .flat_map(|p| {
            let u = v + w.cross(*p);
            [u.z, u.x, u.y]
        })
        .collect()
}

/// The three contacts of a triangular face (a 9 x 9 Delassus operator of rank 6): the primal
/// solver and clarabel give the same contact velocities (unique, though the impulses are not
/// without R) and the same total impulse, to the solvers' tolerance, while the frame presses,
/// slides, spins about the normal, tips or lifts.
#[test]
fn primal_matches_clarabel_on_a_rigid_face() {
    let points = TRIANGLE;
    let n_mat = rigid_delassus(&points, 1.3, DVec3::new(0.02, 0.025, 0.03));
    let motions = [
        (DVec3::new(0.0, 0.0, -0.5), DVec3::ZERO), // presses: sticks
        (DVec3::new(1.5, 0.3, -0.5), DVec3::ZERO), // slides
        (DVec3::new(0.05, 0.0, -0.4), DVec3::new(0.0, 0.0, 6.0)), // spins: mixed
        (DVec3::new(0.4, 0.0, -0.2), DVec3::new(0.0, 3.0, 0.0)), // tips onto an edge
        (DVec3::new(0.2, 0.1, 0.3), DVec3::new(0.5, 0.0, 0.0)), // lifts off
    ];
    for mu in [0.3, 0.7] {
        for (v, w) in motions {
            let r = rigid_free_velocity(&points, v, w);
            let problem = ImpulseProblem {
                delassus: n_mat.clone(),
                free_velocity: r.clone(),
                contacts: (0..3).map(|i| contact(i, mu)).collect(),
            };
            let lp = solve(&problem, &primal_only(), SolvePath::Primal);
            let lc = solve(&problem, &clarabel_only(), SolvePath::Clarabel);
            let v_scale = r.iter().fold(0.0f64, |a, b| a.max(b.abs()));
            for k in 0..9 {
                let dw: f64 = (0..9).map(|j| n_mat[j * 9 + k] * (lp[j] - lc[j])).sum();
                assert!(
                    dw.abs() <= 1e-5 * v_scale,
                    "mu {mu}, v {v}, w {w}: contact velocities differ by {dw:e} (row {k})"
                );
            }
            let total = |l: &[f64]| l.iter().step_by(3).sum::<f64>();
            assert!(
                (total(&lp) - total(&lc)).abs() <= 1e-5 * total(&lc).abs().max(1e-9),
                "mu {mu}, v {v}, w {w}: total normal impulse {} vs clarabel {}",
                total(&lp),
                total(&lc)
            );
        }
    }
}

/// The default dispatch on the same face problems ends on a converged path and its answer
/// equals clarabel's, whichever path (fast path, Newton, primal) took it.
#[test]
fn every_path_agrees_on_a_rigid_face() {
    let points = TRIANGLE;
    let n_mat = rigid_delassus(&points, 1.3, DVec3::new(0.02, 0.025, 0.03));
    for k in 0..40 {
        let a = k as f64 * 0.61;
        let v = DVec3::new(
            1.2 * a.cos(),
            0.8 * (1.7 * a).sin(),
            -0.2 - 0.3 * (0.9 * a).cos().abs(),
        );
        let w = DVec3::new(
            2.0 * (1.3 * a).sin(),
            1.5 * (0.7 * a).cos(),
            5.0 * (0.4 * a).sin(),
        );
        let r = rigid_free_velocity(&points, v, w);
        let problem = ImpulseProblem {
            delassus: n_mat.clone(),
            free_velocity: r.clone(),
            contacts: (0..3).map(|i| contact(i, 0.5)).collect(),
        };
        let mut solver = ImpulseSolver::new();
        let stats = solver
            .solve(&problem, &ContactParams::default(), &[])
            .expect("solve");
        assert!(stats.fixed_point_converged, "{stats:?}");
        let l = solver.impulses().to_vec();
        let lc = solve(&problem, &clarabel_only(), SolvePath::Clarabel);
        let v_scale = r.iter().fold(0.0f64, |a, b| a.max(b.abs()));
        for row in 0..9 {
            let dw: f64 = (0..9).map(|j| n_mat[j * 9 + row] * (l[j] - lc[j])).sum();
            assert!(
                dw.abs() <= 1e-5 * v_scale,
                "case {k} ({:?}): contact velocities differ from clarabel's by {dw:e}",
                stats.path
            );
        }
    }
}

/// A non-finite free velocity is never answered: every path refuses it (an error, or no
/// accepted answer), instead of integrating NaN impulses.
#[test]
fn a_nan_free_velocity_is_refused() {
    for params in [primal_only(), ContactParams::default()] {
        let problem = ImpulseProblem {
            delassus: (0..9).map(|k| if k % 4 == 0 { 0.5 } else { 0.0 }).collect(),
            free_velocity: vec![f64::NAN, 0.1, 0.0],
            contacts: vec![contact(1, 0.5)],
        };
        let mut solver = ImpulseSolver::new();
        if let Ok(stats) = solver.solve(&problem, &params, &[]) {
            let finite = solver.impulses().iter().all(|l| l.is_finite());
            assert!(
                !stats.fixed_point_converged || !finite,
                "accepted {:?}: {stats:?}",
                solver.impulses()
            );
        }
    }
}

/// With a single lagged-cone iteration allowed and the warm start already the fixed point
/// (the point mass's Coulomb answer), that one QP is solved to the solver's best and the
/// answer is reported converged.
#[test]
fn one_fixed_point_iteration_is_enough_from_the_fixed_point() {
    let eps = ContactParams::default().regularization;
    let m = 2.0;
    let (v, mu) = (DVec3::new(2.0, 0.0, -1.0), 0.5);
    let ln = m * 1.0 / (1.0 + eps);
    let problem = ImpulseProblem {
        delassus: (0..9)
            .map(|k| if k % 4 == 0 { 1.0 / m } else { 0.0 })
            .collect(),
        free_velocity: vec![v.z, v.x, v.y],
        contacts: vec![contact(7, mu)],
    };
    let memory = [polyroll_engine::ContactMemory {
        feature: 7,
        impulse: [ln, -mu * ln, 0.0],
    }];
    let params = ContactParams {
        max_fixed_point_iterations: 1,
        ..primal_only()
    };
    let mut solver = ImpulseSolver::new();
    let stats = solver.solve(&problem, &params, &memory).expect("solve");
    assert_eq!(stats.path, SolvePath::Primal, "{stats:?}");
    assert!(stats.fixed_point_converged, "{stats:?}");
    // The primal solver stops at a velocity error of 1e-8 |r| (2e-8 m/s here): with N_nn =
    // 1/m that is 4e-8 N s, 2e-8 of the impulse.
    let l = solver.impulses();
    assert!(
        (l[0] - ln).abs() <= 1e-7 * ln && (l[1] + mu * ln).abs() <= 1e-7 * ln,
        "{l:?}"
    );
}

/// A recorded solve of icosahedron-rolling at 1/60 s (`solve_replay record icosahedron-rolling
/// 1/60 30 FILE`, solve 319 of 3 369): a triangular face nearly at rest, whose friction split
/// only R fixes. Newton on the impulses stalls there, within a few times its tolerance, and the
/// factored iteration in the bodies' velocities finishes the solve; the statistics count its
/// steps apart. The answer is clarabel's to 1e-5 |r| in every contact velocity, and a contact
/// slides, slower than 1e-4 |r|: the impending-slip degeneracy behind 1.6-4.1 % of the
/// icosahedra's 1/60 s solves in session 16. It was recorded with the contact points at the
/// vertices, whose tilted face puts r 2e-5 m/s outside the range of N; detection now puts
/// them at the vertices' feet, where such solves are 0-0.3 % (docs/performance.md, session
/// 17), and the factored iteration is kept for the ones that remain.
#[test]
fn a_face_nearly_at_rest_is_finished_by_the_factored_iteration() {
    let text = include_str!("fixtures/face_nearly_at_rest.json");
    let recorded: polyroll_engine::RecordedSolve = serde_json::from_str(text).expect("fixture");
    let problem = &recorded.problem;
    let mut solver = ImpulseSolver::new();
    let stats = solver
        .solve(problem, &ContactParams::default(), &recorded.warm_start)
        .expect("solve");
    assert_eq!(stats.path, SolvePath::Newton, "{stats:?}");
    assert!(stats.fixed_point_converged, "{stats:?}");
    assert!(
        stats.factored_iterations > 0 && stats.newton_iterations > stats.factored_iterations,
        "{stats:?}"
    );
    let l = solver.impulses().to_vec();
    let lc = solve(problem, &clarabel_only(), SolvePath::Clarabel);
    let (n_mat, r) = (&problem.delassus, &problem.free_velocity);
    let dim = r.len();
    let v_scale = r.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let eps = ContactParams::default().regularization;
    let mut slowest_slide = f64::INFINITY;
    for row in 0..dim {
        let dw: f64 = (0..dim)
            .map(|j| n_mat[j * dim + row] * (l[j] - lc[j]))
            .sum();
        assert!(
            dw.abs() <= 1e-5 * v_scale,
            "row {row}: contact velocity differs from clarabel's by {dw:e}"
        );
    }
    let w = |k: usize| -> f64 {
        r[k] + eps * n_mat[k * dim + k] * l[k]
            + (0..dim).map(|j| n_mat[j * dim + k] * l[j]).sum::<f64>()
    };
    for (i, c) in problem.contacts.iter().enumerate() {
        let (ln, lt) = (l[3 * i], l[3 * i + 1].hypot(l[3 * i + 2]));
        if ln > 0.0 && lt >= c.friction * ln * (1.0 - 1e-6) {
            slowest_slide = slowest_slide.min(w(3 * i + 1).hypot(w(3 * i + 2)));
        }
    }
    assert!(
        slowest_slide < 1e-4 * v_scale,
        "no contact slides slower than 1e-4 |r|: {slowest_slide:e} m/s"
    );
}

/// A triangular face landing tilted, its vertices 0, 0.13 and 0.29 mm above the ground at
/// 1/60 s (scaled with h at 1 ms), its normal rows biased by the speculative targets
/// u_n >= -phi / t_c (t_c = h / 2) of the assembly, and slow enough for mu = 0.5 to hold it.
/// With the contact points at the vertices' feet on the plane (as detection places them),
/// the rigid body sticks: the fast path takes the solve and every contact is inside its cone
/// by a tenth of it. With the points at the vertices themselves (lever arms phi_i apart along
/// n), sticking asks for slips of order |w| phi that only R resolves, and exact Coulomb slides
/// a contact at its cone's edge: the degeneracy that held the icosahedra's 1/60 s solves to
/// Newton and the factored iteration (docs/performance.md, session 17).
#[test]
fn a_tilted_face_sticks_when_its_contacts_are_the_vertices_feet() {
    let feet = TRIANGLE;
    let (v, w) = (DVec3::new(0.03, -0.02, -0.3), DVec3::new(0.4, -0.3, 0.2));
    let mu = 0.5;
    for h in [1e-3, 1.0 / 60.0] {
        let gaps = [0.0, 1.3e-4, 2.9e-4].map(|g| g * h * 60.0);
        let vertices: Vec<DVec3> = feet
            .iter()
            .zip(gaps)
            .map(|(p, g)| *p + g * DVec3::Z)
            .collect();
        let problem = |points: &[DVec3]| {
            let mut r = rigid_free_velocity(points, v, w);
            for (i, g) in gaps.iter().enumerate() {
                r[3 * i] += g / (0.5 * h);
            }
            ImpulseProblem {
                delassus: rigid_delassus(points, 1.3, DVec3::new(0.02, 0.025, 0.03)),
                free_velocity: r,
                contacts: (0..3).map(|i| contact(i, mu)).collect(),
            }
        };
        // The largest |lambda_t| / (mu lambda_n) of the answer.
        let usage = |l: &[f64]| {
            (0..3)
                .map(|i| l[3 * i + 1].hypot(l[3 * i + 2]) / (mu * l[3 * i]))
                .fold(0.0f64, f64::max)
        };
        let mut solver = ImpulseSolver::new();
        let stats = solver
            .solve(&problem(&feet), &ContactParams::default(), &[])
            .expect("solve");
        assert_eq!(stats.path, SolvePath::FastPath, "h {h}: {stats:?}");
        let l = solver.impulses().to_vec();
        assert!(l.iter().step_by(3).all(|&ln| ln > 0.0), "h {h}: {l:?}");
        assert!(usage(&l) < 0.9, "h {h}: friction usage {}", usage(&l));

        let stats = solver
            .solve(&problem(&vertices), &ContactParams::default(), &[])
            .expect("solve");
        assert!(stats.fixed_point_converged, "h {h}: {stats:?}");
        let l = solver.impulses().to_vec();
        assert!(
            usage(&l) > 1.0 - 1e-6,
            "h {h}: at the vertices, friction usage {}",
            usage(&l)
        );
    }
}
