//! spanrod: the 3D large-deformation static equilibrium of single-span elastic
//! rods (Kirchhoff rods restrained only at their two ends, under end loads and
//! distributed loads).
//!
//! This crate links the kernels that `rodgen` generates at build time into
//! `rodcore`'s model and solver. Units are SI everywhere (m, N, N m, rad).
//!
//! ```
//! use rodcore::kernel::{ElementTerm, KernelSet};
//! use spanrod::kernels::Generated;
//!
//! // A straight rod along z, unstressed: the bare element residual vanishes.
//! let mut x = [0.0; 28];
//! x[3] = 1.0; // q = identity at node a
//! x[14 + 2] = 0.5; // node b at z = 0.5 m
//! x[14 + 3] = 1.0; // q = identity at node b
//! let base = Generated.element(ElementTerm::Base);
//! let (mut res, mut jac) = ([0.0; 14], vec![0.0; base.pattern.len()]);
//! (base.eval)(&x, &[0.5, 100.0, 100.0, 80.0], &mut res, &mut jac);
//! assert!(res.iter().all(|r| r.abs() < 1e-15));
//! ```

pub mod bcs;
pub mod check;
pub mod kernels;

pub use rodcore;
