//! One scene solved again and again in one process, cold each time (the
//! model built from the scene, the start strategy, the load path and the
//! analysis, as `spanrod solve` runs them): the median wall time and the
//! iterations, for a profiler to attach to (`perf record`).
//!
//! `cargo run --release --example scene_repeat -- SCENE [REPETITIONS]`

use spanrod::Options;
use spanrod::scene::Scene;
use std::time::Instant;

fn main() -> Result<(), String> {
    let mut args = std::env::args().skip(1);
    let path = args
        .next()
        .ok_or("usage: scene_repeat SCENE [REPETITIONS]")?;
    let count: usize = match args.next() {
        Some(n) => n.parse().map_err(|e| format!("REPETITIONS {n:?}: {e}"))?,
        None => 1001,
    };
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
    let scene = Scene::from_toml_str(&text).map_err(|e| format!("{path}: {e}"))?;
    let mut times = Vec::with_capacity(count);
    let mut iterations = 0;
    for _ in 0..count {
        let t0 = Instant::now();
        let solved = scene.solve(Options::default()).map_err(|e| e.to_string())?;
        times.push(t0.elapsed().as_secs_f64());
        iterations = solved.solution().report.iterations.len();
    }
    times.sort_by(f64::total_cmp);
    println!(
        "{path}: median {:.3e} s over {count} cold solves, {iterations} iterations",
        times[count / 2]
    );
    Ok(())
}
