//! The paper's helix (`docs/theory.md` section 8). P0 at `(R, 0, 0)` with direction
//! cosines `[[-1, 0, 0], [0, -cos th, sin th], [0, sin th, cos th]]`; curve
//! `X = R cos(Ω s)`, `Y = R sin(Ω s)`, `Z = s cos th` with `Ω = sin th / R`;
//! curvature `κ = sin² th / R`, torsion `τ = Ω cos th`, twist `w3` (a material
//! frame turning about the tangent at `w3 - τ` relative to the Frenet frame). The
//! end loads that hold it: a force `(C Ω w3 - B Ω² cos th) e_Z` and the dead moment
//! `m(L) = B κ b(L) + C w3 d3(L)`.

use super::{Pose, RodSolution, cross};
use crate::quat;

/// A helix of radius `radius` (m) and nutation angle `nutation` (rad) on a rod of
/// length `length` (m), bending `bending` (N m², A = B), torsion `torsion` (N m²)
/// and body twist `twist` (1/m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Helix {
    /// Rod length (m).
    pub length: f64,
    /// Bending stiffness `A = B` (N m²).
    pub bending: f64,
    /// Torsional stiffness `C` (N m²).
    pub torsion: f64,
    /// Helix radius `R` (m).
    pub radius: f64,
    /// Nutation angle `θ` between the tangent and the helix axis Z (rad), complementary
    /// to the helix angle.
    pub nutation: f64,
    /// Body twist `w3` (1/m).
    pub twist: f64,
}

impl Helix {
    /// `Ω = sin th / R` (rad/m), the rate of turn about Z.
    pub fn rate(&self) -> f64 {
        self.nutation.sin() / self.radius
    }

    /// Curvature `κ = sin² th / R` (1/m).
    pub fn curvature(&self) -> f64 {
        self.nutation.sin().powi(2) / self.radius
    }

    /// Geometric torsion `τ = Ω cos th` (1/m).
    pub fn geometric_torsion(&self) -> f64 {
        self.rate() * self.nutation.cos()
    }

    /// The constant internal force along Z (N): `C Ω w3 - B Ω² cos th`.
    pub fn axial_force(&self) -> f64 {
        let om = self.rate();
        self.torsion * om * self.twist - self.bending * om * om * self.nutation.cos()
    }

    /// Tangent, principal normal and binormal at `s`.
    pub fn frenet(&self, s: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
        let (st, ct) = self.nutation.sin_cos();
        let (sp, cp) = (self.rate() * s).sin_cos();
        let t = [-st * sp, st * cp, ct];
        let n = [-cp, -sp, 0.0];
        (t, n, cross(t, n))
    }
}

impl RodSolution for Helix {
    fn length(&self) -> f64 {
        self.length
    }

    fn pose(&self, s: f64) -> Pose {
        let (t, n, b) = self.frenet(s);
        let kappa = self.curvature();
        let psi = (self.twist - self.geometric_torsion()) * s;
        let (sp, cp) = psi.sin_cos();
        let d1: [f64; 3] = std::array::from_fn(|k| cp * n[k] + sp * b[k]);
        let d2: [f64; 3] = std::array::from_fn(|k| -sp * n[k] + cp * b[k]);
        let om = self.rate();
        Pose {
            s,
            r: [
                self.radius * (om * s).cos(),
                self.radius * (om * s).sin(),
                s * self.nutation.cos(),
            ],
            q: quat::from_axes(d1, d2, t),
            curvature: [kappa * sp, kappa * cp, self.twist],
            force: [0.0, 0.0, self.axial_force()],
            moment: std::array::from_fn(|k| {
                self.bending * kappa * b[k] + self.torsion * self.twist * t[k]
            }),
        }
    }
}
