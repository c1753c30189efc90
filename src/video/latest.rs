//! A one-slot mailbox between the decoder thread and the consumer: only the newest frame is
//! kept, and every frame replaced before it was taken is counted as skipped.
//!
//! A queue here is what gives djitellopy users seconds of lag: the consumer falls behind and
//! then works through stale frames. With one slot the consumer always sees the present.

use std::sync::{Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

#[derive(Debug)]
struct Slot<T> {
    value: Option<T>,
    published: u64,
    taken: u64,
    skipped: u64,
    closed: bool,
}

/// Counters of a [`Latest`] slot.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LatestStats {
    /// Values put in.
    pub published: u64,
    /// Values the consumer took.
    pub taken: u64,
    /// Values replaced by a newer one before anyone took them.
    pub skipped: u64,
}

/// Newest-value-only slot shared by one producer and one or more consumers (wrap it in `Arc`).
#[derive(Debug)]
pub struct Latest<T> {
    slot: Mutex<Slot<T>>,
    ready: Condvar,
}

impl<T> Default for Latest<T> {
    fn default() -> Self {
        Self::new()
    }
}

/// Why [`Latest::wait`] returned without a value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WaitError {
    /// Nothing new arrived in time.
    Timeout,
    /// The producer has gone and nothing is left.
    Closed,
}

impl<T> Latest<T> {
    /// An empty slot, with its producer still there.
    pub fn new() -> Self {
        Latest {
            slot: Mutex::new(Slot {
                value: None,
                published: 0,
                taken: 0,
                skipped: 0,
                closed: false,
            }),
            ready: Condvar::new(),
        }
    }

    fn lock(&self) -> MutexGuard<'_, Slot<T>> {
        // A panic while holding this lock cannot leave the slot inconsistent; keep going.
        self.slot.lock().unwrap_or_else(|p| p.into_inner())
    }

    /// Puts a value in, replacing (and counting as skipped) one nobody took.
    pub fn publish(&self, value: T) {
        let mut s = self.lock();
        if s.value.replace(value).is_some() {
            s.skipped += 1;
        }
        s.published += 1;
        drop(s);
        self.ready.notify_all();
    }

    /// Takes the newest value if there is one, without waiting.
    pub fn take(&self) -> Option<T> {
        let mut s = self.lock();
        let v = s.value.take();
        if v.is_some() {
            s.taken += 1;
        }
        v
    }

    /// Waits up to `timeout` for a value.
    pub fn wait(&self, timeout: Duration) -> Result<T, WaitError> {
        let deadline = Instant::now() + timeout;
        let mut s = self.lock();
        loop {
            if let Some(v) = s.value.take() {
                s.taken += 1;
                return Ok(v);
            }
            if s.closed {
                return Err(WaitError::Closed);
            }
            let now = Instant::now();
            if now >= deadline {
                return Err(WaitError::Timeout);
            }
            s = self
                .ready
                .wait_timeout(s, deadline - now)
                .unwrap_or_else(|p| p.into_inner())
                .0;
        }
    }

    /// Marks the producer as gone: waiters return [`WaitError::Closed`] once the slot is empty.
    pub fn close(&self) {
        self.lock().closed = true;
        self.ready.notify_all();
    }

    /// Whether the producer has gone (the slot may still hold a last value).
    pub fn is_closed(&self) -> bool {
        self.lock().closed
    }

    /// What was published, taken and overwritten: how many frames the consumer was too slow for.
    pub fn stats(&self) -> LatestStats {
        let s = self.lock();
        LatestStats {
            published: s.published,
            taken: s.taken,
            skipped: s.skipped,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Arc;

    #[test]
    fn only_the_newest_value_is_kept_and_the_rest_are_counted() {
        let l = Latest::new();
        for i in 0..5 {
            l.publish(i);
        }
        assert_eq!(l.take(), Some(4));
        assert_eq!(l.take(), None);
        l.publish(5);
        assert_eq!(l.take(), Some(5));
        assert_eq!(
            l.stats(),
            LatestStats {
                published: 6,
                taken: 2,
                skipped: 4
            }
        );
    }

    #[test]
    fn wait_wakes_on_publish_and_reports_close() {
        let l = Arc::new(Latest::new());
        let p = Arc::clone(&l);
        let h = std::thread::spawn(move || {
            std::thread::sleep(Duration::from_millis(20));
            p.publish(7u32);
            p.close();
        });
        assert_eq!(l.wait(Duration::from_secs(5)), Ok(7));
        h.join().unwrap();
        assert_eq!(l.wait(Duration::from_millis(10)), Err(WaitError::Closed));
        let empty: Latest<u8> = Latest::new();
        assert_eq!(
            empty.wait(Duration::from_millis(5)),
            Err(WaitError::Timeout)
        );
    }
}
