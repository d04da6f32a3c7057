//! Behaviour record of the `rm501` binary: a fixed corpus of a few hundred calls (fk, ik, jog,
//! refusals, usage errors) and what the binary printed for each, recorded before the CLI moved
//! to clap (issue 7). Every field that exists in the record must come out identical: exit
//! status, refusal messages (stdout and stderr) and every JSON field, bit for bit; new fields may
//! be added. Usage errors (exit 2) keep their status and must still name the offending flag, but
//! their wording is clap's.
//!
//! The recorded calls are replayed as recorded (their argument text is the record's), and the
//! corpus generated here must agree with it — to the last bits of a frame's numbers only, since
//! the `ik --frame` arguments are fk output read back through serde_json, whose last digit depends
//! on its `float_roundtrip` feature (which the workspace may unify on). Calls added at the end of
//! the corpus (the pose jogs P, R, TOOL were) are appended to the record with
//! `RM501_RECORD=append cargo test -p rm501-cli --test cli_corpus`, the recorded ones untouched;
//! `RM501_RECORD=1` rewrites the whole record (only when a change of behaviour is intended: say
//! which in the commit).
#![cfg(not(target_arch = "wasm32"))]

use serde_json::{Map, Value, json};
use std::path::PathBuf;
use std::process::Command;

fn record_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/recorded/cli-corpus.json")
}

/// A small deterministic generator (no dependency, the same corpus everywhere).
struct Lcg(u64);

impl Lcg {
    fn next_unit(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn between(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_unit()
    }
    /// A value rounded to 3 decimals, so the argument text is short and exact.
    fn angle(&mut self, lo: f64, hi: f64) -> f64 {
        (self.between(lo, hi) * 1000.0).round() / 1000.0
    }
}

const RANGES_DEG: [[f64; 2]; 5] = [
    [-150.0, 150.0],
    [-30.0, 100.0],
    [-90.0, 0.0],
    [-90.0, 90.0],
    [-180.0, 180.0],
];

fn list(values: &[f64]) -> String {
    values
        .iter()
        .map(|v| format!("{v}"))
        .collect::<Vec<_>>()
        .join(",")
}

fn run(args: &[String]) -> (i32, String, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_rm501"))
        .args(args)
        .output()
        .unwrap_or_else(|e| panic!("cannot start rm501: {e}"));
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

fn fk_frame(joints: &[f64; 5], tool: Option<f64>) -> Value {
    let mut args = vec!["fk".to_string(), format!("--joints={}", list(joints))];
    if let Some(tool) = tool {
        args.push(format!("--tool-mm={tool}"));
    }
    let (code, stdout, _) = run(&args);
    assert_eq!(code, 0, "fk {joints:?}");
    serde_json::from_str::<Value>(&stdout).expect("fk JSON")["frame"].clone()
}

/// The corpus: every call as its argument vector.
fn corpus() -> Vec<Vec<String>> {
    let s = |v: &[&str]| v.iter().map(|a| a.to_string()).collect::<Vec<String>>();
    let mut calls: Vec<Vec<String>> = Vec::new();
    let mut rng = Lcg(0x5eed_0501);
    let named: [[f64; 5]; 12] = [
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [0.0, 60.0, -60.0, -60.0, 15.0],
        [0.0, 60.0, -60.0, -60.0, 0.0],
        [0.0, 100.0, 0.0, -45.0, 0.0],
        [-150.0, 100.0, 0.0, 90.0, -180.0],
        [150.0, -30.0, -90.0, -90.0, 180.0],
        [0.0, 84.0, 0.0, 16.646, 0.0],
        [0.0, 60.0, -60.0, -60.0, -175.0],
        [10.0, 60.0, -60.0, -60.0, 15.0],
        [0.0, -20.0, 0.0, 80.0, 0.0],
        [33.0, 0.0, -0.001, -90.0, 0.0],
        [0.0, 80.0, -10.0, 20.0, 0.0],
    ];
    let mut poses: Vec<[f64; 5]> = named.to_vec();
    for _ in 0..28 {
        let mut p = [0.0; 5];
        for (j, slot) in p.iter_mut().enumerate() {
            *slot = rng.angle(RANGES_DEG[j][0], RANGES_DEG[j][1]);
        }
        poses.push(p);
    }
    // fk: every pose, a few tools, some out of range.
    for (i, p) in poses.iter().enumerate() {
        calls.push(vec!["fk".into(), format!("--joints={}", list(p))]);
        if i % 4 == 0 {
            calls.push(vec![
                "fk".into(),
                format!("--joints={}", list(p)),
                "--tool-mm=100".into(),
            ]);
        }
    }
    for j in 0..5 {
        let mut over = [0.0, 60.0, -60.0, -60.0, 0.0];
        over[j] = RANGES_DEG[j][1] + 7.5;
        calls.push(vec!["fk".into(), format!("--joints={}", list(&over))]);
        over[j] = RANGES_DEG[j][0] - 0.25;
        calls.push(vec!["fk".into(), format!("--joints={}", list(&over))]);
    }
    calls.push(s(&["fk", "--joints=0,60,-60,-60,15", "--pretty"]));
    calls.push(s(&["fk", "--joints", "-10,60,-60,-60,15"]));
    // ik: frames of the poses, with and without --current, JSON and plain, perturbed, invalid.
    for (i, p) in poses.iter().enumerate() {
        let frame = fk_frame(p, None);
        calls.push(vec!["ik".into(), format!("--frame={frame}")]);
        if i % 2 == 0 {
            calls.push(vec![
                "ik".into(),
                format!("--frame={frame}"),
                format!("--current={}", list(p)),
            ]);
        }
        if i % 5 == 0 {
            let plain: Vec<String> = frame
                .as_array()
                .unwrap()
                .iter()
                .flat_map(|row| row.as_array().unwrap().iter().map(|v| format!("{v}")))
                .collect();
            calls.push(vec!["ik".into(), format!("--frame={}", plain.join(" "))]);
        }
    }
    calls.push(vec![
        "ik".into(),
        format!(
            "--frame={}",
            fk_frame(&[0.0, 60.0, -60.0, -60.0, -175.0], None)
        ),
        "--current=0,60,-60,-60,5.1".into(),
    ]);
    calls.push(vec![
        "ik".into(),
        format!(
            "--frame={}",
            fk_frame(&[0.0, 60.0, -60.0, -60.0, 15.0], Some(120.0))
        ),
        "--tool-mm=120".into(),
    ]);
    calls.push(s(&[
        "ik",
        "--frame=[[0,0,1,595],[0,-1,0,0],[1,0,0,250]]",
        "--pretty",
    ]));
    calls.push(s(&["ik", "--frame=[[0,0,1,2000],[0,-1,0,0],[1,0,0,250]]"]));
    calls.push(s(&["ik", "--frame=[[0,0,1,500],[0,-1,0,100],[1,0,0,250]]"]));
    calls.push(s(&["ik", "--frame=[[1,0,0,500],[0,1,0,0],[0,0,1,250]]"]));
    calls.push(s(&["ik", "--frame=[[0,0,1,595],[0,-1,0,0],[1,0,0.1,250]]"]));
    calls.push(s(&[
        "ik",
        "--frame=[[0,0,1,0],[0,-1,0,1e-7],[1,0,0,839.2176]]",
    ]));
    calls.push(s(&[
        "ik",
        "--frame= 0.000000E+00  0.000000E+00  1.000000E+00  5.950000E+02 -0.000000E+00 -1.000000E+00  0.000000E+00  0.000000E+00  1.000000E+00 -0.000000E+00  0.000000E+00  2.500000E+02",
    ]));
    // jog: poses × axes × steps.
    let axes = ["x", "y", "z"];
    let steps = [20.0, -20.0, 1.0, -150.0, 0.0, 600.0];
    for (i, p) in poses.iter().enumerate() {
        for (k, axis) in axes.iter().enumerate() {
            let step = steps[(i + k) % steps.len()];
            calls.push(vec![
                "jog".into(),
                format!("--from={}", list(p)),
                format!("--axis={axis}"),
                format!("--delta-mm={step}"),
            ]);
        }
        if i % 3 == 0 {
            calls.push(vec![
                "jog".into(),
                format!("--from={}", list(p)),
                "--axis=y".into(),
                format!("--delta-mm={}", rng.angle(-80.0, 80.0)),
                "--tool-mm=150".into(),
            ]);
        }
    }
    for extra in [
        ["0,60,-60,-60,15", "y", "20"],
        ["0,-20,0,80,0", "x", "-10"],
        ["0,100,0,-45,0", "x", "0"],
        ["33,0,-0.001,-90,0", "z", "0"],
        ["0,60,-60,-60,15", "x", "-10000"],
        ["200,60,-60,-60,15", "x", "1"],
        ["0,90,-90,90,0", "z", "5"],
        ["0,90,0,0,0", "z", "-10"],
        ["0,60,-60,-60,15", "z", "-300"],
    ] {
        calls.push(vec![
            "jog".into(),
            format!("--from={}", extra[0]),
            format!("--axis={}", extra[1]),
            format!("--delta-mm={}", extra[2]),
        ]);
    }
    calls.push(s(&[
        "jog",
        "--from",
        "-10,60,-60,-60,15",
        "--axis",
        "y",
        "--delta-mm",
        "-5",
        "--pretty",
    ]));
    // Usage errors: each names a flag (exit 2).
    for bad in [
        &["fk"][..],
        &["fk", "--joints=1,2,3"],
        &["fk", "--joints"],
        &["fk", "--joints=1,2,3,4,5", "--joints=1,2,3,4,5"],
        &["fk", "--joints=1,2,x,4,5"],
        &["fk", "--joints=1,nan,3,4,5"],
        &["fk", "--joints=1,inf,3,4,5"],
        &["fk", "--joints=1,2,3,4,5", "--tool-mm=0"],
        &["fk", "--joints=1,2,3,4,5", "--tool-mm=1001"],
        &["fk", "--joints=1,2,3,4,5", "--tool-mm=-5"],
        &["fk", "--joints=1,2,3,4,5", "--pretty=1"],
        &["fk", "--joints=1e7,2,3,4,5"],
        &["fk", "--angles=1,2,3,4,5"],
        &["ik"],
        &["ik", "--frame=[[1,2],[3]]"],
        &["ik", "--frame=[[0,0,1,595],[0,-1,0,0]"],
        &["ik", "--frame=1 2 3"],
        &[
            "ik",
            "--frame=[[0,0,1,595],[0,-1,0,0],[1,0,0,250]]",
            "--current=1,2",
        ],
        &["jog", "--from=0,60,-60,-60,15", "--axis=w", "--delta-mm=1"],
        &["jog", "--from=0,60,-60,-60,15", "--axis=y"],
        &["jog", "--from=0,60,-60,-60,15", "--delta-mm=1"],
        &["jog", "--axis=y", "--delta-mm=1"],
        &[
            "jog",
            "--from=0,60,-60,-60,15",
            "--axis=y",
            "--delta-mm=20000",
        ],
        &[
            "jog",
            "--from=0,60,-60,-60,15",
            "--axis=y",
            "--delta-mm=abc",
        ],
        &[
            "jog",
            "--from=0,60,-60,-60,15",
            "--axis=y",
            "--delta-mm=1",
            "extra",
        ],
        &["move"],
        &[],
    ] {
        calls.push(s(bad));
    }
    // Appended after the first record: the pose jogs P, R (--delta-deg) and TOOL (--delta-mm).
    pose_jog_calls(&poses, &mut calls);
    calls
}

/// The pose jog keys: every pose × P, R, TOOL with steps in and beyond the range, the worked
/// cases (where P is limited from home, a roll past ±180°, TOOL across the waist axis), and the
/// usage errors of a step flag that does not fit the axis.
fn pose_jog_calls(poses: &[[f64; 5]], calls: &mut Vec<Vec<String>>) {
    let s = |v: &[&str]| v.iter().map(|a| a.to_string()).collect::<Vec<String>>();
    let pitch_steps = [5.0, -5.0, 0.0, 30.0, -120.0, 360.0, 0.5];
    let roll_steps = [20.0, -20.0, 0.0, 190.0, -360.0, 1.0];
    let tool_steps = [20.0, -20.0, 0.0, 1.0, -150.0, 600.0, -3.0];
    for (i, p) in poses.iter().enumerate() {
        for (axis, flag, step) in [
            ("p", "delta-deg", pitch_steps[i % pitch_steps.len()]),
            ("r", "delta-deg", roll_steps[i % roll_steps.len()]),
            ("tool", "delta-mm", tool_steps[i % tool_steps.len()]),
        ] {
            calls.push(vec![
                "jog".into(),
                format!("--from={}", list(p)),
                format!("--axis={axis}"),
                format!("--{flag}={step}"),
            ]);
        }
        if i % 5 == 0 {
            calls.push(vec![
                "jog".into(),
                format!("--from={}", list(p)),
                "--axis=TOOL".into(),
                "--delta-mm=10".into(),
                "--tool-mm=150".into(),
            ]);
        }
    }
    for extra in [
        ["0,60,-60,-60,0", "p", "delta-deg", "-10"],
        ["0,60,-60,-60,0", "p", "delta-deg", "-10.9"],
        ["0,60,-60,-60,0", "p", "delta-deg", "-11"],
        ["0,60,-60,-60,0", "p", "delta-deg", "15.6"],
        ["0,60,-60,-60,0", "p", "delta-deg", "16"],
        ["0,60,-60,-60,0", "p", "delta-deg", "-90"],
        ["0,60,-60,-60,0", "p", "delta-deg", "-355"],
        ["0,60,-60,-60,175", "r", "delta-deg", "10"],
        ["0,60,-60,-60,15", "R", "delta-deg", "-195"],
        ["0,90,-90,0,0", "p", "delta-deg", "1"],
        ["0,100,-60,70,20", "tool", "delta-mm", "31.66533085444801"],
        ["0,100,-60,70,20", "tool", "delta-mm", "50"],
        ["150,100,-60,70,20", "tool", "delta-mm", "50"],
        ["0,60,-60,-60,0", "tool", "delta-mm", "250"],
        ["200,60,-60,-60,15", "p", "delta-deg", "1"],
        ["0,100,0,-45,0", "p", "delta-deg", "0"],
    ] {
        calls.push(vec![
            "jog".into(),
            format!("--from={}", extra[0]),
            format!("--axis={}", extra[1]),
            format!("--{}={}", extra[2], extra[3]),
        ]);
    }
    calls.push(s(&[
        "jog",
        "--from",
        "-10,60,-60,-60,15",
        "--axis",
        "p",
        "--delta-deg",
        "-5",
        "--pretty",
    ]));
    for bad in [
        &["jog", "--from=0,60,-60,-60,15", "--axis=p", "--delta-mm=1"][..],
        &["jog", "--from=0,60,-60,-60,15", "--axis=r", "--delta-mm=1"],
        &[
            "jog",
            "--from=0,60,-60,-60,15",
            "--axis=tool",
            "--delta-deg=1",
        ],
        &["jog", "--from=0,60,-60,-60,15", "--axis=x", "--delta-deg=1"],
        &["jog", "--from=0,60,-60,-60,15", "--axis=p"],
        &[
            "jog",
            "--from=0,60,-60,-60,15",
            "--axis=p",
            "--delta-deg=1",
            "--delta-mm=1",
        ],
        &[
            "jog",
            "--from=0,60,-60,-60,15",
            "--axis=p",
            "--delta-deg=400",
        ],
        &[
            "jog",
            "--from=0,60,-60,-60,15",
            "--axis=p",
            "--delta-deg=nan",
        ],
        &["jog", "--from=0,60,-60,-60,15", "--axis=t", "--delta-mm=1"],
    ] {
        calls.push(s(bad));
    }
}

/// Whether a recorded call is the generated one: the same words, or `--frame=` values whose
/// numbers differ in their last bits only (see the module's head).
fn same_call(recorded: &Value, generated: &[String]) -> bool {
    let Some(recorded) = recorded.as_array() else {
        return false;
    };
    recorded.len() == generated.len()
        && recorded.iter().zip(generated).all(|(r, g)| {
            let Some(r) = r.as_str() else {
                return false;
            };
            r == g
                || match (r.strip_prefix("--frame="), g.strip_prefix("--frame=")) {
                    (Some(r), Some(g)) => same_numbers(r, g),
                    _ => false,
                }
        })
}

/// Two frames in the same form (JSON rows or plain numbers) whose numbers agree to 1e-14
/// relative.
fn same_numbers(a: &str, b: &str) -> bool {
    let split = |text: &str| -> Vec<String> {
        text.split(|c: char| c.is_whitespace() || matches!(c, ',' | '[' | ']'))
            .map(str::to_owned)
            .collect()
    };
    let (a, b) = (split(a), split(b));
    a.len() == b.len()
        && a.iter().zip(&b).all(|(x, y)| {
            x == y
                || match (x.parse::<f64>(), y.parse::<f64>()) {
                    (Ok(x), Ok(y)) => (x - y).abs() <= 1e-14 * x.abs().max(y.abs()).max(1.0),
                    _ => false,
                }
        })
}

/// The recorded call's words (the record's text is what is replayed).
fn words(recorded: &Value) -> Vec<String> {
    recorded
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|w| w.as_str().map(str::to_owned))
                .collect()
        })
        .unwrap_or_default()
}

/// The flag a usage error must still name (the word after `--` in the arguments, or the
/// subcommand list when there is none).
fn expected_mentions(args: &[String]) -> Vec<String> {
    match args.first().map(String::as_str) {
        None => vec!["fk".into()],
        Some("move") => vec!["move".into()],
        _ => Vec::new(),
    }
}

/// `actual` keeps every field of `recorded` with the same value (new fields may be added).
fn subset_mismatch(recorded: &Value, actual: &Value, path: &str) -> Option<String> {
    match (recorded, actual) {
        (Value::Object(r), Value::Object(a)) => r.iter().find_map(|(key, rv)| match a.get(key) {
            None => Some(format!("{path}.{key}: missing")),
            Some(av) => subset_mismatch(rv, av, &format!("{path}.{key}")),
        }),
        (Value::Array(r), Value::Array(a)) => {
            if r.len() != a.len() {
                return Some(format!("{path}: {} entries, recorded {}", a.len(), r.len()));
            }
            r.iter()
                .zip(a)
                .enumerate()
                .find_map(|(i, (rv, av))| subset_mismatch(rv, av, &format!("{path}[{i}]")))
        }
        (r, a) if r == a => None,
        (r, a) => Some(format!("{path}: {a}, recorded {r}")),
    }
}

fn observe(args: &[String]) -> Value {
    let (code, stdout, stderr) = run(args);
    let mut entry = Map::new();
    entry.insert("args".into(), json!(args));
    entry.insert("status".into(), json!(code));
    match code {
        0 | 1 => {
            // Kept as text: numbers are compared after the same parse on both sides.
            serde_json::from_str::<Value>(&stdout)
                .unwrap_or_else(|e| panic!("rm501 {args:?}: stdout is not JSON ({e}): {stdout}"));
            entry.insert("stdout".into(), json!(stdout));
            if code == 1 {
                entry.insert("stderr".into(), json!(stderr));
            }
        }
        _ => {
            entry.insert("stderr_nonempty".into(), json!(!stderr.trim().is_empty()));
        }
    }
    Value::Object(entry)
}

#[test]
fn cli_behaviour_matches_the_record() {
    let calls = corpus();
    assert!(
        calls.len() >= 300,
        "the corpus has {} calls, expected a few hundred",
        calls.len()
    );
    let record = std::env::var("RM501_RECORD").ok();
    let path = record_path();
    let write = |entries: &[Value]| {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        let text = serde_json::to_string_pretty(entries).unwrap();
        std::fs::write(&path, text + "\n").unwrap();
    };
    if record.as_deref().is_some_and(|r| r != "append") {
        let observed: Vec<Value> = calls.iter().map(|args| observe(args)).collect();
        write(&observed);
        return;
    }
    let text = std::fs::read_to_string(&path)
        .expect("tests/recorded/cli-corpus.json (record with RM501_RECORD=1)");
    let mut recorded: Vec<Value> = serde_json::from_str(&text).expect("record is JSON");
    if record.as_deref() == Some("append") {
        assert!(
            recorded.len() <= calls.len(),
            "the record has more calls than the corpus"
        );
        let new: Vec<Value> = calls[recorded.len()..].iter().map(|a| observe(a)).collect();
        recorded.extend(new);
        write(&recorded);
        return;
    }
    assert_eq!(
        recorded.len(),
        calls.len(),
        "the corpus changed size: record the new calls (RM501_RECORD=append) or all again"
    );
    let mut failures = Vec::new();
    for (rec, generated) in recorded.iter().zip(&calls) {
        assert!(
            same_call(&rec["args"], generated),
            "the corpus changed: record it again ({} vs {generated:?})",
            rec["args"]
        );
        let args = &words(&rec["args"]);
        let obs = &observe(args);
        let json_of = |entry: &Value| {
            let mut entry = entry.clone();
            if let Some(text) = entry["stdout"].as_str() {
                entry["stdout"] = serde_json::from_str(text).expect("stdout JSON");
            }
            entry
        };
        if let Some(why) = subset_mismatch(&json_of(rec), &json_of(obs), "") {
            failures.push(format!("rm501 {}: {why}", args.join(" ")));
        }
        if obs["status"] == json!(2) {
            let (_, _, stderr) = run(args);
            for word in expected_mentions(args) {
                if !stderr.contains(&word) {
                    failures.push(format!(
                        "rm501 {}: usage error does not mention {word}: {stderr}",
                        args.join(" ")
                    ));
                }
            }
            for flag in args.iter().filter_map(|a| a.strip_prefix("--")) {
                let name = flag.split('=').next().unwrap_or(flag);
                let known = [
                    "joints",
                    "tool-mm",
                    "pretty",
                    "frame",
                    "current",
                    "from",
                    "axis",
                    "delta-mm",
                    "delta-deg",
                ];
                if !known.contains(&name) && !stderr.contains(name) {
                    failures.push(format!(
                        "rm501 {}: usage error does not name --{name}: {stderr}",
                        args.join(" ")
                    ));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {} calls differ from the record:\n{}",
        failures.len(),
        calls.len(),
        failures.join("\n")
    );
}
