//! The swarm's view: every drone's camera, overlays and telemetry in one grid page, with LAND
//! ALL and a land button per drone (`demo --drones N --view`, `swarm --drones FILE --view`).
//!
//! Each drone has the single view's parts (a hub's state, a newest-JPEG slot, a numbered
//! event ring, fed by a [`ViewObserver`] on that drone's flight thread), so a swarm drone is
//! watched as one flight is; one hub thread serves them all, and one server with the single
//! view's access rules answers for all of them (`/api/drone/{i}/…`). The view lands drones
//! only through the swarm's own landing ([`SwarmControl`]), the path Ctrl-C takes; before the
//! swarm hands that over, LAND ALL stores `true` in the run's cancel flag, which the swarm
//! turns into the same landing.

use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::Instant;

use serde::Serialize;

use super::camera::Feed;
use super::hub::{self, Shared};
use super::json::{ms, ReportJson};
use super::msg::Msg;
use super::{spawn, About, Bound, Part, ViewConfig, ViewError, ViewObserver, ViewStats};
use crate::pilot::perceive::FrameOutcome;
use crate::pilot::Event;
use crate::swarm::{SwarmControl, SwarmEvent, SwarmObserver, SwarmReport};
use crate::tello::state::TimedState;
use crate::video::source::Frame;

/// Transcript entries per drone in `/api/swarm` (the grid shows the last few lines).
const GRID_TRANSCRIPT: usize = 4;

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|p| p.into_inner())
}

/// Text for HTML (a drone's name comes from the swarm file).
fn html_escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&#39;"),
            c => out.push(c),
        }
    }
    out
}

/// The grid page with a tile per drone, in file order (the page's script fills them in).
fn grid_page(names: &[String]) -> String {
    let tiles: String = names
        .iter()
        .enumerate()
        .map(|(i, name)| {
            let n = html_escape(name);
            format!(
                "<section class=\"tile\" data-drone=\"{i}\"><div class=\"top\"><span class=\"name\">{n}</span><span class=\"badge\">—</span><button class=\"land1\" title=\"Lands this drone alone\">land {n}</button></div><canvas data-frames-drawn=\"0\"></canvas><div class=\"tele\"></div><ul class=\"log\"></ul></section>\n"
            )
        })
        .collect();
    super::server::SWARM_PAGE.replacen("<!--drones-->", &tiles, 1)
}

/// What the swarm's server threads share.
pub(crate) struct SwarmSite {
    pub stop: AtomicBool,
    /// The grid page, made once.
    pub page: String,
    title: String,
    names: Vec<String>,
    drones: Vec<Arc<Shared>>,
    /// The swarm's landing handle, while it flies.
    control: Mutex<Option<SwarmControl>>,
    /// The run's cancel flag: LAND ALL before the swarm flies (and after it) sets it.
    cancel: Arc<AtomicBool>,
    /// When LAND ALL was asked for (ms since the view started) and by whom.
    land_all: Mutex<Option<(f64, String)>>,
    land_requested: AtomicBool,
    viewers: AtomicU64,
    epoch: Instant,
}

/// What a land button for one drone did.
pub(crate) enum LandOne {
    /// The drone's landing has started (or had already).
    Requested,
    /// The swarm does not fly yet (or any more): nothing to land one by one.
    NotFlying,
}

#[derive(Serialize)]
struct LandAllJson<'a> {
    requested_t_ms: f64,
    requested_by: &'a str,
}

impl SwarmSite {
    pub fn len(&self) -> usize {
        self.drones.len()
    }

    pub fn drone(&self, i: usize) -> Option<&Shared> {
        self.drones.get(i).map(|d| &**d)
    }

    /// Notes a client of the grid page.
    pub fn watched(&self) {
        self.viewers.fetch_add(1, Ordering::SeqCst);
    }

    /// `/api/swarm`: every drone's state (as its `/api/state` with its newest few transcript
    /// entries), in file order, and LAND ALL's request. Each drone's part is serialised under
    /// its own hub's lock only.
    pub fn snapshot_json(&self) -> String {
        self.watched();
        let mut out = String::with_capacity(4096 * self.drones.len());
        out.push_str("{\"kind\":\"swarm\",\"title\":");
        out.push_str(&serde_json::to_string(&self.title).unwrap_or_else(|_| "\"\"".into()));
        let flying = lock(&self.control).is_some();
        out.push_str(&format!(
            ",\"flying\":{flying},\"t_ms\":{},\"land_all\":",
            ms(self.epoch.elapsed())
        ));
        let land = lock(&self.land_all).clone();
        let land = land.as_ref().map(|(t, by)| LandAllJson {
            requested_t_ms: *t,
            requested_by: by,
        });
        out.push_str(&serde_json::to_string(&land).unwrap_or_else(|_| "null".into()));
        out.push_str(",\"drones\":[");
        for (i, (d, name)) in self.drones.iter().zip(&self.names).enumerate() {
            if i > 0 {
                out.push(',');
            }
            let name = serde_json::to_string(name).unwrap_or_else(|_| "\"?\"".into());
            out.push_str(&format!("{{\"index\":{i},\"name\":{name},\"state\":"));
            out.push_str(&d.snapshot_json(Some(GRID_TRANSCRIPT)));
            out.push('}');
        }
        out.push_str("]}");
        out
    }

    /// LAND ALL: every drone lands at once through the swarm's landing, as on Ctrl-C.
    pub fn land_all(&self, by: &str) {
        for d in &self.drones {
            d.land_requested_by(by);
        }
        {
            let mut l = lock(&self.land_all);
            if l.is_none() {
                *l = Some((ms(self.epoch.elapsed()), by.to_string()));
            }
        }
        self.land_requested.store(true, Ordering::SeqCst);
        // The landing's cause, unless a signal came first (exit 1 rather than 130).
        crate::pilot::flight::note_landing_requested();
        tracing::warn!("view: LAND ALL requested by {by}");
        let control = lock(&self.control).clone();
        match control {
            Some(c) => c.land_all(&format!("LAND ALL from the view (by {by})")),
            None => self.cancel.store(true, Ordering::SeqCst),
        }
    }

    /// Drone `i`'s land button: that drone lands through the swarm's landing; the others fly on.
    pub fn land_one(&self, i: usize, by: &str) -> LandOne {
        let control = lock(&self.control).clone();
        let (Some(c), Some(d)) = (control, self.drones.get(i)) else {
            return LandOne::NotFlying;
        };
        d.land_requested_by(by);
        self.land_requested.store(true, Ordering::SeqCst);
        tracing::warn!("view: landing drone '{}' requested by {by}", self.names[i]);
        c.land_one(i);
        LandOne::Requested
    }
}

/// A running swarm view. Dropping it stops the server, the hub and the encoders.
pub struct SwarmView {
    site: Arc<SwarmSite>,
    addr: std::net::SocketAddr,
    token: Option<String>,
    /// Each drone's camera feed, until [`SwarmView::observer`] takes them.
    feeds: Mutex<Vec<Option<Feed>>>,
    threads: Vec<JoinHandle<()>>,
}

impl SwarmView {
    /// Binds, then starts one hub and JPEG encoder per drone (`drones[i]` says what drone
    /// `i`'s panel shows; its title is the drone's name) and the server. `cancel` is the run's
    /// cancel flag: LAND ALL sets it until [`SwarmView::attach`] hands over the swarm's
    /// landing.
    pub fn start(
        cfg: ViewConfig,
        title: &str,
        drones: Vec<About>,
        cancel: Arc<AtomicBool>,
    ) -> Result<SwarmView, ViewError> {
        let bound = Bound::bind(&cfg)?;
        let mut parts = Vec::with_capacity(drones.len());
        for about in &drones {
            parts.push(Part::start(cfg.camera, about)?);
        }
        let mut threads = Vec::with_capacity(parts.len() + 2);
        let mut feeds = Vec::with_capacity(parts.len());
        let mut hubs = Vec::with_capacity(parts.len());
        for p in parts {
            threads.push(p.jpeg_thread);
            feeds.push(Some(p.feed));
            hubs.push((p.shared, p.rx));
        }
        let shared: Vec<Arc<Shared>> = hubs.iter().map(|h| h.0.clone()).collect();
        let names: Vec<String> = drones.iter().map(|a| a.title.clone()).collect();
        let site = Arc::new(SwarmSite {
            stop: AtomicBool::new(false),
            page: grid_page(&names),
            title: title.to_string(),
            names,
            drones: shared,
            control: Mutex::new(None),
            cancel,
            land_all: Mutex::new(None),
            land_requested: AtomicBool::new(false),
            viewers: AtomicU64::new(0),
            epoch: Instant::now(),
        });
        let (addr, token) = (bound.addr, bound.token.clone());
        // From here on, a failure drops `view`, which stops what has started.
        let mut view = SwarmView {
            site: site.clone(),
            addr,
            token,
            feeds: Mutex::new(feeds),
            threads,
        };
        view.threads
            .push(spawn("view-hub", move || hub::run_all(&hubs))?);
        view.threads
            .push(bound.serve(super::server::Site::Swarm(site), cfg.max_clients)?);
        Ok(view)
    }

    /// The address bound (with the real port when 0 was asked for).
    pub fn addr(&self) -> std::net::SocketAddr {
        self.addr
    }

    /// The access token, when one is needed.
    pub fn token(&self) -> Option<&str> {
        self.token.as_deref()
    }

    /// The grid page's address to print, with the token when one is needed.
    pub fn url(&self) -> String {
        super::server::public_url(self.addr, self.token.as_deref())
    }

    /// The observer to pass to [`crate::swarm::fly_swarm`] (beside the transcript). The first
    /// one gets the cameras; later ones see events and telemetry only.
    pub fn observer(&self) -> SwarmViewObserver {
        let mut feeds = lock(&self.feeds);
        let drones = self
            .site
            .drones
            .iter()
            .zip(feeds.iter_mut())
            .map(|(d, feed)| {
                Mutex::new(ViewObserver {
                    tx: d.tx.clone(),
                    feed: feed.take(),
                    processed: 0,
                    dropped: d.dropped.clone(),
                })
            })
            .collect();
        SwarmViewObserver { drones }
    }

    /// Hands the view the swarm's landing (from [`crate::swarm::fly_swarm`]'s `on_control`):
    /// from now on LAND ALL and the land buttons land through it.
    pub fn attach(&self, control: SwarmControl) {
        *lock(&self.site.control) = Some(control);
    }

    /// The swarm is over: each drone's panel gets its flight's summary (or why it never flew),
    /// and the landing handle is let go (a LAND after this only sets the cancel flag).
    pub fn finish(&self, report: &SwarmReport) {
        *lock(&self.site.control) = None;
        for (d, r) in self.site.drones.iter().zip(&report.drones) {
            match (&r.flight, &r.error) {
                (Some(f), None) => d.publish(Msg::Report(ReportJson::of(f))),
                _ => {
                    let outcome = r.outcome_text();
                    d.publish(Msg::Event(Event::Notice {
                        text: outcome.clone(),
                    }));
                    d.publish(Msg::Event(Event::Finished { outcome }));
                }
            }
            if r.landing_failed {
                d.publish(Msg::Event(Event::Notice {
                    text: crate::pilot::LANDING_FAILED.to_string(),
                }));
            }
        }
    }

    /// Whether LAND ALL or a drone's land button was used.
    pub fn land_requested(&self) -> bool {
        self.site.land_requested.load(Ordering::SeqCst)
    }

    /// Whether a browser or script has started watching (the grid page, `/api/swarm`, or a
    /// drone's events or camera).
    pub fn has_viewer(&self) -> bool {
        self.site.viewers.load(Ordering::SeqCst) > 0
            || self
                .site
                .drones
                .iter()
                .any(|d| d.viewers.load(Ordering::SeqCst) > 0)
    }

    /// Waits until someone watches; `false` if `cancel` was set first.
    pub fn wait_for_viewer(&self, cancel: &AtomicBool) -> bool {
        super::wait_for_viewer(|| self.has_viewer(), cancel)
    }

    /// How drone `i`'s part of the view has done so far.
    pub fn stats(&self, i: usize) -> Option<ViewStats> {
        self.site.drones.get(i).map(|d| d.stats())
    }
}

impl Drop for SwarmView {
    fn drop(&mut self) {
        self.site.stop.store(true, Ordering::SeqCst);
        for d in &self.site.drones {
            d.stop.store(true, Ordering::SeqCst);
            d.camera.close();
            d.wake_all();
        }
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

/// The swarm view's [`SwarmObserver`]: hands each drone's events, frames and telemetry to that
/// drone's part of the view, as [`ViewObserver`] does for one flight (copies and `try_send`,
/// never a wait). Each drone's observer sits behind a lock that only the swarm's own threads
/// take (its flight thread and, for a swarm-wide event, the swarm's watcher), never a browser.
pub struct SwarmViewObserver {
    drones: Vec<Mutex<ViewObserver>>,
}

impl SwarmViewObserver {
    fn with(&self, drone: usize, f: impl FnOnce(&mut ViewObserver)) {
        if let Some(o) = self.drones.get(drone) {
            f(&mut lock(o));
        }
    }
}

impl SwarmObserver for SwarmViewObserver {
    fn event(&self, event: &SwarmEvent) {
        use crate::pilot::Observer;
        let notice = |text: String| Event::Notice { text };
        match event {
            SwarmEvent::Drone { drone, event } => self.with(*drone, |o| o.event(event)),
            SwarmEvent::Notice { drone, text } => {
                self.with(*drone, |o| o.event(&notice(text.clone())))
            }
            SwarmEvent::Failed { drone, why } => {
                self.with(*drone, |o| o.event(&notice(format!("FAILED: {why}"))))
            }
            SwarmEvent::LandAll { why } => {
                let e = notice(format!("swarm: landing every drone: {why}"));
                for i in 0..self.drones.len() {
                    self.with(i, |o| o.event(&e));
                }
            }
        }
    }

    fn frame(&self, drone: usize, frame: &Frame, outcome: &FrameOutcome) {
        use crate::pilot::Observer;
        self.with(drone, |o| o.frame(frame, outcome));
    }

    fn telemetry(&self, drone: usize, state: &TimedState) {
        use crate::pilot::Observer;
        self.with(drone, |o| o.telemetry(state));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_page_has_a_tile_per_drone_with_its_name_escaped() {
        let names = ["d1".to_string(), "<b>&\"x'".to_string(), "d3".to_string()];
        let page = grid_page(&names);
        let tiles = page.matches("<section class=\"tile\" data-drone=").count();
        assert_eq!(tiles, 3);
        for i in 0..3 {
            assert!(page.contains(&format!("data-drone=\"{i}\"")), "{i}");
        }
        assert!(page.contains("<span class=\"name\">&lt;b&gt;&amp;&quot;x&#39;</span>"));
        assert!(!page.contains("<b>&"));
        assert!(!page.contains("<!--drones-->"));
    }
}
