//! Well-posed cables between two pins that failed from their start (issue
//! #26, item 7), each from `examples/catenary.toml` (100 m, 80 m chord,
//! 10 N/m): the isotropic one solves along its load path with `H = 338.2 N`
//! and 500 N at each pin.
//!
//! - `A != B`: the unloaded problem at the load path's start leaves the rigid
//!   rotation about the chord free, and without the roll gauge (a gauge only
//!   when `A = B`) nothing closes it: singular Jacobian at load fraction 0,
//!   from every start. Now solved from the isotropic companion's equilibrium
//!   (`start::isotropic_companion`) by Newton at full load.
//! - Hermite meshes (hermite6 with a twist curvature, hermite6 up to 20
//!   elements, hermite4 at 5): "gauge torque ... does not vanish" and "load
//!   path turned back". The Hermite moment rows missed the moment balance by
//!   the truncation error, which the both-pinned gauge torque had to carry;
//!   they now balance it exactly (`tests/hermite_balance.rs`).

use rodcore::solution::Solution;
use rodcore::start::StartKind;
use spanrod::scene::Scene;

const CATENARY: &str = include_str!("../examples/catenary.toml");

fn solve(text: &str) -> Solution {
    let scene = Scene::from_toml_str(text).unwrap();
    match spanrod::solve(scene.model().unwrap()) {
        Ok(s) => s,
        Err(e) => panic!("{e}\n{text}"),
    }
}

/// The horizontal pull and the two vertical reactions (N).
fn reactions(solution: &Solution) -> (f64, f64, f64) {
    let ends = solution.end_values();
    (-ends.force[0][0], ends.force[0][2], ends.force[1][2])
}

fn meshed(scheme: &str, elements: usize) -> String {
    CATENARY.replace(
        "elements = 50",
        &format!("elements = {elements}\nscheme = \"{scheme}\""),
    )
}

#[test]
fn an_anisotropic_cable_between_pins_solves() {
    let (h_iso, _, _) = reactions(&solve(CATENARY));
    for b in [10.1, 15.0, 20.0] {
        let text = CATENARY.replace(
            "bending_stiffness = 10.0 ",
            &format!("bending_stiffness_1 = 10.0\nbending_stiffness_2 = {b}\n#"),
        );
        assert!(text.contains("bending_stiffness_2"));
        let solution = solve(&text);
        assert_eq!(solution.start, Some(StartKind::IsotropicCompanion));
        let (h, v0, vl) = reactions(&solution);
        // The bending stiffness barely matters to a cable with w L³ / EI =
        // 1e6: the isotropic cable's pull, and half the weight at each pin
        // (B = 20 gave 433 N and 567 N from the homotopy before).
        assert!(
            (h - h_iso).abs() < 1e-3 * h_iso,
            "B = {b}: H = {h} against {h_iso}"
        );
        for v in [v0, vl] {
            assert!((v - 500.0).abs() < 1e-6 * 500.0, "B = {b}: {v0}, {vl}");
        }
    }
}

/// With a twist curvature the roll gauge needs the twist moment `m . d3`
/// constant, which a Hermite element keeps only to its order: its gauge
/// torque is 2.3e-2 N m at 10 elements, 1.6e-5 at 20, below the 1e-8
/// relative test from 40. A coarse mesh is refused as too coarse for the
/// scheme, naming the remedies, not as inconsistent end moments (every mesh
/// from 10 to 320 elements was refused so before).
#[test]
fn a_twisted_cable_on_hermite6_solves_or_asks_for_a_finer_mesh() {
    let twisted = |elements| {
        format!(
            "{}\n[[effects]]\nkind = \"intrinsic_curvature\"\ncurvature = [0.0, 0.0, 0.02]\n",
            meshed("hermite6", elements)
        )
    };
    for elements in [40, 80] {
        let solution = solve(&twisted(elements));
        let (h, v0, vl) = reactions(&solution);
        assert!(
            (h - 338.2).abs() < 0.5 && (v0 - 500.0).abs() < 0.1 && (vl - 500.0).abs() < 0.1,
            "{elements} elements: H = {h}, V = {v0}, {vl}"
        );
    }
    let scene = Scene::from_toml_str(&twisted(10)).unwrap();
    let e = spanrod::solve(scene.model().unwrap())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("the mesh is too coarse for scheme \"hermite6\"")
            && e.contains("refine the mesh")
            && !e.contains("inconsistent"),
        "{e}"
    );
}

/// Coarse Hermite meshes of the catenary: 5 elements of 20 m against a
/// bending length `sqrt(EI / T)` of 0.17 m, so the pull is within a few
/// per cent (2.1 % at hermite4, 5 elements), not the scheme's order.
#[test]
fn the_catenary_solves_on_coarse_hermite_meshes() {
    for (scheme, elements) in [
        ("hermite4", 5),
        ("hermite6", 10),
        ("hermite6", 16),
        ("hermite6", 20),
    ] {
        let solution = solve(&meshed(scheme, elements));
        let (h, v0, vl) = reactions(&solution);
        assert!(
            (h - 338.2).abs() < 0.03 * 338.2 && (v0 - vl).abs() < 1e-3 * 500.0,
            "{scheme}, {elements} elements: H = {h}, V = {v0}, {vl}"
        );
    }
}

/// The slack mooring line of `examples/mooring_line.toml` (700 m between a
/// fairlead and an anchor 662 m apart, EI = 1e4 N m²): its unloaded state
/// is a buckled elastica, which the first thousandth of the line's weight
/// turns into a hanging line, so the load path's first step must be cut
/// from 1/4 to 1/4096. Each cut step starts from the elastica, where no
/// Newton step reduces the residual: the steps that cannot converge from
/// there are given up once their residual has grown a million-fold and cut
/// by 4 (`newton::DIVERGED_RESIDUAL_GROWTH`, `DIVERGED_STEP_CUT`,
/// `docs/solver.md`), instead of each running its 25 iterations and being
/// halved (253 iterations in all before; 65 measured). The bound leaves
/// room for ten more, not for one more step run to its budget.
#[test]
fn the_slack_mooring_line_gives_up_its_diverging_first_steps_quickly() {
    let text = include_str!("../examples/mooring_line.toml");
    let solution = solve(text);
    let report = &solution.report;
    assert_eq!(
        report.path.get(1).copied(),
        Some(1.0 / 4096.0),
        "the path's first point is still the smallest step: {:?}",
        report.path
    );
    let iterations = report.iterations.len();
    assert!(iterations <= 75, "{iterations} iterations");
}

/// A chain-like line (700 m, `EI` = 1 N m², 1100 N/m, inextensible, 70
/// elements) between pins at (0, 0, -200) and (600, 0, 0) m: the load path
/// from every stress-free start fails at load fraction 2e-4 (its unloaded
/// elastica would need a far smaller first step than `Options::min_step`),
/// and the hanging start (`start::hanging`, the inextensible catenary with
/// its tension) solves it, its stability undetermined (not from the
/// unloaded rod). Its horizontal pull and both vertical reactions are the
/// flexible cable's (`exact::catenary`) to 1e-4 of the pull, the midpoint
/// discretisation's and the bending's share.
#[test]
fn a_chain_between_pins_solves_from_the_hanging_catenary() {
    use rodcore::exact::catenary::Catenary;
    use rodcore::newton::{Stability, Undetermined};
    let text = r#"
        [rod]
        length = 700.0
        elements = 70
        [section]
        bending_stiffness = 1.0
        torsional_stiffness = 1.0
        [ends.p0]
        preset = "pinned"
        position = [0.0, 0.0, -200.0]
        tangent = [1.0, 0.0, 0.0]
        [ends.pl]
        preset = "pinned"
        position = [600.0, 0.0, 0.0]
        tangent = [1.0, 0.0, 0.0]
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -1100.0]
    "#;
    let solution = solve(text);
    assert_eq!(solution.start, Some(StartKind::Hanging));
    let starts = solution.report.starts();
    assert!(
        starts[..starts.len() - 1]
            .iter()
            .all(|a| a.error().is_some()),
        "a start before the hanging one converged"
    );
    assert_eq!(
        solution.report.stability,
        Stability::Undetermined(Undetermined::StartNotUnloaded)
    );
    let cable = Catenary::new(
        [0.0, 0.0, -200.0],
        [600.0, 0.0, 0.0],
        700.0,
        1100.0,
        [0.0, 0.0, -1.0],
    )
    .unwrap();
    let h = cable.horizontal_tension();
    let (pull, va, vb) = reactions(&solution);
    let (ra, rb) = (cable.at(0.0).force[2], cable.at(700.0).force[2]);
    let errors = [(pull - h) / h, (va + ra) / h, (vb - rb) / h];
    println!("H {h} pull {pull} va {va} ({ra}) vb {vb} ({rb}): {errors:?}");
    for e in errors {
        assert!(e.abs() < 1e-4, "{errors:?}");
    }
}
