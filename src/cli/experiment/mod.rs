//! `hopdrone experiment …`: one file per experiment.

use std::process::ExitCode;

pub mod capacity;
pub mod false_accept;
pub mod noise;
pub mod photos;
pub mod range;

#[derive(clap::Subcommand, Debug)]
pub enum Command {
    /// Detection rate against distance, light or angle (the paper's Fig. 9 and 10, redone).
    Range(range::Args),
    /// Recall against flipped bits, per engine (the paper's Fig. 12 and 13, redone).
    Noise(noise::Args),
    /// How often random inputs are accepted as a pattern, per engine and rejection radius.
    FalseAccept(false_accept::Args),
    /// Recall radius and cost over neurons, patterns and iterations.
    Capacity(capacity::Args),
    /// The detector on the real photographs of testdata/realphotos, scored against their truth.
    Photos(photos::Args),
}

pub fn run(command: Command) -> anyhow::Result<ExitCode> {
    match command {
        Command::Range(a) => range::run(a),
        Command::Noise(a) => noise::run(a),
        Command::FalseAccept(a) => false_accept::run(a),
        Command::Capacity(a) => capacity::run(a),
        Command::Photos(a) => photos::run(a),
    }
}
