//! Process tests of the `rm501` command-line twin: the built binary is run, its stdout parsed as
//! JSON, its exit status checked (0 ok, 1 refused, 2 bad usage; 3, an internal failure, never) and its numbers compared with the
//! reference figures (docs/ROBOT.md §§2, 4, 5 as copied into docs/CLI.md).
#![cfg(not(target_arch = "wasm32"))]

use serde_json::Value;
use std::process::Command;

/// Angles that must agree to rounding (degrees).
const ANGLE_TOL_DEG: f64 = 1e-9;
/// Lengths that must agree to rounding (mm).
const LENGTH_TOL_MM: f64 = 1e-9;
/// Unit-vector components that must agree to rounding.
const UNIT_TOL: f64 = 1e-12;
/// The worked figures of the reference are given to 4 decimals.
const FIGURE_TOL_DEG: f64 = 1e-4;

/// What one run of the binary produced.
struct Run {
    code: i32,
    stdout: String,
    stderr: String,
}

#[track_caller]
fn run(args: &[&str]) -> Run {
    let output = Command::new(env!("CARGO_BIN_EXE_rm501"))
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot start rm501: {e}"));
    let run = Run {
        code: output.status.code().unwrap_or(-1),
        stdout: String::from_utf8_lossy(&output.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&output.stderr).into_owned(),
    };
    assert!(
        !run.stderr.contains("panicked"),
        "rm501 {args:?} panicked: {}",
        run.stderr
    );
    run
}

/// Runs `args`, expects exit 0 and one JSON document on stdout.
#[track_caller]
fn ok_json(args: &[&str]) -> Value {
    let r = run(args);
    assert_eq!(
        r.code, 0,
        "rm501 {args:?}: exit {}, stderr: {}",
        r.code, r.stderr
    );
    serde_json::from_str(&r.stdout)
        .unwrap_or_else(|e| panic!("rm501 {args:?}: stdout is not JSON ({e}): {}", r.stdout))
}

/// Runs `args`, expects a refusal: exit 1, `{"error": msg}` on stdout, the same msg on stderr.
/// Returns the message.
#[track_caller]
fn refused(args: &[&str]) -> String {
    let r = run(args);
    assert_eq!(
        r.code, 1,
        "rm501 {args:?}: expected exit 1, got {}; stdout {} stderr {}",
        r.code, r.stdout, r.stderr
    );
    let body: Value = serde_json::from_str(&r.stdout)
        .unwrap_or_else(|e| panic!("rm501 {args:?}: stdout not JSON ({e}): {}", r.stdout));
    let message = body["error"]
        .as_str()
        .unwrap_or_else(|| panic!("rm501 {args:?}: no \"error\" string in {body}"));
    assert!(!message.is_empty());
    assert!(
        r.stderr.contains(message),
        "rm501 {args:?}: stderr {:?} lacks the message {message:?}",
        r.stderr
    );
    message.to_owned()
}

/// Runs `args`, expects bad usage: exit 2, nothing on stdout, `rm501: error: ` and every needle
/// in stderr.
#[track_caller]
fn usage_error(args: &[&str], needles: &[&str]) {
    let r = run(args);
    assert_eq!(
        r.code, 2,
        "rm501 {args:?}: expected exit 2, got {}; stdout {} stderr {}",
        r.code, r.stdout, r.stderr
    );
    assert!(
        r.stdout.is_empty(),
        "rm501 {args:?}: stdout should be empty, got {}",
        r.stdout
    );
    assert!(
        r.stderr.starts_with("rm501: error: "),
        "rm501 {args:?}: stderr should start with 'rm501: error: ', got {:?}",
        r.stderr
    );
    for needle in needles {
        assert!(
            r.stderr.contains(needle),
            "rm501 {args:?}: stderr {:?} lacks {needle:?}",
            r.stderr
        );
    }
}

#[track_caller]
fn num(value: &Value, what: &str) -> f64 {
    value
        .as_f64()
        .unwrap_or_else(|| panic!("{what}: expected a number, got {value}"))
}

#[track_caller]
fn vec_of(value: &Value, what: &str) -> Vec<f64> {
    value
        .as_array()
        .unwrap_or_else(|| panic!("{what}: expected an array, got {value}"))
        .iter()
        .map(|v| num(v, what))
        .collect()
}

#[track_caller]
fn frame_of(value: &Value, what: &str) -> [[f64; 4]; 3] {
    let rows = value
        .as_array()
        .unwrap_or_else(|| panic!("{what}: expected rows, got {value}"));
    assert_eq!(rows.len(), 3, "{what}: {value}");
    let mut out = [[0.0; 4]; 3];
    for (r, row) in rows.iter().enumerate() {
        let cells = vec_of(row, what);
        assert_eq!(cells.len(), 4, "{what}: row {r}: {row}");
        out[r].copy_from_slice(&cells);
    }
    out
}

/// Column `c` of a 3×4 frame (0 n, 1 o, 2 a, 3 p).
fn column(frame: &[[f64; 4]; 3], c: usize) -> [f64; 3] {
    [frame[0][c], frame[1][c], frame[2][c]]
}

#[track_caller]
fn assert_close(actual: &[f64], expected: &[f64], tol: f64, what: &str) {
    assert_eq!(
        actual.len(),
        expected.len(),
        "{what}: {actual:?} vs {expected:?}"
    );
    for (i, (a, e)) in actual.iter().zip(expected).enumerate() {
        assert!(
            (a - e).abs() <= tol,
            "{what}[{i}]: {a} vs {e} (tol {tol}); whole: {actual:?} vs {expected:?}"
        );
    }
}

/// A list as the CLI takes it, every number in its shortest round-trip form.
fn list(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v:?}"))
        .collect::<Vec<_>>()
        .join(",")
}

fn frame_json(frame: &[[f64; 4]; 3]) -> String {
    serde_json::to_string(frame).unwrap_or_default()
}

/// `rm501 fk` at `joints_deg` (tool `tool_mm`) has TCP `p` and approach `a`; `no` optionally n and o.
#[track_caller]
fn check_fk(
    joints_deg: [f64; 5],
    tool_mm: Option<f64>,
    p: [f64; 3],
    a: [f64; 3],
    no: Option<([f64; 3], [f64; 3])>,
) {
    let joints = format!("--joints={}", list(&joints_deg));
    let tool = tool_mm.map(|t| format!("--tool-mm={t:?}"));
    let mut args = vec!["fk", joints.as_str()];
    args.extend(tool.as_deref());
    let out = ok_json(&args);
    assert_close(
        &vec_of(&out["joints_deg"], "joints_deg"),
        &joints_deg,
        0.0,
        "joints_deg echo",
    );
    let frame = frame_of(&out["frame"], "frame");
    assert_close(
        &column(&frame, 3),
        &p,
        1e-3,
        &format!("p at {joints_deg:?}"),
    );
    assert_close(
        &column(&frame, 2),
        &a,
        1e-3,
        &format!("a at {joints_deg:?}"),
    );
    if let Some((n, o)) = no {
        assert_close(
            &column(&frame, 0),
            &n,
            UNIT_TOL,
            &format!("n at {joints_deg:?}"),
        );
        assert_close(
            &column(&frame, 1),
            &o,
            UNIT_TOL,
            &format!("o at {joints_deg:?}"),
        );
    }
}

/// The frame `rm501 fk` prints for `joints_deg`.
#[track_caller]
fn fk_frame(joints_deg: [f64; 5]) -> [[f64; 4]; 3] {
    frame_of(
        &ok_json(&["fk", &format!("--joints={}", list(&joints_deg))])["frame"],
        "frame",
    )
}

/// `rm501 jog` from `from_deg`; returns its JSON.
#[track_caller]
fn jog(from_deg: &[f64], axis: &str, delta_mm: f64) -> Value {
    ok_json(&[
        "jog",
        &format!("--from={}", list(from_deg)),
        &format!("--axis={axis}"),
        &format!("--delta-mm={delta_mm:?}"),
    ])
}

#[test]
fn fk_reference_poses() {
    let s = 3f64.sqrt() / 2.0;
    // The reference pose with all of n, o, a, p.
    check_fk(
        [0.0; 5],
        None,
        [595.0, 0.0, 250.0],
        [1.0, 0.0, 0.0],
        Some(([0.0, 0.0, 1.0], [0.0, -1.0, 0.0])),
    );
    check_fk(
        [0.0, 60.0, -60.0, -60.0, 15.0],
        None,
        [377.5, 0.0, 254.3301],
        [0.5, 0.0, -s],
        None,
    );
    check_fk(
        [0.0, 60.0, -60.0, -90.0, 0.0],
        None,
        [270.0, 0.0, 250.0 + 220.0 * s - 215.0],
        [0.0, 0.0, -1.0],
        None,
    );
    check_fk(
        [90.0, 0.0, 0.0, 0.0, 0.0],
        None,
        [0.0, 595.0, 250.0],
        [0.0, 1.0, 0.0],
        None,
    );
    check_fk(
        [0.0, 90.0, 0.0, 0.0, 0.0],
        None,
        [0.0, 0.0, 845.0],
        [0.0, 0.0, 1.0],
        None,
    );
    // --tool-mm changes d5 only.
    check_fk(
        [0.0; 5],
        Some(100.0),
        [480.0, 0.0, 250.0],
        [1.0, 0.0, 0.0],
        None,
    );
    check_fk(
        [0.0, 60.0, -60.0, -90.0, 0.0],
        Some(50.0),
        [270.0, 0.0, 250.0 + 220.0 * s - 50.0],
        [0.0, 0.0, -1.0],
        None,
    );
}

#[test]
fn fk_json_names_and_limit_report() {
    let inside = ok_json(&["fk", "--joints=0,0,0,0,0"]);
    for name in [
        "joints_deg",
        "frame",
        "tool_mm",
        "within_limits",
        "violation",
    ] {
        assert!(
            inside.get(name).is_some(),
            "fk output lacks {name}: {inside}"
        );
    }
    assert_eq!(inside["within_limits"], Value::Bool(true));
    assert_eq!(inside["tool_mm"].as_f64(), Some(215.0));
    let outside = ok_json(&["fk", "--joints=0,0,10,0,0"]);
    assert_eq!(outside["within_limits"], Value::Bool(false));
    assert!(
        outside["violation"]
            .as_str()
            .is_some_and(|v| v.contains("J3")),
        "{outside}"
    );
}

#[test]
fn flag_forms_and_negative_numbers() {
    let equals = ok_json(&["fk", "--joints=-10,60,-60,-60,15"]);
    let space = ok_json(&["fk", "--joints", "-10,60,-60,-60,15"]);
    let spaced_entries = ok_json(&["fk", "--joints= -10, 60, -60, -60, 15 "]);
    assert_eq!(equals, space);
    assert_eq!(equals, spaced_entries);
    let pretty = run(&["fk", "--joints=-10,60,-60,-60,15", "--pretty"]);
    assert!(
        pretty.stdout.lines().count() > 3,
        "--pretty should indent: {}",
        pretty.stdout
    );
    assert_eq!(
        serde_json::from_str::<Value>(&pretty.stdout).ok(),
        Some(equals)
    );
    let a = jog(&[-10.0, 60.0, -60.0, -60.0, 15.0], "y", -5.0);
    let b = ok_json(&[
        "jog",
        "--from",
        "-10,60,-60,-60,15",
        "--axis",
        "y",
        "--delta-mm",
        "-5",
    ]);
    assert_eq!(a, b);
}

#[test]
fn jog_worked_figures_of_the_reference() {
    // From θ = (0, 60, −60, −60, 15)° three +20 mm jogs in y: Δ and θ1 as in docs/ROBOT.md §5.
    let mut from = vec![0.0, 60.0, -60.0, -60.0, 15.0];
    for (step, (delta_deg, waist_deg)) in [(3.0327, 3.0327), (3.0158, 6.0485), (2.9826, 9.0311)]
        .into_iter()
        .enumerate()
    {
        let out = jog(&from, "y", 20.0);
        for name in [
            "alpha_deg",
            "alpha_prime_deg",
            "delta_literal_deg",
            "delta_deg",
            "case",
            "frame_from",
            "frame_uncorrected",
            "frame_target",
            "target_deg",
            "duration_secs",
            "leading_joint",
        ] {
            assert!(out.get(name).is_some(), "jog output lacks {name}: {out}");
        }
        let what = format!("jog {step}");
        assert_eq!(out["case"], "normal", "{what}");
        assert!(
            (num(&out["delta_deg"], "delta_deg") - delta_deg).abs() < FIGURE_TOL_DEG,
            "{what}: {}",
            out["delta_deg"]
        );
        // Normal case: the literal Δ is the applied one, α' the heading of a⁰.
        assert_eq!(out["delta_deg"], out["delta_literal_deg"], "{what}");
        let (alpha, alpha_prime) = (
            num(&out["alpha_deg"], "α"),
            num(&out["alpha_prime_deg"], "α'"),
        );
        assert!(
            (alpha - alpha_prime - delta_deg).abs() < FIGURE_TOL_DEG,
            "{what}: α {alpha} α' {alpha_prime}"
        );
        let target = vec_of(&out["target_deg"], "target_deg");
        assert!(
            (target[0] - waist_deg).abs() < FIGURE_TOL_DEG,
            "{what}: θ1 {}",
            target[0]
        );
        assert!(
            (target[4] - 15.0).abs() < ANGLE_TOL_DEG,
            "{what}: θ5 {}",
            target[4]
        );
        // φ stays.
        assert!(
            (target[1] + target[2] + target[3] - (-60.0)).abs() < ANGLE_TOL_DEG,
            "{what}: φ {target:?}"
        );
        // The target frame: TCP moved by +20 mm in y, the z row unchanged, reachable (residual 0).
        let (s, t) = (
            frame_of(&out["frame_from"], "frame_from"),
            frame_of(&out["frame_target"], "frame_target"),
        );
        assert_close(
            &column(&t, 3),
            &[s[0][3], s[1][3] + 20.0, s[2][3]],
            LENGTH_TOL_MM,
            &what,
        );
        assert_close(&t[2], &s[2], UNIT_TOL, &format!("{what}: z row"));
        let uncorrected = frame_of(&out["frame_uncorrected"], "frame_uncorrected");
        assert_close(
            &[uncorrected[0][0], uncorrected[1][2]],
            &[s[0][0], s[1][2]],
            0.0,
            &format!("{what}: RS kept"),
        );
        assert!(
            num(&out["residual_target_mm"], "residual").abs() < 1e-9,
            "{what}"
        );
        assert!(
            num(&out["residual_uncorrected_mm"], "residual").abs() > 1.0,
            "{what}"
        );
        assert_close(
            &column(&frame_of(&out["frame_reached"], "frame_reached"), 3),
            &column(&t, 3),
            1e-9,
            &what,
        );
        let duration = num(&out["duration_secs"], "duration_secs");
        assert!(
            duration > 0.0 && duration < 2.0,
            "{what}: duration {duration}"
        );
        assert_eq!(
            out["leading_joint"].as_u64(),
            Some(1),
            "{what}: the waist turns most"
        );
        assert_eq!(out["ik_kind"], "one", "{what}");
        from = target;
    }
}

#[test]
fn jog_antiparallel_takes_delta_modulo_pi() {
    // φ = 110°: the tool points up and back towards the waist axis (a⁰ against p⁰).
    let start = [0.0, 50.0, -20.0, 80.0, 0.0];
    let s = fk_frame(start);
    let (a, p) = (column(&s, 2), column(&s, 3));
    assert!(
        a[0] * p[0] + a[1] * p[1] < 0.0 && p[0] > 100.0,
        "a⁰ {a:?} should point against p⁰ {p:?}"
    );
    for (axis, delta_mm) in [("y", 10.0), ("y", -10.0), ("x", -10.0)] {
        let out = jog(&start, axis, delta_mm);
        let what = format!("{axis} {delta_mm}");
        let delta = num(&out["delta_deg"], "delta_deg");
        if axis == "x" {
            // A radial jog: α = α' ± 180° exactly, Δ = 0.
            assert_eq!(out["case"], "antiparallel", "{what}");
            assert!(delta.abs() < ANGLE_TOL_DEG, "{what}: Δ {delta}");
        } else {
            assert_eq!(out["case"], "antiparallel", "{what}");
            assert!(
                delta.abs() <= 90.0 && delta.abs() > 0.1,
                "{what}: Δ {delta}"
            );
            assert_eq!(delta.signum(), delta_mm.signum(), "{what}");
        }
        let literal = num(&out["delta_literal_deg"], "delta_literal_deg");
        assert!(literal.abs() > 90.0, "{what}: literal Δ {literal}");
        assert!(
            ((literal - delta).abs() - 180.0).abs() < ANGLE_TOL_DEG,
            "{what}: literal {literal} vs Δ {delta}"
        );
        let target = vec_of(&out["target_deg"], "target_deg");
        // No wrist flip: θ5 and φ stay, θ1 turns by Δ.
        assert!(target[4].abs() < ANGLE_TOL_DEG, "{what}: θ5 {}", target[4]);
        assert!(
            (target[1] + target[2] + target[3] - 110.0).abs() < ANGLE_TOL_DEG,
            "{what}: φ"
        );
        assert!(
            (target[0] - delta).abs() < ANGLE_TOL_DEG,
            "{what}: θ1 {} vs Δ {delta}",
            target[0]
        );
    }
}

#[test]
fn jog_with_vertical_tool_keeps_orientation() {
    // a = (0, 0, −1): α' is undefined, no correction, θ5 follows the waist.
    let start = [0.0, 60.0, -60.0, -90.0, 0.0];
    assert_close(
        &column(&fk_frame(start), 2),
        &[0.0, 0.0, -1.0],
        UNIT_TOL,
        "a of the vertical tool",
    );
    let out = jog(&start, "x", -20.0);
    assert_eq!(out["case"], "tool_vertical");
    assert_eq!(out["alpha_prime_deg"], Value::Null);
    assert_eq!(out["delta_literal_deg"], Value::Null);
    assert_eq!(out["delta_deg"].as_f64(), Some(0.0));
    let (s, t) = (
        frame_of(&out["frame_from"], "S"),
        frame_of(&out["frame_target"], "S'"),
    );
    for c in 0..3 {
        assert_close(
            &column(&t, c),
            &column(&s, c),
            0.0,
            "orientation kept exactly",
        );
    }
    // Sideways: θ1 turns to atan2(p_y, p_x) and θ5 turns with it.
    let start = [0.0, 60.0, -70.0, -80.0, 0.0];
    let p = column(&fk_frame(start), 3);
    let out = jog(&start, "y", 20.0);
    assert_eq!(out["case"], "tool_vertical");
    let target = vec_of(&out["target_deg"], "target_deg");
    let heading = 20f64.atan2(p[0]).to_degrees();
    assert!(
        (target[0] - heading).abs() < ANGLE_TOL_DEG,
        "θ1 {} vs {heading}",
        target[0]
    );
    assert!(
        (target[4] - target[0]).abs() < ANGLE_TOL_DEG,
        "θ5 {} should follow θ1 {}",
        target[4],
        target[0]
    );
    let reached = frame_of(&out["frame_reached"], "frame_reached");
    assert_close(
        &column(&reached, 2),
        &[0.0, 0.0, -1.0],
        UNIT_TOL,
        "still vertical",
    );
}

#[test]
fn jog_onto_the_waist_axis() {
    let start = [0.0, 60.0, 0.0, 60.0, 0.0];
    let p = column(&fk_frame(start), 3);
    let out = jog(&start, "x", -p[0]);
    assert_eq!(out["case"], "on_axis", "{out}");
    assert_eq!(out["alpha_deg"], Value::Null);
    assert_eq!(out["delta_deg"].as_f64(), Some(0.0));
    let target = vec_of(&out["target_deg"], "target_deg");
    assert!(target[0].abs() < ANGLE_TOL_DEG, "θ1 from a⁰: {target:?}");
    let reached = column(&frame_of(&out["frame_reached"], "frame_reached"), 3);
    assert!(
        reached[0].hypot(reached[1]) < 1e-6,
        "TCP on the axis: {reached:?}"
    );
}

#[test]
fn zero_jog_has_no_leading_joint() {
    let start = [0.0, 60.0, -60.0, -60.0, 15.0];
    let out = jog(&start, "z", 0.0);
    assert_eq!(out["leading_joint"], Value::Null, "{out}");
    assert_eq!(out["duration_secs"].as_f64(), Some(0.0));
    assert_close(
        &vec_of(&out["target_deg"], "target_deg"),
        &start,
        1e-9,
        "target = start",
    );
}

/// `rm501 jog --axis=p|r` (`--delta-deg`) or `--axis=tool` (`--delta-mm`); returns its JSON.
#[track_caller]
fn pose_jog(from_deg: &[f64], axis: &str, step: f64) -> Value {
    let flag = if axis == "tool" {
        "delta-mm"
    } else {
        "delta-deg"
    };
    ok_json(&[
        "jog",
        &format!("--from={}", list(from_deg)),
        &format!("--axis={axis}"),
        &format!("--{flag}={step:?}"),
    ])
}

/// The fields every pose jog prints, and what P, R and TOOL keep: the waist, and the pose
/// reached is the frame asked for.
#[track_caller]
fn check_pose_jog(out: &Value, from: &[f64], axis: &str, step: f64) -> [[[f64; 4]; 3]; 2] {
    assert_eq!(out["axis"], axis, "{out}");
    let (step_field, other) = if axis == "tool" {
        ("delta_mm", "delta_deg")
    } else {
        ("delta_deg", "delta_mm")
    };
    assert_eq!(out[step_field].as_f64(), Some(step), "{out}");
    assert!(out.get(other).is_none(), "{out}");
    assert_eq!(out["correction"], Value::Null, "{out}");
    for absent in ["alpha_deg", "case", "frame_uncorrected", "changed_elements"] {
        assert!(out.get(absent).is_none(), "{absent} in {out}");
    }
    assert_close(
        &vec_of(&out["from_deg"], "from_deg"),
        from,
        0.0,
        "from echo",
    );
    let target = vec_of(&out["target_deg"], "target_deg");
    assert_eq!(target[0], from[0], "the waist is kept: {out}");
    let (asked, reached) = (
        frame_of(&out["frame_target"], "frame_target"),
        frame_of(&out["frame_reached"], "frame_reached"),
    );
    for r in 0..3 {
        assert_close(&reached[r], &asked[r], LENGTH_TOL_MM, "frame reached");
    }
    assert!(num(&out["reached_position_error_mm"], "error") < LENGTH_TOL_MM);
    assert!(num(&out["reached_orientation_error"], "error") < UNIT_TOL);
    assert!(num(&out["duration_secs"], "duration") > 0.0 || step == 0.0);
    let pose = |which: &str| {
        let p = &out[which];
        ["x_mm", "y_mm", "z_mm", "p_deg", "r_deg"].map(|k| num(&p[k], which))
    };
    let (before, after) = (pose("pose_from"), pose("pose_target"));
    let expected_change = match axis {
        "p" => [0.0, 0.0, 0.0, step, 0.0],
        "r" => [0.0, 0.0, 0.0, 0.0, step],
        _ => [0.0; 5],
    };
    let change: Vec<f64> = (0..5).map(|i| after[i] - before[i]).collect();
    if axis == "tool" {
        assert_close(&change[3..], &[0.0, 0.0], ANGLE_TOL_DEG, "tool keeps p, r");
    } else {
        assert_close(&change, &expected_change, 1e-9, &format!("{axis} {step}"));
    }
    [frame_of(&out["frame_from"], "frame_from"), reached]
}

#[test]
fn pose_jogs_pitch_and_roll_about_the_tcp_and_tool_along_a() {
    let home = [0.0, 60.0, -60.0, -60.0, 0.0];
    // ±P from home: the TCP held, p = θ2 + θ3 + θ4 from −60° to −70°.
    let out = pose_jog(&home, "p", -10.0);
    let [from, reached] = check_pose_jog(&out, &home, "p", -10.0);
    assert_close(
        &column(&reached, 3),
        &column(&from, 3),
        LENGTH_TOL_MM,
        "TCP",
    );
    assert_close(
        &column(&reached, 2),
        &[70f64.to_radians().cos(), 0.0, -(70f64.to_radians().sin())],
        UNIT_TOL,
        "a at p = −70°",
    );
    let t = vec_of(&out["target_deg"], "target_deg");
    assert!((t[1] + t[2] + t[3] + 70.0).abs() < ANGLE_TOL_DEG, "{t:?}");
    assert_eq!(out["leading_joint"], 3, "{out}");
    // ±R: θ5 only.
    let start = [10.0, 60.0, -60.0, -60.0, 15.0];
    let out = pose_jog(&start, "r", 30.0);
    check_pose_jog(&out, &start, "r", 30.0);
    let t = vec_of(&out["target_deg"], "target_deg");
    assert_close(&t, &[10.0, 60.0, -60.0, -60.0, 45.0], ANGLE_TOL_DEG, "roll");
    assert_eq!(out["leading_joint"], 5, "{out}");
    // TOOL: the TCP moves along a, the orientation stays.
    let out = pose_jog(&start, "tool", 20.0);
    let [from, reached] = check_pose_jog(&out, &start, "tool", 20.0);
    let a = column(&from, 2);
    let expected: Vec<f64> = (0..3).map(|i| from[i][3] + 20.0 * a[i]).collect();
    assert_close(
        &column(&reached, 3),
        &expected,
        LENGTH_TOL_MM,
        "TCP along a",
    );
    for c in 0..3 {
        assert_close(
            &column(&reached, c),
            &column(&from, c),
            UNIT_TOL,
            "rotation",
        );
    }
    // Across the waist axis (the tool pointing up and back over it): θ1 stays.
    let over = [150.0, 100.0, -60.0, 70.0, 20.0];
    let out = pose_jog(&over, "tool", 50.0);
    let [from, reached] = check_pose_jog(&out, &over, "tool", 50.0);
    let facing = |f: &[[f64; 4]; 3]| {
        f[0][3] * 150f64.to_radians().cos() + f[1][3] * 150f64.to_radians().sin()
    };
    assert!(facing(&from) > 0.0 && facing(&reached) < 0.0, "{out}");
    // A zero step is no move, on a bound too.
    let bound = [0.0, 100.0, 0.0, -45.0, 0.0];
    for axis in ["p", "r", "tool"] {
        let out = pose_jog(&bound, axis, 0.0);
        check_pose_jog(&out, &bound, axis, 0.0);
        assert_close(&vec_of(&out["target_deg"], "target"), &bound, 0.0, "zero");
        assert_eq!(out["leading_joint"], Value::Null, "{out}");
    }
}

#[test]
fn refused_pose_jogs_name_the_joint_that_limits() {
    let home = "--from=0,60,-60,-60,0";
    let cases: &[(&[&str], &[&str])] = &[
        // From home J4 reaches −90° at p ≈ −70.9°, J3 −90° at p ≈ −44.4°.
        (&[home, "--axis=p", "--delta-deg=-11"], &["J4", "−90.0"]),
        (&[home, "--axis=p", "--delta-deg=16"], &["J3", "−90.0"]),
        // p = −150° is far out of reach with the TCP held.
        (
            &[home, "--axis=p", "--delta-deg=-90"],
            &["unreachable", "574.7 mm", "194.7 mm beyond"],
        ),
        // A pitch that needs θ4 a full turn round.
        (&[home, "--axis=p", "--delta-deg=-355"], &["J4"]),
        (
            &["--from=0,60,-60,-60,175", "--axis=r", "--delta-deg=10"],
            &["J5", "185.000"],
        ),
        (&[home, "--axis=tool", "--delta-mm=250"], &["unreachable"]),
        (
            &["--from=0,60,10,-60,0", "--axis=r", "--delta-deg=1"],
            &["start", "J3"],
        ),
    ];
    for (args, needles) in cases {
        let mut words = vec!["jog"];
        words.extend_from_slice(args);
        let message = refused(&words);
        for needle in *needles {
            assert!(
                message.contains(needle),
                "jog {args:?}: {message:?} lacks {needle:?}"
            );
        }
    }
}

#[test]
fn refused_jogs_name_the_reason() {
    let cases: &[(&[f64], &str, f64, &[&str])] = &[
        // θ1 is at +150° and a −y step turns it further.
        (
            &[150.0, 60.0, -60.0, -60.0, 0.0],
            "y",
            -20.0,
            &["J1", "150.0"],
        ),
        // θ4 at −90° with a vertical tool: moving sideways needs θ4 < −90°.
        (&[0.0, 60.0, -60.0, -90.0, 0.0], "y", 20.0, &["J4", "−90.0"]),
        // Stretched arm: out of reach.
        (
            &[0.0, 0.0, 0.0, 0.0, 0.0],
            "x",
            10.0,
            &["unreachable", "reach"],
        ),
        // The start itself is out of range (θ3 > 0).
        (&[0.0, 60.0, 10.0, -60.0, 0.0], "y", 1.0, &["start", "J3"]),
    ];
    for &(from, axis, delta_mm, needles) in cases {
        let message = refused(&[
            "jog",
            &format!("--from={}", list(from)),
            &format!("--axis={axis}"),
            &format!("--delta-mm={delta_mm:?}"),
        ]);
        for needle in needles {
            assert!(
                message.contains(needle),
                "jog {from:?} {axis} {delta_mm}: {message:?} lacks {needle:?}"
            );
        }
    }
}

#[test]
fn ik_round_trips_fk() {
    for joints in [
        [10.0, 60.0, -60.0, -60.0, 15.0],
        [-120.0, 95.0, -85.0, 80.0, -170.0],
        [0.0, 30.0, -45.0, 20.0, 90.0],
        [45.0, -20.0, -10.0, -60.0, 0.0],
    ] {
        let fk = ok_json(&["fk", &format!("--joints={}", list(&joints))]);
        let frame = frame_json(&frame_of(&fk["frame"], "frame"));
        // The frame alone, the whole fk output, and with --current.
        for args in [
            vec!["ik".to_owned(), format!("--frame={frame}")],
            vec!["ik".to_owned(), "--frame".to_owned(), fk.to_string()],
            vec![
                "ik".to_owned(),
                format!("--frame={frame}"),
                format!("--current={}", list(&joints)),
            ],
        ] {
            let args: Vec<&str> = args.iter().map(String::as_str).collect();
            let out = ok_json(&args);
            let what = format!("ik of fk {joints:?} ({})", args.len());
            let kind = out["kind"].as_str().unwrap_or_default();
            assert!(kind == "one" || kind == "two", "{what}: kind {kind}");
            assert_eq!(out["reason"], Value::Null, "{what}");
            let solutions: Vec<Vec<f64>> = out["solutions_deg"]
                .as_array()
                .map(|a| a.iter().map(|s| vec_of(s, "solution")).collect())
                .unwrap_or_default();
            let within: Vec<bool> = out["within_limits"]
                .as_array()
                .map(|a| a.iter().filter_map(Value::as_bool).collect())
                .unwrap_or_default();
            assert_eq!(solutions.len(), within.len(), "{what}");
            assert!(solutions.len() <= 4, "{what}");
            // In-limit first, and `kind` counts them.
            let in_limits = within.iter().filter(|w| **w).count();
            assert!(within[..in_limits].iter().all(|w| *w), "{what}: {within:?}");
            assert_eq!(in_limits, if kind == "one" { 1 } else { 2 }, "{what}");
            let found = solutions[..in_limits].iter().any(|s| {
                s.iter()
                    .zip(&joints)
                    .all(|(a, b)| (a - b).abs() < ANGLE_TOL_DEG)
            });
            assert!(found, "{what}: {solutions:?}");
            if args.len() == 3 {
                assert_close(
                    &solutions[0],
                    &joints,
                    ANGLE_TOL_DEG,
                    &format!("{what}: nearest first"),
                );
            }
        }
    }
}

#[test]
fn ik_no_solution_is_not_an_error() {
    // Straight arm pose pushed out to 900 mm: a⁰ ∥ p⁰ still holds, the wrist is out of reach.
    let mut frame = fk_frame([0.0; 5]);
    frame[0][3] = 900.0;
    let out = ok_json(&["ik", &format!("--frame={}", frame_json(&frame))]);
    assert_eq!(out["kind"], "none");
    assert_eq!(out["solutions_deg"].as_array().map(Vec::len), Some(0));
    let reason = out["reason"].as_str().unwrap_or_default();
    assert!(
        reason.contains("unreachable") && reason.contains("reach"),
        "{reason}"
    );
    // Reachable only outside the ranges: the nearest solution's joint is named.
    for (joints, joint) in [
        ([170.0, 30.0, -30.0, 0.0, 0.0], "J1"),
        ([0.0, 110.0, -10.0, 0.0, 0.0], "J2"),
    ] {
        let out = ok_json(&["ik", &format!("--frame={}", frame_json(&fk_frame(joints)))]);
        assert_eq!(out["kind"], "none", "{joints:?}");
        let reason = out["reason"].as_str().unwrap_or_default();
        assert!(
            reason.contains(joint) && reason.contains("above its maximum"),
            "{joints:?}: {reason}"
        );
        assert!(
            out["within_limits"]
                .as_array()
                .is_some_and(|w| !w.is_empty() && w.iter().all(|x| x == false))
        );
    }
}

#[test]
fn ik_reduction_keeps_the_current_waist() {
    // Arm straight up, tool up, TCP on the waist axis: θ1 is free, θ1 + θ5 fixed.
    let frame = frame_json(&fk_frame([0.0, 90.0, 0.0, 0.0, 0.0]));
    let out = ok_json(&["ik", &format!("--frame={frame}"), "--current=30,90,0,0,10"]);
    assert_eq!(out["kind"], "reduction", "{out}");
    let first = vec_of(&out["solutions_deg"][0], "solution");
    assert_close(
        &first,
        &[30.0, 90.0, 0.0, 0.0, -30.0],
        1e-9,
        "reduction solution",
    );
}

#[test]
fn ik_refuses_invalid_frames() {
    // a = (1, 0, 0) but p⁰ = (595, 100): a⁰ not parallel to p⁰.
    let mut frame = fk_frame([0.0; 5]);
    frame[1][3] = 100.0;
    let message = refused(&["ik", &format!("--frame={}", frame_json(&frame))]);
    assert!(
        message.contains("5-axis") && message.contains("not parallel"),
        "{message}"
    );
    // n scaled: not orthonormal.
    let mut frame = fk_frame([0.0; 5]);
    frame[2][0] = 2.0;
    let message = refused(&["ik", &format!("--frame={}", frame_json(&frame))]);
    assert!(message.contains("orthonormal"), "{message}");
    // A left-handed basis (o flipped).
    let mut frame = fk_frame([0.0; 5]);
    frame[1][1] = 1.0;
    let message = refused(&["ik", &format!("--frame={}", frame_json(&frame))]);
    assert!(message.contains("orthonormal"), "{message}");
}

#[test]
fn usage_errors_exit_2_and_name_the_flag() {
    let good_frame = "--frame=[[0,0,1,595],[0,-1,0,0],[1,0,0,250]]";
    let cases: &[(&[&str], &[&str])] = &[
        (&[], &["requires a subcommand", "fk, ik, jog"]),
        (
            &["frobnicate"],
            &["unrecognized subcommand", "'frobnicate'"],
        ),
        (
            &["--frobnicate"],
            &["unexpected argument", "'--frobnicate'"],
        ),
        (
            &["fk"],
            &["required arguments were not provided", "--joints"],
        ),
        (&["fk", "--joints"], &["'--joints", "a value is required"]),
        (
            &["fk", "--joints", "--tool-mm=5"],
            &["'--joints", "'--tool-mm=5'", "missing value"],
        ),
        (
            &["fk", "--joints", "--pretty"],
            &["'--joints", "'--pretty'", "missing value"],
        ),
        (
            &["fk", "--joints=1,2,3"],
            &["--joints", "expected 5", "got 3"],
        ),
        (&["fk", "--joints=1,2,3,4,5,6"], &["--joints", "got 6"]),
        (&["fk", "--joints="], &["--joints", "got 0"]),
        (
            &["fk", "--joints=1,2,NaN,4,5"],
            &["--joints", "NaN", "finite"],
        ),
        (
            &["fk", "--joints=1,2,inf,4,5"],
            &["--joints", "inf", "finite"],
        ),
        (
            &["fk", "--joints=1,2,-infinity,4,5"],
            &["--joints", "finite"],
        ),
        (
            &["fk", "--joints=1,2,abc,4,5"],
            &["--joints", "entry 3", "abc", "not a number"],
        ),
        (&["fk", "--joints=1,2,3,4,5e999"], &["--joints", "finite"]),
        (
            &["fk", "--joints=1,2,3,4,1e7"],
            &["--joints", "out of range"],
        ),
        (
            &["fk", "--joints=0,0,0,0,0", "--bogus=1"],
            &["unexpected argument", "'--bogus'"],
        ),
        (
            &["fk", "--joints=0,0,0,0,0", "--frame=[]"],
            &["unexpected argument", "'--frame'"],
        ),
        (
            &["fk", "--joints=0,0,0,0,0", "--joints=0,0,0,0,0"],
            &["'--joints", "cannot be used multiple times"],
        ),
        (
            &["fk", "--joints=0,0,0,0,0", "--pretty", "--pretty"],
            &["'--pretty'", "cannot be used multiple times"],
        ),
        (
            &["fk", "0,0,0,0,0"],
            &["unexpected argument", "'0,0,0,0,0'"],
        ),
        (
            &["fk", "--joints=0,0,0,0,0", "--tool-mm=0"],
            &["--tool-mm", "out of range"],
        ),
        (
            &["fk", "--joints=0,0,0,0,0", "--tool-mm=-5"],
            &["--tool-mm", "out of range"],
        ),
        (
            &["fk", "--joints=0,0,0,0,0", "--tool-mm=1001"],
            &["--tool-mm", "out of range"],
        ),
        (
            &["fk", "--joints=0,0,0,0,0", "--tool-mm=nan"],
            &["--tool-mm", "finite"],
        ),
        (
            &["fk", "--joints=0,0,0,0,0", "--tool-mm=5,6"],
            &["--tool-mm", "expected 1"],
        ),
        (
            &["fk", "--joints=0,0,0,0,0", "--pretty=yes"],
            &["'--pretty'", "unexpected value 'yes'"],
        ),
        (
            &["ik"],
            &["required arguments were not provided", "--frame"],
        ),
        (
            &["ik", "--frame=[[0,0,1,595],[0,-1,0,0]"],
            &["--frame", "JSON"],
        ),
        (
            &["ik", "--frame=[[0,0,1,595],[0,-1,0,0]]"],
            &["--frame", "2 rows"],
        ),
        (
            &["ik", "--frame=[[0,0,1],[0,-1,0],[1,0,0]]"],
            &["--frame", "row 1 has 3"],
        ),
        (
            &["ik", "--frame=[[0,0,1,\"x\"],[0,-1,0,0],[1,0,0,250]]"],
            &["--frame", "[1][4]", "not a number"],
        ),
        (&["ik", "--frame={\"rows\":1}"], &["--frame", "frame"]),
        (&["ik", "--frame=42"], &["--frame", "array"]),
        (
            &[
                "ik",
                "--frame=[[0,0,1,595],[0,-1,0,0],[1,0,0,250],[0,0,1,1]]",
            ],
            &["--frame", "bottom row"],
        ),
        (
            &["ik", "--frame=[[0,0,1,1e300],[0,-1,0,0],[1,0,0,250]]"],
            &["--frame", "out of range"],
        ),
        (
            &["ik", good_frame, "--current=1,2"],
            &["--current", "expected 5"],
        ),
        (
            &["jog", "--from=0,60,-60,-60,15", "--axis=w", "--delta-mm=1"],
            &["--axis", "'w'"],
        ),
        (
            &["jog", "--from=0,60,-60,-60,15", "--axis=x"],
            &["required arguments were not provided", "--delta-mm"],
        ),
        (
            &["jog", "--from=0,60,-60,-60,15", "--axis=p"],
            &["required arguments were not provided", "--delta-deg"],
        ),
        (
            &["jog", "--from=0,60,-60,-60,15", "--axis=p", "--delta-mm=1"],
            &[
                "--axis=p",
                "give the step as --delta-deg",
                "Usage: rm501 jog",
            ],
        ),
        (
            &[
                "jog",
                "--from=0,60,-60,-60,15",
                "--axis=tool",
                "--delta-deg=1",
            ],
            &["--axis=tool", "give the step as --delta-mm"],
        ),
        (
            &["jog", "--from=0,60,-60,-60,15", "--axis=y", "--delta-deg=1"],
            &["--axis=y", "give the step as --delta-mm"],
        ),
        (
            &[
                "jog",
                "--from=0,60,-60,-60,15",
                "--axis=r",
                "--delta-deg=1",
                "--delta-mm=1",
            ],
            &["cannot be used with"],
        ),
        (
            &[
                "jog",
                "--from=0,60,-60,-60,15",
                "--axis=r",
                "--delta-deg=361",
            ],
            &["--delta-deg", "out of range"],
        ),
        (
            &[
                "jog",
                "--from=0,60,-60,-60,15",
                "--axis=pitch",
                "--delta-deg=1",
            ],
            &["--axis", "'pitch' is not an axis"],
        ),
        (
            &["jog", "--from=0,60,-60,-60,15", "--delta-mm=1"],
            &["required arguments were not provided", "--axis"],
        ),
        (
            &["jog", "--axis=x", "--delta-mm=1"],
            &["required arguments were not provided", "--from"],
        ),
        (
            &[
                "jog",
                "--from=0,60,-60,-60,15",
                "--axis=x",
                "--delta-mm=nan",
            ],
            &["--delta-mm", "finite"],
        ),
        (
            &[
                "jog",
                "--from=0,60,-60,-60,15",
                "--axis=x",
                "--delta-mm=1e9",
            ],
            &["--delta-mm", "out of range"],
        ),
        (
            &["jog", "--from=0,60,-60,-60", "--axis=x", "--delta-mm=1"],
            &["--from", "expected 5", "got 4"],
        ),
        (
            &[
                "jog",
                "--from=0,60,-60,-60,15",
                "--axis=x",
                "--delta-mm=1",
                "--joints=0,0,0,0,0",
            ],
            &["unexpected argument", "'--joints'"],
        ),
    ];
    for (args, needles) in cases {
        usage_error(args, needles);
    }
}

#[test]
fn help_and_version() {
    let cases: &[(&[&str], &[&str])] = &[
        (&["--help"], &["Usage", "rm501 fk", "rm501 ik", "rm501 jog"]),
        (&["-h"], &["Usage", "rm501 jog"]),
        (&["help"], &["Usage"]),
        (&["fk", "--help"], &["rm501 fk", "--joints", "--tool-mm"]),
        (&["fk", "--joints=1,2", "-h"], &["rm501 fk"]),
        (&["ik", "-h"], &["rm501 ik", "--frame", "--current"]),
        (
            &["jog", "--help"],
            &["rm501 jog", "--from", "--axis", "--delta-mm"],
        ),
        (&["help", "jog"], &["rm501 jog"]),
        (&["fk", "--joints", "--help"], &["rm501 fk"]),
        (&["help", "help"], &["Usage"]),
        (&["--version"], &["rm501", env!("CARGO_PKG_VERSION")]),
        (&["-V"], &[env!("CARGO_PKG_VERSION")]),
    ];
    for (args, needles) in cases {
        let r = run(args);
        assert_eq!(
            r.code, 0,
            "rm501 {args:?}: exit {}, stderr {}",
            r.code, r.stderr
        );
        for needle in *needles {
            assert!(
                r.stdout.contains(needle),
                "rm501 {args:?}: stdout lacks {needle:?}: {}",
                r.stdout
            );
        }
    }
}

/// The help is clap's, generated from one declaration: `-h`, `--help` and `rm501 help <sub>` print
/// the same text, which tells units, conventions, what each subcommand prints and the exit
/// statuses, in lines of at most 100 characters.
#[test]
fn help_texts_agree_and_explain() {
    let main = run(&["--help"]).stdout;
    for (args, same) in [
        (&["-h"][..], &["--help"][..]),
        (&["help"], &["--help"]),
        (&["fk", "-h"], &["fk", "--help"]),
        (&["help", "fk"], &["fk", "--help"]),
        (&["ik", "-h"], &["ik", "--help"]),
        (&["help", "ik"], &["ik", "--help"]),
        (&["jog", "-h"], &["jog", "--help"]),
        (&["help", "jog"], &["jog", "--help"]),
    ] {
        assert_eq!(
            run(args).stdout,
            run(same).stdout,
            "rm501 {args:?} vs {same:?}"
        );
    }
    for needle in [
        "degrees",
        "millimetres",
        "positive up",
        "--name=value or --name value",
        "0  success",
        "1  refused",
        "2  bad usage",
        "3  internal failure",
    ] {
        assert!(
            main.contains(needle),
            "rm501 --help lacks {needle:?}: {main}"
        );
    }
    let cases: &[(&str, &[&str])] = &[
        (
            "fk",
            &[
                "--joints",
                "--tool-mm",
                "--pretty",
                "\"within_limits\"",
                "1000",
            ],
        ),
        (
            "ik",
            &[
                "--frame",
                "--current",
                "FLOAT'Image",
                "\"kind_task\"",
                "exit 1",
            ],
        ),
        (
            "jog",
            &[
                "--from",
                "--axis",
                "--delta-mm",
                "10000",
                "duration_secs",
                "--delta-deg",
                "360",
                "p = θ2+θ3+θ4",
                "\"correction\": null",
            ],
        ),
    ];
    for (subcommand, needles) in cases {
        let help = run(&[subcommand, "--help"]).stdout;
        for needle in *needles {
            assert!(
                help.contains(needle),
                "rm501 {subcommand} --help lacks {needle:?}: {help}"
            );
        }
    }
    for args in [
        &["--help"][..],
        &["fk", "--help"],
        &["ik", "--help"],
        &["jog", "--help"],
    ] {
        for line in run(args).stdout.lines() {
            assert!(
                line.chars().count() <= 100 && line == line.trim_end(),
                "rm501 {args:?}: line too long or with trailing spaces: {line:?}"
            );
        }
    }
}

#[test]
fn hostile_inputs_never_panic() {
    // Each must end with exit 0, 1 or 2, and `run` already fails on a panic message.
    let cases: &[&[&str]] = &[
        &["fk", "--joints=1e6,-1e6,1e6,-1e6,1e6"],
        &["fk", "--joints=1e-320,0,0,0,0"],
        &["ik", "--frame=[[1e6,0,0,1e6],[0,1,0,0],[0,0,1,0]]"],
        &["ik", "--frame=[[0,0,0,0],[0,0,0,0],[0,0,0,0]]"],
        &["ik", "--frame=[[1,0,0,0],[0,1,0,0],[0,0,1,0]]"],
        &["ik", "--frame=[[0,0,1,1e6],[0,-1,0,0],[1,0,0,-1e6]]"],
        &[
            "ik",
            "--frame=[[0,0,1,595],[0,-1,0,0],[1,0,0,250]]",
            "--current=1e6,1e6,1e6,1e6,1e6",
        ],
        &["jog", "--from=1e6,0,0,0,0", "--axis=x", "--delta-mm=1"],
        &[
            "jog",
            "--from=0,60,-60,-60,15",
            "--axis=z",
            "--delta-mm=10000",
        ],
        &[
            "jog",
            "--from=0,60,-60,-60,15",
            "--axis=z",
            "--delta-mm=-10000",
        ],
        &[
            "jog",
            "--from=0,60,-60,-60,15",
            "--axis=x",
            "--delta-mm=1e-300",
        ],
        &["jog", "--from=0,90,0,0,0", "--axis=z", "--delta-mm=-1"],
        &["jog", "--from=0,90,0,0,0", "--axis=x", "--delta-mm=1"],
        &[
            "jog",
            "--from=0,60,-60,-60,15",
            "--axis=x",
            "--delta-mm=1",
            "--tool-mm=1e-300",
        ],
        &["ik", "--frame=\u{feff}[]"],
        // Odd words for the command-line parser.
        &["--"],
        &["-"],
        &[""],
        &["fk", ""],
        &["fk", "--"],
        &["fk", "--", "--joints=0,0,0,0,0"],
        &["fk", "--joints=0,0,0,0,0", "--"],
        &["fk", "---joints=0,0,0,0,0"],
        &["fk", "--=0"],
        &["fk", "-j", "0,0,0,0,0"],
        &["fk", "--joints", "-"],
        &["fk", "--joints", "--"],
        &["help", "frobnicate"],
    ];
    for args in cases {
        let r = run(args);
        assert!(
            (0..=2).contains(&r.code),
            "rm501 {args:?}: exit {} stderr {}",
            r.code,
            r.stderr
        );
        if r.code <= 1 {
            assert!(
                serde_json::from_str::<Value>(&r.stdout).is_ok(),
                "rm501 {args:?}: stdout not JSON: {}",
                r.stdout
            );
        }
    }
}

#[cfg(unix)]
#[test]
fn non_unicode_argument_is_a_usage_error() {
    use std::os::unix::ffi::OsStrExt;
    let bad = std::ffi::OsStr::from_bytes(b"--joints=\xff,0,0,0,0");
    let output = Command::new(env!("CARGO_BIN_EXE_rm501"))
        .arg("fk")
        .arg(bad)
        .output()
        .unwrap_or_else(|e| panic!("cannot start rm501: {e}"));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("UTF-8") && stderr.contains("--joints") && !stderr.contains("panicked"),
        "{stderr}"
    );
}

// ---------------------------------------------------------------------------------------------
// Issue 6: the edges — near the waist axis, on the joint bounds, the refused joint, θ5 and
// `--current`, frames at Ada FLOAT precision. Each named test below is one defect's regression;
// the loops around the issue's examples cover the class.

/// The relative precision `rm501 ik` takes a frame to (`FRAME_PRECISION`).
const FRAME_PRECISION: f64 = 1e-6;

/// `rm501 ik` of `frame` (with `--current` if given): exit 0 and its JSON, or exit 1 and the
/// refusal's JSON. Exit 2 or a crash fails the test.
#[track_caller]
fn ik_run(frame: &[[f64; 4]; 3], current: Option<[f64; 5]>) -> Result<Value, Value> {
    let frame_arg = format!("--frame={}", frame_json(frame));
    let current_arg = current.map(|c| format!("--current={}", list(&c)));
    let mut args = vec!["ik", frame_arg.as_str()];
    args.extend(current_arg.as_deref());
    let r = run(&args);
    let body: Value = serde_json::from_str(&r.stdout).unwrap_or_else(|e| {
        panic!(
            "rm501 {args:?}: stdout not JSON ({e}): {} {}",
            r.stdout, r.stderr
        )
    });
    match r.code {
        0 => Ok(body),
        1 => Err(body),
        code => panic!("rm501 {args:?}: exit {code}: {}", r.stderr),
    }
}

/// The solutions of an `ik` output.
fn solutions(out: &Value) -> Vec<Vec<f64>> {
    out["solutions_deg"]
        .as_array()
        .map(|a| a.iter().map(|s| vec_of(s, "solution")).collect())
        .unwrap_or_default()
}

fn bools(value: &Value) -> Vec<bool> {
    value
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_bool).collect())
        .unwrap_or_default()
}

/// Angle difference in degrees, modulo 360° (θ5 = ±180° is one roll).
fn angle_diff_deg(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    d.min(360.0 - d)
}

/// Whether `solution` is the pose `joints` (θ5 modulo 360°).
fn same_pose(solution: &[f64], joints: &[f64], tol_deg: f64) -> bool {
    solution.len() == 5
        && (0..4).all(|i| (solution[i] - joints[i]).abs() <= tol_deg)
        && angle_diff_deg(solution[4], joints[4]) <= tol_deg
}

/// Largest |element| difference of the rotation parts, and the TCP distance (mm).
fn frame_distance(a: &[[f64; 4]; 3], b: &[[f64; 4]; 3]) -> (f64, f64) {
    let mut rotation = 0.0_f64;
    let mut position_sq = 0.0;
    for r in 0..3 {
        for c in 0..3 {
            rotation = rotation.max((a[r][c] - b[r][c]).abs());
        }
        position_sq += (a[r][3] - b[r][3]).powi(2);
    }
    (rotation, position_sq.sqrt())
}

/// The TCP precision (mm) `rm501 ik` held a frame to, as it reports it: `FRAME_PRECISION` times
/// the TCP's distance or the arm's scale. Checked to stay within a micrometre (the arm reaches
/// under a metre), so "within the precision" below means within 1 µm at most.
#[track_caller]
fn position_precision_mm(out: &Value) -> f64 {
    let sigma = num(
        &out["projection"]["position_precision_mm"],
        "position_precision_mm",
    );
    assert!(
        sigma > 0.0 && sigma <= 1e-3,
        "TCP precision {sigma} mm: {out}"
    );
    sigma
}

/// Checks every solution of an `ik` output against the frame asked for, independently (through
/// `rm501 fk`): the in-limit ones must meet the frame within its precision (never a wrong answer),
/// and the reported `position_error_mm` / `rotation_error` must be what `fk` shows.
#[track_caller]
fn check_solutions_meet(frame: &[[f64; 4]; 3], out: &Value, what: &str) {
    let within = bools(&out["within_limits"]);
    let position_errors = vec_of(&out["position_error_mm"], "position_error_mm");
    let rotation_errors = vec_of(&out["rotation_error"], "rotation_error");
    let all = solutions(out);
    assert_eq!(position_errors.len(), all.len(), "{what}: {out}");
    assert_eq!(rotation_errors.len(), all.len(), "{what}: {out}");
    assert_eq!(
        bools(&out["settled"]).len(),
        all.len(),
        "{what}: settled per solution"
    );
    let sigma_p = position_precision_mm(out);
    for (i, solution) in all.iter().enumerate() {
        let reached = fk_frame([
            solution[0],
            solution[1],
            solution[2],
            solution[3],
            solution[4],
        ]);
        let (rotation, position) = frame_distance(&reached, frame);
        assert!(
            (rotation - rotation_errors[i]).abs() <= 1e-12
                && (position - position_errors[i]).abs() <= 1e-9,
            "{what}: solution {i} reported errors ({}, {} mm) but fk gives ({rotation}, {position} mm)",
            rotation_errors[i],
            position_errors[i]
        );
        if within[i] {
            // a and p as asked, to the frame's precision (×2: rotation and position share it).
            let (a_reached, a_asked) = (column(&reached, 2), column(frame, 2));
            let a_miss = (0..3)
                .map(|k| (a_reached[k] - a_asked[k]).abs())
                .fold(0.0, f64::max);
            assert!(
                a_miss <= 2.0 * FRAME_PRECISION
                    && rotation <= 2.0 * FRAME_PRECISION
                    && position <= 2.0 * sigma_p,
                "{what}: in-limit solution {i} {solution:?} misses the frame: a by {a_miss}, R by {rotation}, p by {position} mm (precision {sigma_p} mm): {out}"
            );
        }
    }
}

/// A rotation by `angle_rad` about the unit `axis`, applied to the rotation part of `frame`
/// (from the left: a turn in the base frame); the TCP stays.
fn rotated(frame: &[[f64; 4]; 3], axis: [f64; 3], angle_rad: f64) -> [[f64; 4]; 3] {
    let (s, c) = angle_rad.sin_cos();
    let [x, y, z] = axis;
    let t = 1.0 - c;
    let rot = [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ];
    let mut out = *frame;
    for r in 0..3 {
        for col in 0..3 {
            out[r][col] = (0..3).map(|k| rot[r][k] * frame[k][col]).sum();
        }
    }
    out
}

/// `x` rounded to `digits` significant decimal digits, as Ada's `FLOAT'Image` prints it.
fn round_significant(x: f64, digits: usize) -> f64 {
    format!("{:.*e}", digits - 1, x).parse().unwrap_or(x)
}

/// `x` as Ada's `FLOAT'Image` prints it: a sign or a space, 7 digits, `E`, a signed 2-digit
/// exponent — ` 3.717649E+02`, `-4.371139E-08`.
fn ada_image(x: f64) -> String {
    let text = format!("{:.6E}", x.abs());
    let (mantissa, exponent) = text.split_once('E').unwrap_or((&text, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    format!(
        "{}{mantissa}E{}{:02}",
        if x.is_sign_negative() && x != 0.0 {
            '-'
        } else {
            ' '
        },
        if exponent < 0 { '-' } else { '+' },
        exponent.abs()
    )
}

/// The frame rows as an Ada program prints them: 12 `FLOAT'Image`s, one row a line.
fn ada_rows(frame: &[[f64; 4]; 3]) -> String {
    frame
        .iter()
        .map(|row| {
            row.iter()
                .map(|v| ada_image(*v))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// The JSON frame with every number in the `FLOAT'Image` form (leading spaces and all).
fn ada_json(frame: &[[f64; 4]; 3]) -> String {
    let rows: Vec<String> = frame
        .iter()
        .map(|row| {
            format!(
                "[{}]",
                row.iter()
                    .map(|v| ada_image(*v))
                    .collect::<Vec<_>>()
                    .join(",")
            )
        })
        .collect();
    format!("[{}]", rows.join(","))
}

#[test]
fn ik_json_has_the_task_kind_settled_errors_and_projection() {
    let out = ok_json(&[
        "ik",
        &format!(
            "--frame={}",
            frame_json(&fk_frame([10.0, 60.0, -60.0, -60.0, 15.0]))
        ),
    ]);
    for name in [
        "kind",
        "kind_task",
        "solutions_deg",
        "within_limits",
        "settled",
        "reason",
        "branches",
        "elbows",
        "violations",
        "position_error_mm",
        "rotation_error",
        "projection",
        "tool_mm",
    ] {
        assert!(out.get(name).is_some(), "ik output lacks {name}: {out}");
    }
    assert_eq!(out["kind_task"], "EINE_LOESUNG");
    for name in [
        "orthonormality_deviation",
        "degeneracy_residual_mm",
        "degeneracy_angle_deg",
        "position_change_mm",
        "rotation_change",
        "reach_gap_mm",
        "reduced",
        "position_precision_mm",
        "rotation_precision",
    ] {
        assert!(
            out["projection"].get(name).is_some(),
            "projection lacks {name}: {out}"
        );
    }
    assert_eq!(
        out["projection"]["rotation_precision"].as_f64(),
        Some(FRAME_PRECISION)
    );
    // Computed in f64: the projection is rounding only, every solution meets the frame.
    assert!(
        num(
            &out["projection"]["position_change_mm"],
            "position_change_mm"
        ) < 1e-9,
        "{out}"
    );
    let errors = vec_of(&out["position_error_mm"], "position_error_mm");
    assert!(errors.iter().all(|e| *e < 1e-9), "{out}");
    // Every kind with its Ada name; REDUKTIONSLUESUNG letter for letter as the task spells it.
    let cases: [(Vec<String>, &str, &str); 4] = [
        (
            vec![format!(
                "--frame={}",
                frame_json(&fk_frame([10.0, 60.0, -60.0, -60.0, 15.0]))
            )],
            "one",
            "EINE_LOESUNG",
        ),
        (
            vec![format!(
                "--frame={}",
                frame_json(&fk_frame([-150.0, 100.0, 0.0, 90.0, -180.0]))
            )],
            "two",
            "ZWEI_LOESUNGEN",
        ),
        (
            vec!["--frame=[[0,0,1,900],[0,-1,0,0],[1,0,0,250]]".into()],
            "none",
            "KEINE_LOESUNG",
        ),
        (
            vec![
                format!(
                    "--frame={}",
                    frame_json(&fk_frame([0.0, 90.0, 0.0, 0.0, 0.0]))
                ),
                "--current=30,90,0,0,10".into(),
            ],
            "reduction",
            "REDUKTIONSLUESUNG",
        ),
    ];
    for (args, kind, kind_task) in cases {
        let mut words = vec!["ik"];
        words.extend(args.iter().map(String::as_str));
        let out = ok_json(&words);
        assert_eq!(out["kind"], kind, "{words:?}: {out}");
        assert_eq!(out["kind_task"], kind_task, "{words:?}: {out}");
    }
}

/// Issue 6, item 1: a TCP a hair off the waist axis must not take θ1 from rounding noise and
/// drop the sideways part of a.
#[test]
fn issue6_1_near_the_waist_axis_no_wrong_orientation() {
    let base = fk_frame([0.0, 84.0, 0.0, 16.646, 0.0]);
    // The issue's frame: p = (0, 1e-7, 839.2176).
    let mut frame = base;
    frame[0][3] = 0.0;
    frame[1][3] = 1e-7;
    frame[2][3] = 839.2176;
    let out = ik_run(&frame, None)
        .unwrap_or_else(|refusal| panic!("the issue's frame is a pose: {refusal}"));
    let kind = out["kind"].as_str().unwrap_or_default();
    assert!(kind == "one" || kind == "two", "{out}");
    check_solutions_meet(&frame, &out, "issue 6.1 frame");
    // The class: |p⁰| from 0 through the thresholds to clearly off the axis, in every direction,
    // with the tool tilted (a⁰ ≠ 0) and nearly vertical. Each gives a solution that meets a and p,
    // or a typed FRAMEINVALID — never a wrong answer.
    let near_vertical = fk_frame([0.0, 90.0, 0.0, 1e-5, 0.0]);
    for (name, start) in [("tilted", base), ("near vertical", near_vertical)] {
        for radius_mm in [
            0.0, 1e-12, 1e-10, 1e-9, 2e-9, 1e-8, 1e-7, 1e-6, 1e-5, 1e-4, 1e-3, 1e-2,
        ] {
            for heading_deg in [0.0, 45.0, 90.0, 180.0, 250.0] {
                let (s, c) = f64::to_radians(heading_deg).sin_cos();
                let mut frame = start;
                frame[0][3] = radius_mm * c;
                frame[1][3] = radius_mm * s;
                let what = format!("{name}: p⁰ = {radius_mm} mm at {heading_deg}°");
                match ik_run(&frame, None) {
                    Ok(out) => check_solutions_meet(&frame, &out, &what),
                    Err(refusal) => assert_eq!(
                        refusal["refusal"]["kind"], "invalid_frame",
                        "{what}: {refusal}"
                    ),
                }
            }
        }
    }
}

/// Issue 6, item 2: a pose on a bound with a straight elbow is in range, and a zero-length jog
/// from it is no move.
#[test]
fn issue6_2_poses_on_a_bound_are_solved_and_zero_jogs_accepted() {
    let on_bounds: [[f64; 5]; 9] = [
        [0.0, 100.0, 0.0, -45.0, 0.0],   // the issue's: J2 max, straight elbow
        [33.0, 0.0, -0.001, -90.0, 0.0], // the issue's: J4 min, nearly straight elbow
        [-150.0, 100.0, 0.0, 90.0, -180.0], // the issue's: J1, J2, J4, J5 on bounds
        [150.0, -30.0, 0.0, 90.0, 180.0],
        [0.0, 60.0, -90.0, 90.0, 0.0],
        [20.0, 45.0, 0.0, -90.0, 180.0],
        [-45.0, 80.0, -1e-7, 30.0, -180.0],
        [10.0, 100.0, -90.0, -90.0, 45.0],
        [0.0, 30.0, -1e-6, 60.0, 90.0],
    ];
    for joints in on_bounds {
        let frame = fk_frame(joints);
        for current in [None, Some(joints)] {
            let what = format!("ik of fk{joints:?} with --current {current:?}");
            let out = ik_run(&frame, current).unwrap_or_else(|refusal| panic!("{what}: {refusal}"));
            let kind = out["kind"].as_str().unwrap_or_default();
            assert!(kind != "none", "{what}: kind none, {}", out["reason"]);
            let within = bools(&out["within_limits"]);
            let found = solutions(&out)
                .iter()
                .zip(&within)
                // A straight elbow turns 1e-16 of rounding into ~1e-6° of θ2, θ3, θ4 (the FK still
                // meets the frame to 1e-13 mm): the pose comes back to 1e-5°.
                .any(|(s, w)| *w && same_pose(s, &joints, 1e-5));
            assert!(
                found,
                "{what}: the pose is not among the in-limit solutions: {out}"
            );
            let text = out.to_string();
            assert!(
                !text.contains(", 0.000° above") && !text.contains(", 0.000° below"),
                "{what}: {text}"
            );
            check_solutions_meet(&frame, &out, &what);
        }
        for axis in ["x", "y", "z"] {
            let out = jog(&joints, axis, 0.0);
            // A zero-length jog is no move at all: the target is the start.
            assert_close(
                &vec_of(&out["target_deg"], "target_deg"),
                &joints,
                1e-12,
                &format!("zero jog along {axis} from {joints:?}"),
            );
        }
    }
    // ik of fk(−150, 100, 0, 90, −180) is "two": the pose itself and the other waist branch.
    let out = ik_run(&fk_frame([-150.0, 100.0, 0.0, 90.0, -180.0]), None)
        .unwrap_or_else(|r| panic!("{r}"));
    assert_eq!(out["kind"], "two", "{out}");
}

/// Issue 6, item 3: a limit refusal names a joint that the reachable (elbow-down) solution of
/// the branch violates, not the elbow-up one.
#[test]
fn issue6_3_refusal_names_the_joint_of_the_reachable_elbow() {
    let message = refused(&["jog", "--from=0,-20,0,80,0", "--axis=x", "--delta-mm=-10"]);
    assert!(
        message.contains("J4") && message.contains("95.526"),
        "{message}"
    );
    assert!(!message.contains("J2"), "{message}");
    let r = run(&["jog", "--from=0,-20,0,80,0", "--axis=x", "--delta-mm=-10"]);
    let body: Value = serde_json::from_str(&r.stdout).unwrap_or_default();
    assert_eq!(
        body["refusal"]["limit"]["joint"].as_u64(),
        Some(4),
        "{body}"
    );
    // The same ranking feeds the IK reason: the target frame of that jog (Δ = 0 on the x axis).
    let mut frame = fk_frame([0.0, -20.0, 0.0, 80.0, 0.0]);
    frame[0][3] -= 10.0;
    let out = ik_run(&frame, Some([0.0, -20.0, 0.0, 80.0, 0.0])).unwrap_or_else(|r| panic!("{r}"));
    assert_eq!(out["kind"], "none", "{out}");
    let reason = out["reason"].as_str().unwrap_or_default();
    assert!(reason.contains("J4"), "{reason}");
    // The class: for every refused limit jog, the joint named is violated by an elbow-down
    // solution of the start's waist branch (checked through `ik` of the jog's target).
    for (from, axis, delta) in [
        ([0.0, -20.0, 0.0, 80.0, 0.0], "x", -10.0),
        ([0.0, -20.0, -5.0, 85.0, 0.0], "x", -20.0),
        ([0.0, 95.0, -1.0, -30.0, 0.0], "z", 10.0),
        ([0.0, 60.0, -60.0, -90.0, 0.0], "y", 20.0),
        ([150.0, 60.0, -60.0, -60.0, 0.0], "y", -20.0),
        ([0.0, 0.0, -80.0, 85.0, 0.0], "z", -20.0),
    ] {
        let args = [
            "jog".to_owned(),
            format!("--from={}", list(&from)),
            format!("--axis={axis}"),
            format!("--delta-mm={delta:?}"),
        ];
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let r = run(&args);
        if r.code == 0 {
            continue;
        }
        let body: Value = serde_json::from_str(&r.stdout).unwrap_or_default();
        let refusal = &body["refusal"];
        if refusal["kind"] != "joint_out_of_limit" {
            continue;
        }
        let joint = refusal["limit"]["joint"].as_u64().unwrap_or(0) as usize;
        assert!((1..=5).contains(&joint), "{args:?}: {body}");
        // Rebuild the jog's S' by hand: p moved along the axis, RS turned by Rz(Δ) with
        // Δ = α − α' taken modulo 180° (the normal and antiparallel cases; none here is on the
        // axis or has a vertical tool).
        let start = fk_frame(from);
        let mut target = start;
        let k = ["x", "y", "z"].iter().position(|a| *a == axis).unwrap_or(0);
        target[k][3] += delta;
        let (alpha, alpha_prime) = (
            target[1][3].atan2(target[0][3]),
            start[1][2].atan2(start[0][2]),
        );
        let mut d = (alpha - alpha_prime).rem_euclid(std::f64::consts::TAU);
        if d > std::f64::consts::PI {
            d -= std::f64::consts::TAU;
        }
        if d.abs() > std::f64::consts::FRAC_PI_2 {
            d -= d.signum() * std::f64::consts::PI;
        }
        let target = rotated(&target, [0.0, 0.0, 1.0], d);
        let out = match ik_run(&target, Some(from)) {
            Ok(out) => out,
            Err(refusal) => panic!("{args:?}: S' rebuilt is not a pose: {refusal}"),
        };
        let violated_by_reachable_elbow = solutions(&out).iter().enumerate().any(|(i, s)| {
            out["elbows"][i] == "down"
                && angle_diff_deg(s[0], from[0]) < 90.0
                && out["violations"][i]
                    .as_str()
                    .is_some_and(|v| v.starts_with(&format!("J{joint} ")))
        });
        assert!(
            violated_by_reachable_elbow,
            "{args:?}: J{joint} named, but the elbow-down solution of the branch does not violate it: {out}"
        );
    }
}

/// Issue 6, item 4: the kind does not depend on `--current` (θ5's representative).
#[test]
fn issue6_4_kind_does_not_depend_on_current() {
    for joints in [
        [0.0, 60.0, -60.0, -60.0, -175.0], // the issue's
        [0.0, 60.0, -60.0, -60.0, 175.0],
        [30.0, 45.0, -30.0, 10.0, 179.9],
        [-100.0, 80.0, -20.0, -45.0, -179.9],
        [0.0, 90.0, 0.0, 0.0, 170.0],
    ] {
        let frame = fk_frame(joints);
        let reference = ik_run(&frame, None).unwrap_or_else(|r| panic!("{r}"));
        for current in [
            [0.0, 60.0, -60.0, -60.0, 5.1], // the issue's
            [0.0, 60.0, -60.0, -60.0, 4.9],
            joints,
            [0.0, 0.0, 0.0, 0.0, 0.0],
            [
                joints[0],
                joints[1],
                joints[2],
                joints[3],
                joints[4] + 180.0,
            ],
            [120.0, -20.0, -80.0, 80.0, -170.0],
            [-140.0, 90.0, -5.0, 0.0, 179.0],
        ] {
            let out = ik_run(&frame, Some(current)).unwrap_or_else(|r| panic!("{r}"));
            let what = format!("ik of fk{joints:?} with --current={current:?}");
            assert_eq!(
                out["kind"], reference["kind"],
                "{what}: {out} vs {reference}"
            );
            assert_eq!(out["kind_task"], reference["kind_task"], "{what}");
            assert_eq!(out["reason"], reference["reason"], "{what}");
            // (A reduction keeps the current θ1, so which waist branches are in range follows it.)
            if reference["kind"] != "reduction" {
                let count = |o: &Value| bools(&o["within_limits"]).iter().filter(|w| **w).count();
                assert_eq!(count(&out), count(&reference), "{what}");
            }
        }
    }
}

/// Issue 6, item 5: frames at Ada FLOAT precision (7 significant digits), also in FLOAT'Image's
/// exponent form, are solved; the distance to the frame solved is reported; a frame clearly off
/// stays FRAMEINVALID.
#[test]
fn issue6_5_frames_at_float_precision_are_solved() {
    let joints = [10.0, 60.0, -60.0, -60.0, 15.0];
    let exact = fk_frame(joints);
    let seven = exact.map(|row| row.map(|v| round_significant(v, 7)));
    // The three spellings of the same 7-digit frame give the same answer.
    let plain = ok_json(&["ik", &format!("--frame={}", ada_rows(&exact))]);
    let json_exponent = ok_json(&["ik", &format!("--frame={}", ada_json(&exact))]);
    let json = ok_json(&["ik", &format!("--frame={}", frame_json(&seven))]);
    assert_eq!(plain, json, "FLOAT'Image rows vs JSON");
    assert_eq!(json_exponent, json, "FLOAT'Image in JSON vs JSON");
    assert!(
        ada_rows(&exact).contains(" 3.717649E+02"),
        "{}",
        ada_rows(&exact)
    );
    assert_eq!(json["kind"], "one", "{json}");
    let first = vec_of(&json["solutions_deg"][0], "solution");
    assert!(same_pose(&first, &joints, 1e-4), "{first:?}");
    check_solutions_meet(&seven, &json, "7-digit frame");
    let projection = &json["projection"];
    assert!(
        num(&projection["orthonormality_deviation"], "orthonormality") > 0.0,
        "{projection}"
    );
    assert!(
        num(&projection["position_change_mm"], "position_change_mm") > 0.0,
        "{projection}"
    );
    // The class: poses all over the workspace, rounded to 7 digits, are accepted, found again to
    // the frame's precision, and solved to within the projection reported.
    for joints in [
        [10.0, 60.0, -60.0, -60.0, 15.0],
        [-120.0, 95.0, -85.0, 80.0, -170.0],
        [0.0, 30.0, -45.0, 20.0, 90.0],
        [45.0, -20.0, -10.0, -60.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [90.0, 60.0, -60.0, -90.0, 0.0],
        [135.0, 75.0, -30.0, 45.0, -45.0],
        [-60.0, 20.0, -70.0, 10.0, 120.0],
    ] {
        let frame = fk_frame(joints).map(|row| row.map(|v| round_significant(v, 7)));
        let what = format!("fk{joints:?} to 7 digits");
        let out = ik_run(&frame, Some(joints)).unwrap_or_else(|r| panic!("{what}: refused: {r}"));
        assert_ne!(out["kind"], "none", "{what}: {out}");
        let first = vec_of(&out["solutions_deg"][0], "solution");
        assert!(same_pose(&first, &joints, 1e-3), "{what}: {first:?}");
        check_solutions_meet(&frame, &out, &what);
        let projection = &out["projection"];
        let (position_change, rotation_change) = (
            num(&projection["position_change_mm"], "position_change_mm"),
            num(&projection["rotation_change"], "rotation_change"),
        );
        let position_errors = vec_of(&out["position_error_mm"], "position_error_mm");
        let rotation_errors = vec_of(&out["rotation_error"], "rotation_error");
        let settled = bools(&out["settled"]);
        for i in 0..position_errors.len() {
            // A settled solution moved a joint onto its bound: its distance is its own
            // (position_error_mm, rotation_error), within the precision (checked above).
            if settled[i] {
                continue;
            }
            // Otherwise the FK of the answer is the frame solved: as far from the input as the
            // projection says, up to f64 rounding. (This caught a projection that dropped tilts
            // below ~2e-8 rad: glam's `DQuat::from_rotation_arc` returns the identity when
            // 1 − cos < 2ε.)
            let (position_error, rotation_error) = (position_errors[i], rotation_errors[i]);
            assert!(
                position_error <= position_change + 1e-9,
                "{what}: solution {i}: p off by {position_error} mm, projection moved it {position_change} mm"
            );
            assert!(
                rotation_error <= rotation_change + 1e-12,
                "{what}: solution {i}: R off by {rotation_error}, projection changed it {rotation_change}"
            );
        }
        // Clearly off: the tool turned 1e-4 rad about the vertical, so a⁰ leaves the arm plane
        // (poses with a tool far from vertical) — FRAMEINVALID with the reason.
        let a = column(&fk_frame(joints), 2);
        if a[0].hypot(a[1]) > 0.1 {
            let off = rotated(&frame, [0.0, 0.0, 1.0], 1e-4);
            let refusal = ik_run(&off, None)
                .expect_err(&format!("{what}: a⁰ 1e-4 rad off p⁰ should be refused"));
            assert_eq!(refusal["refusal"]["kind"], "invalid_frame", "{refusal}");
            assert_eq!(
                refusal["refusal"]["reason"]["kind"], "degenerate",
                "{refusal}"
            );
            let message = refusal["error"].as_str().unwrap_or_default();
            assert!(message.contains("not parallel"), "{message}");
        }
    }
    // Off by 20× the 7-digit precision (1 µm sideways at ~400 mm) stays invalid.
    let mut off = exact;
    let p = column(&exact, 3);
    let radius = p[0].hypot(p[1]);
    off[0][3] -= 0.02 * p[1] / radius * 1e-3 * 50.0;
    off[1][3] += 0.02 * p[0] / radius * 1e-3 * 50.0;
    let refusal = ik_run(&off, None).expect_err("1 µm off the arm plane");
    assert!(
        refusal["error"]
            .as_str()
            .is_some_and(|m| m.contains("not parallel")),
        "{refusal}"
    );
}

#[test]
fn frame_in_ada_exponent_form() {
    // Ada's FLOAT computes cos 90° as -4.371139E-08: the home-like pose at θ = 0 as it prints.
    let frame = "[[-4.371139E-08, 0.000000E+00, 1.000000E+00, 5.950000E+02],[ 0.000000E+00,-1.000000E+00, 0.000000E+00, 0.000000E+00],[ 1.000000E+00, 0.000000E+00, 4.371139E-08, 2.500000E+02]]";
    let out = ok_json(&["ik", &format!("--frame={frame}")]);
    assert_eq!(out["kind"], "one", "{out}");
    assert!(
        same_pose(
            &vec_of(&out["solutions_deg"][0], "solution"),
            &[0.0; 5],
            1e-5
        ),
        "{out}"
    );
    // The same as 12 numbers: spaces, newlines, commas, semicolons; and with the bottom row.
    let numbers = "-4.371139E-08  0.000000E+00  1.000000E+00  5.950000E+02\n 0.000000E+00 -1.000000E+00  0.000000E+00  0.000000E+00\n 1.000000E+00  0.000000E+00  4.371139E-08  2.500000E+02";
    assert_eq!(ok_json(&["ik", &format!("--frame={numbers}")]), out);
    assert_eq!(
        ok_json(&["ik", "--frame", numbers]),
        out,
        "--frame VALUE with a leading '-'"
    );
    let commas = numbers.replace("  ", ",").replace('\n', ";");
    assert_eq!(
        ok_json(&["ik", &format!("--frame={commas}")]),
        out,
        "{commas}"
    );
    assert_eq!(
        ok_json(&["ik", &format!("--frame={numbers}\n 0 0 0 1")]),
        out
    );
    // Usage errors of the plain form name the count or the entry.
    usage_error(
        &["ik", "--frame=1 2 3"],
        &["--frame", "got 3 numbers", "expected 12"],
    );
    usage_error(
        &["ik", "--frame=0 0 1 595 0 -1 0 0 1 0 0 2.5E+O2"],
        &["--frame", "entry 12", "not a number"],
    );
    usage_error(
        &["ik", "--frame=0 0 1 595 0 -1 0 0 1 0 0 inf"],
        &["--frame", "finite"],
    );
    usage_error(
        &["ik", "--frame=0 0 1 595 0 -1 0 0 1 0 0 250 0 0 1 1"],
        &["--frame", "bottom row"],
    );
    usage_error(
        &["ik", "--frame=0 0 1 1e7 0 -1 0 0 1 0 0 250"],
        &["--frame", "out of range"],
    );
}

/// Every `$ rm501 …` example in docs/CLI.md prints what the page shows (numbers to rounding; the
/// help texts, `$ rm501 … --help`, letter for letter and never abridged).
/// `RM501_BLESS_DOCS=1 cargo test --test cli docs_cli` rewrites the examples that differ with the
/// binary's output (abridged ones, with `,…,`, must be edited by hand).
#[test]
fn docs_cli_examples_match_the_binary() {
    let docs_path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/CLI.md");
    let docs = std::fs::read_to_string(docs_path)
        .unwrap_or_else(|e| panic!("cannot read docs/CLI.md: {e}"));
    let bless = std::env::var_os("RM501_BLESS_DOCS").is_some();
    let bin_dir = std::path::Path::new(env!("CARGO_BIN_EXE_rm501"))
        .parent()
        .map(|p| p.to_path_buf())
        .unwrap_or_default();
    let path = format!(
        "{}:{}",
        bin_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let lines: Vec<&str> = docs.lines().collect();
    let mut rewritten: Vec<String> = Vec::with_capacity(lines.len());
    let (mut examples, mut mismatches) = (0, Vec::new());
    let mut in_sh = false;
    let mut i = 0;
    while i < lines.len() {
        let line = lines[i];
        rewritten.push(line.to_owned());
        i += 1;
        if line.starts_with("```") {
            in_sh = line.trim() == "```sh";
            continue;
        }
        let Some(command) = line
            .strip_prefix("$ ")
            .filter(|c| in_sh && c.starts_with("rm501 "))
        else {
            continue;
        };
        let start = i;
        while i < lines.len() && !lines[i].starts_with("$ ") && !lines[i].starts_with("```") {
            i += 1;
        }
        let expected = lines[start..i].join("\n");
        examples += 1;
        let output = Command::new("sh")
            .arg("-c")
            .arg(command)
            .env("PATH", &path)
            .output()
            .unwrap_or_else(|e| panic!("cannot run sh: {e}"));
        let (stdout, stderr) = (
            String::from_utf8_lossy(&output.stdout).into_owned(),
            String::from_utf8_lossy(&output.stderr).into_owned(),
        );
        let actual = if stdout.trim().is_empty() {
            stderr.trim_end()
        } else {
            stdout.trim_end()
        };
        let help = command.ends_with(" --help");
        let abridged = !help && abridged_pieces(&expected).len() > 1;
        let matches = if help {
            expected.trim_end() == actual
        } else {
            matches_abridged(&expected, actual)
        };
        if matches {
            rewritten.extend(lines[start..i].iter().map(|l| (*l).to_owned()));
        } else if bless && !abridged {
            rewritten.extend(actual.lines().map(str::to_owned));
        } else {
            rewritten.extend(lines[start..i].iter().map(|l| (*l).to_owned()));
            mismatches.push(format!(
                "`$ {command}` shows\n{expected}\nbut prints\n{actual}"
            ));
        }
    }
    if bless {
        let mut text = rewritten.join("\n");
        text.push('\n');
        std::fs::write(docs_path, text).unwrap_or_else(|e| panic!("cannot write docs/CLI.md: {e}"));
    }
    assert!(
        mismatches.is_empty(),
        "docs/CLI.md (refresh with RM501_BLESS_DOCS=1):\n{}",
        mismatches.join("\n\n")
    );
    assert!(
        examples >= 10,
        "only {examples} examples found in docs/CLI.md"
    );
    for help in [
        "$ rm501 --help",
        "$ rm501 fk --help",
        "$ rm501 ik --help",
        "$ rm501 jog --help",
        "$ rm501 run --help",
        "$ rm501 convert --help",
    ] {
        assert!(
            lines.contains(&help),
            "docs/CLI.md shows no `{help}` (add the line in a ```sh block and bless)"
        );
    }
}

/// A piece of an example's text: a number, or one other character.
#[derive(Debug, Clone, PartialEq)]
enum Token {
    Number(f64),
    Char(char),
}

/// Splits text into numbers (`-12.5`, `1e-6`, `3.717649E+02`) and single other characters.
fn tokens(text: &str) -> Vec<Token> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let starts_number = chars[i].is_ascii_digit()
            || (chars[i] == '-' && chars.get(i + 1).is_some_and(char::is_ascii_digit));
        if !starts_number {
            out.push(Token::Char(chars[i]));
            i += 1;
            continue;
        }
        let start = i;
        i += 1;
        while i < chars.len() && (chars[i].is_ascii_digit() || chars[i] == '.') {
            i += 1;
        }
        if i < chars.len() && matches!(chars[i], 'e' | 'E') {
            let sign = usize::from(chars.get(i + 1).is_some_and(|c| matches!(c, '+' | '-')));
            if chars.get(i + 1 + sign).is_some_and(char::is_ascii_digit) {
                i += 1 + sign;
                while i < chars.len() && chars[i].is_ascii_digit() {
                    i += 1;
                }
            }
        }
        let word: String = chars[start..i].iter().collect();
        // "1.2.3" is no number: keep its characters.
        match word.trim_end_matches('.').parse::<f64>() {
            Ok(value) if word.matches('.').count() <= 1 => out.push(Token::Number(value)),
            _ => out.extend(word.chars().map(Token::Char)),
        }
    }
    out
}

/// Tokens equal, numbers to rounding (the last digits of an f64 may move with the core's
/// arithmetic; the docs show real output, not a contract on the 16th digit).
fn same_tokens(a: &[Token], b: &[Token]) -> bool {
    a.len() == b.len()
        && a.iter().zip(b).all(|(x, y)| match (x, y) {
            (Token::Number(x), Token::Number(y)) => {
                (x - y).abs() <= 1e-9 * x.abs().max(y.abs()) + 1e-12
            }
            _ => x == y,
        })
}

/// The text between the wildcards of an example (one piece when it is not abridged): a `…`
/// directly between JSON punctuation (`,…,`).
fn abridged_pieces(expected: &str) -> Vec<String> {
    let chars: Vec<char> = expected.chars().collect();
    let mut pieces = vec![String::new()];
    for (i, &c) in chars.iter().enumerate() {
        let wildcard = c == '…'
            && i > 0
            && matches!(chars[i - 1], ',' | '{' | '[')
            && chars
                .get(i + 1)
                .is_some_and(|n| matches!(n, ',' | '}' | ']'));
        if wildcard {
            pieces.push(String::new());
        } else if let Some(last) = pieces.last_mut() {
            last.push(c);
        }
    }
    pieces
}

/// `actual` matches `expected`, where a `…` directly between JSON punctuation (`,…,`) stands for
/// any text (an abridged example); everything else must match, numbers to rounding.
fn matches_abridged(expected: &str, actual: &str) -> bool {
    let pieces = abridged_pieces(expected);
    let actual = tokens(actual);
    let pieces: Vec<Vec<Token>> = pieces.iter().map(|p| tokens(p)).collect();
    if pieces.len() == 1 {
        return same_tokens(&pieces[0], &actual);
    }
    let (first, last) = (&pieces[0], &pieces[pieces.len() - 1]);
    if actual.len() < first.len() + last.len()
        || !same_tokens(first, &actual[..first.len()])
        || !same_tokens(last, &actual[actual.len() - last.len()..])
    {
        return false;
    }
    let mut rest = &actual[first.len()..actual.len() - last.len()];
    for piece in &pieces[1..pieces.len() - 1] {
        match (0..=rest.len().saturating_sub(piece.len()))
            .find(|&at| same_tokens(piece, &rest[at..at + piece.len()]))
        {
            Some(at) if piece.len() <= rest.len() => rest = &rest[at + piece.len()..],
            _ => return false,
        }
    }
    true
}

#[test]
fn abridged_examples_match_to_rounding_only() {
    assert!(matches_abridged(
        r#"{"a":1.0,…,"z":[0.30000000000000004,2]}"#,
        r#"{"a":1.0,"b":"x","z":[0.3,2]}"#
    ));
    assert!(!matches_abridged(
        r#"{"a":1.0,…,"z":[0.31,2]}"#,
        r#"{"a":1.0,"b":"x","z":[0.3,2]}"#
    ));
    assert!(!matches_abridged(
        "J2 would be at 101.583°",
        "J4 would be at 101.583°"
    ));
    assert!(
        matches_abridged("range -150.0° … 150.0°", "range -150.0° … 150.0°"),
        "a spaced … is text"
    );
    assert!(!matches_abridged(
        "range -150.0° … 150.0°",
        "range -150.0° x 150.0°"
    ));
    assert!(matches_abridged("x 1e-16 y", "x 0.0 y"));
    assert!(matches_abridged("3.717649E+02", "371.7649"));
}

/// Issue 6, item 7 (the CLI's part): refusal JSON reports the limits as configured (degrees),
/// not as radians converted back (`-29.999999999999996`).
#[test]
fn issue6_7_refusal_json_reports_the_configured_degrees() {
    let args = ["jog", "--from=0,-28,-60,60,0", "--axis=z", "--delta-mm=-20"];
    let message = refused(&args);
    assert!(
        message.contains("J2") && message.contains("−30.0°"),
        "{message}"
    );
    let body: Value = serde_json::from_str(&run(&args).stdout).unwrap_or_default();
    let limit = &body["refusal"]["limit"];
    assert_eq!(limit["joint"].as_u64(), Some(2), "{body}");
    assert_eq!(limit["min_deg"].as_f64(), Some(-30.0), "{body}");
    assert_eq!(limit["max_deg"].as_f64(), Some(100.0), "{body}");
    assert!(!body.to_string().contains("29.99999"), "{body}");
}

/// A file in the temp dir with `text` (one per test name, so tests run in parallel).
fn temp_file(name: &str, text: &str) -> String {
    let path = std::env::temp_dir().join(format!("rm501-cli-{}-{name}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    path.to_string_lossy().into_owned()
}

#[test]
fn run_executes_a_listing_from_home_and_dw_matches_jog() {
    let file = temp_file(
        "run.txt",
        "10 MJ 0,0,0,0,15\n20 DW 0,20,0\n30 WH\n40 RC 3\n50 TI 2\n60 NX\n70 GC\n80 ED\n",
    );
    let out = ok_json(&["run", &format!("--file={file}")]);
    let steps = out["steps"].as_array().unwrap();
    let lines: Vec<u64> = steps.iter().map(|s| s["line"].as_u64().unwrap()).collect();
    assert_eq!(lines, [10, 20, 30, 40, 50, 60, 50, 60, 50, 60, 70, 80]);
    // The DW line is the worked example's +20 mm jog in y from (0, 60, −60, −60, 15)°.
    let jog = ok_json(&["jog", "--from=0,60,-60,-60,15", "--axis=y", "--delta-mm=20"]);
    assert_eq!(steps[1]["target_deg"], jog["target_deg"]);
    assert_eq!(steps[1]["delta_deg"], jog["delta_deg"]);
    assert_eq!(steps[1]["case"], jog["case"]);
    assert_eq!(steps[1]["duration_secs"], jog["duration_secs"]);
    assert_eq!(out["final_deg"], jog["target_deg"]);
    assert_eq!(out["output"].as_array().unwrap().len(), 1);
    assert_eq!(out["gripper"], "closed");
    let total = out["total_secs"].as_f64().unwrap();
    let sum: f64 = steps
        .iter()
        .map(|s| s["duration_secs"].as_f64().unwrap())
        .sum();
    assert!((total - sum).abs() < 1e-12 && total > 0.9, "{total}");
}

#[test]
fn run_stops_at_a_line_parse_errors_name_the_place_and_a_runaway_loop_ends() {
    let file = temp_file("stop.txt", "10 MJ 10,0,0,0,0\n20 MO 5\n30 NT\n");
    let message = refused(&["run", &format!("--file={file}")]);
    assert!(
        message.contains("line 20") && message.contains("position 5"),
        "{message}"
    );
    let r = run(&["run", &format!("--file={file}")]);
    let body: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(body["line"], 20);
    assert_eq!(body["steps"].as_array().unwrap().len(), 1);

    let file = temp_file("parse.txt", "10 MO 1\n20 MOVE 2\n");
    let message = refused(&["run", &format!("--file={file}")]);
    assert!(message.contains("20"), "{message}");

    let file = temp_file("loop.txt", "10 WH\n20 GT 10\n");
    let start = std::time::Instant::now();
    let message = refused(&["run", &format!("--file={file}")]);
    assert!(message.contains("10000"), "{message}");
    assert!(start.elapsed().as_secs_f64() < 5.0);

    // Bad usage: exit 2.
    assert_eq!(run(&["run"]).code, 2);
    assert_eq!(run(&["run", "--file=/nonexistent/rm501.json"]).code, 2);
    assert_eq!(run(&["run", &format!("--file={file}"), "--dt=0"]).code, 2);
    assert_eq!(
        run(&["convert", &format!("--file={file}"), "--to=xml"]).code,
        2
    );
}

/// A runaway `GT` loop of real, slow moves (`SP 2`: MJ, DW, MO with the gripper, seconds each)
/// and `WH` ends after 10 000 executed lines with the error, in well under 5 s (debug build):
/// about 500 000 time steps of 0.02 s with up to 6 429 `WH` reports (0.4 s). The run reads only
/// the runner's state per step; a snapshot per step copies the whole `WH` output (quadratic:
/// 17 s here).
#[test]
fn run_ends_a_runaway_loop_of_moves_after_10000_lines_in_under_5_s() {
    let mut text = String::from("PD 1,367.7,0.0,271.8,-60.0,0.0\n10 SP 2\n");
    for line in (20..=100).step_by(10) {
        text.push_str(&format!("{line} WH\n"));
    }
    text.push_str("110 MJ 100,0,0,0,90\n120 DW 0,0,-5\n130 MO 1,C\n140 GO\n150 GT 20\n");
    let file = temp_file("moves-loop.txt", &text);
    let start = std::time::Instant::now();
    let r = run(&["run", &format!("--file={file}")]);
    let elapsed = start.elapsed().as_secs_f64();
    assert_eq!(r.code, 1, "{}", r.stderr);
    let body: Value = serde_json::from_str(&r.stdout).unwrap();
    let message = body["error"].as_str().unwrap();
    assert!(message.contains("10000"), "{message}");
    // SP, then 714 passes of 14 lines (9 996 lines) and three WH more: the next is refused.
    assert_eq!(body["line"], 50, "{message}");
    let steps = body["steps"].as_array().unwrap();
    assert_eq!(steps.len(), 10_000);
    assert_eq!(body["output"].as_array().unwrap().len(), 714 * 9 + 3);
    let moving = steps.iter().filter(|s| s["target_deg"].is_array()).count();
    assert_eq!(moving, 714 * 3, "the MJ, DW and MO lines moved");
    let simulated: f64 = steps
        .iter()
        .map(|s| s["duration_secs"].as_f64().unwrap())
        .sum();
    eprintln!(
        "a runaway loop of moves: 10 000 lines, {simulated:.0} s simulated, in {elapsed:.2} s"
    );
    assert!(elapsed < 5.0, "{elapsed:.2} s");
}

/// `duration_secs` is the time a line takes in the runner: `MO n,O|C` is the move and then the
/// gripper's stroke (0.3 s), `GO`/`GC` the stroke (none when the fingers are there already), `TI`
/// the wait; `total_secs` is their sum.
#[test]
fn run_durations_are_the_moves_and_the_gripper_strokes() {
    let gripper_secs = 0.3;
    let pd = "PD 1,300.0,0.0,200.0,-90.0,45.0\n";
    let plain = ok_json(&[
        "run",
        &format!("--file={}", temp_file("mo.txt", &format!("{pd}10 MO 1\n"))),
    ]);
    let move_secs = plain["steps"][0]["duration_secs"].as_f64().unwrap();
    assert!(move_secs > 0.5, "{plain}");
    let file = temp_file(
        "grip.txt",
        &format!("{pd}10 MO 1,C\n20 GO\n30 GO\n40 GC\n50 MO 1,O\n60 TI 5\n70 MO 1,O\n80 ED\n"),
    );
    let out = ok_json(&["run", &format!("--file={file}")]);
    let durations: Vec<f64> = out["steps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["duration_secs"].as_f64().unwrap())
        .collect();
    let expected = [
        move_secs + gripper_secs, // the move, then closing
        gripper_secs,             // open
        0.0,                      // open already
        gripper_secs,             // close
        gripper_secs,             // no move (there already), then open
        0.5,                      // TI 5
        0.0,                      // there, open already
        0.0,                      // ED
    ];
    assert_eq!(durations.len(), expected.len(), "{out}");
    for (i, (d, e)) in durations.iter().zip(expected).enumerate() {
        assert!(
            (d - e).abs() < 1e-12,
            "step {i}: {d} s, expected {e} s\n{durations:?}"
        );
    }
    let total = out["total_secs"].as_f64().unwrap();
    assert!(
        (total - expected.iter().sum::<f64>()).abs() < 1e-12,
        "{total}"
    );
    assert_eq!(out["gripper"], "open");
}

#[test]
fn convert_round_trips_between_json_and_the_listing() {
    let listing =
        "PD 1,367.7,133.8,271.8,-60.0,0.0\nPD 2,300.0,0.0,200.0,-90.0,45.0\n10 MO 1\n20 MO 2,C\n";
    let file = temp_file("conv.txt", listing);
    let r = run(&["convert", &format!("--file={file}"), "--to=json"]);
    assert_eq!(r.code, 0, "{}", r.stderr);
    let doc: Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(doc["positions"].as_array().unwrap().len(), 2);
    let json_file = temp_file("conv.json", &r.stdout);
    let back = run(&["convert", &format!("--file={json_file}"), "--to=listing"]);
    assert_eq!(back.code, 0, "{}", back.stderr);
    assert_eq!(back.stdout.trim_end(), listing.trim_end());
}

/// Issue 9: `--correction=literal` applies the task's Δ as written (the antiparallel situation's
/// wrist flip; the vertical tool's turn by α) and equals the corrected jog in the normal case; the
/// table clearance refuses a jog that would end below it.
#[test]
fn jog_literal_policy_and_the_table() {
    let flip = ok_json(&[
        "jog",
        "--from=0,45,-10,75,0",
        "--axis=y",
        "--delta-mm=20",
        "--correction=literal",
    ]);
    assert_eq!(flip["case"], "antiparallel");
    assert_eq!(flip["policy"], "literal");
    let literal = num(&flip["delta_literal_deg"], "delta_literal_deg");
    assert!(literal < -170.0, "{literal}");
    assert!((num(&flip["delta_deg"], "delta_deg") - literal).abs() < 1e-12);
    let target = vec_of(&flip["target_deg"], "target_deg");
    assert!(
        (target[4] - 180.0).abs() < 1e-6,
        "the roll flips: {target:?}"
    );
    assert!(
        num(
            &flip["reached_position_error_mm"],
            "reached_position_error_mm"
        ) < 1e-9
    );
    let corrected = jog(&[0.0, 45.0, -10.0, 75.0, 0.0], "y", 20.0);
    assert_eq!(corrected["policy"], "corrected");
    assert!((num(&corrected["delta_deg"], "delta_deg") - (literal + 180.0)).abs() < 1e-9);
    // Vertical tool: literal Δ = α, corrected Δ = 0.
    let vertical = ok_json(&[
        "jog",
        "--from=0,50,-70,-70,20",
        "--axis=y",
        "--delta-mm=20",
        "--correction=literal",
    ]);
    assert_eq!(vertical["case"], "tool_vertical");
    assert!(
        (num(&vertical["delta_deg"], "delta_deg") - num(&vertical["alpha_deg"], "alpha_deg")).abs()
            < 1e-12
    );
    // Normal case: the same numbers.
    let a = jog(&[0.0, 60.0, -60.0, -60.0, 15.0], "y", 20.0);
    let b = ok_json(&[
        "jog",
        "--from=0,60,-60,-60,15",
        "--axis=y",
        "--delta-mm=20",
        "--correction=literal",
    ]);
    assert_close(
        &vec_of(&b["target_deg"], "target_deg"),
        &vec_of(&a["target_deg"], "target_deg"),
        1e-12,
        "normal",
    );
    usage_error(
        &[
            "jog",
            "--from=0,60,-60,-60,0",
            "--axis=y",
            "--delta-mm=1",
            "--correction=wrong",
        ],
        &["corrected", "literal"],
    );
    // The table: 200 mm of clearance refuses 60 mm down from z = 254.3 mm; 0 allows it.
    let message = refused(&[
        "jog",
        "--from=0,60,-60,-60,0",
        "--axis=z",
        "--delta-mm=-60",
        "--table-clearance-mm=200",
    ]);
    assert!(
        message.contains("table") && message.contains("200"),
        "{message}"
    );
    ok_json(&["jog", "--from=0,60,-60,-60,0", "--axis=z", "--delta-mm=-60"]);
    usage_error(
        &[
            "jog",
            "--from=0,60,-60,-60,0",
            "--axis=z",
            "--delta-mm=-1",
            "--table-clearance-mm=-5",
        ],
        &["--table-clearance-mm"],
    );
}

/// Output that cannot be written (`> /dev/full`) is exit status 4 with the reason on stderr,
/// never a silent 0 — for an answer, a refusal and the help alike.
#[cfg(target_os = "linux")]
#[test]
fn output_that_cannot_be_written_is_exit_4() {
    let cases: [&[&str]; 3] = [
        &["fk", "--joints=0,60,-60,-60,0"],
        &[
            "jog",
            "--from=0,60,-60,-60,0",
            "--axis=x",
            "--delta-mm=5000",
        ],
        &["--help"],
    ];
    for args in cases {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full");
        let output = Command::new(env!("CARGO_BIN_EXE_rm501"))
            .args(args)
            .stdout(full)
            .output()
            .expect("rm501 runs");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert_eq!(output.status.code(), Some(4), "{args:?}: {stderr}");
        assert!(
            stderr.contains("rm501: cannot write the output to stdout:"),
            "{args:?}: {stderr}"
        );
    }
}
