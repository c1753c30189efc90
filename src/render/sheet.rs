//! Printable pages of labelled markers (a mission's "sheet"), as SVG (sharp at any size) or PNG.
//!
//! Markers sit on a grid of cells of the page; neighbours are at least the quiet zone apart, so
//! the white paper between them is every marker's quiet zone. Each marker is labelled below with a
//! title and a caption (a mission puts the pattern's name and its commands there).

use std::fmt::Write as _;

use image::{GrayImage, Luma};

use super::marker::layout_cell;
use crate::grid::BitGrid;

/// One labelled marker.
#[derive(Debug, Clone, PartialEq)]
pub struct SheetItem {
    /// The marker's bits.
    pub grid: BitGrid,
    /// First label line: the pattern's name.
    pub title: String,
    /// Second label line (what the marker does, say).
    pub caption: String,
}

/// Page geometry, in millimetres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SheetLayout {
    /// Page width.
    pub page_w_mm: f64,
    /// Page height.
    pub page_h_mm: f64,
    /// White margin of the page (printers cannot print to the edge).
    pub margin_mm: f64,
    /// Outer edge of each marker's black border.
    pub marker_mm: f64,
    /// Minimum white space around a marker, in cells of that marker.
    pub quiet_cells: u32,
    /// Height reserved for the two label lines, below the marker's quiet zone.
    pub label_mm: f64,
}

impl SheetLayout {
    /// A4 portrait, 150 mm markers (one per page: big markers are read from far away).
    pub fn a4(marker_mm: f64) -> SheetLayout {
        SheetLayout {
            page_w_mm: 210.0,
            page_h_mm: 297.0,
            margin_mm: 10.0,
            marker_mm,
            quiet_cells: 2,
            label_mm: 14.0,
        }
    }

    /// US Letter portrait.
    pub fn letter(marker_mm: f64) -> SheetLayout {
        SheetLayout {
            page_w_mm: 215.9,
            page_h_mm: 279.4,
            ..SheetLayout::a4(marker_mm)
        }
    }

    fn gap_mm(&self, grid: &BitGrid) -> f64 {
        self.quiet_cells as f64 * self.marker_mm / (grid.cols() as f64 + 2.0)
    }

    fn marker_h_mm(&self, grid: &BitGrid) -> f64 {
        self.marker_mm * (grid.rows() as f64 + 2.0) / (grid.cols() as f64 + 2.0)
    }
}

/// Why a sheet cannot be laid out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SheetError {
    /// The marker and its quiet zone and label do not fit the page.
    #[error("a {marker_mm} mm marker with its quiet zone and label does not fit on a {page_w_mm}×{page_h_mm} mm page; choose a smaller --size-mm")]
    TooBig {
        /// The marker's size asked for.
        marker_mm: f64,
        /// Page width.
        page_w_mm: f64,
        /// Page height.
        page_h_mm: f64,
    },
    /// No markers to lay out.
    #[error("nothing to draw: the sheet has no markers")]
    Empty,
}

/// Where each item lands: `(page, x_mm, y_mm)` of the border's top-left corner.
pub fn layout(items: &[SheetItem], l: &SheetLayout) -> Result<Vec<(usize, f64, f64)>, SheetError> {
    let first = items.first().ok_or(SheetError::Empty)?;
    let gap = l.gap_mm(&first.grid);
    // The largest marker of the set decides the pitch, so every marker keeps its quiet zone.
    let mh = items
        .iter()
        .map(|i| l.marker_h_mm(&i.grid))
        .fold(0.0, f64::max);
    let pitch_x = l.marker_mm + gap;
    // The label is ink: it sits below the quiet zone, and another quiet zone follows it.
    let pitch_y = mh + gap + l.label_mm + gap;
    let usable_w = l.page_w_mm - 2.0 * l.margin_mm;
    let usable_h = l.page_h_mm - 2.0 * l.margin_mm;
    let cols = ((usable_w + gap) / pitch_x).floor() as usize;
    let rows = ((usable_h + gap) / pitch_y).floor() as usize;
    if cols == 0 || rows == 0 || !l.marker_mm.is_finite() || l.marker_mm <= 0.0 {
        return Err(SheetError::TooBig {
            marker_mm: l.marker_mm,
            page_w_mm: l.page_w_mm,
            page_h_mm: l.page_h_mm,
        });
    }
    // Centre the block of markers on the page.
    let block_w = cols as f64 * pitch_x - gap;
    let x0 = (l.page_w_mm - block_w) / 2.0;
    let per_page = cols * rows;
    Ok((0..items.len())
        .map(|i| {
            let (page, k) = (i / per_page, i % per_page);
            let (r, c) = (k / cols, k % cols);
            (
                page,
                x0 + c as f64 * pitch_x,
                l.margin_mm + r as f64 * pitch_y,
            )
        })
        .collect())
}

/// Where every marker of a printed sheet is, to find it again in photos (`hopdrone calibrate`
/// reads this; `hopdrone render sheet` writes it beside the pages as `NAME.layout.toml`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SheetDescription {
    /// Page width, millimetres.
    pub page_w_mm: f64,
    /// Page height, millimetres.
    pub page_h_mm: f64,
    /// Every marker, on every page.
    #[serde(rename = "marker")]
    pub markers: Vec<PlacedMarker>,
}

/// One marker on a page: its bits as printed and its outer border, millimetres from the page's
/// top-left (x right, y down).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlacedMarker {
    /// Page number, from 1.
    pub page: usize,
    /// The pattern's name.
    pub name: String,
    /// Data-cell rows.
    pub rows: usize,
    /// Data-cell columns.
    pub cols: usize,
    /// Row-major from the printed top-left, 1 = white.
    pub bits: String,
    /// Left edge of the outer black border, millimetres from the page's left.
    pub x_mm: f64,
    /// Top edge of the outer black border, millimetres from the page's top.
    pub y_mm: f64,
    /// Width of the outer black border, millimetres.
    pub width_mm: f64,
    /// Height of the outer black border, millimetres.
    pub height_mm: f64,
}

impl SheetDescription {
    /// The description of `items` laid out with `l` (as [`sheet_svg`] and [`sheet_png`] draw it).
    pub fn new(items: &[SheetItem], l: &SheetLayout) -> Result<Self, SheetError> {
        let places = layout(items, l)?;
        Ok(SheetDescription {
            page_w_mm: l.page_w_mm,
            page_h_mm: l.page_h_mm,
            markers: items
                .iter()
                .zip(places)
                .map(|(item, (page, x, y))| PlacedMarker {
                    page: page + 1,
                    name: item.title.clone(),
                    rows: item.grid.rows(),
                    cols: item.grid.cols(),
                    bits: item.grid.to_bit_string(),
                    x_mm: x,
                    y_mm: y,
                    width_mm: l.marker_mm,
                    height_mm: l.marker_h_mm(&item.grid),
                })
                .collect(),
        })
    }

    /// The layout file's text, with a header saying what its numbers mean.
    pub fn to_toml(&self) -> String {
        let mut s = String::from(
            "# hopdrone sheet layout: each marker's outer black border in millimetres from the page's\n\
             # top-left corner (x right, y down). Read by 'hopdrone calibrate --sheet'.\n",
        );
        s.push_str(&toml::to_string(self).expect("plain data serialises"));
        s
    }

    /// Reads a layout file, refusing one with no markers or with bits that do not fit their size;
    /// the error says which.
    pub fn from_toml(text: &str) -> Result<Self, String> {
        let d: SheetDescription = toml::from_str(text).map_err(|e| e.message().to_string())?;
        if d.markers.is_empty() {
            return Err("the layout lists no markers".into());
        }
        for m in &d.markers {
            let size = crate::grid::GridSize::new(m.rows, m.cols).map_err(|e| e.to_string())?;
            BitGrid::parse(size, &m.bits).map_err(|e| format!("marker '{}': {e}", m.name))?;
            if !(m.width_mm > 0.0 && m.height_mm > 0.0 && m.x_mm.is_finite() && m.y_mm.is_finite())
            {
                return Err(format!("marker '{}' has no positive size", m.name));
            }
        }
        Ok(d)
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// Width a label may take: its marker's and most of the gap to the next, so that labels of
/// neighbours never run into each other.
fn label_w_mm(l: &SheetLayout, g: &BitGrid) -> f64 {
    l.marker_mm + 0.5 * l.gap_mm(g)
}

/// The caption broken into lines of at most `max_chars`, at ", " between commands first and at
/// spaces within one; a word longer than a line is cut.
fn wrap(text: &str, max_chars: usize) -> Vec<String> {
    let max = max_chars.max(1);
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for (i, part) in text.split(", ").enumerate() {
        let piece = if i + 1 < text.split(", ").count() {
            format!("{part},")
        } else {
            part.to_string()
        };
        for word in piece.split(' ') {
            let need = if cur.is_empty() {
                word.chars().count()
            } else {
                cur.chars().count() + 1 + word.chars().count()
            };
            if need <= max {
                if !cur.is_empty() {
                    cur.push(' ');
                }
                cur.push_str(word);
                continue;
            }
            if !cur.is_empty() {
                lines.push(std::mem::take(&mut cur));
            }
            let chars: Vec<char> = word.chars().collect();
            for chunk in chars.chunks(max) {
                cur = chunk.iter().collect();
                if chunk.len() == max {
                    lines.push(std::mem::take(&mut cur));
                }
            }
        }
    }
    if !cur.is_empty() {
        lines.push(cur);
    }
    lines
}

/// The largest font (from `max` down to `min`, in `step`s; sizes in one unit) at which `text`,
/// wrapped, fits `w` × `h` with characters `char_w` font sizes wide and lines `line_h` font sizes
/// apart, and its lines; at `min` the lines that fit, the last one ending in "...".
fn fit_text(
    text: &str,
    w: f64,
    h: f64,
    (max, min, step): (f64, f64, f64),
    (char_w, line_h): (f64, f64),
) -> (f64, Vec<String>) {
    let chars_at = |font: f64| (w / (char_w * font)).floor() as usize;
    let lines_at = |font: f64| wrap(text, chars_at(font));
    // Above the smallest font a word is never cut ("fli" / "p f"): a smaller font is tried.
    let longest_word = text.split_whitespace().map(|t| t.chars().count()).max();
    let mut font = max;
    while font > min {
        let lines = lines_at(font);
        let whole = longest_word.unwrap_or(0) <= chars_at(font);
        if whole && lines.len() as f64 * line_h * font <= h {
            return (font, lines);
        }
        font -= step;
    }
    let mut lines = lines_at(min);
    let keep = ((h / (line_h * min)).floor() as usize).max(1);
    if lines.len() > keep {
        lines.truncate(keep);
        let max_chars = (w / (char_w * min)).floor() as usize;
        let last = &mut lines[keep - 1];
        let cut: String = last.chars().take(max_chars.saturating_sub(3)).collect();
        *last = format!("{cut}...");
    }
    (min, lines)
}

/// The title's font: its size when it fits the label's width on one line, else smaller.
fn fit_title(text: &str, w: f64, max: f64, min: f64, char_w: f64) -> f64 {
    let n = text.chars().count().max(1) as f64;
    (w / (n * char_w)).min(max).max(min)
}

/// A `textLength` that squeezes `text` into `w` when its estimated width (`char_w` a glyph)
/// runs over; nothing when it fits, so that text is never stretched.
fn held_to(text: &str, char_w: f64, w: f64) -> String {
    if text.chars().count() as f64 * char_w > w {
        format!(r#" textLength="{w:.2}" lengthAdjust="spacingAndGlyphs""#)
    } else {
        String::new()
    }
}

/// One SVG document per page, in millimetres.
pub fn sheet_svg(items: &[SheetItem], l: &SheetLayout) -> Result<Vec<String>, SheetError> {
    let places = layout(items, l)?;
    let pages = places.iter().map(|p| p.0).max().unwrap_or(0) + 1;
    let mut out = Vec::with_capacity(pages);
    for page in 0..pages {
        let mut s = String::new();
        let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
        let _ = writeln!(
            s,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}mm" height="{h}mm" viewBox="0 0 {w} {h}">"#,
            w = l.page_w_mm,
            h = l.page_h_mm
        );
        let _ = writeln!(
            s,
            r##"<rect x="0" y="0" width="{}" height="{}" fill="#fff"/>"##,
            l.page_w_mm, l.page_h_mm
        );
        for (item, &(_, x, y)) in items.iter().zip(&places).filter(|(_, p)| p.0 == page) {
            let g = &item.grid;
            let cell = l.marker_mm / (g.cols() as f64 + 2.0);
            let mut d = String::new();
            for row in 0..g.rows() as i64 + 2 {
                for col in 0..g.cols() as i64 + 2 {
                    if layout_cell(g, 0, col, row) == Some(false) {
                        let _ = write!(
                            d,
                            "M{:.4} {:.4}h{cell:.4}v{cell:.4}h-{cell:.4}z",
                            x + col as f64 * cell,
                            y + row as f64 * cell
                        );
                    }
                }
            }
            let _ = writeln!(
                s,
                r##"<path fill="#000" shape-rendering="crispEdges" d="{d}"/>"##
            );
            let ty = y + l.marker_h_mm(g) + l.gap_mm(g);
            // Sans-serif glyphs average about 0.55 em, bold 0.6: sized by that, and held to the
            // label's width by textLength when a font runs wider.
            let w = label_w_mm(l, g);
            let title_font = fit_title(&item.title, w, 5.0, 2.0, 0.62);
            let _ = writeln!(
                s,
                r##"<text x="{x:.3}" y="{:.3}" font-family="sans-serif" font-size="{title_font:.2}" font-weight="bold"{}>{}</text>"##,
                ty + title_font + 1.0,
                held_to(&item.title, 0.62 * title_font, w),
                escape(&item.title)
            );
            let cap_top = ty + 7.0;
            let (font, lines) = fit_text(
                &item.caption,
                w,
                l.label_mm - 7.0,
                (3.5, 1.5, 0.25),
                (0.58, 1.2),
            );
            for (k, line) in lines.iter().enumerate() {
                let _ = writeln!(
                    s,
                    r##"<text x="{x:.3}" y="{:.3}" font-family="sans-serif" font-size="{font:.2}"{}>{}</text>"##,
                    cap_top + font * (1.2 * k as f64 + 0.95),
                    held_to(line, 0.58 * font, w),
                    escape(line)
                );
            }
        }
        s.push_str("</svg>\n");
        out.push(s);
    }
    Ok(out)
}

/// One line of a PNG label: `text` in the 8×8 font at `scale` pixels a font pixel, its top-left
/// corner at `(x, y)` pixels.
#[derive(Debug, Clone, PartialEq)]
struct TextRun {
    x: i64,
    y: i64,
    scale: u32,
    text: String,
}

impl TextRun {
    /// The pixels it covers: `(left, top, right, bottom)`, right and bottom excluded.
    #[cfg(test)]
    fn bounds(&self) -> (i64, i64, i64, i64) {
        let s = self.scale as i64;
        let w = 8 * s * self.text.chars().count() as i64;
        (self.x, self.y, self.x + w, self.y + 8 * s)
    }
}

/// A name broken into lines of at most `max_chars`, after '-', '_' or ' ' where it can be and
/// cut where it cannot.
fn wrap_name(name: &str, max_chars: usize) -> Vec<String> {
    let max = max_chars.max(1);
    let mut pieces: Vec<String> = vec![String::new()];
    for c in name.chars() {
        if let Some(p) = pieces.last_mut() {
            p.push(c);
        }
        if matches!(c, '-' | '_' | ' ') {
            pieces.push(String::new());
        }
    }
    // Lengths without the trailing break character, which may end a line unseen.
    let len = |s: &str| s.trim_end().chars().count();
    let mut lines: Vec<String> = Vec::new();
    let mut cur = String::new();
    for piece in pieces.iter().filter(|p| !p.is_empty()) {
        if !cur.is_empty() && cur.chars().count() + len(piece) > max {
            lines.push(std::mem::take(&mut cur).trim_end().to_string());
        }
        cur.push_str(piece);
        while len(&cur) > max {
            let head: String = cur.chars().take(max).collect();
            cur = cur.chars().skip(max).collect();
            lines.push(head);
        }
    }
    if !cur.trim_end().is_empty() {
        lines.push(cur.trim_end().to_string());
    }
    lines
}

/// The lines of a marker's PNG label, the marker's left edge at `x_mm` and the label band
/// (`label_mm` tall) from `ty_mm`. Title above caption, both within the label's width: the
/// title as large as fits on one line, else wrapped in the smallest font; the caption no larger
/// than the title, below it. Whatever does not fit the band is left out (and a width without
/// room for one character gets no label), so labels never run into a neighbour or each other.
/// `limit` caps the title's and the caption's scales (so that a sheet can use one size for all);
/// returns the lines and the two scales used.
fn png_label(
    item: &SheetItem,
    l: &SheetLayout,
    dpi: f64,
    (x_mm, ty_mm): (f64, f64),
    limit: (f64, f64),
) -> (Vec<TextRun>, f64, f64) {
    let px = |mm: f64| mm * dpi / 25.4;
    let g = &item.grid;
    let w = px(label_w_mm(l, g));
    let x = px(x_mm) as i64;
    let (top, bottom) = (px(ty_mm), px(ty_mm + l.label_mm));
    let cols = (w / 8.0).floor() as usize;
    if cols == 0 {
        return (Vec::new(), 1.0, 1.0);
    }
    // The bitmap font in whole pixels per font pixel: a glyph is 8 of them wide, a line 9 tall.
    let mut runs = Vec::new();
    let title_max = (px(4.5) / 8.0).round().min(limit.0).max(1.0);
    let n = item.title.chars().count().max(1) as f64;
    let one_line = (w / (8.0 * n)).floor().min(title_max);
    let (big, title_lines) = if one_line >= 1.0 {
        (one_line, vec![item.title.clone()])
    } else {
        (1.0, wrap_name(&item.title, cols))
    };
    // From 2 mm into the band, or higher when the band is too short to hold the title there.
    let title_h = 9.0 * big * title_lines.len() as f64 - big;
    let mut y = (top + px(2.0)).min(bottom - title_h).max(top);
    for line in title_lines {
        if y + 8.0 * big > bottom {
            break;
        }
        runs.push(TextRun {
            x,
            y: y as i64,
            scale: big as u32,
            text: line,
        });
        y += 9.0 * big;
    }
    // The caption from 7.5 mm into the band, and a line's gap below the title.
    let cap_top = px(ty_mm + 7.5).max(y).ceil();
    let room = bottom - cap_top;
    if room < 8.0 || item.caption.is_empty() {
        return (runs, big, big);
    }
    let small_max = (px(3.0) / 8.0).round().min(limit.1).clamp(1.0, big);
    let (small, lines) = fit_text(&item.caption, w, room, (small_max, 1.0, 1.0), (8.0, 9.0));
    for (k, line) in lines.into_iter().enumerate() {
        let ly = cap_top + k as f64 * 9.0 * small;
        if ly + 8.0 * small > bottom {
            break;
        }
        runs.push(TextRun {
            x,
            y: ly as i64,
            scale: small as u32,
            text: line,
        });
    }
    (runs, big, small)
}

/// One grayscale image per page at `dpi`, labels in an 8×8 bitmap font.
pub fn sheet_png(
    items: &[SheetItem],
    l: &SheetLayout,
    dpi: f64,
) -> Result<Vec<GrayImage>, SheetError> {
    let places = layout(items, l)?;
    let pages = places.iter().map(|p| p.0).max().unwrap_or(0) + 1;
    let px = |mm: f64| mm * dpi / 25.4;
    let (w, h) = (
        px(l.page_w_mm).round() as u32,
        px(l.page_h_mm).round() as u32,
    );
    // One title size and one caption size for the whole sheet, the largest that every label
    // fits: labels of mixed sizes read as mixed importance.
    let limit = items
        .iter()
        .zip(&places)
        .map(|(item, &(_, x, y))| {
            let ty = y + l.marker_h_mm(&item.grid) + l.gap_mm(&item.grid);
            let (_, big, small) = png_label(item, l, dpi, (x, ty), (f64::MAX, f64::MAX));
            (big, small)
        })
        .fold((f64::MAX, f64::MAX), |a, b| (a.0.min(b.0), a.1.min(b.1)));
    let mut out = Vec::with_capacity(pages);
    for page in 0..pages {
        let mut img = GrayImage::from_pixel(w, h, Luma([255]));
        for (item, &(_, x, y)) in items.iter().zip(&places).filter(|(_, p)| p.0 == page) {
            let g = &item.grid;
            let cell = l.marker_mm / (g.cols() as f64 + 2.0);
            let (x0, y0) = (px(x), px(y));
            let (mw, mh) = (px(l.marker_mm), px(l.marker_h_mm(g)));
            for yy in y0.floor() as u32..(y0 + mh).ceil().min(h as f64) as u32 {
                for xx in x0.floor() as u32..(x0 + mw).ceil().min(w as f64) as u32 {
                    // The cell under this pixel's centre.
                    let col = ((xx as f64 + 0.5 - x0) / px(cell)).floor() as i64;
                    let row = ((yy as f64 + 0.5 - y0) / px(cell)).floor() as i64;
                    if layout_cell(g, 0, col, row) == Some(false) {
                        img.put_pixel(xx, yy, Luma([0]));
                    }
                }
            }
            let ty = y + l.marker_h_mm(g) + l.gap_mm(g);
            for run in png_label(item, l, dpi, (x, ty), limit).0 {
                draw_text(&mut img, run.x, run.y, run.scale, &run.text);
            }
        }
        out.push(img);
    }
    Ok(out)
}

/// Draws ASCII text with the public-domain 8×8 font, each font pixel `scale` pixels square;
/// characters outside the font become '?'. Clipped at the image edges.
pub fn draw_text(img: &mut GrayImage, x: i64, y: i64, scale: u32, text: &str) {
    use font8x8::UnicodeFonts;
    let s = scale.max(1) as i64;
    for (i, ch) in text.chars().enumerate() {
        let glyph = font8x8::BASIC_FONTS
            .get(ch)
            .or_else(|| font8x8::BASIC_FONTS.get('?'))
            .unwrap_or([0; 8]);
        for (gy, bits) in glyph.iter().enumerate() {
            for gx in 0..8 {
                if bits & (1 << gx) == 0 {
                    continue;
                }
                for dy in 0..s {
                    for dx in 0..s {
                        let px = x + (i as i64 * 8 + gx) * s + dx;
                        let py = y + gy as i64 * s + dy;
                        if px >= 0
                            && py >= 0
                            && (px as u32) < img.width()
                            && (py as u32) < img.height()
                        {
                            img.put_pixel(px as u32, py as u32, Luma([0]));
                        }
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::GridSize;

    fn items(n: usize) -> Vec<SheetItem> {
        (0..n)
            .map(|i| {
                let bits = (0..100).map(|k| (k * (i + 3)) % 7 < 3).collect();
                SheetItem {
                    grid: BitGrid::new(GridSize::DEFAULT, bits).unwrap(),
                    title: format!("p{i}"),
                    caption: "takeoff".into(),
                }
            })
            .collect()
    }

    #[test]
    fn markers_keep_their_quiet_zone_and_stay_on_the_page() {
        for marker_mm in [30.0, 60.0, 90.0, 150.0] {
            let l = SheetLayout::a4(marker_mm);
            let its = items(10);
            let places = layout(&its, &l).unwrap();
            let gap = l.gap_mm(&its[0].grid);
            for (i, a) in places.iter().enumerate() {
                assert!(
                    a.1 >= l.margin_mm - 1e-9
                        && a.1 + marker_mm <= l.page_w_mm - l.margin_mm + 1e-9
                );
                assert!(
                    a.2 >= l.margin_mm - 1e-9
                        && a.2 + marker_mm + l.label_mm <= l.page_h_mm - l.margin_mm + 1e-9
                );
                for b in &places[..i] {
                    if a.0 != b.0 {
                        continue;
                    }
                    let apart_x = (a.1 - b.1).abs() >= marker_mm + gap - 1e-9;
                    let apart_y = (a.2 - b.2).abs() >= marker_mm + 2.0 * gap + l.label_mm - 1e-9;
                    assert!(apart_x || apart_y, "{marker_mm} mm: {a:?} overlaps {b:?}");
                }
            }
        }
        assert_eq!(
            layout(&items(10), &SheetLayout::a4(150.0)).unwrap()[9].0,
            9,
            "one per page"
        );
    }

    #[test]
    fn too_big_and_empty_are_errors() {
        assert!(matches!(
            layout(&items(1), &SheetLayout::a4(260.0)),
            Err(SheetError::TooBig { .. })
        ));
        assert_eq!(layout(&[], &SheetLayout::a4(50.0)), Err(SheetError::Empty));
    }

    #[test]
    fn png_page_reads_back_as_the_marker() {
        let its = items(1);
        let l = SheetLayout::a4(120.0);
        let pages = sheet_png(&its, &l, 100.0).unwrap();
        assert_eq!(pages.len(), 1);
        let img = &pages[0];
        let (_, x, y) = layout(&its, &l).unwrap()[0];
        let cell = 120.0 / 12.0;
        let at = |c: f64, r: f64| {
            let p = |mm: f64| (mm * 100.0 / 25.4) as u32;
            img.get_pixel(p(x + (c + 0.5) * cell), p(y + (r + 0.5) * cell))
                .0[0]
        };
        for r in 0..10 {
            for c in 0..10 {
                let want = if its[0].grid.get(r, c) { 255 } else { 0 };
                assert_eq!(at(c as f64 + 1.0, r as f64 + 1.0), want, "cell ({r}, {c})");
            }
        }
        assert_eq!(at(0.0, 0.0), 0, "border is black");
        // The quiet zone below the marker is blank; the label follows it.
        let quiet_top = (y + 120.0) * 100.0 / 25.4 + 1.0;
        let quiet_end = (y + 120.0 + 2.0 * cell) * 100.0 / 25.4 - 1.0;
        let stray = (quiet_top as u32..quiet_end as u32)
            .flat_map(|yy| (0..img.width()).map(move |xx| (xx, yy)))
            .filter(|&(xx, yy)| img.get_pixel(xx, yy).0[0] == 0)
            .count();
        assert_eq!(stray, 0, "ink in the quiet zone");
        let below = (y + 120.0 + 2.0 * cell + 2.0) * 100.0 / 25.4;
        let ink = (below as u32..(below + 30.0) as u32)
            .flat_map(|yy| (0..img.width()).map(move |xx| (xx, yy)))
            .filter(|&(xx, yy)| img.get_pixel(xx, yy).0[0] == 0)
            .count();
        assert!(ink > 20, "label ink: {ink}");
    }

    #[test]
    fn png_labels_stay_in_their_marker_column_at_small_sizes() {
        let mut checked = 0;
        for (marker_mm, dpi) in [
            (5.0, 150.0),
            (10.0, 150.0),
            (20.0, 72.0),
            (40.0, 72.0),
            (40.0, 150.0),
            (30.0, 100.0),
            (60.0, 300.0),
        ] {
            let mut its = items(10);
            for (i, it) in its.iter_mut().enumerate() {
                it.title = format!("go-around-{i}");
                it.caption = "left 30, forward 60, right 30, flip f, land".into();
            }
            let l = SheetLayout::a4(marker_mm);
            let page = &sheet_png(&its, &l, dpi).unwrap()[0];
            let px = |mm: f64| (mm * dpi / 25.4) as i64;
            let g = &its[0].grid;
            for &(_, x, y) in layout(&its, &l).unwrap().iter().filter(|p| p.0 == 0) {
                let ty = y + l.marker_h_mm(g) + l.gap_mm(g);
                // In the label's band, from the label's start to the next marker's column:
                // ink only within the label's width (the caption wrapped or shrunk to it).
                let (x0, x1) = (px(x), px(x + label_w_mm(&l, g)) + 1);
                let next = px(x + l.marker_mm + l.gap_mm(g)).min(page.width() as i64);
                let (mut inside, mut outside) = (0, 0);
                for yy in px(ty)..px(ty + l.label_mm) {
                    for xx in x0..next {
                        if page.get_pixel(xx as u32, yy as u32).0[0] == 0 {
                            if xx <= x1 {
                                inside += 1;
                            } else {
                                outside += 1;
                            }
                        }
                    }
                }
                assert!(inside > 0, "{marker_mm} mm at {dpi} dpi: no label");
                assert_eq!(outside, 0, "{marker_mm} mm at {dpi} dpi: label spills over");
                checked += 1;
            }
        }
        assert!(checked >= 7 * 8, "{checked}");
    }

    #[test]
    fn png_labels_fit_their_place_down_to_the_smallest_sheets() {
        // The default mission's names and commands, on sheets down to 5 mm markers at 30 dpi:
        // every line within the label's width and band, no two lines on one another.
        let names = [
            "takeoff",
            "forward",
            "go-over",
            "turn",
            "go-around",
            "flip",
            "land",
        ];
        let caps = [
            "takeoff",
            "forward 60",
            "up 30, forward 60, down 30",
            "cw 180",
            "left 30, forward 60, right 30",
            "flip f",
            "land",
        ];
        let mut its = items(names.len());
        for (it, (n, c)) in its.iter_mut().zip(names.iter().zip(caps)) {
            it.title = n.to_string();
            it.caption = c.to_string();
        }
        let (mut runs_checked, mut labelled) = (0, 0);
        for (marker_mm, dpi) in [
            (5.0, 30.0),
            (5.0, 72.0),
            (5.0, 150.0),
            (10.0, 150.0),
            (20.0, 72.0),
            (20.0, 300.0),
            (150.0, 150.0),
        ] {
            let l = SheetLayout::a4(marker_mm);
            let px = |mm: f64| mm * dpi / 25.4;
            for (it, &(_, x, y)) in its.iter().zip(&layout(&its, &l).unwrap()) {
                let g = &it.grid;
                let ty = y + l.marker_h_mm(g) + l.gap_mm(g);
                let (runs, _, _) = png_label(it, &l, dpi, (x, ty), (f64::MAX, f64::MAX));
                let (left, right) = (px(x) as i64, px(x) as i64 + px(label_w_mm(&l, g)) as i64);
                let (top, bottom) = (px(ty) as i64, px(ty + l.label_mm).ceil() as i64);
                for (k, r) in runs.iter().enumerate() {
                    let (x0, y0, x1, y1) = r.bounds();
                    assert!(
                        x0 >= left && x1 <= right + 1 && y0 >= top && y1 <= bottom,
                        "{marker_mm} mm at {dpi} dpi, {:?}: {r:?} outside {left}..{right} × {top}..{bottom}",
                        it.title
                    );
                    for o in &runs[k + 1..] {
                        let (a0, b0, a1, b1) = o.bounds();
                        assert!(
                            a1 <= x0 || x1 <= a0 || b1 <= y0 || y1 <= b0,
                            "{marker_mm} mm at {dpi} dpi: {r:?} and {o:?} overlap"
                        );
                    }
                    runs_checked += 1;
                }
                // The caption is never larger than the title.
                if let Some(first) = runs.first() {
                    assert!(runs.iter().all(|r| r.scale <= first.scale), "{runs:?}");
                    labelled += 1;
                }
            }
        }
        // 5 mm at 30 dpi is 6 px a label: no room for a glyph, so no label; all others have one.
        assert_eq!(labelled, 6 * names.len());
        assert!(runs_checked > 6 * names.len() * 2, "{runs_checked}");
        // A 40 mm label holds "go-around" on one line; a 5 mm one at 150 dpi breaks it after
        // the '-', and cuts only what is longer than a line.
        assert_eq!(wrap_name("go-around", 4), ["go-", "arou", "nd"]);
        assert_eq!(wrap_name("go-around", 9), ["go-around"]);
        assert_eq!(wrap_name("spare 3", 5), ["spare", "3"]);
    }

    #[test]
    fn long_captions_wrap_at_commands_and_shrink_to_fit() {
        let lines = wrap("up 30, forward 60, down 30", 18);
        assert_eq!(lines, ["up 30, forward 60,", "down 30"]);
        assert_eq!(wrap("takeoff", 3), ["tak", "eof", "f"]);
        let (font, lines) = fit_text("a, b, c, d, e, f", 10.0, 4.0, (2.0, 1.0, 0.5), (1.0, 1.0));
        assert!(lines.len() as f64 * font <= 4.0, "{font} {lines:?}");
        let (font, lines) = fit_text(&"word ".repeat(40), 10.0, 2.0, (2.0, 1.0, 0.5), (1.0, 1.0));
        assert_eq!((font, lines.len()), (1.0, 2));
        assert!(lines[1].ends_with("..."), "{lines:?}");
    }

    #[test]
    fn svg_pages_hold_every_marker_and_escape_labels() {
        let mut its = items(5);
        its[0].caption = "up 30, forward 60 <&>".into();
        let pages = sheet_svg(&its, &SheetLayout::a4(80.0)).unwrap();
        let all: String = pages.concat();
        for i in 0..5 {
            assert!(all.contains(&format!(">p{i}</text>")));
        }
        assert!(all.contains("&lt;&amp;&gt;"));
        assert!(pages
            .iter()
            .all(|p| p.starts_with("<?xml") && p.trim_end().ends_with("</svg>")));
    }
}
