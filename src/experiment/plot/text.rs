//! Text measured the way it is drawn, on both of the chart backends.
//!
//! plotters lays text out with its built-in "naive" font metrics (0.7 em a byte), whatever the
//! backend draws. The PNG's 8×8 bitmap font is wider than that and a viewer's sans-serif can be
//! too, so boxes sized by those metrics (the legend's) spill. [`TextBackend`] answers
//! `estimate_text_size` with the width the text will really take: exactly, for the bitmap font;
//! from DejaVu Sans's advance widths (the widest of the common sans-serifs) for SVG.

use plotters::prelude::DrawingBackend;
use plotters::style::text_anchor::{HPos, VPos};
use plotters::style::FontTransform;
use plotters_backend::{
    BackendColor, BackendCoord, BackendStyle, BackendTextStyle, DrawingErrorKind,
};

/// How a [`TextBackend`] draws its text.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Face {
    /// The 8×8 bitmap font, drawn pixel by pixel (PNG: no font rasteriser needed).
    Pixel,
    /// Left to the backend (SVG: the viewer's sans-serif), measured as DejaVu Sans.
    Sans,
}

/// Wraps a plotters backend so that text is measured as it is drawn; everything but text is
/// forwarded unchanged.
pub struct TextBackend<DB> {
    inner: DB,
    face: Face,
}

impl<DB> TextBackend<DB> {
    /// For pixel backends: text drawn with the 8×8 bitmap font, scaled by a whole number to the
    /// requested size (crisp, and needing no font rasteriser).
    pub fn pixel_font(inner: DB) -> Self {
        TextBackend {
            inner,
            face: Face::Pixel,
        }
    }

    /// For SVG: text drawn by the viewer in its sans-serif, measured as DejaVu Sans, so that a
    /// box sized by it holds the text in DejaVu and in the narrower Arial or Helvetica.
    pub fn sans(inner: DB) -> Self {
        TextBackend {
            inner,
            face: Face::Sans,
        }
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

/// DejaVu Sans's advance widths of ASCII 32 (space) to 126 (`~`), in thousandths of an em.
const DEJAVU_SANS: [u16; 95] = [
    318, 401, 460, 838, 636, 950, 780, 275, 390, 390, 500, 838, 318, 361, 318, 337, 636, 636, 636,
    636, 636, 636, 636, 636, 636, 636, 337, 337, 838, 838, 838, 531, 1000, 684, 686, 698, 770, 632,
    575, 775, 752, 295, 295, 656, 557, 863, 748, 787, 603, 787, 695, 635, 611, 732, 684, 989, 685,
    611, 685, 390, 337, 390, 838, 500, 500, 613, 635, 550, 635, 615, 352, 635, 634, 278, 278, 579,
    278, 974, 634, 612, 635, 635, 411, 521, 392, 634, 592, 818, 592, 592, 525, 636, 337, 636, 838,
];

/// The width in pixels of `text` in DejaVu Sans at `em` pixels; characters beyond ASCII
/// count a full em (none of DejaVu's common symbols, ± σ ° − …, is wider).
pub(crate) fn sans_width(text: &str, em: f64) -> f64 {
    let milli: u32 = text
        .chars()
        .map(|c| match c as u32 {
            32..=126 => DEJAVU_SANS[c as usize - 32] as u32,
            _ => 1000,
        })
        .sum();
    milli as f64 * em / 1000.0
}

/// The em of plotters' SVG text of `size`: plotters-svg writes `font-size` as size / 1.24.
fn svg_em(size: f64) -> f64 {
    if size.is_finite() && size > 0.0 {
        size / 1.24
    } else {
        0.0
    }
}

impl<DB: DrawingBackend> TextBackend<DB> {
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

    fn draw_pixel_text<TStyle: BackendTextStyle>(
        &mut self,
        text: &str,
        style: &TStyle,
        pos: BackendCoord,
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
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
}

impl<DB: DrawingBackend> DrawingBackend for TextBackend<DB> {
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
        match self.face {
            Face::Pixel => self.draw_pixel_text(text, style, pos),
            Face::Sans => self.inner.draw_text(text, style, pos),
        }
    }

    fn estimate_text_size<TStyle: BackendTextStyle>(
        &self,
        text: &str,
        style: &TStyle,
    ) -> Result<(u32, u32), DrawingErrorKind<Self::ErrorType>> {
        match self.face {
            Face::Pixel => {
                let s = self.fitted_scale(text, style) as u32;
                Ok((8 * s * text.chars().count() as u32, 8 * s))
            }
            Face::Sans => {
                let em = svg_em(style.size());
                Ok((sans_width(text, em).ceil() as u32, em.ceil() as u32))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sans_widths_follow_dejavu_and_bound_wide_symbols() {
        // 'W' and 'm' are DejaVu's widest letters, 'i' and 'l' its narrowest.
        assert_eq!(sans_width("W", 1000.0), 989.0);
        assert_eq!(sans_width("il", 1000.0), 556.0);
        // Digits share one width (tabular), so tick labels of equal length measure the same.
        assert_eq!(sans_width("0123456789", 10.0), 63.6);
        // Beyond ASCII: a full em a character, not plotters' two bytes × 0.7 em.
        assert_eq!(sans_width("±σ", 12.0), 24.0);
        // plotters' naive estimate (0.7 em of size / 1.24² a byte) is under DejaVu for wide text.
        let naive = |t: &str, size: f64| t.len() as f64 * 0.7 * size / 1.24 / 1.24;
        let text = "WWW mmm: Mm";
        assert!(sans_width(text, svg_em(12.0)) > naive(text, 12.0));
        assert_eq!(svg_em(f64::NAN), 0.0);
    }
}
