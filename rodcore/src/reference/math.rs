//! Small generic vector and quaternion helpers on plain arrays.
//!
//! Written out by hand from the conventions of `docs/discretisation.md` (scalar-first
//! quaternions, the polynomial `A(q)`, the `G(q)` matrix) so that the reference shares
//! no code with the symbolic model in `rodgen`.

use num_dual::DualNum;

/// A 3-vector of (possibly dual) numbers.
pub type V3<D> = [D; 3];
/// A quaternion `(q1, q2, q3, q4)`, scalar first.
pub type Q4<D> = [D; 4];

/// A parameter (plain `f64`, never differentiated) as a constant of the arithmetic.
#[inline(always)]
pub fn c<D: DualNum<Primitive = f64> + Copy>(v: f64) -> D {
    D::from(v)
}

#[inline(always)]
pub fn zero<D: DualNum<Primitive = f64> + Copy>() -> D {
    D::zero()
}

#[inline(always)]
pub fn zero3<D: DualNum<Primitive = f64> + Copy>() -> V3<D> {
    [D::zero(); 3]
}

/// Reads three unknowns (or parameters lifted to constants) starting at `i`.
#[inline(always)]
pub fn v3<D: Copy>(x: &[D], i: usize) -> V3<D> {
    [x[i], x[i + 1], x[i + 2]]
}

#[inline(always)]
pub fn q4<D: Copy>(x: &[D], i: usize) -> Q4<D> {
    [x[i], x[i + 1], x[i + 2], x[i + 3]]
}

/// Three parameters as constants.
#[inline(always)]
pub fn p3<D: DualNum<Primitive = f64> + Copy>(p: &[f64], i: usize) -> V3<D> {
    [c(p[i]), c(p[i + 1]), c(p[i + 2])]
}

#[inline(always)]
pub fn p4<D: DualNum<Primitive = f64> + Copy>(p: &[f64], i: usize) -> Q4<D> {
    [c(p[i]), c(p[i + 1]), c(p[i + 2]), c(p[i + 3])]
}

#[inline(always)]
pub fn add3<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, b: V3<D>) -> V3<D> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
pub fn sub3<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, b: V3<D>) -> V3<D> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
pub fn scale3<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, s: D) -> V3<D> {
    [a[0] * s, a[1] * s, a[2] * s]
}

#[inline(always)]
pub fn scale3f<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, s: f64) -> V3<D> {
    [a[0] * s, a[1] * s, a[2] * s]
}

#[inline(always)]
pub fn dot3<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, b: V3<D>) -> D {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub fn cross3<D: DualNum<Primitive = f64> + Copy>(a: V3<D>, b: V3<D>) -> V3<D> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
pub fn add4<D: DualNum<Primitive = f64> + Copy>(a: Q4<D>, b: Q4<D>) -> Q4<D> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2], a[3] + b[3]]
}

#[inline(always)]
pub fn sub4<D: DualNum<Primitive = f64> + Copy>(a: Q4<D>, b: Q4<D>) -> Q4<D> {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2], a[3] - b[3]]
}

#[inline(always)]
pub fn scale4f<D: DualNum<Primitive = f64> + Copy>(a: Q4<D>, s: f64) -> Q4<D> {
    [a[0] * s, a[1] * s, a[2] * s, a[3] * s]
}

#[inline(always)]
pub fn dot4<D: DualNum<Primitive = f64> + Copy>(a: Q4<D>, b: Q4<D>) -> D {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3]
}

/// `(a0, a) ⊗ (b0, b) = (a0 b0 - a·b, a0 b + b0 a + a × b)`.
#[inline(always)]
pub fn qmul<D: DualNum<Primitive = f64> + Copy>(a: Q4<D>, b: Q4<D>) -> Q4<D> {
    let av = [a[1], a[2], a[3]];
    let bv = [b[1], b[2], b[3]];
    let x = cross3(av, bv);
    [
        a[0] * b[0] - dot3(av, bv),
        a[0] * b[1] + b[0] * a[1] + x[0],
        a[0] * b[2] + b[0] * a[2] + x[1],
        a[0] * b[3] + b[0] * a[3] + x[2],
    ]
}

#[inline(always)]
pub fn conj<D: DualNum<Primitive = f64> + Copy>(q: Q4<D>) -> Q4<D> {
    [q[0], -q[1], -q[2], -q[3]]
}

/// The polynomial rotation matrix `A(q)`, rows of inertial components.
#[inline(always)]
pub fn rot<D: DualNum<Primitive = f64> + Copy>(q: Q4<D>) -> [V3<D>; 3] {
    let [q1, q2, q3, q4] = q;
    let (s1, s2, s3, s4) = (q1 * q1, q2 * q2, q3 * q3, q4 * q4);
    [
        [
            s1 + s2 - s3 - s4,
            (q2 * q3 - q1 * q4) * 2.0,
            (q2 * q4 + q1 * q3) * 2.0,
        ],
        [
            (q2 * q3 + q1 * q4) * 2.0,
            s1 - s2 + s3 - s4,
            (q3 * q4 - q1 * q2) * 2.0,
        ],
        [
            (q2 * q4 - q1 * q3) * 2.0,
            (q3 * q4 + q1 * q2) * 2.0,
            s1 - s2 - s3 + s4,
        ],
    ]
}

/// The third column of `A(q)` (the tangent, unnormalised).
#[inline(always)]
pub fn d3<D: DualNum<Primitive = f64> + Copy>(q: Q4<D>) -> V3<D> {
    let [q1, q2, q3, q4] = q;
    [
        (q2 * q4 + q1 * q3) * 2.0,
        (q3 * q4 - q1 * q2) * 2.0,
        q1 * q1 - q2 * q2 - q3 * q3 + q4 * q4,
    ]
}

/// `M v`.
#[inline(always)]
pub fn mat_vec<D: DualNum<Primitive = f64> + Copy>(m: [V3<D>; 3], v: V3<D>) -> V3<D> {
    [dot3(m[0], v), dot3(m[1], v), dot3(m[2], v)]
}

/// `Mᵀ v`.
#[inline(always)]
pub fn mat_t_vec<D: DualNum<Primitive = f64> + Copy>(m: [V3<D>; 3], v: V3<D>) -> V3<D> {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

/// `G(q) Q` with `G = [[-q2, q1, q4, -q3], [-q3, -q4, q1, q2], [-q4, q3, -q2, q1]]`.
#[inline(always)]
pub fn g_mul<D: DualNum<Primitive = f64> + Copy>(q: Q4<D>, dq: Q4<D>) -> V3<D> {
    let [q1, q2, q3, q4] = q;
    let [p1, p2, p3, p4] = dq;
    [
        -q2 * p1 + q1 * p2 + q4 * p3 - q3 * p4,
        -q3 * p1 - q4 * p2 + q1 * p3 + q2 * p4,
        -q4 * p1 + q3 * p2 - q2 * p3 + q1 * p4,
    ]
}

/// `K v` with `K = diag(k)`; the stiffnesses are parameters.
#[inline(always)]
pub fn diag_mul<D: DualNum<Primitive = f64> + Copy>(k: [f64; 3], v: V3<D>) -> V3<D> {
    [v[0] * k[0], v[1] * k[1], v[2] * k[2]]
}

/// The body moment `K 2G(q)Q` (without intrinsic curvature, which is an effect).
#[inline(always)]
pub fn body_moment<D: DualNum<Primitive = f64> + Copy>(k: [f64; 3], q: Q4<D>, dq: Q4<D>) -> V3<D> {
    diag_mul(k, scale3f(g_mul(q, dq), 2.0))
}

/// The inertial moment `A(q) K 2G(q)Q`.
#[inline(always)]
pub fn inertial_moment<D: DualNum<Primitive = f64> + Copy>(
    k: [f64; 3],
    q: Q4<D>,
    dq: Q4<D>,
) -> V3<D> {
    mat_vec(rot(q), body_moment(k, q, dq))
}

/// Coefficients `(-1)^j / (2j + 1)`, `j = 0..=8`, of the series of
/// `atan(sqrt t) / sqrt t` (`docs/discretisation.md`, "The rotation vector").
const ATAN_SERIES: [f64; 9] = [
    1.0,
    -1.0 / 3.0,
    1.0 / 5.0,
    -1.0 / 7.0,
    1.0 / 9.0,
    -1.0 / 11.0,
    1.0 / 13.0,
    -1.0 / 15.0,
    1.0 / 17.0,
];

/// Below this `t = σ / w²` the series form of `g` is used (the doc's threshold).
pub const SERIES_THRESHOLD: f64 = 1e-2;

/// `g(σ, w) = atan2(sqrt σ, w) / sqrt σ` by its series in `t = σ / w²` (`w > 0`).
///
/// Evaluated as a polynomial in the dual arithmetic, so its derivatives are the
/// series of the derivatives the doc prescribes, and no `sqrt(0)` (whose derivative
/// is infinite) is ever formed at `σ = 0`.
#[inline(always)]
pub fn g_series<D: DualNum<Primitive = f64> + Copy>(sigma: D, w: D) -> D {
    let wi = w.recip();
    let t = sigma * wi * wi;
    let mut acc: D = c(ATAN_SERIES[8]);
    for &cj in ATAN_SERIES[..8].iter().rev() {
        acc = acc * t + cj;
    }
    acc * wi
}

/// `g(σ, w)` in closed form (`σ > 0`, `w >= 0`).
///
/// num-dual's `atan2` differentiates `atan(y / x)`, which is `NaN` at `x = 0` (a
/// half-turn); the quotient is therefore taken with the larger of the two as the
/// denominator, which is regular for every `σ > 0`.
#[inline(always)]
pub fn g_exact<D: DualNum<Primitive = f64> + Copy>(sigma: D, w: D) -> D {
    let y = sigma.sqrt();
    let angle = if w.re() >= y.re() {
        (y / w).atan()
    } else {
        -(w / y).atan() + std::f64::consts::FRAC_PI_2
    };
    angle / y
}

/// The rotation vector `phi` and the vector part `u` of `p = q ⊗ conj(qr)`.
///
/// `phi = 2 sgn(w) g(σ, |w|) u` (`docs/discretisation.md`): `sgn` is taken on the
/// real part with `sgn(0) = +1`, so `q` and `-q` give the same `phi`. `p = 0` (only
/// possible for `q = 0`, which is not an attitude) returns `phi = 0` rather than NaN.
#[inline(always)]
pub fn rotation_vector<D: DualNum<Primitive = f64> + Copy>(q: Q4<D>, qr: Q4<D>) -> (V3<D>, V3<D>) {
    let p = qmul(q, conj(qr));
    let u = [p[1], p[2], p[3]];
    let sign = if p[0].re() >= 0.0 { 1.0 } else { -1.0 };
    let w = p[0] * sign;
    let sigma = dot3(u, u);
    let (s, wr) = (sigma.re(), w.re());
    let g = if wr > 0.0 && s < SERIES_THRESHOLD * wr * wr {
        g_series(sigma, w)
    } else if s > 0.0 {
        g_exact(sigma, w)
    } else {
        return (zero3(), u);
    };
    (scale3(u, g * (2.0 * sign)), u)
}
