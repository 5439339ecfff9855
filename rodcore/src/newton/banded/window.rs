//! The dense window kernels: storing a factored window, the triangular
//! solves on it, and the panel factorisation in its copies for the CPU.

use super::*;

/// Writes what the solves need of a factored window into its slot: first
/// `U`, pivot row `j` from its diagonal on, packed ([`Panel::upper_len`]),
/// the only part the back substitution reads (a quarter less than the
/// whole rows, and contiguous: on a large mesh it comes from memory); then
/// `L` of the pivot rows, row `i`'s first `i` entries packed; then the
/// carried rows' multipliers (`carry_out × pivots`). The slot is as large
/// as before packing (`pivots × cols + carry_out × pivots`), so the raw rows
/// still fit in it until the window is factored. The slot is packed in
/// `pack` (in L1) and copied out whole: one long copy writes whole cache
/// lines, where many short ones into a slot not in cache would read each
/// line first.
#[inline(always)]
pub(super) fn store_window(p: &Panel, work: &[f64], store: &mut [f64], pack: &mut [f64]) {
    const W: usize = ELEMENT_INPUTS;
    let (c, m) = (p.cols, p.pivots);
    let upper_len = p.upper_len();
    let slot = &mut pack[..p.slot_len()];
    // U, last row first: in the layout's width a whole row is copied so
    // that its diagonal lands in place; its first `j` entries fall on the
    // tail of row `j - 1`, written next (fixed-size copies, no calls).
    let mut end = upper_len;
    for j in (0..m).rev() {
        let start = end - (c - j);
        let row = &work[j * c..(j + 1) * c];
        if let (Ok(src), Some(dst)) = (
            <&[f64; W]>::try_from(row),
            slot.get_mut(start - j..start - j + W),
        ) {
            dst.copy_from_slice(src);
        } else {
            slot[start..end].copy_from_slice(&row[j..]);
        }
        end = start;
    }
    // L, first row first: a whole 14-entry copy puts the entries after the
    // first `i` on the rows after, or on the multipliers, written later.
    let mut at = upper_len;
    for i in 0..m {
        let row = &work[i * c..i * c + m];
        match (
            <&[f64; NODE_UNKNOWNS]>::try_from(row),
            slot.get_mut(at..at + NODE_UNKNOWNS),
        ) {
            (Ok(src), Some(dst)) => dst.copy_from_slice(src),
            _ => slot[at..at + i].copy_from_slice(&row[..i]),
        }
        at += i;
    }
    for (dst, src) in slot[at..]
        .chunks_exact_mut(m)
        .zip(work[m * c..].chunks_exact(c))
    {
        copy_row(dst, &src[..m]);
    }
    store[p.offset..p.offset + slot.len()].copy_from_slice(slot);
}

/// `L` of a stored window on `y` (rows swapped already): the pivot rows,
/// then the carried rows' multipliers. The same operations, in the same
/// order, as [`forward_window`] on the window buffer.
#[inline(always)]
pub(super) fn forward_lower(p: &Panel, store: &[f64], y: &mut [f64]) {
    let (c, m) = (p.cols, p.pivots);
    let upper_len = p.upper_len();
    let (lower, lc) =
        store[p.offset + upper_len..p.offset + p.slot_len()].split_at(m * c - upper_len);
    let y = &mut y[..p.rows];
    for i in 1..m {
        let start = i * (i - 1) / 2;
        let (done, rest) = y.split_at_mut(i);
        rest[0] -= dot(&lower[start..start + i], done);
    }
    let (done, rest) = y.split_at_mut(m);
    for (row, yi) in lc.chunks_exact(m).zip(rest.iter_mut()) {
        *yi -= dot(row, done);
    }
}

/// A copy of one row; the 14-wide rows of the layout as fixed-size copies
/// (a call to `memmove` costs more than the copy).
#[inline(always)]
pub(super) fn copy_row(dst: &mut [f64], src: &[f64]) {
    if let (Ok(d), Ok(s)) = (
        <&mut [f64; NODE_UNKNOWNS]>::try_from(&mut *dst),
        <&[f64; NODE_UNKNOWNS]>::try_from(src),
    ) {
        *d = *s;
    } else {
        dst.copy_from_slice(src);
    }
}

/// Moves the carried rows' Schur complement (their columns after the
/// pivots) to the top of `work`, as the first block of the next window of
/// width `next_cols`, zero beyond.
#[inline(always)]
pub(super) fn carry_up(p: &Panel, next_cols: usize, work: &mut [f64]) {
    let c = p.cols;
    let w = c - p.pivots;
    for i in 0..p.carry_out() {
        let src = (p.pivots + i) * c + p.pivots;
        let dst = i * next_cols;
        if next_cols >= w && src >= dst + next_cols {
            // The layout's case: the source lies past the destination row,
            // a plain (fixed-size) copy between the two parts.
            let (to, from) = work.split_at_mut(src);
            copy_row(&mut to[dst..dst + w], &from[..w]);
        } else {
            work.copy_within(src..src + w, dst);
        }
        work[dst + w..dst + next_cols].fill(0.0);
    }
}

/// The forward substitution of one stored window on `y` (its carried rows
/// at the front, its new rows after): swaps, `L`, the carried rows'
/// multipliers; the pivot rows' results go to `z`, the carried rows' move to
/// the front of `y`.
#[inline(always)]
pub(super) fn forward_stored(p: &Panel, piv: &[u32], store: &[f64], y: &mut [f64], z: &mut [f64]) {
    for (j, &r) in piv.iter().enumerate() {
        y.swap(j, r as usize);
    }
    forward_lower(p, store, y);
    z[p.first_col..p.first_col + p.pivots].copy_from_slice(&y[..p.pivots]);
    y.copy_within(p.pivots..p.rows, 0);
}

/// Back substitution of one window whose rows are `[own block | next block]`:
/// `own` gets the solution of the pivot columns from `z` and the `next`
/// block's solution, known already.
#[inline(always)]
pub(super) fn back_window(u: &[f64], cols: usize, z: &[f64], own: &mut [f64], next: &[f64]) {
    let pivots = own.len();
    for (j, row) in u.chunks_exact(cols).enumerate().rev() {
        let (head, tail) = own.split_at_mut(j + 1);
        let s = dot(&row[j + 1..pivots], tail) + dot(&row[pivots..], next);
        head[j] = (z[j] - s) / row[j];
    }
}

/// [`back_window`] on a window's packed `U` ([`store_window`]), the rows
/// walked from the last: the same operations in the same order.
#[inline(always)]
pub(super) fn back_packed(u: &[f64], cols: usize, z: &[f64], own: &mut [f64], next: &[f64]) {
    let pivots = own.len();
    let mut end = u.len();
    for j in (0..pivots).rev() {
        // Row j from its diagonal on: `row[t]` is entry `j + t`.
        let row = &u[end - (cols - j)..end];
        let (head, tail) = own.split_at_mut(j + 1);
        let s = dot(&row[1..pivots - j], tail) + dot(&row[pivots - j..], next);
        head[j] = (z[j] - s) / row[0];
        end -= cols - j;
    }
}

/// Factors one row-major panel of width `cols` (rows = `a.len() / cols`) in
/// the copy for the CPU: the widths of the layout (28, 29 with the gauge, 14
/// at PL) as fixed-size rows, anything else generically.
pub(super) fn factor_panel(
    isa: Isa,
    a: &mut [f64],
    cols: usize,
    pivots: usize,
    piv: &mut [u32],
) -> Result<Pivots, usize> {
    #[cfg(target_arch = "x86_64")]
    match isa.level() {
        // SAFETY: each copy is chosen only when the CPU reports its features.
        IsaLevel::Avx2Fma => return unsafe { factor_panel_avx2(a, cols, pivots, piv) },
        IsaLevel::Avx512 => return unsafe { factor_panel_avx512(a, cols, pivots, piv) },
        IsaLevel::Portable => {}
    }
    let _ = isa;
    factor_panel_widths::<false>(a, cols, pivots, piv)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
pub(super) fn factor_panel_avx512(
    a: &mut [f64],
    cols: usize,
    pivots: usize,
    piv: &mut [u32],
) -> Result<Pivots, usize> {
    factor_panel_widths::<true>(a, cols, pivots, piv)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
pub(super) fn factor_panel_avx2(
    a: &mut [f64],
    cols: usize,
    pivots: usize,
    piv: &mut [u32],
) -> Result<Pivots, usize> {
    factor_panel_widths::<true>(a, cols, pivots, piv)
}

#[inline(always)]
pub(super) fn factor_panel_widths<const FUSED: bool>(
    a: &mut [f64],
    cols: usize,
    pivots: usize,
    piv: &mut [u32],
) -> Result<Pivots, usize> {
    const W: usize = ELEMENT_INPUTS;
    match cols {
        W => factor_rows::<W, FUSED>(a.as_chunks_mut::<W>().0, pivots, piv),
        NODE_UNKNOWNS => {
            factor_rows::<NODE_UNKNOWNS, FUSED>(a.as_chunks_mut::<NODE_UNKNOWNS>().0, pivots, piv)
        }
        29 => factor_rows::<29, FUSED>(a.as_chunks_mut::<29>().0, pivots, piv),
        _ => factor_generic(a, cols, pivots, piv),
    }
}

/// Unblocked right-looking LU with partial pivoting of the first `pivots`
/// columns of a panel of `C`-wide rows, updating the remaining columns (and so
/// forming the Schur complement in the non-pivot rows). Each row update runs
/// over the whole fixed width against a copy of the pivot row whose first
/// `j + 1` entries are zero, so it is branch-free and fully unrolled; rows with
/// a zero multiplier (most, the element rows are sparse) are skipped. Returns
/// the sign of the product of the pivots and row swaps and the pivots' range,
/// or the local index of a zero pivot.
///
/// Measured slower, so not used (helix, n = 640 to 40960, one thread, CPU
/// time, interleaved with this kernel; all three gave this kernel's factors
/// bit for bit): four columns eliminated as a narrow panel in registers and
/// then their four rank-1 updates applied in one pass over each whole row,
/// +40 % per Newton iteration (4.8 against 3.45 µs per element), also with
/// the block's columns fixed at compile time; the next column's pivot
/// search run inside the update pass instead of after it, +7 %.
#[inline(always)]
pub(super) fn factor_rows<const C: usize, const FUSED: bool>(
    a: &mut [[f64; C]],
    pivots: usize,
    piv: &mut [u32],
) -> Result<Pivots, usize> {
    let mut range = Pivots::default();
    for (j, pj) in piv.iter_mut().enumerate().take(pivots) {
        let (p, best) = column_pivot(a, j);
        if best == 0.0 || !best.is_finite() {
            return Err(j);
        }
        *pj = p as u32;
        if p != j {
            a.swap(j, p);
            range.sign = -range.sign;
        }
        let d = a[j][j];
        if d < 0.0 {
            range.sign = -range.sign;
        }
        if best < range.smallest {
            range.smallest = best;
            range.at = j;
        }
        range.largest = range.largest.max(best);
        let inv = 1.0 / d;
        // The pivot row with its first j + 1 entries zero, selected lane by
        // lane (no scalar stores into a vector that is loaded right after).
        let src = a[j];
        let mut u = [0.0; C];
        for (c, (u, s)) in u.iter_mut().zip(&src).enumerate() {
            *u = if c > j { *s } else { 0.0 };
        }
        for row in &mut a[j + 1..] {
            let l = row[j] * inv;
            if l != 0.0 {
                for (x, u) in row.iter_mut().zip(&u) {
                    *x = if FUSED {
                        (-l).mul_add(*u, *x)
                    } else {
                        *x - l * u
                    };
                }
            }
            row[j] = l;
        }
    }
    Ok(range)
}

/// The pivot of column `j` (rows `j..`) and its magnitude: the first row
/// with the largest `|a[i][j]|`, NaNs never larger (a NaN on the diagonal
/// is returned as the magnitude), exactly as one scan down the column that
/// keeps the first strictly larger value. The scan runs as four interleaved
/// scans merged at the end, so the comparisons are four short chains, not
/// one long one: on the pivot's critical path, between a column's update
/// and its elimination.
#[inline(always)]
pub(super) fn column_pivot<const C: usize>(a: &[[f64; C]], j: usize) -> (usize, f64) {
    // Each lane keeps its first strictly larger value; -1 is below any
    // magnitude, and a lane without rows stays there.
    let mut lane_best = [-1.0f64; 4];
    let mut lane_row = [usize::MAX; 4];
    let below = &a[j + 1..];
    let mut quads = below.chunks_exact(4);
    let mut i = j + 1;
    for quad in &mut quads {
        for l in 0..4 {
            let v = quad[l][j].abs();
            if v > lane_best[l] {
                lane_best[l] = v;
                lane_row[l] = i + l;
            }
        }
        i += 4;
    }
    for (l, row) in quads.remainder().iter().enumerate() {
        let v = row[j].abs();
        if v > lane_best[l] {
            lane_best[l] = v;
            lane_row[l] = i + l;
        }
    }
    // Merged as the single scan would have met them: a larger value wins,
    // an equal one only from an earlier row; the diagonal comes first.
    let (mut p, mut best) = (j, a[j][j].abs());
    for l in 0..4 {
        if lane_best[l] > best || (lane_best[l] == best && lane_row[l] < p) {
            best = lane_best[l];
            p = lane_row[l];
        }
    }
    (p, best)
}

/// [`factor_rows`] for a width the layout does not produce.
pub(super) fn factor_generic(
    a: &mut [f64],
    cols: usize,
    pivots: usize,
    piv: &mut [u32],
) -> Result<Pivots, usize> {
    let rows = a.len() / cols;
    let mut range = Pivots::default();
    for j in 0..pivots {
        let mut p = j;
        let mut best = a[j * cols + j].abs();
        for i in j + 1..rows {
            let v = a[i * cols + j].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        if best == 0.0 || !best.is_finite() {
            return Err(j);
        }
        piv[j] = p as u32;
        if p != j {
            let (upper, lower) = a.split_at_mut(p * cols);
            upper[j * cols..(j + 1) * cols].swap_with_slice(&mut lower[..cols]);
            range.sign = -range.sign;
        }
        let d = a[j * cols + j];
        if d < 0.0 {
            range.sign = -range.sign;
        }
        if best < range.smallest {
            range.smallest = best;
            range.at = j;
        }
        range.largest = range.largest.max(best);
        let inv = 1.0 / d;
        let (upper, lower) = a.split_at_mut((j + 1) * cols);
        let pivot_row = &upper[j * cols + j + 1..(j + 1) * cols];
        for row in lower[..(rows - j - 1) * cols].chunks_exact_mut(cols) {
            let l = row[j] * inv;
            row[j] = l;
            if l != 0.0 {
                for (x, u) in row[j + 1..].iter_mut().zip(pivot_row) {
                    *x -= l * u;
                }
            }
        }
    }
    Ok(range)
}
