//! The pose jog keys ±P, ±R and TOOL (`rm501_teachbox::pose_jog`) and their hold-to-jog: the TCP
//! held (P, R) or moved along a (TOOL), p = θ2 + θ3 + θ4 and r = θ5 changed by exactly the step,
//! the waist kept, refusals naming the joint that really limits, the singular sets (straight elbow,
//! the TCP or the wrist over the waist axis, a vertical tool), and holds under every joint's speed
//! and acceleration limit. Runs natively and as wasm in Chromium (the proptest part natively).

#[path = "support/sample.rs"]
mod sample;
mod support;

use glam::DVec3;
use rm501_teachbox::hold::{HOLD_PERIOD_SECS, HoldEnd, HoldJog, HoldPath, HoldSettings, HoldStep};
use rm501_teachbox::kinematics::{JOINT_COUNT, Joints, Robot, max_abs_difference};
use rm501_teachbox::motion::MotionLimits;
use rm501_teachbox::pose_jog::{PoseJog, PoseKey, plan_pose_jog};
use rm501_teachbox::refusal::{Quantity, Refusal};
use sample::Sampler;
use support::deg;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

/// θ = (0, 60, −60, −60, 0)°, the teachbox's home: p = −60°.
const HOME: [f64; 5] = [0.0, 60.0, -60.0, -60.0, 0.0];
/// The TCP must stay (P, R) or move exactly along a (TOOL) to this, mm.
const TCP_TOL_MM: f64 = 1e-9;
/// FK of a target against the frame asked for: TCP (mm) and rotation elements.
const FRAME_TOL_MM: f64 = 1e-6;
const FRAME_TOL_ROT: f64 = 1e-9;

fn robot() -> Robot {
    Robot::default()
}

fn tcp(j: &Joints) -> DVec3 {
    robot().forward(j).translation
}

/// p = θ2 + θ3 + θ4, radians.
fn pitch(j: &Joints) -> f64 {
    j.tool_elevation_rad()
}

/// FK(target) against the frame asked for: (TCP distance mm, largest rotation element).
fn miss(jog: &PoseJog) -> (f64, f64) {
    let reached = robot().forward(&jog.target);
    (
        (reached.translation - jog.frame_target.translation).length(),
        max_abs_difference(&reached.matrix3, &jog.frame_target.matrix3),
    )
}

/// Every property of a successful pose jog by `amount` (deg or mm) from `from`.
#[track_caller]
fn check_jog(from: &Joints, key: PoseKey, amount: f64, jog: &PoseJog, what: &str) {
    let (dp, dr) = miss(jog);
    assert!(
        dp <= FRAME_TOL_MM && dr <= FRAME_TOL_ROT,
        "{what}: FK misses the frame by {dp:e} mm, {dr:e}"
    );
    let (s, t) = (from.rad(), jog.target.rad());
    assert_eq!(s[0], t[0], "{what}: the waist is kept exactly");
    robot()
        .limits
        .check(&jog.target)
        .expect("within the ranges");
    let before = robot().forward(from);
    let after = robot().forward(&jog.target);
    match key {
        PoseKey::Pitch => {
            let turned = pitch(&jog.target) - pitch(from);
            assert!(
                (turned - amount.to_radians()).abs() < 1e-12,
                "{what}: p turned by {}°",
                turned.to_degrees()
            );
            assert_eq!(s[4], t[4], "{what}: r kept");
            assert!(
                (after.translation - before.translation).length() < TCP_TOL_MM,
                "{what}: the TCP moved"
            );
        }
        PoseKey::Roll => {
            assert_eq!(s[..4], t[..4], "{what}: only θ5 moves");
            assert!((t[4] - s[4] - amount.to_radians()).abs() < 1e-12, "{what}");
        }
        PoseKey::Tool => {
            let moved = after.translation - before.translation;
            assert!(
                (moved - before.matrix3.z_axis * amount).length() < TCP_TOL_MM,
                "{what}: the TCP moved by {moved}, not {amount} mm along a"
            );
            assert!(
                max_abs_difference(&after.matrix3, &before.matrix3) < 1e-12,
                "{what}: the orientation changed"
            );
            assert!((pitch(&jog.target) - pitch(from)).abs() < 1e-12, "{what}");
            assert_eq!(s[4], t[4], "{what}: r kept");
        }
    }
}

#[test]
fn pitch_keeps_the_tcp_and_turns_p_by_exactly_the_step() {
    for (start, step) in [
        (HOME, 10.0),
        (HOME, -5.0),
        ([0.0, 60.0, -60.0, -60.0, 15.0], 1.0),
        ([-40.0, 70.0, -45.0, -20.0, -100.0], 2.5),
        ([120.0, 30.0, -80.0, 45.0, 170.0], 3.0),
    ] {
        let from = deg(start);
        let jog = plan_pose_jog(&robot(), &from, PoseKey::Pitch, step)
            .unwrap_or_else(|e| panic!("{start:?} {step}: {e}"));
        check_jog(
            &from,
            PoseKey::Pitch,
            step,
            &jog,
            &format!("{start:?} p{step:+}"),
        );
    }
    // Each sampled start pitched by most of its free range both ways.
    let mut rng = Sampler::new(0x0917_c401);
    let l = robot().limits;
    let mut tried = 0;
    while tried < 40 {
        let from = Joints::from_rad(std::array::from_fn(|i| {
            rng.range(l.min_rad[i], l.max_rad[i])
        }))
        .unwrap();
        for toward in [40.0, -40.0] {
            let free = free_step(&from, PoseKey::Pitch, toward);
            if free.abs() > 1.0 {
                tried += 1;
                let step = 0.9 * free;
                let jog = plan_pose_jog(&robot(), &from, PoseKey::Pitch, step).unwrap();
                check_jog(
                    &from,
                    PoseKey::Pitch,
                    step,
                    &jog,
                    &format!("{:?} p{step:+}", from.deg()),
                );
            }
        }
    }
}

#[test]
fn roll_changes_only_theta5() {
    for (start, step) in [
        (HOME, 30.0),
        ([0.0, 60.0, -60.0, -60.0, 15.0], -195.0),
        ([10.0, 30.0, 0.0, -30.0, 0.0], 5.0),
        ([-150.0, -30.0, -90.0, -90.0, 180.0], -360.0),
    ] {
        let from = deg(start);
        let jog = plan_pose_jog(&robot(), &from, PoseKey::Roll, step)
            .unwrap_or_else(|e| panic!("{start:?} {step}: {e}"));
        check_jog(
            &from,
            PoseKey::Roll,
            step,
            &jog,
            &format!("{start:?} r{step:+}"),
        );
    }
}

#[test]
fn tool_moves_the_tcp_along_a_and_keeps_the_rotation() {
    for (start, step) in [
        (HOME, 20.0),
        (HOME, -30.0),
        ([35.0, 70.0, -50.0, -40.0, 30.0], 12.0),
        // Tool vertical (p = −90°): the TCP moves straight down.
        ([0.0, 50.0, -70.0, -70.0, 20.0], 15.0),
    ] {
        let from = deg(start);
        let jog = plan_pose_jog(&robot(), &from, PoseKey::Tool, step)
            .unwrap_or_else(|e| panic!("{start:?} {step}: {e}"));
        check_jog(
            &from,
            PoseKey::Tool,
            step,
            &jog,
            &format!("{start:?} tool{step:+}"),
        );
    }
}

#[test]
fn zero_and_tiny_steps_from_on_bound_starts_are_accepted() {
    let l = robot().limits;
    let mut starts = vec![
        deg([150.0, 100.0, 0.0, -45.0, 0.0]),
        deg([-150.0, -30.0, -90.0, -90.0, -180.0]),
        deg([0.0, 30.0, 0.0, 90.0, 180.0]),
        deg([0.0, 60.0, -60.0, -60.0, 180.0]),
        // The wrist exactly over the waist axis, tool up.
        deg([0.0, 90.0, 0.0, 0.0, 0.0]),
    ];
    let mut rng = Sampler::new(0x9051_7106);
    for _ in 0..200 {
        starts.push(rng.joints_on_bounds(&l));
    }
    for from in starts {
        for key in PoseKey::ALL {
            let zero = plan_pose_jog(&robot(), &from, *key, 0.0)
                .unwrap_or_else(|e| panic!("{:?} {key} 0: {e}", from.deg()));
            assert_eq!(
                zero.target,
                from,
                "{:?} {key}: a zero step is no move",
                from.deg()
            );
            // A tiny step either moves as asked or is refused for the joint it pushes out.
            for tiny in [1e-9, -1e-9] {
                match plan_pose_jog(&robot(), &from, *key, tiny) {
                    Ok(jog) => {
                        let what = format!("{:?} {key} {tiny:e}", from.deg());
                        check_jog(&from, *key, tiny, &jog, &what);
                    }
                    Err(Refusal::JointOutOfLimit { limit }) => {
                        let [lo, hi] = l.range_deg(limit.joint - 1);
                        let on = from.deg()[limit.joint - 1];
                        assert!(
                            (on - lo).abs() < 1e-6 || (on - hi).abs() < 1e-6,
                            "{:?} {key} {tiny:e}: J{} refused off its bound ({on})",
                            from.deg(),
                            limit.joint
                        );
                    }
                    Err(Refusal::Unreachable { .. } | Refusal::OtherWaistBranchOnly { .. }) => {}
                    Err(other) => panic!("{:?} {key} {tiny:e}: {other}", from.deg()),
                }
            }
        }
    }
}

#[test]
fn refusals_name_the_limit() {
    let r = robot();
    assert_eq!(
        plan_pose_jog(&r, &deg(HOME), PoseKey::Tool, f64::INFINITY),
        Err(Refusal::NotFinite {
            what: Quantity::Step
        })
    );
    assert!(matches!(
        plan_pose_jog(&r, &deg([0.0, 60.0, -60.0, 95.0, 0.0]), PoseKey::Pitch, 1.0),
        Err(Refusal::StartOutOfLimit { limit }) if limit.joint == 4
    ));
    // Roll past +180°: J5, with the value asked for.
    let Err(Refusal::JointOutOfLimit { limit }) = plan_pose_jog(
        &r,
        &deg([0.0, 60.0, -60.0, -60.0, 175.0]),
        PoseKey::Roll,
        10.0,
    ) else {
        panic!("roll past 180° accepted")
    };
    assert_eq!(limit.joint, 5);
    assert!(
        (limit.value_deg - 185.0).abs() < 1e-9,
        "{}",
        limit.value_deg
    );
    // Tool far out: the reach.
    assert!(matches!(
        plan_pose_jog(&r, &deg(HOME), PoseKey::Tool, 500.0),
        Err(Refusal::Unreachable { .. })
    ));
}

/// The largest step (degrees, signed like `toward`) of `key` from `from` that is not refused, by
/// bisection.
fn free_step(from: &Joints, key: PoseKey, toward: f64) -> f64 {
    let (mut lo, mut hi) = (0.0, toward);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if plan_pose_jog(&robot(), from, key, mid).is_ok() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

#[test]
fn pitch_from_home_is_limited_by_j4_below_and_j3_above() {
    // From home (p = −60°, TCP held at (377.5, 0, 254.3)) the wrist point swings on a circle of
    // 215 mm about the TCP: pitching down, J4 reaches −90° at p ≈ −70.9°; pitching up, the elbow
    // folds and J3 reaches −90° at p ≈ −44.4°. p = −150° is far beyond: the wrist point would be
    // 574.7 mm from the shoulder, out of reach.
    let r = robot();
    let home = deg(HOME);
    let down = free_step(&home, PoseKey::Pitch, -30.0);
    let up = free_step(&home, PoseKey::Pitch, 30.0);
    assert!((down + 10.905).abs() < 1e-3, "down to p = {}", -60.0 + down);
    assert!((up - 15.638).abs() < 1e-3, "up to p = {}", -60.0 + up);
    let at_down = plan_pose_jog(&r, &home, PoseKey::Pitch, down)
        .unwrap()
        .target;
    assert!(
        (at_down.deg()[3] + 90.0).abs() < 1e-6,
        "{:?}",
        at_down.deg()
    );
    let at_up = plan_pose_jog(&r, &home, PoseKey::Pitch, up).unwrap().target;
    assert!((at_up.deg()[2] + 90.0).abs() < 1e-6, "{:?}", at_up.deg());
    for (step, joint) in [(-11.0, 4), (-12.0, 4), (16.0, 3), (90.0, 3)] {
        match plan_pose_jog(&r, &home, PoseKey::Pitch, step) {
            Err(Refusal::JointOutOfLimit { limit }) => {
                assert_eq!(limit.joint, joint, "p{step:+}: {limit}");
            }
            other => panic!("p{step:+}: {other:?}"),
        }
    }
    match plan_pose_jog(&r, &home, PoseKey::Pitch, -90.0) {
        Err(Refusal::Unreachable {
            wrist_distance_mm, ..
        }) => assert!(
            (wrist_distance_mm - 574.68).abs() < 0.01,
            "{wrist_distance_mm}"
        ),
        other => panic!("p −150°: {other:?}"),
    }
}

#[test]
fn a_pitch_that_needs_j4_a_full_turn_round_is_refused_naming_j4() {
    // From home (p = −60°), −355° asks for p = −415°: the orientation of p = −55°, which the IK
    // alone would give (the tool turned up by 5°, the other way round). Refused with the J4 it
    // needs; so is a full turn (the IK gives the start back).
    for step in [-355.0, 360.0, -360.0] {
        match plan_pose_jog(&robot(), &deg(HOME), PoseKey::Pitch, step) {
            Err(Refusal::JointOutOfLimit { limit }) => {
                assert_eq!(limit.joint, 4, "{limit}");
                assert!(limit.value_deg.abs() > 200.0, "{limit}");
            }
            other => panic!("p{step:+}: {other:?}"),
        }
    }
}

/// A pose with the TCP on the waist axis: θ2 = 90°, θ3 = −30° (the wrist point 80 mm in front of
/// the axis) and the tool pointing back up over it, φ = acos(−80/215).
fn tcp_on_the_axis(waist_deg: f64) -> Joints {
    let wrist_r = 160.0 * 60f64.to_radians().cos();
    let phi = (-wrist_r / 215.0).acos().to_degrees();
    deg([waist_deg, 90.0, -30.0, phi - 60.0, 10.0])
}

#[test]
fn tool_across_and_onto_the_waist_axis_keeps_the_waist() {
    let r = robot();
    for waist in [0.0, 150.0, -150.0, 37.0] {
        // φ = 110°: the tool points up and back over the axis; the TCP is 10.83 mm in front of it
        // and reaches the axis after 31.67 mm along a.
        let from = deg([waist, 100.0, -60.0, 70.0, 20.0]);
        let s = r.forward(&from);
        let radius = s.translation.truncate().length();
        let a = s.matrix3.z_axis;
        let onto = radius / a.truncate().length();
        assert!(
            (radius - 10.83).abs() < 0.01 && (onto - 31.67).abs() < 0.01,
            "{radius} {onto}"
        );
        for step in [onto, onto + 1e-9, onto - 1e-9, 40.0, 50.0] {
            let what = format!("θ1 = {waist}°, tool +{step}");
            let jog = plan_pose_jog(&r, &from, PoseKey::Tool, step)
                .unwrap_or_else(|e| panic!("{what}: {e}"));
            check_jog(&from, PoseKey::Tool, step, &jog, &what);
            // Beyond the axis the TCP lies behind it: p⁰ points away from the arm.
            let p0 = tcp(&jog.target).truncate();
            let facing = glam::DVec2::from_angle(from.get(0));
            if step > onto + 1e-6 {
                assert!(p0.dot(facing) < 0.0, "{what}: {p0}");
            }
        }
        // And back again from beyond the axis: the start is reached.
        let beyond = plan_pose_jog(&r, &from, PoseKey::Tool, 50.0)
            .unwrap()
            .target;
        let back = plan_pose_jog(&r, &beyond, PoseKey::Tool, -50.0)
            .unwrap()
            .target;
        assert!(support::joint_gap(&back, &from) < 1e-9, "{:?}", back.deg());
    }
    // The TCP exactly on the axis: P, R and TOOL from there keep θ1 (it comes from a⁰).
    for waist in [0.0, 120.0, -90.0] {
        let from = tcp_on_the_axis(waist);
        assert!(tcp(&from).truncate().length() < 1e-9);
        for (key, step) in [
            (PoseKey::Pitch, 3.0),
            (PoseKey::Pitch, -3.0),
            (PoseKey::Roll, 40.0),
            (PoseKey::Tool, 10.0),
            (PoseKey::Tool, -10.0),
        ] {
            let what = format!("TCP on the axis at θ1 = {waist}°, {key}{step:+}");
            let jog = plan_pose_jog(&r, &from, key, step).unwrap_or_else(|e| panic!("{what}: {e}"));
            check_jog(&from, key, step, &jog, &what);
        }
    }
    // Tool vertical with the TCP on the axis (the reduction): TOOL moves it along the axis, θ1
    // kept. With the elbow down the wrist point can be over the axis only 372.1…380 mm above the
    // shoulder (θ2 ≤ 100°): from θ2 = 100° the TCP goes up 7.9 mm at most, and not down at all.
    let t3 = (-(220.0 * 100f64.to_radians().cos()) / 160.0)
        .acos()
        .to_degrees()
        - 100.0;
    let up = deg([30.0, 100.0, t3, 90.0 - 100.0 - t3, 10.0]);
    assert!(tcp(&up).truncate().length() < 1e-9);
    for step in [0.5, 5.0, 7.8] {
        let jog = plan_pose_jog(&r, &up, PoseKey::Tool, step).unwrap();
        check_jog(
            &up,
            PoseKey::Tool,
            step,
            &jog,
            &format!("tool up over the axis, +{step}"),
        );
    }
    assert!(matches!(
        plan_pose_jog(&r, &up, PoseKey::Tool, 8.0),
        Err(Refusal::Unreachable { .. })
    ));
    assert!(matches!(
        plan_pose_jog(&r, &up, PoseKey::Tool, -1.0),
        Err(Refusal::JointOutOfLimit { limit }) if limit.joint == 2
    ));
}

/// Starts on the singular sets: a straight elbow (θ3 = 0), the wrist point or the TCP over the
/// waist axis, a vertical tool (p = ±90°), and on joint bounds.
fn singular_starts(rng: &mut Sampler) -> Vec<(String, Joints)> {
    let l = robot().limits;
    let mut starts = Vec::new();
    let any = |rng: &mut Sampler, i: usize| rng.range(l.min_rad[i], l.max_rad[i]).to_degrees();
    for _ in 0..40 {
        let (t1, t5) = (any(rng, 0), any(rng, 4));
        // Straight elbow.
        let t2 = any(rng, 1);
        starts.push(("straight elbow", [t1, t2, 0.0, any(rng, 3), t5]));
        // The wrist point over the axis: 220·cos θ2 + 160·cos(θ2 + θ3) = 0 needs θ2 ≥ 90°.
        let t2 = rng.range(90.0, 100.0);
        let t3 = (-(220.0 * t2.to_radians().cos()) / 160.0)
            .acos()
            .to_degrees()
            - t2;
        starts.push(("wrist over the axis", [t1, t2, t3, any(rng, 3), t5]));
        // The TCP over the axis: cos φ = −r_w/215.
        let (t2, t3) = (rng.range(60.0, 100.0), rng.range(-90.0, 0.0));
        let r_w = 220.0 * t2.to_radians().cos() + 160.0 * (t2 + t3).to_radians().cos();
        if r_w.abs() <= 215.0 {
            let phi = rng.sign() * (-r_w / 215.0).acos().to_degrees();
            starts.push(("TCP over the axis", [t1, t2, t3, phi - t2 - t3, t5]));
        }
        // Vertical tool.
        let (t2, t3) = (any(rng, 1), any(rng, 2));
        let phi = rng.pick(&[90.0, -90.0]);
        starts.push(("vertical tool", [t1, t2, t3, phi - t2 - t3, t5]));
    }
    let mut out: Vec<(String, Joints)> = starts
        .into_iter()
        .filter(|(_, d)| robot().limits.check(&deg(*d)).is_ok())
        .map(|(what, d)| (what.to_string(), deg(d)))
        .collect();
    for _ in 0..40 {
        out.push(("on bounds".into(), rng.joints_on_bounds(&l)));
    }
    out
}

#[test]
fn pose_jogs_from_the_singular_sets_reach_their_frames() {
    let mut rng = Sampler::new(0x5106_0501);
    let starts = singular_starts(&mut rng);
    assert!(starts.len() > 120, "{}", starts.len());
    let (mut moved, mut refused) = (0, 0);
    for (what, from) in &starts {
        for (key, step) in [
            (PoseKey::Pitch, 0.5),
            (PoseKey::Pitch, -5.0),
            (PoseKey::Roll, 7.0),
            (PoseKey::Roll, -0.25),
            (PoseKey::Tool, 2.0),
            (PoseKey::Tool, -20.0),
        ] {
            let what = format!("{what} {:?} {key}{step:+}", from.deg());
            match plan_pose_jog(&robot(), from, key, step) {
                Ok(jog) => {
                    check_jog(from, key, step, &jog, &what);
                    moved += 1;
                }
                Err(
                    Refusal::Unreachable { .. }
                    | Refusal::JointOutOfLimit { .. }
                    | Refusal::OtherWaistBranchOnly { .. },
                ) => refused += 1,
                Err(other) => panic!("{what}: {other}"),
            }
        }
    }
    assert!(moved > refused, "{moved} moved, {refused} refused");
}

#[cfg(not(target_arch = "wasm32"))]
mod properties {
    use super::*;
    use proptest::prelude::*;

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

    fn key_and_step() -> impl Strategy<Value = (PoseKey, f64)> {
        prop_oneof![
            (-40.0..40.0f64).prop_map(|d| (PoseKey::Pitch, d)),
            (-1.0..1.0f64).prop_map(|d| (PoseKey::Pitch, d)),
            (-200.0..200.0f64).prop_map(|d| (PoseKey::Roll, d)),
            (-150.0..150.0f64).prop_map(|d| (PoseKey::Tool, d)),
            (-1.0..1.0f64).prop_map(|d| (PoseKey::Tool, d)),
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig { cases: 4000, ..ProptestConfig::default() })]

        #[test]
        fn a_successful_pose_jog_reaches_the_frame_asked_for(
            from in in_limit_joints(),
            (key, step) in key_and_step(),
        ) {
            match plan_pose_jog(&robot(), &from, key, step) {
                Ok(jog) => check_jog(&from, key, step, &jog, &format!("{:?} {key}{step:+}", from.deg())),
                Err(Refusal::Unreachable { .. } | Refusal::JointOutOfLimit { .. } | Refusal::OtherWaistBranchOnly { .. }) => {}
                Err(other) => prop_assert!(false, "{:?} {key}{step:+}: {other}", from.deg()),
            }
        }
    }
}

// ---- Hold-to-jog of the pose keys ----

/// Relative slack on the limits (rounding of the sampled differences).
const LIMIT_SLACK: f64 = 1e-6;

/// The teachbox's hold settings at `override_percent` (its defaults: 50 mm/s, 200 mm/s², half
/// of each joint's speed).
fn settings(override_percent: f64) -> HoldSettings {
    let k = override_percent / 100.0;
    HoldSettings {
        limits: MotionLimits::default().scaled(override_percent),
        tcp_speed_mm_s: 50.0 * k,
        tcp_accel_mm_s2: 200.0 * k * k,
        joint_speed_fraction: 0.5,
        table: rm501_teachbox::workspace::TableLimit::default(),
    }
}

/// What one hold did: the joints every period (from the start), how it ended, and the stop
/// `predicted_stop` foretold at the release.
struct Held {
    joints: Vec<Joints>,
    end: HoldEnd,
    predicted: Option<Joints>,
}

/// Holds `path` in the direction of `sign` for `hold_secs`, releases, and runs to rest.
fn hold(start: Joints, path: HoldPath, sign: f64, override_percent: f64, hold_secs: f64) -> Held {
    let r = robot();
    let mut jog = HoldJog::new(path, sign, settings(override_percent));
    let periods = (hold_secs / HOLD_PERIOD_SECS).round() as usize;
    let mut joints = vec![start];
    let mut predicted = None;
    for k in 0.. {
        assert!(k < periods + 100_000, "the hold ends");
        let at = *joints.last().unwrap();
        if k == periods {
            predicted = Some(jog.predicted_stop(&r, &at));
            jog.releasing = true;
        }
        match jog.advance(&r, &at) {
            HoldStep::Moved {
                joints: next, ik, ..
            } => {
                assert!(ik.is_some(), "a pose hold reports the IK of its increment");
                joints.push(next);
            }
            HoldStep::Ended(end) => {
                return Held {
                    joints,
                    end,
                    predicted: predicted.filter(|_| k >= periods),
                };
            }
        }
    }
    unreachable!()
}

/// Every joint's speed and acceleration at the control period, from rest to rest.
#[track_caller]
fn check_limits(held: &Held, override_percent: f64, what: &str) {
    let limits = MotionLimits::default().scaled(override_percent);
    let h = HOLD_PERIOD_SECS;
    let q: Vec<[f64; JOINT_COUNT]> = held.joints.iter().map(Joints::rad).collect();
    let mut v = vec![[0.0; JOINT_COUNT]];
    v.extend(
        q.windows(2)
            .map(|w| std::array::from_fn(|i| (w[1][i] - w[0][i]) / h)),
    );
    v.push([0.0; JOINT_COUNT]);
    for (k, pair) in v.windows(2).enumerate() {
        for (i, (&v0, &v1)) in pair[0].iter().zip(&pair[1]).enumerate() {
            let v_max = limits.max_speed_rad_s[i] * (1.0 + LIMIT_SLACK);
            let a_max = limits.max_accel_rad_s2[i] * (1.0 + LIMIT_SLACK);
            assert!(
                v1.abs() <= v_max,
                "{what}: period {k}: J{} at {:.3}°/s",
                i + 1,
                v1.abs().to_degrees()
            );
            assert!(
                (v1 - v0).abs() / h <= a_max,
                "{what}: period {k} of {}: J{} at {:.3}°/s² > {:.3}°/s²",
                v.len() - 1,
                i + 1,
                ((v1 - v0).abs() / h).to_degrees(),
                a_max.to_degrees()
            );
        }
    }
}

#[test]
fn a_pitch_hold_keeps_the_tcp_and_brakes_before_j4() {
    let home = deg(HOME);
    let held = hold(home, HoldPath::Pose(PoseKey::Pitch), -1.0, 100.0, 30.0);
    check_limits(&held, 100.0, "home −P");
    for j in &held.joints {
        assert!((tcp(j) - tcp(&home)).length() < TCP_TOL_MM, "{:?}", j.deg());
        assert_eq!((j.get(0), j.get(4)), (home.get(0), home.get(4)));
    }
    let HoldEnd::Blocked(Refusal::JointOutOfLimit { limit }) = &held.end else {
        panic!("{:?}", held.end)
    };
    assert_eq!(limit.joint, 4, "{limit}");
    // It stopped within a hair of the bound (J4 ≥ −90°; p ≈ −70.9°).
    let last = held.joints.last().unwrap().deg();
    assert!(last[3] >= -90.0 - 1e-9 && last[3] < -89.9, "{last:?}");
    assert!(
        (last[1] + last[2] + last[3] + 70.905).abs() < 0.05,
        "{last:?}"
    );
    // Pitching up from home the elbow folds onto J3's bound.
    let held = hold(home, HoldPath::Pose(PoseKey::Pitch), 1.0, 100.0, 30.0);
    check_limits(&held, 100.0, "home +P");
    let HoldEnd::Blocked(Refusal::JointOutOfLimit { limit }) = &held.end else {
        panic!("{:?}", held.end)
    };
    assert_eq!(limit.joint, 3, "{limit}");
    let last = held.joints.last().unwrap().deg();
    assert!(last[2] >= -90.0 - 1e-9 && last[2] < -89.9, "{last:?}");
}

#[test]
fn a_pitch_hold_turns_the_tool_at_half_the_slowest_joints_speed() {
    // J2…J4 move: the slowest is J2 (40°/s), so the tool turns at 20°/s at most — less where
    // a joint's rate per degree of pitch is above 1.
    let home = deg(HOME);
    let held = hold(home, HoldPath::Pose(PoseKey::Pitch), 1.0, 100.0, 0.5);
    let rates: Vec<f64> = held
        .joints
        .windows(2)
        .map(|w| (pitch(&w[1]) - pitch(&w[0])).abs().to_degrees() / HOLD_PERIOD_SECS)
        .collect();
    let fastest = rates.iter().copied().fold(0.0, f64::max);
    assert!(
        fastest <= 20.0 * (1.0 + 1e-9) && fastest > 5.0,
        "{fastest}°/s"
    );
    assert!(matches!(held.end, HoldEnd::Released), "{:?}", held.end);
}

#[test]
fn a_roll_hold_moves_j5_only_and_stops_before_its_bound() {
    let from = deg([0.0, 60.0, -60.0, -60.0, 150.0]);
    let held = hold(from, HoldPath::Pose(PoseKey::Roll), 1.0, 100.0, 10.0);
    check_limits(&held, 100.0, "+R to 180°");
    for j in &held.joints {
        assert_eq!(j.rad()[..4], from.rad()[..4]);
    }
    let HoldEnd::Blocked(Refusal::JointOutOfLimit { limit }) = &held.end else {
        panic!("{:?}", held.end)
    };
    assert_eq!(limit.joint, 5);
    let last = held.joints.last().unwrap().deg()[4];
    assert!(last <= 180.0 && last > 179.9, "{last}");
    // At most 40°/s: half of J5's 80°/s.
    let fastest = held
        .joints
        .windows(2)
        .map(|w| (w[1].get(4) - w[0].get(4)).abs().to_degrees() / HOLD_PERIOD_SECS)
        .fold(0.0, f64::max);
    assert!((fastest - 40.0).abs() < 1e-6, "{fastest}");
}

#[test]
fn a_tool_hold_runs_along_a_into_the_reach_and_across_the_axis() {
    let home = deg(HOME);
    let held = hold(home, HoldPath::Pose(PoseKey::Tool), 1.0, 100.0, 20.0);
    check_limits(&held, 100.0, "home +TOOL");
    let (s, a) = (
        robot().forward(&home),
        robot().forward(&home).matrix3.z_axis,
    );
    for j in &held.joints {
        let f = robot().forward(j);
        let off = (f.translation - s.translation).cross(a).length();
        assert!(off < 1e-6, "off the line along a by {off} mm");
        assert!(max_abs_difference(&f.matrix3, &s.matrix3) < 1e-9);
    }
    assert!(
        matches!(held.end, HoldEnd::Blocked(Refusal::Unreachable { .. })),
        "{:?}",
        held.end
    );
    // Across the waist axis (the tool pointing up and back over it): θ1 stays.
    let from = deg([-150.0, 100.0, -60.0, 70.0, 20.0]);
    let held = hold(from, HoldPath::Pose(PoseKey::Tool), 1.0, 100.0, 1.2);
    check_limits(&held, 100.0, "TOOL across the axis");
    let last = held.joints.last().unwrap();
    assert!(
        tcp(last)
            .truncate()
            .dot(glam::DVec2::from_angle(from.get(0)))
            < 0.0,
        "crossed the axis: {:?}",
        last.deg()
    );
    assert!(held.joints.iter().all(|j| j.get(0) == from.get(0)));
}

#[test]
fn the_predicted_stop_of_a_pose_hold_is_where_it_stops() {
    for (path, start) in [
        (HoldPath::Pose(PoseKey::Pitch), HOME),
        (HoldPath::Pose(PoseKey::Roll), HOME),
        (HoldPath::Pose(PoseKey::Tool), HOME),
    ] {
        let held = hold(deg(start), path, -1.0, 70.0, 0.4);
        assert!(
            matches!(held.end, HoldEnd::Released),
            "{path:?}: {:?}",
            held.end
        );
        let predicted = held.predicted.expect("released while moving");
        assert_eq!(&predicted, held.joints.last().unwrap(), "{path:?}");
        check_limits(&held, 70.0, &format!("{path:?}"));
    }
}

/// Pose holds sampled: 300 natively (`POSE_HOLD_CASES=5000` for the long run), 12 in the browser.
#[cfg(not(target_arch = "wasm32"))]
fn hold_samples() -> usize {
    std::env::var("POSE_HOLD_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(300)
}
#[cfg(target_arch = "wasm32")]
fn hold_samples() -> usize {
    12
}

#[test]
fn pose_holds_obey_every_joint_limit_for_any_key_override_and_release() {
    let mut rng = Sampler::new(0x0b01_d501);
    let l = robot().limits;
    for case in 0..hold_samples() {
        // Starts in range, on bounds too: J3's maximum is the straight elbow θ3 = 0 (and within
        // 10⁻⁶° of it), where θ3 grows as √(distance from the stretch).
        let start = rng.joints_on_bounds(&l);
        let key = rng.pick(PoseKey::ALL);
        let sign = rng.sign();
        let (any_override, short, long) = (
            rng.range(1.0, 100.0),
            rng.range(0.0, 1.0),
            rng.range(1.0, 20.0),
        );
        let override_percent = rng.pick(&[100.0, 50.0, 10.0, any_override]);
        let hold_secs = rng.pick(&[0.01, 0.1, short, long]);
        let what = format!(
            "case {case}: from {:?} {key}{sign:+} at {override_percent:.1} % for {hold_secs:.2} s",
            start.deg()
        );
        let held = hold(
            start,
            HoldPath::Pose(key),
            sign,
            override_percent,
            hold_secs,
        );
        check_limits(&held, override_percent, &what);
        if let Some(predicted) = held.predicted {
            assert_eq!(&predicted, held.joints.last().unwrap(), "{what}");
        }
        // The TCP held by P and R; every pose on the way within the ranges.
        for j in &held.joints {
            l.check(j).unwrap_or_else(|e| panic!("{what}: {e}"));
            if key != PoseKey::Tool {
                assert!((tcp(j) - tcp(&start)).length() < 1e-6, "{what}");
            }
        }
    }
}
