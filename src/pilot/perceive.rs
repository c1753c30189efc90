//! One frame's worth of seeing: detect markers, recognise each, and vote.
//!
//! Kept apart from the flight loop so that it can be tested on rendered frames alone, with no
//! drone and no network.

use std::time::{Duration, Instant};

use image::GrayImage;

use super::mission::Mission;
use super::vote::Voter;
use crate::detect::{Detection, Detector, DetectorConfig};
use crate::hopfield::{Recognition, Recognizer, RecognizerConfig, Scratch};

/// A marker seen in a frame and what recognition made of it.
#[derive(Debug, Clone)]
pub struct Sighting {
    /// Corners in the printed orientation when recognised, as detected otherwise.
    pub detection: Detection,
    pub recognition: Recognition,
}

/// Recognises one detection; a known marker comes back with its corners and bits turned to the
/// printed orientation. The one place that joins `detect` and `hopfield`.
pub fn recognize(recognizer: &Recognizer, d: Detection, scratch: &mut Scratch) -> Sighting {
    let recognition = recognizer.recognize_with(&d.bits, scratch);
    let detection = match recognition.known() {
        Some((_, rotation)) => d.rotated_to_print(rotation),
        None => d,
    };
    Sighting {
        detection,
        recognition,
    }
}

/// What one frame gave.
#[derive(Debug, Clone)]
pub struct FrameOutcome {
    pub sightings: Vec<Sighting>,
    /// The best pattern whose vote is complete and which is armed, if any. The caller decides
    /// whether it may fire now (the flight loop does not fire while a command sequence runs) and
    /// calls [`Perception::fired`] when it does; [`Perception::candidates`] lists the others.
    pub candidate: Option<usize>,
    /// Time spent detecting and recognising.
    pub detect: Duration,
    pub recognize: Duration,
}

/// Detector + recognizer + vote for one mission.
pub struct Perception {
    detector: Detector,
    recognizer: Recognizer,
    voter: Voter,
    scratch: Scratch,
    seen: Vec<usize>,
}

impl Perception {
    /// Builds the stages for `mission` with default detector and recognizer settings.
    pub fn new(mission: &Mission) -> Result<Self, crate::hopfield::HopfieldError> {
        Self::with_configs(
            mission,
            DetectorConfig::for_grid(mission.patterns.size),
            RecognizerConfig::default(),
        )
    }

    pub fn with_configs(
        mission: &Mission,
        detector: DetectorConfig,
        recognizer: RecognizerConfig,
    ) -> Result<Self, crate::hopfield::HopfieldError> {
        Ok(Perception {
            detector: Detector::new(detector),
            recognizer: Recognizer::new(mission.patterns.clone(), recognizer)?,
            voter: Voter::new(mission.vote),
            scratch: Scratch::default(),
            seen: Vec::new(),
        })
    }

    pub fn recognizer(&self) -> &Recognizer {
        &self.recognizer
    }

    /// Detects, recognises and votes on one frame.
    pub fn observe(&mut self, image: &GrayImage) -> FrameOutcome {
        let t0 = Instant::now();
        let detections = self.detector.detect(image);
        let t1 = Instant::now();
        self.seen.clear();
        let sightings: Vec<Sighting> = detections
            .into_iter()
            .map(|d| recognize(&self.recognizer, d, &mut self.scratch))
            .collect();
        self.seen.extend(
            sightings
                .iter()
                .filter_map(|s| s.recognition.known().map(|k| k.0)),
        );
        let t2 = Instant::now();
        self.voter.push_frame(&self.seen);
        FrameOutcome {
            sightings,
            candidate: self.voter.candidate(),
            detect: t1 - t0,
            recognize: t2 - t1,
        }
    }

    /// Every pattern that could fire after the last frame, best first (see
    /// [`Voter::candidates`]).
    pub fn candidates(&self) -> Vec<usize> {
        self.voter.candidates()
    }

    /// Marks `pattern` as fired (see [`Voter::fired`]): it fires again only after its sequence
    /// is over and it has then left the view, or never with `once`.
    pub fn fired(&mut self, pattern: usize, once: bool) {
        self.voter.fired(pattern, once);
    }

    /// The sequence `pattern` fired has ended (see [`Voter::sequence_done`]).
    pub fn sequence_done(&mut self, pattern: usize) {
        self.voter.sequence_done(pattern);
    }

    /// Votes for `pattern` in the current window.
    pub fn votes(&self, pattern: usize) -> usize {
        self.voter.votes(pattern)
    }
}
