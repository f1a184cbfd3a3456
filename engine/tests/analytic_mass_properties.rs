//! Mass properties of uniform solid convex polyhedra against closed forms, including
//! translated and rotated copies (c' = q c + t, I' = R I R^T).

use glam::{DMat3, DQuat, DVec3};
use polyroll_engine::ConvexPolyhedron;

fn close(a: DMat3, b: DMat3, tol: f64) -> bool {
    (a - b).abs().to_cols_array().iter().all(|x| *x <= tol)
}

fn check_copies(points: &[DVec3], mass: f64, volume: f64, inertia: DMat3) {
    let q = DQuat::from_scaled_axis(DVec3::new(0.4, -1.1, 0.7));
    let t = DVec3::new(0.3, -2.0, 5.0);
    for (rot, shift) in [(DQuat::IDENTITY, DVec3::ZERO), (q, t)] {
        let moved: Vec<DVec3> = points.iter().map(|p| rot * *p + shift).collect();
        let poly = ConvexPolyhedron::from_points(&moved).unwrap();
        let mp = poly.solid_mass_properties(mass).unwrap();
        let scale = inertia
            .abs()
            .to_cols_array()
            .iter()
            .fold(0.0f64, |a, b| a.max(*b));
        assert!((poly.volume() - volume).abs() < 1e-12 * volume.max(1.0));
        assert!((mp.center_of_mass() - shift).length() < 1e-12);
        let r = DMat3::from_quat(rot);
        assert!(
            close(mp.inertia(), r * inertia * r.transpose(), 1e-12 * scale),
            "inertia {:?} vs {:?}",
            mp.inertia(),
            r * inertia * r.transpose()
        );
    }
}

#[test]
fn cuboid_matches_m_over_12() {
    let (a, b, c, m) = (0.4, 0.3, 0.2, 2.0);
    let mut p = Vec::new();
    for x in [-a / 2.0, a / 2.0] {
        for y in [-b / 2.0, b / 2.0] {
            for z in [-c / 2.0, c / 2.0] {
                p.push(DVec3::new(x, y, z));
            }
        }
    }
    let i =
        DMat3::from_diagonal(DVec3::new(b * b + c * c, a * a + c * c, a * a + b * b) * (m / 12.0));
    check_copies(&p, m, a * b * c, i);
}

#[test]
fn cube_matches_m_l2_over_6() {
    let (l, m) = (0.3, 1.5);
    let mut p = Vec::new();
    for x in [-l / 2.0, l / 2.0] {
        for y in [-l / 2.0, l / 2.0] {
            for z in [-l / 2.0, l / 2.0] {
                p.push(DVec3::new(x, y, z));
            }
        }
    }
    check_copies(
        &p,
        m,
        l * l * l,
        DMat3::from_diagonal(DVec3::splat(m * l * l / 6.0)),
    );
}

#[test]
fn regular_tetrahedron_matches_m_l2_over_20() {
    // Alternate corners of a cube of side s: edge l = s sqrt 2.
    let s = 0.25;
    let h = s / 2.0;
    let p = [
        DVec3::new(h, h, h),
        DVec3::new(h, -h, -h),
        DVec3::new(-h, h, -h),
        DVec3::new(-h, -h, h),
    ];
    let l = s * 2f64.sqrt();
    let m = 0.8;
    let volume = l.powi(3) / (6.0 * 2f64.sqrt());
    check_copies(
        &p,
        m,
        volume,
        DMat3::from_diagonal(DVec3::splat(m * l * l / 20.0)),
    );
}

#[test]
fn regular_icosahedron_matches_m_l2_phi2_over_10() {
    // Corners of three orthogonal golden rectangles (0, +-1, +-phi) * l / 2, edge l.
    let phi = (1.0 + 5f64.sqrt()) / 2.0;
    let l = 0.3;
    let mut p = Vec::new();
    for a in [-1.0, 1.0] {
        for b in [-phi, phi] {
            p.push(DVec3::new(0.0, a, b) * (l / 2.0));
            p.push(DVec3::new(a, b, 0.0) * (l / 2.0));
            p.push(DVec3::new(b, 0.0, a) * (l / 2.0));
        }
    }
    let poly = ConvexPolyhedron::from_points(&p).unwrap();
    assert_eq!(
        (
            poly.vertices().len(),
            poly.faces().len(),
            poly.edges().len()
        ),
        (12, 20, 30)
    );
    let m = 0.7;
    let volume = 5.0 * (3.0 + 5f64.sqrt()) / 12.0 * l.powi(3);
    let i = m * l * l * phi * phi / 10.0;
    check_copies(&p, m, volume, DMat3::from_diagonal(DVec3::splat(i)));
}
