//! RM-501 Teachbox core: a teach pendant for the Mitsubishi RM-501 "Movemaster II".
//!
//! Pure, sans-IO, f64 and radians; depends on glam, serde and serde_json only. Layers (arrows
//! point one way, see ARCHITECTURE.md): this crate ← `rm501-render` (wgpu, f32) ← `rm501-web`
//! (wasm-bindgen); this crate ← `rm501-cli` (the `rm501` binary). Cargo's dependency graph
//! enforces it: this crate cannot name the renderer or the web adapter, nor wgpu, wasm-bindgen or
//! web-sys (each of these fails to compile here, checked by the doc tests below):
//!
//! ```compile_fail
//! use rm501_render::Renderer;
//! ```
//! ```compile_fail
//! use rm501_web::TeachboxHandle;
//! ```
//! ```compile_fail
//! use wgpu::Device;
//! ```
//! ```compile_fail
//! use web_sys::Window;
//! ```
//!
//! - [`math`]: the task's ROBOTER_MATHE (BOGEN/GRAD, ISNULL, WURZEL, ATAN2 with a NULLUMGEBUNG);
//! - [`kinematics`]: Vorwärts-/Rückwärtsrechnung, frame validation and projection, joint limits;
//! - [`correction`]: the Δ correction of an XYZ jog and the jog planner;
//! - [`motion`]: the synchronous point-to-point planner;
//! - [`hold`]: hold-to-jog under every joint's speed and acceleration limit;
//! - [`teachbox`]: the pendant's state machine (commands in, snapshots out);
//! - [`movemaster`]: Movemaster coordinates x, y, z, p, r and the numbered positions;
//! - [`pose_jog`]: the teaching box's pose keys ±P, ±R (TCP held) and TOOL (along a);
//! - [`program`], [`document`]: the Movemaster program language and the document files;
//! - [`runner`]: where a program run is (the teachbox executes its lines);
//! - [`refusal`]: why a command was refused, in German and English (the one text catalogue);
//! - [`page`]: the page edge's types (`state()`, `config()`, `frameStats()`), from which the
//!   TypeScript declarations of `web/types/` are generated.

#[macro_use]
mod names;

pub mod computation;
pub mod correction;
pub mod document;
pub mod hold;
pub mod kinematics;
pub mod math;
pub mod motion;
pub mod movemaster;
pub mod page;
pub mod pose_jog;
pub mod program;
pub mod refusal;
pub mod runner;
pub mod situations;
pub mod teachbox;
pub mod workspace;

// The unit tests also run as wasm in headless Chromium (`cargo xtask test`).
#[cfg(all(test, target_arch = "wasm32"))]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);
