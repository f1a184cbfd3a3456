//! Configuration: the TOML file a researcher writes (or a built-in preset), every field with a
//! unit, a default and a validated range. Loading is strict: an unknown key, a missing required
//! key, an out-of-range value or an inconsistent design is an error that names the field, its
//! value and the allowed range. `--set a.b=value` overrides apply before validation.

use crate::error::{ModelError, check_positive, check_range};
use serde::{Deserialize, Serialize};

/// A whole configuration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Config {
    /// The frame.
    pub frame: FrameConfig,
    /// The ground.
    #[serde(default)]
    pub ground: GroundConfig,
    /// The moving mass; absent for a passive frame.
    #[serde(default)]
    pub mass: Option<MassConfig>,
    /// The drive of the moving mass; absent for a passive frame.
    #[serde(default)]
    pub drive: Option<DriveConfig>,
    /// Simulation settings.
    #[serde(default)]
    pub sim: SimConfig,
    /// The scenarios of the optimizer's `robust` objective (worst case over all of them).
    #[serde(default)]
    pub robust: Option<RobustConfig>,
    /// The servos that drive the strings, for `schedule` and `play` (their flags override it).
    #[serde(default)]
    pub servos: Option<ServosConfig>,
}

/// `[servos]`: the hardware a strings design is built with, so that a preset carries it (the
/// servo, its supply, the pulley and the poses per cycle); `schedule`'s flags override each.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ServosConfig {
    /// The servo: "ax12" (the prototype's AX-12+), "ax18a" or "mx28"; default "ax12".
    #[serde(default = "default_servo_model")]
    pub model: String,
    /// Supply voltage, in V, within the servo's range (9-12 for the AX servos); default 11.1.
    #[serde(default = "default_servo_voltage")]
    pub voltage: f64,
    /// Pulley radius at the string, in m, (0, 0.5]; absent: the report's Eq. 13 (0.09 m of
    /// string over the horn's 300 deg, 17.2 mm).
    #[serde(default)]
    pub pulley_radius: Option<f64>,
    /// Schedule steps (poses) per drive cycle, 2..=64; default 2 (the report's).
    #[serde(default = "default_servo_steps")]
    pub steps_per_cycle: usize,
}

fn default_servo_model() -> String {
    "ax12".into()
}
fn default_servo_voltage() -> f64 {
    11.1
}
fn default_servo_steps() -> usize {
    2
}

/// `[robust]`: the worst case of the rolling fitness is taken over every combination.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobustConfig {
    /// Ground friction values mu, each [0, 10]; default [0.5, 0.7].
    #[serde(default = "default_robust_friction")]
    pub friction: Vec<f64>,
    /// Time steps, s, each [1e-5, 0.05]; default [0.001, 1/60].
    #[serde(default = "default_robust_dt")]
    pub dt: Vec<f64>,
    /// Factors on the moving mass, each [0.1, 10]; default [0.9, 1.1].
    #[serde(default = "default_robust_scale")]
    pub moving_mass_scale: Vec<f64>,
    /// Factors on the frame mass, each [0.1, 10]; default [0.9, 1.1].
    #[serde(default = "default_robust_scale")]
    pub frame_mass_scale: Vec<f64>,
}

fn default_robust_friction() -> Vec<f64> {
    vec![0.5, 0.7]
}
fn default_robust_dt() -> Vec<f64> {
    vec![0.001, 1.0 / 60.0]
}
fn default_robust_scale() -> Vec<f64> {
    vec![0.9, 1.1]
}

impl Default for RobustConfig {
    fn default() -> Self {
        Self {
            friction: default_robust_friction(),
            dt: default_robust_dt(),
            moving_mass_scale: default_robust_scale(),
            frame_mass_scale: default_robust_scale(),
        }
    }
}

/// `[frame]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrameConfig {
    /// "prism" | "tetrahedron" | "cube" | "octahedron" | "dodecahedron" | "icosahedron".
    pub shape: String,
    /// Polygon sides n of a prism, 3..=64 (prisms only).
    #[serde(default)]
    pub sides: Option<usize>,
    /// Edge length l, in m, (0, 10].
    pub edge_length: f64,
    /// Extrusion length of a prism along y, in m, (0, 100] (prisms only).
    #[serde(default)]
    pub length: Option<f64>,
    /// Frame mass m_f: a number in kg, (0, 1000], or "report_law" for the C++ listing's
    /// m_f = n (0.037 + 0.368 l).
    pub mass: MassValue,
    /// "solid" | "shell" | "rods" | [Ixx, Iyy, Izz] (kg m^2, principal, body frame).
    #[serde(default = "default_inertia")]
    pub inertia: InertiaValue,
}

fn default_inertia() -> InertiaValue {
    InertiaValue::Model("solid".into())
}

/// A frame mass: kilograms or a named law.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum MassValue {
    /// In kg.
    Kg(f64),
    /// "report_law".
    Law(String),
}

/// An inertia model or explicit principal moments.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(
    untagged,
    expecting = "expected a model name (\"solid\" | \"shell\" | \"rods\") or the 3 principal moments \
                 [Ixx, Iyy, Izz] in kg m^2"
)]
pub enum InertiaValue {
    /// "solid" | "shell" | "rods".
    Model(String),
    /// Principal moments [Ixx, Iyy, Izz], kg m^2.
    Principal([f64; 3]),
}

/// `[ground]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundConfig {
    /// Coulomb friction coefficient mu, [0, 10]; default 0.7.
    #[serde(default = "default_friction")]
    pub friction: f64,
    /// Slope, in degrees, [-60, 60], downhill toward +x; default 0.
    #[serde(default)]
    pub slope_deg: f64,
}

fn default_friction() -> f64 {
    0.7
}

impl Default for GroundConfig {
    fn default() -> Self {
        Self {
            friction: default_friction(),
            slope_deg: 0.0,
        }
    }
}

/// `[mass]`: the moving mass and its suspension.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MassConfig {
    /// Moving mass m_m, in kg, (0, 1000].
    pub mass: f64,
    /// Radius r_m of the moving mass, in m, (0, r_i).
    pub radius: f64,
    /// Suspension stiffness k, in N/m, (0, 1e6]; default m_m w^2 (Eq. 4).
    #[serde(default)]
    pub stiffness: Option<f64>,
    /// Suspension damping c, in N s/m, [0, 1e4]; default 0.
    #[serde(default)]
    pub damping: f64,
    /// "seed" (the C++ listing) | "body" (rest point in frame coordinates) | "strings".
    #[serde(default = "default_suspension")]
    pub suspension: String,
    /// The C++ listing's quirks, for `seed` (each defaults to what the listing does).
    #[serde(default)]
    pub quirks: SeedQuirks,
    /// The prototype's strings, for `strings`.
    #[serde(default)]
    pub strings: Option<StringsConfig>,
}

fn default_suspension() -> String {
    "seed".into()
}

/// Switches for each quirk of the report's C++ listing (default: as the listing does it).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeedQuirks {
    /// The listing adds the sag m_m g / k to the space left for the ellipse
    /// (`reduced_ri = ri - rm - |offset| - mm*g[2]/k` with g[2] < 0) instead of subtracting it.
    #[serde(default = "yes")]
    pub sag_added: bool,
    /// The listing's torque on the frame uses only the fixed offset as arm, not the moving part
    /// of the rest point (`springTorque = offset x F`).
    #[serde(default = "yes")]
    pub torque_arm_without_ellipse: bool,
    /// The rest point's offset is fixed in WORLD orientation (does not turn with the frame).
    #[serde(default = "yes")]
    pub world_fixed_rest_point: bool,
    /// The listing's second relative offset gene moves the rest point along the prism axis (y),
    /// not vertically (`offset[1]` with y the extrusion axis).
    #[serde(default = "yes")]
    pub offset_gene_along_axis: bool,
    /// The listing's fitness uses 1 where the report's Eq. 12 has l.
    #[serde(default = "yes")]
    pub unit_length_in_fitness: bool,
}

fn yes() -> bool {
    true
}

impl Default for SeedQuirks {
    fn default() -> Self {
        Self {
            sag_added: true,
            torque_arm_without_ellipse: true,
            world_fixed_rest_point: true,
            offset_gene_along_axis: true,
            unit_length_in_fitness: true,
        }
    }
}

impl SeedQuirks {
    /// Every quirk switched off: the physically consistent model.
    pub fn none() -> Self {
        Self {
            sag_added: false,
            torque_arm_without_ellipse: false,
            world_fixed_rest_point: false,
            offset_gene_along_axis: false,
            unit_length_in_fitness: false,
        }
    }
}

/// `[mass.strings]`: springs in series with servo-driven strings (the prototype).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StringsConfig {
    /// Where the springs attach: "vertices" (every frame vertex, the icosahedron) or
    /// "alternate_sides" (the midpoints of every second side of a prism, the octagon's 4).
    #[serde(default = "default_anchors")]
    pub anchors: String,
    /// Stiffness of each spring, in N/m, (0, 1e5]. The prototype's 0.7 lb/in = 122.6 N/m.
    pub spring_stiffness: f64,
    /// Rest length of each spring, in m, [0, 1].
    #[serde(default)]
    pub spring_rest_length: f64,
    /// Distance from the mass centre to each string's exit point, in m, [0, r_m].
    #[serde(default)]
    pub exit_radius: f64,
    /// Tension of every string at the rest point, in N, [0, 1e3].
    #[serde(default = "default_pretension")]
    pub pretension: f64,
    /// Per-servo trims of the strings' lengths, `[amplitude a_i (m), phase phi_i (rad)]` for
    /// string i: once the drive runs, L_i gains a_i cos(w t + theta0 + phi_i), a periodic
    /// change of that servo's schedule alone (`suspension::Trim`). Empty (default): none;
    /// else at most one per string in string order (missing ones are 0), amplitudes
    /// [-0.05, 0.05] m, phases [-2 pi, 2 pi].
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub trims: Vec<[f64; 2]>,
}

fn default_anchors() -> String {
    "vertices".into()
}

fn default_pretension() -> f64 {
    5.0
}

/// `[drive]`: the ellipse of Eq. 2.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DriveConfig {
    /// Angular frequency w, in rad/s, (0, 1000].
    pub omega: f64,
    /// Radius r1: m if `encoding` = "absolute", else relative (see `encoding`).
    pub r1: f64,
    /// Radius r2, likewise.
    #[serde(default)]
    pub r2: f64,
    /// Ellipse angle phi, in rad, [-2 pi, 2 pi].
    #[serde(default)]
    pub phi: f64,
    /// Ellipse centre p0 = [x, z] relative to the frame centroid: m if absolute, else relative.
    #[serde(default)]
    pub offset: [f64; 2],
    /// Offset along the prism axis (y), for the C++ encoding's second gene; m if absolute.
    #[serde(default)]
    pub offset_axial: f64,
    /// Heading of the ellipse's horizontal part: rotation about z, in rad, [-2 pi, 2 pi]
    /// (0 = in the x-z plane; the manual icosahedron listing uses pi / 6).
    #[serde(default)]
    pub heading: f64,
    /// What the drive's coordinates turn with (suspensions `body` and `strings`): "frame" (the
    /// frame's own axes, default) or "face" (the frame's axes turned face by face so that the
    /// drive keeps its orientation to the face the frame rests on: a controller with a face
    /// sensor, as the report's Future Work proposes) or "heading" (upright, turned toward the
    /// bottom face's edge most nearly along +x: a face sensor and a compass) or "sequence"
    /// (open loop, no sensor: the frame's axes turned cycle by cycle through the faces an ideal
    /// roll visits, one face every `cycles_per_face` cycles; see `face_sequence`).
    #[serde(default = "default_reference")]
    pub reference: String,
    /// For `reference = "sequence"`: the phase sigma within the cycle at which the drive turns to
    /// the next face, in rad, [0, 2 pi]; default 0 (at the start of each cycle).
    #[serde(default)]
    pub switch_phase: f64,
    /// For `reference = "sequence"`: drive cycles per face m, 1..=8; default 1.
    #[serde(default = "default_cycles_per_face")]
    pub cycles_per_face: u32,
    /// Starting angle theta0 around the ellipse, in rad; default 3 pi / 2 (the C++ listing).
    #[serde(default = "default_theta0")]
    pub theta0: f64,
    /// Time the drive starts, in s, [0, 1e4]; default 1 s (the C++ listing).
    #[serde(default = "default_start")]
    pub start_time: f64,
    /// "absolute" (m); "relative" (Eq. 5-6: p0 = p0_rel (r_i - r_m - g/w^2),
    /// r = r_rel (r_i - r_m - |p0|)); "report_cpp" (the C++ listing: offset = rel * r_i,
    /// r = rel * max(0, r_i - r_m - |offset| -/+ m_m g / k)).
    #[serde(default = "default_encoding")]
    pub encoding: String,
}

fn default_reference() -> String {
    "frame".into()
}
fn default_cycles_per_face() -> u32 {
    1
}
fn default_theta0() -> f64 {
    1.5 * std::f64::consts::PI
}
fn default_start() -> f64 {
    1.0
}
fn default_encoding() -> String {
    "absolute".into()
}

/// `[sim]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SimConfig {
    /// Time step h, in s, [1e-5, 0.05]; default 1e-3.
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// Simulated duration, in s, (0, 1e5]; default 10.
    #[serde(default = "default_duration")]
    pub duration: f64,
    /// Initial velocity of the frame, [x, y, z] m/s, world frame.
    #[serde(default)]
    pub initial_velocity: [f64; 3],
    /// Initial angular velocity of the frame, [x, y, z] rad/s, world frame.
    #[serde(default)]
    pub initial_angular_velocity: [f64; 3],
    /// Sample rate of the written trajectory, in Hz, (0, 1e5]; default 100.
    #[serde(default = "default_rate")]
    pub sample_rate: f64,
    /// Time-stepping scheme: `midpoint` (second order, pivot-exact, impacts localised; the
    /// default) or `euler` (first-order velocity-level stepping).
    #[serde(default = "default_scheme")]
    pub scheme: String,
    /// Midpoint scheme: whether an impact inside a step is localised (the step redone up to
    /// the instant the features meet); default true. Off, the speculative contact lands
    /// every feature within the step, at first order in h.
    #[serde(default = "default_localize_impacts")]
    pub localize_impacts: bool,
    /// Midpoint scheme: the localisation stops once the closing gap is within this, in m,
    /// [1e-12, 1e-3]; default 1e-6. Looser mostly redoes fewer sub-steps at large steps
    /// (docs/performance.md, session 15), and places each impact up to this far from where
    /// the features meet.
    #[serde(default = "default_gap_tolerance")]
    pub gap_tolerance: f64,
    /// Midpoint scheme: features closing slower than this are not localised, in m/s,
    /// [0, 100]; default 0.05. The speculative contact lands them instead, at a cost in
    /// energy below 1/2 m v^2 of this speed.
    #[serde(default = "default_impact_speed")]
    pub impact_speed: f64,
}

fn default_scheme() -> String {
    "midpoint".into()
}
fn default_localize_impacts() -> bool {
    polyroll_engine::Stepping::default().localize_impacts
}
fn default_gap_tolerance() -> f64 {
    polyroll_engine::Stepping::default().gap_tolerance
}
fn default_impact_speed() -> f64 {
    polyroll_engine::Stepping::default().impact_speed
}

fn default_dt() -> f64 {
    1e-3
}
fn default_duration() -> f64 {
    10.0
}
/// The trajectory's default sample rate, in Hz.
pub const DEFAULT_SAMPLE_RATE: f64 = 100.0;

/// The allowed edge lengths l of a frame, m (`frame.edge_length`, `geometry --edge`).
pub const EDGE_LENGTH_RANGE_M: (f64, f64) = (1e-6, 10.0);

/// The largest pulley radius at the string, m (`servos.pulley_radius`, `--pulley-radius`).
pub const MAX_PULLEY_RADIUS_M: f64 = 0.5;

/// The most poses a drive cycle of a servo schedule takes (`servos.steps_per_cycle`,
/// `--steps-per-cycle`): a schedule of the hardware crate's most steps then holds about 30 MB.
pub const MAX_STEPS_PER_CYCLE: usize = 10_000;

fn default_rate() -> f64 {
    DEFAULT_SAMPLE_RATE
}

impl Default for SimConfig {
    fn default() -> Self {
        Self {
            dt: default_dt(),
            duration: default_duration(),
            initial_velocity: [0.0; 3],
            initial_angular_velocity: [0.0; 3],
            sample_rate: default_rate(),
            scheme: default_scheme(),
            localize_impacts: default_localize_impacts(),
            gap_tolerance: default_gap_tolerance(),
            impact_speed: default_impact_speed(),
        }
    }
}

/// Parses TOML text, applies `key.path=value` overrides, and validates the ranges that do not
/// need the frame's geometry (those are checked when the robot is built).
pub fn from_toml_str(text: &str, overrides: &[String]) -> Result<Config, ModelError> {
    let mut table: toml::Table = text.parse().map_err(|e: toml::de::Error| {
        // The line and its text: the key of a duplicate or a bad value is on it.
        let at = e.span().map(|span| {
            let line = text[..span.start.min(text.len())].matches('\n').count() + 1;
            let content = text.lines().nth(line - 1).unwrap_or("").trim();
            format!(" at line {line} (`{content}`)")
        });
        ModelError::Config(format!(
            "TOML{}: {}",
            at.unwrap_or_default(),
            e.message().trim().replace('\n', " ")
        ))
    })?;
    for o in overrides {
        apply_override(&mut table, o)?;
    }
    // The path of the field that fails to deserialise goes into the message.
    let config: Config = serde_path_to_error::deserialize(toml::Value::Table(table)).map_err(
        |e: serde_path_to_error::Error<toml::de::Error>| {
            let path = e.path().to_string();
            let inner = e.into_inner();
            let message = inner.message().trim().replace('\n', " ");
            if path.is_empty() || path == "." {
                ModelError::Config(message)
            } else {
                ModelError::Config(format!("{path}: {message}"))
            }
        },
    )?;
    config.validate()?;
    Ok(config)
}

/// `raw` read as a TOML value (number, bool, array, quoted string, inline table) or, failing
/// that, as a bare string.
fn parse_toml_value(raw: &str) -> toml::Value {
    match format!("v = {raw}").parse::<toml::Table>() {
        Ok(mut t) => t
            .remove("v")
            .unwrap_or(toml::Value::String(raw.to_string())),
        Err(_) => toml::Value::String(raw.trim().to_string()),
    }
}

/// A number as a user writes it: a decimal (`0.001`, `1e-3`) or a fraction of two (`1/60`).
pub fn parse_number(text: &str) -> Option<f64> {
    match text.trim().split_once('/') {
        Some((a, b)) => Some(a.trim().parse::<f64>().ok()? / b.trim().parse::<f64>().ok()?),
        None => text.trim().parse().ok(),
    }
}

/// Applies one `a.b.c=value` override; `value` is read as a TOML value (number, bool, array,
/// quoted string) or, failing that, as a bare string.
pub fn apply_override(table: &mut toml::Table, assignment: &str) -> Result<(), ModelError> {
    if assignment.contains(['\n', '\r']) {
        return Err(ModelError::Config(format!(
            "--set {assignment:?}: one key.path=value per --set (no line breaks)"
        )));
    }
    let (path, raw) = assignment.split_once('=').ok_or_else(|| {
        ModelError::Config(format!("--set {assignment:?}: expected key.path=value"))
    })?;
    // A fraction (`sim.dt=1/60`) is a number, as on the command line's --dt.
    let fraction = raw.contains('/').then(|| parse_number(raw)).flatten();
    let value: toml::Value = match fraction {
        Some(v) => toml::Value::Float(v),
        None => parse_toml_value(raw),
    };
    let keys: Vec<&str> = path.trim().split('.').collect();
    let mut node = table;
    for k in &keys[..keys.len() - 1] {
        let entry = node
            .entry(k.to_string())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        node = entry
            .as_table_mut()
            .ok_or_else(|| ModelError::Config(format!("--set {path}: `{k}` is not a section")))?;
    }
    node.insert(keys[keys.len() - 1].to_string(), value);
    Ok(())
}

impl Config {
    /// Range checks of every scalar (geometry-dependent consistency is checked at build time).
    pub fn validate(&self) -> Result<(), ModelError> {
        let f = &self.frame;
        const SHAPES: [&str; 6] = crate::frame::FrameShape::NAMES;
        if !SHAPES.contains(&f.shape.as_str()) {
            return Err(ModelError::range(
                "frame.shape",
                &f.shape,
                SHAPES.join(" | "),
            ));
        }
        if f.shape == "prism" {
            let n = f
                .sides
                .ok_or_else(|| ModelError::Config("frame.sides is required for a prism".into()))?;
            if !(3..=64).contains(&n) {
                return Err(ModelError::range("frame.sides", n, "[3, 64]"));
            }
            let len = f
                .length
                .ok_or_else(|| ModelError::Config("frame.length is required for a prism".into()))?;
            check_range("frame.length", len, 1e-6, 100.0, "m")?;
        } else if f.sides.is_some() || f.length.is_some() {
            return Err(ModelError::Config(format!(
                "frame.sides and frame.length apply to prisms only, not to a {}",
                f.shape
            )));
        }
        let (lo, hi) = EDGE_LENGTH_RANGE_M;
        check_range("frame.edge_length", f.edge_length, lo, hi, "m")?;
        match &f.mass {
            MassValue::Kg(m) => {
                check_range("frame.mass", *m, 1e-9, 1000.0, "kg")?;
            }
            MassValue::Law(s) if s == "report_law" => {}
            MassValue::Law(s) => {
                return Err(ModelError::range(
                    "frame.mass",
                    s,
                    "(0, 1000] kg or \"report_law\"",
                ));
            }
        }
        match &f.inertia {
            InertiaValue::Model(s) if ["solid", "shell", "rods"].contains(&s.as_str()) => {}
            InertiaValue::Model(s) => {
                return Err(ModelError::range(
                    "frame.inertia",
                    s,
                    "\"solid\" | \"shell\" | \"rods\" | [Ixx, Iyy, Izz]",
                ));
            }
            InertiaValue::Principal(p) => {
                for (i, v) in p.iter().enumerate() {
                    check_positive(&format!("frame.inertia[{i}]"), *v, "kg m^2")?;
                }
            }
        }
        check_range("ground.friction", self.ground.friction, 0.0, 10.0, "")?;
        check_range(
            "ground.slope_deg",
            self.ground.slope_deg,
            -60.0,
            60.0,
            "deg",
        )?;
        if let Some(m) = &self.mass {
            check_range("mass.mass", m.mass, 1e-9, 1000.0, "kg")?;
            check_positive("mass.radius", m.radius, "m")?;
            if let Some(k) = m.stiffness {
                if !(k.is_finite() && k > 0.0 && k <= 1e6) {
                    return Err(ModelError::range("mass.stiffness", k, "(0, 1e6] N/m"));
                }
            }
            check_range("mass.damping", m.damping, 0.0, 1e4, "N s/m")?;
            if !["seed", "body", "strings"].contains(&m.suspension.as_str()) {
                return Err(ModelError::range(
                    "mass.suspension",
                    &m.suspension,
                    "\"seed\" | \"body\" | \"strings\"",
                ));
            }
            if m.suspension == "strings" {
                let s = m.strings.as_ref().ok_or_else(|| {
                    ModelError::Config(
                        "mass.strings is required for suspension = \"strings\"".into(),
                    )
                })?;
                if !["vertices", "alternate_sides"].contains(&s.anchors.as_str()) {
                    return Err(ModelError::range(
                        "mass.strings.anchors",
                        &s.anchors,
                        "\"vertices\" | \"alternate_sides\"",
                    ));
                }
                check_range(
                    "mass.strings.spring_stiffness",
                    s.spring_stiffness,
                    1e-9,
                    1e5,
                    "N/m",
                )?;
                check_range(
                    "mass.strings.spring_rest_length",
                    s.spring_rest_length,
                    0.0,
                    1.0,
                    "m",
                )?;
                check_range(
                    "mass.strings.exit_radius",
                    s.exit_radius,
                    0.0,
                    m.radius,
                    "m",
                )?;
                check_range("mass.strings.pretension", s.pretension, 0.0, 1e3, "N")?;
                for (i, [a, phi]) in s.trims.iter().enumerate() {
                    let tau = 2.0 * std::f64::consts::PI;
                    check_range(
                        &format!("mass.strings.trims[{i}] amplitude"),
                        *a,
                        -0.05,
                        0.05,
                        "m",
                    )?;
                    check_range(
                        &format!("mass.strings.trims[{i}] phase"),
                        *phi,
                        -tau,
                        tau,
                        "rad",
                    )?;
                }
            }
            if m.suspension != "strings" && m.strings.is_some() {
                return Err(ModelError::range(
                    "mass.strings",
                    "set",
                    format!(
                        "only with mass.suspension = \"strings\" (this design's is {:?}, which \
                         would ignore it)",
                        m.suspension
                    ),
                ));
            }
            if self.drive.is_none() {
                return Err(ModelError::Config(
                    "a [mass] needs a [drive] (omit both for a passive frame)".into(),
                ));
            }
        }
        if let Some(d) = &self.drive {
            if self.mass.is_none() {
                return Err(ModelError::Config("a [drive] needs a [mass]".into()));
            }
            check_range("drive.omega", d.omega, 1e-9, 1000.0, "rad/s")?;
            for (name, v) in [
                ("drive.r1", d.r1),
                ("drive.r2", d.r2),
                ("drive.offset[0]", d.offset[0]),
                ("drive.offset[1]", d.offset[1]),
                ("drive.offset_axial", d.offset_axial),
            ] {
                check_range(name, v, -10.0, 10.0, "")?;
            }
            let tau = 2.0 * std::f64::consts::PI;
            check_range("drive.phi", d.phi, -tau, tau, "rad")?;
            check_range("drive.theta0", d.theta0, -tau, tau, "rad")?;
            check_range("drive.heading", d.heading, -tau, tau, "rad")?;
            check_range("drive.start_time", d.start_time, 0.0, 1e4, "s")?;
            if !["frame", "face", "heading", "sequence"].contains(&d.reference.as_str()) {
                return Err(ModelError::range(
                    "drive.reference",
                    &d.reference,
                    "\"frame\" | \"face\" | \"heading\" | \"sequence\"",
                ));
            }
            check_range("drive.switch_phase", d.switch_phase, 0.0, tau, "rad")?;
            if !(1..=8).contains(&d.cycles_per_face) {
                return Err(ModelError::range(
                    "drive.cycles_per_face",
                    d.cycles_per_face,
                    "1..=8",
                ));
            }
            // The two only time the open-loop sequence: set with another reference they would
            // do nothing, silently.
            if d.reference != "sequence" && (d.switch_phase != 0.0 || d.cycles_per_face != 1) {
                return Err(ModelError::Config(format!(
                    "drive.switch_phase = {} and drive.cycles_per_face = {} time the open-loop \
                     face sequence: they need drive.reference = \"sequence\" (it is {:?})",
                    d.switch_phase, d.cycles_per_face, d.reference
                )));
            }
            if !["absolute", "relative", "report_cpp"].contains(&d.encoding.as_str()) {
                return Err(ModelError::range(
                    "drive.encoding",
                    &d.encoding,
                    "\"absolute\" | \"relative\" | \"report_cpp\"",
                ));
            }
        }
        if let Some(sv) = &self.servos {
            if !["ax12", "ax18a", "mx28"].contains(&sv.model.as_str()) {
                return Err(ModelError::range(
                    "servos.model",
                    &sv.model,
                    "\"ax12\" | \"ax18a\" | \"mx28\"",
                ));
            }
            // (The voltage's range is the servo's: the hardware crate checks it.)
            check_range("servos.voltage", sv.voltage, 0.0, 24.0, "V")?;
            if let Some(r) = sv.pulley_radius {
                if !(r > 0.0 && r <= MAX_PULLEY_RADIUS_M) {
                    return Err(ModelError::range(
                        "servos.pulley_radius",
                        r,
                        format!("(0, {MAX_PULLEY_RADIUS_M}] m"),
                    ));
                }
            }
            if !(2..=MAX_STEPS_PER_CYCLE).contains(&sv.steps_per_cycle) {
                return Err(ModelError::range(
                    "servos.steps_per_cycle",
                    sv.steps_per_cycle,
                    format!("2..={MAX_STEPS_PER_CYCLE}"),
                ));
            }
        }
        if let Some(r) = &self.robust {
            for (name, list, lo, hi, unit) in [
                ("robust.friction", &r.friction, 0.0, 10.0, ""),
                ("robust.dt", &r.dt, 1e-5, 0.05, "s"),
                (
                    "robust.moving_mass_scale",
                    &r.moving_mass_scale,
                    0.1,
                    10.0,
                    "",
                ),
                (
                    "robust.frame_mass_scale",
                    &r.frame_mass_scale,
                    0.1,
                    10.0,
                    "",
                ),
            ] {
                if list.is_empty() {
                    return Err(ModelError::Config(format!(
                        "{name} must list at least one value"
                    )));
                }
                for (i, v) in list.iter().enumerate() {
                    check_range(&format!("{name}[{i}]"), *v, lo, hi, unit)?;
                }
            }
        }
        let s = &self.sim;
        check_range("sim.dt", s.dt, 1e-5, 0.05, "s")?;
        check_range("sim.duration", s.duration, 1e-9, 1e5, "s")?;
        for (i, v) in s.initial_velocity.iter().enumerate() {
            check_range(&format!("sim.initial_velocity[{i}]"), *v, -1e3, 1e3, "m/s")?;
        }
        for (i, v) in s.initial_angular_velocity.iter().enumerate() {
            check_range(
                &format!("sim.initial_angular_velocity[{i}]"),
                *v,
                -1e3,
                1e3,
                "rad/s",
            )?;
        }
        check_range("sim.sample_rate", s.sample_rate, 1e-9, 1e5, "Hz")?;
        let (lo, hi) = polyroll_engine::GAP_TOLERANCE_RANGE_M;
        check_range("sim.gap_tolerance", s.gap_tolerance, lo, hi, "m")?;
        let (lo, hi) = polyroll_engine::IMPACT_SPEED_RANGE_M_S;
        check_range("sim.impact_speed", s.impact_speed, lo, hi, "m/s")?;
        if polyroll_engine::Scheme::from_name(&s.scheme).is_none() {
            return Err(ModelError::range(
                "sim.scheme",
                &s.scheme,
                polyroll_engine::Scheme::NAMES.join(" | "),
            ));
        }
        Ok(())
    }

    /// The numeric field at a dotted `path` (`drive.omega`, `ground.friction`), as the TOML form
    /// holds it; None for a missing or non-numeric field.
    pub fn value_at(&self, path: &str) -> Option<f64> {
        let value = toml::Value::try_from(self).ok()?;
        let mut node = &value;
        for key in path.split('.') {
            node = node.get(key)?;
        }
        node.as_float()
            .or_else(|| node.as_integer().map(|i| i as f64))
    }

    /// The configuration as TOML text (loadable again).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_default()
    }
}
