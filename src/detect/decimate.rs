//! Stage 1: shrink the frame for the quad search (AprilTag's `quad_decimate`).
//!
//! The search only needs to find roughly where the quads are; a `d×d` box average keeps edges of
//! markers with ≥ 2 px per cell and cuts the pixels to threshold and trace by `d²`. Corners are
//! then refined and cells decoded on the full image.

use image::GrayImage;

/// Writes the `factor×factor` box average of `src` into `dst` (resized as needed; trailing rows and
/// columns that do not fill a whole box are dropped). `factor ≤ 1` copies.
pub fn decimate_into<C: super::Pixels>(
    src: &image::ImageBuffer<image::Luma<u8>, C>,
    factor: u32,
    dst: &mut GrayImage,
) {
    let f = factor.max(1);
    let (w, h) = (src.width() / f, src.height() / f);
    if dst.dimensions() != (w, h) {
        *dst = GrayImage::new(w, h);
    }
    if f == 1 {
        dst.copy_from_slice(src.as_raw());
        return;
    }
    let sw = src.width() as usize;
    let s = src.as_raw();
    let (wu, fu) = (w as usize, f as usize);
    let d = &mut **dst;
    if fu == 2 {
        // The default: two rows at a time, 16 outputs from 32 columns per step. Written over
        // fixed-size chunks so that the compiler vectorises it (one output per step did not
        // vectorise: four times slower, measured).
        const N: usize = 16;
        // The four pixels of output i from rows a and b.
        let sum = |a: &[u8], b: &[u8], i: usize| {
            a[2 * i] as u32 + a[2 * i + 1] as u32 + b[2 * i] as u32 + b[2 * i + 1] as u32
        };
        for y in 0..h as usize {
            let r0 = &s[2 * y * sw..][..2 * wu];
            let r1 = &s[(2 * y + 1) * sw..][..2 * wu];
            let o = &mut d[y * wu..][..wu];
            let mut outs = o.chunks_exact_mut(N);
            let (mut tops, mut bottoms) = (r0.chunks_exact(2 * N), r1.chunks_exact(2 * N));
            for ((o, a), b) in (&mut outs).zip(&mut tops).zip(&mut bottoms) {
                // Sums first, then the outputs: two plain lane-wise loops over fixed sizes.
                let mut sums = [0u32; N];
                for (i, s) in sums.iter_mut().enumerate() {
                    *s = sum(a, b, i);
                }
                for (o, s) in o.iter_mut().zip(sums) {
                    *o = ((s + 2) >> 2) as u8;
                }
            }
            let (a, b) = (tops.remainder(), bottoms.remainder());
            for (i, o) in outs.into_remainder().iter_mut().enumerate() {
                *o = ((sum(a, b, i) + 2) >> 2) as u8;
            }
        }
        return;
    }
    let area = (fu * fu) as u32;
    let half = area / 2;
    let mut acc = vec![0u32; wu];
    for y in 0..h as usize {
        acc.iter_mut().for_each(|a| *a = 0);
        for dy in 0..fu {
            let row = &s[(y * fu + dy) * sw..][..wu * fu];
            for (a, p) in acc.iter_mut().zip(row.chunks_exact(fu)) {
                *a += p.iter().map(|&v| v as u32).sum::<u32>();
            }
        }
        for (o, a) in d[y * wu..][..wu].iter_mut().zip(&acc) {
            *o = ((a + half) / area) as u8;
        }
    }
}

/// Allocating convenience over [`decimate_into`].
pub fn decimate(src: &GrayImage, factor: u32) -> GrayImage {
    let mut out = GrayImage::new(0, 0);
    decimate_into(src, factor, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn box_average_of_two_by_two() {
        let src = GrayImage::from_raw(4, 2, vec![0, 255, 10, 10, 255, 0, 20, 20]).unwrap();
        let d = decimate(&src, 2);
        assert_eq!(d.dimensions(), (2, 1));
        assert_eq!(d.as_raw(), &vec![128, 15]);
    }

    #[test]
    fn factor_three_drops_partial_boxes_and_tiny_images_survive() {
        let src = GrayImage::from_fn(7, 5, |x, y| image::Luma([(x * 10 + y) as u8]));
        let d = decimate(&src, 3);
        assert_eq!(d.dimensions(), (2, 1));
        // Mean of x in 0..3 (×10) and y in 0..3 = 10 + 1.
        assert_eq!(d.get_pixel(0, 0).0[0], 11);
        assert_eq!(decimate(&GrayImage::new(1, 1), 2).dimensions(), (0, 0));
        assert_eq!(decimate(&GrayImage::new(0, 0), 1).dimensions(), (0, 0));
        assert_eq!(decimate(&src, 1), src);
    }

    #[test]
    fn factor_two_is_the_rounded_mean_of_each_box_at_every_width() {
        // Widths below, at and around the 16-output steps, so the tail path is covered too.
        let mut checked = 0;
        for w in [2u32, 3, 31, 32, 33, 34, 63, 64, 65, 97, 960] {
            let src = GrayImage::from_fn(w, 7, |x, y| {
                image::Luma([((x * 37 + y * 101) ^ (x * y)).wrapping_mul(2654435761) as u8])
            });
            let d = decimate(&src, 2);
            assert_eq!(d.dimensions(), (w / 2, 3));
            for (x, y, p) in d.enumerate_pixels() {
                let sum: u32 = [(0, 0), (1, 0), (0, 1), (1, 1)]
                    .iter()
                    .map(|&(dx, dy)| src.get_pixel(2 * x + dx, 2 * y + dy).0[0] as u32)
                    .sum();
                assert_eq!(p.0[0] as u32, (sum + 2) / 4, "width {w}, ({x}, {y})");
                checked += 1;
            }
        }
        assert_eq!(
            checked,
            3 * (1 + 1 + 15 + 16 + 16 + 17 + 31 + 32 + 32 + 48 + 480)
        );
    }
}
