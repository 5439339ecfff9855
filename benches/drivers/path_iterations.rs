//! Newton iterations and load steps of the 3D baseline suite
//! (`benches/baseline/scenes/`, each scene as committed) and of the planar
//! cantilever (`spanrod bench`'s, hermite6 on 6 elements, tip force 5 N),
//! each solved twice from the same start: as `spanrod solve` does (the
//! start strategy and the load path, `Options::default()`) and by plain
//! Newton at full load (`rodcore::solution::direct()`), the what-if that
//! issue #25's iteration goal compares against. Counts, not times.
//!
//! `cargo run --release --example path_iterations`

use rodcore::model::Model;
use rodcore::newton::Options;
use rodcore::scheme::Scheme;
use spanrod::kernels::Generated;
use spanrod::scene::Scene;
use spanrod_cli::bench::scenes;

fn run(name: &str, model: Model) {
    let line = |label: &str, options: Options| match rodcore::solution::solve(
        model.clone(),
        &Generated,
        options,
    ) {
        Ok(s) => {
            let r = &s.report;
            let located = r.sign_changes.iter().filter(|c| c.located).count();
            println!(
                "{name:<13} {label:<12} {:>4} iterations {:>3} load steps {:>3} rejected  {} critical points ({} located)",
                r.iterations_all_starts(),
                r.path.len(),
                r.rejected_steps,
                r.sign_changes.len(),
                located
            );
        }
        Err(e) => println!("{name:<13} {label:<12} failed: {e}"),
    };
    line("load path", Options::default());
    line("plain Newton", rodcore::solution::direct());
}

fn main() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/benches/baseline/scenes");
    for name in ["cantilever3d", "helix", "bend45", "curved", "riser"] {
        let path = format!("{dir}/{name}.toml");
        let text =
            std::fs::read_to_string(&path).expect("the baseline scenes are in the repository");
        let model = Scene::from_toml_str(&text)
            .and_then(|s| s.model())
            .expect("a baseline scene builds its model");
        run(name, model);
    }
    let planar =
        scenes::cantilever_scheme(6, 5.0, Scheme::Hermite6).expect("the planar cantilever");
    run("cantilever2d", planar.model);
}
