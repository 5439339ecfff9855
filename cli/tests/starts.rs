//! The whole work of a solve: every start tried is reported with its outcome
//! and iterations (summary, JSON), a failure names the start that got
//! furthest, and an observer sees every iteration of every start; on a pipe,
//! `spanrod solve` shows no progress line.

mod support;

use spanrod::scene::Scene;
use std::cell::RefCell;
use std::path::PathBuf;
use support::{spanrod, spanrod_ok};

fn catenary() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/catenary.toml");
    std::fs::read_to_string(path).expect("examples/catenary.toml")
}

/// The catenary on 5 hermite4 elements: the midpoint predictor's correction
/// is not accepted, and the model's own load path from the arc solves it (a
/// solve of three starts).
fn three_starts() -> String {
    catenary().replace("elements = 50", "elements = 5\nscheme = \"hermite4\"")
}

/// The catenary allowed one Newton iteration a load step, and a tolerance
/// (1e-15) below the rounding of its rows at full load: every start fails,
/// the stress-free ones on their load paths (one iteration a step), the
/// hanging catenary at full load (its first solve, at load fraction 0, has
/// `start_iterations`, and reaches full load within one iteration a step;
/// it stalls near 3e-14 there).
fn every_start_fails() -> String {
    let mut text = catenary();
    text.push_str("\n[solver]\nmax_iterations = 1\ntolerance = 1e-15\n");
    text
}

/// A fresh directory for one test's files.
fn dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spanrod-starts-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn scene_file(dir: &std::path::Path, name: &str, text: &str) -> PathBuf {
    let path = dir.join(name);
    std::fs::write(&path, text).expect("scene written");
    path
}

#[test]
fn the_observer_sees_every_iteration_of_every_start() {
    let scene = Scene::from_toml_str(&three_starts()).expect("scene");
    let seen = RefCell::new(vec![]);
    let observer = |p: &rodcore::newton::Progress| seen.borrow_mut().push(*p);
    let solved = scene
        .solve_observed(rodcore::newton::Options::default(), &observer)
        .expect("solves");
    let seen = seen.into_inner();
    let report = &solved.solution().report;
    for (k, p) in seen.iter().enumerate() {
        assert_eq!(p.iterations(), k + 1, "counts rise by one a call");
        // An arclength corrector may pass full load on its way.
        assert!(p.lambda().is_finite() && p.residual().is_finite());
    }
    let last = seen.last().expect("called");
    assert_eq!(last.iterations(), report.iterations_all_starts());
    assert_eq!(last.lambda(), 1.0);
    // The earlier starts' work is counted: more than the answer's own.
    assert!(
        report.iterations_all_starts() > report.iterations.len(),
        "{} against {}",
        report.iterations_all_starts(),
        report.iterations.len()
    );
    // The observer does not change the answer.
    let plain = scene
        .solve(rodcore::newton::Options::default())
        .expect("solves");
    assert_eq!(plain.solution().x, solved.solution().x);
    assert_eq!(plain.solution().report.starts(), report.starts());
}

#[test]
fn a_piped_solve_shows_no_progress() {
    let dir = dir("pipe");
    let path = scene_file(&dir, "three.toml", &three_starts());
    let out = spanrod(&[&"solve", &path]);
    assert!(out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !stderr.contains("load fraction") && !stderr.contains("iterations"),
        "progress on a pipe: {stderr}"
    );
}

#[test]
fn the_json_and_the_summary_list_every_start() {
    let dir = dir("json");
    let path = scene_file(&dir, "three.toml", &three_starts());
    let json = dir.join("out.json");
    let summary = spanrod_ok(&[&"solve", &path, &"--json", &json]);
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let starts = doc["starts"].as_array().expect("a starts list");
    let names: Vec<&str> = starts
        .iter()
        .map(|a| a["start"].as_str().unwrap())
        .collect();
    assert_eq!(names, ["midpoint_arc", "correction", "arc"]);
    assert_eq!(starts[1]["converged"], false);
    assert!(starts[1]["error"].as_str().unwrap().contains("converge"));
    let answer = &starts[2];
    assert_eq!(answer["converged"], true);
    assert!(answer["error"].is_null());
    // The existing keys keep the successful start's meaning.
    assert_eq!(answer["iterations"], doc["iterations"]);
    assert_eq!(answer["load_steps"], doc["load_steps"]);
    let total: u64 = starts
        .iter()
        .map(|a| a["iterations"].as_u64().unwrap())
        .sum();
    let steps: u64 = starts
        .iter()
        .map(|a| a["load_steps"].as_u64().unwrap())
        .sum();
    assert_eq!(doc["iterations_all_starts"], total);
    assert_eq!(doc["load_steps_all_starts"], steps);
    assert!(total > doc["iterations"].as_u64().unwrap());
    let line =
        format!("starts     3 tried, {total} Newton iterations over {steps} load steps in all:");
    assert!(summary.contains(&line), "{summary}");
    assert!(summary.contains("correction failed"), "{summary}");
}

#[test]
fn a_failure_lists_every_start_and_the_furthest_error() {
    let dir = dir("fails");
    let path = scene_file(&dir, "fails.toml", &every_start_fails());
    let out = spanrod(&[&"solve", &path]);
    assert!(!out.status.success());
    let short = String::from_utf8_lossy(&out.stderr);
    // One line for all starts without --verbose.
    let line = short
        .lines()
        .find(|l| l.starts_with("  starts     7 tried,"))
        .unwrap_or_else(|| panic!("{short}"));
    assert!(line.contains("from_p0 failed") && line.contains("homotopy_pl failed"));
    // Each start's error on its own line with it.
    let out = spanrod(&[&"solve", &path, &"--verbose"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let mut total = 0;
    for name in [
        "arc",
        "from_p0",
        "from_pl",
        "hermite",
        "hanging",
        "homotopy_p0",
        "homotopy_pl",
    ] {
        let line = stderr
            .lines()
            .find(|l| l.trim_start().starts_with(&format!("{name} ")))
            .unwrap_or_else(|| panic!("{name} missing: {stderr}"));
        let count: usize = line
            .split_whitespace()
            .nth(1)
            .and_then(|n| n.parse().ok())
            .unwrap_or_else(|| panic!("no count in {line}"));
        total += count;
    }
    assert!(
        stderr.contains(&format!("7 tried, {total} Newton iterations")),
        "{stderr}"
    );
}
