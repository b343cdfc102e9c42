//! Progress of long runs (generation, demonstrations, benchmarks, training),
//! reported without tying the library to a terminal.
//!
//! The library calls [`start`] and [`Progress::inc`]; what the user sees is
//! the installed [`ProgressSink`]. Nothing is shown until a binary installs
//! one with [`install`] (the `silrrt` command line installs an `indicatif`
//! bar), as the `log` crate's facade works for messages.

use std::sync::OnceLock;

/// Shows progress: makes one [`ProgressTask`] per stage of a run.
pub trait ProgressSink: Send + Sync {
    /// A new stage of `len` units, called `what` (for example "plans").
    fn begin(&self, what: &str, len: u64) -> Box<dyn ProgressTask>;
}

/// One stage's display, advanced from any thread.
pub trait ProgressTask: Send + Sync {
    /// `n` more units are done.
    fn advance(&self, n: u64);
    /// The position is `pos` units, with a short status `message` (a loss).
    fn set(&self, pos: u64, message: &str);
    /// The stage ended (called once, when its [`Progress`] is dropped).
    fn finish(&self);
}

static SINK: OnceLock<Box<dyn ProgressSink>> = OnceLock::new();

/// Installs the process's progress display. Only the first call takes
/// effect; it returns whether this one did.
pub fn install(sink: Box<dyn ProgressSink>) -> bool {
    SINK.set(sink).is_ok()
}

/// The handle of a stage in progress; dropping it finishes the stage.
pub struct Progress(Option<Box<dyn ProgressTask>>);

impl Progress {
    /// A stage that shows nothing.
    pub fn hidden() -> Progress {
        Progress(None)
    }

    /// One more unit is done.
    pub fn inc(&self) {
        if let Some(t) = &self.0 {
            t.advance(1);
        }
    }

    /// A guard that counts one unit when dropped, however the job that
    /// holds it returns (early `?` included).
    pub fn tick_on_drop(&self) -> Tick<'_> {
        Tick(self)
    }

    /// The position is `pos`, with a short status message.
    pub fn set(&self, pos: u64, message: &str) {
        if let Some(t) = &self.0 {
            t.set(pos, message);
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(t) = &self.0 {
            t.finish();
        }
    }
}

/// Counts one unit of its [`Progress`] when dropped.
pub struct Tick<'a>(&'a Progress);

impl Drop for Tick<'_> {
    fn drop(&mut self) {
        self.0.inc();
    }
}

/// Starts a stage of `len` units on the installed sink (hidden when none is).
pub fn start(what: &str, len: usize) -> Progress {
    Progress(SINK.get().map(|s| s.begin(what, len as u64)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::Mutex;
    use std::sync::atomic::{AtomicU64, Ordering};

    #[test]
    fn hidden_progress_does_nothing_and_drops_quietly() {
        let p = Progress::hidden();
        p.inc();
        p.set(3, "x");
    }

    struct Counting(&'static AtomicU64, &'static Mutex<Vec<String>>);
    impl ProgressTask for Counting {
        fn advance(&self, n: u64) {
            self.0.fetch_add(n, Ordering::SeqCst);
        }
        fn set(&self, pos: u64, message: &str) {
            self.0.store(pos, Ordering::SeqCst);
            self.1.lock().unwrap().push(message.to_string());
        }
        fn finish(&self) {
            self.1.lock().unwrap().push("finished".into());
        }
    }

    #[test]
    fn a_task_counts_units_and_finishes_on_drop() {
        static N: AtomicU64 = AtomicU64::new(0);
        static LOG: Mutex<Vec<String>> = Mutex::new(Vec::new());
        {
            let p = Progress(Some(Box::new(Counting(&N, &LOG))));
            p.inc();
            p.inc();
            assert_eq!(N.load(Ordering::SeqCst), 2);
            p.set(7, "loss 0.5");
            assert_eq!(N.load(Ordering::SeqCst), 7);
        }
        assert_eq!(*LOG.lock().unwrap(), ["loss 0.5", "finished"]);
    }
}
