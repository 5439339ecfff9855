//! A rigid, frictionless seabed (`docs/contact.md`, library API only): a heavy
//! line from an anchor on a flat seabed to a fairlead, with a grounded length,
//! against the inextensible frictionless seabed catenary (the closed form
//! MoorPy's `Catenary` implements, frictionless case:
//! `XF = L - VF/w + (HF/w) asinh(VF/HF)`, `ZF = (HF/w)(sqrt(1 + (VF/HF)²) - 1)`,
//! the anchor force `HF` horizontal), and the independence of the answer from
//! the complementarity rows' constant.

use rodcore::contact::{Seabed, Summary};
use spanrod::kernels::Generated;
use spanrod::scene::Scene;

const W: f64 = 1100.0; // N/m, submerged weight
const L: f64 = 700.0; // m
const XF: f64 = 600.0; // m, anchor to fairlead, horizontal
const ZF: f64 = 200.0; // m, fairlead above the seabed
const EI: f64 = 1.0e4; // N m^2
const ELEMENTS: usize = 70;

/// `(HF, VF)` (N) at the fairlead: with `a = HF / w` the suspended length is
/// `Ls = VF / w = sqrt(ZF² + 2 a ZF)`, and `a` solves
/// `L - Ls + a asinh(Ls / a) = XF` (bisection to rounding; the left side
/// increases with `a`).
fn seabed_catenary() -> (f64, f64) {
    let f = |a: f64| {
        let ls = (ZF * ZF + 2.0 * a * ZF).sqrt();
        L - ls + a * (ls / a).asinh() - XF
    };
    let (mut lo, mut hi) = (1e-9, (L * L - ZF * ZF) / (2.0 * ZF));
    assert!(f(lo) < 0.0 && f(hi) > 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 { lo = mid } else { hi = mid }
    }
    let a = 0.5 * (lo + hi);
    (W * a, W * (ZF * ZF + 2.0 * a * ZF).sqrt())
}

/// The line, both ends pinned, the anchor (P0) on the seabed at z = -200 m.
fn mooring(seabed: Seabed) -> spanrod::Model {
    mooring_on(seabed, EI, ELEMENTS)
}

fn mooring_on(seabed: Seabed, ei: f64, elements: usize) -> spanrod::Model {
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
        "#,
        z = ZF - 200.0
    );
    let model = Scene::from_toml_str(&text).unwrap().model().unwrap();
    model.with_seabed(seabed).unwrap()
}

#[test]
fn a_grounded_line_rests_on_the_seabed_whatever_the_complementarity_constant() {
    let (hf, vf) = seabed_catenary();
    let plane = Seabed::horizontal(-200.0).unwrap();
    let mut answers = vec![];
    for seabed in [plane, plane.with_complementarity_factor(1e6).unwrap()] {
        let t0 = std::time::Instant::now();
        let solution = spanrod::solve(mooring(seabed)).unwrap();
        let seconds = t0.elapsed().as_secs_f64();
        let ends = solution.end_values();
        let contact = Summary::of(&solution.model, &solution.x, &Generated);
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        let errors = [
            rel(ends.force[1][0], hf),
            rel(ends.force[1][2], vf),
            rel(-ends.force[0][0], hf),
        ];
        eprintln!(
            "factor {}: HF {} (reference {hf}), VF {} (reference {vf}), anchor {:?} N, \
             relative errors {errors:?}, laid length {} m (reference {}), \
             touchdown {:?}, {seconds:.3} s",
            seabed.complementarity_factor(),
            ends.force[1][0],
            ends.force[1][2],
            ends.force[0],
            contact.laid_length,
            L - vf / W,
            contact.touchdown
        );
        // Grounded: every node of the line is on or above the plane, and the
        // seabed carries weight.
        let layout = solution.model.layout();
        for i in 0..layout.nodes() {
            let z = solution.x[layout.node_offset(i) + 2];
            assert!(z >= -200.0 - 1e-9, "node {i} at z = {z}");
        }
        assert!(contact.total() > 0.0 && contact.touchdown.len() == 1);
        // The catenary on 10 m elements: the touchdown is resolved to an
        // element, the forces to a few parts in 1e4.
        assert!(errors.iter().all(|e| *e < 1e-3), "{errors:?}");
        answers.push(solution.x);
    }
    // The same state for complementarity constants 1e3 apart.
    let scale = answers[0].iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let worst = answers[0]
        .iter()
        .zip(&answers[1])
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    eprintln!("largest difference between the two states: {worst:e} (largest unknown {scale:e})");
    assert!(worst <= 1e-12 * scale, "{worst}");
}

/// Toward the cable limit the line approaches the catenary: on the same 70
/// elements the fairlead forces' differences from it shrink as the bending
/// stiffness falls from 1e6 to 3e3 N m^2 (below that the load path does not
/// yet reach full load on this mesh, `docs/contact.md`).
#[test]
fn the_difference_from_the_catenary_shrinks_with_the_bending_stiffness() {
    let (hf, vf) = seabed_catenary();
    let mut last = [f64::INFINITY; 2];
    for ei in [1e6, 1e5, 1e4, 3e3] {
        let solution = spanrod::solve(mooring_on(
            Seabed::horizontal(-200.0).unwrap(),
            ei,
            ELEMENTS,
        ))
        .unwrap();
        let f = solution.end_values().force[1];
        let errors = [((f[0] - hf) / hf).abs(), ((f[2] - vf) / vf).abs()];
        eprintln!(
            "EI = {ei:e} N m^2: relative differences HF {:.3e}, VF {:.3e}",
            errors[0], errors[1]
        );
        assert!(
            errors[0] < last[0] && errors[1] < last[1],
            "EI {ei}: {errors:?} after {last:?}"
        );
        last = errors;
    }
}
