// Guarded primitives shared by rodgen's interpreter and the generated kernels.
// This file is compiled into rodgen (expr::support) and copied verbatim into every
// generated kernel file, so both evaluate exactly the same branches.

/// Sign with `sgn(0) = +1`: `q` and `-q` are one attitude, and the choice at 0 is
/// arbitrary but must be fixed.
#[inline(always)]
pub fn sgn(x: f64) -> f64 {
    if x >= 0.0 { 1.0 } else { -1.0 }
}

/// Heaviside step, `step(0) = 1`.
#[inline(always)]
pub fn step(x: f64) -> f64 {
    if x >= 0.0 { 1.0 } else { 0.0 }
}

/// `a / b`, and 0 where `b == 0` (used only where the quotient's limit is 0).
#[inline(always)]
pub fn guard_div(a: f64, b: f64) -> f64 {
    if b == 0.0 { 0.0 } else { a / b }
}

/// `atan2(sqrt(s), w) / sqrt(s)` for `s >= 0`, `w >= 0`, not both zero: half the
/// rotation angle over the sine of half the angle times `1 / |p|`. `0/0` at the
/// identity (`s = 0`), so below `s / w² = 1e-2` it is evaluated by its series
/// `(1/w) Σ (-1)^j t^j / (2j + 1)`, `t = s / w²`, to `j = 8` (truncation < 1e-19).
#[inline]
pub fn atan_ratio(s: f64, w: f64) -> f64 {
    let w2 = w * w;
    if w > 0.0 && s < 1e-2 * w2 {
        let t = s / w2;
        let series = 1.0
            + t * (-1.0 / 3.0
                + t * (1.0 / 5.0
                    + t * (-1.0 / 7.0
                        + t * (1.0 / 9.0
                            + t * (-1.0 / 11.0
                                + t * (1.0 / 13.0 + t * (-1.0 / 15.0 + t * (1.0 / 17.0))))))));
        series / w
    } else {
        let r = s.sqrt();
        r.atan2(w) / r
    }
}

/// `∂/∂s` of [`atan_ratio`]: `(w / (s + w²) - g) / (2 s)`, which cancels
/// catastrophically near `s = 0`; there its series
/// `(1/w³) Σ_{j>=1} (-1)^j j t^(j-1) / (2j + 1)` to `j = 9` is used instead.
#[inline]
pub fn atan_ratio_ds(s: f64, w: f64) -> f64 {
    let w2 = w * w;
    if w > 0.0 && s < 1e-2 * w2 {
        let t = s / w2;
        let series = -1.0 / 3.0
            + t * (2.0 / 5.0
                + t * (-3.0 / 7.0
                    + t * (4.0 / 9.0
                        + t * (-5.0 / 11.0
                            + t * (6.0 / 13.0
                                + t * (-7.0 / 15.0 + t * (8.0 / 17.0 + t * (-9.0 / 19.0))))))));
        series / (w2 * w)
    } else {
        let g = atan_ratio(s, w);
        (w / (s + w2) - g) / (2.0 * s)
    }
}
