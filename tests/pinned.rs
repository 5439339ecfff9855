//! Both ends pinned (docs/theory.md section 5, "Both ends pinned"): the roll gauge, the
//! coordination criterion, the free spin about the chord, and the determined
//! rod when the gauge conditions do not hold.

#![allow(clippy::needless_range_loop)]

use rodcore::effects::Effect;
use rodcore::ends::{Condition, Direction, EndInput, LoadFrame, Preset, resolve};
use rodcore::model::Model;
use rodcore::newton::SolveError;
use rodcore::rod::{Rod, Section};

fn pinned_span(section: Section, rx_moment_at_pl: Option<f64>, weight: Option<[f64; 3]>) -> Model {
    let rod = Rod::uniform(10.0, 30, section).unwrap();
    // Tangent along +X at both reference attitudes (body z -> X).
    let along_x = rodcore::quat::from_tangent_roll([1.0, 0.0, 0.0], 0.0).unwrap();
    let p0 = EndInput::new([0.0; 3], along_x, Some(Preset::Pinned));
    let mut pl = EndInput::new([8.0, 0.0, 0.0], along_x, Some(Preset::Pinned));
    if let Some(m) = rx_moment_at_pl {
        pl = pl.with(
            Direction::Rx,
            Condition::Load {
                value: m,
                frame: LoadFrame::Dead,
            },
        );
    }
    let ends = resolve(&p0, &pl, true, rod.length()).unwrap();
    assert!(
        ends.gauge,
        "two pinned ends take the gauge path by themselves"
    );
    let effects = weight
        .map(|w| vec![Effect::Weight { per_length: w }])
        .unwrap_or_default();
    Model::new(rod, ends, effects).unwrap()
}

#[test]
fn heavy_span_between_pins_takes_the_gauge_and_balances() {
    let w = [0.0, 0.0, -10.0];
    let sol = spanrod::solve(pinned_span(Section::isotropic(100.0, 80.0), None, Some(w)))
        .unwrap_or_else(|e| {
            panic!(
                "{e}\n{}",
                e.report().map(|r| r.history()).unwrap_or_default()
            )
        });
    assert!(sol.gauge(), "the solve reports the gauge path");
    let tau = sol.x[sol.model.layout().tau_index().unwrap()];
    assert!(
        tau.abs() < 1e-8 * sol.model.scales().moment,
        "gauge torque {tau}"
    );
    // Global balance: the support forces carry the whole weight.
    let ev = sol.end_values();
    for k in 0..3 {
        let total = ev.force[0][k] + ev.force[1][k] + w[k] * 10.0;
        assert!(total.abs() < 1e-9 * 100.0, "force balance {k}: {total}");
    }
    // A pin applies no moment.
    for j in 0..2 {
        for k in 0..3 {
            assert!(ev.moment[j][k].abs() < 1e-9, "pin moment {:?}", ev.moment);
        }
    }
    // It hangs: the midspan is below the supports, symmetric about x = 4.
    let nodes = sol.nodes();
    let mid = nodes[15].r;
    assert!(
        mid[2] < -1.0 && (mid[0] - 4.0).abs() < 1e-8,
        "midspan {mid:?}"
    );
}

#[test]
fn inconsistent_torque_about_the_chord_is_the_coordination_error() {
    let w = [0.0, 0.0, -10.0];
    let err = spanrod::solve(pinned_span(
        Section::isotropic(100.0, 80.0),
        Some(1.0),
        Some(w),
    ))
    .expect_err("a torque about the chord that nothing balances");
    match &err {
        spanrod::Error::Solve(SolveError::Coordination { torque, .. }) => {
            assert!(torque.abs() > 1e-3)
        }
        other => panic!("expected the coordination error, got: {other}"),
    }
    assert!(
        err.to_string()
            .starts_with("coordination: both ends pinned")
    );
}

#[test]
fn unloaded_span_between_pins_names_the_free_spin() {
    let err = spanrod::solve(pinned_span(Section::isotropic(100.0, 80.0), None, None))
        .expect_err("nothing restrains the spin about the chord");
    assert!(
        matches!(err, spanrod::Error::Solve(SolveError::FreeMode { .. })),
        "expected a free mode, got: {err}"
    );
    assert!(
        err.to_string()
            .contains("free mode, rigid rotation about the chord through P0 and PL"),
        "{err}"
    );
}

#[test]
fn unequal_bending_stiffnesses_determine_the_roll() {
    // A != B: the roll is not a gauge, the rod is determined without tau.
    let section = Section {
        a: 100.0,
        b: 150.0,
        c: 80.0,
    };
    let model = pinned_span(section, None, Some([0.0, 0.0, -10.0]));
    assert!(!model.layout().gauge);
    let sol = spanrod::solve(model).unwrap_or_else(|e| {
        panic!(
            "{e}\n{}",
            e.report().map(|r| r.history()).unwrap_or_default()
        )
    });
    assert!(!sol.gauge());
    let ev = sol.end_values();
    let total = ev.force[0][2] + ev.force[1][2] - 100.0;
    assert!(total.abs() < 1e-7, "vertical balance {total}");
}
