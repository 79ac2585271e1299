//! The CPU time a thread has used, readable from another thread.
//!
//! Simulated runs measure a stuck script by the work its thread did, not
//! by the wall clock: a machine busy with other work, or a process
//! stopped with SIGSTOP, makes a thread wait without working, and that
//! must not look like a hang. On Linux the kernel's per-thread
//! accounting is read from `/proc` (`schedstat`, in nanoseconds; `stat`,
//! in clock ticks, where the former is missing). Elsewhere, and when
//! `/proc` cannot be read, [`ThreadCpu::used`] is `None` and callers fall
//! back to the wall clock.

use std::path::PathBuf;
use std::time::Duration;

/// One thread's CPU clock.
#[derive(Debug, Clone)]
pub struct ThreadCpu {
    /// `/proc/self/task/<tid>`, when there is one.
    task: Option<PathBuf>,
}

/// Clock ticks per second in `/proc/<pid>/stat` (`USER_HZ`: 100 on
/// every Linux architecture).
const USER_HZ: u64 = 100;

impl ThreadCpu {
    /// The clock of the calling thread.
    pub fn current() -> ThreadCpu {
        // "/proc/thread-self" links to "<pid>/task/<tid>".
        let task = std::fs::read_link("/proc/thread-self")
            .ok()
            .map(|link| PathBuf::from("/proc").join(link))
            .filter(|p| p.join("stat").is_file());
        ThreadCpu { task }
    }

    /// A clock that cannot be read (the wall clock stands in).
    pub fn none() -> ThreadCpu {
        ThreadCpu { task: None }
    }

    /// CPU time the thread has used since it started, if it can be read
    /// (a thread that has ended cannot).
    pub fn used(&self) -> Option<Duration> {
        let task = self.task.as_ref()?;
        if let Ok(s) = std::fs::read_to_string(task.join("schedstat"))
            && let Some(ns) = s.split_whitespace().next().and_then(|n| n.parse().ok())
        {
            return Some(Duration::from_nanos(ns));
        }
        let stat = std::fs::read_to_string(task.join("stat")).ok()?;
        stat_ticks(&stat).map(|t| Duration::from_millis(t * 1000 / USER_HZ))
    }
}

/// User plus system clock ticks from a `stat` line (fields 14 and 15;
/// the command name, field 2, is in parentheses and may hold spaces).
fn stat_ticks(stat: &str) -> Option<u64> {
    let after = &stat[stat.rfind(')')? + 1..];
    let mut f = after.split_whitespace().skip(11);
    let user: u64 = f.next()?.parse().ok()?;
    let system: u64 = f.next()?.parse().ok()?;
    Some(user + system)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_read_past_a_command_name_with_spaces() {
        let line = "4242 (robot-1 (lua)) R 1 2 3 4 5 6 7 8 9 10 250 31 0 0 20 0";
        assert_eq!(stat_ticks(line), Some(281));
        assert_eq!(stat_ticks("garbage"), None);
    }

    #[test]
    fn a_working_thread_s_clock_moves_and_a_sleeping_one_s_does_not() {
        let clock = ThreadCpu::current();
        let Some(before) = clock.used() else {
            return; // no /proc here: nothing to measure
        };
        // Another thread reads this one's clock while it works.
        let (tx, rx) = std::sync::mpsc::channel();
        let worker = std::thread::spawn(move || {
            tx.send(ThreadCpu::current()).unwrap_or(());
            let mut x = 1u64;
            let until = std::time::Instant::now() + Duration::from_millis(300);
            while std::time::Instant::now() < until {
                x = std::hint::black_box(x.wrapping_mul(3) + 1);
            }
            std::thread::sleep(Duration::from_millis(300));
        });
        let theirs = rx.recv().unwrap_or_else(|_| ThreadCpu::none());
        std::thread::sleep(Duration::from_millis(700));
        let worked = theirs.used();
        let _ = worker.join();
        if let Some(w) = worked {
            // Spun 300 ms, slept 300 ms: at most about the spin (the
            // machine may have lent it less).
            assert!(w <= Duration::from_millis(450), "{w:?}");
            assert!(w >= Duration::from_millis(20), "{w:?}");
        }
        // This thread slept: its clock hardly moved.
        let after = clock.used().unwrap_or(before);
        assert!(after.saturating_sub(before) < Duration::from_millis(100));
    }
}
