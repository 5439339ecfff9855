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
        for k in 0..=self.options.max_iterations.min(12) {
            self.system
                .evaluate(&self.guess, *lambda, &mut self.res, Some(&mut self.vals));
            let norm = inf_norm(&self.res);
            report.residual = norm;
            if !norm.is_finite() {
                return Err(Fail::NonFinite);
            }
            if k >= 2 && norm > previous {
                return Err(Fail::NotConverged);
            }
            previous = norm;
            let sign = match self.linear.factor(self.system, &self.vals) {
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
            if norm <= tol && constraint.abs() <= tol {
                report.iterations.push(Iteration::converged(*lambda, norm));
                return Ok(sign);
            }
            // dR/dlambda: the parameters are affine in lambda, so a difference is exact
            // up to rounding.
            let delta = 1e-6;
            self.system
                .evaluate(&self.guess, *lambda + delta, &mut self.trial, None);
            for i in 0..n {
                self.d_lambda[i] = (self.trial[i] - self.res[i]) / delta;
                self.dx[i] = -self.res[i];
            }
            self.linear.solve(&mut self.d_lambda);
            self.linear.solve(&mut self.dx);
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
            report.iterations.push(Iteration {
                lambda: *lambda,
                residual: norm,
                step,
                damping: 1.0,
            });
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
    ) -> Result<(), (Fail, f64)> {
        let n = x.len();
        self.system.anchor_start(x);
        let per_step = self.options.max_iterations;
        self.options.max_iterations = self.options.start_iterations.max(per_step);
        let first = self.newton(x, 0.0, report);
        self.options.max_iterations = per_step;
        let mut sign = first.map_err(|f| (f, 0.0))?;
        self.eigen_crossed();
        self.commit_spectrum();
        report.path.push(0.0);
        let (mut lambda, mut lambda_prev, mut have_prev) = (0.0f64, 0.0f64, false);
        let mut dl = self.options.initial_step;
        // Arclength step (in the weighted path norm), once switched.
        let mut ds: Option<f64> = None;
        let mut steps = 0;
        while lambda < 1.0 {
            steps += 1;
            if steps > MAX_CONTINUATION_STEPS {
                return Err((Fail::StepLimit, lambda));
            }
            report.continuation_steps += 1;
            let before = report.iterations.len();
            match ds {
                None => {
                    let target = (lambda + dl).min(1.0);
                    self.guess.copy_from_slice(x);
                    if have_prev {
                        let t = (target - lambda) / (lambda - lambda_prev);
                        for i in 0..n {
                            self.guess[i] += t * (x[i] - self.x_prev[i]);
                        }
                    }
                    let mut guess = std::mem::take(&mut self.guess);
                    let result = self.newton(&mut guess, target, report);
                    self.guess = guess;
                    match result {
                        Ok(s) => {
                            let crossed = self.eigen_crossed();
                            let crossing = crossing(sign, s, crossed);
                            if crossing.is_some() && target - lambda > self.options.crossing_step {
                                // Retry shorter: see `Options::crossing_step`.
                                report.rejected_steps += 1;
                                report.crossing_rejections += 1;
                                dl = 0.5 * (target - lambda);
                                continue;
                            }
                            if let Some(crossing) = crossing {
                                report.sign_changes.push(SignChange {
                                    from_lambda: lambda,
                                    to_lambda: target,
                                    crossing,
                                });
                            }
                            sign = s;
                            self.commit_spectrum();
                            self.x_prev.copy_from_slice(x);
                            x.copy_from_slice(&self.guess);
                            lambda_prev = lambda;
                            lambda = target;
                            have_prev = true;
                            report.path.push(lambda);
                            if report.iterations.len() - before <= 5 {
                                dl = (dl * 2.0).min(self.options.max_step);
                            }
                        }
                        Err(f) => {
                            report.rejected_steps += 1;
                            dl *= 0.5;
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
                                return Err((f, target));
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
                        return Err((Fail::Singular, lambda));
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
                                    let crossed = self.eigen_crossed();
                                    let seen = if s != sign {
                                        Some(Crossing::Determinant)
                                    } else {
                                        crossing(sign, s1, crossed)
                                    };
                                    if let Some(crossing) = seen {
                                        report.sign_changes.push(SignChange {
                                            from_lambda: lambda,
                                            to_lambda: 1.0,
                                            crossing,
                                        });
                                    }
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
                                        return Err((f, lambda));
                                    }
                                    ds = Some(half);
                                }
                            }
                        }
                        Ok(s) => {
                            let crossed = self.eigen_crossed();
                            let seen = crossing(sign, s, crossed);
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
                                report.sign_changes.push(SignChange {
                                    from_lambda: lambda,
                                    to_lambda: l_new,
                                    crossing,
                                });
                            }
                            sign = s;
                            self.commit_spectrum();
                            if l_new < 0.0 {
                                // The path came back below zero load: it does not
                                // reach full load from this start.
                                return Err((Fail::TurnedBack, l_new));
                            }
                            self.x_prev.copy_from_slice(x);
                            x.copy_from_slice(&self.guess);
                            lambda_prev = lambda;
                            lambda = l_new;
                            report.path.push(lambda);
                            let quick = report.iterations.len() - before <= 5;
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
                                return Err((f, lambda));
                            }
                            ds = Some(half);
                        }
                    }
                }
            }
        }
        Ok(())
    }
}
