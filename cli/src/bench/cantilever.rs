//! The accuracy-matched comparison with scipy's `solve_bvp`
//! (`benches/baseline/`): the cantilever with `P L² / EI = 5`, solved by
//! `spanrod::solve` on finer and finer meshes until the tip error is below
//! 1e-6 m, against an independent reference (shooting on the planar elastica),
//! with each scheme. The solve is what `spanrod solve` runs on a scene: the
//! start strategy (straight stress-free rod) and the load path (for a Hermite
//! scheme: followed with the midpoint elements, then corrected, see
//! `rodcore::solution::solve`; the Hermite solve along its own path is timed
//! beside it).

use super::scenes;
use super::timing::{median, newton_iteration_seconds};
use rodcore::assembly::System;
use rodcore::newton::{Options, Strategy};
use rodcore::scheme::Scheme;
use serde::Serialize;
use std::time::Instant;

/// Tip error goal (m).
pub const GOAL: f64 = 1e-6;

/// The planar elastica `x' = cos θ, z' = sin θ, θ' = m / EI, m' = P cos θ`
/// (tip force `P` along -z; `θ` measured from x towards z), RK4 with `steps`
/// steps from the clamp with `m(0) = m0`: the tip `(x, z)` and `m(L)`.
fn shoot(load: f64, m0: f64, steps: usize) -> ([f64; 2], f64) {
    let h = 1.0 / steps as f64;
    let f = |u: [f64; 4]| [u[2].cos(), u[2].sin(), u[3], load * u[2].cos()];
    let mut u = [0.0, 0.0, 0.0, m0];
    for _ in 0..steps {
        let k1 = f(u);
        let k2 = f(std::array::from_fn(|i| u[i] + 0.5 * h * k1[i]));
        let k3 = f(std::array::from_fn(|i| u[i] + 0.5 * h * k2[i]));
        let k4 = f(std::array::from_fn(|i| u[i] + h * k3[i]));
        u = std::array::from_fn(|i| u[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    }
    ([u[0], u[1]], u[3])
}

/// The reference tip (m) of the cantilever with `P L² / EI = load` (L = 1 m,
/// EI = 1 N m²): bisection on `m(0)` so that `m(L) = 0`, RK4 with 20000 steps
/// (error far below 1e-10 m).
pub fn reference_tip(load: f64) -> [f64; 2] {
    // A downward tip force bends the rod down: m(0) in [-P L, 0].
    let (mut lo, mut hi) = (-load, 0.0);
    let steps = 20_000;
    let g = |m0: f64| shoot(load, m0, steps).1;
    let glo = g(lo);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if (g(mid) > 0.0) == (glo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    shoot(load, 0.5 * (lo + hi), steps).0
}

/// One mesh of the comparison.
#[derive(Clone, Debug, Serialize)]
pub struct MeshRun {
    pub elements: usize,
    pub tip_error: f64,
    /// Median seconds of `spanrod::solve` (model built, load path, analysis included).
    pub seconds: f64,
    pub iterations: usize,
    /// Whether the load path was followed with the midpoint elements and the
    /// scheme's own equations solved from its end (`rodcore::solution::solve`
    /// on a Hermite model); then the two stages' Newton iterations.
    pub predicted: bool,
    pub path_iterations: Option<usize>,
    pub correction_iterations: Option<usize>,
    /// Hermite schemes along the load path: the same solve with the scheme's
    /// own elements all along the path (`rodcore::solution::solve_on_own_path`,
    /// what `solve` did before the predictor), timed in the same loop,
    /// alternating with the default, so the two medians are side by side.
    pub own_path_seconds: Option<f64>,
    pub own_path_iterations: Option<usize>,
    pub own_path_tip_error: Option<f64>,
}

/// The comparison's spanrod side.
#[derive(Clone, Debug, Serialize)]
pub struct Comparison {
    pub scheme: &'static str,
    pub load: f64,
    pub reference_tip: [f64; 2],
    pub runs: Vec<MeshRun>,
    /// The coarsest mesh meeting the goal, if any.
    pub elements_needed: Option<usize>,
    pub seconds_needed: Option<f64>,
    /// One Newton iteration of that mesh at its solution, as `Newton` runs
    /// it (residual and Jacobian, factorisation, step, the residual at the
    /// full step; median wall seconds): what any Newton solve of this scheme at
    /// this accuracy costs at the least, per iteration.
    pub iteration_seconds_needed: Option<f64>,
}

/// Solves with `scheme` on `meshes` (coarse first), stopping at the first that
/// meets the goal.
pub fn compare(scheme: Scheme, meshes: &[usize], reps: usize) -> Result<Comparison, String> {
    compare_with(scheme, meshes, reps, Options::default())
}

/// [`compare`] with explicit solver options (`rodcore::solution::solve` with
/// the generated kernels: the same start strategy, the given load strategy).
/// The bench uses it for a labelled what-if beside the default: plain Newton
/// at full load from the straight rod (`Strategy::Direct`), which is not what
/// `spanrod solve` does.
pub fn compare_with(
    scheme: Scheme,
    meshes: &[usize],
    reps: usize,
    options: Options,
) -> Result<Comparison, String> {
    let load = 5.0;
    let reference = reference_tip(load);
    let mut runs = Vec::new();
    let mut needed = None;
    // The previous default, beside the default, where they differ.
    let own_path = scheme != Scheme::Midpoint && options.strategy() == Strategy::LoadPath;
    let tip_error = |solution: &rodcore::solution::Solution| -> Result<f64, String> {
        let tip = solution.nodes().last().map(|r| r.r).ok_or("no nodes")?;
        Ok(
            ((tip[0] - reference[0]).powi(2) + tip[1].powi(2) + (tip[2] - reference[1]).powi(2))
                .sqrt(),
        )
    };
    for &n in meshes {
        let mut times = Vec::new();
        let mut own_times = Vec::new();
        let mut last = None;
        let mut own_last = None;
        for _ in 0..reps.max(1) {
            let scene = scenes::cantilever_scheme(n, load, scheme)?;
            let t = Instant::now();
            let solution =
                rodcore::solution::solve(scene.model, &spanrod::kernels::Generated, options)
                    .map_err(|e| format!("cantilever n = {n}: {e}"))?;
            times.push(t.elapsed().as_secs_f64());
            last = Some(solution);
            if own_path {
                let scene = scenes::cantilever_scheme(n, load, scheme)?;
                let t = Instant::now();
                let solution = rodcore::solution::solve_on_own_path(
                    scene.model,
                    &spanrod::kernels::Generated,
                    options,
                )
                .map_err(|e| format!("cantilever n = {n}, own path: {e}"))?;
                own_times.push(t.elapsed().as_secs_f64());
                own_last = Some(solution);
            }
        }
        let solution = last.ok_or("no run")?;
        let err = tip_error(&solution)?;
        let own_path_tip_error = own_last.as_ref().map(tip_error).transpose()?;
        runs.push(MeshRun {
            elements: n,
            tip_error: err,
            seconds: median(&mut times),
            iterations: solution.report.iterations.len(),
            predicted: solution.predictor.is_some(),
            path_iterations: solution.predictor.as_ref().map(|p| p.path.iterations.len()),
            correction_iterations: solution
                .predictor
                .as_ref()
                .map(|p| p.correction.iterations.len()),
            own_path_seconds: own_last.as_ref().map(|_| median(&mut own_times)),
            own_path_iterations: own_last.as_ref().map(|s| s.report.iterations.len()),
            own_path_tip_error,
        });
        if err < GOAL {
            let scene = scenes::cantilever_scheme(n, load, scheme)?;
            let mut system = System::new(scene.model, &spanrod::kernels::Generated);
            let (iteration, _, _) =
                newton_iteration_seconds(&mut system, &solution.x, options, reps.max(5))?;
            needed = runs.last().map(|r| (r.elements, r.seconds, iteration));
            break;
        }
    }
    Ok(Comparison {
        scheme: scheme.name(),
        load,
        reference_tip: reference,
        runs,
        elements_needed: needed.map(|n| n.0),
        seconds_needed: needed.map(|n| n.1),
        iteration_seconds_needed: needed.map(|n| n.2),
    })
}
