//! Flat marker images and printable SVG: a 1-cell black border around the data cells, inside a white
//! quiet zone.
//!
//! Layout, in cells, of a marker with an `R×C` data grid and `q` quiet cells:
//! `(C + 2 + 2q) × (R + 2 + 2q)` cells in all; the black border is the ring of cells just inside the
//! quiet zone; data cell `(r, c)` sits at cell `(q + 1 + c, q + 1 + r)` from the top-left. The
//! "marker side" used everywhere else (scene sizes, printed size, ground-truth corners) is the OUTER
//! edge of the black border, `C + 2` cells wide, quiet zone excluded.

use std::fmt::Write as _;

use image::{GrayImage, Luma};

use crate::grid::BitGrid;

/// Luma of a black cell in flat marker images.
pub const BLACK: u8 = 0;
/// Luma of a white cell and of the quiet zone in flat marker images.
pub const WHITE: u8 = 255;

/// Cells across (columns) and down (rows) of the whole marker including border and quiet zone.
pub fn layout_cells(grid: &BitGrid, quiet_cells: u32) -> (u32, u32) {
    let q = 2 * quiet_cells;
    (grid.cols() as u32 + 2 + q, grid.rows() as u32 + 2 + q)
}

/// The colour of layout cell `(col, row)` (quiet zone and border included; see the module docs):
/// `Some(true)` white, `Some(false)` black, `None` outside the marker.
///
/// The one definition of the marker's look: the flat image, the SVG and the scene renderer all
/// read it, so they cannot disagree.
pub fn layout_cell(grid: &BitGrid, quiet_cells: u32, col: i64, row: i64) -> Option<bool> {
    let (w, h) = layout_cells(grid, quiet_cells);
    let (w, h, q) = (w as i64, h as i64, quiet_cells as i64);
    if col < 0 || row < 0 || col >= w || row >= h {
        return None;
    }
    // Position relative to the border's top-left cell.
    let (bc, br) = (col - q, row - q);
    let (bw, bh) = (grid.cols() as i64 + 2, grid.rows() as i64 + 2);
    if bc < 0 || br < 0 || bc >= bw || br >= bh {
        return Some(true); // quiet zone
    }
    if bc == 0 || br == 0 || bc == bw - 1 || br == bh - 1 {
        return Some(false); // border
    }
    Some(grid.get((br - 1) as usize, (bc - 1) as usize))
}

/// A marker as an image with exact cells: every cell is `px_per_cell` pixels square, black
/// [`BLACK`] or white [`WHITE`], no anti-aliasing. `quiet_cells` may be 0.
///
/// `px_per_cell` of 0 is treated as 1 (an empty image would be useless to every caller).
pub fn marker_image(grid: &BitGrid, px_per_cell: u32, quiet_cells: u32) -> GrayImage {
    let ppc = px_per_cell.max(1);
    let (w, h) = layout_cells(grid, quiet_cells);
    GrayImage::from_fn(w * ppc, h * ppc, |x, y| {
        let white = layout_cell(grid, quiet_cells, (x / ppc) as i64, (y / ppc) as i64)
            .expect("pixel inside the layout");
        Luma([if white { WHITE } else { BLACK }])
    })
}

/// A printable SVG of the marker, in millimetres. `size_mm` is the outer edge of the black border
/// (the width, for a non-square grid); the quiet zone adds `quiet_cells` cells on every side.
///
/// The drawing is a white page with one black path made of whole-cell rectangles, so it prints
/// sharp at any size. Adjacent black cells in a row are merged to keep the file small.
pub fn marker_svg(grid: &BitGrid, size_mm: f64, quiet_cells: u32) -> String {
    let cell = size_mm / (grid.cols() as f64 + 2.0);
    let (w, h) = layout_cells(grid, quiet_cells);
    let (wmm, hmm) = (w as f64 * cell, h as f64 * cell);
    let mut s = String::new();
    let _ = writeln!(s, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{wmm:.4}mm" height="{hmm:.4}mm" viewBox="0 0 {w} {h}" shape-rendering="crispEdges">"#
    );
    let _ = writeln!(
        s,
        "<title>hopdrone marker {}x{} bits {}; border {size_mm:.3} mm; one unit = one cell = {cell:.4} mm</title>",
        grid.rows(),
        grid.cols(),
        grid.to_bit_string()
    );
    let _ = writeln!(
        s,
        r##"<rect x="0" y="0" width="{w}" height="{h}" fill="#fff"/>"##
    );
    let mut d = String::new();
    for row in 0..h as i64 {
        let mut col = 0i64;
        while col < w as i64 {
            if layout_cell(grid, quiet_cells, col, row) == Some(false) {
                let start = col;
                while col < w as i64 && layout_cell(grid, quiet_cells, col, row) == Some(false) {
                    col += 1;
                }
                let _ = write!(d, "M{start} {row}h{}v1h-{}z", col - start, col - start);
            } else {
                col += 1;
            }
        }
    }
    let _ = writeln!(s, r##"<path fill="#000" d="{d}"/>"##);
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::GridSize;

    fn sample() -> BitGrid {
        let size = GridSize::new(4, 6).unwrap();
        let bits = (0..24).map(|i| (i * 5 + i / 4) % 3 == 0).collect();
        BitGrid::new(size, bits).unwrap()
    }

    #[test]
    fn image_has_exact_cells_border_and_quiet_zone() {
        let g = sample();
        let (ppc, q) = (7, 2);
        let img = marker_image(&g, ppc, q);
        assert_eq!(img.dimensions(), ((6 + 2 + 4) * ppc, (4 + 2 + 4) * ppc));
        for y in 0..img.height() {
            for x in 0..img.width() {
                let (c, r) = ((x / ppc) as i64 - q as i64, (y / ppc) as i64 - q as i64);
                let expected = if c < 0 || r < 0 || c > 7 || r > 5 {
                    WHITE
                } else if c == 0 || r == 0 || c == 7 || r == 5 {
                    BLACK
                } else if g.get(r as usize - 1, c as usize - 1) {
                    WHITE
                } else {
                    BLACK
                };
                assert_eq!(img.get_pixel(x, y)[0], expected, "pixel ({x}, {y})");
            }
        }
    }

    #[test]
    fn zero_quiet_zone_starts_with_the_border() {
        let g = sample();
        let img = marker_image(&g, 3, 0);
        assert_eq!(img.dimensions(), (24, 18));
        assert_eq!(img.get_pixel(0, 0)[0], BLACK);
        assert_eq!(img.get_pixel(23, 17)[0], BLACK);
        // Data cell (0, 0) at pixels 3..6.
        let want = if g.get(0, 0) { WHITE } else { BLACK };
        assert_eq!(img.get_pixel(4, 4)[0], want);
    }

    #[test]
    fn svg_has_physical_size_and_one_rect_per_black_run() {
        let g = sample();
        let svg = marker_svg(&g, 80.0, 1);
        // 8 border cells = 80 mm, so one cell is 10 mm; 10×8 cells with the quiet zone.
        assert!(
            svg.contains(r#"width="100.0000mm" height="80.0000mm""#),
            "{svg}"
        );
        assert!(svg.contains(r#"viewBox="0 0 10 8""#));
        // Count black cells drawn: sum of run lengths.
        let d = svg.split(" d=\"").nth(1).unwrap();
        let drawn: i64 = d
            .split('h')
            .skip(1)
            .step_by(2)
            .map(|t| t.split('v').next().unwrap().parse::<i64>().unwrap())
            .sum();
        let img = marker_image(&g, 1, 1);
        let black = img.pixels().filter(|p| p[0] == BLACK).count() as i64;
        assert_eq!(drawn, black);
    }
}

/// A printable raster marker: the image and the resolution at which it prints at its true size.
#[derive(Debug, Clone)]
pub struct PrintableMarker {
    /// The marker, border included, one pixel per dot.
    pub image: GrayImage,
    /// Pixels per cell, a whole number so that every cell edge falls on a pixel edge.
    pub px_per_cell: u32,
    /// Pixels per metre that make the border exactly the requested size on paper.
    pub pixels_per_metre: u32,
}

impl PrintableMarker {
    /// The resolution actually used, in dots per inch.
    pub fn dpi(&self) -> f64 {
        self.pixels_per_metre as f64 * 0.0254
    }
}

/// Why a printable marker cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PrintError {
    /// A size that is not a positive number of millimetres.
    #[error("marker size must be a positive number of millimetres (got {0})")]
    BadSize(f64),
    /// A resolution that is not a positive number of dots per inch.
    #[error("resolution must be a positive number of dots per inch (got {0})")]
    BadDpi(f64),
    /// Less than one pixel per cell at this size and resolution.
    #[error("at {dpi} dpi a {size_mm} mm marker has less than one pixel per cell: raise --dpi or --size-mm")]
    TooSmall {
        /// The size asked for.
        size_mm: f64,
        /// The resolution asked for.
        dpi: f64,
    },
    /// An image too large to write.
    #[error("a {side} px image is too large to write (limit {limit} px a side): lower --dpi or --size-mm")]
    TooLarge {
        /// Its side, pixels.
        side: u64,
        /// The largest side written.
        limit: u64,
    },
}

/// Largest raster side we agree to allocate (a 1 m marker at 600 dpi is 23 622 px).
pub const MAX_PRINT_SIDE_PX: u64 = 30_000;

/// A marker image whose border is `size_mm` wide when printed at about `dpi`.
///
/// Cells stay whole pixels (so the print has no resampling seams): the pixels per cell are
/// `round(size_mm / 25.4 · dpi / (cols + 2))`, and the resolution recorded in the file is adjusted
/// from `dpi` to make the printed border exactly `size_mm` (for 150 mm at 300 dpi: 148 px per
/// cell, 300.7 dpi).
pub fn printable_marker(
    grid: &BitGrid,
    size_mm: f64,
    dpi: f64,
    quiet_cells: u32,
) -> Result<PrintableMarker, PrintError> {
    if !(size_mm.is_finite() && size_mm > 0.0) {
        return Err(PrintError::BadSize(size_mm));
    }
    if !(dpi.is_finite() && dpi > 0.0) {
        return Err(PrintError::BadDpi(dpi));
    }
    let border_cells = grid.cols() as f64 + 2.0;
    let ppc = (size_mm / 25.4 * dpi / border_cells).round();
    if ppc < 1.0 {
        return Err(PrintError::TooSmall { size_mm, dpi });
    }
    let (w, h) = layout_cells(grid, quiet_cells);
    let side = (w.max(h) as f64 * ppc) as u64;
    if side > MAX_PRINT_SIDE_PX {
        return Err(PrintError::TooLarge {
            side,
            limit: MAX_PRINT_SIDE_PX,
        });
    }
    let ppc = ppc as u32;
    let pixels_per_metre = (ppc as f64 * border_cells / (size_mm / 1000.0)).round() as u32;
    Ok(PrintableMarker {
        image: marker_image(grid, ppc, quiet_cells),
        px_per_cell: ppc,
        pixels_per_metre,
    })
}

/// Encodes a grayscale image as PNG with a `pHYs` chunk (pixels per metre), so printing at
/// "actual size" gives the intended physical size. The `image` crate's encoder cannot write
/// `pHYs`, so the chunk is inserted after `IHDR` by hand.
pub fn png_with_resolution(
    img: &GrayImage,
    pixels_per_metre: u32,
) -> Result<Vec<u8>, image::ImageError> {
    use image::ImageEncoder;
    let mut png = Vec::new();
    image::codecs::png::PngEncoder::new(&mut png).write_image(
        img.as_raw(),
        img.width(),
        img.height(),
        image::ExtendedColorType::L8,
    )?;
    // Signature (8) + IHDR chunk (4 length + 4 type + 13 data + 4 CRC).
    const AFTER_IHDR: usize = 8 + 25;
    let mut chunk = Vec::with_capacity(21);
    chunk.extend_from_slice(&9u32.to_be_bytes());
    chunk.extend_from_slice(b"pHYs");
    chunk.extend_from_slice(&pixels_per_metre.to_be_bytes());
    chunk.extend_from_slice(&pixels_per_metre.to_be_bytes());
    chunk.push(1); // unit: metre
    let crc = crc32(&chunk[4..]);
    chunk.extend_from_slice(&crc.to_be_bytes());
    png.splice(AFTER_IHDR..AFTER_IHDR, chunk);
    Ok(png)
}

/// CRC-32 (ISO 3309, as PNG uses), bitwise: only a few bytes per file go through it.
fn crc32(data: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in data {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xedb8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

#[cfg(test)]
mod print_tests {
    use super::*;
    use crate::grid::GridSize;

    #[test]
    fn crc_matches_the_standard_check_value() {
        assert_eq!(crc32(b"123456789"), 0xcbf4_3926);
    }

    #[test]
    fn printable_marker_prints_at_the_requested_size() {
        let g = BitGrid::filled(GridSize::DEFAULT, true);
        let p = printable_marker(&g, 150.0, 300.0, 2).unwrap();
        assert_eq!(p.px_per_cell, 148);
        assert_eq!(p.image.width(), 148 * 16);
        // The border (12 cells) at the recorded resolution is 150 mm to within a micrometre.
        let border_mm = 12.0 * 148.0 / p.pixels_per_metre as f64 * 1000.0;
        assert!((border_mm - 150.0).abs() < 0.01, "{border_mm}");
        assert!((p.dpi() - 300.0).abs() < 2.0);
        assert!(matches!(
            printable_marker(&g, 1.0, 72.0, 2),
            Err(PrintError::TooSmall { .. })
        ));
        assert!(matches!(
            printable_marker(&g, -1.0, 72.0, 2),
            Err(PrintError::BadSize(_))
        ));
        assert!(matches!(
            printable_marker(&g, 150.0, f64::NAN, 2),
            Err(PrintError::BadDpi(_))
        ));
        assert!(matches!(
            printable_marker(&g, 5000.0, 1200.0, 2),
            Err(PrintError::TooLarge { .. })
        ));
    }

    #[test]
    fn png_carries_phys_and_decodes_to_the_same_pixels() {
        let g = BitGrid::parse(GridSize::new(4, 4).unwrap(), "1010010110100101").unwrap();
        let img = marker_image(&g, 3, 1);
        let bytes = png_with_resolution(&img, 11811).unwrap();
        let at = bytes.windows(4).position(|w| w == b"pHYs").unwrap();
        assert_eq!(at, 8 + 25 + 4);
        assert_eq!(&bytes[at + 4..at + 8], &11811u32.to_be_bytes());
        assert_eq!(bytes[at + 12], 1);
        let back = image::load_from_memory(&bytes).unwrap().to_luma8();
        assert_eq!(back, img);
    }
}
