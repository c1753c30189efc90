//! What the camera does to the scene after the geometry: lighting, optical blur, sensor noise and
//! quantisation to 8 bits. They run in that order, on a float buffer, so nothing clips until the end.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};

/// Illumination as an affine map of the rendered luma, with a multiplicative linear gradient.
///
/// The output luma of a pixel at `p` with scene luma `v` (0 = black ink, 255 = white paper) is
/// `v · gain · max(0, 1 + gradient · (p − centre)) + offset`, clamped to 0..=255 at the very end
/// (after blur and noise). `gradient` is the relative change of gain per pixel, so a gradient of
/// `(1/960, 0)` doubles the light from the centre to the right edge of a 960-wide frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lighting {
    /// Multiplier of the scene luma (1 = as rendered).
    pub gain: f32,
    /// Luma added after the gain (a lifted black level when positive).
    pub offset: f32,
    /// Relative gain change per pixel along x and y, from the image centre.
    pub gradient: [f32; 2],
}

impl Default for Lighting {
    fn default() -> Self {
        Lighting {
            gain: 1.0,
            offset: 0.0,
            gradient: [0.0, 0.0],
        }
    }
}

impl Lighting {
    /// Gain and offset chosen so that black ink becomes `black` and white paper `white`.
    pub fn levels(black: f32, white: f32) -> Self {
        Lighting {
            gain: (white - black) / 255.0,
            offset: black,
            gradient: [0.0, 0.0],
        }
    }
    /// A dim room: white paper reads 60 at most (the detect tests' dark extreme).
    pub fn dark() -> Self {
        Self::levels(0.0, 60.0)
    }
    /// Washed out: black ink reads 200 at least (the detect tests' bright extreme).
    pub fn bright() -> Self {
        Self::levels(200.0, 255.0)
    }
    /// Light falling from 10 % of the normal gain at the left edge of a 960-wide frame to 190 %
    /// at the right edge: a shadow across the frame.
    pub fn strong_gradient() -> Self {
        Lighting {
            gradient: [0.9 / 480.0, 0.0],
            ..Self::default()
        }
    }
    /// The same lighting with a relative gain gradient per pixel (x, y).
    pub fn with_gradient(mut self, gx: f32, gy: f32) -> Self {
        self.gradient = [gx, gy];
        self
    }

    /// Whether the lighting leaves the image as it is (so rendering can skip it).
    pub fn is_identity(&self) -> bool {
        *self == Self::default()
    }

    /// Applies the lighting to a row-major buffer in place.
    pub fn apply(&self, buf: &mut [f32], width: usize, height: usize) {
        self.apply_in(buf, (0, 0, width), width, height);
    }

    /// Applies the lighting to a buffer holding the columns `x0..x0 + win_width` of some rows
    /// of a `width × height` image, starting at row `y0` (`window = (x0, y0, win_width)`): the
    /// same values [`Lighting::apply`] gives those pixels, so a frame can be lit in parts.
    pub(crate) fn apply_in(
        &self,
        buf: &mut [f32],
        window: (usize, usize, usize),
        width: usize,
        height: usize,
    ) {
        let (x0, y0, win_width) = window;
        if self.is_identity() || win_width == 0 {
            return;
        }
        let (cx, cy) = (width as f32 / 2.0, height as f32 / 2.0);
        for (j, row) in buf.chunks_exact_mut(win_width).enumerate() {
            let y = y0 + j;
            let gy = 1.0 + self.gradient[1] * (y as f32 + 0.5 - cy);
            for (i, v) in row.iter_mut().enumerate() {
                let x = x0 + i;
                let g = (gy + self.gradient[0] * (x as f32 + 0.5 - cx)).max(0.0);
                *v = *v * self.gain * g + self.offset;
            }
        }
    }
}

/// How far [`gaussian_blur`] reaches from a pixel (its kernel radius), 0 when it does nothing:
/// a frame redrawn in parts must redraw this much around what changed.
pub(crate) fn blur_reach(sigma: f32) -> usize {
    if sigma.is_nan() || sigma < 0.05 {
        0
    } else {
        (3.0 * sigma).ceil() as usize
    }
}

/// Separable Gaussian blur with standard deviation `sigma` pixels (edges clamped). A `sigma`
/// below 0.05 (or NaN) does nothing.
pub fn gaussian_blur(buf: &mut [f32], width: usize, height: usize, sigma: f32) {
    let r = blur_reach(sigma);
    if r == 0 || width == 0 || height == 0 {
        return;
    }
    let mut k: Vec<f32> = (0..=2 * r)
        .map(|i| {
            let d = i as f32 - r as f32;
            (-d * d / (2.0 * sigma * sigma)).exp()
        })
        .collect();
    let s: f32 = k.iter().sum();
    k.iter_mut().for_each(|w| *w /= s);
    // Rows: a padded copy of each row so the inner loop needs no clamping.
    let mut padded = vec![0.0f32; width + 2 * r];
    for row in buf.chunks_exact_mut(width) {
        padded[r..r + width].copy_from_slice(row);
        let (first, last) = (row[0], row[width - 1]);
        padded[..r].fill(first);
        padded[r + width..].fill(last);
        for (x, out) in row.iter_mut().enumerate() {
            *out = k
                .iter()
                .zip(&padded[x..x + 2 * r + 1])
                .map(|(w, v)| w * v)
                .sum();
        }
    }
    // Columns, a whole row at a time (cache-friendly, vectorises): out row y is the weighted
    // sum of source rows y − r ..= y + r, clamped at the top and bottom.
    let src = buf.to_vec();
    for (y, out) in buf.chunks_exact_mut(width).enumerate() {
        out.fill(0.0);
        for (i, w) in k.iter().enumerate() {
            let sy = (y + i).saturating_sub(r).min(height - 1);
            let line = &src[sy * width..(sy + 1) * width];
            for (o, v) in out.iter_mut().zip(line) {
                *o += w * v;
            }
        }
    }
}

/// Adds Gaussian noise of standard deviation `sigma` (in luma units), deterministic from `seed`.
pub fn add_noise(buf: &mut [f32], sigma: f32, seed: u64) {
    if sigma.is_nan() || sigma <= 0.0 {
        return;
    }
    let Ok(normal) = Normal::new(0.0f32, sigma) else {
        return;
    };
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for v in buf.iter_mut() {
        *v += normal.sample(&mut rng);
    }
}

/// Rounds (half to even) and clamps to 8 bits; NaN becomes 0.
pub fn quantize(buf: &[f32]) -> Vec<u8> {
    let mut out = vec![0u8; buf.len()];
    quantize_into(buf, &mut out);
    out
}

/// [`quantize`] into an existing buffer (as many values as the shorter of the two holds).
pub(crate) fn quantize_into(buf: &[f32], out: &mut [u8]) {
    // Branch-free so that it vectorises: the comparisons map NaN to 0, and adding 2^23 to a
    // value in 0..=255 leaves its nearest integer in the low mantissa bits.
    for (o, &v) in out.iter_mut().zip(buf) {
        let c = if v > 0.0 { v } else { 0.0 };
        let c = if c < 255.0 { c } else { 255.0 };
        *o = ((c + 8_388_608.0).to_bits() & 0xff) as u8;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantize_rounds_and_clamps() {
        let v = [
            -3.0,
            0.49,
            0.51,
            1.5,
            2.5,
            127.4,
            254.6,
            255.0,
            300.0,
            f32::NAN,
            f32::INFINITY,
        ];
        assert_eq!(
            quantize(&v),
            vec![0, 0, 1, 2, 2, 127, 255, 255, 255, 0, 255]
        );
    }

    #[test]
    fn levels_map_black_and_white() {
        let mut b = vec![0.0, 255.0];
        Lighting::dark().apply(&mut b, 2, 1);
        assert_eq!(quantize(&b), vec![0, 60]);
        let mut b = vec![0.0, 255.0];
        Lighting::bright().apply(&mut b, 2, 1);
        assert_eq!(quantize(&b), vec![200, 255]);
    }

    #[test]
    fn gradient_darkens_one_side() {
        let mut b = vec![200.0; 960];
        Lighting::strong_gradient().apply(&mut b, 960, 1);
        assert!(b[0] < 25.0 && b[959] > 370.0, "{} {}", b[0], b[959]);
        assert!((b[480] - 200.0).abs() < 1.0);
    }

    #[test]
    fn blur_keeps_mean_and_smooths_a_step() {
        let (w, h) = (40, 10);
        let mut b: Vec<f32> = (0..w * h)
            .map(|i| if i % w < 20 { 0.0 } else { 255.0 })
            .collect();
        let mean0: f32 = b.iter().sum::<f32>() / b.len() as f32;
        gaussian_blur(&mut b, w, h, 1.5);
        let mean1: f32 = b.iter().sum::<f32>() / b.len() as f32;
        assert!((mean0 - mean1).abs() < 0.5);
        assert!(b[19] > 20.0 && b[19] < 127.5 && b[20] > 127.5 && b[20] < 235.0);
        assert!(b[0] < 0.01 && b[39] > 254.99);
    }

    #[test]
    fn noise_has_the_requested_sigma_and_is_seeded() {
        let mut a = vec![128.0f32; 20000];
        let mut b = a.clone();
        add_noise(&mut a, 8.0, 7);
        add_noise(&mut b, 8.0, 7);
        assert_eq!(a, b);
        let var = a.iter().map(|v| (v - 128.0).powi(2)).sum::<f32>() / a.len() as f32;
        assert!((var.sqrt() - 8.0).abs() < 0.3, "sigma {}", var.sqrt());
        let mut c = vec![128.0f32; 20000];
        add_noise(&mut c, 8.0, 8);
        assert_ne!(a, c);
    }
}
