//! `spanrod bench`: a short, single-process version of the criterion benches
//! (`benches/`), with every ratio measured side by side in the same run.
//! Times are seconds (s), memory bytes, ratios dimensionless.

pub mod cantilever;
pub mod contact;
pub mod overhead;
pub mod scenes;
pub mod sector;
pub mod stability;
pub mod timing;

use rodcore::assembly::System;
use rodcore::kernel::ElementTerm;
use rodcore::newton::banded::BandedSolver;
use rodcore::newton::{Elimination, Options};
use rodcore::reference::Reference;
use rodcore::scheme::Scheme;
use serde::Serialize;
use spanrod::kernels::Generated;
use std::collections::BTreeMap;
use std::hint::black_box;
use std::time::Instant;
use timing::{Linear, Split};

/// The mesh sizes of the Newton benchmarks.
pub const SIZES: [usize; 7] = [10, 40, 160, 640, 2560, 10240, 40960];
/// Mesh of the kernel-share and solve-speedup figures.
pub const SHARE_ELEMENTS: usize = 640;

/// Element kernel times, seconds per call.
#[derive(Clone, Debug, Serialize)]
pub struct ElementTimes {
    pub generated: f64,
    pub reference: f64,
    pub generated_residual: f64,
    pub reference_residual: f64,
    /// Per element, the generated lane copy (four elements per call), where
    /// the kernel has one: what the assembly runs for four elements of one kind.
    pub generated_lanes: Option<f64>,
    /// The same for the residual alone (`residual_lanes`).
    pub generated_residual_lanes: Option<f64>,
}

/// One measured iteration split.
#[derive(Clone, Debug, Serialize)]
pub struct SplitRecord {
    pub scene: &'static str,
    pub elements: usize,
    pub linear: &'static str,
    #[serde(flatten)]
    pub split: Split,
    pub iteration: f64,
}

/// Figures for one linear solver.
#[derive(Clone, Debug, Serialize)]
pub struct LinearFigures {
    pub kernel_share: f64,
    /// The same fraction of the iteration as `Newton` runs it, split from
    /// inside ([`Split::kernel_share_in_newton`]).
    pub kernel_share_in_newton: f64,
    pub scaling_exponent: f64,
    pub per_element_iteration_seconds: BTreeMap<usize, f64>,
    /// VmHWM (bytes) of the process after the largest mesh, reset before it.
    pub peak_memory_bytes: Option<u64>,
    /// Sum of the phases timed apart (kernels, factor, solve) at the largest mesh.
    pub iteration_seconds_at_largest: f64,
    /// One iteration timed as `Newton` runs it, at the largest mesh.
    pub newton_iteration_seconds_at_largest: f64,
    /// The same iteration, time on the CPU (excludes time the thread waited
    /// for a CPU on the shared machine), where the OS reports it.
    pub newton_iteration_cpu_seconds_at_largest: Option<f64>,
}

/// One iteration as `Newton` runs it with two threads (`Options { threads:
/// 2, .. }`, not the default: the banded LU, two-sided from
/// `rodcore::newton::TWO_SIDED_MIN_ELEMENTS` elements, top-down below), helix.
#[derive(Clone, Debug, Serialize)]
pub struct TwoThreads {
    /// Threads of the two-sided elimination keyed by n (0: top-down).
    pub threads: BTreeMap<usize, usize>,
    pub scaling_exponent: f64,
    pub per_element_iteration_seconds: BTreeMap<usize, f64>,
    /// Wall seconds of one iteration at the largest mesh.
    pub newton_iteration_seconds_at_largest: f64,
    /// The calling thread's time on the CPU in that iteration: its half and
    /// the serial parts, what the wall time would be if the helper thread
    /// always had a CPU of its own and memory were not shared.
    pub calling_thread_cpu_seconds_at_largest: Option<f64>,
    /// The same two-sided elimination with both halves on one thread
    /// (`threads: 1`; bit for bit the same numbers), at the largest mesh.
    pub two_sided_one_thread_seconds_at_largest: f64,
    /// VmHWM (bytes) after the largest mesh's two-thread runs, reset before.
    pub peak_memory_bytes: Option<u64>,
}

/// The cost floor of one element per Newton iteration (section "floor" of
/// `benches/README.md`).
#[derive(Clone, Debug, Serialize)]
pub struct Floor {
    /// Generated kernels of the scene's terms, residual + Jacobian, plus the
    /// residual alone for the line search (s per element); their lane copies
    /// where they have them, as the assembly runs them.
    pub kernel_seconds: f64,
    /// Multiply-adds per element of a dense elimination of the band (factor)
    /// and of its forward and back substitution.
    pub dense_factor_fma: f64,
    pub dense_solve_fma: f64,
    /// Rate of the elimination's inner loop (a 28-wide row update in L1), FMA/s.
    pub fma_per_second: f64,
    pub seconds: f64,
    /// Measured seconds per element per iteration over the floor, at the largest mesh.
    pub ratio_faer: f64,
    pub ratio_banded: f64,
}

/// Everything `spanrod bench` reports.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    pub units: &'static str,
    pub quick: bool,
    /// Bare rod element, residual + Jacobian: reference (fixed-size num-dual)
    /// time over generated time.
    pub element_speedup: f64,
    pub element_speedup_by_effect: BTreeMap<&'static str, f64>,
    /// Per kernel with a lane copy: generated time per element, one element a
    /// call, over the lane copy's (four elements a call).
    pub lane_speedup_by_effect: BTreeMap<&'static str, f64>,
    pub element_residual_speedup: f64,
    pub element_seconds: BTreeMap<&'static str, ElementTimes>,
    /// Full `Newton` solve of the helix at `solve_elements`: reference time over
    /// generated time (same solver, analysis included).
    pub solve_speedup: f64,
    pub solve_elements: usize,
    pub solve_seconds_generated: f64,
    pub solve_seconds_reference: f64,
    /// The same helix by plain Newton with one driver, faer against banded:
    /// seconds each and faer / banded.
    pub direct_solve_seconds_faer: f64,
    pub direct_solve_seconds_banded: f64,
    pub direct_solve_speedup_banded: f64,
    /// The linear solver of the headline figures below: the block-banded LU,
    /// what `Newton` uses by default (`LinearChoice::Auto`).
    pub linear_solver: &'static str,
    /// Fraction of a Newton iteration (generated kernels) spent evaluating
    /// kernels and assembling, the landing string of `examples/landing_string.toml`
    /// on a uniform mesh of 640 (+ 1) elements; the phases timed apart.
    pub kernel_share: f64,
    /// The same fraction of the same iteration as `Newton` runs it (banded:
    /// each element's block handed to the elimination as it is assembled),
    /// split from inside: the time outside the elimination's hand-overs and
    /// the residual at the full step, over the whole iteration. Timed apart,
    /// `kernel_share` also counts a copy of every block into the factor
    /// store, which `Newton` does not make.
    pub kernel_share_in_newton: f64,
    /// Fitted exponent of the iteration time (as `Newton` runs it) in n, helix,
    /// n = 640 .. largest.
    pub scaling_exponent: f64,
    /// Seconds per element per Newton iteration (as `Newton` runs it), helix,
    /// keyed by n.
    pub per_element_iteration_seconds: BTreeMap<usize, f64>,
    /// The same iteration with two threads (the two-sided elimination).
    pub two_threads: TwoThreads,
    pub faer: LinearFigures,
    pub banded: LinearFigures,
    /// Factorisation time, faer over banded, helix at the largest mesh.
    pub factor_speedup_banded: f64,
    pub splits: Vec<SplitRecord>,
    pub sweep_elements: usize,
    pub sweep_solves_per_second: f64,
    pub sweep_newton_iterations: usize,
    pub floor: Floor,
    /// The spanrod side of the scipy `solve_bvp` comparison (`benches/baseline/`),
    /// midpoint scheme.
    pub cantilever: cantilever::Comparison,
    /// The same for every scheme, keyed by scheme name.
    pub cantilever_by_scheme: BTreeMap<&'static str, cantilever::Comparison>,
    /// Not the default solver path, a labelled what-if: the Hermite schemes
    /// solved by plain Newton at full load from the straight rod
    /// (`Strategy::Direct`, no load path), keyed by scheme name.
    pub cantilever_by_scheme_direct: BTreeMap<&'static str, cantilever::Comparison>,
    /// The machine's speed probed before each part of the run and at its
    /// end: figures from a part whose `relative` is well below 1 were taken
    /// in a slow phase of the machine.
    pub machine_probe: Vec<MachineProbe>,
    /// What the stability count costs: the bookkeeping per Newton
    /// iteration, and a critical-load computation against one solve
    /// (`stability::run`).
    pub stability: stability::StabilityCost,
    /// What seabed contact costs: a 1 km mooring line solved with and
    /// without its seabed (`contact::run`).
    pub contact: contact::ContactCost,
    pub seconds: f64,
}

fn vm_hwm() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

/// Resets VmHWM to the current RSS (Linux `clear_refs` 5); false if unsupported.
fn reset_hwm() -> bool {
    std::fs::write("/proc/self/clear_refs", "5").is_ok()
}

/// Least-squares slope of `ln t` against `ln n`.
pub fn fit_exponent(points: &[(usize, f64)]) -> f64 {
    let m = points.len() as f64;
    let xs: Vec<f64> = points.iter().map(|p| (p.0 as f64).ln()).collect();
    let ys: Vec<f64> = points.iter().map(|p| p.1.ln()).collect();
    let (mx, my) = (xs.iter().sum::<f64>() / m, ys.iter().sum::<f64>() / m);
    let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    sxy / sxx
}

/// Multiply-adds per second of a 28-wide row update `x -= l u`, the inner loop
/// of the block elimination, in L1, with AVX2 and fused multiply-adds where
/// the CPU has them (the banded LU also has an AVX-512 copy; the floor uses the
/// AVX2 rate). Many short repetitions and the fastest: the peak rate, so that
/// on a loaded machine the floor is not raised by time spent waiting for a CPU.
fn fma_rate() -> f64 {
    let t = row_update_seconds(41, 1_000);
    ROW_UPDATE_FMA / t.iter().copied().fold(f64::INFINITY, f64::min)
}

/// The machine's speed now: the same row update as [`fma_rate`], the median
/// of 15 short batches (about a millisecond in all). The shared machine runs
/// in fast and slow phases (the same binary's figures move by up to 1.6x
/// minutes apart), so the report probes it beside each measurement
/// ([`MachineProbe`]) and a reader can tell a slower phase from slower code.
fn machine_probe() -> f64 {
    let mut t = row_update_seconds(15, 200);
    ROW_UPDATE_FMA / timing::median(&mut t)
}

/// Multiply-adds of one pass of the row update: 20 rows of 28.
const ROW_UPDATE_FMA: f64 = (20 * 28) as f64;

/// Seconds of one pass of the row update, each the mean of `batch` passes,
/// `reps` of them.
fn row_update_seconds(reps: usize, batch: usize) -> Vec<f64> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
        // SAFETY: AVX2 and FMA were just detected.
        return unsafe { row_update_seconds_avx2(reps, batch) };
    }
    row_update_seconds_in::<false>(reps, batch)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn row_update_seconds_avx2(reps: usize, batch: usize) -> Vec<f64> {
    row_update_seconds_in::<true>(reps, batch)
}

#[inline(always)]
fn row_update_seconds_in<const FUSED: bool>(reps: usize, batch: usize) -> Vec<f64> {
    // Plain loops, no closures: a closure would not inherit the caller's
    // target features and would call a library `fma`.
    let mut rows = vec![1.0f64; 20 * 28];
    let u = vec![1e-9f64; 28];
    let mut t = Vec::with_capacity(reps);
    for _ in 0..reps {
        let start = Instant::now();
        for _ in 0..batch {
            let l: f64 = black_box(0.5);
            for row in rows.chunks_exact_mut(28) {
                for (x, u) in row.iter_mut().zip(&u) {
                    *x = if FUSED {
                        (-l).mul_add(*u, *x)
                    } else {
                        *x - l * u
                    };
                }
            }
            black_box(&mut rows);
        }
        t.push(start.elapsed().as_secs_f64() / batch as f64);
    }
    t
}

/// The machine's speed probed before a measurement: the median rate of
/// 15 short batches of the floor's row update (about 1 ms).
#[derive(Clone, Debug, Serialize)]
pub struct MachineProbe {
    /// What was measured next (`"element kernels"`, `"kernel share"`,
    /// `"helix n = 40960"`, ...; `"end"` after the last measurement).
    pub before: String,
    /// Multiply-adds per second of the row update, median.
    pub fma_per_second: f64,
    /// `fma_per_second` over the fastest probe of the run (1 = the run's
    /// fastest phase).
    pub relative: f64,
}

/// Probes of one run, in order; `relative` is filled in by [`Probes::finish`].
#[derive(Default)]
struct Probes(Vec<MachineProbe>);

impl Probes {
    fn probe(&mut self, before: impl Into<String>) {
        self.0.push(MachineProbe {
            before: before.into(),
            fma_per_second: machine_probe(),
            relative: f64::NAN,
        });
    }

    fn finish(mut self) -> Vec<MachineProbe> {
        self.probe("end");
        let fastest = self.0.iter().map(|p| p.fma_per_second).fold(0.0, f64::max);
        for p in &mut self.0 {
            p.relative = p.fma_per_second / fastest;
        }
        self.0
    }
}

/// Progress lines go to stderr so that `--json -` style use keeps stdout clean.
pub(crate) fn note(msg: &str) {
    eprintln!("bench: {msg}");
}

/// Runs the benchmark (`quick`: fewer repetitions and meshes up to 40960 only
/// for the scaling fit).
pub fn run(quick: bool) -> Result<Report, String> {
    let t_all = Instant::now();
    let (batch, reps) = if quick { (2_000, 5) } else { (20_000, 15) };
    let mut probes = Probes::default();
    probes.probe("element kernels");
    // Element kernels.
    let mut element_seconds = BTreeMap::new();
    for term in ElementTerm::ALL {
        let (g, gr) = timing::element_seconds(&Generated, term, batch, reps);
        // The Hermite reference kernels take ~1 ms a call: fewer calls a batch
        // keep the full run in minutes.
        let reference_batch = if term.name().starts_with("hermite") {
            (batch / 200).max(1)
        } else {
            batch / 4
        };
        let (r, rr) = timing::element_seconds(&Reference, term, reference_batch, reps);
        let lanes = timing::element_lane_seconds(&Generated, term, batch, reps);
        element_seconds.insert(
            term.name(),
            ElementTimes {
                generated: g,
                reference: r,
                generated_residual: gr,
                reference_residual: rr,
                generated_lanes: lanes.map(|l| l.0),
                generated_residual_lanes: lanes.map(|l| l.1),
            },
        );
    }
    let base = &element_seconds["base"];
    let element_speedup = base.reference / base.generated;
    let element_residual_speedup = base.reference_residual / base.generated_residual;
    let element_speedup_by_effect = ElementTerm::ALL[1..]
        .iter()
        .map(|t| {
            let e = &element_seconds[t.name()];
            (t.name(), e.reference / e.generated)
        })
        .collect();
    let lane_speedup_by_effect = element_seconds
        .iter()
        .filter_map(|(&name, e)| Some((name, e.generated / e.generated_lanes?)))
        .collect();
    note(&format!(
        "element kernels done, bare rod speedup {element_speedup:.1}"
    ));

    // Full solves, generated against reference kernels.
    probes.probe("full solves");
    let solve_elements = if quick { 160 } else { SHARE_ELEMENTS };
    let helix = scenes::helix(solve_elements);
    let solve_reps = if quick { 3 } else { 7 };
    let (sg, _) =
        timing::solve_seconds(&helix, &Generated, solve_reps).map_err(|e| e.to_string())?;
    let (sr, _) =
        timing::solve_seconds(&helix, &Reference, solve_reps).map_err(|e| e.to_string())?;
    let (df, _) = timing::direct_solve_seconds(&helix, &Generated, Linear::Faer, solve_reps)?;
    let (db, _) = timing::direct_solve_seconds(&helix, &Generated, Linear::Banded, solve_reps)?;
    note(&format!(
        "full solves done, speedup {:.1}; banded against faer {:.1}",
        sr / sg,
        df / db
    ));

    // Iteration splits, each at the scene's converged state.
    let mut splits = Vec::new();
    let mut per =
        |scene: &scenes::Scene, x: &[f64], linear: Linear, reps: usize| -> Result<Split, String> {
            let mut system = System::new(scene.model.clone(), &Generated);
            let split = timing::iteration_split(&mut system, &Generated, x, linear, reps)?;
            splits.push(SplitRecord {
                scene: scene.name,
                elements: scene.model.layout().elements,
                linear: linear.name(),
                split,
                iteration: split.iteration(),
            });
            Ok(split)
        };
    let converged = |scene: &scenes::Scene| {
        timing::converge(scene, &Generated).map_err(|e| format!("{}: {e}", scene.name))
    };
    let landing = scenes::landing_string_scene(SHARE_ELEMENTS)?;
    let x = converged(&landing)?;
    probes.probe("kernel share");
    let share_reps = if quick { 9 } else { 31 };
    let split_faer = per(&landing, &x, Linear::Faer, share_reps)?;
    let split_banded = per(&landing, &x, Linear::Banded, share_reps)?;
    note(&format!(
        "kernel share at n = 640: faer {:.3}, banded {:.3}; inside the iteration as Newton runs it: faer {:.3}, banded {:.3}",
        split_faer.kernel_share(),
        split_banded.kernel_share(),
        split_faer.kernel_share_in_newton(),
        split_banded.kernel_share_in_newton()
    ));

    let linears = [Linear::Faer, Linear::Banded];
    let mut per_element: [BTreeMap<usize, f64>; 2] = Default::default();
    let mut fit: [Vec<(usize, f64)>; 2] = Default::default();
    let mut peak = [None, None];
    let mut largest_split = BTreeMap::new();
    let largest = *SIZES.last().unwrap_or(&640);
    let mut two_threads = TwoThreads {
        threads: BTreeMap::new(),
        scaling_exponent: f64::NAN,
        per_element_iteration_seconds: BTreeMap::new(),
        newton_iteration_seconds_at_largest: f64::NAN,
        calling_thread_cpu_seconds_at_largest: None,
        two_sided_one_thread_seconds_at_largest: f64::NAN,
        peak_memory_bytes: None,
    };
    let mut default_fit = Vec::new();
    for &n in &SIZES {
        let scene = scenes::helix(n);
        let x = converged(&scene)?;
        probes.probe(format!("helix n = {n}"));
        let reps = match (quick, n) {
            (_, n) if n >= 40960 => 3,
            (true, n) if n >= 10240 => 3,
            (true, _) => 7,
            (false, n) if n >= 10240 => 7,
            (false, _) => 21,
        };
        for (i, &linear) in linears.iter().enumerate() {
            let hwm_reset = n == largest && reset_hwm();
            let split = per(&scene, &x, linear, reps)?;
            if n == largest {
                peak[i] = if hwm_reset { vm_hwm() } else { None };
                largest_split.insert(linear.name(), split);
            }
            per_element[i].insert(n, split.newton_iteration / n as f64);
            if n >= 640 {
                fit[i].push((n, split.newton_iteration));
            }
        }
        let mut system = System::new(scene.model.clone(), &Generated);
        let hwm_reset = n == largest && reset_hwm();
        let two = Options::default()
            .with_threads(2)
            .map_err(|e| e.to_string())?;
        let (t, cpu, threads) = timing::newton_iteration_seconds(&mut system, &x, two, reps)?;
        if n == largest {
            two_threads.peak_memory_bytes = if hwm_reset { vm_hwm() } else { None };
            two_threads.newton_iteration_seconds_at_largest = t;
            two_threads.calling_thread_cpu_seconds_at_largest = cpu;
            let one = Options::default().with_elimination(Elimination::TwoSided);
            two_threads.two_sided_one_thread_seconds_at_largest =
                timing::newton_iteration_seconds(&mut system, &x, one, reps)?.0;
        }
        two_threads.threads.insert(n, threads.unwrap_or(0));
        two_threads
            .per_element_iteration_seconds
            .insert(n, t / n as f64);
        if n >= 640 {
            default_fit.push((n, t));
        }
        note(&format!("helix n = {n} done"));
    }
    let figures = |i: usize, split: &Split| LinearFigures {
        kernel_share: split.kernel_share(),
        kernel_share_in_newton: split.kernel_share_in_newton(),
        scaling_exponent: fit_exponent(&fit[i]),
        per_element_iteration_seconds: per_element[i].clone(),
        peak_memory_bytes: peak[i],
        iteration_seconds_at_largest: largest_split[linears[i].name()].iteration(),
        newton_iteration_seconds_at_largest: largest_split[linears[i].name()].newton_iteration,
        newton_iteration_cpu_seconds_at_largest: largest_split[linears[i].name()]
            .newton_iteration_cpu,
    };
    two_threads.scaling_exponent = fit_exponent(&default_fit);
    let faer = figures(0, &split_faer);
    let banded = figures(1, &split_banded);

    // Sweep.
    probes.probe("sweep");
    let sweep_elements = if quick { 160 } else { SHARE_ELEMENTS };
    let (sweep_rate, sweep_iterations) =
        timing::sweep(sweep_elements, &Generated, if quick { 10 } else { 40 })
            .map_err(|e| e.to_string())?;
    note(&format!("sweep: {sweep_rate:.1} solves/s"));

    // Floor: kernel evaluation plus a dense elimination of the same band.
    // Operation counts per element do not depend on n (but for the ends).
    let n_floor = SHARE_ELEMENTS;
    let probe = System::new(scenes::helix(n_floor).model, &Generated);
    let banded_probe = BandedSolver::new(probe.model().layout(), probe.row_ptr(), probe.col_idx())
        .map_err(|e| e.to_string())?;
    let dense_factor_fma = banded_probe.dense_factor_multiply_adds() as f64 / n_floor as f64;
    let dense_solve_fma = banded_probe.dense_solve_multiply_adds() as f64 / n_floor as f64;
    let fma_per_second = fma_rate();
    let b = &element_seconds["base"];
    // The kernels as the assembly runs them: the lane copies where the bare
    // rod has them (four elements of one kind at a time).
    let kernel_seconds = b.generated_lanes.unwrap_or(b.generated)
        + b.generated_residual_lanes.unwrap_or(b.generated_residual);
    let floor_seconds = kernel_seconds + (dense_factor_fma + dense_solve_fma) / fma_per_second;
    let ratio = |name: &str| largest_split[name].newton_iteration / largest as f64 / floor_seconds;
    let floor = Floor {
        kernel_seconds,
        dense_factor_fma,
        dense_solve_fma,
        fma_per_second,
        seconds: floor_seconds,
        ratio_faer: ratio("faer"),
        ratio_banded: ratio("banded"),
    };
    let factor_speedup_banded = largest_split["faer"].factor / largest_split["banded"].factor;

    probes.probe("cantilever");
    let mut cantilever_by_scheme = BTreeMap::new();
    for scheme in Scheme::ALL {
        let meshes: &[usize] = match (scheme, quick) {
            (Scheme::Midpoint, true) => &[40, 160, 640, 1280],
            (Scheme::Midpoint, false) => &[40, 80, 160, 320, 640, 1280, 2560, 5120],
            _ => &[1, 2, 3, 4, 5, 6, 8, 10, 12, 16, 20, 24, 32, 48, 64, 96, 128],
        };
        let reps = match (scheme, quick) {
            (Scheme::Midpoint, true) => 1,
            (Scheme::Midpoint, false) => 3,
            (_, true) => 5,
            (_, false) => 21,
        };
        let c = cantilever::compare(scheme, meshes, reps)?;
        note(&format!(
            "cantilever, {}: {:?} elements for tip error < 1e-6 m, {:?} s",
            scheme.name(),
            c.elements_needed,
            c.seconds_needed
        ));
        cantilever_by_scheme.insert(scheme.name(), c);
    }
    let mut cantilever_by_scheme_direct = BTreeMap::new();
    for scheme in Scheme::ALL.into_iter().filter(|s| *s != Scheme::Midpoint) {
        let meshes = [1, 2, 3, 4, 5, 6, 8, 10, 12, 16, 20, 24, 32];
        let reps = if quick { 5 } else { 21 };
        match cantilever::compare_with(scheme, &meshes, reps, rodcore::solution::direct()) {
            Ok(c) => {
                note(&format!(
                    "cantilever, {}, plain Newton at full load (not the default): {:?} elements, {:?} s",
                    scheme.name(),
                    c.elements_needed,
                    c.seconds_needed
                ));
                cantilever_by_scheme_direct.insert(scheme.name(), c);
            }
            // A what-if that does not converge is reported, not fatal.
            Err(e) => note(&format!(
                "cantilever, {}, plain Newton at full load: {e}",
                scheme.name()
            )),
        }
    }
    probes.probe("stability");
    let stability = stability::run(quick)?;
    probes.probe("contact");
    let contact = contact::run(quick)?;

    let cantilever = cantilever_by_scheme
        .get(Scheme::Midpoint.name())
        .cloned()
        .ok_or("no midpoint cantilever")?;

    Ok(Report {
        units: "seconds (s), bytes, ratios dimensionless",
        quick,
        element_speedup,
        element_speedup_by_effect,
        lane_speedup_by_effect,
        element_residual_speedup,
        element_seconds,
        solve_speedup: sr / sg,
        solve_elements,
        solve_seconds_generated: sg,
        solve_seconds_reference: sr,
        direct_solve_seconds_faer: df,
        direct_solve_seconds_banded: db,
        direct_solve_speedup_banded: df / db,
        linear_solver: "banded",
        kernel_share: banded.kernel_share,
        kernel_share_in_newton: banded.kernel_share_in_newton,
        scaling_exponent: banded.scaling_exponent,
        per_element_iteration_seconds: banded.per_element_iteration_seconds.clone(),
        two_threads,
        faer,
        banded,
        factor_speedup_banded,
        splits,
        sweep_elements,
        sweep_solves_per_second: sweep_rate,
        sweep_newton_iterations: sweep_iterations,
        floor,
        cantilever,
        cantilever_by_scheme,
        cantilever_by_scheme_direct,
        machine_probe: probes.finish(),
        stability,
        contact,
        seconds: t_all.elapsed().as_secs_f64(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn machine_probes_are_relative_to_the_fastest() {
        let mut probes = Probes::default();
        probes.probe("element kernels");
        probes.probe("helix n = 10");
        let p = probes.finish();
        assert_eq!(
            p.iter().map(|p| p.before.as_str()).collect::<Vec<_>>(),
            ["element kernels", "helix n = 10", "end"]
        );
        assert!(
            p.iter()
                .all(|p| p.fma_per_second > 0.0 && p.fma_per_second.is_finite())
        );
        assert!(
            p.iter().all(|p| p.relative > 0.0 && p.relative <= 1.0),
            "{p:?}"
        );
        assert!(p.iter().any(|p| p.relative == 1.0), "{p:?}");
    }
}
