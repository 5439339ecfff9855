//! Solver settings and their validating setters.

use crate::error::OptionsError;

/// How to reach full load.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Strategy {
    /// Follow the load path from the start state (the default).
    LoadPath,
    /// Plain Newton at full load from the given start.
    Direct,
}

/// Which branch the load path ends on when it passes a bifurcation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Branch {
    /// At each located bifurcation (simple, or a repeated eigenvalue) the
    /// path switches onto the bifurcated branch along the critical mode and
    /// follows it (`docs/solver.md`, "Branch switching"): past a critical
    /// load the answer is the buckled shape, not the unstable one the
    /// fundamental branch carries on to.
    #[default]
    Stable,
    /// The path keeps to the branch it follows from the start through every
    /// critical point: past a bifurcation the answer is unstable, and its
    /// `stability` says so.
    Followed,
}

/// Which factorisation solves the Newton steps.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LinearChoice {
    /// The block-banded solver when the pattern fits the layout's band (it
    /// always does for assembled models), else faer's general sparse LU. A
    /// pivot the banded solver finds too small is checked by faer's LU on the
    /// same values before the matrix is called singular (`SecondOpinion`).
    #[default]
    Auto,
    /// faer's simplicial sparse LU (the general path).
    Faer,
    /// The specialised almost-block-diagonal elimination (`banded`).
    Banded,
}

/// How the block-banded LU eliminates.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Elimination {
    /// Two-sided when `Options::threads` is at least 2 (not the default)
    /// and the rod has at least [`super::TWO_SIDED_MIN_ELEMENTS`] elements, else
    /// top-down.
    #[default]
    Auto,
    /// One pass from P0 to PL (one thread).
    TopDown,
    /// From both ends at once, meeting at the middle node: the halves'
    /// assembly, elimination, back substitution and the line search's
    /// residual run on two threads when `Options::threads` is at least 2,
    /// one after the other on the calling thread otherwise (the same
    /// numbers, bit for bit). It pivots in other windows than
    /// [`Elimination::TopDown`], so its factors, steps and solutions differ
    /// from those at rounding level.
    TwoSided,
}

/// Solver settings, built from [`Options::default`] through the validating
/// `with_*` setters and read through the getters of the same names.
///
/// ```
/// use rodcore::newton::{Options, Strategy};
/// let options = Options::default()
///     .with_tolerance(1e-12)?
///     .with_max_iterations(40)
///     .with_strategy(Strategy::Direct);
/// assert_eq!(options.tolerance(), 1e-12);
/// assert!(Options::default().with_tolerance(-1.0).is_err());
/// # Ok::<(), rodcore::error::OptionsError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// Convergence: scaled residual (infinity norm) below this.
    pub(crate) tolerance: f64,
    /// Convergence of the points of the load path short of full load: the
    /// scaled residual below the larger of this and `tolerance`. Those points
    /// only carry the continuation (the next predictor, the signs of `det J`),
    /// and a path point held to a tolerance near the rounding floor (verify's
    /// 1e-13) can stall there and fail a solve that would have reached full
    /// load; the full-load point always meets `tolerance`.
    pub(crate) path_tolerance: f64,
    /// Newton iterations per load step.
    pub(crate) max_iterations: usize,
    /// Newton iterations of the first solve of a load path, at `lambda = 0`
    /// (at least `max_iterations`). A start strategy's shape (an arc or a
    /// Hermite curve between the end poses) is rarely an equilibrium of the
    /// unloaded rod: that solve is fully nonlinear, from far away, and its
    /// first steps are heavily damped (`docs/solver.md`, "The start solve").
    pub(crate) start_iterations: usize,
    pub(crate) strategy: Strategy,
    /// First load step, and the smallest one tried before giving up.
    pub(crate) initial_step: f64,
    pub(crate) min_step: f64,
    pub(crate) max_step: f64,
    /// A natural load step shorter than this switches to pseudo-arclength
    /// continuation (a fold of the load path).
    pub(crate) arclength_switch: f64,
    /// A natural step across which a critical point was seen (a sign change of
    /// `det J`, or of a pair of eigenvalues nearest zero) is retried shorter
    /// until it is no longer than this: a long step can jump over a critical
    /// point onto another branch. A crossing that persists on a step this short
    /// lies on the path, and is reported.
    pub(crate) crossing_step: f64,
    /// The factorisation of the Newton steps.
    pub(crate) linear: LinearChoice,
    /// How the block-banded LU eliminates (see [`Elimination`]).
    pub(crate) elimination: Elimination,
    /// Threads one solve may use (1 or 2; more count as 2): the two-sided
    /// elimination's halves run on two. The default is 1: a second thread
    /// pays only where it has a CPU of its own, and callers that already run
    /// solves in parallel (`spanrod sweep`) would oversubscribe.
    pub(crate) threads: usize,
    /// Which branch a bifurcation leads the path onto ([`Branch`]).
    pub(crate) branch: Branch,
    /// Whether the load path counts the answer's stability
    /// ([`Options::with_stability_tracking`]).
    pub(crate) stability_tracking: bool,
    /// Whether the load path's first step is the whole load
    /// ([`Options::with_direct_step`]).
    pub(crate) direct_step: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            tolerance: 1e-10,
            path_tolerance: 1e-8,
            max_iterations: 25,
            start_iterations: 100,
            strategy: Strategy::LoadPath,
            initial_step: 0.25,
            min_step: 1.0 / 4096.0,
            max_step: 0.5,
            arclength_switch: 1.0 / 64.0,
            crossing_step: 1.0 / 64.0,
            linear: LinearChoice::Auto,
            elimination: Elimination::Auto,
            threads: 1,
            branch: Branch::Stable,
            stability_tracking: true,
            direct_step: true,
        }
    }
}

/// `Err` unless `value` is finite and inside `(low, high]`.
fn in_range(
    field: &'static str,
    value: f64,
    low: f64,
    high: f64,
    rule: &'static str,
) -> Result<f64, OptionsError> {
    if value.is_finite() && value > low && value <= high {
        Ok(value)
    } else {
        Err(OptionsError { field, value, rule })
    }
}

fn count(field: &'static str, value: usize, rule: &'static str) -> Result<usize, OptionsError> {
    if value >= 1 {
        Ok(value)
    } else {
        Err(OptionsError {
            field,
            value: value as f64,
            rule,
        })
    }
}

impl Options {
    /// Which branch a bifurcation leads the path onto.
    pub fn branch(&self) -> Branch {
        self.branch
    }

    /// Sets [`Options::branch`].
    pub fn with_branch(mut self, branch: Branch) -> Self {
        self.branch = branch;
        self
    }

    /// Whether the load path counts the answer's stability (the default).
    pub fn stability_tracking(&self) -> bool {
        self.stability_tracking
    }

    /// Sets [`Options::stability_tracking`]. For benchmarks (`spanrod bench`
    /// times a solve with and without it): off, the path does none of the
    /// stability bookkeeping of `docs/solver.md` ("Critical points on the
    /// path", "Stability") — no comparison of the signs of `det J`, no
    /// look at the lateral sector, no refinement of crossings and no branch
    /// switch, no branch-jump test, no cap on steps onto a compressed
    /// state, no extra factorisation for the sign after the path's first
    /// step — and the answer's stability is then
    /// `Undetermined(NotTracked)` ("not tracked"), never `Stable`. The
    /// factorisation still yields the sign of `det J` (it is part of the
    /// elimination: a negation per row swap and per negative pivot), so
    /// `SolveReport::det_sign` is still set.
    pub fn with_stability_tracking(mut self, on: bool) -> Self {
        self.stability_tracking = on;
        self
    }

    /// Whether the load path's first step is the whole load (the default;
    /// `docs/solver.md`, "The direct step and the survey").
    pub fn direct_step(&self) -> bool {
        self.direct_step
    }

    /// Sets [`Options::direct_step`]. Off, the path starts with
    /// `initial_step` (what it did before the direct step), for tests of the
    /// path's own points and for comparison.
    pub fn with_direct_step(mut self, on: bool) -> Self {
        self.direct_step = on;
        self
    }

    /// Convergence at full load: the scaled residual (infinity norm,
    /// dimensionless) below this.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }

    /// Convergence of the load path's points short of full load (the larger
    /// of this and [`Options::tolerance`] applies).
    pub fn path_tolerance(&self) -> f64 {
        self.path_tolerance
    }

    /// Newton iterations per load step.
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }

    /// Newton iterations of the load path's first solve, at `lambda = 0`.
    pub fn start_iterations(&self) -> usize {
        self.start_iterations
    }

    /// How full load is reached.
    pub fn strategy(&self) -> Strategy {
        self.strategy
    }

    /// The first load step, the smallest and the largest.
    pub fn steps(&self) -> [f64; 3] {
        [self.initial_step, self.min_step, self.max_step]
    }

    /// The natural step below which pseudo-arclength continuation takes over.
    pub fn arclength_switch(&self) -> f64 {
        self.arclength_switch
    }

    /// The longest step across which a critical point is accepted as on the path.
    pub fn crossing_step(&self) -> f64 {
        self.crossing_step
    }

    /// The factorisation of the Newton steps.
    pub fn linear(&self) -> LinearChoice {
        self.linear
    }

    /// How the block-banded LU eliminates.
    pub fn elimination(&self) -> Elimination {
        self.elimination
    }

    /// Threads one solve may use (more than 2 count as 2).
    pub fn threads(&self) -> usize {
        self.threads
    }

    /// Sets [`Options::tolerance`]: finite, in `(0, 1e-2]`.
    pub fn with_tolerance(mut self, v: f64) -> Result<Self, OptionsError> {
        self.tolerance = in_range("tolerance", v, 0.0, 1e-2, "must be in (0, 1e-2]")?;
        Ok(self)
    }

    /// Sets [`Options::path_tolerance`]: finite, in `(0, 1e-2]`.
    pub fn with_path_tolerance(mut self, v: f64) -> Result<Self, OptionsError> {
        self.path_tolerance = in_range("path_tolerance", v, 0.0, 1e-2, "must be in (0, 1e-2]")?;
        Ok(self)
    }

    /// Sets [`Options::max_iterations`]; with 0 a load step only evaluates
    /// its start (converged or not, no Newton step is taken).
    pub fn with_max_iterations(mut self, n: usize) -> Self {
        self.max_iterations = n;
        self
    }

    /// Sets [`Options::start_iterations`] (the first solve takes at least
    /// [`Options::max_iterations`]).
    pub fn with_start_iterations(mut self, n: usize) -> Self {
        self.start_iterations = n;
        self
    }

    /// Sets [`Options::strategy`].
    pub fn with_strategy(mut self, strategy: Strategy) -> Self {
        self.strategy = strategy;
        self
    }

    /// Sets the first, smallest and largest load steps ([`Options::steps`]):
    /// `0 < min <= initial <= max <= 1`.
    pub fn with_steps(mut self, initial: f64, min: f64, max: f64) -> Result<Self, OptionsError> {
        let max = in_range("max_step", max, 0.0, 1.0, "must be in (0, 1]")?;
        let initial = in_range(
            "initial_step",
            initial,
            0.0,
            max,
            "must be in (0, max_step]",
        )?;
        let min = in_range(
            "min_step",
            min,
            0.0,
            initial,
            "must be in (0, initial_step]",
        )?;
        (self.initial_step, self.min_step, self.max_step) = (initial, min, max);
        Ok(self)
    }

    /// Sets [`Options::arclength_switch`]: finite, in `(0, 1]`.
    pub fn with_arclength_switch(mut self, v: f64) -> Result<Self, OptionsError> {
        self.arclength_switch = in_range("arclength_switch", v, 0.0, 1.0, "must be in (0, 1]")?;
        Ok(self)
    }

    /// Sets [`Options::crossing_step`]: finite, in `(0, 1]`.
    pub fn with_crossing_step(mut self, v: f64) -> Result<Self, OptionsError> {
        self.crossing_step = in_range("crossing_step", v, 0.0, 1.0, "must be in (0, 1]")?;
        Ok(self)
    }

    /// Sets [`Options::linear`].
    pub fn with_linear(mut self, linear: LinearChoice) -> Self {
        self.linear = linear;
        self
    }

    /// Sets [`Options::elimination`].
    pub fn with_elimination(mut self, elimination: Elimination) -> Self {
        self.elimination = elimination;
        self
    }

    /// Sets [`Options::threads`]: at least 1 (more than 2 count as 2).
    pub fn with_threads(mut self, threads: usize) -> Result<Self, OptionsError> {
        let threads = count("threads", threads, "must be at least 1")?;
        self.threads = threads;
        Ok(self)
    }
}
