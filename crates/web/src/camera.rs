//! Input → camera: the orbit camera driven by the page's drags, wheel and view presets, in the
//! canvas' physical pixels, and the projection of scene points to canvas pixels for the HTML
//! overlay (Δ label, TCP). The wheel zooms toward a focus point (the TCP: it comes closer and
//! towards the middle of the canvas), not toward the view centre.

use glam::DVec3;
use rm501_render::{OrbitCamera, ViewPreset};

/// Orbit speed: radians per physical pixel of drag, times the canvas height (a drag over the
/// full height turns the view by half a turn).
pub const ORBIT_RAD_PER_CANVAS_HEIGHT: f32 = std::f32::consts::PI;

/// The page's camera.
#[derive(Debug, Clone, Default)]
pub struct CameraInput {
    camera: OrbitCamera,
}

impl CameraInput {
    pub fn camera(&self) -> &OrbitCamera {
        &self.camera
    }

    pub fn preset(&mut self, preset: ViewPreset) {
        self.camera.preset(preset);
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
        self.camera.zoom(factor as f32);
    }

    /// Factor > 1 brings the camera closer to `focus_mm` (BKS, mm: the TCP), which moves towards
    /// the middle of the canvas ([`OrbitCamera::zoom_toward`]); the inverse factor zooms back out
    /// the same way.
    pub fn zoom_toward(&mut self, factor: f64, focus_mm: DVec3) {
        self.camera.zoom_toward(factor as f32, focus_mm.as_vec3());
    }

    /// A drag of (dx, dy) physical pixels: the scene follows the pointer.
    pub fn pan(&mut self, dx_px: f64, dy_px: f64, size_px: (u32, u32)) {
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
