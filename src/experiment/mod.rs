//! Experiments that reproduce and beat the paper's figures, written as CSV plus plots.

pub mod envelope;
pub mod photos;
pub mod plot;
pub mod pose;
pub mod range;
pub mod recall;

/// CPU time this thread has run so far, in nanoseconds (`CLOCK_THREAD_CPUTIME_ID`); `None` where
/// the clock is missing. On a shared machine it leaves out the time other processes held the
/// core, which wall-clock timings do not.
pub fn thread_cpu_ns() -> Option<u64> {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes one timespec through a valid pointer and reads nothing else.
    let r = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    (r == 0).then(|| ts.tv_sec as u64 * 1_000_000_000 + ts.tv_nsec as u64)
}
