//! Missions: which SDK commands each pattern triggers, and how many frames must agree.
//!
//! ```toml
//! name = "my course"
//! # Optional: a pattern file. A [[pattern]] without `bits` takes them from it by name, and
//! # the file's other patterns are still recognised, bound to nothing. "builtin" is the
//! # built-in set (p0 … p9), as for `--patterns builtin`.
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
    /// The pattern's name, as in the pattern set.
    pub name: String,
    /// What the pattern flies, in order: SDK commands and pose-guided actions.
    pub commands: Vec<Action>,
    /// Fires at most once per flight (the pattern's `once`, else the mission's).
    pub once: bool,
    /// Printed size of the marker (m, the outer edge of the black border), when known: the
    /// pattern's `marker_size`, else the mission's.
    pub marker_size: Option<f64>,
}

/// Marker sizes a mission may give (m): a stamp to a wall poster (the sizes every command takes,
/// `detect::marker_size`).
pub const MARKER_SIZE_M: (f64, f64) = crate::detect::marker_size::PLAUSIBLE_M;

/// A loaded, checked mission.
#[derive(Debug, Clone, PartialEq)]
pub struct Mission {
    /// The mission's name, for the transcript.
    pub name: String,
    /// How many frames must agree before a pattern fires.
    pub vote: VoteConfig,
    /// Every pattern the recognizer knows; index `i` is bound to `bindings[i]`.
    pub patterns: PatternSet,
    /// What each pattern flies, by the pattern's index.
    pub bindings: Vec<Binding>,
}

/// Why a mission could not be loaded; each says what to change.
#[derive(Debug, thiserror::Error)]
pub enum MissionError {
    /// The mission file could not be read.
    #[error("cannot read mission file {path}: {source} (check the path; 'hopdrone mission show > my.toml' writes the default mission to start from)")]
    Io {
        /// The file asked for.
        path: PathBuf,
        /// What the OS said.
        #[source]
        source: std::io::Error,
    },
    /// The mission file is not a mission.
    #[error("mission file {path} is not valid: {message}")]
    Toml {
        /// The file.
        path: String,
        /// What the parser said.
        message: String,
    },
    /// The pattern file the mission names is unusable.
    #[error("mission pattern file: {0}")]
    Patterns(#[from] crate::hopfield::HopfieldError),
    /// A pattern with no bits, and none of that name in the pattern file.
    #[error("mission pattern '{name}' has no bits and the pattern file has no pattern of that name (it has: {known})")]
    UnknownPattern {
        /// The pattern.
        name: String,
        /// The names the pattern file has.
        known: String,
    },
    /// A pattern with neither bits nor a pattern file that has them.
    #[error("mission pattern '{name}' has no bits: give `bits = \"…\"` or a `patterns = \"FILE\"` that holds it")]
    NoBits {
        /// The pattern.
        name: String,
    },
    /// A pattern's bits are not valid.
    #[error("mission pattern '{name}': {message}")]
    BadPattern {
        /// The pattern.
        name: String,
        /// Why.
        message: String,
    },
    /// A pattern's command is not valid.
    #[error("mission pattern '{name}', command '{text}': {message}")]
    BadCommand {
        /// The pattern.
        name: String,
        /// The command's text.
        text: String,
        /// Why.
        message: String,
    },
    /// A pattern's sequence cannot be flown as given (a `takeoff` after its start, say).
    #[error("mission pattern '{name}': {message}")]
    BadSequence {
        /// The pattern.
        name: String,
        /// Why.
        message: String,
    },
    /// The vote settings make no sense; says why.
    #[error("mission vote: {0}")]
    BadVote(String),
    /// A marker size outside a stamp to a wall poster (often centimetres given as metres).
    #[error("mission {what}{}marker_size: {}", if what.is_empty() { "" } else { ": " }, crate::detect::marker_size::explain(*value))]
    BadMarkerSize {
        /// Whose size: the mission's or a pattern's.
        what: String,
        /// The size given.
        value: f64,
    },
    /// No `[[pattern]]` at all.
    #[error("mission has no patterns: add at least one [[pattern]]")]
    Empty,
    /// Two patterns (or one pattern and its own rotation) that recognition cannot tell apart:
    /// every sighting of either would be rejected as ambiguous, so the mission would fly nothing.
    #[error("{}", too_close_message(.first, .second, *.rotation, *.distance))]
    TooClose {
        /// The first pattern of the pair, in mission order.
        first: String,
        /// The second (the same as `first` when a pattern reads as itself turned).
        second: String,
        /// Quarter turns of `second` that bring it closest to `first`.
        rotation: u8,
        /// Their distance in that rotation, in bits.
        distance: usize,
    },
}

/// The `patterns` value that means the built-in set rather than a file.
pub const BUILTIN_PATTERNS: &str = "builtin";

/// The smallest distance, over every rotation, that two of a mission's patterns may have: at 3 bits
/// one misread cell still leaves the read nearest to the right pattern; below that, one misread
/// makes a sighting ambiguous (and 0 means the same card).
pub const MIN_PATTERN_DISTANCE: usize = 3;

fn too_close_message(first: &str, second: &str, rotation: u8, distance: usize) -> String {
    let turned = match rotation {
        0 => String::new(),
        r => format!(" turned {}°", r as u32 * 90),
    };
    let what = if first == second {
        format!("pattern '{first}' reads as itself{turned}")
    } else if distance == 0 {
        format!("patterns '{first}' and '{second}'{turned} have the same bits")
    } else {
        format!("patterns '{first}' and '{second}'{turned} are only {distance} bits apart")
    };
    format!(
        "mission: {what}, so a card of one cannot be told from the other (at least {MIN_PATTERN_DISTANCE} bits apart in every rotation are needed); give one of them other bits, e.g. from 'hopdrone patterns generate'"
    )
}

/// Refuses a set whose patterns recognition could not tell apart, naming the closest pair.
fn check_distinct(set: &PatternSet) -> Result<(), MissionError> {
    let report = crate::hopfield::codebook::analyze(&set.grids());
    if report.min_distance >= MIN_PATTERN_DISTANCE {
        return Ok(());
    }
    let n = report
        .neighbours
        .iter()
        .filter(|n| n.distance == report.min_distance)
        .min_by_key(|n| (n.of.rotation, n.of.pattern, n.nearest.pattern))
        .expect("a minimum distance has a pair");
    // Name the pair as first-listed, second turned relative to it.
    let (a, b) = if n.of.pattern <= n.nearest.pattern {
        (n.of, n.nearest)
    } else {
        (n.nearest, n.of)
    };
    let rotation = (b.rotation + 4 - a.rotation) % 4;
    Err(MissionError::TooClose {
        first: set.patterns[a.pattern].name.clone(),
        second: set.patterns[b.pattern].name.clone(),
        rotation,
        distance: n.distance,
    })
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

/// Seed of the course's own pattern set (`course_patterns`).
pub const COURSE_SEED: u64 = 20;

/// The course's patterns: a code of its own (seed [`COURSE_SEED`]), so that cards printed for
/// the default mission never fire under the course, nor the reverse. Seed 20 is the first from 8
/// whose set stays 38 bits from every built-in pattern in every rotation, well past the default
/// mission's rejection radius of 25; stored so that startup costs nothing, and a test regenerates it.
fn course_patterns() -> PatternSet {
    PatternSet::from_toml_str(include_str!("course_patterns.toml"))
        .expect("the course's pattern set is valid")
}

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
        Mission::on_builtin_set("default", PatternSet::builtin(), &BUILTIN, false, None)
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
        Mission::on_builtin_set(
            "course",
            course_patterns(),
            &COURSE,
            true,
            Some(COURSE_MARKER_M),
        )
    }

    /// The same course with blind moves: each `approach 80` replaced by the straight move that
    /// reaches the same place when every move is flown exactly (`forward 170`, the cards being
    /// 2.5 m ahead). What drift does to a course without poses.
    pub fn course_blind() -> Mission {
        let mut m = Mission::on_builtin_set("course-blind", course_patterns(), &COURSE, true, None);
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

    /// A mission over a built-in pattern set, its patterns renamed and bound by `table`.
    fn on_builtin_set(
        name: &str,
        set: PatternSet,
        table: &[(&str, &[&str]); 10],
        once: bool,
        marker_size: Option<f64>,
    ) -> Mission {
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
            // "builtin" names the built-in set, as `--patterns builtin` does everywhere else.
            Some(p) if p == BUILTIN_PATTERNS => Some(PatternSet::builtin()),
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
        check_distinct(&patterns)?;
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
mod tests;
