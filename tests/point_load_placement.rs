//! Point loads sit exactly where the scene puts them (issue #26, item 18): a
//! node is added at a point load's `s` when none is there, instead of the
//! load moving to the nearest node. A cantilever under a small transverse
//! force at `a` deflects at its tip by `P a² (3L - a) / 6EI` (linear beam).

use spanrod::scene::Scene;

const LENGTH: f64 = 1.0;
const EI: f64 = 100.0;
const P: f64 = 1e-3;

fn tip_deflection(a: f64, elements: usize) -> (f64, usize) {
    let text = format!(
        r#"
        [rod]
        length = {LENGTH}
        elements = {elements}
        [section]
        bending_stiffness = {EI}
        torsional_stiffness = 80.0
        [solver]
        tolerance = 1e-13
        [ends.p0]
        preset = "clamped"
        tangent = [1.0, 0.0, 0.0]
        [ends.pl]
        preset = "free"
        [[effects]]
        kind = "point_force"
        s = {a}
        force = [0.0, 0.0, {f}]
        "#,
        f = -P
    );
    let scene = Scene::from_toml_str(&text).unwrap();
    let solution = spanrod::solve(scene.model().unwrap()).unwrap();
    let nodes = solution.nodes();
    // The load's node is at `a` exactly.
    assert!(
        nodes.iter().any(|n| (n.s - a).abs() < 1e-12),
        "no node at s = {a}"
    );
    (-nodes.last().unwrap().r[2], nodes.len() - 1)
}

#[test]
fn a_point_force_between_nodes_acts_where_it_is_given() {
    let a = 0.33;
    let exact = P * a * a * (3.0 * LENGTH - a) / (6.0 * EI);
    let (got, elements) = tip_deflection(a, 10);
    // s = 0.33 is not a node of 10 equal elements: one is split there.
    assert_eq!(elements, 11);
    let coarse = (got - exact).abs() / exact;
    // At the nearest node (s = 0.3) the tip would deflect 16 % less; placed
    // exactly, what is left is the scheme's second-order error.
    let (fine_got, _) = tip_deflection(a, 100);
    let fine = (fine_got - exact).abs() / exact;
    eprintln!("relative tip errors on 11 and 100 elements: {coarse:e}, {fine:e}");
    assert!(
        coarse < 1e-2,
        "tip deflection {got} m, exact {exact} m (relative {coarse:e})"
    );
    assert!(
        fine < coarse / 50.0,
        "relative errors {coarse:e} (n = 11), {fine:e} (n = 100)"
    );
}

#[test]
fn a_point_force_on_a_node_adds_none() {
    let (_, elements) = tip_deflection(0.3, 10);
    assert_eq!(elements, 10);
}
