//! `spanrod solve SCENE`: a summary table, and per-node results as JSON, CSV,
//! VTK and plots (each as SVG and PNG). The output paths are checked before the
//! solve ([`super::targets`]); everything is rendered before anything is
//! written, and the files go through temporary files renamed together at the
//! end ([`Batch`]): an error leaves no output behind. A solve that
//! fails writes no file either (no JSON of a failure): it prints the reason, a
//! summary of the solver's record and a hint, and the residual history with
//! `--verbose`.

use super::targets::{self, Target};
use indicatif::{ProgressBar, ProgressStyle};
use rodcore::newton::{Options, StopReason};
use spanrod::output;
use spanrod::scene::Scene;
use spanrod_cli::batch::Batch;
use spanrod_cli::plot::picture::{Format, Picture};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML, docs/scene.md).
    scene: PathBuf,
    /// Per-node results as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
    /// Per-node results as CSV.
    #[arg(long)]
    csv: Option<PathBuf>,
    /// The deformed rod as a VTK polyline with point data.
    #[arg(long)]
    vtk: Option<PathBuf>,
    /// A directory for plots, each as SVG and PNG (shape, lateral, forces,
    /// moments, stress, contact); created if missing.
    #[arg(long)]
    plots: Option<PathBuf>,
    /// Threads of one solve, 1 or 2: with 2, meshes of at least 256 elements
    /// are eliminated from both ends at once, one half on each thread
    /// (`benches/README.md`). The default, 1, suits a machine whose CPUs are
    /// busy with other work.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=2))]
    threads: u8,
    /// KEY=VALUE: set a scene number before solving (e.g.
    /// effects.1.direction=30), as `spanrod sweep --set` does; repeatable.
    #[arg(long)]
    set: Vec<String>,
    /// When the solve fails, also print the solver's residual history (one
    /// line per Newton iteration) on stderr.
    #[arg(long)]
    verbose: bool,
}

fn fail(msg: impl std::fmt::Display) -> ExitCode {
    errln!("spanrod solve: {msg}");
    ExitCode::FAILURE
}

fn v3(v: [f64; 3]) -> String {
    format!("[{:>12.5e}, {:>12.5e}, {:>12.5e}]", v[0], v[1], v[2])
}

pub fn run(args: &Args) -> ExitCode {
    // Every output path is checked before the solve.
    let mut targets = vec![];
    for (flag, path) in [
        ("--json", &args.json),
        ("--csv", &args.csv),
        ("--vtk", &args.vtk),
    ] {
        if let Some(p) = path {
            targets.push(Target::file(flag, p));
        }
    }
    if let Some(dir) = &args.plots {
        let names = spanrod_cli::plot::SOLVE_PLOTS
            .iter()
            .flat_map(|stem| Format::ALL.map(|f| format!("{stem}.{}", f.extension())))
            .collect();
        targets.push(Target::dir("--plots", dir, names));
    }
    if let Err(e) = targets::check(Some(&args.scene), &targets) {
        return fail(e);
    }
    let text = match std::fs::read_to_string(&args.scene) {
        Ok(t) => t,
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    let mut source = match spanrod::scene::parse_toml(&text) {
        Ok(t) => toml::Value::Table(t),
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    if let Err(e) = super::sweep::apply_sets(&mut source, &args.set) {
        return fail(e);
    }
    let scene = match Scene::from_value(source) {
        Ok(s) => s,
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    let options = match Options::default().with_threads(usize::from(args.threads)) {
        Ok(o) => o,
        Err(e) => return fail(format!("--threads: {e}")),
    };
    // One updating line on a terminal, nothing on a pipe; cleared before the
    // summary (or the failure) is printed.
    let bar = progress_line();
    let show = |p: &rodcore::newton::Progress| {
        bar.set_message(format!(
            "load fraction {:.4}, {} iterations, scaled residual {:.3e}",
            p.lambda(),
            p.iterations(),
            p.residual()
        ));
    };
    let solved = scene.solve_observed(options, &show);
    bar.finish_and_clear();
    let solved = match solved {
        Ok(s) => s,
        Err(spanrod::Error::Solve(e)) => {
            let mut msg = format!("{}: {e}", args.scene.display());
            if let Some(r) = e.report() {
                msg.push_str(&failure_summary(r, &scene, args.verbose));
                if args.verbose {
                    msg.push_str("\nresidual history (scaled):\n");
                    msg.push_str(&r.history());
                } else {
                    msg.push_str(&format!(
                        "\n  history    --verbose prints the residual history ({} iterations)",
                        r.iterations.len()
                    ));
                }
            }
            return fail(msg);
        }
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    let results = solved.results();
    let (solution, nodes, stresses) = (solved.solution(), &solved.nodes, &solved.stresses);
    let seconds = solved.seconds;
    // Render everything first.
    let title = args
        .scene
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut files: Vec<(PathBuf, String)> = vec![];
    let mut pictures: Vec<(PathBuf, Picture)> = vec![];
    let mut batch = Batch::new();
    if let Some(p) = &args.json {
        files.push((p.clone(), output::json::render(&results)));
    }
    if let Some(p) = &args.csv {
        files.push((p.clone(), output::csv::render(&results)));
    }
    if let Some(p) = &args.vtk {
        files.push((p.clone(), output::vtk::render(&results)));
    }
    if let Some(dir) = &args.plots {
        match spanrod_cli::plot::solve_plots(&results, &title) {
            Ok(plots) => {
                for (name, picture) in plots {
                    pictures.push((dir.join(name), picture));
                }
            }
            Err(e) => return fail(e),
        }
    }
    // Then write all of it; the summary follows, its `wrote` lines last.
    for (path, body) in &files {
        if let Err(e) = batch.bytes(path, body.as_bytes()) {
            return fail(e);
        }
    }
    if let Some(dir) = &args.plots
        && let Err(e) = batch.create_dir_all(dir)
    {
        return fail(format!("--plots {}: {e}", dir.display()));
    }
    for (path, picture) in &pictures {
        if let Err(e) = batch.picture(path, picture) {
            return fail(e);
        }
    }
    let written = match batch.commit() {
        Ok(w) => w,
        Err(e) => return fail(e),
    };

    let r = &solution.report;
    outln!("scene      {}", args.scene.display());
    let joints = scene.rod.joint_slots().len();
    outln!(
        "rod        {} elements{}, L = {} m, scheme {}, effects: {}",
        scene.rod.elements() - joints,
        {
            // A joint between equal sections is at a change of intrinsic
            // curvature (`segments.intrinsic_curvature`).
            let sections_only = scene
                .rod
                .joint_slots()
                .iter()
                .all(|&e| scene.rod.joint_sections(e).is_some_and(|(a, b)| a != b));
            match (joints, sections_only) {
                (0, _) => String::new(),
                (1, true) => " and 1 joint (a change of section)".to_string(),
                (1, false) => " and 1 joint (a change of intrinsic curvature)".to_string(),
                (j, true) => format!(" and {j} joints (changes of section)"),
                (j, false) => {
                    format!(" and {j} joints (changes of section or intrinsic curvature)")
                }
            }
        },
        scene.rod.length(),
        scene.scheme,
        if scene.effects.is_empty() {
            "none".to_string()
        } else {
            model_effects(&scene)
        }
    );
    // Above the tolerance only in a stiff soil's rows, which met it to the
    // rounding of the soil's force (`docs/solver.md`, "Convergence").
    let rounding = if r.residual > scene.solver.tolerance {
        "; the soil's rows to the rounding of its force"
    } else {
        ""
    };
    outln!(
        "converged  yes: {} Newton iterations over {} load steps ({} rejected), scaled residual {:.3e} (tolerance {:.0e}{rounding}), {:.4} s",
        r.iterations.len(),
        r.path.len(),
        r.rejected_steps,
        r.residual,
        scene.solver.tolerance,
        seconds
    );
    // The work of every start tried, when more than the answer's did it.
    if r.starts().len() > 1 {
        outln!(
            "starts     {} tried, {} Newton iterations over {} load steps in all: {}",
            r.starts().len(),
            r.iterations_all_starts(),
            r.load_steps_all_starts(),
            starts_list(r)
        );
    }
    if let Some(p) = &solution.predictor {
        outln!(
            "load path  followed with {} elements on the same nodes ({} iterations), then {} Newton iterations of {} at full load; critical points below are the {} path's",
            p.scheme,
            p.path.iterations.len(),
            p.correction.iterations.len(),
            scene.scheme,
            p.scheme
        );
    }
    if let Some(k) = r.elimination_threads {
        outln!(
            "linear     block-banded LU eliminated from both ends at once, on {k} thread(s) (--threads)"
        );
    }
    if let Some(t) = solution.model.layout().tau_index() {
        outln!(
            "gauge      both ends pinned: the roll about the tangent is a gauge, closed by a torque along d3(0) (tau = {:.3e} N m, must vanish) and a roll condition at P0",
            solution.x[t]
        );
    }
    for c in &results.report.sign_changes {
        let how = match c.crossing {
            rodcore::newton::Crossing::Determinant => "det J changed sign",
            rodcore::newton::Crossing::PairedEigenvalues => {
                "a pair of eigenvalues of J passed through zero"
            }
        };
        let kind = match c.kind {
            rodcore::newton::CriticalKind::Fold { maximum: true } => "a fold (limit point)",
            rodcore::newton::CriticalKind::Fold { maximum: false } => {
                "a fold (limit point, the load falling before it)"
            }
            rodcore::newton::CriticalKind::SimpleBifurcation => "a simple bifurcation",
            rodcore::newton::CriticalKind::RepeatedEigenvalue => {
                "a bifurcation of a repeated eigenvalue (symmetry)"
            }
        };
        outln!(
            "critical   {how} between load fractions {:.9} and {:.9}{}: {kind} on the load path",
            c.from_lambda,
            c.to_lambda,
            if c.located { " (located)" } else { "" }
        );
    }
    for b in &results.report.branch_switches {
        outln!(
            "branch     switched at load fraction {:.9} onto the bifurcated branch ({}), first point at {:.9}; `[solver] branch = \"followed\"` keeps the branch followed from the start",
            b.critical_lambda,
            b.kind.name().replace('_', " "),
            b.to_lambda
        );
    }
    // An unstable answer is a warning (`Results::warnings`); the others are
    // stated as they are.
    match results.report.stability {
        rodcore::newton::Stability::Stable => outln!(
            "stability  stable: no unstable direction (counted along the load path from the unloaded start)"
        ),
        rodcore::newton::Stability::Unstable { .. } => {}
        rodcore::newton::Stability::Undetermined(why) => {
            outln!("stability  undetermined: {why}")
        }
    }
    for w in results.warnings() {
        outln!("warning    {w}");
    }
    if let Some(sea) = &scene.sea {
        let fluids = scene.fluids.unwrap_or_default();
        let d = scene.sections[0].pipe().map_or(0.0, |p| p.outer_diameter);
        let d = sea.diameter.unwrap_or(d);
        let p0 = scene.ends.p0.position;
        let hydro = sea.hydro(&fluids, d, [p0[0], p0[1]]);
        outln!(
            "sea        depth {} m, current {} -> {} m/s{}, {}, surface load {:.2} N/m above the phase reference{}",
            sea.water_depth,
            sea.surface_current(),
            sea.mudline_current(),
            match &sea.current_table {
                Some(t) => format!(" (table of {} points)", t.depths().len()),
                None => String::new(),
            },
            // Without waves the period and wavenumber are defaults that load
            // nothing: not stated as if they were a sea state.
            if sea.wave_height == 0.0 {
                "no waves".to_string()
            } else {
                format!(
                    "waves H = {} m, T = {} s, k = {:.5} 1/m (wavelength {:.2} m), beta = {} deg, phase offset {:.1} deg",
                    sea.wave_height,
                    sea.wave_period,
                    hydro.wavenumber,
                    std::f64::consts::TAU / hydro.wavenumber,
                    sea.direction,
                    hydro.phase.to_degrees()
                )
            },
            sea.surface_load(&fluids, d, {
                let b = hydro.wave_direction;
                let r = if sea.phase_at_top {
                    [p0[0], p0[1]]
                } else {
                    [0.0; 2]
                };
                hydro.phase + hydro.wavenumber * (b[0] * r[0] + b[1] * r[1])
            }),
            match sea.superposition {
                rodcore::effects::Superposition::SummedVelocity => "",
                rodcore::effects::Superposition::SeparateLoads =>
                    ", current and wave loads superposed as in the paper's Eq. 37",
            }
        );
    }
    let e = results.ends;
    outln!("reactions  (loads the supports apply to the rod, inertial axes)");
    outln!("           P0 force (N)    {}", v3(e.force[0]));
    outln!("           P0 moment (N m) {}", v3(e.moment[0]));
    outln!("           PL force (N)    {}", v3(e.force[1]));
    outln!("           PL moment (N m) {}", v3(e.moment[1]));
    outln!("ends       P0 at {} m", v3(e.position[0]));
    outln!("           PL at {} m", v3(e.position[1]));
    if let Some((i, v)) = results.max_mises() {
        outln!(
            "stress     max mises {:.3} MPa at s = {:.3} m (Eq. 39 corrected, true wall tension); at P0 {:.3} MPa",
            v / 1e6,
            nodes[i].s,
            stresses.as_ref().map(|s| s[0].mises).unwrap_or(f64::NAN) / 1e6
        );
        if results.pressures
            && let Some((j, t)) = results.max_mises_triaxial()
        {
            outln!(
                "           max mises_triaxial {:.3} MPa at s = {:.3} m (Lame hoop and radial stresses)",
                t / 1e6,
                nodes[j].s
            );
        }
    } else {
        let (i, m) = nodes
            .iter()
            .enumerate()
            .map(|(i, n)| (i, output::table::norm(n.moment)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap_or((0, 0.0));
        outln!(
            "moment     max |m| {:.5e} N m at s = {:.3} m (no pipe section: no stresses)",
            m,
            nodes[i].s
        );
    }
    if let Some(w) = results.wellbore {
        // The contact summary's laid length and touchdowns are seabed terms;
        // for a string in a hole the torque and drag are what is asked.
        let motion = w.motion.map_or("no friction", |m| m.name());
        outln!(
            "wellbore   hook load {:.5e} N, surface torque {:.5e} N m, total side force {:.5e} N ({motion})",
            w.hook_load,
            w.surface_torque,
            w.total_side_force
        );
    } else if let Some(c) = results.contact {
        let touchdown: Vec<String> = c.touchdown.iter().map(|(s, _)| format!("{s:.3}")).collect();
        outln!(
            "seabed     laid length {:.3} m, touchdown at s = [{}] m, total contact force {:.5e} N",
            c.laid_length,
            touchdown.join(", "),
            c.total()
        );
    }
    for path in &written {
        outln!("wrote      {}", path.display());
    }
    ExitCode::SUCCESS
}

/// A spinner line on stderr when it is a terminal; hidden otherwise, so that
/// nothing of it reaches a pipe or a file.
fn progress_line() -> ProgressBar {
    if !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new_spinner();
    if let Ok(style) = ProgressStyle::with_template("{spinner} {msg}, {elapsed} elapsed") {
        bar.set_style(style);
    }
    bar.enable_steady_tick(std::time::Duration::from_millis(200));
    bar
}

/// Each start tried, with its outcome and iterations, on one line.
fn starts_list(r: &rodcore::newton::SolveReport) -> String {
    r.starts()
        .iter()
        .map(|a| match a.error() {
            None => format!("{} converged ({} iterations)", a.start(), a.iterations()),
            Some(_) => format!(
                "{} failed after reaching load fraction {:.4} ({} iterations)",
                a.start(),
                a.reached(),
                a.iterations()
            ),
        })
        .collect::<Vec<_>>()
        .join("; ")
}

/// The lines after a failed solve's reason: what the solver got through
/// (every start's error too when `verbose`), and where to look.
fn failure_summary(r: &rodcore::newton::SolveReport, scene: &Scene, verbose: bool) -> String {
    let reached = r.path.last().copied().unwrap_or(0.0);
    let mut s = format!(
        "\n  solver     {} Newton iterations; load steps: {} converged, {} rejected; the last converged load fraction {:.4}; final scaled residual {:.3e} (tolerance {:.0e})",
        r.iterations.len(),
        r.path.len(),
        r.rejected_steps,
        reached,
        r.residual,
        scene.solver.tolerance
    );
    // Every start on one line (the summary stays short); each one's error
    // with --verbose.
    if !r.starts().is_empty() {
        s.push_str(&format!(
            "\n  starts     {} tried, {} Newton iterations over {} load steps in all; the reason above is the start that got furthest, the homotopy aside: {}",
            r.starts().len(),
            r.iterations_all_starts(),
            r.load_steps_all_starts(),
            starts_list(r)
        ));
        if verbose {
            for a in r.starts() {
                s.push_str(&format!(
                    "\n    {:<16} {} iterations, reached {:.4}: {}",
                    a.start(),
                    a.iterations(),
                    a.reached(),
                    a.error().unwrap_or("converged")
                ));
            }
        }
    }
    // A modulus typed in GPa or MPa is the likeliest slip of units.
    let soft = scene
        .sections
        .iter()
        .filter_map(|sec| sec.pipe())
        .map(|p| p.youngs_modulus)
        .fold(f64::INFINITY, f64::min);
    if soft < 1e6 {
        s.push_str(&format!(
            "\n  hint       a youngs_modulus of {} Pa is softer than rubber: units are SI, Pa (steel is 2.07e11, not 207 or 207000)",
            spanrod::scene::error::show(soft)
        ));
    }
    // A rotational spring acts on a rotation-vector component, which never
    // exceeds π in size: the moment it can hold is bounded, and a load path
    // that needs more stops short of full load.
    for (end, spec) in [("p0", &scene.ends.p0), ("pl", &scene.ends.pl)] {
        for (d, c) in spec.conditions.iter().enumerate().skip(3) {
            if let rodcore::ends::Condition::Spring { stiffness, rest } = c {
                let direction = rodcore::ends::Direction::ALL[d];
                s.push_str(&format!(
                    "\n  hint       the rotational spring at ends.{end}.{direction} (k = {} N m/rad) acts on a rotation-vector component, which lies within [-pi, pi] rad: it holds at most k (pi + |rest|) = {:.4} N m; a load that needs more of it has no equilibrium",
                    spanrod::scene::error::show(*stiffness),
                    stiffness * (std::f64::consts::PI + rest.abs())
                ));
            }
        }
    }
    // A path that folds back or creeps can be the mesh's: a coarse mesh has
    // equilibria of its own near large bending, which a finer one does not
    // (two clamped ends 0.96 L apart on 10 elements creep; on 20 they solve).
    let elements = scene.rod.elements();
    if matches!(r.stop, StopReason::TurnedBack | StopReason::StepLimit) && elements < 50 {
        s.push_str(&format!(
            "\n  hint       a load path that turns back or creeps on a coarse mesh may reach full load on a finer one: the rod has {elements} elements, try {}",
            2 * elements
        ));
    }
    s.push_str(&format!(
        "\n  hint       check the units (SI: m, N, N m, Pa, kg/m^3) and the loads against the stiffness: {}",
        load_ratios(scene)
    ));
    s
}

/// The dimensionless loads of a scene against its softest bending stiffness
/// `EI`: `w L^3 / EI` for the largest weight or distributed load `w` (N/m) and
/// `F L^2 / EI` for the largest end or point force `F` (N). Well above 1e3 a
/// rod bends far beyond small deflection and the load path needs many steps;
/// far above that, a unit is likely wrong.
fn load_ratios(scene: &Scene) -> String {
    use rodcore::effects::Effect as E;
    use rodcore::ends::Condition;
    let rod = &scene.rod;
    let l = rod.length();
    let ei = (0..rod.elements())
        .filter(|&e| !rod.is_joint(e))
        .map(|e| {
            let s = rod.section(e);
            s.a.min(s.b)
        })
        .fold(f64::INFINITY, f64::min);
    let norm = |v: [f64; 3]| output::table::norm(v);
    let mut w: f64 = 0.0;
    let mut f: f64 = 0.0;
    for e in &scene.effects {
        match e {
            E::Weight { per_length } => w = w.max(norm(*per_length)),
            E::WeightProfile { per_length } => {
                w = per_length.iter().map(|p| norm(*p)).fold(w, f64::max)
            }
            E::PointForce { force, .. } => f = f.max(norm(*force)),
            _ => {}
        }
    }
    for end in [&scene.ends.p0, &scene.ends.pl] {
        for c in &end.conditions[..3] {
            if let Condition::Load { value, .. } = c {
                f = f.max(value.abs());
            }
        }
    }
    let mut parts = vec![format!("EI = {ei:.3e} N m^2")];
    if w > 0.0 {
        parts.push(format!("w L^3 / EI = {:.3e}", w * l.powi(3) / ei));
    }
    if f > 0.0 {
        parts.push(format!("F L^2 / EI = {:.3e}", f * l * l / ei));
    }
    format!(
        "{} (dimensionless loads well above 1e3 bend a rod far and need many load steps; far above, a unit may be wrong)",
        parts.join(", ")
    )
}

fn model_effects(scene: &Scene) -> String {
    let kinds: Vec<&str> = scene.effects.iter().map(|e| e.kind()).collect();
    kinds.join(", ")
}
