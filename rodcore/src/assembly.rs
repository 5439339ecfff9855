//! The global residual and Jacobian, assembled node by node in the almost block
//! diagonal order of `MODEL.md` section 4, with values written straight into the
//! compressed storage the linear solver factors.
//!
//! Rows of the Jacobian are stored contiguously (CSR of `J`, which is the CSC of
//! `Jᵀ` that faer factors; the solver then solves with the transpose). Every
//! element has the same local pattern (the union of the patterns of the terms the
//! problem names), so element `e`'s entries are one contiguous slice and a kernel
//! entry lands at `offset(e) + map[k]`: no search, no sort, no per-element
//! branching in the loop. Scaling (`MODEL.md` section 4, load-aware) is applied
//! as the values are written.

use crate::kernel::{ElementKernel, EndRowKernel, KernelSet};
use crate::layout::{ELEMENT_INPUTS, END_INPUTS, NODE_UNKNOWNS, node, rows};
use crate::model::{EndRowInstance, Model, Quantity};
use std::collections::BTreeSet;

/// The end node's unknowns followed by the gauge torque (0 without gauge).
fn end_input(layout: &crate::layout::Layout, row: &EndRowInstance, x: &[f64]) -> [f64; END_INPUTS] {
    let node_index = match row.end {
        crate::ends::End::P0 => 0,
        crate::ends::End::PL => layout.elements,
    };
    let o = layout.node_offset(node_index);
    let mut xl = [0.0; END_INPUTS];
    xl[..NODE_UNKNOWNS].copy_from_slice(&x[o..o + NODE_UNKNOWNS]);
    if let Some(t) = layout.tau_index() {
        xl[NODE_UNKNOWNS] = x[t];
    }
    xl
}

/// The assembled system of one problem with one kernel set.
pub struct System<'k> {
    pub model: Model,
    kernels: Vec<&'k ElementKernel>,
    end_kernels: Vec<Vec<&'k EndRowKernel>>,
    n: usize,
    pub row_ptr: Vec<usize>,
    pub col_idx: Vec<usize>,
    /// Local pattern shared by every element, row-major.
    elem_pattern: Vec<(u8, u8)>,
    /// Index of element 0's first entry.
    elem_base: usize,
    /// Per term block: kernel entry → index in the element pattern.
    block_maps: Vec<Vec<usize>>,
    /// Per end row, per term: kernel entry → global value index.
    end_maps: Vec<Vec<Vec<usize>>>,
    /// Global row of each end row, in `model.end_rows()` order.
    end_row_index: Vec<usize>,
    pub row_scale: Vec<f64>,
    pub col_scale: Vec<f64>,
    entry_scale: Vec<f64>,
    params: Vec<f64>,
    jac: Vec<f64>,
    /// Kernel evaluations per term, counted for tests that check an absent effect
    /// is never evaluated.
    pub evaluations: Vec<usize>,
    /// Hold the distributed loads at full value and let `lambda` ramp only the
    /// end rows (the boundary-condition homotopy of `solution::solve`).
    pub hold_distributed_loads: bool,
}

impl<'k> System<'k> {
    pub fn new(model: Model, set: &'k dyn KernelSet) -> System<'k> {
        let layout = model.layout;
        let n = layout.unknowns();
        let kernels: Vec<&ElementKernel> =
            model.blocks.iter().map(|b| set.element(b.term)).collect();
        // Union of the element terms' local patterns.
        let mut union = BTreeSet::new();
        for k in &kernels {
            union.extend(k.pattern.iter().copied());
        }
        let elem_pattern: Vec<(u8, u8)> = union.into_iter().collect();
        let block_maps: Vec<Vec<usize>> = kernels
            .iter()
            .map(|k| {
                k.pattern
                    .iter()
                    .map(|e| elem_pattern.binary_search(e).unwrap_or(0))
                    .collect()
            })
            .collect();
        let end_kernels: Vec<Vec<&EndRowKernel>> = model
            .end_rows()
            .map(|r| r.terms.iter().map(|(kind, _)| set.end_row(*kind)).collect())
            .collect();

        let mut row_ptr = vec![0usize];
        let mut col_idx = Vec::new();
        let mut end_maps = Vec::new();
        let mut end_row_index = Vec::new();
        let global_col = |row: &EndRowInstance, c: u8| -> usize {
            let node_index = match row.end {
                crate::ends::End::P0 => 0,
                crate::ends::End::PL => layout.elements,
            };
            if (c as usize) < NODE_UNKNOWNS {
                layout.node_offset(node_index) + c as usize
            } else {
                layout.tau_index().unwrap_or(0)
            }
        };
        let mut push_end_row = |row: &EndRowInstance,
                                ks: &Vec<&EndRowKernel>,
                                row_ptr: &mut Vec<usize>,
                                col_idx: &mut Vec<usize>| {
            let cols: BTreeSet<usize> = ks
                .iter()
                .flat_map(|k| k.pattern.iter().map(|&c| global_col(row, c)))
                .collect();
            let cols: Vec<usize> = cols.into_iter().collect();
            let start = col_idx.len();
            let maps = ks
                .iter()
                .map(|k| {
                    k.pattern
                        .iter()
                        .map(|&c| start + cols.binary_search(&global_col(row, c)).unwrap_or(0))
                        .collect()
                })
                .collect();
            end_row_index.push(row_ptr.len() - 1);
            col_idx.extend(cols);
            row_ptr.push(col_idx.len());
            end_maps.push(maps);
        };
        let n_p0 = model.p0_rows.len();
        for (i, row) in model.p0_rows.iter().enumerate() {
            push_end_row(row, &end_kernels[i], &mut row_ptr, &mut col_idx);
        }
        let elem_base = col_idx.len();
        for e in 0..layout.elements {
            let off = layout.node_offset(e);
            for r in 0..NODE_UNKNOWNS as u8 {
                col_idx.extend(
                    elem_pattern
                        .iter()
                        .filter(|p| p.0 == r)
                        .map(|p| off + p.1 as usize),
                );
                row_ptr.push(col_idx.len());
            }
        }
        for (i, row) in model.pl_rows.iter().enumerate() {
            push_end_row(row, &end_kernels[n_p0 + i], &mut row_ptr, &mut col_idx);
        }
        debug_assert_eq!(row_ptr.len(), n + 1);

        // Scales: unknowns by their natural size, rows by the size of their terms.
        let sc = model.scales;
        let mut col_scale = vec![1.0; n];
        for i in 0..layout.nodes() {
            let o = layout.node_offset(i);
            for j in node::R {
                col_scale[o + j] = sc.length;
            }
            for j in node::DQ {
                col_scale[o + j] = 1.0 / sc.length;
            }
            for j in node::N {
                col_scale[o + j] = sc.force;
            }
        }
        if let Some(t) = layout.tau_index() {
            col_scale[t] = sc.moment;
        }
        let mut row_scale = vec![1.0; n];
        for e in 0..layout.elements {
            let o = layout.element_row(e);
            for r in rows::POSITION {
                row_scale[o + r] = sc.length;
            }
            row_scale[o + rows::NORMALISATION] = 1.0 / sc.length;
            for r in rows::FORCE {
                row_scale[o + r] = sc.force;
            }
            for r in rows::MOMENT {
                row_scale[o + r] = sc.moment;
            }
        }
        for (i, row) in model.end_rows().enumerate() {
            row_scale[end_row_index[i]] = match row.quantity {
                Quantity::Position => sc.length,
                Quantity::Force => sc.force,
                Quantity::Moment => sc.moment,
                Quantity::QDotDq => 1.0 / sc.length,
                Quantity::Rotation | Quantity::UnitNorm | Quantity::Roll => 1.0,
            };
        }
        let mut entry_scale = vec![0.0; col_idx.len()];
        for r in 0..n {
            for k in row_ptr[r]..row_ptr[r + 1] {
                entry_scale[k] = col_scale[col_idx[k]] / row_scale[r];
            }
        }
        let max_nnz = kernels
            .iter()
            .map(|k| k.pattern.len())
            .chain(end_kernels.iter().flatten().map(|k| k.pattern.len()))
            .max()
            .unwrap_or(0);
        let evaluations = vec![0; model.blocks.len()];
        System {
            model,
            kernels,
            end_kernels,
            n,
            row_ptr,
            col_idx,
            elem_pattern,
            elem_base,
            block_maps,
            end_maps,
            end_row_index,
            row_scale,
            col_scale,
            entry_scale,
            params: Vec::with_capacity(32),
            jac: vec![0.0; max_nnz],
            evaluations,
            hold_distributed_loads: false,
        }
    }

    /// Number of unknowns (and equations).
    pub fn unknowns(&self) -> usize {
        self.n
    }

    /// Number of stored Jacobian entries.
    pub fn nnz(&self) -> usize {
        self.col_idx.len()
    }

    /// Entries per element block.
    pub fn element_nnz(&self) -> usize {
        self.elem_pattern.len()
    }

    /// Unscaled residual, and (when `vals` is given) unscaled Jacobian values, at
    /// `x` and load factor `lambda`.
    pub fn evaluate_raw(
        &mut self,
        x: &[f64],
        lambda: f64,
        res: &mut [f64],
        mut vals: Option<&mut [f64]>,
    ) {
        let layout = self.model.layout;
        res.fill(0.0);
        if let Some(v) = vals.as_deref_mut() {
            v.fill(0.0);
        }
        let enz = self.elem_pattern.len();
        for b in 0..self.model.blocks.len() {
            let k = self.kernels[b];
            let count = self.model.blocks[b].elements.len();
            self.evaluations[b] += count;
            for i in 0..count {
                let e = self.model.blocks[b].elements[i];
                let le = if self.hold_distributed_loads {
                    1.0
                } else {
                    lambda
                };
                let o = layout.node_offset(e);
                let Ok(xl) = <&[f64; ELEMENT_INPUTS]>::try_from(&x[o..o + ELEMENT_INPUTS]) else {
                    continue;
                };
                self.model.element_params_at(b, i, le, xl, &mut self.params);
                let r0 = layout.element_row(e);
                let Ok(rl) =
                    <&mut [f64; NODE_UNKNOWNS]>::try_from(&mut res[r0..r0 + NODE_UNKNOWNS])
                else {
                    continue;
                };
                match vals.as_deref_mut() {
                    Some(v) => {
                        let jac = &mut self.jac[..k.pattern.len()];
                        (k.eval)(xl, &self.params, rl, jac);
                        let base = self.elem_base + e * enz;
                        for (j, &m) in jac.iter().zip(&self.block_maps[b]) {
                            v[base + m] += j;
                        }
                    }
                    None => (k.residual)(xl, &self.params, rl),
                }
            }
        }
        // Split borrows: the model is read while the parameter buffer is written,
        // so no row is cloned inside the Newton loop.
        let System {
            model,
            end_kernels,
            end_maps,
            end_row_index,
            params,
            jac,
            ..
        } = self;
        let n_p0 = model.p0_rows.len();
        for (i, row) in model.p0_rows.iter().chain(model.pl_rows.iter()).enumerate() {
            debug_assert!(i < n_p0 || row.end == crate::ends::End::PL);
            let xl = end_input(&layout, row, x);
            let gr = end_row_index[i];
            for (t, k) in end_kernels[i].iter().enumerate() {
                Model::end_params(row, t, lambda, params);
                match vals.as_deref_mut() {
                    Some(v) => {
                        let jac = &mut jac[..k.pattern.len()];
                        res[gr] += (k.eval)(&xl, params, jac);
                        for (j, &m) in jac.iter().zip(&end_maps[i][t]) {
                            v[m] += j;
                        }
                    }
                    None => res[gr] += (k.residual)(&xl, params),
                }
            }
        }
    }

    /// Scaled residual (and scaled Jacobian values): `R⁻¹ r` and `R⁻¹ J C`.
    pub fn evaluate(
        &mut self,
        x: &[f64],
        lambda: f64,
        res: &mut [f64],
        mut vals: Option<&mut [f64]>,
    ) {
        self.evaluate_raw(x, lambda, res, vals.as_deref_mut());
        for (r, s) in res.iter_mut().zip(&self.row_scale) {
            *r /= s;
        }
        if let Some(v) = vals {
            for (v, s) in v.iter_mut().zip(&self.entry_scale) {
                *v *= s;
            }
        }
    }

    /// Sets each ramped end row's start value to its value in state `x`, so that
    /// `x` solves the end rows at `λ = 0`.
    pub fn anchor_start(&mut self, x: &[f64]) {
        let n_p0 = self.model.p0_rows.len();
        let count = n_p0 + self.model.pl_rows.len();
        for i in 0..count {
            let row = if i < n_p0 {
                self.model.p0_rows[i].clone()
            } else {
                self.model.pl_rows[i - n_p0].clone()
            };
            let Some(ramp) = row.ramp else { continue };
            let xl = end_input(&self.model.layout, &row, x);
            // Row = g(x) - coef * value: evaluate with value 0 to get g(x).
            let mut g = 0.0;
            for (t, k) in self.end_kernels[i].iter().enumerate() {
                self.params.clear();
                self.params.extend_from_slice(&row.terms[t].1);
                if t == ramp.term {
                    self.params[ramp.index] = 0.0;
                }
                g += (k.residual)(&xl, &self.params);
            }
            let target = if i < n_p0 {
                &mut self.model.p0_rows[i]
            } else {
                &mut self.model.pl_rows[i - n_p0]
            };
            if let Some(r) = target.ramp.as_mut() {
                r.start = g / r.coef;
            }
        }
    }

    /// Element rows of element `e`, global indices.
    pub fn element_rows(&self, e: usize) -> std::ops::Range<usize> {
        let r0 = self.model.layout.element_row(e);
        r0..r0 + NODE_UNKNOWNS
    }
}
