//! Runs rodgen at build time: the element, effect and end-row kernels are emitted
//! into `OUT_DIR/kernels.rs` and included by `src/kernels.rs`. A formatted copy of
//! the same file is committed at `rodgen/golden/kernels.rs` for review.

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    let code = rodgen::generate();
    let out = std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR for build scripts");
    let path = std::path::Path::new(&out).join("kernels.rs");
    if let Err(e) = std::fs::write(&path, code) {
        panic!("cannot write {}: {e}", path.display());
    }
}
