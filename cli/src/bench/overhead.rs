//! What a solve costs beyond its Newton iterations, and what it holds in
//! memory (`benches/README.md`, "Overheads" and "Memory"): the per-solve
//! overhead of a solver reused across solves of one structure and of one
//! built for the solve; a Newton iteration of the pinned-pinned riser against
//! the 3D cantilever's on the same meshes; the peak memory of a large solve
//! per element against the band's factors and one copy of the unknowns.
//! Times are seconds (s), memory bytes (B).

use super::timing::{median, newton_iteration_seconds};
use rodcore::assembly::System;
use rodcore::model::Model;
use rodcore::newton::banded::BandedSolver;
use rodcore::newton::{Newton, Options, Strategy};
use serde::Serialize;
use spanrod::kernels::Generated;
use std::hint::black_box;
use std::time::Instant;

/// The scenes: the 3D scipy-baseline scenes (`benches/baseline/scenes/`),
/// SI units, with the mesh and the scheme set here.
const CANTILEVER3D: &str = include_str!("../../../benches/baseline/scenes/cantilever3d.toml");
const RISER: &str = include_str!("../../../benches/baseline/scenes/riser.toml");

/// The meshes of the overhead figures.
pub const OVERHEAD_ELEMENTS: usize = 8;
/// The meshes of the per-iteration comparison.
pub const ITERATION_ELEMENTS: [usize; 4] = [7, 8, 16, 32];
/// The large mesh of the memory figure (`quick`: [`MEMORY_ELEMENTS_QUICK`]).
pub const MEMORY_ELEMENTS: usize = 200_000;
pub const MEMORY_ELEMENTS_QUICK: usize = 20_000;

/// The model of `scene` (TOML text) on `elements` midpoint elements.
fn model(scene: &str, elements: usize) -> Result<Model, String> {
    let mut t: toml::Table = toml::from_str(scene).map_err(|e| e.to_string())?;
    let rod = t
        .get_mut("rod")
        .and_then(|r| r.as_table_mut())
        .ok_or("the scene has no [rod] table")?;
    rod.insert("elements".into(), toml::Value::Integer(elements as i64));
    rod.insert("scheme".into(), toml::Value::String("midpoint".into()));
    let scene =
        spanrod::scene::Scene::from_value(toml::Value::Table(t)).map_err(|e| e.to_string())?;
    scene.model().map_err(|e| e.to_string())
}

/// The per-solve overhead on one scene.
#[derive(Clone, Debug, Serialize)]
pub struct SolveOverhead {
    pub scene: &'static str,
    pub elements: usize,
    /// Median seconds of one residual and Jacobian evaluation, factored
    /// (`Newton::factor_at`): the one evaluation of a solve from a converged
    /// state.
    pub evaluation_seconds: f64,
    /// Median seconds of `Newton::set_model` and `Newton::solve` by plain
    /// Newton from the converged state (it converges at its first
    /// evaluation) on a solver built once, the models built before.
    pub reused_solve_seconds: f64,
    /// `reused_solve_seconds - evaluation_seconds`: what a reused solver
    /// pays per solve beyond its iterations.
    pub reused_overhead_seconds: f64,
    /// Median seconds of `Newton::solve` alone on that solver (the model
    /// kept), less `evaluation_seconds`: the solve's own part of the
    /// overhead, without `set_model`'s.
    pub solve_only_overhead_seconds: f64,
    /// Median seconds of `System::new`, `Newton::new` and the same solve.
    pub cold_solve_seconds: f64,
    /// `cold_solve_seconds - evaluation_seconds`.
    pub cold_overhead_seconds: f64,
}

fn solve_overhead(
    scene: &'static str,
    text: &str,
    elements: usize,
    reps: usize,
) -> Result<SolveOverhead, String> {
    let m = model(text, elements)?;
    let x = rodcore::solution::solve(m.clone(), &Generated, Options::default())
        .map_err(|e| format!("{scene}: {e}"))?
        .x;
    let direct = Options::default().with_strategy(Strategy::Direct);
    let err = |e: rodcore::newton::SolveError| format!("{scene}: {e}");
    let mut system = System::new(m.clone(), &Generated);
    let mut newton = Newton::new(&mut system, direct).map_err(err)?;
    let mut evaluation = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t0 = Instant::now();
        let norm = newton.factor_at(&x, 1.0);
        evaluation.push(t0.elapsed().as_secs_f64());
        black_box(norm.map_err(|e| format!("{scene}: factorisation failed: {e:?}"))?);
    }
    let models = vec![m.clone(); reps];
    let mut reused = Vec::with_capacity(reps);
    for next in models {
        let t0 = Instant::now();
        newton
            .set_model(next)
            .map_err(|e| format!("{scene}: {e}"))?;
        let solved = newton.solve(&x).map_err(err)?;
        reused.push(t0.elapsed().as_secs_f64());
        black_box(solved);
    }
    let mut again = Vec::with_capacity(reps);
    for _ in 0..reps {
        let t0 = Instant::now();
        let solved = newton.solve(&x).map_err(err)?;
        again.push(t0.elapsed().as_secs_f64());
        black_box(solved);
    }
    drop(newton);
    let models = vec![m; reps];
    let mut cold = Vec::with_capacity(reps);
    for next in models {
        let t0 = Instant::now();
        let mut system = System::new(next, &Generated);
        let mut newton = Newton::new(&mut system, direct).map_err(err)?;
        let solved = newton.solve(&x).map_err(err)?;
        cold.push(t0.elapsed().as_secs_f64());
        black_box(solved);
    }
    let evaluation = median(&mut evaluation);
    let (reused, cold) = (median(&mut reused), median(&mut cold));
    Ok(SolveOverhead {
        scene,
        elements,
        evaluation_seconds: evaluation,
        reused_solve_seconds: reused,
        reused_overhead_seconds: reused - evaluation,
        solve_only_overhead_seconds: median(&mut again) - evaluation,
        cold_solve_seconds: cold,
        cold_overhead_seconds: cold - evaluation,
    })
}

/// One scene's Newton iteration and load-path solve on one mesh.
#[derive(Clone, Debug, Serialize)]
pub struct IterationRun {
    /// Median seconds of one Newton iteration at the converged state
    /// (`Newton::iteration`).
    pub iteration_seconds: f64,
    /// Median seconds of `rodcore::solution::solve` (what `spanrod solve`
    /// runs: start strategy, load path, checks), and its Newton iterations.
    pub solve_seconds: f64,
    pub solve_iterations: usize,
    /// `solve_seconds / solve_iterations`.
    pub solve_seconds_per_iteration: f64,
}

/// The riser against the 3D cantilever on one mesh.
#[derive(Clone, Debug, Serialize)]
pub struct IterationCost {
    pub elements: usize,
    pub riser: IterationRun,
    pub cantilever3d: IterationRun,
    /// `riser.iteration_seconds / cantilever3d.iteration_seconds`.
    pub iteration_ratio: f64,
}

fn iteration_run(text: &str, elements: usize, reps: usize) -> Result<IterationRun, String> {
    let m = model(text, elements)?;
    let mut solves = Vec::new();
    let mut iterations = 0;
    let mut x = Vec::new();
    for _ in 0..(reps / 20).max(3) {
        let t0 = Instant::now();
        let s = rodcore::solution::solve(m.clone(), &Generated, Options::default())
            .map_err(|e| e.to_string())?;
        solves.push(t0.elapsed().as_secs_f64());
        iterations = s.report.iterations.len();
        x = s.x;
    }
    let mut system = System::new(m, &Generated);
    let (iteration, _, _) = newton_iteration_seconds(&mut system, &x, Options::default(), reps)?;
    let solve = median(&mut solves);
    Ok(IterationRun {
        iteration_seconds: iteration,
        solve_seconds: solve,
        solve_iterations: iterations,
        solve_seconds_per_iteration: solve / iterations.max(1) as f64,
    })
}

/// The peak memory of one large solve.
#[derive(Clone, Debug, Serialize)]
pub struct Memory {
    pub scene: &'static str,
    pub elements: usize,
    /// `rodcore::solution::solve`'s Newton iterations.
    pub iterations: usize,
    /// VmHWM during the solve (reset before it) less the resident set
    /// before it, bytes per element; `None` where the OS does not say.
    pub peak_bytes_per_element: Option<f64>,
    /// Doubles per element of the band's factors
    /// (`BandedSolver::stored_values`) and of one copy of the unknowns.
    pub band_doubles_per_element: f64,
    pub unknowns_per_element: f64,
    /// `8 (band_doubles_per_element + unknowns_per_element)`.
    pub band_bytes_per_element: f64,
    /// `peak_bytes_per_element / band_bytes_per_element`.
    pub ratio: Option<f64>,
}

fn resident() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = s.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

fn memory(elements: usize) -> Result<Memory, String> {
    let scene = "cantilever3d";
    let m = model(CANTILEVER3D, elements)?;
    let before = if super::reset_hwm() { resident() } else { None };
    let s = rodcore::solution::solve(m, &Generated, Options::default())
        .map_err(|e| format!("{scene}: {e}"))?;
    let peak = before.and_then(|b| Some(super::vm_hwm()?.saturating_sub(b)));
    let iterations = s.report.iterations.len();
    let model = s.model.clone();
    drop(s);
    let system = System::new(model, &Generated);
    let band = BandedSolver::with_columns(system.model().layout(), system.row_ptr(), |k| {
        system.column(k)
    })
    .map_err(|e| format!("{scene}: {e}"))?;
    let per = |v: usize| v as f64 / elements as f64;
    let (band_doubles, unknowns) = (per(band.stored_values()), per(system.unknowns()));
    let band_bytes = 8.0 * (band_doubles + unknowns);
    let peak = peak.map(|b| b as f64 / elements as f64);
    Ok(Memory {
        scene,
        elements,
        iterations,
        peak_bytes_per_element: peak,
        band_doubles_per_element: band_doubles,
        unknowns_per_element: unknowns,
        band_bytes_per_element: band_bytes,
        ratio: peak.map(|p| p / band_bytes),
    })
}

/// Everything `spanrod bench --only overhead` reports.
#[derive(Clone, Debug, Serialize)]
pub struct OverheadCost {
    pub units: &'static str,
    pub quick: bool,
    /// The per-solve overheads, the 3D cantilever and the riser.
    pub solves: Vec<SolveOverhead>,
    /// The riser's iteration against the cantilever's, by mesh.
    pub iterations: Vec<IterationCost>,
    pub memory: Memory,
    pub seconds: f64,
}

/// Runs the overhead and memory figures (`quick`: fewer repetitions, the
/// memory figure at [`MEMORY_ELEMENTS_QUICK`] elements). The memory figure
/// runs first, while the process holds little else.
pub fn run(quick: bool) -> Result<OverheadCost, String> {
    let t0 = Instant::now();
    let memory = memory(if quick {
        MEMORY_ELEMENTS_QUICK
    } else {
        MEMORY_ELEMENTS
    })?;
    let reps = if quick { 200 } else { 2000 };
    let solves = vec![
        solve_overhead("cantilever3d", CANTILEVER3D, OVERHEAD_ELEMENTS, reps)?,
        solve_overhead("riser", RISER, OVERHEAD_ELEMENTS, reps)?,
    ];
    let mut iterations = Vec::new();
    for elements in ITERATION_ELEMENTS {
        let riser = iteration_run(RISER, elements, reps / 2)?;
        let cantilever3d = iteration_run(CANTILEVER3D, elements, reps / 2)?;
        iterations.push(IterationCost {
            elements,
            iteration_ratio: riser.iteration_seconds / cantilever3d.iteration_seconds,
            riser,
            cantilever3d,
        });
    }
    Ok(OverheadCost {
        units: "seconds (s), bytes (B); ratios dimensionless",
        quick,
        solves,
        iterations,
        memory,
        seconds: t0.elapsed().as_secs_f64(),
    })
}
