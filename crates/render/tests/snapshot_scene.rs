//! Snapshot → scene on real teachbox snapshots (natively, no GPU): what `rm501_render::scene_input`
//! makes of the pendant at rest, in the middle of a Δ-corrected XYZ jog, after it, during a joint
//! jog and during a hold-to-jog, and how far its gripper is open (the finger tips of the drawn
//! gripper, `rm501_render::finger_tips_mm`). The web adapter draws exactly this every frame.
#![cfg(not(target_arch = "wasm32"))]

use rm501_render::{
    GRIPPER_CLOSED_GAP_MM, GRIPPER_OPEN_GAP_MM, SceneInput, correction_overlay, finger_tips_mm,
    scene_input,
};
use rm501_teachbox::correction::{Axis, CorrectionPolicy};
use rm501_teachbox::kinematics::{Joints, forward};
use rm501_teachbox::movemaster::Gripper;
use rm501_teachbox::situations::{SituationName, situation};
use rm501_teachbox::teachbox::{Command, JogKey, Mode, Teachbox};

/// Lengths that must agree to rounding, mm.
const MM_TOL: f64 = 1e-9;

fn run(teachbox: &mut Teachbox, command: Command) {
    teachbox
        .handle(command.clone())
        .unwrap_or_else(|r| panic!("{command:?} refused: {}", r.message(Default::default())));
}

/// One step of `key` in + direction.
fn jog(teachbox: &mut Teachbox, key: JogKey) {
    run(teachbox, Command::Jog { key, sign: 1.0 });
}

/// Steps in 10 ms frames until nothing moves (at most a minute).
fn settle(teachbox: &mut Teachbox) {
    for _ in 0..6000 {
        if !teachbox.snapshot().moving {
            return;
        }
        teachbox.step(0.01);
    }
    panic!("still moving after 60 s");
}

fn gap(a: &Joints, b: &Joints) -> f64 {
    a.rad()
        .iter()
        .zip(b.rad())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// The worked example's start, then +20 mm in y (docs/ROBOT.md §5).
fn worked_example() -> Teachbox {
    let mut teachbox = Teachbox::default();
    run(
        &mut teachbox,
        Command::MoveToDeg([0.0, 60.0, -60.0, -60.0, 15.0]),
    );
    settle(&mut teachbox);
    run(&mut teachbox, Command::SetMode(Mode::Xyz));
    run(&mut teachbox, Command::SetStep(20.0));
    teachbox
}

#[test]
fn at_rest_the_scene_is_the_pose_alone() {
    let teachbox = Teachbox::default();
    let snapshot = teachbox.snapshot();
    let scene = scene_input(&snapshot);
    assert_eq!(scene.joints, snapshot.joints);
    assert_eq!(scene.geometry, snapshot.robot.geometry);
    assert!(scene.ghost_joints.is_none(), "no ghost at rest");
    assert!(
        scene.correction.is_none(),
        "no Δ overlay before any XYZ jog"
    );
    assert!(scene.tcp_path_mm.is_empty() && scene.straight_line_mm.is_none());
}

#[test]
fn mid_xyz_jog_shows_ghost_overlay_path_and_straight_line() {
    let mut teachbox = worked_example();
    jog(&mut teachbox, JogKey::Axis(Axis::Y));
    teachbox.step(0.05);
    let snapshot = teachbox.snapshot();
    assert!(snapshot.moving);
    let scene = scene_input(&snapshot);
    let planned = &snapshot.motion.as_ref().expect("a move").planned;
    let target = *planned.plan.target();
    // The ghost stands at the jog's target, the arm somewhere between.
    assert_eq!(scene.ghost_joints, Some(target));
    assert!(
        gap(&scene.joints, &target) > 1e-6,
        "the arm is still on its way"
    );
    // The overlay carries the correction of this very jog: Δ = 3.0327° of the worked example.
    let overlay = scene.correction.expect("an XYZ jog shows the Δ overlay");
    let correction = snapshot.correction.as_ref().expect("a correction");
    assert_eq!(overlay.delta_rad, correction.delta_rad);
    assert!((overlay.delta_rad.to_degrees() - 3.0327).abs() < 1e-4);
    assert_eq!(overlay.p0_new_mm, correction.p0_new_mm);
    assert_eq!(overlay.a0_corrected, correction.a0_corrected);
    assert_eq!(overlay.a0_uncorrected, correction.a0_uncorrected);
    // The path runs from the start TCP to the target TCP; the straight line joins its ends.
    let geometry = snapshot.robot.geometry;
    let start_tcp = forward(&geometry, planned.plan.start()).translation;
    let target_tcp = forward(&geometry, &target).translation;
    let (first, last) = (scene.tcp_path_mm[0], *scene.tcp_path_mm.last().unwrap());
    assert!(first.distance(start_tcp) < MM_TOL && last.distance(target_tcp) < MM_TOL);
    assert_eq!(scene.straight_line_mm, Some((first, last)));
    assert!((last - first - glam::DVec3::new(0.0, 20.0, 0.0)).length() < 1e-6);
}

#[test]
fn after_an_xyz_jog_the_overlay_stays_and_the_ghost_goes() {
    let mut teachbox = worked_example();
    jog(&mut teachbox, JogKey::Axis(Axis::Y));
    settle(&mut teachbox);
    let snapshot = teachbox.snapshot();
    let scene = scene_input(&snapshot);
    assert!(scene.ghost_joints.is_none());
    assert!(scene.correction.is_some(), "the last move was an XYZ jog");
    assert_eq!(scene.correction, correction_overlay(&snapshot));
    assert!(
        scene.tcp_path_mm.len() >= 2,
        "the path of the last move stays drawn"
    );
}

#[test]
fn a_joint_jog_after_an_xyz_jog_hides_the_stale_overlay() {
    let mut teachbox = worked_example();
    jog(&mut teachbox, JogKey::Axis(Axis::Y));
    settle(&mut teachbox);
    jog(&mut teachbox, JogKey::Joint(0));
    teachbox.step(0.05);
    let snapshot = teachbox.snapshot();
    assert!(
        snapshot.correction.is_some(),
        "the core keeps the last correction"
    );
    let scene = scene_input(&snapshot);
    assert!(
        scene.correction.is_none(),
        "but it belongs to no running XYZ move"
    );
    assert!(scene.ghost_joints.is_some());
}

#[test]
fn a_hold_draws_its_trace_and_no_ghost() {
    let mut teachbox = worked_example();
    run(
        &mut teachbox,
        Command::HoldStart {
            key: JogKey::Axis(Axis::X),
            sign: -1.0,
        },
    );
    for _ in 0..60 {
        teachbox.step(1.0 / 60.0);
    }
    let snapshot = teachbox.snapshot();
    assert!(snapshot.holding);
    let scene = scene_input(&snapshot);
    assert!(scene.ghost_joints.is_none(), "a hold has no target");
    assert!(
        scene.correction.is_some(),
        "an XYZ hold shows its Δ overlay"
    );
    assert!(scene.tcp_path_mm.len() >= 2, "the trace so far");
    let (first, last) = scene.straight_line_mm.expect("start → now");
    assert!(last.x < first.x, "held x−: the TCP went towards −x");
    let tcp_now = forward(&snapshot.robot.geometry, &snapshot.joints).translation;
    assert!(
        last.distance(tcp_now) < 5.0,
        "the trace ends near the arm ({} mm)",
        last.distance(tcp_now)
    );
}

/// f32 lengths of the drawn scene that must agree, mm (a few ulps at ~1 m).
const DRAWN_MM_TOL: f32 = 1e-3;

/// The distance between the drawn finger tips, mm.
fn finger_gap_mm(scene: &SceneInput) -> f32 {
    let [a, b] = finger_tips_mm(scene);
    a.distance(b)
}

#[test]
fn scene_input_maps_the_gripper_opening() {
    let mut snapshot = Teachbox::default().snapshot();
    assert_eq!(snapshot.gripper, Gripper::Open);
    assert_eq!(scene_input(&snapshot).gripper_opening, 1.0, "opens open");
    // The gripper commands are still being written: set the fields the core animates.
    snapshot.gripper = Gripper::Closed;
    for (core, drawn) in [
        (0.0, 0.0),
        (0.25, 0.25),
        (0.5, 0.5),
        (1.0, 1.0),
        (-0.5, 0.0),
        (1.5, 1.0),
        (f64::NEG_INFINITY, 0.0),
        (f64::INFINITY, 1.0),
        (f64::NAN, 1.0),
    ] {
        snapshot.gripper_opening = core;
        let scene = scene_input(&snapshot);
        assert_eq!(scene.gripper_opening, drawn, "snapshot opening {core}");
        // The rest of the scene does not depend on the gripper.
        assert_eq!(scene.joints, snapshot.joints);
        assert!(scene.ghost_joints.is_none());
    }
    assert_eq!(
        SceneInput::default().gripper_opening,
        1.0,
        "a plain scene is open"
    );
}

#[test]
fn the_finger_gap_goes_from_closed_to_open_with_the_opening() {
    let mut scene = scene_input(&Teachbox::default().snapshot());
    let tcp = forward(&scene.geometry, &scene.joints)
        .translation
        .as_vec3();
    let mut previous = f32::NEG_INFINITY;
    for step in 0..=100 {
        let opening = step as f32 / 100.0;
        scene.gripper_opening = opening;
        let gap = finger_gap_mm(&scene);
        let linear =
            GRIPPER_CLOSED_GAP_MM + (GRIPPER_OPEN_GAP_MM - GRIPPER_CLOSED_GAP_MM) * opening;
        assert!(
            (gap - linear).abs() < DRAWN_MM_TOL,
            "opening {opening}: gap {gap} mm"
        );
        assert!(
            gap > previous,
            "opening {opening}: gap {gap} ≤ {previous} mm"
        );
        previous = gap;
        // Symmetric about a: the tips' midpoint is the TCP.
        let [a, b] = finger_tips_mm(&scene);
        assert!(
            (a + b).distance(2.0 * tcp) < 2.0 * DRAWN_MM_TOL,
            "midpoint off the TCP"
        );
    }
    scene.gripper_opening = 0.0;
    assert!((finger_gap_mm(&scene) - GRIPPER_CLOSED_GAP_MM).abs() < DRAWN_MM_TOL);
    scene.gripper_opening = 1.0;
    assert!((finger_gap_mm(&scene) - GRIPPER_OPEN_GAP_MM).abs() < DRAWN_MM_TOL);
}

#[test]
fn a_nan_opening_draws_an_open_gripper() {
    let mut scene = scene_input(&Teachbox::default().snapshot());
    scene.gripper_opening = f32::NAN;
    let nan_tips = finger_tips_mm(&scene);
    assert!(nan_tips.iter().all(|tip| tip.is_finite()));
    scene.gripper_opening = 1.0;
    assert_eq!(nan_tips, finger_tips_mm(&scene));
    assert!((finger_gap_mm(&scene) - GRIPPER_OPEN_GAP_MM).abs() < DRAWN_MM_TOL);
}

#[test]
fn the_fingers_turn_with_the_roll() {
    let geometry = scene_input(&Teachbox::default().snapshot()).geometry;
    let at_roll = |roll_deg: f64| {
        let joints = Joints::from_deg([10.0, 50.0, -60.0, -30.0, roll_deg]).expect("finite");
        let mut scene = SceneInput::new(geometry, joints);
        scene.gripper_opening = 0.5;
        let tool = forward(&geometry, &joints);
        let [a, b] = finger_tips_mm(&scene);
        let approach = tool.matrix3.z_axis.as_vec3();
        let across = (b - a).normalize();
        // The fingers close along n of the tool frame, across the approach direction a.
        assert!(
            across.dot(approach).abs() < 1e-5,
            "θ5 = {roll_deg}°: not across a"
        );
        assert!(
            across.dot(tool.matrix3.x_axis.as_vec3()) > 1.0 - 1e-5,
            "θ5 = {roll_deg}°: not along n"
        );
        (across, approach)
    };
    let (across_0, approach) = at_roll(0.0);
    for roll_deg in [30.0_f64, 90.0, -135.0, 180.0] {
        let (across, approach_rolled) = at_roll(roll_deg);
        assert!(approach_rolled.distance(approach) < 1e-5, "roll keeps a");
        // Turned by θ5 about a.
        let turned = glam::Quat::from_axis_angle(approach, roll_deg.to_radians() as f32) * across_0;
        let angle = across_0.angle_between(across).to_degrees();
        assert!(
            turned.distance(across) < 1e-4,
            "θ5 = {roll_deg}°: the fingers turned by {angle}°"
        );
        assert!(
            (angle - roll_deg.abs() as f32).abs() < 0.1,
            "θ5 = {roll_deg}°: turned {angle}°"
        );
    }
}

/// Sets up a teaching situation with the comparison arm on and runs its armed jog to the end.
fn situation_with_comparison(name: SituationName) -> Teachbox {
    let mut teachbox = Teachbox::default();
    run(&mut teachbox, Command::Situation(name));
    settle(&mut teachbox);
    run(&mut teachbox, Command::SetComparison(true));
    let before = scene_input(&teachbox.snapshot());
    assert_eq!(
        (before.comparison_joints, before.comparison_correction),
        (None, None),
        "the comparison arm follows the main arm until an XYZ step jog"
    );
    assert!(teachbox.snapshot().situation.is_some(), "armed");
    let armed = situation(name);
    run(
        &mut teachbox,
        Command::Jog {
            key: JogKey::Axis(armed.axis),
            sign: armed.sign,
        },
    );
    // Both arms at rest (the literal move may take longer).
    for _ in 0..6000 {
        let snapshot = teachbox.snapshot();
        if !snapshot.moving && snapshot.comparison.as_ref().is_none_or(|c| !c.moving) {
            return teachbox;
        }
        teachbox.step(0.01);
    }
    panic!("still moving after 60 s");
}

/// The antiparallel situation: the literal Δ (≈ −175°) beside the corrected one (≈ +5°) — the
/// comparison arm stands apart, drawn, with its own correction; the main overlay is the
/// corrected one.
#[test]
fn the_antiparallel_comparison_arm_stands_apart_with_its_literal_delta() {
    let teachbox = situation_with_comparison(SituationName::Antiparallel);
    let snapshot = teachbox.snapshot();
    let view = snapshot.comparison.as_ref().expect("on");
    assert_eq!(view.policy, CorrectionPolicy::Literal);
    assert!(view.refusal.is_none(), "the literal target is reachable");
    let scene = scene_input(&snapshot);
    let main = scene.correction.expect("the corrected Δ overlay");
    let literal = scene.comparison_correction.expect("the literal Δ overlay");
    assert!(
        main.delta_rad.to_degrees().abs() < 10.0,
        "corrected: {main:?}"
    );
    assert!(
        literal.delta_rad.to_degrees().abs() > 170.0,
        "literal: {literal:?}"
    );
    assert_eq!(scene.comparison_joints, Some(view.joints));
    let (arm, first) = scene.comparison_arm().expect("drawn");
    assert!(
        first <= 1,
        "the arms part at θ1 or θ2, not only at the wrist: {first}"
    );
    assert!(
        gap(&arm, &scene.joints) > 0.5,
        "the wrist flips: {:?} vs {:?}",
        arm.deg(),
        scene.joints.deg()
    );
    // Both TCPs are where the jog put them.
    let tcp = |joints: &Joints| forward(&scene.geometry, joints).translation;
    assert!(tcp(&arm).distance(tcp(&scene.joints)) < 1e-6);
}

/// The worked example with the comparison on: literal and corrected Δ agree (the normal case), so
/// there is no second arm and no second construction.
#[test]
fn in_the_normal_case_the_comparison_draws_nothing_extra() {
    let teachbox = situation_with_comparison(SituationName::WorkedExample);
    let snapshot = teachbox.snapshot();
    assert!(snapshot.comparison.as_ref().is_some_and(|c| !c.following));
    let scene = scene_input(&snapshot);
    assert!(scene.correction.is_some());
    assert_eq!(scene.comparison_joints, None, "same pose");
    assert_eq!(scene.comparison_correction, None, "same Δ");
    assert_eq!(scene.comparison_arm(), None);
    // Switched off: nothing either.
    let mut teachbox = teachbox;
    run(&mut teachbox, Command::SetComparison(false));
    assert!(teachbox.snapshot().comparison.is_none());
}

/// A refused XYZ jog keeps its would-be correction on screen, marked refused (drawn red and
/// dashed); the next accepted XYZ jog's correction is an ordinary one again.
#[test]
fn a_refused_xyz_jog_shows_its_would_be_correction_as_refused() {
    let mut teachbox = Teachbox::default();
    run(&mut teachbox, Command::Situation(SituationName::JointLimit));
    settle(&mut teachbox);
    let armed = situation(SituationName::JointLimit);
    let refused = teachbox.handle(Command::Jog {
        key: JogKey::Axis(armed.axis),
        sign: armed.sign,
    });
    assert!(refused.is_err(), "the jog into the J4 limit is refused");
    let overlay = correction_overlay(&teachbox.snapshot()).expect("the would-be correction");
    assert!(overlay.refused);
    // From home, the same key is carried out: its correction is drawn as not refused.
    run(&mut teachbox, Command::Home);
    settle(&mut teachbox);
    run(
        &mut teachbox,
        Command::Jog {
            key: JogKey::Axis(Axis::Y),
            sign: 1.0,
        },
    );
    settle(&mut teachbox);
    let overlay = correction_overlay(&teachbox.snapshot()).expect("the jog's correction");
    assert!(!overlay.refused);
}
