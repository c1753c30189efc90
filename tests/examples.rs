//! The examples run, not only build: each program's logic on the inputs it falls back to (and
//! a Tello photo), with the outcome checked. `cargo test` builds the programs themselves; here
//! their files are included as modules, so what is tested is exactly what they run.

use hopdrone::experiment::photos::{PhotoSet, Read};
use hopdrone::grid::GridSize;
use hopdrone::hopfield::{PatternSet, Recognition, Recognizer};
use hopdrone::pilot::{Mission, Outcome};
use hopdrone::rig::demo::{expected_commands, DemoConfig};

#[allow(dead_code)]
#[path = "../examples/read_markers.rs"]
mod read_markers;

#[allow(dead_code)]
#[path = "../examples/recognize_bits.rs"]
mod recognize_bits;

#[allow(dead_code)]
#[path = "../examples/fly_simulator.rs"]
mod fly_simulator;

#[test]
fn read_markers_reads_its_two_rendered_cards() {
    let markers = read_markers::read_markers(&read_markers::rendered(), GridSize::DEFAULT);
    let recognizer = Recognizer::builtin();
    let mut known: Vec<(usize, u8, usize)> = markers
        .iter()
        .filter_map(|m| match recognizer.recognize(&m.bits) {
            Recognition::Known {
                index,
                rotation,
                distance,
                ..
            } => Some((index, rotation, distance)),
            Recognition::Unknown { .. } => None,
        })
        .collect();
    known.sort();
    // The upright card and the one turned 30° both read as printed: patterns 0 and 1, upright,
    // every bit right.
    assert_eq!(markers.len(), 2);
    assert_eq!(known, [(0, 0, 0), (1, 0, 0)]);
}

#[test]
fn read_markers_reads_a_tello_photo_of_6x6_tags() {
    let set = PhotoSet::load("testdata/realphotos".as_ref()).unwrap();
    let photo = set
        .photos
        .iter()
        .find(|p| p.path == "tello/1901.png")
        .unwrap();
    let image = image::open(set.path_of(photo)).unwrap().to_luma8();
    let markers = read_markers::read_markers(&image, GridSize::new(6, 6).unwrap());
    let reads: Vec<Read> = markers
        .iter()
        .map(|m| Read {
            corners: m.corners,
            bits: m.bits.clone(),
        })
        .collect();
    let score = set.score(photo, &reads);
    assert_eq!(score.truth(), 31);
    assert!(
        score.found() >= 30,
        "found {} of {}",
        score.found(),
        score.truth()
    );
    assert_eq!((score.wrong_reads, score.false_positives), (0, 0));
}

#[test]
fn recognize_bits_names_the_turned_and_the_exact_pattern_and_rejects_a_blank() {
    let set = PatternSet::builtin();
    let samples = recognize_bits::samples(&set);
    let recognizer = Recognizer::builtin();
    let answers = recognize_bits::recognize_all(&recognizer, &samples);
    assert_eq!(answers.len(), 3);
    let known: Vec<Option<(usize, u8)>> = answers.iter().map(|(_, r)| r.known()).collect();
    assert_eq!(known, [Some((0, 1)), Some((1, 0)), None]);
    let Recognition::Known { distance, .. } = &answers[0].1 else {
        unreachable!()
    };
    assert_eq!(*distance, 3, "the three misread cells");
}

#[test]
fn fly_simulator_flies_the_whole_default_mission_and_lands() {
    // Twice the example's time scale, as tests/demo.rs flies it.
    let config = DemoConfig {
        time_scale: 4.0,
        ..DemoConfig::default()
    };
    let mut events = 0usize;
    let (report, landed, record) = fly_simulator::fly(&config, &mut |_| events += 1).unwrap();
    assert_eq!(report.outcome, Outcome::Landed, "fired {:?}", report.fired);
    assert!(landed);
    assert_eq!(
        record.motion_commands(),
        expected_commands(&Mission::builtin())
    );
    assert!(events > 0 && report.frames > 0);
}
