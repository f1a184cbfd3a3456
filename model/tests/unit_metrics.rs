//! `metrics.rs` against hand-computed motions: the metrics are fed synthetic states (a frame
//! rolling exactly about its edges, sliding, hopping, a mass placed by hand), so every expected
//! value follows from the motion alone, with no simulation in between.
//!
//! Tolerances: the quantities are sums of a few hundred terms of round-off size (1e-16 relative
//! each), so 1e-12 (relative to the magnitude compared) bounds them with a wide margin.

mod common;

use common::close;

use glam::{DQuat, DVec3};
use polyroll_model::config::from_toml_str;
use polyroll_model::engine::{State, StepStats};
use polyroll_model::metrics::{Metrics, Summary};
use polyroll_model::{Robot, engine::STANDARD_GRAVITY};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI, TAU};

/// Octagon side l (m).
const L: f64 = 0.25;

fn robot(text: &str) -> Robot {
    Robot::build(&from_toml_str(text, &[]).unwrap()).unwrap()
}

/// A passive octagon prism, l = 0.25 m.
fn octagon() -> Robot {
    robot(
        r#"
[frame]
shape = "prism"
sides = 8
edge_length = 0.25
length = 0.3
mass = 1.0
"#,
    )
}

/// A passive cube, l = 0.25 m.
fn cube() -> Robot {
    robot(
        r#"
[frame]
shape = "cube"
edge_length = 0.25
mass = 1.0
"#,
    )
}

/// Centroid of a regular n-gon prism (side l, inradius l / (2 tan(pi/n))) that has turned by
/// `theta` about +y rolling without slip about its edges from face 0 with its centroid at
/// (0, 0, r_i): on face j (theta = j beta + phi, beta = 2 pi / n) it pivots about the edge at
/// x = (j + 1/2) l, the centroid being (-l/2, r_i) from it at phi = 0, turned by phi.
fn rolling_centroid(n: usize, l: f64, theta: f64) -> DVec3 {
    let beta = TAU / n as f64;
    let r_i = l / (2.0 * (PI / n as f64).tan());
    let j = (theta / beta).floor();
    let phi = theta - j * beta;
    let x_p = (j + 0.5) * l;
    DVec3::new(
        x_p - 0.5 * l * phi.cos() + r_i * phi.sin(),
        0.0,
        0.5 * l * phi.sin() + r_i * phi.cos(),
    )
}

/// Feeds `steps` states of length `h` to the metrics; `pose(k, state)` sets step k's state
/// (k from 1), starting from the robot's initial state. Time is k h.
fn replay(robot: &Robot, h: f64, steps: usize, mut pose: impl FnMut(usize, &mut State)) -> Summary {
    let mut m = Metrics::new(robot, &robot.state);
    let mut s = robot.state.clone();
    for k in 1..=steps {
        s.time = k as f64 * h;
        pose(k, &mut s);
        m.record(robot, &s, h, &StepStats::default());
    }
    m.finish(robot, &s, h, 0.0)
}

/// Rolls a prism along the angles `thetas` (one per step, rolling exactly about its edges),
/// with the angular velocity (theta_k - theta_{k-1}) / h about +y.
fn roll_along(robot: &Robot, n: usize, h: f64, thetas: &[f64]) -> Summary {
    let f = robot.frame.0;
    let mut prev = 0.0;
    replay(robot, h, thetas.len(), |k, s| {
        let th = thetas[k - 1];
        s.bodies[f].orientation = DQuat::from_rotation_y(th);
        s.bodies[f].position = rolling_centroid(n, L, th);
        s.bodies[f].angular_velocity = DVec3::new(0.0, (th - prev) / h, 0.0);
        prev = th;
    })
}

/// Angles from `from` to `to` in steps of beta / 16 (16 steps per face, so the vertex-over-edge
/// instant beta / 2 of every face is a sample).
fn sweep(from: f64, to: f64, beta: f64) -> Vec<f64> {
    let steps = ((to - from).abs() / beta * 16.0).round() as usize;
    (1..=steps)
        .map(|k| from + (to - from) * k as f64 / steps as f64)
        .collect()
}

/// An octagon rolled 20 faces forward then 4 back, exactly about its edges: the roll angle is
/// the net turn 16 * 2pi/8 = 4 pi (two whole revolutions, which an Euler angle would wrap to
/// 0), the 3D angle the total turned 24 * 2pi/8 = 6 pi, faces_net = 20 - 4 = 16 and
/// face_changes = 24; the centroid ends 16 l along +x, exactly what rolling gives, so the slip
/// ratio is 0; the first change is onto the face across the front edge E.
#[test]
fn roll_and_rotation_angles_and_face_counts_through_two_revolutions() {
    let r = octagon();
    let beta = FRAC_PI_4;
    let mut thetas = sweep(0.0, 20.0 * beta, beta);
    thetas.extend(sweep(20.0 * beta, 16.0 * beta, beta));
    let s = roll_along(&r, 8, 0.01, &thetas);
    close("roll_angle_rad", s.roll_angle_rad, 4.0 * PI);
    close("rotation_angle_rad", s.rotation_angle_rad, 6.0 * PI);
    assert_eq!(s.faces_net, 16);
    assert_eq!(s.face_changes, 24);
    assert_eq!(s.face_sequence.len(), 25);
    assert_eq!(s.face_sequence[0], r.geometry.bottom_face());
    assert_eq!(s.face_sequence[1], r.geometry.front_face());
    close("displacement x", s.displacement_m[0], 16.0 * L);
    close("displacement z", s.displacement_m[2], 0.0);
    close("slip_ratio", s.slip_ratio, 0.0);
    assert_eq!(s.hops, 0);
    assert_eq!(s.airborne_time_s, 0.0);
}

/// The roll is the angle about the frame's own axis (body y), not a world Euler angle: yawing the
/// frame by pi/2 about z (its axis then lies along -x, so the yaw rate is perpendicular to it)
/// adds nothing to the roll, and spinning it afterwards by two face angles about that axis adds
/// 2 * 2pi/8 = pi/2. The 3D angle turned is the sum, pi/2 + pi/2 = pi.
#[test]
fn roll_is_about_the_frame_axis_even_when_the_axis_turns() {
    let r = octagon();
    let f = r.frame.0;
    let (h, n) = (0.01, 32);
    let s = replay(&r, h, 2 * n, |k, s| {
        let b = &mut s.bodies[f];
        if k <= n {
            let yaw = FRAC_PI_2 * k as f64 / n as f64;
            b.orientation = DQuat::from_rotation_z(yaw);
            b.angular_velocity = DVec3::new(0.0, 0.0, FRAC_PI_2 / (n as f64 * h));
        } else {
            let spin = FRAC_PI_2 * (k - n) as f64 / n as f64;
            let yaw = DQuat::from_rotation_z(FRAC_PI_2);
            b.orientation = yaw * DQuat::from_rotation_y(spin);
            b.angular_velocity = (yaw * DVec3::Y) * (FRAC_PI_2 / (n as f64 * h));
        }
    });
    close("roll_angle_rad", s.roll_angle_rad, FRAC_PI_2);
    close("rotation_angle_rad", s.rotation_angle_rad, PI);
}

/// slip = |d - d_roll| / max(|d|, l), d_roll = roll * l n / (2 pi) for a prism:
/// - sliding 3 l without turning: d_roll = 0, slip = 3l / 3l = 1;
/// - rolling 2 faces (d_roll = 2 l) then sliding 2 l more: slip = |4l - 2l| / 4l = 1/2;
/// - sliding l/2 (less than l, so the denominator is l): slip = (l/2) / l = 1/2.
#[test]
fn slip_ratio_of_sliding_and_of_rolling_plus_sliding() {
    let r = octagon();
    let f = r.frame.0;
    let r_i = r.geometry.inradius();
    let slide = |dist: f64| {
        replay(&r, 0.01, 30, |k, s| {
            s.bodies[f].position = DVec3::new(dist * k as f64 / 30.0, 0.0, r_i);
        })
    };
    let s = slide(3.0 * L);
    close("pure sliding", s.slip_ratio, 1.0);
    assert_eq!((s.faces_net, s.face_changes), (0, 0));
    close("roll while sliding", s.roll_angle_rad, 0.0);
    close("short slide", slide(0.5 * L).slip_ratio, 0.5);

    let beta = FRAC_PI_4;
    let mut thetas = sweep(0.0, 2.0 * beta, beta);
    let rolled = thetas.len();
    thetas.push(2.0 * beta);
    let mut prev = 0.0;
    let s = replay(&r, 0.01, thetas.len(), |k, s| {
        let th = thetas[k - 1];
        let b = &mut s.bodies[f];
        b.orientation = DQuat::from_rotation_y(th);
        b.position = rolling_centroid(8, L, th);
        if k > rolled {
            b.position.x += 2.0 * L;
        }
        b.angular_velocity = DVec3::new(0.0, (th - prev) / 0.01, 0.0);
        prev = th;
    });
    close("roll then slide: roll", s.roll_angle_rad, FRAC_PI_2);
    assert_eq!(s.faces_net, 2);
    close("roll then slide: slip", s.slip_ratio, 0.5);
}

/// A platonic solid's slip compares the centroid's horizontal PATH with 2 e_x per face change
/// (docs), a prism's its displacement along +x with the roll. A cube rolled 2 faces about its
/// edges moves its centroid monotonically l per face (x' = l/2 (sin phi + cos phi) > 0), so its
/// path is 2 l = 2 * 2 e_x: slip 0. Carried round a square of side l without turning, the path
/// is 4 l and the displacement 0: the cube's slip is 4l/4l = 1, the prism's 0 / l = 0.
#[test]
fn platonic_slip_uses_the_path_length() {
    let c = cube();
    close("cube e_x", c.geometry.front_edge().0, L / 2.0);
    let s = roll_along(&c, 4, 0.01, &sweep(0.0, 2.0 * FRAC_PI_2, FRAC_PI_2));
    assert_eq!((s.faces_net, s.face_changes), (2, 2));
    close("cube rolled: displacement", s.displacement_m[0], 2.0 * L);
    close("cube rolled: slip", s.slip_ratio, 0.0);

    let square = |k: usize| {
        // 4 sides of 10 steps: +x, +y, -x, -y.
        let (side, t) = ((k - 1) / 10, (k - 1) % 10 + 1);
        let u = L * t as f64 / 10.0;
        match side {
            0 => DVec3::new(u, 0.0, 0.0),
            1 => DVec3::new(L, u, 0.0),
            2 => DVec3::new(L - u, L, 0.0),
            _ => DVec3::new(0.0, L - u, 0.0),
        }
    };
    for (r, want) in [(cube(), 1.0), (octagon(), 0.0)] {
        let f = r.frame.0;
        let start = r.state.bodies[f].position;
        let s = replay(&r, 0.01, 40, |k, s| {
            s.bodies[f].position = start + square(k);
        });
        close("square: displacement", s.displacement_m[0], 0.0);
        close(r.geometry.shape().name(), s.slip_ratio, want);
    }
}

/// Hops and clearance from a hand-made height profile (gaps of the lowest vertex, h = 0.01 s):
/// ground x3, [0.005, 0.02, 0.015, 0.003] (a hop of 4 steps, above 1 cm), ground x2,
/// [0.03, 0.03] (2 steps: airborne but no hop, a hop needs more than 2), ground, [0.004] x3
/// (a hop below 1 cm), one step at 5e-5 (< TOUCH_GAP = 1e-4: touching), [0.012] x3 (a hop
/// above 1 cm, still in the air at the end). So 12 airborne steps = 0.12 s, 3 hops, 2 of them
/// above 1 cm, the largest clearance 0.03 m; with no face rolled, the fitness is
/// -5 * 2 / (0.19 s / 60 s) (docs: minus 5 per big hop per minute).
#[test]
fn airborne_time_hops_and_clearance() {
    let r = octagon();
    let f = r.frame.0;
    let r_i = r.geometry.inradius();
    let gaps: Vec<f64> = [
        &[0.0; 3][..],
        &[0.005, 0.02, 0.015, 0.003],
        &[0.0; 2],
        &[0.03; 2],
        &[0.0],
        &[0.004; 3],
        &[5e-5],
        &[0.012; 3],
    ]
    .concat();
    let h = 0.01;
    let s = replay(&r, h, gaps.len(), |k, s| {
        s.bodies[f].position = DVec3::new(0.0, 0.0, r_i + gaps[k - 1]);
    });
    close("airborne_time_s", s.airborne_time_s, 12.0 * h);
    assert_eq!(s.hops, 3);
    assert_eq!(s.hops_above_1cm, 2);
    close("max_clearance_m", s.max_clearance_m, 0.03);
    assert_eq!(s.steps, gaps.len() as u64);
    close("duration_s", s.duration_s, gaps.len() as f64 * h);
    let minutes = gaps.len() as f64 * h / 60.0;
    close("fitness", s.fitness, -5.0 * 2.0 / minutes);
}

/// The fitness formulas on an octagon that rolls exactly 3 faces forward in 6 s (0.1 min),
/// its centroid reaching the rolling radius R = l / (2 sin(pi/8)) at each vertex-over-edge
/// instant:
/// - rolling fitness: faces per minute * (1 - slip) = 3 / 0.1 * 1 = 30;
/// - Eq. 12 exact-angle (docs): 0.2 x/(2 pi l n) + 0.2 fit2 + 0.6 (-|2 pi x/(l n) - theta|/2pi)
///   with x = 3 l, theta = 3 pi/4, fit2 = -|max z - R|/(R - r_i) = 0: 0.2 * 3 / (16 pi);
/// - Eq. 12 as printed (12a-c; a passive frame has no seed quirks, so l stays l):
///   0.2 * 3/(16 pi) + 0.6 * -|3/8 - 3 pi/4|.
#[test]
fn rolling_fitness_and_eq12_of_three_faces_in_six_seconds() {
    let r = octagon();
    let thetas = sweep(0.0, 3.0 * FRAC_PI_4, FRAC_PI_4);
    let h = 6.0 / thetas.len() as f64;
    let s = roll_along(&r, 8, h, &thetas);
    close("duration", s.duration_s, 6.0);
    assert_eq!(s.faces_net, 3);
    close("fitness", s.fitness, 30.0);
    let fit1 = 3.0 / (16.0 * PI);
    close(
        "eq12 exact angle",
        s.fitness_seed_eq12_exact_angle,
        0.2 * fit1,
    );
    close(
        "eq12",
        s.fitness_seed_eq12,
        0.2 * fit1 - 0.6 * (3.0 * PI / 4.0 - 3.0 / 8.0),
    );
}

/// The C++ listing's Eq. 12 uses 1 where the report has l (`p_shape[0]/(2*pi*1*n)`,
/// `p_shape[0]/1/n`); the quirk `unit_length_in_fitness` switches it. A seed octagon (l = 0.25,
/// n = 8) slid 0.5 m along +x without turning or rising (fit2 = -|r_i - R| / (R - r_i) = -1):
/// - with the quirk: 0.2 * 0.5/(2 pi * 1 * 8) - 0.2 - 0.6 * 0.5/(1 * 8);
/// - without: 0.2 * 0.5/(2 pi * 0.25 * 8) - 0.2 - 0.6 * 0.5/(0.25 * 8);
/// - the exact-angle form never uses the quirk: 0.2 * 0.5/(4 pi) - 0.2 - 0.6 * (2pi * 0.25)/2pi.
#[test]
fn eq12_unit_length_quirk() {
    for (quirk, unit) in [(true, 1.0), (false, L)] {
        let r = robot(&format!(
            r#"
[frame]
shape = "prism"
sides = 8
edge_length = 0.25
length = 0.3
mass = 1.0
[mass]
mass = 1.0
radius = 0.05
[mass.quirks]
unit_length_in_fitness = {quirk}
[drive]
omega = 10.0
r1 = 0.0
"#
        ));
        let (f, m) = (r.frame.0, r.mass.unwrap().0);
        let (f0, m0) = (r.state.bodies[f].position, r.state.bodies[m].position);
        let s = replay(&r, 0.01, 10, |k, s| {
            let dx = DVec3::new(0.05 * k as f64, 0.0, 0.0);
            s.bodies[f].position = f0 + dx;
            s.bodies[m].position = m0 + dx;
        });
        assert!(s.mass_contained);
        close("slide", s.displacement_m[0], 0.5);
        let want = 0.2 * 0.5 / (TAU * unit * 8.0) - 0.2 - 0.6 * 0.5 / (unit * 8.0);
        close("eq12", s.fitness_seed_eq12, want);
        let exact = 0.2 * 0.5 / (TAU * L * 8.0) - 0.2 - 0.6 * (TAU * 0.5 / (L * 8.0)) / TAU;
        close("eq12 exact", s.fitness_seed_eq12_exact_angle, exact);
    }
}

/// Cube of edge 0.3 m (r_i = 0.15), moving mass of radius r_m = 0.05. The ball models (`seed`,
/// `body`) require the centre within r_i - r_m = 0.1 of the centroid (the report's inscribed
/// sphere); `strings` (a sphere kept inside by contact) only that the sphere not cross any face
/// plane by more than 1 mm: r_i - n . c - r_m >= -1e-3 for every face.
/// - c = (0.09, 0.09, 0.09): |c| = 0.156 > 0.1 (ball: out, fitness -20), but 0.15 - 0.09 - 0.05
///   = 0.01 from every face (strings: in);
/// - c = (0.1005, 0, 0): 0.5 mm through the +x face (strings: in, within 1 mm);
///   c = (0.1015, 0, 0): 1.5 mm through (out);
/// - c = (0.125, 0, 0) in the world with the frame yawed 45 deg: in frame coordinates
///   (0.0884, -0.0884, 0), 0.0116 m inside both side faces (in), though 0.025 m through the face
///   it would cross unturned.
#[test]
fn mass_containment_ball_and_sphere_in_polyhedron() {
    let build = |suspension: &str| {
        let strings = if suspension == "strings" {
            "[mass.strings]\nspring_stiffness = 100.0\n"
        } else {
            ""
        };
        robot(&format!(
            r#"
[frame]
shape = "cube"
edge_length = 0.3
mass = 1.0
[mass]
mass = 1.0
radius = 0.05
stiffness = 200.0
suspension = "{suspension}"
{strings}
[drive]
omega = 10.0
r1 = 0.0
"#
        ))
    };
    let place = |r: &Robot, yaw: f64, c: DVec3| {
        let (f, m) = (r.frame.0, r.mass.unwrap().0);
        let x_f = r.state.bodies[f].position;
        replay(r, 0.01, 1, |_, s| {
            s.bodies[f].orientation = DQuat::from_rotation_z(yaw);
            s.bodies[m].position = x_f + c;
        })
    };
    let corner = DVec3::splat(0.09);
    let seed = build("seed");
    let s = place(&seed, 0.0, corner);
    assert!(!s.mass_contained);
    assert_eq!(s.fitness, -20.0);
    close("excursion", s.max_mass_excursion_m, 0.09 * 3f64.sqrt());
    assert!(place(&seed, 0.0, DVec3::new(0.0999, 0.0, 0.0)).mass_contained);
    assert!(!place(&seed, 0.0, DVec3::new(0.1005, 0.0, 0.0)).mass_contained);

    let strings = build("strings");
    assert!(place(&strings, 0.0, corner).mass_contained);
    assert!(place(&strings, 0.0, DVec3::new(0.1005, 0.0, 0.0)).mass_contained);
    assert!(!place(&strings, 0.0, DVec3::new(0.1015, 0.0, 0.0)).mass_contained);
    let c = DVec3::new(0.125, 0.0, 0.0);
    assert!(!place(&strings, 0.0, c).mass_contained);
    assert!(place(&strings, FRAC_PI_4, c).mass_contained);
    // Sanity of the setup: the seed robot's mass starts g m / k below its rest point.
    let m0 = seed.state.bodies[seed.mass.unwrap().0].position;
    close(
        "start sag",
        seed.state.bodies[seed.frame.0].position.z - m0.z,
        STANDARD_GRAVITY / 200.0,
    );
}
