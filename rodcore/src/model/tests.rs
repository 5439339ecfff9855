use super::*;
use crate::effects::Hydro;
use crate::ends::{EndInput, Preset, resolve};
use crate::rod::Section;

/// An effect the element blocks would sum but the end rows and the starts
/// take once (a second intrinsic curvature, a second hydrodynamic load, a
/// second extensibility) is refused by the model itself, for every
/// caller, naming both; effects that add (weights, point loads) may repeat.
#[test]
fn a_second_effect_of_a_single_kind_is_refused() {
    let rod = Rod::uniform(10.0, 4, Section::isotropic(100.0, 80.0)).unwrap();
    let q = [1.0, 0.0, 0.0, 0.0];
    let p0 = EndInput::new([0.0; 3], q, Some(Preset::Clamped));
    let pl = EndInput::new([0.0; 3], q, Some(Preset::Free));
    let ends = resolve(&p0, &pl, true, 10.0).unwrap();
    let curvature = |k| Effect::IntrinsicCurvature {
        curvature: [k, 0.0, 0.0],
    };
    let weight = Effect::Weight {
        per_length: [0.0, 0.0, -1.0],
    };
    let twice = vec![curvature(0.1), weight.clone(), curvature(0.2)];
    let e = Model::new(rod.clone(), ends.clone(), twice.clone()).unwrap_err();
    assert_eq!(
        e,
        ModelError::Duplicate {
            index: 2,
            first: 0,
            name: "intrinsic_curvature"
        }
    );
    assert_eq!(
        e.to_string(),
        "effect 2 (intrinsic_curvature): a second intrinsic_curvature effect (the first is \
         effect 0); give it once"
    );
    for scheme in Scheme::ALL {
        assert!(Model::with_scheme(rod.clone(), ends.clone(), twice.clone(), scheme).is_err());
    }
    let stiff = |ea| Effect::Extensible {
        axial_stiffness: ea,
    };
    assert!(Model::new(rod.clone(), ends.clone(), vec![stiff(1e6), stiff(2e6)]).is_err());
    assert!(Model::new(rod, ends, vec![weight.clone(), weight]).is_ok());
}

/// A curvature per element: one per element as given, finite, and a joint
/// wherever it changes (else the shared node would carry a spurious moment).
#[test]
fn an_intrinsic_curvature_profile_is_checked_by_element() {
    let s = Section::isotropic(100.0, 80.0);
    let q = [1.0, 0.0, 0.0, 0.0];
    let p0 = EndInput::new([0.0; 3], q, Some(Preset::Clamped));
    let pl = EndInput::new([0.0; 3], q, Some(Preset::Free));
    let ends = resolve(&p0, &pl, true, 3.0).unwrap();
    let profile = |w: Vec<[f64; 3]>| Effect::IntrinsicCurvatureProfile { curvature: w };
    let bend = [0.0, 1.5, 0.0];
    let jointed = Rod::with_joints_before(vec![1.0; 3], vec![s; 3], &[1, 2]).unwrap();
    let good = profile(vec![[0.0; 3], bend, [0.0; 3]]);
    let model = Model::new(jointed.clone(), ends.clone(), vec![good.clone()]).unwrap();
    // Slots: element 0, joint, element 1, joint, element 2; a joint holds
    // its P0 side's curvature.
    let per_slot: Vec<[f64; 3]> = (0..5).map(|e| model.intrinsic_curvature(e)).collect();
    assert_eq!(per_slot, [[0.0; 3], [0.0; 3], bend, bend, [0.0; 3]]);
    // Without the joints the jump is refused, naming the elements.
    let plain = Rod::new(vec![1.0; 3], vec![s; 3]).unwrap();
    let e = Model::new(plain, ends.clone(), vec![good]).unwrap_err();
    assert_eq!(
        e.to_string(),
        "effect 0 (intrinsic_curvature (varying along the rod)): curvature (1/m) = 1.5: element 1 \
         differs from element 0 ([0.0, 0.0, 0.0]) with no joint between them: a rod whose \
         intrinsic curvature changes needs a joint there (Rod::with_joints_before)"
    );
    let e = Model::new(
        jointed.clone(),
        ends.clone(),
        vec![profile(vec![[0.0; 3], [0.0, f64::NAN, 0.0], [0.0; 3]])],
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "effect 0 (intrinsic_curvature (varying along the rod)): curvature (1/m) = NaN: must be \
         finite (element 1)"
    );
    assert!(Model::new(jointed, ends, vec![profile(vec![bend; 2])]).is_err());
}

#[test]
fn slot_params_keep_each_slot_and_widen_short_rows_with_zeros() {
    let mut p: SlotParams = [vec![1.0, 2.0], vec![3.0, 4.0]].into_iter().collect();
    assert_eq!((p.len(), p.width()), (2, 2));
    assert_eq!(&p[1], &[3.0, 4.0]);
    p.push(&[5.0, 6.0, 7.0]);
    assert_eq!(p.width(), 3);
    let rows: Vec<&[f64]> = p.iter().collect();
    assert_eq!(
        rows,
        [&[1.0, 2.0, 0.0][..], &[3.0, 4.0, 0.0], &[5.0, 6.0, 7.0]]
    );
    p.push(&[8.0]);
    assert_eq!(p.get(3), Some(&[8.0, 0.0, 0.0][..]));
    assert_eq!(p.get(4), None);
}

/// Every block the model builds has one row per element slot, of its
/// term's parameter count, which fits the assembly's stack buffer; the
/// parameters the assembly hands the kernels are `fixed + λ load`.
#[test]
fn blocks_fit_the_assembly_parameter_buffer() {
    for term in ElementTerm::ALL {
        assert!(term.param_count() <= MAX_ELEMENT_PARAMS, "{term:?}");
    }
    let q0 = crate::start::quat_from_axes([0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]);
    let p0 = EndInput::new([0.0; 3], q0, Some(Preset::Clamped));
    let pl = EndInput::new([9.0, 0.0, 0.0], q0, Some(Preset::Free));
    let ends = resolve(&p0, &pl, true, 10.0).expect("ends resolve");
    let hydro = Hydro {
        rho: 1025.0,
        drag_coefficient: 1.2,
        inertia_coefficient: 2.0,
        diameter: 0.2,
        current_surface: 1.0,
        current_mudline: 0.2,
        // A table, so the fill's current piece is checked too.
        current_table: Some(
            crate::effects::CurrentTable::new(vec![0.0, 40.0, 100.0], vec![1.0, 0.6, 0.1])
                .expect("table"),
        ),
        superposition: Default::default(),
        current_direction: [0.0, 1.0, 0.0],
        depth: 100.0,
        still_water_z: 0.0,
        wave_height: 2.0,
        wave_period: 8.0,
        wavenumber: 0.06,
        wave_direction: [1.0, 0.0],
        phase: 0.0,
    };
    let effects = vec![
        Effect::Weight {
            per_length: [0.0, 0.3, -5.0],
        },
        Effect::IntrinsicCurvature {
            curvature: [0.01, -0.02, 0.03],
        },
        Effect::Extensible {
            axial_stiffness: 1e6,
        },
        Effect::PointForce {
            node: 3,
            force: [1.0, 2.0, 3.0],
        },
        Effect::Hydro(hydro),
        // Rates that differ by slot (read from the slot's row), one of
        // them -0.0 (not ramped only when exactly +0.0).
        Effect::WeightProfile {
            per_length: (0..9).map(|e| [0.0, -0.0, -1.0 - e as f64]).collect(),
        },
    ];
    let rod = Rod::uniform(10.0, 9, Section::isotropic(100.0, 80.0)).expect("rod");
    let model = Model::new(rod, ends, effects).expect("model");
    let x = [0.5; crate::layout::ELEMENT_INPUTS];
    let profile = model
        .blocks
        .iter()
        .rposition(|b| b.term == ElementTerm::Weight)
        .expect("the profile's block");
    assert_eq!(
        model.ramped_params(profile),
        [
            Ramped {
                index: 2,
                rate: Some(-0.0)
            },
            Ramped {
                index: 3,
                rate: None
            }
        ]
    );
    for (b, block) in model.blocks.iter().enumerate() {
        let width = block.term.param_count();
        assert_eq!(block.fixed.len(), block.elements.len(), "{:?}", block.term);
        assert_eq!(block.load.len(), block.elements.len(), "{:?}", block.term);
        assert_eq!((block.fixed.width(), block.load.width()), (width, width));
        for i in 0..block.elements.len() {
            let mut via_vec = Vec::new();
            model.element_params(b, i, 0.7, &mut via_vec);
            let mut buffer = [f64::NAN; MAX_ELEMENT_PARAMS];
            let p = model.element_params_at(b, i, 0.7, &x, &mut buffer);
            if block.current.is_none() {
                assert_eq!(p, &via_vec[..], "{:?} slot {i}", block.term);
            } else {
                // The table's piece replaces vm, vd and nothing else.
                assert_ne!(p[5..7], via_vec[5..7], "{:?} slot {i}", block.term);
                assert_eq!((&p[..5], &p[7..]), (&via_vec[..5], &via_vec[7..]));
            }
            // The assembly's fill gives the same bits, also at the
            // signs of zero and outside [0, 1].
            let ramped = model.ramped_params(b);
            for lambda in [0.7, 0.0, 1.0, -0.3, -0.0] {
                let mut a = [f64::NAN; MAX_ELEMENT_PARAMS];
                let mut r = [f64::NAN; MAX_ELEMENT_PARAMS];
                let full = model.element_params_at(b, i, lambda, &x, &mut a);
                let fill = model.element_params_ramped(b, i, lambda, &x, ramped, &mut r);
                let bits = |v: &[f64]| v.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                assert_eq!(
                    bits(fill),
                    bits(full),
                    "{:?} slot {i} at {lambda}",
                    block.term
                );
            }
            let expected: Vec<f64> = block.fixed[i]
                .iter()
                .zip(&block.load[i])
                .map(|(f, l)| f + 0.7 * l)
                .collect();
            assert_eq!(via_vec, expected);
        }
    }
}

/// Every element term the generator declares for the midpoint scheme is made
/// by an effect a scene can name, and the scheme lists that effect: a new
/// kernel without its `Effect` (or an effect missing from
/// `Scheme::effects`) fails here, and a new term without an arm below fails
/// to compile (`ElementTerm` is generated from rodgen's declarations).
#[test]
fn every_midpoint_term_comes_from_an_effect_the_scheme_lists() {
    let hydro = |current: f64, wave: f64, superposition| Hydro {
        rho: 1025.0,
        drag_coefficient: 1.2,
        inertia_coefficient: 2.0,
        diameter: 0.2,
        current_surface: current,
        current_mudline: current,
        current_table: None,
        superposition,
        current_direction: [0.0, 1.0, 0.0],
        depth: 100.0,
        still_water_z: 0.0,
        wave_height: wave,
        wave_period: 8.0,
        wavenumber: 0.06,
        wave_direction: [1.0, 0.0],
        phase: 0.0,
    };
    use crate::effects::Superposition;
    let v = [0.1, 0.2, 0.3];
    let rod = Rod::uniform(10.0, 4, Section::isotropic(100.0, 80.0)).expect("rod");
    for term in ElementTerm::ALL {
        if !term.schemes().contains(&Scheme::Midpoint) {
            continue;
        }
        let effect = match term {
            // Every model has these; no effect makes them.
            ElementTerm::Base | ElementTerm::Joint => continue,
            ElementTerm::Weight => Effect::Weight { per_length: v },
            ElementTerm::IntrinsicCurvature => Effect::IntrinsicCurvature { curvature: v },
            ElementTerm::Extensible => Effect::Extensible {
                axial_stiffness: 1e6,
            },
            ElementTerm::DistributedMoment => Effect::DistributedMoment {
                per_length: v,
                frame: crate::ends::LoadFrame::Dead,
            },
            ElementTerm::DistributedMomentBody => Effect::DistributedMoment {
                per_length: v,
                frame: crate::ends::LoadFrame::Follower,
            },
            ElementTerm::PointForce => Effect::PointForce { node: 2, force: v },
            ElementTerm::PointMoment => Effect::PointMoment { node: 2, moment: v },
            ElementTerm::HydroCurrent => Effect::Hydro(hydro(1.0, 0.0, Superposition::default())),
            ElementTerm::HydroWave => Effect::Hydro(hydro(0.0, 2.0, Superposition::default())),
            ElementTerm::Hydro => Effect::Hydro(hydro(1.0, 2.0, Superposition::SummedVelocity)),
            term if term.is_hermite() => unreachable!("{term:?} is not a midpoint term"),
            // A declared effect, from its declaration; a term that is neither
            // listed here nor declared fails.
            other => {
                let spec = other
                    .effect()
                    .unwrap_or_else(|| panic!("{other:?}: no effect makes it"));
                let values: Vec<Vec<f64>> = spec
                    .keys
                    .iter()
                    .map(|k| match k.rule {
                        crate::kernel::KeyRule::UnitVector => vec![0.0, 0.0, 1.0],
                        _ => vec![k.sample[1]; k.len],
                    })
                    .collect();
                let pairs: Vec<(&str, &[f64])> = spec
                    .keys
                    .iter()
                    .zip(&values)
                    .map(|(k, v)| (k.name, v.as_slice()))
                    .collect();
                Effect::Declared(
                    crate::effects::Declared::new(spec.kind, &pairs).expect("declared"),
                )
            }
        };
        let all = rod.element_slots();
        assert!(
            effect
                .midpoint_blocks(&rod, &all)
                .iter()
                .any(|b| b.term == term),
            "{term:?}: the effect {} does not make it",
            effect.name()
        );
        assert!(
            Scheme::Midpoint.effects().contains(&effect.name()),
            "{term:?}: Scheme::Midpoint.effects() lacks {}",
            effect.name()
        );
    }
}

/// A Hermite scheme runs a Morison effect inside its one element kernel: the
/// current-only variant without waves, the summed-velocity one with waves
/// (with or without a current), the Morison parameters first (as the
/// midpoint's, the density ramped), then the section, the weight (ramped)
/// and the intrinsic curvature. The paper's separate superposition of
/// current and waves has no Hermite kernel and is refused, naming it.
#[test]
fn a_hermite_scheme_carries_the_water_in_its_element_kernel() {
    use crate::effects::Superposition;
    let hydro = |current: f64, wave: f64, superposition| Hydro {
        rho: 1025.0,
        drag_coefficient: 1.2,
        inertia_coefficient: 2.0,
        diameter: 0.2,
        current_surface: current,
        current_mudline: current,
        current_table: None,
        superposition,
        current_direction: [0.0, 1.0, 0.0],
        depth: 100.0,
        still_water_z: 0.0,
        wave_height: wave,
        wave_period: 8.0,
        wavenumber: 0.06,
        wave_direction: [1.0, 0.0],
        phase: 0.0,
    };
    let rod = Rod::uniform(10.0, 4, Section::isotropic(100.0, 80.0)).unwrap();
    let q = [1.0, 0.0, 0.0, 0.0];
    let p0 = EndInput::new([0.0, 0.0, -50.0], q, Some(Preset::Clamped));
    let pl = EndInput::new([0.0; 3], q, Some(Preset::Free));
    let ends = resolve(&p0, &pl, true, 10.0).unwrap();
    let weight = Effect::Weight {
        per_length: [0.0, 0.0, -3.0],
    };
    let summed = Superposition::SummedVelocity;
    for (scheme, current, waves) in [
        (
            Scheme::Hermite4,
            ElementTerm::Hermite4Current,
            ElementTerm::Hermite4Hydro,
        ),
        (
            Scheme::Hermite6,
            ElementTerm::Hermite6Current,
            ElementTerm::Hermite6Hydro,
        ),
    ] {
        assert!(scheme.effects().contains(&"hydro"));
        for (sea, term) in [
            (hydro(1.0, 0.0, summed), current),
            (hydro(1.0, 2.0, summed), waves),
            (hydro(0.0, 2.0, summed), waves),
            (hydro(1.0, 0.0, Superposition::SeparateLoads), current),
        ] {
            let effects = vec![weight.clone(), Effect::Hydro(sea.clone())];
            let m = Model::with_scheme(rod.clone(), ends.clone(), effects, scheme)
                .unwrap_or_else(|e| panic!("{scheme}: {e}"));
            let terms: Vec<ElementTerm> = m.blocks().iter().map(|b| b.term()).collect();
            assert_eq!(terms, vec![term]);
            let (fixed, load) = (&m.blocks()[0].fixed()[1], &m.blocks()[0].load()[1]);
            let morison = sea.params(2.5);
            assert_eq!(fixed[0], 2.5);
            assert_eq!((fixed[1], load[1]), (0.0, 1025.0));
            assert_eq!(fixed[2..20], morison[2..20]);
            assert_eq!(fixed[20..23], [100.0, 100.0, 80.0]);
            assert_eq!(fixed[23..26], [0.0; 3]);
            assert_eq!(load[23..26], [0.0, 0.0, -3.0]);
            assert_eq!(fixed[26..29], [0.0; 3]);
        }
        let separate = vec![Effect::Hydro(hydro(1.0, 2.0, Superposition::SeparateLoads))];
        let e = Model::with_scheme(rod.clone(), ends.clone(), separate, scheme).unwrap_err();
        assert_eq!(
            e,
            ModelError::Scheme(SchemeError::UnsupportedEffect {
                scheme,
                effect: "hydro with superposition \"separate\"",
            })
        );
    }
}
