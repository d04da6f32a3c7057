//! The top-view inset: a second, small viewport in the top-right corner of the frame that shows
//! the Δ construction (p⁰_new, a⁰ before and after, the rays and the arc, and the comparison's)
//! from straight above, fitted to the inset, while the main camera looks from the side (an
//! oblique, front or side view: the construction lies on the table and reads badly there). In the
//! top view itself the main view is the better picture, and there is no inset. The top-right
//! corner: in the oblique views it is sky, and the construction (in front of the arm, low in the
//! frame) stays free. Pure: where it goes and what it looks at, from the scene, the main camera
//! and the frame size.

use crate::{COMPARISON_ARC_RADIUS_FRACTION, DELTA_ARC_RADIUS_MM, OrbitCamera, SceneInput};
use glam::{DVec2, DVec3, Vec3};

/// The inset's side as a fraction of the frame's shorter side.
pub const INSET_SIDE_FRACTION: f32 = 0.44;
/// Room kept free above the inset, as a fraction of the frame's height (the page's backend badge
/// sits in that corner).
pub const INSET_TOP_FRACTION: f32 = 0.09;
/// With the main camera this steep (radians above the horizon, 75°) it looks down already: no
/// inset.
pub const INSET_HIDDEN_ABOVE_PITCH_RAD: f32 = 75.0 * std::f32::consts::PI / 180.0;
/// Below this side (physical px) there is no inset: too small to read, and the frame too.
pub const INSET_MIN_SIDE_PX: u32 = 72;
/// Gap between the inset and the frame's edges, as a fraction of the inset's side.
pub const INSET_MARGIN_FRACTION: f32 = 0.04;
/// Width of the inset's frame line, as a fraction of its side (at least 1 px).
pub const INSET_BORDER_FRACTION: f32 = 0.012;
/// The construction's extent times this fills the inset (a margin around the arc).
pub const INSET_PADDING: f64 = 1.15;
/// Smallest half extent the inset shows, mm (a construction without arc or a⁰).
pub const INSET_MIN_HALF_EXTENT_MM: f64 = 80.0;
/// Height of the inset's eye above the table, mm: far above the arm's highest point, so the view
/// is nearly orthographic (the TCP 250 mm up looks 7 % larger than the table under it).
pub const INSET_EYE_HEIGHT_MM: f32 = 4000.0;

/// Whether and how the frame gets a top-view inset (on by default; see [`TopInset::view`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TopInset {
    /// Side of the square inset as a fraction of the frame's shorter side.
    pub side_fraction: f32,
}

impl Default for TopInset {
    fn default() -> Self {
        Self {
            side_fraction: INSET_SIDE_FRACTION,
        }
    }
}

/// Where the inset goes in a frame and what it looks at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InsetView {
    /// The inset's viewport, physical px from the frame's top-left corner: x, y, width, height
    /// (square), inside its frame line.
    pub rect_px: [u32; 4],
    /// Width of the frame line drawn around `rect_px`, px.
    pub border_px: u32,
    /// The camera of the inset: straight down on the construction.
    pub camera: OrbitCamera,
}

impl InsetView {
    /// `true` when the frame pixel (x, y) lies in the inset or its frame line.
    pub fn covers_px(&self, x: f32, y: f32) -> bool {
        let [left, top, width, height] = self.rect_px.map(|v| v as f32);
        let border = self.border_px as f32;
        (left - border..left + width + border).contains(&x)
            && (top - border..top + height + border).contains(&y)
    }

    /// Where the base frame's +x and +y axes point in the inset: unit vectors in screen pixels
    /// (x right, y down). The inset is a close-up around p⁰ without the base's own axes, so the
    /// page draws these as a small compass in its corner. `None` for a degenerate camera.
    pub fn axes_on_screen(&self) -> Option<[[f32; 2]; 2]> {
        let size = (self.rect_px[2], self.rect_px[3]);
        let centre = self.camera.target_mm.as_dvec3();
        let at = |offset_mm: DVec3| self.camera.project_to_px(centre + offset_mm, size);
        let origin = at(DVec3::ZERO)?;
        let direction = |axis: DVec3| {
            let along = at(axis * 100.0)? - origin;
            (along.is_finite() && along.length() > 1e-3).then(|| along.normalize().to_array())
        };
        Some([direction(DVec3::X)?, direction(DVec3::Y)?])
    }
}

impl TopInset {
    /// The inset of a frame of `size_px` showing `scene` through `camera`: `None` without a Δ
    /// construction (no [`SceneInput::correction`] and no [`SceneInput::comparison_correction`]),
    /// when `camera` looks down steeper than [`INSET_HIDDEN_ABOVE_PITCH_RAD`], or in a frame too
    /// small for it. Square, in the top-right corner, centred on the construction's extent (apex,
    /// both a⁰ arrows, the arcs).
    pub fn view(
        &self,
        scene: &SceneInput,
        camera: &OrbitCamera,
        size_px: (u32, u32),
    ) -> Option<InsetView> {
        if camera.pitch_rad.is_nan() || camera.pitch_rad >= INSET_HIDDEN_ABOVE_PITCH_RAD {
            return None;
        }
        let fraction = if self.side_fraction.is_finite() {
            self.side_fraction.clamp(0.05, 1.0)
        } else {
            INSET_SIDE_FRACTION
        };
        let side = (size_px.0.min(size_px.1) as f32 * fraction).floor() as u32;
        if side < INSET_MIN_SIDE_PX {
            return None;
        }
        let mut points: Vec<DVec2> = Vec::new();
        if let Some(overlay) = &scene.correction {
            points.extend(overlay.extent_points_mm(DELTA_ARC_RADIUS_MM));
        }
        if let Some(overlay) = &scene.comparison_correction {
            points.extend(
                overlay.extent_points_mm(DELTA_ARC_RADIUS_MM * COMPARISON_ARC_RADIUS_FRACTION),
            );
        }
        let (first, rest) = points.split_first()?;
        let (low, high) = rest.iter().fold((*first, *first), |(low, high), p| {
            (low.min(*p), high.max(*p))
        });
        let centre = (low + high) * 0.5;
        let half_extent_mm =
            (0.5 * (high - low).max_element() * INSET_PADDING).max(INSET_MIN_HALF_EXTENT_MM);
        let margin = ((side as f32 * INSET_MARGIN_FRACTION).round() as u32).max(2);
        let border_px = ((side as f32 * INSET_BORDER_FRACTION).round() as u32).max(1);
        let top = ((size_px.1 as f32 * INSET_TOP_FRACTION).round() as u32).max(margin);
        if top + side + 2 * border_px > size_px.1 {
            return None;
        }
        let rect_px = [
            size_px.0.saturating_sub(side + margin + border_px),
            top + border_px,
            side,
            side,
        ];
        let camera = OrbitCamera::looking_down(
            Vec3::new(centre.x as f32, centre.y as f32, 0.0),
            half_extent_mm as f32,
            INSET_EYE_HEIGHT_MM,
            1.0,
        );
        Some(InsetView {
            rect_px,
            border_px,
            camera,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::CorrectionOverlay;
    use rm501_teachbox::kinematics::{Geometry, Joints};
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test;

    fn worked_example() -> SceneInput {
        let mut scene = SceneInput::new(
            Geometry::default(),
            Joints::from_deg([0.0, 60.0, -60.0, -60.0, 15.0]).expect("finite"),
        );
        let delta_rad = 3.0327f64.to_radians();
        let a0 = DVec2::new(0.5, 0.0);
        scene.correction = Some(CorrectionOverlay {
            p0_new_mm: DVec2::new(377.5, 20.0),
            a0_uncorrected: a0,
            a0_corrected: DVec2::from_angle(delta_rad).rotate(a0),
            delta_rad,
            refused: false,
        });
        scene
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn no_construction_no_inset_and_a_tiny_frame_or_a_top_view_has_none() {
        let oblique = OrbitCamera::default();
        let plain = SceneInput::default();
        assert_eq!(
            TopInset::default().view(&plain, &oblique, (1280, 800)),
            None
        );
        let scene = worked_example();
        assert_eq!(TopInset::default().view(&scene, &oblique, (120, 90)), None);
        let top = OrbitCamera::from_preset(crate::ViewPreset::Top);
        assert_eq!(TopInset::default().view(&scene, &top, (1280, 800)), None);
        for preset in [crate::ViewPreset::Front, crate::ViewPreset::Side] {
            let camera = OrbitCamera::from_preset(preset);
            assert!(
                TopInset::default()
                    .view(&scene, &camera, (1280, 800))
                    .is_some()
            );
        }
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn the_inset_sits_top_right_and_shows_the_whole_construction() {
        let scene = worked_example();
        let camera = OrbitCamera::default();
        for size in [(1280, 800), (640, 430), (256, 192), (430, 640)] {
            let inset = TopInset::default()
                .view(&scene, &camera, size)
                .expect("an inset");
            let [x, y, w, h] = inset.rect_px;
            assert_eq!(w, h, "square");
            assert!(
                x + w < size.0 && y + h < size.1,
                "{size:?}: {:?}",
                inset.rect_px
            );
            assert!(
                x + w / 2 > size.0 / 2 && y + h / 2 < size.1 / 2,
                "top right"
            );
            assert!(
                y as f32 >= INSET_TOP_FRACTION * size.1 as f32,
                "below the badge"
            );
            assert!(inset.covers_px((x + w / 2) as f32, (y + h / 2) as f32));
            assert!(!inset.covers_px(10.0, 10.0));
            // Every point of the construction lies inside the inset, and it fills most of it.
            let overlay = scene.correction.expect("set");
            let points = overlay.extent_points_mm(DELTA_ARC_RADIUS_MM);
            let px: Vec<_> = points
                .iter()
                .map(|p| {
                    inset
                        .camera
                        .project_to_px(p.extend(0.0), (w, h))
                        .expect("in front of the eye")
                })
                .collect();
            for p in &px {
                assert!(
                    (0.0..w as f32).contains(&p.x) && (0.0..h as f32).contains(&p.y),
                    "{size:?}: {p} outside the {w} px inset"
                );
            }
            let spread = px.iter().map(|p| p.x).fold(f32::MIN, f32::max)
                - px.iter().map(|p| p.x).fold(f32::MAX, f32::min);
            assert!(spread > 0.8 * w as f32, "{size:?}: spread {spread} of {w}");
        }
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn the_compass_points_where_the_base_axes_run_in_the_inset() {
        let scene = worked_example();
        let inset = TopInset::default()
            .view(&scene, &OrbitCamera::default(), (1280, 800))
            .expect("an inset");
        let [x, y] = inset.axes_on_screen().expect("axes");
        for v in [x, y] {
            assert!((v[0].hypot(v[1]) - 1.0).abs() < 1e-4, "unit: {v:?}");
        }
        assert!(
            (x[0] * y[0] + x[1] * y[1]).abs() < 1e-3,
            "perpendicular: {x:?} {y:?}"
        );
        // Seen from above, +y is +x turned counter-clockwise: on a screen with y down, that is
        // the cross product x × y < 0 (not a mirror image).
        assert!(x[0] * y[1] - x[1] * y[0] < 0.0, "not mirrored: {x:?} {y:?}");
        // And it agrees with the construction: p⁰_new (377.5, 20) lies right of or above its
        // x-axis foot, in the direction the y arrow gives.
        let size = (inset.rect_px[2], inset.rect_px[3]);
        let project = |p: DVec3| inset.camera.project_to_px(p, size).expect("in view");
        let foot = project(DVec3::new(377.5, 0.0, 0.0));
        let p0 = project(DVec3::new(377.5, 20.0, 0.0));
        let along = (p0 - foot).normalize();
        assert!(along.x * y[0] + along.y * y[1] > 0.999, "{along} vs {y:?}");
    }
}
