//! The browser adapter (crate `rm501-web`, wasm32 only; on other targets the crate is empty):
//! the one `#[wasm_bindgen]` handle the page talks to, JS name `Teachbox`.
//!
//! Data flow: page event → intent method → [`Command`] → [`Teachbox`] → [`Snapshot`] (one per
//! frame) → [`rm501_render::scene_input`] → [`rm501_render::Renderer`] → canvas. By concern:
//! this file is the handle (intent methods, `state()`), [`view`] the GPU view on the canvas and
//! its recovery ([`gpu`] device and surface, [`context_loss`] WebGL2 events), [`camera`] input →
//! orbit camera, [`stats`] the per-frame CPU times. The handle never reaches into the core's
//! insides, it only sends commands and reads snapshots. Intent methods never throw for bad input: they return `null` or the error message
//! (which `state().error` shows too) and leave the robot where it was.
//!
//! A lost device is noticed in `frame()`; the GPU is then re-created asynchronously on the same
//! canvas and backend while the teachbox keeps running. After a Rust panic every method is a no-op
//! that returns an error string (`hasPanicked()` tells).

#![cfg(target_arch = "wasm32")]

mod camera;
mod context_loss;
mod gpu;
mod recovery;
mod stats;
mod view;

pub use camera::{CameraInput, ORBIT_RAD_PER_CANVAS_HEIGHT};
pub use gpu::{GpuContext, GpuError, SurfaceSetup, WebBackend, clamp_size};
pub use recovery::{RECOVERY_ATTEMPTS_MAX, RECOVERY_RETRY_MS, UNSTABLE_VIEW_MS};
pub use stats::{FRAME_HISTORY, FrameStats, FrameStatsSet, FrameTimes};
pub use view::{GpuView, View};

use rm501_render::{BASE_AXIS_TIPS_MM, ViewPreset, correction_overlay, scene_input};
use rm501_teachbox::correction::CorrectionPolicy;
use rm501_teachbox::document::Document;
use rm501_teachbox::kinematics::JOINT_COUNT;
use rm501_teachbox::movemaster::StoredPosition;
use rm501_teachbox::movemaster::{Gripper, MAX_POSITION, MIN_POSITION};
use rm501_teachbox::page::{
    FrameState, MIN_TIME_SCALE, Overlay, PageConfig, PageState, ProgramErrorReport, SituationInfo,
    View as ViewName,
};
use rm501_teachbox::program::{Program, parse_line};
use rm501_teachbox::refusal::{Choice, JointAnglesFor, Lang, Quantity, Refusal, TextFor};
use rm501_teachbox::situations::SituationName;
use rm501_teachbox::teachbox::{Command, JogKey, Mode, Snapshot, Teachbox, UiParts};
use std::cell::RefCell;
use std::rc::Rc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;
use web_sys::HtmlCanvasElement;

/// A gap between two frames longer than this, seconds, is a pause, not a slow frame: the tab was
/// hidden (browsers stop `requestAnimationFrame`; the page also calls `pauseClock()` then) or the
/// machine slept. The arm then resumes where the core has it, with no catch-up burst: the gap
/// advances nothing. Any shorter gap is advanced in full — slow frames (a busy page, a software
/// GPU at 1 frame/s) still move the arm in real time: the core steps a move analytically and a
/// hold in control periods, so one long step is many small ones.
pub const RESUME_GAP_SECS: f64 = 2.0;

/// How far a frame's timestamp and `performance.now()` may be apart and still be one time base,
/// milliseconds (a `requestAnimationFrame` timestamp is at most a frame old).
const NOW_BASE_MS: f64 = 10_000.0;

/// Set by the panic hook; checked first by every method.
static PANICKED: AtomicBool = AtomicBool::new(false);
/// The first panic's message, for the error every method then returns.
static PANIC_MESSAGE: Mutex<Option<String>> = Mutex::new(None);

/// Chains a hook in front of the present one (in the page: std's; in tests: the harness'),
/// once. After a caught panic (a test failure) std refuses to change hooks, so none is installed.
fn install_panic_hook() {
    static INSTALLED: AtomicBool = AtomicBool::new(false);
    if std::thread::panicking() || INSTALLED.swap(true, Ordering::SeqCst) {
        return;
    }
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        PANICKED.store(true, Ordering::SeqCst);
        if let Ok(mut message) = PANIC_MESSAGE.try_lock() {
            message.get_or_insert_with(|| info.to_string());
        }
        console_error_panic_hook::hook(info);
        previous(info);
    }));
}

fn panicked_error() -> JsValue {
    let cause = PANIC_MESSAGE
        .try_lock()
        .ok()
        .and_then(|m| m.clone())
        .unwrap_or_else(|| "see the console".into());
    JsValue::from_str(&format!(
        "the teachbox crashed (Rust panic: {cause}): reload the page"
    ))
}

// ---------------------------------------------------------------------------------------------
// The handle

/// The handle's state, one field per concern.
struct Inner {
    /// The canvas, the GPU view on it and its recovery.
    gpu: GpuView,
    teachbox: Teachbox,
    /// The snapshot of the last `frame()` (or `state()`), dropped by every command: one
    /// snapshot per frame however often the page reads `state()`.
    snapshot: Option<Snapshot>,
    /// An error the adapter found before the core saw the input (unknown key, bad array, …).
    adapter_error: Option<String>,
    camera: CameraInput,
    clock: Clock,
    stats: FrameStatsSet,
    /// Slow motion: simulated seconds per real second (`setTimeScale`).
    time_scale: f64,
    /// Where the last frame drew the top-view inset (canvas pixels), for `overlay.inset_px`.
    inset_px: Option<[f64; 4]>,
    /// The base's +x and +y in that inset (screen unit vectors), for `overlay.inset_axes`.
    inset_axes: Option<[[f64; 2]; 2]>,
    /// What the last `frameState()` sent of the large parts (kept to tell a change by
    /// `Arc::ptr_eq`: holding them, no later list can reuse their address).
    sent: SentParts,
}

/// The large parts of the state as the last `frameState()` sent them.
#[derive(Default)]
struct SentParts {
    positions: Option<Arc<Vec<StoredPosition>>>,
    program: Option<Arc<Program>>,
}

/// `performance.now()` and the time of the last frame.
struct Clock {
    performance: Option<web_sys::Performance>,
    last_time_ms: Option<f64>,
    /// `pause()` was called since the last frame.
    paused: bool,
}

impl Clock {
    fn now_ms(&self) -> f64 {
        self.performance
            .as_ref()
            .map_or(0.0, web_sys::Performance::now)
    }

    /// The time step to `time_ms` (a `requestAnimationFrame` timestamp); 0 on the first call,
    /// after [`Clock::pause`] and after a gap over [`RESUME_GAP_SECS`] (a hidden tab shown again).
    /// `now_ms` is the time the call runs: the first frame after a pause counts from it, not
    /// from its own timestamp (a frame begun while the page was stalled carries a stale one).
    fn advance(&mut self, time_ms: f64, now_ms: f64) -> f64 {
        if !time_ms.is_finite() {
            return 0.0;
        }
        let Some(last) = self.last_time_ms else {
            // After a pause the first frame counts from the time it runs, when that is in the
            // timestamps' time base (a frame begun before the page stalled carries a stale one).
            let same_base = now_ms.is_finite() && (now_ms - time_ms).abs() < NOW_BASE_MS;
            self.last_time_ms = Some(if self.paused && same_base {
                time_ms.max(now_ms)
            } else {
                time_ms
            });
            self.paused = false;
            return 0.0;
        };
        self.last_time_ms = Some(time_ms.max(last));
        let gap_secs = (time_ms - last) / 1000.0;
        if gap_secs > RESUME_GAP_SECS {
            0.0
        } else {
            gap_secs.max(0.0)
        }
    }

    /// The next frame advances nothing (the page is hidden or frozen).
    fn pause(&mut self) {
        self.last_time_ms = None;
        self.paused = true;
    }
}

impl Inner {
    /// The present snapshot (built at most once between two commands or frames).
    fn snapshot(&mut self) -> &Snapshot {
        let teachbox = &self.teachbox;
        self.snapshot.get_or_insert_with(|| teachbox.snapshot())
    }

    /// The language of messages: the teachbox's.
    fn lang(&self) -> Lang {
        self.teachbox.lang()
    }

    /// Sends a command to the core: `null` or the refusal in the current language.
    fn command(&mut self, command: Command) -> JsValue {
        self.adapter_error = None;
        let result = self.teachbox.handle(command);
        self.snapshot = None;
        match result {
            Ok(()) => JsValue::NULL,
            Err(refusal) => {
                let lang = self.lang();
                JsValue::from_str(&refusal.message(lang))
            }
        }
    }

    /// An input the adapter itself refuses (before the core saw it): kept for `state().error`,
    /// returned as the message, worded by the core's catalogue.
    fn refuse(&mut self, refusal: Refusal) -> JsValue {
        let message = refusal.message(self.lang());
        self.adapter_error = Some(message.clone());
        JsValue::from_str(&message)
    }

    /// Advances the teachbox and draws; returns whether a GPU re-creation should start now.
    fn frame(&mut self, time_ms: f64) -> bool {
        let start_ms = self.clock.now_ms();
        let dt_secs = self.clock.advance(time_ms, start_ms);
        self.teachbox.step(dt_secs * self.time_scale);
        self.snapshot = None;
        let scene = scene_input(self.snapshot());
        let (width_px, height_px) = self.gpu.size_px();
        let aspect = width_px as f32 / height_px.max(1) as f32;
        self.camera
            .keep_in_view(&camera::arm_points(&scene), aspect);
        let inset = self.gpu.inset_view(&scene, self.camera.camera());
        self.inset_px = inset.map(|view| view.rect_px.map(f64::from));
        self.inset_axes = inset
            .and_then(|view| view.axes_on_screen())
            .map(|axes| axes.map(|v| v.map(f64::from)));
        let updated_ms = self.clock.now_ms();
        self.stats.update.push(updated_ms - start_ms);
        let outcome = self.gpu.frame(&scene, self.camera.camera(), start_ms);
        if !outcome.drawn && !outcome.unchanged {
            self.stats.skipped_frames += 1;
        }
        if outcome.had_view {
            self.stats.draw.push(self.clock.now_ms() - updated_ms);
        }
        self.stats.total.push(self.clock.now_ms() - start_ms);
        outcome.start_recovery
    }

    /// `state()`: the whole [`PageState`], serialised once.
    fn state(&mut self) -> Result<JsValue, String> {
        let start_ms = self.clock.now_ms();
        let state = self.page_state(UiParts::ALL);
        let result = to_js(&state);
        self.stats.state.push(self.clock.now_ms() - start_ms);
        result
    }

    /// `frameState()`: the [`PageState`] with the positions and the program lines only when
    /// they changed since the last call ([`FrameState`]).
    fn frame_state(&mut self) -> Result<JsValue, String> {
        let start_ms = self.clock.now_ms();
        let snapshot = self.snapshot();
        let positions = snapshot.positions.clone();
        let program = snapshot.program.program.clone();
        let parts = UiParts {
            positions: !self
                .sent
                .positions
                .as_ref()
                .is_some_and(|sent| Arc::ptr_eq(sent, &positions)),
            program_lines: !self
                .sent
                .program
                .as_ref()
                .is_some_and(|sent| Arc::ptr_eq(sent, &program)),
        };
        let page = self.page_state(parts);
        self.sent = SentParts {
            positions: Some(positions),
            program: Some(program),
        };
        let result = to_js(&FrameState {
            page,
            positions_changed: parts.positions,
            program_changed: parts.program_lines,
        });
        self.stats.state.push(self.clock.now_ms() - start_ms);
        result
    }

    /// The snapshot's [`UiState`](rm501_teachbox::teachbox::UiState) (with `parts`) plus the
    /// adapter's error, the backend and the overlay positions.
    fn page_state(&mut self, parts: UiParts) -> PageState {
        let size_px = self.gpu.size_px();
        let backend = self.gpu.backend().page();
        let adapter_error = self.adapter_error.clone();
        let (inset_px, inset_axes) = (self.inset_px, self.inset_axes);
        let snapshot = self.snapshot();
        let mut ui = snapshot.ui_state_with(parts);
        let delta_label_mm = correction_overlay(snapshot).map(|o| o.delta_label_mm());
        let tcp_mm = snapshot.base_from_tool.translation;
        if let Some(error) = adapter_error {
            ui.error = Some(error.clone());
            ui.message = Some(error);
        }
        let overlay = Overlay {
            delta_label_px: delta_label_mm.and_then(|mm| self.camera.project_px(mm, size_px)),
            tcp_px: self.camera.project_px(tcp_mm, size_px),
            inset_px,
            inset_axes,
            base_axes_px: BASE_AXIS_TIPS_MM.map(|tip| {
                self.camera
                    .project_px(glam::Vec3::from(tip).as_dvec3(), size_px)
            }),
        };
        PageState {
            ui,
            time_scale: self.time_scale,
            backend,
            view_lost: self.gpu.is_lost(),
            view_gave_up: self.gpu.gave_up(),
            overlay,
        }
    }
}

/// A value of the page edge as a plain JS object (serde_json once, then `JSON.parse`).
fn to_js<T: serde::Serialize>(value: &T) -> Result<JsValue, String> {
    let text = serde_json::to_string(value).map_err(|e| e.to_string())?;
    js_sys::JSON::parse(&text).map_err(|e| format!("{e:?}"))
}

/// The answer of the program checks (`checkLine`, `lineError`, `programErrors`) to an argument
/// that is no text: the refusal's sentence.
fn not_program_text(value: &JsValue, lang: Lang) -> JsValue {
    JsValue::from_str(
        &Refusal::NotText {
            what: TextFor::Program,
            given: describe(value),
        }
        .message(lang),
    )
}

/// The page's handle on the teachbox and its 3D view (JS name `Teachbox`).
#[wasm_bindgen(js_name = Teachbox)]
pub struct TeachboxHandle {
    inner: Rc<RefCell<Inner>>,
    backend: WebBackend,
}

/// Runs `body` on the handle's state unless the module panicked or the state is in use.
fn with_inner(inner: &Rc<RefCell<Inner>>, body: impl FnOnce(&mut Inner) -> JsValue) -> JsValue {
    if PANICKED.load(Ordering::SeqCst) {
        return panicked_error();
    }
    match inner.try_borrow_mut() {
        Ok(mut inner) => body(&mut inner),
        Err(_) => JsValue::from_str("the teachbox is busy (re-entrant call): try again"),
    }
}

fn string_arg(value: &JsValue) -> Option<String> {
    value.as_string()
}

fn number_arg(value: &JsValue) -> Option<f64> {
    value.as_f64()
}

/// Most entries of an array a message shows (then "… N entries").
const MAX_ECHO_ENTRIES: u32 = 6;

/// A JS value for a message, as JS would write it: `"text"`, `12`, `undefined`, `null`, `[1,2]` —
/// cut to a short excerpt (a 10⁷-entry array, a megabyte of text), and never throwing: an
/// entry whose getter throws, a proxy, a cycle or a BigInt is described by its type.
fn describe(value: &JsValue) -> String {
    if let Some(text) = value.as_string() {
        return format!("\"{}\"", short(&text));
    }
    if let Some(number) = value.as_f64() {
        return format!("{number}");
    }
    if value.is_undefined() {
        return "undefined".into();
    }
    if js_sys::Array::is_array(value) {
        let Some(length) = array_length(value) else {
            return "an array".into();
        };
        let shown: Vec<String> = (0..length.min(MAX_ECHO_ENTRIES))
            .map(|i| match js_sys::Reflect::get_u32(value, i) {
                Ok(entry) if js_sys::Array::is_array(&entry) => "[…]".into(),
                Ok(entry) if entry.is_object() => "{…}".into(),
                Ok(entry) => describe(&entry),
                Err(_) => "(unreadable)".into(),
            })
            .collect();
        let rest = if length > MAX_ECHO_ENTRIES {
            format!(", … {length} entries")
        } else {
            String::new()
        };
        return short(&format!("[{}{rest}]", shown.join(",")));
    }
    let text = js_sys::JSON::stringify(value)
        .ok()
        .and_then(|s| s.as_string())
        .unwrap_or_else(|| value.js_typeof().as_string().unwrap_or_default());
    short(&text)
}

/// Longest description of a caller's value in a message, characters.
const MAX_DESCRIBE_CHARS: usize = 80;

/// `text` cut to [`MAX_DESCRIBE_CHARS`] characters ("…" marks the cut).
fn short(text: &str) -> String {
    match text.char_indices().nth(MAX_DESCRIBE_CHARS) {
        None => text.to_string(),
        Some((cut, _)) => format!("{}…", &text[..cut]),
    }
}

/// An array's `length`, read so that a throwing getter (a proxy) cannot escape; `None` then.
fn array_length(value: &JsValue) -> Option<u32> {
    let length = js_sys::Reflect::get(value, &JsValue::from_str("length")).ok()?;
    let length = length.as_f64()?;
    (length.is_finite() && length >= 0.0 && length <= f64::from(u32::MAX)).then_some(length as u32)
}

#[wasm_bindgen(js_class = Teachbox)]
impl TeachboxHandle {
    /// Sets up the GPU on `canvas` (WebGPU, else WebGL2 in the webgl bundle) and a teachbox at
    /// the home position. Rejects with a sentence when no GPU backend can be used.
    pub async fn create(canvas: JsValue) -> Result<TeachboxHandle, JsValue> {
        Self::create_with_backends(canvas, wgpu::Backends::BROWSER_WEBGPU | wgpu::Backends::GL)
            .await
    }

    /// Advances the teachbox by the time since the last call (nothing on the first call, after
    /// `pauseClock()` and after a gap of over 2 s, e.g. a hidden tab) and draws one frame.
    /// `time_ms` is the `requestAnimationFrame` timestamp.
    pub fn frame(&self, time_ms: JsValue) -> JsValue {
        // Not a number: a frame that advances nothing (the clock ignores a non-finite time).
        let time_ms = time_ms.as_f64().unwrap_or(f64::NAN);
        let mut start_recovery = false;
        let result = with_inner(&self.inner, |inner| {
            start_recovery = inner.frame(time_ms);
            JsValue::NULL
        });
        if start_recovery {
            wasm_bindgen_futures::spawn_local(recover(self.inner.clone()));
        }
        result
    }

    /// Sets the drawing-buffer size in physical pixels (CSS size × devicePixelRatio), clamped to
    /// 1…the device's largest texture.
    pub fn resize(&self, width_px: JsValue, height_px: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            match view_numbers(inner, [&width_px, &height_px]) {
                Ok([width_px, height_px]) => inner.gpu.resize(width_px, height_px),
                Err(refused) => return refused,
            }
            JsValue::NULL
        })
    }

    /// "joint" or "xyz".
    #[wasm_bindgen(js_name = setMode)]
    pub fn set_mode(&self, mode: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            match string_arg(&mode)
                .as_deref()
                .map(str::trim)
                .and_then(Mode::from_name)
            {
                Some(mode) => inner.command(Command::SetMode(mode)),
                None => inner.refuse(Refusal::UnknownChoice {
                    what: Choice::Mode,
                    given: describe(&mode),
                }),
            }
        })
    }

    /// Step size: mm in XYZ mode, degrees in joint mode.
    #[wasm_bindgen(js_name = setStep)]
    pub fn set_step(&self, step: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match number_arg(&step) {
            Some(step) => inner.command(Command::SetStep(step)),
            None => not_a_number(inner, Quantity::Step, &step),
        })
    }

    /// Speed override, percent (1…100).
    #[wasm_bindgen(js_name = setOverride)]
    pub fn set_override(&self, percent: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match number_arg(&percent) {
            Some(percent) => inner.command(Command::SetOverride(percent)),
            None => not_a_number(inner, Quantity::Override, &percent),
        })
    }

    /// "de" or "en".
    #[wasm_bindgen(js_name = setLanguage)]
    pub fn set_language(&self, lang: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            match string_arg(&lang)
                .map(|s| s.trim().to_ascii_lowercase())
                .as_deref()
                .and_then(Lang::from_name)
            {
                Some(lang) => inner.command(Command::SetLanguage(lang)),
                None => inner.refuse(Refusal::UnknownChoice {
                    what: Choice::Language,
                    given: describe(&lang),
                }),
            }
        })
    }

    /// Tool length d5, mm (only at rest).
    #[wasm_bindgen(js_name = setTool)]
    pub fn set_tool(&self, tool_mm: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match number_arg(&tool_mm) {
            Some(mm) => inner.command(Command::SetToolLength(mm)),
            None => not_a_number(inner, Quantity::ToolLength, &tool_mm),
        })
    }

    /// One step of a jog key: "x+", "x-", "y±", "z±", "j1+" … "j5-".
    pub fn jog(&self, name: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match parse_key(&name) {
            Some((key, sign)) => inner.command(Command::Jog { key, sign }),
            None => unknown_key(inner, &name),
        })
    }

    /// Press and hold a jog key: moves until `holdStop()`.
    #[wasm_bindgen(js_name = holdStart)]
    pub fn hold_start(&self, name: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match parse_key(&name) {
            Some((key, sign)) => inner.command(Command::HoldStart { key, sign }),
            None => unknown_key(inner, &name),
        })
    }

    /// Release the held jog key.
    #[wasm_bindgen(js_name = holdStop)]
    pub fn hold_stop(&self) -> JsValue {
        with_inner(&self.inner, |inner| inner.command(Command::HoldStop))
    }

    /// Emergency stop: halt at once and drop what waits.
    pub fn stop(&self) -> JsValue {
        with_inner(&self.inner, |inner| inner.command(Command::EmergencyStop))
    }

    /// Synchronous move to the home position.
    pub fn home(&self) -> JsValue {
        with_inner(&self.inner, |inner| inner.command(Command::Home))
    }

    /// Synchronous move to five joint angles in degrees (a JS array).
    #[wasm_bindgen(js_name = moveToJoints)]
    pub fn move_to_joints(&self, joints_deg: JsValue) -> JsValue {
        self.target_command(&joints_deg, Command::MoveToDeg)
    }

    /// Sets the arm at five joint angles in degrees (a JS array) without a move, at rest only
    /// (a deep link, an embedded element's `joints`).
    #[wasm_bindgen(js_name = placeAt)]
    pub fn place_at(&self, joints_deg: JsValue) -> JsValue {
        self.target_command(&joints_deg, Command::PlaceAtDeg)
    }

    /// Store the present position under a name (replacing one of the same name).
    pub fn store(&self, name: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match string_arg(&name) {
            Some(name) => inner.command(Command::Store(name)),
            None => not_a_name(inner, &name),
        })
    }

    /// Define a stored position from a name and five joint angles in degrees, without moving.
    #[wasm_bindgen(js_name = definePosition)]
    pub fn define_position(&self, name: JsValue, joints_deg: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            match (string_arg(&name), parse_joints(&joints_deg)) {
                (Some(name), Some(joints_deg)) => {
                    inner.command(Command::DefinePosition { name, joints_deg })
                }
                (None, _) => not_a_name(inner, &name),
                (Some(_), None) => inner.refuse(Refusal::NotJointAngles {
                    what: JointAnglesFor::Position,
                    given: describe(&joints_deg),
                }),
            }
        })
    }

    /// Synchronous move to a stored position: its number (`12` or `"12"`) or its name.
    #[wasm_bindgen(js_name = goTo)]
    pub fn go_to(&self, name: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match position_arg(&name) {
            Some(name) => inner.command(Command::GoTo(name)),
            None => not_a_name(inner, &name),
        })
    }

    /// Delete a stored position (its number or its name).
    pub fn delete(&self, name: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match position_arg(&name) {
            Some(name) => inner.command(Command::Delete(name)),
            None => not_a_name(inner, &name),
        })
    }

    /// Store the present position as number 1…629 (`HE n`), with a name if one is given
    /// (`undefined`/`null`/`""`: the old name stays).
    #[wasm_bindgen(js_name = storeAt)]
    pub fn store_at(&self, number: JsValue, name: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            let number = match position_number(inner, &number) {
                Ok(n) => n,
                Err(e) => return e,
            };
            match optional_name(&name) {
                Ok(name) => inner.command(Command::StoreAt { number, name }),
                Err(()) => not_a_name(inner, &name),
            }
        })
    }

    /// Name position `number` (`null` or `""` removes its name).
    #[wasm_bindgen(js_name = renamePosition)]
    pub fn rename_position(&self, number: JsValue, name: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            let number = match position_number(inner, &number) {
                Ok(n) => n,
                Err(e) => return e,
            };
            match optional_name(&name) {
                Ok(name) => inner.command(Command::Rename { number, name }),
                Err(()) => not_a_name(inner, &name),
            }
        })
    }

    /// Define position `number` from five joint angles (degrees) without moving, with an
    /// optional name.
    #[wasm_bindgen(js_name = definePositionAt)]
    pub fn define_position_at(
        &self,
        number: JsValue,
        joints_deg: JsValue,
        name: JsValue,
    ) -> JsValue {
        with_inner(&self.inner, |inner| {
            let number = match position_number(inner, &number) {
                Ok(n) => n,
                Err(e) => return e,
            };
            let Some(joints_deg) = parse_joints(&joints_deg) else {
                return inner.refuse(Refusal::NotJointAngles {
                    what: JointAnglesFor::Position,
                    given: describe(&joints_deg),
                });
            };
            match optional_name(&name) {
                Ok(name) => inner.command(Command::DefineAt {
                    number,
                    name,
                    joints_deg,
                }),
                Err(()) => not_a_name(inner, &name),
            }
        })
    }

    /// Open (`"open"`) or close (`"closed"`) the gripper.
    pub fn gripper(&self, state: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            match string_arg(&state)
                .map(|s| s.trim().to_ascii_lowercase())
                .as_deref()
                .and_then(Gripper::from_name)
            {
                Some(g) => inner.command(Command::SetGripper(g)),
                None => inner.refuse(Refusal::UnknownChoice {
                    what: Choice::Gripper,
                    given: describe(&state),
                }),
            }
        })
    }

    /// Replace the program by these lines (an array of texts like `"20 MO 1"`, or one text with
    /// a line per row): `null`, or every line's error (nothing changed).
    #[wasm_bindgen(js_name = setProgram)]
    pub fn set_program(&self, lines: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match text_lines(&lines) {
            Some(lines) => inner.command(Command::SetProgram(lines)),
            None => inner.refuse(Refusal::NotText {
                what: TextFor::Program,
                given: describe(&lines),
            }),
        })
    }

    /// Check one program line as it is typed: `null`, or its error (line, column, what was
    /// expected) in the page's language. Changes nothing.
    #[wasm_bindgen(js_name = checkLine)]
    pub fn check_line(&self, text: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match string_arg(&text) {
            Some(text) => match parse_line(&text) {
                Ok(_) => JsValue::NULL,
                Err(error) => JsValue::from_str(&error.message(inner.lang())),
            },
            None => not_program_text(&text, inner.lang()),
        })
    }

    /// Every error of these lines as a program (an array of texts like `"20 MO 1"`): `null` when
    /// the core would take them, else `[{ line, row, column, message, reason }]` for each error in row
    /// order — the line and structure errors (ascending numbers, RC … NX, GT targets) that
    /// `setProgram` names only the first three of. Changes nothing.
    #[wasm_bindgen(js_name = programErrors)]
    pub fn program_errors(&self, lines: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match text_lines(&lines) {
            Some(lines) => {
                let errors = ProgramErrorReport::of_lines(&lines, inner.lang());
                if errors.is_empty() {
                    JsValue::NULL
                } else {
                    to_js(&errors).unwrap_or_else(|error| JsValue::from_str(&error))
                }
            }
            None => not_program_text(&lines, inner.lang()),
        })
    }

    /// One program line as it is typed, like `checkLine`, but typed: `null`, or `{ line, row,
    /// column, message, reason }` (the column counts from the start of `text`, the line number
    /// included); a text when `text` is no text. Changes nothing.
    #[wasm_bindgen(js_name = lineError)]
    pub fn line_error(&self, text: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match string_arg(&text) {
            Some(text) => match ProgramErrorReport::of_line(&text, inner.lang()) {
                None => JsValue::NULL,
                Some(error) => to_js(&error).unwrap_or_else(|error| JsValue::from_str(&error)),
            },
            None => not_program_text(&text, inner.lang()),
        })
    }

    /// Load a document (JSON or a Movemaster listing, told apart by content): `null`, or why it
    /// was not loaded (nothing changed then).
    #[wasm_bindgen(js_name = loadDocument)]
    pub fn load_document(&self, text: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            let Some(text) = string_arg(&text) else {
                return inner.refuse(Refusal::NotText {
                    what: TextFor::Document,
                    given: describe(&text),
                });
            };
            let robot = inner.teachbox.config().robot;
            let home = inner.teachbox.config().home;
            match Document::parse(&text, &robot, &home) {
                Ok(document) => inner.command(Command::LoadDocument(Box::new(document))),
                Err(errors) => inner.refuse(Refusal::InvalidDocument { errors }),
            }
        })
    }

    /// The current document (tool length, positions, program) as JSON text.
    #[wasm_bindgen(js_name = documentJson)]
    pub fn document_json(&self) -> JsValue {
        with_inner(&self.inner, |inner| {
            JsValue::from_str(&inner.teachbox.document().to_json())
        })
    }

    /// The current document as a Movemaster listing (`PD` lines, then the program), or
    /// `{error}` naming the positions `PD` cannot express (reach-over).
    pub fn listing(&self) -> JsValue {
        with_inner(&self.inner, |inner| {
            let robot = inner.teachbox.config().robot;
            match inner.teachbox.document().to_listing(&robot) {
                Ok(text) => JsValue::from_str(&text),
                Err(error) => {
                    let object = js_sys::Object::new();
                    let message = JsValue::from_str(&error.message(inner.lang()));
                    let _ = js_sys::Reflect::set(&object, &JsValue::from_str("error"), &message);
                    object.into()
                }
            }
        })
    }

    /// Run the program from its first line (or go on when paused).
    pub fn run(&self) -> JsValue {
        with_inner(&self.inner, |inner| inner.command(Command::RunProgram))
    }

    /// Execute one program line, then pause.
    #[wasm_bindgen(js_name = stepLine)]
    pub fn step_line(&self) -> JsValue {
        with_inner(&self.inner, |inner| inner.command(Command::StepLine))
    }

    /// Pause the program after the present line.
    pub fn pause(&self) -> JsValue {
        with_inner(&self.inner, |inner| inner.command(Command::PauseProgram))
    }

    /// Go on after a pause.
    pub fn resume(&self) -> JsValue {
        with_inner(&self.inner, |inner| inner.command(Command::ResumeProgram))
    }

    /// End the program run (the running move finishes; `stop()` halts at once).
    #[wasm_bindgen(js_name = stopProgram)]
    pub fn stop_program(&self) -> JsValue {
        with_inner(&self.inner, |inner| inner.command(Command::StopProgram))
    }

    /// Undo the last program edit or position change.
    pub fn undo(&self) -> JsValue {
        with_inner(&self.inner, |inner| inner.command(Command::Undo))
    }

    /// Redo what was undone.
    pub fn redo(&self) -> JsValue {
        with_inner(&self.inner, |inner| inner.command(Command::Redo))
    }

    /// Clear the status message (and error).
    /// `"corrected"` (default) or `"literal"`: which Δ XYZ step jogs apply (the task's formula
    /// as written, to compare; `state().correction_policy`).
    #[wasm_bindgen(js_name = setCorrection)]
    pub fn set_correction(&self, policy: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            match string_arg(&policy)
                .as_deref()
                .map(str::trim)
                .and_then(CorrectionPolicy::from_name)
            {
                Some(policy) => inner.command(Command::SetCorrection(policy)),
                None => inner.refuse(Refusal::UnknownChoice {
                    what: Choice::CorrectionPolicy,
                    given: describe(&policy),
                }),
            }
        })
    }

    /// `true` shows the second arm that carries out the same XYZ step jogs with the other
    /// policy (`state().comparison`), `false` hides it.
    #[wasm_bindgen(js_name = setComparison)]
    pub fn set_comparison(&self, on: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match on.as_bool() {
            Some(on) => inner.command(Command::SetComparison(on)),
            None => inner.refuse(Refusal::UnknownChoice {
                what: Choice::Comparison,
                given: describe(&on),
            }),
        })
    }

    /// The table clearance, mm (0…500): no move takes the TCP or the wrist below it.
    #[wasm_bindgen(js_name = setTableClearance)]
    pub fn set_table_clearance(&self, mm: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match number_arg(&mm) {
            Some(mm) => inner.command(Command::SetTableClearance(mm)),
            None => not_a_number(inner, Quantity::TableClearance, &mm),
        })
    }

    /// Slow motion: simulated seconds per real second, 0.05…1 (1 = real time).
    #[wasm_bindgen(js_name = setTimeScale)]
    pub fn set_time_scale(&self, scale: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| match number_arg(&scale) {
            Some(x) if x.is_finite() && (MIN_TIME_SCALE..=1.0).contains(&x) => {
                inner.adapter_error = None;
                inner.time_scale = x;
                JsValue::NULL
            }
            Some(x) if !x.is_finite() => inner.refuse(Refusal::NotFinite {
                what: Quantity::TimeScale,
            }),
            Some(x) => inner.refuse(Refusal::OutOfRange {
                what: Quantity::TimeScale,
                value: x,
                min: MIN_TIME_SCALE,
                max: 1.0,
            }),
            None => not_a_number(inner, Quantity::TimeScale, &scale),
        })
    }

    /// The teaching situations: `[{name, title_de, title_en}]`, in menu order.
    pub fn situations(&self) -> JsValue {
        to_js(&SituationInfo::all()).unwrap_or(JsValue::NULL)
    }

    /// Set up a situation by its name (`"worked-example"`, …): the arm moves to its start, XYZ
    /// mode and its step are selected and its jog is armed (`state().situation.jog`). `null` or
    /// the refusal.
    pub fn situation(&self, name: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            match string_arg(&name)
                .as_deref()
                .map(str::trim)
                .and_then(SituationName::from_name)
            {
                Some(name) => inner.command(Command::Situation(name)),
                None => inner.refuse(Refusal::UnknownChoice {
                    what: Choice::Situation,
                    given: describe(&name),
                }),
            }
        })
    }

    /// The task's computation written out with the numbers of the last XYZ jog (or refused
    /// jog): `{steps: [{title, lines}], markdown}` in the page's language, or `null` before any.
    pub fn computation(&self) -> JsValue {
        with_inner(
            &self.inner,
            |inner| match rm501_teachbox::computation::computation(inner.snapshot()) {
                Some(report) => to_js(&report).unwrap_or(JsValue::NULL),
                None => JsValue::NULL,
            },
        )
    }

    #[wasm_bindgen(js_name = clearMessage)]
    pub fn clear_message(&self) -> JsValue {
        with_inner(&self.inner, |inner| inner.command(Command::ClearMessage))
    }

    /// Jump to a view: "perspective", "top", "front" or "side".
    #[wasm_bindgen(js_name = setView)]
    pub fn set_view(&self, view: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            let preset = match string_arg(&view)
                .map(|s| s.trim().to_ascii_lowercase())
                .as_deref()
                .and_then(ViewName::from_name)
            {
                Some(view) => ViewPreset::from(view),
                None => {
                    return inner.refuse(Refusal::UnknownChoice {
                        what: Choice::View,
                        given: describe(&view),
                    });
                }
            };
            inner.camera.preset(preset);
            JsValue::NULL
        })
    }

    /// Orbit the camera by a drag of (dx, dy) physical pixels (right turns the scene right,
    /// down looks from higher up).
    pub fn orbit(&self, dx_px: JsValue, dy_px: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            let [dx_px, dy_px] = match view_numbers(inner, [&dx_px, &dy_px]) {
                Ok(numbers) => numbers,
                Err(refused) => return refused,
            };
            let size_px = inner.gpu.size_px();
            inner.camera.orbit(dx_px, dy_px, size_px);
            JsValue::NULL
        })
    }

    /// Zoom: factor > 1 brings the camera closer.
    pub fn zoom(&self, factor: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            let [factor] = match view_numbers(inner, [&factor]) {
                Ok(numbers) => numbers,
                Err(refused) => return refused,
            };
            // Toward the TCP (it comes to the middle): the construction at the TCP grows.
            let tcp_mm = inner.snapshot().base_from_tool.translation;
            inner.camera.zoom_toward(factor, tcp_mm);
            JsValue::NULL
        })
    }

    /// Pan by a drag of (dx, dy) physical pixels: the scene follows the pointer.
    pub fn pan(&self, dx_px: JsValue, dy_px: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            let [dx_px, dy_px] = match view_numbers(inner, [&dx_px, &dy_px]) {
                Ok(numbers) => numbers,
                Err(refused) => return refused,
            };
            let size_px = inner.gpu.size_px();
            inner.camera.pan(dx_px, dy_px, size_px);
            JsValue::NULL
        })
    }

    /// The page's fixed facts: joint ranges, step choices and bounds, override and tool-length
    /// ranges, the longest name, home, jog keys, modes, languages, views (`PageConfig` in
    /// `web/types/teachbox.d.ts`). The page builds its controls and input bounds from it.
    pub fn config(&self) -> JsValue {
        with_inner(&self.inner, |inner| {
            to_js(&PageConfig::new(inner.teachbox.config()))
                .unwrap_or_else(|e| JsValue::from_str(&format!("cannot build the config: {e}")))
        })
    }

    /// The whole pendant state as a plain object (`PageState` in `web/types/teachbox.d.ts`):
    /// the core's state plus `backend` and `overlay` (Δ label and TCP positions in canvas pixels).
    pub fn state(&self) -> JsValue {
        with_inner(&self.inner, |inner| match inner.state() {
            Ok(state) => state,
            Err(error) => JsValue::from_str(&format!("cannot build the state object: {error}")),
        })
    }

    /// What the page reads every frame (`FrameState` in `web/types/teachbox.d.ts`): `state()`,
    /// but `positions` and `program.lines` only when they changed since the last call
    /// (`positions_changed`, `program_changed`; else empty — keep the ones you have).
    #[wasm_bindgen(js_name = frameState)]
    pub fn frame_state(&self) -> JsValue {
        with_inner(&self.inner, |inner| match inner.frame_state() {
            Ok(state) => state,
            Err(error) => JsValue::from_str(&format!("cannot build the state object: {error}")),
        })
    }

    /// The page is hidden or frozen: the next `frame()` advances nothing, so the arm resumes where
    /// the core has it, without a catch-up burst (the page calls it on `visibilitychange` to
    /// hidden and on `freeze`).
    #[wasm_bindgen(js_name = pauseClock)]
    pub fn pause_clock(&self) -> JsValue {
        with_inner(&self.inner, |inner| {
            inner.clock.pause();
            JsValue::NULL
        })
    }

    /// The page's whole frame callback took `ms` milliseconds (`frame()`, the state read, every
    /// redraw): counted in `frameStats()` as `page_*`. A non-finite or negative time counts as 0.
    #[wasm_bindgen(js_name = recordPageFrame)]
    pub fn record_page_frame(&self, ms: JsValue) -> JsValue {
        with_inner(&self.inner, |inner| {
            inner.stats.page.push(ms.as_f64().unwrap_or(0.0));
            JsValue::NULL
        })
    }

    /// CPU time per frame over the last 600 frames (`FrameStatsReport`): the `frame()` call
    /// (`median_ms`, `p99_ms`, `max_ms`), its core share (`update_*`: step, snapshot, scene input)
    /// and GPU share (`draw_*`: instances, encode, submit, present), the state reads (`state_*`)
    /// and the page's whole frame callback (`page_*`, from `recordPageFrame`), `skipped_frames`,
    /// `recoveries`.
    #[wasm_bindgen(js_name = frameStats)]
    pub fn frame_stats(&self) -> JsValue {
        with_inner(&self.inner, |inner| {
            let report = inner.stats.report(inner.gpu.recoveries());
            to_js(&report).unwrap_or_else(|_| JsValue::from_str("cannot build frame stats"))
        })
    }

    /// Forgets the recorded frame times (to measure one stretch, e.g. a single move).
    #[wasm_bindgen(js_name = resetFrameStats)]
    pub fn reset_frame_stats(&self) -> JsValue {
        with_inner(&self.inner, |inner| {
            inner.stats.reset_times();
            JsValue::NULL
        })
    }

    /// Whether a Rust panic happened (every method is then a no-op).
    #[wasm_bindgen(js_name = hasPanicked)]
    pub fn has_panicked(&self) -> bool {
        PANICKED.load(Ordering::SeqCst)
    }

    /// "webgpu" or "webgl2".
    #[wasm_bindgen(getter)]
    pub fn backend(&self) -> String {
        self.backend.name().to_string()
    }

    /// Loses the GPU as a browser would, to exercise the recovery (tests and debugging):
    /// WebGPU destroys the device; WebGL2 loses the context (`WEBGL_lose_context`) and
    /// restores it 100 ms later. The following `frame()` calls notice and re-create the view.
    #[wasm_bindgen(js_name = loseDeviceForTest)]
    pub fn lose_device_for_test(&self) -> JsValue {
        with_inner(&self.inner, |inner| match inner.gpu.lose_for_test() {
            Ok(()) => JsValue::NULL,
            Err(why) => JsValue::from_str(why),
        })
    }
}

impl TeachboxHandle {
    /// `command(deg)` for five joint angles in degrees read from `joints_deg` (a JS array), or
    /// the refusal that names what was given instead (`moveToJoints`, `placeAt`).
    fn target_command(
        &self,
        joints_deg: &JsValue,
        command: fn([f64; JOINT_COUNT]) -> Command,
    ) -> JsValue {
        with_inner(&self.inner, |inner| match parse_joints(joints_deg) {
            Some(deg) => inner.command(command(deg)),
            None => inner.refuse(Refusal::NotJointAngles {
                what: JointAnglesFor::Target,
                given: describe(joints_deg),
            }),
        })
    }

    /// [`TeachboxHandle::create`] limited to some backends (tests force WebGPU or WebGL2).
    ///
    /// # Errors
    /// A sentence (as a `JsValue` string) when `canvas` is no canvas or no backend works.
    pub async fn create_with_backends(
        canvas: JsValue,
        backends: wgpu::Backends,
    ) -> Result<TeachboxHandle, JsValue> {
        install_panic_hook();
        if PANICKED.load(Ordering::SeqCst) {
            return Err(panicked_error());
        }
        let canvas: HtmlCanvasElement = canvas
            .dyn_into()
            .map_err(|_| JsValue::from_str("Teachbox.create needs an HTMLCanvasElement"))?;
        let gpu = GpuView::create(canvas, backends).await?;
        let backend = gpu.backend();
        let inner = Inner {
            gpu,
            teachbox: Teachbox::default(),
            snapshot: None,
            adapter_error: None,
            camera: CameraInput::default(),
            clock: Clock {
                performance: web_sys::window().and_then(|w| w.performance()),
                last_time_ms: None,
                paused: false,
            },
            stats: FrameStatsSet::default(),
            time_scale: 1.0,
            inset_px: None,
            inset_axes: None,
            sent: SentParts::default(),
        };
        Ok(TeachboxHandle {
            inner: Rc::new(RefCell::new(inner)),
            backend,
        })
    }

    /// The frame-time statistics (for Rust callers and tests).
    pub fn stats(&self) -> Option<FrameStats> {
        self.inner
            .try_borrow()
            .ok()
            .map(|inner| inner.stats.total.stats())
    }

    /// How many times the GPU was re-created after a loss.
    pub fn recoveries(&self) -> u32 {
        self.inner
            .try_borrow()
            .map_or(0, |inner| inner.gpu.recoveries())
    }

    /// Whether a view (device + surface) is in place right now.
    pub fn has_gpu(&self) -> bool {
        self.inner
            .try_borrow()
            .is_ok_and(|inner| inner.gpu.view().is_some())
    }

    /// The surface format and the (sRGB) format the renderer draws in, while a view exists.
    pub fn formats(&self) -> Option<(wgpu::TextureFormat, wgpu::TextureFormat)> {
        let inner = self.inner.try_borrow().ok()?;
        inner.gpu.view().map(View::formats)
    }

    /// Uncaptured wgpu errors of the present device (each was logged to the console).
    pub fn gpu_error_count(&self) -> u32 {
        self.inner
            .try_borrow()
            .map_or(0, |inner| inner.gpu.gpu_error_count())
    }

    /// Frames that drew nothing (surface timeout/outdated, or no GPU during a recovery).
    pub fn skipped_frames(&self) -> u64 {
        self.inner
            .try_borrow()
            .map_or(0, |inner| inner.stats.skipped_frames)
    }
}

/// Re-creates device, surface and renderer on the same canvas and backend after a loss.
async fn recover(inner: Rc<RefCell<Inner>>) {
    let Ok((canvas, backends, size_px)) = inner.try_borrow().map(|i| i.gpu.recovery_request())
    else {
        return;
    };
    let result = View::create(&canvas, backends, size_px).await;
    let Ok(mut inner) = inner.try_borrow_mut() else {
        return;
    };
    let now_ms = inner.clock.now_ms();
    inner.gpu.recovered(result, now_ms);
}

fn parse_key(name: &JsValue) -> Option<(JogKey, f64)> {
    JogKey::parse(&name.as_string()?)
}

/// Five numbers from a JS array. Every read goes through `Reflect` (which returns a thrown
/// exception as an error): a getter that throws must not unwind through the handle while its
/// state is borrowed, or every later call would find it "busy".
fn parse_joints(value: &JsValue) -> Option<[f64; JOINT_COUNT]> {
    if !js_sys::Array::is_array(value) || array_length(value)? as usize != JOINT_COUNT {
        return None;
    }
    let mut deg = [0.0; JOINT_COUNT];
    for (i, slot) in deg.iter_mut().enumerate() {
        *slot = js_sys::Reflect::get_u32(value, i as u32).ok()?.as_f64()?;
    }
    Some(deg)
}

fn unknown_key(inner: &mut Inner, name: &JsValue) -> JsValue {
    inner.refuse(Refusal::UnknownChoice {
        what: Choice::JogKey,
        given: describe(name),
    })
}

/// The numbers of a camera move or canvas size: JS numbers only (no coercion: a BigInt or an
/// object whose `valueOf` throws would throw out of wasm-bindgen's glue); else the refusal.
fn view_numbers<const N: usize>(
    inner: &mut Inner,
    values: [&JsValue; N],
) -> Result<[f64; N], JsValue> {
    let mut numbers = [0.0; N];
    for (slot, value) in numbers.iter_mut().zip(values) {
        match value.as_f64() {
            Some(number) => *slot = number,
            None => return Err(not_a_number(inner, Quantity::ViewInput, value)),
        }
    }
    Ok(numbers)
}

/// A setting given something other than a number.
fn not_a_number(inner: &mut Inner, what: Quantity, value: &JsValue) -> JsValue {
    inner.refuse(Refusal::NotANumber {
        what,
        given: describe(value),
    })
}

/// A position reference: a text (number or name) or a JS number (written as digits).
fn position_arg(value: &JsValue) -> Option<String> {
    value.as_string().or_else(|| {
        value.as_f64().map(|n| {
            if n.fract() == 0.0 && n.abs() < 1e9 {
                format!("{n:.0}")
            } else {
                format!("{n}")
            }
        })
    })
}

/// A position number 1…629 (a JS number or a text of digits).
fn position_number(inner: &mut Inner, value: &JsValue) -> Result<u16, JsValue> {
    let number = value
        .as_f64()
        .or_else(|| value.as_string().and_then(|s| s.trim().parse::<f64>().ok()));
    match number {
        Some(n)
            if n.fract() == 0.0
                && (f64::from(MIN_POSITION)..=f64::from(MAX_POSITION)).contains(&n) =>
        {
            Ok(n as u16)
        }
        Some(n) => Err(inner.refuse(Refusal::OutOfRange {
            what: Quantity::PositionNumber,
            value: n,
            min: f64::from(MIN_POSITION),
            max: f64::from(MAX_POSITION),
        })),
        None => Err(inner.refuse(Refusal::NotANumber {
            what: Quantity::PositionNumber,
            given: describe(value),
        })),
    }
}

/// An optional name: `undefined`, `null` and `""` are none; a text is a name; anything else is
/// refused.
fn optional_name(value: &JsValue) -> Result<Option<String>, ()> {
    if value.is_undefined() || value.is_null() {
        return Ok(None);
    }
    match value.as_string() {
        Some(s) if s.trim().is_empty() => Ok(None),
        Some(s) => Ok(Some(s)),
        None => Err(()),
    }
}

/// Lines of a program: an array of texts, or one text split at line breaks.
fn text_lines(value: &JsValue) -> Option<Vec<String>> {
    if let Some(text) = value.as_string() {
        return Some(text.lines().map(str::to_owned).collect());
    }
    if !js_sys::Array::is_array(value) {
        return None;
    }
    (0..array_length(value)?)
        .map(|i| js_sys::Reflect::get_u32(value, i).ok()?.as_string())
        .collect()
}

fn not_a_name(inner: &mut Inner, value: &JsValue) -> JsValue {
    inner.refuse(Refusal::NameNotText {
        given: describe(value),
    })
}
