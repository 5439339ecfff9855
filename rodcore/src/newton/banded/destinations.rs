//! Where each CSR entry of the Jacobian goes in the banded solver's store:
//! what [`BandedSolver::factor`](super::BandedSolver::factor) scatters the
//! CSR values with, and where an end row handed to the assembly sink lands.
//!
//! Every element row has its element's local pattern shifted to the
//! element's first node, so an element entry's place relative to its
//! window's slot is the same for every element after the first (the first
//! window has the gauge's column): one map of an element's entries stands for
//! all of them, instead of one `u32` per entry (180 an element, 720 bytes,
//! where the factors take 4 KB). A pattern without that period keeps one
//! index per entry.

/// The map from CSR entries to store indices.
#[derive(Debug, PartialEq)]
pub(super) enum Destinations {
    /// One store index per entry.
    Full(Vec<u32>),
    /// The end rows' entries one by one; every element's entries by the
    /// element map, relative to the element's window slot.
    Periodic {
        /// The P0 rows' entries (`0..elem_base`), then the PL rows'
        /// (`pl_entry..`): store indices.
        ends: Vec<u32>,
        elem_base: usize,
        pl_entry: usize,
        /// Element 0's entries, relative to its slot.
        first: Vec<u32>,
        /// Every later element's entries, relative to its slot.
        rest: Vec<u32>,
    },
}

impl Destinations {
    /// The periodic map of `full` (one store index per entry) when every
    /// element's entries keep their place relative to their slot (`slot[e]`,
    /// the offset of element `e`'s window), elements after the first
    /// alike; `full` as it is otherwise.
    pub(super) fn compress(
        full: Vec<u32>,
        row_ptr: &[usize],
        element_rows: impl Fn(usize) -> usize,
        slot: &[usize],
        rows_per_element: usize,
    ) -> Destinations {
        let ne = slot.len();
        let entry = |e: usize| row_ptr[element_rows(e)];
        let (elem_base, pl_entry) = (entry(0), row_ptr[element_rows(ne - 1) + rows_per_element]);
        let per = (pl_entry - elem_base) / ne;
        if per * ne != pl_entry - elem_base {
            return Destinations::Full(full);
        }
        // Element `e`'s entries relative to its slot (`None`: not after it).
        let relative = |e: usize| -> Option<Vec<u32>> {
            let start = elem_base + e * per;
            if entry(e) != start {
                return None;
            }
            full[start..start + per]
                .iter()
                .map(|&d| (d as usize).checked_sub(slot[e]).map(|d| d as u32))
                .collect()
        };
        let (Some(first), Some(rest)) = (relative(0), relative(ne.min(2) - 1)) else {
            return Destinations::Full(full);
        };
        // Every later element against `rest`, in place.
        let periodic = (2..ne).all(|e| {
            let start = elem_base + e * per;
            entry(e) == start
                && full[start..start + per]
                    .iter()
                    .zip(&rest)
                    .all(|(&d, &r)| d as usize == slot[e] + r as usize)
        });
        if !periodic {
            return Destinations::Full(full);
        }
        let ends = full[..elem_base]
            .iter()
            .chain(&full[pl_entry..])
            .copied()
            .collect();
        Destinations::Periodic {
            ends,
            elem_base,
            pl_entry,
            first,
            rest,
        }
    }

    /// The store indices of the end-row entries `entries` (one row's, P0
    /// or PL).
    pub(super) fn end_rows(&self, entries: std::ops::Range<usize>) -> &[u32] {
        match self {
            Destinations::Full(d) => &d[entries],
            Destinations::Periodic {
                ends,
                elem_base,
                pl_entry,
                ..
            } => {
                let first = if entries.start < *elem_base {
                    entries.start
                } else {
                    entries.start - pl_entry + elem_base
                };
                &ends[first..first + entries.len()]
            }
        }
    }

    /// Adds each CSR value of `vals` into its place in `store`; `slot[e]` is
    /// element `e`'s window slot.
    pub(super) fn scatter(&self, vals: &[f64], store: &mut [f64], slot: impl Fn(usize) -> usize) {
        match self {
            Destinations::Full(d) => {
                for (v, &d) in vals.iter().zip(d) {
                    store[d as usize] += v;
                }
            }
            Destinations::Periodic {
                ends,
                elem_base,
                pl_entry,
                first,
                rest,
            } => {
                let ends_vals = vals[..*elem_base].iter().chain(&vals[*pl_entry..]);
                for (v, &d) in ends_vals.zip(ends) {
                    store[d as usize] += v;
                }
                let per = first.len();
                for (e, vals) in vals[*elem_base..*pl_entry]
                    .chunks_exact(per.max(1))
                    .enumerate()
                {
                    let map = if e == 0 { first } else { rest };
                    let base = slot(e);
                    for (v, &d) in vals.iter().zip(map) {
                        store[base + d as usize] += v;
                    }
                }
            }
        }
    }
}
