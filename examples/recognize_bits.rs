//! Recognises bit strings against a pattern file: which stored pattern each is and how far it
//! is turned, or why it is none (an unknown input is never taken for a pattern).
//!
//! Run it:
//!
//! ```text
//! cargo run --release --example recognize_bits                          # built-in set, samples
//! cargo run --release --example recognize_bits -- patterns.toml 0110…   # your set, your bits
//! ```
//!
//! A pattern file is `size = "10x10"` and `[[pattern]]` entries with `name` and `bits`
//! (`hopdrone patterns generate -o patterns.toml` writes one); `builtin` names the built-in set.
//! Bits are `0`/`1` row-major from the printed top-left, `1` = white; `_` and spaces are ignored.

use std::io::Write;
use std::path::Path;

use hopdrone::grid::BitGrid;
use hopdrone::hopfield::{PatternSet, Recognition, Recognizer, RecognizerConfig};

fn main() -> anyhow::Result<()> {
    let mut args = std::env::args().skip(1);
    let set = match args.next() {
        Some(p) if p != "builtin" => PatternSet::load(Path::new(&p))?,
        _ => PatternSet::builtin(),
    };
    let mut inputs = args
        .map(|s| BitGrid::parse(set.size, &s))
        .collect::<Result<Vec<_>, _>>()?;
    if inputs.is_empty() {
        inputs = samples(&set);
    }
    let recognizer = Recognizer::new(set, RecognizerConfig::default())?;
    // Written, not printed: a closed pipe (`| head`) ends the program with an error, not a panic.
    let mut out = std::io::stdout().lock();
    let (n, size, radius) = (
        recognizer.set().len(),
        recognizer.set().size,
        recognizer.radius(),
    );
    writeln!(
        out,
        "{n} patterns of {size}, rejection radius {radius} bits"
    )?;
    for (input, answer) in recognize_all(&recognizer, &inputs) {
        writeln!(out, "{}", input.to_bit_string())?;
        match answer {
            Recognition::Known {
                name,
                rotation,
                distance,
                ..
            } => {
                let turned = 90 * rotation as u32;
                writeln!(
                    out,
                    "  -> '{name}', turned {turned}°, {distance} bit(s) off"
                )?
            }
            Recognition::Unknown { reason } => writeln!(out, "  -> unknown: {reason}")?,
        }
    }
    Ok(())
}

/// Each input with the recognizer's answer, in order.
pub fn recognize_all(recognizer: &Recognizer, inputs: &[BitGrid]) -> Vec<(BitGrid, Recognition)> {
    inputs
        .iter()
        .map(|g| (g.clone(), recognizer.recognize(g)))
        .collect()
}

/// Inputs a camera could give: the first pattern turned a quarter with 3 cells misread, the
/// second as printed, and an all-white square, which is no pattern.
pub fn samples(set: &PatternSet) -> Vec<BitGrid> {
    let mut turned = set.patterns[0].grid.rotated(1);
    for i in [3, 27, 58] {
        let (r, c) = (i / turned.cols(), i % turned.cols());
        turned.set(r, c, !turned.get(r, c));
    }
    vec![
        turned,
        set.patterns[1].grid.clone(),
        BitGrid::filled(set.size, true),
    ]
}
