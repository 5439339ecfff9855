//! Every generated kernel against the independent num-dual reference: residuals
//! and Jacobians at 1,000 seeded random states per kernel plus the special states
//! (q = q_ref, q = -q_ref, zero curvature, still water), every entry num-dual
//! finds nonzero inside the generated pattern, and finite differences as a third
//! opinion on both.

use rodcore::kernel::{ElementTerm, EndRow, KernelSet, MAX_ELEMENT_PARAMS};
use rodcore::reference::Reference;
use spanrod::kernels::{ELEMENT_KERNELS, END_KERNELS, Generated};
use spanrod_cli::check::{self, FD_RTOL, RTOL, Rng, Special};

#[test]
fn tables_follow_the_model_order_and_the_contract() {
    for term in ElementTerm::ALL {
        let (g, r) = (Generated.element(term), Reference.element(term));
        assert_eq!(g.name, term.name());
        assert_eq!(r.name, term.name());
        // The generated kernels and the term table come from the same
        // declaration; the reference takes its names from the table.
        assert_eq!(g.params, term.param_names(), "{}", term.name());
        assert_eq!(r.params, term.param_names(), "{}", term.name());
        assert_eq!(g.params.len(), term.param_count());
    }
    // Every generated kernel has its term, in the same order.
    assert_eq!(ELEMENT_KERNELS.len(), ElementTerm::ALL.len());
    assert_eq!(END_KERNELS.len(), EndRow::ALL.len());
    assert_eq!(
        Some(MAX_ELEMENT_PARAMS),
        ElementTerm::ALL.iter().map(|t| t.param_count()).max()
    );
    for row in EndRow::ALL {
        let (g, r) = (Generated.end_row(row), Reference.end_row(row));
        assert_eq!(g.name, row.name());
        assert_eq!(r.name, row.name());
        assert_eq!(g.params, row.param_names(), "{}", row.name());
        assert_eq!(r.params, row.param_names(), "{}", row.name());
        assert_eq!(g.params.len(), row.param_count());
    }
}

#[test]
fn generated_matches_reference_everywhere() {
    let reports = check::check_all(&Generated, &Reference, 20261213, 1000, 50, 20);
    let mut failed = Vec::new();
    for r in &reports {
        let ok = r.versus_reference.passes(RTOL) && r.fd_first <= FD_RTOL && r.fd_second <= FD_RTOL;
        if !ok {
            failed.push(format!("{r:?}"));
        }
        // Special states were part of it.
        assert!(
            r.states >= 1000 + 2 * 50,
            "{}: only {} states",
            r.name,
            r.states
        );
    }
    assert!(failed.is_empty(), "kernels failing:\n{}", failed.join("\n"));
}

#[test]
fn residual_function_equals_eval_residual() {
    let mut rng = Rng::new(7);
    for term in ElementTerm::ALL {
        let k = Generated.element(term);
        for _ in 0..50 {
            let (x, p) = check::element_state(&mut rng, term, Special::None);
            let (mut r1, mut r2) = ([0.0; 14], [0.0; 14]);
            let mut jac = vec![0.0; k.pattern.len()];
            (k.eval)(&x, &p, &mut r1, &mut jac);
            (k.residual)(&x, &p, &mut r2);
            assert_eq!(r1, r2, "{}", k.name);
        }
    }
    for row in EndRow::ALL {
        let k = Generated.end_row(row);
        for _ in 0..50 {
            let (x, p) = check::end_state(&mut rng, row, Special::None);
            let mut jac = vec![0.0; k.pattern.len()];
            assert_eq!(
                (k.eval)(&x, &p, &mut jac),
                (k.residual)(&x, &p),
                "{}",
                k.name
            );
        }
    }
}

/// `add_block` is what the assembly calls, at every vector level this CPU
/// has (the AVX-512 copy and the portable code): the same residual and the
/// same Jacobian entries as `eval`, bit for bit, added at their dense
/// positions, and nothing outside the pattern. Also for the reference set,
/// whose `add_block` wraps its dense `eval`.
#[test]
fn add_block_equals_eval_scattered_bit_for_bit() {
    use rodcore::kernel::{Simd, SimdLevel};
    let mut rng = Rng::new(11);
    let levels = [SimdLevel::Avx512, SimdLevel::Avx, SimdLevel::Portable];
    for set in [&Generated as &dyn KernelSet, &Reference] {
        for term in ElementTerm::ALL {
            let k = set.element(term);
            for round in 0..60 {
                let simd = Simd::detect().at_most(levels[round % 3]);
                let (x, p) = check::element_state(&mut rng, term, Special::None);
                let (mut r1, mut r2) = ([0.0; 14], [0.5; 14]);
                let mut jac = vec![0.0; k.pattern.len()];
                (k.eval)(&x, &p, &mut r1, &mut jac);
                // Accumulation onto a block that already holds values: `add_block` adds.
                let mut block = [0.25; 392];
                (k.add_block)(simd, &x, &p, &mut r2, &mut block);
                let mut expected = [0.25; 392];
                for (&(r, c), j) in k.pattern.iter().zip(&jac) {
                    expected[usize::from(r) * 28 + usize::from(c)] += j;
                }
                for (a, b) in r2.iter().zip(&r1) {
                    assert_eq!(
                        a.to_bits(),
                        (b + 0.5).to_bits(),
                        "{} at {simd:?}: residual",
                        k.name
                    );
                }
                for (pos, (a, b)) in block.iter().zip(&expected).enumerate() {
                    assert_eq!(
                        a.to_bits(),
                        b.to_bits(),
                        "{} at {simd:?}: entry {pos}",
                        k.name
                    );
                }
            }
        }
    }
}

#[test]
fn log_at_the_identity_is_exact() {
    // q = q_ref exactly: phi = 0 and dphi/dq = 2 d vec(q ⊗ conj(q_ref)) / dq, with
    // no NaN, the state of every clamped end at a straight start.
    let k = Generated.end_row(EndRow::Rotation);
    let kz = Generated.end_row(EndRow::RotationZero);
    let mut rng = Rng::new(99);
    for _ in 0..100 {
        let (x, mut p) = check::end_state(&mut rng, EndRow::Rotation, Special::AtReference);
        p[7] = 0.0;
        let (v, j) = check::end_dense(k, &x, &p);
        let (vz, jz) = check::end_dense(kz, &x, &p[..7]);
        assert!(v.abs() < 1e-15 && vz.abs() < 1e-15);
        for c in 0..15 {
            assert!(
                (j[c] - 2.0 * jz[c]).abs() < 1e-14,
                "column {c}: {} vs 2 x {}",
                j[c],
                jz[c]
            );
        }
    }
}

#[test]
fn still_water_gives_zero_load_and_finite_jacobian() {
    let mut rng = Rng::new(5);
    for term in [
        ElementTerm::HydroCurrent,
        ElementTerm::HydroWave,
        ElementTerm::Hydro,
    ] {
        let k = Generated.element(term);
        for _ in 0..100 {
            let (x, p) = check::element_state(&mut rng, term, Special::StillWater);
            let (res, jac) = check::element_dense(k, &x, &p);
            assert!(res.iter().all(|v| *v == 0.0), "{}: {res:?}", k.name);
            assert!(jac.iter().flatten().all(|v| v.is_finite() && *v == 0.0));
        }
    }
}

/// `set_block`, where a generated kernel has one, is `add_block` on a zero
/// block: the same residual added and the same entries, bit for bit, stored
/// at their positions, nothing else touched.
#[test]
fn set_block_equals_add_block_on_a_zero_block() {
    let simd = rodcore::kernel::Simd::detect();
    let mut rng = Rng::new(23);
    let mut checked = 0;
    for term in ElementTerm::ALL {
        let k = Generated.element(term);
        let Some(set_block) = k.set_block else {
            continue;
        };
        checked += 1;
        for _ in 0..50 {
            let (x, p) = check::element_state(&mut rng, term, Special::None);
            let (mut r1, mut r2) = ([0.5; 14], [0.5; 14]);
            let mut added = [0.0; 392];
            (k.add_block)(simd, &x, &p, &mut r1, &mut added);
            // Off the pattern `set_block` leaves the block as it was.
            let mut set = [0.25; 392];
            set_block(simd, &x, &p, &mut r2, &mut set);
            let mut on_pattern = [false; 392];
            for &(r, c) in k.pattern {
                on_pattern[usize::from(r) * 28 + usize::from(c)] = true;
            }
            assert_eq!(r1.map(f64::to_bits), r2.map(f64::to_bits), "{}", k.name);
            for pos in 0..392 {
                let expected = if on_pattern[pos] { added[pos] } else { 0.25 };
                assert_eq!(set[pos].to_bits(), expected.to_bits(), "{}: {pos}", k.name);
            }
        }
    }
    assert!(checked >= 2, "the bare rod and the joint have a set_block");
}

/// The lane copies, where a generated kernel has them, compute in every lane
/// the bits of the scalar function on that lane's inputs: four different
/// random elements (and states the default scheme meets: a quaternion at the
/// reference, zero curvature, still water). `set_block_lanes` stores onto a
/// block that is zero off the pattern (as the assembly's is); `add_block_lanes`
/// adds onto a block holding values, `-0.0` among them, that must stay as they
/// are wherever the kernel has no entry. The whole block is compared.
#[test]
fn lane_copies_equal_the_scalar_kernels_lane_by_lane() {
    use rodcore::kernel::{LANES, Simd};
    let simd = Simd::detect();
    let mut rng = Rng::new(29);
    let mut with_lanes = Vec::new();
    for term in ElementTerm::ALL {
        let k = Generated.element(term);
        let Some(res_lanes) = k.residual_lanes else {
            assert!(
                k.set_block_lanes.is_none() && k.add_block_lanes.is_none(),
                "{}",
                k.name
            );
            continue;
        };
        // Exactly one block copy, the one that matches the scalar kernels.
        let (lanes, scalar, start): (rodcore::kernel::ElementBlockLanesFn, _, f64) =
            match (k.set_block_lanes, k.add_block_lanes, k.set_block) {
                (Some(f), None, Some(s)) => (f, s, 0.0),
                (None, Some(f), None) => (f, k.add_block, 0.125),
                _ => panic!("{}: lane copies do not match the scalar ones", k.name),
            };
        with_lanes.push(k.name);
        let specials = [
            Special::None,
            Special::AtReference,
            Special::ZeroCurvature,
            Special::StillWater,
        ];
        for round in 0..50 {
            let states: Vec<_> = (0..LANES)
                .map(|l| check::element_state(&mut rng, term, specials[(round + l) % 4]))
                .collect();
            let initial: [f64; 392] = std::array::from_fn(|pos| {
                if start == 0.0 {
                    0.0
                } else if pos % 3 == 0 {
                    -0.0
                } else {
                    start * pos as f64
                }
            });
            let mut res = [[0.5; 14]; LANES];
            let mut res_alone = [[-0.0; 14]; LANES];
            let mut blocks = [initial; LANES];
            {
                let x = std::array::from_fn(|l| &states[l].0);
                let p = std::array::from_fn(|l| &states[l].1[..]);
                let [b0, b1, b2, b3] = &mut blocks;
                lanes(simd, x, p, &mut res, [b0, b1, b2, b3]);
                res_lanes(simd, x, p, &mut res_alone);
            }
            for (l, (x, p)) in states.iter().enumerate() {
                let mut r = [0.5; 14];
                let mut b = initial;
                scalar(simd, x, p, &mut r, &mut b);
                assert_eq!(
                    r.map(f64::to_bits),
                    res[l].map(f64::to_bits),
                    "{} lane {l}",
                    k.name
                );
                for pos in 0..392 {
                    assert_eq!(
                        b[pos].to_bits(),
                        blocks[l][pos].to_bits(),
                        "{}: lane {l}, {pos}",
                        k.name
                    );
                }
                let mut r = [-0.0; 14];
                (k.residual)(x, p, &mut r);
                assert_eq!(
                    r.map(f64::to_bits),
                    res_alone[l].map(f64::to_bits),
                    "{} residual lane {l}",
                    k.name
                );
            }
        }
    }
    assert_eq!(
        with_lanes,
        ["base", "weight", "hydro_current", "hydro_wave", "hydro"]
    );
}

/// The assembly stores the bare rod's entries (`set_block`) and reads the
/// parameters of a block without load rate in place; on the landing string
/// (bare rod, weight and Morison terms, two joints) at a load factor that
/// moves the weight and the water density, its scaled residual and Jacobian
/// are `evaluate_raw`'s (every term added onto zeros, parameters filled),
/// scaled, equal as numbers.
#[test]
fn assembly_storing_the_first_term_matches_the_raw_evaluation() {
    use rodcore::assembly::System;
    let scene = spanrod_cli::bench::scenes::landing_string_scene(24).expect("landing string");
    let model = scene.model.clone();
    let terms: Vec<ElementTerm> = model.blocks().iter().map(|b| b.term()).collect();
    assert!(
        terms.starts_with(&[ElementTerm::Base, ElementTerm::Weight, ElementTerm::Hydro]),
        "{terms:?}"
    );
    let (mut x, _) = rodcore::start::strategy(&model);
    for (i, v) in x.iter_mut().enumerate() {
        *v += 1e-3 * ((i * 7919) % 13) as f64;
    }
    let mut sys = System::new(model, &Generated);
    let (n, nnz) = (sys.unknowns(), sys.nnz());
    let (mut raw_res, mut raw_vals) = (vec![0.0; n], vec![0.0; nnz]);
    sys.evaluate_raw(&x, 0.7, &mut raw_res, Some(&mut raw_vals));
    for (r, s) in raw_res.iter_mut().zip(sys.row_scale()) {
        *r /= s;
    }
    let (mut res, mut vals) = (vec![f64::NAN; n], vec![f64::NAN; nnz]);
    sys.evaluate(&x, 0.7, &mut res, Some(&mut vals));
    assert_eq!(res, raw_res, "residual");
    // Entry scales are col_scale / row_scale per CSR entry.
    let mut k = 0;
    for r in 0..n {
        for idx in sys.row_ptr()[r]..sys.row_ptr()[r + 1] {
            let expected =
                raw_vals[idx] * (sys.col_scale()[sys.col_idx()[idx]] / sys.row_scale()[r]);
            assert_eq!(vals[idx], expected, "entry {idx} (row {r})");
            k += 1;
        }
    }
    assert_eq!(k, nnz);
    let mut alone = vec![f64::NAN; n];
    sys.evaluate(&x, 0.7, &mut alone, None);
    assert_eq!(alone, res, "residual alone");
}

/// Records what the assembly hands over: end rows and element blocks with
/// their residual rows, by element.
#[derive(Default)]
struct Recorder {
    ends: Vec<(usize, Vec<f64>, f64)>,
    elements: std::collections::BTreeMap<usize, (Vec<f64>, Vec<f64>)>,
}

impl rodcore::assembly::JacobianSink for Recorder {
    fn end_row(&mut self, row: usize, _entries: std::ops::Range<usize>, vals: &[f64], res: f64) {
        self.ends.push((row, vals.to_vec(), res));
    }
    fn element(&mut self, e: usize, block: &[f64; 392], res: &[f64; 14]) {
        self.elements.insert(e, (block.to_vec(), res.to_vec()));
    }
}

/// The lane batches take four consecutive elements of one kind wherever a
/// part starts: the landing string (two joints, elements in and out of the
/// water) assembled in two parts, the bottom one last element first, hands
/// over the same blocks and residual rows, bit for bit, as the whole
/// evaluation, at every split point.
#[test]
fn assembly_by_parts_matches_the_whole_bit_for_bit() {
    use rodcore::assembly::{Part, System};
    let scene = spanrod_cli::bench::scenes::landing_string_scene(24).expect("landing string");
    let model = scene.model.clone();
    let (mut x, _) = rodcore::start::strategy(&model);
    for (i, v) in x.iter_mut().enumerate() {
        *v += 1e-3 * ((i * 7919) % 13) as f64;
    }
    let mut sys = System::new(model, &Generated);
    let n = sys.unknowns();
    let ne = sys.model().layout().elements;
    let mut whole = Recorder::default();
    let mut res = vec![f64::NAN; n];
    sys.evaluate_into(&x, 0.7, &mut res, &mut whole);
    let mut res_alone = vec![f64::NAN; n];
    sys.evaluate(&x, 0.7, &mut res_alone, None);
    let bits = |v: &[f64]| v.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&res), bits(&res_alone), "residual alone");
    for from in 1..ne {
        let split = sys.part_row(from);
        let (mut s0, mut s1) = (sys.scratch(), sys.scratch());
        let (mut top, mut bottom) = (Recorder::default(), Recorder::default());
        let (mut r0, mut r1) = (vec![f64::NAN; split], vec![f64::NAN; n - split]);
        sys.evaluate_part(
            &mut s0,
            &x,
            0.7,
            Part::Top { elements: from },
            &mut r0,
            Some(&mut top),
        );
        sys.evaluate_part(
            &mut s1,
            &x,
            0.7,
            Part::Bottom { from },
            &mut r1,
            Some(&mut bottom),
        );
        assert_eq!(bits(&r0), bits(&res[..split]), "top residual, split {from}");
        assert_eq!(
            bits(&r1),
            bits(&res[split..]),
            "bottom residual, split {from}"
        );
        let (mut a0, mut a1) = (vec![f64::NAN; split], vec![f64::NAN; n - split]);
        sys.evaluate_part::<Recorder>(
            &mut s0,
            &x,
            0.7,
            Part::Top { elements: from },
            &mut a0,
            None,
        );
        sys.evaluate_part::<Recorder>(&mut s1, &x, 0.7, Part::Bottom { from }, &mut a1, None);
        assert_eq!(
            bits(&a0),
            bits(&res[..split]),
            "top residual alone, split {from}"
        );
        assert_eq!(
            bits(&a1),
            bits(&res[split..]),
            "bottom residual alone, split {from}"
        );
        let mut parts = top.elements;
        parts.extend(bottom.elements);
        assert_eq!(parts.len(), ne);
        for (e, (block, rows)) in &whole.elements {
            let (b, r) = &parts[e];
            assert_eq!(bits(b), bits(block), "element {e} block, split {from}");
            assert_eq!(bits(r), bits(rows), "element {e} rows, split {from}");
        }
        let mut ends = top.ends;
        ends.extend(bottom.ends);
        assert_eq!(ends.len(), whole.ends.len());
    }
}

/// Every vector level's copy of every lane function (AVX-512, AVX, and the
/// portable lane-by-lane loop), where this CPU has the level, against the
/// portable scalar kernel lane by lane, bit for bit: the entry point runs the
/// copy of the level its `Simd` proves, lowered here with `Simd::at_most`.
#[test]
fn each_instruction_set_copy_of_the_lane_functions_equals_the_scalar_kernels() {
    use rodcore::kernel::{LANES, Simd, SimdLevel};
    let mut copies = Vec::new();
    for level in [SimdLevel::Avx512, SimdLevel::Avx, SimdLevel::Portable] {
        let simd = Simd::detect().at_most(level);
        for term in [
            ElementTerm::Base,
            ElementTerm::Weight,
            ElementTerm::HydroCurrent,
            ElementTerm::HydroWave,
            ElementTerm::Hydro,
        ] {
            copies.push((term, simd, level));
        }
    }
    let mut rng = Rng::new(31);
    let mut ran = 0;
    for (term, simd, level) in copies {
        if simd.level() != level {
            eprintln!("{term:?}: the {level:?} lane copy not run, this CPU lacks it");
            continue;
        }
        ran += 1;
        let k = Generated.element(term);
        let sets = k.set_block.is_some();
        let block_copy = k
            .set_block_lanes
            .or(k.add_block_lanes)
            .expect("a lane copy");
        let residual_copy = k.residual_lanes.expect("a residual lane copy");
        for round in 0..30 {
            let special = if round % 3 == 0 {
                Special::StillWater
            } else {
                Special::None
            };
            let states: Vec<_> = (0..LANES)
                .map(|_| check::element_state(&mut rng, term, special))
                .collect();
            let initial = [if sets { 0.0 } else { 0.375 }; 392];
            let (mut res, mut alone, mut blocks) =
                ([[0.5; 14]; LANES], [[0.5; 14]; LANES], [initial; LANES]);
            {
                let x = std::array::from_fn(|l| &states[l].0);
                let p = std::array::from_fn(|l| &states[l].1[..]);
                let [b0, b1, b2, b3] = &mut blocks;
                block_copy(simd, x, p, &mut res, [b0, b1, b2, b3]);
                residual_copy(simd, x, p, &mut alone);
            }
            for (l, (x, p)) in states.iter().enumerate() {
                let (mut r, mut b, mut ra) = ([0.5; 14], initial, [0.5; 14]);
                match k.set_block {
                    Some(set_block) => set_block(Simd::PORTABLE, x, p, &mut r, &mut b),
                    None => (k.add_block)(Simd::PORTABLE, x, p, &mut r, &mut b),
                }
                (k.residual)(x, p, &mut ra);
                let bits = |v: &[f64]| v.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&r), bits(&res[l]), "{term:?} lane {l}: residual");
                assert_eq!(bits(&b), bits(&blocks[l]), "{term:?} lane {l}: block");
                assert_eq!(
                    bits(&ra),
                    bits(&alone[l]),
                    "{term:?} lane {l}: residual alone"
                );
            }
        }
    }
    assert!(ran > 0, "no lane copy could run on this CPU");
}
