//! The `spanrod` command line.

mod commands;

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
    Kernels(commands::kernels::Args),
    /// The 7 end-condition types and their 729 combinations; `--check` solves them all.
    Bcs(commands::bcs::Args),
    /// Solve a scene file: summary, and JSON / CSV / VTK / SVG plots.
    Solve(commands::solve::Args),
    /// Solve a scene over a grid of one or two parameters.
    Sweep(commands::sweep::Args),
    /// The critical multipliers of a scene's loads (folds and bifurcations
    /// located on the load path) and their modes.
    Buckle(commands::buckle::Args),
    /// The lowest natural frequencies and mode shapes about a scene's
    /// static equilibrium, with the inertia of the scene (docs/scene.md, "Inertia") or given.
    Modes(commands::modes::Args),
    /// The discrete solutions against the closed forms (circle, helix, cantilever
    /// elastica, catenary), every scheme, observed orders and the price of accuracy.
    Verify(commands::verify::Args),
    /// The discretisation schemes, one per line, the default first.
    Schemes(commands::schemes::Args),
    /// Time the generated kernels against the reference and the Newton solver's
    /// phases, and report the ratios measured side by side in this run.
    Bench(commands::bench::Args),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let code = match cli.command {
        Command::Kernels(args) => commands::kernels::run(&args),
        Command::Bcs(args) => commands::bcs::run(&args),
        Command::Solve(args) => commands::solve::run(&args),
        Command::Sweep(args) => commands::sweep::run(&args),
        Command::Buckle(args) => commands::buckle::run(&args),
        Command::Modes(args) => commands::modes::run(&args),
        Command::Verify(args) => commands::verify::run(&args),
        Command::Schemes(args) => commands::schemes::run(&args),
        Command::Bench(args) => commands::bench::run(&args),
    };
    commands::stdout::status(code)
}
