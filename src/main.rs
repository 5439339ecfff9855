//! The `spanrod` command line.

mod cli;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// spanrod: static equilibrium of single-span elastic rods. Units are SI
/// (m, N, N m, rad) everywhere.
#[derive(Parser)]
#[command(name = "spanrod", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check every generated kernel against the num-dual reference and finite
    /// differences, and time both.
    Kernels(cli::kernels::Args),
    /// The 7 end-condition types and their 729 combinations; `--check` solves them all.
    Bcs(cli::bcs::Args),
    /// Solve a scene file: summary, and JSON / CSV / VTK / SVG plots.
    Solve(cli::solve::Args),
    /// Solve a scene over a grid of one or two parameters.
    Sweep(cli::sweep::Args),
    /// The discrete solutions against the closed forms (circle, helix, cantilever
    /// elastica, catenary), every scheme, observed orders and the price of accuracy.
    Verify(cli::verify::Args),
    /// The discretisation schemes, one per line, the default first.
    Schemes(cli::schemes::Args),
    /// Time the generated kernels against the reference and the Newton solver's
    /// phases, and report the ratios measured side by side in this run.
    Bench(cli::bench::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let code = match cli.command {
        Command::Kernels(args) => cli::kernels::run(&args),
        Command::Bcs(args) => cli::bcs::run(&args),
        Command::Solve(args) => cli::solve::run(&args),
        Command::Sweep(args) => cli::sweep::run(&args),
        Command::Verify(args) => cli::verify::run(&args),
        Command::Schemes(args) => cli::schemes::run(&args),
        Command::Bench(args) => cli::bench::run(&args),
    };
    cli::stdout::status(code)
}
