//! `hopdrone experiment range`: detection against distance, light or angle.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::bail;
use hopdrone::detect::DetectorConfig;
use hopdrone::experiment::plot::{line_chart_with, ChartOptions, Legend};
use hopdrone::experiment::range::{self, RangeConfig, Sweep};
use hopdrone::GridSize;

use super::{bar, Output};

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum SweepArg {
    Distance,
    Light,
    Angle,
}

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum CameraArg {
    /// A pinhole with additive noise (--max-noise) and Gaussian blur (--max-blur).
    Ideal,
    /// The Tello as it is: calibrated lens with distortion, sensor noise that grows as the light
    /// falls (light 0.4–1), slight defocus, vignetting, a 0–2 px motion streak, and one picture
    /// of its 2 Mbit/s H.264 stream (render::realism).
    Realistic,
}

#[derive(clap::Args, Debug)]
#[command(mut_arg("plot", |a| a.help(
    "Write the rate chart here (.svg or .png); false detections go to <stem>-false.<ext> beside \
     it. The angle sweep writes <stem>-roll.<ext> and <stem>-tilt.<ext> (and their -false charts)"
)))]
pub struct Args {
    /// What to vary.
    #[arg(long, value_enum, default_value_t = SweepArg::Distance)]
    sweep: SweepArg,
    /// Printed marker size (outer edge of the black border), metres.
    #[arg(long, default_value_t = 0.2, value_parser = crate::cli::marker_size_arg)]
    marker_size: f64,
    /// Data cells as ROWSxCOLS.
    #[arg(long, default_value = "10x10")]
    grid: GridSize,
    /// Frames per sweep point and background.
    #[arg(long, default_value_t = 6)]
    frames: usize,
    /// Distance sweep step, metres (from 0.3 m to --max-distance).
    #[arg(long, default_value_t = 0.1)]
    step: f64,
    /// Distance sweep end, metres.
    #[arg(long, default_value_t = 6.0)]
    max_distance: f64,
    /// Distance for the light and angle sweeps, metres.
    #[arg(long, default_value_t = 1.5)]
    distance: f64,
    /// Largest noise σ drawn per frame (luma units).
    #[arg(long, default_value_t = 4.0)]
    max_noise: f32,
    /// Largest blur σ drawn per frame (pixels).
    #[arg(long, default_value_t = 1.0)]
    max_blur: f32,
    /// The camera the frames are rendered through.
    #[arg(long, value_enum, default_value_t = CameraArg::Ideal)]
    camera: CameraArg,
    #[command(flatten)]
    out: Output,
}

pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    let plot_ext = a.out.check()?.map(|f| f.extension());
    super::check_scene(a.marker_size, a.frames)?;
    if !(a.step.is_finite() && a.step >= 0.01) {
        bail!("--step must be at least 0.01 m (got {})", a.step);
    }
    if !(a.max_distance.is_finite() && (0.3..=100.0).contains(&a.max_distance)) {
        bail!(
            "--max-distance must be 0.3 to 100 m (got {})",
            a.max_distance
        );
    }
    if !(a.distance.is_finite() && a.distance > 0.05 && a.distance <= 100.0) {
        bail!("--distance must be 0.05 to 100 m (got {})", a.distance);
    }
    for (n, v) in [("--max-noise", a.max_noise), ("--max-blur", a.max_blur)] {
        if !(v.is_finite() && (0.0..=100.0).contains(&v)) {
            bail!("{n} must be 0 to 100 (got {v})");
        }
    }
    let sweep = match a.sweep {
        SweepArg::Distance => Sweep::Distance,
        SweepArg::Light => Sweep::Light,
        SweepArg::Angle => Sweep::Angle,
    };
    let cfg = RangeConfig {
        sweep,
        marker_size_m: a.marker_size,
        grid: a.grid,
        frames_per_step: a.frames,
        distance_range: (0.3, a.max_distance, a.step),
        fixed_distance_m: a.distance,
        max_noise: a.max_noise,
        max_blur: a.max_blur,
        realism: match a.camera {
            CameraArg::Ideal => None,
            CameraArg::Realistic => Some(hopdrone::render::Realism::tello()),
        },
        seed: a.out.seed,
        ..RangeConfig::default()
    };
    let total = (cfg.points().len() * cfg.frames_per_step) as u64;
    let bar = bar(total, &format!("frames ({} sweep)", sweep.name()));
    let det = DetectorConfig::for_grid(a.grid);
    let started = std::time::Instant::now();
    let results = range::run(&cfg, &det, &|| bar.inc(1));
    bar.finish_and_clear();
    let csv = range::to_csv(sweep, &results);
    a.out.write_csv_text(&csv)?;
    if let Some(path) = &a.out.plot {
        let params: Vec<&str> = {
            let mut v: Vec<&str> = Vec::new();
            for r in &results {
                if !v.contains(&r.point.param) {
                    v.push(r.point.param);
                }
            }
            v
        };
        let stem = path.with_extension("");
        for param in &params {
            // One chart per swept parameter (the angle sweep has two: -roll and -tilt).
            let suffix = if params.len() > 1 {
                format!("-{}", param.trim_end_matches("_deg"))
            } else {
                String::new()
            };
            let ext = plot_ext.unwrap_or("svg");
            let rate_path = PathBuf::from(format!("{}{suffix}.{ext}", stem.display()));
            let false_path = PathBuf::from(format!("{}{suffix}-false.{ext}", stem.display()));
            let x_label = x_label(param);
            line_chart_with(
                &rate_path,
                &format!(
                    "Detection of a {:.0} cm {} marker ({} frames per point)",
                    a.marker_size * 100.0,
                    a.grid,
                    a.frames
                ),
                x_label,
                "rate (solid: detected, dashed: exact bits)",
                &range::rate_lines(&results, param),
                &ChartOptions {
                    y_range: Some((0.0, 1.02)),
                    colour_by_group: true,
                    legend: Legend::LowerMiddle,
                    ..ChartOptions::default()
                },
            )?;
            let fl = range::false_lines(&results, param);
            let ymax = fl
                .iter()
                .flat_map(|l| l.points.iter().map(|p| p.1))
                .fold(0.0f64, f64::max)
                .max(1.0);
            line_chart_with(
                &false_path,
                "False detections per frame",
                x_label,
                "false detections per frame",
                &fl,
                &ChartOptions {
                    y_range: Some((0.0, ymax * 1.05)),
                    legend: Legend::UpperRight,
                    ..ChartOptions::default()
                },
            )?;
            eprintln!("wrote {} and {}", rate_path.display(), false_path.display());
        }
    }
    print_summary(&results);
    eprintln!(
        "{} frames in {:.1} s",
        total,
        started.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}

fn x_label(param: &str) -> &'static str {
    match param {
        "distance_m" => "distance (m)",
        "exposure" => "exposure (-1 very dark, 0 normal, +1 washed out)",
        "roll_deg" => "in-plane rotation (degrees)",
        _ => "out-of-plane tilt (degrees)",
    }
}

/// Per background and parameter: the range of x where detection stays at 100 %, total false
/// detections.
fn print_summary(results: &[range::StepResult]) {
    let mut keys: Vec<(&str, &str)> = Vec::new();
    for r in results {
        if !keys.contains(&(r.point.param, r.background)) {
            keys.push((r.point.param, r.background));
        }
    }
    for (param, bg) in keys {
        let rows: Vec<&range::StepResult> = results
            .iter()
            .filter(|r| r.point.param == param && r.background == bg)
            .collect();
        let frames: usize = rows.iter().map(|r| r.in_frame).sum();
        let exact: usize = rows.iter().map(|r| r.exact).sum();
        let detected: usize = rows.iter().map(|r| r.detected).sum();
        let false_det: usize = rows.iter().map(|r| r.false_detections).sum();
        // The longest unbroken run of sweep points where every in-frame frame was read exactly.
        let fits: Vec<&&range::StepResult> = rows.iter().filter(|r| r.in_frame > 0).collect();
        let (mut best, mut start) = (None::<(usize, usize)>, None::<usize>);
        for (i, r) in fits.iter().enumerate() {
            if r.exact == r.in_frame {
                let s0 = *start.get_or_insert(i);
                if best.is_none_or(|(a, b)| i - s0 > b - a) {
                    best = Some((s0, i));
                }
            } else {
                start = None;
            }
        }
        let span = match best {
            None => "never 100 % exact".to_string(),
            Some((a, b)) => format!(
                "100 % exact over {param} {:.2}..{:.2}{}",
                fits[a].point.x,
                fits[b].point.x,
                match fits.get(b + 1) {
                    Some(m) => format!(
                        ", next point {:.2} misses ({:.1} px per cell)",
                        m.point.x,
                        m.mean_px_per_cell()
                    ),
                    None => String::new(),
                }
            ),
        };
        // The headline range: every point up to here reads at least 95 % of frames exactly.
        let reach = match param {
            "distance_m" => match fits.iter().take_while(|r| r.exact_rate() >= 0.95).last() {
                Some(r) => format!("; >= 95 % exact up to {:.2} m", r.point.x),
                None => "; under 95 % exact from the first distance".to_string(),
            },
            _ => String::new(),
        };
        eprintln!(
            "{bg:>8} {param}: detected {detected}/{frames}, exact {exact}/{frames}, \
             false detections {false_det}; {span}{reach}"
        );
    }
}
