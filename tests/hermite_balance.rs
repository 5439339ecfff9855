//! The reactions of a Hermite mesh balance the loads its elements apply, to
//! rounding, on coarse meshes too (issue #26, item 6), and the end moment a
//! solution reports is its last node's moment.
//!
//! The balance is summed here from the solution's public outputs alone (node
//! positions, tangents, curvatures, the reported end loads): the weight's
//! moment is the element's own quadrature of `r × w`, `h [1/2 (ra + rb) + c2 h
//! (r'a - r'b) + c3 h² (r''a + r''b)] × w` (`c2 = 1/12`, `c3 = 0` for
//! hermite4; `1/10`, `1/120` for hermite6), with `r' = d3` and `r'' = (A w) ×
//! d3`. Before, the Hermite moment rows were the formula on `Q` alone and the
//! moments missed balance by the scheme's truncation error (5.6e-4 relative at
//! 4 elements of the cantilever on hermite4), and `|q|` drifted from node to
//! node so that the reported end moment (read off the unnormalised attitude)
//! and the last node's (normalised) differed.

use rodcore::vec3::{cross, norm};
use spanrod::scene::Scene;

const CANTILEVER: &str = include_str!("../examples/cantilever.toml");

/// A cable pinned at both ends 8 m apart, 10 m long, under its weight: a
/// catenary stiff enough (`w L³ / EI = 50`) for four Hermite elements.
const CATENARY: &str = r#"
[rod]
length = 10.0
elements = 40

[section]
bending_stiffness = 20.0
torsional_stiffness = 16.0

[ends.p0]
preset = "pinned"
position = [0.0, 0.0, 0.0]
tangent = [1.0, 0.0, 0.0]

[ends.pl]
preset = "pinned"
position = [8.0, 0.0, 0.0]
tangent = [1.0, 0.0, 0.0]

[[effects]]
kind = "weight"
per_length = [0.0, 0.0, -1.0]
"#;

fn with_mesh(scene: &str, scheme: &str, elements: usize, extra: &str) -> String {
    let meshed = scene
        .replace(
            "elements = 40",
            &format!("elements = {elements}\nscheme = \"{scheme}\""),
        )
        .replace("[section]", &format!("{extra}\n[section]"));
    assert!(meshed.contains(scheme), "the scene has the mesh line");
    meshed
}

fn add(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

fn scale(a: [f64; 3], s: f64) -> [f64; 3] {
    a.map(|v| v * s)
}

/// The relative imbalances of forces and of moments about the origin.
fn imbalance(text: &str, weight: [f64; 3], c: [f64; 3]) -> (f64, f64) {
    let scene = Scene::from_toml_str(text).unwrap();
    let solution = spanrod::solve(scene.model().unwrap()).unwrap();
    let nodes = solution.nodes();
    let ends = solution.end_values();
    let mut force = add(ends.force[0], ends.force[1]);
    let mut force_size = norm(ends.force[0]) + norm(ends.force[1]);
    let mut moment = [0.0; 3];
    let mut moment_size = 0.0;
    for (j, node) in [(0, &nodes[0]), (1, &nodes[nodes.len() - 1])] {
        let arm = cross(node.r, ends.force[j]);
        moment = add(add(moment, ends.moment[j]), arm);
        moment_size += norm(ends.moment[j]) + norm(arm);
    }
    let d1 = |n: &spanrod::NodeResult| n.tangent();
    let d2 = |n: &spanrod::NodeResult| {
        let w = rodcore::values::rotate(n.q, n.curvature);
        cross(w, n.tangent())
    };
    for pair in nodes.windows(2) {
        let (a, b) = (&pair[0], &pair[1]);
        let h = b.s - a.s;
        let load = scale(weight, h);
        force = add(force, load);
        force_size += norm(load);
        let centre = add(
            add(
                scale(add(a.r, b.r), c[0]),
                scale(add(d1(a), scale(d1(b), -1.0)), c[1] * h),
            ),
            scale(add(d2(a), d2(b)), c[2] * h * h),
        );
        let arm = cross(centre, load);
        moment = add(moment, arm);
        moment_size += norm(arm);
    }
    (norm(force) / force_size, norm(moment) / moment_size)
}

const HERMITE4: [f64; 3] = [0.5, 1.0 / 12.0, 0.0];
const HERMITE6: [f64; 3] = [0.5, 0.1, 1.0 / 120.0];

#[test]
fn coarse_hermite_meshes_balance_their_loads_to_rounding() {
    for (scheme, c) in [("hermite4", HERMITE4), ("hermite6", HERMITE6)] {
        for elements in [4, 8] {
            for (name, scene, weight) in [
                ("cantilever", CANTILEVER, [0.0, 0.0, -0.5]),
                ("catenary", CATENARY, [0.0, 0.0, -1.0]),
            ] {
                let (f, m) = imbalance(&with_mesh(scene, scheme, elements, ""), weight, c);
                assert!(
                    f < 1e-12 && m < 1e-12,
                    "{name} on {scheme}, {elements} elements: forces off by {f:.2e}, moments by {m:.2e}"
                );
            }
        }
    }
}

/// A precurved cantilever: the end moment reported for PL and the last
/// node's moment are one number (they were read off `q` unnormalised and
/// normalised; with `|q|` drifting along the mesh they differed by the
/// intrinsic moment `K w0` times the drift).
#[test]
fn the_reported_end_moment_is_the_last_nodes() {
    for scheme in ["hermite4", "hermite6"] {
        for elements in [4, 8] {
            let extra =
                "[[effects]]\nkind = \"intrinsic_curvature\"\ncurvature = [0.1, 0.0, 0.02]\n";
            let text = with_mesh(CANTILEVER, scheme, elements, extra);
            let scene = Scene::from_toml_str(&text).unwrap();
            let solution = spanrod::solve(scene.model().unwrap()).unwrap();
            let last = solution.nodes()[elements];
            let reported = solution.end_values().moment[1];
            // Both against the intrinsic moment K w0 = 100 * 0.1 N m.
            let off = norm(add(reported, scale(last.moment, -1.0)));
            assert!(
                off < 1e-12 * 10.0,
                "{scheme}, {elements} elements: PL moment {reported:?} against the last node's {:?}",
                last.moment
            );
            let q2: f64 = solution.x[solution.model.layout().node_offset(elements) + 3..][..4]
                .iter()
                .map(|v| v * v)
                .sum();
            // Held by the element rows, so to the Newton tolerance (1e-10
            // scaled), no longer to the scheme's truncation error.
            assert!(
                (q2 - 1.0).abs() < 1e-9,
                "{scheme}, {elements} elements: |q|² = {q2} at PL"
            );
        }
    }
}
