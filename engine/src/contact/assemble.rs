//! Assembly: (contacts, M^-1, v*) => Jacobian rows, Delassus N = J M^-1 J^T and
//! r = J v* + c.
//!
//! Row k = 3 i + a of contact i uses direction d_a in (n, t1, t2). Its Jacobian acts on body a
//! as (d, r_a x d) and on body b as -(d, r_b x d), r the lever arm from each centre of mass to
//! the contact point. Then
//!     N_kl = sum over bodies shared by rows k and l of s_k s_l (m^-1 d_k . d_l) + j_k . I^-1 j_l
//! with s = +1 on side a, -1 on side b and j the signed angular Jacobian.
//! The normal row's bias is c_n = phi / t_c for a gap, t_c the time left before positions are
//! next read (speculative: the contact may close exactly by then, never more), and
//! push_out * phi / h for a penetration, h the whole step (so that a short sub-step never
//! pushes out faster); with restitution e and an approach faster than the threshold,
//! c_n = min(c_n, e u_n^-) makes the contact bounce.

use super::{Contact, ContactParams, ContactRows};
use glam::{DMat3, DVec3};

/// Builds `rows`, the dense column-major Delassus `n_mat` (3m x 3m), `r` (3m) and the free
/// normal velocities u_n = n . (v*_a - v*_b) at the contact points (m, m/s).
#[allow(clippy::too_many_arguments)]
pub(crate) fn assemble(
    contacts: &[Contact],
    positions: &[DVec3],
    inv_mass: &[f64],
    inv_inertia_world: &[DMat3],
    v_free: &[DVec3],
    w_free: &[DVec3],
    closing: f64,
    push_out_time: f64,
    params: &ContactParams,
    rows: &mut Vec<ContactRows>,
    n_mat: &mut Vec<f64>,
    r: &mut Vec<f64>,
    normal_velocity: &mut Vec<f64>,
) {
    let m = contacts.len();
    let dim = 3 * m;
    rows.clear();
    r.clear();
    normal_velocity.clear();
    for c in contacts {
        let (a, b) = (c.body_a, c.body_b);
        let ra = c.point - positions[a];
        let rb = c.point - positions[b];
        let dirs = [c.normal, c.tangents[0], c.tangents[1]];
        let mut row = ContactRows {
            inv_mass_a: inv_mass[a],
            inv_mass_b: inv_mass[b],
            ..Default::default()
        };
        let va = v_free[a] + w_free[a].cross(ra);
        let vb = v_free[b] + w_free[b].cross(rb);
        // A side on a body that does not move (1/m = 0: the ground, a prescribed body) is
        // read nowhere, neither in N (its pairs are left out below) nor by the kick: its
        // angular rows stay zero.
        for (k, d) in dirs.iter().enumerate() {
            if inv_mass[a] != 0.0 {
                row.ang_a[k] = ra.cross(*d);
                row.ang_w_a[k] = inv_inertia_world[a] * row.ang_a[k];
            }
            if inv_mass[b] != 0.0 {
                row.ang_b[k] = -rb.cross(*d);
                row.ang_w_b[k] = inv_inertia_world[b] * row.ang_b[k];
            }
        }
        let u_n = c.normal.dot(va - vb);
        normal_velocity.push(u_n);
        let mut bias = if c.gap >= 0.0 {
            c.gap / closing
        } else {
            params.push_out * c.gap / push_out_time
        };
        if c.restitution > 0.0 && u_n < -params.restitution_threshold {
            bias = bias.min(c.restitution * u_n);
        }
        r.push(u_n + bias);
        r.push(c.tangents[0].dot(va - vb));
        r.push(c.tangents[1].dot(va - vb));
        rows.push(row);
    }
    // Every entry is written below (the upper blocks and their mirror images), so the
    // buffer is only sized, not cleared.
    n_mat.resize(dim * dim, 0.0);
    let n = &mut n_mat[..];
    for (j, (cj, rj)) in contacts.iter().zip(rows.iter()).enumerate() {
        let dj = [cj.normal, cj.tangents[0], cj.tangents[1]];
        for (i, (ci, ri)) in contacts.iter().zip(rows.iter()).enumerate().take(j + 1) {
            // The pairs of sides that share a body: (sign_i sign_j, ang_i, ang_w_j, 1/m), in
            // the order a-a, a-b, b-a, b-b. A static body (the ground), whose 1/m (0 exactly
            // only for a body that does not move) and I^-1 are 0, adds nothing and is left
            // out; a pair of contacts on no common moving body has a zero block.
            let candidates = [
                (
                    ci.body_a,
                    cj.body_a,
                    1.0,
                    &ri.ang_a,
                    &rj.ang_w_a,
                    ri.inv_mass_a,
                ),
                (
                    ci.body_a,
                    cj.body_b,
                    -1.0,
                    &ri.ang_a,
                    &rj.ang_w_b,
                    ri.inv_mass_a,
                ),
                (
                    ci.body_b,
                    cj.body_a,
                    -1.0,
                    &ri.ang_b,
                    &rj.ang_w_a,
                    ri.inv_mass_b,
                ),
                (
                    ci.body_b,
                    cj.body_b,
                    1.0,
                    &ri.ang_b,
                    &rj.ang_w_b,
                    ri.inv_mass_b,
                ),
            ];
            let mut sides = [(0.0, &ri.ang_a, &rj.ang_w_a, 0.0); 4];
            let mut shared = 0;
            for (bi, bj, sign, ang_i, ang_w_j, im) in candidates {
                if bi == bj && im != 0.0 {
                    sides[shared] = (sign, ang_i, ang_w_j, im);
                    shared += 1;
                }
            }
            // block[ka][kb] = N at (row 3 i + ka, column 3 j + kb).
            let mut block = [[0.0; 3]; 3];
            let di = [ci.normal, ci.tangents[0], ci.tangents[1]];
            if shared == 1 {
                // One moving body in common (the frame on the ground): straight-line code,
                // the same sum 0 + term as the loop below.
                let (sign, ang_i, ang_w_j, im) = sides[0];
                for (ka, out) in block.iter_mut().enumerate() {
                    for (kb, entry) in out.iter_mut().enumerate() {
                        *entry =
                            0.0 + (sign * im * di[ka].dot(dj[kb]) + ang_i[ka].dot(ang_w_j[kb]));
                    }
                }
            } else if shared > 1 {
                for (ka, out) in block.iter_mut().enumerate() {
                    for (kb, entry) in out.iter_mut().enumerate() {
                        let mut v = 0.0;
                        for &(sign, ang_i, ang_w_j, im) in &sides[..shared] {
                            v += sign * im * di[ka].dot(dj[kb]) + ang_i[ka].dot(ang_w_j[kb]);
                        }
                        *entry = v;
                    }
                }
            }
            for (ka, out) in block.iter().enumerate() {
                let (row, col) = (3 * i + ka, 3 * j);
                n[row * dim + col..row * dim + col + 3].copy_from_slice(out);
                for (kb, &v) in out.iter().enumerate() {
                    n[(col + kb) * dim + row] = v;
                }
            }
        }
    }
}

/// Applies impulses: v += M^-1 J^T lambda, per body.
pub(crate) fn apply_impulses(
    contacts: &[Contact],
    rows: &[ContactRows],
    lambda: &[f64],
    v: &mut [DVec3],
    w: &mut [DVec3],
) {
    for (i, (c, row)) in contacts.iter().zip(rows).enumerate() {
        let dirs = [c.normal, c.tangents[0], c.tangents[1]];
        for k in 0..3 {
            let l = lambda[3 * i + k];
            if l == 0.0 {
                continue;
            }
            // (A body that does not move, 1/m = 0, gains nothing.)
            if row.inv_mass_a != 0.0 {
                v[c.body_a] += dirs[k] * (l * row.inv_mass_a);
                w[c.body_a] += row.ang_w_a[k] * l;
            }
            if row.inv_mass_b != 0.0 {
                v[c.body_b] -= dirs[k] * (l * row.inv_mass_b);
                w[c.body_b] += row.ang_w_b[k] * l;
            }
        }
    }
}
