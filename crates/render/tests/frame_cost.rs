//! What one frame costs natively, however long the session: `step` + `snapshot` + scene input +
//! the frame's instance list + the page's per-frame state (`frameState()`: the UI state without
//! the unchanged positions and program, serialised to JSON) — measured during a hold-to-jog after
//! 10 s and after 10 min of holding, with 0 and with 629 stored positions. The figures are
//! printed; the bounds fail only when a frame's cost grows with the hold or the positions.
//!
//! `cargo test --release -p rm501-render --test frame_cost -- --nocapture` (the figures for the
//! closing note); `cargo xtask test` runs it in the debug build.
#![cfg(not(target_arch = "wasm32"))]

use rm501_render::{SceneInstances, scene_input};
use rm501_teachbox::document::Document;
use rm501_teachbox::kinematics::Joints;
use rm501_teachbox::movemaster::StoredPosition;
use rm501_teachbox::program::Program;
use rm501_teachbox::teachbox::{
    Command, JogKey, MAX_HOLD_PATH_POINTS, Teachbox, TeachboxConfig, UiParts,
};
use std::hint::black_box;
use std::time::Instant;

/// The page's frame time step, s.
const FRAME_SECS: f64 = 1.0 / 60.0;
/// Frames measured at each point of the hold.
const MEASURED_FRAMES: usize = 300;

/// A teachbox with θ5 near its lower bound, `positions` stored, holding J5+ at 1 % override:
/// 0.4 °/s, so the hold runs for 15 minutes before it reaches +180°.
fn holding(positions: u16) -> Teachbox {
    let config = TeachboxConfig {
        home: Joints::from_deg([0.0, 60.0, -60.0, -60.0, -179.0]).unwrap(),
        ..TeachboxConfig::default()
    };
    let mut teachbox = Teachbox::new(config);
    let document = Document {
        tool_mm: teachbox.config().robot.geometry.tool_mm,
        positions: (1..=positions)
            .map(|n| {
                let f = f64::from(n) / 629.0;
                StoredPosition {
                    number: n,
                    name: (n % 2 == 0).then(|| format!("p{n}")),
                    joints: Joints::from_deg([
                        -60.0 + 120.0 * f,
                        40.0 + 30.0 * f,
                        -70.0 + 20.0 * f,
                        -50.0 + 10.0 * f,
                        -170.0 + 340.0 * f,
                    ])
                    .unwrap(),
                }
            })
            .collect(),
        program: Program::default(),
    };
    for command in [
        Command::LoadDocument(Box::new(document)),
        Command::SetOverride(1.0),
        Command::HoldStart {
            key: JogKey::Joint(4),
            sign: 1.0,
        },
    ] {
        teachbox
            .handle(command)
            .unwrap_or_else(|r| panic!("{}", r.message(Default::default())));
    }
    teachbox
}

/// Holds on for `secs` of simulated time (in 1 s steps: the hold's own control periods).
fn hold_for(teachbox: &mut Teachbox, secs: f64) {
    let mut left = secs;
    while left > 0.0 {
        let dt = left.min(1.0);
        teachbox.step(dt);
        left -= dt;
    }
    assert!(teachbox.snapshot().holding, "the hold ended early");
}

/// Median and 99th percentile of `MEASURED_FRAMES` frames, microseconds, and the JSON length of
/// the last frame's state.
struct Cost {
    median_us: f64,
    p99_us: f64,
    state_bytes: usize,
}

/// Measures frames as the web adapter runs them (without the GPU): step, snapshot, scene input,
/// instance list, the frame state as JSON. `parts` = what the state carries.
fn measure(teachbox: &mut Teachbox, parts: UiParts) -> Cost {
    let mut instances = SceneInstances::default();
    let mut times_us = Vec::with_capacity(MEASURED_FRAMES);
    let mut state_bytes = 0;
    for _ in 0..MEASURED_FRAMES {
        let start = Instant::now();
        teachbox.step(FRAME_SECS);
        let snapshot = teachbox.snapshot();
        let scene = scene_input(&snapshot);
        instances.build(&scene);
        let json = serde_json::to_string(&snapshot.ui_state_with(parts)).unwrap();
        state_bytes = black_box(json.len());
        times_us.push(start.elapsed().as_secs_f64() * 1e6);
    }
    times_us.sort_by(f64::total_cmp);
    let rank = |q: f64| {
        times_us[((q * times_us.len() as f64).ceil() as usize).clamp(1, times_us.len()) - 1]
    };
    Cost {
        median_us: rank(0.5),
        p99_us: rank(0.99),
        state_bytes,
    }
}

/// The per-frame read of the page: nothing unchanged (the positions and program were sent once).
const FRAME_PARTS: UiParts = UiParts {
    positions: false,
    program_lines: false,
};

#[test]
fn a_frame_costs_the_same_after_10_minutes_of_hold_and_with_629_positions() {
    let mut rows = Vec::new();
    for positions in [0u16, 629] {
        let mut teachbox = holding(positions);
        hold_for(&mut teachbox, 10.0);
        let early = measure(&mut teachbox, FRAME_PARTS);
        hold_for(
            &mut teachbox,
            600.0 - 10.0 - MEASURED_FRAMES as f64 * FRAME_SECS,
        );
        let late = measure(&mut teachbox, FRAME_PARTS);
        let full = measure(&mut teachbox, UiParts::ALL);
        println!(
            "frame cost, {positions:>3} positions: after 10 s median {:.1} µs p99 {:.1} µs ({} B state); \
             after 10 min median {:.1} µs p99 {:.1} µs ({} B state); with the whole state() {:.1} µs ({} B)",
            early.median_us,
            early.p99_us,
            early.state_bytes,
            late.median_us,
            late.p99_us,
            late.state_bytes,
            full.median_us,
            full.state_bytes
        );
        // The state sent per frame does not grow with the hold: the trace keeps between half
        // and all of its 256 points (thinned at the cap), whatever the hold's length …
        let trace = teachbox.snapshot().motion.map_or(0, |m| m.hold_trace.len());
        assert!(
            (MAX_HOLD_PATH_POINTS / 2..=MAX_HOLD_PATH_POINTS).contains(&trace),
            "{trace} trace points after 10 min"
        );
        assert!(
            late.state_bytes <= early.state_bytes + early.state_bytes / 2,
            "the frame state grew from {} B to {} B",
            early.state_bytes,
            late.state_bytes
        );
        // … and the time per frame neither (loose: a shared machine's noise passes).
        assert!(
            late.median_us <= 2.0 * early.median_us + 50.0,
            "a frame took {:.1} µs after 10 s and {:.1} µs after 10 min",
            early.median_us,
            late.median_us
        );
        rows.push(late);
    }
    // 629 positions cost the page's frame nothing: they are not in the frame state.
    let (none, all) = (&rows[0], &rows[1]);
    assert_eq!(
        none.state_bytes, all.state_bytes,
        "the frame state carries the positions"
    );
    assert!(
        all.median_us <= 2.0 * none.median_us + 50.0,
        "a frame took {:.1} µs with 0 and {:.1} µs with 629 positions",
        none.median_us,
        all.median_us
    );
}
