//! A sweep through the library: the riser of `examples/riser_current.toml`
//! under surface currents from 0.2 to 1.6 m/s, each point solved by the live
//! solver from the previous point's state (one analysed pattern for all),
//! then checked against a cold solve of the same scene.
//!
//! The live solver takes each point's model through `Newton::set_model`,
//! which derives every cached value again and refuses a model of another
//! structure; it is the only way to change a live solver's values.
//!
//! `cargo run --release --example sweep_current`

use spanrod::kernels::Generated;
use spanrod::scene::{Scene, path};
use spanrod::{Newton, Options, Strategy, System};

fn main() -> Result<(), spanrod::Error> {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/riser_current.toml");
    let text = std::fs::read_to_string(file).expect("the example scene is in the repository");
    let base: toml::Value = toml::from_str(&text).expect("valid TOML");
    let scene_at = |speed: f64| -> Result<Scene, spanrod::Error> {
        let mut value = base.clone();
        path::set(&mut value, "effects.1.current_surface", speed)?;
        Ok(Scene::from_value(value)?)
    };

    // The first point solved cold, along the load path.
    let first = scene_at(0.2)?.model()?;
    let mut x = spanrod::solve(first.clone())?.x;
    // The live solver: plain Newton at full load from the previous state.
    let mut system = System::new(first, &Generated);
    let direct = Options::default().with_strategy(Strategy::Direct);
    let mut newton = Newton::new(&mut system, direct)?;
    println!("current (m/s)  top angle (deg)  iterations");
    for k in 1..=7 {
        let speed = 0.2 * (k + 1) as f64;
        let model = scene_at(speed)?.model()?;
        newton.set_model(model.clone())?;
        let (next, report) = newton.solve(&x)?;
        x = next;
        // The warm answer is the cold one.
        let cold = spanrod::solve(model)?;
        let gap = x
            .iter()
            .zip(&cold.x)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(gap < 1e-6, "warm and cold differ by {gap:e}");
        let tangent = cold.nodes()[0].tangent();
        let angle = tangent[0].hypot(tangent[1]).atan2(-tangent[2]).to_degrees();
        println!("{speed:13.1}  {angle:15.4}  {:10}", report.iterations.len());
    }
    Ok(())
}
