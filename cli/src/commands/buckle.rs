//! `spanrod buckle SCENE`: the critical multipliers of a scene's loads and
//! their modes ([`spanrod::buckle`]), a summary, and the JSON. The output
//! path is checked before the analysis and written last, through a
//! temporary file ([`Batch`]): an error leaves no output behind.

use super::targets::{self, Target};
use rodcore::newton::Options;
use spanrod::scene::Scene;
use spanrod_cli::batch::Batch;
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// The scene file (TOML, docs/scene.md).
    scene: PathBuf,
    /// The critical loads and modes as JSON.
    #[arg(long)]
    json: Option<PathBuf>,
    /// The largest multiplier of the scene's loads searched (positive).
    #[arg(long, default_value_t = 10.0)]
    up_to: f64,
    /// How many of the lowest located critical points get their mode.
    #[arg(long, default_value_t = 3)]
    modes: usize,
}

fn fail(msg: impl std::fmt::Display) -> ExitCode {
    errln!("spanrod buckle: {msg}");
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
    if !(args.up_to.is_finite() && args.up_to > 0.0) {
        return fail(format!(
            "--up-to {}: the largest multiplier searched must be finite and positive",
            args.up_to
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
    let b =
        match spanrod::buckle::critical_loads(&scene, args.up_to, args.modes, Options::default()) {
            Ok(b) => b,
            Err(e) => return fail(format!("{}: {e}", args.scene.display())),
        };
    let mut batch = Batch::new();
    if let Some(p) = &args.json
        && let Err(e) = batch.bytes(p, spanrod::buckle::render_json(&b).as_bytes())
    {
        return fail(e);
    }
    let written = match batch.commit() {
        Ok(w) => w,
        Err(e) => return fail(e),
    };
    outln!("scene      {}", args.scene.display());
    outln!(
        "searched   the scene's loads times 0 to {} along the load path, kept to the branch followed from the start ({} Newton iterations, {:.4} s)",
        b.up_to,
        b.report.iterations.len(),
        b.seconds
    );
    if b.critical_loads.is_empty() {
        outln!("critical   none up to {} times the scene's loads", b.up_to);
    }
    for (i, c) in b.critical_loads.iter().enumerate() {
        outln!(
            "critical   {:>2}  multiplier {:.9e}  {:<20} {}{}",
            i + 1,
            c.multiplier,
            c.kind.name(),
            if c.located {
                format!("located in [{:.9e}, {:.9e}]", c.bracket[0], c.bracket[1])
            } else {
                format!(
                    "between {:.6e} and {:.6e} (not located)",
                    c.bracket[0], c.bracket[1]
                )
            },
            if c.mode.is_some() {
                ", mode in the JSON"
            } else {
                ""
            }
        );
    }
    for p in written {
        outln!("wrote      {}", p.display());
    }
    ExitCode::SUCCESS
}
