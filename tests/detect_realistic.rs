//! The detector through the realistic camera (`render::realism`): sensor noise that grows as the
//! light falls, defocus, motion blur, vignetting, lens distortion, and JPEG or the Tello's H.264.
//! Small markers (2 to 3 px per cell, the border included) in frames from 320×240 to 4000×3000.

mod common_detect;

use common_detect::*;
use hopdrone::detect::{Detection, Detector, DetectorConfig, SmallSearch};
use hopdrone::render::background::Background;
use hopdrone::render::scene::{Camera, MarkerPlacement, RenderedScene, Scene};
use hopdrone::render::Realism;
use hopdrone::GridSize;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;

/// A `w×h` frame (the Tello's field of view) with `n` markers of `grid` at `ppc` to 1.1·`ppc`
/// pixels per cell in the image (mean side over cells), turned by up to 30° about either axis
/// and any roll, on clutter, seen through `realism` with Gaussian blur `blur` px on top.
#[allow(clippy::too_many_arguments)]
pub fn small_scene(
    w: u32,
    h: u32,
    grid: GridSize,
    ppc: f32,
    n: usize,
    blur: f32,
    realism: Realism,
    seed: u64,
) -> RenderedScene {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cam = Camera::tello_scaled(w, h);
    let cells = (grid.cols + 2) as f64;
    let mut scene = Scene::new()
        .camera(cam)
        .background(Background::clutter())
        .blur(blur)
        .realism(realism)
        .seed(seed);
    // One marker per cell of a loose grid over the frame, so that they never overlap.
    let cols = (n as f64).sqrt().ceil() as usize;
    let rows = n.div_ceil(cols);
    for i in 0..n {
        let target = ppc as f64 * rng.random_range(1.0..1.1);
        let (gx, gy) = ((i % cols) as f64 + 0.5, (i / cols) as f64 + 0.5);
        let px = (gx / cols as f64 - 0.5) * w as f64 * 0.8
            + rng.random_range(-0.05..0.05) * w as f64 / cols as f64;
        let py = (gy / rows as f64 - 0.5) * h as f64 * 0.8
            + rng.random_range(-0.05..0.05) * h as f64 / rows as f64;
        let angles = (
            rng.random_range(-30.0..30.0),
            rng.random_range(-30.0..30.0),
            rng.random_range(0.0..360.0),
        );
        let g = random_grid(grid, seed * 31 + i as u64);
        let place = |d: f64| {
            MarkerPlacement::at_distance(g.clone(), 0.2, d)
                .angles(angles.0, angles.1, angles.2)
                .offset(px * d / cam.fx, py * d / cam.fy)
        };
        // Distance for the wanted size in the image (the tilt shortens the sides), by two
        // corrections of a first guess.
        let mut d = cam.fx * 0.2 / (target * cells);
        for _ in 0..2 {
            let t = Scene::new().camera(cam).marker(place(d)).truths();
            d *= t[0].px_per_cell as f64 / target;
        }
        scene = scene.marker(place(d));
    }
    scene.render()
}

/// Markers visible, markers read exactly (bits right, corners within half a cell), and
/// detections matching no marker.
pub fn count(dets: &[Detection], r: &RenderedScene) -> (usize, usize, usize) {
    let visible: Vec<_> = r.markers.iter().filter(|t| t.visible).collect();
    let read = visible
        .iter()
        .filter(|t| {
            dets.iter()
                .any(|d| compare(d, t).is_some_and(|(_, e)| e < 0.5 * t.px_per_cell))
        })
        .count();
    let wrong = dets
        .iter()
        .filter(|d| !visible.iter().any(|t| compare(d, t).is_some()))
        .count();
    (visible.len(), read, wrong)
}

/// The sensor alone: noise that follows the light (a well-lit room), no compression.
fn sensor() -> Realism {
    Realism {
        full_well_e: 2000.0,
        read_noise_e: 3.0,
        ..Realism::default()
    }
}

/// Frame `s` (0..12) of the design comparison: 960×720, four markers, blur σ 0.5–1 px.
fn design_frame(grid: GridSize, ppc: f32, s: u64) -> RenderedScene {
    let blur = 0.5 + (s % 3) as f32 * 0.25;
    small_scene(960, 720, grid, ppc, 4, blur, sensor(), 100 + s)
}

/// Recall and time of each small-marker search design on renders (`--ignored --nocapture`):
/// the measurement behind the default `small_search`.
#[test]
#[ignore]
fn compare_small_marker_search_designs() {
    // Exploration: DETECTOR_TOML=file applies other settings to every design.
    let base = match std::env::var("DETECTOR_TOML") {
        Ok(p) => DetectorConfig::from_toml(&std::fs::read_to_string(p).unwrap()).unwrap(),
        Err(_) => DetectorConfig::default(),
    };
    let designs: [(&str, DetectorConfig); 5] = [
        (
            "decimate 2, no small search",
            DetectorConfig {
                decimate: 2,
                small_search: SmallSearch::Off,
                ..base.clone()
            },
        ),
        (
            "decimate 2, full-res fallback",
            DetectorConfig {
                decimate: 2,
                small_search: SmallSearch::Fallback,
                ..base.clone()
            },
        ),
        (
            "decimate 2 + full-res pass",
            DetectorConfig {
                decimate: 2,
                small_search: SmallSearch::Full,
                ..base.clone()
            },
        ),
        (
            "decimate 2 + windows (default)",
            DetectorConfig {
                decimate: 2,
                ..base.clone()
            },
        ),
        (
            "full resolution (decimate 1)",
            DetectorConfig {
                decimate: 1,
                ..base.clone()
            },
        ),
    ];
    for grid in [GridSize::DEFAULT, GridSize::new(6, 6).unwrap()] {
        for ppc in [2.0f32, 2.5, 3.0, 4.0] {
            let frames: Vec<RenderedScene> = (0..12u64)
                .into_par_iter()
                .map(|s| design_frame(grid, ppc, s))
                .collect();
            for (name, cfg) in &designs {
                let det = Detector::new(DetectorConfig {
                    grid,
                    ..cfg.clone()
                });
                let (mut vis, mut read, mut wrong) = (0, 0, 0);
                let mut ms = Vec::new();
                for r in &frames {
                    let (d, t) = det.detect_timed(&r.image);
                    let c = count(&d, r);
                    vis += c.0;
                    read += c.1;
                    wrong += c.2;
                    ms.push(t.total.as_secs_f64() * 1e3);
                }
                ms.sort_by(f64::total_cmp);
                println!(
                    "{grid} {ppc} px/cell  {name:<32} read {read:>3}/{vis:<3} wrong {wrong}  median {:.2} ms",
                    ms[ms.len() / 2]
                );
            }
        }
    }
}

/// Why small rendered markers are missed (`--ignored --nocapture`, `PPC=2.0 GRID=10x10`): for
/// each miss, what became of the nearest candidate and whether the marker decodes at its true
/// corners.
#[test]
#[ignore]
fn diagnose_small_marker_misses() {
    use hopdrone::detect::decode::DecodeParams;
    use hopdrone::experiment::photos::corner_match;
    let ppc: f32 = std::env::var("PPC")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2.0);
    let grid: GridSize = std::env::var("GRID")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(GridSize::DEFAULT);
    let dec: u32 = std::env::var("DECIMATE")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    let cfg = DetectorConfig {
        decimate: dec,
        ..DetectorConfig::for_grid(grid)
    };
    let det = Detector::new(cfg.clone());
    let prm = DecodeParams::from_config(&cfg);
    for s in 0..12u64 {
        let blur = 0.5 + (s % 3) as f32 * 0.25;
        let r = design_frame(grid, ppc, s);
        let (d, _, trace) = det.detect_traced(&r.image);
        for t in r.markers.iter().filter(|t| t.visible) {
            if d.iter().any(|x| compare(x, t).is_some()) {
                continue;
            }
            let near = trace
                .candidates
                .iter()
                .map(|k| (corner_match(&k.refined, &t.corners).0, k))
                .min_by(|a, b| a.0.total_cmp(&b.0))
                .filter(|(e, _)| *e < 0.5 * t.side_px);
            let what = match near {
                None => "no candidate".to_string(),
                Some((e, k)) => format!(
                    "{:?}, corners {e:.2} px off",
                    k.outcome.as_ref().map(|d| d.bits == t.grid).map_err(|e| *e)
                ),
            };
            let oracle = hopdrone::detect::read_quad(
                &r.image,
                &t.corners,
                grid,
                &prm,
                &mut Default::default(),
            );
            let oracle = oracle.map(|o| (0..4).any(|k| o.bits == t.grid.rotated(k)));
            println!(
                "seed {} blur {blur} {:.2} px/cell at {:?}: {what}; at the true corners {oracle:?}",
                100 + s,
                t.px_per_cell,
                t.corners[0]
            );
            if let Ok(dir) = std::env::var("OUT") {
                r.image.save(format!("{dir}/diag-{}.png", 100 + s)).unwrap();
            }
        }
    }
}

/// Writes a few realistic frames for looking at (`--ignored`, `OUT=dir`).
#[test]
#[ignore]
fn write_realistic_frames() {
    let dir = std::env::var("OUT").unwrap_or("/tmp".into());
    for (i, d) in [2.0, 4.0, 7.0].into_iter().enumerate() {
        let g = random_grid(GridSize::DEFAULT, i as u64);
        let r = Scene::new()
            .realistic_tello()
            .marker(MarkerPlacement::at_distance(g, 0.2, d).angles(20.0, 0.0, 5.0))
            .background(Background::clutter())
            .seed(i as u64)
            .render();
        r.image.save(format!("{dir}/real-{d}m.png")).unwrap();
    }
    let r = small_scene(960, 720, GridSize::DEFAULT, 2.0, 4, 1.0, sensor(), 5);
    r.image.save(format!("{dir}/small-2ppc.png")).unwrap();
    // Frames whose markers the default detector misses, for --debug-dir.
    for grid in [GridSize::DEFAULT, GridSize::new(6, 6).unwrap()] {
        let det = Detector::new(DetectorConfig::for_grid(grid));
        for ppc in [3.0f32] {
            for s in 0..12u64 {
                let r = design_frame(grid, ppc, s);
                let d = det.detect(&r.image);
                let c = count(&d, &r);
                if c.1 < c.0 || c.2 > 0 {
                    println!(
                        "miss: {grid} {ppc} seed {} read {}/{} wrong {}",
                        100 + s,
                        c.1,
                        c.0,
                        c.2
                    );
                    for t in r.markers.iter().filter(|t| t.visible) {
                        let ok = d.iter().any(|x| compare(x, t).is_some());
                        println!(
                            "   marker at {:?} {:.2} px/cell read {ok}",
                            t.corners[0], t.px_per_cell
                        );
                    }
                    r.image
                        .save(format!("{dir}/miss-{grid}-{ppc}-{}.png", 100 + s))
                        .unwrap();
                }
            }
        }
    }
}

/// What the small-marker search's light gate (`small_require_light`, `src/detect/blob.rs`)
/// costs in reads and saves in windows (`--ignored --nocapture`): 300 renders of one small
/// marker (1.8–4.2 px per cell, yaw ±65°, pitch ±40°, blur σ ≤ 1 px, half through a 108° lens,
/// clutter behind) read with the gate on and off, for markers of random bits and of one and two
/// white cells. The figures docs/detection.md gives ("Speed").
#[test]
#[ignore]
fn light_gate_sweep() {
    let mut checked = 0;
    for white in [None, Some(1), Some(2)] {
        let rows: Vec<GateTrial> = (0..300u64)
            .into_par_iter()
            .map(|trial| gate_trial(trial, white))
            .collect();
        let read_on = rows.iter().filter(|r| r.read_on).count();
        let read_off = rows.iter().filter(|r| r.read_off).count();
        let lost = rows.iter().filter(|r| r.read_off && !r.read_on).count();
        for r in rows.iter().filter(|r| r.read_off && !r.read_on) {
            println!("  lost: {}", r.what);
        }
        let w_on: usize = rows.iter().map(|r| r.windows_on).sum();
        let w_off: usize = rows.iter().map(|r| r.windows_off).sum();
        println!(
            "white cells {white:?}: read {read_on} with the gate, {read_off} without ({lost} lost); windows {w_on} against {w_off}",
        );
        assert!(
            read_off > 200,
            "the sweep reads most markers without the gate"
        );
        assert!(w_on < w_off, "the gate skips windows");
        if white.is_none() {
            assert_eq!(lost, 0, "no marker of random bits is lost");
        }
        checked += rows.len();
    }
    assert_eq!(checked, 900);
}

/// What one render of [`light_gate_sweep`] gave with the light gate on and off.
struct GateTrial {
    read_on: bool,
    read_off: bool,
    windows_on: usize,
    windows_off: usize,
    /// The marker and its view, to name a lost one.
    what: String,
}

/// One render of [`light_gate_sweep`].
fn gate_trial(trial: u64, white: Option<usize>) -> GateTrial {
    let mut rng = ChaCha8Rng::seed_from_u64(trial ^ 0x5eed);
    let (rows, cols) = if trial.is_multiple_of(3) {
        (6, 6)
    } else {
        (10, 10)
    };
    let size = GridSize::new(rows, cols).unwrap();
    let bits: Vec<bool> = match white {
        None => (0..size.cells()).map(|_| rng.random::<bool>()).collect(),
        Some(k) => {
            let mut b = vec![false; size.cells()];
            while b.iter().filter(|&&v| v).count() < k {
                b[rng.random_range(0..size.cells())] = true;
            }
            b
        }
    };
    let grid = hopdrone::BitGrid::new(size, bits).unwrap();
    let f = if trial % 2 == 1 { 350.0 } else { 921.0 };
    let cam = if trial % 2 == 1 {
        Camera::pinhole(960, 720, f, f, 480.0, 360.0)
    } else {
        Camera::tello()
    };
    let px = rng.random_range(1.8..4.2) * (cols + 2) as f64;
    let dist = f * 0.2 / px;
    let (yaw, pitch) = (
        rng.random_range(-65.0f64..65.0),
        rng.random_range(-40.0f64..40.0),
    );
    // Pixels per cell across the marker's more foreshortened axis.
    let across = px / (cols + 2) as f64 * yaw.to_radians().cos().min(pitch.to_radians().cos());
    let what = format!(
        "trial {trial}, {rows}x{cols}, {:.1} px per cell head-on, {across:.1} across its tilt (yaw {yaw:.0}°, pitch {pitch:.0}°)",
        px / (cols + 2) as f64
    );
    let marker = MarkerPlacement::at_distance(grid.clone(), 0.2, dist)
        .angles(yaw, pitch, rng.random_range(-180.0..180.0))
        .offset(
            rng.random_range(-0.35..0.35) * dist * 960.0 / f,
            rng.random_range(-0.3..0.3) * dist * 720.0 / f,
        );
    let img = Scene::new()
        .camera(cam)
        .marker(marker)
        .background(Background::clutter())
        .noise(2.0)
        .blur(rng.random_range(0.0..1.0))
        .seed(trial)
        .render()
        .image;
    let read = |gate: bool| {
        let cfg = DetectorConfig {
            small_require_light: gate,
            ..DetectorConfig::for_grid(size)
        };
        let (dets, _, trace) = Detector::new(cfg).detect_traced(&img);
        let ok = dets
            .iter()
            .any(|d| (0..4).any(|k| d.bits == grid.rotated(k)));
        (ok, trace.windows.len())
    };
    let ((on, w_on), (off, w_off)) = (read(true), read(false));
    GateTrial {
        read_on: on,
        read_off: off,
        windows_on: w_on,
        windows_off: w_off,
        what,
    }
}
