//! Frame geometry and mass properties against closed forms.
//!
//! Every quantity that `FrameGeometry` derives from the vertices is compared with its textbook
//! closed form (written out below, l the edge length, phi = (1 + sqrt 5)/2), and the report's
//! Table 1 and MATLAB `ri/rfi/rfs` values are evaluated and compared (the errata of
//! `docs/errata_table1.md`; run with `--nocapture` to print the table).

use glam::{DMat3, DQuat, DVec3};
use polyroll_model::frame::report::{matlab_edge_arrays, table1_front_edge};
use polyroll_model::frame::{BackFeature, FrameGeometry, FrameInertia, FrameShape};
use std::f64::consts::PI;

const TOL: f64 = 1e-12;

fn close(what: &str, got: f64, want: f64) {
    assert!(
        (got - want).abs() <= TOL * want.abs().max(1.0),
        "{what}: got {got:.15}, closed form {want:.15}"
    );
}

fn sqrt(x: f64) -> f64 {
    x.sqrt()
}

/// The closed forms of one platonic solid, for edge length l.
struct Closed {
    shape: FrameShape,
    inradius: f64,
    midradius: f64,
    circumradius: f64,
    face_inradius: f64,
    face_circumradius: f64,
    volume: f64,
    dihedral: f64,
    back: BackFeature,
    faces: usize,
    /// Solid, shell and rod-frame moment of inertia about any centroidal axis (isotropic),
    /// per unit mass, in m^2.
    solid: f64,
    shell: f64,
    rods: f64,
}

/// Closed forms (l = edge length). The isotropic moments of inertia of a platonic solid:
/// * solid: tetrahedron l^2/20, cube l^2/6, octahedron l^2/10, dodecahedron
///   l^2 (95 + 39 sqrt 5)/300, icosahedron l^2 phi^2/10 (tabulated);
/// * shell, derived: each face (mass m/F, a regular p-gon of circumradius R_f at distance r_i)
///   has C = (m/F) (c c^T + in-plane second moment), in-plane polar moment per unit mass
///   R_f^2 (1 + 2 cos^2(pi/p))/6. Summed over a symmetric set C = tr(C)/3 1, so
///   I = (2/3) tr(C)/m m = (2/3) m [r_i^2 + R_f^2 (1 + 2 cos^2(pi/p))/6];
///   cube: (2/3)(l^2/4 + l^2/6) = 5 l^2/18;
/// * rods, derived: each edge (mass m/E, midpoint at the midradius r_m, direction u) has
///   C = (m/E) (M M^T + l^2/12 u u^T), so I = (2/3) m (r_m^2 + l^2/12);
///   cube: 12 rods, (2/3)(l^2/2 + l^2/12) = 7 l^2/18 (by hand: 4 rods parallel to z at
///   distance^2 l^2/2 give m l^2/6, 8 rods across z give 8 (m/12)(l^2/12 + l^2/4) = 2 m l^2/9).
fn platonic(shape: FrameShape, l: f64) -> Closed {
    let phi = (1.0 + sqrt(5.0)) / 2.0;
    let s3 = sqrt(3.0);
    let s5 = sqrt(5.0);
    let (inradius, midradius, circumradius, face_inradius, face_circumradius, volume, dihedral) =
        match shape {
            FrameShape::Tetrahedron => (
                l / sqrt(24.0),
                l / sqrt(8.0),
                l * sqrt(6.0) / 4.0,
                l * s3 / 6.0,
                l / s3,
                l.powi(3) / (6.0 * sqrt(2.0)),
                (1.0f64 / 3.0).acos(),
            ),
            FrameShape::Cube => (
                l / 2.0,
                l / sqrt(2.0),
                l * s3 / 2.0,
                l / 2.0,
                l / sqrt(2.0),
                l.powi(3),
                PI / 2.0,
            ),
            FrameShape::Octahedron => (
                l / sqrt(6.0),
                l / 2.0,
                l / sqrt(2.0),
                l * s3 / 6.0,
                l / s3,
                l.powi(3) * sqrt(2.0) / 3.0,
                (-1.0f64 / 3.0).acos(),
            ),
            FrameShape::Dodecahedron => (
                l * sqrt(250.0 + 110.0 * s5) / 20.0,
                l * (3.0 + s5) / 4.0,
                l * s3 * (1.0 + s5) / 4.0,
                l * sqrt(25.0 + 10.0 * s5) / 10.0,
                l * sqrt(50.0 + 10.0 * s5) / 10.0,
                l.powi(3) * (15.0 + 7.0 * s5) / 4.0,
                (-1.0 / s5).acos(),
            ),
            FrameShape::Icosahedron => (
                l * (3.0 * s3 + sqrt(15.0)) / 12.0,
                l * (1.0 + s5) / 4.0,
                l * sqrt(10.0 + 2.0 * s5) / 4.0,
                l * s3 / 6.0,
                l / s3,
                l.powi(3) * 5.0 * (3.0 + s5) / 12.0,
                (-s5 / 3.0).acos(),
            ),
            FrameShape::Prism { .. } => unreachable!(),
        };
    // F faces, each a regular p-gon.
    let (faces, p) = match shape {
        FrameShape::Tetrahedron => (4, 3.0),
        FrameShape::Cube => (6, 4.0),
        FrameShape::Octahedron => (8, 3.0),
        FrameShape::Dodecahedron => (12, 5.0),
        FrameShape::Icosahedron => (20, 3.0),
        FrameShape::Prism { .. } => unreachable!(),
    };
    let solid = l
        * l
        * match shape {
            FrameShape::Tetrahedron => 1.0 / 20.0,
            FrameShape::Cube => 1.0 / 6.0,
            FrameShape::Octahedron => 1.0 / 10.0,
            FrameShape::Dodecahedron => (95.0 + 39.0 * s5) / 300.0,
            FrameShape::Icosahedron => phi * phi / 10.0,
            FrameShape::Prism { .. } => unreachable!(),
        };
    let cos2 = (PI / p).cos().powi(2);
    let shell =
        2.0 / 3.0 * (inradius * inradius + face_circumradius.powi(2) * (1.0 + 2.0 * cos2) / 6.0);
    let rods = 2.0 / 3.0 * (midradius * midradius + l * l / 12.0);
    Closed {
        shape,
        inradius,
        midradius,
        circumradius,
        face_inradius,
        face_circumradius,
        volume,
        dihedral,
        back: if shape == FrameShape::Cube {
            BackFeature::Edge
        } else {
            BackFeature::Vertex
        },
        faces,
        solid,
        shell,
        rods,
    }
}

/// The rest pose: bottom face normal exactly -z, min z of the vertices = -r_i, front edge the
/// bottom-face vertices at the largest x, both at the same x.
fn check_rest_pose(g: &FrameGeometry) {
    let bottom = &g.polyhedron().faces()[g.bottom_face()];
    assert_eq!(bottom.normal, DVec3::NEG_Z, "{}", g.shape());
    let z_min = g.vertices().iter().map(|p| p.z).fold(f64::MAX, f64::min);
    close("min z = -r_i", z_min, -g.inradius());
    // centroid at the origin
    let mean = g.vertices().iter().sum::<DVec3>() / g.vertices().len() as f64;
    assert!(mean.length() < TOL * g.edge_length(), "{mean}");
    let (ex, ez) = g.front_edge();
    close("e_z = -r_i", ez, -g.inradius());
    let front: Vec<DVec3> = bottom
        .vertices
        .iter()
        .map(|&i| g.vertices()[i])
        .filter(|p| p.x == ex)
        .collect();
    assert_eq!(
        front.len(),
        2,
        "front edge: two vertices at exactly x = e_x"
    );
    assert_eq!(front[0].z, front[1].z);
    assert!(
        (front[0] - front[1]).cross(DVec3::Y).length() < TOL,
        "front edge parallel to y"
    );
    close("|front edge| = l", (front[0] - front[1]).length(), {
        match g.shape() {
            FrameShape::Prism { length, .. } => *length,
            _ => g.edge_length(),
        }
    });
    close("tip angle", g.tip_angle_rad(), (ex / g.inradius()).atan());
    close("rolling radius", g.rolling_radius(), ex.hypot(g.inradius()));
    assert_eq!(
        g.face_index(DQuat::IDENTITY, DVec3::Z),
        g.bottom_face(),
        "rests on the bottom face"
    );
    // Tipping forward once over E = rotating by the exterior angle pi - delta about +y
    // (right-handed: w = +y carries the top, +z, toward +x) puts the front face down.
    let tip = DQuat::from_rotation_y(PI - g.dihedral_angle_rad());
    assert_eq!(g.face_index(tip, DVec3::Z), g.front_face());
    let n = tip * g.polyhedron().faces()[g.front_face()].normal;
    assert!((n - DVec3::NEG_Z).length() < 1e-12, "{n}");
}

fn inertia_close(what: &str, got: DMat3, want: DMat3) {
    let scale = want
        .abs()
        .to_cols_array()
        .iter()
        .fold(0.0f64, |a, b| a.max(*b));
    for (a, b) in got.to_cols_array().iter().zip(want.to_cols_array()) {
        assert!(
            (a - b).abs() <= 1e-12 * scale,
            "{what}: got {got:?}, closed form {want:?}"
        );
    }
}

#[test]
fn prisms_match_closed_forms() {
    let (l, length) = (0.25, 0.3);
    for n in 3..=10 {
        let shape = FrameShape::Prism { sides: n, length };
        let g = FrameGeometry::new(&shape, l).unwrap();
        let a = PI / n as f64;
        // Closed forms of the regular n-gon prism:
        let r_i = l / (2.0 * a.tan()); //           polygon inradius
        let big_r = l / (2.0 * a.sin()); //         polygon circumradius
        let volume = n as f64 * l * l * length / (4.0 * a.tan()); // n l^2 L / (4 tan(pi/n))
        let dihedral = (n as f64 - 2.0) * PI / n as f64; // polygon interior angle
        close("prism r_i", g.inradius(), r_i);
        close("prism R", g.polygon_circumradius().unwrap(), big_r);
        close(
            "prism circumradius",
            g.circumradius(),
            big_r.hypot(length / 2.0),
        );
        close(
            "prism midradius (axis to side midpoints)",
            g.midradius(),
            r_i,
        );
        close("prism face inradius", g.face_inradius(), l / 2.0);
        close(
            "prism face circumradius",
            g.face_circumradius(),
            l.hypot(length) / 2.0,
        );
        close("prism volume", g.volume(), volume);
        close("prism dihedral", g.dihedral_angle_rad(), dihedral);
        close("prism e_x = l/2", g.front_edge().0, l / 2.0);
        close("prism e_z", g.front_edge().1, -r_i);
        close("prism back x", g.back_edge().0, -l / 2.0);
        assert_eq!(g.back_feature(), BackFeature::Edge);
        assert_eq!(g.face_count(), n + 2);
        assert_eq!(g.face_normals().len(), n + 2);
        close("prism tip angle = pi/n", g.tip_angle_rad(), a);
        close("prism rolling radius = R", g.rolling_radius(), big_r);
        check_rest_pose(&g);
        // Table 1's prism row is right.
        let (tx, ty) = table1_front_edge(&shape, l);
        close("Table 1 prism X", tx, l / 2.0);
        close("Table 1 prism Y", ty, -r_i);
    }
}

#[test]
fn prism_face_index_follows_the_roll() {
    for n in 3..=10 {
        let g = FrameGeometry::new(
            &FrameShape::Prism {
                sides: n,
                length: 0.3,
            },
            0.25,
        )
        .unwrap();
        let step = 2.0 * PI / n as f64;
        let normals: Vec<DVec3> = g.face_normals().collect();
        // The side faces next to the bottom one: toward +x (across E) and toward -x.
        let next_forward = g.front_face();
        let nf = normals[next_forward];
        assert!((nf - DVec3::new(step.sin(), 0.0, -step.cos())).length() < TOL);
        let next_back = (0..normals.len())
            .find(|&k| (normals[k] - DVec3::new(-step.sin(), 0.0, -step.cos())).length() < TOL)
            .unwrap();
        assert_eq!(g.face_index(DQuat::IDENTITY, DVec3::Z), g.bottom_face());
        // Rolling toward +x is a rotation about +y (w x (0, 0, r) = (w r, 0, 0) for w = +y).
        let forward = DQuat::from_rotation_y(step);
        assert_eq!(g.face_index(forward, DVec3::Z), next_forward, "n = {n}");
        // A rotation by 2 pi/n about -y rolls the frame backward, onto the face toward -x.
        let backward = DQuat::from_axis_angle(DVec3::NEG_Y, step);
        assert_eq!(g.face_index(backward, DVec3::Z), next_back, "n = {n}");
        // Any rotation closer to the rest pose than half a step keeps the bottom face.
        let small = DQuat::from_rotation_y(0.49 * step);
        assert_eq!(g.face_index(small, DVec3::Z), g.bottom_face());
        // The ground normal is what counts: on a ground tilted by a whole step the rest pose
        // rests on the neighbour.
        let tilted = DQuat::from_rotation_y(-step) * DVec3::Z;
        assert_eq!(g.face_index(DQuat::IDENTITY, tilted), next_forward);
    }
}

#[test]
fn platonic_solids_match_closed_forms() {
    for l in [1.0, 0.25] {
        for shape in FrameShape::PLATONIC {
            let c = platonic(shape, l);
            let g = FrameGeometry::new(&c.shape, l).unwrap();
            let what = |q: &str| format!("{} {q} (l = {l})", shape.name());
            close(&what("inradius"), g.inradius(), c.inradius);
            close(&what("midradius"), g.midradius(), c.midradius);
            close(&what("circumradius"), g.circumradius(), c.circumradius);
            close(&what("face inradius"), g.face_inradius(), c.face_inradius);
            close(
                &what("face circumradius"),
                g.face_circumradius(),
                c.face_circumradius,
            );
            close(&what("volume"), g.volume(), c.volume);
            close(&what("dihedral"), g.dihedral_angle_rad(), c.dihedral);
            close(
                &what("e_x = face inradius"),
                g.front_edge().0,
                c.face_inradius,
            );
            close(&what("e_z = -r_i"), g.front_edge().1, -c.inradius);
            let back_x = match c.back {
                BackFeature::Edge => -c.face_inradius,
                BackFeature::Vertex => -c.face_circumradius,
            };
            assert_eq!(g.back_feature(), c.back, "{}", what("back feature"));
            close(&what("back x"), g.back_edge().0, back_x);
            close(&what("back z"), g.back_edge().1, -c.inradius);
            assert_eq!(g.face_count(), c.faces);
            assert!(g.polygon_circumradius().is_none());
            check_rest_pose(&g);
            // every face is at distance r_i from the centroid
            for f in g.polyhedron().faces() {
                close(&what("face offset"), f.offset, c.inradius);
            }
        }
    }
}

#[test]
fn rest_pose_is_deterministic() {
    for shape in FrameShape::PLATONIC {
        let a = FrameGeometry::new(&shape, 0.3).unwrap();
        let b = FrameGeometry::new(&shape, 0.3).unwrap();
        assert_eq!(a, b);
    }
    // The cube needs no rotation at all.
    let cube = FrameGeometry::new(&FrameShape::Cube, 1.0).unwrap();
    assert!(cube.rest_rotation().angle_between(DQuat::IDENTITY) < 1e-15);
}

#[test]
fn mass_models_match_closed_forms() {
    let m = 1.7;
    for l in [1.0, 0.25] {
        for shape in FrameShape::PLATONIC {
            let c = platonic(shape, l);
            let g = FrameGeometry::new(&shape, l).unwrap();
            for (model, per_mass) in [
                (FrameInertia::Solid, c.solid),
                (FrameInertia::Shell, c.shell),
                (FrameInertia::Rods, c.rods),
            ] {
                let mp = g.mass_properties(m, &model).unwrap();
                assert!(mp.center_of_mass().length() < 1e-14, "{shape} {model:?}");
                inertia_close(
                    &format!("{shape} {model:?}"),
                    mp.inertia(),
                    DMat3::from_diagonal(DVec3::splat(m * per_mass)),
                );
            }
        }
        // The cube by hand: solid m l^2/6, shell 5 m l^2/18, rods 7 m l^2/18.
        let cube = FrameGeometry::new(&FrameShape::Cube, l).unwrap();
        for (model, k) in [
            (FrameInertia::Solid, 1.0 / 6.0),
            (FrameInertia::Shell, 5.0 / 18.0),
            (FrameInertia::Rods, 7.0 / 18.0),
        ] {
            let i = cube.mass_properties(m, &model).unwrap().inertia();
            close(&format!("cube {model:?} Ixx"), i.x_axis.x, k * m * l * l);
            close(&format!("cube {model:?} Izz"), i.z_axis.z, k * m * l * l);
        }
    }
}

#[test]
fn solid_prism_inertia_matches_the_rimless_wheel_formula() {
    let (m, l, length) = (0.69, 0.25, 0.3);
    for n in 3..=10 {
        let g = FrameGeometry::new(&FrameShape::Prism { sides: n, length }, l).unwrap();
        let a = PI / n as f64;
        let big_r = l / (2.0 * a.sin());
        // About the axis (physics.md): I_c = m R^2 (1 + 2 cos^2(pi/n)) / 6. Across it: the
        // polygon's in-plane moments are isotropic (half the polar one) plus the extrusion's
        // m L^2 / 12.
        let i_axis = m * big_r * big_r * (1.0 + 2.0 * a.cos().powi(2)) / 6.0;
        let i_across = i_axis / 2.0 + m * length * length / 12.0;
        let mp = g.mass_properties(m, &FrameInertia::Solid).unwrap();
        inertia_close(
            &format!("solid prism n = {n}"),
            mp.inertia(),
            DMat3::from_diagonal(DVec3::new(i_across, i_axis, i_across)),
        );
    }
}

#[test]
fn explicit_moments_and_bad_input() {
    let g = FrameGeometry::new(&FrameShape::Icosahedron, 0.25).unwrap();
    let mp = g
        .mass_properties(0.5, &FrameInertia::Principal([0.01, 0.02, 0.025]))
        .unwrap();
    assert_eq!(
        mp.inertia(),
        DMat3::from_diagonal(DVec3::new(0.01, 0.02, 0.025))
    );
    let e = g
        .mass_properties(0.5, &FrameInertia::Principal([0.01, 0.01, 0.05]))
        .unwrap_err();
    assert!(
        e.to_string()
            .starts_with("frame.inertia = [0.01, 0.01, 0.05]"),
        "{e}"
    );
    let e = g
        .mass_properties(0.5, &FrameInertia::Principal([0.01, -1.0, 0.01]))
        .unwrap_err();
    assert!(e.to_string().starts_with("frame.inertia[1] = -1"), "{e}");
    let e = g.mass_properties(0.0, &FrameInertia::Solid).unwrap_err();
    assert!(e.to_string().starts_with("frame.mass = 0"), "{e}");
    let e = FrameGeometry::new(&FrameShape::Cube, f64::INFINITY).unwrap_err();
    assert!(e.to_string().starts_with("frame.edge_length = inf"), "{e}");
    let e = FrameGeometry::new(
        &FrameShape::Prism {
            sides: 70,
            length: 0.3,
        },
        0.25,
    )
    .unwrap_err();
    assert!(e.to_string().starts_with("frame.sides = 70"), "{e}");
    // serde forms
    for (text, want) in [
        ("\"solid\"", FrameInertia::Solid),
        ("\"shell\"", FrameInertia::Shell),
        ("\"rods\"", FrameInertia::Rods),
        ("[1.0,2.0,2.5]", FrameInertia::Principal([1.0, 2.0, 2.5])),
    ] {
        let got: FrameInertia = serde_json::from_str(text).unwrap();
        assert_eq!(got, want);
        assert_eq!(serde_json::to_string(&want).unwrap(), text);
    }
    assert!(serde_json::from_str::<FrameInertia>("\"hollow\"").is_err());
}

#[test]
fn report_mass_law() {
    // m_f = n (0.037 + 0.368 l): the C++ listing's octagon, l = 0.25 m.
    close(
        "report law",
        polyroll_model::frame::report_frame_mass(8, 0.25),
        8.0 * (0.037 + 0.368 * 0.25),
    );
}

/// The errata: every entry of Table 1 and of the MATLAB ri/rfi/rfs arrays, as printed, against
/// the value derived from the vertices (l = 1). Which entries are wrong is pinned here; the
/// printed table is `docs/errata_table1.md`.
#[test]
fn errata_table1_and_matlab_arrays() {
    let l = 1.0;
    let ok = |a: f64, b: f64| (a - b).abs() < 1e-12;
    let mark = |right: bool| if right { "right" } else { "WRONG" };
    println!("Table 1 (l = 1): shape | X printed | X derived | Y printed | Y derived");
    let mut wrong_table1 = Vec::new();
    let prism = FrameShape::Prism {
        sides: 8,
        length: 0.3,
    };
    for shape in std::iter::once(prism).chain(FrameShape::PLATONIC) {
        let g = FrameGeometry::new(&shape, l).unwrap();
        let (tx, ty) = table1_front_edge(&shape, l);
        let (ex, ez) = g.front_edge();
        println!(
            "  {:13} | {tx:.6} | {ex:.6} {} | {ty:.6} | {ez:.6} {}",
            shape.name(),
            mark(ok(tx, ex)),
            mark(ok(ty, ez))
        );
        if !ok(tx, ex) {
            wrong_table1.push(format!("{} X", shape.name()));
        }
        if !ok(ty, ez) {
            wrong_table1.push(format!("{} Y", shape.name()));
        }
    }
    assert_eq!(
        wrong_table1,
        [
            "tetrahedron X",
            "tetrahedron Y",
            "octahedron X",
            "octahedron Y",
            "dodecahedron X",
            "dodecahedron Y",
            "icosahedron X",
            "icosahedron Y"
        ]
    );
    // The rows swap the inradius and the face inradius (tetrahedron, octahedron,
    // icosahedron); the dodecahedron's X is its inradius and its Y minus the face
    // circumradius.
    for shape in [
        FrameShape::Tetrahedron,
        FrameShape::Octahedron,
        FrameShape::Icosahedron,
    ] {
        let g = FrameGeometry::new(&shape, l).unwrap();
        let (tx, ty) = table1_front_edge(&shape, l);
        close("swapped X", tx, g.inradius());
        close("swapped Y", ty, -g.face_inradius());
    }
    let d = FrameGeometry::new(&FrameShape::Dodecahedron, l).unwrap();
    let (tx, ty) = table1_front_edge(&FrameShape::Dodecahedron, l);
    close("dodecahedron X = r_i", tx, d.inradius());
    close(
        "dodecahedron Y = -face circumradius",
        ty,
        -d.face_circumradius(),
    );

    println!(
        "MATLAB arrays (l = 1): shape | ri printed/derived | rfi printed/derived | rfs (element-wise) vs face circumradius, back x derived"
    );
    let mut wrong_matlab = Vec::new();
    for shape in FrameShape::PLATONIC {
        let g = FrameGeometry::new(&shape, l).unwrap();
        let a = matlab_edge_arrays(&shape).unwrap();
        println!(
            "  {:13} | {:.6} / {:.6} {} | {:.6} / {:.6} {} | {:.6} / {:.6} {}, back x = {:.6} ({})",
            shape.name(),
            a.ri,
            g.inradius(),
            mark(ok(a.ri, g.inradius())),
            a.rfi,
            g.face_inradius(),
            mark(ok(a.rfi, g.face_inradius())),
            a.rfs,
            g.face_circumradius(),
            mark(ok(a.rfs, g.face_circumradius())),
            g.back_edge().0,
            g.back_feature().name(),
        );
        if !ok(a.ri, g.inradius()) {
            wrong_matlab.push(format!("{} ri", shape.name()));
        }
        if !ok(a.rfi, g.face_inradius()) {
            wrong_matlab.push(format!("{} rfi", shape.name()));
        }
        if !ok(a.rfs, g.face_circumradius()) {
            wrong_matlab.push(format!("{} rfs", shape.name()));
        }
        // As the back edge's x (eb = [rfs, -ri, 0]) rfs has the wrong sign for every solid,
        // and for the cube also the wrong magnitude (the back of a square is an edge at -l/2).
        assert!(g.back_edge().0 < 0.0 && a.rfs > 0.0);
    }
    assert_eq!(wrong_matlab, ["dodecahedron rfi"]);
    close(
        "MATLAB dodecahedron rfi = pentagon circumradius",
        matlab_edge_arrays(&FrameShape::Dodecahedron).unwrap().rfi,
        d.face_circumradius(),
    );
}

/// `face_index_near` gives the full search's face from any hint: for every shape, 4 000
/// orientations (spread by a low-discrepancy sequence, plus turns about each face normal's
/// neighbours' edges that end within 1e-7 rad of the half-angle bound theta_k / 2 on both
/// sides), every hint, and a ground normal of length 1 and 3, tilted or not.
#[test]
fn face_index_near_agrees_with_the_search_from_every_hint() {
    let shapes = [
        FrameShape::Prism {
            sides: 3,
            length: 0.3,
        },
        FrameShape::Prism {
            sides: 8,
            length: 0.2,
        },
        FrameShape::Tetrahedron,
        FrameShape::Cube,
        FrameShape::Octahedron,
        FrameShape::Dodecahedron,
        FrameShape::Icosahedron,
    ];
    // Orientations: a Halton-like spread of axis-angle rotations.
    let frac = |x: f64| x - x.floor();
    let mut orientations: Vec<DQuat> = (1..=4000)
        .map(|i| {
            let i = i as f64;
            let (u, v, w) = (
                frac(i * 0.618_033_988_75),
                frac(i * 0.754_877_666_25),
                frac(i * 0.569_840_290_99),
            );
            let z = 2.0 * u - 1.0;
            let phi = 2.0 * PI * v;
            let axis = DVec3::new(
                (1.0 - z * z).sqrt() * phi.cos(),
                (1.0 - z * z).sqrt() * phi.sin(),
                z,
            );
            DQuat::from_axis_angle(axis, PI * w)
        })
        .collect();
    for shape in &shapes {
        let g = FrameGeometry::new(shape, 0.25).unwrap();
        let normals: Vec<DVec3> = g.face_normals().collect();
        // Turns that bring a face's neighbour direction to just inside and outside the bound:
        // down = -Z in the world; rest on face k (its normal turned to -Z), then tip toward
        // the closest other normal by theta_k / 2 +- 1e-7.
        let mut near_bound = Vec::new();
        for (k, nk) in normals.iter().enumerate() {
            let (j, cos) = normals
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != k)
                .map(|(j, nj)| (j, nk.dot(*nj)))
                .fold((k, -2.0), |a, b| if b.1 > a.1 { b } else { a });
            let theta = cos.clamp(-1.0, 1.0).acos();
            let rest = DQuat::from_rotation_arc(*nk, DVec3::NEG_Z);
            let axis = (rest * *nk).cross(rest * normals[j]).normalize();
            for delta in [-1e-7, 1e-7] {
                near_bound.push(DQuat::from_axis_angle(axis, 0.5 * theta + delta) * rest);
            }
        }
        orientations.truncate(4000);
        orientations.extend(near_bound);
        for ground in [
            DVec3::Z,
            3.0 * DVec3::Z,
            DQuat::from_rotation_y(0.2) * DVec3::Z,
        ] {
            for q in &orientations {
                let full = g.face_index(*q, ground);
                for hint in 0..normals.len() + 1 {
                    assert_eq!(
                        g.face_index_near(*q, ground, hint),
                        full,
                        "{shape:?}, hint {hint}, orientation {q:?}, ground {ground:?}"
                    );
                }
            }
        }
    }
}
