//! Fault injection: what the scenario's `[faults]` table asks the simulator to get wrong, so that
//! the client's and pilot's error handling is exercised on loopback.
//!
//! Each stream the simulator sends (command replies, state packets, video datagrams) owns its
//! own [`Faults`], seeded from the scenario's seed and the stream, so a run repeats exactly and a
//! fault on one stream does not shift another's random draws.
//!
//! To add a fault mode: a field on [`FaultSpec`] whose default injects nothing (checked in
//! [`FaultSpec::validate`]), and a method on [`Faults`] that answers the one question the
//! simulator asks where the fault acts — replies and command handling in `protocol.rs`, state
//! packets in the state thread (`mod.rs`), video datagrams in `video.rs`. A method that draws
//! nothing when its fault is off keeps the draws of every existing scenario unchanged.

use std::time::Duration;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Faults to inject, so that the client's and pilot's error handling is exercised.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FaultSpec {
    /// Probability that a state or video datagram is lost.
    pub loss: f64,
    /// Probability that a video datagram is sent after the next one.
    pub reorder: f64,
    /// Extra network latency on every reply and state packet (real milliseconds).
    pub latency_ms: u64,
    /// Probability that a command reply is never sent.
    pub reply_drop: f64,
    /// Probability that a command reply is delayed by `reply_delay_ms`.
    pub reply_delay_rate: f64,
    /// Delay of a delayed reply (real milliseconds).
    pub reply_delay_ms: u64,
    /// Probability that a command datagram is lost on its way to the drone (it never sees it).
    pub command_loss: f64,
    /// Probability that a movement command (a move, turn, flip, `go`, `curve`) is lost on its
    /// way: the drone never moves, never answers, and does not count it as activity.
    pub move_loss: f64,
    /// Commands lost on their way the first time they are sent (whole wire text, e.g.
    /// `takeoff`): a deterministic loss of one chosen command, for tests of what the pilot
    /// notices when exactly that one never arrives.
    pub lose_first: Vec<String>,
    /// The drone refuses the first this many `land` commands (`error`), as a real one does now
    /// and then (no valid IMU, not joystick).
    pub refuse_land: u32,
    /// The first `takeoff` is answered `error` at once, yet the drone takes off: what a late
    /// `error` of an earlier command, or a firmware glitch, looks like to the client. The pilot
    /// must land a drone that rose against an `error`.
    pub takeoff_error_but_rises: bool,
    /// Old firmware: SDK 2.0 additions (`go`, `curve`, `jump`, `mon`, `moff`, `mdirection`,
    /// `ap`, `sdk?`, `sn?`) are answered `unknown command: …`.
    pub old_firmware: bool,
    /// Video stalls: `[start, length]` in simulated seconds; no video datagram leaves then.
    pub video_stalls: Vec<[f64; 2]>,
    /// Telemetry stalls: `[start, length]` in simulated seconds; no state packet leaves then.
    pub state_stalls: Vec<[f64; 2]>,
}

/// Longest latency or reply delay a scenario may ask for (a minute).
pub const MAX_DELAY_MS: u64 = 60_000;

impl Default for FaultSpec {
    fn default() -> Self {
        FaultSpec {
            loss: 0.0,
            reorder: 0.0,
            latency_ms: 0,
            reply_drop: 0.0,
            reply_delay_rate: 0.0,
            reply_delay_ms: 0,
            command_loss: 0.0,
            move_loss: 0.0,
            lose_first: Vec::new(),
            refuse_land: 0,
            takeoff_error_but_rises: false,
            old_firmware: false,
            video_stalls: Vec::new(),
            state_stalls: Vec::new(),
        }
    }
}

impl FaultSpec {
    /// Checks the numbers; the message names the fields at fault.
    pub fn validate(&self) -> Result<(), String> {
        let p = |v: f64| (0.0..=1.0).contains(&v);
        if !(p(self.loss)
            && p(self.reorder)
            && p(self.reply_drop)
            && p(self.reply_delay_rate)
            && p(self.command_loss)
            && p(self.move_loss))
        {
            return Err("fault probabilities (loss, reorder, reply_drop, reply_delay_rate, command_loss, move_loss) must be between 0 and 1".into());
        }
        for (key, v) in [
            ("latency_ms", self.latency_ms),
            ("reply_delay_ms", self.reply_delay_ms),
        ] {
            if v > MAX_DELAY_MS {
                return Err(format!(
                    "faults.{key} = {v}: at most {MAX_DELAY_MS} ms (a minute)"
                ));
            }
        }
        for (key, stalls) in [
            ("video_stalls", &self.video_stalls),
            ("state_stalls", &self.state_stalls),
        ] {
            if let Some(s) = stalls.iter().find(|[t, len]| {
                !(t.is_finite() && len.is_finite() && *t >= 0.0 && *len >= 0.0 && *t + *len <= 1e6)
            }) {
                return Err(format!(
                    "faults.{key}: [{}, {}] must be [start, length] in simulated seconds, both 0 or more (and under 10^6)",
                    s[0], s[1]
                ));
            }
        }
        Ok(())
    }

    /// Whether simulated time `t` falls in one of `stalls`.
    pub fn stalled(stalls: &[[f64; 2]], t: f64) -> bool {
        stalls
            .iter()
            .any(|[start, len]| t >= *start && t < start + len)
    }
}

/// The stream a [`Faults`] acts on; each draws from its own generator.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Stream {
    Replies,
    State,
    Video,
}

/// Decides, one packet at a time, which faults hit a stream.
pub(crate) struct Faults {
    spec: FaultSpec,
    rng: ChaCha8Rng,
    /// Entries of `lose_first` already lost once.
    lost_first: Vec<bool>,
}

impl Faults {
    pub(crate) fn new(spec: &FaultSpec, seed: u64, stream: Stream) -> Faults {
        let offset = match stream {
            Stream::Replies => 0,
            Stream::State => 1,
            Stream::Video => 2,
        };
        Faults {
            spec: spec.clone(),
            rng: ChaCha8Rng::seed_from_u64(seed.wrapping_add(offset)),
            lost_first: vec![false; spec.lose_first.len()],
        }
    }

    /// True with probability `p`; draws nothing when `p` is 0.
    fn chance(&mut self, p: f64) -> bool {
        p > 0.0 && self.rng.random::<f64>() < p
    }

    /// Network latency added to every reply, state packet and video frame.
    pub(crate) fn latency(&self) -> Duration {
        Duration::from_millis(self.spec.latency_ms)
    }

    /// How long a command reply waits before it is sent, or `None` if it is lost.
    pub(crate) fn reply_delay(&mut self) -> Option<Duration> {
        if self.chance(self.spec.reply_drop) {
            return None;
        }
        let mut delay = self.latency();
        if self.chance(self.spec.reply_delay_rate) {
            delay += Duration::from_millis(self.spec.reply_delay_ms);
        }
        Some(delay)
    }

    /// Whether this state packet or video datagram is lost.
    pub(crate) fn lose_datagram(&mut self) -> bool {
        self.chance(self.spec.loss)
    }

    /// Whether this video datagram is held back and sent after the next one.
    pub(crate) fn reorder_datagram(&mut self) -> bool {
        self.chance(self.spec.reorder)
    }

    /// Whether the command datagram `text` is lost before the drone sees it (`movement`: a
    /// move, turn or flip, which `move_loss` also hits).
    pub(crate) fn lose_command(&mut self, text: &str, movement: bool) -> bool {
        if let Some(i) = (0..self.lost_first.len())
            .find(|&i| !self.lost_first[i] && self.spec.lose_first[i].eq_ignore_ascii_case(text))
        {
            self.lost_first[i] = true;
            return true;
        }
        self.chance(self.spec.command_loss) || (movement && self.chance(self.spec.move_loss))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_faults_means_every_packet_on_time() {
        let mut f = Faults::new(&FaultSpec::default(), 7, Stream::Replies);
        let mut on_time = 0;
        for _ in 0..1000 {
            assert!(!f.lose_datagram() && !f.reorder_datagram());
            if f.reply_delay() == Some(Duration::ZERO) {
                on_time += 1;
            }
        }
        assert_eq!(on_time, 1000);
    }

    #[test]
    fn faults_repeat_with_the_seed_and_differ_between_streams() {
        let spec = FaultSpec {
            loss: 0.3,
            ..FaultSpec::default()
        };
        let draws = |stream| {
            let mut f = Faults::new(&spec, 42, stream);
            (0..200).map(|_| f.lose_datagram()).collect::<Vec<_>>()
        };
        let state = draws(Stream::State);
        assert_eq!(state, draws(Stream::State));
        assert_ne!(state, draws(Stream::Video));
        let lost = state.iter().filter(|l| **l).count();
        assert!((30..90).contains(&lost), "{lost} of 200 lost at p = 0.3");
    }

    #[test]
    fn delays_and_stalls_are_range_checked_by_name() {
        let e = FaultSpec {
            latency_ms: u64::MAX,
            ..FaultSpec::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.contains("latency_ms"), "{e}");
        let e = FaultSpec {
            reply_delay_ms: 1 << 40,
            ..FaultSpec::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.contains("reply_delay_ms"), "{e}");
        let e = FaultSpec {
            video_stalls: vec![[1.0, f64::NAN]],
            ..FaultSpec::default()
        }
        .validate()
        .unwrap_err();
        assert!(e.contains("video_stalls"), "{e}");
        let ok = FaultSpec {
            state_stalls: vec![[2.0, 3.0]],
            ..FaultSpec::default()
        };
        assert!(ok.validate().is_ok());
        assert!(FaultSpec::stalled(&ok.state_stalls, 2.0));
        assert!(FaultSpec::stalled(&ok.state_stalls, 4.9));
        assert!(!FaultSpec::stalled(&ok.state_stalls, 5.0));
        assert!(!FaultSpec::stalled(&ok.state_stalls, 1.9));
    }

    #[test]
    fn probabilities_outside_0_1_are_refused() {
        let spec = FaultSpec {
            reply_drop: 1.5,
            ..FaultSpec::default()
        };
        assert!(spec.validate().unwrap_err().contains("reply_drop"));
        assert!(FaultSpec::default().validate().is_ok());
    }
}
