//! Writes the frames every peer reads, as grey PNGs, and their manifest `frames.json`:
//! - `render-10x10/`: `hopdrone experiment pose`'s rendered Tello frames (960×720, the Tello's
//!   lens, clutter, sensor noise σ = 2, blur ≤ 0.6 px), one per (distance 0.3–5 m, angle 0–70°),
//!   each with one random 10×10 hopdrone marker 20 cm across: the product's case, which no peer
//!   decodes with its own dictionaries (OpenCV gets a dictionary of these codes);
//! - `render-tag36h11/`: the same scenes with 6×6 grids holding tag36h11 codes (a hopdrone
//!   marker with 6×6 cells and its white quiet zone *is* a tag36h11 tag), which every peer reads;
//! - `photos/`: the real photos (`truth.json`), converted to grey once here so that every peer
//!   sees the same pixels.
//!
//! `prepare --photos DIR --out DIR [--frames N]` (N frames per (distance, angle), default 1).

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use hopdrone::experiment::pose::PoseConfig;
use hopdrone::{BitGrid, GridSize};
use hopdrone_peers::{tag36h11_by_id, Args, Frame, Manifest, Marker};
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
            })
        })
        .collect()
}

fn main() {
    let mut photos = PathBuf::from("testdata/realphotos");
    let mut out = PathBuf::from("target/peers-frames");
    let mut frames = 1;
    let mut args = Args::new("prepare", "[--photos DIR] [--out DIR] [--frames N]");
    while let Some(a) = args.next() {
        match a.as_str() {
            "--photos" => photos = args.value("--photos").into(),
            "--out" => out = args.value("--out").into(),
            "--frames" => frames = args.parsed("--frames"),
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
        "prepare: {} frames ({} render-10x10, {} render-tag36h11, {} photos) in {}",
        manifest.frames.len(),
        count("render-10x10"),
        count("render-tag36h11"),
        count("photos"),
        out.display()
    );
}
