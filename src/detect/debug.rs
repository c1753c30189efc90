//! Pictures of each stage (the paper's seven-panel strip), for `--debug-dir` and the docs.

use glam::{DVec2, Vec2};
use image::{DynamicImage, GrayImage, Rgb, RgbImage};

use super::homography::Homography;
use super::sample::bilinear;
use super::{Detection, Trace};

fn put(img: &mut RgbImage, x: i64, y: i64, c: Rgb<u8>) {
    if x >= 0 && y >= 0 && (x as u32) < img.width() && (y as u32) < img.height() {
        img.put_pixel(x as u32, y as u32, c);
    }
}

/// Draws a one-pixel line (continuous coordinates).
pub fn draw_line(img: &mut RgbImage, a: Vec2, b: Vec2, c: Rgb<u8>) {
    if !a.is_finite() || !b.is_finite() {
        return;
    }
    let n = (a.distance(b).ceil() as usize).clamp(1, 20_000);
    for i in 0..=n {
        let p = a.lerp(b, i as f32 / n as f32);
        put(img, p.x.floor() as i64, p.y.floor() as i64, c);
    }
}

fn draw_quad(img: &mut RgbImage, q: &[Vec2; 4], c: Rgb<u8>) {
    for i in 0..4 {
        draw_line(img, q[i], q[(i + 1) % 4], c);
    }
}

fn draw_dot(img: &mut RgbImage, p: Vec2, r: i64, c: Rgb<u8>) {
    for dy in -r..=r {
        for dx in -r..=r {
            put(img, p.x.floor() as i64 + dx, p.y.floor() as i64 + dy, c);
        }
    }
}

fn gray_to_rgb(g: &GrayImage) -> RgbImage {
    RgbImage::from_fn(g.width(), g.height(), |x, y| {
        let v = g.get_pixel(x, y).0[0];
        Rgb([v, v, v])
    })
}

const GREEN: Rgb<u8> = Rgb([0, 220, 0]);
const RED: Rgb<u8> = Rgb([230, 30, 30]);
const ORANGE: Rgb<u8> = Rgb([255, 160, 0]);
const BLUE: Rgb<u8> = Rgb([40, 120, 255]);
const CYAN: Rgb<u8> = Rgb([0, 200, 220]);

/// Named stage images of one frame: `1-gray`, `2-search`, `3-threshold`, `4-contours`,
/// `5-candidates`, then `6-rectified-N` and `7-grid-N` per detection.
pub fn stage_images(
    img: &GrayImage,
    trace: &Trace,
    dets: &[Detection],
) -> Vec<(String, DynamicImage)> {
    // Grey stages stay grey (smaller files); drawn-on stages are colour.
    let mut out: Vec<(String, DynamicImage)> = vec![
        ("1-gray".to_string(), img.clone().into()),
        ("2-search".to_string(), trace.search.clone().into()),
        ("3-threshold".to_string(), trace.binary.clone().into()),
    ];
    let (sw, sh) = trace.binary.dimensions();
    let mut cont = RgbImage::new(sw, sh);
    for (i, c) in trace.contours.iter().enumerate() {
        let h = (i as u32).wrapping_mul(2654435761);
        let col = Rgb([
            (h >> 24) as u8 | 64,
            (h >> 16) as u8 | 64,
            (h >> 8) as u8 | 64,
        ]);
        for &(x, y) in c {
            put(&mut cont, x as i64, y as i64, col);
        }
    }
    out.push(("4-contours".to_string(), cont.into()));
    let mut cand = gray_to_rgb(img);
    for &[x0, y0, x1, y1] in &trace.windows {
        let (a, b) = (
            Vec2::new(x0 as f32, y0 as f32),
            Vec2::new(x1 as f32, y1 as f32) - 1.0,
        );
        draw_quad(
            &mut cand,
            &[a, Vec2::new(b.x, a.y), b, Vec2::new(a.x, b.y)],
            CYAN,
        );
    }
    for c in &trace.candidates {
        draw_quad(&mut cand, &c.rough, ORANGE);
        let col = if c.outcome.is_ok() { GREEN } else { RED };
        draw_quad(&mut cand, &c.refined, col);
    }
    for d in dets {
        draw_dot(&mut cand, d.corners[0], 3, BLUE);
    }
    out.push(("5-candidates".to_string(), cand.into()));
    for (n, d) in dets.iter().enumerate() {
        out.push((format!("6-rectified-{n}"), rectified(img, d).into()));
        out.push((
            format!("7-grid-{n}"),
            DynamicImage::ImageLuma8(grid_picture(d)),
        ));
    }
    out
}

/// The marker warped upright at 16 px per cell, with a dot at every sampled cell centre
/// (green = read white, blue = read black).
pub fn rectified(img: &GrayImage, d: &Detection) -> RgbImage {
    const PX: u32 = 16;
    let (w, h) = (d.cols as u32 + 2, d.rows as u32 + 2);
    let Some(hm) = Homography::from_rect_to_quad(w as f64, h as f64, &d.corners) else {
        return RgbImage::new(1, 1);
    };
    let mut out = RgbImage::from_fn(w * PX, h * PX, |x, y| {
        let p = hm.project(DVec2::new(
            (x as f64 + 0.5) / PX as f64,
            (y as f64 + 0.5) / PX as f64,
        ));
        let v = bilinear(img, p.x as f32, p.y as f32) as u8;
        Rgb([v, v, v])
    });
    for r in 0..d.rows {
        for c in 0..d.cols {
            let p = Vec2::new((c as f32 + 1.5) * PX as f32, (r as f32 + 1.5) * PX as f32);
            draw_dot(&mut out, p, 2, if d.bits.get(r, c) { GREEN } else { BLUE });
        }
    }
    out
}

/// The quad warped upright at `px` pixels per cell with a `margin`-cell frame around the border
/// (so the quiet zone shows): what the decoder sampled, for looking at a rejected candidate.
pub fn rectified_quad(
    img: &GrayImage,
    q: &[Vec2; 4],
    rows: usize,
    cols: usize,
    margin: u32,
    px: u32,
) -> GrayImage {
    let (w, h) = (cols as u32 + 2, rows as u32 + 2);
    let Some(hm) = Homography::from_rect_to_quad(w as f64, h as f64, q) else {
        return GrayImage::new(1, 1);
    };
    let m = margin as f64;
    GrayImage::from_fn((w + 2 * margin) * px, (h + 2 * margin) * px, |x, y| {
        let p = hm.project(DVec2::new(
            (x as f64 + 0.5) / px as f64 - m,
            (y as f64 + 0.5) / px as f64 - m,
        ));
        image::Luma([bilinear(img, p.x as f32, p.y as f32) as u8])
    })
}

/// The decoded bits drawn as a clean marker (border included), 16 px per cell.
pub fn grid_picture(d: &Detection) -> GrayImage {
    const PX: u32 = 16;
    let (w, h) = (d.cols as u32 + 2, d.rows as u32 + 2);
    GrayImage::from_fn(w * PX, h * PX, |x, y| {
        let (c, r) = ((x / PX) as i64 - 1, (y / PX) as i64 - 1);
        let white = c >= 0
            && r >= 0
            && (c as usize) < d.cols
            && (r as usize) < d.rows
            && d.bits.get(r as usize, c as usize);
        image::Luma([if white { 255 } else { 0 }])
    })
}
