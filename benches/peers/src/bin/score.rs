//! Scores the runners' records against the manifest's truth and prints the markdown table.
//!
//! A truth marker is **read** when a detection's centre lies within 30 % of its side (at least
//! 3 px) and carries its code: the same id (peers that decode a dictionary), or the same bits
//! up to a quarter turn (hopdrone, which reads cells). A detection there with another code is
//! **wrong**. A detection matching no truth marker is an **extra**; on renders (whose truth is
//! complete) every extra is a false positive; on photos (whose truth is what AprilTag 3 and
//! OpenCV found) an extra that carries a valid code of the family may be a real marker both
//! missed, so only extras with an invalid code count as false positives (`truth.json`'s rule),
//! and the valid ones are listed apart. FP = wrong + false-positive extras.
//!
//! Times are the median over frames of each frame's median CPU time per call; "hopdrone ÷ peer" compares
//! hopdrone's times on exactly the frames that peer ran: the ratio of medians (the renders'
//! target) and of totals (the photos' target).
//!
//! Envelope frames (`prepare`'s `envelope.json`) also get one table per condition: recall of each
//! peer at each value, per family, with wrong reads and false positives where there are any;
//! `--envelope-csv FILE` writes the same counts in `hopdrone experiment envelope`'s CSV columns
//! (reader = `peer family`), which `hopdrone experiment envelope --overlay FILE` draws beside
//! hopdrone's own curve.
//!
//! `score --manifest FILE [--per-photo] [--envelope-csv FILE] RECORDS.jsonl…` (`--per-photo`: a
//! table per photo too).

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;

use hopdrone_peers::{median, quantile, Args, Found, Frame, Manifest, Marker, Record};

fn rotate(bits: &str, rows: usize, cols: usize) -> (String, usize, usize) {
    let b: Vec<char> = bits.chars().collect();
    let mut out = String::with_capacity(b.len());
    // Quarter turn clockwise: new (i, j) = old (rows − 1 − j, i).
    for i in 0..cols {
        for j in 0..rows {
            out.push(b[(rows - 1 - j) * cols + i]);
        }
    }
    (out, cols, rows)
}

fn rotations(bits: &str, rows: usize, cols: usize) -> Vec<String> {
    let mut v = Vec::new();
    let (mut b, mut r, mut c) = (bits.to_string(), rows, cols);
    for _ in 0..4 {
        v.push(b.clone());
        (b, r, c) = rotate(&b, r, c);
    }
    v
}

fn centre(c: &[[f64; 2]; 4]) -> (f64, f64) {
    (
        c.iter().map(|p| p[0]).sum::<f64>() / 4.0,
        c.iter().map(|p| p[1]).sum::<f64>() / 4.0,
    )
}

/// Mean corner distance under the best cyclic order and winding.
fn corner_error(a: &[[f64; 2]; 4], b: &[[f64; 2]; 4]) -> f64 {
    let mut best = f64::INFINITY;
    for rev in [false, true] {
        for k in 0..4 {
            let e: f64 = (0..4)
                .map(|i| {
                    let j = if rev { (k + 4 - i) % 4 } else { (k + i) % 4 };
                    ((a[i][0] - b[j][0]).powi(2) + (a[i][1] - b[j][1]).powi(2)).sqrt()
                })
                .sum::<f64>()
                / 4.0;
            best = best.min(e);
        }
    }
    best
}

/// Every valid code of each family (bit strings).
struct Codes {
    sets: HashMap<String, std::collections::HashSet<String>>,
}

impl Codes {
    /// `f` carries `m`'s code: its id, or its bits up to a quarter turn.
    fn same(f: &Found, m: &Marker) -> bool {
        match (&f.id, &f.bits) {
            (Some(id), _) => *id == m.id,
            (None, Some(bits)) => rotations(bits, m.rows, m.cols).contains(&m.bits),
            (None, None) => false,
        }
    }

    /// `f` carries a valid code of `family` (a decoded id always is one).
    fn valid(&self, family: &str, f: &Found, frame: &Frame) -> bool {
        match (&f.id, &f.bits) {
            (Some(_), _) => true,
            (None, Some(bits)) => self.sets.get(family).is_some_and(|set| {
                rotations(bits, frame.rows, frame.cols)
                    .iter()
                    .any(|b| set.contains(b))
            }),
            (None, None) => false,
        }
    }
}

#[derive(Default)]
struct Tally {
    frames: usize,
    markers: usize,
    read: usize,
    wrong: usize,
    fp_extra: usize,
    valid_extra: usize,
    corner_err: Vec<f64>,
    ms: Vec<f64>,
    total_ms: f64,
    hop_ms: Vec<f64>,
    hop_total_ms: f64,
}

fn score_frame(t: &mut Tally, codes: &Codes, frame: &Frame, rec: &Record) {
    let truth: &[Marker] = &frame.markers;
    let mut used = vec![false; rec.found.len()];
    let rendered = !frame.set.starts_with("photos");
    for m in truth {
        let (cx, cy) = centre(&m.corners);
        let tol = (0.3 * m.side_px).max(3.0);
        let near: Vec<usize> = (0..rec.found.len())
            .filter(|&i| !used[i])
            .filter(|&i| {
                let (x, y) = centre(&rec.found[i].corners);
                ((x - cx).powi(2) + (y - cy).powi(2)).sqrt() <= tol
            })
            .collect();
        let right = near
            .iter()
            .copied()
            .find(|&i| Codes::same(&rec.found[i], m));
        if let Some(i) = right {
            used[i] = true;
            t.read += 1;
            t.corner_err
                .push(corner_error(&rec.found[i].corners, &m.corners));
        } else if let Some(&i) = near.first() {
            used[i] = true;
            t.wrong += 1;
        }
    }
    for (i, f) in rec.found.iter().enumerate() {
        if used[i] {
            continue;
        }
        let valid = codes.valid(&frame.family, f, frame);
        if !rendered && valid {
            t.valid_extra += 1;
        } else {
            t.fp_extra += 1;
        }
    }
    t.frames += 1;
    t.markers += truth.len();
    t.ms.push(rec.cpu_ms);
    t.total_ms += rec.cpu_ms;
}

fn main() {
    let mut manifest = PathBuf::from("target/peers-frames/frames.json");
    let mut inputs = Vec::new();
    let mut per_photo = false;
    let mut envelope_csv: Option<PathBuf> = None;
    let mut args = Args::new(
        "score",
        "[--manifest FILE] [--per-photo] [--envelope-csv FILE] RECORDS.jsonl...",
    );
    while let Some(a) = args.next() {
        match a.as_str() {
            "--manifest" => manifest = args.value("--manifest").into(),
            "--per-photo" => per_photo = true,
            "--envelope-csv" => envelope_csv = Some(args.value("--envelope-csv").into()),
            other if other.starts_with("--") => args.unknown(other),
            _ => inputs.push(PathBuf::from(a)),
        }
    }
    let m = Manifest::load(&manifest).unwrap_or_else(|e| {
        eprintln!("score: {e}");
        std::process::exit(2)
    });
    let codes = Codes {
        sets: m
            .codes
            .iter()
            .map(|(fam, v)| (fam.clone(), v.iter().cloned().collect()))
            .collect(),
    };
    let frames: HashMap<&str, &Frame> = m.frames.iter().map(|f| (f.file.as_str(), f)).collect();
    let mut records: Vec<Record> = Vec::new();
    for p in &inputs {
        let text = std::fs::read_to_string(p)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()));
        for (n, line) in text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty())
        {
            records.push(
                serde_json::from_str(line)
                    .unwrap_or_else(|e| panic!("{}:{}: {e}", p.display(), n + 1)),
            );
        }
    }
    let hop: HashMap<&str, f64> = records
        .iter()
        .filter(|r| r.peer == "hopdrone")
        .map(|r| (r.file.as_str(), r.cpu_ms))
        .collect();
    // (set, peer) → tally, in a fixed order.
    let mut tallies: BTreeMap<(String, usize, String), Tally> = BTreeMap::new();
    let order = [
        "hopdrone",
        "opencv-aruco",
        "opencv-aruco-subpix",
        "apriltag3",
        "apriltag3-d1",
        "kornia",
        "locus",
    ];
    let mut photo_cells: HashMap<(String, String), String> = HashMap::new();
    // (condition, set, peer rank, peer) → value → tally, for the envelope's frames.
    let mut envelope: BTreeMap<(String, String, usize, String), Vec<(f64, Tally)>> =
        BTreeMap::new();
    for r in &records {
        let Some(frame) = frames.get(r.file.as_str()) else {
            eprintln!("score: {} is not in the manifest (stale records?)", r.file);
            std::process::exit(2);
        };
        let rank = order
            .iter()
            .position(|p| *p == r.peer)
            .unwrap_or(order.len());
        let t = tallies
            .entry((r.set.clone(), rank, r.peer.clone()))
            .or_default();
        score_frame(t, &codes, frame, r);
        if let (Some(c), Some(v)) = (&frame.condition, frame.value) {
            let points = envelope
                .entry((c.clone(), r.set.clone(), rank, r.peer.clone()))
                .or_default();
            let i = match points.iter().position(|(x, _)| *x == v) {
                Some(i) => i,
                None => {
                    points.push((v, Tally::default()));
                    points.len() - 1
                }
            };
            score_frame(&mut points[i].1, &codes, frame, r);
        }
        if frame.set == "photos" {
            let mut one = Tally::default();
            score_frame(&mut one, &codes, frame, r);
            photo_cells.insert(
                (frame.name.clone(), r.peer.clone()),
                format!("{} ({:.1} ms)", one.read, r.cpu_ms)
                    + &if one.wrong + one.fp_extra > 0 {
                        format!(", {} FP", one.wrong + one.fp_extra)
                    } else {
                        String::new()
                    },
            );
        }
        if let Some(&h) = hop.get(r.file.as_str()) {
            t.hop_ms.push(h);
            t.hop_total_ms += h;
        }
    }
    let sets = [
        ("render-10x10", "rendered Tello frames, one 10×10 hopdrone marker (OpenCV given a dictionary of these codes)"),
        ("render-tag36h11", "rendered Tello frames, one tag36h11 tag (hopdrone reads it as a 6×6 grid)"),
        ("clutter-10x10", "cluttered, noisy, blurred Tello frames, 2–4 10×10 hopdrone markers each, varied light (OpenCV given a dictionary of these codes)"),
        ("envelope-tag36h11", "the envelope's frames, one tag36h11 tag each (all conditions together; per condition below)"),
        ("envelope-aruco6x6", "the envelope's frames, one ArUco DICT_6X6_250 marker each (all conditions together; per condition below)"),
        ("photos", "real photos (each peer on the families it reads)"),
    ];
    for (set, title) in sets {
        let rows: Vec<_> = tallies
            .iter_mut()
            .filter(|((s, _, _), _)| s == set)
            .collect();
        if rows.is_empty() {
            continue;
        }
        println!("\n**{set}**: {title}\n");
        println!("| peer | frames | markers | read | recall | wrong | FP | extra, valid code | corner error median px | median ms/frame | p90 ms/frame | p90 ÷ median | total ms | hopdrone ÷ peer, median | hopdrone ÷ peer, p90 | hopdrone ÷ peer, total |");
        println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|");
        for ((_, _, peer), t) in rows {
            let med = median(&mut t.ms);
            let p90 = quantile(&mut t.ms, 0.9);
            let hmed = median(&mut t.hop_ms);
            let hp90 = quantile(&mut t.hop_ms, 0.9);
            let ratio = |a: f64, b: f64| {
                if peer == "hopdrone" {
                    "–".to_string()
                } else {
                    format!("{:.2}", a / b)
                }
            };
            println!(
                "| {peer} | {} | {} | {} | {:.3} | {} | {} | {} | {:.2} | {:.2} | {:.2} | {:.2} | {:.0} | {} | {} | {} |",
                t.frames,
                t.markers,
                t.read,
                t.read as f64 / t.markers.max(1) as f64,
                t.wrong,
                t.fp_extra,
                if set.starts_with("photos") {
                    t.valid_extra.to_string()
                } else {
                    "–".into()
                },
                median(&mut t.corner_err),
                med,
                p90,
                p90 / med,
                t.total_ms,
                ratio(hmed, med),
                ratio(hp90, p90),
                ratio(t.hop_total_ms, t.total_ms),
            );
        }
    }
    if !envelope.is_empty() {
        print_envelope(&envelope, envelope_csv.as_deref());
    }
    if per_photo {
        let peers: Vec<&str> = order
            .iter()
            .copied()
            .filter(|p| photo_cells.keys().any(|(_, q)| q == p))
            .collect();
        println!("\n**Per photo**: markers read (median ms per call), FP when any\n");
        println!("| photo | family | truth | {} |", peers.join(" | "));
        println!("|---|---|---|{}", "---|".repeat(peers.len()));
        for f in m.frames.iter().filter(|f| f.set == "photos") {
            let cells: Vec<String> = peers
                .iter()
                .map(|p| {
                    photo_cells
                        .get(&(f.name.clone(), p.to_string()))
                        .cloned()
                        .unwrap_or_else(|| "–".into())
                })
                .collect();
            println!(
                "| {} | {} | {} | {} |",
                f.name,
                f.family,
                f.markers.len(),
                cells.join(" | ")
            );
        }
    }
}

/// The envelope's tables, one per condition: a column per (family, peer), a row per value; and
/// the same counts as CSV in `hopdrone experiment envelope`'s columns.
fn print_envelope(
    envelope: &BTreeMap<(String, String, usize, String), Vec<(f64, Tally)>>,
    csv: Option<&std::path::Path>,
) {
    use hopdrone::experiment::envelope::{Condition, CSV_HEADER};
    let mut text = format!("{CSV_HEADER}\n");
    for c in Condition::ALL {
        let cols: Vec<(&(String, String, usize, String), &Vec<(f64, Tally)>)> = envelope
            .iter()
            .filter(|((cond, _, _, _), _)| cond == c.name())
            .collect();
        if cols.is_empty() {
            continue;
        }
        let family = |set: &str| set.trim_start_matches("envelope-").to_string();
        let mut values: Vec<f64> = cols
            .iter()
            .flat_map(|(_, v)| v.iter().map(|(x, _)| *x))
            .collect();
        values.sort_by(f64::total_cmp);
        values.dedup();
        let frames = cols[0].1.first().map_or(0, |(_, t)| t.frames);
        println!(
            "\n**Envelope: {}** ({}; {frames} frames per value and family; recall, then wrong reads (w) and false positives (fp) where any)\n",
            c.name(),
            c.label()
        );
        let head: Vec<String> = cols
            .iter()
            .map(|((_, set, _, peer), _)| format!("{peer} {}", family(set)))
            .collect();
        println!("| {} | {} |", c.name(), head.join(" | "));
        println!("|---|{}", "---|".repeat(cols.len()));
        for v in &values {
            let cells: Vec<String> = cols
                .iter()
                .map(|(_, pts)| match pts.iter().find(|(x, _)| x == v) {
                    None => "–".into(),
                    Some((_, t)) => {
                        let mut cell = format!("{:.2}", t.read as f64 / t.markers.max(1) as f64);
                        if t.wrong > 0 {
                            cell += &format!(", {} w", t.wrong);
                        }
                        if t.fp_extra > 0 {
                            cell += &format!(", {} fp", t.fp_extra);
                        }
                        cell
                    }
                })
                .collect();
            println!("| {v} | {} |", cells.join(" | "));
        }
        for ((_, set, _, peer), pts) in cols {
            for (v, t) in pts.iter() {
                let mut errs = t.corner_err.clone();
                let med = median(&mut errs);
                text += &format!(
                    "{peer} {},{},{v},{},{},{},{},{},,{:.4},,{}\n",
                    family(set),
                    c.name(),
                    t.markers,
                    t.read,
                    t.wrong,
                    t.markers - t.read - t.wrong.min(t.markers - t.read),
                    t.fp_extra,
                    t.read as f64 / t.markers.max(1) as f64,
                    if med.is_finite() {
                        format!("{med:.4}")
                    } else {
                        String::new()
                    },
                );
            }
        }
    }
    if let Some(path) = csv {
        std::fs::write(path, text)
            .unwrap_or_else(|e| panic!("cannot write {}: {e}", path.display()));
        eprintln!("score: wrote {}", path.display());
    }
}
