//! Programs running in the teachbox: motion lines, loops, jumps, the timer, the gripper, `WH`,
//! each line's duration against the time the run takes, errors at a line (the arm stays; the
//! other waist branch only), `MP`/`PD` on the waist axis, the emergency stop, pause / step /
//! resume / stop, commands refused while a program runs, numbered positions and undo. Runs
//! natively and as wasm.

mod support;

use rm501_teachbox::correction::{Axis, plan_xyz_jog};
use rm501_teachbox::kinematics::Joints;
use rm501_teachbox::movemaster::{Gripper, MovemasterPose, joints_from_pose, pose_of};
use rm501_teachbox::program::Program;
use rm501_teachbox::refusal::{Lang, Refusal};
use rm501_teachbox::runner::{MAX_EXECUTED_LINES, ProgramStatus};
use rm501_teachbox::teachbox::{Command, GRIPPER_SECS, HOME, Teachbox};
use support::deg;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

const DT_SECS: f64 = 1.0 / 60.0;

fn with_program(lines: &[&str]) -> Teachbox {
    let mut tb = Teachbox::default();
    let lines = lines.iter().map(|l| l.to_string()).collect();
    tb.handle(Command::SetProgram(lines)).unwrap();
    tb
}

/// Steps until the program is no longer running (or paused), at most `max_secs`; the time.
fn run_to_end(tb: &mut Teachbox, max_secs: f64) -> f64 {
    let mut t = 0.0;
    while tb.program().status == ProgramStatus::Running && t < max_secs {
        tb.step(DT_SECS);
        t += DT_SECS;
    }
    t
}

fn status(tb: &Teachbox) -> ProgramStatus {
    tb.program().status
}

#[test]
fn a_program_visits_its_positions_and_ends() {
    let mut tb = with_program(&["10 MO 1", "20 MO 2", "30 NT", "40 ED", "50 MO 1"]);
    let p1 = [20.0, 50.0, -40.0, -30.0, 10.0];
    let p2 = [-30.0, 70.0, -70.0, -20.0, -45.0];
    for (n, j) in [(1, p1), (2, p2)] {
        tb.handle(Command::DefineAt {
            number: n,
            name: None,
            joints_deg: j,
        })
        .unwrap();
    }
    tb.handle(Command::RunProgram).unwrap();
    assert_eq!(status(&tb), ProgramStatus::Running);
    run_to_end(&mut tb, 60.0);
    assert_eq!(status(&tb), ProgramStatus::Finished);
    assert_eq!(tb.joints(), HOME);
    let log = &tb.program().log;
    let lines: Vec<u32> = log.iter().map(|l| l.line).collect();
    // ED ends it: line 50 never runs.
    assert_eq!(lines, [10, 20, 30, 40]);
    assert_eq!(log[0].target_deg, Some(deg(p1).deg()));
    assert_eq!(log[1].target_deg, Some(deg(p2).deg()));
    assert!(log[0].duration_secs > 0.0);
    assert_eq!(log[3].duration_secs, 0.0);
    assert_eq!(log[0].command, "MO 1");
}

#[test]
fn dw_is_the_xyz_jog() {
    // The worked example: θ = (0, 60, −60, −60, 15)°, +20 mm in y.
    let start = [0.0, 60.0, -60.0, -60.0, 15.0];
    let mut tb = Teachbox::default();
    tb.handle(Command::MoveToDeg(start)).unwrap();
    while tb.is_moving() {
        tb.step(DT_SECS);
    }
    tb.handle(Command::SetProgram(vec!["10 DW 0,20,0".into()]))
        .unwrap();
    tb.handle(Command::RunProgram).unwrap();
    run_to_end(&mut tb, 30.0);
    assert_eq!(status(&tb), ProgramStatus::Finished);
    let robot = tb.config().robot;
    let jog = plan_xyz_jog(&robot, &deg(start), Axis::Y, 20.0).unwrap();
    assert_eq!(tb.joints(), jog.target);
    let line = &tb.program().log[0];
    assert_eq!(line.target_deg, Some(jog.target.deg()));
    assert_eq!(line.delta_deg, Some(jog.correction.delta_rad.to_degrees()));
    assert_eq!(line.case, Some(jog.correction.case));
    assert!((line.delta_deg.unwrap() - 3.0327).abs() < 5e-4);
}

#[test]
fn repeat_runs_the_body_n_times_in_all_and_loops_nest() {
    let mut tb = with_program(&[
        "10 RC 3",
        "20 MJ 1,0,0,0,0",
        "30 RC 2",
        "40 MJ 0,0,0,0,1",
        "50 NX",
        "60 NX",
        "70 WH",
    ]);
    tb.handle(Command::RunProgram).unwrap();
    run_to_end(&mut tb, 120.0);
    assert_eq!(status(&tb), ProgramStatus::Finished);
    let j = tb.joints().deg();
    assert!((j[0] - 3.0).abs() < 1e-9, "{j:?}");
    assert!((j[4] - 6.0).abs() < 1e-9, "{j:?}");
    let output = &tb.program().output;
    assert_eq!(output.len(), 1);
    assert_eq!(output[0].line, 70);
    assert_eq!(
        output[0].pose,
        pose_of(&tb.config().robot.geometry, &tb.joints())
    );
}

#[test]
fn goto_jumps_and_a_runaway_loop_ends_with_an_error() {
    let mut tb = with_program(&["10 GT 30", "20 MJ 90,0,0,0,0", "30 ED"]);
    tb.handle(Command::RunProgram).unwrap();
    run_to_end(&mut tb, 5.0);
    assert_eq!(status(&tb), ProgramStatus::Finished);
    assert_eq!(tb.joints(), HOME);

    let mut tb = with_program(&["10 WH", "20 GT 10"]);
    tb.handle(Command::RunProgram).unwrap();
    let mut frames = 0;
    while status(&tb) == ProgramStatus::Running && frames < 1000 {
        tb.step(DT_SECS);
        frames += 1;
    }
    assert_eq!(status(&tb), ProgramStatus::Failed);
    assert!(
        frames <= (MAX_EXECUTED_LINES / 1000 + 2) as usize,
        "{frames}"
    );
    let (_, refusal) = tb.program().error.clone().unwrap();
    assert_eq!(
        refusal,
        Refusal::RunawayProgram {
            executed: MAX_EXECUTED_LINES
        }
    );
    assert_eq!(tb.program().executed, MAX_EXECUTED_LINES);
}

#[test]
fn the_timer_waits_and_the_gripper_takes_its_stroke() {
    let mut tb = with_program(&["10 TI 5", "20 GC", "30 ED"]);
    tb.handle(Command::RunProgram).unwrap();
    let t = run_to_end(&mut tb, 10.0);
    assert_eq!(status(&tb), ProgramStatus::Finished);
    // 0.5 s of timer and the 0.3 s stroke, to a frame.
    assert!(
        (t - (0.5 + GRIPPER_SECS)).abs() <= 2.0 * DT_SECS + 1e-9,
        "{t}"
    );
    let snapshot = tb.snapshot();
    assert_eq!(snapshot.gripper, Gripper::Closed);
    assert_eq!(snapshot.gripper_opening, 0.0);
    let log = &tb.program().log;
    assert_eq!(log[0].duration_secs, 0.5);
    assert!((log[1].duration_secs - GRIPPER_SECS).abs() < 1e-12);
}

#[test]
fn mo_with_a_gripper_flag_moves_then_grips() {
    let mut tb = with_program(&["10 HE 7", "20 MJ 10,0,0,0,0", "30 MO 7,C"]);
    tb.handle(Command::RunProgram).unwrap();
    run_to_end(&mut tb, 30.0);
    assert_eq!(status(&tb), ProgramStatus::Finished);
    assert_eq!(tb.joints(), HOME);
    assert_eq!(tb.snapshot().gripper_opening, 0.0);
    assert_eq!(tb.position("7"), Some(HOME));
}

/// Every executed line's `duration_secs` is the time it takes in the run: stepped at 1 ms, the
/// next line starts that long after it (to two steps) — `MO n,O|C` the move and then the
/// gripper's stroke, `GO`/`GC` the stroke or nothing, `TI` the wait.
#[test]
fn each_line_lasts_its_duration_the_gripper_stroke_included() {
    const DT: f64 = 1e-3;
    let lines = [
        "10 MO 1,C",
        "20 GO",
        "30 GO",
        "40 MO 2,O",
        "50 TI 3",
        "60 MO 1,C",
        "70 GC",
        "80 MJ 5,0,0,0,0",
        "90 MO 2",
        "100 ED",
    ];
    let define = |tb: &mut Teachbox| {
        for (n, j) in [
            (1, [20.0, 50.0, -40.0, -30.0, 10.0]),
            (2, [-30.0, 70.0, -70.0, -20.0, -45.0]),
        ] {
            tb.handle(Command::DefineAt {
                number: n,
                name: None,
                joints_deg: j,
            })
            .unwrap();
        }
    };
    let mut tb = with_program(&lines);
    define(&mut tb);
    tb.handle(Command::RunProgram).unwrap();
    // When each line started: the time of the step in which it was executed.
    let (mut t, mut starts) = (0.0, Vec::new());
    while status(&tb) == ProgramStatus::Running && t < 60.0 {
        tb.step(DT);
        t += DT;
        while starts.len() < tb.program().log.len() {
            starts.push(t);
        }
    }
    assert_eq!(status(&tb), ProgramStatus::Finished);
    let log = &tb.program().log;
    assert_eq!(log.len(), lines.len());
    for i in 0..log.len() - 1 {
        let took = starts[i + 1] - starts[i];
        assert!(
            (took - log[i].duration_secs).abs() <= 2.0 * DT,
            "line {}: took {took} s, duration_secs {}",
            log[i].line,
            log[i].duration_secs
        );
    }
    let total: f64 = log.iter().map(|l| l.duration_secs).sum();
    assert!(
        (starts[starts.len() - 1] - starts[0] - total).abs() <= lines.len() as f64 * 2.0 * DT,
        "{total}"
    );
    // The strokes: GO after MO 1,C opens fully, GO again is nothing, GC after MO 1,C is nothing.
    let d: Vec<f64> = log.iter().map(|l| l.duration_secs).collect();
    assert_eq!([d[1], d[2], d[6]], [GRIPPER_SECS, 0.0, 0.0]);
    assert!((d[4] - 0.3).abs() < 1e-12);
    // MO 1,C is the same move as MO 1, then the stroke.
    let mut plain = with_program(&["10 MO 1"]);
    define(&mut plain);
    plain.handle(Command::RunProgram).unwrap();
    run_to_end(&mut plain, 30.0);
    let move_secs = plain.program().log[0].duration_secs;
    assert!(move_secs > 0.5);
    assert!(
        (d[0] - (move_secs + GRIPPER_SECS)).abs() < 1e-12,
        "{} vs {move_secs}",
        d[0]
    );
}

/// A line whose target only the other waist branch reaches stops the program at that line with
/// the solver's own refusal ("the only in-range solution is on the other branch"), and the arm
/// stays where the line before left it.
#[test]
fn a_line_only_the_other_waist_branch_reaches_stops_there() {
    // θ1 = −150°, θ2 = 100.6° would be needed on the front branch; the back one has θ1 = 30°.
    let mp = "MP -85.5,-49.4,762.4,40,0";
    let mut tb = with_program(&["10 MJ 10,0,0,0,0", &format!("20 {mp}"), "30 NT"]);
    tb.handle(Command::RunProgram).unwrap();
    run_to_end(&mut tb, 30.0);
    assert_eq!(status(&tb), ProgramStatus::Failed);
    let after_line_10 = deg([10.0, 60.0, -60.0, -60.0, 0.0]);
    assert_eq!(tb.joints(), after_line_10);
    let (line, refusal) = tb.program().error.clone().unwrap();
    assert_eq!(line, 20);
    let Refusal::OtherWaistBranchOnly {
        limit,
        other_waist_deg,
    } = &refusal
    else {
        panic!("{refusal:?}");
    };
    assert_eq!(limit.joint, 2);
    assert!((other_waist_deg - 30.0).abs() < 0.1, "{other_waist_deg}");
    // The same refusal as the pose solved on its own from there (what MP does).
    let robot = tb.config().robot;
    let pose = MovemasterPose::from_array([-85.5, -49.4, 762.4, 40.0, 0.0]);
    assert_eq!(
        joints_from_pose(&robot, &pose, &after_line_10),
        Err(refusal.clone())
    );
    let message = tb.snapshot().ui_state().program.error.unwrap();
    assert!(
        message.contains("line 20") && message.contains("other branch"),
        "{message}"
    );
    assert_eq!(
        message,
        Refusal::AtLine {
            line: 20,
            refusal: Box::new(refusal)
        }
        .message(Lang::En)
    );
}

/// On the waist axis (x = y = 0) θ1 is not in the pose: `MP` and `PD` keep the present θ1 and
/// solve the rest in that plane.
#[test]
fn mp_and_pd_on_the_waist_axis_keep_the_present_waist_angle() {
    let robot = Teachbox::default().config().robot;
    let g = robot.geometry;
    // θ2 = 100°, p = 80°: the forearm put so that the TCP is on the axis.
    let (t2, p) = (100f64, 80f64);
    let c23 =
        -(g.upper_arm_mm * t2.to_radians().cos() + g.tool_mm * p.to_radians().cos()) / g.forearm_mm;
    let t23 = c23.acos().to_degrees();
    let on_axis = [t2, t23 - t2, p - t23, 30.0];
    let z = pose_of(&g, &deg([0.0, on_axis[0], on_axis[1], on_axis[2], 30.0])).z_mm;
    for waist in [40.0, -70.0] {
        let mut tb = with_program(&[
            &format!("10 MJ {waist},0,0,0,0"),
            &format!("20 MP 0,0,{z:.9},{p},30"),
            &format!("30 PD 5,0,0,{z:.9},{p},30"),
        ]);
        tb.handle(Command::RunProgram).unwrap();
        run_to_end(&mut tb, 30.0);
        assert_eq!(
            status(&tb),
            ProgramStatus::Finished,
            "{:?}",
            tb.program().error
        );
        let expected = deg([waist, on_axis[0], on_axis[1], on_axis[2], on_axis[3]]);
        for (what, j) in [("MP", tb.joints()), ("PD 5", tb.position("5").unwrap())] {
            assert_eq!(j.get(0), expected.get(0), "{what}: θ1 kept at {waist}°");
            assert!(j.distance_sq(&expected) < 1e-16, "{what}: {:?}", j.deg());
            let tcp = pose_of(&g, &j);
            assert!(tcp.x_mm.hypot(tcp.y_mm) < 1e-6, "{what}: {tcp:?}");
        }
    }
}

#[test]
fn a_line_that_cannot_be_carried_out_stops_the_program_there_and_the_arm_stays() {
    // Undefined position.
    let mut tb = with_program(&["10 MJ 10,0,0,0,0", "20 MO 5", "30 NT"]);
    tb.handle(Command::RunProgram).unwrap();
    run_to_end(&mut tb, 30.0);
    assert_eq!(status(&tb), ProgramStatus::Failed);
    let after_line_10 = deg([10.0, 60.0, -60.0, -60.0, 0.0]);
    assert_eq!(tb.joints(), after_line_10);
    assert_eq!(
        tb.program().error,
        Some((20, Refusal::UndefinedPosition { number: 5 }))
    );
    assert_eq!(tb.program().current_line(), Some(20));
    let ui = tb.snapshot().ui_state();
    let error = ui.program.error.unwrap();
    assert!(error.contains("line 20"), "{error}");
    assert!(error.contains("position 5"), "{error}");
    assert_eq!(ui.error.as_deref(), Some(error.as_str()));

    // A joint limit: the same message as the jog, plus the line.
    let mut tb = with_program(&["10 MJ 0,0,0,0,200"]);
    tb.handle(Command::RunProgram).unwrap();
    run_to_end(&mut tb, 5.0);
    let (line, refusal) = tb.program().error.clone().unwrap();
    assert_eq!(line, 10);
    assert!(matches!(refusal, Refusal::JointOutOfLimit { limit } if limit.joint == 5));
    assert_eq!(tb.joints(), HOME);

    // Out of reach: DW's refusal is the XYZ jog's.
    let mut tb = with_program(&["10 DW 0,0,2000"]);
    tb.handle(Command::RunProgram).unwrap();
    run_to_end(&mut tb, 5.0);
    let (_, refusal) = tb.program().error.clone().unwrap();
    let jog = plan_xyz_jog(&tb.config().robot, &HOME, Axis::Z, 2000.0).unwrap_err();
    assert_eq!(refusal, jog);
    assert_eq!(tb.joints(), HOME);
    let de = Refusal::AtLine {
        line: 10,
        refusal: Box::new(refusal),
    }
    .message(Lang::De);
    assert!(de.contains("Zeile 10"), "{de}");
}

#[test]
fn emergency_stop_halts_at_once_and_the_program_stops() {
    let mut tb = with_program(&["10 MJ 90,0,0,0,0", "20 NT"]);
    tb.handle(Command::RunProgram).unwrap();
    for _ in 0..20 {
        tb.step(DT_SECS);
    }
    assert!(tb.is_moving());
    let here = tb.joints();
    tb.handle(Command::EmergencyStop).unwrap();
    assert!(!tb.is_moving());
    assert_eq!(status(&tb), ProgramStatus::Stopped);
    for _ in 0..100 {
        tb.step(DT_SECS);
    }
    assert_eq!(tb.joints(), here);
}

#[test]
fn pause_step_resume_and_stop() {
    let mut tb = with_program(&["10 MJ 5,0,0,0,0", "20 MJ 5,0,0,0,0", "30 MJ 5,0,0,0,0"]);
    // Single step: one line, then paused.
    tb.handle(Command::StepLine).unwrap();
    for _ in 0..600 {
        tb.step(DT_SECS);
    }
    assert_eq!(status(&tb), ProgramStatus::Paused);
    assert_eq!(tb.program().current_line(), Some(10));
    assert!((tb.joints().deg()[0] - 5.0).abs() < 1e-9);
    // A jog while paused is allowed.
    tb.handle(Command::Jog {
        key: rm501_teachbox::teachbox::JogKey::Joint(4),
        sign: 1.0,
    })
    .unwrap();
    while tb.is_moving() {
        tb.step(DT_SECS);
    }
    tb.handle(Command::ResumeProgram).unwrap();
    tb.step(DT_SECS);
    assert_eq!(tb.program().current_line(), Some(20));
    // Pause while line 20 moves: it finishes, line 30 does not start.
    tb.handle(Command::PauseProgram).unwrap();
    for _ in 0..600 {
        tb.step(DT_SECS);
    }
    assert!(!tb.is_moving());
    assert!((tb.joints().deg()[0] - 10.0).abs() < 1e-9);
    assert_eq!(tb.program().current_line(), Some(20));
    assert_eq!(
        tb.handle(Command::PauseProgram),
        Err(Refusal::ProgramNotRunning)
    );
    tb.handle(Command::StopProgram).unwrap();
    assert_eq!(status(&tb), ProgramStatus::Stopped);
    assert_eq!(
        tb.handle(Command::ResumeProgram),
        Err(Refusal::ProgramNotPaused)
    );
}

#[test]
fn while_a_program_runs_moves_and_edits_are_refused() {
    let mut tb = with_program(&["10 MJ 30,0,0,0,0"]);
    tb.handle(Command::RunProgram).unwrap();
    tb.step(DT_SECS);
    for command in [
        Command::Home,
        Command::Jog {
            key: rm501_teachbox::teachbox::JogKey::Joint(0),
            sign: 1.0,
        },
        Command::Store("P1".into()),
        Command::SetProgram(vec!["10 NT".into()]),
        Command::SetGripper(Gripper::Closed),
        Command::SetToolLength(100.0),
        Command::Undo,
        Command::RunProgram,
    ] {
        assert_eq!(tb.handle(command), Err(Refusal::ProgramRunning));
    }
    // Settings and the stops are not.
    tb.handle(Command::SetOverride(50.0)).unwrap();
    tb.handle(Command::SetLanguage(Lang::De)).unwrap();
    tb.handle(Command::PauseProgram).unwrap();
}

#[test]
fn sp_sets_the_speed_and_motion_lines_are_synchronous() {
    let mut tb = with_program(&["10 SP 4", "20 MJ 20,10,-10,5,40"]);
    tb.handle(Command::RunProgram).unwrap();
    for _ in 0..3 {
        tb.step(DT_SECS);
    }
    let snapshot = tb.snapshot();
    assert_eq!(snapshot.override_percent, 50.0);
    // All joints start and stop together: one plan, every joint's progress the same.
    let plan = &snapshot.motion.as_ref().unwrap().planned.plan;
    let t = plan.duration_secs() * 0.3;
    let (a, b, now) = (
        plan.start().rad(),
        plan.target().rad(),
        plan.sample(t).rad(),
    );
    let s = plan.progress(t);
    for i in 0..5 {
        assert!((now[i] - (a[i] + s * (b[i] - a[i]))).abs() < 1e-12);
    }
}

#[test]
fn mp_and_pd_take_movemaster_coordinates() {
    let target = Joints::from_deg([25.0, 55.0, -50.0, -35.0, 20.0]).unwrap();
    let pose = pose_of(&Teachbox::default().config().robot.geometry, &target);
    let [x, y, z, p, r] = pose.to_array();
    let mut tb = with_program(&[
        &format!("10 MP {x:.6},{y:.6},{z:.6},{p:.6},{r:.6}"),
        &format!("20 PD 9,{x:.6},{y:.6},{z:.6},{p:.6},{r:.6}"),
        "30 NT",
        "40 MO 9",
    ]);
    tb.handle(Command::RunProgram).unwrap();
    run_to_end(&mut tb, 60.0);
    assert_eq!(status(&tb), ProgramStatus::Finished);
    let gap = tb
        .joints()
        .rad()
        .iter()
        .zip(target.rad())
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(gap < 1e-6, "{:?}", tb.joints().deg());
}

#[test]
fn numbered_positions_names_and_the_old_name_api() {
    let mut tb = Teachbox::default();
    tb.handle(Command::Store("pick".into())).unwrap();
    tb.handle(Command::StoreAt {
        number: 629,
        name: Some("last".into()),
    })
    .unwrap();
    tb.handle(Command::Store("12".into())).unwrap();
    let numbers: Vec<u16> = tb.positions().iter().map(|p| p.number).collect();
    assert_eq!(numbers, [1, 12, 629]);
    assert_eq!(tb.position("pick"), Some(HOME));
    assert_eq!(tb.position("629"), Some(HOME));
    assert_eq!(tb.position("home"), Some(HOME));
    assert!(matches!(
        tb.handle(Command::StoreAt {
            number: 630,
            name: None
        }),
        Err(Refusal::OutOfRange { .. })
    ));
    assert!(matches!(
        tb.handle(Command::Rename {
            number: 12,
            name: Some("pick".into())
        }),
        Err(Refusal::NameTaken { number: 1, .. })
    ));
    assert!(matches!(
        tb.handle(Command::Rename {
            number: 12,
            name: Some("0042".into())
        }),
        Err(Refusal::NameIsNumber { .. })
    ));
    tb.handle(Command::Delete("629".into())).unwrap();
    assert_eq!(
        tb.handle(Command::GoTo("629".into())),
        Err(Refusal::UndefinedPosition { number: 629 })
    );
    // Positions a page saved by name only come back with numbers (migration).
    tb.handle(Command::DefinePosition {
        name: "old".into(),
        joints_deg: [10.0, 20.0, -30.0, 40.0, 50.0],
    })
    .unwrap();
    assert_eq!(tb.positions()[1].number, 2);
    let ui = tb.snapshot().ui_state();
    assert_eq!(ui.positions[1].name.as_deref(), Some("old"));
    assert!(!ui.positions[1].reach_over);
}

#[test]
fn undo_and_redo_program_edits_and_deleted_positions() {
    let mut tb = Teachbox::default();
    tb.handle(Command::SetProgram(vec!["10 NT".into()]))
        .unwrap();
    tb.handle(Command::SetProgram(vec!["10 NT".into(), "20 MO 1".into()]))
        .unwrap();
    tb.handle(Command::Store("a".into())).unwrap();
    tb.handle(Command::Delete("a".into())).unwrap();
    assert!(tb.positions().is_empty());
    tb.handle(Command::Undo).unwrap();
    assert_eq!(tb.positions().len(), 1);
    tb.handle(Command::Undo).unwrap();
    assert!(tb.positions().is_empty());
    tb.handle(Command::Undo).unwrap();
    assert_eq!(tb.program().program.lines.len(), 1);
    tb.handle(Command::Redo).unwrap();
    assert_eq!(tb.program().program.lines.len(), 2);
    tb.handle(Command::Undo).unwrap();
    tb.handle(Command::Undo).unwrap();
    assert_eq!(tb.handle(Command::Undo), Err(Refusal::NothingToUndo));
    assert!(tb.program().program.lines.is_empty());
    // A bad edit changes nothing (and is not an undo step).
    let err = tb
        .handle(Command::SetProgram(vec!["10 MO 0".into()]))
        .unwrap_err();
    assert!(matches!(err, Refusal::InvalidProgram { .. }));
    assert!(tb.program().program.lines.is_empty());
    assert_eq!(tb.handle(Command::Undo), Err(Refusal::NothingToUndo));
}

#[test]
fn a_program_with_1000_lines_runs_at_a_bounded_cost_per_step() {
    let lines: Vec<String> = (1..=1000).map(|i| format!("{} WH", i * 5)).collect();
    let program = Program::from_lines(&lines).unwrap();
    assert_eq!(program.lines.len(), 1000);
    let mut tb = Teachbox::default();
    tb.handle(Command::SetProgram(lines)).unwrap();
    tb.handle(Command::RunProgram).unwrap();
    // At most 1000 lines per step: the program ends in the first step (1000 lines), or the next.
    tb.step(DT_SECS);
    tb.step(DT_SECS);
    assert_eq!(status(&tb), ProgramStatus::Finished);
    assert_eq!(tb.program().output.len(), 1000);
}
