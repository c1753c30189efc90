//! Charts for the experiments (plotters): mean ± std bands, heat maps, as SVG or PNG.
//!
//! Every chart is drawn once, generically over the plotters backend ([`Chart`]), and written by
//! [`write_chart`] as SVG or PNG by the path's extension. PNG is rasterised by plotters' bitmap
//! backend and encoded by the `image` crate; its text is drawn with the public-domain 8×8 bitmap
//! font (`font8x8`) by [`PixelFontBackend`], because plotters' own text rendering needs system font
//! libraries (`ttf`) and this crate links none.

use std::path::Path;

use anyhow::{anyhow, bail, Context};
use plotters::coord::ranged1d::SegmentValue;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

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
}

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
            let root = SVGBackend::new(path, size).into_drawing_area();
            root.fill(&WHITE).map_err(&e)?;
            chart.draw(&root, path)?;
            root.present().map_err(&e)?;
        }
        PlotFormat::Png => {
            let e = plot_err(path);
            let (w, h) = size;
            let mut buf = vec![255u8; w as usize * h as usize * 3];
            {
                let backend = PixelFontBackend::new(BitMapBackend::with_buffer(&mut buf, size));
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

pub use pixel_font::PixelFontBackend;

/// PNG text without a font rasteriser.
mod pixel_font {
    use plotters::prelude::DrawingBackend;
    use plotters::style::text_anchor::{HPos, VPos};
    use plotters::style::FontTransform;
    use plotters_backend::{
        BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
    };

    /// Wraps a pixel backend and draws its text with the 8×8 bitmap font, scaled by a whole number
    /// to the requested size (crisp, and needing no font rasteriser); everything else is forwarded.
    pub struct PixelFontBackend<DB> {
        inner: DB,
    }

    impl<DB> PixelFontBackend<DB> {
        /// Wraps `inner`.
        pub fn new(inner: DB) -> Self {
            PixelFontBackend { inner }
        }
    }

    /// Font pixels per glyph pixel for a font of `size` px: about 10 px of font size per glyph scale.
    fn glyph_scale(size: f64) -> i32 {
        if size.is_finite() {
            ((size / 10.0).round() as i32).clamp(1, 64)
        } else {
            1
        }
    }

    /// The 8×8 glyph for `ch`: ASCII, Latin-1, Greek, box and block drawing; dashes as '-', the rest '?'.
    fn glyph(ch: char) -> [u8; 8] {
        use font8x8::UnicodeFonts;
        let ch = match ch {
            '\u{2010}'..='\u{2015}' | '\u{2212}' => '-',
            c => c,
        };
        font8x8::BASIC_FONTS
            .get(ch)
            .or_else(|| font8x8::LATIN_FONTS.get(ch))
            .or_else(|| font8x8::GREEK_FONTS.get(ch))
            .or_else(|| font8x8::BOX_FONTS.get(ch))
            .or_else(|| font8x8::BLOCK_FONTS.get(ch))
            .or_else(|| font8x8::MISC_FONTS.get(ch))
            .or_else(|| font8x8::BASIC_FONTS.get('?'))
            .unwrap_or([0; 8])
    }

    impl<DB: DrawingBackend> PixelFontBackend<DB> {
        /// The glyph scale for `style`, made smaller (down to 1) when the text would not fit
        /// across the picture: the 8×8 font is wider than the sans-serif an SVG viewer uses.
        fn fitted_scale<TStyle: BackendTextStyle>(&self, text: &str, style: &TStyle) -> i32 {
            let (w, h) = self.inner.get_size();
            let room = match style.transform() {
                FontTransform::Rotate90 | FontTransform::Rotate270 => h,
                _ => w,
            } as i32;
            let chars = text.chars().count().max(1) as i32;
            glyph_scale(style.size()).min((room / (8 * chars)).max(1))
        }
    }

    impl<DB: DrawingBackend> DrawingBackend for PixelFontBackend<DB> {
        type ErrorType = DB::ErrorType;

        fn get_size(&self) -> (u32, u32) {
            self.inner.get_size()
        }
        fn ensure_prepared(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            self.inner.ensure_prepared()
        }
        fn present(&mut self) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            self.inner.present()
        }
        fn draw_pixel(
            &mut self,
            point: BackendCoord,
            color: BackendColor,
        ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            self.inner.draw_pixel(point, color)
        }
        fn draw_line<S: BackendStyle>(
            &mut self,
            from: BackendCoord,
            to: BackendCoord,
            style: &S,
        ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            self.inner.draw_line(from, to, style)
        }
        fn draw_rect<S: BackendStyle>(
            &mut self,
            upper_left: BackendCoord,
            bottom_right: BackendCoord,
            style: &S,
            fill: bool,
        ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            self.inner.draw_rect(upper_left, bottom_right, style, fill)
        }
        fn draw_path<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
            &mut self,
            path: I,
            style: &S,
        ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            self.inner.draw_path(path, style)
        }
        fn draw_circle<S: BackendStyle>(
            &mut self,
            center: BackendCoord,
            radius: u32,
            style: &S,
            fill: bool,
        ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            self.inner.draw_circle(center, radius, style, fill)
        }
        fn fill_polygon<S: BackendStyle, I: IntoIterator<Item = BackendCoord>>(
            &mut self,
            vert: I,
            style: &S,
        ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            self.inner.fill_polygon(vert, style)
        }
        fn blit_bitmap(
            &mut self,
            pos: BackendCoord,
            size: (u32, u32),
            src: &[u8],
        ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            self.inner.blit_bitmap(pos, size, src)
        }

        fn draw_text<TStyle: BackendTextStyle>(
            &mut self,
            text: &str,
            style: &TStyle,
            pos: BackendCoord,
        ) -> Result<(), DrawingErrorKind<Self::ErrorType>> {
            let color = style.color();
            if color.alpha == 0.0 || text.is_empty() {
                return Ok(());
            }
            let s = self.fitted_scale(text, style);
            let width = 8 * s * text.chars().count() as i32;
            let height = 8 * s;
            // Anchor in the unrotated text box, then rotate about `pos`, as plotters' own text does.
            let anchor = style.anchor();
            let dx = match anchor.h_pos {
                HPos::Left => 0,
                HPos::Right => -width,
                HPos::Center => -width / 2,
            };
            let dy = match anchor.v_pos {
                VPos::Top => 0,
                VPos::Center => -height / 2,
                VPos::Bottom => -height,
            };
            let trans = style.transform();
            for (i, ch) in text.chars().enumerate() {
                let rows = glyph(ch);
                for (gy, bits) in rows.iter().enumerate() {
                    for gx in 0..8 {
                        if bits & (1 << gx) == 0 {
                            continue;
                        }
                        let x0 = (i as i32 * 8 + gx) * s + dx;
                        let y0 = gy as i32 * s + dy;
                        for py in 0..s {
                            for px in 0..s {
                                let (x, y) = trans.transform(x0 + px, y0 + py);
                                self.inner.draw_pixel((pos.0 + x, pos.1 + y), color)?;
                            }
                        }
                    }
                }
            }
            Ok(())
        }

        fn estimate_text_size<TStyle: BackendTextStyle>(
            &self,
            text: &str,
            style: &TStyle,
        ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
            let s = self.fitted_scale(text, style) as u32;
            Ok((8 * s * text.chars().count() as u32, 8 * s))
        }
    }
}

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
        (960, 600)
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
        chart
            .configure_mesh()
            .x_desc(x_label)
            .y_desc(y_label)
            .draw()
            .map_err(&e)?;
        let mut groups: Vec<&str> = Vec::new();
        for (i, s) in series.iter().enumerate() {
            let colour = if opts.colour_by_group {
                let group = s.name.split(':').next().unwrap_or(&s.name);
                let g = groups.iter().position(|g| *g == group).unwrap_or_else(|| {
                    groups.push(group);
                    groups.len() - 1
                });
                COLORS[g % COLORS.len()]
            } else {
                COLORS[i % COLORS.len()]
            };
            let band: Vec<(f64, f64, f64)> = s
                .points
                .iter()
                .filter_map(|&(x, m, sd)| sd.map(|sd| (x, m, sd)))
                .collect();
            if band.len() >= 2 {
                let (lo, hi) = opts.bounds.unwrap_or((y0, y1));
                let clip = |v: f64| v.clamp(y0.max(lo), y1.min(hi));
                let mut poly: Vec<(f64, f64)> =
                    band.iter().map(|&(x, m, sd)| (x, clip(m + sd))).collect();
                poly.extend(band.iter().rev().map(|&(x, m, sd)| (x, clip(m - sd))));
                chart
                    .draw_series(std::iter::once(Polygon::new(
                        poly,
                        colour.mix(0.15).filled(),
                    )))
                    .map_err(&e)?;
            }
            let line: Vec<(f64, f64)> = s.points.iter().map(|&(x, m, _)| (x, m)).collect();
            let style = colour.stroke_width(2);
            if s.dashed {
                chart
                    .draw_series(DashedLineSeries::new(line.clone(), 6, 4, style))
                    .map_err(&e)?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| {
                        EmptyElement::at((x, y))
                            + PathElement::new(vec![(0, 0), (7, 0)], style)
                            + PathElement::new(vec![(13, 0), (20, 0)], style)
                    });
            } else {
                chart
                    .draw_series(LineSeries::new(line.clone(), style))
                    .map_err(&e)?
                    .label(s.name.as_str())
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
            }
            if opts.markers {
                // Each series its own shape, and moved sideways by a fraction of a point's
                // spacing, so that curves on top of each other (all at 10 of 10) stay visible.
                let n = series.len() as f64;
                let dodge = (x1 - x0) / (4.0 * s.points.len().max(2) as f64 * n.max(1.0));
                let dx = (i as f64 - (n - 1.0) / 2.0) * dodge;
                let at = |&(x, y): &(f64, f64)| (x + dx, y);
                match i % 3 {
                    0 => chart
                        .draw_series(line.iter().map(|p| Circle::new(at(p), 3, colour.filled())))
                        .map_err(&e)?,
                    1 => chart
                        .draw_series(
                            line.iter()
                                .map(|p| TriangleMarker::new(at(p), 4, colour.filled())),
                        )
                        .map_err(&e)?,
                    _ => chart
                        .draw_series(
                            line.iter()
                                .map(|p| Cross::new(at(p), 3, colour.stroke_width(2))),
                        )
                        .map_err(&e)?,
                };
            }
        }
        chart
            .configure_series_labels()
            .position(match opts.legend {
                Legend::LowerLeft => SeriesLabelPosition::LowerLeft,
                Legend::LowerMiddle => SeriesLabelPosition::LowerMiddle,
                Legend::UpperRight => SeriesLabelPosition::UpperRight,
            })
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(&e)?;
        Ok(())
    }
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
        let hm = HeatMap {
            title: "h".into(),
            x_label: "K".into(),
            y_label: "N".into(),
            x_ticks: vec!["5".into(), "10".into()],
            y_ticks: vec!["64".into()],
            cells: vec![vec![Some(0.1), None]],
            labels: None,
        };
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
        let hm = HeatMap {
            title: "h".into(),
            x_label: "K".into(),
            y_label: "N".into(),
            x_ticks: vec!["5".into(), "10".into()],
            y_ticks: vec!["64".into()],
            cells: vec![vec![Some(0.1), None]],
            labels: None,
        };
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
}
