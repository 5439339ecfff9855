//! `spanrod bcs`: the 7 types of end-condition combinations, the degree of
//! freedom count of an assembled system, and with `--check` the 729 test.

use rodcore::ends::{BcType, Combination, Direction};
use spanrod::kernels::Generated;
use std::process::ExitCode;

#[derive(clap::Args)]
pub struct Args {
    /// Solve all 729 combinations from a perturbed reference and from each type's
    /// starting strategy.
    #[arg(long)]
    check: bool,
    /// With --check: write one JSON record per combination and start.
    #[arg(long)]
    json: Option<std::path::PathBuf>,
    /// Elements of the generic configuration.
    #[arg(long, default_value_t = 12)]
    elements: usize,
}

fn dirs(d: &[bool; 6]) -> Vec<&'static str> {
    Direction::ALL
        .iter()
        .filter(|x| d[x.index()])
        .map(|x| x.name())
        .collect()
}

fn median(v: &mut [usize]) -> usize {
    v.sort_unstable();
    v.get(v.len() / 2).copied().unwrap_or(0)
}

pub fn run(args: &Args) -> ExitCode {
    // The JSON path is checked before the 729 solves.
    if let Some(path) = &args.json
        && let Err(e) = super::targets::check(None, &[super::targets::Target::file("--json", path)])
    {
        errln!("spanrod bcs: {e}");
        return ExitCode::FAILURE;
    }
    outln!("end-condition types (type i: i displacement directions at P0)");
    outln!("{:<6} {:>6}  familiar member", "type", "count");
    let mut total = 0;
    for t in BcType::ALL {
        let counted = Combination::all().filter(|c| c.bc_type() == t).count();
        total += counted;
        outln!("{:<6} {:>6}  {}", t.0, counted, t.familiar());
    }
    outln!("{:<6} {:>6}", "total", total);
    outln!();
    let reference = match spanrod_cli::bcs::reference(&Generated, args.elements) {
        Ok(r) => r,
        Err(e) => {
            errln!("spanrod bcs: the reference configuration did not solve: {e}");
            return ExitCode::FAILURE;
        }
    };
    let dof = spanrod_cli::bcs::degrees_of_freedom(&Generated, &reference);
    outln!(
        "degrees of freedom, generic configuration ({} elements, L = 10 m, A = B = 100, C = 80 N m^2, weight, tip load):",
        args.elements
    );
    outln!("  unknowns                          {:>6}", dof.unknowns);
    outln!(
        "  element equations                 {:>6}",
        dof.element_equations
    );
    outln!(
        "  rank of their Jacobian            {:>6}  (singular values {:.3e} .. {:.3e}, cut at 1e-10 of the largest)",
        dof.rank,
        dof.sigma_min,
        dof.sigma_max
    );
    outln!(
        "  quaternion closures at P0         {:>6}  (|q| = 1, q . Q = 0)",
        dof.closures
    );
    outln!(
        "  free end parameters               {:>6}  (fixed by the 12 end conditions)",
        dof.free_end_parameters
    );
    if !args.check {
        return ExitCode::SUCCESS;
    }
    outln!();
    outln!(
        "729 check: generic configuration with {} elements (L = 10 m, A = B = 100, C = 80 N m^2, weight, tip load)",
        args.elements
    );
    let (_, records) = match spanrod_cli::bcs::check(&Generated, args.elements) {
        Ok(v) => v,
        Err(e) => {
            errln!("spanrod bcs: the reference configuration did not solve: {e}");
            return ExitCode::FAILURE;
        }
    };
    outln!(
        "{:<6} {:<10} {:>6} {:>10} {:>9} {:>9} {:>9}",
        "type",
        "start",
        "count",
        "converged",
        "returned",
        "med it",
        "max it"
    );
    for t in BcType::ALL {
        for start in ["perturbed", "strategy"] {
            let rs: Vec<_> = records
                .iter()
                .filter(|r| r.start == start && r.combination.bc_type() == t)
                .collect();
            let mut its: Vec<usize> = rs
                .iter()
                .filter(|r| r.converged)
                .map(|r| r.iterations)
                .collect();
            let max = its.iter().copied().max().unwrap_or(0);
            outln!(
                "{:<6} {:<10} {:>6} {:>10} {:>9} {:>9} {:>9}",
                t.0,
                start,
                rs.len(),
                rs.iter().filter(|r| r.converged).count(),
                rs.iter().filter(|r| r.returned).count(),
                median(&mut its),
                max
            );
        }
    }
    for start in ["perturbed", "strategy"] {
        let failed: Vec<_> = records
            .iter()
            .filter(|r| r.start == start && !r.returned)
            .collect();
        outln!(
            "\n{start}: {} of 729 did not return to the reference",
            failed.len()
        );
        for r in failed.iter().take(40) {
            outln!(
                "  {}  {}",
                r.combination.label(),
                r.error
                    .as_deref()
                    .or(r.explanation.as_deref())
                    .unwrap_or("converged to a different equilibrium")
            );
        }
        if failed.len() > 40 {
            outln!("  ... and {} more (see --json)", failed.len() - 40);
        }
    }
    if let Some(path) = &args.json {
        let mut out = String::from("[\n");
        for (i, r) in records.iter().enumerate() {
            let list = |d: &[bool; 6]| {
                dirs(d)
                    .iter()
                    .map(|s| format!("\"{s}\""))
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let error = match &r.error {
                Some(e) => format!("\"{}\"", e.replace('\\', "\\\\").replace('"', "\\\"")),
                None => "null".to_string(),
            };
            out.push_str(&format!(
                "  {{\"p0\": [{}], \"pl\": [{}], \"type\": {}, \"start\": \"{}\", \"converged\": {}, \"returned\": {}, \"iterations\": {}, \"error\": {}}}{}\n",
                list(&r.combination.p0),
                list(&r.combination.pl),
                r.combination.bc_type().0,
                r.start,
                r.converged,
                r.returned,
                r.iterations,
                error,
                if i + 1 < records.len() { "," } else { "" }
            ));
        }
        out.push_str("]\n");
        if let Err(e) = spanrod::output::write_atomic(path, out.as_bytes()) {
            errln!("spanrod bcs: --json {}: {e}", path.display());
            return ExitCode::FAILURE;
        }
    }
    ExitCode::SUCCESS
}
