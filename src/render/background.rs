//! Procedural backgrounds: what surrounds the marker, from a flat wall to the paper's television.
//!
//! Shapes are drawn with a one-pixel anti-aliased rim (coverage from a signed distance), so the
//! backgrounds have realistic edges without the cost of sub-sampling.

use std::sync::Arc;

use image::GrayImage;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// What the camera sees behind the markers.
#[derive(Debug, Clone, PartialEq)]
pub enum Background {
    /// One luma everywhere.
    Flat(u8),
    /// Random rectangles, lines and blobs of random grey over a mid-grey wall: the false-positive
    /// test. `shapes` is how many (60 is a busy room).
    Clutter { shapes: u32 },
    /// A darker table with a white sheet of paper around each marker, in the marker's plane: the
    /// sheet is a big bright quad the original system took for the marker.
    PaperOnTable {
        /// Table luma.
        table: u8,
        /// Paper luma (the marker's white is the paper's).
        paper: u8,
    },
    /// A large dark rectangle full of small bright shapes on a wall (the paper's television false
    /// positive), plus mild clutter.
    TvDistractor,
    /// A given image (for example a photograph, or a background rendered once and reused by the
    /// simulator); scaled to the frame by nearest neighbour when the size differs.
    Image(Arc<GrayImage>),
}

impl Default for Background {
    fn default() -> Self {
        Background::Flat(128)
    }
}

impl Background {
    /// A busy room (60 shapes).
    pub fn clutter() -> Self {
        Background::Clutter { shapes: 60 }
    }
    /// A white sheet (luma 255) on a table of luma 80.
    pub fn paper_on_table() -> Self {
        Background::PaperOnTable {
            table: 80,
            paper: 255,
        }
    }
    /// A short name for reports and CSV files.
    pub fn name(&self) -> &'static str {
        match self {
            Background::Flat(_) => "flat",
            Background::Clutter { .. } => "clutter",
            Background::PaperOnTable { .. } => "paper",
            Background::TvDistractor => "tv",
            Background::Image(_) => "image",
        }
    }

    /// Renders the background into a new row-major float buffer, deterministic from `seed`.
    pub fn render(&self, width: usize, height: usize, seed: u64) -> Vec<f32> {
        let mut buf = vec![0.0f32; width * height];
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6261_636b_6772_6e64);
        match self {
            Background::Flat(v) => buf.fill(*v as f32),
            Background::Clutter { shapes } => {
                let base = rng.random_range(90.0..170.0);
                buf.fill(base);
                clutter(&mut buf, width, height, &mut rng, *shapes, 0.0..255.0);
            }
            Background::PaperOnTable { table, .. } => {
                buf.fill(*table as f32);
                // Wood-like grain: long faint streaks.
                let t = *table as f32;
                for _ in 0..12 {
                    let y = rng.random_range(0.0..height as f32);
                    let a = rng.random_range(-0.05..0.05f32);
                    let len = width as f32 * 1.5;
                    let shape = Shape::Line {
                        a: [-0.25 * width as f32, y],
                        b: [len, y + a * len],
                        half_width: rng.random_range(1.0..6.0),
                    };
                    let luma = t + rng.random_range(-12.0..12.0);
                    shape.draw(&mut buf, width, height, luma);
                }
            }
            Background::TvDistractor => {
                let wall = rng.random_range(150.0..200.0);
                buf.fill(wall);
                clutter(&mut buf, width, height, &mut rng, 15, 60.0..240.0);
                // The television: a 16:9 dark screen 40–55 % of the frame wide, with a bezel.
                let (w, h) = (width as f32, height as f32);
                let tw = w * rng.random_range(0.40..0.55);
                let th = tw * 9.0 / 16.0;
                let cx = rng.random_range(tw / 2.0..(w - tw / 2.0).max(tw / 2.0 + 1.0));
                let cy = rng.random_range(th / 2.0..(h - th / 2.0).max(th / 2.0 + 1.0));
                let bezel = tw * 0.03;
                Shape::Rect {
                    c: [cx, cy],
                    half: [tw / 2.0 + bezel, th / 2.0 + bezel],
                    angle: 0.0,
                }
                .draw(&mut buf, width, height, 12.0);
                Shape::Rect {
                    c: [cx, cy],
                    half: [tw / 2.0, th / 2.0],
                    angle: 0.0,
                }
                .draw(&mut buf, width, height, 28.0);
                // On screen: many small bright shapes (icons, text, a picture).
                for _ in 0..80 {
                    let s = tw * rng.random_range(0.01..0.06);
                    let c = [
                        cx + rng.random_range(-0.45..0.45) * tw,
                        cy + rng.random_range(-0.45..0.45) * th,
                    ];
                    let luma = rng.random_range(60.0..235.0);
                    let shape = if rng.random_bool(0.6) {
                        Shape::Rect {
                            c,
                            half: [s, s * rng.random_range(0.3..1.0)],
                            angle: 0.0,
                        }
                    } else {
                        Shape::Ellipse {
                            c,
                            r: [s, s * rng.random_range(0.5..1.0)],
                            angle: rng.random_range(0.0..std::f32::consts::PI),
                        }
                    };
                    shape.draw(&mut buf, width, height, luma);
                }
            }
            Background::Image(img) => {
                let (bw, bh) = (img.width() as usize, img.height() as usize);
                if bw > 0 && bh > 0 {
                    for y in 0..height {
                        let sy = y * bh / height.max(1);
                        for x in 0..width {
                            let sx = x * bw / width.max(1);
                            buf[y * width + x] = img.get_pixel(sx as u32, sy as u32)[0] as f32;
                        }
                    }
                }
            }
        }
        buf
    }
}

fn clutter(
    buf: &mut [f32],
    width: usize,
    height: usize,
    rng: &mut ChaCha8Rng,
    shapes: u32,
    luma: std::ops::Range<f32>,
) {
    let (w, h) = (width as f32, height as f32);
    let scale = w.min(h);
    for _ in 0..shapes {
        let c = [rng.random_range(0.0..w), rng.random_range(0.0..h)];
        let size = scale * rng.random_range(0.02..0.2);
        let shape = match rng.random_range(0..3) {
            0 => Shape::Rect {
                c,
                half: [size, size * rng.random_range(0.2..1.0)],
                angle: rng.random_range(0.0..std::f32::consts::PI),
            },
            1 => {
                let a = rng.random_range(0.0..std::f32::consts::TAU);
                let len = size * 2.0;
                Shape::Line {
                    a: c,
                    b: [c[0] + len * a.cos(), c[1] + len * a.sin()],
                    half_width: rng.random_range(0.5..5.0),
                }
            }
            _ => Shape::Ellipse {
                c,
                r: [size, size * rng.random_range(0.3..1.0)],
                angle: rng.random_range(0.0..std::f32::consts::PI),
            },
        };
        let v = rng.random_range(luma.clone());
        shape.draw(buf, width, height, v);
    }
}

/// A filled shape in pixel coordinates (pixel centres at `x + 0.5`).
#[derive(Debug, Clone, Copy)]
enum Shape {
    Rect {
        c: [f32; 2],
        half: [f32; 2],
        angle: f32,
    },
    Line {
        a: [f32; 2],
        b: [f32; 2],
        half_width: f32,
    },
    Ellipse {
        c: [f32; 2],
        r: [f32; 2],
        angle: f32,
    },
}

impl Shape {
    /// Signed distance in pixels (negative inside).
    fn distance(&self, p: [f32; 2]) -> f32 {
        match *self {
            Shape::Rect { c, half, angle } => {
                let (s, co) = angle.sin_cos();
                let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
                let (lx, ly) = (co * dx + s * dy, -s * dx + co * dy);
                let qx = lx.abs() - half[0];
                let qy = ly.abs() - half[1];
                let outside = (qx.max(0.0).powi(2) + qy.max(0.0).powi(2)).sqrt();
                outside + qx.max(qy).min(0.0)
            }
            Shape::Line { a, b, half_width } => {
                let (px, py) = (p[0] - a[0], p[1] - a[1]);
                let (bx, by) = (b[0] - a[0], b[1] - a[1]);
                let t = ((px * bx + py * by) / (bx * bx + by * by).max(1e-6)).clamp(0.0, 1.0);
                ((px - t * bx).powi(2) + (py - t * by).powi(2)).sqrt() - half_width
            }
            Shape::Ellipse { c, r, angle } => {
                let (s, co) = angle.sin_cos();
                let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
                let (lx, ly) = (co * dx + s * dy, -s * dx + co * dy);
                let k = ((lx / r[0]).powi(2) + (ly / r[1]).powi(2)).sqrt();
                (k - 1.0) * r[0].min(r[1])
            }
        }
    }

    /// Bounding box `(x0, y0, x1, y1)` in pixel coordinates, one pixel of rim included.
    fn bounds(&self) -> [f32; 4] {
        match *self {
            Shape::Rect { c, half, .. } => {
                let r = (half[0] * half[0] + half[1] * half[1]).sqrt() + 1.0;
                [c[0] - r, c[1] - r, c[0] + r, c[1] + r]
            }
            Shape::Line { a, b, half_width } => {
                let r = half_width + 1.0;
                [
                    a[0].min(b[0]) - r,
                    a[1].min(b[1]) - r,
                    a[0].max(b[0]) + r,
                    a[1].max(b[1]) + r,
                ]
            }
            Shape::Ellipse { c, r, .. } => {
                let m = r[0].max(r[1]) + 1.0;
                [c[0] - m, c[1] - m, c[0] + m, c[1] + m]
            }
        }
    }

    fn draw(&self, buf: &mut [f32], width: usize, height: usize, luma: f32) {
        let [x0, y0, x1, y1] = self.bounds();
        let cl = |v: f32, hi: usize| (v.max(0.0) as usize).min(hi);
        let (x0, x1) = (cl(x0.floor(), width), cl(x1.ceil(), width));
        let (y0, y1) = (cl(y0.floor(), height), cl(y1.ceil(), height));
        for y in y0..y1 {
            for x in x0..x1 {
                let d = self.distance([x as f32 + 0.5, y as f32 + 0.5]);
                let cov = (0.5 - d).clamp(0.0, 1.0);
                if cov > 0.0 {
                    let v = &mut buf[y * width + x];
                    *v += (luma - *v) * cov;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn backgrounds_are_seeded_and_differ_between_kinds() {
        let kinds = [
            Background::Flat(90),
            Background::clutter(),
            Background::paper_on_table(),
            Background::TvDistractor,
        ];
        let mut renders = Vec::new();
        for k in &kinds {
            let a = k.render(160, 120, 3);
            assert_eq!(a, k.render(160, 120, 3), "{} not deterministic", k.name());
            assert!(a.iter().all(|v| (0.0..=255.0).contains(v)));
            renders.push(a);
        }
        assert!(renders[0].iter().all(|&v| v == 90.0));
        assert_ne!(renders[1], Background::clutter().render(160, 120, 4));
        for i in 0..4 {
            for j in i + 1..4 {
                assert_ne!(renders[i], renders[j]);
            }
        }
    }

    #[test]
    fn tv_has_a_large_dark_screen() {
        let b = Background::TvDistractor.render(960, 720, 11);
        let dark = b.iter().filter(|&&v| v < 40.0).count() as f32 / b.len() as f32;
        // 16:9 screen 40–55 % wide covers 12–23 % of a 4:3 frame, less the shapes on it.
        assert!(dark > 0.06 && dark < 0.3, "dark fraction {dark}");
    }

    #[test]
    fn image_background_is_scaled() {
        let img = GrayImage::from_fn(2, 2, |x, _| image::Luma([if x == 0 { 10 } else { 200 }]));
        let b = Background::Image(Arc::new(img)).render(4, 2, 0);
        assert_eq!(b, vec![10.0, 10.0, 200.0, 200.0, 10.0, 10.0, 200.0, 200.0]);
    }
}
