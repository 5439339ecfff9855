//! A dense almost-block-diagonal (ABD) LU for the fixed layout of
//! [`crate::layout`]: the specialised alternative to faer's general sparse LU
//! in [`super::linear`].
//!
//! The Jacobian is a staircase (`docs/theory.md` section 4): the P0 rows (and the
//! gauge row) touch column block 0 (`tau`, node 0), element `e`'s 14 rows touch
//! nodes `e` and `e + 1`, the PL rows touch the last node. Gaussian elimination
//! with partial pivoting then never leaves a window of `carry + 14` rows and two
//! column blocks: at step `k` the candidate pivot rows for block `k` are the
//! rows left over from step `k - 1` (`p0_rows` of them, already reduced to block
//! `k`) and element `k`'s rows; nothing below has a nonzero there. Each window is
//! factored as one dense row-major panel (unblocked right-looking LU, the update
//! of the next block and the Schur complement done by the same rank-1 sweeps);
//! the rows not chosen as pivots carry into the next window. This is the
//! Keller / de Boor–Weiss block elimination with row pivoting confined to the
//! window, so there is no fill outside the band and the row permutation is a
//! product of swaps inside windows, which gives the sign of `det J` directly.
//!
//! Each window is assembled and eliminated in one small dense buffer that stays
//! in L1 (`work`); only what the triangular solves need is written out: the
//! pivot rows (`L` below the diagonal of the eliminated block, `U` on and
//! above) and the multipliers of the carried rows, `U` packed first so that
//! the back substitution reads one contiguous run per window and no `L`.
//! The carried rows' Schur
//! complement moves to the top of `work` for the next window and is never
//! stored. The assembly can hand its element blocks straight to the
//! elimination ([`BandedSolver::assembly`], a [`JacobianSink`]), so a window is
//! eliminated while its element is in cache; with
//! [`BandedSolver::assembly_forward`] the Newton step's forward substitution
//! runs in the same pass and [`BandedSolver::solve_forwarded`] only
//! substitutes back. The panel kernels are compiled for fixed row widths (28
//! columns; 29 in the first window with the gauge; 14 in the last), and, on
//! x86_64 CPUs with AVX2 and FMA (and AVX-512F where present), in a copy using
//! fused multiply-adds (so results differ from the portable copy at rounding
//! level).
//!
//! The same windows can also be eliminated from both ends at once
//! ([`BandedSolver::enable_two_sided`], [`BandedSolver::two_sided_assembly`]):
//! top-down from P0 over the elements before the middle node, bottom-up from
//! PL ([`Bottom`]: a window's columns are its own node, then the node above)
//! over the rest, each half in its own window buffer, so that two threads can
//! run them; the halves meet in a 14 × 14 window on the middle node. The
//! back substitution splits the same way ([`BackHalf`]). Its pivots lie in
//! other windows than the top-down ones, so its factors differ at rounding
//! level; run on one thread or two, it gives the same numbers.
//!
//! All storage (factors, raw rows, pivots, the scatter map from the
//! assembly's CSR order, the window, solve buffers) is allocated by
//! [`BandedSolver::new`]; assembling, `factor` and `solve` allocate nothing.

use super::linear::{LinearError, PIVOT_RTOL};
use crate::assembly::{ELEMENT_BLOCK, JacobianSink};
use crate::isa::{Isa, IsaLevel, detect_isa};
use crate::layout::{ELEMENT_INPUTS, Layout, NODE_UNKNOWNS};
use std::fmt;
use std::ops::Range;
mod destinations;
mod sink;
#[cfg(test)]
mod tests;
mod two_sided;
mod window;

use destinations::Destinations;
pub use sink::Assembly;
use sink::NewRows;
use two_sided::Middle;
pub use two_sided::{BackHalf, Bottom, BottomAssembly};
use window::*;

/// The pattern handed to [`BandedSolver::new`] does not have the layout's
/// almost-block-diagonal shape.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PatternError {
    /// A stored entry lies outside its row's window.
    OutsideBand {
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
    },
    /// The CSR arrays do not describe a square matrix of the layout's size.
    Size {
        /// The layout's number of unknowns (or, when the store would overflow 32-bit
        /// offsets, `u32::MAX`).
        expected: usize,
        /// The pattern's number of rows (or the store size needed).
        got: usize,
    },
    /// A layout without elements has no block structure to exploit.
    NoElements,
}

impl fmt::Display for PatternError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PatternError::OutsideBand { row, col } => write!(
                f,
                "Jacobian entry (row {row}, column {col}) lies outside the almost block diagonal band of the layout"
            ),
            PatternError::Size { expected, got } => write!(
                f,
                "pattern has {got} rows, the layout has {expected} unknowns"
            ),
            PatternError::NoElements => write!(f, "layout has no elements"),
        }
    }
}

impl std::error::Error for PatternError {}

/// One elimination window.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Panel {
    /// Rows carried in from the previous window (reduced to this window's block).
    carry: usize,
    /// Rows of the window: `carry` + the global rows `first_row..first_row + (rows - carry)`.
    rows: usize,
    /// Pivots taken here (width of the eliminated column block).
    pivots: usize,
    /// Columns of the window: the eliminated block and the next one.
    cols: usize,
    /// First global equation of the window (after the carry rows).
    first_row: usize,
    /// First global unknown of the window's columns.
    first_col: usize,
    /// Offset of the window's factors in the value store and in the pivot store.
    offset: usize,
    pivot_offset: usize,
}

impl Panel {
    /// Rows left over after the pivots: carried into the next window.
    fn carry_out(&self) -> usize {
        self.rows - self.pivots
    }

    /// Doubles of the window's slot in the store ([`store_window`]).
    fn slot_len(&self) -> usize {
        self.pivots * self.cols + self.carry_out() * self.pivots
    }

    /// Doubles of the window's packed `U`: pivot row `j` from its diagonal
    /// on (`cols - j` entries), the rows one after another.
    fn upper_len(&self) -> usize {
        self.pivots * self.cols - self.pivots * (self.pivots - 1) / 2
    }
}

/// Factor-and-solve state of the block-banded LU for one layout and pattern.
///
/// A window is assembled and eliminated in `work`, a dense row-major buffer
/// that stays in L1; only what the triangular solves need leaves it: the
/// pivot rows (`pivots × cols`: `U` on and above the diagonal of the
/// eliminated block, packed, then `L` below it) and the multipliers of the
/// carried rows (`carry_out × pivots`). The carried rows' Schur complement
/// is moved to the top of `work` for the next window, never stored. Until a window is
/// factored, its slot in the store holds the element's raw rows (assembled
/// for a later [`BandedSolver::factor_assembled`], or scattered by
/// [`BandedSolver::factor`]); the end rows wait in their own rows of the store.
pub struct BandedSolver {
    n: usize,
    panels: Vec<Panel>,
    /// Per window: the pivot rows' `U` packed (what the back substitution
    /// reads, contiguous), their `L`, then the carried rows' multipliers
    /// ([`store_window`]).
    store: Vec<f64>,
    /// Raw P0 rows (`p0_end_rows × panels[0].cols`) then raw PL rows (`× 14`).
    ends_offset: usize,
    p0_end_rows: usize,
    /// First PL row (global).
    pl_row: usize,
    /// The window being eliminated.
    work: Vec<f64>,
    /// A window's factors packed, before they go to the store in one copy.
    pack: Vec<f64>,
    /// Per panel, LAPACK-style: row `j` was swapped with row `pivot[j]` (local).
    pivot: Vec<u32>,
    /// Per CSR entry, its index in the store (raw rows).
    dest: Destinations,
    /// Forward-substitution results, indexed by unknown.
    z: Vec<f64>,
    /// One window of the right-hand side.
    y: Vec<f64>,
    /// The negated scaled residual of the end rows, for the forward substitution
    /// done during the elimination ([`BandedSolver::assembly_forward`]).
    end_rhs: Vec<f64>,
    /// `z` holds the forward substitution of the last assembled residual.
    forwarded: bool,
    /// The instruction set the panel kernels run with.
    isa: Isa,
    /// Elimination state while panels are factored one by one.
    progress: Progress,
    /// Factorisations done.
    pub factorizations: usize,
    /// The bottom-up half and the middle window of the two-sided
    /// elimination, once [`BandedSolver::enable_two_sided`] has made them.
    bottom: Option<Box<Bottom>>,
    middle: Middle,
    /// The last factorisation was two-sided.
    two_sided_factors: bool,
    /// The layout, for the two-sided windows.
    layout: Layout,
    /// The first CSR entry of the PL rows.
    pl_entry: usize,
    /// CSR entries in all.
    entries: usize,
}

/// Where a factorisation stands: panels done, sign and pivot range so far, the
/// first failure.
#[derive(Clone, Copy, Debug)]
struct Progress {
    next: usize,
    sign: f64,
    pivots: Pivots,
    error: Option<LinearError>,
}

impl Progress {
    fn new() -> Progress {
        Progress {
            next: 0,
            sign: 1.0,
            pivots: Pivots::default(),
            error: None,
        }
    }
}

/// The elimination windows of a layout and where their raw rows and the end
/// rows go in the store: what [`BandedSolver::with_columns`] and
/// [`BandedSolver::with_element_columns`] derive from the layout alone.
struct Windows {
    panels: Vec<Panel>,
    /// The first store index of the end rows' raw values.
    ends_offset: usize,
    store_len: usize,
    /// Pivots in all.
    pivots: usize,
    p0_end_rows: usize,
}

impl Windows {
    /// The windows of `layout`, for a pattern of `row_ptr`'s rows.
    fn of(layout: Layout, row_ptr: &[usize]) -> Result<Windows, PatternError> {
        let n = layout.unknowns();
        if row_ptr.len() != n + 1 {
            return Err(PatternError::Size {
                expected: n,
                got: row_ptr.len().saturating_sub(1),
            });
        }
        if layout.elements == 0 {
            return Err(PatternError::NoElements);
        }
        let g = usize::from(layout.gauge);
        let ne = layout.elements;
        // Column block k: tau and node 0 for k = 0, node k after.
        let block_start = |k: usize| if k == 0 { 0 } else { layout.node_offset(k) };
        let block_width = |k: usize| {
            if k == 0 {
                NODE_UNKNOWNS + g
            } else {
                NODE_UNKNOWNS
            }
        };
        let mut panels = Vec::with_capacity(ne + 1);
        let (mut offset, mut pivot_offset, mut carry) = (0, 0, 0);
        for k in 0..=ne {
            let (first_row, last_row) = if k == 0 {
                (0, layout.element_row(0) + NODE_UNKNOWNS)
            } else if k < ne {
                let r = layout.element_row(k);
                (r, r + NODE_UNKNOWNS)
            } else {
                (layout.pl_row(), n)
            };
            let pivots = block_width(k);
            let cols = if k < ne {
                pivots + block_width(k + 1)
            } else {
                pivots
            };
            let rows = carry + last_row - first_row;
            // The layout is square, so every window has enough rows.
            debug_assert!(rows >= pivots && (k < ne || rows == pivots));
            panels.push(Panel {
                carry,
                rows,
                pivots,
                cols,
                first_row,
                first_col: block_start(k),
                offset,
                pivot_offset,
            });
            // An element window's slot also holds its raw rows before it is
            // factored: 14 rows of `cols` fit in its `pivots` rows.
            offset += pivots * cols + (rows - pivots) * pivots;
            pivot_offset += pivots;
            carry = rows - pivots;
        }
        let p0_end_rows = layout.element_row(0);
        let pl_end_rows = n - layout.pl_row();
        let ends_offset = offset;
        let store_len = offset + p0_end_rows * panels[0].cols + pl_end_rows * NODE_UNKNOWNS;
        if store_len > u32::MAX as usize {
            return Err(PatternError::Size {
                expected: u32::MAX as usize,
                got: store_len,
            });
        }
        Ok(Windows {
            panels,
            ends_offset,
            store_len,
            pivots: pivot_offset,
            p0_end_rows,
        })
    }

    /// P0 end row `r`'s window and the start of its raw row in the store.
    fn p0_end_row(&self, r: usize) -> (Panel, usize) {
        let p = self.panels[0];
        (p, self.ends_offset + r * p.cols)
    }

    /// PL end row `local` (counted from the first PL row): its window and
    /// the start of its raw row in the store.
    fn pl_end_row(&self, local: usize) -> (Panel, usize) {
        let p = self.panels[self.panels.len() - 1];
        let start = self.ends_offset + self.p0_end_rows * self.panels[0].cols;
        (p, start + local * NODE_UNKNOWNS)
    }
}

/// The store index of row `row`'s entry in column `col`, its raw row
/// starting at `base` in window `p`; an error when the column is outside
/// the window.
fn in_band(p: Panel, base: usize, row: usize, col: usize) -> Result<u32, PatternError> {
    if col < p.first_col || col >= p.first_col + p.cols {
        return Err(PatternError::OutsideBand { row, col });
    }
    Ok((base + col - p.first_col) as u32)
}

impl BandedSolver {
    /// Builds the windows for `layout` and maps the pattern (CSR of `J`, the
    /// assembly's order, `System::row_ptr` and `System::col_idx`) into them.
    pub fn new(
        layout: Layout,
        row_ptr: &[usize],
        col_idx: &[usize],
    ) -> Result<BandedSolver, PatternError> {
        if row_ptr.last() != Some(&col_idx.len()) {
            return Err(PatternError::Size {
                expected: row_ptr.last().copied().unwrap_or(0),
                got: col_idx.len(),
            });
        }
        BandedSolver::with_columns(layout, row_ptr, |k| col_idx[k])
    }

    /// [`BandedSolver::new`] with the pattern's columns given entry by
    /// entry (`column(k)`, entry `k` of the compressed rows `row_ptr`), so
    /// that a pattern need not be stored whole ([`crate::assembly::System::column`]).
    pub fn with_columns(
        layout: Layout,
        row_ptr: &[usize],
        column: impl Fn(usize) -> usize,
    ) -> Result<BandedSolver, PatternError> {
        let windows = Windows::of(layout, row_ptr)?;
        let n = layout.unknowns();
        let (ne, p0_end_rows) = (layout.elements, windows.p0_end_rows);
        let panels = &windows.panels;
        let mut dest = vec![0u32; row_ptr[n]];
        for r in 0..n {
            // Window, local row and start of the raw row in the store.
            let (p, base) = if r < p0_end_rows {
                windows.p0_end_row(r)
            } else if r >= layout.pl_row() {
                windows.pl_end_row(r - layout.pl_row())
            } else {
                let e = (r - p0_end_rows) / NODE_UNKNOWNS;
                let p = panels[e];
                (p, p.offset + (r - layout.element_row(e)) * p.cols)
            };
            for e in row_ptr[r]..row_ptr[r + 1] {
                dest[e] = in_band(p, base, r, column(e))?;
            }
        }
        let slots: Vec<usize> = panels[..ne].iter().map(|p| p.offset).collect();
        let dest = Destinations::compress(
            dest,
            row_ptr,
            |e| layout.element_row(e),
            &slots,
            NODE_UNKNOWNS,
        );
        Ok(BandedSolver::of_windows(layout, row_ptr, windows, dest))
    }

    /// [`BandedSolver::with_columns`] for a pattern whose element rows are
    /// one element's pattern shifted to each element's first node, as
    /// [`crate::assembly::System`] stores it: entry `j` of an element's
    /// entries (counted from its first) is in column `node_offset(e) +
    /// element_column(j)` of element `e`, and `column(k)` is asked only for
    /// the end rows' entries. The same solver (the element map of
    /// `Destinations::Periodic` is derived from the first two elements,
    /// not from every entry and then compressed); a pattern whose element
    /// rows do not repeat is mapped by [`BandedSolver::with_columns`].
    pub fn with_element_columns(
        layout: Layout,
        row_ptr: &[usize],
        column: impl Fn(usize) -> usize,
        element_column: impl Fn(usize) -> usize,
    ) -> Result<BandedSolver, PatternError> {
        let windows = Windows::of(layout, row_ptr)?;
        let n = layout.unknowns();
        let ne = layout.elements;
        let first_entry = |e: usize| row_ptr[layout.element_row(e)];
        let (elem_base, pl_entry) = (first_entry(0), row_ptr[layout.pl_row()]);
        let per = (pl_entry - elem_base) / ne;
        let r0 = layout.element_row(0);
        let repeats = per * ne == pl_entry - elem_base
            && (0..ne).all(|e| {
                let r = layout.element_row(e);
                row_ptr[r] == elem_base + e * per
                    && (0..=NODE_UNKNOWNS)
                        .all(|i| row_ptr[r + i] - row_ptr[r] == row_ptr[r0 + i] - row_ptr[r0])
            });
        if !repeats {
            let column = |k: usize| {
                if k < elem_base || k >= pl_entry {
                    column(k)
                } else {
                    let e = (k - elem_base) / per.max(1);
                    layout.node_offset(e) + element_column(k - first_entry(e))
                }
            };
            return BandedSolver::with_columns(layout, row_ptr, column);
        }
        // In `with_columns`' order: the P0 rows, the elements, the PL rows.
        let mut ends = Vec::with_capacity(elem_base + row_ptr[n] - pl_entry);
        for r in 0..windows.p0_end_rows {
            let (p, base) = windows.p0_end_row(r);
            for k in row_ptr[r]..row_ptr[r + 1] {
                ends.push(in_band(p, base, r, column(k))?);
            }
        }
        // Element `e`'s entries relative to its window's slot.
        let relative = |e: usize| -> Result<Vec<u32>, PatternError> {
            let p = windows.panels[e];
            let mut map = Vec::with_capacity(per);
            for local in 0..NODE_UNKNOWNS {
                let r = layout.element_row(e) + local;
                for k in row_ptr[r]..row_ptr[r + 1] {
                    let c = layout.node_offset(e) + element_column(k - first_entry(e));
                    debug_assert_eq!(c, column(k), "the element pattern's column of entry {k}");
                    map.push(in_band(p, local * p.cols, r, c)?);
                }
            }
            Ok(map)
        };
        // Every window after the first has the same columns at the same
        // place relative to its element's first node: element 1 stands
        // for all of them, as `Destinations::compress` finds.
        let first = relative(0)?;
        let rest = if ne >= 2 { relative(1)? } else { first.clone() };
        for r in layout.pl_row()..n {
            let (p, base) = windows.pl_end_row(r - layout.pl_row());
            for k in row_ptr[r]..row_ptr[r + 1] {
                ends.push(in_band(p, base, r, column(k))?);
            }
        }
        let dest = Destinations::Periodic {
            ends,
            elem_base,
            pl_entry,
            first,
            rest,
        };
        Ok(BandedSolver::of_windows(layout, row_ptr, windows, dest))
    }

    /// The solver of `windows` with the map `dest`, its buffers allocated.
    fn of_windows(
        layout: Layout,
        row_ptr: &[usize],
        windows: Windows,
        dest: Destinations,
    ) -> BandedSolver {
        let n = layout.unknowns();
        let Windows {
            panels,
            ends_offset,
            store_len,
            pivots,
            p0_end_rows,
        } = windows;
        let pl_end_rows = n - layout.pl_row();
        let max_rows = panels.iter().map(|p| p.rows).max().unwrap_or(0);
        let max_cols = panels.iter().map(|p| p.cols).max().unwrap_or(0);
        let max_slot = panels.iter().map(Panel::slot_len).max().unwrap_or(0);
        BandedSolver {
            n,
            panels,
            store: vec![0.0; store_len],
            ends_offset,
            p0_end_rows,
            pl_row: layout.pl_row(),
            work: vec![0.0; max_rows * max_cols],
            pack: vec![0.0; max_slot],
            pivot: vec![0; pivots],
            dest,
            z: vec![0.0; n],
            y: vec![0.0; max_rows],
            end_rhs: vec![0.0; p0_end_rows + pl_end_rows],
            forwarded: false,
            isa: detect_isa(),
            progress: Progress::new(),
            factorizations: 0,
            bottom: None,
            middle: Middle::default(),
            two_sided_factors: false,
            layout,
            pl_entry: row_ptr[layout.pl_row()],
            entries: row_ptr[n],
        }
    }

    /// Name of the copy of the panel kernels in use ("portable", "avx2+fma",
    /// "avx512"), for benchmark reports.
    pub fn instruction_set(&self) -> &'static str {
        match self.isa.level() {
            IsaLevel::Portable => "portable",
            IsaLevel::Avx2Fma => "avx2+fma",
            IsaLevel::Avx512 => "avx512",
        }
    }

    /// Uses the AVX2 copy even where AVX-512 is there (benchmarks compare them).
    pub fn prefer_avx2(&mut self) {
        self.isa = self.isa.at_most(IsaLevel::Avx2Fma);
    }

    /// Number of unknowns.
    pub fn unknowns(&self) -> usize {
        self.n
    }

    /// Doubles held by the factors (for memory reports).
    pub fn stored_values(&self) -> usize {
        self.store.len()
    }

    /// Multiply-adds of one factorisation if every panel entry were nonzero:
    /// the dense block-banded elimination of this band, for the cost floor.
    pub fn dense_factor_multiply_adds(&self) -> usize {
        self.panels
            .iter()
            .map(|p| {
                (0..p.pivots)
                    .map(|j| (p.rows - j - 1) * (p.cols - j))
                    .sum::<usize>()
            })
            .sum()
    }

    /// Multiply-adds of one dense solve (forward and back substitution).
    pub fn dense_solve_multiply_adds(&self) -> usize {
        self.panels
            .iter()
            .map(|p| {
                let forward: usize = (0..p.rows).map(|i| i.min(p.pivots)).sum();
                let back: usize = (0..p.pivots).map(|j| p.cols - j).sum();
                forward + back
            })
            .sum()
    }

    /// Factors the matrix with these values (CSR of `J`, the pattern given to
    /// [`BandedSolver::new`]); returns the sign of `det J` (`+1`, `-1`). As in
    /// [`super::linear`], a pivot at or below [`PIVOT_RTOL`] times the largest
    /// counts as zero: the matrix is singular.
    pub fn factor(&mut self, vals: &[f64]) -> Result<f64, LinearError> {
        // Every raw row gets its structural zeros, then the values.
        let ne = self.panels.len() - 1;
        for p in &self.panels[..ne] {
            self.store[p.offset..p.offset + NODE_UNKNOWNS * p.cols].fill(0.0);
        }
        self.store[self.ends_offset..].fill(0.0);
        let panels = &self.panels;
        self.dest
            .scatter(vals, &mut self.store, |e| panels[e].offset);
        self.factor_assembled()
    }

    /// Factors the values last written by an [`Assembly`] sink (or by
    /// [`BandedSolver::factor`]).
    pub fn factor_assembled(&mut self) -> Result<f64, LinearError> {
        self.progress = Progress::new();
        self.forwarded = false;
        self.two_sided_factors = false;
        self.finish(false)
    }

    /// A sink for [`System::evaluate_into`](crate::assembly::System::evaluate_into)
    /// that writes the assembled rows into the solver. With `eliminate`, each
    /// window is factored as soon as its element has been written (while it
    /// is in cache) and [`Assembly::finish`] completes the factorisation;
    /// without, the rows wait in the store and
    /// [`BandedSolver::factor_assembled`] factors later.
    pub fn assembly(&mut self, eliminate: bool) -> Assembly<'_> {
        self.progress = Progress::new();
        self.forwarded = false;
        self.two_sided_factors = false;
        Assembly {
            solver: self,
            eliminate,
            forward: false,
        }
    }

    /// [`BandedSolver::assembly`] with elimination, which also runs the
    /// forward substitution of the Newton step `J dx = -r` (`r` the scaled
    /// residual handed over with the rows) while each window is in cache;
    /// [`BandedSolver::solve_forwarded`] then only substitutes back.
    pub fn assembly_forward(&mut self) -> Assembly<'_> {
        self.progress = Progress::new();
        self.forwarded = false;
        self.two_sided_factors = false;
        Assembly {
            solver: self,
            eliminate: true,
            forward: true,
        }
    }

    /// The Newton step `dx = -J⁻¹ r` for the residual `r` of the last
    /// [`BandedSolver::assembly_forward`], by back substitution; `false` (and
    /// `dx` untouched) when the last factorisation did not forward-substitute
    /// a residual. The same numbers as `dx = -r` and [`BandedSolver::solve`].
    pub fn solve_forwarded(&mut self, dx: &mut [f64]) -> bool {
        if !self.forwarded || self.two_sided_factors || dx.len() != self.n {
            return false;
        }
        #[cfg(target_arch = "x86_64")]
        match self.isa.level() {
            // SAFETY: each copy is chosen only when the CPU reports its features.
            IsaLevel::Avx2Fma => {
                unsafe { self.back_avx2(dx) };
                return true;
            }
            IsaLevel::Avx512 => {
                unsafe { self.back_avx512(dx) };
                return true;
            }
            IsaLevel::Portable => {}
        }
        self.back(dx);
        true
    }

    /// Factors the remaining panels and checks the pivots.
    fn finish(&mut self, forward: bool) -> Result<f64, LinearError> {
        while self.progress.next < self.panels.len() && self.progress.error.is_none() {
            self.factor_next(NewRows::Store, forward);
        }
        self.factorizations += 1;
        let Progress {
            sign,
            pivots,
            error,
            ..
        } = self.progress;
        if let Some(e) = error {
            return Err(e);
        }
        if pivots.smallest <= PIVOT_RTOL * pivots.largest {
            return Err(LinearError::Singular { index: pivots.at });
        }
        self.forwarded = forward;
        Ok(sign)
    }

    /// Factors panel `progress.next` in `work`: its carried rows are already
    /// at the top (the previous window's Schur complement); its new rows come
    /// as `rows` says (the element block handed over by the assembly, the
    /// block already scaled into the window, or the raw rows in the store),
    /// and, for the first and last windows, the end rows. With `forward`,
    /// the right-hand side in `y` is reduced alongside.
    fn factor_next(&mut self, rows: NewRows, forward: bool) {
        #[cfg(target_arch = "x86_64")]
        match self.isa.level() {
            // SAFETY: each copy is chosen only when the CPU reports its features.
            IsaLevel::Avx2Fma => return unsafe { self.factor_next_avx2(rows, forward) },
            IsaLevel::Avx512 => return unsafe { self.factor_next_avx512(rows, forward) },
            IsaLevel::Portable => {}
        }
        self.factor_next_in(rows, forward)
    }

    /// [`BandedSolver::factor_next`] with the window's copies in and out
    /// and its forward substitution in wide vectors (the same arithmetic:
    /// nothing is fused that the portable copy does not fuse).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn factor_next_avx2(&mut self, rows: NewRows, forward: bool) {
        self.factor_next_in(rows, forward)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    fn factor_next_avx512(&mut self, rows: NewRows, forward: bool) {
        self.factor_next_in(rows, forward)
    }

    #[inline(always)]
    fn factor_next_in(&mut self, new_rows: NewRows, forward: bool) {
        let k = self.progress.next;
        self.progress.next += 1;
        let p = self.panels[k];
        let ne = self.panels.len() - 1;
        let c = p.cols;
        let work = &mut self.work[..p.rows * c];
        // New rows: P0 rows, element rows, PL rows, as the window has them.
        let mut at = p.carry;
        if k == 0 {
            let m = self.p0_end_rows;
            let raw = &self.store[self.ends_offset..self.ends_offset + m * c];
            work[..m * c].copy_from_slice(raw);
            if forward {
                self.y[..m].copy_from_slice(&self.end_rhs[..m]);
            }
            at = m;
        }
        if k < ne {
            let rows = &mut work[at * c..(at + NODE_UNKNOWNS) * c];
            match new_rows {
                NewRows::InPlace => {}
                NewRows::Store => {
                    rows.copy_from_slice(&self.store[p.offset..p.offset + NODE_UNKNOWNS * c]);
                }
                NewRows::Block(block) => {
                    if c == ELEMENT_INPUTS {
                        rows.copy_from_slice(block);
                    } else {
                        // The first window with the gauge: column 0 is tau,
                        // which no element row touches.
                        let shift = c - ELEMENT_INPUTS;
                        for (dst, src) in rows
                            .chunks_exact_mut(c)
                            .zip(block.chunks_exact(ELEMENT_INPUTS))
                        {
                            dst[..shift].fill(0.0);
                            dst[shift..].copy_from_slice(src);
                        }
                    }
                }
            }
        } else {
            let m = p.rows - p.carry;
            let start = self.ends_offset + self.p0_end_rows * self.panels[0].cols;
            work[at * c..(at + m) * c].copy_from_slice(&self.store[start..start + m * c]);
            if forward {
                self.y[at..at + m].copy_from_slice(&self.end_rhs[self.p0_end_rows..]);
            }
        }
        // The slot of a window a few ahead, so that its cache lines are
        // here, owned, when its factors are written: on a large mesh the
        // store is not in cache, and each line written would first be read
        // from memory while the elimination waits.
        if let Some(q) = self.panels.get(k + SLOT_PREFETCH_WINDOWS) {
            prefetch(&self.store[q.offset..q.offset + q.slot_len()]);
        }
        let piv = &mut self.pivot[p.pivot_offset..p.pivot_offset + p.pivots];
        match factor_panel(self.isa, work, c, p.pivots, piv) {
            Ok(range) => {
                let pr = &mut self.progress;
                pr.sign *= range.sign;
                if range.smallest < pr.pivots.smallest {
                    pr.pivots.smallest = range.smallest;
                    pr.pivots.at = p.first_col + range.at;
                }
                pr.pivots.largest = pr.pivots.largest.max(range.largest);
            }
            Err(j) => {
                self.progress.error = Some(LinearError::Singular {
                    index: p.first_col + j,
                });
                return;
            }
        }
        // What the solves need leaves the window: the pivot rows, the
        // multipliers of the carried rows.
        store_window(&p, work, &mut self.store, &mut self.pack);
        if forward {
            forward_window(
                &p,
                &self.pivot[p.pivot_offset..p.pivot_offset + p.pivots],
                work,
                &mut self.y,
                &mut self.z,
            );
        }
        // The carried rows' Schur complement becomes the top of the next
        // window: its first column block, zero beyond.
        if k < ne {
            carry_up(&p, self.panels[k + 1].cols, &mut self.work);
        }
    }

    /// Solves `J x = rhs` in place with the last factorisation.
    pub fn solve(&mut self, rhs: &mut [f64]) {
        // `z` is about to hold this right-hand side's forward substitution.
        self.forwarded = false;
        if self.two_sided_factors {
            self.solve_two_sided(rhs);
            return;
        }
        #[cfg(target_arch = "x86_64")]
        match self.isa.level() {
            // SAFETY: each copy is chosen only when the CPU reports its features.
            IsaLevel::Avx2Fma => return unsafe { self.solve_avx2(rhs) },
            IsaLevel::Avx512 => return unsafe { self.solve_avx512(rhs) },
            IsaLevel::Portable => {}
        }
        self.solve_in(rhs)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn solve_avx2(&mut self, rhs: &mut [f64]) {
        self.solve_in(rhs)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    fn solve_avx512(&mut self, rhs: &mut [f64]) {
        self.solve_in(rhs)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn back_avx2(&mut self, x: &mut [f64]) {
        self.back(x)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    fn back_avx512(&mut self, x: &mut [f64]) {
        self.back(x)
    }

    #[inline(always)]
    fn solve_in(&mut self, rhs: &mut [f64]) {
        let y = &mut self.y;
        // Forward: P, then L, window by window; the non-pivot rows carry on.
        for (k, p) in self.panels.iter().enumerate() {
            if k > 0 {
                let q = self.panels[k - 1];
                y.copy_within(q.pivots..q.rows, 0);
            }
            let m = p.rows;
            y[p.carry..m].copy_from_slice(&rhs[p.first_row..p.first_row + m - p.carry]);
            let piv = &self.pivot[p.pivot_offset..p.pivot_offset + p.pivots];
            for (j, &r) in piv.iter().enumerate() {
                y.swap(j, r as usize);
            }
            let y = &mut y[..m];
            forward_lower(p, &self.store, y);
            self.z[p.first_col..p.first_col + p.pivots].copy_from_slice(&y[..p.pivots]);
        }
        self.back(rhs);
    }

    /// Back substitution with `U` from `z`, last window first; a window's
    /// columns are its block and the next, contiguous in the unknowns. Each
    /// row's sum is split as in [`back_window`]: the next block's part does
    /// not wait for the pivots solved just before, so only the sum over the
    /// window's own pivots is on the chain from one pivot to the next.
    #[inline(always)]
    fn back(&self, x: &mut [f64]) {
        for (k, p) in self.panels.iter().enumerate().rev() {
            // Large meshes: the factors come from memory, walked downwards.
            if let Some(q) = k.checked_sub(PREFETCH_WINDOWS).map(|i| self.panels[i]) {
                prefetch(&self.store[q.offset..q.offset + q.upper_len()]);
            }
            let a = &self.store[p.offset..p.offset + p.upper_len()];
            let x = &mut x[p.first_col..p.first_col + p.cols];
            let z = &self.z[p.first_col..p.first_col + p.pivots];
            let (own, next) = x.split_at_mut(p.pivots);
            back_packed(a, p.cols, z, own, next);
        }
    }
}

/// The forward substitution of one factored window (in `work`) on `y`: the
/// row swaps, then `L`; stores the pivot rows' results in `z` and moves the
/// carried rows' to the front of `y` for the next window. The same
/// operations, in the same order, as the forward sweep of
/// [`BandedSolver::solve`].
#[inline(always)]
fn forward_window(p: &Panel, piv: &[u32], work: &[f64], y: &mut [f64], z: &mut [f64]) {
    for (j, &r) in piv.iter().enumerate() {
        y.swap(j, r as usize);
    }
    {
        let y = &mut y[..p.rows];
        for (i, row) in work[..p.pivots * p.cols]
            .chunks_exact(p.cols)
            .enumerate()
            .skip(1)
        {
            let (done, rest) = y.split_at_mut(i);
            rest[0] -= dot(&row[..i], done);
        }
        let (done, rest) = y.split_at_mut(p.pivots);
        for (row, yi) in work[p.pivots * p.cols..]
            .chunks_exact(p.cols)
            .zip(rest.iter_mut())
        {
            *yi -= dot(&row[..p.pivots], done);
        }
    }
    z[p.first_col..p.first_col + p.pivots].copy_from_slice(&y[..p.pivots]);
    y.copy_within(p.pivots..p.rows, 0);
}

impl Progress {
    fn merge(&mut self, range: Pivots, first_col: usize) {
        self.sign *= range.sign;
        if range.smallest < self.pivots.smallest {
            self.pivots.smallest = range.smallest;
            self.pivots.at = first_col + range.at;
        }
        self.pivots.largest = self.pivots.largest.max(range.largest);
    }
}

/// Sign and magnitude range of a set of pivots.
#[derive(Clone, Copy, Debug)]
struct Pivots {
    sign: f64,
    smallest: f64,
    largest: f64,
    /// Index of the smallest.
    at: usize,
}

impl Default for Pivots {
    fn default() -> Self {
        Pivots {
            sign: 1.0,
            smallest: f64::INFINITY,
            largest: 0.0,
            at: 0,
        }
    }
}

/// How many windows ahead the back substitution asks for its factors: a
/// window's `U` is 49 cache lines, substituted in well under a microsecond,
/// so two windows cover the latency of memory.
const PREFETCH_WINDOWS: usize = 2;

/// How many windows ahead [`BandedSolver::factor_next`] asks for the slot
/// its factors will be written to.
const SLOT_PREFETCH_WINDOWS: usize = 2;

/// Asks for the cache lines of `v` ahead of their use (no effect on the
/// results; nothing on CPUs other than x86_64).
#[inline(always)]
fn prefetch(v: &[f64]) {
    #[cfg(target_arch = "x86_64")]
    for line in v.chunks(8) {
        // SAFETY: a prefetch is a hint; it does not fault or change memory,
        // and the address is inside `v`.
        unsafe {
            std::arch::x86_64::_mm_prefetch::<{ std::arch::x86_64::_MM_HINT_T0 }>(
                line.as_ptr().cast(),
            )
        };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = v;
}

/// `a · b` with four partial sums: the substitutions' dot products are short
/// (at most 28) and a single running sum would wait on every addition.
#[inline(always)]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let (ca, cb) = (a.chunks_exact(4), b.chunks_exact(4));
    let tail: f64 = ca
        .remainder()
        .iter()
        .zip(cb.remainder())
        .map(|(x, y)| x * y)
        .sum();
    let mut acc = [0.0; 4];
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}
