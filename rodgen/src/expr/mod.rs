//! The expression DAG: interned nodes ([`graph`]), a copyable builder handle with
//! operators ([`ex`]), and a reference interpreter ([`eval`]).

pub mod eval;
pub mod ex;
pub mod graph;

pub use ex::{Ex, atan_ratio, build, c, guard_div, norm_times, param, var, with_graph};
pub use graph::{Graph, Id, Node};
