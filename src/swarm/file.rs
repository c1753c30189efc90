//! The swarm file: which drones fly, where each starts, what each flies, and the rules they
//! share. Read from TOML; every error names the key to change, as missions' do.
//!
//! ```toml
//! [safety]                      # optional
//! min_separation_m = 0.5        # no move may end up closer than this to another drone
//! on_drone_failure = "land-all" # or "land-one": what one drone's failure does to the others
//!
//! [video]                       # optional; each setting is sent only when given (SDK 3.0)
//! fps = "middle"                # low (5), middle (15), high (30)
//! bitrate = 4                   # 0 (the drone chooses) or 1..=5 Mbit/s
//! resolution = "high"           # low (480p) or high (720p)
//!
//! [[drone]]
//! name = "alpha"
//! address = "192.168.1.21"      # what the router gave it; a port may follow (default 8889)
//! mission = "default"           # a built-in mission's name, or a mission file
//! start = { x = 0.0, y = 0.0, yaw = 0.0 }   # m, m, compass degrees (0 = +y, 90 = +x)
//! serial = "0TQZK7EDU0042"      # optional; checked with `sn?` before anything flies
//! state_port = 8890             # optional; the shared state port by default
//! video_port = 11111            # optional; 11111, 11112, … in file order by default
//! ```

use std::net::{IpAddr, SocketAddr};
use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::pilot::mission::{Mission, MissionError};
use crate::tello::command::{Fps, Resolution, BITRATE_CODES, PORT_RANGE};

/// The Tello's command port.
pub const COMMAND_PORT: u16 = 8889;
/// Where every drone sends its state unless the file says otherwise: one socket for all.
pub const DEFAULT_STATE_PORT: u16 = 8890;
/// The first drone's video port; the next drones' follow it.
pub const FIRST_VIDEO_PORT: u16 = 11111;
/// The default minimum distance between two drones (m).
pub const DEFAULT_MIN_SEPARATION_M: f64 = 0.5;
/// Largest swarm one file may hold: more drones than one access point serves well.
pub const MAX_DRONES: usize = 64;

/// What one drone's failure does to the others.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum OnFailure {
    /// Every drone lands (the default: a swarm that lost one member flies blind in part).
    #[default]
    LandAll,
    /// Only the failed drone lands; the others fly on.
    LandOne,
}

impl std::fmt::Display for OnFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            OnFailure::LandAll => "land-all",
            OnFailure::LandOne => "land-one",
        })
    }
}

/// The swarm-wide rules.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Safety {
    /// No take-off or move may bring a drone closer than this to another's estimated position.
    pub min_separation_m: f64,
    /// What one drone's failure does to the others.
    pub on_drone_failure: OnFailure,
}

impl Default for Safety {
    fn default() -> Self {
        Safety {
            min_separation_m: DEFAULT_MIN_SEPARATION_M,
            on_drone_failure: OnFailure::LandAll,
        }
    }
}

/// SDK 3.0 video settings sent to every drone before `streamon`; `None` leaves the drone's own.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct VideoSettings {
    /// `setfps`: fewer frames per drone let more drones share the link and the cores.
    pub fps: Option<Fps>,
    /// `setbitrate` code: 0 (auto) or Mbit/s.
    pub bitrate: Option<u8>,
    /// `setresolution`: a smaller picture costs less to send, decode and detect.
    pub resolution: Option<Resolution>,
}

/// Where a drone starts in the swarm's shared world frame: metres, z up; yaw a compass heading
/// in degrees, clockwise from above, 0 = facing +y (the simulator's frame).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StartPose {
    /// Metres along the world's x axis.
    pub x: f64,
    /// Metres along the world's y axis.
    pub y: f64,
    /// Compass heading (degrees, clockwise, 0 = +y); 0 when left out.
    #[serde(default)]
    pub yaw: f64,
}

/// One drone of a loaded swarm.
#[derive(Debug, Clone)]
pub struct SwarmDrone {
    /// Tags every line of the transcript.
    pub name: String,
    /// Its command address (port 8889 unless given).
    pub address: SocketAddr,
    /// What it flies, loaded and checked with the file.
    pub mission: Mission,
    /// What the file said for the mission (a built-in name or a path), for messages.
    pub mission_source: String,
    /// Where it stands when the swarm starts: the guard's first estimate.
    pub start: StartPose,
    /// Checked with `sn?` at connect, when given.
    pub serial: Option<String>,
    /// Where its state goes (`None`: the shared port).
    pub state_port: Option<u16>,
    /// Where its video goes (`None`: the next free of 11111, 11112, …).
    pub video_port: Option<u16>,
}

/// A loaded, checked swarm.
#[derive(Debug, Clone)]
pub struct Swarm {
    /// In file order: the order of the transcript's names and the video ports.
    pub drones: Vec<SwarmDrone>,
    /// The rules every drone flies under.
    pub safety: Safety,
    /// Sent to every drone before `streamon`.
    pub video: VideoSettings,
}

/// Why a swarm file could not be used; each names the key to change.
#[derive(Debug, thiserror::Error)]
pub enum SwarmError {
    /// The file cannot be read.
    #[error("cannot read swarm file {path}: {source} (check the path; docs/swarm.md shows a file to start from)")]
    Io {
        /// The file.
        path: PathBuf,
        /// What the OS said.
        #[source]
        source: std::io::Error,
    },
    /// The file is not TOML of a swarm.
    #[error("swarm file {path} is not valid: {message}")]
    Toml {
        /// The file.
        path: String,
        /// What the parser said.
        message: String,
    },
    /// One key's value is wrong.
    #[error("swarm file {path}: `{key}`: {message}")]
    Key {
        /// The file.
        path: String,
        /// The key, as written in the file.
        key: String,
        /// What is wrong and what to write instead.
        message: String,
    },
    /// A drone's mission cannot be loaded.
    #[error("swarm file {path}: `{key}` (drone '{drone}'): {source}")]
    Mission {
        /// The file.
        path: String,
        /// The key that names the mission.
        key: String,
        /// The drone it is for.
        drone: String,
        /// Why the mission cannot be used.
        #[source]
        source: Box<MissionError>,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileSwarm {
    #[serde(default)]
    safety: FileSafety,
    #[serde(default)]
    video: FileVideo,
    #[serde(default)]
    drone: Vec<FileDrone>,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct FileSafety {
    min_separation_m: Option<f64>,
    #[serde(default)]
    on_drone_failure: OnFailure,
}

#[derive(Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct FileVideo {
    fps: Option<String>,
    bitrate: Option<i64>,
    resolution: Option<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct FileDrone {
    name: String,
    address: String,
    mission: String,
    start: StartPose,
    serial: Option<String>,
    state_port: Option<i64>,
    video_port: Option<i64>,
}

impl Swarm {
    /// Reads a swarm file; a relative mission path is taken from the file's folder.
    pub fn load(path: &Path) -> Result<Swarm, SwarmError> {
        let text = std::fs::read_to_string(path).map_err(|source| SwarmError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let dir = path.parent().unwrap_or(Path::new("."));
        Swarm::parse_named(&text, dir, &path.display().to_string())
    }

    /// Parses swarm TOML; `dir` resolves relative mission files.
    pub fn parse(text: &str, dir: &Path) -> Result<Swarm, SwarmError> {
        Swarm::parse_named(text, dir, "(text)")
    }

    fn parse_named(text: &str, dir: &Path, path: &str) -> Result<Swarm, SwarmError> {
        let file: FileSwarm = toml::from_str(text).map_err(|e| SwarmError::Toml {
            path: path.to_string(),
            message: e.to_string(),
        })?;
        let key = |key: String, message: String| SwarmError::Key {
            path: path.to_string(),
            key,
            message,
        };
        let min_sep = file
            .safety
            .min_separation_m
            .unwrap_or(DEFAULT_MIN_SEPARATION_M);
        if !(min_sep.is_finite() && min_sep > 0.0 && min_sep <= 10.0) {
            return Err(key(
                "safety.min_separation_m".into(),
                format!("must be a distance in metres above 0 and at most 10, got {min_sep}"),
            ));
        }
        let safety = Safety {
            min_separation_m: min_sep,
            on_drone_failure: file.safety.on_drone_failure,
        };
        let video = read_video(&file.video).map_err(|(k, m)| key(k, m))?;
        if file.drone.is_empty() {
            return Err(key(
                "drone".into(),
                "the file has no drones: add a [[drone]] table for each (name, address, mission, start)".into(),
            ));
        }
        if file.drone.len() > MAX_DRONES {
            return Err(key(
                "drone".into(),
                format!("{} drones; at most {MAX_DRONES}", file.drone.len()),
            ));
        }
        let mut drones: Vec<SwarmDrone> = Vec::with_capacity(file.drone.len());
        for (i, d) in file.drone.iter().enumerate() {
            let at = |field: &str| format!("drone[{i}].{field}");
            let name = d.name.trim();
            if name.is_empty() || name.len() > 32 || name.chars().any(char::is_whitespace) {
                return Err(key(
                    at("name"),
                    format!("'{}': give a short name without spaces (it tags the drone's transcript lines)", d.name),
                ));
            }
            if let Some(other) = drones.iter().position(|o| o.name == name) {
                return Err(key(
                    at("name"),
                    format!("'{name}' is drone[{other}]'s name too: names must differ"),
                ));
            }
            let address = parse_address(&d.address).map_err(|m| key(at("address"), m))?;
            if let Some(o) = drones.iter().find(|o| o.address.ip() == address.ip()) {
                return Err(key(
                    at("address"),
                    format!("{} is drone '{}''s address too: every drone has its own (state and video are told apart by it)", address.ip(), o.name),
                ));
            }
            let start = d.start;
            if !(start.x.is_finite() && start.y.is_finite() && start.yaw.is_finite())
                || start.x.abs() > 1000.0
                || start.y.abs() > 1000.0
            {
                return Err(key(
                    at("start"),
                    "x and y must be metres within ±1000 and yaw a number of degrees".into(),
                ));
            }
            for o in &drones {
                let dist = ((o.start.x - start.x).powi(2) + (o.start.y - start.y).powi(2)).sqrt();
                if dist < min_sep {
                    return Err(key(
                        at("start"),
                        format!("{dist:.2} m from drone '{}''s start, closer than safety.min_separation_m = {min_sep} m", o.name),
                    ));
                }
            }
            let port = |field: &str, v: Option<i64>| -> Result<Option<u16>, SwarmError> {
                match v {
                    None => Ok(None),
                    Some(p) if (i64::from(PORT_RANGE.0)..=i64::from(PORT_RANGE.1)).contains(&p) => {
                        Ok(Some(p as u16))
                    }
                    Some(p) => Err(key(
                        at(field),
                        format!(
                            "{p} is not a port SDK 3.0's `port` accepts ({}..={})",
                            PORT_RANGE.0, PORT_RANGE.1
                        ),
                    )),
                }
            };
            let state_port = port("state_port", d.state_port)?;
            let video_port = port("video_port", d.video_port)?;
            let serial = match d.serial.as_deref().map(str::trim) {
                Some("") => {
                    return Err(key(
                        at("serial"),
                        "empty: give the serial printed on the drone (or leave the key out)".into(),
                    ))
                }
                Some(s) if s.chars().any(|c| !c.is_ascii_alphanumeric()) => {
                    return Err(key(
                        at("serial"),
                        format!("'{s}' is not a serial (letters and digits only)"),
                    ))
                }
                s => s.map(str::to_string),
            };
            let mission = load_mission(&d.mission, dir).map_err(|source| SwarmError::Mission {
                path: path.to_string(),
                key: at("mission"),
                drone: name.to_string(),
                source: Box::new(source),
            })?;
            drones.push(SwarmDrone {
                name: name.to_string(),
                address,
                mission,
                mission_source: d.mission.clone(),
                start,
                serial,
                state_port,
                video_port,
            });
        }
        // Video ports: the given ones, then 11111, 11112, … skipping those taken.
        let mut taken: Vec<(u16, usize)> = Vec::new();
        for (i, d) in drones.iter().enumerate() {
            if let Some(p) = d.video_port {
                if let Some((_, o)) = taken.iter().find(|(q, _)| *q == p) {
                    return Err(key(
                        format!("drone[{i}].video_port"),
                        format!(
                            "{p} is drone '{}''s video port too: each drone needs its own",
                            drones[*o].name
                        ),
                    ));
                }
                taken.push((p, i));
            }
        }
        let swarm = Swarm {
            drones,
            safety,
            video,
        };
        for (p, i) in swarm.video_ports(FIRST_VIDEO_PORT).iter().zip(0..) {
            let state = swarm.drones[i].state_port.unwrap_or(DEFAULT_STATE_PORT);
            if *p == state || swarm.drones.iter().any(|d| d.state_port == Some(*p)) {
                return Err(key(
                    format!("drone[{i}].video_port"),
                    format!("{p} is also a state port: give state and video different ports"),
                ));
            }
        }
        Ok(swarm)
    }

    /// Each drone's video port: its own when the file gives one, else the next of `first`,
    /// `first + 1`, … that no drone names.
    pub fn video_ports(&self, first: u16) -> Vec<u16> {
        let named: Vec<u16> = self.drones.iter().filter_map(|d| d.video_port).collect();
        let mut next = first;
        self.drones
            .iter()
            .map(|d| match d.video_port {
                Some(p) => p,
                None => {
                    while named.contains(&next) {
                        next = next.wrapping_add(1);
                    }
                    next = next.wrapping_add(1);
                    next.wrapping_sub(1)
                }
            })
            .collect()
    }
}

fn read_video(v: &FileVideo) -> Result<VideoSettings, (String, String)> {
    let fps = match v.fps.as_deref() {
        None => None,
        Some(t) => Some(
            Fps::ALL
                .into_iter()
                .find(|f| f.word() == t)
                .ok_or_else(|| {
                    (
                        "video.fps".to_string(),
                        format!("'{t}' is not one of low (5 fps), middle (15), high (30)"),
                    )
                })?,
        ),
    };
    let bitrate = match v.bitrate {
        None => None,
        Some(b) if (i64::from(BITRATE_CODES.0)..=i64::from(BITRATE_CODES.1)).contains(&b) => {
            Some(b as u8)
        }
        Some(b) => {
            return Err((
                "video.bitrate".into(),
                format!("{b} is not 0 (the drone chooses) or 1..=5 (Mbit/s)"),
            ))
        }
    };
    let resolution = match v.resolution.as_deref() {
        None => None,
        Some(t) => Some(
            Resolution::ALL
                .into_iter()
                .find(|r| r.word() == t)
                .ok_or_else(|| {
                    (
                        "video.resolution".to_string(),
                        format!("'{t}' is not one of low (480p), high (720p)"),
                    )
                })?,
        ),
    };
    Ok(VideoSettings {
        fps,
        bitrate,
        resolution,
    })
}

/// `192.168.1.21` or `192.168.1.21:8889`.
fn parse_address(text: &str) -> Result<SocketAddr, String> {
    let t = text.trim();
    if let Ok(ip) = t.parse::<IpAddr>() {
        return Ok(SocketAddr::new(ip, COMMAND_PORT));
    }
    match t.parse::<SocketAddr>() {
        Ok(a) if a.port() != 0 => Ok(a),
        _ => Err(format!(
            "'{t}' is not an IP address (give the address the router gave the drone, e.g. 192.168.1.21, or 192.168.1.21:8889)"
        )),
    }
}

/// A built-in mission's name, else a mission file (relative to `dir`).
fn load_mission(text: &str, dir: &Path) -> Result<Mission, MissionError> {
    if let Some(m) = Mission::builtin_named(text.trim()) {
        return Ok(m);
    }
    let p = Path::new(text.trim());
    let path = if p.is_absolute() {
        p.to_path_buf()
    } else {
        dir.join(p)
    };
    Mission::load(&path)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
[safety]
min_separation_m = 0.6
on_drone_failure = "land-one"

[video]
fps = "middle"
bitrate = 3
resolution = "high"

[[drone]]
name = "alpha"
address = "192.168.1.21"
mission = "default"
start = { x = 0.0, y = 0.0, yaw = 0.0 }
serial = "0TQZK7EDU0042"

[[drone]]
name = "bravo"
address = "192.168.1.22:8889"
mission = "course"
start = { x = 1.0, y = 0.0 }
video_port = 11111
"#;

    #[test]
    fn a_good_file_loads_with_its_defaults_filled_in() {
        let s = Swarm::parse(GOOD, Path::new(".")).unwrap();
        assert_eq!(s.drones.len(), 2);
        assert_eq!(s.safety.min_separation_m, 0.6);
        assert_eq!(s.safety.on_drone_failure, OnFailure::LandOne);
        assert_eq!(s.video.fps, Some(Fps::Middle));
        assert_eq!(s.video.bitrate, Some(3));
        assert_eq!(s.video.resolution, Some(Resolution::High));
        assert_eq!(s.drones[0].address, "192.168.1.21:8889".parse().unwrap());
        assert_eq!(s.drones[0].serial.as_deref(), Some("0TQZK7EDU0042"));
        assert_eq!(s.drones[1].mission.name, "course");
        assert_eq!(s.drones[1].start.yaw, 0.0);
        // bravo named 11111, so alpha gets the next free one.
        assert_eq!(s.video_ports(FIRST_VIDEO_PORT), [11112, 11111]);
        // Whole numbers are metres too.
        let minimal = "[[drone]]\nname = \"a\"\naddress = \"10.0.0.5\"\nmission = \"default\"\nstart = { x = 0, y = 2 }\n";
        let s = Swarm::parse(minimal, Path::new(".")).unwrap();
        assert_eq!(s.drones[0].start.y, 2.0);
        assert_eq!(s.safety, Safety::default());
        assert_eq!(s.video, VideoSettings::default());
    }

    /// Every bad file names the key at fault and says what to do.
    #[test]
    fn bad_files_name_the_key() {
        let cases: [(&str, &str, &[&str]); 14] = [
            ("", "", &["`drone`", "add a [[drone]]"]),
            (
                "min_separation_m = 0.6",
                "min_separation_m = -1.0",
                &["`safety.min_separation_m`", "above 0"],
            ),
            (
                "\"land-one\"",
                "\"land-some\"",
                &["land-some", "on_drone_failure"],
            ),
            (
                "fps = \"middle\"",
                "fps = \"fast\"",
                &["`video.fps`", "'fast'"],
            ),
            (
                "bitrate = 3",
                "bitrate = 9",
                &["`video.bitrate`", "9 is not"],
            ),
            (
                "resolution = \"high\"",
                "resolution = \"4k\"",
                &["`video.resolution`"],
            ),
            (
                "address = \"192.168.1.21\"",
                "address = \"drone-one\"",
                &["`drone[0].address`", "not an IP address"],
            ),
            (
                "192.168.1.22:8889",
                "192.168.1.21",
                &["`drone[1].address`", "drone 'alpha''s address too"],
            ),
            (
                "name = \"bravo\"",
                "name = \"alpha\"",
                &["`drone[1].name`", "names must differ"],
            ),
            (
                "x = 1.0, y = 0.0",
                "x = 0.3, y = 0.0",
                &["`drone[1].start`", "closer than safety.min_separation_m"],
            ),
            (
                "video_port = 11111",
                "video_port = 80",
                &["`drone[1].video_port`", "1025..=65535"],
            ),
            (
                "mission = \"course\"",
                "mission = \"no-such-mission.toml\"",
                &[
                    "`drone[1].mission`",
                    "drone 'bravo'",
                    "cannot read mission file",
                ],
            ),
            (
                "serial = \"0TQZK7EDU0042\"",
                "serial = \"0TQ ZK7\"",
                &["`drone[0].serial`", "not a serial"],
            ),
            (
                "start = { x = 1.0, y = 0.0 }",
                "start = { x = 1.0, y = 0.0, z = 2.0 }",
                &["unknown field `z`"],
            ),
        ];
        let mut checked = 0;
        for (from, to, want) in cases {
            let text = if from.is_empty() {
                "[safety]\nmin_separation_m = 0.5\n".to_string()
            } else {
                assert!(GOOD.contains(from), "{from}");
                GOOD.replacen(from, to, 1)
            };
            let e = Swarm::parse(&text, Path::new(".")).unwrap_err().to_string();
            for w in want {
                assert!(e.contains(w), "{to}: {e:?} lacks {w:?}");
                checked += 1;
            }
        }
        let e = Swarm::load(Path::new("/nonexistent/swarm.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("cannot read swarm file /nonexistent/swarm.toml"),
            "{e}"
        );
        checked += 1;
        assert_eq!(checked, 28);
    }
}
