//! What the view sends, as JSON: one [`Message`] per server-sent event, each in an
//! [`Envelope`] that numbers it (the SSE `id`, so a reconnecting browser resumes where it was)
//! and says whether it belongs in the transcript. A client that fell further behind than the
//! view keeps gets `{"type":"resync","seq":N}` instead, and should fetch `/api/state` again.
//!
//! [`from_event`] maps every [`Event`] variant with no catch-all arm, so that a variant added to
//! the pilot fails to compile here until the view says how to show it.

use serde::Serialize;

use crate::pilot::{Event, FlightReport};
use crate::tello::state::State;

/// Milliseconds as the page shows them: a tenth of a millisecond is plenty.
pub fn ms(d: std::time::Duration) -> f64 {
    (d.as_secs_f64() * 1e4).round() / 10.0
}

/// One event on `/events`, and one entry of the transcript in `/api/state`.
#[derive(Debug, Clone, Serialize)]
pub struct Envelope {
    /// Increases by one per message; the SSE `id`.
    pub seq: u64,
    /// Milliseconds since the view started.
    pub t_ms: f64,
    /// Whether the page lists it in the transcript (sightings repeat every frame: only the
    /// first of a run is listed, as in the terminal).
    pub log: bool,
    #[serde(flatten)]
    pub message: Message,
}

/// The message kinds, tagged by `type`.
#[derive(Debug, Clone, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Message {
    /// One processed frame: its markers and the vote.
    Frame(FrameJson),
    /// One telemetry packet (the flight's, or the simulator's state in `sim`).
    Telemetry(TelemetryJson),
    /// A marker was recognised (`rotation_deg` of the printed marker in the image).
    Seen {
        frame: u64,
        name: String,
        rotation_deg: u32,
        distance: usize,
        votes: usize,
    },
    Rejected {
        frame: u64,
        reason: String,
    },
    /// A pattern's vote completed and its commands start.
    Fired {
        frame: u64,
        name: String,
        commands: Vec<String>,
    },
    /// A pattern's vote completed but it may not fly now.
    Held {
        frame: u64,
        name: String,
        why: String,
    },
    /// A command left for the drone.
    Command {
        command: String,
    },
    /// The drone's answer (or the client's failure) to a command.
    Reply {
        command: String,
        reply: String,
        ok: bool,
        took_ms: f64,
    },
    /// What a pose-guided action (`approach`, `align`, `center`) measured, decided or ended with.
    Approach {
        text: String,
    },
    /// Something the pilot should know that is no command (a refused Ctrl-Z).
    Notice {
        text: String,
    },
    /// The safety path started (Ctrl-C, the LAND button, a failure).
    Landing {
        why: String,
    },
    /// The flight ended.
    Outcome {
        outcome: String,
    },
    /// Someone asked the view to land (the LAND button, Escape, `POST /api/land`).
    LandRequested {
        by: String,
    },
    /// A line of the simulator's own transcript (`sim --view`).
    Sim {
        sim_t: f64,
        text: String,
    },
}

/// Whether a command's reply means it worked (`ok`, or a value for a read command).
pub fn reply_ok(reply: &str) -> bool {
    !(reply.starts_with("failed") || reply.starts_with("error") || reply.starts_with("unknown"))
}

/// The view's message for a pilot event. Exhaustive on purpose (see the module doc).
pub fn from_event(e: &Event) -> Message {
    match e {
        Event::Recognized {
            frame,
            name,
            rotation,
            distance,
            votes,
        } => Message::Seen {
            frame: *frame,
            name: name.clone(),
            rotation_deg: *rotation as u32 * 90,
            distance: *distance,
            votes: *votes,
        },
        Event::Rejected { frame, reason } => Message::Rejected {
            frame: *frame,
            reason: reason.clone(),
        },
        Event::Fired {
            frame,
            name,
            commands,
        } => Message::Fired {
            frame: *frame,
            name: name.clone(),
            commands: commands.clone(),
        },
        Event::Held { frame, name, why } => Message::Held {
            frame: *frame,
            name: name.clone(),
            why: why.clone(),
        },
        Event::Sent { command } => Message::Command {
            command: command.clone(),
        },
        Event::Replied {
            command,
            reply,
            took,
        } => Message::Reply {
            command: command.clone(),
            reply: reply.clone(),
            ok: reply_ok(reply),
            took_ms: ms(*took),
        },
        Event::Approach { text } => Message::Approach { text: text.clone() },
        Event::Notice { text } => Message::Notice { text: text.clone() },
        Event::Landing { why } => Message::Landing { why: why.clone() },
        Event::Finished { outcome } => Message::Outcome {
            outcome: outcome.clone(),
        },
    }
}

/// A processed frame. Corners are in the frame's pixels (`width` × `height`), the printed
/// top-left first for a recognised marker.
#[derive(Debug, Clone, Serialize)]
pub struct FrameJson {
    /// The picture's number in the stream (the JPEG's `X-Frame`).
    pub frame: u64,
    /// Frames the pilot has processed so far.
    pub processed: u64,
    pub width: u32,
    pub height: u32,
    /// From the frame's arrival to the pilot finishing with it.
    pub age_ms: f64,
    pub detect_ms: f64,
    pub recognize_ms: f64,
    pub sightings: Vec<SightingJson>,
    /// The pattern whose vote is complete in this frame, if any.
    pub candidate: Option<String>,
    /// Frames out of `window` a pattern needs (`need` of `window`).
    pub need: usize,
    pub window: usize,
}

#[derive(Debug, Clone, Serialize)]
pub struct SightingJson {
    pub corners: [[f32; 2]; 4],
    /// The pattern's name when recognised.
    pub name: Option<String>,
    pub rotation_deg: Option<u32>,
    /// Bits off the stored pattern.
    pub distance: Option<usize>,
    /// The pattern's votes in the current window.
    pub votes: Option<usize>,
    /// Why it was rejected, when it was.
    pub reason: Option<String>,
    /// The marker's pose, when the mission gives its printed size (`msg::pose_of`).
    pub pose: Option<PoseJson>,
}

/// Longest `X-Overlay` value sent with a picture: a frame's few markers take a few hundred
/// bytes; a frame full of unknown quads is cut to what fits, so a reply's head stays small.
pub const OVERLAY_MAX: usize = 4096;

/// What a picture's `X-Overlay` header says of its frame: what the grid draws over it.
#[derive(Serialize)]
struct OverlayJson<'a> {
    frame: u64,
    width: u32,
    height: u32,
    need: usize,
    candidate: Option<&'a str>,
}

#[derive(Serialize)]
struct OverlaySightingJson<'a> {
    corners: [[f32; 2]; 4],
    name: Option<&'a str>,
    rotation_deg: Option<u32>,
    votes: Option<usize>,
}

/// JSON in ASCII: every other character as `\uXXXX` (UTF-16), which is where serde_json
/// leaves them (inside strings). A header's value is read as Latin-1 by browsers, so a name
/// in UTF-8 would come out garbled; control characters are already escaped, so no CR or LF
/// can end the header early.
fn ascii_json(s: String) -> String {
    if s.is_ascii() {
        return s;
    }
    let mut out = String::with_capacity(s.len() + 16);
    for c in s.chars() {
        if c.is_ascii() {
            out.push(c);
        } else {
            let mut units = [0u16; 2];
            for u in c.encode_utf16(&mut units) {
                out.push_str(&format!("\\u{u:04x}"));
            }
        }
    }
    out
}

/// The `X-Overlay` header of a picture of frame `f`: the frame's number, size, vote threshold
/// and candidate, and its sightings (corners, name, rotation, votes), recognised ones first,
/// as many as fit in [`OVERLAY_MAX`] bytes; `more` counts those left out. `None` when not even
/// the frame's own fields fit (a candidate's name of kilobytes).
pub fn overlay_header(f: &FrameJson) -> Option<String> {
    let head = OverlayJson {
        frame: f.frame,
        width: f.width,
        height: f.height,
        need: f.need,
        candidate: f.candidate.as_deref(),
    };
    let mut out = ascii_json(serde_json::to_string(&head).ok()?);
    out.pop(); // the closing brace: the sightings follow
    out.push_str(",\"sightings\":[");
    // `],"more":` and a count of at most 20 digits, then `}`.
    let tail_max = 9 + 20 + 1;
    if out.len() + tail_max > OVERLAY_MAX {
        return None;
    }
    let (known, unknown): (Vec<_>, Vec<_>) = f.sightings.iter().partition(|s| s.name.is_some());
    let mut more = 0;
    let mut first = true;
    for s in known.into_iter().chain(unknown) {
        let one = OverlaySightingJson {
            corners: s.corners,
            name: s.name.as_deref(),
            rotation_deg: s.rotation_deg,
            votes: s.votes,
        };
        let Ok(one) = serde_json::to_string(&one) else {
            more += 1;
            continue;
        };
        let one = ascii_json(one);
        if out.len() + usize::from(!first) + one.len() + tail_max > OVERLAY_MAX {
            more += 1;
            continue;
        }
        if !first {
            out.push(',');
        }
        out.push_str(&one);
        first = false;
    }
    out.push_str(&format!("],\"more\":{more}}}"));
    Some(out)
}

/// Where a marker is, seen from the camera.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct PoseJson {
    /// Camera-to-marker distance, metres.
    pub distance_m: f64,
    /// Positive: the marker is to the right of the camera's axis.
    pub bearing_deg: f64,
}

impl From<&crate::detect::pose::MarkerPose> for PoseJson {
    fn from(p: &crate::detect::pose::MarkerPose) -> Self {
        PoseJson {
            distance_m: p.distance(),
            bearing_deg: p.bearing_deg(),
        }
    }
}

/// One telemetry packet with the SDK's field names (`bat`, `h`, `tof`, `pitch`, …; `null` where
/// the packet did not carry the field), and what the view adds.
#[derive(Debug, Clone, Default, Serialize)]
pub struct TelemetryJson {
    #[serde(flatten)]
    pub state: State,
    pub airborne: Option<bool>,
    /// From the packet's arrival to its publication by the view.
    pub age_ms: f64,
    /// Wi-Fi signal-to-noise ratio, when known (a `wifi?` reply, or a field of newer firmware).
    pub snr: Option<i32>,
    /// The simulator's own view of the drone (`sim` only): position (m) and whether it moves.
    pub sim: Option<SimJson>,
}

#[derive(Debug, Clone, Copy, Serialize)]
pub struct SimJson {
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub yaw_deg: f64,
    pub flying: bool,
    pub moving: bool,
    pub streaming: bool,
    pub sim_time: f64,
}

impl TelemetryJson {
    pub fn from_state(s: &State, age: std::time::Duration) -> TelemetryJson {
        TelemetryJson {
            state: s.clone(),
            airborne: s.airborne(),
            age_ms: ms(age),
            snr: ["snr", "wifi"]
                .iter()
                .find_map(|k| s.extra.get(*k))
                .and_then(|v| v.trim().parse().ok()),
            sim: None,
        }
    }
}

/// The flight's summary, once it is over.
#[derive(Debug, Clone, Serialize)]
pub struct ReportJson {
    pub outcome: String,
    pub frames: u64,
    pub fired: Vec<FiredJson>,
    pub latency_median_ms: Option<f64>,
    pub latency_p95_ms: Option<f64>,
    /// Guided steps' pose settle time ([`FlightReport::settle`]), apart from the latency.
    pub settle_median_ms: Option<f64>,
    pub settle_p95_ms: Option<f64>,
    /// Whether the telemetry showed the drone down at the end ([`FlightReport::touchdown`]).
    pub touchdown: String,
    pub processing_median_ms: Option<f64>,
    pub processing_p95_ms: Option<f64>,
}

impl ReportJson {
    pub fn of(r: &FlightReport) -> ReportJson {
        let lat = r.latency_summary();
        let settle = crate::pilot::flight::median_p95(&r.settle);
        let pro = r.processing_summary();
        ReportJson {
            outcome: r.outcome.to_string(),
            frames: r.frames,
            fired: r
                .fired
                .iter()
                .map(|(frame, name)| FiredJson {
                    frame: *frame,
                    name: name.clone(),
                    t_ms: None,
                })
                .collect(),
            latency_median_ms: lat.map(|l| ms(l.0)),
            latency_p95_ms: lat.map(|l| ms(l.1)),
            settle_median_ms: settle.map(|l| ms(l.0)),
            settle_p95_ms: settle.map(|l| ms(l.1)),
            touchdown: r.touchdown.to_string(),
            processing_median_ms: pro.map(|p| ms(p.0)),
            processing_p95_ms: pro.map(|p| ms(p.1)),
        }
    }
}

#[derive(Debug, Clone, Serialize)]
pub struct FiredJson {
    pub frame: u64,
    pub name: String,
    /// When the view heard of it (ms since the view started).
    pub t_ms: Option<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn a_pose_shows_as_distance_and_bearing_right_positive() {
        use crate::detect::pose::{MarkerPose, Solution};
        use glam::{DMat3, DVec3};
        // 3 m ahead and 3 m to the right: 4.24 m away at a bearing of +45°.
        let pose = MarkerPose {
            best: Solution {
                rotation: DMat3::IDENTITY,
                translation: DVec3::new(3.0, 0.0, 3.0),
                reproj_px: 0.1,
            },
            alternative: None,
            ambiguity: 0.0,
        };
        let j = serde_json::to_value(PoseJson::from(&pose)).unwrap();
        assert!((j["distance_m"].as_f64().unwrap() - 18f64.sqrt()).abs() < 1e-9);
        assert!((j["bearing_deg"].as_f64().unwrap() - 45.0).abs() < 1e-9);
    }

    #[test]
    fn every_event_maps_to_its_message_type() {
        let events = [
            Event::Recognized {
                frame: 3,
                name: "turn".into(),
                rotation: 3,
                distance: 2,
                votes: 1,
            },
            Event::Rejected {
                frame: 4,
                reason: "spurious".into(),
            },
            Event::Fired {
                frame: 5,
                name: "turn".into(),
                commands: vec!["cw 180".into()],
            },
            Event::Held {
                frame: 6,
                name: "forward".into(),
                why: "not airborne".into(),
            },
            Event::Sent {
                command: "cw 180".into(),
            },
            Event::Replied {
                command: "cw 180".into(),
                reply: "ok".into(),
                took: Duration::from_millis(1500),
            },
            Event::Landing {
                why: "cancelled".into(),
            },
            Event::Finished {
                outcome: "mission landed".into(),
            },
        ];
        let types: Vec<String> = events
            .iter()
            .map(|e| {
                let v = serde_json::to_value(from_event(e)).unwrap();
                v["type"].as_str().unwrap().to_string()
            })
            .collect();
        assert_eq!(
            types,
            ["seen", "rejected", "fired", "held", "command", "reply", "landing", "outcome"]
        );
        let seen = serde_json::to_value(from_event(&events[0])).unwrap();
        assert_eq!(seen["rotation_deg"], 270);
        let reply = serde_json::to_value(from_event(&events[5])).unwrap();
        assert_eq!(reply["took_ms"], 1500.0);
        assert_eq!(reply["ok"], true);
    }

    fn sighting(name: Option<&str>, x: f32) -> SightingJson {
        SightingJson {
            corners: [[x, 1.5], [x + 10.0, 1.5], [x + 10.0, 11.5], [x, 11.5]],
            name: name.map(String::from),
            rotation_deg: name.map(|_| 90),
            distance: name.map(|_| 2),
            votes: name.map(|_| 3),
            reason: name.is_none().then(|| "spurious".to_string()),
            pose: None,
        }
    }

    fn frame_of(sightings: Vec<SightingJson>, candidate: Option<&str>) -> FrameJson {
        FrameJson {
            frame: 41,
            processed: 40,
            width: 480,
            height: 360,
            age_ms: 3.0,
            detect_ms: 2.0,
            recognize_ms: 0.1,
            sightings,
            candidate: candidate.map(String::from),
            need: 3,
            window: 5,
        }
    }

    #[test]
    fn a_pictures_overlay_header_is_its_frames_markers_in_ascii_json() {
        let f = frame_of(
            vec![sighting(None, 5.0), sighting(Some("tour ↻ née"), 100.5)],
            Some("tour ↻ née"),
        );
        let h = overlay_header(&f).expect("fits");
        assert!(
            h.is_ascii() && !h.contains('\r') && !h.contains('\n'),
            "{h}"
        );
        let v: serde_json::Value = serde_json::from_str(&h).unwrap();
        assert_eq!(
            (v["frame"].as_u64(), v["width"].as_u64()),
            (Some(41), Some(480))
        );
        assert_eq!(
            (v["height"].as_u64(), v["need"].as_u64()),
            (Some(360), Some(3))
        );
        assert_eq!(v["candidate"], "tour ↻ née");
        assert_eq!(v["more"], 0);
        let s = v["sightings"].as_array().unwrap();
        assert_eq!(s.len(), 2);
        // Recognised first, then the unknown one.
        assert_eq!(s[0]["name"], "tour ↻ née");
        assert_eq!(
            (s[0]["rotation_deg"].as_u64(), s[0]["votes"].as_u64()),
            (Some(90), Some(3))
        );
        assert_eq!(s[0]["corners"][1][0].as_f64(), Some(110.5));
        assert!(s[1]["name"].is_null() && s[1]["votes"].is_null());
        assert_eq!(s[1]["corners"][2][1].as_f64(), Some(11.5));
    }

    #[test]
    fn a_frame_full_of_quads_is_cut_to_the_headers_bound_recognised_ones_kept() {
        let mut many: Vec<SightingJson> = (0..200).map(|i| sighting(None, i as f32)).collect();
        many.push(sighting(Some("turn"), 7.0));
        let h = overlay_header(&frame_of(many, None)).expect("fits");
        assert!(h.len() <= OVERLAY_MAX, "{}", h.len());
        let v: serde_json::Value = serde_json::from_str(&h).unwrap();
        let s = v["sightings"].as_array().unwrap();
        assert_eq!(s[0]["name"], "turn");
        let more = v["more"].as_u64().unwrap() as usize;
        assert!(more > 0 && s.len() + more == 201, "{} + {more}", s.len());
        // A candidate's name alone over the bound: no header rather than a broken one.
        let huge = "x".repeat(OVERLAY_MAX);
        assert!(overlay_header(&frame_of(vec![], Some(&huge))).is_none());
    }

    #[test]
    fn replies_that_failed_are_not_ok() {
        assert!(reply_ok("ok"));
        assert!(reply_ok("87"));
        assert!(!reply_ok("error Motor stop"));
        assert!(!reply_ok("failed: no reply from the drone"));
        assert!(!reply_ok("unknown command: x"));
    }

    #[test]
    fn the_envelope_flattens_the_message() {
        let e = Envelope {
            seq: 7,
            t_ms: 12.5,
            log: true,
            message: Message::Landing { why: "x".into() },
        };
        let v = serde_json::to_value(&e).unwrap();
        assert_eq!(v["seq"], 7);
        assert_eq!(v["type"], "landing");
        assert_eq!(v["why"], "x");
        assert_eq!(v["log"], true);
    }

    #[test]
    fn telemetry_keeps_missing_fields_missing_and_reads_the_snr() {
        let mut s = State::parse_str("bat:80;h:120;tof:130;").unwrap();
        s.extra.insert("snr".into(), "42".into());
        let t = TelemetryJson::from_state(&s, Duration::from_millis(3));
        let v = serde_json::to_value(&t).unwrap();
        assert_eq!(v["bat"], 80);
        assert_eq!(v["h"], 120);
        assert!(v["pitch"].is_null());
        assert_eq!(v["airborne"], true);
        assert_eq!(v["snr"], 42);
    }
}
