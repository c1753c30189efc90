//! Stage 2: adaptive threshold from running box sums.
//!
//! A fixed threshold (the original system's 100) fails in dark and bright frames; a local mean
//! follows the light. Box sums over a window cost O(1) per pixel: column sums of the window's rows
//! are kept up to date as the window slides down (one row added, one dropped), and a prefix sum
//! along each row turns them into box sums. A second set of sums of squares gives the local
//! standard deviation, so pixels in flat (only noisy) regions can be kept out of the foreground.
//! Nothing the size of the frame is allocated: the sums are a few rows long.

use image::GrayImage;

/// Pixel value of foreground (dark, marker-coloured) pixels in the binary image.
pub const FOREGROUND: u8 = 255;

/// Reusable row buffers for [`adaptive_threshold_into`].
#[derive(Debug, Default, Clone)]
pub struct ThresholdScratch {
    /// Sum and sum of squares of each column over the window's rows.
    col: Vec<u32>,
    col_sq: Vec<u32>,
    /// Prefix sums of those along the row (with a zero in front); wrapping, exact in differences
    /// while a window holds fewer than 2³² / 255² pixels.
    cs: Vec<u32>,
    cq: Vec<u32>,
    /// A row of zeros: the row added or taken away where the window reaches past the frame.
    zeros: Vec<u8>,
}

/// Adds row `add`'s values and squares to the column sums and takes row `sub`'s away (a row of
/// zeros stands for one outside the frame), in SSE2 or, in the AVX2 build (`wide`), AVX2.
///
/// Written with intrinsics because the compiler cannot tell that the sums do not overlap the
/// image: as a plain loop it checked at run time, and the check failed (scalar code) whenever
/// the allocator had put the sums just after the image, as it does in the detector. The stage
/// then took twice as long there as on a copy of the same frame.
#[inline(always)]
fn update_columns(col: &mut [u32], col_sq: &mut [u32], add: &[u8], sub: &[u8], wide: bool) {
    let n = col.len().min(col_sq.len()).min(add.len()).min(sub.len());
    let (col, col_sq, add, sub) = (&mut col[..n], &mut col_sq[..n], &add[..n], &sub[..n]);
    #[cfg(target_arch = "x86_64")]
    let done = if wide {
        // SAFETY: `wide` is passed only by the AVX2 build, which runs only where AVX2 is.
        unsafe { update_columns_avx2(col, col_sq, add, sub) }
    } else {
        update_columns_sse2(col, col_sq, add, sub)
    };
    #[cfg(not(target_arch = "x86_64"))]
    let done = {
        let _ = wide;
        0
    };
    for i in done..n {
        let (a, s) = (add[i] as u32, sub[i] as u32);
        col[i] = col[i].wrapping_add(a).wrapping_sub(s);
        col_sq[i] = col_sq[i].wrapping_add(a * a).wrapping_sub(s * s);
    }
}

/// The first `n / 8 * 8` columns of [`update_columns`] in SSE2 (x86-64's baseline); returns how
/// many it did. a² − s² is (a + s)·(a − s) in one 16-bit multiply-add per lane, exact (|·| <
/// 2¹⁷), then added with wrapping as the scalar code does.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn update_columns_sse2(col: &mut [u32], col_sq: &mut [u32], add: &[u8], sub: &[u8]) -> usize {
    use std::arch::x86_64::*;
    let n8 = col.len() / 8 * 8;
    // SAFETY: SSE2 is part of x86-64's baseline; every access is of columns i..i + 8 ≤ n8, and
    // all four slices have at least n8 elements (update_columns cut them to one length).
    unsafe {
        let zero = _mm_setzero_si128();
        for i in (0..n8).step_by(8) {
            let a = _mm_unpacklo_epi8(_mm_loadl_epi64(add.as_ptr().add(i).cast()), zero);
            let s = _mm_unpacklo_epi8(_mm_loadl_epi64(sub.as_ptr().add(i).cast()), zero);
            for (half, a, s) in [
                (0, _mm_unpacklo_epi16(a, zero), _mm_unpacklo_epi16(s, zero)),
                (4, _mm_unpackhi_epi16(a, zero), _mm_unpackhi_epi16(s, zero)),
            ] {
                let pc = col.as_mut_ptr().add(i + half).cast::<__m128i>();
                let pq = col_sq.as_mut_ptr().add(i + half).cast::<__m128i>();
                let c = _mm_sub_epi32(_mm_add_epi32(_mm_loadu_si128(pc), a), s);
                let d = _mm_madd_epi16(_mm_add_epi32(a, s), _mm_sub_epi32(a, s));
                _mm_storeu_si128(pc, c);
                _mm_storeu_si128(pq, _mm_add_epi32(_mm_loadu_si128(pq), d));
            }
        }
    }
    n8
}

/// [`update_columns_sse2`] eight lanes wide.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn update_columns_avx2(col: &mut [u32], col_sq: &mut [u32], add: &[u8], sub: &[u8]) -> usize {
    use std::arch::x86_64::*;
    let n8 = col.len() / 8 * 8;
    // SAFETY: as in update_columns_sse2; AVX2 is enabled on this function.
    unsafe {
        for i in (0..n8).step_by(8) {
            let a = _mm256_cvtepu8_epi32(_mm_loadl_epi64(add.as_ptr().add(i).cast()));
            let s = _mm256_cvtepu8_epi32(_mm_loadl_epi64(sub.as_ptr().add(i).cast()));
            let pc = col.as_mut_ptr().add(i).cast::<__m256i>();
            let pq = col_sq.as_mut_ptr().add(i).cast::<__m256i>();
            let c = _mm256_sub_epi32(_mm256_add_epi32(_mm256_loadu_si256(pc), a), s);
            let d = _mm256_madd_epi16(_mm256_add_epi32(a, s), _mm256_sub_epi32(a, s));
            _mm256_storeu_si256(pc, c);
            _mm256_storeu_si256(pq, _mm256_add_epi32(_mm256_loadu_si256(pq), d));
        }
    }
    n8
}

impl ThresholdScratch {
    /// Prefix sums of the column sums, four at a time ([`scan_fours`]), then the few left over.
    /// Wrapping sums are the same in any order.
    #[inline(always)]
    fn prefix(&mut self) {
        self.cs[0] = 0;
        self.cq[0] = 0;
        let n4 = self.col.len() / 4 * 4;
        let (mut s, mut q) = scan_fours(
            (&self.col[..n4], &mut self.cs[1..n4 + 1]),
            (&self.col_sq[..n4], &mut self.cq[1..n4 + 1]),
        );
        let sums = self.cs[n4 + 1..]
            .iter_mut()
            .zip(self.cq[n4 + 1..].iter_mut());
        for ((o, oq), (&c, &cq)) in sums.zip(self.col[n4..].iter().zip(&self.col_sq[n4..])) {
            s = s.wrapping_add(c);
            q = q.wrapping_add(cq);
            *o = s;
            *oq = q;
        }
    }
}

/// Writes the inclusive prefix sums (wrapping) of two arrays of whole groups of four, and returns
/// the two totals. A group is scanned in two shifted adds and offset by the total so far, so the
/// chain of dependent adds is one per four values: the one-at-a-time loop was 40 % of the stage.
/// On x86-64 this is written in SSE2 (the baseline): the compiler kept the portable form in
/// vector registers for SSE2 but broke it into scalar adds in the AVX2 build.
#[inline(always)]
fn scan_fours(a: (&[u32], &mut [u32]), b: (&[u32], &mut [u32])) -> (u32, u32) {
    let ((ia, oa), (ib, ob)) = (a, b);
    let n = ia.len().min(oa.len()).min(ib.len()).min(ob.len()) / 4 * 4;
    // SAFETY: SSE2 is part of x86-64's baseline; every load and store is of four values at
    // i + 4 ≤ n, and no slice is shorter than n.
    #[cfg(target_arch = "x86_64")]
    unsafe {
        use std::arch::x86_64::*;
        let scan = |v: __m128i, carry: __m128i| {
            let v = _mm_add_epi32(v, _mm_slli_si128::<4>(v));
            _mm_add_epi32(_mm_add_epi32(v, _mm_slli_si128::<8>(v)), carry)
        };
        let (mut ca, mut cb) = (_mm_setzero_si128(), _mm_setzero_si128());
        for i in (0..n).step_by(4) {
            let va = scan(_mm_loadu_si128(ia.as_ptr().add(i).cast()), ca);
            let vb = scan(_mm_loadu_si128(ib.as_ptr().add(i).cast()), cb);
            _mm_storeu_si128(oa.as_mut_ptr().add(i).cast(), va);
            _mm_storeu_si128(ob.as_mut_ptr().add(i).cast(), vb);
            (ca, cb) = (_mm_shuffle_epi32::<0xFF>(va), _mm_shuffle_epi32::<0xFF>(vb));
        }
        (_mm_cvtsi128_si32(ca) as u32, _mm_cvtsi128_si32(cb) as u32)
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let add4 = |a: [u32; 4], b: [u32; 4]| -> [u32; 4] {
            std::array::from_fn(|i| a[i].wrapping_add(b[i]))
        };
        let scan4 = |v: [u32; 4], carry: u32| {
            let v = add4(v, [0, v[0], v[1], v[2]]);
            add4(add4(v, [0, 0, v[0], v[1]]), [carry; 4])
        };
        let (mut ca, mut cb) = (0u32, 0u32);
        for i in (0..n).step_by(4) {
            let va = scan4(ia[i..i + 4].try_into().expect("four"), ca);
            let vb = scan4(ib[i..i + 4].try_into().expect("four"), cb);
            oa[i..i + 4].copy_from_slice(&va);
            ob[i..i + 4].copy_from_slice(&vb);
            (ca, cb) = (va[3], vb[3]);
        }
        (ca, cb)
    }
}

/// Window side in pixels for an image: `frac` of the shorter side, odd, between 3 and 255.
pub fn window_size(width: u32, height: u32, frac: f32) -> u32 {
    let w = (width.min(height) as f32 * frac).round() as u32;
    let w = w.clamp(3, 255);
    w | 1
}

/// Marks as [`FOREGROUND`] every pixel at least `offset` below the mean of the `window×window`
/// box around it whose box has a standard deviation of at least `min_std`; everything else,
/// including the one-pixel frame of the image (so every region's border is closed), is 0.
pub fn adaptive_threshold_into<C: super::Pixels>(
    img: &image::ImageBuffer<image::Luma<u8>, C>,
    window: u32,
    offset: f32,
    min_std: f32,
    scratch: &mut ThresholdScratch,
    out: &mut GrayImage,
) {
    adaptive_threshold_dark_into(img, window, offset, 0.0, min_std, scratch, out)
}

/// [`adaptive_threshold_into`] with an offset that shrinks in dark surroundings: where the box's
/// mean is below `dark_level` the offset is `offset × mean / dark_level` (0 = never), so that
/// on a dim card or in a shadow, where the marker's black is less than `offset` below the local
/// mean, it is still foreground.
pub fn adaptive_threshold_dark_into<C: super::Pixels>(
    img: &image::ImageBuffer<image::Luma<u8>, C>,
    window: u32,
    offset: f32,
    dark_level: f32,
    min_std: f32,
    scratch: &mut ThresholdScratch,
    out: &mut GrayImage,
) {
    let img = super::view(img);
    let job = Job {
        img: &img,
        window,
        offset,
        dark_level,
        min_std,
    };
    #[cfg(target_arch = "x86_64")]
    if crate::simd::enabled() {
        // SAFETY: the CPU has AVX2 (checked just above).
        return unsafe { threshold_avx2(job, scratch, out) };
    }
    threshold_impl(job, scratch, out, false)
}

/// What [`adaptive_threshold_into`] was asked, passed on to its two builds.
#[derive(Clone, Copy)]
struct Job<'a> {
    img: &'a super::GrayView<'a>,
    window: u32,
    offset: f32,
    dark_level: f32,
    min_std: f32,
}

/// The threshold compiled for AVX2: eight pixels per instruction in the test and the column
/// sums, about a quarter less time per frame than the SSE2 build (0.16 against 0.21–0.23 ms on
/// a 480×360 search image in the detector), and the same bytes (no FMA, so every float rounds
/// as in the baseline build).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn threshold_avx2(job: Job<'_>, scratch: &mut ThresholdScratch, out: &mut GrayImage) {
    threshold_impl(job, scratch, out, true)
}

#[inline(always)]
fn threshold_impl(job: Job<'_>, scratch: &mut ThresholdScratch, out: &mut GrayImage, wide: bool) {
    let Job {
        img,
        window,
        offset,
        dark_level,
        min_std,
    } = job;
    // Below a mean of `dark_level` the offset is offset·mean/dark_level: the pixel is foreground
    // when s − p·n > offset·s/dark_level as well. Without it, ∞ (∞·s is ∞, or NaN where s = 0:
    // both compare false).
    let inv_dark = if dark_level > 0.0 {
        1.0 / dark_level
    } else {
        f32::INFINITY
    };
    let (w, h) = img.dimensions();
    if out.dimensions() != (w, h) {
        *out = GrayImage::new(w, h);
    }
    let (wu, hu) = (w as usize, h as usize);
    if w < 3 || h < 3 {
        out.fill(0);
        return;
    }
    let r = (window.max(3) / 2) as usize;
    let px = img.as_raw();
    let o = &mut **out;
    // The frame is background; every inner pixel is written below.
    o[..wu].fill(0);
    o[(hu - 1) * wu..].fill(0);
    let off = offset.max(0.0);
    let min_var = min_std.max(0.0).powi(2);
    let sc = scratch;
    sc.col.clear();
    sc.col.resize(wu, 0);
    sc.col_sq.clear();
    sc.col_sq.resize(wu, 0);
    sc.cs.resize(wu + 1, 0);
    sc.cq.resize(wu + 1, 0);
    sc.zeros.resize(wu, 0);
    let row_of = |y: usize| &px[y * wu..][..wu];
    // Window rows for output row 1: [0, min(h, r + 2)).
    for y in 0..(r + 2).min(hu) {
        update_columns(&mut sc.col, &mut sc.col_sq, row_of(y), &sc.zeros, wide);
    }
    for y in 1..hu - 1 {
        if y >= 2 {
            // Rows y0..y1 with y0 = max(0, y − r), y1 = min(h, y + r + 1).
            let add = (y + r < hu).then(|| row_of(y + r));
            let sub = (y > r).then(|| row_of(y - r - 1));
            if add.is_some() || sub.is_some() {
                let (add, sub) = (add.unwrap_or(&sc.zeros), sub.unwrap_or(&sc.zeros));
                update_columns(&mut sc.col, &mut sc.col_sq, add, sub, wide);
            }
        }
        sc.prefix();
        let y0 = y.saturating_sub(r);
        let y1 = (y + r + 1).min(hu);
        let (cs, cq) = (&sc.cs, &sc.cq);
        let row = row_of(y);
        let orow = &mut o[y * wu..][..wu];
        orow[0] = 0;
        orow[wu - 1] = 0;
        let rows_n = (y1 - y0) as i32;
        // Columns whose window fits horizontally: xa..xb, one pixel count, a loop that
        // vectorises (below). In the others the frame cuts the window: x0 = max(0, x − r) and
        // x1 = min(w, x + r + 1). They are all the columns in the small-marker search's windows,
        // which are as wide as the threshold window, and tested one by one they made those
        // windows cost three times as much per pixel as the frame. Split where a cut starts or
        // stops (x = r + 1, x = w − r − 1), each run has one end fixed and the other moving with
        // x, so its sums are contiguous slices: loops the compiler can unroll.
        let xa = (r + 1).min(wu - 1);
        let xb = wu.saturating_sub(r + 1).max(xa);
        for xs in [1..xa, xb..wu - 1] {
            let (a, b) = (xs.start, xs.end);
            let (m1, m2) = ((r + 1).clamp(a, b), wu.saturating_sub(r + 1).clamp(a, b));
            for run in [a..m1.min(m2), m1.min(m2)..m1.max(m2), m1.max(m2)..b] {
                if run.is_empty() {
                    continue;
                }
                // A run below xa starts at x ≤ r; one from xb ends its window at the frame.
                let left_cut = run.start <= r;
                let right_cut = run.start + r + 1 >= wu;
                debug_assert!(left_cut || right_cut, "{run:?} lies in {xa}..{xb}");
                let (o, p) = (&mut orow[run.clone()], &row[run.clone()]);
                let (sw, qw) = (cs[wu], cq[wu]);
                if left_cut && right_cut {
                    // x0 = 0, x1 = w: the whole row.
                    let sums = run.map(|_| (sw, qw, wu));
                    judge_cut(o, p, sums, rows_n, off, off * inv_dark, min_var);
                } else if left_cut {
                    // x0 = 0 (and cs[0] = 0), x1 = x + r + 1.
                    let (hs, hq) = (&cs[run.start + r + 1..], &cq[run.start + r + 1..]);
                    let sums = hs
                        .iter()
                        .zip(hq)
                        .zip(run)
                        .map(|((&s, &q), x)| (s, q, x + r + 1));
                    judge_cut(o, p, sums, rows_n, off, off * inv_dark, min_var);
                } else {
                    // x0 = x − r, x1 = w.
                    let (ls, lq) = (&cs[run.start - r..], &cq[run.start - r..]);
                    let sums =
                        ls.iter().zip(lq).zip(run).map(|((&s, &q), x)| {
                            (sw.wrapping_sub(s), qw.wrapping_sub(q), wu + r - x)
                        });
                    judge_cut(o, p, sums, rows_n, off, off * inv_dark, min_var);
                }
            }
        }
        if xb > xa {
            let window_px = rows_n as usize * (2 * r + 1);
            let n = window_px as f32;
            let (off_n, var_n2) = (off * n, min_var * n * n);
            let off_dark = off * inv_dark;
            let lo = &cs[xa - r..xb - r];
            let hi = &cs[xa + r + 1..xb + r + 1];
            let lq = &cq[xa - r..xb - r];
            let hq = &cq[xa + r + 1..xb + r + 1];
            let rowp = &row[xa..xb];
            let run = |o: &mut [u8], sq_to_f32: fn(u32) -> f32| {
                for (i, o) in o.iter_mut().enumerate() {
                    let s = hi[i].wrapping_sub(lo[i]) as i32 as f32;
                    let q = sq_to_f32(hq[i].wrapping_sub(lq[i]));
                    let p = rowp[i] as f32;
                    let dark = (p * n + off_n < s) | (s - p * n > s * off_dark);
                    let busy = q * n - s * s >= var_n2;
                    *o = ((dark & busy) as u8).wrapping_neg();
                }
            };
            // SSE2 converts i32 to f32 in one instruction and u32 in several (a fifth of the
            // stage): a window's sum of squares fits an i32 up to 181×181 pixels.
            if window_px * 255 * 255 <= i32::MAX as usize {
                run(&mut orow[xa..xb], |v| v as i32 as f32);
            } else {
                run(&mut orow[xa..xb], |v| v as f32);
            }
        }
    }
}

/// Marks the pixels of `out` (grey levels `row`) whose threshold window the frame cuts, from each
/// one's box sum, box sum of squares and number of window columns (`sums`, wrapping as the
/// prefix sums do), with the test of the rest of the frame in its original integer-first order
/// (`off_dark` = offset / dark_level).
#[inline(always)]
fn judge_cut(
    out: &mut [u8],
    row: &[u8],
    sums: impl Iterator<Item = (u32, u32, usize)>,
    rows_n: i32,
    off: f32,
    off_dark: f32,
    min_var: f32,
) {
    for ((o, &p), (s, q, cols)) in out.iter_mut().zip(row).zip(sums) {
        let n = rows_n * cols as i32;
        let (s, q, p) = (s as i32, q as f32, p as i32);
        // p < mean − offset (or, in the dark, mean·(1 − offset/dark_level)), and
        // var·n² = q·n − s² ≥ min_std²·n².
        let dark = (((p * n) as f32 + off * n as f32) < (s as f32))
            | ((s - p * n) as f32 > s as f32 * off_dark);
        let nf = n as f32;
        let busy = q * nf - (s as f32) * (s as f32) >= min_var * nf * nf;
        *o = ((dark & busy) as u8).wrapping_neg();
    }
}

/// Allocating convenience over [`adaptive_threshold_into`].
pub fn adaptive_threshold(img: &GrayImage, window: u32, offset: f32, min_std: f32) -> GrayImage {
    let mut out = GrayImage::new(0, 0);
    adaptive_threshold_into(
        img,
        window,
        offset,
        min_std,
        &mut ThresholdScratch::default(),
        &mut out,
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dark_square_on_light_is_foreground_in_any_light_and_flat_noise_is_not() {
        for (dark, light) in [(10u8, 60u8), (200, 250), (0, 255)] {
            let img = GrayImage::from_fn(40, 40, |x, y| {
                let inside = (15..25).contains(&x) && (15..25).contains(&y);
                image::Luma([if inside { dark } else { light }])
            });
            let b = adaptive_threshold(&img, 15, 5.0, 5.0);
            assert_eq!(
                b.get_pixel(16, 16).0[0],
                FOREGROUND,
                "edge of square {dark}/{light}"
            );
            assert_eq!(b.get_pixel(5, 5).0[0], 0, "flat background {dark}/{light}");
            assert_eq!(b.get_pixel(30, 20).0[0], 0);
        }
        // Noise of ±3 around a flat grey: std below 5, so nothing is foreground.
        let noisy = GrayImage::from_fn(40, 40, |x, y| {
            image::Luma([(128 + (x * 7 + y * 13) % 7) as u8 - 3])
        });
        let b = adaptive_threshold(&noisy, 15, 1.0, 5.0);
        assert!(b.pixels().all(|p| p.0[0] == 0));
    }

    #[test]
    fn frame_is_background_and_tiny_images_do_not_panic() {
        let img = GrayImage::new(10, 10);
        let b = adaptive_threshold(&img, 3, 0.0, 0.0);
        assert!(b.pixels().all(|p| p.0[0] == 0));
        for (w, h) in [(0, 0), (1, 1), (2, 5), (3, 3)] {
            let b = adaptive_threshold(&GrayImage::new(w, h), 15, 5.0, 5.0);
            assert_eq!(b.dimensions(), (w, h));
        }
        assert_eq!(window_size(960, 720, 0.04), 29);
        assert_eq!(window_size(10, 10, 0.04), 3);
    }

    #[test]
    fn the_offset_shrinks_in_proportion_in_the_dark() {
        // Grey levels 0–59: below a mean of 48 the offset 10 becomes 10·mean/48, so a pixel is
        // foreground when it is under mean·(1 − 10/48) too; checked against a direct computation
        // everywhere, the frame-cut windows included, in the build the CPU runs.
        let img = GrayImage::from_fn(41, 29, |x, y| {
            let v = (x * 37 + y * 101 + (x * y) % 23) % 60;
            image::Luma([v as u8])
        });
        let mut counted = 0;
        for window in [3u32, 9, 17, 45] {
            let mut b = GrayImage::new(1, 1);
            let mut sc = ThresholdScratch::default();
            adaptive_threshold_dark_into(&img, window, 10.0, 48.0, 3.0, &mut sc, &mut b);
            let plain = adaptive_threshold(&img, window, 10.0, 3.0);
            let r = (window / 2) as i64;
            for y in 1..28i64 {
                for x in 1..40i64 {
                    let (mut n, mut s, mut q) = (0f64, 0f64, 0f64);
                    for yy in (y - r).max(0)..(y + r + 1).min(29) {
                        for xx in (x - r).max(0)..(x + r + 1).min(41) {
                            let v = img.get_pixel(xx as u32, yy as u32).0[0] as f64;
                            n += 1.0;
                            s += v;
                            q += v * v;
                        }
                    }
                    let mean = s / n;
                    let var = q / n - mean * mean;
                    let p = img.get_pixel(x as u32, y as u32).0[0] as f64;
                    let want = (p < mean - 10.0 * (mean / 48.0).min(1.0)) && var >= 9.0;
                    let got = b.get_pixel(x as u32, y as u32).0[0] == FOREGROUND;
                    assert_eq!(got, want, "window {window} at ({x}, {y})");
                    let was = plain.get_pixel(x as u32, y as u32).0[0] == FOREGROUND;
                    assert!(!was || got, "window {window} at ({x}, {y}): lost a pixel");
                    counted += (got && !was) as usize;
                }
            }
        }
        assert!(counted > 200, "only {counted} pixels gained in the dark");
    }

    #[test]
    fn matches_a_direct_computation_everywhere_including_the_edges() {
        let img = GrayImage::from_fn(37, 23, |x, y| {
            let v = (x * 53 + y * 197 + (x * y) % 31) % 256;
            image::Luma([v as u8])
        });
        for window in [3u32, 7, 15, 41] {
            let b = adaptive_threshold(&img, window, 4.0, 20.0);
            let r = (window / 2) as i64;
            for y in 1..22i64 {
                for x in 1..36i64 {
                    let (mut n, mut s, mut q) = (0f64, 0f64, 0f64);
                    for yy in (y - r).max(0)..(y + r + 1).min(23) {
                        for xx in (x - r).max(0)..(x + r + 1).min(37) {
                            let v = img.get_pixel(xx as u32, yy as u32).0[0] as f64;
                            n += 1.0;
                            s += v;
                            q += v * v;
                        }
                    }
                    let mean = s / n;
                    let var = q / n - mean * mean;
                    let p = img.get_pixel(x as u32, y as u32).0[0] as f64;
                    let want = p < mean - 4.0 && var >= 400.0;
                    let got = b.get_pixel(x as u32, y as u32).0[0] == FOREGROUND;
                    assert_eq!(got, want, "window {window} at ({x}, {y})");
                }
            }
        }
    }

    /// The AVX2 build and the baseline (SSE2) one give the same bytes, on images of every width
    /// modulo the vector sizes, windows cut by the frame and not, and all the grey levels. (The
    /// other tests check whichever build this CPU runs against exact box sums.)
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_and_baseline_builds_give_the_same_binary_image() {
        if !std::is_x86_feature_detected!("avx2") {
            eprintln!("no AVX2 on this CPU: only the baseline build runs");
            return;
        }
        let mut compared = 0usize;
        let mut foreground = 0usize;
        for (w, h) in [
            (3u32, 3u32),
            (17, 9),
            (33, 40),
            (64, 31),
            (101, 77),
            (480, 360),
        ] {
            let img = GrayImage::from_fn(w, h, |x, y| {
                let v = (x * 53 + y * 197 + (x * y) % 31 + (x / 5) * 70 + (y / 7) * 90) % 256;
                image::Luma([v as u8])
            });
            for window in [3u32, 15, 29, w.max(h) | 1, 255] {
                for (off, min_std, dark_level) in [
                    (0.0f32, 0.0f32, 0.0f32),
                    (10.0, 5.0, 0.0),
                    (3.5, 40.0, 0.0),
                    (10.0, 5.0, 48.0),
                ] {
                    let (mut a, mut b) = (GrayImage::new(0, 0), GrayImage::new(0, 0));
                    let mut sc = ThresholdScratch::default();
                    let view = crate::detect::view(&img);
                    let job = Job {
                        img: &view,
                        window,
                        offset: off,
                        dark_level,
                        min_std,
                    };
                    threshold_impl(job, &mut sc, &mut a, false);
                    // SAFETY: AVX2 is present (checked above).
                    unsafe { threshold_avx2(job, &mut sc, &mut b) };
                    assert!(
                        a == b,
                        "{w}x{h}, window {window}, offset {off}, std {min_std}"
                    );
                    compared += a.len();
                    foreground += a.iter().filter(|&&v| v == FOREGROUND).count();
                }
            }
        }
        assert!(
            compared > 2_000_000 && foreground > 100_000,
            "{compared}, {foreground}"
        );
    }

    /// The frame-cut columns are judged in runs (`judge_cut`); every pixel must come out as the
    /// per-pixel test in its integer-first order gives it, from exact box sums, on images
    /// narrower and wider than the window (as the small-marker search's windows are).
    #[test]
    fn frame_cut_windows_give_the_per_pixel_test_exactly() {
        let (off, min_std) = (10.0f32, 5.0f32);
        let mut compared = 0;
        for (w, h) in [
            (3u32, 3u32),
            (4, 9),
            (9, 7),
            (24, 30),
            (38, 40),
            (61, 17),
            (120, 94),
        ] {
            let img = GrayImage::from_fn(w, h, |x, y| {
                let v = (x * 53 + y * 197 + (x * y) % 31 + (x / 3) * 40) % 256;
                image::Luma([v as u8])
            });
            for window in [3u32, 5, 15, w.max(h) | 1, 2 * w.max(h) + 1, 255] {
                let b = adaptive_threshold(&img, window, off, min_std);
                let r = (window.max(3) / 2) as i64;
                let (wi, hi) = (w as i64, h as i64);
                for y in 1..hi - 1 {
                    for x in 1..wi - 1 {
                        let (mut n, mut s, mut q) = (0i32, 0i32, 0u32);
                        for yy in (y - r).max(0)..(y + r + 1).min(hi) {
                            for xx in (x - r).max(0)..(x + r + 1).min(wi) {
                                let v = img.get_pixel(xx as u32, yy as u32).0[0] as i32;
                                n += 1;
                                s += v;
                                q += (v * v) as u32;
                            }
                        }
                        let p = img.get_pixel(x as u32, y as u32).0[0] as i32;
                        let dark = ((p * n) as f32 + off * n as f32) < (s as f32);
                        let nf = n as f32;
                        let var_n2 = min_std * min_std * nf * nf;
                        let busy = q as f32 * nf - (s as f32) * (s as f32) >= var_n2;
                        let got = b.get_pixel(x as u32, y as u32).0[0] == FOREGROUND;
                        assert_eq!(got, dark && busy, "{w}x{h}, window {window}, ({x}, {y})");
                        compared += 1;
                    }
                }
            }
        }
        assert!(compared > 50_000, "{compared} pixels");
    }
}
