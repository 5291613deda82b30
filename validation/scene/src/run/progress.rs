//! Progress display for a minimisation (indicatif spinner on stderr;
//! hidden when stderr is not a terminal or `--quiet`).

use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};
use latcon::minimise::{HistoryEntry, MinimiseResult};

/// A spinner showing iteration, energy and gradient norm.
pub struct RunProgress {
    bar: Option<ProgressBar>,
    last: Instant,
}

impl RunProgress {
    pub fn new(show: bool, scene: &str, method: &str, gradient_tolerance: f64) -> Self {
        let bar = show.then(|| {
            let b = ProgressBar::new_spinner();
            b.set_style(
                ProgressStyle::with_template("{spinner} {prefix} [{elapsed_precise}] {msg}")
                    .unwrap_or_else(|_| ProgressStyle::default_spinner()),
            );
            b.set_prefix(format!(
                "{scene} ({method}, target |∇E| ≤ {gradient_tolerance:.0e})"
            ));
            b.enable_steady_tick(Duration::from_millis(120));
            b
        });
        Self {
            bar,
            last: Instant::now() - Duration::from_secs(1),
        }
    }

    pub fn update(&mut self, h: &HistoryEntry) {
        if let Some(b) = &self.bar {
            if self.last.elapsed() > Duration::from_millis(100) {
                b.set_message(format!(
                    "iteration {}  E = {:.10e}  |∇E| = {:.3e}",
                    h.iteration, h.energy, h.gradient_norm
                ));
                self.last = Instant::now();
            }
        }
    }

    pub fn finish(&mut self, r: &MinimiseResult) {
        if let Some(b) = self.bar.take() {
            b.finish_and_clear();
            let _ = r;
        }
    }
}
