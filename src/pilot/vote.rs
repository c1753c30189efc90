//! Voting over frames: a pattern fires only when it has been recognised in at least `need` of the
//! last `window` frames, and fires again only after it has left the view.
//!
//! One frame never fires anything (the original system's weakness: a single misread frame flew the
//! drone). "Left the view" means absent from every frame of a whole window, so a marker that flickers
//! out for a frame or two does not re-arm and fire twice.

use std::collections::VecDeque;

/// Parameters of the vote; defaults 3 of 5.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VoteConfig {
    /// Frames, out of `window`, that must recognise the same pattern before it fires.
    pub need: usize,
    /// Number of most recent frames considered.
    pub window: usize,
}

impl Default for VoteConfig {
    fn default() -> Self {
        VoteConfig { need: 3, window: 5 }
    }
}

impl VoteConfig {
    /// Checks `1 <= need <= window <= 64`.
    pub fn validate(&self) -> Result<(), String> {
        if self.need == 0 || self.need > self.window || self.window > 64 {
            return Err(format!(
                "vote needs 1 <= need <= window <= 64, got need = {} and window = {}",
                self.need, self.window
            ));
        }
        Ok(())
    }
}

/// The vote state over the last frames, for patterns identified by index.
#[derive(Debug, Clone)]
pub struct Voter {
    config: VoteConfig,
    /// For each recent frame (newest last), the sorted set of patterns it recognised. Buffers are
    /// recycled, so a steady flight allocates nothing here.
    frames: VecDeque<Vec<usize>>,
    /// Patterns that fired and have not yet left the view.
    disarmed: Vec<usize>,
}

impl Voter {
    /// Panics if the configuration is invalid; check it with [`VoteConfig::validate`] first.
    pub fn new(config: VoteConfig) -> Self {
        config.validate().expect("invalid vote configuration");
        Voter {
            config,
            frames: VecDeque::with_capacity(config.window + 1),
            disarmed: Vec::new(),
        }
    }

    pub fn config(&self) -> VoteConfig {
        self.config
    }

    /// Records one frame's recognised patterns (duplicates allowed) and re-arms patterns that have
    /// been absent for a whole window.
    pub fn push_frame(&mut self, seen: &[usize]) {
        let mut set = if self.frames.len() == self.config.window {
            let mut v = self.frames.pop_front().unwrap_or_default();
            v.clear();
            v
        } else {
            Vec::with_capacity(4)
        };
        set.extend_from_slice(seen);
        set.sort_unstable();
        set.dedup();
        self.frames.push_back(set);
        let frames = &self.frames;
        let full = frames.len() == self.config.window;
        self.disarmed
            .retain(|p| !full || frames.iter().any(|f| f.binary_search(p).is_ok()));
    }

    /// Number of frames in the window that recognised `pattern`.
    pub fn votes(&self, pattern: usize) -> usize {
        self.frames
            .iter()
            .filter(|f| f.binary_search(&pattern).is_ok())
            .count()
    }

    /// The pattern that may fire now, if any: enough votes and armed. Among several, the one with
    /// the most votes, then the one seen most recently, then the lowest index, so the choice is
    /// deterministic.
    pub fn candidate(&self) -> Option<usize> {
        let newest = self.frames.back()?;
        let mut best: Option<(usize, bool, usize)> = None;
        // Patterns are few: re-scoring one that appears in several frames is cheaper than
        // collecting a set, and allocates nothing per frame.
        for &p in self.frames.iter().flatten() {
            if self.disarmed.contains(&p) {
                continue;
            }
            let v = self.votes(p);
            if v < self.config.need {
                continue;
            }
            let recent = newest.binary_search(&p).is_ok();
            let better = match best {
                None => true,
                Some((bv, br, bp)) => {
                    (v, recent, std::cmp::Reverse(p)) > (bv, br, std::cmp::Reverse(bp))
                }
            };
            if better {
                best = Some((v, recent, p));
            }
        }
        best.map(|(_, _, p)| p)
    }

    /// Marks `pattern` as fired: it cannot fire again until it has left the view.
    pub fn fired(&mut self, pattern: usize) {
        if !self.disarmed.contains(&pattern) {
            self.disarmed.push(pattern);
        }
    }

    /// Whether `pattern` is waiting to leave the view after firing.
    pub fn is_disarmed(&self, pattern: usize) -> bool {
        self.disarmed.contains(&pattern)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn voter() -> Voter {
        Voter::new(VoteConfig::default())
    }

    #[test]
    fn one_or_two_frames_never_fire() {
        let mut v = voter();
        v.push_frame(&[4]);
        assert_eq!(v.candidate(), None);
        v.push_frame(&[]);
        v.push_frame(&[4]);
        assert_eq!(v.candidate(), None, "two of three frames is not enough");
        v.push_frame(&[]);
        v.push_frame(&[]);
        v.push_frame(&[4]);
        assert_eq!(
            v.candidate(),
            None,
            "the first sighting has left the window"
        );
    }

    #[test]
    fn three_of_five_fires() {
        let mut v = voter();
        for seen in [&[2][..], &[], &[2], &[], &[2]] {
            v.push_frame(seen);
        }
        assert_eq!(v.votes(2), 3);
        assert_eq!(v.candidate(), Some(2));
    }

    #[test]
    fn fired_pattern_waits_until_it_leaves_the_view() {
        let mut v = voter();
        for _ in 0..3 {
            v.push_frame(&[1]);
        }
        assert_eq!(v.candidate(), Some(1));
        v.fired(1);
        // Still in view, with gaps shorter than a window: never again.
        for seen in [&[1][..], &[], &[], &[1], &[1], &[], &[1]] {
            v.push_frame(seen);
            assert_eq!(v.candidate(), None);
        }
        // Absent for a whole window: re-armed, then fires after three new sightings.
        for _ in 0..5 {
            v.push_frame(&[]);
        }
        assert!(!v.is_disarmed(1));
        v.push_frame(&[1]);
        v.push_frame(&[1]);
        assert_eq!(v.candidate(), None);
        v.push_frame(&[1]);
        assert_eq!(v.candidate(), Some(1));
    }

    #[test]
    fn most_votes_wins_and_others_stay_armed() {
        let mut v = voter();
        v.push_frame(&[3, 7]);
        v.push_frame(&[3, 7]);
        v.push_frame(&[7, 3, 3]);
        v.push_frame(&[7]);
        assert_eq!(v.votes(3), 3);
        assert_eq!(v.votes(7), 4);
        assert_eq!(v.candidate(), Some(7));
        v.fired(7);
        assert_eq!(v.candidate(), Some(3));
    }

    #[test]
    fn invalid_configs_are_reported() {
        assert!(VoteConfig { need: 0, window: 5 }.validate().is_err());
        assert!(VoteConfig { need: 6, window: 5 }.validate().is_err());
        assert!(VoteConfig { need: 1, window: 1 }.validate().is_ok());
    }
}
