//! What programs and documents cost, natively and as wasm in headless Chromium (the same bodies):
//! parse + validate of a 1000-line program and of a 629-position document (JSON and listing), and
//! the core's per-frame cost (`step` + `snapshot`) while a program runs, for a short and a
//! 1000-line program — it must not grow with the program's length. Prints the figures; loose
//! bounds fail only a pathological slowdown.
//!
//! Native: `cargo test --release -p rm501-teachbox --test program_cost -- --nocapture`.
//! wasm: part of `cargo xtask test` (the figures are in the wasm suite's log).

use rm501_teachbox::document::Document;
use rm501_teachbox::kinematics::{Joints, Robot};
use rm501_teachbox::movemaster::StoredPosition;
use rm501_teachbox::program::Program;
use rm501_teachbox::runner::ProgramStatus;
use rm501_teachbox::teachbox::{Command, HOME, Teachbox};
use std::hint::black_box;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

#[cfg(not(target_arch = "wasm32"))]
use std::time::Instant;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::Instant;

macro_rules! report {
    ($($t:tt)*) => {{
        #[cfg(target_arch = "wasm32")]
        wasm_bindgen_test::console_log!($($t)*);
        #[cfg(not(target_arch = "wasm32"))]
        println!($($t)*);
    }};
}

/// A 1000-line program of every kind of line (a loop, moves, the timer, the gripper, WH).
fn long_program() -> Vec<String> {
    let body = [
        "MJ 1,0,0,0,0",
        "MJ -1,0,0,0,0",
        "DW 0,5,0",
        "DW 0,-5,0",
        "WH",
        "SP 9",
        "GO",
        "GC",
        "TI 0",
        "MO 1",
    ];
    (0..1000)
        .map(|i| format!("{} {}", 5 * (i + 1), body[i % body.len()]))
        .collect()
}

/// A document with all 629 positions (varied in-range joints) and the long program.
fn full_document() -> Document {
    let positions = (1..=629u16)
        .map(|n| {
            let f = f64::from(n) / 629.0;
            StoredPosition {
                number: n,
                name: (n % 3 == 0).then(|| format!("p{n}")),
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
        .collect();
    Document {
        tool_mm: 215.0,
        positions,
        program: Program::from_lines(&long_program()).unwrap(),
    }
}

/// The median of `runs` timings of `body`, ms.
fn median_ms(runs: usize, mut body: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let t0 = Instant::now();
            body();
            t0.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[runs / 2]
}

#[test]
fn parsing_a_long_program_and_a_full_document_is_fast() {
    let lines = long_program();
    let program_ms = median_ms(11, || {
        black_box(Program::from_lines(black_box(&lines)).unwrap());
    });
    let document = full_document();
    let robot = Robot::default();
    let json = document.to_json();
    let json_ms = median_ms(5, || {
        black_box(Document::from_json(black_box(&json), &robot).unwrap());
    });
    let listing = document.to_listing(&robot).unwrap();
    let listing_ms = median_ms(5, || {
        black_box(Document::from_listing(black_box(&listing), &robot, &HOME).unwrap());
    });
    report!(
        "parse + validate: 1000-line program {program_ms:.2} ms; 629-position document with it: JSON ({} KB) {json_ms:.2} ms, listing ({} KB) {listing_ms:.2} ms",
        json.len() / 1024,
        listing.len() / 1024
    );
    // Loose: a debug wasm build in a loaded browser stays far below.
    assert!(program_ms < 500.0 && json_ms < 2000.0 && listing_ms < 2000.0);
}

/// The median and worst per-frame cost (step + snapshot, ms) over `frames` frames of a running
/// program of `lines` lines.
fn frame_cost(lines: &[String], frames: usize) -> (f64, f64) {
    let mut tb = Teachbox::default();
    tb.handle(Command::StoreAt {
        number: 1,
        name: None,
    })
    .unwrap();
    tb.handle(Command::SetProgram(lines.to_vec())).unwrap();
    tb.handle(Command::RunProgram).unwrap();
    let mut times = Vec::with_capacity(frames);
    for _ in 0..frames {
        let t0 = Instant::now();
        tb.step(1.0 / 60.0);
        black_box(tb.snapshot());
        times.push(t0.elapsed().as_secs_f64() * 1e3);
        assert_eq!(tb.program().status, ProgramStatus::Running);
    }
    times.sort_by(f64::total_cmp);
    (times[frames / 2], times[frames * 99 / 100])
}

#[test]
fn the_cost_of_a_frame_does_not_grow_with_the_program() {
    let long = long_program();
    let short: Vec<String> = long
        .iter()
        .take(10)
        .cloned()
        .chain(["9999 GT 5".to_string()])
        .collect();
    let frames = 600;
    let (short_median, short_p99) = frame_cost(&short, frames);
    let (long_median, long_p99) = frame_cost(&long, frames);
    report!(
        "per frame while a program runs (step + snapshot): 11 lines median {short_median:.4} ms p99 {short_p99:.4} ms; 1000 lines median {long_median:.4} ms p99 {long_p99:.4} ms"
    );
    // The same work per frame: within a factor (timer noise on a loaded machine), not ×100.
    assert!(
        long_median <= 3.0 * short_median + 0.02,
        "{long_median} ms vs {short_median} ms"
    );
}
