//! `hopdrone detect --patterns`: each detection says which pattern it is, in which rotation, with
//! corners from the printed top-left; markers that are no pattern say so.

mod common_cli;
use common_cli::*;

use hopdrone::pilot::Mission;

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
    // `builtin` names the patterns as the default mission does.
    let set = Mission::builtin().patterns;
    assert_eq!(set.patterns[0].name, "takeoff");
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
        assert_eq!(d["pattern"], set.patterns[index].name, "roll {roll}");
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

/// The pattern each detection is named by, with `args` added to `detect --json`.
fn names(png: &std::path::Path, args: &[&str]) -> Vec<serde_json::Value> {
    let out = hopdrone()
        .arg("detect")
        .arg(png)
        .arg("--json")
        .args(args)
        .output()
        .unwrap();
    json(&out)["detections"]
        .as_array()
        .unwrap()
        .iter()
        .map(|d| d["pattern"].clone())
        .collect()
}

#[test]
fn mission_names_patterns_as_the_mission_does() {
    let mut checked = 0;
    // The built-in missions by name: a marker of each of a few patterns is named as the
    // mission names it, and as `--patterns builtin` does for the default mission.
    for mission in Mission::BUILTIN_NAMES {
        let m = Mission::builtin_named(mission).unwrap();
        for index in [0usize, 1, 4] {
            let p = &m.patterns.patterns[index];
            let png = tmp(&format!("{mission}-{index}.png"));
            let scene = hopdrone()
                .args(["render", "scene", "--bits", &p.grid.to_bit_string(), "-o"])
                .arg(&png)
                .output()
                .unwrap();
            succeeded(&scene);
            assert_eq!(names(&png, &["--mission", mission]), [p.name.as_str()]);
            if mission == "default" {
                assert_eq!(names(&png, &["--patterns", "builtin"]), [p.name.as_str()]);
            }
            checked += 1;
        }
    }
    // A mission file: its own names, its inline bits.
    let set = Mission::builtin().patterns;
    let bits = set.patterns[2].grid.to_bit_string();
    let file = tmp("mine.toml");
    std::fs::write(
        &file,
        format!("[[pattern]]\nname = \"hello\"\nbits = \"{bits}\"\ncommands = []\n"),
    )
    .unwrap();
    let png = tmp("default-1.png");
    assert_eq!(
        names(&png, &["--mission", file.to_str().unwrap()]),
        [serde_json::Value::Null]
    );
    let png = tmp("hello.png");
    let scene = hopdrone()
        .args(["render", "scene", "--bits", &bits, "-o"])
        .arg(&png)
        .output()
        .unwrap();
    succeeded(&scene);
    assert_eq!(
        names(&png, &["--mission", file.to_str().unwrap()]),
        ["hello"]
    );
    checked += 2;
    // One source of names at a time; an unknown mission is named with the built-in ones.
    let out = hopdrone()
        .arg("detect")
        .arg(&png)
        .args(["--mission", "default", "--patterns", "builtin"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = hopdrone()
        .arg("detect")
        .arg(&png)
        .args(["--mission", "nope"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("nope") && err.contains("course-blind"),
        "{err}"
    );
    checked += 2;
    assert_eq!(checked, 13);
}
