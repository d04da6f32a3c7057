//! Issue 9's core behaviour, natively and in the browser (the same bodies): the live override
//! re-times a running move within the limits, the status never outlives a later success, the
//! large-turn note, the comparison arm, the computation's numbers, the table limit for moves.

#[path = "support/sample.rs"]
mod sample;
mod support;

use rm501_teachbox::computation::computation;
use rm501_teachbox::correction::{Axis, CorrectionPolicy};
use rm501_teachbox::kinematics::{JOINT_COUNT, JointLimits, Joints};
use rm501_teachbox::motion::{JointMove, MotionLimits};
use rm501_teachbox::teachbox::{Command, JogKey, Status, Teachbox};
use sample::Sampler;
use support::deg;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

#[cfg(not(target_arch = "wasm32"))]
const CASES: usize = 3000;
#[cfg(target_arch = "wasm32")]
const CASES: usize = 200;

fn settle(tb: &mut Teachbox) {
    for _ in 0..5000 {
        if !tb.is_moving() {
            return;
        }
        tb.step(0.02);
    }
    panic!("still moving");
}

/// Property: a move re-timed at any moment under any new override keeps to the joint ranges,
/// starts where the old one was at the same speed (no jump), never runs faster than the faster
/// of the two limits, brakes no harder than the old limits allowed, and ends exactly on the
/// target with every joint stopping together.
#[test]
fn a_retimed_move_keeps_every_limit() {
    let mut r = Sampler::new(9);
    let ranges = JointLimits::default();
    let base = MotionLimits::default();
    for case in 0..CASES {
        let a = r.joints_on_bounds(&ranges);
        let b = r.joints_on_bounds(&ranges);
        let (p0, p1) = (r.range(1.0, 100.0), r.range(1.0, 100.0));
        let (old_limits, new_limits) = (base.scaled(p0), base.scaled(p1));
        let old = JointMove::plan(&a, &b, &old_limits);
        if old.duration_secs() <= 0.0 {
            continue;
        }
        let t = r.range(0.0, old.duration_secs());
        let new = old.continued(t, &new_limits);
        // Continuity: same place and the same joint speeds.
        let gap = support::joint_gap(&new.sample(0.0), &old.sample(t));
        assert!(gap < 1e-12, "case {case}: jump of {gap} rad");
        let (v_old, v_new) = (old.joint_speeds_rad_s(t), new.joint_speeds_rad_s(1e-12));
        for i in 0..JOINT_COUNT {
            let allowed = old_limits.max_speed_rad_s[i].max(new_limits.max_speed_rad_s[i]);
            assert!(
                (v_old[i] - v_new[i]).abs() <= 1e-6 * allowed.max(1e-9) + 1e-9,
                "case {case}: J{} speed jumps {} → {}",
                i + 1,
                v_old[i],
                v_new[i]
            );
        }
        assert_eq!(
            new.sample(new.duration_secs()),
            b,
            "case {case}: ends on the target"
        );
        assert!(new.duration_secs().is_finite());
        // Sampled over the rest: in range, speeds and accelerations within the limits.
        let n = 64;
        let h = new.duration_secs() / n as f64;
        let mut last_v = new.joint_speeds_rad_s(0.0);
        for k in 0..=n {
            let tk = h * k as f64;
            let j = new.sample(tk);
            assert!(
                ranges.check(&j).is_ok(),
                "case {case}: out of range at {tk}"
            );
            let v = new.joint_speeds_rad_s(tk);
            for i in 0..JOINT_COUNT {
                let vmax = old_limits.max_speed_rad_s[i].max(new_limits.max_speed_rad_s[i]);
                assert!(
                    v[i].abs() <= vmax * (1.0 + 1e-9),
                    "case {case}: J{} too fast",
                    i + 1
                );
                if k > 0 && h > 0.0 {
                    let acc = (v[i] - last_v[i]).abs() / h;
                    let amax = old_limits.max_accel_rad_s2[i].max(new_limits.max_accel_rad_s2[i]);
                    assert!(
                        acc <= amax * (1.0 + 1e-6) + 1e-9,
                        "case {case}: J{} accel {acc} > {amax}",
                        i + 1
                    );
                }
            }
            last_v = v;
        }
    }
}

#[test]
fn the_override_acts_on_the_running_move() {
    let mut tb = Teachbox::default();
    tb.handle(Command::MoveToDeg([60.0, 60.0, -60.0, -60.0, 0.0]))
        .unwrap();
    for _ in 0..10 {
        tb.step(0.02);
    }
    let left = |tb: &Teachbox| {
        let m = tb.snapshot().motion.unwrap();
        m.planned.plan.duration_secs() - m.elapsed_secs
    };
    let before = left(&tb);
    let joints = tb.joints();
    tb.handle(Command::SetOverride(25.0)).unwrap();
    assert_eq!(tb.joints(), joints, "no jump");
    let after = left(&tb);
    assert!(after > 2.5 * before, "{before} → {after}");
    tb.handle(Command::SetOverride(100.0)).unwrap();
    assert!(left(&tb) < after);
    settle(&mut tb);
    assert!(support::joint_gap(&tb.joints(), &deg([60.0, 60.0, -60.0, -60.0, 0.0])) < 1e-12);
}

#[test]
fn no_stale_refusal_after_a_success() {
    let mut tb = Teachbox::default();
    for ok in [
        Command::Store("a".into()),
        Command::SetToolLength(200.0),
        Command::Delete("a".into()),
        Command::SetStep(5.0),
        Command::SetMode(rm501_teachbox::teachbox::Mode::Xyz),
    ] {
        assert!(tb.handle(Command::GoTo("nowhere".into())).is_err());
        assert!(tb.snapshot().status.as_ref().is_some_and(Status::is_error));
        tb.handle(ok.clone()).unwrap();
        // (A store says where the position went: a note, not the old refusal.)
        assert!(
            !tb.snapshot().status.as_ref().is_some_and(Status::is_error),
            "{ok:?} left the refusal on screen"
        );
    }
    // Switching the language keeps the message (to read it in the other language).
    assert!(tb.handle(Command::GoTo("nowhere".into())).is_err());
    tb.handle(Command::SetLanguage(rm501_teachbox::refusal::Lang::De))
        .unwrap();
    assert!(
        tb.snapshot()
            .ui_state()
            .error
            .unwrap()
            .starts_with("Abgelehnt")
    );
}

#[test]
fn a_jog_near_the_axis_that_swings_the_waist_is_noted() {
    let mut tb = Teachbox::default();
    // The on-axis situation's start, then a 1 mm y jog that is close to the axis after x−.
    tb.handle(Command::MoveToDeg([0.0, 60.0, -5.0, 70.0, 0.0]))
        .unwrap();
    settle(&mut tb);
    let x = tb.snapshot().base_from_tool.translation.x;
    tb.handle(Command::SetStep(x - 1.0)).unwrap();
    tb.handle(Command::Jog {
        key: JogKey::Axis(Axis::X),
        sign: -1.0,
    })
    .unwrap();
    settle(&mut tb);
    tb.handle(Command::SetStep(1.0)).unwrap();
    tb.handle(Command::Jog {
        key: JogKey::Axis(Axis::Y),
        sign: 1.0,
    })
    .unwrap();
    match tb.snapshot().status {
        Some(Status::LargeTurn {
            joint,
            turn_deg,
            step_mm,
        }) => {
            assert_eq!(joint, 1);
            assert!(turn_deg.abs() > 40.0 && step_mm == 1.0, "{turn_deg}");
            let text = tb.snapshot().ui_state().message.unwrap();
            assert!(text.contains("J1") && text.contains("1.0 mm"), "{text}");
        }
        other => panic!("no note: {other:?}"),
    }
    // An ordinary jog says nothing.
    settle(&mut tb);
    tb.handle(Command::Home).unwrap();
    settle(&mut tb);
    tb.handle(Command::SetStep(10.0)).unwrap();
    tb.handle(Command::Jog {
        key: JogKey::Axis(Axis::Y),
        sign: 1.0,
    })
    .unwrap();
    assert_eq!(tb.snapshot().status, None);
}

#[test]
fn the_comparison_arm_follows_other_moves() {
    let mut tb = Teachbox::default();
    tb.handle(Command::SetComparison(true)).unwrap();
    tb.handle(Command::SetStep(10.0)).unwrap();
    tb.handle(Command::Jog {
        key: JogKey::Axis(Axis::Y),
        sign: 1.0,
    })
    .unwrap();
    settle(&mut tb);
    let c = tb.snapshot().comparison.unwrap();
    assert_eq!(c.policy, CorrectionPolicy::Literal);
    assert!(!c.following);
    // Normal case: literal = corrected, the two arms coincide.
    assert!(support::joint_gap(&c.joints, &tb.joints()) < 1e-12);
    tb.handle(Command::Jog {
        key: JogKey::Joint(0),
        sign: 1.0,
    })
    .unwrap();
    let c = tb.snapshot().comparison.unwrap();
    assert!(c.following);
    settle(&mut tb);
    assert_eq!(tb.snapshot().comparison.unwrap().joints, tb.joints());
    // Policy switched: the comparison shows the corrected one.
    tb.handle(Command::SetCorrection(CorrectionPolicy::Literal))
        .unwrap();
    assert_eq!(
        tb.snapshot().comparison.unwrap().policy,
        CorrectionPolicy::Corrected
    );
    tb.handle(Command::SetComparison(false)).unwrap();
    assert!(tb.snapshot().comparison.is_none());
}

#[test]
fn the_computation_uses_the_numbers_of_the_state() {
    let mut tb = Teachbox::default();
    tb.handle(Command::Situation(
        rm501_teachbox::situations::SituationName::WorkedExample,
    ))
    .unwrap();
    settle(&mut tb);
    tb.handle(Command::Jog {
        key: JogKey::Axis(Axis::Y),
        sign: 1.0,
    })
    .unwrap();
    let snap = tb.snapshot();
    let report = computation(&snap).unwrap();
    let ui = snap.ui_state();
    let c = ui.correction.unwrap();
    let text = report.markdown;
    let delta = format!("{:.4}°", c.report.delta_deg);
    assert!(text.contains(&format!("= {delta}")), "{delta} in {text}");
    let plan = ui.plan.unwrap();
    assert!(
        text.contains(&format!("{:.4} s", plan.duration_secs)),
        "{text}"
    );
    for (i, t) in plan.target_deg.iter().enumerate() {
        assert!(
            text.contains(&format!("→ {:.4}", t).replace('-', "−")),
            "θ{} {t}",
            i + 1
        );
    }
    // German too, and a refused jog says so.
    tb.handle(Command::SetLanguage(rm501_teachbox::refusal::Lang::De))
        .unwrap();
    settle(&mut tb);
    tb.handle(Command::Situation(
        rm501_teachbox::situations::SituationName::OutOfReach,
    ))
    .unwrap();
    settle(&mut tb);
    assert!(
        tb.handle(Command::Jog {
            key: JogKey::Axis(Axis::X),
            sign: 1.0
        })
        .is_err()
    );
    let snap = tb.snapshot();
    let report = computation(&snap).unwrap();
    assert!(report.steps.last().unwrap().title.contains("Abgelehnt"));
    assert!(report.markdown.contains("Rückwärtsrechnung"));
    // The reason is said once (step 9), without the lead its title already says; step 8
    // points there, and step 4's Δ is the one the jog would have applied.
    let ui = snap.ui_state();
    let c = ui.correction.expect("the would-be correction");
    let reason = c.reason.expect("a refused jog's reason");
    assert_eq!(
        Some(format!("Abgelehnt: {reason}")),
        c.refusal,
        "reason = the refusal without its lead"
    );
    assert!(reason.contains("nicht erreichbar"), "{reason}");
    assert_eq!(
        report.markdown.matches(reason.as_str()).count(),
        1,
        "the reason once: {}",
        report.markdown
    );
    assert!(
        !report.markdown.contains("Abgelehnt: "),
        "{}",
        report.markdown
    );
    let last = report.steps.last().unwrap();
    assert_eq!(last.lines, vec![reason.clone()]);
    let ik_step = report
        .steps
        .iter()
        .find(|s| s.title.starts_with("8."))
        .unwrap();
    assert!(
        ik_step.lines.iter().any(|l| l.contains("(Grund: 9.)")),
        "{:?}",
        ik_step.lines
    );
    let delta_step = report
        .steps
        .iter()
        .find(|s| s.title.starts_with("4."))
        .unwrap();
    assert!(
        delta_step
            .lines
            .iter()
            .any(|l| l.starts_with("Δ (wäre angewandt worden) = ")),
        "{:?}",
        delta_step.lines
    );
    assert!(
        !delta_step
            .lines
            .iter()
            .any(|l| l.starts_with("Δ angewandt"))
    );
}

#[test]
fn moves_below_the_table_are_refused_and_the_arm_stays() {
    let mut tb = Teachbox::default();
    let before = tb.joints();
    // Shoulder low, tool down: the TCP would be at z ≈ −162.8 mm.
    let low = [0.0, -20.0, -30.0, -40.0, 0.0];
    let e = tb.handle(Command::MoveToDeg(low)).unwrap_err();
    assert_eq!(serde_json::to_value(&e).unwrap()["kind"], "below_table");
    assert_eq!(tb.joints(), before);
    // A stored position below is refused the same way; a raised clearance refuses more.
    tb.handle(Command::DefinePosition {
        name: "low".into(),
        joints_deg: low,
    })
    .unwrap();
    assert!(tb.handle(Command::GoTo("low".into())).is_err());
    tb.handle(Command::SetTableClearance(300.0)).unwrap();
    tb.handle(Command::SetStep(10.0)).unwrap();
    let e = tb
        .handle(Command::Jog {
            key: JogKey::Axis(Axis::Z),
            sign: -1.0,
        })
        .unwrap_err();
    assert!(e.to_string().contains("300.0 mm"), "{e}");
    // Up is always allowed.
    tb.handle(Command::Jog {
        key: JogKey::Axis(Axis::Z),
        sign: 1.0,
    })
    .unwrap();
    // A program line too.
    tb.handle(Command::SetTableClearance(0.0)).unwrap();
    settle(&mut tb);
    tb.handle(Command::SetProgram(vec![
        "10 MJ 0,-80,0,0,0".into(),
        "20 ED".into(),
    ]))
    .unwrap();
    tb.handle(Command::RunProgram).unwrap();
    for _ in 0..100 {
        tb.step(0.05);
    }
    let ui = tb.snapshot().ui_state();
    let error = ui.program.error.expect("the line stopped");
    assert!(error.contains("10") && error.contains("table"), "{error}");
}

/// Degrees of a joint vector, for messages.
#[allow(dead_code)]
fn d(j: &Joints) -> [f64; JOINT_COUNT] {
    j.deg()
}

#[test]
fn a_large_normal_case_delta_says_why_it_is_large() {
    use rm501_teachbox::refusal::Lang;
    use rm501_teachbox::situations::SituationName;
    for (name, large) in [
        (SituationName::JointLimit, true),
        (SituationName::WorkedExample, false),
    ] {
        for lang in [Lang::De, Lang::En] {
            let mut tb = Teachbox::default();
            tb.handle(Command::SetLanguage(lang)).unwrap();
            tb.handle(Command::Situation(name)).unwrap();
            settle(&mut tb);
            let key = tb.snapshot().ui_state().situation.expect("armed").jog;
            let (axis, sign) = key.split_at(1);
            let axis = match axis {
                "x" => Axis::X,
                "y" => Axis::Y,
                _ => Axis::Z,
            };
            let sign = if sign == "+" { 1.0 } else { -1.0 };
            let _ = tb.handle(Command::Jog {
                key: JogKey::Axis(axis),
                sign,
            });
            settle(&mut tb);
            let c = tb.snapshot().ui_state().correction.expect("a correction");
            assert_eq!(
                c.report.case,
                rm501_teachbox::correction::CorrectionCase::Normal
            );
            let explained = c.explanation.contains(match lang {
                Lang::De => "So groß, weil p⁰ kurz ist",
                Lang::En => "This large because p⁰ is short",
            });
            assert_eq!(
                explained, large,
                "{name:?} {lang:?}: Δ {}°: {}",
                c.report.delta_deg, c.explanation
            );
            assert_eq!(
                c.report.delta_deg.abs() > rm501_teachbox::refusal::LARGE_DELTA_DEG,
                large
            );
        }
    }
}
