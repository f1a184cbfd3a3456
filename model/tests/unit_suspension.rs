//! `suspension.rs` against hand-computed forces: states are built by hand (frame and mass
//! placed, turned and moving as chosen), so each force, torque and energy follows from the force
//! law alone (Hooke: F = k * stretch; a spring of 200 N/m stretched 0.05 m pulls with 10 N).
//!
//! Tolerance 1e-12 (N, N m, J, m): the values are a few products of O(1) numbers, round-off is
//! about 1e-16.

mod common;

use common::{close, close_v};

use glam::{DQuat, DVec3};
use polyroll_model::Robot;
use polyroll_model::config::from_toml_str;
use polyroll_model::drive::Ellipse;
use polyroll_model::engine::{BodyState, State};
use polyroll_model::presets::preset;
use polyroll_model::suspension::{Drive, StringLengths, StringSchedule, Suspension, Trim};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};
use std::sync::Arc;

/// An ellipse drive; `start_time` 0 unless said (so q(0) sits at phase theta0).
fn ellipse(omega: f64, r1: f64, r2: f64, start_time: f64) -> Ellipse {
    Ellipse {
        omega,
        r1,
        r2,
        phi: 0.0,
        theta0: 0.0,
        heading: 0.0,
        start_time,
    }
}

/// A spring suspension between body 0 (frame) and body 1 (mass).
fn spring_drive(
    k: f64,
    c: f64,
    rotates: bool,
    arm_includes_ellipse: bool,
    centre: DVec3,
    e: Ellipse,
) -> Drive {
    Drive {
        suspension: Suspension::Spring {
            stiffness: k,
            damping: c,
            rotates_with_frame: rotates,
            arm_includes_ellipse,
        },
        centre,
        ellipse: e,
        frame: 0,
        mass: 1,
        face_reference: None,
    }
}

fn state(t: f64, frame: BodyState, mass: BodyState) -> State {
    State {
        time: t,
        bodies: vec![frame, mass],
        ..Default::default()
    }
}

/// The `seed` spring (zero length, k = 200 N/m) with the mass hanging 0.05 m below its rest
/// point x_f + p0 (before the drive starts): the spring pulls the mass up with k * 0.05 = 10 N
/// and the frame down with 10 N; the listing's torque arm is p0 = (0.02, 0, -0.01):
/// p0 x (0, 0, -10) = (0, 0.2, 0) N m; elastic energy 1/2 k 0.05^2 = 0.25 J. A 3-4-5 stretch
/// (0.03, 0, 0.04) gives the same 10 N along -(0.6, 0, 0.8).
#[test]
fn seed_spring_force_torque_and_energy() {
    let p0 = DVec3::new(0.02, 0.0, -0.01);
    let d = spring_drive(200.0, 0.0, false, false, p0, ellipse(10.0, 0.05, 0.0, 1.0));
    let x_f = DVec3::new(0.3, 0.0, 0.3);
    let rest = x_f + p0;
    let (on_mass, on_frame, torque, max_f, energy) = d.forces(
        0.5,
        &state(
            0.5,
            BodyState::at(x_f),
            BodyState::at(rest - DVec3::new(0.0, 0.0, 0.05)),
        ),
    );
    close_v("on mass", on_mass, DVec3::new(0.0, 0.0, 10.0));
    close_v("on frame", on_frame, DVec3::new(0.0, 0.0, -10.0));
    close_v("torque", torque, DVec3::new(0.0, 0.2, 0.0));
    close("largest force", max_f, 10.0);
    close("energy", energy, 0.25);

    let (on_mass, _, _, max_f, energy) = d.forces(
        0.5,
        &state(
            0.5,
            BodyState::at(x_f),
            BodyState::at(rest + DVec3::new(0.03, 0.0, 0.04)),
        ),
    );
    close_v("3-4-5 stretch", on_mass, DVec3::new(-6.0, 0.0, -8.0));
    close("3-4-5 force", max_f, 10.0);
    close("3-4-5 energy", energy, 0.25);
}

/// The rest point's offset p0 = (0.05, 0, 0) with the frame turned by pi/2 about +y (which takes
/// +x to -z): the listing's world-fixed rest point stays at x_f + (0.05, 0, 0), so a mass at the
/// centroid is pulled with k * 0.05 = 10 N along +x; a rest point turning with the frame (`body`,
/// or the quirk off) is at x_f + (0, 0, -0.05): 10 N along -z.
#[test]
fn world_fixed_and_frame_fixed_rest_points() {
    let p0 = DVec3::new(0.05, 0.0, 0.0);
    let x_f = DVec3::new(1.0, 0.0, 0.3);
    let frame = BodyState {
        orientation: DQuat::from_rotation_y(FRAC_PI_2),
        ..BodyState::at(x_f)
    };
    let s = state(0.0, frame, BodyState::at(x_f));
    for (rotates, want) in [(false, DVec3::X), (true, DVec3::NEG_Z)] {
        let d = spring_drive(200.0, 0.0, rotates, true, p0, ellipse(10.0, 0.05, 0.0, 1.0));
        close_v("force on mass", d.forces(0.0, &s).0, want * 10.0);
        close_v("rest point", d.rest_point(0.0, &s), x_f + want * 0.05);
    }
}

/// The listing's torque arm leaves out the moving part q(t): with p0 = (0, 0, -0.03) and the
/// drive at phase 0 (q = (r1, 0, 0) = (0.04, 0, 0)), the mass hanging 0.05 m below the rest
/// point loads the frame with (0, 0, -10) N; the arm p0 gives p0 x F = 0 (collinear), the full
/// arm p0 + q = (0.04, 0, -0.03) gives (0.04, 0, -0.03) x (0, 0, -10) = (0, 0.4, 0) N m.
#[test]
fn torque_arm_with_and_without_the_ellipse() {
    let p0 = DVec3::new(0.0, 0.0, -0.03);
    let rest = p0 + DVec3::new(0.04, 0.0, 0.0);
    let s = state(
        0.0,
        BodyState::at(DVec3::ZERO),
        BodyState::at(rest - DVec3::new(0.0, 0.0, 0.05)),
    );
    for (full_arm, want) in [(false, 0.0), (true, 0.4)] {
        let d = spring_drive(
            200.0,
            0.0,
            false,
            full_arm,
            p0,
            ellipse(10.0, 0.04, 0.0, 0.0),
        );
        let (on_mass, _, torque, _, _) = d.forces(0.0, &s);
        close_v("force on mass", on_mass, DVec3::new(0.0, 0.0, 10.0));
        close_v("torque", torque, DVec3::new(0.0, want, 0.0));
    }
}

/// Damping c = 3 N s/m acts on the mass's velocity relative to the rest point's:
/// - a frame spinning at 2 rad/s about +y carries a frame-fixed rest point at arm (0.05, 0, 0)
///   with w x arm = (0, 0, -0.1) m/s: a mass at rest there is dragged with 3 * 0.1 = 0.3 N along
///   -z; a world-fixed rest point does not move with the spin: no force;
/// - a common translation (frame and mass both at 0.5 m/s along x) gives no force;
/// - the drive itself moves the rest point at phase 0 with dq/dt = w (0, 0, r2) =
///   10 * (0, 0, 0.02) = (0, 0, 0.2) m/s (Eq. 2 differentiated): 3 * 0.2 = 0.6 N along +z.
#[test]
fn damping_acts_on_the_velocity_relative_to_the_rest_point() {
    let arm = DVec3::new(0.05, 0.0, 0.0);
    let v = DVec3::new(0.5, 0.0, 0.0);
    let frame = BodyState {
        velocity: v,
        angular_velocity: DVec3::new(0.0, 2.0, 0.0),
        ..BodyState::at(DVec3::ZERO)
    };
    let mass = BodyState {
        velocity: v,
        ..BodyState::at(arm)
    };
    let s = state(0.0, frame, mass);
    for (rotates, want) in [(true, -0.3), (false, 0.0)] {
        let d = spring_drive(
            200.0,
            3.0,
            rotates,
            true,
            arm,
            ellipse(10.0, 0.04, 0.02, 1.0),
        );
        close_v("spin drag", d.forces(0.0, &s).0, DVec3::new(0.0, 0.0, want));
    }
    let d = spring_drive(
        200.0,
        3.0,
        false,
        true,
        DVec3::ZERO,
        ellipse(10.0, 0.0, 0.02, 0.0),
    );
    // At phase 0, q = (r1, 0, 0) = 0: the mass sits on the rest point, at rest.
    let s = state(0.0, BodyState::at(DVec3::ZERO), BodyState::at(DVec3::ZERO));
    close_v("drive drag", d.forces(0.0, &s).0, DVec3::new(0.0, 0.0, 0.6));
}

/// The `heading` reference turns the drive about the ground normal toward the bottom face's
/// edge most nearly along +x. An icosahedron (`icosahedron-rolling`) yawed by 40 deg has the
/// outward directions of its bottom triangle's edges at 40, 160 and 280 deg, so the drive is
/// turned by O = R_z(40 deg): the rest point is x_f + O (p0 + q(t)), and, the frame being at
/// rest, it moves at O dq/dt. With the mass held at the rest point and at rest, the damping
/// force on it is c O dq/dt (c = the preset's mass.damping).
///
/// (This found a bug, fixed in suspension.rs: the damping used dq/dt unturned, `qd` for
/// `o * qd`, so the drag pointed along the unturned drive.)
#[test]
fn heading_reference_turns_the_rest_point_and_its_velocity() {
    let r = Robot::build(&preset("icosahedron-rolling", &[]).unwrap()).unwrap();
    let d = r.drive.clone().unwrap();
    let Suspension::Spring { damping, .. } = d.suspension else {
        panic!("body suspension expected")
    };
    let yaw = DQuat::from_rotation_z(40f64.to_radians());
    let mut s = r.state.clone();
    let (f, m) = (r.frame.0, r.mass.unwrap().0);
    s.bodies[f].orientation = yaw * s.bodies[f].orientation;
    let x_f = s.bodies[f].position;
    let cfg = r.config.drive.as_ref().unwrap();
    let p0 = DVec3::new(cfg.offset[0], 0.0, cfg.offset[1]);
    let t = 2.0;
    let (w, r1, r2, phi) = (cfg.omega, cfg.r1, cfg.r2, cfg.phi);
    let a = w * t + cfg.theta0;
    // Eq. 2 and its time derivative.
    let q = DVec3::new(
        r1 * a.cos() * phi.cos() - r2 * a.sin() * phi.sin(),
        0.0,
        r1 * a.cos() * phi.sin() + r2 * a.sin() * phi.cos(),
    );
    let dq = w * DVec3::new(
        -r1 * a.sin() * phi.cos() - r2 * a.cos() * phi.sin(),
        0.0,
        -r1 * a.sin() * phi.sin() + r2 * a.cos() * phi.cos(),
    );
    let rest = x_f + yaw * (p0 + q);
    close_v("rest point", d.rest_point(t, &s), rest);
    s.time = t;
    s.bodies[m] = BodyState::at(rest);
    close_v("damping force", d.forces(t, &s).0, yaw * dq * damping);
}

/// A drive referenced to the face the frame rests on (`octagon-rolling`, `drive.reference =
/// "face"`) keeps its orientation to the ground: after the octagon has rolled by exactly k
/// faces (k pi/4 about +y, k = -3..8), the face sensor's rotation undoes the frame's, so the
/// rest point is x_f + p0 + q(t) in world axes, as at the start.
#[test]
fn face_reference_keeps_the_drive_fixed_to_the_ground() {
    let r = Robot::build(&preset("octagon-rolling", &[]).unwrap()).unwrap();
    let d = r.drive.clone().unwrap();
    let cfg = r.config.drive.as_ref().unwrap();
    let p0 = DVec3::new(cfg.offset[0], 0.0, cfg.offset[1]);
    let t = 3.0;
    let q = d.ellipse.offset(t);
    for k in -3..=8 {
        let mut s = r.state.clone();
        s.bodies[r.frame.0].orientation = DQuat::from_rotation_y(k as f64 * FRAC_PI_4);
        let x_f = s.bodies[r.frame.0].position;
        close_v(
            &format!("rolled {k} faces"),
            d.rest_point(t, &s) - x_f,
            p0 + q,
        );
    }
}

/// Two strings along +-x (anchors at +-0.2 m, k_s = 100 N/m, spring rest length L_s0 = 0.03 m,
/// pretension T0 = 5 N, exit radius r_e = 0.02 m), the frame at rest at the origin:
/// - mass on the drive path: each spring is stretched T0 / k_s = 0.05 m: 5 N each way, net 0,
///   energy 2 * 1/2 * 100 * 0.05^2 = 0.25 J (whatever r_e);
/// - mass 0.01 m toward +x: the strings' lengths L = 0.2 - 0.02 - 0.03 - 0.05 = 0.10 m, so
///   stretches 0.04 and 0.06 m: 4 N toward +x, 6 N toward -x, net -2 N = -2 k_s * 0.01;
/// - mass 0.06 m toward +x: the +x string would be compressed by 0.01 m but a string only pulls
///   (0 N); the -x one pulls with 100 * 0.11 = 11 N: net -11 N (a spring that pushed would
///   give -12 N), energy 1/2 * 100 * 0.11^2 = 0.605 J.
/// - the frame yawed by pi/2 turns the anchors to +-y: a mass 0.01 m toward +y feels -2 N on y.
#[test]
fn strings_pull_only_with_pretension_and_rest_length() {
    let d = Drive {
        suspension: Suspension::Strings {
            anchors: vec![DVec3::new(0.2, 0.0, 0.0), DVec3::new(-0.2, 0.0, 0.0)],
            exits: vec![DVec3::X, DVec3::NEG_X],
            exit_radius: 0.02,
            stiffness: 100.0,
            rest_length: 0.03,
            pretension: 5.0,
            damping: 0.0,
            schedule: None,
            trims: vec![],
        },
        centre: DVec3::ZERO,
        ellipse: ellipse(10.0, 0.0, 0.0, 0.0),
        frame: 0,
        mass: 1,
        face_reference: None,
    };
    let at = |frame: BodyState, x: DVec3| d.forces(0.0, &state(0.0, frame, BodyState::at(x)));
    let still = BodyState::at(DVec3::ZERO);
    let (on_mass, on_frame, torque, max_t, energy) = at(still, DVec3::ZERO);
    close_v("balanced", on_mass, DVec3::ZERO);
    close_v("balanced frame", on_frame, DVec3::ZERO);
    close_v("balanced torque", torque, DVec3::ZERO);
    close("pretension", max_t, 5.0);
    close("pretension energy", energy, 0.25);
    let (on_mass, on_frame, _, max_t, energy) = at(still, DVec3::new(0.01, 0.0, 0.0));
    close_v("restoring", on_mass, DVec3::new(-2.0, 0.0, 0.0));
    close_v("reaction", on_frame, DVec3::new(2.0, 0.0, 0.0));
    close("restoring max", max_t, 6.0);
    close(
        "restoring energy",
        energy,
        0.5 * 100.0 * (0.04f64.powi(2) + 0.06f64.powi(2)),
    );
    let (on_mass, _, _, max_t, energy) = at(still, DVec3::new(0.06, 0.0, 0.0));
    close_v("slack", on_mass, DVec3::new(-11.0, 0.0, 0.0));
    close("slack max", max_t, 11.0);
    close("slack energy", energy, 0.605);
    let yawed = BodyState {
        orientation: DQuat::from_rotation_z(FRAC_PI_2),
        ..still
    };
    let (on_mass, _, _, _, _) = at(yawed, DVec3::new(0.0, 0.01, 0.0));
    close_v("yawed", on_mass, DVec3::new(0.0, -2.0, 0.0));
}

/// Fixed lengths from outside.
#[derive(Debug)]
struct Fixed(Vec<f64>);

impl StringLengths for Fixed {
    fn lengths(&self, _t: f64, out: &mut [f64]) {
        out.copy_from_slice(&self.0);
    }
}

/// Scheduled string lengths replace the drive's (docs: a negative length acts as 0): anchors at
/// +-0.2 m, exit radius 0, L_s0 = 0.03 m, k_s = 100 N/m, the mass at the centre, lengths
/// [0.1, -1]: the +x spring is stretched 0.2 - 0.1 - 0.03 = 0.07 m (7 N toward +x), the -x one
/// 0.2 - 0 - 0.03 = 0.17 m (17 N toward -x): net -10 N, largest 17 N.
#[test]
fn scheduled_string_lengths() {
    let d = Drive {
        suspension: Suspension::Strings {
            anchors: vec![DVec3::new(0.2, 0.0, 0.0), DVec3::new(-0.2, 0.0, 0.0)],
            exits: vec![DVec3::X, DVec3::NEG_X],
            exit_radius: 0.0,
            stiffness: 100.0,
            rest_length: 0.03,
            pretension: 5.0,
            damping: 0.0,
            schedule: Some(StringSchedule(Arc::new(Fixed(vec![0.1, -1.0])))),
            trims: vec![],
        },
        centre: DVec3::ZERO,
        ellipse: ellipse(10.0, 0.0, 0.0, 0.0),
        frame: 0,
        mass: 1,
        face_reference: None,
    };
    let s = state(0.0, BodyState::at(DVec3::ZERO), BodyState::at(DVec3::ZERO));
    let (on_mass, _, _, max_t, _) = d.forces(0.0, &s);
    close_v("scheduled", on_mass, DVec3::new(-10.0, 0.0, 0.0));
    close("scheduled max", max_t, 17.0);
}

/// A string's force on the frame acts along the line from the mass centre (exit radius 0) to
/// the anchor, so its torque about the centroid equals (p_m - x_f) x F as well as A x F. One
/// string to A = (0.2, 0, 0), mass at (0, 0, -0.05): length |A - p| = sqrt(0.0425), the drive's
/// string length L = 0.2 - 0.03 - 0.05 = 0.12 m, tension T = 100 (sqrt(0.0425) - 0.15) N.
#[test]
fn string_torque_acts_along_the_string() {
    let a = DVec3::new(0.2, 0.0, 0.0);
    let d = Drive {
        suspension: Suspension::Strings {
            anchors: vec![a],
            exits: vec![DVec3::X],
            exit_radius: 0.0,
            stiffness: 100.0,
            rest_length: 0.03,
            pretension: 5.0,
            damping: 0.0,
            schedule: None,
            trims: vec![],
        },
        centre: DVec3::ZERO,
        ellipse: ellipse(10.0, 0.0, 0.0, 0.0),
        frame: 0,
        mass: 1,
        face_reference: None,
    };
    let p = DVec3::new(0.0, 0.0, -0.05);
    let s = state(0.0, BodyState::at(DVec3::ZERO), BodyState::at(p));
    let (on_mass, on_frame, torque, max_t, _) = d.forces(0.0, &s);
    let tension = 100.0 * (0.0425f64.sqrt() - 0.15);
    close("tension", max_t, tension);
    close_v("on mass", on_mass, (a - p).normalize() * tension);
    close_v("torque = p x F", torque, p.cross(on_frame));
    close_v("torque = A x F", torque, a.cross(on_frame));
}

/// The seed quirk switches chosen in the configuration reach the suspension: an octagon with
/// p0 = (0.05, 0, 0) m (absolute), k = 200 N/m, turned by pi/2 about +y, the mass at the
/// centroid. `world_fixed_rest_point` = true (the listing): 10 N along +x; false: the offset
/// turns with the frame, 10 N along -z. A `body` suspension ignores the quirks: -z.
#[test]
fn seed_quirks_from_the_configuration() {
    let build = |suspension: &str, world_fixed: bool| {
        let text = format!(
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
stiffness = 200.0
suspension = "{suspension}"
[mass.quirks]
world_fixed_rest_point = {world_fixed}
[drive]
omega = 10.0
r1 = 0.0
offset = [0.05, 0.0]
"#
        );
        Robot::build(&from_toml_str(&text, &[]).unwrap()).unwrap()
    };
    for (suspension, world_fixed, want) in [
        ("seed", true, DVec3::X),
        ("seed", false, DVec3::NEG_Z),
        ("body", true, DVec3::NEG_Z),
    ] {
        let r = build(suspension, world_fixed);
        let mut s = r.state.clone();
        s.bodies[r.frame.0].orientation = DQuat::from_rotation_y(FRAC_PI_2);
        s.bodies[r.mass.unwrap().0].position = s.bodies[r.frame.0].position;
        let f = r.drive.as_ref().unwrap().forces(0.0, &s).0;
        close_v(&format!("{suspension} {world_fixed}"), f, want * 10.0);
    }
    // pi/2 is not special: at pi/3 the turned offset is (0.05 cos, 0, -0.05 sin).
    let r = build("body", true);
    let mut s = r.state.clone();
    s.bodies[r.frame.0].orientation = DQuat::from_rotation_y(PI / 3.0);
    s.bodies[r.mass.unwrap().0].position = s.bodies[r.frame.0].position;
    let want = DVec3::new((PI / 3.0).cos(), 0.0, -(PI / 3.0).sin()) * 10.0;
    close_v(
        "body pi/3",
        r.drive.as_ref().unwrap().forces(0.0, &s).0,
        want,
    );
}

/// The strings' damper acts on each spring's stretch rate (docs: T = max(0, k_s s + c ds/dt)).
/// A mass that rides the drive path exactly, c(t) = p0 + q(t), keeps every stretch at
/// T0 / k_s (the servo lengths L_i(t) are set for that path), so ds/dt = 0 and the damper does
/// nothing: two strings along +-x, the drive (r1 = 0, r2 = 0.02 m, phi = pi/2, w = 10 rad/s)
/// moving the mass along -x at w r2 = 0.2 m/s through the centre, c = 4 N s/m: each string
/// pulls with T0 = 5 N, net 0.
#[test]
fn strings_damping_is_idle_on_the_drive_path() {
    let e = Ellipse {
        phi: FRAC_PI_2,
        ..ellipse(10.0, 0.0, 0.02, 0.0)
    };
    let d = Drive {
        suspension: Suspension::Strings {
            anchors: vec![DVec3::new(0.2, 0.0, 0.0), DVec3::new(-0.2, 0.0, 0.0)],
            exits: vec![DVec3::X, DVec3::NEG_X],
            exit_radius: 0.0,
            stiffness: 100.0,
            rest_length: 0.03,
            pretension: 5.0,
            damping: 4.0,
            schedule: None,
            trims: vec![],
        },
        centre: DVec3::ZERO,
        ellipse: e,
        frame: 0,
        mass: 1,
        face_reference: None,
    };
    // Eq. 2 with r1 = 0, phi = pi/2: q = (-r2 sin a, 0, 0), dq/dt = (-w r2 cos a, 0, 0); at
    // a = w t = 0: q = 0 and dq/dt = (-0.2, 0, 0) m/s.
    let (q, dq) = d.ellipse.offset_and_velocity(0.0);
    close_v("q(0)", q, DVec3::ZERO);
    close_v("dq/dt(0)", dq, DVec3::new(-0.2, 0.0, 0.0));
    let mass = BodyState {
        velocity: dq,
        ..BodyState::at(q)
    };
    let s = state(0.0, BodyState::at(DVec3::ZERO), mass);
    let (on_mass, _, _, max_t, _) = d.forces(0.0, &s);
    close_v("no drag on the drive path", on_mass, DVec3::ZERO);
    close("tension", max_t, 5.0);
}

/// The drive path's lengths L_i(t) = |A_i - c(t) - u_i r_e| - L_s0 - T0 / k_s, handed back as a
/// schedule (whose rates are the central difference of its lengths).
#[derive(Debug)]
struct DrivePathLengths {
    anchors: Vec<DVec3>,
    exits: Vec<DVec3>,
    exit_radius: f64,
    offset: f64,
    ellipse: Ellipse,
}

impl StringLengths for DrivePathLengths {
    fn lengths(&self, t: f64, out: &mut [f64]) {
        let (q, _) = self.ellipse.offset_and_velocity(t);
        for ((o, a), u) in out.iter_mut().zip(&self.anchors).zip(&self.exits) {
            *o = (*a - q - *u * self.exit_radius).length() - self.offset;
        }
    }
}

/// The damper's stretch rate counts the servo's reeling and the exit points' turn with the
/// frame: (1) a mass off the drive path on a turning, moving frame feels the same damped
/// force whether the lengths come from the drive (dL/dt = -e . dq/dt in closed form) or from
/// a schedule of the same lengths (dL/dt by central difference); (2) that force differs from
/// the undamped one by c ds/dt per string, with ds/dt the numerical rate of the stretch
/// |A - E| - L - L_s0 along the motion (the state advanced by +-1e-6 s).
#[test]
fn strings_damping_acts_on_the_stretch_rate() {
    let anchors = vec![
        DVec3::new(0.2, 0.05, 0.0),
        DVec3::new(-0.2, 0.0, 0.03),
        DVec3::new(0.0, 0.0, 0.2),
    ];
    let exits: Vec<DVec3> = anchors.iter().map(|a| a.normalize()).collect();
    let e = Ellipse {
        phi: 0.4,
        ..ellipse(9.0, 0.03, 0.02, 0.0)
    };
    let (k, l0, t0, re) = (100.0, 0.03, 5.0, 0.04);
    let strings = |c: f64, schedule: Option<StringSchedule>| Drive {
        suspension: Suspension::Strings {
            anchors: anchors.clone(),
            exits: exits.clone(),
            exit_radius: re,
            stiffness: k,
            rest_length: l0,
            pretension: t0,
            damping: c,
            schedule,
            trims: vec![],
        },
        centre: DVec3::ZERO,
        ellipse: e,
        frame: 0,
        mass: 1,
        face_reference: None,
    };
    let schedule = StringSchedule(Arc::new(DrivePathLengths {
        anchors: anchors.clone(),
        exits: exits.clone(),
        exit_radius: re,
        offset: l0 + t0 / k,
        ellipse: e,
    }));
    let t = 0.37;
    let frame = BodyState {
        velocity: DVec3::new(0.1, -0.05, 0.02),
        angular_velocity: DVec3::new(0.3, 1.1, -0.4),
        orientation: DQuat::from_rotation_y(0.3),
        ..BodyState::at(DVec3::new(0.01, 0.0, 0.3))
    };
    let mass = BodyState {
        velocity: DVec3::new(-0.2, 0.15, 0.05),
        ..BodyState::at(DVec3::new(0.02, -0.01, 0.31))
    };
    let s = state(t, frame, mass);
    let c = 3.0;
    let drive = strings(c, None).forces(t, &s).0;
    let scheduled = strings(c, Some(schedule)).forces(t, &s).0;
    assert!(
        (drive - scheduled).length() <= 1e-6,
        "drive {drive} vs schedule {scheduled}"
    );
    // Each string's stretch along the motion, by central difference of the state.
    let at = |dt: f64| {
        let f = BodyState {
            position: frame.position + dt * frame.velocity,
            orientation: DQuat::from_scaled_axis(dt * frame.angular_velocity) * frame.orientation,
            ..frame
        };
        let m = BodyState {
            position: mass.position + dt * mass.velocity,
            ..mass
        };
        let (q, _) = e.offset_and_velocity(t + dt);
        anchors
            .iter()
            .zip(&exits)
            .map(|(a, u)| {
                let string = (*a - q - *u * re).length() - l0 - t0 / k;
                let d =
                    (f.position + f.orientation * *a) - (m.position + f.orientation * (*u * re));
                (d.length() - string - l0, d.normalize())
            })
            .collect::<Vec<_>>()
    };
    let (before, now, after) = (at(-1e-6), at(0.0), at(1e-6));
    let mut want = strings(0.0, None).forces(t, &s).0;
    for ((b, n), a) in before.iter().zip(&now).zip(&after) {
        assert!(n.0 > 0.0, "every string taut here");
        let rate = (a.0 - b.0) / 2e-6;
        want += c * rate * n.1;
    }
    assert!(
        (drive - want).length() <= 1e-5 * want.length().max(1.0),
        "damped {drive} vs undamped + c ds/dt {want}"
    );
}

/// The strings follow the drive's reference (a face sensor, or a face sensor and a compass), as
/// the spring suspensions do: for the prototype's 12 strings and every reference, whatever
/// face the frame rests on (random orientations), a mass at the drive's rest point (world, as
/// `rest_point` places it) finds every string at its pretension T0 = 5 N: the servos set the
/// lengths for that point. For the face and heading references the point differs from the
/// frame-fixed one once the frame has turned.
#[test]
fn strings_follow_the_drive_reference() {
    let mut moved = 0;
    for reference in ["frame", "face", "heading", "sequence"] {
        let c = preset(
            "prototype-icosahedron",
            &[
                format!("drive.reference=\"{reference}\""),
                "drive.r1=0.05".into(),
                "drive.offset=[0.02, -0.01]".into(),
            ],
        )
        .unwrap();
        let r = Robot::build(&c).unwrap();
        let d = r.drive.clone().unwrap();
        let frame_fixed = Robot::build(
            &preset(
                "prototype-icosahedron",
                &["drive.r1=0.05".into(), "drive.offset=[0.02, -0.01]".into()],
            )
            .unwrap(),
        )
        .unwrap()
        .drive
        .unwrap();
        for i in 0..20 {
            // Spread poses: axes on a golden-angle spiral, angles and times stepping on.
            let (z, a) = (1.0 - (2 * i + 1) as f64 / 20.0, i as f64 * 2.399_963);
            let axis = DVec3::new(
                (1.0 - z * z).sqrt() * a.cos(),
                (1.0 - z * z).sqrt() * a.sin(),
                z,
            );
            let t = 1.0 + 0.077 * i as f64;
            let mut s = r.state.clone();
            s.time = t;
            s.bodies[r.frame.0].orientation = DQuat::from_axis_angle(axis, 0.3 * (i + 1) as f64);
            s.bodies[r.frame.0].position = DVec3::new(0.3, -0.1, 0.25);
            let rest = d.rest_point(t, &s);
            s.bodies[r.mass.unwrap().0] = BodyState::at(rest);
            let mut tensions = vec![0.0; 12];
            d.string_tensions(t, &s, &mut tensions);
            for (i, tension) in tensions.iter().enumerate() {
                close(&format!("{reference}: string {i}"), *tension, 5.0);
            }
            if (frame_fixed.rest_point(t, &s) - rest).length() > 1e-3 {
                moved += 1;
            }
        }
    }
    assert!(
        moved >= 30,
        "the face and heading references moved the target in {moved} of 40 poses"
    );
}

/// A trim's length and rate from the drive phase's sine and cosine (the angle-addition
/// formulas) are a cos(alpha + phi) and -a w sin(alpha + phi) to round-off, for phases all
/// round the circle and drive phases up to 45 rad; zero before the drive starts. Tolerance
/// 1e-16 m and 1e-15 m/s for a = 4 mm: the direct formula's own argument alpha + phi carries a
/// round-off of 1e-16 of 45 rad.
#[test]
fn a_trim_is_the_cosine_of_the_drive_phase_plus_its_own() {
    let e = Ellipse {
        theta0: 1.5 * PI,
        ..ellipse(9.3, 0.03, 0.02, 0.25)
    };
    for k in 0..64 {
        let phi = -PI + 2.0 * PI * k as f64 / 63.0;
        let trim = Trim::new(0.004, phi);
        for j in 0..50 {
            let t = 0.25 + 0.0973 * j as f64;
            let angle = e.omega * t + e.theta0 + phi;
            let (l, rate) = trim.at(e.phase(t), e.omega);
            assert!((l - 0.004 * angle.cos()).abs() < 1e-16, "phi {phi}, t {t}");
            let want = -0.004 * e.omega * angle.sin();
            assert!((rate - want).abs() < 1e-15, "phi {phi}, t {t}");
        }
        assert_eq!(trim.at(e.phase(0.2), e.omega), (0.0, 0.0));
    }
}

/// A per-servo trim (a, phi) lengthens string K alone by a cos(w t + theta0 + phi) once the
/// drive runs (`mass.strings.trims`): with the mass at the drive's rest point every other string
/// pulls with its pretension T0 = 5 N, string K with T0 - k_s a cos(...) (a longer string is
/// less stretched); before the drive starts, all with T0. Too many trims are refused.
#[test]
fn a_trim_changes_one_strings_length_by_its_cosine() {
    let sets = [
        "mass.strings.trims=[[0.0, 0.0], [0.0, 0.0], [0.004, 0.7]]".to_string(),
        "drive.r1=0.03".into(),
    ];
    let r = Robot::build(&preset("prototype-icosahedron", &sets).unwrap()).unwrap();
    let d = r.drive.clone().unwrap();
    let (k, omega, theta0) = (122.58, d.ellipse.omega, d.ellipse.theta0);
    for t in [0.5, 1.3, 2.05] {
        let mut s = r.state.clone();
        s.time = t;
        let rest = d.rest_point(t, &s);
        s.bodies[r.mass.unwrap().0] = BodyState::at(rest);
        let mut tensions = vec![0.0; 12];
        d.string_tensions(t, &s, &mut tensions);
        for (i, tension) in tensions.iter().enumerate() {
            let want = if i == 2 && t >= 1.0 {
                5.0 - k * 0.004 * (omega * t + theta0 + 0.7).cos()
            } else {
                5.0
            };
            close(&format!("t {t}, string {i}"), *tension, want);
        }
    }
    let too_many = format!("mass.strings.trims=[{}]", vec!["[0.0, 0.0]"; 13].join(", "));
    let e = Robot::build(&preset("prototype-icosahedron", &[too_many]).unwrap()).unwrap_err();
    assert!(e.to_string().contains("at most one per string, 12"), "{e}");
}
