//! The simulator's world, read from TOML: markers, the drone's start, light, background, the
//! faults to inject and how moves drift. Everything has a default, so a scenario file only says
//! what differs.
//!
//! World frame: metres, z up; yaw is a compass heading in degrees, clockwise seen from above,
//! 0 = facing +y, 90 = facing +x (the same sense as the Tello's `cw`).

use std::path::Path;

use serde::{Deserialize, Serialize};

pub use super::drift::DriftSpec;
pub use super::faults::FaultSpec;
use super::pose::{Pose, MAX_HEIGHT_M};
use crate::grid::{BitGrid, GridSize};
use crate::tello::command::{parse_unchecked, Command};

/// Farthest a start or a marker may be from the origin (m): a large hall, not a typo.
const WORLD_M: f64 = 1000.0;
/// Largest printed marker (m).
const MAX_MARKER_M: f64 = 10.0;

/// A scenario could not be read or makes no sense.
#[derive(Debug, thiserror::Error)]
pub enum ScenarioError {
    #[error("cannot read scenario {path}: {source}")]
    Read {
        path: String,
        #[source]
        source: std::io::Error,
    },
    #[error("scenario {path} is not valid TOML for a scenario: {message}")]
    Parse { path: String, message: String },
    #[error("scenario marker '{name}': {message}")]
    Marker { name: String, message: String },
    #[error("scenario: {0}")]
    Invalid(String),
}

/// One printed marker standing in the world.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MarkerSpec {
    /// The pattern's name (as in the pattern set / mission).
    pub name: String,
    /// Data cells as `0`/`1`, row-major from the printed top-left (white space ignored). When
    /// absent, the bits are looked up by name with [`Scenario::resolve_patterns`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bits: Option<String>,
    /// Data cells per side; taken from the bits (square) when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rows: Option<usize>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cols: Option<usize>,
    /// Side of the black border's outer edge (m).
    pub size_m: f64,
    /// Centre of the marker (m).
    pub position: [f64; 3],
    /// Compass direction the printed face looks toward (degrees): a marker with yaw 180
    /// faces a drone that looks along yaw 0.
    #[serde(default)]
    pub yaw_deg: f64,
    /// Tilt back from vertical (degrees; 90 = lying face up).
    #[serde(default)]
    pub pitch_deg: f64,
    /// In-plane rotation of the print, clockwise as seen from the front (degrees).
    #[serde(default)]
    pub roll_deg: f64,
    /// White quiet zone around the border, in cells.
    #[serde(default = "default_quiet")]
    pub quiet_cells: u32,
    /// The card is put up only once the drone has completed this command (wire text, e.g.
    /// `"forward 60"`): markers shown in turn, one step at a time. Always there when absent.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub show_after: Option<String>,
    /// The card is taken away once the drone has completed this command.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hide_after: Option<String>,
}

fn default_quiet() -> u32 {
    2
}

impl MarkerSpec {
    /// Whether the card is up, given the commands the drone has completed so far.
    pub fn shown(&self, completed: &[Command]) -> bool {
        let done = |t: &Option<String>| {
            t.as_deref()
                .and_then(|t| parse_unchecked(t).ok())
                .is_some_and(|c| completed.contains(&c))
        };
        (self.show_after.is_none() || done(&self.show_after)) && !done(&self.hide_after)
    }

    /// The marker's bits, if given or resolved.
    pub fn grid(&self) -> Result<Option<BitGrid>, ScenarioError> {
        let Some(bits) = &self.bits else {
            return Ok(None);
        };
        let err = |message: String| ScenarioError::Marker {
            name: self.name.clone(),
            message,
        };
        let n = bits.chars().filter(|c| *c == '0' || *c == '1').count();
        let (rows, cols) = match (self.rows, self.cols) {
            (Some(r), Some(c)) => (r, c),
            (Some(r), None) => (r, n.checked_div(r).unwrap_or(0)),
            (None, Some(c)) => (n.checked_div(c).unwrap_or(0), c),
            (None, None) => {
                let side = (n as f64).sqrt().round() as usize;
                (side, side)
            }
        };
        let size = GridSize::new(rows, cols).map_err(|e| err(e.to_string()))?;
        BitGrid::parse(size, bits)
            .map(Some)
            .map_err(|e| err(format!("{e} (give rows × cols bits of 0 and 1)")))
    }
}

/// Light on the scene (passed to the renderer).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LightingSpec {
    /// Multiplies intensities (1 = as printed).
    pub gain: f64,
    /// Added to intensities, in 0..255 units.
    pub offset: f64,
    /// Relative gain change per pixel along image x and y, from the image centre (as
    /// `render::Lighting`), e.g. 0.0005 makes the right edge 24 % brighter at 960 px.
    pub gradient: [f64; 2],
}

impl Default for LightingSpec {
    fn default() -> Self {
        LightingSpec {
            gain: 1.0,
            offset: 0.0,
            gradient: [0.0, 0.0],
        }
    }
}

/// What is behind the markers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BackgroundSpec {
    #[default]
    Flat,
    Clutter,
    PaperOnTable,
    TvDistractor,
}

/// The drone at the start.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DroneSpec {
    pub start: Pose,
    /// Battery at the start (%).
    pub battery: f64,
    /// Takeoff is refused below this (%).
    pub min_takeoff_battery: f64,
    /// Flips are refused below this (%), as on the real drone.
    pub min_flip_battery: f64,
    /// Battery drain while the motors run (% per simulated minute).
    pub drain_flying_per_min: f64,
    /// Battery drain on the ground in SDK mode (% per simulated minute).
    pub drain_idle_per_min: f64,
    /// Height after takeoff (m).
    pub takeoff_height_m: f64,
}

impl Default for DroneSpec {
    fn default() -> Self {
        DroneSpec {
            start: Pose::default(),
            battery: 90.0,
            min_takeoff_battery: 10.0,
            min_flip_battery: 50.0,
            drain_flying_per_min: 8.0,
            drain_idle_per_min: 0.5,
            takeoff_height_m: 0.8,
        }
    }
}

/// Camera rendering extras.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CameraSpec {
    /// Gaussian noise σ (0..255 units).
    pub noise_sigma: f64,
    /// Blur σ (pixels); 0 by default because it costs about as much as the rest of a frame.
    pub blur_sigma: f64,
    /// Render through the realistic Tello camera (`render::Realism::tello` without its own
    /// compression, the stream's H.264 being the real thing): sensor noise drawn per frame in
    /// place of `noise_sigma`, slight defocus, vignetting, and at 960×720 the calibrated lens
    /// with its distortion. Off by default: it costs several milliseconds per frame.
    pub realistic: bool,
}

impl Default for CameraSpec {
    fn default() -> Self {
        CameraSpec {
            // Sensor noise makes frames dearer to encode; 1 level is enough to keep the
            // detector honest.
            noise_sigma: 1.0,
            // Blur costs about as much as the rest of a frame; the encoder softens edges anyway.
            blur_sigma: 0.0,
            realistic: false,
        }
    }
}

/// A whole scenario.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Scenario {
    /// Seed of every random choice (faults, noise), so a run can be repeated.
    pub seed: u64,
    pub drone: DroneSpec,
    pub lighting: LightingSpec,
    pub background: BackgroundSpec,
    pub camera: CameraSpec,
    pub faults: FaultSpec,
    /// How far moves go wrong (on by default, as on a real Tello).
    pub drift: DriftSpec,
    pub markers: Vec<MarkerSpec>,
}

impl Default for Scenario {
    fn default() -> Self {
        Scenario::builtin()
    }
}

impl MarkerSpec {
    /// An upright card `size_m` across, always up, its bits looked up by name
    /// ([`Scenario::resolve_patterns`]): centre at `position`, its face toward compass `yaw_deg`.
    pub fn card(name: &str, size_m: f64, position: [f64; 3], yaw_deg: f64) -> MarkerSpec {
        MarkerSpec {
            name: name.to_string(),
            bits: None,
            rows: None,
            cols: None,
            size_m,
            position,
            yaw_deg,
            pitch_deg: 0.0,
            roll_deg: 0.0,
            quiet_cells: default_quiet(),
            show_after: None,
            hide_after: None,
        }
    }
}

fn marker(
    name: &str,
    position: [f64; 3],
    yaw_deg: f64,
    show_after: Option<&str>,
    hide_after: Option<&str>,
) -> MarkerSpec {
    MarkerSpec {
        show_after: show_after.map(str::to_string),
        hide_after: hide_after.map(str::to_string),
        ..MarkerSpec::card(name, 0.2, position, yaw_deg)
    }
}

impl Scenario {
    /// The built-in course for the default mission (take off, forward 60, go over, turn 180°,
    /// go around, flip, land). The drone starts at the origin facing +y. Each marker is a card
    /// 1 m ahead of the camera at the pose where its step starts, facing the drone, put up once
    /// the step before it is done and taken away once its own step is done, so exactly one
    /// unfired marker is in view at a time and the order cannot be mixed up. Marker bits are
    /// looked up by name ([`Scenario::resolve_patterns`]) from the mission's pattern set.
    pub fn builtin() -> Scenario {
        let drone = DroneSpec::default();
        // The camera is 5 cm above the drone's reference point.
        let eye = drone.takeoff_height_m + 0.05;
        Scenario {
            seed: 1,
            drone,
            lighting: LightingSpec::default(),
            background: BackgroundSpec::Flat,
            camera: CameraSpec::default(),
            faults: FaultSpec::default(),
            drift: DriftSpec::default(),
            markers: vec![
                // On the ground at the start, facing +y.
                marker("takeoff", [0.0, 1.0, 0.2], 180.0, None, Some("takeoff")),
                // Airborne at (0, 0, 0.8).
                marker(
                    "forward",
                    [0.0, 1.0, eye],
                    180.0,
                    Some("takeoff"),
                    Some("forward 60"),
                ),
                // At (0, 0.6, 0.8).
                marker(
                    "go-over",
                    [0.0, 1.6, eye],
                    180.0,
                    Some("forward 60"),
                    Some("down 30"),
                ),
                // At (0, 1.2, 0.8).
                marker(
                    "turn",
                    [0.0, 2.2, eye],
                    180.0,
                    Some("down 30"),
                    Some("cw 180"),
                ),
                // At (0, 1.2, 0.8) facing −y.
                marker(
                    "go-around",
                    [0.0, 0.2, eye],
                    0.0,
                    Some("cw 180"),
                    Some("right 30"),
                ),
                // At (0, 0.6, 0.8) facing −y.
                marker(
                    "flip",
                    [0.0, -0.4, eye],
                    0.0,
                    Some("right 30"),
                    Some("flip f"),
                ),
                marker("land", [0.0, -0.4, eye], 0.0, Some("flip f"), None),
            ],
        }
    }

    /// The card course for the built-in `course` mission (`pilot::Mission::course`): four cards
    /// at the corners of a 2.5 m square flown clockwise, each 2.5 m ahead of the drone when the
    /// one before it is done and it has turned 90° right, facing it, at the height of the
    /// camera after take-off. Approached to 80 cm, the four stops are (0, 1.7), (1.7, 1.7),
    /// (1.7, 0) and the start, (0, 0), where the drone lands facing −x ([`Scenario::course_end`]).
    /// The cards stay up (only the take-off card goes after take-off): from each stop only the
    /// next card is within the camera's 55° field of view, the others 56° or more off its axis.
    pub fn course() -> Scenario {
        let drone = DroneSpec::default();
        let eye = drone.takeoff_height_m + 0.05;
        Scenario {
            seed: 1,
            markers: vec![
                marker("takeoff", [0.0, 1.0, 0.2], 180.0, None, Some("takeoff")),
                marker("card-1", [0.0, 2.5, eye], 180.0, None, None),
                marker("card-2", [2.5, 1.7, eye], -90.0, None, None),
                marker("card-3", [1.7, -0.8, eye], 0.0, None, None),
                marker("land", [-0.8, 0.0, eye], 90.0, None, None),
            ],
            drone,
            ..Scenario::builtin()
        }
    }

    /// Where the `course` ends when flown right: on the ground at the start, facing −x (the
    /// last card's stop, 80 cm in front of it).
    pub fn course_end() -> Pose {
        Pose::new(0.0, 0.0, 0.0, -90.0)
    }

    /// Reads a scenario file.
    pub fn load(path: &Path) -> Result<Scenario, ScenarioError> {
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read {
            path: path.display().to_string(),
            source,
        })?;
        Self::from_toml_str(&text).map_err(|e| match e {
            ScenarioError::Parse { message, .. } => ScenarioError::Parse {
                path: path.display().to_string(),
                message,
            },
            other => other,
        })
    }

    /// Parses and checks a scenario.
    pub fn from_toml_str(text: &str) -> Result<Scenario, ScenarioError> {
        let s: Scenario = toml::from_str(text).map_err(|e| ScenarioError::Parse {
            path: "(text)".into(),
            message: e.to_string(),
        })?;
        s.validate()?;
        Ok(s)
    }

    /// The scenario as TOML, with a word on what the `[drift]` table does.
    pub fn to_toml_string(&self) -> String {
        let text = toml::to_string_pretty(self).unwrap_or_default();
        text.replacen(
            "\n[drift]\n",
            "\n# Move errors: distance ±scale, heading ±yaw_deg, sideways ±lateral per metre, a\n\
             # bias_share of each fixed per run; enabled = false flies every move exactly.\n\
             # See docs/simulator.md.\n[drift]\n",
            1,
        )
    }

    /// Checks numbers and marker bits; every error names its key.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.faults.validate().map_err(ScenarioError::Invalid)?;
        self.drift.validate().map_err(ScenarioError::Invalid)?;
        let d = &self.drone;
        let pose = &d.start;
        // Bounds a room or a field can hold: a number far outside them is a typo, and would
        // make the simulated flight meaningless (a take-off to 1e30 m takes forever).
        let within = |key: &str, v: f64, lo: f64, hi: f64, unit: &str| {
            if v.is_finite() && (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(ScenarioError::Invalid(format!(
                    "{key} must be between {lo} and {hi} {unit}, got {v}"
                )))
            }
        };
        within("drone.start.x", pose.x, -WORLD_M, WORLD_M, "m")?;
        within("drone.start.y", pose.y, -WORLD_M, WORLD_M, "m")?;
        within("drone.start.z", pose.z, 0.0, MAX_HEIGHT_M, "m")?;
        within(
            "drone.start.yaw_deg",
            pose.yaw_deg,
            -360.0,
            360.0,
            "degrees",
        )?;
        within("drone.battery", d.battery, 0.0, 100.0, "%")?;
        within(
            "drone.min_takeoff_battery",
            d.min_takeoff_battery,
            0.0,
            100.0,
            "%",
        )?;
        within(
            "drone.min_flip_battery",
            d.min_flip_battery,
            0.0,
            100.0,
            "%",
        )?;
        within(
            "drone.takeoff_height_m",
            d.takeoff_height_m,
            0.1,
            MAX_HEIGHT_M,
            "m",
        )?;
        within(
            "drone.drain_flying_per_min",
            d.drain_flying_per_min,
            0.0,
            100.0,
            "% per minute",
        )?;
        within(
            "drone.drain_idle_per_min",
            d.drain_idle_per_min,
            0.0,
            100.0,
            "% per minute",
        )?;
        for m in &self.markers {
            let merr = |message: &str| {
                Err(ScenarioError::Marker {
                    name: m.name.clone(),
                    message: message.to_string(),
                })
            };
            if !(m.size_m.is_finite() && m.size_m > 0.0 && m.size_m <= MAX_MARKER_M) {
                return merr(&format!(
                    "size_m must be a positive number of metres, at most {MAX_MARKER_M}"
                ));
            }
            if !m
                .position
                .iter()
                .all(|v| v.is_finite() && v.abs() <= WORLD_M)
            {
                return merr(&format!(
                    "position must be finite numbers within {WORLD_M} m of the origin"
                ));
            }
            if ![m.yaw_deg, m.pitch_deg, m.roll_deg]
                .iter()
                .all(|v| v.is_finite() && v.abs() <= 360.0)
            {
                return merr("yaw_deg, pitch_deg and roll_deg must be between -360 and 360");
            }
            m.grid()?;
            for t in [&m.show_after, &m.hide_after].into_iter().flatten() {
                if let Err(e) = parse_unchecked(t) {
                    return merr(&format!(
                        "show_after/hide_after '{t}' is not an SDK command: {e}"
                    ));
                }
            }
        }
        Ok(())
    }

    /// Fills in the bits of markers that name a pattern, e.g. from the mission's pattern set.
    /// Returns the names that were not found (those markers are not drawn).
    pub fn resolve_patterns(&mut self, lookup: impl Fn(&str) -> Option<BitGrid>) -> Vec<String> {
        let mut missing = Vec::new();
        for m in &mut self.markers {
            if m.bits.is_some() {
                continue;
            }
            match lookup(&m.name) {
                Some(g) => {
                    m.rows = Some(g.rows());
                    m.cols = Some(g.cols());
                    m.bits = Some(g.to_bit_string());
                }
                None => missing.push(m.name.clone()),
            }
        }
        missing
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_round_trips_through_toml() {
        let s = Scenario::builtin();
        s.validate().unwrap();
        let text = s.to_toml_string();
        assert!(
            text.contains("# Move errors") && text.contains("\n[drift]\n"),
            "{text}"
        );
        let again = Scenario::from_toml_str(&text).unwrap();
        assert_eq!(again, s);
    }

    #[test]
    fn a_small_file_overrides_only_what_it_says() {
        let s = Scenario::from_toml_str(
            r#"
            seed = 7
            background = "tv_distractor"
            [drone]
            battery = 12
            [faults]
            loss = 0.05
            [drift]
            scale = 0.1
            [[markers]]
            name = "a"
            bits = "1010 0101 1010 0101"
            size_m = 0.3
            position = [0, 2, 1]
            yaw_deg = 180
            show_after = "takeoff"
            "#,
        )
        .unwrap();
        assert_eq!(s.seed, 7);
        assert_eq!(s.drone.battery, 12.0);
        assert_eq!(s.drone.min_takeoff_battery, 10.0);
        assert_eq!(s.faults.loss, 0.05);
        assert_eq!(s.drift.scale, 0.1);
        assert_eq!(s.drift.yaw_deg, DriftSpec::default().yaw_deg);
        assert!(s.drift.enabled);
        assert_eq!(s.background, BackgroundSpec::TvDistractor);
        let g = s.markers[0].grid().unwrap().unwrap();
        assert_eq!((g.rows(), g.cols()), (4, 4));
        assert!(g.get(0, 0) && !g.get(0, 1));
        let m = &s.markers[0];
        assert!(!m.shown(&[]));
        assert!(m.shown(&[Command::Takeoff]));
    }

    #[test]
    fn the_builtin_course_shows_one_card_at_a_time() {
        let s = Scenario::builtin();
        let steps = [
            "takeoff",
            "forward 60",
            "up 30",
            "forward 60",
            "down 30",
            "cw 180",
            "left 30",
            "forward 60",
            "right 30",
            "flip f",
            "land",
        ];
        let mut done: Vec<Command> = Vec::new();
        let shown = |done: &[Command]| -> Vec<String> {
            s.markers
                .iter()
                .filter(|m| m.shown(done))
                .map(|m| m.name.clone())
                .collect()
        };
        let mut seen = vec![shown(&done)];
        for t in steps {
            done.push(t.parse().unwrap());
            seen.push(shown(&done));
        }
        for v in &seen {
            assert!(v.len() <= 1, "{seen:?}");
        }
        let order: Vec<String> = seen.into_iter().flatten().fold(Vec::new(), |mut acc, n| {
            if acc.last() != Some(&n) {
                acc.push(n);
            }
            acc
        });
        assert_eq!(
            order,
            [
                "takeoff",
                "forward",
                "go-over",
                "turn",
                "go-around",
                "flip",
                "land"
            ]
        );
    }

    #[test]
    fn bad_scenarios_are_clear_errors() {
        let e = Scenario::from_toml_str("[faults]\nloss = 2.0").unwrap_err();
        assert!(e.to_string().contains("between 0 and 1"), "{e}");
        let e = Scenario::from_toml_str("[drone]\nbatery = 3").unwrap_err();
        assert!(e.to_string().contains("batery"), "{e}");
        let e = Scenario::from_toml_str("[drift]\nyaw_deg = 90").unwrap_err();
        assert!(e.to_string().contains("drift.yaw_deg"), "{e}");
        let e = Scenario::from_toml_str("[drift]\nlateal = 0.1").unwrap_err();
        assert!(e.to_string().contains("lateal"), "{e}");
        let e = Scenario::from_toml_str(
            "[[markers]]\nname = \"x\"\nbits = \"0101\"\nsize_m = 0.2\nposition = [0,0,0]",
        )
        .unwrap_err();
        assert!(e.to_string().contains("'x'"), "{e}");
        let e =
            Scenario::from_toml_str("[[markers]]\nname = \"y\"\nsize_m = -1\nposition = [0,0,0]")
                .unwrap_err();
        assert!(e.to_string().contains("size_m"), "{e}");
    }

    #[test]
    fn numbers_outside_a_room_are_refused_by_name() {
        let cases = [
            ("[drone]\ntakeoff_height_m = 1e30", "drone.takeoff_height_m"),
            ("[drone]\ntakeoff_height_m = 0.05", "drone.takeoff_height_m"),
            (
                "[drone.start]\nx = 0\ny = 0\nz = 1e9\nyaw_deg = 0",
                "drone.start.z",
            ),
            (
                "[drone.start]\nx = 5e3\ny = 0\nz = 0\nyaw_deg = 0",
                "drone.start.x",
            ),
            ("[drone]\nmin_flip_battery = 200", "drone.min_flip_battery"),
            (
                "[drone]\ndrain_flying_per_min = 1e12",
                "drone.drain_flying_per_min",
            ),
            (
                "[[markers]]\nname = \"m\"\nbits = \"0101100101101001\"\nrows = 4\ncols = 4\n\
                 size_m = 0.2\nposition = [1e9, 0, 0]",
                "position",
            ),
            (
                "[[markers]]\nname = \"m\"\nbits = \"0101100101101001\"\nrows = 4\ncols = 4\n\
                 size_m = 1e6\nposition = [1, 0, 0]",
                "size_m",
            ),
        ];
        for (toml, key) in cases {
            let e = Scenario::from_toml_str(toml).expect_err(toml);
            assert!(e.to_string().contains(key), "{toml}: {e}");
        }
        assert_eq!(cases.len(), 8);
        // The limits themselves are accepted.
        Scenario::from_toml_str("[drone]\ntakeoff_height_m = 30\nbattery = 100").unwrap();
    }

    #[test]
    fn a_missing_file_is_named() {
        let e = Scenario::load(Path::new("/nonexistent/course.toml")).unwrap_err();
        assert!(e.to_string().contains("/nonexistent/course.toml"), "{e}");
    }

    #[test]
    fn patterns_are_resolved_by_name() {
        let mut s = Scenario::builtin();
        let g = BitGrid::filled(GridSize::DEFAULT, true);
        let missing = s.resolve_patterns(|n| (n != "flip").then(|| g.clone()));
        assert_eq!(missing, ["flip"]);
        assert_eq!(s.markers[0].grid().unwrap().unwrap(), g);
        s.validate().unwrap();
    }
}
