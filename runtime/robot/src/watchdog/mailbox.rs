//! The hand-off between the control thread and a script thread.
//!
//! A cycle crosses threads twice (the job out, the thought back), so the
//! crossing is on the cycle's critical path. A channel that puts the
//! receiver to sleep costs a futex wake-up and the scheduler's latency
//! each way (several µs, more on a core that went idle). Here the
//! receiver may first spin on an atomic counter for a bounded time —
//! which costs a cache-line transfer when the value arrives — and only
//! then sleeps on a condition variable. The sender signals the condition
//! only when the receiver really sleeps, and [`Sender::nudge`] wakes a
//! sleeping receiver without a value, so it is spinning by the time the
//! value comes (the control thread does it at the start of a cycle, before
//! the work that precedes the job). Whether to spin is the caller's
//! choice ([`crate::watchdog`] spins only while a core would otherwise be
//! idle).

use std::collections::VecDeque;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::time::{Duration, Instant};

struct Queue<T> {
    items: VecDeque<T>,
    /// The receiver waits on the condition variable.
    sleeping: bool,
    /// A nudge came while the receiver slept.
    nudged: bool,
}

struct Shared<T> {
    queue: Mutex<Queue<T>>,
    /// Items in the queue, for spinning without the lock.
    pending: AtomicUsize,
    /// One side was dropped.
    closed: AtomicBool,
    wake: Condvar,
}

impl<T> Shared<T> {
    fn lock(&self) -> MutexGuard<'_, Queue<T>> {
        // A panic while holding the lock leaves a consistent queue.
        self.queue
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    fn close(&self) {
        let _q = self.lock();
        self.closed.store(true, Ordering::Release);
        self.wake.notify_all();
    }
}

/// The sending side.
pub struct Sender<T>(Arc<Shared<T>>);

/// The receiving side.
pub struct Receiver<T>(Arc<Shared<T>>);

/// A new mailbox.
pub fn mailbox<T>() -> (Sender<T>, Receiver<T>) {
    let shared = Arc::new(Shared {
        queue: Mutex::new(Queue {
            items: VecDeque::with_capacity(2),
            sleeping: false,
            nudged: false,
        }),
        pending: AtomicUsize::new(0),
        closed: AtomicBool::new(false),
        wake: Condvar::new(),
    });
    (Sender(Arc::clone(&shared)), Receiver(shared))
}

/// Why nothing was received.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Nothing {
    /// The other side is gone.
    Closed,
    /// The time given is up.
    Timeout,
    /// Woken by a nudge: a value is about to come.
    Nudged,
}

impl<T> Sender<T> {
    /// Hand over `value`; it comes back if the receiver is gone.
    pub fn send(&self, value: T) -> Result<(), T> {
        let mut q = self.0.lock();
        if self.0.closed.load(Ordering::Acquire) {
            return Err(value);
        }
        q.items.push_back(value);
        self.0.pending.fetch_add(1, Ordering::Release);
        let sleeping = q.sleeping;
        drop(q);
        if sleeping {
            self.0.wake.notify_one();
        }
        Ok(())
    }

    /// Wake a sleeping receiver without a value (nothing happens to one
    /// that is awake).
    pub fn nudge(&self) {
        let mut q = self.0.lock();
        if q.sleeping {
            q.nudged = true;
            drop(q);
            self.0.wake.notify_one();
        }
    }
}

impl<T> Drop for Sender<T> {
    fn drop(&mut self) {
        self.0.close();
    }
}

impl<T> Drop for Receiver<T> {
    fn drop(&mut self) {
        self.0.close();
    }
}

impl<T> Receiver<T> {
    /// A value if one is there.
    pub fn try_recv(&self) -> Result<T, Nothing> {
        if self.0.pending.load(Ordering::Acquire) > 0
            && let Some(v) = self.pop(&mut self.0.lock())
        {
            return Ok(v);
        }
        if self.0.closed.load(Ordering::Acquire) {
            // Whatever was sent before the close is still delivered.
            return self.pop(&mut self.0.lock()).ok_or(Nothing::Closed);
        }
        Err(Nothing::Timeout)
    }

    fn pop(&self, q: &mut Queue<T>) -> Option<T> {
        let v = q.items.pop_front()?;
        self.0.pending.fetch_sub(1, Ordering::Release);
        Some(v)
    }

    /// Receive: spin for up to `spin` (zero: not at all), then sleep until
    /// `until` (`None`: for as long as it takes, or until nudged).
    pub fn receive(&self, spin: Duration, until: Option<Instant>) -> Result<T, Nothing> {
        if !spin.is_zero() {
            let start = Instant::now();
            let stop = until.map_or(start + spin, |u| u.min(start + spin));
            while self.0.pending.load(Ordering::Acquire) == 0
                && !self.0.closed.load(Ordering::Acquire)
            {
                // Give the core away if anything else wants it (on a
                // loaded machine that may be the very thread waited for).
                std::thread::yield_now();
                if Instant::now() >= stop {
                    break;
                }
            }
        }
        let mut q = self.0.lock();
        loop {
            if let Some(v) = self.pop(&mut q) {
                return Ok(v);
            }
            if self.0.closed.load(Ordering::Acquire) {
                return Err(Nothing::Closed);
            }
            if std::mem::take(&mut q.nudged) {
                return Err(Nothing::Nudged);
            }
            q.sleeping = true;
            q = match until {
                None => self
                    .0
                    .wake
                    .wait(q)
                    .unwrap_or_else(std::sync::PoisonError::into_inner),
                Some(u) => {
                    let left = u.saturating_duration_since(Instant::now());
                    if left.is_zero() {
                        q.sleeping = false;
                        return Err(Nothing::Timeout);
                    }
                    self.0
                        .wake
                        .wait_timeout(q, left)
                        .unwrap_or_else(std::sync::PoisonError::into_inner)
                        .0
                }
            };
            q.sleeping = false;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_arrive_in_order_across_threads_spinning_or_sleeping() {
        for spin in [Duration::ZERO, Duration::from_millis(5)] {
            let (tx, rx) = mailbox::<u32>();
            let (back_tx, back_rx) = mailbox::<u32>();
            let echo = std::thread::spawn(move || {
                while let Ok(v) = rx.receive(spin, None) {
                    back_tx.send(v * 2).unwrap();
                }
            });
            for i in 0..2000 {
                tx.send(i).unwrap();
                assert_eq!(back_rx.receive(spin, None), Ok(i * 2));
            }
            drop(tx);
            echo.join().unwrap();
            assert_eq!(back_rx.receive(spin, None), Err(Nothing::Closed));
        }
    }

    #[test]
    fn a_receiver_times_out_and_a_nudge_wakes_it_without_a_value() {
        let (tx, rx) = mailbox::<u8>();
        let until = Instant::now() + Duration::from_millis(20);
        assert_eq!(
            rx.receive(Duration::from_millis(1), Some(until)),
            Err(Nothing::Timeout)
        );
        assert!(Instant::now() >= until);
        let t = std::thread::spawn(move || rx.receive(Duration::ZERO, None));
        // Nudge until the receiver is seen asleep and wakes.
        while !t.is_finished() {
            tx.nudge();
            std::thread::sleep(Duration::from_millis(1));
        }
        assert_eq!(t.join().unwrap(), Err(Nothing::Nudged));
    }

    #[test]
    fn sending_to_a_dropped_receiver_gives_the_value_back_and_sent_values_outlive_the_sender() {
        let (tx, rx) = mailbox::<String>();
        tx.send("a".into()).unwrap();
        drop(tx);
        assert_eq!(rx.try_recv(), Ok("a".to_owned()));
        assert_eq!(rx.try_recv(), Err(Nothing::Closed));
        let (tx, rx) = mailbox::<String>();
        drop(rx);
        assert_eq!(tx.send("b".into()), Err("b".to_owned()));
    }
}
