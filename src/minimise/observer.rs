//! What a minimiser tells the outside world while it runs.
//!
//! Lives here: [`Observer`] — told of every accepted point, asked whether
//! to stop, and shown the point a run hands back. Progress bars,
//! checkpoints and Ctrl-C handling are observers; any `FnMut(&HistoryEntry)`
//! closure is one.

use super::report::{HistoryEntry, StopReason};

/// Receives a run's accepted points.
pub trait Observer {
    /// Called once per history entry, iteration 0 first.
    fn entry(&mut self, _entry: &HistoryEntry) {}
    /// Called with the accepted point `x` of every history entry (after
    /// [`Observer::entry`]); for checkpoints.
    fn state(&mut self, _entry: &HistoryEntry, _x: &[f64]) {}
    /// Polled after every accepted point; `true` stops the run with
    /// `StopReason::Interrupted` at that point.
    fn interrupted(&mut self) -> bool {
        false
    }
    /// Called once as the run ends with `stop` at its last accepted point
    /// `x`: the point the run hands back, `x` itself unless the observer
    /// substitutes another. The minimisers' own observers never do; it is
    /// the hook through which a caller perturbs a minimiser from outside
    /// (the validation layer's mutant "stops one iteration early" hands
    /// back the point before the converged one), so no minimiser holds
    /// test state.
    fn returned_point(&mut self, _stop: StopReason, x: Vec<f64>) -> Vec<f64> {
        x
    }
}

/// A plain per-entry callback as an [`Observer`] (the form `minimise` and
/// the per-method functions take, e.g. `&mut |h| bar.update(h)`).
pub struct FnObserver<'a>(pub &'a mut dyn FnMut(&HistoryEntry));

impl Observer for FnObserver<'_> {
    fn entry(&mut self, entry: &HistoryEntry) {
        (self.0)(entry)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::minimise::test_problems::Rosenbrock;
    use crate::minimise::{minimise_observed, Method, MinimiseOptions, StopReason};

    struct StopAt {
        at: usize,
        seen: Vec<Vec<f64>>,
    }
    impl Observer for StopAt {
        fn state(&mut self, _e: &HistoryEntry, x: &[f64]) {
            self.seen.push(x.to_vec());
        }
        fn interrupted(&mut self) -> bool {
            self.seen.len() > self.at
        }
    }

    #[test]
    fn an_observer_can_interrupt_and_sees_every_state() {
        for method in Method::ALL {
            let obj = Rosenbrock::new(2);
            let options = MinimiseOptions {
                method,
                ..Default::default()
            };
            let mut obs = StopAt {
                at: 3,
                seen: Vec::new(),
            };
            let r = minimise_observed(&obj, vec![-1.2, 1.0], &options, &mut obs);
            assert_eq!(r.stop, StopReason::Interrupted, "{method}");
            assert_eq!(r.iterations, 3, "{method}");
            assert_eq!(obs.seen.len(), 4);
            assert_eq!(
                obs.seen.last().unwrap(),
                &r.x,
                "{method}: last state is the result"
            );
        }
    }

    struct Substitute(Vec<f64>);
    impl Observer for Substitute {
        fn returned_point(&mut self, _stop: StopReason, _x: Vec<f64>) -> Vec<f64> {
            self.0.clone()
        }
    }

    /// The hook a caller perturbs a minimiser through: whatever the
    /// observer hands back is the result's point (a run that ignored it
    /// would return its own last point, `[1, 1]` here).
    #[test]
    fn an_observer_chooses_the_point_a_run_hands_back() {
        for method in Method::ALL {
            let obj = Rosenbrock::new(2);
            let options = MinimiseOptions {
                method,
                ..Default::default()
            };
            let mut obs = Substitute(vec![7.0, -3.0]);
            let r = minimise_observed(&obj, vec![-1.2, 1.0], &options, &mut obs);
            assert_eq!(r.x, vec![7.0, -3.0], "{method}");
        }
    }
}
