//! hopdrone: a pure-Rust vision and flight system for the DJI Tello EDU. A drone flies by
//! reading printed square markers (a black border around a grid of cells): each frame is
//! searched for markers, their bits are recognised as a stored pattern or rejected, and a
//! pattern seen in several frames flies the commands a mission binds to it.
//!
//! The whole perception pipeline in ten lines: render a marker as the Tello's camera sees it,
//! find it, recognise it.
//!
//! ```
//! use hopdrone::detect::{Detector, DetectorConfig};
//! use hopdrone::hopfield::{PatternSet, Recognizer};
//! use hopdrone::render::{MarkerPlacement, Scene};
//!
//! let card = PatternSet::builtin().patterns[0].clone(); // a name and 10×10 bits
//! let frame = Scene::new() // the Tello's 960×720 camera at the origin
//!     .marker(MarkerPlacement::at_distance(card.grid.clone(), 0.2, 1.5)) // 20 cm, 1.5 m away
//!     .noise(4.0)
//!     .render();
//! let markers = Detector::new(DetectorConfig::default()).detect(&frame.image);
//! assert_eq!(markers.len(), 1);
//! let recognizer = Recognizer::builtin();
//! let (index, rotation) = recognizer.recognize(&markers[0].bits).known().expect("recognised");
//! assert_eq!(recognizer.set().patterns[index].name, card.name);
//! assert_eq!(rotation, 0); // upright: the quarter turns the card is read in
//! ```
//!
//! Flying adds a [`pilot::Mission`] (pattern names to SDK commands) and [`pilot::fly`] over a
//! [`pilot::link::Link`] to a drone, real or the simulator ([`rig::demo::Demo`]); the `examples/`
//! folder has a program for each step (`cargo run --release --example fly_simulator`).
//!
//! # Modules
//!
//! Data flows one way. Only `pilot` knows every stage; `detect` knows nothing of video or
//! drones, and `hopfield` sees bit vectors, never images:
//!
//! ```text
//!  UDP 11111 ─► video ─► detect ─► hopfield ─► pilot ─► tello ─► UDP 8889
//!              frames    corners    pattern     votes   commands
//!                        and bits   or nothing
//! ```
//!
//! | Module | What it does |
//! |---|---|
//! | [`video`] | H.264 datagrams (or files, images) to gray frames, newest first |
//! | [`detect`] | A frame to marker corners and bits (and pose); knows no video or drone |
//! | [`hopfield`] | Bits to a stored pattern and rotation, or a rejection; never sees images |
//! | [`pilot`] | Perceives, votes, flies a mission, always lands; the one that knows all |
//! | [`tello`] | The SDK 2.0 client, commands, telemetry; [`tello::sim`], a Tello on loopback |
//! | [`render`] | Printable markers, camera scenes with exact truth (fixtures, the sim's camera) |
//! | [`camera`] | The lens model that `render`, `detect` and the simulator share |
//! | [`grid`] | [`BitGrid`], the one type `render`, `detect` and `hopfield` all speak |
//! | [`rig`] | The pilot coupled with the simulator (demo, chaos suite), above both |
//! | [`experiment`] | The paper's results reproduced: CSV and plots |
//! | [`view`] | The flight in a browser: observes; lands only the way Ctrl-C does |
//! | [`simd`] | Which builds of the hot loops the CPU runs |
//!
//! docs/architecture.md walks through each stage.

#![warn(missing_docs)]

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
