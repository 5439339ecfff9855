//! The two-sided elimination: the bottom half eliminated upwards from PL,
//! the halves meeting in a window on the middle node, and the back
//! substitution by halves.

use super::*;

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
pub(super) struct Middle {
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
        match self.isa.level() {
            // SAFETY: each copy is chosen only when the CPU reports its features.
            IsaLevel::Avx2Fma => return unsafe { self.factor_next_avx2(block) },
            IsaLevel::Avx512 => return unsafe { self.factor_next_avx512(block) },
            IsaLevel::Portable => {}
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
        match self.isa.level() {
            // SAFETY: each copy is chosen only when the CPU reports its features.
            IsaLevel::Avx2Fma => return unsafe { self.run_avx2() },
            IsaLevel::Avx512 => return unsafe { self.run_avx512() },
            IsaLevel::Portable => {}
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
        let pl_dest = self
            .dest
            .end_rows(pl_first..self.entries)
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
    pub(super) fn solve_two_sided(&mut self, rhs: &mut [f64]) {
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
