//! The 729 test of `docs/theory.md` section 8: one generic loaded configuration, its 24
//! end values read off, and every admissible combination of 12 of them solved
//! again, (a) from the reference with 1% noise on the scaled unknowns and (b)
//! from the type's own starting strategy, knowing nothing of the answer.

use rodcore::assembly::System;
use rodcore::effects::Effect;
use rodcore::ends::{Combination, Condition, EndConditions, EndSpec, LoadFrame};
use rodcore::kernel::KernelSet;
use rodcore::layout::NODE_UNKNOWNS;
use rodcore::model::Model;
use rodcore::newton::{Newton, Options, Stability, Strategy};
use rodcore::rod::{Rod, Section};
use rodcore::values::EndValues;

/// One solve of the check.
#[derive(Clone, Debug)]
pub struct Record {
    pub combination: Combination,
    /// "perturbed" or "strategy".
    pub start: &'static str,
    pub converged: bool,
    /// Back to the reference configuration (largest nodal distance below 1e-8 L).
    pub returned: bool,
    pub iterations: usize,
    /// Largest nodal distance to the reference (m).
    pub distance: f64,
    pub error: Option<String>,
    /// The sign of `det J` at the converged state (a perturbed start's, from
    /// the factorisation at its answer); `None` when it did not converge.
    pub det_sign: Option<f64>,
    /// The answer's stability (`stable`, `unstable` with directions, or
    /// `undetermined`) and the located crossings of its load path, in load
    /// fraction with their kind (a strategy start's; a perturbed start's has
    /// no path).
    pub stability: Option<String>,
    pub crossings: Vec<(f64, &'static str)>,
    /// Why a perturbed start that converged elsewhere did so, when the check
    /// can tell ([`explain`]).
    pub explanation: Option<String>,
}

/// The generic configuration: its model, solution and end values.
pub struct Reference {
    pub model: Model,
    pub x: Vec<f64>,
    pub values: EndValues,
}

const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn unit_quat(v: [f64; 4]) -> [f64; 4] {
    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    v.map(|x| x / n)
}

/// Rod, effects and reference attitudes of the generic configuration: a
/// 12-element rod (A = B = 100, C = 80 N m², L = 10 m), a distributed load in a
/// generic direction, generic reference attitudes at both ends.
fn setup(elements: usize) -> (Rod, Vec<Effect>, [f64; 4], [f64; 4]) {
    let rod = Rod::uniform(10.0, elements, Section::isotropic(100.0, 80.0)).expect("valid rod");
    let effects = vec![Effect::Weight {
        per_length: [1.0, -0.5, -2.0],
    }];
    let q0 = unit_quat([0.9, 0.2, -0.3, 0.25]);
    let ql = unit_quat([0.4, -0.6, 0.5, 0.45]);
    (rod, effects, q0, ql)
}

fn spec(position: [f64; 3], attitude: [f64; 4], conditions: [Condition; 6]) -> EndSpec {
    EndSpec {
        position,
        attitude,
        axes: I3,
        conditions,
        preset: None,
    }
}

/// Solves the generic configuration: clamped at P0 (generic attitude), a generic
/// tip force and moment at PL, large deflection.
pub fn reference(set: &dyn KernelSet, elements: usize) -> Result<Reference, String> {
    let (rod, effects, q0, ql) = setup(elements);
    let mut c0 = [Condition::Displacement(0.0); 6];
    c0[0] = Condition::Displacement(0.5);
    c0[1] = Condition::Displacement(-0.3);
    c0[2] = Condition::Displacement(0.2);
    let tip = [3.0, 2.0, -4.0, 5.0, -6.0, 4.0];
    let cl = tip.map(|value| Condition::Load {
        value,
        frame: LoadFrame::Dead,
    });
    let ends = EndConditions {
        p0: spec([0.5, -0.3, 0.2], q0, c0),
        pl: spec([0.0; 3], ql, cl),
        gauge: false,
    };
    let model = Model::new(rod, ends, effects).map_err(|e| e.to_string())?;
    let (x0, _) = rodcore::start::strategy(&model);
    let mut sys = System::new(model, set);
    let mut newton = Newton::new(&mut sys, Options::default()).map_err(|e| e.to_string())?;
    let (x, _) = newton.solve(&x0).map_err(|e| e.to_string())?;
    let model = newton.system().model().clone();
    let values = EndValues::of(&model, &x);
    Ok(Reference { model, x, values })
}

/// End conditions prescribing, for `comb`, the displacements it names and the
/// dead loads elsewhere, all read off the reference.
pub fn conditions(r: &Reference, comb: &Combination) -> EndConditions {
    let v = &r.values;
    let end = |j: usize, disp: &[bool; 6], attitude: [f64; 4]| {
        let c: [Condition; 6] = std::array::from_fn(|d| {
            let (k, rot) = (d % 3, d >= 3);
            match (disp[d], rot) {
                (true, false) => Condition::Displacement(v.position[j][k]),
                (true, true) => Condition::Displacement(v.rotation[j][k]),
                (false, false) => Condition::Load {
                    value: v.force[j][k],
                    frame: LoadFrame::Dead,
                },
                (false, true) => Condition::Load {
                    value: v.moment[j][k],
                    frame: LoadFrame::Dead,
                },
            }
        });
        spec(v.position[j], attitude, c)
    };
    EndConditions {
        p0: end(0, &comb.p0, r.model.ends().p0.attitude),
        pl: end(1, &comb.pl, r.model.ends().pl.attitude),
        gauge: false,
    }
}

fn distance(model: &Model, a: &[f64], b: &[f64]) -> f64 {
    (0..model.layout().nodes())
        .map(|i| {
            let o = model.layout().node_offset(i);
            ((a[o] - b[o]).powi(2) + (a[o + 1] - b[o + 1]).powi(2) + (a[o + 2] - b[o + 2]).powi(2))
                .sqrt()
        })
        .fold(0.0, f64::max)
}

/// Solves one combination from one start.
pub fn solve_one(
    set: &dyn KernelSet,
    r: &Reference,
    comb: &Combination,
    perturbed: bool,
    seed: u64,
) -> Record {
    let (rod, effects, _, _) = setup(r.model.layout().elements);
    let model = Model::new(rod, conditions(r, comb), effects)
        .expect("the same effects built the reference model");
    let start = if perturbed { "perturbed" } else { "strategy" };
    let result = if perturbed {
        let sys = System::new(model.clone(), set);
        let mut rng = crate::check::Rng::new(seed);
        let x0: Vec<f64> =
            r.x.iter()
                .zip(sys.col_scale())
                .map(|(x, c)| x + 0.01 * rng.normal() * c)
                .collect();
        let options = Options::default().with_strategy(Strategy::Direct);
        rodcore::solution::solve_from(model, set, options, &x0)
    } else {
        rodcore::solution::solve(model, set, Options::default())
    };
    match result {
        Ok(sol) => {
            let d = distance(&sol.model, &sol.x, &r.x);
            let length = sol.model.rod().length();
            let report = &sol.report;
            let stability = match report.stability {
                Stability::Unstable { directions } => format!("unstable ({directions})"),
                ref s => s.name().to_string(),
            };
            Record {
                combination: *comb,
                start,
                converged: true,
                returned: d < 1e-8 * length,
                iterations: report.iterations.len(),
                distance: d,
                error: None,
                det_sign: Some(report.det_sign),
                stability: Some(stability),
                crossings: report
                    .sign_changes
                    .iter()
                    .filter(|c| c.located)
                    .map(|c| (0.5 * (c.from_lambda + c.to_lambda), c.kind.name()))
                    .collect(),
                explanation: None,
            }
        }
        Err(e) => Record {
            combination: *comb,
            start,
            converged: false,
            returned: false,
            iterations: e.report().map(|r| r.iterations.len()).unwrap_or(0),
            distance: f64::NAN,
            error: Some(e.to_string()),
            det_sign: None,
            stability: None,
            crossings: Vec::new(),
            explanation: None,
        },
    }
}

/// Runs every combination from both starts.
pub fn check(
    set: &(dyn KernelSet + Sync),
    elements: usize,
) -> Result<(Reference, Vec<Record>), String> {
    let r = reference(set, elements)?;
    let combinations: Vec<(usize, Combination)> = Combination::all().enumerate().collect();
    // The combinations are independent (each perturbed start's noise is
    // seeded by its index), so they are shared among the available cores in
    // contiguous runs and the records put back in the combinations' order:
    // the same records as one thread's.
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .clamp(1, combinations.len());
    let per = combinations.len().div_ceil(threads);
    let runs: Vec<Vec<Record>> = std::thread::scope(|scope| {
        let r = &r;
        let handles: Vec<_> = combinations
            .chunks(per)
            .map(|run| {
                scope.spawn(move || {
                    let mut out = Vec::with_capacity(2 * run.len());
                    for (i, comb) in run {
                        let mut perturbed = solve_one(set, r, comb, true, 1000 + *i as u64);
                        let strategy = solve_one(set, r, comb, false, 0);
                        if perturbed.converged && !perturbed.returned {
                            perturbed.explanation = explain(set, r, comb, &perturbed, &strategy);
                        }
                        out.push(perturbed);
                        out.push(strategy);
                    }
                    out
                })
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
            .collect()
    });
    Ok((r, runs.into_iter().flatten().collect()))
}

/// Why a perturbed start converged to an equilibrium other than the
/// reference, when the check can tell: the reference is unstable under the
/// combination's conditions (its strategy start returns to it and counts an
/// unstable direction past a located crossing), and the state the perturbed
/// start found has the other sign of `det J`, so an odd number of real
/// eigenvalues separates the two: another equilibrium across that crossing,
/// not a failure to converge. `None` when these do not all hold.
pub fn explain(
    set: &dyn KernelSet,
    r: &Reference,
    comb: &Combination,
    perturbed: &Record,
    strategy: &Record,
) -> Option<String> {
    let unstable = strategy.stability.as_deref()?.starts_with("unstable");
    let (lambda, kind) = *strategy.crossings.first()?;
    if !(strategy.returned && unstable) {
        return None;
    }
    // The reference's own sign, from a factorisation at it with the
    // combination's conditions (as the perturbed start's was taken).
    let (rod, effects, _, _) = setup(r.model.layout().elements);
    let model = Model::new(rod, conditions(r, comb), effects).ok()?;
    let direct = Options::default().with_strategy(Strategy::Direct);
    let at = rodcore::solution::solve_from(model, set, direct, &r.x).ok()?;
    let opposite = perturbed.det_sign? * at.report.det_sign < 0.0;
    opposite.then(|| {
        format!(
            "converged to another equilibrium {:.3} m away, det J of the other sign: \
             the reference is {} under these conditions, past a {kind} at load \
             fraction {lambda:.6} on the strategy start's path",
            perturbed.distance,
            strategy.stability.as_deref().unwrap_or("unstable"),
        )
    })
}

/// The degree-of-freedom count of an assembled system, shown rather than
/// asserted: the element equations leave `unknowns - rank` parameters free, two
/// of which the quaternion closures (`|q| = 1`, `q · Q = 0` at P0) take, so the
/// rest is what the 12 end conditions must fix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dof {
    pub unknowns: usize,
    pub element_equations: usize,
    /// Numerical rank of the element-equation Jacobian (singular values above
    /// `1e-10` of the largest, columns scaled).
    pub rank: usize,
    pub closures: usize,
    pub free_end_parameters: usize,
    /// Smallest and largest singular value counted in the rank.
    pub sigma_min: f64,
    pub sigma_max: f64,
}

/// Counts the free parameters of the element equations at the reference state.
pub fn degrees_of_freedom(set: &dyn KernelSet, r: &Reference) -> Dof {
    let mut sys = System::new(r.model.clone(), set);
    let n = sys.unknowns();
    let mut res = vec![0.0; n];
    let mut vals = vec![0.0; sys.nnz()];
    sys.evaluate_raw(&r.x, 1.0, &mut res, Some(&mut vals));
    let elements = sys.model().layout().elements;
    let first = sys.element_rows(0).start;
    let m = NODE_UNKNOWNS * elements;
    let mut dense = nalgebra::DMatrix::<f64>::zeros(m, n);
    for row in first..first + m {
        let span = sys.row_ptr()[row]..sys.row_ptr()[row + 1];
        for (&c, &v) in sys.col_idx()[span.clone()].iter().zip(&vals[span]) {
            dense[(row - first, c)] = v * sys.col_scale()[c];
        }
    }
    let sv = dense.singular_values();
    let sigma_max = sv.iter().copied().fold(0.0, f64::max);
    let kept: Vec<f64> = sv
        .iter()
        .copied()
        .filter(|s| *s > 1e-10 * sigma_max)
        .collect();
    let rank = kept.len();
    let sigma_min = kept.iter().copied().fold(f64::INFINITY, f64::min);
    let closures = 2;
    Dof {
        unknowns: n,
        element_equations: m,
        rank,
        closures,
        free_end_parameters: n.saturating_sub(rank + closures),
        sigma_min,
        sigma_max,
    }
}
