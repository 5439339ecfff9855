//! The landing string of `examples/landing_string.toml` (paper Section 5): its
//! equilibrium and the trends of the paper's sweeps, on coarse grids (the full
//! grids are run by `spanrod sweep` and reported in docs/landing-string.md).

mod support;

use spanrod::scene::Scene;
use spanrod::scene::sweep::{self, Vary};

fn scene() -> Scene {
    let path = format!(
        "{}/examples/landing_string.toml",
        concat!(env!("CARGO_MANIFEST_DIR"), "/..")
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
    // The top carries the dry weight of the 20 m air gap (the sea water
    // inside stands at the still water line), the buoyed weight of the rest
    // and the 200 kN wellhead pull (the Morison load on a nearly vertical
    // string adds almost nothing vertically).
    let fluids = scene.fluids.unwrap();
    let rod = &scene.rod;
    let joints = rod.joint_slots();
    let pipes: Vec<_> = [0, joints[0] + 1, joints[1] + 1]
        .iter()
        .map(|&slot| scene.sections[rod.given_element(slot)].pipe().unwrap())
        .collect();
    let dry = fluids.g * pipes[0].density * pipes[0].wall_area();
    let weight = 20.0 * dry
        + 20.0 * pipes[0].buoyed_weight(&fluids)
        + 1455.0 * pipes[1].buoyed_weight(&fluids)
        + 25.0 * pipes[2].buoyed_weight(&fluids);
    let ends = solution.end_values();
    let expect = weight + 2e5;
    assert!(
        (ends.force[0][2] - expect).abs() < 1e-4 * expect,
        "{} vs {expect}",
        ends.force[0][2]
    );
    // The largest stress is at the top (paper Fig. 14-15).
    let st = scene.stresses(&nodes).unwrap();
    let top = st[0].mises;
    assert!(st.iter().all(|s| s.mises <= top * (1.0 + 1e-12)));
}

/// The example is a string of three sections: landing joints, landing string
/// pipe and the subsea test tree; each change of section is a joint that keeps
/// the internal force and moment and lets the stress jump.
#[test]
fn the_string_has_three_sections_joined_by_continuous_moments() {
    let scene = scene();
    let rod = &scene.rod;
    let joints = rod.joint_slots();
    assert_eq!(joints.len(), 2, "landing joints / pipe / test tree");
    let node_s = rod.node_s();
    let at: Vec<f64> = joints.iter().map(|&j| node_s[j]).collect();
    assert!(
        (at[0] - 40.0).abs() < 1e-9 && (at[1] - 1495.0).abs() < 1e-9,
        "{at:?}"
    );
    // Three different pipes, heaviest at the bottom.
    let fluids = scene.fluids.unwrap();
    let pipes: Vec<_> = [0, joints[0] + 1, joints[1] + 1]
        .iter()
        .map(|&slot| scene.sections[rod.given_element(slot)].pipe().unwrap())
        .collect();
    let w: Vec<f64> = pipes.iter().map(|p| p.buoyed_weight(&fluids)).collect();
    assert!(w[1] < w[0] && w[0] < w[2], "buoyed weights {w:?} N/m");
    let solution = spanrod::solve(scene.model().unwrap()).unwrap();
    let nodes = solution.nodes();
    let st = scene.stresses(&nodes).unwrap();
    for &j in &joints {
        let (a, b) = (&nodes[j], &nodes[j + 1]);
        assert_eq!(a.s, b.s);
        let scale = rodcore_norm(a.force).max(1.0);
        for k in 0..3 {
            assert!((a.r[k] - b.r[k]).abs() < 1e-9, "position at s = {}", a.s);
            assert!(
                (a.force[k] - b.force[k]).abs() < 1e-9 * scale,
                "force at s = {}",
                a.s
            );
            assert!(
                (a.moment[k] - b.moment[k]).abs() < 1e-9 * scale,
                "moment at s = {}",
                a.s
            );
        }
        // The thinner wall below the landing joints carries the same tension
        // on less steel; the test tree's thick wall carries it on more.
        assert!(
            (st[j].mises - st[j + 1].mises).abs() > 1e6,
            "no stress jump at s = {}: {} and {} Pa",
            a.s,
            st[j].mises,
            st[j + 1].mises
        );
    }
    assert!(st[joints[0] + 1].mises > st[joints[0]].mises);
    assert!(st[joints[1] + 1].mises < st[joints[1]].mises);
}

fn rodcore_norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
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
        concat!(env!("CARGO_MANIFEST_DIR"), "/..")
    );
    support::spanrod_ok(&[
        &"sweep",
        &scene,
        &"--vary",
        &"effects.1.direction=0:180:90",
        &"--csv",
        &csv,
        &"--plot",
        &plot,
    ]);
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
