//! The Movemaster program language: every command with valid arguments, every error kind with its
//! row, line and column, the messages in both languages, programs generated from seeds (valid
//! ones read back exactly, garbage never panics), a 1000-line program. Runs natively and as wasm
//! in headless Chromium; the properties also run under proptest natively.

#[path = "support/sample.rs"]
mod sample;

use rm501_teachbox::movemaster::{Gripper, MovemasterPose};
use rm501_teachbox::program::{
    Argument, Instruction, LineError, LineErrorKind, MAX_LINE_ERRORS, Program, parse_line,
};
use rm501_teachbox::refusal::Lang;
use sample::Sampler;
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

fn pose(v: [f64; 5]) -> MovemasterPose {
    MovemasterPose::from_array(v)
}

#[track_caller]
fn check_ok(text: &str, expected: Instruction) {
    let line = parse_line(text).unwrap_or_else(|e| panic!("{text:?}: {}", e.message(Lang::En)));
    assert_eq!(line.instruction, expected, "{text:?}");
    assert_eq!(line.text, text.trim(), "{text:?}");
    assert_eq!(line.instruction.mnemonic(), expected.mnemonic());
}

#[test]
fn every_command_with_valid_arguments() {
    use Instruction as I;
    let table: Vec<(&str, Instruction)> = vec![
        ("10 NT", I::Nest),
        (
            "20 MO 1",
            I::MoveTo {
                position: 1,
                gripper: None,
            },
        ),
        (
            "20 MO 629,O",
            I::MoveTo {
                position: 629,
                gripper: Some(Gripper::Open),
            },
        ),
        (
            "20 MO 12 , c",
            I::MoveTo {
                position: 12,
                gripper: Some(Gripper::Closed),
            },
        ),
        (
            "30 MJ 10,-20.5,+3,.5,5.",
            I::MoveJoints {
                deg: [10.0, -20.5, 3.0, 0.5, 5.0],
            },
        ),
        (
            "40 DW 0,-12.5,100",
            I::Draw {
                mm: [0.0, -12.5, 100.0],
            },
        ),
        (
            "50 MP 367.7,133.8,271.8,-60,0",
            I::MovePose {
                pose: pose([367.7, 133.8, 271.8, -60.0, 0.0]),
            },
        ),
        (
            "60 PD 5,367.7,133.8,271.8,-60.0,15",
            I::DefinePosition {
                position: 5,
                pose: pose([367.7, 133.8, 271.8, -60.0, 15.0]),
            },
        ),
        ("70 HE 3", I::Here { position: 3 }),
        ("80 PC 629", I::ClearPosition { position: 629 }),
        ("90 SP 0", I::Speed { level: 0 }),
        ("91 SP 9", I::Speed { level: 9 }),
        ("100 TI 0", I::Timer { tenths: 0 }),
        ("101 TI 32767", I::Timer { tenths: 32767 }),
        ("110 GO", I::GripperOpen),
        ("120 GC", I::GripperClose),
        ("130 TL 250", I::ToolLength { mm: 250.0 }),
        ("131 TL 1000", I::ToolLength { mm: 1000.0 }),
        ("132 TL 0.5", I::ToolLength { mm: 0.5 }),
        ("140 RC 1", I::Repeat { count: 1 }),
        ("141 RC 32767", I::Repeat { count: 32767 }),
        ("150 NX", I::Next),
        ("160 GT 10", I::GoToLine { line: 10 }),
        ("161 GT 9999", I::GoToLine { line: 9999 }),
        ("170 ED", I::End),
        ("180 WH", I::Where),
        ("9999 WH", I::Where),
        ("1 NT", I::Nest),
    ];
    for (text, expected) in table {
        check_ok(text, expected);
    }
}

#[test]
fn spelling_is_free_where_the_controller_is() {
    use Instruction as I;
    check_ok("10 nt", I::Nest);
    check_ok("  10\tmo\t7 ,\to  ", {
        I::MoveTo {
            position: 7,
            gripper: Some(Gripper::Open),
        }
    });
    check_ok("0010 Mo 007", {
        I::MoveTo {
            position: 7,
            gripper: None,
        }
    });
    check_ok("10 MJ -0,0,0,0,-0.0", I::MoveJoints { deg: [0.0; 5] });
    // "-0" is 0, not −0.
    let Instruction::MoveJoints { deg } = parse_line("10 MJ -0,0,0,0,0").unwrap().instruction
    else {
        panic!()
    };
    assert!(deg[0].is_sign_positive());
    let line = parse_line("  20   MO 1,C  ").unwrap();
    assert_eq!(line.number, 20);
    assert_eq!(line.text, "20   MO 1,C");
    assert_eq!(line.command_text(), "MO 1,C");
}

/// One expected error: row, line, column, kind.
type Expected = (usize, Option<u32>, usize, LineErrorKind);

#[track_caller]
fn check_line_error(text: &str, line: Option<u32>, column: usize, kind: LineErrorKind) {
    match parse_line(text) {
        Ok(l) => panic!("{text:?} parsed as {l:?}"),
        Err(e) => {
            assert_eq!(
                (e.row, e.line, e.column, &e.kind),
                (0, line, column, &kind),
                "{text:?}"
            );
            check_messages(&e);
        }
    }
}

#[track_caller]
fn check_messages(e: &LineError) {
    let (en, de) = (e.message(Lang::En), e.message(Lang::De));
    assert!(!en.is_empty() && !de.is_empty());
    assert_ne!(en, de);
    match e.line {
        Some(line) => {
            assert!(
                en.starts_with(&format!("line {line}, column {}: ", e.column)),
                "{en}"
            );
            assert!(
                de.starts_with(&format!("Zeile {line}, Spalte {}: ", e.column)),
                "{de}"
            );
        }
        None => {
            let row = e.row + 1;
            assert!(
                en.starts_with(&format!("row {row}, column {}: ", e.column)),
                "{en}"
            );
            assert!(
                de.starts_with(&format!("Textzeile {row}, Spalte {}: ", e.column)),
                "{de}"
            );
        }
    }
    assert_eq!(e.to_string(), en);
}

fn out_of_range(what: Argument, min: f64, max: f64, found: &str) -> LineErrorKind {
    LineErrorKind::OutOfRange {
        what,
        min,
        max,
        min_exclusive: false,
        found: found.into(),
    }
}

#[test]
fn every_line_error_kind_with_its_place() {
    use LineErrorKind as K;
    let s = |t: &str| t.to_string();
    let cases: Vec<(&str, Option<u32>, usize, LineErrorKind)> = vec![
        ("MO 1", None, 1, K::MissingLineNumber { found: s("MO") }),
        ("  -5 NT", None, 3, K::MissingLineNumber { found: s("-5") }),
        ("", None, 1, K::MissingLineNumber { found: s("") }),
        ("0 NT", None, 1, K::LineNumberOutOfRange { found: s("0") }),
        (
            "10000 NT",
            None,
            1,
            K::LineNumberOutOfRange { found: s("10000") },
        ),
        (
            "123456789012345678901234 NT",
            None,
            1,
            K::LineNumberOutOfRange {
                found: s("12345678901234567890…"),
            },
        ),
        (
            "10MO 1",
            Some(10),
            3,
            K::TrailingCharacters {
                after: Argument::LineNumber,
                found: s("MO"),
            },
        ),
        ("10", Some(10), 3, K::EmptyCommand),
        ("10   ", Some(10), 6, K::EmptyCommand),
        ("10 XY 1", Some(10), 4, K::UnknownCommand { found: s("XY") }),
        ("10 MO1", Some(10), 4, K::UnknownCommand { found: s("MO1") }),
        (
            "30 MO 0",
            Some(30),
            7,
            out_of_range(Argument::Position, 1.0, 629.0, "0"),
        ),
        (
            "30 MO 630",
            Some(30),
            7,
            out_of_range(Argument::Position, 1.0, 629.0, "630"),
        ),
        (
            "30 MO -1",
            Some(30),
            7,
            out_of_range(Argument::Position, 1.0, 629.0, "-1"),
        ),
        (
            "10 MO abc",
            Some(10),
            7,
            K::ExpectedNumber {
                what: Argument::Position,
                found: s("abc"),
            },
        ),
        (
            "10 MO 1.5",
            Some(10),
            7,
            K::NotAnInteger {
                what: Argument::Position,
                found: s("1.5"),
            },
        ),
        (
            "10 MJ 1,2,x,4,5",
            Some(10),
            11,
            K::ExpectedNumber {
                what: Argument::D3,
                found: s("x"),
            },
        ),
        (
            "10 MJ 1e3,0,0,0,0",
            Some(10),
            7,
            K::ExpectedNumber {
                what: Argument::D1,
                found: s("1e3"),
            },
        ),
        (
            "10 MJ 0,nan,0,0,0",
            Some(10),
            9,
            K::ExpectedNumber {
                what: Argument::D2,
                found: s("nan"),
            },
        ),
        (
            "10 MP 0,0,inf,0,0",
            Some(10),
            11,
            K::ExpectedNumber {
                what: Argument::Z,
                found: s("inf"),
            },
        ),
        (
            "10 MJ 1,,3,4,5",
            Some(10),
            9,
            K::ExpectedNumber {
                what: Argument::D2,
                found: s(""),
            },
        ),
        (
            "10 DW 1,2,--3",
            Some(10),
            11,
            K::ExpectedNumber {
                what: Argument::Dz,
                found: s("--3"),
            },
        ),
        (
            "10 MJ 1,2,3,4",
            Some(10),
            14,
            K::TooFewArguments {
                command: "MJ",
                min: 5,
                max: 5,
                found: 4,
            },
        ),
        (
            "10 MO",
            Some(10),
            6,
            K::TooFewArguments {
                command: "MO",
                min: 1,
                max: 2,
                found: 0,
            },
        ),
        (
            "10 MJ 1,2,3,4,5,6",
            Some(10),
            17,
            K::TooManyArguments {
                command: "MJ",
                min: 5,
                max: 5,
                found: 6,
            },
        ),
        (
            "10 NT 5",
            Some(10),
            7,
            K::TooManyArguments {
                command: "NT",
                min: 0,
                max: 0,
                found: 1,
            },
        ),
        (
            "10 MO 1,C,O",
            Some(10),
            11,
            K::TooManyArguments {
                command: "MO",
                min: 1,
                max: 2,
                found: 3,
            },
        ),
        (
            "10 MO 1,X",
            Some(10),
            9,
            K::BadGripperFlag { found: s("X") },
        ),
        ("10 MO 1,", Some(10), 9, K::BadGripperFlag { found: s("") }),
        (
            "10 MO 1,open",
            Some(10),
            9,
            K::BadGripperFlag { found: s("open") },
        ),
        (
            "10 MO 1 2",
            Some(10),
            9,
            K::TrailingCharacters {
                after: Argument::Position,
                found: s("2"),
            },
        ),
        (
            "10 MJ 1 2,3,4,5,6",
            Some(10),
            9,
            K::TrailingCharacters {
                after: Argument::D1,
                found: s("2"),
            },
        ),
        (
            "10 SP 10",
            Some(10),
            7,
            out_of_range(Argument::SpeedLevel, 0.0, 9.0, "10"),
        ),
        (
            "10 TI 32768",
            Some(10),
            7,
            out_of_range(Argument::Tenths, 0.0, 32767.0, "32768"),
        ),
        (
            "10 RC 0",
            Some(10),
            7,
            out_of_range(Argument::RepeatCount, 1.0, 32767.0, "0"),
        ),
        (
            "10 GT 10000",
            Some(10),
            7,
            out_of_range(Argument::TargetLine, 1.0, 9999.0, "10000"),
        ),
        (
            "10 MP 6000,0,0,0,0",
            Some(10),
            7,
            out_of_range(Argument::X, -5000.0, 5000.0, "6000"),
        ),
        (
            "10 MJ 0,0,0,0,361",
            Some(10),
            15,
            out_of_range(Argument::D5, -360.0, 360.0, "361"),
        ),
        (
            "10 TL 0",
            Some(10),
            7,
            K::OutOfRange {
                what: Argument::ToolLength,
                min: 0.0,
                max: 1000.0,
                min_exclusive: true,
                found: s("0"),
            },
        ),
        (
            "10 TL 1000.5",
            Some(10),
            7,
            K::OutOfRange {
                what: Argument::ToolLength,
                min: 0.0,
                max: 1000.0,
                min_exclusive: true,
                found: s("1000.5"),
            },
        ),
    ];
    for (text, line, column, kind) in cases {
        check_line_error(text, line, column, kind);
    }
    // 400 digits parse to ∞: out of range, the found text cut to 20 characters.
    check_line_error(
        &format!("10 DW {},0,0", "9".repeat(400)),
        Some(10),
        7,
        out_of_range(Argument::Dx, -5000.0, 5000.0, "99999999999999999999…"),
    );
}

#[track_caller]
fn check_program_errors(text: &str, expected: &[Expected]) {
    let errors = match Program::parse(text) {
        Ok(p) => panic!("{text:?} parsed as {p:?}"),
        Err(errors) => errors,
    };
    let got: Vec<Expected> = errors
        .iter()
        .map(|e| (e.row, e.line, e.column, e.kind.clone()))
        .collect();
    assert_eq!(got, expected, "{text:?}");
    for e in &errors {
        check_messages(e);
    }
}

#[test]
fn structure_errors_name_the_line_and_what_is_missing() {
    use LineErrorKind as K;
    check_program_errors(
        "10 NT\n10 NT",
        &[(
            1,
            Some(10),
            1,
            K::DuplicateLineNumber {
                number: 10,
                earlier_row: 0,
            },
        )],
    );
    // Blank rows are skipped but keep their row numbers.
    check_program_errors(
        "\n\n10 NT\n   \n  10 ED",
        &[(
            4,
            Some(10),
            3,
            K::DuplicateLineNumber {
                number: 10,
                earlier_row: 2,
            },
        )],
    );
    check_program_errors(
        "10 NT\n20 NT\n15 NT\n30 NT",
        &[(
            2,
            Some(15),
            1,
            K::NotAscending {
                number: 15,
                previous: 20,
            },
        )],
    );
    check_program_errors("10 NT\n20 NX", &[(1, Some(20), 4, K::NextWithoutRepeat)]);
    check_program_errors("10 RC 2\n20 NT", &[(0, Some(10), 4, K::RepeatWithoutNext)]);
    check_program_errors(
        "10 RC 2\n20 RC 3\n30 NX",
        &[(0, Some(10), 4, K::RepeatWithoutNext)],
    );
    check_program_errors(
        "10 GT 30\n20 ED",
        &[(0, Some(10), 7, K::MissingTarget { target: 30 })],
    );
    // A line error wins over the order check of the same row; a GT to a mistyped line is one
    // error, not two.
    check_program_errors(
        "10 NT\n5 XX",
        &[(1, Some(5), 3, K::UnknownCommand { found: "XX".into() })],
    );
    check_program_errors(
        "10 GT 20\n20 XX",
        &[(1, Some(20), 4, K::UnknownCommand { found: "XX".into() })],
    );
    // Several errors in row order.
    check_program_errors(
        "10 NX\n20 MO 0\n30 GT 99\n40 RC 1",
        &[
            (0, Some(10), 4, K::NextWithoutRepeat),
            (
                1,
                Some(20),
                7,
                out_of_range(Argument::Position, 1.0, 629.0, "0"),
            ),
            (2, Some(30), 7, K::MissingTarget { target: 99 }),
            (3, Some(40), 4, K::RepeatWithoutNext),
        ],
    );
}

#[test]
fn at_most_twenty_errors_in_row_order() {
    let text: String = (1..=50).map(|i| format!("{i} XX\n")).collect();
    let errors = Program::parse(&text).unwrap_err();
    assert_eq!(errors.len(), MAX_LINE_ERRORS);
    assert!(errors.windows(2).all(|w| w[0].row < w[1].row));
    assert_eq!(errors[0].row, 0);
}

#[test]
fn the_messages_say_where_what_was_expected_and_what_was_found() {
    let e = parse_line("30 MO 0").unwrap_err();
    assert_eq!(
        e.message(Lang::En),
        "line 30, column 7: expected a position number 1…629, found “0”"
    );
    assert_eq!(
        e.message(Lang::De),
        "Zeile 30, Spalte 7: erwartet: eine Positionsnummer 1…629, gefunden „0“"
    );
    let e = parse_line("10 FOO").unwrap_err();
    let en = e.message(Lang::En);
    for m in ["NT", "MO", "MJ", "DW", "MP", "PD", "GT", "WH", "“FOO”"] {
        assert!(en.contains(m), "{en}");
    }
    let e = parse_line("10 MJ 1,2,3,4").unwrap_err();
    assert!(
        e.message(Lang::En).contains("MJ takes 5 arguments"),
        "{}",
        e.message(Lang::En)
    );
    assert!(
        e.message(Lang::De).contains("MJ braucht 5 Argumente"),
        "{}",
        e.message(Lang::De)
    );
    // A German decimal comma makes one argument two: the message says how decimals are written.
    let e = parse_line("10 DW 1,5,0,0").unwrap_err();
    assert_eq!(
        e.message(Lang::De),
        "Zeile 10, Spalte 13: zu viele Argumente: DW nimmt 3 Argumente (DW dx,dy,dz), gefunden 4 — Dezimalzahlen mit Punkt: „1.5“, nicht „1,5“"
    );
    assert!(
        e.message(Lang::En)
            .ends_with("found 4 — decimals take a point: “1.5”, not “1,5”"),
        "{}",
        e.message(Lang::En)
    );
    let e = parse_line("10 NT 1").unwrap_err();
    assert!(
        !e.message(Lang::En).contains("decimals"),
        "NT takes no decimals"
    );
    let e = parse_line("10 MJ 1,2,x,4,5").unwrap_err();
    assert!(e.message(Lang::En).contains("d3"));
    let e = parse_line("10 MO 1,X").unwrap_err();
    assert!(e.message(Lang::En).contains("O (open) or C (close)"));
    let e = parse_line("10 TL 0").unwrap_err();
    assert!(
        e.message(Lang::En)
            .contains("greater than 0 and at most 1000")
    );
    let e = parse_line(&format!("10 XY{}", "Z".repeat(40))).unwrap_err();
    assert!(
        e.message(Lang::En).contains("“XYZZZZZZZZZZZZZZZZZZ…”"),
        "{}",
        e.message(Lang::En)
    );
    let errors = Program::parse("10 NT\n10 NT").unwrap_err();
    assert!(errors[0].message(Lang::En).contains("first in row 1"));
}

#[test]
fn loops_nest_and_match() {
    let program =
        Program::parse("10 RC 2\n20 RC 3\n30 NT\n40 NX\n50 RC 4\n60 NX\n70 NX\n80 ED").unwrap();
    assert_eq!(program.matching_next(0), Some(6));
    assert_eq!(program.matching_next(1), Some(3));
    assert_eq!(program.matching_next(4), Some(5));
    assert_eq!(program.matching_next(2), None);
    assert_eq!(program.matching_next(99), None);
    assert_eq!(program.matching_repeat(6), Some(0));
    assert_eq!(program.matching_repeat(3), Some(1));
    assert_eq!(program.matching_repeat(5), Some(4));
    assert_eq!(program.matching_repeat(0), None);
    assert_eq!(program.index_of(50), Some(4));
    assert_eq!(program.index_of(55), None);
    assert_eq!(program.texts()[4], "50 RC 4");
    assert_eq!(program.lines[4].command_text(), "RC 4");
    let from_lines = Program::from_lines(&program.texts()).unwrap();
    assert_eq!(from_lines, program);
    assert_eq!(Program::parse("").unwrap(), Program::default());
}

/// A generated line: its text and the instruction it must read as.
fn generated_line(
    s: &mut Sampler,
    number: u32,
    first_line: u32,
    open_loops: &mut usize,
) -> (String, Instruction) {
    use Instruction as I;
    let int = |s: &mut Sampler, lo: u32, hi: u32| lo + s.below((hi - lo + 1) as usize) as u32;
    // A decimal with up to three places, written in one of the allowed spellings.
    let dec = |s: &mut Sampler, bound: f64| -> (String, f64) {
        let value = (s.range(-bound, bound) * 1000.0).round() / 1000.0;
        let text = match s.below(4) {
            0 => format!("{value}"),
            1 if value > 0.0 => format!("+{value}"),
            2 => format!("{value:.3}"),
            _ => format!("{value}"),
        };
        let parsed: f64 = text.parse().unwrap();
        (text, parsed + 0.0)
    };
    let sep = |s: &mut Sampler| s.pick(&[",", ", ", " ,", " , ", ",\t"]);
    let mnemonic = |s: &mut Sampler, m: &str| -> String {
        match s.below(3) {
            0 => m.to_ascii_lowercase(),
            1 => {
                let mut c = m.chars();
                let first = c.next().unwrap();
                format!("{first}{}", c.as_str().to_ascii_lowercase())
            }
            _ => m.to_string(),
        }
    };
    let choice = s.below(18);
    let (command, instruction) = match choice {
        0 => (mnemonic(s, "NT"), I::Nest),
        1 => {
            let position = int(s, 1, 629) as u16;
            let gripper = s.pick(&[None, Some(Gripper::Open), Some(Gripper::Closed)]);
            let flag = match gripper {
                None => String::new(),
                Some(Gripper::Open) => format!("{}{}", sep(s), s.pick(&["O", "o"])),
                Some(Gripper::Closed) => format!("{}{}", sep(s), s.pick(&["C", "c"])),
            };
            (
                format!("{} {position}{flag}", mnemonic(s, "MO")),
                I::MoveTo { position, gripper },
            )
        }
        2 => {
            let mut deg = [0.0; 5];
            let mut parts = Vec::new();
            for d in &mut deg {
                let (t, v) = dec(s, 360.0);
                *d = v;
                parts.push(t);
            }
            let mut text = mnemonic(s, "MJ") + " " + &parts[0];
            for p in &parts[1..] {
                text += sep(s);
                text += p;
            }
            (text, I::MoveJoints { deg })
        }
        3 => {
            let (a, x) = dec(s, 100.0);
            let (b, y) = dec(s, 100.0);
            let (c, z) = dec(s, 100.0);
            (
                format!("{} {a}{}{b}{}{c}", mnemonic(s, "DW"), sep(s), sep(s)),
                I::Draw { mm: [x, y, z] },
            )
        }
        4 | 5 => {
            let mut v = [0.0; 5];
            let mut parts = Vec::new();
            for (i, slot) in v.iter_mut().enumerate() {
                let (t, x) = dec(s, if i < 3 { 900.0 } else { 180.0 });
                *slot = x;
                parts.push(t);
            }
            let position = int(s, 1, 629) as u16;
            let (m, prefix, instruction) = if choice == 4 {
                ("MP", String::new(), I::MovePose { pose: pose(v) })
            } else {
                (
                    "PD",
                    format!("{position},"),
                    I::DefinePosition {
                        position,
                        pose: pose(v),
                    },
                )
            };
            (
                format!("{} {prefix}{}", mnemonic(s, m), parts.join(",")),
                instruction,
            )
        }
        6 => {
            let position = int(s, 1, 629) as u16;
            (
                format!("{} {position}", mnemonic(s, "HE")),
                I::Here { position },
            )
        }
        7 => {
            let position = int(s, 1, 629) as u16;
            (
                format!("{} {position}", mnemonic(s, "PC")),
                I::ClearPosition { position },
            )
        }
        8 => {
            let level = int(s, 0, 9) as u8;
            (format!("{} {level}", mnemonic(s, "SP")), I::Speed { level })
        }
        9 => {
            let tenths = int(s, 0, 32767);
            (
                format!("{} {tenths}", mnemonic(s, "TI")),
                I::Timer { tenths },
            )
        }
        10 => (mnemonic(s, "GO"), I::GripperOpen),
        11 => (mnemonic(s, "GC"), I::GripperClose),
        12 => {
            let mm = (s.range(0.001, 1000.0) * 1000.0).round() / 1000.0;
            (format!("{} {mm}", mnemonic(s, "TL")), I::ToolLength { mm })
        }
        13 => {
            *open_loops += 1;
            let count = int(s, 1, 32767);
            (
                format!("{} {count}", mnemonic(s, "RC")),
                I::Repeat { count },
            )
        }
        14 if *open_loops > 0 => {
            *open_loops -= 1;
            (mnemonic(s, "NX"), I::Next)
        }
        15 => (mnemonic(s, "ED"), I::End),
        16 => (mnemonic(s, "WH"), I::Where),
        _ => (
            // A jump back to the first line (it always exists).
            format!("{} {first_line}", mnemonic(s, "GT")),
            I::GoToLine { line: first_line },
        ),
    };
    let lead = s.pick(&["", " ", "\t"]);
    let gap = s.pick(&[" ", "  ", "\t"]);
    let tail = s.pick(&["", " ", "  "]);
    (format!("{lead}{number}{gap}{command}{tail}"), instruction)
}

/// A valid program of up to `max_lines` lines from a seed reads back exactly.
fn generated_program_reads_back(seed: u64, max_lines: usize) {
    let mut s = Sampler::new(seed);
    let count = 1 + s.below(max_lines);
    let mut number = 1;
    let mut open = 0;
    let mut rows = Vec::new();
    let mut expected = Vec::new();
    for i in 0..count {
        let (text, instruction) = generated_line(&mut s, number, 1, &mut open);
        rows.push(text.clone());
        expected.push((number, instruction, text.trim().to_string()));
        if s.chance(0.1) {
            rows.push(s.pick(&["", "  ", "\t"]).to_string());
        }
        number += 1 + s.below(if i % 2 == 0 { 3 } else { 9 }) as u32;
    }
    for _ in 0..open {
        rows.push(format!("{number} NX"));
        expected.push((number, Instruction::Next, format!("{number} NX")));
        number += 1;
    }
    let text = rows.join(s.pick(&["\n", "\r\n"]));
    let program = Program::parse(&text).unwrap_or_else(|e| {
        panic!(
            "seed {seed}: {}\n{text}",
            e.iter()
                .map(|e| e.message(Lang::En))
                .collect::<Vec<_>>()
                .join("\n")
        )
    });
    assert_eq!(program.lines.len(), expected.len(), "seed {seed}");
    for (line, (number, instruction, text)) in program.lines.iter().zip(&expected) {
        assert_eq!(line.number, *number, "seed {seed}");
        assert_eq!(&line.instruction, instruction, "seed {seed}: {text}");
        assert_eq!(&line.text, text, "seed {seed}");
        // Each line alone reads the same (check-as-you-type).
        assert_eq!(parse_line(text).as_ref(), Ok(line), "seed {seed}");
    }
    // The texts read back as the same program.
    assert_eq!(Program::from_lines(&program.texts()), Ok(program.clone()));
}

/// Garbage never panics; every error lies inside its input, and says so in both languages.
fn garbage_is_refused_calmly(seed: u64) {
    let mut s = Sampler::new(seed);
    let alphabet: Vec<char> = "0123456789 ,.-+MOJNTXCPDWRSGHEIL\t,é→\u{0}"
        .chars()
        .collect();
    let rows: Vec<String> = (0..1 + s.below(12))
        .map(|_| {
            let len = s.below(24);
            let mut row: String = (0..len).map(|_| s.pick(&alphabet)).collect();
            if s.chance(0.5) {
                row = format!("{} {row}", s.below(12000));
            }
            row
        })
        .collect();
    if let Err(errors) = Program::from_lines(&rows) {
        assert!(!errors.is_empty() && errors.len() <= MAX_LINE_ERRORS);
        for e in &errors {
            let len = rows[e.row].chars().count();
            assert!(
                e.column >= 1 && e.column <= len + 1,
                "{e:?} in {:?}",
                rows[e.row]
            );
            check_messages(e);
        }
        assert!(errors.windows(2).all(|w| w[0].row <= w[1].row));
    }
}

#[test]
fn generated_programs_read_back_from_fixed_seeds() {
    for seed in 0..300 {
        generated_program_reads_back(seed, 60);
    }
}

#[test]
fn garbage_from_fixed_seeds_is_refused_calmly() {
    for seed in 0..2000 {
        garbage_is_refused_calmly(seed);
    }
}

/// A program of `n` lines of every kind (nested loops, jumps).
fn long_program(n: usize) -> String {
    let mut s = Sampler::new(42);
    let mut open = 0;
    let mut text = String::new();
    for i in 0..n {
        let number = (i as u32 + 1) * 5;
        let remaining = n - i;
        // Close the open loops in time.
        let line = if remaining <= open + 1 {
            if open > 0 {
                open -= 1;
                format!("{number} NX")
            } else {
                format!("{number} NT")
            }
        } else {
            generated_line(&mut s, number, 5, &mut open).0
        };
        text.push_str(&line);
        text.push('\n');
    }
    text
}

#[test]
fn a_1000_line_program_parses() {
    let text = long_program(1000);
    let program = Program::parse(&text).unwrap_or_else(|e| panic!("{}", e[0].message(Lang::En)));
    assert_eq!(program.lines.len(), 1000);
    assert_eq!(program.lines[999].number, 5000);
    #[cfg(not(target_arch = "wasm32"))]
    {
        let start = std::time::Instant::now();
        let runs = 10;
        for _ in 0..runs {
            std::hint::black_box(Program::parse(std::hint::black_box(&text)).is_ok());
        }
        let per_parse = start.elapsed() / runs;
        eprintln!("1000-line program: {per_parse:?} per parse");
        assert!(per_parse.as_millis() < 50, "{per_parse:?}");
    }
}

#[cfg(not(target_arch = "wasm32"))]
mod properties {
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 500, ..ProptestConfig::default() })]

        #[test]
        fn generated_programs_read_back(seed in any::<u64>()) {
            super::generated_program_reads_back(seed, 80);
        }

        #[test]
        fn garbage_is_refused_calmly(seed in any::<u64>()) {
            super::garbage_is_refused_calmly(seed);
        }
    }
}
