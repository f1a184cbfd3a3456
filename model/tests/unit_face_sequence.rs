//! `face_sequence.rs`: the open-loop face sequence against the geometry of an ideal roll.
//!
//! Closed forms: a prism of n sides rolls straight and returns to its rest pose after n tips, a
//! cube after 4; an icosahedron zig-zagging left and right in turn along a strip of faces
//! returns after 10 (a belt of 10 distinct faces about a 5-fold axis). Each Q_j must put a
//! face flat on the ground (Q_j (0, 0, -1) is a face's outward normal: in the world the drive
//! is the rest pose's, so the ground's downward direction in frame coordinates is Q_j's image
//! of it), and consecutive faces share an edge. Tolerance 1e-9 on unit vectors (10 products of
//! rotations, round-off about 1e-15).

use glam::{DQuat, DVec3};
use polyroll_model::Robot;
use polyroll_model::face_sequence::FaceSequence;
use polyroll_model::presets::preset;
use std::f64::consts::TAU;

fn robot(preset_name: &str, sets: &[&str]) -> Robot {
    let mut all = vec!["drive.reference=\"sequence\"".to_string()];
    all.extend(sets.iter().map(|s| s.to_string()));
    Robot::build(&preset(preset_name, &all).unwrap()).unwrap()
}

fn sequence(r: &Robot) -> FaceSequence {
    r.drive
        .as_ref()
        .and_then(|d| d.face_reference.as_ref())
        .and_then(|f| f.sequence.clone())
        .expect("a sequence reference")
}

/// The faces the sequence rests on, in order, checking that each Q_j puts a face down.
fn faces_down(r: &Robot, s: &FaceSequence) -> Vec<usize> {
    let poly = r.geometry.polyhedron();
    s.turns()
        .iter()
        .map(|q| {
            let down = *q * DVec3::NEG_Z;
            let (k, face) = poly
                .faces()
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.normal.dot(down).total_cmp(&b.1.normal.dot(down)))
                .unwrap();
            assert!(
                (face.normal - down).length() < 1e-9,
                "Q_j (0,0,-1) = {down} is no face normal (nearest {})",
                face.normal
            );
            k
        })
        .collect()
}

fn share_an_edge(r: &Robot, a: usize, b: usize) -> bool {
    let f = r.geometry.polyhedron().faces();
    f[a].vertices
        .iter()
        .filter(|v| f[b].vertices.contains(v))
        .count()
        == 2
}

#[test]
fn the_loops_close_after_the_closed_form_number_of_tips() {
    for (name, sets, tips) in [
        ("prototype-icosahedron", vec![], 10),
        ("octagon-rolling", vec![], 8),
        ("icosahedron-rolling", vec!["frame.shape=\"cube\""], 4),
    ] {
        let r = robot(name, &sets);
        let s = sequence(&r);
        assert_eq!(s.len(), tips, "{name} {sets:?}");
        assert!(s.turns()[0].abs_diff_eq(DQuat::IDENTITY, 1e-15));
        let faces = faces_down(&r, &s);
        assert_eq!(faces[0], r.geometry.bottom_face());
        assert_eq!(faces[1], r.geometry.front_face());
        for j in 0..tips {
            let (a, b) = (faces[j], faces[(j + 1) % tips]);
            assert!(
                share_an_edge(&r, a, b),
                "{name}: faces {a} and {b} of step {j}"
            );
        }
        let mut distinct = faces.clone();
        distinct.sort_unstable();
        distinct.dedup();
        assert_eq!(distinct.len(), tips, "{name}: a face repeats in {faces:?}");
    }
}

/// Every platonic frame closes its loop (no error), with faces that share edges in turn.
#[test]
fn every_solid_closes_its_loop() {
    for shape in [
        "tetrahedron",
        "cube",
        "octahedron",
        "dodecahedron",
        "icosahedron",
    ] {
        let set = format!("frame.shape=\"{shape}\"");
        // (No drive amplitude: the tetrahedron's inradius barely holds the mass.)
        let r = robot(
            "icosahedron-rolling",
            &[
                &set,
                "drive.r1=0.0",
                "drive.r2=0.0",
                "drive.offset=[0.0, 0.0]",
            ],
        );
        let s = sequence(&r);
        let faces = faces_down(&r, &s);
        for j in 0..s.len() {
            assert!(
                share_an_edge(&r, faces[j], faces[(j + 1) % s.len()]),
                "{shape}"
            );
        }
    }
}

/// The drive aims +x at the edge it tips over next: in the world (the frame at pose
/// R_j = Z(psi_j) Q_j^-1, resting on face j), +x of the drive points from face j's centre to the
/// midpoint of the edge it shares with face j+1, projected on the ground.
#[test]
fn each_face_aims_the_drive_at_its_exit_edge() {
    let r = robot("prototype-icosahedron", &[]);
    let s = sequence(&r);
    let faces = faces_down(&r, &s);
    let poly = r.geometry.polyhedron();
    for j in 0..s.len() {
        let (a, b) = (faces[j], faces[(j + 1) % s.len()]);
        let shared: Vec<DVec3> = poly.faces()[a]
            .vertices
            .iter()
            .filter(|v| poly.faces()[b].vertices.contains(v))
            .map(|&v| poly.vertices()[v])
            .collect();
        let centre = poly.faces()[a]
            .vertices
            .iter()
            .map(|&v| poly.vertices()[v])
            .sum::<DVec3>()
            / 3.0;
        // In frame coordinates, the drive's +x is Q_j x; it must point along the face from its
        // centre to the shared edge's midpoint.
        let aim = (0.5 * (shared[0] + shared[1]) - centre).normalize();
        let x = s.turns()[j] * DVec3::X;
        assert!(
            (x - aim).length() < 1e-9,
            "face {a}: drive x {x}, edge {aim}"
        );
    }
}

/// j(t): 0 before the start and through the first cycle; one face a cycle (or every m cycles)
/// after; the switch phase sigma moves the switch earlier by sigma / w.
#[test]
fn the_face_index_follows_the_drive_cycles() {
    let r = robot(
        "prototype-icosahedron",
        &["drive.omega=10.0", "drive.start_time=1.0"],
    );
    let s = sequence(&r);
    let t_cycle = TAU / 10.0;
    assert_eq!(s.index(0.5), 0);
    assert_eq!(s.index(1.0 + 0.99 * t_cycle), 0);
    assert_eq!(s.index(1.0 + 1.01 * t_cycle), 1);
    assert_eq!(
        s.index(1.0 + 10.5 * t_cycle),
        0,
        "the loop wraps after N = 10"
    );
    assert_eq!(s.loop_cycles(), 10);
    let r = robot(
        "prototype-icosahedron",
        &[
            "drive.omega=10.0",
            "drive.start_time=1.0",
            "drive.switch_phase=1.0",
            "drive.cycles_per_face=2",
        ],
    );
    let s = sequence(&r);
    assert_eq!(s.loop_cycles(), 20);
    // Switch when w (t - 1) + 1 = 2 pi * 2: t = 1 + (4 pi - 1) / 10.
    let t_switch = 1.0 + (2.0 * TAU - 1.0) / 10.0;
    assert_eq!(s.index(t_switch - 1e-6), 0);
    assert_eq!(s.index(t_switch + 1e-6), 1);
}

#[test]
fn sequence_settings_are_checked() {
    let error = |sets: &[&str]| {
        let all: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
        preset("prototype-icosahedron", &all)
            .and_then(|c| Robot::build(&c).map(|_| ()))
            .unwrap_err()
            .to_string()
    };
    let e = error(&["drive.switch_phase=1.0"]);
    assert!(e.contains("drive.reference = \"sequence\""), "{e}");
    let e = error(&["drive.reference=\"sequence\"", "drive.cycles_per_face=9"]);
    assert!(
        e.contains("drive.cycles_per_face") && e.contains("1..=8"),
        "{e}"
    );
    let e = error(&["drive.reference=\"sequence\"", "drive.switch_phase=7.0"]);
    assert!(e.contains("drive.switch_phase") && e.contains("7"), "{e}");
}
