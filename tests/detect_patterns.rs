//! `hopdrone detect --patterns`: each detection says which pattern it is, in which rotation, with
//! corners from the printed top-left; markers that are no pattern say so.

mod common_cli;
use common_cli::*;

use hopdrone::hopfield::PatternSet;

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hopdrone-detect-patterns-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn json(out: &std::process::Output) -> serde_json::Value {
    succeeded(out);
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

#[test]
fn recognised_markers_carry_pattern_rotation_and_printed_corners() {
    let set = PatternSet::builtin();
    for (index, roll, rotation) in [
        (3usize, 90.0, 90),
        (7, 180.0, 180),
        (0, 0.0, 0),
        (5, 270.0, 270),
    ] {
        let png = tmp(&format!("p{index}-{roll}.png"));
        let bits = set.patterns[index].grid.to_bit_string();
        let scene = hopdrone()
            .args([
                "render",
                "scene",
                "--bits",
                &bits,
                "--roll",
                &roll.to_string(),
                "-o",
            ])
            .arg(&png)
            .output()
            .unwrap();
        let truth = json(&scene)["markers"][0]["corners"].clone();
        let out = hopdrone()
            .arg("detect")
            .arg(&png)
            .args(["--patterns", "builtin", "--json"])
            .output()
            .unwrap();
        let frame = json(&out);
        let d = &frame["detections"][0];
        assert_eq!(frame["detections"].as_array().unwrap().len(), 1);
        assert_eq!(d["pattern"], format!("p{index}"), "roll {roll}");
        assert_eq!(d["rotation"], rotation, "roll {roll}");
        assert_eq!(d["distance"], 0);
        assert_eq!(d["bits"], bits, "bits in the printed orientation");
        for k in 0..4 {
            for a in 0..2 {
                let got = d["corners"][k][a].as_f64().unwrap();
                let want = truth[k][a].as_f64().unwrap();
                assert!(
                    (got - want).abs() < 1.0,
                    "roll {roll} corner {k}: {got} vs {want}"
                );
            }
        }
    }
}

#[test]
fn a_marker_that_is_no_pattern_has_null_fields() {
    let png = tmp("stranger.png");
    // Seeded random bits (the scene's default), far from every built-in pattern.
    let scene = hopdrone()
        .args(["render", "scene", "--seed", "99", "-o"])
        .arg(&png)
        .output()
        .unwrap();
    succeeded(&scene);
    let out = hopdrone()
        .arg("detect")
        .arg(&png)
        .args(["--patterns", "builtin", "--json"])
        .output()
        .unwrap();
    let frame = json(&out);
    let d = &frame["detections"][0];
    assert!(d["pattern"].is_null(), "{d}");
    assert!(d["rotation"].is_null());
    assert!(d["rejected"].is_string());
    // Without --patterns the fields are absent.
    let plain = json(
        &hopdrone()
            .arg("detect")
            .arg(&png)
            .arg("--json")
            .output()
            .unwrap(),
    );
    assert!(plain["detections"][0].get("pattern").is_none());
}

#[test]
fn a_missing_pattern_file_is_a_clear_error() {
    let png = tmp("any.png");
    hopdrone()
        .args(["render", "scene", "-o"])
        .arg(&png)
        .output()
        .unwrap();
    let out = hopdrone()
        .arg("detect")
        .arg(&png)
        .args(["--patterns", "/nonexistent/p.toml"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent/p.toml"), "{err}");
}
