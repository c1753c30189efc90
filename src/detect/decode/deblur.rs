//! Undoing the camera's blur on the sampled cell grid: a separable three-tap Gaussian between
//! neighbouring cells, inverted exactly per line, and the pair of axis blurs that best explains
//! a tentative reading. A blurred camera mixes neighbouring cells, which for small markers is
//! what makes a lone white cell read grey.

use super::{Layout, Plane};

/// `erf` to about 1e-7 (Abramowitz and Stegun 7.1.26), enough for blur weights.
pub(super) fn erf(x: f32) -> f32 {
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let y = 1.0
        - (((((1.061_405_4 * t - 1.453_152_1) * t) + 1.421_413_8) * t - 0.284_496_74) * t
            + 0.254_829_6)
            * t
            * (-x * x).exp();
    y.copysign(x)
}

/// Weights `(w0, w1)` with which a cell and each of its two neighbours along one axis reach the
/// cell's centre sample under a Gaussian blur of `sigma` cells (normalised so w0 + 2·w1 = 1).
pub fn blur_weights(sigma: f32) -> (f32, f32) {
    if sigma.is_nan() || sigma <= 0.01 {
        return (1.0, 0.0);
    }
    let k = 1.0 / (sigma * std::f32::consts::SQRT_2);
    let c = erf(0.5 * k);
    let n = 0.5 * (erf(1.5 * k) - c);
    let s = c + 2.0 * n;
    (c / s, n / s)
}

/// Undoes a three-tap blur `(w1, w0, w1)` along a strided line of `len` values in place: solves
/// `w1·x[i−1] + w0·x[i] + w1·x[i+1] = y[i]` for the inner values, the two end values staying as
/// given (they are the boundary). Thomas algorithm; `tmp` holds its factors.
pub(super) fn unblur_line(
    v: &mut [f32],
    start: usize,
    step: usize,
    len: usize,
    w: (f32, f32),
    tmp: &mut [f32],
) {
    let (w0, w1) = w;
    if w1 == 0.0 || len < 3 {
        return;
    }
    let at = |i: usize| start + i * step;
    let n = len - 2;
    // Forward sweep over the inner values 1..=n; the boundaries move to the right-hand side.
    let mut prev_c = 0.0f32;
    let mut prev_d = 0.0f32;
    for k in 0..n {
        let i = k + 1;
        let mut d = v[at(i)];
        if k == 0 {
            d -= w1 * v[at(0)];
        }
        if k == n - 1 {
            d -= w1 * v[at(len - 1)];
        }
        let (a, c) = (
            if k == 0 { 0.0 } else { w1 },
            if k == n - 1 { 0.0 } else { w1 },
        );
        let m = w0 - a * prev_c;
        let ck = c / m;
        let dk = (d - a * prev_d) / m;
        tmp[k] = ck;
        tmp[n + k] = dk;
        prev_c = ck;
        prev_d = dk;
    }
    // Back substitution.
    let mut x = tmp[2 * n - 1];
    v[at(n)] = x;
    for k in (0..n - 1).rev() {
        x = tmp[n + k] - tmp[k] * x;
        v[at(k + 1)] = x;
    }
}

/// `grid` deblurred into `out`: rows by the three-tap blur `w.0` (along the marker's x), then
/// columns by `w.1`, the outer ring as boundary.
pub(super) fn unblur_grid(
    grid: &[f32],
    out: &mut Vec<f32>,
    lay: Layout,
    w: ((f32, f32), (f32, f32)),
    tmp: &mut [f32],
) {
    let (gw, gh) = (lay.gw, lay.gh);
    out.clear();
    out.extend_from_slice(grid);
    if w.0 .1 > 0.0 {
        for r in 0..gh {
            unblur_line(out, r * gw, 1, gw, w.0, tmp);
        }
    }
    if w.1 .1 > 0.0 {
        for c in 1..gw - 1 {
            unblur_line(out, c, gw, gh, w.1, tmp);
        }
    }
}

/// The blurs along x and y (from `sigmas`) under which the tentative reading (data `bits`,
/// black border, white quiet zone, the outer ring as sampled) best predicts the sampled grid,
/// each candidate's grey levels fitted by least squares. `None` when nothing fits.
pub(super) fn fit_axis_blurs(
    grid: &[f32],
    lay: Layout,
    bits: &[bool],
    dark: Plane,
    light: Plane,
    sigmas: &[f32],
    work: &mut Vec<f32>,
) -> Option<(f32, f32)> {
    let (gw, gh) = (lay.gw, lay.gh);
    let (w, h) = (lay.w, lay.h);
    // The template: 0 black, 1 white; the outer ring from its samples, normalised and clamped.
    let mut t = vec![0f32; gw * gh];
    let mut k = 0;
    for r in -2..h + 2 {
        for c in -2..w + 2 {
            let i = lay.idx(c, r);
            t[i] = if r == -2 || c == -2 || r == h + 1 || c == w + 1 {
                let (u, v) = (c as f32 + 0.5, r as f32 + 0.5);
                let (d, l) = (dark.at(u, v), light.at(u, v));
                ((grid[i] - d) / (l - d).max(1e-3)).clamp(0.0, 1.0)
            } else if lay.is_quiet(c, r) {
                1.0
            } else if lay.is_border(c, r) {
                0.0
            } else {
                let b = bits.get(k).copied().unwrap_or(false);
                k += 1;
                b as u8 as f32
            };
        }
    }
    let mut best: Option<(f32, f32, f32)> = None;
    // The template blurred along x depends on the x blur alone: once per x blur, not per pair.
    let mut xb = vec![0f32; gw * gh];
    for &su in sigmas {
        let wu = blur_weights(su);
        xb.copy_from_slice(&t);
        for (out, src) in xb.chunks_exact_mut(gw).zip(t.chunks_exact(gw)) {
            for (c, o) in out.iter_mut().enumerate().take(gw - 1).skip(1) {
                *o = wu.1 * (src[c - 1] + src[c + 1]) + wu.0 * src[c];
            }
        }
        for &sv in sigmas {
            let wv = blur_weights(sv);
            // Then along y.
            work.clear();
            work.extend_from_slice(&xb);
            for c in 1..gw - 1 {
                for r in 1..gh - 1 {
                    let i = r * gw + c;
                    work[i] = wv.1 * (xb[i - gw] + xb[i + gw]) + wv.0 * xb[i];
                }
            }
            // Least-squares grey levels a + b·p over the quiet zone and everything inside.
            let (mut n, mut sp, mut sg, mut spp, mut spg, mut sgg) =
                (0f64, 0f64, 0f64, 0f64, 0f64, 0f64);
            for r in -1..=h {
                for c in -1..=w {
                    let i = lay.idx(c, r);
                    let (p, g) = (work[i] as f64, grid[i] as f64);
                    n += 1.0;
                    sp += p;
                    sg += g;
                    spp += p * p;
                    spg += p * g;
                    sgg += g * g;
                }
            }
            let var_p = spp - sp * sp / n;
            if var_p <= 1e-9 {
                continue;
            }
            let cov = spg - sp * sg / n;
            let res = (sgg - sg * sg / n - cov * cov / var_p) as f32;
            if cov > 0.0 && best.is_none_or(|b| res < b.0) {
                best = Some((res, su, sv));
            }
        }
    }
    best.map(|b| (b.1, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unblurring_inverts_the_three_tap_blur_exactly() {
        let (w0, w1) = blur_weights(0.45);
        assert!((w0 + 2.0 * w1 - 1.0).abs() < 1e-6 && w1 > 0.1 && w0 > 2.0 * w1);
        assert_eq!(blur_weights(0.0), (1.0, 0.0));
        assert!((erf(0.5) - 0.520_499_9).abs() < 1e-6 && (erf(-2.0) + 0.995_322_3).abs() < 1e-6);
        let truth: Vec<f32> = (0..12).map(|i| ((i * 7 + 3) % 5) as f32 * 40.0).collect();
        let mut v = truth.clone();
        for i in 1..11 {
            v[i] = w1 * truth[i - 1] + w0 * truth[i] + w1 * truth[i + 1];
        }
        let mut tmp = vec![0.0; 24];
        unblur_line(&mut v, 0, 1, 12, (w0, w1), &mut tmp);
        for (a, b) in v.iter().zip(&truth) {
            assert!((a - b).abs() < 1e-3, "{v:?} vs {truth:?}");
        }
    }
}
