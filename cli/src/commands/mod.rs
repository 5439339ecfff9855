//! Subcommands of the `spanrod` binary.

pub mod bcs;
pub mod bench;
pub mod kernels;
pub mod schemes;
pub mod solve;
pub mod sweep;
pub mod verify;
