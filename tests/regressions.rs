//! Fuzzing in the normal suite: every committed seed (fuzz/seeds/<target>/) and every input a
//! fuzzer ever crashed on (fuzz/regressions/<target>/) goes through the same code the libFuzzer
//! targets run (fuzz/harness.rs), so a fixed crash stays fixed without cargo-fuzz or nightly.
//! Named tests below pin each crash that was found and fixed.

use std::path::{Path, PathBuf};

#[path = "../fuzz/harness.rs"]
mod harness;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Files of `dir`, in name order (none when it does not exist).
fn inputs(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = match std::fs::read_dir(dir) {
        Ok(rd) => rd
            .filter_map(|e| e.ok())
            .map(|e| e.path())
            .filter(|p| p.is_file())
            .collect(),
        Err(_) => Vec::new(),
    };
    v.sort();
    v
}

fn replay(target: &str, run: fn(&[u8])) -> usize {
    let mut n = 0;
    for sub in ["seeds", "regressions"] {
        for p in inputs(&root().join("fuzz").join(sub).join(target)) {
            let data = std::fs::read(&p).unwrap();
            let r = std::panic::catch_unwind(|| run(&data));
            assert!(r.is_ok(), "{target}: {} panics", p.display());
            n += 1;
        }
    }
    n
}

#[test]
fn every_seed_and_past_crash_input_runs_clean() {
    for (target, run) in harness::TARGETS {
        let n = replay(target, run);
        assert!(
            n > 0,
            "fuzz/seeds/{target}/ is empty: run python3 scripts/fuzz-seeds.py"
        );
    }
}

/// The seeds are real inputs, not noise: each parser accepts its own kind.
#[test]
fn seeds_are_real_inputs() {
    let seed = |t: &str, f: &str| std::fs::read(root().join("fuzz/seeds").join(t).join(f)).unwrap();
    let state = hopdrone::tello::State::parse(&seed("state_parse", "sdk-doc")).unwrap();
    assert_eq!(state.bat, Some(51));
    let text = String::from_utf8(seed("pattern_toml", "builtin")).unwrap();
    assert!(hopdrone::hopfield::PatternSet::from_toml_str(&text).is_ok());
    let text = String::from_utf8(seed("mission_toml", "inline")).unwrap();
    let m = hopdrone::pilot::Mission::parse(&text, Path::new(".")).unwrap();
    assert_eq!(m.bindings.len(), 3);
    let text = String::from_utf8(seed("scenario_toml", "small")).unwrap();
    assert!(hopdrone::tello::sim::Scenario::from_toml_str(&text).is_ok());
    let c: hopdrone::tello::Command = "go 100 0 80 30 m1".parse().unwrap();
    assert_eq!(c.to_string(), "go 100 0 80 30 m1");
    // The decoder seed is a whole picture (after its control byte).
    let mut d = hopdrone::video::Decoder::new().unwrap();
    let img = d
        .decode(&seed("decoder", "baseline-idr")[1..])
        .unwrap()
        .expect("a picture");
    assert_eq!(img.dimensions(), (960, 720));
    // The SPS seeds are the clips' parameter sets (after their control byte).
    let s = hopdrone::video::sps::parse_sps(&seed("sps_parse", "main")[1..], false).unwrap();
    assert_eq!(
        (s.profile_idc, s.coded_width, s.coded_height),
        (77, 960, 720)
    );
    assert!(hopdrone::video::sps::parse_sps(&seed("sps_parse", "high-allowed")[1..], true).is_ok());
    // The detector seed holds one readable marker.
    let raw = seed("detect", "marker-80");
    let img = image::GrayImage::from_raw(80, 80, raw[2..].to_vec()).unwrap();
    let found = hopdrone::detect::Detector::default().detect(&img);
    assert_eq!(found.len(), 1, "{found:?}");
}
