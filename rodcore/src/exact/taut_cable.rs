//! The small-sag beam-cable: a rod of length `L` under tension `T` along its
//! chord, lateral load `-w` per length, bending stiffness `A`, clamped at `x = 0`
//! (deflection and slope zero), at `x = L` lateral position fixed and no moment.
//!
//! Linear theory: `A y'''' - T y'' = -w`, `y(0) = y'(0) = 0`, `y(L) = y''(L) = 0`.
//! With `k = sqrt(T / A)` the solution is
//! `y = w x² / (2T) + c0 + c1 x + c2 e^{-kx} + c3 e^{-k(L-x)}`: both exponentials
//! are at most one on `[0, L]`, so nothing overflows however large `kL` is (a
//! cosh/sinh form overflows beyond `kL ≈ 710`). With `E = e^{-kL}` and
//! `a = w / (T k²)` the boundary conditions give, in closed form,
//! `c2 = (a (1 - E - kL E) - w L² / (2T)) / (kL - 1 + (1 + kL) E²)`,
//! `c3 = -a - c2 E`, `c0 = -c2 - c3 E`, `c1 = k (c2 - c3 E)`.
//! The denominator vanishes like `(kL)³` for `kL → 0` (the pure beam), so the form
//! is for `kL >= 0.1`: the cable-like regime it is written for.

use super::{ExactError, positive};

/// The solved beam-cable.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TautCable {
    /// Length `L` (m).
    pub length: f64,
    /// Tension `T` along the chord (N).
    pub tension: f64,
    /// Lateral load per length (N/m), acting toward negative `y`.
    pub weight: f64,
    /// Bending stiffness `A` (N m²).
    pub bending: f64,
    k: f64,
    c: [f64; 4],
}

/// Deflection (m), slope (rad) and bending moment `A y''` (N m) at one `x`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deflection {
    /// Position along the chord from the clamp (m).
    pub x: f64,
    /// Lateral deflection (m).
    pub y: f64,
    /// Slope `y'` (rad, small).
    pub slope: f64,
    /// Bending moment `A y''` (N m).
    pub moment: f64,
}

impl TautCable {
    /// Solves the linear problem; an error unless `length`, `tension` and `bending` are
    /// positive, `weight` is finite and `L sqrt(T / A) >= 0.1`.
    pub fn new(
        length: f64,
        tension: f64,
        weight: f64,
        bending: f64,
    ) -> Result<TautCable, ExactError> {
        positive("length", length)?;
        positive("tension", tension)?;
        positive("bending stiffness", bending)?;
        if !weight.is_finite() {
            return Err(ExactError::Invalid {
                field: "weight per length",
                value: weight,
                rule: "must be finite",
            });
        }
        let k = (tension / bending).sqrt();
        let kl = k * length;
        if kl < 0.1 {
            return Err(ExactError::Invalid {
                field: "L sqrt(T / A)",
                value: kl,
                rule: "must be at least 0.1 (the closed form is for the cable-like regime)",
            });
        }
        let e = (-kl).exp();
        let a = weight / (tension * k * k);
        let c2 = (a * (1.0 - e - kl * e) - weight * length * length / (2.0 * tension))
            / (kl - 1.0 + (1.0 + kl) * e * e);
        let c3 = -a - c2 * e;
        let c0 = -c2 - c3 * e;
        let c1 = k * (c2 - c3 * e);
        Ok(TautCable {
            length,
            tension,
            weight,
            bending,
            k,
            c: [c0, c1, c2, c3],
        })
    }

    /// `k = sqrt(T / A)` (1/m); `1/k` is the width of the bending boundary layer.
    pub fn decay(&self) -> f64 {
        self.k
    }

    /// The deflection, slope and moment at `x` (m from the clamp).
    pub fn at(&self, x: f64) -> Deflection {
        let [c0, c1, c2, c3] = self.c;
        let (k, w, t) = (self.k, self.weight, self.tension);
        let ea = (-k * x).exp();
        let eb = (-k * (self.length - x)).exp();
        Deflection {
            x,
            y: w * x * x / (2.0 * t) + c0 + c1 * x + c2 * ea + c3 * eb,
            slope: w * x / t + c1 - k * c2 * ea + k * c3 * eb,
            moment: self.bending * (w / t + k * k * (c2 * ea + c3 * eb)),
        }
    }
}
