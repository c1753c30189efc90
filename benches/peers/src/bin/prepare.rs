//! Writes the frames every peer reads, as grey PNGs, and their manifest `frames.json`:
//! - `render-10x10/`: `hopdrone experiment pose`'s rendered Tello frames (960×720, the Tello's
//!   lens, clutter, sensor noise σ = 2, blur ≤ 0.6 px), one per (distance 0.3–5 m, angle 0–70°),
//!   each with one random 10×10 hopdrone marker 20 cm across: the product's case, which no peer
//!   decodes with its own dictionaries (OpenCV gets a dictionary of these codes);
//! - `render-tag36h11/`: the same scenes with 6×6 grids holding tag36h11 codes (a hopdrone
//!   marker with 6×6 cells and its white quiet zone *is* a tag36h11 tag), which every peer reads;
//! - `clutter-10x10/`: renders none of us tuned on, for speed: the Tello's lens and its whole
//!   realistic camera (sensor noise at 0.3–1 of a well-lit room, defocus, a motion streak of
//!   0–4 px, H.264), a busy clutter background, light with a gradient, and two to four random
//!   10×10 markers of 20 cm at 1–3.5 m, tilted up to 50°, one per quarter of the frame;
//! - `photos/`: the real photos (`truth.json`), converted to grey once here so that every peer
//!   sees the same pixels;
//! - in a second manifest, `envelope.json`: `hopdrone experiment envelope`'s frames
//!   (`hopdrone::experiment::envelope`, the same pixels for the same seed) with a 6×6 grid
//!   holding tag36h11 codes (`envelope-tag36h11/`) and ArUco DICT_6X6_250 codes
//!   (`envelope-aruco6x6/`, the codes in OpenCV's id order from `aruco.py --codes`, checked
//!   against `truth.json`'s set).
//!
//! `prepare --photos DIR --out DIR [--frames N] [--clutter-frames N] [--envelope-frames N]
//! [--quick-envelope] [--aruco-codes FILE] [--seed S]` (N frames per (distance, angle), default 1;
//! clutter frames, default 40; frames per envelope point, default 10, 0 for none: needs
//! `--aruco-codes`; `--quick-envelope`: the quick envelope's values).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hopdrone::experiment::envelope::EnvelopeConfig;
use hopdrone::experiment::pose::PoseConfig;
use hopdrone::render::{Background, Camera, Lighting, MarkerPlacement, Realism, Scene};
use hopdrone::{BitGrid, GridSize};
use hopdrone_peers::{tag36h11_by_id, Args, Frame, Manifest, Marker};
use rand::{Rng, SeedableRng};
use rayon::prelude::*;

fn find_files(dir: &Path, out: &mut BTreeMap<String, PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            find_files(&p, out);
        } else if let Some(name) = p.file_name().and_then(|n| n.to_str()) {
            out.insert(name.to_string(), p.clone());
        }
    }
}

fn grid_of(family: &str) -> (usize, usize) {
    match family {
        "aruco5x5_1000" => (5, 5),
        "hopdrone10x10" => (10, 10),
        _ => (6, 6),
    }
}

fn rendered(
    set: &str,
    family: &str,
    cfg: &PoseConfig,
    code_of: &(dyn Fn(usize) -> Option<(u32, String)> + Sync),
    out: &Path,
) -> Vec<Frame> {
    std::fs::create_dir_all(out.join(set)).expect("create the output folder");
    let n = cfg.points().len();
    let jobs: Vec<(usize, usize)> = (0..n)
        .flat_map(|p| (0..cfg.frames).map(move |f| (p, f)))
        .collect();
    jobs.par_iter()
        .enumerate()
        .filter_map(|(i, &(p, f))| {
            let trial = cfg.trial(p, f);
            let mut scene = trial.scene;
            let id = match code_of(i) {
                Some((id, bits)) => {
                    scene.markers[0].grid = BitGrid::parse(cfg.grid, &bits).expect("code bits");
                    id
                }
                None => i as u32,
            };
            let r = scene.render();
            let t = &r.markers[0];
            if !t.visible {
                return None;
            }
            let file = format!("{set}/{i:03}.png");
            r.image
                .save(out.join(&file))
                .unwrap_or_else(|e| panic!("cannot write {file}: {e}"));
            let bits: String = t
                .grid
                .bits()
                .iter()
                .map(|&b| if b { '1' } else { '0' })
                .collect();
            Some(Frame {
                set: set.into(),
                file,
                name: format!("{:.2} m {:.0} deg #{f}", trial.distance_m, trial.angle_deg),
                family: family.into(),
                rows: cfg.grid.rows,
                cols: cfg.grid.cols,
                markers: vec![Marker {
                    id,
                    bits,
                    rows: cfg.grid.rows,
                    cols: cfg.grid.cols,
                    corners: t.corners.map(|c| [c.x as f64, c.y as f64]),
                    side_px: t.side_px as f64,
                }],
                condition: None,
                value: None,
            })
        })
        .collect()
}

fn bit_string(g: &BitGrid) -> String {
    g.bits()
        .iter()
        .map(|&b| if b { '1' } else { '0' })
        .collect()
}

/// The envelope's frames with `codes` (a family's codes in id order, 6×6): frame `i` holds code
/// `(37 i + 11) mod n`.
fn envelope_set(
    set: &str,
    family: &str,
    codes: &[String],
    cfg: &EnvelopeConfig,
    out: &Path,
) -> Vec<Frame> {
    std::fs::create_dir_all(out.join(set)).expect("create the output folder");
    let points = cfg.points();
    cfg.jobs()
        .par_iter()
        .enumerate()
        .map(|(i, &(p, f))| {
            let id = (i * 37 + 11) % codes.len();
            let code = BitGrid::parse(cfg.grid, &codes[id]).expect("code bits");
            let fr = cfg.frame(p, f, Some(&code)).expect("a point of the config");
            let file = format!("{set}/{i:04}.png");
            fr.image
                .save(out.join(&file))
                .unwrap_or_else(|e| panic!("cannot write {file}: {e}"));
            let t = &fr.truth;
            Frame {
                set: set.into(),
                file,
                name: format!("{} {} #{f}", points[p].condition.name(), points[p].value),
                family: family.into(),
                rows: cfg.grid.rows,
                cols: cfg.grid.cols,
                markers: vec![Marker {
                    id: id as u32,
                    bits: bit_string(&t.grid),
                    rows: cfg.grid.rows,
                    cols: cfg.grid.cols,
                    corners: t.corners.map(|c| [c.x as f64, c.y as f64]),
                    side_px: t.side_px as f64,
                }],
                condition: Some(points[p].condition.name().into()),
                value: Some(points[p].value),
            }
        })
        .collect()
}

/// The clutter set's scene `i` (see the module docs), or `None` when a marker left the frame
/// (the caller tries the next sub-seed).
fn clutter_scene(seed: u64, i: usize, attempt: u64) -> Option<(Scene, Vec<BitGrid>)> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(
        seed.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ ((i as u64) << 8 | attempt),
    );
    let camera = Camera::tello_calibrated();
    let grid = GridSize::DEFAULT;
    let n = rng.random_range(2..=4usize);
    let mut quarters = [0usize, 1, 2, 3];
    for k in (1..4).rev() {
        quarters.swap(k, rng.random_range(0..=k));
    }
    let (qw, qh) = (camera.width as f64 / 2.0, camera.height as f64 / 2.0);
    let mut scene = Scene::new()
        .camera(camera)
        .background(Background::Clutter {
            shapes: rng.random_range(40..=120),
        })
        .lighting(
            Lighting::levels(rng.random_range(0.0..50.0), rng.random_range(150.0..255.0))
                .with_gradient(
                    rng.random_range(-0.7..0.7) / 480.0,
                    rng.random_range(-0.7..0.7) / 360.0,
                ),
        )
        .realism(
            Realism::tello()
                .with_light(rng.random_range(0.3..=1.0))
                .with_motion(rng.random_range(0.0..=4.0), rng.random_range(0.0..180.0))
                .with_defocus(rng.random_range(0.4..=1.5)),
        )
        .seed(rng.random());
    let mut grids = Vec::new();
    for &q in quarters.iter().take(n) {
        let bits = (0..grid.cells()).map(|_| rng.random_bool(0.5)).collect();
        let g = BitGrid::new(grid, bits).expect("cells() bits");
        let d = rng.random_range(1.0..3.5);
        let side = camera.fx * 0.2 / d;
        // The centre inside its quarter, the marker and its quiet zone clear of the edges.
        let margin = side * 0.9;
        let span = |lo: f64, len: f64, rng: &mut rand_chacha::ChaCha8Rng| {
            let (a, b) = (lo + margin, lo + len - margin);
            if a < b {
                rng.random_range(a..b)
            } else {
                lo + len / 2.0
            }
        };
        let cx = span((q % 2) as f64 * qw, qw, &mut rng);
        let cy = span((q / 2) as f64 * qh, qh, &mut rng);
        let (tilt, dir) = (rng.random_range(0.0..50.0), rng.random_range(0.0..360.0f64));
        let (s, c) = dir.to_radians().sin_cos();
        scene = scene.marker(
            MarkerPlacement::at_distance(g.clone(), 0.2, d)
                .angles(tilt * c, tilt * s, rng.random_range(0.0..360.0))
                .offset(
                    (cx - camera.cx) / camera.fx * d,
                    (cy - camera.cy) / camera.fy * d,
                ),
        );
        grids.push(g);
    }
    let all_in = scene.truths().iter().all(|t| t.visible);
    all_in.then_some((scene, grids))
}

/// The clutter set: `frames` frames, the markers' ids counting on from `first_id` (their codes
/// join the `hopdrone10x10` list in that order).
fn clutter_set(frames: usize, seed: u64, first_id: usize, out: &Path) -> Vec<Frame> {
    let set = "clutter-10x10";
    std::fs::create_dir_all(out.join(set)).expect("create the output folder");
    let rendered: Vec<(String, Vec<Marker>)> = (0..frames)
        .into_par_iter()
        .map(|i| {
            let (scene, _) = (0..50)
                .find_map(|a| clutter_scene(seed, i, a))
                .expect("a clutter scene with every marker in view");
            let r = scene.render();
            let file = format!("{set}/{i:03}.png");
            r.image
                .save(out.join(&file))
                .unwrap_or_else(|e| panic!("cannot write {file}: {e}"));
            let markers = r
                .markers
                .iter()
                .map(|t| Marker {
                    id: 0,
                    bits: bit_string(&t.grid),
                    rows: t.grid.rows(),
                    cols: t.grid.cols(),
                    corners: t.corners.map(|c| [c.x as f64, c.y as f64]),
                    side_px: t.side_px as f64,
                })
                .collect();
            (file, markers)
        })
        .collect();
    let mut id = first_id;
    rendered
        .into_iter()
        .map(|(file, mut markers)| {
            for m in &mut markers {
                m.id = id as u32;
                id += 1;
            }
            Frame {
                set: set.into(),
                name: file.clone(),
                file,
                family: "hopdrone10x10".into(),
                rows: 10,
                cols: 10,
                markers,
                condition: None,
                value: None,
            }
        })
        .collect()
}

fn main() {
    let mut photos = PathBuf::from("testdata/realphotos");
    let mut out = PathBuf::from("target/peers-frames");
    let mut frames = 1;
    let mut clutter_frames = 40;
    let mut envelope_frames = 10;
    let mut quick_envelope = false;
    let mut aruco_codes: Option<PathBuf> = None;
    let mut seed = 1u64;
    let mut args = Args::new(
        "prepare",
        "[--photos DIR] [--out DIR] [--frames N] [--clutter-frames N] [--envelope-frames N] \
         [--quick-envelope] [--aruco-codes FILE] [--seed S]",
    );
    while let Some(a) = args.next() {
        match a.as_str() {
            "--photos" => photos = args.value("--photos").into(),
            "--out" => out = args.value("--out").into(),
            "--frames" => frames = args.parsed("--frames"),
            "--clutter-frames" => clutter_frames = args.parsed("--clutter-frames"),
            "--envelope-frames" => envelope_frames = args.parsed("--envelope-frames"),
            "--quick-envelope" => quick_envelope = true,
            "--aruco-codes" => aruco_codes = Some(args.value("--aruco-codes").into()),
            "--seed" => seed = args.parsed("--seed"),
            other => args.unknown(other),
        }
    }
    let truth_path = photos.join("truth.json");
    let truth: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(&truth_path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", truth_path.display())),
    )
    .unwrap_or_else(|e| panic!("{}: {e}", truth_path.display()));
    let mut codes: BTreeMap<String, Vec<String>> =
        serde_json::from_value(truth["codes"].clone()).expect("truth.json: codes");

    // Rendered sets.
    let cfg10 = PoseConfig {
        frames,
        ..PoseConfig::default()
    };
    let mut all = rendered("render-10x10", "hopdrone10x10", &cfg10, &|_| None, &out);
    codes.insert(
        "hopdrone10x10".into(),
        all.iter().map(|f| f.markers[0].bits.clone()).collect(),
    );
    // Ids index the codes of the rendered 10×10 set in manifest order.
    for (i, f) in all.iter_mut().enumerate() {
        f.markers[0].id = i as u32;
    }
    let tag = tag36h11_by_id();
    let known: std::collections::HashSet<&String> = codes["tag36h11"].iter().collect();
    let unknown = tag.iter().filter(|c| !known.contains(c)).count();
    if tag.len() != known.len() || unknown > 0 {
        eprintln!(
            "prepare: AprilTag's tag36h11 table ({} codes, {unknown} not in truth.json's {}) does not match truth.json",
            tag.len(),
            known.len()
        );
        std::process::exit(1);
    }
    let cfg6 = PoseConfig {
        frames,
        grid: GridSize::new(6, 6).expect("6x6"),
        ..PoseConfig::default()
    };
    let pick = move |i: usize| {
        let id = (i * 37 + 11) % tag.len();
        Some((id as u32, tag[id].clone()))
    };
    all.extend(rendered("render-tag36h11", "tag36h11", &cfg6, &pick, &out));
    let first = codes["hopdrone10x10"].len();
    let clutter = clutter_set(clutter_frames, seed, first, &out);
    for f in &clutter {
        let list = codes.get_mut("hopdrone10x10").expect("inserted above");
        list.extend(f.markers.iter().map(|m| m.bits.clone()));
    }
    all.extend(clutter);

    // The envelope, in its own manifest (its frames are timed with fewer calls).
    if envelope_frames > 0 {
        let Some(path) = &aruco_codes else {
            eprintln!(
                "prepare: --envelope-frames needs --aruco-codes FILE (aruco.py --codes FILE)"
            );
            std::process::exit(2);
        };
        let aruco: Vec<String> = serde_json::from_str(
            &std::fs::read_to_string(path)
                .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display())),
        )
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let want: std::collections::HashSet<&String> = codes
            .get("aruco6x6_250")
            .map(|v| v.iter().collect())
            .unwrap_or_default();
        let have: std::collections::HashSet<&String> = aruco.iter().collect();
        if aruco.len() != 250 || have != want {
            eprintln!(
                "prepare: {} holds {} ArUco 6x6 codes, {} of them in truth.json's aruco6x6_250 set of {}",
                path.display(),
                aruco.len(),
                have.intersection(&want).count(),
                want.len()
            );
            std::process::exit(1);
        }
        let grid6 = GridSize::new(6, 6).expect("6x6");
        let ecfg = EnvelopeConfig {
            seed,
            ..if quick_envelope {
                EnvelopeConfig::quick(grid6, envelope_frames)
            } else {
                EnvelopeConfig {
                    grid: grid6,
                    frames: envelope_frames,
                    ..EnvelopeConfig::default()
                }
            }
        };
        let mut env = envelope_set(
            "envelope-tag36h11",
            "tag36h11",
            &tag36h11_by_id(),
            &ecfg,
            &out,
        );
        env.extend(envelope_set(
            "envelope-aruco6x6",
            "aruco6x6_250",
            &aruco,
            &ecfg,
            &out,
        ));
        let n = env.len();
        let manifest = Manifest {
            codes: codes.clone(),
            frames: env,
        };
        let path = out.join("envelope.json");
        std::fs::write(&path, serde_json::to_string(&manifest).expect("serialise"))
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
        eprintln!(
            "prepare: {n} envelope frames ({} points × {envelope_frames} frames × 2 families) in {}",
            ecfg.points().len(),
            path.display()
        );
    }

    // Photos.
    let mut files = BTreeMap::new();
    find_files(&photos, &mut files);
    std::fs::create_dir_all(out.join("photos")).expect("create the output folder");
    let fams = truth["family"].as_object().expect("truth.json: family");
    let tframes = truth["frames"].as_object().expect("truth.json: frames");
    let mut missing = Vec::new();
    for (name, fam) in fams {
        let fam = fam.as_str().expect("family name");
        let Some(src) = files.get(name) else {
            missing.push(name.clone());
            continue;
        };
        let img = image::open(src)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", src.display()))
            .to_luma8();
        let file = format!("photos/{}.png", name.replace('.', "_"));
        img.save(out.join(&file))
            .unwrap_or_else(|e| panic!("cannot write {file}: {e}"));
        let markers: Vec<Marker> = serde_json::from_value(tframes[name].clone())
            .unwrap_or_else(|e| panic!("truth.json frames[{name}]: {e}"));
        let (rows, cols) = grid_of(fam);
        all.push(Frame {
            set: "photos".into(),
            file,
            name: name.clone(),
            family: fam.into(),
            rows,
            cols,
            markers,
            condition: None,
            value: None,
        });
    }
    if !missing.is_empty() {
        eprintln!(
            "prepare: {} photo(s) of truth.json not found under {}: {} (left out)",
            missing.len(),
            photos.display(),
            missing.join(", ")
        );
    }
    let manifest = Manifest { codes, frames: all };
    let path = out.join("frames.json");
    std::fs::write(&path, serde_json::to_string(&manifest).expect("serialise"))
        .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
    let count = |s: &str| manifest.frames.iter().filter(|f| f.set == s).count();
    eprintln!(
        "prepare: {} frames ({} render-10x10, {} render-tag36h11, {} clutter-10x10, {} photos) in {}",
        manifest.frames.len(),
        count("render-10x10"),
        count("render-tag36h11"),
        count("clutter-10x10"),
        count("photos"),
        out.display()
    );
}
