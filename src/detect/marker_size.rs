//! The printed size of a marker, in metres, as every command and mission file takes it: one
//! check, so that `--marker-size 20` (centimetres meant) is refused everywhere with the same
//! words instead of flying to a 20 m marker.

/// Sizes taken as metres (the outer edge of the black border): a 1 cm stamp to a 2 m poster.
/// Anything larger is far likelier a size in centimetres or millimetres than a real marker.
pub const PLAUSIBLE_M: (f64, f64) = (0.01, 2.0);

/// A marker size that is not a plausible number of metres; its text suggests the size meant.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
#[error("{}", explain(*.0))]
pub struct MarkerSizeError(pub f64);

/// `m` when it is a plausible size in metres ([`PLAUSIBLE_M`]).
pub fn check(m: f64) -> Result<f64, MarkerSizeError> {
    if m.is_finite() && (PLAUSIBLE_M.0..=PLAUSIBLE_M.1).contains(&m) {
        Ok(m)
    } else {
        Err(MarkerSizeError(m))
    }
}

/// Why `m` is refused, and what it most likely meant: a value of 2 to 100 reads as centimetres,
/// 100 to 200 as either, 200 to 2000 as millimetres.
pub fn explain(m: f64) -> String {
    let (lo, hi) = PLAUSIBLE_M;
    let head = format!(
        "{m} is not a plausible marker size: sizes are in metres ({lo} to {hi}, the outer edge of the black border)"
    );
    let metres = |v: f64| {
        // Two decimals at least ("0.20"), more only when they carry digits ("0.075").
        let s = format!("{v:.4}");
        let t = s.trim_end_matches('0');
        match t.find('.') {
            Some(dot) if t.len() - dot - 1 < 2 => format!("{v:.2}"),
            _ => t.to_string(),
        }
    };
    let guess = if !m.is_finite() || m <= 0.0 {
        None
    } else if m > hi && m <= 100.0 {
        Some(metres(m / 100.0))
    } else if m > 100.0 && m <= 200.0 {
        Some(format!(
            "{} ({m} cm) or {} ({m} mm)",
            metres(m / 100.0),
            metres(m / 1000.0)
        ))
    } else if m > 200.0 && m <= 2000.0 {
        Some(metres(m / 1000.0))
    } else {
        None
    };
    match guess {
        Some(g) => format!("{head}; did you mean {g}?"),
        None => head,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn metres_pass_and_centimetres_are_named() {
        let mut checked = 0;
        for ok in [0.01, 0.2, 0.15, 1.0, 2.0] {
            assert_eq!(check(ok), Ok(ok));
            checked += 1;
        }
        for (bad, says) in [
            (20.0, "did you mean 0.20?"),
            (15.0, "did you mean 0.15?"),
            (7.5, "did you mean 0.075?"),
            (150.0, "did you mean 1.50 (150 cm) or 0.15 (150 mm)?"),
            (500.0, "did you mean 0.50?"),
        ] {
            let e = check(bad).unwrap_err().to_string();
            assert!(e.contains("metres") && e.contains(says), "{bad}: {e}");
            checked += 1;
        }
        for bad in [0.0, -0.2, 0.005, f64::NAN, f64::INFINITY, 1e6] {
            let e = check(bad).unwrap_err().to_string();
            assert!(
                e.contains("metres") && !e.contains("did you mean"),
                "{bad}: {e}"
            );
            checked += 1;
        }
        assert_eq!(checked, 16);
    }
}
