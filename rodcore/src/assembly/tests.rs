use super::*;
use crate::effects::Effect;
use crate::ends::{EndInput, Preset, resolve};
use crate::reference::Reference;
use crate::rod::{Rod, Section};
use crate::start::{self, quat_from_axes};

/// Pinned at both ends with weight (the gauge unknown) or clamped-free with
/// weight and intrinsic curvature (three term blocks),
/// at a state off equilibrium so every entry is exercised.
fn system(gauge: bool) -> (System<'static>, Vec<f64>) {
    let q0 = quat_from_axes([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
    let (a, b) = if gauge {
        (Preset::Pinned, Preset::Pinned)
    } else {
        (Preset::Clamped, Preset::Free)
    };
    let p0 = EndInput::new([0.0; 3], q0, Some(a));
    let pl = EndInput::new([9.0, 0.0, 0.0], q0, Some(b));
    let ends = resolve(&p0, &pl, true, 10.0).expect("ends resolve");
    assert_eq!(ends.gauge, gauge);
    let rod = Rod::uniform(10.0, 9, Section::isotropic(100.0, 80.0)).expect("rod");
    let mut effects = vec![Effect::Weight {
        per_length: [0.0, 0.3, -5.0],
    }];
    if !gauge {
        // (With the gauge, curvature puts tau into the PL rows, outside the band.)
        effects.push(Effect::IntrinsicCurvature {
            curvature: [0.01, -0.02, 0.03],
        });
    }
    let model = Model::new(rod, ends, effects).unwrap();
    let (mut x, _) = start::strategy(&model);
    for (i, v) in x.iter_mut().enumerate() {
        *v += 1e-3 * ((i * 7919) % 13) as f64;
    }
    (System::new(model, &Reference), x)
}

#[test]
fn element_by_element_evaluation_matches_the_raw_one_scaled_bit_for_bit() {
    for gauge in [false, true] {
        let (mut sys, x) = system(gauge);
        let (n, nnz) = (sys.unknowns(), sys.nnz());
        let (mut raw_res, mut raw_vals) = (vec![0.0; n], vec![0.0; nnz]);
        sys.evaluate_raw(&x, 0.7, &mut raw_res, Some(&mut raw_vals));
        for (r, s) in raw_res.iter_mut().zip(&sys.row_scale) {
            *r /= s;
        }
        for (k, v) in raw_vals.iter_mut().enumerate() {
            *v *= sys.entry_scale(k);
        }
        // Stale values in the output buffers must not leak through.
        let (mut res, mut vals) = (vec![f64::NAN; n], vec![f64::NAN; nnz]);
        sys.evaluate(&x, 0.7, &mut res, Some(&mut vals));
        assert_eq!(res, raw_res, "gauge {gauge}: residual");
        assert_eq!(vals, raw_vals, "gauge {gauge}: Jacobian");
        let mut alone = vec![f64::NAN; n];
        sys.evaluate(&x, 0.7, &mut alone, None);
        let worst = alone
            .iter()
            .zip(&res)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 1e-12,
            "gauge {gauge}: residual alone off by {worst}"
        );
    }
}

/// A clamped-free rod under weight, a tip force and intrinsic curvature
/// `k (1, -2, 3)` (1/m), of section stiffness `a` (N m^2) on `elements`
/// elements.
fn loaded(a: f64, weight: f64, tip: f64, elements: usize, k: f64) -> Model {
    use crate::ends::{Condition, Direction, LoadFrame};
    let q0 = quat_from_axes([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
    let p0 = EndInput::new([0.0; 3], q0, Some(Preset::Clamped));
    let load = Condition::Load {
        value: tip,
        frame: LoadFrame::Dead,
    };
    let pl = EndInput::new([10.0, 0.0, 0.0], q0, Some(Preset::Free)).with(Direction::Y, load);
    let ends = resolve(&p0, &pl, true, 10.0).expect("ends resolve");
    let rod = Rod::uniform(
        10.0,
        elements,
        Section {
            a,
            b: 1.3 * a,
            c: 80.0,
        },
    )
    .expect("rod");
    let effects = vec![
        Effect::Weight {
            per_length: [0.0, 0.0, weight],
        },
        Effect::IntrinsicCurvature {
            curvature: [k, -2.0 * k, 3.0 * k],
        },
    ];
    Model::new(rod, ends, effects).unwrap()
}

/// A system given a new model of the same structure assembles, bit for bit,
/// what a new system built from that model assembles: every value derived
/// from the model is derived again (the scales) or read from the new model
/// (the load rates and static parameters, [`Model::ramped_params`]).
/// A model of another structure is refused and the system keeps its own.
#[test]
fn set_model_equals_a_new_system_bit_for_bit() {
    let first = loaded(100.0, -5.0, 0.0, 9, 0.01);
    // Another curvature only: the same scales (kept), other parameters.
    let same_scales = loaded(100.0, -5.0, 0.0, 9, 0.02);
    assert_eq!(first.scales(), same_scales.scales());
    // Another stiffness, weight and tip load: other scales and other rates
    // (the first model's tip load is zero, so its row was static).
    let second = loaded(350.0, -12.0, 4.0, 9, 0.01);
    assert_ne!(first.scales(), second.scales());
    let mut warm = System::new(first, &Reference);
    for model in [same_scales, second.clone()] {
        warm.set_model(model.clone()).expect("the same structure");
        let mut cold = System::new(model.clone(), &Reference);
        let (mut x, _) = start::strategy(&model);
        for (i, v) in x.iter_mut().enumerate() {
            *v += 1e-3 * ((i * 7919) % 13) as f64;
        }
        let (n, nnz) = (cold.unknowns(), cold.nnz());
        for lambda in [0.0, 0.7, 1.0] {
            let (mut rw, mut vw) = (vec![0.0; n], vec![0.0; nnz]);
            let (mut rc, mut vc) = (vec![0.0; n], vec![0.0; nnz]);
            warm.evaluate(&x, lambda, &mut rw, Some(&mut vw));
            cold.evaluate(&x, lambda, &mut rc, Some(&mut vc));
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&rw), bits(&rc), "residual at lambda = {lambda}");
            assert_eq!(bits(&vw), bits(&vc), "Jacobian at lambda = {lambda}");
        }
        assert_eq!(warm.row_scale(), cold.row_scale());
        assert_eq!(warm.col_scale(), cold.col_scale());
    }
    // Another mesh: refused, and the system still assembles the second model.
    let e = warm
        .set_model(loaded(100.0, -5.0, 0.0, 10, 0.01))
        .unwrap_err();
    assert_eq!(e.part, "the unknowns (mesh, gauge or extensibility)");
    assert_eq!(warm.model().layout(), second.layout());
}

/// The pinned-pinned rod of [`system`] under weight with a seabed plane that
/// cuts it, so that the state has elements on both branches of the
/// complementarity row (`crate::contact`): a horizontal plane, or a sloped
/// one (the rows rotated into the plane's frame).
fn contact_system(normal: [f64; 3], z: f64, factor: f64) -> (System<'static>, Vec<f64>) {
    let (sys, x) = system(true);
    let seabed = crate::contact::Seabed::plane(z, normal)
        .and_then(|s| s.with_complementarity_factor(factor))
        .expect("a valid plane");
    let model = sys.model().clone().with_seabed(seabed).expect("midpoint");
    (System::new(model, &Reference), x)
}

/// How many contact elements are on the gap branch at `x` (full load).
fn active_elements(sys: &System, x: &[f64]) -> usize {
    crate::contact::element_forces(sys.model(), x, &Reference)
        .iter()
        .filter(|p| **p != 0.0)
        .count()
}

#[test]
fn the_contact_rows_jacobian_is_the_derivative_of_their_residual_on_both_branches() {
    // At full load the rows are the rigid (min) ones; at load factor 0.5 they
    // are smoothed (`contact::smoothing_at`).
    for (normal, z, lambda) in [
        ([0.0, 0.0, 1.0], -1.6, 1.0),
        ([0.05, -0.03, 1.0], -1.7, 1.0),
        ([0.0, 0.0, 1.0], -1.6, 0.5),
        ([0.05, -0.03, 1.0], -1.7, 0.5),
    ] {
        let (mut sys, x) = contact_system(normal, z, 1.0);
        let active = active_elements(&sys, &x);
        let elements = sys.model().layout().elements;
        assert!(
            active > 0 && active < elements,
            "normal {normal:?}: {active} of {elements} elements on the gap branch"
        );
        let (n, nnz) = (sys.unknowns(), sys.nnz());
        let (mut res, mut vals) = (vec![0.0; n], vec![0.0; nnz]);
        sys.evaluate_raw(&x, lambda, &mut res, Some(&mut vals));
        // The element-by-element path gives the same numbers.
        let (mut scaled, mut scaled_vals) = (vec![0.0; n], vec![0.0; nnz]);
        sys.evaluate(&x, lambda, &mut scaled, Some(&mut scaled_vals));
        for i in 0..n {
            assert_eq!(scaled[i], res[i] / sys.row_scale[i], "row {i}");
        }
        for k in 0..nnz {
            assert_eq!(scaled_vals[k], vals[k] * sys.entry_scale(k), "entry {k}");
        }
        // Central differences, column by column, against the stored entries
        // (the branches are far from their kinks at this state: a step of
        // 1e-7 m or 1e-7 in q does not switch any).
        let h = 1e-7;
        let mut worst = 0.0f64;
        let biggest = vals.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for j in 0..n {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[j] += h;
            xm[j] -= h;
            let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
            sys.evaluate_raw(&xp, lambda, &mut rp, None);
            sys.evaluate_raw(&xm, lambda, &mut rm, None);
            for i in 0..n {
                let fd = (rp[i] - rm[i]) / (2.0 * h);
                let stored = (sys.row_ptr[i]..sys.row_ptr[i + 1])
                    .find(|&k| sys.col_idx()[k] == j)
                    .map_or(0.0, |k| vals[k]);
                worst = worst.max((fd - stored).abs());
            }
        }
        assert!(
            worst < 1e-6 * biggest,
            "normal {normal:?}, lambda {lambda}: Jacobian off its finite differences by {worst} (largest entry {biggest})"
        );
        assert_eq!(active_elements(&sys, &x), active);
    }
}

/// On soil (`contact::soil_rows`) the stored Jacobian is the central
/// difference of the residual too, on the horizontal and a sloped plane, at
/// full load (the semi-smooth `max`) and inside the load path (smoothed),
/// with nodes on both sides of the plane; and the soil's entries are not
/// lost in the comparison (the soil changes the Jacobian by more than the
/// tolerance).
#[test]
fn the_soil_rows_jacobian_is_the_derivative_of_their_residual() {
    for (normal, lambda) in [
        ([0.0, 0.0, 1.0], 1.0),
        ([0.05, -0.03, 1.0], 1.0),
        ([0.0, 0.0, 1.0], 0.5),
        ([0.05, -0.03, 1.0], 0.5),
    ] {
        let (sys0, x) = system(true);
        // The plane through the middle of the nodes' heights along it.
        let layout = sys0.model().layout();
        let mut heights: Vec<f64> = (0..layout.nodes())
            .map(|i| {
                let o = layout.node_offset(i);
                crate::vec3::dot(normal, [x[o], x[o + 1], x[o + 2]]) / normal[2]
            })
            .collect();
        heights.sort_by(f64::total_cmp);
        // Distinct heights only (the rod is symmetric), so that no node is
        // at the kink of `max(0, -g)`.
        heights.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
        let z = 0.5 * (heights[heights.len() / 2] + heights[heights.len() / 2 - 1]);
        let plane = crate::contact::Seabed::plane(z, normal).expect("a valid plane");
        let soil = plane.with_stiffness(1e3).expect("a stiffness");
        let pressed = crate::contact::soil_node_forces(
            &sys0.model().clone().with_seabed(soil).expect("midpoint"),
            &x,
        )
        .expect("soil")
        .0;
        let count = pressed.iter().filter(|p| **p > 0.0).count();
        assert!(
            count > 0 && count < pressed.len(),
            "{count} of {} nodes pressed",
            pressed.len()
        );
        let mut without = System::new(sys0.model().clone(), &Reference);
        let mut sys = System::new(
            sys0.model().clone().with_seabed(soil).expect("midpoint"),
            &Reference,
        );
        let (n, nnz) = (sys.unknowns(), sys.nnz());
        let (mut res, mut vals) = (vec![0.0; n], vec![0.0; nnz]);
        sys.evaluate_raw(&x, lambda, &mut res, Some(&mut vals));
        let (mut res0, mut vals0) = (vec![0.0; without.unknowns()], vec![0.0; without.nnz()]);
        without.evaluate_raw(&x, lambda, &mut res0, Some(&mut vals0));
        let h = 1e-7;
        let mut worst = 0.0f64;
        let mut soil_part = 0.0f64;
        let biggest = vals.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for j in 0..n {
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[j] += h;
            xm[j] -= h;
            let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
            sys.evaluate_raw(&xp, lambda, &mut rp, None);
            sys.evaluate_raw(&xm, lambda, &mut rm, None);
            for i in 0..n {
                let fd = (rp[i] - rm[i]) / (2.0 * h);
                let stored = (sys.row_ptr[i]..sys.row_ptr[i + 1])
                    .find(|&k| sys.col_idx()[k] == j)
                    .map_or(0.0, |k| vals[k]);
                let bare = (without.row_ptr[i]..without.row_ptr[i + 1])
                    .find(|&k| without.col_idx()[k] == j)
                    .map_or(0.0, |k| vals0[k]);
                worst = worst.max((fd - stored).abs());
                soil_part = soil_part.max((stored - bare).abs());
            }
        }
        assert!(
            worst < 1e-6 * biggest,
            "normal {normal:?}, lambda {lambda}: Jacobian off its finite differences by {worst} (largest entry {biggest})"
        );
        assert!(
            soil_part > 1e3 * worst && soil_part > 1e-3 * biggest,
            "the soil's entries ({soil_part}) against the error ({worst})"
        );
    }
}

/// Each contact row is `-min(c g, P)` of the guarded node's gap `g` and the
/// force `P = -R0_z` the element's terms leave unbalanced, `R0_z` read from
/// the same model without a seabed: so a state with `g = 0` where `P > 0` and
/// `P = 0` where `g > 0` zeroes it for every `c`. Rows without contact and
/// the other rows keep their values.
#[test]
fn contact_rows_are_minus_the_min_of_the_gap_and_the_force_for_every_constant() {
    let (mut plain, x) = system(true);
    let n = plain.unknowns();
    let mut free = vec![0.0; n];
    plain.evaluate_raw(&x, 1.0, &mut free, None);
    let mut branches = [0usize; 2];
    for factor in [1e-3, 1.0, 1e3] {
        let (mut sys, _) = contact_system([0.0, 0.0, 1.0], -1.6, factor);
        let model = sys.model().clone();
        let seabed = *model.seabed().expect("a seabed");
        let c = model.contact_constant();
        let mut res = vec![0.0; n];
        sys.evaluate_raw(&x, 1.0, &mut res, None);
        for e in 0..model.layout().elements {
            let r = model.layout().element_row(e);
            for k in (0..14).filter(|&k| k != 10 && !(11..14).contains(&k)) {
                assert_eq!(
                    res[r + k],
                    free[r + k],
                    "factor {factor}, element {e}, row {k}"
                );
            }
            let r0z = free[r + 10];
            if !model.has_contact(e) {
                assert_eq!(res[r + 10], r0z, "element {e} has no contact row");
                continue;
            }
            let o = model.layout().node_offset(model.contact_node(e));
            let g = seabed.gap([x[o], x[o + 1], x[o + 2]]);
            let active = c * g < -r0z;
            branches[usize::from(active)] += 1;
            let expected = if active { -c * g } else { r0z };
            assert_eq!(res[r + 10], expected, "factor {factor}, element {e}");
            // The moment of `P = -R0_z` at node b, on both branches.
            let (a, b) = (model.layout().node_offset(e), o);
            let dr = [x[b] - x[a], x[b + 1] - x[a + 1], x[b + 2] - x[a + 2]];
            let arm = crate::vec3::cross(dr, [0.0, 0.0, 1.0]);
            for k in 0..3 {
                let expected = free[r + 11 + k] + 0.5 * arm[k] * -r0z;
                assert_eq!(res[r + 11 + k], expected, "factor {factor}, element {e}");
            }
        }
    }
    assert!(branches[0] > 0 && branches[1] > 0, "{branches:?}");
}

#[test]
fn seabeds_are_checked_and_refused_by_the_hermite_schemes() {
    use crate::contact::Seabed;
    let e = Seabed::horizontal(f64::NAN).unwrap_err();
    assert_eq!((e.field, e.rule), ("z", "must be finite (m)"));
    let e = Seabed::plane(0.0, [1.0, 0.0, 0.0]).unwrap_err();
    assert_eq!(e.field, "normal");
    assert!(e.to_string().contains("positive z component"), "{e}");
    let e = Seabed::horizontal(0.0)
        .and_then(|s| s.with_complementarity_factor(0.0))
        .unwrap_err();
    assert_eq!(e.value, vec![0.0]);
    // A sloped plane: unit normal, and the height of the plane below a point.
    let s = Seabed::plane(-2.0, [0.0, 0.3, 0.4]).unwrap();
    assert_eq!(s.normal(), [0.0, 0.6, 0.8]);
    assert!((s.height_at(0.0, 0.0) + 2.0).abs() < 1e-15);
    assert!(s.gap([0.0, 1.0, s.height_at(0.0, 1.0)]).abs() < 1e-15);
    let (t1, t2) = s.tangents();
    for (a, b) in [(t1, t2), (t1, s.normal()), (t2, s.normal())] {
        assert!(crate::vec3::dot(a, b).abs() < 1e-15);
    }

    let (sys, _) = system(true);
    let m = sys.model();
    let hermite = Model::with_scheme(
        m.rod().clone(),
        m.ends.clone(),
        m.effects().to_vec(),
        crate::scheme::Scheme::Hermite4,
    )
    .unwrap();
    let err = hermite
        .with_seabed(Seabed::horizontal(-1.0).unwrap())
        .unwrap_err();
    assert!(err.to_string().contains("\"seabed\""), "{err}");

    // Both ends pinned: rows guard node b, and the last element, whose node
    // b is PL's prescribed position, has none.
    let (sys, _) = contact_system([0.0, 0.0, 1.0], -1.0, 1.0);
    let m = sys.model();
    let last = m.layout().elements - 1;
    assert!(m.contact_guards_b() && m.has_contact(0) && !m.has_contact(last));
    assert_eq!(m.contact_node(0), 1);
}

/// The pinned-pinned rod of [`system`] over a twisted bathymetry grid
/// (`crate::bathymetry`) that cuts it, rigid or of soil: no node is on a
/// grid line, so each is inside one bilinear cell, where the rows'
/// derivatives (of the gap, the normal and the tangents with the node's
/// position) are exact.
fn grid_system(
    stiffness: Option<f64>,
    friction: Option<(f64, f64, crate::contact::Slip)>,
) -> (System<'static>, Vec<f64>) {
    let (sys, x) = system(true);
    let xs = vec![-1.3, 2.7, 5.1, 10.4];
    let ys = vec![-0.9, 0.0057, 1.2];
    let z = ys
        .iter()
        .enumerate()
        .map(|(j, &y)| {
            xs.iter()
                .enumerate()
                .map(|(i, &x)| -1.75 + 0.04 * x - 0.3 * y + 0.1 * ((i + 2 * j) as f64).sin())
                .collect()
        })
        .collect();
    let mut grid = crate::contact::Bathymetry::new(xs, ys, z).expect("a valid grid");
    if let Some(k) = stiffness {
        grid = grid.with_stiffness(k).expect("a stiffness");
    }
    if let Some((axial, lateral, slip)) = friction {
        grid = grid
            .with_anisotropic_friction(axial, lateral, slip)
            .expect("friction");
    }
    let model = sys.model().clone().with_bathymetry(grid).expect("midpoint");
    (System::new(model, &Reference), x)
}

/// On a bathymetry grid, rigid and of soil, frictionless and with friction
/// (sliding toward PL, toward P0, dragged obliquely), at full load and
/// inside the load path, the stored Jacobian is the central difference of
/// the residual, with nodes on both branches (both sides of the surface).
/// The grid is twisted and sloped, so the entries from the derivatives of
/// the normal and the tangents with the node's position are part of what is
/// compared (without them the test fails).
#[test]
fn the_grid_rows_jacobian_is_the_derivative_of_their_residual() {
    use crate::contact::Slip;
    let slips = [
        None,
        Some((0.4, 0.0, Slip::TOWARD_PL)),
        Some((0.4, 0.0, Slip::TOWARD_P0)),
        Some((0.3, 0.5, Slip::new(1.0, -1.0).expect("a slip"))),
    ];
    let mut cases = vec![];
    for friction in slips {
        for stiffness in [None, Some(1e3)] {
            for lambda in [1.0, 0.5] {
                cases.push((stiffness, lambda, friction));
            }
        }
    }
    for (stiffness, lambda, friction) in cases {
        let (mut sys, x) = grid_system(stiffness, friction);
        let model = sys.model().clone();
        let grid = model.bathymetry().expect("a grid").clone();
        let pressed = match stiffness {
            None => active_elements(&sys, &x),
            Some(_) => crate::contact::soil_node_forces(&model, &x)
                .expect("soil")
                .0
                .iter()
                .filter(|p| **p > 0.0)
                .count(),
        };
        let layout = model.layout();
        let below = (0..layout.nodes())
            .filter(|&i| {
                let o = layout.node_offset(i);
                grid.gap([x[o], x[o + 1], x[o + 2]]) < 0.0
            })
            .count();
        assert!(
            pressed > 0 && below < layout.nodes() && below > 0,
            "stiffness {stiffness:?}: {pressed} pressed, {below} of {} nodes below",
            layout.nodes()
        );
        let (worst, biggest) = finite_difference_error(&mut sys, &x, lambda);
        assert!(
            worst < 1e-6 * biggest,
            "stiffness {stiffness:?}, lambda {lambda}, friction {friction:?}: Jacobian off its finite differences by {worst} (largest entry {biggest})"
        );
    }
}

/// The pinned-pinned rod of [`system`] inside a wellbore (`contact::Wellbore`)
/// whose path, an arc then a straight section, leaves the rod's axis so
/// that the nodes near P0 are inside the hole and those near PL are beyond
/// its wall: the state has elements on both branches of the rows.
fn hole_system(friction: Option<crate::contact::Motion>) -> (System<'static>, Vec<f64>) {
    use crate::contact::{PathArc, Wellbore};
    let (sys, x) = system(true);
    let dogleg: f64 = 0.012;
    let hold = [dogleg.cos(), 0.0, dogleg.sin()];
    let arcs = [
        PathArc {
            tangent: [1.0, 0.0, 0.0],
            normal: [0.0, 0.0, 1.0],
            dogleg,
            length: 6.0,
        },
        PathArc {
            tangent: hold,
            normal: [0.0; 3],
            dogleg: 0.0,
            length: 10.0,
        },
    ];
    let mut hole = Wellbore::new([-1.0, 0.002, 0.0], &arcs, 0.16, 0.1).expect("a valid hole");
    if let Some(motion) = friction {
        hole = hole.with_friction(0.3, 0.25, motion).expect("friction");
    }
    let model = sys.model().clone().with_wellbore(hole).expect("midpoint");
    (System::new(model, &Reference), x)
}

/// In a wellbore, at full load and inside the load path, the stored
/// Jacobian is the central difference of the residual, with nodes on both
/// branches; the entries from the derivatives of the foot on the path and
/// of the reaction's direction with the node's position are part of what
/// is compared (`contact::Wellbore::local`), and with friction those of
/// the friction's force and couple with the contact force and the foot.
#[test]
fn the_hole_rows_jacobian_is_the_derivative_of_their_residual() {
    use crate::contact::Motion;
    let cases = [
        (1.0, None),
        (0.5, None),
        (1.0, Some(Motion::TrippingIn)),
        (0.5, Some(Motion::TrippingOut)),
        (1.0, Some(Motion::Rotating)),
    ];
    for (lambda, friction) in cases {
        let (mut sys, x) = hole_system(friction);
        let model = sys.model().clone();
        let hole = model.wellbore().expect("a hole").clone();
        let layout = model.layout();
        let outside = (0..layout.nodes())
            .filter(|&i| {
                let o = layout.node_offset(i);
                hole.gap([x[o], x[o + 1], x[o + 2]]) < 0.0
            })
            .count();
        let active = active_elements(&sys, &x);
        assert!(
            active > 0 && outside > 0 && outside < layout.nodes(),
            "{active} active, {outside} of {} nodes outside",
            layout.nodes()
        );
        let (worst, biggest) = finite_difference_error(&mut sys, &x, lambda);
        assert!(
            worst < 1e-6 * biggest,
            "lambda {lambda}, friction {friction:?}: Jacobian off its finite differences by {worst} (largest entry {biggest})"
        );
    }
}

/// The largest gap between the assembled Jacobian of `sys` at `(x, lambda)`
/// and its central differences (step 1e-7), and the Jacobian's largest
/// entry: the contact rows' checks compare the two.
fn finite_difference_error(sys: &mut System, x: &[f64], lambda: f64) -> (f64, f64) {
    let (n, nnz) = (sys.unknowns(), sys.nnz());
    let (mut res, mut vals) = (vec![0.0; n], vec![0.0; nnz]);
    sys.evaluate_raw(x, lambda, &mut res, Some(&mut vals));
    let h = 1e-7;
    let mut worst = 0.0f64;
    let biggest = vals.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for j in 0..n {
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[j] += h;
        xm[j] -= h;
        let (mut rp, mut rm) = (vec![0.0; n], vec![0.0; n]);
        sys.evaluate_raw(&xp, lambda, &mut rp, None);
        sys.evaluate_raw(&xm, lambda, &mut rm, None);
        for i in 0..n {
            let fd = (rp[i] - rm[i]) / (2.0 * h);
            let stored = (sys.row_ptr[i]..sys.row_ptr[i + 1])
                .find(|&k| sys.col_idx()[k] == j)
                .map_or(0.0, |k| vals[k]);
            worst = worst.max((fd - stored).abs());
        }
    }
    (worst, biggest)
}

/// The element blocks live with the system's scratch between evaluations
/// (`ElementBlocks`): an evaluation at one state leaves nothing behind in
/// them that reaches the next. The same system evaluated at `x1`, then at
/// `x2`, gives bit for bit what a new system gives at `x2`, on the rod of
/// [`system`] (lane batches and single elements), and on a contact system
/// (whose rows rewrite the summed block).
#[test]
fn an_evaluation_leaves_nothing_for_the_next() {
    let first_apart =
        |a: &[f64], b: &[f64]| (0..a.len()).find(|&k| a[k].to_bits() != b[k].to_bits());
    let cases = [
        system(false),
        system(true),
        contact_system([0.0, 0.0, 1.0], -0.5, 1e3),
    ];
    for (c, (mut warm, x2)) in cases.into_iter().enumerate() {
        let model = warm.model().clone();
        let x1: Vec<f64> = x2
            .iter()
            .enumerate()
            .map(|(i, v)| v + 0.05 * ((i * 31) % 7) as f64 - 0.1)
            .collect();
        let (n, nnz) = (warm.unknowns(), warm.nnz());
        let (mut r, mut v) = (vec![0.0; n], vec![0.0; nnz]);
        warm.evaluate(&x1, 0.9, &mut r, Some(&mut v));
        warm.evaluate(&x2, 0.4, &mut r, Some(&mut v));
        let mut cold = System::new(model, &Reference);
        let (mut rc, mut vc) = (vec![0.0; n], vec![0.0; nnz]);
        cold.evaluate(&x2, 0.4, &mut rc, Some(&mut vc));
        assert_eq!(first_apart(&r, &rc), None, "case {c}: residual");
        assert_eq!(first_apart(&v, &vc), None, "case {c}: Jacobian entry");
    }
}
