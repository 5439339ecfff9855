//! The perfectly flexible, inextensible heavy cable of length `S` hanging between
//! two supports under a weight `w` per length.
//!
//! In the vertical plane through the supports (horizontal span `D`, rise `V` from
//! the first support to the second), with `c = H / w` (`H` the constant horizontal
//! tension) and the slope parameter `u` (`dz/dx = sinh u`):
//!
//! - the length condition `sqrt(S² - V²) = 2 c sinh(D / (2c))`, solved for
//!   `ξ = D / (2c)` from `sinh ξ / ξ = sqrt(S² - V²) / D` (safeguarded Newton on the
//!   logarithm, which is monotonic and nearly linear for large `ξ`);
//! - `u_a = atanh(V / S) - ξ` at the first support, and along the arc length `s`:
//!   `sinh u = sinh u_a + s / c`, `x = c (u - u_a)`,
//!   `z = 2 c sinh((u + u_a)/2) sinh((u - u_a)/2)` (i.e. `c (cosh u - cosh u_a)`
//!   without cancellation);
//! - tension `T = H cosh u`, internal force `n = T t` (`t` the unit tangent).

use super::{ExactError, dot, norm, positive, root, unit};

/// The solved catenary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Catenary {
    /// First and second support (m).
    pub a: [f64; 3],
    /// Second support (m).
    pub b: [f64; 3],
    /// Cable length (m).
    pub length: f64,
    /// Weight per length (N/m), acting along `down`.
    pub weight: f64,
    /// Unit direction of the weight (normalised by [`Catenary::new`]).
    pub down: [f64; 3],
    /// Unit horizontal direction from `a` toward `b`.
    horizontal: [f64; 3],
    /// `c = H / w` (m) and the slope parameter at `a`.
    c: f64,
    ua: f64,
}

/// A point of the catenary.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CablePoint {
    /// Arc length from the first support `a` (m).
    pub s: f64,
    /// Position (m).
    pub r: [f64; 3],
    /// Unit tangent, toward increasing `s`.
    pub tangent: [f64; 3],
    /// Tension (N).
    pub tension: f64,
    /// Internal force `T t` (N), inertial axes (`docs/theory.md` section 2).
    pub force: [f64; 3],
    /// Curvature `1 / (c cosh² u)` (1/m); the tangent turns from the horizontal
    /// toward `up` (about `horizontal × up`).
    pub curvature: f64,
}

/// `ln(sinh ξ / ξ)`, with its series near 0.
fn log_sinhc(xi: f64) -> f64 {
    if xi < 1e-4 {
        xi * xi / 6.0
    } else if xi > 30.0 {
        xi - std::f64::consts::LN_2 - xi.ln() + (-(2.0 * xi)).exp().ln_1p()
    } else {
        (xi.sinh() / xi).ln()
    }
}

impl Catenary {
    /// The cable of length `length` (m) from `a` to `b` (m) under `weight` (N/m)
    /// along `down` (any length). The supports must not lie on one vertical, and
    /// the cable must be longer than their distance.
    pub fn new(
        a: [f64; 3],
        b: [f64; 3],
        length: f64,
        weight: f64,
        down: [f64; 3],
    ) -> Result<Catenary, ExactError> {
        positive("cable length", length)?;
        positive("weight per length", weight)?;
        let down = unit("weight direction", down)?;
        let chord = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        let rise = -dot(chord, down);
        let flat: [f64; 3] = std::array::from_fn(|k| chord[k] + rise * down[k]);
        let span = norm(flat);
        if span.is_nan() || span <= 1e-12 * length {
            return Err(ExactError::Invalid {
                field: "horizontal span",
                value: span,
                rule: "the supports must not lie on one vertical",
            });
        }
        let distance = norm(chord);
        if distance.is_nan() || length <= distance {
            return Err(ExactError::Invalid {
                field: "cable length",
                value: length,
                rule: "must exceed the distance between the supports",
            });
        }
        let horizontal = flat.map(|c| c / span);
        let ratio = ((length - rise) * (length + rise)).sqrt() / span;
        let target = ratio.ln();
        let mut hi = 1.0;
        while log_sinhc(hi) < target {
            hi *= 2.0;
        }
        let xi = root::bracketed(|x| log_sinhc(x) - target, 0.0, hi)
            .expect("log_sinhc(0) = 0 < target <= log_sinhc(hi)");
        let c = span / (2.0 * xi);
        let ua = (rise / length).atanh() - xi;
        Ok(Catenary {
            a,
            b,
            length,
            weight,
            down,
            horizontal,
            c,
            ua,
        })
    }

    /// Horizontal tension `H = w c` (N), constant along the cable.
    pub fn horizontal_tension(&self) -> f64 {
        self.weight * self.c
    }

    /// Unit horizontal direction from the first support toward the second.
    pub fn horizontal(&self) -> [f64; 3] {
        self.horizontal
    }

    /// The catenary parameter `c = H / w` (m).
    pub fn parameter(&self) -> f64 {
        self.c
    }

    /// The point at arc length `s` from `a`.
    pub fn at(&self, s: f64) -> CablePoint {
        let c = self.c;
        let u = (self.ua.sinh() + s / c).asinh();
        let x = c * (u - self.ua);
        let z = 2.0 * c * (0.5 * (u + self.ua)).sinh() * (0.5 * (u - self.ua)).sinh();
        let (sh, ch) = (u.sinh(), u.cosh());
        let up = self.down.map(|d| -d);
        let h = self.horizontal;
        let tangent: [f64; 3] = std::array::from_fn(|k| (h[k] + sh * up[k]) / ch);
        let tension = self.horizontal_tension() * ch;
        CablePoint {
            s,
            r: std::array::from_fn(|k| self.a[k] + x * h[k] + z * up[k]),
            tangent,
            tension,
            force: tangent.map(|t| t * tension),
            curvature: 1.0 / (c * ch * ch),
        }
    }
}
