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
        for (v, s) in raw_vals.iter_mut().zip(&sys.entry_scale) {
            *v *= s;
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
/// from the model (scales, load rates, static parameters) is derived again.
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
