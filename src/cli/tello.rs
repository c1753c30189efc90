//! `hopdrone tello`: the quickest check of a real drone (or the simulator): send SDK commands
//! one after another and print each reply, or print the telemetry.

use std::net::{IpAddr, SocketAddr};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::{bail, Context};
use hopdrone::tello::command::{parse_unchecked, CommandError};
use hopdrone::tello::state::{State, StateListener, StateListenerConfig};
use hopdrone::tello::{Client, ClientConfig, Command};

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  hopdrone tello command battery? takeoff \"forward 50\" land\n  hopdrone tello state\n  hopdrone tello --drone 127.0.0.1 command sdk?   (a simulator on this machine)"
)]
pub struct Args {
    /// The drone: IP or IP:PORT (port 8889 when omitted).
    #[arg(long, default_value = "192.168.10.1")]
    pub drone: String,
    /// Local address of the command socket (port 0 = any free port).
    #[arg(long, default_value = "0.0.0.0:0")]
    pub bind: SocketAddr,
    /// Local UDP port for telemetry (`state`).
    #[arg(long, default_value_t = 8890)]
    pub state_port: u16,
    /// With `state`: stop after this many packets (0 = until Ctrl-C).
    #[arg(long, default_value_t = 0)]
    pub count: u64,
    /// Seconds to wait for the reply to a quick command (movements wait longer, by distance).
    #[arg(long, default_value_t = 7.0)]
    pub timeout: f64,
    /// SDK commands, each quoted or written in sequence (`forward 50` = `"forward 50"`), or
    /// `state` to print the telemetry.
    #[arg(required = true, num_args = 1..)]
    pub commands: Vec<String>,
}

/// `IP` or `IP:PORT`, port 8889 by default.
pub fn parse_drone(s: &str) -> anyhow::Result<SocketAddr> {
    if let Ok(a) = s.parse::<SocketAddr>() {
        return Ok(a);
    }
    let ip: IpAddr = s.parse().with_context(|| {
        format!("'{s}' is not an address: give the drone as IP or IP:PORT, e.g. 192.168.10.1 or 127.0.0.1:8889")
    })?;
    Ok(SocketAddr::new(ip, 8889))
}

/// Joins words into commands: a word that names a command starts a new one, anything else
/// (numbers, flip letters, pads, Wi-Fi names) belongs to the command before it.
pub fn group_commands(words: &[String]) -> anyhow::Result<Vec<Command>> {
    let mut texts: Vec<String> = Vec::new();
    for w in words {
        let head = w.split_whitespace().next().unwrap_or("");
        let starts_new = !matches!(
            parse_unchecked(head),
            Err(CommandError::Unknown(_)) | Err(CommandError::Empty)
        );
        match texts.last_mut() {
            Some(last) if !starts_new => {
                last.push(' ');
                last.push_str(w);
            }
            _ => texts.push(w.clone()),
        }
    }
    texts
        .iter()
        .map(|t| {
            t.parse::<Command>()
                .with_context(|| format!("cannot send '{t}'"))
        })
        .collect()
}

/// Longest `--timeout` accepted (an hour: no SDK command takes longer).
const MAX_TIMEOUT_S: f64 = 3600.0;

pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let drone = parse_drone(&args.drone)?;
    if !(args.timeout.is_finite() && args.timeout > 0.0 && args.timeout <= MAX_TIMEOUT_S) {
        bail!(
            "--timeout must be a number of seconds above 0 and at most {MAX_TIMEOUT_S:.0}, got {}",
            args.timeout
        );
    }
    let cfg = ClientConfig {
        drone,
        bind: args.bind,
        reply_timeout: Duration::from_secs_f64(args.timeout),
        ..ClientConfig::for_drone(drone)
    };
    if args.commands.len() == 1 && args.commands[0].trim().eq_ignore_ascii_case("state") {
        return run_state(&args, cfg);
    }
    let commands = group_commands(&args.commands)?;
    let client = Client::connect(cfg)?;
    // A signal only interrupts the command in flight; this thread lands, once, and exits with
    // 128 + the signal's number.
    let signal = Arc::new(AtomicUsize::new(0));
    {
        let (client, signal) = (client.clone(), signal.clone());
        let mut signals = signal_hook::iterator::Signals::new([
            signal_hook::consts::SIGINT,
            signal_hook::consts::SIGTERM,
            signal_hook::consts::SIGHUP,
        ])
        .context("installing the signal handlers")?;
        std::thread::spawn(move || {
            for sig in signals.forever() {
                if signal.swap(sig as usize, Ordering::SeqCst) == 0 {
                    eprintln!("signal {sig}: landing if airborne");
                }
                client.interrupt();
            }
        });
    }
    let signalled = || match signal.load(Ordering::SeqCst) {
        0 => None,
        n => Some(n as i32),
    };
    let land_and_exit = |why: &str, code: u8| -> anyhow::Result<ExitCode> {
        if client.is_airborne() {
            eprintln!("{why}; landing");
        }
        match client.land_safely() {
            Ok(()) => Ok(ExitCode::from(code)),
            Err(e) => {
                super::print_landing_failed(&e.to_string());
                Ok(ExitCode::from(super::EXIT_LANDING_FAILED))
            }
        }
    };
    for cmd in &commands {
        if let Some(sig) = signalled() {
            return land_and_exit(&format!("signal {sig}"), super::exit_for_signal(sig));
        }
        println!("> {cmd}");
        match client.send(cmd) {
            Ok(reply) if cmd.expects_reply() => println!("< {reply}"),
            Ok(_) => println!("  (rc has no reply)"),
            Err(e) => {
                if let Some(sig) = signalled() {
                    return land_and_exit(&format!("signal {sig}"), super::exit_for_signal(sig));
                }
                if client.is_airborne() {
                    eprintln!("error: {e}");
                    return land_and_exit("the drone is airborne", super::EXIT_FAILURE);
                }
                return Err(e).with_context(|| format!("'{cmd}' failed"));
            }
        }
    }
    if let Some(sig) = signalled() {
        return land_and_exit(&format!("signal {sig}"), super::exit_for_signal(sig));
    }
    if client.is_airborne() {
        eprintln!("note: the drone is still airborne; it lands by itself 15 s after the last command (send 'land')");
    }
    Ok(ExitCode::SUCCESS)
}

fn run_state(args: &Args, cfg: ClientConfig) -> anyhow::Result<ExitCode> {
    let listener = StateListener::start(StateListenerConfig {
        bind: SocketAddr::new(
            if cfg.drone.ip().is_loopback() {
                cfg.drone.ip()
            } else {
                IpAddr::from([0, 0, 0, 0])
            },
            args.state_port,
        ),
        from_ip: Some(cfg.drone.ip()),
        ..Default::default()
    })?;
    let client = Client::connect(cfg)?;
    // The drone sends telemetry only in SDK mode.
    client
        .enter_sdk_mode()
        .context("the drone did not answer 'command', so it will send no state")?;
    let stop = super::stop_flag();
    let started = Instant::now();
    let mut last: Option<Instant> = None;
    let mut printed = 0u64;
    let mut warned = false;
    while !stop.load(Ordering::SeqCst) && (args.count == 0 || printed < args.count) {
        match listener.wait_newer(last, Duration::from_millis(200)) {
            Some(t) => {
                last = Some(t.arrived);
                printed += 1;
                warned = false;
                println!("{}", format_state(&t.state));
            }
            None => {
                let silent = last.map(|l| l.elapsed()).unwrap_or(Duration::MAX);
                if last.is_none() && started.elapsed() > Duration::from_secs(3) {
                    bail!(
                        "no state packets on UDP port {} within 3 s: is the computer on the Tello's Wi-Fi, and does a firewall let UDP {} in?",
                        listener.local_addr().port(),
                        listener.local_addr().port()
                    );
                }
                if silent > Duration::from_secs(1) && last.is_some() && !warned {
                    eprintln!(
                        "warning: no state for {:.1} s (stale)",
                        silent.as_secs_f64()
                    );
                    warned = true;
                }
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// One line per packet, with units.
pub fn format_state(s: &State) -> String {
    let v = |x: Option<i32>| x.map(|n| n.to_string()).unwrap_or_else(|| "-".into());
    let f = |x: Option<f32>| x.map(|n| format!("{n:.2}")).unwrap_or_else(|| "-".into());
    let mut line = format!(
        "bat {}%  h {} cm  tof {} cm  pitch {} roll {} yaw {}  vg {},{},{}  baro {} m  time {} s  temp {}-{} C  ag {},{},{}",
        v(s.bat),
        v(s.h),
        v(s.tof),
        v(s.pitch),
        v(s.roll),
        v(s.yaw),
        v(s.vgx),
        v(s.vgy),
        v(s.vgz),
        f(s.baro),
        v(s.time),
        v(s.templ),
        v(s.temph),
        f(s.agx),
        f(s.agy),
        f(s.agz),
    );
    if let Some(mid) = s.mid {
        line.push_str(&format!("  pad {mid} at {},{},{}", v(s.x), v(s.y), v(s.z)));
    }
    for (k, val) in &s.extra {
        line.push_str(&format!("  {k} {val}"));
    }
    line
}

#[cfg(test)]
mod tests {
    use super::*;

    fn words(s: &[&str]) -> Vec<String> {
        s.iter().map(|w| w.to_string()).collect()
    }

    #[test]
    fn words_group_into_commands() {
        let c = group_commands(&words(&[
            "command",
            "battery?",
            "takeoff",
            "forward",
            "50",
            "flip",
            "f",
            "go 30 0 0 20",
            "land",
        ]))
        .unwrap();
        let texts: Vec<String> = c.iter().map(|c| c.to_string()).collect();
        assert_eq!(
            texts,
            [
                "command",
                "battery?",
                "takeoff",
                "forward 50",
                "flip f",
                "go 30 0 0 20",
                "land"
            ]
        );
        assert!(group_commands(&words(&["forward", "10"])).is_err());
        assert!(group_commands(&words(&["hover"])).is_err());
    }

    #[test]
    fn drone_addresses() {
        assert_eq!(parse_drone("127.0.0.1").unwrap().port(), 8889);
        assert_eq!(parse_drone("127.0.0.1:9000").unwrap().port(), 9000);
        assert!(parse_drone("drone").is_err());
    }
}
