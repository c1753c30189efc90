//! Voting over frames: a pattern fires only when it has been recognised in at least `need` of the
//! last `window` frames, and fires again only after it has left the view once its own sequence is
//! over.
//!
//! One frame never fires anything (the original system's weakness: a single misread frame flew the
//! drone). "Left the view" means absent from `window` frames in a row, counted only after the
//! sequence the pattern fired has ended: a card that leaves the view while its own commands fly
//! (the drone moved away from it) and is seen again afterwards must not fly them a second time,
//! and a marker that flickers out for a frame or two never re-arms.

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

/// Where a fired pattern stands on its way back to being armed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Disarm {
    /// Its sequence is still flying: nothing it shows or hides counts yet. A card that leaves
    /// the view while its own commands fly must not re-arm and fire a second time when it
    /// comes back.
    Running,
    /// The sequence is over; this many consecutive frames since then have not shown it. A whole
    /// window of them re-arms it.
    Absent(usize),
    /// `once`: it never fires again in this flight.
    Spent,
}

/// The vote state over the last frames, for patterns identified by index.
#[derive(Debug, Clone)]
pub struct Voter {
    config: VoteConfig,
    /// For each recent frame (newest last), the sorted set of patterns it recognised. Buffers are
    /// recycled, so a steady flight allocates nothing here.
    frames: VecDeque<Vec<usize>>,
    /// Patterns that fired and are not armed again yet.
    disarmed: Vec<(usize, Disarm)>,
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

    /// The settings the voter was built with.
    pub fn config(&self) -> VoteConfig {
        self.config
    }

    /// Records one frame's recognised patterns (duplicates allowed) and re-arms patterns whose
    /// sequence has ended and that have been absent for a whole window since.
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
        let window = self.config.window;
        for (p, state) in &mut self.disarmed {
            if let Disarm::Absent(n) = state {
                *n = if set.binary_search(p).is_ok() {
                    0
                } else {
                    *n + 1
                };
            }
        }
        self.disarmed
            .retain(|(_, s)| !matches!(s, Disarm::Absent(n) if *n >= window));
        self.frames.push_back(set);
    }

    /// Number of frames in the window that recognised `pattern`.
    pub fn votes(&self, pattern: usize) -> usize {
        self.frames
            .iter()
            .filter(|f| f.binary_search(&pattern).is_ok())
            .count()
    }

    /// The pattern that may fire now, if any: the first of [`Voter::candidates`].
    pub fn candidate(&self) -> Option<usize> {
        self.candidates().into_iter().next()
    }

    /// Every pattern with enough votes that is armed, best first: the most votes, then seen
    /// most recently, then the lowest index, so the order is deterministic. The caller fires the
    /// first that may fly now, so a pattern that must wait (a move before take-off) never
    /// blocks another that may.
    pub fn candidates(&self) -> Vec<usize> {
        let Some(newest) = self.frames.back() else {
            return Vec::new();
        };
        // Patterns are few: re-scoring one that appears in several frames is cheaper than
        // collecting a set first.
        let mut scored: Vec<(usize, bool, usize)> = Vec::new();
        for &p in self.frames.iter().flatten() {
            if self.is_disarmed(p) || scored.iter().any(|s| s.2 == p) {
                continue;
            }
            let v = self.votes(p);
            if v >= self.config.need {
                scored.push((v, newest.binary_search(&p).is_ok(), p));
            }
        }
        scored.sort_unstable_by(|a, b| {
            (b.0, b.1, std::cmp::Reverse(b.2)).cmp(&(a.0, a.1, std::cmp::Reverse(a.2)))
        });
        scored.into_iter().map(|s| s.2).collect()
    }

    /// Marks `pattern` as fired: its sequence is flying and it cannot re-arm until
    /// [`Voter::sequence_done`] is called and it has then been absent for a whole window. With
    /// `once`, it never fires again.
    pub fn fired(&mut self, pattern: usize, once: bool) {
        let state = if once { Disarm::Spent } else { Disarm::Running };
        match self.disarmed.iter_mut().find(|(p, _)| *p == pattern) {
            Some((_, s)) if *s == Disarm::Spent => {}
            Some((_, s)) => *s = state,
            None => self.disarmed.push((pattern, state)),
        }
    }

    /// The sequence `pattern` fired has ended (done, failed or cancelled): from the next frame
    /// on, its absence counts toward re-arming it.
    pub fn sequence_done(&mut self, pattern: usize) {
        for (p, s) in &mut self.disarmed {
            if *p == pattern && *s == Disarm::Running {
                *s = Disarm::Absent(0);
            }
        }
    }

    /// Whether `pattern` fired and is not armed again yet.
    pub fn is_disarmed(&self, pattern: usize) -> bool {
        self.disarmed.iter().any(|(p, _)| *p == pattern)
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
        v.fired(1, false);
        v.sequence_done(1);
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

    /// The go-over card of the issue: it leaves the view while its own sequence flies and is in
    /// view for seconds afterwards. Its absence during the sequence must not re-arm it.
    #[test]
    fn absence_during_its_own_sequence_never_re_arms() {
        let mut v = voter();
        for _ in 0..3 {
            v.push_frame(&[2]);
        }
        assert_eq!(v.candidate(), Some(2));
        v.fired(2, false);
        let mut checked = 0;
        // Forty frames without the card while the sequence flies…
        for _ in 0..40 {
            v.push_frame(&[]);
            assert!(v.is_disarmed(2));
            checked += 1;
        }
        v.sequence_done(2);
        // …then the card is back for 3 s at 30 fps: it never fires.
        for _ in 0..90 {
            v.push_frame(&[2]);
            assert_eq!(v.candidate(), None);
            checked += 1;
        }
        assert_eq!(checked, 130);
    }

    #[test]
    fn re_arming_needs_a_whole_window_counted_after_the_sequence() {
        let mut v = voter();
        for _ in 0..3 {
            v.push_frame(&[4]);
        }
        v.fired(4, false);
        v.push_frame(&[]);
        v.push_frame(&[]);
        v.sequence_done(4);
        // Two absent frames before the end do not count: four after it are not enough.
        for _ in 0..4 {
            v.push_frame(&[]);
        }
        assert!(v.is_disarmed(4));
        // A sighting starts the count again.
        v.push_frame(&[4]);
        for _ in 0..4 {
            v.push_frame(&[]);
        }
        assert!(v.is_disarmed(4));
        v.push_frame(&[]);
        assert!(
            !v.is_disarmed(4),
            "five absent frames in a row after the end"
        );
    }

    #[test]
    fn once_never_re_arms() {
        let mut v = voter();
        for _ in 0..3 {
            v.push_frame(&[6]);
        }
        v.fired(6, true);
        v.sequence_done(6);
        for _ in 0..50 {
            v.push_frame(&[]);
        }
        for _ in 0..10 {
            v.push_frame(&[6]);
            assert_eq!(v.candidate(), None);
        }
        // Firing again (it cannot, but a caller might ask) does not un-spend it.
        v.fired(6, false);
        v.sequence_done(6);
        for _ in 0..10 {
            v.push_frame(&[]);
        }
        assert!(v.is_disarmed(6));
    }

    #[test]
    fn candidates_list_every_armed_pattern_best_first() {
        let mut v = voter();
        v.push_frame(&[3, 7, 9]);
        v.push_frame(&[3, 7, 9]);
        v.push_frame(&[7, 3]);
        v.push_frame(&[7]);
        assert_eq!(v.candidates(), vec![7, 3]);
        v.push_frame(&[9]);
        // 7: 4 votes; 3 and 9: 3 votes each, 9 seen in the newest frame.
        assert_eq!(v.candidates(), vec![7, 9, 3]);
        v.fired(7, false);
        assert_eq!(v.candidates(), vec![9, 3]);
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
        v.fired(7, false);
        assert_eq!(v.candidate(), Some(3));
    }

    #[test]
    fn invalid_configs_are_reported() {
        assert!(VoteConfig { need: 0, window: 5 }.validate().is_err());
        assert!(VoteConfig { need: 6, window: 5 }.validate().is_err());
        assert!(VoteConfig { need: 1, window: 1 }.validate().is_ok());
    }
}
