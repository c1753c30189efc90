//! How the simulated drone's moves go wrong, as a real Tello's do: the scenario's `[drift]` table.
//!
//! A Tello dead-reckons with its downward camera (optical flow scaled by the time-of-flight
//! height) and its gyro, so a move is not flown exactly as commanded:
//! - **scale**: the distance flown is off by a fraction (`forward 100` flies 95–105 cm at ±5 %);
//! - **yaw**: the heading at the end of every move and turn is off by up to a few degrees;
//! - **lateral**: the track bends sideways by a fraction of the distance flown;
//! - **hover**: position hold wanders slowly by a few centimetres.
//!
//! Each error is a bias drawn once per run plus noise drawn per move. The bias stands for what
//! stays the same over one flight over one floor: the optical-flow scale depends on the floor's
//! texture and on the height estimate, the gyro on its calibration. The noise stands for what
//! changes from move to move: braking overshoot, air currents, the controller settling. Evidence
//! for both: users who fly a rectangle back to the start land "a couple cm off" the take-off
//! point (DJITelloPy issue #109), which a pure scale bias would not do since opposite sides
//! cancel, so there is per-move noise; and an AR.Drone 2 user measured 4 m moves ending at
//! 4.3–4.6 m with no constant error rate (Parrot developer forum, "AR Drone 2 - distance
//! mission"), a large bias with a spread around it. The issue's figure (moves off by 5–10 %)
//! sets the bound. See `docs/simulator.md` for the defaults and how to turn drift off.
//!
//! Draws come from the scenario's seed on their own ChaCha stream, so a run repeats exactly and
//! drift shifts none of the fault streams' draws (nor they its).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::StandardNormal;
use serde::{Deserialize, Serialize};

use super::pose::{BodyMove, Path, MAX_HEIGHT_M, MIN_HEIGHT_M};

/// The `[drift]` table: how large each error may get. Zeros (or `enabled = false`) fly every
/// move exactly, as tests that check exact poses need.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DriftSpec {
    /// Off flies every command exactly as commanded (whatever the numbers below say).
    pub enabled: bool,
    /// Largest distance error of one move, as a fraction of the distance: 0.05 = ±5 %.
    pub scale: f64,
    /// Largest heading error at the end of one move or turn (degrees).
    pub yaw_deg: f64,
    /// Largest sideways error of one move, as a fraction of the distance flown: 0.03 = 3 cm
    /// to the side per metre.
    pub lateral: f64,
    /// Share of each bound that is a bias fixed for the whole run; the rest is noise drawn per
    /// move. 0 = every move independent, 1 = every move off by the same amount.
    pub bias_share: f64,
    /// Largest wander of the position hold while hovering (m), over about half a minute.
    pub hover_m: f64,
}

impl Default for DriftSpec {
    fn default() -> Self {
        DriftSpec {
            enabled: true,
            scale: 0.05,
            yaw_deg: 2.0,
            lateral: 0.03,
            bias_share: 0.5,
            hover_m: 0.02,
        }
    }
}

impl DriftSpec {
    /// No drift: every move exact.
    pub fn off() -> DriftSpec {
        DriftSpec {
            enabled: false,
            ..DriftSpec::default()
        }
    }

    /// Whether moves are flown exactly (disabled, or every bound zero).
    pub fn is_off(&self) -> bool {
        !self.enabled
            || (self.scale == 0.0
                && self.yaw_deg == 0.0
                && self.lateral == 0.0
                && self.hover_m == 0.0)
    }

    /// Checks every number; the message names the key at fault and its range.
    pub fn validate(&self) -> Result<(), String> {
        let checks: [(&str, f64, f64, &str); 5] = [
            ("scale", self.scale, 0.5, " (a fraction: 0.05 = ±5 %)"),
            ("yaw_deg", self.yaw_deg, 30.0, " degrees"),
            (
                "lateral",
                self.lateral,
                0.5,
                " (a fraction of the distance flown)",
            ),
            ("bias_share", self.bias_share, 1.0, ""),
            ("hover_m", self.hover_m, 1.0, " m"),
        ];
        for (key, v, max, unit) in checks {
            if !(v.is_finite() && (0.0..=max).contains(&v)) {
                return Err(format!(
                    "drift.{key} must be between 0 and {max}{unit}, got {v}"
                ));
            }
        }
        Ok(())
    }
}

/// The errors of one move: what the drone flew differs from the command by these.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct MoveError {
    /// Fractional distance error: the drone flies (1 + scale) × the commanded distance.
    pub scale: f64,
    /// Heading error at the end of the move (degrees, clockwise).
    pub yaw_deg: f64,
    /// Sideways error per metre flown (positive = to the right of the track).
    pub lateral: f64,
}

impl MoveError {
    /// One body-frame move as flown with these errors; `share` (0..1) is how much of the
    /// move's heading error has built up by then.
    ///
    /// The horizontal track turns by atan(lateral), so the sideways error is exactly `lateral`
    /// times the distance along the track; vertical travel also drifts sideways by `lateral`
    /// per metre; every distance grows by (1 + scale).
    pub fn apply_to(&self, m: &BodyMove, share: f64) -> BodyMove {
        let g = 1.0 + self.scale;
        let (s, c) = self.lateral.atan().sin_cos();
        BodyMove {
            forward: g * (m.forward * c - m.right * s),
            right: g * (m.forward * s + m.right * c + self.lateral * m.up),
            up: g * m.up,
            turn_deg: m.turn_deg + self.yaw_deg * share,
        }
    }

    /// The path as flown: each waypoint's move from the start with these errors, the heading
    /// error building up along the waypoints.
    pub fn apply(&self, path: &Path) -> Path {
        let moves = path.moves();
        let Some(&start) = path.waypoints.first() else {
            return path.clone();
        };
        let last = moves.len().saturating_sub(1).max(1) as f64;
        let flown: Vec<BodyMove> = moves
            .iter()
            .enumerate()
            .map(|(i, m)| self.apply_to(m, i as f64 / last))
            .collect();
        Path::from_moves(start, &flown)
    }
}

impl MoveError {
    /// The path as flown, as the simulator flies a move: [`MoveError::apply`], heights kept
    /// between the floor margin and the ceiling after the start. Public for studies that fly
    /// many moves without the simulator's clock and sockets (the approach test's rig): with
    /// [`super::pose::path_for`] and [`Drift::next_move`] they fly exactly what it would.
    pub fn fly(&self, path: &Path) -> Path {
        let mut flown = self.apply(path);
        for w in flown.waypoints.iter_mut().skip(1) {
            w.z = w.z.clamp(MIN_HEIGHT_M, MAX_HEIGHT_M);
        }
        flown
    }
}

/// The seeded source of every drift error in one run. The simulator draws one
/// [`Drift::next_move`] per movement in the order received, so `Drift::new(&scenario.drift,
/// scenario.seed)` replays a run's errors offline (for studies that need many flights).
pub struct Drift {
    spec: DriftSpec,
    rng: ChaCha8Rng,
    bias: MoveError,
    /// Hover wander per world axis: angular frequency (rad/s) and phase.
    wander: [(f64, f64); 2],
}

/// ChaCha stream of the drift draws (the fault streams use stream 0 of their own seeds).
const DRIFT_STREAM: u64 = 0x0064_7269_6674; // "drift"

impl Drift {
    pub fn new(spec: &DriftSpec, seed: u64) -> Drift {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        rng.set_stream(DRIFT_STREAM);
        let mut drift = Drift {
            spec: spec.clone(),
            rng,
            bias: MoveError::default(),
            wander: [(0.0, 0.0); 2],
        };
        if spec.is_off() {
            return drift;
        }
        let b = spec.bias_share;
        let mut uniform = |bound: f64| bound * (2.0 * drift.rng.random::<f64>() - 1.0);
        drift.bias = MoveError {
            scale: uniform(b * spec.scale),
            yaw_deg: uniform(b * spec.yaw_deg),
            lateral: uniform(b * spec.lateral),
        };
        for axis in 0..2 {
            // Periods of 20–40 s: slow enough to look like position hold, not like wind.
            let period = 20.0 + 20.0 * drift.rng.random::<f64>();
            let phase = std::f64::consts::TAU * drift.rng.random::<f64>();
            drift.wander[axis] = (std::f64::consts::TAU / period, phase);
        }
        drift
    }

    pub fn spec(&self) -> &DriftSpec {
        &self.spec
    }

    /// The run's bias (zero when drift is off).
    pub fn bias(&self) -> MoveError {
        self.bias
    }

    /// A standard normal draw cut at ±2: bounded, but shaped like the noise it stands for.
    fn truncated_normal(&mut self) -> f64 {
        loop {
            let z: f64 = self.rng.sample(StandardNormal);
            if z.abs() <= 2.0 {
                return z;
            }
        }
    }

    /// The errors of the next move: the bias plus noise with σ = half the remaining bound, so
    /// that |error| never exceeds the bound.
    pub fn next_move(&mut self) -> MoveError {
        if self.spec.is_off() {
            return MoveError::default();
        }
        let noise = 1.0 - self.spec.bias_share;
        let (zs, zy, zl) = (
            self.truncated_normal(),
            self.truncated_normal(),
            self.truncated_normal(),
        );
        let s = &self.spec;
        MoveError {
            scale: self.bias.scale + zs * noise * s.scale / 2.0,
            yaw_deg: self.bias.yaw_deg + zy * noise * s.yaw_deg / 2.0,
            lateral: self.bias.lateral + zl * noise * s.lateral / 2.0,
        }
    }

    /// The hover wander's offset (world x, y, in m) at simulated time `t`: the position hold
    /// moves the drone by the change of this between two instants.
    pub fn hover_offset(&self, t: f64) -> (f64, f64) {
        if self.spec.is_off() {
            return (0.0, 0.0);
        }
        let a = self.spec.hover_m / 2.0;
        let [(wx, px), (wy, py)] = self.wander;
        (a * (wx * t + px).sin(), a * (wy * t + py).sin())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tello::sim::pose::{path_for, Pose};

    fn mean_std(v: &[f64]) -> (f64, f64) {
        let n = v.len() as f64;
        let m = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
        (m, var.sqrt())
    }

    #[test]
    fn off_flies_exactly_and_draws_nothing() {
        for spec in [
            DriftSpec::off(),
            DriftSpec {
                scale: 0.0,
                yaw_deg: 0.0,
                lateral: 0.0,
                hover_m: 0.0,
                ..DriftSpec::default()
            },
        ] {
            assert!(spec.is_off());
            let mut d = Drift::new(&spec, 3);
            assert_eq!(d.bias(), MoveError::default());
            for _ in 0..10 {
                assert_eq!(d.next_move(), MoveError::default());
            }
            assert_eq!(d.hover_offset(12.5), (0.0, 0.0));
        }
        assert!(!DriftSpec::default().is_off());
    }

    #[test]
    fn an_error_bends_scales_and_turns_a_move_by_exactly_its_amounts() {
        let e = MoveError {
            scale: 0.05,
            yaw_deg: 2.0,
            lateral: 0.03,
        };
        let start = Pose::new(1.0, 1.0, 1.0, 90.0);
        let path = path_for(&"forward 100".parse().unwrap(), start, 0.8).unwrap();
        let flown = start.body_move_to(&e.apply(&path).end());
        assert!((flown.horizontal() - 1.05).abs() < 1e-12, "{flown:?}");
        assert!((flown.right / flown.forward - 0.03).abs() < 1e-12);
        assert!((flown.turn_deg - 2.0).abs() < 1e-12);
        assert!(flown.up.abs() < 1e-12);
        // A turn only gains the heading error; up gains scale and drifts sideways.
        let turn = e.apply(&path_for(&"ccw 90".parse().unwrap(), start, 0.8).unwrap());
        assert!((turn.end().yaw_deg - 2.0).abs() < 1e-12 && turn.end().distance(&start) < 1e-12);
        let up = start.body_move_to(
            &e.apply(&path_for(&"up 50".parse().unwrap(), start, 0.8).unwrap())
                .end(),
        );
        assert!((up.up - 0.525).abs() < 1e-12 && (up.right - 0.525 * 0.03).abs() < 1e-12);
        // go (x forward, y left): the whole displacement is scaled.
        let go = path_for(&"go 60 80 0 50".parse().unwrap(), start, 0.8).unwrap();
        let g = start.body_move_to(&e.apply(&go).end());
        assert!((g.horizontal() - 1.05).abs() < 1e-12, "{g:?}");
        // A curve's heading error builds up along its waypoints.
        let curve = path_for(&"curve 100 100 0 200 0 0 30".parse().unwrap(), start, 0.8).unwrap();
        let yaws: Vec<f64> = e
            .apply(&curve)
            .waypoints
            .iter()
            .map(|w| w.yaw_deg)
            .collect();
        assert_eq!(yaws.len(), 3);
        assert!((yaws[1] - 91.0).abs() < 1e-12 && (yaws[2] - 92.0).abs() < 1e-12);
    }

    #[test]
    fn per_move_noise_spreads_as_set_and_never_passes_the_bound() {
        // All noise, no bias: the mean is 0 and σ is a quarter of the bound (cut at 2σ,
        // a normal's σ shrinks by 12 %).
        let spec = DriftSpec {
            bias_share: 0.0,
            ..DriftSpec::default()
        };
        let mut d = Drift::new(&spec, 11);
        let draws: Vec<MoveError> = (0..2000).map(|_| d.next_move()).collect();
        for (name, bound, values) in [
            (
                "scale",
                spec.scale,
                draws.iter().map(|e| e.scale).collect::<Vec<_>>(),
            ),
            (
                "yaw",
                spec.yaw_deg,
                draws.iter().map(|e| e.yaw_deg).collect(),
            ),
            (
                "lateral",
                spec.lateral,
                draws.iter().map(|e| e.lateral).collect(),
            ),
        ] {
            let (m, s) = mean_std(&values);
            let sigma = bound / 2.0 * 0.88;
            assert!(
                m.abs() < 3.0 * sigma / (values.len() as f64).sqrt(),
                "{name} mean {m}"
            );
            assert!((s / sigma - 1.0).abs() < 0.08, "{name} σ {s} vs {sigma}");
            assert!(
                values.iter().all(|v| v.abs() <= bound),
                "{name} past ±{bound}"
            );
            // The spread reaches well out towards the bound.
            assert!(values.iter().any(|v| v.abs() > 0.8 * bound), "{name}");
        }
    }

    #[test]
    fn the_bias_is_fixed_per_run_and_spread_over_runs() {
        let spec = DriftSpec::default();
        let biases: Vec<MoveError> = (0..400)
            .map(|seed| Drift::new(&spec, seed).bias())
            .collect();
        let scale: Vec<f64> = biases.iter().map(|b| b.scale).collect();
        let bound = spec.bias_share * spec.scale;
        assert!(scale.iter().all(|v| v.abs() <= bound));
        let (m, s) = mean_std(&scale);
        // Uniform on ±bound: σ = bound / √3.
        assert!(m.abs() < 0.15 * bound && (s / (bound / 3f64.sqrt()) - 1.0).abs() < 0.1);
        // Within a run, moves scatter around the run's bias and stay within the bound.
        let mut d = Drift::new(&spec, 5);
        let bias = d.bias();
        let moves: Vec<f64> = (0..400).map(|_| d.next_move().scale).collect();
        let (m, _) = mean_std(&moves);
        assert!((m - bias.scale).abs() < 0.002, "{m} vs {}", bias.scale);
        assert!(moves.iter().all(|v| v.abs() <= spec.scale));
        // All bias: every move the same.
        let mut same = Drift::new(
            &DriftSpec {
                bias_share: 1.0,
                ..spec.clone()
            },
            5,
        );
        let first = same.next_move();
        assert!((0..20).all(|_| same.next_move() == first));
    }

    #[test]
    fn the_same_seed_draws_the_same_errors() {
        let spec = DriftSpec::default();
        let run = |seed| {
            let mut d = Drift::new(&spec, seed);
            (0..50).map(|_| d.next_move()).collect::<Vec<_>>()
        };
        assert_eq!(run(9), run(9));
        assert_ne!(run(9), run(10));
    }

    #[test]
    fn the_hover_wander_stays_within_its_bound() {
        let spec = DriftSpec::default();
        let d = Drift::new(&spec, 2);
        let (x0, y0) = d.hover_offset(0.0);
        let mut widest: f64 = 0.0;
        for i in 0..6000 {
            let (x, y) = d.hover_offset(i as f64 * 0.01);
            widest = widest.max((x - x0).abs()).max((y - y0).abs());
        }
        assert!(widest <= spec.hover_m + 1e-12, "{widest}");
        assert!(widest > 0.2 * spec.hover_m, "it does wander: {widest}");
    }

    #[test]
    fn out_of_range_settings_name_their_key() {
        assert!(DriftSpec::default().validate().is_ok());
        for (spec, key) in [
            (
                DriftSpec {
                    scale: 0.9,
                    ..DriftSpec::default()
                },
                "drift.scale",
            ),
            (
                DriftSpec {
                    yaw_deg: -1.0,
                    ..DriftSpec::default()
                },
                "drift.yaw_deg",
            ),
            (
                DriftSpec {
                    lateral: f64::NAN,
                    ..DriftSpec::default()
                },
                "drift.lateral",
            ),
            (
                DriftSpec {
                    bias_share: 1.5,
                    ..DriftSpec::default()
                },
                "drift.bias_share",
            ),
            (
                DriftSpec {
                    hover_m: 3.0,
                    ..DriftSpec::default()
                },
                "drift.hover_m",
            ),
        ] {
            let e = spec.validate().unwrap_err();
            assert!(e.contains(key), "{e}");
        }
    }
}
