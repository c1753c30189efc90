//! `hopdrone experiment capacity`: recall radius and cost over neurons, patterns and iterations.

use std::process::ExitCode;

use hopdrone::experiment::plot::{heat_maps, HeatMap};
use hopdrone::experiment::recall::{capacity, CapacityConfig, CAPACITY_HEADER};
use hopdrone::hopfield::Method;

use super::{bar, Output};

#[derive(clap::Args, Debug)]
#[command(mut_arg("plot", |a| a.help("Heat maps (.svg or .png) of the recall radius as a fraction of N, one panel per method")))]
pub struct Args {
    /// Neuron counts N.
    #[arg(long, value_delimiter = ',', default_value = "64,100,256,1024")]
    neurons: Vec<usize>,
    /// Pattern counts K.
    #[arg(
        long = "pattern-counts",
        value_delimiter = ',',
        default_value = "5,10,20,40,80"
    )]
    pattern_counts: Vec<usize>,
    /// Comma-separated engine:iterations list (the iteration counts are the third axis).
    #[arg(
        long,
        default_value = "hebbian:1,hebbian:5,hebbian:20,storkey:5,pinv:5,dense:1"
    )]
    methods: String,
    /// Random pattern sets per cell.
    #[arg(long, default_value_t = 10)]
    sets: usize,
    /// Noisy inputs per flip level.
    #[arg(long, default_value_t = 500)]
    trials: usize,
    /// Fraction that must be recalled exactly at a flip level.
    #[arg(long, default_value_t = 0.99)]
    threshold: f64,
    #[command(flatten)]
    out: Output,
}

pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    a.out.check()?;
    if !(0.0..=1.0).contains(&a.threshold) {
        anyhow::bail!("--threshold must be between 0 and 1");
    }
    let cfg = CapacityConfig {
        neurons: a.neurons.clone(),
        patterns: a.pattern_counts.clone(),
        methods: Method::parse_list(&a.methods)?,
        sets: a.sets,
        trials: a.trials,
        threshold: a.threshold,
        seed: a.out.seed,
    };
    let cells = (cfg.methods.len() * cfg.neurons.len() * cfg.patterns.len()) as u64;
    let bar = bar(cells, "cells");
    let rows = capacity(&cfg, &|k| bar.inc(k))?;
    bar.finish_and_clear();
    let lines: Vec<String> = rows.iter().map(|r| r.csv()).collect();
    a.out.write_csv(CAPACITY_HEADER, &lines)?;
    if let Some(plot) = &a.out.plot {
        let maps: Vec<HeatMap> = cfg
            .methods
            .iter()
            .map(|m| {
                let name = m.to_string();
                let cell = |n: usize, k: usize| {
                    rows.iter()
                        .find(|r| r.method == name && r.neurons == n && r.patterns == k)
                };
                HeatMap {
                    title: name.clone(),
                    x_label: "patterns K".into(),
                    y_label: "neurons N".into(),
                    x_ticks: cfg.patterns.iter().map(|k| k.to_string()).collect(),
                    y_ticks: cfg.neurons.iter().map(|n| n.to_string()).collect(),
                    cells: cfg
                        .neurons
                        .iter()
                        .map(|&n| {
                            cfg.patterns
                                .iter()
                                .map(|&k| {
                                    cell(n, k).map(|r| r.recall_radius.max(0) as f64 / n as f64)
                                })
                                .collect()
                        })
                        .collect(),
                    labels: Some(
                        cfg.neurons
                            .iter()
                            .map(|&n| {
                                cfg.patterns
                                    .iter()
                                    .map(|&k| match cell(n, k) {
                                        Some(r) if r.recall_radius < 0 => "none".into(),
                                        Some(r) => format!("{}", r.recall_radius),
                                        None => "–".into(),
                                    })
                                    .collect()
                            })
                            .collect(),
                    ),
                }
            })
            .collect();
        heat_maps(
            plot,
            "Recall radius (flipped bits at ≥ 99 % exact recall; colour = radius / N)",
            &maps,
            (0.0, 0.5),
        )?;
        eprintln!("wrote {}", plot.display());
    }
    Ok(ExitCode::SUCCESS)
}
