//! Detection against distance, light and angle on rendered scenes (the paper's Fig. 9 and 10, redone).
