//! Rigs that couple the pilot with the simulated drone, for what runs the whole loop on one
//! machine: [`demo`] (a simulator on loopback and the pilot's link to it: `hopdrone demo`,
//! `bench pilot`, the end-to-end tests and the examples) and [`chaos`] (the default mission
//! flown again and again with random faults, and the safety invariants checked from the
//! simulator's record: `hopdrone bench chaos`).
//!
//! They sit above both `pilot` and `tello::sim`, so that the pilot flies any drone and never
//! imports the simulator.

pub mod chaos;
pub mod demo;
pub mod swarm;
pub mod swarm_chaos;
