//! The teachbox state machine: jogs, waiting policy, emergency stop, refusals, stored positions,
//! hold-to-jog. Runs natively and as wasm in Chromium.

mod support;

use glam::DVec3;
use rm501_teachbox::correction::Axis;
use rm501_teachbox::kinematics::{Joints, forward};
use rm501_teachbox::refusal::{Lang, Refusal};
use rm501_teachbox::teachbox::{Command, HOME, JogKey, Mode, MotionPhase, Teachbox};
use support::{deg, joint_gap};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

/// Control period used by the tests (60 Hz).
const DT_SECS: f64 = 1.0 / 60.0;

fn run_until_still(tb: &mut Teachbox) -> usize {
    let mut frames = 0;
    while tb.is_moving() && frames < 100_000 {
        tb.step(DT_SECS);
        frames += 1;
    }
    frames
}

fn tcp(tb: &Teachbox) -> DVec3 {
    forward(&tb.config().robot.geometry, &tb.joints()).translation
}

#[test]
fn home_allows_10_mm_jogs_along_every_axis() {
    for axis in [Axis::X, Axis::Y, Axis::Z] {
        for sign in [1.0, -1.0] {
            let mut tb = Teachbox::default();
            tb.handle(Command::SetStep(10.0)).unwrap();
            let before = tcp(&tb);
            tb.handle(Command::Jog {
                key: JogKey::Axis(axis),
                sign,
            })
            .unwrap();
            run_until_still(&mut tb);
            let moved = tcp(&tb) - before;
            assert!(
                (moved - axis.unit() * 10.0 * sign).length() < 1e-9,
                "{axis:?}{sign}: {moved}"
            );
        }
    }
}

#[test]
fn xyz_jog_keeps_pitch_and_roll_and_ends_exactly_on_target() {
    let mut tb = Teachbox::default();
    tb.handle(Command::SetStep(20.0)).unwrap();
    let start = tb.joints();
    tb.handle(Command::Jog {
        key: JogKey::Axis(Axis::Y),
        sign: 1.0,
    })
    .unwrap();
    // The command takes effect at once.
    let snap = tb.snapshot();
    assert!(snap.moving);
    assert_eq!(snap.mode, Mode::Xyz);
    let target = *snap.motion.as_ref().unwrap().planned.plan.target();
    let correction = snap.correction.expect("an XYZ jog has a correction");
    assert!(correction.residual_uncorrected_mm().abs() > 1.0);
    assert!(correction.residual_target_mm().abs() < 1e-9);
    run_until_still(&mut tb);
    assert_eq!(
        tb.joints(),
        target,
        "a finished move ends exactly on its target"
    );
    let (s, t) = (start.deg(), target.deg());
    assert!(
        (s[1] + s[2] + s[3] - (t[1] + t[2] + t[3])).abs() < 1e-9,
        "pitch φ kept"
    );
    assert!((s[4] - t[4]).abs() < 1e-9, "roll θ5 kept");
    assert!(
        (t[0] - s[0] - correction.delta_rad.to_degrees()).abs() < 1e-9,
        "θ1 turns by Δ"
    );
}

#[test]
fn all_joints_start_and_stop_together() {
    let mut tb = Teachbox::default();
    tb.handle(Command::MoveToDeg([40.0, 30.0, -80.0, 20.0, 90.0]))
        .unwrap();
    let duration = tb.snapshot().ui_state().plan.unwrap().duration_secs;
    let (start, target) = (HOME.rad(), deg([40.0, 30.0, -80.0, 20.0, 90.0]).rad());
    let mut t = 0.0;
    while tb.is_moving() {
        tb.step(DT_SECS);
        t += DT_SECS;
        let now = tb.joints().rad();
        for i in 0..5 {
            if t < duration - DT_SECS / 2.0 {
                // Every joint has left its start after the first period and is still short of
                // its target one period before the end.
                assert!(
                    (now[i] - start[i]).abs() > 0.0,
                    "J{} not yet started at {t}",
                    i + 1
                );
                assert!(
                    (now[i] - target[i]).abs() > 1e-9,
                    "J{} already stopped at {t} of {duration}",
                    i + 1
                );
            }
        }
    }
    assert!((t - duration).abs() <= DT_SECS, "{t} vs {duration}");
    assert_eq!(tb.joints().rad(), target);
}

#[test]
fn at_most_one_command_waits() {
    let mut tb = Teachbox::default();
    tb.handle(Command::SetStep(10.0)).unwrap();
    for _ in 0..5 {
        tb.handle(Command::Jog {
            key: JogKey::Joint(0),
            sign: 1.0,
        })
        .unwrap();
        tb.step(DT_SECS);
    }
    assert!(tb.snapshot().waiting);
    run_until_still(&mut tb);
    // The running jog finished and the last click waited: two steps, not five.
    assert!(
        (tb.joints().deg()[0] - 20.0).abs() < 1e-9,
        "{:?}",
        tb.joints().deg()
    );
}

#[test]
fn emergency_stop_halts_at_once_and_drops_what_waits() {
    let mut tb = Teachbox::default();
    tb.handle(Command::MoveToDeg([100.0, 60.0, -60.0, -60.0, 0.0]))
        .unwrap();
    tb.handle(Command::Home).unwrap();
    for _ in 0..20 {
        tb.step(DT_SECS);
    }
    tb.handle(Command::EmergencyStop).unwrap();
    let halted = tb.joints();
    assert!(!tb.is_moving());
    assert!(halted.deg()[0] > 0.0 && halted.deg()[0] < 100.0);
    for _ in 0..100 {
        tb.step(DT_SECS);
    }
    assert_eq!(tb.joints(), halted);
    assert!(
        tb.snapshot()
            .ui_state()
            .message
            .unwrap()
            .contains("Emergency stop")
    );
}

#[test]
fn refusals_leave_the_robot_where_it_was_and_name_the_limit() {
    let mut tb = Teachbox::default();
    tb.handle(Command::SetStep(50.0)).unwrap();
    let before = tb.joints();
    // J2 at 60° + 50° = 110° > 100°.
    let err = tb
        .handle(Command::Jog {
            key: JogKey::Joint(1),
            sign: 1.0,
        })
        .unwrap_err();
    assert!(matches!(&err, Refusal::JointOutOfLimit { limit } if limit.joint == 2));
    let state = tb.snapshot().ui_state();
    let msg = state.error.expect("a message");
    assert!(
        msg.contains("J2") && msg.contains("100.0") && msg.contains("10.000"),
        "{msg}"
    );
    assert_eq!(tb.joints(), before);
    assert!(!state.moving);
    // German too.
    tb.handle(Command::SetLanguage(Lang::De)).unwrap();
    assert!(
        tb.snapshot()
            .ui_state()
            .error
            .unwrap()
            .contains("über dem Maximum")
    );
    // Typed angles outside a range, NaN, a bad override: refused, nothing moves.
    assert!(
        tb.handle(Command::MoveToDeg([0.0, 0.0, 10.0, 0.0, 0.0]))
            .is_err()
    );
    assert!(
        tb.handle(Command::MoveToDeg([f64::NAN, 0.0, 0.0, 0.0, 0.0]))
            .is_err()
    );
    assert!(tb.handle(Command::SetOverride(0.0)).is_err());
    assert!(tb.handle(Command::SetStep(f64::INFINITY)).is_err());
    assert!(
        tb.handle(Command::Jog {
            key: JogKey::Axis(Axis::X),
            sign: f64::NAN
        })
        .is_err()
    );
    assert!(
        tb.handle(Command::Jog {
            key: JogKey::Joint(7),
            sign: 1.0
        })
        .is_err()
    );
    assert!(
        tb.handle(Command::HoldStart {
            key: JogKey::Joint(5),
            sign: 1.0
        })
        .is_err()
    );
    assert_eq!(JogKey::parse("j6+"), None);
    assert_eq!(JogKey::parse("Y-"), Some((JogKey::Axis(Axis::Y), -1.0)));
    assert_eq!(tb.joints(), before);
    assert!(!tb.is_moving());
}

#[test]
fn unreachable_xyz_jog_is_refused_with_the_reach() {
    let mut tb = Teachbox::default();
    tb.handle(Command::MoveToDeg([0.0, 0.0, 0.0, 0.0, 0.0]))
        .unwrap();
    run_until_still(&mut tb);
    tb.handle(Command::SetStep(1.0)).unwrap();
    let err = tb
        .handle(Command::Jog {
            key: JogKey::Axis(Axis::X),
            sign: 1.0,
        })
        .unwrap_err();
    assert!(matches!(err, Refusal::Unreachable { .. }), "{err:?}");
    // Stretched along x, 1 mm further puts the wrist 1 mm beyond a2 + a3 = 380 mm.
    assert!(
        err.to_string()
            .contains("381.0 mm from the shoulder (J2's axis), 1.0 mm beyond"),
        "{err}"
    );
    assert_eq!(tb.joints(), Joints::ZERO);
}

#[test]
fn stored_positions_store_go_to_delete() {
    let mut tb = Teachbox::default();
    tb.handle(Command::MoveToDeg([30.0, 20.0, -40.0, 10.0, 45.0]))
        .unwrap();
    run_until_still(&mut tb);
    tb.handle(Command::Store("P1".into())).unwrap();
    tb.handle(Command::Home).unwrap();
    run_until_still(&mut tb);
    assert_eq!(tb.joints(), HOME);
    tb.handle(Command::GoTo("P1".into())).unwrap();
    run_until_still(&mut tb);
    assert_eq!(tb.joints(), deg([30.0, 20.0, -40.0, 10.0, 45.0]));
    // Home is built in (not a numbered position); "P1" took the lowest free number, 1.
    let stored: Vec<_> = tb
        .snapshot()
        .positions
        .iter()
        .map(|p| (p.number, p.name.clone()))
        .collect();
    assert_eq!(stored, [(1, Some("P1".to_string()))]);
    assert_eq!(tb.position("1"), tb.position("P1"));
    tb.handle(Command::Delete("P1".into())).unwrap();
    assert!(matches!(
        tb.handle(Command::GoTo("P1".into())),
        Err(Refusal::UnknownPosition { .. })
    ));
    assert!(matches!(
        tb.handle(Command::Store("   ".into())),
        Err(Refusal::InvalidName { .. })
    ));
    // Defined from typed angles (restoring saved positions): checked like a move target, no motion.
    let here = tb.joints();
    tb.handle(Command::DefinePosition {
        name: "P2".into(),
        joints_deg: [10.0, 20.0, -30.0, 40.0, 50.0],
    })
    .unwrap();
    assert_eq!(
        tb.position("P2"),
        Some(deg([10.0, 20.0, -30.0, 40.0, 50.0]))
    );
    let err = tb
        .handle(Command::DefinePosition {
            name: "P3".into(),
            joints_deg: [0.0, 0.0, 5.0, 0.0, 0.0],
        })
        .unwrap_err();
    assert!(matches!(err, Refusal::JointOutOfLimit { limit } if limit.joint == 3));
    assert!(
        tb.handle(Command::DefinePosition {
            name: "P3".into(),
            joints_deg: [f64::NAN; 5]
        })
        .is_err()
    );
    assert_eq!(tb.position("P3"), None);
    assert_eq!(tb.joints(), here);
    assert!(!tb.is_moving());
}

#[test]
fn hold_to_jog_moves_while_held_and_brakes_on_release() {
    let mut tb = Teachbox::default();
    let before = tcp(&tb);
    tb.handle(Command::HoldStart {
        key: JogKey::Axis(Axis::Z),
        sign: 1.0,
    })
    .unwrap();
    assert!(tb.is_moving());
    for _ in 0..60 {
        tb.step(DT_SECS);
    }
    let at_release = tcp(&tb);
    tb.handle(Command::HoldStop).unwrap();
    assert!(
        tb.is_moving(),
        "the arm brakes within its acceleration limits, it does not stop dead"
    );
    let mut periods = 0;
    while tb.is_moving() {
        tb.step(DT_SECS);
        periods += 1;
        assert!(periods < 600, "braking ends");
    }
    let after = tcp(&tb);
    let rise = after.z - before.z;
    // 1 s at up to 50 mm/s with a 200 mm/s² ramp: 30…50 mm, then at least 50²/(2·200) mm of braking.
    assert!(rise > 30.0 && rise <= 60.0, "{rise}");
    assert!(
        after.z - at_release.z > 1.0,
        "braked over a distance: {}",
        after.z - at_release.z
    );
    assert!((after.x - before.x).abs() < 1e-6 && (after.y - before.y).abs() < 1e-6);
    let held = tb.joints();
    for _ in 0..30 {
        tb.step(DT_SECS);
    }
    assert_eq!(tb.joints(), held);
    // The plot has the trace of the hold, up to where it stopped.
    let plan = tb.snapshot().ui_state().plan.unwrap();
    assert!(plan.samples.len() > 50 && plan.finished);
    assert_eq!(plan.target_deg, held.deg());
}

#[test]
fn hold_to_jog_stops_at_a_joint_limit_with_a_message() {
    let mut tb = Teachbox::default();
    tb.handle(Command::HoldStart {
        key: JogKey::Joint(3),
        sign: 1.0,
    })
    .unwrap();
    for _ in 0..60 * 20 {
        tb.step(DT_SECS);
    }
    assert!(!tb.is_moving());
    let j4 = tb.joints().deg()[3];
    assert!(j4 <= 90.0 && j4 > 85.0, "{j4}");
    assert!(tb.snapshot().ui_state().message.unwrap().contains("J4"));
    assert!(
        tb.snapshot().ui_state().error.is_none(),
        "a stop on a bound is a note, not a refusal"
    );
}

#[test]
fn bad_time_steps_are_ignored() {
    let mut tb = Teachbox::default();
    tb.handle(Command::Jog {
        key: JogKey::Joint(0),
        sign: 1.0,
    })
    .unwrap();
    for dt in [f64::NAN, -1.0, f64::INFINITY, 0.0] {
        tb.step(dt);
    }
    assert_eq!(tb.joints(), HOME);
    tb.step(1e9);
    assert!(joint_gap(&tb.joints(), &deg([10.0, 60.0, -60.0, -60.0, 0.0])) < 1e-12);
}

#[test]
fn commands_during_a_hold_wait_for_it_to_brake() {
    let mut tb = Teachbox::default();
    tb.handle(Command::HoldStart {
        key: JogKey::Joint(0),
        sign: 1.0,
    })
    .unwrap();
    for _ in 0..60 {
        tb.step(DT_SECS);
    }
    let held = tb.joints().deg()[0];
    assert!(held > 10.0, "{held}");
    // A jog during the hold: the hold brakes, the jog waits and starts where the arm came to rest.
    tb.handle(Command::Jog {
        key: JogKey::Joint(1),
        sign: -1.0,
    })
    .unwrap();
    let mut last = held;
    let mut periods = 0;
    while tb.is_moving() {
        tb.step(DT_SECS);
        let j1 = tb.joints().deg()[0];
        assert!(j1 >= last - 1e-9, "J1 must not jump back: {last} → {j1}");
        last = j1;
        periods += 1;
        assert!(periods < 1000);
    }
    let end = tb.joints().deg();
    assert!(end[0] > held, "braked forward: {end:?}");
    assert!(
        (end[1] - 50.0).abs() < 1e-9,
        "the jog ran after the hold: {end:?}"
    );
    // A second hold brakes the first, then runs.
    tb.handle(Command::HoldStart {
        key: JogKey::Joint(0),
        sign: 1.0,
    })
    .unwrap();
    for _ in 0..20 {
        tb.step(DT_SECS);
    }
    tb.handle(Command::HoldStart {
        key: JogKey::Joint(4),
        sign: 1.0,
    })
    .unwrap();
    assert!(
        tb.snapshot().waiting,
        "the second hold waits for the first to brake"
    );
    for _ in 0..120 {
        tb.step(DT_SECS);
    }
    let j1 = tb.joints().deg()[0];
    let j5 = tb.joints().deg()[4];
    for _ in 0..30 {
        tb.step(DT_SECS);
    }
    assert_eq!(tb.joints().deg()[0], j1, "the first hold stopped");
    assert!(tb.joints().deg()[4] > j5, "the second hold runs");
    assert!(!tb.snapshot().waiting);
}

#[test]
fn a_refused_jog_keeps_the_mode() {
    let mut tb = Teachbox::default();
    tb.handle(Command::SetStep(100.0)).unwrap();
    assert!(
        tb.handle(Command::Jog {
            key: JogKey::Axis(Axis::X),
            sign: 1.0
        })
        .is_err()
    );
    let s = tb.snapshot();
    assert_eq!(
        (s.mode, s.step, s.override_percent),
        (Mode::Joint, 100.0, 100.0)
    );
}

#[test]
fn a_waiting_move_takes_the_override_of_its_start_and_keeps_later_messages() {
    let mut tb = Teachbox::default();
    tb.handle(Command::Jog {
        key: JogKey::Joint(0),
        sign: 1.0,
    })
    .unwrap();
    let first = tb.snapshot().ui_state().plan.unwrap().duration_secs;
    tb.handle(Command::Jog {
        key: JogKey::Joint(0),
        sign: 1.0,
    })
    .unwrap();
    tb.handle(Command::SetOverride(10.0)).unwrap();
    assert!(
        tb.handle(Command::MoveToDeg([0.0, 0.0, 10.0, 0.0, 0.0]))
            .is_err()
    );
    while tb.snapshot().ui_state().plan.unwrap().duration_secs == first {
        tb.step(DT_SECS);
    }
    let second = tb.snapshot().ui_state().plan.unwrap().duration_secs;
    assert!((second - 10.0 * first).abs() < 1e-9, "{first} → {second}");
    let error = tb
        .snapshot()
        .ui_state()
        .error
        .expect("the J3 refusal is still shown");
    assert!(error.contains("J3"), "{error}");
}

#[test]
fn the_emergency_stop_shows_where_the_move_was_halted() {
    let mut tb = Teachbox::default();
    tb.handle(Command::MoveToDeg([100.0, 60.0, -60.0, -60.0, 0.0]))
        .unwrap();
    for _ in 0..20 {
        tb.step(DT_SECS);
    }
    tb.handle(Command::EmergencyStop).unwrap();
    let plan = tb.snapshot().ui_state().plan.unwrap();
    assert!(
        plan.stopped && plan.progress > 0.0 && plan.progress < 1.0,
        "{plan:?}"
    );
    let last = plan.samples.last().unwrap();
    assert!(
        (last[1] - tb.joints().deg()[0]).abs() < 1e-9,
        "the plot ends at the halt: {last:?}"
    );
}

#[test]
fn position_names_are_trimmed_everywhere() {
    let mut tb = Teachbox::default();
    tb.handle(Command::Store(" P1 ".into())).unwrap();
    assert!(tb.position("P1").is_some());
    tb.handle(Command::GoTo(" P1 ".into())).unwrap();
    tb.handle(Command::Delete(" P1".into())).unwrap();
    assert!(tb.position("P1").is_none());
    assert!(tb.handle(Command::SetToolLength(0.0)).is_err());
}

#[test]
fn storing_over_a_name_says_so_with_the_old_angles() {
    let mut tb = Teachbox::default();
    tb.handle(Command::Store("P1".into())).unwrap();
    let stored = tb.snapshot().ui_state();
    let message = stored.message.unwrap();
    assert_eq!(
        message, "Stored as position 1 “P1”: θ = (0.00, 60.00, −60.00, −60.00, 0.00)°",
        "a new name says where it went"
    );
    assert!(stored.error.is_none(), "a note, not a refusal");
    tb.handle(Command::StoreAt {
        number: 7,
        name: None,
    })
    .unwrap();
    let message = tb.snapshot().ui_state().message.unwrap();
    assert!(message.starts_with("Stored as position 7: θ"), "{message}");
    tb.handle(Command::SetLanguage(rm501_teachbox::refusal::Lang::De))
        .unwrap();
    let message = tb.snapshot().ui_state().message.unwrap();
    assert_eq!(
        message, "Als Position 7 gespeichert: θ = (0,00; 60,00; −60,00; −60,00; 0,00)°",
        "German, with its decimal commas"
    );
    tb.handle(Command::SetLanguage(rm501_teachbox::refusal::Lang::En))
        .unwrap();
    tb.handle(Command::Jog {
        key: JogKey::Joint(0),
        sign: 1.0,
    })
    .unwrap();
    tb.step(1e6);
    tb.handle(Command::Store("P1".into())).unwrap();
    let state = tb.snapshot().ui_state();
    let message = state.message.unwrap();
    assert!(
        message.contains("overwritten") && message.contains("(0.00, 60.00"),
        "{message}"
    );
    assert!(state.error.is_none(), "a note, not a refusal");
    assert_eq!(tb.position("P1"), Some(tb.joints()));
}

#[test]
fn the_motion_phase_names_the_state_and_the_flags_follow_it() {
    let mut tb = Teachbox::default();
    let flags = |tb: &Teachbox| {
        let s = tb.snapshot();
        (s.motion_phase, s.moving, s.holding, s.waiting)
    };
    assert_eq!(flags(&tb), (MotionPhase::Idle, false, false, false));
    tb.handle(Command::Jog {
        key: JogKey::Joint(0),
        sign: 1.0,
    })
    .unwrap();
    assert_eq!(flags(&tb), (MotionPhase::Moving, true, false, false));
    tb.handle(Command::HoldStart {
        key: JogKey::Joint(4),
        sign: 1.0,
    })
    .unwrap();
    assert_eq!(flags(&tb), (MotionPhase::Moving, true, false, true));
    // The hold that waited starts when the move is at its target.
    while tb.snapshot().motion_phase == MotionPhase::Moving {
        tb.step(DT_SECS);
    }
    assert!((tb.joints().deg()[0] - 10.0).abs() < 1e-9);
    assert_eq!(flags(&tb), (MotionPhase::Holding, true, true, false));
    tb.step(0.5);
    tb.handle(Command::HoldStop).unwrap();
    assert_eq!(flags(&tb), (MotionPhase::Braking, true, false, false));
    assert_eq!(tb.snapshot().ghost(), None);
    run_until_still(&mut tb);
    assert_eq!(flags(&tb), (MotionPhase::Idle, false, false, false));
    assert_eq!(
        serde_json::to_string(&MotionPhase::Braking).unwrap(),
        "\"braking\""
    );
}

/// The core says which IK solution a move took (`ik.chosen`), for planned jogs and holds alike,
/// and whether the correction belongs to it (`correction_current`): the page re-derives neither.
#[test]
fn the_chosen_solution_and_the_current_correction_come_from_the_core() {
    let mut tb = Teachbox::default();
    tb.handle(Command::SetStep(10.0)).unwrap();
    tb.handle(Command::Jog {
        key: JogKey::Axis(Axis::Y),
        sign: 1.0,
    })
    .unwrap();
    run_until_still(&mut tb);
    let ui = tb.snapshot().ui_state();
    let ik = ui.ik.expect("the jog's IK");
    let chosen = ik.chosen.expect("the jog took a solution");
    let target = ui.plan.expect("a plan").target_deg;
    let gap = ik.solutions_deg[chosen]
        .iter()
        .zip(target)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(gap < 1e-6, "the chosen solution is the target ({gap}°)");
    assert!(ui.correction_current, "the last move was this XYZ jog");
    // A hold: the solution of where it is.
    tb.handle(Command::HoldStart {
        key: JogKey::Axis(Axis::X),
        sign: -1.0,
    })
    .unwrap();
    for _ in 0..30 {
        tb.step(1.0 / 60.0);
    }
    let ui = tb.snapshot().ui_state();
    assert!(ui.holding && ui.correction_current);
    assert!(
        ui.ik.and_then(|ik| ik.chosen).is_some(),
        "a hold's IK marks its solution"
    );
    tb.handle(Command::HoldStop).unwrap();
    run_until_still(&mut tb);
    assert!(
        tb.snapshot()
            .ui_state()
            .ik
            .and_then(|ik| ik.chosen)
            .is_some()
    );
    // A joint jog afterwards: the correction is the last XYZ jog's, not this move's.
    tb.handle(Command::Jog {
        key: JogKey::Joint(0),
        sign: 1.0,
    })
    .unwrap();
    let ui = tb.snapshot().ui_state();
    assert!(ui.correction.is_some() && !ui.correction_current);
}

#[test]
fn pose_keys_pitch_roll_and_tool_jog_through_the_pendant() {
    let mut tb = Teachbox::default();
    let (key, sign) = JogKey::parse("p+").unwrap();
    tb.handle(Command::Jog { key, sign }).unwrap();
    assert_eq!(tb.snapshot().mode, Mode::Xyz);
    run_until_still(&mut tb);
    // The TCP stays, the tool's elevation p = θ2 + θ3 + θ4 rose by the step (10°).
    assert!((tcp(&tb) - forward(&tb.config().robot.geometry, &HOME).translation).length() < 1e-6);
    let d = tb.joints().deg();
    assert!((d[1] + d[2] + d[3] - (-50.0)).abs() < 1e-6, "{d:?}");
    let (key, sign) = JogKey::parse("t-").unwrap();
    tb.handle(Command::Jog { key, sign }).unwrap();
    assert_eq!(tb.snapshot().mode, Mode::Tool);
    run_until_still(&mut tb);
    let (key, sign) = JogKey::parse("r-").unwrap();
    tb.handle(Command::Jog { key, sign }).unwrap();
    run_until_still(&mut tb);
    assert!((tb.joints().deg()[4] + 10.0).abs() < 1e-9);
    // Held like any key; released, it brakes to rest.
    let (key, sign) = JogKey::parse("p-").unwrap();
    tb.handle(Command::HoldStart { key, sign }).unwrap();
    for _ in 0..30 {
        tb.step(DT_SECS);
    }
    tb.handle(Command::HoldStop).unwrap();
    run_until_still(&mut tb);
    assert!(!tb.is_moving());
}

#[test]
fn place_at_sets_the_arm_without_a_move_and_refuses_what_a_move_would() {
    let mut tb = Teachbox::default();
    let target = [20.0, 70.0, -80.0, -30.0, 45.0];
    tb.handle(Command::PlaceAtDeg(target)).unwrap();
    assert!(!tb.is_moving(), "a placement is not a move");
    assert!(joint_gap(&tb.joints(), &deg(target)) < 1e-12);
    // On a bound is a valid place; just outside is refused by joint and the arm stays.
    let j2_max = tb.config().robot.limits.range_deg(1)[1];
    tb.handle(Command::PlaceAtDeg([0.0, j2_max, -60.0, -60.0, 0.0]))
        .unwrap();
    assert!((tb.joints().deg()[1] - j2_max).abs() < 1e-9);
    let before = tb.joints();
    let refused = tb
        .handle(Command::PlaceAtDeg([0.0, j2_max + 0.5, -60.0, -60.0, 0.0]))
        .unwrap_err();
    assert!(
        matches!(refused, Refusal::JointOutOfLimit { ref limit } if limit.joint == 2),
        "{refused:?}"
    );
    assert!(
        refused.message(Lang::En).contains("J2"),
        "{}",
        refused.message(Lang::En)
    );
    let nan = tb
        .handle(Command::PlaceAtDeg([0.0, f64::NAN, 0.0, 0.0, 0.0]))
        .unwrap_err();
    assert!(matches!(nan, Refusal::NotFinite { .. }), "{nan:?}");
    assert_eq!(
        tb.joints(),
        before,
        "a refused placement leaves the arm where it was"
    );
    // Not during a move: the move's target is not overtaken.
    tb.handle(Command::Home).unwrap();
    tb.step(DT_SECS);
    let busy = tb.handle(Command::PlaceAtDeg(target)).unwrap_err();
    assert!(matches!(busy, Refusal::Busy { .. }), "{busy:?}");
    assert!(
        busy.message(Lang::De).contains("Stillstand"),
        "{}",
        busy.message(Lang::De)
    );
    run_until_still(&mut tb);
    assert!(joint_gap(&tb.joints(), &HOME) < 1e-9);
}
