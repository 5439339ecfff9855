use spanrod::Options;
use spanrod::scene::Scene;
fn main() {
    let path = std::env::args().nth(1).unwrap();
    let text = std::fs::read_to_string(&path).unwrap();
    let scene = Scene::from_toml_str(&text).unwrap();
    let solved = scene.solve(Options::default()).unwrap();
    let r = &solved.solution.report;
    println!("path {:?}", r.path);
    println!(
        "rejected {} crossing {} jump {} survey {} steps {} arclength_from {:?} fact {}",
        r.rejected_steps,
        r.crossing_rejections,
        r.jump_rejections,
        r.survey_rejections,
        r.continuation_steps,
        r.arclength_from,
        r.factorizations
    );
    for it in &r.iterations {
        println!(
            "{:.9} {:.3e} {:.3e} {}",
            it.lambda, it.residual, it.step, it.damping
        );
    }
}
