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
        "nodes": nodes,
    });
    if let (Some(c), Some(map)) = (r.contact, doc.as_object_mut()) {
        let touchdown: Vec<Value> = c
            .touchdown
            .iter()
            .map(|(s, p)| json!({ "s": s, "r": p }))
            .collect();
        map.insert(
            "seabed".into(),
            json!({
                "laid_length": c.laid_length,
                "touchdown": touchdown,
                "total_contact_force": c.total(),
            }),
        );
    }
    let mut s = serde_json::to_string_pretty(&doc).unwrap_or_default();
    s.push('\n');
    s
}
