//! Subspace iteration with a Rayleigh-Ritz step for the largest eigenvalues
//! of an operator given by its action (`A = J⁻¹ M` for the natural modes,
//! [`crate::modes`]; `A = J0⁻¹ J1` for the linearised critical loads,
//! [`crate::buckling`]). `A` need not be symmetric: the Ritz values of the
//! projected matrix `Vᵀ A V` on the orthonormal basis `V` may be complex, and
//! only the real negative ones are kept (the sign both callers' eigenvalues
//! take, `-1/ω²` and `-1/μ`); the others are skipped and counted.

use nalgebra::DMatrix;

/// Ritz values with their vectors.
type Pairs = Vec<(f64, Vec<f64>)>;

/// The real negative Ritz pairs found, largest magnitude first.
pub(crate) struct Ritz {
    /// Each Ritz value with its vector in the operator's space (a combination
    /// of the final orthonormal basis).
    pub pairs: Pairs,
    /// Iterations run.
    pub iterations: usize,
    /// Whether every reported value settled: to the tolerance, relative,
    /// between the last two iterations, or to the round-off floor that
    /// `settled` states.
    pub converged: bool,
    /// The largest relative change of a reported value between two passes
    /// that the result is good to: the last change when it met the
    /// tolerance, the largest over the last [`FLOOR_PASSES`] passes when the
    /// iteration stopped at the round-off floor, the last change when it ran
    /// out of iterations (infinite if no two passes kept the same count).
    pub settled: f64,
    /// Ritz values with an imaginary part, skipped.
    pub complex: usize,
    /// Real Ritz values of the wrong sign (positive), skipped.
    pub wrong_sign: usize,
}

/// Passes in each of the two windows the round-off floor is judged on.
/// Subspace iteration shrinks the change of the Ritz values by a constant
/// factor every pass until round-off in `apply` (a solve with an
/// ill-conditioned matrix: a nearly slack cable) makes them jitter at a
/// level the tolerance may lie below. The changes have reached that floor
/// when the last window's lowest is no lower than the window's before it
/// (a converging iteration lowers it every pass) and no change in either
/// exceeds [`FLOOR_CEILING`].
pub(crate) const FLOOR_PASSES: usize = 5;

/// The highest change accepted as a round-off floor: an iteration with a
/// larger change in its last two windows has not settled (a transient: a
/// dominant complex pair can throw the real values off again after they
/// nearly met the tolerance).
pub(crate) const FLOOR_CEILING: f64 = 1e-8;

/// The largest of the last `2 FLOOR_PASSES` changes when they have reached
/// the round-off floor ([`FLOOR_PASSES`]): what the values are good to.
fn round_off_floor(changes: &[f64]) -> Option<f64> {
    if changes.len() < 2 * FLOOR_PASSES {
        return None;
    }
    let tail = &changes[changes.len() - 2 * FLOOR_PASSES..];
    let (before, last) = tail.split_at(FLOOR_PASSES);
    let low = |w: &[f64]| w.iter().copied().fold(f64::INFINITY, f64::min);
    let high = tail.iter().copied().fold(0.0f64, f64::max);
    (low(last) >= low(before) && high <= FLOOR_CEILING).then_some(high)
}

/// The `count` largest real negative eigenvalues of the `n × n` operator
/// `apply` (`out = A v`) and their vectors, by subspace iteration on
/// `2 count + 8` vectors (at most `n`) from a fixed start: deterministic,
/// with every unknown present. It stops when `reported` of every kept Ritz
/// value (the quantity the caller reports: a frequency, a multiplier)
/// changes by at most `tolerance` relative between two iterations, at least
/// one value kept; or when that change has reached the round-off floor (see
/// [`FLOOR_PASSES`]); or after `max_iterations` (then `converged` is false).
pub(crate) fn subspace(
    n: usize,
    count: usize,
    mut apply: impl FnMut(&[f64], &mut [f64]),
    reported: impl Fn(f64) -> f64,
    tolerance: f64,
    max_iterations: usize,
) -> Ritz {
    let p = (2 * count + 8).min(n);
    let mut v: Vec<Vec<f64>> = (0..p)
        .map(|k| {
            (0..n)
                .map(|i| (((i * 7919 + k * 104_729) % 1009) as f64 / 1009.0) - 0.5)
                .collect()
        })
        .collect();
    orthonormalise(&mut v);
    let mut image = vec![vec![0.0; n]; p];
    let mut last: Vec<f64> = vec![];
    let mut iterations = 0;
    let mut converged = false;
    let mut settled: f64;
    // The changes since the count of values kept last changed.
    let mut changes: Vec<f64> = vec![];
    let mut ritz: Pairs;
    let mut skipped;
    // Each pass: the images of the orthonormal basis `v`, the Ritz pairs on
    // `v`, then `v` replaced by its images orthonormalised; the loop leaves
    // with the Ritz pairs of the `v` it holds.
    loop {
        iterations += 1;
        for k in 0..p {
            apply(&v[k], &mut image[k]);
        }
        // Rayleigh-Ritz on the orthonormal basis: B = Vᵀ A V.
        let b = DMatrix::from_fn(p, p, |i, j| dot(&v[i], &image[j]));
        (ritz, skipped) = real_ritz(&b, count);
        let values: Vec<f64> = ritz.iter().map(|(mu, _)| reported(*mu)).collect();
        // An empty set never settles: on the first passes the projection of
        // a non-normal operator may have no real value of the sign sought.
        if !values.is_empty() && values.len() == last.len() {
            let change = values
                .iter()
                .zip(&last)
                .map(|(a, b)| (a - b).abs() / a.abs())
                .fold(0.0f64, f64::max);
            settled = change;
            if change <= tolerance {
                converged = true;
                break;
            }
            changes.push(change);
            if let Some(floor) = round_off_floor(&changes) {
                settled = floor;
                converged = true;
                break;
            }
        } else {
            // A change in the count of values kept restarts the record.
            changes.clear();
            settled = f64::INFINITY;
        }
        if iterations == max_iterations {
            break;
        }
        last = values;
        std::mem::swap(&mut v, &mut image);
        orthonormalise(&mut v);
    }
    let pairs = ritz
        .into_iter()
        .map(|(mu, y)| {
            let mut phi = vec![0.0; n];
            for (k, yk) in y.iter().enumerate() {
                for i in 0..n {
                    phi[i] += yk * v[k][i];
                }
            }
            (mu, phi)
        })
        .collect();
    Ritz {
        pairs,
        iterations,
        converged,
        settled,
        complex: skipped.0,
        wrong_sign: skipped.1,
    }
}

/// The real negative Ritz values of `b` (largest magnitude first) with their
/// vectors in the basis, up to `count`; and how many of the first `count` by
/// magnitude were complex, and how many real and positive.
fn real_ritz(b: &DMatrix<f64>, count: usize) -> (Pairs, (usize, usize)) {
    let p = b.nrows();
    let mut values: Vec<(f64, f64)> = b
        .complex_eigenvalues()
        .iter()
        .map(|c| (c.re, c.im))
        .collect();
    values.sort_by(|a, b| b.0.hypot(b.1).total_cmp(&a.0.hypot(a.1)));
    let scale = values.first().map_or(0.0, |v| v.0.hypot(v.1));
    let mut out = vec![];
    let (mut complex, mut wrong_sign) = (0, 0);
    for &(re, im) in &values {
        if out.len() == count {
            break;
        }
        let is_complex = im.abs() > 1e-8 * scale;
        if is_complex || re >= 0.0 {
            if re.hypot(im) > 1e-12 * scale {
                if is_complex {
                    complex += 1;
                } else {
                    wrong_sign += 1;
                }
            }
            continue;
        }
        // The vector: the null direction of B - μ I, from its SVD.
        let shifted = b - DMatrix::identity(p, p) * re;
        let svd = shifted.svd(false, true);
        let Some(vt) = svd.v_t else { continue };
        let (mut at, mut smallest) = (0, f64::INFINITY);
        for (i, s) in svd.singular_values.iter().enumerate() {
            if *s < smallest {
                smallest = *s;
                at = i;
            }
        }
        out.push((re, vt.row(at).iter().copied().collect()));
    }
    (out, (complex, wrong_sign))
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// Modified Gram-Schmidt, twice (the basis is near-dependent late in the
/// iteration).
fn orthonormalise(v: &mut [Vec<f64>]) {
    for _ in 0..2 {
        for k in 0..v.len() {
            for j in 0..k {
                let (head, tail) = v.split_at_mut(k);
                let c = dot(&head[j], &tail[0]);
                for (a, b) in tail[0].iter_mut().zip(&head[j]) {
                    *a -= c * b;
                }
            }
            let norm = dot(&v[k], &v[k]).sqrt();
            if norm > 0.0 {
                for a in v[k].iter_mut() {
                    *a /= norm;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A non-symmetric operator with a complex pair of the largest magnitude
    /// (`-3 ± 4i`, 5), then `-2`, `+1.5`, `-1` and smaller ones: the two
    /// largest real negative eigenvalues are found with their vectors (a
    /// residual `|A φ - ν φ|` below 1e-6 for a unit `φ`), the
    /// complex pair is skipped and counted (2), and so is the positive one
    /// (1).
    #[test]
    fn complex_and_positive_ritz_values_are_skipped_and_counted() {
        let n = 16;
        let mut a = DMatrix::<f64>::zeros(n, n);
        a[(0, 0)] = -3.0;
        a[(0, 1)] = -4.0;
        a[(1, 0)] = 4.0;
        a[(1, 1)] = -3.0;
        let diagonal = [-2.0, 1.5, -1.0, 0.5, -0.4, 0.3, -0.2, 0.1];
        for (k, d) in diagonal.iter().enumerate() {
            a[(k + 2, k + 2)] = *d;
        }
        // A coupling above the diagonal: not symmetric, not normal.
        for i in 2..n - 1 {
            a[(i, i + 1)] += 0.05;
        }
        let r = subspace(
            n,
            2,
            |v, out| {
                let y = &a * nalgebra::DVector::from_column_slice(v);
                out.copy_from_slice(y.as_slice());
            },
            |nu| nu,
            1e-12,
            500,
        );
        assert!(r.converged, "{} iterations", r.iterations);
        let values: Vec<f64> = r.pairs.iter().map(|(v, _)| *v).collect();
        assert!((values[0] + 2.0).abs() < 1e-10, "{values:?}");
        assert!((values[1] + 1.0).abs() < 1e-10, "{values:?}");
        assert_eq!((r.complex, r.wrong_sign), (2, 1));
        for (value, phi) in &r.pairs {
            let aphi = &a * nalgebra::DVector::from_column_slice(phi);
            let residual: f64 = aphi
                .iter()
                .zip(phi)
                .map(|(x, p)| (x - value * p).abs())
                .fold(0.0, f64::max);
            // The values settle first: the vector of -2 has a residual of
            // 1.0e-7 when the values' change falls below 1e-12.
            assert!(residual < 1e-6, "{value}: residual {residual}");
        }
    }

    /// A diagonal operator whose action carries a relative round-off of about
    /// 1e-11 (a deterministic jitter): its values cannot settle to 1e-12, and
    /// the iteration stops at the floor it reaches, stating it, with the
    /// values right to that floor. Without the floor rule it runs out of
    /// passes unsettled.
    #[test]
    fn a_jittering_operator_settles_at_its_round_off_floor() {
        let n = 40;
        let diagonal: Vec<f64> = (0..n).map(|i| -1.0 / (1.0 + i as f64)).collect();
        let mut pass = 0u64;
        let r = subspace(
            n,
            3,
            |v, out| {
                pass += 1;
                for i in 0..n {
                    let k = (pass * 2_654_435_761 + i as u64 * 40_503) % 10_007;
                    let jitter = 1e-11 * (k as f64 / 10_007.0 - 0.5);
                    out[i] = diagonal[i] * v[i] * (1.0 + jitter);
                }
            },
            |nu| nu,
            1e-12,
            200,
        );
        assert!(r.converged, "{} iterations", r.iterations);
        assert!(r.iterations < 200, "{} iterations", r.iterations);
        assert!(
            r.settled > 1e-12 && r.settled <= FLOOR_CEILING,
            "settled {:e}",
            r.settled
        );
        for (k, (value, _)) in r.pairs.iter().enumerate() {
            let exact = diagonal[k];
            assert!(
                ((value - exact) / exact).abs() < 1e-9,
                "value {k}: {value} against {exact}"
            );
        }
    }

    /// A transient low (the values nearly meet the tolerance, then a
    /// dominant pair throws them off) is not a floor; five passes of jitter
    /// under the ceiling after their lowest are.
    #[test]
    fn the_floor_needs_two_quiet_windows() {
        let jitter = [
            2e-11, 3e-11, 2.5e-11, 4e-11, 2.1e-11, 3.5e-11, 2.2e-11, 2.9e-11, 2.6e-11,
        ];
        // Nine passes of jitter: not yet two windows.
        assert_eq!(round_off_floor(&jitter), None);
        let mut ten = jitter.to_vec();
        ten.push(2.05e-11);
        assert_eq!(round_off_floor(&ten), Some(4e-11));
        // A new low in the last window: still converging.
        ten.push(1e-11);
        assert_eq!(round_off_floor(&ten), None);
        // A transient low among large changes is no floor.
        let transient = [3e-12, 4e-2, 1e-1, 1e-3, 2e-3, 5e-4, 1e-9, 2e-9, 1e-9, 3e-9];
        assert_eq!(round_off_floor(&transient), None);
        // Linear convergence sets a new low every pass.
        let linear: Vec<f64> = (0..12).map(|k| 1e-9 * 0.7f64.powi(k)).collect();
        assert_eq!(round_off_floor(&linear), None);
    }
}
