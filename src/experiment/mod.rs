//! Experiments that reproduce and beat the paper's figures, written as CSV plus plots.

pub mod plot;
pub mod pose;
pub mod range;
pub mod recall;
