//! A node at the touchdown (`rodcore::contact::resolve_touchdown`,
//! `docs/contact.md`, "A node at the touchdown"): the extensible line of
//! `spanrod verify seabed` against the elastic seabed catenary, frictionless
//! and with axial friction (the formulas MoorPy's `Catenary` implements,
//! written out in `cli/src/verify/seabed.rs`).

use rodcore::contact::{TouchdownOptions, resolve_touchdown};
use spanrod::kernels::Generated;
use spanrod::scene::Scene;
use spanrod_cli::verify::seabed;

/// `(HF, VF, HA, LB)` of the elastic seabed catenary with axial friction
/// `cb` along the whole laid length (`seabed::catenary_with_friction`, the
/// laid length `L - VF / w`).
fn catenary(cb: f64) -> [f64; 4] {
    let (hf, vf, ha) = seabed::catenary_with_friction(cb).unwrap();
    [hf, vf, ha, seabed::LENGTH - vf / seabed::WEIGHT]
}

/// The line of `spanrod verify seabed` (`seabed::scene`) on `n` elements
/// at `EI = ei`, with axial friction `cb` toward the fairlead (none at
/// `cb = 0`), with a node at the touchdown where `resolved`.
fn scene(ei: f64, n: usize, cb: f64, resolved: bool) -> Scene {
    seabed::scene(ei, n, (cb > 0.0).then_some(cb), resolved).unwrap()
}

/// `[HF, VF, HA, LB]` signed relative errors of a solution against
/// `reference`.
fn errors(solution: &rodcore::Solution, reference: [f64; 4]) -> [f64; 4] {
    let ends = solution.end_values();
    let summary = rodcore::contact::Summary::of(&solution.model, &solution.x, &Generated);
    let got = [
        ends.force[1][0],
        ends.force[1][2],
        -ends.force[0][0],
        summary.laid_length,
    ];
    [0, 1, 2, 3].map(|k| (got[k] - reference[k]) / reference[k])
}

/// The frictionless line at `EI = 10 N m²` (bending length
/// `sqrt(EI / HF)` = 8.8 mm) solved by the scene, with a node at the
/// touchdown where `resolved`: the errors `[HF, VF, HA, LB]` and the
/// touchdown's node.
fn scene_errors(n: usize, resolved: bool) -> ([f64; 4], Option<rodcore::contact::Touchdown>) {
    friction_errors(n, 0.0, resolved)
}

/// [`scene_errors`] with axial friction `cb` toward the fairlead (none at
/// `cb = 0`), against the seabed catenary with that friction.
fn friction_errors(
    n: usize,
    cb: f64,
    resolved: bool,
) -> ([f64; 4], Option<rodcore::contact::Touchdown>) {
    let solved = scene(10.0, n, cb, resolved)
        .solve(Default::default())
        .unwrap();
    (
        errors(solved.solution(), catenary(cb)),
        solved.touchdowns.first().cloned(),
    )
}

/// With a node at the touchdown the laid length is the cable's less the
/// bending length (to 1e-4 relative on 140 and 280 elements; the bending
/// length is 2.2e-5 of it; measured 2.1e-5 and -8.9e-6), and the fairlead's
/// `HF` falls at second order (its error divided by at least 3.5 from 140
/// to 280 elements; measured 3.93). Resolved to a node (`resolved` false) the
/// laid length is counted in whole elements, error -2.83e-3 on both
/// meshes, and the laid assertion fails (seen); `HF`'s errors there are
/// -8.55e-5 and 5.68e-5, a ratio of -1.5.
#[test]
fn a_node_at_the_touchdown_makes_the_errors_second_order() {
    let (coarse, t140) = scene_errors(140, true);
    let (fine, t280) = scene_errors(280, true);
    println!("140: {coarse:?} {t140:?}\n280: {fine:?} {t280:?}");
    for e in [coarse, fine] {
        assert!(e[3].abs() < 1e-4, "laid length error {e:?}");
    }
    let ratio = coarse[0] / fine[0];
    assert!(
        ratio >= 3.5,
        "HF errors {} then {}: ratio {ratio}",
        coarse[0],
        fine[0]
    );
    // The outer loop's record: each regrade moved the node less than the
    // last, and the last estimate is within the tolerance of the node.
    let t = t280.expect("a touchdown");
    assert!(t.iterations() >= 1);
    assert!(
        t.moves.windows(2).all(|m| m[1].abs() < m[0].abs()),
        "{:?}",
        t.moves
    );
    assert!((t.s - t.estimate).abs() <= 1e-4 * 2.5, "{t:?}");
}

/// With axial friction `CB = 0.2` toward the fairlead and a node at the
/// touchdown, the fairlead's `HF` and `VF` and the anchor's `HA` fall at
/// second order too: each error divided by at least 3.5 from 140 to 280
/// elements. Each grounded node's friction is a point force there, so an
/// element's axial force is its nodal mean plus half the difference of the
/// friction at its two ends, and the stretch of the laid run must use that
/// (`docs/contact.md`, "Friction on the seabed"); with the nodal mean alone
/// the laid run stretches by `LB CB w h / (2 EA)` too much and the ratios
/// are 3.20 (`HF`), 3.42 (`VF`) and 3.24 (`HA`) (seen).
#[test]
fn with_friction_a_node_at_the_touchdown_makes_the_errors_second_order() {
    let (coarse, _) = friction_errors(140, 0.2, true);
    let (fine, _) = friction_errors(280, 0.2, true);
    println!("140: {coarse:?}\n280: {fine:?}");
    for (k, name) in [(0, "HF"), (1, "VF"), (2, "HA")] {
        let ratio = coarse[k] / fine[k];
        assert!(
            ratio >= 3.5,
            "{name} errors {} then {}: ratio {ratio}",
            coarse[k],
            fine[k]
        );
    }
}

/// The resolved answer does not depend on the contact rows' numerical
/// constants: with complementarity factor 1e6 and smoothing factor 3e-2 in
/// place of the defaults, the node at the touchdown and the state are the
/// same (to 1e-9 of the node's arc length and 1e-9 of the largest unknown),
/// with friction.
#[test]
fn the_resolved_touchdown_does_not_depend_on_the_contact_constants() {
    let model = scene(10.0, 140, 0.2, false).model().unwrap();
    let resolve = |model: spanrod::Model| {
        let solution = spanrod::solve(model).unwrap();
        resolve_touchdown(
            solution,
            &Generated,
            Default::default(),
            TouchdownOptions::default(),
        )
        .unwrap()
    };
    let seabed = model.seabed().copied().unwrap();
    let other = seabed
        .with_complementarity_factor(1e6)
        .unwrap()
        .with_smoothing_factor(3e-2)
        .unwrap();
    let a = resolve(model.clone());
    let b = resolve(model.with_seabed(other).unwrap());
    let (ta, tb) = (&a.touchdowns[0], &b.touchdowns[0]);
    println!("{ta:?}\n{tb:?}");
    assert_eq!(ta.node, tb.node);
    assert!((ta.s - tb.s).abs() <= 1e-9 * ta.s, "{} {}", ta.s, tb.s);
    let scale = a.solution.x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = a
        .solution
        .x
        .iter()
        .zip(&b.solution.x)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    println!("states differ by {:e} of the largest unknown", diff / scale);
    assert!(diff <= 1e-9 * scale, "states differ by {diff} of {scale}");
}

/// The `[seabed]` touchdown keys: each bad value names its key and rule.
#[test]
fn the_touchdown_keys_name_bad_values() {
    let base = |keys: &str| {
        format!(
            "[rod]\nlength = 10.0\nelements = 10\n[section]\nbending_stiffness = 1.0\n\
             torsional_stiffness = 1.0\n[ends.p0]\npreset = \"pinned\"\n\
             position = [0.0, 0.0, 0.0]\ntangent = [1.0, 0.0, 0.0]\n[ends.pl]\n\
             preset = \"pinned\"\nposition = [8.0, 0.0, 2.0]\ntangent = [1.0, 0.0, 0.0]\n\
             [[effects]]\nkind = \"weight\"\nper_length = [0.0, 0.0, -10.0]\n\
             [seabed]\nz = 0.0\n{keys}\n"
        )
    };
    let resolved = Scene::from_toml_str(&base("touchdown = \"resolved\"")).unwrap();
    assert_eq!(resolved.touchdown, Some(TouchdownOptions::default()));
    let given = Scene::from_toml_str(&base(
        "touchdown = \"resolved\"\ntouchdown_tolerance = 1e-6",
    ))
    .unwrap();
    assert_eq!(given.touchdown.unwrap().tolerance(), 1e-6);
    assert!(
        Scene::from_toml_str(&base("touchdown = \"node\""))
            .unwrap()
            .touchdown
            .is_none()
    );
    for (keys, key, words) in [
        (
            "touchdown = \"exact\"",
            "seabed.touchdown",
            "\"exact\" is not a touchdown",
        ),
        (
            "touchdown_tolerance = 1e-3",
            "seabed.touchdown_tolerance",
            "needs touchdown",
        ),
        (
            "touchdown = \"resolved\"\ntouchdown_tolerance = 0.5",
            "seabed.touchdown_tolerance",
            "in (0, 0.5)",
        ),
        (
            "touchdown = \"resolved\"\nstiffness = 1e5",
            "seabed.touchdown",
            "soil seabed",
        ),
    ] {
        let e = Scene::from_toml_str(&base(keys)).unwrap_err().to_string();
        assert!(e.contains(key) && e.contains(words), "{keys}: {e}");
    }
}

/// A line of `n` elements lying on a rigid, frictionless seabed `z = 0`,
/// clamped at P0, pulled along the seabed at PL by `TENSION`, lifted at its
/// middle by `LIFT` (N, up), with `touchdown` (`"node"` or `"resolved"`).
fn lifted_at_middle(n: usize, touchdown: &str) -> spanrod::output::table::Solved {
    let text = format!(
        r#"
        [rod]
        length = 100.0
        elements = {n}
        [section]
        bending_stiffness = {BENDING}
        torsional_stiffness = {BENDING}
        [ends.p0]
        preset = "clamped"
        position = [0.0, 0.0, 0.0]
        tangent = [1.0, 0.0, 0.0]
        [ends.pl]
        preset = "free"
        x = {{ force = {TENSION} }}
        y = {{ position = 0.0 }}
        z = {{ position = 0.0 }}
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -{WEIGHT}]
        [[effects]]
        kind = "point_force"
        s = 50.0
        force = [0.0, 0.0, {LIFT}]
        [seabed]
        z = 0.0
        touchdown = "{touchdown}"
        "#
    );
    Scene::from_toml_str(&text)
        .unwrap()
        .solve(Default::default())
        .unwrap()
}

const BENDING: f64 = 10.0;
const TENSION: f64 = 1.0e4;
const WEIGHT: f64 = 100.0;
const LIFT: f64 = 2100.0;

/// Two touchdowns, one each side of the lift: in the cable limit each
/// lifted arch is a catenary from a tangent touchdown whose arc length to
/// the load is the vertical force there over the weight per length,
/// `F / (2 w)` = 10.5 m, and the bending length `sqrt(EI / T)` = 0.032 m
/// lengthens each (as it shortens the mooring line's laid length). A node
/// is put at each touchdown in the same regrades, and both land within
/// 0.01 m of those places on 320 elements (0.31 m), where the nodes
/// nearest them on the same mesh are 0.09 m off.
#[test]
fn a_line_lifted_at_its_middle_gets_a_node_at_each_of_its_two_touchdowns() {
    let n = 320;
    let arch = LIFT / (2.0 * WEIGHT) + (BENDING / TENSION).sqrt();
    let expected = [50.0 - arch, 50.0 + arch];
    let resolved = lifted_at_middle(n, "resolved");
    let at: Vec<f64> = resolved.touchdowns.iter().map(|t| t.s).collect();
    println!("expected {expected:?}, resolved {at:?}");
    for t in &resolved.touchdowns {
        println!("{t:?}");
    }
    assert_eq!(at.len(), 2, "{at:?}");
    // Each touchdown's node is a node of the answer's mesh, at its `s`.
    let s = resolved.solution().model.rod().node_s();
    for t in &resolved.touchdowns {
        assert_eq!(s[t.node], t.s);
        assert_eq!(
            t.newton_iterations,
            resolved.touchdowns[0].newton_iterations
        );
    }
    for k in 0..2 {
        assert!(
            (at[k] - expected[k]).abs() <= 0.01,
            "touchdown {k}: {} against {}",
            at[k],
            expected[k]
        );
    }
    let nodal = lifted_at_middle(n, "node");
    let contact = nodal.contact.as_ref().unwrap();
    let nearest: Vec<f64> = contact.touchdown.iter().map(|t| t.0).collect();
    println!("the nearest nodes {nearest:?}");
    assert_eq!(nearest.len(), 2);
    for k in 0..2 {
        assert!((nearest[k] - expected[k]).abs() > 0.05, "{nearest:?}");
    }
    // The JSON names both, the first also as before.
    let doc: serde_json::Value =
        serde_json::from_str(&spanrod::output::json::render(&resolved.results())).unwrap();
    let all = doc["seabed"]["touchdown_resolutions"].as_array().unwrap();
    assert_eq!(all.len(), 2);
    assert_eq!(all[0], doc["seabed"]["touchdown_resolution"]);
    let written = all[1]["s"].as_f64().unwrap();
    assert!(
        (written - at[1]).abs() <= 1e-12 * at[1],
        "{written} {}",
        at[1]
    );
}
