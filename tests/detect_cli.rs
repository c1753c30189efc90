//! `hopdrone detect` end to end: JSON format, folders in name order, bad files, debug images.

mod common_cli;
use common_cli::*;
mod common_detect;
use common_detect::*;

use std::path::PathBuf;

use glam::Vec2;
use hopdrone::GridSize;

#[test]
fn json_lines_for_a_folder_in_name_order_and_bad_files_reported() {
    let dir = temp_dir("json");
    let g = random_grid(GridSize::DEFAULT, 77);
    let r = facing(g.clone(), 180.0, Vec2::new(480.0, 360.0), 0.0).render();
    r.image.save(dir.join("b-marker.png")).unwrap();
    let empty = hopdrone::render::scene::Scene::new().render();
    empty.image.save(dir.join("a-empty.png")).unwrap();
    std::fs::write(dir.join("notes.txt"), "not an image").unwrap();
    let bad = dir.join("broken.png");
    std::fs::write(&bad, b"\x89PNG garbage").unwrap();

    let out = hopdrone()
        .arg("detect")
        .arg("--json")
        .arg(&dir)
        .arg(&bad)
        .output()
        .unwrap();
    let stdout = String::from_utf8(out.stdout).unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "a failed file makes the exit code non-zero"
    );
    assert!(
        stderr.contains("broken.png"),
        "error names the file: {stderr}"
    );
    let lines: Vec<serde_json::Value> = stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    // broken.png appears twice (inside the folder and named), both fail; the txt file is skipped.
    assert_eq!(lines.len(), 2, "{stdout}");
    assert!(lines[0]["source"]
        .as_str()
        .unwrap()
        .ends_with("a-empty.png"));
    assert_eq!(lines[0]["detections"].as_array().unwrap().len(), 0);
    let f = &lines[1];
    assert!(f["source"].as_str().unwrap().ends_with("b-marker.png"));
    assert_eq!(f["frame"], 0);
    assert_eq!(
        (f["width"].as_u64(), f["height"].as_u64()),
        (Some(960), Some(720))
    );
    assert!(f["detect_ms"].as_f64().unwrap() > 0.0);
    assert!(f.get("decode_ms").is_none(), "images are not decoded: {f}");
    let d = &f["detections"][0];
    assert_eq!(d["bits"].as_str().unwrap(), g.to_bit_string());
    assert_eq!(
        (d["rows"].as_u64(), d["cols"].as_u64()),
        (Some(10), Some(10))
    );
    assert!(d["margin"].as_f64().unwrap() > 0.5);
    let c0 = &d["corners"][0];
    let t0 = r.markers[0].corners[0];
    assert!((c0[0].as_f64().unwrap() - t0.x as f64).abs() < 0.5);
    assert!((c0[1].as_f64().unwrap() - t0.y as f64).abs() < 0.5);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn human_summary_grid_option_and_debug_images() {
    let dir = temp_dir("debug");
    let size = GridSize::new(6, 6).unwrap();
    let g = random_grid(size, 5);
    let r = facing(g.clone(), 150.0, Vec2::new(400.0, 300.0), 20.0).render();
    let img = dir.join("six.png");
    r.image.save(&img).unwrap();
    let dbg = dir.join("stages");
    let out = hopdrone()
        .args(["detect", "--grid", "6x6", "--debug-dir"])
        .arg(&dbg)
        .arg(&img)
        .output()
        .unwrap();
    succeeded(&out);
    let stdout = String::from_utf8(out.stdout).unwrap();
    assert!(stdout.contains("1 marker in"), "{stdout}");
    assert!(stdout.contains("6x6"));
    let mut names: Vec<String> = std::fs::read_dir(&dbg)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    names.sort();
    for stage in [
        "1-gray",
        "2-search",
        "3-threshold",
        "4-contours",
        "5-candidates",
        "6-rectified-0",
        "7-grid-0",
    ] {
        assert!(
            names.iter().any(|n| n == &format!("six-0000-{stage}.png")),
            "{stage} missing in {names:?}"
        );
    }
    // Without the right grid, nothing is read.
    let out = hopdrone()
        .args(["detect", "--json"])
        .arg(&img)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["detections"].as_array().unwrap().len(), 0);
    // An empty folder is an error (nothing to do is a mistake), named.
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let out = hopdrone().arg("detect").arg(&empty).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("no PNG, JPEG or .h264"));
    // A missing file is named.
    let out = hopdrone()
        .args(["detect", "/nonexistent/x.png"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/nonexistent/x.png"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn h264_files_are_read_frame_by_frame() {
    let clip = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("testdata/markers-baseline.h264");
    let out = hopdrone()
        .args(["detect", "--json"])
        .arg(&clip)
        .output()
        .unwrap();
    succeeded(&out);
    let lines: Vec<serde_json::Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 24);
    for (i, f) in lines.iter().enumerate() {
        assert_eq!(f["frame"].as_u64(), Some(i as u64));
        assert_eq!(f["detections"].as_array().unwrap().len(), 2, "frame {i}");
        // openh264's own call, timed per picture.
        let ms = f["decode_ms"]
            .as_f64()
            .unwrap_or_else(|| panic!("frame {i}: {f}"));
        assert!(ms > 0.0 && ms < 10_000.0, "frame {i}: decode_ms {ms}");
    }
    // An unsupported stream is a clear, named failure.
    let high = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("testdata/markers-high.h264");
    let out = hopdrone().arg("detect").arg(&high).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("markers-high.h264") && err.contains("High"),
        "{err}"
    );
}

/// The `error:` lines of a run's stderr.
fn error_lines(stderr: &str) -> Vec<&str> {
    stderr.lines().filter(|l| l.starts_with("error:")).collect()
}

#[test]
fn each_bad_input_is_one_error_and_counted_once() {
    let dir = temp_dir("count");
    let g = random_grid(GridSize::DEFAULT, 11);
    let good = dir.join("m.png");
    facing(g, 180.0, Vec2::new(480.0, 360.0), 0.0)
        .render()
        .image
        .save(&good)
        .unwrap();
    let high = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("testdata/markers-high.h264");
    // An unsupported stream (every picture fails) and a good image: one error, one failure.
    let out = hopdrone()
        .arg("detect")
        .arg(&high)
        .arg(&good)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stdout.contains("m.png [frame 0] 960x720: 1 marker in"),
        "{stdout}"
    );
    let errors = error_lines(&stderr);
    assert_eq!(errors.len(), 1, "{stderr}");
    assert!(errors[0].contains("markers-high.h264") && errors[0].contains("High"));
    assert!(stderr.contains("\n1 input failed"), "{stderr}");
    // Three bad inputs of three kinds among good ones: three errors, "3 inputs failed".
    let broken = dir.join("broken.png");
    std::fs::write(&broken, b"\x89PNG garbage").unwrap();
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    let out = hopdrone()
        .arg("detect")
        .arg(&good)
        .arg(&high)
        .arg(&broken)
        .arg(&good)
        .arg(&empty)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(stdout.matches(": 1 marker in").count(), 2, "{stdout}");
    let errors = error_lines(&stderr);
    assert_eq!(errors.len(), 3, "{stderr}");
    for (e, name) in errors
        .iter()
        .zip(["markers-high.h264", "broken.png", "empty"])
    {
        assert!(e.contains(name), "{e}");
    }
    assert!(stderr.contains("\n3 inputs failed"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn markers_of_another_grid_bring_a_hint_and_nothing_else() {
    let dir = temp_dir("hint");
    let six = random_grid(GridSize::new(6, 6).unwrap(), 5);
    let img = dir.join("six.png");
    facing(six, 150.0, Vec2::new(400.0, 300.0), 20.0)
        .render()
        .image
        .save(&img)
        .unwrap();
    let blank = dir.join("blank.png");
    hopdrone::render::scene::Scene::new()
        .render()
        .image
        .save(&blank)
        .unwrap();
    let photos = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("testdata/realphotos");
    let mut checked = 0;
    // A render and two real photos (AprilTag 36h11: 6×6 cells; ArUco 5×5), read as 10×10.
    for (path, grid) in [
        (img.clone(), "6x6"),
        (photos.join("duckietown/test_image.png"), "6x6"),
        (photos.join("ubiquity/403.jpg"), "5x5"),
    ] {
        let out = hopdrone().arg("detect").arg(&path).output().unwrap();
        let stdout = succeeded(&out);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(stdout.contains(": 0 markers in"), "{stdout}");
        assert!(
            stderr.contains("no 10x10 marker")
                && stderr.contains(&format!("as a {grid} marker: try --grid {grid}")),
            "{}: {stderr}",
            path.display()
        );
        // The hint is right: with it, the markers read.
        let out = hopdrone()
            .args(["detect", "--grid", grid])
            .arg(&path)
            .output()
            .unwrap();
        let stdout = succeeded(&out);
        assert!(!stdout.contains(": 0 markers in"), "{stdout}");
        assert!(!String::from_utf8_lossy(&out.stderr).contains("hint"));
        checked += 1;
    }
    // With patterns of the other size, the hint says to match the patterns instead.
    let out = hopdrone()
        .args(["detect", "--patterns", "builtin"])
        .arg(&img)
        .output()
        .unwrap();
    succeeded(&out);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        stderr.contains("the patterns are 10x10") && stderr.contains("--grid 6x6"),
        "{stderr}"
    );
    // Nothing square in the frame: no hint. JSON stays on stdout, the hint on stderr.
    let out = hopdrone().arg("detect").arg(&blank).output().unwrap();
    succeeded(&out);
    assert_eq!(String::from_utf8_lossy(&out.stderr), "");
    let out = hopdrone()
        .args(["detect", "--json"])
        .arg(&img)
        .output()
        .unwrap();
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["detections"].as_array().unwrap().len(), 0);
    assert!(String::from_utf8_lossy(&out.stderr).contains("try --grid 6x6"));
    checked += 3;
    assert_eq!(checked, 6);
    let _ = std::fs::remove_dir_all(&dir);
}
