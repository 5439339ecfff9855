//! What the eigenvalue-pair test of sections with `A = B` costs
//! (`benches/README.md`, "The pair test"; `rodcore::newton::sector`): the
//! same scene solved cold as `spanrod solve` solves it with `A = B`, where
//! the solver derives the lateral sector's plan and looks at the sector at
//! every point of the path, and with `A` nudged by a relative 1e-8, where
//! the section is not isotropic and no plan is derived, side by side in one
//! run, alternating. The parts of the test are timed apart: deriving the
//! plan (`SectorPlan::new`), one sector determinant at the solved state, and
//! a new plan's first one (which derives its blocks and slots).
//! Times are seconds (s), ratios dimensionless.

use super::timing::median;
use rodcore::assembly::System;
use rodcore::model::Model;
use rodcore::newton::Options;
use rodcore::newton::sector::SectorPlan;
use serde::Serialize;
use spanrod::kernels::Generated;
use std::hint::black_box;
use std::time::Instant;

/// The 3D cantilever of the scipy baseline with an isotropic section
/// (`A = B = 2 N m²`, `C = 0.8 N m²`, 1 m, clamped, tip force (3, 2, -1) N):
/// it bends at the first load step, so the test derives its plan and looks
/// at straight states only at the path's start.
fn cantilever(nudge: f64) -> String {
    format!(
        "[rod]\nlength = 1.0\nelements = 4\nscheme = \"midpoint\"\n\
         [section]\nbending_stiffness_1 = {a:?}\nbending_stiffness_2 = 2.0\ntorsional_stiffness = 0.8\n\
         [ends.p0]\npreset = \"clamped\"\nposition = [0.0, 0.0, 0.0]\n\
         [ends.pl]\npreset = \"free\"\nx = {{ force = 3.0 }}\ny = {{ force = 2.0 }}\nz = {{ force = -1.0 }}\n",
        a = 2.0 * (1.0 + nudge)
    )
}

/// The same rod as a column under half its Euler load along its axis
/// (`P = 2.5 N` against `π² A / 4 L² = 4.93 N`): the path stays straight,
/// so the sector's determinant is taken at every point of it.
fn column(nudge: f64) -> String {
    format!(
        "[rod]\nlength = 1.0\nelements = 4\nscheme = \"midpoint\"\n\
         [section]\nbending_stiffness_1 = {a:?}\nbending_stiffness_2 = 2.0\ntorsional_stiffness = 0.8\n\
         [ends.p0]\npreset = \"clamped\"\nposition = [0.0, 0.0, 0.0]\n\
         [ends.pl]\npreset = \"free\"\nz = {{ force = -2.5 }}\n",
        a = 2.0 * (1.0 + nudge)
    )
}

/// A scene's TOML text with `A` nudged by the given relative amount.
type Scene = fn(f64) -> String;

/// The nudge of `A` that turns the test off.
pub const NUDGE: f64 = 1e-8;
/// The meshes.
pub const ELEMENTS: [usize; 4] = [4, 16, 64, 256];

fn model(scene: &str, elements: usize) -> Result<Model, String> {
    let mut t: toml::Table = toml::from_str(scene).map_err(|e| e.to_string())?;
    let rod = t
        .get_mut("rod")
        .and_then(|r| r.as_table_mut())
        .ok_or("the scene has no [rod] table")?;
    rod.insert("elements".into(), toml::Value::Integer(elements as i64));
    let scene =
        spanrod::scene::Scene::from_value(toml::Value::Table(t)).map_err(|e| e.to_string())?;
    scene.model().map_err(|e| e.to_string())
}

/// One scene on one mesh.
#[derive(Clone, Debug, Serialize)]
pub struct PairTestRun {
    pub scene: &'static str,
    pub elements: usize,
    /// Median seconds of `rodcore::solution::solve` from a cold start
    /// (the model built before the clock starts), `A = B`.
    pub isotropic_seconds: f64,
    /// The same with `A` nudged by [`NUDGE`] (no pair test).
    pub nudged_seconds: f64,
    /// `isotropic_seconds / nudged_seconds - 1`: the test's share of a solve.
    pub overhead: f64,
    /// Newton iterations of each (the same path when they agree).
    pub isotropic_iterations: usize,
    pub nudged_iterations: usize,
    /// Factorisations of `J` of each (`SolveReport::factorizations`: the
    /// iterations' and the survey's).
    pub isotropic_factorizations: usize,
    pub nudged_factorizations: usize,
    /// Median seconds of `SectorPlan::new` on the isotropic system.
    pub plan_seconds: f64,
    /// Median seconds of one `SectorPlan::determinant` at the solved state
    /// (`None` where the state is not axisymmetric: the bent cantilever).
    pub determinant_seconds: Option<f64>,
    /// Median seconds of a new plan's first determinant there, which also
    /// derives the plan's blocks and slots.
    pub first_determinant_seconds: Option<f64>,
    /// Median seconds of the residual and Jacobian evaluation
    /// (`System::evaluate_raw`) there: the part of a determinant that
    /// repeats the evaluation the survey's factorisation made; the rest is
    /// the blocks turned into the adapted bases and the band LU of `S`.
    pub evaluation_seconds: f64,
}

fn run_one(
    name: &'static str,
    scene: Scene,
    elements: usize,
    reps: usize,
) -> Result<PairTestRun, String> {
    let iso = model(&scene(0.0), elements)?;
    let nudged = model(&scene(NUDGE), elements)?;
    let solve = |m: &Model| {
        let m = m.clone();
        let t0 = Instant::now();
        let s = rodcore::solution::solve(m, &Generated, Options::default())
            .map_err(|e| format!("{name}: {e}"))?;
        Ok::<_, String>((t0.elapsed().as_secs_f64(), s))
    };
    let (mut ti, mut tn) = (Vec::with_capacity(reps), Vec::with_capacity(reps));
    let (mut iso_its, mut nudged_its) = (0, 0);
    let (mut iso_factors, mut nudged_factors) = (0, 0);
    let mut x = Vec::new();
    for _ in 0..reps {
        let (t, s) = solve(&iso)?;
        ti.push(t);
        iso_its = s.report.iterations.len();
        iso_factors = s.report.factorizations;
        x = s.x;
        let (t, s) = solve(&nudged)?;
        tn.push(t);
        nudged_its = s.report.iterations.len();
        nudged_factors = s.report.factorizations;
        black_box(s);
    }
    let mut system = System::new(iso, &Generated);
    let mut plan_times = Vec::with_capacity(reps);
    let mut plan = None;
    for _ in 0..reps {
        let t0 = Instant::now();
        let p = SectorPlan::new(&system);
        plan_times.push(t0.elapsed().as_secs_f64());
        plan = p;
    }
    let mut plan = plan.ok_or_else(|| format!("{name}: no sector plan for A = B"))?;
    let (determinant_seconds, first_determinant_seconds) =
        match plan.determinant(&mut system, &x, 1.0) {
            Some(_) => {
                let mut t = Vec::with_capacity(reps);
                for _ in 0..reps {
                    let t0 = Instant::now();
                    black_box(plan.determinant(&mut system, &x, 1.0));
                    t.push(t0.elapsed().as_secs_f64());
                }
                let mut first = Vec::with_capacity(reps);
                for _ in 0..reps {
                    let mut fresh = SectorPlan::new(&system)
                        .ok_or_else(|| format!("{name}: no sector plan for A = B"))?;
                    let t0 = Instant::now();
                    black_box(fresh.determinant(&mut system, &x, 1.0));
                    first.push(t0.elapsed().as_secs_f64());
                }
                (Some(median(&mut t)), Some(median(&mut first)))
            }
            None => (None, None),
        };
    let evaluation_seconds = {
        let (mut res, mut vals) = (vec![0.0; system.unknowns()], vec![0.0; system.nnz()]);
        let mut t = Vec::with_capacity(reps);
        for _ in 0..reps {
            let t0 = Instant::now();
            system.evaluate_raw(&x, 1.0, &mut res, Some(&mut vals));
            t.push(t0.elapsed().as_secs_f64());
            black_box(&vals);
        }
        median(&mut t)
    };
    let (isotropic_seconds, nudged_seconds) = (median(&mut ti), median(&mut tn));
    Ok(PairTestRun {
        scene: name,
        elements,
        isotropic_seconds,
        nudged_seconds,
        overhead: isotropic_seconds / nudged_seconds - 1.0,
        isotropic_iterations: iso_its,
        nudged_iterations: nudged_its,
        isotropic_factorizations: iso_factors,
        nudged_factorizations: nudged_factors,
        plan_seconds: median(&mut plan_times),
        determinant_seconds,
        first_determinant_seconds,
        evaluation_seconds,
    })
}

/// Everything `spanrod bench --only sector` reports.
#[derive(Clone, Debug, Serialize)]
pub struct SectorCost {
    pub units: &'static str,
    pub quick: bool,
    pub nudge: f64,
    pub runs: Vec<PairTestRun>,
    pub seconds: f64,
}

/// Runs the pair-test figures (`quick`: fewer repetitions).
pub fn run(quick: bool) -> Result<SectorCost, String> {
    let t0 = Instant::now();
    let mut runs = Vec::new();
    let scenes: [(&'static str, Scene); 2] = [("cantilever3d", cantilever), ("column", column)];
    for (name, scene) in scenes {
        for elements in ELEMENTS {
            let reps = match (quick, elements) {
                (true, n) if n >= 256 => 5,
                (true, _) => 21,
                (false, n) if n >= 256 => 41,
                (false, _) => 201,
            };
            runs.push(run_one(name, scene, elements, reps)?);
        }
    }
    Ok(SectorCost {
        units: "seconds (s); ratios dimensionless",
        quick,
        nudge: NUDGE,
        runs,
        seconds: t0.elapsed().as_secs_f64(),
    })
}
