//! One state socket for a whole swarm: every drone sends its state packets to the same port
//! (SDK 3.0's `port` says which), and each packet goes to the drone whose address sent it.
//! Each drone's pilot and client read it as ordinary [`Telemetry`]; a packet from an address
//! that is no drone of the swarm is counted and dropped.

use std::net::{IpAddr, SocketAddr, UdpSocket};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

use crate::tello::state::{ListenError, State, Telemetry, TelemetryFeed};

/// Counters of the shared socket.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct HubStats {
    /// Packets handed to a drone.
    pub packets: u64,
    /// Packets from a drone's address that could not be read.
    pub malformed: u64,
    /// Packets from an address that is no drone of the swarm.
    pub foreign: u64,
}

struct Counters {
    packets: AtomicU64,
    malformed: AtomicU64,
    foreign: AtomicU64,
}

/// The shared state socket and its receiving thread. Dropping it stops the thread.
pub struct StateHub {
    local: SocketAddr,
    telemetry: Vec<Telemetry>,
    counters: Arc<Counters>,
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl StateHub {
    /// Binds `bind` and sorts what arrives by sender: packets from `drones[i]` become drone
    /// `i`'s telemetry.
    pub fn start(bind: SocketAddr, drones: &[IpAddr]) -> Result<StateHub, ListenError> {
        let err = |source| ListenError { addr: bind, source };
        let socket = UdpSocket::bind(bind).map_err(err)?;
        socket
            .set_read_timeout(Some(Duration::from_millis(50)))
            .map_err(err)?;
        let local = socket.local_addr().map_err(err)?;
        let (telemetry, feeds): (Vec<Telemetry>, Vec<TelemetryFeed>) =
            drones.iter().map(|_| Telemetry::manual()).unzip();
        let routes: Vec<(IpAddr, TelemetryFeed)> = drones.iter().copied().zip(feeds).collect();
        let counters = Arc::new(Counters {
            packets: AtomicU64::new(0),
            malformed: AtomicU64::new(0),
            foreign: AtomicU64::new(0),
        });
        let stop = Arc::new(AtomicBool::new(false));
        let (c, s) = (counters.clone(), stop.clone());
        let thread = std::thread::Builder::new()
            .name("swarm-state".into())
            .spawn(move || {
                let mut buf = [0u8; 2048];
                while !s.load(Ordering::Relaxed) {
                    let (n, from) = match socket.recv_from(&mut buf) {
                        Ok(x) => x,
                        Err(e)
                            if matches!(
                                e.kind(),
                                std::io::ErrorKind::WouldBlock | std::io::ErrorKind::TimedOut
                            ) =>
                        {
                            continue
                        }
                        Err(e) => {
                            tracing::debug!("swarm state socket: {e}");
                            std::thread::sleep(Duration::from_millis(10));
                            continue;
                        }
                    };
                    let Some((_, feed)) = routes.iter().find(|(ip, _)| *ip == from.ip()) else {
                        c.foreign.fetch_add(1, Ordering::Relaxed);
                        tracing::debug!("state packet from {from} ignored (no drone of the swarm)");
                        continue;
                    };
                    match State::parse(&buf[..n]) {
                        Ok(state) => {
                            c.packets.fetch_add(1, Ordering::Relaxed);
                            feed.publish(state, from);
                        }
                        Err(e) => {
                            c.malformed.fetch_add(1, Ordering::Relaxed);
                            tracing::debug!("{from}: {e}");
                        }
                    }
                }
            })
            .map_err(err)?;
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
        HubStats {
            packets: self.counters.packets.load(Ordering::Relaxed),
            malformed: self.counters.malformed.load(Ordering::Relaxed),
            foreign: self.counters.foreign.load(Ordering::Relaxed),
        }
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
