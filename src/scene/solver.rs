//! The optional `[solver]` table: how tightly and how long Newton works
//! (`docs/scene.md`, "`[solver]`").

use super::error::SceneError;
use super::read::Table;
use rodcore::newton::{Branch, Options};

/// The keys of `[solver]`.
pub const SOLVER_KEYS: [&str; 4] = ["tolerance", "path_tolerance", "max_iterations", "branch"];

/// The tolerances accepted: tighter than 1e-15 is below the rounding floor of
/// the scaled residual (the solve could only fail), looser than 1e-2 is not a
/// converged equilibrium.
const TOLERANCE_RANGE: (f64, f64) = (1e-15, 1e-2);
/// Newton iterations per load step.
const MAX_ITERATIONS: i64 = 1000;

/// Newton's convergence settings of a scene; the defaults are those of
/// [`Options::default`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SolverSettings {
    /// The scaled residual (infinity norm, dimensionless) the equilibrium at
    /// full load must reach.
    pub tolerance: f64,
    /// The same for the load path's points short of full load
    /// ([`Options::path_tolerance`]).
    pub path_tolerance: f64,
    /// Newton iterations per load step.
    pub max_iterations: usize,
    /// Which branch a bifurcation on the load path leads to
    /// ([`Options::branch`]): `"stable"` (the default) or `"followed"`.
    pub branch: Branch,
}

impl Default for SolverSettings {
    fn default() -> Self {
        let o = Options::default();
        SolverSettings {
            tolerance: o.tolerance(),
            path_tolerance: o.path_tolerance(),
            max_iterations: o.max_iterations(),
            branch: o.branch(),
        }
    }
}

impl SolverSettings {
    /// Reads `[solver]`; every key is optional.
    pub fn read(t: &Table) -> Result<SolverSettings, SceneError> {
        t.allow(&SOLVER_KEYS)?;
        let mut s = SolverSettings::default();
        let tolerance = |k: &str| -> Result<Option<f64>, SceneError> {
            match t.real(k)? {
                Some(v) if !(TOLERANCE_RANGE.0..=TOLERANCE_RANGE.1).contains(&v) => {
                    Err(SceneError::new(
                        t.path(k),
                        format!(
                            "{v:e} must be from {:e} to {:e} (a scaled residual, dimensionless)",
                            TOLERANCE_RANGE.0, TOLERANCE_RANGE.1
                        ),
                    ))
                }
                other => Ok(other),
            }
        };
        if let Some(v) = tolerance("tolerance")? {
            s.tolerance = v;
        }
        if let Some(v) = tolerance("path_tolerance")? {
            s.path_tolerance = v;
        }
        if let Some(n) = t.integer("max_iterations")? {
            if !(1..=MAX_ITERATIONS).contains(&n) {
                return Err(SceneError::new(
                    t.path("max_iterations"),
                    format!("{n} must be an integer from 1 to {MAX_ITERATIONS}"),
                ));
            }
            s.max_iterations = n as usize;
        }
        match t.string("branch")? {
            None => {}
            Some("stable") => s.branch = Branch::Stable,
            Some("followed") => s.branch = Branch::Followed,
            Some(other) => {
                return Err(SceneError::new(
                    t.path("branch"),
                    format!("\"{other}\" must be \"stable\" or \"followed\""),
                ));
            }
        }
        Ok(s)
    }

    /// `options` with these settings.
    pub fn apply(&self, options: Options) -> Options {
        // `read` keeps each setting inside its setter's rule (the tolerances
        // in 1e-15..=1e-2, iterations from 1), so no setter can refuse it.
        let refused = "SolverSettings::read keeps its values inside the setters' rules";
        options
            .with_tolerance(self.tolerance)
            .and_then(|o| o.with_path_tolerance(self.path_tolerance))
            .expect(refused)
            .with_max_iterations(self.max_iterations)
            .with_branch(self.branch)
    }
}
