//! Watching the contact rows' active set while Newton iterates at one load
//! factor, so that a run that does not converge because its active set
//! does not settle says which nodes keep switching
//! ([`super::SolveError::ContactUnsettled`], `docs/contact.md`, "An active
//! set that does not settle").
//!
//! The branch of a contact row (the gap branch, the node held on the
//! surface, or the balance branch, the node free) is decided by the rows at
//! each iterate ([`crate::contact::active_force`]: `c g < P`). The watch
//! keeps copies of the last [`ACTIVE_SET_WINDOW`] + 1 iterates of a Newton
//! run in a ring allocated once with the solver (the iteration loop copies
//! one state per iteration and allocates nothing); only when the run ends
//! without converging are the branches evaluated at those iterates and the
//! switches counted.

use super::report::Switching;
use crate::assembly::System;

/// The iterations before a run's end over which the switches of each
/// contact row are counted. On a fixed branch semi-smooth Newton is Newton
/// on smooth rows (quadratic near a root), so a run whose active set has
/// settled needs few more iterations, and a row that still switched within
/// the last 8 had not settled. A row cycling between its branches
/// switches several times in 8 iterations, a touchdown drifting node by
/// node once per node, which the count shows; the early, damped
/// iterations of a run that then stalled for another reason fall outside
/// the window (`docs/contact.md`, "An active set that does not settle").
pub const ACTIVE_SET_WINDOW: usize = 8;

/// The last iterates of one Newton run on a model with contact rows.
pub(crate) struct ActiveSetWatch {
    /// A ring of `ACTIVE_SET_WINDOW + 1` states; empty for a model without
    /// contact rows (nothing is watched).
    states: Vec<Vec<f64>>,
    /// Iterates stored since the run began.
    stored: usize,
}

impl ActiveSetWatch {
    /// A watch for `system`'s model: buffers only when it has a surface.
    pub(crate) fn new(system: &System<'_>) -> Self {
        let n = system.unknowns();
        let states = match system.model.surface() {
            Some(_) => vec![vec![0.0; n]; ACTIVE_SET_WINDOW + 1],
            None => Vec::new(),
        };
        ActiveSetWatch { states, stored: 0 }
    }

    /// Forgets the iterates of the previous run.
    pub(crate) fn clear(&mut self) {
        self.stored = 0;
    }

    /// Keeps iterate `x` (no allocation: a copy into the ring).
    pub(crate) fn push(&mut self, x: &[f64]) {
        let len = self.states.len();
        if len == 0 {
            return;
        }
        self.states[self.stored % len].copy_from_slice(x);
        self.stored += 1;
    }

    /// The contact nodes whose row's branch switched between consecutive
    /// kept iterates (at most the last [`ACTIVE_SET_WINDOW`] switches'
    /// worth), at load factor `lambda` as the run evaluated its rows, in
    /// node order: each with its arc length and the number of switches.
    /// Empty when none switched or nothing was kept.
    pub(crate) fn switching(&self, system: &mut System<'_>, lambda: f64) -> Vec<Switching> {
        let len = self.states.len();
        let kept = self.stored.min(len);
        if kept < 2 {
            return Vec::new();
        }
        let first = self.stored - kept;
        let mut previous: Option<Vec<bool>> = None;
        let mut switches = vec![0usize; system.model.layout.elements];
        for k in first..self.stored {
            let branches = system.contact_branches(&self.states[k % len], lambda);
            if let Some(p) = &previous {
                for (e, (a, b)) in p.iter().zip(&branches).enumerate() {
                    switches[e] += usize::from(a != b);
                }
            }
            previous = Some(branches);
        }
        let model = &system.model;
        let s = model.rod.node_s();
        let mut out: Vec<Switching> = switches
            .iter()
            .enumerate()
            .filter(|(_, n)| **n > 0)
            .map(|(e, &n)| {
                let node = model.contact_node(e);
                Switching {
                    node,
                    s: s[node],
                    switches: n,
                }
            })
            .collect();
        out.sort_by_key(|w| w.node);
        out
    }
}
