//! Forward and inverse kinematics (*Vorwärtsrechnung*, *Rückwärtsrechnung*) of the RM-501.
//!
//! Frames: the base frame BKS (origin on the table on the waist axis, z up, x forward at θ1 = 0,
//! millimetres) and the tool frame (columns n, o, a and the TCP p of the task's pose matrix S).
//! Joint angles follow the one convention of the project ("positive up", see ARCHITECTURE.md):
//! θ2 is the elevation of the upper arm, θ3 the elbow angle relative to it, θ4 the pitch relative
//! to the forearm, φ = θ2 + θ3 + θ4 the tool's elevation, θ5 the roll about the approach axis.
//! Everything here is f64 and radians.

use crate::math::{nearest_turn, wrap_pi};
use glam::{DAffine3, DMat3, DVec3};
use serde::Serialize;
use std::fmt;

/// Number of joints.
pub const JOINT_COUNT: usize = 5;

/// `|c3| ≤ 1 + C3_CLAMP_TOL` counts as reachable (clamped to ±1): a stretched arm stays reachable.
pub const C3_CLAMP_TOL: f64 = 1e-12;
/// Slack for joint-limit checks, in degrees: a pose exactly at a limit stays within it.
pub const LIMIT_SLACK_DEG: f64 = 1e-9;
/// `|a⁰| ≤ A0_ZERO_TOL`: the tool is vertical (a⁰ counts as the zero vector).
pub const A0_ZERO_TOL: f64 = 1e-9;
/// `|p⁰| ≤ P0_ZERO_TOL_MM`: the TCP is on the waist axis (p⁰ counts as the zero vector).
pub const P0_ZERO_TOL_MM: f64 = 1e-9;
/// Largest |RᵀR − I| element for which a rotation part counts as orthonormal.
pub const ORTHONORMAL_TOL: f64 = 1e-6;
/// Largest |S(2,3)·S(1,4) − S(1,3)·S(2,4)| (mm) for which a frame satisfies the 5-axis condition.
pub const DEGENERACY_TOL_MM: f64 = 1e-6;

/// Link lengths in millimetres (REFERENCE.md §1). The tool length is a setting.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Geometry {
    /// Table → shoulder axis, `d1`.
    pub base_to_shoulder_mm: f64,
    /// Upper arm, shoulder → elbow, `a2`.
    pub upper_arm_mm: f64,
    /// Forearm, elbow → wrist-pitch axis, `a3`.
    pub forearm_mm: f64,
    /// Wrist-pitch axis → flange (for drawing the gripper).
    pub wrist_to_flange_mm: f64,
    /// Wrist-pitch axis → TCP, `d5` (215 mm: tip of the standard gripper).
    pub tool_mm: f64,
}

impl Default for Geometry {
    fn default() -> Self {
        Self {
            base_to_shoulder_mm: 250.0,
            upper_arm_mm: 220.0,
            forearm_mm: 160.0,
            wrist_to_flange_mm: 65.0,
            tool_mm: 215.0,
        }
    }
}

/// Joint ranges in radians (REFERENCE.md §1).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JointLimits {
    pub min_rad: [f64; JOINT_COUNT],
    pub max_rad: [f64; JOINT_COUNT],
}

impl Default for JointLimits {
    fn default() -> Self {
        let deg = |v: [f64; 5]| v.map(f64::to_radians);
        Self {
            min_rad: deg([-150.0, -30.0, -90.0, -90.0, -180.0]),
            max_rad: deg([150.0, 100.0, 0.0, 90.0, 180.0]),
        }
    }
}

/// A joint that is outside its range: which joint (1…5), its value, its range, all in degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JointOutOfLimit {
    /// 1-based joint number.
    pub joint: usize,
    pub value_deg: f64,
    pub min_deg: f64,
    pub max_deg: f64,
}

impl JointOutOfLimit {
    /// How far (degrees) the value lies beyond the violated limit.
    pub fn excess_deg(&self) -> f64 {
        if self.value_deg > self.max_deg {
            self.value_deg - self.max_deg
        } else {
            self.min_deg - self.value_deg
        }
    }
}

impl fmt::Display for JointOutOfLimit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (side, limit) = if self.value_deg > self.max_deg {
            ("above its maximum", self.max_deg)
        } else {
            ("below its minimum", self.min_deg)
        };
        write!(
            f,
            "J{} would be at {:.3}°, {:.3}° {} of {:.1}° (range {:.1}° … {:.1}°)",
            self.joint,
            self.value_deg,
            self.excess_deg(),
            side,
            limit,
            self.min_deg,
            self.max_deg
        )
    }
}

impl JointLimits {
    /// The first joint outside its range (with [`LIMIT_SLACK_DEG`]), if any.
    pub fn violation(&self, joints: &Joints) -> Option<JointOutOfLimit> {
        let slack = LIMIT_SLACK_DEG.to_radians();
        (0..JOINT_COUNT).find_map(|i| {
            let v = joints.rad[i];
            (!(v >= self.min_rad[i] - slack && v <= self.max_rad[i] + slack)).then(|| {
                JointOutOfLimit {
                    joint: i + 1,
                    value_deg: v.to_degrees(),
                    min_deg: self.min_rad[i].to_degrees(),
                    max_deg: self.max_rad[i].to_degrees(),
                }
            })
        })
    }

    /// `Ok` when every joint is within its range.
    ///
    /// # Errors
    /// The first [`JointOutOfLimit`].
    pub fn check(&self, joints: &Joints) -> Result<(), JointOutOfLimit> {
        self.violation(joints).map_or(Ok(()), Err)
    }
}

/// Five finite joint angles θ1…θ5 in radians. Construction rejects NaN and ±∞; joint limits
/// are a separate check ([`JointLimits::check`]) because IK also reports out-of-limit solutions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Joints {
    rad: [f64; JOINT_COUNT],
}

/// A joint vector with a NaN or infinite entry.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct NotFinite {
    /// 1-based index of the first bad entry.
    pub joint: usize,
}

impl fmt::Display for NotFinite {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "J{} is not a finite number", self.joint)
    }
}

impl Joints {
    /// All zero: the arm stretched horizontally along +x.
    pub const ZERO: Self = Self { rad: [0.0; JOINT_COUNT] };

    /// From radians.
    ///
    /// # Errors
    /// [`NotFinite`] naming the first NaN/∞ entry.
    pub fn from_rad(rad: [f64; JOINT_COUNT]) -> Result<Self, NotFinite> {
        match rad.iter().position(|v| !v.is_finite()) {
            Some(i) => Err(NotFinite { joint: i + 1 }),
            None => Ok(Self { rad }),
        }
    }

    /// From radians in a `const` context; `None` if an entry is NaN or infinite.
    pub const fn from_rad_const(rad: [f64; JOINT_COUNT]) -> Option<Self> {
        let mut i = 0;
        while i < JOINT_COUNT {
            if !rad[i].is_finite() {
                return None;
            }
            i += 1;
        }
        Some(Self { rad })
    }

    /// From degrees (the UI/CLI edge).
    ///
    /// # Errors
    /// [`NotFinite`] naming the first NaN/∞ entry.
    pub fn from_deg(deg: [f64; JOINT_COUNT]) -> Result<Self, NotFinite> {
        Self::from_rad(deg.map(f64::to_radians))
    }

    /// The angles in radians.
    pub fn rad(&self) -> [f64; JOINT_COUNT] {
        self.rad
    }

    /// The angles in degrees.
    pub fn deg(&self) -> [f64; JOINT_COUNT] {
        self.rad.map(f64::to_degrees)
    }

    /// θ_i in radians, `index` 0-based.
    pub fn get(&self, index: usize) -> f64 {
        self.rad[index]
    }

    /// Tool elevation φ = θ2 + θ3 + θ4 (radians).
    pub fn tool_elevation_rad(&self) -> f64 {
        self.rad[1] + self.rad[2] + self.rad[3]
    }

    /// Squared joint-space distance (radians²), used to rank solutions.
    pub fn distance_sq(&self, other: &Joints) -> f64 {
        self.rad.iter().zip(other.rad.iter()).map(|(a, b)| (a - b) * (a - b)).sum()
    }
}

/// The task's 3×4 frame (rows x, y, z; columns n, o, a, p) of a pose `base_from_tool`.
pub fn frame_rows(base_from_tool: &DAffine3) -> [[f64; 4]; 3] {
    let m = base_from_tool.matrix3;
    let p = base_from_tool.translation;
    let (n, o, a) = (m.x_axis, m.y_axis, m.z_axis);
    [[n.x, o.x, a.x, p.x], [n.y, o.y, a.y, p.y], [n.z, o.z, a.z, p.z]]
}

/// A pose `base_from_tool` from the task's 3×4 frame rows (no validation: see [`validate_frame`]).
pub fn affine_from_rows(rows: &[[f64; 4]; 3]) -> DAffine3 {
    let col = |j: usize| DVec3::new(rows[0][j], rows[1][j], rows[2][j]);
    DAffine3 { matrix3: DMat3::from_cols(col(0), col(1), col(2)), translation: col(3) }
}

/// The 5-axis (degeneracy) residual S(2,3)·S(1,4) − S(1,3)·S(2,4) = a_y·p_x − a_x·p_y, in mm.
/// Zero for every pose the RM-501 can take.
pub fn degeneracy_residual_mm(base_from_tool: &DAffine3) -> f64 {
    let a = base_from_tool.matrix3.z_axis;
    let p = base_from_tool.translation;
    a.y * p.x - a.x * p.y
}

/// Why a frame is not a pose of the RM-501 (the task's `FRAMEINVALID`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum FrameInvalid {
    /// An element is NaN or infinite.
    NotFinite,
    /// The rotation part is not orthonormal and right-handed within [`ORTHONORMAL_TOL`].
    NotOrthonormal { deviation: f64 },
    /// a⁰ and p⁰ are not linearly dependent: S(2,3)·S(1,4) ≠ S(1,3)·S(2,4).
    Degenerate { residual_mm: f64 },
}

impl fmt::Display for FrameInvalid {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NotFinite => write!(f, "invalid frame: an element is NaN or infinite"),
            Self::NotOrthonormal { deviation } => write!(
                f,
                "invalid frame: n, o, a are not an orthonormal right-handed basis (deviation {deviation:.3e})"
            ),
            Self::Degenerate { residual_mm } => write!(
                f,
                "invalid frame for a 5-axis arm: a⁰ and p⁰ are not parallel, S(2,3)·S(1,4) − S(1,3)·S(2,4) = {residual_mm:.6} mm"
            ),
        }
    }
}

/// Checks that a frame is finite, orthonormal and satisfies the 5-axis condition.
///
/// # Errors
/// The first [`FrameInvalid`] reason found.
pub fn validate_frame(base_from_tool: &DAffine3) -> Result<(), FrameInvalid> {
    let m = base_from_tool.matrix3;
    if !(m.is_finite() && base_from_tool.translation.is_finite()) {
        return Err(FrameInvalid::NotFinite);
    }
    let gram = m.transpose() * m - DMat3::IDENTITY;
    let mut deviation = gram.to_cols_array().iter().fold(0.0_f64, |acc, v| acc.max(v.abs()));
    deviation = deviation.max((m.determinant() - 1.0).abs());
    if !(deviation <= ORTHONORMAL_TOL) {
        return Err(FrameInvalid::NotOrthonormal { deviation });
    }
    let residual_mm = degeneracy_residual_mm(base_from_tool);
    if !(residual_mm.abs() <= DEGENERACY_TOL_MM) {
        return Err(FrameInvalid::Degenerate { residual_mm });
    }
    Ok(())
}

/// Every link frame of the arm, `base_from_*`, for drawing and for FK (the Vorwärtsrechnung).
///
/// Link frames: origin on the joint axis, x along the link (in the arm plane), y along the
/// joint's horizontal axis. `tool` is the task's tool frame (x = n, y = o, z = a, origin = TCP).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkFrames {
    /// Rotated by θ1 about base z, origin on the table.
    pub waist: DAffine3,
    /// On the shoulder axis (height d1), x along the upper arm.
    pub shoulder: DAffine3,
    /// On the elbow axis, x along the forearm.
    pub elbow: DAffine3,
    /// On the wrist-pitch axis, x along the approach direction a, before the roll.
    pub wrist: DAffine3,
    /// At the flange, rolled by θ5, axes as `tool`.
    pub flange: DAffine3,
    /// The tool frame at the TCP.
    pub tool: DAffine3,
}

/// Columns n = z, o = −y, a = x: the tool frame expressed in a rolled wrist frame.
const WRIST_FROM_TOOL_AXES: DMat3 = DMat3::from_cols(
    DVec3::new(0.0, 0.0, 1.0),
    DVec3::new(0.0, -1.0, 0.0),
    DVec3::new(1.0, 0.0, 0.0),
);

/// All link frames for the given joints.
pub fn link_frames(geometry: &Geometry, joints: &Joints) -> LinkFrames {
    let [t1, t2, t3, t4, t5] = joints.rad;
    // Ry(−θ) turns +x upwards by θ: the "positive up" convention.
    let pitch = |angle: f64| DAffine3::from_rotation_y(-angle);
    let along_x = |len: f64| DAffine3::from_translation(DVec3::new(len, 0.0, 0.0));
    let waist = DAffine3::from_rotation_z(t1);
    let shoulder =
        waist * DAffine3::from_translation(DVec3::new(0.0, 0.0, geometry.base_to_shoulder_mm)) * pitch(t2);
    let elbow = shoulder * along_x(geometry.upper_arm_mm) * pitch(t3);
    let wrist = elbow * along_x(geometry.forearm_mm) * pitch(t4);
    let rolled_axes = DAffine3::from_rotation_x(t5) * DAffine3::from_mat3(WRIST_FROM_TOOL_AXES);
    let flange = wrist * along_x(geometry.wrist_to_flange_mm) * rolled_axes;
    let tool = wrist * along_x(geometry.tool_mm) * rolled_axes;
    LinkFrames { waist, shoulder, elbow, wrist, flange, tool }
}

/// Forward kinematics (*Vorwärtsrechnung*): joints → pose `base_from_tool` in closed form
/// (REFERENCE.md §2).
///
/// ```
/// use rm501_teachbox::kinematics::{forward, Geometry, Joints};
/// let pose = forward(&Geometry::default(), &Joints::ZERO);
/// assert!((pose.translation - glam::DVec3::new(595.0, 0.0, 250.0)).length() < 1e-9);
/// assert!((pose.matrix3.z_axis - glam::DVec3::X).length() < 1e-12); // a = (1, 0, 0)
/// ```
pub fn forward(geometry: &Geometry, joints: &Joints) -> DAffine3 {
    let [t1, t2, t3, _, t5] = joints.rad;
    let phi = joints.tool_elevation_rad();
    let (s1, c1) = t1.sin_cos();
    let (s5, c5) = t5.sin_cos();
    let (sp, cp) = phi.sin_cos();
    let Geometry { base_to_shoulder_mm: d1, upper_arm_mm: a2, forearm_mm: a3, tool_mm: d5, .. } =
        *geometry;
    let r = a2 * t2.cos() + a3 * (t2 + t3).cos() + d5 * cp;
    let z = d1 + a2 * t2.sin() + a3 * (t2 + t3).sin() + d5 * sp;
    let a = DVec3::new(c1 * cp, s1 * cp, sp);
    let n = DVec3::new(-c1 * sp * c5 + s1 * s5, -s1 * sp * c5 - c1 * s5, cp * c5);
    let o = DVec3::new(c1 * sp * s5 + s1 * c5, s1 * sp * s5 - c1 * c5, -cp * s5);
    DAffine3 { matrix3: DMat3::from_cols(n, o, a), translation: DVec3::new(c1 * r, s1 * r, z) }
}

/// The robot as the kinematics see it: geometry and joint ranges.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Robot {
    pub geometry: Geometry,
    pub limits: JointLimits,
}

impl Robot {
    /// [`forward`] with this robot's geometry.
    pub fn forward(&self, joints: &Joints) -> DAffine3 {
        forward(&self.geometry, joints)
    }

    /// [`inverse`] with this robot's geometry and limits.
    ///
    /// # Errors
    /// [`FrameInvalid`] as [`inverse`].
    pub fn inverse(&self, base_from_tool: &DAffine3, current: Option<&Joints>) -> Result<IkResult, FrameInvalid> {
        inverse(&self.geometry, &self.limits, base_from_tool, current)
    }
}

/// Which of the two waist angles a solution uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WaistBranch {
    /// θ1 = atan2(p_y, p_x) (or from a⁰ / the current θ1 when p⁰ ≈ 0): the arm faces the TCP.
    Front,
    /// θ1 + 180°: the arm leans back over the waist axis.
    Back,
}

/// The sign of the elbow angle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Elbow {
    /// θ3 ≤ 0: the only elbow the RM-501 can reach.
    Down,
    /// θ3 > 0: geometrically valid, outside the RM-501's elbow range.
    Up,
}

/// One geometric IK solution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IkSolution {
    pub joints: Joints,
    pub branch: WaistBranch,
    pub elbow: Elbow,
    /// `None` when every joint is within its range, else the first violation.
    pub violation: Option<JointOutOfLimit>,
}

impl IkSolution {
    /// Every joint within its range.
    pub fn within_limits(&self) -> bool {
        self.violation.is_none()
    }
}

/// The solution kinds of the task's `T_RW_LOESUNGSTYP`, counting in-limit solutions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum IkKind {
    /// `KEINE_LOESUNG`.
    None,
    /// `EINE_LOESUNG`.
    One,
    /// `ZWEI_LOESUNGEN` (one per waist branch).
    Two,
    /// `REDUKTIONSLOESUNG`: TCP on the waist axis with the tool vertical; θ1 is free and kept.
    Reduction,
}

impl IkKind {
    /// The CLI/JS name: "none", "one", "two", "reduction".
    pub fn name(self) -> &'static str {
        match self {
            Self::None => "none",
            Self::One => "one",
            Self::Two => "two",
            Self::Reduction => "reduction",
        }
    }
}

/// Why a pose has no in-limit solution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum NoSolution {
    /// The wrist point is out of the arm's reach (|c3| > 1).
    Unreachable { wrist_distance_mm: f64, min_reach_mm: f64, max_reach_mm: f64 },
    /// Geometric solutions exist but each violates a joint limit; this is the nearest one's.
    JointOutOfLimit(JointOutOfLimit),
}

impl fmt::Display for NoSolution {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Unreachable { wrist_distance_mm, min_reach_mm, max_reach_mm } => {
                let (gap_mm, side) = reach_gap_mm(*wrist_distance_mm, *min_reach_mm, *max_reach_mm);
                write!(
                    f,
                    "unreachable: the wrist point is {wrist_distance_mm:.4} mm from the shoulder, {} mm {} the arm's reach of {min_reach_mm:.1} … {max_reach_mm:.1} mm",
                    small_mm_text(gap_mm),
                    if side > 0 { "beyond" } else { "inside" }
                )
            }
            Self::JointOutOfLimit(v) => write!(f, "out of range: {v}"),
        }
    }
}

/// How far (mm) a wrist distance lies outside the reach `min … max`, and on which side:
/// `+1` beyond the maximum, `−1` inside the minimum (`0` within reach).
pub fn reach_gap_mm(wrist_distance_mm: f64, min_reach_mm: f64, max_reach_mm: f64) -> (f64, i8) {
    if wrist_distance_mm > max_reach_mm {
        (wrist_distance_mm - max_reach_mm, 1)
    } else if wrist_distance_mm < min_reach_mm {
        (min_reach_mm - wrist_distance_mm, -1)
    } else {
        (0.0, 0)
    }
}

/// A small length for a message: four decimals, or scientific notation below 0.1 µm (so a gap of
/// nanometres never reads as "0.0000 mm").
pub fn small_mm_text(mm: f64) -> String {
    if mm.abs() >= 1e-4 || mm == 0.0 { format!("{mm:.4}") } else { format!("{mm:.1e}") }
}

/// The result of the Rückwärtsrechnung for a valid frame (the task's `T_RW_LOESUNG`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IkResult {
    pub kind: IkKind,
    /// All geometric solutions: in-limit first, then nearest to the current joints.
    pub solutions: Vec<IkSolution>,
    /// Set when `kind` is [`IkKind::None`].
    pub reason: Option<NoSolution>,
}

impl IkResult {
    /// The best in-limit solution (nearest to the current joints), if any.
    pub fn best(&self) -> Option<&IkSolution> {
        self.solutions.first().filter(|s| s.within_limits())
    }
}

/// θ5 + k·360° nearest the current roll (a jog must not spin the wrist a full turn); on a tie,
/// exactly 180° away, the representative within the J5 range.
fn nearest_roll(t5: f64, current_rad: f64, limits: &JointLimits) -> f64 {
    let near = nearest_turn(t5, current_rad);
    let other = if near > current_rad { near - 2.0 * std::f64::consts::PI } else { near + 2.0 * std::f64::consts::PI };
    let tie = ((near - current_rad).abs() - std::f64::consts::PI).abs() <= 1e-9;
    let slack = LIMIT_SLACK_DEG.to_radians();
    let in_range = |v: f64| v >= limits.min_rad[4] - slack && v <= limits.max_rad[4] + slack;
    if tie && !in_range(near) && in_range(other) { other } else { near }
}

/// Inverse kinematics (*Rückwärtsrechnung*) of a pose `base_from_tool` (REFERENCE.md §4).
///
/// `current` picks θ5 ± 360° nearest the current roll, keeps θ1 in the reduction case, and orders
/// the solutions (nearest first). Without it θ5 is the principal value and θ1 = 0 for a reduction.
///
/// ```
/// use rm501_teachbox::kinematics::{forward, inverse, Geometry, IkKind, JointLimits, Joints};
/// let g = Geometry::default();
/// let start = Joints::from_deg([10.0, 60.0, -60.0, -60.0, 15.0]).unwrap();
/// let ik = inverse(&g, &JointLimits::default(), &forward(&g, &start), Some(&start)).unwrap();
/// assert_eq!(ik.kind, IkKind::One);
/// assert!(ik.best().unwrap().joints.distance_sq(&start) < 1e-20);
/// ```
///
/// # Errors
/// [`FrameInvalid`] when the frame is not finite, not orthonormal, or violates the 5-axis condition.
pub fn inverse(
    geometry: &Geometry,
    limits: &JointLimits,
    base_from_tool: &DAffine3,
    current: Option<&Joints>,
) -> Result<IkResult, FrameInvalid> {
    validate_frame(base_from_tool)?;
    let m = base_from_tool.matrix3;
    let (n, o, a, p) = (m.x_axis, m.y_axis, m.z_axis, base_from_tool.translation);
    // Plain √(x² + y²): `hypot`'s overflow care costs more than the rest of a term here, and a
    // validated frame is finite (an overflow to ∞ just reads as unreachable).
    let norm = |x: f64, y: f64| (x * x + y * y).sqrt();
    let p0_len = norm(p.x, p.y);
    let a0_len = norm(a.x, a.y);
    let reduction = p0_len <= P0_ZERO_TOL_MM && a0_len <= A0_ZERO_TOL;
    let front_t1 = if p0_len > P0_ZERO_TOL_MM {
        p.y.atan2(p.x)
    } else if a0_len > A0_ZERO_TOL {
        a.y.atan2(a.x)
    } else {
        current.map_or(0.0, |c| c.rad[0])
    };
    let Geometry { base_to_shoulder_mm: d1, upper_arm_mm: a2, forearm_mm: a3, tool_mm: d5, .. } =
        *geometry;

    // Both waist branches share the wrist height z_w, |r_w|, c3 and the elbow offset β; the back
    // branch mirrors the front one (θ1 + π, φ → π − φ, r_w → −r_w, θ5 + π), so the trigonometry is
    // done once: this IK is a few hundred nanoseconds.
    let front_t1 = wrap_pi(front_t1);
    let (s1, c1) = front_t1.sin_cos();
    let radial = c1 * a.x + s1 * a.y; // cos φ on the front branch
    let phi_front = a.z.atan2(radial);
    // a = (c1·cφ, s1·cφ, sφ); normalising absorbs the tolerated deviation from a unit vector.
    let len = norm(a.z, radial);
    let (sp, cp) = if len > 0.0 { (a.z / len, radial / len) } else { phi_front.sin_cos() };
    let r_w_front = c1 * p.x + s1 * p.y - d5 * cp;
    let z_w = p.z - d1 - d5 * sp;
    let wrist_distance_mm = norm(r_w_front, z_w);
    let c3 = (r_w_front * r_w_front + z_w * z_w - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
    let mut solutions = Vec::with_capacity(4);
    if c3.abs() <= 1.0 + C3_CLAMP_TOL {
        let c3 = c3.clamp(-1.0, 1.0);
        let t3_mag = c3.acos();
        let s3_mag = (1.0 - c3 * c3).max(0.0).sqrt();
        // β = atan2(a3·sin θ3, a2 + a3·cos θ3) for θ3 = +t3_mag; the down elbow has −β.
        let beta_up = (a3 * s3_mag).atan2(a2 + a3 * c3);
        let t5_front = (s1 * n.x - c1 * n.y).atan2(s1 * o.x - c1 * o.y);
        for branch in [WaistBranch::Front, WaistBranch::Back] {
            let (t1, phi, r_w, mut t5) = match branch {
                WaistBranch::Front => (front_t1, phi_front, r_w_front, t5_front),
                WaistBranch::Back => (
                    wrap_pi(front_t1 + std::f64::consts::PI),
                    wrap_pi(std::f64::consts::PI - phi_front),
                    -r_w_front,
                    wrap_pi(t5_front + std::f64::consts::PI),
                ),
            };
            if let Some(cur) = current {
                t5 = nearest_roll(t5, cur.rad[4], limits);
            }
            let gamma = z_w.atan2(r_w);
            let elbows: &[(Elbow, f64, f64)] = if t3_mag == 0.0 {
                &[(Elbow::Down, 0.0, 0.0)]
            } else {
                &[(Elbow::Down, -t3_mag, -beta_up), (Elbow::Up, t3_mag, beta_up)]
            };
            for &(elbow, t3, beta) in elbows {
                let t2 = wrap_pi(gamma - beta);
                let t4 = wrap_pi(phi - t2 - t3);
                let joints = Joints { rad: [t1, t2, t3, t4, t5] };
                solutions.push(IkSolution { joints, branch, elbow, violation: limits.violation(&joints) });
            }
        }
    }

    let reference = current.copied().unwrap_or(Joints::ZERO);
    solutions.sort_by(|x, y| {
        x.violation
            .is_some()
            .cmp(&y.violation.is_some())
            .then(x.joints.distance_sq(&reference).total_cmp(&y.joints.distance_sq(&reference)))
    });
    let in_limits = solutions.iter().filter(|s| s.within_limits()).count();
    let (kind, reason) = match (in_limits, solutions.first()) {
        (0, None) => (
            IkKind::None,
            Some(NoSolution::Unreachable {
                wrist_distance_mm,
                min_reach_mm: (a2 - a3).abs(),
                max_reach_mm: a2 + a3,
            }),
        ),
        (0, Some(nearest)) => (IkKind::None, nearest.violation.map(NoSolution::JointOutOfLimit)),
        _ if reduction => (IkKind::Reduction, None),
        (1, _) => (IkKind::One, None),
        _ => (IkKind::Two, None),
    };
    Ok(IkResult { kind, solutions, reason })
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn link_frames_agree_with_closed_form() {
        let g = Geometry::default();
        for deg in [[0.0; 5], [30.0, 60.0, -60.0, -60.0, 15.0], [-120.0, 95.0, -85.0, 80.0, -170.0]] {
            let j = Joints::from_deg(deg).unwrap();
            let chain = link_frames(&g, &j).tool;
            let closed = forward(&g, &j);
            assert!(chain.abs_diff_eq(closed, 1e-9), "{deg:?}: {chain:?} vs {closed:?}");
        }
    }
}
