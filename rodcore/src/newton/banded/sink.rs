//! The assembly's sink: element blocks scaled straight into the elimination's
//! windows, so a window is eliminated while its element is in cache.

use super::*;

/// The [`JacobianSink`] of a [`BandedSolver`] (see [`BandedSolver::assembly`]).
pub struct Assembly<'a> {
    pub(super) solver: &'a mut BandedSolver,
    pub(super) eliminate: bool,
    pub(super) forward: bool,
}

/// Where [`BandedSolver::factor_next`] finds a window's element rows.
#[derive(Clone, Copy)]
pub(super) enum NewRows<'a> {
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
        for (v, &d) in vals.iter().zip(s.dest.end_rows(entries)) {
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
