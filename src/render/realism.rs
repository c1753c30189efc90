//! A camera that looks real: what a physical lens, sensor and video link do to the ideal frame.
//!
//! [`Realism`] runs after the geometry and the lighting, on the float buffer, in the order light
//! meets them: the optics (defocus, a motion streak along a direction), vignetting, the sensor
//! (shot noise that grows as the light falls, read noise), 8-bit quantisation, then compression
//! (JPEG for stills, H.264 through our openh264 encoder for video, so blocking and ringing are the
//! real thing). Lens distortion is the scene's [`Camera`](crate::camera::Camera) (its
//! Brown–Conrady coefficients), which [`Realism::tello`] pairs with the Tello's calibration in
//! [`Scene::realistic_tello`](super::Scene::realistic_tello).
//!
//! None of this moves the geometry: blur kernels are centred, so the rendered ground truth is
//! still where the marker is (a motion streak is centred on the position at mid-exposure).
//!
//! Everything is deterministic from the scene's seed.

use image::GrayImage;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

/// How the frame is compressed after the sensor.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Compression {
    /// Raw 8-bit pixels.
    None,
    /// A JPEG still at this quality (1–100), as a phone or webcam saves it.
    Jpeg {
        /// JPEG quality, 1–100.
        quality: u8,
    },
    /// One picture of an H.264 stream (openh264, Baseline, as the Tello sends): an IDR from a
    /// fresh encoder whose rate control aims at `bitrate_bps / fps` bits for it.
    H264 {
        /// Stream bitrate, bits per second.
        bitrate_bps: u32,
        /// Frame rate the bitrate is spread over.
        fps: f32,
    },
}

/// A realistic camera (see the module docs). `Realism::default()` changes nothing.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct Realism {
    /// Defocus: radius of the blur disc, pixels (0 = in focus).
    pub defocus_px: f32,
    /// Motion blur: length of the streak a point draws during the exposure, pixels.
    pub motion_px: f32,
    /// Direction of the streak in the image, degrees (0 = along +x, 90 = along +y).
    pub motion_deg: f32,
    /// Light lost at the image corners relative to the centre (0 = none, 0.3 = corners at 70 %),
    /// falling off with the square of the distance from the centre.
    pub vignetting: f32,
    /// Light reaching the sensor relative to a well-lit room (1). Auto-exposure restores the
    /// brightness with gain `1 / light`, so the noise in grey levels grows as the light falls.
    pub light: f32,
    /// Electrons collected for white at `light = 1` (a small sensor's full well at base gain).
    /// Shot noise is the square root of the electrons collected.
    pub full_well_e: f32,
    /// Read noise of the sensor, electrons.
    pub read_noise_e: f32,
    /// Compression of the final picture: what the detector reads on a real device.
    pub compression: Compression,
}

impl Default for Realism {
    fn default() -> Self {
        Realism {
            defocus_px: 0.0,
            motion_px: 0.0,
            motion_deg: 0.0,
            vignetting: 0.0,
            light: 1.0,
            full_well_e: 0.0,
            read_noise_e: 0.0,
            compression: Compression::None,
        }
    }
}

impl Realism {
    /// The Tello's camera and link in a well-lit room: a small sensor (full well 2000 e⁻, read
    /// noise 3 e⁻: about 3 grey levels of noise on mid-grey), slight defocus (a disc of 0.8 px
    /// radius), 30 % vignetting, and one picture of its 2 Mbit/s, 30 frame/s H.264 stream.
    pub fn tello() -> Self {
        Realism {
            defocus_px: 0.8,
            vignetting: 0.3,
            full_well_e: 2000.0,
            read_noise_e: 3.0,
            compression: Compression::H264 {
                bitrate_bps: 2_000_000,
                fps: 30.0,
            },
            ..Realism::default()
        }
    }

    /// A phone or webcam still: the same sensor, saved as a JPEG of quality 85.
    pub fn still() -> Self {
        Realism {
            compression: Compression::Jpeg { quality: 85 },
            ..Realism::tello()
        }
    }

    /// The same camera with less light (`light` as in the field docs).
    pub fn with_light(mut self, light: f32) -> Self {
        self.light = light;
        self
    }

    /// The same camera moving: a streak of `px` pixels at `deg` degrees.
    pub fn with_motion(mut self, px: f32, deg: f32) -> Self {
        self.motion_px = px;
        self.motion_deg = deg;
        self
    }

    /// The same camera out of focus by a disc of `radius_px`.
    pub fn with_defocus(mut self, radius_px: f32) -> Self {
        self.defocus_px = radius_px;
        self
    }

    /// The same camera with another compression.
    pub fn with_compression(mut self, c: Compression) -> Self {
        self.compression = c;
        self
    }

    /// Optics, vignetting and sensor noise on the float buffer (grey levels, before clamping).
    pub fn apply_analog(&self, buf: &mut [f32], w: usize, h: usize, seed: u64) {
        if w == 0 || h == 0 {
            return;
        }
        defocus(buf, w, h, self.defocus_px);
        motion_blur(buf, w, h, self.motion_px, self.motion_deg);
        vignette(buf, w, h, self.vignetting);
        sensor_noise(
            buf,
            self.light,
            self.full_well_e,
            self.read_noise_e,
            seed ^ 0x7265_616c,
        );
    }

    /// Compression of the quantised frame; on a codec error the frame is returned as it was
    /// (and the error logged), so a render never fails.
    pub fn compress(&self, img: GrayImage) -> GrayImage {
        let r = match self.compression {
            Compression::None => return img,
            Compression::Jpeg { quality } => jpeg_round_trip(&img, quality),
            Compression::H264 { bitrate_bps, fps } => h264_round_trip(&img, bitrate_bps, fps),
        };
        match r {
            Ok(out) => out,
            Err(e) => {
                tracing::warn!("render: compression skipped: {e}");
                img
            }
        }
    }
}

/// Blurs with a disc of radius `r` pixels (a defocused lens's point spread): each kernel tap is
/// the area of the disc over that pixel (16×16 sub-samples), so sub-pixel radii blur too. Radii
/// under 0.1 px do nothing; edges are clamped.
pub fn defocus(buf: &mut [f32], w: usize, h: usize, r: f32) {
    if r.is_nan() || r < 0.1 || w == 0 || h == 0 {
        return;
    }
    let r = r.min(50.0);
    let k = (r + 0.5).ceil() as isize;
    let side = (2 * k + 1) as usize;
    let mut kernel = vec![0f32; side * side];
    const SUB: usize = 16;
    for ky in 0..side {
        for kx in 0..side {
            let mut n = 0;
            for sy in 0..SUB {
                for sx in 0..SUB {
                    let x = kx as f32 - k as f32 - 0.5 + (sx as f32 + 0.5) / SUB as f32;
                    let y = ky as f32 - k as f32 - 0.5 + (sy as f32 + 0.5) / SUB as f32;
                    n += (x * x + y * y <= r * r) as usize;
                }
            }
            kernel[ky * side + kx] = n as f32;
        }
    }
    let total: f32 = kernel.iter().sum();
    kernel.iter_mut().for_each(|v| *v /= total);
    let taps: Vec<(isize, isize, f32)> = (0..side * side)
        .filter(|&i| kernel[i] > 0.0)
        .map(|i| ((i % side) as isize - k, (i / side) as isize - k, kernel[i]))
        .collect();
    let src = buf.to_vec();
    let (wi, hi) = (w as isize, h as isize);
    for y in 0..hi {
        for x in 0..wi {
            let mut acc = 0.0;
            for &(dx, dy, wt) in &taps {
                let xx = (x + dx).clamp(0, wi - 1) as usize;
                let yy = (y + dy).clamp(0, hi - 1) as usize;
                acc += wt * src[yy * w + xx];
            }
            buf[(y * wi + x) as usize] = acc;
        }
    }
}

/// Blurs along a straight streak of `len` pixels at `deg` degrees, centred on each pixel: the
/// mean of bilinear samples one pixel apart (at least two) along it. Lengths under 0.5 px do
/// nothing; edges are clamped.
pub fn motion_blur(buf: &mut [f32], w: usize, h: usize, len: f32, deg: f32) {
    if len.is_nan() || len < 0.5 || w == 0 || h == 0 {
        return;
    }
    let n = (len.ceil() as usize + 1).max(2);
    let (s, c) = deg.to_radians().sin_cos();
    let offsets: Vec<(f32, f32)> = (0..n)
        .map(|i| {
            let t = len * (i as f32 / (n - 1) as f32 - 0.5);
            (t * c, t * s)
        })
        .collect();
    let src = buf.to_vec();
    let at = |x: f32, y: f32| -> f32 {
        let fx = x.clamp(0.0, (w - 1) as f32);
        let fy = y.clamp(0.0, (h - 1) as f32);
        let (x0, y0) = (fx as usize, fy as usize);
        let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
        let (ax, ay) = (fx - x0 as f32, fy - y0 as f32);
        let top = src[y0 * w + x0] * (1.0 - ax) + src[y0 * w + x1] * ax;
        let bot = src[y1 * w + x0] * (1.0 - ax) + src[y1 * w + x1] * ax;
        top * (1.0 - ay) + bot * ay
    };
    let inv = 1.0 / n as f32;
    for y in 0..h {
        for x in 0..w {
            let mut acc = 0.0;
            for &(dx, dy) in &offsets {
                acc += at(x as f32 + dx, y as f32 + dy);
            }
            buf[y * w + x] = acc * inv;
        }
    }
}

/// Darkens towards the corners: gain `1 − v·(d / d_corner)²`.
pub fn vignette(buf: &mut [f32], w: usize, h: usize, v: f32) {
    if v.is_nan() || v <= 0.0 || w == 0 {
        return;
    }
    let (cx, cy) = (w as f32 / 2.0, h as f32 / 2.0);
    let d2max = cx * cx + cy * cy;
    for (y, row) in buf.chunks_exact_mut(w).enumerate() {
        let dy = y as f32 + 0.5 - cy;
        for (x, p) in row.iter_mut().enumerate() {
            let dx = x as f32 + 0.5 - cx;
            *p *= 1.0 - v.min(1.0) * (dx * dx + dy * dy) / d2max;
        }
    }
}

/// Shot and read noise: a pixel of grey level `g` collected `g/255 · full_well · light`
/// electrons, whose count varies by its square root, plus `read` electrons of read noise; the
/// auto-exposure gain turns electrons back into grey levels. `full_well ≤ 0` does nothing.
pub fn sensor_noise(buf: &mut [f32], light: f32, full_well: f32, read: f32, seed: u64) {
    if full_well.is_nan() || full_well <= 0.0 || light.is_nan() || light <= 0.0 {
        return;
    }
    let e_per_level = full_well * light / 255.0;
    let read2 = read.max(0.0).powi(2);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for v in buf.iter_mut() {
        let e = v.max(0.0) * e_per_level;
        let sigma_e = (e + read2).sqrt();
        let z: f32 = StandardNormal.sample(&mut rng);
        *v += z * sigma_e / e_per_level;
    }
}

/// Noise standard deviation in grey levels at grey level `g` for this sensor (what
/// [`sensor_noise`] adds), for documentation and tests.
pub fn noise_sigma_at(g: f32, light: f32, full_well: f32, read: f32) -> f32 {
    let e_per_level = full_well * light / 255.0;
    (g.max(0.0) * e_per_level + read * read).sqrt() / e_per_level
}

fn jpeg_round_trip(img: &GrayImage, quality: u8) -> Result<GrayImage, String> {
    let mut bytes = Vec::new();
    let mut enc =
        image::codecs::jpeg::JpegEncoder::new_with_quality(&mut bytes, quality.clamp(1, 100));
    enc.encode_image(img).map_err(|e| e.to_string())?;
    let back = image::load_from_memory_with_format(&bytes, image::ImageFormat::Jpeg)
        .map_err(|e| e.to_string())?;
    Ok(back.into_luma8())
}

fn h264_round_trip(img: &GrayImage, bitrate_bps: u32, fps: f32) -> Result<GrayImage, String> {
    use crate::video::{Decoder, Encoder, EncoderSettings};
    let (w, h) = img.dimensions();
    // 4:2:0 needs even sizes: pad by repeating the last column and row, crop afterwards.
    let (ew, eh) = (w + (w & 1), h + (h & 1));
    let padded = if (ew, eh) == (w, h) {
        img.clone()
    } else {
        GrayImage::from_fn(ew, eh, |x, y| *img.get_pixel(x.min(w - 1), y.min(h - 1)))
    };
    let settings = EncoderSettings {
        bitrate_bps: bitrate_bps.max(10_000),
        fps: if fps.is_finite() && fps > 0.0 {
            fps
        } else {
            30.0
        },
        idr_interval: 30,
        low_complexity: false,
    };
    let mut enc = Encoder::new(ew, eh, settings).map_err(|e| e.to_string())?;
    let frame = enc.encode(&padded).map_err(|e| e.to_string())?;
    let mut dec = Decoder::new().map_err(|e| e.to_string())?;
    let out = dec
        .decode(&frame.data)
        .map_err(|e| e.to_string())?
        .ok_or("the decoder returned no picture")?;
    if out.dimensions() == (w, h) {
        return Ok(out);
    }
    Ok(GrayImage::from_fn(w, h, |x, y| *out.get_pixel(x, y)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn step(w: usize, h: usize) -> Vec<f32> {
        (0..w * h)
            .map(|i| if i % w < w / 2 { 20.0 } else { 220.0 })
            .collect()
    }

    #[test]
    fn defocus_keeps_flat_areas_and_spreads_an_edge_over_its_radius() {
        let (w, h) = (40, 12);
        let mut b = step(w, h);
        defocus(&mut b, w, h, 3.0);
        let row = &b[6 * w..7 * w];
        assert!((row[0] - 20.0).abs() < 1e-3 && (row[w - 1] - 220.0).abs() < 1e-3);
        // Three pixels either side of the edge are touched (the disc reaches 3 px past the
        // centre of the pixel beside the edge), four are not.
        assert!((row[15] - 20.0).abs() < 1e-3 && row[17] > 21.0);
        assert!(row[22] < 219.0 && (row[24] - 220.0).abs() < 1e-3);
        // Symmetric about the edge (between pixels 19 and 20).
        assert!((row[19] - 20.0 - (220.0 - row[20])).abs() < 1e-2);
        let mut same = step(w, h);
        defocus(&mut same, w, h, 0.05);
        assert_eq!(same, step(w, h));
        // Under a pixel still blurs (the disc covers part of the neighbours).
        let mut half = step(w, h);
        defocus(&mut half, w, h, 0.8);
        assert!(half[6 * w + 19] > 20.5 && half[6 * w + 18] - 20.0 < 1e-3);
    }

    #[test]
    fn motion_blur_smears_along_its_direction_only() {
        let (w, h) = (40, 40);
        let mut b = step(w, h);
        // Along y: a vertical edge does not change.
        motion_blur(&mut b, w, h, 8.0, 90.0);
        for (a, e) in b.iter().zip(step(w, h)) {
            assert!((a - e).abs() < 1e-3);
        }
        // Along x: the edge spreads over the streak's length.
        motion_blur(&mut b, w, h, 8.0, 0.0);
        let row = &b[20 * w..21 * w];
        assert!((row[14] - 20.0).abs() < 1e-3 && row[17] > 30.0 && row[22] < 210.0);
        assert!((row[26] - 220.0).abs() < 1e-3);
    }

    #[test]
    fn vignetting_darkens_the_corners_by_its_amount() {
        let (w, h) = (100, 80);
        let mut b = vec![200.0f32; w * h];
        vignette(&mut b, w, h, 0.3);
        assert!((b[40 * w + 50] - 200.0).abs() < 0.1);
        assert!((b[0] - 200.0 * 0.7).abs() < 2.0, "{}", b[0]);
    }

    #[test]
    fn noise_grows_as_the_light_falls_and_follows_the_signal() {
        let sig = |g: f32, light: f32| {
            let mut b = vec![g; 40_000];
            sensor_noise(&mut b, light, 2000.0, 3.0, 9);
            let m = b.iter().sum::<f32>() / b.len() as f32;
            let var = b.iter().map(|v| (v - m).powi(2)).sum::<f32>() / b.len() as f32;
            (m, var.sqrt())
        };
        let (m, bright) = sig(128.0, 1.0);
        assert!((m - 128.0).abs() < 0.2);
        assert!((bright - noise_sigma_at(128.0, 1.0, 2000.0, 3.0)).abs() < 0.1);
        let (_, dim) = sig(128.0, 0.1);
        assert!(dim > 3.0 * bright, "{dim} vs {bright}");
        let (_, dark_pixel) = sig(10.0, 1.0);
        assert!(dark_pixel < bright);
    }

    #[test]
    fn jpeg_and_h264_keep_the_picture_but_not_every_level() {
        let img = GrayImage::from_fn(96, 64, |x, y| {
            image::Luma([if (x / 5 + y / 7) % 2 == 0 { 30 } else { 220 }])
        });
        for c in [
            Compression::Jpeg { quality: 80 },
            Compression::H264 {
                bitrate_bps: 1_000_000,
                fps: 30.0,
            },
        ] {
            let out = Realism::default().with_compression(c).compress(img.clone());
            assert_eq!(out.dimensions(), img.dimensions());
            let err: f64 = out
                .pixels()
                .zip(img.pixels())
                .map(|(a, b)| (a.0[0] as f64 - b.0[0] as f64).abs())
                .sum::<f64>()
                / (96.0 * 64.0);
            assert!(err > 0.0 && err < 25.0, "{c:?}: mean error {err}");
        }
        // Odd sizes are padded for the codec and cropped back.
        let odd = GrayImage::from_pixel(33, 17, image::Luma([100]));
        let out = Realism::tello().compress(odd);
        assert_eq!(out.dimensions(), (33, 17));
    }
}
