//! The README's mission example works as written: copied into a file, it loads as a mission,
//! and the README's list of keys names every key the example uses and every key a mission takes.

use std::path::Path;

use hopdrone::pilot::Mission;

/// The README's text.
fn readme() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap()
}

/// The first TOML block of the README's "Missions" section, and the text after it up to the
/// next section (where the keys are listed).
fn mission_section(readme: &str) -> (String, String) {
    let section = &readme[readme.find("\n## Missions").expect("a Missions section")..];
    let section = &section[..section[3..].find("\n## ").map_or(section.len(), |i| i + 3)];
    let start = section.find("```toml\n").expect("a TOML block") + "```toml\n".len();
    let len = section[start..].find("```").expect("the block ends");
    (
        section[start..start + len].to_string(),
        section[start + len..].to_string(),
    )
}

#[test]
fn the_readme_mission_loads_and_its_keys_are_all_listed() {
    let (block, after) = mission_section(&readme());
    assert!(!block.contains('…'), "the example is cut short:\n{block}");
    let m = Mission::parse(&block, Path::new(".")).unwrap_or_else(|e| panic!("{e}\n{block}"));
    // What the example says it does.
    assert_eq!(m.name, "my course");
    assert_eq!((m.vote.need, m.vote.window), (3, 5));
    let names: Vec<&str> = m
        .patterns
        .patterns
        .iter()
        .map(|p| p.name.as_str())
        .collect();
    assert_eq!(names, ["takeoff", "go-over", "land", "spare"]);
    assert_eq!(m.commands(0).len(), 1);
    assert_eq!(m.commands(1).len(), 3);
    assert!(m.commands(3).is_empty());
    assert!(m.bindings[0].once && !m.bindings[1].once);
    assert_eq!(m.marker_size(1), Some(0.2));
    assert_eq!(m.marker_size(2), Some(0.15));
    let mut checked = 10;
    // Every key the example uses (commented ones too) is in the list after it, and so is every
    // key a mission takes.
    let mut keys: Vec<String> = block
        .lines()
        .map(|l| l.trim_start_matches(['#', ' ']))
        .filter_map(|l| {
            let key = l.split([' ', '=']).next()?;
            (l.contains(" = ") && !key.is_empty()).then(|| key.to_string())
        })
        .collect();
    keys.extend(["vote".to_string(), "pattern".to_string()]);
    for key in [
        "name",
        "size",
        "once",
        "marker_size",
        "patterns",
        "need",
        "window",
        "bits",
        "commands",
    ] {
        assert!(keys.iter().any(|k| k == key), "{key} not in the example");
    }
    for key in &keys {
        let listed = if key == "pattern" {
            after.contains("`[[pattern]]`")
        } else if key == "vote" {
            after.contains("`[vote]`")
        } else {
            after.contains(&format!("`{key}`"))
        };
        assert!(listed, "key {key} is not in the README's list");
        checked += 1;
    }
    assert!(checked >= 10 + 11, "{checked}");
}
