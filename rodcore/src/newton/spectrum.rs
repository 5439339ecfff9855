//! The eigenvalues of the scaled Jacobian nearest zero, by subspace iteration
//! on `J⁻¹` with the factors Newton already holds at a converged point.
//!
//! The sign of `det J` sees an odd number of real eigenvalues crossing zero.
//! When a section has `A = B`, the two bending modes are degenerate: a column
//! buckles through a double crossing and `det J` keeps its sign. Measured on the
//! clamped-free column, the two eigenvalues nearest zero are then a complex pair
//! `a ± ib` with `|a| << |b|`, and at the bifurcation `b` passes through zero: the
//! set of eigenvalues looks the same on both sides, so no count of signs can see
//! it. What does change is the compression `H = Vᵀ J⁻¹ V` of `J⁻¹` onto the
//! followed basis, carried continuously along the path: its dominant part, the
//! inverse of the near-zero block, changes sign. The test is therefore the
//! sign of the Frobenius product of `H` at two neighbouring points, in a common
//! basis (the new `H` rotated into the old basis). A smooth approach to a
//! critical point that does not reach it (an imperfect column's knee) keeps it
//! positive.

use nalgebra::SMatrix;

/// How many eigenvalues nearest zero are followed.
pub const MODES: usize = 6;
/// Applications of `J⁻¹` to the basis per point (each is `MODES` triangular
/// solves) once a point has been accepted; until then (the first point a
/// solver follows, from the seed) [`FIRST_APPLICATIONS`]. The basis carries
/// over to the solver's later paths of the same model (other starts, a
/// retry); a new model resets it ([`Spectrum::reset`]). The last
/// application's image is also the Rayleigh-Ritz compression's, and that
/// image orthonormalised is the basis the next point starts from, so the
/// subspace iteration carries on along the path. Two applications do not
/// converge the subspace (the six eigenvalues nearest zero need not be
/// separated from the seventh); what the crossing test needs is the sign of
/// the compression's determinant between neighbouring points, compared in a
/// frame carried along the path, and `cli/tests/column.rs` checks that it
/// sees the perfect column's bifurcation.
pub const APPLICATIONS: usize = 2;
/// Applications at the first point, whose basis is the seed: more than
/// [`APPLICATIONS`], so that the frame later points are compared in starts
/// close to the subspace.
pub const FIRST_APPLICATIONS: usize = 4;

/// Fills `v` with a deterministic, well-spread vector (entries in
/// `[-0.5, 0.5)`) numbered by `column` and `salt`: the same numbers give the
/// same bytes on every run.
pub(super) fn scatter(v: &mut [f64], column: u64, salt: u64) {
    // A hash: the products wrap by design (as a release build computes
    // them; a debug build would trap on the overflow).
    let mut state = 0x9E37_79B9_7F4A_7C15u64
        ^ column
            .wrapping_mul(0xD1B5_4A32_D192_ED03)
            .wrapping_add(salt);
    for x in v {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        *x = (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
    }
}

/// The eigenvalues of `J` nearest zero at one point of the path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NearZero {
    /// Real and imaginary parts, ordered by magnitude.
    pub values: [(f64, f64); MODES],
    /// How many entries of `values` are valid (at most [`MODES`]).
    pub count: usize,
    /// Cosine between this point's compression of `J⁻¹` and the last accepted
    /// point's, in the old basis; negative when eigenvalues passed through zero
    /// in between. `None` at the first point.
    pub alignment: Option<f64>,
}

impl NearZero {
    /// Whether eigenvalues passed through zero since the last accepted point.
    pub fn crossed(&self) -> bool {
        self.alignment.is_some_and(|c| c < 0.0)
    }
}

/// The carried orthonormal basis and its scratch space; allocated once.
pub struct Spectrum {
    n: usize,
    k: usize,
    /// The basis the compression is taken on.
    basis: Vec<f64>,
    image: Vec<f64>,
    /// The orthonormalised last image: where the next point's iteration
    /// starts when this point is accepted.
    next: Vec<f64>,
    seeded: bool,
    /// The last accepted point's basis and compression, to compare against,
    /// and the basis the next point starts from.
    committed: Option<Committed>,
    trial: SMatrix<f64, MODES, MODES>,
}

/// An accepted point of the path.
struct Committed {
    basis: Vec<f64>,
    compression: SMatrix<f64, MODES, MODES>,
    next: Vec<f64>,
}

impl Spectrum {
    /// Scratch for following the eigenvalues nearest zero of an `n` by `n` Jacobian (at
    /// most [`MODES`] of them).
    pub fn new(n: usize) -> Spectrum {
        let k = MODES.min(n);
        Spectrum {
            n,
            k,
            basis: vec![0.0; k * n],
            image: vec![0.0; k * n],
            next: vec![0.0; k * n],
            seeded: false,
            committed: None,
            trial: SMatrix::zeros(),
        }
    }

    /// The order of the Jacobian it follows.
    pub fn unknowns(&self) -> usize {
        self.n
    }

    /// Forgets the followed basis and the accepted point, as [`Spectrum::new`]
    /// starts, keeping the storage: the next [`Spectrum::near_zero`] seeds
    /// its basis afresh.
    pub fn reset(&mut self) {
        self.seeded = false;
        self.committed = None;
        self.trial = SMatrix::zeros();
    }

    /// A deterministic, well-spread start (the same run gives the same bytes).
    fn seed(&mut self, column: usize, salt: u64) {
        let n = self.n;
        scatter(
            &mut self.basis[column * n..(column + 1) * n],
            column as u64 + 1,
            salt,
        );
    }

    /// Modified Gram-Schmidt, twice; a column that collapses is re-seeded.
    fn orthonormalise(&mut self) {
        let n = self.n;
        for j in 0..self.k {
            for attempt in 0..3u64 {
                for _pass in 0..2 {
                    for i in 0..j {
                        let (done, rest) = self.basis.split_at_mut(j * n);
                        let vi = &done[i * n..(i + 1) * n];
                        let vj = &mut rest[..n];
                        let d: f64 = vi.iter().zip(vj.iter()).map(|(a, b)| a * b).sum();
                        vj.iter_mut().zip(vi).for_each(|(b, a)| *b -= d * a);
                    }
                }
                let vj = &mut self.basis[j * n..(j + 1) * n];
                let norm = vj.iter().map(|v| v * v).sum::<f64>().sqrt();
                if norm.is_finite() && norm > 1e-200 {
                    vj.iter_mut().for_each(|v| *v /= norm);
                    break;
                }
                self.seed(j, attempt + 1);
            }
        }
    }

    /// The eigenvalues nearest zero of the matrix whose inverse `solve` applies
    /// in place. `None` when the iteration produced a non-finite value.
    pub fn near_zero(&mut self, mut solve: impl FnMut(&mut [f64])) -> Option<NearZero> {
        let (n, k) = (self.n, self.k);
        if !self.seeded {
            for j in 0..k {
                self.seed(j, 0);
            }
            self.seeded = true;
        }
        // Start from the accepted point's carried basis, so that a rejected
        // trial point does not move the frame the next comparison is made in.
        let applications = match &self.committed {
            Some(c) => {
                self.basis.copy_from_slice(&c.next);
                APPLICATIONS
            }
            None => FIRST_APPLICATIONS,
        };
        self.orthonormalise();
        for application in 0..applications {
            if application > 0 {
                // One sweep: the last image, orthonormalised, is the basis.
                self.basis.copy_from_slice(&self.image);
                self.orthonormalise();
            }
            self.image.copy_from_slice(&self.basis);
            for j in 0..k {
                solve(&mut self.image[j * n..(j + 1) * n]);
            }
        }
        // Rayleigh-Ritz on J⁻¹: H = Vᵀ J⁻¹ V; the eigenvalues of J nearest zero
        // are the reciprocals of H's largest.
        let mut h = SMatrix::<f64, MODES, MODES>::identity();
        for i in 0..k {
            for j in 0..k {
                let vi = &self.basis[i * n..(i + 1) * n];
                let wj = &self.image[j * n..(j + 1) * n];
                h[(i, j)] = vi.iter().zip(wj).map(|(a, b)| a * b).sum();
            }
        }
        if h.iter().any(|v| !v.is_finite()) {
            self.seeded = false;
            return None;
        }
        self.trial = h;
        // The next point's start: this point's image, orthonormalised (the
        // basis itself is kept, it is the frame of `h`).
        std::mem::swap(&mut self.basis, &mut self.next);
        self.basis.copy_from_slice(&self.image);
        self.orthonormalise();
        std::mem::swap(&mut self.basis, &mut self.next);
        let alignment = self.committed.as_ref().map(|c| {
            let (old, h_old) = (&c.basis, &c.compression);
            // T = V_oldᵀ V_new; the new compression in the old basis is T H Tᵀ.
            let mut t = SMatrix::<f64, MODES, MODES>::zeros();
            for i in 0..k {
                for j in 0..k {
                    let vi = &old[i * n..(i + 1) * n];
                    let vj = &self.basis[j * n..(j + 1) * n];
                    t[(i, j)] = vi.iter().zip(vj).map(|(a, b)| a * b).sum();
                }
            }
            let rotated = t * h * t.transpose();
            let dot = h_old.component_mul(&rotated).sum();
            dot / (h_old.norm() * rotated.norm()).max(1e-300)
        });
        let nu = h.complex_eigenvalues();
        let mut values = [(f64::INFINITY, 0.0); MODES];
        let mut m = 0;
        for z in nu.iter().take(k) {
            // Padding rows of H (k < MODES) are the identity: skip none, since
            // k = MODES whenever n >= 6, which every assembled model has.
            let d = z.re * z.re + z.im * z.im;
            if d > 0.0 && d.is_finite() {
                values[m] = (z.re / d, -z.im / d);
                m += 1;
            }
        }
        values[..m].sort_by(|a, b| {
            let (ma, mb) = (a.0.hypot(a.1), b.0.hypot(b.1));
            ma.total_cmp(&mb)
        });
        Some(NearZero {
            values,
            count: m,
            alignment,
        })
    }

    /// Makes the last computed point the one later points are compared with
    /// (call when the continuation accepts it).
    pub fn commit(&mut self) {
        match &mut self.committed {
            Some(c) => {
                c.basis.copy_from_slice(&self.basis);
                c.compression = self.trial;
                c.next.copy_from_slice(&self.next);
            }
            None => {
                self.committed = Some(Committed {
                    basis: self.basis.clone(),
                    compression: self.trial,
                    next: self.next.clone(),
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `J` = a 2x2 block `[[a, -b], [b, a]]` (eigenvalues `a ± ib`, the shape
    /// measured for a column with `A = B`) beside a diagonal of values far from
    /// zero; `solve` applies `J⁻¹`.
    fn point(spectrum: &mut Spectrum, a: f64, b: f64) -> NearZero {
        let far = [2.0, -3.0, 5.0, 7.0, -11.0, 13.0, 17.0, -19.0];
        spectrum
            .near_zero(|v| {
                let det = a * a + b * b;
                let (x, y) = (v[0], v[1]);
                v[0] = (a * x + b * y) / det;
                v[1] = (-b * x + a * y) / det;
                for (vi, d) in v[2..].iter_mut().zip(far) {
                    *vi /= d;
                }
            })
            .unwrap()
    }

    /// A reset follower is a new one: the same estimates, bit for bit, after
    /// a followed and committed point (which a live solver given a new model
    /// must not carry into the new model's path).
    #[test]
    fn a_reset_follower_starts_as_a_new_one() {
        let mut fresh = Spectrum::new(10);
        let first = point(&mut fresh, 2e-3, 0.04);
        let mut used = Spectrum::new(10);
        point(&mut used, -1e-3, 0.05);
        used.commit();
        let carried = point(&mut used, 2e-3, 0.04);
        assert_ne!(carried, first, "the carried basis changes the estimate");
        used.reset();
        assert_eq!(point(&mut used, 2e-3, 0.04), first);
    }

    #[test]
    fn a_pair_passing_through_zero_flips_the_compression() {
        let mut s = Spectrum::new(10);
        point(&mut s, -1e-3, 0.05);
        s.commit();
        // Approaching zero without reaching it: no crossing.
        let near = point(&mut s, -1e-3, 0.01);
        assert!(!near.crossed(), "{near:?}");
        // The nearest eigenvalues are the pair, whatever the sign of b.
        let (re, im) = near.values[0];
        assert!((re + 1e-3).abs() < 1e-9 && (im.abs() - 0.01).abs() < 1e-9);
        s.commit();
        // b through zero: the same eigenvalue set, but a crossing.
        let past = point(&mut s, -1e-3, -0.02);
        assert!(past.crossed(), "{past:?}");
        // ...and the sign of the real part, which a count would read, did not change.
        assert!(past.values[0].0 < 0.0 && near.values[0].0 < 0.0);
    }

    #[test]
    fn a_real_eigenvalue_through_zero_is_seen_too() {
        let mut s = Spectrum::new(10);
        point(&mut s, 0.02, 0.0);
        s.commit();
        assert!(!point(&mut s, 0.01, 0.0).crossed());
        s.commit();
        assert!(point(&mut s, -0.01, 0.0).crossed());
    }
}
