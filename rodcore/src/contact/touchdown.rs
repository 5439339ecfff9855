//! A node at the touchdown (`docs/contact.md`, "A node at the touchdown").
//!
//! The contact rows guard nodes, so a solve on a fixed mesh resolves the
//! touchdown only to a node: where the surface's touchdown falls between
//! two nodes, the last grounded node carries part of the next element's
//! weight and the answer is off at first order in the element length, by an
//! amount that depends on where between the nodes the touchdown falls.
//! [`resolve_touchdown`] moves a node onto the touchdown instead: from a
//! converged state it estimates the touchdown's arc length `s*` from the
//! first two suspended nodes, regrades the mesh so that the node nearest
//! `s*` sits there (the elements on either side of it, up to the nearest
//! nodes that must stay, stretched or compressed uniformly, their count
//! kept), maps the state onto the new mesh, solves again from it by plain
//! Newton at full load, and repeats until the node moves by less than the
//! tolerance.
//!
//! **The estimate.** Near a touchdown on a flat surface a rod of bending
//! stiffness `B` under axial tension `T` and normal load `w` per length
//! leaves the surface with no jump of curvature (the grounded part is
//! straight and the moment is continuous) and its height above it is, at
//! `u = |s - s*|` from the touchdown, `λ = sqrt(B / T)`,
//!
//! ```text
//! g(u) = (w / T) (u² / 2 + λ² (1 - exp(-u / λ) - u / λ)),
//! ```
//!
//! the solution of `B g'''' - T g'' = -w` with `g = g' = g'' = 0` at `u = 0`
//! that does not grow exponentially: a cable's `(w / 2T) u²` (the tangent
//! touchdown) where `λ` is much shorter than `u`, and a beam's cubic
//! `(w / 6 T λ) u³` (zero moment, the touchdown's point reaction) where it
//! is much longer. Its scale `w / T` is left free: `s*` is the value at
//! which the shape's ratio at the first two suspended nodes equals the
//! ratio of their gaps (bisection; the ratio grows monotonically with the
//! distance). Without tension (`T <= 0`) the shape is the cubic. `T` is the
//! internal force along the tangent at the first suspended node and `B` the
//! mean of the section's two bending stiffnesses there. The shape neglects
//! the change of slope and tension over the two elements (for the catenary
//! a relative `(w u / T)² / 4`), so the node it places is within that of
//! the touchdown, far inside the first-order error it removes.

use crate::contact::Summary;
use crate::effects::Effect;
use crate::kernel::KernelSet;
use crate::layout::{NODE_UNKNOWNS, node};
use crate::model::Model;
use crate::newton::{Options, SolveError, Strategy};
use crate::rod::Rod;
use crate::solution::{Solution, solve_from};

/// The default tolerance of [`TouchdownOptions`]: the node at the
/// touchdown has settled when the estimate moves it by at most this
/// fraction of the length of its element on the suspended side.
pub const TOUCHDOWN_TOLERANCE: f64 = 1e-4;

/// The default number of regrades [`resolve_touchdown`] may make.
pub const TOUCHDOWN_ITERATIONS: usize = 20;

/// How [`resolve_touchdown`] settles its node: the tolerance (a fraction of
/// the suspended side's element length, in `(0, 0.5)`) and the most
/// regrades it may make (at least 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TouchdownOptions {
    tolerance: f64,
    max_iterations: usize,
}

impl Default for TouchdownOptions {
    fn default() -> Self {
        TouchdownOptions {
            tolerance: TOUCHDOWN_TOLERANCE,
            max_iterations: TOUCHDOWN_ITERATIONS,
        }
    }
}

impl TouchdownOptions {
    /// The options with `tolerance` (a fraction of the element length, in
    /// `(0, 0.5)`: a node is never more than half an element from the
    /// nearest estimate).
    pub fn with_tolerance(mut self, tolerance: f64) -> Result<Self, TouchdownError> {
        if !(tolerance.is_finite() && tolerance > 0.0 && tolerance < 0.5) {
            return Err(TouchdownError::Option {
                field: "tolerance",
                value: tolerance,
                rule: "a fraction of the element length in (0, 0.5)",
            });
        }
        self.tolerance = tolerance;
        Ok(self)
    }

    /// The options with at most `iterations` regrades (at least 1).
    pub fn with_max_iterations(mut self, iterations: usize) -> Result<Self, TouchdownError> {
        if iterations == 0 {
            return Err(TouchdownError::Option {
                field: "max_iterations",
                value: 0.0,
                rule: "at least 1",
            });
        }
        self.max_iterations = iterations;
        Ok(self)
    }

    /// The tolerance (fraction of the element length).
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// The most regrades.
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }
}

/// Where [`resolve_touchdown`] put its node, and what it took.
#[derive(Clone, Debug, PartialEq)]
pub struct Touchdown {
    /// The node at the touchdown.
    pub node: usize,
    /// Its arc length (m), on the regraded mesh.
    pub s: f64,
    /// The last estimate of the touchdown (m), within the tolerance of `s`.
    pub estimate: f64,
    /// Each regrade's move of the node (m, signed along `s`), in order:
    /// their count is the number of solves after the first.
    pub moves: Vec<f64>,
    /// The Newton iterations of each solve after the first.
    pub newton_iterations: Vec<usize>,
}

impl Touchdown {
    /// The regrades made (solves after the first).
    pub fn iterations(&self) -> usize {
        self.moves.len()
    }
}

/// Why [`resolve_touchdown`] could not put a node at the touchdown.
#[derive(Debug)]
pub enum TouchdownError {
    /// A bad option: the field, its value and the rule.
    Option {
        /// The field.
        field: &'static str,
        /// Its value.
        value: f64,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// The model has no rigid seabed (plane or grid) to touch down on.
    NoSeabed,
    /// The number of touchdowns changed between two regrades: before,
    /// after.
    CountChanged(usize, usize),
    /// Two touchdowns nearest the same node of the mesh that may move:
    /// their estimates (m).
    SameNode(f64, f64),
    /// The touchdown could not be estimated: why, at which node.
    Estimate {
        /// The touchdown node of the solved state.
        node: usize,
        /// What failed.
        why: &'static str,
    },
    /// The regraded model was refused (its message).
    Model(String),
    /// A solve on a regraded mesh failed: which regrade (from 1) and how.
    Solve {
        /// The regrade.
        iteration: usize,
        /// The solver's error.
        error: Box<SolveError>,
    },
    /// The node did not settle within the regrades allowed: each move (m).
    NotSettled {
        /// Each regrade's move of the node (m).
        moves: Vec<f64>,
        /// The tolerance (m).
        tolerance: f64,
    },
}

impl std::fmt::Display for TouchdownError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            TouchdownError::Option { field, value, rule } => {
                write!(f, "touchdown {field} = {value}: {rule}")
            }
            TouchdownError::NoSeabed => write!(
                f,
                "a node at the touchdown needs a rigid seabed (plane or bathymetry grid)"
            ),
            TouchdownError::CountChanged(before, after) => write!(
                f,
                "the number of touchdowns changed from {before} to {after} between two \
                 regrades: the mesh is too coarse for where they are"
            ),
            TouchdownError::SameNode(a, b) => write!(
                f,
                "the touchdowns at s = {a} m and s = {b} m are nearest the same node: \
                 a finer mesh puts a node at each"
            ),
            TouchdownError::Estimate { node, why } => {
                write!(
                    f,
                    "the touchdown at node {node} could not be estimated: {why}"
                )
            }
            TouchdownError::Model(e) => write!(f, "the regraded mesh was refused: {e}"),
            TouchdownError::Solve { iteration, error } => {
                write!(f, "the solve on regraded mesh {iteration} failed: {error}")
            }
            TouchdownError::NotSettled { moves, tolerance } => write!(
                f,
                "the node at the touchdown did not settle to {tolerance:e} m in {} regrades \
                 (moves {:?} m)",
                moves.len(),
                moves
            ),
        }
    }
}

impl std::error::Error for TouchdownError {}

/// A converged solution with a node moved onto each of its touchdowns, and
/// where.
#[derive(Clone, Debug)]
pub struct Resolved {
    /// The solution on the regraded mesh (the given one where there is no
    /// touchdown).
    pub solution: Solution,
    /// The node at each touchdown, in the order of the arc length; empty
    /// where the state has no touchdown (fully suspended or fully
    /// grounded). The regrades move every node at once, so each one's
    /// `newton_iterations` are the same.
    pub touchdowns: Vec<Touchdown>,
}

/// Moves a node of `solution`'s mesh onto each of its touchdowns and solves
/// again (the module's method), with `options` for each Newton solve (plain
/// Newton at full load from the mapped state) and `touchdown` for the
/// outer loop: every touchdown is estimated from the same state and its
/// node moved in the same regrade, until each has settled to the
/// tolerance. A state without a touchdown is returned as it is. Refused
/// when the number of touchdowns changes between regrades
/// ([`TouchdownError::CountChanged`]) or two of them are nearest the same
/// node ([`TouchdownError::SameNode`]).
pub fn resolve_touchdown(
    solution: Solution,
    set: &dyn KernelSet,
    options: Options,
    touchdown: TouchdownOptions,
) -> Result<Resolved, TouchdownError> {
    let rigid = matches!(
        solution.model.surface(),
        Some(crate::contact::Surface::Plane(_) | crate::contact::Surface::Grid(_))
    ) && solution
        .model
        .surface()
        .is_some_and(|s| s.stiffness().is_none());
    if !rigid {
        return Err(TouchdownError::NoSeabed);
    }
    let options = Options {
        strategy: Strategy::Direct,
        ..options
    };
    let mut solution = solution;
    // Each touchdown's moves, and every regrade's Newton iterations.
    let mut moves: Vec<Vec<f64>> = vec![];
    let mut newton_iterations = vec![];
    loop {
        let found = touchdown_nodes(&solution, set);
        if found.is_empty() {
            return Ok(Resolved {
                solution,
                touchdowns: vec![],
            });
        }
        if !moves.is_empty() && found.len() != moves.len() {
            return Err(TouchdownError::CountChanged(moves.len(), found.len()));
        }
        let s = solution.model.rod().node_s();
        let fixed = fixed_nodes(&solution.model);
        // Each touchdown: its estimate, the node nearest it that may move,
        // and the tolerance on its move (of its suspended side's element).
        let mut placed: Vec<(usize, f64, f64)> = Vec::with_capacity(found.len());
        for f in &found {
            let estimate = estimate(&solution, *f)?;
            let j = (0..s.len())
                .filter(|&i| !fixed[i])
                .min_by(|&a, &b| (s[a] - estimate).abs().total_cmp(&(s[b] - estimate).abs()))
                .ok_or(TouchdownError::Estimate {
                    node: f.node,
                    why: "no node of the mesh may move",
                })?;
            if let Some(&(_, other, _)) = placed.iter().find(|p| p.0 == j) {
                return Err(TouchdownError::SameNode(other, estimate));
            }
            let h = solution.model.rod().element_length(f.node.min(f.next));
            placed.push((j, estimate, touchdown.tolerance * h));
        }
        let settled = placed
            .iter()
            .all(|&(j, estimate, tolerance)| (estimate - s[j]).abs() <= tolerance);
        if settled {
            let touchdowns = placed
                .iter()
                .enumerate()
                .map(|(k, &(j, estimate, _))| Touchdown {
                    node: j,
                    s: s[j],
                    estimate,
                    moves: moves.get(k).cloned().unwrap_or_default(),
                    newton_iterations: newton_iterations.clone(),
                })
                .collect();
            return Ok(Resolved {
                solution,
                touchdowns,
            });
        }
        if newton_iterations.len() == touchdown.max_iterations {
            let tolerance = placed.iter().map(|p| p.2).fold(0.0, f64::max);
            let moves = moves.into_iter().next().unwrap_or_default();
            return Err(TouchdownError::NotSettled { moves, tolerance });
        }
        let targets: Vec<(usize, f64)> = placed.iter().map(|&(j, e, _)| (j, e)).collect();
        let (model, x) = regraded(&solution, &fixed, &targets)?;
        let iteration = newton_iterations.len() + 1;
        solution = solve_from(model, set, options, &x).map_err(|e| TouchdownError::Solve {
            iteration,
            error: Box::new(e),
        })?;
        if moves.is_empty() {
            moves = vec![vec![]; placed.len()];
        }
        for (m, &(j, estimate, _)) in moves.iter_mut().zip(&placed) {
            m.push(estimate - s[j]);
        }
        newton_iterations.push(solution.report.iterations.len());
    }
}

/// The grounded node of one touchdown of a state and its suspended
/// neighbour.
#[derive(Clone, Copy, Debug)]
struct Found {
    node: usize,
    next: usize,
}

/// Every touchdown of a state, in the order of the arc length: each change
/// between a grounded node and a suspended one.
fn touchdown_nodes(solution: &Solution, set: &dyn KernelSet) -> Vec<Found> {
    let summary = Summary::of(&solution.model, &solution.x, set);
    let g = &summary.grounded;
    (1..g.len())
        .filter(|&i| g[i] != g[i - 1])
        .map(|i| {
            if g[i] {
                Found {
                    node: i,
                    next: i - 1,
                }
            } else {
                Found {
                    node: i - 1,
                    next: i,
                }
            }
        })
        .collect()
}

/// The shape of the gap at `u` (m) past the touchdown, up to its scale
/// (the module's `g(u)` over `w / T`), `lambda` the bending length (m;
/// infinite without tension: the cubic).
fn shape(u: f64, lambda: f64) -> f64 {
    if !lambda.is_finite() {
        return u * u * u;
    }
    let x = u / lambda;
    if x < 1e-2 {
        // The series, where the closed form cancels: λ² (x³/6 - x⁴/24 + ...).
        lambda * lambda * x * x * x * (1.0 / 6.0 - x / 24.0 + x * x / 120.0 - x * x * x / 720.0)
    } else {
        0.5 * u * u - lambda * lambda * ((-x).exp_m1() + x)
    }
}

/// The touchdown's arc length (m) from the first two suspended nodes (the
/// module's estimate).
fn estimate(solution: &Solution, found: Found) -> Result<f64, TouchdownError> {
    let model = &solution.model;
    let surface = model.surface().ok_or(TouchdownError::NoSeabed)?;
    let layout = model.layout();
    let nodes = layout.nodes();
    let d = found.next as isize - found.node as isize;
    let second = found.next as isize + d;
    let fail = |why| TouchdownError::Estimate {
        node: found.node,
        why,
    };
    if second < 0 || second as usize >= nodes {
        return Err(fail("fewer than two suspended nodes beside it"));
    }
    let (n1, n2) = (found.next, second as usize);
    let s = model.rod().node_s();
    let at = |i: usize| {
        let o = layout.node_offset(i);
        &solution.x[o..o + NODE_UNKNOWNS]
    };
    let gap = |i: usize| {
        let v = at(i);
        surface.gap([v[node::R.start], v[node::R.start + 1], v[node::R.start + 2]])
    };
    let (g1, g2) = (gap(n1), gap(n2));
    if !(g1 > 0.0 && g2 > g1) {
        return Err(fail(
            "the first two suspended nodes do not rise from the surface",
        ));
    }
    // Tension and bending stiffness at the first suspended node.
    let v = at(n1);
    let q = [v[3], v[4], v[5], v[6]];
    let t = crate::quat::director(q, 2);
    let force = [v[node::N.start], v[node::N.start + 1], v[node::N.start + 2]];
    let tension = crate::vec3::dot(force, t).abs();
    let e = found.node.min(n1);
    let section = model.rod().section(e);
    let bending = 0.5 * (section.a + section.b);
    let lambda = if tension > 0.0 {
        (bending / tension).sqrt()
    } else {
        f64::INFINITY
    };
    let (d1, d12) = ((s[n1] - s[found.node]).abs(), (s[n2] - s[n1]).abs());
    let ratio = g1 / g2;
    // u1 from just above 0 (ratio 0) up: the shape's ratio grows toward 1.
    let mismatch = |u1: f64| shape(u1, lambda) / shape(u1 + d12, lambda) - ratio;
    let (mut lo, mut hi) = (1e-12 * d1, d1);
    while mismatch(hi) < 0.0 {
        hi *= 2.0;
        if hi > 64.0 * (d1 + d12) {
            return Err(fail(
                "the gaps of the suspended nodes fit no touchdown nearby",
            ));
        }
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mismatch(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let u1 = 0.5 * (lo + hi);
    // The touchdown lies `u1` from the first suspended node, toward the
    // grounded side.
    Ok(s[n1] - d as f64 * u1)
}

/// The nodes a regrade keeps in place: the ends, the nodes of every joint,
/// the nodes of point loads, and every node between two elements whose
/// per-element effects differ (so that every element of the stretched
/// range has the same properties and none needs re-sampling).
fn fixed_nodes(model: &Model) -> Vec<bool> {
    let rod = model.rod();
    let ne = rod.elements();
    let mut fixed = vec![false; ne + 1];
    fixed[0] = true;
    fixed[ne] = true;
    for e in rod.joint_slots() {
        fixed[e] = true;
        fixed[e + 1] = true;
    }
    for effect in model.effects() {
        match effect {
            Effect::PointForce { node, .. } | Effect::PointMoment { node, .. } => {
                if let Some(f) = fixed.get_mut(*node) {
                    *f = true;
                }
            }
            _ => {}
        }
    }
    // Between two element slots of different given values.
    let differs = |a: usize, b: usize| {
        model.effects().iter().any(|effect| match effect {
            Effect::WeightProfile { per_length } => per_length[a] != per_length[b],
            Effect::HydroProfile { diameters, .. } => diameters[a] != diameters[b],
            Effect::IntrinsicCurvatureProfile { curvature } => curvature[a] != curvature[b],
            _ => false,
        })
    };
    for e in 1..ne {
        if !rod.is_joint(e) && !rod.is_joint(e - 1) {
            let (a, b) = (rod.given_element(e - 1), rod.given_element(e));
            if rod.section(e - 1) != rod.section(e) || differs(a, b) {
                fixed[e] = true;
            }
        }
    }
    fixed
}

/// The model with each node `j` of `targets` moved to its target (m), the
/// elements between two neighbouring nodes that stay (the fixed ones and
/// the moved ones) stretched uniformly, and the state mapped onto it (each
/// node's unknowns interpolated linearly in `s` along the old mesh, its
/// quaternion normalised). `targets` are in the order of the arc length.
fn regraded(
    solution: &Solution,
    fixed: &[bool],
    targets: &[(usize, f64)],
) -> Result<(Model, Vec<f64>), TouchdownError> {
    let model = &solution.model;
    let rod = model.rod();
    let s = rod.node_s();
    let last = s.len() - 1;
    // The nodes that stay or move, each with its new arc length.
    let mut anchors: Vec<(usize, f64)> = (0..s.len())
        .filter(|&i| fixed[i])
        .map(|i| (i, s[i]))
        .chain(targets.iter().copied())
        .collect();
    anchors.sort_by_key(|a| a.0);
    anchors.dedup_by_key(|a| a.0);
    for &(j, target) in targets {
        let a = (0..j).rev().find(|&i| fixed[i]).unwrap_or(0);
        let b = (j + 1..s.len()).find(|&i| fixed[i]).unwrap_or(last);
        let inside = anchors
            .windows(3)
            .any(|w| w[1].0 == j && target > w[0].1 && target < w[2].1);
        if !(target > s[a] && target < s[b] && inside) {
            return Err(TouchdownError::Model(format!(
                "the touchdown estimate s = {target} m is outside the nodes that may move, \
                 s = {} to {} m",
                s[a], s[b]
            )));
        }
    }
    let mut new_s = s.clone();
    for w in anchors.windows(2) {
        let ((i0, t0), (i1, t1)) = (w[0], w[1]);
        for i in i0..=i1 {
            new_s[i] = t0 + (s[i] - s[i0]) * (t1 - t0) / (s[i1] - s[i0]);
        }
    }
    for &(i, t) in &anchors {
        new_s[i] = t;
    }
    // The given elements' lengths and sections.
    let slots = rod.element_slots();
    let lengths: Vec<f64> = slots.iter().map(|&e| new_s[e + 1] - new_s[e]).collect();
    let sections: Vec<_> = slots.iter().map(|&e| rod.section(e)).collect();
    let new_rod = Rod::with_joints_before(lengths, sections, rod.joints_before())
        .map_err(|e| TouchdownError::Model(e.to_string()))?;
    let surface = model.surface().cloned().ok_or(TouchdownError::NoSeabed)?;
    let new_model = Model::with_scheme(
        new_rod,
        model.ends().clone(),
        model.effects().to_vec(),
        model.scheme(),
    )
    .and_then(|m| m.with_surface(surface))
    .map_err(|e| TouchdownError::Model(e.to_string()))?;
    let layout = model.layout();
    let mut x = solution.x.clone();
    for i in 1..last {
        if new_s[i] == s[i] {
            continue;
        }
        // The old element holding new_s[i].
        let k = (0..last)
            .find(|&k| new_s[i] <= s[k + 1])
            .unwrap_or(last - 1);
        let f = (new_s[i] - s[k]) / (s[k + 1] - s[k]);
        let (ok, ok1, oi) = (
            layout.node_offset(k),
            layout.node_offset(k + 1),
            layout.node_offset(i),
        );
        for c in 0..NODE_UNKNOWNS {
            x[oi + c] = (1.0 - f) * solution.x[ok + c] + f * solution.x[ok1 + c];
        }
        let q = &mut x[oi + node::Q.start..oi + node::Q.end];
        let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        q.iter_mut().for_each(|v| *v /= norm);
    }
    Ok((new_model, x))
}
