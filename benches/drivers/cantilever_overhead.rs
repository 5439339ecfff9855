//! Where the time of the scipy-comparison cantilever goes (hermite6, n = 6,
//! `P L² / EI = 5`, `benches/README.md`, "Against scipy's solve_bvp"): the
//! default solve (midpoint load path, then the hermite6 correction) beside the
//! hermite6 load path, the setup of each stage, and the midpoint path with the
//! section's `A = B` (the eigenvalues nearest zero are followed along the path)
//! and with `B = A (1 + 1e-6)` (they are not), the hermite6 correction from
//! the midpoint path's end by itself, medians of 201 repetitions in one
//! process.
//!
//! `cargo run --release --example cantilever_overhead`

use rodcore::assembly::System;
use rodcore::model::Model;
use rodcore::newton::{Newton, Options};
use rodcore::rod::{Rod, Section};
use rodcore::scheme::Scheme;
use rodcore::solution;
use spanrod::kernels::Generated;
use spanrod_cli::bench::scenes;
use std::time::Instant;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn load() -> String {
    std::fs::read_to_string("/proc/loadavg").unwrap_or_default()
}

fn main() -> Result<(), String> {
    println!("load average (/proc/loadavg): {}", load().trim());
    let names = [
        "solve (default: midpoint path, hermite6 correction)",
        "solve_on_own_path (hermite6 load path)",
        "Model::new, midpoint elements",
        "System::new, midpoint",
        "Newton::new, midpoint",
        "System::new, hermite6",
        "Newton::new, hermite6",
        "midpoint load path, A = B (spectrum followed)",
        "midpoint load path, B = A (1 + 1e-6) (not followed)",
        "correction alone: System::new + Newton::new + Newton::correct, hermite6",
    ];
    let mut t = vec![Vec::new(); names.len()];
    let mut time = |k: usize, t0: Instant| t[k].push(t0.elapsed().as_secs_f64());
    for _ in 0..201 {
        let m = scenes::cantilever_scheme(6, 5.0, Scheme::Hermite6)?.model;
        let t0 = Instant::now();
        solution::solve(m.clone(), &Generated, Options::default()).map_err(|e| e.to_string())?;
        time(0, t0);
        let t0 = Instant::now();
        solution::solve_on_own_path(m.clone(), &Generated, Options::default())
            .map_err(|e| e.to_string())?;
        time(1, t0);
        let t0 = Instant::now();
        let mid = Model::new(m.rod().clone(), m.ends().clone(), m.effects().to_vec())
            .map_err(|e| e.to_string())?;
        time(2, t0);
        for (model, k) in [(&mid, 3), (&m, 5)] {
            let t0 = Instant::now();
            let mut system = System::new(model.clone(), &Generated);
            time(k, t0);
            let t0 = Instant::now();
            let newton = Newton::new(&mut system, Options::default()).map_err(|e| e.to_string())?;
            time(k + 1, t0);
            drop(newton);
        }
        let t0 = Instant::now();
        let path = solution::solve(mid.clone(), &Generated, Options::default())
            .map_err(|e| e.to_string())?;
        time(7, t0);
        let t0 = Instant::now();
        let mut system = System::new(m.clone(), &Generated);
        let options = solution::direct().with_max_iterations(solution::CORRECTION_ITERATIONS);
        let mut newton = Newton::new(&mut system, options).map_err(|e| e.to_string())?;
        newton.correct(&path.x).map_err(|e| e.to_string())?;
        time(9, t0);
        drop(newton);
        let section = Section {
            a: 1.0,
            b: 1.0 + 1e-6,
            c: 1.0,
        };
        let rod = Rod::uniform(1.0, 6, section).map_err(|e| e.to_string())?;
        let other =
            Model::new(rod, m.ends().clone(), m.effects().to_vec()).map_err(|e| e.to_string())?;
        let t0 = Instant::now();
        solution::solve(other, &Generated, Options::default()).map_err(|e| e.to_string())?;
        time(8, t0);
    }
    for (k, name) in names.iter().enumerate() {
        println!("{:.3e} s  {name}", median(&mut t[k]));
    }
    println!("load average (/proc/loadavg): {}", load().trim());
    Ok(())
}
