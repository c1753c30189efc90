//! `--view [ADDR]` on `fly`, `demo`, `sim` and `swarm`: the argument and the wiring of the browser view
//! (the view itself is the library's `view` module), and its benchmark.

mod bench;
pub use bench::bench;

use std::net::{IpAddr, Ipv4Addr, SocketAddr};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use hopdrone::pilot::Outcome;
use hopdrone::view::{About, SwarmView, View, ViewConfig, DEFAULT_ADDR};

#[derive(clap::Args, Debug, Clone)]
pub struct ViewArgs {
    /// Serve a live view in the browser at ADDR (127.0.0.1:8080 when given alone; a port or an
    /// IP alone also do). Any address that is not loopback needs the token printed at start.
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = DEFAULT_ADDR,
          value_parser = parse_addr)]
    pub view: Option<SocketAddr>,
}

/// `IP:PORT`, `[IPv6]:PORT`, `localhost:PORT`, `PORT` (on 127.0.0.1) or `IP` (port 8080).
pub fn parse_addr(s: &str) -> Result<SocketAddr, String> {
    let s = s.trim();
    if let Ok(a) = s.parse::<SocketAddr>() {
        return Ok(a);
    }
    if let Ok(port) = s.parse::<u16>() {
        return Ok(SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), port));
    }
    if let Ok(ip) = s.trim_matches(|c| c == '[' || c == ']').parse::<IpAddr>() {
        return Ok(SocketAddr::new(ip, 8080));
    }
    let local = |port: &str| {
        port.parse::<u16>()
            .map(|p| SocketAddr::new(IpAddr::V4(Ipv4Addr::LOCALHOST), p))
    };
    match s.split_once(':') {
        Some((h, p)) if h.eq_ignore_ascii_case("localhost") => local(p).map_err(|e| e.to_string()),
        None if s.eq_ignore_ascii_case("localhost") => Ok(DEFAULT_ADDR.parse().expect("valid")),
        _ => Err(format!(
            "'{s}' is not an address to serve the view on: give IP:PORT (e.g. 127.0.0.1:8080, or 0.0.0.0:8080 for other machines), a port, or an IP"
        )),
    }
}

/// Starts the view when `--view` was given and prints where it is.
pub fn start(args: &ViewArgs, about: About, land: Arc<AtomicBool>) -> anyhow::Result<Option<View>> {
    let Some(addr) = args.view else {
        return Ok(None);
    };
    let view = View::start(ViewConfig::at(addr), about, land)?;
    announce(&view.url(), view.addr(), view.token());
    Ok(Some(view))
}

/// Where the view is, how to reach it from elsewhere, and its token.
fn announce(url: &str, addr: SocketAddr, token: Option<&str>) {
    crate::say!("view: {url}");
    if addr.ip().is_unspecified() {
        crate::say!("view: open it from another machine with this one's address in place of THIS-MACHINE ('hostname -I' lists them)");
    }
    if let Some(token) = token {
        crate::say!(
            "view: not on loopback, so every request needs this token (scripts: header 'Authorization: Bearer {token}')"
        );
    }
}

/// What a swarm drone's panel says its land button does.
const SWARM_LAND_MEANS: &str = "land lands this drone alone, through the swarm's landing; LAND ALL (or Escape) lands every drone at once, as Ctrl-C does";

/// Starts the swarm's grid view when `--view` was given and prints where it is. Each drone's
/// camera gets an equal share of about 60 JPEGs a second (15 each up to 4 drones, 2 at least),
/// so that N drones cost the encoder what 4 do.
pub fn start_swarm(
    args: &ViewArgs,
    swarm: &hopdrone::swarm::Swarm,
    cfg: &hopdrone::swarm::SwarmConfig,
    cancel: Arc<AtomicBool>,
) -> anyhow::Result<Option<SwarmView>> {
    let Some(addr) = args.view else {
        return Ok(None);
    };
    let n = swarm.drones.len().max(1);
    let abouts = swarm
        .drones
        .iter()
        .map(|d| {
            let mut a = About::flight(
                &d.name,
                &d.mission,
                &cfg.flight,
                cfg.client.low_battery_percent,
            );
            a.land_means = SWARM_LAND_MEANS.into();
            a
        })
        .collect();
    let mut view_cfg = ViewConfig::at(addr);
    view_cfg.camera.max_fps = (60 / n as u32).clamp(2, 15);
    let title = format!("{} drones", swarm.drones.len());
    let view = SwarmView::start(view_cfg, &title, abouts, cancel)?;
    announce(&view.url(), view.addr(), view.token());
    Ok(Some(view))
}

/// After the flight the page keeps showing it (the final picture, mission and transcript)
/// until Ctrl-C: a demo is over in seconds, and the pilot may want to look back. A flight ended
/// by Ctrl-C itself (not by the page's LAND) quits at once, as without the view, and so does
/// one whose landing failed: the user needs the terminal, and the failure's line stays last.
pub fn linger(view: &View, cancel: &AtomicBool, outcome: &Outcome) {
    linger_at(
        &view.url(),
        cancel,
        outcome.landing_failed(),
        view.land_requested(),
        "the drone is",
    );
}

/// [`linger`] for a swarm's view: likewise, and not at all when any drone's landing failed.
pub fn linger_swarm(view: &SwarmView, cancel: &AtomicBool, report: &hopdrone::swarm::SwarmReport) {
    linger_at(
        &view.url(),
        cancel,
        report.any_landing_failed(),
        view.land_requested(),
        "every drone is",
    );
}

fn linger_at(
    url: &str,
    cancel: &AtomicBool,
    landing_failed: bool,
    land_requested: bool,
    down: &str,
) {
    if landing_failed || (cancel.load(Ordering::SeqCst) && !land_requested) {
        return;
    }
    // The flag landed the drone (or was never set). From here only a signal quits: the view's
    // LAND sets the same flag, and after the flight it has nothing to land.
    let signals = hopdrone::pilot::flight::signals_received();
    cancel.store(false, Ordering::SeqCst);
    crate::say!("view: still showing the flight at {url}; Ctrl-C quits");
    while hopdrone::pilot::flight::signals_received() == signals {
        if cancel.swap(false, Ordering::SeqCst) {
            crate::say!("view: LAND after the flight: {down} already down; Ctrl-C quits");
        }
        std::thread::sleep(Duration::from_millis(100));
    }
}

pub use hopdrone::view::Tee;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn view_addresses_in_every_accepted_form() {
        let a = |s: &str| parse_addr(s).unwrap().to_string();
        assert_eq!(a("127.0.0.1:8080"), "127.0.0.1:8080");
        assert_eq!(a("0.0.0.0:9000"), "0.0.0.0:9000");
        assert_eq!(a("8081"), "127.0.0.1:8081");
        assert_eq!(a("0.0.0.0"), "0.0.0.0:8080");
        assert_eq!(a("[::1]:8080"), "[::1]:8080");
        assert_eq!(a("::1"), "[::1]:8080");
        assert_eq!(a("localhost:9001"), "127.0.0.1:9001");
        assert_eq!(a("localhost"), "127.0.0.1:8080");
        assert!(parse_addr("drone.local:80").is_err());
        assert!(parse_addr("127.0.0.1:99999").is_err());
    }
}
