//! End rows, exactly as in the "End rows" tables of `docs/discretisation.md`.
//!
//! `x` is the end node's `r, q, Q, n` (`x[0..14]`) then the roll-gauge torque `tau`
//! (`x[14]`); `p` the row's parameters in the doc's order.

use num_dual::DualNum;

use super::math::*;
use crate::kernel::EndRow;
use crate::layout::END_INPUTS;

/// The value of one end row (or of one additive contribution to a row).
///
/// Generic over the number type like [`super::element_residual`]; `p` must hold at
/// least `row.param_count()` values.
#[inline(always)]
pub fn end_residual<D: DualNum<Primitive = f64> + Copy>(
    row: EndRow,
    x: &[D; END_INPUTS],
    p: &[f64],
) -> D {
    let r = v3(x, 0);
    let q = q4(x, 3);
    let dq = q4(x, 7);
    let n = v3(x, 11);
    let tau = x[14];
    match row {
        // [a1, a2, a3, v]
        EndRow::Position => dot3(r, p3(p, 0)) - p[3],
        // [qr1, qr2, qr3, qr4, a1, a2, a3, v]
        EndRow::Rotation => dot3(rotation_vector(q, p4(p, 0)).0, p3(p, 4)) - p[7],
        // [qr1, qr2, qr3, qr4, a1, a2, a3]
        EndRow::RotationZero => dot3(rotation_vector(q, p4(p, 0)).1, p3(p, 4)),
        // [s, a1, a2, a3, v]
        EndRow::Force => dot3(n, p3(p, 1)) * p[0] - p[4],
        EndRow::ForceBody => dot3(mat_t_vec(rot(q), n), p3(p, 1)) * p[0] - p[4],
        // [s, a1, a2, a3, v, A, B, C]
        EndRow::Moment => dot3(inertial_moment([p[5], p[6], p[7]], q, dq), p3(p, 1)) * p[0] - p[4],
        EndRow::MomentBody => dot3(body_moment([p[5], p[6], p[7]], q, dq), p3(p, 1)) * p[0] - p[4],
        // [s, a1, a2, a3, k, d0]
        EndRow::SpringTranslation => {
            let a = p3(p, 1);
            dot3(n, a) * p[0] + (dot3(r, a) - p[5]) * p[4]
        }
        // [s, qr1, qr2, qr3, qr4, a1, a2, a3, k, d0, A, B, C]
        EndRow::SpringRotation => {
            let a = p3(p, 5);
            let m = inertial_moment([p[10], p[11], p[12]], q, dq);
            let phi = rotation_vector(q, p4(p, 1)).0;
            dot3(m, a) * p[0] + (dot3(phi, a) - p[9]) * p[8]
        }
        EndRow::UnitNorm => dot4(q, q) - 1.0,
        EndRow::QDotDq => dot4(q, dq),
        // [qr1, qr2, qr3, qr4, v]: the fourth component of conj(qr) ⊗ q.
        EndRow::RollGauge => qmul(conj(p4(p, 0)), q)[3] - p[4],
        // [s, a1, a2, a3, A, B, C, w01, w02, w03]
        EndRow::MomentW0 => {
            let kw0: V3<D> = [c(p[4] * p[7]), c(p[5] * p[8]), c(p[6] * p[9])];
            -dot3(mat_vec(rot(q), kw0), p3(p, 1)) * p[0]
        }
        EndRow::MomentBodyW0 => {
            let kw0 = p[4] * p[7] * p[1] + p[5] * p[8] * p[2] + p[6] * p[9] * p[3];
            c(-p[0] * kw0)
        }
        // [a1, a2, a3]
        EndRow::GaugeTorque => tau * dot3(d3(q), p3(p, 0)),
        EndRow::GaugeTorqueBody => tau * p[2],
    }
}
