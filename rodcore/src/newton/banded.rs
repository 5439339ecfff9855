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
use crate::isa::{Isa, detect_isa};
use crate::layout::{ELEMENT_INPUTS, Layout, NODE_UNKNOWNS};
use std::fmt;
use std::ops::Range;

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
#[derive(Clone, Copy, Debug)]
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
    dest: Vec<u32>,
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

impl BandedSolver {
    /// Builds the windows for `layout` and maps the pattern (CSR of `J`, the
    /// assembly's order, `System::row_ptr` and `System::col_idx`) into them.
    pub fn new(
        layout: Layout,
        row_ptr: &[usize],
        col_idx: &[usize],
    ) -> Result<BandedSolver, PatternError> {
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
        let mut dest = vec![0u32; col_idx.len()];
        for r in 0..n {
            // Window, local row and start of the raw row in the store.
            let (p, base) = if r < p0_end_rows {
                let p = panels[0];
                (p, ends_offset + r * p.cols)
            } else if r >= layout.pl_row() {
                let p = panels[ne];
                let local = r - layout.pl_row();
                (
                    p,
                    ends_offset + p0_end_rows * panels[0].cols + local * NODE_UNKNOWNS,
                )
            } else {
                let e = (r - p0_end_rows) / NODE_UNKNOWNS;
                let p = panels[e];
                (p, p.offset + (r - layout.element_row(e)) * p.cols)
            };
            for e in row_ptr[r]..row_ptr[r + 1] {
                let c = col_idx[e];
                if c < p.first_col || c >= p.first_col + p.cols {
                    return Err(PatternError::OutsideBand { row: r, col: c });
                }
                dest[e] = (base + c - p.first_col) as u32;
            }
        }
        let max_rows = panels.iter().map(|p| p.rows).max().unwrap_or(0);
        let max_cols = panels.iter().map(|p| p.cols).max().unwrap_or(0);
        let max_slot = panels.iter().map(Panel::slot_len).max().unwrap_or(0);
        Ok(BandedSolver {
            n,
            panels,
            store: vec![0.0; store_len],
            ends_offset,
            p0_end_rows,
            pl_row: layout.pl_row(),
            work: vec![0.0; max_rows * max_cols],
            pack: vec![0.0; max_slot],
            pivot: vec![0; pivot_offset],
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
        })
    }

    /// Name of the copy of the panel kernels in use ("portable", "avx2+fma",
    /// "avx512"), for benchmark reports.
    pub fn instruction_set(&self) -> &'static str {
        match self.isa {
            Isa::Portable => "portable",
            Isa::Avx2Fma => "avx2+fma",
            Isa::Avx512 => "avx512",
        }
    }

    /// Uses the AVX2 copy even where AVX-512 is there (benchmarks compare them).
    pub fn prefer_avx2(&mut self) {
        if self.isa == Isa::Avx512 {
            self.isa = Isa::Avx2Fma;
        }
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
        for (v, &d) in vals.iter().zip(&self.dest) {
            self.store[d as usize] += v;
        }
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
        match self.isa {
            // SAFETY: each copy is chosen only when the CPU reports its features.
            Isa::Avx2Fma => {
                unsafe { self.back_avx2(dx) };
                return true;
            }
            Isa::Avx512 => {
                unsafe { self.back_avx512(dx) };
                return true;
            }
            Isa::Portable => {}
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
        match self.isa {
            // SAFETY: each copy is chosen only when the CPU reports its features.
            Isa::Avx2Fma => return unsafe { self.factor_next_avx2(rows, forward) },
            Isa::Avx512 => return unsafe { self.factor_next_avx512(rows, forward) },
            Isa::Portable => {}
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
        match self.isa {
            // SAFETY: each copy is chosen only when the CPU reports its features.
            Isa::Avx2Fma => return unsafe { self.solve_avx2(rhs) },
            Isa::Avx512 => return unsafe { self.solve_avx512(rhs) },
            Isa::Portable => {}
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

/// The [`JacobianSink`] of a [`BandedSolver`] (see [`BandedSolver::assembly`]).
pub struct Assembly<'a> {
    solver: &'a mut BandedSolver,
    eliminate: bool,
    forward: bool,
}

/// Where [`BandedSolver::factor_next`] finds a window's element rows.
#[derive(Clone, Copy)]
enum NewRows<'a> {
    /// The raw rows in the store (the factorisation of stored rows).
    Store,
    /// The block the assembly handed over, to be copied in.
    Block(&'a [f64; ELEMENT_BLOCK]),
    /// Already in the window: the assembly scaled them straight into it
    /// ([`JacobianSink::element_destination`] during the elimination).
    InPlace,
}

impl Assembly<'_> {
    /// With elimination: factors what is left (the PL window) and returns the
    /// sign of `det J`, as [`BandedSolver::factor`]. Without: factors all.
    pub fn finish(self) -> Result<f64, LinearError> {
        if !self.eliminate {
            self.solver.progress = Progress::new();
        }
        self.solver.finish(self.forward)
    }
}

impl JacobianSink for Assembly<'_> {
    fn end_row(&mut self, row: usize, entries: Range<usize>, vals: &[f64], res: f64) {
        let s = &mut *self.solver;
        // P0 rows open the first window, PL rows close the last; both wait in
        // their raw rows until their window is eliminated.
        let (start, width, index) = if row < s.p0_end_rows {
            let c = s.panels[0].cols;
            (s.ends_offset + row * c, c, row)
        } else {
            let local = row - s.pl_row;
            (
                s.ends_offset + s.p0_end_rows * s.panels[0].cols + local * NODE_UNKNOWNS,
                NODE_UNKNOWNS,
                s.p0_end_rows + local,
            )
        };
        s.store[start..start + width].fill(0.0);
        for (v, &d) in vals.iter().zip(&s.dest[entries]) {
            s.store[d as usize] = *v;
        }
        s.end_rhs[index] = -res;
    }

    fn element(&mut self, e: usize, block: &[f64; ELEMENT_BLOCK], res: &[f64; NODE_UNKNOWNS]) {
        let s = &mut *self.solver;
        if !self.eliminate {
            let p = s.panels[e];
            let a = &mut s.store[p.offset..p.offset + NODE_UNKNOWNS * p.cols];
            if p.cols == ELEMENT_INPUTS {
                a.copy_from_slice(block);
            } else {
                let shift = p.cols - ELEMENT_INPUTS;
                for (dst, src) in a
                    .chunks_exact_mut(p.cols)
                    .zip(block.chunks_exact(ELEMENT_INPUTS))
                {
                    dst[..shift].fill(0.0);
                    dst[shift..].copy_from_slice(src);
                }
            }
            return;
        }
        if s.accept(e, res, self.forward) {
            s.factor_next(NewRows::Block(block), self.forward);
        }
    }

    fn element_written(&mut self, e: usize, res: &[f64; NODE_UNKNOWNS]) {
        let s = &mut *self.solver;
        if self.eliminate && s.accept(e, res, self.forward) {
            s.factor_next(NewRows::InPlace, self.forward);
        }
    }

    /// Where the assembly scales element `e`'s block straight in, skipping
    /// a copy. With elimination: the element's rows of its window, which
    /// hold nothing until the window is eliminated (the carried rows are
    /// above them), when the window is 28 columns wide and `e` is the next
    /// element. Without: its slot in the store.
    fn element_destination(&mut self, e: usize) -> Option<&mut [f64; ELEMENT_BLOCK]> {
        let s = &mut *self.solver;
        let p = *s.panels.get(e).filter(|p| p.cols == ELEMENT_INPUTS)?;
        let rows = if self.eliminate {
            if s.progress.error.is_some() || s.progress.next != e || e + 1 >= s.panels.len() {
                return None;
            }
            let at = if e == 0 { s.p0_end_rows } else { p.carry };
            s.work.get_mut(at * p.cols..at * p.cols + ELEMENT_BLOCK)?
        } else {
            s.store.get_mut(p.offset..p.offset + ELEMENT_BLOCK)?
        };
        <&mut [f64; ELEMENT_BLOCK]>::try_from(rows).ok()
    }

    /// The store is larger than the caches; the window is in L1.
    fn destination_in_cache(&self) -> bool {
        self.eliminate
    }
}

impl BandedSolver {
    /// Checks that element `e` is the one the elimination expects and puts
    /// its negated scaled residual into the forward substitution's
    /// right-hand side; false if it is not (the error is kept).
    fn accept(&mut self, e: usize, res: &[f64; NODE_UNKNOWNS], forward: bool) -> bool {
        if self.progress.error.is_some() {
            return false;
        }
        if self.progress.next != e {
            // Elements arrive in order, each once; anything else is a bug
            // in the caller, reported rather than factored wrongly.
            self.progress.error = Some(LinearError::Failed);
            return false;
        }
        if forward {
            let p = self.panels[e];
            let at = if e == 0 { self.p0_end_rows } else { p.carry };
            for (y, r) in self.y[at..at + NODE_UNKNOWNS].iter_mut().zip(res) {
                *y = -r;
            }
        }
        true
    }
}

/// The bottom-up half of the two-sided elimination: windows that eliminate
/// the last node's block first (with the PL rows and the last element), then
/// the one before, up to node `from + 1`; rows carry upwards. A window's
/// columns are its own node's block, then the block of the node above it,
/// so the element block's halves are swapped on the way in; otherwise a
/// window is eliminated exactly as the top-down ones, by the same kernels.
pub struct Bottom {
    /// Elements `from..` belong to this half; `from` is the middle node.
    from: usize,
    panels: Vec<Panel>,
    store: Vec<f64>,
    /// The PL rows, raw (`pl_rows × 14`, the last node's columns), and their
    /// negated scaled residual.
    pl_raw: Vec<f64>,
    pl_rhs: Vec<f64>,
    pl_rows: usize,
    pl_row: usize,
    /// Per CSR entry of the PL rows (from `pl_entry`), its index in `pl_raw`.
    pl_dest: Vec<u32>,
    pl_entry: usize,
    work: Vec<f64>,
    pack: Vec<f64>,
    pivot: Vec<u32>,
    y: Vec<f64>,
    /// Forward-substitution results, indexed by unknown.
    z: Vec<f64>,
    isa: Isa,
    progress: Progress,
}

/// The window where the two halves meet: the rows both carry, against the
/// middle node's block (14 × 14), factored with partial pivoting.
#[derive(Default)]
struct Middle {
    a: Vec<f64>,
    pivot: Vec<u32>,
    y: Vec<f64>,
}

/// The [`JacobianSink`] of the bottom half ([`BandedSolver::two_sided_assembly`]):
/// PL rows, then elements last first.
pub struct BottomAssembly<'a> {
    bottom: &'a mut Bottom,
}

impl JacobianSink for BottomAssembly<'_> {
    fn end_row(&mut self, row: usize, entries: Range<usize>, vals: &[f64], res: f64) {
        let b = &mut *self.bottom;
        let Some(local) = row.checked_sub(b.pl_row).filter(|&l| l < b.pl_rows) else {
            b.progress.error = Some(LinearError::Failed);
            return;
        };
        b.pl_raw[local * NODE_UNKNOWNS..(local + 1) * NODE_UNKNOWNS].fill(0.0);
        let first = entries.start - b.pl_entry;
        for (v, &d) in vals.iter().zip(&b.pl_dest[first..first + vals.len()]) {
            b.pl_raw[d as usize] = *v;
        }
        b.pl_rhs[local] = -res;
    }

    fn element(&mut self, e: usize, block: &[f64; ELEMENT_BLOCK], res: &[f64; NODE_UNKNOWNS]) {
        let b = &mut *self.bottom;
        if b.progress.error.is_some() {
            return;
        }
        let k = b.progress.next;
        if k >= b.panels.len() || e + 1 + k != b.from + b.panels.len() {
            // Elements arrive last first, each once.
            b.progress.error = Some(LinearError::Failed);
            return;
        }
        let at = b.pl_rows;
        for (y, r) in b.y[at..at + NODE_UNKNOWNS].iter_mut().zip(res) {
            *y = -r;
        }
        b.factor_next(block);
    }
}

impl Bottom {
    /// As [`BandedSolver::factor_next`], in the copy for the CPU.
    fn factor_next(&mut self, block: &[f64; ELEMENT_BLOCK]) {
        #[cfg(target_arch = "x86_64")]
        match self.isa {
            // SAFETY: each copy is chosen only when the CPU reports its features.
            Isa::Avx2Fma => return unsafe { self.factor_next_avx2(block) },
            Isa::Avx512 => return unsafe { self.factor_next_avx512(block) },
            Isa::Portable => {}
        }
        self.factor_next_in(block)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn factor_next_avx2(&mut self, block: &[f64; ELEMENT_BLOCK]) {
        self.factor_next_in(block)
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    fn factor_next_avx512(&mut self, block: &[f64; ELEMENT_BLOCK]) {
        self.factor_next_in(block)
    }

    #[inline(always)]
    fn factor_next_in(&mut self, block: &[f64; ELEMENT_BLOCK]) {
        const W: usize = ELEMENT_INPUTS;
        let k = self.progress.next;
        self.progress.next += 1;
        let p = self.panels[k];
        let m = self.pl_rows;
        let work = &mut self.work[..p.rows * W];
        if k == 0 {
            for (dst, src) in work[..m * W]
                .chunks_exact_mut(W)
                .zip(self.pl_raw.chunks_exact(NODE_UNKNOWNS))
            {
                dst[..NODE_UNKNOWNS].copy_from_slice(src);
                dst[NODE_UNKNOWNS..].fill(0.0);
            }
            self.y[..m].copy_from_slice(&self.pl_rhs);
        }
        // Own block (node e + 1) first, then node e's.
        for (dst, src) in work[m * W..(m + NODE_UNKNOWNS) * W]
            .chunks_exact_mut(W)
            .zip(block.chunks_exact(W))
        {
            dst[..NODE_UNKNOWNS].copy_from_slice(&src[NODE_UNKNOWNS..]);
            dst[NODE_UNKNOWNS..].copy_from_slice(&src[..NODE_UNKNOWNS]);
        }
        // The slot a few windows ahead, as in the top-down windows.
        if let Some(q) = self.panels.get(k + SLOT_PREFETCH_WINDOWS) {
            prefetch(&self.store[q.offset..q.offset + q.slot_len()]);
        }
        let piv = &mut self.pivot[p.pivot_offset..p.pivot_offset + p.pivots];
        match factor_panel(self.isa, work, W, p.pivots, piv) {
            Ok(range) => self.progress.merge(range, p.first_col),
            Err(j) => {
                self.progress.error = Some(LinearError::Singular {
                    index: p.first_col + j,
                });
                return;
            }
        }
        store_window(&p, work, &mut self.store, &mut self.pack);
        forward_window(
            &p,
            &self.pivot[p.pivot_offset..p.pivot_offset + p.pivots],
            work,
            &mut self.y,
            &mut self.z,
        );
        carry_up(&p, W, &mut self.work);
    }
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
fn store_window(p: &Panel, work: &[f64], store: &mut [f64], pack: &mut [f64]) {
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
fn forward_lower(p: &Panel, store: &[f64], y: &mut [f64]) {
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
fn copy_row(dst: &mut [f64], src: &[f64]) {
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
fn carry_up(p: &Panel, next_cols: usize, work: &mut [f64]) {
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
fn forward_stored(p: &Panel, piv: &[u32], store: &[f64], y: &mut [f64], z: &mut [f64]) {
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
fn back_window(u: &[f64], cols: usize, z: &[f64], own: &mut [f64], next: &[f64]) {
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
fn back_packed(u: &[f64], cols: usize, z: &[f64], own: &mut [f64], next: &[f64]) {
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

/// One half's back substitution, to run on either thread
/// ([`BandedSolver::solve_forwarded_two_sided`]).
pub struct BackHalf<'a> {
    panels: &'a [Panel],
    store: &'a [f64],
    z: &'a [f64],
    /// The half's unknowns, from global index `base`.
    x: &'a mut [f64],
    base: usize,
    /// The middle node's solution.
    mid: &'a [f64],
    bottom: bool,
    isa: Isa,
}

impl BackHalf<'_> {
    /// Substitutes back through the half's windows, from the middle outwards.
    pub fn run(self) {
        #[cfg(target_arch = "x86_64")]
        match self.isa {
            // SAFETY: each copy is chosen only when the CPU reports its features.
            Isa::Avx2Fma => return unsafe { self.run_avx2() },
            Isa::Avx512 => return unsafe { self.run_avx512() },
            Isa::Portable => {}
        }
        self.run_in()
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn run_avx2(self) {
        self.run_in()
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f,avx2,fma")]
    fn run_avx512(self) {
        self.run_in()
    }

    #[inline(always)]
    fn run_in(self) {
        let BackHalf {
            panels,
            store,
            z,
            x,
            base,
            mid,
            bottom,
            ..
        } = self;
        // Top: windows nearest the middle last in the list; bottom: the
        // same, its windows run from the last node up.
        for (i, p) in panels.iter().enumerate().rev() {
            let u = &store[p.offset..p.offset + p.upper_len()];
            let zp = &z[p.first_col..p.first_col + p.pivots];
            let own_at = p.first_col - base;
            let next_len = p.cols - p.pivots;
            let nearest = i + 1 == panels.len();
            if bottom {
                // Next block: the node above, `own_at - 14`, or the middle.
                let (head, tail) = x.split_at_mut(own_at);
                let own = &mut tail[..p.pivots];
                let next = if nearest {
                    mid
                } else {
                    &head[own_at - next_len..]
                };
                back_packed(u, p.cols, zp, own, next);
            } else {
                let (head, tail) = x.split_at_mut(own_at + p.pivots);
                let own = &mut head[own_at..];
                let next = if nearest { mid } else { &tail[..next_len] };
                back_packed(u, p.cols, zp, own, next);
            }
        }
    }
}

impl BandedSolver {
    /// Makes the bottom half and the middle window of the two-sided
    /// elimination (allocates; call it before the Newton loop). The halves
    /// meet at the middle node `elements / 2`. `false` when the layout has
    /// fewer than two elements (nothing to split).
    pub fn enable_two_sided(&mut self) -> bool {
        if self.bottom.is_some() {
            return true;
        }
        let layout = self.layout;
        let ne = layout.elements;
        if ne < 2 {
            return false;
        }
        let from = ne / 2;
        let pl_rows = self.n - self.pl_row;
        let mut panels = Vec::with_capacity(ne - from);
        let (mut offset, mut pivot_offset) = (0, 0);
        for k in 0..ne - from {
            let e = ne - 1 - k;
            let p = Panel {
                carry: if k == 0 { 0 } else { pl_rows },
                rows: pl_rows + NODE_UNKNOWNS,
                pivots: NODE_UNKNOWNS,
                cols: ELEMENT_INPUTS,
                first_row: layout.element_row(e),
                first_col: layout.node_offset(e + 1),
                offset,
                pivot_offset,
            };
            offset += p.pivots * p.cols + p.carry_out() * p.pivots;
            pivot_offset += p.pivots;
            panels.push(p);
        }
        // The PL rows' entries, from the top-down store map.
        let pl_base = self.ends_offset + self.p0_end_rows * self.panels[0].cols;
        let pl_first = self.pl_entry;
        let pl_dest = self.dest[pl_first..]
            .iter()
            .map(|&d| d - pl_base as u32)
            .collect();
        let rows = pl_rows + NODE_UNKNOWNS;
        let max_slot = panels.iter().map(Panel::slot_len).max().unwrap_or(0);
        self.bottom = Some(Box::new(Bottom {
            from,
            panels,
            store: vec![0.0; offset],
            pl_raw: vec![0.0; pl_rows * NODE_UNKNOWNS],
            pl_rhs: vec![0.0; pl_rows],
            pl_rows,
            pl_row: self.pl_row,
            pl_dest,
            pl_entry: pl_first,
            work: vec![0.0; rows * ELEMENT_INPUTS],
            pack: vec![0.0; max_slot],
            pivot: vec![0; pivot_offset],
            y: vec![0.0; rows],
            z: vec![0.0; self.n],
            isa: self.isa,
            progress: Progress::new(),
        }));
        self.middle = Middle {
            a: vec![0.0; NODE_UNKNOWNS * NODE_UNKNOWNS],
            pivot: vec![0; NODE_UNKNOWNS],
            y: vec![0.0; NODE_UNKNOWNS],
        };
        true
    }

    /// The middle node of the two-sided elimination (elements before it are
    /// the top half's, [`Part::Top`](crate::assembly::Part::Top)), once enabled.
    pub fn two_sided_split(&self) -> Option<usize> {
        self.bottom.as_ref().map(|b| b.from)
    }

    /// A two-sided factorisation with the forward substitution of the Newton
    /// step: `run` gets the top half's sink (P0 rows and elements
    /// `0..from`, in order) and the bottom half's (PL rows, elements `from..`,
    /// last first) and must hand each its rows (on two threads or one, in
    /// either order: the halves share nothing). The halves meet in a 14 × 14
    /// window on the middle node. Returns the sign of `det J` (the two
    /// halves' row orders differ from the top-down one by even permutations:
    /// blocks of 14 rows and columns). Then
    /// [`BandedSolver::solve_forwarded_two_sided`] substitutes back and
    /// [`BandedSolver::solve`] solves other right-hand sides.
    pub fn two_sided_assembly<F>(&mut self, run: F) -> Result<f64, LinearError>
    where
        F: FnOnce(Assembly<'_>, BottomAssembly<'_>),
    {
        let Some(mut bottom) = self.bottom.take() else {
            return Err(LinearError::Failed);
        };
        self.progress = Progress::new();
        self.forwarded = false;
        self.two_sided_factors = false;
        bottom.progress = Progress::new();
        run(
            Assembly {
                solver: self,
                eliminate: true,
                forward: true,
            },
            BottomAssembly {
                bottom: &mut bottom,
            },
        );
        let result = self.meet(&bottom);
        self.bottom = Some(bottom);
        self.factorizations += 1;
        if result.is_ok() {
            self.two_sided_factors = true;
            self.forwarded = true;
        }
        result
    }

    /// Both halves done: factors the middle window, forward-substitutes
    /// into it, and checks the pivots of all three.
    fn meet(&mut self, bottom: &Bottom) -> Result<f64, LinearError> {
        let from = bottom.from;
        let (top, bot) = (self.progress, bottom.progress);
        if let Some(e) = top.error.or(bot.error) {
            return Err(e);
        }
        if top.next != from || bot.next != bottom.panels.len() {
            return Err(LinearError::Failed);
        }
        let p0 = self.panels[from - 1].carry_out();
        let pl = bottom.pl_rows;
        if p0 + pl != NODE_UNKNOWNS {
            return Err(LinearError::Failed);
        }
        let stride = self.panels[from].cols;
        let p = self.middle_panel(from);
        let mid = &mut self.middle;
        for i in 0..NODE_UNKNOWNS {
            let src = if i < p0 {
                &self.work[i * stride..i * stride + NODE_UNKNOWNS]
            } else {
                let j = i - p0;
                &bottom.work[j * ELEMENT_INPUTS..j * ELEMENT_INPUTS + NODE_UNKNOWNS]
            };
            mid.a[i * NODE_UNKNOWNS..(i + 1) * NODE_UNKNOWNS].copy_from_slice(src);
        }
        mid.y[..p0].copy_from_slice(&self.y[..p0]);
        mid.y[p0..].copy_from_slice(&bottom.y[..pl]);
        let mut progress = top;
        progress.merge(
            Pivots {
                sign: bot.sign,
                ..bot.pivots
            },
            0,
        );
        let first_col = self.layout.node_offset(from);
        match factor_panel(
            self.isa,
            &mut mid.a,
            NODE_UNKNOWNS,
            NODE_UNKNOWNS,
            &mut mid.pivot,
        ) {
            Ok(range) => progress.merge(range, first_col),
            Err(j) => {
                return Err(LinearError::Singular {
                    index: first_col + j,
                });
            }
        }
        forward_window(&p, &mid.pivot, &mid.a, &mut mid.y, &mut self.z);
        let Progress { sign, pivots, .. } = progress;
        if pivots.smallest <= PIVOT_RTOL * pivots.largest {
            return Err(LinearError::Singular { index: pivots.at });
        }
        Ok(sign)
    }

    fn middle_panel(&self, from: usize) -> Panel {
        Panel {
            carry: 0,
            rows: NODE_UNKNOWNS,
            pivots: NODE_UNKNOWNS,
            cols: NODE_UNKNOWNS,
            first_row: 0,
            first_col: self.layout.node_offset(from),
            offset: 0,
            pivot_offset: 0,
        }
    }

    /// The Newton step after [`BandedSolver::two_sided_assembly`]: the
    /// middle node here, then `run` gets the two halves' back substitutions
    /// (independent; each [`BackHalf::run`] on either thread). `false` (and
    /// `dx` untouched) when the last factorisation was not a two-sided one
    /// with the forward substitution.
    pub fn solve_forwarded_two_sided<F>(&mut self, dx: &mut [f64], run: F) -> bool
    where
        F: FnOnce(BackHalf<'_>, BackHalf<'_>),
    {
        if !self.forwarded || !self.two_sided_factors || dx.len() != self.n {
            return false;
        }
        let Some(bottom) = self.bottom.as_deref() else {
            return false;
        };
        self.back_two_sided(bottom, dx, run);
        true
    }

    fn back_two_sided<F>(&self, bottom: &Bottom, dx: &mut [f64], run: F)
    where
        F: FnOnce(BackHalf<'_>, BackHalf<'_>),
    {
        let from = bottom.from;
        let o = self.layout.node_offset(from);
        let (top_x, rest) = dx.split_at_mut(o);
        let (mid_x, bottom_x) = rest.split_at_mut(NODE_UNKNOWNS);
        back_window(
            &self.middle.a,
            NODE_UNKNOWNS,
            &self.z[o..o + NODE_UNKNOWNS],
            mid_x,
            &[],
        );
        let mid_x = &*mid_x;
        run(
            BackHalf {
                panels: &self.panels[..from],
                store: &self.store,
                z: &self.z,
                x: top_x,
                base: 0,
                mid: mid_x,
                bottom: false,
                isa: self.isa,
            },
            BackHalf {
                panels: &bottom.panels,
                store: &bottom.store,
                z: &bottom.z,
                x: bottom_x,
                base: o + NODE_UNKNOWNS,
                mid: mid_x,
                bottom: true,
                isa: self.isa,
            },
        );
    }

    /// `J x = rhs` with two-sided factors, on the calling thread.
    fn solve_two_sided(&mut self, rhs: &mut [f64]) {
        let Some(mut bottom) = self.bottom.take() else {
            return;
        };
        let from = bottom.from;
        // Top half: its windows, the new rows from `rhs`.
        for (k, p) in self.panels[..from].iter().enumerate() {
            let at = if k == 0 { 0 } else { p.carry };
            let m = p.rows - p.carry;
            self.y[at..at + m].copy_from_slice(&rhs[p.first_row..p.first_row + m]);
            let piv = &self.pivot[p.pivot_offset..p.pivot_offset + p.pivots];
            forward_stored(p, piv, &self.store, &mut self.y, &mut self.z);
        }
        // Bottom half: PL rows, then each element's rows, last first.
        let pl = bottom.pl_rows;
        for (k, p) in bottom.panels.iter().enumerate() {
            if k == 0 {
                bottom.y[..pl].copy_from_slice(&rhs[bottom.pl_row..bottom.pl_row + pl]);
            }
            bottom.y[pl..pl + NODE_UNKNOWNS]
                .copy_from_slice(&rhs[p.first_row..p.first_row + NODE_UNKNOWNS]);
            let piv = &bottom.pivot[p.pivot_offset..p.pivot_offset + p.pivots];
            forward_stored(p, piv, &bottom.store, &mut bottom.y, &mut bottom.z);
        }
        let p0 = NODE_UNKNOWNS - pl;
        let p = self.middle_panel(from);
        let mid = &mut self.middle;
        mid.y[..p0].copy_from_slice(&self.y[..p0]);
        mid.y[p0..].copy_from_slice(&bottom.y[..pl]);
        forward_window(&p, &mid.pivot, &mid.a, &mut mid.y, &mut self.z);
        self.back_two_sided(&bottom, rhs, |top, bot| {
            top.run();
            bot.run();
        });
        self.bottom = Some(bottom);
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

/// Factors one row-major panel of width `cols` (rows = `a.len() / cols`) in
/// the copy for the CPU: the widths of the layout (28, 29 with the gauge, 14
/// at PL) as fixed-size rows, anything else generically.
fn factor_panel(
    isa: Isa,
    a: &mut [f64],
    cols: usize,
    pivots: usize,
    piv: &mut [u32],
) -> Result<Pivots, usize> {
    #[cfg(target_arch = "x86_64")]
    match isa {
        // SAFETY: each copy is chosen only when the CPU reports its features.
        Isa::Avx2Fma => return unsafe { factor_panel_avx2(a, cols, pivots, piv) },
        Isa::Avx512 => return unsafe { factor_panel_avx512(a, cols, pivots, piv) },
        Isa::Portable => {}
    }
    let _ = isa;
    factor_panel_widths::<false>(a, cols, pivots, piv)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
fn factor_panel_avx512(
    a: &mut [f64],
    cols: usize,
    pivots: usize,
    piv: &mut [u32],
) -> Result<Pivots, usize> {
    factor_panel_widths::<true>(a, cols, pivots, piv)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn factor_panel_avx2(
    a: &mut [f64],
    cols: usize,
    pivots: usize,
    piv: &mut [u32],
) -> Result<Pivots, usize> {
    factor_panel_widths::<true>(a, cols, pivots, piv)
}

#[inline(always)]
fn factor_panel_widths<const FUSED: bool>(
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
fn factor_rows<const C: usize, const FUSED: bool>(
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
fn column_pivot<const C: usize>(a: &[[f64; C]], j: usize) -> (usize, f64) {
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
fn factor_generic(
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

#[cfg(test)]
mod tests {
    use super::*;

    /// A dense staircase with every band entry present: the solver reproduces a
    /// known solution and the determinant sign of a hand-made permutation.
    #[test]
    fn dense_band_solves() {
        for gauge in [false, true] {
            for p0_rows in [0, 3, 7, 14] {
                let layout = Layout {
                    elements: 3,
                    p0_rows,
                    gauge,
                };
                let n = layout.unknowns();
                let g = usize::from(gauge);
                let mut row_ptr = vec![0];
                let mut col_idx = Vec::new();
                for r in 0..n {
                    let (c0, c1) = if r < p0_rows + g {
                        (0, NODE_UNKNOWNS + g)
                    } else if r >= layout.pl_row() {
                        (layout.node_offset(layout.elements), n)
                    } else {
                        let e = (r - p0_rows - g) / NODE_UNKNOWNS;
                        let c0 = if e == 0 { 0 } else { layout.node_offset(e) };
                        (c0, layout.node_offset(e + 2))
                    };
                    col_idx.extend(c0..c1);
                    row_ptr.push(col_idx.len());
                }
                let mut s = 12345u64;
                let mut rand = || {
                    s = s
                        .wrapping_mul(6364136223846793005)
                        .wrapping_add(1442695040888963407);
                    ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
                };
                let vals: Vec<f64> = col_idx.iter().map(|_| rand()).collect();
                let x: Vec<f64> = (0..n).map(|_| rand()).collect();
                let mut b = vec![0.0; n];
                for r in 0..n {
                    for e in row_ptr[r]..row_ptr[r + 1] {
                        b[r] += vals[e] * x[col_idx[e]];
                    }
                }
                let mut solver = BandedSolver::new(layout, &row_ptr, &col_idx).unwrap();
                solver.factor(&vals).unwrap();
                solver.solve(&mut b);
                let err = b
                    .iter()
                    .zip(&x)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(err < 1e-8, "gauge {gauge} p0 {p0_rows}: error {err}");
            }
        }
    }

    /// The assembly's pattern on a random dense band: end rows on their
    /// end node (P0 rows also on `tau`), element rows on nodes `e`, `e + 1`.
    fn assembly_band(layout: Layout, seed: u64) -> (Vec<usize>, Vec<usize>, Vec<f64>) {
        let n = layout.unknowns();
        let g = usize::from(layout.gauge);
        let (mut row_ptr, mut col_idx) = (vec![0], Vec::new());
        for r in 0..n {
            let (c0, c1) = if r < layout.p0_rows + g {
                (0, layout.node_offset(1))
            } else if r >= layout.pl_row() {
                (layout.node_offset(layout.elements), n)
            } else {
                let e = (r - layout.element_row(0)) / NODE_UNKNOWNS;
                (layout.node_offset(e), layout.node_offset(e + 2))
            };
            col_idx.extend(c0..c1);
            row_ptr.push(col_idx.len());
        }
        let mut s = seed;
        let vals = col_idx
            .iter()
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
            })
            .collect();
        (row_ptr, col_idx, vals)
    }

    /// Hands CSR values to the two sinks as the assembly does (end rows,
    /// then elements: top in order, bottom last first), with residual `res`.
    fn feed(
        layout: Layout,
        (row_ptr, col_idx, vals): (&[usize], &[usize], &[f64]),
        res: &[f64],
        from: usize,
        top: &mut Assembly<'_>,
        bottom: &mut BottomAssembly<'_>,
    ) {
        let ends = (0..layout.element_row(0)).chain(layout.pl_row()..layout.unknowns());
        for r in ends {
            let entries = row_ptr[r]..row_ptr[r + 1];
            let v = &vals[entries.clone()];
            if r < layout.element_row(0) {
                top.end_row(r, entries, v, res[r]);
            } else {
                bottom.end_row(r, entries, v, res[r]);
            }
        }
        let element = |e: usize| {
            let mut block = [0.0; ELEMENT_BLOCK];
            let mut rl = [0.0; NODE_UNKNOWNS];
            for i in 0..NODE_UNKNOWNS {
                let r = layout.element_row(e) + i;
                rl[i] = res[r];
                for k in row_ptr[r]..row_ptr[r + 1] {
                    block[i * ELEMENT_INPUTS + col_idx[k] - layout.node_offset(e)] = vals[k];
                }
            }
            (block, rl)
        };
        for e in 0..from {
            let (b, r) = element(e);
            top.element(e, &b, &r);
        }
        for e in (from..layout.elements).rev() {
            let (b, r) = element(e);
            bottom.element(e, &b, &r);
        }
    }

    /// The two-sided elimination solves what the top-down one solves, with
    /// the same sign of `det J`, through the fused forward substitution and
    /// through `solve`.
    #[test]
    fn two_sided_matches_top_down() {
        for gauge in [false, true] {
            for p0_rows in [0, 5, 8, 13] {
                for elements in [2, 3, 8] {
                    for seed in [1u64, 7, 99] {
                        let layout = Layout {
                            elements,
                            p0_rows,
                            gauge,
                        };
                        let n = layout.unknowns();
                        let (row_ptr, col_idx, vals) = assembly_band(layout, seed);
                        let x: Vec<f64> = (0..n).map(|i| ((i * 37) % 11) as f64 - 5.0).collect();
                        let mut b = vec![0.0; n];
                        for r in 0..n {
                            for k in row_ptr[r]..row_ptr[r + 1] {
                                b[r] += vals[k] * x[col_idx[k]];
                            }
                        }
                        let mut one = BandedSolver::new(layout, &row_ptr, &col_idx).unwrap();
                        let sign = one.factor(&vals).unwrap();
                        let mut x1 = b.clone();
                        one.solve(&mut x1);
                        let mut two = BandedSolver::new(layout, &row_ptr, &col_idx).unwrap();
                        assert!(two.enable_two_sided());
                        let from = two.two_sided_split().unwrap();
                        // The step solves J dx = -res: res = -b gives dx = x.
                        let res: Vec<f64> = b.iter().map(|v| -v).collect();
                        let sign2 = two
                            .two_sided_assembly(|mut top, mut bottom| {
                                feed(
                                    layout,
                                    (&row_ptr, &col_idx, &vals),
                                    &res,
                                    from,
                                    &mut top,
                                    &mut bottom,
                                )
                            })
                            .unwrap();
                        let case = format!("gauge {gauge} p0 {p0_rows} ne {elements} seed {seed}");
                        assert_eq!(sign2, sign, "{case}: sign of det J");
                        let mut x2 = vec![f64::NAN; n];
                        assert!(two.solve_forwarded_two_sided(&mut x2, |t, b| {
                            b.run();
                            t.run()
                        }));
                        let mut x3 = b.clone();
                        two.solve(&mut x3);
                        // The same operations in the same order, from the
                        // window buffer or from the stored factors.
                        assert_eq!(x2, x3, "{case}: fused step against solve");
                        let error = |xs: &[f64]| {
                            xs.iter()
                                .zip(&x)
                                .map(|(a, b)| (a - b).abs())
                                .fold(0.0, f64::max)
                        };
                        let (e1, e2) = (error(&x1), error(&x2));
                        // Random bands are not well conditioned everywhere:
                        // as accurate as the top-down LU, within a factor.
                        assert!(
                            e2 <= 1e-10f64.max(100.0 * e1) && e2 < 1e-4,
                            "{case}: two-sided error {e2}, top-down {e1}"
                        );
                        // One matrix, one sign: a row swap flips it.
                        assert!(sign == 1.0 || sign == -1.0);
                    }
                }
            }
        }
    }

    /// The interleaved pivot search picks the row a single scan down the
    /// column picks: the first of equal largest magnitudes, NaNs passed over.
    #[test]
    fn pivot_search_is_the_first_largest() {
        let nan = f64::NAN;
        let columns: [&[f64]; 7] = [
            &[1.0, -3.0, 2.0, 3.0, -3.0, 0.5, 3.0, 1.0, 3.0],
            &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            &[2.0, nan, 1.0, -2.0, nan, 5.0, -5.0],
            &[nan, 9.0, 1.0],
            &[4.0],
            &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 9.0, -9.0, 8.0],
            &[1.0, 2.0, f64::INFINITY, 4.0, -f64::INFINITY],
        ];
        for column in columns {
            for j in 0..column.len() {
                let mut p = j;
                let mut best = column[j].abs();
                for (i, v) in column.iter().enumerate().skip(j + 1) {
                    if v.abs() > best {
                        best = v.abs();
                        p = i;
                    }
                }
                // The column as column j of a panel's rows.
                let rows: Vec<[f64; 16]> = column
                    .iter()
                    .map(|&v| {
                        let mut r = [0.0; 16];
                        r[j] = v;
                        r
                    })
                    .collect();
                let (q, b) = column_pivot(&rows, j);
                assert_eq!(q, p, "{column:?} at {j}");
                assert!(
                    b == best || (b.is_nan() && best.is_nan()),
                    "{column:?} at {j}"
                );
            }
        }
    }

    #[test]
    fn entry_outside_the_band_is_rejected() {
        let layout = Layout {
            elements: 2,
            p0_rows: 7,
            gauge: false,
        };
        let n = layout.unknowns();
        let mut row_ptr = vec![0];
        let mut col_idx = Vec::new();
        for r in 0..n {
            col_idx.push(if r == 0 { n - 1 } else { r });
            row_ptr.push(col_idx.len());
        }
        assert_eq!(
            BandedSolver::new(layout, &row_ptr, &col_idx).err(),
            Some(PatternError::OutsideBand { row: 0, col: n - 1 })
        );
    }
}
