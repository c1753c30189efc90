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
