//! Closed forms of `docs/physics.md` for the frame at rest on a face, to validate the
//! corrected model against and to screen designs without sampling.
//!
//! Symbols as in [`super::corrected`]: e = (e_x, -r_i) the front edge, d the springs' rest
//! point, q the oscillation about the mean position d - (0, g/w^2), M = m_f + m_m.
//!
//! With the springs tuned (k = m_m w^2) the moment about an edge at x_e is exactly affine in q
//! (the quadratic terms of (p - e) x m_m (g_vec - a) cancel because a = -w^2 q):
//!
//! ```text
//! M(t) = g [m_f x_e + m_m (x_e - d_x)] - m_m w^2 [ (r_i + d_y) q_x(t) + (x_e - d_x) q_y(t) ]
//! ```
//!
//! Derivation: with p = d - (0, g/w^2) + q and F = m_m (w^2 q_x, -g + w^2 q_y),
//! (p - e) x F = m_m [ -(p_x - x_e) g + (p_x - x_e) w^2 q_y - (p_y + r_i) w^2 q_x ]; expanding
//! p, the terms w^2 q_x q_y cancel and so do +g q_x (from -p_x g) and -g q_x (from the sag in
//! p_y). The frame's weight adds m_f g x_e.

use super::corrected::{CorrectedInputs, TipGeometry};

/// The affine moment about an edge at `edge_x` (x_e; e.g. `front_x` or `back_x`), in N m, for
/// the oscillation `q` (m). Holds with or without the sag: `d` is
/// [`CorrectedInputs::spring_rest_point`].
pub fn linear_moment_about(
    edge_x: f64,
    geometry: &TipGeometry,
    inputs: &CorrectedInputs,
    q: [f64; 2],
) -> f64 {
    let d = inputs.spring_rest_point();
    let (mf, mm, g, w) = (
        inputs.frame_mass,
        inputs.moving_mass,
        inputs.gravity,
        inputs.omega,
    );
    g * (mf * edge_x + mm * (edge_x - d[0]))
        - mm * w * w * ((geometry.inradius + d[1]) * q[0] + (edge_x - d[0]) * q[1])
}

/// M_E(q), the affine moment about the front edge, in N m (< 0 tips forward).
pub fn linear_moment_front(geometry: &TipGeometry, inputs: &CorrectedInputs, q: [f64; 2]) -> f64 {
    linear_moment_about(geometry.front_x, geometry, inputs, q)
}

/// M_B(q), the affine moment about the back edge, in N m (> 0 tips backward).
pub fn linear_moment_back(geometry: &TipGeometry, inputs: &CorrectedInputs, q: [f64; 2]) -> f64 {
    linear_moment_about(geometry.back_x, geometry, inputs, q)
}

/// Static tip limit p_x* = e_x M / m_m, in m: a mass held still at p tips the frame forward iff
/// p_x > p_x* (the combined centre of mass passes over the edge).
pub fn static_tip_limit_x(front_x: f64, frame_mass: f64, moving_mass: f64) -> f64 {
    front_x * (frame_mass + moving_mass) / moving_mass
}

/// Critical amplitude of a horizontal drive q = (A cos wt, 0), in m:
/// A_f = g (M e_x - m_m d_x) / (m_m w^2 (r_i + d_y)); the frame tips forward iff A > A_f
/// (for r_i + d_y > 0 and M e_x > m_m d_x).
pub fn critical_amplitude_horizontal(geometry: &TipGeometry, inputs: &CorrectedInputs) -> f64 {
    let d = inputs.spring_rest_point();
    let (mm, w) = (inputs.moving_mass, inputs.omega);
    inputs.gravity * (inputs.total_mass() * geometry.front_x - mm * d[0])
        / (mm * w * w * (geometry.inradius + d[1]))
}

/// The mass's critical horizontal acceleration for a centred rest point,
/// g (1 + m_f/m_m) e_x / r_i, in m/s^2 (independent of w).
pub fn critical_acceleration_centred(geometry: &TipGeometry, inputs: &CorrectedInputs) -> f64 {
    inputs.gravity * (1.0 + inputs.frame_mass / inputs.moving_mass) * geometry.front_x
        / geometry.inradius
}

/// Friction needed at the tip onset of a centred horizontal drive, mu* = e_x / r_i
/// (= tan(pi/n) for a prism): with less friction the frame slides before it tips.
pub fn onset_friction(geometry: &TipGeometry) -> f64 {
    geometry.front_x / geometry.inradius
}

/// Energy barrier to tip over the front edge, `M g (R - r_i)` in J, `R` the edge distance and
/// `M` the total mass the frame lifts (see [`super::corrected`] for the derivation).
pub fn energy_barrier(geometry: &TipGeometry, total_mass: f64, gravity: f64) -> f64 {
    total_mass * gravity * (geometry.edge_distance - geometry.inradius)
}

/// The smallest normal force over a period, M g - m_m w^2 A_y, in N, with A_y the amplitude of
/// q_y, `hypot(r1 sin phi, r2 cos phi)`. No hop while it is > 0.
pub fn min_normal_force(inputs: &CorrectedInputs) -> f64 {
    let (s, c) = inputs.phi.sin_cos();
    let a_y = (inputs.r1 * s).hypot(inputs.r2 * c);
    inputs.total_mass() * inputs.gravity - inputs.moving_mass * inputs.omega * inputs.omega * a_y
}

/// Eq. 7b corrected: the normal force that friction can use, `N = M g + m_m a_y`, in N (no
/// slip while m_m |a_x| <= mu N). `a_y` is the mass's vertical acceleration (up positive).
pub fn no_slip_normal_force(frame_mass: f64, moving_mass: f64, gravity: f64, a_y: f64) -> f64 {
    (frame_mass + moving_mass) * gravity + moving_mass * a_y
}

/// Eq. 7b as printed, `-[m_m (a + g_vec) + m_m g_vec]_y` with g_vec = (0, -g), i.e.
/// `2 m_m g - m_m a_y`, in N: the frame's weight uses m_m and a_y has the wrong sign. For
/// comparison only.
pub fn eq7b_printed_normal_force(moving_mass: f64, gravity: f64, a_y: f64) -> f64 {
    let g_y = -gravity;
    -(moving_mass * (a_y + g_y) + moving_mass * g_y)
}
