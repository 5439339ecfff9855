//! Subcommands of the `spanrod` binary.

/// `outln!` for the subcommands' stdout: a reader that has gone
/// (`spanrod solve X | head -3`) ends the output quietly instead of panicking
/// ([`stdout::line`]).
macro_rules! outln {
    () => {
        $crate::commands::stdout::line(format_args!(""))
    };
    ($($arg:tt)*) => {
        $crate::commands::stdout::line(format_args!($($arg)*))
    };
}

/// `eprintln!` for the subcommands' messages, that never panics: a closed
/// stderr (`spanrod solve X 2>&1 | head -1`) drops them ([`stdout::err_line`]).
macro_rules! errln {
    ($($arg:tt)*) => {
        $crate::commands::stdout::err_line(format_args!($($arg)*))
    };
}

pub mod bcs;
pub mod bench;
pub mod buckle;
pub mod kernels;
pub mod modes;
pub mod schemes;
pub mod solve;
pub mod stdout;
pub mod sweep;
pub mod targets;
pub mod verify;
