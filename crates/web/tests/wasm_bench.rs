//! A timing check of the XYZ jog in WebAssembly (headless Chromium): N Δ-corrected jog steps
//! (`plan_xyz_jog` + `JointMove::plan`), printed as ns/step, with a loose bound so a pathological
//! slowdown fails the run. The native numbers come from `cargo xtask bench` (crates/bench).
//!
//! Run: `cargo test --target wasm32-unknown-unknown --features webgl --test wasm_bench` with
//! `CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner`,
//! `CHROMEDRIVER=/usr/bin/chromedriver` and the crate's `webdriver.json` (or `cargo xtask test --wasm`).
//! The timer is `wasm_bindgen_test::Instant` (performance.now()), so no crate feature is needed.
#![cfg(target_arch = "wasm32")]

use rm501_teachbox::correction::{Axis, plan_xyz_jog};
use rm501_teachbox::kinematics::{Joints, Robot};
use rm501_teachbox::motion::{JointMove, MotionLimits};
use std::hint::black_box;
use wasm_bindgen_test::{Instant, console_log, wasm_bindgen_test};

wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

/// Jog steps timed: whole loops of [`PATTERN`] (3 334 × 6 = 20 004).
const STEPS: usize = 3_334 * PATTERN.len();
/// Steps run before timing (JIT warm-up), whole loops too.
const WARM_UP_STEPS: usize = 334 * PATTERN.len();
/// Loose bound: a debug wasm build in a loaded browser stays far below it (native release: ~1 µs).
const MAX_NS_PER_STEP: f64 = 100_000.0;
/// A closed loop of jogs: +x, +y, +z, −x, −y, −z by 5 mm each, so the arm stays in its range.
const PATTERN: [(Axis, f64); 6] = [
    (Axis::X, 5.0),
    (Axis::Y, 5.0),
    (Axis::Z, 5.0),
    (Axis::X, -5.0),
    (Axis::Y, -5.0),
    (Axis::Z, -5.0),
];

/// Runs `count` jog steps from `from` along the pattern (from its first step); returns the final
/// joints and how many steps were planned (every one should be).
fn jog_steps(
    robot: &Robot,
    limits: &MotionLimits,
    mut from: Joints,
    count: usize,
) -> (Joints, usize) {
    let mut planned = 0;
    let mut total_secs = 0.0;
    for i in 0..count {
        let (axis, step_mm) = PATTERN[i % PATTERN.len()];
        if let Ok(jog) = plan_xyz_jog(robot, black_box(&from), axis, step_mm) {
            total_secs += JointMove::plan(&from, &jog.target, limits).duration_secs();
            from = jog.target;
            planned += 1;
        }
    }
    black_box(total_secs);
    (from, planned)
}

#[wasm_bindgen_test]
fn xyz_jog_steps_are_fast_in_wasm() {
    let robot = Robot::default();
    let limits = MotionLimits::default();
    let start = Joints::from_deg([0.0, 60.0, -60.0, -60.0, 15.0]).expect("finite start");
    let (warm, warm_planned) = jog_steps(&robot, &limits, start, WARM_UP_STEPS);
    assert_eq!(
        warm_planned, WARM_UP_STEPS,
        "every warm-up jog should be planned"
    );

    let t0 = Instant::now();
    let (end, planned) = jog_steps(&robot, &limits, warm, STEPS);
    let elapsed = t0.elapsed();
    let ns_per_step = elapsed.as_secs_f64() * 1e9 / STEPS as f64;
    console_log!(
        "wasm XYZ jog step (plan_xyz_jog + JointMove::plan): {ns_per_step:.0} ns/step over {STEPS} steps ({:.1} ms)",
        elapsed.as_secs_f64() * 1e3
    );

    assert_eq!(
        planned, STEPS,
        "every jog of the closed pattern should be planned"
    );
    // Each loop of six jogs returns the arm to where it was (natively to ~1e-13°): no drift.
    let drift_deg = end
        .deg()
        .iter()
        .zip(start.deg())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        drift_deg < 1e-6,
        "the closed jog pattern drifted by {drift_deg}°: {:?}",
        end.deg()
    );
    assert!(
        ns_per_step.is_finite() && ns_per_step > 0.0,
        "timer gave {ns_per_step} ns/step"
    );
    assert!(
        ns_per_step < MAX_NS_PER_STEP,
        "{ns_per_step:.0} ns per jog step exceeds {MAX_NS_PER_STEP} ns"
    );
}
