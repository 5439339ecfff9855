//! Errors of the model layer, with the context a user needs to fix the input.

/// An end-condition set that breaks one of the paper's admissibility criteria.
#[derive(Clone, Debug, PartialEq)]
pub enum EndConditionError {}
