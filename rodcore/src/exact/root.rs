//! A safeguarded Newton iteration for a scalar root inside a bracket: Newton
//! steps (derivative by central difference) while they stay inside the bracket
//! and shrink it, bisection otherwise. It cannot leave the bracket, so it
//! converges whenever the bracket holds a sign change.

/// A root of `f` in `[lo, hi]`, where `f(lo)` and `f(hi)` differ in sign.
/// `None` when they do not.
pub fn bracketed(f: impl Fn(f64) -> f64, lo: f64, hi: f64) -> Option<f64> {
    let (mut lo, mut hi) = (lo, hi);
    let (mut flo, fhi) = (f(lo), f(hi));
    if flo == 0.0 {
        return Some(lo);
    }
    if fhi == 0.0 {
        return Some(hi);
    }
    if flo.signum() == fhi.signum() || !flo.is_finite() || !fhi.is_finite() {
        return None;
    }
    let mut x = 0.5 * (lo + hi);
    for _ in 0..300 {
        let fx = f(x);
        if fx == 0.0 {
            return Some(x);
        }
        if fx.signum() == flo.signum() {
            lo = x;
            flo = fx;
        } else {
            hi = x;
        }
        if (hi - lo).abs() <= 4.0 * f64::EPSILON * x.abs().max(f64::MIN_POSITIVE) {
            return Some(x);
        }
        let h = 1e-7 * (hi - lo).abs().max(1e-300);
        let d = (f(x + h) - f(x - h)) / (2.0 * h);
        let newton = x - fx / d;
        let inside = newton.is_finite() && newton > lo.min(hi) && newton < lo.max(hi);
        let next = if inside && (newton - x).abs() < 0.5 * (hi - lo).abs() {
            newton
        } else {
            0.5 * (lo + hi)
        };
        if next == x {
            return Some(x);
        }
        x = next;
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    #[test]
    fn finds_roots_and_refuses_brackets_without_a_sign_change() {
        let r = super::bracketed(|x| x * x - 2.0, 0.0, 3.0).unwrap();
        assert!((r - 2f64.sqrt()).abs() < 1e-15);
        let r = super::bracketed(|x: f64| x.cos() - x, 0.0, 1.0).unwrap();
        assert!((r.cos() - r).abs() < 1e-15);
        assert!(super::bracketed(|x| x * x + 1.0, -1.0, 1.0).is_none());
    }
}
