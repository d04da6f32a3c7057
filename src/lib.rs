//! RM-501 Teachbox core: a teach pendant for the Mitsubishi RM-501 "Movemaster II".
//!
//! Pure, sans-IO, f64 and radians; depends on glam, serde and serde_json only. Layers (arrows
//! point one way, see ARCHITECTURE.md): this crate ← `rm501-render` (wgpu, f32) ← `rm501-web`
//! (wasm-bindgen, web-sys); this crate ← `rm501-cli` (the `rm501` binary, clap). Cargo's
//! dependency graph enforces it, and `xtask/tests/dependency_graph.rs` checks that graph (for the
//! host and wasm32, every feature on): this crate depends on no renderer, web adapter, CLI, wgpu,
//! wasm-bindgen, web-sys or clap. So it cannot name them: a `use` of the renderer or of wgpu does
//! not compile here (the two doc tests below), while the same paths resolve in `rm501-render`
//! (`crates/render/tests/golden.rs`, `layering_paths_resolve_there`) — so these fail for the
//! missing dependency, not for a misspelt path. (A `compile_fail` doc test passes on any error and
//! stable rustdoc does not check error codes: the graph test is the guard, these show it.)
//!
//! ```compile_fail
//! use rm501_render::Renderer;
//! ```
//! ```compile_fail
//! use wgpu::Device;
//! ```
//!
//! Modules:
//!
//! - [`math`]: the task's ROBOTER_MATHE (BOGEN/GRAD, ISNULL, WURZEL, ATAN2 with a NULLUMGEBUNG);
//! - [`kinematics`]: Vorwärts-/Rückwärtsrechnung, frame validation and projection, joint limits;
//! - [`correction`]: the Δ correction of an XYZ jog (corrected or the task's literal formula) and
//!   the jog planner;
//! - [`motion`]: the synchronous point-to-point planner;
//! - [`hold`]: hold-to-jog under every joint's speed and acceleration limit;
//! - [`workspace`]: the table top as a workspace limit of motion;
//! - [`teachbox`]: the pendant's state machine (commands in, snapshots out);
//! - [`movemaster`]: Movemaster coordinates x, y, z, p, r and the numbered positions;
//! - [`pose_jog`]: the teaching box's pose keys ±P, ±R (TCP held) and TOOL (along a);
//! - [`program`], [`document`]: the Movemaster program language and the document files;
//! - [`runner`]: where a program run is (the teachbox executes its lines);
//! - [`situations`]: the teaching situations (the worked example and its traps, one click away);
//! - [`computation`]: the worked computation (*Rechenweg*) of the last XYZ jog, step by step;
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
pub mod sorting;
pub mod teachbox;
pub mod workspace;

// The unit tests also run as wasm in headless Chromium (`cargo xtask test`).
#[cfg(all(test, target_arch = "wasm32"))]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);
