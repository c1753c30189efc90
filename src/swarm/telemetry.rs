//! One state socket for a whole swarm: every drone sends its state packets to the same port
//! (SDK 3.0's `port` says which), and each packet goes to the drone whose address sent it.
//! Each drone's pilot and client read it as ordinary [`Telemetry`]; a packet from an address
//! that is no drone of the swarm is counted and dropped.

use std::net::{IpAddr, SocketAddr};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;

use crate::tello::state::{
    spawn_receiver, ListenError, StateCounts, StateStats, Telemetry, TelemetryFeed,
};

/// Counters of the shared socket: packets handed to a drone, packets from a drone's address
/// that could not be read, and packets from an address that is no drone of the swarm.
pub type HubStats = StateStats;

/// The shared state socket and its receiving thread. Dropping it stops the thread.
pub struct StateHub {
    local: SocketAddr,
    telemetry: Vec<Telemetry>,
    counters: Arc<StateCounts>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl StateHub {
    /// Binds `bind` and sorts what arrives by sender: packets from `drones[i]` become drone
    /// `i`'s telemetry.
    pub fn start(bind: SocketAddr, drones: &[IpAddr]) -> Result<StateHub, ListenError> {
        let (telemetry, feeds): (Vec<Telemetry>, Vec<TelemetryFeed>) =
            drones.iter().map(|_| Telemetry::manual()).unzip();
        let routes: Vec<(IpAddr, TelemetryFeed)> = drones.iter().copied().zip(feeds).collect();
        let counters = Arc::new(StateCounts::default());
        let stop = Arc::new(AtomicBool::new(false));
        let s = stop.clone();
        let (local, thread) = spawn_receiver(
            "swarm-state",
            bind,
            move || s.load(Ordering::Relaxed),
            counters.clone(),
            move |from| {
                routes
                    .iter()
                    .find(|(ip, _)| *ip == from.ip())
                    .map(|(_, feed)| feed.clone())
            },
            |feed, state, from, arrived| feed.publish_at(state, from, arrived),
        )?;
        Ok(StateHub {
            local,
            telemetry,
            counters,
            stop,
            thread: Some(thread),
        })
    }

    /// The address bound (its port is what `port` tells the drones).
    pub fn local_addr(&self) -> SocketAddr {
        self.local
    }

    /// Drone `i`'s telemetry.
    pub fn telemetry(&self, i: usize) -> Option<&Telemetry> {
        self.telemetry.get(i)
    }

    /// What the socket has received so far, for logs and tests.
    pub fn stats(&self) -> HubStats {
        self.counters.snapshot()
    }
}

impl Drop for StateHub {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::net::UdpSocket;
    use std::time::Duration;
    use std::time::Instant;

    #[test]
    fn packets_go_to_the_drone_that_sent_them() {
        let drones: Vec<IpAddr> = ["127.0.0.2", "127.0.0.3"]
            .iter()
            .map(|a| a.parse().unwrap())
            .collect();
        let hub = StateHub::start("127.0.0.1:0".parse().unwrap(), &drones).unwrap();
        let to = hub.local_addr();
        let send = |from: &str, text: &str| {
            let s = UdpSocket::bind(format!("{from}:0")).unwrap();
            s.send_to(text.as_bytes(), to).unwrap();
        };
        send("127.0.0.2", "bat:80;h:10;");
        send("127.0.0.3", "bat:55;h:20;");
        send("127.0.0.4", "bat:1;h:0;");
        send("127.0.0.3", "garbage");
        let deadline = Instant::now() + Duration::from_secs(2);
        while hub.stats().packets + hub.stats().foreign + hub.stats().malformed < 4
            && Instant::now() < deadline
        {
            std::thread::sleep(Duration::from_millis(5));
        }
        let st = hub.stats();
        assert_eq!((st.packets, st.foreign, st.malformed), (2, 1, 1));
        let bat = |i: usize| {
            hub.telemetry(i)
                .and_then(|t| t.latest())
                .and_then(|t| t.state.bat)
        };
        assert_eq!(bat(0), Some(80));
        assert_eq!(bat(1), Some(55));
        assert!(hub.telemetry(2).is_none());
    }
}
