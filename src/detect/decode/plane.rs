//! The light over a marker, as a plane: the dark level is fitted to the border cells and the
//! light level to the quiet zone, so a shadow across the marker does not move the split.

/// A grey level varying linearly over the marker plane, `a + b·u + c·v`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane {
    /// Grey level at the marker's centre.
    pub a: f32,
    /// Change per marker unit along u (columns).
    pub b: f32,
    /// Change per marker unit along v (rows).
    pub c: f32,
}

impl Plane {
    /// The level at marker coordinates `(u, v)` (cells).
    pub fn at(&self, u: f32, v: f32) -> f32 {
        self.a + self.b * u + self.c * v
    }

    /// Least-squares plane through `(u, v, level)` samples; a constant (their mean) when the
    /// samples do not span the plane.
    pub fn fit(pts: &[(f32, f32, f32)]) -> Plane {
        let n = pts.len().max(1) as f64;
        let mean = pts.iter().map(|p| p.2 as f64).sum::<f64>() / n;
        let (mu, mv) = (
            pts.iter().map(|p| p.0 as f64).sum::<f64>() / n,
            pts.iter().map(|p| p.1 as f64).sum::<f64>() / n,
        );
        let (mut suu, mut suv, mut svv, mut su, mut sv) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for &(u, v, m) in pts {
            let (du, dv, dm) = (u as f64 - mu, v as f64 - mv, m as f64 - mean);
            suu += du * du;
            suv += du * dv;
            svv += dv * dv;
            su += du * dm;
            sv += dv * dm;
        }
        let det = suu * svv - suv * suv;
        if pts.len() < 3 || det.abs() < 1e-9 {
            return Plane {
                a: mean as f32,
                b: 0.0,
                c: 0.0,
            };
        }
        let b = (su * svv - sv * suv) / det;
        let c = (sv * suu - su * suv) / det;
        Plane {
            a: (mean - b * mu - c * mv) as f32,
            b: b as f32,
            c: c as f32,
        }
    }

    /// Sum of squared residuals of the samples about the plane.
    pub fn residual(&self, pts: &[(f32, f32, f32)]) -> f32 {
        pts.iter()
            .map(|&(u, v, m)| (m - self.at(u, v)).powi(2))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plane_fit_recovers_a_gradient() {
        let pts: Vec<(f32, f32, f32)> = (0..20)
            .map(|i| {
                let (u, v) = ((i % 5) as f32, (i / 5) as f32);
                (u, v, 10.0 + 2.0 * u - 3.0 * v)
            })
            .collect();
        let p = Plane::fit(&pts);
        assert!((p.at(7.0, 2.0) - (10.0 + 14.0 - 6.0)).abs() < 1e-3);
        assert_eq!(Plane::fit(&[(1.0, 1.0, 5.0)]).at(9.0, 9.0), 5.0);
    }
}
