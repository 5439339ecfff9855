//! Newton iterations of the landing string (the `spanrod bench` kernel-share
//! scene, about 640 elements, banded LU, one thread) at its solution, for a
//! profiler: the phases' shares of samples come from one process at one
//! time, so they move less with the machine's phase than wall times of two
//! runs do (`benches/README.md`, "The kernel share by the profiler").
//!
//! `cargo run --release --example landing_string_iterations -- [ITERATIONS]`
//! (default 2000), or under `perf record` the built binary
//! `target/release/examples/landing_string_iterations`.

use rodcore::assembly::System;
use rodcore::newton::{Newton, Options};
use spanrod::kernels::Generated;
use spanrod_cli::bench::{scenes, timing};
use std::process::ExitCode;
use std::time::Instant;

fn main() -> ExitCode {
    let iterations = match std::env::args().nth(1).map(|s| s.parse::<usize>()) {
        None => 2000,
        Some(Ok(n)) if n > 0 => n,
        Some(_) => {
            eprintln!("ITERATIONS: expected a positive integer");
            return ExitCode::FAILURE;
        }
    };
    let run = || -> Result<f64, String> {
        let scene = scenes::landing_string_scene(640)?;
        let x = timing::converge(&scene, &Generated).map_err(|e| e.to_string())?;
        let mut system = System::new(scene.model.clone(), &Generated);
        let options = Options::default();
        let mut newton = Newton::new(&mut system, options).map_err(|e| e.to_string())?;
        let start = Instant::now();
        for _ in 0..iterations {
            let r = newton.iteration(&x, 1.0).map_err(|e| format!("{e:?}"))?;
            std::hint::black_box(r);
        }
        Ok(start.elapsed().as_secs_f64() / iterations as f64)
    };
    match run() {
        Ok(t) => {
            println!(
                "landing string, one Newton iteration at its solution: {t:.3e} s (mean of {iterations})"
            );
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("landing string: {e}");
            ExitCode::FAILURE
        }
    }
}
