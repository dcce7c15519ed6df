//! The calling thread's CPU time, for timings on shared virtual machines.
//!
//! Input: nothing. Output: the time the scheduler has run this thread, as
//! a [`Duration`], or `None` where the kernel does not say. On a virtual
//! machine the host takes the CPU away at times ("steal"); a wall clock
//! counts that time against whatever ran, the scheduler's run time does
//! not (Linux subtracts steal from it where the host reports it). On this
//! project's 2-core VMs steal was 7% of a busy minute, in bursts, and it
//! moved a 100-frame run's wall-clock time by up to a third.
//!
//! Read from `/proc/thread-self/schedstat` (its first field, nanoseconds),
//! so no `unsafe` system call is needed. The kernel brings that figure up
//! to date only when the scheduler runs (a context switch or a tick, up to
//! 4 ms apart: a reading of 2 ms of work was off by ±2 ms), so a reading
//! first yields the CPU, which runs it: then within ~10 µs of the wall
//! clock on an idle host. A reading costs a few microseconds, so it
//! brackets runs of frames, not single frames. Cache and memory
//! contention from other machines on the host still count, as they do on
//! any clock.

use std::time::Duration;

/// This thread's CPU time so far, or `None` (not Linux, or no schedstat).
#[must_use]
pub fn thread_cpu() -> Option<Duration> {
    // The scheduler's update of this thread's run time (see above).
    std::thread::yield_now();
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    parse_schedstat(&text)
}

/// The run time in a schedstat line: "run_ns wait_ns slices".
fn parse_schedstat(text: &str) -> Option<Duration> {
    let ns = text.split_whitespace().next()?.parse::<u64>().ok()?;
    Some(Duration::from_nanos(ns))
}

/// CPU milliseconds per item over a run: `(end − start) / n`, or `None`
/// when either reading is missing, `n` is 0 or the clock went backwards.
#[must_use]
pub fn ms_per(start: Option<Duration>, end: Option<Duration>, n: u32) -> Option<f64> {
    let d = end?.checked_sub(start?)?;
    (n > 0).then(|| d.as_secs_f64() * 1e3 / f64::from(n))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn schedstat_lines_parse_to_their_first_field() {
        assert_eq!(
            parse_schedstat("123456 789 4\n"),
            Some(Duration::from_nanos(123_456))
        );
        assert_eq!(parse_schedstat(""), None);
        assert_eq!(parse_schedstat("x 1 2"), None);
    }

    #[test]
    fn per_item_needs_both_readings_and_items() {
        let (a, b) = (Some(Duration::from_millis(10)), Some(Duration::from_millis(30)));
        assert_eq!(ms_per(a, b, 4), Some(5.0));
        assert_eq!(ms_per(a, b, 0), None);
        assert_eq!(ms_per(None, b, 4), None);
        assert_eq!(ms_per(b, a, 4), None);
    }

    #[test]
    fn the_clock_advances_with_work_where_it_exists() {
        let Some(t0) = thread_cpu() else {
            return; // No schedstat here (not Linux): nothing to measure.
        };
        let mut x = 1u64;
        let start = std::time::Instant::now();
        while start.elapsed() < Duration::from_millis(30) {
            x = std::hint::black_box(x.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1));
        }
        let t1 = thread_cpu().expect("schedstat read twice");
        assert!(t1 > t0, "30 ms of work, CPU time {t0:?} → {t1:?}");
    }
}
