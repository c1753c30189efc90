//! One frame's worth of seeing: detect markers, recognise each, and vote.
//!
//! Kept apart from the flight loop so that it can be tested on rendered frames alone, with no
//! drone and no network.

use std::time::{Duration, Instant};

use image::GrayImage;

use super::mission::Mission;
use super::vote::Voter;
use crate::camera::Camera;
use crate::detect::pose::{estimate_detection, MarkerPose};
use crate::detect::{Detection, Detector, DetectorConfig};
use crate::grid::GridSize;
use crate::hopfield::{Recognition, Recognizer, RecognizerConfig, Scratch};

/// A marker seen in a frame and what recognition made of it.
#[derive(Debug, Clone)]
pub struct Sighting {
    /// Corners in the printed orientation when recognised, as detected otherwise.
    pub detection: Detection,
    /// Which pattern, or why none.
    pub recognition: Recognition,
    /// Where the marker is (camera frame), when it was recognised and the mission gives its
    /// printed size (`marker_size`): R follows the printed orientation.
    pub pose: Option<MarkerPose>,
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
        pose: None,
    }
}

/// What one frame gave.
#[derive(Debug, Clone)]
pub struct FrameOutcome {
    /// Every marker read in the frame.
    pub sightings: Vec<Sighting>,
    /// The best pattern whose vote is complete and which is armed, if any. The caller decides
    /// whether it may fire now (the flight loop does not fire while a command sequence runs) and
    /// calls [`Perception::fired`] when it does; [`Perception::candidates`] lists the others.
    pub candidate: Option<usize>,
    /// Time spent detecting, and recognising (with the poses of recognised markers).
    pub detect: Duration,
    /// Time spent recognising, poses included.
    pub recognize: Duration,
}

/// Detector + recognizer + vote for one mission.
pub struct Perception {
    detector: Detector,
    recognizer: Recognizer,
    voter: Voter,
    scratch: Scratch,
    seen: Vec<usize>,
    /// Printed size per pattern (m), from the mission.
    sizes: Vec<Option<f64>>,
    printed: GridSize,
    camera: Camera,
    /// The camera fitted to the last frame size (None: it does not fit that size).
    fitted: Option<((u32, u32), Option<Camera>)>,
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

    /// Builds the stages with these detector and recognizer settings (`detect --config` and the
    /// tests use other ones).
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
            sizes: (0..mission.patterns.len())
                .map(|i| mission.marker_size(i))
                .collect(),
            printed: mission.patterns.size,
            camera: Camera::tello_calibrated(),
            fitted: None,
        })
    }

    /// Measures poses through `camera` (default: the built-in `tello`,
    /// [`Camera::tello_calibrated`]); scaled to each frame's size when it gives its own.
    pub fn with_camera(mut self, camera: Camera) -> Self {
        self.camera = camera;
        self.fitted = None;
        self
    }

    /// The camera for a frame of this size, if it fits it.
    fn camera_for(&mut self, width: u32, height: u32) -> Option<Camera> {
        match self.fitted {
            Some((size, cam)) if size == (width, height) => cam,
            _ => {
                let cam = match self.camera.for_image(width, height) {
                    Ok(c) => Some(c),
                    Err(e) => {
                        tracing::warn!("no marker poses: {e}");
                        None
                    }
                };
                self.fitted = Some(((width, height), cam));
                cam
            }
        }
    }

    /// The recognizer, for its set and radius.
    pub fn recognizer(&self) -> &Recognizer {
        &self.recognizer
    }

    /// Detects, recognises and votes on one frame.
    pub fn observe(&mut self, image: &GrayImage) -> FrameOutcome {
        let t0 = Instant::now();
        let detections = self.detector.detect(image);
        let t1 = Instant::now();
        self.seen.clear();
        let mut sightings: Vec<Sighting> = detections
            .into_iter()
            .map(|d| recognize(&self.recognizer, d, &mut self.scratch))
            .collect();
        if self.sizes.iter().any(Option::is_some) {
            let camera = self.camera_for(image.width(), image.height());
            for s in &mut sightings {
                let size = s
                    .recognition
                    .known()
                    .and_then(|(i, _)| self.sizes.get(i).copied().flatten());
                if let (Some(size), Some(cam)) = (size, &camera) {
                    s.pose = estimate_detection(&s.detection, size, self.printed, cam).ok();
                }
            }
        }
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
