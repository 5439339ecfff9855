//! Closed-form equilibria, written from the mathematics, against which the
//! discrete solutions are verified (`spanrod verify`, `docs/verification.md`).
//!
//! SI units throughout (m, N, N m, rad). Internal force `n` and moment `m` follow
//! `docs/theory.md` section 2: the action of the part beyond `s` on the part before `s`,
//! in inertial axes.
//!
//! - [`circle`], [`helix`]: the paper's two cases (`docs/theory.md` section 8).
//! - [`elastica`]: the cantilever under a dead tip force perpendicular to the
//!   clamp, from elliptic integrals; [`column`](mod@column): the clamped-free column, linear
//!   amplification and buckled elastica.
//! - [`catenary`]: the perfectly flexible heavy cable between two points;
//!   [`taut_cable`]: the linear beam-cable with bending, clamped at one end.
//! - [`elliptic`]: Carlson's `RF`, `RD`, Legendre's `F`, `E`, `K`, Jacobi `am`,
//!   `sn`, `cn`, `dn`.
//!
//! A cantilever of length 1 m, EI = 1 N m², clamped along +Z, under a small tip
//! force of 1e-4 N along X: the tip deflection is `P L³ / 3EI` to first order.
//!
//! ```
//! use rodcore::exact::elastica::Elastica;
//! use rodcore::exact::RodSolution;
//! let e = Elastica::new(1.0, 1.0, 1e-4, [1.0, 0.0, 0.0, 0.0], [1.0, 0.0, 0.0])?;
//! let tip = e.pose(1.0).r; // m
//! assert!((tip[0] / (1e-4 / 3.0) - 1.0).abs() < 1e-6);
//! assert!((e.clamp_moment() - 1e-4 * tip[2]).abs() < 1e-15); // P times the lever arm
//! # Ok::<(), rodcore::exact::ExactError>(())
//! ```

pub mod catenary;
pub mod circle;
pub mod column;
pub mod elastica;
pub mod elliptic;
pub mod helix;
pub mod root;
pub mod taut_cable;

/// The exact state of a rod at arc length `s`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Arc length (m).
    pub s: f64,
    /// Position (m).
    pub r: [f64; 3],
    /// Unit attitude quaternion (scalar first, body to inertial).
    pub q: [f64; 4],
    /// Curvature-twist in body axes (1/m).
    pub curvature: [f64; 3],
    /// Internal force (N) and moment (N m), inertial axes.
    pub force: [f64; 3],
    /// Internal moment (N m), inertial axes.
    pub moment: [f64; 3],
}

/// An exact solution with a full rod state along `s` in `[0, length]`.
pub trait RodSolution {
    /// Rod length (m).
    fn length(&self) -> f64;
    /// The state at arc length `s` (m).
    fn pose(&self, s: f64) -> Pose;
}

pub(crate) use crate::vec3::{cross, dot, norm};

/// Parameters outside a closed form's domain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ExactError {
    /// `field` has the value `value`, which breaks `rule`.
    Invalid {
        /// The offending parameter.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The rule the value breaks.
        rule: &'static str,
    },
}

impl std::fmt::Display for ExactError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ExactError::Invalid { field, value, rule } => {
                write!(f, "{field} = {value}: {rule}")
            }
        }
    }
}

impl std::error::Error for ExactError {}

/// `Ok(())` when `value` is finite and positive, else the error naming `field`.
pub(crate) fn positive(field: &'static str, value: f64) -> Result<(), ExactError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(ExactError::Invalid {
            field,
            value,
            rule: "must be finite and positive",
        })
    }
}

/// A unit vector along `v`, or the error naming `field`.
pub(crate) fn unit(field: &'static str, v: [f64; 3]) -> Result<[f64; 3], ExactError> {
    let n = norm(v);
    if n.is_finite() && n > 0.0 {
        Ok(v.map(|c| c / n))
    } else {
        Err(ExactError::Invalid {
            field,
            value: n,
            rule: "the vector's length must be finite and nonzero",
        })
    }
}
