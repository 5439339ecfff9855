//! Rods of segments with different stiffness: the joint at each change of
//! section keeps the internal moment (not the curvature) continuous.
//!
//! Before the joint existed, a 1 N m torque through two segments with C = 80 and
//! 240 N m² gave a P0 reaction of 1/3 N m; these tests fail on that defect.

mod support;

use rodcore::quat::director;
use rodcore::solution::{NodeResult, Solution};
use spanrod::scene::Scene;

const SCHEMES: [&str; 3] = ["midpoint", "hermite4", "hermite6"];

fn solve(text: &str) -> (Scene, Solution) {
    let scene = Scene::from_toml_str(text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let model = scene.model().unwrap();
    let solution = spanrod::solve(model).unwrap_or_else(|e| panic!("{e}\n{text}"));
    (scene, solution)
}

/// As [`solve`], with Newton run until the scaled residual is at round-off
/// (1e-14) instead of the default 1e-10: for the comparisons that claim the
/// discrete answer to round-off, which the default tolerance does not promise
/// (where its last quadratic step lands below 1e-10 depends on the path).
fn solve_to_round_off(text: &str) -> (Scene, Solution) {
    let scene = Scene::from_toml_str(text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let model = scene.model().unwrap();
    let options = spanrod::Options::default().with_tolerance(1e-14).unwrap();
    let solution = rodcore::solution::solve(model, &spanrod::kernels::Generated, options)
        .unwrap_or_else(|e| panic!("{e}\n{text}"));
    (scene, solution)
}

fn norm(v: [f64; 3]) -> f64 {
    (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt()
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// Indices `i` with `s[i + 1] == s[i]`: the two nodes of each joint.
fn joint_nodes(nodes: &[NodeResult]) -> Vec<usize> {
    (0..nodes.len() - 1)
        .filter(|&i| nodes[i + 1].s == nodes[i].s)
        .collect()
}

/// A straight rod along +Z, clamped at the origin, of segments `(length, A, C)`
/// with `per` elements each, free at PL except for `pl`.
fn segmented(scheme: &str, per: usize, segments: &[(f64, f64, f64)], pl: &str) -> String {
    let mut text = format!(
        "[rod]\nelements = {}\nscheme = \"{scheme}\"\n",
        per * segments.len()
    );
    for (l, a, c) in segments {
        text += &format!(
            "[[segments]]\nlength = {l}\nsection = {{ bending_stiffness = {a}, torsional_stiffness = {c} }}\n"
        );
    }
    text += "[ends.p0]\npreset = \"clamped\"\n[ends.pl]\npreset = \"free\"\n";
    text += pl;
    text
}

#[test]
fn a_torque_through_two_torsional_stiffnesses_is_carried_whole() {
    let (t, (l1, c1), (l2, c2)) = (1.0, (5.0, 80.0), (5.0, 240.0));
    for scheme in SCHEMES {
        let per = 5;
        let text = segmented(
            scheme,
            per,
            &[(l1, 100.0, c1), (l2, 100.0, c2)],
            &format!("rz = {{ moment = {t} }}\n"),
        );
        let (scene, sol) = solve_to_round_off(&text);
        assert_eq!(scene.rod.joint_slots().len(), 1, "{scheme}");
        let ends = sol.end_values();
        // The support at P0 takes the whole torque back (the defect: 1/3 of it).
        let m0 = ends.moment[0];
        assert!(
            (m0[2] + t).abs() <= 1e-12 * t && m0[0].abs() + m0[1].abs() <= 1e-12,
            "{scheme}: P0 reaction {m0:?}"
        );
        let twist = ends.rotation[1][2];
        let exact = t * (l1 / c1 + l2 / c2);
        if scheme == "midpoint" {
            // The box scheme maps a constant twist rate w over an element of length
            // h to the Cayley rotation 4 atan(h w / 4): exact to round-off.
            let h = l1 / per as f64;
            let cayley = per as f64 * 4.0 * ((h * t / c1 / 4.0).atan() + (h * t / c2 / 4.0).atan());
            assert!(
                (twist - cayley).abs() <= 1e-13 * exact,
                "{scheme}: twist {twist}, Cayley {cayley}"
            );
            assert!((twist - exact).abs() <= 1e-5 * exact, "{scheme}: {twist}");
        } else {
            // Order 4 and 6 in h w = 0.006: 1.6e-12 relative measured for hermite4.
            assert!(
                (twist - exact).abs() <= 1e-10 * exact,
                "{scheme}: twist {twist}, exact {exact}"
            );
        }
        // Both nodes of the joint are output at the same s; the moment is
        // continuous there and the twist rate jumps by the stiffness ratio.
        let nodes = sol.nodes();
        let j = joint_nodes(&nodes);
        assert_eq!(j.len(), 1, "{scheme}");
        let (a, b) = (nodes[j[0]], nodes[j[0] + 1]);
        assert_eq!(a.s, l1);
        assert!((a.moment_body[2] - t).abs() <= 1e-12 && (b.moment_body[2] - t).abs() <= 1e-12);
        assert!((a.curvature[2] - t / c1).abs() <= 1e-14, "{scheme}: {a:?}");
        assert!((b.curvature[2] - t / c2).abs() <= 1e-14, "{scheme}: {b:?}");
    }
}

/// Small deflection of a cantilever with bending stiffness `a1` on `[0, l1]`
/// and `a2` on `[l1, l]` under a tip force `f`: tip deflection and rotation,
/// `∫ M / EI (l - s) ds` and `∫ M / EI ds` with `M = f (l - s)`.
fn beam(f: f64, l1: f64, a1: f64, l: f64, a2: f64) -> (f64, f64) {
    let l2 = l - l1;
    let deflection = f * ((l.powi(3) - l2.powi(3)) / (3.0 * a1) + l2.powi(3) / (3.0 * a2));
    let rotation = f * ((l * l1 - l1 * l1 / 2.0) / a1 + l2 * l2 / (2.0 * a2));
    (deflection, rotation)
}

#[test]
fn a_cantilever_of_two_bending_stiffnesses_matches_the_beam_formula() {
    let (l1, a1, l2, a2) = (4.0, 300.0, 6.0, 100.0);
    let f = 1e-4;
    let (deflection, rotation) = beam(f, l1, a1, l1 + l2, a2);
    // A uniform rod of the softer section deflects 1.9 times as much: the test
    // can tell the sections apart.
    assert!(f * 1000.0 / (3.0 * a2) > 1.5 * deflection);
    for (scheme, per, rtol) in [
        ("midpoint", 40, 2e-4),
        ("hermite4", 10, 1e-8),
        ("hermite6", 5, 1e-8),
    ] {
        let text = segmented(
            scheme,
            per,
            &[(l1, a1, 80.0), (l2, a2, 80.0)],
            &format!("x = {{ force = {f} }}\n"),
        );
        let (_, sol) = solve(&text);
        let nodes = sol.nodes();
        let tip = nodes[nodes.len() - 1];
        // Tip rotation about +Y: the tangent's x component is sin(theta).
        let d3 = director(tip.q, 2);
        let theta = d3[0].atan2(d3[2]);
        eprintln!(
            "{scheme}, {per} per segment: tip deflection {:.2e}, rotation {:.2e} relative",
            tip.r[0] / deflection - 1.0,
            theta / rotation - 1.0
        );
        assert!(
            (tip.r[0] - deflection).abs() <= rtol * deflection,
            "{scheme}: tip {} against {deflection} ({:.2e} relative)",
            tip.r[0],
            (tip.r[0] / deflection - 1.0)
        );
        assert!(
            (theta - rotation).abs() <= rtol * rotation,
            "{scheme}: rotation {theta} against {rotation} ({:.2e} relative)",
            theta / rotation - 1.0
        );
        // The moment at the joint is f (l - l1) on both sides.
        let j = joint_nodes(&nodes)[0];
        for n in [nodes[j], nodes[j + 1]] {
            assert!(
                (n.moment[1] - f * l2).abs() <= 1e-9 * f * l2,
                "{scheme}: {n:?}"
            );
        }
        assert!(
            (nodes[j].curvature[1] * a1 - nodes[j + 1].curvature[1] * a2).abs() <= 1e-9 * f * l2
        );
    }
}

/// The planar elastica of the same cantilever under a large tip force `f` along
/// +X, by RK4 shooting on the clamp moment: state `(theta, m, x, z)`,
/// `theta' = m / EI(s)`, `m' = -f cos(theta)`, `x' = sin(theta)`, `z' = cos(theta)`,
/// `theta(0) = 0`, `m(l) = 0`. Returns (clamp moment, tip x, tip z).
fn elastica(f: f64, segments: &[(f64, f64)], steps: usize) -> (f64, f64, f64) {
    let shoot = |m0: f64| {
        let mut y = [0.0, m0, 0.0, 0.0];
        for &(l, a) in segments {
            let h = l / steps as f64;
            let rate = |y: [f64; 4]| [y[1] / a, -f * y[0].cos(), y[0].sin(), y[0].cos()];
            for _ in 0..steps {
                let k1 = rate(y);
                let k2 = rate(std::array::from_fn(|i| y[i] + 0.5 * h * k1[i]));
                let k3 = rate(std::array::from_fn(|i| y[i] + 0.5 * h * k2[i]));
                let k4 = rate(std::array::from_fn(|i| y[i] + h * k3[i]));
                for i in 0..4 {
                    y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                }
            }
        }
        y
    };
    let length: f64 = segments.iter().map(|s| s.0).sum();
    // m(l) < 0 at m0 = 0 and > 0 at m0 = f l (the moment arm is at most l).
    let (mut lo, mut hi) = (0.0, f * length);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if shoot(mid)[1] < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let m0 = 0.5 * (lo + hi);
    let y = shoot(m0);
    (m0, y[2], y[3])
}

#[test]
fn a_large_deflection_cantilever_of_two_stiffnesses_matches_rk4_shooting() {
    let (l1, a1, l2, a2) = (4.0, 300.0, 6.0, 100.0);
    let f = 3.0;
    let (m0, x, z) = elastica(f, &[(l1, a1), (l2, a2)], 4000);
    // Large: the tip moves by a third of the length, and z shortens.
    assert!(x > 3.5 && z < 9.0, "tip ({x}, {z})");
    let tip_error = |scheme: &str, per: usize| {
        let text = segmented(
            scheme,
            per,
            &[(l1, a1, 80.0), (l2, a2, 80.0)],
            &format!("x = {{ force = {f} }}\n"),
        );
        let (_, sol) = solve(&text);
        let nodes = sol.nodes();
        let tip = nodes[nodes.len() - 1].r;
        let reaction = sol.end_values().moment[0][1];
        // The support at P0 applies -m(0).
        assert!(
            (reaction + m0).abs() <= 1e-3 * m0,
            "{scheme}, {per}: P0 moment {reaction}, shooting {m0}"
        );
        let e = (tip[0] - x).hypot(tip[2] - z);
        eprintln!("{scheme}, {per} per segment: tip {e:.3e} m off the shooting");
        e
    };
    let e6 = tip_error("hermite6", 10);
    assert!(e6 <= 1e-7, "hermite6: tip {e6} m off the RK4 shooting");
    let (coarse, fine) = (tip_error("midpoint", 20), tip_error("midpoint", 40));
    let order = (coarse / fine).log2();
    assert!(
        (1.8..2.2).contains(&order),
        "midpoint order {order:.3} ({coarse:.3e} -> {fine:.3e} m)"
    );
}

#[test]
fn intrinsic_curvature_across_a_joint_leaves_the_rod_stress_free() {
    // Unloaded, a rod with w0 takes the shape w = w0 in every section; a joint
    // that balanced K w instead of K (w - w0) would bend it.
    for scheme in ["midpoint", "hermite6"] {
        let text = segmented(
            scheme,
            4,
            &[(3.0, 100.0, 80.0), (3.0, 400.0, 30.0)],
            "[[effects]]\nkind = \"intrinsic_curvature\"\ncurvature = [0.1, 0.0, 0.05]\n",
        );
        let (_, sol) = solve(&text);
        for n in sol.nodes() {
            assert!(norm(n.moment) <= 1e-10, "{scheme}: {n:?}");
            assert!(
                (n.curvature[0] - 0.1).abs() <= 1e-10 && (n.curvature[2] - 0.05).abs() <= 1e-10,
                "{scheme}: {n:?}"
            );
        }
    }
}

/// Three pipes of different size, horizontal along +X, clamped at P0, under
/// their dry weight and a tip force.
const THREE_PIPES: &str = r#"
[rod]
elements = 18
scheme = "SCHEME"
[[segments]]
length = 4.0
section = { outer_diameter = 0.2, inner_diameter = 0.15, youngs_modulus = 2.0e9, poisson_ratio = 0.3, density = 7850 }
[[segments]]
length = 3.0
section = { outer_diameter = 0.12, inner_diameter = 0.1, youngs_modulus = 2.0e9, poisson_ratio = 0.3, density = 7850 }
[[segments]]
length = 5.0
section = { outer_diameter = 0.3, inner_diameter = 0.1, youngs_modulus = 2.0e9, poisson_ratio = 0.3, density = 7850 }
[ends.p0]
preset = "clamped"
tangent = [1.0, 0.0, 0.0]
[ends.pl]
preset = "free"
y = { force = 200.0 }
[[effects]]
kind = "weight"
"#;

#[test]
fn three_segments_under_weight_balance_force_and_moment() {
    let g = 9.81;
    let area = |d: f64, di: f64| std::f64::consts::PI / 4.0 * (d * d - di * di);
    let segments = [
        (4.0, 7850.0 * g * area(0.2, 0.15)),
        (3.0, 7850.0 * g * area(0.12, 0.1)),
        (5.0, 7850.0 * g * area(0.3, 0.1)),
    ];
    for scheme in SCHEMES {
        let (scene, sol) = solve(&THREE_PIPES.replace("SCHEME", scheme));
        assert_eq!(scene.rod.joint_slots().len(), 2);
        let nodes = sol.nodes();
        assert_eq!(joint_nodes(&nodes).len(), 2);
        // Sagged well beyond small deflection.
        let tip = nodes[nodes.len() - 1].r;
        assert!(tip[2] < -1.0 && tip[1] > 0.1, "{scheme}: tip {tip:?}");
        let ends = sol.end_values();
        // Weight per element at its midpoint: the element's segment by its
        // midpoint s (weights computed here from the pipe sizes, not read from
        // the model).
        let (mut force, mut moment) = ([0.0; 3], [0.0; 3]);
        let mut total = 0.0;
        for w in nodes.windows(2) {
            let h = w[1].s - w[0].s;
            if h == 0.0 {
                continue;
            }
            let mid = 0.5 * (w[0].s + w[1].s);
            let mut start = 0.0;
            let mut per_length = 0.0;
            for (l, wl) in segments {
                if mid > start && mid < start + l {
                    per_length = wl;
                }
                start += l;
            }
            let load = [0.0, 0.0, -per_length * h];
            total += per_length * h;
            // The midpoint scheme puts each element's weight at its midpoint
            // rbar; for the Hermite schemes the weight is distributed, so its
            // arm is the mean of r over the element by the corrected
            // trapezoid rule (order 4, from the nodal tangents).
            let (ta, tb) = (director(w[0].q, 2), director(w[1].q, 2));
            let rbar: [f64; 3] = std::array::from_fn(|k| {
                let trapezoid = 0.5 * (w[0].r[k] + w[1].r[k]);
                if scheme == "midpoint" {
                    trapezoid
                } else {
                    trapezoid + h / 12.0 * (ta[k] - tb[k])
                }
            });
            let arm = cross(rbar, load);
            for k in 0..3 {
                force[k] += load[k];
                moment[k] += arm[k];
            }
        }
        let weight: f64 = segments.iter().map(|(l, w)| l * w).sum();
        assert!((total - weight).abs() <= 1e-12 * weight);
        for (j, r) in [(0, nodes[0].r), (1, tip)] {
            let arm = cross(r, ends.force[j]);
            for k in 0..3 {
                force[k] += ends.force[j][k];
                moment[k] += ends.moment[j][k] + arm[k];
            }
        }
        let scale = weight * 12.0;
        assert!(norm(force) <= 1e-10 * weight, "{scheme}: force {force:?}");
        // The midpoint scheme balances the moment exactly at the discrete level
        // (each element's weight acts at its midpoint); the Hermite schemes to
        // their order.
        // Measured: 4e-17 (midpoint), 2.3e-5 (hermite4), 5.4e-7 (hermite6).
        let tol = match scheme {
            "midpoint" => 1e-10,
            "hermite4" => 1e-4,
            _ => 5e-6,
        };
        assert!(
            norm(moment) <= tol * scale,
            "{scheme}: moment imbalance {moment:?} ({:.2e} of W L)",
            norm(moment) / scale
        );
    }
}

#[test]
fn solve_outputs_show_both_nodes_of_a_joint() {
    let dir = std::env::temp_dir().join(format!("spanrod-segments-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let scene = dir.join("torque.toml");
    std::fs::write(
        &scene,
        segmented(
            "midpoint",
            2,
            &[(5.0, 100.0, 80.0), (5.0, 100.0, 240.0)],
            "rz = { moment = 1.0 }\n",
        ),
    )
    .unwrap();
    let (json, csv, vtk) = (dir.join("t.json"), dir.join("t.csv"), dir.join("t.vtk"));
    let stdout = support::spanrod_ok(&[
        &"solve", &scene, &"--json", &json, &"--csv", &csv, &"--vtk", &vtk,
    ]);
    assert!(stdout.contains("4 elements and 1 joint"), "{stdout}");
    // 4 elements and 1 joint: 6 nodes, two of them at s = 5.
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let nodes = doc["nodes"].as_array().unwrap();
    let s: Vec<f64> = nodes.iter().map(|n| n["s"].as_f64().unwrap()).collect();
    assert_eq!(s, [0.0, 2.5, 5.0, 5.0, 7.5, 10.0]);
    let twist: Vec<f64> = nodes
        .iter()
        .map(|n| n["curvature"][2].as_f64().unwrap())
        .collect();
    assert!((twist[2] - 1.0 / 80.0).abs() < 1e-14 && (twist[3] - 1.0 / 240.0).abs() < 1e-14);
    let text = std::fs::read_to_string(&csv).unwrap();
    let rows: Vec<&str> = text.lines().skip(1).collect();
    assert_eq!(rows.len(), 6);
    assert!(
        rows[2].starts_with("5e0,") && rows[3].starts_with("5e0,"),
        "{text}"
    );
    assert!(
        std::fs::read_to_string(&vtk).unwrap().contains("POINTS 6 "),
        "VTK points"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Two 2 m segments along +X, clamped at P0, under a weight effect of
/// 1 N/m; the second gives its own `weight_per_length`.
fn weighted(scheme: &str, own: &str, weight: &str) -> String {
    format!(
        "[rod]\nelements = 8\nscheme = \"{scheme}\"\n\
         [[segments]]\nlength = 2.0\nsection = {{ bending_stiffness = 1e6, torsional_stiffness = 1e6 }}\n\
         [[segments]]\nlength = 2.0\nsection = {{ bending_stiffness = 1e6, torsional_stiffness = 1e6 }}\n{own}\
         [ends.p0]\npreset = \"clamped\"\ntangent = [1.0, 0.0, 0.0]\n[ends.pl]\npreset = \"free\"\n{weight}"
    )
}

#[test]
fn a_segment_weight_replaces_the_effects_on_its_elements() {
    let effect = "[[effects]]\nkind = \"weight\"\nper_length = [0.0, 0.0, -1.0]\n";
    for scheme in SCHEMES {
        let (scene, sol) = solve(&weighted(
            scheme,
            "weight_per_length = [0.0, 0.0, -3.0]\n",
            effect,
        ));
        // One section and one weight per segment: no joint, the weights differ.
        assert!(scene.rod.joint_slots().is_empty());
        let ends = sol.end_values();
        // The support carries 1 N/m over the first 2 m and 3 N/m over the
        // last 2 m: 8 N up, and (small deflection, EI = 1e6 N m²) the moment
        // 1 * 2²/2 + 3 * (4² - 2²)/2 = 20 N m about -Y.
        let f = ends.force[0];
        assert!(
            (f[2] - 8.0).abs() <= 1e-10 && f[0].abs() + f[1].abs() <= 1e-12,
            "{scheme}: {f:?}"
        );
        let m = ends.moment[0];
        assert!((m[1] + 20.0).abs() <= 1e-4, "{scheme}: P0 moment {m:?}");
    }
    let e = Scene::from_toml_str(&weighted(
        "midpoint",
        "weight_per_length = [0.0, 0.0, -3.0]\n",
        "",
    ))
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "segments.1.weight_per_length: only meaningful with a weight effect ([[effects]] kind = \
         \"weight\"), whose load it replaces on this segment"
    );
    let e = Scene::from_toml_str(&weighted(
        "midpoint",
        "weight_per_length = [0.0, 0.0, -3.0]\n",
        &format!("{effect}{effect}"),
    ))
    .unwrap_err();
    assert!(
        e.to_string()
            .starts_with("effects.1: a second weight effect"),
        "{e}"
    );
}
