//! The Δ correction of an XYZ jog (the task's *Orientierungsanpassung*, docs/ROBOT.md §5).
//!
//! A 5-axis RM-501 can only take poses with a⁰ ∥ p⁰ (a⁰, p⁰: the projections of the approach
//! vector and of the TCP onto z = 0). After moving the TCP to `p_new` the old orientation RS
//! generally breaks that, so the target orientation is turned about base z:
//! RS' = Rz(Δ)·RS with Δ = α − α', α = atan2(p_y,new, p_x,new), α' = atan2(a_y, a_x).
//! Only six elements of S change (n_x, n_y, o_x, o_y, a_x, a_y); the z row stays.
//!
//! Three traps of the literal formula are handled and reported as a [`CorrectionCase`]:
//! tool vertical (α' undefined: no correction needed), target on the waist axis (α undefined),
//! and a tool pointing back towards the axis (literal Δ near ±180°: Δ is taken modulo π).

use crate::kinematics::{
    A0_ZERO_TOL, IkResult, IkSolution, Joints, P0_ZERO_TOL_MM, Robot, degeneracy_residual_mm,
    forward, frame_rows, nearest_roll,
};
use crate::math::{degrees, wrap_pi};
use crate::refusal::{Quantity, Refusal};
use glam::{DAffine3, DMat3, DVec2, DVec3};
use serde::Serialize;
use std::f64::consts::FRAC_PI_2;

/// A literal Δ within this many radians of −90° counts as +90° (the tie of a start on the axis).
pub const TIE_TOL_RAD: f64 = 1e-9;

/// The six (row, column) elements of the 3×4 frame that the correction changes (0-based):
/// n_x, o_x, a_x, n_y, o_y, a_y.
pub const CHANGED_ELEMENTS: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 0), (1, 1), (1, 2)];

named_enum! {
    /// A base-frame (BKS) axis to jog along.
    pub enum Axis {
        X = "x",
        Y = "y",
        Z = "z",
    }
}

impl Axis {
    /// The unit vector of the axis in the base frame.
    pub fn unit(self) -> DVec3 {
        match self {
            Self::X => DVec3::X,
            Self::Y => DVec3::Y,
            Self::Z => DVec3::Z,
        }
    }
}

named_enum! {
    /// Which rule decided Δ (precedence: tool vertical, on axis, antiparallel, normal).
    pub enum CorrectionCase {
        /// Δ = α − α' wrapped into (−90°, 90°]: the literal formula.
        Normal = "normal",
        /// The tool points back towards the waist axis: the literal Δ exceeds 90° in size, the
        /// applied Δ is taken modulo π (otherwise the wrist would flip by 180°).
        Antiparallel = "antiparallel",
        /// a⁰ ≈ 0: α' is undefined (ATAN2_ERROR); no correction is needed, Δ = 0, and θ5 absorbs
        /// the waist turn so the orientation stays exactly.
        ToolVertical = "tool_vertical",
        /// p⁰_new ≈ 0: α is undefined and the 5-axis condition holds trivially; Δ = 0, θ1 comes
        /// from a⁰.
        OnAxis = "on_axis",
    }
}

named_enum! {
    /// Which Δ a jog applies: the corrected one (default) or the task's literal formula, for
    /// comparing the two (`setCorrection`, `rm501 jog --correction=literal`).
    #[derive(Default)]
    pub enum CorrectionPolicy {
        /// The three traps handled ([`CorrectionCase`]): Δ in (−90°, 90°], 0 where α or α' is
        /// undefined.
        #[default]
        Corrected = "corrected",
        /// Δ = α − α' exactly as the task writes it, wrapped into (−180°, 180°]; an undefined α
        /// or α' is what a plain ATAN2(0, 0) gives, 0. The target Rz(Δ)·RS is solved by the
        /// ordinary IK, the in-range solution nearest the start on either waist branch: in the
        /// antiparallel case the wrist flips, with the tool vertical the roll turns by α.
        Literal = "literal",
    }
}

/// Every number of one Δ correction, for the UI and the CLI. Radians inside.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correction {
    /// p⁰ of the target: (p_x, p_y) after the jog, mm.
    pub p0_new_mm: DVec2,
    /// a⁰ before the correction: (a_x, a_y) of the start orientation.
    pub a0_uncorrected: DVec2,
    /// a⁰ after the correction: (a_x', a_y').
    pub a0_corrected: DVec2,
    /// α = atan2(p_y,new, p_x,new); `None` on the axis.
    pub alpha_rad: Option<f64>,
    /// α' = atan2(a_y, a_x); `None` with a vertical tool.
    pub alpha_prime_rad: Option<f64>,
    /// The task's literal Δ = α − α', wrapped into (−π, π]; `None` where α or α' is undefined.
    pub delta_literal_rad: Option<f64>,
    /// The Δ actually applied.
    pub delta_rad: f64,
    pub case: CorrectionCase,
    /// The policy that chose `delta_rad`.
    pub policy: CorrectionPolicy,
    /// The joints the jog started from (`None` for a correction of a bare frame).
    pub start_joints: Option<Joints>,
    /// S: the pose before the jog (result of the Vorwärtsrechnung).
    pub frame_from: DAffine3,
    /// [RS | p_new]: the orientation kept literally; usually not a pose of the RM-501.
    pub frame_uncorrected: DAffine3,
    /// S' = [Rz(Δ)·RS | p_new]: the input of the Rückwärtsrechnung.
    pub frame_target: DAffine3,
}

impl Correction {
    /// S(2,3)·S(1,4) − S(1,3)·S(2,4) of the uncorrected target, mm (≠ 0: not reachable as is).
    pub fn residual_uncorrected_mm(&self) -> f64 {
        degeneracy_residual_mm(&self.frame_uncorrected)
    }

    /// The same residual of the corrected target, mm (≈ 0).
    pub fn residual_target_mm(&self) -> f64 {
        degeneracy_residual_mm(&self.frame_target)
    }

    /// The report in degrees with the public (CLI/JS) names.
    pub fn report(&self) -> CorrectionReport {
        CorrectionReport {
            alpha_deg: self.alpha_rad.map(degrees),
            alpha_prime_deg: self.alpha_prime_rad.map(degrees),
            delta_literal_deg: self.delta_literal_rad.map(degrees),
            delta_deg: degrees(self.delta_rad),
            case: self.case,
            policy: self.policy,
            p0_new_mm: self.p0_new_mm.to_array(),
            a0_uncorrected: self.a0_uncorrected.to_array(),
            a0_corrected: self.a0_corrected.to_array(),
            frame_from: frame_rows(&self.frame_from),
            frame_uncorrected: frame_rows(&self.frame_uncorrected),
            frame_target: frame_rows(&self.frame_target),
            changed_elements: CHANGED_ELEMENTS.map(|(r, c)| [r, c]),
            residual_uncorrected_mm: self.residual_uncorrected_mm(),
            residual_target_mm: self.residual_target_mm(),
        }
    }
}

/// [`Correction`] at the edge: degrees, 3×4 frames as rows, public names.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct CorrectionReport {
    pub alpha_deg: Option<f64>,
    pub alpha_prime_deg: Option<f64>,
    pub delta_literal_deg: Option<f64>,
    pub delta_deg: f64,
    pub case: CorrectionCase,
    pub policy: CorrectionPolicy,
    pub p0_new_mm: [f64; 2],
    pub a0_uncorrected: [f64; 2],
    pub a0_corrected: [f64; 2],
    pub frame_from: [[f64; 4]; 3],
    pub frame_uncorrected: [[f64; 4]; 3],
    pub frame_target: [[f64; 4]; 3],
    /// (row, column), 0-based, of the six elements that Rz(Δ) changes.
    pub changed_elements: [[usize; 2]; 6],
    pub residual_uncorrected_mm: f64,
    pub residual_target_mm: f64,
}

/// The Δ correction for moving the TCP of `frame_from` to `tcp_new_mm` with the orientation kept.
///
/// ```
/// use rm501_teachbox::{correction::correct, kinematics::{forward, Geometry, Joints}};
/// let start = Joints::from_deg([0.0, 60.0, -60.0, -60.0, 15.0]).unwrap();
/// let s = forward(&Geometry::default(), &start);
/// let c = correct(&s, s.translation + glam::DVec3::new(0.0, 20.0, 0.0));
/// assert!((c.delta_rad.to_degrees() - 3.0327).abs() < 1e-4);
/// assert!(c.residual_target_mm().abs() < 1e-9);
/// ```
pub fn correct(frame_from: &DAffine3, tcp_new_mm: DVec3) -> Correction {
    correct_with(frame_from, tcp_new_mm, CorrectionPolicy::Corrected)
}

/// [`correct`] under a policy: with [`CorrectionPolicy::Literal`] the applied Δ is the task's
/// formula as written (the case is still named, so the trap is seen).
pub fn correct_with(
    frame_from: &DAffine3,
    tcp_new_mm: DVec3,
    policy: CorrectionPolicy,
) -> Correction {
    let a = frame_from.matrix3.z_axis;
    let a0_uncorrected = DVec2::new(a.x, a.y);
    let p0_new_mm = DVec2::new(tcp_new_mm.x, tcp_new_mm.y);
    let tool_vertical = a0_uncorrected.length() <= A0_ZERO_TOL;
    let on_axis = p0_new_mm.length() <= P0_ZERO_TOL_MM;
    // In (−180°, 180°]: ATAN2(−0, −x) is −180° in IEEE arithmetic, the task's angle is +180°.
    let alpha_rad = (!on_axis).then(|| wrap_pi(p0_new_mm.y.atan2(p0_new_mm.x)));
    let alpha_prime_rad =
        (!tool_vertical).then(|| wrap_pi(a0_uncorrected.y.atan2(a0_uncorrected.x)));
    let delta_literal_rad = alpha_rad
        .zip(alpha_prime_rad)
        .map(|(al, alp)| wrap_pi(al - alp));
    let (case, delta_rad) = match delta_literal_rad {
        _ if tool_vertical => (CorrectionCase::ToolVertical, 0.0),
        None => (CorrectionCase::OnAxis, 0.0),
        Some(d) if d > FRAC_PI_2 + TIE_TOL_RAD => {
            (CorrectionCase::Antiparallel, d - std::f64::consts::PI)
        }
        Some(d) if d <= -FRAC_PI_2 + TIE_TOL_RAD => {
            (CorrectionCase::Antiparallel, d + std::f64::consts::PI)
        }
        Some(d) => (CorrectionCase::Normal, d),
    };
    let (delta_rad, delta_literal_rad) = match policy {
        CorrectionPolicy::Corrected => (delta_rad, delta_literal_rad),
        // A plain ATAN2(0, 0) is 0: the literal program takes that for the undefined angle, so
        // its Δ is defined (and applied) in every case.
        CorrectionPolicy::Literal => {
            let literal = wrap_pi(alpha_rad.unwrap_or(0.0) - alpha_prime_rad.unwrap_or(0.0));
            (literal, Some(literal))
        }
    };
    let frame_uncorrected = DAffine3 {
        matrix3: frame_from.matrix3,
        translation: tcp_new_mm,
    };
    let frame_target = DAffine3 {
        matrix3: DMat3::from_rotation_z(delta_rad) * frame_from.matrix3,
        translation: tcp_new_mm,
    };
    let a_new = frame_target.matrix3.z_axis;
    Correction {
        p0_new_mm,
        a0_uncorrected,
        a0_corrected: DVec2::new(a_new.x, a_new.y),
        alpha_rad,
        alpha_prime_rad,
        delta_literal_rad,
        delta_rad,
        case,
        policy,
        start_joints: None,
        frame_from: *frame_from,
        frame_uncorrected,
        frame_target,
    }
}

/// A planned XYZ jog: the correction, the IK of its target, and the chosen joint target.
#[derive(Debug, Clone, PartialEq)]
pub struct XyzJog {
    pub correction: Correction,
    pub ik: IkResult,
    /// The same-waist-branch solution nearest the start, within the joint limits.
    pub target: Joints,
}

/// Plans an XYZ jog by `step_mm` along `axis` from `from`: Δ correction, IK, branch and limit checks.
///
/// The jog stays on the current waist branch: the solution whose θ1 is nearest θ1 + Δ. If that one
/// is outside the limits the jog is refused even when the other branch (180° round) would be in
/// range; the limit named is one that the reachable elbow (θ3 ≤ 0) of that branch violates. θ5 is
/// taken nearest the current roll (no full wrist turn across ±180°).
///
/// # Errors
/// [`Refusal::NotFinite`], [`Refusal::StartOutOfLimit`], [`Refusal::Unreachable`],
/// [`Refusal::JointOutOfLimit`], [`Refusal::OtherWaistBranchOnly`], [`Refusal::InvalidFrame`].
pub fn plan_xyz_jog(
    robot: &Robot,
    from: &Joints,
    axis: Axis,
    step_mm: f64,
) -> Result<XyzJog, Refusal> {
    plan_xyz_jog_with(robot, from, axis, step_mm, CorrectionPolicy::Corrected)
}

/// Plans a relative BKS move of the TCP by `displacement_mm` with the orientation kept as far as
/// a 5-axis arm can (the Δ correction): the XYZ jog for any direction, and the programs' `DW`.
/// A jog of `step` along an axis is exactly this with `axis.unit() · step`.
///
/// # Errors
/// As [`plan_xyz_jog`].
pub fn plan_tcp_move(
    robot: &Robot,
    from: &Joints,
    displacement_mm: DVec3,
) -> Result<XyzJog, Refusal> {
    plan_tcp_move_with(robot, from, displacement_mm, CorrectionPolicy::Corrected)
}

/// [`plan_xyz_jog`] under a correction policy.
///
/// # Errors
/// As [`plan_xyz_jog`].
pub fn plan_xyz_jog_with(
    robot: &Robot,
    from: &Joints,
    axis: Axis,
    step_mm: f64,
    policy: CorrectionPolicy,
) -> Result<XyzJog, Refusal> {
    if !step_mm.is_finite() {
        return Err(Refusal::NotFinite {
            what: Quantity::Step,
        });
    }
    plan_tcp_move_with(robot, from, axis.unit() * step_mm, policy)
}

/// [`plan_tcp_move`] under a correction policy. With [`CorrectionPolicy::Literal`] the target
/// is the in-range IK solution nearest the start on either waist branch ([`choose_nearest`]).
///
/// # Errors
/// As [`plan_xyz_jog`].
pub fn plan_tcp_move_with(
    robot: &Robot,
    from: &Joints,
    displacement_mm: DVec3,
    policy: CorrectionPolicy,
) -> Result<XyzJog, Refusal> {
    let correction = corrected_target(robot, from, displacement_mm, policy)?;
    let ik = robot.inverse_computed(&correction.frame_target, Some(from))?;
    let chosen = match policy {
        CorrectionPolicy::Corrected => {
            choose_on_branch(robot, &ik, from, from.get(0) + correction.delta_rad)?
        }
        CorrectionPolicy::Literal => choose_nearest(robot, &ik, from)?,
    };
    // A zero-length jog is a literal no-op (the IK of the start reproduces it only to rounding).
    // (The literal Δ of a zero jog is not 0 in the traps: the flip is what the literal formula does.)
    let still = policy == CorrectionPolicy::Corrected || correction.delta_rad == 0.0;
    let target = if displacement_mm == DVec3::ZERO && still {
        *from
    } else {
        chosen
    };
    Ok(XyzJog {
        correction,
        ik,
        target,
    })
}

/// The correction of a TCP move, before any IK: what a refused XYZ jog would have applied (the
/// page shows it, marked refused). Checks the displacement and the start.
///
/// # Errors
/// [`Refusal::NotFinite`], [`Refusal::StartOutOfLimit`].
pub fn corrected_target(
    robot: &Robot,
    from: &Joints,
    displacement_mm: DVec3,
    policy: CorrectionPolicy,
) -> Result<Correction, Refusal> {
    checked_start(robot, from, displacement_mm.is_finite())?;
    let frame_from = forward(&robot.geometry, from);
    Ok(Correction {
        start_joints: Some(*from),
        ..correct_with(
            &frame_from,
            frame_from.translation + displacement_mm,
            policy,
        )
    })
}

/// The checks every pose jog makes first: a finite step (else [`Refusal::NotFinite`]) from a
/// start within the joint ranges (else [`Refusal::StartOutOfLimit`]).
///
/// # Errors
/// As said.
pub fn checked_start(robot: &Robot, from: &Joints, step_is_finite: bool) -> Result<(), Refusal> {
    if !step_is_finite {
        return Err(Refusal::NotFinite {
            what: Quantity::Step,
        });
    }
    robot
        .limits
        .check(from)
        .map_err(|limit| Refusal::StartOutOfLimit { limit })
}

/// A joint target from radians: finite (else the step was not: [`Refusal::NotFinite`]) and
/// within every joint's range ([`Refusal::JointOutOfLimit`]).
///
/// # Errors
/// As said.
pub fn checked_target(robot: &Robot, rad: [f64; 5]) -> Result<Joints, Refusal> {
    let target = Joints::from_rad(rad).map_err(|_| Refusal::NotFinite {
        what: Quantity::Step,
    })?;
    robot
        .limits
        .check(&target)
        .map_err(|limit| Refusal::JointOutOfLimit { limit })?;
    Ok(target)
}

/// The joint target a move takes from an IK result: the solution on the waist branch whose θ1 is
/// nearest `expected_waist_rad`, with θ5 nearest the current roll (no full wrist turn across
/// ±180°), the in-range one first, then the reachable elbow (θ3 ≤ 0), then the nearest to `from`.
/// Shared by every pose jog (XYZ, TOOL, P, R) and the programs' `MP`/`MO` of a pose.
///
/// # Errors
/// [`Refusal::Unreachable`] (no geometric solution), [`Refusal::JointOutOfLimit`] (the branch's
/// solution violates a range: the limit the reachable elbow violates), or
/// [`Refusal::OtherWaistBranchOnly`] (only the other branch, 180° round, is in range).
pub fn choose_on_branch(
    robot: &Robot,
    ik: &IkResult,
    from: &Joints,
    expected_waist_rad: f64,
) -> Result<Joints, Refusal> {
    let candidates = rolled_candidates(robot, ik, from);
    let waist_gap = |j: &Joints| wrap_pi(j.get(0) - expected_waist_rad).abs();
    // The branch first (θ1 nearest the expected waist), then within it the in-range solution,
    // then the reachable elbow (θ3 ≤ 0: the up elbow is never in range), then the nearest.
    let branch = candidates
        .iter()
        .min_by(|x, y| waist_gap(&x.joints).total_cmp(&waist_gap(&y.joints)))
        .map(|s| s.branch);
    let Some(chosen) = candidates
        .iter()
        .filter(|s| Some(s.branch) == branch)
        .min_by(|x, y| x.rank(y, from))
    else {
        return Err(no_solution(robot, ik));
    };
    if let Some(limit) = chosen.violation {
        let other = candidates
            .iter()
            .find(|s| s.within_limits() && s.branch != chosen.branch);
        return Err(match other {
            Some(other) => Refusal::OtherWaistBranchOnly {
                limit,
                other_waist_deg: degrees(other.joints.get(0)),
            },
            None => Refusal::JointOutOfLimit { limit },
        });
    }
    Ok(chosen.joints)
}

/// The in-range solution nearest `from` on either waist branch, θ5 nearest the current roll:
/// the literal policy's choice (the task's program takes what the IK gives).
///
/// # Errors
/// [`Refusal::Unreachable`] (no geometric solution) or [`Refusal::JointOutOfLimit`] (every
/// solution violates a range: the limit of the nearest reachable-elbow solution).
pub fn choose_nearest(robot: &Robot, ik: &IkResult, from: &Joints) -> Result<Joints, Refusal> {
    let candidates = rolled_candidates(robot, ik, from);
    candidates
        .iter()
        .min_by(|x, y| x.rank(y, from))
        .ok_or_else(|| no_solution(robot, ik))
        .and_then(|best| match best.violation {
            None => Ok(best.joints),
            Some(limit) => Err(Refusal::JointOutOfLimit { limit }),
        })
}

/// The IK's solutions with θ5 taken nearest the current roll (no full wrist turn across ±180°):
/// that representative can be out of range where the Rückwärtsrechnung's is not.
fn rolled_candidates(robot: &Robot, ik: &IkResult, from: &Joints) -> Vec<IkSolution> {
    ik.solutions
        .iter()
        .map(|s| {
            let mut rad = s.joints.rad();
            rad[4] = nearest_roll(rad[4], from.get(4), &robot.limits);
            let joints = Joints::from_rad(rad).unwrap_or(s.joints);
            IkSolution {
                joints,
                violation: robot.limits.violation(&joints),
                ..*s
            }
        })
        .collect()
}

/// The refusal of an IK without any geometric solution (`inverse` gives the reach as the reason).
fn no_solution(robot: &Robot, ik: &IkResult) -> Refusal {
    ik.reason
        .unwrap_or(crate::kinematics::NoSolution::Unreachable {
            wrist_distance_mm: f64::NAN,
            min_reach_mm: (robot.geometry.upper_arm_mm - robot.geometry.forearm_mm).abs(),
            max_reach_mm: robot.geometry.upper_arm_mm + robot.geometry.forearm_mm,
        })
        .into()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::Geometry;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn worked_figures_of_the_reference() {
        let robot = Robot::default();
        let mut j = Joints::from_deg([0.0, 60.0, -60.0, -60.0, 15.0]).unwrap();
        let p = forward(&Geometry::default(), &j).translation;
        assert!(
            (p - DVec3::new(377.5, 0.0, 254.3301)).length() < 1e-3,
            "{p}"
        );
        for (delta_deg, waist_deg) in [(3.0327, 3.0327), (3.0158, 6.0485), (2.9826, 9.0311)] {
            let jog = plan_xyz_jog(&robot, &j, Axis::Y, 20.0).unwrap();
            assert_eq!(jog.correction.case, CorrectionCase::Normal);
            assert!((degrees(jog.correction.delta_rad) - delta_deg).abs() < 1e-4);
            assert!((jog.target.deg()[0] - waist_deg).abs() < 1e-4);
            assert!((jog.target.deg()[4] - 15.0).abs() < 1e-9);
            j = jog.target;
        }
    }

    #[test]
    fn tool_pointing_back_is_corrected_modulo_pi() {
        let robot = Robot::default();
        // φ = 120°: the TCP is in front of the axis, the tool points up and back towards it.
        let start = Joints::from_deg([0.0, 60.0, -30.0, 90.0, 0.0]).unwrap();
        let jog = plan_xyz_jog(&robot, &start, Axis::Y, 20.0).unwrap();
        let c = jog.correction;
        assert_eq!(c.case, CorrectionCase::Antiparallel);
        let literal = degrees(c.delta_literal_rad.unwrap());
        assert!(literal < -90.0, "{literal}");
        assert!((degrees(c.delta_rad) - (literal + 180.0)).abs() < 1e-9);
        // Pitch and roll are kept: no wrist flip.
        let (s, t) = (start.deg(), jog.target.deg());
        assert!(
            (s[1] + s[2] + s[3] - t[1] - t[2] - t[3]).abs() < 1e-9 && (s[4] - t[4]).abs() < 1e-9,
            "{t:?}"
        );
    }

    #[test]
    fn vertical_tool_keeps_its_orientation_exactly() {
        let robot = Robot::default();
        let start = Joints::from_deg([0.0, 50.0, -70.0, -70.0, 20.0]).unwrap();
        let jog = plan_xyz_jog(&robot, &start, Axis::Y, 30.0).unwrap();
        assert_eq!(jog.correction.case, CorrectionCase::ToolVertical);
        assert_eq!(jog.correction.alpha_prime_rad, None);
        assert_eq!(jog.correction.delta_rad, 0.0);
        let before = forward(&robot.geometry, &start);
        let after = forward(&robot.geometry, &jog.target);
        assert!(after.matrix3.abs_diff_eq(before.matrix3, 1e-12));
        // θ5 turns with θ1 so that the orientation stays.
        let t = jog.target.deg();
        assert!((t[4] - 20.0 - t[0]).abs() < 1e-9, "{t:?}");
    }

    #[test]
    fn target_on_the_axis_and_the_tie_of_a_start_on_it() {
        let robot = Robot::default();
        let s = forward(
            &robot.geometry,
            &Joints::from_deg([0.0, 60.0, -60.0, -60.0, 0.0]).unwrap(),
        );
        let on_axis = correct(&s, DVec3::new(0.0, 0.0, s.translation.z));
        assert_eq!(on_axis.case, CorrectionCase::OnAxis);
        assert_eq!((on_axis.alpha_rad, on_axis.delta_rad), (None, 0.0));
        // From a start on the axis a ±y jog has a literal Δ of exactly ±90°: both give +90°.
        let axis_start = DAffine3 {
            translation: DVec3::new(0.0, 0.0, 300.0),
            ..s
        };
        let plus = correct(&axis_start, DVec3::new(0.0, 1.0, 300.0));
        let minus = correct(&axis_start, DVec3::new(0.0, -1.0, 300.0));
        assert_eq!(plus.case, CorrectionCase::Normal);
        assert_eq!(minus.case, CorrectionCase::Antiparallel);
        assert!(
            (degrees(plus.delta_rad) - 90.0).abs() < 1e-9
                && (degrees(minus.delta_rad) - 90.0).abs() < 1e-9
        );
        assert!(minus.residual_target_mm().abs() < 1e-9 && plus.residual_target_mm().abs() < 1e-9);
    }

    #[test]
    fn only_six_elements_change() {
        let s = forward(
            &Geometry::default(),
            &Joints::from_deg([10.0, 50.0, -40.0, -30.0, 25.0]).unwrap(),
        );
        let c = correct(&s, s.translation + DVec3::new(5.0, 30.0, -7.0));
        let (before, after) = (
            frame_rows(&c.frame_uncorrected),
            frame_rows(&c.frame_target),
        );
        for r in 0..3 {
            for col in 0..4 {
                let changed = (before[r][col] - after[r][col]).abs() > 1e-15;
                if changed {
                    assert!(CHANGED_ELEMENTS.contains(&(r, col)), "({r},{col}) changed");
                }
            }
        }
        assert_eq!(before[2], after[2], "the z row stays");
    }

    #[test]
    fn a_stretched_elbow_bends_down_not_up() {
        // Near θ3 = 0 the (out-of-range) up elbow can be nearer than the down one: the jog must
        // still take the in-range down elbow of the same branch.
        let robot = Robot::default();
        for (start, axis, step_mm) in [
            ([0.0, 30.0, 0.0, -30.0, 0.0], Axis::Z, -1.0),
            ([0.0, 10.0, 0.0, 0.0, 0.0], Axis::Z, -1.0),
        ] {
            let from = Joints::from_deg(start).unwrap();
            let jog = plan_xyz_jog(&robot, &from, axis, step_mm)
                .unwrap_or_else(|e| panic!("{start:?}: {e}"));
            assert!(jog.target.deg()[2] < 0.0, "{:?}", jog.target.deg());
        }
    }
}
