//! The document files: one document is a tool length, the stored positions and a program.
//!
//! Two forms (docs/PROGRAMS.md):
//!
//! - **JSON** ([`Document::to_json`], [`Document::from_json`]): every field, the positions as joint
//!   angles in degrees with their names. Reading it checks everything before anything is taken
//!   (a bad file changes nothing): the syntax (with line and column), the format name, the version
//!   (a newer one is refused by name), missing and unknown fields, the tool length, each position
//!   (number, name, joints within the robot's ranges) and every program line. A position's joint
//!   angles survive the round trip bit for bit: each is written as the shortest decimal whose
//!   degrees-to-radians conversion gives the stored radians back, and where no 64-bit decimal does
//!   (about one angle in ten), with 21 significant digits that are converted in double-double
//!   arithmetic (the private `dd` module).
//! - **Listing** ([`Document::to_listing`], [`Document::from_listing`]): the Movemaster
//!   controller's plain text — an optional `TL mm`, one `PD n,x,y,z,p,r` per position (one
//!   decimal), then the numbered program lines. Unnumbered `TL`/`PD` lines stand before the first
//!   numbered line. Names are not part of a listing, and a position that `PD` cannot express
//!   (a reach-over pose on the back waist branch, or one whose rounded line would not read back
//!   as itself) is refused, never changed. A `PD` line whose rounded numbers lie a hair beyond a
//!   joint bound or the reach (a position taught *on* a bound, with the elbow straight, next to
//!   the waist axis) is settled onto the bound when it is read (the private `settle` module).

use crate::kinematics::{Geometry, JOINT_COUNT, JointOutOfLimit, Joints, Robot};
use crate::movemaster::{
    MAX_POSITION, MIN_POSITION, MovemasterPose, ON_AXIS_MM, StoredPosition, expressible,
    joints_from_pose, pose_of,
};
use crate::program::{Instruction, LineError, Program, parse_rows, parse_unnumbered};
use crate::refusal::{Lang, Refusal, limit_sentence};
use crate::teachbox::{MAX_NAME_CHARS, MAX_TOOL_MM};
use serde::Serialize;
use std::collections::HashMap;
use std::fmt;
use std::fmt::Write as _;

/// The `format` field of a document file.
pub const FORMAT_NAME: &str = "rm501-teachbox-document";
/// The version this crate writes and the newest it reads.
pub const FORMAT_VERSION: u32 = 1;
/// Most errors a [`DocumentErrors`] keeps (it counts the rest).
pub const MAX_DOCUMENT_ERRORS: usize = 10;
/// Deepest nesting of arrays and objects read (a document needs 3).
pub const MAX_JSON_DEPTH: usize = 64;
/// The listing's resolution: `PD` writes x, y, z in mm and p, r in degrees with one decimal.
pub const LISTING_RESOLUTION: f64 = 0.1;

/// The fields of a document, in the order written.
const DOCUMENT_FIELDS: &[&str] = &["format", "version", "tool_mm", "positions", "program"];
/// The fields of a position.
const POSITION_FIELDS: &[&str] = &["number", "name", "joints_deg"];

/// A document: tool length, stored positions and program.
#[derive(Debug, Clone, PartialEq)]
pub struct Document {
    /// Tool length d5, mm.
    pub tool_mm: f64,
    /// The stored positions, sorted by number, numbers unique.
    pub positions: Vec<StoredPosition>,
    pub program: Program,
}

/// Where in a file an error is.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "form", rename_all = "snake_case")]
pub enum Place {
    /// In a JSON document: the path of the value (`positions[2].joints_deg[1]`; empty for the
    /// whole document) and the 1-based line and column (characters) where it starts.
    Json {
        path: String,
        line: usize,
        column: usize,
    },
    /// In a listing: the 0-based row, the program line number if the row has one, the 1-based
    /// column (characters).
    Listing {
        row: usize,
        line: Option<u32>,
        column: usize,
    },
}

/// A JSON value's type, as found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JsonType {
    Null,
    Boolean,
    Number,
    String,
    Array,
    Object,
}

/// What a field needs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Expected {
    Object,
    Array,
    String,
    StringOrNull,
    Number,
    WholeNumber,
}

/// What the JSON reader expected where it stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Token {
    Value,
    CommaOrCloseArray,
    CommaOrCloseObject,
    Colon,
    Key,
    KeyOrCloseObject,
    ClosingQuote,
    EndOfText,
}

/// A JSON syntax error.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum JsonSyntax {
    /// The text ends where `expected` was due.
    UnexpectedEnd { expected: Token },
    /// `found` where `expected` was due.
    Unexpected { found: char, expected: Token },
    /// Not a JSON number (`01`, `1.`, `-`, `+1`, …).
    InvalidNumber { found: String },
    /// Not `true`, `false` or `null`.
    InvalidLiteral { found: String },
    /// A backslash escape JSON does not have.
    InvalidEscape { found: String },
    /// Half of a UTF-16 surrogate pair (`\uD800` alone).
    LoneSurrogate { code: u32 },
    /// A raw control character inside a string.
    ControlCharacter { code: u32 },
    /// Arrays and objects nested deeper than `max`.
    TooDeep { max: usize },
}

/// Why a position name is refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum NameProblem {
    Empty,
    TooLong {
        chars: usize,
    },
    OnlySpaces,
    OuterSpaces,
    ControlCharacter,
    /// Digits only: it would read as a position number.
    BareNumber,
}

/// Why a document (or a part of it) is refused.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum DocumentErrorKind {
    Syntax {
        error: JsonSyntax,
    },
    DuplicateKey {
        key: String,
    },
    WrongType {
        expected: Expected,
        found: JsonType,
    },
    MissingField {
        field: &'static str,
    },
    UnknownField {
        field: String,
        known: &'static [&'static str],
    },
    /// `format` is not [`FORMAT_NAME`].
    WrongFormat {
        found: String,
    },
    /// A version newer than [`FORMAT_VERSION`].
    NewerVersion {
        version: u64,
    },
    /// A version that is no whole number 1…[`FORMAT_VERSION`].
    BadVersion {
        found: String,
    },
    /// A number beyond the 64-bit range (it would be infinite).
    NumberTooLarge {
        found: String,
    },
    /// `tool_mm` not in (0, [`MAX_TOOL_MM`]].
    BadToolLength {
        value: f64,
    },
    /// A position number that is no whole number 1…629.
    PositionNumber {
        found: String,
    },
    DuplicatePositionNumber {
        number: u16,
        first: Place,
    },
    BadName {
        name: String,
        problem: NameProblem,
    },
    DuplicateName {
        name: String,
        first: Place,
    },
    /// `joints_deg` with other than 5 numbers.
    JointCount {
        found: usize,
    },
    JointOutOfLimit {
        limit: JointOutOfLimit,
    },
    /// A program line (its own place inside).
    ProgramLine {
        error: LineError,
    },
    /// A listing command other than `TL`/`PD` without a line number.
    UnnumberedCommand {
        command: &'static str,
    },
    /// A listing's `TL` or `PD` after the first numbered line.
    HeaderAfterProgram {
        command: &'static str,
    },
    /// A listing's `TL` after a `PD`.
    ToolAfterPositions,
    /// A listing's second `TL`.
    DuplicateTool {
        first_row: usize,
    },
    /// A listing's `PD` that cannot be taught (unreachable, a joint range, the other waist branch).
    PositionRefused {
        number: u16,
        refusal: Refusal,
    },
}

/// One error of a document: where and why.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DocumentError {
    pub place: Place,
    pub kind: DocumentErrorKind,
}

/// A refused document: the first [`MAX_DOCUMENT_ERRORS`] errors in file order, and how many
/// there were in all.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DocumentErrors {
    pub errors: Vec<DocumentError>,
    pub total: usize,
}

impl DocumentErrors {
    fn new(mut errors: Vec<DocumentError>) -> Self {
        let total = errors.len();
        errors.truncate(MAX_DOCUMENT_ERRORS);
        Self { errors, total }
    }
}

/// Positions a listing cannot hold: `PD x,y,z,p,r` does not lead back to their joints.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ListingNotExpressible {
    /// Every such position, in number order.
    pub numbers: Vec<u16>,
    /// Of those, the ones whose `PD` line, rounded to [`LISTING_RESOLUTION`], would not read back
    /// as the same line (the others are reach-over poses: x, y, z, p, r describe another pose).
    pub rounding: Vec<u16>,
}

impl Document {
    /// An empty document (no positions, no program) with this tool length.
    pub fn new(tool_mm: f64) -> Self {
        Self {
            tool_mm,
            positions: Vec::new(),
            program: Program::default(),
        }
    }

    /// `robot` with this document's tool length.
    fn robot(&self, robot: &Robot) -> Robot {
        with_tool(robot, self.tool_mm)
    }

    /// The positions in number order.
    fn sorted_positions(&self) -> Vec<&StoredPosition> {
        let mut sorted: Vec<&StoredPosition> = self.positions.iter().collect();
        crate::sorting::sort_by_key_stable(&mut sorted, |p| u64::from(p.number));
        sorted
    }

    /// The document as pretty JSON (positions in number order, one per line).
    pub fn to_json(&self) -> String {
        let mut out = String::new();
        let quote = |s: &str| serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into());
        let _ = writeln!(out, "{{");
        let _ = writeln!(out, "  \"format\": {},", quote(FORMAT_NAME));
        let _ = writeln!(out, "  \"version\": {FORMAT_VERSION},");
        let _ = writeln!(out, "  \"tool_mm\": {},", json_number(self.tool_mm));
        let positions: Vec<String> = self
            .sorted_positions()
            .into_iter()
            .map(|p| {
                let name = p.name.as_deref().map_or_else(|| "null".into(), quote);
                let joints: Vec<String> = p.joints.rad().iter().map(|r| deg_text(*r)).collect();
                format!(
                    "{{\"number\": {}, \"name\": {name}, \"joints_deg\": [{}]}}",
                    p.number,
                    joints.join(", ")
                )
            })
            .collect();
        let program: Vec<String> = self.program.lines.iter().map(|l| quote(&l.text)).collect();
        let _ = writeln!(out, "  \"positions\": {},", json_list(&positions));
        let _ = writeln!(out, "  \"program\": {}", json_list(&program));
        out.push_str("}\n");
        out
    }

    /// Reads a JSON document; the joints are checked against `robot`'s ranges.
    ///
    /// # Errors
    /// [`DocumentErrors`]: a syntax error (line and column), a wrong format, a newer version (by
    /// name), or every missing, unknown and invalid field with its path.
    pub fn from_json(text: &str, robot: &Robot) -> Result<Document, DocumentErrors> {
        let text = strip_bom(text);
        let root = json::parse(text).map_err(|fault| {
            let (line, column) = line_column(text, fault.at);
            DocumentErrors::new(vec![DocumentError {
                place: Place::Json {
                    path: fault.path,
                    line,
                    column,
                },
                kind: DocumentErrorKind::Syntax { error: fault.error },
            }])
        })?;
        JsonReader {
            text,
            lines: LineIndex::new(text),
            robot,
            errors: Vec::new(),
        }
        .document(&root)
    }

    /// The listing the Movemaster controller reads: `TL` (when not the default 215 mm), `PD` per
    /// position in number order (one decimal), then the program lines as written.
    ///
    /// Every `PD` line is read back before it is written (as [`Document::from_listing`] reads
    /// it, near the position itself): a position is written only when its line leads to joints
    /// whose own line is the same text, so listing → document → listing is the same text.
    ///
    /// # Errors
    /// [`ListingNotExpressible`] naming every position `PD` cannot express: reach-over poses
    /// (x, y, z, p, r describe a pose on the front waist branch) and positions whose rounded line
    /// would not read back as itself.
    pub fn to_listing(&self, robot: &Robot) -> Result<String, ListingNotExpressible> {
        let robot = self.robot(robot);
        let positions = self.sorted_positions();
        let mut lines = Vec::with_capacity(positions.len());
        let (mut numbers, mut rounding) = (Vec::new(), Vec::new());
        for p in &positions {
            let texts = pd_texts(&robot, &p.joints);
            let line = pd_pose(&texts);
            if !(expressible(&robot, &p.joints) || on_the_axis(&line)) {
                numbers.push(p.number);
            } else if !reads_back(&robot, &line, &texts, &p.joints) {
                numbers.push(p.number);
                rounding.push(p.number);
            } else {
                lines.push(format!("PD {},{}", p.number, texts.join(",")));
            }
        }
        if !numbers.is_empty() {
            return Err(ListingNotExpressible { numbers, rounding });
        }
        let mut out = String::new();
        if self.tool_mm != Geometry::default().tool_mm {
            let _ = writeln!(out, "TL {}", tool_text(self.tool_mm));
        }
        for line in lines {
            let _ = writeln!(out, "{line}");
        }
        for line in &self.program.lines {
            let _ = writeln!(out, "{}", line.text);
        }
        Ok(out)
    }

    /// Reads a listing: unnumbered `TL` and `PD` lines before the first numbered line define the
    /// tool and the positions (each solved near `near`, as `MP` solves a pose; a line the rounding
    /// put a hair beyond a joint bound or the reach is settled onto it: the in-range joints whose
    /// x, y, z, p, r are within half a step of [`LISTING_RESOLUTION`] of the line's), the numbered
    /// lines are the program.
    ///
    /// # Errors
    /// [`DocumentErrors`] with every line error and every `PD` that cannot be taught.
    pub fn from_listing(
        text: &str,
        robot: &Robot,
        near: &Joints,
    ) -> Result<Document, DocumentErrors> {
        read_listing(strip_bom(text), robot, near)
    }

    /// Reads a JSON document if the first non-blank character is `{`, else a listing.
    ///
    /// # Errors
    /// As [`Document::from_json`] or [`Document::from_listing`].
    pub fn parse(text: &str, robot: &Robot, near: &Joints) -> Result<Document, DocumentErrors> {
        if strip_bom(text).trim_start().starts_with('{') {
            Self::from_json(text, robot)
        } else {
            Self::from_listing(text, robot, near)
        }
    }
}

fn with_tool(robot: &Robot, tool_mm: f64) -> Robot {
    Robot {
        geometry: Geometry {
            tool_mm,
            ..robot.geometry
        },
        ..*robot
    }
}

fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// 1-based line and column (characters) of byte offset `at`.
fn line_column(text: &str, at: usize) -> (usize, usize) {
    LineIndex::new(text).line_column(text, at)
}

/// Where the lines of a text start, for line and column of many offsets.
struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    fn new(text: &str) -> Self {
        let starts = std::iter::once(0)
            .chain(text.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        Self { starts }
    }

    fn line_column(&self, text: &str, at: usize) -> (usize, usize) {
        let at = at.min(text.len());
        let line = self.starts.partition_point(|s| *s <= at);
        let start = self.starts[line - 1];
        (line, text[start..at].chars().count() + 1)
    }
}

fn json_list(items: &[String]) -> String {
    if items.is_empty() {
        "[]".into()
    } else {
        format!("[\n    {}\n  ]", items.join(",\n    "))
    }
}

/// The shortest decimal that reads back as `value` (serde_json's; `null` for NaN/∞).
fn json_number(value: f64) -> String {
    serde_json::to_string(&value).unwrap_or_else(|_| "null".into())
}

/// One decimal, never "-0.0".
fn one_decimal(value: f64) -> String {
    let text = format!("{value:.1}");
    if text == "-0.0" { "0.0".into() } else { text }
}

/// The five numbers of a `PD` line for `joints`, as written (one decimal each).
fn pd_texts(robot: &Robot, joints: &Joints) -> [String; 5] {
    pose_of(&robot.geometry, joints).to_array().map(one_decimal)
}

/// The pose a `PD` line's numbers say.
fn pd_pose(texts: &[String; 5]) -> MovemasterPose {
    MovemasterPose::from_array(texts.clone().map(|t| t.parse::<f64>().unwrap_or(f64::NAN)))
}

/// x and y say the waist axis: θ1 is not in the line (it is read as `near`'s θ1), and neither is
/// the waist branch.
fn on_the_axis(pose: &MovemasterPose) -> bool {
    pose.x_mm.hypot(pose.y_mm) <= ON_AXIS_MM
}

/// Whether the `PD` line `line` (its numbers `texts`) reads back, near `near`, as joints whose
/// own line is `texts` again.
fn reads_back(robot: &Robot, line: &MovemasterPose, texts: &[String; 5], near: &Joints) -> bool {
    listing_joints(robot, line, near).is_ok_and(|back| pd_texts(robot, &back) == *texts)
}

/// The joints for a listing's `PD` pose, solved near `near`.
///
/// First as `MP` solves it ([`joints_from_pose`]). When that is refused — a joint range, the reach,
/// the front waist branch left — the pose may still be one the listing's rounding moved: a
/// position *on* a bound (or with the elbow straight, or next to the waist axis) is written to
/// 0.1 mm / 0.1°, and its rounded numbers can lie a hair beyond the bound. Then the in-range
/// joints whose x, y, z, p, r are nearest to the numbers are taken ("settled onto the bound":
/// a bounded least-squares fit, the first guess the front-branch, elbow-down solution with every
/// joint clamped into its range), if every coordinate is within half the resolution of its number
/// — the line could have been written from that pose — and the pose is one `PD` expresses
/// ([`expressible`]). Else the first refusal stands.
fn listing_joints(robot: &Robot, pose: &MovemasterPose, near: &Joints) -> Result<Joints, Refusal> {
    match joints_from_pose(robot, pose, near) {
        Ok(joints) => Ok(joints),
        Err(refusal @ Refusal::NotFinite { .. }) => Err(refusal),
        Err(refusal) => settle::onto_bounds(robot, pose, near).ok_or(refusal),
    }
}

/// A tool length for `TL`: one decimal when that is exact, else the shortest plain decimal.
fn tool_text(mm: f64) -> String {
    let one = format!("{mm:.1}");
    if one.parse::<f64>() == Ok(mm) {
        one
    } else {
        format!("{mm}")
    }
}

/// Significant digits written in a JSON number's mantissa (leading zeros not counted, trailing
/// ones counted).
fn significant_digits(number: &str) -> usize {
    let mantissa = number.split(['e', 'E']).next().unwrap_or("");
    mantissa
        .chars()
        .filter(char::is_ascii_digit)
        .skip_while(|c| *c == '0')
        .count()
}

/// Digits an f64 decimal needs at most; a number written with more is converted exactly.
const F64_DIGITS: usize = 17;

/// Radians from a JSON number of degrees: `Joints::from_deg`'s conversion for up to 17
/// significant digits, double-double for more (the writer's long form).
fn rad_from_deg_text(number: &str) -> f64 {
    let deg = number.parse::<f64>().unwrap_or(f64::NAN);
    if significant_digits(number) <= F64_DIGITS || !deg.is_finite() {
        return deg.to_radians();
    }
    dd::parse_decimal(number).map_or(deg.to_radians(), |x| dd::mul(x, dd::PI_OVER_180).to_f64())
}

/// The degrees of `rad` as a JSON number that [`rad_from_deg_text`] reads back bit for bit.
fn deg_text(rad: f64) -> String {
    let d0 = rad.to_degrees();
    let mut candidates = vec![d0];
    let (mut up, mut down) = (d0, d0);
    for _ in 0..3 {
        up = up.next_up();
        down = down.next_down();
        candidates.extend([up, down]);
    }
    // The shortest text of those that read back (60.0 rather than 59.99999999999999).
    if let Some(text) = candidates
        .into_iter()
        .filter(|d| d.is_finite() && d.to_radians().to_bits() == rad.to_bits())
        .map(json_number)
        .min_by_key(String::len)
    {
        return text;
    }
    let long = dd::mul(dd::Dd::from(rad), dd::C180_OVER_PI);
    match dd::decimal_text(long) {
        Some(text) if rad_from_deg_text(&text).to_bits() == rad.to_bits() => text,
        // Only below ~10⁻³⁰⁰ rad, where double-double loses digits: within one ulp.
        _ => json_number(d0),
    }
}

/// The name's problem, if it is no valid position name.
fn name_problem(name: &str) -> Option<NameProblem> {
    let chars = name.chars().count();
    if chars == 0 {
        Some(NameProblem::Empty)
    } else if chars > MAX_NAME_CHARS {
        Some(NameProblem::TooLong { chars })
    } else if name.chars().any(char::is_control) {
        Some(NameProblem::ControlCharacter)
    } else if name.trim().is_empty() {
        Some(NameProblem::OnlySpaces)
    } else if name.trim() != name {
        Some(NameProblem::OuterSpaces)
    } else if name.chars().all(|c| c.is_ascii_digit()) {
        Some(NameProblem::BareNumber)
    } else {
        None
    }
}

/// A text cut to 32 characters for a message.
fn clip(text: &str) -> String {
    if text.chars().count() > MAX_NAME_CHARS {
        let mut cut: String = text.chars().take(MAX_NAME_CHARS).collect();
        cut.push('…');
        cut
    } else {
        text.to_string()
    }
}

// ---------------------------------------------------------------------------------------------
// JSON: validation

struct JsonReader<'t, 'r> {
    text: &'t str,
    lines: LineIndex,
    robot: &'r Robot,
    /// Errors with the byte offset they are at (sorted by it at the end).
    errors: Vec<(usize, DocumentError)>,
}

impl JsonReader<'_, '_> {
    fn place(&self, path: Path<'_>, at: usize) -> Place {
        let (line, column) = self.lines.line_column(self.text, at);
        Place::Json {
            path: path.text(),
            line,
            column,
        }
    }

    fn push(&mut self, path: Path<'_>, at: usize, kind: DocumentErrorKind) {
        let place = self.place(path, at);
        self.errors.push((at, DocumentError { place, kind }));
    }

    fn wrong_type(&mut self, path: Path<'_>, node: &json::Node<'_>, expected: Expected) {
        let found = node.value.kind();
        self.push(
            path,
            node.at,
            DocumentErrorKind::WrongType { expected, found },
        );
    }

    /// The known members of an object (duplicates and unknown ones reported); `None` if `node`
    /// is no object.
    fn fields<'n, 'a>(
        &mut self,
        path: Path<'_>,
        node: &'n json::Node<'a>,
        known: &'static [&'static str],
    ) -> Option<Fields<'n, 'a>> {
        let json::Value::Object(members) = &node.value else {
            self.wrong_type(path, node, Expected::Object);
            return None;
        };
        let mut fields = Fields(Vec::with_capacity(known.len()));
        for member in members {
            let key: &str = &member.key;
            if !known.contains(&key) {
                self.push(
                    Path::Key(&path, key),
                    member.key_at,
                    DocumentErrorKind::UnknownField {
                        field: clip(key),
                        known,
                    },
                );
            } else if fields.get(key).is_some() {
                self.push(
                    Path::Key(&path, key),
                    member.key_at,
                    DocumentErrorKind::DuplicateKey { key: clip(key) },
                );
            } else {
                fields.0.push((key, &member.node));
            }
        }
        Some(fields)
    }

    fn require<'n, 'a>(
        &mut self,
        fields: &Fields<'n, 'a>,
        field: &'static str,
        path: Path<'_>,
        object: &json::Node<'_>,
    ) -> Option<&'n json::Node<'a>> {
        let found = fields.get(field);
        if found.is_none() {
            self.push(path, object.at, DocumentErrorKind::MissingField { field });
        }
        found
    }

    fn finish<T>(mut self, value: Option<T>) -> Result<T, DocumentErrors> {
        crate::sorting::sort_by_key_stable(&mut self.errors, |(at, _)| *at as u64);
        match value {
            Some(v) if self.errors.is_empty() => Ok(v),
            _ => Err(DocumentErrors::new(
                self.errors.into_iter().map(|(_, e)| e).collect(),
            )),
        }
    }

    fn document(mut self, root: &json::Node<'_>) -> Result<Document, DocumentErrors> {
        let json::Value::Object(members) = &root.value else {
            self.wrong_type(Path::Root, root, Expected::Object);
            return self.finish(None);
        };
        // Format and version first: a file that is no document of ours, or of a newer version,
        // is refused for that alone (its other fields may mean something else).
        let first = |name: &str| members.iter().find(|m| m.key == name).map(|m| &m.node);
        match first("format").map(|node| (node, &node.value)) {
            Some((_, json::Value::String(s))) if s == FORMAT_NAME => {}
            Some((node, json::Value::String(s))) => {
                let found = clip(s);
                self.push(
                    field("format"),
                    node.at,
                    DocumentErrorKind::WrongFormat { found },
                );
                return self.finish(None);
            }
            Some((node, _)) => {
                self.wrong_type(field("format"), node, Expected::String);
                return self.finish(None);
            }
            None => {
                let kind = DocumentErrorKind::MissingField { field: "format" };
                self.push(Path::Root, root.at, kind);
                return self.finish(None);
            }
        }
        if let Some(node) = first("version")
            && let json::Value::Number(n) = node.value
            && let Some(version) = whole_number(n)
            && version > u64::from(FORMAT_VERSION)
        {
            let kind = DocumentErrorKind::NewerVersion { version };
            self.push(field("version"), node.at, kind);
            return self.finish(None);
        }
        let Some(fields) = self.fields(Path::Root, root, DOCUMENT_FIELDS) else {
            return self.finish(None);
        };
        if let Some(version) = self.require(&fields, "version", Path::Root, root) {
            match version.value {
                json::Value::Number(n) if whole_number(n).is_some_and(|v| v >= 1) => {}
                json::Value::Number(n) => self.push(
                    field("version"),
                    version.at,
                    DocumentErrorKind::BadVersion { found: clip(n) },
                ),
                _ => self.wrong_type(field("version"), version, Expected::WholeNumber),
            }
        }
        let tool_mm = self
            .require(&fields, "tool_mm", Path::Root, root)
            .and_then(|node| self.tool(node));
        let positions = self
            .require(&fields, "positions", Path::Root, root)
            .and_then(|node| self.positions(node));
        let program = self
            .require(&fields, "program", Path::Root, root)
            .and_then(|node| self.program(node));
        let document = match (tool_mm, positions, program) {
            (Some(tool_mm), Some(positions), Some(program)) => Some(Document {
                tool_mm,
                positions,
                program,
            }),
            _ => None,
        };
        self.finish(document)
    }

    fn number(&mut self, path: Path<'_>, node: &json::Node<'_>) -> Option<f64> {
        let json::Value::Number(n) = node.value else {
            self.wrong_type(path, node, Expected::Number);
            return None;
        };
        let value = n.parse::<f64>().unwrap_or(f64::INFINITY);
        if value.is_finite() {
            Some(value)
        } else {
            let found = clip(n);
            self.push(path, node.at, DocumentErrorKind::NumberTooLarge { found });
            None
        }
    }

    fn tool(&mut self, node: &json::Node<'_>) -> Option<f64> {
        let value = self.number(field("tool_mm"), node)?;
        if value > 0.0 && value <= MAX_TOOL_MM {
            Some(value)
        } else {
            self.push(
                field("tool_mm"),
                node.at,
                DocumentErrorKind::BadToolLength { value },
            );
            None
        }
    }

    fn positions(&mut self, node: &json::Node<'_>) -> Option<Vec<StoredPosition>> {
        let json::Value::Array(items) = &node.value else {
            self.wrong_type(field("positions"), node, Expected::Array);
            return None;
        };
        let mut positions = Vec::with_capacity(items.len());
        let mut all_good = true;
        // Where each number and name was first (position index, byte offset); a place is made on
        // error only.
        let mut numbers: HashMap<u16, (usize, usize)> = HashMap::new();
        let mut names: HashMap<String, (usize, usize)> = HashMap::new();
        for (i, item) in items.iter().enumerate() {
            match self.position(i, item, &mut numbers, &mut names) {
                Some(p) => positions.push(p),
                None => all_good = false,
            }
        }
        crate::sorting::sort_by_key_stable(&mut positions, |p| u64::from(p.number));
        all_good.then_some(positions)
    }

    fn position(
        &mut self,
        index: usize,
        node: &json::Node<'_>,
        numbers: &mut HashMap<u16, (usize, usize)>,
        names: &mut HashMap<String, (usize, usize)>,
    ) -> Option<StoredPosition> {
        let positions = field("positions");
        let path = Path::Index(&positions, index);
        let fields = self.fields(path, node, POSITION_FIELDS)?;
        let number = self
            .require(&fields, "number", path, node)
            .and_then(|n| self.position_number(index, n, numbers));
        let name = self
            .require(&fields, "name", path, node)
            .and_then(|n| self.name(index, n, names));
        let joints = self
            .require(&fields, "joints_deg", path, node)
            .and_then(|n| self.joints(Path::Key(&path, "joints_deg"), n));
        Some(StoredPosition {
            number: number?,
            name: name?,
            joints: joints?,
        })
    }

    fn position_number(
        &mut self,
        index: usize,
        node: &json::Node<'_>,
        numbers: &mut HashMap<u16, (usize, usize)>,
    ) -> Option<u16> {
        let parent = field("positions");
        let item = Path::Index(&parent, index);
        let path = Path::Key(&item, "number");
        let json::Value::Number(n) = node.value else {
            self.wrong_type(path, node, Expected::WholeNumber);
            return None;
        };
        let number = whole_number(n)
            .and_then(|v| u16::try_from(v).ok())
            .filter(|v| (MIN_POSITION..=MAX_POSITION).contains(v));
        let Some(number) = number else {
            let found = clip(n);
            self.push(path, node.at, DocumentErrorKind::PositionNumber { found });
            return None;
        };
        if let Some(&(first_index, first_at)) = numbers.get(&number) {
            let first_item = Path::Index(&parent, first_index);
            let first = self.place(Path::Key(&first_item, "number"), first_at);
            self.push(
                path,
                node.at,
                DocumentErrorKind::DuplicatePositionNumber { number, first },
            );
            return None;
        }
        numbers.insert(number, (index, node.at));
        Some(number)
    }

    /// `Some(None)` for null, `Some(Some(name))` for a valid name.
    fn name(
        &mut self,
        index: usize,
        node: &json::Node<'_>,
        names: &mut HashMap<String, (usize, usize)>,
    ) -> Option<Option<String>> {
        let positions = field("positions");
        let item = Path::Index(&positions, index);
        let path = Path::Key(&item, "name");
        let name = match &node.value {
            json::Value::Null => return Some(None),
            json::Value::String(s) => s,
            _ => {
                self.wrong_type(path, node, Expected::StringOrNull);
                return None;
            }
        };
        if let Some(problem) = name_problem(name) {
            self.push(
                path,
                node.at,
                DocumentErrorKind::BadName {
                    name: clip(name),
                    problem,
                },
            );
            return None;
        }
        if let Some(&(first_index, first_at)) = names.get(name.as_ref()) {
            let first_item = Path::Index(&positions, first_index);
            let first = self.place(Path::Key(&first_item, "name"), first_at);
            self.push(
                path,
                node.at,
                DocumentErrorKind::DuplicateName {
                    name: clip(name),
                    first,
                },
            );
            return None;
        }
        names.insert(name.to_string(), (index, node.at));
        Some(Some(name.to_string()))
    }

    fn joints(&mut self, path: Path<'_>, node: &json::Node<'_>) -> Option<Joints> {
        let json::Value::Array(items) = &node.value else {
            self.wrong_type(path, node, Expected::Array);
            return None;
        };
        if items.len() != JOINT_COUNT {
            self.push(
                path,
                node.at,
                DocumentErrorKind::JointCount { found: items.len() },
            );
            return None;
        }
        let mut rad = [0.0; JOINT_COUNT];
        let mut all_good = true;
        for (i, item) in items.iter().enumerate() {
            match (self.number(Path::Index(&path, i), item), &item.value) {
                (Some(_), json::Value::Number(n)) => rad[i] = rad_from_deg_text(n),
                _ => all_good = false,
            }
        }
        if !all_good {
            return None;
        }
        let joints = Joints::from_rad(rad).ok()?;
        match self.robot.limits.check(&joints) {
            Ok(()) => Some(joints),
            Err(limit) => {
                let item = &items[limit.joint - 1];
                self.push(
                    Path::Index(&path, limit.joint - 1),
                    item.at,
                    DocumentErrorKind::JointOutOfLimit { limit },
                );
                None
            }
        }
    }

    fn program(&mut self, node: &json::Node<'_>) -> Option<Program> {
        let json::Value::Array(items) = &node.value else {
            self.wrong_type(field("program"), node, Expected::Array);
            return None;
        };
        let mut lines: Vec<&str> = Vec::with_capacity(items.len());
        let mut all_strings = true;
        for (i, item) in items.iter().enumerate() {
            if let json::Value::String(s) = &item.value {
                lines.push(s.as_ref());
            } else {
                self.wrong_type(Path::Index(&field("program"), i), item, Expected::String);
                // A blank row keeps the rows of the others.
                lines.push("");
                all_strings = false;
            }
        }
        match parse_rows(lines.iter().copied().enumerate(), usize::MAX) {
            Ok(program) => all_strings.then_some(program),
            Err(errors) => {
                for error in errors {
                    let at = items[error.row].at;
                    let program = field("program");
                    let path = Path::Index(&program, error.row);
                    self.push(path, at, DocumentErrorKind::ProgramLine { error });
                }
                None
            }
        }
    }
}

/// An object's known members (at most a handful: a linear search).
struct Fields<'n, 'a>(Vec<(&'n str, &'n json::Node<'a>)>);

impl<'n, 'a> Fields<'n, 'a> {
    fn get(&self, key: &str) -> Option<&'n json::Node<'a>> {
        self.0.iter().find(|(k, _)| *k == key).map(|(_, n)| *n)
    }
}

/// A JSON path (`positions[2].joints_deg[1]`), built without allocating and written out only
/// for an error.
#[derive(Clone, Copy)]
enum Path<'p> {
    Root,
    Key(&'p Path<'p>, &'p str),
    Index(&'p Path<'p>, usize),
}

/// A field of the document itself.
const fn field(key: &'static str) -> Path<'static> {
    Path::Key(&Path::Root, key)
}

impl Path<'_> {
    fn text(&self) -> String {
        let mut out = String::new();
        self.write(&mut out);
        out
    }

    fn write(&self, out: &mut String) {
        match self {
            Self::Root => {}
            Self::Key(parent, key) => {
                parent.write(out);
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            Self::Index(parent, index) => {
                parent.write(out);
                let _ = write!(out, "[{index}]");
            }
        }
    }
}

/// A JSON number written as a whole number (no fraction, no exponent, not negative).
fn whole_number(number: &str) -> Option<u64> {
    if number.bytes().all(|b| b.is_ascii_digit()) {
        number.parse().ok().or(Some(u64::MAX))
    } else {
        None
    }
}

// ---------------------------------------------------------------------------------------------
// Listing: reading

fn read_listing(text: &str, robot: &Robot, near: &Joints) -> Result<Document, DocumentErrors> {
    let mut errors: Vec<DocumentError> = Vec::new();
    let at = |row: usize, line: Option<u32>, column: usize| Place::Listing { row, line, column };
    let mut tool: Option<(f64, usize)> = None;
    let mut definitions: Vec<(usize, usize, u16, MovemasterPose)> = Vec::new();
    let mut program_rows: Vec<(usize, &str)> = Vec::new();
    let mut in_program = false;
    for (row, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        if trimmed.is_empty() {
            continue;
        }
        let column = line.chars().count() - trimmed.chars().count() + 1;
        if trimmed.starts_with(|c: char| c.is_ascii_digit()) {
            in_program = true;
            program_rows.push((row, line));
            continue;
        }
        let instruction = match parse_unnumbered(row, line) {
            Ok(instruction) => instruction,
            // After the program began, an unnumbered line is a program line without its number.
            Err(_) if in_program => {
                program_rows.push((row, line));
                continue;
            }
            Err(error) => {
                errors.push(DocumentError {
                    place: at(row, None, error.column),
                    kind: DocumentErrorKind::ProgramLine { error },
                });
                continue;
            }
        };
        let kind = match instruction {
            Instruction::ToolLength { .. } | Instruction::DefinePosition { .. } if in_program => {
                Some(DocumentErrorKind::HeaderAfterProgram {
                    command: instruction.mnemonic(),
                })
            }
            Instruction::ToolLength { mm } => match tool {
                Some((_, first_row)) => Some(DocumentErrorKind::DuplicateTool { first_row }),
                None if !definitions.is_empty() => Some(DocumentErrorKind::ToolAfterPositions),
                None => {
                    tool = Some((mm, row));
                    None
                }
            },
            Instruction::DefinePosition { position, pose } => {
                definitions.push((row, column, position, pose));
                None
            }
            other => Some(DocumentErrorKind::UnnumberedCommand {
                command: other.mnemonic(),
            }),
        };
        if let Some(kind) = kind {
            errors.push(DocumentError {
                place: at(row, None, column),
                kind,
            });
        }
    }
    let tool_mm = tool.map_or(Geometry::default().tool_mm, |(mm, _)| mm);
    let robot = with_tool(robot, tool_mm);
    let mut positions: Vec<StoredPosition> = Vec::with_capacity(definitions.len());
    let mut first_place_of: HashMap<u16, Place> = HashMap::new();
    for (row, column, number, pose) in definitions {
        if let Some(first) = first_place_of.get(&number) {
            errors.push(DocumentError {
                place: at(row, None, column),
                kind: DocumentErrorKind::DuplicatePositionNumber {
                    number,
                    first: first.clone(),
                },
            });
            continue;
        }
        first_place_of.insert(number, at(row, None, column));
        match listing_joints(&robot, &pose, near) {
            Ok(joints) => positions.push(StoredPosition {
                number,
                name: None,
                joints,
            }),
            Err(refusal) => errors.push(DocumentError {
                place: at(row, None, column),
                kind: DocumentErrorKind::PositionRefused { number, refusal },
            }),
        }
    }
    let program = match parse_rows(program_rows.into_iter(), usize::MAX) {
        Ok(program) => Some(program),
        Err(line_errors) => {
            errors.extend(line_errors.into_iter().map(|error| DocumentError {
                place: at(error.row, error.line, error.column),
                kind: DocumentErrorKind::ProgramLine { error },
            }));
            None
        }
    };
    match program {
        Some(program) if errors.is_empty() => {
            crate::sorting::sort_by_key_stable(&mut positions, |p| u64::from(p.number));
            Ok(Document {
                tool_mm,
                positions,
                program,
            })
        }
        _ => {
            crate::sorting::sort_by_key_stable(&mut errors, |e| match e.place {
                Place::Listing { row, column, .. } => crate::sorting::pair_key(row, column),
                Place::Json { line, column, .. } => crate::sorting::pair_key(line, column),
            });
            Err(DocumentErrors::new(errors))
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Listing: a PD pose that rounding moved beyond a bound

mod settle {
    use super::{LISTING_RESOLUTION, ON_AXIS_MM, expressible, on_the_axis};
    use crate::kinematics::{Geometry, JOINT_COUNT, Joints, Robot};
    use crate::math::wrap_pi;
    use crate::movemaster::{MovemasterPose, pose_of};

    const N: usize = JOINT_COUNT;
    /// Most damped Gauss–Newton steps of one fit.
    const MAX_STEPS: usize = 400;
    /// The bands of the later fits and their smoothing, in half steps.
    const BANDS: [(f64, f64); 3] = [(0.9, 0.05), (0.97, 0.01), (0.995, 0.002)];

    /// In-range joints whose pose is within half the listing's resolution of `pose` in every
    /// coordinate, and expressible; `None` when the fit finds none.
    ///
    /// First the least-squares fit (the nearest pose). When a coordinate of it is still half a
    /// step or more off its number, fits from there that only pull the coordinates beyond a band
    /// back into it ([`BANDS`], narrow to wide: a narrow band leaves room for the coordinates it
    /// lets drift). The line's box of poses is tiny against the arm, so the problem is as good as
    /// linear there.
    pub(super) fn onto_bounds(
        robot: &Robot,
        pose: &MovemasterPose,
        near: &Joints,
    ) -> Option<Joints> {
        let target = pose.to_array();
        let half = LISTING_RESOLUTION / 2.0;
        let worst = |q: &[f64; N]| {
            residual(&robot.geometry, q, &target).map_or(f64::INFINITY, |e| {
                e.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
            })
        };
        let nearest = fit(robot, first_guess(robot, pose, near), &target, None);
        if worst(&nearest) > 10.0 * LISTING_RESOLUTION {
            // Far beyond what rounding can do.
            return None;
        }
        std::iter::once(nearest)
            .chain(
                BANDS.iter().map(|(band, soft)| {
                    fit(robot, nearest, &target, Some((band * half, soft * half)))
                }),
            )
            .filter(|q| worst(q) < half)
            .filter_map(|q| Joints::from_rad(q).ok())
            .find(|joints| {
                robot.limits.check(joints).is_ok()
                    && (expressible(robot, joints) || on_the_axis(pose))
            })
    }

    /// The front-branch, elbow-down solution of `pose` with the wrist point pulled into the reach,
    /// every joint clamped into its range (θ1 = atan2(y, x); on the waist axis `near`'s θ1).
    fn first_guess(robot: &Robot, pose: &MovemasterPose, near: &Joints) -> [f64; N] {
        let Geometry {
            base_to_shoulder_mm: d1,
            upper_arm_mm: a2,
            forearm_mm: a3,
            tool_mm: d5,
            ..
        } = robot.geometry;
        let radius = pose.x_mm.hypot(pose.y_mm);
        let t1 = if radius <= ON_AXIS_MM {
            near.get(0)
        } else {
            pose.y_mm.atan2(pose.x_mm)
        };
        let phi = pose.p_deg.to_radians();
        let (r_w, z_w) = (radius - d5 * phi.cos(), pose.z_mm - d1 - d5 * phi.sin());
        let reach = r_w.hypot(z_w).clamp((a2 - a3).abs(), a2 + a3);
        let c3 = ((reach * reach - a2 * a2 - a3 * a3) / (2.0 * a2 * a3)).clamp(-1.0, 1.0);
        let t3 = -c3.acos();
        let t2 = wrap_pi(z_w.atan2(r_w) - (a3 * t3.sin()).atan2(a2 + a3 * t3.cos()));
        let t4 = wrap_pi(phi - t2 - t3);
        clamp(robot, [t1, t2, t3, t4, pose.r_deg.to_radians()])
    }

    fn clamp(robot: &Robot, q: [f64; N]) -> [f64; N] {
        let (lo, hi) = (robot.limits.min_rad, robot.limits.max_rad);
        std::array::from_fn(|i| q[i].clamp(lo[i], hi[i]))
    }

    /// x, y, z (mm), p, r (°) of `q` less the target's; p and r as angles (within ±180°).
    fn residual(geometry: &Geometry, q: &[f64; N], target: &[f64; N]) -> Option<[f64; N]> {
        let pose = pose_of(geometry, &Joints::from_rad(*q).ok()?).to_array();
        let angle = |d: f64| wrap_pi(d.to_radians()).to_degrees();
        Some(std::array::from_fn(|k| {
            let d = pose[k] - target[k];
            if k >= 3 { angle(d) } else { d }
        }))
    }

    /// ∂(x, y, z, p, r)/∂θ (rows the coordinates, columns the joints; mm or ° per radian).
    fn jacobian(geometry: &Geometry, q: &[f64; N]) -> [[f64; N]; N] {
        let Geometry {
            upper_arm_mm: a2,
            forearm_mm: a3,
            tool_mm: d5,
            ..
        } = *geometry;
        let [t1, t2, t3, t4, _] = *q;
        let (s1, c1) = t1.sin_cos();
        let (s2, c2) = t2.sin_cos();
        let (s23, c23) = (t2 + t3).sin_cos();
        let (sp, cp) = (t2 + t3 + t4).sin_cos();
        let r = a2 * c2 + a3 * c23 + d5 * cp;
        // The radial distance and the height by θ2, θ3, θ4.
        let dr = [-a2 * s2 - a3 * s23 - d5 * sp, -a3 * s23 - d5 * sp, -d5 * sp];
        let dz = [a2 * c2 + a3 * c23 + d5 * cp, a3 * c23 + d5 * cp, d5 * cp];
        let deg = 180.0 / std::f64::consts::PI;
        [
            [-s1 * r, c1 * dr[0], c1 * dr[1], c1 * dr[2], 0.0],
            [c1 * r, s1 * dr[0], s1 * dr[1], s1 * dr[2], 0.0],
            [0.0, dz[0], dz[1], dz[2], 0.0],
            [0.0, deg, deg, deg, 0.0],
            [0.0, 0.0, 0.0, 0.0, deg],
        ]
    }

    /// Bounded, damped Gauss–Newton (Levenberg–Marquardt with an active set) from `start` (in
    /// range) on the coordinate errors, or with `band = (b, soft)` on their smoothed excess beyond
    /// ±b.
    fn fit(
        robot: &Robot,
        start: [f64; N],
        target: &[f64; N],
        band: Option<(f64, f64)>,
    ) -> [f64; N] {
        let (lo, hi) = (robot.limits.min_rad, robot.limits.max_rad);
        let geometry = &robot.geometry;
        // The residuals fitted and their slopes by the coordinate errors: the errors themselves,
        // or their excess beyond ±band, smoothed over `soft` (a coordinate well inside the band
        // hardly counts, one at its edge pulls inwards a little already).
        let fitted = |e: [f64; N]| -> ([f64; N], [f64; N]) {
            match band {
                None => (e, [1.0; N]),
                Some((b, soft)) => {
                    let out = |v: f64| v.abs() - b;
                    let root = |v: f64| out(v).hypot(soft);
                    (
                        e.map(|v| 0.5 * (out(v) + root(v)) * v.signum()),
                        e.map(|v| 0.5 * (1.0 + out(v) / root(v))),
                    )
                }
            }
        };
        let cost = |r: &[f64; N]| r.iter().map(|v| v * v).sum::<f64>();
        let mut q = start;
        let Some(e) = residual(geometry, &q, target) else {
            return q;
        };
        let (mut r, mut slopes) = fitted(e);
        let mut c = cost(&r);
        let mut lambda = 1e-4;
        for _ in 0..MAX_STEPS {
            if c < 1e-26 {
                break;
            }
            let jac = jacobian(geometry, &q);
            let row = |k: usize, i: usize| slopes[k] * jac[k][i];
            let grad: [f64; N] = std::array::from_fn(|i| (0..N).map(|k| row(k, i) * r[k]).sum());
            // A joint on a bound that the descent would push out stays there this step.
            let free: [bool; N] = std::array::from_fn(|i| {
                !((q[i] <= lo[i] && grad[i] > 0.0) || (q[i] >= hi[i] && grad[i] < 0.0))
            });
            let mut a = [[0.0; N]; N];
            let mut b = [0.0; N];
            for i in 0..N {
                if !free[i] {
                    a[i][i] = 1.0;
                    continue;
                }
                b[i] = -grad[i];
                for j in 0..N {
                    if free[j] {
                        a[i][j] = (0..N).map(|k| row(k, i) * row(k, j)).sum();
                    }
                }
            }
            let scale = (0..N).map(|i| a[i][i]).fold(0.0_f64, f64::max).max(1e-300);
            for i in 0..N {
                if free[i] {
                    a[i][i] += lambda * (a[i][i] + 1e-9 * scale);
                }
            }
            let Some(step) = solve(a, b) else {
                lambda *= 10.0;
                continue;
            };
            let trial = clamp(robot, std::array::from_fn(|i| q[i] + step[i]));
            let better = residual(geometry, &trial, target)
                .map(fitted)
                .filter(|(rt, _)| cost(rt) < c);
            match better {
                Some((rt, ct)) => {
                    let moved = (0..N).map(|i| (trial[i] - q[i]).abs()).fold(0.0, f64::max);
                    let before = c;
                    q = trial;
                    (r, slopes) = (rt, ct);
                    c = cost(&r);
                    lambda = (lambda * 0.3).max(1e-12);
                    // Converged: the step is below rounding, or the cost no longer falls.
                    if moved < 1e-15 || before - c <= 1e-12 * before {
                        break;
                    }
                }
                None => {
                    lambda *= 10.0;
                    if lambda > 1e10 {
                        break;
                    }
                }
            }
        }
        q
    }

    /// `a x = b` by Gaussian elimination with partial pivoting; `None` when singular.
    fn solve(mut a: [[f64; N]; N], mut b: [f64; N]) -> Option<[f64; N]> {
        for col in 0..N {
            let pivot = (col..N).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
            if a[pivot][col].abs() < 1e-300 || !a[pivot][col].is_finite() {
                return None;
            }
            a.swap(col, pivot);
            b.swap(col, pivot);
            let pivot_row = a[col];
            for row in col + 1..N {
                let f = a[row][col] / pivot_row[col];
                for (v, p) in a[row].iter_mut().zip(pivot_row).skip(col) {
                    *v -= f * p;
                }
                b[row] -= f * b[col];
            }
        }
        let mut x = [0.0; N];
        for row in (0..N).rev() {
            let rest: f64 = (row + 1..N).map(|k| a[row][k] * x[k]).sum();
            x[row] = (b[row] - rest) / a[row][row];
        }
        x.iter().all(|v| v.is_finite()).then_some(x)
    }
}

// ---------------------------------------------------------------------------------------------
// JSON: reading the text

mod json {
    use super::{JsonSyntax, JsonType, MAX_JSON_DEPTH, Token};
    use std::borrow::Cow;

    /// A value and the byte offset where it starts.
    pub(super) struct Node<'a> {
        pub at: usize,
        pub value: Value<'a>,
    }

    pub(super) enum Value<'a> {
        Null,
        Bool,
        /// The number as written (valid JSON number syntax).
        Number(&'a str),
        /// Borrowed from the text when it has no escapes.
        String(Cow<'a, str>),
        Array(Vec<Node<'a>>),
        /// Members in the order written, duplicates kept.
        Object(Vec<Member<'a>>),
    }

    pub(super) struct Member<'a> {
        pub key: Cow<'a, str>,
        pub key_at: usize,
        pub node: Node<'a>,
    }

    impl Value<'_> {
        pub fn kind(&self) -> JsonType {
            match self {
                Self::Null => JsonType::Null,
                Self::Bool => JsonType::Boolean,
                Self::Number(_) => JsonType::Number,
                Self::String(_) => JsonType::String,
                Self::Array(_) => JsonType::Array,
                Self::Object(_) => JsonType::Object,
            }
        }
    }

    /// A syntax error: where (byte offset, path of the enclosing value) and what.
    pub(super) struct Fault {
        pub at: usize,
        pub path: String,
        pub error: JsonSyntax,
    }

    enum Segment<'a> {
        /// The key as written between its quotes.
        Key(&'a str),
        Index(usize),
    }

    struct Parser<'a> {
        text: &'a str,
        bytes: &'a [u8],
        pos: usize,
        path: Vec<Segment<'a>>,
    }

    /// Reads one JSON value that fills `text` (whitespace around it allowed).
    pub(super) fn parse(text: &str) -> Result<Node<'_>, Fault> {
        let mut p = Parser {
            text,
            bytes: text.as_bytes(),
            pos: 0,
            path: Vec::new(),
        };
        let node = p.value(0)?;
        p.skip_space();
        if p.pos < p.bytes.len() {
            return Err(p.unexpected(Token::EndOfText));
        }
        Ok(node)
    }

    impl<'a> Parser<'a> {
        fn path_text(&self) -> String {
            let mut out = String::new();
            for segment in &self.path {
                match segment {
                    Segment::Key(k) if out.is_empty() => out.push_str(k),
                    Segment::Key(k) => {
                        out.push('.');
                        out.push_str(k);
                    }
                    Segment::Index(i) => {
                        out.push('[');
                        out.push_str(&i.to_string());
                        out.push(']');
                    }
                }
            }
            out
        }

        fn fault(&self, at: usize, error: JsonSyntax) -> Fault {
            Fault {
                at,
                path: self.path_text(),
                error,
            }
        }

        /// The error for the character at `pos` (or the end) where `expected` was due.
        fn unexpected(&self, expected: Token) -> Fault {
            match self.text[self.pos.min(self.text.len())..].chars().next() {
                Some(found) => self.fault(self.pos, JsonSyntax::Unexpected { found, expected }),
                None => self.fault(self.pos, JsonSyntax::UnexpectedEnd { expected }),
            }
        }

        fn skip_space(&mut self) {
            while let Some(b' ' | b'\t' | b'\n' | b'\r') = self.bytes.get(self.pos) {
                self.pos += 1;
            }
        }

        fn value(&mut self, depth: usize) -> Result<Node<'a>, Fault> {
            self.skip_space();
            let at = self.pos;
            let value = match self.bytes.get(self.pos) {
                None => return Err(self.unexpected(Token::Value)),
                Some(b'{' | b'[') if depth >= MAX_JSON_DEPTH => {
                    return Err(self.fault(
                        at,
                        JsonSyntax::TooDeep {
                            max: MAX_JSON_DEPTH,
                        },
                    ));
                }
                Some(b'{') => self.object(depth)?,
                Some(b'[') => self.array(depth)?,
                Some(b'"') => Value::String(self.string()?),
                Some(b'-' | b'0'..=b'9') => Value::Number(self.number()?),
                Some(b'a'..=b'z') => self.literal()?,
                Some(_) => return Err(self.unexpected(Token::Value)),
            };
            Ok(Node { at, value })
        }

        fn literal(&mut self) -> Result<Value<'a>, Fault> {
            let start = self.pos;
            let mut end = start;
            while self.bytes.get(end).is_some_and(u8::is_ascii_alphanumeric) {
                end += 1;
            }
            let word = &self.text[start..end];
            let value = match word {
                "true" | "false" => Value::Bool,
                "null" => Value::Null,
                _ => {
                    let found = word.to_string();
                    return Err(self.fault(start, JsonSyntax::InvalidLiteral { found }));
                }
            };
            self.pos = end;
            Ok(value)
        }

        fn number(&mut self) -> Result<&'a str, Fault> {
            let start = self.pos;
            let mut end = start;
            while self
                .bytes
                .get(end)
                .is_some_and(|b| matches!(b, b'0'..=b'9' | b'-' | b'+' | b'.' | b'e' | b'E'))
            {
                end += 1;
            }
            let written = &self.text[start..end];
            if !is_json_number(written.as_bytes()) {
                let found = written.to_string();
                return Err(self.fault(start, JsonSyntax::InvalidNumber { found }));
            }
            self.pos = end;
            Ok(written)
        }

        fn string(&mut self) -> Result<Cow<'a, str>, Fault> {
            self.pos += 1; // the opening quote
            let start = self.pos;
            // Filled from the first escape on; until then the text itself is the string.
            let mut unescaped: Option<String> = None;
            loop {
                let run_start = self.pos;
                while let Some(&b) = self.bytes.get(self.pos) {
                    if b == b'"' || b == b'\\' || b < 0x20 {
                        break;
                    }
                    self.pos += 1;
                }
                let run = &self.text[run_start..self.pos];
                match self.bytes.get(self.pos) {
                    None => return Err(self.unexpected(Token::ClosingQuote)),
                    Some(b'"') => {
                        self.pos += 1;
                        return Ok(match unescaped {
                            None => Cow::Borrowed(&self.text[start..self.pos - 1]),
                            Some(mut out) => {
                                out.push_str(run);
                                Cow::Owned(out)
                            }
                        });
                    }
                    Some(b'\\') => {
                        let c = self.escape()?;
                        let out = unescaped.get_or_insert_with(String::new);
                        out.push_str(run);
                        out.push(c);
                    }
                    Some(&b) => {
                        return Err(self.fault(
                            self.pos,
                            JsonSyntax::ControlCharacter { code: u32::from(b) },
                        ));
                    }
                }
            }
        }

        /// One escape (`pos` on the backslash).
        fn escape(&mut self) -> Result<char, Fault> {
            let at = self.pos;
            let c = match self.bytes.get(self.pos + 1) {
                Some(b'"') => '"',
                Some(b'\\') => '\\',
                Some(b'/') => '/',
                Some(b'b') => '\u{8}',
                Some(b'f') => '\u{c}',
                Some(b'n') => '\n',
                Some(b'r') => '\r',
                Some(b't') => '\t',
                Some(b'u') => {
                    let high = self.hex4(at)?;
                    if (0xDC00..0xE000).contains(&high) {
                        return Err(self.fault(at, JsonSyntax::LoneSurrogate { code: high }));
                    }
                    if (0xD800..0xDC00).contains(&high) {
                        let second = self.pos;
                        let low = if self.text[second..].starts_with("\\u") {
                            self.hex4(second)?
                        } else {
                            0
                        };
                        if !(0xDC00..0xE000).contains(&low) {
                            self.pos = at;
                            return Err(self.fault(at, JsonSyntax::LoneSurrogate { code: high }));
                        }
                        let code = 0x10000 + ((high - 0xD800) << 10) + (low - 0xDC00);
                        return Ok(char::from_u32(code).unwrap_or('\u{fffd}'));
                    }
                    return Ok(char::from_u32(high).unwrap_or('\u{fffd}'));
                }
                None => {
                    return Err(self.fault(
                        at + 1,
                        JsonSyntax::UnexpectedEnd {
                            expected: Token::ClosingQuote,
                        },
                    ));
                }
                Some(_) => {
                    let found: String = self.text[at + 1..].chars().take(1).collect();
                    return Err(self.fault(at, JsonSyntax::InvalidEscape { found }));
                }
            };
            self.pos += 2;
            Ok(c)
        }

        /// `\uXXXX` at `at`: the code unit; `pos` after it.
        fn hex4(&mut self, at: usize) -> Result<u32, Fault> {
            let digits = self
                .text
                .get(at + 2..at + 6)
                .filter(|d| d.bytes().all(|b| b.is_ascii_hexdigit()));
            match digits.and_then(|d| u32::from_str_radix(d, 16).ok()) {
                Some(code) => {
                    self.pos = at + 6;
                    Ok(code)
                }
                None => {
                    let found: String = self.text[at + 1..].chars().take(5).collect();
                    Err(self.fault(at, JsonSyntax::InvalidEscape { found }))
                }
            }
        }

        fn array(&mut self, depth: usize) -> Result<Value<'a>, Fault> {
            self.pos += 1;
            let mut items = Vec::new();
            self.skip_space();
            if self.bytes.get(self.pos) == Some(&b']') {
                self.pos += 1;
                return Ok(Value::Array(items));
            }
            loop {
                self.path.push(Segment::Index(items.len()));
                let item = self.value(depth + 1)?;
                self.path.pop();
                items.push(item);
                self.skip_space();
                match self.bytes.get(self.pos) {
                    Some(b',') => self.pos += 1,
                    Some(b']') => {
                        self.pos += 1;
                        return Ok(Value::Array(items));
                    }
                    _ => return Err(self.unexpected(Token::CommaOrCloseArray)),
                }
            }
        }

        fn object(&mut self, depth: usize) -> Result<Value<'a>, Fault> {
            self.pos += 1;
            let mut members = Vec::new();
            self.skip_space();
            if self.bytes.get(self.pos) == Some(&b'}') {
                self.pos += 1;
                return Ok(Value::Object(members));
            }
            loop {
                self.skip_space();
                if self.bytes.get(self.pos) != Some(&b'"') {
                    let expected = if members.is_empty() {
                        Token::KeyOrCloseObject
                    } else {
                        Token::Key
                    };
                    return Err(self.unexpected(expected));
                }
                let key_at = self.pos;
                let key = self.string()?;
                let raw_key = &self.text[key_at + 1..self.pos - 1];
                self.skip_space();
                if self.bytes.get(self.pos) != Some(&b':') {
                    return Err(self.unexpected(Token::Colon));
                }
                self.pos += 1;
                self.path.push(Segment::Key(raw_key));
                let node = self.value(depth + 1)?;
                self.path.pop();
                members.push(Member { key, key_at, node });
                self.skip_space();
                match self.bytes.get(self.pos) {
                    Some(b',') => self.pos += 1,
                    Some(b'}') => {
                        self.pos += 1;
                        return Ok(Value::Object(members));
                    }
                    _ => return Err(self.unexpected(Token::CommaOrCloseObject)),
                }
            }
        }
    }

    /// `-? (0 | [1-9][0-9]*) (. [0-9]+)? ([eE] [+-]? [0-9]+)?`
    fn is_json_number(b: &[u8]) -> bool {
        let mut i = 0;
        let digits = |i: &mut usize| {
            let start = *i;
            while b.get(*i).is_some_and(u8::is_ascii_digit) {
                *i += 1;
            }
            *i > start
        };
        if b.get(i) == Some(&b'-') {
            i += 1;
        }
        match b.get(i) {
            Some(b'0') => i += 1,
            Some(b'1'..=b'9') => {
                digits(&mut i);
            }
            _ => return false,
        }
        if b.get(i) == Some(&b'.') {
            i += 1;
            if !digits(&mut i) {
                return false;
            }
        }
        if matches!(b.get(i), Some(b'e' | b'E')) {
            i += 1;
            if matches!(b.get(i), Some(b'+' | b'-')) {
                i += 1;
            }
            if !digits(&mut i) {
                return false;
            }
        }
        i == b.len()
    }
}

// ---------------------------------------------------------------------------------------------
// Double-double arithmetic (about 106 bits), for exact degrees ↔ radians

mod dd {
    /// hi + lo with |lo| ≤ ulp(hi)/2.
    #[derive(Debug, Clone, Copy)]
    pub(super) struct Dd {
        pub hi: f64,
        pub lo: f64,
    }

    impl From<f64> for Dd {
        fn from(hi: f64) -> Self {
            Self { hi, lo: 0.0 }
        }
    }

    impl Dd {
        pub fn to_f64(self) -> f64 {
            self.hi + self.lo
        }
    }

    /// π/180 to 106 bits.
    pub(super) const PI_OVER_180: Dd = Dd {
        hi: 0.017_453_292_519_943_295,
        lo: 2.948_652_270_870_168_7e-19,
    };
    /// 180/π to 106 bits.
    pub(super) const C180_OVER_PI: Dd = Dd {
        hi: 57.295_779_513_082_32,
        lo: -1.987_849_567_057_628_3e-15,
    };

    fn quick_two_sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        Dd {
            hi: s,
            lo: b - (s - a),
        }
    }

    fn two_sum(a: f64, b: f64) -> Dd {
        let s = a + b;
        let bb = s - a;
        Dd {
            hi: s,
            lo: (a - (s - bb)) + (b - bb),
        }
    }

    fn two_prod(a: f64, b: f64) -> Dd {
        let p = a * b;
        Dd {
            hi: p,
            lo: a.mul_add(b, -p),
        }
    }

    pub(super) fn mul(a: Dd, b: Dd) -> Dd {
        let p = two_prod(a.hi, b.hi);
        quick_two_sum(p.hi, p.lo + (a.hi * b.lo + a.lo * b.hi))
    }

    fn mul_f64(a: Dd, b: f64) -> Dd {
        let p = two_prod(a.hi, b);
        quick_two_sum(p.hi, p.lo + a.lo * b)
    }

    fn div_f64(a: Dd, b: f64) -> Dd {
        let q1 = a.hi / b;
        let p = two_prod(q1, b);
        let s = two_sum(a.hi, -p.hi);
        let e = s.lo - p.lo + a.lo;
        let q2 = (s.hi + e) / b;
        quick_two_sum(q1, q2)
    }

    /// A JSON number as double-double (up to 38 significant digits are used).
    pub(super) fn parse_decimal(number: &str) -> Option<Dd> {
        let (negative, body) = match number.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, number),
        };
        let (mantissa, exponent) = match body.split_once(['e', 'E']) {
            Some((m, e)) => (m, e.parse::<i32>().ok()?),
            None => (body, 0),
        };
        let mut m: u128 = 0;
        let mut used = 0;
        let mut scale = exponent;
        let mut after_point = false;
        for c in mantissa.chars() {
            match c {
                '.' => after_point = true,
                '0'..='9' => {
                    let digit = u128::from(c as u8 - b'0');
                    if m == 0 && digit == 0 {
                        // A leading zero.
                        if after_point {
                            scale -= 1;
                        }
                    } else if used < 38 {
                        m = m * 10 + digit;
                        used += 1;
                        if after_point {
                            scale -= 1;
                        }
                    } else if !after_point {
                        scale += 1;
                    }
                }
                _ => return None,
            }
        }
        let hi = m as f64;
        let lo = (m as i128 - hi as i128) as f64;
        let mut x = quick_two_sum(hi, lo);
        // 10²² is the largest power of ten that is exact in f64.
        while scale < 0 {
            let k = (-scale).min(22);
            x = div_f64(x, 10f64.powi(k));
            scale += k;
        }
        while scale > 0 {
            let k = scale.min(22);
            x = mul_f64(x, 10f64.powi(k));
            scale -= k;
        }
        if negative {
            x = Dd {
                hi: -x.hi,
                lo: -x.lo,
            };
        }
        (x.hi.is_finite() && x.lo.is_finite()).then_some(x)
    }

    /// `x` to 21 significant digits (plain decimal within 10⁻⁷…10²¹, else with an exponent);
    /// `None` where double-double has no digits to spare.
    pub(super) fn decimal_text(x: Dd) -> Option<String> {
        let negative = x.hi < 0.0;
        let (hi, lo) = if negative {
            (-x.hi, -x.lo)
        } else {
            (x.hi, x.lo)
        };
        if !(1e-300..=1e300).contains(&hi) {
            return None;
        }
        let sci = format!("{hi:.20e}");
        let (mantissa, exponent) = sci.split_once('e')?;
        let exponent: i32 = exponent.parse().ok()?;
        let mut m: i128 = mantissa.replace('.', "").parse().ok()?;
        // lo in units of the 21st digit (10^(20 − exponent) may exceed the f64 range).
        let k = 20 - exponent;
        let units = if k > 300 {
            lo * 1e300 * 10f64.powi(k - 300)
        } else {
            lo * 10f64.powi(k)
        };
        m += units.round() as i128;
        let digits = m.to_string();
        // value = digits × 10^(exponent − 20); the first digit's power of ten:
        let lead = exponent + (digits.len() as i32 - 21);
        let sign = if negative { "-" } else { "" };
        let text = if (-7..21).contains(&lead) {
            let point = lead + 1; // digits before the decimal point
            if point <= 0 {
                format!("{sign}0.{}{digits}", "0".repeat((-point) as usize))
            } else if point as usize >= digits.len() {
                format!(
                    "{sign}{digits}{}.0",
                    "0".repeat(point as usize - digits.len())
                )
            } else {
                let (int, frac) = digits.split_at(point as usize);
                format!("{sign}{int}.{frac}")
            }
        } else {
            let (first, rest) = digits.split_at(1);
            format!("{sign}{first}.{rest}e{lead}")
        };
        Some(text)
    }
}

// ---------------------------------------------------------------------------------------------
// Texts (German and English), kept together so that they can move into the catalogue.

fn token_text(token: Token, lang: Lang) -> &'static str {
    match (token, lang) {
        (Token::Value, Lang::En) => "a value",
        (Token::Value, Lang::De) => "ein Wert",
        (Token::CommaOrCloseArray, _) => "“,” / “]”",
        (Token::CommaOrCloseObject, _) => "“,” / “}”",
        (Token::Colon, _) => "“:”",
        (Token::Key, Lang::En) => "a key in double quotes",
        (Token::Key, Lang::De) => "ein Schlüssel in Anführungszeichen",
        (Token::KeyOrCloseObject, Lang::En) => "a key in double quotes or “}”",
        (Token::KeyOrCloseObject, Lang::De) => "ein Schlüssel in Anführungszeichen oder „}“",
        (Token::ClosingQuote, Lang::En) => "the closing quote",
        (Token::ClosingQuote, Lang::De) => "das schließende Anführungszeichen",
        (Token::EndOfText, Lang::En) => "the end of the text",
        (Token::EndOfText, Lang::De) => "das Textende",
    }
}

fn quote(text: &str, lang: Lang) -> String {
    match lang {
        Lang::En => format!("“{text}”"),
        Lang::De => format!("„{text}“"),
    }
}

fn char_text(c: char, lang: Lang) -> String {
    if c.is_control() || c.is_whitespace() {
        format!("U+{:04X}", u32::from(c))
    } else {
        quote(&c.to_string(), lang)
    }
}

fn syntax_sentence(error: &JsonSyntax, lang: Lang) -> String {
    let de = lang == Lang::De;
    let q = |t: &str| quote(t, lang);
    match error {
        JsonSyntax::UnexpectedEnd { expected } => {
            let expected = token_text(*expected, lang);
            if de {
                format!("der Text endet, wo {expected} erwartet wurde")
            } else {
                format!("the text ends where {expected} was expected")
            }
        }
        JsonSyntax::Unexpected { found, expected } => {
            let expected = token_text(*expected, lang);
            let found = char_text(*found, lang);
            if de {
                format!("erwartet: {expected}, gefunden {found}")
            } else {
                format!("expected {expected}, found {found}")
            }
        }
        JsonSyntax::InvalidNumber { found } => {
            if de {
                format!("{} ist keine JSON-Zahl", q(&crate::program::clip(found)))
            } else {
                format!("{} is not a JSON number", q(&crate::program::clip(found)))
            }
        }
        JsonSyntax::InvalidLiteral { found } => {
            if de {
                format!(
                    "erwartet: true, false oder null, gefunden {}",
                    q(&crate::program::clip(found))
                )
            } else {
                format!(
                    "expected true, false or null, found {}",
                    q(&crate::program::clip(found))
                )
            }
        }
        JsonSyntax::InvalidEscape { found } => {
            if de {
                format!(
                    "„\\{found}“ ist keine JSON-Escape-Folge (\\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX)"
                )
            } else {
                format!(
                    "“\\{found}” is not a JSON escape (\\\" \\\\ \\/ \\b \\f \\n \\r \\t \\uXXXX)"
                )
            }
        }
        JsonSyntax::LoneSurrogate { code } => {
            if de {
                format!("\\u{code:04X} ist eine halbe UTF-16-Ersatzfolge (ohne ihre zweite Hälfte)")
            } else {
                format!(
                    "\\u{code:04X} is half of a UTF-16 surrogate pair (the other half is missing)"
                )
            }
        }
        JsonSyntax::ControlCharacter { code } => {
            if de {
                format!(
                    "ein Steuerzeichen (U+{code:04X}) in einer Zeichenkette muss maskiert werden (z. B. \\n)"
                )
            } else {
                format!(
                    "a control character (U+{code:04X}) inside a string must be escaped (e.g. \\n)"
                )
            }
        }
        JsonSyntax::TooDeep { max } => {
            if de {
                format!("mehr als {max} Ebenen tief verschachtelt")
            } else {
                format!("nested deeper than {max} levels")
            }
        }
    }
}

fn type_text(found: JsonType, lang: Lang) -> &'static str {
    match (found, lang) {
        (JsonType::Null, _) => "null",
        (JsonType::Boolean, Lang::En) => "true/false",
        (JsonType::Boolean, Lang::De) => "true/false",
        (JsonType::Number, Lang::En) => "a number",
        (JsonType::Number, Lang::De) => "eine Zahl",
        (JsonType::String, Lang::En) => "a string",
        (JsonType::String, Lang::De) => "eine Zeichenkette",
        (JsonType::Array, Lang::En) => "an array",
        (JsonType::Array, Lang::De) => "ein Feld (Array)",
        (JsonType::Object, Lang::En) => "an object",
        (JsonType::Object, Lang::De) => "ein Objekt",
    }
}

fn expected_text(expected: Expected, lang: Lang) -> &'static str {
    match (expected, lang) {
        (Expected::Object, Lang::En) => "an object",
        (Expected::Object, Lang::De) => "ein Objekt",
        (Expected::Array, Lang::En) => "an array",
        (Expected::Array, Lang::De) => "ein Feld (Array)",
        (Expected::String, Lang::En) => "a string",
        (Expected::String, Lang::De) => "eine Zeichenkette",
        (Expected::StringOrNull, Lang::En) => "a string or null",
        (Expected::StringOrNull, Lang::De) => "eine Zeichenkette oder null",
        (Expected::Number, Lang::En) => "a number",
        (Expected::Number, Lang::De) => "eine Zahl",
        (Expected::WholeNumber, Lang::En) => "a whole number",
        (Expected::WholeNumber, Lang::De) => "eine ganze Zahl",
    }
}

fn name_problem_text(problem: NameProblem, lang: Lang) -> String {
    match (problem, lang) {
        (NameProblem::Empty, Lang::En) => {
            format!("is empty (a name has 1…{MAX_NAME_CHARS} characters, or is null for none)")
        }
        (NameProblem::Empty, Lang::De) => {
            format!("ist leer (ein Name hat 1…{MAX_NAME_CHARS} Zeichen, oder null für keinen)")
        }
        (NameProblem::TooLong { chars }, Lang::En) => {
            format!("has {chars} characters, more than {MAX_NAME_CHARS}")
        }
        (NameProblem::TooLong { chars }, Lang::De) => {
            format!("hat {chars} Zeichen, mehr als {MAX_NAME_CHARS}")
        }
        (NameProblem::OnlySpaces, Lang::En) => "is only spaces".into(),
        (NameProblem::OnlySpaces, Lang::De) => "besteht nur aus Leerzeichen".into(),
        (NameProblem::OuterSpaces, Lang::En) => "begins or ends with a space".into(),
        (NameProblem::OuterSpaces, Lang::De) => "beginnt oder endet mit einem Leerzeichen".into(),
        (NameProblem::ControlCharacter, Lang::En) => "contains a control character".into(),
        (NameProblem::ControlCharacter, Lang::De) => "enthält ein Steuerzeichen".into(),
        (NameProblem::BareNumber, Lang::En) => {
            "is only digits, which would read as a position number".into()
        }
        (NameProblem::BareNumber, Lang::De) => {
            "besteht nur aus Ziffern und läse sich wie eine Positionsnummer".into()
        }
    }
}

impl Place {
    /// Where, as a phrase: `positions[2].joints_deg[1] (JSON line 14, column 38)`, `line 30,
    /// column 7`, `row 4, column 1`.
    pub fn text(&self, lang: Lang) -> String {
        match (self, lang) {
            (Self::Json { path, line, column }, Lang::En) => {
                let what = if path.is_empty() {
                    "the document"
                } else {
                    path
                };
                format!("{what} (JSON line {line}, column {column})")
            }
            (Self::Json { path, line, column }, Lang::De) => {
                let what = if path.is_empty() {
                    "das Dokument"
                } else {
                    path
                };
                format!("{what} (JSON-Zeile {line}, Spalte {column})")
            }
            (
                Self::Listing {
                    line: Some(l),
                    column,
                    ..
                },
                Lang::En,
            ) => {
                format!("line {l}, column {column}")
            }
            (
                Self::Listing {
                    line: Some(l),
                    column,
                    ..
                },
                Lang::De,
            ) => {
                format!("Zeile {l}, Spalte {column}")
            }
            (
                Self::Listing {
                    row,
                    line: None,
                    column,
                },
                Lang::En,
            ) => {
                format!("row {}, column {column}", row + 1)
            }
            (
                Self::Listing {
                    row,
                    line: None,
                    column,
                },
                Lang::De,
            ) => {
                format!("Textzeile {}, Spalte {column}", row + 1)
            }
        }
    }
}

impl DocumentErrorKind {
    /// What is wrong, without the place (a program line's error names its own line and column).
    pub fn sentence(&self, lang: Lang) -> String {
        let de = lang == Lang::De;
        let q = |t: &str| quote(t, lang);
        match self {
            Self::Syntax { error } => {
                if de {
                    format!("JSON-Syntaxfehler: {}", syntax_sentence(error, lang))
                } else {
                    format!("JSON syntax error: {}", syntax_sentence(error, lang))
                }
            }
            Self::DuplicateKey { key } => {
                if de {
                    format!("das Feld {} kommt zweimal vor", q(key))
                } else {
                    format!("the field {} appears twice", q(key))
                }
            }
            Self::WrongType { expected, found } => {
                let (expected, found) = (expected_text(*expected, lang), type_text(*found, lang));
                if de {
                    format!("erwartet: {expected}, gefunden {found}")
                } else {
                    format!("expected {expected}, found {found}")
                }
            }
            Self::MissingField { field } => {
                if de {
                    format!("das Feld {} fehlt", q(field))
                } else {
                    format!("the field {} is missing", q(field))
                }
            }
            Self::UnknownField { field, known } => {
                let known = known.join(", ");
                if de {
                    format!("unbekanntes Feld {} (die Felder hier: {known})", q(field))
                } else {
                    format!("unknown field {} (the fields here are {known})", q(field))
                }
            }
            Self::WrongFormat { found } => {
                if de {
                    format!(
                        "kein RM-501-Teachbox-Dokument: format ist {}, erwartet {}",
                        q(found),
                        q(FORMAT_NAME)
                    )
                } else {
                    format!(
                        "not an RM-501 Teachbox document: format is {}, expected {}",
                        q(found),
                        q(FORMAT_NAME)
                    )
                }
            }
            Self::NewerVersion { version } => {
                if de {
                    format!(
                        "dieses Dokument hat Version {version}, geschrieben von einer neueren RM-501 Teachbox; diese liest Version {FORMAT_VERSION}"
                    )
                } else {
                    format!(
                        "this document is version {version}, written by a newer RM-501 Teachbox; this one reads version {FORMAT_VERSION}"
                    )
                }
            }
            Self::BadVersion { found } => {
                if de {
                    format!(
                        "erwartet: eine Versionsnummer 1…{FORMAT_VERSION} (ganze Zahl), gefunden {}",
                        q(found)
                    )
                } else {
                    format!(
                        "expected a version number 1…{FORMAT_VERSION} (a whole number), found {}",
                        q(found)
                    )
                }
            }
            Self::NumberTooLarge { found } => {
                if de {
                    format!("{} ist zu groß für eine 64-Bit-Gleitkommazahl", q(found))
                } else {
                    format!(
                        "{} is too large for a 64-bit floating-point number",
                        q(found)
                    )
                }
            }
            Self::BadToolLength { value } => {
                if de {
                    format!(
                        "die Werkzeuglänge muss größer als 0 und höchstens {MAX_TOOL_MM} mm sein, gefunden {value}"
                    )
                } else {
                    format!(
                        "the tool length must be greater than 0 and at most {MAX_TOOL_MM} mm, found {value}"
                    )
                }
            }
            Self::PositionNumber { found } => {
                if de {
                    format!(
                        "erwartet: eine Positionsnummer {MIN_POSITION}…{MAX_POSITION} (ganze Zahl), gefunden {}",
                        q(found)
                    )
                } else {
                    format!(
                        "expected a position number {MIN_POSITION}…{MAX_POSITION} (a whole number), found {}",
                        q(found)
                    )
                }
            }
            Self::DuplicatePositionNumber { number, first } => {
                let first = first.text(lang);
                if de {
                    format!("Position {number} ist zweimal definiert (zuerst bei {first})")
                } else {
                    format!("position {number} is defined twice (first at {first})")
                }
            }
            Self::BadName { name, problem } => {
                let problem = name_problem_text(*problem, lang);
                if de {
                    format!("der Name {} {problem}", q(name))
                } else {
                    format!("the name {} {problem}", q(name))
                }
            }
            Self::DuplicateName { name, first } => {
                let first = first.text(lang);
                if de {
                    format!(
                        "der Name {} kommt zweimal vor (zuerst bei {first})",
                        q(name)
                    )
                } else {
                    format!("the name {} is used twice (first at {first})", q(name))
                }
            }
            Self::JointCount { found } => {
                if de {
                    format!(
                        "joints_deg braucht {JOINT_COUNT} Zahlen (θ1…θ5 in Grad), gefunden {found}"
                    )
                } else {
                    format!(
                        "joints_deg needs {JOINT_COUNT} numbers (θ1…θ5 in degrees), found {found}"
                    )
                }
            }
            Self::JointOutOfLimit { limit } => limit_sentence(limit, lang),
            Self::ProgramLine { error } => error.kind.sentence(lang),
            Self::UnnumberedCommand { command } => {
                if de {
                    format!(
                        "{} braucht eine Zeilennummer: nur TL- und PD-Zeilen stehen ohne Nummer, vor der ersten nummerierten Zeile",
                        q(command)
                    )
                } else {
                    format!(
                        "{} needs a line number: only TL and PD lines stand unnumbered, before the first numbered line",
                        q(command)
                    )
                }
            }
            Self::HeaderAfterProgram { command } => {
                if de {
                    format!(
                        "{} steht nach der ersten nummerierten Zeile: TL- und PD-Zeilen kommen vor das Programm",
                        q(command)
                    )
                } else {
                    format!(
                        "{} stands after the first numbered line: TL and PD lines come before the program",
                        q(command)
                    )
                }
            }
            Self::ToolAfterPositions => {
                if de {
                    "TL muss vor den PD-Zeilen stehen (sie werden mit seiner Werkzeuglänge umgerechnet)".into()
                } else {
                    "TL must come before the PD lines (they are converted with its tool length)"
                        .into()
                }
            }
            Self::DuplicateTool { first_row } => {
                let first = first_row + 1;
                if de {
                    format!("eine zweite TL-Zeile (die erste steht in Textzeile {first})")
                } else {
                    format!("a second TL line (the first is in row {first})")
                }
            }
            Self::PositionRefused { number, refusal } => {
                let why = refusal.reason(lang);
                if de {
                    format!("PD {number} lässt sich nicht einlernen: {why}")
                } else {
                    format!("PD {number} cannot be taught: {why}")
                }
            }
        }
    }
}

impl DocumentError {
    /// Where and why: `positions[2].joints_deg[1] (JSON line 14, column 38): J2 would be at …`.
    pub fn message(&self, lang: Lang) -> String {
        match (&self.place, &self.kind) {
            (Place::Json { .. }, DocumentErrorKind::ProgramLine { error }) => {
                format!("{}: {}", self.place.text(lang), error.message(lang))
            }
            _ => format!("{}: {}", self.place.text(lang), self.kind.sentence(lang)),
        }
    }
}

impl DocumentErrors {
    /// The first errors, "; "-joined, and how many more there are.
    pub fn message(&self, lang: Lang) -> String {
        let mut text = self
            .errors
            .iter()
            .map(|e| e.message(lang))
            .collect::<Vec<_>>()
            .join("; ");
        let more = self.total.saturating_sub(self.errors.len());
        if more > 0 {
            match lang {
                Lang::En => {
                    let _ = write!(text, " … and {more} more");
                }
                Lang::De => {
                    let _ = write!(text, " … und {more} weitere");
                }
            }
        }
        text
    }
}

impl ListingNotExpressible {
    /// Which positions a listing cannot hold, and why.
    pub fn message(&self, lang: Lang) -> String {
        let list = |numbers: &[u16]| {
            numbers
                .iter()
                .map(u16::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        };
        let reach_over: Vec<u16> = self
            .numbers
            .iter()
            .copied()
            .filter(|n| !self.rounding.contains(n))
            .collect();
        let mut parts = Vec::new();
        if !reach_over.is_empty() {
            let many = reach_over.len() != 1;
            let list = list(&reach_over);
            parts.push(match lang {
                Lang::En => format!(
                    "{} {list} cannot be written as PD x,y,z,p,r: PD describes a pose on the front waist branch (θ1 = atan2(y, x)) with the elbow the controller chooses, and {} a reach-over pose on the back branch (or the other elbow)",
                    if many { "positions" } else { "position" },
                    if many { "these are" } else { "this is" },
                ),
                Lang::De => format!(
                    "{} {list} {} sich nicht als PD x,y,z,p,r schreiben: PD beschreibt eine Stellung auf dem vorderen Ast der Drehachse (θ1 = atan2(y, x)) mit dem Ellbogen, den die Steuerung wählt, {} überkopf auf dem hinteren Ast (oder mit dem anderen Ellbogen)",
                    if many { "Positionen" } else { "Position" },
                    if many { "lassen" } else { "lässt" },
                    if many { "diese liegen" } else { "diese liegt" },
                ),
            });
        }
        if !self.rounding.is_empty() {
            let many = self.rounding.len() != 1;
            let list = list(&self.rounding);
            parts.push(match lang {
                Lang::En => format!(
                    "{} {list} cannot be written as PD x,y,z,p,r to 0.1 mm / 0.1°: the rounded numbers would not read back as {} (they lie beyond a joint range or the reach, and reading them back finds no pose within the ranges with the same numbers)",
                    if many { "positions" } else { "position" },
                    if many { "these positions" } else { "this position" },
                ),
                Lang::De => format!(
                    "{} {list} {} sich nicht auf 0,1 mm / 0,1° als PD x,y,z,p,r schreiben: die gerundeten Zahlen führen nicht auf {} zurück (sie liegen jenseits eines Gelenkbereichs oder der Reichweite, und beim Zurücklesen findet sich keine Stellung in den Bereichen mit denselben Zahlen)",
                    if many { "Positionen" } else { "Position" },
                    if many { "lassen" } else { "lässt" },
                    if many { "diese Positionen" } else { "diese Position" },
                ),
            });
        }
        let many = self.numbers.len() != 1;
        let keep = match (lang, many) {
            (Lang::En, true) => "; save the document as JSON to keep them",
            (Lang::En, false) => "; save the document as JSON to keep it",
            (Lang::De, true) => "; als JSON gespeichert bleiben sie erhalten",
            (Lang::De, false) => "; als JSON gespeichert bleibt sie erhalten",
        };
        let mut text = parts.join("; ");
        text.push_str(keep);
        text
    }
}

impl fmt::Display for DocumentError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message(Lang::En))
    }
}

impl fmt::Display for DocumentErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message(Lang::En))
    }
}

impl std::error::Error for DocumentErrors {}

impl fmt::Display for ListingNotExpressible {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message(Lang::En))
    }
}

impl std::error::Error for ListingNotExpressible {}

#[cfg(test)]
mod tests {
    use super::*;

    /// splitmix64, for a deterministic spread of angles.
    fn next(state: &mut u64) -> u64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    #[test]
    fn every_angle_survives_its_degrees_text() {
        let mut state = 7;
        let mut long = 0;
        for i in 0..200_000 {
            let rad = match i % 4 {
                // Uniform in ±π, tiny, and raw bit patterns of finite values.
                0 | 1 => ((next(&mut state) >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 6.3,
                2 => ((next(&mut state) >> 11) as f64 / (1u64 << 53) as f64) * 1e-9,
                _ => {
                    let v = f64::from_bits(next(&mut state));
                    if v.is_finite() && v.abs() < 1e6 && v.abs() > 1e-300 {
                        v
                    } else {
                        0.25
                    }
                }
            };
            let text = deg_text(rad);
            if significant_digits(&text) > F64_DIGITS {
                long += 1;
            }
            assert_eq!(
                rad_from_deg_text(&text).to_bits(),
                rad.to_bits(),
                "{rad:e} → {text}"
            );
        }
        // About one in ten needs the long form.
        assert!(long > 5_000 && long < 40_000, "{long}");
    }

    #[test]
    fn degrees_that_are_plain_numbers_read_like_from_deg() {
        for deg in [60.0, -60.0, 0.0, -0.0, 15.0, 100.0, 0.1, 123.456] {
            let text = json_number(deg);
            assert_eq!(
                rad_from_deg_text(&text).to_bits(),
                Joints::from_deg([deg; 5]).unwrap().get(0).to_bits()
            );
        }
    }

    #[test]
    fn long_decimals_are_plain_and_signed() {
        let x = dd::Dd {
            hi: -12.5,
            lo: 1e-16,
        };
        assert_eq!(dd::decimal_text(x).unwrap(), "-12.4999999999999999000");
        let back = dd::parse_decimal("-12.4999999999999999000").unwrap();
        assert_eq!(back.hi, -12.5);
        assert!((back.lo - 1e-16).abs() < 1e-30, "{back:?}");
        let tiny = dd::Dd {
            hi: 4.5e-200,
            lo: 0.0,
        };
        assert_eq!(
            dd::decimal_text(tiny).unwrap(),
            "4.50000000000000020953e-200"
        );
    }

    #[test]
    fn json_numbers_follow_the_grammar() {
        for (text, ok) in [
            ("0", true),
            ("-0", true),
            ("12.5e-3", true),
            ("1E+2", true),
            ("01", false),
            ("1.", false),
            (".5", false),
            ("+1", false),
            ("-", false),
            ("1e", false),
            ("1.5.2", false),
        ] {
            let parsed = json::parse(text);
            assert_eq!(parsed.is_ok(), ok, "{text}");
        }
    }
}
