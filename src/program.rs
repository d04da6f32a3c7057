//! The Movemaster program language: numbered lines of two-letter commands (`20 MO 1,C`).
//!
//! A program is a list of [`ProgramLine`]s with strictly ascending line numbers 1…9999, each one
//! [`Instruction`]. [`Program::parse`] reads a whole text (one line per text line, blank lines
//! skipped) and checks its structure: ascending numbers, every `RC` closed by an `NX` (loops may
//! nest), every `GT` target a line of the program. [`parse_line`] reads one line for
//! check-as-you-type. Errors are typed ([`LineErrorKind`]) and carry the text row, the program's
//! line number when it was read, and the 1-based column (in characters of the row as given) of
//! the offending token; [`LineError::message`] words them in German and English.
//!
//! Syntax: `<number> <MNEMONIC> [arg{,arg}]`. Mnemonics are case-insensitive; arguments are
//! separated by commas (spaces around them allowed); numbers are plain decimals (`-12.5`, `+3`,
//! `.5`, `5.`; no exponent, NaN or infinity); whole-number arguments are written without a decimal
//! point. Nothing here moves a robot: the runner executes the instructions (see docs/PROGRAMS.md).

use crate::movemaster::{Gripper, MAX_POSITION, MIN_POSITION, MovemasterPose};
use crate::refusal::Lang;
use crate::teachbox::MAX_TOOL_MM;
use serde::Serialize;
use std::collections::HashMap;
use std::fmt;

/// Lowest program line number.
pub const MIN_LINE: u32 = 1;
/// Highest program line number.
pub const MAX_LINE: u32 = 9999;
/// Most repetitions of an `RC` loop.
pub const MAX_REPEAT: u32 = 32767;
/// Longest `TI` wait, in tenths of a second.
pub const MAX_TIMER_TENTHS: u32 = 32767;
/// Highest `SP` speed level (0…9).
pub const MAX_SPEED: u8 = 9;
/// Largest |x|, |y|, |z| of `MP`/`PD` and |dx|, |dy|, |dz| of `DW`, mm: far beyond any reach, it
/// only keeps absurd numbers out (reachability is the runner's check).
pub const MAX_COORDINATE_MM: f64 = 5000.0;
/// Largest |p|, |r| of `MP`/`PD` and |d1…d5| of `MJ`, degrees (one turn; the joint ranges are
/// the runner's check).
pub const MAX_ANGLE_DEG: f64 = 360.0;
/// Most errors [`Program::parse`] returns.
pub const MAX_LINE_ERRORS: usize = 20;
/// Longest quoted input in a message, characters (longer ones end in "…").
pub const MAX_FOUND_CHARS: usize = 20;

/// One command of a program line.
#[derive(Debug, Clone, PartialEq)]
pub enum Instruction {
    /// `NT`: go home (nest).
    Nest,
    /// `MO n[,O|C]`: move to position `n`, then open or close the gripper if given.
    MoveTo {
        position: u16,
        gripper: Option<Gripper>,
    },
    /// `MJ d1,d2,d3,d4,d5`: turn the joints by these degrees (relative).
    MoveJoints { deg: [f64; 5] },
    /// `DW dx,dy,dz`: move the TCP by these millimetres along the base axes, orientation kept
    /// (the XYZ jog's Δ-corrected computation).
    Draw { mm: [f64; 3] },
    /// `MP x,y,z,p,r`: move to a pose in Movemaster coordinates.
    MovePose { pose: MovemasterPose },
    /// `PD n,x,y,z,p,r`: define position `n` from Movemaster coordinates.
    DefinePosition { position: u16, pose: MovemasterPose },
    /// `HE n`: store the present joints as position `n`.
    Here { position: u16 },
    /// `PC n`: clear position `n`.
    ClearPosition { position: u16 },
    /// `SP 0…9`: the speed level of the following moves.
    Speed { level: u8 },
    /// `TI n`: wait n × 0.1 s.
    Timer { tenths: u32 },
    /// `GO`: open the gripper.
    GripperOpen,
    /// `GC`: close the gripper.
    GripperClose,
    /// `TL mm`: the tool length (0 < mm ≤ [`MAX_TOOL_MM`]).
    ToolLength { mm: f64 },
    /// `RC n` (1…[`MAX_REPEAT`]): the lines up to the matching `NX` run n times in all.
    Repeat { count: u32 },
    /// `NX`: the end of an `RC` loop.
    Next,
    /// `GT line`: continue at that line.
    GoToLine { line: u32 },
    /// `ED`: end the program.
    End,
    /// `WH`: report where the arm is (x, y, z, p, r).
    Where,
}

/// Every mnemonic, in the order the messages list them.
pub const MNEMONICS: [&str; 18] = [
    "NT", "MO", "MJ", "DW", "MP", "PD", "HE", "PC", "SP", "TI", "GO", "GC", "TL", "RC", "NX", "GT",
    "ED", "WH",
];

impl Instruction {
    /// The two-letter command (`"MO"` …), upper case.
    pub fn mnemonic(&self) -> &'static str {
        match self {
            Self::Nest => "NT",
            Self::MoveTo { .. } => "MO",
            Self::MoveJoints { .. } => "MJ",
            Self::Draw { .. } => "DW",
            Self::MovePose { .. } => "MP",
            Self::DefinePosition { .. } => "PD",
            Self::Here { .. } => "HE",
            Self::ClearPosition { .. } => "PC",
            Self::Speed { .. } => "SP",
            Self::Timer { .. } => "TI",
            Self::GripperOpen => "GO",
            Self::GripperClose => "GC",
            Self::ToolLength { .. } => "TL",
            Self::Repeat { .. } => "RC",
            Self::Next => "NX",
            Self::GoToLine { .. } => "GT",
            Self::End => "ED",
            Self::Where => "WH",
        }
    }
}

/// One program line: its number, its instruction and its text as written.
#[derive(Debug, Clone, PartialEq)]
pub struct ProgramLine {
    pub number: u32,
    pub instruction: Instruction,
    /// The line as written, trimmed (`"20 MO 1"`).
    pub text: String,
}

impl ProgramLine {
    /// The text after the line number, trimmed (`"MO 1"`).
    pub fn command_text(&self) -> &str {
        let text = self.text.trim_start();
        let rest = text.trim_start_matches(|c: char| c.is_ascii_digit());
        rest.trim()
    }
}

/// A program: lines with strictly ascending numbers, loops closed, jump targets present.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Program {
    pub lines: Vec<ProgramLine>,
}

impl Program {
    /// Reads a program, one line per text line; blank lines are skipped (they keep their row).
    ///
    /// # Errors
    /// Every line error and structure error, in row order (at most [`MAX_LINE_ERRORS`]; at most
    /// one per row).
    pub fn parse(text: &str) -> Result<Program, Vec<LineError>> {
        parse_rows(text.lines().enumerate(), MAX_LINE_ERRORS)
    }

    /// Reads a program from lines, each one row (blank ones skipped).
    ///
    /// # Errors
    /// As [`Program::parse`].
    pub fn from_lines<S: AsRef<str>>(lines: &[S]) -> Result<Program, Vec<LineError>> {
        parse_rows(lines.iter().map(AsRef::as_ref).enumerate(), MAX_LINE_ERRORS)
    }

    /// The index of the line numbered `number`.
    pub fn index_of(&self, number: u32) -> Option<usize> {
        self.lines.binary_search_by_key(&number, |l| l.number).ok()
    }

    /// The lines' text, in order.
    pub fn texts(&self) -> Vec<String> {
        self.lines.iter().map(|l| l.text.clone()).collect()
    }

    /// The index of the `NX` that closes the `RC` at `repeat_index` (`None` if that is no `RC`).
    pub fn matching_next(&self, repeat_index: usize) -> Option<usize> {
        if !matches!(
            self.lines.get(repeat_index)?.instruction,
            Instruction::Repeat { .. }
        ) {
            return None;
        }
        let mut depth = 0usize;
        for (i, line) in self.lines.iter().enumerate().skip(repeat_index + 1) {
            match line.instruction {
                Instruction::Repeat { .. } => depth += 1,
                Instruction::Next if depth == 0 => return Some(i),
                Instruction::Next => depth -= 1,
                _ => {}
            }
        }
        None
    }

    /// The index of the `RC` that the `NX` at `next_index` closes (`None` if that is no `NX`).
    pub fn matching_repeat(&self, next_index: usize) -> Option<usize> {
        if !matches!(self.lines.get(next_index)?.instruction, Instruction::Next) {
            return None;
        }
        let mut depth = 0usize;
        for i in (0..next_index).rev() {
            match self.lines[i].instruction {
                Instruction::Next => depth += 1,
                Instruction::Repeat { .. } if depth == 0 => return Some(i),
                Instruction::Repeat { .. } => depth -= 1,
                _ => {}
            }
        }
        None
    }
}

/// Reads one program line (row 0), for check-as-you-type; no structure checks.
///
/// # Errors
/// The first error of the line.
pub fn parse_line(text: &str) -> Result<ProgramLine, LineError> {
    let outcome = parse_row(0, text);
    outcome.result.map(|parsed| parsed.line)
}

/// What an argument is, for messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Argument {
    /// The line's own number.
    LineNumber,
    /// A position number 1…629.
    Position,
    /// The gripper flag of `MO` (O or C).
    Gripper,
    X,
    Y,
    Z,
    P,
    R,
    D1,
    D2,
    D3,
    D4,
    D5,
    Dx,
    Dy,
    Dz,
    /// The `SP` level.
    SpeedLevel,
    /// The `TI` time in tenths of a second.
    Tenths,
    /// The `TL` length, mm.
    ToolLength,
    /// The `RC` count.
    RepeatCount,
    /// The `GT` target line.
    TargetLine,
}

/// Why a line (or the program's structure) is wrong.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum LineErrorKind {
    /// The line does not start with a number.
    MissingLineNumber { found: String },
    /// The line number is outside 1…9999.
    LineNumberOutOfRange { found: String },
    /// The line number was used before, in row `earlier_row` (0-based).
    DuplicateLineNumber { number: u32, earlier_row: usize },
    /// The line number is lower than the one before it.
    NotAscending { number: u32, previous: u32 },
    /// Nothing after the line number.
    EmptyCommand,
    /// No such command.
    UnknownCommand { found: String },
    /// An argument that is no plain decimal number.
    ExpectedNumber { what: Argument, found: String },
    /// A whole-number argument written with a decimal point.
    NotAnInteger { what: Argument, found: String },
    /// A number outside `min … max` (`min` itself excluded when `min_exclusive`).
    OutOfRange {
        what: Argument,
        min: f64,
        max: f64,
        min_exclusive: bool,
        found: String,
    },
    /// Fewer arguments than `command` takes (`min … max` of them).
    TooFewArguments {
        command: &'static str,
        min: usize,
        max: usize,
        found: usize,
    },
    /// More arguments than `command` takes.
    TooManyArguments {
        command: &'static str,
        min: usize,
        max: usize,
        found: usize,
    },
    /// `MO n,X` with X neither O nor C.
    BadGripperFlag { found: String },
    /// Characters after an argument (or the line number) that belong to none.
    TrailingCharacters { after: Argument, found: String },
    /// `NX` with no open `RC` before it.
    NextWithoutRepeat,
    /// `RC` whose loop no `NX` closes.
    RepeatWithoutNext,
    /// `GT` to a line the program does not have.
    MissingTarget { target: u32 },
}

/// A line error: where (row, line number, column) and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LineError {
    /// 0-based row in the input.
    pub row: usize,
    /// The program's own line number, if it was read.
    pub line: Option<u32>,
    /// 1-based column, in characters of the row as given.
    pub column: usize,
    pub kind: LineErrorKind,
}

impl fmt::Display for LineError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message(Lang::En))
    }
}

impl std::error::Error for LineError {}

// ---------------------------------------------------------------------------------------------
// Reading

/// A value an argument can take.
#[derive(Debug, Clone, Copy)]
enum Spec {
    /// A whole number in `min ..= max`.
    Int { what: Argument, min: u32, max: u32 },
    /// A decimal in `min ..= max` (`min` excluded when `exclusive`).
    Real {
        what: Argument,
        min: f64,
        max: f64,
        exclusive: bool,
    },
    /// O or C.
    Flag,
}

#[derive(Debug, Clone, Copy)]
enum Value {
    Int(u32),
    Real(f64),
    Flag(Gripper),
}

const fn int(what: Argument, min: u32, max: u32) -> Spec {
    Spec::Int { what, min, max }
}

const fn real(what: Argument, bound: f64) -> Spec {
    Spec::Real {
        what,
        min: -bound,
        max: bound,
        exclusive: false,
    }
}

const POSITION: Spec = int(Argument::Position, MIN_POSITION as u32, MAX_POSITION as u32);
const MM: f64 = MAX_COORDINATE_MM;
const DEG: f64 = MAX_ANGLE_DEG;
const POSE: [Spec; 5] = [
    real(Argument::X, MM),
    real(Argument::Y, MM),
    real(Argument::Z, MM),
    real(Argument::P, DEG),
    real(Argument::R, DEG),
];

/// The arguments of a command: `specs`, of which the first `required` must be given.
struct Signature {
    specs: &'static [Spec],
    required: usize,
}

fn signature(mnemonic: &str) -> Option<Signature> {
    const NONE: &[Spec] = &[];
    const MO: &[Spec] = &[POSITION, Spec::Flag];
    const MJ: &[Spec] = &[
        real(Argument::D1, DEG),
        real(Argument::D2, DEG),
        real(Argument::D3, DEG),
        real(Argument::D4, DEG),
        real(Argument::D5, DEG),
    ];
    const DW: &[Spec] = &[
        real(Argument::Dx, MM),
        real(Argument::Dy, MM),
        real(Argument::Dz, MM),
    ];
    const PD: &[Spec] = &[POSITION, POSE[0], POSE[1], POSE[2], POSE[3], POSE[4]];
    const ONE_POSITION: &[Spec] = &[POSITION];
    const SP: &[Spec] = &[int(Argument::SpeedLevel, 0, MAX_SPEED as u32)];
    const TI: &[Spec] = &[int(Argument::Tenths, 0, MAX_TIMER_TENTHS)];
    const TL: &[Spec] = &[Spec::Real {
        what: Argument::ToolLength,
        min: 0.0,
        max: MAX_TOOL_MM,
        exclusive: true,
    }];
    const RC: &[Spec] = &[int(Argument::RepeatCount, 1, MAX_REPEAT)];
    const GT: &[Spec] = &[int(Argument::TargetLine, MIN_LINE, MAX_LINE)];
    let (specs, required): (&'static [Spec], usize) = match mnemonic {
        "NT" | "GO" | "GC" | "NX" | "ED" | "WH" => (NONE, 0),
        "MO" => (MO, 1),
        "MJ" => (MJ, 5),
        "DW" => (DW, 3),
        "MP" => (&POSE, 5),
        "PD" => (PD, 6),
        "HE" | "PC" => (ONE_POSITION, 1),
        "SP" => (SP, 1),
        "TI" => (TI, 1),
        "TL" => (TL, 1),
        "RC" => (RC, 1),
        "GT" => (GT, 1),
        _ => return None,
    };
    Some(Signature { specs, required })
}

fn instruction(mnemonic: &str, values: &[Value]) -> Instruction {
    let int = |i: usize| match values.get(i) {
        Some(Value::Int(v)) => *v,
        _ => 0,
    };
    let real = |i: usize| match values.get(i) {
        Some(Value::Real(v)) => *v,
        _ => 0.0,
    };
    let pose = |from: usize| {
        MovemasterPose::from_array([
            real(from),
            real(from + 1),
            real(from + 2),
            real(from + 3),
            real(from + 4),
        ])
    };
    // The ranges of `signature` make these conversions lossless.
    let position = |i: usize| u16::try_from(int(i)).unwrap_or(MAX_POSITION);
    match mnemonic {
        "NT" => Instruction::Nest,
        "MO" => Instruction::MoveTo {
            position: position(0),
            gripper: match values.get(1) {
                Some(Value::Flag(g)) => Some(*g),
                _ => None,
            },
        },
        "MJ" => Instruction::MoveJoints {
            deg: [real(0), real(1), real(2), real(3), real(4)],
        },
        "DW" => Instruction::Draw {
            mm: [real(0), real(1), real(2)],
        },
        "MP" => Instruction::MovePose { pose: pose(0) },
        "PD" => Instruction::DefinePosition {
            position: position(0),
            pose: pose(1),
        },
        "HE" => Instruction::Here {
            position: position(0),
        },
        "PC" => Instruction::ClearPosition {
            position: position(0),
        },
        "SP" => Instruction::Speed {
            level: u8::try_from(int(0)).unwrap_or(MAX_SPEED),
        },
        "TI" => Instruction::Timer { tenths: int(0) },
        "GO" => Instruction::GripperOpen,
        "GC" => Instruction::GripperClose,
        "TL" => Instruction::ToolLength { mm: real(0) },
        "RC" => Instruction::Repeat { count: int(0) },
        "NX" => Instruction::Next,
        "GT" => Instruction::GoToLine { line: int(0) },
        "ED" => Instruction::End,
        _ => Instruction::Where,
    }
}

/// `text`, cut to [`MAX_FOUND_CHARS`] characters for a message.
pub(crate) fn clip(text: &str) -> String {
    if text.chars().count() > MAX_FOUND_CHARS {
        let mut cut: String = text.chars().take(MAX_FOUND_CHARS).collect();
        cut.push('…');
        cut
    } else {
        text.to_string()
    }
}

/// A plain decimal: `[+-]` then digits with at most one `.`, at least one digit.
fn is_decimal(text: &str) -> bool {
    let body = text.strip_prefix(['+', '-']).unwrap_or(text);
    let mut digits = 0;
    let mut points = 0;
    for c in body.chars() {
        match c {
            '0'..='9' => digits += 1,
            '.' => points += 1,
            _ => return false,
        }
    }
    digits > 0 && points <= 1
}

/// A token of a row: its characters `start..end` (0-based char indices).
#[derive(Debug, Clone, Copy)]
struct Span {
    start: usize,
    end: usize,
}

impl Span {
    fn text(self, chars: &[char]) -> String {
        chars[self.start..self.end].iter().collect()
    }

    fn column(self) -> usize {
        self.start + 1
    }
}

/// A command read from characters: its instruction and the columns of its parts.
struct Command {
    instruction: Instruction,
    mnemonic_column: usize,
    argument_columns: Vec<usize>,
}

/// A column and what is wrong there.
type Fault = (usize, LineErrorKind);

fn skip_space(chars: &[char], mut at: usize) -> usize {
    while at < chars.len() && chars[at].is_whitespace() {
        at += 1;
    }
    at
}

/// Reads `MNEMONIC [args]` from `chars[at..]` (`at` on the mnemonic's first character).
fn parse_command(chars: &[char], at: usize) -> Result<Command, Fault> {
    let end_column = chars.len() + 1;
    if at >= chars.len() {
        return Err((end_column, LineErrorKind::EmptyCommand));
    }
    let mut end = at;
    while end < chars.len() && !chars[end].is_whitespace() && chars[end] != ',' {
        end += 1;
    }
    let word = Span { start: at, end };
    let written = word.text(chars);
    let upper = written.to_ascii_uppercase();
    let Some((mnemonic, sig)) = MNEMONICS
        .iter()
        .find(|m| **m == upper)
        .and_then(|m| signature(m).map(|s| (*m, s)))
    else {
        return Err((
            word.column(),
            LineErrorKind::UnknownCommand {
                found: clip(&written),
            },
        ));
    };
    let pieces = split_arguments(chars, end);
    let (min, max) = (sig.required, sig.specs.len());
    if pieces.len() > max {
        return Err((
            pieces[max].column(),
            LineErrorKind::TooManyArguments {
                command: mnemonic,
                min,
                max,
                found: pieces.len(),
            },
        ));
    }
    let mut values = Vec::with_capacity(pieces.len());
    let mut columns = Vec::with_capacity(pieces.len());
    for (piece, spec) in pieces.iter().zip(sig.specs) {
        values.push(parse_argument(chars, *piece, *spec)?);
        columns.push(piece.column());
    }
    if pieces.len() < min {
        return Err((
            end_column,
            LineErrorKind::TooFewArguments {
                command: mnemonic,
                min,
                max,
                found: pieces.len(),
            },
        ));
    }
    Ok(Command {
        instruction: instruction(mnemonic, &values),
        mnemonic_column: word.column(),
        argument_columns: columns,
    })
}

/// The comma-separated pieces after the mnemonic, each trimmed (an empty piece is an empty span
/// where it would start).
fn split_arguments(chars: &[char], from: usize) -> Vec<Span> {
    let start = skip_space(chars, from);
    if start >= chars.len() {
        return Vec::new();
    }
    let mut pieces = Vec::new();
    let mut piece_start = start;
    let mut i = start;
    loop {
        if i == chars.len() || chars[i] == ',' {
            let s = skip_space(chars, piece_start).min(i);
            let mut e = i;
            while e > s && chars[e - 1].is_whitespace() {
                e -= 1;
            }
            pieces.push(Span { start: s, end: e });
            if i == chars.len() {
                return pieces;
            }
            piece_start = i + 1;
        }
        i += 1;
    }
}

fn parse_argument(chars: &[char], piece: Span, spec: Spec) -> Result<Value, Fault> {
    // The value is the piece's first word; more words belong to no argument.
    let mut word_end = piece.start;
    while word_end < piece.end && !chars[word_end].is_whitespace() {
        word_end += 1;
    }
    let word = Span {
        start: piece.start,
        end: word_end,
    };
    let text = word.text(chars);
    let what = match spec {
        Spec::Int { what, .. } | Spec::Real { what, .. } => what,
        Spec::Flag => Argument::Gripper,
    };
    let value = match spec {
        Spec::Flag => match text.to_ascii_uppercase().as_str() {
            "O" => Value::Flag(Gripper::Open),
            "C" => Value::Flag(Gripper::Closed),
            _ => {
                return Err((
                    word.column(),
                    LineErrorKind::BadGripperFlag { found: clip(&text) },
                ));
            }
        },
        Spec::Int { what, min, max } => {
            let number = read_number(&text, what, word)?;
            if text.contains('.') {
                return Err((
                    word.column(),
                    LineErrorKind::NotAnInteger {
                        what,
                        found: clip(&text),
                    },
                ));
            }
            if !(number >= f64::from(min) && number <= f64::from(max)) {
                return Err((
                    word.column(),
                    LineErrorKind::OutOfRange {
                        what,
                        min: f64::from(min),
                        max: f64::from(max),
                        min_exclusive: false,
                        found: clip(&text),
                    },
                ));
            }
            Value::Int(number as u32)
        }
        Spec::Real {
            what,
            min,
            max,
            exclusive,
        } => {
            let number = read_number(&text, what, word)?;
            let above_min = if exclusive {
                number > min
            } else {
                number >= min
            };
            if !(above_min && number <= max) {
                return Err((
                    word.column(),
                    LineErrorKind::OutOfRange {
                        what,
                        min,
                        max,
                        min_exclusive: exclusive,
                        found: clip(&text),
                    },
                ));
            }
            // "-0" is 0.
            Value::Real(number + 0.0)
        }
    };
    if word_end < piece.end {
        let rest = Span {
            start: skip_space(chars, word_end),
            end: piece.end,
        };
        return Err((
            rest.column(),
            LineErrorKind::TrailingCharacters {
                after: what,
                found: clip(&rest.text(chars)),
            },
        ));
    }
    Ok(value)
}

fn read_number(text: &str, what: Argument, word: Span) -> Result<f64, Fault> {
    let expected = || {
        (
            word.column(),
            LineErrorKind::ExpectedNumber {
                what,
                found: clip(text),
            },
        )
    };
    if !is_decimal(text) {
        return Err(expected());
    }
    // A plain decimal always parses; hundreds of digits parse to ∞, which no range admits.
    text.parse::<f64>().map_err(|_| expected())
}

/// One row read: the line number if it was read (with its column), and the line or its error.
struct RowOutcome {
    number: Option<(u32, usize)>,
    result: Result<Parsed, LineError>,
}

struct Parsed {
    line: ProgramLine,
    command: Command,
}

fn parse_row(row: usize, text: &str) -> RowOutcome {
    let chars: Vec<char> = text.chars().collect();
    let fail = |line: Option<u32>, (column, kind): Fault| LineError {
        row,
        line,
        column,
        kind,
    };
    let start = skip_space(&chars, 0);
    let mut end = start;
    while end < chars.len() && !chars[end].is_whitespace() {
        end += 1;
    }
    let token = Span { start, end };
    let mut digits_end = start;
    while digits_end < end && chars[digits_end].is_ascii_digit() {
        digits_end += 1;
    }
    if digits_end == start {
        let found = clip(&token.text(&chars));
        return RowOutcome {
            number: None,
            result: Err(fail(
                None,
                (token.column(), LineErrorKind::MissingLineNumber { found }),
            )),
        };
    }
    let digits = Span {
        start,
        end: digits_end,
    };
    let number = digits
        .text(&chars)
        .parse::<u32>()
        .ok()
        .filter(|n| (MIN_LINE..=MAX_LINE).contains(n));
    let Some(number) = number else {
        let found = clip(&digits.text(&chars));
        return RowOutcome {
            number: None,
            result: Err(fail(
                None,
                (
                    token.column(),
                    LineErrorKind::LineNumberOutOfRange { found },
                ),
            )),
        };
    };
    let read = Some((number, token.column()));
    if digits_end < end {
        let rest = Span {
            start: digits_end,
            end,
        };
        return RowOutcome {
            number: read,
            result: Err(fail(
                Some(number),
                (
                    rest.column(),
                    LineErrorKind::TrailingCharacters {
                        after: Argument::LineNumber,
                        found: clip(&rest.text(&chars)),
                    },
                ),
            )),
        };
    }
    let result = parse_command(&chars, skip_space(&chars, end))
        .map(|command| Parsed {
            line: ProgramLine {
                number,
                instruction: command.instruction.clone(),
                text: text.trim().to_string(),
            },
            command,
        })
        .map_err(|fault| fail(Some(number), fault));
    RowOutcome {
        number: read,
        result,
    }
}

/// Reads an unnumbered command (a listing's `TL` and `PD` lines); the error has no line number.
pub(crate) fn parse_unnumbered(row: usize, text: &str) -> Result<Instruction, LineError> {
    let chars: Vec<char> = text.chars().collect();
    parse_command(&chars, skip_space(&chars, 0))
        .map(|c| c.instruction)
        .map_err(|(column, kind)| LineError {
            row,
            line: None,
            column,
            kind,
        })
}

/// Reads rows (row index, text) into a program, checking its structure; at most `max_errors`
/// errors, in row order.
pub(crate) fn parse_rows<'a>(
    rows: impl Iterator<Item = (usize, &'a str)>,
    max_errors: usize,
) -> Result<Program, Vec<LineError>> {
    let mut errors: Vec<LineError> = Vec::new();
    let mut parsed: Vec<(usize, Parsed)> = Vec::new();
    // Every number read, also of lines with errors (a GT to a mistyped line is not a second error).
    let mut first_row_of: HashMap<u32, usize> = HashMap::new();
    let mut previous: Option<u32> = None;
    for (row, text) in rows {
        if text.trim().is_empty() {
            continue;
        }
        let outcome = parse_row(row, text);
        let mut order_error = None;
        if let Some((number, column)) = outcome.number {
            let kind = if let Some(&earlier_row) = first_row_of.get(&number) {
                Some(LineErrorKind::DuplicateLineNumber {
                    number,
                    earlier_row,
                })
            } else {
                previous
                    .filter(|p| number <= *p)
                    .map(|previous| LineErrorKind::NotAscending { number, previous })
            };
            order_error = kind.map(|kind| LineError {
                row,
                line: Some(number),
                column,
                kind,
            });
            first_row_of.entry(number).or_insert(row);
            previous = Some(number);
        }
        match (outcome.result, order_error) {
            (Err(e), _) => errors.push(e),
            (Ok(_), Some(e)) => errors.push(e),
            (Ok(p), None) => parsed.push((row, p)),
        }
    }
    // Loops and jumps, over the lines that were read.
    let mut open: Vec<(usize, &Parsed)> = Vec::new();
    for (row, p) in &parsed {
        let at = |column: usize, kind| LineError {
            row: *row,
            line: Some(p.line.number),
            column,
            kind,
        };
        match p.line.instruction {
            Instruction::Repeat { .. } => open.push((*row, p)),
            Instruction::Next => {
                let closed = open.pop();
                if closed.is_none() {
                    errors.push(at(
                        p.command.mnemonic_column,
                        LineErrorKind::NextWithoutRepeat,
                    ));
                }
            }
            Instruction::GoToLine { line } if !first_row_of.contains_key(&line) => {
                let column = p
                    .command
                    .argument_columns
                    .first()
                    .copied()
                    .unwrap_or(p.command.mnemonic_column);
                errors.push(at(column, LineErrorKind::MissingTarget { target: line }));
            }
            _ => {}
        }
    }
    for (row, p) in open {
        errors.push(LineError {
            row,
            line: Some(p.line.number),
            column: p.command.mnemonic_column,
            kind: LineErrorKind::RepeatWithoutNext,
        });
    }
    if errors.is_empty() {
        return Ok(Program {
            lines: parsed.into_iter().map(|(_, p)| p.line).collect(),
        });
    }
    crate::sorting::sort_by_key_stable(&mut errors, |e| e.row as u64);
    errors.truncate(max_errors);
    Err(errors)
}

// ---------------------------------------------------------------------------------------------
// Texts (German and English), kept together so that they can move into the catalogue.

/// How an argument is named in a sentence.
#[derive(Clone, Copy)]
enum Form {
    /// "a position number" / "eine Positionsnummer".
    Indefinite,
    /// "the position number" / "die Positionsnummer".
    Definite,
    /// "the position number" / "der Positionsnummer" (after "nach").
    Dative,
}

fn argument_name(what: Argument, lang: Lang, form: Form) -> String {
    let coordinate = |name: &str, unit: &str| format!("{name} ({unit})");
    let noun = |en: &str, de: &str| -> String {
        match (lang, form) {
            (Lang::En, Form::Indefinite) => format!("a {en}"),
            (Lang::En, _) => format!("the {en}"),
            (Lang::De, Form::Indefinite) => format!("eine {de}"),
            (Lang::De, Form::Definite) => format!("die {de}"),
            (Lang::De, Form::Dative) => format!("der {de}"),
        }
    };
    match what {
        Argument::LineNumber => noun("line number", "Zeilennummer"),
        Argument::Position => noun("position number", "Positionsnummer"),
        Argument::Gripper => match lang {
            Lang::En => "the gripper flag (O or C)".into(),
            Lang::De => match form {
                Form::Dative => "dem Greiferzeichen (O oder C)".into(),
                _ => "das Greiferzeichen (O oder C)".into(),
            },
        },
        Argument::X => coordinate("x", "mm"),
        Argument::Y => coordinate("y", "mm"),
        Argument::Z => coordinate("z", "mm"),
        Argument::P => coordinate("p", "°"),
        Argument::R => coordinate("r", "°"),
        Argument::D1 => coordinate("d1", "°"),
        Argument::D2 => coordinate("d2", "°"),
        Argument::D3 => coordinate("d3", "°"),
        Argument::D4 => coordinate("d4", "°"),
        Argument::D5 => coordinate("d5", "°"),
        Argument::Dx => coordinate("dx", "mm"),
        Argument::Dy => coordinate("dy", "mm"),
        Argument::Dz => coordinate("dz", "mm"),
        Argument::SpeedLevel => noun("speed level", "Geschwindigkeitsstufe"),
        Argument::Tenths => noun("time in tenths of a second", "Zeit in Zehntelsekunden"),
        Argument::ToolLength => noun("tool length (mm)", "Werkzeuglänge (mm)"),
        Argument::RepeatCount => noun("repeat count", "Wiederholungszahl"),
        Argument::TargetLine => noun("target line number", "Zielzeilennummer"),
    }
}

/// How a command is written, for messages.
fn usage(command: &str) -> &'static str {
    match command {
        "MO" => "MO n[,O|C]",
        "MJ" => "MJ d1,d2,d3,d4,d5",
        "DW" => "DW dx,dy,dz",
        "MP" => "MP x,y,z,p,r",
        "PD" => "PD n,x,y,z,p,r",
        "HE" => "HE n",
        "PC" => "PC n",
        "SP" => "SP 0…9",
        "TI" => "TI n",
        "TL" => "TL mm",
        "RC" => "RC n",
        "GT" => "GT line",
        "NT" => "NT",
        "GO" => "GO",
        "GC" => "GC",
        "NX" => "NX",
        "ED" => "ED",
        _ => "WH",
    }
}

fn argument_count(min: usize, max: usize, lang: Lang) -> String {
    match (lang, min, max) {
        (Lang::En, 0, 0) => "no arguments".into(),
        (Lang::De, 0, 0) => "keine Argumente".into(),
        (Lang::En, 1, 1) => "1 argument".into(),
        (Lang::De, 1, 1) => "1 Argument".into(),
        (Lang::En, a, b) if a == b => format!("{a} arguments"),
        (Lang::De, a, b) if a == b => format!("{a} Argumente"),
        (Lang::En, a, b) => format!("{a} or {b} arguments"),
        (Lang::De, a, b) => format!("{a} oder {b} Argumente"),
    }
}

/// A found text in quotes, or "nothing".
fn quoted(found: &str, lang: Lang) -> String {
    match (lang, found.is_empty()) {
        (Lang::En, true) => "nothing".into(),
        (Lang::De, true) => "nichts".into(),
        (Lang::En, false) => format!("“{found}”"),
        (Lang::De, false) => format!("„{found}“"),
    }
}

impl LineError {
    /// The message: where (line or row, column), what was expected and what was found.
    pub fn message(&self, lang: Lang) -> String {
        let place = match (lang, self.line) {
            (Lang::En, Some(line)) => format!("line {line}, column {}", self.column),
            (Lang::De, Some(line)) => format!("Zeile {line}, Spalte {}", self.column),
            (Lang::En, None) => format!("row {}, column {}", self.row + 1, self.column),
            (Lang::De, None) => format!("Textzeile {}, Spalte {}", self.row + 1, self.column),
        };
        format!("{place}: {}", self.kind.sentence(lang))
    }
}

impl LineErrorKind {
    /// What is wrong, without the place.
    pub fn sentence(&self, lang: Lang) -> String {
        let de = lang == Lang::De;
        let name = |what: Argument, form| argument_name(what, lang, form);
        let q = |found: &str| quoted(found, lang);
        match self {
            Self::MissingLineNumber { found } => {
                if de {
                    format!(
                        "erwartet: eine Zeilennummer {MIN_LINE}…{MAX_LINE} am Zeilenanfang (z. B. „10 NT“), gefunden {}",
                        q(found)
                    )
                } else {
                    format!(
                        "expected a line number {MIN_LINE}…{MAX_LINE} at the start of the line (e.g. “10 NT”), found {}",
                        q(found)
                    )
                }
            }
            Self::LineNumberOutOfRange { found } => {
                if de {
                    format!(
                        "erwartet: eine Zeilennummer {MIN_LINE}…{MAX_LINE}, gefunden {}",
                        q(found)
                    )
                } else {
                    format!(
                        "expected a line number {MIN_LINE}…{MAX_LINE}, found {}",
                        q(found)
                    )
                }
            }
            Self::DuplicateLineNumber {
                number,
                earlier_row,
            } => {
                let earlier = earlier_row + 1;
                if de {
                    format!(
                        "die Zeilennummer {number} kommt zweimal vor (zuerst in Textzeile {earlier})"
                    )
                } else {
                    format!("line number {number} is used twice (first in row {earlier})")
                }
            }
            Self::NotAscending { number, previous } => {
                if de {
                    format!("die Zeilennummern müssen aufsteigen: {number} folgt auf {previous}")
                } else {
                    format!("line numbers must ascend: {number} follows {previous}")
                }
            }
            Self::EmptyCommand => {
                if de {
                    "nach der Zeilennummer fehlt der Befehl (z. B. „MO 1“)".into()
                } else {
                    "a command must follow the line number (e.g. “MO 1”)".into()
                }
            }
            Self::UnknownCommand { found } => {
                let known = MNEMONICS.join(", ");
                if de {
                    format!("unbekannter Befehl {} (bekannt: {known})", q(found))
                } else {
                    format!("unknown command {} (known: {known})", q(found))
                }
            }
            Self::ExpectedNumber { what, found } => {
                if de {
                    format!(
                        "erwartet: eine Zahl für {}, gefunden {}",
                        name(*what, Form::Definite),
                        q(found)
                    )
                } else {
                    format!(
                        "expected a number for {}, found {}",
                        name(*what, Form::Definite),
                        q(found)
                    )
                }
            }
            Self::NotAnInteger { what, found } => {
                if de {
                    format!(
                        "erwartet: eine ganze Zahl (ohne Dezimalpunkt) für {}, gefunden {}",
                        name(*what, Form::Definite),
                        q(found)
                    )
                } else {
                    format!(
                        "expected a whole number (no decimal point) for {}, found {}",
                        name(*what, Form::Definite),
                        q(found)
                    )
                }
            }
            Self::OutOfRange {
                what,
                min,
                max,
                min_exclusive,
                found,
            } => {
                let range = match (lang, min_exclusive) {
                    (Lang::En, true) => format!("greater than {min} and at most {max}"),
                    (Lang::De, true) => format!("größer als {min} und höchstens {max}"),
                    (_, false) => format!("{min}…{max}"),
                };
                if de {
                    format!(
                        "erwartet: {} {range}, gefunden {}",
                        name(*what, Form::Indefinite),
                        q(found)
                    )
                } else {
                    format!(
                        "expected {} {range}, found {}",
                        name(*what, Form::Indefinite),
                        q(found)
                    )
                }
            }
            Self::TooFewArguments {
                command,
                min,
                max,
                found,
            } => {
                let count = argument_count(*min, *max, lang);
                let usage = usage(command);
                if de {
                    format!(
                        "zu wenige Argumente: {command} braucht {count} ({usage}), gefunden {found}"
                    )
                } else {
                    format!("too few arguments: {command} takes {count} ({usage}), found {found}")
                }
            }
            Self::TooManyArguments {
                command,
                min,
                max,
                found,
            } => {
                let count = argument_count(*min, *max, lang);
                let usage = usage(command);
                // A German "DW 1,5,0,0" is the likeliest cause where the arguments are decimals.
                let decimals = matches!(*command, "MJ" | "DW" | "MP" | "PD" | "TL");
                if de {
                    let hint = if decimals {
                        " — Dezimalzahlen mit Punkt: „1.5“, nicht „1,5“"
                    } else {
                        ""
                    };
                    format!(
                        "zu viele Argumente: {command} nimmt {count} ({usage}), gefunden {found}{hint}"
                    )
                } else {
                    let hint = if decimals {
                        " — decimals take a point: “1.5”, not “1,5”"
                    } else {
                        ""
                    };
                    format!(
                        "too many arguments: {command} takes {count} ({usage}), found {found}{hint}"
                    )
                }
            }
            Self::BadGripperFlag { found } => {
                if de {
                    format!(
                        "erwartet: O (öffnen) oder C (schließen) nach der Positionsnummer, gefunden {}",
                        q(found)
                    )
                } else {
                    format!(
                        "expected O (open) or C (close) after the position number, found {}",
                        q(found)
                    )
                }
            }
            Self::TrailingCharacters {
                after: Argument::LineNumber,
                found,
            } => {
                if de {
                    format!(
                        "unerwartet: {} direkt nach der Zeilennummer (ein Leerzeichen trennt sie vom Befehl)",
                        q(found)
                    )
                } else {
                    format!(
                        "unexpected {} right after the line number (a space separates it from the command)",
                        q(found)
                    )
                }
            }
            Self::TrailingCharacters { after, found } => {
                if de {
                    format!(
                        "unerwartet: {} nach {} (Argumente werden durch Kommas getrennt)",
                        q(found),
                        name(*after, Form::Dative)
                    )
                } else {
                    format!(
                        "unexpected {} after {} (arguments are separated by commas)",
                        q(found),
                        name(*after, Form::Dative)
                    )
                }
            }
            Self::NextWithoutRepeat => {
                if de {
                    "NX ohne ein offenes RC davor".into()
                } else {
                    "NX without an open RC before it".into()
                }
            }
            Self::RepeatWithoutNext => {
                if de {
                    "RC ohne ein NX, das die Schleife schließt".into()
                } else {
                    "RC without an NX that closes its loop".into()
                }
            }
            Self::MissingTarget { target } => {
                if de {
                    format!("GT {target}: das Programm hat keine Zeile {target}")
                } else {
                    format!("GT {target}: the program has no line {target}")
                }
            }
        }
    }
}
