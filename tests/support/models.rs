//! Models shared by the solver tests (assembly, banded and two-sided
//! eliminations, allocation counts), and the nudge that moves a solution off
//! equilibrium so that a Newton step has work to do.

use rodcore::effects::Effect;
use rodcore::ends::{EndInput, Preset, resolve};
use rodcore::model::Model;
use rodcore::rod::{Rod, Section};
use rodcore::start::quat_from_axes;

/// A 10 m rod pinned at both ends 9 m apart, with a weight of 5 N/m along -z:
/// the roll gauge `tau` is unknown 0, so the banded LU's first window is 29
/// columns wide.
pub fn pinned_pinned(n: usize) -> Model {
    let q0 = quat_from_axes([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
    let p0 = EndInput::new([0.0; 3], q0, Some(Preset::Pinned));
    let pl = EndInput::new([9.0, 0.0, 0.0], q0, Some(Preset::Pinned));
    let ends = resolve(&p0, &pl, true, 10.0).expect("both pinned resolves");
    assert!(ends.gauge, "the case must exercise the gauge unknown");
    let rod = Rod::uniform(10.0, n, Section::isotropic(100.0, 80.0)).expect("rod");
    Model::new(
        rod,
        ends,
        vec![Effect::Weight {
            per_length: [0.0, 0.0, -5.0],
        }],
    )
    .expect("pinned-pinned model")
}

/// Adds up to `12 amplitude` to every unknown, in a fixed pattern that no two
/// neighbours share, so that the state is regular but off the solution.
pub fn nudge(x: &mut [f64], amplitude: f64) {
    for (i, v) in x.iter_mut().enumerate() {
        *v += amplitude * ((i * 7919) % 13) as f64;
    }
}
