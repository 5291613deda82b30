//! The progress display: one bar for the cases, one line per busy
//! worker.

use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Duration;

use indicatif::{MultiProgress, ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Progress display: one bar for the cases, one line per busy worker.
pub(super) struct Progress {
    multi: MultiProgress,
    main: ProgressBar,
    workers: Vec<ProgressBar>,
    quiet: bool,
    done: AtomicUsize,
    total: usize,
}

impl Progress {
    pub(super) fn new(quiet: bool, name: &str, total: usize, jobs: usize) -> Self {
        let target = if quiet {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr()
        };
        let multi = MultiProgress::with_draw_target(target);
        let main = multi.add(ProgressBar::new(total as u64));
        main.set_style(
            ProgressStyle::with_template(
                "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} cases, ETA {eta}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        main.set_prefix(name.to_string());
        let workers = (0..jobs)
            .map(|_| {
                let b = multi.add(ProgressBar::new_spinner());
                b.set_style(
                    ProgressStyle::with_template("  {spinner} {msg} [{elapsed}]")
                        .unwrap_or_else(|_| ProgressStyle::default_spinner()),
                );
                b
            })
            .collect::<Vec<_>>();
        if !multi.is_hidden() {
            main.enable_steady_tick(Duration::from_millis(200));
            for w in &workers {
                w.enable_steady_tick(Duration::from_millis(120));
            }
        }
        Self {
            multi,
            main,
            workers,
            quiet,
            done: AtomicUsize::new(0),
            total,
        }
    }

    pub(super) fn started(&self, worker: usize, id: &str) {
        let b = &self.workers[worker];
        b.reset_elapsed();
        b.set_message(id.to_string());
    }

    /// Counts a finished case and prints its line (unless quiet).
    pub(super) fn finished(&self, line: &str) {
        let n = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        self.main.inc(1);
        if !self.quiet {
            let line = format!("[{n}/{}] {line}", self.total);
            self.multi.suspend(|| println!("{line}"));
        }
    }

    pub(super) fn idle(&self, worker: usize) {
        self.workers[worker].finish_and_clear();
    }

    pub(super) fn finish(&self) {
        for w in &self.workers {
            w.finish_and_clear();
        }
        self.main.finish_and_clear();
    }
}
