//! A contact solve whose active set does not settle fails with the nodes
//! that keep switching (`docs/contact.md`, "An active set that does not
//! settle"): semi-smooth Newton on the rigid rows (smoothing factor 0, so
//! that nothing follows the smoothing down) of the heavy elastica lifted
//! off a floor, 400 elements, from its own equilibrium with every node
//! moved by up to 1 mm along Z. Along the grounded run the box scheme's
//! alternating mode leaves every other node with both gap and force near
//! zero (`docs/contact.md`, "The alternating mode"), and those rows switch
//! branch from iteration to iteration: Newton stalls (scaled residual
//! 4.3e-10 after 50 iterations; run with `--nocapture` for the counts)
//! and the error is
//! `SolveError::ContactUnsettled`, naming those nodes.

use rodcore::contact::Summary;
use rodcore::newton::{ACTIVE_SET_WINDOW, SolveError};
use spanrod::kernels::Generated;
use spanrod::scene::Scene;

const ELEMENTS: usize = 400;
const LENGTH: f64 = 4.0;

/// A rod of 4 m, `EI` = 1 N m², 1 N/m, clamped on the floor `z = 0` at P0
/// and lifted to `z = 0.5` m at PL (the `lifted_elastica` case of
/// `spanrod verify seabed`).
fn lifted() -> Scene {
    let text = format!(
        r#"
        [rod]
        length = {LENGTH}
        elements = {ELEMENTS}
        [section]
        bending_stiffness = 1.0
        torsional_stiffness = 1.0
        [ends.p0]
        preset = "clamped"
        position = [0.0, 0.0, 0.0]
        tangent = [1.0, 0.0, 0.0]
        [ends.pl]
        preset = "free"
        z = {{ position = 0.5 }}
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -1.0]
        [seabed]
        z = 0.0
        "#
    );
    Scene::from_toml_str(&text).unwrap()
}

/// Every node named is a guarded node of the grounded run, not of the
/// lifted part (whose nodes are far above the floor on both branches:
/// `c g` far above the force), each named once, in node order, with its
/// own arc length; some node switched back and forth (at least twice in
/// the window: chatter, not a touchdown drifting by one node); and the
/// message names the first node and its `s`.
#[test]
fn a_contact_solve_that_cannot_settle_names_the_nodes_that_keep_switching() {
    let scene = lifted();
    let model = scene.model().unwrap();
    let options = rodcore::newton::Options::default();
    let cold = rodcore::solution::solve(model.clone(), &Generated, options).unwrap();
    let touchdown = Summary::of(&model, &cold.x, &Generated)
        .touchdown
        .first()
        .unwrap()
        .0;
    let rigid = model
        .seabed()
        .copied()
        .unwrap()
        .with_smoothing_factor(0.0)
        .unwrap();
    let rigid = model.clone().with_seabed(rigid).unwrap();
    let mut start = cold.x.clone();
    let layout = rigid.layout();
    for i in 0..=ELEMENTS {
        start[layout.node_offset(i) + 2] += 1e-3 * (i as f64 * 0.7).sin();
    }
    let direct = rodcore::solution::direct().with_max_iterations(50);
    let error = match rodcore::solution::solve_from(rigid, &Generated, direct, &start) {
        Ok(s) => panic!("converged in {} iterations", s.report.iterations.len()),
        Err(e) => e,
    };
    let message = error.to_string();
    let SolveError::ContactUnsettled {
        lambda,
        at,
        nodes,
        window,
        ..
    } = error
    else {
        panic!("not an unsettled active set: {message}");
    };
    eprintln!(
        "{} nodes switched ({} of them odd), at most {} times, the last at s = {} m; \
         touchdown at s = {touchdown} m",
        nodes.len(),
        nodes.iter().filter(|w| w.node % 2 == 1).count(),
        nodes.iter().map(|w| w.switches).max().unwrap_or(0),
        nodes.last().map_or(f64::NAN, |w| w.s),
    );
    assert_eq!((lambda, at, window), (1.0, 1.0, ACTIVE_SET_WINDOW));
    assert!(nodes.len() > 10, "{message}");
    let h = LENGTH / ELEMENTS as f64;
    for pair in nodes.windows(2) {
        assert!(pair[0].node < pair[1].node, "{message}");
    }
    for w in &nodes {
        assert!(w.node >= 1, "P0 has no row: {message}");
        assert!(
            w.s <= touchdown + 2.0 * h,
            "node {} off the floor: {message}",
            w.node
        );
        assert!((w.s - w.node as f64 * h).abs() <= 1e-12, "{w:?}");
        assert!((1..=ACTIVE_SET_WINDOW).contains(&w.switches), "{w:?}");
    }
    assert!(nodes.iter().any(|w| w.switches >= 2), "{message}");
    let first = nodes[0];
    assert!(
        message.contains(&format!("node {} (s = {:.6} m)", first.node, first.s)),
        "{message}"
    );
}
