//! Shared helpers of the integration tests (native and wasm).
#![allow(dead_code)]

use rm501_teachbox::kinematics::Joints;

/// Largest TCP position error accepted after a round trip, mm.
pub const POSE_TOL_MM: f64 = 1e-9;
/// Largest orientation element error accepted after a round trip.
pub const ORIENT_TOL: f64 = 1e-12;
/// Largest joint angle difference (radians) for "the same joints".
pub const JOINT_TOL_RAD: f64 = 1e-7;

/// Joints from degrees, for fixed test vectors.
#[track_caller]
pub fn deg(d: [f64; 5]) -> Joints {
    Joints::from_deg(d).expect("finite test vector")
}

/// Max |a_i − b_i| in radians.
pub fn joint_gap(a: &Joints, b: &Joints) -> f64 {
    a.rad()
        .iter()
        .zip(b.rad().iter())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
