//! RM-501 Teachbox: a teach pendant for the Mitsubishi RM-501 "Movemaster II".
//!
//! Layers (arrows point one way, see ARCHITECTURE.md):
//! - pure core, sans-IO, f64 and radians: [`math`] (the task's ROBOTER_MATHE), [`kinematics`]
//!   (Vorwärts-/Rückwärtsrechnung, frame validation), [`correction`] (the Δ correction of an XYZ
//!   jog), [`motion`] (synchronous point-to-point planner), [`hold`] (hold-to-jog under the joint
//!   limits), [`teachbox`] (the pendant's state machine), [`refusal`] (why a command was refused,
//!   in German and English);
//! - `render` (feature `render`): turns a teachbox snapshot into wgpu work, f32;
//! - `web` (feature `web`, wasm32 only): the one wasm-bindgen handle the page talks to.

pub mod correction;
pub mod hold;
pub mod kinematics;
pub mod math;
pub mod motion;
pub mod refusal;
pub mod teachbox;

#[cfg(feature = "render")]
pub mod render;

#[cfg(all(feature = "web", target_arch = "wasm32"))]
pub mod web;

// The unit tests also run as wasm in headless Chromium (`cargo xtask test`).
#[cfg(all(test, target_arch = "wasm32"))]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);
