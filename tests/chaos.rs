//! The chaos suite's 20-run version (the 500-run result is in docs/reliability.md): the default
//! mission against the simulator on loopback with random faults, and the safety invariants
//! checked from the simulator's record. Its own test binary, because it sends itself SIGTERM
//! (the flights' signal flag turns it into a landing).

use std::sync::atomic::AtomicBool;

use hopdrone::rig::chaos::{self, ChaosConfig};

#[test]
fn twenty_chaos_runs_keep_every_safety_invariant() {
    let cancel = hopdrone::pilot::flight::ctrl_c_flag().unwrap();
    let cfg = ChaosConfig {
        runs: 20,
        seed: 2026,
        // Faster than `bench chaos`'s default (x10) to stay well under a minute.
        time_scale: 15.0,
        run_limit_s: 40.0,
        ..ChaosConfig::default()
    };
    let stop = AtomicBool::new(false);
    let report = chaos::run(&cfg, &cancel, &stop, &mut |r| {
        println!(
            "run {:>2}: {} ({} commands) faults {:?}",
            r.index, r.outcome, r.commands, r.faults
        );
    });
    assert_eq!(report.runs.len(), 20);
    let violations = report.violations();
    assert!(violations.is_empty(), "{violations:#?}");
    // The runs did something: commands flew, faults were injected, and some runs got far.
    let commands: usize = report.runs.iter().map(|r| r.commands).sum();
    assert!(commands > 100, "{commands} commands in 20 runs");
    let kinds = report.faults_by_kind();
    assert!(kinds.len() >= 6, "fault kinds injected: {kinds:?}");
    let took_off = report
        .runs
        .iter()
        .filter(|r| r.fired.first().is_some_and(|f| f == "takeoff"))
        .count();
    assert!(took_off >= 10, "{took_off} of 20 runs took off");
    println!(
        "faults by kind: {kinds:?}; outcomes: {:?}",
        report.outcomes()
    );
}
