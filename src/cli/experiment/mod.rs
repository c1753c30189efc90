//! `hopdrone experiment …`: one file per experiment, and what they share: the seed, where the
//! table and the chart go, the checks made before the work, the progress bar.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context};
use hopdrone::experiment::plot::{check_plot_path, PlotFormat};
use hopdrone::hopfield::PatternSet;
use indicatif::{ProgressBar, ProgressStyle};

pub mod capacity;
pub mod envelope;
pub mod false_accept;
pub mod noise;
pub mod photos;
pub mod pose;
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
    /// The detector on real photographs (testdata/realphotos, realphotos2), scored against their truth.
    Photos(photos::Args),
    /// Pose accuracy against distance and viewing angle on rendered Tello frames.
    Pose(pose::Args),
    /// Recall against motion blur, defocus, card brightness and size, one at a time.
    Envelope(envelope::Args),
}

pub fn run(command: Command) -> anyhow::Result<ExitCode> {
    match command {
        Command::Range(a) => range::run(a),
        Command::Noise(a) => noise::run(a),
        Command::FalseAccept(a) => false_accept::run(a),
        Command::Capacity(a) => capacity::run(a),
        Command::Photos(a) => photos::run(a),
        Command::Pose(a) => pose::run(a),
        Command::Envelope(a) => envelope::run(a),
    }
}

/// The arguments every experiment takes. Each subcommand says what its `--plot` draws (with
/// `mut_arg`), and calls [`Output::check`] before the work.
#[derive(clap::Args, Debug)]
pub struct Output {
    /// Seed of every random choice, so that a run can be repeated.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Write the table here as CSV (stdout when absent).
    #[arg(long)]
    pub csv: Option<PathBuf>,
    /// Write the chart here (.svg or .png).
    #[arg(long)]
    pub plot: Option<PathBuf>,
}

impl Output {
    /// Refuses, before any work, a chart format we do not write or a folder that does not
    /// exist, so that a long run is not lost at its end. Returns the chart's format.
    pub fn check(&self) -> anyhow::Result<Option<PlotFormat>> {
        for path in self.csv.iter().chain(&self.plot) {
            let folder = path.parent().filter(|f| !f.as_os_str().is_empty());
            if let Some(folder) = folder.filter(|f| !f.is_dir()) {
                bail!(
                    "cannot write {}: the folder {} does not exist; create it or give another path",
                    path.display(),
                    folder.display()
                );
            }
        }
        self.plot.as_deref().map(check_plot_path).transpose()
    }

    /// Writes the table (its header line first) to `--csv`, or to stdout.
    pub fn write_csv(&self, header: &str, lines: &[String]) -> anyhow::Result<()> {
        let mut text = String::with_capacity((lines.len() + 1) * 48);
        for l in std::iter::once(header).chain(lines.iter().map(String::as_str)) {
            text.push_str(l);
            text.push('\n');
        }
        self.write_csv_text(&text)
    }

    /// Writes a whole CSV text to `--csv`, or to stdout.
    pub fn write_csv_text(&self, text: &str) -> anyhow::Result<()> {
        match &self.csv {
            Some(p) => {
                std::fs::write(p, text).with_context(|| format!("cannot write {}", p.display()))?;
                eprintln!("wrote {}", p.display());
            }
            None => std::io::stdout()
                .write_all(text.as_bytes())
                .context("cannot write to stdout")?,
        }
        Ok(())
    }
}

/// A progress bar on stderr (hidden when stderr is not a terminal).
/// The checks the rendered-scene experiments (range, pose) share: a printable marker size and
/// a number of frames per point that finishes.
fn check_scene(marker_size: f64, frames: usize) -> anyhow::Result<()> {
    hopdrone::detect::marker_size::check(marker_size)
        .map_err(|e| anyhow::anyhow!("--marker-size: {e}"))?;
    if frames == 0 || frames > 10_000 {
        anyhow::bail!("--frames must be 1 to 10000 (got {frames})");
    }
    Ok(())
}

fn bar(len: u64, what: &str) -> ProgressBar {
    let b = ProgressBar::new(len);
    b.set_style(
        ProgressStyle::with_template("{elapsed_precise} [{bar:40}] {pos}/{len} {msg} (eta {eta})")
            .expect("valid template")
            .progress_chars("=> "),
    );
    b.set_message(what.to_string());
    b
}

/// A pattern file, or `builtin`.
fn load_set(p: &str) -> anyhow::Result<PatternSet> {
    Ok(if p == "builtin" {
        PatternSet::builtin()
    } else {
        PatternSet::load(Path::new(p))?
    })
}
