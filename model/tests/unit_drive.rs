//! `drive.rs` and the drive encodings (`drive.encoding`, resolved when the robot is built)
//! against the report's Eq. 2-6 and its C++ listing, evaluated by hand here.
//!
//! Tolerance 1e-12 relative: every value is a handful of floating-point operations on O(1)
//! numbers; the presets' numbers are exact decimal results of the listing's decoding.

mod common;

use common::{close, close_v};

use glam::DVec3;
use polyroll_model::Robot;
use polyroll_model::drive::Ellipse;
use polyroll_model::engine::STANDARD_GRAVITY;
use polyroll_model::presets::preset;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_6, PI, TAU};

fn robot(name: &str, sets: &[&str]) -> Robot {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Robot::build(&preset(name, &sets).unwrap()).unwrap()
}

/// Eq. 2 at its vertices: at phase w t + theta0 = 0 (mod 2 pi) the rest point is r1 along the
/// ellipse's angle phi, q = r1 (cos phi, 0, sin phi), moving at w r2 (-sin phi, 0, cos phi); a
/// quarter period later q = r2 (-sin phi, 0, cos phi), moving at -w r1 (cos phi, 0, sin phi).
/// Before start_time it rests at the centre.
#[test]
fn ellipse_vertices_and_velocities() {
    let (w, r1, r2, phi, theta0) = (12.0, 0.04, 0.015, 0.3, 0.7);
    let e = Ellipse {
        omega: w,
        r1,
        r2,
        phi,
        theta0,
        heading: 0.0,
        start_time: 0.5,
    };
    let major = DVec3::new(phi.cos(), 0.0, phi.sin());
    let minor = DVec3::new(-phi.sin(), 0.0, phi.cos());
    let t0 = (2.0 * TAU - theta0) / w;
    let (q, v) = e.offset_and_velocity(t0);
    close_v("q at phase 0", q, major * r1);
    close_v("dq/dt at phase 0", v, minor * (w * r2));
    let t1 = t0 + FRAC_PI_2 / w;
    let (q, v) = e.offset_and_velocity(t1);
    close_v("q at phase pi/2", q, minor * r2);
    close_v("dq/dt at phase pi/2", v, major * (-w * r1));
    close_v("Eq. 3", e.acceleration(t1), minor * (-w * w * r2));
    let (q, v) = e.offset_and_velocity(0.499);
    assert_eq!((q, v), (DVec3::ZERO, DVec3::ZERO), "before start_time");
    close("reach", e.reach(), 0.04);
}

/// Eq. 2 traces an ellipse of semi-axes r1, r2 turned by phi, with period 2 pi / w: turned back
/// by -phi every point satisfies (x'/r1)^2 + (z'/r2)^2 = 1, and q(t + 2 pi/w) = q(t). The
/// heading turns only the horizontal part about z: the manual icosahedron listing's
/// activeOffset = (x cos(pi/6), x cos(pi/6) tan(pi/6), z) (its preset has heading pi/6).
#[test]
fn ellipse_shape_period_and_heading() {
    let r = robot("seed-icosahedron-manual", &[]);
    let d = r.drive.as_ref().unwrap();
    let e = d.ellipse;
    close("heading", e.heading, FRAC_PI_6);
    let flat = Ellipse { heading: 0.0, ..e };
    let (r1, r2) = (0.03, 0.01);
    let tilted = Ellipse {
        r1,
        r2,
        heading: 0.0,
        ..e
    };
    let period = TAU / e.omega;
    for k in 0..50 {
        let t = e.start_time + k as f64 * 0.0123;
        let q = tilted.offset(t);
        let (c, s) = (e.phi.cos(), e.phi.sin());
        let (x, z) = (c * q.x + s * q.z, -s * q.x + c * q.z);
        close("on the ellipse", (x / r1).powi(2) + (z / r2).powi(2), 1.0);
        close_v("periodic", tilted.offset(t + period), q);
        let (h, f) = (e.offset(t), flat.offset(t));
        close_v(
            "heading",
            h,
            DVec3::new(
                f.x * FRAC_PI_6.cos(),
                f.x * FRAC_PI_6.cos() * FRAC_PI_6.tan(),
                f.z,
            ),
        );
    }
}

/// `relative` (Eq. 5-6) on `seed-matlab-single` (octagon, l = 0.25 m, so r_i = l (1 + sqrt 2) / 2;
/// r_m = 0.0875 m, w = 11.5 rad/s): p0 = [0.084, 0.03] (r_i - r_m - g/w^2) (the report's y is
/// our z), r = [0.4, 0.03] (r_i - r_m - |p0|).
#[test]
fn relative_encoding_is_eq5_and_eq6() {
    let r = robot("seed-matlab-single", &[]);
    let d = r.drive.as_ref().unwrap();
    let r_i = 0.25 * (1.0 + 2f64.sqrt()) / 2.0;
    let s0 = r_i - 0.0875 - STANDARD_GRAVITY / (11.5 * 11.5);
    let p0 = DVec3::new(0.084 * s0, 0.0, 0.03 * s0);
    close_v("p0 (Eq. 5)", d.centre, p0);
    let room = r_i - 0.0875 - p0.length();
    close("r1 (Eq. 6)", d.ellipse.r1, 0.4 * room);
    close("r2 (Eq. 6)", d.ellipse.r2, 0.03 * room);
    close("phi", d.ellipse.phi, 0.17);
    close("omega", d.ellipse.omega, 11.5);
}

/// The report's Table 4 genes through the C++ `fitness_function`, by hand: each gene maps
/// linearly onto the listing's range (offsetRel [-0.3, 0.3], r1Rel [0.1, 0.4], r2Rel
/// [-0.4, 0.4], phi [-0.3, 0.8], omega [12, 15], l [0.2, 0.4], mm [0.8, 2.0], k [50, 200]);
/// ri = l / (2 tan(pi/8)), offset = offsetRel * ri (the second gene along the prism axis y),
/// reduced_ri = ri - rm - |offset| - mm g[2] / k with g[2] = -9.81 (the sag added), r = rRel *
/// reduced_ri; mf = n (0.037 + 0.368 l); the ball starts at p_shape_0 + offset + (0, 0, mm
/// g[2] / k) with p_shape_0 = (0, 0, ri). `seed-octagon-table4` built must give all of them.
/// (Table 4 prints r1Rel = 0.9516, which the gene 0.28386 does not give: 0.185158.)
#[test]
fn report_cpp_encoding_reproduces_the_listing_decoding_of_table4() {
    let genes = [
        0.52907, 0.93011, 0.28386, 0.88972, 0.07475, 0.3932, 0.30971, 0.45771, 0.4859,
    ];
    let lin = |g: f64, lo: f64, hi: f64| (hi - lo) * g + lo;
    let l = lin(genes[6], 0.2, 0.4);
    let offset_rel = [lin(genes[0], -0.3, 0.3), lin(genes[1], -0.3, 0.3)];
    let (r1_rel, r2_rel) = (lin(genes[2], 0.1, 0.4), lin(genes[3], -0.4, 0.4));
    let phi = lin(genes[4], -0.3, 0.8);
    let omega = lin(genes[5], 12.0, 15.0);
    let mm = lin(genes[7], 0.8, 2.0);
    let k = lin(genes[8], 50.0, 200.0);
    let (n, rm, g2) = (8.0, 0.12, -9.81);
    let ri = l / (2.0 * (PI / n).tan());
    let offset = DVec3::new(offset_rel[0] * ri, offset_rel[1] * ri, 0.0);
    let reduced = ri - rm - offset.length() - mm * g2 / k;

    let r = robot("seed-octagon-table4", &[]);
    let d = r.drive.as_ref().unwrap();
    close(
        "r1Rel as printed in the preset",
        r.config.drive.as_ref().unwrap().r1,
        r1_rel,
    );
    close("l", r.config.frame.edge_length, l);
    close("mf", r.frame_mass, n * (0.037 + 0.368 * l));
    close("mm", r.moving_mass.unwrap().0, mm);
    close("r_i", r.geometry.inradius(), ri);
    close_v("offset", d.centre, offset);
    close("r1", d.ellipse.r1, r1_rel * reduced);
    close("r2", d.ellipse.r2, r2_rel * reduced);
    close("phi", d.ellipse.phi, phi);
    close("omega", d.ellipse.omega, omega);
    close("theta", d.ellipse.theta0, 3.0 * PI / 2.0);
    close("drive starts at", d.ellipse.start_time, 1.0);
    let polyroll_model::suspension::Suspension::Spring { stiffness, .. } = d.suspension else {
        panic!("seed spring expected");
    };
    close("stiffness", stiffness, k);
    let ball = r.state.bodies[r.mass.unwrap().0].position;
    close_v(
        "p_ball_0",
        ball,
        DVec3::new(0.0, 0.0, ri) + offset + DVec3::new(0.0, 0.0, mm * g2 / k),
    );
}

/// The listing's two encoding quirks switched off: `offset_gene_along_axis = false` puts the
/// second offset gene on the vertical (p0 = (x, 0, second) r_i), `sag_added = false` subtracts
/// the sag m_m g / k from the room left for the ellipse instead of adding it:
/// reduced = r_i - r_m - |p0| - m_m g / k (values of `seed-octagon-table4`).
#[test]
fn report_cpp_quirks_switched_off() {
    let r = robot(
        "seed-octagon-table4",
        &[
            "mass.quirks.offset_gene_along_axis=false",
            "mass.quirks.sag_added=false",
        ],
    );
    let d = r.drive.as_ref().unwrap();
    let ri = 0.261942 / (2.0 * (PI / 8.0).tan());
    let p0 = DVec3::new(0.017442 * ri, 0.0, 0.258066 * ri);
    close_v("p0", d.centre, p0);
    let reduced = ri - 0.12 - p0.length() - 1.349252 * 9.81 / 122.885;
    close("r1", d.ellipse.r1, 0.185158 * reduced);
    close("r2", d.ellipse.r2, 0.311776 * reduced);
}

/// `absolute` (the default): the numbers are metres as written, offset = [x, z] and
/// offset_axial = y (the manual icosahedron: offset (0.02, 0.005, 0) in the listing's
/// x, y, z with z up).
#[test]
fn absolute_encoding_is_metres() {
    let r = robot("seed-icosahedron-manual", &[]);
    let d = r.drive.as_ref().unwrap();
    close_v("p0", d.centre, DVec3::new(0.02, 0.005, 0.0));
    close("r1", d.ellipse.r1, 0.02);
    close("r2", d.ellipse.r2, 0.0);
    close("omega = 2.25 Hz", d.ellipse.omega, 2.25 * TAU);
}
