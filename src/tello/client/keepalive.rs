//! The keep-alive: a harmless read while the drone hovers idle, so that its 15-second auto-land
//! never triggers by accident; it also lands on a low battery.

use std::sync::atomic::Ordering;
use std::sync::{Arc, Weak};
use std::time::Duration;

use super::{lock, Client, Inner};
use crate::tello::command::{Command, Query};

pub(super) fn keepalive_loop(weak: Weak<Inner>, every: Duration) {
    let tick = (every / 10).clamp(Duration::from_millis(5), Duration::from_millis(100));
    loop {
        std::thread::sleep(tick);
        let Some(inner) = weak.upgrade() else { return };
        if inner.stop.load(Ordering::SeqCst) {
            return;
        }
        // A panic here must not end the keep-alive (the drone would land by itself 15 s later,
        // wherever it is): log it and go on.
        let tick_result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            keepalive_tick(&inner, every)
        }));
        if tick_result.is_err() {
            tracing::error!("keep-alive: a panic was caught; going on");
        }
    }
}

fn keepalive_tick(inner: &Arc<Inner>, every: Duration) {
    // After a safety landing began, nothing but `land` may go out: if it failed, the drone's
    // own auto-land is the last resort, and a keep-alive would only hold it in the air.
    if !inner.airborne.load(Ordering::SeqCst) || inner.grounded.load(Ordering::SeqCst) {
        return;
    }
    // Idle since the drone last answered: a keep-alive lost on the way is not activity, so
    // the next one goes out as soon as the drone has been silent for `every`, not `every`
    // after the lost one (three lost in a row would otherwise let the drone land itself).
    let since_sent = lock(&inner.last_activity).elapsed();
    let since_heard = lock(&inner.last_heard).map_or(Duration::MAX, |t| t.elapsed());
    if since_heard < every || since_sent < every / 4 {
        return;
    }
    // A command in flight is activity enough; never wait behind it.
    let Ok(mut io) = inner.io.try_lock() else {
        return;
    };
    let cmd = inner.cfg.keepalive_command.clone();
    inner.keepalives.fetch_add(1, Ordering::Relaxed);
    match inner.transact(&mut io, &cmd, false) {
        Ok(reply) => {
            if let (Command::Read(Query::Battery), Some(n)) = (&cmd, reply.number()) {
                inner.battery.store(n as i32, Ordering::SeqCst);
            }
        }
        Err(e) => tracing::warn!("keep-alive '{cmd}': {e}"),
    }
    drop(io);
    let client = Client {
        inner: inner.clone(),
    };
    if client.battery_below_limit().is_some() && client.is_airborne() {
        tracing::warn!("battery low: landing");
        if let Err(e) = client.check_battery() {
            tracing::warn!("{e}");
        }
    }
}
