//! One persistent helper thread that runs a borrowed closure while the caller
//! runs another (a two-way fork-join): the second core's half of the
//! two-sided elimination ([`super::banded`]).
//!
//! `std::thread::scope` would spawn (and allocate) on every call; inside the
//! Newton loop nothing may allocate, so the thread is spawned once and each
//! job is handed over as a pointer to a closure on the caller's stack. The
//! caller blocks until the helper has finished with it (also when the
//! caller's own half panics), so the borrow never outlives the call.

use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;

/// A job: a closure borrowed from [`Worker::join`]'s caller, its lifetime erased.
struct Job(*mut (dyn FnMut() + Send + 'static));

// SAFETY: the closure is `Send`; the pointer is only dereferenced by the
// helper between the hand-over and the completion that `join` waits for.
unsafe impl Send for Job {}

#[derive(Default)]
struct State {
    job: Option<Job>,
    /// The last job has finished (normally or by a panic).
    done: bool,
    panicked: bool,
    quit: bool,
}

struct Shared {
    state: Mutex<State>,
    wake: Condvar,
}

impl Shared {
    fn lock(&self) -> MutexGuard<'_, State> {
        // A poisoned lock only means a panic elsewhere; the state stays valid.
        self.state.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// The helper thread.
pub struct Worker {
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
}

impl Worker {
    /// Spawns the helper thread; `None` when the OS refuses a thread.
    pub fn new() -> Option<Worker> {
        let shared = Arc::new(Shared {
            state: Mutex::new(State::default()),
            wake: Condvar::new(),
        });
        let theirs = Arc::clone(&shared);
        let thread = std::thread::Builder::new()
            .name("spanrod-elimination".into())
            .spawn(move || serve(&theirs))
            .ok()?;
        let worker = Worker {
            shared,
            thread: Some(thread),
        };
        // One empty job: when it returns, the thread has started (and made
        // whatever allocations starting a thread makes), so that nothing is
        // left to happen on it later but the jobs.
        worker.join(|| (), || ());
        Some(worker)
    }

    /// Runs `here` on the calling thread and `there` on the helper, and
    /// returns both results once both have finished. A panic in either is
    /// resumed here after both have stopped.
    pub fn join<A, B, RA, RB>(&self, here: A, there: B) -> (RA, RB)
    where
        A: FnOnce() -> RA,
        B: FnOnce() -> RB + Send,
        RB: Send,
    {
        let mut there = Some(there);
        let mut out: Option<RB> = None;
        let mut call = || {
            if let Some(f) = there.take() {
                out = Some(f());
            }
        };
        let job: &mut (dyn FnMut() + Send + '_) = &mut call;
        // SAFETY: only the lifetime is erased; `Pending` below waits until
        // the helper is done with the closure before this frame is left,
        // whether `here` returns or unwinds.
        let job: *mut (dyn FnMut() + Send + 'static) = unsafe { std::mem::transmute(job) };
        {
            let mut s = self.shared.lock();
            s.job = Some(Job(job));
            s.done = false;
            s.panicked = false;
        }
        self.shared.wake.notify_all();
        let pending = Pending(&self.shared);
        let a = here();
        let panicked = pending.wait();
        std::mem::forget(pending);
        if panicked {
            panic!("the elimination helper thread panicked");
        }
        match out {
            Some(b) => (a, b),
            // `done` without a panic means the closure ran to the end.
            None => unreachable!("the helper finished without a result"),
        }
    }
}

/// Waits for the helper's current job, also while unwinding.
struct Pending<'a>(&'a Shared);

impl Pending<'_> {
    fn wait(&self) -> bool {
        let mut s = self.0.lock();
        while !s.done {
            s = self.0.wake.wait(s).unwrap_or_else(|e| e.into_inner());
        }
        s.panicked
    }
}

impl Drop for Pending<'_> {
    fn drop(&mut self) {
        self.wait();
    }
}

fn serve(shared: &Shared) {
    loop {
        let job = {
            let mut s = shared.lock();
            loop {
                if s.quit {
                    return;
                }
                if let Some(job) = s.job.take() {
                    break job;
                }
                s = shared.wake.wait(s).unwrap_or_else(|e| e.into_inner());
            }
        };
        // SAFETY: `join` keeps the closure alive until `done` is set below.
        let result = catch_unwind(AssertUnwindSafe(|| unsafe { (*job.0)() }));
        {
            let mut s = shared.lock();
            s.done = true;
            s.panicked = result.is_err();
        }
        shared.wake.notify_all();
    }
}

impl Drop for Worker {
    fn drop(&mut self) {
        self.shared.lock().quit = true;
        self.shared.wake.notify_all();
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_halves_run_and_borrow_disjoint_data() {
        let w = Worker::new().expect("a thread");
        let mut v = vec![0u64; 1000];
        for round in 0..50u64 {
            let (a, b) = v.split_at_mut(500);
            let (sa, sb) = w.join(
                || {
                    a.iter_mut().for_each(|x| *x += round);
                    a.iter().sum::<u64>()
                },
                || {
                    b.iter_mut().for_each(|x| *x += 2 * round);
                    b.iter().sum::<u64>()
                },
            );
            let t: u64 = (0..=round).sum();
            assert_eq!((sa, sb), (500 * t, 1000 * t));
        }
    }

    #[test]
    fn a_panic_on_the_helper_reaches_the_caller_and_the_worker_survives() {
        let w = Worker::new().expect("a thread");
        let r = catch_unwind(AssertUnwindSafe(|| {
            w.join(|| 1, || -> i32 { panic!("helper half") })
        }));
        assert!(r.is_err());
        assert_eq!(w.join(|| 1, || 2), (1, 2));
    }
}
