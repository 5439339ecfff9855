//! Same input, same bytes out: `spanrod solve` twice on every example
//! scene, and `spanrod sweep` twice on two threads.
//!
//! The JSON file carries `seconds`, the wall time of the solve (a contract key,
//! kept): its one line (`  "seconds": <number>,` in the pretty printer's
//! layout) is replaced by a placeholder before the files are compared, and
//! every other byte must agree. CSV and VTK must agree byte for byte.

use std::path::{Path, PathBuf};
use std::process::Command;

fn dir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("spanrod-det-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn example(name: &str) -> String {
    format!(
        "{}/examples/{name}.toml",
        concat!(env!("CARGO_MANIFEST_DIR"), "/..")
    )
}

fn run(args: &[&str], files: &[&Path]) {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_spanrod"));
    cmd.args(args);
    let out = cmd.output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in files {
        assert!(f.exists(), "{} not written", f.display());
    }
}

/// The JSON text with its `seconds` line replaced; exactly one such line.
fn without_seconds(text: &str) -> String {
    let mut seen = 0;
    let out: Vec<String> = text
        .split_inclusive('\n')
        .map(|line| {
            if line.starts_with("  \"seconds\": ") {
                seen += 1;
                "  \"seconds\": <wall time>,\n".to_string()
            } else {
                line.to_string()
            }
        })
        .collect();
    assert_eq!(seen, 1, "one top-level seconds line expected");
    out.concat()
}

#[test]
fn solve_writes_the_same_bytes_twice() {
    for name in [
        "cantilever",
        "catenary",
        "circle",
        "helix",
        "landing_string",
    ] {
        let d = dir(name);
        let mut outputs = vec![];
        for run_no in 0..2 {
            let json = d.join(format!("{run_no}.json"));
            let csv = d.join(format!("{run_no}.csv"));
            let vtk = d.join(format!("{run_no}.vtk"));
            let scene = example(name);
            let args = [
                "solve",
                scene.as_str(),
                "--json",
                json.to_str().unwrap(),
                "--csv",
                csv.to_str().unwrap(),
                "--vtk",
                vtk.to_str().unwrap(),
            ];
            run(&args, &[&json, &csv, &vtk]);
            let read = |p: &Path| std::fs::read(p).unwrap();
            let json_text = String::from_utf8(read(&json)).unwrap();
            outputs.push((without_seconds(&json_text), read(&csv), read(&vtk)));
        }
        assert!(outputs[0].0 == outputs[1].0, "{name}: JSON differs");
        assert!(outputs[0].1 == outputs[1].1, "{name}: CSV differs");
        assert!(outputs[0].2 == outputs[1].2, "{name}: VTK differs");
        assert!(!outputs[0].1.is_empty() && !outputs[0].2.is_empty());
        let _ = std::fs::remove_dir_all(&d);
    }
}

#[test]
fn sweep_csv_is_the_same_bytes_twice_on_two_threads() {
    let d = dir("sweep");
    let scene = example("landing_string");
    let mut texts = vec![];
    for run_no in 0..2 {
        let csv = d.join(format!("{run_no}.csv"));
        let args = [
            "sweep",
            scene.as_str(),
            "--vary",
            "effects.1.direction=-180:180:60",
            "--threads",
            "2",
            "--csv",
            csv.to_str().unwrap(),
        ];
        run(&args, &[&csv]);
        texts.push(std::fs::read(&csv).unwrap());
    }
    assert!(texts[0] == texts[1], "sweep CSV differs between two runs");
    assert_eq!(
        String::from_utf8_lossy(&texts[0]).lines().count(),
        8,
        "header and 7 points"
    );
    let _ = std::fs::remove_dir_all(&d);
}
