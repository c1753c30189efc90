//! `hopdrone experiment noise`: recall against flipped bits, per engine (Fig. 12 and 13 redone).

use std::process::ExitCode;

use hopdrone::experiment::plot::{line_chart_with, ChartOptions, Series};
use hopdrone::experiment::recall::{
    noise, NoiseConfig, PatternSource, NOISE_HEADER, PAPER_FIG12, PAPER_FIG13,
};
use hopdrone::hopfield::Method;

use super::{bar, load_set, Output};

#[derive(clap::Args, Debug)]
#[command(mut_arg("plot", |a| a.help("Plot (.svg or .png) of mean ± std per method")))]
pub struct Args {
    /// Pattern file (TOML), or `builtin`; the noise changes per repetition, the patterns do not.
    #[arg(long, conflicts_with = "random")]
    patterns: Option<String>,
    /// K uniformly random patterns, drawn afresh for each repetition (default: 10, as the paper).
    #[arg(long, value_name = "K")]
    random: Option<usize>,
    /// Neurons (bits) of the random patterns.
    #[arg(long, default_value_t = 100)]
    neurons: usize,
    /// Largest number of flipped bits.
    #[arg(long, default_value_t = 30)]
    max_flips: usize,
    /// Repetitions (pattern sets when random).
    #[arg(long, default_value_t = 20)]
    reps: usize,
    /// Comma-separated engine:iterations list.
    #[arg(
        long,
        default_value = "hebbian:1,hebbian:5,storkey:1,storkey:5,pinv:1,pinv:5,dense:1,nearest"
    )]
    methods: String,
    /// Also turn each input by a random multiple of 90°; correct = right pattern and rotation.
    #[arg(long)]
    rotations: bool,
    /// Also draw the paper's Fig. 12 and 13 curves (10 patterns, k = 0..29) on the plot.
    #[arg(long)]
    with_paper: bool,
    #[command(flatten)]
    out: Output,
}

pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    a.out.check()?;
    let methods = Method::parse_list(&a.methods)?;
    let source = match &a.patterns {
        Some(p) => PatternSource::Set(load_set(p)?),
        None => PatternSource::Random {
            count: a.random.unwrap_or(10),
            neurons: a.neurons,
        },
    };
    let cfg = NoiseConfig {
        source,
        max_flips: a.max_flips,
        reps: a.reps,
        methods,
        seed: a.out.seed,
        rotations: a.rotations,
    };
    let bar = bar(a.reps as u64, "repetitions");
    let rows = noise(&cfg, &|n| bar.inc(n))?;
    bar.finish_and_clear();
    let lines: Vec<String> = rows.iter().map(|r| r.csv()).collect();
    a.out.write_csv(NOISE_HEADER, &lines)?;
    if let Some(plot) = &a.out.plot {
        let mut series: Vec<Series> = cfg
            .methods
            .iter()
            .map(|m| Series {
                name: m.to_string(),
                points: rows
                    .iter()
                    .filter(|r| r.method == m.to_string())
                    .map(|r| (r.flipped as f64, r.mean_correct, Some(r.std_correct)))
                    .collect(),
                dashed: false,
            })
            .collect();
        if a.with_paper {
            for (name, curve) in [
                ("paper Fig. 12 (1 pass)", &PAPER_FIG12),
                ("paper Fig. 13 (5 passes)", &PAPER_FIG13),
            ] {
                series.push(Series {
                    name: name.into(),
                    points: curve
                        .iter()
                        .enumerate()
                        .filter(|(k, _)| *k <= a.max_flips)
                        .map(|(k, &v)| (k as f64, v, None))
                        .collect(),
                    dashed: false,
                });
            }
        }
        let k = rows.first().map_or(0, |r| r.patterns);
        let title = format!(
            "Correct patterns out of {k} vs flipped bits ({} reps{})",
            a.reps,
            if a.rotations {
                ", random rotations"
            } else {
                ""
            }
        );
        line_chart_with(
            plot,
            &title,
            "flipped bits",
            "correct patterns (mean ± std)",
            &series,
            &ChartOptions {
                bounds: Some((0.0, k as f64)),
                markers: true,
                overlap: true,
                ..ChartOptions::default()
            },
        )?;
        eprintln!("wrote {}", plot.display());
    }
    Ok(ExitCode::SUCCESS)
}
