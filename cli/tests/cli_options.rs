//! `spanrod sweep --vary KEY=A,B,C` (a list of values beside the range form)
//! and `spanrod solve --set KEY=VALUE` (as sweep has it).

mod support;

use std::path::{Path, PathBuf};
use support::{spanrod, spanrod_ok};

fn cantilever() -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("examples/cantilever.toml")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spanrod-opt-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The `ends` and `reactions` lines of a solve summary (no file names, no times).
fn ends_lines(stdout: &str) -> Vec<String> {
    stdout
        .lines()
        .filter(|l| l.contains(" at [") || l.contains("force (N)") || l.contains("moment (N m)"))
        .map(str::to_string)
        .collect()
}

#[test]
fn a_sweep_takes_a_list_of_values() {
    let dir = scratch("list");
    let csv = dir.join("list.csv");
    spanrod_ok(&[
        &"sweep",
        &cantilever(),
        &"--vary",
        &"rod.length=5,7.5,12",
        &"--csv",
        &csv,
    ]);
    let text = std::fs::read_to_string(&csv).unwrap();
    let firsts: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(firsts, ["5", "7.5", "12"], "{text}");
    assert!(text.starts_with("rod.length,converged,"), "{text}");
    // A decreasing list is an axis too; an unordered one is refused.
    spanrod_ok(&[&"sweep", &cantilever(), &"--vary", &"rod.length=12,5"]);
    let out = spanrod(&[&"sweep", &cantilever(), &"--vary", &"rod.length=5,12,7"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains(
            "--vary rod.length=5,12,7: the values must be strictly increasing or strictly decreasing"
        ),
        "{err}"
    );
    let out = spanrod(&[&"sweep", &cantilever(), &"--vary", &"rod.length=5,x"]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("\"x\" is not a finite number"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn solve_set_changes_the_scene_as_an_edited_file_would() {
    let dir = scratch("set");
    let edited = dir.join("edited.toml");
    let text = std::fs::read_to_string(cantilever()).unwrap();
    assert!(text.contains("z = { force = -2 }"));
    std::fs::write(
        &edited,
        text.replace("z = { force = -2 }", "z = { force = -4 }"),
    )
    .unwrap();
    let set = spanrod_ok(&[&"solve", &cantilever(), &"--set", &"ends.pl.z.force=-4"]);
    let file = spanrod_ok(&[&"solve", &edited]);
    let plain = spanrod_ok(&[&"solve", &cantilever()]);
    assert_eq!(ends_lines(&set).len(), 6, "{set}");
    assert_eq!(ends_lines(&set), ends_lines(&file));
    assert_ne!(ends_lines(&set), ends_lines(&plain));
    let out = spanrod(&[&"solve", &cantilever(), &"--set", &"nokey.x=1"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--set nokey.x=1: nokey: no such key in the scene"),
        "{err}"
    );
    let out = spanrod(&[&"solve", &cantilever(), &"--set", &"rod.length"]);
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("--set rod.length: expected KEY=NUMBER"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
