//! Times hopdrone and the Rust/C peers on every frame of a manifest, one thread each, and prints
//! one JSON [`Record`] per (peer, frame) on stdout.
//!
//! Peers and what they read:
//! - `hopdrone`: `detect::Detector` with `DetectorConfig::for_grid` at the frame's grid
//!   (every family: it reads cells, recognition is a later stage);
//! - `apriltag3`: AprilTag 3 (the `apriltag` crate, bundled C), its defaults (decimate 2,
//!   refine edges, sharpening 0.25), one thread, tag36h11 with up to 2 corrected bits;
//!   `apriltag3-d1`: the same at decimate 1 (how `truth.json` was made);
//! - `kornia`: kornia-apriltag 0.2, its defaults, tag36h11;
//! - `locus`: locus-core 0.10, its defaults, one thread, tag36h11 and ArUco 6×6_250.
//!
//! Each is timed on the grey frame already in memory (loading and conversion excluded), one
//! warm-up call and `--reps` timed calls, interleaved frame by frame so that all see the same
//! machine load. `detect --manifest DIR/frames.json [--reps N] [--peers a,b,…] [--stages]
//! [--serve]` (`--stages`: hopdrone's per-stage medians per set on stderr, from
//! `Detector::detect_timed`, wall clock).
//!
//! `--serve` times no frame of its own accord: it reads frame file names (as the manifest gives
//! them), one per line on stdin, runs every peer on each, and answers with its records and a
//! line `END`. `aruco.py --paired` drives it, so that OpenCV and the Rust peers take turns frame
//! by frame and a spell of load on this shared machine falls on both sides alike.

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;

use hopdrone::detect::{Detector, DetectorConfig, StageTimes};
use hopdrone::GridSize;
use hopdrone_peers::{median, time, Args, Found, Frame, Manifest, Record};
use image::GrayImage;

trait Peer {
    fn name(&self) -> &str;
    fn reads(&self, family: &str) -> bool;
    /// Detects in `img`; `None` when this peer does not read `frame`'s family.
    fn run(
        &mut self,
        frame: &Frame,
        img: &GrayImage,
        reps: usize,
    ) -> Option<(f64, f64, Vec<Found>)>;
}

struct Hopdrone {
    detectors: HashMap<(usize, usize), Detector>,
    /// Per set, the stage times of every timed call (with `--stages`).
    stages: Option<std::rc::Rc<std::cell::RefCell<BTreeMap<String, Vec<StageTimes>>>>>,
}

impl Peer for Hopdrone {
    fn name(&self) -> &str {
        "hopdrone"
    }
    fn reads(&self, _: &str) -> bool {
        true
    }
    fn run(&mut self, f: &Frame, img: &GrayImage, reps: usize) -> Option<(f64, f64, Vec<Found>)> {
        let det = self.detectors.entry((f.rows, f.cols)).or_insert_with(|| {
            let grid = GridSize::new(f.rows, f.cols).expect("a valid grid");
            Detector::new(DetectorConfig::for_grid(grid))
        });
        let (cpu, wall, found) = time(reps, || det.detect(img));
        if let Some(stages) = &self.stages {
            let mut stages = stages.borrow_mut();
            let v = stages.entry(f.set.clone()).or_default();
            v.extend((0..reps.max(1)).map(|_| det.detect_timed(img).1));
        }
        let found = found
            .into_iter()
            .map(|d| Found {
                corners: d.corners.map(|c| [c.x as f64, c.y as f64]),
                id: None,
                bits: Some(
                    d.bits
                        .bits()
                        .iter()
                        .map(|&b| if b { '1' } else { '0' })
                        .collect(),
                ),
            })
            .collect();
        Some((cpu, wall, found))
    }
}

struct AprilTag3 {
    name: String,
    det: apriltag::Detector,
}

impl AprilTag3 {
    fn new(name: &str, decimate: f32) -> Self {
        let mut det = apriltag::Detector::builder()
            .add_family_bits(apriltag::Family::tag_36h11(), 2)
            .build()
            .expect("AprilTag detector");
        det.set_thread_number(1);
        det.set_decimation(decimate);
        AprilTag3 {
            name: name.into(),
            det,
        }
    }
}

impl Peer for AprilTag3 {
    fn name(&self) -> &str {
        &self.name
    }
    fn reads(&self, family: &str) -> bool {
        family == "tag36h11"
    }
    fn run(&mut self, _: &Frame, img: &GrayImage, reps: usize) -> Option<(f64, f64, Vec<Found>)> {
        let (w, h) = (img.width() as usize, img.height() as usize);
        let mut im = apriltag::Image::zeros_with_alignment(w, h, 96).expect("AprilTag image");
        let stride = im.stride();
        let dst = im.as_slice_mut();
        for (y, row) in img.as_raw().chunks_exact(w).enumerate() {
            dst[y * stride..y * stride + w].copy_from_slice(row);
        }
        let (cpu, wall, found) = time(reps, || self.det.detect(&im));
        let found = found
            .iter()
            .map(|d| Found {
                corners: d.corners(),
                id: Some(d.id() as u32),
                bits: None,
            })
            .collect();
        Some((cpu, wall, found))
    }
}

#[cfg(feature = "kornia")]
struct Kornia {
    decoders: HashMap<(usize, usize), kornia_apriltag::AprilTagDecoder>,
}

#[cfg(feature = "kornia")]
impl Peer for Kornia {
    fn name(&self) -> &str {
        "kornia"
    }
    fn reads(&self, family: &str) -> bool {
        family == "tag36h11"
    }
    fn run(&mut self, _: &Frame, img: &GrayImage, reps: usize) -> Option<(f64, f64, Vec<Found>)> {
        use kornia_apriltag::{family::TagFamilyKind, AprilTagDecoder, DecodeTagsConfig};
        use kornia_image::{Image, ImageSize};
        let size = ImageSize {
            width: img.width() as usize,
            height: img.height() as usize,
        };
        let dec = self
            .decoders
            .entry((size.width, size.height))
            .or_insert_with(|| {
                let cfg =
                    DecodeTagsConfig::new(vec![TagFamilyKind::Tag36H11]).expect("kornia config");
                AprilTagDecoder::new(cfg, size).expect("kornia decoder")
            });
        let im = Image::<u8, 1>::new(size, img.as_raw().clone()).expect("kornia image");
        let (cpu, wall, found) = time(reps, || {
            dec.clear();
            dec.decode(&im).expect("kornia decode")
        });
        let found = found
            .iter()
            .map(|d| Found {
                corners: d.quad.corners.map(|c| [c.x as f64, c.y as f64]),
                id: Some(d.id as u32),
                bits: None,
            })
            .collect();
        Some((cpu, wall, found))
    }
}

#[cfg(feature = "locus")]
struct Locus {
    detectors: HashMap<String, locus_core::Detector>,
}

#[cfg(feature = "locus")]
impl Peer for Locus {
    fn name(&self) -> &str {
        "locus"
    }
    fn reads(&self, family: &str) -> bool {
        matches!(family, "tag36h11" | "aruco6x6_250")
    }
    fn run(&mut self, f: &Frame, img: &GrayImage, reps: usize) -> Option<(f64, f64, Vec<Found>)> {
        use locus_core::config::TagFamily;
        let fam = match f.family.as_str() {
            "tag36h11" => TagFamily::AprilTag36h11,
            "aruco6x6_250" => TagFamily::ArUco6x6_250,
            _ => return None,
        };
        let det = self.detectors.entry(f.family.clone()).or_insert_with(|| {
            locus_core::Detector::builder()
                .with_family(fam)
                .with_threads(1)
                .build()
        });
        let (w, h) = (img.width() as usize, img.height() as usize);
        let view = locus_core::ImageView::new(img.as_raw(), w, h, w).expect("locus image");
        let (cpu, wall, found) = time(reps, || {
            det.detect(&view, None, None, false)
                .expect("locus detect")
                .reassemble_owned()
        });
        let found = found
            .iter()
            .map(|d| Found {
                corners: d.corners,
                id: Some(d.id),
                bits: None,
            })
            .collect();
        Some((cpu, wall, found))
    }
}

fn main() {
    let mut manifest = PathBuf::from("target/peers-frames/frames.json");
    let mut reps = 5;
    let mut only: Option<Vec<String>> = None;
    let mut stages = false;
    let mut serve = false;
    let mut args = Args::new(
        "detect",
        "[--manifest FILE] [--reps N] [--peers a,b] [--stages] [--serve]",
    );
    while let Some(a) = args.next() {
        match a.as_str() {
            "--manifest" => manifest = args.value("--manifest").into(),
            "--reps" => reps = args.parsed("--reps"),
            "--peers" => only = Some(args.value("--peers").split(',').map(String::from).collect()),
            "--stages" => stages = true,
            "--serve" => serve = true,
            other => args.unknown(other),
        }
    }
    // One thread for every peer, rayon users included.
    let _ = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build_global();
    let m = Manifest::load(&manifest).unwrap_or_else(|e| {
        eprintln!("detect: {e}");
        std::process::exit(2)
    });
    let dir = manifest.parent().unwrap_or(std::path::Path::new("."));
    let stage_log = stages.then(|| std::rc::Rc::new(std::cell::RefCell::new(BTreeMap::new())));
    let mut peers: Vec<Box<dyn Peer>> = vec![
        Box::new(Hopdrone {
            detectors: HashMap::new(),
            stages: stage_log.clone(),
        }),
        Box::new(AprilTag3::new("apriltag3", 2.0)),
        Box::new(AprilTag3::new("apriltag3-d1", 1.0)),
    ];
    #[cfg(feature = "kornia")]
    peers.push(Box::new(Kornia {
        decoders: HashMap::new(),
    }));
    #[cfg(feature = "locus")]
    peers.push(Box::new(Locus {
        detectors: HashMap::new(),
    }));
    if let Some(only) = &only {
        peers.retain(|p| only.iter().any(|o| o == p.name()));
    }
    let run_frame = |peers: &mut Vec<Box<dyn Peer>>, f: &Frame| {
        let path = dir.join(&f.file);
        let img = image::open(&path)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()))
            .to_luma8();
        for p in peers.iter_mut() {
            if !p.reads(&f.family) {
                continue;
            }
            if let Some((cpu_ms, wall_ms, found)) = p.run(f, &img, reps) {
                let rec = Record {
                    peer: p.name().into(),
                    set: f.set.clone(),
                    file: f.file.clone(),
                    cpu_ms,
                    wall_ms,
                    reps,
                    found,
                };
                println!("{}", serde_json::to_string(&rec).expect("serialise"));
            }
        }
    };
    if serve {
        use std::io::{BufRead, Write};
        for line in std::io::stdin().lock().lines() {
            let name = line.unwrap_or_else(|e| panic!("detect --serve: stdin: {e}"));
            let Some(f) = m.frames.iter().find(|f| f.file == name.trim()) else {
                eprintln!(
                    "detect --serve: no frame {name:?} in {}",
                    manifest.display()
                );
                std::process::exit(2)
            };
            run_frame(&mut peers, f);
            println!("END");
            std::io::stdout().flush().expect("stdout");
        }
    } else {
        for f in &m.frames {
            run_frame(&mut peers, f);
        }
    }
    if let Some(log) = stage_log {
        eprintln!("\nhopdrone stages (median ms over frames × calls, wall clock):\n");
        eprintln!("| set | calls | decimate | threshold | contours | quads | refine | decode | merge | total | candidates |");
        eprintln!("|---|---|---|---|---|---|---|---|---|---|---|");
        for (set, v) in log.borrow().iter() {
            let col = |g: fn(&StageTimes) -> f64| median(&mut v.iter().map(g).collect::<Vec<_>>());
            fn ms(d: std::time::Duration) -> f64 {
                d.as_secs_f64() * 1e3
            }
            eprintln!(
                "| {set} | {} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.3} | {:.0} |",
                v.len(),
                col(|t| ms(t.decimate)),
                col(|t| ms(t.threshold)),
                col(|t| ms(t.contours)),
                col(|t| ms(t.quads)),
                col(|t| ms(t.refine)),
                col(|t| ms(t.decode)),
                col(|t| ms(t.merge)),
                col(|t| ms(t.total)),
                col(|t| t.candidates as f64),
            );
        }
    }
}
