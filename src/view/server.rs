//! What the view answers, and to whom. The bounded HTTP server (`http`) reads each request and
//! runs it on a thread of its own, so a slow or stuck browser delays nobody but itself.
//!
//! The two streams (`/stream.mjpg`, `/events`) write each part as it comes, each within the
//! server's write deadline, and close the connection when done (`Connection: close`), so the
//! body needs no framing.

use std::io::Write;
use std::net::{IpAddr, SocketAddr, TcpListener};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Duration;

use super::http::{self, Conn, Method, Request};
use super::hub::{Batch, Shared};
use super::swarm::{LandOne, SwarmSite};

/// The page: one file, no build step, nothing fetched from elsewhere.
const PAGE: &str = include_str!("page.html");
/// The swarm's grid page, likewise (its tiles are filled in per swarm).
pub(crate) const SWARM_PAGE: &str = include_str!("swarm.html");

/// What one server shows.
pub(crate) enum Site {
    /// One flight (`fly`, `demo`, `sim`): LAND stores `true` in `land` (the flight's cancel
    /// flag).
    One {
        shared: Arc<Shared>,
        land: Arc<AtomicBool>,
    },
    /// A swarm: one hub per drone under `/api/drone/{i}/`, landed through the swarm's handle.
    Swarm(Arc<SwarmSite>),
}

/// How the server checks who asks.
pub(crate) struct Access {
    /// Required (as `?token=`, or `Authorization: Bearer …` / `X-Hopdrone-Token` for the API).
    pub token: Option<String>,
    /// Bound to loopback: only `Host` names that cannot be rebound to another site pass (an
    /// IP literal or `localhost`), so a web page elsewhere cannot reach the drone through DNS.
    pub loopback: bool,
}

pub(crate) struct Http {
    pub site: Site,
    pub access: Access,
    pub max_clients: usize,
}

/// A fixed answer that is not cached (a failed write means the client has gone: nothing to do).
fn fixed(conn: &mut Conn, status: u16, content_type: &str, body: &str) {
    let headers = [
        ("Content-Type", content_type),
        ("Cache-Control", "no-store"),
    ];
    let _ = conn.respond(status, &headers, body.as_bytes());
}

fn text(conn: &mut Conn, status: u16, body: &str) {
    fixed(conn, status, "text/plain; charset=utf-8", body);
}

fn json(conn: &mut Conn, status: u16, body: &str) {
    fixed(conn, status, "application/json", body);
}

/// The path and its query parameters (`a=b&c`; values are not percent-decoded: the view's own
/// parameters are numbers and a hex token).
fn split_url(url: &str) -> (&str, Vec<(&str, &str)>) {
    let (path, query) = url.split_once('?').unwrap_or((url, ""));
    let params = query
        .split('&')
        .filter(|p| !p.is_empty())
        .map(|p| p.split_once('=').unwrap_or((p, "")))
        .collect();
    (path, params)
}

fn param<'a>(params: &[(&str, &'a str)], name: &str) -> Option<&'a str> {
    params.iter().find(|p| p.0 == name).map(|p| p.1)
}

/// Equal strings in time that does not depend on where they differ.
fn same(a: &str, b: &str) -> bool {
    a.len() == b.len()
        && a.bytes()
            .zip(b.bytes())
            .fold(0u8, |acc, (x, y)| acc | (x ^ y))
            == 0
}

/// Whether a `Host` header names this machine in a way DNS cannot redirect.
fn host_is_literal(host: &str) -> bool {
    let name = if let Some(rest) = host.strip_prefix('[') {
        rest.split(']').next().unwrap_or("")
    } else {
        host.rsplit_once(':').map(|(h, _)| h).unwrap_or(host)
    };
    name.eq_ignore_ascii_case("localhost") || name.parse::<IpAddr>().is_ok()
}

/// The answer to a page: no caching, no framing by other sites, no referrer.
fn page(conn: &mut Conn, html: &str) {
    let _ = conn.respond(
        200,
        &[
            ("Content-Type", "text/html; charset=utf-8"),
            ("Cache-Control", "no-store"),
            ("X-Frame-Options", "DENY"),
            ("Referrer-Policy", "no-referrer"),
        ],
        html.as_bytes(),
    );
}

/// Who a `POST` to land came from, for the transcript.
fn land_by(req: &Request, path: &str) -> String {
    if req.header("Origin").is_some() {
        "the browser".into()
    } else {
        format!("POST {path}")
    }
}

impl Http {
    pub fn new(site: Site, access: Access, max_clients: usize) -> Http {
        Http {
            site,
            access,
            max_clients,
        }
    }

    /// Serves requests until the view stops.
    pub fn run(self, listener: TcpListener) {
        let max_clients = self.max_clients;
        match &self.site {
            Site::One { shared, .. } => {
                let shared = shared.clone();
                http::serve(listener, &shared.stop, max_clients, move |conn, req| {
                    self.handle(conn, req)
                });
            }
            Site::Swarm(site) => {
                let site = site.clone();
                http::serve(listener, &site.stop, max_clients, move |conn, req| {
                    self.handle(conn, req)
                });
            }
        }
    }

    /// Refuses what the access rules refuse; `None` lets the request through.
    fn refuse(&self, req: &Request, params: &[(&str, &str)]) -> Option<(u16, &'static str)> {
        let host = req.header("Host").unwrap_or("");
        if self.access.loopback && !host_is_literal(host) {
            return Some((
                421,
                "this view answers only to its address as printed (an IP or localhost)\n",
            ));
        }
        if let Some(token) = &self.access.token {
            let given = param(params, "token")
                .or_else(|| req.header("X-Hopdrone-Token"))
                .or_else(|| {
                    req.header("Authorization")
                        .and_then(|a| a.strip_prefix("Bearer "))
                });
            if !given.is_some_and(|g| same(g, token)) {
                return Some((
                    401,
                    "this view needs its token: open the address hopdrone printed at start (…/?token=…), or send the header 'Authorization: Bearer TOKEN'\n",
                ));
            }
        }
        if req.method == Method::Post {
            // A page on another site may POST here from the pilot's browser; browsers say where
            // it came from. Scripts (no Origin) are let through on the token or loopback.
            if let Some(origin) = req.header("Origin") {
                if !same(origin, &format!("http://{host}")) {
                    return Some((403, "refused: this request came from another site\n"));
                }
            } else if req
                .header("Sec-Fetch-Site")
                .is_some_and(|s| s != "same-origin" && s != "none")
            {
                return Some((403, "refused: this request came from another site\n"));
            }
        }
        None
    }

    fn handle(&self, conn: &mut Conn, req: &Request) {
        let (path, params) = split_url(&req.target);
        if let Some((status, why)) = self.refuse(req, &params) {
            text(conn, status, why);
            return;
        }
        match &self.site {
            Site::One { shared, land } => one(shared, land, conn, req, path, &params),
            Site::Swarm(site) => swarm(site, conn, req, path, &params),
        }
    }
}

/// The single flight's endpoints.
fn one(
    shared: &Shared,
    land: &AtomicBool,
    conn: &mut Conn,
    req: &Request,
    path: &str,
    params: &[(&str, &str)],
) {
    match (req.method, path) {
        (Method::Get | Method::Head, "/") => {
            shared.viewers.fetch_add(1, Ordering::SeqCst);
            page(conn, PAGE);
        }
        (Method::Post, "/api/land") => {
            let by = land_by(req, path);
            // Said first, so that the transcript shows the request before the landing.
            shared.land_requested_by(&by);
            // The landing's cause, unless a signal came first: a Ctrl-C that follows keeps
            // the flight's exit code 1, not 130.
            crate::pilot::flight::note_landing_requested();
            land.store(true, Ordering::SeqCst);
            tracing::warn!("view: landing requested by {by}");
            json(conn, 202, "{\"landing\":\"requested\"}");
        }
        (_, "/" | "/api/land") => text(conn, 405, "method not allowed here\n"),
        _ => {
            if !drone(shared, conn, req, path, params, Duration::from_secs(2)) {
                text(
                    conn,
                    404,
                    "not found: the view serves /, /stream.mjpg, /frame.jpg, /events, /api/state and POST /api/land\n",
                );
            }
        }
    }
}

/// One drone's reading endpoints (`/api/state`, `/events`, `/stream.mjpg`, `/frame.jpg`), the
/// single view's and each of a swarm's under `/api/drone/{i}`; `false` when `path` is none of
/// them. `wait`: how long `/frame.jpg` waits for a new picture.
fn drone(
    shared: &Shared,
    conn: &mut Conn,
    req: &Request,
    path: &str,
    params: &[(&str, &str)],
    wait: Duration,
) -> bool {
    let since = param(params, "since").and_then(|s| s.parse::<u64>().ok());
    let after = param(params, "after").and_then(|s| s.parse::<u64>().ok());
    match (req.method, path) {
        (Method::Get, "/api/state") => {
            // `?transcript=N`: at most the newest N entries (the page asks for none when it
            // only refreshes the mission and the landing).
            let entries = param(params, "transcript").and_then(|s| s.parse().ok());
            json(conn, 200, &shared.snapshot_json(entries));
        }
        (Method::Get, "/events") => {
            shared.viewers.fetch_add(1, Ordering::SeqCst);
            let resume = req.header("Last-Event-ID").and_then(|s| s.parse().ok());
            events(shared, conn, resume.or(since));
        }
        (Method::Get, "/stream.mjpg") => {
            shared.viewers.fetch_add(1, Ordering::SeqCst);
            mjpeg(shared, conn);
        }
        (Method::Get, "/frame.jpg") => {
            shared.viewers.fetch_add(1, Ordering::SeqCst);
            frame(shared, conn, after.unwrap_or(0), wait);
        }
        (_, "/api/state" | "/events" | "/stream.mjpg" | "/frame.jpg") => {
            text(conn, 405, "method not allowed here\n");
        }
        _ => return false,
    }
    true
}

/// The swarm's endpoints: `/` (the grid), `/api/swarm` (every drone's state), `POST /api/land`
/// (LAND ALL), and per drone `/api/drone/{i}/state`, `/frame.jpg`, `/stream.mjpg`, `/events`
/// and `POST /api/drone/{i}/land`.
fn swarm(site: &SwarmSite, conn: &mut Conn, req: &Request, path: &str, params: &[(&str, &str)]) {
    const NOT_FOUND: &str = "not found: this swarm view serves /, /api/swarm, POST /api/land (every drone), and per drone i /api/drone/i/state, /api/drone/i/frame.jpg, /api/drone/i/stream.mjpg, /api/drone/i/events and POST /api/drone/i/land\n";
    match (req.method, path) {
        (Method::Get | Method::Head, "/") => {
            site.watched();
            page(conn, &site.page);
        }
        (Method::Get, "/api/swarm") => json(conn, 200, &site.snapshot_json()),
        (Method::Post, "/api/land") => {
            site.land_all(&land_by(req, path));
            json(conn, 202, "{\"landing\":\"requested\",\"drones\":\"all\"}");
        }
        (_, "/" | "/api/swarm" | "/api/land") => text(conn, 405, "method not allowed here\n"),
        _ => {
            let Some((i, rest)) = path
                .strip_prefix("/api/drone/")
                .and_then(|p| p.split_once('/'))
            else {
                text(conn, 404, NOT_FOUND);
                return;
            };
            let Some(shared) = i.parse::<usize>().ok().and_then(|i| site.drone(i)) else {
                let why = format!(
                    "no drone '{i}': this swarm's drones are 0 to {}\n",
                    site.len().saturating_sub(1)
                );
                text(conn, 404, &why);
                return;
            };
            let i: usize = i.parse().unwrap_or(0);
            match (req.method, rest) {
                (Method::Post, "land") => match site.land_one(i, &land_by(req, path)) {
                    LandOne::Requested => json(conn, 202, "{\"landing\":\"requested\"}"),
                    LandOne::NotFlying => text(
                        conn,
                        409,
                        "this drone is not flying yet (the swarm has not started): LAND ALL stops the whole swarm\n",
                    ),
                },
                (_, "land") => text(conn, 405, "method not allowed here\n"),
                // The page's own name for the state; the single view's `/api/state` too.
                (_, "state") => {
                    drone(shared, conn, req, "/api/state", params, wait(params));
                }
                (_, r) => {
                    let r = format!("/{r}");
                    if !drone(shared, conn, req, &r, params, wait(params)) {
                        text(conn, 404, NOT_FOUND);
                    }
                }
            }
        }
    }
}

/// `?wait_ms=`: how long a swarm drone's `/frame.jpg` waits for a new picture (0 to 2000 ms;
/// 2000 by default, as the single view's). The grid page asks for 0, so that a few
/// connections carry every drone's pictures.
fn wait(params: &[(&str, &str)]) -> Duration {
    let ms = param(params, "wait_ms")
        .and_then(|s| s.parse::<u64>().ok())
        .unwrap_or(2000)
        .min(2000);
    Duration::from_millis(ms)
}

/// How long a picture's reply waits for its frame's summary to reach the hub (which collects
/// every 10 ms; the summary was handed over before the picture).
const OVERLAY_WAIT: Duration = Duration::from_millis(200);

/// The newest JPEG newer than `after` (waiting up to `wait`), or 204 when none came. The reply
/// says which frame it shows (`X-Frame`) and carries that frame's overlay (`X-Overlay`) when
/// its summary is known, so that a page draws each picture with its own markers.
fn frame(shared: &Shared, conn: &mut Conn, after: u64, wait: Duration) {
    let camera = &shared.camera;
    camera.polled();
    match camera.wait_newer(after, wait) {
        Some(j) => {
            let overlay = shared.overlay(j.frame, OVERLAY_WAIT);
            let (seq, frame) = (j.seq.to_string(), j.frame.to_string());
            let size = format!("{}x{}", j.source_width, j.source_height);
            let mut headers = vec![
                ("Content-Type", "image/jpeg"),
                ("Cache-Control", "no-store"),
                ("X-Seq", seq.as_str()),
                ("X-Frame", frame.as_str()),
                ("X-Source-Size", size.as_str()),
            ];
            if let Some(o) = &overlay {
                headers.push(("X-Overlay", o.as_str()));
            }
            let sent = conn.respond(200, &headers, &j.bytes);
            if sent.is_ok() {
                shared.jpegs_sent.fetch_add(1, Ordering::Relaxed);
            }
        }
        None => {
            let _ = conn.respond(204, &[("Cache-Control", "no-store")], b"");
        }
    }
}

fn mjpeg(shared: &Shared, conn: &mut Conn) {
    let camera = shared.camera.clone();
    let _watching = camera.stream_guard();
    if conn
        .start_stream("multipart/x-mixed-replace; boundary=hopdroneframe", "")
        .is_err()
    {
        return;
    }
    let mut part = Vec::new();
    let mut last = 0;
    let mut sent_at = std::time::Instant::now();
    while !shared.stop.load(Ordering::SeqCst) {
        let j = match camera.wait_newer(last, Duration::from_millis(500)) {
            Some(j) => j,
            // Nothing new (the flight is over, or no video yet): send the newest again every
            // few seconds so that a closed connection is noticed and a new tab shows it.
            None if sent_at.elapsed() >= Duration::from_secs(3) => match camera.newest() {
                Some(j) => j,
                None => continue,
            },
            None => continue,
        };
        last = j.seq;
        part.clear();
        let _ = write!(
                part,
                "--hopdroneframe\r\nContent-Type: image/jpeg\r\nContent-Length: {}\r\nX-Frame: {}\r\n\r\n",
                j.bytes.len(),
                j.frame
            );
        part.extend_from_slice(&j.bytes);
        part.extend_from_slice(b"\r\n");
        if conn.send(&part).is_err() {
            return;
        }
        sent_at = std::time::Instant::now();
        shared.jpegs_sent.fetch_add(1, Ordering::Relaxed);
    }
}

fn events(shared: &Shared, conn: &mut Conn, since: Option<u64>) {
    if conn
        .start_stream("text/event-stream", "retry: 1000\n\n")
        .is_err()
    {
        return;
    }
    // A cursor from the future (an id from before the server restarted) means "from now".
    let mut cursor = since.map_or(shared.seq(), |s| s.min(shared.seq()));
    let mut out = Vec::with_capacity(16 * 1024);
    while !shared.stop.load(Ordering::SeqCst) {
        out.clear();
        match shared.events_after(cursor, Duration::from_secs(10), 256) {
            Batch::Events(v) => {
                for (seq, text) in &v {
                    let _ = write!(out, "id: {seq}\ndata: {text}\n\n");
                    cursor = *seq;
                }
                shared
                    .sse_messages
                    .fetch_add(v.len() as u64, Ordering::Relaxed);
            }
            Batch::Lagged { seq } => {
                let _ = write!(
                    out,
                    "id: {seq}\ndata: {{\"type\":\"resync\",\"seq\":{seq}}}\n\n"
                );
                cursor = seq;
            }
            Batch::Idle => out.extend_from_slice(b": still here\n\n"),
        }
        if conn.send(&out).is_err() {
            return;
        }
    }
}

/// Where the page is, for people: an unspecified bind address means "any of this machine's".
pub(crate) fn public_url(addr: SocketAddr, token: Option<&str>) -> String {
    let host = match addr.ip() {
        ip if ip.is_unspecified() => "THIS-MACHINE".to_string(),
        IpAddr::V6(v6) => format!("[{v6}]"),
        IpAddr::V4(v4) => v4.to_string(),
    };
    match token {
        Some(t) => format!("http://{host}:{}/?token={t}", addr.port()),
        None => format!("http://{host}:{}/", addr.port()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn urls_split_into_path_and_parameters() {
        let (p, q) = split_url("/events?since=12&token=ab&flag");
        assert_eq!(p, "/events");
        assert_eq!(param(&q, "since"), Some("12"));
        assert_eq!(param(&q, "token"), Some("ab"));
        assert_eq!(param(&q, "flag"), Some(""));
        assert_eq!(param(&q, "x"), None);
        assert_eq!(split_url("/").0, "/");
    }

    #[test]
    fn only_literal_hosts_pass_on_loopback() {
        for ok in [
            "127.0.0.1:8080",
            "localhost:8080",
            "[::1]:8080",
            "127.0.0.1",
            "LOCALHOST",
        ] {
            assert!(host_is_literal(ok), "{ok}");
        }
        for bad in [
            "evil.example:8080",
            "evil.example",
            "",
            "127.0.0.1.nip.io:8080",
        ] {
            assert!(!host_is_literal(bad), "{bad}");
        }
    }

    #[test]
    fn tokens_compare_whole() {
        assert!(same("abc", "abc"));
        assert!(!same("abc", "abd"));
        assert!(!same("abc", "ab"));
        assert!(!same("", "a"));
    }

    #[test]
    fn the_printed_address_names_the_machine_when_bound_to_all() {
        let a: SocketAddr = "0.0.0.0:8080".parse().unwrap();
        assert_eq!(
            public_url(a, Some("t0k")),
            "http://THIS-MACHINE:8080/?token=t0k"
        );
        let l: SocketAddr = "127.0.0.1:9000".parse().unwrap();
        assert_eq!(public_url(l, None), "http://127.0.0.1:9000/");
    }
}
