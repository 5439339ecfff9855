//! `spanrod sweep SCENE --vary KEY=START:STOP:STEP [--vary ...]`: one or two
//! parameters over a grid (STOP included; or `KEY=A,B,C`, a list of values),
//! warm-started chains in parallel, a
//! progress bar, a CSV with one row per point and a line plot or heat map
//! (SVG or PNG, by the plot file's extension). `--cases FILE` solves a case
//! table instead (a CSV: one column per key, one row per case) in chains of
//! `--chain` consecutive cases, and `--shard K/N` solves the K-th of N
//! contiguous blocks of whole chains: only shard 1 writes the CSV header, so
//! the shards' CSVs concatenated in order are the bytes of the unsharded run's. The output paths are checked
//! before anything is solved, and the files are written together at the end
//! ([`spanrod_cli::batch::Batch`]): an input or I/O error writes nothing.

use super::targets::Target;
use indicatif::{ProgressBar, ProgressStyle};
use spanrod::scene::Scene;
use spanrod::scene::sweep::{self, Vary};
use spanrod_cli::plot::picture::Format;
use std::fmt::Write;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML, docs/scene.md).
    scene: PathBuf,
    /// KEY=START:STOP:STEP (STOP included) or KEY=A,B,C (the listed values,
    /// strictly increasing or decreasing), KEY a dotted scene path
    /// (ends.p0.position.0, effects.1.direction); once or twice.
    #[arg(long, required_unless_present = "cases", conflicts_with = "cases")]
    vary: Vec<String>,
    /// A case table (CSV): a header of scene keys (as --vary takes, values in
    /// the keys' SI units, docs/scene.md), then one row of numbers per case.
    #[arg(long)]
    cases: Option<PathBuf>,
    /// With --cases: consecutive cases warm-started one from the other; the
    /// results depend on it, not on --threads or --shard.
    #[arg(long, requires = "cases", default_value_t = sweep::CHAIN, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..=1_000_000))]
    chain: usize,
    /// K/N, with --cases: solve only the K-th of N contiguous blocks of whole
    /// chains (K from 1); only shard 1 writes the CSV header, so the shards'
    /// CSVs concatenated in order are the unsharded run's bytes.
    #[arg(long, requires = "cases")]
    shard: Option<String>,
    /// One row per point: the varied keys, `converged`, then the outputs.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// A line plot (one key) or heat map (two keys) of `--output`; the format
    /// follows the extension, .png or .svg.
    #[arg(long)]
    plot: Option<PathBuf>,
    /// The output to plot (default: mises_p0 for pipes, else moment_p0), or
    /// NAME@S: a node quantity (x, y, z, force, moment, tension, curvature)
    /// at arc length S (m), added as a column.
    #[arg(long)]
    output: Option<String>,
    /// KEY=VALUE: set a scene number before sweeping (e.g. effects.1.direction=30).
    #[arg(long)]
    set: Vec<String>,
    /// Parallel chains (default: the available cores).
    #[arg(long)]
    threads: Option<usize>,
}

fn fail(msg: impl std::fmt::Display) -> ExitCode {
    errln!("spanrod sweep: {msg}");
    ExitCode::FAILURE
}

pub fn run(args: &Args) -> ExitCode {
    // The plot format is checked before anything is solved.
    let plot_format = match args.plot.as_deref().map(plot_format).transpose() {
        Ok(f) => f,
        Err(e) => return fail(e),
    };
    if args.cases.is_some() && args.plot.is_some() {
        return fail("--plot needs a grid (--vary); a case table (--cases) writes --csv only");
    }
    let shard = match args.shard.as_deref().map(parse_shard).transpose() {
        Ok(s) => s,
        Err(e) => return fail(e),
    };
    // The case table is an input: an output over it would destroy it.
    if let (Some(cases), Some(csv)) = (&args.cases, &args.csv)
        && let (Ok(a), Ok(b)) = (cases.canonicalize(), csv.canonicalize())
        && a == b
    {
        return fail(format!(
            "--csv {}: the same file as --cases; give another path",
            csv.display()
        ));
    }
    let mut targets = vec![];
    if let Some(p) = &args.csv {
        targets.push(Target::file("--csv", p));
    }
    if let Some(p) = &args.plot {
        targets.push(Target::file("--plot", p));
    }
    if let Err(e) = super::targets::check(Some(&args.scene), &targets) {
        return fail(e);
    }
    if args.vary.len() > 2 {
        return fail(format!(
            "{} --vary given; a sweep varies one or two keys",
            args.vary.len()
        ));
    }
    let mut vary = vec![];
    for v in &args.vary {
        match parse_vary(v) {
            Ok(v) => vary.push(v),
            Err(e) => return fail(e),
        }
    }
    let cases = match &args.cases {
        None => None,
        Some(path) => match std::fs::read_to_string(path)
            .map_err(|e| e.to_string())
            .and_then(|t| sweep::Cases::parse_csv(&t))
        {
            Ok(c) => Some(c),
            Err(e) => return fail(format!("--cases {}: {e}", path.display())),
        },
    };
    // A shard keeps the chains of the whole table: its rows are whole chains.
    let rows = cases.as_ref().map(|c| match shard {
        Some((k, n)) => c.shard(k, n, args.chain),
        None => 0..c.rows.len(),
    });
    let cases = cases.zip(rows.clone()).map(|(c, r)| c.rows_of(r));
    let text = match std::fs::read_to_string(&args.scene) {
        Ok(t) => t,
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    let mut source: toml::Value = match spanrod::scene::parse_toml(&text) {
        Ok(t) => toml::Value::Table(t),
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    if let Err(e) = apply_sets(&mut source, &args.set) {
        return fail(e);
    }
    let base = match Scene::from_value(source) {
        Ok(s) => s,
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    let mut names: Vec<String> = sweep::output_names(&base)
        .iter()
        .map(|n| n.to_string())
        .collect();
    let plotted = args.output.clone().unwrap_or_else(|| {
        if base.is_pipe() {
            "mises_p0".to_string()
        } else {
            "moment_p0".to_string()
        }
    });
    // `NAME@S`: a node quantity at an arc length, a column of its own.
    let probe = if plotted.contains('@') {
        match sweep::Probe::parse(&plotted, base.rod.length()) {
            Ok(p) => Some(p),
            Err(e) => return fail(format!("--output {e}")),
        }
    } else {
        None
    };
    if let Some(p) = &probe {
        names.push(p.name.clone());
    }
    // `stiffness:ROW:COLUMN`: an entry of the end stiffness, a column of its own.
    let entry = if plotted.starts_with(sweep::StiffnessEntry::PREFIX) {
        match sweep::StiffnessEntry::parse(&plotted, &base) {
            Ok(e) => Some(e),
            Err(e) => return fail(format!("--output {e}")),
        }
    } else {
        None
    };
    if let Some(e) = &entry {
        names.push(e.name.clone());
    }
    let Some(column) = names.iter().position(|n| *n == plotted) else {
        return fail(format!(
            "--output {plotted}: not an output of this scene (expected one of {}, or NAME@S: a node quantity ({}) at s m, or stiffness:ROW:COLUMN: an entry of the end stiffness)",
            names.join(", "),
            sweep::Quantity::ALL.map(|(_, n, _)| n).join(", ")
        ));
    };
    let scenes = match &cases {
        Some(c) => c.scenes(&base.source),
        None => sweep::scenes(&base.source, &vary),
    };
    let mut scenes = match scenes {
        Ok(s) => s,
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    if let Some(p) = &probe {
        for (scene, _) in &mut scenes {
            scene.probes = vec![p.clone()];
        }
    }
    if let Some(e) = &entry {
        for (scene, _) in &mut scenes {
            scene.stiffness_entries = vec![e.clone()];
        }
    }
    let threads = args.threads.unwrap_or_else(|| {
        std::thread::available_parallelism()
            .map(|n| n.get())
            .unwrap_or(1)
    });
    let bar = ProgressBar::new(scenes.len() as u64);
    if let Ok(style) =
        ProgressStyle::with_template("{bar:40} {pos}/{len} points, {elapsed} elapsed, eta {eta}")
    {
        bar.set_style(style);
    }
    let t0 = Instant::now();
    let tick = || bar.inc(1);
    let points = match &cases {
        Some(c) => sweep::run_cases(&scenes, c, args.chain, threads, &tick),
        None => sweep::run(&scenes, &vary, threads, &tick),
    };
    let seconds = t0.elapsed().as_secs_f64();
    bar.finish_and_clear();

    let converged = points.iter().filter(|p| p.converged).count();
    let warm = points.iter().filter(|p| p.converged && p.warm).count();
    let iterations: usize = points.iter().map(|p| p.iterations).sum();
    let keys: Vec<String> = match &cases {
        Some(c) => c.keys.clone(),
        None => vary.iter().map(|v| v.key.clone()).collect(),
    };
    match (&cases, &rows) {
        (Some(c), Some(r)) => outln!(
            "sweep      {} cases (rows {} to {} of --cases{}; keys {}), {} chains of up to {} on {} threads, {:.3} s",
            points.len(),
            r.start + 1,
            r.end,
            shard.map_or(String::new(), |(k, n)| format!(", shard {k}/{n}")),
            c.keys.join(", "),
            points.len().div_ceil(args.chain),
            args.chain,
            threads,
            seconds
        ),
        _ => outln!(
            "sweep      {} points ({}), {} chains on {} threads, {:.3} s",
            points.len(),
            vary.iter()
                .map(|v| format!("{} x {}", v.key, v.values.len()))
                .collect::<Vec<_>>()
                .join(", "),
            sweep::chains(
                vary[0].values.len(),
                vary.get(1).map_or(1, |v| v.values.len()),
                threads
            )
            .len(),
            threads,
            seconds
        ),
    }
    outln!(
        "converged  {converged} of {} ({warm} by warm start, {} by the full strategy); {iterations} Newton iterations in all",
        points.len(),
        converged - warm
    );
    let finite = points
        .iter()
        .filter(|p| p.converged && p.outputs[column].is_finite());
    let min = finite
        .clone()
        .min_by(|a, b| a.outputs[column].total_cmp(&b.outputs[column]));
    let max = finite.max_by(|a, b| a.outputs[column].total_cmp(&b.outputs[column]));
    let (scale, unit) = match (&probe, sweep::output_unit(&plotted)) {
        (Some(p), _) => (1.0, p.quantity.unit()),
        (None, _) if let Some(e) = &entry => (1.0, e.unit()),
        (None, "Pa") => (1e-6, "MPa"),
        (None, unit) => (1.0, unit),
    };
    for (what, p) in [("min", min), ("max", max)] {
        if let Some(p) = p {
            outln!(
                "{what:<10} {plotted} = {:.4} {unit} at {}",
                p.outputs[column] * scale,
                point_name(&keys, p)
            );
        }
    }

    let mut files: Vec<(PathBuf, String)> = vec![];
    if let Some(path) = &args.csv {
        let mut s = String::new();
        let mut head: Vec<String> = keys.clone();
        head.push("converged".into());
        head.extend(names.iter().map(|n| n.to_string()));
        head.extend([
            "iterations".into(),
            "warm".into(),
            "stability".into(),
            "unstable_directions".into(),
        ]);
        // Shards after the first continue the first's table.
        if shard.is_none_or(|(k, _)| k == 1) {
            let _ = writeln!(s, "{}", head.join(","));
        }
        for p in &points {
            let mut row: Vec<String> = p.values.iter().map(|v| v.to_string()).collect();
            row.push(p.converged.to_string());
            row.extend(p.outputs.iter().map(|v| format!("{v:e}")));
            row.push(p.iterations.to_string());
            row.push(p.warm.to_string());
            row.push(p.stability.map_or("", |s| s.name()).to_string());
            row.push(
                p.stability
                    .and_then(|s| s.unstable_directions())
                    .map_or(String::new(), |d| d.to_string()),
            );
            let _ = writeln!(s, "{}", row.join(","));
        }
        files.push((path.clone(), s));
    }
    let mut picture = None;
    if let (Some(path), Some(format)) = (&args.plot, plot_format) {
        let z_desc = format!("{plotted} ({unit})");
        let title = format!(
            "{}: {plotted}",
            args.scene
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_default()
        );
        let value = |p: &sweep::Point| {
            if p.converged {
                p.outputs[column] * scale
            } else {
                f64::NAN
            }
        };
        let rendered = if vary.len() == 1 {
            let pts: Vec<(f64, f64)> = points.iter().map(|p| (p.values[0], value(p))).collect();
            spanrod_cli::plot::sweep_line(&title, &axis_label(&vary[0].key), &z_desc, &pts, format)
        } else {
            let (n0, n1) = (vary[0].values.len(), vary[1].values.len());
            let z: Vec<Vec<f64>> = (0..n1)
                .map(|j| (0..n0).map(|i| value(&points[j * n0 + i])).collect())
                .collect();
            spanrod_cli::plot::sweep_heat(
                &title,
                &axis_label(&vary[0].key),
                &axis_label(&vary[1].key),
                &vary[0].values,
                &vary[1].values,
                &z,
                &z_desc,
                format,
            )
        };
        match rendered {
            Ok(p) => picture = Some((path, p)),
            Err(e) => return fail(e),
        }
    }
    let mut batch = spanrod_cli::batch::Batch::new();
    for (path, body) in &files {
        if let Err(e) = batch.bytes(path, body.as_bytes()) {
            return fail(e);
        }
    }
    if let Some((path, picture)) = &picture
        && let Err(e) = batch.picture(path, picture)
    {
        return fail(e);
    }
    match batch.commit() {
        Ok(written) => {
            for path in &written {
                outln!("wrote      {}", path.display());
            }
        }
        Err(e) => return fail(e),
    }
    if converged < points.len() {
        // The files above are complete (failed points are rows with converged =
        // false and NaN outputs), but a sweep with failed points is not a
        // success: a script must not mistake a partial grid for a whole one.
        for p in points.iter().filter(|p| !p.converged) {
            errln!(
                "spanrod sweep: failed at {}: {}",
                point_name(&keys, p),
                p.error.as_deref().unwrap_or("no result")
            );
        }
        errln!(
            "spanrod sweep: {} of {} points did not converge (rows with converged = false); exit status {}",
            points.len() - converged,
            points.len(),
            NOT_CONVERGED
        );
        return ExitCode::from(NOT_CONVERGED);
    }
    ExitCode::SUCCESS
}

/// A plot axis label for a varied scene key: the key and, where its last name
/// has one, its unit (docs/scene.md), e.g. `ends.p0.position.0 (m)`.
fn axis_label(key: &str) -> String {
    let name = key
        .rsplit('.')
        .find(|part| part.parse::<usize>().is_err())
        .unwrap_or(key);
    let unit = match name {
        "position" | "length" | "element_length" | "end_element_length" | "water_depth"
        | "wave_height" | "diameter" | "outer_diameter" | "inner_diameter" | "still_water_z"
        | "internal_level_z" | "s" => "m",
        "direction" | "phase" => "deg",
        "rotation" | "roll" => "rad",
        "force" => "N",
        "moment" | "torque" => "N m",
        "wave_period" => "s",
        "current_surface" | "current_mudline" | "speed" => "m/s",
        "curvature" => "1/m",
        "bending_stiffness"
        | "bending_stiffness_1"
        | "bending_stiffness_2"
        | "torsional_stiffness" => "N m^2",
        "youngs_modulus" | "shear_modulus" | "internal_surface_pressure" => "Pa",
        "density" | "sea_density" | "internal_density" => "kg/m^3",
        "g" => "m/s^2",
        _ => return key.to_string(),
    };
    format!("{key} ({unit})")
}

/// Applies `--set KEY=NUMBER` options to a parsed scene, in order (`spanrod
/// sweep` and `spanrod solve`); the error names the option.
pub fn apply_sets(source: &mut toml::Value, sets: &[String]) -> Result<(), String> {
    for s in sets {
        let parsed = s
            .split_once('=')
            .and_then(|(k, v)| v.trim().parse::<f64>().ok().map(|v| (k, v)));
        let Some((key, value)) = parsed else {
            return Err(format!(
                "--set {s}: expected KEY=NUMBER, e.g. effects.1.direction=30"
            ));
        };
        spanrod::scene::path::set(source, key, value).map_err(|e| format!("--set {s}: {e}"))?;
    }
    Ok(())
}

/// Parses one `--vary`: a range `KEY=START:STOP:STEP` ([`Vary::parse`]) or,
/// when the values have no `:`, a list `KEY=A,B,C` (one value or more, finite,
/// strictly increasing or strictly decreasing, as a grid axis is).
fn parse_vary(text: &str) -> Result<Vary, String> {
    let Some((key, list)) = text.split_once('=').filter(|(_, v)| !v.contains(':')) else {
        return Vary::parse(text);
    };
    let rule = "expected KEY=START:STOP:STEP or KEY=A,B,C, e.g. effects.1.direction=0,15,45";
    if key.is_empty() {
        return Err(format!("--vary {text}: {rule}"));
    }
    let mut values = vec![];
    for p in list.split(',') {
        let v = p
            .trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("--vary {text}: \"{p}\" is not a finite number ({rule})"))?;
        values.push(v);
    }
    if values.len() > 100_000 {
        return Err(format!(
            "--vary {text}: {} values; at most 100000",
            values.len()
        ));
    }
    let rising = values.windows(2).all(|w| w[0] < w[1]);
    let falling = values.windows(2).all(|w| w[0] > w[1]);
    if !rising && !falling {
        return Err(format!(
            "--vary {text}: the values must be strictly increasing or strictly decreasing (a grid axis)"
        ));
    }
    Ok(Vary {
        key: key.to_string(),
        values,
    })
}

/// The picture format of `--plot PATH`, by its extension.
fn plot_format(path: &std::path::Path) -> Result<Format, String> {
    Format::of_path(path).ok_or_else(|| {
        format!(
            "--plot {}: the extension must be .png or .svg (the plot format follows it)",
            path.display()
        )
    })
}

/// Exit status when every file was written but some points did not converge
/// (1 is an input or I/O error, with nothing written).
pub const NOT_CONVERGED: u8 = 3;

/// Parses `--shard K/N`: whole numbers, 1 <= K <= N.
fn parse_shard(text: &str) -> Result<(usize, usize), String> {
    let parsed = text.split_once('/').and_then(|(k, n)| {
        Some((
            k.trim().parse::<usize>().ok()?,
            n.trim().parse::<usize>().ok()?,
        ))
    });
    match parsed {
        Some((k, n)) if k >= 1 && k <= n => Ok((k, n)),
        _ => Err(format!(
            "--shard {text}: expected K/N with whole numbers 1 <= K <= N, e.g. 2/8"
        )),
    }
}

/// `KEY = VALUE, KEY = VALUE` of a point.
fn point_name(keys: &[String], p: &sweep::Point) -> String {
    keys.iter()
        .zip(&p.values)
        .map(|(k, x)| format!("{k} = {x}"))
        .collect::<Vec<_>>()
        .join(", ")
}
