//! CPU side of a frame: turns a [`SceneInput`] into instances of the unit meshes (one model
//! matrix and one colour each), rebuilt every frame. Pure and GPU-free, so it is tested and
//! timed without a device.
//!
//! Colours here are sRGB (as a person picks them); the shader converts them to linear light.
//! Every link pose comes from [`rm501_teachbox::kinematics::link_frames`]; f64 → f32 happens once, here.

use super::mesh::MeshKind;
use super::{
    COMPARISON_ARC_RADIUS_FRACTION, CorrectionOverlay, DELTA_ARC_LIFT_MM, DELTA_WEDGE_MAX_DEG,
    SceneInput,
};
use bytemuck::{Pod, Zeroable};
use glam::{DVec3, Mat4, Vec2, Vec3, Vec4};
use rm501_teachbox::kinematics::{Geometry, Joints, link_frames};

/// Length of a⁰ arrows per unit of |a⁰| (a⁰ is the projection of the unit vector a), mm: an
/// arrow comparable to p⁰ (the worked example: |a⁰| = 0.5 → 200 mm beside |p⁰| = 378 mm).
pub const A0_ARROW_MM_PER_UNIT: f32 = 400.0;
/// Length of each tool-frame arrow (n, o, a) at the TCP, mm.
pub const TOOL_ARROW_MM: f32 = 75.0;
/// Half the edge of the table square, mm (the grid spans ±this).
pub const TABLE_HALF_MM: f32 = 500.0;
/// Grid cell, mm.
pub const GRID_CELL_MM: f32 = 50.0;
/// At most this many TCP-path segments are drawn (longer paths are subsampled).
pub const MAX_PATH_SEGMENTS: usize = 256;

/// Gap between the finger tips of the closed gripper (opening 0), mm: the fingers nearly touch.
pub const GRIPPER_CLOSED_GAP_MM: f32 = 4.0;
/// Gap between the finger tips of the open gripper (opening 1), mm.
pub const GRIPPER_OPEN_GAP_MM: f32 = 60.0;
/// The palm under the roll housing: its depth along a, half length along n (the jaws' travel,
/// room for the open jaws) and width along o, mm.
const PALM_DEPTH_MM: f32 = 28.0;
const PALM_HALF_LENGTH_MM: f32 = 48.0;
const PALM_WIDTH_MM: f32 = 34.0;
/// A jaw's carriage under the palm: along n, along o, along a, mm.
const CARRIAGE_MM: Vec3 = Vec3::new(14.0, 26.0, 16.0);
/// A finger plate's thickness along n and width along o, mm.
const FINGER_THICKNESS_MM: f32 = 9.0;
const FINGER_WIDTH_MM: f32 = 20.0;
/// Shortest finger plate (a tool shorter than the palm still gets fingers at its TCP), mm.
const MIN_FINGER_MM: f32 = 10.0;

/// The drawn gap between the finger tips for `opening` (0 closed … 1 open, linear between
/// [`GRIPPER_CLOSED_GAP_MM`] and [`GRIPPER_OPEN_GAP_MM`]), mm. Outside 0…1 it is clamped; NaN
/// counts as open.
pub fn gripper_gap_mm(opening: f32) -> f32 {
    let opening = if opening.is_nan() {
        1.0
    } else {
        opening.clamp(0.0, 1.0)
    };
    GRIPPER_CLOSED_GAP_MM + (GRIPPER_OPEN_GAP_MM - GRIPPER_CLOSED_GAP_MM) * opening
}

/// The finger tips of the robot in `scene` (BKS mm, f32 as drawn): the centre of each finger's
/// inner face at its tip, the −n finger first. They lie on n of the tool frame (the jaws close
/// in the n–a plane, the arm's plane at θ5 = 0, and turn with θ5), [`gripper_gap_mm`] apart,
/// and their midpoint is the TCP.
pub fn finger_tips_mm(scene: &SceneInput) -> [Vec3; 2] {
    let flange = Mat4::from(
        link_frames(&scene.geometry, &scene.joints)
            .flange
            .as_affine3a(),
    );
    let (half_gap, along_a) = (
        0.5 * gripper_gap_mm(scene.gripper_opening),
        finger_end_mm(&scene.geometry),
    );
    [-1.0, 1.0].map(|side| flange.transform_point3(Vec3::new(side * half_gap, 0.0, along_a)))
}

/// Where the fingers end along a, measured from the flange: the TCP, mm.
fn finger_end_mm(geometry: &Geometry) -> f32 {
    (geometry.tool_mm - geometry.wrist_to_flange_mm) as f32
}

/// sRGB colours of the scene (alpha 1 unless stated).
///
/// The ground is dark (background and table) and every overlay colour light, so that each
/// overlay is ≥ 3:1 against both grounds (WCAG 2.1 1.4.11; a11y.test.mjs computes every ratio
/// from this block and fails below 3:1). The page's legend shows the swatches on the same ground.
pub mod palette {
    /// Background (clear colour).
    pub const BACKGROUND: [f32; 3] = [0.11, 0.13, 0.16];
    /// The table top.
    pub const TABLE: [f32; 3] = [0.20, 0.22, 0.25];
    /// The top-view inset's background: a shade lighter than the main view's, so it reads as a
    /// panel, and darker than the table, so the construction keeps its contrast there.
    pub const INSET_BACKGROUND: [f32; 3] = [0.16, 0.18, 0.22];
    /// The inset's frame line.
    pub const INSET_BORDER: [f32; 3] = [0.62, 0.65, 0.70];
    /// Grid lines on the table.
    pub const GRID: [f32; 3] = [0.29, 0.31, 0.35];
    /// Grid lines through the origin (x = 0, y = 0).
    pub const GRID_AXIS: [f32; 3] = [0.42, 0.45, 0.49];
    /// Light cream body (housings, upper arm, forearm), like the real robot.
    pub const BODY: [f32; 3] = [0.93, 0.90, 0.80];
    /// Grey joints, motors and the base plate (≥ 3:1 lighter than the table, so the base shows).
    pub const JOINT: [f32; 3] = [0.52, 0.54, 0.58];
    /// Orange accent stripes.
    pub const ACCENT: [f32; 3] = [0.95, 0.45, 0.08];
    /// Blue accent (wrist roll housing).
    pub const ACCENT_BLUE: [f32; 3] = [0.25, 0.45, 0.92];
    /// Gripper jaws (bright metal: they stand out against the dark table).
    pub const FINGER: [f32; 3] = [0.84, 0.86, 0.90];
    /// BKS / tool-frame x = n: red.
    pub const AXIS_X: [f32; 3] = [1.00, 0.29, 0.24];
    /// BKS / tool-frame y = o: green.
    pub const AXIS_Y: [f32; 3] = [0.24, 0.81, 0.31];
    /// BKS / tool-frame z = a: blue.
    pub const AXIS_Z: [f32; 3] = [0.36, 0.55, 1.00];
    /// p⁰ (origin → TCP floor point) and the floor-point marker: magenta.
    pub const P0: [f32; 3] = [0.94, 0.35, 0.88];
    /// a⁰ of the current pose: blue like a.
    pub const A0: [f32; 3] = [0.44, 0.63, 1.00];
    /// Corrected a⁰ of the jog: bright cyan.
    pub const A0_CORRECTED: [f32; 3] = [0.00, 0.92, 1.00];
    /// Uncorrected a⁰ of the jog (before the correction): pale lavender, dashed — it stands out
    /// on the dark table and beside the cyan a⁰ after the correction.
    pub const A0_UNCORRECTED: [f32; 3] = [0.82, 0.80, 1.00];
    /// The Δ arc: yellow.
    pub const DELTA_ARC: [f32; 3] = [1.00, 0.85, 0.00];
    /// The wedge between a⁰ before and after a small correction: yellow, translucent (the
    /// alpha here is the faintest one, of a wedge at `DELTA_WEDGE_MAX_DEG`; a smaller one is
    /// stronger, up to `WEDGE_ALPHA.0`).
    pub const DELTA_WEDGE: [f32; 4] = [1.00, 0.82, 0.00, 0.55];
    /// The comparison arm (the same jog under the other Δ policy): translucent orange, and a
    /// lighter orange for its joints and roll housing.
    pub const COMPARISON: [f32; 4] = [1.00, 0.55, 0.10, 0.72];
    pub const COMPARISON_DARK: [f32; 4] = [1.00, 0.66, 0.30, 0.80];
    /// The comparison's a⁰ after its correction and its Δ arc: orange.
    pub const COMPARISON_A0: [f32; 3] = [1.00, 0.48, 0.10];
    /// The would-be a⁰ after and Δ arc of a refused jog: red, dashed.
    pub const REFUSED: [f32; 3] = [1.00, 0.42, 0.62];
    /// Drop line TCP → floor: mid grey (apart from the pale a⁰ before the correction, also dashed).
    pub const DROP_LINE: [f32; 3] = [0.60, 0.62, 0.66];
    /// TCP path of the last move (joint-interpolated, curved): lime (apart from the orange comparison).
    pub const TCP_PATH: [f32; 3] = [0.80, 1.00, 0.30];
    /// Straight start → target line for comparison: teal.
    pub const STRAIGHT_LINE: [f32; 3] = [0.15, 0.80, 0.72];
    /// The translucent ghost robot.
    pub const GHOST: [f32; 4] = [0.70, 0.85, 1.00, 0.55];
}

/// One instance of a unit mesh: `world_from_mesh` columns and an sRGB colour with alpha.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Instance {
    /// Columns of the model matrix `world_from_mesh` (rotation · positive scale + translation).
    pub model: [[f32; 4]; 4],
    /// sRGB colour, straight (not premultiplied) alpha.
    pub color: [f32; 4],
}

/// The pass an instance is drawn in, in drawing order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layer {
    /// Depth-tested and depth-writing.
    Opaque,
    /// The comparison arm: translucent, after the opaque pass, drawn twice — depth only, then
    /// colour where it is the front-most surface — so each pixel blends it once (a clean
    /// translucent solid, not a pile of overlapping boxes). Pulled a hair towards the eye, so
    /// where it lies on the main arm (a symmetric housing) it shows instead of flickering.
    Comparison,
    /// Translucent, depth-tested, after the opaque pass (the ghost robot).
    Ghost,
    /// Translucent, not depth-tested, last: a faint see-through copy of the BKS axes so they stay
    /// readable where the robot's base hides them.
    Xray,
    /// The construction (p⁰, a⁰, the Δ overlay), drawn last without depth test, in the order of
    /// its [`Stack`] level (a painter's order): it lies on top of the arm, its gripper and the
    /// tool-frame arrows, and its parts stack as the level says (the arc on top).
    Annotation(Stack),
}

/// The construction's levels, bottom to top.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stack {
    /// p⁰ and the floor-point markers.
    P0,
    /// The present a⁰.
    A0Now,
    /// The translucent Δ wedge.
    Wedge,
    /// a⁰ before the correction and its ray.
    Before,
    /// The comparison's a⁰ after its correction, its ray and its arc.
    Comparison,
    /// a⁰ after the correction and its ray.
    After,
    /// The Δ arc.
    Arc,
}

impl Stack {
    /// Translucent (blended) rather than opaque.
    pub fn is_translucent(self) -> bool {
        self == Stack::Wedge
    }
}

impl Layer {
    /// Every layer, in drawing order.
    pub const ALL: [Layer; 11] = [
        Layer::Opaque,
        Layer::Comparison,
        Layer::Ghost,
        Layer::Xray,
        Layer::Annotation(Stack::P0),
        Layer::Annotation(Stack::A0Now),
        Layer::Annotation(Stack::Wedge),
        Layer::Annotation(Stack::Before),
        Layer::Annotation(Stack::Comparison),
        Layer::Annotation(Stack::After),
        Layer::Annotation(Stack::Arc),
    ];
}

/// Alpha of the see-through copies in [`Layer::Xray`].
const XRAY_ALPHA: f32 = 0.32;

/// Height of the construction's arrows above the table, mm (they are drawn on top in a fixed
/// order, [`Stack`]; the height keeps them on the table in an oblique view).
const CONSTRUCTION_LIFT_MM: f32 = 6.0;
/// Radius of the Δ arc's tube, mm: a thick line (about 8 px wide in a 1280×800 top view).
pub const DELTA_ARC_TUBE_MM: f32 = 5.5;
/// Radius of the rays along both a⁰ out to the arc, mm.
const DELTA_RAY_MM: f32 = 1.4;
/// How far the rays run past the arc, mm.
const DELTA_RAY_OVERSHOOT_MM: f32 = 30.0;
/// The Δ wedge's alpha for Δ → 0 and at [`DELTA_WEDGE_MAX_DEG`], linear between.
const WEDGE_ALPHA: (f32, f32) = (0.85, palette::DELTA_WEDGE[3]);
/// Thickness of a flat triangle (the wedge), mm.
const FLAT_THICKNESS_MM: f32 = 0.05;

/// How one Δ construction is drawn: the main one, or the comparison's beside it.
struct ConstructionStyle {
    /// The arc's radius as a fraction of [`crate::DELTA_ARC_RADIUS_MM`].
    radius_fraction: f64,
    /// Draw the floor marker at p⁰_new and the a⁰ before the correction (the comparison shares
    /// them with the main construction when both are there).
    with_apex_and_before: bool,
    /// Colour and level of the a⁰ after the correction and its ray.
    after: [f32; 3],
    level: Stack,
    /// Colour and level of the arc.
    arc: [f32; 3],
    arc_level: Stack,
    /// Fill a small Δ's wedge.
    wedge: bool,
}

const MAIN_CONSTRUCTION: ConstructionStyle = ConstructionStyle {
    radius_fraction: 1.0,
    with_apex_and_before: true,
    after: palette::A0_CORRECTED,
    level: Stack::After,
    arc: palette::DELTA_ARC,
    arc_level: Stack::Arc,
    wedge: true,
};

const COMPARISON_CONSTRUCTION: ConstructionStyle = ConstructionStyle {
    radius_fraction: COMPARISON_ARC_RADIUS_FRACTION,
    with_apex_and_before: false,
    after: palette::COMPARISON_A0,
    level: Stack::Comparison,
    arc: palette::COMPARISON_A0,
    arc_level: Stack::Comparison,
    wedge: false,
};

/// The comparison's construction where the main one is missing or elsewhere.
const COMPARISON_CONSTRUCTION_ALONE: ConstructionStyle = ConstructionStyle {
    with_apex_and_before: true,
    ..COMPARISON_CONSTRUCTION
};

/// One vertex of the grid line list (world position, sRGB colour).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct LineVertex {
    pub position: [f32; 3],
    pub color: [f32; 4],
}

/// The instances of a frame, grouped by layer and mesh (index = [`MeshKind::index`]).
#[derive(Debug, Default, Clone)]
pub struct SceneInstances {
    pub opaque: [Vec<Instance>; 4],
    pub comparison: [Vec<Instance>; 4],
    pub ghost: [Vec<Instance>; 4],
    pub xray: [Vec<Instance>; 4],
    /// The construction, one set of lists per [`Stack`] level.
    pub annotation: [[Vec<Instance>; 4]; 7],
}

impl SceneInstances {
    /// The lists of one layer.
    pub fn layer(&self, layer: Layer) -> &[Vec<Instance>; 4] {
        match layer {
            Layer::Opaque => &self.opaque,
            Layer::Comparison => &self.comparison,
            Layer::Ghost => &self.ghost,
            Layer::Xray => &self.xray,
            Layer::Annotation(level) => &self.annotation[level as usize],
        }
    }

    fn layer_mut(&mut self, layer: Layer) -> &mut [Vec<Instance>; 4] {
        match layer {
            Layer::Opaque => &mut self.opaque,
            Layer::Comparison => &mut self.comparison,
            Layer::Ghost => &mut self.ghost,
            Layer::Xray => &mut self.xray,
            Layer::Annotation(level) => &mut self.annotation[level as usize],
        }
    }

    /// Empties every list, keeping the allocations.
    pub fn clear(&mut self) {
        for layer in Layer::ALL {
            self.layer_mut(layer).iter_mut().for_each(Vec::clear);
        }
    }

    /// Number of instances in all lists.
    pub fn len(&self) -> usize {
        Layer::ALL
            .iter()
            .flat_map(|&layer| self.layer(layer).iter())
            .map(Vec::len)
            .sum()
    }

    /// No instance in any list.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Number of instances in one layer.
    #[cfg(test)]
    pub fn layer_len(&self, layer: Layer) -> usize {
        self.layer(layer).iter().map(Vec::len).sum()
    }

    /// Rebuilds every instance for `scene` (clears first).
    pub fn build(&mut self, scene: &SceneInput) {
        self.clear();
        self.table_and_axes();
        let geometry = &scene.geometry;
        let opening = scene.gripper_opening;
        self.robot(geometry, &scene.joints, opening, Layer::Opaque, 0);
        if let Some((comparison, first_joint)) = scene.comparison_arm() {
            self.robot(
                geometry,
                &comparison,
                opening,
                Layer::Comparison,
                first_joint,
            );
        }
        if let Some(ghost) = &scene.ghost_joints {
            // The ghost's gripper shows the present opening (a move's target has none).
            self.robot(geometry, ghost, opening, Layer::Ghost, 0);
        }
        self.tool_frame_and_floor(geometry, &scene.joints);
        if let Some(correction) = &scene.correction {
            self.correction(correction, &MAIN_CONSTRUCTION);
        }
        if let Some(correction) = &scene.comparison_correction {
            // The apex and the a⁰ before are the main construction's unless it has none.
            let style = if scene.correction.is_some_and(|main| {
                main.p0_new_mm.distance(correction.p0_new_mm) < 1e-6
                    && main.a0_uncorrected.distance(correction.a0_uncorrected) < 1e-9
            }) {
                &COMPARISON_CONSTRUCTION
            } else {
                &COMPARISON_CONSTRUCTION_ALONE
            };
            self.correction(correction, style);
        }
        self.polyline(&scene.tcp_path_mm, 2.6, palette::TCP_PATH);
        if let Some((start_mm, target_mm)) = scene.straight_line_mm {
            self.polyline(&[start_mm, target_mm], 2.0, palette::STRAIGHT_LINE);
        }
    }

    fn push(&mut self, layer: Layer, mesh: MeshKind, world_from_mesh: Mat4, color: [f32; 4]) {
        if !world_from_mesh.is_finite() {
            return; // never hand NaN to the GPU; a bad input just loses one shape
        }
        self.layer_mut(layer)[mesh.index()].push(Instance {
            model: world_from_mesh.to_cols_array_2d(),
            color,
        });
    }

    /// A box of `size` centred at `centre` in the frame `world_from_frame`.
    fn frame_box(
        &mut self,
        layer: Layer,
        world_from_frame: &Mat4,
        centre: Vec3,
        size: Vec3,
        color: [f32; 4],
    ) {
        let model = *world_from_frame * Mat4::from_translation(centre) * Mat4::from_scale(size);
        self.push(layer, MeshKind::Box, model, color);
    }

    /// A cylinder (or cone) of `radius` from `start` to `end` (world points).
    fn between(
        &mut self,
        layer: Layer,
        mesh: MeshKind,
        start: Vec3,
        end: Vec3,
        radius: f32,
        color: [f32; 4],
    ) {
        let axis = end - start;
        let length = axis.length();
        if length.is_nan() || length <= 1e-4 {
            return;
        }
        let w = axis / length;
        let (u, v) = w.any_orthonormal_pair();
        let model = Mat4::from_cols(
            (u * radius).extend(0.0),
            (v * radius).extend(0.0),
            axis.extend(0.0),
            start.extend(1.0),
        );
        self.push(layer, mesh, model, color);
    }

    /// A cylinder between two points given in the frame `world_from_frame`.
    fn frame_cylinder(
        &mut self,
        layer: Layer,
        world_from_frame: &Mat4,
        start: Vec3,
        end: Vec3,
        radius: f32,
        color: [f32; 4],
    ) {
        let (start, end) = (
            world_from_frame.transform_point3(start),
            world_from_frame.transform_point3(end),
        );
        self.between(layer, MeshKind::Cylinder, start, end, radius, color);
    }

    fn sphere(&mut self, layer: Layer, centre: Vec3, radius: f32, color: [f32; 4]) {
        let model = Mat4::from_translation(centre) * Mat4::from_scale(Vec3::splat(radius));
        self.push(layer, MeshKind::Sphere, model, color);
    }

    /// A shaft and a cone head from `start` to `end`; the head is at most a third of the length.
    fn arrow(&mut self, start: Vec3, end: Vec3, radius: f32, color: [f32; 3]) {
        self.arrow_in(Layer::Opaque, start, end, radius, opaque(color));
    }

    /// [`Self::arrow`] in the construction, on top of the scene at `level`.
    fn annotation_arrow(
        &mut self,
        level: Stack,
        start: Vec3,
        end: Vec3,
        radius: f32,
        color: [f32; 3],
    ) {
        self.arrow_in(Layer::Annotation(level), start, end, radius, opaque(color));
    }

    /// [`Self::arrow`], and again faintly in [`Layer::Xray`] so it shows through the robot.
    fn see_through_arrow(&mut self, start: Vec3, end: Vec3, radius: f32, color: [f32; 3]) {
        self.arrow_in(Layer::Opaque, start, end, radius, opaque(color));
        self.arrow_in(
            Layer::Xray,
            start,
            end,
            radius,
            [color[0], color[1], color[2], XRAY_ALPHA],
        );
    }

    fn arrow_in(&mut self, layer: Layer, start: Vec3, end: Vec3, radius: f32, color: [f32; 4]) {
        let length = (end - start).length();
        if length.is_nan() || length <= 1e-3 {
            return;
        }
        let head = (radius * 4.5).min(length / 3.0);
        let neck = end + (start - end) * (head / length);
        self.between(layer, MeshKind::Cylinder, start, neck, radius, color);
        self.between(layer, MeshKind::Cone, neck, end, radius * 2.4, color);
    }

    /// Like [`Self::arrow`] with a dashed shaft, in the construction at `level`.
    fn dashed_arrow(&mut self, level: Stack, start: Vec3, end: Vec3, radius: f32, color: [f32; 3]) {
        let length = (end - start).length();
        if length.is_nan() || length <= 1e-3 {
            return;
        }
        let head = (radius * 4.5).min(length / 3.0);
        let shaft = length - head;
        let dir = (end - start) / length;
        let (dash_mm, gap_mm) = (9.0, 6.0);
        let mut at = 0.0;
        while at < shaft {
            let stop = (at + dash_mm).min(shaft);
            self.between(
                Layer::Annotation(level),
                MeshKind::Cylinder,
                start + dir * at,
                start + dir * stop,
                radius,
                opaque(color),
            );
            at += dash_mm + gap_mm;
        }
        let neck = start + dir * shaft;
        self.between(
            Layer::Annotation(level),
            MeshKind::Cone,
            neck,
            end,
            radius * 2.4,
            opaque(color),
        );
    }

    /// Table top (its upper face is z = 0) and the BKS axes at the origin.
    fn table_and_axes(&mut self) {
        let size = Vec3::new(2.0 * TABLE_HALF_MM + 60.0, 2.0 * TABLE_HALF_MM + 60.0, 8.0);
        self.frame_box(
            Layer::Opaque,
            &Mat4::IDENTITY,
            Vec3::new(0.0, 0.0, -4.0),
            size,
            opaque(palette::TABLE),
        );
        let lift = Vec3::new(0.0, 0.0, 4.0);
        let [x, y, z] = crate::BASE_AXIS_TIPS_MM.map(Vec3::from);
        self.see_through_arrow(lift, x, 4.0, palette::AXIS_X);
        self.see_through_arrow(lift, y, 4.0, palette::AXIS_Y);
        self.see_through_arrow(Vec3::ZERO, z, 4.0, palette::AXIS_Z);
    }

    /// The RM-501 (opaque), its ghost (translucent, without the fixed base) or the comparison
    /// arm (translucent orange, without the fixed base and the round waist housing, and only the
    /// links that turn with joint `first_joint` (0 = θ1) and the ones after it: the links before
    /// are the main arm's).
    fn robot(
        &mut self,
        geometry: &Geometry,
        joints: &Joints,
        opening: f32,
        layer: Layer,
        first_joint: usize,
    ) {
        let frames = link_frames(geometry, joints);
        let mat = |frame: glam::DAffine3| Mat4::from(frame.as_affine3a());
        let (waist, shoulder, elbow) = (mat(frames.waist), mat(frames.shoulder), mat(frames.elbow));
        let (wrist, flange) = (mat(frames.wrist), mat(frames.flange));
        let d1 = geometry.base_to_shoulder_mm as f32;
        let a2 = geometry.upper_arm_mm as f32;
        let a3 = geometry.forearm_mm as f32;
        // Fingers end at the TCP: tool length beyond the flange.
        let finger_end = finger_end_mm(geometry);

        let [body, dark, accent, blue, finger] = match layer {
            Layer::Comparison => {
                let (light, deep) = (palette::COMPARISON, palette::COMPARISON_DARK);
                [light, deep, light, deep, light]
            }
            Layer::Opaque => [
                palette::BODY,
                palette::JOINT,
                palette::ACCENT,
                palette::ACCENT_BLUE,
                palette::FINGER,
            ]
            .map(opaque),
            _ => [palette::GHOST; 5],
        };
        let world = Mat4::IDENTITY;
        // Which links to draw: those that turn with `first_joint` or a later joint.
        let (waist_links, upper_arm, forearm, wrist_links, hand) = (
            first_joint == 0,
            first_joint <= 1,
            first_joint <= 2,
            first_joint <= 3,
            first_joint <= 4,
        );

        if layer == Layer::Opaque {
            // Fixed base: a dark plate and a cream column.
            self.frame_box(
                layer,
                &world,
                Vec3::new(-30.0, 0.0, 14.0),
                Vec3::new(300.0, 250.0, 28.0),
                dark,
            );
            self.frame_cylinder(
                layer,
                &world,
                Vec3::new(0.0, 0.0, 28.0),
                Vec3::new(0.0, 0.0, 118.0),
                100.0,
                body,
            );
            self.frame_cylinder(
                layer,
                &world,
                Vec3::new(0.0, 0.0, 118.0),
                Vec3::new(0.0, 0.0, 128.0),
                101.0,
                accent,
            );
        }
        if layer != Layer::Comparison {
            // Waist: the turning housing (round: the comparison's would lie on the main one's).
            self.frame_cylinder(
                layer,
                &waist,
                Vec3::new(0.0, 0.0, 128.0),
                Vec3::new(0.0, 0.0, 170.0),
                92.0,
                dark,
            );
        }
        if waist_links {
            self.shoulder_block(layer, &waist, d1, [body, dark]);
        }
        if upper_arm {
            self.upper_arm(layer, &shoulder, a2, [body, dark, accent]);
        }
        if forearm {
            self.forearm(layer, &elbow, a3, [body, dark, accent]);
        }
        if wrist_links {
            // Wrist: J4 axle, a short dark neck along a.
            self.frame_cylinder(
                layer,
                &wrist,
                Vec3::new(0.0, -38.0, 0.0),
                Vec3::new(0.0, 38.0, 0.0),
                25.0,
                dark,
            );
            let flange_at = geometry.wrist_to_flange_mm as f32;
            self.frame_cylinder(
                layer,
                &wrist,
                Vec3::ZERO,
                Vec3::new(flange_at - 28.0, 0.0, 0.0),
                22.0,
                dark,
            );
        }
        if hand {
            // The blue roll housing (flange frame: x = n, y = o, z = a) carrying the two-finger
            // gripper.
            self.frame_cylinder(
                layer,
                &flange,
                Vec3::new(0.0, 0.0, -28.0),
                Vec3::ZERO,
                27.0,
                blue,
            );
            self.gripper(layer, &flange, finger_end, opening, [dark, finger]);
        }
    }

    /// The shoulder block on the waist, its clevis plates and the J2 axle (waist frame).
    fn shoulder_block(&mut self, layer: Layer, waist: &Mat4, d1: f32, [body, dark]: [[f32; 4]; 2]) {
        let block_top = d1 - 10.0;
        self.frame_box(
            layer,
            waist,
            Vec3::new(-25.0, 0.0, (170.0 + block_top) * 0.5),
            Vec3::new(150.0, 150.0, block_top - 170.0),
            body,
        );
        // Shoulder clevis plates either side of the upper arm, and the J2 axle.
        for side in [-1.0, 1.0] {
            self.frame_box(
                layer,
                waist,
                Vec3::new(0.0, side * 62.0, d1),
                Vec3::new(96.0, 22.0, 96.0),
                body,
            );
        }
        self.frame_cylinder(
            layer,
            waist,
            Vec3::new(0.0, -80.0, d1),
            Vec3::new(0.0, 80.0, d1),
            36.0,
            dark,
        );
    }

    /// The upper arm (shoulder frame: x along the arm, y the J2 axis) with a counterweight motor.
    fn upper_arm(
        &mut self,
        layer: Layer,
        shoulder: &Mat4,
        a2: f32,
        [body, dark, accent]: [[f32; 4]; 3],
    ) {
        self.frame_box(
            layer,
            shoulder,
            Vec3::new(a2 * 0.5, 0.0, 0.0),
            Vec3::new(a2 + 40.0, 82.0, 68.0),
            body,
        );
        for side in [-1.0, 1.0] {
            self.frame_box(
                layer,
                shoulder,
                Vec3::new(a2 * 0.5, side * 41.5, 0.0),
                Vec3::new(a2 - 40.0, 2.0, 14.0),
                accent,
            );
        }
        self.frame_cylinder(
            layer,
            shoulder,
            Vec3::new(-20.0, 0.0, 0.0),
            Vec3::new(-95.0, 0.0, 0.0),
            30.0,
            dark,
        );
    }

    /// The elbow (J3 axle) and the forearm (elbow frame).
    fn forearm(
        &mut self,
        layer: Layer,
        elbow: &Mat4,
        a3: f32,
        [body, dark, accent]: [[f32; 4]; 3],
    ) {
        self.frame_cylinder(
            layer,
            elbow,
            Vec3::new(0.0, -50.0, 0.0),
            Vec3::new(0.0, 50.0, 0.0),
            32.0,
            dark,
        );
        self.frame_box(
            layer,
            elbow,
            Vec3::new(a3 * 0.5, 0.0, 0.0),
            Vec3::new(a3 + 30.0, 60.0, 50.0),
            body,
        );
        for side in [-1.0, 1.0] {
            self.frame_box(
                layer,
                elbow,
                Vec3::new(a3 * 0.5, side * 30.5, 0.0),
                Vec3::new(a3 - 50.0, 2.0, 10.0),
                accent,
            );
        }
    }

    /// The two-finger parallel gripper under the roll housing, in the flange frame (x = n,
    /// y = o, z = a; it turns with θ5): a dark palm along n with a guide rail under it, and on
    /// the rail two metal jaws — a carriage and a finger plate each — symmetric about a, their
    /// inner faces [`gripper_gap_mm`] apart along n and ending at `finger_end` (the TCP) along a.
    /// The jaws close in the n–a plane, which at θ5 = 0 is the arm's plane: from above they stay
    /// within the arm's own outline and hide none of the floor arrows beside it.
    fn gripper(
        &mut self,
        layer: Layer,
        flange: &Mat4,
        finger_end: f32,
        opening: f32,
        [dark, metal]: [[f32; 4]; 2],
    ) {
        self.frame_box(
            layer,
            flange,
            Vec3::new(0.0, 0.0, PALM_DEPTH_MM * 0.5),
            Vec3::new(2.0 * PALM_HALF_LENGTH_MM, PALM_WIDTH_MM, PALM_DEPTH_MM),
            dark,
        );
        let rail_at = PALM_DEPTH_MM + 2.0; // hugging the palm's underside
        self.frame_cylinder(
            layer,
            flange,
            Vec3::new(-PALM_HALF_LENGTH_MM, 0.0, rail_at),
            Vec3::new(PALM_HALF_LENGTH_MM, 0.0, rail_at),
            3.5,
            dark,
        );
        let half_gap = 0.5 * gripper_gap_mm(opening);
        // The plates reach from the palm (or MIN_FINGER_MM above the tip for a short tool)
        // to the TCP.
        let top = PALM_DEPTH_MM.min(finger_end - MIN_FINGER_MM);
        for side in [-1.0, 1.0] {
            self.frame_box(
                layer,
                flange,
                Vec3::new(
                    side * (half_gap + 0.5 * CARRIAGE_MM.x),
                    0.0,
                    PALM_DEPTH_MM + 0.5 * CARRIAGE_MM.z,
                ),
                CARRIAGE_MM,
                metal,
            );
            self.frame_box(
                layer,
                flange,
                Vec3::new(
                    side * (half_gap + 0.5 * FINGER_THICKNESS_MM),
                    0.0,
                    0.5 * (top + finger_end),
                ),
                Vec3::new(FINGER_THICKNESS_MM, FINGER_WIDTH_MM, finger_end - top),
                metal,
            );
        }
    }

    /// Tool frame arrows at the TCP, the drop line, p⁰ and a⁰ on the floor.
    fn tool_frame_and_floor(&mut self, geometry: &Geometry, joints: &Joints) {
        let tool = link_frames(geometry, joints).tool.as_affine3a();
        let tcp = Vec3::from(tool.translation);
        let (n, o, a) = (
            Vec3::from(tool.matrix3.x_axis),
            Vec3::from(tool.matrix3.y_axis),
            Vec3::from(tool.matrix3.z_axis),
        );
        self.sphere(Layer::Opaque, tcp, 5.0, opaque(palette::DELTA_ARC));
        self.arrow(tcp, tcp + n * TOOL_ARROW_MM, 2.5, palette::AXIS_X);
        self.arrow(tcp, tcp + o * TOOL_ARROW_MM, 2.5, palette::AXIS_Y);
        self.arrow(tcp, tcp + a * TOOL_ARROW_MM, 2.5, palette::AXIS_Z);

        let floor = Vec3::new(tcp.x, tcp.y, 0.0);
        // Dashed drop line from the TCP down to its floor point.
        let (dash_mm, gap_mm) = (10.0, 7.0);
        let mut z = 0.0;
        while z < tcp.z {
            let top = (z + dash_mm).min(tcp.z);
            self.between(
                Layer::Opaque,
                MeshKind::Cylinder,
                floor + Vec3::Z * z,
                floor + Vec3::Z * top,
                1.6,
                opaque(palette::DROP_LINE),
            );
            z += dash_mm + gap_mm;
        }
        // The construction lies on the table and is drawn on top of everything (last, without
        // depth test): the TCP's floor point, p⁰ and the present a⁰ under the Δ overlay.
        self.floor_marker(floor, palette::P0);
        let lift = Vec3::Z * CONSTRUCTION_LIFT_MM;
        self.annotation_arrow(Stack::P0, lift, floor + lift, 4.5, palette::P0);
        let a0 = Vec3::new(a.x, a.y, 0.0) * A0_ARROW_MM_PER_UNIT;
        self.annotation_arrow(
            Stack::A0Now,
            floor + lift,
            floor + lift + a0,
            3.5,
            palette::A0,
        );
    }

    /// A flat disc marking a floor point, in the construction's lowest level.
    fn floor_marker(&mut self, at_floor: Vec3, color: [f32; 3]) {
        self.between(
            Layer::Annotation(Stack::P0),
            MeshKind::Cylinder,
            at_floor + Vec3::Z * 1.0,
            at_floor + Vec3::Z * 2.5,
            9.0,
            opaque(color),
        );
    }

    /// One Δ construction at p⁰_new: the a⁰ before (dashed) and after the correction, thin rays
    /// along both out past the arc, the thick Δ arc at the style's radius with a dot at each end,
    /// and, for a small Δ, the wedge between the rays filled translucent.
    fn correction(&mut self, overlay: &CorrectionOverlay, style: &ConstructionStyle) {
        let (centre_mm, main_radius_mm) = overlay.arc_centre_and_radius_mm();
        let radius = (main_radius_mm * style.radius_fraction) as f32;
        let apex = Vec3::new(centre_mm.x as f32, centre_mm.y as f32, 0.0);
        let uncorrected = overlay.a0_uncorrected.as_vec2() * A0_ARROW_MM_PER_UNIT;
        let corrected = overlay.a0_corrected.as_vec2() * A0_ARROW_MM_PER_UNIT;
        let start = apex + Vec3::Z * CONSTRUCTION_LIFT_MM;
        let ray_length = radius + DELTA_RAY_OVERSHOOT_MM;
        if style.with_apex_and_before {
            self.floor_marker(apex, palette::P0);
            let before = palette::A0_UNCORRECTED;
            self.dashed_arrow(
                Stack::Before,
                start,
                start + uncorrected.extend(0.0),
                3.0,
                before,
            );
            self.ray(Stack::Before, start, uncorrected, ray_length, before);
        }
        let (after, arc_rgb) = if overlay.refused {
            (palette::REFUSED, palette::REFUSED)
        } else {
            (style.after, style.arc)
        };
        let end = start + corrected.extend(0.0);
        if overlay.refused {
            self.dashed_arrow(style.level, start, end, 3.8, after);
        } else {
            self.annotation_arrow(style.level, start, end, 3.8, after);
        }
        self.ray(style.level, start, corrected, ray_length, after);

        let delta = overlay.delta_rad as f32;
        if !(delta.is_finite() && uncorrected.length() > 1e-3 && delta.abs() > 1e-5) {
            return;
        }
        let start_angle = uncorrected.y.atan2(uncorrected.x);
        let arc_at = apex + Vec3::Z * DELTA_ARC_LIFT_MM as f32;
        // Segments of at most 2° (at least 2 of them), one tube each.
        let steps = ((delta.abs() / 2f32.to_radians()).ceil() as usize).clamp(2, 90);
        let point = |k: usize| {
            let angle = start_angle + delta * k as f32 / steps as f32;
            (Vec2::from_angle(angle) * radius).extend(0.0)
        };
        let (arc, arc_color) = (Layer::Annotation(style.arc_level), opaque(arc_rgb));
        // A refused jog's arc is dashed: every other segment.
        let stride = if overlay.refused { 2 } else { 1 };
        for k in (0..steps).step_by(stride) {
            let (from, to) = (arc_at + point(k), arc_at + point(k + 1));
            self.between(
                arc,
                MeshKind::Cylinder,
                from,
                to,
                DELTA_ARC_TUBE_MM,
                arc_color,
            );
        }
        for k in [0, steps] {
            // Round ends (between the ≤ 2° segments the gap is a fraction of a millimetre).
            self.sphere(arc, arc_at + point(k), DELTA_ARC_TUBE_MM, arc_color);
        }
        let max_wedge = (DELTA_WEDGE_MAX_DEG as f32).to_radians();
        if style.wedge && !overlay.refused && delta.abs() <= max_wedge {
            // A sliver strong, a wide wedge faint (it lies over the table and the arm).
            let [r, g, b, _] = palette::DELTA_WEDGE;
            let alpha = WEDGE_ALPHA.0 + (WEDGE_ALPHA.1 - WEDGE_ALPHA.0) * delta.abs() / max_wedge;
            for k in 0..steps {
                self.flat_triangle(
                    Layer::Annotation(Stack::Wedge),
                    start,
                    start + point(k),
                    start + point(k + 1),
                    [r, g, b, alpha],
                );
            }
        }
    }

    /// A thin line along the arrow `direction` (table plane, mm: the arrow's own length) from
    /// its tip out to `length` mm from `start`; nothing when the arrow is (nearly) zero or
    /// reaches that far itself.
    fn ray(&mut self, level: Stack, start: Vec3, direction: Vec2, length: f32, color: [f32; 3]) {
        if !(direction.length() > 1e-3 && direction.length() < length) {
            return;
        }
        let tip = start + direction.extend(0.0);
        let end = start + (direction.normalize() * length).extend(0.0);
        self.between(
            Layer::Annotation(level),
            MeshKind::Cylinder,
            tip,
            end,
            DELTA_RAY_MM,
            opaque(color),
        );
    }

    /// A flat triangle `apex`, `a`, `b` lying in a horizontal plane (a cone squashed flat: its
    /// base circle is the segment a–b, its tip the apex), its lit side up.
    fn flat_triangle(&mut self, layer: Layer, apex: Vec3, a: Vec3, b: Vec3, color: [f32; 4]) {
        let base_mid = (a + b) * 0.5;
        let half = (b - a) * 0.5;
        let axis = apex - base_mid;
        if !(half.length() > 1e-4 && axis.length() > 1e-4) {
            return;
        }
        // A right-handed (u, v, w) keeps the counter-clockwise faces front-facing; the base
        // circle spans u and the flattened v = up, so the normals point up and down.
        let up = Vec3::Z * FLAT_THICKNESS_MM;
        let u = if half.cross(up).dot(axis) >= 0.0 {
            half
        } else {
            -half
        };
        let model = Mat4::from_cols(
            u.extend(0.0),
            up.extend(0.0),
            axis.extend(0.0),
            base_mid.extend(1.0),
        );
        self.push(layer, MeshKind::Cone, model, color);
    }

    /// A polyline of thin tubes with round joints (subsampled above [`MAX_PATH_SEGMENTS`]).
    fn polyline(&mut self, points_mm: &[DVec3], radius: f32, color: [f32; 3]) {
        if points_mm.len() < 2 {
            return;
        }
        let stride = points_mm.len().div_ceil(MAX_PATH_SEGMENTS).max(1);
        let color = opaque(color);
        let mut previous = points_mm[0].as_vec3();
        self.sphere(Layer::Opaque, previous, radius, color);
        let last = points_mm.len() - 1;
        for index in (stride..last).step_by(stride).chain(std::iter::once(last)) {
            let point = points_mm[index].as_vec3();
            self.between(
                Layer::Opaque,
                MeshKind::Cylinder,
                previous,
                point,
                radius,
                color,
            );
            self.sphere(Layer::Opaque, point, radius, color);
            previous = point;
        }
    }
}

fn opaque(rgb: [f32; 3]) -> [f32; 4] {
    [rgb[0], rgb[1], rgb[2], 1.0]
}

/// The grid of the table: a line list on z = 0.4 mm, [`GRID_CELL_MM`] cells over ±[`TABLE_HALF_MM`].
pub fn grid_lines() -> Vec<LineVertex> {
    let cells = (2.0 * TABLE_HALF_MM / GRID_CELL_MM).round() as i32;
    let z = 0.4;
    let mut vertices = Vec::with_capacity(4 * (cells as usize + 1));
    for i in 0..=cells {
        let c = -TABLE_HALF_MM + i as f32 * GRID_CELL_MM;
        let rgb = if c.abs() < 1e-3 {
            palette::GRID_AXIS
        } else {
            palette::GRID
        };
        let color = Vec4::from((Vec3::from(rgb), 1.0)).to_array();
        for (a, b) in [
            (
                Vec3::new(c, -TABLE_HALF_MM, z),
                Vec3::new(c, TABLE_HALF_MM, z),
            ),
            (
                Vec3::new(-TABLE_HALF_MM, c, z),
                Vec3::new(TABLE_HALF_MM, c, z),
            ),
        ] {
            vertices.push(LineVertex {
                position: a.to_array(),
                color,
            });
            vertices.push(LineVertex {
                position: b.to_array(),
                color,
            });
        }
    }
    vertices
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test;

    fn scene(deg: [f64; 5]) -> SceneInput {
        SceneInput::new(Geometry::default(), Joints::from_deg(deg).expect("finite"))
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn gripper_fingers_reach_the_tcp() {
        let mut input = scene([0.0, 60.0, -60.0, -60.0, 0.0]);
        let mut instances = SceneInstances::default();
        let tcp = rm501_teachbox::kinematics::forward(&input.geometry, &input.joints)
            .translation
            .as_vec3();
        for opening in [0.0, 0.5, 1.0] {
            input.gripper_opening = opening;
            instances.build(&input);
            // Some box corner (a fingertip's inner edge) lies beside the TCP: half the gap
            // along n, half a finger's width along o.
            let nearest = instances.opaque[MeshKind::Box.index()]
                .iter()
                .flat_map(|inst| {
                    let m = Mat4::from_cols_array_2d(&inst.model);
                    [-0.5f32, 0.5].into_iter().flat_map(move |x| {
                        [-0.5f32, 0.5].into_iter().flat_map(move |y| {
                            [-0.5f32, 0.5]
                                .into_iter()
                                .map(move |z| m.transform_point3(Vec3::new(x, y, z)))
                        })
                    })
                })
                .map(|p| (p - tcp).length())
                .fold(f32::INFINITY, f32::min);
            let corner = (0.5 * gripper_gap_mm(opening)).hypot(0.5 * FINGER_WIDTH_MM);
            assert!(
                (nearest - corner).abs() < 1e-3,
                "opening {opening}: nearest box corner {nearest} mm from the TCP, not {corner}"
            );
        }
    }

    /// The distance from `point` to the nearest inner-face tip centre, local (±½, 0, ½), of any
    /// box in `boxes`.
    fn nearest_inner_tip(boxes: &[Instance], point: Vec3) -> f32 {
        boxes
            .iter()
            .flat_map(|inst| {
                let m = Mat4::from_cols_array_2d(&inst.model);
                [-0.5f32, 0.5].map(|x| m.transform_point3(Vec3::new(x, 0.0, 0.5)))
            })
            .map(|p| (p - point).length())
            .fold(f32::INFINITY, f32::min)
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn the_drawn_fingers_end_at_finger_tips_mm_for_every_opening() {
        let mut input = scene([20.0, 50.0, -70.0, -40.0, 35.0]);
        input.ghost_joints =
            Some(Joints::from_deg([-30.0, 40.0, -50.0, -20.0, -60.0]).expect("finite"));
        let mut instances = SceneInstances::default();
        for opening in [0.0, 0.3, 1.0, f32::NAN, -2.0, 7.0] {
            input.gripper_opening = opening;
            instances.build(&input);
            let mut ghost = input.clone();
            ghost.joints = input.ghost_joints.expect("set");
            for (layer, scene) in [(&instances.opaque, &input), (&instances.ghost, &ghost)] {
                let tips = finger_tips_mm(scene);
                for tip in tips {
                    let miss = nearest_inner_tip(&layer[MeshKind::Box.index()], tip);
                    assert!(
                        miss < 1e-3,
                        "opening {opening}: no finger ends at {tip} ({miss} mm)"
                    );
                }
                let gap = tips[0].distance(tips[1]);
                assert!((gap - gripper_gap_mm(opening)).abs() < 1e-3, "gap {gap}");
            }
        }
        // NaN and values beyond the ends draw like the ends.
        assert_eq!(gripper_gap_mm(f32::NAN), GRIPPER_OPEN_GAP_MM);
        assert_eq!(gripper_gap_mm(7.0), GRIPPER_OPEN_GAP_MM);
        assert_eq!(gripper_gap_mm(-2.0), GRIPPER_CLOSED_GAP_MM);
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn delta_label_sits_at_the_end_of_the_arc_on_the_corrected_a0() {
        let a0 = glam::DVec2::new(0.5, 0.0);
        let delta_rad = 20f64.to_radians();
        let overlay = CorrectionOverlay {
            p0_new_mm: glam::DVec2::new(300.0, 100.0),
            a0_uncorrected: a0,
            a0_corrected: glam::DVec2::from_angle(delta_rad).rotate(a0),
            delta_rad,
            refused: false,
        };
        let (centre, radius_mm) = overlay.arc_centre_and_radius_mm();
        let label = overlay.delta_label_mm();
        let along = (label - centre).truncate();
        assert!((along.length() - radius_mm).abs() < 1e-9);
        assert!(
            along.normalize().angle_to(overlay.a0_corrected).abs() < 1e-9,
            "label on the corrected a⁰"
        );
        assert_eq!(radius_mm, crate::DELTA_ARC_RADIUS_MM);
        assert_eq!(centre.z, crate::DELTA_ARC_LIFT_MM);
        // A vertical tool (a⁰ = 0): the label falls back to the arc's centre.
        let vertical = CorrectionOverlay {
            a0_uncorrected: glam::DVec2::ZERO,
            a0_corrected: glam::DVec2::ZERO,
            ..overlay
        };
        assert_eq!(vertical.delta_label_mm(), centre);
    }

    fn worked_example_overlay() -> CorrectionOverlay {
        let delta_rad = 3.0327f64.to_radians();
        let a0 = glam::DVec2::new(0.5, 0.0);
        CorrectionOverlay {
            p0_new_mm: glam::DVec2::new(377.5, 20.0),
            a0_uncorrected: a0,
            a0_corrected: glam::DVec2::from_angle(delta_rad).rotate(a0),
            delta_rad,
            refused: false,
        }
    }

    fn annotation_len(instances: &SceneInstances) -> usize {
        Layer::ALL
            .iter()
            .filter(|layer| matches!(layer, Layer::Annotation(_)))
            .map(|&layer| instances.layer_len(layer))
            .sum()
    }

    /// The construction is drawn last without depth test (never in the depth-tested layers), the
    /// arc at its radius on top of everything else of it, the wedge translucent.
    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn the_construction_is_drawn_on_top_with_the_arc_last() {
        let mut input = scene([0.0, 60.0, -60.0, -60.0, 15.0]);
        let mut instances = SceneInstances::default();
        instances.build(&input);
        let (plain_opaque, plain_annotation) = (
            instances.layer_len(Layer::Opaque),
            annotation_len(&instances),
        );
        assert!(
            instances.layer_len(Layer::Annotation(Stack::P0)) >= 3,
            "p⁰ and its marker"
        );
        assert!(instances.layer_len(Layer::Annotation(Stack::A0Now)) >= 2);
        input.correction = Some(worked_example_overlay());
        instances.build(&input);
        assert_eq!(
            instances.layer_len(Layer::Opaque),
            plain_opaque,
            "the overlay adds nothing to the depth-tested scene"
        );
        assert!(annotation_len(&instances) > plain_annotation + 10);
        // The arc's tubes lie on the circle of DELTA_ARC_RADIUS_MM about p⁰_new.
        let overlay = worked_example_overlay();
        let (centre, radius_mm) = overlay.arc_centre_and_radius_mm();
        let arc = &instances.layer(Layer::Annotation(Stack::Arc))[MeshKind::Cylinder.index()];
        assert!(arc.len() >= 2);
        for tube in arc {
            let start = Vec3::from_slice(&tube.model[3][..3]);
            let off = (start.as_dvec3() - centre).length() - radius_mm;
            assert!(
                off.abs() < 1e-2,
                "an arc tube starts {off} mm off the circle"
            );
        }
        let wedge = instances.layer(Layer::Annotation(Stack::Wedge));
        assert!(wedge.iter().flatten().count() >= 2);
        assert!(
            wedge
                .iter()
                .flatten()
                .all(|i| i.color[3] < 1.0 && i.color[3] > 0.5)
        );
        assert!(Stack::Wedge.is_translucent() && !Stack::Arc.is_translucent());
        // No wedge over a large Δ.
        input.correction = Some(CorrectionOverlay {
            delta_rad: 120f64.to_radians(),
            ..overlay
        });
        instances.build(&input);
        assert_eq!(instances.layer_len(Layer::Annotation(Stack::Wedge)), 0);
        assert!(instances.layer_len(Layer::Annotation(Stack::Arc)) > 60);
    }

    /// A refused jog's would-be correction: red and dashed, no wedge.
    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn a_refused_correction_is_drawn_red_and_dashed() {
        let mut input = scene([0.0, 60.0, -60.0, -60.0, 15.0]);
        input.correction = Some(CorrectionOverlay {
            delta_rad: 20f64.to_radians(),
            ..worked_example_overlay()
        });
        let mut instances = SceneInstances::default();
        instances.build(&input);
        let arc = instances.layer_len(Layer::Annotation(Stack::Arc));
        assert!(instances.layer_len(Layer::Annotation(Stack::Wedge)) > 0);
        input.correction = input
            .correction
            .map(|o| CorrectionOverlay { refused: true, ..o });
        instances.build(&input);
        assert_eq!(instances.layer_len(Layer::Annotation(Stack::Wedge)), 0);
        let refused_arc = instances.layer_len(Layer::Annotation(Stack::Arc));
        assert!(refused_arc < arc, "dashed: {refused_arc} of {arc}");
        let red = opaque(palette::REFUSED);
        for level in [Stack::After, Stack::Arc] {
            let layer = instances.layer(Layer::Annotation(level));
            assert!(layer.iter().flatten().all(|i| i.color == red), "{level:?}");
        }
    }

    /// The comparison arm draws only from its first joint that differs, nothing when none does,
    /// and its correction beside the main one.
    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn the_comparison_arm_draws_from_the_first_joint_that_differs() {
        let main = [0.0, 60.0, -30.0, 60.0, 0.0];
        let mut input = scene(main);
        let mut instances = SceneInstances::default();
        let mut counts = Vec::new();
        for first in 0..5 {
            let mut other = main;
            for deg in &mut other[first..] {
                *deg -= 20.0;
            }
            input.comparison_joints = Some(Joints::from_deg(other).expect("finite"));
            assert_eq!(input.comparison_arm().map(|(_, f)| f), Some(first));
            instances.build(&input);
            let drawn = instances.layer_len(Layer::Comparison);
            assert!(drawn > 0, "joint {first}");
            assert!(
                instances
                    .comparison
                    .iter()
                    .flatten()
                    .all(|i| i.color[3] < 1.0),
                "translucent"
            );
            counts.push(drawn);
        }
        assert!(
            counts.windows(2).all(|w| w[0] > w[1]),
            "fewer links the later the arms part: {counts:?}"
        );
        // The same pose (to 10⁻⁵ rad): no second arm.
        let mut same = input.joints.rad();
        same[3] += 1e-5;
        input.comparison_joints = Some(Joints::from_rad(same).expect("finite"));
        assert_eq!(input.comparison_arm(), None);
        instances.build(&input);
        assert_eq!(instances.layer_len(Layer::Comparison), 0);
        // Its correction: the orange a⁰ and arc, in its own level; with the main one beside it
        // the apex and the a⁰ before are not drawn twice.
        input.correction = Some(worked_example_overlay());
        instances.build(&input);
        let before = instances.layer_len(Layer::Annotation(Stack::Before));
        input.comparison_correction = Some(CorrectionOverlay {
            delta_rad: -176f64.to_radians(),
            ..worked_example_overlay()
        });
        instances.build(&input);
        assert_eq!(
            instances.layer_len(Layer::Annotation(Stack::Before)),
            before
        );
        assert!(instances.layer_len(Layer::Annotation(Stack::Comparison)) > 80);
        input.correction = None;
        instances.build(&input);
        assert_eq!(
            instances.layer_len(Layer::Annotation(Stack::Before)),
            before
        );
    }

    #[test]
    #[cfg_attr(target_arch = "wasm32", wasm_bindgen_test)]
    fn ghost_goes_to_the_translucent_layer_and_long_paths_are_capped() {
        let mut input = scene([0.0; 5]);
        input.ghost_joints = Some(Joints::from_deg([30.0, 20.0, -30.0, 0.0, 0.0]).expect("finite"));
        input.tcp_path_mm = (0..10_000)
            .map(|i| DVec3::new(i as f64 * 0.1, 0.0, 300.0))
            .collect();
        let mut instances = SceneInstances::default();
        instances.build(&input);
        assert!(instances.ghost.iter().map(Vec::len).sum::<usize>() > 10);
        assert!(instances.ghost.iter().flatten().all(|i| i.color[3] < 1.0));
        assert!(instances.opaque.iter().flatten().all(|i| i.color[3] == 1.0));
        assert!(
            instances.len() < 2 * MAX_PATH_SEGMENTS + 400,
            "{} instances",
            instances.len()
        );
    }
}
