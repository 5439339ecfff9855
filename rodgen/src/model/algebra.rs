//! Small vector and quaternion algebra over expression handles.

use crate::expr::{Ex, c};

pub type V3 = [Ex; 3];
/// A quaternion, scalar first.
pub type Quat = [Ex; 4];
pub type M3 = [[Ex; 3]; 3];

pub fn dot<const N: usize>(a: [Ex; N], b: [Ex; N]) -> Ex {
    let mut s = a[0] * b[0];
    for i in 1..N {
        s = s + a[i] * b[i];
    }
    s
}

pub fn add<const N: usize>(a: [Ex; N], b: [Ex; N]) -> [Ex; N] {
    std::array::from_fn(|i| a[i] + b[i])
}

pub fn sub<const N: usize>(a: [Ex; N], b: [Ex; N]) -> [Ex; N] {
    std::array::from_fn(|i| a[i] - b[i])
}

pub fn scale<const N: usize>(s: Ex, a: [Ex; N]) -> [Ex; N] {
    a.map(|x| s * x)
}

/// `(a + b) / 2`.
pub fn mean<const N: usize>(a: [Ex; N], b: [Ex; N]) -> [Ex; N] {
    std::array::from_fn(|i| 0.5 * (a[i] + b[i]))
}

pub fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn zero<const N: usize>() -> [Ex; N] {
    [c(0.0); N]
}

/// `A(q)`: the polynomial rotation matrix, body to inertial, exact for `|q| = 1`.
pub fn rot(q: Quat) -> M3 {
    let [q1, q2, q3, q4] = q;
    let (s11, s22, s33, s44) = (q1 * q1, q2 * q2, q3 * q3, q4 * q4);
    [
        [
            s11 + s22 - s33 - s44,
            2.0 * (q2 * q3 - q1 * q4),
            2.0 * (q2 * q4 + q1 * q3),
        ],
        [
            2.0 * (q2 * q3 + q1 * q4),
            s11 - s22 + s33 - s44,
            2.0 * (q3 * q4 - q1 * q2),
        ],
        [
            2.0 * (q2 * q4 - q1 * q3),
            2.0 * (q3 * q4 + q1 * q2),
            s11 - s22 - s33 + s44,
        ],
    ]
}

/// Column `k` of a matrix (the body axis `d_{k+1}` of a rotation).
pub fn col(m: M3, k: usize) -> V3 {
    [m[0][k], m[1][k], m[2][k]]
}

pub fn mat_vec(m: M3, v: V3) -> V3 {
    std::array::from_fn(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

/// `mᵀ v`.
pub fn mat_t_vec(m: M3, v: V3) -> V3 {
    std::array::from_fn(|i| m[0][i] * v[0] + m[1][i] * v[1] + m[2][i] * v[2])
}

/// Body curvature-twist `w = 2 G(q) Q`.
pub fn curvature(q: Quat, dq: Quat) -> V3 {
    let [q1, q2, q3, q4] = q;
    let g = [[-q2, q1, q4, -q3], [-q3, -q4, q1, q2], [-q4, q3, -q2, q1]];
    g.map(|row| 2.0 * dot(row, dq))
}

/// Quaternion product.
pub fn qmul(a: Quat, b: Quat) -> Quat {
    let (a0, av) = (a[0], [a[1], a[2], a[3]]);
    let (b0, bv) = (b[0], [b[1], b[2], b[3]]);
    let x = cross(av, bv);
    [
        a0 * b0 - dot(av, bv),
        a0 * bv[0] + b0 * av[0] + x[0],
        a0 * bv[1] + b0 * av[1] + x[1],
        a0 * bv[2] + b0 * av[2] + x[2],
    ]
}

pub fn conj(q: Quat) -> Quat {
    [q[0], -q[1], -q[2], -q[3]]
}

pub fn v3(s: &[Ex]) -> V3 {
    [s[0], s[1], s[2]]
}

pub fn quat(s: &[Ex]) -> Quat {
    [s[0], s[1], s[2], s[3]]
}
