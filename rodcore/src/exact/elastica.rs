//! The elastica of a clamped-free inextensible cantilever under a dead tip force
//! perpendicular to the clamp tangent.
//!
//! With `θ(s)` the angle of the tangent from the clamp tangent `e_t` toward the
//! force direction `e_f`, `λ = P / EI`: `θ'' = -λ cos θ`, `θ(0) = 0`, `θ'(L) = 0`
//! (no tip moment). The first integral `θ'² = 2 λ (sin θ_L - sin θ)` with
//! `β = θ + π/2`, `k = sin(β_L / 2)`, `sin(β/2) = k sin φ` gives
//! `ds = dφ / (sqrt(λ) Δ)`, `Δ = sqrt(1 - k² sin² φ)`, so
//!
//! - `sqrt(λ) L = K(k) - F(φ₀, k)`, `sin φ₀ = 1 / (sqrt 2 k)` (the inverse problem
//!   for the tip angle `θ_L = 2 asin k - π/2`);
//! - `x = (2k / sqrt λ) (cos φ₀ - cos φ)`, `y = s - 2 (E(φ, k) - E(φ₀, k)) / sqrt λ`;
//! - curvature `θ' = 2 k sqrt(λ) cos φ`, clamp moment `EI θ'(0) = P x_L`.
//!
//! The complement `k' = sin(g/2)`, `g = π/2 - θ_L`, is the unknown: it keeps its
//! digits when the tip angle approaches π/2 under large loads. `K - F(φ₀)` is
//! evaluated as one Carlson integral (no cancellation for small loads), and `φ(s)`
//! through the shift `u → K - u`: with `τ = sqrt(λ) (L - s)`,
//! `sin φ = cn τ / dn τ`, `cos φ = k' sn τ / dn τ`, `Δ = k' / dn τ`.

use super::elliptic::{self, Modulus, carlson_rf};
use super::{ExactError, Pose, RodSolution, cross, dot, positive, root, unit};
use crate::quat;

/// The solved elastica.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Elastica {
    /// Rod length (m).
    pub length: f64,
    /// Bending stiffness `EI` (N m²).
    pub bending: f64,
    /// Tip force magnitude `P` (N).
    pub force: f64,
    /// Clamp attitude; its d3 is the clamp tangent `e_t`.
    pub clamp: [f64; 4],
    /// Unit force direction `e_f`, perpendicular to `e_t`.
    pub direction: [f64; 3],
    /// `sqrt(P / EI)` (1/m).
    root_lambda: f64,
    modulus: Modulus,
    /// `sin φ₀`, `cos φ₀`, `E(φ₀, k)`.
    sin0: f64,
    cos0: f64,
    e0: f64,
}

/// `K(k) - F(φ₀, k)` for `g = π/2 - θ_L`, as `sin χ₀ RF(k'² cos² χ₀, k'² + k² sin² χ₀, k'²)`
/// with `χ₀ = π/2 - φ₀` (homogeneity of RF applied to `∫₀^χ₀ dχ / sqrt(k'² + k² sin² χ)`).
fn scaled_length(g: f64) -> f64 {
    let (k, kc) = ((0.5 * g).cos(), (0.5 * g).sin());
    let cos_chi = 1.0 / (std::f64::consts::SQRT_2 * k);
    let sin_chi = g.cos().max(0.0).sqrt() / (std::f64::consts::SQRT_2 * k);
    let kc2 = kc * kc;
    sin_chi
        * carlson_rf(
            kc2 * cos_chi * cos_chi,
            kc2 + k * k * sin_chi * sin_chi,
            kc2,
        )
}

impl Elastica {
    /// Solves the elastica of a rod of length `length` (m), bending stiffness
    /// `bending` (N m²), tip force `force` (N, `>= 0`) along `direction` (any
    /// length, perpendicular to the clamp tangent d3 of `clamp`).
    pub fn new(
        length: f64,
        bending: f64,
        force: f64,
        clamp: [f64; 4],
        direction: [f64; 3],
    ) -> Result<Elastica, ExactError> {
        positive("length", length)?;
        positive("bending stiffness", bending)?;
        if !(force.is_finite() && force >= 0.0) {
            return Err(ExactError::Invalid {
                field: "tip force",
                value: force,
                rule: "must be finite and not negative (its direction carries the sign)",
            });
        }
        let clamp = quat::normalised(clamp);
        let direction = unit("force direction", direction)?;
        let along = dot(direction, quat::director(clamp, 2));
        if along.abs() > 1e-9 {
            return Err(ExactError::Invalid {
                field: "force direction . clamp tangent",
                value: along,
                rule: "the tip force must be perpendicular to the clamp tangent",
            });
        }
        let root_lambda = (force / bending).sqrt();
        let target = root_lambda * length;
        let g = if force == 0.0 {
            std::f64::consts::FRAC_PI_2
        } else {
            // G(g) falls from +∞ (g → 0) to 0 (g = π/2): bracket from below.
            let mut lo = 0.25;
            while scaled_length(lo) < target {
                lo *= 0.5;
                if lo < 1e-300 {
                    return Err(ExactError::Invalid {
                        field: "load parameter P L^2 / EI",
                        value: target * target,
                        rule: "too large for double precision (tip angle within 1e-300 of 90 deg)",
                    });
                }
            }
            root::bracketed(
                |g| scaled_length(g) - target,
                lo,
                std::f64::consts::FRAC_PI_2,
            )
            .expect("G(lo) >= target > 0 = G(π/2)")
        };
        let modulus = Modulus {
            k: (0.5 * g).cos(),
            kc: (0.5 * g).sin(),
        };
        let sin0 = 1.0 / (std::f64::consts::SQRT_2 * modulus.k);
        let cos0 = g.cos().max(0.0).sqrt() / (std::f64::consts::SQRT_2 * modulus.k);
        let e0 = elliptic::second_kind(sin0.atan2(cos0), modulus);
        Ok(Elastica {
            length,
            bending,
            force,
            clamp,
            direction,
            root_lambda,
            modulus,
            sin0,
            cos0,
            e0,
        })
    }

    /// The load parameter `P L² / EI`.
    pub fn load_parameter(&self) -> f64 {
        self.force * self.length * self.length / self.bending
    }

    /// The clamp tangent `e_t`.
    pub fn tangent(&self) -> [f64; 3] {
        quat::director(self.clamp, 2)
    }

    /// The modulus `k = sin(π/4 + θ_L/2)` with its complement.
    pub fn modulus(&self) -> Modulus {
        self.modulus
    }

    /// Tip rotation `θ_L` (rad), from `e_t` toward `e_f`.
    pub fn tip_angle(&self) -> f64 {
        if self.force == 0.0 {
            return 0.0;
        }
        std::f64::consts::FRAC_PI_2 - 2.0 * self.modulus.kc.asin()
    }

    /// The tangent angle `θ(s)` (rad), the position `(x, y)` along `e_t`, `e_f` (m)
    /// and the curvature `θ'(s)` (1/m).
    pub fn plane(&self, s: f64) -> (f64, [f64; 2], f64) {
        if self.force == 0.0 {
            return (0.0, [s, 0.0], 0.0);
        }
        let m = self.modulus;
        let rl = self.root_lambda;
        let j = elliptic::jacobi(rl * (self.length - s), m);
        let sin_phi = j.cn / j.dn;
        let cos_phi = m.kc * j.sn / j.dn;
        let delta = m.kc / j.dn;
        let phi = sin_phi.atan2(cos_phi);
        let x = 2.0 * m.k / rl * (self.cos0 - cos_phi);
        let y = s - 2.0 * (elliptic::second_kind(phi, m) - self.e0) / rl;
        // sin θ = 2 k² sin² φ - 1 = k² sin² φ - Δ², cos θ = 2 k sin φ Δ.
        let theta =
            (m.k * m.k * sin_phi * sin_phi - delta * delta).atan2(2.0 * m.k * sin_phi * delta);
        (theta, [x, y], 2.0 * m.k * rl * cos_phi)
    }

    /// Tip position along `e_t` and `e_f` (m).
    pub fn tip(&self) -> [f64; 2] {
        self.plane(self.length).1
    }

    /// The moment the clamp applies (N m), about `e_t × e_f`: `P x_L`.
    pub fn clamp_moment(&self) -> f64 {
        self.bending * self.plane(0.0).2
    }

    /// `sin φ₀` and `cos φ₀` of the clamp.
    pub fn clamp_amplitude(&self) -> (f64, f64) {
        (self.sin0, self.cos0)
    }
}

impl RodSolution for Elastica {
    fn length(&self) -> f64 {
        self.length
    }

    fn pose(&self, s: f64) -> Pose {
        let (theta, [x, y], dtheta) = self.plane(s);
        let et = self.tangent();
        let ef = self.direction;
        let b = cross(et, ef);
        let q = quat::mul(quat::axis_angle(b, theta), self.clamp);
        Pose {
            s,
            r: std::array::from_fn(|k| x * et[k] + y * ef[k]),
            q,
            curvature: quat::rotate_inverse(self.clamp, b).map(|c| c * dtheta),
            force: ef.map(|c| c * self.force),
            moment: b.map(|c| c * self.bending * dtheta),
        }
    }
}
