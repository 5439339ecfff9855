//! The JSON result file: `converged`, `iterations`, `residual`, `seconds` and a
//! `nodes` array (`docs/scene.md` lists the keys and their units).

use super::table::Results;
use serde_json::{Value, json};

/// The JSON document of `r` (keys and units in `docs/scene.md`, "Results").
pub fn render(r: &Results) -> String {
    let nodes: Vec<Value> = r
        .nodes
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let mut o = json!({
                "s": n.s,
                "r": n.r,
                "q": n.q,
                "force": n.force,
                "moment": n.moment,
                "force_body": n.force_body,
                "moment_body": n.moment_body,
                "curvature": n.curvature,
            });
            if let (Some(st), Some(map)) = (r.stresses, o.as_object_mut()) {
                let s = st[i];
                map.insert("effective_tension".into(), json!(s.effective_tension));
                map.insert("true_tension".into(), json!(s.true_tension));
                map.insert("mises".into(), json!(s.mises));
                if r.pressures
                    && let Some(t) = s.mises_triaxial
                {
                    map.insert("mises_triaxial".into(), json!(t));
                }
            }
            if let (Some(c), Some(map)) = (r.contact, o.as_object_mut()) {
                map.insert("contact_force".into(), json!(c.node_force[i]));
                map.insert(
                    "contact_force_per_length".into(),
                    json!(c.node_per_length[i]),
                );
                if let Some(f) = &c.friction {
                    map.insert("friction_force".into(), json!(f.force[i]));
                    map.insert("friction_force_per_length".into(), json!(f.per_length[i]));
                    if let Some(l) = &f.lateral {
                        map.insert("lateral_friction_force".into(), json!(l.force[i]));
                        map.insert(
                            "lateral_friction_force_per_length".into(),
                            json!(l.per_length[i]),
                        );
                    }
                }
            }
            o
        })
        .collect();
    let e = r.ends;
    // Critical points the load path crossed, located and classified; the
    // stability of the answer is `stability`.
    let crossings: Vec<Value> = r
        .report
        .sign_changes
        .iter()
        .map(|c| {
            json!({
                "from_lambda": c.from_lambda,
                "to_lambda": c.to_lambda,
                "test": match c.crossing {
                    rodcore::newton::Crossing::Determinant => "determinant",
                    rodcore::newton::Crossing::PairedEigenvalues => "paired_eigenvalues",
                },
                "kind": c.kind.name(),
                "located": c.located,
            })
        })
        .collect();
    // The bifurcated branches the path switched onto.
    let switches: Vec<Value> = r
        .report
        .branch_switches
        .iter()
        .map(|b| {
            json!({
                "critical_lambda": b.critical_lambda,
                "to_lambda": b.to_lambda,
                "kind": b.kind.name(),
                "change": b.change,
            })
        })
        .collect();
    // Every start the solve tried, the successful one last.
    let starts: Vec<Value> = r
        .report
        .starts()
        .iter()
        .map(|a| {
            json!({
                "start": a.start(),
                "converged": a.converged(),
                "error": a.error(),
                "iterations": a.iterations(),
                "load_steps": a.load_steps(),
                "reached": a.reached(),
            })
        })
        .collect();
    let mut doc = json!({
        "units": "SI: m, N, N m, rad, Pa, s",
        "converged": true,
        "iterations": r.iterations(),
        "residual": r.report.residual,
        "tolerance": r.tolerance,
        "seconds": r.seconds,
        "load_steps": r.report.path.len(),
        "iterations_all_starts": r.report.iterations_all_starts(),
        "load_steps_all_starts": r.report.load_steps_all_starts(),
        "starts": starts,
        "critical_points": crossings,
        "branch_switches": switches,
        "stability": r.report.stability.name(),
        "unstable_directions": r.report.stability.unstable_directions(),
        "stability_reason": match r.report.stability {
            rodcore::newton::Stability::Undetermined(why) => Some(why.to_string()),
            _ => None,
        },
        "unconfirmed_crossings": r.report.unconfirmed_crossings,
        "crossings_relaxed": r.report.crossings_relaxed,
        "load_path_scheme": r.load_path_scheme,
        "correction_iterations": r.correction_iterations,
        "elimination_threads": r.report.elimination_threads,
        "reactions": {
            "p0": { "force": e.force[0], "moment": e.moment[0] },
            "pl": { "force": e.force[1], "moment": e.moment[1] },
        },
        "stiffness": stiffness(r.stiffness()),
        "nodes": nodes,
    });
    if let (Some(c), Some(map)) = (r.contact, doc.as_object_mut()) {
        let mut value = seabed(c);
        if let (Some(t), Some(inner)) = (r.touchdowns.first(), value.as_object_mut()) {
            inner.insert("touchdown_resolution".into(), touchdown_resolution(t));
            inner.insert(
                "touchdown_resolutions".into(),
                r.touchdowns.iter().map(touchdown_resolution).collect(),
            );
        }
        map.insert("seabed".into(), value);
    }
    if let (Some(w), Some(map)) = (r.wellbore, doc.as_object_mut()) {
        map.insert("wellbore".into(), wellbore(w));
    }
    let mut s = serde_json::to_string_pretty(&doc).unwrap_or_default();
    s.push('\n');
    s
}

/// What the `stiffness` key says of each matrix.
pub const STIFFNESS_DESCRIPTION: &str = "The stiffness of the equilibrium at its ends: \
entry (i, j) is the change of the load the support applies in component i (force, N, or \
moment about the end point, N m, along the end's axes) per unit prescribed displacement \
(m) or small rotation (rad) of component j, the other prescribed components held and the \
prescribed loads kept. Units: N/m (force per displacement), N/rad (force per rotation), \
N (moment per displacement), N m/rad (moment per rotation). Small rotations are spins \
about the end's axes applied to the equilibrium attitude, Exp(theta) q. `matrix` is the \
Hessian of the energy in (end position, theta): `tangent` (plain dF/du, dM/dtheta) plus \
1/2 [M]x in each end's rotation block; for conservative loads it is symmetric to the \
scheme's discretisation error (`asymmetry`). Rows and columns are defined (else null) \
only for prescribed displacements and rotations. `pl` is the 6 x 6 PL block of `matrix` \
(P0's prescribed components held).";

/// The `stiffness` value: its layout in `docs/solver.md`, "The stiffness of
/// the equilibrium" (the Python package hands the same value over).
pub fn stiffness(
    k: &Result<rodcore::stiffness::Stiffness, rodcore::stiffness::StiffnessError>,
) -> Value {
    use rodcore::stiffness::{COMPONENT_NAMES, COMPONENTS};
    let k = match k {
        Ok(k) => k,
        Err(e) => {
            return json!({
                "description": STIFFNESS_DESCRIPTION,
                "components": COMPONENT_NAMES,
                "error": e.to_string(),
            });
        }
    };
    let matrix = |f: &dyn Fn(usize, usize) -> Option<f64>,
                  rows: std::ops::Range<usize>|
     -> Vec<Vec<Option<f64>>> {
        rows.clone()
            .map(|i| rows.clone().map(|j| f(i, j)).collect())
            .collect()
    };
    json!({
        "description": STIFFNESS_DESCRIPTION,
        "components": COMPONENT_NAMES,
        "prescribed": (0..COMPONENTS).map(|c| k.prescribed(c)).collect::<Vec<_>>(),
        "units": (0..COMPONENTS)
            .map(|i| (0..COMPONENTS).map(|j| rodcore::stiffness::unit(i, j)).collect::<Vec<_>>())
            .collect::<Vec<_>>(),
        "matrix": matrix(&|i, j| k.matrix(i, j), 0..COMPONENTS),
        "tangent": matrix(&|i, j| k.tangent(i, j), 0..COMPONENTS),
        "pl": matrix(&|i, j| k.matrix(i, j), 6..COMPONENTS),
        "asymmetry": k.asymmetry(),
        "conservative": k.non_conservative().is_none(),
        "non_conservative": k.non_conservative(),
        "error": null,
    })
}

/// The JSON's `wellbore` value: the motion friction is mobilised along
/// (`null` frictionless), the coefficients, the hook load (N), the surface
/// torque (N m) and the total side force (N).
pub fn wellbore(w: &crate::wellbore::StringLoads) -> Value {
    json!({
        "motion": w.motion.map(|m| m.name()),
        "axial_friction": w.axial_friction,
        "lateral_friction": w.lateral_friction,
        "hook_load": w.hook_load,
        "surface_torque": w.surface_torque,
        "total_side_force": w.total_side_force,
    })
}

/// One entry of the JSON's `seabed.touchdown_resolutions` (with `[seabed]
/// touchdown = "resolved"`; the first is also `seabed.touchdown_resolution`):
/// the node put at the touchdown, its arc length `s` (m), the last estimate
/// (m), the regrades made and each one's move of the node (m) and Newton
/// iterations.
pub fn touchdown_resolution(t: &rodcore::contact::Touchdown) -> Value {
    json!({
        "node": t.node,
        "s": t.s,
        "estimate": t.estimate,
        "regrades": t.iterations(),
        "moves": t.moves,
        "newton_iterations": t.newton_iterations,
    })
}

/// The JSON's `seabed` value: the laid length (m), the touchdown points
/// (`s` in m, `r` in m), the total contact force (N) and, on a seabed with
/// friction, the total friction force (N, signed: positive toward
/// increasing `s`) and, with lateral friction, the total lateral friction
/// force (N, signed: positive toward the rod's left, `n × t`).
pub fn seabed(c: &rodcore::contact::Summary) -> Value {
    let touchdown: Vec<Value> = c
        .touchdown
        .iter()
        .map(|(s, p)| json!({ "s": s, "r": p }))
        .collect();
    let mut v = json!({
        "laid_length": c.laid_length,
        "touchdown": touchdown,
        "total_contact_force": c.total(),
    });
    if let (Some(total), Some(map)) = (c.total_friction(), v.as_object_mut()) {
        map.insert("total_friction_force".into(), json!(total));
        if let Some(lateral) = c.total_lateral_friction() {
            map.insert("total_lateral_friction_force".into(), json!(lateral));
        }
    }
    v
}
