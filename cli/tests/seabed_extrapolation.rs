//! The cable limit to 1e-6 (`docs/contact.md`, "With a node at the
//! touchdown"): the resolved rows of `spanrod verify seabed` extrapolated
//! by Richardson from three meshes (`spanrod_cli::verify::seabed::extrapolate`)
//! against the elastic seabed catenary, frictionless and with friction.

use spanrod_cli::verify::seabed;

/// On a sequence `f(h) = 3 + 5 h²` the observed order is 2 and the value
/// the limit 3, to rounding; a sequence whose differences do not shrink,
/// or change sign, has no order and no value.
#[test]
fn richardson_recovers_the_limit_and_the_order_of_a_second_order_sequence() {
    let f = |h: f64| 3.0 + 5.0 * h * h;
    let r = seabed::richardson(f(4.0), f(2.0), f(1.0)).unwrap();
    assert!((r.order - 2.0).abs() < 1e-12, "{r:?}");
    assert!((r.value - 3.0).abs() < 1e-12, "{r:?}");
    assert_eq!(seabed::richardson(1.0, 2.0, 3.0 + 1e-9), None);
    assert_eq!(seabed::richardson(1.0, 2.0, 1.5), None);
    assert_eq!(seabed::richardson(1.0, 1.0, 1.0), None);
}

/// On 140, 280 and 560 elements at `EI = 1 N m²` (a node at the
/// touchdown), the finest mesh's `HF` is 1.2e-5 from the cable's, and the
/// extrapolation of the three meets the cable limit to 1e-6 on `HF`, `VF`,
/// `HA` and the laid length plus the bending length `sqrt(EI / HF)`
/// (measured 5.6e-7, 2.4e-7, 5.6e-7, 8.2e-7 frictionless; 1.8e-7, 7.9e-8,
/// 7.3e-7, 5.4e-7 with friction), at observed orders between 1.5 and 2.5
/// (measured 1.66 to 2.00). The geometric laid length is left out: it
/// differs from the cable's by the bending length, which no mesh removes.
#[test]
fn the_extrapolated_resolved_rows_meet_the_cable_limit_to_1e_6() {
    let rows = seabed::resolved_rows(&[140, 280, 560], &[1.0]);
    assert!(rows.iter().all(|r| r.error.is_none()), "{rows:?}");
    let finest = rows
        .iter()
        .find(|r| r.n == 560 && r.quantity == "fairlead_hf")
        .unwrap();
    assert!(finest.relative_error.unwrap() > 1e-5, "{finest:?}");
    let extrapolated = seabed::extrapolate(&rows);
    assert_eq!(extrapolated.len(), 2 * 5, "{extrapolated:?}");
    for case in [
        "seabed_catenary_extrapolated",
        "seabed_friction_extrapolated",
    ] {
        for quantity in [
            "fairlead_hf",
            "fairlead_vf",
            "anchor_h",
            "laid_plus_bending_length",
        ] {
            let row = extrapolated
                .iter()
                .find(|r| r.case == case && r.quantity == quantity)
                .unwrap();
            let e = row.relative_error.unwrap();
            let order = row.order.unwrap();
            eprintln!("{case} {quantity}: error {e:.2e}, order {order:.2}");
            assert!(e < 1e-6, "{case} {quantity}: {e:e} ({row:?})");
            assert!((1.5..2.5).contains(&order), "{case} {quantity}: {row:?}");
            assert_eq!(row.n, 560);
        }
    }
}
