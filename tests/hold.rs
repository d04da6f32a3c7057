//! Hold-to-jog under every joint's speed and acceleration limit (issue 6, item 6), sampled at the
//! control period: any key, direction, override, start pose and release time, including holds that
//! run into a joint limit or the edge of the reach. Runs natively and as wasm in Chromium from the
//! same bodies (a small deterministic sampler instead of proptest).

mod support;

use rm501_teachbox::correction::Axis;
use rm501_teachbox::hold::HOLD_PERIOD_SECS;
use rm501_teachbox::kinematics::{JOINT_COUNT, Joints, Robot};
use rm501_teachbox::pose_jog::PoseKey;
use rm501_teachbox::teachbox::{Command, JogKey, Status, Teachbox};
use support::deg;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// Relative slack on the limits (rounding of the sampled differences).
const LIMIT_SLACK: f64 = 1e-6;

/// Sampled holds: 1500 natively (`HOLD_CASES=12000` for the long run), 25 in the browser.
#[cfg(not(target_arch = "wasm32"))]
fn cases() -> usize {
    std::env::var("HOLD_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(1500)
}
#[cfg(target_arch = "wasm32")]
fn cases() -> usize {
    25
}

/// splitmix64: a tiny deterministic generator, the same on every platform.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn pick<T: Copy>(&mut self, items: &[T]) -> T {
        items[(self.next() % items.len() as u64) as usize]
    }
}

/// A start within the ranges: each joint exactly on its minimum or maximum with 10 % each, within
/// 10⁻⁶° inside one of them with 5 %, else anywhere in its range — so holds also start on bounds
/// and on the singular set: J3's maximum is the straight elbow θ3 = 0, and "inside" it θ3 within
/// 10⁻⁶° of 0.
fn random_in_limits(rng: &mut Rng) -> Joints {
    let l = Robot::default().limits;
    Joints::from_rad(std::array::from_fn(|i| match rng.next() % 20 {
        0 | 1 => l.min_rad[i],
        2 | 3 => l.max_rad[i],
        4 => {
            let hair = rng.unit() * 1e-6_f64.to_radians();
            if rng.next().is_multiple_of(2) {
                l.min_rad[i] + hair
            } else {
                l.max_rad[i] - hair
            }
        }
        _ => rng.range(l.min_rad[i], l.max_rad[i]),
    }))
    .unwrap()
}

/// What one hold did, sampled every control period.
struct Trace {
    joints: Vec<Joints>,
    status: Option<Status>,
}

/// Holds `key` for `hold_secs` at `override_percent` from `start`, releases, and runs to rest.
fn run_hold(start: Joints, key: JogKey, sign: f64, override_percent: f64, hold_secs: f64) -> Trace {
    // The joint limits alone (the table's own test is below).
    let mut tb = Teachbox::new(rm501_teachbox::teachbox::TeachboxConfig {
        table: rm501_teachbox::workspace::TableLimit::NONE,
        ..Default::default()
    });
    tb.handle(Command::MoveToDeg(start.deg())).unwrap();
    tb.step(1e6);
    assert!(!tb.is_moving());
    tb.handle(Command::SetOverride(override_percent)).unwrap();
    tb.handle(Command::HoldStart { key, sign }).unwrap();
    let mut joints = vec![tb.joints()];
    let periods = (hold_secs / HOLD_PERIOD_SECS).round() as usize;
    for k in 0.. {
        if k == periods {
            tb.handle(Command::HoldStop).unwrap();
        }
        if k > periods && !tb.is_moving() {
            break;
        }
        assert!(k < periods + 200_000, "the hold ends");
        tb.step(HOLD_PERIOD_SECS);
        joints.push(tb.joints());
    }
    Trace {
        joints,
        status: tb.snapshot().status,
    }
}

/// Checks every joint's speed and acceleration at the control period, from rest to rest.
#[track_caller]
fn check_limits(trace: &Trace, override_percent: f64, what: &str) {
    let limits = rm501_teachbox::motion::MotionLimits::default().scaled(override_percent);
    let h = HOLD_PERIOD_SECS;
    let q: Vec<[f64; JOINT_COUNT]> = trace.joints.iter().map(Joints::rad).collect();
    // Velocities between samples, with rest before the first and after the last.
    let mut v = vec![[0.0; JOINT_COUNT]];
    v.extend(
        q.windows(2)
            .map(|w| std::array::from_fn(|i| (w[1][i] - w[0][i]) / h)),
    );
    v.push([0.0; JOINT_COUNT]);
    for (k, pair) in v.windows(2).enumerate() {
        let (before, now) = (pair[0], pair[1]);
        for (i, (v0, v1)) in before.iter().zip(now).enumerate() {
            let speed = v1.abs();
            let accel = (v1 - v0).abs() / h;
            let v_max = limits.max_speed_rad_s[i] * (1.0 + LIMIT_SLACK);
            let a_max = limits.max_accel_rad_s2[i] * (1.0 + LIMIT_SLACK);
            assert!(
                speed <= v_max,
                "{what}: period {k}: J{} at {:.3}°/s > {:.3}°/s",
                i + 1,
                speed.to_degrees(),
                v_max.to_degrees()
            );
            assert!(
                accel <= a_max,
                "{what}: period {k} of {}: J{} at {:.3}°/s² > {:.3}°/s² (at {:?})",
                v.len() - 1,
                i + 1,
                accel.to_degrees(),
                a_max.to_degrees(),
                trace.joints[k.min(trace.joints.len() - 1)].deg()
            );
        }
    }
}

#[test]
fn a_hold_obeys_every_joint_limit_for_any_key_override_and_release() {
    let mut rng = Rng(0x5EED_0006);
    let keys = [
        JogKey::Axis(Axis::X),
        JogKey::Axis(Axis::Y),
        JogKey::Axis(Axis::Z),
        JogKey::Pose(PoseKey::Pitch),
        JogKey::Pose(PoseKey::Roll),
        JogKey::Pose(PoseKey::Tool),
        JogKey::Joint(0),
        JogKey::Joint(1),
        JogKey::Joint(2),
        JogKey::Joint(3),
        JogKey::Joint(4),
    ];
    for case in 0..cases() {
        let start = random_in_limits(&mut rng);
        let key = rng.pick(&keys);
        let sign = rng.pick(&[1.0, -1.0]);
        let any_override = rng.range(1.0, 100.0);
        let override_percent = rng.pick(&[100.0, 100.0, 50.0, 10.0, any_override]);
        // Long holds run into a joint limit or the edge of the reach and must brake for it.
        let (short, long, into_a_limit) = (
            rng.range(0.0, 0.5),
            rng.range(0.5, 3.0),
            rng.range(10.0, 40.0),
        );
        let hold_secs = rng.pick(&[0.01, 0.05, short, long, into_a_limit, into_a_limit]);
        let what = format!(
            "case {case}: from {:?} key {key:?} sign {sign} override {override_percent:.1} % hold {hold_secs:.2} s",
            start.deg()
        );
        let trace = run_hold(start, key, sign, override_percent, hold_secs);
        if std::env::var("HOLD_STATS").is_ok() {
            eprintln!(
                "{what}: {} periods, {:?}",
                trace.joints.len(),
                trace.status.as_ref().map(|s| s.message(Default::default()))
            );
        }
        check_limits(&trace, override_percent, &what);
    }
}

#[test]
fn release_after_one_second_of_y_from_home_brakes_within_limits() {
    // The example: from home, +y held 1 s then released (J1 decelerated at ~450°/s²).
    let trace = run_hold(
        rm501_teachbox::teachbox::HOME,
        JogKey::Axis(Axis::Y),
        1.0,
        100.0,
        1.0,
    );
    check_limits(&trace, 100.0, "home +y 1 s");
    assert!(
        trace.status.is_none(),
        "a plain release ends without a message: {:?}",
        trace.status
    );
}

#[test]
fn a_hold_into_the_reach_boundary_brakes_and_stops_with_the_message() {
    // The example: from (0, 80, −10, 20, 0) +x runs into the edge of the reach (J3 reached
    // 672°/s² and stopped at 2818°/s²).
    let trace = run_hold(
        deg([0.0, 80.0, -10.0, 20.0, 0.0]),
        JogKey::Axis(Axis::X),
        1.0,
        100.0,
        30.0,
    );
    check_limits(&trace, 100.0, "(0, 80, −10, 20, 0) +x into the reach");
    let Some(Status::HoldEnded { refusal }) = &trace.status else {
        panic!("{:?}", trace.status)
    };
    // The edge of the reach (the case): the refusal says how far beyond it the next step was.
    assert!(
        matches!(
            refusal,
            rm501_teachbox::refusal::Refusal::Unreachable { .. }
        ),
        "{refusal}"
    );
    // It stopped close to where the path ends (within a millimetre of the edge).
    let robot = Robot::default();
    let last = *trace.joints.last().unwrap();
    let further = rm501_teachbox::correction::plan_xyz_jog(&robot, &last, Axis::X, 1.0);
    assert!(
        further.is_err(),
        "stopped more than 1 mm before the edge: {:?}",
        last.deg()
    );
}

#[test]
fn a_hold_from_a_straight_elbow_obeys_j3_acceleration() {
    // Audit of issue 6 item 6: from θ3 = 0 exactly (and a hair below) a hold exceeded J3's
    // acceleration by up to ~19 %: θ3 ~ √(distance from the stretch), so its rate per millimetre
    // is unbounded there; starting, the increments must be far shorter than the path's ramp plans,
    // and braking must keep the path going while θ3 slows down. Every key that moves the wrist
    // point, both directions, released early (while θ3 is still at its acceleration limit), late
    // and not at all.
    let robot = Robot::default();
    for theta3 in [0.0, -4.776_235_219_026_814e-9, -1e-6] {
        for (start, key, sign) in [
            ([0.0, 45.0, theta3, -45.0, 0.0], JogKey::Axis(Axis::X), -1.0),
            ([0.0, 45.0, theta3, -45.0, 0.0], JogKey::Axis(Axis::Z), -1.0),
            (
                [30.0, 10.0, theta3, -80.0, 40.0],
                JogKey::Axis(Axis::Z),
                -1.0,
            ),
            (
                [30.0, 10.0, theta3, -80.0, 40.0],
                JogKey::Pose(PoseKey::Pitch),
                1.0,
            ),
            (
                [30.0, 10.0, theta3, -80.0, 40.0],
                JogKey::Pose(PoseKey::Tool),
                -1.0,
            ),
            // The audit's case (θ3 = −4.8·10⁻⁹°, +z at 50 %, released after 0.05 s).
            (
                [
                    27.105_493_086_045_083,
                    -21.448_724_684_097,
                    theta3,
                    -41.044_999_423_051_14,
                    -118.045_163_483_966_48,
                ],
                JogKey::Axis(Axis::Z),
                1.0,
            ),
        ] {
            for override_percent in [100.0, 50.0] {
                for hold_secs in [0.05, 0.3, 2.0] {
                    let what = format!(
                        "θ3 = {theta3:e}°: from {start:?} {key:?} {sign:+} at {override_percent} % for {hold_secs} s"
                    );
                    let trace = run_hold(deg(start), key, sign, override_percent, hold_secs);
                    check_limits(&trace, override_percent, &what);
                    // It did come out of the stretch (it does not creep for ever): θ3 turned
                    // and, for the keys that move the TCP, the TCP left.
                    if hold_secs >= 2.0 {
                        let last = trace.joints.last().unwrap();
                        assert!(last.deg()[2] < -1.0, "{what}: θ3 = {}", last.deg()[2]);
                        let moved = (robot.forward(last).translation
                            - robot.forward(&trace.joints[0]).translation)
                            .length();
                        let holds_tcp = key == JogKey::Pose(PoseKey::Pitch);
                        assert!(holds_tcp || moved > 5.0, "{what}: the TCP moved {moved} mm");
                    }
                }
            }
        }
    }
}

#[test]
fn a_hold_outwards_from_a_straight_elbow_stops_at_once_with_the_reach() {
    // Outwards from the stretch (+x, and ±y: sideways the wrist point leaves the reach too) the
    // path is blocked within the first probe: the arm does not move and the hold ends with the
    // reach as the reason.
    let start = deg([0.0, 45.0, 0.0, -45.0, 0.0]);
    for (axis, sign) in [(Axis::X, 1.0), (Axis::Y, 1.0), (Axis::Y, -1.0)] {
        let what = format!("{axis:?} {sign:+} from the stretch");
        let trace = run_hold(start, JogKey::Axis(axis), sign, 100.0, 1.0);
        check_limits(&trace, 100.0, &what);
        assert!(
            trace.joints.iter().all(|j| *j == start),
            "{what}: moved to {:?}",
            trace.joints.last().unwrap().deg()
        );
        let Some(Status::HoldEnded { refusal }) = &trace.status else {
            panic!("{what}: {:?}", trace.status)
        };
        assert!(
            matches!(
                refusal,
                rm501_teachbox::refusal::Refusal::Unreachable { .. }
            ),
            "{what}: {refusal}"
        );
    }
}

#[test]
fn a_joint_hold_brakes_onto_the_bound_and_says_so() {
    for (i, sign) in [(0, 1.0), (1, -1.0), (3, 1.0), (4, -1.0)] {
        let trace = run_hold(
            rm501_teachbox::teachbox::HOME,
            JogKey::Joint(i),
            sign,
            100.0,
            20.0,
        );
        check_limits(&trace, 100.0, &format!("J{} {sign}", i + 1));
        let last = trace.joints.last().unwrap().deg()[i];
        let [min, max] = Robot::default().limits.range_deg(i);
        let bound = if sign > 0.0 { max } else { min };
        assert!(
            (last - bound).abs() < 1e-6,
            "J{} stopped at {last}, bound {bound}",
            i + 1
        );
        let Some(Status::HoldAtLimit { limit }) = &trace.status else {
            panic!("{:?}", trace.status)
        };
        assert_eq!(limit.joint, i + 1);
    }
}

#[test]
fn a_long_hold_keeps_its_readouts_live() {
    // More trace points than the cap: the report still ends where the arm is.
    let mut tb = Teachbox::default();
    tb.handle(Command::SetOverride(3.0)).unwrap();
    tb.handle(Command::HoldStart {
        key: JogKey::Joint(4),
        sign: 1.0,
    })
    .unwrap();
    for _ in 0..6000 {
        tb.step(HOLD_PERIOD_SECS);
    }
    let state = tb.snapshot().ui_state();
    let plan = state.plan.unwrap();
    assert!(
        (plan.target_deg[4] - state.joints_deg[4]).abs() < 1e-12,
        "{} vs {}",
        plan.target_deg[4],
        state.joints_deg[4]
    );
    assert!(
        (plan.duration_secs - 60.0).abs() < 0.02,
        "{}",
        plan.duration_secs
    );
    assert!(plan.samples.len() <= rm501_teachbox::teachbox::MAX_HOLD_PATH_POINTS);
    let last_sample_t = plan.samples.last().unwrap()[0];
    assert!(
        last_sample_t > 59.0,
        "the plot covers the whole hold: {last_sample_t}"
    );
}

#[test]
fn slow_frames_still_move_the_hold_in_real_time() {
    // Frames of 0.25 s: the hold catches up in control periods (up to MAX_HOLD_CATCHUP_SECS).
    let mut fast = Teachbox::default();
    let mut slow = Teachbox::default();
    for tb in [&mut fast, &mut slow] {
        tb.handle(Command::HoldStart {
            key: JogKey::Joint(0),
            sign: 1.0,
        })
        .unwrap();
    }
    for _ in 0..400 {
        fast.step(HOLD_PERIOD_SECS);
    }
    for _ in 0..16 {
        slow.step(0.25);
    }
    assert!(
        support::joint_gap(&fast.joints(), &slow.joints()) < 1e-9,
        "{:?} vs {:?}",
        fast.joints().deg(),
        slow.joints().deg()
    );
}

#[test]
fn an_override_change_during_a_hold_takes_effect_with_the_next_hold() {
    // Review finding: dropping the override mid-hold braked with the lower deceleration (and then
    // ran on for seconds). A hold keeps the override of its start.
    let mut tb = Teachbox::default();
    tb.handle(Command::HoldStart {
        key: JogKey::Axis(Axis::Y),
        sign: 1.0,
    })
    .unwrap();
    let mut joints = vec![tb.joints()];
    for k in 0..600 {
        if k == 100 {
            tb.handle(Command::SetOverride(1.0)).unwrap();
        }
        if k == 300 {
            tb.handle(Command::HoldStop).unwrap();
        }
        tb.step(HOLD_PERIOD_SECS);
        joints.push(tb.joints());
        if k > 300 && !tb.is_moving() {
            break;
        }
    }
    assert!(!tb.is_moving(), "braked within 3 s of the release");
    let trace = Trace {
        joints,
        status: tb.snapshot().status,
    };
    check_limits(&trace, 100.0, "override dropped to 1 % mid-hold");
    assert!(trace.status.is_none(), "{:?}", trace.status);
    // The next hold runs at 1 %.
    let before = tb.joints();
    tb.handle(Command::HoldStart {
        key: JogKey::Joint(0),
        sign: 1.0,
    })
    .unwrap();
    for _ in 0..200 {
        tb.step(HOLD_PERIOD_SECS);
    }
    let moved = (tb.joints().deg()[0] - before.deg()[0]).abs();
    assert!(moved < 0.5, "1 % of J1's speed for 2 s: {moved}°");
}

#[test]
fn a_hold_brakes_before_the_table_and_says_so() {
    // Down along z, and J2 down: both stop with the TCP and the wrist on or above z = 0 (and a
    // clearance raises the floor), braking within the limits, with the `below_table` reason.
    for (start, key, sign, clearance) in [
        (
            [0.0, 20.0, -40.0, -70.0, 0.0],
            JogKey::Axis(Axis::Z),
            -1.0,
            0.0,
        ),
        ([0.0, 20.0, -40.0, -70.0, 0.0], JogKey::Joint(1), -1.0, 0.0),
        (
            [0.0, 60.0, -60.0, -60.0, 0.0],
            JogKey::Axis(Axis::Z),
            -1.0,
            120.0,
        ),
        ([0.0, 0.0, -40.0, 0.0, 0.0], JogKey::Joint(3), -1.0, 0.0),
    ] {
        let mut tb = Teachbox::default();
        tb.handle(Command::MoveToDeg(start)).unwrap();
        tb.step(1e6);
        tb.handle(Command::SetTableClearance(clearance)).unwrap();
        tb.handle(Command::HoldStart { key, sign }).unwrap();
        let geometry = Robot::default().geometry;
        let mut joints = vec![tb.joints()];
        for _ in 0..(40.0 / HOLD_PERIOD_SECS) as usize {
            tb.step(HOLD_PERIOD_SECS);
            joints.push(tb.joints());
            for (_, z) in rm501_teachbox::workspace::TableLimit::heights_mm(&geometry, &tb.joints())
            {
                assert!(z >= clearance - 1e-6, "{key:?} below the table: z = {z}");
            }
            if !tb.is_moving() {
                break;
            }
        }
        assert!(!tb.is_moving(), "{key:?} still moving");
        let trace = Trace {
            joints,
            status: tb.snapshot().status,
        };
        check_limits(&trace, 100.0, &format!("{key:?} to the table"));
        let status = serde_json::to_value(&trace.status).unwrap();
        assert_eq!(
            status["refusal"]["kind"], "below_table",
            "{key:?}: {status}"
        );
        let lowest = rm501_teachbox::workspace::TableLimit::heights_mm(&geometry, &tb.joints())
            .into_iter()
            .map(|(_, z)| z)
            .fold(f64::INFINITY, f64::min);
        assert!(
            lowest < clearance + 2.0,
            "{key:?} stopped {lowest} mm above the floor"
        );
    }
}
