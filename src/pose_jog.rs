//! The Movemaster teaching box's pose jog keys (docs/ROBOT.md §8): ±P and ±R turn the tool about
//! its centre point (pitch and roll with the TCP held), TOOL moves the TCP along the approach
//! vector a. Each computes the joint *target* of one step; the joint-interpolated move there (or
//! the hold-to-jog, [`crate::hold`]) is planned elsewhere.
//!
//! Movemaster coordinates: **p = θ2 + θ3 + θ4** (the tool's elevation, negative = pointing down)
//! and **r = θ5**. The orientation depends on θ1, p and r only, so `forward` of
//! (θ1, 0, 0, p, r) gives it.
//!
//! - **TOOL** by d mm: the orientation kept, the TCP moved by d·a. a lies in the arm plane (a⁰ ∥ p⁰),
//!   so the target is a pose of the five-axis arm as it is: no Δ correction. The TCP may pass the
//!   waist axis on the way (a tool pointing back over the axis): p⁰ then turns round, the IK's
//!   "front" branch becomes the one 180° away, and the choice by waist angle keeps θ1. On the
//!   axis itself θ1 comes from a⁰, or with a vertical tool (the reduction) the current θ1 is kept.
//! - **P** by δ degrees: the TCP held, p → p + δ, θ1 and r kept. The wrist point swings on a
//!   circle of radius d5 about the TCP, so the reach and J2…J4 limit it.
//! - **R** by δ degrees: the TCP held, r → r + δ: for this arm exactly a J5 move, but through the
//!   same checks, so its limit is refused as every other pose jog's.
//!
//! Each step: the finite check, the start within the ranges, the IK of the target frame at the
//! crate's own precision, [`choose_on_branch`] with the current θ1 as the expected waist (a pose
//! jog never turns the waist), and then the representation the key asks for: the IK gives θ4 and
//! θ5 modulo 360° and near-straight elbows to ~10⁻⁸ rad, so θ1, p, r (and for R the arm joints)
//! are set to exactly what was asked where the solution agrees with them within
//! [`SNAP_TOL_RAD`]; a pitch that would need θ4 a full turn round, or a roll past ±180°, is then
//! refused naming J4 or J5 instead of turning the other way. A zero step returns the start.

use crate::correction::choose_on_branch;
use crate::kinematics::{IkResult, JOINT_COUNT, Joints, Robot, forward};
use crate::math::wrap_pi;
use crate::refusal::Refusal;
use glam::{DAffine3, DMat3};

/// A solved joint that agrees with the one a pose jog asks for within this many radians (modulo a
/// full turn) is set to it exactly: rounding of the IK (~10⁻¹⁵ rad, ~10⁻⁸ rad in θ3 at a straight
/// elbow) is not a motion, and a full turn is one the arm cannot make.
pub const SNAP_TOL_RAD: f64 = 1e-6;

named_enum! {
    /// A pose jog key of the Movemaster teaching box.
    pub enum PoseKey {
        /// ±P: the tool's pitch p = θ2 + θ3 + θ4 about the TCP (degrees).
        Pitch = "p",
        /// ±R: the tool's roll r = θ5 about the approach vector (degrees).
        Roll = "r",
        /// TOOL: the TCP along the approach vector a (mm).
        Tool = "t",
    }
}

impl PoseKey {
    /// Whether a step of this key is in millimetres (TOOL) rather than degrees (P, R).
    pub fn step_unit_is_mm(self) -> bool {
        matches!(self, Self::Tool)
    }

    /// The joints (0-based) a step of this key moves in general: J2…J4 for P and TOOL, J5 for R.
    pub fn moving_joints(self) -> &'static [usize] {
        match self {
            Self::Pitch | Self::Tool => &[1, 2, 3],
            Self::Roll => &[4],
        }
    }
}

/// One planned pose jog.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseJog {
    /// The IK of [`Self::frame_target`].
    pub ik: IkResult,
    /// The joint target: same waist, p and r as asked, within the joint ranges.
    pub target: Joints,
    /// The pose the step asks for (its FK is this frame to rounding).
    pub frame_target: DAffine3,
}

/// The tool's orientation for waist θ1, pitch p and roll r (radians).
pub fn orientation(robot: &Robot, waist_rad: f64, pitch_rad: f64, roll_rad: f64) -> DMat3 {
    let joints =
        Joints::from_rad([waist_rad, 0.0, 0.0, pitch_rad, roll_rad]).unwrap_or(Joints::ZERO);
    forward(&robot.geometry, &joints).matrix3
}

/// Plans one pose jog by `amount` (degrees for P and R, millimetres for TOOL) from `from`.
///
/// ```
/// use rm501_teachbox::kinematics::{Joints, Robot};
/// use rm501_teachbox::pose_jog::{PoseKey, plan_pose_jog};
/// let robot = Robot::default();
/// let home = Joints::from_deg([0.0, 60.0, -60.0, -60.0, 0.0]).unwrap();
/// let jog = plan_pose_jog(&robot, &home, PoseKey::Pitch, 10.0).unwrap();
/// let t = jog.target.deg();
/// assert!((t[1] + t[2] + t[3] + 50.0).abs() < 1e-9); // p: −60° → −50°
/// let tcp = |j: &Joints| robot.forward(j).translation;
/// assert!((tcp(&jog.target) - tcp(&home)).length() < 1e-9); // the TCP held
/// ```
///
/// # Errors
/// [`Refusal::NotFinite`] (a NaN or infinite step), [`Refusal::StartOutOfLimit`],
/// [`Refusal::Unreachable`], [`Refusal::JointOutOfLimit`] (which joint, by how much),
/// [`Refusal::OtherWaistBranchOnly`], [`Refusal::InvalidFrame`] (not expected: the frames are the
/// arm's own).
pub fn plan_pose_jog(
    robot: &Robot,
    from: &Joints,
    key: PoseKey,
    amount: f64,
) -> Result<PoseJog, Refusal> {
    let internal = if key.step_unit_is_mm() {
        amount
    } else {
        amount.to_radians()
    };
    plan_internal(robot, from, key, internal)
}

/// [`plan_pose_jog`] with the step in the crate's units: radians for P and R, mm for TOOL (the
/// hold-to-jog's path length).
pub(crate) fn plan_internal(
    robot: &Robot,
    from: &Joints,
    key: PoseKey,
    amount: f64,
) -> Result<PoseJog, Refusal> {
    crate::correction::checked_start(robot, from, amount.is_finite())?;
    let start = forward(&robot.geometry, from);
    let [t1, t2, t3, t4, t5] = from.rad();
    let pitch = from.tool_elevation_rad();
    // What the step asks for: θ1 always kept; p and r, and for R the arm joints, exactly.
    let mut wanted: [Option<f64>; JOINT_COUNT] = [Some(t1), None, None, None, Some(t5)];
    let mut wanted_pitch = Some(pitch);
    let frame_target = match key {
        PoseKey::Tool => DAffine3 {
            matrix3: start.matrix3,
            translation: start.translation + start.matrix3.z_axis * amount,
        },
        PoseKey::Pitch => {
            wanted_pitch = Some(pitch + amount);
            DAffine3 {
                matrix3: orientation(robot, t1, pitch + amount, t5),
                translation: start.translation,
            }
        }
        PoseKey::Roll => {
            wanted = [Some(t1), Some(t2), Some(t3), Some(t4), Some(t5 + amount)];
            wanted_pitch = None;
            DAffine3 {
                matrix3: orientation(robot, t1, pitch, t5 + amount),
                translation: start.translation,
            }
        }
    };
    let ik = robot.inverse_computed(&frame_target, Some(from))?;
    let chosen = choose_on_branch(robot, &ik, from, t1)?;
    if amount == 0.0 {
        // A zero step is a literal no-op (the IK of the start reproduces it only to rounding).
        return Ok(PoseJog {
            ik,
            target: *from,
            frame_target,
        });
    }
    let snap = |value: f64, asked: Option<f64>| match asked {
        Some(asked) if wrap_pi(value - asked).abs() <= SNAP_TOL_RAD => asked,
        _ => value,
    };
    let mut rad = chosen.rad();
    for (value, asked) in rad.iter_mut().zip(wanted) {
        *value = snap(*value, asked);
    }
    if let Some(p) = wanted_pitch {
        // θ4 from the pitch asked for: θ2 + θ3 + θ4 = p exactly, not modulo 360°.
        rad[3] = snap(rad[3], Some(p - rad[1] - rad[2]));
    }
    let target = crate::correction::checked_target(robot, rad)?;
    Ok(PoseJog {
        ik,
        target,
        frame_target,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::JointOutOfLimit;
    use crate::refusal::Quantity;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    fn deg(d: [f64; 5]) -> Joints {
        Joints::from_deg(d).unwrap()
    }

    const HOME: [f64; 5] = [0.0, 60.0, -60.0, -60.0, 0.0];

    #[test]
    fn names_and_units() {
        assert_eq!(PoseKey::names().collect::<Vec<_>>(), ["p", "r", "t"]);
        assert!(PoseKey::Tool.step_unit_is_mm());
        assert!(!PoseKey::Pitch.step_unit_is_mm() && !PoseKey::Roll.step_unit_is_mm());
    }

    #[test]
    fn pitch_holds_the_tcp_and_turns_p_by_exactly_the_step() {
        let robot = Robot::default();
        let from = deg([20.0, 50.0, -40.0, -30.0, 15.0]);
        let jog = plan_pose_jog(&robot, &from, PoseKey::Pitch, 7.5).unwrap();
        let (s, t) = (from.deg(), jog.target.deg());
        assert!(((t[1] + t[2] + t[3]) - (s[1] + s[2] + s[3]) - 7.5).abs() < 1e-9);
        assert_eq!((t[0], t[4]), (s[0], s[4]), "θ1 and r kept exactly");
        let (a, b) = (robot.forward(&from), robot.forward(&jog.target));
        assert!((a.translation - b.translation).length() < 1e-9);
    }

    #[test]
    fn roll_moves_j5_only() {
        let robot = Robot::default();
        // A straight elbow too: there the IK of the same TCP differs from θ3 = 0 by ~1e-8 rad.
        for start in [
            [20.0, 50.0, -40.0, -30.0, 15.0],
            [0.0, 30.0, 0.0, -30.0, 0.0],
        ] {
            let from = deg(start);
            let jog = plan_pose_jog(&robot, &from, PoseKey::Roll, 25.0).unwrap();
            let (s, t) = (from.rad(), jog.target.rad());
            assert_eq!(s[..4], t[..4], "{start:?}");
            assert!((t[4] - s[4] - 25f64.to_radians()).abs() < 1e-15);
        }
    }

    #[test]
    fn roll_past_the_bound_names_j5() {
        let robot = Robot::default();
        let from = deg([0.0, 60.0, -60.0, -60.0, 170.0]);
        let Err(Refusal::JointOutOfLimit {
            limit: JointOutOfLimit {
                joint, value_deg, ..
            },
        }) = plan_pose_jog(&robot, &from, PoseKey::Roll, 20.0)
        else {
            panic!("not refused")
        };
        assert_eq!(joint, 5);
        assert!((value_deg - 190.0).abs() < 1e-9, "{value_deg}");
        // A full turn of the roll is refused too (the IK alone would give the start again).
        let refused = plan_pose_jog(&robot, &deg(HOME), PoseKey::Roll, 360.0);
        assert!(
            matches!(refused, Err(Refusal::JointOutOfLimit { limit }) if limit.joint == 5),
            "{refused:?}"
        );
    }

    #[test]
    fn tool_moves_along_a_with_the_orientation_kept() {
        let robot = Robot::default();
        let from = deg([-35.0, 70.0, -50.0, -40.0, 30.0]);
        let jog = plan_pose_jog(&robot, &from, PoseKey::Tool, 12.0).unwrap();
        let (a, b) = (robot.forward(&from), robot.forward(&jog.target));
        let moved = b.translation - a.translation;
        assert!((moved - a.matrix3.z_axis * 12.0).length() < 1e-9, "{moved}");
        assert!(b.matrix3.abs_diff_eq(a.matrix3, 1e-12));
    }

    #[test]
    fn a_zero_step_is_the_start_also_on_a_bound() {
        let robot = Robot::default();
        let from = deg([150.0, 100.0, 0.0, -90.0, -180.0]);
        for key in PoseKey::ALL {
            let jog = plan_pose_jog(&robot, &from, *key, 0.0).unwrap();
            assert_eq!(jog.target, from, "{key}");
        }
    }

    #[test]
    fn a_bad_step_or_start_is_refused() {
        let robot = Robot::default();
        assert_eq!(
            plan_pose_jog(&robot, &deg(HOME), PoseKey::Pitch, f64::NAN),
            Err(Refusal::NotFinite {
                what: Quantity::Step
            })
        );
        let outside = deg([0.0, 60.0, -60.0, -95.0, 0.0]);
        assert!(matches!(
            plan_pose_jog(&robot, &outside, PoseKey::Roll, 1.0),
            Err(Refusal::StartOutOfLimit { limit }) if limit.joint == 4
        ));
    }
}
