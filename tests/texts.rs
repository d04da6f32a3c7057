//! The text catalogue: every refusal kind × language × quantity, every status note and every IK
//! readout sentence, checked for a mixed or untranslated text — a German message with an English
//! word, an English one with German, an identifier (`tool_mm`, `override_percent`, a Rust
//! variant name) in either. Runs natively and in headless Chromium.

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

use rm501_teachbox::document::Document;
use rm501_teachbox::kinematics::{FrameInvalid, JointOutOfLimit, NoSolution, Robot};
use rm501_teachbox::program::Program;
use rm501_teachbox::refusal::{
    AtRestOnly, Choice, JointAnglesFor, Lang, Quantity, Refusal, TextFor, limit_sentence,
    no_solution_sentence,
};
use rm501_teachbox::teachbox::{HOME, Status};

/// Every quantity a refusal can name.
fn quantities() -> Vec<Quantity> {
    let all = [
        Quantity::Step,
        Quantity::Override,
        Quantity::ToolLength,
        Quantity::JogDirection,
        Quantity::Joint(3),
        Quantity::JointNumber,
        Quantity::StoredPositions,
        Quantity::PoseCoordinate(0),
        Quantity::PoseCoordinate(3),
        Quantity::PositionNumber,
        Quantity::SpeedLevel,
        Quantity::TableClearance,
        Quantity::TimeScale,
        Quantity::ViewInput,
    ];
    // A new quantity must be added above: this match has no wildcard.
    for q in all {
        match q {
            Quantity::Step
            | Quantity::Override
            | Quantity::ToolLength
            | Quantity::JogDirection
            | Quantity::Joint(_)
            | Quantity::JointNumber
            | Quantity::StoredPositions
            | Quantity::PoseCoordinate(_)
            | Quantity::PositionNumber
            | Quantity::SpeedLevel
            | Quantity::TableClearance
            | Quantity::TimeScale
            | Quantity::ViewInput => {}
        }
    }
    all.to_vec()
}

fn limits() -> [JointOutOfLimit; 2] {
    [
        JointOutOfLimit {
            joint: 2,
            value_deg: 110.0,
            min_deg: -30.0,
            max_deg: 100.0,
        },
        JointOutOfLimit {
            joint: 4,
            value_deg: -92.226,
            min_deg: -90.0,
            max_deg: 90.0,
        },
    ]
}

fn frame_reasons() -> Vec<FrameInvalid> {
    vec![
        FrameInvalid::NotFinite,
        FrameInvalid::NotOrthonormal { deviation: 0.25 },
        FrameInvalid::Degenerate {
            residual_mm: 12.5,
            angle_rad: 0.1,
            position_change_mm: 3.0,
            rotation_change_rad: 0.05,
            position_precision_mm: 1e-3,
            rotation_precision: 1e-6,
        },
    ]
}

/// One of every refusal kind (several of those that name a quantity, a limit or a choice).
fn refusals() -> Vec<Refusal> {
    let mut all = Vec::new();
    for limit in limits() {
        all.push(Refusal::JointOutOfLimit { limit });
        all.push(Refusal::StartOutOfLimit { limit });
        all.push(Refusal::OtherWaistBranchOnly {
            limit,
            other_waist_deg: -176.5,
        });
    }
    for wrist_distance_mm in [393.8566, 40.0] {
        all.push(Refusal::Unreachable {
            wrist_distance_mm,
            min_reach_mm: 60.0,
            max_reach_mm: 380.0,
        });
    }
    for reason in frame_reasons() {
        all.push(Refusal::InvalidFrame { reason });
    }
    for what in quantities() {
        all.push(Refusal::NotFinite { what });
        all.push(Refusal::OutOfRange {
            what,
            value: 120.0,
            min: 1.0,
            max: 100.0,
        });
        all.push(Refusal::NotPositive {
            what,
            value: 0.0,
            max: 100.0,
        });
        all.push(Refusal::NotANumber {
            what,
            given: "\"abc\"".into(),
        });
    }
    all.push(Refusal::ZeroDirection);
    all.push(Refusal::UnknownPosition {
        name: "Ablage".into(),
    });
    all.push(Refusal::InvalidName { name: "   ".into() });
    all.push(Refusal::ReservedName {
        name: "home".into(),
    });
    for what in [
        AtRestOnly::SetToolLength,
        AtRestOnly::Store,
        AtRestOnly::LoadDocument,
        AtRestOnly::RunProgram,
    ] {
        all.push(Refusal::Busy { what });
    }
    for what in [
        Choice::Mode,
        Choice::Language,
        Choice::View,
        Choice::JogKey,
        Choice::Gripper,
        Choice::CorrectionPolicy,
        Choice::Situation,
        Choice::Comparison,
    ] {
        all.push(Refusal::UnknownChoice {
            what,
            given: "\"w\"".into(),
        });
    }
    for what in [JointAnglesFor::Target, JointAnglesFor::Position] {
        all.push(Refusal::NotJointAngles {
            what,
            given: "[1,2]".into(),
        });
    }
    all.push(Refusal::NameNotText { given: "12".into() });
    for what in [TextFor::Program, TextFor::Document] {
        all.push(Refusal::NotText {
            what,
            given: "42".into(),
        });
    }
    all.push(Refusal::NameIsNumber { name: "12".into() });
    all.push(Refusal::NameTaken {
        name: "Ablage".into(),
        number: 4,
    });
    all.push(Refusal::UndefinedPosition { number: 17 });
    let errors = Program::from_lines(&["10 MO 0", "20 XX", "15 NT", "30 RC 2"]).unwrap_err();
    all.push(Refusal::InvalidProgram { errors });
    let robot = Robot::default();
    for text in [
        "{\"format\": 3",
        "{\"format\": \"rm501-teachbox-document\", \"version\": 9}",
        "PD 1,9999,0,0,0,0",
    ] {
        let errors = Document::parse(text, &robot, &HOME).unwrap_err();
        all.push(Refusal::InvalidDocument { errors });
    }
    all.push(Refusal::NoProgram);
    all.push(Refusal::ProgramRunning);
    all.push(Refusal::ProgramNotRunning);
    all.push(Refusal::ProgramNotPaused);
    all.push(Refusal::RunawayProgram { executed: 10_000 });
    all.push(Refusal::NextWithoutRepeat { line: 40 });
    all.push(Refusal::AtLine {
        line: 30,
        refusal: Box::new(Refusal::UndefinedPosition { number: 5 }),
    });
    all.push(Refusal::NothingToUndo);
    all.push(Refusal::NothingToRedo);
    for point in rm501_teachbox::workspace::TablePoint::ALL {
        all.push(Refusal::BelowTable {
            point: *point,
            z_mm: -12.5,
            clearance_mm: 0.0,
        });
    }
    // Every kind is above: this match has no wildcard, so a new kind fails to compile here.
    for refusal in &all {
        match refusal {
            Refusal::JointOutOfLimit { .. }
            | Refusal::StartOutOfLimit { .. }
            | Refusal::Unreachable { .. }
            | Refusal::InvalidFrame { .. }
            | Refusal::OtherWaistBranchOnly { .. }
            | Refusal::NotFinite { .. }
            | Refusal::OutOfRange { .. }
            | Refusal::NotPositive { .. }
            | Refusal::ZeroDirection
            | Refusal::UnknownPosition { .. }
            | Refusal::InvalidName { .. }
            | Refusal::ReservedName { .. }
            | Refusal::Busy { .. }
            | Refusal::UnknownChoice { .. }
            | Refusal::NotANumber { .. }
            | Refusal::NotJointAngles { .. }
            | Refusal::NameNotText { .. }
            | Refusal::NotText { .. }
            | Refusal::NameIsNumber { .. }
            | Refusal::NameTaken { .. }
            | Refusal::UndefinedPosition { .. }
            | Refusal::InvalidProgram { .. }
            | Refusal::InvalidDocument { .. }
            | Refusal::NoProgram
            | Refusal::ProgramRunning
            | Refusal::ProgramNotRunning
            | Refusal::ProgramNotPaused
            | Refusal::RunawayProgram { .. }
            | Refusal::NextWithoutRepeat { .. }
            | Refusal::AtLine { .. }
            | Refusal::NothingToUndo
            | Refusal::NothingToRedo
            | Refusal::BelowTable { .. } => {}
        }
    }
    all
}

fn statuses() -> Vec<Status> {
    let mut all: Vec<Status> = refusals()
        .into_iter()
        .take(3)
        .flat_map(|refusal| {
            [
                Status::Refused {
                    refusal: refusal.clone(),
                },
                Status::HoldEnded { refusal },
            ]
        })
        .collect();
    for limit in limits() {
        all.push(Status::HoldAtLimit {
            limit: JointOutOfLimit {
                value_deg: limit.max_deg,
                ..limit
            },
        });
    }
    all.push(Status::Stopped {
        joints_deg: [0.0, 60.0, -60.0, -60.0, 0.0],
    });
    all.push(Status::Stored {
        number: 2,
        name: None,
        joints_deg: [0.0, 60.0, -60.0, -60.0, 0.0],
    });
    all.push(Status::Stored {
        number: 5,
        name: Some("Greifen".into()),
        joints_deg: [-12.5, 70.0, -80.0, 10.0, 90.0],
    });
    all.push(Status::Overwritten {
        number: 3,
        name: None,
        previous_deg: [1.0, 2.0, -3.0, 4.0, 5.0],
    });
    all.push(Status::Overwritten {
        number: 4,
        name: Some("Ablage".into()),
        previous_deg: [1.0, 2.0, -3.0, 4.0, 5.0],
    });
    all.push(Status::LargeTurn {
        joint: 1,
        turn_deg: -49.2,
        step_mm: 1.0,
    });
    for status in &all {
        match status {
            Status::Refused { .. }
            | Status::Stopped { .. }
            | Status::HoldEnded { .. }
            | Status::HoldAtLimit { .. }
            | Status::Stored { .. }
            | Status::Overwritten { .. }
            | Status::LargeTurn { .. } => {}
        }
    }
    all
}

/// Words that give an English sentence away (lower case, with their spaces).
const ENGLISH: [&str; 25] = [
    "refused",
    "tool",
    "length",
    "speed",
    " the ",
    " would ",
    " must ",
    " is ",
    " not ",
    " of ",
    " and ",
    " got ",
    "given",
    "expected",
    "unknown",
    " only ",
    "while ",
    " at rest",
    "reach",
    " joint",
    "range",
    "stored",
    " be ",
    "hold-to-jog",
    "position named",
];
/// Words and letters that give a German sentence away.
const GERMAN: [&str; 18] = [
    "abgelehnt",
    " der ",
    " die ",
    " das ",
    " ist ",
    " und ",
    " oder ",
    " nicht ",
    " muss ",
    "erwartet",
    "erhalten",
    "ä",
    "ö",
    "ü",
    "ß",
    "„",
    "bereich",
    "stellung",
];

/// An identifier-like token: lower-case words joined by `_` (`tool_mm`), or CamelCase words
/// (`ToolLength`) — both come from code, never from the catalogue.
fn identifiers(text: &str) -> Vec<String> {
    text.split(|c: char| !(c.is_alphanumeric() || c == '_'))
        .filter(|w| {
            let snake = w.contains('_') && w.chars().any(char::is_alphabetic);
            let camel = *w != "NaN"
                && w.chars().next().is_some_and(char::is_uppercase)
                && w.chars().skip(1).any(char::is_uppercase)
                && w.chars().any(char::is_lowercase);
            snake || camel
        })
        .map(str::to_owned)
        .collect()
}

/// The words of `text` from `markers` (case-insensitive), with quoted inputs taken out.
fn found(text: &str, markers: &[&str]) -> Vec<String> {
    let lower = text
        .split('"')
        .enumerate()
        .filter(|(i, _)| i % 2 == 0)
        .map(|(_, part)| part)
        .collect::<String>()
        .to_lowercase();
    markers
        .iter()
        .filter(|m| lower.contains(*m))
        .map(|m| m.to_string())
        .collect()
}

fn check(text: &str, lang: Lang, what: &str, failures: &mut Vec<String>) {
    let (wrong, expected_lead) = match lang {
        Lang::De => (found(text, &ENGLISH), "Abgelehnt: "),
        Lang::En => (found(text, &GERMAN), "Refused: "),
    };
    if !wrong.is_empty() {
        failures.push(format!("{what} [{lang}] mixes languages {wrong:?}: {text}"));
    }
    let ids = identifiers(text);
    if !ids.is_empty() {
        failures.push(format!("{what} [{lang}] shows identifiers {ids:?}: {text}"));
    }
    if what.starts_with("refusal") && !text.starts_with(expected_lead) {
        failures.push(format!(
            "{what} [{lang}] lacks the lead {expected_lead:?}: {text}"
        ));
    }
    if text.contains(" 0.000° above")
        || text.contains(" 0,000° über")
        || text.contains(" 0.000° über")
    {
        failures.push(format!("{what} [{lang}] reports a zero excess: {text}"));
    }
}

#[test]
fn every_refusal_status_and_readout_text_is_in_one_language() {
    let mut failures = Vec::new();
    let mut count = 0;
    for lang in Lang::ALL.iter().copied() {
        for refusal in refusals() {
            check(
                &refusal.message(lang),
                lang,
                &format!("refusal {refusal:?}"),
                &mut failures,
            );
            count += 1;
        }
        for status in statuses() {
            check(
                &status.message(lang),
                lang,
                &format!("status {status:?}"),
                &mut failures,
            );
            count += 1;
        }
        for limit in limits() {
            check(
                &limit_sentence(&limit, lang),
                lang,
                "readout limit",
                &mut failures,
            );
            let reason = NoSolution::JointOutOfLimit(limit);
            check(
                &no_solution_sentence(&reason, lang),
                lang,
                "readout reason",
                &mut failures,
            );
            count += 2;
        }
        let unreachable = NoSolution::Unreachable {
            wrist_distance_mm: 400.0,
            min_reach_mm: 60.0,
            max_reach_mm: 380.0,
        };
        check(
            &no_solution_sentence(&unreachable, lang),
            lang,
            "readout reason",
            &mut failures,
        );
        count += 1;
    }
    assert!(count > 100, "only {count} texts walked");
    assert!(
        failures.is_empty(),
        "{} of {count} texts are mixed or untranslated:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

#[test]
fn the_two_languages_differ_for_every_text() {
    for refusal in refusals() {
        assert_ne!(
            refusal.message(Lang::De),
            refusal.message(Lang::En),
            "{refusal:?} is not translated"
        );
    }
}

/// The checker itself catches what the issue found: identifiers and the other language.
#[test]
fn the_checker_catches_mixed_texts() {
    for (text, lang) in [
        ("Abgelehnt: tool length nur im Stillstand", Lang::De),
        ("Abgelehnt: override_percent = 120", Lang::De),
        ("Refused: die Werkzeuglänge must be > 0", Lang::En),
        ("Refused: the step is ToolLength", Lang::En),
        (
            "Refused: J2 would be at 100.000°, 0.000° above its maximum",
            Lang::En,
        ),
    ] {
        let mut failures = Vec::new();
        check(text, lang, "refusal sample", &mut failures);
        assert!(!failures.is_empty(), "not caught: {text}");
    }
}

#[test]
fn every_refusal_has_a_reason_that_is_its_message_without_the_lead() {
    for refusal in refusals() {
        for (lang, lead) in [(Lang::De, "Abgelehnt: "), (Lang::En, "Refused: ")] {
            let message = refusal.message(lang);
            let reason = refusal.reason(lang);
            assert_eq!(message, format!("{lead}{reason}"), "{refusal:?}");
            assert!(
                !reason.is_empty() && !reason.starts_with(lead),
                "{refusal:?}: {reason}"
            );
        }
    }
}
