//! The cost of each effect per element per Newton iteration: the time to
//! evaluate the residual and the exact Jacobian of a rod of 400 elements with
//! the bare rod only, and with each effect added on its own (what a scene that
//! names the effect assembles; an absent effect has no block at all).
//!
//! `cargo run --release --example effect_cost`

use rodcore::assembly::System;
use rodcore::effects::{Effect, Hydro};
use rodcore::ends::LoadFrame;
use rodcore::model::Model;
use rodcore::start;
use spanrod::kernels::Generated;
use spanrod::scene::Scene;
use std::time::Instant;

const BASE: &str = r#"
[rod]
length = 400.0
elements = 400
[section]
bending_stiffness = 1e6
torsional_stiffness = 8e5
[ends.p0]
preset = "clamped"
tangent = [0, 0, -1]
position = [0, 0, 10]
[ends.pl]
preset = "free"
"#;

fn hydro(current: f64, wave: f64) -> Hydro {
    Hydro {
        rho: 1025.0,
        drag_coefficient: 1.2,
        inertia_coefficient: 2.0,
        diameter: 0.17,
        current_surface: current,
        current_mudline: 0.1 * current,
        current_table: None,
        superposition: Default::default(),
        current_direction: [1.0, 0.0, 0.0],
        depth: 1000.0,
        still_water_z: 0.0,
        wave_height: wave,
        wave_period: 8.0,
        wavenumber: 0.063,
        wave_direction: [1.0, 0.0],
        phase: 0.3,
    }
}

/// Seconds per evaluation (residual and Jacobian) of the whole system.
fn time(effects: Vec<Effect>) -> (f64, usize) {
    let scene = Scene::from_toml_str(BASE).unwrap();
    let model = Model::new(scene.rod.clone(), scene.ends.clone(), effects).unwrap();
    let (mut x, _) = start::strategy(&model);
    // A gently bent state, so that no term sits at a special point.
    for i in 0..model.layout().nodes() {
        let o = model.layout().node_offset(i);
        x[o] += 1e-3 * (i as f64).sin();
        x[o + 1] += 1e-3 * (i as f64).cos();
    }
    let mut system = System::new(model, &Generated);
    let n = system.unknowns();
    let mut res = vec![0.0; n];
    let mut vals = vec![0.0; system.nnz()];
    let reps = 400;
    let mut best = f64::INFINITY;
    for _ in 0..9 {
        let t0 = Instant::now();
        for _ in 0..reps {
            system.evaluate(&x, 1.0, &mut res, Some(&mut vals));
        }
        best = best.min(t0.elapsed().as_secs_f64() / reps as f64);
    }
    (best, system.model().rod().elements())
}

fn main() {
    let cases: Vec<(&str, Vec<Effect>)> = vec![
        ("bare rod", vec![]),
        (
            "weight",
            vec![Effect::Weight {
                per_length: [0.0, 0.0, -500.0],
            }],
        ),
        (
            "intrinsic_curvature",
            vec![Effect::IntrinsicCurvature {
                curvature: [0.0, 0.01, 0.0],
            }],
        ),
        (
            "extensible",
            vec![Effect::Extensible {
                axial_stiffness: 1e9,
            }],
        ),
        (
            "distributed_moment",
            vec![Effect::DistributedMoment {
                per_length: [1.0, 0.0, 0.0],
                frame: LoadFrame::Dead,
            }],
        ),
        ("hydro (current only)", vec![Effect::Hydro(hydro(1.0, 0.0))]),
        ("hydro (waves only)", vec![Effect::Hydro(hydro(0.0, 3.5))]),
        (
            "hydro (current and waves)",
            vec![Effect::Hydro(hydro(1.0, 3.5))],
        ),
    ];
    // The bare rod timed first and last (the machine may be shared): the
    // smaller is the baseline.
    let (bare_first, n) = time(vec![]);
    let mut rows = vec![];
    for (name, effects) in cases {
        rows.push((name, time(effects).0));
    }
    let bare = bare_first.min(time(vec![]).0);
    println!(
        "cost per element per iteration (residual + exact Jacobian), {n} elements, best of 9 x 400"
    );
    println!(
        "{:<28} {:>12} {:>14}",
        "scene", "ns/element", "effect alone"
    );
    for (name, t) in rows {
        let t = if name == "bare rod" { bare } else { t };
        let per = t / n as f64 * 1e9;
        let extra = (t - bare) / n as f64 * 1e9;
        if name == "bare rod" {
            println!("{name:<28} {per:>12.1} {:>14}", "-");
        } else {
            println!("{name:<28} {per:>12.1} {extra:>14.1}");
        }
    }
}
