//! Critical loads and their modes (`spanrod buckle`, `docs/solver.md`,
//! "Critical loads"): the multipliers of a scene's loads at which its
//! equilibrium, followed from the start along the load path, loses (or
//! regains) stability, each located to `LOCATE_TOLERANCE` in load fraction
//! on the nonlinear path, with its mode.

use crate::Error;
use crate::kernels::Generated;
use crate::scene::Scene;
use rodcore::model::Model;
use rodcore::newton::{Branch, CriticalKind, Crossing, Options, SolveReport};

/// One critical point of the scene's loads.
#[derive(Clone, Debug, PartialEq)]
pub struct CriticalLoad {
    /// The multiplier of the scene's loads at the critical point: the
    /// bracket's midpoint.
    pub multiplier: f64,
    /// The multipliers bracketing it (`located`: at most `LOCATE_TOLERANCE`
    /// times `up_to` apart).
    pub bracket: [f64; 2],
    /// Fold, simple bifurcation or repeated eigenvalue.
    pub kind: CriticalKind,
    /// The test that saw it.
    pub crossing: Crossing,
    /// Whether the bracket was refined.
    pub located: bool,
    /// Where it was located (the JSON's `located_on`).
    pub located_on: LocatedOn,
    /// The mode at the bracket's upper end, when computed (the lowest
    /// `modes` located ones).
    pub mode: Option<Vec<ModeNode>>,
}

/// Which path a critical load was located on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LocatedOn {
    /// The scene's own scheme: the midpoint scheme's path, or a Hermite
    /// scheme's point placed by `on_scheme` (JSON `"scheme"`).
    Scheme,
    /// A Hermite scene's point that could not be placed: the midpoint
    /// predictor's path's, off by the midpoint rule's error on the mesh
    /// (JSON `"midpoint_predictor"`).
    MidpointPredictor,
}

impl LocatedOn {
    /// The JSON's name.
    pub fn name(self) -> &'static str {
        match self {
            LocatedOn::Scheme => "scheme",
            LocatedOn::MidpointPredictor => "midpoint_predictor",
        }
    }
}

/// The mode at one node: the critical state and the mode's direction there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeNode {
    /// Arc length (m).
    pub s: f64,
    /// Position of the critical state (m).
    pub r: [f64; 3],
    /// Attitude of the critical state (w, x, y, z).
    pub q: [f64; 4],
    /// The mode's displacement, scaled so that its largest `|dr|` over the
    /// nodes is 1 (dimensionless shape).
    pub dr: [f64; 3],
    /// The mode's change of the attitude quaternion, in the same scaling
    /// (1/m: per metre of the largest displacement).
    pub dq: [f64; 4],
}

/// What `spanrod buckle` computes.
#[derive(Clone, Debug)]
pub struct Buckling {
    /// The largest multiplier searched.
    pub up_to: f64,
    /// The critical points found, ascending in multiplier.
    pub critical_loads: Vec<CriticalLoad>,
    /// The report of the load path of the scene's loads times `up_to`.
    pub report: SolveReport,
    /// Wall time of the whole analysis (s).
    pub seconds: f64,
}

/// The critical multipliers of `scene`'s loads up to `up_to`, and the modes of
/// the lowest `modes` located ones.
///
/// The scene's model with its loads multiplied by `up_to`
/// ([`Model::with_load_multiplier`]) is solved along its load path with
/// [`Branch::Followed`], so that the path stays on the branch followed from
/// the start through every critical point; each crossing located at load
/// fraction `λ` is a critical multiplier `up_to · λ`. Prescribed end values
/// ramp from the start shape as in `solve`, so where they move the multiplier
/// is that path's load fraction times `up_to`. Each mode is the null vector
/// of the Jacobian at the bracket's upper end, found by solving the scene
/// with its loads times that multiplier.
///
/// Errors: a load that is not conservative (no energy whose minimum loses
/// stability: [`Error::NotConservative`]), a multiplier that is not finite
/// and positive, and a load path that does not reach `up_to`.
pub fn critical_loads(
    scene: &Scene,
    up_to: f64,
    modes: usize,
    options: Options,
) -> Result<Buckling, Error> {
    let t0 = std::time::Instant::now();
    let model = scene.model()?;
    if let Some(load) = model.non_conservative() {
        return Err(Error::NotConservative(load));
    }
    let options = scene.solver.apply(options).with_branch(Branch::Followed);
    let path = rodcore::solution::solve(model.with_load_multiplier(up_to)?, &Generated, options)?;
    let mut critical_loads: Vec<CriticalLoad> = path
        .report
        .sign_changes
        .iter()
        .map(|c| {
            let (lo, hi) = (
                up_to * c.from_lambda.min(c.to_lambda),
                up_to * c.from_lambda.max(c.to_lambda),
            );
            CriticalLoad {
                multiplier: 0.5 * (lo + hi),
                bracket: [lo, hi],
                kind: c.kind,
                crossing: c.crossing,
                located: c.located,
                located_on: LocatedOn::Scheme,
                mode: None,
            }
        })
        .collect();
    critical_loads.sort_by(|a, b| a.multiplier.total_cmp(&b.multiplier));
    let predicted = path.predictor.is_some();
    if predicted {
        // A Hermite model's load path was its midpoint predictor's (not its
        // own, `solve_on_own_path`), so the crossings above are the
        // predictor's critical points, off by the midpoint rule's error on
        // this mesh: each located one is moved onto the scene's own scheme.
        for c in critical_loads.iter_mut().filter(|c| c.located) {
            match on_scheme(&model, up_to, c.multiplier, options) {
                Ok([lo, hi]) => {
                    c.bracket = [lo, hi];
                    c.multiplier = hi;
                }
                // Kept, labelled as the predictor's: the linearisation does
                // not settle everywhere (a torqued shaft's pencil).
                Err(_) => c.located_on = LocatedOn::MidpointPredictor,
            }
        }
        critical_loads.sort_by(|a, b| a.multiplier.total_cmp(&b.multiplier));
    }
    for c in critical_loads.iter_mut().filter(|c| c.located).take(modes) {
        // On a Hermite scheme the multiplier is the critical point itself to
        // rounding, where the Jacobian is singular: the mode is the near-null
        // vector at `NEAREST` below it.
        let at = if predicted && c.located_on == LocatedOn::Scheme {
            c.multiplier * (1.0 - NEAREST)
        } else {
            c.bracket[1]
        };
        c.mode = mode_at(&model, at, options)?;
    }
    Ok(Buckling {
        up_to,
        critical_loads,
        report: path.report,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// How far below the predictor's critical multiplier the first reference
/// state of [`on_scheme`] lies (relative): beyond the midpoint rule's error
/// on any mesh a Hermite scheme is used with.
const BELOW_PREDICTOR: f64 = 0.05;
/// The share of the distance to the last linearised estimate each reference
/// of [`on_scheme`] moves by: the estimate's error falls as the square of
/// that distance, and the reference stays below the critical point, where
/// the linearised eigenproblem looks (at multipliers above it).
const APPROACH: f64 = 0.9;
/// The closest a reference of [`on_scheme`] comes to the estimate
/// (relative): nearer, the Jacobian there is singular to the solver's test.
/// The estimate's error from this distance is of its square, 1e-8 times the
/// curvature of the prebuckling path (zero for a straight column).
const NEAREST: f64 = 1e-4;
/// Relative change of the estimate at which [`on_scheme`] stops.
const ON_SCHEME_TOLERANCE: f64 = 1e-9;
/// Linearisations [`on_scheme`] makes at most.
const ON_SCHEME_ITERATIONS: usize = 20;

/// The critical multiplier of `model` (its own scheme) nearest above a
/// reference below `predicted`, as the last two estimates `[previous, last]`:
/// the equilibrium followed to a reference multiplier `m` (the model's own
/// answer, through its predictor's path), the lowest critical multiplier of
/// the eigenproblem linearised about it (`rodcore::buckling::linearised`),
/// and `m` moved [`APPROACH`] of the way to it (but no nearer than
/// [`NEAREST`]), until two estimates agree to
/// [`ON_SCHEME_TOLERANCE`]. The estimate from a reference at distance `d`
/// below the critical point is off by `O(d²)` (exact where the prebuckling
/// state is linear in the load, as for straight columns).
fn on_scheme(
    model: &Model,
    up_to: f64,
    predicted: f64,
    options: Options,
) -> Result<[f64; 2], Error> {
    let path = model.with_load_multiplier(up_to)?;
    let start = rodcore::start::strategy(&path).0;
    let mut reference = predicted * (1.0 - BELOW_PREDICTOR);
    let mut last = f64::NAN;
    for _ in 0..ON_SCHEME_ITERATIONS {
        let at =
            rodcore::solution::solve(model.with_load_multiplier(reference)?, &Generated, options)?;
        let lin =
            rodcore::buckling::linearised(&path, &Generated, &start, &at.x, reference / up_to, 1)?;
        let Some(c) = lin.critical.first() else {
            return Err(Error::NotLocated { predicted });
        };
        let estimate = up_to * c.lambda;
        if (estimate - last).abs() <= ON_SCHEME_TOLERANCE * estimate {
            return Ok([last, estimate]);
        }
        last = estimate;
        reference = (reference + APPROACH * (estimate - reference)).min(estimate * (1.0 - NEAREST));
    }
    Err(Error::NotLocated { predicted })
}

/// The mode of `model` with its loads times `multiplier`: the state solved
/// along the followed branch, and the null vector of its Jacobian there.
fn mode_at(
    model: &Model,
    multiplier: f64,
    options: Options,
) -> Result<Option<Vec<ModeNode>>, Error> {
    let scaled = model.with_load_multiplier(multiplier)?;
    let at = rodcore::solution::solve(scaled.clone(), &Generated, options)?;
    let Some(mode) = rodcore::solution::critical_mode(scaled, &Generated, &at.x)? else {
        return Ok(None);
    };
    let points: Vec<(f64, [f64; 3], [f64; 4])> =
        at.nodes().iter().map(|n| (n.s, n.r, n.q)).collect();
    Ok(mode_nodes(at.model.layout(), &points, &mode))
}

/// The mode `mode` (the model's unknowns) at each node of the state given by
/// its `points` (`s`, `r`, `q`), scaled so that its largest `|dr|` is 1;
/// `None` when it has no displacement.
fn mode_nodes(
    layout: rodcore::layout::Layout,
    points: &[(f64, [f64; 3], [f64; 4])],
    mode: &[f64],
) -> Option<Vec<ModeNode>> {
    let offset = |i: usize| layout.node_offset(i);
    let largest = (0..points.len())
        .map(|i| {
            let o = offset(i);
            (mode[o].powi(2) + mode[o + 1].powi(2) + mode[o + 2].powi(2)).sqrt()
        })
        .fold(0.0f64, f64::max);
    if !(largest.is_finite() && largest > 0.0) {
        return None;
    }
    Some(
        points
            .iter()
            .enumerate()
            .map(|(i, &(s, r, q))| {
                let o = offset(i);
                ModeNode {
                    s,
                    r,
                    q,
                    dr: std::array::from_fn(|k| mode[o + k] / largest),
                    dq: std::array::from_fn(|k| mode[o + 3 + k] / largest),
                }
            })
            .collect(),
    )
}

/// Which estimate of the critical loads `spanrod buckle` computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// The nonlinear load path's located critical points ([`critical_loads`]).
    Nonlinear,
    /// The linearised eigenproblem about a reference state
    /// ([`linearised_critical_loads`]).
    Linear,
    /// Both.
    Both,
}

impl Method {
    /// The name in the CLI and the JSON.
    pub fn name(self) -> &'static str {
        match self {
            Method::Nonlinear => "nonlinear",
            Method::Linear => "linear",
            Method::Both => "both",
        }
    }

    /// Whether the nonlinear path is followed.
    pub fn nonlinear(self) -> bool {
        matches!(self, Method::Nonlinear | Method::Both)
    }

    /// Whether the linearised eigenproblem is solved.
    pub fn linear(self) -> bool {
        matches!(self, Method::Linear | Method::Both)
    }
}

/// One linearised critical load: the multiplier at which the Jacobian
/// linearised about the reference state is singular, with its mode.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearisedLoad {
    /// The multiplier of the scene's loads.
    pub multiplier: f64,
    /// The mode: the null vector of the linearised Jacobian, on the
    /// reference state's nodes (`r`, `q` those of the reference state),
    /// scaled so that its largest `|dr|` is 1.
    pub mode: Option<Vec<ModeNode>>,
}

/// What `spanrod buckle --method linear` computes.
#[derive(Clone, Debug)]
pub struct LinearisedBuckling {
    /// The multiplier of the path's model (`up_to`): its load fraction is
    /// the multiplier over it.
    pub up_to: f64,
    /// The multiplier of the reference state (0: the load path's start).
    pub reference_multiplier: f64,
    /// The lowest linearised critical loads above the reference, ascending.
    pub critical_loads: Vec<LinearisedLoad>,
    /// Subspace iterations run (every multiplier settled between the last
    /// two to [`rodcore::buckling::EIGEN_TOLERANCE`] relative, or to the
    /// round-off floor `settled` states).
    pub iterations: usize,
    /// The largest relative change of a multiplier between two iterations
    /// that the loads are good to.
    pub settled: f64,
    /// Complex Ritz values among the lowest, skipped.
    pub complex: usize,
    /// Real Ritz values at multipliers below the reference (critical under
    /// the reversed loads), skipped.
    pub negative: usize,
    /// Wall time of the linearised analysis (s), the reference state's solve
    /// included.
    pub seconds: f64,
}

/// The `count` lowest linearised critical multipliers of `scene`'s loads
/// about the equilibrium at `reference` times them (0: the start of the
/// load path, unloaded).
///
/// The scene's model with its loads times `up_to` is the one the nonlinear
/// path follows ([`critical_loads`]); its load fraction `λ` is the
/// multiplier over `up_to`, so both methods see the same path, prescribed
/// end values ramping alike. The reference state is that path's start
/// (`start::strategy`) for `reference = 0`, else the scene solved with its
/// loads times `reference` on the branch followed from the start; about it
/// `J(λ) ≈ J0 + (λ - λ0) J1` ([`rodcore::buckling::linearised`]), and each
/// critical multiplier is `up_to · λ`.
///
/// Errors: a load that is not conservative ([`Error::NotConservative`]), a
/// `reference` that is not finite and at least 0 or not below `up_to`, a
/// reference state that is not an equilibrium of the path (a moved end:
/// [`rodcore::buckling::BucklingError::NotEquilibrium`]), a singular
/// Jacobian there, and a subspace iteration that does not settle
/// ([`Error::Buckling`]).
pub fn linearised_critical_loads(
    scene: &Scene,
    up_to: f64,
    reference: f64,
    count: usize,
    options: Options,
) -> Result<LinearisedBuckling, Error> {
    let t0 = std::time::Instant::now();
    let model = scene.model()?;
    if let Some(load) = model.non_conservative() {
        return Err(Error::NotConservative(load));
    }
    if !(reference.is_finite() && reference >= 0.0 && reference < up_to) {
        return Err(Error::Reference {
            value: reference,
            up_to,
        });
    }
    let path = model.with_load_multiplier(up_to)?;
    let start = rodcore::start::strategy(&path).0;
    let x0 = if reference == 0.0 {
        start.clone()
    } else {
        let options = scene.solver.apply(options).with_branch(Branch::Followed);
        rodcore::solution::solve(model.with_load_multiplier(reference)?, &Generated, options)?.x
    };
    let lin =
        rodcore::buckling::linearised(&path, &Generated, &start, &x0, reference / up_to, count)?;
    let s = path.rod().node_s();
    let layout = path.layout();
    let points: Vec<(f64, [f64; 3], [f64; 4])> = (0..layout.nodes())
        .map(|i| {
            let o = layout.node_offset(i);
            let x = &lin.reference;
            (
                s[i],
                [x[o], x[o + 1], x[o + 2]],
                rodcore::quat::normalised([x[o + 3], x[o + 4], x[o + 5], x[o + 6]]),
            )
        })
        .collect();
    let critical_loads = lin
        .critical
        .iter()
        .map(|c| LinearisedLoad {
            multiplier: up_to * c.lambda,
            mode: mode_nodes(layout, &points, &c.mode),
        })
        .collect();
    Ok(LinearisedBuckling {
        up_to,
        reference_multiplier: reference,
        critical_loads,
        iterations: lin.iterations,
        settled: lin.settled,
        complex: lin.complex,
        negative: lin.negative,
        seconds: t0.elapsed().as_secs_f64(),
    })
}

/// The JSON of `spanrod buckle --json` (`docs/scene.md`, "Critical loads"),
/// the nonlinear path's alone (`--method nonlinear`).
pub fn render_json(b: &Buckling) -> String {
    render_json_of(Some(b), None)
}

/// The JSON of `spanrod buckle --json` for any `--method`: the nonlinear
/// path's keys (`up_to`, `critical_loads`, `iterations`, `seconds`) when it
/// ran, `linearised` and `linearised_critical_loads` when the linearised
/// eigenproblem was solved, and `method` when that was (`"linear"`,
/// `"both"`).
pub fn render_json_of(nonlinear: Option<&Buckling>, linear: Option<&LinearisedBuckling>) -> String {
    use serde_json::json;
    let nodes_json = |nodes: &Vec<ModeNode>| {
        json!({
            "nodes": nodes.iter().map(|n| json!({
                "s": n.s, "r": n.r, "q": n.q, "dr": n.dr, "dq": n.dq,
            })).collect::<Vec<_>>()
        })
    };
    let mut doc = serde_json::Map::new();
    doc.insert(
        "units".into(),
        json!("SI: m, N, N m, rad, s; multipliers and mode shapes dimensionless"),
    );
    if let Some(b) = nonlinear {
        let loads: Vec<serde_json::Value> = b
            .critical_loads
            .iter()
            .map(|c| {
                json!({
                    "multiplier": c.multiplier,
                    "bracket": c.bracket,
                    "kind": c.kind.name(),
                    "test": match c.crossing {
                        Crossing::Determinant => "determinant",
                        Crossing::PairedEigenvalues => "paired_eigenvalues",
                    },
                    "located": c.located,
                    "located_on": c.located_on.name(),
                    "mode": c.mode.as_ref().map(nodes_json),
                })
            })
            .collect();
        doc.insert("up_to".into(), json!(b.up_to));
        doc.insert("critical_loads".into(), json!(loads));
        doc.insert("iterations".into(), json!(b.report.iterations.len()));
        doc.insert("seconds".into(), json!(b.seconds));
    }
    if let Some(l) = linear {
        let method = if nonlinear.is_some() {
            Method::Both
        } else {
            Method::Linear
        };
        doc.insert("method".into(), json!(method.name()));
        doc.insert(
            "linearised".into(),
            json!({
                "reference_multiplier": l.reference_multiplier,
                "iterations": l.iterations,
                "settled": l.settled,
                "complex": l.complex,
                "negative": l.negative,
                "seconds": l.seconds,
            }),
        );
        let loads: Vec<serde_json::Value> = l
            .critical_loads
            .iter()
            .map(|c| {
                json!({
                    "multiplier": c.multiplier,
                    "kind": "linearised",
                    "mode": c.mode.as_ref().map(nodes_json),
                })
            })
            .collect();
        doc.insert("linearised_critical_loads".into(), json!(loads));
        if nonlinear.is_none() {
            doc.insert("up_to".into(), json!(l.up_to));
            doc.insert("seconds".into(), json!(l.seconds));
        }
    }
    let mut s = serde_json::to_string_pretty(&serde_json::Value::Object(doc)).unwrap_or_default();
    s.push('\n');
    s
}
