//! `spanrod kernels`: the generated kernels against the num-dual reference.

use rodcore::kernel::{ElementTerm, EndRow, KernelSet};
use rodcore::reference::Reference;
use spanrod::kernels::Generated;
use spanrod_cli::check::{self, FD_RTOL, RTOL, Rng, Special};
use std::hint::black_box;
use std::process::ExitCode;
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// Random states per kernel.
    #[arg(long, default_value_t = 1000)]
    states: usize,
    /// States per special kind (q = q_ref, q = -q_ref, zero curvature, still water).
    #[arg(long, default_value_t = 50)]
    special: usize,
    /// Seed of the state generator.
    #[arg(long, default_value_t = 2026)]
    seed: u64,
}

/// Median time of one call, in nanoseconds, over `reps` batches.
fn time_ns(mut f: impl FnMut(), batch: usize, reps: usize) -> f64 {
    let mut t: Vec<f64> = (0..reps)
        .map(|_| {
            let start = Instant::now();
            for _ in 0..batch {
                f();
            }
            start.elapsed().as_secs_f64() * 1e9 / batch as f64
        })
        .collect();
    t.sort_by(f64::total_cmp);
    t[t.len() / 2]
}

pub fn run(args: &Args) -> ExitCode {
    let (gen_set, ref_set) = (Generated, Reference);
    let start = Instant::now();
    let reports = check::check_all(&gen_set, &ref_set, args.seed, args.states, args.special, 20);
    let elapsed = start.elapsed().as_secs_f64();
    outln!("spanrod kernels: generated kernels against the num-dual reference (fixed-size duals)");
    outln!(
        "{} random states per kernel (seed {}), {} per special kind ({}), finite differences at 20 states",
        args.states,
        args.seed,
        args.special,
        Special::ALL[1..]
            .iter()
            .map(|s| s.name())
            .collect::<Vec<_>>()
            .join(", ")
    );
    outln!(
        "discrepancies are |a - b| / (|b| + row scale); pass: <= {RTOL:e} (reference), <= {FD_RTOL:e} (finite differences)"
    );
    outln!();
    outln!(
        "{:<26} {:>6} {:>5} {:>11} {:>11} {:>8} {:>10} {:>10} {:>10} {:>10} {:>7}  result",
        "kernel",
        "states",
        "nnz",
        "residual",
        "jacobian",
        "outside",
        "fd gen",
        "fd ref",
        "gen ns",
        "ref ns",
        "ratio"
    );
    let mut rng = Rng::new(args.seed ^ 0x5EED);
    let mut failures = 0;
    for (i, r) in reports.iter().enumerate() {
        // Time residual + Jacobian at one random state of this kernel.
        let (tg, tr) = if i < ElementTerm::ALL.len() {
            let term = ElementTerm::ALL[i];
            let (x, p) = check::element_state(&mut rng, term, Special::None);
            let (kg, kr) = (gen_set.element(term), ref_set.element(term));
            let (mut res, mut jg, mut jr) = (
                [0.0; 14],
                vec![0.0; kg.pattern.len()],
                vec![0.0; kr.pattern.len()],
            );
            let tg = time_ns(
                || (kg.eval)(black_box(&x), black_box(&p), &mut res, &mut jg),
                2000,
                7,
            );
            let tr = time_ns(
                || (kr.eval)(black_box(&x), black_box(&p), &mut res, &mut jr),
                200,
                7,
            );
            (tg, tr)
        } else {
            let row = EndRow::ALL[i - ElementTerm::ALL.len()];
            let (x, p) = check::end_state(&mut rng, row, Special::None);
            let (kg, kr) = (gen_set.end_row(row), ref_set.end_row(row));
            let (mut jg, mut jr) = (vec![0.0; kg.pattern.len()], vec![0.0; kr.pattern.len()]);
            let tg = time_ns(
                || _ = black_box((kg.eval)(black_box(&x), black_box(&p), &mut jg)),
                5000,
                7,
            );
            let tr = time_ns(
                || _ = black_box((kr.eval)(black_box(&x), black_box(&p), &mut jr)),
                1000,
                7,
            );
            (tg, tr)
        };
        let ok = r.versus_reference.passes(RTOL) && r.fd_first <= FD_RTOL && r.fd_second <= FD_RTOL;
        if !ok {
            failures += 1;
        }
        outln!(
            "{:<26} {:>6} {:>5} {:>11.2e} {:>11.2e} {:>8} {:>10.1e} {:>10.1e} {:>10.1} {:>10.1} {:>7.1}  {}",
            r.name,
            r.states,
            r.nnz,
            r.versus_reference.residual,
            r.versus_reference.jacobian,
            r.versus_reference.outside_pattern,
            r.fd_first,
            r.fd_second,
            tg,
            tr,
            tr / tg,
            if ok { "ok" } else { "FAIL" }
        );
    }
    outln!();
    outln!(
        "checked {} kernels in {elapsed:.2} s; {failures} failed",
        reports.len()
    );
    if failures == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
