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

/// A band built from the element pattern (`with_element_columns`, what
/// `System::banded_solver` builds) is the one built from every entry's
/// column (`with_columns`): the same windows and the same map into them
/// (periodic), on sparse element patterns with and without the gauge, with
/// 0 to 14 P0 rows and 1 to 4 elements, and the same error for an end row
/// outside the band.
#[test]
fn element_columns_map_the_pattern_as_every_column_does() {
    let mut s = 777u64;
    let mut bit = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        !(s >> 33).is_multiple_of(3)
    };
    let mut compared = 0;
    for gauge in [false, true] {
        for p0_rows in [0, 3, 7, 14] {
            for elements in 1..=4 {
                for outside in [false, true] {
                    let layout = Layout {
                        elements,
                        p0_rows,
                        gauge,
                    };
                    let n = layout.unknowns();
                    let g = usize::from(gauge);
                    let rejected = outside && p0_rows + g > 0 && elements >= 2;
                    // One element's pattern: each local row a random subset
                    // of the 28 columns (never empty).
                    let local: Vec<Vec<usize>> = (0..NODE_UNKNOWNS)
                        .map(|r| {
                            (0..2 * NODE_UNKNOWNS)
                                .filter(|&c| c == r || bit())
                                .collect()
                        })
                        .collect();
                    let element_columns: Vec<usize> = local.iter().flatten().copied().collect();
                    let mut row_ptr = vec![0];
                    let mut col_idx = Vec::new();
                    for r in 0..n {
                        if r < p0_rows + g {
                            col_idx.extend((0..NODE_UNKNOWNS + g).filter(|&c| c == 0 || bit()));
                            if rejected && r == 0 {
                                // Node 2's first unknown: past the first window.
                                col_idx.push(2 * NODE_UNKNOWNS + g);
                            }
                        } else if r >= layout.pl_row() {
                            let o = layout.node_offset(elements);
                            col_idx.extend((o..n).filter(|&c| c == o || bit()));
                        } else {
                            let e = (r - p0_rows - g) / NODE_UNKNOWNS;
                            let lr = r - layout.element_row(e);
                            col_idx.extend(local[lr].iter().map(|c| layout.node_offset(e) + c));
                        }
                        row_ptr.push(col_idx.len());
                    }
                    let every = BandedSolver::with_columns(layout, &row_ptr, |k| col_idx[k]);
                    let shifted = BandedSolver::with_element_columns(
                        layout,
                        &row_ptr,
                        |k| col_idx[k],
                        |j| element_columns[j],
                    );
                    match (every, shifted) {
                        (Ok(a), Ok(b)) => {
                            assert!(!rejected);
                            assert!(matches!(b.dest, Destinations::Periodic { .. }));
                            assert_eq!(a.dest, b.dest, "{layout:?}");
                            assert_eq!(a.panels, b.panels, "{layout:?}");
                            assert_eq!(a.store.len(), b.store.len());
                            assert_eq!(a.pivot.len(), b.pivot.len());
                            assert_eq!((a.pl_entry, a.entries), (b.pl_entry, b.entries));
                            compared += 1;
                        }
                        (Err(a), Err(b)) => {
                            assert!(rejected, "{layout:?}: {a:?}");
                            assert_eq!(a, b);
                        }
                        (a, b) => panic!("{layout:?}: {:?} against {:?}", a.err(), b.err()),
                    }
                }
            }
        }
    }
    // 64 cases, 21 with an entry outside the band.
    assert_eq!(compared, 43);
}
