//! The derivation of everything a [`System`] caches from its model: the
//! kernel instances, the pattern and its maps, the scales, the element loop's
//! order and kinds. [`System::new`] is the one place they are derived;
//! [`System::set_model`] derives the values again. Which parameters move
//! with the load factor is the model's own ([`Model::ramped_params`]).

use super::*;

impl<'k> System<'k> {
    /// Builds the system of `model` with the kernels of `set`: the Jacobian pattern
    /// and the row and unknown scales, derived once here.
    pub fn new(model: Model, set: &'k dyn KernelSet) -> System<'k> {
        let layout = model.layout;
        let n = layout.unknowns();
        let kernels: Vec<&ElementKernel> =
            model.blocks.iter().map(|b| set.element(b.term)).collect();
        // Union of the element terms' local patterns, as a mask over the dense
        // block: row-major `(row, column)` order is dense-position order.
        let dense_pos = |&(r, c): &(u8, u8)| usize::from(r) * ELEMENT_INPUTS + usize::from(c);
        let mut in_union = [false; ELEMENT_BLOCK];
        for k in &kernels {
            for e in k.pattern {
                if let Some(m) = in_union.get_mut(dense_pos(e)) {
                    *m = true;
                }
            }
        }
        // The contact rows (`crate::contact`) mix the three force rows, put
        // the gap's columns (a node's position) in the normal one and the
        // force rows' and both positions' columns in the moment rows.
        if model.seabed.is_some() {
            let mut cols = [false; ELEMENT_INPUTS];
            for r in rows::FORCE {
                for c in 0..ELEMENT_INPUTS {
                    cols[c] |= in_union[r * ELEMENT_INPUTS + c];
                }
            }
            for c in node::R.chain(node::R.map(|c| c + NODE_UNKNOWNS)) {
                cols[c] = true;
            }
            // The moment rows take the contact force's moment at its node.
            for r in rows::FORCE.start..rows::MOMENT.end {
                for c in 0..ELEMENT_INPUTS {
                    in_union[r * ELEMENT_INPUTS + c] |= cols[c];
                }
            }
        }
        let mut union_index = [0usize; ELEMENT_BLOCK];
        let mut elem_pattern: Vec<(u8, u8)> = Vec::with_capacity(ELEMENT_BLOCK);
        for (pos, _) in in_union.iter().enumerate().filter(|(_, m)| **m) {
            union_index[pos] = elem_pattern.len();
            elem_pattern.push(((pos / ELEMENT_INPUTS) as u8, (pos % ELEMENT_INPUTS) as u8));
        }
        let block_maps: Vec<Vec<usize>> = kernels
            .iter()
            .map(|k| {
                k.pattern
                    .iter()
                    .map(|e| union_index.get(dense_pos(e)).copied().unwrap_or(0))
                    .collect()
            })
            .collect();
        let end_kernels: Vec<Vec<&EndRowKernel>> = model
            .end_rows()
            .map(|r| r.terms.iter().map(|(kind, _)| set.end_row(*kind)).collect())
            .collect();

        // The pattern: row pointers, and the columns of the end rows' entries
        // (the P0 rows' then the PL rows'). An element row's columns are
        // the element pattern's shifted to its first node
        // ([`System::column`]), so they are not stored: `col_idx` is built
        // from these only when asked for ([`System::col_idx`]).
        let mut row_ptr = Vec::with_capacity(n + 1);
        row_ptr.push(0usize);
        let mut end_cols = Vec::new();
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
        // `entries` counts every entry before the row (the CSR position).
        let mut push_end_row = |row: &EndRowInstance,
                                ks: &Vec<&EndRowKernel>,
                                row_ptr: &mut Vec<usize>,
                                end_cols: &mut Vec<usize>| {
            // The union of the terms' columns, ascending (a few dozen: a
            // sorted vector, not a tree).
            let mut cols: Vec<usize> = ks
                .iter()
                .flat_map(|k| k.pattern.iter().map(|&c| global_col(row, c)))
                .collect();
            cols.sort_unstable();
            cols.dedup();
            let start = *row_ptr.last().unwrap_or(&0);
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
            row_ptr.push(start + cols.len());
            end_cols.extend(cols);
            end_maps.push(maps);
        };
        let n_p0 = model.p0_rows.len();
        for (i, row) in model.p0_rows.iter().enumerate() {
            push_end_row(row, &end_kernels[i], &mut row_ptr, &mut end_cols);
        }
        let elem_base = *row_ptr.last().unwrap_or(&0);
        // The pattern is sorted row-major: each row's entries are one run.
        let row_runs: [Range<usize>; NODE_UNKNOWNS] = std::array::from_fn(|r| {
            let start = elem_pattern.partition_point(|p| usize::from(p.0) < r);
            start..elem_pattern.partition_point(|p| usize::from(p.0) <= r)
        });
        for e in 0..layout.elements {
            let base = elem_base + e * elem_pattern.len();
            for run in &row_runs {
                row_ptr.push(base + run.end);
            }
        }
        let pl_entry = *row_ptr.last().unwrap_or(&0);
        for (i, row) in model.pl_rows.iter().enumerate() {
            push_end_row(row, &end_kernels[n_p0 + i], &mut row_ptr, &mut end_cols);
        }
        let nnz = *row_ptr.last().unwrap_or(&0);
        debug_assert_eq!(row_ptr.len(), n + 1);

        let max_nnz = kernels
            .iter()
            .map(|k| k.pattern.len())
            .chain(end_kernels.iter().flatten().map(|k| k.pattern.len()))
            .max()
            .unwrap_or(0);
        let evaluations = vec![0; model.blocks.len()];

        // Element-by-element order of the term blocks.
        let ne = layout.elements;
        let mut element_terms_ptr = vec![0usize; ne + 1];
        for block in &model.blocks {
            for &e in block.elements.iter().filter(|&&e| e < ne) {
                element_terms_ptr[e + 1] += 1;
            }
        }
        for e in 0..ne {
            element_terms_ptr[e + 1] += element_terms_ptr[e];
        }
        let mut element_terms = vec![(0, 0); element_terms_ptr[ne]];
        let mut fill = element_terms_ptr.clone();
        for (b, block) in model.blocks.iter().enumerate() {
            for (i, &e) in block.elements.iter().enumerate().filter(|(_, e)| **e < ne) {
                element_terms[fill[e]] = (b, i);
                fill[e] += 1;
            }
        }
        let dense = |&(r, c): &(u8, u8)| u16::from(r) * ELEMENT_INPUTS as u16 + u16::from(c);
        let elem_gather = elem_pattern.iter().map(dense).collect();
        let (element_kind, kind_lanes) =
            element_kinds(&element_terms, &element_terms_ptr, &kernels);
        let mut system = System {
            model,
            kernels,
            end_kernels,
            n,
            row_ptr,
            col_idx: std::sync::OnceLock::new(),
            end_cols,
            nnz,
            pl_entry,
            elem_pattern,
            elem_base,
            block_maps,
            end_maps,
            end_row_index,
            row_scale: vec![],
            col_scale: vec![],
            end_load_rows: vec![],
            end_entry_scale: vec![],
            scratch: Scratch::new(32, max_nnz),
            element_terms,
            element_terms_ptr,
            element_kind,
            kind_lanes,
            elem_gather,
            dense_scale: Box::new([0.0; ELEMENT_BLOCK]),
            elem_row_scale: [1.0; NODE_UNKNOWNS],
            uniform_scales: false,
            scaled_for: None,
            isa: detect_isa(),
            simd: Simd::detect(),
            evaluations,
            hold_distributed_loads: false,
            rigid_contact_path: false,
            smoothing_override: None,
        };
        system.derive_values();
        system
    }

    /// Derives everything the system caches from the model's values, where
    /// [`System::new`] derived the rest from its structure: the scales of the
    /// unknowns, the rows and every entry (from the model's load-aware
    /// scales). Which parameters move with the load factor, and at what
    /// rate, the model derives itself when it is built
    /// ([`Model::ramped_params`]) and the assembly reads there, so a new
    /// model brings its own. [`System::new`] and [`System::set_model`] both
    /// end here, so a system given a new model caches exactly what a new
    /// system built from it would.
    pub(super) fn derive_values(&mut self) {
        // The scales follow from the structure (which unknowns, which rows)
        // and the model's load-aware scales alone: derived again only when
        // those change (a sweep of a position keeps them).
        if self.scaled_for != Some(self.model.scales) {
            self.derive_scales();
        }
    }

    /// The scales of the unknowns, the rows and every entry, from the model's
    /// load-aware scales (part of [`System::derive_values`]).
    fn derive_scales(&mut self) {
        let model = &self.model;
        let layout = model.layout;
        let n = self.n;
        let end_row_index = &self.end_row_index;
        let ne = layout.elements;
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
        let mut end_load_rows = Vec::new();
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
            match row.quantity {
                Quantity::Force => end_load_rows.push((end_row_index[i], false)),
                Quantity::Moment => end_load_rows.push((end_row_index[i], true)),
                _ => {}
            }
            row_scale[end_row_index[i]] = match row.quantity {
                Quantity::Position => sc.length,
                Quantity::Force => sc.force,
                Quantity::Moment => sc.moment,
                Quantity::QDotDq => 1.0 / sc.length,
                Quantity::Rotation | Quantity::UnitNorm | Quantity::Roll => 1.0,
            };
        }
        // The end rows' entries are scaled one by one (an element's through
        // `dense_scale` or its own scales, [`System::assemble`]).
        let end_entry_scale = (0..self.end_cols.len())
            .map(|j| {
                let k = self.end_entry(j);
                col_scale[self.end_cols[j]] / row_scale[self.row_of(k)]
            })
            .collect();
        // Scales are per field and per equation, so every element shares one
        // set; checked rather than assumed.
        let (o0, r0) = (layout.node_offset(0), layout.element_row(0));
        let uniform_scales = (0..ne).all(|e| {
            let (o, r) = (layout.node_offset(e), layout.element_row(e));
            col_scale[o..o + ELEMENT_INPUTS] == col_scale[o0..o0 + ELEMENT_INPUTS]
                && row_scale[r..r + NODE_UNKNOWNS] == row_scale[r0..r0 + NODE_UNKNOWNS]
        });
        let mut dense_scale = Box::new([0.0; ELEMENT_BLOCK]);
        let mut elem_row_scale = [1.0; NODE_UNKNOWNS];
        if ne > 0 {
            for (pos, s) in dense_scale.iter_mut().enumerate() {
                let (r, c) = (pos / ELEMENT_INPUTS, pos % ELEMENT_INPUTS);
                *s = col_scale[o0 + c] / row_scale[r0 + r];
            }
            elem_row_scale.copy_from_slice(&row_scale[r0..r0 + NODE_UNKNOWNS]);
        }
        self.row_scale = row_scale;
        self.end_load_rows = end_load_rows;
        self.col_scale = col_scale;
        self.end_entry_scale = end_entry_scale;
        self.uniform_scales = uniform_scales;
        self.dense_scale = dense_scale;
        self.elem_row_scale = elem_row_scale;
        self.scaled_for = Some(model.scales);
    }
}

/// Each element's kind (elements of one kind have the same kernels in the
/// same order), and per kind whether one of its kernels has a block lane
/// copy, and a residual one.
pub(super) fn element_kinds(
    element_terms: &[(usize, usize)],
    element_terms_ptr: &[usize],
    kernels: &[&ElementKernel],
) -> (Vec<u32>, Vec<[bool; 2]>) {
    // Each kind's first element's terms: what later elements are compared with.
    let mut kinds: Vec<&[(usize, usize)]> = Vec::new();
    let mut lanes = Vec::new();
    let same = |a: &[(usize, usize)], b: &[(usize, usize)]| {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(&(x, _), &(y, _))| std::ptr::eq(kernels[x], kernels[y]))
    };
    let element_kind = element_terms_ptr
        .windows(2)
        .map(|w| {
            let terms = &element_terms[w[0]..w[1]];
            let kind = match kinds.iter().position(|k| same(k, terms)) {
                Some(i) => i,
                None => {
                    let any =
                        |f: fn(&ElementKernel) -> bool| terms.iter().any(|&(b, _)| f(kernels[b]));
                    lanes.push([
                        any(|k| k.set_block_lanes.is_some() || k.add_block_lanes.is_some()),
                        any(|k| k.residual_lanes.is_some()),
                    ]);
                    kinds.push(terms);
                    kinds.len() - 1
                }
            };
            kind as u32
        })
        .collect();
    (element_kind, lanes)
}
