//! Long native work that Python can interrupt and watch: the work runs on its own thread with
//! the GIL released, while the calling thread wakes every 50 ms to run Python's signal
//! handlers (a Ctrl-C raises `KeyboardInterrupt` there) and to hand the latest progress to the
//! caller's Python callable. On an interrupt (or an exception in the callback) the work is told
//! to stop starting episodes, the ones running finish (their rows are kept), and the error is
//! raised once the work has returned; nothing is written to the process's stderr.

use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use pyo3::prelude::*;

/// What the work hands back as it goes: episodes done of a total.
pub type Tick<'a> = dyn Fn(usize, usize) + Sync + 'a;

/// Runs `work(go, tick)`: `go()` is false once Python asked to stop; `tick(done, total)`
/// reports progress, handed to `progress(done, total)` on the calling thread. Returns the
/// work's value, or the Python error that stopped it.
pub fn run<T, W>(py: Python<'_>, progress: Option<&Bound<'_, PyAny>>, work: W) -> PyResult<T>
where
    T: Send,
    W: FnOnce(&(dyn Fn() -> bool + Sync), &Tick<'_>) -> T + Send,
{
    let stop = AtomicBool::new(false);
    let finished = AtomicBool::new(false);
    let latest: Mutex<Option<(usize, usize)>> = Mutex::new(None);
    let mut raised: Option<PyErr> = None;
    let value = std::thread::scope(|s| {
        let worker = s.spawn(|| {
            let go = || !stop.load(Ordering::Relaxed);
            let tick = |n: usize, total: usize| {
                if let Ok(mut l) = latest.lock() {
                    *l = Some((n, total));
                }
            };
            let v = work(&go, &tick);
            finished.store(true, Ordering::Release);
            v
        });
        let mut shown: Option<(usize, usize)> = None;
        loop {
            let done = py.detach(|| {
                for _ in 0..5 {
                    if finished.load(Ordering::Acquire) {
                        return true;
                    }
                    std::thread::sleep(Duration::from_millis(10));
                }
                finished.load(Ordering::Acquire)
            });
            let now = latest.lock().ok().and_then(|l| *l);
            if raised.is_none()
                && now != shown
                && let (Some(cb), Some((n, total))) = (progress, now)
            {
                shown = now;
                if let Err(e) = cb.call1((n, total)) {
                    raised = Some(e);
                    stop.store(true, Ordering::Relaxed);
                }
            }
            if raised.is_none()
                && let Err(e) = py.check_signals()
            {
                raised = Some(e);
                stop.store(true, Ordering::Relaxed);
            }
            if done {
                break;
            }
        }
        worker.join()
    });
    if let Some(e) = raised {
        return Err(e);
    }
    value.map_err(|_| pyo3::exceptions::PyRuntimeError::new_err("the native work panicked"))
}
