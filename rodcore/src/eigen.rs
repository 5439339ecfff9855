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
    /// Whether every reported value settled to the tolerance, relative,
    /// between the last two iterations.
    pub converged: bool,
    /// Ritz values with an imaginary part, skipped.
    pub complex: usize,
    /// Real Ritz values of the wrong sign (positive), skipped.
    pub wrong_sign: usize,
}

/// The `count` largest real negative eigenvalues of the `n × n` operator
/// `apply` (`out = A v`) and their vectors, by subspace iteration on
/// `2 count + 8` vectors (at most `n`) from a fixed start: deterministic,
/// with every unknown present. It stops when `reported` of every kept Ritz
/// value (the quantity the caller reports: a frequency, a multiplier)
/// changes by at most `tolerance` relative between two iterations, at least
/// one value kept, or after `max_iterations` (then `converged` is false).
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
        if !values.is_empty()
            && values.len() == last.len()
            && values
                .iter()
                .zip(&last)
                .all(|(a, b)| (a - b).abs() <= tolerance * a.abs())
        {
            converged = true;
            break;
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
}
