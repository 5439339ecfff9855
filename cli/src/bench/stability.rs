//! What the stability count costs (`docs/solver.md`, "Stability", "Cost"):
//! the same load path solved with and without the stability bookkeeping
//! (`Options::with_stability_tracking`), per Newton iteration, side by side
//! in one run; the lateral sector's share of it; and a critical-load
//! computation (`spanrod buckle`) against one `solve` of the same scene.

use super::scenes::{self, Scene};
use super::timing::{self, median};
use rodcore::assembly::System;
use rodcore::newton::sector::SectorPlan;
use rodcore::newton::{Newton, Options};
use rodcore::rod::Section;
use serde::Serialize;
use spanrod::kernels::Generated;
use std::hint::black_box;
use std::time::Instant;

/// The cantilevers' mesh: the bench cantilever's (`cantilever::compare`)
/// first midpoint mesh that meets the 1e-6 m tip error.
pub const CANTILEVER_ELEMENTS: usize = 640;
/// The landing string's mesh, as for the kernel share.
pub const LANDING_ELEMENTS: usize = super::SHARE_ELEMENTS;

/// One way of solving a scene, timed.
#[derive(Clone, Debug, Serialize)]
pub struct Run {
    /// Median wall seconds of `Newton::solve` from the scene's start (the
    /// system and the pattern's analysis built before the clock starts).
    pub seconds: f64,
    /// Newton iterations of the solve (`SolveReport::iterations`).
    pub iterations: usize,
    /// Factorisations of the solve (`SolveReport::factorizations`).
    pub factorizations: usize,
    /// Converged points of the load path (`SolveReport::path`).
    pub path_points: usize,
    /// `seconds / iterations`.
    pub seconds_per_iteration: f64,
    /// The same solve's median time on the CPU (`timing::thread_cpu_seconds`:
    /// leaves out the time the thread waited for a CPU on the shared
    /// machine), over `iterations`; `None` where the OS does not say.
    pub cpu_seconds_per_iteration: Option<f64>,
    /// The answer's `stability` (`"stable"`, `"unstable"`, `"undetermined"`).
    pub stability: &'static str,
}

/// The stability bookkeeping's cost on one scene.
#[derive(Clone, Debug, Serialize)]
pub struct Bookkeeping {
    pub scene: &'static str,
    pub elements: usize,
    /// Whether the model can have an axisymmetric state (every section with
    /// `A = B`: the lateral sector's determinant is taken at axisymmetric
    /// points, `rodcore::newton::sector`).
    pub sector: bool,
    /// The default solve (`stability_tracking` on).
    pub tracked: Run,
    /// The same solve with `Options::with_stability_tracking(false)`.
    pub untracked: Run,
    /// `tracked.seconds_per_iteration / untracked.seconds_per_iteration`.
    pub ratio_per_iteration: f64,
    /// The same ratio on the CPU (`cpu_seconds_per_iteration`).
    pub ratio_per_iteration_cpu: Option<f64>,
    /// `tracked.seconds / untracked.seconds`.
    pub ratio_per_solve: f64,
    /// The largest difference of a node's position between the two answers
    /// (m): the same equilibrium, whether or not its stability is counted.
    pub position_difference: f64,
    /// One look at the lateral sector at the solution
    /// (`SectorPlan::determinant`: the straightness test, and where the
    /// state is axisymmetric the sector's assembly and determinant), median
    /// seconds on the CPU (wall where the OS does not say); `None` where the
    /// model cannot have an axisymmetric state.
    pub sector_seconds_per_point: Option<f64>,
    /// Whether the solution is axisymmetric (the sector's determinant was
    /// taken there).
    pub axisymmetric: Option<bool>,
    /// One Newton iteration at the converged state as `Newton` runs it
    /// (median seconds on the CPU, wall where the OS does not say).
    pub newton_iteration_seconds: f64,
}

/// `spanrod buckle` against one `solve` of the same scene.
#[derive(Clone, Debug, Serialize)]
pub struct CriticalLoadCost {
    pub scene: &'static str,
    pub elements: usize,
    /// The largest multiplier searched and the modes computed.
    pub up_to: f64,
    pub modes: usize,
    /// Median wall seconds of `spanrod::buckle::critical_loads`.
    pub buckle_seconds: f64,
    /// Median wall seconds of `Scene::solve` at the scene's own loads (what
    /// `spanrod solve` runs).
    pub solve_seconds: f64,
    /// `buckle_seconds / solve_seconds`.
    pub ratio: f64,
    pub critical_loads: usize,
    /// Newton iterations of the buckle's load path and of the solve.
    pub buckle_path_iterations: usize,
    pub solve_iterations: usize,
}

/// The stability section of the report.
#[derive(Clone, Debug, Serialize)]
pub struct StabilityCost {
    pub bookkeeping: Vec<Bookkeeping>,
    /// The largest ratio per iteration over the scenes: on the CPU
    /// (`ratio_per_iteration_cpu`) where the OS says, else on the wall clock.
    pub worst_ratio_per_iteration: f64,
    pub critical_load: CriticalLoadCost,
}

/// The bench cantilever (`scenes::cantilever`, `A = B`) with `A = 1`,
/// `B = 2` N m² instead: its plane of bending is the weaker one, the
/// answer the same, and there is no lateral sector.
fn cantilever_unequal(elements: usize) -> Result<Scene, String> {
    let c = scenes::cantilever(elements, 5.0);
    let section = Section {
        a: 1.0,
        b: 2.0,
        c: 1.0,
    };
    let rod = rodcore::rod::Rod::uniform(c.model.rod().length(), elements, section)
        .map_err(|e| e.to_string())?;
    let model = rodcore::model::Model::new(rod, c.model.ends().clone(), vec![])
        .map_err(|e| e.to_string())?;
    let (start, _) = rodcore::start::strategy(&model);
    Ok(Scene {
        name: "cantilever A != B",
        model,
        start,
        ..c
    })
}

/// `examples/catenary.toml` (both ends pinned, weight, `A = B`) on its own mesh.
fn catenary() -> Result<Scene, String> {
    let scene =
        spanrod::scene::Scene::from_toml_str(include_str!("../../../examples/catenary.toml"))
            .map_err(|e| format!("examples/catenary.toml: {e}"))?;
    let model = scene.model().map_err(|e| e.to_string())?;
    let (start, _) = rodcore::start::strategy(&model);
    Ok(Scene {
        name: "catenary",
        model,
        start,
        options: Options::default(),
    })
}

/// The clamped-free column of `cli/tests/buckle.rs`: L = 10 m, A = 100,
/// B = 200, C = 80 N m², a dead compressive tip load of 1 N, 1024 midpoint
/// elements.
const COLUMN: &str = "[rod]\nlength = 10.0\nelements = 1024\n[section]\n\
    bending_stiffness_1 = 100.0\nbending_stiffness_2 = 200.0\ntorsional_stiffness = 80.0\n\
    [ends.p0]\npreset = \"clamped\"\nposition = [0.0, 0.0, 0.0]\ntangent = [0.0, 0.0, 1.0]\n\
    roll = 0.0\n[ends.pl]\npreset = \"free\"\nposition = [0.0, 0.0, 10.0]\n\
    tangent = [0.0, 0.0, 1.0]\nroll = 0.0\nz = { force = -1.0 }\n";

/// Wall and CPU seconds (`None`: the OS does not say) of `f`.
fn clocked<T>(f: impl FnOnce() -> T) -> (T, f64, Option<f64>) {
    let c0 = timing::thread_cpu_seconds();
    let t0 = Instant::now();
    let out = f();
    let wall = t0.elapsed().as_secs_f64();
    let cpu = c0.and_then(|c0| Some(timing::thread_cpu_seconds()? - c0));
    (out, wall, cpu)
}

/// One timed `Newton::solve` of `scene` with `options`: its run, wall and
/// CPU seconds.
fn solve_once(scene: &Scene, options: Options) -> Result<(Run, Option<f64>, Vec<f64>), String> {
    let mut system = System::new(scene.model.clone(), &Generated);
    let mut newton = Newton::new(&mut system, options).map_err(|e| e.to_string())?;
    let (result, seconds, cpu) = clocked(|| newton.solve(&scene.start));
    let (x, report) = result.map_err(|e| format!("{}: {e}", scene.name))?;
    let iterations = report.iterations.len();
    Ok((
        Run {
            seconds,
            iterations,
            factorizations: report.factorizations,
            path_points: report.path.len(),
            seconds_per_iteration: seconds / iterations.max(1) as f64,
            cpu_seconds_per_iteration: None,
            stability: report.stability.name(),
        },
        cpu,
        x,
    ))
}

/// The scene solved with and without the bookkeeping, alternating, `reps`
/// times each; medians.
fn bookkeeping(scene: &Scene, reps: usize) -> Result<Bookkeeping, String> {
    let on = scene.options;
    let off = on.with_stability_tracking(false);
    // One untimed solve of each: the caches warm, the allocator settled.
    solve_once(scene, on)?;
    solve_once(scene, off)?;
    // Wall and CPU seconds of each solve, with and without.
    let mut times: [(Vec<f64>, Vec<f64>); 2] = Default::default();
    let mut runs: [Option<Run>; 2] = [None, None];
    let mut states: [Vec<f64>; 2] = Default::default();
    for _ in 0..reps.max(1) {
        for (i, options) in [on, off].into_iter().enumerate() {
            let (run, cpu, x) = solve_once(scene, options)?;
            times[i].0.push(run.seconds);
            times[i].1.extend(cpu);
            runs[i] = Some(run);
            states[i] = x;
        }
    }
    let layout = scene.model.layout();
    let position_difference = (0..layout.nodes())
        .flat_map(|i| {
            let o = layout.node_offset(i);
            (o..o + 3).map(|k| (states[0][k] - states[1][k]).abs())
        })
        .fold(0.0f64, f64::max);
    let [(mut w_on, mut c_on), (mut w_off, mut c_off)] = times;
    let finish = |run: Option<Run>, w: &mut [f64], c: &mut [f64]| -> Result<Run, String> {
        let mut run = run.ok_or("no run")?;
        let its = run.iterations.max(1) as f64;
        run.seconds = median(w);
        run.seconds_per_iteration = run.seconds / its;
        run.cpu_seconds_per_iteration = (c.len() == w.len()).then(|| median(c) / its);
        Ok(run)
    };
    let [run_on, run_off] = runs;
    let tracked = finish(run_on, &mut w_on, &mut c_on)?;
    let untracked = finish(run_off, &mut w_off, &mut c_off)?;
    let x = timing::converge(scene, &Generated).map_err(|e| format!("{}: {e}", scene.name))?;
    let (sector, sector_seconds_per_point, axisymmetric) = match sector_seconds(scene, &x, reps)? {
        Some((seconds, symmetric)) => (true, Some(seconds), Some(symmetric)),
        None => (false, None, None),
    };
    let mut system = System::new(scene.model.clone(), &Generated);
    let (wall, cpu, _) = timing::newton_iteration_seconds(&mut system, &x, on, reps.max(5))?;
    let newton_iteration_seconds = cpu.unwrap_or(wall);
    let ratio_per_iteration_cpu = tracked
        .cpu_seconds_per_iteration
        .zip(untracked.cpu_seconds_per_iteration)
        .map(|(a, b)| a / b);
    Ok(Bookkeeping {
        scene: scene.name,
        elements: scene.model.layout().elements,
        sector,
        ratio_per_iteration: tracked.seconds_per_iteration / untracked.seconds_per_iteration,
        ratio_per_iteration_cpu,
        position_difference,
        ratio_per_solve: tracked.seconds / untracked.seconds,
        tracked,
        untracked,
        sector_seconds_per_point,
        axisymmetric,
        newton_iteration_seconds,
    })
}

/// Median seconds of one look at the lateral sector at `x` (full load),
/// and whether `x` is axisymmetric; `None` when the model has no sector.
fn sector_seconds(scene: &Scene, x: &[f64], reps: usize) -> Result<Option<(f64, bool)>, String> {
    let mut system = System::new(scene.model.clone(), &Generated);
    let Some(mut plan) = SectorPlan::new(&system) else {
        return Ok(None);
    };
    let mut t = Vec::new();
    let mut symmetric = false;
    for _ in 0..reps.max(5) {
        let (d, wall, cpu) = clocked(|| plan.determinant(&mut system, x, 1.0));
        symmetric = d.is_some();
        black_box(d);
        t.push(cpu.unwrap_or(wall));
    }
    Ok(Some((median(&mut t), symmetric)))
}

/// The critical loads of the column up to 40 times its tip load, one mode
/// (`spanrod buckle column.toml --up-to 40 --modes 1`), against one
/// `spanrod solve` of it, alternating, `reps` times each; medians.
fn critical_load(reps: usize) -> Result<CriticalLoadCost, String> {
    let scene = spanrod::scene::Scene::from_toml_str(COLUMN).map_err(|e| e.to_string())?;
    let (up_to, modes) = (40.0, 1);
    let (mut tb, mut ts) = (Vec::new(), Vec::new());
    let (mut found, mut path_iterations, mut solve_iterations) = (0, 0, 0);
    for _ in 0..reps.max(1) {
        let t = Instant::now();
        let b = spanrod::buckle::critical_loads(&scene, up_to, modes, Options::default())
            .map_err(|e| format!("buckle: {e}"))?;
        tb.push(t.elapsed().as_secs_f64());
        found = b.critical_loads.len();
        path_iterations = b.report.iterations.len();
        let t = Instant::now();
        let s = scene
            .solve(Options::default())
            .map_err(|e| format!("solve: {e}"))?;
        ts.push(t.elapsed().as_secs_f64());
        solve_iterations = s.solution().report.iterations.len();
    }
    let (buckle_seconds, solve_seconds) = (median(&mut tb), median(&mut ts));
    Ok(CriticalLoadCost {
        scene: "clamped-free column (cli/tests/buckle.rs)",
        elements: 1024,
        up_to,
        modes,
        buckle_seconds,
        solve_seconds,
        ratio: buckle_seconds / solve_seconds,
        critical_loads: found,
        buckle_path_iterations: path_iterations,
        solve_iterations,
    })
}

/// The column of `COLUMN` with `A = B` = 100 N m² on 640 elements under
/// half its critical tip load (`pi² A / (4 L²)`): a straight path, whose
/// points are all axisymmetric, so the sector's determinant is taken at
/// each.
fn straight_column() -> Result<Scene, String> {
    let load = 0.5 * std::f64::consts::PI.powi(2) * 100.0 / (4.0 * 100.0);
    let text = COLUMN
        .replace("elements = 1024", "elements = 640")
        .replace(
            "bending_stiffness_1 = 100.0\nbending_stiffness_2 = 200.0",
            "bending_stiffness = 100.0",
        )
        .replace(
            "z = { force = -1.0 }",
            &format!("z = {{ force = -{load} }}"),
        );
    let scene = spanrod::scene::Scene::from_toml_str(&text).map_err(|e| e.to_string())?;
    let model = scene.model().map_err(|e| e.to_string())?;
    let (start, _) = rodcore::start::strategy(&model);
    Ok(Scene {
        name: "column A = B, 0.5 P_cr",
        model,
        start,
        options: Options::default(),
    })
}

/// The stability section: the bookkeeping on the cantilever with `A != B`
/// and with `A = B`, the catenary, the landing string and a straight
/// column with `A = B`, and the critical loads of the column.
pub fn run(quick: bool) -> Result<StabilityCost, String> {
    let reps = if quick { 5 } else { 15 };
    let scenes = [
        cantilever_unequal(CANTILEVER_ELEMENTS)?,
        Scene {
            name: "cantilever A = B",
            ..scenes::cantilever(CANTILEVER_ELEMENTS, 5.0)
        },
        catenary()?,
        scenes::landing_string_scene(LANDING_ELEMENTS)?,
        straight_column()?,
    ];
    let mut bookkeeping_runs = Vec::new();
    for scene in &scenes {
        let b = bookkeeping(scene, reps)?;
        super::note(&format!(
            "stability bookkeeping, {}: {:.3} per iteration",
            b.scene, b.ratio_per_iteration
        ));
        bookkeeping_runs.push(b);
    }
    let critical_load = critical_load(if quick { 1 } else { 3 })?;
    super::note(&format!(
        "critical loads against one solve: {:.1}",
        critical_load.ratio
    ));
    Ok(StabilityCost {
        worst_ratio_per_iteration: bookkeeping_runs
            .iter()
            .map(|b| b.ratio_per_iteration_cpu.unwrap_or(b.ratio_per_iteration))
            .fold(f64::NAN, f64::max),
        bookkeeping: bookkeeping_runs,
        critical_load,
    })
}
