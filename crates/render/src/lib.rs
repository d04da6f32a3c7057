//! The wgpu 3D view of the RM-501 (crate `rm501-render`): turns a core [`Snapshot`] (through
//! [`scene_input`]) or any [`SceneInput`] into GPU work.
//!
//! What a frame shows, world = BKS (z up, mm):
//! - the table (plane z = 0, a 1 m square with a 50 mm grid) and the BKS axes at the origin:
//!   **x red, y green, z blue**;
//! - the robot with its real link lengths, posed by [`rm501_teachbox::kinematics::link_frames`]: dark
//!   base plate, cream base column and shoulder block, dark joint axles, cream upper arm and
//!   forearm with orange stripes, blue wrist roll housing, and under it a two-finger parallel
//!   gripper: a dark palm along n and two metal jaws symmetric about a, closing along n (in the
//!   arm's plane at θ5 = 0) and turning with θ5 roll, that end at the TCP and stand
//!   [`gripper_gap_mm`] apart at the tips — from
//!   [`GRIPPER_CLOSED_GAP_MM`] closed to [`GRIPPER_OPEN_GAP_MM`] open, linear in
//!   [`SceneInput::gripper_opening`] ([`finger_tips_mm`] says where the tips are);
//! - the tool frame at the TCP as three arrows: **n red, o green, a blue**, and a yellow TCP dot;
//! - on the floor: p⁰ (magenta arrow from the origin to the TCP's floor point), a⁰ (blue arrow
//!   from that floor point, 200 mm per unit of |a⁰|), a dashed drop line TCP → floor; the BKS
//!   axes and p⁰ also show faintly through the robot (an x-ray pass without depth test), since
//!   the arm always stands right above p⁰;
//! - with a [`CorrectionOverlay`]: the uncorrected a⁰ (grey, dashed), the corrected a⁰ (bright
//!   cyan), both from p⁰_new, and the Δ arc between them (yellow);
//! - the ghost robot (translucent blue) at `ghost_joints`, drawn after everything opaque, its
//!   gripper as open as the robot's;
//! - the TCP path of the last move (orange tubes) and the straight start → target line (teal).
//!
//! Architecture: four unit meshes (box, cylinder, cone, sphere) + one instance vertex buffer
//! (model matrix + colour per instance, rebuilt every frame on the CPU) + one camera uniform,
//! and a line list for the grid; 4× MSAA, 24-bit depth. Nothing needs storage buffers or
//! compute, so it runs within `wgpu::Limits::downlevel_webgl2_defaults()`. This module never
//! touches the DOM: the web adapter creates surface, device and queue and calls
//! [`Renderer::render`] once per frame.
//!
//! Kinematics stay f64; the conversion to f32 happens once, in the scene builder.
//!
//! Per frame, from a web adapter that owns surface, device and queue:
//!
//! ```no_run
//! # fn frame(device: &wgpu::Device, queue: &wgpu::Queue, view: &wgpu::TextureView, size_px: (u32, u32)) {
//! use rm501_teachbox::kinematics::{Geometry, Joints};
//! use rm501_render::{OrbitCamera, Renderer, SceneInput, ViewPreset};
//! // Once: the surface's format, 4× MSAA.
//! let mut renderer = Renderer::new(device, wgpu::TextureFormat::Bgra8Unorm, 4);
//! let mut camera = OrbitCamera::from_preset(ViewPreset::Perspective);
//! camera.orbit(0.1, 0.0); // from pointer drags
//! // Every frame (immediate mode): build the input and draw; the HTML Δ label goes to
//! // `camera.project_to_px(point_mm, size_px)`.
//! let scene = SceneInput::new(Geometry::default(), Joints::ZERO);
//! renderer.render(device, queue, view, size_px, &scene, &camera);
//! # }
//! ```

mod camera;
mod mesh;
mod renderer;
mod scene;
mod snapshot;

pub use camera::{OrbitCamera, ViewPreset};
pub use renderer::{
    DEFAULT_SAMPLE_COUNT, DEPTH_FORMAT, OFFSCREEN_FORMAT, Renderer, render_offscreen_rgba,
};
pub use scene::{
    A0_ARROW_MM_PER_UNIT, GRIPPER_CLOSED_GAP_MM, GRIPPER_OPEN_GAP_MM, finger_tips_mm,
    gripper_gap_mm, palette,
};
pub use snapshot::{correction_overlay, gripper_opening, scene_input};

#[doc(no_inline)]
pub use rm501_teachbox::teachbox::Snapshot;

use glam::{DVec2, DVec3};
use rm501_teachbox::kinematics::{Geometry, Joints};
use std::fmt;

/// Everything one frame draws, in domain types (f64, mm, radians). Decoupled from the teachbox.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneInput {
    /// Link lengths (and tool length) of the robot.
    pub geometry: Geometry,
    /// The current pose.
    pub joints: Joints,
    /// Target of a running or planned move, drawn translucent.
    pub ghost_joints: Option<Joints>,
    /// Δ correction of the last/current XYZ jog.
    pub correction: Option<CorrectionOverlay>,
    /// TCP path of the last move (joint-interpolated: curved), BKS mm.
    pub tcp_path_mm: Vec<DVec3>,
    /// Start → target TCP straight line, BKS mm, for comparison with the path.
    pub straight_line_mm: Option<(DVec3, DVec3)>,
    /// How far the gripper is open: 0 closed … 1 fully open (the core's animated
    /// `Snapshot::gripper_opening`); the finger gap is linear in it ([`gripper_gap_mm`]).
    /// Values outside 0…1 are drawn clamped, NaN as open. The ghost shows the same opening.
    pub gripper_opening: f32,
}

impl SceneInput {
    /// Just the robot at `joints` with its gripper open: no ghost, overlay or path.
    pub fn new(geometry: Geometry, joints: Joints) -> Self {
        Self {
            geometry,
            joints,
            ghost_joints: None,
            correction: None,
            tcp_path_mm: Vec::new(),
            straight_line_mm: None,
            gripper_opening: 1.0,
        }
    }
}

impl Default for SceneInput {
    fn default() -> Self {
        Self::new(Geometry::default(), Joints::ZERO)
    }
}

/// The Δ correction of an XYZ jog, drawn on the floor around the new TCP floor point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CorrectionOverlay {
    /// p⁰ of the jog's target (x, y of the new TCP), mm.
    pub p0_new_mm: DVec2,
    /// a⁰ before the correction (projection of the unit approach vector: length ≤ 1).
    pub a0_uncorrected: DVec2,
    /// a⁰ after the correction, Rz(Δ)·a⁰.
    pub a0_corrected: DVec2,
    /// Δ, radians (the arc is drawn from the uncorrected a⁰ turning by Δ).
    pub delta_rad: f64,
}

/// Height above the table of the correction overlay's arrows and arc, mm.
pub const DELTA_ARC_LIFT_MM: f64 = 3.0;
/// The Δ arc's radius as a fraction of the shorter a⁰ arrow.
pub const DELTA_ARC_RADIUS_FRACTION: f64 = 0.72;
/// Smallest Δ arc radius, mm (a nearly vertical tool has tiny a⁰ arrows).
pub const DELTA_ARC_MIN_RADIUS_MM: f64 = 40.0;

impl CorrectionOverlay {
    /// Centre (at p⁰_new, [`DELTA_ARC_LIFT_MM`] above the table) and radius (mm) of the drawn
    /// Δ arc.
    pub fn arc_centre_and_radius_mm(&self) -> (DVec3, f64) {
        let scale = f64::from(A0_ARROW_MM_PER_UNIT);
        let shorter_mm =
            (self.a0_uncorrected.length() * scale).min(self.a0_corrected.length() * scale);
        let radius_mm = (DELTA_ARC_RADIUS_FRACTION * shorter_mm).max(DELTA_ARC_MIN_RADIUS_MM);
        (self.p0_new_mm.extend(DELTA_ARC_LIFT_MM), radius_mm)
    }

    /// Where the drawn Δ arc ends (BKS mm): the place for the HTML Δ label, to project with
    /// [`OrbitCamera::project_to_px`]. The arc's centre when a⁰ is (nearly) zero.
    pub fn delta_label_mm(&self) -> DVec3 {
        let (centre, radius_mm) = self.arc_centre_and_radius_mm();
        let uncorrected = self.a0_uncorrected;
        if !(uncorrected.is_finite()
            && uncorrected.length() * f64::from(A0_ARROW_MM_PER_UNIT) > 1e-3)
        {
            return centre;
        }
        let delta = if self.delta_rad.is_finite() {
            self.delta_rad
        } else {
            0.0
        };
        let angle = uncorrected.y.atan2(uncorrected.x) + delta;
        centre + (DVec2::from_angle(angle) * radius_mm).extend(0.0)
    }
}

/// Why an offscreen frame could not be produced.
#[derive(Debug, Clone, PartialEq)]
pub enum RenderError {
    /// Width or height is zero.
    EmptyViewport { width: u32, height: u32 },
    /// Width or height exceeds the device's `max_texture_dimension_2d`.
    TooLarge {
        width: u32,
        height: u32,
        max_px: u32,
    },
    /// wgpu reported a validation error while rendering.
    Gpu(String),
    /// Mapping or polling the readback buffer failed.
    Readback(String),
    /// Offscreen readback needs an `Rgba8Unorm(Srgb)` renderer; this one draws another format.
    NotRgba8(wgpu::TextureFormat),
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::EmptyViewport { width, height } => {
                write!(f, "cannot render an empty viewport of {width}×{height} px")
            }
            Self::TooLarge {
                width,
                height,
                max_px,
            } => {
                write!(
                    f,
                    "viewport {width}×{height} px exceeds the device limit of {max_px} px"
                )
            }
            Self::Gpu(message) => write!(f, "wgpu validation error: {message}"),
            Self::Readback(message) => write!(f, "reading the frame back failed: {message}"),
            Self::NotRgba8(format) => write!(
                f,
                "offscreen readback needs an RGBA8 renderer, not {format:?}"
            ),
        }
    }
}

impl std::error::Error for RenderError {}
