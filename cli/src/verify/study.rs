//! The studies of `spanrod verify`: which cases, schemes, meshes, starts and
//! kernel sets each one runs, and the solve of one run.

use super::cases::{Case, STATIONS, errors};
use rodcore::kernel::KernelSet;
use rodcore::newton::Options;
use rodcore::reference::Reference;
use rodcore::scheme::Scheme;
use rodcore::solution::{Solution, direct, solve, solve_from};
use serde::Serialize;
use spanrod::kernels::Generated;
use std::fmt;
use std::str::FromStr;
use std::time::Instant;

/// A command case of `spanrod verify` (the JSON `study` field).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Study {
    Circle,
    Helix,
    Convergence,
    Price,
    Cantilever,
    Catenary,
    /// A line on a rigid seabed against the elastic seabed catenary: its rows
    /// are `Verification::seabed` ([`super::seabed`]), not runs.
    Seabed,
    /// A drill string in a wellbore against the soft string: its rows are
    /// `Verification::wellbore` ([`super::wellbore`]), not runs.
    Wellbore,
}

impl Study {
    /// Every study, in the order `all` runs them.
    pub const ALL: [Study; 6] = [
        Study::Circle,
        Study::Helix,
        Study::Convergence,
        Study::Price,
        Study::Cantilever,
        Study::Catenary,
    ];

    /// Every study a case name may name: [`Study::ALL`] and `seabed`, which
    /// runs only when named (its rows are forces and laid lengths, not the
    /// position errors of the committed full run, `docs/verification.md`).
    pub const NAMED: [Study; 8] = [
        Study::Circle,
        Study::Helix,
        Study::Convergence,
        Study::Price,
        Study::Cantilever,
        Study::Catenary,
        Study::Seabed,
        Study::Wellbore,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Study::Circle => "circle",
            Study::Helix => "helix",
            Study::Convergence => "convergence",
            Study::Price => "price",
            Study::Cantilever => "cantilever",
            Study::Catenary => "catenary",
            Study::Seabed => "seabed",
            Study::Wellbore => "wellbore",
        }
    }
}

impl fmt::Display for Study {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A case name that is not a study (nor `all`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownStudy(pub String);

impl fmt::Display for UnknownStudy {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = Study::NAMED.iter().map(|s| s.name()).collect();
        write!(
            f,
            "unknown case \"{}\": expected one of {}, all",
            self.0,
            names.join(", ")
        )
    }
}

impl std::error::Error for UnknownStudy {}

impl FromStr for Study {
    type Err = UnknownStudy;

    fn from_str(s: &str) -> Result<Study, UnknownStudy> {
        Study::NAMED
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| UnknownStudy(s.to_string()))
    }
}

/// How a run starts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Start {
    /// The solver's own starting strategy and load path.
    Strategy,
    /// The exact continuum field at the nodes, plain Newton at full load.
    Warm,
}

impl Start {
    pub fn name(self) -> &'static str {
        match self {
            Start::Strategy => "strategy",
            Start::Warm => "warm",
        }
    }
}

/// Which kernels assemble the system.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Kernels {
    /// `spanrod::kernels::Generated` (rodgen's emitted code).
    Generated,
    /// `rodcore::reference::Reference` (num-dual).
    Reference,
}

impl Kernels {
    pub fn name(self) -> &'static str {
        match self {
            Kernels::Generated => "generated",
            Kernels::Reference => "reference",
        }
    }

    fn set(self) -> &'static dyn KernelSet {
        match self {
            Kernels::Generated => &Generated,
            Kernels::Reference => &Reference,
        }
    }
}

/// The error at one station.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct StationError {
    /// Arc length (m).
    pub s_m: f64,
    /// Distance to the exact position (m); `None` when no node lies at `s`.
    pub error_m: Option<f64>,
}

/// One solve (or, for `price`, the median of several).
#[derive(Clone, Debug, Serialize)]
pub struct Run {
    /// The physical case.
    pub case: &'static str,
    /// The command case that ran it.
    pub study: &'static str,
    pub params: serde_json::Value,
    pub scheme: String,
    /// Elements.
    pub n: usize,
    pub converged: bool,
    /// `ok` (converged, and where the study also runs a warm start on the same
    /// mesh, to its equilibrium), `other` (converged to another equilibrium
    /// than the warm-started one: see `equilibrium`), `unconfirmed` (converged,
    /// but the warm-started run it is compared with did not), or `failed` (did
    /// not converge).
    pub status: &'static str,
    /// Largest nodal distance to the exact solution (m); `None` if not converged.
    pub max_error_m: Option<f64>,
    pub station_errors: Vec<StationError>,
    /// Wall time of the solve (s); for `price`, the median over the repetitions.
    pub seconds: f64,
    pub repetitions: usize,
    /// Newton iterations (all load steps).
    pub iterations: usize,
    pub kernels: &'static str,
    pub start: &'static str,
    /// Final scaled residual.
    pub residual: Option<f64>,
    /// Why the solve failed (the solver's error), if it did.
    pub error: Option<String>,
    /// For strategy runs (helix, cantilever, catenary): which equilibrium was
    /// reached, against the warm-started run on the same mesh.
    pub equilibrium: Option<String>,
    /// Largest nodal distance to the warm-started discrete solution on the same
    /// mesh (m): zero when the strategy found the same discrete equilibrium.
    pub distance_to_warm_m: Option<f64>,
    /// Node positions (m), for the plots.
    #[serde(skip)]
    pub positions: Vec<(f64, [f64; 3])>,
    #[serde(skip)]
    pub physical: Option<Case>,
}

/// The observed orders of one mesh series.
#[derive(Clone, Debug, Serialize)]
pub struct Orders {
    pub case: &'static str,
    pub study: &'static str,
    pub params: serde_json::Value,
    pub scheme: String,
    pub kernels: &'static str,
    pub start: &'static str,
    /// The meshes of the series.
    pub n: Vec<usize>,
    /// Between successive meshes: `ln(e_i / e_{i+1}) / ln(n_{i+1} / n_i)` of the
    /// maximum position error; `None` where a run did not converge.
    pub observed_order: Vec<Option<f64>>,
}

/// Meshes and repetitions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Settings {
    /// Fewer meshes and repetitions.
    pub quick: bool,
}

impl Settings {
    pub fn paper_meshes(&self) -> &'static [usize] {
        if self.quick {
            &[20, 40]
        } else {
            &[20, 40, 80, 160]
        }
    }

    /// Meshes of the helix's strategy runs: a run that does not reach the helix
    /// spends its whole load path (seconds at n = 160), so only the paper's
    /// coarse meshes, n = 40 being the goal's.
    pub fn helix_strategy_meshes(&self) -> &'static [usize] {
        if self.quick { &[40] } else { &[20, 40] }
    }

    pub fn convergence_meshes(&self) -> &'static [usize] {
        if self.quick {
            &[10, 20, 40, 80, 160]
        } else {
            &[10, 20, 40, 80, 160, 320, 640, 1280]
        }
    }

    pub fn cantilever_meshes(&self) -> &'static [usize] {
        if self.quick {
            &[10, 20, 40, 80]
        } else {
            &[10, 20, 40, 80, 160, 320]
        }
    }

    pub fn catenary_meshes(&self) -> &'static [usize] {
        if self.quick {
            &[10, 20, 40]
        } else {
            &[10, 20, 40, 80, 160]
        }
    }

    pub fn repetitions(&self) -> usize {
        if self.quick { 3 } else { 5 }
    }
}

/// The paper's circle moments (N m).
pub const CIRCLE_MOMENTS: [f64; 4] = [2.5, 5.0, 7.5, 10.0];
/// The paper's helix pairs (R in m, th in deg).
pub const HELIX_PAIRS: [(f64, f64); 4] = [(2.0, 15.0), (3.0, 30.0), (4.0, 45.0), (5.0, 60.0)];
/// Cantilever load parameters `P L² / EI`.
pub const CANTILEVER_LOADS: [f64; 4] = [1.0, 2.0, 5.0, 10.0];
/// Catenary weights per length (N/m): the heavier, the more cable-like the rod
/// (bending length `sqrt(A / H)` from 0.30 m to 0.095 m).
pub const CATENARY_WEIGHTS: [f64; 2] = [100.0, 1000.0];
/// The convergence and price cases.
pub const CONVERGENCE_CASES: [Case; 2] = [
    Case::Circle { moment: 2.5 },
    Case::Helix {
        radius: 5.0,
        nutation_deg: 60.0,
    },
];

/// Scaled-residual tolerance of warm runs. The exact continuum field already
/// satisfies the discrete equations to `O(h³)` per element: with the default
/// 1e-10 a fine mesh (circle, n = 1280) "converges" at the start without a single
/// Newton step and reports the continuum's zero error. Near round-off instead,
/// the measured error is the discrete solution's.
pub const WARM_TOLERANCE: f64 = 1e-13;

fn warm_options() -> Options {
    direct()
        .with_tolerance(WARM_TOLERANCE)
        .expect("WARM_TOLERANCE is a valid tolerance")
}

/// One solve of `case` with `scheme` on `n` elements.
pub fn run_one(
    study: Study,
    case: Case,
    scheme: Scheme,
    n: usize,
    kernels: Kernels,
    start: Start,
) -> (Run, Option<Solution>) {
    let mut run = Run {
        case: case.name(),
        study: study.name(),
        params: case.params(),
        scheme: scheme.name().to_string(),
        n,
        converged: false,
        status: STATUS_FAILED,
        max_error_m: None,
        station_errors: STATIONS
            .iter()
            .map(|&s| StationError {
                s_m: s,
                error_m: None,
            })
            .collect(),
        seconds: 0.0,
        repetitions: 1,
        iterations: 0,
        kernels: kernels.name(),
        start: start.name(),
        residual: None,
        error: None,
        equilibrium: None,
        distance_to_warm_m: None,
        positions: vec![],
        physical: Some(case),
    };
    let model = match case.model(scheme, n) {
        Ok(m) => m,
        Err(e) => {
            run.error = Some(e);
            return (run, None);
        }
    };
    let t0 = Instant::now();
    let result = match start {
        // Verification measures discretisation error down to 1e-10 m and below
        // (hermite6): the default tolerance's effect on positions (~1e-10 L)
        // would be a floor, so strategy runs converge as tightly as warm ones.
        Start::Strategy => solve(
            model,
            kernels.set(),
            Options::default()
                .with_tolerance(WARM_TOLERANCE)
                .expect("WARM_TOLERANCE is a valid tolerance"),
        ),
        Start::Warm => {
            let x0 = case.warm_start(&model);
            solve_from(model, kernels.set(), warm_options(), &x0)
        }
    };
    run.seconds = t0.elapsed().as_secs_f64();
    match result {
        Ok(sol) => {
            run.converged = true;
            run.status = STATUS_OK;
            run.iterations = sol.report.iterations.len();
            run.residual = Some(sol.report.residual);
            run.positions = sol.nodes().iter().map(|p| (p.s, p.r)).collect();
            let (max, stations) = errors(&case.exact(), &run.positions);
            run.max_error_m = Some(max);
            for (st, e) in run.station_errors.iter_mut().zip(stations) {
                st.error_m = e;
            }
            (run, Some(sol))
        }
        Err(e) => {
            run.iterations = e.report().map(|r| r.iterations.len()).unwrap_or(0);
            run.residual = e.report().map(|r| r.residual);
            run.error = Some(e.to_string());
            (run, None)
        }
    }
}

/// Largest nodal distance between two solutions on the same mesh (m).
fn distance(a: &Run, b: &Run) -> Option<f64> {
    if a.positions.len() != b.positions.len() || a.positions.is_empty() {
        return None;
    }
    Some(
        a.positions
            .iter()
            .zip(&b.positions)
            .map(|((_, p), (_, q))| {
                ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
            })
            .fold(0.0, f64::max),
    )
}

/// [`Run::status`] of a run that converged (to the warm-started equilibrium,
/// where there is one).
pub const STATUS_OK: &str = "ok";
/// [`Run::status`] of a run that converged to another equilibrium than the
/// warm-started run on the same mesh.
pub const STATUS_OTHER: &str = "other";
/// [`Run::status`] of a strategy run that converged where the warm-started run
/// on the same mesh did not: which equilibrium it found is not known.
pub const STATUS_UNCONFIRMED: &str = "unconfirmed";
/// [`Run::status`] of a run that did not converge.
pub const STATUS_FAILED: &str = "failed";

/// The strategy run of `case` on `n` elements, and which equilibrium it
/// reached: the one the warm-started run `warm` on the same mesh reached, or
/// another one, and how far from it. A strategy run may converge to another
/// equilibrium (the load paths fold); its status then says `other`, so that
/// "converged" is never read as "found the answer".
fn strategy_against(study: Study, case: Case, scheme: Scheme, n: usize, warm: &Run) -> Run {
    let (mut strategy, _) = run_one(study, case, scheme, n, Kernels::Generated, Start::Strategy);
    let discrete = match case {
        Case::Circle { .. } => "the discrete circle",
        Case::Helix { .. } => "the discrete helix",
        Case::Cantilever { .. } => "the discrete elastica",
        Case::Catenary { .. } => "the discrete catenary",
    };
    strategy.distance_to_warm_m = distance(&strategy, warm);
    strategy.equilibrium = Some(match (strategy.converged, strategy.distance_to_warm_m) {
        (false, _) => "none: the solve did not converge".to_string(),
        (true, Some(d)) if d <= SAME_EQUILIBRIUM_M => {
            format!("{discrete} (the warm-started equilibrium)")
        }
        (true, Some(d)) => {
            strategy.status = STATUS_OTHER;
            format!("another equilibrium, {d:.4} m from {discrete}")
        }
        (true, None) => {
            strategy.status = STATUS_UNCONFIRMED;
            "unknown: the warm-started run did not converge".to_string()
        }
    });
    strategy
}

/// The distance below which a strategy run is taken to have found the same
/// discrete equilibrium as the warm run (m): far below any discretisation error
/// reported here, far above the solver tolerance's effect on positions.
pub const SAME_EQUILIBRIUM_M: f64 = 1e-6;

fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Runs one study; `progress` is called after each run.
pub fn run_study(study: Study, settings: Settings, progress: &mut dyn FnMut(&Run)) -> Vec<Run> {
    let mut runs = Vec::new();
    let mut push = |run: Run, runs: &mut Vec<Run>| {
        progress(&run);
        runs.push(run);
    };
    match study {
        Study::Circle => {
            for moment in CIRCLE_MOMENTS {
                for scheme in Scheme::ALL {
                    for &n in settings.paper_meshes() {
                        let case = Case::Circle { moment };
                        let (run, _) =
                            run_one(study, case, scheme, n, Kernels::Generated, Start::Strategy);
                        push(run, &mut runs);
                    }
                }
            }
        }
        Study::Helix => {
            for (radius, nutation_deg) in HELIX_PAIRS {
                let case = Case::Helix {
                    radius,
                    nutation_deg,
                };
                for scheme in Scheme::ALL {
                    for &n in settings.paper_meshes() {
                        let (warm, _) =
                            run_one(study, case, scheme, n, Kernels::Generated, Start::Warm);
                        if !settings.helix_strategy_meshes().contains(&n) {
                            push(warm, &mut runs);
                            continue;
                        }
                        let strategy = strategy_against(study, case, scheme, n, &warm);
                        push(warm, &mut runs);
                        push(strategy, &mut runs);
                    }
                }
            }
        }
        Study::Convergence => {
            for case in CONVERGENCE_CASES {
                for scheme in Scheme::ALL {
                    for &n in settings.convergence_meshes() {
                        let (run, _) =
                            run_one(study, case, scheme, n, Kernels::Generated, Start::Warm);
                        push(run, &mut runs);
                    }
                }
            }
        }
        Study::Price => {
            for case in CONVERGENCE_CASES {
                for scheme in Scheme::ALL {
                    for kernels in [Kernels::Generated, Kernels::Reference] {
                        for &n in settings.convergence_meshes() {
                            let mut times = Vec::new();
                            let mut last = None;
                            for _ in 0..settings.repetitions() {
                                let (run, _) =
                                    run_one(study, case, scheme, n, kernels, Start::Warm);
                                times.push(run.seconds);
                                let failed = !run.converged;
                                last = Some(run);
                                if failed {
                                    break;
                                }
                            }
                            let mut run = last.expect("at least one repetition");
                            run.repetitions = times.len();
                            run.seconds = median(&mut times);
                            push(run, &mut runs);
                        }
                    }
                }
            }
        }
        Study::Cantilever => {
            for load in CANTILEVER_LOADS {
                for scheme in Scheme::ALL {
                    for &n in settings.cantilever_meshes() {
                        let case = Case::Cantilever { load };
                        let (warm, _) =
                            run_one(study, case, scheme, n, Kernels::Generated, Start::Warm);
                        let strategy = strategy_against(study, case, scheme, n, &warm);
                        push(warm, &mut runs);
                        push(strategy, &mut runs);
                    }
                }
            }
        }
        // Its rows are not position errors: `super::seabed::run`.
        Study::Seabed | Study::Wellbore => {}
        Study::Catenary => {
            // From the type's own starting strategy, knowing nothing of the
            // answer: the sagged arc between the pins, whose attitude keeps the
            // reference's roll, then the load path (rodcore::start::arc).
            for weight in CATENARY_WEIGHTS {
                let case = Case::Catenary { weight };
                for scheme in Scheme::ALL {
                    for &n in settings.catenary_meshes() {
                        let (warm, _) =
                            run_one(study, case, scheme, n, Kernels::Generated, Start::Warm);
                        let strategy = strategy_against(study, case, scheme, n, &warm);
                        push(warm, &mut runs);
                        push(strategy, &mut runs);
                    }
                }
            }
        }
    }
    runs
}

/// Observed orders of every mesh series (same study, case, parameters, scheme,
/// kernels and start), meshes ascending. `price` repeats `convergence`'s runs
/// and is left out.
pub fn orders(runs: &[Run]) -> Vec<Orders> {
    let mut out: Vec<Orders> = Vec::new();
    for run in runs.iter().filter(|r| r.study != Study::Price.name()) {
        let key = |o: &Orders| {
            o.study == run.study
                && o.case == run.case
                && o.params == run.params
                && o.scheme == run.scheme
                && o.kernels == run.kernels
                && o.start == run.start
        };
        if !out.iter().any(key) {
            out.push(Orders {
                case: run.case,
                study: run.study,
                params: run.params.clone(),
                scheme: run.scheme.clone(),
                kernels: run.kernels,
                start: run.start,
                n: vec![],
                observed_order: vec![],
            });
        }
    }
    for o in &mut out {
        let mut series: Vec<&Run> = runs
            .iter()
            .filter(|r| {
                r.study == o.study
                    && r.case == o.case
                    && r.params == o.params
                    && r.scheme == o.scheme
                    && r.kernels == o.kernels
                    && r.start == o.start
            })
            .collect();
        series.sort_by_key(|r| r.n);
        o.n = series.iter().map(|r| r.n).collect();
        o.observed_order = series
            .windows(2)
            .map(|w| match (w[0].max_error_m, w[1].max_error_m) {
                (Some(a), Some(b)) if a > 0.0 && b > 0.0 => {
                    Some((a / b).ln() / (w[1].n as f64 / w[0].n as f64).ln())
                }
                _ => None,
            })
            .collect();
    }
    out.retain(|o| o.n.len() >= 2);
    out
}
