//! A top-tensioned drilling riser in a sheared current, through the library:
//! the scene of `examples/riser_current.toml` read, solved, and its design
//! numbers printed (SI units: m, N, N m, Pa, rad).
//!
//! `cargo run --release --example riser_in_current`

use spanrod::scene::Scene;

fn main() -> Result<(), spanrod::Error> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/riser_current.toml");
    let text = std::fs::read_to_string(path).expect("the example scene is in the repository");
    let scene = Scene::from_toml_str(&text)?;
    let solution = spanrod::solve(scene.model()?)?;

    let nodes = solution.nodes();
    let ends = solution.end_values();
    // The largest lateral offset from the vertical through the tensioner.
    let (s_max, offset) = nodes
        .iter()
        .map(|n| (n.s, n.r[0].hypot(n.r[1])))
        .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    // Tilt of the riser at the lower flex joint, from the vertical (rad).
    let tangent = nodes.last().expect("a rod has nodes").tangent();
    let tilt = tangent[0].hypot(tangent[1]).atan2(-tangent[2]);
    println!(
        "converged in {} Newton iterations",
        solution.report.iterations.len()
    );
    println!("top tension        {:.4e} N", ends.force[0][2]);
    println!("largest offset     {offset:.3} m at s = {s_max:.1} m");
    println!("flex-joint angle   {:.3} deg", tilt.to_degrees());
    if let Some(stresses) = scene.stresses(&nodes) {
        let worst = stresses.iter().map(|s| s.mises).fold(0.0, f64::max);
        println!("largest von Mises  {:.4e} Pa", worst);
    }
    Ok(())
}
