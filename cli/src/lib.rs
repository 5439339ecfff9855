//! The `spanrod` command's library: the developer tools beside the solver
//! (verification against closed forms, benchmarks, kernel checks, the 729
//! end-condition check) and the plots. The solver, scenes and data outputs are
//! the `spanrod` library's; nothing here is needed to solve a rod.

pub mod batch;
pub mod bcs;
pub mod bench;
pub mod check;
pub mod plot;
pub mod verify;
