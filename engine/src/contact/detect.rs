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
                let n = sb.orientation * *normal;
                let d = n.dot(sb.position) + offset;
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
                let n = sb.orientation * *normal;
                let d = n.dot(sb.position) + offset;
                let c = sa.position;
                push(c - *radius * n, n, n.dot(c) - d - radius, 0);
            }
            PairKind::SphereInPolyhedron => {
                let (Some(Shape::Sphere { radius }), Some(Shape::Polyhedron(poly))) =
                    (&bodies[a].shape, &bodies[b].shape)
                else {
                    continue;
                };
                let c = sa.position;
                for (k, f) in poly.faces().iter().enumerate() {
                    // Face plane in the world: n_f . x = d_f; the sphere must stay on the inner
                    // side, so the contact normal points inward (-n_f).
                    let nf = sb.orientation * f.normal;
                    let d = nf.dot(sb.position) + f.offset;
                    push(c + *radius * nf, -nf, d - nf.dot(c) - radius, k);
                }
            }
        }
    }
}
