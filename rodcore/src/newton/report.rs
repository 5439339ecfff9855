//! Termination as data: what the solver did, why it stopped, and the errors that
//! carry that record when it did not converge.

/// One Newton iteration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Iteration {
    /// Load factor of the continuation step this iteration belongs to.
    pub lambda: f64,
    /// Scaled residual (infinity norm) before the step.
    pub residual: f64,
    /// Scaled step (infinity norm) taken, and its line-search factor.
    pub step: f64,
    /// Line-search factor applied to the Newton step (1: the full step).
    pub damping: f64,
}

impl Iteration {
    /// The record of a point that met the tolerance: no step was taken from it.
    pub fn converged(lambda: f64, residual: f64) -> Self {
        Iteration {
            lambda,
            residual,
            step: 0.0,
            damping: 0.0,
        }
    }
}

/// What an observer of a solve sees after each Newton iteration
/// ([`crate::newton::Newton::observe`], [`crate::solution::solve_observed`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Progress {
    pub(crate) lambda: f64,
    pub(crate) iterations: usize,
    pub(crate) residual: f64,
}

impl Progress {
    /// Load fraction of the iteration just taken.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// Newton iterations so far, over every start tried.
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// Scaled residual (infinity norm) of the iteration's record.
    pub fn residual(&self) -> f64 {
        self.residual
    }
}

/// One start a solve tried ([`SolveReport::starts`]): its name, its outcome and
/// the work it cost.
#[derive(Clone, Debug, PartialEq)]
pub struct Attempt {
    pub(crate) start: String,
    pub(crate) error: Option<String>,
    pub(crate) iterations: usize,
    pub(crate) load_steps: usize,
    pub(crate) reached: f64,
}

impl Attempt {
    /// The start's name: a [`crate::start::StartKind::name`], prefixed by
    /// `midpoint ` for the load path of a Hermite model's predictor, or
    /// `correction` for its correction at full load.
    pub fn start(&self) -> &str {
        &self.start
    }

    /// `None` when it converged; otherwise its error on one line.
    pub fn error(&self) -> Option<&str> {
        self.error.as_deref()
    }

    /// Whether it converged (its state was the answer, or the predictor's
    /// path the correction started from).
    pub fn converged(&self) -> bool {
        self.error.is_none()
    }

    /// Newton iterations it took, all counted: with those of a second load
    /// path across crossings (`crossings_relaxed`) and of the free-mode check,
    /// which the successful start's `iterations` do not hold.
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// Converged load steps of its load path (the successful start's: the
    /// report's `path`).
    pub fn load_steps(&self) -> usize {
        self.load_steps
    }

    /// The largest load fraction it converged at (0 when none).
    pub fn reached(&self) -> f64 {
        self.reached
    }
}

/// A critical point crossed between two converged points of the path: a fold or
/// a bifurcation. What it means for the answer is [`SolveReport::stability`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SignChange {
    /// Load factor of the converged point before the crossing.
    pub from_lambda: f64,
    /// Load factor of the converged point after it.
    pub to_lambda: f64,
    /// How the crossing was seen.
    pub crossing: Crossing,
    /// What kind of critical point it is, from how the path passed it.
    pub kind: CriticalKind,
    /// Whether the bracket `[from_lambda, to_lambda]` was refined to
    /// [`LOCATE_TOLERANCE`] in load factor (natural steps, and sign changes of
    /// `det J` on arclength steps); `false`: the step that crossed it (a
    /// pair crossing on an arclength step, the step landing on full load,
    /// or a refinement whose corrector failed).
    pub located: bool,
}

/// The load path left the branch it followed at a located bifurcation and
/// took the one that bifurcates there ([`crate::newton::Branch::Stable`],
/// `docs/solver.md`, "Branch switching").
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BranchSwitch {
    /// The load factor of the critical point left (the located bracket's
    /// upper end).
    pub critical_lambda: f64,
    /// The load factor of the first point on the bifurcated branch.
    pub to_lambda: f64,
    /// The bifurcation's kind (never a fold).
    pub kind: CriticalKind,
    /// The change of the number of unstable directions from the followed
    /// branch past the critical point to the bifurcated one: minus the
    /// directions the bifurcation added when the bifurcated branch rises in
    /// load (supercritical: it takes the stability the followed branch lost),
    /// 0 when it falls (subcritical).
    pub change: i64,
    /// How many entries of [`SolveReport::sign_changes`] precede it.
    pub after: usize,
}

/// A crossing on a natural continuation step is bisected until its bracket is
/// this short in load factor.
pub const LOCATE_TOLERANCE: f64 = 1e-8;

/// The kind of a critical point crossed by the load path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CriticalKind {
    /// A limit point: the load factor turned back across it (arclength
    /// continuation). `maximum`: the load rose before and falls after it.
    Fold {
        /// The load factor was rising before the fold and falls after it.
        maximum: bool,
    },
    /// One real eigenvalue crossed zero while the load kept its direction.
    SimpleBifurcation,
    /// Two eigenvalues crossed zero together (the two bending modes of an
    /// isotropic section, `A = B`), the load keeping its direction.
    RepeatedEigenvalue,
}

impl CriticalKind {
    /// The change of the number of unstable directions across the point, as
    /// the count of `docs/solver.md` ("Stability") reads it: a simple
    /// bifurcation and a fold where the load rose before it add one, a
    /// repeated eigenvalue adds two, a fold where the load fell before it
    /// removes one. The direction is read from the kind, not measured: a
    /// bifurcation passed is taken to lose stability.
    pub fn change(self) -> i64 {
        match self {
            CriticalKind::Fold { maximum: true } | CriticalKind::SimpleBifurcation => 1,
            CriticalKind::Fold { maximum: false } => -1,
            CriticalKind::RepeatedEigenvalue => 2,
        }
    }

    /// Lower-case name used in the JSON (`fold`, `simple_bifurcation`,
    /// `repeated_eigenvalue`).
    pub fn name(self) -> &'static str {
        match self {
            CriticalKind::Fold { .. } => "fold",
            CriticalKind::SimpleBifurcation => "simple_bifurcation",
            CriticalKind::RepeatedEigenvalue => "repeated_eigenvalue",
        }
    }
}

/// The stability of the returned equilibrium, as the load path counts it
/// (`docs/solver.md`, "Stability").
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stability {
    /// No unstable direction: the count along the path from the unloaded
    /// start is zero.
    Stable,
    /// `directions` unstable directions (real eigenvalues of the reduced
    /// stiffness below zero, counted with multiplicity).
    Unstable {
        /// How many.
        directions: usize,
    },
    /// The count cannot vouch for the answer; the reason says why.
    Undetermined(Undetermined),
}

/// Why the stability of an answer is not known.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Undetermined {
    /// A load that is not conservative (follower end loads, Morison loads,
    /// moments of fixed axis, rotational springs on rotation-vector
    /// components): there is no energy whose minimum the count tells; the
    /// string names the load.
    NonConservative(&'static str),
    /// Solved by Newton at full load from a given state, without a load path.
    NoLoadPath,
    /// The load path began at a state the caller gave (or at the
    /// boundary-condition homotopy's cantilever), whose own stability is not
    /// known.
    StartNotUnloaded,
    /// The path that stops at critical points failed and the answer came
    /// from the path that steps across them (`crossings_relaxed`).
    CrossingsRelaxed,
    /// Between two neighbouring points of the load path whose signs were
    /// compared, the compression rose by this many half-waves of a straight
    /// column's buckling modes or more
    /// ([`SolveReport::half_wave_rise`]): two crossings or more may lie
    /// between them unseen.
    CrossingsUnresolved {
        /// The rise, rounded down.
        half_waves: usize,
    },
    /// A fold where the load fell before it would leave fewer than zero
    /// unstable directions: the count has lost track.
    Inconsistent,
    /// A warm start in a chain (a sweep) whose `det J` sign differs from the
    /// previous point's: an odd number of crossings lies between them.
    SignChangedInChain,
    /// A simple bifurcation seen on a branch switched onto at a repeated
    /// eigenvalue, where the neutral rotation of the buckled shape leaves
    /// the sign of `det J` to rounding: it may be that rounding.
    NeutralBranch,
    /// The solve ran without the stability bookkeeping
    /// ([`Options::with_stability_tracking`](super::Options::with_stability_tracking)
    /// off, for benchmarks): no crossing was looked for.
    NotTracked,
}

impl Stability {
    /// `"stable"`, `"unstable"` or `"undetermined"` (the JSON's `stability`).
    pub fn name(&self) -> &'static str {
        match self {
            Stability::Stable => "stable",
            Stability::Unstable { .. } => "unstable",
            Stability::Undetermined(_) => "undetermined",
        }
    }

    /// The number of unstable directions: 0 when stable, `None` when
    /// undetermined (the JSON's `unstable_directions`).
    pub fn unstable_directions(&self) -> Option<usize> {
        match self {
            Stability::Stable => Some(0),
            Stability::Unstable { directions } => Some(*directions),
            Stability::Undetermined(_) => None,
        }
    }

    /// From a count of unstable directions (negative: lost track).
    pub fn from_count(count: i64) -> Stability {
        match count {
            0 => Stability::Stable,
            c if c > 0 => Stability::Unstable {
                directions: c as usize,
            },
            _ => Stability::Undetermined(Undetermined::Inconsistent),
        }
    }
}

impl std::fmt::Display for Undetermined {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Undetermined::NonConservative(load) => write!(
                f,
                "{load} is not conservative: no energy argument holds, so the count of crossings does not tell stability"
            ),
            Undetermined::NoLoadPath => {
                write!(f, "solved at full load without a load path to count along")
            }
            Undetermined::StartNotUnloaded => write!(
                f,
                "the load path began at a state whose stability is not known (a given state, the boundary-condition homotopy, a start laid on a seabed, along a wellbore or hanging as a catenary)"
            ),
            Undetermined::CrossingsRelaxed => write!(
                f,
                "the load path stepped across critical points and may have changed branch"
            ),
            Undetermined::CrossingsUnresolved { half_waves } => write!(
                f,
                "between two points of the load path the compression rose by {half_waves} half-wave(s) of a straight column's buckling modes, so two critical points or more may lie between them unseen (a rod far more flexible than its loads; refine the path or check the stiffness's units)"
            ),
            Undetermined::Inconsistent => write!(
                f,
                "the count of crossings along the load path fell below zero"
            ),
            Undetermined::SignChangedInChain => write!(
                f,
                "the sign of det J changed since the chain's previous point"
            ),
            Undetermined::NotTracked => write!(
                f,
                "not tracked: the solve ran without the stability bookkeeping (a benchmark setting)"
            ),
            Undetermined::NeutralBranch => write!(
                f,
                "a simple bifurcation was seen on the buckled branch of a repeated eigenvalue, whose neutral rotation about the symmetry axis leaves the sign of det J to rounding there"
            ),
        }
    }
}

/// The test that saw a crossing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Crossing {
    /// The sign of `det J` (from the LU pivots) changed: an odd number of real
    /// eigenvalues crossed zero.
    Determinant,
    /// `det J` kept its sign but the determinant of its lateral sector at
    /// an axisymmetric state changed sign (`newton::sector`): a double
    /// crossing, as when the two bending modes of a straight rod whose
    /// sections have `A = B` buckle at the same load.
    PairedEigenvalues,
}

/// Why the solver stopped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    /// Scaled residual below tolerance at full load.
    Converged,
    /// Newton reached the iteration limit at the smallest load step.
    MaxIterations,
    /// The Jacobian was singular and no smaller load step helped.
    Singular,
    /// The line search could not reduce the residual.
    LineSearch,
    /// A NaN or infinity appeared in the residual.
    NonFinite,
    /// The continuation path returned below zero load.
    TurnedBack,
    /// The continuation reached its step limit before full load.
    StepLimit,
}

/// The record of one solve.
#[derive(Clone, Debug, PartialEq)]
pub struct SolveReport {
    /// Every Newton iteration, in order, over all load steps.
    pub iterations: Vec<Iteration>,
    /// Converged load factors along the path, in order.
    pub path: Vec<f64>,
    /// Continuation steps rejected and retried shorter (Newton failed, or a
    /// critical point lay inside a step longer than `Options::crossing_step`).
    pub rejected_steps: usize,
    /// Steps rejected because a critical point lay inside them
    /// (`Options::crossing_step`).
    pub crossing_rejections: usize,
    /// Natural steps rejected because the state turned back against the
    /// path's direction (`docs/solver.md`, "Critical points on the path"):
    /// a step that left its branch without a crossing. Counted in
    /// `rejected_steps` too.
    pub jump_rejections: usize,
    /// Steps rejected because their survey could not rule out a critical
    /// point inside them (`docs/solver.md`, "The load path": the direct
    /// step, and steps longer than the spacing of the cap onto a compressed
    /// state). Counted in `rejected_steps` too.
    pub survey_rejections: usize,
    /// The load path that shortens steps across critical points failed, and
    /// this solve is the second attempt, which steps across them: the
    /// equilibrium may lie on another branch than the one a slowly loaded rod
    /// follows. The crossings are in `sign_changes`.
    pub crossings_relaxed: bool,
    /// The largest rise of the half-waves a straight column's buckling modes
    /// fit in the compression (`newton::continuation::half_waves`) between
    /// two neighbouring points of the load path whose signs of `det J` were
    /// compared; from [`HALF_WAVE_RESOLUTION`](super::HALF_WAVE_RESOLUTION)
    /// on, two crossings or more may lie between them unseen and the count
    /// cannot vouch for the answer ([`Undetermined::CrossingsUnresolved`]).
    pub half_wave_rise: f64,
    /// Continuation steps attempted (natural and arclength).
    pub continuation_steps: usize,
    /// Load factor at which the path switched to pseudo-arclength, if it did.
    pub arclength_from: Option<f64>,
    /// Number of numerical LU factorisations of the Jacobian.
    pub factorizations: usize,
    /// Critical points the load path crossed (each confirmed: a pair
    /// crossing that refinement does not confirm is counted in
    /// `unconfirmed_crossings` instead).
    pub sign_changes: Vec<SignChange>,
    /// Bifurcated branches the path switched onto, in order
    /// ([`crate::newton::Branch::Stable`]).
    pub branch_switches: Vec<BranchSwitch>,
    /// Switches onto a bifurcated branch that did not lead to full load: the
    /// path went back to the critical point and on along the branch it had
    /// followed (`docs/solver.md`, "Branch switching").
    pub abandoned_switches: usize,
    /// Pair crossings (`Crossing::PairedEigenvalues`: the lateral sector's
    /// determinant changed sign) that refinement of the step did not
    /// confirm: the final bracket's ends no longer showed the change (a
    /// midpoint's solve failed, or left the axisymmetric branch). Not
    /// crossings; not counted.
    pub unconfirmed_crossings: usize,
    /// The stability of the returned equilibrium (`docs/solver.md`,
    /// "Stability"); `Undetermined(NoLoadPath)` until a solve sets it.
    pub stability: Stability,
    /// The sign of `det J` at the returned point (from its factorisation's
    /// pivots), 0 when not known.
    pub det_sign: f64,
    /// Why the solver stopped.
    pub stop: StopReason,
    /// Final scaled residual.
    pub residual: f64,
    /// Wall time of the solve (s).
    pub seconds: f64,
    /// The block-banded LU eliminated from both ends at once, on this many
    /// threads (`Options::threads`, from `TWO_SIDED_MIN_ELEMENTS` elements);
    /// `None`: top-down, or faer's LU.
    pub elimination_threads: Option<usize>,
    /// Every start tried, in order, the successful one last
    /// ([`SolveReport::starts`]); empty from [`crate::newton::Newton::solve`]
    /// alone.
    pub(crate) starts: Vec<Attempt>,
}

impl SolveReport {
    /// An empty report: no iterations, residual infinite, stop reason `MaxIterations`
    /// until the solve sets it.
    pub fn new() -> SolveReport {
        SolveReport {
            iterations: Vec::new(),
            path: Vec::new(),
            rejected_steps: 0,
            crossing_rejections: 0,
            jump_rejections: 0,
            survey_rejections: 0,
            crossings_relaxed: false,
            half_wave_rise: 0.0,
            continuation_steps: 0,
            arclength_from: None,
            factorizations: 0,
            sign_changes: Vec::new(),
            branch_switches: Vec::new(),
            abandoned_switches: 0,
            unconfirmed_crossings: 0,
            stability: Stability::Undetermined(Undetermined::NoLoadPath),
            det_sign: 0.0,
            stop: StopReason::MaxIterations,
            residual: f64::INFINITY,
            seconds: 0.0,
            elimination_threads: None,
            starts: Vec::new(),
        }
    }

    /// Every start [`crate::solution::solve`] tried, in order (the strategy's
    /// first choice, its fallbacks, the boundary-condition homotopy), each
    /// with its outcome and work; when the solve succeeded, the last one is
    /// the start whose answer this report records.
    pub fn starts(&self) -> &[Attempt] {
        &self.starts
    }

    /// Newton iterations over every start tried ([`Attempt::iterations`]);
    /// `iterations.len()` when no start list was kept.
    pub fn iterations_all_starts(&self) -> usize {
        if self.starts.is_empty() {
            self.iterations.len()
        } else {
            self.starts.iter().map(|a| a.iterations).sum()
        }
    }

    /// Converged load steps over every start tried; `path.len()` when no
    /// start list was kept.
    pub fn load_steps_all_starts(&self) -> usize {
        if self.starts.is_empty() {
            self.path.len()
        } else {
            self.starts.iter().map(|a| a.load_steps).sum()
        }
    }

    /// The residual history as text, one iteration a line.
    pub fn history(&self) -> String {
        self.iterations
            .iter()
            .map(|it| {
                format!(
                    "lambda {:.4}  residual {:.3e}  step {:.3e}  damping {:.3}",
                    it.lambda, it.residual, it.step, it.damping
                )
            })
            .collect::<Vec<_>>()
            .join("\n")
    }
}

impl Default for SolveReport {
    fn default() -> Self {
        Self::new()
    }
}

/// A solve that did not produce an equilibrium. Each variant carries the report.
#[derive(Clone, Debug, PartialEq)]
pub enum SolveError {
    /// Newton did not converge even at the smallest load step.
    NotConverged {
        /// Load factor at which Newton failed.
        lambda: f64,
        /// The record of the solve.
        report: Box<SolveReport>,
    },
    /// The Jacobian is singular (a limit point or a free mode) at load factor `lambda`.
    Singular {
        /// Load factor at which the Jacobian was singular.
        lambda: f64,
        /// The record of the solve.
        report: Box<SolveReport>,
    },
    /// A non-finite value appeared at load factor `lambda`.
    NonFinite {
        /// Load factor at which it appeared.
        lambda: f64,
        /// The record of the solve.
        report: Box<SolveReport>,
    },
    /// Both ends pinned and the gauge torque does not vanish: the prescribed end
    /// moments about the tangent are inconsistent (the coordination criterion).
    Coordination {
        /// The gauge torque `tau` at the converged point (N m), about `d3(0)`, added to
        /// the P0 end moment.
        torque: f64,
        /// Set to the model's Hermite scheme when no end moment is prescribed
        /// (every end moment load is zero): the end moments are then
        /// consistent, and the torque is the Hermite element's truncation
        /// error in the twist moment `m · d3`, which it keeps only to its
        /// order (the mesh is too coarse for the scheme).
        coarse_mesh: Option<crate::scheme::Scheme>,
        /// The record of the solve.
        report: Box<SolveReport>,
    },
    /// The Jacobian is singular because a rigid motion is not restrained: the
    /// error names the free mode.
    FreeMode {
        /// The rigid motion left free, in words.
        mode: &'static str,
        /// Load factor at which the Jacobian was singular.
        lambda: f64,
        /// The record of the solve.
        report: Box<SolveReport>,
    },
    /// Pseudo-arclength continuation followed the path around a fold and back
    /// below zero load: from this start the path does not reach full load.
    PathTurnedBack {
        /// Load factor of the converged point below zero load (negative).
        lambda: f64,
        /// The record of the solve.
        report: Box<SolveReport>,
    },
    /// The load path took `steps` continuation steps, each converged, and
    /// reached only load fraction `lambda`: it creeps (an internal force or
    /// curvature growing without bound as the load approaches a limit, or a
    /// path wandering between folds; `docs/solver.md`).
    StepLimit {
        /// Load factor reached.
        lambda: f64,
        /// Continuation steps taken.
        steps: usize,
        /// The record of the solve.
        report: Box<SolveReport>,
    },
    /// The solve converged to a state that does not balance its loads
    /// ([`crate::equilibrium::check`]): a prescribed end load the support does
    /// not apply, or forces or moments that do not sum to zero. The state is
    /// not returned.
    Unbalanced {
        /// The balance that failed, how far it is off and the size of the loads.
        imbalance: crate::equilibrium::Imbalance,
        /// The record of the solve.
        report: Box<SolveReport>,
    },
    /// Newton did not converge at load factor `lambda` on a model with
    /// contact rows, and the rows' active set had not settled: `nodes` are
    /// the contact nodes whose row switched branch (held on the surface, or
    /// free) in the run's last `window` iterations
    /// ([`crate::newton::ACTIVE_SET_WINDOW`], `docs/contact.md`, "An active
    /// set that does not settle"). Where no row switched there, the failure
    /// is [`SolveError::NotConverged`].
    ContactUnsettled {
        /// Load factor at which Newton failed (as
        /// [`SolveError::NotConverged`]'s: on a load path the last it
        /// converged at).
        lambda: f64,
        /// The load factor of the Newton run whose rows kept switching.
        at: f64,
        /// The nodes that switched, in node order.
        nodes: Vec<Switching>,
        /// The iterations the switches were counted over.
        window: usize,
        /// The record of the solve.
        report: Box<SolveReport>,
    },
    /// The pattern could not be analysed.
    Analysis,
    /// A start state of the wrong length was given.
    StartLength {
        /// The model's number of unknowns.
        expected: usize,
        /// Length of the start state given.
        got: usize,
    },
}

/// A contact node whose row switched branch (held on the surface, or free)
/// in the last iterations of a Newton run that did not converge
/// ([`SolveError::ContactUnsettled`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Switching {
    /// The node (0 at P0).
    pub node: usize,
    /// Its arc length (m).
    pub s: f64,
    /// How many times its row switched in the window.
    pub switches: usize,
}

impl SolveError {
    /// The solve's record, for the variants that carry one.
    pub fn report(&self) -> Option<&SolveReport> {
        match self {
            SolveError::NotConverged { report, .. }
            | SolveError::ContactUnsettled { report, .. }
            | SolveError::Singular { report, .. }
            | SolveError::NonFinite { report, .. }
            | SolveError::Coordination { report, .. }
            | SolveError::FreeMode { report, .. }
            | SolveError::PathTurnedBack { report, .. }
            | SolveError::StepLimit { report, .. }
            | SolveError::Unbalanced { report, .. } => Some(report),
            SolveError::Analysis | SolveError::StartLength { .. } => None,
        }
    }

    /// The solve's record, mutable.
    pub(crate) fn report_mut(&mut self) -> Option<&mut SolveReport> {
        match self {
            SolveError::NotConverged { report, .. }
            | SolveError::ContactUnsettled { report, .. }
            | SolveError::Singular { report, .. }
            | SolveError::NonFinite { report, .. }
            | SolveError::Coordination { report, .. }
            | SolveError::FreeMode { report, .. }
            | SolveError::PathTurnedBack { report, .. }
            | SolveError::StepLimit { report, .. }
            | SolveError::Unbalanced { report, .. } => Some(report),
            SolveError::Analysis | SolveError::StartLength { .. } => None,
        }
    }
}

impl std::fmt::Display for SolveError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolveError::NotConverged { lambda, report } => write!(
                f,
                "Newton did not converge at load fraction {lambda:.4} (scaled residual {:.3e} after {} iterations)",
                report.residual,
                report.iterations.len()
            ),
            SolveError::ContactUnsettled {
                lambda,
                at,
                nodes,
                window,
                report,
            } => {
                write!(
                    f,
                    "Newton did not converge at load fraction {lambda:.4} (scaled residual {:.3e} after {} iterations): the contact's active set did not settle; in the last {window} iterations of the run at load fraction {at:.4}, {} node(s) switched between resting on the surface and leaving it:",
                    report.residual,
                    report.iterations.len(),
                    nodes.len()
                )?;
                for w in nodes.iter().take(SWITCHING_LISTED) {
                    write!(
                        f,
                        " node {} (s = {:.6} m) {} time(s);",
                        w.node, w.s, w.switches
                    )?;
                }
                if nodes.len() > SWITCHING_LISTED {
                    write!(f, " and {} more;", nodes.len() - SWITCHING_LISTED)?;
                }
                write!(
                    f,
                    " more iterations ([solver] max_iterations) may let it settle"
                )
            }
            SolveError::Singular { lambda, .. } => write!(
                f,
                "singular Jacobian at load fraction {lambda:.4}: a limit point of the load path or a free mode"
            ),
            SolveError::NonFinite { lambda, .. } => {
                write!(f, "non-finite residual at load fraction {lambda:.4}")
            }
            SolveError::Coordination {
                torque,
                coarse_mesh: Some(scheme),
                ..
            } => write!(
                f,
                "the mesh is too coarse for scheme \"{scheme}\": both ends pinned, the gauge torque {torque:.3e} N m does not vanish; a {scheme} element keeps the twist moment m . d3 (which the gauge needs constant) only to its order, so refine the mesh (more elements) or use scheme \"midpoint\""
            ),
            SolveError::Coordination { torque, .. } => write!(
                f,
                "coordination: both ends pinned, the end moments about the tangent are inconsistent (gauge torque {torque:.3e} N m does not vanish)"
            ),
            SolveError::FreeMode { mode, lambda, .. } => write!(
                f,
                "singular Jacobian at load fraction {lambda:.4}: free mode, {mode}; restrain it (a displacement in that direction) or load it"
            ),
            SolveError::PathTurnedBack { lambda, .. } => write!(
                f,
                "the load path turned back below zero load (load fraction {lambda:.4}) after a fold: from this start it does not reach full load"
            ),
            SolveError::StepLimit {
                lambda,
                steps,
                report,
            } => write!(
                f,
                "the load path did not reach full load within {steps} continuation steps: it reached load fraction {lambda:.4}, every point converged (scaled residual {:.3e}); the path creeps toward a limit or wanders between folds",
                report.residual
            ),
            SolveError::Unbalanced { imbalance, .. } => write!(
                f,
                "the converged state does not balance its loads: {imbalance}; check that stiffnesses and loads are in SI units (N m², N, m: a diameter in mm makes EI 1e12 times too large) and that the loads are not vanishingly small against the stiffness"
            ),
            SolveError::Analysis => write!(f, "the Jacobian pattern could not be analysed"),
            SolveError::StartLength { expected, got } => write!(
                f,
                "start state has {got} unknowns, the model has {expected}"
            ),
        }
    }
}

impl std::error::Error for SolveError {}

/// The switching nodes [`SolveError::ContactUnsettled`]'s message lists
/// (the error holds them all).
pub const SWITCHING_LISTED: usize = 30;
