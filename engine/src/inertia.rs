//! Principal axes of an inertia tensor (faer's symmetric eigen-decomposition).

use glam::{DMat3, DVec3};

/// Principal moments (ascending, kg m^2) and the rotation whose columns are the corresponding
/// unit principal axes (right-handed), for a symmetric 3x3 tensor `inertia`.
pub fn principal_axes(inertia: DMat3) -> ([f64; 3], DMat3) {
    let m = faer::Mat::<f64>::from_fn(3, 3, |i, j| inertia.col(j)[i]);
    match m.self_adjoint_eigen(faer::Side::Lower) {
        Ok(evd) => {
            let s = evd.S().column_vector();
            let u = evd.U();
            let axis = |j: usize| DVec3::new(u[(0, j)], u[(1, j)], u[(2, j)]);
            let (a, b) = (axis(0), axis(1));
            // Make the frame right-handed: third axis = first x second.
            let c = a.cross(b);
            ([s[0], s[1], s[2]], DMat3::from_cols(a, b, c))
        }
        // Non-finite input: report NaN moments, which every caller rejects.
        Err(_) => ([f64::NAN; 3], DMat3::IDENTITY),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn diagonalises_a_rotated_tensor() {
        let q = glam::DQuat::from_scaled_axis(DVec3::new(0.3, -0.2, 0.9));
        let r = DMat3::from_quat(q);
        let d = DMat3::from_diagonal(DVec3::new(1.0, 2.0, 2.5));
        let (m, axes) = principal_axes(r * d * r.transpose());
        assert!((m[0] - 1.0).abs() < 1e-12 && (m[1] - 2.0).abs() < 1e-12);
        assert!((m[2] - 2.5).abs() < 1e-12);
        let back = axes.transpose() * (r * d * r.transpose()) * axes;
        assert!((back - d).abs().to_cols_array().iter().all(|x| *x < 1e-12));
        assert!((axes.determinant() - 1.0).abs() < 1e-12);
    }
}
