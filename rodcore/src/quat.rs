//! Unit quaternions `q = (w, x, y, z)`, scalar first, mapping body to inertial
//! axes (`docs/theory.md` section 2). Small helpers shared by the start states, the
//! results and the checks; the num-dual reference keeps its own generic copy on
//! purpose, so that it stays independent.

/// Hamilton product `a ⊗ b`.
pub fn mul(a: [f64; 4], b: [f64; 4]) -> [f64; 4] {
    [
        a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3],
        a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
        a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1],
        a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0],
    ]
}

/// The conjugate `(w, -x, -y, -z)`.
pub fn conj(q: [f64; 4]) -> [f64; 4] {
    [q[0], -q[1], -q[2], -q[3]]
}

/// `q / |q|`.
pub fn normalised(q: [f64; 4]) -> [f64; 4] {
    let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    q.map(|v| v / n)
}

/// Spherical linear interpolation from unit `a` (`t = 0`) to unit `b` (`t = 1`),
/// along the shorter arc (`a` and `-a` are one attitude). Smooth in `t`; near
/// `a = ±b` it falls back to the normalised chord, which is then as accurate.
pub fn slerp(a: [f64; 4], b: [f64; 4], t: f64) -> [f64; 4] {
    let mut d: f64 = (0..4).map(|i| a[i] * b[i]).sum();
    let a = if d < 0.0 {
        d = -d;
        a.map(|v| -v)
    } else {
        a
    };
    if d > 1.0 - 1e-12 {
        return normalised(std::array::from_fn(|i| a[i] + t * (b[i] - a[i])));
    }
    let theta = d.min(1.0).acos();
    let s = theta.sin();
    let (wa, wb) = (((1.0 - t) * theta).sin() / s, (t * theta).sin() / s);
    std::array::from_fn(|i| wa * a[i] + wb * b[i])
}

/// Rotation of `angle` (rad) about the unit `axis`.
pub fn axis_angle(axis: [f64; 3], angle: f64) -> [f64; 4] {
    let (s, c) = (0.5 * angle).sin_cos();
    [c, s * axis[0], s * axis[1], s * axis[2]]
}

/// `A(q) v` for a unit `q`: body components to inertial.
pub fn rotate(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    let r = mul(mul(q, [0.0, v[0], v[1], v[2]]), conj(q));
    [r[1], r[2], r[3]]
}

/// `A(q)ᵀ v` for a unit `q`: inertial components to body.
pub fn rotate_inverse(q: [f64; 4], v: [f64; 3]) -> [f64; 3] {
    rotate(conj(q), v)
}

/// The director `d_k(q)` (`k` in 0..3), the k-th column of `A(q)`.
pub fn director(q: [f64; 4], k: usize) -> [f64; 3] {
    let mut e = [0.0; 3];
    e[k] = 1.0;
    rotate(q, e)
}

/// The unit quaternion whose directors are the given orthonormal axes.
pub fn from_axes(d1: [f64; 3], d2: [f64; 3], d3: [f64; 3]) -> [f64; 4] {
    // Shepperd's method on A = [d1 d2 d3].
    let a = [
        [d1[0], d2[0], d3[0]],
        [d1[1], d2[1], d3[1]],
        [d1[2], d2[2], d3[2]],
    ];
    let tr = a[0][0] + a[1][1] + a[2][2];
    let q = if tr > 0.0 {
        let s = 2.0 * (1.0 + tr).sqrt();
        [
            0.25 * s,
            (a[2][1] - a[1][2]) / s,
            (a[0][2] - a[2][0]) / s,
            (a[1][0] - a[0][1]) / s,
        ]
    } else if a[0][0] > a[1][1] && a[0][0] > a[2][2] {
        let s = 2.0 * (1.0 + a[0][0] - a[1][1] - a[2][2]).sqrt();
        [
            (a[2][1] - a[1][2]) / s,
            0.25 * s,
            (a[0][1] + a[1][0]) / s,
            (a[0][2] + a[2][0]) / s,
        ]
    } else if a[1][1] > a[2][2] {
        let s = 2.0 * (1.0 + a[1][1] - a[0][0] - a[2][2]).sqrt();
        [
            (a[0][2] - a[2][0]) / s,
            (a[0][1] + a[1][0]) / s,
            0.25 * s,
            (a[1][2] + a[2][1]) / s,
        ]
    } else {
        let s = 2.0 * (1.0 + a[2][2] - a[0][0] - a[1][1]).sqrt();
        [
            (a[1][0] - a[0][1]) / s,
            (a[0][2] + a[2][0]) / s,
            (a[1][2] + a[2][1]) / s,
            0.25 * s,
        ]
    };
    normalised(q)
}

/// The reference attitude of a tangent and a roll (`docs/scene.md`): the rotation
/// by `roll` (rad) about the tangent after the shortest rotation taking `e_z` to
/// the tangent; for a tangent of `-e_z`, the half turn about `e_x`. `None` when
/// the tangent is zero or not finite.
pub fn from_tangent_roll(tangent: [f64; 3], roll: f64) -> Option<[f64; 4]> {
    let n = (tangent[0] * tangent[0] + tangent[1] * tangent[1] + tangent[2] * tangent[2]).sqrt();
    if !(n.is_finite() && n > 0.0) {
        return None;
    }
    let t = tangent.map(|v| v / n);
    // Shortest rotation e_z -> t: axis e_z x t, angle acos(t_z).
    let c = t[2];
    let base = if c <= -1.0 + 1e-15 {
        [0.0, 1.0, 0.0, 0.0]
    } else {
        // q = (1 + c, e_z x t) normalised, the half-angle form.
        normalised([1.0 + c, -t[1], t[0], 0.0])
    };
    Some(mul(axis_angle(t, roll), base))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 3], b: [f64; 3]) -> bool {
        (0..3).all(|i| (a[i] - b[i]).abs() < 1e-14)
    }

    #[test]
    fn tangent_roll_attitudes() {
        for t in [
            [0.0, 0.0, 1.0],
            [1.0, 0.0, 0.0],
            [0.3, -0.4, 0.5],
            [0.0, 0.0, -1.0],
        ] {
            let n: f64 = t[0] * t[0] + t[1] * t[1] + t[2] * t[2];
            let u = t.map(|v| v / n.sqrt());
            let q = from_tangent_roll(t, 0.7).unwrap();
            assert!(close(director(q, 2), u));
        }
        let q = from_tangent_roll([0.0, 0.0, -1.0], 0.0).unwrap();
        assert!(close(director(q, 0), [1.0, 0.0, 0.0]));
        assert!(close(director(q, 1), [0.0, -1.0, 0.0]));
        assert!(from_tangent_roll([0.0; 3], 0.0).is_none());
    }

    #[test]
    fn axes_round_trip() {
        let q = normalised([0.3, -0.5, 0.7, 0.2]);
        let p = from_axes(director(q, 0), director(q, 1), director(q, 2));
        let s = if p[0] * q[0] < 0.0 { -1.0 } else { 1.0 };
        for i in 0..4 {
            assert!((p[i] - s * q[i]).abs() < 1e-14);
        }
    }
}
