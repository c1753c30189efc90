//! HTTP/1.1 as text: a request's head read incrementally and checked against the limits
//! ([`examine`]: each byte looked at once however slowly it arrives), and answers written with
//! their status line, length and connection header. No sockets here: the server around it
//! ([`super`]) reads, writes and keeps the deadlines.

use std::io::Write;

/// Request line and headers together, bytes.
pub(crate) const HEAD_MAX: usize = 8 * 1024;
/// Header fields in one request.
pub(crate) const HEADERS_MAX: usize = 64;
/// A request's body, bytes (the view's one `POST` needs none).
pub(crate) const BODY_MAX: usize = 1024;
/// The most a waiting connection buffers: a request's head and body.
pub(super) const BUF_MAX: usize = HEAD_MAX + BODY_MAX;
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Method {
    Get,
    Head,
    Post,
    Other,
}

/// A request whose head was read whole and whose body (if any) was within [`BODY_MAX`] and
/// has been read and dropped.
#[derive(Debug)]
pub(crate) struct Request {
    pub method: Method,
    /// As sent (origin form: path and query, not percent-decoded).
    pub target: String,
    headers: Vec<(String, String)>,
    pub(super) keep_alive: bool,
}

impl Request {
    /// The first header of that name (names compare without case).
    pub fn header(&self, name: &str) -> Option<&str> {
        self.headers
            .iter()
            .find(|(n, _)| n.eq_ignore_ascii_case(name))
            .map(|(_, v)| v.as_str())
    }
}

/// Why a request is not served, as the status and a line for people.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Refusal {
    pub status: u16,
    pub why: &'static str,
}

pub(super) const fn refusal(status: u16, why: &'static str) -> Refusal {
    Refusal { status, why }
}

const MALFORMED: Refusal = refusal(400, "malformed request\n");
const HEAD_TOO_LARGE: Refusal = refusal(
    431,
    "request header too large: at most 8 KiB and 64 fields\n",
);
pub(crate) const BUSY: Refusal = refusal(
    503,
    "too many clients of this view at once; close a tab and reload\n",
);

/// Where reading a request's head has got to, kept between reads so that each byte is looked at
/// once however slowly it comes.
#[derive(Debug, Default)]
pub(super) struct Scan {
    pub(super) at: usize,
    line_start: usize,
    lines: usize,
    /// Where the head ends (after its empty line), once found.
    end: Option<usize>,
}

#[derive(Debug)]
pub(super) enum Parsed {
    /// More bytes are needed. `expects_continue`: the head is complete and asks for
    /// `100 Continue` before it sends its body.
    More {
        expects_continue: bool,
    },
    /// A request and the bytes it took (head and body).
    Done(Request, usize),
    Refused(Refusal),
}

/// Reads what of a request is in `buf` (which starts at the request line).
pub(super) fn examine(buf: &[u8], scan: &mut Scan) -> Parsed {
    // A method starts with a letter: what does not (a TLS hello to an http:// port) is refused
    // at once rather than at the deadline.
    if buf.first().is_some_and(|b| !b.is_ascii_alphabetic()) {
        return Parsed::Refused(MALFORMED);
    }
    if scan.end.is_none() {
        let upto = buf.len().min(HEAD_MAX);
        while scan.at < upto {
            let i = scan.at;
            scan.at += 1;
            if buf[i] != b'\n' {
                continue;
            }
            let line = &buf[scan.line_start..i];
            if line.is_empty() || line == b"\r" {
                scan.end = Some(i + 1);
                break;
            }
            scan.lines += 1;
            scan.line_start = i + 1;
            // The request line and HEADERS_MAX fields.
            if scan.lines > HEADERS_MAX + 1 {
                return Parsed::Refused(HEAD_TOO_LARGE);
            }
        }
        if scan.end.is_none() {
            return if buf.len() >= HEAD_MAX {
                Parsed::Refused(HEAD_TOO_LARGE)
            } else {
                Parsed::More {
                    expects_continue: false,
                }
            };
        }
    }
    let end = scan.end.unwrap_or(0);
    let (req, body, expects_continue) = match parse_head(&buf[..end]) {
        Ok(r) => r,
        Err(r) => return Parsed::Refused(r),
    };
    if body > BODY_MAX {
        return Parsed::Refused(refusal(413, "request body too large: at most 1 KiB\n"));
    }
    if buf.len() < end + body {
        return Parsed::More { expects_continue };
    }
    Parsed::Done(req, end + body)
}

/// A token (RFC 9110 §5.6.2): method and header names.
fn is_token(s: &str) -> bool {
    !s.is_empty()
        && s.bytes()
            .all(|b| b.is_ascii_alphanumeric() || b"!#$%&'*+-.^_`|~".contains(&b))
}

/// The request line and fields of a complete head (its final empty line included): the
/// request, the body's length, and whether it waits for `100 Continue`.
fn parse_head(head: &[u8]) -> Result<(Request, usize, bool), Refusal> {
    let text = std::str::from_utf8(head).map_err(|_| MALFORMED)?;
    let mut lines = text.split('\n').map(|l| l.strip_suffix('\r').unwrap_or(l));
    let first = lines.next().unwrap_or("");
    let mut parts = first.split(' ');
    let (Some(method), Some(target), Some(version), None) =
        (parts.next(), parts.next(), parts.next(), parts.next())
    else {
        return Err(MALFORMED);
    };
    if !is_token(method) || target.is_empty() || !target.bytes().all(|b| b.is_ascii_graphic()) {
        return Err(MALFORMED);
    }
    let keep_alive = match version {
        "HTTP/1.1" => true,
        "HTTP/1.0" => false,
        v if v.len() == 8
            && v.starts_with("HTTP/")
            && v.as_bytes()[5].is_ascii_digit()
            && v.as_bytes()[6] == b'.'
            && v.as_bytes()[7].is_ascii_digit() =>
        {
            return Err(refusal(505, "this view speaks HTTP/1.1 only\n"));
        }
        _ => return Err(MALFORMED),
    };
    let mut headers = Vec::new();
    for line in lines.filter(|l| !l.is_empty()) {
        // Folded continuation lines are obsolete and a classic way to smuggle a header.
        if line.starts_with([' ', '\t']) {
            return Err(MALFORMED);
        }
        let (name, value) = line.split_once(':').ok_or(MALFORMED)?;
        let value = value.trim_matches([' ', '\t']);
        if !is_token(name) || value.bytes().any(|b| b.is_ascii_control() && b != b'\t') {
            return Err(MALFORMED);
        }
        headers.push((name.to_string(), value.to_string()));
    }
    if headers.len() > HEADERS_MAX {
        return Err(HEAD_TOO_LARGE);
    }
    let named = |n: &'static str| {
        headers
            .iter()
            .filter(move |(k, _)| k.eq_ignore_ascii_case(n))
            .map(|(_, v)| v.as_str())
    };
    if named("Host").count() > 1 {
        return Err(MALFORMED);
    }
    if named("Transfer-Encoding").next().is_some() {
        return Err(refusal(
            411,
            "send a Content-Length: this view takes no chunked bodies\n",
        ));
    }
    let mut body = None;
    for v in named("Content-Length") {
        let n = (!v.is_empty() && v.len() <= 18 && v.bytes().all(|b| b.is_ascii_digit()))
            .then(|| v.parse::<usize>().ok())
            .flatten()
            .ok_or(MALFORMED)?;
        if body.is_some_and(|b| b != n) {
            return Err(MALFORMED);
        }
        body = Some(n);
    }
    let body = body.unwrap_or(0);
    let closes =
        named("Connection").any(|v| v.split(',').any(|t| t.trim().eq_ignore_ascii_case("close")));
    let expects_continue =
        body > 0 && named("Expect").any(|v| v.eq_ignore_ascii_case("100-continue"));
    let method = match method {
        "GET" => Method::Get,
        "HEAD" => Method::Head,
        "POST" => Method::Post,
        _ => Method::Other,
    };
    Ok((
        Request {
            method,
            target: target.to_string(),
            headers,
            keep_alive: keep_alive && !closes,
        },
        body,
        expects_continue,
    ))
}

fn reason(status: u16) -> &'static str {
    match status {
        100 => "Continue",
        200 => "OK",
        202 => "Accepted",
        204 => "No Content",
        400 => "Bad Request",
        401 => "Unauthorized",
        403 => "Forbidden",
        404 => "Not Found",
        405 => "Method Not Allowed",
        408 => "Request Timeout",
        411 => "Length Required",
        413 => "Content Too Large",
        421 => "Misdirected Request",
        431 => "Request Header Fields Too Large",
        503 => "Service Unavailable",
        505 => "HTTP Version Not Supported",
        _ => "",
    }
}

/// A whole answer with a fixed body: status line, headers, `Content-Length`, body.
pub(super) fn answer(
    status: u16,
    headers: &[(&str, &str)],
    body: &[u8],
    keep_alive: bool,
    with_body: bool,
) -> Vec<u8> {
    let mut out = Vec::with_capacity(256 + body.len());
    let _ = write!(out, "HTTP/1.1 {status} {}\r\n", reason(status));
    for (n, v) in headers {
        let _ = write!(out, "{n}: {v}\r\n");
    }
    if status != 204 {
        let _ = write!(out, "Content-Length: {}\r\n", body.len());
    }
    let connection = if keep_alive { "keep-alive" } else { "close" };
    let _ = write!(out, "Connection: {connection}\r\n\r\n");
    if with_body && status != 204 {
        out.extend_from_slice(body);
    }
    out
}

/// A refusal as an answer; the connection closes after it.
pub(super) fn refusal_answer(r: Refusal) -> Vec<u8> {
    answer(
        r.status,
        &[
            ("Content-Type", "text/plain; charset=utf-8"),
            ("Cache-Control", "no-store"),
        ],
        r.why.as_bytes(),
        false,
        true,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn parse(bytes: &[u8]) -> Parsed {
        examine(bytes, &mut Scan::default())
    }

    fn refused(bytes: &[u8]) -> u16 {
        match parse(bytes) {
            Parsed::Refused(r) => r.status,
            other => panic!("not refused: {other:?}"),
        }
    }

    #[test]
    fn a_request_is_read_with_its_headers_and_body() {
        let req = b"POST /api/land?x=1 HTTP/1.1\r\nHost: 127.0.0.1:8080\r\nOrigin:http://a\r\nX-Pad:  v \t\r\nContent-Length: 3\r\n\r\nabcGET";
        let Parsed::Done(r, len) = parse(req) else {
            panic!("a whole request");
        };
        assert_eq!(len, req.len() - 3, "the next request's bytes are left");
        assert_eq!(r.method, Method::Post);
        assert_eq!(r.target, "/api/land?x=1");
        assert_eq!(r.header("host"), Some("127.0.0.1:8080"));
        assert_eq!(r.header("ORIGIN"), Some("http://a"));
        assert_eq!(r.header("X-Pad"), Some("v"));
        assert_eq!(r.header("Authorization"), None);
        assert!(r.keep_alive);
        // Bare line feeds are read as line ends too; HTTP/1.0 and `Connection: close` close.
        let Parsed::Done(r, _) = parse(b"HEAD / HTTP/1.0\nHost: x\n\n") else {
            panic!("a whole request");
        };
        assert_eq!((r.method, r.keep_alive), (Method::Head, false));
        let Parsed::Done(r, _) = parse(b"GET / HTTP/1.1\r\nConnection: keep-alive, Close\r\n\r\n")
        else {
            panic!("a whole request");
        };
        assert!(!r.keep_alive);
    }

    #[test]
    fn a_request_read_byte_by_byte_is_the_same_request() {
        let req = b"GET /events?since=3 HTTP/1.1\r\nHost: localhost\r\nLast-Event-ID: 7\r\n\r\n";
        let mut scan = Scan::default();
        let mut done = 0;
        for n in 1..=req.len() {
            match examine(&req[..n], &mut scan) {
                Parsed::More { .. } => assert!(n < req.len()),
                Parsed::Done(r, len) => {
                    assert_eq!((n, len), (req.len(), req.len()));
                    assert_eq!(r.header("last-event-id"), Some("7"));
                    done += 1;
                }
                Parsed::Refused(r) => panic!("{r:?} at {n}"),
            }
        }
        assert_eq!(done, 1);
    }

    #[test]
    fn what_is_over_a_limit_or_malformed_is_refused_with_its_status() {
        let many: String = (0..65).map(|i| format!("X-{i}: v\r\n")).collect();
        let cases: Vec<(Vec<u8>, u16)> = vec![
            (format!("GET / HTTP/1.1\r\n{many}\r\n").into_bytes(), 431),
            // Too many fields is said before the head ends.
            (format!("GET / HTTP/1.1\r\n{many}").into_bytes(), 431),
            (
                format!("GET / HTTP/1.1\r\nX: {}", "a".repeat(HEAD_MAX)).into_bytes(),
                431,
            ),
            (
                b"POST / HTTP/1.1\r\nContent-Length: 1025\r\n\r\n".to_vec(),
                413,
            ),
            (
                b"POST / HTTP/1.1\r\nContent-Length: 99999999999999999999\r\n\r\n".to_vec(),
                400,
            ),
            (
                b"POST / HTTP/1.1\r\nContent-Length: -1\r\n\r\n".to_vec(),
                400,
            ),
            (
                b"POST / HTTP/1.1\r\nContent-Length: 1\r\nContent-Length: 2\r\n\r\n".to_vec(),
                400,
            ),
            (
                b"POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n".to_vec(),
                411,
            ),
            (b"GET /\r\n\r\n".to_vec(), 400),
            (b"GET  / HTTP/1.1\r\n\r\n".to_vec(), 400),
            (b"GET / HTTP/1.1 x\r\n\r\n".to_vec(), 400),
            (b"G(T / HTTP/1.1\r\n\r\n".to_vec(), 400),
            (b"GET /\x01 HTTP/1.1\r\n\r\n".to_vec(), 400),
            (b"GET / HTTP/1.1\r\nX\xff: 1\r\n\r\n".to_vec(), 400),
            (b"GET / HTTP/1.1\r\nNo colon\r\n\r\n".to_vec(), 400),
            (b"GET / HTTP/1.1\r\nX: 1\r\n 2\r\n\r\n".to_vec(), 400),
            (b"GET / HTTP/1.1\r\nX: a\x00b\r\n\r\n".to_vec(), 400),
            (
                b"GET / HTTP/1.1\r\nHost: a\r\nhost: b\r\n\r\n".to_vec(),
                400,
            ),
            (b"GET / HTTP/2.0\r\n\r\n".to_vec(), 505),
            (b"GET / HTTPS/1.1\r\n\r\n".to_vec(), 400),
        ];
        let mut checked = 0;
        for (bytes, want) in &cases {
            assert_eq!(
                refused(bytes),
                *want,
                "{}",
                String::from_utf8_lossy(&bytes[..bytes.len().min(80)])
            );
            checked += 1;
        }
        assert_eq!(checked, cases.len());
        // At the limits exactly: 64 fields, an 8 KiB head, a 1 KiB body.
        let sixty_four: String = (0..64).map(|i| format!("X-{i}: v\r\n")).collect();
        let full = format!("GET / HTTP/1.1\r\n{sixty_four}\r\n");
        assert!(matches!(parse(full.as_bytes()), Parsed::Done(..)));
        let start = "GET / HTTP/1.1\r\nX: ";
        let pad = "a".repeat(HEAD_MAX - start.len() - 4);
        let exact = format!("{start}{pad}\r\n\r\n");
        assert_eq!(exact.len(), HEAD_MAX);
        assert!(matches!(parse(exact.as_bytes()), Parsed::Done(..)));
        let body = format!(
            "POST / HTTP/1.1\r\nContent-Length: 1024\r\n\r\n{}",
            "b".repeat(1024)
        );
        assert!(matches!(parse(body.as_bytes()), Parsed::Done(_, n) if n == body.len()));
    }

    #[test]
    fn a_body_still_coming_waits_and_may_be_asked_to_continue() {
        let head =
            b"POST /api/land HTTP/1.1\r\nContent-Length: 4\r\nExpect: 100-continue\r\n\r\nab";
        assert!(matches!(
            parse(head),
            Parsed::More {
                expects_continue: true
            }
        ));
        assert!(matches!(
            parse(b"GET / HTTP/1.1\r\nHost: a"),
            Parsed::More { .. }
        ));
    }

    #[test]
    fn an_answer_says_its_length_and_whether_it_closes() {
        let a = answer(200, &[("Content-Type", "text/plain")], b"hi", true, true);
        assert_eq!(
            a,
            b"HTTP/1.1 200 OK\r\nContent-Type: text/plain\r\nContent-Length: 2\r\nConnection: keep-alive\r\n\r\nhi"
        );
        let h = answer(200, &[], b"hi", false, false);
        assert_eq!(
            h,
            b"HTTP/1.1 200 OK\r\nContent-Length: 2\r\nConnection: close\r\n\r\n"
        );
        let e = answer(204, &[], b"", true, true);
        assert_eq!(
            e,
            b"HTTP/1.1 204 No Content\r\nConnection: keep-alive\r\n\r\n"
        );
    }

    /// What `examine` says of `bytes`, fed at once or in two reads cut at `cut`.
    fn verdict(bytes: &[u8], cut: Option<usize>) -> String {
        let mut scan = Scan::default();
        if let Some(cut) = cut.filter(|c| *c < bytes.len()) {
            match examine(&bytes[..cut], &mut scan) {
                Parsed::More { .. } => {}
                done => return format!("{done:?}"),
            }
        }
        format!("{:?}", examine(bytes, &mut scan))
    }

    /// Pieces of requests, valid and not, and any byte.
    fn piece() -> impl Strategy<Value = Vec<u8>> {
        prop_oneof![
            Just(b"GET /api/state HTTP/1.1".to_vec()),
            Just(b"POST / HTTP/1.0".to_vec()),
            Just(b"\r\n".to_vec()),
            Just(b"\n".to_vec()),
            Just(b"Host: 127.0.0.1".to_vec()),
            Just(b"Content-Length: ".to_vec()),
            Just(b"Transfer-Encoding: chunked".to_vec()),
            Just(b"Expect: 100-continue".to_vec()),
            Just(b": ".to_vec()),
            Just(b" ".to_vec()),
            "[0-9]{1,22}".prop_map(String::into_bytes),
            "[A-Za-z-]{1,12}".prop_map(String::into_bytes),
            any::<u8>().prop_map(|b| vec![b]),
            proptest::collection::vec(any::<u8>(), 0..600),
        ]
    }

    /// Anything a client sends gets a verdict, never a panic, and the same verdict however the
    /// network cuts it; a request taken is within the limits. Counts each kind of verdict so
    /// that it cannot pass on one kind alone.
    #[test]
    fn any_bytes_get_one_verdict_however_they_arrive() {
        let request = (
            prop_oneof![Just(&b""[..]), Just(&b"GET / HTTP/1.1\r\n"[..])],
            proptest::collection::vec(piece(), 0..120),
            prop_oneof![Just(&b""[..]), Just(&b"\r\n\r\n"[..])],
            0usize..12_000,
        );
        let kinds = std::cell::RefCell::new([0usize; 3]);
        let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(2000));
        runner
            .run(&request, |(start, pieces, end, cut)| {
                let bytes = [start, &pieces.concat(), end].concat();
                let whole = verdict(&bytes, None);
                prop_assert_eq!(&whole, &verdict(&bytes, Some(cut)));
                let kind = match examine(&bytes, &mut Scan::default()) {
                    Parsed::More { .. } => 0,
                    Parsed::Done(req, len) => {
                        prop_assert!(len <= bytes.len() && len <= BUF_MAX);
                        prop_assert!(req.headers.len() <= HEADERS_MAX);
                        1
                    }
                    Parsed::Refused(_) => 2,
                };
                kinds.borrow_mut()[kind] += 1;
                Ok(())
            })
            .unwrap();
        let kinds = kinds.into_inner();
        assert!(
            kinds.iter().all(|k| *k >= 20),
            "more, taken, refused: {kinds:?}"
        );
    }
}
