//! The `seabed` study of `spanrod verify`: a line from an anchor on a flat,
//! rigid, frictionless seabed to a fairlead, with a length laid on the
//! seabed, against the elastic catenary with seabed contact (the frictionless
//! case of the formulas MoorPy's `Catenary` implements, after Jonkman's
//! FAST catenary): with `LB = L - VF / w` the laid length,
//!
//! ```text
//! XF = LB + (HF / w) asinh(VF / HF) + HF L / EA,
//! ZF = (HF / w) (sqrt(1 + (VF / HF)²) - 1) + VF² / (2 EA w),
//! ```
//!
//! the anchor force `HF`, horizontal. The rod's answer approaches it as the
//! bending stiffness falls (the cable limit), on meshes that resolve the
//! touchdown to a node, and (the `_resolved` cases) with a node put at the
//! touchdown (`touchdown = "resolved"`, `rodcore::contact::resolve_touchdown`;
//! `docs/contact.md`).
//!
//! The `seabed_friction` case is the same line on the rigid plane with
//! axial Coulomb friction `CB` fully mobilised as the grounded line slides
//! toward the fairlead (`motion = "toward_pl"`, the line laid and then
//! pulled): along the laid length the tension falls from `HF` at the
//! touchdown by `CB w` per metre of unstretched length toward the anchor,
//! `T(u) = HF - CB w (LB - u)` at `u` from the anchor. The suspended part's
//! equations are unchanged; the laid part stretches by
//! `∫ T / EA du = (HF LB - CB w LB² / 2) / EA` instead of `HF LB / EA`, so
//!
//! ```text
//! XF = LB + (HF / w) asinh(VF / HF) + HF L / EA - CB w LB² / (2 EA),
//! ZF = (HF / w) (sqrt(1 + (VF / HF)²) - 1) + VF² / (2 EA w),
//! HA = HF - CB w LB,
//! ```
//!
//! the anchor force `HA`, horizontal (the rod's is the anchor's support
//! force less the plane's share of it, with that share's friction,
//! `rodcore::contact::anchor_shares`: without it the anchor force is too
//! high by `CB w h / 2`): MoorPy's `Catenary` with `CB > 0`
//! where the whole laid length is in tension, `HF - CB w LB >= 0`
//! ([`FRICTION`] is chosen so that it holds, `HA` is about 0.3 `HF`).
//!
//! The `seabed_friction_slack` case is the other regime, MoorPy's where
//! `CB w LB > HF` ([`SLACK_FRICTION`]): the tension falls from `HF` at the
//! touchdown by `CB w` per metre and reaches zero at
//! `xB = LB - HF / (CB w)` from the anchor; from there to the anchor the
//! line is slack, its friction below its capacity, and `HA = 0`. The laid
//! part stretches by `∫ T / EA du = HF² / (2 CB w EA)`, so
//!
//! ```text
//! XF = LB + (HF / w) asinh(VF / HF) + HF L / EA - CB w (LB² - xB²) / (2 EA),
//! ```
//!
//! `ZF` as above ([`catenary_slack`]). The rod's rows get it from the
//! friction's complementarity (`rodcore::contact`, the slack regime).

use serde::Serialize;
use spanrod::scene::Scene;
use std::time::Instant;

/// Unstretched length (m).
pub const LENGTH: f64 = 700.0;
/// Anchor to fairlead, horizontal (m).
pub const SPAN: f64 = 600.0;
/// Fairlead above the seabed (m).
pub const HEIGHT: f64 = 200.0;
/// Submerged weight per unstretched length (N/m).
pub const WEIGHT: f64 = 1100.0;
/// Axial stiffness (N): the stretch `HF L / EA` is about 0.9 m.
pub const AXIAL_STIFFNESS: f64 = 1.0e8;
/// The `seabed_friction` case's axial friction coefficient `CB`.
pub const FRICTION: f64 = 0.2;
/// The `seabed_friction_slack` case's `CB`: the friction capacity
/// `CB w LB` is about 1.7 `HF`, and the line is slack over its first
/// 170 m from the anchor.
pub const SLACK_FRICTION: f64 = 0.5;

/// The cases of this module's rows ([`table`] shows them).
pub const CASES: [&str; 8] = [
    "seabed_catenary",
    "seabed_friction",
    "seabed_catenary_resolved",
    "seabed_friction_resolved",
    "seabed_friction_slack",
    "seabed_catenary_extrapolated",
    "seabed_friction_extrapolated",
    "seabed_friction_slack_extrapolated",
];

/// One quantity of one solve against the catenary.
#[derive(Clone, Debug, Serialize)]
pub struct SeabedRow {
    /// `seabed_catenary`, `seabed_friction` or either with `_resolved`,
    /// `seabed_friction_slack`, or the three with `_extrapolated`
    /// ([`extrapolate`]) here ([`CASES`]); `lifted_beam`, `lifted_elastica` or
    /// `sloped_seabed` ([`super::floor`]); `grid_slope` or `valley_cable`
    /// ([`super::bathymetry`]).
    pub case: &'static str,
    /// Elements.
    pub n: usize,
    /// Bending stiffness (N m²).
    pub ei_n_m2: f64,
    /// `fairlead_hf`, `fairlead_vf`, `anchor_h` (N), `laid_length` (m), in
    /// the resolved cases also `laid_plus_bending_length` (m, the laid
    /// length plus `sqrt(EI / HF)`) and `regrades` (the regrades made,
    /// against 0, no error); in `seabed_friction_slack` also
    /// `zero_tension_point` (m, where the laid line's tension reaches zero,
    /// from the anchor, [`zero_tension_point`]).
    pub quantity: &'static str,
    /// The rod's value (`None` when the solve failed).
    pub computed: Option<f64>,
    /// The catenary's.
    pub reference: f64,
    /// `|computed - reference| / reference`; for `anchor_h` in
    /// `seabed_friction_slack`, whose reference is zero, over the
    /// catenary's `HF`.
    pub relative_error: Option<f64>,
    /// Wall time of the solve (s).
    pub seconds: f64,
    /// The solver's error, if it failed.
    pub error: Option<String>,
    /// The observed order of the three finest meshes, in the
    /// `_extrapolated` rows only ([`extrapolate`]; absent from the JSON
    /// elsewhere).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub order: Option<f64>,
}

/// The bending stiffnesses of the study (N m²), toward the cable limit.
pub fn stiffnesses(quick: bool) -> &'static [f64] {
    if quick { &[1e4, 1e3] } else { &[1e5, 1e4, 1e3] }
}

/// The meshes of the study.
pub fn meshes(quick: bool) -> &'static [usize] {
    if quick { &[140] } else { &[70, 140, 280, 560] }
}

/// The root of `f`, increasing, between `lo` and `hi` (200 bisections):
/// the catenaries' equations here, and the tests' closed forms.
pub fn bisect(f: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The fairlead's `VF` (N) for a given `HF` (N): the root of the `ZF`
/// equation, which friction leaves unchanged (bisection, `VF` in `[0, w L]`).
fn fairlead_vertical(hf: f64) -> f64 {
    let (l, w, ea) = (LENGTH, WEIGHT, AXIAL_STIFFNESS);
    let z = |vf: f64| {
        (hf / w) * ((1.0 + (vf / hf).powi(2)).sqrt() - 1.0) + vf * vf / (2.0 * ea * w) - HEIGHT
    };
    bisect(&z, 0.0, w * l)
}

/// `(HF, VF)` (N) of the elastic seabed catenary: for a given `HF` the `ZF`
/// equation is increasing in `VF` (bisection), and the `XF` equation with
/// that `VF` is increasing in `HF` (bisection).
pub fn catenary() -> (f64, f64) {
    catenary_with_friction(0.0).map_or((f64::NAN, f64::NAN), |(hf, vf, _)| (hf, vf))
}

/// `(HF, VF, HA)` (N) of the elastic seabed catenary with axial seabed
/// friction `cb` along the whole laid length (the module's equations),
/// solved as [`catenary`]; `None` where the anchor force `HA = HF - cb w LB`
/// comes out negative (part of the laid line slack: not this regime).
pub fn catenary_with_friction(cb: f64) -> Option<(f64, f64, f64)> {
    let (l, w, ea) = (LENGTH, WEIGHT, AXIAL_STIFFNESS);
    let x = |hf: f64| {
        let vf = fairlead_vertical(hf);
        let lb = l - vf / w;
        lb + (hf / w) * (vf / hf).asinh() + hf * l / ea - 0.5 * cb * w * lb * lb / ea - SPAN
    };
    let hf = bisect(&x, 1e-6 * w * l, 10.0 * w * l);
    let vf = fairlead_vertical(hf);
    let ha = hf - cb * w * (l - vf / w);
    (ha >= 0.0).then_some((hf, vf, ha))
}

/// The elastic seabed catenary with friction in the slack regime.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slack {
    /// The fairlead's horizontal force `HF` (N).
    pub hf: f64,
    /// The fairlead's vertical force `VF` (N).
    pub vf: f64,
    /// The laid length `LB = L - VF / w` (m, unstretched).
    pub laid: f64,
    /// `xB = LB - HF / (CB w)` (m, unstretched from the anchor): where the
    /// tension reaches zero; the anchor force `HA` is zero.
    pub zero: f64,
}

/// The elastic seabed catenary with axial seabed friction `cb` where part
/// of the laid line is slack (MoorPy's `Catenary` where `CB w LB > HF`,
/// the module's equations), solved as [`catenary`]; `None` where the whole
/// laid length is in tension (`xB <= 0`, [`catenary_with_friction`]'s
/// regime) or `cb` is not positive.
pub fn catenary_slack(cb: f64) -> Option<Slack> {
    let (l, w, ea) = (LENGTH, WEIGHT, AXIAL_STIFFNESS);
    if cb.is_nan() || cb <= 0.0 {
        return None;
    }
    let zero = |hf: f64, lb: f64| (lb - hf / (cb * w)).max(0.0);
    let x = |hf: f64| {
        let vf = fairlead_vertical(hf);
        let lb = l - vf / w;
        let xb = zero(hf, lb);
        lb + (hf / w) * (vf / hf).asinh() + hf * l / ea
            - 0.5 * cb * w * (lb * lb - xb * xb) / ea
            - SPAN
    };
    let hf = bisect(&x, 1e-6 * w * l, 10.0 * w * l);
    let vf = fairlead_vertical(hf);
    let laid = l - vf / w;
    let xb = zero(hf, laid);
    (xb > 0.0).then_some(Slack {
        hf,
        vf,
        laid,
        zero: xb,
    })
}

/// Where the laid line's tension reaches zero (m of unstretched arc length
/// from P0), from the rod's nodes: the first element whose axial force
/// (along x, the laid line's direction) exceeds `1e-6 hf`, its force and
/// the next element's extrapolated linearly to zero, each at its element's
/// midpoint (a node's friction is a point force, so an element's force is
/// the continuous line's at about its midpoint). `None` where no element
/// is in tension or none after it.
pub fn zero_tension_point(nodes: &[rodcore::solution::NodeResult], hf: f64) -> Option<f64> {
    let j = (0..nodes.len().saturating_sub(2)).find(|&j| nodes[j].force[0] > 1e-6 * hf)?;
    let mid = |j: usize| 0.5 * (nodes[j].s + nodes[j + 1].s);
    let (t0, t1) = (nodes[j].force[0], nodes[j + 1].force[0]);
    (t1 > t0).then(|| mid(j) - t0 * (mid(j + 1) - mid(j)) / (t1 - t0))
}

/// The line's scene on `n` elements with bending stiffness `ei` (N m²);
/// with `friction` the `[seabed]` keys of axial friction `CB` sliding toward
/// the fairlead at PL; with `resolved` a node put at the touchdown
/// (`touchdown = "resolved"`, `rodcore::contact::resolve_touchdown`).
pub fn scene(ei: f64, n: usize, friction: Option<f64>, resolved: bool) -> Result<Scene, String> {
    let mut friction = friction.map_or(String::new(), |cb| {
        format!("axial_friction = {cb:e}\n        motion = \"toward_pl\"")
    });
    if resolved {
        friction.push_str("\n        touchdown = \"resolved\"");
    }
    scene_with(ei, n, &friction)
}

/// The line's scene on `n` elements with bending stiffness `ei` (N m²) and
/// `seabed_keys` (lines of the `[seabed]` table beside `z`).
pub fn scene_with(ei: f64, n: usize, seabed_keys: &str) -> Result<Scene, String> {
    Scene::from_toml_str(&scene_text(ei, n, seabed_keys)).map_err(|e| e.to_string())
}

/// The text of [`scene_with`].
pub fn scene_text(ei: f64, n: usize, seabed_keys: &str) -> String {
    format!(
        r#"
        [rod]
        length = {LENGTH}
        elements = {n}
        [section]
        bending_stiffness = {ei}
        torsional_stiffness = {ei}
        [ends.p0]
        preset = "pinned"
        position = [0.0, 0.0, -200.0]
        tangent = [1.0, 0.0, 0.0]
        [ends.pl]
        preset = "pinned"
        position = [{SPAN}, 0.0, {z}]
        tangent = [1.0, 0.0, 0.0]
        [[effects]]
        kind = "weight"
        per_length = [0.0, 0.0, -{WEIGHT}]
        [[effects]]
        kind = "extensible"
        axial_stiffness = {AXIAL_STIFFNESS}
        [seabed]
        z = -200.0
        {seabed_keys}
        "#,
        z = HEIGHT - 200.0
    )
}

/// The bending stiffnesses of the resolved rows (N m²): toward the cable
/// limit as far as the solve goes (at 0.1 N m² the line's load path does not
/// reach full load on 560 or 2240 elements, node-resolved or not).
pub fn resolved_stiffnesses(quick: bool) -> &'static [f64] {
    if quick { &[1e3] } else { &[1e3, 1e1, 1e0] }
}

/// The meshes of the resolved rows.
pub fn resolved_meshes(quick: bool) -> &'static [usize] {
    if quick {
        &[140]
    } else {
        &[140, 280, 560, 1120, 2240]
    }
}

/// Every solve of the study, four rows each: the frictionless line
/// (`seabed_catenary`) on every mesh and stiffness, then the same with
/// friction [`FRICTION`] (`seabed_friction`), each with the touchdown
/// resolved to a node; then both with a node put at the touchdown
/// (`seabed_catenary_resolved`, `seabed_friction_resolved`: six rows each,
/// the four, the laid length plus the bending length `sqrt(EI / HF)`
/// against the cable's laid length, and the regrades made); then the slack
/// line (`seabed_friction_slack`, [`SLACK_FRICTION`]) with a node at the
/// touchdown; last, from these rows and no solve of their own, the
/// Richardson-extrapolated rows of the three resolved cases
/// ([`extrapolate`]).
pub fn run(quick: bool) -> Vec<SeabedRow> {
    let (hf, vf) = catenary();
    let mut rows = vec![];
    let node = (meshes(quick), stiffnesses(quick), false);
    solves(node, "seabed_catenary", None, [hf, vf, hf], &mut rows);
    let friction = catenary_with_friction(FRICTION);
    if let Some((hf, vf, ha)) = friction {
        solves(
            node,
            "seabed_friction",
            Some(FRICTION),
            [hf, vf, ha],
            &mut rows,
        );
    }
    rows.extend(resolved_rows(
        resolved_meshes(quick),
        resolved_stiffnesses(quick),
    ));
    if let Some(slack) = catenary_slack(SLACK_FRICTION) {
        slack_solves(quick, slack, &mut rows);
    }
    let extrapolated = extrapolate(&rows);
    rows.extend(extrapolated);
    rows
}

/// The resolved rows on `meshes` and `stiffnesses`: the frictionless line
/// (`seabed_catenary_resolved`), then with friction [`FRICTION`]
/// (`seabed_friction_resolved`), a node put at the touchdown, six rows a
/// solve ([`run`]; [`extrapolate`] takes them where the meshes double).
pub fn resolved_rows(meshes: &[usize], stiffnesses: &[f64]) -> Vec<SeabedRow> {
    let mut rows = vec![];
    let (hf, vf) = catenary();
    let resolved = (meshes, stiffnesses, true);
    solves(
        resolved,
        "seabed_catenary_resolved",
        None,
        [hf, vf, hf],
        &mut rows,
    );
    if let Some((hf, vf, ha)) = catenary_with_friction(FRICTION) {
        solves(
            resolved,
            "seabed_friction_resolved",
            Some(FRICTION),
            [hf, vf, ha],
            &mut rows,
        );
    }
    rows
}

/// The meshes of the `seabed_friction_slack` rows.
pub fn slack_meshes(quick: bool) -> &'static [usize] {
    if quick {
        &[140]
    } else {
        &[140, 280, 560, 1120]
    }
}

/// The bending stiffness of the `seabed_friction_slack` rows (N m²).
pub const SLACK_STIFFNESS: f64 = 1.0;

/// What one solve of the line gives: the fairlead's forces, the anchor's,
/// the laid length, the laid length plus the bending length, the
/// zero-tension point and the regrades.
#[derive(Clone, Copy, Debug)]
struct Measured {
    /// `[HF, VF, HA, laid length, laid + sqrt(EI / HF)]` (N, N, N, m, m).
    values: [f64; 5],
    /// [`zero_tension_point`] against the given `HF`.
    zero: Option<f64>,
    /// The touchdown's regrades, where it was resolved.
    regrades: Option<usize>,
}

/// Solves the line of [`scene`] and reads [`Measured`] off it (`hf`, N,
/// for [`zero_tension_point`]); the wall time of the solve (s), regrades
/// included.
fn measure(
    ei: f64,
    n: usize,
    friction: Option<f64>,
    resolved: bool,
    hf: f64,
) -> (Result<Measured, String>, f64) {
    let t0 = Instant::now();
    let solved = scene(ei, n, friction, resolved).and_then(|s| {
        s.solve(rodcore::newton::Options::default())
            .map_err(|e| e.to_string())
    });
    let seconds = t0.elapsed().as_secs_f64();
    let measured = solved.map(|s| {
        let ends = s.solution().end_values();
        let laid_rod = s.contact.as_ref().map_or(0.0, |c| c.laid_length);
        let bending = (ei / ends.force[1][0]).sqrt();
        Measured {
            values: [
                ends.force[1][0],
                ends.force[1][2],
                -ends.force[0][0],
                laid_rod,
                laid_rod + bending,
            ],
            zero: zero_tension_point(&s.solution().nodes(), hf),
            regrades: s.touchdowns.first().map(|t| t.iterations()),
        }
    });
    (measured, seconds)
}

impl SeabedRow {
    /// One quantity of one solve (`n` elements, `ei` N m²), its error
    /// relative to `scale`.
    #[allow(clippy::too_many_arguments)]
    pub fn scaled(
        case: &'static str,
        (n, ei): (usize, f64),
        quantity: &'static str,
        computed: Option<f64>,
        reference: f64,
        scale: f64,
        (seconds, error): (f64, &Option<String>),
    ) -> SeabedRow {
        SeabedRow {
            case,
            n,
            ei_n_m2: ei,
            quantity,
            computed,
            reference,
            relative_error: computed.map(|c| ((c - reference) / scale).abs()),
            seconds,
            error: error.clone(),
            order: None,
        }
    }

    /// One quantity of one solve, its error relative to its reference.
    pub fn against(
        case: &'static str,
        mesh: (usize, f64),
        quantity: &'static str,
        computed: Option<f64>,
        reference: f64,
        solve: (f64, &Option<String>),
    ) -> SeabedRow {
        SeabedRow::scaled(case, mesh, quantity, computed, reference, reference, solve)
    }

    /// The `regrades` row of one solve (against 0, no error).
    fn regrades(
        case: &'static str,
        mesh: (usize, f64),
        regrades: Option<usize>,
        solve: (f64, &Option<String>),
    ) -> SeabedRow {
        SeabedRow {
            relative_error: None,
            ..SeabedRow::against(
                case,
                mesh,
                "regrades",
                regrades.map(|r| r as f64),
                0.0,
                solve,
            )
        }
    }
}

/// The `seabed_friction_slack` solves: the line with [`SLACK_FRICTION`],
/// the touchdown resolved to a node, on [`slack_meshes`] at
/// [`SLACK_STIFFNESS`], seven rows each: `fairlead_hf`, `fairlead_vf`,
/// `anchor_h` (against 0, its error over `HF`), `laid_length`,
/// `laid_plus_bending_length`, `zero_tension_point` and `regrades`.
fn slack_solves(quick: bool, slack: Slack, rows: &mut Vec<SeabedRow>) {
    let case = "seabed_friction_slack";
    let ei = SLACK_STIFFNESS;
    for &n in slack_meshes(quick) {
        let (measured, seconds) = measure(ei, n, Some(SLACK_FRICTION), true, slack.hf);
        let error = measured.as_ref().err().cloned();
        let values = measured.as_ref().ok().map(|m| {
            let [hf, vf, ha, laid, plus] = m.values;
            [Some(hf), Some(vf), Some(ha), Some(laid), Some(plus), m.zero]
        });
        let quantities = [
            ("fairlead_hf", slack.hf, slack.hf),
            ("fairlead_vf", slack.vf, slack.vf),
            ("anchor_h", 0.0, slack.hf),
            ("laid_length", slack.laid, slack.laid),
            ("laid_plus_bending_length", slack.laid, slack.laid),
            ("zero_tension_point", slack.zero, slack.zero),
        ];
        for (k, (quantity, reference, scale)) in quantities.into_iter().enumerate() {
            let computed = values.and_then(|v| v[k]);
            rows.push(SeabedRow::scaled(
                case,
                (n, ei),
                quantity,
                computed,
                reference,
                scale,
                (seconds, &error),
            ));
        }
        let regrades = measured.as_ref().ok().and_then(|m| m.regrades);
        rows.push(SeabedRow::regrades(
            case,
            (n, ei),
            regrades,
            (seconds, &error),
        ));
    }
}

/// The solves of one case on `meshes` and `stiffnesses` against
/// `[HF, VF, HA]` (N), four rows each (six with `resolved`).
fn solves(
    (meshes, stiffnesses, resolved): (&[usize], &[f64], bool),
    case: &'static str,
    friction: Option<f64>,
    [hf, vf, ha]: [f64; 3],
    rows: &mut Vec<SeabedRow>,
) {
    let laid = LENGTH - vf / WEIGHT;
    for &n in meshes {
        for &ei in stiffnesses {
            let (measured, seconds) = measure(ei, n, friction, resolved, hf);
            let error = measured.as_ref().err().cloned();
            let quantities = [
                ("fairlead_hf", hf),
                ("fairlead_vf", vf),
                ("anchor_h", ha),
                ("laid_length", laid),
                ("laid_plus_bending_length", laid),
            ];
            let kept = if resolved { 5 } else { 4 };
            for (k, (quantity, reference)) in quantities.into_iter().take(kept).enumerate() {
                let computed = measured.as_ref().ok().map(|m| m.values[k]);
                rows.push(SeabedRow::against(
                    case,
                    (n, ei),
                    quantity,
                    computed,
                    reference,
                    (seconds, &error),
                ));
            }
            if resolved {
                let regrades = measured.as_ref().ok().and_then(|m| m.regrades);
                rows.push(SeabedRow::regrades(
                    case,
                    (n, ei),
                    regrades,
                    (seconds, &error),
                ));
            }
        }
    }
}

/// The Richardson extrapolation of a quantity converging as `h^p` from
/// its values on three meshes each twice as fine as the one before,
/// `coarse` (`4h`), `middle` (`2h`) and `fine` (`h`): the observed order
/// `p = log2((f_4h - f_2h) / (f_2h - f_h))` and the value
/// `f_2h + (f_h - f_2h) 2^p / (2^p - 1)`. `None` where the differences do
/// not keep their sign or shrink (no order to extrapolate with).
pub fn richardson(coarse: f64, middle: f64, fine: f64) -> Option<Richardson> {
    let ratio = (coarse - middle) / (middle - fine);
    if !ratio.is_finite() || ratio <= 1.0 {
        return None;
    }
    let order = ratio.log2();
    let gain = 2f64.powf(order);
    Some(Richardson {
        value: middle + (fine - middle) * gain / (gain - 1.0),
        order,
    })
}

/// A Richardson-extrapolated value and the observed order it used.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Richardson {
    pub value: f64,
    pub order: f64,
}

/// The extrapolated case of a resolved case (`<case>_extrapolated`).
fn extrapolated_case(case: &str) -> Option<&'static str> {
    match case {
        "seabed_catenary_resolved" => Some("seabed_catenary_extrapolated"),
        "seabed_friction_resolved" => Some("seabed_friction_extrapolated"),
        "seabed_friction_slack" => Some("seabed_friction_slack_extrapolated"),
        _ => None,
    }
}

/// The Richardson-extrapolated rows of the resolved cases
/// (`seabed_catenary_resolved`, `seabed_friction_resolved`,
/// `seabed_friction_slack`), from the rows already solved, no solve of
/// their own: per case, stiffness and quantity (all but `regrades`), the
/// three finest meshes' values ([`richardson`], meshes doubling), a row
/// with case `<...>_extrapolated` (`seabed_catenary_extrapolated`,
/// `seabed_friction_extrapolated`, `seabed_friction_slack_extrapolated`),
/// `n` the finest mesh, the extrapolated value, the reference and error as
/// the case's rows have them, `order` the observed order, and `seconds` the
/// three solves' together. None where fewer than three meshes solved or no
/// order is observed.
pub fn extrapolate(rows: &[SeabedRow]) -> Vec<SeabedRow> {
    let mut out = vec![];
    let mut keys: Vec<(&'static str, u64, &'static str)> = vec![];
    for r in rows {
        let key = (r.case, r.ei_n_m2.to_bits(), r.quantity);
        if extrapolated_case(r.case).is_some() && r.quantity != "regrades" && !keys.contains(&key) {
            keys.push(key);
        }
    }
    for (case, ei, quantity) in keys {
        let mut solved: Vec<&SeabedRow> = rows
            .iter()
            .filter(|r| (r.case, r.ei_n_m2.to_bits(), r.quantity) == (case, ei, quantity))
            .filter(|r| r.computed.is_some())
            .collect();
        solved.sort_by_key(|r| r.n);
        let [.., coarse, middle, fine] = solved[..] else {
            continue;
        };
        if middle.n != 2 * coarse.n || fine.n != 2 * middle.n {
            continue;
        }
        let value = |r: &SeabedRow| r.computed.unwrap_or(f64::NAN);
        let Some(r) = richardson(value(coarse), value(middle), value(fine)) else {
            continue;
        };
        // The case's scale: the reference, or where that is zero (the slack
        // anchor) the fairlead's `HF`, as the case's rows have it.
        let scale = if fine.reference == 0.0 {
            rows.iter()
                .find(|r| r.case == case && r.quantity == "fairlead_hf")
                .map_or(f64::NAN, |r| r.reference)
        } else {
            fine.reference
        };
        let case = extrapolated_case(case).unwrap_or(case);
        let seconds = coarse.seconds + middle.seconds + fine.seconds;
        out.push(SeabedRow {
            order: Some(r.order),
            ..SeabedRow::scaled(
                case,
                (fine.n, fine.ei_n_m2),
                quantity,
                Some(r.value),
                fine.reference,
                scale,
                (seconds, &None),
            )
        });
    }
    out
}

/// The catenary's table: one line per solve (the rows of other cases,
/// [`super::floor`], are left to [`super::floor::table`]).
pub fn table(rows: &[SeabedRow]) -> String {
    let mut out = String::from(
        "seabed: line on a rigid frictionless seabed against the elastic seabed catenary \
         (L = 700 m, XF = 600 m, ZF = 200 m, w = 1100 N/m, EA = 1e8 N)\n",
    );
    out.push_str(&format!(
        "{:>5} {:>9} {:>14} {:>14} {:>10} {:>14} {:>10} {:>12} {:>10} {:>9}\n",
        "n", "EI N m^2", "HF N", "HF ref N", "HF err", "VF N", "VF err", "laid m", "laid err", "s"
    ));
    let catenary: Vec<&SeabedRow> = rows
        .iter()
        .filter(|r| r.case == "seabed_catenary")
        .collect();
    for solve in catenary.chunks(4) {
        let [hf, vf, _, laid] = solve else { continue };
        let show = |v: Option<f64>| v.map_or("failed".to_string(), |v| format!("{v:.6e}"));
        let err = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2e}"));
        out.push_str(&format!(
            "{:>5} {:>9.0e} {:>14} {:>14.6e} {:>10} {:>14} {:>10} {:>12} {:>10} {:>9.3}\n",
            hf.n,
            hf.ei_n_m2,
            show(hf.computed),
            hf.reference,
            err(hf.relative_error),
            show(vf.computed),
            err(vf.relative_error),
            show(laid.computed),
            err(laid.relative_error),
            hf.seconds
        ));
    }
    out.push_str(&friction_table(rows));
    out.push_str(&resolved_table(rows));
    out.push_str(&slack_table(rows));
    out.push_str(&extrapolated_table(rows));
    out
}

/// The `seabed_friction` rows' table (empty without them).
fn friction_table(rows: &[SeabedRow]) -> String {
    let friction: Vec<&SeabedRow> = rows
        .iter()
        .filter(|r| r.case == "seabed_friction")
        .collect();
    let mut out = String::new();
    if friction.is_empty() {
        return out;
    }
    out.push_str(&format!(
        "\nseabed friction: the same line, axial friction CB = {FRICTION} sliding toward the \
         fairlead (motion = \"toward_pl\"), against the elastic seabed catenary with friction \
         (MoorPy's Catenary, CB > 0, whole laid length in tension)\n"
    ));
    out.push_str(&format!(
        "{:>5} {:>9} {:>14} {:>10} {:>14} {:>10} {:>14} {:>14} {:>10} {:>12} {:>10} {:>9}\n",
        "n",
        "EI N m^2",
        "HF N",
        "HF err",
        "VF N",
        "VF err",
        "HA N",
        "HA ref N",
        "HA err",
        "laid m",
        "laid err",
        "s"
    ));
    let mut compressive = vec![];
    for solve in friction.chunks(4) {
        let [hf, vf, ha, laid] = solve else { continue };
        let show = |v: Option<f64>| v.map_or("failed".to_string(), |v| format!("{v:.6e}"));
        let err = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2e}"));
        if ha.computed.is_some_and(|v| v < 0.0) {
            compressive.push(format!("n = {}, EI = {:e}", ha.n, ha.ei_n_m2));
        }
        out.push_str(&format!(
            "{:>5} {:>9.0e} {:>14} {:>10} {:>14} {:>10} {:>14} {:>14.6e} {:>10} {:>12} {:>10} {:>9.3}\n",
            hf.n,
            hf.ei_n_m2,
            show(hf.computed),
            err(hf.relative_error),
            show(vf.computed),
            err(vf.relative_error),
            show(ha.computed),
            ha.reference,
            err(ha.relative_error),
            show(laid.computed),
            err(laid.relative_error),
            hf.seconds
        ));
    }
    if !compressive.is_empty() {
        out.push_str(&format!(
            "compressive anchor force (the friction's complementarity leaves the slack line's \
             tension zero, never negative: a compressive anchor is a failure): {}\n",
            compressive.join("; ")
        ));
    }
    out
}

/// The `seabed_friction_slack` rows' table: signed errors, relative to
/// each reference (`HA` over `HF`, its reference being zero).
fn slack_table(rows: &[SeabedRow]) -> String {
    let solves: Vec<&SeabedRow> = rows
        .iter()
        .filter(|r| r.case == "seabed_friction_slack")
        .collect();
    let Some(first) = solves.first() else {
        return String::new();
    };
    let reference = |q: &str| {
        solves
            .iter()
            .find(|r| r.quantity == q)
            .map_or(f64::NAN, |r| r.reference)
    };
    let hf = reference("fairlead_hf");
    let mut out = format!(
        "\nseabed friction, slack: axial friction CB = {SLACK_FRICTION} toward the fairlead, \
         a node at the touchdown, EI = {:e} N m^2, against MoorPy's slack regime (CB w LB > HF: \
         HF {:.6e} N, VF {:.6e} N, HA 0, laid {:.6} m, zero tension at {:.6} m from the anchor); \
         signed errors relative to each reference, HA's over HF\n",
        first.ei_n_m2,
        hf,
        reference("fairlead_vf"),
        reference("laid_length"),
        reference("zero_tension_point"),
    );
    out.push_str(&format!(
        "{:>5} {:>14} {:>10} {:>10} {:>12} {:>10} {:>10} {:>11} {:>12} {:>10} {:>8} {:>9}\n",
        "n",
        "HF N",
        "HF err",
        "VF err",
        "HA N",
        "HA err",
        "laid err",
        "laid+lambda",
        "zero m",
        "zero err",
        "regrades",
        "s"
    ));
    for solve in solves.chunks(7) {
        let [hf_row, vf, ha, laid, plus, zero, regrades] = solve else {
            continue;
        };
        let signed = |r: &SeabedRow, scale: f64| {
            r.computed.map_or("failed".to_string(), |c| {
                format!("{:.2e}", (c - r.reference) / scale)
            })
        };
        let show = |v: Option<f64>, digits: usize| {
            v.map_or("failed".to_string(), |v| format!("{v:.digits$e}"))
        };
        out.push_str(&format!(
            "{:>5} {:>14} {:>10} {:>10} {:>12} {:>10} {:>10} {:>11} {:>12} {:>10} {:>8} {:>9.3}\n",
            hf_row.n,
            show(hf_row.computed, 6),
            signed(hf_row, hf_row.reference),
            signed(vf, vf.reference),
            show(ha.computed, 3),
            signed(ha, hf),
            signed(laid, laid.reference),
            signed(plus, plus.reference),
            show(zero.computed, 6),
            signed(zero, zero.reference),
            regrades
                .computed
                .map_or("-".to_string(), |r| format!("{r}")),
            hf_row.seconds
        ));
    }
    out
}

/// The resolved rows' table: signed relative errors (computed - reference)
/// / reference, so that the trend's sign shows.
fn resolved_table(rows: &[SeabedRow]) -> String {
    let mut out = String::new();
    for (case, title) in [
        ("seabed_catenary_resolved", "frictionless"),
        (
            "seabed_friction_resolved",
            "axial friction CB = 0.2 toward the fairlead",
        ),
    ] {
        let solves: Vec<&SeabedRow> = rows.iter().filter(|r| r.case == case).collect();
        if solves.is_empty() {
            continue;
        }
        out.push_str(&format!(
            "\nseabed, a node at the touchdown (touchdown = \"resolved\"), {title}: signed relative \
             errors; laid+lambda is the laid length plus sqrt(EI / HF) against the cable's\n"
        ));
        out.push_str(&format!(
            "{:>5} {:>9} {:>10} {:>10} {:>10} {:>10} {:>11} {:>8} {:>9}\n",
            "n",
            "EI N m^2",
            "HF err",
            "VF err",
            "HA err",
            "laid err",
            "laid+lambda",
            "regrades",
            "s"
        ));
        for solve in solves.chunks(6) {
            let [hf, vf, ha, laid, plus, regrades] = solve else {
                continue;
            };
            let err = |r: &SeabedRow| {
                r.computed.map_or("failed".to_string(), |c| {
                    format!("{:.2e}", (c - r.reference) / r.reference)
                })
            };
            out.push_str(&format!(
                "{:>5} {:>9.0e} {:>10} {:>10} {:>10} {:>10} {:>11} {:>8} {:>9.3}\n",
                hf.n,
                hf.ei_n_m2,
                err(hf),
                err(vf),
                err(ha),
                err(laid),
                err(plus),
                regrades
                    .computed
                    .map_or("-".to_string(), |r| format!("{r}")),
                hf.seconds
            ));
        }
    }
    out
}

/// The extrapolated rows' table ([`extrapolate`]): per case and stiffness,
/// each quantity's signed error (relative to its reference, the slack
/// anchor's to `HF`) and the observed order `p` of the three meshes
/// (`zero err`, the zero-tension point, in the slack case only).
fn extrapolated_table(rows: &[SeabedRow]) -> String {
    let cases = [
        ("seabed_catenary_extrapolated", "frictionless"),
        ("seabed_friction_extrapolated", "friction CB = 0.2"),
        ("seabed_friction_slack_extrapolated", "slack CB = 0.5"),
    ];
    let quantities = [
        "fairlead_hf",
        "fairlead_vf",
        "anchor_h",
        "laid_length",
        "laid_plus_bending_length",
        "zero_tension_point",
    ];
    let mut lines = vec![];
    for (case, title) in cases {
        let of_case: Vec<&SeabedRow> = rows.iter().filter(|r| r.case == case).collect();
        let hf = of_case
            .iter()
            .find(|r| r.quantity == "fairlead_hf")
            .map_or(f64::NAN, |r| r.reference);
        let mut stiffnesses: Vec<f64> = vec![];
        for r in &of_case {
            if !stiffnesses.contains(&r.ei_n_m2) {
                stiffnesses.push(r.ei_n_m2);
            }
        }
        for ei in stiffnesses {
            let mut line = String::new();
            let mut n = 0;
            let mut seconds = 0.0;
            for (k, q) in quantities.into_iter().enumerate() {
                let row = of_case.iter().find(|r| r.ei_n_m2 == ei && r.quantity == q);
                let (err, order) = row.map_or(("-".to_string(), "-".to_string()), |r| {
                    n = r.n;
                    seconds = r.seconds;
                    let scale = if r.reference == 0.0 { hf } else { r.reference };
                    let value = r.computed.unwrap_or(f64::NAN);
                    (
                        format!("{:.2e}", (value - r.reference) / scale),
                        r.order.map_or("-".to_string(), |p| format!("{p:.2}")),
                    )
                });
                let width = if k == 4 { 11 } else { 10 };
                line.push_str(&format!(" {err:>width$} {order:>5}"));
            }
            let from = format!("{}-{}", n / 4, n);
            lines.push(format!(
                "{title:>18} {from:>9} {ei:>9.0e}{line} {seconds:>9.3}\n"
            ));
        }
    }
    if lines.is_empty() {
        return String::new();
    }
    let mut out = String::from(
        "\nseabed, Richardson-extrapolated (no solve of its own): per stiffness, from the three \
         finest meshes n/4, n/2, n of the resolved rows above, f_2h + (f_h - f_2h) 2^p / (2^p - 1) \
         with p the observed order of the three (printed per quantity); signed relative errors \
         (the slack anchor's over HF; zero is the slack line's zero-tension point); s is the three solves' wall times together\n",
    );
    out.push_str(&format!(
        "{:>18} {:>9} {:>9} {:>10} {:>5} {:>10} {:>5} {:>10} {:>5} {:>10} {:>5} {:>11} {:>5} {:>10} {:>5} {:>9}\n",
        "case",
        "meshes",
        "EI N m^2",
        "HF err",
        "p",
        "VF err",
        "p",
        "HA err",
        "p",
        "laid err",
        "p",
        "laid+lambda",
        "p",
        "zero err",
        "p",
        "s"
    ));
    for line in lines {
        out.push_str(&line);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Without `seabed_friction` rows (its reference not found, or a
    /// document holding only other cases) the resolved table is still
    /// printed: the friction table's absence does not end the page.
    #[test]
    fn the_resolved_table_shows_without_friction_rows() {
        let solve = (0.5, &None);
        let mesh = (64, 1.0);
        let case = "seabed_catenary_resolved";
        let rows: Vec<SeabedRow> = [
            "fairlead_hf",
            "fairlead_vf",
            "anchor_h",
            "laid_length",
            "laid_plus_bending_length",
        ]
        .into_iter()
        .map(|q| SeabedRow::against(case, mesh, q, Some(1.0), 1.0, solve))
        .chain([SeabedRow::regrades(case, mesh, Some(2), solve)])
        .collect();
        let page = table(&rows);
        assert!(
            page.contains("touchdown = \"resolved\"), frictionless"),
            "no resolved table in:\n{page}"
        );
        assert!(!page.contains("seabed friction: the same line"), "{page}");
    }
}
