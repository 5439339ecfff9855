//! The clamped-free column under an axial compressive dead load `P` at its tip.
//!
//! - Small deflections with a lateral tip force `H` (the amplification of a
//!   beam-column): `EI y'' = H (L - x) + P (y_L - y)`, whose tip deflection is
//!   `δ = (H / (P k)) (tan kL - kL)`, `k = sqrt(P / EI)`, valid below the
//!   critical load `P_cr = π² EI / (4 L²)` (`kL < π/2`).
//! - The buckled elastica, first mode, `P > P_cr`: `θ'' = -λ sin θ`, `θ(0) = 0`,
//!   `θ'(L) = 0`, with `sin(θ/2) = k sin φ`: `sqrt(λ) L = K(k)` fixes the tip angle
//!   `θ_L = 2 asin k`; along `s`, `u = sqrt(λ) s`, `φ = am u`,
//!   axial `x = (2 E(φ) - u) / sqrt λ`, lateral `y = 2 k (1 - cn u) / sqrt λ`;
//!   tip deflection `2 k / sqrt λ`, tip drop `L - (2 E(k) - K(k)) / sqrt λ`.

use super::elliptic::{self, Modulus};
use super::{ExactError, Pose, RodSolution, cross, dot, positive, root, unit};
use crate::quat;

/// The critical (Euler) load of the clamped-free column, `π² EI / (4 L²)` (N).
pub fn critical_load(length: f64, bending: f64) -> f64 {
    std::f64::consts::PI.powi(2) * bending / (4.0 * length * length)
}

/// Tip deflection (m) of the clamped-free beam-column under axial compression
/// `axial` (N, `0 <= P < P_cr`) and lateral tip force `lateral` (N), small
/// deflections: `(H / (P k)) (tan kL - kL)`; at `P = 0` the cantilever's
/// `H L³ / (3 EI)`.
pub fn amplified_tip_deflection(
    length: f64,
    bending: f64,
    axial: f64,
    lateral: f64,
) -> Result<f64, ExactError> {
    positive("length", length)?;
    positive("bending stiffness", bending)?;
    let pcr = critical_load(length, bending);
    if !(axial.is_finite() && (0.0..pcr).contains(&axial)) {
        return Err(ExactError::Invalid {
            field: "axial load",
            value: axial,
            rule: "must lie in [0, P_cr) with P_cr = pi^2 EI / (4 L^2)",
        });
    }
    let kl = (axial / bending).sqrt() * length;
    let cantilever = lateral * length.powi(3) / (3.0 * bending);
    if kl < 1e-3 {
        // tan x - x = x³/3 + 2x⁵/15 + 17x⁷/315: the division by P k is 0/0 at P = 0.
        let x2 = kl * kl;
        return Ok(cantilever * (1.0 + 0.4 * x2 + 17.0 / 105.0 * x2 * x2));
    }
    Ok(lateral * length / (axial * kl) * (kl.tan() - kl))
}

/// The buckled clamped-free column (first mode).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BuckledColumn {
    /// Column length (m).
    pub length: f64,
    /// Bending stiffness `EI` (N m²).
    pub bending: f64,
    /// Axial compressive tip load `P > P_cr` (N).
    pub axial: f64,
    /// Clamp attitude (its d3 is the column axis `e_t`) and the unit direction
    /// `e_l` the column buckles toward (perpendicular to `e_t`).
    pub clamp: [f64; 4],
    /// Unit direction `e_l` the column buckles toward.
    pub lateral: [f64; 3],
    root_lambda: f64,
    modulus: Modulus,
}

impl BuckledColumn {
    /// Solves the first buckled mode; an error unless `length` and `bending` are
    /// positive, `axial` exceeds [`critical_load`] and `lateral` is perpendicular to
    /// the clamp's d3, and when the load is too large for double precision.
    pub fn new(
        length: f64,
        bending: f64,
        axial: f64,
        clamp: [f64; 4],
        lateral: [f64; 3],
    ) -> Result<BuckledColumn, ExactError> {
        positive("length", length)?;
        positive("bending stiffness", bending)?;
        let pcr = critical_load(length, bending);
        if !(axial.is_finite() && axial > pcr) {
            return Err(ExactError::Invalid {
                field: "axial load",
                value: axial,
                rule: "must exceed P_cr = pi^2 EI / (4 L^2) for a buckled shape",
            });
        }
        let clamp = quat::normalised(clamp);
        let lateral = unit("buckling direction", lateral)?;
        let along = dot(lateral, quat::director(clamp, 2));
        if along.abs() > 1e-9 {
            return Err(ExactError::Invalid {
                field: "buckling direction . column axis",
                value: along,
                rule: "the buckling direction must be perpendicular to the column axis",
            });
        }
        let root_lambda = (axial / bending).sqrt();
        let target = root_lambda * length;
        // K(k') falls from +∞ (k' → 0) to π/2 (k' = 1) as the complement grows.
        let k_of = |kc: f64| elliptic::complete_first(Modulus::from_complement(kc)) - target;
        let mut lo = 0.5;
        while k_of(lo) < 0.0 {
            lo *= 0.5;
            if lo < 1e-300 {
                return Err(ExactError::Invalid {
                    field: "axial load",
                    value: axial,
                    rule: "too large for double precision (tip angle within 1e-300 of 180 deg)",
                });
            }
        }
        let kc = root::bracketed(k_of, lo, 1.0).expect("K(lo) >= target > pi/2 = K(1)");
        Ok(BuckledColumn {
            length,
            bending,
            axial,
            clamp,
            lateral,
            root_lambda,
            modulus: Modulus::from_complement(kc),
        })
    }

    /// The modulus `k = sin(θ_L / 2)`.
    pub fn modulus(&self) -> Modulus {
        self.modulus
    }

    /// Tip rotation `θ_L = 2 asin k` (rad).
    pub fn tip_angle(&self) -> f64 {
        2.0 * self.modulus.k.asin()
    }

    /// Lateral tip deflection `2 k / sqrt λ` (m).
    pub fn tip_deflection(&self) -> f64 {
        2.0 * self.modulus.k / self.root_lambda
    }

    /// Tip drop `L - x_L` (m), `x_L = (2 E(k) - K(k)) / sqrt λ`.
    pub fn tip_drop(&self) -> f64 {
        let m = self.modulus;
        self.length
            - (2.0 * elliptic::complete_second(m) - elliptic::complete_first(m)) / self.root_lambda
    }

    /// Angle `θ(s)` (rad), position `(x, y)` along `e_t`, `e_l` (m), curvature (1/m).
    pub fn plane(&self, s: f64) -> (f64, [f64; 2], f64) {
        let m = self.modulus;
        let rl = self.root_lambda;
        let u = rl * s;
        let j = elliptic::jacobi(u, m);
        let x = (2.0 * elliptic::second_kind(j.am, m) - u) / rl;
        // 1 - cn = 2 sin²(am/2): no cancellation near the clamp.
        let half = (0.5 * j.am).sin();
        let y = 4.0 * m.k * half * half / rl;
        let theta = 2.0 * (m.k * j.sn).asin();
        (theta, [x, y], 2.0 * m.k * rl * j.cn)
    }
}

impl RodSolution for BuckledColumn {
    fn length(&self) -> f64 {
        self.length
    }

    fn pose(&self, s: f64) -> Pose {
        let (theta, [x, y], dtheta) = self.plane(s);
        let et = quat::director(self.clamp, 2);
        let el = self.lateral;
        let b = cross(et, el);
        Pose {
            s,
            r: std::array::from_fn(|k| x * et[k] + y * el[k]),
            q: quat::mul(quat::axis_angle(b, theta), self.clamp),
            curvature: quat::rotate_inverse(self.clamp, b).map(|c| c * dtheta),
            force: et.map(|c| -c * self.axial),
            moment: b.map(|c| c * self.bending * dtheta),
        }
    }
}
