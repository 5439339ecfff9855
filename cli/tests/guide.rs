//! Every command of `docs/guide.md` runs, in a temporary directory, with the
//! exit status and the error lines the guide shows.
//!
//! The guide's conventions, which this test reads:
//!
//! - a fenced block whose info string is `toml FILE` is a file the reader
//!   writes: it is written to FILE in the directory before the commands after
//!   it run;
//! - in a `console` block, a line `$ COMMAND` is a command; the lines up to the
//!   next command are what it prints. A printed line `[exit status N]` says the
//!   command exits with N (else it must exit 0), and then every other printed
//!   line must appear in its standard error. Output shown for a command that
//!   succeeds is illustrative and not compared;
//! - `spanrod` is the binary built with this test; `cargo install --path .` is
//!   the step that builds it, checked here by the binary's existence;
//! - the repository's `examples/` are copied into the directory, so that
//!   `examples/landing_string.toml` and the others are found as in a checkout.

use std::path::{Path, PathBuf};
use std::process::Command;

#[derive(Debug)]
enum Step {
    File {
        name: String,
        text: String,
    },
    Run {
        line: usize,
        command: String,
        status: i32,
        stderr: Vec<String>,
    },
}

fn steps(guide: &str) -> Vec<Step> {
    let mut out = vec![];
    let lines: Vec<&str> = guide.lines().collect();
    let mut i = 0;
    while i < lines.len() {
        let Some(info) = lines[i].trim_start().strip_prefix("```") else {
            i += 1;
            continue;
        };
        let info = info.trim().to_string();
        let start = i + 1;
        let mut end = start;
        while end < lines.len() && !lines[end].trim_start().starts_with("```") {
            end += 1;
        }
        let body = &lines[start..end];
        let mut words = info.split_whitespace();
        match (words.next(), words.next()) {
            (Some("toml"), Some(name)) => out.push(Step::File {
                name: name.to_string(),
                text: body.join("\n") + "\n",
            }),
            (Some("console"), _) => {
                let mut k = 0;
                while k < body.len() {
                    if let Some(cmd) = body[k].strip_prefix("$ ") {
                        let line = start + k + 1;
                        let mut printed = vec![];
                        k += 1;
                        while k < body.len() && !body[k].starts_with("$ ") {
                            printed.push(body[k].to_string());
                            k += 1;
                        }
                        let mut status = 0;
                        let mut stderr = vec![];
                        for p in &printed {
                            if let Some(n) = p
                                .trim()
                                .strip_prefix("[exit status ")
                                .and_then(|r| r.strip_suffix(']'))
                            {
                                status = n.parse().expect("an exit status");
                            }
                        }
                        if status != 0 {
                            stderr = printed
                                .into_iter()
                                .filter(|p| {
                                    !p.trim().is_empty() && !p.trim().starts_with("[exit status")
                                })
                                .collect();
                        }
                        out.push(Step::Run {
                            line,
                            command: cmd.trim().to_string(),
                            status,
                            stderr,
                        });
                    } else {
                        k += 1;
                    }
                }
            }
            _ => {}
        }
        i = end + 1;
    }
    out
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        let p = e.path();
        if p.extension().is_some_and(|x| x == "toml") {
            std::fs::copy(&p, to.join(e.file_name())).unwrap();
        }
    }
}

/// Splits a command line into words (no quoting is used in the guide beyond
/// plain words).
fn words(command: &str) -> Vec<String> {
    command.split_whitespace().map(str::to_string).collect()
}

fn run_guide(guide: &str, dir: &Path) -> Vec<String> {
    let bin = PathBuf::from(env!("CARGO_BIN_EXE_spanrod"));
    let mut failures = vec![];
    for step in steps(guide) {
        match step {
            Step::File { name, text } => std::fs::write(dir.join(&name), text).unwrap(),
            Step::Run {
                line,
                command,
                status,
                stderr,
            } => {
                let w = words(&command);
                if w[..] == ["cargo", "install", "--path", "."] {
                    assert!(bin.exists());
                    continue;
                }
                if w[0] != "spanrod" {
                    failures.push(format!(
                        "guide line {line}: `{command}` is not a spanrod command"
                    ));
                    continue;
                }
                let out = Command::new(&bin)
                    .args(&w[1..])
                    .current_dir(dir)
                    .output()
                    .unwrap();
                let got = out.status.code().unwrap_or(-1);
                let err = String::from_utf8_lossy(&out.stderr);
                if got != status {
                    failures.push(format!(
                        "guide line {line}: `{command}` exited {got}, the guide says {status}\n{err}"
                    ));
                }
                for l in &stderr {
                    if !err.contains(l.trim()) {
                        failures.push(format!(
                            "guide line {line}: `{command}`: stderr lacks the line the guide shows\n  {}\nstderr:\n{err}",
                            l.trim()
                        ));
                    }
                }
            }
        }
    }
    failures
}

fn temp_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("spanrod-guide-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    copy_dir(
        &Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("examples"),
        &dir.join("examples"),
    );
    dir
}

#[test]
fn every_command_of_the_guide_runs_as_shown() {
    let guide = std::fs::read_to_string(
        Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/..")).join("docs/guide.md"),
    )
    .expect("docs/guide.md");
    let n = steps(&guide)
        .iter()
        .filter(|s| matches!(s, Step::Run { .. }))
        .count();
    assert!(n >= 10, "the guide shows only {n} commands");
    let dir = temp_dir("all");
    let failures = run_guide(&guide, &dir);
    let _ = std::fs::remove_dir_all(&dir);
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn a_wrong_status_or_error_in_the_guide_is_seen() {
    let guide = "```toml bad.toml\n[rod]\nlenght = 1.0\n```\n\n```console\n\
                 $ spanrod solve bad.toml\n\
                 rod.lenght: this is not what it says\n\
                 [exit status 1]\n\
                 $ spanrod solve bad.toml\n\
                 $ spanrod schemes\n\
                 [exit status 2]\n```\n";
    let dir = temp_dir("selftest");
    let failures = run_guide(guide, &dir);
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(failures.len(), 3, "{failures:#?}");
    assert!(failures[0].contains("stderr lacks"));
    assert!(failures[1].contains("exited 1, the guide says 0"));
    assert!(failures[2].contains("exited 0, the guide says 2"));
}
