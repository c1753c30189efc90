//! Charts for the experiments (plotters, SVG): mean ± std bands, heat maps.
//!
//! Only SVG is written. PNG would need plotters' bitmap backend plus a font rasteriser (its
//! `ttf` feature links system font libraries; `ab_glyph` needs a bundled font file), and this
//! crate keeps free of system libraries; any browser, or `rsvg-convert -o out.png out.svg`,
//! turns the SVG into a PNG.

use std::path::Path;

use anyhow::{anyhow, bail, Context};
use plotters::coord::ranged1d::SegmentValue;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// One line of a chart: points `(x, mean, std)`; the band mean ± std is drawn where std is given.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    pub name: String,
    pub points: Vec<(f64, f64, Option<f64>)>,
}

/// Extra chart settings.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChartOptions {
    /// Fixed y range instead of one fitted to the data.
    pub y_range: Option<(f64, f64)>,
    /// Draw each series' points as well as its line.
    pub markers: bool,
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

/// Checks that a plot path can be written (SVG only), so commands can fail before the work.
pub fn check_svg(path: &Path) -> anyhow::Result<()> {
    match path.extension().and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("svg") => Ok(()),
        Some(e) if e.eq_ignore_ascii_case("png") => bail!(
            "{}: PNG output is not built in (it would need system font libraries); \
             write .svg instead and convert it, e.g. `rsvg-convert -o out.png out.svg`",
            path.display()
        ),
        _ => bail!(
            "{}: plots are written as SVG; give a path ending in .svg",
            path.display()
        ),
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
    check_svg(path)?;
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
    if let Some(r) = opts.y_range {
        (y0, y1) = r;
    } else {
        let pad = ((y1 - y0) * 0.05).max(1e-9);
        y0 -= pad;
        y1 += pad;
    }
    let root = SVGBackend::new(path, (960, 600)).into_drawing_area();
    let e = plot_err(path);
    root.fill(&WHITE).map_err(&e)?;
    let mut chart = ChartBuilder::on(&root)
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
    for (i, s) in series.iter().enumerate() {
        let c = COLORS[i % COLORS.len()];
        let band: Vec<(f64, f64, f64)> = s
            .points
            .iter()
            .filter_map(|&(x, m, sd)| sd.map(|sd| (x, m, sd)))
            .collect();
        if band.len() >= 2 {
            let clip = |v: f64| v.clamp(y0, y1);
            let mut poly: Vec<(f64, f64)> =
                band.iter().map(|&(x, m, sd)| (x, clip(m + sd))).collect();
            poly.extend(band.iter().rev().map(|&(x, m, sd)| (x, clip(m - sd))));
            chart
                .draw_series(std::iter::once(Polygon::new(poly, c.mix(0.15).filled())))
                .map_err(&e)?;
        }
        let line: Vec<(f64, f64)> = s.points.iter().map(|&(x, m, _)| (x, m)).collect();
        chart
            .draw_series(LineSeries::new(line.clone(), c.stroke_width(2)))
            .map_err(&e)?
            .label(s.name.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(2)));
        if opts.markers {
            chart
                .draw_series(line.iter().map(|&p| Circle::new(p, 3, c.filled())))
                .map_err(&e)?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::LowerLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(&e)?;
    root.present().map_err(&e)?;
    Ok(())
}

/// One panel of [`heat_maps`]: `cells[y][x]`, `None` where nothing was measured.
#[derive(Debug, Clone, PartialEq)]
pub struct HeatMap {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub x_ticks: Vec<String>,
    pub y_ticks: Vec<String>,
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
    check_svg(path)?;
    if maps.is_empty() {
        bail!("nothing to plot for {}", path.display());
    }
    let cols = maps.len().min(3);
    let rows = maps.len().div_ceil(cols);
    let root =
        SVGBackend::new(path, (420 * cols as u32, 360 * rows as u32 + 50)).into_drawing_area();
    let e = plot_err(path);
    root.fill(&WHITE).map_err(&e)?;
    let root = root.titled(title, ("sans-serif", 22)).map_err(&e)?;
    let panels = root.split_evenly((rows, cols));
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
            .build_cartesian_2d(
                (0..nx as i32).into_segmented(),
                (0..ny as i32).into_segmented(),
            )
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
            .context("drawing heat map axes")?;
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
                    (Some(l), _) => l.get(y).and_then(|r| r.get(x)).cloned().unwrap_or_default(),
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
    root.present().map_err(&e)?;
    Ok(())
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
        assert!(std::fs::read_to_string(&hp).unwrap().contains("0.10"));
        let err = line_chart(&dir.join("c.png"), "t", "x", "y", &[s("a", 1.0)]).unwrap_err();
        assert!(err.to_string().contains(".svg"));
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
