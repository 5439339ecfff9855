//! `spanrod solve SCENE`: a summary table, and per-node results as JSON, CSV,
//! VTK and plots (each as SVG and PNG). Everything is rendered before anything is written, and
//! every file goes through a temporary file and a rename: an error leaves no
//! output behind.

use rodcore::newton::Options;
use spanrod::kernels::Generated;
use spanrod::output::{self, table::Results};
use spanrod::scene::Scene;
use spanrod_cli::plot::picture::Picture;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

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
    /// moments, stress); created if missing.
    #[arg(long)]
    plots: Option<PathBuf>,
    /// Threads of one solve, 1 or 2: with 2, meshes of at least 256 elements
    /// are eliminated from both ends at once, one half on each thread
    /// (`benches/README.md`). The default, 1, suits a machine whose CPUs are
    /// busy with other work.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=2))]
    threads: u8,
}

fn fail(msg: impl std::fmt::Display) -> ExitCode {
    eprintln!("spanrod solve: {msg}");
    ExitCode::FAILURE
}

fn v3(v: [f64; 3]) -> String {
    format!("[{:>12.5e}, {:>12.5e}, {:>12.5e}]", v[0], v[1], v[2])
}

pub fn run(args: &Args) -> ExitCode {
    // A plot directory that cannot be one fails before the solve.
    if let Some(dir) = &args.plots
        && dir.exists()
        && !dir.is_dir()
    {
        return fail(format!(
            "--plots {}: exists and is not a directory",
            dir.display()
        ));
    }
    let text = match std::fs::read_to_string(&args.scene) {
        Ok(t) => t,
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    let scene = match Scene::from_toml_str(&text) {
        Ok(s) => s,
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    let model = match scene.model() {
        Ok(m) => m,
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    let t0 = Instant::now();
    let options = match Options::default().with_threads(usize::from(args.threads)) {
        Ok(o) => scene.solver.apply(o),
        Err(e) => return fail(format!("--threads: {e}")),
    };
    let solution = match rodcore::solution::solve(model, &Generated, options) {
        Ok(s) => s,
        Err(e) => {
            let history = e.report().map(|r| r.history()).unwrap_or_default();
            return fail(format!(
                "{}: {e}\nresidual history (scaled):\n{history}",
                args.scene.display()
            ));
        }
    };
    let seconds = t0.elapsed().as_secs_f64();
    let nodes = solution.nodes();
    let stresses = scene.stresses(&nodes);
    let results = Results {
        nodes: &nodes,
        stresses: stresses.as_deref(),
        report: &solution.report,
        seconds,
        ends: solution.end_values(),
        pressures: scene.fluids.is_some(),
        tolerance: scene.solver.tolerance,
        load_path_scheme: solution
            .predictor
            .as_ref()
            .map_or(scene.scheme, |p| p.scheme)
            .name(),
        correction_iterations: solution
            .predictor
            .as_ref()
            .map(|p| p.correction.iterations.len()),
    };
    // Render everything first.
    let title = args
        .scene
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut files: Vec<(PathBuf, String)> = vec![];
    let mut pictures: Vec<(PathBuf, Picture)> = vec![];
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
                if let Err(e) = std::fs::create_dir_all(dir) {
                    return fail(format!("--plots {}: {e}", dir.display()));
                }
                for (name, picture) in plots {
                    pictures.push((dir.join(name), picture));
                }
            }
            Err(e) => return fail(e),
        }
    }

    let r = &solution.report;
    println!("scene      {}", args.scene.display());
    let joints = scene.rod.joint_slots().len();
    println!(
        "rod        {} elements{}, L = {} m, scheme {}, effects: {}",
        scene.rod.elements() - joints,
        match joints {
            0 => String::new(),
            1 => " and 1 joint (a change of section)".to_string(),
            j => format!(" and {j} joints (changes of section)"),
        },
        scene.rod.length(),
        scene.scheme,
        if scene.effects.is_empty() {
            "none".to_string()
        } else {
            model_effects(&scene)
        }
    );
    println!(
        "converged  yes: {} Newton iterations over {} load steps ({} rejected), scaled residual {:.3e} (tolerance {:.0e}), {:.4} s",
        r.iterations.len(),
        r.path.len(),
        r.rejected_steps,
        r.residual,
        scene.solver.tolerance,
        seconds
    );
    if let Some(p) = &solution.predictor {
        println!(
            "load path  followed with {} elements on the same nodes ({} iterations), then {} Newton iterations of {} at full load; critical points below are the {} path's",
            p.scheme,
            p.path.iterations.len(),
            p.correction.iterations.len(),
            scene.scheme,
            p.scheme
        );
    }
    if let Some(k) = r.elimination_threads {
        println!(
            "linear     block-banded LU eliminated from both ends at once, on {k} thread(s) (--threads)"
        );
    }
    if let Some(t) = solution.model.layout().tau_index() {
        println!(
            "gauge      both ends pinned: the roll about the tangent is a gauge, closed by a torque along d3(0) (tau = {:.3e} N m, must vanish) and a roll condition at P0",
            solution.x[t]
        );
    }
    for c in &r.sign_changes {
        let how = match c.crossing {
            rodcore::newton::Crossing::Determinant => "det J changed sign",
            rodcore::newton::Crossing::PairedEigenvalues => {
                "a pair of eigenvalues of J passed through zero"
            }
        };
        println!(
            "warning    {how} between load fractions {:.4} and {:.4}: a fold or bifurcation was crossed, the equilibrium may be unstable",
            c.from_lambda, c.to_lambda
        );
    }
    if r.crossings_relaxed {
        println!(
            "warning    the load path that stops at critical points did not reach full load; this one steps across them and may have left the branch a slowly loaded rod follows"
        );
    }
    if let Some(sea) = &scene.sea {
        let fluids = scene.fluids.unwrap_or_default();
        let d = scene.sections[0].pipe().map_or(0.0, |p| p.outer_diameter);
        let d = sea.diameter.unwrap_or(d);
        let p0 = scene.ends.p0.position;
        let hydro = sea.hydro(&fluids, d, [p0[0], p0[1]]);
        println!(
            "sea        depth {} m, current {} -> {} m/s{}, waves H = {} m, T = {} s, k = {:.5} 1/m (wavelength {:.2} m), beta = {} deg, phase offset {:.1} deg, surface load {:.2} N/m above the phase reference{}",
            sea.water_depth,
            sea.surface_current(),
            sea.mudline_current(),
            match &sea.current_table {
                Some(t) => format!(" (table of {} points)", t.depths().len()),
                None => String::new(),
            },
            sea.wave_height,
            sea.wave_period,
            hydro.wavenumber,
            std::f64::consts::TAU / hydro.wavenumber,
            sea.direction,
            hydro.phase.to_degrees(),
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
    println!("reactions  (loads the supports apply to the rod, inertial axes)");
    println!("           P0 force (N)    {}", v3(e.force[0]));
    println!("           P0 moment (N m) {}", v3(e.moment[0]));
    println!("           PL force (N)    {}", v3(e.force[1]));
    println!("           PL moment (N m) {}", v3(e.moment[1]));
    println!("ends       P0 at {} m", v3(e.position[0]));
    println!("           PL at {} m", v3(e.position[1]));
    if let Some((i, v)) = results.max_mises() {
        println!(
            "stress     max mises {:.3} MPa at s = {:.3} m (Eq. 39 corrected, true wall tension); at P0 {:.3} MPa",
            v / 1e6,
            nodes[i].s,
            stresses.as_ref().map(|s| s[0].mises).unwrap_or(f64::NAN) / 1e6
        );
        if results.pressures
            && let Some((j, t)) = results.max_mises_triaxial()
        {
            println!(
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
        println!(
            "moment     max |m| {:.5e} N m at s = {:.3} m (no pipe section: no stresses)",
            m, nodes[i].s
        );
    }
    for (path, body) in &files {
        if let Err(e) = output::write_atomic(path, body.as_bytes()) {
            return fail(format!("{}: {e}", path.display()));
        }
        println!("wrote      {}", path.display());
    }
    for (path, picture) in &pictures {
        if let Err(e) = picture.write(path) {
            return fail(e);
        }
        println!("wrote      {}", path.display());
    }
    ExitCode::SUCCESS
}

fn model_effects(scene: &Scene) -> String {
    use rodcore::effects::Effect as E;
    scene
        .effects
        .iter()
        .map(|e| match e {
            E::Weight { .. } | E::WeightProfile { .. } => "weight",
            E::IntrinsicCurvature { .. } => "intrinsic_curvature",
            E::Extensible { .. } => "extensible",
            E::DistributedMoment { .. } => "distributed_moment",
            E::PointForce { .. } => "point_force",
            E::PointMoment { .. } => "point_moment",
            E::Hydro(_) | E::HydroProfile { .. } => "hydro",
        })
        .collect::<Vec<_>>()
        .join(", ")
}
