//! The `weight` effect of a pipe in `[fluids]` (issue #26, item 1): the dry
//! weight above the still water line, the sea's buoyancy only below it, the
//! internal fluid only below its own level, with the elements that straddle a
//! level integrated exactly. A vertical pipe clamped at the top and free at the
//! bottom hangs straight, so the top's vertical reaction is the integral of
//! the weight per length along it, computed here by hand.

use spanrod::scene::Scene;
use std::f64::consts::PI;

const G: f64 = 9.81;
const OUTER: f64 = 0.2;
const INNER: f64 = 0.15;
const STEEL: f64 = 7850.0;
const SEA: f64 = 1025.0;
const LENGTH: f64 = 50.0;

/// The top's vertical reaction (N) of the pipe hanging from `z_top` (7
/// elements, so that no node falls on a level), with `fluids` the body of the
/// `[fluids]` table.
fn top_reaction(z_top: f64, fluids: &str) -> f64 {
    let text = format!(
        r#"
        [rod]
        length = {LENGTH}
        elements = 7
        [section]
        outer_diameter = {OUTER}
        inner_diameter = {INNER}
        youngs_modulus = 2.0e11
        poisson_ratio = 0.3
        density = {STEEL}
        [fluids]
        {fluids}
        [ends.p0]
        preset = "clamped"
        tangent = [0.0, 0.0, -1.0]
        position = [0.0, 0.0, {z_top}]
        [ends.pl]
        preset = "free"
        [[effects]]
        kind = "weight"
        "#
    );
    let scene = Scene::from_toml_str(&text).unwrap();
    let solution = spanrod::solve(scene.model().unwrap()).unwrap();
    let ends = solution.end_values();
    // Hanging straight: no shear at the top.
    assert!(ends.force[0][0].abs() < 1e-9 && ends.force[0][1].abs() < 1e-9);
    ends.force[0][2]
}

/// The hand integral: steel over the whole length, the internal fluid over
/// `internal_wet` m, the displaced sea water over `sea_wet` m.
fn hand(internal_density: f64, internal_wet: f64, sea_wet: f64) -> f64 {
    let outer = 0.25 * PI * OUTER * OUTER;
    let inner = 0.25 * PI * INNER * INNER;
    G * (STEEL * (outer - inner) * LENGTH + internal_density * inner * internal_wet
        - SEA * outer * sea_wet)
}

fn check(got: f64, expect: f64) {
    assert!(
        (got - expect).abs() <= 1e-10 * expect,
        "top reaction {got} N, hand integral {expect} N (relative {:e})",
        (got - expect) / expect
    );
}

/// From z = 60 m down to z = 10 m, above the sea (still water at z = 0, the
/// internal fluid's level there too): the dry weight.
#[test]
fn a_pipe_in_air_weighs_its_dry_weight() {
    let got = top_reaction(60.0, "still_water_z = 0.0");
    check(got, hand(0.0, 0.0, 0.0));
}

/// From z = 25 m to z = -25 m: half in the sea; mud inside up to z = 10 m
/// (35 m of it). Both levels fall inside elements (s = 15 and 25 m; the
/// elements are 50/7 m long).
#[test]
fn a_pipe_half_in_water_is_buoyed_below_the_water_line_only() {
    let got = top_reaction(
        25.0,
        "still_water_z = 0.0\ninternal_density = 1500.0\ninternal_level_z = 10.0",
    );
    check(got, hand(1500.0, 35.0, 25.0));
}

/// From z = -10 m to z = -60 m, the still water line at z = 5 m and the
/// internal sea water level with it: the buoyed weight over the whole length.
#[test]
fn a_pipe_fully_submerged_weighs_its_buoyed_weight() {
    let got = top_reaction(-10.0, "still_water_z = 5.0");
    check(got, hand(SEA, LENGTH, LENGTH));
}

/// Fully submerged, but the bore holds sea water only below z = -30 m (20 m
/// of air above it, the level 20 m into the pipe, inside an element).
#[test]
fn a_submerged_pipe_holds_its_internal_fluid_only_below_its_level() {
    let got = top_reaction(-10.0, "internal_level_z = -30.0");
    check(got, hand(SEA, 30.0, LENGTH));
}
