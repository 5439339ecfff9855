//! Scenes: parsing, the meanings the scene format promises, the examples, the
//! JSON and CSV contracts, and that an absent effect is never evaluated.

mod support;

use rodcore::assembly::System;
use rodcore::ends::{Condition, LoadFrame};
use rodcore::kernel::ElementTerm;
use rodcore::newton::{Newton, Options};
use rodcore::start;
use spanrod::kernels::Generated;
use spanrod::scene::Scene;
use spanrod_cli::verify::cases::Case;

fn example(name: &str) -> Scene {
    let path = format!(
        "{}/examples/{name}.toml",
        concat!(env!("CARGO_MANIFEST_DIR"), "/..")
    );
    let text = std::fs::read_to_string(&path).unwrap();
    Scene::from_toml_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn solve(scene: &Scene) -> spanrod::Solution {
    spanrod::solve(scene.model().unwrap()).unwrap_or_else(|e| panic!("{e}"))
}

const STRAIGHT: &str = r#"
[rod]
length = 10.0
elements = 20
[section]
bending_stiffness = 100.0
torsional_stiffness = 80.0
[ends.p0]
preset = "clamped"
[ends.pl]
preset = "free"
"#;

/// [`STRAIGHT`] with `keys` (TOML lines) added to its `[ends.p0]` table.
fn straight_with_p0(keys: &str) -> String {
    STRAIGHT.replace(
        "preset = \"clamped\"\n[ends.pl]",
        &format!("preset = \"clamped\"\n{keys}\n[ends.pl]"),
    )
}

/// Largest distance (m) of the nodes from the exact solution of a
/// `spanrod verify` case, by arc length.
fn worst_distance(nodes: &[spanrod::NodeResult], case: Case) -> f64 {
    let exact = case.exact();
    nodes
        .iter()
        .map(|n| {
            let e = exact.position(n.s);
            (0..3).map(|k| (n.r[k] - e[k]).powi(2)).sum::<f64>().sqrt()
        })
        .fold(0.0, f64::max)
}

#[test]
fn circle_matches_its_closed_form() {
    // The example is the verify circle: A = 100 N m^2, M = 2.5 N m, L = 40 m.
    let nodes = solve(&example("circle")).nodes();
    let worst = worst_distance(&nodes, Case::Circle { moment: 2.5 });
    assert!(worst < 0.01, "circle error {worst} m at n = 40");
}

#[test]
fn helix_solves_near_the_exact_helix() {
    let nodes = solve(&example("helix")).nodes();
    let helix = Case::Helix {
        radius: 5.0,
        nutation_deg: 60.0,
    };
    let worst = worst_distance(&nodes, helix);
    assert!(worst < 0.07, "helix error {worst} m at n = 40");
}

#[test]
fn cantilever_and_catenary_balance_their_loads() {
    let scene = example("cantilever");
    let ends = solve(&scene).end_values();
    // Weight 0.5 N/m over 10 m and a 2 N tip load: the clamp carries 7 N upward.
    assert!((ends.force[0][2] - 7.0).abs() < 1e-9, "{:?}", ends.force[0]);
    let scene = example("catenary");
    assert!(scene.ends.gauge, "two pinned ends take the gauge path");
    let solution = solve(&scene);
    let ends = solution.end_values();
    assert!((ends.force[0][2] - 500.0).abs() < 1e-6);
    assert!((ends.force[0][0] + ends.force[1][0]).abs() < 1e-6);
    let nodes = solution.nodes();
    let mid = &nodes[nodes.len() / 2];
    assert!((mid.r[0] - 40.0).abs() < 1e-6, "symmetric sag: {:?}", mid.r);
    assert!(mid.r[2] < -20.0);
}

#[test]
fn tangent_and_roll_give_the_documented_attitude() {
    let text = straight_with_p0("tangent = [0, 0, -1]");
    let scene = Scene::from_toml_str(&text).unwrap();
    let q = scene.ends.p0.attitude;
    let half_turn_about_x = [0.0, 1.0, 0.0, 0.0];
    assert!(
        (0..4).all(|k| (q[k] - half_turn_about_x[k]).abs() < 1e-15),
        "{q:?}"
    );
    let text = straight_with_p0("tangent = [1, 0, 0]\nroll = 0.5");
    let scene = Scene::from_toml_str(&text).unwrap();
    let q = scene.ends.p0.attitude;
    let d3 = rodcore::quat::director(q, 2);
    assert!((d3[0] - 1.0).abs() < 1e-15);
    // Roll 0.5 about the tangent after the shortest rotation (about +Y): d1 was -Z.
    let d1 = rodcore::quat::director(q, 0);
    assert!((d1[2] + 0.5f64.cos()).abs() < 1e-14 && (d1[1] - 0.5f64.sin()).abs() < 1e-14);
}

#[test]
fn nearly_unit_attitudes_are_normalised() {
    let text = straight_with_p0("attitude = [1.0000005, 0, 0, 0]");
    let scene = Scene::from_toml_str(&text).unwrap();
    assert_eq!(scene.ends.p0.attitude, [1.0, 0.0, 0.0, 0.0]);
}

#[test]
fn entries_override_presets_with_their_meanings() {
    let text = STRAIGHT.replace(
        "preset = \"free\"",
        "preset = \"free\"\nx = { force = -5 }\nrz = { moment = 2, frame = \"body\" }",
    );
    let scene = Scene::from_toml_str(&text).unwrap();
    let c = scene.ends.pl.conditions;
    assert_eq!(
        c[0],
        Condition::Load {
            value: -5.0,
            frame: LoadFrame::Dead
        }
    );
    assert_eq!(
        c[5],
        Condition::Load {
            value: 2.0,
            frame: LoadFrame::Follower
        }
    );
    assert_eq!(c[1], Condition::FREE);
    // A rotation entry is relative to the reference attitude: a clamped end
    // turned by 0.3 rad about Z carries the straight rod round with it.
    let text = straight_with_p0("tangent = [1, 0, 0]\nrz = { rotation = 0.3 }");
    let solution = solve(&Scene::from_toml_str(&text).unwrap());
    let ends = solution.end_values();
    assert!(
        (ends.rotation[0][2] - 0.3).abs() < 1e-10,
        "{:?}",
        ends.rotation[0]
    );
    let tip = solution.nodes().last().unwrap().r;
    assert!(
        (tip[0] - 10.0 * 0.3f64.cos()).abs() < 1e-9 && (tip[1] - 10.0 * 0.3f64.sin()).abs() < 1e-9
    );
}

#[test]
fn pipes_segments_and_meshes() {
    let text = r#"
[rod]
element_length = 10.0
end_element_length = 1.0
growth = 1.5
[[segments]]
length = 95.0
section = { outer_diameter = 0.2, inner_diameter = 0.16, youngs_modulus = 2e11, poisson_ratio = 0.3, density = 7850 }
[[segments]]
length = 5.0
section = { outer_diameter = 0.2, inner_diameter = 0.16, youngs_modulus = 2e11, poisson_ratio = 0.3, density = 12000 }
[fluids]
[ends.p0]
preset = "clamped"
tangent = [0, 0, -1]
[ends.pl]
preset = "free"
[[effects]]
kind = "weight"
"#;
    let scene = Scene::from_toml_str(text).unwrap();
    let s = scene.rod.node_s();
    assert!(
        s.iter().any(|v| (v - 95.0).abs() < 1e-9),
        "a node at the segment boundary"
    );
    assert!((scene.rod.element_length(0) - 1.0).abs() < 1e-12);
    let pipe = scene.sections[0].pipe().unwrap();
    let ia = std::f64::consts::PI / 64.0 * (0.2f64.powi(4) - 0.16f64.powi(4));
    assert!((scene.rod.section(0).a - 2e11 * ia).abs() < 1e-6 * 2e11 * ia);
    assert!((scene.rod.section(0).c - 2e11 / 2.6 * 2.0 * ia).abs() < 1e-6 * 2e11 * ia);
    let last = scene.rod.elements() - 1;
    assert_eq!(scene.rod.section(last), scene.rod.section(0));
    // Buoyed weight per element, heavier at the bottom.
    let fluids = scene.fluids.unwrap();
    match &scene.effects[0] {
        rodcore::effects::Effect::WeightProfile { per_length } => {
            assert!((per_length[0][2] + pipe.buoyed_weight(&fluids)).abs() < 1e-9);
            assert!(per_length[last][2] < per_length[0][2]);
        }
        other => panic!("expected a weight profile, got {other:?}"),
    }
    // Hanging in still water: the clamp carries the buoyed weight, and the
    // true wall tension at the top (above the water line) equals the effective.
    let solution = solve(&scene);
    let total: f64 = (0..scene.rod.elements())
        .map(|e| {
            scene.rod.element_length(e) * scene.sections[e].pipe().unwrap().buoyed_weight(&fluids)
        })
        .sum();
    let ends = solution.end_values();
    assert!((ends.force[0][2] - total).abs() < 1e-6 * total);
    let nodes = solution.nodes();
    let st = scene.stresses(&nodes).unwrap();
    assert!((st[0].effective_tension - total).abs() < 1e-6 * total);
    // Below the water line the true wall tension differs by p_i A_i - p_o A_o.
    let k = nodes.len() / 2;
    let (po, pi) = fluids.pressures(nodes[k].r[2]);
    let p = scene.node_pipe(k).unwrap();
    let expect = st[k].effective_tension + pi * p.inner_area() - po * p.outer_area();
    assert!((st[k].true_tension - expect).abs() < 1e-6 * expect.abs());
    assert!(st[k].mises_triaxial.is_some());
}

#[test]
fn a_scene_without_waves_never_evaluates_a_wave_kernel() {
    // The hanging pipe under its weight and a current only.
    let text = HANGING
        .replace(
            "[[effects]]\nkind = \"hydro\"",
            "[[effects]]\nkind = \"weight\"\n[[effects]]\nkind = \"hydro\"",
        )
        .replace("HYDRO", "current_surface = 1.0");
    let scene = Scene::from_toml_str(&text).unwrap();
    let model = scene.model().unwrap();
    let terms: Vec<ElementTerm> = model.blocks().iter().map(|b| b.term()).collect();
    assert_eq!(
        terms,
        vec![
            ElementTerm::Base,
            ElementTerm::Weight,
            ElementTerm::HydroCurrent
        ]
    );
    let (x0, _) = start::strategy(&model);
    let mut system = System::new(model, &Generated);
    let mut newton = Newton::new(&mut system, Options::default()).unwrap();
    let (x, _) = newton.solve(&x0).unwrap();
    assert!(x.iter().all(|v| v.is_finite()));
    let evaluations = &newton.system().evaluations();
    for (b, block) in newton.model().blocks().iter().enumerate() {
        assert!(evaluations[b] > 0, "{:?} never evaluated", block.term());
        assert!(
            !matches!(block.term(), ElementTerm::HydroWave | ElementTerm::Hydro),
            "a wave kernel in a scene without waves"
        );
    }
    // The bare rod has no effect blocks at all.
    let bare = Scene::from_toml_str(STRAIGHT).unwrap().model().unwrap();
    assert_eq!(bare.blocks().len(), 1);
}

#[test]
fn solve_writes_the_json_and_csv_contracts() {
    let dir = std::env::temp_dir().join(format!("spanrod-scene-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let json = dir.join("ls.json");
    let csv = dir.join("ls.csv");
    let vtk = dir.join("ls.vtk");
    let plots = dir.join("plots");
    let scene = format!(
        "{}/examples/landing_string.toml",
        concat!(env!("CARGO_MANIFEST_DIR"), "/..")
    );
    support::spanrod_ok(&[
        &"solve", &scene, &"--json", &json, &"--csv", &csv, &"--vtk", &vtk, &"--plots", &plots,
    ]);
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["converged"], serde_json::Value::Bool(true));
    assert!(doc["iterations"].as_u64().unwrap() > 0);
    assert!(doc["residual"].as_f64().unwrap() <= 1e-10);
    assert!(doc["seconds"].as_f64().unwrap() > 0.0);
    let nodes = doc["nodes"].as_array().unwrap();
    for key in [
        "s",
        "r",
        "q",
        "force",
        "moment",
        "force_body",
        "moment_body",
        "curvature",
        "mises",
        "mises_triaxial",
    ] {
        assert!(nodes[0].get(key).is_some(), "node key {key} missing");
    }
    let text = std::fs::read_to_string(&csv).unwrap();
    let head = text.lines().next().unwrap();
    assert!(
        head.starts_with("s,x,y,z,qw,qx,qy,qz,fx,fy,fz,mx,my,mz,"),
        "{head}"
    );
    assert!(head.ends_with("mises,mises_triaxial"), "{head}");
    assert_eq!(text.lines().count(), nodes.len() + 1);
    assert!(std::fs::read_to_string(&vtk).unwrap().contains("POINTS"));
    for f in [
        "shape.svg",
        "lateral.svg",
        "forces.svg",
        "moments.svg",
        "stress.svg",
    ] {
        assert!(plots.join(f).exists(), "{f}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A pipe hanging from P0 at z = 10 m through the still water line into 500 m
/// of water, clamped at the top, free at the bottom; `HYDRO` is replaced by the
/// hydro effect's extra keys.
const HANGING: &str = r#"
[rod]
length = 100.0
elements = 20
[section]
outer_diameter = 0.2
inner_diameter = 0.16
youngs_modulus = 2e11
poisson_ratio = 0.3
density = 7850
[ends.p0]
preset = "clamped"
tangent = [0, 0, -1]
position = [0, 0, 10]
[ends.pl]
preset = "free"
[[effects]]
kind = "hydro"
water_depth = 500
diameter = 0.2
HYDRO
"#;

/// The force rows of every element at the straight start (a vertical pipe, no
/// internal force): exactly `h f` of the hydro blocks, with the element's
/// midpoint depth `d` and length `h`.
fn hydro_force_rows(text: &str) -> Vec<(f64, f64, [f64; 3])> {
    let scene = Scene::from_toml_str(text).unwrap_or_else(|e| panic!("{e}"));
    let model = scene.model().unwrap();
    let x = start::stress_free(&model, rodcore::ends::End::P0);
    let layout = model.layout();
    let mut system = System::new(model, &Generated);
    let mut res = vec![0.0; system.unknowns()];
    system.evaluate_raw(&x, 1.0, &mut res, None);
    (0..layout.elements)
        .map(|e| {
            let (a, b) = (layout.node_offset(e), layout.node_offset(e + 1));
            let d = -0.5 * (x[a + 2] + x[b + 2]);
            let h = x[a + 2] - x[b + 2];
            let r = layout.element_row(e) + 8;
            (d, h, [res[r], res[r + 1], res[r + 2]])
        })
        .collect()
}

#[test]
fn a_tabulated_current_is_interpolated_at_each_element_midpoint() {
    // A kinked profile: 1.2 m/s at the surface, 0.5 at 30 m, 0.1 from 60 m down.
    let table = "current_table = { depth = [0, 30, 60, 500], speed = [1.2, 0.5, 0.1, 0.1] }";
    let speed = |d: f64| {
        let (ds, vs) = ([0.0, 30.0, 60.0, 500.0], [1.2, 0.5, 0.1, 0.1]);
        let j = (1..4).find(|&j| d <= ds[j]).unwrap_or(3);
        vs[j - 1] + (vs[j] - vs[j - 1]) * (d - ds[j - 1]) / (ds[j] - ds[j - 1])
    };
    let drag = 0.5 * 1025.0 * 1.2 * 0.2;
    let rows = hydro_force_rows(&HANGING.replace("HYDRO", table));
    let mut wet = 0;
    for (d, h, f) in rows {
        let v = if d >= 0.0 { speed(d) } else { 0.0 };
        wet += usize::from(d >= 0.0);
        let expected = h * drag * v * v;
        assert!(
            (f[0] - expected).abs() <= 1e-12 * expected.max(1.0) && f[1] == 0.0,
            "depth {d}: force row {f:?}, expected {expected}"
        );
    }
    assert!(wet >= 15, "{wet} wet elements");
    // Given by z (in either order) it is the same table.
    let by_z = "current_table = { z = [-500, -60, -30, 0], speed = [0.1, 0.1, 0.5, 1.2] }";
    assert_eq!(
        hydro_force_rows(&HANGING.replace("HYDRO", by_z)),
        hydro_force_rows(&HANGING.replace("HYDRO", table))
    );
    // A two-point table is the linear profile: the same solution.
    let linear = Scene::from_toml_str(
        &HANGING.replace("HYDRO", "current_surface = 1.0\ncurrent_mudline = 0.2"),
    )
    .unwrap();
    let tabulated = Scene::from_toml_str(&HANGING.replace(
        "HYDRO",
        "current_table = { depth = [0, 500], speed = [1.0, 0.2] }",
    ))
    .unwrap();
    let (a, b) = (solve(&linear), solve(&tabulated));
    let tip = |s: &spanrod::Solution| s.nodes().last().unwrap().r;
    assert!(tip(&a)[0] > 0.1, "the current moves the tip: {:?}", tip(&a));
    for k in 0..3 {
        assert!(
            (tip(&a)[k] - tip(&b)[k]).abs() <= 1e-9,
            "{:?} {:?}",
            tip(&a),
            tip(&b)
        );
    }
}

#[test]
fn a_tabulated_current_has_the_exact_jacobian_inside_its_intervals() {
    let text = HANGING.replace(
        "HYDRO",
        "current_table = { depth = [0, 33, 71, 500], speed = [1.2, 0.5, 0.1, 0.1] }",
    );
    let scene = Scene::from_toml_str(&text).unwrap();
    let model = scene.model().unwrap();
    let mut x = start::stress_free(&model, rodcore::ends::End::P0);
    let layout = model.layout();
    // Tilt the pipe so that every velocity component and depth matters.
    for i in 0..layout.nodes() {
        let o = layout.node_offset(i);
        x[o] += 0.01 * (10.0 - x[o + 2]);
    }
    let mut system = System::new(model, &Generated);
    let n = system.unknowns();
    let mut res = vec![0.0; n];
    let mut vals = vec![0.0; system.nnz()];
    system.evaluate_raw(&x, 1.0, &mut res, Some(&mut vals));
    // d(res)/dz of every node by central differences (no midpoint is within
    // 1e-4 m of a kink of the table: the kinks are off the 5 m node grid).
    for i in 1..layout.nodes() {
        let c = layout.node_offset(i) + 2;
        let eps = 1e-6;
        let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
        let mut xp = x.clone();
        xp[c] += eps;
        system.evaluate_raw(&xp, 1.0, &mut rp, None);
        xp[c] -= 2.0 * eps;
        system.evaluate_raw(&xp, 1.0, &mut rm, None);
        for r in 0..n {
            let fd = (rp[r] - rm[r]) / (2.0 * eps);
            let exact = (system.row_ptr()[r]..system.row_ptr()[r + 1])
                .find(|&k| system.col_idx()[k] == c)
                .map_or(0.0, |k| vals[k]);
            assert!(
                (fd - exact).abs() <= 1e-6 * (1.0 + exact.abs()),
                "row {r}, z of node {i}: finite difference {fd}, Jacobian {exact}"
            );
        }
    }
}

#[test]
fn the_papers_eq37_superposition_drops_the_cross_term() {
    // Current and a wave along it (beta = 0), phase 0 above the pipe: at the
    // pipe the wave velocity is horizontal along +X, uw cosh(k (h - d)) /
    // sinh(k h), and its acceleration horizontal component vanishes.
    let (h_wave, period, depth) = (6.0, 10.0, 500.0);
    let sea = format!(
        "current_surface = 1.0\nwave_height = {h_wave}\nwave_period = {period}\ndirection = 0\nphase = 0\ndispersion = \"deep\""
    );
    let summed = HANGING.replace("HYDRO", &sea);
    let separate = HANGING.replace(
        "HYDRO",
        &format!("{sea}\nsuperposition = \"separate_loads\""),
    );
    let terms = |text: &str| -> Vec<ElementTerm> {
        let model = Scene::from_toml_str(text).unwrap().model().unwrap();
        model.blocks().iter().map(|b| b.term()).collect()
    };
    assert_eq!(terms(&summed), [ElementTerm::Base, ElementTerm::Hydro]);
    assert_eq!(
        terms(&separate),
        [
            ElementTerm::Base,
            ElementTerm::HydroCurrent,
            ElementTerm::HydroWave
        ]
    );
    let omega = std::f64::consts::TAU / period;
    let k = omega * omega / 9.81;
    let uw = std::f64::consts::PI * h_wave / period;
    let drag = 0.5 * 1025.0 * 1.2 * 0.2;
    let (a, b) = (hydro_force_rows(&summed), hydro_force_rows(&separate));
    let mut largest = 0.0f64;
    for ((d, h, fs), (_, _, fp)) in a.into_iter().zip(b) {
        if d < 0.0 {
            assert!(fs == [0.0; 3] && fp == [0.0; 3]);
            continue;
        }
        let u = uw * (k * (depth - d)).cosh() / (k * depth).sinh();
        let (sum, sep) = (h * drag * (1.0 + u).powi(2), h * drag * (1.0 + u * u));
        assert!(
            (fs[0] - sum).abs() <= 1e-10 * sum,
            "summed at {d}: {fs:?} against {sum}"
        );
        assert!(
            (fp[0] - sep).abs() <= 1e-10 * sep,
            "Eq. 37 at {d}: {fp:?} against {sep}"
        );
        largest = largest.max((fs[0] - fp[0]) / (h * drag));
    }
    // The dropped term 2 uc uw is large near the surface.
    assert!(largest > 1.0, "cross term {largest}");
}

#[test]
fn a_sweep_with_failed_points_writes_every_row_and_exits_3() {
    let dir = std::env::temp_dir().join(format!("spanrod-sweep-fail-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Clamped at both ends under weight: with one Newton iteration per load
    // step the load path cannot follow (the first point fails); with 4 and
    // 25 it solves.
    let scene = dir.join("span.toml");
    std::fs::write(
        &scene,
        r#"
[rod]
length = 10.0
elements = 10
[section]
bending_stiffness = 100.0
torsional_stiffness = 80.0
[solver]
max_iterations = 25
[ends.p0]
preset = "clamped"
tangent = [1.0, 0.0, 0.0]
[ends.pl]
preset = "clamped"
tangent = [1.0, 0.0, 0.0]
position = [9.0, 0.0, 0.0]
[[effects]]
kind = "weight"
per_length = [0.0, 0.0, -1.0]
"#,
    )
    .unwrap();
    let (csv, plot) = (dir.join("span.csv"), dir.join("span.svg"));
    let out = support::spanrod(&[
        &"sweep",
        &scene,
        &"--vary",
        &"solver.max_iterations=1,4,25",
        &"--csv",
        &csv,
        &"--plot",
        &plot,
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{stderr}");
    assert!(
        stderr.contains("spanrod sweep: failed at solver.max_iterations = 1: "),
        "{stderr}"
    );
    assert!(
        stderr.contains("1 of 3 points did not converge"),
        "{stderr}"
    );
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert_eq!(rows.len(), 4, "{text}");
    assert!(rows[1].starts_with("1,false,NaN"), "{text}");
    assert!(rows[2].starts_with("4,true,") && rows[3].starts_with("25,true,"));
    assert!(plot.exists());
    // The same scene over solvable points only: exit 0.
    support::spanrod_ok(&[&"sweep", &scene, &"--vary", &"solver.max_iterations=4,25"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `spanrod solve --threads 2` on the paper's helix with 320 elements (above
/// the two-sided threshold of 256): the same shape as one thread to rounding
/// (the two-sided elimination pivots in other windows), and an out-of-range
/// thread count is refused before anything is solved or written.
#[test]
fn solve_with_two_threads_matches_one_thread() {
    let dir = std::env::temp_dir().join(format!("spanrod-threads-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(format!(
        "{}/examples/helix.toml",
        concat!(env!("CARGO_MANIFEST_DIR"), "/..")
    ))
    .unwrap()
    .replace("elements = 40", "elements = 320");
    assert!(text.contains("elements = 320"));
    let scene = dir.join("helix320.toml");
    std::fs::write(&scene, text).unwrap();
    let positions = |threads: &str| -> Vec<f64> {
        let json = dir.join(format!("t{threads}.json"));
        let out =
            support::spanrod_ok(&[&"solve", &scene, &"--threads", &threads, &"--json", &json]);
        let doc: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        // The report says which elimination ran.
        let two_sided = out.contains("eliminated from both ends at once, on 2 thread(s)");
        match threads {
            "2" => {
                assert!(two_sided, "{out}");
                assert_eq!(doc["elimination_threads"], serde_json::json!(2));
            }
            _ => {
                assert!(!two_sided, "{out}");
                assert!(doc["elimination_threads"].is_null());
            }
        }
        doc["nodes"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|n| {
                n["r"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|v| v.as_f64().unwrap())
            })
            .collect()
    };
    let (one, two) = (positions("1"), positions("2"));
    assert_eq!(one.len(), 321 * 3);
    let worst = one
        .iter()
        .zip(&two)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    // L = 40 m; the solves converge to a scaled residual of 1e-10 or less.
    assert!(worst < 1e-8, "two threads differ from one by {worst} m");
    for bad in ["0", "3"] {
        let json = dir.join(format!("bad{bad}.json"));
        let out = support::spanrod(&[&"solve", &scene, &"--threads", &bad, &"--json", &json]);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("--threads") && err.contains(bad), "{err}");
        assert!(!json.exists(), "--threads {bad} wrote {}", json.display());
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `[solver]` reaches the solve: a tighter tolerance is met and reported (the
/// summary line and the JSON key), and a budget of one Newton iteration per
/// load step makes the same scene fail with its residual history and write
/// nothing.
#[test]
fn solver_table_sets_the_tolerance_and_the_budget() {
    let dir = std::env::temp_dir().join(format!("spanrod-solver-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(format!(
        "{}/examples/cantilever.toml",
        concat!(env!("CARGO_MANIFEST_DIR"), "/..")
    ))
    .unwrap();
    let tight = dir.join("tight.toml");
    std::fs::write(&tight, format!("{base}\n[solver]\ntolerance = 1e-13\n")).unwrap();
    let json = dir.join("tight.json");
    let out = support::spanrod_ok(&[&"solve", &tight, &"--json", &json]);
    assert!(out.contains("(tolerance 1e-13)"), "{out}");
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(doc["tolerance"], serde_json::json!(1e-13));
    let residual = doc["residual"].as_f64().unwrap();
    assert!(residual <= 1e-13, "{residual}");

    let starved = dir.join("starved.toml");
    std::fs::write(&starved, format!("{base}\n[solver]\nmax_iterations = 1\n")).unwrap();
    let json = dir.join("starved.json");
    let out = support::spanrod(&[&"solve", &starved, &"--json", &json]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("residual history"), "{err}");
    assert!(!json.exists(), "a failed solve wrote {}", json.display());
    std::fs::remove_dir_all(&dir).ok();
}

/// Integer keys in a sweep: `rod.elements` (present in the scene) is a mesh
/// study, `solver.max_iterations` (a key the scene omits in a `[solver]`
/// table it has) takes integral values, and a fractional value for it is
/// refused before anything is solved or written.
#[test]
fn a_sweep_varies_integer_keys() {
    let dir = std::env::temp_dir().join(format!("spanrod-sweep-int-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(format!(
        "{}/examples/cantilever.toml",
        concat!(env!("CARGO_MANIFEST_DIR"), "/..")
    ))
    .unwrap();
    let scene = dir.join("cantilever.toml");
    std::fs::write(&scene, format!("{base}\n[solver]\ntolerance = 1e-10\n")).unwrap();

    let mesh = dir.join("mesh.csv");
    support::spanrod_ok(&[
        &"sweep",
        &scene,
        &"--vary",
        &"rod.elements=10:20:10",
        &"--csv",
        &mesh,
    ]);
    let text = std::fs::read_to_string(&mesh).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert!(rows[0].starts_with("rod.elements,converged,"), "{text}");
    assert!(
        rows[1].starts_with("10,true,") && rows[2].starts_with("20,true,"),
        "{text}"
    );
    // The two meshes give different (discretisation-dependent) tip heights.
    let z_pl = |row: &str| -> f64 {
        let i = rows[0].split(',').position(|c| c == "z_pl").unwrap();
        row.split(',').nth(i).unwrap().parse().unwrap()
    };
    assert!(z_pl(rows[1]) != z_pl(rows[2]), "{text}");

    let budget = dir.join("budget.csv");
    let out = support::spanrod(&[
        &"sweep",
        &scene,
        &"--vary",
        &"solver.max_iterations=1:25:24",
        &"--csv",
        &budget,
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(3), "{stderr}");
    assert!(
        stderr.contains("failed at solver.max_iterations = 1: "),
        "{stderr}"
    );
    let text = std::fs::read_to_string(&budget).unwrap();
    let rows: Vec<&str> = text.lines().collect();
    assert!(rows[1].starts_with("1,false,NaN"), "{text}");
    assert!(rows[2].starts_with("25,true,"), "{text}");

    let refused = dir.join("refused.csv");
    let out = support::spanrod(&[
        &"sweep",
        &scene,
        &"--vary",
        &"solver.max_iterations=1.5:2.5:1",
        &"--csv",
        &refused,
    ]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("solver.max_iterations: expected an integer"),
        "{stderr}"
    );
    assert!(!refused.exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// The sweep's end angles and minimum effective tension (issue #26, item
/// 16): a cantilever bent by a tip moment M turns its tip by M L / EI and
/// carries no axial force; pulled along its axis by F it carries F.
#[test]
fn a_sweep_reports_end_angles_and_the_least_tension() {
    let dir = std::env::temp_dir().join(format!("spanrod-angles-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("bent.toml");
    std::fs::write(
        &scene,
        r#"
[rod]
length = 2.0
elements = 40
[section]
bending_stiffness = 10.0
torsional_stiffness = 8.0
[ends.p0]
preset = "clamped"
[ends.pl]
preset = "free"
z = { force = 0.0 }
ry = { moment = 0.0 }
"#,
    )
    .unwrap();
    let csv = dir.join("moment.csv");
    support::spanrod_ok(&[
        &"sweep",
        &scene,
        &"--vary",
        &"ends.pl.ry.moment=1,2",
        &"--csv",
        &csv,
    ]);
    let (angle0, angle) = (csv_column(&csv, "angle_p0"), csv_column(&csv, "angle_pl"));
    let tension = csv_column(&csv, "effective_tension_min");
    for (k, m) in [1.0, 2.0].into_iter().enumerate() {
        let exact = m * 2.0 / 10.0;
        // The attitude's midpoint rule is second order: the tip angle's
        // relative error is about (κ h)² / 48 on this mesh; twice that is
        // allowed.
        let kh = m / 10.0 * 0.05;
        assert!(angle0[k].abs() < 1e-12, "{angle0:?}");
        assert!(
            (angle[k] - exact).abs() < exact * kh * kh / 24.0,
            "angle_pl {} against {exact}",
            angle[k]
        );
        assert!(tension[k].abs() < 1e-9, "{tension:?}");
    }
    let csv = dir.join("force.csv");
    support::spanrod_ok(&[
        &"sweep",
        &scene,
        &"--vary",
        &"ends.pl.z.force=3,5",
        &"--csv",
        &csv,
    ]);
    let tension = csv_column(&csv, "effective_tension_min");
    assert!(
        (tension[0] - 3.0).abs() < 1e-9 && (tension[1] - 5.0).abs() < 1e-9,
        "{tension:?}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// `--output NAME@S`: a node quantity at an arc length becomes a column (and
/// the plotted output). A tip moment M bends a cantilever with the same
/// moment everywhere; the position at s = L is the tip's; s off the rod is
/// refused before anything is solved.
#[test]
fn a_sweep_outputs_a_node_quantity_at_an_arc_length() {
    let dir = std::env::temp_dir().join(format!("spanrod-probe-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("bent.toml");
    std::fs::write(
        &scene,
        r#"
[rod]
length = 2.0
elements = 40
[section]
bending_stiffness = 10.0
torsional_stiffness = 8.0
[ends.p0]
preset = "clamped"
[ends.pl]
preset = "free"
ry = { moment = 0.0 }
"#,
    )
    .unwrap();
    let vary = "ends.pl.ry.moment=1,2";
    let csv = dir.join("moment.csv");
    support::spanrod_ok(&[
        &"sweep",
        &scene,
        &"--vary",
        &vary,
        &"--output",
        &"moment@0.73",
        &"--csv",
        &csv,
    ]);
    let m = csv_column(&csv, "moment@0.73");
    assert!(
        (m[0] - 1.0).abs() < 1e-9 && (m[1] - 2.0).abs() < 1e-9,
        "{m:?}"
    );
    let csv = dir.join("tip.csv");
    support::spanrod_ok(&[
        &"sweep",
        &scene,
        &"--vary",
        &vary,
        &"--output",
        &"x@2",
        &"--csv",
        &csv,
    ]);
    assert_eq!(csv_column(&csv, "x@2"), csv_column(&csv, "x_pl"));
    let out = support::spanrod(&[&"sweep", &scene, &"--vary", &vary, &"--output", &"moment@5"]);
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("--output moment@5: s = 5 m must lie on the rod, from 0 to 2 m"),
        "{err}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The numbers of column `name` of a sweep CSV.
fn csv_column(csv: &std::path::Path, name: &str) -> Vec<f64> {
    let text = std::fs::read_to_string(csv).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let i = header
        .iter()
        .position(|h| *h == name)
        .unwrap_or_else(|| panic!("no {name}: {header:?}"));
    lines
        .map(|l| l.split(',').nth(i).unwrap().parse().unwrap())
        .collect()
}
