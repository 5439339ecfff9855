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
    /// The mode at the bracket's upper end, when computed (the lowest
    /// `modes` located ones).
    pub mode: Option<Vec<ModeNode>>,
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
                mode: None,
            }
        })
        .collect();
    critical_loads.sort_by(|a, b| a.multiplier.total_cmp(&b.multiplier));
    for c in critical_loads.iter_mut().filter(|c| c.located).take(modes) {
        c.mode = mode_at(&model, c.bracket[1], options)?;
    }
    Ok(Buckling {
        up_to,
        critical_loads,
        report: path.report,
        seconds: t0.elapsed().as_secs_f64(),
    })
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
    let layout = at.model.layout();
    let nodes = at.nodes();
    let offset = |i: usize| layout.node_offset(i);
    let largest = (0..nodes.len())
        .map(|i| {
            let o = offset(i);
            (mode[o].powi(2) + mode[o + 1].powi(2) + mode[o + 2].powi(2)).sqrt()
        })
        .fold(0.0f64, f64::max);
    if !(largest.is_finite() && largest > 0.0) {
        return Ok(None);
    }
    Ok(Some(
        nodes
            .iter()
            .enumerate()
            .map(|(i, n)| {
                let o = offset(i);
                ModeNode {
                    s: n.s,
                    r: n.r,
                    q: n.q,
                    dr: std::array::from_fn(|k| mode[o + k] / largest),
                    dq: std::array::from_fn(|k| mode[o + 3 + k] / largest),
                }
            })
            .collect(),
    ))
}

/// The JSON of `spanrod buckle --json` (`docs/scene.md`, "Critical loads").
pub fn render_json(b: &Buckling) -> String {
    use serde_json::json;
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
                "mode": c.mode.as_ref().map(|nodes| {
                    json!({
                        "nodes": nodes.iter().map(|n| json!({
                            "s": n.s, "r": n.r, "q": n.q, "dr": n.dr, "dq": n.dq,
                        })).collect::<Vec<_>>()
                    })
                }),
            })
        })
        .collect();
    let doc = json!({
        "units": "SI: m, N, N m, rad, s; multipliers and mode shapes dimensionless",
        "up_to": b.up_to,
        "critical_loads": loads,
        "iterations": b.report.iterations.len(),
        "seconds": b.seconds,
    });
    let mut s = serde_json::to_string_pretty(&doc).unwrap_or_default();
    s.push('\n');
    s
}
