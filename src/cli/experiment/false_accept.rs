//! `hopdrone experiment false-accept`: how often uniformly random inputs are accepted.

use std::process::ExitCode;

use anyhow::bail;
use hopdrone::experiment::plot::{line_chart_with, ChartOptions, Series};
use hopdrone::experiment::recall::{false_accept, FalseAcceptConfig, FALSE_ACCEPT_HEADER};
use hopdrone::hopfield::codebook::{analyze, default_radius};
use hopdrone::hopfield::Method;

use super::{bar, load_set, Output};

#[derive(clap::Args, Debug)]
#[command(mut_arg("plot", |a| a.help("Plot (.svg or .png) of the rate's upper 95 % bound (log10) against the radius")))]
pub struct Args {
    /// Pattern file (TOML), or `builtin`.
    #[arg(long, default_value = "builtin")]
    patterns: String,
    /// Uniformly random inputs per method.
    #[arg(long, default_value_t = 1_000_000)]
    inputs: u64,
    /// Comma-separated engine:iterations list.
    #[arg(
        long,
        default_value = "hebbian:1,hebbian:5,storkey:5,pinv:5,dense:1,nearest"
    )]
    methods: String,
    /// Rejection radii to report (default: 0 to N/2, and N = no distance check).
    #[arg(long, value_delimiter = ',')]
    radii: Option<Vec<usize>>,
    /// Try only the upright reading, as the paper's system did (default: all four rotations).
    #[arg(long)]
    upright: bool,
    #[command(flatten)]
    out: Output,
}

pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    a.out.check()?;
    if a.inputs == 0 {
        bail!("--inputs must be at least 1");
    }
    let set = load_set(&a.patterns)?;
    let n = set.size.cells();
    let radii = a
        .radii
        .clone()
        .unwrap_or_else(|| (0..=n / 2).chain(std::iter::once(n)).collect());
    let cfg = FalseAcceptConfig {
        set,
        methods: Method::parse_list(&a.methods)?,
        inputs: a.inputs,
        seed: a.out.seed,
        rotations: !a.upright,
    };
    let d = analyze(&cfg.set.grids()).min_distance;
    eprintln!(
        "{} patterns, minimum distance {d}, default radius {}",
        cfg.set.len(),
        default_radius(d)
    );
    let bar = bar(a.inputs.div_ceil(10_000), "blocks of 10 000 inputs");
    let rows = false_accept(&cfg, &radii, &|k| bar.inc(k))?;
    bar.finish_and_clear();
    let lines: Vec<String> = rows.iter().map(|r| r.csv()).collect();
    a.out.write_csv(FALSE_ACCEPT_HEADER, &lines)?;
    if let Some(plot) = &a.out.plot {
        let series: Vec<Series> = cfg
            .methods
            .iter()
            .map(|m| Series {
                name: m.to_string(),
                points: rows
                    .iter()
                    .filter(|r| r.method == m.to_string() && r.radius <= n / 2)
                    .map(|r| (r.radius as f64, r.upper95.log10(), None))
                    .collect(),
                dashed: false,
            })
            .collect();
        line_chart_with(
            plot,
            &format!(
                "False accepts of {} random inputs (upper 95 % bound)",
                a.inputs
            ),
            "rejection radius (bits)",
            "log10 false-accept rate",
            &series,
            // Methods that accept alike (dense:1 and nearest) draw one curve: each its own dash.
            &ChartOptions {
                overlap: true,
                ..ChartOptions::default()
            },
        )?;
        eprintln!("wrote {}", plot.display());
    }
    Ok(ExitCode::SUCCESS)
}
