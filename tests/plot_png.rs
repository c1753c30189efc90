//! `--plot x.png` writes a real PNG chart; other extensions fail before any work.

mod common_cli;
use common_cli::*;

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("hopdrone-plot-png-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn noise_experiment_writes_a_png_chart() {
    let dir = tmp("noise");
    let (png, csv) = (dir.join("x.png"), dir.join("x.csv"));
    let out = hopdrone()
        .args([
            "experiment",
            "noise",
            "--random",
            "10",
            "--reps",
            "2",
            "--max-flips",
            "4",
        ])
        .args(["--methods", "hebbian:1", "-q", "--plot"])
        .arg(&png)
        .arg("--csv")
        .arg(&csv)
        .output()
        .unwrap();
    succeeded(&out);
    let img = image::open(&png).unwrap().to_rgb8();
    assert_eq!(img.dimensions(), (960, 600));
    let dark = img
        .pixels()
        .filter(|p| p.0.iter().map(|&v| v as u32).sum::<u32>() < 300)
        .count();
    assert!(dark > 2000, "chart looks blank: {dark} dark pixels");
    assert!(std::fs::read_to_string(&csv).unwrap().lines().count() > 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn unknown_plot_extension_is_refused_up_front() {
    let dir = tmp("gif");
    let out = hopdrone()
        .args([
            "experiment",
            "noise",
            "--reps",
            "1",
            "--max-flips",
            "1",
            "--plot",
        ])
        .arg(dir.join("x.gif"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains(".svg or .png"), "{err}");
    assert!(!dir.join("x.gif").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
