//! What a flight ended in and what it measured: the [`Outcome`], the run summary
//! ([`FlightReport`]) and the constant-memory [`Histogram`] of per-frame times. Below the flight
//! loop, so that everything that reads a report (the transcript, the view, the rigs) needs
//! nothing of the loop itself. Re-exported by `pilot::flight`, where these items are named.

use std::time::Duration;

/// Why a flight ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome {
    /// The mission's `land` ran and the drone is down.
    Landed,
    /// The cancel flag (a signal, or the caller): landed, or never left the ground.
    Cancelled,
    /// Landed by the safety path for this reason.
    Aborted(String),
    /// The safety path started for `why` and could not land: the drone may still be flying.
    LandingFailed {
        /// Why it began.
        why: String,
        /// Why it failed.
        error: String,
    },
}

/// What a failed landing says, on the last line a user sees.
pub const LANDING_FAILED: &str = "LANDING FAILED — the drone may still be flying";

impl Outcome {
    /// Whether the safety landing failed (the drone may still be flying).
    pub fn landing_failed(&self) -> bool {
        matches!(self, Outcome::LandingFailed { .. })
    }
}

impl std::fmt::Display for Outcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Outcome::Landed => f.write_str("mission landed"),
            Outcome::Cancelled => f.write_str("cancelled"),
            Outcome::Aborted(why) => write!(f, "stopped: {why}"),
            Outcome::LandingFailed { why, error } => {
                write!(f, "{LANDING_FAILED} (landing because {why}: {error})")
            }
        }
    }
}

/// Whether the drone is down at the end, as the telemetry says: what a pilot needs to read last.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Touchdown {
    /// The drone never left the ground in this flight.
    NeverFlew,
    /// Telemetry showed it on the ground this long after the landing was asked for (the
    /// mission's `land` sent, or the safety path started).
    Confirmed {
        /// The packet's height (`h`), when it has one.
        height_cm: Option<i32>,
        /// From the request to that packet's arrival.
        after: Duration,
    },
    /// Nothing confirmed it: no telemetry after the landing, or telemetry still in the air.
    Unconfirmed {
        /// What the telemetry said instead, or that it said nothing.
        why: String,
    },
}

impl Touchdown {
    /// The figures without the verdict's first word, for a line that has its own.
    pub fn details(&self) -> String {
        match self {
            Touchdown::NeverFlew => "the drone never took off".into(),
            Touchdown::Confirmed { height_cm, after } => format!(
                "height {} cm, {:.1} s after the request",
                height_cm.map_or("?".to_string(), |h| h.to_string()),
                after.as_secs_f64()
            ),
            Touchdown::Unconfirmed { why } => why.clone(),
        }
    }
}

impl std::fmt::Display for Touchdown {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Touchdown::NeverFlew => write!(f, "on the ground: {}", self.details()),
            Touchdown::Confirmed { .. } => write!(f, "landed: {}", self.details()),
            Touchdown::Unconfirmed { .. } => {
                write!(f, "landing not confirmed by telemetry: {}", self.details())
            }
        }
    }
}

/// The run summary.
#[derive(Debug, Clone)]
pub struct FlightReport {
    /// How the flight ended.
    pub outcome: Outcome,
    /// Frames processed.
    pub frames: u64,
    /// Patterns that fired, in order, with the frame that completed the vote.
    pub fired: Vec<(u64, String)>,
    /// From the arrival of the last datagram of the deciding frame to the first command of its
    /// sequence leaving for the socket, for sequences that start with an SDK command.
    pub latencies: Vec<Duration>,
    /// The same span for sequences that start with a guided step (`approach`, `align`,
    /// `center`): that step first watches the marker until its pose settles, so its first move
    /// leaves hundreds of ms later by design. Kept apart so that neither figure hides the other.
    pub settle: Vec<Duration>,
    /// Detect + recognise per frame, as a fixed-size histogram: a long flight must not grow a
    /// list by one entry per frame.
    pub processing: Histogram,
    /// Detect + recognise summed over the frames, as CPU time of the thread that did it (a
    /// swarm's per-drone cost, apart from the other drones sharing the cores).
    pub perception_cpu: Duration,
    /// Peak resident memory of the process, when the OS tells.
    pub peak_rss_bytes: Option<u64>,
    /// Whether the telemetry showed the drone down at the end.
    pub touchdown: Touchdown,
}

impl FlightReport {
    /// A flight that processed nothing yet, ending in `outcome`.
    pub fn empty(outcome: Outcome) -> FlightReport {
        FlightReport {
            outcome,
            frames: 0,
            fired: Vec::new(),
            latencies: Vec::new(),
            settle: Vec::new(),
            processing: Histogram::new(),
            perception_cpu: Duration::ZERO,
            peak_rss_bytes: peak_rss_bytes(),
            touchdown: Touchdown::NeverFlew,
        }
    }

    /// Median and 95th percentile of the frame-to-command latencies, when any command fired.
    pub fn latency_summary(&self) -> Option<(Duration, Duration)> {
        median_p95(&self.latencies)
    }
    /// Median and 95th percentile of detect + recognise per frame, when any frame was processed.
    pub fn processing_summary(&self) -> Option<(Duration, Duration)> {
        self.processing.median_p95()
    }
}

/// Durations counted in 10 µs buckets up to 100 ms (longer ones in the last bucket): median and
/// 95th percentile at 10 µs resolution, in constant memory however long the flight.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Histogram {
    buckets: Vec<u32>,
    count: u64,
}

impl Histogram {
    const BUCKET_US: u64 = 10;
    const BUCKETS: usize = 10_000;

    /// An empty histogram.
    pub fn new() -> Self {
        Histogram {
            buckets: vec![0; Self::BUCKETS],
            count: 0,
        }
    }

    /// Counts one duration.
    pub fn record(&mut self, d: Duration) {
        let i = (d.as_micros() as u64 / Self::BUCKET_US).min(Self::BUCKETS as u64 - 1) as usize;
        self.buckets[i] = self.buckets[i].saturating_add(1);
        self.count += 1;
    }

    /// Adds another histogram's counts (e.g. two phases of a benchmark).
    pub fn merge(&mut self, other: &Histogram) {
        for (a, b) in self.buckets.iter_mut().zip(&other.buckets) {
            *a = a.saturating_add(*b);
        }
        self.count += other.count;
    }

    /// Durations counted.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// The smallest bucket at or below which a fraction `q` of the samples lie, as its upper edge.
    fn quantile(&self, q: f64) -> Duration {
        let rank = ((q * self.count as f64).ceil() as u64).clamp(1, self.count);
        let mut seen = 0u64;
        for (i, &c) in self.buckets.iter().enumerate() {
            seen += c as u64;
            if seen >= rank {
                return Duration::from_micros((i as u64 + 1) * Self::BUCKET_US);
            }
        }
        Duration::from_micros(Self::BUCKETS as u64 * Self::BUCKET_US)
    }

    /// Median and 95th percentile (nearest rank, rounded up to the bucket's edge).
    pub fn median_p95(&self) -> Option<(Duration, Duration)> {
        (self.count > 0).then(|| (self.quantile(0.5), self.quantile(0.95)))
    }
}

impl Default for Histogram {
    fn default() -> Self {
        Self::new()
    }
}

/// Median and 95th percentile (nearest rank).
pub fn median_p95(values: &[Duration]) -> Option<(Duration, Duration)> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_unstable();
    let rank = |q: f64| v[((q * v.len() as f64).ceil() as usize).clamp(1, v.len()) - 1];
    Some((rank(0.5), rank(0.95)))
}

/// Peak resident set size of this process (Linux `VmHWM`).
pub fn peak_rss_bytes() -> Option<u64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn median_and_p95_by_nearest_rank() {
        let v: Vec<Duration> = (1..=100).map(Duration::from_millis).collect();
        let (m, p) = median_p95(&v).unwrap();
        assert_eq!(m, Duration::from_millis(50));
        assert_eq!(p, Duration::from_millis(95));
        assert_eq!(median_p95(&[]), None);
        let one = [Duration::from_millis(7)];
        assert_eq!(median_p95(&one), Some((one[0], one[0])));
    }

    #[test]
    fn histogram_quantiles_match_the_sorted_samples_to_a_bucket() {
        let mut h = Histogram::new();
        assert_eq!(h.median_p95(), None);
        let v: Vec<Duration> = (1..=1000).map(|i| Duration::from_micros(i * 7)).collect();
        for d in &v {
            h.record(*d);
        }
        let (m, p) = h.median_p95().unwrap();
        let (em, ep) = median_p95(&v).unwrap();
        let within = |a: Duration, b: Duration| a >= b && a - b <= Duration::from_micros(10);
        assert!(within(m, em), "{m:?} vs {em:?}");
        assert!(within(p, ep), "{p:?} vs {ep:?}");
        let mut twice = h.clone();
        twice.merge(&h);
        assert_eq!(twice.count(), 2000);
        assert_eq!(twice.median_p95(), h.median_p95());
        // Beyond the range: counted in the last bucket, not lost.
        h.record(Duration::from_secs(2));
        assert_eq!(h.count(), 1001);
    }

    #[test]
    fn peak_rss_is_read_on_linux() {
        if cfg!(target_os = "linux") {
            let rss = peak_rss_bytes().expect("VmHWM on Linux");
            assert!(
                rss > 1024 * 1024,
                "a test process uses more than 1 MiB: {rss}"
            );
        }
    }
}
