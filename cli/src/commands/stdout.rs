//! The subcommands' standard output. A closed pipe (`spanrod solve X | head -3`)
//! is not an error: the lines nobody reads are dropped and the run goes on, so
//! the files it was asked for are still written and its exit status is its own.
//! Any other failure to write stdout (a full disk) is reported once on stderr
//! and turns the exit status into a failure ([`status`]). Messages to stderr
//! ([`err_line`]) are dropped when stderr cannot be written.

use std::io::{ErrorKind, Write};
use std::process::ExitCode;
use std::sync::atomic::{AtomicU8, Ordering};

/// 0: writing; 1: the reader has gone; 2: a write failed otherwise.
static STATE: AtomicU8 = AtomicU8::new(0);

/// Writes one line to stdout, unless an earlier line could not be written.
pub fn line(args: std::fmt::Arguments) {
    if STATE.load(Ordering::Relaxed) != 0 {
        return;
    }
    let mut out = std::io::stdout().lock();
    let result = out
        .write_fmt(args)
        .and_then(|()| out.write_all(b"\n"))
        .and_then(|()| out.flush());
    if let Err(e) = result {
        if e.kind() == ErrorKind::BrokenPipe {
            STATE.store(1, Ordering::Relaxed);
        } else {
            STATE.store(2, Ordering::Relaxed);
            err_line(format_args!("spanrod: cannot write to stdout: {e}"));
        }
    }
}

/// The exit status of a run that returned `code`: a failure if stdout could
/// not be written for any reason other than a closed pipe.
pub fn status(code: ExitCode) -> ExitCode {
    if STATE.load(Ordering::Relaxed) == 2 {
        ExitCode::FAILURE
    } else {
        code
    }
}

/// Writes one line to stderr; a failure to write it is ignored (there is
/// nowhere left to report it).
pub fn err_line(args: std::fmt::Arguments) {
    let mut err = std::io::stderr().lock();
    let _ = err.write_fmt(args).and_then(|()| err.write_all(b"\n"));
}
