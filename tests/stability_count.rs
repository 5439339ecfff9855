//! The stability count says when it cannot vouch for an answer because the
//! compression along the load path packs critical points closer than the
//! path's points whose signs of `det J` it compares
//! (`rodcore::newton::HALF_WAVE_RESOLUTION`, `docs/solver.md`, "What the
//! count assumes and what it misses").
//!
//! The case: the guide's cantilever (`examples/cantilever.toml`, clamped
//! along +X, weight and a tip force down) with its stiffnesses cut to
//! 1e-6 N m². The load path from the clamp fails; the start from the free
//! end stands the rod up on its clamp and the path carries it, upright, to
//! full load: an equilibrium with 7 N of compression in a rod whose Euler
//! load is 2.5e-8 N. Before, its stability read `stable` (the sign of
//! `det J` at points 1/16 of the load apart cannot see the thousands of
//! crossings inside the first).

use rodcore::newton::{HALF_WAVE_RESOLUTION, Stability, Undetermined};
use spanrod::Options;
use spanrod::scene::Scene;

const CANTILEVER: &str = include_str!("../examples/cantilever.toml");

fn cantilever(stiffness: f64) -> Scene {
    let text = CANTILEVER
        .replace(
            "bending_stiffness = 100.0",
            &format!("bending_stiffness = {stiffness:e}"),
        )
        .replace(
            "torsional_stiffness = 80.0",
            &format!("torsional_stiffness = {stiffness:e}"),
        );
    assert_ne!(text, CANTILEVER);
    Scene::from_toml_str(&text).unwrap()
}

#[test]
fn an_upright_rod_far_more_flexible_than_its_weight_is_not_called_stable() {
    let solved = cantilever(1e-6).solve(Options::default()).unwrap();
    let s = solved.solution();
    let tip = s.nodes().last().unwrap().r;
    // Upright above its clamp, not hanging below it.
    assert!(tip[2] > 9.9, "tip {tip:?}");
    match s.report.stability {
        Stability::Undetermined(Undetermined::CrossingsUnresolved { half_waves }) => {
            assert!(half_waves >= 1000, "{half_waves}");
        }
        other => panic!(
            "stability {other:?} (half-wave rise {})",
            s.report.half_wave_rise
        ),
    }
}

#[test]
fn a_hanging_flexible_rod_keeps_its_verdict() {
    for stiffness in [1e-3, 1.0, 100.0] {
        let solved = cantilever(stiffness).solve(Options::default()).unwrap();
        let s = solved.solution();
        let tip = s.nodes().last().unwrap().r;
        assert!(tip[2] < -1.0, "EI {stiffness}: tip {tip:?}");
        assert_eq!(s.report.stability, Stability::Stable, "EI {stiffness}");
        assert!(
            s.report.half_wave_rise < HALF_WAVE_RESOLUTION,
            "EI {stiffness}: {}",
            s.report.half_wave_rise
        );
    }
}
