//! Movemaster coordinates and numbered positions.
//!
//! The Movemaster controllers describe a pose by five numbers: x, y, z (mm, BKS), p (pitch) and
//! r (roll). Here **p = θ2 + θ3 + θ4** (the tool's elevation, negative = pointing down) and
//! **r = θ5**. Off the waist axis these five numbers are a complete pose of the five-axis arm on
//! its front waist branch (θ1 = atan2(y, x)); on the waist axis θ1 is undetermined and the current
//! θ1 is kept. A pose on the back waist branch (reach-over: θ1 = atan2(y, x) ± 180°) cannot be
//! written as x, y, z, p, r: [`expressible`] says so.
//!
//! A stored position's truth is its joint vector ([`StoredPosition::joints`]); its Movemaster
//! coordinates are derived ([`pose_of`]).

use crate::correction::choose_on_branch;
use crate::kinematics::{Geometry, JOINT_COUNT, Joints, Robot, forward};
use crate::math::wrap_pi;
use crate::refusal::{Quantity, Refusal};
use glam::{DAffine3, DVec3};
use serde::Serialize;

/// Lowest position number (the Movemaster range 1…629).
pub const MIN_POSITION: u16 = 1;
/// Highest position number.
pub const MAX_POSITION: u16 = 629;
/// Distance from the waist axis below which θ1 is undetermined, mm (the task's NULLUMGEBUNG
/// scale for positions).
pub const ON_AXIS_MM: f64 = 1e-9;
/// How far a position may be from its own x, y, z, p, r round trip and still count as
/// expressible, radians (per joint).
pub const EXPRESSIBLE_TOL_RAD: f64 = 1e-7;

named_enum! {
    /// The gripper's state (`GO` opens, `GC` closes).
    #[derive(Default)]
    pub enum Gripper {
        #[default]
        Open = "open",
        Closed = "closed",
    }
}

/// A pose in Movemaster coordinates: x, y, z in mm (BKS), p = θ2 + θ3 + θ4 and r = θ5 in degrees.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct MovemasterPose {
    pub x_mm: f64,
    pub y_mm: f64,
    pub z_mm: f64,
    pub p_deg: f64,
    pub r_deg: f64,
}

impl MovemasterPose {
    /// The five numbers in the order of `MP x,y,z,p,r`.
    pub fn to_array(self) -> [f64; 5] {
        [self.x_mm, self.y_mm, self.z_mm, self.p_deg, self.r_deg]
    }

    /// From the five numbers of `MP x,y,z,p,r`.
    pub fn from_array([x_mm, y_mm, z_mm, p_deg, r_deg]: [f64; 5]) -> Self {
        Self {
            x_mm,
            y_mm,
            z_mm,
            p_deg,
            r_deg,
        }
    }
}

/// A stored (taught) position: number 1…629, an optional name, and the joints taught.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredPosition {
    pub number: u16,
    pub name: Option<String>,
    pub joints: Joints,
}

/// The Movemaster coordinates of `joints`.
pub fn pose_of(geometry: &Geometry, joints: &Joints) -> MovemasterPose {
    let tcp = forward(geometry, joints).translation;
    let d = joints.deg();
    MovemasterPose {
        x_mm: tcp.x,
        y_mm: tcp.y,
        z_mm: tcp.z,
        p_deg: d[1] + d[2] + d[3],
        r_deg: d[4],
    }
}

/// The pose (frame) that x, y, z, p, r describe with waist angle `waist_rad`.
fn frame_of(geometry: &Geometry, pose: &MovemasterPose, waist_rad: f64) -> DAffine3 {
    // The orientation depends on θ1, θ2 + θ3 + θ4 and θ5 only.
    let orientation = Joints::from_rad([
        waist_rad,
        0.0,
        0.0,
        pose.p_deg.to_radians(),
        pose.r_deg.to_radians(),
    ])
    .unwrap_or(Joints::ZERO);
    DAffine3 {
        matrix3: forward(geometry, &orientation).matrix3,
        translation: DVec3::new(pose.x_mm, pose.y_mm, pose.z_mm),
    }
}

/// The joint target for a pose in Movemaster coordinates (`MP`, `PD`), solved near `current`:
/// θ1 = atan2(y, x) (the front branch; on the waist axis the current θ1 is kept), the elbow as an
/// XYZ jog would take it (in range, then θ3 ≤ 0, then nearest), θ5 = r.
///
/// # Errors
/// [`Refusal::NotFinite`] for a NaN or infinite number, and the refusals of a jog to that pose:
/// out of reach, a joint limit (which joint, by how much), the other waist branch only.
pub fn joints_from_pose(
    robot: &Robot,
    pose: &MovemasterPose,
    current: &Joints,
) -> Result<Joints, Refusal> {
    let numbers = pose.to_array();
    if let Some(i) = numbers.iter().position(|v| !v.is_finite()) {
        return Err(Refusal::NotFinite {
            what: Quantity::PoseCoordinate(i),
        });
    }
    let radius = pose.x_mm.hypot(pose.y_mm);
    let waist = if radius <= ON_AXIS_MM {
        current.get(0)
    } else {
        pose.y_mm.atan2(pose.x_mm)
    };
    let frame = frame_of(&robot.geometry, pose, waist);
    let ik = robot.inverse_computed(&frame, Some(current))?;
    let chosen = choose_on_branch(robot, &ik, current, waist)?;
    // θ5 = r exactly when r is a representative of the solution's roll (it is, up to rounding).
    let mut rad = chosen.rad();
    let r = pose.r_deg.to_radians();
    if wrap_pi(rad[4] - r).abs() < 1e-6 {
        rad[4] = r;
    }
    let joints = Joints::from_rad(rad).map_err(|_| Refusal::NotFinite {
        what: Quantity::PoseCoordinate(4),
    })?;
    robot
        .limits
        .check(&joints)
        .map_err(|limit| Refusal::JointOutOfLimit { limit })?;
    Ok(joints)
}

/// Whether x, y, z, p, r of `joints` lead back to `joints` (false for a reach-over pose on the
/// back waist branch, or a pose whose elbow the solver would choose otherwise).
pub fn expressible(robot: &Robot, joints: &Joints) -> bool {
    let pose = pose_of(&robot.geometry, joints);
    joints_from_pose(robot, &pose, joints).is_ok_and(|back| {
        let (a, b) = (back.rad(), joints.rad());
        (0..JOINT_COUNT).all(|i| wrap_pi(a[i] - b[i]).abs() <= EXPRESSIBLE_TOL_RAD)
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::teachbox::HOME;

    #[test]
    fn home_in_movemaster_coordinates() {
        let pose = pose_of(&Geometry::default(), &HOME);
        assert!((pose.p_deg + 60.0).abs() < 1e-12);
        assert_eq!(pose.r_deg, 0.0);
        assert!(pose.y_mm.abs() < 1e-9);
        let back = joints_from_pose(&Robot::default(), &pose, &Joints::ZERO).unwrap();
        assert!(back.distance_sq(&HOME) < 1e-18, "{:?}", back.deg());
    }

    #[test]
    fn the_worked_example_round_trips() {
        let robot = Robot::default();
        let j = Joints::from_deg([0.0, 60.0, -60.0, -60.0, 15.0]).unwrap();
        assert!(expressible(&robot, &j));
    }

    #[test]
    fn a_reach_over_pose_is_not_expressible() {
        let robot = Robot::default();
        // θ1 = −150°, θ2 = 100° (past vertical): the TCP lies on the far side of the axis.
        let j = Joints::from_deg([-150.0, 100.0, 0.0, 90.0, -180.0]).unwrap();
        assert!(!expressible(&robot, &j));
    }

    #[test]
    fn on_the_axis_the_current_waist_is_kept() {
        let robot = Robot::default();
        // θ2 = 100°, the forearm folded back so that the wrist is over the axis, tool up.
        let t3 = (-(220.0 * 100f64.to_radians().cos()) / 160.0)
            .acos()
            .to_degrees()
            - 100.0;
        let t4 = 90.0 - 100.0 - t3;
        for waist in [40.0, -20.0] {
            let current = Joints::from_deg([waist, 100.0, t3, t4, 10.0]).unwrap();
            let pose = pose_of(&robot.geometry, &current);
            assert!(pose.x_mm.hypot(pose.y_mm) < ON_AXIS_MM, "{pose:?}");
            match joints_from_pose(&robot, &pose, &current) {
                Ok(j) => assert!(j.distance_sq(&current) < 1e-16, "{:?}", j.deg()),
                Err(e) => panic!("{e}"),
            }
        }
    }

    #[test]
    fn nan_is_named() {
        let pose = MovemasterPose::from_array([f64::NAN, 0.0, 0.0, 0.0, 0.0]);
        assert_eq!(
            joints_from_pose(&Robot::default(), &pose, &HOME),
            Err(Refusal::NotFinite {
                what: Quantity::PoseCoordinate(0)
            })
        );
    }
}
