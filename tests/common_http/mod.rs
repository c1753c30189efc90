//! HTTP helpers shared by the view tests (`view.rs`, `swarm_view.rs`): an agent that hands back
//! every status (the tests assert on 401 and 403 too) and a GET of a JSON document.
#![allow(dead_code)]

use std::time::Duration;

use serde_json::Value;

/// An agent that returns error statuses as replies, with a bound on each whole request (the
/// view's long polls included).
pub fn agent() -> ureq::Agent {
    ureq::Agent::config_builder()
        .http_status_as_error(false)
        .timeout_global(Some(Duration::from_secs(60)))
        .build()
        .into()
}

/// GETs `url`, asserts a 200 and parses the body as JSON.
pub fn get_json(url: &str) -> Value {
    let mut r = agent().get(url).call().expect("GET");
    assert_eq!(r.status(), 200, "{url}");
    serde_json::from_str(&r.body_mut().read_to_string().unwrap()).unwrap()
}
