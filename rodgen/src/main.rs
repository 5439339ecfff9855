//! `rodgen emit DIR` writes the kernels; `rodgen check` compares them with the
//! committed copy; `rodgen stats` prints the size of every kernel.

use std::process::ExitCode;

fn usage() -> ExitCode {
    eprintln!("usage: rodgen emit DIR | rodgen check | rodgen stats");
    ExitCode::from(2)
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("emit") => {
            let Some(dir) = args.get(1) else {
                return usage();
            };
            let dir = std::path::Path::new(dir);
            let path = dir.join("kernels.rs");
            if let Err(e) =
                std::fs::create_dir_all(dir).and_then(|_| std::fs::write(&path, rodgen::generate()))
            {
                eprintln!("rodgen: cannot write {}: {e}", path.display());
                return ExitCode::FAILURE;
            }
            println!("rodgen: wrote {}", path.display());
            ExitCode::SUCCESS
        }
        Some("check") => {
            let path = rodgen::golden_path();
            let fresh = rodgen::generate();
            match std::fs::read_to_string(&path) {
                Ok(committed) if committed == fresh => {
                    println!("rodgen: {} is up to date", rodgen::GOLDEN);
                    ExitCode::SUCCESS
                }
                Ok(_) => {
                    eprintln!(
                        "rodgen: {} is stale: the model emits different code. Regenerate it with `{}` and review the diff.",
                        rodgen::GOLDEN,
                        rodgen::REGENERATE
                    );
                    ExitCode::FAILURE
                }
                Err(e) => {
                    eprintln!(
                        "rodgen: cannot read {}: {e}. Create it with `{}`.",
                        path.display(),
                        rodgen::REGENERATE
                    );
                    ExitCode::FAILURE
                }
            }
        }
        Some("stats") => {
            println!(
                "{:<26} {:>6} {:>7} {:>6} {:>6}",
                "kernel", "params", "nodes", "rows", "nnz"
            );
            for k in rodgen::model::all_kernels() {
                println!(
                    "{:<26} {:>6} {:>7} {:>6} {:>6}",
                    k.name,
                    k.params.len(),
                    k.graph.len(),
                    k.active_rows().count(),
                    k.jacobian.len()
                );
            }
            ExitCode::SUCCESS
        }
        _ => usage(),
    }
}
