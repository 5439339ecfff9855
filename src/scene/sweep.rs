//! Sweeps: a scene solved over a grid of one or two parameters given by dotted
//! key paths. Points are solved in chains, each point warm-started from its
//! neighbour by plain Newton on the same assembled system (the symbolic
//! factorisation is analysed once per chain), falling back to the full starting
//! strategy and load path when a warm start fails. Chains run in parallel.

use super::error::{SceneError, show};
use super::{Scene, path};
use crate::kernels::Generated;
use rodcore::assembly::System;
use rodcore::model::Model;
use rodcore::newton::{Newton, Options, Stability, Undetermined};
use rodcore::solution::{NodeResult, Solution, direct};

/// One varied key and its values (STOP included).
#[derive(Clone, Debug, PartialEq)]
pub struct Vary {
    /// The dotted scene key path varied (`ends.p0.position.0`).
    pub key: String,
    /// Its values, from START to STOP in steps of STEP, STOP included.
    pub values: Vec<f64>,
}

impl Vary {
    /// Parses `KEY=START:STOP:STEP`.
    pub fn parse(text: &str) -> Result<Vary, String> {
        let rule = "expected KEY=START:STOP:STEP, e.g. ends.p0.position.0=-20:20:1";
        let (key, range) = text
            .split_once('=')
            .ok_or_else(|| format!("--vary {text}: {rule}"))?;
        let parts: Vec<&str> = range.split(':').collect();
        if key.is_empty() || parts.len() != 3 {
            return Err(format!("--vary {text}: {rule}"));
        }
        let mut n = [0.0; 3];
        for (i, p) in parts.iter().enumerate() {
            n[i] = p
                .trim()
                .parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| format!("--vary {text}: \"{p}\" is not a finite number ({rule})"))?;
        }
        let [start, stop, step] = n;
        if step == 0.0 || (stop - start) * step < 0.0 {
            return Err(format!(
                "--vary {text}: step {} does not lead from {} to {}",
                show(step),
                show(start),
                show(stop)
            ));
        }
        let count = ((stop - start) / step + 1e-9).floor() as usize + 1;
        if count > 100_000 {
            return Err(format!("--vary {text}: {count} values; at most 100000"));
        }
        // Values by index, not accumulation, so that STOP is hit exactly.
        let values = (0..count)
            .map(|i| {
                let v = start + step * i as f64;
                if (v - stop).abs() <= 1e-9 * step.abs() {
                    stop
                } else {
                    v
                }
            })
            .collect();
        Ok(Vary {
            key: key.to_string(),
            values,
        })
    }
}

/// The outcome of one grid point.
#[derive(Clone, Debug, PartialEq)]
pub struct Point {
    /// Indices into the first and second varied key's values.
    pub index: [usize; 2],
    /// The value of each varied key at this point, in the order of the keys.
    pub values: Vec<f64>,
    /// Whether the solve met the tolerance.
    pub converged: bool,
    /// Solved by a warm start (true) or by the full strategy (false).
    pub warm: bool,
    /// Newton iterations of the solve that produced the point (0 when it failed).
    pub iterations: usize,
    /// Outputs in the order of [`output_names`]; NaN where not converged.
    pub outputs: Vec<f64>,
    /// The stability of the point's equilibrium (`None` when it failed). A
    /// warm start carries the chain's previous point's verdict when the sign
    /// of `det J` is the same at both; otherwise it is undetermined.
    pub stability: Option<Stability>,
    /// Why the point failed; `None` when it converged.
    pub error: Option<String>,
}

/// The output columns for a scene.
pub fn output_names(scene: &Scene) -> Vec<&'static str> {
    let mut v = vec![
        "force_p0",
        "moment_p0",
        "moment_max",
        "x_pl",
        "y_pl",
        "z_pl",
    ];
    if scene.is_pipe() {
        v.extend(["tension_p0", "mises_p0", "mises_max"]);
        if scene.fluids.is_some() {
            v.extend(["mises_triaxial_p0", "mises_triaxial_max"]);
        }
    }
    v.extend(END_LOAD_COLUMNS);
    v.extend(END_ANGLE_COLUMNS);
    v.push("effective_tension_min");
    if scene.seabed.is_some() || scene.bathymetry.is_some() {
        v.extend(SEABED_COLUMNS);
    }
    if scene.wellbore.is_some() {
        v.extend(WELLBORE_COLUMNS);
    }
    if has_friction(scene) {
        v.extend(FRICTION_COLUMNS);
    }
    if has_lateral_friction(scene) {
        v.extend(LATERAL_FRICTION_COLUMNS);
    }
    v
}

/// Whether the scene's seabed (plane or grid) has friction, so that the
/// sweep has [`LATERAL_FRICTION_COLUMNS`]: whatever its slip, so that the
/// columns stay those of the first point where a sweep turns the slip.
fn has_lateral_friction(scene: &Scene) -> bool {
    scene.seabed.is_some_and(|s| s.friction().is_some())
        || scene
            .bathymetry
            .as_ref()
            .is_some_and(|g| g.friction().is_some())
}

/// Whether the scene's seabed (plane or grid) or wellbore has Coulomb
/// friction.
fn has_friction(scene: &Scene) -> bool {
    has_lateral_friction(scene)
        || scene
            .wellbore
            .as_ref()
            .is_some_and(|w| w.friction().is_some())
}

/// The wellbore's outputs, after the other columns in a scene with a
/// `[wellbore]` (`spanrod::wellbore::StringLoads`, the JSON's `wellbore`):
/// the hook load (N), the surface torque (N m) and the total side force (N).
pub const WELLBORE_COLUMNS: [&str; 3] = ["hook_load", "surface_torque", "total_side_force"];

/// The friction's output, last of the contact columns in a scene whose
/// seabed or wellbore has friction: the sum of the nodal friction forces
/// (N, each signed positive toward increasing `s`,
/// `rodcore::contact::NodeFriction`).
pub const FRICTION_COLUMNS: [&str; 1] = ["total_friction_force"];

/// The lateral friction's output, after [`FRICTION_COLUMNS`] in a scene
/// whose seabed (plane or grid) has friction: the sum of the nodal lateral friction
/// forces (N, each signed positive toward the rod's left,
/// `rodcore::contact::LateralFriction`; 0 where the slip is along the rod).
pub const LATERAL_FRICTION_COLUMNS: [&str; 1] = ["total_lateral_friction_force"];

/// The seabed's outputs, after `effective_tension_min` in a scene with a
/// `[seabed]`, plane or bathymetry grid (`rodcore::contact::Summary`): the
/// laid length (m), the arc length of the touchdown nearest PL (m, NaN when
/// no part of the rod both rests on the seabed and leaves it) and the total
/// contact force (N, the sum of the nodal forces, each along the surface's
/// normal at its node).
pub const SEABED_COLUMNS: [&str; 3] = ["laid_length", "touchdown_s", "total_contact_force"];

/// A node quantity at an arc length, as a sweep output: `NAME@S`, e.g.
/// `moment@500` (the bending moment's magnitude 500 m along the rod),
/// linearly interpolated between the nodes either side of `s`.
#[derive(Clone, Debug, PartialEq)]
pub struct Probe {
    /// The quantity.
    pub quantity: Quantity,
    /// The arc length (m), in `[0, L]`.
    pub s: f64,
    /// The column's name as given, `NAME@S`.
    pub name: String,
}

/// The node quantities a [`Probe`] reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Position components (m).
    X,
    /// See [`Quantity::X`].
    Y,
    /// See [`Quantity::X`].
    Z,
    /// The internal force's magnitude (N).
    Force,
    /// The internal moment's magnitude (N m).
    Moment,
    /// The axial internal force `n · d3` (N): for a pipe in fluids the
    /// effective tension.
    Tension,
    /// The curvature's magnitude, bending only `|(w1, w2)|` (1/m).
    Curvature,
}

impl Quantity {
    /// Every quantity with its name and SI unit.
    pub const ALL: [(Quantity, &'static str, &'static str); 7] = [
        (Quantity::X, "x", "m"),
        (Quantity::Y, "y", "m"),
        (Quantity::Z, "z", "m"),
        (Quantity::Force, "force", "N"),
        (Quantity::Moment, "moment", "N m"),
        (Quantity::Tension, "tension", "N"),
        (Quantity::Curvature, "curvature", "1/m"),
    ];

    /// The quantity's SI unit.
    pub fn unit(self) -> &'static str {
        Quantity::ALL
            .iter()
            .find(|(q, _, _)| *q == self)
            .map_or("", |(_, _, u)| u)
    }

    fn at(self, n: &NodeResult) -> f64 {
        let norm = crate::output::table::norm;
        match self {
            Quantity::X => n.r[0],
            Quantity::Y => n.r[1],
            Quantity::Z => n.r[2],
            Quantity::Force => norm(n.force),
            Quantity::Moment => norm(n.moment),
            Quantity::Tension => {
                let t = n.tangent();
                (0..3).map(|k| n.force[k] * t[k]).sum()
            }
            Quantity::Curvature => n.curvature[0].hypot(n.curvature[1]),
        }
    }
}

impl Probe {
    /// `NAME@S` for a rod of `length` m; the error says what is wrong.
    pub fn parse(text: &str, length: f64) -> Result<Probe, String> {
        let names: Vec<&str> = Quantity::ALL.iter().map(|(_, n, _)| *n).collect();
        let Some((name, s)) = text.split_once('@') else {
            return Err(format!(
                "{text}: expected NAME@S, e.g. moment@{}",
                length / 2.0
            ));
        };
        let quantity = Quantity::ALL
            .iter()
            .find(|(_, n, _)| *n == name)
            .map(|(q, _, _)| *q)
            .ok_or_else(|| {
                format!(
                    "{text}: {name} is not a node quantity (expected one of {})",
                    names.join(", ")
                )
            })?;
        let s: f64 = s
            .parse()
            .map_err(|_| format!("{text}: {s} is not a number (the arc length, m)"))?;
        if !(s.is_finite() && (0.0..=length).contains(&s)) {
            return Err(format!(
                "{text}: s = {s} m must lie on the rod, from 0 to {length} m"
            ));
        }
        Ok(Probe {
            quantity,
            s,
            name: text.to_string(),
        })
    }

    /// The value on `nodes` (from P0, increasing s): linear between the two
    /// nodes either side of `s` (at a joint's two nodes, the P0 side's).
    pub fn value(&self, nodes: &[NodeResult]) -> f64 {
        let i = nodes
            .partition_point(|n| n.s < self.s)
            .clamp(1, nodes.len() - 1);
        let (a, b) = (&nodes[i - 1], &nodes[i]);
        let (va, vb) = (self.quantity.at(a), self.quantity.at(b));
        if b.s > a.s {
            va + (vb - va) * (self.s - a.s) / (b.s - a.s)
        } else {
            va
        }
    }
}

/// An entry of the equilibrium's end stiffness as a sweep output:
/// `stiffness:ROW:COLUMN`, each a component of `rodcore::stiffness::COMPONENT_NAMES`
/// (`p0.x` .. `pl.rz`), e.g. `stiffness:pl.x:pl.x` (N/m). The entry of the
/// symmetric measure (`Stiffness::matrix`), computed per point from the exact
/// Jacobian factored once.
#[derive(Clone, Debug, PartialEq)]
pub struct StiffnessEntry {
    /// The row: the component whose load changes.
    pub row: usize,
    /// The column: the component moved.
    pub column: usize,
    /// The column's name as given.
    pub name: String,
}

impl StiffnessEntry {
    /// The prefix that names a stiffness entry in `--output`.
    pub const PREFIX: &'static str = "stiffness:";

    /// `stiffness:ROW:COLUMN` for `scene`: both components must be prescribed
    /// displacements or rotations there (the entry is defined only then).
    pub fn parse(text: &str, scene: &Scene) -> Result<StiffnessEntry, String> {
        use rodcore::stiffness::COMPONENT_NAMES;
        let rule = format!(
            "expected stiffness:ROW:COLUMN with ROW and COLUMN among {}, e.g. stiffness:pl.x:pl.x",
            COMPONENT_NAMES.join(", ")
        );
        let rest = text
            .strip_prefix(Self::PREFIX)
            .ok_or_else(|| format!("{text}: {rule}"))?;
        let Some((a, b)) = rest.split_once(':') else {
            return Err(format!("{text}: {rule}"));
        };
        let find = |c: &str| {
            COMPONENT_NAMES
                .iter()
                .position(|n| *n == c)
                .ok_or_else(|| format!("{text}: {c} is not an end component ({rule})"))
        };
        let (row, column) = (find(a)?, find(b)?);
        for c in [row, column] {
            let spec = [&scene.ends.p0, &scene.ends.pl][c / 6];
            if !matches!(
                spec.conditions[c % 6],
                rodcore::ends::Condition::Displacement(_)
            ) {
                return Err(format!(
                    "{text}: {} is not prescribed in this scene (its condition is a load or a \
                     spring); the stiffness is defined only between prescribed displacements \
                     and rotations",
                    COMPONENT_NAMES[c]
                ));
            }
        }
        Ok(StiffnessEntry {
            row,
            column,
            name: text.to_string(),
        })
    }

    /// The entry's SI unit (N/m, N/rad, N or N m/rad).
    pub fn unit(&self) -> &'static str {
        rodcore::stiffness::unit(self.row, self.column)
    }
}

/// The names of the scene's probes, after [`output_names`] in a point's
/// outputs.
pub fn probe_names(scene: &Scene) -> Vec<String> {
    scene
        .probes
        .iter()
        .map(|p| p.name.clone())
        .chain(scene.stiffness_entries.iter().map(|e| e.name.clone()))
        .collect()
}

/// The SI unit of output `name` ([`output_names`]).
pub fn output_unit(name: &str) -> &'static str {
    if name.starts_with("mises") {
        "Pa"
    } else if name.starts_with("moment") || name == "surface_torque" {
        "N m"
    } else if name.starts_with("angle") {
        "rad"
    } else if (name.ends_with("_pl") && name.len() == 4)
        || name == "laid_length"
        || name == "touchdown_s"
    {
        "m"
    } else {
        "N"
    }
}

/// The angle (rad) between each end's tangent and its reference tangent, at
/// P0 then PL: a flex joint's or a tensioner's rotation.
pub const END_ANGLE_COLUMNS: [&str; 2] = ["angle_p0", "angle_pl"];

/// The loads the supports apply, by component in inertial axes (N, N m), at
/// P0 then PL: the signed counterparts of `force_p0` and `moment_p0`.
pub const END_LOAD_COLUMNS: [&str; 12] = [
    "force_p0_x",
    "force_p0_y",
    "force_p0_z",
    "moment_p0_x",
    "moment_p0_y",
    "moment_p0_z",
    "force_pl_x",
    "force_pl_y",
    "force_pl_z",
    "moment_pl_x",
    "moment_pl_y",
    "moment_pl_z",
];

fn outputs(scene: &Scene, solution: &Solution) -> Vec<f64> {
    let nodes = solution.nodes();
    let ends = solution.end_values();
    let norm = crate::output::table::norm;
    let last = nodes[nodes.len() - 1].r;
    let mut v = vec![
        norm(ends.force[0]),
        norm(ends.moment[0]),
        nodes.iter().map(|n| norm(n.moment)).fold(0.0, f64::max),
        last[0],
        last[1],
        last[2],
    ];
    if let Some(st) = scene.stresses(&nodes) {
        v.push(st[0].true_tension);
        v.push(st[0].mises);
        v.push(st.iter().map(|s| s.mises).fold(0.0, f64::max));
        if scene.fluids.is_some() {
            v.push(st[0].mises_triaxial.unwrap_or(f64::NAN));
            v.push(
                st.iter()
                    .filter_map(|s| s.mises_triaxial)
                    .fold(0.0, f64::max),
            );
        }
    }
    for end in 0..2 {
        v.extend(ends.force[end]);
        v.extend(ends.moment[end]);
    }
    for (node, spec) in [
        (&nodes[0], &scene.ends.p0),
        (&nodes[nodes.len() - 1], &scene.ends.pl),
    ] {
        let reference = rodcore::quat::director(spec.attitude, 2);
        let cos: f64 = (0..3).map(|k| node.tangent()[k] * reference[k]).sum();
        v.push(cos.clamp(-1.0, 1.0).acos());
    }
    // The axial internal force: for a pipe in fluids the effective tension,
    // since the model's weight is the buoyed weight.
    v.push(
        nodes
            .iter()
            .map(|n| {
                let t = n.tangent();
                (0..3).map(|k| n.force[k] * t[k]).sum::<f64>()
            })
            .fold(f64::INFINITY, f64::min),
    );
    let contact =
        (scene.seabed.is_some() || scene.bathymetry.is_some() || scene.wellbore.is_some())
            .then(|| rodcore::contact::Summary::of(&solution.model, &solution.x, &Generated));
    if let Some(contact) = &contact {
        if scene.seabed.is_some() || scene.bathymetry.is_some() {
            v.push(contact.laid_length);
            v.push(contact.touchdown.last().map_or(f64::NAN, |t| t.0));
            v.push(contact.total());
        }
        if scene.wellbore.is_some() {
            let loads = crate::wellbore::StringLoads::of(&solution.model, &ends, contact);
            v.push(loads.map_or(f64::NAN, |l| l.hook_load));
            v.push(loads.map_or(f64::NAN, |l| l.surface_torque));
            v.push(loads.map_or(f64::NAN, |l| l.total_side_force));
        }
        if has_friction(scene) {
            v.push(contact.total_friction().unwrap_or(f64::NAN));
        }
        if has_lateral_friction(scene) {
            v.push(contact.total_lateral_friction().unwrap_or(0.0));
        }
    }
    v.extend(scene.probes.iter().map(|p| p.value(&nodes)));
    if !scene.stiffness_entries.is_empty() {
        // One factorisation for every entry asked; NaN where it cannot be had.
        let k = solution.stiffness(&Generated).ok();
        v.extend(scene.stiffness_entries.iter().map(|e| {
            k.as_ref()
                .and_then(|k| k.matrix(e.row, e.column))
                .unwrap_or(f64::NAN)
        }));
    }
    v
}

/// The scenes of every grid point, in grid order (first key fastest), checked
/// before anything is solved.
pub fn scenes(base: &toml::Value, vary: &[Vary]) -> Result<Vec<(Scene, [usize; 2])>, SceneError> {
    let n0 = vary.first().map_or(1, |v| v.values.len());
    let n1 = vary.get(1).map_or(1, |v| v.values.len());
    let mut out = Vec::with_capacity(n0 * n1);
    for j in 0..n1 {
        for i in 0..n0 {
            let mut value = base.clone();
            for (k, v) in vary.iter().enumerate() {
                let x = v.values[if k == 0 { i } else { j }];
                path::set(&mut value, &v.key, x)?;
            }
            let scene = Scene::from_value(value).map_err(|e| {
                let at: Vec<String> = vary
                    .iter()
                    .enumerate()
                    .map(|(k, v)| {
                        format!("{} = {}", v.key, show(v.values[if k == 0 { i } else { j }]))
                    })
                    .collect();
                SceneError::new(e.key, format!("{} (at {})", e.message, at.join(", ")))
            })?;
            out.push((scene, [i, j]));
        }
    }
    Ok(out)
}

/// The chains: contiguous blocks of rows (of points, for one key), traversed as
/// a snake so that each point neighbours the one before.
pub fn chains(n0: usize, n1: usize, threads: usize) -> Vec<Vec<usize>> {
    let threads = threads.max(1);
    let id = |i: usize, j: usize| j * n0 + i;
    if n1 == 1 {
        let per = n0.div_ceil(threads);
        return (0..n0)
            .collect::<Vec<_>>()
            .chunks(per.max(1))
            .map(|c| c.to_vec())
            .collect();
    }
    let per = n1.div_ceil(threads);
    (0..n1)
        .collect::<Vec<_>>()
        .chunks(per.max(1))
        .map(|rows| {
            let mut chain = vec![];
            for (k, &j) in rows.iter().enumerate() {
                if k % 2 == 0 {
                    chain.extend((0..n0).map(|i| id(i, j)));
                } else {
                    chain.extend((0..n0).rev().map(|i| id(i, j)));
                }
            }
            chain
        })
        .collect()
}

/// The value of each varied key at grid point `p`.
fn grid_values(scenes: &[(Scene, [usize; 2])], vary: &[Vary], p: usize) -> Vec<f64> {
    let [i, j] = scenes[p].1;
    vary.iter()
        .enumerate()
        .map(|(k, v)| v.values[if k == 0 { i } else { j }])
        .collect()
}

/// Solves the points `chain` in order, each warm-started from the one before.
/// `values(p)` are the swept values of point `p`; `secant(a, b, p)` says
/// whether `a`, `b`, `p` lie evenly on a line, so that the state at `p` is
/// predicted by extrapolating from `a` and `b`.
fn solve_chain(
    scenes: &[(Scene, [usize; 2])],
    chain: &[usize],
    values: &(dyn Fn(usize) -> Vec<f64> + Sync),
    secant: &(dyn Fn(usize, usize, usize) -> bool + Sync),
    tick: &(dyn Fn() + Sync),
    each: &(dyn Fn(usize, &Solution) + Sync),
) -> Vec<(usize, Point)> {
    let mut out = Vec::with_capacity(chain.len());
    let Some(&first) = chain.first() else {
        return out;
    };
    let failed = |p: usize, names: usize, e: String| Point {
        index: scenes[p].1,
        values: values(p),
        converged: false,
        warm: false,
        stability: None,
        iterations: 0,
        outputs: vec![f64::NAN; names],
        error: Some(e),
    };
    let names = output_names(&scenes[first].0).len() + probe_names(&scenes[first].0).len();
    let models: Vec<Result<Model, SceneError>> =
        chain.iter().map(|&p| scenes[p].0.model()).collect();
    let Ok(model0) = models[0].clone() else {
        for &p in chain {
            out.push((p, failed(p, names, "model".to_string())));
            tick();
        }
        return out;
    };
    let mut system = System::new(model0, &Generated);
    let Ok(mut newton) = Newton::new(&mut system, scenes[first].0.solver.apply(direct())) else {
        for &p in chain {
            out.push((p, failed(p, names, "analysis".to_string())));
            tick();
        }
        return out;
    };
    // The last two solved points (point, state), for a secant predictor
    // along straight runs of the chain.
    let mut previous: Option<Vec<f64>> = None;
    // The last solved point's stability and sign of `det J`: a warm start
    // is a step of a continuation in the swept values from it.
    let mut last_stability: Option<(Stability, f64)> = None;
    let mut history: Vec<(usize, Vec<f64>)> = vec![];
    // The end conditions of the previous solved point's model.
    let mut previous_ends: Option<rodcore::ends::EndConditions> = None;
    let mut guess = vec![];
    for (k, &p) in chain.iter().enumerate() {
        let scene = &scenes[p].0;
        let model = match &models[k] {
            Ok(m) => m.clone(),
            Err(e) => {
                out.push((p, failed(p, names, e.to_string())));
                tick();
                continue;
            }
        };
        let mut solved: Option<(Solution, bool)> = None;
        // The live solver takes the point's model and settings only through
        // `set_model` / `set_options`, which derive every cached value again;
        // a model of another structure is refused, and the point is solved cold.
        if let Some(x0) = &previous
            && newton.set_model(model.clone()).is_ok()
            && newton.set_options(scene.solver.apply(direct())).is_ok()
        {
            guess.clone_from(x0);
            if let [(a, xa), (b, xb)] = &history[..]
                && secant(*a, *b, p)
                && xa.len() == guess.len()
            {
                for i in 0..guess.len() {
                    guess[i] += xb[i] - xa[i];
                }
            }
            // On a seabed (plane or grid) a step whose touchdown moves by
            // some elements changes the active set at once, where plain
            // Newton's steps are damped to nothing; a sweep of end values then follows the end
            // values from the previous point's equilibrium instead
            // (`rodcore::solution::follow_end_values`), which changes it
            // node by node, before it falls back to a cold solve.
            let warm = newton.solve(&guess).or_else(|e| {
                let moved = previous_ends.as_ref() != Some(model.ends());
                if model.surface().is_some() && moved {
                    rodcore::solution::follow_end_values(&mut newton, x0)
                } else {
                    Err(e)
                }
            });
            if let Ok((x, mut report)) = warm {
                report.stability = chained_stability(last_stability, &model, report.det_sign);
                solved = Some((
                    Solution {
                        model: model.clone(),
                        x,
                        report,
                        start: None,
                        predictor: None,
                    },
                    true,
                ));
            }
        }
        let result = match solved {
            Some(s) => Ok(s),
            None => {
                let options = scene.solver.apply(Options::default());
                rodcore::solution::solve(model, &Generated, options).map(|s| (s, false))
            }
        };
        // A state resting on the seabed beyond its grid is refused, as
        // `Scene::solve` refuses it; it is no start for the next point.
        let result = result
            .map_err(|e| e.to_string())
            .and_then(|(solution, warm)| off_grid(&solution).map(|()| (solution, warm)));
        match result {
            Ok((solution, warm)) => {
                // With `touchdown = "resolved"` the point's answer is its
                // state with a node moved onto the touchdown, as
                // `Scene::solve` gives it; the chain's warm starts stay on
                // the scene's own mesh, which every point shares (each
                // regraded mesh is that point's own).
                let shown = match scene.touchdown {
                    None => Ok(None),
                    Some(settle) => {
                        let options = scene.solver.apply(Options::default());
                        rodcore::contact::resolve_touchdown(
                            solution.clone(),
                            &Generated,
                            options,
                            settle,
                        )
                        .map(Some)
                        .map_err(|e| format!("seabed.touchdown: {e}"))
                    }
                };
                previous = Some(solution.x.clone());
                previous_ends = Some(solution.model.ends().clone());
                last_stability = Some((solution.report.stability, solution.report.det_sign));
                history.push((p, solution.x.clone()));
                if history.len() > 2 {
                    history.remove(0);
                }
                match shown {
                    Ok(resolved) => {
                        // The point's iterations are the solve's on the
                        // scene's mesh and every regrade's.
                        let (answer, regrades) = match &resolved {
                            Some(r) => (
                                &r.solution,
                                r.touchdowns
                                    .first()
                                    .map_or(0, |t| t.newton_iterations.iter().sum()),
                            ),
                            None => (&solution, 0),
                        };
                        each(p, answer);
                        let iterations = solution.report.iterations.len() + regrades;
                        out.push((
                            p,
                            Point {
                                index: scenes[p].1,
                                values: values(p),
                                converged: true,
                                warm,
                                stability: Some(answer.report.stability),
                                iterations,
                                outputs: outputs(scene, answer),
                                error: None,
                            },
                        ));
                    }
                    Err(e) => out.push((p, failed(p, names, e))),
                }
            }
            Err(e) => out.push((p, failed(p, names, e))),
        }
        tick();
    }
    out
}

/// A solved point's state resting on the seabed beyond its bathymetry grid,
/// as an error (the scene's own check, `Scene::solve`).
fn off_grid(solution: &Solution) -> Result<(), String> {
    let Some(grid) = solution.model.bathymetry() else {
        return Ok(());
    };
    let contact = rodcore::contact::Summary::of(&solution.model, &solution.x, &Generated);
    super::off_grid(grid, &contact, &solution.nodes()).map_err(|e| e.to_string())
}

/// The stability of a warm-started point of a chain: the previous point's
/// when `det J` has the same sign at both (no crossing of an odd number of
/// real eigenvalues between them; a pair crossing, as of the two bending
/// modes of an isotropic section, is not seen), undetermined otherwise, and
/// undetermined for a load that is not conservative.
fn chained_stability(last: Option<(Stability, f64)>, model: &Model, det_sign: f64) -> Stability {
    if let Some(load) = model.non_conservative() {
        return Stability::Undetermined(Undetermined::NonConservative(load));
    }
    match last {
        Some((s, sign)) if sign != 0.0 && sign == det_sign => s,
        Some((_, sign)) if sign != 0.0 && det_sign != 0.0 => {
            Stability::Undetermined(Undetermined::SignChangedInChain)
        }
        _ => Stability::Undetermined(Undetermined::NoLoadPath),
    }
}

/// Solves every point; `tick` is called once per point (from any thread).
pub fn run(
    scenes: &[(Scene, [usize; 2])],
    vary: &[Vary],
    threads: usize,
    tick: &(dyn Fn() + Sync),
) -> Vec<Point> {
    run_observed(scenes, vary, threads, tick, &|_, _| {})
}

/// [`run`], calling `each(p, solution)` with every converged point's index
/// in `scenes` and its solution, warm or cold (from the thread that solved
/// it), before its outputs are taken: the whole state of each point, for a
/// caller that needs more than the outputs (`tests/seabed_sweep.rs`
/// compares warm points with cold solves node by node).
pub fn run_observed(
    scenes: &[(Scene, [usize; 2])],
    vary: &[Vary],
    threads: usize,
    tick: &(dyn Fn() + Sync),
    each: &(dyn Fn(usize, &Solution) + Sync),
) -> Vec<Point> {
    let n0 = vary.first().map_or(1, |v| v.values.len());
    let n1 = vary.get(1).map_or(1, |v| v.values.len());
    let chains = chains(n0, n1, threads);
    let values = |p: usize| grid_values(scenes, vary, p);
    // Evenly on a line in the grid: one index step the same as the last.
    let secant = |a: usize, b: usize, p: usize| {
        let (a, b, here) = (scenes[a].1, scenes[b].1, scenes[p].1);
        (0..2).all(|d| here[d] as i64 - b[d] as i64 == b[d] as i64 - a[d] as i64)
    };
    let threads = chains.len();
    collect(scenes, &chains, threads, &values, &secant, tick, each)
}

/// Solves `chains` on at most `threads` threads, each taking the next chain
/// not yet begun; every point's result lands at its own index whichever
/// thread solved it, and a chain's points follow its order, so the results do
/// not depend on `threads`.
fn collect(
    scenes: &[(Scene, [usize; 2])],
    chains: &[Vec<usize>],
    threads: usize,
    values: &(dyn Fn(usize) -> Vec<f64> + Sync),
    secant: &(dyn Fn(usize, usize, usize) -> bool + Sync),
    tick: &(dyn Fn() + Sync),
    each: &(dyn Fn(usize, &Solution) + Sync),
) -> Vec<Point> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let mut results: Vec<Option<Point>> = vec![None; scenes.len()];
    std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads.clamp(1, chains.len().max(1)))
            .map(|_| {
                s.spawn(|| {
                    let mut solved = vec![];
                    loop {
                        let c = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                        let Some(chain) = chains.get(c) else {
                            return solved;
                        };
                        solved.extend(solve_chain(scenes, chain, values, secant, tick, each));
                    }
                })
            })
            .collect();
        for h in handles {
            if let Ok(points) = h.join() {
                for (p, point) in points {
                    results[p] = Some(point);
                }
            }
        }
    });
    results
        .into_iter()
        .enumerate()
        .map(|(p, r)| {
            r.unwrap_or_else(|| Point {
                index: scenes[p].1,
                values: vec![],
                converged: false,
                warm: false,
                stability: None,
                iterations: 0,
                outputs: vec![],
                error: Some("the chain's thread panicked".to_string()),
            })
        })
        .collect()
}

/// The default length of a case table's warm-start chains (cases).
pub const CHAIN: usize = 50;

/// A table of cases: each row a case, each column a sweep key (the dotted
/// scene paths of `--vary`), the values in the key's SI unit
/// (`docs/scene.md`).
#[derive(Clone, Debug, PartialEq)]
pub struct Cases {
    /// The dotted scene key of each column.
    pub keys: Vec<String>,
    /// The cases, each with one value per key.
    pub rows: Vec<Vec<f64>>,
}

impl Cases {
    /// A table of `rows` over `keys`: at least one key, no key empty or
    /// given twice, every row as long as `keys`, every value finite. The
    /// error names the key, the row (from 1) and the value.
    pub fn new(keys: Vec<String>, rows: Vec<Vec<f64>>) -> Result<Cases, String> {
        if keys.is_empty() {
            return Err("a case table needs at least one key (column)".to_string());
        }
        for (i, k) in keys.iter().enumerate() {
            if k.trim().is_empty() {
                return Err(format!("column {}: the key is empty", i + 1));
            }
            if keys[..i].contains(k) {
                return Err(format!("column {}: the key {k} is given twice", i + 1));
            }
        }
        for (r, row) in rows.iter().enumerate() {
            if row.len() != keys.len() {
                return Err(format!(
                    "case {}: {} values for {} keys",
                    r + 1,
                    row.len(),
                    keys.len()
                ));
            }
            for (k, v) in keys.iter().zip(row) {
                if !v.is_finite() {
                    return Err(format!("case {}, {k}: {v} is not a finite number", r + 1));
                }
            }
        }
        Ok(Cases { keys, rows })
    }

    /// Reads a CSV case table: a header of keys, then one row of numbers per
    /// case; blank lines are skipped. The error names the line (from 1), the
    /// column's key and the value.
    pub fn parse_csv(text: &str) -> Result<Cases, String> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((_, head)) = lines.next() else {
            return Err("empty: expected a header of scene keys, then one row per case".into());
        };
        let keys: Vec<String> = head.split(',').map(|k| k.trim().to_string()).collect();
        let mut rows = vec![];
        for (n, line) in lines {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != keys.len() {
                return Err(format!(
                    "line {}: {} values for the header's {} keys",
                    n + 1,
                    cells.len(),
                    keys.len()
                ));
            }
            let mut row = Vec::with_capacity(keys.len());
            for (k, c) in keys.iter().zip(cells) {
                let v = c.trim().parse::<f64>().ok().filter(|v| v.is_finite());
                row.push(v.ok_or_else(|| {
                    format!(
                        "line {}, {k}: \"{}\" is not a finite number",
                        n + 1,
                        c.trim()
                    )
                })?);
            }
            rows.push(row);
        }
        if rows.is_empty() {
            return Err("no cases: the header is not followed by any row".into());
        }
        Cases::new(keys, rows).map_err(|e| format!("header: {e}"))
    }

    /// The scenes of every case, in order (point index `[row, 0]`), checked
    /// before anything is solved; the error names the case.
    pub fn scenes(&self, base: &toml::Value) -> Result<Vec<(Scene, [usize; 2])>, SceneError> {
        let mut out = Vec::with_capacity(self.rows.len());
        for (r, row) in self.rows.iter().enumerate() {
            let mut value = base.clone();
            let at = || {
                let parts: Vec<String> = self
                    .keys
                    .iter()
                    .zip(row)
                    .map(|(k, v)| format!("{k} = {}", show(*v)))
                    .collect();
                format!("case {}: {}", r + 1, parts.join(", "))
            };
            for (k, v) in self.keys.iter().zip(row) {
                path::set(&mut value, k, *v)
                    .map_err(|e| SceneError::new(e.key, format!("{} (at {})", e.message, at())))?;
            }
            let scene = Scene::from_value(value)
                .map_err(|e| SceneError::new(e.key, format!("{} (at {})", e.message, at())))?;
            out.push((scene, [r, 0]));
        }
        Ok(out)
    }

    /// The rows of shard `k` of `n` (from 1): a contiguous block of whole
    /// chains of `chain` cases, so that each shard's chains are the unsharded
    /// run's and the shards' results, concatenated in order, are its results.
    pub fn shard(&self, k: usize, n: usize, chain: usize) -> std::ops::Range<usize> {
        let rows = self.rows.len();
        let chain = chain.max(1);
        let chains = rows.div_ceil(chain);
        let n = n.max(1);
        let k = k.clamp(1, n);
        let first = (k - 1) * chains / n;
        let last = k * chains / n;
        (first * chain).min(rows)..(last * chain).min(rows)
    }

    /// The table of the rows `range`.
    pub fn rows_of(&self, range: std::ops::Range<usize>) -> Cases {
        Cases {
            keys: self.keys.clone(),
            rows: self.rows[range].to_vec(),
        }
    }
}

/// Solves the cases of `scenes` (from [`Cases::scenes`]) in chains of `chain`
/// consecutive cases from the first, each case warm-started from the one
/// before in its chain, as a grid's points are ([`run`]); the chains run on
/// at most `threads` threads and the results do not depend on how many.
/// `tick` is called once per case.
pub fn run_cases(
    scenes: &[(Scene, [usize; 2])],
    cases: &Cases,
    chain: usize,
    threads: usize,
    tick: &(dyn Fn() + Sync),
) -> Vec<Point> {
    let ids: Vec<usize> = (0..scenes.len()).collect();
    let chains: Vec<Vec<usize>> = ids.chunks(chain.max(1)).map(|c| c.to_vec()).collect();
    let values = |p: usize| cases.rows[p].clone();
    // Evenly on a line: every key changed by exactly the last change.
    let secant = |a: usize, b: usize, p: usize| {
        let (a, b, here) = (&cases.rows[a], &cases.rows[b], &cases.rows[p]);
        (0..here.len()).all(|k| here[k] - b[k] == b[k] - a[k])
    };
    collect(scenes, &chains, threads, &values, &secant, tick, &|_, _| {})
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_are_contiguous_blocks_of_whole_chains_covering_the_table() {
        for rows in [0usize, 1, 7, 23, 50, 200, 201] {
            let cases = Cases {
                keys: vec!["a".into()],
                rows: (0..rows).map(|i| vec![i as f64]).collect(),
            };
            for chain in [1usize, 4, 25, 1000] {
                for n in [1usize, 2, 3, 7, 64] {
                    let mut next = 0;
                    for k in 1..=n {
                        let r = cases.shard(k, n, chain);
                        assert_eq!(r.start, next, "rows {rows} chain {chain} shard {k}/{n}");
                        assert!(r.start.is_multiple_of(chain) || r.start == rows);
                        next = r.end;
                    }
                    assert_eq!(next, rows, "rows {rows} chain {chain} of {n}");
                }
            }
        }
    }

    #[test]
    fn a_case_table_names_the_line_the_key_and_the_value() {
        let c = Cases::parse_csv("a,b\n1,2\n\n3, 4.5\n").unwrap();
        assert_eq!(c.keys, ["a", "b"]);
        assert_eq!(c.rows, [vec![1.0, 2.0], vec![3.0, 4.5]]);
        let e = Cases::parse_csv("a,b\n1,2\n3,inf\n").unwrap_err();
        assert_eq!(e, "line 3, b: \"inf\" is not a finite number");
        assert!(Cases::parse_csv("").is_err());
        assert!(
            Cases::parse_csv("a,,b\n1,2,3\n")
                .unwrap_err()
                .contains("column 2")
        );
    }

    #[test]
    fn vary_includes_stop_and_chains_cover_the_grid() {
        let v = Vary::parse("effects.1.direction=-180:180:30").unwrap();
        assert_eq!(v.values.len(), 13);
        assert_eq!(v.values[12], 180.0);
        let v = Vary::parse("a=0:1:0.1").unwrap();
        assert_eq!(v.values.len(), 11);
        assert_eq!(v.values[10], 1.0);
        assert!(Vary::parse("a=0:1:-1").is_err());
        let c = chains(41, 41, 2);
        let mut all: Vec<usize> = c.concat();
        all.sort();
        assert_eq!(all, (0..41 * 41).collect::<Vec<_>>());
        // Neighbours: consecutive points of a chain differ by one grid step.
        for chain in &c {
            for w in chain.windows(2) {
                let (a, b) = ((w[0] % 41, w[0] / 41), (w[1] % 41, w[1] / 41));
                assert_eq!(a.0.abs_diff(b.0) + a.1.abs_diff(b.1), 1);
            }
        }
    }
}
