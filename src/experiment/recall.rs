//! Recall experiments over bit vectors: noise robustness, false accepts, capacity (the paper's Fig. 12 and 13, redone).
