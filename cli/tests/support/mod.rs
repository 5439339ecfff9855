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

/// A drill string in a well built to 60° (1400 m, 70 elements, 250 N/m),
/// pulled out of the hole with axial friction 0.25: the wellbore scene of the
/// solve and friction-output tests.
pub const DRILL_STRING: &str = r#"
[rod]
length = 1400.0
elements = 70
[section]
bending_stiffness = 1.23e6
torsional_stiffness = 0.95e6
[ends.p0]
preset = "clamped"
position = [0.0, 0.0, 0.0]
tangent = [0.0, 0.0, -1.0]
[ends.pl]
preset = "free"
[[effects]]
kind = "weight"
per_length = [0.0, 0.0, -250.0]
[wellbore]
stations = [[0.0, 0.0, 90.0], [300.0, 0.0, 90.0], [900.0, 60.0, 90.0], [1400.0, 60.0, 90.0]]
hole_diameter = 0.216
pipe_diameter = 0.127
axial_friction = 0.25
motion = "tripping_out"
"#;
