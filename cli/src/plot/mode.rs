//! The plots of `spanrod buckle --plots DIR`: each computed mode's
//! displacement `dr` along `s`, one file stem `mode_K` per mode, `K` counting
//! the critical loads that have a mode in ascending multiplier from 1.

use super::lines;
use super::picture::{self, Figure, Format, Picture};
use plotters::coord::Shift;
use plotters::prelude::*;
use spanrod::buckle::{Buckling, LinearisedBuckling, ModeNode};

/// The file stem of the `k`-th mode (from 1).
pub fn stem(k: usize) -> String {
    format!("mode_{k}")
}

/// The file stem of the `k`-th linearised mode (from 1).
pub fn linearised_stem(k: usize) -> String {
    format!("linearised_mode_{k}")
}

/// The file names the plots of at most `modes` modes can have, in order
/// (`mode_1.svg`, `mode_1.png`, ...; with `linearised`, then
/// `linearised_mode_1.svg`, ...): what an output check before the analysis
/// must reserve, the number of modes being known only after it.
pub fn names(modes: usize, nonlinear: bool, linearised: bool) -> Vec<String> {
    let mut stems = vec![];
    if nonlinear {
        stems.extend((1..=modes).map(stem));
    }
    if linearised {
        stems.extend((1..=modes).map(linearised_stem));
    }
    stems
        .iter()
        .flat_map(|s| Format::ALL.map(|f| format!("{s}.{}", f.extension())))
        .collect()
}

/// One mode's `dr` in its three inertial components over `s`.
struct Mode<'a> {
    title: &'a str,
    k: usize,
    multiplier: f64,
    kind: String,
    nodes: &'a [ModeNode],
}

impl Figure for Mode<'_> {
    fn size(&self) -> (u32, u32) {
        (800, 480)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let curves: Vec<(String, Vec<(f64, f64)>)> = ["X", "Y", "Z"]
            .iter()
            .enumerate()
            .map(|(c, axis)| {
                (
                    format!("dr {axis}"),
                    self.nodes.iter().map(|n| (n.s, n.dr[c])).collect(),
                )
            })
            .collect();
        lines(
            root,
            &format!(
                "{}: mode {}, multiplier {:.6e}, {}",
                self.title, self.k, self.multiplier, self.kind
            ),
            "s (m)",
            "displacement (largest |dr| = 1)",
            &curves,
            false,
        )
    }
}

/// The plots of every mode of `b`, each as SVG and as PNG: (file name,
/// picture), the stems [`stem`]`(1)`, `(2)`, ... for the critical loads with
/// a mode in ascending multiplier (the order of `b.critical_loads`).
pub fn mode_plots(b: &Buckling, title: &str) -> Result<Vec<(String, Picture)>, String> {
    let mut out = vec![];
    let with_modes = b
        .critical_loads
        .iter()
        .filter_map(|c| c.mode.as_deref().map(|nodes| (c, nodes)));
    for (i, (critical, nodes)) in with_modes.enumerate() {
        let figure = Mode {
            title,
            k: i + 1,
            multiplier: critical.multiplier,
            kind: critical.kind.name().replace('_', " "),
            nodes,
        };
        for format in Format::ALL {
            out.push((
                format!("{}.{}", stem(i + 1), format.extension()),
                picture::render(&figure, format)?,
            ));
        }
    }
    Ok(out)
}

/// The plots of every linearised mode of `l`, as [`mode_plots`] draws the
/// nonlinear ones, the stems [`linearised_stem`]`(1)`, `(2)`, ... in
/// ascending multiplier.
pub fn linearised_mode_plots(
    l: &LinearisedBuckling,
    title: &str,
) -> Result<Vec<(String, Picture)>, String> {
    let mut out = vec![];
    let with_modes = l
        .critical_loads
        .iter()
        .filter_map(|c| c.mode.as_deref().map(|nodes| (c, nodes)));
    for (i, (critical, nodes)) in with_modes.enumerate() {
        let figure = Mode {
            title,
            k: i + 1,
            multiplier: critical.multiplier,
            kind: "linearised".into(),
            nodes,
        };
        for format in Format::ALL {
            out.push((
                format!("{}.{}", linearised_stem(i + 1), format.extension()),
                picture::render(&figure, format)?,
            ));
        }
    }
    Ok(out)
}
