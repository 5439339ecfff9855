//! The physical cases of `spanrod verify`: each builds its model for a scheme and
//! a mesh, knows its exact solution, and can write the exact field as a warm
//! start. Parameters are those of `docs/theory.md` section 8 (A = B = 100 N m²,
//! C = 80 N m², L = 40 m, helix twist 0.05 1/m).

use rodcore::effects::Effect;
use rodcore::ends::{EndConditions, EndInput, EndSpec, LoadFrame, Preset, resolve};
use rodcore::exact::RodSolution;
use rodcore::exact::catenary::Catenary;
use rodcore::exact::circle::Circle;
use rodcore::exact::elastica::Elastica;
use rodcore::exact::helix::Helix;
use rodcore::model::Model;
use rodcore::quat;
use rodcore::rod::{Rod, Section};
use rodcore::scheme::Scheme;

/// Bending stiffness A = B (N m²).
pub const BENDING: f64 = 100.0;
/// Torsional stiffness C (N m²).
pub const TORSION: f64 = 80.0;
/// Rod length (m).
pub const LENGTH: f64 = 40.0;
/// Helix body twist w_L3 (1/m).
pub const TWIST: f64 = 0.05;
/// Stations where errors are reported (m).
pub const STATIONS: [f64; 4] = [10.0, 20.0, 30.0, 40.0];

/// Catenary case: supports (m), weight per length (N/m) along -Z.
pub const CATENARY_P0: [f64; 3] = [0.0, 0.0, 0.0];
pub const CATENARY_PL: [f64; 3] = [30.0, 0.0, 5.0];

/// One physical case with its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Case {
    /// End moment `M` (N m) about body x.
    Circle { moment: f64 },
    /// Radius `R` (m) and nutation angle `th` (deg).
    Helix { radius: f64, nutation_deg: f64 },
    /// Load parameter `P L² / EI` of a dead tip force perpendicular to the clamp.
    Cantilever { load: f64 },
    /// Weight per length `w` (N/m).
    Catenary { weight: f64 },
}

/// The exact answer of a case.
pub enum Exact {
    Rod(Box<dyn RodSolution>),
    Cable(Catenary),
}

impl Exact {
    /// Exact position at arc length `s` (m).
    pub fn position(&self, s: f64) -> [f64; 3] {
        match self {
            Exact::Rod(r) => r.pose(s).r,
            Exact::Cable(c) => c.at(s).r,
        }
    }
}

impl Case {
    /// The physical case's name, as in the JSON `case` field.
    pub fn name(&self) -> &'static str {
        match self {
            Case::Circle { .. } => "circle",
            Case::Helix { .. } => "helix",
            Case::Cantilever { .. } => "cantilever",
            Case::Catenary { .. } => "catenary",
        }
    }

    /// Parameters as JSON (`M` in N m; `R` in m and `th` in deg; the load
    /// parameter `P L^2 / EI`; `w` in N/m).
    pub fn params(&self) -> serde_json::Value {
        match *self {
            Case::Circle { moment } => serde_json::json!({ "M": moment }),
            Case::Helix {
                radius,
                nutation_deg,
            } => serde_json::json!({ "R": radius, "th": nutation_deg }),
            Case::Cantilever { load } => serde_json::json!({ "load_parameter": load }),
            Case::Catenary { weight } => serde_json::json!({ "w": weight }),
        }
    }

    /// Parameters as text for tables.
    pub fn label(&self) -> String {
        match *self {
            Case::Circle { moment } => format!("M = {moment} N m"),
            Case::Helix {
                radius,
                nutation_deg,
            } => format!("R = {radius} m, th = {nutation_deg} deg"),
            Case::Cantilever { load } => format!("P L^2/EI = {load}"),
            Case::Catenary { weight } => format!("w = {weight} N/m"),
        }
    }

    fn helix(radius: f64, nutation_deg: f64) -> Helix {
        Helix {
            length: LENGTH,
            bending: BENDING,
            torsion: TORSION,
            radius,
            nutation: nutation_deg.to_radians(),
            twist: TWIST,
        }
    }

    /// The cantilever's clamp: at the origin, d1 = X, d2 = -Z, tangent Y; the
    /// tip force is along +Z.
    fn cantilever_clamp() -> [f64; 4] {
        Circle::clamp_attitude()
    }

    /// The exact solution.
    pub fn exact(&self) -> Exact {
        match *self {
            Case::Circle { moment } => Exact::Rod(Box::new(Circle {
                length: LENGTH,
                bending: BENDING,
                moment,
            })),
            Case::Helix {
                radius,
                nutation_deg,
            } => Exact::Rod(Box::new(Self::helix(radius, nutation_deg))),
            Case::Cantilever { load } => Exact::Rod(Box::new(
                Elastica::new(
                    LENGTH,
                    BENDING,
                    load * BENDING / (LENGTH * LENGTH),
                    Self::cantilever_clamp(),
                    [0.0, 0.0, 1.0],
                )
                .expect("fixed, valid cantilever parameters"),
            )),
            Case::Catenary { weight } => Exact::Cable(
                Catenary::new(CATENARY_P0, CATENARY_PL, LENGTH, weight, [0.0, 0.0, -1.0])
                    .expect("fixed, valid catenary parameters"),
            ),
        }
    }

    /// The end conditions and effects of the case.
    fn problem(&self) -> (EndConditions, Vec<Effect>) {
        match *self {
            Case::Circle { moment } => {
                let q0 = Circle::clamp_attitude();
                (
                    EndConditions {
                        p0: EndSpec::clamped([0.0; 3], q0),
                        pl: EndSpec::loaded(
                            [0.0, LENGTH, 0.0],
                            q0,
                            [0.0; 3],
                            [moment, 0.0, 0.0],
                            LoadFrame::Follower,
                        ),
                        gauge: false,
                    },
                    vec![],
                )
            }
            Case::Helix {
                radius,
                nutation_deg,
            } => {
                let h = Self::helix(radius, nutation_deg);
                let (start, end) = (h.pose(0.0), h.pose(LENGTH));
                (
                    EndConditions {
                        p0: EndSpec::clamped(start.r, start.q),
                        // Force-controlled PL: the axial force along Z and the dead
                        // moment B κ b(L) + C w3 d3(L) (docs/theory.md section 8).
                        pl: EndSpec::loaded(end.r, end.q, end.force, end.moment, LoadFrame::Dead),
                        gauge: false,
                    },
                    vec![],
                )
            }
            Case::Cantilever { load } => {
                let q0 = Self::cantilever_clamp();
                let p = load * BENDING / (LENGTH * LENGTH);
                (
                    EndConditions {
                        p0: EndSpec::clamped([0.0; 3], q0),
                        pl: EndSpec::loaded(
                            [0.0, LENGTH, 0.0],
                            q0,
                            [0.0, 0.0, p],
                            [0.0; 3],
                            LoadFrame::Dead,
                        ),
                        gauge: false,
                    },
                    vec![],
                )
            }
            Case::Catenary { weight } => {
                let q = quat::from_axes([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
                let p0 = EndInput::new(CATENARY_P0, q, Some(Preset::Pinned));
                let pl = EndInput::new(CATENARY_PL, q, Some(Preset::Pinned));
                let ends = resolve(&p0, &pl, true, LENGTH).expect("pinned-pinned resolves");
                (
                    ends,
                    vec![Effect::Weight {
                        per_length: [0.0, 0.0, -weight],
                    }],
                )
            }
        }
    }

    /// The model of the case for `scheme` on `n` uniform elements.
    pub fn model(&self, scheme: Scheme, n: usize) -> Result<Model, String> {
        let rod = Rod::uniform(LENGTH, n, Section::isotropic(BENDING, TORSION))
            .map_err(|e| e.to_string())?;
        let (ends, effects) = self.problem();
        Model::with_scheme(rod, ends, effects, scheme).map_err(|e| e.to_string())
    }

    /// The exact continuum field at the nodes, in the unknown layout: a warm
    /// start. For the catenary the attitude is the tangent's with d1 along
    /// `up × horizontal` (so the roll relative to the pinned ends' reference
    /// attitude is zero and the gauge torque starts at zero).
    pub fn warm_start(&self, model: &Model) -> Vec<f64> {
        let exact = self.exact();
        let layout = model.layout();
        let mut x = vec![0.0; layout.unknowns()];
        let mut prev: Option<[f64; 4]> = None;
        for (i, s) in model.rod().node_s().into_iter().enumerate() {
            let p = match &exact {
                Exact::Rod(rod) => rod.pose(s),
                Exact::Cable(cable) => cable_pose(cable, s),
            };
            let mut q = p.q;
            // One continuous branch of the quaternion field (q and -q are one attitude).
            if let Some(prev) = prev
                && (0..4).map(|k| q[k] * prev[k]).sum::<f64>() < 0.0
            {
                q = q.map(|v| -v);
            }
            prev = Some(q);
            let w = p.curvature;
            let dq = quat::mul(q, [0.0, w[0], w[1], w[2]]).map(|v| 0.5 * v);
            let o = layout.node_offset(i);
            // Moved off the exact field by 1 um: on fine meshes the continuum
            // already satisfies a high-order scheme's equations to the tolerance,
            // and Newton would stop at the start and report the continuum's zero
            // error instead of the discrete solution's.
            let nudge = 1e-6 * ((i % 3) as f64 - 1.0);
            x[o..o + 3].copy_from_slice(&p.r.map(|v| v + nudge));
            x[o + 3..o + 7].copy_from_slice(&q);
            x[o + 7..o + 11].copy_from_slice(&dq);
            x[o + 11..o + 14].copy_from_slice(&p.force);
        }
        x
    }
}

/// The catenary as a rod state: tangent attitude, curvature about d1, force `T t`
/// (the moment `A κ` of a rod along the catenary is left to Newton).
fn cable_pose(cable: &Catenary, s: f64) -> rodcore::exact::Pose {
    let p = cable.at(s);
    let up = cable.down.map(|d| -d);
    let h = cable.horizontal();
    let d1 = [
        up[1] * h[2] - up[2] * h[1],
        up[2] * h[0] - up[0] * h[2],
        up[0] * h[1] - up[1] * h[0],
    ];
    let t = p.tangent;
    let d2 = [
        t[1] * d1[2] - t[2] * d1[1],
        t[2] * d1[0] - t[0] * d1[2],
        t[0] * d1[1] - t[1] * d1[0],
    ];
    rodcore::exact::Pose {
        s,
        r: p.r,
        q: quat::from_axes(d1, d2, t),
        // The tangent turns toward up about horizontal × up = -d1.
        curvature: [-p.curvature, 0.0, 0.0],
        force: p.force,
        moment: [0.0; 3],
    }
}

/// Largest nodal distance to the exact solution (m) and the distances at the
/// [`STATIONS`] that are nodes of the mesh (`None` where no node lies).
pub fn errors(exact: &Exact, nodes: &[(f64, [f64; 3])]) -> (f64, Vec<Option<f64>>) {
    let dist = |s: f64, r: [f64; 3]| {
        let e = exact.position(s);
        ((r[0] - e[0]).powi(2) + (r[1] - e[1]).powi(2) + (r[2] - e[2]).powi(2)).sqrt()
    };
    let max = nodes.iter().map(|&(s, r)| dist(s, r)).fold(0.0, f64::max);
    let stations = STATIONS
        .iter()
        .map(|&st| {
            nodes
                .iter()
                .find(|(s, _)| (s - st).abs() <= 1e-9 * LENGTH)
                .map(|&(s, r)| dist(s, r))
        })
        .collect();
    (max, stations)
}
