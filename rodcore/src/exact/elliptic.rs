//! Elliptic integrals and Jacobi elliptic functions, written for the exact
//! solutions (no external special-function crate).
//!
//! - Carlson's symmetric integrals `RF` and `RD` by the duplication theorem
//!   (Carlson 1995, as in Numerical Recipes `rf`/`rd`): truncation error scales
//!   like the sixth power of the stopping tolerance, below 1e-15 here.
//! - Legendre's incomplete integrals `F(φ, k)`, `E(φ, k)` from `RF`, `RD`, with
//!   the complementary modulus `k'` carried separately so that `1 - k² sin² φ`
//!   keeps its digits when `k → 1` (a cantilever near its limiting tip angle).
//! - Jacobi `am`, `sn`, `cn`, `dn` by the descending Landen (AGM) scheme
//!   (Abramowitz & Stegun 16.4), polished by Newton on `F(am u) = u`.

/// A modulus `k` with its complement `k' = sqrt(1 - k²)`, both kept exactly as
/// given: `k'` near zero is the case that matters and must not come out of `1 - k²`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Modulus {
    /// The modulus `k`.
    pub k: f64,
    /// The complementary modulus `k' = sqrt(1 - k²)`.
    pub kc: f64,
}

impl Modulus {
    /// From `k` in `[0, 1)`.
    pub fn from_k(k: f64) -> Modulus {
        Modulus {
            k,
            kc: ((1.0 - k) * (1.0 + k)).sqrt(),
        }
    }

    /// From the complement `k'` in `(0, 1]`.
    pub fn from_complement(kc: f64) -> Modulus {
        Modulus {
            k: ((1.0 - kc) * (1.0 + kc)).sqrt(),
            kc,
        }
    }

    /// `Δ² = 1 - k² sin² φ`, written as `cos² φ + k'² sin² φ` (no cancellation).
    pub fn delta2(self, phi: f64) -> f64 {
        let (s, c) = phi.sin_cos();
        c * c + self.kc * self.kc * s * s
    }
}

/// Carlson's `RF(x, y, z) = (1/2) ∫₀^∞ dt / sqrt((t+x)(t+y)(t+z))`, `x, y, z ≥ 0`,
/// at most one of them zero.
pub fn carlson_rf(x: f64, y: f64, z: f64) -> f64 {
    const TOL: f64 = 0.0008;
    let (mut x, mut y, mut z) = (x, y, z);
    loop {
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lambda = sx * (sy + sz) + sy * sz;
        x = 0.25 * (x + lambda);
        y = 0.25 * (y + lambda);
        z = 0.25 * (z + lambda);
        let ave = (x + y + z) / 3.0;
        let (dx, dy, dz) = ((ave - x) / ave, (ave - y) / ave, (ave - z) / ave);
        if dx.abs().max(dy.abs()).max(dz.abs()) <= TOL {
            let e2 = dx * dy - dz * dz;
            let e3 = dx * dy * dz;
            return (1.0 + (e2 / 24.0 - 0.1 - 3.0 / 44.0 * e3) * e2 + e3 / 14.0) / ave.sqrt();
        }
    }
}

/// Carlson's `RD(x, y, z) = (3/2) ∫₀^∞ dt / ((t+z) sqrt((t+x)(t+y)(t+z)))`,
/// `x, y ≥ 0` (not both zero), `z > 0`.
pub fn carlson_rd(x: f64, y: f64, z: f64) -> f64 {
    const TOL: f64 = 0.0005;
    const C1: f64 = 3.0 / 14.0;
    const C2: f64 = 1.0 / 6.0;
    const C3: f64 = 9.0 / 22.0;
    const C4: f64 = 3.0 / 26.0;
    const C5: f64 = 0.25 * C3;
    const C6: f64 = 1.5 * C4;
    let (mut x, mut y, mut z) = (x, y, z);
    let (mut sum, mut fac) = (0.0, 1.0);
    loop {
        let (sx, sy, sz) = (x.sqrt(), y.sqrt(), z.sqrt());
        let lambda = sx * (sy + sz) + sy * sz;
        sum += fac / (sz * (z + lambda));
        fac *= 0.25;
        x = 0.25 * (x + lambda);
        y = 0.25 * (y + lambda);
        z = 0.25 * (z + lambda);
        let ave = 0.2 * (x + y + 3.0 * z);
        let (dx, dy, dz) = ((ave - x) / ave, (ave - y) / ave, (ave - z) / ave);
        if dx.abs().max(dy.abs()).max(dz.abs()) <= TOL {
            let ea = dx * dy;
            let eb = dz * dz;
            let ec = ea - eb;
            let ed = ea - 6.0 * eb;
            let ee = ed + ec + ec;
            return 3.0 * sum
                + fac
                    * (1.0
                        + ed * (-C1 + C5 * ed - C6 * dz * ee)
                        + dz * (C2 * ee + dz * (-C3 * ec + dz * C4 * ea)))
                    / (ave * ave.sqrt());
        }
    }
}

/// `φ = j π + r` with `|r| <= π/2`: the integrals are odd in `r` and grow by
/// twice the complete integral per half period.
fn reduce(phi: f64) -> (f64, f64) {
    let j = (phi / std::f64::consts::PI).round();
    (j, phi - j * std::f64::consts::PI)
}

/// Complete integral of the first kind `K(k) = F(π/2, k)`.
pub fn complete_first(m: Modulus) -> f64 {
    carlson_rf(0.0, m.kc * m.kc, 1.0)
}

/// Complete integral of the second kind `E(k) = E(π/2, k)`.
pub fn complete_second(m: Modulus) -> f64 {
    let kc2 = m.kc * m.kc;
    carlson_rf(0.0, kc2, 1.0) - m.k * m.k / 3.0 * carlson_rd(0.0, kc2, 1.0)
}

/// Incomplete integral of the first kind `F(φ, k) = ∫₀^φ dθ / sqrt(1 - k² sin² θ)`.
pub fn first_kind(phi: f64, m: Modulus) -> f64 {
    let (j, r) = reduce(phi);
    let (s, c) = r.sin_cos();
    let part = s * carlson_rf(c * c, m.delta2(r), 1.0);
    part + 2.0 * j * complete_first(m)
}

/// Incomplete integral of the second kind `E(φ, k) = ∫₀^φ sqrt(1 - k² sin² θ) dθ`.
pub fn second_kind(phi: f64, m: Modulus) -> f64 {
    let (j, r) = reduce(phi);
    let (s, c) = r.sin_cos();
    let d2 = m.delta2(r);
    let part =
        s * carlson_rf(c * c, d2, 1.0) - m.k * m.k / 3.0 * s * s * s * carlson_rd(c * c, d2, 1.0);
    part + 2.0 * j * complete_second(m)
}

/// Jacobi elliptic functions of argument `u` and modulus `k`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Jacobi {
    /// Amplitude `am u = φ` with `F(φ, k) = u`.
    pub am: f64,
    /// `sn u = sin φ`.
    pub sn: f64,
    /// `cn u = cos φ`.
    pub cn: f64,
    /// `dn u = sqrt(1 - k² sin² φ)`.
    pub dn: f64,
}

/// `am`, `sn`, `cn`, `dn` of `u` for `0 <= k < 1`.
pub fn jacobi(u: f64, m: Modulus) -> Jacobi {
    let mut phi = if m.k == 0.0 {
        u
    } else {
        // Descending Landen: a₀ = 1, b₀ = k', c₀ = k.
        let mut a = vec![1.0f64];
        let mut c = vec![m.k];
        let mut b = m.kc;
        while c.len() < 64 && c[c.len() - 1].abs() > 1e-16 * a[a.len() - 1] {
            let an = a[a.len() - 1];
            let next = 0.5 * (an + b);
            c.push(0.5 * (an - b));
            b = (an * b).sqrt();
            a.push(next);
        }
        let n = a.len() - 1;
        let mut phi = 2f64.powi(n as i32) * a[n] * u;
        for i in (1..=n).rev() {
            phi = 0.5 * (phi + (c[i] / a[i] * phi.sin()).asin());
        }
        phi
    };
    // Newton on F(φ) = u (F'(φ) = 1/Δ): the backward Landen recursion loses
    // digits through asin near ±1 when k → 1.
    if m.k != 0.0 {
        for _ in 0..3 {
            let f = first_kind(phi, m) - u;
            phi -= f * m.delta2(phi).sqrt();
        }
    }
    let (sn, cn) = phi.sin_cos();
    Jacobi {
        am: phi,
        sn,
        cn,
        dn: m.delta2(phi).sqrt(),
    }
}

/// Arithmetic-geometric mean, for an independent check of `K`: `K = π / (2 AGM(1, k'))`.
pub fn agm(a: f64, b: f64) -> f64 {
    let (mut a, mut b) = (a, b);
    for _ in 0..64 {
        if (a - b).abs() <= 1e-16 * a {
            break;
        }
        let next = 0.5 * (a + b);
        b = (a * b).sqrt();
        a = next;
    }
    a
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2 as HALF_PI;

    #[test]
    fn complete_integrals_match_tabulated_values_and_agm() {
        // A&S Table 17.1 at m = k² = 0.5.
        let m = Modulus::from_k(0.5f64.sqrt());
        assert!((complete_first(m) - 1.854_074_677_301_372).abs() < 1e-14);
        assert!((complete_second(m) - 1.350_643_881_047_675_5).abs() < 1e-14);
        for k in [0.0, 0.1, 0.5, 0.9, 0.999, 0.999_999] {
            let m = Modulus::from_k(k);
            let kk = HALF_PI / agm(1.0, m.kc);
            assert!((complete_first(m) - kk).abs() < 1e-13 * kk, "k = {k}");
        }
    }

    #[test]
    fn legendre_relation_holds() {
        for k in [0.05, 0.3, 0.7, 0.95, 0.9999] {
            let m = Modulus::from_k(k);
            let mc = Modulus { k: m.kc, kc: m.k };
            let (kk, ee, kp, ep) = (
                complete_first(m),
                complete_second(m),
                complete_first(mc),
                complete_second(mc),
            );
            let lhs = ee * kp + ep * kk - kk * kp;
            assert!((lhs - HALF_PI).abs() < 1e-13, "k = {k}: {lhs}");
        }
    }

    #[test]
    fn incomplete_integrals_match_simpson_quadrature() {
        for k in [0.2, 0.8, 0.99] {
            let m = Modulus::from_k(k);
            for phi in [0.3, 1.2, 2.5, -0.7, 4.0] {
                let n = 20_000;
                let h = phi / n as f64;
                let (mut f, mut e) = (0.0, 0.0);
                for i in 0..=n {
                    let w = if i == 0 || i == n {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    let d = m.delta2(i as f64 * h).sqrt();
                    f += w / d;
                    e += w * d;
                }
                f *= h / 3.0;
                e *= h / 3.0;
                assert!((first_kind(phi, m) - f).abs() < 1e-12, "F k {k} phi {phi}");
                assert!((second_kind(phi, m) - e).abs() < 1e-12, "E k {k} phi {phi}");
            }
        }
    }

    #[test]
    fn jacobi_functions_invert_f_and_satisfy_identities() {
        for k in [0.0, 0.3, 0.9, 0.999_999] {
            let m = Modulus::from_k(k);
            for u in [0.0, 0.4, 1.3, 2.9, -1.1] {
                let j = jacobi(u, m);
                assert!((first_kind(j.am, m) - u).abs() < 1e-13, "k {k} u {u}");
                assert!((j.sn * j.sn + j.cn * j.cn - 1.0).abs() < 1e-15);
                assert!((j.dn * j.dn + k * k * j.sn * j.sn - 1.0).abs() < 1e-14);
                // d sn / du = cn dn.
                let h = 1e-5;
                let d = (jacobi(u + h, m).sn - jacobi(u - h, m).sn) / (2.0 * h);
                assert!((d - j.cn * j.dn).abs() < 1e-9, "k {k} u {u}");
            }
        }
        // k → 0: sn = sin; k → 1: sn = tanh.
        let u = 0.8f64;
        assert!((jacobi(u, Modulus::from_k(0.0)).sn - u.sin()).abs() < 1e-15);
        let near_one = Modulus::from_complement(1e-9);
        assert!((jacobi(u, near_one).sn - u.tanh()).abs() < 1e-12);
    }
}
