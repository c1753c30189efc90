//! Drawing markers and camera scenes with exact ground truth: the tests' fixtures, the printable
//! markers and the simulator's camera.
