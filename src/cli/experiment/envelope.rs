//! `hopdrone experiment envelope`: recall against motion blur, defocus, card brightness and size,
//! one condition at a time (`hopdrone::experiment::envelope`).

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{bail, Context};
use hopdrone::detect::DetectorConfig;
use hopdrone::experiment::envelope::{self, Condition, EnvelopeConfig, EnvelopeFrame, Outcome};
use hopdrone::experiment::plot::{line_chart_with, ChartOptions, Legend, Series};
use hopdrone::GridSize;

use super::{bar, Output};

#[derive(clap::Args, Debug)]
#[command(mut_arg("plot", |a| a.help(
    "Write one recall chart per condition: <stem>-<condition>.<ext> (.svg or .png)"
)))]
#[command(mut_arg("csv", |a| a.help(
    "Write the table here as CSV (stdout when absent); columns in \
     hopdrone::experiment::envelope::CSV_HEADER's docs"
)))]
pub struct Args {
    /// Data cells as ROWSxCOLS (6x6 for the peers' codes, tag36h11 and ArUco 6×6).
    #[arg(long, default_value = "10x10")]
    grid: GridSize,
    /// Frames per point.
    #[arg(long, default_value_t = 20)]
    frames: usize,
    /// The conditions to sweep, comma-separated: motion, defocus, brightness, size.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "motion,defocus,brightness,size"
    )]
    conditions: Vec<String>,
    /// A few values per condition (the cargo test's envelope) instead of the full sweeps.
    #[arg(long)]
    quick: bool,
    /// Draw other readers' curves too: CSV files in this command's columns (the peers bench
    /// writes one, benches/peers/target/frames/envelope.csv); repeatable.
    #[arg(long, value_name = "FILE.csv")]
    overlay: Vec<PathBuf>,
    /// Save every frame that was not read (missed or misread) here as PNG, named
    /// <condition>-<value>-<frame>-<missed|wrong>.png.
    #[arg(long, value_name = "DIR")]
    misses: Option<PathBuf>,
    /// Detector settings (TOML, any `DetectorConfig` field; the grid is always `--grid`'s).
    #[arg(long, value_name = "FILE.toml")]
    config: Option<PathBuf>,
    #[command(flatten)]
    out: Output,
}

pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    let plot_ext = a.out.check()?.map(|f| f.extension());
    if a.frames == 0 || a.frames > 10_000 {
        bail!("--frames must be 1 to 10000 (got {})", a.frames);
    }
    let mut conditions = Vec::new();
    for c in &a.conditions {
        let Some(c) = Condition::parse(c.trim()) else {
            bail!("--conditions: unknown condition {c:?} (motion, defocus, brightness, size)");
        };
        if !conditions.contains(&c) {
            conditions.push(c);
        }
    }
    if let Some(dir) = &a.misses {
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
    }
    let mut overlays = Vec::new();
    for p in &a.overlay {
        let text =
            std::fs::read_to_string(p).with_context(|| format!("cannot read {}", p.display()))?;
        let rows = envelope::recall_rows(&text)
            .map_err(|e| anyhow::anyhow!("{}: not an envelope CSV ({e})", p.display()))?;
        overlays.extend(rows);
    }
    let base = if a.quick {
        EnvelopeConfig::quick(a.grid, a.frames)
    } else {
        EnvelopeConfig {
            grid: a.grid,
            frames: a.frames,
            ..EnvelopeConfig::default()
        }
    };
    let cfg = EnvelopeConfig {
        seed: a.out.seed,
        sweeps: base
            .sweeps
            .into_iter()
            .filter(|(c, _)| conditions.contains(c))
            .collect(),
        ..base
    };
    let total = cfg.jobs().len() as u64;
    let bar = bar(total, "frames");
    let det = match &a.config {
        Some(p) => DetectorConfig {
            grid: a.grid,
            ..crate::cli::detector::load(p)?
        },
        None => DetectorConfig::for_grid(a.grid),
    };
    let started = std::time::Instant::now();
    let saved = std::sync::Mutex::new(Vec::<String>::new());
    let each = |f: &EnvelopeFrame, o: &Outcome| {
        bar.inc(1);
        if let (Some(dir), false) = (&a.misses, o.read) {
            let kind = if o.wrong > 0 { "wrong" } else { "missed" };
            let name = format!(
                "{}-{}-{:03}-{kind}.png",
                f.point.condition.name(),
                f.point.value,
                f.frame
            );
            if let Err(e) = f.image.save(dir.join(&name)) {
                saved.lock().expect("no panic").push(format!("{name}: {e}"));
            }
        }
    };
    let results = envelope::run(&cfg, &det, &each);
    bar.finish_and_clear();
    for e in saved.into_inner().expect("no panic") {
        eprintln!("could not save {e}");
    }
    a.out
        .write_csv_text(&envelope::to_csv("hopdrone", &results))?;
    if let Some(path) = &a.out.plot {
        let stem = path.with_extension("");
        let ext = plot_ext.unwrap_or("svg");
        for &c in &conditions {
            let mut lines = vec![envelope::recall_series("hopdrone", &results, c)];
            let mut peers: BTreeMap<String, Vec<(f64, f64, Option<f64>)>> = BTreeMap::new();
            for (reader, oc, v, r) in &overlays {
                if *oc == c && r.is_finite() {
                    peers
                        .entry(reader.clone())
                        .or_default()
                        .push((*v, *r, None));
                }
            }
            lines.extend(peers.into_iter().map(|(name, mut points)| {
                points.sort_by(|a, b| a.0.total_cmp(&b.0));
                Series {
                    name,
                    points,
                    dashed: true,
                }
            }));
            let p = PathBuf::from(format!("{}-{}.{ext}", stem.display(), c.name()));
            line_chart_with(
                &p,
                &format!(
                    "Recall against {} ({} markers, {} frames per point)",
                    c.name(),
                    a.grid,
                    a.frames
                ),
                c.label(),
                "recall (bits right, orientation right)",
                &lines,
                &ChartOptions {
                    y_range: Some((0.0, 1.02)),
                    markers: true,
                    legend: Legend::LowerLeft,
                    ..ChartOptions::default()
                },
            )?;
            eprintln!("wrote {}", p.display());
        }
    }
    let mut wrong_or_false = false;
    for (c, frames, read, wrong, fp) in envelope::totals(&results) {
        let row: Vec<String> = results
            .iter()
            .filter(|r| r.point.condition == c)
            .map(|r| format!("{}: {:.2}", r.point.value, r.recall()))
            .collect();
        let loose: usize = results
            .iter()
            .filter(|r| r.point.condition == c)
            .map(|r| r.loose)
            .sum();
        eprintln!(
            "{:>10}: read {read}/{frames}, wrong reads {wrong}, false positives {fp}, loose corners \
             {loose}; recall by value {}",
            c.name(),
            row.join(", ")
        );
        wrong_or_false |= wrong + fp > 0;
    }
    eprintln!(
        "{} frames in {:.1} s{}",
        total,
        started.elapsed().as_secs_f64(),
        if wrong_or_false {
            " (wrong reads or false positives above: they must be zero)"
        } else {
            ""
        }
    );
    Ok(ExitCode::SUCCESS)
}
