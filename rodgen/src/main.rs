//! `rodgen emit DIR [TERMS]` writes the kernels to `DIR/kernels.rs` and the
//! term tables to `TERMS` (default `rodcore/src/kernel/terms.rs`, from the
//! workspace root); `rodgen check` compares both with the committed copies;
//! `rodgen stats` prints the size of every kernel.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

fn usage() -> ExitCode {
    eprintln!("usage: rodgen emit DIR [TERMS] | rodgen check | rodgen stats");
    ExitCode::from(2)
}

fn write(path: &Path, text: &str) -> bool {
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
    match dir
        .map_or(Ok(()), std::fs::create_dir_all)
        .and_then(|_| std::fs::write(path, text))
    {
        Ok(()) => {
            println!("rodgen: wrote {}", path.display());
            true
        }
        Err(e) => {
            eprintln!("rodgen: cannot write {}: {e}", path.display());
            false
        }
    }
}

/// Compares one committed file with its fresh text; reports and returns
/// whether it is current.
fn check(name: &str, path: &Path, fresh: &str) -> bool {
    match std::fs::read_to_string(path) {
        Ok(committed) if committed == fresh => {
            println!("rodgen: {name} is up to date");
            true
        }
        Ok(_) => {
            eprintln!(
                "rodgen: {name} is stale: the model emits different code. Regenerate it with `{}` and review the diff.",
                rodgen::REGENERATE
            );
            false
        }
        Err(e) => {
            eprintln!(
                "rodgen: cannot read {}: {e}. Create it with `{}`.",
                path.display(),
                rodgen::REGENERATE
            );
            false
        }
    }
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("emit") => {
            let (Some(dir), terms) = (args.get(1), args.get(2)) else {
                return usage();
            };
            if args.len() > 3 {
                return usage();
            }
            let terms = terms.map_or_else(|| PathBuf::from(rodgen::TERMS), PathBuf::from);
            let kernels = rodgen::model::all_kernels();
            let ok = write(
                &Path::new(dir).join("kernels.rs"),
                &rodgen::emit::file(&kernels),
            ) & write(
                &terms,
                &rodgen::emit::terms::file(&kernels, rodgen::REGENERATE),
            );
            if ok {
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
            }
        }
        Some("check") => {
            let kernels = rodgen::model::all_kernels();
            let golden = check(
                rodgen::GOLDEN,
                &rodgen::golden_path(),
                &rodgen::emit::file(&kernels),
            );
            let terms = check(
                rodgen::TERMS,
                &rodgen::terms_path(),
                &rodgen::emit::terms::file(&kernels, rodgen::REGENERATE),
            );
            if golden && terms {
                ExitCode::SUCCESS
            } else {
                ExitCode::FAILURE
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
