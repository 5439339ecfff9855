//! Subcommands of the `spanrod` binary.

pub mod bcs;
pub mod bench;
pub mod kernels;
pub mod solve;
pub mod sweep;
