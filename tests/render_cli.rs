//! `hopdrone render …` end to end: files written, sizes right, bad input refused with a clear error.

mod common_cli;
use common_cli::*;

use std::path::PathBuf;

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("hopdrone-render-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn bits100() -> String {
    (0..100)
        .map(|i| if (i * 7 + i / 10) % 3 == 0 { '0' } else { '1' })
        .collect()
}

#[test]
fn marker_png_has_physical_size_and_exact_cells() {
    let out = tmp("m.png");
    let o = hopdrone()
        .args(["render", "marker", "--bits", &bits100(), "--grid", "10x10"])
        .args([
            "--size-mm",
            "60",
            "--dpi",
            "200",
            "--quiet-cells",
            "1",
            "-o",
        ])
        .arg(&out)
        .output()
        .unwrap();
    succeeded(&o);
    // 60 mm at 200 dpi = 472.4 px over 12 cells → 39 px per cell; 14 cells with the quiet zone.
    let img = image::open(&out).unwrap().to_luma8();
    assert_eq!(img.dimensions(), (14 * 39, 14 * 39));
    let bytes = std::fs::read(&out).unwrap();
    let at = bytes
        .windows(4)
        .position(|w| w == b"pHYs")
        .expect("pHYs chunk");
    let ppm = u32::from_be_bytes(bytes[at + 4..at + 8].try_into().unwrap());
    let border_mm = 12.0 * 39.0 / ppm as f64 * 1000.0;
    assert!((border_mm - 60.0).abs() < 0.01, "{border_mm}");
    let grid = hopdrone::BitGrid::parse(hopdrone::GridSize::DEFAULT, &bits100()).unwrap();
    assert_eq!(img, hopdrone::render::marker_image(&grid, 39, 1));
}

#[test]
fn marker_svg_is_in_millimetres() {
    let out = tmp("m.svg");
    let o = hopdrone()
        .args([
            "render",
            "marker",
            "--bits",
            &bits100(),
            "--size-mm",
            "120",
            "-o",
        ])
        .arg(&out)
        .output()
        .unwrap();
    succeeded(&o);
    let svg = std::fs::read_to_string(&out).unwrap();
    // 120 mm over 12 border cells = 10 mm a cell; 16 cells with the default 2-cell quiet zone.
    assert!(svg.contains(r#"width="160.0000mm""#), "{svg}");
}

#[test]
fn bad_bits_grid_and_format_are_refused_clearly() {
    let cases: [(&[&str], &str); 4] = [
        (&["--bits", "0101"], "needs 100 bits, got 4"),
        (
            &["--bits", "0101", "--grid", "3x3"],
            "each side must be 4 to 16",
        ),
        (
            &["--bits", "0101", "--grid", "tenxten"],
            "is not a grid size",
        ),
        (
            &["--bits", "0101 0101 0101 010", "--grid", "4x4"],
            "needs 16 bits, got 15",
        ),
    ];
    for (args, want) in cases {
        let o = hopdrone()
            .args(["render", "marker"])
            .args(args)
            .arg("-o")
            .arg(tmp("bad.png"))
            .output()
            .unwrap();
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(want), "{args:?}: {err}");
    }
    let o = hopdrone()
        .args(["render", "marker", "--bits", &"2".repeat(100), "-o"])
        .arg(tmp("bad.png"))
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&o.stderr).contains("only '0' and '1'"));
    let o = hopdrone()
        .args(["render", "marker", "--bits", &bits100(), "-o"])
        .arg(tmp("m.gif"))
        .output()
        .unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains(".png or .svg"));
}

#[test]
fn scene_writes_a_frame_and_its_truth() {
    let out = tmp("frame.png");
    let o = hopdrone()
        .args([
            "render",
            "scene",
            "--distance",
            "1.5",
            "--yaw",
            "-30",
            "--roll",
            "12",
        ])
        .args([
            "--background",
            "tv",
            "--noise",
            "3",
            "--blur",
            "0.7",
            "--seed",
            "4",
            "-o",
        ])
        .arg(&out)
        .output()
        .unwrap();
    succeeded(&o);
    let img = image::open(&out).unwrap().to_luma8();
    assert_eq!(img.dimensions(), (960, 720));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let m = &v["markers"][0];
    assert_eq!(m["visible"], true);
    assert_eq!(m["corners"].as_array().unwrap().len(), 4);
    let side = m["side_px"].as_f64().unwrap();
    // 0.2 m at 1.5 m: 123 px head-on, a little less turned by 30°.
    assert!(side > 100.0 && side < 123.0, "{side}");
}

#[test]
fn scene_refuses_bad_numbers_with_a_clear_error() {
    for (args, want) in [
        (
            &["--distance", "-1"][..],
            "--distance must be a positive number of metres",
        ),
        (&["--noise", "nan"][..], "--noise must be between 0 and 100"),
        (&["--size", "5x5"][..], "16 to 8192 pixels"),
        (&["--offset", "1"][..], "write X,Y"),
    ] {
        let o = hopdrone()
            .args(["render", "scene"])
            .args(args)
            .arg("-o")
            .arg(tmp("bad-scene.png"))
            .output()
            .unwrap();
        assert!(!o.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains(want), "{args:?}: {err}");
    }
}

#[test]
fn a_sheet_goes_where_o_says_and_several_pages_are_named() {
    let dir = temp_dir("sheet-files");
    let mut checked = 0;
    // The default mission at 150 mm takes ten pages: each is a file, and the message says so
    // and how to get one file.
    let out = run_ok(
        hopdrone()
            .args(["render", "sheet", "-o"])
            .arg(dir.join("sheet.svg")),
    );
    for i in 1..=10 {
        assert!(dir.join(format!("sheet-{i}.svg")).is_file(), "page {i}");
        checked += 1;
    }
    assert!(!dir.join("sheet.svg").exists());
    assert!(
        out.contains("on 10 pages")
            && out.contains("sheet-1.svg … ")
            && out.contains("sheet-10.svg, not ")
            && out.contains("--one-page puts them all in"),
        "{out}"
    );
    // --one-page: exactly the file -o names, every marker on it, at the size the message says.
    for ext in ["svg", "png"] {
        let file = dir.join(format!("one.{ext}"));
        let out = run_ok(
            hopdrone()
                .args(["render", "sheet", "--one-page", "-o"])
                .arg(&file),
        );
        assert!(file.is_file() && out.contains("on 1 page,"), "{out}");
        assert!(!out.contains("a file of its own"), "{out}");
        let desc = hopdrone::render::sheet::SheetDescription::from_toml(
            &std::fs::read_to_string(dir.join("one.layout.toml")).unwrap(),
        )
        .unwrap();
        assert_eq!(desc.markers.len(), 10);
        assert!(desc.markers.iter().all(|m| m.page == 1));
        let mm = desc.markers[0].width_mm;
        assert!(out.contains(&format!("border {mm} mm")) && (30.0..=60.0).contains(&mm));
        checked += 1;
    }
    assert_eq!(checked, 12);
    let _ = std::fs::remove_dir_all(&dir);
}
