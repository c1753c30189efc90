//! `hopdrone experiment photos`: the detector on real photographs, scored against their truth.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Context;
use hopdrone::detect::{Detector, DetectorConfig};
use hopdrone::experiment::photos::{apriltag_family, corner_match, PhotoScore, PhotoSet, Read};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Folder with truth.json, groups.txt and the photos (testdata/realphotos or
    /// testdata/realphotos2).
    #[arg(default_value = "testdata/realphotos")]
    dir: PathBuf,
    /// Detector settings (TOML); the grid of each photo comes from groups.txt.
    #[arg(long, value_name = "FILE.toml")]
    config: Option<PathBuf>,
    /// Search decimation (overrides the settings; 0 = automatic).
    #[arg(long, value_name = "N")]
    decimate: Option<u32>,
    /// Timed calls per photo (the median CPU time is reported).
    #[arg(long, default_value_t = 5)]
    repeat: usize,
    /// List every missed marker (id, size, pixels per cell, centre, what became of it).
    #[arg(long)]
    misses: bool,
    /// With --misses: also decode each missed marker at its true corners (is it the corners or
    /// the reading that fails?).
    #[arg(long)]
    oracle: bool,
    /// With --misses: write each missed marker's nearest candidate, warped upright, here.
    #[arg(long, value_name = "DIR")]
    dump: Option<PathBuf>,
}

pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    let set = PhotoSet::load(&a.dir)?;
    let mut base = match &a.config {
        Some(p) => crate::cli::detector::load(p)?,
        None => DetectorConfig::default(),
    };
    if let Some(d) = a.decimate {
        base.decimate = d;
        base.validate()?;
    }
    let mut total = PhotoScore::default();
    let mut apriltag = PhotoScore::default();
    let mut total_ms = 0.0;
    let mut stages = hopdrone::detect::StageTimes::default();
    println!(
        "{:<42} {:>9} {:>5} {:>5} {:>5} {:>4} {:>7} {:>8}",
        "photo", "px/cell", "truth", "found", "wrong", "fp", "med err", "ms"
    );
    for photo in &set.photos {
        let path = set.path_of(photo);
        let img = image::open(&path)
            .with_context(|| format!("cannot read '{}'", path.display()))?
            .into_luma8();
        let det = Detector::new(DetectorConfig {
            grid: photo.grid,
            ..base.clone()
        });
        // Once to warm the buffers, then timed: the median CPU time of a few calls (wall clock
        // where the CPU clock is missing).
        let _ = det.detect(&img);
        let (found, times) = det.detect_timed(&img);
        let mut runs: Vec<f64> = (0..a.repeat.max(1))
            .map(|_| {
                let t0 = hopdrone::experiment::thread_cpu_ns();
                let (_, tm) = det.detect_timed(&img);
                match (t0, hopdrone::experiment::thread_cpu_ns()) {
                    (Some(a), Some(b)) => (b - a) as f64 / 1e6,
                    _ => tm.total.as_secs_f64() * 1e3,
                }
            })
            .collect();
        runs.sort_by(f64::total_cmp);
        let ms = runs[runs.len() / 2];
        total_ms += ms;
        stages.add(&times);
        let reads: Vec<Read> = found
            .iter()
            .map(|d| Read {
                corners: d.corners,
                bits: d.bits.clone(),
            })
            .collect();
        let s = set.score(photo, &reads);
        // The range of marker sizes in the photo, in pixels per cell (border included).
        let ppc = photo.markers.iter().map(|m| m.px_per_cell());
        let (lo, hi) = ppc.fold((f32::INFINITY, 0.0f32), |(a, b), v| (a.min(v), b.max(v)));
        let ppc = if photo.markers.is_empty() {
            "-".to_string()
        } else if hi - lo < 0.05 * hi {
            format!("{lo:.1}")
        } else {
            format!("{lo:.1}-{hi:.1}")
        };
        println!(
            "{:<42} {:>9} {:>5} {:>5} {:>5} {:>4} {:>7} {:>8.2}",
            photo.path,
            ppc,
            s.truth(),
            s.found(),
            s.wrong_reads,
            s.false_positives,
            s.median_corner_error()
                .map_or("-".to_string(), |e| format!("{e:.3}")),
            ms
        );
        if a.misses && !s.missed.is_empty() {
            let (_, _, trace) = det.detect_traced(&img);
            for &i in &s.missed {
                let m = &photo.markers[i];
                let c = m.corners.iter().copied().sum::<glam::Vec2>() / 4.0;
                // What became of the nearest candidate, if any came near.
                let near = trace
                    .candidates
                    .iter()
                    .map(|k| (corner_match(&k.refined, &m.corners).0, k))
                    .min_by(|a, b| a.0.total_cmp(&b.0))
                    .filter(|(d, _)| *d < 0.5 * m.side_px);
                if let (Some(dir), Some((_, k))) = (&a.dump, near) {
                    std::fs::create_dir_all(dir)?;
                    let stem = photo.path.replace('/', "_");
                    let pic = hopdrone::detect::debug::rectified_quad(
                        &img,
                        &k.refined,
                        photo.grid.rows,
                        photo.grid.cols,
                        2,
                        16,
                    );
                    pic.save(dir.join(format!("{stem}-id{}.png", m.id)))?;
                }
                let what = match near {
                    None => "no candidate".to_string(),
                    Some((d, k)) => match &k.outcome {
                        Ok(det) => format!(
                            "read other bits, corners {d:.2} px off, margin {:.2}",
                            det.margin
                        ),
                        Err(r) => format!("rejected {r:?}, corners {d:.2} px off"),
                    },
                };
                let what = if a.oracle {
                    let mut q = m.corners;
                    if hopdrone::detect::quad::signed_area2(&q) < 0.0 {
                        q.reverse();
                    }
                    let cfg = det.config();
                    let prm = hopdrone::detect::decode::DecodeParams::from_config(cfg);
                    let r = hopdrone::detect::read_quad(
                        &img,
                        &q,
                        cfg.grid,
                        &prm,
                        &mut Default::default(),
                    );
                    let ok = r
                        .as_ref()
                        .map(|d| (0..4).any(|k| d.bits == m.bits.rotated(k)));
                    format!("{what}; at the true corners: {:?}", ok.map_err(|e| *e))
                } else {
                    what
                };
                println!(
                    "    missed id {:>3}  {:>5.1} px  {:.2} px/cell  at ({:.0}, {:.0}): {what}",
                    m.id,
                    m.side_px,
                    m.px_per_cell(),
                    c.x,
                    c.y
                );
            }
        }
        total.add(&s);
        if apriltag_family(&photo.family) {
            apriltag.add(&s);
        }
    }
    let rate = |a: usize, b: usize| if b == 0 { 0.0 } else { a as f64 / b as f64 };
    println!(
        "total: {}/{} found ({:.3}); >= 2 px/cell {}/{} ({:.3}); < 2 px/cell {}/{} ({:.3}); \
         wrong reads {}; false positives {}; unlisted valid {}; median corner error {} \
         (AprilTag families: {}); {:.1} ms",
        total.found(),
        total.truth(),
        rate(total.found(), total.truth()),
        total.large_found,
        total.large,
        rate(total.large_found, total.large),
        total.small_found,
        total.small,
        rate(total.small_found, total.small),
        total.wrong_reads,
        total.false_positives,
        total.unlisted_valid,
        total
            .median_corner_error()
            .map_or("-".to_string(), |e| format!("{e:.3} px")),
        apriltag
            .median_corner_error()
            .map_or("-".to_string(), |e| format!("{e:.3} px")),
        total_ms
    );
    println!("(times: median thread CPU time per photo; stage totals below are wall clock)");
    println!("stage totals: {}", stages.summary());
    Ok(ExitCode::SUCCESS)
}
