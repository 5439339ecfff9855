//! The global equilibrium of a solved state: the loads the supports apply
//! (read off the state, [`EndValues`]) against the prescribed end loads and
//! the distributed and point loads the model's kernels apply.
//!
//! Every solve checks it ([`crate::solution::solve`], `docs/solver.md`), so a
//! state that meets the convergence test but does not carry its loads is an
//! error ([`crate::newton::SolveError::Unbalanced`]), never an answer. Three
//! checks, each allowed [`BALANCE_TOLERANCE`] of the size of the loads it
//! sums and what the state's residual leaves in the rows it sums
//! ([`Allowance`]):
//!
//! - every end direction with a prescribed load (dead or follower): the force
//!   or moment the support applies along it equals the prescribed value;
//! - the sum of forces: both supports' forces, the loads inside the Hermite
//!   kernels, and the force rows of every term declared as an applied load
//!   ([`ElementTerm::applies_loads`](crate::kernel::ElementTerm::applies_loads)), evaluated by its kernel at the state;
//! - the sum of moments about P0's solved position: both supports' moments
//!   and the moments of their forces, and for each applied-load term
//!   `rbar × f + m` (its force and moment rows `f`, `m`, the element's
//!   midpoint `rbar`), and for a Hermite element the loads per length it
//!   carries (weight, Morison) as its own quadrature of `f` and `r × f`
//!   sums them (`reference::hermite::applied_load`). Each scheme balances
//!   exactly these: the midpoint element by `rb × nb - ra × na = (rb - ra) ×
//!   nbar + rbar × (nb - na)`, the Hermite element because its moment rows
//!   are the Hermite formula on `m + r × n` (`docs/discretisation.md`).
//!
//! Loads that depend on the state (Morison, follower moments, foundations)
//! are summed as the state gives them: the check confirms that the supports
//! carry them, not their laws. Spring
//! ends are summed through the loads the state gives them but their
//! spring law is not checked.

use crate::ends::{Condition, Direction, End, LoadFrame};
use crate::kernel::{KernelSet, MAX_ELEMENT_PARAMS};
use crate::layout::{ELEMENT_INPUTS, NODE_UNKNOWNS};
use crate::model::Model;
use crate::quat;
use crate::values::EndValues;
use crate::vec3::norm;

/// A balance may be off by this much relative to the size of the loads it
/// sums (the sum of their magnitudes, with the state's largest internal force
/// and moment), beyond what the residual leaves in its rows ([`Allowance`]):
/// the rounding of the values it compares.
pub const BALANCE_TOLERANCE: f64 = 1e-9;

/// What the convergence test leaves in each balance of a state whose scaled
/// residual (infinity norm, rows scaled as the solver scales them:
/// `docs/theory.md` section 4) is `r` and which met the tolerance `tol`.
/// Each row of the state is within `r` times its scale (the force scale
/// `Fs` for a force row, the moment scale `Ms` for a moment row) and, at
/// full load in a model with loads, within `tol` times the convergence
/// test's reference of the loads (`F`, `M`: `docs/solver.md`,
/// "Convergence"): a force row within `e_f = min(r Fs, tol F)`, a moment row
/// within `e_m = min(r Ms, tol M)` (`r Fs`, `r Ms` alone without loads).
/// Each balance is a sum of rows: an end load's is that end row (within `e_f`
/// or `e_m`); the sum of forces is the sum of every element's three force
/// rows (each element's within `sqrt 3 e_f`), and the sum of moments about
/// P0 that of every element's moment rows and of its force rows' moments
/// (within `sqrt 3 (e_m + a e_f)`, `a` the arm: the largest distance of a
/// node from P0 plus P0's from the origin, about which the Hermite moment
/// rows are written). The rows read a moment (and a follower load) through
/// the attitude as it is, `A(q) K w` with `A(q) = |q|² R`, where the loads
/// the check compares are read through the unit attitude `q / |q|`
/// ([`EndValues`]): the two differ by `δ = max | |q|² - 1 |` over the nodes
/// (which the residual sets: a closure row at P0, then each element's
/// attitude rows) times the load, so an end load is allowed `δ |v|` more and
/// the sum of moments `δ (|m(0)| + |m(L)|)`. A state that meets the
/// convergence test can be off by that much however its rows telescope; a
/// state that lost a load is off by its whole size, which `tol F` keeps in
/// view on a rod far stiffer than its loads (where `r Fs` alone would be
/// the load's size). Where Newton converged well past its tolerance (the
/// usual case: its last step is quadratic) the allowance is far below
/// [`BALANCE_TOLERANCE`]'s share.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Allowance {
    /// `δ`, the largest `| |q|² - 1 |` over the nodes.
    pub drift: f64,
    /// `e_f` (N) and `e_m` (N m): what one force row and one moment row may
    /// hold.
    pub rows: [f64; 2],
    /// The sum of forces' (N).
    pub force: f64,
    /// The sum of moments' (N m).
    pub moment: f64,
}

impl Allowance {
    /// The allowance of state `x` of `model` at scaled residual `residual`,
    /// having met the tolerance `tolerance`.
    pub fn of(model: &Model, x: &[f64], residual: f64, tolerance: f64) -> Allowance {
        let layout = model.layout;
        let node = |i: usize| {
            let o = layout.node_offset(i);
            [x[o], x[o + 1], x[o + 2]]
        };
        let r0 = node(0);
        let (mut span, mut drift) = (0.0f64, 0.0f64);
        for i in 0..layout.nodes() {
            span = span.max(norm(sub(node(i), r0)));
            let o = layout.node_offset(i);
            let q2: f64 = x[o + 3..o + 7].iter().map(|v| v * v).sum();
            drift = drift.max((q2 - 1.0).abs());
        }
        let arm = span + norm(r0);
        let r = residual.max(0.0);
        let mut rows = [r * model.scales.force, r * model.scales.moment];
        let applied = model.applied_loads();
        if applied.force != 0.0 || applied.moment != 0.0 {
            let reference = crate::newton::load_references(model, x);
            for (row, reference) in rows.iter_mut().zip(reference) {
                *row = row.min(tolerance.max(0.0) * reference);
            }
        }
        let elements = 3f64.sqrt() * layout.elements as f64;
        let end_moments = norm(crate::values::moment(model, x, 0))
            + norm(crate::values::moment(model, x, layout.elements));
        Allowance {
            drift,
            rows,
            force: elements * rows[0],
            moment: elements * (rows[1] + arm * rows[0]) + drift * end_moments,
        }
    }

    /// An end load's (N or N m): its row's `e_f` (`e_m` for a moment) and
    /// `δ |value|`.
    pub fn end_load(&self, value: f64, moment: bool) -> f64 {
        self.rows[usize::from(moment)] + self.drift * value.abs()
    }
}

/// Which balance a state failed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Balance {
    /// The load a support applies in a direction with a prescribed load.
    EndLoad {
        /// The end.
        end: End,
        /// The direction (x .. z a force, rx .. rz a moment).
        direction: Direction,
        /// The prescribed value (N or N m).
        prescribed: f64,
        /// The value the state gives (N or N m).
        reported: f64,
    },
    /// The sum of the forces on the rod (N, inertial components).
    Force {
        /// The sum (N).
        sum: [f64; 3],
    },
    /// The sum of the moments on the rod about P0's solved position (N m).
    Moment {
        /// The sum (N m).
        sum: [f64; 3],
    },
}

/// A solved state that does not balance its loads.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Imbalance {
    /// The balance that failed.
    pub balance: Balance,
    /// How far it is off (N or N m).
    pub imbalance: f64,
    /// The size of the loads it sums (N or N m): the sum of their magnitudes.
    pub loads: f64,
    /// How far it may be off (N or N m): [`BALANCE_TOLERANCE`] of `loads`
    /// and the residual's [`Allowance`].
    pub allowed: f64,
}

impl std::fmt::Display for Imbalance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.balance {
            Balance::EndLoad {
                end,
                direction,
                prescribed,
                reported,
            } => write!(
                f,
                "the support at {} applies {reported:.6e} along {} where {prescribed:.6e} is prescribed",
                end.name(),
                direction.name()
            )?,
            Balance::Force { sum } => write!(
                f,
                "the forces on the rod sum to ({:.3e}, {:.3e}, {:.3e}) N",
                sum[0], sum[1], sum[2]
            )?,
            Balance::Moment { sum } => write!(
                f,
                "the moments on the rod about P0 sum to ({:.3e}, {:.3e}, {:.3e}) N m",
                sum[0], sum[1], sum[2]
            )?,
        }
        write!(
            f,
            " (off by {:.3e} against loads of {:.3e}, where {:.3e} is allowed)",
            self.imbalance, self.loads, self.allowed
        )
    }
}

/// How far a balance of loads of size `loads` may be off, with `slack` what
/// the residual leaves in its rows ([`Allowance`]).
fn allowed(loads: f64, slack: f64) -> f64 {
    BALANCE_TOLERANCE * loads + slack
}

/// Whether `imbalance` is within `allowed` (`false` for a NaN).
fn within(imbalance: f64, allowed: f64) -> bool {
    imbalance <= allowed
}

fn add(a: &mut [f64; 3], b: [f64; 3]) {
    for k in 0..3 {
        a[k] += b[k];
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    crate::vec3::cross(a, b)
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// Checks the global equilibrium of state `x` of `model` (the unknowns of its
/// layout), whose scaled residual (infinity norm, [`SolveReport::residual`])
/// is `residual` and which met the convergence tolerance `tolerance`
/// ([`Options::tolerance`]): the end loads, then the sum of forces, then the
/// sum of moments; the first that is off by more than [`BALANCE_TOLERANCE`]
/// times the size of its loads and the [`Allowance`] is the error (a NaN is
/// off by more than anything).
///
/// [`SolveReport::residual`]: crate::newton::SolveReport::residual
/// [`Options::tolerance`]: crate::newton::Options::tolerance
pub fn check(
    model: &Model,
    x: &[f64],
    set: &dyn KernelSet,
    residual: f64,
    tolerance: f64,
) -> Result<(), Imbalance> {
    let allowance = Allowance::of(model, x, residual, tolerance);
    let layout = model.layout;
    let ends = EndValues::of(model, x);
    let node = |i: usize| {
        let o = layout.node_offset(i);
        [x[o], x[o + 1], x[o + 2]]
    };
    let attitude = |i: usize| {
        let o = layout.node_offset(i);
        quat::normalised([x[o + 3], x[o + 4], x[o + 5], x[o + 6]])
    };
    // The forces and moments, with the sums of their magnitudes.
    let r0 = node(0);
    let mut force = [0.0; 3];
    let mut moment = [0.0; 3];
    let (mut force_size, mut moment_size) = (0.0, 0.0);
    let mut prescribed_size = [0.0f64; 2];
    for (j, (spec, i)) in [(&model.ends.p0, 0), (&model.ends.pl, layout.elements)]
        .into_iter()
        .enumerate()
    {
        let (f, m) = (ends.force[j], ends.moment[j]);
        add(&mut force, f);
        force_size += norm(f);
        add(&mut moment, m);
        let arm = cross(sub(node(i), r0), f);
        add(&mut moment, arm);
        moment_size += norm(m) + norm(arm);
        for (d, c) in spec.conditions.iter().enumerate() {
            if let Condition::Load { value, .. } = c {
                prescribed_size[usize::from(d >= 3)] += value.abs();
            }
        }
    }
    let mut span = model.rod.length();
    for i in 0..layout.nodes() {
        span = span.max(norm(sub(node(i), r0)));
    }
    for (b, block) in model.blocks.iter().enumerate() {
        for (i, &e) in block.elements.iter().enumerate() {
            let (f, at, m) = match block.term {
                // The distributed loads a Hermite kernel carries (dead load,
                // Morison), summed by the element's own quadrature of `f` and
                // of `r × f`: its force and moment rows telescope to exactly
                // that. The moment is taken about node a.
                term if term.is_hermite() => {
                    let o = layout.node_offset(e);
                    let Ok(xe) = <&[f64; ELEMENT_INPUTS]>::try_from(&x[o..o + ELEMENT_INPUTS])
                    else {
                        continue;
                    };
                    let mut buffer = [0.0; MAX_ELEMENT_PARAMS];
                    let params = model.element_params_at(b, i, 1.0, xe, &mut buffer);
                    let (f, about_origin) =
                        crate::reference::hermite::applied_load(term, xe, params);
                    let ra = [xe[0], xe[1], xe[2]];
                    (f, ra, sub(about_origin, cross(ra, f)))
                }
                // An applied load (as its declaration says): the kernel's
                // force rows are the force on the element, its moment rows
                // the moment about the element's midpoint.
                term if term.applies_loads() => {
                    let o = layout.node_offset(e);
                    let Ok(xe) = <&[f64; ELEMENT_INPUTS]>::try_from(&x[o..o + ELEMENT_INPUTS])
                    else {
                        continue;
                    };
                    let mut buffer = [0.0; MAX_ELEMENT_PARAMS];
                    let params = model.element_params_at(b, i, 1.0, xe, &mut buffer);
                    let mut rows = [0.0; NODE_UNKNOWNS];
                    (set.element(term).residual)(xe, params, &mut rows);
                    let mid = std::array::from_fn(|k| 0.5 * (xe[k] + xe[NODE_UNKNOWNS + k]));
                    (
                        [rows[8], rows[9], rows[10]],
                        mid,
                        [rows[11], rows[12], rows[13]],
                    )
                }
                // The rod itself, joints and constitutive terms apply no load.
                _ => continue,
            };
            add(&mut force, f);
            force_size += norm(f);
            let arm = cross(sub(at, r0), f);
            add(&mut moment, arm);
            add(&mut moment, m);
            moment_size += norm(arm) + norm(m);
        }
    }
    // The seabed's reactions (`crate::contact`): a force `P n` at each
    // grounded node, as the contact rows leave it.
    if let Some((forces, _)) = crate::contact::soil_node_forces(model, x) {
        // On soil, the force at each node (`contact::soil_node_forces`).
        for (i, p) in forces.into_iter().enumerate().filter(|(_, p)| *p != 0.0) {
            // Along the surface's normal at the node (one normal on a plane).
            let n = model.surface().map_or([0.0; 3], |s| s.normal_at(node(i)));
            let f = n.map(|v| p * v);
            add(&mut force, f);
            force_size += norm(f);
            let arm = cross(sub(node(i), r0), f);
            add(&mut moment, arm);
            moment_size += norm(arm);
        }
        // With friction, the friction at each node as its rows carry it
        // (`contact::soil_friction_forces`).
        for (i, f) in crate::contact::soil_friction_forces(model, x)
            .into_iter()
            .flatten()
            .enumerate()
            .filter_map(|(i, c)| c.map(|c| (i, c.force)))
        {
            add(&mut force, f);
            force_size += norm(f);
            let arm = cross(sub(node(i), r0), f);
            add(&mut moment, arm);
            moment_size += norm(arm);
        }
    } else if let Some(seabed) = model.surface() {
        // The plane's friction short of fully mobilised in the slack regime
        // (`contact::friction_shares`).
        let shares = crate::contact::friction_shares(model, x, set);
        for (e, p) in crate::contact::element_forces(model, x, set)
            .into_iter()
            .enumerate()
        {
            if p == 0.0 {
                continue;
            }
            let at = node(model.contact_node(e));
            // With a wellbore's or a plane's friction, its force and couple
            // too (the plane's along the element's chord).
            let chord = sub(node(e + 1), node(e));
            let (mut f, couple) = seabed.reaction(at, chord, p);
            if let Some(g) = shares[e].guarded {
                f = sub(f, seabed.friction_force(at, chord, p - g));
            }
            add(&mut force, f);
            force_size += norm(f);
            let arm = cross(sub(at, r0), f);
            add(&mut moment, arm);
            add(&mut moment, couple);
            moment_size += norm(arm) + norm(couple);
        }
        // The plane's share of an end's support, with its friction.
        for (i, p, mut f) in crate::contact::anchor_shares(model, x) {
            let e = i.saturating_sub(1);
            if let Some(g) = shares.get(e).and_then(|s| s.anchor) {
                let chord = sub(node(e + 1), node(e));
                f = sub(f, seabed.friction_force(node(i), chord, p - g));
            }
            add(&mut force, f);
            force_size += norm(f);
            let arm = cross(sub(node(i), r0), f);
            add(&mut moment, arm);
            moment_size += norm(arm);
        }
    }
    // Each end load against its prescribed value: measured against all the
    // forces (moments) on the rod, prescribed ones included, so that a state
    // that lost its loads is off by their whole size.
    // The state's own internal force and moment are added, so that the
    // reference is never below the rounding of the values it compares (a
    // stress-free rod with an intrinsic curvature carries `K w0` unloaded).
    let (internal_force, internal_moment) = crate::newton::internal_size(model, x);
    let force_loads = force_size + prescribed_size[0] + internal_force;
    let moment_loads = moment_size + prescribed_size[1] + internal_moment + span * force_loads;
    for (j, (end, spec, i)) in [
        (End::P0, &model.ends.p0, 0),
        (End::PL, &model.ends.pl, layout.elements),
    ]
    .into_iter()
    .enumerate()
    {
        for direction in Direction::ALL {
            let Condition::Load { value, frame } = spec.conditions[direction.index()] else {
                continue;
            };
            let axis = match frame {
                LoadFrame::Dead => spec.axes[direction.axis()],
                LoadFrame::Follower => quat::director(attitude(i), direction.axis()),
            };
            let (v, loads) = if direction.is_rotation() {
                (ends.moment[j], moment_loads)
            } else {
                (ends.force[j], force_loads)
            };
            let slack = allowance.end_load(value, direction.is_rotation());
            let reported = dot(v, axis);
            let imbalance = (reported - value).abs();
            let allowed = allowed(loads, slack);
            if !within(imbalance, allowed) {
                return Err(Imbalance {
                    balance: Balance::EndLoad {
                        end,
                        direction,
                        prescribed: value,
                        reported,
                    },
                    imbalance,
                    loads,
                    allowed,
                });
            }
        }
    }
    let allowed_force = allowed(force_loads, allowance.force);
    if !within(norm(force), allowed_force) {
        return Err(Imbalance {
            balance: Balance::Force { sum: force },
            imbalance: norm(force),
            loads: force_loads,
            allowed: allowed_force,
        });
    }
    let allowed_moment = allowed(moment_loads, allowance.moment);
    if !within(norm(moment), allowed_moment) {
        return Err(Imbalance {
            balance: Balance::Moment { sum: moment },
            imbalance: norm(moment),
            loads: moment_loads,
            allowed: allowed_moment,
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::effects::Effect;
    use crate::ends::{EndConditions, EndSpec};
    use crate::newton::Options;
    use crate::reference::Reference;
    use crate::rod::{Rod, Section};

    /// A cantilever along z under its weight, a point force and a tip force.
    fn cantilever(effects: Vec<Effect>) -> Model {
        let q = [1.0, 0.0, 0.0, 0.0];
        let rod = Rod::uniform(1.0, 8, Section::isotropic(2.0, 1.5)).unwrap();
        let ends = EndConditions {
            p0: EndSpec::clamped([0.0; 3], q),
            pl: EndSpec::loaded(
                [0.0, 0.0, 1.0],
                q,
                [0.3, 0.0, 0.1],
                [0.0, 0.05, 0.0],
                LoadFrame::Dead,
            ),
            gauge: false,
        };
        Model::new(rod, ends, effects).unwrap()
    }

    fn loads() -> Vec<Effect> {
        vec![
            Effect::Weight {
                per_length: [0.0, -0.4, -1.0],
            },
            Effect::PointForce {
                node: 3,
                force: [0.0, 0.2, 0.0],
            },
            Effect::PointMoment {
                node: 5,
                moment: [0.01, 0.0, 0.02],
            },
        ]
    }

    #[test]
    fn a_solved_state_balances_and_the_unloaded_one_does_not() {
        let model = cantilever(loads());
        let solved = crate::solution::solve(model.clone(), &Reference, Options::default()).unwrap();
        assert_eq!(
            check(&model, &solved.x, &Reference, solved.report.residual, 1e-10),
            Ok(())
        );
        // The straight, unloaded start: the tip load is missing.
        let (x0, _) = crate::start::strategy(&model);
        let e = check(&model, &x0, &Reference, 0.0, 1e-10).unwrap_err();
        assert!(
            matches!(
                e.balance,
                Balance::EndLoad {
                    end: End::PL,
                    direction: Direction::X,
                    ..
                }
            ),
            "{e}"
        );
        assert!(
            e.imbalance > 0.29 && e.to_string().contains("along x"),
            "{e}"
        );
        // The equilibrium without the weight and the point loads, checked
        // against the model with them: the end loads are right, the sums not.
        let bare =
            crate::solution::solve(cantilever(vec![]), &Reference, Options::default()).unwrap();
        let e = check(&model, &bare.x, &Reference, bare.report.residual, 1e-10).unwrap_err();
        assert!(matches!(e.balance, Balance::Force { .. }), "{e}");
        // Only the point moment missing: the force balance holds, the moments not.
        let mut some = loads();
        some.pop();
        let partial =
            crate::solution::solve(cantilever(some), &Reference, Options::default()).unwrap();
        let e = check(
            &model,
            &partial.x,
            &Reference,
            partial.report.residual,
            1e-10,
        )
        .unwrap_err();
        assert!(matches!(e.balance, Balance::Moment { .. }), "{e}");
    }
}
