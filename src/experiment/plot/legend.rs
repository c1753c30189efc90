//! The line charts' legend, and the looks (line, dashes, marker) it shows.
//!
//! plotters' own legend sizes its box by fixed "naive" font metrics, whatever the backend
//! draws; the PNG's 8×8 font is half again as wide and runs out of that box. This one asks the
//! backend ([`super::TextBackend`]) how wide each label will be drawn, and shows each series'
//! dash pattern and marker as well as its colour, so that series lying on one another can be told
//! apart by more than a colour that is covered.

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::Legend;

/// How a series' line is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct LineLook {
    /// Stroke width in pixels.
    pub width: u32,
    /// Dash and gap lengths in pixels; solid when `None`.
    pub dash: Option<(u32, u32)>,
}

/// The dash patterns given in turn to series that may overlap: solid, dashed, dotted, long.
const DASHES: [Option<(u32, u32)>; 4] = [None, Some((10, 5)), Some((3, 4)), Some((22, 6))];

impl LineLook {
    /// The plain look: 2 px, dashed when asked for.
    pub fn plain(dashed: bool) -> Self {
        LineLook {
            width: 2,
            dash: dashed.then_some((6, 4)),
        }
    }

    /// The look of series `i` of `n` that may lie on one another: each its own dash pattern in
    /// turn, and the lines drawn first wider (4 px down to 2 px), so that where several coincide
    /// the earlier ones still show around and between the dashes of the later.
    pub fn overlapping(i: usize, n: usize) -> Self {
        let width = if n > 1 {
            2 + ((2 * (n - 1 - i.min(n - 1))) as f64 / (n - 1) as f64).round() as u32
        } else {
            2
        };
        LineLook {
            width,
            dash: DASHES[i % DASHES.len()],
        }
    }
}

/// A point marker's shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Marker {
    /// A filled circle.
    Circle,
    /// A filled triangle.
    Triangle,
    /// A cross.
    Cross,
}

impl Marker {
    /// Series `i`'s shape: circle, triangle, cross in turn.
    pub fn of(i: usize) -> Self {
        [Marker::Circle, Marker::Triangle, Marker::Cross][i % 3]
    }

    /// The marker at pixel or data coordinates `at`.
    pub fn element<C: Clone + 'static, DB: DrawingBackend>(
        self,
        at: C,
        colour: RGBColor,
    ) -> DynElement<'static, DB, C> {
        match self {
            Marker::Circle => Circle::new(at, 3u32, colour.filled()).into_dyn(),
            Marker::Triangle => TriangleMarker::new(at, 4u32, colour.filled()).into_dyn(),
            Marker::Cross => Cross::new(at, 3u32, colour.stroke_width(2)).into_dyn(),
        }
    }
}

/// One row of the legend.
pub(super) struct Entry<'a> {
    /// The label; rows with an empty one are left out.
    pub name: &'a str,
    /// The series' colour.
    pub colour: RGBColor,
    /// The series' line.
    pub line: LineLook,
    /// The series' marker, if it has one.
    pub marker: Option<Marker>,
}

/// Padding inside the box, pixels.
const PAD: i32 = 6;
/// Length of the line sample before each label.
const SAMPLE: i32 = 32;
/// Space between the sample and its label.
const GAP: i32 = 8;
/// Distance of the box from the plotting area's edges.
const EDGE: i32 = 10;

/// The legend's label style.
fn label_style() -> TextStyle<'static> {
    ("sans-serif", 12)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center))
}

/// Draws the legend of `entries` on the plotting area `area` at `at`; nothing when no entry
/// has a label.
pub(super) fn draw<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
    at: Legend,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let entries: Vec<&Entry> = entries.iter().filter(|e| !e.name.is_empty()).collect();
    if entries.is_empty() {
        return Ok(());
    }
    let style = label_style();
    let (aw, ah) = area.dim_in_pixel();
    let (aw, ah) = (aw as i32, ah as i32);
    // Labels too wide for the plotting area are cut, and say so with "...".
    let room = aw - 2 * EDGE - (PAD + SAMPLE + GAP + PAD);
    let mut labels = Vec::with_capacity(entries.len());
    let mut text_w = 0;
    let mut text_h = 0;
    for e in &entries {
        let label = fitted(area, e.name, &style, room)?;
        let (w, h) = area.estimate_text_size(&label, &style)?;
        text_w = text_w.max(w as i32);
        text_h = text_h.max(h as i32);
        labels.push(label);
    }
    // Rows as tall as the text and a third more, and room for the 4 px markers.
    let row = (text_h + (text_h + 2) / 3).max(12);
    let w = PAD + SAMPLE + GAP + text_w + PAD;
    let h = PAD + row * entries.len() as i32 + PAD;
    let (x0, y0) = match at {
        Legend::LowerLeft => (EDGE, ah - EDGE - h),
        Legend::LowerMiddle => ((aw - w) / 2, ah - EDGE - h),
        Legend::UpperRight => (aw - EDGE - w, EDGE),
    };
    let (x1, y1) = (x0 + w, y0 + h);
    area.draw(&Rectangle::new(
        [(x0, y0), (x1, y1)],
        WHITE.mix(0.85).filled(),
    ))?;
    area.draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK))?;
    for (k, (e, label)) in entries.iter().zip(&labels).enumerate() {
        let y = y0 + PAD + row * k as i32 + row / 2;
        let sx = x0 + PAD;
        let stroke = e.colour.stroke_width(e.line.width);
        match e.line.dash {
            None => area.draw(&PathElement::new(vec![(sx, y), (sx + SAMPLE, y)], stroke))?,
            Some((dash, gap)) => {
                let mut a = 0;
                while a < SAMPLE {
                    let b = (a + dash as i32).min(SAMPLE);
                    area.draw(&PathElement::new(vec![(sx + a, y), (sx + b, y)], stroke))?;
                    a = b + gap as i32;
                }
            }
        }
        if let Some(m) = e.marker {
            area.draw(&m.element((sx + SAMPLE / 2, y), e.colour))?;
        }
        area.draw(&Text::new(
            label.as_str(),
            (sx + SAMPLE + GAP, y),
            style.clone(),
        ))?;
    }
    Ok(())
}

/// `name`, or as much of it as fits `room` pixels followed by "...", as the backend measures.
fn fitted<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    name: &str,
    style: &TextStyle,
    room: i32,
) -> Result<String, DrawingAreaErrorKind<DB::ErrorType>> {
    let fits = |s: &str| -> Result<bool, DrawingAreaErrorKind<DB::ErrorType>> {
        Ok(area.estimate_text_size(s, style)?.0 as i32 <= room)
    };
    if fits(name)? {
        return Ok(name.to_string());
    }
    let chars: Vec<char> = name.chars().collect();
    for n in (1..chars.len()).rev() {
        let cut = format!("{}...", chars[..n].iter().collect::<String>().trim_end());
        if fits(&cut)? {
            return Ok(cut);
        }
    }
    Ok(String::new())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn overlapping_looks_differ_and_thin_out_in_drawing_order() {
        let n = 8;
        let looks: Vec<LineLook> = (0..n).map(|i| LineLook::overlapping(i, n)).collect();
        // Neighbours in drawing order never share a look, and each of the first four (those
        // told apart by dashes alone) has its own pattern.
        for w in looks.windows(2) {
            assert_ne!(w[0], w[1]);
            assert!(w[0].width >= w[1].width, "{looks:?}");
        }
        let patterns: std::collections::HashSet<_> = looks[..4].iter().map(|l| l.dash).collect();
        assert_eq!(patterns.len(), 4);
        assert_eq!((looks[0].width, looks[n - 1].width), (4, 2));
        // Any two series of the eight differ in dash pattern or width.
        let mut pairs = 0;
        for i in 0..n {
            for j in i + 1..n {
                assert_ne!(looks[i], looks[j], "series {i} and {j}");
                pairs += 1;
            }
        }
        assert_eq!(pairs, 28);
        assert_eq!(LineLook::overlapping(0, 1).width, 2);
        assert_eq!(LineLook::plain(true).dash, Some((6, 4)));
    }
}
