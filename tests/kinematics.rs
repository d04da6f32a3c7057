//! Forward/inverse kinematics: table-driven checks against the figures of docs/ROBOT.md and an independent
//! standard-DH chain; IK solution kinds; invalid frames. Runs natively and as wasm in Chromium.

mod support;

use glam::{DAffine3, DVec3};
use rm501_teachbox::kinematics::{
    FrameInvalid, Geometry, IkKind, JointLimits, Joints, NoSolution, Robot, affine_from_rows,
    forward, frame_rows, inverse, validate_frame,
};
use support::{JOINT_TOL_RAD, ORIENT_TOL, POSE_TOL_MM, deg, joint_gap};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

/// Standard DH transform Rz(θ)·Tz(d)·Tx(a)·Rx(α), computed independently of the crate.
fn dh(theta: f64, d: f64, a: f64, alpha: f64) -> DAffine3 {
    DAffine3::from_rotation_z(theta)
        * DAffine3::from_translation(DVec3::new(0.0, 0.0, d))
        * DAffine3::from_translation(DVec3::new(a, 0.0, 0.0))
        * DAffine3::from_rotation_x(alpha)
}

/// The RM-501 as the DH chain of docs/ROBOT.md §2, q = (θ1, −θ2, −θ3, −θ4 − 90°, θ5).
fn dh_chain(joints_deg: [f64; 5], tool_mm: f64) -> DAffine3 {
    let r = f64::to_radians;
    let [t1, t2, t3, t4, t5] = joints_deg;
    dh(r(t1), 250.0, 0.0, r(-90.0))
        * dh(r(-t2), 0.0, 220.0, 0.0)
        * dh(r(-t3), 0.0, 160.0, 0.0)
        * dh(r(-t4 - 90.0), 0.0, 0.0, r(-90.0))
        * dh(r(t5), tool_mm, 0.0, 0.0)
}

#[track_caller]
fn check_fk(joints_deg: [f64; 5], expected_tcp_mm: [f64; 3], expected_a: Option<[f64; 3]>) {
    let g = Geometry::default();
    let pose = forward(&g, &deg(joints_deg));
    let p = pose.translation;
    assert!(
        (p - DVec3::from_array(expected_tcp_mm)).length() < 1e-3,
        "θ={joints_deg:?}: TCP {p} ≠ {expected_tcp_mm:?}"
    );
    if let Some(a) = expected_a {
        assert!(
            (pose.matrix3.z_axis - DVec3::from_array(a)).length() < 1e-4,
            "θ={joints_deg:?}: a = {}",
            pose.matrix3.z_axis
        );
    }
    let reference = dh_chain(joints_deg, g.tool_mm);
    assert!(
        pose.abs_diff_eq(reference, 1e-9),
        "θ={joints_deg:?}: closed form {pose:?} ≠ DH {reference:?}"
    );
}

#[test]
fn forward_kinematics_table() {
    // (θ in degrees, TCP in mm, approach a) — docs/ROBOT.md §2 and §5, and hand-computed poses.
    check_fk([0.0; 5], [595.0, 0.0, 250.0], Some([1.0, 0.0, 0.0]));
    check_fk(
        [0.0, 60.0, -60.0, -60.0, 15.0],
        [377.5, 0.0, 254.3301],
        Some([0.5, 0.0, -0.866025]),
    );
    // Arm straight up, tool up: 250 + 220 + 160 + 215 = 845 on the axis.
    check_fk(
        [0.0, 90.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 845.0],
        Some([0.0, 0.0, 1.0]),
    );
    // Turned by 90°: along +y.
    check_fk(
        [90.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 595.0, 250.0],
        Some([0.0, 1.0, 0.0]),
    );
    // Upper arm up, forearm horizontal, tool down: r = 160, z = 250 + 220 − 215.
    check_fk(
        [0.0, 90.0, -90.0, -90.0, 0.0],
        [160.0, 0.0, 255.0],
        Some([0.0, 0.0, -1.0]),
    );
    // Random-looking poses: only the DH cross-check decides.
    for j in [
        [-120.0, 95.0, -85.0, 80.0, -170.0],
        [33.0, -20.0, -45.0, 10.0, 90.0],
        [149.0, 5.0, -1.0, -89.0, 179.0],
    ] {
        let p = forward(&Geometry::default(), &deg(j)).translation;
        check_fk(j, p.to_array(), None);
    }
}

#[test]
fn tool_frame_at_zero_matches_reference() {
    let rows = frame_rows(&forward(&Geometry::default(), &Joints::ZERO));
    let expected = [
        [0.0, 0.0, 1.0, 595.0],
        [0.0, -1.0, 0.0, 0.0],
        [1.0, 0.0, 0.0, 250.0],
    ];
    for (r, e) in rows.iter().zip(expected.iter()) {
        for (x, y) in r.iter().zip(e.iter()) {
            assert!((x - y).abs() < 1e-12, "{rows:?}");
        }
    }
    assert_eq!(frame_rows(&affine_from_rows(&rows)), rows);
}

#[track_caller]
fn check_round_trip(joints_deg: [f64; 5], expected_kind: IkKind) {
    let robot = Robot::default();
    let start = deg(joints_deg);
    let pose = robot.forward(&start);
    let ik = robot.inverse(&pose, Some(&start)).expect("valid frame");
    assert_eq!(ik.kind, expected_kind, "θ={joints_deg:?}: {ik:?}");
    let best = ik.best().expect("an in-limit solution");
    assert!(
        joint_gap(&best.joints, &start) < JOINT_TOL_RAD,
        "θ={joints_deg:?}: best {:?}",
        best.joints.deg()
    );
    for s in ik.solutions.iter().filter(|s| s.within_limits()) {
        let again = robot.forward(&s.joints);
        assert!((again.translation - pose.translation).length() < POSE_TOL_MM);
        assert!(again.matrix3.abs_diff_eq(pose.matrix3, ORIENT_TOL));
    }
}

#[test]
fn inverse_kinematics_kinds() {
    check_round_trip([0.0, 60.0, -60.0, -60.0, 15.0], IkKind::One);
    check_round_trip([-40.0, 30.0, -70.0, 20.0, -100.0], IkKind::One);
    // Stretched arm (|c3| = 1): the two elbows coincide, still reachable.
    check_round_trip([0.0, 0.0, 0.0, 0.0, 0.0], IkKind::One);
    // Stretched arm at θ2 = 80°: leaning back to θ2 = 100° on the other waist branch reaches it too.
    check_round_trip([90.0, 80.0, 0.0, 70.0, 30.0], IkKind::Two);
    // TCP on the axis with the tool vertical: θ1 free, the current one is kept.
    check_round_trip([25.0, 90.0, 0.0, 0.0, 10.0], IkKind::Reduction);
}

#[test]
fn reduction_keeps_the_current_waist() {
    let robot = Robot::default();
    let pose = robot.forward(&deg([25.0, 90.0, 0.0, 0.0, 10.0]));
    let current = deg([-60.0, 90.0, 0.0, 0.0, 0.0]);
    let ik = robot.inverse(&pose, Some(&current)).unwrap();
    assert_eq!(ik.kind, IkKind::Reduction);
    let best = ik.best().unwrap();
    assert!(
        (best.joints.deg()[0] + 60.0).abs() < 1e-9,
        "{:?}",
        best.joints.deg()
    );
    assert!(robot.forward(&best.joints).abs_diff_eq(pose, 1e-9));
}

#[test]
fn unreachable_and_out_of_limit_poses() {
    let robot = Robot::default();
    // Far out of reach along x with the tool horizontal.
    let far = DAffine3 {
        translation: DVec3::new(900.0, 0.0, 250.0),
        ..robot.forward(&Joints::ZERO)
    };
    let ik = robot.inverse(&far, None).unwrap();
    assert_eq!(ik.kind, IkKind::None);
    assert!(ik.solutions.is_empty());
    assert!(
        matches!(ik.reason, Some(NoSolution::Unreachable { max_reach_mm, .. }) if max_reach_mm == 380.0)
    );
    // The pose of an elbow bent upwards (θ3 = +30°, outside −90…0) is still reached with the
    // elbow down: the up solution is listed but out of range.
    let up = robot.forward(&deg([0.0, 20.0, 30.0, 0.0, 0.0]));
    let ik = robot.inverse(&up, None).unwrap();
    assert_eq!(ik.kind, IkKind::One, "{ik:?}");
    let best = ik.best().unwrap();
    assert!(best.joints.deg()[2] < 0.0 && robot.forward(&best.joints).abs_diff_eq(up, 1e-9));
    assert!(
        ik.solutions
            .iter()
            .any(|s| !s.within_limits() && s.joints.deg()[2] > 0.0)
    );
    // Stretched arm with the wrist pitched 100°: only θ4 > 90° reaches it (the other waist branch
    // would need θ1 = 180°), so the reason names J4.
    let bent = robot.forward(&deg([0.0, 0.0, 0.0, 100.0, 0.0]));
    let ik = inverse(&Geometry::default(), &JointLimits::default(), &bent, None).unwrap();
    assert_eq!(ik.kind, IkKind::None);
    let Some(NoSolution::JointOutOfLimit(v)) = ik.reason else {
        panic!("{:?}", ik.reason)
    };
    assert_eq!(v.joint, 4, "{v:?}");
    assert!((v.excess_deg() - 10.0).abs() < 1e-6, "{v:?}");
}

#[test]
fn invalid_frames_are_named() {
    let robot = Robot::default();
    let good = robot.forward(&deg([10.0, 40.0, -50.0, -20.0, 5.0]));
    assert_eq!(validate_frame(&good), Ok(()));
    let mut nan = good;
    nan.translation.x = f64::NAN;
    assert_eq!(
        robot.inverse(&nan, None).unwrap_err(),
        FrameInvalid::NotFinite
    );
    let mut skew = good;
    skew.matrix3.x_axis *= 1.1;
    assert!(matches!(
        robot.inverse(&skew, None),
        Err(FrameInvalid::NotOrthonormal { .. })
    ));
    // Moving the TCP sideways without turning the tool breaks a⁰ ∥ p⁰.
    let mut side = good;
    side.translation.y += 20.0;
    let Err(FrameInvalid::Degenerate { residual_mm, .. }) = robot.inverse(&side, None) else {
        panic!()
    };
    assert!(residual_mm.abs() > 1.0);
}
