//! From a configuration to the analytical model's inputs: the corrected model for any frame, and
//! the single-value listing's own inputs (faithful mode) for prisms with relative drives.

use super::corrected::{CorrectedInputs, TipGeometry};
use super::faithful::{SingleValueInputs, SolidKind};
use crate::config::Config;
use crate::error::ModelError;
use crate::robot::Robot;

/// The corrected model's geometry and inputs for `config` (which needs a moving mass and a
/// drive): edges and radii from the frame's vertices, the drive resolved to metres as the robot
/// builder does, the rest point in the report's 2D axes (x forward, y up).
pub fn corrected_inputs(config: &Config) -> Result<(TipGeometry, CorrectedInputs), ModelError> {
    let robot = Robot::build(config)?;
    let g = &robot.geometry;
    let (e_x, _) = g.front_edge();
    let (b_x, _) = g.back_edge();
    let geometry = TipGeometry::new(e_x, b_x, g.inradius(), g.rolling_radius())?;
    let (Some(drive), Some((mm, _))) = (&robot.drive, robot.moving_mass) else {
        return Err(ModelError::Config(
            "the analytical model needs a [mass] and a [drive]".into(),
        ));
    };
    let mut inputs = CorrectedInputs::new(
        robot.frame_mass,
        mm,
        [drive.centre.x, drive.centre.z],
        drive.ellipse.omega,
        config.ground.friction,
    );
    inputs.r1 = drive.ellipse.r1;
    inputs.r2 = drive.ellipse.r2;
    inputs.phi = drive.ellipse.phi;
    inputs.include_sag = true;
    // Eq. 8's idealness with the listing's table, in its units: offsets relative to r_i, radii
    // relative to the room r_i - r_m - |p0| (Eq. 5-6), the rest in SI.
    let (r_i, r_m) = (g.inradius(), robot.moving_mass.map(|m| m.1).unwrap_or(0.0));
    let room = (r_i - r_m - drive.centre.length()).max(1e-12);
    inputs.design = Some(super::idealness::IdealnessParams {
        mf: robot.frame_mass,
        mm,
        pox: drive.centre.x / r_i,
        poy: drive.centre.z / r_i,
        l: config.frame.edge_length,
        n: config.frame.sides.unwrap_or(g.face_count()) as f64,
        r1: drive.ellipse.r1 / room,
        r2: drive.ellipse.r2 / room,
        rm: r_m,
        mu: config.ground.friction,
        phi: drive.ellipse.phi,
        omega: drive.ellipse.omega,
    });
    Ok((geometry, inputs))
}

/// The single-value MATLAB listing's inputs for `config`: a prism with a `relative` drive, in the
/// listing's units (its geometry has edge 1; rm is given relative to l).
pub fn single_value_inputs(config: &Config) -> Result<SingleValueInputs, ModelError> {
    let f = &config.frame;
    let (Some(sides), Some(m), Some(d)) = (f.sides, &config.mass, &config.drive) else {
        return Err(ModelError::Config(
            "--faithful reproduces the single-value listing: it needs a prism frame with a \
             [mass] and a [drive]"
                .into(),
        ));
    };
    if d.encoding != "relative" {
        return Err(ModelError::range(
            "drive.encoding",
            &d.encoding,
            "\"relative\" (the listing's encoding) with --faithful",
        ));
    }
    let mf = match &f.mass {
        crate::config::MassValue::Kg(m) => *m,
        crate::config::MassValue::Law(_) => crate::frame::report_frame_mass(sides, f.edge_length),
    };
    let mut inputs = SingleValueInputs::report();
    inputs.l = f.edge_length;
    inputs.mf = mf;
    inputs.mm = m.mass;
    inputs.n = sides as f64;
    inputs.rm = m.radius / f.edge_length;
    inputs.kind = SolidKind::Prism;
    inputs.mu = config.ground.friction;
    inputs.po = [d.offset[0], d.offset[1], 0.0];
    inputs.r1 = d.r1;
    inputs.r2 = d.r2;
    inputs.phi = d.phi;
    inputs.omega = d.omega;
    Ok(inputs)
}

/// A loadable configuration for the design `find_vars` decodes: the listing computes its
/// geometry in l = 1 units, so every length of the unit-edge design (r_m, the ellipse centre and
/// radii) is scaled by the real edge l; the frame is a solid prism of the listing's n, the drive
/// absolute with the `body` suspension (rest point in the frame's coordinates, as the analysis
/// assumes a frame that does not turn).
pub fn find_vars_config(v: &super::faithful::FindVars) -> Result<Config, ModelError> {
    let n = v.n.round().max(3.0) as usize;
    let text = format!(
        "[frame]\nshape = \"prism\"\nsides = {n}\nedge_length = {l}\nlength = 0.3\nmass = {mf}\n\
         [ground]\nfriction = {mu}\n\
         [mass]\nmass = {mm}\nradius = {rm}\nsuspension = \"body\"\n\
         [drive]\nomega = {omega}\nr1 = {r1}\nr2 = {r2}\nphi = {phi}\noffset = [{px}, {py}]\n\
         theta0 = 0.0\nstart_time = 0.0\n",
        l = v.l,
        mf = v.mf,
        mu = v.mu,
        mm = v.mm,
        rm = v.rm * v.l,
        omega = v.omega,
        r1 = v.r[0] * v.l,
        r2 = v.r[1] * v.l,
        phi = v.phi,
        px = v.po[0] * v.l,
        py = v.po[1] * v.l,
    );
    crate::config::from_toml_str(&text, &[])
}
