//! Plots of a verification run, each as SVG and PNG: each shape beside its
//! exact curve, the log-log error against the mesh, and the price-of-accuracy
//! front (error against wall time).

use super::Verification;
use super::cases::{Case, Exact, LENGTH};
use super::study::Run;
use crate::plot::font::FAMILY as FONT;
use crate::plot::picture::{self, Figure, Format};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

type Series = (String, Vec<(f64, f64)>);

/// A case's label, its exact curve and its computed nodes, in the plot plane.
type Curve = (String, Vec<(f64, f64)>, Vec<(f64, f64)>);

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// Writes `figure` as `dir/STEM.svg` and `dir/STEM.png`; returns the paths.
fn write_both<F: Figure>(dir: &Path, stem: &str, figure: &F) -> Result<Vec<PathBuf>, String> {
    let mut batch = crate::batch::Batch::new();
    for format in Format::ALL {
        let path = dir.join(format!("{stem}.{}", format.extension()));
        batch.picture(&path, &picture::render(figure, format)?)?;
    }
    batch.commit()
}

fn bounds(series: &[Series]) -> Option<((f64, f64), (f64, f64))> {
    let pts = series.iter().flat_map(|(_, p)| p.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    let mut any = false;
    for &(x, y) in pts {
        if x > 0.0 && y > 0.0 && x.is_finite() && y.is_finite() {
            any = true;
            x0 = x0.min(x);
            x1 = x1.max(x);
            y0 = y0.min(y);
            y1 = y1.max(y);
        }
    }
    any.then_some(((x0 / 1.5, x1 * 1.5), (y0 / 3.0, y1 * 3.0)))
}

/// A log-log chart of `series` (lines with points) within `bounds`.
struct LogLog<'a> {
    title: &'a str,
    xdesc: &'a str,
    ydesc: &'a str,
    series: &'a [Series],
    bounds: ((f64, f64), (f64, f64)),
}

impl Figure for LogLog<'_> {
    fn size(&self) -> (u32, u32) {
        (900, 650)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let LogLog {
            title,
            xdesc,
            ydesc,
            series,
            bounds: ((x0, x1), (y0, y1)),
        } = *self;
        let mut chart = ChartBuilder::on(root)
            .caption(title, (FONT, 20))
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(75)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(xdesc)
            .y_desc(ydesc)
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .x_label_formatter(&|v| format!("{v:.3}"))
            .draw()
            .map_err(err)?;
        for (i, (name, pts)) in series.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            let pts: Vec<(f64, f64)> = pts
                .iter()
                .copied()
                .filter(|p| p.0 > 0.0 && p.1 > 0.0)
                .collect();
            chart
                .draw_series(LineSeries::new(pts.clone(), color.stroke_width(2)))
                .map_err(err)?
                .label(name.as_str())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(err)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 13))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(err)
    }
}

/// Writes the log-log chart of `series` as `dir/STEM.{svg,png}`; nothing when
/// no point is positive.
fn loglog(
    dir: &Path,
    stem: &str,
    title: &str,
    xdesc: &str,
    ydesc: &str,
    series: &[Series],
) -> Result<Vec<PathBuf>, String> {
    let Some(bounds) = bounds(series) else {
        return Ok(vec![]);
    };
    write_both(
        dir,
        stem,
        &LogLog {
            title,
            xdesc,
            ydesc,
            series,
            bounds,
        },
    )
}

/// The two inertial axes along which the exact curve spans most.
fn plane(exact: &Exact) -> (usize, usize) {
    let pts: Vec<[f64; 3]> = (0..=100)
        .map(|i| exact.position(LENGTH * i as f64 / 100.0))
        .collect();
    let mut range: Vec<(f64, usize)> = (0..3)
        .map(|k| {
            let lo = pts.iter().map(|p| p[k]).fold(f64::MAX, f64::min);
            let hi = pts.iter().map(|p| p[k]).fold(f64::MIN, f64::max);
            (hi - lo, k)
        })
        .collect();
    range.sort_by(|a, b| b.0.total_cmp(&a.0));
    let (a, b) = (range[0].1, range[1].1);
    (a.min(b), a.max(b))
}

/// The nodes of the runs at one `n` (points) on the exact curves (lines),
/// projected on the plane `(a, b)`, on equal scales centred at `centre`.
struct Shapes<'a> {
    case: &'a str,
    runs: &'a [&'a Run],
    curves: Vec<Curve>,
    plane: (usize, usize),
    centre: (f64, f64),
    span: f64,
}

/// One chart per physical case: the nodes of the runs at `n` (points) on the
/// exact curves (lines), projected on the plane of the two largest extents,
/// as `dir/shape_CASE.{svg,png}`.
fn shapes(dir: &Path, case: &str, runs: &[&Run]) -> Result<Vec<PathBuf>, String> {
    let cases: Vec<Case> = {
        let mut v: Vec<Case> = Vec::new();
        for r in runs {
            if let Some(c) = r.physical
                && !v.contains(&c)
            {
                v.push(c);
            }
        }
        v
    };
    let Some(first) = cases.first() else {
        return Ok(vec![]);
    };
    let (a, b) = plane(&first.exact());
    let mut curves: Vec<Curve> = Vec::new();
    for c in &cases {
        let exact = c.exact();
        let line = (0..=400)
            .map(|i| {
                let p = exact.position(LENGTH * i as f64 / 400.0);
                (p[a], p[b])
            })
            .collect();
        let nodes = runs
            .iter()
            .find(|r| r.physical == Some(*c) && r.converged)
            .map(|r| r.positions.iter().map(|(_, p)| (p[a], p[b])).collect())
            .unwrap_or_default();
        curves.push((c.label(), line, nodes));
    }
    let all = curves.iter().flat_map(|(_, l, n)| l.iter().chain(n.iter()));
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, y) in all {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    // Equal scales on both axes, so that a circle looks like one.
    let span = (x1 - x0).max(y1 - y0) * 1.1 + 1e-9;
    let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
    write_both(
        dir,
        &format!("shape_{case}"),
        &Shapes {
            case,
            runs,
            curves,
            plane: (a, b),
            centre: (cx, cy),
            span,
        },
    )
}

impl Figure for Shapes<'_> {
    fn size(&self) -> (u32, u32) {
        (800, 800)
    }
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), String> {
        let Shapes {
            case,
            runs,
            ref curves,
            plane: (a, b),
            centre: (cx, cy),
            span,
        } = *self;
        let names = ["X (m)", "Y (m)", "Z (m)"];
        let n = runs.first().map(|r| r.n).unwrap_or(0);
        let scheme = runs.first().map(|r| r.scheme.clone()).unwrap_or_default();
        let mut chart = ChartBuilder::on(root)
            .caption(
                format!("{case}: nodes ({scheme}, n = {n}) and exact curves"),
                (FONT, 20),
            )
            .margin(15)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(
                cx - 0.5 * span..cx + 0.5 * span,
                cy - 0.5 * span..cy + 0.5 * span,
            )
            .map_err(err)?;
        chart
            .configure_mesh()
            .x_desc(names[a])
            .y_desc(names[b])
            .label_style((FONT, 14))
            .axis_desc_style((FONT, 16))
            .draw()
            .map_err(err)?;
        for (i, (name, line, nodes)) in curves.iter().enumerate() {
            let color = Palette99::pick(i).to_rgba();
            chart
                .draw_series(LineSeries::new(line.clone(), color.stroke_width(1)))
                .map_err(err)?
                .label(format!("{name}: exact"))
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
            chart
                .draw_series(nodes.iter().map(|&p| Circle::new(p, 3, color.filled())))
                .map_err(err)?;
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 13))
            .draw()
            .map_err(err)
    }
}

/// Writes every plot of `doc` into `dir` (created if missing); returns the files.
pub fn write_all(dir: &Path, doc: &Verification) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("--plots {}: {e}", dir.display()))?;
    let mut files = Vec::new();
    // Shapes: the coarsest mesh of at least 20 elements of the first scheme.
    for case in ["circle", "helix", "cantilever", "catenary"] {
        let candidates: Vec<&Run> = doc
            .runs
            .iter()
            .filter(|r| r.case == case && r.study != "price" && r.converged)
            .collect();
        let Some(first) = candidates.first() else {
            continue;
        };
        let scheme = first.scheme.clone();
        let n = candidates
            .iter()
            .filter(|r| r.n >= 20 && r.scheme == scheme)
            .map(|r| r.n)
            .min()
            .unwrap_or(first.n);
        // Prefer the physical case's own study and the strategy start.
        let mut pick: Vec<&Run> = candidates
            .iter()
            .copied()
            .filter(|r| r.n == n && r.scheme == scheme)
            .collect();
        pick.sort_by_key(|r| (r.study != case, r.start != "strategy"));
        files.extend(shapes(dir, case, &pick)?);
    }
    // Error against n.
    let mut series: Vec<Series> = Vec::new();
    for o in &doc.orders {
        if o.study != "convergence" && o.study != "cantilever" {
            continue;
        }
        let pts = doc
            .runs
            .iter()
            .filter(|r| {
                r.study == o.study
                    && r.case == o.case
                    && r.params == o.params
                    && r.scheme == o.scheme
                    && r.start == o.start
            })
            .filter_map(|r| r.max_error_m.map(|e| (r.n as f64, e)))
            .collect();
        let label = doc
            .runs
            .iter()
            .find(|r| r.case == o.case && r.params == o.params)
            .and_then(|r| r.physical)
            .map(|c| c.label())
            .unwrap_or_default();
        series.push((
            format!("{} {label}, {} ({})", o.case, o.scheme, o.start),
            pts,
        ));
    }
    if !series.is_empty() {
        files.extend(loglog(
            dir,
            "error_vs_n",
            "maximum position error against the mesh",
            "n (elements)",
            "max position error (m)",
            &series,
        )?);
    }
    // The price of accuracy.
    let mut series: Vec<Series> = Vec::new();
    for r in doc.runs.iter().filter(|r| r.study == "price") {
        let name = format!("{} {}, {} kernels", r.case, r.scheme, r.kernels);
        let point = r.max_error_m.map(|e| (r.seconds, e));
        match series.iter_mut().find(|(n, _)| *n == name) {
            Some((_, pts)) => pts.extend(point),
            None => series.push((name, point.into_iter().collect())),
        }
    }
    if !series.is_empty() {
        files.extend(loglog(
            dir,
            "price",
            "price of accuracy: error against median wall time of a warm solve",
            "wall time (s)",
            "max position error (m)",
            &series,
        )?);
    }
    Ok(files)
}
