//! The chaos suite (`hopdrone bench chaos`): the default mission flown against the simulator
//! again and again, each run with random faults, and the safety invariants checked from the
//! simulator's own record of what it received and did.
//!
//! Every run draws its faults from the run's seed (so a failing run repeats with
//! `--seed S --first I --runs 1`): datagram loss on every port, lost and late replies,
//! video and telemetry stalls, a battery sag, the go-over card shown again after its sequence,
//! refused landings, lost moves, replies later than the safety stop's wait while the telemetry
//! stalls, a failed send, a transcript output that blocks or fails, and SIGTERM or a panic at a
//! random moment. Times are simulated
//! seconds; the client's and the loop's limits that model the drone's clock (auto-land,
//! keep-alive, lost-move window, landing retries) are scaled by the time scale, the ones that
//! guard real work (decoding, the video timeout) are not.
//!
//! The invariants, checked on the record:
//! - no move executed twice for one firing;
//! - the drone on the ground at the end of every run, landed by the pilot (never by the
//!   drone's own auto-land), and no failed landing;
//! - nothing but `land` after a refused `land`;
//! - no command while another is in flight (`stop`, `emergency` and `land` excepted: the safety
//!   path's, which cut a move short or repeat a landing);
//! - no panic escapes [`crate::pilot::fly`].

use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::demo::{Demo, DemoConfig};
use crate::pilot::flight::{FlightConfig, InjectPanic, Outcome};
use crate::pilot::mission::Mission;
use crate::pilot::sequence::panic_message;
use crate::pilot::transcript::{LineSink, Transcript};
use crate::tello::command::{parse_unchecked, CommandClass};
use crate::tello::sim::video::VideoSettings;
use crate::tello::sim::{EventKind, Record, Scenario};
use crate::tello::ClientConfig;

/// How the suite runs.
#[derive(Debug, Clone)]
pub struct ChaosConfig {
    pub runs: usize,
    /// Index of the first run (to repeat one run: `first = i`, `runs = 1`).
    pub first: usize,
    pub seed: u64,
    /// Simulated seconds per real second.
    pub time_scale: f64,
    /// Camera frames per real second, and the camera's size (small keeps runs cheap).
    pub fps: u32,
    pub width: u32,
    pub height: u32,
    /// A run that has not ended after this many simulated seconds is cancelled (and lands).
    pub run_limit_s: f64,
    /// Send a real SIGTERM to this process as one of the faults. Needs the cancel flag to be
    /// [`crate::pilot::flight::ctrl_c_flag`]'s, or the signal would end the process.
    pub sigterm: bool,
}

impl Default for ChaosConfig {
    fn default() -> Self {
        ChaosConfig {
            runs: 20,
            first: 0,
            seed: 1,
            time_scale: 10.0,
            fps: 15,
            width: 480,
            height: 360,
            run_limit_s: 50.0,
            sigterm: true,
        }
    }
}

/// One run's result.
#[derive(Debug, Clone)]
pub struct RunResult {
    pub index: usize,
    /// The faults injected, by kind, with their parameters.
    pub faults: Vec<(&'static str, String)>,
    pub outcome: String,
    /// Patterns fired, in order.
    pub fired: Vec<String>,
    /// Whether the whole mission flew and landed.
    pub completed: bool,
    pub violations: Vec<String>,
    /// Commands the simulator received.
    pub commands: usize,
    /// The simulator's record in short (`time  what`), to see what happened in a bad run.
    pub record: Vec<String>,
    pub real_time: Duration,
}

/// The whole suite's result.
#[derive(Debug, Clone, Default)]
pub struct ChaosReport {
    pub runs: Vec<RunResult>,
}

impl ChaosReport {
    /// Runs in which each kind of fault was injected.
    pub fn faults_by_kind(&self) -> BTreeMap<&'static str, usize> {
        let mut m = BTreeMap::new();
        for r in &self.runs {
            for (k, _) in &r.faults {
                *m.entry(*k).or_default() += 1;
            }
        }
        m
    }

    /// Runs per outcome (the reason's first words).
    pub fn outcomes(&self) -> BTreeMap<String, usize> {
        let mut m = BTreeMap::new();
        for r in &self.runs {
            let key: String = r
                .outcome
                .split([':', '('])
                .next()
                .unwrap_or("")
                .trim()
                .to_string();
            *m.entry(key).or_default() += 1;
        }
        m
    }

    pub fn violations(&self) -> Vec<(usize, &str)> {
        self.runs
            .iter()
            .flat_map(|r| r.violations.iter().map(move |v| (r.index, v.as_str())))
            .collect()
    }

    pub fn completed(&self) -> usize {
        self.runs.iter().filter(|r| r.completed).count()
    }
}

/// Faults of one run, drawn from its seed.
struct Draw {
    scenario: Scenario,
    faults: Vec<(&'static str, String)>,
    /// Simulated time and level of a battery sag.
    sag: Option<(f64, f64)>,
    /// Simulated time of a SIGTERM.
    sigterm: Option<f64>,
    panic: Option<InjectPanic>,
    /// Commands whose first send fails.
    fail_send: Vec<String>,
    /// What becomes of the transcript's output.
    output: Output,
}

/// The transcript's output in a run: what a terminal or pipe can do to it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Output {
    /// Writes go through.
    Open,
    /// Every write blocks until the run is over (a paused terminal, a reader that stopped).
    Blocked,
    /// Every write fails (a closed pipe or terminal).
    Closed,
}

fn draw(seed: u64, cfg: &ChaosConfig) -> Draw {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut scenario = Scenario::builtin();
    scenario.seed = seed;
    let mut faults = Vec::new();
    let k = cfg.time_scale;
    let f = &mut scenario.faults;
    if rng.random_bool(0.25) {
        f.loss = rng.random_range(0.0..0.2);
        f.command_loss = rng.random_range(0.0..0.2);
        faults.push((
            "datagram loss",
            format!(
                "{:.0} % state/video, {:.0} % commands",
                f.loss * 100.0,
                f.command_loss * 100.0
            ),
        ));
    }
    if rng.random_bool(0.2) {
        f.reply_drop = rng.random_range(0.0..0.2);
        faults.push(("reply drops", format!("{:.0} %", f.reply_drop * 100.0)));
    }
    if rng.random_bool(0.2) {
        f.reply_delay_rate = rng.random_range(0.1..0.6);
        let sim_ms = rng.random_range(0.0..2000.0);
        f.reply_delay_ms = (sim_ms / k) as u64;
        faults.push((
            "reply delays",
            format!(
                "{:.0} % by {:.2} s",
                f.reply_delay_rate * 100.0,
                sim_ms / 1e3
            ),
        ));
    }
    if rng.random_bool(0.2) {
        let stall = [rng.random_range(2.0..25.0), rng.random_range(0.5..5.0)];
        f.video_stalls.push(stall);
        faults.push((
            "video stall",
            format!("at {:.1} s for {:.1} s", stall[0], stall[1]),
        ));
    }
    if rng.random_bool(0.2) {
        let stall = [rng.random_range(2.0..25.0), rng.random_range(0.5..5.0)];
        f.state_stalls.push(stall);
        faults.push((
            "telemetry stall",
            format!("at {:.1} s for {:.1} s", stall[0], stall[1]),
        ));
    }
    if rng.random_bool(0.2) {
        f.refuse_land = rng.random_range(1..=3);
        faults.push(("refused landing", format!("{} times", f.refuse_land)));
    }
    if rng.random_bool(0.2) {
        f.move_loss = rng.random_range(0.1..0.5);
        faults.push(("lost moves", format!("{:.0} %", f.move_loss * 100.0)));
    }
    if rng.random_bool(0.2) {
        // The go-over card again, beside the turn card, once its sequence is over: it must not
        // fly go-over a second time.
        if let Some(mut again) = scenario
            .markers
            .iter()
            .find(|m| m.name == "go-over")
            .cloned()
        {
            let turn = scenario.markers.iter().find(|m| m.name == "turn");
            if let Some(turn) = turn {
                again.position = [turn.position[0] + 0.25, turn.position[1], turn.position[2]];
            }
            again.show_after = Some("down 30".into());
            again.hide_after = Some("cw 180".into());
            scenario.markers.push(again);
            faults.push(("card shown again", "go-over, after its sequence".into()));
        }
    }
    let sag = rng.random_bool(0.2).then(|| {
        let at = rng.random_range(3.0..20.0);
        let level = rng.random_range(5.0..30.0);
        faults.push(("battery sag", format!("to {level:.0} % at {at:.1} s")));
        (at, level)
    });
    let sigterm = (cfg.sigterm && rng.random_bool(0.1)).then(|| {
        let at = rng.random_range(1.0..25.0);
        faults.push(("SIGTERM", format!("at {at:.1} s")));
        at
    });
    let panic = rng.random_bool(0.1).then(|| {
        if rng.random_bool(0.5) {
            let frames = rng.random_range(5..150);
            faults.push(("panic", format!("in perception at frame {frames}")));
            InjectPanic::Perception { frames }
        } else {
            let nth = rng.random_range(0..6);
            let step = rng.random_range(0..2);
            faults.push((
                "panic",
                format!("on the command thread, firing {nth} step {step}"),
            ));
            InjectPanic::Sequence { nth, step }
        }
    });
    // Drawn last, so that the draws above stay what they were for every seed.
    if rng.random_bool(0.15) {
        // Replies later than the safety stop's wait, while the telemetry stalls: the landing
        // must not take the stop's late `ok` for land's.
        let f = &mut scenario.faults;
        f.reply_delay_rate = rng.random_range(0.6..1.0);
        let sim_ms = rng.random_range(1200.0..3000.0);
        f.reply_delay_ms = (sim_ms / k) as u64;
        let stall = [rng.random_range(3.0..25.0), rng.random_range(3.0..10.0)];
        f.state_stalls.push(stall);
        faults.push((
            "late replies, stale state",
            format!(
                "{:.0} % by {:.2} s; telemetry stalls at {:.1} s for {:.1} s",
                f.reply_delay_rate * 100.0,
                sim_ms / 1e3,
                stall[0],
                stall[1]
            ),
        ));
    }
    let mut fail_send = Vec::new();
    if rng.random_bool(0.15) {
        const SENDS: [&str; 5] = ["stop", "land", "takeoff", "forward 60", "battery?"];
        let c = SENDS[rng.random_range(0..SENDS.len())];
        fail_send.push(c.to_string());
        faults.push(("failed send", format!("the first '{c}'")));
    }
    let output = match rng.random_range(0..10) {
        0 => {
            faults.push(("output blocked", "every transcript write blocks".into()));
            Output::Blocked
        }
        1 => {
            faults.push(("output closed", "every transcript write fails".into()));
            Output::Closed
        }
        _ => Output::Open,
    };
    Draw {
        scenario,
        faults,
        sag,
        sigterm,
        panic,
        fail_send,
        output,
    }
}

/// The transcript's writer in a run: it keeps nothing, and blocks or fails as drawn. A blocked
/// writer is released when `released` is set (the run is over), so that no thread outlives it.
struct RunOutput {
    mode: Output,
    released: Arc<AtomicBool>,
}

impl std::io::Write for RunOutput {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self.mode {
            Output::Open => Ok(buf.len()),
            Output::Closed => Err(std::io::Error::from(std::io::ErrorKind::BrokenPipe)),
            Output::Blocked => {
                while !self.released.load(Ordering::SeqCst) {
                    std::thread::sleep(Duration::from_millis(5));
                }
                Ok(buf.len())
            }
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        Ok(())
    }
}

/// The client's limits on a simulator's clock running `k` times faster than real time: what
/// models the drone (timeouts, keep-alive, the lost-move window, landing retries) is scaled.
pub fn client_config(k: f64) -> ClientConfig {
    let s = |secs: f64, min: f64| Duration::from_secs_f64((secs / k).max(min));
    ClientConfig {
        reply_timeout: s(7.0, 0.3),
        read_timeout: s(3.0, 0.2),
        takeoff_land_timeout: s(20.0, 1.0),
        motion_margin: s(5.0, 0.3),
        late_reply_grace: s(1.0, 0.05),
        keepalive: Some(s(5.0, 0.1)),
        landing_retry_for: s(30.0, 2.0),
        land_retry_pause: s(0.5, 0.02),
        safety_stop_timeout: s(1.0, 0.1),
        lost_move_after: s(5.0, 0.3),
        ..ClientConfig::default()
    }
}

fn flight_config(k: f64, panic: Option<InjectPanic>) -> FlightConfig {
    let s = |secs: f64, min: f64| Duration::from_secs_f64((secs / k).max(min));
    FlightConfig {
        video_timeout: s(3.0, 1.0),
        state_timeout: s(3.0, 0.3),
        startup_timeout: Duration::from_secs(15),
        max_airborne: Some(s(300.0, 5.0)),
        inject_panic: panic,
        ..FlightConfig::default()
    }
}

/// Runs the suite; `cancel` is the flights' cancel flag (reset before each run), and
/// `progress` sees each run as it ends. Stops early when `stop` is set.
pub fn run(
    cfg: &ChaosConfig,
    cancel: &Arc<AtomicBool>,
    stop: &AtomicBool,
    progress: &mut dyn FnMut(&RunResult),
) -> ChaosReport {
    let mission = Mission::builtin();
    let mut report = ChaosReport::default();
    for index in cfg.first..cfg.first + cfg.runs {
        if stop.load(Ordering::SeqCst) {
            break;
        }
        let seed = cfg.seed.wrapping_mul(1_000_003).wrapping_add(index as u64);
        let r = run_one(index, seed, cfg, &mission, cancel);
        progress(&r);
        report.runs.push(r);
    }
    report
}

fn run_one(
    index: usize,
    seed: u64,
    cfg: &ChaosConfig,
    mission: &Mission,
    cancel: &Arc<AtomicBool>,
) -> RunResult {
    let t0 = Instant::now();
    let d = draw(seed, cfg);
    let mut result = RunResult {
        index,
        faults: d.faults.clone(),
        outcome: String::new(),
        fired: Vec::new(),
        completed: false,
        violations: Vec::new(),
        commands: 0,
        record: Vec::new(),
        real_time: Duration::ZERO,
    };
    let mut scenario = d.scenario;
    if let Err(e) = Demo::resolve(mission, &mut scenario) {
        result.violations.push(format!("setup: {e}"));
        return result;
    }
    let demo = match Demo::start(
        scenario,
        &DemoConfig {
            time_scale: cfg.time_scale,
            fps: cfg.fps,
            video: VideoSettings {
                width: cfg.width,
                height: cfg.height,
                bitrate_bps: 1_000_000,
                ..VideoSettings::default()
            },
            client: Some(ClientConfig {
                fail_first_send: d.fail_send.clone(),
                ..client_config(cfg.time_scale)
            }),
        },
    ) {
        Ok(d) => d,
        Err(e) => {
            result.violations.push(format!("setup: {e}"));
            return result;
        }
    };
    cancel.store(false, Ordering::SeqCst);
    let done = AtomicBool::new(false);
    let flight = flight_config(cfg.time_scale, d.panic);
    let released = Arc::new(AtomicBool::new(false));
    let mut transcript = Transcript::new(LineSink::spawn(
        "chaos-transcript",
        RunOutput {
            mode: d.output,
            released: released.clone(),
        },
        64,
    ));
    let fly = std::thread::scope(|s| {
        s.spawn(|| {
            // The run's clock: the limit, the battery sag, the SIGTERM.
            let (mut sagged, mut termed) = (d.sag.is_none(), d.sigterm.is_none());
            while !done.load(Ordering::SeqCst) {
                let t = demo.sim.status().sim_time;
                if let Some((at, level)) = d.sag {
                    if !sagged && t >= at {
                        demo.sim.set_battery(level);
                        sagged = true;
                    }
                }
                if let Some(at) = d.sigterm {
                    if !termed && t >= at {
                        // SAFETY: kill(2) on our own pid with a signal whose handler is
                        // installed (ChaosConfig::sigterm says so) only sets the flag.
                        unsafe {
                            libc::kill(libc::getpid(), libc::SIGTERM);
                        }
                        termed = true;
                    }
                }
                if t >= cfg.run_limit_s {
                    cancel.store(true, Ordering::SeqCst);
                }
                std::thread::sleep(Duration::from_millis(5));
            }
        });
        let r = catch_unwind(AssertUnwindSafe(|| {
            demo.link.fly(mission, cancel, &flight, &mut transcript)
        }));
        done.store(true, Ordering::SeqCst);
        r
    });
    released.store(true, Ordering::SeqCst);
    match fly {
        Ok(Ok(report)) => {
            result.fired = report.fired.iter().map(|(_, n)| n.clone()).collect();
            result.outcome = report.outcome.to_string();
            if report.outcome.landing_failed() {
                result
                    .violations
                    .push(format!("landing failed: {}", report.outcome));
            }
            result.completed = report.outcome == Outcome::Landed;
        }
        Ok(Err(e)) => result.outcome = format!("did not start: {e}"),
        Err(p) => {
            result.outcome = "panic escaped".into();
            result.violations.push(format!(
                "a panic escaped fly(): {}",
                panic_message(p.as_ref())
            ));
        }
    }
    let (landed, record) = demo.finish();
    if !landed {
        result
            .violations
            .push("the drone is still flying at the end of the run".into());
    }
    result.commands = record.commands().len();
    result.record = record
        .events
        .iter()
        .filter_map(|e| {
            let what = match &e.kind {
                EventKind::Received { text, .. } => format!("> {text}"),
                EventKind::Replied { text, .. } => format!("< {text}"),
                EventKind::ReplyDropped { text, .. } => format!("< {text} (dropped)"),
                EventKind::CommandLost { text, .. } => format!("> {text} (lost)"),
                EventKind::LandRefused { text } => format!("land refused: {text}"),
                EventKind::AutoLand { reason } => format!("AUTO-LAND: {reason}"),
                EventKind::Landed { .. } => "landed".into(),
                EventKind::TookOff { .. } => "took off".into(),
                _ => return None,
            };
            Some(format!("{:7.2}  {what}", e.t))
        })
        .collect();
    result
        .violations
        .extend(check_record(&record, mission, &result.fired));
    result.completed &= landed;
    result.real_time = t0.elapsed();
    result
}

/// The invariants that the simulator's record must satisfy, given the patterns that fired.
/// Each violation is described in a sentence.
pub fn check_record(record: &Record, mission: &Mission, fired: &[String]) -> Vec<String> {
    let mut v = Vec::new();
    // 1. No move executed twice for one firing: each command the drone carried out at most as
    //    often as the firings' sequences hold it (`land` aside: the safety path may retry it).
    let mut allowed: BTreeMap<String, usize> = BTreeMap::new();
    for name in fired {
        if let Some(i) = mission.patterns.index_of(name) {
            for c in mission.commands(i) {
                *allowed.entry(c.to_string()).or_default() += 1;
            }
        }
    }
    let mut executed: BTreeMap<String, usize> = BTreeMap::new();
    for e in &record.events {
        if let EventKind::MotionStarted { command, .. } = &e.kind {
            if command != "land" && !command.starts_with("land (") {
                *executed.entry(command.clone()).or_default() += 1;
            }
        }
    }
    for (c, n) in &executed {
        let a = allowed.get(c).copied().unwrap_or(0);
        if *n > a {
            v.push(format!(
                "'{c}' executed {n} times for {a} in the fired sequences {fired:?}"
            ));
        }
    }
    // 2. Landed by the pilot, never by the drone itself.
    for e in &record.events {
        if let EventKind::AutoLand { reason } = &e.kind {
            v.push(format!(
                "the drone landed by itself at {:.1} s: {reason}",
                e.t
            ));
        }
    }
    // 3. Nothing but land after a refused land; 4. no command while another is in flight.
    let mut land_refused_at: Option<f64> = None;
    let mut moving: Option<String> = None;
    for e in &record.events {
        match &e.kind {
            EventKind::LandRefused { .. } => land_refused_at = Some(e.t),
            EventKind::MotionStarted { command, .. } => moving = Some(command.clone()),
            EventKind::MotionDone { .. } | EventKind::Emergency { .. } => moving = None,
            EventKind::Received { text, .. } => {
                if let Some(t) = land_refused_at {
                    if text != "land" {
                        v.push(format!(
                            "'{text}' sent at {:.1} s after a land was refused at {t:.1} s",
                            e.t
                        ));
                    }
                }
                // `stop`, `emergency` and `land` are the safety path's: the first two cut a
                // movement short on purpose, and a `land` sent again while neither its reply nor
                // telemetry has come is harmless (a landing drone refuses it and goes on down).
                let cuts = matches!(text.as_str(), "stop" | "emergency" | "land");
                let is_rc =
                    parse_unchecked(text).is_ok_and(|c| c.class() == CommandClass::Joystick);
                if let Some(m) = &moving {
                    if !cuts && !is_rc {
                        v.push(format!(
                            "'{text}' sent at {:.1} s while '{m}' was still in flight",
                            e.t
                        ));
                    }
                }
            }
            _ => {}
        }
    }
    v
}
