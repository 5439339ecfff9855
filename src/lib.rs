//! spanrod: the 3D large-deformation static equilibrium of single-span elastic
//! rods (Kirchhoff rods restrained only at their two ends, under end loads and
//! distributed loads).
//!
//! This crate links the kernels that `rodgen` generates at build time into
//! `rodcore`'s model and solver. Units are SI everywhere (m, N, N m, rad).
//!
//! A cantilever, clamped at the origin along `e_z`, with a dead tip force of
//! 0.01 N along `x`: the tip deflection is close to `P L³ / 3 EI`.
//!
//! ```
//! use spanrod::rodcore::ends::{resolve, Condition, Direction, EndInput, LoadFrame, Preset};
//! use spanrod::rodcore::{model::Model, rod::{Rod, Section}};
//! let rod = Rod::uniform(10.0, 40, Section::isotropic(100.0, 80.0))?; // m, N m²
//! let identity = [1.0, 0.0, 0.0, 0.0];
//! let p0 = EndInput::new([0.0; 3], identity, Some(Preset::Clamped));
//! let tip = Condition::Load { value: 0.01, frame: LoadFrame::Dead }; // N
//! let pl = EndInput::new([0.0; 3], identity, Some(Preset::Free)).with(Direction::X, tip);
//! let ends = resolve(&p0, &pl, true, rod.length())?;
//! let solution = spanrod::solve(Model::new(rod, ends, vec![])?)?;
//! let deflection = solution.nodes().last().unwrap().r[0];
//! assert!((deflection - 0.01 * 1000.0 / 300.0).abs() < 1e-3 * deflection);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The kernels can be called on their own:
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

#![warn(missing_docs)]

// documented with the kernel-declaration rework
#[allow(missing_docs)]
pub mod kernels;

pub use rodcore;
pub use rodcore::newton::{Options, SolveError};
pub use rodcore::solution::{NodeResult, Solution};

/// Solves `model` with the generated kernels from the type's starting strategy
/// along the load path (`rodcore::solution::solve`).
pub fn solve(model: rodcore::model::Model) -> Result<Solution, SolveError> {
    rodcore::solution::solve(model, &kernels::Generated, Options::default())
}
pub mod output;
pub mod scene;
