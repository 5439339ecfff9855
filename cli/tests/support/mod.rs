//! Helpers shared by the command's integration tests: running the `spanrod`
//! binary. Each test crate uses some of them, hence the `dead_code` allowance.
#![allow(dead_code)]

use std::ffi::OsStr;
use std::process::{Command, Output};

/// Runs the `spanrod` binary with `args`.
pub fn spanrod(args: &[&dyn AsRef<OsStr>]) -> Output {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_spanrod"));
    for a in args {
        cmd.arg(a.as_ref());
    }
    cmd.output().expect("the spanrod binary runs")
}

/// Runs the `spanrod` binary with `args`, asserts that it exits 0 (showing its
/// stderr if not), and returns its stdout.
pub fn spanrod_ok(args: &[&dyn AsRef<OsStr>]) -> String {
    let out = spanrod(args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}
