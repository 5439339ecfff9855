//! `rodgen`: spanrod's symbolic-to-code generator.
//!
//! The rod's element equations, end-condition rows and load effects are written
//! once, symbolically ([`model`]), over a hash-consed expression DAG ([`expr`]).
//! rodgen differentiates them on the DAG ([`diff`]), keeps only the structural
//! nonzeros of each Jacobian ([`kernel`]), turns quotients over a shared
//! denominator into products with one reciprocal
//! ([`expr::Graph::with_shared_reciprocals`]), schedules shared temporaries ([`cse`])
//! and emits one Rust module per kernel ([`emit`]): a residual function and a
//! residual-plus-Jacobian function that share their temporaries; the bare
//! rod, weight and Morison kernels also get lane copies that evaluate four
//! elements at once in 256-bit vector lanes, with the scalar copies' bits in
//! every lane. Kernels are per element and per end row, so the generated code
//! does not grow with the mesh.
//!
//! The root crate's `build.rs` calls [`generate`] and writes the result into
//! `OUT_DIR`; a formatted copy is committed at `rodgen/golden/kernels.rs` so that
//! every change to the emitted code shows up in review.
//!
//! From the same declarations rodgen writes `rodcore`'s term tables
//! ([`generate_terms`], committed at `rodcore/src/kernel/terms.rs`): the
//! `ElementTerm` and `EndRow` enums, every kernel's name, parameters with
//! their units and schemes, and `MAX_ELEMENT_PARAMS`, in the order of the
//! kernel tables. `cargo run -p rodgen -- check` fails when either committed
//! file is stale; [`REGENERATE`] rewrites both.

pub mod cse;
pub mod diff;
pub mod emit;
pub mod expr;
pub mod kernel;
pub mod model;

pub use emit::REGENERATE;

/// Path of the committed copy of the generated kernels, relative to the workspace.
pub const GOLDEN: &str = "rodgen/golden/kernels.rs";

/// Path of the generated term tables, relative to the workspace.
pub const TERMS: &str = "rodcore/src/kernel/terms.rs";

/// The generated kernel file, formatted.
pub fn generate() -> String {
    emit::file(&model::all_kernels())
}

/// The generated term-table file, in rustfmt's layout.
pub fn generate_terms() -> String {
    emit::terms::file(&model::all_kernels(), REGENERATE)
}

/// The committed copy's path, absolute.
pub fn golden_path() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("golden")
        .join("kernels.rs")
}

/// The term tables' path, absolute.
pub fn terms_path() -> std::path::PathBuf {
    let rodgen = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    rodgen
        .parent()
        .expect("rodgen sits in the workspace")
        .join(TERMS)
}
