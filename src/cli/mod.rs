//! Subcommands of the `spanrod` binary.

pub mod kernels;
