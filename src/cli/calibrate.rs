//! `hopdrone calibrate IMAGES… --sheet SHEET -o camera.toml`: a camera (intrinsics and lens
//! distortion) from 10–30 photos of a sheet printed by `hopdrone render sheet`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context};
use hopdrone::detect::calibrate::{self, border_corners, Target, TargetMarker};
use hopdrone::detect::{Detector, DetectorConfig};
use hopdrone::render::sheet::SheetDescription;
use hopdrone::{BitGrid, GridSize};

use super::detect::{expand_paths, open_frames, InputFrame};

#[derive(clap::Args, Debug)]
pub struct Args {
    /// Photos of the flat sheet (PNG, JPEG, .h264 or folders), from different angles.
    #[arg(required = true, value_name = "IMAGES")]
    pub paths: Vec<PathBuf>,
    /// The sheet's layout, NAME.layout.toml as 'hopdrone render sheet -o NAME.svg' writes it
    /// (NAME.svg or NAME.png are taken to mean it too).
    #[arg(long, value_name = "SHEET")]
    pub sheet: PathBuf,
    /// The outer edge of the printed markers as measured on paper, metres (when the printer
    /// scaled the page; default: the size in the layout).
    #[arg(long, value_name = "M", value_parser = super::marker_size_arg)]
    pub marker_size: Option<f64>,
    /// Which page of the sheet the photos show.
    #[arg(long, default_value_t = 1)]
    pub page: usize,
    /// Write the camera here (TOML, for 'detect --camera').
    #[arg(short, long, value_name = "camera.toml")]
    pub output: PathBuf,
}

/// The layout of a sheet that 'render sheet' wrote, from NAME.svg, NAME.png or the layout file.
pub fn load_sheet(path: &Path) -> anyhow::Result<SheetDescription> {
    let layout = if path.extension().and_then(|e| e.to_str()) == Some("toml") {
        path.to_path_buf()
    } else {
        path.with_extension("layout.toml")
    };
    let text = std::fs::read_to_string(&layout).with_context(|| {
        format!(
            "cannot read the sheet layout {} (print a sheet with 'hopdrone render sheet --size-mm 40 -o calib.svg', which writes calib.layout.toml beside it)",
            layout.display()
        )
    })?;
    SheetDescription::from_toml(&text)
        .map_err(|e| anyhow::anyhow!("sheet layout {} is not valid: {e}", layout.display()))
}

pub fn run(a: Args) -> anyhow::Result<ExitCode> {
    let sheet = load_sheet(&a.sheet)?;
    let on_page: Vec<_> = sheet.markers.iter().filter(|m| m.page == a.page).collect();
    if on_page.len() < calibrate::MIN_MARKERS_PER_VIEW {
        bail!(
            "page {} of the sheet has {} marker(s); calibration needs at least {} per photo: print one with smaller markers ('hopdrone render sheet --size-mm 40')",
            a.page,
            on_page.len(),
            calibrate::MIN_MARKERS_PER_VIEW
        );
    }
    let scale = match a.marker_size {
        None => 1e-3,
        Some(m) => m / (on_page[0].width_mm / 1000.0) * 1e-3,
    };
    let grid = GridSize::new(on_page[0].rows, on_page[0].cols)?;
    let target = Target {
        markers: on_page
            .iter()
            .map(|m| {
                Ok(TargetMarker {
                    grid: BitGrid::parse(GridSize::new(m.rows, m.cols)?, &m.bits)?,
                    corners: border_corners(
                        m.x_mm * scale,
                        m.y_mm * scale,
                        m.width_mm * scale,
                        m.height_mm * scale,
                    ),
                })
            })
            .collect::<anyhow::Result<_>>()?,
    };
    let det = Detector::new(DetectorConfig::for_grid(grid));
    let mut views = Vec::new();
    let mut names = Vec::new();
    let mut size: Option<(u32, u32)> = None;
    for item in expand_paths(&a.paths) {
        let path = match item {
            Ok(p) => p,
            Err((p, e)) => bail!("{}: {e:#}", p.display()),
        };
        for frame in open_frames(&path).with_context(|| path.display().to_string())? {
            let InputFrame {
                index, image: img, ..
            } = frame.with_context(|| path.display().to_string())?;
            match size {
                None => size = Some(img.dimensions()),
                Some(s) if s != img.dimensions() => bail!(
                    "{} is {}x{} but the first photo is {}x{}: calibrate one resolution at a time",
                    path.display(),
                    img.width(),
                    img.height(),
                    s.0,
                    s.1
                ),
                Some(_) => {}
            }
            let v = target.match_view(&det.detect(&img));
            eprintln!(
                "{} [frame {index}]: {} of {} markers",
                path.display(),
                v.markers,
                target.markers.len()
            );
            names.push(format!("{} [frame {index}]", path.display()));
            views.push(v);
        }
    }
    let (w, h) = size.unwrap_or((0, 0));
    let cal = calibrate::calibrate(&views, w, h)?;
    let c = &cal.camera;
    for (name, rms) in names.iter().zip(&cal.view_rms_px) {
        if rms.is_finite() {
            eprintln!("  {name}: {rms:.3} px");
        } else {
            eprintln!(
                "  {name}: not used (fewer than {} markers)",
                calibrate::MIN_MARKERS_PER_VIEW
            );
        }
    }
    let used = cal.view_rms_px.iter().filter(|r| r.is_finite()).count();
    let comment = format!(
        "hopdrone calibrate: {used} photos, {} corners, RMS reprojection error {:.3} px\n\
         cx, cy in hopdrone's pixel convention (pixel centres at +0.5; OpenCV's are 0.5 less)",
        cal.points, cal.rms_px
    );
    c.save(&a.output, &comment)
        .with_context(|| format!("cannot write {}", a.output.display()))?;
    println!(
        "fx {:.2} fy {:.2} cx {:.2} cy {:.2} k1 {:.5} k2 {:.5} p1 {:.5} p2 {:.5} ({w}x{h})",
        c.fx, c.fy, c.cx, c.cy, c.k1, c.k2, c.p1, c.p2
    );
    println!(
        "RMS reprojection error {:.3} px over {} corners in {used} photos; wrote {}",
        cal.rms_px,
        cal.points,
        a.output.display()
    );
    Ok(ExitCode::SUCCESS)
}
