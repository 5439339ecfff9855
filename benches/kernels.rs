//! Per element: residual + Jacobian (and residual alone), generated kernels
//! against the num-dual reference with fixed-size duals, for the bare rod, for
//! each effect and for every fused Hermite element (`hermite4*`, `hermite6*`);
//! and the generated lane copies (four different elements a call) where a
//! kernel has them. Run: `cargo bench --bench kernels` (a filter such as `hermite6` narrows it).

use criterion::{Criterion, criterion_group, criterion_main};
use rodcore::kernel::{ElementTerm, EndRow, KernelSet};
use rodcore::reference::Reference;
use spanrod::kernels::Generated;
use spanrod_cli::check::{self, Rng, Special};
use std::hint::black_box;

fn elements(c: &mut Criterion) {
    let mut rng = Rng::new(1);
    let simd = rodcore::kernel::Simd::detect();
    for term in ElementTerm::ALL {
        let (x, p) = check::element_state(&mut rng, term, Special::None);
        let mut g = c.benchmark_group(format!("element/{}", term.name()));
        for set in [&Generated as &dyn KernelSet, &Reference] {
            let k = set.element(term);
            let mut res = [0.0; 14];
            let mut block = [0.0; 392];
            // The Jacobian as the assembly asks for it: added into the dense block.
            g.bench_function(format!("{}/residual+jacobian", set.name()), |b| {
                b.iter(|| (k.add_block)(simd, black_box(&x), black_box(&p), &mut res, &mut block))
            });
            g.bench_function(format!("{}/residual", set.name()), |b| {
                b.iter(|| (k.residual)(black_box(&x), black_box(&p), &mut res))
            });
        }
        let k = Generated.element(term);
        if let Some(lanes) = k.set_block_lanes.or(k.add_block_lanes) {
            use rodcore::kernel::LANES;
            let states: Vec<_> = (0..LANES)
                .map(|_| check::element_state(&mut rng, term, Special::None))
                .collect();
            let xs: [&[f64; 28]; LANES] = std::array::from_fn(|l| &states[l].0);
            let ps: [&[f64]; LANES] = std::array::from_fn(|l| &states[l].1[..]);
            let mut res = [[0.0; 14]; LANES];
            let mut blocks = [[0.0; 392]; LANES];
            // Four elements per iteration: divide the time by four to compare.
            g.bench_function("generated/residual+jacobian, four lanes", |b| {
                b.iter(|| {
                    let [b0, b1, b2, b3] = &mut blocks;
                    lanes(
                        simd,
                        black_box(xs),
                        black_box(ps),
                        &mut res,
                        [b0, b1, b2, b3],
                    )
                })
            });
        }
        g.finish();
    }
}

fn end_rows(c: &mut Criterion) {
    let mut rng = Rng::new(2);
    for row in [EndRow::Rotation, EndRow::Moment, EndRow::SpringRotation] {
        let (x, p) = check::end_state(&mut rng, row, Special::None);
        let mut g = c.benchmark_group(format!("end/{}", row.name()));
        for set in [&Generated as &dyn KernelSet, &Reference] {
            let k = set.end_row(row);
            let mut jac = vec![0.0; k.pattern.len()];
            g.bench_function(format!("{}/residual+jacobian", set.name()), |b| {
                b.iter(|| (k.eval)(black_box(&x), black_box(&p), &mut jac))
            });
        }
        g.finish();
    }
}

criterion_group!(benches, elements, end_rows);
criterion_main!(benches);
