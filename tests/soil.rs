//! A frictionless seabed of linear soil (`[seabed] stiffness = k`,
//! `docs/contact.md`, "Soil"): a rod laid on it sinks by `w / k` wherever it
//! lies flat, the soil's answer tends to the rigid plane's as `k` grows, and
//! bad stiffnesses are refused naming the key, the value and the rule.

use rodcore::contact::{Seabed, Summary};
use spanrod::kernels::Generated;
use spanrod::scene::Scene;

/// A rod of length `length` clamped horizontally at the origin on the
/// seabed `z = 0`, under weight `w` (N/m), its far end `pl` (a table body).
fn beam(length: f64, elements: usize, w: f64, pl: &str, seabed: &str) -> String {
    format!(
        r#"
        [rod]
        length = {length}
        elements = {elements}
        [section]
        bending_stiffness = 1.0e3
        torsional_stiffness = 1.0e3
        [ends.p0]
        preset = "clamped"
        position = [0.0, 0.0, 0.0]
        tangent = [1.0, 0.0, 0.0]
        [ends.pl]
        {pl}
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -{w}]
        [seabed]
        z = 0.0
        {seabed}
        "#
    )
}

/// A 20 m rod (EI = 1e3 N m², w = 100 N/m) clamped at the soil's surface
/// and free at PL sinks into soil of k = 1e5 N/m² (a beam on an elastic
/// foundation, decay length (4 EI / k)^(1/4) = 0.45 m) and, away from the
/// clamp, lies flat at the depth `w / k` = 1 mm: every node past s = 15 m
/// (33 decay lengths; at s = 10 m the clamp still shows at 2e-10)
/// has gap `-w / k` to 1e-10 relative, and its force per length is `w`.
#[test]
fn a_rod_lying_on_soil_sinks_by_its_weight_over_the_stiffness() {
    let (length, w, k) = (20.0, 100.0, 1.0e5);
    for elements in [100, 137] {
        let text = beam(
            length,
            elements,
            w,
            "preset = \"free\"",
            &format!("stiffness = {k:e}"),
        );
        let model = Scene::from_toml_str(&text).unwrap().model().unwrap();
        let solution = spanrod::solve(model).unwrap();
        let contact = Summary::of(&solution.model, &solution.x, &Generated);
        let seabed = *solution.model.seabed().unwrap();
        let s = solution.model.rod().node_s();
        let layout = solution.model.layout();
        let (mut worst, mut worst_force): (f64, f64) = (0.0, 0.0);
        for (i, &si) in s.iter().enumerate().filter(|(_, si)| **si > 15.0) {
            let o = layout.node_offset(i);
            let g = seabed.gap([solution.x[o], solution.x[o + 1], solution.x[o + 2]]);
            worst = worst.max((g + w / k).abs() / (w / k));
            worst_force = worst_force.max((contact.node_per_length[i] - w).abs() / w);
            assert!(contact.grounded[i], "node {i} at s = {si}");
        }
        eprintln!(
            "{elements} elements: penetration w / k to {worst:.1e} relative, force per \
             length w to {worst_force:.1e}"
        );
        assert!(worst <= 1e-10, "{worst}");
        assert!(worst_force <= 1e-10, "{worst_force}");
    }
}

/// The heavy beam lifted off the floor (`tests/seabed.rs`: L = 3 m,
/// EI = 1e3 N m², w = 100 N/m, PL lifted δ = 1 mm, 600 elements) on soil of
/// growing stiffness: the lift force tends to the rigid floor's. Two effects
/// of opposite sign make the difference: the laid part sinks by `w / k`,
/// which lifts the end by more (the small-deflection lift force grows as
/// `δ^(1/4)`), and the soil spreads the touchdown reaction over the
/// foundation length `(4 EI / k)^(1/4)`, which lowers it. Below k = 1e5 the
/// first dominates (k = 1e4: 33 % above the rigid force, `w / k` = 10 δ);
/// from k = 1e6 (`w / k` = δ / 10) on the difference falls with every
/// tenfold k by 3.7, 4.9, 5.9 and 11.9 (1.1e-2, 2.9e-3, 5.9e-4, 1.0e-4 and
/// 8.5e-6 relative at k = 1e6 to 1e10 N/m²), asserted here as faster than
/// `k^(-1/2)` (a ratio above `sqrt(10)` per decade). The rigid floor's own
/// answer does not depend on any constant (`tests/seabed.rs`).
#[test]
fn the_soil_tends_to_the_rigid_floor_as_it_stiffens() {
    let (length, elements, w) = (3.0, 600, 100.0);
    let pl = "preset = \"free\"\nz = { position = 1.0e-3 }";
    let lift = |seabed: &str| {
        let text = beam(length, elements, w, pl, seabed);
        let model = Scene::from_toml_str(&text).unwrap().model().unwrap();
        spanrod::solve(model).unwrap().end_values().force[1][2]
    };
    let rigid = lift("");
    let mut differences = vec![];
    for k in [1e6, 1e7, 1e8, 1e9, 1e10] {
        let soil = lift(&format!("stiffness = {k:e}"));
        let d = (soil - rigid).abs() / rigid;
        eprintln!("k = {k:e} N/m²: lift {soil} N, rigid {rigid} N, relative {d:.3e}");
        differences.push(d);
    }
    for pair in differences.windows(2) {
        let ratio = pair[0] / pair[1];
        eprintln!("ratio {ratio:.3}");
        assert!(ratio > 10f64.sqrt(), "{differences:?}");
    }
    assert!(differences[differences.len() - 1] < 1e-5, "{differences:?}");
}

/// Stiffnesses that are not positive and finite are refused, in the scene
/// (the key `seabed.stiffness`, the value and the rule) and in the library.
#[test]
fn bad_stiffnesses_are_refused_naming_the_value_and_the_rule() {
    for (value, says) in [
        ("-1.0e5", "must be positive"),
        ("0.0", "must be positive"),
        ("nan", "not finite"),
        ("inf", "not finite"),
        ("\"soft\"", "expected a number"),
    ] {
        let text = beam(
            3.0,
            10,
            1.0,
            "preset = \"free\"",
            &format!("stiffness = {value}"),
        );
        let e = Scene::from_toml_str(&text).unwrap_err();
        assert_eq!(e.key, "seabed.stiffness", "{value}: {e}");
        assert!(e.message.contains(says), "{value}: {e}");
    }
    let e = Scene::from_toml_str(&beam(3.0, 10, 1.0, "preset = \"free\"", "stiffness = -2.5"))
        .unwrap_err();
    assert!(
        e.message.contains("-2.5") && e.message.contains("N/m²"),
        "{e}"
    );
    let plane = Seabed::horizontal(0.0).unwrap();
    for k in [-1.0, 0.0, f64::NAN, f64::INFINITY] {
        let e = plane.with_stiffness(k).unwrap_err();
        assert_eq!(e.field, "stiffness");
        assert!(e.to_string().contains("positive and finite"), "{e}");
    }
    assert_eq!(plane.stiffness(), None);
    assert_eq!(plane.with_stiffness(2.0).unwrap().stiffness(), Some(2.0));
}

/// The small-deflection Winkler beam pinned at `x = 0` and free at
/// `x = length`, `EI w'''' + k w = -q`: its deflection `w(x)` (m, positive
/// up), from `w = -q / k + sum c_j g_j(x)`, `g_j` the real and imaginary
/// parts of `exp(l x)` for `l = beta (1 + i)` and `beta (-1 + i)`,
/// `beta = (k / 4 EI)^(1/4)`, with `w(0) = w''(0) = 0` and
/// `w''(L) = w'''(L) = 0` solved for the four `c_j`.
fn winkler_pinned_free(ei: f64, k: f64, q: f64, length: f64, x: f64) -> f64 {
    let beta = (k / (4.0 * ei)).powf(0.25);
    // The n-th derivative of g_j at x: Re / Im of l^n exp(l x).
    let derivative = |j: usize, n: u32, x: f64| {
        let (lr, li) = if j < 2 { (beta, beta) } else { (-beta, beta) };
        let (mut pr, mut pi) = (1.0f64, 0.0f64);
        for _ in 0..n {
            (pr, pi) = (pr * lr - pi * li, pr * li + pi * lr);
        }
        let (er, ei_) = (
            (lr * x).exp() * (li * x).cos(),
            (lr * x).exp() * (li * x).sin(),
        );
        let (vr, vi) = (pr * er - pi * ei_, pr * ei_ + pi * er);
        if j.is_multiple_of(2) { vr } else { vi }
    };
    let rows = [(0, 0.0), (2, 0.0), (2, length), (3, length)];
    let mut a = [[0.0f64; 5]; 4];
    for (row, &(n, at)) in a.iter_mut().zip(&rows) {
        for (j, v) in row.iter_mut().take(4).enumerate() {
            *v = derivative(j, n, at);
        }
        row[4] = if n == 0 { q / k } else { 0.0 };
    }
    // Gaussian elimination with partial pivoting.
    for c in 0..4 {
        let p = (c..4)
            .max_by(|&i, &j| a[i][c].abs().total_cmp(&a[j][c].abs()))
            .unwrap();
        a.swap(c, p);
        let pivot = a[c];
        for row in a.iter_mut().skip(c + 1) {
            let f = row[c] / pivot[c];
            for (v, p) in row.iter_mut().zip(pivot).skip(c) {
                *v -= f * p;
            }
        }
    }
    let mut coef = [0.0; 4];
    for c in (0..4).rev() {
        coef[c] = (a[c][4] - (c + 1..4).map(|j| a[c][j] * coef[j]).sum::<f64>()) / a[c][c];
    }
    -q / k + (0..4).map(|j| coef[j] * derivative(j, 0, x)).sum::<f64>()
}

/// A stiff pipe (10 m, EI = 1e8 N m², w = 100 N/m, 40 elements) pinned at
/// the surface of soil of k = 1e6 N/m² at P0, its far end free along the
/// normal, has the soil as its only restraint along it beyond P0. Laid on
/// the soil unloaded, every node at gap zero, it used to be a mechanism (the
/// soil's free branch has no stiffness there), the laid starts failed with a
/// singular Jacobian and the solve returned the pipe standing up from P0
/// (an unstable equilibrium, no contact). The soil's stiffness at gap zero
/// (`contact::soil_force`) holds it: it lies in the soil, as the Winkler
/// beam pinned at one end and free at the other does (the small-deflection
/// closed form: its deflection within 1e-2 of its largest, measured 2.2e-4),
/// the soil carrying the weight P0 does not.
#[test]
fn a_pipe_held_along_the_normal_only_by_the_soil_lies_in_it() {
    let (length, ei, w, k) = (10.0, 1.0e8, 100.0, 1.0e6);
    let text = format!(
        r#"
        [rod]
        length = {length}
        elements = 40
        [section]
        bending_stiffness = {ei:e}
        torsional_stiffness = {ei:e}
        [ends.p0]
        preset = "pinned"
        position = [0.0, 0.0, 0.0]
        tangent = [1.0, 0.0, 0.0]
        rx = {{ rotation = 0.0 }}
        [ends.pl]
        preset = "free"
        position = [{length}, 0.0, 0.0]
        tangent = [1.0, 0.0, 0.0]
        y = {{ position = 0.0 }}
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -{w}]
        [seabed]
        z = 0.0
        stiffness = {k:e}
        "#
    );
    let model = Scene::from_toml_str(&text).unwrap().model().unwrap();
    let solution = spanrod::solve(model).unwrap();
    let contact = Summary::of(&solution.model, &solution.x, &Generated);
    let p0 = solution.end_values().force[0][2];
    assert!(
        (contact.total() + p0 - w * length).abs() < 1e-9 * w * length,
        "soil {} and P0 {p0} against the weight",
        contact.total()
    );
    let nodes = solution.nodes();
    let largest = winkler_pinned_free(ei, k, w, length, length).abs();
    let mut worst: f64 = 0.0;
    for node in &nodes {
        let exact = winkler_pinned_free(ei, k, w, length, node.s);
        worst = worst.max((node.r[2] - exact).abs() / largest);
    }
    println!(
        "soil {} N, P0 {p0} N, tip {} m (closed form {}), worst {worst:.2e}",
        contact.total(),
        nodes.last().unwrap().r[2],
        -largest
    );
    assert!(
        worst < 1e-2,
        "deflection off the Winkler beam's by {worst} of its largest"
    );
}

/// A soil far stiffer than the loads' scale: the mooring line of
/// `examples/mooring_seabed.toml` on `k = 1e8 N/m²` stalled at a scaled
/// residual of 2.6e-10 against the tolerance of 1e-10 (the soil's force
/// changes by `k (h/2) ulp(z)` per unit in the last place of a node's
/// height) and was refused as not converged. Its soil rows are now held to
/// that rounding (`docs/solver.md`, "Convergence"): it converges, and its
/// answer is on the soil's `1 / k` trend toward the rigid plane's, the
/// fairlead's horizontal force off the rigid one's about ten times less
/// than on `k = 1e7`.
#[test]
fn a_very_stiff_soil_converges_to_the_rounding_of_its_force() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/examples/mooring_seabed.toml"
    ))
    .unwrap();
    let fairlead = |extra: &str| {
        let solved = spanrod::scene::Scene::from_toml_str(&format!("{text}{extra}"))
            .unwrap()
            .solve(rodcore::newton::Options::default())
            .unwrap_or_else(|e| panic!("{extra}: {e}"));
        let report = &solved.solution().report;
        (solved.solution().end_values().force[1][0], report.residual)
    };
    let (rigid, _) = fairlead("");
    let (soft, r7) = fairlead("stiffness = 1e7\n");
    let (stiff, r8) = fairlead("stiffness = 1e8\n");
    let ratio = (soft - rigid) / (stiff - rigid);
    eprintln!(
        "HF rigid {rigid}, k 1e7 {soft} (residual {r7:e}), 1e8 {stiff} (residual {r8:e}): ratio {ratio}"
    );
    assert!(r7 <= 1e-10, "{r7}");
    assert!(r8 < 1e-8, "{r8}");
    assert!((5.0..20.0).contains(&ratio), "{ratio}");
}
