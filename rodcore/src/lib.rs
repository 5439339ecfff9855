//! `rodcore`: the rod model, the kernel interface, the num-dual reference kernels
//! and (later) the sparse Newton solver of spanrod.
//!
//! The equations are fixed in `docs/discretisation.md`; the mechanics in
//! `docs/theory.md`. Units are SI (m, N, N m, rad).

// Numeric code here indexes several arrays in lockstep; iterator chains would
// hide the formulas.
#![allow(clippy::needless_range_loop)]
#![warn(missing_docs)]

pub mod assembly;
pub mod effects;
pub mod ends;
pub mod error;
#[cfg(any(test, feature = "verification"))]
pub mod exact;
mod isa;
// documented with the kernel-declaration rework
#[allow(missing_docs)]
pub mod kernel;
pub mod layout;
pub mod model;
pub mod newton;
pub mod quat;
#[cfg(any(test, feature = "verification"))]
pub mod reference;
pub mod rod;
// documented with the kernel-declaration rework
#[allow(missing_docs)]
pub mod scheme;
pub mod solution;
pub mod start;
pub mod values;
pub mod vec3;
