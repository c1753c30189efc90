//! Missions: which SDK commands each pattern triggers, and how many frames must agree.
//!
//! ```toml
//! name = "my course"
//! # Optional: a pattern file. A [[pattern]] without `bits` takes them from it by name, and
//! # the file's other patterns are still recognised, bound to nothing.
//! patterns = "patterns.toml"
//! size = "10x10"            # grid of inline patterns when there is no file (default 10x10)
//!
//! once = false             # optional; true: every pattern fires at most once per flight
//! marker_size = 0.2        # optional; printed size of the markers (m, outer edge of the black
//!                          # border): sightings then carry their pose, and approach can fly
//!
//! [vote]                    # optional; a pattern fires when seen in `need` of the last `window` frames
//! need = 3
//! window = 5
//!
//! [[pattern]]
//! name = "takeoff"
//! bits = "1001100011 0100111110 ..."   # row-major, 1 = white
//! commands = ["takeoff"]
//! once = true               # optional; overrides the mission's `once` for this pattern
//!
//! [[pattern]]
//! name = "card"
//! bits = "..."
//! marker_size = 0.15        # optional; overrides the mission's for this pattern
//! commands = ["approach 80", "cw 90"]   # fly to 80 cm in front of it, then turn
//!
//! [[pattern]]
//! name = "spare"            # recognised, flies nothing
//! commands = []
//! ```
//!
//! Commands are checked when the mission loads (SDK ranges, and only flight, speed and read
//! commands: a mission must not switch off the video or the motors), so a typo is found on the
//! ground, not in the air. A sequence cannot end in the air by accident either: `takeoff` may
//! only start one, and nothing but reads may follow `land`.
//!
//! Besides SDK commands a sequence may hold the actions that fly by the marker's pose
//! ([`Action`], see [`super::approach`]): `approach CM` (stop CM cm in front of the marker that
//! fired, centred on it and facing it), `align` (turn to face it squarely) and `center` (move
//! sideways and up or down until it is centred). They need the marker's printed size
//! (`marker_size`, for the mission or the pattern).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

pub use super::action::{Action, ActionError, APPROACH_CM};

use super::vote::VoteConfig;
use crate::grid::{BitGrid, GridSize};
use crate::hopfield::{NamedPattern, PatternSet};
use crate::tello::Command;

/// What a mission says for one pattern, in mission order.
#[derive(Debug, Clone, PartialEq)]
pub struct Binding {
    pub name: String,
    /// What the pattern flies, in order: SDK commands and pose-guided actions.
    pub commands: Vec<Action>,
    /// Fires at most once per flight (the pattern's `once`, else the mission's).
    pub once: bool,
    /// Printed size of the marker (m, the outer edge of the black border), when known: the
    /// pattern's `marker_size`, else the mission's.
    pub marker_size: Option<f64>,
}

/// Marker sizes a mission may give (m): a stamp to a wall poster.
pub const MARKER_SIZE_M: (f64, f64) = (0.01, 10.0);

/// A loaded, checked mission.
#[derive(Debug, Clone, PartialEq)]
pub struct Mission {
    pub name: String,
    pub vote: VoteConfig,
    /// Every pattern the recognizer knows; index `i` is bound to `bindings[i]`.
    pub patterns: PatternSet,
    pub bindings: Vec<Binding>,
}

/// Why a mission could not be loaded; each says what to change.
#[derive(Debug, thiserror::Error)]
pub enum MissionError {
    #[error("cannot read mission file {path}: {source} (check the path; 'hopdrone mission show > my.toml' writes the default mission to start from)")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("mission file {path} is not valid: {message}")]
    Toml { path: String, message: String },
    #[error("mission pattern file: {0}")]
    Patterns(#[from] crate::hopfield::HopfieldError),
    #[error("mission pattern '{name}' has no bits and the pattern file has no pattern of that name (it has: {known})")]
    UnknownPattern { name: String, known: String },
    #[error("mission pattern '{name}' has no bits: give `bits = \"…\"` or a `patterns = \"FILE\"` that holds it")]
    NoBits { name: String },
    #[error("mission pattern '{name}': {message}")]
    BadPattern { name: String, message: String },
    #[error("mission pattern '{name}', command '{text}': {message}")]
    BadCommand {
        name: String,
        text: String,
        message: String,
    },
    #[error("mission pattern '{name}': {message}")]
    BadSequence { name: String, message: String },
    #[error("mission vote: {0}")]
    BadVote(String),
    #[error("mission {what}: marker_size must be a number of metres between {} and {} (the outer edge of the black border), got {value}", MARKER_SIZE_M.0, MARKER_SIZE_M.1)]
    BadMarkerSize { what: String, value: f64 },
    #[error("mission has no patterns: add at least one [[pattern]]")]
    Empty,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileMission {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    patterns: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    size: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    once: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    marker_size: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    vote: Option<VoteConfig>,
    #[serde(rename = "pattern", default)]
    pattern: Vec<FileBinding>,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct FileBinding {
    name: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    bits: Option<String>,
    #[serde(default)]
    commands: Vec<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    once: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    marker_size: Option<f64>,
}

/// The original demonstration's course, bound to the built-in pattern set in order; the last
/// three patterns fly nothing (as in the original).
const BUILTIN: [(&str, &[&str]); 10] = [
    ("takeoff", &["takeoff"]),
    ("forward", &["forward 60"]),
    ("go-over", &["up 30", "forward 60", "down 30"]),
    ("turn", &["cw 180"]),
    ("go-around", &["left 30", "forward 60", "right 30"]),
    ("flip", &["flip f"]),
    ("land", &["land"]),
    ("spare-1", &[]),
    ("spare-2", &[]),
    ("spare-3", &[]),
];

/// The card course ([`Mission::course`]): each card 2.5 m ahead of where the drone is when it
/// fires (if every move were flown exactly), the drone stopping 80 cm in front of it.
const COURSE: [(&str, &[&str]); 10] = [
    ("takeoff", &["takeoff"]),
    ("card-1", &["approach 80", "cw 90"]),
    ("card-2", &["approach 80", "cw 90"]),
    ("card-3", &["approach 80", "cw 90"]),
    ("land", &["approach 80", "land"]),
    ("spare-1", &[]),
    ("spare-2", &[]),
    ("spare-3", &[]),
    ("spare-4", &[]),
    ("spare-5", &[]),
];

/// How far ahead the course's next card is when it fires (cm).
const COURSE_CARD_CM: i64 = 250;

/// The course's cards (m).
const COURSE_MARKER_M: f64 = 0.2;

/// Commands a mission may not contain: they would cut the video, the link or the motors.
fn allowed_in_mission(cmd: &Command) -> bool {
    !matches!(
        cmd,
        Command::Command
            | Command::StreamOn
            | Command::StreamOff
            | Command::Emergency
            | Command::Rc { .. }
            | Command::Wifi { .. }
            | Command::Ap { .. }
            | Command::Mon
            | Command::Moff
            | Command::MDirection(_)
            | Command::Port { .. }
            | Command::SetFps(_)
            | Command::SetBitrate(_)
            | Command::SetResolution(_)
    )
}

fn parse_command(name: &str, text: &str) -> Result<Action, MissionError> {
    let bad = |message: String| MissionError::BadCommand {
        name: name.to_string(),
        text: text.to_string(),
        message,
    };
    let action: Action = text.parse().map_err(|e| bad(format!("{e}")))?;
    if action.command().is_some_and(|c| !allowed_in_mission(c)) {
        return Err(bad(
            "not allowed in a mission (only flight, speed and read commands, and approach, align and center, are)".into(),
        ));
    }
    Ok(action)
}

fn check_marker_size(what: &str, size: Option<f64>) -> Result<Option<f64>, MissionError> {
    match size {
        Some(v) if !(v.is_finite() && (MARKER_SIZE_M.0..=MARKER_SIZE_M.1).contains(&v)) => {
            Err(MissionError::BadMarkerSize {
                what: what.to_string(),
                value: v,
            })
        }
        s => Ok(s),
    }
}

/// Refuses a sequence that could leave the drone in the air or lift it off again: `takeoff` only
/// first, and after `land` nothing but reads. (`["land", "takeoff"]` would fly off after the
/// mission has "landed".)
fn check_sequence(
    name: &str,
    commands: &[Action],
    marker_size: Option<f64>,
) -> Result<(), MissionError> {
    let bad = |message: String| MissionError::BadSequence {
        name: name.to_string(),
        message,
    };
    if let (Some(a), None) = (commands.iter().find(|a| a.needs_pose()), marker_size) {
        return Err(bad(format!(
            "'{a}' flies by the marker's pose and needs its printed size: add marker_size = 0.2 (metres, the outer edge of the black border) to the pattern or the mission"
        )));
    }
    if let Some(i) = commands.iter().skip(1).position(|c| *c == Command::Takeoff) {
        return Err(bad(format!(
            "'takeoff' may only be the first command of a sequence (it is command {} of {})",
            i + 2,
            commands.len()
        )));
    }
    if let Some(land) = commands.iter().position(|c| *c == Command::Land) {
        if let Some(after) = commands[land + 1..]
            .iter()
            .find(|c| !matches!(c, Action::Send(Command::Read(_))))
        {
            return Err(bad(format!(
                "'{after}' after 'land': only reads (e.g. 'battery?') may follow 'land', so that a mission cannot lift off again or end in the air"
            )));
        }
    }
    Ok(())
}

impl Mission {
    /// The built-in default: the original demonstration (take off, forward 60 cm, go over, turn
    /// 180°, go around, flip forward, land) on the built-in pattern set.
    pub fn builtin() -> Mission {
        Mission::on_builtin_set("default", &BUILTIN, false, None)
    }

    /// The built-in missions' names, for `--mission NAME` and its errors.
    pub const BUILTIN_NAMES: [&'static str; 3] = ["default", "course", "course-blind"];

    /// A built-in mission by name: `default` ([`Mission::builtin`]), `course`
    /// ([`Mission::course`]) or `course-blind` ([`Mission::course_blind`]).
    pub fn builtin_named(name: &str) -> Option<Mission> {
        match name {
            "default" => Some(Mission::builtin()),
            "course" => Some(Mission::course()),
            "course-blind" => Some(Mission::course_blind()),
            _ => None,
        }
    }

    /// The card course flown by the markers' poses, for the simulator's `course` scenario
    /// (its `Scenario::course`): take off, then at each of four cards stop 80 cm in
    /// front of it, centred and facing it, and turn 90° to the next; the fourth is `land`. Every
    /// pattern fires once; the cards are 0.2 m.
    pub fn course() -> Mission {
        Mission::on_builtin_set("course", &COURSE, true, Some(COURSE_MARKER_M))
    }

    /// The same course with blind moves: each `approach 80` replaced by the straight move that
    /// reaches the same place when every move is flown exactly (`forward 170`, the cards being
    /// 2.5 m ahead). What drift does to a course without poses.
    pub fn course_blind() -> Mission {
        let mut m = Mission::on_builtin_set("course-blind", &COURSE, true, None);
        for b in &mut m.bindings {
            for a in &mut b.commands {
                if let Action::Approach(cm) = a {
                    let forward = (COURSE_CARD_CM - *cm as i64) as u32;
                    *a = Action::Send(Command::Move(crate::tello::Direction::Forward, forward));
                }
            }
        }
        m
    }

    /// A mission over the built-in pattern set, its patterns renamed and bound by `table`.
    fn on_builtin_set(
        name: &str,
        table: &[(&str, &[&str]); 10],
        once: bool,
        marker_size: Option<f64>,
    ) -> Mission {
        let set = PatternSet::builtin();
        assert_eq!(set.len(), table.len(), "built-in set and mission agree");
        let patterns: Vec<NamedPattern> = set
            .patterns
            .into_iter()
            .zip(table)
            .map(|(p, (name, _))| NamedPattern {
                name: name.to_string(),
                grid: p.grid,
            })
            .collect();
        let bindings = table
            .iter()
            .map(|(name, cmds)| Binding {
                name: name.to_string(),
                commands: cmds
                    .iter()
                    .map(|t| parse_command(name, t).expect("built-in mission is valid"))
                    .collect(),
                once,
                marker_size,
            })
            .collect();
        Mission {
            name: name.into(),
            vote: VoteConfig::default(),
            patterns: PatternSet::new(set.size, patterns).expect("built-in names are unique"),
            bindings,
        }
    }

    /// Loads a mission file; a relative `patterns` path is taken from the mission's folder.
    pub fn load(path: &Path) -> Result<Mission, MissionError> {
        let text = std::fs::read_to_string(path).map_err(|source| MissionError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Mission::parse(&text, dir).map_err(|e| match e {
            MissionError::Toml { message, .. } => MissionError::Toml {
                path: path.display().to_string(),
                message,
            },
            other => other,
        })
    }

    /// Parses mission TOML; `dir` resolves a relative pattern file.
    pub fn parse(text: &str, dir: &Path) -> Result<Mission, MissionError> {
        let file: FileMission = toml::from_str(text).map_err(|e| MissionError::Toml {
            path: "(text)".into(),
            message: e.to_string(),
        })?;
        let vote = file.vote.unwrap_or_default();
        vote.validate().map_err(MissionError::BadVote)?;
        let mission_size = check_marker_size("", file.marker_size)?;
        let from_file = match &file.patterns {
            Some(p) => Some(PatternSet::load(&dir.join(p))?),
            None => None,
        };
        let size = match (&from_file, &file.size) {
            (Some(set), _) => set.size,
            (None, Some(s)) => s
                .parse::<GridSize>()
                .map_err(|e| MissionError::BadPattern {
                    name: "(size)".into(),
                    message: e.to_string(),
                })?,
            (None, None) => GridSize::DEFAULT,
        };
        let mut patterns = Vec::new();
        let mut bindings = Vec::new();
        for b in &file.pattern {
            let grid = match (&b.bits, &from_file) {
                (Some(bits), _) => {
                    BitGrid::parse(size, bits).map_err(|e| MissionError::BadPattern {
                        name: b.name.clone(),
                        message: e.to_string(),
                    })?
                }
                (None, Some(set)) => match set.index_of(&b.name) {
                    Some(i) => set.patterns[i].grid.clone(),
                    None => {
                        return Err(MissionError::UnknownPattern {
                            name: b.name.clone(),
                            known: set
                                .patterns
                                .iter()
                                .map(|p| p.name.as_str())
                                .collect::<Vec<_>>()
                                .join(", "),
                        })
                    }
                },
                (None, None) => {
                    return Err(MissionError::NoBits {
                        name: b.name.clone(),
                    })
                }
            };
            let commands = b
                .commands
                .iter()
                .map(|t| parse_command(&b.name, t))
                .collect::<Result<Vec<_>, _>>()?;
            let marker_size = check_marker_size(&format!("pattern '{}'", b.name), b.marker_size)?
                .or(mission_size);
            check_sequence(&b.name, &commands, marker_size)?;
            patterns.push(NamedPattern {
                name: b.name.clone(),
                grid,
            });
            bindings.push(Binding {
                name: b.name.clone(),
                commands,
                once: b.once.or(file.once).unwrap_or(false),
                marker_size,
            });
        }
        // The file's other patterns are still recognised, so seeing one is never mistaken for
        // another; they fly nothing.
        if let Some(set) = from_file {
            for p in set.patterns {
                if !bindings.iter().any(|b| b.name == p.name) {
                    bindings.push(Binding {
                        name: p.name.clone(),
                        commands: Vec::new(),
                        once: file.once.unwrap_or(false),
                        marker_size: mission_size,
                    });
                    patterns.push(p);
                }
            }
        }
        if patterns.is_empty() {
            return Err(MissionError::Empty);
        }
        let patterns = PatternSet::new(size, patterns)?;
        Ok(Mission {
            name: file.name.unwrap_or_else(|| "mission".into()),
            vote,
            patterns,
            bindings,
        })
    }

    /// The mission as a self-contained TOML file (bits inline).
    pub fn to_toml_string(&self) -> String {
        let file = FileMission {
            name: Some(self.name.clone()),
            patterns: None,
            size: Some(self.patterns.size.to_string()),
            once: None,
            marker_size: None,
            vote: Some(self.vote),
            pattern: self
                .patterns
                .patterns
                .iter()
                .zip(&self.bindings)
                .map(|(p, b)| FileBinding {
                    name: p.name.clone(),
                    bits: Some(rows_of(&p.grid)),
                    commands: b.commands.iter().map(|c| c.to_string()).collect(),
                    once: b.once.then_some(true),
                    marker_size: b.marker_size,
                })
                .collect(),
        };
        toml::to_string(&file).expect("missions serialise")
    }

    /// The mission as JSON: `{"name", "vote", "patterns": [{"name", "bits", "rows", "cols",
    /// "commands", "once", "marker_size"}]}`; actions are listed among the commands as their
    /// text (`"approach 80"`), `marker_size` only when the mission gives it.
    pub fn to_json(&self) -> serde_json::Value {
        let patterns: Vec<serde_json::Value> = self
            .patterns
            .patterns
            .iter()
            .zip(&self.bindings)
            .map(|(p, b)| {
                let mut j = serde_json::json!({
                    "name": p.name,
                    "bits": p.grid.to_bit_string(),
                    "rows": p.grid.rows(),
                    "cols": p.grid.cols(),
                    "commands": b.commands.iter().map(|c| c.to_string()).collect::<Vec<_>>(),
                    "once": b.once,
                });
                if let Some(size) = b.marker_size {
                    j["marker_size"] = size.into();
                }
                j
            })
            .collect();
        serde_json::json!({
            "name": self.name,
            "vote": {"need": self.vote.need, "window": self.vote.window},
            "patterns": patterns,
        })
    }

    /// Whether pattern `index` fires at most once per flight.
    pub fn once(&self, index: usize) -> bool {
        self.bindings.get(index).is_some_and(|b| b.once)
    }

    /// Printed size of pattern `index`'s marker (m), when the mission gives it.
    pub fn marker_size(&self, index: usize) -> Option<f64> {
        self.bindings.get(index).and_then(|b| b.marker_size)
    }

    /// What pattern `index` flies (empty for unbound patterns and out-of-range indices).
    pub fn commands(&self, index: usize) -> &[Action] {
        self.bindings
            .get(index)
            .map(|b| b.commands.as_slice())
            .unwrap_or(&[])
    }
}

fn rows_of(grid: &BitGrid) -> String {
    let s = grid.to_bit_string();
    (0..grid.rows())
        .map(|r| &s[r * grid.cols()..(r + 1) * grid.cols()])
        .collect::<Vec<_>>()
        .join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builtin_mirrors_the_original_demonstration() {
        let m = Mission::builtin();
        assert_eq!(m.patterns.len(), 10);
        let texts: Vec<Vec<String>> = m
            .bindings
            .iter()
            .map(|b| b.commands.iter().map(|c| c.to_string()).collect())
            .collect();
        assert_eq!(texts[0], ["takeoff"]);
        assert_eq!(texts[2], ["up 30", "forward 60", "down 30"]);
        assert_eq!(texts[3], ["cw 180"]);
        assert_eq!(texts[6], ["land"]);
        assert!(texts[7..].iter().all(|t| t.is_empty()));
        // Same grids as the built-in pattern set, in order.
        let set = PatternSet::builtin();
        for (a, b) in m.patterns.patterns.iter().zip(&set.patterns) {
            assert_eq!(a.grid, b.grid);
        }
    }

    #[test]
    fn toml_round_trips() {
        let m = Mission::builtin();
        let text = m.to_toml_string();
        let back = Mission::parse(&text, Path::new(".")).unwrap();
        assert_eq!(back, m);
    }

    #[test]
    fn json_lists_patterns_in_mission_order() {
        let j = Mission::builtin().to_json();
        let pats = j["patterns"].as_array().unwrap();
        assert_eq!(pats.len(), 10);
        assert_eq!(pats[0]["name"], "takeoff");
        assert_eq!(pats[0]["commands"][0], "takeoff");
        assert_eq!(pats[0]["rows"], 10);
        assert_eq!(pats[0]["bits"].as_str().unwrap().len(), 100);
    }

    fn one(bits_and_cmds: &str) -> Result<Mission, MissionError> {
        Mission::parse(bits_and_cmds, Path::new("."))
    }

    const BITS: &str = "1001100011 0100111110 0000111011 1010110010 0001010110 1110000100 0011110111 0100110100 0111001100 0011010110";

    #[test]
    fn bad_commands_name_the_pattern_and_the_text() {
        let text = format!(
            "[[pattern]]\nname = \"go\"\nbits = \"{BITS}\"\ncommands = [\"forward 900\"]\n"
        );
        let e = one(&text).unwrap_err().to_string();
        assert!(e.contains("'go'") && e.contains("forward 900"), "{e}");
        let text =
            format!("[[pattern]]\nname = \"x\"\nbits = \"{BITS}\"\ncommands = [\"emergency\"]\n");
        assert!(matches!(one(&text), Err(MissionError::BadCommand { .. })));
        let text =
            format!("[[pattern]]\nname = \"x\"\nbits = \"{BITS}\"\ncommands = [\"dance\"]\n");
        assert!(matches!(one(&text), Err(MissionError::BadCommand { .. })));
    }

    #[test]
    fn toml_mistakes_report_line_and_column() {
        let e = one("[[pattern]\nname = 1").unwrap_err().to_string();
        assert!(e.contains("line 1"), "{e}");
        let e = one("[[pattern]]\nname = \"a\"\nbitz = \"0\"\n")
            .unwrap_err()
            .to_string();
        assert!(e.contains("bitz"), "{e}");
    }

    #[test]
    fn missing_bits_and_unknown_names_are_reported() {
        assert!(matches!(
            one("[[pattern]]\nname = \"a\"\ncommands = [\"takeoff\"]\n"),
            Err(MissionError::NoBits { .. })
        ));
        let dir = std::env::temp_dir().join(format!("hopdrone-mission-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        PatternSet::builtin().save(&dir.join("p.toml")).unwrap();
        let m = Mission::parse(
            "patterns = \"p.toml\"\n[[pattern]]\nname = \"p3\"\ncommands = [\"takeoff\"]\n",
            &dir,
        )
        .unwrap();
        // The named pattern comes first, the file's nine others follow, bound to nothing.
        assert_eq!(m.patterns.len(), 10);
        assert_eq!(m.patterns.patterns[0].name, "p3");
        assert_eq!(m.commands(0).len(), 1);
        assert!(m.commands(1).is_empty());
        let e = Mission::parse(
            "patterns = \"p.toml\"\n[[pattern]]\nname = \"nope\"\n",
            &dir,
        )
        .unwrap_err();
        assert!(matches!(e, MissionError::UnknownPattern { .. }), "{e}");
        assert!(e.to_string().contains("p0"));
        std::fs::remove_dir_all(&dir).ok();
    }

    fn with_commands(cmds: &[&str]) -> Result<Mission, MissionError> {
        let list = cmds
            .iter()
            .map(|c| format!("\"{c}\""))
            .collect::<Vec<_>>()
            .join(", ");
        one(&format!(
            "[[pattern]]\nname = \"x\"\nbits = \"{BITS}\"\ncommands = [{list}]\n"
        ))
    }

    #[test]
    fn every_forbidden_command_is_refused() {
        let forbidden = [
            "command",
            "streamon",
            "streamoff",
            "emergency",
            "rc 0 0 0 0",
            "wifi name secret",
            "ap name secret",
            "mon",
            "moff",
            "mdirection 0",
        ];
        for f in forbidden {
            let e = with_commands(&[f]).unwrap_err();
            assert!(
                matches!(&e, MissionError::BadCommand { message, .. } if message.contains("not allowed")),
                "'{f}': {e}"
            );
        }
        // Everything else a mission may say still loads.
        let allowed = [
            "takeoff",
            "land",
            "stop",
            "forward 50",
            "cw 90",
            "flip l",
            "speed 50",
            "battery?",
            "go 50 50 0 30",
        ];
        for a in allowed {
            assert!(with_commands(&[a]).is_ok(), "'{a}'");
        }
        assert_eq!(forbidden.len() + allowed.len(), 19);
    }

    #[test]
    fn nothing_but_reads_may_follow_land() {
        for bad in [
            &["land", "takeoff"][..],
            &["forward 50", "land", "up 30"],
            &["land", "battery?", "cw 90"],
            &["land", "speed 20"],
            &["land", "land"],
        ] {
            let e = with_commands(bad).unwrap_err();
            assert!(
                matches!(e, MissionError::BadSequence { .. }),
                "{bad:?}: {e}"
            );
            assert!(e.to_string().contains("'x'"), "names the pattern: {e}");
        }
        assert!(with_commands(&["up 20", "land", "battery?", "time?"]).is_ok());
        let e = with_commands(&["up 20", "takeoff"]).unwrap_err();
        assert!(e.to_string().contains("first command"), "{e}");
        // The built-in mission obeys the same rules.
        for b in &Mission::builtin().bindings {
            check_sequence(&b.name, &b.commands, None).unwrap();
        }
    }

    #[test]
    fn once_is_read_per_pattern_and_for_the_mission() {
        let m = one(&format!(
            "once = true\n[[pattern]]\nname = \"a\"\nbits = \"{BITS}\"\n[[pattern]]\nname = \"b\"\nbits = \"{}\"\nonce = false\n",
            BITS.replace('1', "x").replace('0', "1").replace('x', "0")
        ))
        .unwrap();
        assert!(m.once(0));
        assert!(!m.once(1));
        assert!(!m.once(99));
        let back = Mission::parse(&m.to_toml_string(), Path::new(".")).unwrap();
        assert_eq!(back, m);
        assert!(!Mission::builtin().once(0));
    }

    #[test]
    fn guided_actions_parse_print_and_round_trip_like_commands() {
        let m = one(&format!(
            "marker_size = 0.2\n[[pattern]]\nname = \"x\"\nbits = \"{BITS}\"\ncommands = [\"takeoff\", \"approach 80\", \"align\", \"center\", \"cw 90\"]\n"
        ))
        .unwrap();
        assert_eq!(
            m.commands(0),
            [
                Action::Send(Command::Takeoff),
                Action::Approach(80),
                Action::Align,
                Action::Center,
                Action::Send(Command::Cw(90)),
            ]
        );
        assert_eq!(m.marker_size(0), Some(0.2));
        let j = m.to_json();
        let cmds: Vec<&str> = j["patterns"][0]["commands"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| c.as_str().unwrap())
            .collect();
        assert_eq!(cmds, ["takeoff", "approach 80", "align", "center", "cw 90"]);
        assert_eq!(j["patterns"][0]["marker_size"], 0.2);
        let back = Mission::parse(&m.to_toml_string(), Path::new(".")).unwrap();
        assert_eq!(back, m);
        // Case and spacing as for commands.
        assert_eq!(
            "APPROACH   120".parse::<Action>().unwrap(),
            Action::Approach(120)
        );
        // The default mission's JSON is unchanged: no marker_size key.
        let d = Mission::builtin().to_json();
        assert!(d["patterns"][0].get("marker_size").is_none());
    }

    #[test]
    fn bad_guided_actions_and_sizes_are_refused_with_what_to_do() {
        let size = "marker_size = 0.2\n";
        let mut checked = 0;
        for (cmd, want) in [
            ("approach", "one argument"),
            ("approach 80 90", "one argument"),
            ("approach ten", "one argument"),
            ("approach 5", "20..=500"),
            ("approach 900", "20..=500"),
            ("align 3", "no argument"),
            ("center now", "no argument"),
        ] {
            let e = one(&format!(
                "{size}[[pattern]]\nname = \"x\"\nbits = \"{BITS}\"\ncommands = [\"{cmd}\"]\n"
            ))
            .unwrap_err();
            assert!(
                matches!(&e, MissionError::BadCommand { message, .. } if message.contains(want)),
                "{cmd}: {e}"
            );
            checked += 1;
        }
        // Without a size, a guided action cannot measure: refused, saying what to add.
        let e = with_commands(&["takeoff", "approach 80"]).unwrap_err();
        assert!(e.to_string().contains("marker_size"), "{e}");
        // A size per pattern is enough, and overrides the mission's.
        let m = one(&format!(
            "marker_size = 0.3\n[[pattern]]\nname = \"x\"\nbits = \"{BITS}\"\nmarker_size = 0.15\ncommands = [\"align\"]\n"
        ))
        .unwrap();
        assert_eq!(m.marker_size(0), Some(0.15));
        for bad in ["0", "-0.2", "20.0", "nan"] {
            let e = one(&format!(
                "marker_size = {bad}\n[[pattern]]\nname = \"x\"\nbits = \"{BITS}\"\n"
            ))
            .unwrap_err();
            assert!(
                matches!(e, MissionError::BadMarkerSize { .. }) && e.to_string().contains("metres"),
                "{bad}: {e}"
            );
            checked += 1;
        }
        // After land, not even a guided action.
        let e = one(&format!(
            "{size}[[pattern]]\nname = \"x\"\nbits = \"{BITS}\"\ncommands = [\"land\", \"align\"]\n"
        ))
        .unwrap_err();
        assert!(matches!(e, MissionError::BadSequence { .. }), "{e}");
        assert_eq!(checked, 11);
    }

    #[test]
    fn the_course_approaches_each_card_and_its_blind_twin_flies_straight() {
        let c = Mission::course();
        let text = |m: &Mission, i: usize| -> Vec<String> {
            m.commands(i).iter().map(|a| a.to_string()).collect()
        };
        assert_eq!(text(&c, 0), ["takeoff"]);
        for i in 1..4 {
            assert_eq!(text(&c, i), ["approach 80", "cw 90"]);
        }
        assert_eq!(text(&c, 4), ["approach 80", "land"]);
        assert!((5..10).all(|i| c.commands(i).is_empty()));
        assert!((0..10).all(|i| c.once(i) && c.marker_size(i) == Some(0.2)));
        let b = Mission::course_blind();
        assert_eq!(text(&b, 2), ["forward 170", "cw 90"]);
        assert_eq!(text(&b, 4), ["forward 170", "land"]);
        assert_eq!(
            b.patterns,
            Mission {
                name: b.name.clone(),
                ..c.clone()
            }
            .patterns
        );
        for m in [&c, &b] {
            for bd in &m.bindings {
                check_sequence(&bd.name, &bd.commands, bd.marker_size).unwrap();
            }
            let back = Mission::parse(&m.to_toml_string(), Path::new(".")).unwrap();
            assert_eq!(&back, m);
        }
        for n in Mission::BUILTIN_NAMES {
            assert_eq!(Mission::builtin_named(n).unwrap().name, n);
        }
        assert!(Mission::builtin_named("nope").is_none());
        // The default mission is what it was.
        assert_eq!(
            Mission::builtin_named("default").unwrap(),
            Mission::builtin()
        );
    }

    #[test]
    fn bad_vote_is_refused() {
        let text =
            format!("[vote]\nneed = 6\nwindow = 5\n[[pattern]]\nname = \"a\"\nbits = \"{BITS}\"\n");
        assert!(matches!(one(&text), Err(MissionError::BadVote(_))));
    }
}
