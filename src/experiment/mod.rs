//! Experiments that reproduce and beat the paper's figures, written as CSV plus plots.
