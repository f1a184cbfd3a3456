//! Contact detection: (poses, free velocities) => contact points, normals, gaps, feature ids.
//!
//! Every polyhedron vertex within the margin of the ground is a contact, so a face or edge on
//! the ground keeps all its vertices active: the centre of pressure, the tipping moment and the
//! pivot edge come out of the impulses exactly. The margin grows with the approach speed
//! (phi < margin + 2 h max(0, -u_n)) so that a fast vertex is caught one step early and the
//! speculative constraint u_n >= -phi/h stops it exactly at the surface.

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
        let mut push = |point: DVec3, normal: DVec3, gap: f64, index: usize| {
            let u_n = normal.dot(
                point_velocity(state, v_free, w_free, a, point)
                    - point_velocity(state, v_free, w_free, b, point),
            );
            if gap < margin + 2.0 * h * (-u_n).max(0.0) {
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
                for (k, v) in poly.vertices().iter().enumerate() {
                    let p = sa.position + sa.orientation * *v;
                    push(p, n, n.dot(p) - d, k);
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
                for (k, f) in poly.faces().iter().enumerate() {
                    let (p, n, gap) = sphere_in_face(sa.position, *radius, sb, f);
                    push(p, n, gap, k);
                }
            }
        }
    }
}

/// World plane n . x = d of a half-space given in its body's frame.
#[inline]
fn plane(body: &BodyState, normal: DVec3, offset: f64) -> (DVec3, f64) {
    let n = body.orientation * normal;
    (n, n.dot(body.position) + offset)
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
            let p = sa.position + sa.orientation * *poly.vertices().get(index)?;
            Some((p, n.dot(p) - d))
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
