//! Browser tests of the wasm-bindgen handle and of the renderer on the browser's GPU APIs
//! (headless Chromium, WebGPU and WebGL2 on SwiftShader).
//!
//! Run: `CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER=wasm-bindgen-test-runner
//! CHROMEDRIVER=/usr/bin/chromedriver WASM_BINDGEN_TEST_TIMEOUT=300 cargo test
//! --target wasm32-unknown-unknown --features webgl --test web` (Chromium flags in
//! `webdriver.json`). Both backends must work: a missing WebGPU or WebGL2 adapter fails.
//!
//! Pixels are read back from an offscreen texture through a mapped buffer (reading a canvas
//! from JavaScript gives zeros in headless Chromium).
#![cfg(target_arch = "wasm32")]

#[path = "../../render/tests/support/pixels.rs"]
mod pixels;
use glam::DVec3;
use pixels::{fraction, is_background, is_body, window};
use rm501_render::{OrbitCamera, SceneInput, render_offscreen_rgba};
use rm501_teachbox::kinematics::{Geometry, Joints, link_frames};
use rm501_web::{GpuContext, TeachboxHandle, WebBackend};
use std::sync::atomic::Ordering;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::{console_log, wasm_bindgen_test, wasm_bindgen_test_configure};
use web_sys::HtmlCanvasElement;

wasm_bindgen_test_configure!(run_in_browser);

const CANVAS_PX: (u32, u32) = (256, 192);
/// A synthetic 60 Hz frame clock for the state-machine tests, milliseconds.
const FRAME_MS: f64 = 1000.0 / 60.0;
/// Most frames a test waits for a move to finish (a 100° joint move at 100 % takes ~3 s).
const MAX_FRAMES: usize = 3000;
/// Angles reported back in degrees match their targets to this, degrees.
const DEG_TOL: f64 = 1e-9;
/// The brief's CPU budget per frame; the test allows this times [`BUDGET_SLACK`] for a loaded
/// CI machine (debug build, SwiftShader on the same 2 cores) and logs the real numbers.
const CPU_BUDGET_MS: f64 = 2.0;
const BUDGET_SLACK: f64 = 4.0;

// ---------------------------------------------------------------------------------------------
// DOM and JS helpers

fn document() -> web_sys::Document {
    web_sys::window()
        .and_then(|w| w.document())
        .expect("a browser document")
}

/// A canvas of `size_px` added to the page's body.
fn canvas(size_px: (u32, u32)) -> HtmlCanvasElement {
    let canvas: HtmlCanvasElement = document()
        .create_element("canvas")
        .expect("createElement")
        .dyn_into()
        .expect("an HTMLCanvasElement");
    canvas.set_width(size_px.0);
    canvas.set_height(size_px.1);
    let body = document().body().expect("a body");
    // `Node.appendChild` through Reflect: the crate lists no `Node` web-sys feature.
    let append: js_sys::Function = js_sys::Reflect::get(&body, &"appendChild".into())
        .expect("appendChild")
        .dyn_into()
        .expect("a function");
    append.call1(&body, &canvas).expect("appendChild(canvas)");
    canvas
}

fn get(object: &JsValue, key: &str) -> JsValue {
    js_sys::Reflect::get(object, &JsValue::from_str(key))
        .unwrap_or_else(|_| panic!("no field {key}"))
}

#[track_caller]
fn numbers(value: &JsValue, what: &str) -> Vec<f64> {
    assert!(
        js_sys::Array::is_array(value),
        "{what} is not an array: {value:?}"
    );
    js_sys::Array::from(value)
        .iter()
        .map(|v| v.as_f64().unwrap_or_else(|| panic!("{what}: {v:?}")))
        .collect()
}

fn joints_deg(state: &JsValue) -> Vec<f64> {
    numbers(&get(state, "joints_deg"), "joints_deg")
}

fn tcp_mm(state: &JsValue) -> Vec<f64> {
    numbers(&get(state, "tcp_mm"), "tcp_mm")
}

fn flag(state: &JsValue, key: &str) -> bool {
    get(state, key)
        .as_bool()
        .unwrap_or_else(|| panic!("{key} is not a bool"))
}

#[track_caller]
fn assert_ok(result: JsValue, what: &str) {
    assert!(result.is_null(), "{what} returned {result:?}");
}

#[track_caller]
fn assert_refused(result: JsValue, what: &str) -> String {
    result
        .as_string()
        .unwrap_or_else(|| panic!("{what} should be refused with a message, returned {result:?}"))
}

#[track_caller]
fn assert_close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}");
    let gap = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(gap <= tol, "{what}: {a:?} vs {b:?} (gap {gap})");
}

/// Resolves with the next `requestAnimationFrame` timestamp.
async fn animation_frame() -> f64 {
    let promise = js_sys::Promise::new(&mut |resolve, _reject| {
        web_sys::window()
            .expect("window")
            .request_animation_frame(&resolve)
            .expect("requestAnimationFrame");
    });
    wasm_bindgen_futures::JsFuture::from(promise)
        .await
        .ok()
        .and_then(|t| t.as_f64())
        .unwrap_or(0.0)
}

/// Resolves after `ms` milliseconds.
async fn sleep_ms(ms: i32) {
    let promise = js_sys::Promise::new(&mut |resolve, _reject| {
        web_sys::window()
            .expect("window")
            .set_timeout_with_callback_and_timeout_and_arguments_0(&resolve, ms)
            .expect("setTimeout");
    });
    let _ = wasm_bindgen_futures::JsFuture::from(promise).await;
}

// ---------------------------------------------------------------------------------------------
// The handle

async fn handle(backends: wgpu::Backends) -> TeachboxHandle {
    let canvas = canvas(CANVAS_PX);
    match TeachboxHandle::create_with_backends(canvas.into(), backends).await {
        Ok(handle) => handle,
        Err(error) => panic!("Teachbox.create({backends:?}) failed: {error:?}"),
    }
}

/// Runs synthetic 60 Hz frames until nothing moves; returns the final state.
async fn settle(handle: &TeachboxHandle, time_ms: &mut f64) -> JsValue {
    for _ in 0..MAX_FRAMES {
        *time_ms += FRAME_MS;
        assert_ok(handle.frame(JsValue::from(*time_ms)), "frame");
        if !flag(&handle.state(), "moving") {
            return handle.state();
        }
    }
    panic!("the move did not finish within {MAX_FRAMES} frames");
}

const STATE_FIELDS: [&str; 22] = [
    "mode",
    "joints_deg",
    "tcp_mm",
    "frame",
    "degeneracy_residual_mm",
    "moving",
    "holding",
    "waiting",
    "step",
    "step_unit",
    "override_percent",
    "lang",
    "tool_mm",
    "limits_deg",
    "correction",
    "ik",
    "plan",
    "error",
    "message",
    "positions",
    "backend",
    "overlay",
];

async fn lifecycle(backends: wgpu::Backends, expected: WebBackend) {
    let handle = handle(backends).await;
    assert_eq!(handle.backend(), expected.name());
    // WebGL2 offers an sRGB surface; on WebGPU the renderer encodes sRGB into a plain format.
    let (surface_format, render_format) = handle.formats().expect("a configured surface");
    assert_eq!(render_format, surface_format);
    match expected {
        WebBackend::WebGl2 => assert!(
            surface_format.is_srgb(),
            "WebGL2 surface {surface_format:?}"
        ),
        WebBackend::WebGpu => assert!(
            matches!(
                surface_format,
                wgpu::TextureFormat::Bgra8Unorm | wgpu::TextureFormat::Rgba8Unorm
            ),
            "WebGPU surface {surface_format:?}"
        ),
    }
    assert!(!handle.has_panicked());

    // state() is a plain object with every field of the contract.
    let state = handle.state();
    assert!(
        state.is_object() && !js_sys::Array::is_array(&state),
        "state() is {state:?}"
    );
    for field in STATE_FIELDS {
        assert!(
            js_sys::Reflect::has(&state, &field.into()).unwrap_or(false),
            "state() lacks {field}"
        );
    }
    assert_eq!(
        get(&state, "backend").as_string().as_deref(),
        Some(expected.name())
    );
    assert_eq!(get(&state, "mode").as_string().as_deref(), Some("joint"));
    assert_close(
        &joints_deg(&state),
        &[0.0, 60.0, -60.0, -60.0, 0.0],
        DEG_TOL,
        "home pose",
    );
    assert!(get(&state, "error").is_null() && get(&state, "plan").is_null());
    let frame_rows = js_sys::Array::from(&get(&state, "frame"));
    assert_eq!(frame_rows.length(), 3);
    let tcp_px = numbers(&get(&get(&state, "overlay"), "tcp_px"), "overlay.tcp_px");
    assert!(
        tcp_px[0] > 0.0
            && tcp_px[1] > 0.0
            && tcp_px[0] < f64::from(CANVAS_PX.0)
            && tcp_px[1] < f64::from(CANVAS_PX.1),
        "TCP label at {tcp_px:?} outside the {CANVAS_PX:?} canvas"
    );

    // The first frame has dt = 0: nothing moves even at a large timestamp.
    let mut time_ms = 123_456.0;
    assert_ok(handle.frame(JsValue::from(time_ms)), "first frame");

    // Joint mode: one 10° step of J1 ends exactly on its target.
    assert_ok(handle.jog(JsValue::from_str("j1+")), "jog j1+");
    let state = handle.state();
    assert!(flag(&state, "moving"), "a jog starts moving at once");
    let target = numbers(&get(&get(&state, "plan"), "target_deg"), "plan.target_deg");
    assert_close(&target[..1], &[10.0], DEG_TOL, "J1 target");
    assert_ok(handle.frame(JsValue::from(time_ms + FRAME_MS)), "frame");
    let j1_midway = joints_deg(&handle.state())[0];
    assert!(
        j1_midway > 0.0 && j1_midway < 10.0,
        "one frame moves J1 partway: {j1_midway}"
    );
    time_ms += FRAME_MS;
    let state = settle(&handle, &mut time_ms).await;
    assert_eq!(
        joints_deg(&state),
        target,
        "the move ends exactly on its target"
    );
    assert!(flag(&get(&state, "plan"), "finished"));

    // XYZ mode: x+ by 10 mm with the Δ correction.
    assert_ok(handle.set_mode(JsValue::from_str("xyz")), "setMode xyz");
    assert_ok(handle.set_step(JsValue::from_f64(10.0)), "setStep 10");
    let before = tcp_mm(&handle.state());
    assert_ok(handle.jog(JsValue::from_str("x+")), "jog x+");
    let state = settle(&handle, &mut time_ms).await;
    let after = tcp_mm(&state);
    assert_close(
        &after,
        &[before[0] + 10.0, before[1], before[2]],
        1e-6,
        "TCP after x+ 10 mm",
    );
    assert_eq!(get(&state, "mode").as_string().as_deref(), Some("xyz"));
    let correction = get(&state, "correction");
    assert!(
        correction.is_object(),
        "an XYZ jog reports its Δ correction"
    );
    let delta_deg = get(&correction, "delta_deg").as_f64().expect("delta_deg");
    assert!(
        delta_deg.abs() > 1e-3,
        "with θ1 = 10° an x jog needs a Δ: {delta_deg}"
    );
    let label = numbers(
        &get(&get(&state, "overlay"), "delta_label_px"),
        "overlay.delta_label_px",
    );
    assert!(label.iter().all(|v| v.is_finite()), "Δ label at {label:?}");
    // state().ik is the core's IkReport: the task's kind name, settled solutions, the projection.
    let ik = get(&state, "ik");
    for field in [
        "kind",
        "kind_task",
        "solutions_deg",
        "within_limits",
        "settled",
        "branches",
        "elbows",
        "violations",
        "reason",
        "projection",
    ] {
        assert!(
            js_sys::Reflect::has(&ik, &field.into()).unwrap_or(false),
            "state().ik lacks {field}"
        );
    }
    assert_eq!(
        get(&ik, "kind_task").as_string().as_deref(),
        Some("EINE_LOESUNG")
    );
    let solution_count = js_sys::Array::from(&get(&ik, "solutions_deg")).length();
    assert_eq!(
        js_sys::Array::from(&get(&ik, "settled")).length(),
        solution_count,
        "settled per solution"
    );
    let projection = get(&ik, "projection");
    for field in [
        "orthonormality_deviation",
        "degeneracy_angle_deg",
        "position_change_mm",
        "reach_gap_mm",
        "reduced",
    ] {
        assert!(
            js_sys::Reflect::has(&projection, &field.into()).unwrap_or(false),
            "state().ik.projection lacks {field}"
        );
    }

    // A refused jog sets `error` and leaves the joints alone.
    assert_ok(handle.set_mode(JsValue::from_str("joint")), "setMode joint");
    assert_ok(handle.set_step(JsValue::from_f64(100.0)), "setStep 100");
    let here = joints_deg(&handle.state());
    let refusal = assert_refused(
        handle.jog(JsValue::from_str("j3+")),
        "jog j3+ by 100° (θ3 max 0°)",
    );
    let state = handle.state();
    assert_eq!(
        get(&state, "error").as_string().as_deref(),
        Some(refusal.as_str())
    );
    assert_eq!(joints_deg(&state), here);
    assert!(!flag(&state, "moving"));
    for _ in 0..5 {
        time_ms += FRAME_MS;
        assert_ok(handle.frame(JsValue::from(time_ms)), "frame");
    }
    assert_eq!(
        joints_deg(&handle.state()),
        here,
        "a refused jog never moves"
    );
    // Inputs the adapter refuses before the core: same contract.
    let refusal = assert_refused(handle.jog(JsValue::from_str("q7+")), "jog q7+");
    assert_eq!(
        get(&handle.state(), "error").as_string().as_deref(),
        Some(refusal.as_str())
    );
    assert_refused(handle.jog(JsValue::from_f64(3.0)), "jog(3)");
    assert_refused(handle.set_mode(JsValue::from_str("warp")), "setMode warp");
    assert_refused(handle.set_step(JsValue::from_str("ten")), "setStep('ten')");
    assert_refused(handle.set_override(JsValue::from_f64(0.0)), "setOverride 0");
    assert_refused(handle.set_view(JsValue::from_str("under")), "setView under");
    let short = js_sys::Array::of3(&1.0.into(), &2.0.into(), &3.0.into());
    assert_refused(handle.move_to_joints(short.into()), "moveToJoints of 3");
    assert_ok(handle.clear_message(), "clearMessage");
    assert!(get(&handle.state(), "error").is_null());
    assert_eq!(joints_deg(&handle.state()), here);

    // Store, move away, go back, delete.
    assert_ok(handle.store(JsValue::from_str("p1")), "store p1");
    let positions = js_sys::Array::from(&get(&handle.state(), "positions"));
    let stored = positions
        .iter()
        .find(|p| get(p, "name").as_string().as_deref() == Some("p1"))
        .expect("p1 stored");
    let stored_deg = numbers(&get(&stored, "joints_deg"), "p1");
    assert_eq!(stored_deg, here);
    assert_ok(handle.set_step(JsValue::from_f64(30.0)), "setStep 30");
    assert_ok(handle.jog(JsValue::from_str("j1-")), "jog j1-");
    let moved = settle(&handle, &mut time_ms).await;
    assert!((joints_deg(&moved)[0] - (here[0] - 30.0)).abs() < DEG_TOL);
    assert_ok(handle.go_to(JsValue::from_str("p1")), "goTo p1");
    assert!(flag(&handle.state(), "moving"));
    let back = settle(&handle, &mut time_ms).await;
    assert_eq!(
        joints_deg(&back),
        stored_deg,
        "goTo ends exactly on the stored position"
    );
    assert_ok(handle.delete(JsValue::from_str("p1")), "delete p1");
    assert_refused(
        handle.go_to(JsValue::from_str("p1")),
        "goTo a deleted position",
    );
    assert_refused(handle.delete(JsValue::from_str("p1")), "delete twice");

    // Emergency stop halts mid-move.
    assert_ok(handle.home(), "home");
    for _ in 0..6 {
        time_ms += FRAME_MS;
        assert_ok(handle.frame(JsValue::from(time_ms)), "frame");
    }
    assert!(flag(&handle.state(), "moving"));
    assert_ok(handle.stop(), "stop");
    let stopped = handle.state();
    assert!(!flag(&stopped, "moving"));
    assert!(
        get(&stopped, "message").as_string().is_some(),
        "the stop is reported"
    );
    let halted = joints_deg(&stopped);
    for _ in 0..10 {
        time_ms += FRAME_MS;
        assert_ok(handle.frame(JsValue::from(time_ms)), "frame");
    }
    assert_eq!(
        joints_deg(&handle.state()),
        halted,
        "nothing moves after the stop"
    );
    let home = [0.0, 60.0, -60.0, -60.0, 0.0];
    assert!(
        halted.iter().zip(home).any(|(a, b)| (a - b).abs() > 1e-3),
        "halted before reaching home"
    );

    // Hold-to-jog brakes after the release (within every joint's acceleration limit), then rests.
    assert_ok(handle.hold_start(JsValue::from_str("z+")), "holdStart z+");
    assert!(flag(&handle.state(), "holding"));
    for _ in 0..20 {
        time_ms += FRAME_MS;
        assert_ok(handle.frame(JsValue::from(time_ms)), "frame");
    }
    assert_ok(handle.hold_stop(), "holdStop");
    let released = joints_deg(&handle.state());
    assert!(
        flag(&handle.state(), "moving"),
        "the arm brakes after the release, it does not stop dead"
    );
    time_ms += FRAME_MS;
    assert_ok(handle.frame(JsValue::from(time_ms)), "frame");
    assert_ne!(
        joints_deg(&handle.state()),
        released,
        "still moving one frame after the release (braking)"
    );
    let braked = settle(&handle, &mut time_ms).await;
    assert!(
        !flag(&braked, "holding"),
        "the hold ends once the arm has braked"
    );
    for _ in 0..5 {
        time_ms += FRAME_MS;
        assert_ok(handle.frame(JsValue::from(time_ms)), "frame");
    }
    assert_eq!(
        joints_deg(&handle.state()),
        joints_deg(&braked),
        "at rest after braking"
    );

    // Storing needs the arm at rest; "home" is the configured home: not stored over or deleted,
    // but restoring it as configured (the page's saved positions) is accepted.
    assert_ok(handle.jog(JsValue::from_str("j1+")), "jog j1+");
    assert!(flag(&handle.state(), "moving"));
    assert_refused(
        handle.store(JsValue::from_str("mid")),
        "store during a move",
    );
    assert!(
        !js_sys::Array::from(&get(&handle.state(), "positions"))
            .iter()
            .any(|p| get(&p, "name").as_string().as_deref() == Some("mid")),
        "nothing stored during the move"
    );
    settle(&handle, &mut time_ms).await;
    assert_refused(handle.store(JsValue::from_str("home")), "store over home");
    assert_refused(handle.delete(JsValue::from_str("home")), "delete home");
    let home_array = || {
        let array = js_sys::Array::new();
        for v in [0.0, 60.0, -60.0, -60.0, 0.0] {
            array.push(&v.into());
        }
        array
    };
    assert_ok(
        handle.define_position(JsValue::from_str("home"), home_array().into()),
        "definePosition home as configured",
    );
    let other = home_array();
    other.set(0, 10.0.into());
    assert_refused(
        handle.define_position(JsValue::from_str("home"), other.into()),
        "definePosition home elsewhere",
    );
    assert_ok(handle.clear_message(), "clearMessage");

    // Typed joints, language, view controls.
    let joints_array = js_sys::Array::new();
    for v in home {
        joints_array.push(&v.into());
    }
    assert_ok(
        handle.move_to_joints(joints_array.into()),
        "moveToJoints home",
    );
    let state = settle(&handle, &mut time_ms).await;
    assert_close(&joints_deg(&state), &home, DEG_TOL, "moveToJoints home");
    assert_ok(
        handle.set_language(JsValue::from_str("de")),
        "setLanguage de",
    );
    let german = assert_refused(handle.jog(JsValue::from_str("j9+")), "jog j9+");
    assert!(german.contains("unbekannte"), "German message: {german}");
    // The adapter's own messages name things in German (no English identifiers in German text).
    let short = js_sys::Array::of3(&1.0.into(), &2.0.into(), &3.0.into());
    for (message, german_word) in [
        (
            assert_refused(
                handle.set_step(JsValue::from_str("zehn")),
                "setStep('zehn')",
            ),
            "Schrittweite",
        ),
        (
            assert_refused(
                handle.set_tool(JsValue::from_str("lang")),
                "setTool('lang')",
            ),
            "Werkzeuglänge",
        ),
        (
            assert_refused(handle.set_override(JsValue::UNDEFINED), "setOverride()"),
            "Geschwindigkeit",
        ),
        (
            assert_refused(handle.move_to_joints(short.into()), "moveToJoints of 3"),
            "Zielstellung",
        ),
        (
            assert_refused(handle.store(JsValue::from_f64(3.0)), "store(3)"),
            "Positionsname",
        ),
    ] {
        assert!(
            message.starts_with("Abgelehnt") && message.contains(german_word),
            "German message: {message}"
        );
        for english in [
            "step",
            "tool length",
            "override ",
            "moveToJoints",
            "definePosition",
            "must be",
            "got",
        ] {
            assert!(
                !message.contains(english),
                "English {english:?} in the German message {message:?}"
            );
        }
    }
    assert_ok(
        handle.set_language(JsValue::from_str("en")),
        "setLanguage en",
    );
    for view in ["top", "front", "side", "perspective"] {
        assert_ok(handle.set_view(JsValue::from_str(view)), view);
        assert_ok(handle.frame(JsValue::from(time_ms)), "frame");
    }
    assert_ok(
        handle.orbit(JsValue::from(40.0), JsValue::from(-10.0)),
        "orbit",
    );
    assert_ok(handle.zoom(JsValue::from(1.5)), "zoom");
    assert_ok(handle.pan(JsValue::from(12.0), JsValue::from(5.0)), "pan");
    assert_ok(
        handle.resize(JsValue::from(320.0), JsValue::from(200.0)),
        "resize",
    );
    assert_ok(
        handle.resize(JsValue::from(f64::NAN), JsValue::from(-5.0)),
        "resize to garbage clamps to 1×1",
    );
    assert_ok(
        handle.resize(
            JsValue::from(f64::from(CANVAS_PX.0)),
            JsValue::from(f64::from(CANVAS_PX.1)),
        ),
        "resize back",
    );
    assert_ok(
        handle.frame(JsValue::from(time_ms + FRAME_MS)),
        "frame after resizes",
    );

    let stats = handle.frame_stats();
    let frames = get(&stats, "frames").as_f64().expect("frames");
    let (median, p99, max) = (
        get(&stats, "median_ms").as_f64().expect("median_ms"),
        get(&stats, "p99_ms").as_f64().expect("p99_ms"),
        get(&stats, "max_ms").as_f64().expect("max_ms"),
    );
    assert!(
        frames > 100.0 && median >= 0.0 && median <= p99 && p99 <= max,
        "frameStats {stats:?}"
    );
    assert_eq!(
        handle.gpu_error_count(),
        0,
        "wgpu reported errors (see the console)"
    );
    assert!(!handle.has_panicked());
}

#[wasm_bindgen_test]
async fn handle_lifecycle_on_webgpu() {
    lifecycle(wgpu::Backends::BROWSER_WEBGPU, WebBackend::WebGpu).await;
}

#[cfg(feature = "webgl")]
#[wasm_bindgen_test]
async fn handle_lifecycle_on_webgl2() {
    lifecycle(wgpu::Backends::GL, WebBackend::WebGl2).await;
}

#[wasm_bindgen_test]
async fn default_create_picks_webgpu_when_the_browser_has_it() {
    let handle = match TeachboxHandle::create(canvas(CANVAS_PX).into()).await {
        Ok(handle) => handle,
        Err(error) => panic!("Teachbox.create failed: {error:?}"),
    };
    assert_eq!(handle.backend(), "webgpu");
    let not_a_canvas = TeachboxHandle::create(JsValue::from_str("canvas")).await;
    assert!(not_a_canvas.is_err_and(|e| {
        e.as_string()
            .is_some_and(|s| s.contains("HTMLCanvasElement"))
    }));
}

/// Real `requestAnimationFrame` frames with the heaviest scene the pendant makes (a hold-to-jog
/// with its growing path, then a move with ghost, path and Δ overlay); logs and bounds the CPU
/// time per `frame()`.
async fn frame_budget(backends: wgpu::Backends, expected: WebBackend) {
    let handle = handle(backends).await;
    assert_eq!(handle.backend(), expected.name());
    assert_ok(handle.hold_start(JsValue::from_str("y+")), "holdStart y+");
    for _ in 0..120 {
        let t = animation_frame().await;
        assert_ok(handle.frame(JsValue::from(t)), "frame");
    }
    assert_ok(handle.hold_stop(), "holdStop");
    assert_ok(handle.set_step(JsValue::from_f64(50.0)), "setStep 50");
    assert_ok(handle.jog(JsValue::from_str("x-")), "jog x-");
    for _ in 0..120 {
        let t = animation_frame().await;
        assert_ok(handle.frame(JsValue::from(t)), "frame");
    }
    let stats = handle.stats().expect("stats");
    console_log!(
        "frame CPU time on {}: median {:.3} ms, p99 {:.3} ms, max {:.3} ms over {} frames ({} skipped)",
        expected.name(),
        stats.median_ms,
        stats.p99_ms,
        stats.max_ms,
        stats.frames,
        handle.skipped_frames()
    );
    assert_eq!(stats.frames, 240);
    assert!(
        handle.skipped_frames() < 24,
        "{} of 240 frames skipped",
        handle.skipped_frames()
    );
    assert!(
        stats.median_ms < CPU_BUDGET_MS * BUDGET_SLACK,
        "median frame CPU time {:.3} ms on {}",
        stats.median_ms,
        expected.name()
    );
    assert_eq!(
        handle.gpu_error_count(),
        0,
        "wgpu reported errors (see the console)"
    );
}

#[wasm_bindgen_test]
async fn frame_cpu_time_on_webgpu() {
    frame_budget(wgpu::Backends::BROWSER_WEBGPU, WebBackend::WebGpu).await;
}

#[cfg(feature = "webgl")]
#[wasm_bindgen_test]
async fn frame_cpu_time_on_webgl2() {
    frame_budget(wgpu::Backends::GL, WebBackend::WebGl2).await;
}

/// A destroyed device is noticed by `frame()` and re-created; the teachbox runs on meanwhile.
async fn recovery(backends: wgpu::Backends, expected: WebBackend) {
    let handle = handle(backends).await;
    let mut time_ms = 0.0;
    assert_ok(handle.frame(JsValue::from(time_ms)), "frame");
    assert_ok(handle.jog(JsValue::from_str("j1+")), "jog j1+");
    assert_ok(handle.lose_device_for_test(), "loseDeviceForTest");
    for _ in 0..600 {
        time_ms += FRAME_MS;
        assert_ok(
            handle.frame(JsValue::from(time_ms)),
            "frame while recovering",
        );
        if handle.recoveries() == 1 && handle.has_gpu() {
            break;
        }
        sleep_ms(5).await;
    }
    assert_eq!(
        handle.recoveries(),
        1,
        "{}: the GPU was not re-created",
        expected.name()
    );
    assert!(handle.has_gpu());
    let state = settle(&handle, &mut time_ms).await;
    assert!(
        (joints_deg(&state)[0] - 10.0).abs() < DEG_TOL,
        "the jog finished during the recovery"
    );
    assert_eq!(
        handle.gpu_error_count(),
        0,
        "the new device reported errors"
    );
    assert!(!handle.has_panicked());
}

#[wasm_bindgen_test]
async fn lost_device_recovers_on_webgpu() {
    recovery(wgpu::Backends::BROWSER_WEBGPU, WebBackend::WebGpu).await;
}

#[cfg(feature = "webgl")]
#[wasm_bindgen_test]
async fn lost_device_recovers_on_webgl2() {
    recovery(wgpu::Backends::GL, WebBackend::WebGl2).await;
}

// ---------------------------------------------------------------------------------------------
// Offscreen renders read back through wgpu

const RENDER_PX: (u32, u32) = pixels::RENDER_PX;
const HOME_DEG: [f64; 5] = [0.0, 60.0, -60.0, -60.0, 0.0];

async fn gpu(backends: wgpu::Backends, expected: WebBackend) -> GpuContext {
    // The GL backend finds its adapter only through a canvas surface.
    let gpu = match GpuContext::on_canvas(&canvas(RENDER_PX), backends).await {
        Ok(gpu) => gpu,
        Err(error) => panic!("no {expected:?} GPU: {error}"),
    };
    assert_eq!(gpu.backend, expected);
    gpu
}

fn scene(deg: [f64; 5]) -> SceneInput {
    SceneInput::new(Geometry::default(), Joints::from_deg(deg).expect("finite"))
}

/// Renders offscreen through `render::render_offscreen_rgba` (texture → mapped buffer).
async fn render(gpu: &GpuContext, deg: [f64; 5], camera: &OrbitCamera) -> Vec<u8> {
    let rgba = match render_offscreen_rgba(&gpu.device, &gpu.queue, RENDER_PX, &scene(deg), camera)
        .await
    {
        Ok(rgba) => rgba,
        Err(error) => panic!("offscreen render on {:?} failed: {error}", gpu.backend),
    };
    assert_eq!(rgba.len(), (RENDER_PX.0 * RENDER_PX.1 * 4) as usize);
    assert_eq!(
        gpu.error_count.load(Ordering::SeqCst),
        0,
        "wgpu errors on {:?}",
        gpu.backend
    );
    rgba
}

#[track_caller]
fn assert_body_near(rgba: &[u8], camera: &OrbitCamera, point_mm: DVec3, what: &str) {
    let at = camera
        .project_to_px(point_mm, RENDER_PX)
        .unwrap_or_else(|| panic!("{what} is behind the camera"));
    let pixels = window(rgba, at, 3);
    assert!(
        pixels.iter().any(|&p| is_body(p)),
        "{what}: no body-coloured pixel near {at} (found {:?})",
        &pixels[..pixels.len().min(8)]
    );
}

/// Checks a blank or misplaced robot cannot pass.
#[track_caller]
fn assert_robot_drawn(rgba: &[u8], deg: [f64; 5], camera: &OrbitCamera, backend: WebBackend) {
    let background = fraction(rgba, is_background);
    assert!(
        background > 0.05,
        "{backend:?}: hardly any background ({:.1} %)",
        background * 100.0
    );
    assert!(
        background < 0.85,
        "{backend:?}: {:.1} % of the frame is background",
        background * 100.0
    );
    let geometry = Geometry::default();
    let frames = link_frames(&geometry, &Joints::from_deg(deg).expect("finite"));
    let upper_arm =
        frames
            .shoulder
            .transform_point3(DVec3::new(0.5 * geometry.upper_arm_mm, 0.0, 0.0));
    let forearm = frames
        .elbow
        .transform_point3(DVec3::new(0.5 * geometry.forearm_mm, 0.0, 0.0));
    assert_body_near(rgba, camera, upper_arm, "upper arm");
    assert_body_near(rgba, camera, forearm, "forearm");
    let elbow_px = camera
        .project_to_px(frames.elbow.translation, RENDER_PX)
        .expect("elbow visible");
    let at_elbow = window(rgba, elbow_px, 3)
        .into_iter()
        .filter(|&p| !is_background(p))
        .count();
    assert!(
        at_elbow > 20,
        "{backend:?}: nothing drawn at the elbow ({elbow_px})"
    );
    let tcp_px = camera
        .project_to_px(frames.tool.translation, RENDER_PX)
        .expect("TCP visible");
    let at_tcp = window(rgba, tcp_px, 3)
        .into_iter()
        .filter(|&p| !is_background(p))
        .count();
    assert!(
        at_tcp > 10,
        "{backend:?}: nothing drawn at the TCP ({tcp_px})"
    );
}

fn changed_fraction(a: &[u8], b: &[u8], threshold: u8) -> f64 {
    let changed = a
        .chunks_exact(4)
        .zip(b.chunks_exact(4))
        .filter(|(p, q)| (0..3).any(|i| p[i].abs_diff(q[i]) > threshold))
        .count();
    changed as f64 / (a.len() / 4) as f64
}

fn mean_abs_diff(a: &[u8], b: &[u8]) -> f64 {
    let sum: u64 = a
        .iter()
        .zip(b)
        .map(|(x, y)| u64::from(x.abs_diff(*y)))
        .sum();
    sum as f64 / a.len() as f64
}

async fn offscreen(backends: wgpu::Backends, expected: WebBackend) -> Vec<u8> {
    let gpu = gpu(backends, expected).await;
    let camera = OrbitCamera::default();
    let home = render(&gpu, HOME_DEG, &camera).await;
    assert_robot_drawn(&home, HOME_DEG, &camera, expected);
    let turned_deg = [90.0, 60.0, -60.0, -60.0, 0.0];
    let turned = render(&gpu, turned_deg, &camera).await;
    assert_robot_drawn(&turned, turned_deg, &camera, expected);
    let changed = changed_fraction(&home, &turned, 24);
    assert!(
        changed > 0.02,
        "{expected:?}: turning θ1 by 90° changed only {:.2} % of the pixels",
        changed * 100.0
    );
    // The same pose renders the same (deterministic readback).
    let again = render(&gpu, HOME_DEG, &camera).await;
    assert!(
        mean_abs_diff(&home, &again) < 0.5,
        "{expected:?}: two renders of one pose differ"
    );
    assert_eq!(
        gpu.error_count.load(Ordering::SeqCst),
        0,
        "wgpu errors on {expected:?}"
    );
    home
}

#[wasm_bindgen_test]
async fn offscreen_render_on_webgpu() {
    offscreen(wgpu::Backends::BROWSER_WEBGPU, WebBackend::WebGpu).await;
}

#[cfg(feature = "webgl")]
#[wasm_bindgen_test]
async fn offscreen_render_on_webgl2() {
    offscreen(wgpu::Backends::GL, WebBackend::WebGl2).await;
}

/// Colours look the same on both backends: one pose, both APIs, a small mean difference.
#[cfg(feature = "webgl")]
#[wasm_bindgen_test]
async fn webgpu_and_webgl2_render_alike() {
    let webgpu = offscreen(wgpu::Backends::BROWSER_WEBGPU, WebBackend::WebGpu).await;
    let webgl = offscreen(wgpu::Backends::GL, WebBackend::WebGl2).await;
    let mean = mean_abs_diff(&webgpu, &webgl);
    let outliers = changed_fraction(&webgpu, &webgl, 32);
    console_log!(
        "WebGPU vs WebGL2 offscreen: mean |Δ| {mean:.3} per channel, {:.3} % pixels off by > 32",
        outliers * 100.0
    );
    assert!(
        mean < 2.0,
        "WebGPU and WebGL2 frames differ by {mean:.2} per channel on average"
    );
    assert!(
        outliers < 0.01,
        "{:.2} % of the pixels differ by more than 32",
        outliers * 100.0
    );
}
