//! hopdrone: a pure-Rust vision and flight system for the DJI Tello EDU.
//!
//! The modules follow the data, one way:
//! `video` (datagrams → frames) → `detect` (frame → marker corners and bits) →
//! `hopfield` (bits → stored pattern, or rejection) → `pilot` (votes → commands) → `tello` (SDK client).
//! `render` draws markers and scenes (the tests' fixtures and the simulator's camera), and
//! `experiment` measures the whole; `camera` is the lens model that `render`, `detect` and the
//! simulator share. Only `pilot` knows every stage; each other module stands alone.
//! `view` watches the pilot (or the simulator) from the outside and serves it to a browser;
//! nothing depends on it. `simd` says which builds of the hot loops the CPU runs.

pub mod camera;
pub mod detect;
pub mod experiment;
pub mod grid;
pub mod hopfield;
pub mod pilot;
pub mod render;
pub mod rig;
pub mod simd;
pub mod swarm;
pub mod tello;
pub mod video;
pub mod view;

pub use grid::{BitGrid, GridError, GridSize};
