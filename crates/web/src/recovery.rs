//! When the 3D view's GPU recovery gives up (pure: times in, verdicts out; [`crate::GpuView`]
//! applies it). A lost device is re-created at once and a failed re-creation is retried every
//! [`RECOVERY_RETRY_MS`]; without a limit a GPU that never comes back (a blocklisted driver, a
//! browser started without GPU) would keep the page retrying, and saying "re-creating …", for
//! ever. The rule: [`RECOVERY_ATTEMPTS_MAX`] failed attempts in a row end the recovery, where a
//! failed attempt is a re-creation that fails, or one that succeeds but is lost again within
//! [`UNSTABLE_VIEW_MS`] (a device that flaps). A view that lasts that long resets the count. A
//! loss asked for by `loseDeviceForTest` is never held against the GPU: the fault tests lose a
//! working device ten times in a row and expect ten recoveries.

/// Wait after a failed GPU re-creation before the next try, milliseconds.
pub const RECOVERY_RETRY_MS: f64 = 2000.0;
/// Failed attempts in a row after which the recovery stops.
pub const RECOVERY_ATTEMPTS_MAX: u32 = 5;
/// A re-created view lost again sooner than this counts as a failed attempt, milliseconds.
pub const UNSTABLE_VIEW_MS: f64 = 3000.0;

/// The count of failed attempts and what it needs to know about the last re-creation.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RecoveryBudget {
    failed_in_a_row: u32,
    /// When the present view was re-created (`None`: the first view, or it has lasted).
    recreated_at_ms: Option<f64>,
    /// The next loss was asked for by a test.
    loss_by_test: bool,
    gave_up: bool,
}

impl RecoveryBudget {
    /// Failed attempts in a row so far.
    pub fn failed_in_a_row(&self) -> u32 {
        self.failed_in_a_row
    }

    /// Whether the recovery has stopped.
    pub fn gave_up(&self) -> bool {
        self.gave_up
    }

    /// A test is about to lose the device on purpose.
    pub fn expect_test_loss(&mut self) {
        self.loss_by_test = true;
    }

    /// A frame drew with the view: once it has lasted [`UNSTABLE_VIEW_MS`], the count restarts.
    pub fn view_working(&mut self, now_ms: f64) {
        if self
            .recreated_at_ms
            .is_some_and(|at_ms| now_ms - at_ms >= UNSTABLE_VIEW_MS)
        {
            self.recreated_at_ms = None;
            self.failed_in_a_row = 0;
        }
    }

    /// The view was found lost. Returns whether a re-creation may start (false: given up).
    pub fn lost(&mut self, now_ms: f64) -> bool {
        let by_test = std::mem::take(&mut self.loss_by_test);
        let flapped = self
            .recreated_at_ms
            .take()
            .is_some_and(|at_ms| now_ms - at_ms < UNSTABLE_VIEW_MS);
        if flapped && !by_test {
            self.count_failure();
        }
        !self.gave_up
    }

    /// A re-creation failed. Returns whether to try again (after [`RECOVERY_RETRY_MS`]).
    pub fn failed(&mut self) -> bool {
        self.count_failure();
        !self.gave_up
    }

    /// A re-creation gave a view at `now_ms`.
    pub fn recreated(&mut self, now_ms: f64) {
        self.recreated_at_ms = Some(now_ms);
    }

    fn count_failure(&mut self) {
        self.failed_in_a_row = self.failed_in_a_row.saturating_add(1);
        if self.failed_in_a_row >= RECOVERY_ATTEMPTS_MAX {
            self.gave_up = true;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    // (The crate is wasm32 only: these run in the browser with the rest of its tests.)
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn failed_recreations_in_a_row_give_up_at_the_limit() {
        let mut budget = RecoveryBudget::default();
        assert!(budget.lost(0.0), "the first loss starts a recovery");
        for attempt in 1..RECOVERY_ATTEMPTS_MAX {
            assert!(budget.failed(), "attempt {attempt} is retried");
            assert!(!budget.gave_up());
        }
        assert!(!budget.failed(), "the last attempt ends it");
        assert!(budget.gave_up());
        assert_eq!(budget.failed_in_a_row(), RECOVERY_ATTEMPTS_MAX);
        assert!(!budget.lost(1e9), "and nothing restarts it");
    }

    #[test]
    fn a_view_that_lasts_resets_the_count() {
        let mut budget = RecoveryBudget::default();
        for round in 0..3 * RECOVERY_ATTEMPTS_MAX {
            let t = f64::from(round) * 10_000.0;
            assert!(budget.lost(t), "round {round}");
            assert!(budget.failed());
            budget.recreated(t + 2000.0);
            // Drawn on the boundary: exactly UNSTABLE_VIEW_MS counts as lasting.
            budget.view_working(t + 2000.0 + UNSTABLE_VIEW_MS);
            assert_eq!(budget.failed_in_a_row(), 0, "round {round}");
        }
        assert!(!budget.gave_up());
    }

    #[test]
    fn a_device_that_flaps_gives_up() {
        let mut budget = RecoveryBudget::default();
        let mut t = 0.0;
        assert!(budget.lost(t));
        for flap in 1..=RECOVERY_ATTEMPTS_MAX {
            budget.recreated(t + 100.0);
            budget.view_working(t + 200.0);
            // Lost again just inside the window.
            t += 100.0 + UNSTABLE_VIEW_MS - 1.0;
            let go_on = budget.lost(t);
            assert_eq!(go_on, flap < RECOVERY_ATTEMPTS_MAX, "flap {flap}");
        }
        assert!(budget.gave_up());
    }

    #[test]
    fn losses_asked_for_by_a_test_never_count() {
        let mut budget = RecoveryBudget::default();
        for i in 0..100 {
            let t = f64::from(i) * 500.0;
            budget.expect_test_loss();
            assert!(budget.lost(t), "test loss {i}");
            budget.recreated(t + 200.0);
        }
        assert_eq!(budget.failed_in_a_row(), 0);
        // A test loss marks one loss only: the next quick one counts.
        budget.expect_test_loss();
        assert!(budget.lost(50_200.0));
        budget.recreated(50_300.0);
        assert!(budget.lost(50_400.0));
        assert_eq!(budget.failed_in_a_row(), 1);
    }

    #[test]
    fn failures_after_a_test_loss_still_count() {
        let mut budget = RecoveryBudget::default();
        budget.expect_test_loss();
        assert!(budget.lost(0.0));
        for _ in 1..RECOVERY_ATTEMPTS_MAX {
            assert!(budget.failed());
        }
        assert!(!budget.failed());
        assert!(budget.gave_up());
    }
}
