//! SVG plots (plotters' SVG backend): the shape in three projections, internal
//! forces, moments and stresses along `s`, and sweep plots (a line plot, or a
//! heat map with the minimum marked).

use super::table::Results;
use plotters::prelude::*;

type Plot = Result<String, String>;

fn err<E: std::fmt::Display>(e: E) -> String {
    format!("plot: {e}")
}

/// Axis range of `v` with a margin (a flat series gets a unit-sized range).
fn range(v: impl Iterator<Item = f64>) -> std::ops::Range<f64> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for x in v.filter(|x| x.is_finite()) {
        lo = lo.min(x);
        hi = hi.max(x);
    }
    if !lo.is_finite() {
        return 0.0..1.0;
    }
    let pad = if hi > lo {
        0.05 * (hi - lo)
    } else {
        0.5 * lo.abs().max(1.0)
    };
    (lo - pad)..(hi + pad)
}

const COLOURS: [RGBColor; 4] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(0, 0, 0),
];

/// Curves `(label, points)` on one chart.
fn lines(
    area: &DrawingArea<SVGBackend, plotters::coord::Shift>,
    title: &str,
    x_desc: &str,
    y_desc: &str,
    curves: &[(String, Vec<(f64, f64)>)],
    equal: bool,
) -> Result<(), String> {
    let mut xr = range(curves.iter().flat_map(|c| c.1.iter().map(|p| p.0)));
    let mut yr = range(curves.iter().flat_map(|c| c.1.iter().map(|p| p.1)));
    if equal {
        // Same scale on both axes would squash a long string; keep the data
        // ranges but never exaggerate a tiny one beyond 1/50 of the other.
        let (wx, wy) = (xr.end - xr.start, yr.end - yr.start);
        if wx < wy / 50.0 {
            let c = 0.5 * (xr.start + xr.end);
            xr = (c - wy / 100.0)..(c + wy / 100.0);
        }
        if wy < wx / 50.0 {
            let c = 0.5 * (yr.start + yr.end);
            yr = (c - wx / 100.0)..(c + wx / 100.0);
        }
    }
    let mut chart = ChartBuilder::on(area)
        .caption(title, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(xr, yr)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(x_desc)
        .y_desc(y_desc)
        .x_labels(6)
        .y_labels(6)
        .draw()
        .map_err(err)?;
    for (i, (label, pts)) in curves.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        chart
            .draw_series(LineSeries::new(pts.iter().copied(), c.stroke_width(2)))
            .map_err(err)?
            .label(label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], c.stroke_width(2)));
    }
    if curves.len() > 1 || !curves.iter().all(|c| c.0.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
    }
    Ok(())
}

/// The four plots of one solve: (file name, SVG).
pub fn solve_plots(r: &Results, title: &str) -> Result<Vec<(&'static str, String)>, String> {
    let mut out = vec![];
    let n = r.nodes;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (1200, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let areas = root.split_evenly((1, 3));
        for (k, (a, b, name)) in [(0, 2, "X-Z"), (1, 2, "Y-Z"), (0, 1, "X-Y")]
            .iter()
            .enumerate()
        {
            let pts: Vec<(f64, f64)> = n.iter().map(|p| (p.r[*a], p.r[*b])).collect();
            let axes = ["X (m)", "Y (m)", "Z (m)"];
            lines(
                &areas[k],
                &format!("{title}: shape, {name} plane"),
                axes[*a],
                axes[*b],
                &[(String::new(), pts)],
                true,
            )?;
        }
        root.present().map_err(err)?;
    }
    out.push(("shape.svg", svg));
    // The lateral displacement profiles, not to scale (a long string's drift
    // is invisible in the projections).
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 480)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let curves = vec![
            ("X".to_string(), n.iter().map(|p| (p.s, p.r[0])).collect()),
            ("Y".to_string(), n.iter().map(|p| (p.s, p.r[1])).collect()),
        ];
        lines(
            &root,
            &format!("{title}: lateral displacement"),
            "s (m)",
            "position (m)",
            &curves,
            false,
        )?;
        root.present().map_err(err)?;
    }
    out.push(("lateral.svg", svg));
    for (file, what, unit, pick) in [
        ("forces.svg", "internal force", "N", 0usize),
        ("moments.svg", "internal moment", "N m", 1),
    ] {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (1000, 480)).into_drawing_area();
            root.fill(&WHITE).map_err(err)?;
            let halves = root.split_evenly((1, 2));
            for (h, frame) in ["inertial", "body"].iter().enumerate() {
                let labels: [&str; 3] = if h == 0 {
                    ["X", "Y", "Z"]
                } else {
                    ["1", "2", "3 (axial)"]
                };
                let curves: Vec<(String, Vec<(f64, f64)>)> = (0..3)
                    .map(|c| {
                        let pts = n
                            .iter()
                            .map(|p| {
                                let v = match (pick, h) {
                                    (0, 0) => p.force,
                                    (0, _) => p.force_body,
                                    (_, 0) => p.moment,
                                    _ => p.moment_body,
                                };
                                (p.s, v[c])
                            })
                            .collect();
                        (labels[c].to_string(), pts)
                    })
                    .collect();
                lines(
                    &halves[h],
                    &format!("{title}: {what}, {frame} axes"),
                    "s (m)",
                    &format!("{what} ({unit})"),
                    &curves,
                    false,
                )?;
            }
            root.present().map_err(err)?;
        }
        out.push((file, svg));
    }
    if let Some(st) = r.stresses {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (800, 480)).into_drawing_area();
            root.fill(&WHITE).map_err(err)?;
            let mut curves = vec![(
                "mises (Eq. 39 corrected, true wall tension)".to_string(),
                n.iter()
                    .zip(st)
                    .map(|(p, s)| (p.s, s.mises / 1e6))
                    .collect(),
            )];
            if r.pressures {
                curves.push((
                    "mises_triaxial (Lame)".to_string(),
                    n.iter()
                        .zip(st)
                        .map(|(p, s)| (p.s, s.mises_triaxial.unwrap_or(f64::NAN) / 1e6))
                        .collect(),
                ));
            }
            lines(
                &root,
                &format!("{title}: von Mises stress"),
                "s (m)",
                "stress (MPa)",
                &curves,
                false,
            )?;
            root.present().map_err(err)?;
        }
        out.push(("stress.svg", svg));
    }
    Ok(out)
}

/// A line plot of `y` over `x` with the maximum and the minimum marked.
pub fn sweep_line(title: &str, x_desc: &str, y_desc: &str, pts: &[(f64, f64)]) -> Plot {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (800, 500)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let finite: Vec<(f64, f64)> = pts.iter().copied().filter(|p| p.1.is_finite()).collect();
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(70)
            .build_cartesian_2d(
                range(pts.iter().map(|p| p.0)),
                range(finite.iter().map(|p| p.1)),
            )
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(x_desc)
            .y_desc(y_desc)
            .draw()
            .map_err(err)?;
        chart
            .draw_series(LineSeries::new(
                finite.iter().copied(),
                COLOURS[0].stroke_width(2),
            ))
            .map_err(err)?;
        let max = finite.iter().copied().max_by(|a, b| a.1.total_cmp(&b.1));
        let min = finite.iter().copied().min_by(|a, b| a.1.total_cmp(&b.1));
        for (p, c, what) in [(max, COLOURS[1], "max"), (min, COLOURS[2], "min")] {
            if let Some(p) = p {
                chart
                    .draw_series(std::iter::once(Circle::new(p, 6, c.filled())))
                    .map_err(err)?
                    .label(format!("{what} {:.4} at {:.4}", p.1, p.0))
                    .legend(move |(x, y)| Circle::new((x + 8, y), 5, c.filled()));
            }
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}

/// A colour between blue (`t = 0`) and red (`t = 1`) through yellow.
fn heat(t: f64) -> RGBColor {
    let t = t.clamp(0.0, 1.0);
    let (r, g, b) = if t < 0.5 {
        let u = t / 0.5;
        (40.0 + 215.0 * u, 60.0 + 180.0 * u, 200.0 - 150.0 * u)
    } else {
        let u = (t - 0.5) / 0.5;
        (255.0, 240.0 - 200.0 * u, 50.0 - 30.0 * u)
    };
    RGBColor(r as u8, g as u8, b as u8)
}

/// A heat map of `z` on the grid `xs` x `ys` (`z[j][i]` at `(xs[i], ys[j])`),
/// with the minimum marked; failed points (NaN) are grey.
pub fn sweep_heat(
    title: &str,
    x_desc: &str,
    y_desc: &str,
    xs: &[f64],
    ys: &[f64],
    z: &[Vec<f64>],
    z_desc: &str,
) -> Plot {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (860, 720)).into_drawing_area();
        root.fill(&WHITE).map_err(err)?;
        let (main, bar) = root.split_horizontally(740);
        let half = |v: &[f64]| {
            if v.len() > 1 {
                0.5 * (v[1] - v[0]).abs()
            } else {
                0.5
            }
        };
        let (hx, hy) = (half(xs), half(ys));
        let lo_x = xs.iter().copied().fold(f64::INFINITY, f64::min) - hx;
        let hi_x = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max) + hx;
        let lo_y = ys.iter().copied().fold(f64::INFINITY, f64::min) - hy;
        let hi_y = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max) + hy;
        let vals: Vec<f64> = z
            .iter()
            .flatten()
            .copied()
            .filter(|v| v.is_finite())
            .collect();
        let zmin = vals.iter().copied().fold(f64::INFINITY, f64::min);
        let zmax = vals.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let span = if zmax > zmin { zmax - zmin } else { 1.0 };
        let mut chart = ChartBuilder::on(&main)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d(lo_x..hi_x, lo_y..hi_y)
            .map_err(err)?;
        chart
            .configure_mesh()
            .disable_mesh()
            .x_desc(x_desc)
            .y_desc(y_desc)
            .draw()
            .map_err(err)?;
        let mut cells = vec![];
        let mut best: Option<(f64, f64, f64)> = None;
        for (j, y) in ys.iter().enumerate() {
            for (i, x) in xs.iter().enumerate() {
                let v = z[j][i];
                let c = if v.is_finite() {
                    if best.is_none_or(|b| v < b.2) {
                        best = Some((*x, *y, v));
                    }
                    heat((v - zmin) / span)
                } else {
                    RGBColor(160, 160, 160)
                };
                cells.push(Rectangle::new(
                    [(x - hx, y - hy), (x + hx, y + hy)],
                    c.filled(),
                ));
            }
        }
        chart.draw_series(cells).map_err(err)?;
        if let Some((x, y, v)) = best {
            chart
                .draw_series([
                    Circle::new((x, y), 7, BLACK.stroke_width(3)),
                    Circle::new((x, y), 3, WHITE.filled()),
                ])
                .map_err(err)?;
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("min {v:.4} at ({x}, {y})"),
                    (x, y),
                    ("sans-serif", 15).into_font().color(&BLACK),
                )))
                .map_err(err)?;
        }
        // Colour bar.
        let mut cb = ChartBuilder::on(&bar)
            .margin_top(40)
            .margin_bottom(52)
            .margin_right(8)
            .y_label_area_size(0)
            .right_y_label_area_size(60)
            .build_cartesian_2d(0.0..1.0, zmin..(zmin + span))
            .map_err(err)?;
        cb.configure_mesh()
            .disable_mesh()
            .disable_x_axis()
            .y_desc(z_desc)
            .draw()
            .map_err(err)?;
        let steps = 100;
        cb.draw_series((0..steps).map(|k| {
            let a = zmin + span * k as f64 / steps as f64;
            let b = zmin + span * (k + 1) as f64 / steps as f64;
            Rectangle::new([(0.0, a), (1.0, b)], heat(k as f64 / steps as f64).filled())
        }))
        .map_err(err)?;
        root.present().map_err(err)?;
    }
    Ok(svg)
}
