//! What the detection comparison's binaries share: the frame manifest that `prepare` writes and
//! every runner reads (the same grey frames for every peer), the record each runner prints per
//! (peer, frame), and the process CPU clock they all time with.
//!
//! Flow (`scripts/bench-peers.sh`): `prepare` → `frames.json` + grey PNGs; `detect` (hopdrone and
//! the Rust/C peers) and `aruco.py` (OpenCV) → one JSON record per line; `score` → markdown.

use std::path::Path;

use serde::{Deserialize, Serialize};

/// One marker of the ground truth.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Marker {
    /// The family's id (AprilTag's or OpenCV's numbering).
    pub id: u32,
    /// Row-major data bits, `1` = white, printed orientation.
    pub bits: String,
    pub rows: usize,
    pub cols: usize,
    /// Outer corners of the black border, pixels, cyclic (first corner and winding vary).
    pub corners: [[f64; 2]; 4],
    pub side_px: f64,
}

/// One grey frame and what it holds.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Frame {
    /// `render-10x10`, `render-tag36h11`, `clutter-10x10`, `envelope-tag36h11`,
    /// `envelope-aruco6x6` or `photos`.
    pub set: String,
    /// Grey PNG, relative to the manifest's folder.
    pub file: String,
    /// The photo's or render's own name.
    pub name: String,
    /// `tag36h11`, `aruco6x6_250`, `aruco5x5_1000` or `hopdrone10x10`.
    pub family: String,
    /// Data cells to read with (`hopdrone detect --grid`).
    pub rows: usize,
    pub cols: usize,
    /// Every marker a detector should find (for photos: what AprilTag 3 or OpenCV found).
    pub markers: Vec<Marker>,
    /// Envelope frames: the swept condition (`hopdrone::experiment::envelope::Condition`'s
    /// name) and its value; the other conditions are at their nominal values.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub condition: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub value: Option<f64>,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Manifest {
    /// Every valid code of each family, row-major bits, `1` = white (truth.json's sets, sorted;
    /// `hopdrone10x10` in id order: the rendered markers' codes, which OpenCV gets as its
    /// dictionary).
    pub codes: std::collections::BTreeMap<String, Vec<String>>,
    pub frames: Vec<Frame>,
}

impl Manifest {
    pub fn load(path: &Path) -> Result<Manifest, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e} (run `prepare` first)", path.display()))?;
        serde_json::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))
    }
}

/// One detection as a runner reports it.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Found {
    pub corners: [[f64; 2]; 4],
    /// The decoded id (peers that decode a dictionary).
    pub id: Option<u32>,
    /// The bits read, row-major from `corners[0]`, `1` = white (hopdrone, which reads cells and
    /// leaves codes to recognition).
    pub bits: Option<String>,
}

/// One (peer, frame): timings over `reps` calls and the detections of the last.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Record {
    pub peer: String,
    pub set: String,
    pub file: String,
    /// Median CPU time of one call (the whole process: a peer's helper threads count), ms.
    pub cpu_ms: f64,
    /// Median wall-clock time of one call, ms.
    pub wall_ms: f64,
    pub reps: usize,
    pub found: Vec<Found>,
}

/// CPU time this process has run, all threads, ms (CLOCK_PROCESS_CPUTIME_ID). On a shared
/// machine it leaves out the time other processes held the core, unlike the wall clock, and it
/// counts the work a peer hands to its own pool threads (locus-core and kornia-apriltag run
/// theirs on pool threads even at one thread), unlike a per-thread clock.
pub fn cpu_ms() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid clock id and a valid out pointer.
    unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 * 1e3 + ts.tv_nsec as f64 / 1e6
}

/// Runs `f` once to warm up and `reps` more times; returns the median CPU and wall ms and the
/// last result.
pub fn time<T>(reps: usize, mut f: impl FnMut() -> T) -> (f64, f64, T) {
    let mut last = f();
    let (mut cpu, mut wall) = (Vec::new(), Vec::new());
    for _ in 0..reps.max(1) {
        let (c0, w0) = (cpu_ms(), std::time::Instant::now());
        last = std::hint::black_box(f());
        cpu.push(cpu_ms() - c0);
        wall.push(w0.elapsed().as_secs_f64() * 1e3);
    }
    (median(&mut cpu), median(&mut wall), last)
}

pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

/// The `q` quantile (0–1) of `v`, linear between the sorted values (NaN when empty): 0.5 is
/// [`median`], 0.9 the 90th percentile.
pub fn quantile(v: &mut [f64], q: f64) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let at = q.clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let (i, t) = (at.floor() as usize, at.fract());
    let j = (i + 1).min(v.len() - 1);
    v[i] * (1.0 - t) + v[j] * t
}

/// tag36h11's codes in id order, as bit strings (row-major data cells, `1` = white), from
/// AprilTag 3's own family table: code bit `i` (most significant first) is the cell at
/// (`bit_y[i]`, `bit_x[i]`) counted from the black border's outer corner, and AprilTag reads a
/// bright cell as 1 (apriltag.c, `quad_decode`). Turned by a half turn, that is truth.json's
/// (OpenCV's) printed orientation; `prepare` checks all 587 against truth.json's set.
pub fn tag36h11_by_id() -> Vec<String> {
    // SAFETY: the family is created, read within its own sizes and destroyed here.
    unsafe {
        let f = apriltag_sys::tag36h11_create();
        let fam = &*f;
        let n = fam.nbits as usize;
        let (bx, by) = (
            std::slice::from_raw_parts(fam.bit_x, n),
            std::slice::from_raw_parts(fam.bit_y, n),
        );
        let side = (fam.width_at_border - 2) as usize;
        let codes = std::slice::from_raw_parts(fam.codes, fam.ncodes as usize)
            .iter()
            .map(|&code| {
                let mut cells = vec!['0'; side * side];
                for i in 0..n {
                    if (code >> (n - 1 - i)) & 1 == 1 {
                        let (r, c) = (by[i] as usize - 1, bx[i] as usize - 1);
                        cells[(side - 1 - r) * side + side - 1 - c] = '1';
                    }
                }
                cells.into_iter().collect()
            })
            .collect();
        apriltag_sys::tag36h11_destroy(f);
        codes
    }
}

/// The command line of one of these tools: `--name value` options and flags. A mistake (an
/// unknown option, a missing or unreadable value) prints what is wrong and the usage, and exits
/// with status 2, never a panic.
pub struct Args {
    rest: std::iter::Skip<std::env::Args>,
    tool: &'static str,
    usage: &'static str,
}

impl Args {
    /// The process's arguments; `usage` lists the options, e.g. `--frames N --seed S`.
    pub fn new(tool: &'static str, usage: &'static str) -> Args {
        Args {
            rest: std::env::args().skip(1),
            tool,
            usage,
        }
    }

    /// The next argument, if any.
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> Option<String> {
        self.rest.next()
    }

    /// The value after option `name`.
    pub fn value(&mut self, name: &str) -> String {
        match self.rest.next() {
            Some(v) => v,
            None => self.fail(&format!("{name} needs a value")),
        }
    }

    /// The value after option `name`, parsed (a number, usually).
    pub fn parsed<T: std::str::FromStr>(&mut self, name: &str) -> T {
        let v = self.value(name);
        v.parse()
            .unwrap_or_else(|_| self.fail(&format!("{name}: {v:?} is not a valid value")))
    }

    /// Exits: `arg` is not an option of this tool.
    pub fn unknown(&self, arg: &str) -> ! {
        self.fail(&format!("unknown argument {arg:?}"))
    }

    fn fail(&self, what: &str) -> ! {
        eprintln!("{}: {what}; usage: {} {}", self.tool, self.tool, self.usage);
        std::process::exit(2)
    }
}
