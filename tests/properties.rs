//! Property tests (proptest, native): FK∘IK round trip, IK on arbitrary frames never panics, XYZ
//! jog there-and-back, planner bounds and synchrony.
#![cfg(not(target_arch = "wasm32"))]

mod support;

use glam::{DAffine3, DMat3, DVec3};
use proptest::prelude::*;
use rm501_teachbox::correction::{Axis, correct, plan_xyz_jog};
use rm501_teachbox::kinematics::{Joints, Robot};
use rm501_teachbox::math::wrap_pi;
use rm501_teachbox::motion::{JointMove, MotionLimits};
use rm501_teachbox::refusal::Refusal;
use support::{JOINT_TOL_RAD, ORIENT_TOL, POSE_TOL_MM, joint_gap};

/// Starts closer than this to the waist axis are singular for there-and-back (docs/ROBOT.md §5).
const NEAR_AXIS_MM: f64 = 1.0;

fn in_limit_joints() -> impl Strategy<Value = Joints> {
    let l = Robot::default().limits;
    (
        l.min_rad[0]..=l.max_rad[0],
        l.min_rad[1]..=l.max_rad[1],
        l.min_rad[2]..=l.max_rad[2],
        l.min_rad[3]..=l.max_rad[3],
        l.min_rad[4]..=l.max_rad[4],
    )
        .prop_map(|(a, b, c, d, e)| Joints::from_rad([a, b, c, d, e]).unwrap())
}

fn axis() -> impl Strategy<Value = Axis> {
    prop_oneof![Just(Axis::X), Just(Axis::Y), Just(Axis::Z)]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4000, ..ProptestConfig::default() })]

    #[test]
    fn fk_ik_fk_round_trip(start in in_limit_joints()) {
        let robot = Robot::default();
        let pose = robot.forward(&start);
        let ik = robot.inverse(&pose, Some(&start)).unwrap();
        let in_limits: Vec<_> = ik.solutions.iter().filter(|s| s.within_limits()).collect();
        prop_assert!(!in_limits.is_empty() && in_limits.len() <= 2, "{:?}", ik);
        let best = ik.best().unwrap();
        prop_assert!(joint_gap(&best.joints, &start) < JOINT_TOL_RAD, "{:?} vs {:?}", best.joints.deg(), start.deg());
        for s in &ik.solutions {
            // Exact, except a solution settled onto a bound, which reports its own miss (within
            // the frame's precision: `Robot::inverse` takes a frame to 10⁻⁶).
            let again = robot.forward(&s.joints);
            prop_assert!((again.translation - pose.translation).length() < POSE_TOL_MM + s.miss_position_mm, "{:?}", s);
            prop_assert!(again.matrix3.abs_diff_eq(pose.matrix3, ORIENT_TOL + s.miss_rotation), "{:?}", s);
        }
    }

    #[test]
    fn ik_never_panics(values in prop::array::uniform12(prop::num::f64::ANY)) {
        let m = DMat3::from_cols(
            DVec3::new(values[0], values[1], values[2]),
            DVec3::new(values[3], values[4], values[5]),
            DVec3::new(values[6], values[7], values[8]),
        );
        let frame = DAffine3 { matrix3: m, translation: DVec3::new(values[9], values[10], values[11]) };
        let _ = Robot::default().inverse(&frame, None);
    }

    #[test]
    fn ik_never_panics_near_valid_frames(start in in_limit_joints(), noise in -1e-3f64..1e-3, which in 0usize..12) {
        let robot = Robot::default();
        let mut rows = rm501_teachbox::kinematics::frame_rows(&robot.forward(&start));
        rows[which / 4][which % 4] += noise;
        let frame = rm501_teachbox::kinematics::affine_from_rows(&rows);
        if let Ok(ik) = robot.inverse(&frame, Some(&start)) {
            for s in ik.solutions.iter() {
                prop_assert!(s.joints.rad().iter().all(|v| v.is_finite()));
            }
        }
    }

    #[test]
    fn xyz_jog_there_and_back(start in in_limit_joints(), axis in axis(), step_mm in prop_oneof![-50.0f64..-0.1, 0.1f64..50.0]) {
        let robot = Robot::default();
        let p = robot.forward(&start).translation;
        prop_assume!(p.x.hypot(p.y) > NEAR_AXIS_MM);
        if let Ok(there) = plan_xyz_jog(&robot, &start, axis, step_mm) {
            let q = robot.forward(&there.target).translation;
            prop_assume!(q.x.hypot(q.y) > NEAR_AXIS_MM);
            // The target is where it should be.
            prop_assert!((q - p - axis.unit() * step_mm).length() < 1e-8);
            let back = plan_xyz_jog(&robot, &there.target, axis, -step_mm);
            prop_assert!(back.is_ok(), "back refused: {:?}", back.err().map(|e| e.to_string()));
            let back = back.unwrap();
            prop_assert!(joint_gap(&back.target, &start) < 1e-7, "{:?} → {:?} → {:?}", start.deg(), there.target.deg(), back.target.deg());
        }
    }

    #[test]
    fn a_jog_refused_for_a_limit_has_no_in_range_solution_on_its_branch(start in in_limit_joints(), axis in axis(), step_mm in prop_oneof![-50.0f64..-0.1, 0.1f64..50.0]) {
        let robot = Robot::default();
        let from = robot.forward(&start);
        prop_assume!(from.translation.x.hypot(from.translation.y) > NEAR_AXIS_MM);
        if let Err(Refusal::JointOutOfLimit { .. } | Refusal::OtherWaistBranchOnly { .. }) = plan_xyz_jog(&robot, &start, axis, step_mm) {
            let c = correct(&from, from.translation + axis.unit() * step_mm);
            // The jog solves its own, computed frame at `COMPUTED_FRAME_PRECISION`: so does this.
            let ik = robot.inverse_computed(&c.frame_target, Some(&start)).unwrap();
            let expected_waist = start.get(0) + c.delta_rad;
            for s in ik.solutions.iter().filter(|s| s.within_limits()) {
                prop_assert!(
                    wrap_pi(s.joints.get(0) - expected_waist).abs() > std::f64::consts::FRAC_PI_2,
                    "refused, yet {:?} is in range on the same waist branch", s.joints.deg()
                );
            }
        }
    }

    #[test]
    fn planned_moves_respect_every_limit_and_are_synchronous(
        a in in_limit_joints(), b in in_limit_joints(), override_percent in 1.0f64..=100.0,
    ) {
        let robot = Robot::default();
        let limits = MotionLimits::default().scaled(override_percent);
        let m = JointMove::plan(&a, &b, &limits);
        prop_assert_eq!(m.sample(0.0), a);
        prop_assert_eq!(m.sample(m.duration_secs()), b);
        let (v, acc) = m.peaks();
        for i in 0..5 {
            prop_assert!(v[i] <= limits.max_speed_rad_s[i] * (1.0 + 1e-9));
            prop_assert!(acc[i] <= limits.max_accel_rad_s2[i] * (1.0 + 1e-9));
        }
        // The leading joint is the slowest on its own, and (with accelerations proportional to
        // the speeds, as in the defaults) its own fastest time is the plan's duration.
        let own: Vec<f64> = (0..5)
            .map(|i| rm501_teachbox::motion::min_time_secs(b.rad()[i] - a.rad()[i], limits.max_speed_rad_s[i], limits.max_accel_rad_s2[i]))
            .collect();
        let lead = m.leading_joint().unwrap() - 1;
        prop_assert!(own.iter().all(|&t| t <= own[lead]), "{own:?} lead J{}", lead + 1);
        prop_assert!((m.duration_secs() - own[lead]).abs() <= 1e-9 * m.duration_secs(), "{} vs {}", m.duration_secs(), own[lead]);
        let n = 200;
        let mut last = a.rad();
        for k in 1..=n {
            let t = m.duration_secs() * k as f64 / n as f64;
            let j = m.sample(t);
            prop_assert!(robot.limits.check(&j).is_ok(), "{:?}", j.deg());
            let now = j.rad();
            for i in 0..5 {
                let d = b.rad()[i] - a.rad()[i];
                if d.abs() > 1e-9 {
                    // Every moving joint moves monotonically and is in motion until the end.
                    prop_assert!((now[i] - last[i]) * d.signum() >= -1e-15);
                    if k < n { prop_assert!((now[i] - b.rad()[i]).abs() > 0.0); }
                    // Finite-difference speed within the limit.
                    prop_assert!((now[i] - last[i]).abs() <= limits.max_speed_rad_s[i] * m.duration_secs() / n as f64 * (1.0 + 1e-9));
                }
            }
            last = now;
        }
    }
}
