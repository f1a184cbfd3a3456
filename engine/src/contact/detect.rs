//! Contact detection: (poses, free velocities) => contact points, normals, gaps, feature ids.
//!
//! Every polyhedron vertex within the margin of the ground is a contact, so a face or edge on
//! the ground keeps all its vertices active: the centre of pressure, the tipping moment and the
//! pivot edge come out of the impulses exactly. The margin grows with the approach speed
//! (phi < margin + 2 h max(0, -u_n)) so that a fast vertex is caught one step early and the
//! speculative constraint u_n >= -phi/h stops it exactly at the surface. A vertex's contact
//! point is its foot on the plane, where it lands, so that a face's contacts are coplanar
//! ([`vertex_on_plane`] says why).
//!
//! Screening. Most features of a pair are far from touching (the top vertices of a frame on
//! the ground, the faces far from its sprung mass). A feature is only computed exactly when a
//! cheap estimate of its gap, taken in the frame of the body that turns it (one rotation for
//! the pair instead of one a feature), is below margin + 2 h v_max, v_max a bound on the speed
//! of any of the pair's points (|v| + |w| r over both bodies, r up to
//! [`CollisionPair::reach`] from body a's origin). The estimate differs from the exact gap by
//! rounding only, which [`screen_slack`] bounds with a margin of many orders, so the screening
//! changes no contact: the exact test decides every feature it lets through.

use super::{CollisionPair, Contact, PairKind};
use crate::body::Body;
use crate::math::tangent_basis;
use crate::shape::Shape;
use crate::state::BodyState;
use crate::state::State;
use glam::DVec3;

/// Velocity of the material point `p` (world) of body `i` under free velocities (v*, w*).
#[inline]
fn point_velocity(state: &State, v: &[DVec3], w: &[DVec3], i: usize, p: DVec3) -> DVec3 {
    v[i] + w[i].cross(p - state.bodies[i].position)
}

/// Appends the contacts of every pair to `out` (cleared first).
#[allow(clippy::too_many_arguments)]
pub(crate) fn detect(
    pairs: &[CollisionPair],
    bodies: &[Body],
    state: &State,
    v_free: &[DVec3],
    w_free: &[DVec3],
    h: f64,
    margin: f64,
    out: &mut Vec<Contact>,
) {
    out.clear();
    for (pi, pair) in pairs.iter().enumerate() {
        let (a, b) = (pair.a, pair.b);
        let sa = &state.bodies[a];
        let sb = &state.bodies[b];
        // The screen's threshold: margin + 2 h v_max, with v_max >= |u_n| of every feature
        // point p of the pair: |v_a| + |w_a| |p - x_a| + |v_b| + |w_b| |p - x_b|, with
        // |p - x_a| <= reach and |p - x_b| <= |x_a - x_b| + reach. The factor 1.0001 covers
        // the rounding of u_n and of this sum; a non-finite speed gives no screening.
        let r_b = (sa.position - sb.position).length() + pair.reach;
        let v_max = v_free[a].length()
            + w_free[a].length() * pair.reach
            + v_free[b].length()
            + w_free[b].length() * r_b;
        let threshold = margin + 2.0 * h * 1.0001 * v_max;
        let mut push = |point: DVec3, normal: DVec3, gap: f64, index: usize| {
            // Below the margin a feature is a contact whatever its speed.
            let near = gap < margin || {
                let u_n = normal.dot(
                    point_velocity(state, v_free, w_free, a, point)
                        - point_velocity(state, v_free, w_free, b, point),
                );
                gap < margin + 2.0 * h * (-u_n).max(0.0)
            };
            if near {
                let (t1, t2) = tangent_basis(normal);
                out.push(Contact {
                    pair: pi,
                    body_a: a,
                    body_b: b,
                    point,
                    normal,
                    tangents: [t1, t2],
                    gap,
                    feature: ((pi as u64) << 32) | index as u64,
                    friction: pair.friction,
                    restitution: pair.restitution,
                });
            }
        };
        match pair.kind {
            PairKind::PolyhedronHalfSpace => {
                let (Some(Shape::Polyhedron(poly)), Some(Shape::HalfSpace { normal, offset })) =
                    (&bodies[a].shape, &bodies[b].shape)
                else {
                    continue;
                };
                let (n, d) = plane(sb, *normal, *offset);
                // The estimate of vertex v's gap: n . x_a - d + (q_a^-1 n) . v.
                let slack = screen_slack(
                    sa,
                    sa.position.length() + pair.reach + sb.position.length() + offset.abs(),
                );
                let base = n.dot(sa.position) - d;
                let n_a = sa.orientation.conjugate() * n;
                for (k, v) in poly.vertices().iter().enumerate() {
                    if base + n_a.dot(*v) >= threshold + slack {
                        continue;
                    }
                    let (p, gap) = vertex_on_plane(sa.position + sa.orientation * *v, n, d);
                    push(p, n, gap, k);
                }
            }
            PairKind::SphereHalfSpace => {
                let (Some(Shape::Sphere { radius }), Some(Shape::HalfSpace { normal, offset })) =
                    (&bodies[a].shape, &bodies[b].shape)
                else {
                    continue;
                };
                let (n, d) = plane(sb, *normal, *offset);
                let (p, gap) = sphere_on_plane(sa.position, *radius, n, d);
                push(p, n, gap, 0);
            }
            PairKind::SphereInPolyhedron => {
                let (Some(Shape::Sphere { radius }), Some(Shape::Polyhedron(poly))) =
                    (&bodies[a].shape, &bodies[b].shape)
                else {
                    continue;
                };
                // The estimate of face f's gap: offset_f - n_f . (q_b^-1 (c - x_b)) - r.
                let rel = sa.position - sb.position;
                let slack = screen_slack(
                    sb,
                    sa.position.length() + sb.position.length() + rel.length() + radius,
                );
                let c_b = sb.orientation.conjugate() * rel;
                for (k, f) in poly.faces().iter().enumerate() {
                    let estimate = f.offset - f.normal.dot(c_b) - radius;
                    if estimate >= threshold + slack + 1e-9 * f.offset.abs() {
                        continue;
                    }
                    let (p, n, gap) = sphere_in_face(sa.position, *radius, sb, f);
                    push(p, n, gap, k);
                }
            }
        }
    }
}

/// The bound on |estimate - exact gap| of the screening, m, for a pair whose rotation is the
/// quaternion of `body` and whose positions and lengths add up to `scale` (m). The exact gap
/// and the estimate round at 1e-16 of `scale`; a quaternion off unit length by d rotates with
/// an error of a few d times the lengths, and one off by more than 1e-6 (never, after a step
/// of the integrator, which normalises) turns the screening off.
#[inline]
fn screen_slack(body: &BodyState, scale: f64) -> f64 {
    let off = (body.orientation.length_squared() - 1.0).abs();
    if off > 1e-6 {
        return f64::INFINITY;
    }
    (1e-9 + 8.0 * off) * (1.0 + scale)
}

/// World plane n . x = d of a half-space given in its body's frame.
#[inline]
fn plane(body: &BodyState, normal: DVec3, offset: f64) -> (DVec3, f64) {
    let n = body.orientation * normal;
    (n, n.dot(body.position) + offset)
}

/// A polyhedron vertex at `p` (world) against the plane n . x = d: its contact point, the
/// vertex's foot p - phi n on the plane, where it lands, and its gap phi = n . p - d.
///
/// The foot, not the vertex itself, so that the contacts of a face or an edge lie in the
/// plane. Their Jacobian rows then span the normal velocities of a rigid motion with no
/// tangential part: the speculative targets u_n = -phi_i / t_c of a tilted face (vertices at
/// different heights phi_i) are met by a rigid body that sticks. At the vertices, lever arms
/// differing by phi_i along n make rigid sticking ask for tangential slips of order
/// |w| phi (1e-5 m/s for a face 0.3 mm off the ground at 1/60 s), which only the
/// regularisation R resolves: exact Coulomb then slides such a face at the cone's edge in
/// directions that turn at the solver's tolerance (docs/performance.md, session 17). The
/// normal row is the same either way (n x n = 0), and the friction's lever arm moves by
/// phi, at most the margin plus one step's approach.
#[inline]
fn vertex_on_plane(p: DVec3, n: DVec3, d: f64) -> (DVec3, f64) {
    let gap = n.dot(p) - d;
    (p - gap * n, gap)
}

/// Lowest point of a sphere (centre c, radius r) on the plane n . x = d, and its gap.
#[inline]
fn sphere_on_plane(c: DVec3, radius: f64, n: DVec3, d: f64) -> (DVec3, f64) {
    (c - radius * n, n.dot(c) - d - radius)
}

/// A sphere inside a polyhedron against one face: the face plane in the world is
/// n_f . x = d_f; the sphere stays on the inner side, so the contact normal points inward
/// (-n_f). Returns (point, normal, gap).
#[inline]
fn sphere_in_face(
    c: DVec3,
    radius: f64,
    frame: &BodyState,
    face: &crate::shape::Face,
) -> (DVec3, DVec3, f64) {
    let nf = frame.orientation * face.normal;
    let d = nf.dot(frame.position) + face.offset;
    (c + radius * nf, -nf, d - nf.dot(c) - radius)
}

/// Point (world, m) and gap (m) of the feature `feature` (a [`Contact::feature`] id) in
/// `state`; `None` if the id names no feature of the model.
pub(crate) fn feature_point_gap(
    pairs: &[CollisionPair],
    bodies: &[Body],
    state: &State,
    feature: u64,
) -> Option<(DVec3, f64)> {
    let pair = pairs.get((feature >> 32) as usize)?;
    let index = (feature & 0xffff_ffff) as usize;
    let (sa, sb) = (&state.bodies[pair.a], &state.bodies[pair.b]);
    match (pair.kind, &bodies[pair.a].shape, &bodies[pair.b].shape) {
        (
            PairKind::PolyhedronHalfSpace,
            Some(Shape::Polyhedron(poly)),
            Some(Shape::HalfSpace { normal, offset }),
        ) => {
            let (n, d) = plane(sb, *normal, *offset);
            Some(vertex_on_plane(
                sa.position + sa.orientation * *poly.vertices().get(index)?,
                n,
                d,
            ))
        }
        (
            PairKind::SphereHalfSpace,
            Some(Shape::Sphere { radius }),
            Some(Shape::HalfSpace { normal, offset }),
        ) => {
            let (n, d) = plane(sb, *normal, *offset);
            Some(sphere_on_plane(sa.position, *radius, n, d))
        }
        (
            PairKind::SphereInPolyhedron,
            Some(Shape::Sphere { radius }),
            Some(Shape::Polyhedron(poly)),
        ) => {
            let (p, _, gap) = sphere_in_face(sa.position, *radius, sb, poly.faces().get(index)?);
            Some((p, gap))
        }
        _ => None,
    }
}

/// Normal velocity (m/s, > 0 separating) of the feature `feature` in `state`: the relative
/// velocity of its point on body a against body b along the contact normal.
pub(crate) fn feature_normal_speed(
    pairs: &[CollisionPair],
    bodies: &[Body],
    state: &State,
    feature: u64,
) -> Option<f64> {
    let pair = pairs.get((feature >> 32) as usize)?;
    let index = (feature & 0xffff_ffff) as usize;
    let (p, _) = feature_point_gap(pairs, bodies, state, feature)?;
    let (sa, sb) = (&state.bodies[pair.a], &state.bodies[pair.b]);
    let normal = match (pair.kind, &bodies[pair.b].shape) {
        (
            PairKind::PolyhedronHalfSpace | PairKind::SphereHalfSpace,
            Some(Shape::HalfSpace { normal, .. }),
        ) => sb.orientation * *normal,
        (PairKind::SphereInPolyhedron, Some(Shape::Polyhedron(poly))) => {
            -(sb.orientation * poly.faces().get(index)?.normal)
        }
        _ => return None,
    };
    let va = sa.velocity + sa.angular_velocity.cross(p - sa.position);
    let vb = sb.velocity + sb.angular_velocity.cross(p - sb.position);
    Some(normal.dot(va - vb))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::Body;
    use crate::model::ModelBuilder;
    use crate::scenes::solid_prism;
    use glam::DQuat;

    /// The detection without screening: every feature computed exactly (the definition the
    /// screened [`detect`] must reproduce contact for contact).
    #[allow(clippy::too_many_arguments)]
    fn detect_exhaustive(
        pairs: &[CollisionPair],
        bodies: &[Body],
        state: &State,
        v: &[DVec3],
        w: &[DVec3],
        h: f64,
        margin: f64,
    ) -> Vec<Contact> {
        let mut out = Vec::new();
        for (pi, pair) in pairs.iter().enumerate() {
            let count = match (&bodies[pair.a].shape, &bodies[pair.b].shape) {
                (Some(Shape::Polyhedron(p)), _) => p.vertices().len(),
                (_, Some(Shape::Polyhedron(p))) => p.faces().len(),
                _ => 1,
            };
            for k in 0..count {
                let feature = ((pi as u64) << 32) | k as u64;
                let (point, gap) = feature_point_gap(pairs, bodies, state, feature).unwrap();
                let normal = match pair.kind {
                    PairKind::SphereInPolyhedron => {
                        let Some(Shape::Polyhedron(p)) = &bodies[pair.b].shape else {
                            unreachable!()
                        };
                        -(state.bodies[pair.b].orientation * p.faces()[k].normal)
                    }
                    _ => state.bodies[pair.b].orientation * DVec3::Z,
                };
                let u_n = normal.dot(
                    point_velocity(state, v, w, pair.a, point)
                        - point_velocity(state, v, w, pair.b, point),
                );
                if gap < margin + 2.0 * h * (-u_n).max(0.0) {
                    let (t1, t2) = tangent_basis(normal);
                    out.push(Contact {
                        pair: pi,
                        body_a: pair.a,
                        body_b: pair.b,
                        point,
                        normal,
                        tangents: [t1, t2],
                        gap,
                        feature,
                        friction: pair.friction,
                        restitution: pair.restitution,
                    });
                }
            }
        }
        out
    }

    /// xorshift64*: a dependency-free stream of uniform numbers in [0, 1).
    struct Rng(u64);
    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        }
        fn range(&mut self, a: f64, b: f64) -> f64 {
            a + (b - a) * self.next()
        }
        fn vector(&mut self, r: f64) -> DVec3 {
            DVec3::new(self.range(-r, r), self.range(-r, r), self.range(-r, r))
        }
    }

    /// An octagonal frame (body 1) and the ground (body 0) in contact with mu = 0.8 (pair 0).
    fn octagon_on_ground() -> (ModelBuilder, crate::body::BodyId) {
        let mut b = ModelBuilder::new();
        let ground = b
            .add_body(
                Body::fixed("ground", Some(Shape::incline(0.0).unwrap())),
                BodyState::at(DVec3::ZERO),
            )
            .unwrap();
        let frame = b
            .add_body(
                solid_prism("frame", 8, 0.1, 0.3, 1.0).unwrap(),
                BodyState::at(DVec3::ZERO),
            )
            .unwrap();
        b.add_contact(frame, ground, 0.8, 0.0).unwrap();
        (b, frame)
    }

    /// A frame tilted just above the ground, some vertices inside the margin and one below
    /// the surface: each vertex's contact point is its foot on the plane (n . p = d), at its
    /// gap below the vertex (p + phi n is the vertex).
    #[test]
    fn a_vertex_contact_is_at_the_vertex_foot() {
        let (b, frame) = octagon_on_ground();
        let (model, mut state) = b.build();
        let Some(Shape::Polyhedron(poly)) = &model.bodies[frame.0].shape else {
            unreachable!()
        };
        let q = DQuat::from_rotation_x(0.003) * DQuat::from_rotation_y(0.002);
        let lowest = poly
            .vertices()
            .iter()
            .map(|p| (q * *p).z)
            .fold(f64::INFINITY, f64::min);
        state.bodies[frame.0].orientation = q;
        state.bodies[frame.0].position = DVec3::new(0.3, -0.2, -lowest - 1e-4);
        let still = vec![DVec3::ZERO; 2];
        let mut out = Vec::new();
        detect(
            &model.pairs,
            &model.bodies,
            &state,
            &still,
            &still,
            1.0 / 60.0,
            model.contact.margin,
            &mut out,
        );
        assert!(out.len() >= 3, "{out:?}");
        assert!(out.iter().any(|c| c.gap < 0.0) && out.iter().any(|c| c.gap > 0.0));
        for c in &out {
            assert!(c.point.z.abs() <= 1e-15, "{c:?}");
            let vertex = state.bodies[frame.0].position
                + q * poly.vertices()[(c.feature & 0xffff_ffff) as usize];
            assert!(
                (c.point + c.gap * c.normal - vertex).length() <= 1e-15,
                "{c:?}"
            );
        }
    }

    /// Random poses and speeds of an octagonal frame on the ground with a ball inside it, at
    /// three step sizes. Half the trials are random; in the other half the frame falls
    /// straight down, or the ball moves straight at one wall of a frame at rest, so that
    /// |u_n| equals the screen's speed bound and the feature's gap is placed within 3 mm of
    /// margin + 2 h |u_n|, where the screening's decision is tightest. The screened
    /// detection finds the same contacts as the exhaustive one, bit for bit.
    #[test]
    fn screening_changes_no_contact() {
        let (mut b, frame) = octagon_on_ground();
        let ball = b
            .add_body(
                Body::point_mass("ball", 1.0, Some(0.02)).unwrap(),
                BodyState::at(DVec3::ZERO),
            )
            .unwrap();
        b.add_containment(ball, frame, 0.3).unwrap();
        let (model, mut state) = b.build();
        let Some(Shape::Polyhedron(poly)) = &model.bodies[frame.0].shape else {
            unreachable!()
        };
        let margin = model.contact.margin;
        let (mut rng, mut out) = (Rng(0x9e37_79b9_7f4a_7c15), Vec::new());
        let (mut contacts, mut speculative, mut trials) = (0usize, 0usize, 0usize);
        for h in [1e-3, 1.0 / 60.0, 0.05] {
            for trial in 0..6000 {
                let q = DQuat::from_xyzw(rng.next(), rng.next(), rng.next(), rng.next() - 0.5)
                    .normalize();
                let mut v_free = vec![DVec3::ZERO; 3];
                let mut w_free = vec![DVec3::ZERO; 3];
                let lowest = poly
                    .vertices()
                    .iter()
                    .map(|p| (q * *p).z)
                    .fold(f64::INFINITY, f64::min);
                let xy = DVec3::new(rng.range(-30.0, 30.0), rng.range(-30.0, 30.0), 0.0);
                let near = rng.range(-0.003, 0.003);
                let (position, ball_at) = match trial % 4 {
                    // Random: the lowest vertex from 1 cm deep to 5 cm above the ground.
                    0 | 1 => {
                        (v_free[frame.0], w_free[frame.0]) = (rng.vector(2.0), rng.vector(20.0));
                        (v_free[ball.0], w_free[ball.0]) = (rng.vector(2.0), rng.vector(1.0));
                        let p = xy + DVec3::Z * (-lowest + rng.range(-0.01, 0.05));
                        (p, p + q * rng.vector(0.12))
                    }
                    // Falling straight down at speed s: the lowest vertex near margin + 2 h s.
                    2 => {
                        let speed = rng.range(0.0, 3.0);
                        v_free[frame.0] = -speed * DVec3::Z;
                        let p = xy + DVec3::Z * (-lowest + margin + 2.0 * h * speed + near);
                        (p, p + q * rng.vector(0.05))
                    }
                    // The ball at speed s straight at face k: its gap near margin + 2 h s.
                    _ => {
                        let speed = rng.range(0.0, 3.0);
                        let face = &poly.faces()[(rng.next() * 10.0) as usize];
                        v_free[ball.0] = speed * (q * face.normal);
                        let p = xy + DVec3::Z * (-lowest + rng.range(0.0, 0.05));
                        let depth = face.offset - 0.02 - (margin + 2.0 * h * speed + near);
                        (p, p + q * (face.normal * depth))
                    }
                };
                state.bodies[frame.0].orientation = q;
                state.bodies[frame.0].position = position;
                state.bodies[ball.0].position = ball_at;
                let exact = detect_exhaustive(
                    &model.pairs,
                    &model.bodies,
                    &state,
                    &v_free,
                    &w_free,
                    h,
                    margin,
                );
                detect(
                    &model.pairs,
                    &model.bodies,
                    &state,
                    &v_free,
                    &w_free,
                    h,
                    margin,
                    &mut out,
                );
                assert_eq!(out, exact, "h = {h}, state {state:?}");
                contacts += exact.len();
                speculative += exact.iter().filter(|c| c.gap >= margin).count();
                trials += 1;
            }
        }
        // The sample reaches the decision's boundary: contacts kept only by their speed.
        assert!(
            contacts > trials && speculative > trials / 4,
            "{contacts} {speculative}"
        );
    }
}
