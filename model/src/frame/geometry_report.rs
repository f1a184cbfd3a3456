//! The geometry report of a frame (`polyroll geometry`, `polyroll.geometry`): every radius,
//! the volume, the dihedral angle and the edge positions derived from the vertices, beside the
//! report's Table 1 and MATLAB values for the front edge, as rows for a table and one JSON
//! object.

use super::report::{matlab_edge_arrays, table1_front_edge};
use super::{FrameGeometry, FrameShape, report_frame_mass};
use serde::ser::{Serialize, SerializeMap, Serializer};

/// A reported value.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A number, in the row's unit.
    Num(f64),
    /// A count or an index.
    Int(usize),
    /// A name.
    Text(String),
    /// A check.
    Bool(bool),
}

/// One quantity: JSON key, table label, value, unit, and a note for the table.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// snake_case JSON key, unit in the name.
    pub key: String,
    /// Label for a printed table.
    pub label: String,
    /// The value.
    pub value: Value,
    /// Unit of a number.
    pub unit: &'static str,
    /// Note for the table (agreement with the report).
    pub note: String,
    /// Shown in the table (false: JSON only).
    pub table: bool,
}

fn row(key: &str, label: &str, value: Value, unit: &'static str) -> Row {
    Row {
        key: key.into(),
        label: label.into(),
        value,
        unit,
        note: String::new(),
        table: true,
    }
}

/// The quantities, in print order; serialises as one JSON object (`geometry --json`).
#[derive(Debug, Clone, PartialEq)]
pub struct Report(pub Vec<Row>);

impl Serialize for Report {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for r in &self.0 {
            match &r.value {
                Value::Num(x) => map.serialize_entry(&r.key, x)?,
                Value::Int(n) => map.serialize_entry(&r.key, n)?,
                Value::Text(t) => map.serialize_entry(&r.key, t)?,
                Value::Bool(b) => map.serialize_entry(&r.key, b)?,
            }
        }
        map.end()
    }
}

/// Values agree to 1e-9 relative (the report's closed forms against the vertices).
fn agrees(report: f64, derived: f64) -> bool {
    (report - derived).abs() <= 1e-9 * derived.abs().max(1e-12)
}

/// Rows comparing a report value with the derived one: the value (noted in the table) and a
/// JSON-only `<key>_agrees` flag.
fn compare(key: &str, label: &str, report: f64, derived: f64) -> [Row; 2] {
    let ok = agrees(report, derived);
    let mut value = row(key, label, Value::Num(report), "m");
    value.note = if ok {
        "agrees".into()
    } else {
        format!("DISAGREES (derived {})", fmt_num(derived))
    };
    let mut flag = row(&format!("{key}_agrees"), "", Value::Bool(ok), "");
    flag.table = false;
    [value, flag]
}

/// The report of frame `g`: radii, volume, dihedral angle, edges, and the report's Table 1
/// and MATLAB values beside the derived ones.
pub fn rows(g: &FrameGeometry) -> Report {
    use Value::{Int, Num, Text};
    let shape = g.shape();
    let l = g.edge_length();
    let mut r = vec![row("shape", "shape", Text(shape.name().into()), "")];
    if let FrameShape::Prism { sides, length } = *shape {
        r.push(row("sides", "polygon sides n", Int(sides), ""));
        r.push(row(
            "edge_length_m",
            "edge length l (polygon side)",
            Num(l),
            "m",
        ));
        r.push(row("length_m", "prism length (along y)", Num(length), "m"));
    } else {
        r.push(row("edge_length_m", "edge length l", Num(l), "m"));
    }
    r.push(row("face_count", "faces", Int(g.face_count()), ""));
    r.push(row(
        "inradius_m",
        "inradius r_i (centroid to bottom face)",
        Num(g.inradius()),
        "m",
    ));
    let (fi, fc) = if shape.is_prism() {
        (
            "face inradius (face centroid to front edge = l/2)",
            "face circumradius (half the face diagonal)",
        )
    } else {
        ("face inradius", "face circumradius")
    };
    r.push(row("face_inradius_m", fi, Num(g.face_inradius()), "m"));
    r.push(row(
        "face_circumradius_m",
        fc,
        Num(g.face_circumradius()),
        "m",
    ));
    let mid = if shape.is_prism() {
        "midradius (axis to polygon side midpoints)"
    } else {
        "midradius (centroid to edge midpoints)"
    };
    r.push(row("midradius_m", mid, Num(g.midradius()), "m"));
    r.push(row(
        "circumradius_m",
        "circumradius (centroid to farthest vertex)",
        Num(g.circumradius()),
        "m",
    ));
    if let Some(big_r) = g.polygon_circumradius() {
        r.push(row(
            "polygon_circumradius_m",
            "polygon circumradius R (axis to vertex)",
            Num(big_r),
            "m",
        ));
    }
    r.push(row("volume_m3", "volume", Num(g.volume()), "m^3"));
    let dihedral = if shape.is_prism() {
        "dihedral angle (polygon interior angle)"
    } else {
        "dihedral angle"
    };
    r.push(row(
        "dihedral_angle_rad",
        dihedral,
        Num(g.dihedral_angle_rad()),
        "rad",
    ));
    r.push(row(
        "dihedral_angle_deg",
        dihedral,
        Num(g.dihedral_angle_rad().to_degrees()),
        "deg",
    ));
    let (ex, ez) = g.front_edge();
    r.push(row("front_edge_x_m", "front edge E: e_x", Num(ex), "m"));
    r.push(row(
        "front_edge_z_m",
        "front edge E: e_z = -r_i",
        Num(ez),
        "m",
    ));
    let (tx, tz) = table1_front_edge(shape, l);
    r.extend(compare(
        "report_table1_front_edge_x_m",
        "report Table 1: X of E",
        tx,
        ex,
    ));
    r.extend(compare(
        "report_table1_front_edge_z_m",
        "report Table 1: Y of E",
        tz,
        ez,
    ));
    if let Some(a) = matlab_edge_arrays(shape) {
        // The MATLAB listing fixes l = 1; scaled here by l.
        r.extend(compare(
            "report_matlab_rfi_m",
            "report MATLAB rfi * l (front x)",
            a.rfi * l,
            ex,
        ));
        r.extend(compare(
            "report_matlab_ri_m",
            "report MATLAB ri * l (inradius)",
            a.ri * l,
            g.inradius(),
        ));
    }
    let (bx, bz) = g.back_edge();
    r.push(row(
        "back_x_m",
        "rearmost point of bottom face: x",
        Num(bx),
        "m",
    ));
    r.push(row(
        "back_z_m",
        "rearmost point of bottom face: z",
        Num(bz),
        "m",
    ));
    r.push(row(
        "back_feature",
        "rearmost feature",
        Text(g.back_feature().name().into()),
        "",
    ));
    r.push(row(
        "tip_angle_rad",
        "tip angle atan(e_x / r_i)",
        Num(g.tip_angle_rad()),
        "rad",
    ));
    r.push(row(
        "tip_angle_deg",
        "tip angle atan(e_x / r_i)",
        Num(g.tip_angle_rad().to_degrees()),
        "deg",
    ));
    r.push(row(
        "rolling_radius_m",
        "rolling radius (centroid to E)",
        Num(g.rolling_radius()),
        "m",
    ));
    r.push(row(
        "bottom_face",
        "bottom face index",
        Int(g.bottom_face()),
        "",
    ));
    r.push(row(
        "front_face",
        "face across E index",
        Int(g.front_face()),
        "",
    ));
    if let FrameShape::Prism { sides, .. } = *shape {
        r.push(row(
            "report_frame_mass_kg",
            "report mass law n (0.037 + 0.368 l)",
            Num(report_frame_mass(sides, l)),
            "kg",
        ));
    }
    Report(r)
}

/// Six decimals, or scientific for very small or large magnitudes.
pub fn fmt_num(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-3..1e6).contains(&a) {
        format!("{x:.6}")
    } else {
        format!("{x:.6e}")
    }
}
