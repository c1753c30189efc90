use super::*;
use glam::Vec2;
use image::GrayImage;

fn params() -> DecodeParams {
    DecodeParams {
        patch_half_cells: 0.25,
        patch_samples: 3,
        min_contrast: 20.0,
        min_margin: 0.25,
        require_quiet_zone: true,
        min_minority_cells: 1,
        quiet_min_light: 1.0,
        deblur_sigmas: vec![0.0],
        min_certainty: 0.3,
        certainty_z: 1.0,
        max_cell_spread: 1.0,
    }
}

/// Axis-aligned marker at `px` per cell with a 2-cell quiet zone, in levels `dark`/`light`.
fn marker(g: &BitGrid, px: u32, dark: u8, light: u8) -> (GrayImage, [Vec2; 4]) {
    let (w, h) = (g.cols() as u32 + 6, g.rows() as u32 + 6);
    let img = GrayImage::from_fn(w * px, h * px, |x, y| {
        let (c, r) = ((x / px) as i32 - 2, (y / px) as i32 - 2);
        let (gc, gr) = (g.cols() as i32, g.rows() as i32);
        let white = if c < 0 || r < 0 || c > gc + 1 || r > gr + 1 {
            true
        } else if c == 0 || r == 0 || c == gc + 1 || r == gr + 1 {
            false
        } else {
            g.get((r - 1) as usize, (c - 1) as usize)
        };
        image::Luma([if white { light } else { dark }])
    });
    let (a, bx, by) = (
        (2 * px) as f32,
        ((g.cols() as u32 + 4) * px) as f32,
        ((g.rows() as u32 + 4) * px) as f32,
    );
    (
        img,
        [
            Vec2::new(a, a),
            Vec2::new(bx, a),
            Vec2::new(bx, by),
            Vec2::new(a, by),
        ],
    )
}

fn sample_grid(rows: usize, cols: usize) -> BitGrid {
    let size = GridSize::new(rows, cols).unwrap();
    BitGrid::new(
        size,
        (0..size.cells())
            .map(|i| (i * 5 + i / 7) % 3 != 0)
            .collect(),
    )
    .unwrap()
}

#[test]
fn reads_bits_in_dim_and_bright_light_for_many_sizes() {
    for (rows, cols) in [(4, 4), (6, 6), (10, 10), (16, 16), (5, 9)] {
        let g = sample_grid(rows, cols);
        for (dark, light) in [(5, 60), (200, 250), (20, 230)] {
            let (img, q) = marker(&g, 6, dark, light);
            let h =
                Homography::from_rect_to_quad((cols + 2) as f64, (rows + 2) as f64, &q).unwrap();
            let d = decode(&img, &h, g.size(), &params(), &mut DecodeScratch::default()).unwrap();
            assert_eq!(d.bits, g, "{rows}x{cols} in {dark}/{light}");
            assert!(d.margin > 0.9);
        }
    }
}

#[test]
fn white_sheet_and_dark_surroundings_are_rejected() {
    let g = sample_grid(10, 10);
    let (img, q) = marker(&g, 6, 20, 230);
    // Quad one cell outside the border: its "border" is the light quiet zone.
    let c = Vec2::splat(6.0);
    let out = [
        q[0] - c,
        q[1] + Vec2::new(6.0, -6.0),
        q[2] + c,
        q[3] + Vec2::new(-6.0, 6.0),
    ];
    let h = Homography::from_rect_to_quad(12.0, 12.0, &out).unwrap();
    let r = decode(&img, &h, g.size(), &params(), &mut DecodeScratch::default());
    assert!(
        matches!(r, Err(Reject::BorderNotDark | Reject::LowContrast)),
        "{r:?}"
    );
    // The same marker pasted on black (no quiet zone).
    let mut dark = img.clone();
    for (x, y, p) in dark.enumerate_pixels_mut() {
        if x < 12 || y < 12 || x >= 84 || y >= 84 {
            p.0[0] = 20;
        }
    }
    let h = Homography::from_rect_to_quad(12.0, 12.0, &q).unwrap();
    let r = decode(
        &dark,
        &h,
        g.size(),
        &params(),
        &mut DecodeScratch::default(),
    );
    assert!(
        matches!(r, Err(Reject::QuietZoneNotLight | Reject::LowContrast)),
        "{r:?}"
    );
    let no_quiet = DecodeParams {
        require_quiet_zone: false,
        ..params()
    };
    assert!(decode(
        &dark,
        &h,
        g.size(),
        &no_quiet,
        &mut DecodeScratch::default()
    )
    .is_ok());
    // A flat grey image.
    let flat = GrayImage::from_pixel(100, 100, image::Luma([90]));
    assert_eq!(
        decode(
            &flat,
            &h,
            g.size(),
            &params(),
            &mut DecodeScratch::default()
        ),
        Err(Reject::LowContrast)
    );
}

#[test]
fn misregistered_grid_has_low_margin() {
    let g = sample_grid(10, 10);
    let (img, q) = marker(&g, 8, 20, 230);
    // Shift by half a cell: cells straddle edges.
    let s = Vec2::new(4.0, 4.0);
    let h = Homography::from_rect_to_quad(12.0, 12.0, &q.map(|p| p + s)).unwrap();
    assert!(decode(&img, &h, g.size(), &params(), &mut DecodeScratch::default()).is_err());
}

#[test]
fn shadow_across_the_marker_is_followed_by_the_fitted_levels() {
    let g = sample_grid(10, 10);
    let (img, q) = marker(&g, 8, 0, 255);
    // Gain from 20 % at the left to 100 % at the right: a white cell on the left is darker
    // than the global midpoint of the darkest and brightest cells.
    let w = img.width() as f32;
    let shaded = GrayImage::from_fn(img.width(), img.height(), |x, y| {
        let gain = 0.2 + 0.8 * x as f32 / w;
        image::Luma([(img.get_pixel(x, y).0[0] as f32 * gain) as u8])
    });
    let h = Homography::from_rect_to_quad(12.0, 12.0, &q).unwrap();
    let d = decode(
        &shaded,
        &h,
        g.size(),
        &params(),
        &mut DecodeScratch::default(),
    )
    .unwrap();
    assert_eq!(d.bits, g);
    let global = DecodeParams {
        require_quiet_zone: false,
        ..params()
    };
    let r = decode(
        &shaded,
        &h,
        g.size(),
        &global,
        &mut DecodeScratch::default(),
    );
    assert!(
        r.map(|d| d.bits != g).unwrap_or(true),
        "the global midpoint should fail here"
    );
}

#[test]
fn plain_dark_rectangle_is_not_a_marker() {
    let g = BitGrid::filled(GridSize::DEFAULT, false);
    let (img, q) = marker(&g, 6, 20, 230);
    let h = Homography::from_rect_to_quad(12.0, 12.0, &q).unwrap();
    let r = decode(&img, &h, g.size(), &params(), &mut DecodeScratch::default());
    assert_eq!(r, Err(Reject::Uniform));
}

#[test]
fn a_blurred_small_marker_reads_once_the_blur_is_undone() {
    // 3 px per cell, Gaussian blur of 0.5 cells: lone white cells read grey as sampled.
    let g = sample_grid(6, 6);
    let (img, q) = marker(&g, 3, 20, 230);
    let mut f: Vec<f32> = img.as_raw().iter().map(|&v| v as f32).collect();
    crate::render::effects::gaussian_blur(&mut f, img.width() as usize, img.height() as usize, 1.5);
    let blurred = GrayImage::from_raw(
        img.width(),
        img.height(),
        crate::render::effects::quantize(&f),
    )
    .unwrap();
    let h = Homography::from_rect_to_quad(8.0, 8.0, &q).unwrap();
    let plain = decode(
        &blurred,
        &h,
        g.size(),
        &params(),
        &mut DecodeScratch::default(),
    );
    let deblur = DecodeParams {
        deblur_sigmas: vec![0.0, 0.25, 0.35, 0.45, 0.55, 0.65],
        ..params()
    };
    let d = decode(
        &blurred,
        &h,
        g.size(),
        &deblur,
        &mut DecodeScratch::default(),
    )
    .unwrap();
    assert_eq!(d.bits, g);
    assert!(plain.map_or(true, |p| p.margin < d.margin));
}

/// A blurred, noisy marker of random bits at `px` per cell (2-cell quiet zone), as in
/// [`marker`].
fn blurred_marker(g: &BitGrid, px: u32, blur: f32, seed: u64) -> (GrayImage, [Vec2; 4]) {
    let (img, q) = marker(g, px, 30, 220);
    let (w, h) = (img.width() as usize, img.height() as usize);
    let mut f: Vec<f32> = img.as_raw().iter().map(|&v| v as f32).collect();
    crate::render::effects::gaussian_blur(&mut f, w, h, blur);
    crate::render::effects::add_noise(&mut f, 3.0, seed);
    let img = GrayImage::from_raw(w as u32, h as u32, crate::render::effects::quantize(&f));
    (img.unwrap(), q)
}

#[test]
fn a_reading_the_cells_cannot_explain_is_not_reported() {
    // Misregistered corners (each moved up to 0.4 cell) on blurred markers: deblurring and
    // a margin alone let some readings through with a cell of the wrong colour; the forward
    // model does not.
    let size = GridSize::new(6, 6).unwrap();
    let deblur = vec![0.0, 0.25, 0.35, 0.45, 0.55, 0.65];
    let old = DecodeParams {
        deblur_sigmas: deblur.clone(),
        min_margin: 0.25,
        min_certainty: 0.0,
        certainty_z: 0.0,
        ..params()
    };
    let new = DecodeParams {
        deblur_sigmas: deblur,
        min_margin: 0.3,
        ..params()
    };
    let mut rng = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f32 / (1u64 << 53) as f32
    };
    let (mut old_wrong, mut new_wrong, mut new_read, mut tries) = (0, 0, 0, 0);
    for seed in 0..60u64 {
        let bits: Vec<bool> = (0..36).map(|_| next() < 0.5).collect();
        let g = BitGrid::new(size, bits).unwrap();
        let px = 4 + (seed % 3) as u32;
        let (img, q) = blurred_marker(&g, px, 0.4 * px as f32, seed);
        for _ in 0..8 {
            let cell = px as f32;
            let qj = q.map(|p| p + Vec2::new(next() - 0.5, next() - 0.5) * 0.8 * cell);
            let Some(h) = Homography::from_rect_to_quad(8.0, 8.0, &qj) else {
                continue;
            };
            tries += 1;
            let read = |prm: &DecodeParams| {
                decode(&img, &h, size, prm, &mut DecodeScratch::default())
                    .ok()
                    .map(|d| d.bits == g)
            };
            old_wrong += (read(&old) == Some(false)) as usize;
            match read(&new) {
                Some(true) => new_read += 1,
                Some(false) => new_wrong += 1,
                None => {}
            }
        }
    }
    assert_eq!(tries, 480);
    assert!(
        old_wrong > 0,
        "the displaced corners should mislead the old test"
    );
    assert_eq!(
        new_wrong, 0,
        "{new_wrong} wrong readings reported ({old_wrong} before)"
    );
    assert!(
        new_read > 100,
        "only {new_read} of {tries} displaced readings kept"
    );
    // Every undisplaced marker still reads.
    for seed in 0..20u64 {
        let bits: Vec<bool> = (0..36).map(|_| next() < 0.5).collect();
        let g = BitGrid::new(size, bits).unwrap();
        let px = 4 + (seed % 3) as u32;
        let (img, q) = blurred_marker(&g, px, 0.4 * px as f32, seed);
        let h = Homography::from_rect_to_quad(8.0, 8.0, &q).unwrap();
        let d = decode(&img, &h, size, &new, &mut DecodeScratch::default());
        assert_eq!(d.map(|d| d.bits), Ok(g), "seed {seed}");
    }
}
