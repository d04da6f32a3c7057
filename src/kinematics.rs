//! Forward and inverse kinematics (*Vorwärtsrechnung*, *Rückwärtsrechnung*) of the RM-501.
//!
//! Frames: the base frame BKS (origin on the table on the waist axis, z up, x forward at θ1 = 0,
//! millimetres) and the tool frame (columns n, o, a and the TCP p of the task's pose matrix S).
//! Joint angles follow the one convention of the project ("positive up", see ARCHITECTURE.md):
//! θ2 is the elevation of the upper arm, θ3 the elbow angle relative to it, θ4 the pitch relative
//! to the forearm, φ = θ2 + θ3 + θ4 the tool's elevation, θ5 the roll about the approach axis.
//! Everything here is f64 and radians.

use crate::math::{nearest_turn, wrap_pi};
use glam::{DAffine3, DMat3, DVec2, DVec3};
use serde::Serialize;
use std::fmt;

/// Number of joints.
pub const JOINT_COUNT: usize = 5;

/// Relative precision to which a frame is taken as given: a frame is a pose of the RM-501 when a
/// valid 5-axis frame lies within it — rotation elements within `FRAME_PRECISION`, the TCP within
/// `FRAME_PRECISION · max(|p|, FRAME_LENGTH_FLOOR_MM)` mm. Seven significant decimal digits (Ada's
/// `FLOAT'Image`) are good to 5·10⁻⁷ of the value, single precision to 6·10⁻⁸: this accepts both
/// with margin, while a frame off by a micrometre at 400 mm (20× the 7-digit precision) stays invalid.
pub const FRAME_PRECISION: f64 = 1e-6;
/// The precision of frames this crate computes itself in f64 (Vorwärtsrechnung, Δ correction):
/// the XYZ jog and the readouts solve those, so a jog 0.1 µm beyond the reach is refused rather
/// than taken stretched. (f64 rounding of these frames is ~10⁻¹⁵ relative.)
pub const COMPUTED_FRAME_PRECISION: f64 = 1e-12;
/// Smallest length scale (mm) for the TCP's precision: the arm's size (its reach is 595 mm with
/// the standard tool). Rounding of the rotation elements moves the wrist point through the 215 mm
/// tool by ~10⁻⁶ × 215 mm whatever |p| is, so a TCP near the base origin must not be held to a
/// finer absolute precision than the arm itself.
pub const FRAME_LENGTH_FLOOR_MM: f64 = 500.0;
/// `|c3| ≤ 1 + C3_CLAMP_TOL` counts as reachable (clamped to ±1): a stretched arm stays reachable.
/// A wrist point beyond the reach by less than the TCP's precision is also reachable (stretched),
/// and the gap is reported in [`FrameProjection::reach_gap_mm`].
pub const C3_CLAMP_TOL: f64 = 1e-12;
/// Slack for joint-limit checks, in degrees: a pose exactly at a limit stays within it.
pub const LIMIT_SLACK_DEG: f64 = 1e-9;
/// A geometric IK solution outside its range by at most this much (degrees) is tried again on the
/// bound ([`inverse`] "settles" it): near a straight elbow, rounding of 10⁻¹⁶ in c3 becomes ~10⁻⁶°
/// in θ3, θ2 and θ4, so a pose *on* a bound would otherwise read as out of range.
pub const SETTLE_BAND_DEG: f64 = 1.0;
/// `|a⁰| ≤ A0_ZERO_TOL`: the tool is vertical (a⁰ counts as the zero vector) for the Δ correction's
/// cases. (The IK decides on the projected frame, where p⁰ ∥ a⁰ holds exactly; see [`project_frame`].)
pub const A0_ZERO_TOL: f64 = 1e-9;
/// `|p⁰| ≤ P0_ZERO_TOL_MM`: the TCP is on the waist axis (p⁰ counts as the zero vector) for the Δ
/// correction's cases.
pub const P0_ZERO_TOL_MM: f64 = 1e-9;
/// Largest |RᵀR − I| element (or |det R − 1|) for which a rotation part counts as orthonormal; the
/// nearest rotation is then used. Ten times [`FRAME_PRECISION`]: the Gram matrix sums three
/// products of elements that are each good to the precision.
pub const ORTHONORMAL_TOL: f64 = 1e-5;

/// Link lengths in millimetres (docs/ROBOT.md §1). The tool length is a setting.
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

/// Joint ranges in radians (docs/ROBOT.md §1).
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

    /// `true` when the value lies above the maximum (else below the minimum).
    pub fn above(&self) -> bool {
        self.value_deg > self.max_deg
    }

    /// The violated bound, degrees.
    pub fn bound_deg(&self) -> f64 {
        if self.above() {
            self.max_deg
        } else {
            self.min_deg
        }
    }

    /// The value for a message, with as many decimals as it takes to show that it is beyond the
    /// bound (never "100.000°" for 100.0000003°).
    pub fn value_text(&self) -> String {
        format!("{:.*}", self.decimals(), self.value_deg)
    }

    /// The excess for a message: three decimals, or scientific notation below 0.001° (never "0.000°").
    pub fn excess_text(&self) -> String {
        let e = self.excess_deg();
        if e >= 5e-4 {
            format!("{e:.3}")
        } else {
            format!("{e:.1e}")
        }
    }

    fn decimals(&self) -> usize {
        let e = self.excess_deg();
        if e >= 5e-4 {
            3
        } else {
            ((-e.log10()).ceil() as usize + 1).clamp(3, 15)
        }
    }
}

impl fmt::Display for JointOutOfLimit {
    /// The English sentence of the catalogue (`crate::refusal::limit_sentence`).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&crate::refusal::limit_sentence(
            self,
            crate::refusal::Lang::En,
        ))
    }
}

/// A configured angle for a message: one decimal, more only if the value needs them.
pub fn deg_text(deg: f64) -> String {
    let one = format!("{deg:.1}");
    if (one.parse::<f64>().unwrap_or(f64::NAN) - deg).abs() < 1e-9 {
        one
    } else {
        format!("{deg}")
    }
}

/// Degrees from radians, rounded to 10⁻⁹° so that a range configured as −30° reads −30, not
/// −29.999999999999996 (the limits are stored in radians).
fn configured_deg(rad: f64) -> f64 {
    let deg = rad.to_degrees();
    let rounded = (deg * 1e9).round() / 1e9;
    if rounded == 0.0 { 0.0 } else { rounded }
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
                    min_deg: configured_deg(self.min_rad[i]),
                    max_deg: configured_deg(self.max_rad[i]),
                }
            })
        })
    }

    /// The range of joint `index` (0-based) in degrees, as configured: [min, max].
    pub fn range_deg(&self, index: usize) -> [f64; 2] {
        [
            configured_deg(self.min_rad[index]),
            configured_deg(self.max_rad[index]),
        ]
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
    pub const ZERO: Self = Self {
        rad: [0.0; JOINT_COUNT],
    };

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
        self.rad
            .iter()
            .zip(other.rad.iter())
            .map(|(a, b)| (a - b) * (a - b))
            .sum()
    }
}

/// The task's 3×4 frame (rows x, y, z; columns n, o, a, p) of a pose `base_from_tool`.
pub fn frame_rows(base_from_tool: &DAffine3) -> [[f64; 4]; 3] {
    let m = base_from_tool.matrix3;
    let p = base_from_tool.translation;
    let (n, o, a) = (m.x_axis, m.y_axis, m.z_axis);
    [
        [n.x, o.x, a.x, p.x],
        [n.y, o.y, a.y, p.y],
        [n.z, o.z, a.z, p.z],
    ]
}

/// A pose `base_from_tool` from the task's 3×4 frame rows (no validation: see [`validate_frame`]).
pub fn affine_from_rows(rows: &[[f64; 4]; 3]) -> DAffine3 {
    let col = |j: usize| DVec3::new(rows[0][j], rows[1][j], rows[2][j]);
    DAffine3 {
        matrix3: DMat3::from_cols(col(0), col(1), col(2)),
        translation: col(3),
    }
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
    /// a⁰ and p⁰ are not linearly dependent: S(2,3)·S(1,4) ≠ S(1,3)·S(2,4), and no 5-axis frame
    /// lies within the frame's precision ([`FRAME_PRECISION`]).
    Degenerate {
        /// S(2,3)·S(1,4) − S(1,3)·S(2,4) = a_y·p_x − a_x·p_y of the input, mm.
        residual_mm: f64,
        /// The angle between the lines of a⁰ and p⁰, radians in [0, π/2].
        angle_rad: f64,
        /// How far the TCP of the nearest 5-axis frame is from the input's, mm.
        position_change_mm: f64,
        /// How far (radians) the nearest 5-axis frame tilts the tool.
        rotation_change_rad: f64,
        /// The precision the input was held to: TCP (mm) and rotation elements.
        position_precision_mm: f64,
        rotation_precision: f64,
    },
}

impl fmt::Display for FrameInvalid {
    /// The English sentence of the catalogue (`crate::refusal::frame_sentence`).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&crate::refusal::frame_sentence(
            self,
            crate::refusal::Lang::En,
        ))
    }
}

/// A number for a message: six decimals, or scientific notation when that would hide it or run long.
pub fn sci_text(x: f64) -> String {
    if x == 0.0 || (1e-3..1e6).contains(&x.abs()) {
        format!("{x:.6}")
    } else {
        format!("{x:.3e}")
    }
}

/// How far a frame was from the nearest frame the RM-501 can take, which [`inverse`] solves
/// instead (all zero for a frame computed by [`forward`], up to rounding).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct FrameProjection {
    /// Largest |RᵀR − I| element or |det R − 1| of the input's rotation part.
    pub orthonormality_deviation: f64,
    /// S(2,3)·S(1,4) − S(1,3)·S(2,4) of the input, mm (the task's 5-axis condition).
    pub degeneracy_residual_mm: f64,
    /// The angle between the lines of a⁰ and p⁰ in the input, radians (0 when either is ≈ 0).
    pub degeneracy_angle_rad: f64,
    /// |p' − p|: how far the TCP was moved onto the arm plane, mm.
    pub position_change_mm: f64,
    /// Largest |R' − R| element: how much the rotation part changed (orthonormalisation and tilt).
    pub rotation_change: f64,
    /// How far beyond (or inside) the arm's reach the wrist point was, mm, when that was within
    /// the TCP's precision and the arm was taken stretched (or folded) instead; 0 otherwise.
    pub reach_gap_mm: f64,
    /// Within the precision the TCP was on the waist axis and the tool vertical: both were set
    /// exactly, and the pose is a reduction solution.
    pub reduced: bool,
    /// The precision the frame was held to: TCP (mm) and rotation elements ([`FRAME_PRECISION`]).
    pub position_precision_mm: f64,
    pub rotation_precision: f64,
}

/// The precision (mm) to which the TCP `p` of a frame is taken, at a relative `precision`.
pub fn position_precision_mm(p: DVec3, precision: f64) -> f64 {
    precision * p.length().max(FRAME_LENGTH_FLOOR_MM)
}

/// Checks a frame and returns the nearest frame the RM-501 can take (the task's `FRAMEINVALID`
/// check, done on angles and relative sizes). Steps:
/// 1. every element finite; the rotation part orthonormal and right-handed within
///    [`ORTHONORMAL_TOL`], replaced by the nearest rotation (polar decomposition);
/// 2. the arm plane: the direction ψ (mod 180°) that best fits the lines of p⁰ and a⁰, each weighted
///    by how well it is known (|p⁰|/σ_p, |a⁰|/σ_R)² — so a TCP within its precision of the waist axis
///    takes ψ from a⁰, and a tool within its precision of vertical takes it from p⁰;
/// 3. p⁰ is projected onto that line and the tool tilted (the smallest rotation) until a⁰ lies on it;
///    when both p⁰ and a⁰ are within their precision of 0, both are set to exactly 0 (reduction);
/// 4. the frame is accepted when these changes are within the precision:
///    (Δp/σ_p)² + (tilt/σ_R)² ≤ 1.
///
/// # Errors
/// [`FrameInvalid`] with the reason and the figures.
pub fn project_frame(
    base_from_tool: &DAffine3,
    precision: f64,
) -> Result<(DAffine3, FrameProjection), FrameInvalid> {
    let m = base_from_tool.matrix3;
    let p = base_from_tool.translation;
    if !(m.is_finite() && p.is_finite()) {
        return Err(FrameInvalid::NotFinite);
    }
    let deviation = orthonormality_deviation(&m);
    if deviation.is_nan() || deviation > ORTHONORMAL_TOL {
        return Err(FrameInvalid::NotOrthonormal { deviation });
    }
    let mut r = m;
    // Orthonormal to rounding (every frame from `forward`): nothing to do.
    if deviation > 8.0 * f64::EPSILON {
        // Newton's iteration for the polar factor, R ← (R + R⁻ᵀ)/2: quadratic, so from 10⁻⁵ two
        // steps reach rounding; four are a safe fixed count.
        for _ in 0..4 {
            r = (r + r.inverse().transpose()) * 0.5;
        }
    }
    let sigma_p = position_precision_mm(p, precision);
    let sigma_r = precision;
    let a = r.z_axis;
    let (p0, a0) = (DVec2::new(p.x, p.y), DVec2::new(a.x, a.y));
    let (p0_len, a0_len) = (p0.length(), a0.length());
    let degeneracy_residual_mm = degeneracy_residual_mm(base_from_tool);
    let degeneracy_angle_rad = if p0_len > 0.0 && a0_len > 0.0 {
        (p0.perp_dot(a0).abs() / (p0_len * a0_len)).min(1.0).asin()
    } else {
        0.0
    };
    let reduced = p0_len <= sigma_p && a0_len <= sigma_r;
    let (p_new, a_new) = if reduced {
        (
            DVec3::new(0.0, 0.0, p.z),
            DVec3::new(0.0, 0.0, a.z.signum()),
        )
    } else {
        // Doubled angles: a line at ψ (mod π) is the vector at 2ψ; the weighted sum's angle is the
        // least-squares fit of Σ w·sin²(ψ − ψ_i).
        let doubled = |v: DVec2, sigma: f64| {
            DVec2::new(v.x * v.x - v.y * v.y, 2.0 * v.x * v.y) / (sigma * sigma)
        };
        let sum = doubled(p0, sigma_p) + doubled(a0, sigma_r);
        let psi = if sum == DVec2::ZERO {
            p0.y.atan2(p0.x)
        } else {
            0.5 * sum.y.atan2(sum.x)
        };
        let u = DVec2::new(psi.cos(), psi.sin());
        let p0_new = u * p0.dot(u);
        let a0_new = u * a0.dot(u);
        // a tilted into the plane of u and z. Exactly perpendicular and horizontal, a has no
        // part in that plane: the nearest such a is 90° away (rejected below).
        let a_new = DVec3::new(a0_new.x, a0_new.y, a.z);
        let len = a_new.length();
        let a_new = if len > 0.0 { a_new / len } else { DVec3::Z };
        (DVec3::new(p0_new.x, p0_new.y, p.z), a_new)
    };
    // The smallest rotation taking a to a_new, built from the axis and the angle: glam's
    // `from_rotation_arc` returns the identity below ~3·10⁻⁸ rad, which would drop small tilts.
    let axis = a.cross(a_new);
    let tilt_rad = axis.length().atan2(a.dot(a_new)); // not acos: exact for small angles
    // A tilt at the level of f64 rounding (every frame from `forward`) changes nothing: skip it.
    let r_new = if tilt_rad > 4.0 * f64::EPSILON {
        DMat3::from_axis_angle(axis.normalize(), tilt_rad) * r
    } else {
        r
    };
    let position_change_mm = (p_new - p).length();
    let miss = (position_change_mm / sigma_p).powi(2) + (tilt_rad / sigma_r).powi(2);
    if !(reduced || miss <= 1.0) {
        return Err(FrameInvalid::Degenerate {
            residual_mm: degeneracy_residual_mm,
            angle_rad: degeneracy_angle_rad,
            position_change_mm,
            rotation_change_rad: tilt_rad,
            position_precision_mm: sigma_p,
            rotation_precision: sigma_r,
        });
    }
    let rotation_change = max_abs_difference(&r_new, &m);
    let projection = FrameProjection {
        orthonormality_deviation: deviation,
        degeneracy_residual_mm,
        degeneracy_angle_rad,
        position_change_mm,
        rotation_change,
        reach_gap_mm: 0.0,
        reduced,
        position_precision_mm: sigma_p,
        rotation_precision: sigma_r,
    };
    Ok((
        DAffine3 {
            matrix3: r_new,
            translation: p_new,
        },
        projection,
    ))
}

/// Largest |RᵀR − I| element or |det R − 1|.
fn orthonormality_deviation(m: &DMat3) -> f64 {
    max_abs_difference(&(m.transpose() * *m), &DMat3::IDENTITY).max((m.determinant() - 1.0).abs())
}

/// Largest |element| of `a − b` (how far two rotation parts are apart, element by element).
pub fn max_abs_difference(a: &DMat3, b: &DMat3) -> f64 {
    (*a - *b)
        .to_cols_array()
        .iter()
        .fold(0.0_f64, |acc, v| acc.max(v.abs()))
}

/// `Ok` when the frame is a pose of a 5-axis arm within [`FRAME_PRECISION`] (see [`project_frame`]).
///
/// # Errors
/// [`FrameInvalid`] with the reason.
pub fn validate_frame(base_from_tool: &DAffine3) -> Result<(), FrameInvalid> {
    project_frame(base_from_tool, FRAME_PRECISION).map(|_| ())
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
    let shoulder = waist
        * DAffine3::from_translation(DVec3::new(0.0, 0.0, geometry.base_to_shoulder_mm))
        * pitch(t2);
    let elbow = shoulder * along_x(geometry.upper_arm_mm) * pitch(t3);
    let wrist = elbow * along_x(geometry.forearm_mm) * pitch(t4);
    let rolled_axes = DAffine3::from_rotation_x(t5) * DAffine3::from_mat3(WRIST_FROM_TOOL_AXES);
    let flange = wrist * along_x(geometry.wrist_to_flange_mm) * rolled_axes;
    let tool = wrist * along_x(geometry.tool_mm) * rolled_axes;
    LinkFrames {
        waist,
        shoulder,
        elbow,
        wrist,
        flange,
        tool,
    }
}

/// Forward kinematics (*Vorwärtsrechnung*): joints → pose `base_from_tool` in closed form
/// (docs/ROBOT.md §2).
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
    let Geometry {
        base_to_shoulder_mm: d1,
        upper_arm_mm: a2,
        forearm_mm: a3,
        tool_mm: d5,
        ..
    } = *geometry;
    let r = a2 * t2.cos() + a3 * (t2 + t3).cos() + d5 * cp;
    let z = d1 + a2 * t2.sin() + a3 * (t2 + t3).sin() + d5 * sp;
    let a = DVec3::new(c1 * cp, s1 * cp, sp);
    let n = DVec3::new(-c1 * sp * c5 + s1 * s5, -s1 * sp * c5 - c1 * s5, cp * c5);
    let o = DVec3::new(c1 * sp * s5 + s1 * c5, s1 * sp * s5 - c1 * c5, -cp * s5);
    DAffine3 {
        matrix3: DMat3::from_cols(n, o, a),
        translation: DVec3::new(c1 * r, s1 * r, z),
    }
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

    /// [`inverse`] with this robot's geometry and limits, for a frame given from outside (taken
    /// to [`FRAME_PRECISION`]).
    ///
    /// # Errors
    /// [`FrameInvalid`] as [`inverse`].
    pub fn inverse(
        &self,
        base_from_tool: &DAffine3,
        current: Option<&Joints>,
    ) -> Result<IkResult, FrameInvalid> {
        inverse(&self.geometry, &self.limits, base_from_tool, current)
    }

    /// [`inverse_with_precision`] at [`COMPUTED_FRAME_PRECISION`]: for frames this crate computed.
    ///
    /// # Errors
    /// [`FrameInvalid`] as [`inverse`].
    pub fn inverse_computed(
        &self,
        base_from_tool: &DAffine3,
        current: Option<&Joints>,
    ) -> Result<IkResult, FrameInvalid> {
        inverse_with_precision(
            &self.geometry,
            &self.limits,
            base_from_tool,
            current,
            COMPUTED_FRAME_PRECISION,
        )
    }
}

named_enum! {
    /// Which of the two waist angles a solution uses.
    pub enum WaistBranch {
        /// θ1 = atan2(p_y, p_x) (or from a⁰ / the current θ1 when p⁰ ≈ 0): the arm faces the TCP.
        Front = "front",
        /// θ1 + 180°: the arm leans back over the waist axis.
        Back = "back",
    }
}

named_enum! {
    /// The sign of the elbow angle.
    pub enum Elbow {
        /// θ3 ≤ 0: the only elbow the RM-501 can reach.
        Down = "down",
        /// θ3 > 0: geometrically valid, outside the RM-501's elbow range.
        Up = "up",
    }
}

/// One geometric IK solution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IkSolution {
    pub joints: Joints,
    pub branch: WaistBranch,
    pub elbow: Elbow,
    /// `None` when every joint is within its range, else the first violation.
    pub violation: Option<JointOutOfLimit>,
    /// Out of range by a rounding amount and moved onto the bound (see [`SETTLE_BAND_DEG`]).
    pub settled: bool,
    /// For a settled solution, how far its pose is from the solved frame: TCP (mm) and largest
    /// rotation element (within the frame's precision); 0 otherwise (exact up to rounding).
    pub miss_position_mm: f64,
    pub miss_rotation: f64,
}

impl IkSolution {
    /// The one ranking of solutions (IK order, the reason of a `none`, an XYZ jog's choice within
    /// its branch): in range first, then the reachable elbow (θ3 ≤ 0; the up elbow is never in
    /// range, and its violation would name the wrong joint), then nearest to `reference`.
    pub fn rank(&self, other: &IkSolution, reference: &Joints) -> std::cmp::Ordering {
        self.violation
            .is_some()
            .cmp(&other.violation.is_some())
            .then((self.elbow == Elbow::Up).cmp(&(other.elbow == Elbow::Up)))
            .then(
                self.joints
                    .distance_sq(reference)
                    .total_cmp(&other.joints.distance_sq(reference)),
            )
    }

    /// Every joint within its range.
    pub fn within_limits(&self) -> bool {
        self.violation.is_none()
    }
}

named_enum! {
    /// The solution kinds of the task's `T_RW_LOESUNGSTYP`, counting in-limit solutions.
    pub enum IkKind {
        /// `KEINE_LOESUNG`.
        None = "none",
        /// `EINE_LOESUNG`.
        One = "one",
        /// `ZWEI_LOESUNGEN` (one per waist branch).
        Two = "two",
        /// `REDUKTIONSLOESUNG`: TCP on the waist axis with the tool vertical; θ1 is free and kept.
        Reduction = "reduction",
    }
}

named_enum! {
    /// [`IkKind`] as the task's Ada type spells it (`REDUKTIONSLUESUNG` is the task's spelling of
    /// REDUKTIONSLÖSUNG, i.e. REDUKTIONSLOESUNG).
    pub enum IkKindTask {
        KeineLoesung = "KEINE_LOESUNG",
        EineLoesung = "EINE_LOESUNG",
        ZweiLoesungen = "ZWEI_LOESUNGEN",
        Reduktionsloesung = "REDUKTIONSLUESUNG",
    }
}

impl IkKind {
    /// The task's name of this kind.
    pub fn task(self) -> IkKindTask {
        match self {
            Self::None => IkKindTask::KeineLoesung,
            Self::One => IkKindTask::EineLoesung,
            Self::Two => IkKindTask::ZweiLoesungen,
            Self::Reduction => IkKindTask::Reduktionsloesung,
        }
    }
}

/// Why a pose has no in-limit solution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum NoSolution {
    /// The wrist point is out of the arm's reach (|c3| > 1).
    Unreachable {
        wrist_distance_mm: f64,
        min_reach_mm: f64,
        max_reach_mm: f64,
    },
    /// Geometric solutions exist but each violates a joint limit; this is the one the nearest
    /// solution with the reachable elbow (θ3 ≤ 0) violates.
    JointOutOfLimit(JointOutOfLimit),
}

impl fmt::Display for NoSolution {
    /// The English sentence of the catalogue (`crate::refusal::no_solution_sentence`).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&crate::refusal::no_solution_sentence(
            self,
            crate::refusal::Lang::En,
        ))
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
    if mm.abs() >= 1e-4 || mm == 0.0 {
        format!("{mm:.4}")
    } else {
        format!("{mm:.1e}")
    }
}

/// The result of the Rückwärtsrechnung for a valid frame (the task's `T_RW_LOESUNG`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct IkResult {
    pub kind: IkKind,
    /// All geometric solutions: in-limit first, then the reachable elbow (θ3 ≤ 0) before the
    /// other, then nearest to the current joints.
    pub solutions: Vec<IkSolution>,
    /// Set when `kind` is [`IkKind::None`]: the reach, or the limit that the nearest solution with
    /// the reachable elbow violates.
    pub reason: Option<NoSolution>,
    /// How far the input frame was from the frame that was solved (see [`project_frame`]).
    pub projection: FrameProjection,
}

impl IkResult {
    /// The best in-limit solution (nearest to the current joints), if any.
    pub fn best(&self) -> Option<&IkSolution> {
        self.solutions.first().filter(|s| s.within_limits())
    }
}

/// θ5 + k·360° nearest the current roll (a move must not spin the wrist a full turn); on a tie,
/// exactly 180° away, the representative within the J5 range. The result may lie outside the J5
/// range: a move then needs a full wrist turn and is refused (naming J5).
pub fn nearest_roll(t5: f64, current_rad: f64, limits: &JointLimits) -> f64 {
    // Unchanged when already within half a turn (no rounding of the common case).
    let near = if (t5 - current_rad).abs() <= std::f64::consts::PI {
        t5
    } else {
        nearest_turn(t5, current_rad)
    };
    let other = if near > current_rad {
        near - 2.0 * std::f64::consts::PI
    } else {
        near + 2.0 * std::f64::consts::PI
    };
    let tie = ((near - current_rad).abs() - std::f64::consts::PI).abs() <= 1e-9;
    if tie && !in_range(limits, 4, near) && in_range(limits, 4, other) {
        other
    } else {
        near
    }
}

/// The representative of θ5 + k·360° within the J5 range (the one nearest `reference` if several
/// are): what the Rückwärtsrechnung reports, so that its kind never depends on the current roll.
/// Without one in range, the principal value (and the solution is out of range).
fn roll_in_range(t5: f64, reference_rad: f64, limits: &JointLimits) -> f64 {
    let tau = 2.0 * std::f64::consts::PI;
    let t5 = wrap_pi(t5);
    [t5, t5 - tau, t5 + tau]
        .into_iter()
        .filter(|&v| in_range(limits, 4, v))
        .min_by(|x, y| {
            (x - reference_rad)
                .abs()
                .total_cmp(&(y - reference_rad).abs())
        })
        .unwrap_or(t5)
}

fn in_range(limits: &JointLimits, index: usize, value_rad: f64) -> bool {
    let slack = LIMIT_SLACK_DEG.to_radians();
    value_rad >= limits.min_rad[index] - slack && value_rad <= limits.max_rad[index] + slack
}

/// The arm plane of one waist branch: the wrist point (r_w, z_w) relative to the shoulder, its
/// direction γ, and the tool elevation φ.
#[derive(Debug, Clone, Copy)]
struct ArmPlane {
    r_w: f64,
    z_w: f64,
    gamma: f64,
    phi: f64,
}

/// Moves a geometric solution that is out of range by a rounding amount onto its bounds, and keeps
/// it if it still reproduces `frame` within the frame's precision. θ3 and θ2 are clamped in turn,
/// each time re-solving the other so the wrist point stays (θ2 from the wrist direction for a
/// clamped θ3; θ3 from the elbow position for a clamped θ2); θ4 = φ − θ2 − θ3 keeps the pitch.
/// This is what makes a pose *on* a bound with a straight elbow solvable: there, 10⁻¹⁶ of rounding
/// in c3 is ~10⁻⁶° in θ2, θ3 and θ4, yet the whole family of such joint vectors gives the same pose
/// to 10⁻¹³ mm.
fn settle(
    rad: [f64; JOINT_COUNT],
    plane: &ArmPlane,
    geometry: &Geometry,
    limits: &JointLimits,
    frame: &DAffine3,
    precision: (f64, f64),
) -> Option<(Joints, (f64, f64))> {
    let clamp = |i: usize, v: f64| v.clamp(limits.min_rad[i], limits.max_rad[i]);
    let out = |i: usize, v: f64| v < limits.min_rad[i] || v > limits.max_rad[i];
    let (a2, a3) = (geometry.upper_arm_mm, geometry.forearm_mm);
    let [t1, mut t2, mut t3, _, t5] = rad;
    for _ in 0..3 {
        if out(2, t3) {
            // θ3 on its bound, θ2 from the wrist direction.
            t3 = clamp(2, t3);
            t2 = wrap_pi(plane.gamma - (a3 * t3.sin()).atan2(a2 + a3 * t3.cos()));
        }
        if out(1, t2) {
            // θ2 on its bound, θ3 from the elbow to the wrist point.
            t2 = clamp(1, t2);
            let (er, ez) = (a2 * t2.cos(), a2 * t2.sin());
            t3 = wrap_pi((plane.z_w - ez).atan2(plane.r_w - er) - t2);
        }
        let t4 = wrap_pi(plane.phi - t2 - t3);
        if out(3, t4) {
            // θ4 on its bound with the pitch φ kept: the forearm points at φ − θ4, so the elbow is
            // the wrist point less the forearm, and θ2, θ3 follow from it.
            let forearm = wrap_pi(plane.phi - clamp(3, t4));
            let (er, ez) = (
                plane.r_w - a3 * forearm.cos(),
                plane.z_w - a3 * forearm.sin(),
            );
            t2 = ez.atan2(er);
            t3 = wrap_pi(forearm - t2);
        }
    }
    // θ4 last, from the final θ2 and θ3, so the pitch is kept unless θ4 itself must move.
    let (t2, t3) = (clamp(1, t2), clamp(2, t3));
    let t4 = clamp(3, wrap_pi(plane.phi - t2 - t3));
    let joints = Joints {
        rad: [clamp(0, t1), t2, t3, t4, clamp(4, t5)],
    };
    let (sigma_p, sigma_r) = precision;
    let fits = |j: &Joints| {
        let miss = pose_miss(geometry, j, frame);
        (miss.0 <= sigma_p && miss.1 <= sigma_r).then_some((*j, miss))
    };
    if let Some(found) = fits(&joints) {
        return Some(found);
    }
    // Several joints on bounds at once (e.g. θ3 = −90° and θ1 = −150° of a 7-digit frame): a few
    // steps of bound-constrained Gauss–Newton on the pose error, weighted by the precision.
    fits(&polish(joints, geometry, limits, frame, precision))
}

/// How far the pose of `joints` is from `frame`: TCP distance (mm) and largest rotation element.
pub fn pose_miss(geometry: &Geometry, joints: &Joints, frame: &DAffine3) -> (f64, f64) {
    let fk = forward(geometry, joints);
    (
        (fk.translation - frame.translation).length(),
        max_abs_difference(&fk.matrix3, &frame.matrix3),
    )
}

/// Bound-constrained Gauss–Newton (damped, projected onto the joint box) on the pose error of
/// `start` against `frame`, in units of the precision. Four steps at most; used only for solutions
/// that are out of range by a rounding amount on several bounds.
fn polish(
    start: Joints,
    geometry: &Geometry,
    limits: &JointLimits,
    frame: &DAffine3,
    precision: (f64, f64),
) -> Joints {
    let (sigma_p, sigma_r) = precision;
    let error = |j: &Joints| -> [f64; 6] {
        let fk = forward(geometry, j);
        let dp = (fk.translation - frame.translation) / sigma_p;
        let m = (fk.matrix3, frame.matrix3);
        // Small rotation taking the target's axes to the reached ones.
        let dr = (m.1.x_axis.cross(m.0.x_axis)
            + m.1.y_axis.cross(m.0.y_axis)
            + m.1.z_axis.cross(m.0.z_axis))
            * (0.5 / sigma_r);
        [dp.x, dp.y, dp.z, dr.x, dr.y, dr.z]
    };
    let norm2 = |e: &[f64; 6]| e.iter().map(|v| v * v).sum::<f64>();
    let mut q = start.rad;
    let mut e = error(&Joints { rad: q });
    for _ in 0..4 {
        let step = 1e-7;
        let mut jac = [[0.0; JOINT_COUNT]; 6];
        for k in 0..JOINT_COUNT {
            let mut probe = q;
            probe[k] += step;
            let ek = error(&Joints { rad: probe });
            for r in 0..6 {
                jac[r][k] = (ek[r] - e[r]) / step;
            }
        }
        // (JᵀJ + λ·diag) Δ = −Jᵀe by Gaussian elimination, with the joints that sit on a bound
        // and would be pushed out of it held (an active set, two passes).
        let mut held = [false; JOINT_COUNT];
        let mut delta = [0.0; JOINT_COUNT];
        for _pass in 0..2 {
            delta = solve_normal(&jac, &e, &held);
            let mut changed = false;
            for i in 0..JOINT_COUNT {
                let at_min = q[i] <= limits.min_rad[i] && delta[i] < 0.0;
                let at_max = q[i] >= limits.max_rad[i] && delta[i] > 0.0;
                if !held[i] && (at_min || at_max) {
                    held[i] = true;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        let next: [f64; JOINT_COUNT] =
            std::array::from_fn(|i| (q[i] + delta[i]).clamp(limits.min_rad[i], limits.max_rad[i]));
        if !next.iter().all(|v| v.is_finite()) {
            break;
        }
        let e_next = error(&Joints { rad: next });
        if norm2(&e_next) >= norm2(&e) {
            break;
        }
        (q, e) = (next, e_next);
    }
    Joints { rad: q }
}

/// Solves (JᵀJ + λ)Δ = −Jᵀe for the joints not `held` (Δ = 0 for those), by Gaussian elimination.
fn solve_normal(
    jac: &[[f64; JOINT_COUNT]; 6],
    e: &[f64; 6],
    held: &[bool; JOINT_COUNT],
) -> [f64; JOINT_COUNT] {
    let mut a = [[0.0; JOINT_COUNT + 1]; JOINT_COUNT];
    for i in 0..JOINT_COUNT {
        if held[i] {
            a[i][i] = 1.0;
            continue;
        }
        for k in 0..JOINT_COUNT {
            if !held[k] {
                a[i][k] = (0..6).map(|r| jac[r][i] * jac[r][k]).sum();
            }
        }
        a[i][i] = a[i][i] * (1.0 + 1e-9) + 1e-12;
        a[i][JOINT_COUNT] = -(0..6).map(|r| jac[r][i] * e[r]).sum::<f64>();
    }
    for col in 0..JOINT_COUNT {
        let pivot = (col..JOINT_COUNT)
            .max_by(|&x, &y| a[x][col].abs().total_cmp(&a[y][col].abs()))
            .unwrap_or(col);
        a.swap(col, pivot);
        if a[col][col].abs() < 1e-300 {
            return [0.0; JOINT_COUNT];
        }
        let pivot_row = a[col];
        for (row, values) in a.iter_mut().enumerate() {
            if row != col {
                let f = values[col] / pivot_row[col];
                for (x, p) in values[col..].iter_mut().zip(&pivot_row[col..]) {
                    *x -= f * p;
                }
            }
        }
    }
    std::array::from_fn(|i| a[i][JOINT_COUNT] / a[i][i])
}

/// Inverse kinematics (*Rückwärtsrechnung*) of a pose `base_from_tool` (docs/ROBOT.md §4), for a
/// frame given from outside: [`inverse_with_precision`] at [`FRAME_PRECISION`].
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
/// [`FrameInvalid`] when the frame is not finite, not orthonormal, or violates the 5-axis condition
/// by more than its precision.
pub fn inverse(
    geometry: &Geometry,
    limits: &JointLimits,
    base_from_tool: &DAffine3,
    current: Option<&Joints>,
) -> Result<IkResult, FrameInvalid> {
    inverse_with_precision(geometry, limits, base_from_tool, current, FRAME_PRECISION)
}

/// Inverse kinematics of a frame known to a relative `precision` ([`FRAME_PRECISION`] for
/// frames from outside, [`COMPUTED_FRAME_PRECISION`] for the crate's own).
///
/// The frame is first checked and replaced by the nearest frame the arm can take
/// ([`project_frame`]; the figures are in [`IkResult::projection`]). A wrist point beyond the reach
/// by less than the TCP's precision is taken stretched. Solutions out of range by a rounding
/// amount are settled onto the bound ([`SETTLE_BAND_DEG`]). θ5 is the representative within the J5
/// range, so the kind does not depend on `current`; a move picks θ5 nearest its roll itself
/// ([`nearest_roll`]).
///
/// `current` keeps θ1 in the reduction case, picks among θ5 representatives that are all in range
/// (at ±180°), and orders the solutions (nearest first). Without it θ1 = 0 for a reduction.
///
/// # Errors
/// [`FrameInvalid`] when the frame is not finite, not orthonormal, or violates the 5-axis condition
/// by more than its precision.
pub fn inverse_with_precision(
    geometry: &Geometry,
    limits: &JointLimits,
    base_from_tool: &DAffine3,
    current: Option<&Joints>,
    precision: f64,
) -> Result<IkResult, FrameInvalid> {
    let (frame, mut projection) = project_frame(base_from_tool, precision)?;
    let m = frame.matrix3;
    let (n, o, a, p) = (m.x_axis, m.y_axis, m.z_axis, frame.translation);
    // Plain √(x² + y²): `hypot`'s overflow care costs more than the rest of a term here, and a
    // validated frame is finite (an overflow to ∞ just reads as unreachable).
    let norm = |x: f64, y: f64| (x * x + y * y).sqrt();
    let p0_len = norm(p.x, p.y);
    let a0_len = norm(a.x, a.y);
    // After the projection p⁰ ∥ a⁰ exactly, and both are exactly 0 when the pose is a reduction
    // within the frame's precision: the direction of any non-zero one is the arm plane.
    let reduction = projection.reduced;
    let front_t1 = if reduction {
        current.map_or(0.0, |c| c.rad[0])
    } else if p0_len > 0.0 {
        p.y.atan2(p.x)
    } else if a0_len > 0.0 {
        a.y.atan2(a.x)
    } else {
        current.map_or(0.0, |c| c.rad[0])
    };
    let Geometry {
        base_to_shoulder_mm: d1,
        upper_arm_mm: a2,
        forearm_mm: a3,
        tool_mm: d5,
        ..
    } = *geometry;

    // Both waist branches share the wrist height z_w, |r_w|, c3 and the elbow offset β; the back
    // branch mirrors the front one (θ1 + π, φ → π − φ, r_w → −r_w, θ5 + π), so the trigonometry is
    // done once: this IK is a few hundred nanoseconds.
    let front_t1 = wrap_pi(front_t1);
    let (s1, c1) = front_t1.sin_cos();
    let radial = c1 * a.x + s1 * a.y; // cos φ on the front branch
    let phi_front = a.z.atan2(radial);
    // a = (c1·cφ, s1·cφ, sφ); normalising absorbs rounding of a unit vector.
    let len = norm(a.z, radial);
    let (sp, cp) = if len > 0.0 {
        (a.z / len, radial / len)
    } else {
        phi_front.sin_cos()
    };
    let r_w_front = c1 * p.x + s1 * p.y - d5 * cp;
    let z_w = p.z - d1 - d5 * sp;
    let wrist_distance_mm = norm(r_w_front, z_w);
    let c3 = (r_w_front * r_w_front + z_w * z_w - a2 * a2 - a3 * a3) / (2.0 * a2 * a3);
    let (min_reach_mm, max_reach_mm) = ((a2 - a3).abs(), a2 + a3);
    let (reach_gap, _) = reach_gap_mm(wrist_distance_mm, min_reach_mm, max_reach_mm);
    let precision = (
        projection.position_precision_mm,
        projection.rotation_precision,
    );
    let mut solutions = Vec::with_capacity(4);
    if c3.abs() <= 1.0 + C3_CLAMP_TOL || reach_gap <= precision.0 {
        if c3.abs() > 1.0 {
            projection.reach_gap_mm = reach_gap;
        }
        let c3 = c3.clamp(-1.0, 1.0);
        let t3_mag = c3.acos();
        let s3_mag = (1.0 - c3 * c3).max(0.0).sqrt();
        // β = atan2(a3·sin θ3, a2 + a3·cos θ3) for θ3 = +t3_mag; the down elbow has −β.
        let beta_up = (a3 * s3_mag).atan2(a2 + a3 * c3);
        let t5_front = (s1 * n.x - c1 * n.y).atan2(s1 * o.x - c1 * o.y);
        let roll_reference = current.map_or(0.0, |c| c.rad[4]);
        for branch in [WaistBranch::Front, WaistBranch::Back] {
            let (t1, phi, r_w, t5) = match branch {
                WaistBranch::Front => (front_t1, phi_front, r_w_front, t5_front),
                WaistBranch::Back => (
                    wrap_pi(front_t1 + std::f64::consts::PI),
                    wrap_pi(std::f64::consts::PI - phi_front),
                    -r_w_front,
                    wrap_pi(t5_front + std::f64::consts::PI),
                ),
            };
            let t5 = roll_in_range(t5, roll_reference, limits);
            let plane = ArmPlane {
                r_w,
                z_w,
                gamma: z_w.atan2(r_w),
                phi,
            };
            let elbows: &[(Elbow, f64, f64)] = if t3_mag == 0.0 {
                &[(Elbow::Down, 0.0, 0.0)]
            } else {
                &[
                    (Elbow::Down, -t3_mag, -beta_up),
                    (Elbow::Up, t3_mag, beta_up),
                ]
            };
            let first = solutions.len();
            for &(elbow, t3, beta) in elbows {
                let t2 = wrap_pi(plane.gamma - beta);
                let t4 = wrap_pi(phi - t2 - t3);
                let joints = Joints {
                    rad: [t1, t2, t3, t4, t5],
                };
                let violation = limits.violation(&joints);
                let mut solution = IkSolution {
                    joints,
                    branch,
                    elbow,
                    violation,
                    settled: false,
                    miss_position_mm: 0.0,
                    miss_rotation: 0.0,
                };
                if violation.is_some_and(|v| v.excess_deg() <= SETTLE_BAND_DEG)
                    && let Some((settled, miss)) =
                        settle(joints.rad, &plane, geometry, limits, &frame, precision)
                {
                    solution = IkSolution {
                        joints: settled,
                        branch,
                        elbow: Elbow::Down, // θ3 is now within J3's range, θ3 ≤ 0
                        violation: None,
                        settled: true,
                        miss_position_mm: miss.0,
                        miss_rotation: miss.1,
                    };
                }
                solutions.push(solution);
            }
            // One in-range solution per branch (the elbow bends one way only): when the down elbow
            // is in range and the up elbow settles onto the same pose (a straight arm: |c3| ≈ 1 and
            // the two elbows coincide up to rounding), the up elbow is a duplicate and is dropped.
            if solutions.len() == first + 2
                && solutions[first].within_limits()
                && solutions[first + 1].settled
            {
                solutions.truncate(first + 1);
            }
        }
    }

    let reference = current.copied().unwrap_or(Joints::ZERO);
    crate::sorting::sort_small_by(&mut solutions, |x, y| x.rank(y, &reference));
    let in_limits = solutions.iter().filter(|s| s.within_limits()).count();
    let (kind, reason) = match (in_limits, solutions.first()) {
        (0, None) => (
            IkKind::None,
            Some(NoSolution::Unreachable {
                wrist_distance_mm,
                min_reach_mm,
                max_reach_mm,
            }),
        ),
        (0, Some(nearest)) => (
            IkKind::None,
            nearest.violation.map(NoSolution::JointOutOfLimit),
        ),
        _ if reduction => (IkKind::Reduction, None),
        (1, _) => (IkKind::One, None),
        _ => (IkKind::Two, None),
    };
    Ok(IkResult {
        kind,
        solutions,
        reason,
        projection,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn link_frames_agree_with_closed_form() {
        let g = Geometry::default();
        for deg in [
            [0.0; 5],
            [30.0, 60.0, -60.0, -60.0, 15.0],
            [-120.0, 95.0, -85.0, 80.0, -170.0],
        ] {
            let j = Joints::from_deg(deg).unwrap();
            let chain = link_frames(&g, &j).tool;
            let closed = forward(&g, &j);
            assert!(
                chain.abs_diff_eq(closed, 1e-9),
                "{deg:?}: {chain:?} vs {closed:?}"
            );
        }
    }
}
