//! `hopdrone render …`: printable markers and camera scenes.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{bail, Context};
use glam::Vec2;
use hopdrone::render::sheet::{
    layout, sheet_png, sheet_svg, SheetDescription, SheetItem, SheetLayout,
};
use hopdrone::render::{
    marker::{marker_svg, png_with_resolution, printable_marker},
    Background, Camera, Lighting, MarkerPlacement, Scene,
};
use hopdrone::{BitGrid, GridSize};
use rand::{Rng, SeedableRng};

#[derive(clap::Subcommand, Debug)]
pub enum Command {
    /// Write a printable marker: PNG at its physical size, or SVG in millimetres.
    Marker(MarkerArgs),
    /// Render a camera frame with one marker and print its ground-truth corners as JSON.
    Scene(SceneArgs),
    /// Draw every marker of a mission on printable pages, labelled with its name and commands.
    Sheet(SheetArgs),
    /// Photos of a printed sheet taken by a known camera from varied poses, to try
    /// 'hopdrone calibrate' without a camera (the true camera is written beside them).
    Views(ViewsArgs),
}

#[derive(clap::Args, Debug)]
pub struct ViewsArgs {
    /// The sheet: NAME.svg, NAME.png or NAME.layout.toml, as 'render sheet' wrote it.
    #[arg(long, value_name = "SHEET")]
    sheet: PathBuf,
    /// Which page of the sheet.
    #[arg(long, default_value_t = 1)]
    page: usize,
    /// The camera that takes the photos: 'tello' (a published Tello calibration, with its lens
    /// distortion), 'tello-ideal' or a TOML file ('hopdrone calibrate' writes one).
    #[arg(long, default_value = "tello", value_name = "FILE.toml|tello")]
    camera: String,
    /// Number of photos (calibrate wants 10 to 30).
    #[arg(long, default_value_t = 15)]
    count: usize,
    /// Seed of the poses and the noise.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Folder for NN.png and true-camera.toml.
    #[arg(short, long, value_name = "DIR")]
    output: PathBuf,
}

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum Paper {
    A4,
    Letter,
}

#[derive(clap::Args, Debug)]
pub struct SheetArgs {
    /// Mission file (TOML); the built-in default when omitted.
    #[arg(long)]
    mission: Option<PathBuf>,
    /// Outer edge of each marker's black border on paper, millimetres.
    #[arg(long, default_value_t = 150.0)]
    size_mm: f64,
    /// Put every marker on one page, as large as fits (the one file -o names).
    #[arg(long, conflicts_with = "size_mm")]
    one_page: bool,
    /// Paper size.
    #[arg(long, value_enum, default_value_t = Paper::A4)]
    paper: Paper,
    /// Resolution of PNG pages.
    #[arg(long, default_value_t = 150.0)]
    dpi: f64,
    /// Output: NAME.svg or NAME.png. A sheet of one page is that file; an SVG or PNG holds one
    /// page, so a sheet of several is NAME-1.svg, NAME-2.svg, … (the message lists them;
    /// --one-page or a smaller --size-mm gives one file).
    #[arg(short, long)]
    output: PathBuf,
}

/// The page layout for `paper` at `marker_mm`.
fn sheet_layout(paper: Paper, marker_mm: f64) -> SheetLayout {
    match paper {
        Paper::A4 => SheetLayout::a4(marker_mm),
        Paper::Letter => SheetLayout::letter(marker_mm),
    }
}

/// Pages the items take at `marker_mm` (`None` when a marker does not fit a page at all).
fn pages_at(items: &[SheetItem], paper: Paper, marker_mm: f64) -> Option<usize> {
    let placed = layout(items, &sheet_layout(paper, marker_mm)).ok()?;
    Some(placed.iter().map(|p| p.0 + 1).max().unwrap_or(0))
}

/// The largest whole-millimetre marker size (5 to 150 mm) at which every item fits one page.
fn one_page_size_mm(items: &[SheetItem], paper: Paper) -> Option<f64> {
    (5..=150)
        .rev()
        .map(f64::from)
        .find(|&mm| pages_at(items, paper, mm) == Some(1))
}

#[derive(clap::Args, Debug)]
pub struct MarkerArgs {
    /// The data cells, row-major from the printed top-left, 1 = white (spaces and _ ignored).
    #[arg(long)]
    bits: String,
    /// Data cells as ROWSxCOLS (the black border is extra).
    #[arg(long, default_value = "10x10")]
    grid: GridSize,
    /// Outer edge of the black border on paper, millimetres.
    #[arg(long, default_value_t = 150.0)]
    size_mm: f64,
    /// Print resolution for PNG (adjusted slightly so that cells are whole pixels).
    #[arg(long, default_value_t = 300.0)]
    dpi: f64,
    /// White quiet zone around the border, in cells.
    #[arg(long, default_value_t = 2)]
    quiet_cells: u32,
    /// Output file: .png or .svg.
    #[arg(short, long)]
    output: PathBuf,
}

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum BackgroundKind {
    Flat,
    Clutter,
    Paper,
    Tv,
}

#[derive(clap::ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum LightingKind {
    /// As rendered: black ink 0, white paper 255.
    Normal,
    /// White reads 60 at most.
    Dark,
    /// Black reads 200 at least.
    Bright,
    /// A shadow from 10 % to 190 % across the frame.
    Gradient,
}

#[derive(clap::Args, Debug)]
pub struct SceneArgs {
    /// The marker's data cells (default: random from --seed).
    #[arg(long)]
    bits: Option<String>,
    /// Data cells as ROWSxCOLS.
    #[arg(long, default_value = "10x10")]
    grid: GridSize,
    /// Outer edge of the black border, metres.
    #[arg(long, default_value_t = 0.2, value_parser = super::marker_size_arg)]
    marker_size: f64,
    /// Distance from the camera to the marker's centre along the optical axis, metres.
    #[arg(
        long,
        default_value_t = 1.0,
        conflicts_with = "side_px",
        allow_hyphen_values = true
    )]
    distance: f64,
    /// Turn about the vertical axis, degrees (positive: right edge away).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    yaw: f64,
    /// Tilt about the horizontal axis, degrees (positive: top edge away).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pitch: f64,
    /// In-plane rotation, degrees clockwise in the image.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    roll: f64,
    /// Offset of the marker's centre from the optical axis, metres, as X,Y (x right, y down).
    #[arg(long, value_parser = parse_pair, allow_hyphen_values = true)]
    offset: Option<(f64, f64)>,
    /// Instead of a distance: head-on, the border this many pixels wide (centred at --center).
    #[arg(long)]
    side_px: Option<f64>,
    /// Image position of the marker's centre with --side-px, as X,Y pixels.
    #[arg(long, value_parser = parse_pair, requires = "side_px")]
    center: Option<(f64, f64)>,
    /// White quiet zone around the border, in cells.
    #[arg(long, default_value_t = 2)]
    quiet_cells: u32,
    #[arg(long, value_enum, default_value_t = BackgroundKind::Flat)]
    background: BackgroundKind,
    /// Luma of the flat background.
    #[arg(long, default_value_t = 128)]
    flat_luma: u8,
    /// Lighting preset; --gain/--light-offset override it.
    #[arg(long, value_enum, default_value_t = LightingKind::Normal)]
    lighting: LightingKind,
    /// Multiplies the rendered luma.
    #[arg(long)]
    gain: Option<f32>,
    /// Added to the luma after the gain.
    #[arg(long, allow_hyphen_values = true)]
    light_offset: Option<f32>,
    /// Gaussian noise, luma units.
    #[arg(long, default_value_t = 0.0)]
    noise: f32,
    /// Gaussian blur, pixels.
    #[arg(long, default_value_t = 0.0)]
    blur: f32,
    /// Drives the background, the noise and the random bits.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Frame size as WxH (the focal length scales with the width).
    #[arg(long, default_value = "960x720", value_parser = parse_size)]
    size: (u32, u32),
    /// Output image (.png).
    #[arg(short, long)]
    output: PathBuf,
}

fn parse_pair(s: &str) -> Result<(f64, f64), String> {
    let (a, b) = s
        .split_once(',')
        .ok_or_else(|| format!("'{s}' is not a pair: write X,Y, for example 0.1,-0.05"))?;
    let p = |t: &str| {
        t.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| format!("'{t}' is not a number"))
    };
    Ok((p(a)?, p(b)?))
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let bad = || format!("'{s}' is not a frame size: write WxH, for example 960x720");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(bad)?;
    let w: u32 = w.trim().parse().map_err(|_| bad())?;
    let h: u32 = h.trim().parse().map_err(|_| bad())?;
    if !(16..=8192).contains(&w) || !(16..=8192).contains(&h) {
        return Err(format!(
            "frame size {w}x{h} must be 16 to 8192 pixels a side"
        ));
    }
    Ok((w, h))
}

pub fn run(command: Command) -> anyhow::Result<ExitCode> {
    match command {
        Command::Marker(a) => run_marker(a),
        Command::Scene(a) => run_scene(a),
        Command::Sheet(a) => run_sheet(a),
        Command::Views(a) => run_views(a),
    }
}

/// `dir/stem.ext` for one page, `dir/stem-N.ext` for several.
fn page_path(output: &Path, page: usize, pages: usize) -> PathBuf {
    if pages == 1 {
        return output.to_path_buf();
    }
    let stem = output
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("sheet");
    output.with_file_name(format!("{stem}-{}.{}", page + 1, extension(output)))
}

fn run_sheet(a: SheetArgs) -> anyhow::Result<ExitCode> {
    let mission = super::mission::load(a.mission.as_deref())?;
    let items: Vec<SheetItem> = mission
        .patterns
        .patterns
        .iter()
        .zip(&mission.bindings)
        .map(|(p, b)| SheetItem {
            grid: p.grid.clone(),
            title: p.name.clone(),
            caption: if b.commands.is_empty() {
                "(flies nothing)".to_string()
            } else {
                b.commands
                    .iter()
                    .map(|c| c.to_string())
                    .collect::<Vec<_>>()
                    .join(", ")
            },
        })
        .collect();
    let size_mm = if a.one_page {
        one_page_size_mm(&items, a.paper).with_context(|| {
            format!(
                "the {} markers do not fit on one page even at 5 mm: leave out --one-page",
                items.len()
            )
        })?
    } else {
        a.size_mm
    };
    let layout = sheet_layout(a.paper, size_mm);
    let ext = extension(&a.output);
    let files: Vec<(PathBuf, Vec<u8>)> = match ext.as_str() {
        "svg" => {
            let pages = sheet_svg(&items, &layout)?;
            let n = pages.len();
            pages
                .into_iter()
                .enumerate()
                .map(|(i, s)| (page_path(&a.output, i, n), s.into_bytes()))
                .collect()
        }
        "png" => {
            if !(a.dpi.is_finite() && (30.0..=1200.0).contains(&a.dpi)) {
                bail!("--dpi must be 30 to 1200 (got {})", a.dpi);
            }
            let pages = sheet_png(&items, &layout, a.dpi)?;
            let n = pages.len();
            let ppm = (a.dpi / 0.0254).round() as u32;
            pages
                .iter()
                .enumerate()
                .map(|(i, img)| {
                    let bytes = png_with_resolution(img, ppm).context("cannot encode the PNG")?;
                    Ok((page_path(&a.output, i, n), bytes))
                })
                .collect::<anyhow::Result<_>>()?
        }
        other => bail!(
            "cannot tell the format of {} (extension '{other}'): name it .png or .svg",
            a.output.display()
        ),
    };
    for (path, bytes) in &files {
        std::fs::write(path, bytes).with_context(|| format!("cannot write {}", path.display()))?;
        println!("wrote {}", path.display());
    }
    // Where each marker is, for 'hopdrone calibrate --sheet'.
    let desc = a.output.with_extension("layout.toml");
    std::fs::write(&desc, SheetDescription::new(&items, &layout)?.to_toml())
        .with_context(|| format!("cannot write {}", desc.display()))?;
    println!("wrote {}", desc.display());
    println!(
        "{} markers of mission '{}' on {} page{}, border {size_mm} mm: print at actual size",
        items.len(),
        mission.name,
        files.len(),
        if files.len() == 1 { "" } else { "s" },
    );
    if files.len() > 1 {
        let (first, last) = (&files[0].0, &files[files.len() - 1].0);
        let fit = one_page_size_mm(&items, a.paper).map_or(String::new(), |mm| {
            format!(
                "; --one-page puts them all in {} ({mm} mm markers)",
                a.output.display()
            )
        });
        println!(
            "an .{ext} file holds one page, so each page is a file of its own: {} … {}, not {}{fit}",
            first.display(),
            last.display(),
            a.output.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}

fn run_views(a: ViewsArgs) -> anyhow::Result<ExitCode> {
    use hopdrone::render::views::{calibration_poses, sheet_view};
    let sheet = super::calibrate::load_sheet(&a.sheet)?;
    if !sheet.markers.iter().any(|m| m.page == a.page) {
        bail!("page {} of the sheet has no markers", a.page);
    }
    if a.count == 0 || a.count > 200 {
        bail!("--count must be 1 to 200 (got {})", a.count);
    }
    let camera = hopdrone::camera::Camera::from_arg(&a.camera)?;
    std::fs::create_dir_all(&a.output)
        .with_context(|| format!("cannot create {}", a.output.display()))?;
    let poses = calibration_poses(&sheet, a.page, &camera, a.count, a.seed);
    for (i, pose) in poses.iter().enumerate() {
        let img = sheet_view(&sheet, a.page, camera, *pose, a.seed.wrapping_add(i as u64))?
            .render()
            .image;
        let path = a.output.join(format!("{:02}.png", i + 1));
        img.save(&path)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    let truth = a.output.join("true-camera.toml");
    camera
        .save(
            &truth,
            &format!(
                "hopdrone render views: the camera that took the {} photos beside this file",
                a.count
            ),
        )
        .with_context(|| format!("cannot write {}", truth.display()))?;
    let c = &camera;
    println!(
        "wrote {} photos of page {} ({}x{}) to {}, and the camera that took them to {}",
        a.count,
        a.page,
        c.width,
        c.height,
        a.output.display(),
        truth.display()
    );
    println!(
        "true camera: fx {:.2} fy {:.2} cx {:.2} cy {:.2} k1 {:.5} k2 {:.5} p1 {:.5} p2 {:.5}",
        c.fx, c.fy, c.cx, c.cy, c.k1, c.k2, c.p1, c.p2
    );
    println!(
        "next: hopdrone calibrate {} --sheet {} -o camera.toml",
        a.output.display(),
        a.sheet.display()
    );
    Ok(ExitCode::SUCCESS)
}

fn parse_bits(grid: GridSize, bits: &str) -> anyhow::Result<BitGrid> {
    BitGrid::parse(grid, bits).with_context(|| {
        format!(
            "--bits does not fit --grid {grid}: give {} characters of 0 and 1",
            grid.cells()
        )
    })
}

fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

fn run_marker(a: MarkerArgs) -> anyhow::Result<ExitCode> {
    let grid = parse_bits(a.grid, &a.bits)?;
    match extension(&a.output).as_str() {
        "svg" => {
            if !(a.size_mm.is_finite() && a.size_mm > 0.0) {
                bail!(
                    "--size-mm must be a positive number of millimetres (got {})",
                    a.size_mm
                );
            }
            std::fs::write(&a.output, marker_svg(&grid, a.size_mm, a.quiet_cells))
                .with_context(|| format!("cannot write {}", a.output.display()))?;
            println!(
                "wrote {}: {} marker, border {} mm, quiet zone {} cells",
                a.output.display(),
                a.grid,
                a.size_mm,
                a.quiet_cells
            );
        }
        "png" => {
            let p = printable_marker(&grid, a.size_mm, a.dpi, a.quiet_cells)?;
            let bytes = png_with_resolution(&p.image, p.pixels_per_metre)
                .context("cannot encode the PNG")?;
            std::fs::write(&a.output, bytes)
                .with_context(|| format!("cannot write {}", a.output.display()))?;
            println!(
                "wrote {}: {}x{} px, {} px per cell; prints with a {} mm border at {:.1} dpi \
                 (recorded in the file; print at actual size)",
                a.output.display(),
                p.image.width(),
                p.image.height(),
                p.px_per_cell,
                a.size_mm,
                p.dpi()
            );
        }
        other => bail!(
            "cannot tell the format of {} (extension '{other}'): name it .png or .svg",
            a.output.display()
        ),
    }
    Ok(ExitCode::SUCCESS)
}

fn run_scene(a: SceneArgs) -> anyhow::Result<ExitCode> {
    let grid = match &a.bits {
        Some(b) => parse_bits(a.grid, b)?,
        None => {
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(a.seed);
            let bits = (0..a.grid.cells()).map(|_| rng.random_bool(0.5)).collect();
            BitGrid::new(a.grid, bits)?
        }
    };
    if !a.distance.is_finite() || a.distance <= 0.0 {
        bail!(
            "--distance must be a positive number of metres (got {})",
            a.distance
        );
    }
    for (name, v) in [("--noise", a.noise), ("--blur", a.blur)] {
        if !(v.is_finite() && (0.0..=100.0).contains(&v)) {
            bail!("{name} must be between 0 and 100 (got {v})");
        }
    }
    if extension(&a.output) != "png" {
        bail!("scene output {} must be a .png file", a.output.display());
    }
    let camera = Camera::tello_scaled(a.size.0, a.size.1);
    let marker = match a.side_px {
        Some(side) => {
            if !(side.is_finite() && side > 0.0) {
                bail!("--side-px must be a positive number of pixels (got {side})");
            }
            let (cx, cy) = a.center.unwrap_or((camera.cx, camera.cy));
            MarkerPlacement::facing(grid, side as f32, Vec2::new(cx as f32, cy as f32), 0.0)
                .angles(0.0, 0.0, a.roll)
        }
        None => {
            let (ox, oy) = a.offset.unwrap_or((0.0, 0.0));
            MarkerPlacement::at_distance(grid, a.marker_size, a.distance)
                .angles(a.yaw, a.pitch, a.roll)
                .offset(ox, oy)
        }
    }
    .size(a.marker_size)
    .quiet(a.quiet_cells);
    let background = match a.background {
        BackgroundKind::Flat => Background::Flat(a.flat_luma),
        BackgroundKind::Clutter => Background::clutter(),
        BackgroundKind::Paper => Background::paper_on_table(),
        BackgroundKind::Tv => Background::TvDistractor,
    };
    let mut lighting = match a.lighting {
        LightingKind::Normal => Lighting::default(),
        LightingKind::Dark => Lighting::dark(),
        LightingKind::Bright => Lighting::bright(),
        LightingKind::Gradient => Lighting::strong_gradient(),
    };
    if let Some(g) = a.gain {
        lighting.gain = g;
    }
    if let Some(o) = a.light_offset {
        lighting.offset = o;
    }
    let scene = Scene::new()
        .camera(camera)
        .marker(marker)
        .background(background)
        .lighting(lighting)
        .noise(a.noise)
        .blur(a.blur)
        .seed(a.seed);
    let out = scene.render();
    out.image
        .save(&a.output)
        .with_context(|| format!("cannot write {}", a.output.display()))?;
    let t = &out.markers[0];
    let truth = serde_json::json!({
        "output": a.output.display().to_string(),
        "width": camera.width,
        "height": camera.height,
        "markers": [{
            "bits": t.grid.to_bit_string(),
            "rows": t.grid.rows(),
            "cols": t.grid.cols(),
            "corners": t.corners.iter().map(|c| [c.x, c.y]).collect::<Vec<_>>(),
            "visible": t.visible,
            "side_px": t.side_px,
            "px_per_cell": t.px_per_cell,
        }],
    });
    println!("{truth}");
    if !t.visible {
        eprintln!(
            "warning: the marker is not fully visible (in front: {}, facing: {}, in frame: {})",
            t.in_front, t.facing, t.in_frame
        );
    }
    Ok(ExitCode::SUCCESS)
}
