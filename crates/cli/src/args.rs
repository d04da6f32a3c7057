//! Hand-written command-line parsing for `rm501` (no clap: the dependency list stays small).
//!
//! Flags take `--name=value` or `--name value`. A value may start with a single `-` (negative
//! numbers such as `--from -10,60,-60,-60,15`); a following word that starts with `--` is taken as
//! the next flag, so a missing value is reported as missing rather than swallowing the next flag.
//! Every problem is a typed [`UsageError`] that names the flag; nothing here panics.

use rm501_teachbox::correction::Axis;
use rm501_teachbox::kinematics::JOINT_COUNT;
use std::ffi::OsString;
use std::fmt;

/// Largest accepted `--tool-mm` (a tool a metre long is already far beyond the RM-501's payload).
pub const MAX_TOOL_MM: f64 = 1000.0;
/// Largest accepted |joint angle| in degrees: far beyond any joint range, small enough that the
/// messages about it stay readable.
pub const MAX_ABS_ANGLE_DEG: f64 = 1e6;
/// Largest accepted |element| of `--frame` (mm for p; rotation elements are at most 1 anyway).
pub const MAX_ABS_FRAME_ELEMENT: f64 = 1e6;
/// Largest accepted |`--delta-mm`|: ten metres, far beyond the arm's reach of under a metre.
pub const MAX_DELTA_MM: f64 = 10_000.0;

/// A subcommand of `rm501`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Subcommand {
    Fk,
    Ik,
    Jog,
}

impl Subcommand {
    /// The name typed on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Self::Fk => "fk",
            Self::Ik => "ik",
            Self::Jog => "jog",
        }
    }

    /// The subcommand named `name`, if any.
    pub fn from_name(name: &str) -> Option<Self> {
        match name {
            "fk" => Some(Self::Fk),
            "ik" => Some(Self::Ik),
            "jog" => Some(Self::Jog),
            _ => None,
        }
    }

    /// The flags this subcommand accepts (each takes a value, except `--pretty`).
    fn flags(self) -> &'static [&'static str] {
        match self {
            Self::Fk => &["joints", "tool-mm", "pretty"],
            Self::Ik => &["frame", "current", "tool-mm", "pretty"],
            Self::Jog => &["from", "axis", "delta-mm", "tool-mm", "pretty"],
        }
    }
}

/// Flags that are switches (take no value).
const SWITCHES: &[&str] = &["pretty"];

/// A command-line problem (exit status 2). Every variant names what was wrong.
#[derive(Debug, Clone, PartialEq)]
pub enum UsageError {
    /// No subcommand was given.
    NoSubcommand,
    /// The first word is not `fk`, `ik`, `jog` or a global flag.
    UnknownSubcommand { name: String },
    /// A flag the subcommand does not know.
    UnknownFlag {
        subcommand: Subcommand,
        flag: String,
    },
    /// A word that is not a flag.
    UnexpectedArgument {
        subcommand: Option<Subcommand>,
        argument: String,
    },
    /// A required flag is absent.
    MissingFlag {
        subcommand: Subcommand,
        flag: &'static str,
    },
    /// A flag without its value.
    MissingValue { flag: &'static str },
    /// A switch given a value (`--pretty=yes`).
    UnexpectedValue { flag: &'static str },
    /// The same flag twice.
    DuplicateFlag { flag: &'static str },
    /// An argument is not valid Unicode.
    NotUnicode { argument: String },
    /// A list with the wrong number of entries.
    WrongCount {
        flag: &'static str,
        expected: usize,
        found: usize,
    },
    /// An entry that does not parse as a number (1-based `index` within the list).
    NotANumber {
        flag: &'static str,
        index: usize,
        text: String,
    },
    /// NaN or ±∞.
    NotFinite {
        flag: &'static str,
        index: usize,
        text: String,
    },
    /// A number outside its allowed range.
    OutOfRange {
        flag: &'static str,
        value: f64,
        range: &'static str,
    },
    /// `--axis` other than x, y or z.
    BadAxis { text: String },
    /// `--frame` is not valid JSON.
    FrameJson { message: String },
    /// `--frame` is JSON of the wrong shape.
    FrameShape { message: String },
    /// `--frame` as plain numbers, but not 12 (or 16) of them.
    FrameCount { found: usize },
}

impl fmt::Display for UsageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::NoSubcommand => write!(f, "no subcommand given (expected fk, ik or jog)"),
            Self::UnknownSubcommand { name } => {
                write!(f, "unknown subcommand '{name}' (expected fk, ik or jog)")
            }
            Self::UnknownFlag { subcommand, flag } => {
                let known: Vec<String> = subcommand
                    .flags()
                    .iter()
                    .map(|n| format!("--{n}"))
                    .collect();
                write!(
                    f,
                    "{}: unknown flag '{flag}' (known: {})",
                    subcommand.name(),
                    known.join(", ")
                )
            }
            Self::UnexpectedArgument {
                subcommand: Some(s),
                argument,
            } => {
                write!(
                    f,
                    "{}: unexpected argument '{argument}' (values go with a flag, e.g. --name=value)",
                    s.name()
                )
            }
            Self::UnexpectedArgument {
                subcommand: None,
                argument,
            } => {
                write!(f, "unexpected argument '{argument}'")
            }
            Self::MissingFlag { subcommand, flag } => {
                write!(f, "{}: missing required flag --{flag}", subcommand.name())
            }
            Self::MissingValue { flag } => write!(f, "--{flag}: missing value"),
            Self::UnexpectedValue { flag } => write!(f, "--{flag}: takes no value"),
            Self::DuplicateFlag { flag } => write!(f, "--{flag}: given more than once"),
            Self::NotUnicode { argument } => write!(f, "argument '{argument}' is not valid UTF-8"),
            Self::WrongCount {
                flag,
                expected,
                found,
            } => {
                write!(
                    f,
                    "--{flag}: expected {expected} comma-separated numbers, got {found}"
                )
            }
            Self::NotANumber { flag, index, text } => {
                write!(f, "--{flag}: entry {index} '{text}' is not a number")
            }
            Self::NotFinite { flag, index, text } => {
                write!(
                    f,
                    "--{flag}: entry {index} '{text}' is not a finite number (NaN and infinity are not allowed)"
                )
            }
            Self::OutOfRange { flag, value, range } => {
                write!(f, "--{flag}: {value:?} is out of range (allowed: {range})")
            }
            Self::BadAxis { text } => {
                write!(f, "--axis: '{text}' is not an axis (expected x, y or z)")
            }
            Self::FrameJson { message } => write!(f, "--frame: not valid JSON: {message}"),
            Self::FrameShape { message } => write!(
                f,
                "--frame: {message} (expected a 3×4 array [[nx,ox,ax,px],[ny,oy,ay,py],[nz,oz,az,pz]] as `rm501 fk` prints it)"
            ),
            Self::FrameCount { found } => write!(
                f,
                "--frame: got {found} number{}, expected 12 (the rows nx ox ax px, ny oy ay py, nz oz az pz, separated by spaces or commas; 16 with the bottom row 0 0 0 1) or a JSON array [[nx,ox,ax,px],[ny,oy,ay,py],[nz,oz,az,pz]]",
                if *found == 1 { "" } else { "s" }
            ),
        }
    }
}

impl std::error::Error for UsageError {}

/// What the command line asks for.
#[derive(Debug, Clone, PartialEq)]
pub enum Invocation {
    /// `--help`: the tool's help, or a subcommand's.
    Help(Option<Subcommand>),
    /// `--version`.
    Version,
    /// A subcommand with its parsed flags.
    Run(Request),
}

/// Common output settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Common {
    /// `--tool-mm`, if given (else the default geometry's tool length).
    pub tool_mm: Option<f64>,
    /// `--pretty`: indented JSON.
    pub pretty: bool,
}

/// A parsed subcommand.
#[derive(Debug, Clone, PartialEq)]
pub enum Request {
    Fk {
        joints_deg: [f64; JOINT_COUNT],
        common: Common,
    },
    Ik {
        frame_rows: [[f64; 4]; 3],
        current_deg: Option<[f64; JOINT_COUNT]>,
        common: Common,
    },
    Jog {
        from_deg: [f64; JOINT_COUNT],
        axis: Axis,
        delta_mm: f64,
        common: Common,
    },
}

/// Parses the arguments after the program name.
///
/// # Errors
/// The first [`UsageError`] found.
pub fn parse(args: impl IntoIterator<Item = OsString>) -> Result<Invocation, UsageError> {
    let args: Vec<String> = args
        .into_iter()
        .map(|a| {
            a.into_string().map_err(|bad| UsageError::NotUnicode {
                argument: bad.to_string_lossy().into_owned(),
            })
        })
        .collect::<Result<_, _>>()?;
    let Some((first, rest)) = args.split_first() else {
        return Err(UsageError::NoSubcommand);
    };
    match first.as_str() {
        "-h" | "--help" | "help" => {
            // `rm501 --help jog` and `rm501 help jog` show the subcommand's help.
            let topic = rest.first().and_then(|name| Subcommand::from_name(name));
            return Ok(Invocation::Help(topic));
        }
        "-V" | "--version" => return Ok(Invocation::Version),
        _ => {}
    }
    let Some(subcommand) = Subcommand::from_name(first) else {
        return Err(if first.starts_with('-') {
            UsageError::UnexpectedArgument {
                subcommand: None,
                argument: first.clone(),
            }
        } else {
            UsageError::UnknownSubcommand {
                name: first.clone(),
            }
        });
    };
    if rest.iter().any(|a| a == "-h" || a == "--help") {
        return Ok(Invocation::Help(Some(subcommand)));
    }
    let flags = Flags::collect(subcommand, rest)?;
    let common = Common {
        tool_mm: flags.get("tool-mm").map(parse_tool_mm).transpose()?,
        pretty: flags.has("pretty"),
    };
    let request = match subcommand {
        Subcommand::Fk => Request::Fk {
            joints_deg: parse_joints("joints", flags.require("joints")?)?,
            common,
        },
        Subcommand::Ik => Request::Ik {
            frame_rows: parse_frame(flags.require("frame")?)?,
            current_deg: flags
                .get("current")
                .map(|c| parse_joints("current", c))
                .transpose()?,
            common,
        },
        Subcommand::Jog => Request::Jog {
            from_deg: parse_joints("from", flags.require("from")?)?,
            axis: parse_axis(flags.require("axis")?)?,
            delta_mm: parse_delta_mm(flags.require("delta-mm")?)?,
            common,
        },
    };
    Ok(Invocation::Run(request))
}

/// The flags of one subcommand, as (name, value) pairs; switches have an empty value.
struct Flags {
    subcommand: Subcommand,
    values: Vec<(&'static str, String)>,
}

impl Flags {
    fn collect(subcommand: Subcommand, args: &[String]) -> Result<Self, UsageError> {
        let mut values: Vec<(&'static str, String)> = Vec::new();
        let mut words = args.iter();
        while let Some(word) = words.next() {
            let Some(body) = word.strip_prefix("--") else {
                return Err(UsageError::UnexpectedArgument {
                    subcommand: Some(subcommand),
                    argument: word.clone(),
                });
            };
            let (name, inline_value) = match body.split_once('=') {
                Some((n, v)) => (n, Some(v.to_owned())),
                None => (body, None),
            };
            let Some(&flag) = subcommand.flags().iter().find(|&&known| known == name) else {
                return Err(UsageError::UnknownFlag {
                    subcommand,
                    flag: format!("--{name}"),
                });
            };
            if values.iter().any(|(seen, _)| *seen == flag) {
                return Err(UsageError::DuplicateFlag { flag });
            }
            let value = if SWITCHES.contains(&flag) {
                if inline_value.is_some() {
                    return Err(UsageError::UnexpectedValue { flag });
                }
                String::new()
            } else if let Some(v) = inline_value {
                v
            } else {
                match words.as_slice().first() {
                    Some(next) if !next.starts_with("--") => {
                        let v = next.clone();
                        words.next();
                        v
                    }
                    _ => return Err(UsageError::MissingValue { flag }),
                }
            };
            values.push((flag, value));
        }
        Ok(Self { subcommand, values })
    }

    fn get(&self, flag: &str) -> Option<&str> {
        self.values
            .iter()
            .find(|(name, _)| *name == flag)
            .map(|(_, v)| v.as_str())
    }

    fn has(&self, flag: &str) -> bool {
        self.get(flag).is_some()
    }

    fn require(&self, flag: &'static str) -> Result<&str, UsageError> {
        self.get(flag).ok_or(UsageError::MissingFlag {
            subcommand: self.subcommand,
            flag,
        })
    }
}

/// One finite number; `index` is 1-based within its list (for the message).
fn parse_number(flag: &'static str, index: usize, text: &str) -> Result<f64, UsageError> {
    let trimmed = text.trim();
    let value: f64 = trimmed.parse().map_err(|_| UsageError::NotANumber {
        flag,
        index,
        text: trimmed.to_owned(),
    })?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(UsageError::NotFinite {
            flag,
            index,
            text: trimmed.to_owned(),
        })
    }
}

/// A comma-separated list of exactly `N` finite numbers.
fn parse_list<const N: usize>(flag: &'static str, text: &str) -> Result<[f64; N], UsageError> {
    let parts: Vec<&str> = if text.trim().is_empty() {
        Vec::new()
    } else {
        text.split(',').collect()
    };
    if parts.len() != N {
        return Err(UsageError::WrongCount {
            flag,
            expected: N,
            found: parts.len(),
        });
    }
    let mut out = [0.0; N];
    for (i, part) in parts.iter().enumerate() {
        out[i] = parse_number(flag, i + 1, part)?;
    }
    Ok(out)
}

/// θ1…θ5 in degrees.
fn parse_joints(flag: &'static str, text: &str) -> Result<[f64; JOINT_COUNT], UsageError> {
    let joints_deg = parse_list::<JOINT_COUNT>(flag, text)?;
    match joints_deg.iter().find(|v| v.abs() > MAX_ABS_ANGLE_DEG) {
        Some(&value) => Err(UsageError::OutOfRange {
            flag,
            value,
            range: "|angle| ≤ 1e6°",
        }),
        None => Ok(joints_deg),
    }
}

fn parse_tool_mm(text: &str) -> Result<f64, UsageError> {
    let [value] = parse_list::<1>("tool-mm", text)?;
    if value > 0.0 && value <= MAX_TOOL_MM {
        Ok(value)
    } else {
        Err(UsageError::OutOfRange {
            flag: "tool-mm",
            value,
            range: "0 < tool-mm ≤ 1000",
        })
    }
}

fn parse_delta_mm(text: &str) -> Result<f64, UsageError> {
    let [value] = parse_list::<1>("delta-mm", text)?;
    if value.abs() <= MAX_DELTA_MM {
        Ok(value)
    } else {
        Err(UsageError::OutOfRange {
            flag: "delta-mm",
            value,
            range: "−10000 … 10000",
        })
    }
}

fn parse_axis(text: &str) -> Result<Axis, UsageError> {
    match text.trim().to_ascii_lowercase().as_str() {
        "x" => Ok(Axis::X),
        "y" => Ok(Axis::Y),
        "z" => Ok(Axis::Z),
        _ => Err(UsageError::BadAxis {
            text: text.to_owned(),
        }),
    }
}

/// The 3×4 frame rows. Accepted forms:
/// - JSON `[[nx,ox,ax,px],[ny,oy,ay,py],[nz,oz,az,pz]]`, the task's 4×4 matrix with the bottom row
///   `[0,0,0,1]`, or the whole output of `rm501 fk` (an object with a `frame` field), so
///   `rm501 ik --frame "$(rm501 fk --joints=…)"` works;
/// - 12 plain numbers, row by row, separated by whitespace, commas or semicolons (16 with the
///   bottom row `0 0 0 1`), as an Ada program prints them with `FLOAT'Image` (` 3.717649E+02`).
///
/// JSON numbers may use the exponent form too (`3.717649E+02`, `-4.371139E-08`).
fn parse_frame(text: &str) -> Result<[[f64; 4]; 3], UsageError> {
    let text = text.trim_start_matches('\u{feff}');
    let (numbers, rows) = if text.trim_start().starts_with(['[', '{']) {
        parse_frame_json(text)?
    } else {
        parse_frame_plain(text)?
    };
    for value in numbers.iter().take(3).flatten() {
        if value.abs() > MAX_ABS_FRAME_ELEMENT {
            return Err(UsageError::OutOfRange {
                flag: "frame",
                value: *value,
                range: "|element| ≤ 1e6",
            });
        }
    }
    if rows == 4 && numbers[3] != [0.0, 0.0, 0.0, 1.0] {
        return Err(UsageError::FrameShape {
            message: format!(
                "a 4×4 matrix needs the bottom row [0,0,0,1], got {:?}",
                numbers[3]
            ),
        });
    }
    Ok([numbers[0], numbers[1], numbers[2]])
}

/// 12 or 16 numbers row by row, separated by whitespace, commas or semicolons.
fn parse_frame_plain(text: &str) -> Result<([[f64; 4]; 4], usize), UsageError> {
    let words: Vec<&str> = text
        .split(|c: char| c.is_whitespace() || c == ',' || c == ';')
        .filter(|w| !w.is_empty())
        .collect();
    if words.len() != 12 && words.len() != 16 {
        // A lone word that is no number says more as "not a number".
        if let [word] = words[..] {
            parse_number("frame", 1, word)?;
        }
        return Err(UsageError::FrameCount { found: words.len() });
    }
    let mut numbers = [[0.0; 4]; 4];
    for (i, word) in words.iter().enumerate() {
        numbers[i / 4][i % 4] = parse_number("frame", i + 1, word)?;
    }
    Ok((numbers, words.len() / 4))
}

/// The JSON forms of `--frame`.
fn parse_frame_json(text: &str) -> Result<([[f64; 4]; 4], usize), UsageError> {
    let json: serde_json::Value =
        serde_json::from_str(text).map_err(|e| UsageError::FrameJson {
            message: e.to_string(),
        })?;
    let shape = |message: String| UsageError::FrameShape { message };
    let rows_json = match &json {
        serde_json::Value::Object(map) => match map.get("frame") {
            Some(inner) => inner,
            None => return Err(shape("an object without a \"frame\" field".into())),
        },
        other => other,
    };
    let Some(rows) = rows_json.as_array() else {
        return Err(shape(format!(
            "expected an array of rows, got {}",
            json_kind(rows_json)
        )));
    };
    if !(rows.len() == 3 || rows.len() == 4) {
        return Err(shape(format!("{} rows, expected 3", rows.len())));
    }
    let mut numbers = [[0.0; 4]; 4];
    for (r, row) in rows.iter().enumerate() {
        let Some(cells) = row.as_array() else {
            return Err(shape(format!(
                "row {} is {}, not an array",
                r + 1,
                json_kind(row)
            )));
        };
        if cells.len() != 4 {
            return Err(shape(format!(
                "row {} has {} elements, expected 4",
                r + 1,
                cells.len()
            )));
        }
        for (c, cell) in cells.iter().enumerate() {
            // serde_json has no NaN/∞ literals, and a number too large for f64 is a parse error.
            let Some(value) = cell.as_f64().filter(|v| v.is_finite()) else {
                return Err(shape(format!(
                    "element [{}][{}] is {}, not a number",
                    r + 1,
                    c + 1,
                    json_kind(cell)
                )));
            };
            numbers[r][c] = value;
        }
    }
    Ok((numbers, rows.len()))
}

fn json_kind(value: &serde_json::Value) -> &'static str {
    match value {
        serde_json::Value::Null => "null",
        serde_json::Value::Bool(_) => "a boolean",
        serde_json::Value::Number(_) => "a number",
        serde_json::Value::String(_) => "a string",
        serde_json::Value::Array(_) => "an array",
        serde_json::Value::Object(_) => "an object",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(words: &[&str]) -> Result<Invocation, UsageError> {
        parse(words.iter().map(OsString::from))
    }

    #[test]
    fn space_and_equals_forms_and_negative_numbers() {
        let expected = [-10.0, 60.0, -60.0, -60.0, 15.0];
        for words in [
            &[
                "jog",
                "--from=-10,60,-60,-60,15",
                "--axis=y",
                "--delta-mm=-5",
            ][..],
            &[
                "jog",
                "--from",
                "-10,60,-60,-60,15",
                "--axis",
                "Y",
                "--delta-mm",
                "-5",
            ][..],
        ] {
            match run(words) {
                Ok(Invocation::Run(Request::Jog {
                    from_deg,
                    axis,
                    delta_mm,
                    ..
                })) => {
                    assert_eq!(from_deg, expected);
                    assert_eq!(axis, Axis::Y);
                    assert_eq!(delta_mm, -5.0);
                }
                other => panic!("{words:?}: {other:?}"),
            }
        }
    }

    #[test]
    fn errors_name_the_flag() {
        let cases: &[(&[&str], UsageError)] = &[
            (&[], UsageError::NoSubcommand),
            (
                &["fk", "--joints=1,2,3"],
                UsageError::WrongCount {
                    flag: "joints",
                    expected: 5,
                    found: 3,
                },
            ),
            (
                &["fk", "--joints"],
                UsageError::MissingValue { flag: "joints" },
            ),
            (
                &["fk", "--joints", "--tool-mm=5"],
                UsageError::MissingValue { flag: "joints" },
            ),
            (
                &["fk"],
                UsageError::MissingFlag {
                    subcommand: Subcommand::Fk,
                    flag: "joints",
                },
            ),
            (
                &["fk", "--joints=1,2,3,4,5", "--joints=1,2,3,4,5"],
                UsageError::DuplicateFlag { flag: "joints" },
            ),
            (
                &["fk", "--joints=1,2,x,4,5"],
                UsageError::NotANumber {
                    flag: "joints",
                    index: 3,
                    text: "x".into(),
                },
            ),
            (
                &["fk", "--joints=1,2,3,4,"],
                UsageError::NotANumber {
                    flag: "joints",
                    index: 5,
                    text: "".into(),
                },
            ),
            (
                &["fk", "--joints=1,nan,3,4,5"],
                UsageError::NotFinite {
                    flag: "joints",
                    index: 2,
                    text: "nan".into(),
                },
            ),
            (
                &["fk", "--joints=1,2,3,4,5", "--pretty=1"],
                UsageError::UnexpectedValue { flag: "pretty" },
            ),
            (
                &["jog", "--from=0,0,0,0,0", "--axis=w", "--delta-mm=1"],
                UsageError::BadAxis { text: "w".into() },
            ),
        ];
        for (words, expected) in cases {
            assert_eq!(run(words).as_ref(), Err(expected), "{words:?}");
        }
    }

    #[test]
    fn frame_forms_json_exponent_and_plain_numbers() {
        let expected = [
            [0.0, 0.0, 1.0, 371.7649],
            [-4.371139e-8, -1.0, 0.0, 0.0],
            [1.0, -4.371139e-8, 0.0, 250.0],
        ];
        for text in [
            // JSON, Ada's FLOAT'Image exponent form (leading space for the sign).
            "[[ 0.000000E+00, 0.000000E+00, 1.000000E+00, 3.717649E+02],[-4.371139E-08,-1.000000E+00, 0.000000E+00, 0.000000E+00],[ 1.000000E+00,-4.371139E-08, 0.000000E+00, 2.500000E+02]]",
            // 12 numbers row by row, as an Ada program prints them, one row a line.
            " 0.000000E+00  0.000000E+00  1.000000E+00  3.717649E+02\n-4.371139E-08 -1.000000E+00  0.000000E+00  0.000000E+00\n 1.000000E+00 -4.371139E-08  0.000000E+00  2.500000E+02\n",
            // Commas and semicolons, and the 4×4 form with its bottom row.
            "0,0,1,371.7649; -4.371139e-8,-1,0,0; 1,-4.371139e-8,0,250; 0,0,0,1",
        ] {
            assert_eq!(parse_frame(text), Ok(expected), "{text:?}");
        }
        assert_eq!(
            parse_frame("1 2 3"),
            Err(UsageError::FrameCount { found: 3 })
        );
        assert_eq!(
            parse_frame("0 0 1 595 0 -1 0 0 1 0 0 x"),
            Err(UsageError::NotANumber {
                flag: "frame",
                index: 12,
                text: "x".into()
            })
        );
        assert!(matches!(
            parse_frame("0 0 1 595 0 -1 0 0 1 0 0 250 0 0 1 1"),
            Err(UsageError::FrameShape { .. })
        ));
        assert!(matches!(
            parse_frame("0 0 1 595 0 -1 0 0 1 0 0 NaN"),
            Err(UsageError::NotFinite { index: 12, .. })
        ));
    }
}
