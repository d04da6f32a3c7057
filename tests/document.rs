//! The document files: JSON and listing round trips (sampled documents, positions on and next to
//! every joint bound, the straight elbow and the waist axis among them; natively also under
//! proptest), every validation error with its place, a newer version refused by name, a bad file
//! refused whole, a reach-over position and one whose rounded line does not read back named by
//! `to_listing`, a 629-position document. Runs natively and as wasm in headless Chromium.

#[path = "support/sample.rs"]
mod sample;

use rm501_teachbox::document::{
    Document, DocumentErrorKind, DocumentErrors, Expected, FORMAT_NAME, FORMAT_VERSION, JsonSyntax,
    JsonType, LISTING_RESOLUTION, MAX_DOCUMENT_ERRORS, NameProblem, Place, Token,
};
use rm501_teachbox::kinematics::{Geometry, JOINT_COUNT, Joints, Robot};
use rm501_teachbox::movemaster::{
    MAX_POSITION, MovemasterPose, StoredPosition, expressible, joints_from_pose, pose_of,
};
use rm501_teachbox::program::{LineErrorKind, Program};
use rm501_teachbox::refusal::{Lang, Refusal};
use rm501_teachbox::teachbox::HOME;
use sample::Sampler;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

/// How far a pose coordinate may move through a listing, mm or degrees: one step of its one
/// decimal (half a step from the rounding, and up to half a step more when the line read back lies
/// a hair beyond a bound and is settled onto it).
const LISTING_TOL: f64 = LISTING_RESOLUTION;

fn robot() -> Robot {
    Robot::default()
}

fn deg(d: [f64; 5]) -> Joints {
    Joints::from_deg(d).unwrap()
}

fn with_tool(tool_mm: f64) -> Robot {
    let r = robot();
    Robot {
        geometry: Geometry {
            tool_mm,
            ..r.geometry
        },
        ..r
    }
}

/// Bit-for-bit equality of two documents (`==` would take −0.0 for 0.0).
#[track_caller]
fn assert_identical(a: &Document, b: &Document) {
    assert_eq!(a, b);
    assert_eq!(a.tool_mm.to_bits(), b.tool_mm.to_bits());
    for (p, q) in a.positions.iter().zip(&b.positions) {
        let bits = |j: &Joints| j.rad().map(f64::to_bits);
        assert_eq!(bits(&p.joints), bits(&q.joints), "position {}", p.number);
    }
}

/// A name from a seed: letters, digits, inner spaces, quotes, backslashes, umlauts, an emoji.
fn sample_name(s: &mut Sampler, index: usize) -> Option<String> {
    if s.chance(0.3) {
        return None;
    }
    let pool: Vec<char> = "abcXYZ019 _-\"\\/üßé→😀".chars().collect();
    let len = s.below(20);
    let body: String = (0..len).map(|_| s.pick(&pool)).collect();
    let name = format!("p{index}{}", body.trim_end());
    Some(
        name.chars()
            .take(32)
            .collect::<String>()
            .trim_end()
            .to_string(),
    )
}

/// A short valid program from a seed.
fn sample_program(s: &mut Sampler, positions: &[StoredPosition]) -> Program {
    let pick = |s: &mut Sampler| {
        positions
            .get(s.below(positions.len().max(1)))
            .map_or(1, |p| p.number)
    };
    let mut lines = vec!["10 NT".to_string()];
    let mut number = 10;
    for _ in 0..s.below(12) {
        number += 10;
        let command = match s.below(8) {
            0 => format!("MO {}", pick(s)),
            1 => format!("MO {},C", pick(s)),
            2 => "RC 3".to_string(),
            3 => format!("MJ 1.5,-2,0,0,{}", s.below(90)),
            4 => format!("SP {}", s.below(10)),
            5 => "DW 0,0,-10.5".to_string(),
            6 => format!("TI {}", s.below(50)),
            _ => "WH".to_string(),
        };
        lines.push(format!("{number} {command}"));
        if command == "RC 3" {
            number += 10;
            lines.push(format!("{number} GO"));
            number += 10;
            lines.push(format!("{number} NX"));
        }
    }
    lines.push(format!("{} GT 10", number + 10));
    Program::from_lines(&lines).unwrap()
}

/// Up to `max` distinct position numbers, sorted.
fn sample_numbers(s: &mut Sampler, max: usize) -> Vec<u16> {
    let count = s.below(max + 1);
    let mut numbers: Vec<u16> = (1..=MAX_POSITION).collect();
    for i in 0..count {
        let j = i + s.below(numbers.len() - i);
        numbers.swap(i, j);
    }
    numbers.truncate(count);
    numbers.sort_unstable();
    numbers
}

/// A document with arbitrary in-range joints (often exactly on a bound) and a tool length.
fn sample_json_document(seed: u64, max_positions: usize) -> Document {
    let mut s = Sampler::new(seed);
    let limits = robot().limits;
    let tool_mm = match s.below(3) {
        0 => 215.0,
        1 => s.range(1e-3, 1000.0),
        _ => (s.range(10.0, 400.0) * 10.0).round() / 10.0,
    };
    let positions: Vec<StoredPosition> = sample_numbers(&mut s, max_positions)
        .into_iter()
        .enumerate()
        .map(|(i, number)| StoredPosition {
            number,
            name: sample_name(&mut s, i),
            joints: if s.chance(0.5) {
                s.joints_on_bounds(&limits)
            } else {
                let rad: [f64; JOINT_COUNT] =
                    std::array::from_fn(|j| s.range(limits.min_rad[j], limits.max_rad[j]));
                Joints::from_rad(rad).unwrap()
            },
        })
        .collect();
    let program = sample_program(&mut s, &positions);
    Document {
        tool_mm,
        positions,
        program,
    }
}

/// Joints with the TCP on the waist axis (x = y = 0): θ2 and the tool's elevation p given, the
/// elbow solved (the forearm below the horizontal tried first when `lower`); `None` when no elbow
/// in range puts the TCP there.
fn on_axis(robot: &Robot, t1: f64, t2: f64, p: f64, t5: f64, lower: bool) -> Option<Joints> {
    let g = robot.geometry;
    let (t2r, pr) = (t2.to_radians(), p.to_radians());
    // ρ = a2·cos θ2 + a3·cos(θ2 + θ3) + d5·cos p = 0.
    let c23 = -(g.upper_arm_mm * t2r.cos() + g.tool_mm * pr.cos()) / g.forearm_mm;
    if c23.abs() > 1.0 {
        return None;
    }
    let wrap = |d: f64| (d + 180.0).rem_euclid(360.0) - 180.0;
    let forearm = c23.acos().to_degrees();
    let order = if lower {
        [-forearm, forearm]
    } else {
        [forearm, -forearm]
    };
    order.into_iter().find_map(|t23| {
        let j = Joints::from_deg([t1, t2, wrap(t23 - t2), wrap(p - t23), t5]).ok()?;
        robot.limits.check(&j).is_ok().then_some(j)
    })
}

/// Joints that a listing can hold and read back, expressible: uniform inside the ranges (a
/// quarter), every joint on or within 10⁻⁶° of a bound or at a special value
/// (`Sampler::joints_on_bounds`: θ3 = 0 is the straight elbow; a half), the elbow within 10⁻⁶° of
/// straight, and the TCP on the waist axis or within about 0.05 mm of it (an eighth each).
fn listing_joints(s: &mut Sampler, robot: &Robot) -> Joints {
    let limits = robot.limits;
    let uniform = |s: &mut Sampler| -> [f64; JOINT_COUNT] {
        std::array::from_fn(|i| s.range(limits.min_rad[i], limits.max_rad[i]).to_degrees())
    };
    loop {
        let j = match s.below(8) {
            0 | 1 => deg(uniform(s)),
            2 => {
                let mut d = uniform(s);
                d[2] = -s.unit() * 1e-6;
                deg(d)
            }
            3 => {
                let d = uniform(s);
                let Some(j) = on_axis(
                    robot,
                    d[0],
                    d[1],
                    s.range(-180.0, 180.0),
                    d[4],
                    s.chance(0.5),
                ) else {
                    continue;
                };
                if s.chance(0.5) {
                    j
                } else {
                    // θ2 turned a hair: the TCP up to ~0.05 mm off the axis, either side.
                    let mut rad = j.rad();
                    rad[1] += s.range(-1e-4, 1e-4);
                    match Joints::from_rad(rad) {
                        Ok(j) if limits.check(&j).is_ok() => j,
                        _ => continue,
                    }
                }
            }
            _ => s.joints_on_bounds(&limits),
        };
        if expressible(robot, &j) {
            return j;
        }
    }
}

fn sample_listing_document(seed: u64, max_positions: usize) -> Document {
    let mut s = Sampler::new(seed);
    let tool_mm = if s.chance(0.5) {
        215.0
    } else {
        (s.range(50.0, 400.0) * 100.0).round() / 100.0
    };
    let robot = with_tool(tool_mm);
    let positions: Vec<StoredPosition> = sample_numbers(&mut s, max_positions)
        .into_iter()
        .map(|number| StoredPosition {
            number,
            name: None,
            joints: listing_joints(&mut s, &robot),
        })
        .collect();
    let program = sample_program(&mut s, &positions);
    Document {
        tool_mm,
        positions,
        program,
    }
}

/// document → JSON → document is bit for bit the same, and so is the JSON text a second time.
fn json_round_trip(seed: u64) {
    let doc = sample_json_document(seed, 12);
    let json = doc.to_json();
    let back = Document::from_json(&json, &robot())
        .unwrap_or_else(|e| panic!("seed {seed}: {}\n{json}", e.message(Lang::En)));
    assert_identical(&back, &doc);
    assert_eq!(back.to_json(), json, "seed {seed}");
    // `parse` tells JSON from a listing.
    let parsed = Document::parse(&json, &robot(), &HOME).unwrap();
    assert_identical(&parsed, &doc);
}

/// The `PD` numbers of `joints` as the listing writes them (one decimal, never `-0.0`).
fn pd_numbers(geometry: &Geometry, joints: &Joints) -> String {
    pose_of(geometry, joints)
        .to_array()
        .map(|v| {
            let t = format!("{v:.1}");
            if t == "-0.0" { "0.0".to_string() } else { t }
        })
        .join(",")
}

/// What `to_listing` reports as not expressible to its resolution is true: the position's own
/// line is refused when read back, or reads back as joints with another line.
#[track_caller]
fn assert_line_does_not_read_back(doc: &Document, number: u16) {
    let robot = with_tool(doc.tool_mm);
    let p = doc.positions.iter().find(|p| p.number == number).unwrap();
    let line = format!("PD {number},{}", pd_numbers(&robot.geometry, &p.joints));
    let text = format!("TL {}\n{line}\n", doc.tool_mm);
    match Document::from_listing(&text, &self::robot(), &p.joints) {
        Err(_) => {}
        Ok(back) => {
            let again = pd_numbers(&robot.geometry, &back.positions[0].joints);
            assert_ne!(
                format!("PD {number},{again}"),
                line,
                "reported, yet it reads back"
            );
        }
    }
}

/// document → listing → document within one step of the listing's resolution per coordinate
/// (0.1 mm / 0.1°); listing → document → listing is the same text. A position that `to_listing`
/// reports as not expressible to its resolution must be one whose line does not read back
/// ([`assert_line_does_not_read_back`]); the rest goes through. Returns how many were reported.
fn listing_round_trip(seed: u64) -> usize {
    let mut doc = sample_listing_document(seed, 12);
    let robot = robot();
    let reported = match doc.to_listing(&robot) {
        Ok(_) => Vec::new(),
        Err(e) => {
            // The samples are expressible: none is reach-over.
            assert_eq!(
                e.rounding,
                e.numbers,
                "seed {seed}: {}",
                e.message(Lang::En)
            );
            e.numbers
        }
    };
    for &number in &reported {
        assert_line_does_not_read_back(&doc, number);
    }
    doc.positions.retain(|p| !reported.contains(&p.number));
    let listing = doc
        .to_listing(&robot)
        .unwrap_or_else(|e| panic!("seed {seed}: {}", e.message(Lang::En)));
    let back = Document::from_listing(&listing, &robot, &HOME)
        .unwrap_or_else(|e| panic!("seed {seed}: {}\n{listing}", e.message(Lang::En)));
    assert_eq!(back.tool_mm.to_bits(), doc.tool_mm.to_bits(), "seed {seed}");
    assert_eq!(back.program, doc.program, "seed {seed}");
    assert_eq!(back.positions.len(), doc.positions.len(), "seed {seed}");
    let geometry = with_tool(doc.tool_mm).geometry;
    for (a, b) in doc.positions.iter().zip(&back.positions) {
        assert_eq!(a.number, b.number);
        assert_eq!(b.name, None, "names are not in a listing");
        assert!(
            robot.limits.check(&b.joints).is_ok(),
            "seed {seed}: position {} read back out of range: {:?}",
            a.number,
            b.joints.deg()
        );
        let (pa, pb) = (
            pose_of(&geometry, &a.joints).to_array(),
            pose_of(&geometry, &b.joints).to_array(),
        );
        for k in 0..5 {
            assert!(
                (pa[k] - pb[k]).abs() <= LISTING_TOL,
                "seed {seed}: position {} coordinate {k}: {} → {}",
                a.number,
                pa[k],
                pb[k]
            );
        }
    }
    assert_eq!(back.to_listing(&robot).unwrap(), listing, "seed {seed}");
    // `parse` reads a listing too.
    assert_eq!(Document::parse(&listing, &robot, &HOME).unwrap(), back);
    reported.len()
}

#[test]
fn json_round_trips_from_fixed_seeds() {
    for seed in 0..150 {
        json_round_trip(seed);
    }
}

#[test]
fn listing_round_trips_from_fixed_seeds() {
    let reported: usize = (0..60).map(listing_round_trip).sum();
    // About one position in 500 000 sampled on the bounds cannot be written (none in these).
    assert_eq!(reported, 0);
}

#[cfg(not(target_arch = "wasm32"))]
mod properties {
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

        #[test]
        fn json_round_trip(seed in any::<u64>()) {
            super::json_round_trip(seed);
        }

        #[test]
        fn listing_round_trip(seed in any::<u64>()) {
            let _reported = super::listing_round_trip(seed);
        }
    }
}

const BASE: &str = r#"{
  "format": "rm501-teachbox-document",
  "version": 1,
  "tool_mm": 215.0,
  "positions": [
    {"number": 1, "name": "pick", "joints_deg": [0.0, 60.0, -60.0, -60.0, 0.0]},
    {"number": 2, "name": null, "joints_deg": [10.0, 50.0, -40.0, -30.0, 15.0]}
  ],
  "program": [
    "10 NT",
    "20 MO 1",
    "30 MO 2,C"
  ]
}"#;

#[test]
fn the_base_document_reads() {
    let doc = Document::from_json(BASE, &robot()).unwrap();
    assert_eq!(doc.tool_mm, 215.0);
    assert_eq!(doc.positions.len(), 2);
    assert_eq!(doc.positions[0].name.as_deref(), Some("pick"));
    assert_eq!(doc.positions[0].joints, HOME);
    assert_eq!(doc.positions[1].name, None);
    assert_eq!(doc.program.texts(), ["10 NT", "20 MO 1", "30 MO 2,C"]);
    // What it writes back, field by field.
    let json = doc.to_json();
    let value: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(value["format"], FORMAT_NAME);
    assert_eq!(value["version"], FORMAT_VERSION);
    assert_eq!(value["tool_mm"], 215.0);
    assert_eq!(value["positions"][0]["number"], 1);
    assert_eq!(value["positions"][0]["name"], "pick");
    assert_eq!(value["positions"][1]["name"], serde_json::Value::Null);
    assert_eq!(
        value["positions"][0]["joints_deg"],
        serde_json::json!([0.0, 60.0, -60.0, -60.0, 0.0])
    );
    assert_eq!(value["program"][1], "20 MO 1");
    assert_eq!(value.as_object().unwrap().len(), 5);
    assert!(
        json.contains(
            r#"{"number": 1, "name": "pick", "joints_deg": [0.0, 60.0, -60.0, -60.0, 0.0]}"#
        ),
        "{json}"
    );
}

#[track_caller]
fn refused(text: &str) -> DocumentErrors {
    match Document::from_json(text, &robot()) {
        Ok(doc) => panic!("accepted: {doc:?}\n{text}"),
        Err(errors) => {
            for e in &errors.errors {
                let (en, de) = (e.message(Lang::En), e.message(Lang::De));
                assert!(!en.is_empty() && !de.is_empty() && en != de, "{en}");
                if let Place::Json { path, .. } = &e.place {
                    assert!(
                        en.contains(path.as_str()) && de.contains(path.as_str()),
                        "{en}"
                    );
                }
            }
            let (en, de) = (errors.message(Lang::En), errors.message(Lang::De));
            assert_ne!(en, de);
            assert_eq!(errors.to_string(), en);
            errors
        }
    }
}

/// `BASE` with `from` replaced by `to` is refused with exactly this one error at `path`.
#[track_caller]
fn check_one(from: &str, to: &str, path: &str, kind: DocumentErrorKind) {
    assert!(BASE.contains(from), "{from}");
    let errors = refused(&BASE.replacen(from, to, 1));
    let got: Vec<_> = errors
        .errors
        .iter()
        .map(|e| match &e.place {
            Place::Json { path, .. } => (path.clone(), e.kind.clone()),
            Place::Listing { .. } => panic!("a JSON error in a listing place: {e:?}"),
        })
        .collect();
    assert_eq!(got, [(path.to_string(), kind)], "{from} → {to}");
}

#[track_caller]
fn json_place(errors: &DocumentErrors) -> (String, usize, usize) {
    match &errors.errors[0].place {
        Place::Json { path, line, column } => (path.clone(), *line, *column),
        Place::Listing { .. } => panic!(),
    }
}

#[test]
fn syntax_errors_say_line_and_column() {
    let syntax = |e: &DocumentErrors| match &e.errors[0].kind {
        DocumentErrorKind::Syntax { error } => error.clone(),
        other => panic!("{other:?}"),
    };
    // A missing comma after the version.
    let e = refused(&BASE.replacen("\"version\": 1,", "\"version\": 1", 1));
    assert_eq!(
        syntax(&e),
        JsonSyntax::Unexpected {
            found: '"',
            expected: Token::CommaOrCloseObject
        }
    );
    assert_eq!(json_place(&e), (String::new(), 4, 3));
    assert!(
        e.message(Lang::En).contains("JSON line 4, column 3"),
        "{}",
        e.message(Lang::En)
    );
    assert!(
        e.message(Lang::De).contains("JSON-Zeile 4, Spalte 3"),
        "{}",
        e.message(Lang::De)
    );
    // A trailing comma in an array: the path of the array.
    let e = refused(&BASE.replacen("\"30 MO 2,C\"", "\"30 MO 2,C\",", 1));
    assert_eq!(
        syntax(&e),
        JsonSyntax::Unexpected {
            found: ']',
            expected: Token::Value
        }
    );
    assert_eq!(json_place(&e), ("program[3]".to_string(), 13, 3));
    let e = refused(&BASE.replacen("60.0, -60.0, -60.0", "60.0, -60.0 -60.0", 1));
    assert_eq!(json_place(&e).0, "positions[0].joints_deg");
    for (text, error) in [
        (
            "",
            JsonSyntax::UnexpectedEnd {
                expected: Token::Value,
            },
        ),
        (
            "{\"format\": \"rm501",
            JsonSyntax::UnexpectedEnd {
                expected: Token::ClosingQuote,
            },
        ),
        (
            "{\"tool_mm\": 01}",
            JsonSyntax::InvalidNumber { found: "01".into() },
        ),
        (
            "{\"tool_mm\": tru}",
            JsonSyntax::InvalidLiteral {
                found: "tru".into(),
            },
        ),
        (
            "{\"a\": \"\\x\"}",
            JsonSyntax::InvalidEscape { found: "x".into() },
        ),
        (
            "{\"a\": \"\\ud800\"}",
            JsonSyntax::LoneSurrogate { code: 0xD800 },
        ),
        (
            "{\"a\": \"tab\there\"}",
            JsonSyntax::ControlCharacter { code: 9 },
        ),
        (
            "{'format': 1}",
            JsonSyntax::Unexpected {
                found: '\'',
                expected: Token::KeyOrCloseObject,
            },
        ),
        (
            "{\"a\" 1}",
            JsonSyntax::Unexpected {
                found: '1',
                expected: Token::Colon,
            },
        ),
        (
            "{} {}",
            JsonSyntax::Unexpected {
                found: '{',
                expected: Token::EndOfText,
            },
        ),
    ] {
        assert_eq!(syntax(&refused(text)), error, "{text}");
    }
    let deep = format!("{}{}", "[".repeat(200), "]".repeat(200));
    assert_eq!(syntax(&refused(&deep)), JsonSyntax::TooDeep { max: 64 });
}

/// The JSON reader accepts what serde_json accepts and refuses what it refuses, on mutations of
/// a document (deleted, doubled and replaced characters).
fn same_verdict_as_serde_json(seed: u64) {
    let mut s = Sampler::new(seed);
    let mut chars: Vec<char> = BASE.chars().collect();
    for _ in 0..1 + s.below(3) {
        let i = s.below(chars.len());
        match s.below(3) {
            0 => {
                chars.remove(i);
            }
            1 => chars.insert(i, chars[i]),
            _ => {
                chars[i] = s.pick(&[
                    '"', ',', ':', '{', '}', '[', ']', '0', '-', 'e', '.', '\\', ' ', 'n', '\u{1}',
                ])
            }
        }
    }
    let text: String = chars.into_iter().collect();
    let serde_ok = serde_json::from_str::<serde_json::Value>(&text).is_ok();
    let ours = Document::from_json(&text, &robot());
    let ours_syntax_ok = !matches!(
        &ours,
        Err(e) if matches!(e.errors[0].kind, DocumentErrorKind::Syntax { .. })
    );
    assert_eq!(ours_syntax_ok, serde_ok, "seed {seed}: {text}");
}

#[test]
fn the_reader_agrees_with_serde_json_on_syntax() {
    for seed in 0..3000 {
        same_verdict_as_serde_json(seed);
    }
}

#[test]
fn every_validation_error_is_named_with_its_place() {
    use DocumentErrorKind as K;
    let s = |t: &str| t.to_string();
    check_one(
        "\"format\": \"rm501-teachbox-document\"",
        "\"format\": \"something-else\"",
        "format",
        K::WrongFormat {
            found: s("something-else"),
        },
    );
    check_one(
        "\"format\": \"rm501-teachbox-document\"",
        "\"format\": 7",
        "format",
        K::WrongType {
            expected: Expected::String,
            found: JsonType::Number,
        },
    );
    check_one(
        "\"format\": \"rm501-teachbox-document\",",
        "",
        "",
        K::MissingField { field: "format" },
    );
    check_one(
        "\"version\": 1",
        "\"version\": 0",
        "version",
        K::BadVersion { found: s("0") },
    );
    check_one(
        "\"version\": 1",
        "\"version\": 1.5",
        "version",
        K::BadVersion { found: s("1.5") },
    );
    check_one(
        "\"version\": 1",
        "\"version\": \"1\"",
        "version",
        K::WrongType {
            expected: Expected::WholeNumber,
            found: JsonType::String,
        },
    );
    check_one(
        "  \"version\": 1,\n",
        "",
        "",
        K::MissingField { field: "version" },
    );
    check_one(
        "  \"tool_mm\": 215.0,\n",
        "",
        "",
        K::MissingField { field: "tool_mm" },
    );
    check_one(
        "\"tool_mm\": 215.0,",
        "\"tool_mm\": 215.0, \"colour\": \"red\",",
        "colour",
        K::UnknownField {
            field: s("colour"),
            known: &["format", "version", "tool_mm", "positions", "program"],
        },
    );
    check_one(
        "\"tool_mm\": 215.0,",
        "\"tool_mm\": 215.0, \"tool_mm\": 100,",
        "tool_mm",
        K::DuplicateKey { key: s("tool_mm") },
    );
    check_one(
        "\"tool_mm\": 215.0",
        "\"tool_mm\": 0",
        "tool_mm",
        K::BadToolLength { value: 0.0 },
    );
    check_one(
        "\"tool_mm\": 215.0",
        "\"tool_mm\": -5",
        "tool_mm",
        K::BadToolLength { value: -5.0 },
    );
    check_one(
        "\"tool_mm\": 215.0",
        "\"tool_mm\": 1000.001",
        "tool_mm",
        K::BadToolLength { value: 1000.001 },
    );
    check_one(
        "\"tool_mm\": 215.0",
        "\"tool_mm\": 1e999",
        "tool_mm",
        K::NumberTooLarge { found: s("1e999") },
    );
    check_one(
        "\"tool_mm\": 215.0",
        "\"tool_mm\": null",
        "tool_mm",
        K::WrongType {
            expected: Expected::Number,
            found: JsonType::Null,
        },
    );
    check_one(
        "{\"number\": 2,",
        "{\"number\": 0,",
        "positions[1].number",
        K::PositionNumber { found: s("0") },
    );
    check_one(
        "{\"number\": 2,",
        "{\"number\": 630,",
        "positions[1].number",
        K::PositionNumber { found: s("630") },
    );
    check_one(
        "{\"number\": 2,",
        "{\"number\": 2.0,",
        "positions[1].number",
        K::PositionNumber { found: s("2.0") },
    );
    check_one(
        "{\"number\": 2,",
        "{\"number\": \"2\",",
        "positions[1].number",
        K::WrongType {
            expected: Expected::WholeNumber,
            found: JsonType::String,
        },
    );
    let first = Place::Json {
        path: s("positions[0].number"),
        line: 6,
        column: 16,
    };
    check_one(
        "{\"number\": 2,",
        "{\"number\": 1,",
        "positions[1].number",
        K::DuplicatePositionNumber {
            number: 1,
            first: first.clone(),
        },
    );
    for (name, problem) in [
        ("\"\"", NameProblem::Empty),
        ("\"   \"", NameProblem::OnlySpaces),
        ("\" pick\"", NameProblem::OuterSpaces),
        ("\"a\\u0001b\"", NameProblem::ControlCharacter),
        ("\"a\\nb\"", NameProblem::ControlCharacter),
        ("\"12\"", NameProblem::BareNumber),
        (
            "\"abcdefghijklmnopqrstuvwxyz0123456\"",
            NameProblem::TooLong { chars: 33 },
        ),
    ] {
        let errors = refused(&BASE.replacen("\"pick\"", name, 1));
        assert_eq!(errors.errors.len(), 1, "{name}");
        let e = &errors.errors[0];
        assert!(
            matches!(&e.kind, K::BadName { problem: p, .. } if *p == problem),
            "{name}: {e:?}"
        );
        assert!(matches!(&e.place, Place::Json { path, .. } if path == "positions[0].name"));
    }
    check_one(
        "\"name\": null",
        "\"name\": \"pick\"",
        "positions[1].name",
        K::DuplicateName {
            name: s("pick"),
            first: Place::Json {
                path: s("positions[0].name"),
                line: 6,
                column: 27,
            },
        },
    );
    check_one(
        "\"name\": null",
        "\"name\": 5",
        "positions[1].name",
        K::WrongType {
            expected: Expected::StringOrNull,
            found: JsonType::Number,
        },
    );
    check_one(
        "\"name\": null, ",
        "",
        "positions[1]",
        K::MissingField { field: "name" },
    );
    check_one(
        "\"name\": null,",
        "\"name\": null, \"speed\": 3,",
        "positions[1].speed",
        K::UnknownField {
            field: s("speed"),
            known: &["number", "name", "joints_deg"],
        },
    );
    check_one(
        "[10.0, 50.0, -40.0, -30.0, 15.0]",
        "[10.0, 50.0, -40.0, -30.0]",
        "positions[1].joints_deg",
        K::JointCount { found: 4 },
    );
    check_one(
        "[10.0, 50.0, -40.0, -30.0, 15.0]",
        "[10.0, 50.0, -40.0, -30.0, 15.0, 0]",
        "positions[1].joints_deg",
        K::JointCount { found: 6 },
    );
    check_one(
        "[10.0, 50.0, -40.0, -30.0, 15.0]",
        "[10.0, 50.0, \"x\", -30.0, 15.0]",
        "positions[1].joints_deg[2]",
        K::WrongType {
            expected: Expected::Number,
            found: JsonType::String,
        },
    );
    check_one(
        "[10.0, 50.0, -40.0, -30.0, 15.0]",
        "[10.0, 50.0, -40.0, -30.0, 1e400]",
        "positions[1].joints_deg[4]",
        K::NumberTooLarge { found: s("1e400") },
    );
    let errors = refused(&BASE.replacen("[10.0, 50.0,", "[10.0, 120.0,", 1));
    assert_eq!(errors.errors.len(), 1);
    let e = &errors.errors[0];
    match &e.kind {
        K::JointOutOfLimit { limit } => {
            assert_eq!(limit.joint, 2);
            assert_eq!(limit.value_deg.round(), 120.0);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        e.place,
        Place::Json {
            path: s("positions[1].joints_deg[1]"),
            line: 7,
            column: 54
        }
    );
    let en = e.message(Lang::En);
    assert!(
        en.contains("J2 would be at 120.000°") && en.contains("range -30.0° … 100.0°"),
        "{en}"
    );
    let (start, end) = (
        BASE.find("\"positions\": [").unwrap(),
        BASE.find("  \"program\"").unwrap(),
    );
    let not_an_array = format!(
        "{}\"positions\": {{\"a\": 1}},\n{}",
        &BASE[..start],
        &BASE[end..]
    );
    let errors = refused(&not_an_array);
    assert_eq!(errors.total, 1);
    assert_eq!(
        errors.errors[0].kind,
        K::WrongType {
            expected: Expected::Array,
            found: JsonType::Object,
        }
    );
    assert_eq!(json_place(&errors), (s("positions"), 5, 16));
    check_one(
        "{\"number\": 2, \"name\": null, \"joints_deg\": [10.0, 50.0, -40.0, -30.0, 15.0]}",
        "[2]",
        "positions[1]",
        K::WrongType {
            expected: Expected::Object,
            found: JsonType::Array,
        },
    );
    check_one(
        "\"20 MO 1\",",
        "20,",
        "program[1]",
        K::WrongType {
            expected: Expected::String,
            found: JsonType::Number,
        },
    );
    // A program line: the row is the array index, the message the line's own.
    let errors = refused(&BASE.replacen("\"20 MO 1\"", "\"20 MO 0\"", 1));
    let e = &errors.errors[0];
    assert_eq!(
        e.place,
        Place::Json {
            path: s("program[1]"),
            line: 11,
            column: 5
        }
    );
    match &e.kind {
        K::ProgramLine { error } => {
            assert_eq!((error.row, error.line, error.column), (1, Some(20), 7));
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        e.message(Lang::En),
        "program[1] (JSON line 11, column 5): line 20, column 7: expected a position number 1…629, found “0”"
    );
    let errors = refused(&BASE.replacen("\"30 MO 2,C\"", "\"30 NX\"", 1));
    assert!(matches!(
        &errors.errors[0].kind,
        K::ProgramLine { error } if error.kind == LineErrorKind::NextWithoutRepeat && error.row == 2
    ));
    // Not an object at all.
    let errors = refused("[1, 2]");
    assert_eq!(
        errors.errors[0].kind,
        K::WrongType {
            expected: Expected::Object,
            found: JsonType::Array
        }
    );
    assert!(
        errors
            .message(Lang::En)
            .starts_with("the document (JSON line 1, column 1): ")
    );
}

#[test]
fn a_newer_version_is_refused_by_name() {
    // Even with fields this version does not know: the version alone is the reason.
    let newer = BASE
        .replacen("\"version\": 1", "\"version\": 3", 1)
        .replacen("\"tool_mm\": 215.0", "\"tool\": {\"mm\": 215}", 1);
    let errors = refused(&newer);
    assert_eq!(errors.total, 1);
    assert_eq!(
        errors.errors[0].kind,
        DocumentErrorKind::NewerVersion { version: 3 }
    );
    let en = errors.message(Lang::En);
    assert!(
        en.contains("this document is version 3, written by a newer RM-501 Teachbox; this one reads version 1"),
        "{en}"
    );
    let de = errors.message(Lang::De);
    assert!(
        de.contains("Version 3") && de.contains("neueren RM-501 Teachbox"),
        "{de}"
    );
}

#[test]
fn a_bad_file_is_refused_whole() {
    let mut s = Sampler::new(5);
    let robot = robot();
    // 629 good positions and one joint out of range: nothing of it is taken.
    let mut doc = Document::new(215.0);
    doc.positions = (1..=MAX_POSITION)
        .map(|number| StoredPosition {
            number,
            name: Some(format!("p{number}")),
            joints: listing_joints(&mut s, &robot),
        })
        .collect();
    let json = doc.to_json();
    let bad = json.replacen("{\"number\": 300, ", "{\"number\": 300, \"extra\": 1, ", 1);
    let errors = Document::from_json(&bad, &robot).unwrap_err();
    assert_eq!(errors.total, 1);
    assert!(
        matches!(&errors.errors[0].place, Place::Json { path, .. } if path == "positions[299].extra")
    );
    // Many errors: the first ten in file order, and how many more.
    let mut many = json.clone();
    for number in (10..=150).step_by(10) {
        many = many.replacen(&format!("\"name\": \"p{number}\""), "\"name\": \"\"", 1);
    }
    let errors = Document::from_json(&many, &robot).unwrap_err();
    assert_eq!(errors.total, 15);
    assert_eq!(errors.errors.len(), MAX_DOCUMENT_ERRORS);
    let paths: Vec<String> = errors
        .errors
        .iter()
        .map(|e| match &e.place {
            Place::Json { path, .. } => path.clone(),
            Place::Listing { .. } => panic!(),
        })
        .collect();
    assert_eq!(paths[0], "positions[9].name");
    assert_eq!(paths[9], "positions[99].name");
    assert!(errors.message(Lang::En).ends_with(" … and 5 more"));
    assert!(errors.message(Lang::De).ends_with(" … und 5 weitere"));
    assert_eq!(errors.message(Lang::En).matches("; ").count(), 9);
}

#[test]
fn positions_are_sorted_by_number() {
    let swapped = BASE
        .replacen("{\"number\": 1,", "{\"number\": 9,", 1)
        .replacen("\"20 MO 1\"", "\"20 MO 9\"", 1);
    let doc = Document::from_json(&swapped, &robot()).unwrap();
    assert_eq!(
        doc.positions.iter().map(|p| p.number).collect::<Vec<_>>(),
        [2, 9]
    );
}

#[test]
fn the_listing_is_the_controllers_form() {
    let robot = robot();
    let mut doc = Document::from_json(BASE, &robot).unwrap();
    let listing = doc.to_listing(&robot).unwrap();
    let home = pose_of(&robot.geometry, &HOME);
    assert_eq!(
        listing.lines().next().unwrap(),
        format!("PD 1,{:.1},0.0,{:.1},-60.0,0.0", home.x_mm, home.z_mm)
    );
    assert_eq!(listing.lines().count(), 5);
    assert!(
        listing.ends_with("10 NT\n20 MO 1\n30 MO 2,C\n"),
        "{listing}"
    );
    assert!(!listing.contains("TL"), "{listing}");
    assert!(!listing.contains("-0.0"), "{listing}");
    // Another tool: a TL line first; the PD lines follow from the tool.
    doc.tool_mm = 250.0;
    let listing = doc.to_listing(&robot).unwrap();
    assert!(listing.starts_with("TL 250.0\nPD 1,"), "{listing}");
    doc.tool_mm = 123.456;
    assert!(doc.to_listing(&robot).unwrap().starts_with("TL 123.456\n"));
    // A hair below zero is written 0.0.
    let mut hair = Document::new(215.0);
    hair.positions.push(StoredPosition {
        number: 4,
        name: None,
        joints: deg([-1e-9, 60.0, -60.0, -60.0, -1e-9]),
    });
    let listing = hair.to_listing(&robot).unwrap();
    assert!(
        listing.starts_with("PD 4,") && listing.contains(",0.0,") && !listing.contains("-0.0"),
        "{listing}"
    );
}

#[test]
fn a_hand_written_listing_reads_and_writes_back_the_same() {
    let listing = "TL 250.0\nPD 1,367.7,133.8,271.8,-60.0,0.0\nPD 7,444.8,-144.5,343.4,-20.0,0.0\n10 NT\n20 MO 1,O\n30 RC 3\n40 MO 7,C\n50 NX\n60 ED\n";
    let robot = robot();
    let doc = Document::from_listing(listing, &robot, &HOME)
        .unwrap_or_else(|e| panic!("{}", e.message(Lang::En)));
    assert_eq!(doc.tool_mm, 250.0);
    assert_eq!(doc.positions.len(), 2);
    assert_eq!(doc.program.lines.len(), 6);
    assert_eq!(doc.to_listing(&robot).unwrap(), listing);
    // And through JSON: the same document.
    let json = Document::from_json(&doc.to_json(), &robot).unwrap();
    assert_identical(&json, &doc);
}

#[track_caller]
fn listing_refused(text: &str) -> DocumentErrors {
    match Document::from_listing(text, &robot(), &HOME) {
        Ok(doc) => panic!("accepted: {doc:?}"),
        Err(errors) => {
            for e in &errors.errors {
                let (en, de) = (e.message(Lang::En), e.message(Lang::De));
                assert!(!en.is_empty() && en != de, "{en}");
                match e.place {
                    Place::Listing {
                        line: Some(l),
                        column,
                        ..
                    } => {
                        assert!(
                            en.starts_with(&format!("line {l}, column {column}: ")),
                            "{en}"
                        );
                        assert!(
                            de.starts_with(&format!("Zeile {l}, Spalte {column}: ")),
                            "{de}"
                        );
                    }
                    Place::Listing {
                        row,
                        line: None,
                        column,
                    } => {
                        assert!(
                            en.starts_with(&format!("row {}, column {column}: ", row + 1)),
                            "{en}"
                        );
                    }
                    Place::Json { .. } => panic!("{e:?}"),
                }
            }
            errors
        }
    }
}

/// An expected listing error: row, line, column and a test of its kind.
type ListingError<'a> = (
    usize,
    Option<u32>,
    usize,
    &'a dyn Fn(&DocumentErrorKind) -> bool,
);

#[track_caller]
fn check_listing(text: &str, expected: &[ListingError<'_>]) {
    let errors = listing_refused(text);
    assert_eq!(
        errors.errors.len(),
        expected.len(),
        "{}",
        errors.message(Lang::En)
    );
    for (e, (row, line, column, kind)) in errors.errors.iter().zip(expected) {
        assert_eq!(
            e.place,
            Place::Listing {
                row: *row,
                line: *line,
                column: *column
            },
            "{}",
            e.message(Lang::En)
        );
        assert!(kind(&e.kind), "{e:?}");
    }
}

#[test]
fn every_listing_error_is_named_with_its_place() {
    use DocumentErrorKind as K;
    check_listing(
        "MO 1\n10 NT",
        &[(0, None, 1, &|k| {
            *k == K::UnnumberedCommand { command: "MO" }
        })],
    );
    check_listing(
        "10 NT\nPD 1,377.5,0,254.3,-60,0",
        &[(1, None, 1, &|k| {
            *k == K::HeaderAfterProgram { command: "PD" }
        })],
    );
    check_listing(
        "10 NT\n  TL 100",
        &[(1, None, 3, &|k| {
            *k == K::HeaderAfterProgram { command: "TL" }
        })],
    );
    check_listing(
        "PD 1,377.5,0,254.3,-60,0\nTL 100\n10 NT",
        &[(1, None, 1, &|k| *k == K::ToolAfterPositions)],
    );
    check_listing(
        "TL 100\nTL 200",
        &[(1, None, 1, &|k| *k == K::DuplicateTool { first_row: 0 })],
    );
    check_listing(
        "PD 1,377.5,0,254.3,-60,0\nPD 1,370,0,254.3,-60,0",
        &[(1, None, 1, &|k| {
            matches!(
                k,
                K::DuplicatePositionNumber {
                    number: 1,
                    first: Place::Listing { row: 0, .. }
                }
            )
        })],
    );
    check_listing(
        "PD 3,2000,0,0,0,0",
        &[(0, None, 1, &|k| {
            matches!(
                k,
                K::PositionRefused {
                    number: 3,
                    refusal: Refusal::Unreachable { .. }
                }
            )
        })],
    );
    check_listing(
        "PD 3,377.5,0,254.3,-60,200",
        &[(
            0,
            None,
            1,
            &|k| matches!(k, K::PositionRefused { number: 3, refusal: Refusal::JointOutOfLimit { limit } } if limit.joint == 5),
        )],
    );
    check_listing(
        "PD 0,377.5,0,254.3,-60,0",
        &[(
            0,
            None,
            4,
            &|k| matches!(k, K::ProgramLine { error } if matches!(error.kind, LineErrorKind::OutOfRange { .. })),
        )],
    );
    check_listing(
        "TL 0",
        &[(0, None, 4, &|k| matches!(k, K::ProgramLine { .. }))],
    );
    check_listing(
        "HELLO\n10 NT",
        &[(
            0,
            None,
            1,
            &|k| matches!(k, K::ProgramLine { error } if matches!(&error.kind, LineErrorKind::UnknownCommand { found } if found == "HELLO")),
        )],
    );
    // Program lines keep their own line numbers and columns; unnumbered text after the program
    // began is a line without its number.
    check_listing(
        "PD 1,377.5,0,254.3,-60,0\n10 NT\n20 MO 0\nhello\n30 GT 99",
        &[
            (2, Some(20), 7, &|k| matches!(k, K::ProgramLine { .. })),
            (
                3,
                None,
                1,
                &|k| matches!(k, K::ProgramLine { error } if matches!(error.kind, LineErrorKind::MissingLineNumber { .. })),
            ),
            (
                4,
                Some(30),
                7,
                &|k| matches!(k, K::ProgramLine { error } if error.kind == LineErrorKind::MissingTarget { target: 99 }),
            ),
        ],
    );
    let e = listing_refused("PD 3,2000,0,0,0,0");
    let en = e.message(Lang::En);
    assert!(
        en.starts_with("row 1, column 1: PD 3 cannot be taught: unreachable"),
        "{en}"
    );
    let de = e.message(Lang::De);
    assert!(
        de.starts_with("Textzeile 1, Spalte 1: PD 3 lässt sich nicht einlernen: nicht erreichbar"),
        "{de}"
    );
}

#[test]
fn a_reach_over_position_is_named_by_to_listing() {
    let robot = robot();
    let mut doc = Document::from_json(BASE, &robot).unwrap();
    for number in [5, 3] {
        doc.positions.push(StoredPosition {
            number,
            name: None,
            // θ2 = 100° (past vertical): the TCP lies on the far side of the waist axis.
            joints: deg([-150.0, 100.0, 0.0, 90.0, -180.0]),
        });
    }
    let before = doc.clone();
    let e = doc.to_listing(&robot).unwrap_err();
    assert_eq!(e.numbers, [3, 5]);
    assert_eq!(doc, before);
    let en = e.message(Lang::En);
    assert!(
        en.starts_with("positions 3, 5 cannot be written as PD x,y,z,p,r"),
        "{en}"
    );
    assert!(en.contains("reach-over") && en.contains("JSON"), "{en}");
    let de = e.message(Lang::De);
    assert!(de.starts_with("Positionen 3, 5 lassen sich nicht"), "{de}");
    doc.positions.retain(|p| p.number != 5);
    assert!(
        doc.to_listing(&robot)
            .unwrap_err()
            .message(Lang::En)
            .starts_with("position 3 cannot")
    );
    // JSON keeps it.
    assert_identical(&Document::from_json(&doc.to_json(), &robot).unwrap(), &doc);
}

/// Positions on every joint bound, with the elbow straight or within 10⁻⁶° of it, and with the
/// TCP on or next to the waist axis go through the listing: written, read back in range (settled
/// onto the bound where the rounded numbers lie a hair beyond it), each coordinate within one step
/// of the resolution, and written again as the same text.
#[test]
fn positions_on_the_bounds_go_through_the_listing() {
    let robot = robot();
    let reference = [20.0, 50.0, -40.0, -30.0, 10.0];
    let mut cases: Vec<(String, Joints)> = Vec::new();
    for i in 0..JOINT_COUNT {
        for bound in robot.limits.range_deg(i) {
            let mut d = reference;
            d[i] = bound;
            cases.push((format!("J{} = {bound}°", i + 1), deg(d)));
        }
    }
    for t3 in [0.0, -1e-7, -1e-6] {
        for t2 in [-30.0, 20.0, 100.0] {
            // θ4 keeps the TCP in front of the waist axis (not reach-over).
            let t4 = if t2 > 90.0 { -60.0 } else { 60.0 };
            cases.push((
                format!("θ2 = {t2}°, θ3 = {t3}°"),
                deg([-150.0, t2, t3, t4, 180.0]),
            ));
            cases.push((
                format!("θ2 = {t2}°, θ3 = {t3}°, θ1 150°"),
                deg([150.0, t2, t3, -90.0, -180.0]),
            ));
        }
    }
    cases.push(("a corner".into(), deg([150.0, 100.0, 0.0, -90.0, 180.0])));
    cases.push((
        "another corner".into(),
        deg([-150.0, -30.0, 0.0, 90.0, -180.0]),
    ));
    // The TCP on the waist axis, the tool vertical and tilted, and about 0.03 mm off it.
    for (t1, p) in [(40.0, 90.0), (-150.0, 80.0), (150.0, 85.0), (0.0, 100.0)] {
        let j = on_axis(&robot, t1, 100.0, p, 30.0, true)
            .unwrap_or_else(|| panic!("no on-axis pose for θ1 {t1}°, p {p}°"));
        cases.push((format!("on the axis, θ1 = {t1}°, p = {p}°"), j));
        let mut rad = j.rad();
        rad[1] -= 5e-5;
        cases.push((
            format!("next to the axis, θ1 = {t1}°, p = {p}°"),
            Joints::from_rad(rad).unwrap(),
        ));
    }
    let mut settled = 0;
    for (what, joints) in &cases {
        assert!(
            robot.limits.check(joints).is_ok(),
            "{what}: {:?}",
            joints.deg()
        );
        assert!(expressible(&robot, joints), "{what}: {:?}", joints.deg());
        let mut doc = Document::new(215.0);
        doc.positions.push(StoredPosition {
            number: 1,
            name: None,
            joints: *joints,
        });
        let listing = doc
            .to_listing(&robot)
            .unwrap_or_else(|e| panic!("{what}: {}", e.message(Lang::En)));
        let back = Document::from_listing(&listing, &robot, &HOME)
            .unwrap_or_else(|e| panic!("{what}: {}\n{listing}", e.message(Lang::En)));
        let b = back.positions[0].joints;
        assert!(robot.limits.check(&b).is_ok(), "{what}: {:?}", b.deg());
        let (pa, pb) = (
            pose_of(&robot.geometry, joints).to_array(),
            pose_of(&robot.geometry, &b).to_array(),
        );
        for k in 0..5 {
            assert!(
                (pa[k] - pb[k]).abs() <= LISTING_TOL,
                "{what}: coordinate {k}: {} → {}\n{listing}",
                pa[k],
                pb[k]
            );
        }
        assert_eq!(back.to_listing(&robot).unwrap(), listing, "{what}");
        // What `MP` makes of the line: refused when the rounding put it beyond the bound.
        let numbers: Vec<f64> = listing.trim_end()[5..]
            .split(',')
            .map(|t| t.parse().unwrap())
            .collect();
        let line = MovemasterPose::from_array(numbers.try_into().unwrap());
        if joints_from_pose(&robot, &line, &HOME).is_err() {
            settled += 1;
            // Settled onto a bound: some joint is on its bound exactly.
            let on_bound = (0..JOINT_COUNT).any(|i| {
                b.get(i) == robot.limits.min_rad[i] || b.get(i) == robot.limits.max_rad[i]
            });
            assert!(
                on_bound,
                "{what}: settled, yet no joint on a bound: {:?}",
                b.deg()
            );
        }
    }
    eprintln!(
        "{} positions on the bounds, {settled} of them settled onto a bound",
        cases.len()
    );
    assert!(
        settled >= 5,
        "only {settled} of {} needed settling",
        cases.len()
    );
}

/// Settling is for rounding only: a `PD` line a few tenths beyond a bound or the reach is still
/// refused with the joint or the reach named.
#[test]
fn a_pd_line_beyond_a_bound_by_more_than_the_rounding_is_refused() {
    let robot = robot();
    let numbers = |d: [f64; 5]| pd_numbers(&robot.geometry, &deg(d));
    // θ2 half a degree beyond 100°, the pitch kept.
    let e = listing_refused(&format!(
        "PD 3,{}",
        numbers([20.0, 100.5, -40.0, -30.5, 10.0])
    ));
    assert!(
        matches!(
            &e.errors[0].kind,
            DocumentErrorKind::PositionRefused { number: 3, refusal: Refusal::JointOutOfLimit { limit } } if limit.joint == 2
        ),
        "{e:?}"
    );
    // The straight arm 0.3 mm beyond its reach.
    let straight = pose_of(&robot.geometry, &deg([0.0, 50.0, 0.0, -50.0, 0.0]));
    let (c, s) = (50f64.to_radians().cos(), 50f64.to_radians().sin());
    let e = listing_refused(&format!(
        "PD 4,{:.1},0.0,{:.1},0.0,0.0",
        straight.x_mm + 0.3 * c,
        straight.z_mm + 0.3 * s
    ));
    assert!(
        matches!(
            &e.errors[0].kind,
            DocumentErrorKind::PositionRefused {
                number: 4,
                refusal: Refusal::Unreachable { .. }
            }
        ),
        "{e:?}"
    );
}

/// A position whose rounded line the reader cannot settle is reported at export, never changed:
/// θ1 = −150°, the elbow straight and θ4 = 90° (three bounds), its z and p each within 10⁻⁴ of
/// their rounding edge and coupled through θ2 (one of about 500 000 positions sampled on the
/// bounds). Its line read back would be refused.
#[test]
fn a_position_whose_line_does_not_read_back_is_reported_at_export() {
    let robot = robot();
    let edge = deg([
        -150.0,
        18.95001110231685,
        0.0,
        89.99999941050265,
        57.879250150051696,
    ]);
    assert!(expressible(&robot, &edge), "not a reach-over pose");
    let mut doc = Document::from_json(BASE, &robot).unwrap();
    doc.positions.push(StoredPosition {
        number: 4,
        name: None,
        joints: edge,
    });
    let before = doc.clone();
    let e = doc.to_listing(&robot).unwrap_err();
    assert_eq!(e.numbers, [4]);
    assert_eq!(e.rounding, [4]);
    assert_eq!(doc, before);
    assert_line_does_not_read_back(&doc, 4);
    let en = e.message(Lang::En);
    assert!(
        en.starts_with("position 4 cannot be written as PD x,y,z,p,r to 0.1 mm / 0.1°")
            && en.ends_with("save the document as JSON to keep it")
            && !en.contains("reach-over"),
        "{en}"
    );
    let de = e.message(Lang::De);
    assert!(
        de.starts_with("Position 4 lässt sich nicht auf 0,1 mm / 0,1°"),
        "{de}"
    );
    // With a reach-over position too: both named, each with its reason.
    doc.positions.push(StoredPosition {
        number: 9,
        name: None,
        joints: deg([-150.0, 100.0, 0.0, 90.0, -180.0]),
    });
    let e = doc.to_listing(&robot).unwrap_err();
    assert_eq!(
        (e.numbers.as_slice(), e.rounding.as_slice()),
        (&[4, 9][..], &[4][..])
    );
    let en = e.message(Lang::En);
    assert!(
        en.starts_with("position 9 cannot be written as PD x,y,z,p,r: PD describes")
            && en.contains("; position 4 cannot be written as PD x,y,z,p,r to 0.1 mm")
            && en.ends_with("to keep them"),
        "{en}"
    );
    // JSON keeps it.
    assert_identical(&Document::from_json(&doc.to_json(), &robot).unwrap(), &doc);
}

#[test]
fn a_629_position_document_parses() {
    let robot = robot();
    let mut s = Sampler::new(629);
    let mut doc = Document::new(215.0);
    doc.positions = (1..=MAX_POSITION)
        .map(|number| StoredPosition {
            number,
            name: (number % 2 == 0).then(|| format!("position {number}")),
            joints: listing_joints(&mut s, &robot),
        })
        .collect();
    doc.program = Program::parse(
        &(1..=MAX_POSITION)
            .map(|n| format!("{} MO {n}\n", u32::from(n) * 10))
            .collect::<String>(),
    )
    .unwrap();
    let json = doc.to_json();
    let back = Document::from_json(&json, &robot).unwrap();
    assert_identical(&back, &doc);
    let listing = doc.to_listing(&robot).unwrap();
    let from_listing = Document::from_listing(&listing, &robot, &HOME).unwrap();
    assert_eq!(from_listing.positions.len(), 629);
    assert_eq!(from_listing.to_listing(&robot).unwrap(), listing);
    #[cfg(not(target_arch = "wasm32"))]
    {
        let time = |f: &dyn Fn()| {
            let start = std::time::Instant::now();
            let runs = 5;
            for _ in 0..runs {
                f();
            }
            start.elapsed() / runs
        };
        let json_time = time(&|| {
            std::hint::black_box(Document::from_json(std::hint::black_box(&json), &robot).is_ok());
        });
        let listing_time = time(&|| {
            std::hint::black_box(
                Document::from_listing(std::hint::black_box(&listing), &robot, &HOME).is_ok(),
            );
        });
        eprintln!(
            "629 positions + 629 lines: JSON {json_time:?}, listing {listing_time:?} per parse"
        );
        // A few ms on an idle machine; the bound catches a quadratic reader, not a busy CPU (the
        // suites run beside the wasm and browser builds on two cores).
        assert!(json_time.as_millis() < 250, "{json_time:?}");
        assert!(listing_time.as_millis() < 250, "{listing_time:?}");
    }
}
