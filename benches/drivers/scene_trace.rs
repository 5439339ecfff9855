//! Where a cold solve's Newton iterations go: one scene solved once as
//! `spanrod solve` runs it (the start strategy, the load path, the
//! correction), then its load path's accepted load factors, the step counts
//! and one line per Newton iteration: the load factor of its step, the
//! scaled residual before it, the scaled step and the line search's factor
//! (0 on the line of a point that met its tolerance, which ends a step).
//!
//! `cargo run --release --example scene_trace -- SCENE`

use spanrod::Options;
use spanrod::scene::Scene;

fn main() -> Result<(), String> {
    let path = std::env::args().nth(1).ok_or("usage: scene_trace SCENE")?;
    let text = std::fs::read_to_string(&path).map_err(|e| format!("{path}: {e}"))?;
    let scene = Scene::from_toml_str(&text).map_err(|e| format!("{path}: {e}"))?;
    let solved = scene
        .solve(Options::default())
        .map_err(|e| format!("{path}: {e}"))?;
    let r = &solved.solution().report;
    println!("path (load factors accepted) {:?}", r.path);
    println!(
        "iterations {}, continuation steps {}, rejected {} (crossing {}, jump {}, survey {}), \
         arclength from {:?}, factorisations {}",
        r.iterations.len(),
        r.continuation_steps,
        r.rejected_steps,
        r.crossing_rejections,
        r.jump_rejections,
        r.survey_rejections,
        r.arclength_from,
        r.factorizations
    );
    println!("lambda residual step damping");
    for it in &r.iterations {
        println!(
            "{:.9} {:.3e} {:.3e} {}",
            it.lambda, it.residual, it.step, it.damping
        );
    }
    Ok(())
}
