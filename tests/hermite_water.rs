//! The Hermite schemes under Morison loads (issue #25, item 4): the baseline
//! riser in a sheared current (`benches/baseline/scenes/riser.toml`) and the
//! same riser in waves, solved with `hermite4` and `hermite6`, converge to the
//! midpoint answer at the schemes' orders.
//!
//! The answer the meshes are measured against is the midpoint scheme's on 768
//! and 1536 elements, Richardson-extrapolated (`(4 u_1536 - u_768) / 3`, the
//! midpoint scheme's error being even in `h`), at the nodes `s = L/4, L/2,
//! 3L/4` that every mesh here has. Before the Hermite elements carried the
//! water, every one of these scenes was refused by the scene's scheme
//! (`scheme "hermite6" does not implement the effect "hydro"`).
//!
//! The meshes start where the Hermite solve is accepted: coarser ones are
//! refused by the pinned-pinned roll gauge's check (the twist moment a Hermite
//! element keeps only to its order, `docs/solver.md`); on the wave cases that
//! happens up to 32 elements.

use spanrod::scene::Scene;

const RISER: &str = include_str!("../benches/baseline/scenes/riser.toml");

/// The riser with `edit` applied, meshed with `elements` of `scheme`.
fn meshed(edit: &dyn Fn(&str) -> String, scheme: &str, elements: usize) -> String {
    let text = edit(RISER);
    let out = text.replace(
        "elements = 96\nscheme = \"midpoint\"",
        &format!("elements = {elements}\nscheme = \"{scheme}\""),
    );
    assert_ne!(out, text, "the riser scene has its mesh lines");
    out
}

/// Positions at `s = L/4, L/2, 3L/4` of the solved scene.
fn quarters(text: &str) -> [[f64; 3]; 3] {
    let scene = Scene::from_toml_str(text).unwrap();
    let model = scene.model().unwrap();
    let solution = spanrod::solve(model).unwrap_or_else(|e| panic!("{e}"));
    let nodes = solution.nodes();
    let n = nodes.len() - 1;
    assert_eq!(n % 4, 0, "the mesh has nodes at the quarters");
    [n / 4, n / 2, 3 * n / 4].map(|i| {
        assert!((nodes[i].s - 25.0 * (4 * i / n) as f64).abs() < 1e-9);
        nodes[i].r
    })
}

fn distance(a: [[f64; 3]; 3], b: [[f64; 3]; 3]) -> f64 {
    (0..3)
        .map(|i| {
            let d: f64 = (0..3).map(|k| (a[i][k] - b[i][k]).powi(2)).sum();
            d.sqrt()
        })
        .fold(0.0, f64::max)
}

/// The Richardson-extrapolated midpoint answer at the quarters.
fn reference(edit: &dyn Fn(&str) -> String) -> [[f64; 3]; 3] {
    let coarse = quarters(&meshed(edit, "midpoint", 768));
    let fine = quarters(&meshed(edit, "midpoint", 1536));
    std::array::from_fn(|i| std::array::from_fn(|k| (4.0 * fine[i][k] - coarse[i][k]) / 3.0))
}

/// The errors on `meshes` of `scheme` against `reference`, and the observed
/// orders between successive meshes.
fn orders(
    edit: &dyn Fn(&str) -> String,
    reference: [[f64; 3]; 3],
    scheme: &str,
    meshes: &[usize],
) -> (Vec<f64>, Vec<f64>) {
    let errors: Vec<f64> = meshes
        .iter()
        .map(|&n| distance(quarters(&meshed(edit, scheme, n)), reference))
        .collect();
    let orders = (1..meshes.len())
        .map(|i| (errors[i - 1] / errors[i]).ln() / (meshes[i] as f64 / meshes[i - 1] as f64).ln())
        .collect();
    (errors, orders)
}

fn sci(v: &[f64]) -> String {
    let parts: Vec<String> = v.iter().map(|e| format!("{e:.3e}")).collect();
    format!("[{}] m", parts.join(", "))
}

fn current(text: &str) -> String {
    text.to_string()
}

/// Airy waves across the current (6 m, 10 s, 90 degrees to it), with wave
/// inertia: the summed-velocity drag and the inertia term.
fn waves_and_current(text: &str) -> String {
    let out = text.replace(
        "inertia_coefficient = 0.0",
        "inertia_coefficient = 2.0\nwave_height = 6.0\nwave_period = 10.0\ndirection = 90.0",
    );
    assert_ne!(out, text);
    out
}

/// The same waves without the current.
fn waves(text: &str) -> String {
    let out = waves_and_current(text).replace("current_surface = 1.0\ncurrent_mudline = 0.2\n", "");
    assert!(!out.contains("current_surface"));
    out
}

#[test]
fn the_riser_in_a_current_converges_at_the_schemes_orders() {
    let reference = reference(&current);
    let (e4, o4) = orders(&current, reference, "hermite4", &[32, 48, 64]);
    let (e6, o6) = orders(&current, reference, "hermite6", &[32, 48, 64]);
    println!("current: hermite4 errors {} orders {o4:.2?}", sci(&e4));
    println!("current: hermite6 errors {} orders {o6:.2?}", sci(&e6));
    assert!(o4.iter().all(|&o| o > 3.7), "hermite4 orders {o4:?}");
    assert!(o6.iter().all(|&o| o > 5.0), "hermite6 orders {o6:?}");
    // 1e-6 of the span on 32 elements of hermite6.
    assert!(e6[0] < 1e-4, "hermite6 on 32 elements: {:e} m", e6[0]);
}

#[test]
fn the_riser_in_waves_converges_at_the_schemes_orders() {
    for (name, edit) in [
        (
            "waves and current",
            &waves_and_current as &dyn Fn(&str) -> String,
        ),
        ("waves", &waves),
    ] {
        let reference = reference(edit);
        let (e4, o4) = orders(edit, reference, "hermite4", &[48, 64, 96]);
        let (e6, o6) = orders(edit, reference, "hermite6", &[48, 64, 96]);
        println!("{name}: hermite4 errors {} orders {o4:.2?}", sci(&e4));
        println!("{name}: hermite6 errors {} orders {o6:.2?}", sci(&e6));
        assert!(
            o4.iter().all(|&o| o > 3.7),
            "{name}: hermite4 orders {o4:?}"
        );
        assert!(
            o6.iter().all(|&o| o > 5.0),
            "{name}: hermite6 orders {o6:?}"
        );
    }
}

/// A tabulated current enters the Hermite kernels as its linear piece at
/// each element's midpoint depth: a two-point table of the riser's own
/// linear profile gives the linear profile's answer (to rounding), and a
/// table that differs from it (a uniform 1 m/s down to half depth) a
/// different one.
#[test]
fn a_current_table_of_the_linear_profile_gives_its_answer() {
    let tabulated = |text: &str| {
        let out = text.replace(
            "current_surface = 1.0\ncurrent_mudline = 0.2\n",
            "current_table = { depth = [0.0, 110.0], speed = [1.0, 0.2] }\n",
        );
        assert_ne!(out, text);
        out
    };
    for scheme in ["hermite4", "hermite6"] {
        let linear = quarters(&meshed(&current, scheme, 64));
        let table = quarters(&meshed(&tabulated, scheme, 64));
        let d = distance(linear, table);
        println!("{scheme}: table against linear profile {d:.3e} m");
        assert!(d < 1e-9, "{scheme}: {d:e} m");
        let kinked = |text: &str| {
            tabulated(text).replace(
                "[0.0, 110.0], speed = [1.0, 0.2]",
                "[0.0, 55.0, 110.0], speed = [1.0, 1.0, 0.2]",
            )
        };
        let other = distance(linear, quarters(&meshed(&kinked, scheme, 64)));
        assert!(
            other > 1e-2,
            "{scheme}: the kinked table moves the riser {other:e} m"
        );
    }
}
