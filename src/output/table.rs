//! The per-node results of one solve, with stresses for pipes, as every writer
//! sees them.

use crate::scene::section::Stress;
use rodcore::newton::SolveReport;
use rodcore::solution::NodeResult;
use rodcore::stiffness::{Stiffness, StiffnessError};
use rodcore::values::EndValues;
use std::sync::OnceLock;

/// Everything a writer needs from one converged solve.
pub struct Results<'a> {
    /// The equilibrium at every node, from P0 (both nodes of a joint listed).
    pub nodes: &'a [NodeResult],
    /// The stresses at every node, for pipes; `None` otherwise.
    pub stresses: Option<&'a [Stress]>,
    /// The solve's record.
    pub report: &'a SolveReport,
    /// Wall time of the solve itself (s): parsing and output excluded.
    pub seconds: f64,
    /// The end positions, rotations and support loads (inertial axes).
    pub ends: EndValues,
    /// Whether pressures were given (then `mises_triaxial` is written).
    pub pressures: bool,
    /// The scheme whose elements the load path was followed with (the model's
    /// own, or the predictor's: `rodcore::solution::Predictor`).
    pub load_path_scheme: &'static str,
    /// Newton iterations of the model's own scheme at full load after a
    /// predictor path; `None` when the path was the model's own.
    pub correction_iterations: Option<usize>,
    /// The scaled-residual tolerance the full-load point met (`[solver]`).
    pub tolerance: f64,
    /// The solve these results view, for what is computed only when asked
    /// ([`Results::stiffness`]).
    solved: &'a Solved,
    /// The seabed contact, when the scene has a seabed.
    pub contact: Option<&'a rodcore::contact::Summary>,
    /// The hook load, surface torque and side force, when the scene has a
    /// wellbore.
    pub wellbore: Option<&'a crate::wellbore::StringLoads>,
    /// Where a node was put at each of the seabed's touchdowns, in the order
    /// of the arc length, when the scene asks for it (`[seabed] touchdown =
    /// "resolved"`); empty otherwise.
    pub touchdowns: &'a [rodcore::contact::Touchdown],
}

impl<'a> Results<'a> {
    /// The stiffness of the equilibrium at its ends (`rodcore::stiffness`), or
    /// why it could not be computed: [`Solved::stiffness`].
    pub fn stiffness(&self) -> &'a Result<Stiffness, StiffnessError> {
        self.solved.stiffness()
    }

    /// Newton iterations in all (every load step).
    pub fn iterations(&self) -> usize {
        self.report.iterations.len()
    }

    /// The warnings of the solve, one sentence each: an equilibrium that is
    /// unstable (`SolveReport::stability`), and a load path that had to step
    /// across critical points.
    pub fn warnings(&self) -> Vec<String> {
        let mut out = vec![];
        if let rodcore::newton::Stability::Unstable { directions } = self.report.stability {
            out.push(format!(
                "the equilibrium is unstable: {directions} unstable direction(s); a slowly loaded rod would not stay in this shape"
            ));
        }
        if self.report.crossings_relaxed {
            out.push("the load path that stops at critical points did not reach full load; this one steps across them and may have left the branch a slowly loaded rod follows".to_string());
        }
        out
    }

    /// The node of largest `mises` and its value (Pa).
    pub fn max_mises(&self) -> Option<(usize, f64)> {
        let st = self.stresses?;
        st.iter()
            .enumerate()
            .map(|(i, s)| (i, s.mises))
            .max_by(|a, b| a.1.total_cmp(&b.1))
    }

    /// The node of largest `mises_triaxial` and its value (Pa), where pressures are
    /// known.
    pub fn max_mises_triaxial(&self) -> Option<(usize, f64)> {
        let st = self.stresses?;
        st.iter()
            .enumerate()
            .filter_map(|(i, s)| s.mises_triaxial.map(|v| (i, v)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
    }
}

pub use rodcore::vec3::norm;

/// The owned outcome of one converged solve of a scene
/// ([`crate::scene::Scene::solve`]): the solution, its per-node results and
/// stresses, and what the writers state beside them. [`Solved::results`] is
/// the view every writer (and the Python package) reads, so that they all
/// show the same numbers.
pub struct Solved {
    /// The solution (the model, the unknowns, the solver's report): read
    /// through [`Solved::solution`], so that the stiffness computed from it
    /// stays its own.
    pub(crate) solution: rodcore::solution::Solution,
    /// The equilibrium at every node, from P0 (both nodes of a joint listed).
    pub nodes: Vec<NodeResult>,
    /// The stresses at every node, for pipes; `None` otherwise.
    pub stresses: Option<Vec<Stress>>,
    /// Wall time of the solve itself (s): reading the scene and output excluded.
    pub seconds: f64,
    /// Whether pressures were given (then `mises_triaxial` is known).
    pub pressures: bool,
    /// The scaled-residual tolerance the full-load point met (`[solver]`).
    pub tolerance: f64,
    /// The scheme of the scene's elements (the load path's unless a predictor
    /// followed it: [`Solved::results`] states that one).
    pub scheme: rodcore::scheme::Scheme,
    /// The stiffness of the equilibrium at its ends, computed the first time
    /// it is asked for ([`Solved::stiffness`]).
    pub(crate) stiffness: OnceLock<Result<Stiffness, StiffnessError>>,
    /// Where and how hard the rod rests on the seabed, when the scene has one.
    pub contact: Option<rodcore::contact::Summary>,
    /// The torque and drag of a string in a wellbore, when the scene has one.
    pub wellbore: Option<crate::wellbore::StringLoads>,
    /// Where a node was put at each of the seabed's touchdowns and the
    /// regrades it took, in the order of the arc length (`[seabed]
    /// touchdown = "resolved"`); empty otherwise, or where the state has no
    /// touchdown.
    pub touchdowns: Vec<rodcore::contact::Touchdown>,
}

impl Solved {
    /// The solution (the model, the unknowns, the solver's report).
    pub fn solution(&self) -> &rodcore::solution::Solution {
        &self.solution
    }

    /// The stiffness of the equilibrium at its ends, from the solution's exact
    /// Jacobian factored at the answer ([`rodcore::solution::Solution::stiffness`]),
    /// or why it could not be computed. It is computed the first time it is
    /// asked for (about one Newton iteration's work and 12 back
    /// substitutions), by a writer or a caller, and not part of `seconds`:
    /// a caller that never reads it does not pay for it.
    pub fn stiffness(&self) -> &Result<Stiffness, StiffnessError> {
        self.stiffness
            .get_or_init(|| self.solution.stiffness(&crate::kernels::Generated))
    }

    /// The writers' view of this solve.
    pub fn results(&self) -> Results<'_> {
        let predictor = self.solution.predictor.as_ref();
        Results {
            nodes: &self.nodes,
            stresses: self.stresses.as_deref(),
            report: &self.solution.report,
            seconds: self.seconds,
            ends: self.solution.end_values(),
            pressures: self.pressures,
            tolerance: self.tolerance,
            load_path_scheme: predictor.map_or(self.scheme, |p| p.scheme).name(),
            correction_iterations: predictor.map(|p| p.correction.iterations.len()),
            solved: self,
            contact: self.contact.as_ref(),
            touchdowns: &self.touchdowns,
            wellbore: self.wellbore.as_ref(),
        }
    }
}
