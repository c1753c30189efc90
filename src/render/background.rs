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
    Clutter {
        /// How many shapes (60 is a busy room).
        shapes: u32,
    },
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
    /// simulator); scaled to the frame bilinearly when the size differs.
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

    /// This background rendered once, as an [`Background::Image`] that costs only a copy per
    /// frame: for the simulator, which draws the same room 30 times a second.
    pub fn prerendered(&self, width: u32, height: u32, seed: u64) -> Background {
        let buf = self.render(width as usize, height as usize, seed);
        let img = GrayImage::from_raw(width, height, super::effects::quantize(&buf))
            .expect("width × height pixels");
        Background::Image(Arc::new(img))
    }

    /// Renders the background into a new row-major float buffer, deterministic from `seed`.
    pub fn render(&self, width: usize, height: usize, seed: u64) -> Vec<f32> {
        let mut buf = vec![0.0f32; width * height];
        if buf.is_empty() {
            return buf;
        }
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
                if bw == width && bh == height {
                    for (d, s) in buf.iter_mut().zip(img.as_raw()) {
                        *d = *s as f32;
                    }
                } else if bw > 0 && bh > 0 {
                    // Bilinear, pixel centres aligned: output centre x + 0.5 maps to source
                    // position (x + 0.5)·bw/width, whose pixel centres are at i + 0.5.
                    let raw = img.as_raw();
                    let at = |x: usize, y: usize| raw[y * bw + x] as f32;
                    let axis = |i: usize, n: usize, src: usize| {
                        let p = ((i as f64 + 0.5) * src as f64 / n as f64 - 0.5).max(0.0);
                        let i0 = (p as usize).min(src - 1);
                        let i1 = (i0 + 1).min(src - 1);
                        (i0, i1, (p - i0 as f64).clamp(0.0, 1.0) as f32)
                    };
                    let xs: Vec<_> = (0..width).map(|x| axis(x, width, bw)).collect();
                    for y in 0..height {
                        let (y0, y1, fy) = axis(y, height, bh);
                        for (x, &(x0, x1, fx)) in xs.iter().enumerate() {
                            let top = at(x0, y0) + (at(x1, y0) - at(x0, y0)) * fx;
                            let bot = at(x0, y1) + (at(x1, y1) - at(x0, y1)) * fx;
                            buf[y * width + x] = top + (bot - top) * fy;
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
    /// The shape in its local frame: centre, axis (cos, sin), and what the row spans need.
    fn local(&self) -> Local {
        match *self {
            Shape::Rect { c, half, angle } => {
                let (s, co) = angle.sin_cos();
                Local {
                    c,
                    co,
                    s,
                    kind: LocalKind::Rect(half),
                }
            }
            Shape::Line { a, b, half_width } => {
                let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
                let len = (dx * dx + dy * dy).sqrt().max(1e-6);
                Local {
                    c: [(a[0] + b[0]) / 2.0, (a[1] + b[1]) / 2.0],
                    co: dx / len,
                    s: dy / len,
                    kind: LocalKind::Capsule {
                        half_len: len / 2.0,
                        half_width,
                    },
                }
            }
            Shape::Ellipse { c, r, angle } => {
                let (s, co) = angle.sin_cos();
                Local {
                    c,
                    co,
                    s,
                    kind: LocalKind::Ellipse(r),
                }
            }
        }
    }

    /// Draws the shape with a one-pixel anti-aliased rim: coverage `clamp(0.5 − d)` from the
    /// signed distance `d` at each pixel centre. Per row, only the rim is evaluated; the inside
    /// is filled directly.
    fn draw(&self, buf: &mut [f32], width: usize, height: usize, luma: f32) {
        let l = self.local();
        let reach = l.reach() + 1.0;
        let y0 = ((l.c[1] - reach).floor().max(0.0) as usize).min(height);
        let y1 = ((l.c[1] + reach).ceil().max(0.0) as usize).min(height);
        for y in y0..y1 {
            let dy = y as f32 + 0.5 - l.c[1];
            let Some((lo, hi)) = l.span(dy, 0.5) else {
                continue;
            };
            let inner = l.span(dy, -0.5);
            // Pixel x has its centre at x + 0.5: it is in [c + lo, c + hi] when x is in this range.
            let px = |v: f32| v + l.c[0] - 0.5;
            let xa = px(lo).ceil().clamp(0.0, width as f32) as usize;
            let xb = (px(hi).floor() + 1.0).clamp(0.0, width as f32) as usize;
            let (ia, ib) = match inner {
                Some((a, b)) => (
                    px(a).ceil().clamp(0.0, width as f32) as usize,
                    (px(b).floor() + 1.0).clamp(0.0, width as f32) as usize,
                ),
                None => (xb, xb),
            };
            let row = &mut buf[y * width..(y + 1) * width];
            for (x, v) in row.iter_mut().enumerate().take(xb).skip(xa) {
                let cov = if x >= ia && x < ib {
                    1.0
                } else {
                    (0.5 - l.distance(x as f32 + 0.5 - l.c[0], dy)).clamp(0.0, 1.0)
                };
                *v += (luma - *v) * cov;
            }
        }
    }
}

/// A shape in its own frame: local x along `(co, s)`.
struct Local {
    c: [f32; 2],
    co: f32,
    s: f32,
    kind: LocalKind,
}

enum LocalKind {
    Rect([f32; 2]),
    Capsule { half_len: f32, half_width: f32 },
    Ellipse([f32; 2]),
}

impl Local {
    fn to_local(&self, dx: f32, dy: f32) -> (f32, f32) {
        (self.co * dx + self.s * dy, -self.s * dx + self.co * dy)
    }

    /// Signed distance in pixels (negative inside) of the offset `(dx, dy)` from the centre.
    fn distance(&self, dx: f32, dy: f32) -> f32 {
        let (lx, ly) = self.to_local(dx, dy);
        match self.kind {
            LocalKind::Rect(half) => box_distance(lx, ly, half),
            LocalKind::Capsule {
                half_len,
                half_width,
            } => {
                let t = lx.clamp(-half_len, half_len);
                ((lx - t).powi(2) + ly * ly).sqrt() - half_width
            }
            LocalKind::Ellipse(r) => {
                let k = ((lx / r[0]).powi(2) + (ly / r[1]).powi(2)).sqrt();
                (k - 1.0) * r[0].min(r[1])
            }
        }
    }

    /// Largest distance from the centre to any point of the shape.
    fn reach(&self) -> f32 {
        match self.kind {
            LocalKind::Rect(h) => (h[0] * h[0] + h[1] * h[1]).sqrt(),
            LocalKind::Capsule {
                half_len,
                half_width,
            } => half_len + half_width,
            LocalKind::Ellipse(r) => r[0].max(r[1]),
        }
    }

    /// The `dx` interval of row offset `dy` where the signed distance is at most `grow`
    /// (conservatively for `grow > 0`, strictly inside for `grow < 0`), or `None` if empty.
    fn span(&self, dy: f32, grow: f32) -> Option<(f32, f32)> {
        match self.kind {
            LocalKind::Rect(h) => self.box_span(dy, h[0] + grow, h[1] + grow),
            // The capsule lies inside its bounding box and contains the box without the caps.
            LocalKind::Capsule {
                half_len,
                half_width,
            } => {
                if grow > 0.0 {
                    self.box_span(dy, half_len + half_width + grow, half_width + grow)
                } else {
                    self.box_span(dy, half_len, half_width + grow)
                }
            }
            LocalKind::Ellipse(r) => {
                // distance ≤ grow ⇔ k ≤ 1 + grow / min(r): a quadratic in dx.
                let kk = 1.0 + grow / r[0].min(r[1]);
                if kk <= 0.0 {
                    return None;
                }
                let (p1, q1) = (self.co / r[0], self.s * dy / r[0]);
                let (p2, q2) = (-self.s / r[1], self.co * dy / r[1]);
                let a = p1 * p1 + p2 * p2;
                let b = 2.0 * (p1 * q1 + p2 * q2);
                let c = q1 * q1 + q2 * q2 - kk * kk;
                let disc = b * b - 4.0 * a * c;
                if disc < 0.0 || a <= 0.0 {
                    return None;
                }
                let sq = disc.sqrt();
                Some(((-b - sq) / (2.0 * a), (-b + sq) / (2.0 * a)))
            }
        }
    }

    /// `dx` where `|lx| ≤ hx` and `|ly| ≤ hy` on row offset `dy`.
    fn box_span(&self, dy: f32, hx: f32, hy: f32) -> Option<(f32, f32)> {
        if hx <= 0.0 || hy <= 0.0 {
            return None;
        }
        // lx = co·dx + s·dy, ly = −s·dx + co·dy.
        let a = slab(self.co, self.s * dy, hx)?;
        let b = slab(-self.s, self.co * dy, hy)?;
        let (lo, hi) = (a.0.max(b.0), a.1.min(b.1));
        (lo <= hi).then_some((lo, hi))
    }
}

/// `dx` where `|k·dx + m| ≤ h`.
fn slab(k: f32, m: f32, h: f32) -> Option<(f32, f32)> {
    if k.abs() < 1e-9 {
        return (m.abs() <= h).then_some((f32::NEG_INFINITY, f32::INFINITY));
    }
    let (a, b) = ((-h - m) / k, (h - m) / k);
    Some((a.min(b), a.max(b)))
}

fn box_distance(lx: f32, ly: f32, half: [f32; 2]) -> f32 {
    let qx = lx.abs() - half[0];
    let qy = ly.abs() - half[1];
    let outside = (qx.max(0.0).powi(2) + qy.max(0.0).powi(2)).sqrt();
    outside + qx.max(qy).min(0.0)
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
        for k in &kinds {
            assert!(k.render(0, 5, 1).is_empty() && k.render(5, 0, 1).is_empty());
        }
        assert_ne!(renders[1], Background::clutter().render(160, 120, 4));
        for i in 0..4 {
            for j in i + 1..4 {
                assert_ne!(renders[i], renders[j]);
            }
        }
    }

    /// The row spans must agree with evaluating the signed distance at every pixel.
    #[test]
    fn span_drawing_matches_brute_force_coverage() {
        let shapes = [
            Shape::Rect {
                c: [40.3, 30.7],
                half: [20.0, 7.5],
                angle: 0.6,
            },
            Shape::Rect {
                c: [10.0, 10.0],
                half: [15.0, 4.0],
                angle: 0.0,
            },
            Shape::Line {
                a: [5.0, 50.0],
                b: [70.0, 12.0],
                half_width: 2.5,
            },
            Shape::Line {
                a: [30.0, 5.0],
                b: [30.0, 55.0],
                half_width: 0.7,
            },
            Shape::Ellipse {
                c: [50.0, 35.0],
                r: [18.0, 9.0],
                angle: 2.1,
            },
        ];
        let (w, h) = (80, 60);
        for s in shapes {
            let mut fast = vec![0.0f32; w * h];
            s.draw(&mut fast, w, h, 200.0);
            let l = s.local();
            for y in 0..h {
                for x in 0..w {
                    let d = l.distance(x as f32 + 0.5 - l.c[0], y as f32 + 0.5 - l.c[1]);
                    let want = 200.0 * (0.5 - d).clamp(0.0, 1.0);
                    let got = fast[y * w + x];
                    assert!(
                        (got - want).abs() < 1e-3,
                        "{s:?} at ({x}, {y}): {got} vs {want}"
                    );
                }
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
    fn prerendered_matches_the_procedural_render() {
        let bg = Background::clutter();
        let pre = bg.prerendered(96, 72, 5);
        let want: Vec<f32> = super::super::effects::quantize(&bg.render(96, 72, 5))
            .into_iter()
            .map(f32::from)
            .collect();
        assert_eq!(pre.render(96, 72, 999), want);
    }

    #[test]
    fn image_background_is_scaled() {
        let img = GrayImage::from_fn(2, 2, |x, _| image::Luma([if x == 0 { 10 } else { 200 }]));
        let b = Background::Image(Arc::new(img)).render(4, 2, 0);
        // Output centres 0.5, 1.5, 2.5, 3.5 fall at source 0.25, 0.75, 1.25, 1.75: clamped at
        // the edges, interpolated a quarter of the way in between.
        let row = [10.0, 57.5, 152.5, 200.0];
        assert_eq!(b, [row, row].concat());
    }
}
