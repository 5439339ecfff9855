//! Small 3-vector helpers, the one copy the model, the starts, the end
//! conditions, the closed forms and the outputs share. Arrays, not a vector
//! type: the kernels' inputs and the scene's values are plain `[f64; 3]`.

/// `a · b`.
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// `a × b`.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

/// `a - b`.
pub fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `|v|`, as `sqrt(v · v)`.
pub fn norm(v: [f64; 3]) -> f64 {
    dot(v, v).sqrt()
}

/// The Euclidean norm of any length, scaled by the largest component first,
/// so that neither tiny nor huge finite inputs under- or overflow into a
/// false zero or infinity (the checks of user input use it).
pub fn scaled_norm(v: &[f64]) -> f64 {
    let m = v.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    if m == 0.0 || !m.is_finite() {
        return m;
    }
    m * v.iter().map(|c| (c / m) * (c / m)).sum::<f64>().sqrt()
}

/// `v / |v|` through [`scaled_norm`], or `None` for a zero or non-finite vector.
pub fn unit(v: [f64; 3]) -> Option<[f64; 3]> {
    if !v.iter().all(|c| c.is_finite()) {
        return None;
    }
    let m = v.iter().fold(0.0_f64, |m, c| m.max(c.abs()));
    if m == 0.0 {
        return None;
    }
    let s = v.map(|c| c / m);
    let n = scaled_norm(&s);
    Some(s.map(|c| c / n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_and_norms() {
        assert_eq!(dot([1.0, 2.0, 3.0], [4.0, -5.0, 6.0]), 12.0);
        assert_eq!(cross([1.0, 0.0, 0.0], [0.0, 1.0, 0.0]), [0.0, 0.0, 1.0]);
        assert_eq!(sub([1.0, 2.0, 3.0], [1.0, 1.0, 1.0]), [0.0, 1.0, 2.0]);
        assert_eq!(norm([3.0, 4.0, 0.0]), 5.0);
        // The scaled norm survives where sqrt(v · v) overflows or underflows.
        assert!(norm([3e200, 4e200, 0.0]).is_infinite());
        assert!((scaled_norm(&[3e200, 4e200]) / 5e200 - 1.0).abs() < 1e-15);
        assert_eq!(norm([3e-200, 4e-200, 0.0]), 0.0);
        assert!((scaled_norm(&[3e-200, 4e-200]) / 5e-200 - 1.0).abs() < 1e-15);
        assert_eq!(unit([0.0, 0.0, 0.0]), None);
        assert_eq!(unit([f64::NAN, 0.0, 1.0]), None);
        assert_eq!(unit([0.0, 2e-300, 0.0]), Some([0.0, 1.0, 0.0]));
    }
}
