//! The load path: natural continuation in the load factor with adaptive
//! steps, pseudo-arclength continuation around folds, and the crossings of
//! critical points seen on the way.

use super::*;

impl Newton<'_, '_> {
    /// Weighted inner product of two scaled path vectors `(z, lambda)`: the
    /// unknowns by their mean square, so that the load factor counts as much as
    /// the whole shape whatever the mesh.
    pub(super) fn path_dot(&self, za: &[f64], la: f64, zb: &[f64], lb: f64) -> f64 {
        let m = za.len() as f64;
        za.iter().zip(zb).map(|(a, b)| a * b).sum::<f64>() / m + la * lb
    }

    /// Newton on the residual bordered by the pseudo-arclength condition
    /// `<t, y - y_pred> = 0`, `y = (x / col_scale, lambda)`. The bordered system
    /// is solved by block elimination with the factors of `J`, which stays
    /// regular near (not at) a fold; the bordered matrix stays regular through it.
    pub(super) fn arclength_newton(
        &mut self,
        lambda: &mut f64,
        pred_lambda: f64,
        tangent_lambda: f64,
        report: &mut SolveReport,
    ) -> Result<f64, Fail> {
        // A point short of full load (one that crosses it is followed by a
        // natural solve at full load, to `tolerance`).
        let tol = self.path_tolerance();
        let n = self.guess.len();
        let mut previous = f64::INFINITY;
        // A corrector that does not contract is rejected at once: a shorter
        // arclength step is cheaper than a long wander off the path.
        for k in 0..=self.options.max_iterations.min(STEP_ITERATIONS) {
            // Residual and Jacobian factored in one pass, as a natural
            // step's Newton does: the banded elimination takes each element's
            // rows as they are assembled and reduces `-res` on the way, so
            // the step below is a back substitution.
            let factored = self.linear.evaluate_factor(
                self.system,
                &self.guess,
                *lambda,
                &mut self.res,
                &mut self.vals,
                &mut self.halves,
            );
            let norm = inf_norm(&self.res);
            report.residual = norm;
            if !norm.is_finite() {
                return Err(Fail::NonFinite);
            }
            if k >= 2 && norm > previous {
                return Err(Fail::NotConverged);
            }
            previous = norm;
            let sign = match factored {
                Ok(s) => s,
                Err(_) => return Err(Fail::Singular),
            };
            // The constraint in scaled unknowns, relative to the predictor x_try.
            let mut constraint = tangent_lambda * (*lambda - pred_lambda);
            for i in 0..n {
                constraint += self.tangent[i] * (self.guess[i] - self.x_try[i])
                    / self.system.col_scale[i]
                    / n as f64;
            }
            if self.meets(&self.guess, &self.res, norm, tol) && constraint.abs() <= tol {
                self.record(report, Iteration::converged(*lambda, norm));
                return Ok(self.without_neutral(sign));
            }
            // dR/dlambda: the parameters are affine in lambda, so a difference is exact
            // up to rounding.
            // The step first: the back substitution of the `-res` the
            // elimination reduced (a full solve where it did not).
            self.linear.step(&self.res, &mut self.dx, &self.halves);
            let delta = 1e-6;
            self.system
                .evaluate(&self.guess, *lambda + delta, &mut self.trial, None);
            for i in 0..n {
                self.d_lambda[i] = (self.trial[i] - self.res[i]) / delta;
            }
            self.linear.solve(&mut self.d_lambda);
            let ta = self.path_dot(&self.tangent, 0.0, &self.d_lambda, 0.0);
            let tb = self.path_dot(&self.tangent, 0.0, &self.dx, 0.0);
            let denom = tangent_lambda - ta;
            let dl = -(constraint + tb) / denom;
            if !dl.is_finite() {
                return Err(Fail::Singular);
            }
            for i in 0..n {
                self.dx[i] -= self.d_lambda[i] * dl;
            }
            let step = inf_norm(&self.dx).max(dl.abs());
            if !step.is_finite() {
                return Err(Fail::Singular);
            }
            self.record(
                report,
                Iteration {
                    lambda: *lambda,
                    residual: norm,
                    step,
                    damping: 1.0,
                },
            );
            for i in 0..n {
                self.guess[i] += self.dx[i] * self.system.col_scale[i];
            }
            *lambda += dl;
        }
        Err(Fail::NotConverged)
    }

    /// Follows the load path from `x` (the start state) to `lambda = 1`: natural
    /// continuation in `lambda` with a secant predictor and adaptive steps, and,
    /// when the steps collapse (a fold of the load path), pseudo-arclength
    /// continuation from the last two converged points until the path crosses
    /// `lambda = 1`, where the last step lands by a natural Newton solve.
    pub(super) fn load_path(
        &mut self,
        x: &mut [f64],
        report: &mut SolveReport,
    ) -> Result<f64, (Fail, f64)> {
        let n = x.len();
        self.forget_neutral();
        self.system.anchor_start(x);
        let per_step = self.options.max_iterations;
        self.options.max_iterations = self.options.start_iterations.max(per_step);
        let first = self.newton(x, 0.0, report);
        self.options.max_iterations = per_step;
        let tracking = self.tracking();
        // The path's first step is the whole load (`Newton::direct_attempt`,
        // `Newton::survey`): plain Newton at full load from the unloaded
        // equilibrium, kept only where nothing on the way could hide a
        // critical point; otherwise the path starts again with
        // `initial_step`. Not on a seabed: there the path is what changes
        // the active set node by node (`docs/contact.md`, "Load path").
        let mut direct = self.options.direct_step && self.system.model.seabed.is_none();
        // Whether the next natural step (the first after a failed direct
        // attempt) is predicted along the tangent at the unloaded state,
        // which `tangent_before` left in `x_prev`.
        let mut tangent_start = false;
        // The direct step's tangent test needs `J` factored at the unloaded
        // equilibrium: where the unloaded solve converged at a factored
        // iterate (a start that already solves it, the stress-free rod), its
        // factors and residual are those, and the tangent is taken from them
        // now, before the direct attempt factors elsewhere, instead of
        // factoring the same matrix again after it (`Newton::left_tangent`).
        let tangent_ready = first.is_ok()
            && direct
            && tracking
            && self.factors_at_solution
            && self.system.model.contact_smoothing() <= 0.0;
        if tangent_ready {
            self.tangent_before(x);
        }
        let mut sign = first.map_err(|f| (f, 0.0))?;
        // The half-waves at the last point whose sign is compared, and the
        // largest rise between two such points (`half_waves`).
        let mut waves = half_waves(&self.system.model, x);
        self.eigen_crossed(At::State(x), 0.0);
        self.commit_sector();
        report.path.push(0.0);
        let (mut lambda, mut lambda_prev, mut have_prev) = (0.0f64, 0.0f64, false);
        // Where the answer's stability can be told, natural steps onto a
        // compressed state, from the first such state on, are surveyed at
        // `FOLLOWED_MAX_STEP` when longer (`Newton::survey`): fine enough
        // for two crossings of `det J` (or two pair crossings of the
        // sector) not to fall between two of its points, where the sign
        // would not change (a column with B = 2 A at 4 P_cr passes both
        // planes' critical loads, at load fractions 1/4 and 1/2); a step
        // whose survey fails is retried that long.
        let follow = tracking && self.system.model.non_conservative().is_none();
        let cap = self.options.max_step.min(FOLLOWED_MAX_STEP);
        let mut capped = false;
        let mut dl = self.options.initial_step;
        // Arclength step (in the weighted path norm), once switched.
        let mut ds: Option<f64> = None;
        let mut steps = 0;
        // Where the path switched onto a bifurcated branch: the critical
        // state on the followed one (`Newton::switch_branch`).
        let mut fallback: Option<Fallback> = None;
        let mut switching = self.options.branch == Branch::Stable;
        // A failure on a bifurcated branch returns to the followed branch
        // at the critical point and carries on along it (the switch is
        // dropped from the record and counted in `abandoned_switches`); a
        // failure anywhere else ends the path.
        macro_rules! fail {
            ($f:expr, $at:expr) => {{
                let f = $f;
                let at = $at;
                match fallback.take() {
                    Some(back) => {
                        x.copy_from_slice(&back.x);
                        lambda = back.lambda;
                        sign = back.sign;
                        dl = back.dl;
                        steps = back.steps;
                        report.sign_changes.truncate(back.changes);
                        ds = None;
                        have_prev = false;
                        report.branch_switches.pop();
                        report.abandoned_switches += 1;
                        self.forget_neutral();
                        switching = false;
                        // The sector's last point belongs to the branch left.
                        let mut again = x.to_vec();
                        if self.newton(&mut again, lambda, report).is_err() {
                            return Err((f, at));
                        }
                        x.copy_from_slice(&again);
                        self.eigen_crossed(At::State(x), lambda);
                        self.commit_sector();
                        continue;
                    }
                    None => return Err((f, at)),
                }
            }};
        }
        while lambda < 1.0 {
            // Points accepted by other means than a natural step (located
            // crossings, arclength steps, branch switches): one interval
            // from the last.
            let now = half_waves(&self.system.model, x);
            report.half_wave_rise = report.half_wave_rise.max((now - waves).abs());
            waves = now;
            steps += 1;
            let budget = match &fallback {
                // A bifurcated branch gets half of what is left: one that
                // wanders (a loop between two folds) leaves the rest to the
                // followed branch.
                Some(back) => back.steps + (MAX_CONTINUATION_STEPS - back.steps) / 2,
                None => MAX_CONTINUATION_STEPS,
            };
            if steps > budget {
                fail!(Fail::StepLimit, lambda);
            }
            report.continuation_steps += 1;
            let before = report.iterations.len();
            match ds {
                None => {
                    let first = std::mem::replace(&mut direct, false);
                    let target = if first { 1.0 } else { (lambda + dl).min(1.0) };
                    self.guess.copy_from_slice(x);
                    // The secant through the last two points, or the path's
                    // tangent at the unloaded state (`x_prev = x -
                    // dx/dlambda`, `Newton::tangent_before`): either way a
                    // step from `x_prev` to `x` per this much load.
                    let per_load = if have_prev {
                        Some(lambda - lambda_prev)
                    } else {
                        tangent_start.then_some(1.0)
                    };
                    if let Some(per_load) = per_load {
                        let t = (target - lambda) / per_load;
                        for i in 0..n {
                            self.guess[i] += t * (x[i] - self.x_prev[i]);
                        }
                    }
                    let mut guess = std::mem::take(&mut self.guess);
                    let factored = self.linear.factorizations();
                    // A natural step from a secant's prediction gets at
                    // most `STEP_ITERATIONS` (but for contact rows, whose
                    // smoothing levels each take a Newton solve): from
                    // there it converges in a few, and one that has not by
                    // then is cheaper halved. A step without a secant
                    // starts from the last point's state, at the last load.
                    self.options.max_iterations =
                        if !have_prev || self.system.model.contact_smoothing() > 0.0 {
                            per_step
                        } else {
                            per_step.min(STEP_ITERATIONS)
                        };
                    let mut result = if first {
                        self.direct_attempt(&mut guess, report)
                    } else {
                        // Without contact smoothing, whose levels each
                        // take a run: from a predictor the corrector gives
                        // up when damped, from the last point when its
                        // residual runs away.
                        self.give_up =
                            match (self.system.model.contact_smoothing() <= 0.0, have_prev) {
                                (false, _) => GiveUp::Never,
                                (true, true) => GiveUp::Damped,
                                (true, false) => GiveUp::Diverged,
                            };
                        let r = self.newton(&mut guess, target, report);
                        self.give_up = GiveUp::Never;
                        r
                    };
                    self.options.max_iterations = per_step;
                    // With two or more factorisations the last was at an
                    // iterate past the first correction, whose internal
                    // forces are this load's: its sign is the converged
                    // state's but for a crossing within the last correction.
                    let at_start = self.linear.factorizations() < factored + 2;
                    if !have_prev && tracking && at_start && result.is_ok() {
                        // Without a secant the start of the step is the last
                        // point, whose internal forces are those of the last
                        // load: Newton can converge in one step from it, and
                        // the sign it returns is then the last point's own
                        // (a column loaded past its critical load within the
                        // path's first step kept the unloaded sign). The
                        // sign is then taken at the converged state.
                        result = self.sign_at(&guess, target);
                    }
                    self.guess = guess;
                    let result = match result {
                        Ok(_)
                            if have_prev
                                && tracking
                                && (self.turned_in_state(x, 0.0)
                                    || (report.iterations.len() - before
                                        > QUICK_STEP_ITERATIONS
                                        && self.turned_in_state(x, NATURAL_TURN_COS))) =>
                        {
                            // Rejected as a failed step: shorter, or into
                            // arclength continuation, which follows a knee
                            // that natural steps cut across.
                            report.jump_rejections += 1;
                            Err(Fail::NotConverged)
                        }
                        r => r,
                    };
                    // The spacing at which a step is surveyed: `cap` onto
                    // (or along) a compressed state, else `max_step`, the
                    // longest step the path takes otherwise.
                    let squeezed = follow
                        && result.is_ok()
                        && (capped || compressed(self.system.model.layout, &self.guess));
                    let spacing = if squeezed { cap } else { self.options.max_step };
                    if result.is_ok()
                        && tracking
                        && target - lambda > spacing
                        && ((first && self.left_tangent(x, tangent_ready))
                            || !self.survey(x, lambda, target, sign, spacing))
                    {
                        // A step longer than `spacing` whose survey cannot
                        // rule out a critical point inside it: again, at
                        // most `spacing` (the direct step starts the path).
                        report.rejected_steps += 1;
                        report.survey_rejections += 1;
                        capped = capped || squeezed;
                        dl = if first {
                            self.options.initial_step
                        } else {
                            spacing
                        };
                        continue;
                    }
                    if first && result.is_err() {
                        // Plain Newton at full load did not converge: the
                        // path from its first step.
                        report.rejected_steps += 1;
                        tangent_start = tangent_ready;
                        continue;
                    }
                    if std::mem::replace(&mut tangent_start, false) && result.is_err() {
                        // The tangent's prediction did not converge: the
                        // same step again from the unloaded state.
                        report.rejected_steps += 1;
                        continue;
                    }
                    match result {
                        Ok(s) => {
                            let crossed = self.eigen_crossed(At::Guess, target);
                            let crossing = self.crossing_seen(sign, s, crossed);
                            if crossing.is_some() && target - lambda > self.options.crossing_step {
                                // Retry shorter: see `Options::crossing_step`.
                                report.rejected_steps += 1;
                                report.crossing_rejections += 1;
                                dl = if first {
                                    self.options.initial_step
                                } else {
                                    0.5 * (target - lambda)
                                };
                                continue;
                            }
                            if let Some(seen) = crossing {
                                // The secant predictor after the crossing spans
                                // the bracket's upper end and the point before
                                // the step, not the short bracket.
                                if !have_prev {
                                    self.x_prev.copy_from_slice(x);
                                    lambda_prev = lambda;
                                }
                                let (change, s_b, b) =
                                    self.locate(x, lambda, target, sign, s, seen, report);
                                match change {
                                    Some(c) => report.sign_changes.push(c),
                                    None => report.unconfirmed_crossings += 1,
                                }
                                let sign_before = sign;
                                sign = s_b;
                                lambda = b;
                                let bifurcation = change.filter(|c| {
                                    c.located
                                        && switching
                                        && !matches!(c.kind, CriticalKind::Fold { .. })
                                });
                                if let Some(c) = bifurcation
                                    && fallback.is_none()
                                    && let Some(to) = self.switch_branch(x, b, report)
                                {
                                    // The critical state, to come back to if
                                    // the bifurcated branch does not lead to
                                    // full load.
                                    fallback = Some(Fallback {
                                        x: self.x_prev.clone(),
                                        lambda: b,
                                        sign,
                                        dl,
                                        steps,
                                        changes: report.sign_changes.len(),
                                    });
                                    // The change of the count from the
                                    // followed branch past the point: measured
                                    // by det J for a simple bifurcation; for a
                                    // pair, from the load along the branch
                                    // (rising: both directions restabilise,
                                    // the mode and its rotation about the
                                    // symmetry axis, which is neutral;
                                    // falling: the mode is unstable, its
                                    // rotation neutral).
                                    let change = match c.crossing {
                                        Crossing::Determinant if to.sign != sign_before => 0,
                                        Crossing::Determinant => -1,
                                        Crossing::PairedEigenvalues if to.lambda >= b => -2,
                                        Crossing::PairedEigenvalues => -1,
                                    };
                                    report.branch_switches.push(BranchSwitch {
                                        critical_lambda: b,
                                        to_lambda: to.lambda,
                                        kind: c.kind,
                                        change,
                                        after: report.sign_changes.len(),
                                    });
                                    self.eigen_crossed(At::State(x), to.lambda);
                                    self.commit_sector();
                                    sign = to.sign;
                                    if c.crossing == Crossing::PairedEigenvalues {
                                        self.follow_neutral();
                                        sign = self.without_neutral(sign);
                                    }
                                    lambda_prev = b;
                                    lambda = to.lambda;
                                    have_prev = true;
                                    report.path.push(lambda);
                                    report.arclength_from.get_or_insert(b);
                                    ds = Some(to.step);
                                    continue;
                                }
                                // A secant over a bracket far shorter than the
                                // next step would amplify the points' own
                                // convergence error: start from the point.
                                have_prev = b - lambda_prev >= 0.5 * dl;
                                continue;
                            }
                            sign = s;
                            self.commit_sector();
                            // A surveyed step's signs were compared at each
                            // point of its division (`Newton::survey`).
                            let parts = if tracking && target - lambda > spacing {
                                ((target - lambda) / spacing).ceil().max(1.0) as usize
                            } else {
                                1
                            };
                            let (rise, at_end) =
                                half_wave_rise(&self.system.model, x, &self.guess, parts);
                            report.half_wave_rise = report.half_wave_rise.max(rise);
                            waves = at_end;
                            self.x_prev.copy_from_slice(x);
                            x.copy_from_slice(&self.guess);
                            lambda_prev = lambda;
                            lambda = target;
                            have_prev = true;
                            report.path.push(lambda);
                            capped = capped || (follow && compressed(self.system.model.layout, x));
                            if report.iterations.len() - before <= QUICK_STEP_ITERATIONS {
                                dl = (dl * 2.0).min(self.options.max_step);
                            }
                        }
                        Err(f) => {
                            report.rejected_steps += 1;
                            dl *= if matches!(f, Fail::Diverged) {
                                DIVERGED_STEP_CUT
                            } else {
                                0.5
                            };
                            if have_prev && dl < self.options.arclength_switch {
                                // Switch to arclength, starting with the last
                                // accepted step's length.
                                let mut d2 = (lambda - lambda_prev).powi(2);
                                for i in 0..n {
                                    let dz = (x[i] - self.x_prev[i]) / self.system.col_scale[i];
                                    d2 += dz * dz / n as f64;
                                }
                                ds = Some(d2.sqrt());
                                report.arclength_from.get_or_insert(lambda);
                            } else if dl < self.options.min_step {
                                fail!(f, target);
                            }
                        }
                    }
                }
                Some(step) => {
                    // Unit secant through the last two points, in the path norm.
                    let mut tl = lambda - lambda_prev;
                    for i in 0..n {
                        self.tangent[i] = (x[i] - self.x_prev[i]) / self.system.col_scale[i];
                    }
                    let norm = self.path_dot(&self.tangent, tl, &self.tangent, tl).sqrt();
                    if norm.is_nan() || norm <= 0.0 {
                        fail!(Fail::Singular, lambda);
                    }
                    for t in self.tangent.iter_mut() {
                        *t /= norm;
                    }
                    tl /= norm;
                    // Predictor y_pred = y + ds t, kept in x_try for the constraint.
                    for i in 0..n {
                        self.x_try[i] = x[i] + step * self.tangent[i] * self.system.col_scale[i];
                    }
                    let pred_lambda = lambda + step * tl;
                    if pred_lambda >= 1.0
                        && tl > 0.0
                        && self.system.model.contact_smoothing() <= 0.0
                        && let Some(s1) = self.land_ahead(x, lambda, tl, sign, per_step, report)
                    {
                        // The step's predictor crosses full load: landed on
                        // it by a natural solve from the secant's point at
                        // full load, without the corrector beyond it.
                        sign = s1;
                        self.commit_sector();
                        x.copy_from_slice(&self.guess);
                        lambda = 1.0;
                        report.path.push(1.0);
                        continue;
                    }
                    self.guess.copy_from_slice(&self.x_try);
                    let mut l_new = pred_lambda;
                    match self.arclength_newton(&mut l_new, pred_lambda, tl, report) {
                        Ok(s) if l_new >= 1.0 => {
                            // The path crossed full load: land on it by interpolation
                            // and a natural Newton solve at lambda = 1.
                            let t = (1.0 - lambda) / (l_new - lambda);
                            let mut landing = std::mem::take(&mut self.tangent);
                            for i in 0..n {
                                landing[i] = x[i] + t * (self.guess[i] - x[i]);
                            }
                            let result = self.newton(&mut landing, 1.0, report);
                            match result {
                                Ok(s1) => {
                                    let crossed = self.eigen_crossed(At::State(&landing), 1.0);
                                    let seen = if s != sign && self.tracking() {
                                        Some(Crossing::Determinant)
                                    } else {
                                        self.crossing_seen(sign, s1, crossed)
                                    };
                                    if let Some(crossing) = seen {
                                        report.sign_changes.push(SignChange {
                                            from_lambda: lambda,
                                            to_lambda: 1.0,
                                            crossing,
                                            kind: kind(crossing, lambda > lambda_prev, true),
                                            located: false,
                                        });
                                    }
                                    sign = s1;
                                    x.copy_from_slice(&landing);
                                    self.tangent = landing;
                                    lambda = 1.0;
                                    report.path.push(1.0);
                                }
                                Err(f) => {
                                    self.tangent = landing;
                                    report.rejected_steps += 1;
                                    let half = step * 0.5;
                                    if half < self.options.min_step {
                                        fail!(f, lambda);
                                    }
                                    ds = Some(half);
                                }
                            }
                        }
                        Ok(_)
                            if tracking
                                && self.turned_in_state(x, 0.0)
                                && 0.5 * step >= self.options.min_step =>
                        {
                            // As for natural steps: a corrector that lands
                            // behind where the path was heading has crossed
                            // to a neighbouring branch (across an imperfect
                            // column's knee, onto the side opposite to its
                            // imperfection).
                            report.rejected_steps += 1;
                            report.jump_rejections += 1;
                            ds = Some(0.5 * step);
                        }
                        Ok(s) => {
                            // The step's own iterations, before any refinement.
                            let iterations = report.iterations.len() - before;
                            let crossed = self.eigen_crossed(At::Guess, l_new);
                            let seen = self.crossing_seen(sign, s, crossed);
                            if seen.is_some()
                                && (l_new - lambda).abs() > self.options.crossing_step
                                && 0.5 * step >= self.options.min_step
                            {
                                // As for natural steps (`Options::crossing_step`):
                                // a long arclength step can also cut across to
                                // another branch near a critical point.
                                report.rejected_steps += 1;
                                report.crossing_rejections += 1;
                                ds = Some(0.5 * step);
                                continue;
                            }
                            if let Some(crossing) = seen {
                                // The kind from the whole step: the load
                                // factor's direction before and after it.
                                let mut kind = kind(crossing, lambda > lambda_prev, l_new > lambda);
                                let bracket = match crossing {
                                    Crossing::Determinant => {
                                        self.locate_on_arc(x, lambda, step, tl, sign, l_new, report)
                                    }
                                    Crossing::PairedEigenvalues => None,
                                };
                                if bracket.is_none() && 0.5 * step >= self.options.min_step {
                                    // A crossing that bisection on the arc
                                    // cannot pin down (or, for a pair, that no
                                    // arc bisection looks for) may be a jump
                                    // across a sharp knee onto a neighbouring
                                    // branch (an imperfect column): shorter,
                                    // until the step follows the knee or is
                                    // at its floor.
                                    report.rejected_steps += 1;
                                    report.crossing_rejections += 1;
                                    ds = Some(0.5 * step);
                                    continue;
                                }
                                let (from, to) = bracket.unwrap_or((lambda, l_new));
                                // A located crossing beyond both ends of the
                                // step in load factor is where the load turned
                                // inside it: a fold, however far the step went
                                // back.
                                if bracket.is_some() {
                                    let at = 0.5 * (from + to);
                                    if at > lambda.max(l_new) + LOCATE_TOLERANCE {
                                        kind = CriticalKind::Fold { maximum: true };
                                    } else if at < lambda.min(l_new) - LOCATE_TOLERANCE {
                                        kind = CriticalKind::Fold { maximum: false };
                                    }
                                }
                                report.sign_changes.push(SignChange {
                                    from_lambda: from,
                                    to_lambda: to,
                                    crossing,
                                    kind,
                                    located: bracket.is_some(),
                                });
                            }
                            sign = s;
                            self.commit_sector();
                            if l_new < 0.0 {
                                // The path came back below zero load: it does not
                                // reach full load from this start.
                                fail!(Fail::TurnedBack, l_new);
                            }
                            self.x_prev.copy_from_slice(x);
                            x.copy_from_slice(&self.guess);
                            lambda_prev = lambda;
                            lambda = l_new;
                            report.path.push(lambda);
                            let quick = iterations <= 5;
                            ds = Some(if quick {
                                (step * 1.5).min(0.5 * self.options.max_step)
                            } else {
                                step
                            });
                        }
                        Err(f) => {
                            report.rejected_steps += 1;
                            let half = step * 0.5;
                            if half < self.options.min_step {
                                fail!(f, lambda);
                            }
                            ds = Some(half);
                        }
                    }
                }
            }
        }
        let now = half_waves(&self.system.model, x);
        report.half_wave_rise = report.half_wave_rise.max((now - waves).abs());
        Ok(sign)
    }

    /// An arclength step's landing at full load straight from its secant
    /// (unit tangent in `tangent`, its load component `tl > 0`) from the
    /// accepted state `x` at `lambda`, whose predictor reaches full load:
    /// plain Newton at `lambda = 1` from the secant's point there, as a
    /// natural step from a secant runs ([`STEP_ITERATIONS`], given up when
    /// damped). Kept only where a natural step would be: it converged, its
    /// shape did not turn from the path's heading (`turned_in_state`, as a
    /// natural step's jump test), and neither `det J` nor the pair test saw
    /// a crossing on the way (one is located by the arclength step, which
    /// the caller then takes). Returns the sign of `det J` at the landing,
    /// whose state is in `guess`; `None` when not kept. Saves the corrector
    /// beyond full load and the interpolation back from it: on the helix of
    /// `examples/helix.toml` the last step's corrector ran to a load factor
    /// of 1.12 in five iterations before its landing took three.
    #[allow(clippy::too_many_arguments)]
    fn land_ahead(
        &mut self,
        x: &[f64],
        lambda: f64,
        tl: f64,
        sign: f64,
        per_step: usize,
        report: &mut SolveReport,
    ) -> Option<f64> {
        let n = x.len();
        let reach = (1.0 - lambda) / tl;
        for i in 0..n {
            self.guess[i] = x[i] + reach * self.tangent[i] * self.system.col_scale[i];
        }
        let before = report.iterations.len();
        let mut guess = std::mem::take(&mut self.guess);
        self.options.max_iterations = per_step.min(STEP_ITERATIONS);
        self.give_up = GiveUp::Damped;
        let result = self.newton(&mut guess, 1.0, report);
        self.give_up = GiveUp::Never;
        self.options.max_iterations = per_step;
        self.guess = guess;
        let s1 = result.ok()?;
        let taken = report.iterations.len() - before;
        if self.turned_in_state(x, 0.0)
            || (taken > QUICK_STEP_ITERATIONS && self.turned_in_state(x, NATURAL_TURN_COS))
        {
            return None;
        }
        let crossed = self.eigen_crossed(At::Guess, 1.0);
        self.crossing_seen(sign, s1, crossed)
            .is_none()
            .then_some(s1)
    }

    /// Whether the natural step from the accepted state `x` (load factor
    /// `lambda`, sign of `det J` `sign`) to the converged state in `guess`
    /// (load factor `target`) is free of critical points as far as signs at
    /// `spacing` in load fraction can tell: at every interior point of the
    /// step's division into steps no longer than `spacing`, the state
    /// interpolated linearly between its ends, `J` factored there has the
    /// sign `sign`, the lateral sector's determinant has not turned since
    /// `x`, and the Newton correction from it is at most [`SURVEY_NEAR`]
    /// (scaled unknowns): near the path, whose state there is a Newton step
    /// away. Each point costs an evaluation, a factorisation and a back
    /// substitution (the elimination reduced `-res` as it factored), no
    /// Newton iteration; a step that passes counts as that many steps
    /// of `spacing` for the count (`docs/solver.md`, "The load path").
    /// `guess` is unchanged.
    fn survey(&mut self, x: &[f64], lambda: f64, target: f64, sign: f64, spacing: f64) -> bool {
        let n = x.len();
        let parts = ((target - lambda) / spacing).ceil().max(1.0) as usize;
        let mut sample = std::mem::take(&mut self.x_try);
        let mut clear = true;
        for k in 1..parts {
            let t = k as f64 / parts as f64;
            for i in 0..n {
                sample[i] = x[i] + t * (self.guess[i] - x[i]);
            }
            let at = lambda + t * (target - lambda);
            let Ok(s) = self.sign_at(&sample, at) else {
                clear = false;
                break;
            };
            // The Newton step from the point: the banded elimination
            // reduced `-res` while it factored, so only the back
            // substitution is left (the same numbers as `-res` solved
            // afterwards, bit for bit: `tests/panel_assembly.rs`).
            self.linear.step(&self.res, &mut self.dx, &self.halves);
            let near = inf_norm(&self.dx);
            if s != sign
                || !near.is_finite()
                || near > SURVEY_NEAR
                || self.eigen_crossed(At::State(&sample), at)
            {
                clear = false;
                break;
            }
        }
        self.x_try = sample;
        clear
    }

    /// Plain Newton at full load from `x` (the unloaded equilibrium), within
    /// `options.max_iterations`, abandoned when each of its first
    /// [`DIRECT_PROBE`] iterations was damped by the line search: from that
    /// far the load path is cheaper (on the helix and the catenary of
    /// `spanrod verify` every iteration of the direct attempt was damped
    /// and it did not converge in 25; where it converged, on the baseline
    /// suite, at most two of its 6 or 7 were).
    fn direct_attempt(&mut self, x: &mut [f64], report: &mut SolveReport) -> Result<f64, Fail> {
        let budget = self.options.max_iterations;
        let before = report.iterations.len();
        self.options.max_iterations = budget.min(DIRECT_PROBE - 1);
        let probe = self.newton(x, 1.0, report);
        self.options.max_iterations = budget;
        if probe.is_ok() || budget < DIRECT_PROBE {
            return probe;
        }
        let taken = &report.iterations[before..];
        if taken.len() >= DIRECT_PROBE && taken.iter().all(|i| i.damping < 1.0) {
            return probe;
        }
        self.options.max_iterations = budget - taken.len();
        let result = self.newton(x, 1.0, report);
        self.options.max_iterations = budget;
        result
    }

    /// Whether the direct step from the unloaded equilibrium `x` to the
    /// converged `guess` (at full load) left the direction in which the load
    /// path sets out from `x`: its shape turned from the path's tangent at
    /// `x`, `dx/dlambda = -J⁻¹ ∂R/∂lambda`, by more than a right angle
    /// ([`Newton::turned_in_state`]). Plain Newton from far can land on
    /// another branch without a sign change between (an imperfect column
    /// above its critical load, on the nearly straight branch opposite to
    /// its imperfection, whose two near-paired unstable directions keep the
    /// sign of `det J`); the path heads the other way from the start.
    /// Without `factored` it costs one factorisation at `x`, an evaluation
    /// and a solve ([`Newton::tangent_before`]) and overwrites `x_prev` (no
    /// secant before the first accepted step); a Jacobian that cannot be
    /// factored at `x` counts as turned. With `factored`, `x_prev` already
    /// holds the tangent's step, taken by [`Newton::tangent_before`] from
    /// the factors the unloaded solve left at `x` before the direct attempt
    /// (`Newton::load_path`): only the turn is measured.
    fn left_tangent(&mut self, x: &[f64], factored: bool) -> bool {
        if !factored {
            if self.sign_at(x, 0.0).is_err() {
                return true;
            }
            self.tangent_before(x);
        }
        self.turned_in_state(x, 0.0)
    }

    /// `x_prev = x - dx/dlambda` at the unloaded equilibrium `x`, the path's
    /// tangent there, from the factors of `J` at `x` and `lambda = 0` and
    /// its residual in `res` (what [`Newton::sign_at`] at `x` leaves, and
    /// what the unloaded solve leaves when it converged at a factored
    /// iterate): one evaluation of the residual and a solve.
    fn tangent_before(&mut self, x: &[f64]) {
        let n = x.len();
        let delta = 1e-6;
        self.system.evaluate(x, delta, &mut self.trial, None);
        for i in 0..n {
            self.d_lambda[i] = (self.trial[i] - self.res[i]) / delta;
        }
        self.linear.solve(&mut self.d_lambda);
        for i in 0..n {
            // x_prev = x - dx/dlambda: the step before `x` along the tangent.
            self.x_prev[i] = x[i] + self.d_lambda[i] * self.system.col_scale[i];
        }
    }

    /// Whether the step from `x` to the converged `guess` turned in the
    /// scaled shape from the step before it (`x_prev` to `x`) by more than
    /// the angle whose cosine is `least_cos`: along one branch the state moves on smoothly
    /// while the load factor rises, so a corrector that lands behind where
    /// the path was heading has left the branch (an imperfect column's
    /// path, cut across its knee, lands on the complementary branch on the
    /// other side of the straight column, with no crossing between).
    ///
    /// Only the shape is compared (each node's position and attitude, scaled
    /// unknowns): the internal forces grow with the load along any branch and
    /// would outweigh a lateral shape that reverses.
    fn turned_in_state(&self, x: &[f64], least_cos: f64) -> bool {
        let s = &self.system.col_scale;
        let layout = self.system.model.layout;
        let (mut dot, mut new2, mut old2) = (0.0, 0.0, 0.0);
        for node in 0..layout.nodes() {
            let o = layout.node_offset(node);
            for i in o..o + 7 {
                let new = (self.guess[i] - x[i]) / s[i];
                let old = (x[i] - self.x_prev[i]) / s[i];
                dot += new * old;
                new2 += new * new;
                old2 += old * old;
            }
        }
        // A step that does not move the shape has not turned.
        dot < least_cos * (new2 * old2).sqrt()
    }

    /// Refines an arclength step of length `step` from `x` (load factor
    /// `lambda`, sign of `det J` `sign`) along the unit secant held in
    /// `tangent` (load component `tl`), whose end (load factor `l_end`, the
    /// state in `guess`) lies across a sign change of `det J`: bisection in
    /// the arclength, each point corrected from the same base and secant
    /// (on the hyperplane at its arclength), its corrector started from the
    /// chord between the corrected states at the bracket's ends (off the
    /// path by the square of the bracket's length, where the secant from
    /// the base is off by the square of the distance from the base),
    /// until the load factors at the bracket's ends differ by at most
    /// [`LOCATE_TOLERANCE`]. Near a fold the load factor is stationary in the
    /// arclength, so the bracket in load factor shrinks faster than the one in
    /// arclength, and at a fold (the load factor's vertex along the arc, from
    /// a parabola through three corrected points, near the bracket) each
    /// round tries two points close either side of the vertex instead of the
    /// middle: a bracket about the vertex has ends of nearly equal load
    /// factor. Returns the load factors below and beyond the crossing, or
    /// `None` when a corrector failed; `guess` holds the step's end again on
    /// return, and the factors are those of the last point corrected.
    #[allow(clippy::too_many_arguments)]
    fn locate_on_arc(
        &mut self,
        x: &[f64],
        lambda: f64,
        step: f64,
        tl: f64,
        sign: f64,
        l_end: f64,
        report: &mut SolveReport,
    ) -> Option<(f64, f64)> {
        let n = x.len();
        self.bracket.copy_from_slice(&self.guess);
        let (mut a, mut b) = (0.0f64, step);
        let (mut la, mut lb) = (lambda, l_end);
        // The corrected states at the bracket's ends: each point's corrector
        // starts from the chord between them, within the square of the
        // bracket's length of the path (the secant from the step's base is
        // off by the square of the distance from the base).
        let mut xa = x.to_vec();
        let mut xb = self.guess.clone();
        // Every point corrected, (arclength, load factor), for the vertex.
        let mut seen: Vec<(f64, f64)> = vec![(a, la), (b, lb)];
        let mut located = true;
        // After a round about the vertex that did not straddle the
        // crossing, the next round bisects: the bracket at least halves
        // every two rounds, as bisection's does every round.
        let mut bisect = false;
        'outer: while (lb - la).abs() > LOCATE_TOLERANCE {
            let half = 0.5 * (a + b);
            if !(half > a && half < b) {
                located = false;
                break;
            }
            // At a fold the load factor along the arc is a parabola about
            // its vertex, and a bracket about the vertex has ends of nearly
            // equal load factor however long it is: the two points
            // `VERTEX_SPREAD` of the bracket either side of the vertex
            // through the three points nearest the bracket's middle, when
            // it lies within a tenth of the bracket's length of it; else
            // the middle.
            // A vertex just outside, or too near an end, is moved in.
            let d = VERTEX_SPREAD * (b - a);
            let near = match vertex(&seen, a, b) {
                Some(v) if !bisect && v > a - 0.1 * (b - a) && v < b + 0.1 * (b - a) => {
                    let v = v.clamp(a + 2.0 * d, b - 2.0 * d);
                    Some([v - d, v + d]).filter(|&[p, q]| p > a && q < b && p < q)
                }
                _ => None,
            };
            bisect = near.is_some();
            let mids = match near {
                Some([p, q]) => [Some(p), Some(q)],
                None => [Some(half), None],
            };
            for mid in mids.into_iter().flatten() {
                if !(mid > a && mid < b) {
                    continue;
                }
                let w = (mid - a) / (b - a);
                for i in 0..n {
                    self.x_try[i] = x[i] + mid * self.tangent[i] * self.system.col_scale[i];
                    self.guess[i] = xa[i] + w * (xb[i] - xa[i]);
                }
                let pred = lambda + mid * tl;
                let mut l = la + w * (lb - la);
                if self.neutral.is_some() {
                    // On a branch with a neutral rotation (`Newton::without_neutral`)
                    // the bracket's ends may be turned apart along it: from
                    // the secant, as the step itself was.
                    self.guess.copy_from_slice(&self.x_try);
                    l = pred;
                }
                match self.arclength_newton(&mut l, pred, tl, report) {
                    Ok(s) if s != sign => {
                        (b, lb) = (mid, l);
                        xb.copy_from_slice(&self.guess);
                    }
                    Ok(_) => {
                        (a, la) = (mid, l);
                        xa.copy_from_slice(&self.guess);
                    }
                    Err(_) => {
                        located = false;
                        break 'outer;
                    }
                }
                seen.push((mid, l));
            }
            if let Some([p, q]) = near
                && a == p
                && b == q
            {
                // Straddled: the next round about the vertex again.
                bisect = false;
            }
        }
        self.guess.copy_from_slice(&self.bracket);
        located.then_some((la, lb))
    }

    /// Refines a natural step from `lo` (the accepted state `x`, its `det J`
    /// sign `sign_lo`) to `hi` (the converged state in `guess`, sign
    /// `sign_hi`) across which `seen` was flagged: bisection in the load
    /// factor, each midpoint solved from the interpolated states, the half
    /// that still holds the crossing kept, until the bracket is
    /// [`LOCATE_TOLERANCE`] long. Every midpoint below the crossing is
    /// accepted on the path. A pair's crossing (the lateral sector's
    /// determinant turned, [`super::sector`]) is confirmed when the final
    /// bracket's two ends still show it. Returns the crossing (`None` when not
    /// confirmed), the sign of `det J` at the bracket's upper end and that
    /// end's load factor; on return `x` holds the state there, which is on
    /// the path.
    #[allow(clippy::too_many_arguments)]
    fn locate(
        &mut self,
        x: &mut [f64],
        lo: f64,
        hi: f64,
        sign_lo: f64,
        sign_hi: f64,
        seen: Crossing,
        report: &mut SolveReport,
    ) -> (Option<SignChange>, f64, f64) {
        let n = x.len();
        self.bracket.copy_from_slice(&self.guess);
        let (mut a, mut b) = (lo, hi);
        let mut located = true;
        while b - a > LOCATE_TOLERANCE {
            let mid = 0.5 * (a + b);
            if !(mid > a && mid < b) {
                break;
            }
            let t = (mid - a) / (b - a);
            for i in 0..n {
                self.guess[i] = x[i] + t * (self.bracket[i] - x[i]);
            }
            let mut guess = std::mem::take(&mut self.guess);
            let result = self.newton(&mut guess, mid, report);
            self.guess = guess;
            let Ok(s) = result else {
                located = false;
                break;
            };
            let eigen = self.eigen_crossed(At::Guess, mid);
            let crossed = match seen {
                Crossing::Determinant => s != sign_lo,
                Crossing::PairedEigenvalues => eigen,
            };
            if crossed {
                b = mid;
                self.bracket.copy_from_slice(&self.guess);
            } else {
                self.commit_sector();
                x.copy_from_slice(&self.guess);
                report.path.push(mid);
                a = mid;
            }
        }
        // The bracket's upper end is accepted on the path: solved again (it
        // converged, so one evaluation and factorisation) for its factors,
        // its sign and its sector.
        self.guess.copy_from_slice(&self.bracket);
        let mut guess = std::mem::take(&mut self.guess);
        let again = self.newton(&mut guess, b, report);
        self.guess = guess;
        let fallback = match seen {
            _ if b == hi => sign_hi,
            Crossing::Determinant => -sign_lo,
            Crossing::PairedEigenvalues => sign_lo,
        };
        if again.is_err() {
            // The state at `b` converged before; keep it, not the failed
            // iterate.
            self.guess.copy_from_slice(&self.bracket);
        }
        let s_b = again.unwrap_or(fallback);
        // A pair's crossing is confirmed by the bracket's own ends: the
        // sector's determinant turned between them.
        let across = self.eigen_crossed(At::Guess, b);
        let confirmed = match seen {
            Crossing::Determinant => true,
            Crossing::PairedEigenvalues => across,
        };
        self.commit_sector();
        x.copy_from_slice(&self.guess);
        report.path.push(b);
        let change = confirmed.then_some(SignChange {
            from_lambda: a,
            to_lambda: b,
            crossing: seen,
            kind: kind(seen, true, true),
            located: located && b - a <= LOCATE_TOLERANCE,
        });
        (change, s_b, b)
    }
}

/// The vertex in arclength of the parabola through the three points of
/// `seen` (arclength, load factor) nearest the middle of `[a, b]`; `None`
/// when there are not three distinct ones or the parabola is flat.
fn vertex(seen: &[(f64, f64)], a: f64, b: f64) -> Option<f64> {
    let middle = 0.5 * (a + b);
    let mut inside: Vec<(f64, f64)> = seen.to_vec();
    inside.sort_by(|p, q| (p.0 - middle).abs().total_cmp(&(q.0 - middle).abs()));
    inside.dedup_by(|p, q| p.0 == q.0);
    let [(x0, y0), (x1, y1), (x2, y2)] = inside.get(..3)?.try_into().ok()?;
    let f01 = (y1 - y0) / (x1 - x0);
    let f12 = (y2 - y1) / (x2 - x1);
    let f012 = (f12 - f01) / (x2 - x0);
    let v = 0.5 * (x0 + x1) - f01 / (2.0 * f012);
    (f012 != 0.0 && v.is_finite()).then_some(v)
}

/// Where `Newton::locate_on_arc` places its two points about the vertex
/// of a fold: this fraction of the bracket either side of it.
const VERTEX_SPREAD: f64 = 0.01;

/// The critical state a branch switch left, to return to.
struct Fallback {
    x: Vec<f64>,
    lambda: f64,
    sign: f64,
    dl: f64,
    /// Continuation steps taken before the switch.
    steps: usize,
    /// Critical points recorded before the switch (those on the branch
    /// left are dropped).
    changes: usize,
}

/// A natural step whose corrector took more than [`QUICK_STEP_ITERATIONS`]
/// is rejected (shorter, or into arclength continuation) when its secant in
/// the scaled shape turns from the step before by more than the angle of
/// this cosine (60 degrees); any step is, by more than a right angle. A step
/// across a fold and back (two folds, an S in the load factor: the helix of
/// `examples/helix.toml`) keeps the sign of `det J` and lands on the part
/// of the path beyond both. Measured on the helix: the steps from 0.4375 to
/// 0.5625 and on to 0.6875 turned with cosines 0.19 and 0.16 and took 16
/// and 8 iterations; its steps along smooth stretches took 5 or 6
/// iterations. A quick step may turn more: the catenary's path from its arc
/// start turns with cosine 0.26 in a step of 4 iterations.
pub const NATURAL_TURN_COS: f64 = 0.5;

/// A natural step whose corrector takes at most this many iterations is
/// quick: the next step is twice as long, and its turn is not held against
/// it ([`NATURAL_TURN_COS`]).
pub const QUICK_STEP_ITERATIONS: usize = 5;

/// The most Newton iterations of the corrector of a natural step from a
/// secant's prediction (`Newton::load_path`; the arclength corrector's
/// limit too): a step that has not converged in as many is halved. Without
/// this limit each failed step on the helix of `examples/helix.toml` ran
/// the 25 of `max_iterations` before it was halved.
pub const STEP_ITERATIONS: usize = 12;

/// The Newton iterations of the direct attempt (`Newton::load_path`'s first
/// step, the whole load) after which it is abandoned if every one was
/// damped.
pub const DIRECT_PROBE: usize = 3;

/// The largest Newton correction (scaled unknowns, infinity norm) from a
/// point of a survey (`Newton::survey`) for its sign to stand for the
/// path's there. Measured on the direct steps of the 3D baseline suite
/// (`benches/baseline/scenes/`), the largest correction of a survey was
/// 0.084 (the cantilever, 15 points), 0.196 (the 45-degree bend), 0.019
/// (the curved rod) and 0.011 (the riser).
pub const SURVEY_NEAR: f64 = 0.25;

/// The spacing at which a natural step onto a compressed state
/// (`compressed`), and every step after one, of a path whose model has
/// conservative loads is surveyed when it is longer (`Newton::survey`;
/// a step whose survey fails is retried this long). Two crossings of `det J` inside
/// one step leave its sign unchanged, and a column whose planes buckle at
/// loads a factor 2 apart passes both inside a step of 1/2 (B = 2 A at
/// 4 P_cr: load fractions 1/4 and 1/2); the sector's determinant likewise
/// counts pair crossings only by their parity (a 200 m drill collar above
/// its critical weight on bit converges in one iteration a step and would
/// pass its pair crossing inside a step of 0.5). Under conservative
/// loads a rod loses stability through compression, so rods in tension
/// everywhere are surveyed at `max_step` only. Crossings closer than this in load
/// fraction can still fall in one step (`docs/solver.md`, "What the count
/// misses").
pub const FOLLOWED_MAX_STEP: f64 = 1.0 / 16.0;

/// Whether some node of state `x` carries an axial compression, `n · d3`
/// below `-1e-6` of the largest `|n|` (rounding at a node where the force
/// is across the tangent stays above it).
fn compressed(layout: crate::layout::Layout, x: &[f64]) -> bool {
    let mut most = 0.0f64;
    let mut least = 0.0f64;
    for i in 0..layout.nodes() {
        let o = layout.node_offset(i);
        let q = [x[o + 3], x[o + 4], x[o + 5], x[o + 6]];
        let q2 = q.iter().map(|v| v * v).sum::<f64>();
        // A zero or non-finite attitude has no tangent to compare with.
        if q2.is_nan() || q2 <= 0.0 {
            continue;
        }
        let d3 = crate::start::tangent(q);
        let n = [x[o + 11], x[o + 12], x[o + 13]];
        let axial = (n[0] * d3[0] + n[1] * d3[1] + n[2] * d3[2]) / q2;
        most = most.max(crate::vec3::norm(n));
        least = least.min(axial);
    }
    least < -1e-6 * most
}

/// The half-waves of a straight column's buckling modes that the axial
/// compression of state `x` fits along the rod: `Σ h sqrt(N / B) / π` over
/// the elements, `h` the element's length, `N` the compression of its mean
/// force along its chord (zero in tension) and `B` its section's smaller
/// bending stiffness. A straight column's `k`-th critical load is where
/// this reaches about `k` (`k - 1/2` clamped-free, `k` pinned, `k + 1`
/// clamped): consecutive critical loads lie about one half-wave apart, so
/// where it rises by one or more between two points whose signs of `det J`
/// are compared, two crossings (or more) can lie between them unseen
/// ([`HALF_WAVE_RESOLUTION`]).
pub(crate) fn half_waves(model: &Model, x: &[f64]) -> f64 {
    half_waves_between(model, x, x, 0.0)
}

/// [`half_waves`] of the state `xa + t (xb - xa)`, read from the two
/// without forming it (no allocation on the path).
fn half_waves_between(model: &Model, xa: &[f64], xb: &[f64], t: f64) -> f64 {
    let layout = model.layout;
    let at = |i: usize| xa[i] + t * (xb[i] - xa[i]);
    let mut waves = 0.0;
    for e in 0..layout.elements {
        let (a, b) = (layout.node_offset(e), layout.node_offset(e + 1));
        let chord = [at(b) - at(a), at(b + 1) - at(a + 1), at(b + 2) - at(a + 2)];
        let length = crate::vec3::norm(chord);
        if length.is_nan() || length <= 0.0 {
            continue;
        }
        let mean = [
            0.5 * (at(a + 11) + at(b + 11)),
            0.5 * (at(a + 12) + at(b + 12)),
            0.5 * (at(a + 13) + at(b + 13)),
        ];
        let compression = -crate::vec3::dot(mean, chord) / length;
        let k = model.rod.section(e).as_array();
        let bending = k[0].min(k[1]);
        if compression > 0.0 && bending > 0.0 {
            waves += model.rod.element_length(e) * (compression / bending).sqrt();
        }
    }
    waves / std::f64::consts::PI
}

/// The largest rise of [`half_waves`] between neighbouring points of the
/// division of the step from `xa` to `xb` into `parts` (the states between
/// interpolated linearly, as the survey takes them), and its value at `xb`.
fn half_wave_rise(model: &Model, xa: &[f64], xb: &[f64], parts: usize) -> (f64, f64) {
    let parts = parts.max(1);
    let mut before = half_waves(model, xa);
    let mut rise = 0.0f64;
    for k in 1..=parts {
        let now = half_waves_between(model, xa, xb, k as f64 / parts as f64);
        rise = rise.max((now - before).abs());
        before = now;
    }
    (rise, before)
}

/// The rise of the half-waves a straight column's buckling modes fit in
/// the compression (`Σ h sqrt(N / B) / π` over the elements,
/// [`SolveReport::half_wave_rise`]) between two points of the load path
/// whose signs are compared from which the count can no longer vouch that
/// no two crossings lie between them: one half-wave, the spacing of a
/// straight column's consecutive critical loads. A clamped rod a million times more
/// flexible than its weight, stood up on its clamp by a start from its free
/// end, gains about 1660 half-waves from one point of its path to the next
/// (`tests/stability_count.rs`); the guide's cantilever hanging at any
/// stiffness gains none (it is in tension).
pub const HALF_WAVE_RESOLUTION: f64 = 1.0;

/// The kind of a crossing seen between two points of the path, from whether
/// the load factor rose before and after it.
fn kind(seen: Crossing, rising_before: bool, rising_after: bool) -> CriticalKind {
    if rising_before != rising_after {
        CriticalKind::Fold {
            maximum: rising_before,
        }
    } else {
        match seen {
            Crossing::Determinant => CriticalKind::SimpleBifurcation,
            Crossing::PairedEigenvalues => CriticalKind::RepeatedEigenvalue,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::assembly::System;
    use crate::effects::Effect;
    use crate::ends::{End, EndInput, Preset, resolve};
    use crate::model::Model;
    use crate::newton::Options;

    /// A cantilever along `z` under a weight across and along it.
    fn cantilever() -> Model {
        let q = [1.0, 0.0, 0.0, 0.0];
        let p0 = EndInput::new([0.0; 3], q, Some(Preset::Clamped));
        let pl = EndInput::new([0.0, 0.0, 10.0], q, Some(Preset::Free));
        let ends = resolve(&p0, &pl, true, 10.0).expect("ends resolve");
        let rod = crate::rod::Rod::uniform(10.0, 8, crate::rod::Section::isotropic(100.0, 80.0))
            .expect("rod");
        let weight = Effect::Weight {
            per_length: [0.02, 0.0, -0.01],
        };
        Model::new(rod, ends, vec![weight]).expect("model")
    }

    /// The direct step's tangent taken from the factors the unloaded solve
    /// left (`Newton::load_path`, where that solve converged at a factored
    /// iterate) is the tangent from a new factorisation at the same state,
    /// bit for bit; and a solve that converged after a step (its factors at
    /// an earlier iterate) does not offer its factors.
    #[test]
    fn the_unloaded_solves_factors_give_the_tangent_a_new_factorisation_gives() {
        let model = cantilever();
        let start = crate::start::stress_free(&model, End::P0);
        let mut system = System::new(model, &crate::reference::Reference);
        let mut newton = Newton::new(&mut system, Options::default()).expect("solver");
        let mut report = SolveReport::new();
        let mut x = start.clone();
        newton.system.anchor_start(&x);
        assert!(
            newton.newton(&mut x, 0.0, &mut report).is_ok(),
            "unloaded solve"
        );
        assert!(
            newton.factors_at_solution,
            "the stress-free rod solves its unloaded problem at the first evaluation"
        );
        newton.tangent_before(&x);
        let reused = newton.x_prev.clone();
        assert!(
            reused.iter().zip(&x).any(|(a, b)| a != b),
            "the weight moves the state along the path"
        );
        // The full load factored elsewhere, as the direct attempt does.
        let mut loaded = x.clone();
        assert!(
            newton.newton(&mut loaded, 1.0, &mut report).is_ok(),
            "full load"
        );
        assert!(!newton.factors_at_solution, "converged after steps");
        assert!(
            newton.sign_at(&x, 0.0).is_ok(),
            "factors at the unloaded state"
        );
        newton.tangent_before(&x);
        assert_eq!(newton.x_prev, reused, "tangent from a new factorisation");
        // An unloaded start off the equilibrium takes steps.
        let mut moved = start;
        let layout = newton.system.model.layout;
        for node in 1..layout.nodes() {
            moved[layout.node_offset(node)] += 1e-2;
        }
        newton.system.anchor_start(&moved);
        assert!(
            newton.newton(&mut moved, 0.0, &mut report).is_ok(),
            "unloaded solve from a moved start"
        );
        assert!(!newton.factors_at_solution, "converged after steps");
    }
}
