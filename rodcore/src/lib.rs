//! `rodcore`: spanrod's layers under the library: the rod and its end
//! conditions and effects (`rod`, `ends`, `effects`), the model built from
//! them (`model`), the kernel interface (`kernel`), the assembled system
//! (`assembly`), the Newton solver along the load path (`newton`, `solution`)
//! and, behind the `verification` feature, the closed forms (`exact`) and the
//! independent num-dual residuals (`reference`). Its main types are
//! re-exported at the root.
//!
//! The equations are fixed in `docs/discretisation.md`; the mechanics in
//! `docs/theory.md`. Units are SI (m, N, N m, rad).

// Numeric code here indexes several arrays in lockstep; iterator chains would
// hide the formulas.
#![allow(clippy::needless_range_loop)]
#![warn(missing_docs)]

pub mod assembly;
pub mod bathymetry;
pub mod buckling;
pub mod contact;
pub mod effects;
mod eigen;
pub mod ends;
pub mod equilibrium;
pub mod error;
#[cfg(any(test, feature = "verification"))]
pub mod exact;
mod isa;
pub mod kernel;
pub mod layout;
pub mod model;
pub mod modes;
pub mod newton;
pub mod quat;
// Always built: besides verifying the kernels, its Hermite node derivatives
// place the weight in the global balance every solve checks
// (`equilibrium::check`).
pub mod reference;
pub mod rod;
pub mod scheme;
pub mod solution;
pub mod start;
pub mod stiffness;
pub mod values;
pub mod vec3;

// The layer's main types at its root; the modules hold the rest.
pub use assembly::System;
pub use contact::{Bathymetry, Seabed, Wellbore};
pub use effects::{Declared, Effect, Hydro};
pub use ends::{Condition, Direction, End, EndConditions, EndInput, LoadFrame, Preset, resolve};
pub use error::{ModelError, OptionsError, StructureChange};
pub use model::Model;
pub use newton::{Newton, Options, SolveError, SolveReport, Strategy};
pub use rod::{Rod, Section};
pub use scheme::Scheme;
pub use solution::{NodeResult, Solution, solve, solve_from};
