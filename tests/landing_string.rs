//! The landing string of `examples/landing_string.toml` (paper Section 5): its
//! equilibrium and the trends of the paper's sweeps, on coarse grids (the full
//! grids are run by `spanrod sweep` and reported in docs/landing-string.md).

use spanrod::scene::Scene;
use spanrod::scene::sweep::{self, Vary};
use std::process::Command;

fn scene() -> Scene {
    let path = format!(
        "{}/examples/landing_string.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    Scene::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// `mises_p0` (Pa) over a grid.
fn sweep_mises(vary: &[Vary]) -> Vec<sweep::Point> {
    let base = scene();
    let scenes = sweep::scenes(&base.source, vary).unwrap();
    let points = sweep::run(&scenes, vary, 2, &|| {});
    assert!(points.iter().all(|p| p.converged), "a point failed");
    points
}

fn column(name: &str) -> usize {
    sweep::output_names(&scene())
        .iter()
        .position(|n| *n == name)
        .unwrap()
}

#[test]
fn the_string_hangs_with_the_paper_boundary_conditions() {
    let scene = scene();
    let solution = spanrod::solve(scene.model().unwrap()).unwrap();
    let nodes = solution.nodes();
    let bottom = nodes.last().unwrap();
    // Wellhead at X = Y = 0, tangent vertical at both ends, Z_L free.
    assert!(bottom.r[0].abs() < 1e-9 && bottom.r[1].abs() < 1e-9);
    let down = |q: [f64; 4]| rodcore::quat::director(q, 2)[2];
    assert!((down(nodes[0].q) + 1.0).abs() < 1e-12 && (down(bottom.q) + 1.0).abs() < 1e-12);
    assert!(
        bottom.r[2] > -1500.0 && bottom.r[2] < -1499.0,
        "{:?}",
        bottom.r
    );
    // The current (along +X) deflects the string downstream, far more than the
    // transverse direction.
    let x_max = nodes.iter().map(|n| n.r[0]).fold(f64::MIN, f64::max);
    let y_max = nodes.iter().map(|n| n.r[1].abs()).fold(0.0, f64::max);
    assert!(x_max > 1.0 && y_max < 1e-3 * x_max, "x {x_max}, y {y_max}");
    // The top carries the buoyed weight and the 200 kN wellhead pull (the
    // Morison load on a nearly vertical string adds almost nothing vertically).
    let fluids = scene.fluids.unwrap();
    let w = scene.sections[0].pipe().unwrap().buoyed_weight(&fluids);
    let ends = solution.end_values();
    let expect = w * scene.rod.length() + 2e5;
    assert!(
        (ends.force[0][2] - expect).abs() < 1e-3 * expect,
        "{} vs {expect}",
        ends.force[0][2]
    );
    // The largest stress is at the top (paper Fig. 14-15).
    let st = scene.stresses(&nodes).unwrap();
    let top = st[0].mises;
    assert!(st.iter().all(|s| s.mises <= top * (1.0 + 1e-12)));
}

#[test]
fn wave_direction_trend_max_at_0_min_at_180() {
    let points = sweep_mises(&[Vary::parse("effects.1.direction=-180:180:45").unwrap()]);
    let m = column("mises_p0");
    let at = |deg: f64| points.iter().find(|p| p.values[0] == deg).unwrap().outputs[m];
    let max = points.iter().map(|p| p.outputs[m]).fold(f64::MIN, f64::max);
    let min = points.iter().map(|p| p.outputs[m]).fold(f64::MAX, f64::min);
    assert_eq!(at(0.0), max);
    assert!(at(180.0) <= min * (1.0 + 1e-12));
    assert!((at(180.0) - at(-180.0)).abs() < 1e-9 * min);
    assert!(
        (at(45.0) - at(-45.0)).abs() < 1e-6 * min,
        "symmetric about beta = 0"
    );
}

#[test]
fn offset_along_the_current_lowers_the_top_stress() {
    let vary = [
        Vary::parse("ends.p0.position.0=-10:20:10").unwrap(),
        Vary::parse("ends.p0.position.1=-10:10:10").unwrap(),
    ];
    let points = sweep_mises(&vary);
    let m = column("mises_p0");
    let at = |x: f64, y: f64| points.iter().find(|p| p.values == [x, y]).unwrap().outputs[m];
    assert!(at(10.0, 0.0) < at(0.0, 0.0) && at(0.0, 0.0) < at(-10.0, 0.0));
    assert!(at(20.0, 0.0) < at(10.0, 0.0));
    // beta = 0: symmetric about Y = 0.
    for x in [-10.0, 0.0, 10.0, 20.0] {
        assert!(
            (at(x, 10.0) - at(x, -10.0)).abs() < 1e-6 * at(x, 0.0),
            "x = {x}"
        );
        assert!(at(x, 0.0) < at(x, 10.0));
    }
    // Warm starts carried most points.
    assert!(points.iter().filter(|p| p.warm).count() >= points.len() - 2);
}

#[test]
fn sweep_csv_has_the_contract_columns() {
    let dir = std::env::temp_dir().join(format!("spanrod-ls-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let csv = dir.join("beta.csv");
    let plot = dir.join("beta.svg");
    let scene = format!(
        "{}/examples/landing_string.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let out = Command::new(env!("CARGO_BIN_EXE_spanrod"))
        .args([
            "sweep",
            &scene,
            "--vary",
            "effects.1.direction=0:180:90",
            "--csv",
        ])
        .arg(&csv)
        .arg("--plot")
        .arg(&plot)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(head[0], "effects.1.direction");
    for c in ["converged", "mises_p0", "mises_max"] {
        assert!(head.contains(&c), "{c} missing from {head:?}");
    }
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    assert_eq!(rows.len(), 3);
    let conv = head.iter().position(|c| *c == "converged").unwrap();
    assert!(rows.iter().all(|r| r[conv] == "true"));
    let mises = head.iter().position(|c| *c == "mises_p0").unwrap();
    let v: f64 = rows[0][mises].parse().unwrap();
    assert!(v > 5e7 && v < 1e9, "mises_p0 {v} Pa");
    assert!(std::fs::read_to_string(&plot).unwrap().contains("<svg"));
    let _ = std::fs::remove_dir_all(&dir);
}
