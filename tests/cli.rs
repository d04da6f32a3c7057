//! Process tests of the `rm501` command-line twin: the built binary is run, its stdout parsed as
//! JSON, its exit status checked (0 ok, 1 refused, 2 bad usage) and its numbers compared with the
//! reference figures (REFERENCE.md §§2, 4, 5 as copied into docs/CLI.md).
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

/// Runs `args`, expects bad usage: exit 2, nothing on stdout, every needle in stderr.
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
    // From θ = (0, 60, −60, −60, 15)° three +20 mm jogs in y: Δ and θ1 as in REFERENCE.md §5.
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
        (&[0.0, 60.0, -60.0, -90.0, 0.0], "y", 20.0, &["J4", "-90.0"]),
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
        (&[], &["no subcommand"]),
        (&["frobnicate"], &["unknown subcommand", "frobnicate"]),
        (&["--frobnicate"], &["--frobnicate"]),
        (&["fk"], &["missing", "--joints"]),
        (&["fk", "--joints"], &["--joints", "missing value"]),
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
            &["unknown flag", "--bogus"],
        ),
        (
            &["fk", "--joints=0,0,0,0,0", "--frame=[]"],
            &["unknown flag", "--frame"],
        ),
        (
            &["fk", "--joints=0,0,0,0,0", "--joints=0,0,0,0,0"],
            &["--joints", "more than once"],
        ),
        (&["fk", "0,0,0,0,0"], &["unexpected argument"]),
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
            &["--pretty", "no value"],
        ),
        (&["ik"], &["missing", "--frame"]),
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
            &["missing", "--delta-mm"],
        ),
        (
            &["jog", "--from=0,60,-60,-60,15", "--delta-mm=1"],
            &["missing", "--axis"],
        ),
        (&["jog", "--axis=x", "--delta-mm=1"], &["missing", "--from"]),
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
            &["unknown flag", "--joints"],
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
        stderr.contains("UTF-8") && !stderr.contains("panicked"),
        "{stderr}"
    );
}
