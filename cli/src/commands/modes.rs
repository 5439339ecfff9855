//! `spanrod modes SCENE --mass-per-length M`: the lowest natural frequencies
//! and mode shapes about the scene's static equilibrium
//! ([`rodcore::modes`], `docs/solver.md`, "Natural frequencies"), a summary,
//! and the JSON. The inertia per length is given on the command line, the
//! same along the rod. The output path is checked before the solve and
//! written last, through a temporary file: an error leaves no output behind.

use super::targets::{self, Target};
use rodcore::modes::Inertia;
use rodcore::newton::Options;
use spanrod::scene::Scene;
use spanrod_cli::batch::Batch;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML, docs/scene.md).
    scene: PathBuf,
    /// Mass per length of the rod and its contents (kg/m).
    #[arg(long, allow_hyphen_values = true)]
    mass_per_length: f64,
    /// Added mass per length of the surrounding water, normal to the
    /// tangent (kg/m): (C_M - 1) rho_w pi D^2 / 4 for a submerged cylinder.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    added_mass_per_length: f64,
    /// Rotary inertia per length about d1, d2, d3 (kg m), as I1,I2,J.
    #[arg(long, value_delimiter = ',', num_args = 3)]
    rotary_per_length: Option<Vec<f64>>,
    /// How many of the lowest modes.
    #[arg(long, default_value_t = 6)]
    count: usize,
    /// The frequencies and mode shapes as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
}

fn fail(msg: impl std::fmt::Display) -> ExitCode {
    errln!("spanrod modes: {msg}");
    ExitCode::FAILURE
}

pub fn run(args: &Args) -> ExitCode {
    let mut targets = vec![];
    if let Some(p) = &args.json {
        targets.push(Target::file("--json", p));
    }
    if let Err(e) = targets::check(Some(&args.scene), &targets) {
        return fail(e);
    }
    let text = match std::fs::read_to_string(&args.scene) {
        Ok(t) => t,
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    let scene = match Scene::from_toml_str(&text) {
        Ok(s) => s,
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    let rotary = args.rotary_per_length.as_deref().unwrap_or(&[0.0; 3]);
    let inertia = Inertia {
        mass_per_length: args.mass_per_length,
        added_mass_per_length: args.added_mass_per_length,
        rotary_per_length: [rotary[0], rotary[1], rotary[2]],
    };
    let solved = match scene.solve(Options::default()) {
        Ok(s) => s,
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    let modes = match solved
        .solution
        .modes(&spanrod::kernels::Generated, inertia, args.count)
    {
        Ok(m) => m,
        Err(e) => return fail(format!("{}: {e}", args.scene.display())),
    };
    if !modes.converged {
        return fail(format!(
            "{}: the subspace iteration did not settle within {} iterations (relative change {:e}): the frequencies are not reported",
            args.scene.display(),
            modes.iterations,
            rodcore::modes::TOLERANCE
        ));
    }
    let mut batch = Batch::new();
    if let Some(p) = &args.json {
        let nodes = solved.solution.nodes();
        let doc = serde_json::json!({
            "units": "SI: Hz, m, rad, kg/m, kg m; shapes scaled to a largest displacement of 1",
            "stability": solved.solution.report.stability.name(),
            "modes": modes.modes.iter().map(|m| serde_json::json!({
                "frequency": m.frequency,
                "nodes": nodes.iter().zip(&m.displacement).zip(&m.rotation).map(|((n, d), r)| {
                    serde_json::json!({ "s": n.s, "displacement": d, "rotation": r })
                }).collect::<Vec<_>>(),
            })).collect::<Vec<_>>(),
            "skipped": modes.complex,
            "iterations": modes.iterations,
        });
        let mut body = serde_json::to_string_pretty(&doc).unwrap_or_default();
        body.push('\n');
        if let Err(e) = batch.bytes(p, body.as_bytes()) {
            return fail(e);
        }
    }
    let written = match batch.commit() {
        Ok(w) => w,
        Err(e) => return fail(e),
    };
    outln!("scene      {}", args.scene.display());
    outln!(
        "about      the static equilibrium ({}), mass {} kg/m, added mass {} kg/m, rotary {:?} kg m",
        solved.solution.report.stability.name(),
        inertia.mass_per_length,
        inertia.added_mass_per_length,
        inertia.rotary_per_length
    );
    for (i, m) in modes.modes.iter().enumerate() {
        outln!("mode       {:>2}  {:.9e} Hz", i + 1, m.frequency);
    }
    if modes.complex > 0 {
        outln!(
            "skipped    {} Ritz values with an imaginary part or of the wrong sign (not real modes: loads that are not conservative, or an unstable direction)",
            modes.complex
        );
    }
    for p in written {
        outln!("wrote      {}", p.display());
    }
    ExitCode::SUCCESS
}
