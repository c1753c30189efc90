//! What the view answers, and to whom. The bounded HTTP server (`http`) reads each request and
//! runs it on a thread of its own, so a slow or stuck browser delays nobody but itself.
//!
//! The two streams (`/stream.mjpg`, `/events`) write each part as it comes, each within the
//! server's write deadline, and close the connection when done (`Connection: close`), so the
//! body needs no framing.

use std::io::Write;
use std::net::{IpAddr, SocketAddr, TcpListener};
use std::sync::atomic::Ordering;
use std::sync::Arc;
use std::time::Duration;

use super::http::{self, Conn, Method, Request};
use super::hub::{Batch, Shared};
use super::msg::Msg;

/// The page: one file, no build step, nothing fetched from elsewhere.
const PAGE: &str = include_str!("page.html");

/// How the server checks who asks.
pub(crate) struct Access {
    /// Required (as `?token=`, or `Authorization: Bearer …` / `X-Hopdrone-Token` for the API).
    pub token: Option<String>,
    /// Bound to loopback: only `Host` names that cannot be rebound to another site pass (an
    /// IP literal or `localhost`), so a web page elsewhere cannot reach the drone through DNS.
    pub loopback: bool,
}

pub(crate) struct Http {
    pub shared: Arc<Shared>,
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

impl Http {
    pub fn new(shared: Arc<Shared>, access: Access, max_clients: usize) -> Http {
        Http {
            shared,
            access,
            max_clients,
        }
    }

    /// Serves requests until the view stops.
    pub fn run(self, listener: TcpListener) {
        let shared = self.shared.clone();
        let max_clients = self.max_clients;
        http::serve(listener, &shared.stop, max_clients, move |conn, req| {
            self.handle(conn, req)
        });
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
        let since = param(&params, "since").and_then(|s| s.parse::<u64>().ok());
        let after = param(&params, "after").and_then(|s| s.parse::<u64>().ok());
        match (req.method, path) {
            (Method::Get | Method::Head, "/") => {
                self.shared.viewers.fetch_add(1, Ordering::SeqCst);
                let _ = conn.respond(
                    200,
                    &[
                        ("Content-Type", "text/html; charset=utf-8"),
                        ("Cache-Control", "no-store"),
                        ("X-Frame-Options", "DENY"),
                        ("Referrer-Policy", "no-referrer"),
                    ],
                    PAGE.as_bytes(),
                );
            }
            (Method::Get, "/api/state") => {
                // `?transcript=N`: at most the newest N entries (the page asks for none when it
                // only refreshes the mission and the landing).
                let entries = param(&params, "transcript").and_then(|s| s.parse().ok());
                json(conn, 200, &self.shared.snapshot_json(entries));
            }
            (Method::Post, "/api/land") => {
                let by = if req.header("Origin").is_some() {
                    "the browser"
                } else {
                    "POST /api/land"
                };
                // Said first, so that the transcript shows the request before the landing.
                let _ = self.shared.tx.try_send(Msg::LandRequested(by.into()));
                self.shared.land_requested.store(true, Ordering::SeqCst);
                // The landing's cause, unless a signal came first: a Ctrl-C that follows keeps
                // the flight's exit code 1, not 130.
                crate::pilot::flight::note_landing_requested();
                self.shared.land.store(true, Ordering::SeqCst);
                tracing::warn!("view: landing requested by {by}");
                json(conn, 202, "{\"landing\":\"requested\"}");
            }
            (Method::Get, "/events") => {
                self.shared.viewers.fetch_add(1, Ordering::SeqCst);
                let resume = req.header("Last-Event-ID").and_then(|s| s.parse().ok());
                self.events(conn, resume.or(since));
            }
            (Method::Get, "/stream.mjpg") => {
                self.shared.viewers.fetch_add(1, Ordering::SeqCst);
                self.mjpeg(conn);
            }
            (Method::Get, "/frame.jpg") => {
                self.shared.viewers.fetch_add(1, Ordering::SeqCst);
                self.frame(conn, after.unwrap_or(0));
            }
            (_, "/" | "/api/state" | "/api/land" | "/events" | "/stream.mjpg" | "/frame.jpg") => {
                text(conn, 405, "method not allowed here\n");
            }
            _ => {
                text(
                    conn,
                    404,
                    "not found: the view serves /, /stream.mjpg, /frame.jpg, /events, /api/state and POST /api/land\n",
                );
            }
        }
    }

    /// The newest JPEG newer than `after` (waiting up to 2 s), or 204 when none came.
    fn frame(&self, conn: &mut Conn, after: u64) {
        let camera = &self.shared.camera;
        camera.polled();
        match camera.wait_newer(after, Duration::from_secs(2)) {
            Some(j) => {
                let sent = conn.respond(
                    200,
                    &[
                        ("Content-Type", "image/jpeg"),
                        ("Cache-Control", "no-store"),
                        ("X-Seq", &j.seq.to_string()),
                        ("X-Frame", &j.frame.to_string()),
                        (
                            "X-Source-Size",
                            &format!("{}x{}", j.source_width, j.source_height),
                        ),
                    ],
                    &j.bytes,
                );
                if sent.is_ok() {
                    self.shared.jpegs_sent.fetch_add(1, Ordering::Relaxed);
                }
            }
            None => {
                let _ = conn.respond(204, &[("Cache-Control", "no-store")], b"");
            }
        }
    }

    fn mjpeg(&self, conn: &mut Conn) {
        let camera = self.shared.camera.clone();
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
        while !self.shared.stop.load(Ordering::SeqCst) {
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
            self.shared.jpegs_sent.fetch_add(1, Ordering::Relaxed);
        }
    }

    fn events(&self, conn: &mut Conn, since: Option<u64>) {
        if conn
            .start_stream("text/event-stream", "retry: 1000\n\n")
            .is_err()
        {
            return;
        }
        let shared = &self.shared;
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
