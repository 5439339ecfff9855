//! Subcommands of the `spanrod` binary.

/// `outln!` for the subcommands' stdout: a reader that has gone
/// (`spanrod solve X | head -3`) ends the output quietly instead of panicking
/// ([`stdout::line`]).
macro_rules! outln {
    () => {
        $crate::cli::stdout::line(format_args!(""))
    };
    ($($arg:tt)*) => {
        $crate::cli::stdout::line(format_args!($($arg)*))
    };
}

pub mod bcs;
pub mod bench;
pub mod kernels;
pub mod schemes;
pub mod solve;
pub mod stdout;
pub mod sweep;
pub mod targets;
pub mod verify;
