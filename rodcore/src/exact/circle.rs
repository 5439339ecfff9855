//! The paper's circle (`docs/theory.md` section 8): P0 clamped at the origin with body
//! z along Y and body x along X (body y along -Z); PL loaded only by a bending
//! moment `M` about body x. The rod bends into a circle of radius `A / |M|` in the
//! Y-Z plane; a positive `M` curls it toward +Z.

use super::{Pose, RodSolution};
use crate::quat;

/// The circle of a rod of length `length` (m), bending stiffness `bending` (N m²)
/// under the end moment `moment` (N m) about body x.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Circle {
    /// Rod length (m).
    pub length: f64,
    /// Bending stiffness `A` about body x (N m²).
    pub bending: f64,
    /// The follower moment about body x the support at PL applies to the rod (N m);
    /// positive curls the rod toward +Z.
    pub moment: f64,
}

impl Circle {
    /// The clamp attitude: d1 = X, d2 = -Z, d3 = Y.
    pub fn clamp_attitude() -> [f64; 4] {
        quat::from_axes([1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0])
    }

    /// Signed curvature `M / A` (1/m).
    pub fn curvature(&self) -> f64 {
        self.moment / self.bending
    }

    /// Radius `A / |M|` (m).
    pub fn radius(&self) -> f64 {
        self.bending / self.moment.abs()
    }
}

impl RodSolution for Circle {
    fn length(&self) -> f64 {
        self.length
    }

    fn pose(&self, s: f64) -> Pose {
        let kappa = self.curvature();
        let angle = kappa * s;
        // Y = R sin(s/R), Z = sign(M) R (1 - cos(s/R)), written with the signed
        // curvature and the half-angle form so that M → 0 stays exact.
        let (y, z) = if kappa == 0.0 {
            (s, 0.0)
        } else {
            let half = 0.5 * angle;
            (angle.sin() / kappa, 2.0 * half.sin() * half.sin() / kappa)
        };
        Pose {
            s,
            r: [0.0, y, z],
            q: quat::mul(
                quat::axis_angle([1.0, 0.0, 0.0], angle),
                Self::clamp_attitude(),
            ),
            curvature: [kappa, 0.0, 0.0],
            force: [0.0; 3],
            moment: [self.moment, 0.0, 0.0],
        }
    }
}
