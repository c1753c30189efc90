//! The last word before a reading is reported: a forward model of the cells fitted to what was
//! sampled, which must rule out every single flipped bit. A wrong read is worse than a miss.

use super::{
    Certainty, DecodeParams, DecodeScratch, Decoded, Layout, Reject, QUIET_SPARE_MIN_CELL_PX,
};

/// A reading is reported only when the sampled cells rule out every single flipped bit: under
/// the forward model of `explain`, every data cell's certainty reaches `min_certainty` and
/// `certainty_z` times its spread under the fit's residual noise. Otherwise it is
/// [`Reject::Uncertain`]: the deblurring picks the reading whose least certain cell is most
/// certain among several blurs, so a misregistered or badly blurred marker can reach
/// `min_margin` with a cell of the wrong colour; the forward model, fitted to the cells as
/// sampled, cannot explain that cell.
pub(super) fn confirm(
    best: Result<Decoded, Reject>,
    lay: Layout,
    prm: &DecodeParams,
    s: &mut DecodeScratch,
) -> Result<Decoded, Reject> {
    let Ok(mut d) = best else {
        return best;
    };
    let DecodeScratch {
        grid, tmp, bits, ..
    } = s;
    // The template of the reading: its data bits in the order `judge` collects them.
    bits.clear();
    for r in 1..lay.h - 1 {
        for c in 1..lay.w - 1 {
            bits.push(d.bits.get((r - 1) as usize, (c - 1) as usize));
        }
    }
    let fit = explain(grid, lay, bits, prm, tmp);
    match fit {
        Some(c) => {
            d.certainty = c;
            if c.min >= prm.min_certainty && c.z >= prm.certainty_z {
                Ok(d)
            } else {
                Err(Reject::Uncertain)
            }
        }
        None => Err(Reject::Uncertain),
    }
}

/// Whether the reading `bits` (with a black border and a white quiet zone) explains the
/// sampled `grid` well enough that no single data cell could be the other colour.
///
/// The forward model: the reading's template (0 black, 1 white; the outer ring as sampled,
/// scaled between the border's and the quiet zone's means) seen through a 3×3 kernel over the
/// cells that is fitted, not assumed (its nine weights take in defocus, motion along any
/// direction, and the shift that corners a fraction of a cell off give the samples), plus an
/// offset that varies linearly over the marker and a gain on the cell's own weight that does too
/// (a shadow): fourteen parameters, fitted by least squares to every cell of the quiet zone and
/// the marker. Flipping data cell `j` changes the prediction of the cells around it by the
/// kernel's weights; the fit gets worse by `Δ = ‖k‖² − 2δ⟨r, k⟩` (`r` the residuals, `δ` the
/// flip's sign). The cell's certainty is `Δ / ‖k‖²`: 1 when the residuals say nothing about it,
/// 0 when the other colour would fit as well, negative when it would fit better. Its spread
/// under residual noise of σ is `2σ / ‖k‖`. `None` when the fit is degenerate (no contrast, a
/// singular system, a kernel that darkens white).
pub(super) fn explain(
    grid: &[f32],
    lay: Layout,
    bits: &[bool],
    prm: &DecodeParams,
    tmp: &mut Vec<f32>,
) -> Option<Certainty> {
    const P: usize = 14;
    let (gw, gh) = (lay.gw, lay.gh);
    let (w, h) = (lay.w, lay.h);
    // The template in `tmp`.
    tmp.clear();
    tmp.resize(gw * gh, 0.0);
    let (mut dk, mut nd, mut lt, mut nl) = (0f32, 0f32, 0f32, 0f32);
    for r in -1..=h {
        for c in -1..=w {
            let v = grid[lay.idx(c, r)];
            if lay.is_border(c, r) {
                dk += v;
                nd += 1.0;
            } else if lay.is_quiet(c, r) {
                lt += v;
                nl += 1.0;
            }
        }
    }
    let (dk, lt) = (dk / nd.max(1.0), lt / nl.max(1.0));
    if lt - dk < 1.0 {
        return None;
    }
    let mut k = 0;
    for r in -2..h + 2 {
        for c in -2..w + 2 {
            let i = lay.idx(c, r);
            tmp[i] = if r == -2 || c == -2 || r == h + 1 || c == w + 1 {
                ((grid[i] - dk) / (lt - dk)).clamp(0.0, 1.0)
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
    let t = |c: i32, r: i32| tmp[lay.idx(c, r)] as f64;
    // u and v centred and scaled to about ±1.
    let (cu, cv) = (w as f64 / 2.0, h as f64 / 2.0);
    let scale = 2.0 / (w.max(h) as f64 + 2.0);
    let uv = |c: i32, r: i32| ((c as f64 + 0.5 - cu) * scale, (r as f64 + 0.5 - cv) * scale);
    // Features: the offset plane, the nine cells of the 3×3 neighbourhood (the kernel, in
    // row-major order of the offset), and the cell's own value times u and v (the shading).
    let feats = |c: i32, r: i32| -> [f64; P] {
        let (u, v) = uv(c, r);
        let t0 = t(c, r);
        let mut f = [0f64; P];
        f[0] = 1.0;
        f[1] = u;
        f[2] = v;
        for dr in -1..=1 {
            for dc in -1..=1 {
                f[(3 + (dr + 1) * 3 + (dc + 1)) as usize] = t(c + dc, r + dr);
            }
        }
        f[12] = u * t0;
        f[13] = v * t0;
        f
    };
    // Normal equations (row-major, both triangles).
    let mut ata = [0f64; P * P];
    let mut beta = [0f64; P];
    let mut n = 0usize;
    for r in -1..=h {
        for c in -1..=w {
            let f = feats(c, r);
            let g = grid[lay.idx(c, r)] as f64;
            for (a, (&fa, row)) in f.iter().zip(ata.chunks_exact_mut(P)).enumerate() {
                beta[a] += fa * g;
                for (x, &fb) in row.iter_mut().zip(&f) {
                    *x += fa * fb;
                }
            }
            n += 1;
        }
    }
    if !crate::detect::lsq::cholesky_solve(&mut ata, &mut beta, P) {
        return None;
    }
    // The weight of offset (dc, dr), the cell's own with its shading at (c, r).
    let kern = |dc: i32, dr: i32, c: i32, r: i32| -> f32 {
        let k = beta[(3 + (dr + 1) * 3 + (dc + 1)) as usize];
        if (dc, dr) == (0, 0) {
            let (u, v) = uv(c, r);
            (k + beta[12] * u + beta[13] * v) as f32
        } else {
            k as f32
        }
    };
    if [(0, 0), (w - 1, 0), (0, h - 1), (w - 1, h - 1)]
        .iter()
        .any(|&(c, r)| kern(0, 0, c, r) <= 0.0)
    {
        return None;
    }
    // Residuals and their spread; the quiet cells allowed to be dark (as in `judge`) are left
    // out of it.
    let spare = if lay.cell_px >= QUIET_SPARE_MIN_CELL_PX {
        ((1.0 - prm.quiet_min_light.clamp(0.0, 1.0)) * (2 * (w + h) + 4) as f32) as usize
    } else {
        0
    };
    let mut res = vec![0f32; gw * gh];
    let mut quiet_r: Vec<f32> = Vec::with_capacity(2 * (w + h) as usize + 4);
    let mut ss = 0f64;
    for r in -1..=h {
        for c in -1..=w {
            let i = lay.idx(c, r);
            let f = feats(c, r);
            let pred: f64 = (0..P).map(|a| beta[a] * f[a]).sum();
            let e = grid[i] - pred as f32;
            res[i] = e;
            if lay.is_quiet(c, r) {
                quiet_r.push(e * e);
            } else {
                ss += (e * e) as f64;
            }
        }
    }
    quiet_r.sort_by(f32::total_cmp);
    let kept = quiet_r.len().saturating_sub(spare);
    ss += quiet_r[..kept].iter().map(|&v| v as f64).sum::<f64>();
    let dof = (n - (quiet_r.len() - kept)).saturating_sub(P).max(1);
    let sigma = (ss / dof as f64).sqrt() as f32;
    // The contrast: what a white cell adds to its own level at the centre, with its neighbours'.
    let full =
        (3..12).map(|k| beta[k] as f32).sum::<f32>() - beta[7] as f32 + kern(0, 0, w / 2, h / 2);
    let mut cert = Certainty {
        min: f32::INFINITY,
        z: f32::INFINITY,
        rms: sigma / full.max(1e-3),
    };
    let mut j = 0;
    for r in 1..h - 1 {
        for c in 1..w - 1 {
            let white = bits.get(j).copied().unwrap_or(false);
            j += 1;
            let delta = if white { -1.0 } else { 1.0 };
            let (mut num, mut den) = (0f32, 0f32);
            // Flipping the cell changes the prediction of cell (c, r) − offset by the offset's
            // weight.
            for dr in -1..=1 {
                for dc in -1..=1 {
                    let (ci, ri) = (c - dc, r - dr);
                    let sk = kern(dc, dr, ci, ri);
                    num += sk * res[lay.idx(ci, ri)];
                    den += sk * sk;
                }
            }
            let den = den.max(1e-6);
            let certainty = 1.0 - 2.0 * delta * num / den;
            cert.min = cert.min.min(certainty);
            cert.z = cert.z.min(certainty * den.sqrt() / (2.0 * sigma.max(1e-3)));
        }
    }
    Some(cert)
}
