//! The emitted code is pinned: any change to the model or the emitter changes
//! `rodgen/golden/kernels.rs` (and, for a change to a kernel's name,
//! parameters or schemes, `rodcore/src/kernel/terms.rs`), and the change must
//! be reviewed and committed.
//! On a mismatch outside CI the file is rewritten (so `git diff` shows what
//! changed) and the test fails.

#[test]
fn golden_copy_is_current() {
    let fresh = rodgen::generate();
    let path = rodgen::golden_path();
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != fresh {
        if std::env::var_os("CI").is_none() {
            std::fs::write(&path, &fresh).expect("rewrite golden copy");
        }
        panic!(
            "{} is stale (rewritten outside CI; review `git diff` and commit it). Regenerate with `{}`.",
            rodgen::GOLDEN,
            rodgen::REGENERATE
        );
    }
}

#[test]
fn emitted_code_is_headed_generated_and_parses() {
    let code = rodgen::generate();
    assert!(code.starts_with("// @generated"));
    syn::parse_file(&code).expect("emitted code parses");
}

#[test]
fn generated_size_is_per_kernel_not_per_element() {
    // Kernels are per element and per end row: the file has one module per kernel
    // and no loop over elements, whatever mesh the solver later uses.
    let code = rodgen::generate();
    let kernels = rodgen::model::all_kernels();
    assert_eq!(code.matches("pub fn eval(").count(), kernels.len());
    assert_eq!(code.matches("pub fn residual(").count(), kernels.len());
}

#[test]
fn term_tables_are_current() {
    let fresh = rodgen::generate_terms();
    let path = rodgen::terms_path();
    let committed = std::fs::read_to_string(&path).unwrap_or_default();
    if committed != fresh {
        if std::env::var_os("CI").is_none() {
            std::fs::write(&path, &fresh).expect("rewrite term tables");
        }
        panic!(
            "{} is stale (rewritten outside CI; review `git diff` and commit it). Regenerate with `{}`.",
            rodgen::TERMS,
            rodgen::REGENERATE
        );
    }
}

#[test]
fn term_tables_are_headed_generated_and_parse() {
    let code = rodgen::generate_terms();
    assert!(code.starts_with("// @generated"));
    assert!(code.contains(rodgen::REGENERATE));
    syn::parse_file(&code).expect("term tables parse");
}

/// The term tables are a module of `rodcore`, read by `cargo fmt --check`:
/// the writer gives them rustfmt's layout (checked where rustfmt is installed).
#[test]
fn term_tables_are_in_rustfmt_layout() {
    use std::io::Write;
    use std::process::{Command, Stdio};
    let code = rodgen::generate_terms();
    let Ok(mut child) = Command::new("rustfmt")
        .args(["--edition", "2024", "--emit", "stdout"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
    else {
        eprintln!("rustfmt not found: layout not checked");
        return;
    };
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(code.as_bytes())
        .expect("write to rustfmt");
    let out = child.wait_with_output().expect("rustfmt runs");
    assert!(out.status.success(), "rustfmt failed on the term tables");
    let formatted = String::from_utf8(out.stdout).expect("utf-8");
    assert!(formatted == code, "rustfmt changes the emitted term tables");
}
