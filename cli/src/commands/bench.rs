//! `spanrod bench`: kernels, Newton iterations and sweeps timed in one process.

use spanrod_cli::bench::contact::{ContactCost, ContactRun};
use spanrod_cli::bench::overhead::OverheadCost;
use spanrod_cli::bench::sector::SectorCost;
use spanrod_cli::bench::stability::StabilityCost;
use spanrod_cli::bench::{self, Report};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// A short run (within 60 s on 2 cores): fewer repetitions, smaller full solves.
    #[arg(long)]
    quick: bool,
    /// Also write the report as JSON to this file.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// Only one part of the run (its lines, and its object as the JSON).
    #[arg(long, value_enum, value_name = "PART")]
    only: Option<Part>,
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum Part {
    /// What the stability count costs: the bookkeeping per Newton
    /// iteration, and `spanrod buckle` against one `solve`.
    Stability,
    /// What seabed contact costs: a 1 km mooring line solved with and
    /// without its seabed, times, iterations and their ratio.
    Contact,
    /// What a solve costs beyond its iterations (a reused solver and a new
    /// one), the riser's iteration against the cantilever's, and the peak
    /// memory of a large solve per element against the band.
    Overhead,
    /// What the eigenvalue-pair test of sections with `A = B` costs: cold
    /// solves with `A = B` against `A` nudged by 1e-8, the plan and one
    /// sector determinant timed apart.
    Sector,
}

fn print_sector(c: &SectorCost) {
    outln!(
        "the pair test of A = B (cold `solve`, median): A = B against A nudged by {:e} (no test); overhead = iso / nudged - 1; plan = SectorPlan::new, det = one sector determinant at the solution, first = a new plan's first (it derives the blocks), eval = the evaluation a determinant makes:",
        c.nudge
    );
    outln!(
        "  {:<14} {:>4} {:>12} {:>12} {:>9} {:>9} {:>9} {:>12} {:>12} {:>12} {:>12}",
        "scene",
        "n",
        "A = B s",
        "nudged s",
        "overhead",
        "its/fact",
        "its/fact",
        "plan s",
        "det s",
        "first s",
        "eval s"
    );
    let opt = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.3e}"));
    for r in &c.runs {
        outln!(
            "  {:<14} {:>4} {:>12.3e} {:>12.3e} {:>8.1}% {:>9} {:>9} {:>12.3e} {:>12} {:>12} {:>12.3e}",
            r.scene,
            r.elements,
            r.isotropic_seconds,
            r.nudged_seconds,
            100.0 * r.overhead,
            format!("{}/{}", r.isotropic_iterations, r.isotropic_factorizations),
            format!("{}/{}", r.nudged_iterations, r.nudged_factorizations),
            r.plan_seconds,
            opt(r.determinant_seconds),
            opt(r.first_determinant_seconds),
            r.evaluation_seconds
        );
    }
    outln!("total {:.1} s", c.seconds);
}

fn print_overhead(o: &OverheadCost) {
    outln!(
        "per-solve overhead (plain Newton from the converged state, midpoint): solve time less one evaluation factored, median:"
    );
    outln!(
        "  {:<14} {:>4} {:>14} {:>14} {:>14} {:>14} {:>14} {:>14}",
        "scene",
        "n",
        "evaluation s",
        "reused s",
        "reused over s",
        "solve over s",
        "cold s",
        "cold over s"
    );
    for s in &o.solves {
        outln!(
            "  {:<14} {:>4} {:>14.3e} {:>14.3e} {:>14.3e} {:>14.3e} {:>14.3e} {:>14.3e}",
            s.scene,
            s.elements,
            s.evaluation_seconds,
            s.reused_solve_seconds,
            s.reused_overhead_seconds,
            s.solve_only_overhead_seconds,
            s.cold_solve_seconds,
            s.cold_overhead_seconds
        );
    }
    outln!(
        "Newton iteration at the converged state and `solve` (load path), riser against the 3D cantilever, midpoint:"
    );
    outln!(
        "  {:>4} {:>14} {:>14} {:>7} {:>14} {:>14} {:>7} {:>7}",
        "n",
        "riser it s",
        "riser solve s",
        "its",
        "cant. it s",
        "cant. solve s",
        "its",
        "ratio"
    );
    for c in &o.iterations {
        outln!(
            "  {:>4} {:>14.3e} {:>14.3e} {:>7} {:>14.3e} {:>14.3e} {:>7} {:>7.2}",
            c.elements,
            c.riser.iteration_seconds,
            c.riser.solve_seconds,
            c.riser.solve_iterations,
            c.cantilever3d.iteration_seconds,
            c.cantilever3d.solve_seconds,
            c.cantilever3d.solve_iterations,
            c.iteration_ratio
        );
    }
    let m = &o.memory;
    let opt = |v: Option<f64>, p: usize| v.map_or("-".to_string(), |v| format!("{v:.p$}"));
    outln!(
        "peak memory of `solve`, {} on {} elements ({} iterations): {} B per element; band factors {:.0} and unknowns {:.0} doubles per element = {:.0} B; ratio {}",
        m.scene,
        m.elements,
        m.iterations,
        opt(m.peak_bytes_per_element, 0),
        m.band_doubles_per_element,
        m.unknowns_per_element,
        m.band_bytes_per_element,
        opt(m.ratio, 2)
    );
    outln!("total {:.1} s", o.seconds);
}

fn print_contact(c: &ContactCost) {
    outln!(
        "seabed contact (docs/contact.md): a {} m line from an anchor on the seabed ({} m deep) to a fairlead {} m away, {} elements, solved as `spanrod solve` solves it with and without the seabed, alternating, median of {}; ratio = with / without:",
        c.length,
        c.depth,
        c.span,
        c.elements,
        c.repetitions
    );
    outln!(
        "  {:<15} {:>10} {:>10} {:>11} {:>6} {:>6} {:>12} {:>12} {:>10} {:>9} {:>9}  starts",
        "",
        "s",
        "cpu s",
        "its (all)",
        "its",
        "steps",
        "cpu s/it",
        "iteration s",
        "lowest z",
        "laid m",
        "td s m"
    );
    let row = |name: &str, r: &ContactRun| {
        let per = r.cpu_seconds.unwrap_or(r.seconds) / r.iterations_all_starts.max(1) as f64;
        let opt = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.1}"));
        outln!(
            "  {:<15} {:>10.3e} {:>10} {:>11} {:>6} {:>6} {:>12.3e} {:>12.3e} {:>10.2} {:>9} {:>9}  {}",
            name,
            r.seconds,
            r.cpu_seconds
                .map_or("-".to_string(), |v| format!("{v:.3e}")),
            r.iterations_all_starts,
            r.iterations,
            r.load_steps,
            per,
            r.newton_iteration_seconds,
            r.lowest_z,
            opt(r.laid_length),
            opt(r.touchdown_s),
            r.starts.join(" ")
        );
    };
    row("with seabed", &c.with_seabed);
    row("without seabed", &c.without_seabed);
    outln!(
        "  ratio per solve {:.3} (cpu {}), per iteration {:.3}, one Newton iteration at the answer {:.3}",
        c.ratio_per_solve,
        c.ratio_per_solve_cpu
            .map_or("-".to_string(), |v| format!("{v:.3}")),
        c.ratio_per_iteration,
        c.ratio_newton_iteration
    );
}

fn print_stability(s: &StabilityCost) {
    outln!(
        "stability bookkeeping (docs/solver.md, \"Stability\"): the same Newton::solve with and without it (Options::with_stability_tracking(false)), alternating, median s; per iteration = solve s / Newton iterations; ratio = with / without:"
    );
    outln!(
        "  {:<22} {:>6} {:>5} {:>11} {:>6} {:>11} {:>6} {:>9} {:>9} {:>9} {:>11} {:>11} {:>11} {:>9}",
        "scene",
        "n",
        "pair",
        "with s/it",
        "its",
        "without",
        "its",
        "ratio/it",
        "cpu",
        "ratio",
        "sector s",
        "axisym",
        "iteration s",
        "dr m"
    );
    for b in &s.bookkeeping {
        outln!(
            "  {:<22} {:>6} {:>5} {:>11.3e} {:>6} {:>11.3e} {:>6} {:>9.3} {:>9} {:>9.3} {:>11} {:>11} {:>11.3e} {:>9.1e}",
            b.scene,
            b.elements,
            if b.sector { "yes" } else { "no" },
            b.tracked.seconds_per_iteration,
            b.tracked.iterations,
            b.untracked.seconds_per_iteration,
            b.untracked.iterations,
            b.ratio_per_iteration,
            b.ratio_per_iteration_cpu
                .map(|r| format!("{r:.3}"))
                .unwrap_or_else(|| "-".into()),
            b.ratio_per_solve,
            b.sector_seconds_per_point
                .map(|f| format!("{f:.3e}"))
                .unwrap_or_else(|| "-".into()),
            match b.axisymmetric {
                Some(true) => "yes",
                Some(false) => "no",
                None => "-",
            },
            b.newton_iteration_seconds,
            b.position_difference
        );
    }
    outln!(
        "  (with, without: wall s per iteration, its: Newton iterations; cpu: ratio/it on the CPU; ratio: of the whole solves; pair: every section with A = B, the lateral sector is looked at; sector s: one look at the solution on the CPU (the straightness test, and where the state is axisymmetric the sector's determinant); axisym: the solution is axisymmetric; iteration s: one Newton iteration there; dr: the largest difference of a node's position between the two answers)"
    );
    outln!(
        "  worst ratio per iteration {:.3} (on the CPU where the OS says; goal below 1.05)",
        s.worst_ratio_per_iteration
    );
    let c = &s.critical_load;
    outln!(
        "critical loads, {} n = {}, up to {} times its loads, {} mode: buckle {:.3e} s ({} critical loads, {} path iterations), one solve {:.3e} s ({} iterations), buckle / solve {:.1}",
        c.scene,
        c.elements,
        c.up_to,
        c.modes,
        c.buckle_seconds,
        c.critical_loads,
        c.buckle_path_iterations,
        c.solve_seconds,
        c.solve_iterations,
        c.ratio
    );
}

fn print(r: &Report) {
    outln!(
        "spanrod bench{}: times in seconds (s), ratios dimensionless",
        if r.quick { " --quick" } else { "" }
    );
    outln!();
    outln!("element kernels, residual + Jacobian, reference (fixed-size num-dual) / generated:");
    outln!(
        "  {:<24} {:>12} {:>12} {:>8} {:>12} {:>8}",
        "term",
        "generated s",
        "reference s",
        "ratio",
        "4 lanes s",
        "gain"
    );
    for (name, e) in &r.element_seconds {
        let (lanes, gain) = match e.generated_lanes {
            Some(l) => (format!("{l:.3e}"), format!("{:.2}", e.generated / l)),
            None => ("-".to_string(), "-".to_string()),
        };
        outln!(
            "  {:<24} {:>12.3e} {:>12.3e} {:>8.1} {:>12} {:>8}",
            name,
            e.generated,
            e.reference,
            e.reference / e.generated,
            lanes,
            gain
        );
    }
    outln!(
        "  (4 lanes s: the lane copy, per element, four elements a call; gain: generated s over it)"
    );
    outln!(
        "  element_speedup (bare rod): {:.1}; residual alone: {:.1}",
        r.element_speedup,
        r.element_residual_speedup
    );
    outln!();
    outln!(
        "full solve, helix n = {}: generated {:.3e} s, reference {:.3e} s, solve_speedup {:.1}",
        r.solve_elements,
        r.solve_seconds_generated,
        r.solve_seconds_reference,
        r.solve_speedup
    );
    outln!(
        "plain Newton, same helix, one driver: faer {:.3e} s, banded {:.3e} s, faer / banded {:.1}",
        r.direct_solve_seconds_faer,
        r.direct_solve_seconds_banded,
        r.direct_solve_speedup_banded
    );
    outln!();
    outln!(
        "one Newton iteration (generated kernels), s; kernels = kernel evaluation + assembly, of which eval = the kernels alone; share = kernels / iteration, the phases timed apart; in Newton = the same share of the iteration as Newton runs it, split from inside:"
    );
    outln!(
        "  {:<20} {:>6} {:>7} {:>11} {:>11} {:>11} {:>11} {:>11} {:>11} {:>7} {:>9}",
        "scene",
        "n",
        "linear",
        "kernels",
        "eval",
        "factor",
        "solve",
        "iteration",
        "symbolic",
        "share",
        "in Newton"
    );
    for s in &r.splits {
        outln!(
            "  {:<20} {:>6} {:>7} {:>11.3e} {:>11.3e} {:>11.3e} {:>11.3e} {:>11.3e} {:>11.3e} {:>7.3} {:>9.3}",
            s.scene,
            s.elements,
            s.linear,
            s.split.kernels,
            s.split.kernel_evaluation,
            s.split.factor,
            s.split.solve,
            s.iteration,
            s.split.symbolic,
            s.split.kernels / s.iteration,
            s.split.kernel_share_in_newton()
        );
    }
    for s in r.splits.iter().filter(|s| s.scene == "helix") {
        outln!(
            "  helix n = {:>6} {:>7}: one iteration as Newton runs it {:.3e} s ({:.3e} s per element){}",
            s.elements,
            s.linear,
            s.split.newton_iteration,
            s.split.newton_iteration / s.elements as f64,
            s.split
                .newton_iteration_cpu
                .map(|c| format!(", on the CPU {c:.3e} s"))
                .unwrap_or_default()
        );
    }
    for (name, f) in [("faer", &r.faer), ("banded", &r.banded)] {
        outln!(
            "  {name}: kernel_share {:.3} (landing string, n = 641; {:.3} inside the iteration as Newton runs it), scaling_exponent {:.3} (helix, n = 640..40960), iteration at n = 40960 {:.3e} s as Newton runs it ({:.3e} s the phases apart), peak memory {}",
            f.kernel_share,
            f.kernel_share_in_newton,
            f.scaling_exponent,
            f.newton_iteration_seconds_at_largest,
            f.iteration_seconds_at_largest,
            f.peak_memory_bytes
                .map(|b| format!("{:.1} MiB", b as f64 / 1048576.0))
                .unwrap_or_else(|| "unavailable".into())
        );
    }
    let d = &r.two_threads;
    for (n, t) in &d.per_element_iteration_seconds {
        outln!(
            "  helix n = {n:>6} threads 2: one iteration as Newton runs it with threads = 2 {:.3e} s ({t:.3e} s per element), {}",
            t * *n as f64,
            match d.threads.get(n) {
                Some(0) | None => "top-down".to_string(),
                Some(k) => format!("two-sided on {k} thread(s)"),
            }
        );
    }
    outln!(
        "  threads 2: scaling_exponent {:.3} (helix, n = 640..40960, wall), iteration at n = 40960 {:.3e} s ({} on the calling thread's CPU; both halves on one thread {:.3e} s), peak memory {}",
        d.scaling_exponent,
        d.newton_iteration_seconds_at_largest,
        d.calling_thread_cpu_seconds_at_largest
            .map(|c| format!("{c:.3e} s"))
            .unwrap_or_else(|| "unavailable".into()),
        d.two_sided_one_thread_seconds_at_largest,
        d.peak_memory_bytes
            .map(|b| format!("{:.1} MiB", b as f64 / 1048576.0))
            .unwrap_or_else(|| "unavailable".into())
    );
    outln!(
        "  numeric factorisation at n = 40960, faer / banded: {:.2}",
        r.factor_speedup_banded
    );
    outln!();
    let f = &r.floor;
    outln!(
        "floor per element per iteration: kernels {:.3e} s + dense band elimination ({:.0} + {:.0} FMA at {:.2e} FMA/s) = {:.3e} s; measured / floor: faer {:.2}, banded {:.2}",
        f.kernel_seconds,
        f.dense_factor_fma,
        f.dense_solve_fma,
        f.fma_per_second,
        f.seconds,
        f.ratio_faer,
        f.ratio_banded
    );
    outln!(
        "sweep (landing-string proxy, n = {}, warm started, symbolic LU reused): {:.1} solves/s, {} Newton iterations",
        r.sweep_elements,
        r.sweep_solves_per_second,
        r.sweep_newton_iterations
    );
    for c in r.cantilever_by_scheme.values() {
        outln!(
            "cantilever P L^2/EI = {} ({} scheme) against scipy's solve_bvp (benches/baseline/), tip error (m) and median solve time (s):",
            c.load,
            c.scheme
        );
        for m in &c.runs {
            outln!(
                "  n = {:>5}: tip error {:.3e} m, {:.3e} s, {} Newton iterations",
                m.elements,
                m.tip_error,
                m.seconds,
                m.iterations
            );
        }
        match (c.elements_needed, c.seconds_needed) {
            (Some(n), Some(t)) => {
                outln!("  tip error < 1e-6 m first at n = {n}: {t:.3e} s");
                if let Some(i) = c.iteration_seconds_needed {
                    outln!("  one Newton iteration of that mesh at its solution: {i:.3e} s");
                }
            }
            _ => outln!("  tip error < 1e-6 m not reached on these meshes"),
        }
    }
    print_stability(&r.stability);
    print_contact(&r.contact);
    outln!(
        "machine probe (28-wide row update, median FMA/s, and relative to this run's fastest probe; below 1: a slower phase of the machine, not of the code):"
    );
    for p in &r.machine_probe {
        outln!(
            "  before {:<20} {:.3e} FMA/s  {:.2}",
            p.before,
            p.fma_per_second,
            p.relative
        );
    }
    outln!("total {:.1} s", r.seconds);
}

pub fn run(args: &Args) -> ExitCode {
    // Open the JSON file first: a bad path is reported before a minute of timing.
    let json = match &args.json {
        Some(path) => match std::fs::File::create(path) {
            Ok(f) => Some((path, f)),
            Err(e) => {
                errln!(
                    "spanrod bench: --json {}: cannot create the file: {e}",
                    path.display()
                );
                return ExitCode::FAILURE;
            }
        },
        None => None,
    };
    // The file was created empty to check the path; a run that fails leaves
    // no file behind, not an empty or partial one.
    let discard = |json: Option<(&std::path::PathBuf, std::fs::File)>| {
        if let Some((path, file)) = json {
            drop(file);
            let _ = std::fs::remove_file(path);
        }
    };
    if let Some(Part::Stability) = args.only {
        let s = match bench::stability::run(args.quick) {
            Ok(s) => s,
            Err(e) => {
                errln!("spanrod bench: {e}");
                discard(json);
                return ExitCode::FAILURE;
            }
        };
        print_stability(&s);
        return match json {
            Some((path, file)) => write_json(&s, path, file, discard),
            None => ExitCode::SUCCESS,
        };
    }
    if let Some(Part::Contact) = args.only {
        let c = match bench::contact::run(args.quick) {
            Ok(c) => c,
            Err(e) => {
                errln!("spanrod bench: {e}");
                discard(json);
                return ExitCode::FAILURE;
            }
        };
        print_contact(&c);
        return match json {
            Some((path, file)) => write_json(&c, path, file, discard),
            None => ExitCode::SUCCESS,
        };
    }
    if let Some(Part::Overhead) = args.only {
        let o = match bench::overhead::run(args.quick) {
            Ok(o) => o,
            Err(e) => {
                errln!("spanrod bench: {e}");
                discard(json);
                return ExitCode::FAILURE;
            }
        };
        print_overhead(&o);
        return match json {
            Some((path, file)) => write_json(&o, path, file, discard),
            None => ExitCode::SUCCESS,
        };
    }
    if let Some(Part::Sector) = args.only {
        let c = match bench::sector::run(args.quick) {
            Ok(c) => c,
            Err(e) => {
                errln!("spanrod bench: {e}");
                discard(json);
                return ExitCode::FAILURE;
            }
        };
        print_sector(&c);
        return match json {
            Some((path, file)) => write_json(&c, path, file, discard),
            None => ExitCode::SUCCESS,
        };
    }
    let report = match bench::run(args.quick) {
        Ok(r) => r,
        Err(e) => {
            errln!("spanrod bench: {e}");
            discard(json);
            return ExitCode::FAILURE;
        }
    };
    print(&report);
    match json {
        Some((path, file)) => write_json(&report, path, file, discard),
        None => ExitCode::SUCCESS,
    }
}

/// Writes `report` as JSON into the created `file`; on failure the file is
/// removed (`discard`).
fn write_json<T: serde::Serialize>(
    report: &T,
    path: &PathBuf,
    mut file: std::fs::File,
    discard: impl Fn(Option<(&PathBuf, std::fs::File)>),
) -> ExitCode {
    let text = match serde_json::to_string_pretty(report) {
        Ok(t) => t,
        Err(e) => {
            errln!("spanrod bench: cannot encode the report: {e}");
            discard(Some((path, file)));
            return ExitCode::FAILURE;
        }
    };
    if let Err(e) = writeln!(file, "{text}") {
        errln!(
            "spanrod bench: --json {}: cannot write the file: {e}",
            path.display()
        );
        discard(Some((path, file)));
        return ExitCode::FAILURE;
    }
    ExitCode::SUCCESS
}
