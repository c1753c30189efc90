//! Charts for the experiments (plotters): mean ± std bands, heat maps, as SVG or PNG.
//!
//! Every chart is drawn once, generically over the plotters backend ([`Chart`]), and written by
//! [`write_chart`] as SVG or PNG by the path's extension. PNG is rasterised by plotters' bitmap
//! backend and encoded by the `image` crate; its text is drawn with the public-domain 8×8 bitmap
//! font (`font8x8`) by [`TextBackend`], because plotters' own text rendering needs system font
//! libraries (`ttf`) and this crate links none. Legends are drawn here (module `legend`), sized by the
//! text's width as each backend will draw it: plotters' own legend measures with fixed metrics
//! that the bitmap font (and a wide sans-serif) overrun.

use std::path::Path;

use anyhow::{anyhow, bail, Context};
use plotters::coord::ranged1d::SegmentValue;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

mod legend;
mod text;

use legend::{LineLook, Marker};

/// One line of a chart: points `(x, mean, std)`; the band mean ± std is drawn where std is given.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// The legend's label.
    pub name: String,
    /// Points `(x, mean, std)`.
    pub points: Vec<(f64, f64, Option<f64>)>,
    /// Drawn dashed, to tell a second measure of the same thing from the first.
    pub dashed: bool,
}

/// Extra chart settings.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChartOptions {
    /// Fixed y range instead of one fitted to the data (rates: 0 to 1 whatever was measured).
    pub y_range: Option<(f64, f64)>,
    /// Draw each series' points as well as its line.
    pub markers: bool,
    /// Series named `group: measure` share the group's colour (e.g. detected and exact-bit
    /// rates per background, told apart by dashes); otherwise each series has its own.
    pub colour_by_group: bool,
    /// Where the legend goes.
    pub legend: Legend,
    /// The quantity's own limits (a count out of k: 0 to k): the axis and the ±σ bands stop
    /// there, with a little room so that a curve at a limit is not hidden by the frame.
    pub bounds: Option<(f64, f64)>,
    /// Series may lie on one another (noise's engines, many at 10 of 10): each gets its own
    /// dash pattern, and the lines drawn first are wider, so that each shows beside and between
    /// those drawn over it, and markers (if drawn) take turns along the lines; `Series::dashed`
    /// is then not used.
    pub overlap: bool,
    /// Picture size in pixels (default [`LINE_CHART_SIZE`]; at least [`MIN_LINE_CHART_SIZE`]).
    pub size: Option<(u32, u32)>,
}

/// The line charts' size unless [`ChartOptions::size`] says otherwise.
pub const LINE_CHART_SIZE: (u32, u32) = (960, 600);

/// The smallest line chart drawn: below it the axis labels leave no plotting area.
pub const MIN_LINE_CHART_SIZE: (u32, u32) = (320, 240);

/// Where the legend goes: away from where the lines are.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Legend {
    /// Lower left corner.
    #[default]
    LowerLeft,
    /// Bottom, centred.
    LowerMiddle,
    /// Upper right corner.
    UpperRight,
}

const COLORS: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

/// The file formats charts are written in, chosen by the path's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlotFormat {
    /// Scalable vector graphics (`.svg`).
    Svg,
    /// Raster (`.png`).
    Png,
}

impl PlotFormat {
    /// The format for `path` (`.svg` or `.png`, any case), or an error saying which to give.
    pub fn of(path: &Path) -> anyhow::Result<Self> {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("svg") => Ok(PlotFormat::Svg),
            Some(e) if e.eq_ignore_ascii_case("png") => Ok(PlotFormat::Png),
            _ => bail!(
                "{}: plots are written as SVG or PNG; give a path ending in .svg or .png",
                path.display()
            ),
        }
    }

    /// The file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            PlotFormat::Svg => "svg",
            PlotFormat::Png => "png",
        }
    }
}

/// Checks that a plot path has a format we write, so commands can fail before the work.
pub fn check_plot_path(path: &Path) -> anyhow::Result<PlotFormat> {
    PlotFormat::of(path)
}

/// A chart drawn the same way on any plotters backend, so SVG and PNG show the same picture.
pub trait Chart {
    /// Picture size in pixels.
    fn size(&self) -> (u32, u32);
    /// Draws the whole chart on `root` (already filled white); `path` is only for messages.
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        path: &Path,
    ) -> anyhow::Result<()>;
}

/// Writes `chart` to `path` as SVG or PNG by its extension.
pub fn write_chart(path: &Path, chart: &impl Chart) -> anyhow::Result<()> {
    let format = PlotFormat::of(path)?;
    let size = chart.size();
    let e = plot_err(path);
    match format {
        PlotFormat::Svg => {
            let root = TextBackend::sans(SVGBackend::new(path, size)).into_drawing_area();
            root.fill(&WHITE).map_err(&e)?;
            chart.draw(&root, path)?;
            root.present().map_err(&e)?;
        }
        PlotFormat::Png => {
            let e = plot_err(path);
            let (w, h) = size;
            let mut buf = vec![255u8; w as usize * h as usize * 3];
            {
                let backend = TextBackend::pixel_font(BitMapBackend::with_buffer(&mut buf, size));
                let root = backend.into_drawing_area();
                root.fill(&WHITE).map_err(&e)?;
                chart.draw(&root, path)?;
                root.present().map_err(&e)?;
            }
            let img = image::RgbImage::from_raw(w, h, buf).ok_or_else(|| {
                anyhow!("cannot draw {}: bitmap has the wrong size", path.display())
            })?;
            img.save_with_format(path, image::ImageFormat::Png)
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
    }
    Ok(())
}

pub use text::TextBackend;

fn plot_err<E: std::fmt::Display>(path: &Path) -> impl Fn(E) -> anyhow::Error + '_ {
    move |e| anyhow!("cannot draw {}: {e}", path.display())
}

/// A line chart with one line per series and a ±std band where given.
pub fn line_chart(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
) -> anyhow::Result<()> {
    line_chart_with(
        path,
        title,
        x_label,
        y_label,
        series,
        &ChartOptions::default(),
    )
}

/// [`line_chart`] with options.
pub fn line_chart_with(
    path: &Path,
    title: &str,
    x_label: &str,
    y_label: &str,
    series: &[Series],
    opts: &ChartOptions,
) -> anyhow::Result<()> {
    PlotFormat::of(path)?;
    let pts = series.iter().flat_map(|s| s.points.iter());
    let (mut x0, mut x1, mut y0, mut y1) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for &(x, m, sd) in pts {
        let sd = sd.unwrap_or(0.0);
        if !(x.is_finite() && m.is_finite()) {
            continue;
        }
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(m - sd);
        y1 = y1.max(m + sd);
    }
    if x0 > x1 {
        bail!("nothing to plot for {}: no finite points", path.display());
    }
    if x1 == x0 {
        x1 = x0 + 1.0;
    }
    if let Some((lo, hi)) = opts.bounds {
        (y0, y1) = (y0.max(lo), y1.min(hi));
    }
    if let Some(r) = opts.y_range {
        (y0, y1) = r;
    } else {
        let pad = ((y1 - y0) * 0.05).max(1e-9);
        y0 -= pad;
        y1 += pad;
    }
    write_chart(
        path,
        &LineChart {
            title,
            x_label,
            y_label,
            series,
            opts: *opts,
            x: (x0, x1),
            y: (y0, y1),
        },
    )
}

struct LineChart<'a> {
    title: &'a str,
    x_label: &'a str,
    y_label: &'a str,
    series: &'a [Series],
    opts: ChartOptions,
    x: (f64, f64),
    y: (f64, f64),
}

impl Chart for LineChart<'_> {
    fn size(&self) -> (u32, u32) {
        let (w, h) = self.opts.size.unwrap_or(LINE_CHART_SIZE);
        (w.max(MIN_LINE_CHART_SIZE.0), h.max(MIN_LINE_CHART_SIZE.1))
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        path: &Path,
    ) -> anyhow::Result<()> {
        let e = plot_err(path);
        let LineChart {
            title,
            x_label,
            y_label,
            series,
            opts,
            x: (x0, x1),
            y: (y0, y1),
        } = *self;
        let mut chart = ChartBuilder::on(root)
            .caption(title, ("sans-serif", 22))
            .margin(12)
            .x_label_area_size(45)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(&e)?;
        // As many tick labels as have room (plotters' 11 on each axis, fewer on a small chart).
        let (w, h) = root.dim_in_pixel();
        chart
            .configure_mesh()
            .x_labels((w as usize / 85).clamp(2, 11))
            .y_labels((h as usize / 50).clamp(2, 11))
            .x_desc(x_label)
            .y_desc(y_label)
            .draw()
            .map_err(&e)?;
        let mut groups: Vec<&str> = Vec::new();
        let colours: Vec<RGBColor> = series
            .iter()
            .enumerate()
            .map(|(i, s)| {
                if opts.colour_by_group {
                    let group = s.name.split(':').next().unwrap_or(&s.name);
                    let g = groups.iter().position(|g| *g == group).unwrap_or_else(|| {
                        groups.push(group);
                        groups.len() - 1
                    });
                    COLORS[g % COLORS.len()]
                } else {
                    COLORS[i % COLORS.len()]
                }
            })
            .collect();
        let looks: Vec<LineLook> = (0..series.len())
            .map(|i| {
                if opts.overlap {
                    LineLook::overlapping(i, series.len())
                } else {
                    LineLook::plain(series[i].dashed)
                }
            })
            .collect();
        // Bands under every line, lines under every marker: nothing hides a line but a line.
        let (lo, hi) = opts.bounds.unwrap_or((y0, y1));
        let limits = (y0.max(lo), y1.min(hi));
        for (s, colour) in series.iter().zip(&colours) {
            let poly = band_polygon(&s.points, limits);
            if !poly.is_empty() {
                chart
                    .draw_series(std::iter::once(Polygon::new(
                        poly,
                        colour.mix(0.15).filled(),
                    )))
                    .map_err(&e)?;
            }
        }
        for ((s, colour), look) in series.iter().zip(&colours).zip(&looks) {
            let line: Vec<(f64, f64)> = s.points.iter().map(|&(x, m, _)| (x, m)).collect();
            let style = colour.stroke_width(look.width);
            match look.dash {
                Some((dash, gap)) => chart
                    .draw_series(DashedLineSeries::new(line, dash, gap, style))
                    .map_err(&e)?,
                None => chart
                    .draw_series(LineSeries::new(line, style))
                    .map_err(&e)?,
            };
        }
        let n = series.len() as f64;
        if opts.markers {
            // Series that may overlap mark every n-th point, each from its own offset (the
            // `markevery` of other plotting libraries): where n of them coincide, their markers
            // take turns along the line instead of piling up on the same points.
            let every = if opts.overlap { series.len().max(1) } else { 1 };
            for (i, (s, colour)) in series.iter().zip(&colours).enumerate() {
                // Otherwise each series is moved sideways by a fraction of a point's spacing.
                let dodge = (x1 - x0) / (4.0 * s.points.len().max(2) as f64 * n.max(1.0));
                let dx = if opts.overlap {
                    0.0
                } else {
                    (i as f64 - (n - 1.0) / 2.0) * dodge
                };
                let marker = Marker::of(i);
                chart
                    .draw_series(
                        s.points
                            .iter()
                            .enumerate()
                            .filter(|(k, _)| k % every == i % every)
                            .map(|(_, &(x, m, _))| marker.element((x + dx, m), *colour)),
                    )
                    .map_err(&e)?;
            }
        }
        let entries: Vec<legend::Entry> = series
            .iter()
            .enumerate()
            .map(|(i, s)| legend::Entry {
                name: &s.name,
                colour: colours[i],
                line: looks[i],
                marker: opts.markers.then(|| Marker::of(i)),
            })
            .collect();
        legend::draw(
            &chart.plotting_area().strip_coord_spec(),
            &entries,
            opts.legend,
        )
        .map_err(&e)?;
        Ok(())
    }
}

/// The ±std band of `points` as a polygon (upper edge left to right, lower edge back), held
/// within `limits`: a count out of k or a rate cannot go below 0 or above its maximum, and the
/// band says so rather than run off the axis. Empty when fewer than two points have a std.
fn band_polygon(points: &[(f64, f64, Option<f64>)], limits: (f64, f64)) -> Vec<(f64, f64)> {
    let band: Vec<(f64, f64, f64)> = points
        .iter()
        .filter_map(|&(x, m, sd)| sd.map(|sd| (x, m, sd)))
        .filter(|&(x, m, sd)| x.is_finite() && m.is_finite() && sd.is_finite())
        .collect();
    if band.len() < 2 {
        return Vec::new();
    }
    let (lo, hi) = limits;
    let clip = |v: f64| v.max(lo).min(hi);
    let mut poly: Vec<(f64, f64)> = band.iter().map(|&(x, m, sd)| (x, clip(m + sd))).collect();
    poly.extend(band.iter().rev().map(|&(x, m, sd)| (x, clip(m - sd))));
    poly
}

/// One panel of [`heat_maps`]: `cells[y][x]`, `None` where nothing was measured.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    /// The panel's title.
    pub title: String,
    /// The x axis's label.
    pub x_label: String,
    /// The y axis's label.
    pub y_label: String,
    /// One label per column.
    pub x_ticks: Vec<String>,
    /// One label per row.
    pub y_ticks: Vec<String>,
    /// Values, `cells[y][x]`.
    pub cells: Vec<Vec<Option<f64>>>,
    /// Text written in each cell (defaults to the value with two decimals).
    pub labels: Option<Vec<Vec<String>>>,
}

fn colormap(t: f64) -> RGBColor {
    // A short viridis-like ramp: dark blue → teal → green → yellow.
    const STOPS: [(f64, (f64, f64, f64)); 5] = [
        (0.0, (68.0, 1.0, 84.0)),
        (0.25, (59.0, 82.0, 139.0)),
        (0.5, (33.0, 145.0, 140.0)),
        (0.75, (94.0, 201.0, 98.0)),
        (1.0, (253.0, 231.0, 37.0)),
    ];
    let t = t.clamp(0.0, 1.0);
    let i = STOPS.iter().rposition(|s| s.0 <= t).unwrap_or(0).min(3);
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let f = (t - a.0) / (b.0 - a.0);
    let mix = |p: f64, q: f64| (p + (q - p) * f).round() as u8;
    RGBColor(
        mix(a.1 .0, b.1 .0),
        mix(a.1 .1, b.1 .1),
        mix(a.1 .2, b.1 .2),
    )
}

/// Several heat maps side by side sharing one colour scale `range` (min, max).
pub fn heat_maps(
    path: &Path,
    title: &str,
    maps: &[HeatMap],
    range: (f64, f64),
) -> anyhow::Result<()> {
    if maps.is_empty() {
        bail!("nothing to plot for {}", path.display());
    }
    write_chart(path, &HeatMaps { title, maps, range })
}

/// Height of the colour scale under the heat maps (pixels).
const SCALE_PX: i32 = 44;

/// The colour scale of [`heat_maps`]: the ramp from `range.0` to `range.1` with five values
/// under it, so that a colour can be read without the cell's own label.
fn colour_scale<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    range: (f64, f64),
    path: &Path,
) -> anyhow::Result<()> {
    let e = plot_err(path);
    let (w, _) = area.dim_in_pixel();
    let (x0, x1) = (w as i32 / 4, w as i32 * 3 / 4);
    const STEPS: i32 = 100;
    for i in 0..STEPS {
        let a = x0 + (x1 - x0) * i / STEPS;
        let b = x0 + (x1 - x0) * (i + 1) / STEPS;
        let colour = colormap(i as f64 / (STEPS - 1) as f64);
        area.draw(&Rectangle::new([(a, 4), (b + 1, 20)], colour.filled()))
            .map_err(&e)?;
    }
    for k in 0..=4 {
        let v = range.0 + (range.1 - range.0) * k as f64 / 4.0;
        let x = x0 + (x1 - x0) * k / 4;
        let style = ("sans-serif", 12)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Center, VPos::Top));
        area.draw(&Text::new(format!("{v:.3}"), (x, 24), style))
            .map_err(&e)?;
    }
    Ok(())
}

/// The integer range for `n` heat-map cells. plotters' integer ranges include their end, so
/// `0..n-1` holds `n` cells; a single cell needs `0..1` (one empty half), since a segmented
/// range of one value has no width.
fn cells(n: usize) -> std::ops::Range<i32> {
    0..(n as i32 - 1).max(1)
}

struct HeatMaps<'a> {
    title: &'a str,
    maps: &'a [HeatMap],
    range: (f64, f64),
}

impl HeatMaps<'_> {
    fn grid(&self) -> (usize, usize) {
        let cols = self.maps.len().clamp(1, 3);
        (self.maps.len().div_ceil(cols), cols)
    }
}

impl Chart for HeatMaps<'_> {
    fn size(&self) -> (u32, u32) {
        let (rows, cols) = self.grid();
        (420 * cols as u32, 360 * rows as u32 + 50 + SCALE_PX as u32)
    }

    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        path: &Path,
    ) -> anyhow::Result<()> {
        let HeatMaps { title, maps, range } = *self;
        let (rows, cols) = self.grid();
        let e = plot_err(path);
        let root = root.titled(title, ("sans-serif", 22)).map_err(&e)?;
        let (_, h) = root.dim_in_pixel();
        let (top, scale) = root.split_vertically(h as i32 - SCALE_PX);
        colour_scale(&scale, range, path)?;
        let panels = top.split_evenly((rows, cols));
        for (map, area) in maps.iter().zip(panels.iter()) {
            let ny = map.cells.len();
            let nx = map.cells.first().map_or(0, |r| r.len());
            if nx == 0 || ny == 0 {
                continue;
            }
            let mut chart = ChartBuilder::on(area)
                .caption(&map.title, ("sans-serif", 16))
                .margin(8)
                .x_label_area_size(40)
                .y_label_area_size(50)
                .build_cartesian_2d(cells(nx).into_segmented(), cells(ny).into_segmented())
                .map_err(&e)?;
            let fmt = |ticks: &[String], v: &SegmentValue<i32>| match v {
                SegmentValue::CenterOf(i) => ticks.get(*i as usize).cloned().unwrap_or_default(),
                _ => String::new(),
            };
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc(map.x_label.as_str())
                .y_desc(map.y_label.as_str())
                .x_labels(nx)
                .y_labels(ny)
                .x_label_formatter(&|v| fmt(&map.x_ticks, v))
                .y_label_formatter(&|v| fmt(&map.y_ticks, v))
                .draw()
                .map_err(&e)?;
            let span = (range.1 - range.0).max(1e-12);
            for (y, row) in map.cells.iter().enumerate() {
                for (x, cell) in row.iter().enumerate() {
                    let (xi, yi) = (x as i32, y as i32);
                    let fill = match cell {
                        Some(v) => colormap((v - range.0) / span).filled(),
                        None => RGBColor(230, 230, 230).filled(),
                    };
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            [
                                (SegmentValue::Exact(xi), SegmentValue::Exact(yi)),
                                (SegmentValue::Exact(xi + 1), SegmentValue::Exact(yi + 1)),
                            ],
                            fill,
                        )))
                        .map_err(&e)?;
                    let text = match (&map.labels, cell) {
                        (Some(l), _) => {
                            l.get(y).and_then(|r| r.get(x)).cloned().unwrap_or_default()
                        }
                        (None, Some(v)) => format!("{v:.2}"),
                        (None, None) => "–".to_string(),
                    };
                    let light = cell.is_some_and(|v| (v - range.0) / span < 0.55);
                    let style = ("sans-serif", 13)
                        .into_font()
                        .color(if light { &WHITE } else { &BLACK })
                        .pos(Pos::new(HPos::Center, VPos::Center));
                    chart
                        .draw_series(std::iter::once(Text::new(
                            text,
                            (SegmentValue::CenterOf(xi), SegmentValue::CenterOf(yi)),
                            style,
                        )))
                        .map_err(&e)?;
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One row of two cells, one of them empty: the smallest heat map that shows a value.
    fn tiny_heat_map() -> HeatMap {
        HeatMap {
            title: "h".into(),
            x_label: "K".into(),
            y_label: "N".into(),
            x_ticks: vec!["5".into(), "10".into()],
            y_ticks: vec!["64".into()],
            cells: vec![vec![Some(0.1), None]],
            labels: None,
        }
    }

    #[test]
    fn line_chart_writes_svg_with_every_series() {
        let dir = std::env::temp_dir().join(format!("hopdrone-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.svg");
        let s = |name: &str, f: f64| Series {
            name: name.into(),
            points: (0..10)
                .map(|x| (x as f64, f * x as f64, Some(0.5)))
                .collect(),
            dashed: false,
        };
        line_chart(&path, "t", "x", "y", &[s("alpha", 1.0), s("beta", 2.0)]).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        assert!(svg.starts_with("<svg") && svg.contains("alpha") && svg.contains("beta"));
        let hm = tiny_heat_map();
        let hp = dir.join("h.svg");
        heat_maps(&hp, "caps", &[hm], (0.0, 0.5)).unwrap();
        let svg = std::fs::read_to_string(&hp).unwrap();
        assert!(svg.contains("0.10"));
        // The colour scale: its five values, the ends and the middle of the range.
        for v in ["0.000", "0.125", "0.250", "0.375", "0.500"] {
            assert!(svg.contains(v), "colour scale value {v}");
        }
        let err = line_chart(&dir.join("c.gif"), "t", "x", "y", &[s("a", 1.0)]).unwrap_err();
        assert!(err.to_string().contains(".svg or .png"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn range_style_charts_dash_share_colours_and_keep_the_y_range() {
        let dir = std::env::temp_dir().join(format!("hopdrone-plotrange-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let line = |name: &str, y: f64, dashed| Series {
            name: name.into(),
            points: vec![(10.0, y, None), (60.0, y - 0.1, None)],
            dashed,
        };
        let series = [
            line("flat: detected", 0.6, false),
            line("flat: exact bits", 0.5, true),
        ];
        let opts = ChartOptions {
            y_range: Some((0.0, 1.0)),
            colour_by_group: true,
            legend: Legend::LowerMiddle,
            ..ChartOptions::default()
        };
        let svg_path = dir.join("r.svg");
        line_chart_with(&svg_path, "t", "x", "y", &series, &opts).unwrap();
        let svg = std::fs::read_to_string(&svg_path).unwrap();
        assert!(svg.contains("flat: detected") && svg.contains("flat: exact bits"));
        // The fixed range shows its ends although the data stay within 0.4..0.6.
        let ticks: Vec<&str> = svg.lines().map(str::trim).collect();
        assert!(
            ticks.contains(&"1.0") && ticks.contains(&"0.0"),
            "y range not kept"
        );
        // Dashes are many short lines; the solid line is one.
        let lines = svg.matches("<polyline").count();
        assert!(lines > 20, "{lines} polylines: the dashed line is missing");
        let png_path = dir.join("r.png");
        line_chart_with(&png_path, "t", "x", "y", &series, &opts).unwrap();
        let img = image::open(&png_path).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), (960, 600));
        // Both lines of the group are in its colour, none in the second colour.
        let blue = img.pixels().filter(|p| p.0 == [31, 119, 180]).count();
        let orange = img.pixels().filter(|p| p.0 == [255, 127, 14]).count();
        assert!(blue > 1500 && orange == 0, "blue {blue}, orange {orange}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// Pixels darker than mid-grey in the rectangle `[x0, x1) × [y0, y1)`.
    fn dark(img: &image::RgbImage, (x0, y0): (u32, u32), (x1, y1): (u32, u32)) -> usize {
        (y0..y1.min(img.height()))
            .flat_map(|y| (x0..x1.min(img.width())).map(move |x| (x, y)))
            .filter(|&(x, y)| img.get_pixel(x, y).0.iter().map(|&v| v as u32).sum::<u32>() < 300)
            .count()
    }

    #[test]
    fn png_charts_have_text_and_lines() {
        let dir = std::env::temp_dir().join(format!("hopdrone-plotpng-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("c.png");
        let series = [Series {
            name: "alpha".into(),
            points: (0..10).map(|x| (x as f64, x as f64, Some(0.5))).collect(),
            dashed: false,
        }];
        line_chart(&path, "Title", "x axis", "y axis", &series).unwrap();
        let img = image::open(&path).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), (960, 600));
        // The title is centred at the top, the y label at the left edge, the x label at the
        // bottom: text must be drawn there, and the plot area must hold the (blue) line.
        assert!(dark(&img, (380, 0), (580, 40)) > 50, "no title");
        assert!(dark(&img, (0, 200), (30, 400)) > 30, "no y label");
        assert!(dark(&img, (380, 560), (640, 600)) > 30, "no x label");
        let blue = img.pixels().filter(|p| p.0 == [31, 119, 180]).count();
        assert!(blue > 500, "line missing: {blue} line pixels");
        let hp = dir.join("h.png");
        let hm = tiny_heat_map();
        heat_maps(&hp, "caps", &[hm.clone(), hm], (0.0, 0.5)).unwrap();
        let img = image::open(&hp).unwrap().to_rgb8();
        assert_eq!(img.dimensions(), (840, 454));
        // The colour scale under the panels: its ramp runs dark blue to yellow.
        let ramp = |x: u32| img.get_pixel(x, 454 - SCALE_PX as u32 + 12).0;
        let (left, right) = (ramp(840 / 4 + 2), ramp(840 * 3 / 4 - 2));
        assert!(
            left[2] > left[1] && right[0] > 200 && right[1] > 200,
            "{left:?} {right:?}"
        );
        // The unmeasured cell is light grey with a dark dash in its middle.
        let grey = img.pixels().filter(|p| p.0 == [230, 230, 230]).count();
        assert!(grey > 5000, "no empty cells: {grey}");
        assert!(dark(&img, (0, 0), (840, 50)) > 20, "no title");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// A scratch directory of this process for one test.
    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("hopdrone-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// Black or nearly: text and the legend's border, never a series' colour or the mesh.
    fn is_ink(p: &image::Rgb<u8>) -> bool {
        p.0.iter().all(|&v| v < 80)
    }

    /// The longest run of `true` in `it`.
    fn longest_run(it: impl Iterator<Item = bool>) -> usize {
        let (mut best, mut cur) = (0, 0);
        for v in it {
            cur = if v { cur + 1 } else { 0 };
            best = best.max(cur);
        }
        best
    }

    #[test]
    fn png_legend_box_holds_its_labels_at_every_size() {
        let dir = scratch("plotlegend");
        let long = "paper Fig. 13 (5 passes), WWW mmm: a long label";
        let mut checked = 0usize;
        let mut text_px = 0usize;
        for (size, label) in [
            (MIN_LINE_CHART_SIZE, long),
            ((480, 300), long),
            (LINE_CHART_SIZE, long),
            ((1600, 1000), long),
        ] {
            // Two curves near the top, the legend at the lower left, where nothing else is drawn.
            let series = |named: bool| -> Vec<Series> {
                [label, "dense:1"]
                    .iter()
                    .enumerate()
                    .map(|(i, name)| Series {
                        name: if named {
                            name.to_string()
                        } else {
                            String::new()
                        },
                        points: (0..10)
                            .map(|x| (x as f64, 0.95 - 0.02 * i as f64, None))
                            .collect(),
                        dashed: false,
                    })
                    .collect()
            };
            let opts = ChartOptions {
                y_range: Some((0.0, 1.0)),
                markers: true,
                overlap: true,
                size: Some(size),
                ..ChartOptions::default()
            };
            let render = |named: bool| {
                let path = dir.join(format!("l{}-{named}.png", size.0));
                line_chart_with(&path, "Legend", "x", "y", &series(named), &opts).unwrap();
                image::open(&path).unwrap().to_rgb8()
            };
            let (with, without) = (render(true), render(false));
            assert_eq!(with.dimensions(), size);
            // The legend is what the labels add: ink that is not in the picture without them.
            let (w, h) = size;
            let added = |x: u32, y: u32| {
                is_ink(with.get_pixel(x, y)) && with.get_pixel(x, y) != without.get_pixel(x, y)
            };
            // Its border: the rows with a long run of that ink, the columns with a tall one.
            let rows: Vec<u32> = (0..h)
                .filter(|&y| longest_run((0..w).map(|x| added(x, y))) >= 60)
                .collect();
            let cols: Vec<u32> = (0..w)
                .filter(|&x| longest_run((0..h).map(|y| added(x, y))) >= 24)
                .collect();
            assert!(!rows.is_empty() && !cols.is_empty(), "{size:?}: no legend");
            let (top, bottom) = (rows[0], *rows.last().unwrap());
            let (left, right) = (cols[0], *cols.last().unwrap());
            // The smallest chart cuts the label to its plotting area (about 20 characters).
            assert!(
                bottom - top >= 24 && right - left >= 8 * label.len().min(20) as u32,
                "{size:?}: border {left}..{right} × {top}..{bottom}"
            );
            let (mut inside, mut outside) = (0, 0);
            for y in 0..h {
                for x in 0..w {
                    checked += 1;
                    if !added(x, y) {
                        continue;
                    }
                    if (left..=right).contains(&x) && (top..=bottom).contains(&y) {
                        inside += 1;
                    } else {
                        outside += 1;
                    }
                }
            }
            // Inside: the border (about 2·(w + h)) and the labels' glyphs.
            let border = 2 * ((right - left) + (bottom - top)) as usize;
            assert!(
                inside > border + 10 * label.len().min(20),
                "{size:?}: {inside} ink pixels"
            );
            assert_eq!(
                outside, 0,
                "{size:?}: {outside} legend pixels outside its border"
            );
            text_px += inside - border;
        }
        assert_eq!(checked, 320 * 240 + 480 * 300 + 960 * 600 + 1600 * 1000);
        assert!(text_px > 4 * 400, "{text_px}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn svg_legend_box_holds_its_labels_in_dejavu_sans() {
        let dir = scratch("plotlegendsvg");
        let label = "WWW mmm: Storkey, MW wide";
        let series = [Series {
            name: label.into(),
            points: vec![(0.0, 1.0, None), (1.0, 2.0, None)],
            dashed: false,
        }];
        let path = dir.join("l.svg");
        line_chart(&path, "t", "x", "y", &series).unwrap();
        let svg = std::fs::read_to_string(&path).unwrap();
        let attr = |tag: &str, name: &str| -> f64 {
            let at = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
            tag[at..].split('"').next().unwrap().parse().unwrap()
        };
        // The legend's border is the last unfilled rectangle; the label is the text after it.
        let border = svg
            .match_indices("<rect")
            .map(|(i, _)| &svg[i..i + svg[i..].find("/>").unwrap()])
            .filter(|t| t.contains("fill=\"none\""))
            .last()
            .unwrap();
        let text_at = svg.find(label).unwrap();
        let text = &svg[svg[..text_at].rfind("<text").unwrap()..text_at];
        let right = attr(border, "x") + attr(border, "width");
        let font = attr(text, "font-size");
        let end = attr(text, "x") + text::sans_width(label, font);
        assert!(end <= right, "label ends at {end:.1}, box at {right}");
        // plotters' own estimate would have stopped the box short of the text in DejaVu Sans.
        let naive = label.len() as f64 * 0.7 * 12.0 / 1.24 / 1.24;
        assert!(text::sans_width(label, font) > naive + 10.0);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn bands_stop_at_the_bounds() {
        let pts = |m: f64| -> Vec<(f64, f64, Option<f64>)> {
            (0..5).map(|x| (x as f64, m, Some(2.0))).collect()
        };
        let (low, mid, high) = (pts(0.5), pts(5.0), pts(9.5));
        for (p, want_lo, want_hi) in [(&low, 0.0, 2.5), (&mid, 3.0, 7.0), (&high, 7.5, 10.0)] {
            let poly = band_polygon(p, (0.0, 10.0));
            assert_eq!(poly.len(), 10);
            let ys: Vec<f64> = poly.iter().map(|q| q.1).collect();
            assert!(ys[..5].iter().all(|&y| y == want_hi), "{ys:?}");
            assert!(ys[5..].iter().all(|&y| y == want_lo), "{ys:?}");
        }
        assert!(band_polygon(&low[..1], (0.0, 10.0)).is_empty());
        let mut nan = low.clone();
        nan[2].2 = Some(f64::NAN);
        assert_eq!(band_polygon(&nan, (0.0, 10.0)).len(), 8);

        // Drawn: a count at 0 and one at 10 of 10, each ± 2; no band beyond its line.
        let dir = scratch("plotbands");
        let path = dir.join("b.png");
        let series = [(0.0, "zero"), (10.0, "ten")].map(|(m, name)| Series {
            name: name.into(),
            points: (0..=20).map(|x| (x as f64, m, Some(2.0))).collect(),
            dashed: false,
        });
        let opts = ChartOptions {
            bounds: Some((0.0, 10.0)),
            legend: Legend::LowerMiddle,
            ..ChartOptions::default()
        };
        line_chart_with(&path, "t", "x", "y", &series, &opts).unwrap();
        let img = image::open(&path).unwrap().to_rgb8();
        let mut checked = 0;
        for (k, beyond_below) in [(0, true), (1, false)] {
            let line = [COLORS[k].0, COLORS[k].1, COLORS[k].2];
            // The band's colour over white, give or take rounding.
            let tint = line.map(|c| 255.0 - (255.0 - c as f64) * 0.15);
            let band = |p: &image::Rgb<u8>| {
                p.0.iter()
                    .zip(tint)
                    .all(|(&v, t)| (v as f64 - t).abs() <= 2.0)
            };
            // Rows where the line is drawn, between the axes (x = 100..900).
            let rows: Vec<u32> = (0..img.height())
                .filter(|&y| {
                    (100..900)
                        .filter(|&x| img.get_pixel(x, y).0 == line)
                        .count()
                        > 500
                })
                .collect();
            assert!(!rows.is_empty(), "series {k}: no line");
            let (top, bottom) = (rows[0], *rows.last().unwrap());
            let (mut within, mut beyond) = (0, 0);
            for y in 0..img.height() {
                for x in 100..900 {
                    checked += 1;
                    if !band(img.get_pixel(x, y)) {
                        continue;
                    }
                    let out = if beyond_below { y > bottom } else { y < top };
                    if out {
                        beyond += 1;
                    } else {
                        within += 1;
                    }
                }
            }
            assert!(within > 20_000, "series {k}: {within} band pixels");
            assert_eq!(beyond, 0, "series {k}: band beyond its bound");
        }
        assert_eq!(checked, 2 * 800 * 600);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn curves_on_one_another_all_show() {
        // Three unnamed (no legend) series at 10 of 10: each colour must show along the line.
        let dir = scratch("plotoverlap");
        let series: Vec<Series> = (0..3)
            .map(|_| Series {
                name: String::new(),
                points: (0..=20).map(|x| (x as f64, 10.0, None)).collect(),
                dashed: false,
            })
            .collect();
        let count = |overlap: bool| -> Vec<usize> {
            let path = dir.join(format!("o{overlap}.png"));
            let opts = ChartOptions {
                bounds: Some((0.0, 10.0)),
                y_range: Some((0.0, 10.5)),
                overlap,
                ..ChartOptions::default()
            };
            line_chart_with(&path, "t", "x", "y", &series, &opts).unwrap();
            let img = image::open(&path).unwrap().to_rgb8();
            (0..3)
                .map(|k| {
                    let c = [COLORS[k].0, COLORS[k].1, COLORS[k].2];
                    img.pixels().filter(|p| p.0 == c).count()
                })
                .collect()
        };
        let (plain, distinct) = (count(false), count(true));
        // Plain: the last line hides the others. Distinct looks: every one shows for much of
        // the line's ~800 px length.
        assert!(
            plain[0] < 50 && plain[1] < 50 && plain[2] > 1000,
            "{plain:?}"
        );
        for (k, &n) in distinct.iter().enumerate() {
            assert!(n > 300, "series {k}: {n} pixels of {distinct:?}");
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
