//! Input → camera: the orbit camera driven by the page's drags, wheel and view presets, in the
//! canvas' physical pixels, and the projection of scene points to canvas pixels for the HTML
//! overlay (Δ label, TCP). The wheel zooms toward a focus point (the TCP: it comes closer and
//! towards the middle of the canvas), not toward the view centre.

use glam::{DVec3, Vec3};
use rm501_render::{
    COMPARISON_ARC_RADIUS_FRACTION, DELTA_ARC_RADIUS_MM, OrbitCamera, SceneInput, TOOL_ARROW_MM,
    ViewPreset,
};
use rm501_teachbox::kinematics::{Geometry, Joints, link_frames};

/// Orbit speed: radians per physical pixel of drag, times the canvas height (a drag over the
/// full height turns the view by half a turn).
pub const ORBIT_RAD_PER_CANVAS_HEIGHT: f32 = std::f32::consts::PI;

/// How much of the view's half-height (and half-width) the arm may fill when the camera keeps
/// it in view: a tenth of the view stays free at each edge (the points are joint centres; the
/// links and housings around them are tens of millimetres thick).
pub const KEEP_IN_VIEW_FILL: f32 = 0.8;

/// The page's camera. While it is a preset's own — not zoomed or panned by hand since —
/// it keeps the arm in view ([`CameraInput::keep_in_view`]).
#[derive(Debug, Clone)]
pub struct CameraInput {
    camera: OrbitCamera,
    /// The distance the last preset set (the camera never comes closer on its own).
    preset_distance_mm: f32,
    /// Whether the camera keeps the arm in view (false once the user zooms or pans).
    follows: bool,
}

impl Default for CameraInput {
    fn default() -> Self {
        let camera = OrbitCamera::default();
        Self {
            camera,
            preset_distance_mm: camera.distance_mm,
            follows: true,
        }
    }
}

impl CameraInput {
    pub fn camera(&self) -> &OrbitCamera {
        &self.camera
    }

    /// A preset view; the camera keeps the arm in view again.
    pub fn preset(&mut self, preset: ViewPreset) {
        self.camera.preset(preset);
        self.preset_distance_mm = self.camera.distance_mm;
        self.follows = true;
    }

    /// Whether the camera keeps the arm in view (a preset's own camera, not zoomed or panned).
    pub fn follows(&self) -> bool {
        self.follows
    }

    /// Sets the distance to the preset's, or farther just as far as needed for every point to
    /// lie inside the view (with [`KEEP_IN_VIEW_FILL`]). A function of the scene alone, not of
    /// the frames drawn (so the overlay's positions are the same on every machine); it changes
    /// smoothly because the arm moves smoothly. Only while [`Self::follows`]: the user's own zoom
    /// or pan stays.
    pub fn keep_in_view(&mut self, points_mm: &[Vec3], aspect: f32) {
        if !self.follows {
            return;
        }
        self.camera.distance_mm = self
            .camera
            .distance_to_show(points_mm, aspect, KEEP_IN_VIEW_FILL)
            .max(self.preset_distance_mm);
    }

    /// A drag of (dx, dy) physical pixels on a canvas `size_px` big: right turns the scene
    /// right, down looks from higher up.
    pub fn orbit(&mut self, dx_px: f64, dy_px: f64, size_px: (u32, u32)) {
        let rad_per_px = ORBIT_RAD_PER_CANVAS_HEIGHT / size_px.1.max(1) as f32;
        self.camera
            .orbit(-(dx_px as f32) * rad_per_px, dy_px as f32 * rad_per_px);
    }

    /// Factor > 1 brings the camera closer (toward the view centre).
    pub fn zoom(&mut self, factor: f64) {
        self.follows = false;
        self.camera.zoom(factor as f32);
    }

    /// Factor > 1 brings the camera closer to `focus_mm` (BKS, mm: the TCP), which moves towards
    /// the middle of the canvas ([`OrbitCamera::zoom_toward`]); the inverse factor zooms back out
    /// the same way.
    pub fn zoom_toward(&mut self, factor: f64, focus_mm: DVec3) {
        self.follows = false;
        self.camera.zoom_toward(factor as f32, focus_mm.as_vec3());
    }

    /// A drag of (dx, dy) physical pixels: the scene follows the pointer.
    pub fn pan(&mut self, dx_px: f64, dy_px: f64, size_px: (u32, u32)) {
        self.follows = false;
        self.camera.pan(dx_px as f32, dy_px as f32, size_px);
    }

    /// Where a point of the scene (BKS, mm) is on the canvas, physical pixels; `None` behind
    /// the camera.
    pub fn project_px(&self, point_mm: DVec3, size_px: (u32, u32)) -> Option<[f64; 2]> {
        self.camera
            .project_to_px(point_mm, size_px)
            .filter(|p| p.is_finite())
            .map(|p| [f64::from(p.x), f64::from(p.y)])
    }
}

/// What the camera keeps in view: the arm's joints and TCP, the tool frame's arrow tips, the
/// TCP's floor point, and the same of the ghost (a move's target) and of the comparison arm;
/// and the Δ construction on the floor (p⁰'s end, both a⁰ arrows, the arc, where the Δ label
/// hangs), which reaches beyond the TCP (a student walk found the a⁰ arrows and the label
/// leaving the view at 1180×820).
pub fn arm_points(scene: &SceneInput) -> Vec<Vec3> {
    let mut points = Vec::with_capacity(40);
    let arms = [
        Some(scene.joints),
        scene.ghost_joints,
        scene.comparison_joints,
    ];
    for joints in arms.into_iter().flatten() {
        push_arm(&mut points, &scene.geometry, &joints);
    }
    let constructions = [
        (scene.correction.as_ref(), DELTA_ARC_RADIUS_MM),
        (
            scene.comparison_correction.as_ref(),
            DELTA_ARC_RADIUS_MM * COMPARISON_ARC_RADIUS_FRACTION,
        ),
    ];
    for (overlay, radius_mm) in constructions {
        let Some(overlay) = overlay else { continue };
        points.extend(
            overlay
                .extent_points_mm(radius_mm)
                .into_iter()
                .map(|p| Vec3::new(p.x as f32, p.y as f32, 0.0)),
        );
        points.push(overlay.delta_label_mm().as_vec3());
    }
    points
}

fn push_arm(points: &mut Vec<Vec3>, geometry: &Geometry, joints: &Joints) {
    let frames = link_frames(geometry, joints);
    for frame in [
        frames.shoulder,
        frames.elbow,
        frames.wrist,
        frames.flange,
        frames.tool,
    ] {
        points.push(frame.translation.as_vec3());
    }
    let tcp = frames.tool.translation.as_vec3();
    points.push(Vec3::new(tcp.x, tcp.y, 0.0));
    // The tool frame's arrows n, o, a at the TCP.
    let rotation = frames.tool.matrix3.as_mat3();
    for axis in [rotation.x_axis, rotation.y_axis, rotation.z_axis] {
        points.push(tcp + axis * TOOL_ARROW_MM);
    }
}
