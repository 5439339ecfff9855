//! Solves per second in a warm-started sweep: the landing-string proxy's
//! bottom offset stepped by 0.1 m, each solve plain Newton from the previous
//! solution, one `Newton` (one symbolic LU) for the whole sweep. Run:
//! `cargo bench --bench sweep`.

use criterion::{
    BenchmarkId, Criterion, SamplingMode, Throughput, criterion_group, criterion_main,
};
use spanrod::kernels::Generated;
use spanrod_cli::bench::timing;
use std::time::Duration;

const STEPS: usize = 20;

fn sweep(c: &mut Criterion) {
    let mut g = c.benchmark_group("sweep/landing_string");
    g.sampling_mode(SamplingMode::Flat)
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .throughput(Throughput::Elements(STEPS as u64));
    for n in [40, 160, 640, 2560] {
        g.bench_function(BenchmarkId::from_parameter(n), |b| {
            // Only the sweep is timed, not the first (load-path) solve it starts from.
            b.iter_custom(|iters| {
                (0..iters)
                    .map(|_| {
                        let (rate, _) =
                            timing::sweep(n, &Generated, STEPS).expect("sweep converges");
                        Duration::from_secs_f64(STEPS as f64 / rate)
                    })
                    .sum()
            })
        });
    }
    g.finish();
}

criterion_group!(benches, sweep);
criterion_main!(benches);
