//! The orbit camera of the 3D view: a target point, yaw/pitch around it, a distance, and the
//! view presets (perspective, top, front, side). World frame = BKS: z up, millimetres.
//!
//! Rendering is f32; the only f64 that comes in is a point to project for an HTML label.

use glam::{DVec3, Mat4, Vec2, Vec3};

/// Nearest distance to the target the camera may zoom to, mm.
pub const MIN_DISTANCE_MM: f32 = 150.0;
/// How far (mm, per axis) panning may move the orbit centre from the origin.
pub const MAX_PAN_MM: f32 = 5_000.0;
/// Farthest distance from the target, mm.
pub const MAX_DISTANCE_MM: f32 = 20_000.0;
/// Pitch limits, radians: from slightly below the table up to looking straight down.
pub const MIN_PITCH_RAD: f32 = -0.35;
/// Looking straight down (the top view).
pub const MAX_PITCH_RAD: f32 = std::f32::consts::FRAC_PI_2;
/// Near clip plane, mm.
pub const NEAR_MM: f32 = 20.0;
/// Far clip plane, mm.
pub const FAR_MM: f32 = 40_000.0;

/// The fixed views a user can jump to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViewPreset {
    /// Oblique view from front-right and above: the default.
    Perspective,
    /// Looking down −z, x to the right and y up on screen: where p⁰ and a⁰ read best.
    Top,
    /// Looking along +y (camera on −y): the x–z plane, the arm plane at θ1 = 0.
    Front,
    /// Looking along −x (camera on +x): the y–z plane.
    Side,
}

impl From<rm501_teachbox::page::View> for ViewPreset {
    fn from(view: rm501_teachbox::page::View) -> Self {
        use rm501_teachbox::page::View;
        match view {
            View::Perspective => Self::Perspective,
            View::Top => Self::Top,
            View::Front => Self::Front,
            View::Side => Self::Side,
        }
    }
}

/// An orbit camera: `eye = target + distance · (cos p cos y, cos p sin y, sin p)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitCamera {
    /// The point orbited around and looked at, mm in BKS.
    pub target_mm: Vec3,
    /// Azimuth of the eye around the target, radians, counter-clockwise from +x seen from above.
    pub yaw_rad: f32,
    /// Elevation of the eye above the target's horizontal plane, radians.
    pub pitch_rad: f32,
    /// Eye–target distance, mm.
    pub distance_mm: f32,
    /// Vertical field of view, radians.
    pub fov_y_rad: f32,
}

impl Default for OrbitCamera {
    fn default() -> Self {
        Self::from_preset(ViewPreset::Perspective)
    }
}

impl OrbitCamera {
    /// A camera set to one of the presets.
    pub fn from_preset(preset: ViewPreset) -> Self {
        let mut camera = Self {
            target_mm: Vec3::ZERO,
            yaw_rad: 0.0,
            pitch_rad: 0.0,
            distance_mm: 1.0,
            fov_y_rad: 40f32.to_radians(),
        };
        camera.preset(preset);
        camera
    }

    /// Jump to a preset view (target, angles and distance).
    pub fn preset(&mut self, preset: ViewPreset) {
        let deg = f32::to_radians;
        let (target_mm, yaw_rad, pitch_rad, distance_mm) = match preset {
            ViewPreset::Perspective => {
                (Vec3::new(190.0, 0.0, 170.0), deg(-55.0), deg(24.0), 1250.0)
            }
            ViewPreset::Top => (
                Vec3::new(150.0, 0.0, 0.0),
                deg(-90.0),
                MAX_PITCH_RAD,
                1500.0,
            ),
            ViewPreset::Front => (Vec3::new(170.0, 0.0, 260.0), deg(-90.0), 0.0, 1500.0),
            ViewPreset::Side => (Vec3::new(0.0, 0.0, 260.0), 0.0, 0.0, 1500.0),
        };
        *self = Self {
            target_mm,
            yaw_rad,
            pitch_rad,
            distance_mm,
            ..*self
        };
    }

    /// Turn around the target: yaw and pitch changes in radians (pitch is clamped).
    pub fn orbit(&mut self, d_yaw_rad: f32, d_pitch_rad: f32) {
        if d_yaw_rad.is_finite() {
            self.yaw_rad = (self.yaw_rad + d_yaw_rad).rem_euclid(std::f32::consts::TAU);
        }
        if d_pitch_rad.is_finite() {
            self.pitch_rad = (self.pitch_rad + d_pitch_rad).clamp(MIN_PITCH_RAD, MAX_PITCH_RAD);
        }
    }

    /// Zoom: `factor > 1` brings the eye closer (the scene looks `factor` times larger).
    /// Non-positive or non-finite factors are ignored.
    pub fn zoom(&mut self, factor: f32) {
        if factor.is_finite() && factor > 0.0 {
            self.distance_mm = (self.distance_mm / factor).clamp(MIN_DISTANCE_MM, MAX_DISTANCE_MM);
        }
    }

    /// Zoom toward `focus_mm` (the TCP) instead of the view centre: `factor > 1` brings the eye
    /// closer and the focus along — its offset from the middle of the screen shrinks by about the
    /// same factor as the distance (the orbit centre moves towards the focus by the factor
    /// squared), so a few notches in put the TCP in the middle, large, and orbiting then turns
    /// about it. Zooming out by the inverse factor undoes it exactly (until a distance or pan
    /// bound clamps). Non-positive or non-finite factors and a non-finite focus are ignored.
    pub fn zoom_toward(&mut self, factor: f32, focus_mm: Vec3) {
        if !(factor.is_finite() && factor > 0.0 && focus_mm.is_finite()) {
            return;
        }
        let distance_mm = (self.distance_mm / factor).clamp(MIN_DISTANCE_MM, MAX_DISTANCE_MM);
        // The factor actually applied once the distance is clamped.
        let shrink = distance_mm / self.distance_mm;
        let target_mm = focus_mm + (self.target_mm - focus_mm) * (shrink * shrink);
        self.distance_mm = distance_mm;
        self.target_mm = target_mm.clamp(Vec3::splat(-MAX_PAN_MM), Vec3::splat(MAX_PAN_MM));
    }

    /// A camera looking straight down (x right, y up on the screen, as [`ViewPreset::Top`]) at
    /// `centre_mm` on the table, from `height_mm` above it, whose view is `half_extent_mm` wide
    /// either side of the centre in its shorter screen direction (`aspect` = width / height).
    /// With a large height the view is nearly orthographic: a top-view inset.
    pub fn looking_down(centre_mm: Vec3, half_extent_mm: f32, height_mm: f32, aspect: f32) -> Self {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        // The vertical half extent that makes the shorter side `half_extent_mm`.
        let half_height_mm = if aspect >= 1.0 {
            half_extent_mm
        } else {
            half_extent_mm / aspect
        };
        Self {
            target_mm: centre_mm,
            yaw_rad: -std::f32::consts::FRAC_PI_2,
            pitch_rad: MAX_PITCH_RAD,
            distance_mm: height_mm,
            fov_y_rad: 2.0 * (half_height_mm / height_mm).atan(),
        }
    }

    /// Pan by a mouse drag of (`dx_px`, `dy_px`) screen pixels (y down) in a viewport of
    /// `size_px`: the point under the cursor at the target's depth follows the cursor.
    pub fn pan(&mut self, dx_px: f32, dy_px: f32, size_px: (u32, u32)) {
        if !(dx_px.is_finite() && dy_px.is_finite()) || size_px.1 == 0 {
            return;
        }
        let mm_per_px = 2.0 * self.distance_mm * (self.fov_y_rad * 0.5).tan() / size_px.1 as f32;
        let (right, up) = (self.right_dir(), self.up_dir());
        let moved = self.target_mm + (-right * dx_px + up * dy_px) * mm_per_px;
        // Keep the orbit centre near the robot: a runaway pan must not overflow to ∞ (a NaN view).
        self.target_mm = moved.clamp(Vec3::splat(-MAX_PAN_MM), Vec3::splat(MAX_PAN_MM));
    }

    /// Unit vector from the target to the eye.
    fn backward_dir(&self) -> Vec3 {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        Vec3::new(cp * cy, cp * sy, sp)
    }

    /// Screen-up direction in the world: perpendicular to the view direction, well defined
    /// even when looking straight down.
    fn up_dir(&self) -> Vec3 {
        let (sy, cy) = self.yaw_rad.sin_cos();
        let (sp, cp) = self.pitch_rad.sin_cos();
        Vec3::new(-sp * cy, -sp * sy, cp)
    }

    /// Screen-right direction in the world.
    fn right_dir(&self) -> Vec3 {
        (-self.backward_dir()).cross(self.up_dir())
    }

    /// The smallest eye–target distance at which every point (BKS, mm) lies within `fill` of the
    /// view's half-height and half-width (0 < `fill` ≤ 1; 0.9 leaves a tenth as margin) for
    /// `aspect` = width / height, with the direction, target and field of view as they are. A
    /// point at depth z beside the view axis at (x, y) needs the distance d with
    /// |y| ≤ tan(fov/2)·fill·(d + z) and |x| ≤ the same · aspect. Non-finite points are
    /// skipped; the result is clamped to [`MIN_DISTANCE_MM`] … [`MAX_DISTANCE_MM`].
    pub fn distance_to_show(&self, points_mm: &[Vec3], aspect: f32, fill: f32) -> f32 {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let fill = if fill.is_finite() && fill > 0.0 {
            fill.min(1.0)
        } else {
            1.0
        };
        let half_height = (self.fov_y_rad * 0.5).tan() * fill;
        let (right, up, forward) = (self.right_dir(), self.up_dir(), -self.backward_dir());
        let mut needed = MIN_DISTANCE_MM;
        for point in points_mm.iter().filter(|p| p.is_finite()) {
            let offset = *point - self.target_mm;
            let (x, y, z) = (offset.dot(right), offset.dot(up), offset.dot(forward));
            let across = (y.abs() / half_height).max(x.abs() / (half_height * aspect));
            // In front of the near plane too: a point just beside the eye needs NEAR_MM.
            needed = needed.max(across - z).max(NEAR_MM - z);
        }
        needed.min(MAX_DISTANCE_MM)
    }

    /// Eye position, mm in BKS.
    pub fn eye_mm(&self) -> Vec3 {
        self.target_mm + self.backward_dir() * self.distance_mm
    }

    /// `clip_from_world`: view then perspective projection with 0..1 depth (wgpu's convention).
    /// A non-positive or non-finite `aspect` is treated as 1.
    pub fn view_proj(&self, aspect: f32) -> Mat4 {
        let aspect = if aspect.is_finite() && aspect > 0.0 {
            aspect
        } else {
            1.0
        };
        let view =
            glam::camera::rh::view::look_at_mat4(self.eye_mm(), self.target_mm, self.up_dir());
        let proj =
            glam::camera::rh::proj::directx::perspective(self.fov_y_rad, aspect, NEAR_MM, FAR_MM);
        proj * view
    }

    /// Where a BKS point (mm) lands in a viewport of `size_px`, in pixels from the top-left
    /// corner (y down). `None` when the point is behind the eye or the viewport is empty; the
    /// result may lie outside the viewport.
    pub fn project_to_px(&self, point_mm: DVec3, size_px: (u32, u32)) -> Option<Vec2> {
        let (width, height) = (size_px.0 as f32, size_px.1 as f32);
        if size_px.0 == 0 || size_px.1 == 0 || !point_mm.is_finite() {
            return None;
        }
        let clip = self.view_proj(width / height) * point_mm.as_vec3().extend(1.0);
        if clip.w <= 1e-6 {
            return None;
        }
        let ndc = clip.truncate() / clip.w;
        Some(Vec2::new(
            (ndc.x + 1.0) * 0.5 * width,
            (1.0 - ndc.y) * 0.5 * height,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test;

    const SIZE_PX: (u32, u32) = (256, 192);

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn distance_to_show_puts_every_point_inside_and_no_farther_than_needed() {
        let aspect = SIZE_PX.0 as f32 / SIZE_PX.1 as f32;
        // A tall arm (straight up), a point behind the target, one off to the side, one below.
        let points = [
            Vec3::new(0.0, 0.0, 900.0),
            Vec3::new(-300.0, 200.0, 250.0),
            Vec3::new(500.0, -400.0, 0.0),
            Vec3::new(100.0, 0.0, -50.0),
        ];
        for preset in [
            ViewPreset::Perspective,
            ViewPreset::Top,
            ViewPreset::Front,
            ViewPreset::Side,
        ] {
            let mut camera = OrbitCamera::from_preset(preset);
            let d = camera.distance_to_show(&points, aspect, 0.9);
            camera.distance_mm = d;
            for p in points {
                let px = camera.project_to_px(p.as_dvec3(), SIZE_PX);
                assert!(px.is_some_and(inside), "{preset:?}: {p} at {px:?}, d = {d}");
            }
            // Tight: a little closer, some point leaves the 90 % box.
            camera.distance_mm = d * 0.97;
            let box_ok = |px: Vec2| {
                let (cx, cy) = (SIZE_PX.0 as f32 / 2.0, SIZE_PX.1 as f32 / 2.0);
                (px.x - cx).abs() <= 0.9 * cx + 0.01 && (px.y - cy).abs() <= 0.9 * cy + 0.01
            };
            assert!(
                points.iter().any(|p| !camera
                    .project_to_px(p.as_dvec3(), SIZE_PX)
                    .is_some_and(box_ok)),
                "{preset:?}: d = {d} is farther than needed"
            );
        }
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn distance_to_show_takes_bad_input_calmly() {
        let camera = OrbitCamera::default();
        assert_eq!(camera.distance_to_show(&[], 1.5, 0.9), MIN_DISTANCE_MM);
        let far = camera.distance_to_show(&[Vec3::new(1e9, 0.0, 0.0)], 1.5, 0.9);
        assert_eq!(far, MAX_DISTANCE_MM);
        let nan =
            camera.distance_to_show(&[Vec3::NAN, Vec3::new(0.0, 0.0, 900.0)], f32::NAN, f32::NAN);
        assert!(nan.is_finite() && nan > MIN_DISTANCE_MM, "{nan}");
    }

    fn inside(p: Vec2) -> bool {
        p.x >= 0.0 && p.y >= 0.0 && p.x < SIZE_PX.0 as f32 && p.y < SIZE_PX.1 as f32
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn origin_projects_inside_the_viewport_for_every_preset() {
        for preset in [
            ViewPreset::Perspective,
            ViewPreset::Top,
            ViewPreset::Front,
            ViewPreset::Side,
        ] {
            let camera = OrbitCamera::from_preset(preset);
            let origin_px = camera.project_to_px(DVec3::ZERO, SIZE_PX);
            assert!(
                origin_px.is_some_and(inside),
                "{preset:?}: origin at {origin_px:?}"
            );
        }
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn top_preset_looks_down_with_x_right_and_y_up() {
        let camera = OrbitCamera::from_preset(ViewPreset::Top);
        let view_dir = (camera.target_mm - camera.eye_mm()).normalize();
        assert!(
            (view_dir - Vec3::NEG_Z).length() < 1e-5,
            "view direction {view_dir}"
        );
        let project = |p: DVec3| {
            camera
                .project_to_px(p, SIZE_PX)
                .expect("in front of the eye")
        };
        let origin = project(DVec3::ZERO);
        let plus_x = project(DVec3::new(100.0, 0.0, 0.0));
        let plus_y = project(DVec3::new(0.0, 100.0, 0.0));
        assert!(
            plus_x.x > origin.x + 5.0 && (plus_x.y - origin.y).abs() < 0.5,
            "+x goes right"
        );
        assert!(
            plus_y.y < origin.y - 5.0 && (plus_y.x - origin.x).abs() < 0.5,
            "+y goes up"
        );
        // A point above the table lies nearer the eye: further from the centre in perspective.
        let floor = project(DVec3::new(400.0, 0.0, 0.0));
        let above = project(DVec3::new(400.0, 0.0, 300.0));
        assert!((above.y - origin.y).abs() < 0.5 && above.x > floor.x + 1.0);
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn depth_is_zero_to_one_and_z_is_up_in_the_front_view() {
        let camera = OrbitCamera::from_preset(ViewPreset::Front);
        let aspect = SIZE_PX.0 as f32 / SIZE_PX.1 as f32;
        let clip = camera.view_proj(aspect) * camera.target_mm.extend(1.0);
        let depth = clip.z / clip.w;
        assert!(depth > 0.0 && depth < 1.0, "depth {depth}");
        let low = camera
            .project_to_px(DVec3::new(0.0, 0.0, 0.0), SIZE_PX)
            .expect("visible");
        let high = camera
            .project_to_px(DVec3::new(0.0, 0.0, 400.0), SIZE_PX)
            .expect("visible");
        assert!(high.y < low.y - 10.0, "z up on screen: {low} → {high}");
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn orbit_zoom_pan_stay_bounded_and_ignore_garbage() {
        let mut camera = OrbitCamera::default();
        camera.orbit(0.0, 10.0);
        assert_eq!(camera.pitch_rad, MAX_PITCH_RAD);
        camera.orbit(f32::NAN, f32::INFINITY);
        assert_eq!(camera.pitch_rad, MAX_PITCH_RAD);
        camera.zoom(1e9);
        assert_eq!(camera.distance_mm, MIN_DISTANCE_MM);
        camera.zoom(-1.0);
        camera.zoom(0.0);
        assert_eq!(camera.distance_mm, MIN_DISTANCE_MM);
        camera.preset(ViewPreset::Top);
        let before = camera.target_mm;
        camera.pan(10.0, 0.0, SIZE_PX);
        assert!(
            camera.target_mm.x < before.x,
            "drag right moves the target left (−x in top view)"
        );
        camera.pan(f32::NAN, 0.0, (0, 0));
        assert!(camera.target_mm.is_finite());
        assert!(camera.view_proj(f32::NAN).is_finite());
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn zoom_toward_brings_the_focus_closer_and_to_the_middle() {
        let middle = Vec2::new(SIZE_PX.0 as f32, SIZE_PX.1 as f32) * 0.5;
        for preset in [ViewPreset::Perspective, ViewPreset::Top, ViewPreset::Front] {
            let mut camera = OrbitCamera::from_preset(preset);
            // The worked example's TCP, off the view centre.
            let tcp = Vec3::new(377.5, 20.0, 254.3);
            let on_screen = |camera: &OrbitCamera| {
                camera
                    .project_to_px(tcp.as_dvec3(), SIZE_PX)
                    .expect("visible")
            };
            let before = on_screen(&camera).distance(middle);
            let distance = camera.eye_mm().distance(tcp);
            camera.zoom_toward(2.0, tcp);
            let after = on_screen(&camera).distance(middle);
            assert!(
                after < 0.75 * before && after > 0.25 * before,
                "{preset:?}: the TCP {before} px from the middle, then {after} px"
            );
            let closer = camera.eye_mm().distance(tcp);
            assert!(
                closer < 0.6 * distance,
                "{preset:?}: {distance} → {closer} mm"
            );
            // A few notches more put it in the middle.
            for _ in 0..4 {
                camera.zoom_toward(1.25, tcp);
            }
            assert!(on_screen(&camera).distance(middle) < 0.3 * before);
            // Zooming out again undoes it.
            for _ in 0..4 {
                camera.zoom_toward(0.8, tcp);
            }
            camera.zoom_toward(0.5, tcp);
            let plain = OrbitCamera::from_preset(preset);
            assert!(camera.target_mm.distance(plain.target_mm) < 0.05);
            assert!((camera.distance_mm - plain.distance_mm).abs() < 0.05);
        }
        // Garbage is ignored; the nearest distance clamps the factor actually applied.
        let mut camera = OrbitCamera::from_preset(ViewPreset::Top);
        let before = camera;
        camera.zoom_toward(f32::NAN, Vec3::ZERO);
        camera.zoom_toward(2.0, Vec3::splat(f32::INFINITY));
        camera.zoom_toward(-1.0, Vec3::ZERO);
        assert_eq!(camera, before);
        let tcp = Vec3::new(377.5, 20.0, 0.0);
        camera.zoom_toward(1e9, tcp);
        assert_eq!(camera.distance_mm, MIN_DISTANCE_MM);
        assert!(camera.target_mm.distance(tcp) < 5.0, "{}", camera.target_mm);
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn looking_down_frames_the_half_extent() {
        let centre = Vec3::new(400.0, 50.0, 0.0);
        for (size, aspect) in [((200, 200), 1.0), ((300, 150), 2.0), ((150, 300), 0.5)] {
            let camera = OrbitCamera::looking_down(centre, 120.0, 3000.0, aspect);
            let project = |dx: f64, dy: f64| {
                camera
                    .project_to_px(DVec3::new(400.0 + dx, 50.0 + dy, 0.0), size)
                    .expect("visible")
            };
            let middle = project(0.0, 0.0);
            assert!((middle.x - size.0 as f32 / 2.0).abs() < 0.01);
            // 120 mm either side reach the edge of the shorter side exactly.
            let short_px = size.0.min(size.1) as f32;
            let (right, up) = (project(120.0, 0.0), project(0.0, 120.0));
            let reach = if size.0 <= size.1 {
                right.x - middle.x
            } else {
                middle.y - up.y
            };
            assert!((reach - short_px / 2.0).abs() < 0.01, "{size:?}: {reach}");
            assert!(right.x > middle.x && up.y < middle.y, "x right, y up");
        }
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn runaway_pan_stays_finite() {
        let mut camera = OrbitCamera::from_preset(ViewPreset::Perspective);
        for _ in 0..10 {
            camera.pan(1e38, -1e38, (256, 192));
        }
        assert!(camera.view_proj(1.5).is_finite());
    }
}
