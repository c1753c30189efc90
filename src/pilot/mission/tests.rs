//! Loading and checking missions: the built-in ones, every refusal, the file format.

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
fn the_course_has_bits_of_its_own() {
    use crate::hopfield::{codebook, CodebookConfig, Recognizer, RecognizerConfig};
    // Stored set = the seeded code.
    let regenerated =
        PatternSet::generate(&CodebookConfig::new(GridSize::DEFAULT, 10, COURSE_SEED)).unwrap();
    assert_eq!(regenerated.grids(), course_patterns().grids());
    // Far from every built-in pattern, in every rotation.
    let mut both = PatternSet::builtin().grids();
    both.extend(course_patterns().grids());
    assert!(codebook::analyze(&both).min_distance >= 38);
    // So each mission rejects the other's cards, in each of the four turns: 80 checks.
    let (default, course) = (Mission::builtin(), Mission::course());
    let mut rejected = 0;
    for (flying, other) in [(&default, &course), (&course, &default)] {
        let r = Recognizer::new(flying.patterns.clone(), RecognizerConfig::default()).unwrap();
        for p in &other.patterns.patterns {
            for k in 0..4 {
                let seen = r.recognize(&p.grid.rotated(k));
                assert!(
                    !seen.is_known(),
                    "{} fired for {}'s '{}'",
                    flying.name,
                    other.name,
                    p.name
                );
                rejected += 1;
            }
        }
    }
    assert_eq!(rejected, 80);
}

#[test]
fn patterns_recognition_cannot_tell_apart_are_refused_by_name() {
    let bits = PatternSet::builtin().patterns[0].grid.to_bit_string();
    let other = PatternSet::builtin().patterns[1].grid.clone();
    let mission = |second: &str| {
        format!(
            "[[pattern]]\nname = \"takeoff\"\nbits = \"{bits}\"\ncommands = [\"takeoff\"]\n\
                 [[pattern]]\nname = \"land\"\nbits = \"{second}\"\ncommands = [\"land\"]\n"
        )
    };
    // The same bits twice.
    let e = Mission::parse(&mission(&bits), Path::new(".")).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("'takeoff' and 'land'") && text.contains("same bits"),
        "{text}"
    );
    // The same bits turned a quarter.
    let turned = PatternSet::builtin().patterns[0]
        .grid
        .rotated(1)
        .to_bit_string();
    let e = Mission::parse(&mission(&turned), Path::new(".")).unwrap_err();
    let text = e.to_string();
    assert!(text.contains("'takeoff' and 'land' turned"), "{text}");
    // Two bits apart.
    let mut close: Vec<bool> = PatternSet::builtin().patterns[0].grid.bits().to_vec();
    close[0] = !close[0];
    close[57] = !close[57];
    let close = BitGrid::new(GridSize::DEFAULT, close)
        .unwrap()
        .to_bit_string();
    let e = Mission::parse(&mission(&close), Path::new(".")).unwrap_err();
    assert!(e.to_string().contains("only 2 bits apart"), "{e}");
    // A pattern that reads as itself turned half way round (symmetric under 180°).
    let half: Vec<bool> = (0..100)
        .map(|i| {
            let (r, c) = (i / 10, i % 10);
            let (r, c) = if r * 10 + c < 50 {
                (r, c)
            } else {
                (9 - r, 9 - c)
            };
            (r * 7 + c * 3) % 5 < 2
        })
        .collect();
    let half = BitGrid::new(GridSize::DEFAULT, half).unwrap();
    assert_eq!(half.rotated(2), half);
    let e = Mission::parse(&mission(&half.to_bit_string()), Path::new(".")).unwrap_err();
    assert!(e.to_string().contains("reads as itself turned 180°"), "{e}");
    // Distinct patterns load.
    assert!(Mission::parse(&mission(&other.to_bit_string()), Path::new(".")).is_ok());
}

#[test]
fn builtin_patterns_can_be_named_in_a_mission() {
    let m = Mission::parse(
        "patterns = \"builtin\"\n[[pattern]]\nname = \"p3\"\ncommands = [\"takeoff\"]\n",
        Path::new("/nonexistent"),
    )
    .unwrap();
    assert_eq!(m.patterns.len(), 10);
    assert_eq!(m.patterns.patterns[0].name, "p3");
    assert_eq!(
        m.patterns.patterns[0].grid,
        PatternSet::builtin().patterns[3].grid
    );
    assert_eq!(m.commands(0).len(), 1);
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
    let text =
        format!("[[pattern]]\nname = \"go\"\nbits = \"{BITS}\"\ncommands = [\"forward 900\"]\n");
    let e = one(&text).unwrap_err().to_string();
    assert!(e.contains("'go'") && e.contains("forward 900"), "{e}");
    let text =
        format!("[[pattern]]\nname = \"x\"\nbits = \"{BITS}\"\ncommands = [\"emergency\"]\n");
    assert!(matches!(one(&text), Err(MissionError::BadCommand { .. })));
    let text = format!("[[pattern]]\nname = \"x\"\nbits = \"{BITS}\"\ncommands = [\"dance\"]\n");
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
