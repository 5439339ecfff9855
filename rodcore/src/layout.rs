//! The unknown layout of `docs/theory.md` section 4 and `docs/discretisation.md`.
//!
//! Unknowns are ordered node by node, 14 per node (`r`, `q`, `Q`, `n`); equations
//! are ordered `[P0 conditions, element 1 .. n, PL conditions]`, so the Jacobian
//! is almost block diagonal and LU creates no fill outside the band.

/// Unknowns per node: position (3), quaternion (4), its arc-length derivative (4),
/// internal force in inertial axes (3).
pub const NODE_UNKNOWNS: usize = 14;
/// Inputs of an element kernel: node a, then node b.
pub const ELEMENT_INPUTS: usize = 2 * NODE_UNKNOWNS;
/// Inputs of an end-row kernel: the end node, then the roll-gauge torque `tau`.
pub const END_INPUTS: usize = NODE_UNKNOWNS + 1;

/// Offsets of the fields inside a node's 14 unknowns.
pub mod node {
    use std::ops::Range;
    /// Position `r` (m, inertial).
    pub const R: Range<usize> = 0..3;
    /// Attitude quaternion `q` (scalar first, body to inertial).
    pub const Q: Range<usize> = 3..7;
    /// Its arc-length derivative `Q = dq/ds` (1/m).
    pub const DQ: Range<usize> = 7..11;
    /// Internal force `n` (N, inertial): the action of the part beyond the node on the
    /// part before it.
    pub const N: Range<usize> = 11..14;
}

/// Offsets of the element equations inside an element's 14 rows.
pub mod rows {
    use std::ops::Range;
    /// Position rows (m).
    pub const POSITION: Range<usize> = 0..3;
    /// Attitude rows (dimensionless).
    pub const ATTITUDE: Range<usize> = 3..7;
    /// The normalisation row (1/m): the component of `Q` along `q`.
    pub const NORMALISATION: usize = 7;
    /// Force balance rows (N).
    pub const FORCE: Range<usize> = 8..11;
    /// Moment balance rows (N m).
    pub const MOMENT: Range<usize> = 11..14;
}

/// Global ordering of unknowns and equations for a mesh of `elements` elements.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Number of element slots (joints included); there are `elements + 1` nodes.
    pub elements: usize,
    /// Number of end rows at P0 (the remaining `14 - p0_rows` are at PL, plus one
    /// extra row at P0 when `gauge` is set).
    pub p0_rows: usize,
    /// The roll-gauge unknown `tau` is present (both-pinned path, `docs/theory.md` section 5).
    pub gauge: bool,
}

impl Layout {
    /// Number of nodes.
    pub fn nodes(&self) -> usize {
        self.elements + 1
    }

    /// Total unknowns (and equations).
    pub fn unknowns(&self) -> usize {
        NODE_UNKNOWNS * self.nodes() + usize::from(self.gauge)
    }

    /// Index of the first unknown of node `i`. The gauge unknown, when present,
    /// comes first, beside the P0 rows that use it.
    pub fn node_offset(&self, i: usize) -> usize {
        usize::from(self.gauge) + NODE_UNKNOWNS * i
    }

    /// Index of the gauge unknown `tau`, when present.
    pub fn tau_index(&self) -> Option<usize> {
        self.gauge.then_some(0)
    }

    /// Index of the first equation of element `e` (0-based).
    pub fn element_row(&self, e: usize) -> usize {
        self.p0_rows + usize::from(self.gauge) + NODE_UNKNOWNS * e
    }

    /// The element and its row (`0..NODE_UNKNOWNS`) that global row `i`
    /// is, `None` for an end row or the gauge's.
    pub fn element_of_row(&self, i: usize) -> Option<(usize, usize)> {
        let k = i.checked_sub(self.element_row(0))?;
        let e = k / NODE_UNKNOWNS;
        (e < self.elements).then_some((e, k % NODE_UNKNOWNS))
    }

    /// Index of the first PL end row.
    pub fn pl_row(&self) -> usize {
        self.element_row(self.elements)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_is_square() {
        for gauge in [false, true] {
            for p0_rows in 0..=NODE_UNKNOWNS {
                let l = Layout {
                    elements: 7,
                    p0_rows,
                    gauge,
                };
                let pl_rows = NODE_UNKNOWNS - p0_rows;
                assert_eq!(l.pl_row() + pl_rows, l.unknowns());
                assert_eq!(l.node_offset(l.elements) + NODE_UNKNOWNS, l.unknowns());
            }
        }
    }
}
