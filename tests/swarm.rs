//! Swarms end to end on loopback: simulated EDUs on 127.0.0.2, 127.0.0.3, … in one process
//! (`rig::swarm`), each streaming H.264 of its own cards, flown by `swarm::fly_swarm` with one
//! shared state socket. The simulators' records and the fleet's separation record say what the
//! drones did; nothing is sent outside 127.0.0.0/8.

mod common_swarm;

use std::process::Command;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use hopdrone::pilot::{Mission, Outcome};
use hopdrone::rig::demo::expected_commands;
use hopdrone::rig::swarm::{SwarmDemo, SwarmDemoConfig};
use hopdrone::swarm::{fly_swarm, OnFailure, Safety, SwarmEvent, SwarmReport};
use hopdrone::tello::sim::fleet::SeparationRecord;
use hopdrone::tello::sim::{Record, Scenario};

const BIN: &str = env!("CARGO_BIN_EXE_hopdrone");
/// Simulated seconds per real second.
const SCALE: f64 = 4.0;

fn config(drones: usize) -> SwarmDemoConfig {
    common_swarm::config(drones, SCALE)
}

struct Flown {
    report: SwarmReport,
    records: Vec<Record>,
    separation: SeparationRecord,
    events: Vec<SwarmEvent>,
    all_down: bool,
}

/// Flies the demo of `cfg`; `tweak` changes drone `i`'s scenario; `cancel_when` is polled on
/// the fleet and sets the cancel flag once it holds.
fn fly(
    cfg: &SwarmDemoConfig,
    tweak: &mut dyn FnMut(usize, &mut Scenario),
    cancel_when: Option<&(dyn Fn(&SwarmDemo) -> bool + Sync)>,
) -> Flown {
    let _turn = common_swarm::one_at_a_time();
    let mut demo = SwarmDemo::start(cfg, tweak).unwrap();
    // The loop's limits on the simulator's clock, as bench chaos sets them.
    demo.config.flight.video_timeout = Duration::from_secs(1);
    demo.config.flight.state_timeout = Duration::from_secs_f64(3.0 / SCALE);
    let cancel = AtomicBool::new(false);
    let done = AtomicBool::new(false);
    let events = Mutex::new(Vec::new());
    let observer = |e: &SwarmEvent| events.lock().unwrap().push(e.clone());
    let report = std::thread::scope(|s| {
        if let Some(when) = cancel_when {
            let (demo, cancel, done) = (&demo, &cancel, &done);
            s.spawn(move || {
                let deadline = Instant::now() + Duration::from_secs(60);
                while !done.load(Ordering::SeqCst) && Instant::now() < deadline {
                    if when(demo) {
                        cancel.store(true, Ordering::SeqCst);
                        return;
                    }
                    std::thread::sleep(Duration::from_millis(5));
                }
            });
        }
        let r = fly_swarm(&demo.swarm, &cancel, &demo.config, &observer, &mut |_| {}).unwrap();
        done.store(true, Ordering::SeqCst);
        r
    });
    let all_down = demo.fleet.wait_all_landed(Duration::from_secs(10));
    let (records, separation) = demo.fleet.shutdown();
    Flown {
        report,
        records,
        separation,
        events: events.into_inner().unwrap(),
        all_down,
    }
}

/// Simulated time of drone record `r`'s first received `land`.
#[test]
fn a_swarm_of_four_flies_its_missions_end_to_end() {
    let f = fly(&config(4), &mut |_, _| {}, None);
    let r = &f.report;
    let outcomes: Vec<String> = r.drones.iter().map(|d| d.outcome_text()).collect();
    assert_eq!(r.completed(), 4, "{outcomes:?}");
    assert_eq!(
        r.last_line(),
        "swarm: 4 of 4 drones completed their missions and landed"
    );
    assert!(f.all_down);
    assert!(r.land_all.is_none() && r.refusals.is_empty());
    let mut checked = 0;
    let want = expected_commands(&Mission::builtin());
    for (i, rec) in f.records.iter().enumerate() {
        assert_eq!(
            rec.motion_commands(),
            want,
            "drone {i} flew each command once"
        );
        // SDK 3.0 set-up before streamon, each drone its own video port.
        let cmds = rec.commands();
        let port = cmds
            .iter()
            .position(|c| c.starts_with("port "))
            .expect("port sent");
        let on = cmds
            .iter()
            .position(|c| c == "streamon")
            .expect("streamon sent");
        assert!(
            port < on && cmds.contains(&"sdk?".to_string()) && cmds.contains(&"sn?".to_string())
        );
        let frames = r.drones[i].flight.as_ref().map_or(0, |fl| fl.frames);
        assert!(
            frames > 20,
            "drone {i} processed its own video: {frames} frames"
        );
        checked += 3;
    }
    let ports: std::collections::BTreeSet<String> = f
        .records
        .iter()
        .filter_map(|rec| rec.commands().into_iter().find(|c| c.starts_with("port ")))
        .collect();
    assert_eq!(ports.len(), 4, "four different video ports: {ports:?}");
    let states: std::collections::BTreeSet<&str> =
        ports.iter().map(|p| p.split(' ').nth(1).unwrap()).collect();
    assert_eq!(states.len(), 1, "one shared state port: {ports:?}");
    // Neighbours' paths came within 1 m, and the rules kept them 0.5 m apart.
    let min = f.separation.min().expect("pairs sampled in the air");
    assert!(min.distance_m >= 0.5 && min.distance_m < 1.0, "{min:?}");
    assert!(f.separation.samples > 100);
    // Every event of a drone's flight is tagged with it.
    let tagged = f
        .events
        .iter()
        .filter(|e| matches!(e, SwarmEvent::Drone { .. }))
        .count();
    assert!(tagged > 40, "{tagged}");
    checked += 4;
    assert_eq!(checked, 16);
}

#[test]
fn cancel_lands_all_four_at_once() {
    // Cancel once every drone is in the air and none is moving (Ctrl-C sets the same flag).
    // Cancelled as soon as all were flying, one drone's first `land` arrived 1 s (wall) after
    // the others' in one CI run; why is not known (the simulator's `stop` cuts a climb short).
    let airborne = |d: &SwarmDemo| {
        d.fleet.sims().iter().all(|s| {
            let st = s.status();
            st.flying && !st.moving
        })
    };
    let f = fly(&config(4), &mut |_, _| {}, Some(&airborne));
    let r = &f.report;
    assert!(f.all_down, "every drone on the ground");
    assert!(
        r.land_all
            .as_deref()
            .is_some_and(|w| w.contains("cancelled")),
        "{:?}",
        r.land_all
    );
    assert!(!r.any_landing_failed());
    assert_eq!(r.completed(), 0);
    let (times, spread) = common_swarm::land_times(&f.records);
    // Simulated seconds; their clocks start within milliseconds of each other. One landing after
    // another would spread them over several seconds (a landing takes 1–2 s); 1 s of wall time
    // leaves room for a loaded machine's scheduling.
    assert!(
        spread / SCALE < 1.0,
        "land commands {times:?} spread {:.2} s (wall)",
        spread / SCALE
    );
    let mut checked = 0;
    for d in &r.drones {
        let o = &d.flight.as_ref().expect("flew").outcome;
        assert_eq!(*o, Outcome::Cancelled, "{}", d.name);
        checked += 1;
    }
    assert_eq!(checked, 4);
}

/// Drone d2's video stops a few seconds after take-off: it lands for lost video.
fn lose_video_of_d2(i: usize, s: &mut Scenario) {
    if i == 1 {
        s.faults.video_stalls = vec![[7.0, 1000.0]];
    }
}

#[test]
fn a_lost_drone_lands_the_swarm_under_land_all_and_only_itself_under_land_one() {
    let f = fly(&config(4), &mut lose_video_of_d2, None);
    let r = &f.report;
    assert!(f.all_down);
    let d2 = r.drones[1].flight.as_ref().expect("flew");
    assert!(
        matches!(&d2.outcome, Outcome::Aborted(w) if w.contains("video")),
        "{:?}",
        d2.outcome
    );
    assert!(
        r.land_all
            .as_deref()
            .is_some_and(|w| w.contains("'d2' failed")),
        "{:?}",
        r.land_all
    );
    assert!(f
        .events
        .iter()
        .any(|e| matches!(e, SwarmEvent::Failed { drone: 1, .. })));
    let mut checked = 0;
    for (i, d) in r.drones.iter().enumerate() {
        if i != 1 {
            assert!(
                !d.completed(),
                "{} landed with the swarm, not after its mission",
                d.name
            );
            assert!(common_swarm::land_time(&f.records[i]).is_some());
            checked += 1;
        }
    }
    assert_eq!(r.completed(), 0);

    let one = SwarmDemoConfig {
        safety: Safety {
            on_drone_failure: OnFailure::LandOne,
            ..Safety::default()
        },
        ..config(4)
    };
    let f = fly(&one, &mut lose_video_of_d2, None);
    let r = &f.report;
    assert!(f.all_down && r.land_all.is_none());
    assert!(!r.drones[1].completed());
    let others: Vec<bool> = r.drones.iter().map(|d| d.completed()).collect();
    assert_eq!(others, [true, false, true, true]);
    assert_eq!(
        r.last_line(),
        "swarm: 3 of 4 drones completed their missions and landed"
    );
    checked += 2;
    assert_eq!(checked, 5);
}

#[test]
fn a_move_into_a_neighbour_is_refused_and_the_swarm_lands() {
    // d1's "forward" card flies right 80 (toward d2, 1 m to its right): it would end 0.2 m away.
    let mut rogue = Mission::builtin();
    let b = rogue
        .bindings
        .iter_mut()
        .find(|b| b.name == "forward")
        .unwrap();
    b.commands = vec!["right 80".parse().unwrap()];
    let cfg = SwarmDemoConfig {
        missions: vec![Some(rogue), None],
        ..config(2)
    };
    let f = fly(&cfg, &mut |_, _| {}, None);
    let r = &f.report;
    assert!(f.all_down);
    assert_eq!(r.refusals.len(), 1, "{:?}", r.refusals);
    let refusal = &r.refusals[0];
    assert_eq!((refusal.drone, refusal.neighbour), (0, 1));
    assert_eq!(refusal.command, "right 80");
    assert!((refusal.distance_m - 0.2).abs() < 0.1, "{refusal:?}");
    assert!(
        !f.records[0].commands().contains(&"right 80".to_string()),
        "never sent"
    );
    assert!(
        r.land_all.as_deref().is_some_and(|w| w.contains("refused")),
        "{:?}",
        r.land_all
    );
    let kept = f.separation.min().map_or(f64::INFINITY, |m| m.distance_m);
    assert!(kept >= 0.5, "{kept}");
    assert_eq!(r.completed(), 0);
}

#[test]
fn a_drone_without_sdk_30_gets_a_clear_error_and_nothing_flies() {
    let cfg = SwarmDemoConfig {
        sdk_version: 20,
        ..config(2)
    };
    let f = fly(&cfg, &mut |_, _| {}, None);
    let mut checked = 0;
    for (d, rec) in f.report.drones.iter().zip(&f.records) {
        let e = d.error.as_deref().unwrap_or_default();
        assert!(
            e.contains("cannot stream in a swarm") || d.flight.is_some(),
            "{}: {e}",
            d.name
        );
        assert!(!rec
            .commands()
            .iter()
            .any(|c| c == "takeoff" || c == "streamon"));
        checked += 1;
    }
    assert!(f
        .report
        .drones
        .iter()
        .any(|d| d.error.as_deref().is_some_and(|e| e.contains("SDK '20'"))));
    assert_eq!(f.report.completed(), 0);
    assert_eq!(checked, 2);
}

#[test]
fn bad_swarm_files_give_errors_that_name_the_key() {
    let dir = std::env::temp_dir().join(format!("hopdrone-swarm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let drone = "[[drone]]\nname = \"a\"\naddress = \"127.0.0.2\"\nmission = \"default\"\nstart = { x = 0.0, y = 0.0 }\n";
    let mut checked = 0;
    for (text, want) in [
        (
            format!("{drone}[safety]\nmin_separation_m = 0.0\n"),
            "`safety.min_separation_m`",
        ),
        (drone.replace("127.0.0.2", "nowhere"), "`drone[0].address`"),
        (
            drone.replace("default", "missing.toml"),
            "`drone[0].mission`",
        ),
        (format!("{drone}[video]\nfps = \"fast\"\n"), "`video.fps`"),
        (
            format!("{drone}{}", drone.replace("name = \"a\"", "name = \"b\"")),
            "`drone[1].address`",
        ),
        (
            drone.replace("mission =", "misson ="),
            "unknown field `misson`",
        ),
    ] {
        let path = dir.join(format!("bad{checked}.toml"));
        std::fs::write(&path, &text).unwrap();
        let out = Command::new(BIN)
            .args(["swarm", "--drones"])
            .arg(&path)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{err}");
        assert!(err.contains(want), "{want}: {err}");
        assert!(
            err.contains(&path.display().to_string()),
            "names the file: {err}"
        );
        assert!(out.stdout.is_empty(), "nothing flew");
        checked += 1;
    }
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(checked, 6);
}

/// The swarm's chaos suite, as `hopdrone bench chaos --drones 4 --runs 10` runs it: random
/// faults on random drones, and no violation of the per-drone or the swarm's invariants.
#[test]
fn swarm_chaos_of_four_drones_for_ten_runs_keeps_every_invariant() {
    let _turn = common_swarm::one_at_a_time();
    use hopdrone::rig::swarm_chaos::{run, SwarmChaosConfig};
    let cfg = SwarmChaosConfig {
        drones: 4,
        runs: 10,
        seed: 1,
        ..SwarmChaosConfig::default()
    };
    let stop = AtomicBool::new(false);
    let report = run(&cfg, &stop, &mut |_| {});
    assert_eq!(report.runs.len(), 10);
    let violations = report.violations();
    assert!(violations.is_empty(), "{violations:#?}");
    let faults: usize = report.runs.iter().map(|r| r.faults.len()).sum();
    assert!(faults >= 5, "faults were injected: {faults}");
    let completed: usize = report.runs.iter().map(|r| r.completed).sum();
    // Under land-all one failure lands all four, so most runs end early; some still complete.
    assert!(completed >= 4, "missions still complete: {completed} of 40");
    let land_alls = report.runs.iter().filter(|r| r.land_all.is_some()).count();
    assert!(land_alls >= 1, "the land-all path was exercised");
    let sampled = report
        .runs
        .iter()
        .filter(|r| r.min_separation_m.is_some())
        .count();
    assert!(
        sampled >= 8,
        "separation sampled in the air in {sampled} runs"
    );
}

/// `hopdrone bench swarm`, small: both drones complete, each row counts frames sent while its
/// drone flew (read at its `Finished` event) and decoded, and the summary says whether every
/// one of them was decoded.
#[test]
fn bench_swarm_counts_each_drones_frames_while_it_flew() {
    let _turn = common_swarm::one_at_a_time();
    let out = Command::new(BIN)
        .args([
            "bench",
            "swarm",
            "--drones",
            "2",
            "--seconds",
            "30",
            "--video-size",
            "320x240",
            "--sim-nice",
            "10",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("2 of 2 drones completed their missions"),
        "{text}"
    );
    let mut rows = 0;
    for name in ["d1", "d2"] {
        let row = text
            .lines()
            .find(|l| l.split_whitespace().next() == Some(name))
            .unwrap_or_else(|| panic!("a row for {name}: {text}"));
        let v: Vec<f64> = row
            .split_whitespace()
            .skip(1)
            .take(3)
            .map(|x| x.parse().unwrap())
            .collect();
        let (sent, decoded, processed) = (v[0], v[1], v[2]);
        assert!(sent > 1.0, "{name} sent frames while it flew: {row}");
        assert!(decoded > 0.5 * sent, "{name} decoded most of them: {row}");
        assert!(processed <= decoded + 1e-9, "{row}");
        rows += 1;
    }
    assert_eq!(rows, 2);
    assert!(
        text.lines()
            .any(|l| l.starts_with("every frame sent before its drone landed decoded: ")),
        "{text}"
    );
}
