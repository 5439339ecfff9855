//! An interior `point_moment` converges at second order (issue #26, item 3).
//!
//! A cantilever clamped at s = 0 along x, free at s = L, with a point moment M
//! about y at s = L/2 and no other load: the half before the load is bent to
//! the constant curvature `κ = M / EI` (an arc of radius `EI / M`), the half
//! after it carries nothing and stays straight, tangent to the arc's end. The
//! tip's position follows in closed form, whatever the size of the rotation.

use spanrod::scene::Scene;

const LENGTH: f64 = 2.0;
const EI: f64 = 10.0;
const M: f64 = 4.0;

/// The exact tip position (x, z), the rod in the x-z plane.
fn exact_tip() -> [f64; 2] {
    // A positive moment about y turns the tangent from x toward -z.
    let kappa = M / EI;
    let theta = kappa * LENGTH / 2.0;
    let arc = [theta.sin() / kappa, -(1.0 - theta.cos()) / kappa];
    [
        arc[0] + LENGTH / 2.0 * theta.cos(),
        arc[1] - LENGTH / 2.0 * theta.sin(),
    ]
}

fn tip(elements: usize) -> [f64; 2] {
    let text = format!(
        r#"
        [rod]
        length = {LENGTH}
        elements = {elements}
        [section]
        bending_stiffness = {EI}
        torsional_stiffness = 8.0
        [solver]
        tolerance = 1e-13
        [ends.p0]
        preset = "clamped"
        tangent = [1.0, 0.0, 0.0]
        [ends.pl]
        preset = "free"
        [[effects]]
        kind = "point_moment"
        s = {s}
        moment = [0.0, {M}, 0.0]
        "#,
        s = LENGTH / 2.0
    );
    let scene = Scene::from_toml_str(&text).unwrap();
    let solution = spanrod::solve(scene.model().unwrap()).unwrap();
    let r = solution.nodes().last().unwrap().r;
    assert!(r[1].abs() < 1e-12, "the rod leaves its plane: {r:?}");
    [r[0], r[2]]
}

#[test]
fn an_interior_point_moment_converges_at_second_order() {
    let exact = exact_tip();
    // The tip turns by 0.4 rad: a large rotation, not a linear check.
    let errors: Vec<f64> = [8, 16, 32, 64]
        .iter()
        .map(|&n| {
            let t = tip(n);
            ((t[0] - exact[0]).powi(2) + (t[1] - exact[1]).powi(2)).sqrt() / LENGTH
        })
        .collect();
    eprintln!("tip position errors / L on 8, 16, 32, 64 elements: {errors:?}");
    for w in errors.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!(
            (1.8..2.3).contains(&order),
            "observed order {order} (errors / L {errors:?})"
        );
    }
}
