//! A rigid, frictionless seabed (`docs/contact.md`): a heavy line from an
//! anchor on a flat seabed to a fairlead, with a grounded length, against the
//! inextensible frictionless seabed catenary (the closed form MoorPy's
//! `Catenary` implements, frictionless case:
//! `XF = L - VF/w + (HF/w) asinh(VF/HF)`, `ZF = (HF/w)(sqrt(1 + (VF/HF)²) - 1)`,
//! the anchor force `HF` horizontal), over bending stiffnesses and meshes; a
//! heavy beam lifted off a rigid floor against the small-deflection closed
//! form; and the independence of each answer from the contact rows'
//! numerical constants.

use rodcore::contact::Summary;
use rodcore::start::seabed_catenary;
use spanrod::kernels::Generated;
use spanrod::scene::Scene;

const W: f64 = 1100.0; // N/m, submerged weight
const L: f64 = 700.0; // m
const XF: f64 = 600.0; // m, anchor to fairlead, horizontal
const ZF: f64 = 200.0; // m, fairlead above the seabed

/// `(HF, VF)` (N) at the fairlead of the inextensible seabed catenary.
fn catenary_forces() -> (f64, f64) {
    let a = seabed_catenary(L, XF, ZF).unwrap();
    (W * a, W * (ZF * ZF + 2.0 * a * ZF).sqrt())
}

/// The line, both ends pinned, the anchor (P0) on the seabed at z = -200 m,
/// read from a scene with a `[seabed]` table.
fn mooring(ei: f64, elements: usize) -> Scene {
    let text = format!(
        r#"
        [rod]
        length = {L}
        elements = {elements}
        [section]
        bending_stiffness = {ei}
        torsional_stiffness = {ei}
        [ends.p0]
        preset = "pinned"
        position = [0.0, 0.0, -200.0]
        tangent = [1.0, 0.0, 0.0]
        [ends.pl]
        preset = "pinned"
        position = [{XF}, 0.0, {z}]
        tangent = [1.0, 0.0, 0.0]
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -{W}]
        [seabed]
        z = -200.0
        "#,
        z = ZF - 200.0
    );
    Scene::from_toml_str(&text).unwrap()
}

fn with_constants(model: spanrod::Model, complementarity: f64, smoothing: f64) -> spanrod::Model {
    let seabed = model
        .seabed()
        .copied()
        .unwrap()
        .with_complementarity_factor(complementarity)
        .unwrap()
        .with_smoothing_factor(smoothing)
        .unwrap();
    model.with_seabed(seabed).unwrap()
}

/// Largest difference between two states over the largest unknown.
fn relative_difference(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// On 70, 140 and 280 elements and for EI from 1e3 to 1e6 N m² the line
/// rests on the seabed with one touchdown, no node below the plane, and the
/// fairlead and anchor forces within 2e-3 of the catenary's; and on each the
/// state is the same (to 1e-10 of the largest unknown) for the complementarity
/// factors 1e3 and 1e6 and the load path's smoothing factors 1e-2 (the
/// default) and 0 (the rigid rows throughout).
#[test]
fn a_grounded_line_rests_on_the_seabed_on_every_mesh_and_stiffness() {
    let (hf, vf) = catenary_forces();
    for elements in [70, 140, 280] {
        for ei in [1e3, 1e4, 1e5, 1e6] {
            let model = mooring(ei, elements).model().unwrap();
            let reference = spanrod::solve(model.clone()).unwrap();
            let ends = reference.end_values();
            let contact = Summary::of(&reference.model, &reference.x, &Generated);
            let rel = |a: f64, b: f64| ((a - b) / b).abs();
            let errors = [
                rel(ends.force[1][0], hf),
                rel(ends.force[1][2], vf),
                rel(-ends.force[0][0], hf),
            ];
            let layout = reference.model.layout();
            for i in 0..layout.nodes() {
                let z = reference.x[layout.node_offset(i) + 2];
                assert!(
                    z >= -200.0 - 1e-9,
                    "{elements} elements, EI {ei}: node {i} at z = {z}"
                );
            }
            assert_eq!(contact.touchdown.len(), 1, "{elements} elements, EI {ei}");
            assert!(
                errors.iter().all(|e| *e < 2e-3),
                "{elements} elements, EI {ei}: {errors:?}"
            );
            let mut worst = 0.0f64;
            for (c, s) in [(1e6, 1e-2), (1e3, 0.0)] {
                let other = spanrod::solve(with_constants(model.clone(), c, s)).unwrap();
                worst = worst.max(relative_difference(&reference.x, &other.x));
            }
            eprintln!(
                "{elements} elements, EI {ei:e}: HF {:.2} N ({:.2e}), VF {:.2} N ({:.2e}), \
                 laid {} m (catenary {:.2}), states apart by {worst:.1e}",
                ends.force[1][0],
                errors[0],
                ends.force[1][2],
                errors[1],
                contact.laid_length,
                L - vf / W
            );
            assert!(worst <= 1e-10, "{elements} elements, EI {ei}: {worst:e}");
        }
    }
}

/// A heavy beam clamped on a rigid floor, its far end lifted by `delta`: the
/// small-deflection closed form gives the lifted length `l = (24 EI delta /
/// w)^(1/4)` and the lift force `F = w l / 2`. On 60, 300 and 600 elements the
/// lift force is within 0.2 %, 2e-4 and 1e-4 of it, the touchdown within one
/// element (plus 1 %) of `L - l`, and the lift force and touchdown the same
/// for complementarity factors 1e3 and 1e6 on 60 and 300 elements (on 600 the
/// load path with factor 1e6 does not reach full load). (The states differ by up to 1e-6
/// of the largest unknown there: the grounded run's reactions may be shared
/// between every other node, `docs/contact.md`, so they are not unique.)
#[test]
fn a_heavy_beam_lifts_off_the_floor_as_the_closed_form_says() {
    let (length, ei, w, delta): (f64, f64, f64, f64) = (3.0, 1.0e3, 100.0, 1.0e-3);
    let lifted = (24.0 * ei * delta / w).powf(0.25);
    let force = w * lifted / 2.0;
    for (elements, tolerance) in [(60, 2e-3), (300, 2e-4), (600, 1e-4)] {
        let model = spanrod_cli::verify::floor::lifted_scene(length, elements, ei, w, delta)
            .unwrap()
            .model()
            .unwrap();
        let solution = spanrod::solve(model.clone()).unwrap();
        let lift = solution.end_values().force[1][2];
        let contact = Summary::of(&solution.model, &solution.x, &Generated);
        let h = length / elements as f64;
        let touchdown = contact.touchdown.last().unwrap().0;
        eprintln!(
            "{elements} elements: lift {lift} N (closed form {force}), touchdown at s = \
             {touchdown} m (closed form {}), touchdowns {}",
            length - lifted,
            contact.touchdown.len()
        );
        assert!(
            ((lift - force) / force).abs() < tolerance,
            "{lift} against {force}"
        );
        assert!(
            (touchdown - (length - lifted)).abs() <= h + 0.01 * lifted,
            "{touchdown}"
        );
        if elements == 600 {
            continue;
        }
        let other = spanrod::solve(with_constants(model, 1e6, 1e-2)).unwrap();
        let apart = relative_difference(&solution.x, &other.x);
        let lift_other = other.end_values().force[1][2];
        let contact_other = Summary::of(&other.model, &other.x, &Generated);
        eprintln!("states apart by {apart:.1e}, lift forces {lift} and {lift_other} N");
        assert!(
            ((lift - lift_other) / lift).abs() <= 1e-9,
            "{lift} {lift_other}"
        );
        assert_eq!(
            contact.touchdown.last().map(|t| t.0),
            contact_other.touchdown.last().map(|t| t.0)
        );
    }
}

/// The seabed as the scene states it, and its errors.
#[test]
fn the_seabed_table_reads_a_plane_and_names_bad_values() {
    let scene = mooring(1e4, 70);
    let seabed = scene.seabed.unwrap();
    assert_eq!(seabed.normal(), [0.0, 0.0, 1.0]);
    assert_eq!(seabed.offset(), -200.0);
    let base = "[rod]\nlength = 10.0\nelements = 10\n[section]\nbending_stiffness = 1.0\n\
                torsional_stiffness = 1.0\n[ends.p0]\npreset = \"clamped\"\n[ends.pl]\n\
                preset = \"free\"\n";
    for (extra, key, says) in [
        (
            "[seabed]\nnormal = [0.0, 0.0, 1.0]\n",
            "seabed.z",
            "missing",
        ),
        (
            "[seabed]\nz = -1.0\nnormal = [1.0, 0.0, 0.0]\n",
            "seabed.normal",
            "positive z",
        ),
        (
            "[seabed]\nz = -1.0\nfriction = 0.3\n",
            "seabed.friction",
            "unknown key",
        ),
        ("[seabed]\nz = \"deep\"\n", "seabed.z", ""),
    ] {
        let e = Scene::from_toml_str(&format!("{base}{extra}")).unwrap_err();
        assert_eq!(e.key, key, "{extra}: {e}");
        assert!(e.message.contains(says), "{extra}: {e}");
    }
    let hermite = base.replace("elements = 10\n", "elements = 10\nscheme = \"hermite4\"\n");
    let e = Scene::from_toml_str(&format!("{hermite}[seabed]\nz = -1.0\n")).unwrap_err();
    assert_eq!(e.key, "seabed");
    assert!(e.message.contains("midpoint"), "{e}");
}

/// The lifted beam of the test above on a floor sloped by 0.3 rad about Y
/// (normal `(-sin a, 0, cos a)`), clamped on it along the slope, its far end
/// lifted by `delta` along the normal (`axes` at PL) and the load `w` pressing
/// along `-n`: the same problem turned, so the lift force is along the
/// slope's normal, the far end has no force along the slope, the seabed and
/// the clamp carry the rest of the load, and on 300
/// elements the lift force is that of the horizontal floor to 1e-8 and the
/// closed form's to 2e-4.
#[test]
fn a_beam_on_a_sloped_floor_is_pushed_along_the_slope_normal() {
    let (length, ei, w, delta, elements): (f64, f64, f64, f64, usize) =
        (3.0, 1.0e3, 100.0, 1.0e-3, 300);
    let closed_form = w * (24.0 * ei * delta / w).powf(0.25) / 2.0;
    let mut lifts = vec![];
    for angle in [0.0f64, 0.3] {
        let (s, c) = angle.sin_cos();
        let (t, n) = ([c, 0.0, s], [-s, 0.0, c]);
        let text = format!(
            r#"
            [rod]
            length = {length}
            elements = {elements}
            [section]
            bending_stiffness = {ei}
            torsional_stiffness = {ei}
            [ends.p0]
            preset = "clamped"
            position = [0.0, 0.0, 0.0]
            tangent = {t:?}
            [ends.pl]
            preset = "free"
            axes = [{t:?}, [0.0, 1.0, 0.0], {n:?}]
            z = {{ position = {delta} }}
            [[effects]]
            kind = "weight"
            per_length = {load:?}
            [seabed]
            z = 0.0
            normal = {n:?}
            "#,
            load = n.map(|v| -w * v)
        );
        let model = Scene::from_toml_str(&text).unwrap().model().unwrap();
        let solution = spanrod::solve(model).unwrap();
        let f = solution.end_values().force[1];
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let (lift, along) = (dot(f, n), dot(f, t));
        let layout = solution.model.layout();
        let o = layout.node_offset(layout.nodes() - 1);
        let tip = [solution.x[o], solution.x[o + 1], solution.x[o + 2]];
        let contact = Summary::of(&solution.model, &solution.x, &Generated);
        eprintln!(
            "slope {angle} rad: lift {lift} N along the normal, {along:e} N along the slope, \
             tip {:e} m above the floor, contact {} N",
            dot(tip, n),
            contact.total()
        );
        assert!((dot(tip, n) - delta).abs() <= 1e-12, "tip {tip:?}");
        assert!(along.abs() <= 1e-9 * lift, "{along}");
        assert!(((lift - closed_form) / closed_form).abs() < 2e-4, "{lift}");
        // The seabed carries the rest of the load with the clamp.
        let rest = w * length - lift - dot(solution.end_values().force[0], n);
        assert!(
            (contact.total() - rest).abs() <= 1e-8 * rest,
            "{}",
            contact.total()
        );
        lifts.push(lift);
    }
    assert!(
        ((lifts[1] - lifts[0]) / lifts[0]).abs() <= 1e-8,
        "{lifts:?}"
    );
}

/// A line held along z by the seabed alone: the anchor (P0) on the seabed,
/// held along x and y and free along z, the fairlead (PL) held along x and y
/// with an upward force `VF = 3e5 N` and free along z (a line on a buoy or a
/// constant-tension winch). `anchor_z` is the anchor's height (m), `seabed`
/// whether the scene has `[seabed] z = -200`.
fn held_by_the_seabed(anchor_z: f64, seabed: bool) -> Result<Scene, spanrod::scene::SceneError> {
    let mut text = format!(
        r#"
        [rod]
        length = {L}
        elements = 140
        [section]
        bending_stiffness = 1.0e4
        torsional_stiffness = 1.0e4
        [ends.p0]
        preset = "pinned"
        position = [0.0, 0.0, {anchor_z:?}]
        tangent = [1.0, 0.0, 0.0]
        z = {{ force = 0.0 }}
        [ends.pl]
        preset = "pinned"
        position = [{XF}, 0.0, 0.0]
        tangent = [1.0, 0.0, 0.0]
        z = {{ force = 3.0e5 }}
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -{W}]
        "#
    );
    if seabed {
        text.push_str("[seabed]\nz = -200.0\n");
    }
    Scene::from_toml_str(&text)
}

/// The admissibility check counts a seabed as a restraint along its normal
/// at an end that lies on it: the line above, refused without the seabed
/// (`direction z: necessity`, nothing holds a vertical translation), and
/// with the anchor 1 m above the seabed, is accepted with the anchor on it,
/// and solves to the inextensible seabed catenary with `VF` given (the
/// suspended length `VF / w`, `HF` the root of
/// `XF = L - VF/w + (HF/w) asinh(VF/HF)`), the anchor on the plane (guarded
/// by a contact row) and no node below it.
#[test]
fn an_anchor_free_along_the_normal_is_held_by_the_seabed_it_lies_on() {
    for (anchor_z, seabed) in [(-200.0, false), (-199.0, true)] {
        let e = held_by_the_seabed(anchor_z, seabed)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("direction z: necessity"),
            "anchor at {anchor_z}, seabed {seabed}: {e}"
        );
    }
    let scene = held_by_the_seabed(-200.0, true).unwrap();
    let solved = scene.solve(Default::default()).unwrap();
    let (vf, w) = (3.0e5, W);
    let suspended = vf / w;
    let xf = |hf: f64| L - suspended + hf / w * (vf / hf).asinh();
    let (mut lo, mut hi) = (1.0, 1e8);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if xf(mid) < XF { lo = mid } else { hi = mid }
    }
    let hf = 0.5 * (lo + hi);
    let zf = hf / w * ((1.0 + (vf / hf).powi(2)).sqrt() - 1.0);
    let ends = solved.solution().end_values();
    let nodes = &solved.nodes;
    let fairlead = nodes[nodes.len() - 1].r;
    let contact = solved.contact.as_ref().unwrap();
    eprintln!(
        "HF {} N (catenary {hf:.2}), fairlead {} m above the seabed (catenary {zf:.3}), laid {} m (catenary {:.2}), anchor z {} m",
        ends.force[1][0],
        fairlead[2] + 200.0,
        contact.laid_length,
        L - suspended,
        nodes[0].r[2]
    );
    assert!((ends.force[1][2] - vf).abs() <= 1e-9 * vf);
    assert!((ends.force[1][0] - hf).abs() <= 1e-3 * hf);
    assert!((fairlead[2] + 200.0 - zf).abs() <= 1e-3 * zf);
    // Resolved to the 5 m elements.
    assert!((contact.laid_length - (L - suspended)).abs() <= 5.0);
    assert!(
        (nodes[0].r[2] + 200.0).abs() <= 1e-9 * L,
        "{}",
        nodes[0].r[2]
    );
    for n in nodes {
        assert!(n.r[2] >= -200.0 - 1e-9 * L, "s = {}: z = {}", n.s, n.r[2]);
    }
    // The seabed and the fairlead carry the weight.
    let balance = contact.total() + ends.force[0][2] + ends.force[1][2] - w * L;
    assert!(balance.abs() <= 1e-8 * w * L, "{balance}");
}
