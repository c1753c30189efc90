//! Experiments that reproduce and beat the paper's figures, written as CSV plus plots.

pub mod photos;
pub mod plot;
pub mod range;
pub mod recall;
