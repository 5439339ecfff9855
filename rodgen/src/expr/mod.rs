//! The expression DAG: interned nodes ([`graph`]), a copyable builder handle with
//! operators ([`ex`]), and a reference interpreter ([`eval`]).

pub mod eval;
pub mod ex;
pub mod graph;

/// The guarded primitives (`sgn`, `step`, `guard_div`, `atan_ratio`,
/// `atan_ratio_ds`), compiled into rodgen for constant folding and the
/// interpreter; the same file is copied into the generated code.
#[allow(dead_code)]
pub mod support {
    include!("support.rs");
}

pub use ex::{Ex, atan_ratio, build, c, guard_div, norm_times, param, var, with_graph};
pub use graph::{Graph, Id, Node};
