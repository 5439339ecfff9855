//! Full Newton solves of the helix and of the landing string for
//! n = 10 .. 40960, with the generated and the reference kernels; and the split
//! of one iteration (kernel evaluation + assembly, and the kernels alone; numeric factorisation,
//! triangular solves) with faer's sparse LU and with the block-banded LU, the
//! symbolic analysis of each timed on its own. Run: `cargo bench --bench newton`
//! (`SPANROD_BENCH_MAX_N` caps the meshes, e.g. 2560 for a short run).
//!
//! The landing string is `examples/landing_string.toml` on a uniform mesh of
//! n elements (n + 1: the scene adds a node at the still water line).

use criterion::{BenchmarkId, Criterion, SamplingMode, criterion_group, criterion_main};
use rodcore::assembly::System;
use rodcore::kernel::KernelSet;
use rodcore::newton::Newton;
use rodcore::reference::Reference;
use spanrod::kernels::Generated;
use spanrod_cli::bench::SIZES;
use spanrod_cli::bench::scenes::{self, Scene};
use spanrod_cli::bench::timing::{self, Linear, Solver};
use std::hint::black_box;
use std::time::Duration;

fn max_n() -> usize {
    std::env::var("SPANROD_BENCH_MAX_N")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(usize::MAX)
}

fn scenes(n: usize) -> [Scene; 2] {
    [
        scenes::helix(n),
        scenes::landing_string_scene(n).expect("the landing-string scene"),
    ]
}

fn full_solves(c: &mut Criterion) {
    let mut g = c.benchmark_group("newton/solve");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500));
    for &n in SIZES.iter().filter(|&&n| n <= max_n()) {
        for scene in scenes(n) {
            for set in [&Generated as &dyn KernelSet, &Reference] {
                let id = BenchmarkId::new(format!("{}/{}", scene.name, set.name()), n);
                g.bench_function(id, |b| {
                    b.iter(|| {
                        let mut system = System::new(scene.model.clone(), set);
                        let mut newton = Newton::new(&mut system, scene.options).expect("analysis");
                        black_box(newton.solve(&scene.start).expect("converges"))
                    })
                });
            }
        }
    }
    g.finish();
}

fn iteration_split(c: &mut Criterion) {
    let mut g = c.benchmark_group("newton/iteration");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500));
    for &n in SIZES.iter().filter(|&&n| n <= max_n()) {
        for scene in scenes(n) {
            let x = timing::converge(&scene, &Generated).expect("converges");
            let mut system = System::new(scene.model.clone(), &Generated);
            let nu = system.unknowns();
            let (mut res, mut trial, mut vals) =
                (vec![0.0; nu], vec![0.0; nu], vec![0.0; system.nnz()]);
            let label = |phase: &str| BenchmarkId::new(format!("{}/{phase}", scene.name), n);
            g.bench_function(label("kernels+assembly"), |b| {
                b.iter(|| {
                    system.evaluate(&x, 1.0, &mut res, Some(&mut vals));
                    system.evaluate(&x, 1.0, &mut trial, None);
                })
            });
            g.bench_function(label("kernel-evaluation"), |b| {
                b.iter(|| timing::kernel_evaluation(&system, &Generated, &x, 1))
            });
            system.evaluate(&x, 1.0, &mut res, Some(&mut vals));
            for linear in [Linear::Faer, Linear::Banded] {
                let name = linear.name();
                g.bench_function(label(&format!("{name}/symbolic")), |b| {
                    b.iter(|| black_box(Solver::new(linear, &system).expect("analysis")))
                });
                let mut solver = Solver::new(linear, &system).expect("analysis");
                g.bench_function(label(&format!("{name}/factor")), |b| {
                    b.iter(|| solver.factor(&vals).expect("nonsingular"))
                });
                let mut dx = res.clone();
                g.bench_function(label(&format!("{name}/solve")), |b| {
                    b.iter(|| {
                        dx.copy_from_slice(&res);
                        solver.solve(&mut dx)
                    })
                });
            }
        }
    }
    g.finish();
}

criterion_group!(benches, iteration_split, full_solves);
criterion_main!(benches);
