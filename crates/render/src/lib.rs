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
//! - the construction of the Δ correction, drawn *on top of everything* (its own pass after the
//!   depth buffer is cleared: the arm, its gripper and the tool-frame arrows never cover it) and
//!   lying on the table: p⁰ (magenta arrow from the origin to the TCP's floor point), a⁰ (blue
//!   arrow from that floor point, [`A0_ARROW_MM_PER_UNIT`] per unit of |a⁰|: comparable to p⁰),
//!   a dashed drop line TCP → floor (in the scene); the BKS axes also show faintly through the
//!   robot (an x-ray pass without depth test);
//! - with a [`CorrectionOverlay`]: at p⁰_new the a⁰ before the correction (pale lavender, dashed), the a⁰
//!   after it (bright cyan), thin rays along both out to the Δ arc, the arc itself (yellow, thick,
//!   at [`DELTA_ARC_RADIUS_MM`] whatever Δ is, so a 3° Δ opens by 21 mm there) and, for
//!   |Δ| ≤ [`DELTA_WEDGE_MAX_DEG`], the wedge between the rays filled translucent yellow; the
//!   would-be correction of a refused jog ([`CorrectionOverlay::refused`]) has its a⁰ after and
//!   its arc dashed red instead, and no wedge;
//! - with a correction, unless the camera looks down already, a top-view inset in the top-right
//!   corner ([`TopInset`]): the construction from straight above, fitted to the inset;
//! - the comparison arm ([`SceneInput::comparison_joints`], translucent orange, only the links from
//!   the first joint that differs from the main arm on) and its correction
//!   ([`SceneInput::comparison_correction`]: its a⁰ after the correction and its Δ arc in orange,
//!   at [`COMPARISON_ARC_RADIUS_FRACTION`] of the main arc's radius);
//! - the ghost robot (translucent blue) at `ghost_joints`, drawn after everything opaque, its
//!   gripper as open as the robot's;
//! - the TCP path of the last move (orange tubes) and the straight start → target line (teal).
//!
//! Architecture: four unit meshes (box, cylinder, cone, sphere) + one instance vertex buffer
//! (model matrix + colour per instance, rebuilt every frame on the CPU) + a camera uniform per
//! view (the main one, the inset's), and a line list for the grid; 4× MSAA, 24-bit depth. One
//! render pass per view, each drawing the layers in order: opaque, comparison arm (depth, then
//! colour), ghost, x-ray, then the construction without depth test. Nothing needs storage
//! buffers or compute, so it runs within `wgpu::Limits::downlevel_webgl2_defaults()`. This
//! module never touches the DOM: the web adapter creates surface, device and queue and calls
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
//! camera.zoom_toward(1.2, glam::Vec3::new(377.5, 0.0, 254.3)); // the wheel, toward the TCP
//! // Every frame (immediate mode): build the input and draw; the HTML Δ label goes to
//! // `camera.project_to_px(point_mm, size_px)`.
//! let scene = SceneInput::new(Geometry::default(), Joints::ZERO);
//! renderer.render(device, queue, view, size_px, &scene, &camera);
//! # }
//! ```

mod camera;
mod inset;
mod mesh;
mod renderer;
mod scene;
mod snapshot;

pub use camera::{OrbitCamera, ViewPreset};
pub use inset::{InsetView, TopInset};
pub use renderer::{
    DEFAULT_SAMPLE_COUNT, DEPTH_FORMAT, OFFSCREEN_FORMAT, Renderer, render_offscreen_rgba,
};
pub use scene::{
    A0_ARROW_MM_PER_UNIT, GRIPPER_CLOSED_GAP_MM, GRIPPER_OPEN_GAP_MM, SceneInstances,
    TOOL_ARROW_MM, finger_tips_mm, gripper_gap_mm, palette,
};
pub use snapshot::{comparison, correction_overlay, gripper_opening, scene_input};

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
    /// A second arm beside the main one, for the comparison of the task's literal Δ with the
    /// corrected Δ: the same jog under the other policy. Drawn translucent orange, and only from
    /// the first joint on that differs from [`Self::joints`] by more than
    /// [`COMPARISON_SAME_JOINT_RAD`] (nothing when none does).
    pub comparison_joints: Option<Joints>,
    /// The Δ correction of the comparison arm's jog: its a⁰ after the correction and its Δ arc,
    /// in orange, at p⁰_new beside the main construction.
    pub comparison_correction: Option<CorrectionOverlay>,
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
    /// Just the robot at `joints` with its gripper open: no ghost, overlay, comparison or path.
    pub fn new(geometry: Geometry, joints: Joints) -> Self {
        Self {
            geometry,
            joints,
            ghost_joints: None,
            correction: None,
            comparison_joints: None,
            comparison_correction: None,
            tcp_path_mm: Vec::new(),
            straight_line_mm: None,
            gripper_opening: 1.0,
        }
    }

    /// The comparison arm as drawn: [`Self::comparison_joints`] unless every joint equals the
    /// main arm's (within [`COMPARISON_SAME_JOINT_RAD`]), with the index (0 = θ1) of the first
    /// joint that differs — the links before it are the main arm's and are not drawn again.
    pub fn comparison_arm(&self) -> Option<(Joints, usize)> {
        let comparison = self.comparison_joints?;
        let first = self
            .joints
            .rad()
            .iter()
            .zip(comparison.rad())
            .position(|(main, other)| (main - other).abs() > COMPARISON_SAME_JOINT_RAD)?;
        Some((comparison, first))
    }
}

impl Default for SceneInput {
    fn default() -> Self {
        Self::new(Geometry::default(), Joints::ZERO)
    }
}

/// Two joint angles closer than this (radians, 10⁻⁴ ≈ 0.006°) count as the same for the
/// comparison arm: a link whose joints all agree with the main arm's is not drawn twice.
pub const COMPARISON_SAME_JOINT_RAD: f64 = 1e-4;

/// The Δ correction of an XYZ jog, drawn on the table around the new TCP floor point.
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
    /// The would-be correction of a refused XYZ jog (the arm stayed): its a⁰ after and its arc
    /// are drawn dashed in red, without the wedge.
    pub refused: bool,
}

/// Height above the table of the Δ arc (and the HTML Δ label at its end), mm. The construction
/// is drawn on top of the scene whatever its height; the heights only stack its parts (the arc
/// above the a⁰ arrows, the a⁰ arrows above p⁰) and keep it on the table in an oblique view.
pub const DELTA_ARC_LIFT_MM: f64 = 14.0;
/// The tips of the drawn BKS axes x, y, z, mm (x and y 4 mm above the table top): where the
/// page writes the axes' letters.
pub const BASE_AXIS_TIPS_MM: [[f32; 3]; 3] =
    [[330.0, 0.0, 4.0], [0.0, 330.0, 4.0], [0.0, 0.0, 430.0]];
/// Radius of the Δ arc, mm, whatever Δ and |a⁰| are: large, so that a small Δ opens visibly
/// (3° → 21 mm of arc, about 15 px in a 1280×800 top view); the rays of both a⁰ run out to it.
pub const DELTA_ARC_RADIUS_MM: f64 = 400.0;
/// Up to this |Δ| (degrees) the wedge between the two rays is filled (a small angle reads as a
/// sliver; a large one is plain from the arc and would cover the table).
pub const DELTA_WEDGE_MAX_DEG: f64 = 45.0;
/// The comparison arm's Δ arc, as a fraction of [`DELTA_ARC_RADIUS_MM`] (inside the main arc, so
/// the two never lie on each other).
pub const COMPARISON_ARC_RADIUS_FRACTION: f64 = 0.72;

impl CorrectionOverlay {
    /// Centre (at p⁰_new, [`DELTA_ARC_LIFT_MM`] above the table) and radius (mm) of the drawn
    /// Δ arc.
    pub fn arc_centre_and_radius_mm(&self) -> (DVec3, f64) {
        (
            self.p0_new_mm.extend(DELTA_ARC_LIFT_MM),
            DELTA_ARC_RADIUS_MM,
        )
    }

    /// Where the drawn Δ arc ends (BKS mm): the place for the HTML Δ label, to project with
    /// [`OrbitCamera::project_to_px`]. The arc's centre when a⁰ is (nearly) zero.
    pub fn delta_label_mm(&self) -> DVec3 {
        let (centre, radius_mm) = self.arc_centre_and_radius_mm();
        self.arc_end_mm(centre, radius_mm).unwrap_or(centre)
    }

    /// The point at angle Δ along an arc of `radius_mm` about `centre` that starts on the
    /// uncorrected a⁰; `None` when a⁰ is (nearly) zero or not finite.
    fn arc_end_mm(&self, centre: DVec3, radius_mm: f64) -> Option<DVec3> {
        let uncorrected = self.a0_uncorrected;
        if !(uncorrected.is_finite()
            && uncorrected.length() * f64::from(A0_ARROW_MM_PER_UNIT) > 1e-3)
        {
            return None;
        }
        let delta = if self.delta_rad.is_finite() {
            self.delta_rad
        } else {
            0.0
        };
        let angle = uncorrected.y.atan2(uncorrected.x) + delta;
        Some(centre + (DVec2::from_angle(angle) * radius_mm).extend(0.0))
    }

    /// Every point of the drawn construction (apex, arrow tips, arc and ray ends), BKS mm on the
    /// table: what the top-view inset must show.
    pub fn extent_points_mm(&self, radius_mm: f64) -> Vec<DVec2> {
        let apex = self.p0_new_mm;
        let scale = f64::from(A0_ARROW_MM_PER_UNIT);
        let mut points = vec![
            apex,
            apex + self.a0_uncorrected * scale,
            apex + self.a0_corrected * scale,
        ];
        let uncorrected = self.a0_uncorrected;
        if uncorrected.is_finite() && uncorrected.length() * scale > 1e-3 {
            let start = uncorrected.y.atan2(uncorrected.x);
            let delta = if self.delta_rad.is_finite() {
                self.delta_rad
            } else {
                0.0
            };
            let steps = 16;
            points.extend((0..=steps).map(|k| {
                apex + DVec2::from_angle(start + delta * f64::from(k) / f64::from(steps))
                    * radius_mm
            }));
        }
        points.retain(|p| p.is_finite());
        points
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
