//! The teaching situations reach what they promise: each one's case, its numbers, its refusal —
//! natively and in the browser (wasm-bindgen-test, the same bodies) — and the literal policy
//! differs from the corrected one exactly in the traps.

use rm501_teachbox::correction::{
    Axis, CorrectionCase, CorrectionPolicy, plan_xyz_jog, plan_xyz_jog_with,
};
use rm501_teachbox::kinematics::{Joints, Robot, WaistBranch};
use rm501_teachbox::refusal::Refusal;
use rm501_teachbox::situations::{SITUATIONS, SituationName, situation};
use rm501_teachbox::teachbox::{Command, JogKey, Mode, Teachbox};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

fn settle(tb: &mut Teachbox) {
    for _ in 0..2000 {
        let comparing = tb.snapshot().comparison.is_some_and(|c| c.moving);
        if !tb.is_moving() && !comparing {
            return;
        }
        tb.step(0.02);
    }
    panic!("still moving");
}

/// A teachbox set up in `name`, at rest at its start.
fn set_up(name: SituationName) -> Teachbox {
    let mut tb = Teachbox::default();
    tb.handle(Command::Situation(name)).unwrap();
    settle(&mut tb);
    tb
}

/// Runs the armed jog: the key and sign from the state's `jog` name.
fn run_armed(tb: &mut Teachbox) -> Result<(), Refusal> {
    let jog = tb.snapshot().ui_state().situation.expect("armed").jog;
    let (key, sign) = JogKey::parse(&jog).unwrap();
    let r = tb.handle(Command::Jog { key, sign });
    settle(tb);
    r
}

#[test]
fn every_situation_is_set_up_and_armed() {
    for s in &SITUATIONS {
        let tb = set_up(s.name);
        let snap = tb.snapshot();
        assert_eq!(snap.mode, Mode::Xyz);
        assert!(snap.joints.distance_sq(&s.start()) < 1e-20, "{:?}", s.name);
        let ui = snap.ui_state();
        let armed = ui.situation.expect("armed");
        assert_eq!(armed.name, s.name);
        assert_eq!(armed.jog, s.jog_name());
        assert!((snap.step - armed.step_mm).abs() < 1e-12);
        assert!(!armed.explanation.is_empty() && !armed.title.is_empty());
        assert!(std::ptr::eq(situation(s.name), s));
    }
}

#[test]
fn the_worked_example_gives_the_task_numbers() {
    let mut tb = set_up(SituationName::WorkedExample);
    for (delta, waist) in [(3.0327, 3.0327), (3.0158, 6.0485), (2.9826, 9.0311)] {
        run_armed(&mut tb).unwrap();
        let c = tb.snapshot().correction.unwrap();
        assert_eq!(c.case, CorrectionCase::Normal);
        assert!((c.delta_rad.to_degrees() - delta).abs() < 1e-4);
        assert!((tb.joints().deg()[0] - waist).abs() < 1e-4);
        // Still armed: the same jog again continues the example.
        assert!(tb.snapshot().ui_state().situation.is_some());
    }
}

#[test]
fn antiparallel_flips_the_wrist_only_when_literal() {
    let robot = Robot::default();
    let s = situation(SituationName::Antiparallel);
    let start = s.start();
    let corrected = plan_xyz_jog(&robot, &start, s.axis, s.sign * 20.0).unwrap();
    assert_eq!(corrected.correction.case, CorrectionCase::Antiparallel);
    let literal_delta = corrected.correction.delta_literal_rad.unwrap().to_degrees();
    assert!(literal_delta.abs() > 170.0, "{literal_delta}");
    let (a, b) = (start.deg(), corrected.target.deg());
    assert!((a[1] + a[2] + a[3] - b[1] - b[2] - b[3]).abs() < 1e-9 && (a[4] - b[4]).abs() < 1e-9);
    // Literal: reachable, in range, and the wrist flips (pitch and roll change by far).
    let literal = plan_xyz_jog_with(
        &robot,
        &start,
        s.axis,
        s.sign * 20.0,
        CorrectionPolicy::Literal,
    )
    .unwrap();
    assert!((literal.correction.delta_rad.to_degrees() - literal_delta).abs() < 1e-9);
    let l = literal.target.deg();
    let pitch_change = (l[1] + l[2] + l[3]) - (a[1] + a[2] + a[3]);
    assert!(
        pitch_change.abs() > 30.0 || (l[4] - a[4]).abs() > 90.0,
        "{l:?}"
    );
    // Same TCP for both.
    let p = |j: &Joints| robot.forward(j).translation;
    assert!((p(&literal.target) - p(&corrected.target)).length() < 1e-6);
    // The comparison arm shows it in the pendant.
    let mut tb = set_up(SituationName::Antiparallel);
    tb.handle(Command::SetComparison(true)).unwrap();
    run_armed(&mut tb).unwrap();
    let cmp = tb.snapshot().comparison.unwrap();
    assert_eq!(cmp.policy, CorrectionPolicy::Literal);
    assert!(!cmp.following && cmp.refusal.is_none());
    assert!(cmp.joints.distance_sq(&literal.target) < 1e-18);
    assert!(tb.joints().distance_sq(&corrected.target) < 1e-18);
}

#[test]
fn vertical_tool_needs_no_correction_but_literal_turns_the_hand() {
    let robot = Robot::default();
    let mut tb = set_up(SituationName::VerticalTool);
    run_armed(&mut tb).unwrap();
    let c = tb.snapshot().correction.unwrap();
    assert_eq!(c.case, CorrectionCase::ToolVertical);
    assert_eq!((c.alpha_prime_rad, c.delta_rad), (None, 0.0));
    let s = situation(SituationName::VerticalTool);
    let literal = plan_xyz_jog_with(
        &robot,
        &s.start(),
        s.axis,
        s.sign * 20.0,
        CorrectionPolicy::Literal,
    )
    .unwrap();
    let alpha = literal.correction.alpha_rad.unwrap();
    assert!((literal.correction.delta_rad - alpha).abs() < 1e-12 && alpha.abs() > 1e-3);
}

#[test]
fn on_axis_target_has_no_alpha() {
    let mut tb = set_up(SituationName::OnAxis);
    run_armed(&mut tb).unwrap();
    let c = tb.snapshot().correction.unwrap();
    assert_eq!(c.case, CorrectionCase::OnAxis);
    assert_eq!(c.alpha_rad, None);
    assert_eq!(c.p0_new_mm.length(), 0.0);
    assert!(tb.snapshot().base_from_tool.translation.truncate().length() < 1e-9);
}

#[test]
fn reach_over_stays_on_the_back_branch() {
    let robot = Robot::default();
    let mut tb = set_up(SituationName::ReachOver);
    let before = robot
        .inverse_computed(&tb.snapshot().base_from_tool, Some(&tb.joints()))
        .unwrap();
    let own = before
        .solutions
        .iter()
        .find(|s| s.joints.distance_sq(&tb.joints()) < 1e-12)
        .expect("the start is one of its IK solutions");
    assert_eq!(own.branch, WaistBranch::Back);
    run_armed(&mut tb).unwrap();
    assert!(
        tb.snapshot().base_from_tool.translation.x < 0.0,
        "TCP behind the axis"
    );
    assert!(
        (tb.joints().deg()[0]).abs() < 10.0,
        "no swing to the other branch"
    );
}

#[test]
fn joint_limit_and_out_of_reach_are_refused_with_their_correction_shown() {
    for (name, expect) in [
        (SituationName::JointLimit, "joint_out_of_limit"),
        (SituationName::OutOfReach, "unreachable"),
    ] {
        let mut tb = set_up(name);
        let before = tb.joints();
        let refusal = run_armed(&mut tb).unwrap_err();
        let kind = serde_json::to_value(&refusal).unwrap()["kind"].clone();
        assert_eq!(kind, expect, "{name:?}: {refusal}");
        assert_eq!(tb.joints(), before, "the robot stays");
        let ui = tb.snapshot().ui_state();
        let c = ui.correction.expect("the would-be correction");
        assert!(c.refused && c.refusal.is_some());
        assert!(
            c.report.delta_deg.abs() > 0.1,
            "{name:?}: a Δ worth showing"
        );
        assert!(tb.snapshot().correction_is_current());
    }
}

#[test]
fn literal_equals_corrected_in_the_normal_case() {
    let robot = Robot::default();
    let start = Joints::from_deg([10.0, 60.0, -60.0, -60.0, 15.0]).unwrap();
    for axis in [Axis::X, Axis::Y, Axis::Z] {
        let a = plan_xyz_jog(&robot, &start, axis, 10.0).unwrap();
        let b = plan_xyz_jog_with(&robot, &start, axis, 10.0, CorrectionPolicy::Literal).unwrap();
        assert_eq!(a.correction.case, CorrectionCase::Normal);
        assert!((a.correction.delta_rad - b.correction.delta_rad).abs() < 1e-15);
        assert!(a.target.distance_sq(&b.target) < 1e-20);
    }
}

#[test]
fn another_move_disarms_the_situation() {
    for other in [
        Command::Home,
        Command::MoveToDeg([10.0, 60.0, -60.0, -60.0, 0.0]),
        Command::Jog {
            key: JogKey::Joint(0),
            sign: 1.0,
        },
    ] {
        let mut tb = set_up(SituationName::WorkedExample);
        tb.handle(other.clone()).unwrap();
        settle(&mut tb);
        assert!(tb.snapshot().ui_state().situation.is_none(), "{other:?}");
    }
}
