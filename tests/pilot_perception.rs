//! The pilot's eyes on rendered frames: what fires, what never does.

use glam::Vec2;
use hopdrone::grid::BitGrid;
use hopdrone::hopfield::Recognition;
use hopdrone::pilot::{Mission, Perception};
use hopdrone::render::background::Background;
use hopdrone::render::scene::{MarkerPlacement, Scene};
use rand::{Rng, SeedableRng};

fn frame_with(grid: Option<&BitGrid>, roll: f32, seed: u64) -> image::GrayImage {
    let mut scene = Scene::new()
        .background(Background::clutter())
        .noise(3.0)
        .seed(seed);
    if let Some(g) = grid {
        scene = scene.marker(MarkerPlacement::facing(
            g.clone(),
            180.0,
            Vec2::new(470.0, 350.0),
            roll,
        ));
    }
    scene.render().image
}

#[test]
fn one_or_two_frames_fire_nothing_three_of_five_do() {
    let mission = Mission::builtin();
    let mut eye = Perception::new(&mission).unwrap();
    let forward = &mission.patterns.patterns[1].grid;
    // Seen in frames 0, 3 and 8: at most two in any five consecutive frames.
    let pattern = [
        true, false, false, true, false, false, false, false, true, false,
    ];
    for (i, &show) in pattern.iter().enumerate() {
        let img = frame_with(show.then_some(forward), 0.0, i as u64);
        let out = eye.observe(&img);
        if show {
            assert!(
                matches!(out.sightings.as_slice(), [s] if s.recognition.known() == Some((1, 0))),
                "frame {i}: the marker is recognised: {:?}",
                out.sightings
            );
        }
        assert_eq!(out.candidate, None, "frame {i} fired from too few frames");
    }
    // Three frames in a row complete the vote.
    let mut fired = None;
    for i in 0..3 {
        let out = eye.observe(&frame_with(Some(forward), 0.0, 100 + i));
        fired = out.candidate;
    }
    assert_eq!(fired, Some(1));
}

#[test]
fn unknown_and_random_patterns_fire_nothing() {
    let mission = Mission::builtin();
    let mut eye = Perception::new(&mission).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut read = 0;
    for i in 0..12 {
        let bits = (0..100).map(|_| rng.random::<bool>()).collect();
        let random = BitGrid::new(mission.patterns.size, bits).unwrap();
        let out = eye.observe(&frame_with(Some(&random), 0.0, 200 + i));
        for s in &out.sightings {
            read += 1;
            assert!(
                matches!(s.recognition, Recognition::Unknown { .. }),
                "a random grid was taken for a pattern: {:?}",
                s.recognition
            );
        }
        assert_eq!(out.candidate, None);
    }
    assert!(
        read >= 10,
        "the random markers were read as markers ({read} of 12)"
    );
    // The same random pattern in every frame fires nothing either.
    let bits = (0..100).map(|_| rng.random::<bool>()).collect();
    let random = BitGrid::new(mission.patterns.size, bits).unwrap();
    for i in 0..8 {
        assert_eq!(
            eye.observe(&frame_with(Some(&random), 0.0, 300 + i))
                .candidate,
            None
        );
    }
}

#[test]
fn the_television_distractor_fires_nothing() {
    let mission = Mission::builtin();
    let mut eye = Perception::new(&mission).unwrap();
    for i in 0..10 {
        let img = Scene::new()
            .background(Background::TvDistractor)
            .noise(3.0)
            .seed(400 + i)
            .render()
            .image;
        let out = eye.observe(&img);
        assert!(out.sightings.is_empty(), "frame {i}: {:?}", out.sightings);
        assert_eq!(out.candidate, None);
    }
}

#[test]
fn a_turned_marker_is_recognised_with_its_rotation_and_printed_corners() {
    let mission = Mission::builtin();
    let mut eye = Perception::new(&mission).unwrap();
    let land = &mission.patterns.patterns[6].grid;
    for (roll, k) in [(90.0, 1u8), (180.0, 2), (270.0, 3), (20.0, 0)] {
        let scene = Scene::new()
            .marker(MarkerPlacement::facing(
                land.clone(),
                200.0,
                Vec2::new(480.0, 360.0),
                roll,
            ))
            .seed(7);
        let rendered = scene.render();
        let out = eye.observe(&rendered.image);
        let [s] = out.sightings.as_slice() else {
            panic!("roll {roll}: {:?}", out.sightings)
        };
        assert_eq!(s.recognition.known(), Some((6, k)), "roll {roll}");
        let truth = rendered.markers[0].corners;
        for (got, want) in s.detection.corners.iter().zip(truth) {
            assert!(
                got.distance(want) < 1.0,
                "roll {roll}: printed corners {:?} vs truth {truth:?}",
                s.detection.corners
            );
        }
        assert_eq!(&s.detection.bits, land, "bits in the printed orientation");
    }
}
