//! Snapshot → scene on real teachbox snapshots (natively, no GPU): what `rm501_render::scene_input`
//! makes of the pendant at rest, in the middle of a Δ-corrected XYZ jog, after it, during a joint
//! jog and during a hold-to-jog. The web adapter draws exactly this every frame.
#![cfg(not(target_arch = "wasm32"))]

use rm501_render::{correction_overlay, scene_input};
use rm501_teachbox::correction::Axis;
use rm501_teachbox::kinematics::{Joints, forward};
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
