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
