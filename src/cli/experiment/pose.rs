//! `hopdrone experiment pose`: pose accuracy against distance and viewing angle on rendered
//! Tello frames.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::bail;
use hopdrone::camera::Camera;
use hopdrone::detect::DetectorConfig;
use hopdrone::experiment::plot::{line_chart_with, ChartOptions, Legend, Series};
use hopdrone::experiment::pose::{self, PoseConfig, Source, TrialOutcome};

use super::{bar, Output};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Printed marker size (outer edge of the black border), metres.
    #[arg(long, default_value_t = 0.2, value_parser = crate::cli::marker_size_arg)]
    marker_size: f64,
    /// Frames per (distance, angle) point.
    #[arg(long, default_value_t = 12)]
    frames: usize,
    /// Sensor noise of the rendered frames, σ in luma units.
    #[arg(long, default_value_t = 2.0)]
    noise: f32,
    /// σ of the noise added to the exact corners for the "noisy corners" curve, pixels.
    #[arg(long, default_value_t = 0.2)]
    corner_noise: f64,
    /// The camera that renders and that the estimate assumes: 'tello' (the published lens),
    /// 'tello-ideal' or a TOML file.
    #[arg(long, default_value = "tello")]
    camera: String,
    #[command(flatten)]
    out: Output,
}

pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    let plot_ext = a.out.check()?.map(|f| f.extension());
    super::check_scene(a.marker_size, a.frames)?;
    if !(a.noise.is_finite() && (0.0..=100.0).contains(&a.noise)) {
        bail!("--noise must be 0 to 100 (got {})", a.noise);
    }
    if !(a.corner_noise.is_finite() && (0.0..=50.0).contains(&a.corner_noise)) {
        bail!("--corner-noise must be 0 to 50 px (got {})", a.corner_noise);
    }
    let camera = Camera::from_arg(&a.camera)?;
    if camera.size().is_none() {
        bail!("the camera file must give width and height to render frames");
    }
    let cfg = PoseConfig {
        camera,
        marker_size_m: a.marker_size,
        frames: a.frames,
        noise: a.noise,
        corner_noise_px: a.corner_noise,
        seed: a.out.seed,
        ..PoseConfig::default()
    };
    let total = (cfg.points().len() * cfg.frames) as u64;
    let bar = bar(total, "frames");
    let started = std::time::Instant::now();
    let outcomes = pose::run(&cfg, &DetectorConfig::default(), &|| bar.inc(1));
    bar.finish_and_clear();
    a.out.write_csv_text(&pose::to_csv(&cfg, &outcomes))?;
    if let Some(path) = &a.out.plot {
        let ext = plot_ext.unwrap_or("svg");
        let stem = path.with_extension("");
        let by = |key: fn(&TrialOutcome) -> f64, xs: &[f64], f: fn(&pose::Summary) -> f64| {
            [Source::Detected, Source::NoisyCorners]
                .into_iter()
                .map(|src| Series {
                    name: if src == Source::NoisyCorners {
                        format!("exact corners + {} px noise", a.corner_noise)
                    } else {
                        "detected corners".into()
                    },
                    points: xs
                        .iter()
                        .map(|&x| {
                            let s = pose::summarize(outcomes.iter().filter(|o| key(o) == x), src);
                            (x, f(&s), None)
                        })
                        .filter(|p| p.1.is_finite())
                        .collect(),
                    dashed: src == Source::NoisyCorners,
                })
                .collect::<Vec<_>>()
        };
        let opts = ChartOptions {
            markers: true,
            legend: Legend::UpperRight,
            ..ChartOptions::default()
        };
        let charts: [(String, &str, &str, Vec<Series>); 3] = [
            (
                format!("{}.{ext}", stem.display()),
                "distance (m)",
                "median translation error (% of distance)",
                by(
                    |o| o.distance_m,
                    &cfg.distances_m,
                    |s| s.median_translation_pct,
                ),
            ),
            (
                format!("{}-rotation.{ext}", stem.display()),
                "distance (m)",
                "median rotation error (degrees)",
                by(
                    |o| o.distance_m,
                    &cfg.distances_m,
                    |s| s.median_rotation_deg,
                ),
            ),
            (
                format!("{}-angle.{ext}", stem.display()),
                "viewing angle (degrees)",
                "ambiguity resolved wrong (fraction of frames)",
                by(|o| o.angle_deg, &cfg.angles_deg, |s| s.ambiguity_wrong_rate),
            ),
        ];
        for (p, x, y, series) in charts {
            line_chart_with(
                &PathBuf::from(&p),
                &format!(
                    "Pose of a {:.0} cm marker through the '{}' camera ({} frames per point)",
                    a.marker_size * 100.0,
                    a.camera,
                    a.frames
                ),
                x,
                y,
                &series,
                &opts,
            )?;
            eprintln!("wrote {p}");
        }
    }
    for src in [Source::Detected, Source::NoisyCorners] {
        for (label, max_d, max_a) in [("0.3-3 m, <= 60 deg", 3.0, 60.0), ("all", 99.0, 90.0)] {
            let s = pose::summarize(
                outcomes
                    .iter()
                    .filter(|o| o.distance_m <= max_d && o.angle_deg <= max_a),
                src,
            );
            eprintln!(
                "{:>14} {label:>18}: posed {}/{} visible, translation median {:.2} cm = {:.3} % (p90 {:.3} %), rotation median {:.3} deg (p90 {:.3}), ambiguity wrong {:.2} %",
                src.name(),
                s.posed,
                s.visible,
                s.median_translation_cm,
                s.median_translation_pct,
                s.p90_translation_pct,
                s.median_rotation_deg,
                s.p90_rotation_deg,
                s.ambiguity_wrong_rate * 100.0
            );
        }
    }
    eprintln!("{total} frames in {:.1} s", started.elapsed().as_secs_f64());
    Ok(ExitCode::SUCCESS)
}
