//! The command line of `rm501`, declared with clap (derive); the help is generated from it.
//!
//! Flags take `--name=value` or `--name value`. A value may start with `-` (negative numbers such
//! as `--from -10,60,-60,-60,15`, a frame in Ada's exponent form `-4.371139E-08 …`); a value that
//! starts with `--` is the next flag, reported as a missing value. The typed value parsers below
//! check every number (NaN/∞, bounds, counts, the `--frame` forms) and return a [`ValueError`];
//! clap adds the flag and the value to the message. Nothing here panics.

use clap::builder::TypedValueParser;
use clap::error::ErrorKind;
use clap::{Args, CommandFactory, Parser, Subcommand};
use rm501_teachbox::correction::{Axis, CorrectionPolicy};
use rm501_teachbox::kinematics::JOINT_COUNT;
use rm501_teachbox::pose_jog::PoseKey;
use rm501_teachbox::teachbox::MAX_TOOL_MM;
use rm501_teachbox::workspace::MAX_TABLE_CLEARANCE_MM;
use std::ffi::{OsStr, OsString};
use std::fmt;

/// Largest accepted |joint angle| in degrees: far beyond any joint range, small enough that the
/// messages about it stay readable.
pub const MAX_ABS_ANGLE_DEG: f64 = 1e6;
/// Largest accepted |element| of `--frame` (mm for p; rotation elements are at most 1 anyway).
pub const MAX_ABS_FRAME_ELEMENT: f64 = 1e6;
/// Largest accepted |`--delta-mm`|: ten metres, far beyond the arm's reach of under a metre.
pub const MAX_DELTA_MM: f64 = 10_000.0;
/// Largest accepted |`--delta-deg`|: one full turn of the tool's pitch or roll.
pub const MAX_DELTA_DEG: f64 = 360.0;

const ABOUT: &str = "rm501 — RM-501 kinematics and the teaching box's jogs, as JSON on stdout";

const MAIN_AFTER_HELP: &str = "\
Angles in degrees: θ1 waist, θ2 elevation of the upper arm, θ3 elbow, θ4 pitch (θ2, θ3, θ4 all
\"positive up\"), θ5 roll; lengths in millimetres. Flags take --name=value or --name value;
negative numbers work in both forms (--from -10,60,-60,-60,15). `rm501 <COMMAND> --help` tells
what each subcommand prints.

Examples:
  rm501 fk --joints=0,0,0,0,0
  rm501 ik --frame \"$(rm501 fk --joints=10,60,-60,-60,15)\" --current=10,60,-60,-60,15
  rm501 jog --from=0,60,-60,-60,15 --axis=y --delta-mm=20
  rm501 jog --from=0,60,-60,-60,0 --axis=p --delta-deg=-10

Exit status:
  0  success (an ik pose with no solution too: kind \"none\")
  1  refused: {\"error\": \"…\", \"refusal\": {\"kind\": …}} on stdout, rm501: <message> on stderr
  2  bad usage: the message on stderr names the flag and what is wrong
  3  internal failure (a bug): rm501: internal error: <message> on stderr
  4  the output could not be written (full disk, closed pipe): the reason on stderr";

const FK_ABOUT: &str = "Forward kinematics (Vorwärtsrechnung): the frame of five joint angles";

const FK_AFTER_HELP: &str = "\
Prints {\"joints_deg\":[θ1,θ2,θ3,θ4,θ5], \"frame\":[[nx,ox,ax,px],[ny,oy,ay,py],[nz,oz,az,pz]],
        \"tool_mm\":D, \"within_limits\":bool, \"violation\":null|\"…\"}
The frame is computed also for joints outside their ranges; violation names the joint.
Example: rm501 fk --joints=0,0,0,0,0   → p = (595, 0, 250), a = (1, 0, 0)";

const IK_ABOUT: &str = "Inverse kinematics (Rückwärtsrechnung): every joint solution of a frame";

const IK_AFTER_HELP: &str = "\
Prints {\"kind\":\"none\"|\"one\"|\"two\"|\"reduction\",
        \"kind_task\":\"KEINE_LOESUNG\"|\"EINE_LOESUNG\"|\"ZWEI_LOESUNGEN\"|\"REDUKTIONSLUESUNG\",
        \"solutions_deg\":[[θ1,θ2,θ3,θ4,θ5]], \"within_limits\":[bool], \"settled\":[bool],
        \"reason\":null|\"…\", \"branches\", \"elbows\", \"violations\", \"position_error_mm\",
        \"rotation_error\", \"projection\", \"tool_mm\":D}
All geometric solutions are listed, in-limit first; kind counts the in-limit ones
(REDUKTIONSLUESUNG is the task's spelling of REDUKTIONSLÖSUNG).
position_error_mm / rotation_error: how far the FK of each solution is from the frame given.
An unreachable or out-of-limit pose is kind \"none\" with exit 0 and the reason.
Frames are taken to 7 significant digits (relative precision 1e-6, as Ada's FLOAT prints them):
the nearest valid 5-axis frame is solved and projection says how far the input was from it.
A frame clearly off (a⁰ not parallel to p⁰, not orthonormal) is refused: exit 1.";

const JOG_ABOUT: &str =
    "One jog: XYZ with the Δ correction (Orientierungsanpassung), or a pose key P, R, TOOL";

const JOG_AFTER_HELP: &str = "\
x|y|z (--delta-mm): the TCP along a base axis with the Δ correction. Prints α, α', the literal
Δ and the applied Δ (degrees; null where undefined), the case (normal | antiparallel |
tool_vertical | on_axis), the frames S, [RS | p_new] and S', the joint target, and the
synchronous move's duration_secs and leading_joint (null for a zero move).
p|r (--delta-deg): the tool's pitch p = θ2+θ3+θ4 or roll r = θ5 turned about the held TCP;
tool (--delta-mm): the TCP along the approach vector a. Both keep the waist θ1 and print
\"correction\": null, the frames S and the target, pose_from/pose_target (x, y, z, p, r), the
joint target and the move.
Refused (exit 1): unreachable, blocked by a joint limit, or a start outside the joint ranges.";

const FRAME_HELP: &str = "\
The 3×4 frame as `rm501 fk` prints it: [[nx,ox,ax,px],[ny,oy,ay,py],[nz,oz,az,pz]]
(a 4×4 with bottom row [0,0,0,1], or the whole JSON output of `rm501 fk`, is accepted
too); or 12 plain numbers row by row, separated by spaces, commas or semicolons (16 with
the bottom row 0 0 0 1). Numbers may be in Ada's FLOAT'Image exponent form, e.g.
' 3.717649E+02' or -4.371139E-08; |element| ≤ 1e6";

fn tool_help() -> String {
    format!("Wrist-pitch axis → TCP length in mm, 0 < D ≤ {MAX_TOOL_MM} (default 215)")
}

fn joints_help(what: &str) -> String {
    format!(
        "{what}: five joint angles in degrees, comma-separated, |angle| ≤ {MAX_ABS_ANGLE_DEG:e}"
    )
}

/// `rm501`: its subcommand.
#[derive(Debug, Parser)]
#[command(
    name = "rm501",
    version,
    about = ABOUT,
    after_help = MAIN_AFTER_HELP,
    subcommand_required = true,
    arg_required_else_help = false,
    max_term_width = 100
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// A subcommand with its flags.
#[derive(Debug, Clone, PartialEq, Subcommand)]
pub enum Command {
    #[command(about = FK_ABOUT, after_help = FK_AFTER_HELP, next_line_help = true)]
    Fk(FkArgs),
    #[command(about = IK_ABOUT, after_help = IK_AFTER_HELP, next_line_help = true)]
    Ik(IkArgs),
    #[command(about = JOG_ABOUT, after_help = JOG_AFTER_HELP, next_line_help = true)]
    Jog(JogArgs),
    #[command(about = RUN_ABOUT, after_help = RUN_AFTER_HELP, next_line_help = true)]
    Run(RunArgs),
    #[command(about = CONVERT_ABOUT, after_help = CONVERT_AFTER_HELP, next_line_help = true)]
    Convert(ConvertArgs),
}

const RUN_ABOUT: &str = "Run a document's program from home, as the pendant runs it";

const RUN_AFTER_HELP: &str = "\
The file is a document: JSON or a Movemaster listing (PD lines and numbered program lines), told
apart by content (docs/PROGRAMS.md). The program runs in the pendant's state machine from home,
each motion line a synchronous move. Prints
  {\"steps\":[{\"line\":N, \"command\":\"MO 1\", \"target_deg\":[…], \"duration_secs\":S,
             \"delta_deg\":Δ, \"case\":\"normal\"}…],   (target_deg for motion lines, delta/case for DW)
   \"output\":[{\"line\":N, \"pose\":{x_mm,y_mm,z_mm,p_deg,r_deg}}…],   (what WH reported)
   \"final_deg\":[θ1…θ5], \"total_secs\":S, \"gripper\":\"open\"|\"closed\"}
A line that stops the program: exit 1 with {\"error\":\"…\", \"line\":N, \"refusal\":{…}, \"steps\":[…]}
(a runaway GT loop ends after 10 000 executed lines). A file that does not load: exit 1 with
{\"error\":\"…\", \"place\":\"…\"}.
Example: rm501 run --file=tests/e2e/fixtures/pick-place.json";

const CONVERT_ABOUT: &str = "Convert a document between JSON and the Movemaster listing";

const CONVERT_AFTER_HELP: &str = "\
Prints the document in the other form: --to=json (every field; names kept) or --to=listing
(TL when the tool is not 215 mm, one PD n,x,y,z,p,r per position with one decimal, then the
program lines; names are not part of a listing). A reach-over position that PD cannot express
is refused (exit 1, the positions named), never changed.
Example: rm501 convert --file=tests/e2e/fixtures/pick-place.json --to=listing";

/// Flags of `rm501 run`.
#[derive(Debug, Clone, PartialEq, Args)]
pub struct RunArgs {
    #[arg(
        long,
        value_name = "FILE",
        help = "The document: JSON or a Movemaster listing"
    )]
    pub file: std::path::PathBuf,
    #[arg(
        long,
        value_name = "S",
        default_value_t = 0.02,
        value_parser = Checked(parse_dt),
        help = "Time step of the simulation, seconds (0 < S ≤ 1; the joints reached do not depend on it)"
    )]
    pub dt: f64,
    #[arg(long, help = "Indented JSON")]
    pub pretty: bool,
}

/// Flags of `rm501 convert`.
#[derive(Debug, Clone, PartialEq, Args)]
pub struct ConvertArgs {
    #[arg(
        long,
        value_name = "FILE",
        help = "The document: JSON or a Movemaster listing"
    )]
    pub file: std::path::PathBuf,
    #[arg(long, value_name = "FORM", value_parser = ["json", "listing"], help = "json or listing")]
    pub to: String,
    #[arg(long, help = "Indented JSON (for errors)")]
    pub pretty: bool,
}

/// Flags of `rm501 fk`.
#[derive(Debug, Clone, PartialEq, Args)]
pub struct FkArgs {
    #[arg(
        long,
        value_name = "θ1,θ2,θ3,θ4,θ5",
        allow_hyphen_values = true,
        value_parser = Checked(parse_joints),
        help = joints_help("The pose")
    )]
    pub joints: [f64; JOINT_COUNT],
    #[command(flatten)]
    pub common: Common,
}

/// Flags of `rm501 ik`.
#[derive(Debug, Clone, PartialEq, Args)]
pub struct IkArgs {
    #[arg(
        long,
        value_name = "FRAME",
        allow_hyphen_values = true,
        value_parser = Checked(parse_frame),
        help = FRAME_HELP
    )]
    pub frame: [[f64; 4]; 3],
    #[arg(
        long,
        value_name = "θ1,θ2,θ3,θ4,θ5",
        allow_hyphen_values = true,
        value_parser = Checked(parse_joints),
        help = format!(
            "{}.\nOrders the solutions nearest first and keeps θ1 for a reduction solution;\n\
             it never changes the kind",
            joints_help("The current joints")
        )
    )]
    pub current: Option<[f64; JOINT_COUNT]>,
    #[command(flatten)]
    pub common: Common,
}

/// Flags of `rm501 jog`: the step is `--delta-mm` or `--delta-deg` (which one fits the axis is
/// checked after parsing, [`JogArgs::request`]).
#[derive(Debug, Clone, PartialEq, Args)]
#[command(group(clap::ArgGroup::new("step").required(true).multiple(false)))]
pub struct JogArgs {
    #[arg(
        long,
        value_name = "θ1,θ2,θ3,θ4,θ5",
        allow_hyphen_values = true,
        value_parser = Checked(parse_joints),
        help = format!("{};\nit must be within the joint ranges", joints_help("The start"))
    )]
    pub from: [f64; JOINT_COUNT],
    #[arg(
        long,
        value_name = "AXIS",
        allow_hyphen_values = true,
        value_parser = Checked(parse_axis),
        help = "x, y, z: base-frame axis to move the TCP along; p, r: the tool's pitch or roll\n\
                about the TCP; tool: the TCP along the approach vector a (either case)"
    )]
    pub axis: JogAxis,
    #[arg(
        long = "delta-mm",
        value_name = "D",
        allow_hyphen_values = true,
        value_parser = Checked(parse_delta_mm),
        group = "step",
        help = format!("Signed step in millimetres for x, y, z and tool, |D| ≤ {MAX_DELTA_MM}")
    )]
    pub delta_mm: Option<f64>,
    #[arg(
        long = "delta-deg",
        value_name = "D",
        allow_hyphen_values = true,
        value_parser = Checked(parse_delta_deg),
        group = "step",
        help = format!("Signed step in degrees for p and r, |D| ≤ {MAX_DELTA_DEG}")
    )]
    pub delta_deg: Option<f64>,
    #[arg(
        long,
        value_name = "POLICY",
        default_value = "corrected",
        value_parser = Checked(parse_policy),
        help = "corrected: the Δ correction, its traps handled; literal: the task's\n\
                Δ = α − α' as written, the IK solution nearest the start on\n\
                either waist branch"
    )]
    pub correction: CorrectionPolicy,
    #[arg(
        long = "table-clearance-mm",
        value_name = "MM",
        default_value = "0",
        allow_hyphen_values = true,
        value_parser = Checked(parse_table_clearance),
        help = format!(
            "The table top as a workspace limit: a jog whose TCP or wrist would end below\n\
             z = MM (and lower than it starts) is refused, 0 ≤ MM ≤ {MAX_TABLE_CLEARANCE_MM}"
        )
    )]
    pub table_clearance_mm: f64,
    #[command(flatten)]
    pub common: Common,
}

impl JogArgs {
    /// `--table-clearance-mm` as the core's limit.
    pub fn table(&self) -> rm501_teachbox::workspace::TableLimit {
        rm501_teachbox::workspace::TableLimit {
            clearance_mm: self.table_clearance_mm,
        }
    }
}

/// What `--axis` names: a base axis (the XYZ jog) or a pose key of the teaching box.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JogAxis {
    Base(Axis),
    Pose(PoseKey),
}

impl JogAxis {
    /// The spelling of `--axis` (and of the output's `axis`): x, y, z, p, r, tool.
    pub fn name(self) -> &'static str {
        match self {
            Self::Base(axis) => axis.name(),
            Self::Pose(PoseKey::Pitch) => "p",
            Self::Pose(PoseKey::Roll) => "r",
            Self::Pose(PoseKey::Tool) => "tool",
        }
    }
}

/// A jog request with its step in the unit its axis takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JogRequest {
    /// x, y, z with `--delta-mm`.
    Xyz { axis: Axis, delta_mm: f64 },
    /// p, r with `--delta-deg`, tool with `--delta-mm`: `amount` in that unit.
    Pose { key: PoseKey, amount: f64 },
}

impl JogArgs {
    /// The request, or why the step flag does not fit the axis (a usage error).
    ///
    /// # Errors
    /// The message when `--delta-deg` is given for x, y, z or tool, or `--delta-mm` for p or r.
    pub fn request(&self) -> Result<JogRequest, String> {
        let axis = self.axis.name();
        match (self.axis, self.delta_mm, self.delta_deg) {
            (JogAxis::Base(axis), Some(delta_mm), None) => Ok(JogRequest::Xyz { axis, delta_mm }),
            (JogAxis::Pose(key), Some(amount), None) if key.step_unit_is_mm() => {
                Ok(JogRequest::Pose { key, amount })
            }
            (JogAxis::Pose(key), None, Some(amount)) if !key.step_unit_is_mm() => {
                Ok(JogRequest::Pose { key, amount })
            }
            (JogAxis::Pose(key), _, _) if !key.step_unit_is_mm() => Err(format!(
                "--axis={axis} turns the tool by degrees: give the step as --delta-deg, not --delta-mm"
            )),
            _ => Err(format!(
                "--axis={axis} moves the TCP by millimetres: give the step as --delta-mm, not --delta-deg"
            )),
        }
    }
}

/// The flags every subcommand takes.
#[derive(Debug, Clone, Copy, PartialEq, Args)]
pub struct Common {
    /// `--tool-mm`, if given (else the default geometry's tool length).
    #[arg(
        long = "tool-mm",
        value_name = "D",
        allow_hyphen_values = true,
        value_parser = Checked(parse_tool_mm),
        help = tool_help()
    )]
    pub tool_mm: Option<f64>,
    /// `--pretty`: indented JSON.
    #[arg(long, help = "Indented JSON")]
    pub pretty: bool,
}

/// How parsing the command line ended other than with a subcommand to run.
#[derive(Debug, Clone, PartialEq)]
pub enum Early {
    /// `--help`, `help`, `--version`: the text for stdout (exit 0).
    Print(String),
    /// Bad usage: clap's message for stderr (exit 2), starting with `error:`.
    Usage(String),
}

/// Parses the whole command line (program name first).
///
/// # Errors
/// [`Early::Print`] for help and version, [`Early::Usage`] for a usage error.
pub fn parse(args: impl IntoIterator<Item = OsString>) -> Result<Command, Early> {
    let args: Vec<OsString> = args.into_iter().collect();
    let error = match Cli::try_parse_from(&args) {
        Ok(cli) => match &cli.command {
            Command::Jog(jog) => match jog.request() {
                Ok(_) => return Ok(cli.command),
                Err(message) => jog_usage_error(&message),
            },
            _ => return Ok(cli.command),
        },
        Err(error) => error,
    };
    let error = match error.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => error,
        _ => help_asked(&args).unwrap_or(error),
    };
    let text = error.render().to_string();
    match error.kind() {
        ErrorKind::DisplayHelp | ErrorKind::DisplayVersion => Err(Early::Print(text)),
        _ => Err(Early::Usage(text)),
    }
}

/// A usage error of `rm501 jog` found after clap parsed it (a step flag that does not fit the
/// axis), rendered as clap renders its own: the message, the usage line, the hint.
fn jog_usage_error(message: &str) -> clap::Error {
    let mut cli = Cli::command();
    cli.build();
    match cli.find_subcommand_mut("jog") {
        Some(jog) => jog.error(ErrorKind::ArgumentConflict, message),
        None => cli.error(ErrorKind::ArgumentConflict, message),
    }
}

/// The help of the subcommand when `-h`/`--help` follows it: clap stops at the first error, so
/// without this `rm501 fk --joints=1,2 -h` would report the bad `--joints` instead of the help.
fn help_asked(args: &[OsString]) -> Option<clap::Error> {
    let subcommand = args.get(1)?;
    if !args[2..].iter().any(|a| a == "-h" || a == "--help") {
        return None;
    }
    let program = args[0].clone();
    Cli::try_parse_from([program, subcommand.clone(), "--help".into()])
        .err()
        .filter(|e| e.kind() == ErrorKind::DisplayHelp)
}

/// A typed value parser: `parse` on the value, after two checks clap's `Fn(&str)` parsers lack
/// (a value that is the next flag, a value that is not UTF-8). Each failure becomes clap's
/// "invalid value 'V' for '--flag <NAME>': <the ValueError>".
#[derive(Clone)]
struct Checked<T>(fn(&str) -> Result<T, ValueError>);

impl<T: Clone + Send + Sync + 'static> TypedValueParser for Checked<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &OsStr,
    ) -> Result<T, clap::Error> {
        let outcome = match value.to_str() {
            None => Err(ValueError::NotUnicode),
            Some(text) if text.starts_with("--") => Err(ValueError::FlagAsValue),
            Some(text) => (self.0)(text),
        };
        // clap's own `Fn(&str)` parser formats the error: the flag, the value and the reason.
        let shown = value.to_string_lossy();
        (move |_: &str| outcome.clone()).parse_ref(cmd, arg, OsStr::new(shown.as_ref()))
    }
}

/// Why a flag's value is not accepted (bad usage, exit status 2). The message leaves the flag
/// and the value to clap.
#[derive(Debug, Clone, PartialEq)]
pub enum ValueError {
    /// The word after the flag is the next flag (`--joints --pretty`).
    FlagAsValue,
    /// The value is not valid Unicode.
    NotUnicode,
    /// A list with the wrong number of entries.
    WrongCount { expected: usize, found: usize },
    /// An entry that does not parse as a number (1-based `index` within a list).
    NotANumber { index: Option<usize>, text: String },
    /// NaN or ±∞.
    NotFinite { index: Option<usize>, text: String },
    /// A number outside its allowed range.
    OutOfRange { value: f64, range: String },
    /// `--axis` other than x, y, z, p, r or tool.
    BadAxis { text: String },
    /// `--correction` other than corrected or literal.
    BadPolicy { text: String },
    /// `--frame` is not valid JSON.
    FrameJson { message: String },
    /// `--frame` is JSON of the wrong shape.
    FrameShape { message: String },
    /// `--frame` as plain numbers, but not 12 (or 16) of them.
    FrameCount { found: usize },
}

/// "entry 3 'x'" in a list, "'x'" for a single number.
struct Entry<'a>(Option<usize>, &'a str);

impl fmt::Display for Entry<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0 {
            Some(index) => write!(f, "entry {index} '{}'", self.1),
            None => write!(f, "'{}'", self.1),
        }
    }
}

impl fmt::Display for ValueError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::FlagAsValue => write!(
                f,
                "missing value (a word starting with -- is a flag, not a value)"
            ),
            Self::NotUnicode => write!(f, "not valid UTF-8"),
            Self::WrongCount { expected: 1, found } => write!(f, "expected 1 number, got {found}"),
            Self::WrongCount { expected, found } => {
                write!(
                    f,
                    "expected {expected} comma-separated numbers, got {found}"
                )
            }
            Self::NotANumber { index, text } => {
                write!(f, "{} is not a number", Entry(*index, text))
            }
            Self::NotFinite { index, text } => write!(
                f,
                "{} is not a finite number (NaN and infinity are not allowed)",
                Entry(*index, text)
            ),
            Self::OutOfRange { value, range } => {
                write!(f, "{value:?} is out of range (allowed: {range})")
            }
            Self::BadAxis { text } => write!(
                f,
                "'{text}' is not an axis (expected x, y, z, or p, r, tool for the pose keys)"
            ),
            Self::BadPolicy { text } => {
                write!(
                    f,
                    "'{text}' is not a correction policy (expected corrected or literal)"
                )
            }
            Self::FrameJson { message } => write!(f, "not valid JSON: {message}"),
            Self::FrameShape { message } => write!(
                f,
                "{message} (expected a 3×4 array [[nx,ox,ax,px],[ny,oy,ay,py],[nz,oz,az,pz]] as `rm501 fk` prints it)"
            ),
            Self::FrameCount { found } => write!(
                f,
                "got {found} number{}, expected 12 (the rows nx ox ax px, ny oy ay py, nz oz az pz, separated by spaces or commas; 16 with the bottom row 0 0 0 1) or a JSON array [[nx,ox,ax,px],[ny,oy,ay,py],[nz,oz,az,pz]]",
                if *found == 1 { "" } else { "s" }
            ),
        }
    }
}

impl std::error::Error for ValueError {}

/// One finite number; `index` is its 1-based place in a list (for the message).
fn parse_number(index: Option<usize>, text: &str) -> Result<f64, ValueError> {
    let trimmed = text.trim();
    let value: f64 = trimmed.parse().map_err(|_| ValueError::NotANumber {
        index,
        text: trimmed.to_owned(),
    })?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(ValueError::NotFinite {
            index,
            text: trimmed.to_owned(),
        })
    }
}

/// A comma-separated list of exactly `N` finite numbers (spaces around entries ignored).
fn parse_list<const N: usize>(text: &str) -> Result<[f64; N], ValueError> {
    let parts: Vec<&str> = if text.trim().is_empty() {
        Vec::new()
    } else {
        text.split(',').collect()
    };
    if parts.len() != N {
        return Err(ValueError::WrongCount {
            expected: N,
            found: parts.len(),
        });
    }
    let mut out = [0.0; N];
    for (i, part) in parts.iter().enumerate() {
        out[i] = parse_number((N > 1).then_some(i + 1), part)?;
    }
    Ok(out)
}

/// θ1…θ5 in degrees (`--joints`, `--current`, `--from`).
fn parse_joints(text: &str) -> Result<[f64; JOINT_COUNT], ValueError> {
    let joints_deg = parse_list::<JOINT_COUNT>(text)?;
    match joints_deg.iter().find(|v| v.abs() > MAX_ABS_ANGLE_DEG) {
        Some(&value) => Err(ValueError::OutOfRange {
            value,
            range: format!("|angle| ≤ {MAX_ABS_ANGLE_DEG:e}°"),
        }),
        None => Ok(joints_deg),
    }
}

/// `--tool-mm`: 0 < D ≤ [`MAX_TOOL_MM`].
fn parse_dt(text: &str) -> Result<f64, ValueError> {
    let value = parse_number(None, text)?;
    if value > 0.0 && value <= 1.0 {
        Ok(value)
    } else {
        Err(ValueError::OutOfRange {
            value,
            range: "0 < S ≤ 1 (seconds)".into(),
        })
    }
}

fn parse_tool_mm(text: &str) -> Result<f64, ValueError> {
    let [value] = parse_list::<1>(text)?;
    if value > 0.0 && value <= MAX_TOOL_MM {
        Ok(value)
    } else {
        Err(ValueError::OutOfRange {
            value,
            range: format!("0 < D ≤ {MAX_TOOL_MM}"),
        })
    }
}

/// `--delta-mm`: |D| ≤ [`MAX_DELTA_MM`].
fn parse_delta_mm(text: &str) -> Result<f64, ValueError> {
    let [value] = parse_list::<1>(text)?;
    if value.abs() <= MAX_DELTA_MM {
        Ok(value)
    } else {
        Err(ValueError::OutOfRange {
            value,
            range: format!("−{MAX_DELTA_MM} … {MAX_DELTA_MM}"),
        })
    }
}

/// `--delta-deg`: |D| ≤ [`MAX_DELTA_DEG`].
fn parse_delta_deg(text: &str) -> Result<f64, ValueError> {
    let [value] = parse_list::<1>(text)?;
    if value.abs() <= MAX_DELTA_DEG {
        Ok(value)
    } else {
        Err(ValueError::OutOfRange {
            value,
            range: format!("−{MAX_DELTA_DEG} … {MAX_DELTA_DEG}"),
        })
    }
}

/// `--axis`: x, y, z, p, r or tool, either case, spaces ignored.
fn parse_policy(text: &str) -> Result<CorrectionPolicy, ValueError> {
    CorrectionPolicy::from_name(text.trim().to_ascii_lowercase().as_str()).ok_or_else(|| {
        ValueError::BadPolicy {
            text: text.to_owned(),
        }
    })
}

/// `--table-clearance-mm`: 0 ≤ MM ≤ [`MAX_TABLE_CLEARANCE_MM`].
fn parse_table_clearance(text: &str) -> Result<f64, ValueError> {
    let value = parse_number(None, text)?;
    if (0.0..=MAX_TABLE_CLEARANCE_MM).contains(&value) {
        Ok(value)
    } else {
        Err(ValueError::OutOfRange {
            value,
            range: format!("0 … {MAX_TABLE_CLEARANCE_MM} (mm)"),
        })
    }
}

fn parse_axis(text: &str) -> Result<JogAxis, ValueError> {
    let name = text.trim().to_ascii_lowercase();
    let axis = match name.as_str() {
        "p" => Some(JogAxis::Pose(PoseKey::Pitch)),
        "r" => Some(JogAxis::Pose(PoseKey::Roll)),
        "tool" => Some(JogAxis::Pose(PoseKey::Tool)),
        other => Axis::from_name(other).map(JogAxis::Base),
    };
    axis.ok_or_else(|| ValueError::BadAxis {
        text: text.to_owned(),
    })
}

/// The 3×4 frame rows of `--frame`. Accepted forms:
/// - JSON `[[nx,ox,ax,px],[ny,oy,ay,py],[nz,oz,az,pz]]`, the task's 4×4 matrix with the bottom row
///   `[0,0,0,1]`, or the whole output of `rm501 fk` (an object with a `frame` field), so
///   `rm501 ik --frame "$(rm501 fk --joints=…)"` works;
/// - 12 plain numbers, row by row, separated by whitespace, commas or semicolons (16 with the
///   bottom row `0 0 0 1`), as an Ada program prints them with `FLOAT'Image` (` 3.717649E+02`).
///
/// JSON numbers may use the exponent form too (`3.717649E+02`, `-4.371139E-08`).
fn parse_frame(text: &str) -> Result<[[f64; 4]; 3], ValueError> {
    let text = text.trim_start_matches('\u{feff}');
    let (numbers, rows) = if text.trim_start().starts_with(['[', '{']) {
        parse_frame_json(text)?
    } else {
        parse_frame_plain(text)?
    };
    for value in numbers.iter().take(3).flatten() {
        if value.abs() > MAX_ABS_FRAME_ELEMENT {
            return Err(ValueError::OutOfRange {
                value: *value,
                range: format!("|element| ≤ {MAX_ABS_FRAME_ELEMENT:e}"),
            });
        }
    }
    if rows == 4 && numbers[3] != [0.0, 0.0, 0.0, 1.0] {
        return Err(ValueError::FrameShape {
            message: format!(
                "a 4×4 matrix needs the bottom row [0,0,0,1], got {:?}",
                numbers[3]
            ),
        });
    }
    Ok([numbers[0], numbers[1], numbers[2]])
}

/// 12 or 16 numbers row by row, separated by whitespace, commas or semicolons.
fn parse_frame_plain(text: &str) -> Result<([[f64; 4]; 4], usize), ValueError> {
    let words: Vec<&str> = text
        .split(|c: char| c.is_whitespace() || c == ',' || c == ';')
        .filter(|w| !w.is_empty())
        .collect();
    if words.len() != 12 && words.len() != 16 {
        // A lone word that is no number says more as "not a number".
        if let [word] = words[..] {
            parse_number(None, word)?;
        }
        return Err(ValueError::FrameCount { found: words.len() });
    }
    let mut numbers = [[0.0; 4]; 4];
    for (i, word) in words.iter().enumerate() {
        numbers[i / 4][i % 4] = parse_number(Some(i + 1), word)?;
    }
    Ok((numbers, words.len() / 4))
}

/// The JSON forms of `--frame`.
fn parse_frame_json(text: &str) -> Result<([[f64; 4]; 4], usize), ValueError> {
    let json: serde_json::Value =
        serde_json::from_str(text).map_err(|e| ValueError::FrameJson {
            message: e.to_string(),
        })?;
    let shape = |message: String| ValueError::FrameShape { message };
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

    fn parse_words(words: &[&str]) -> Result<Command, Early> {
        parse(
            std::iter::once("rm501")
                .chain(words.iter().copied())
                .map(OsString::from),
        )
    }

    /// The usage message of `words` (panics on anything else).
    fn usage(words: &[&str]) -> String {
        match parse_words(words) {
            Err(Early::Usage(text)) => text,
            other => panic!("{words:?}: expected a usage error, got {other:?}"),
        }
    }

    #[test]
    fn the_declaration_is_consistent() {
        Cli::command().debug_assert();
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
                "--tool-mm",
                "100",
            ][..],
            &[
                "jog",
                "--delta-mm",
                "-5",
                "--axis= y ",
                "--from",
                " -10, 60 ,-60,-60, 15",
                "--pretty",
            ][..],
        ] {
            match parse_words(words) {
                Ok(Command::Jog(JogArgs {
                    from,
                    axis,
                    delta_mm,
                    ..
                })) => {
                    assert_eq!(from, expected, "{words:?}");
                    assert_eq!(axis, JogAxis::Base(Axis::Y), "{words:?}");
                    assert_eq!(delta_mm, Some(-5.0), "{words:?}");
                }
                other => panic!("{words:?}: {other:?}"),
            }
        }
        assert_eq!(
            parse_words(&["fk", "--joints=0,0,0,0,0", "--tool-mm=100", "--pretty"]),
            Ok(Command::Fk(FkArgs {
                joints: [0.0; 5],
                common: Common {
                    tool_mm: Some(100.0),
                    pretty: true
                }
            }))
        );
    }

    #[test]
    fn the_step_flag_fits_the_axis() {
        let request = |words: &[&str]| match parse_words(words) {
            Ok(Command::Jog(jog)) => jog.request(),
            other => panic!("{words:?}: {other:?}"),
        };
        assert_eq!(
            request(&["jog", "--from=0,0,0,0,0", "--axis=p", "--delta-deg=-5"]),
            Ok(JogRequest::Pose {
                key: PoseKey::Pitch,
                amount: -5.0
            })
        );
        assert_eq!(
            request(&["jog", "--from=0,0,0,0,0", "--axis=R", "--delta-deg", "-360"]),
            Ok(JogRequest::Pose {
                key: PoseKey::Roll,
                amount: -360.0
            })
        );
        assert_eq!(
            request(&["jog", "--from=0,0,0,0,0", "--axis=tool", "--delta-mm=7"]),
            Ok(JogRequest::Pose {
                key: PoseKey::Tool,
                amount: 7.0
            })
        );
        assert_eq!(
            request(&["jog", "--from=0,0,0,0,0", "--axis=x", "--delta-mm=7"]),
            Ok(JogRequest::Xyz {
                axis: Axis::X,
                delta_mm: 7.0
            })
        );
    }

    #[test]
    fn the_value_parsers_say_what_is_wrong() {
        assert_eq!(
            parse_joints("1,2,3"),
            Err(ValueError::WrongCount {
                expected: 5,
                found: 3
            })
        );
        assert_eq!(
            parse_joints(""),
            Err(ValueError::WrongCount {
                expected: 5,
                found: 0
            })
        );
        assert_eq!(
            parse_joints("1,2,x,4,5"),
            Err(ValueError::NotANumber {
                index: Some(3),
                text: "x".into()
            })
        );
        assert_eq!(
            parse_joints("1,2,3,4,"),
            Err(ValueError::NotANumber {
                index: Some(5),
                text: "".into()
            })
        );
        assert_eq!(
            parse_joints("1,nan,3,4,5"),
            Err(ValueError::NotFinite {
                index: Some(2),
                text: "nan".into()
            })
        );
        assert!(matches!(
            parse_joints("1,2,3,4,1e7"),
            Err(ValueError::OutOfRange { value, .. }) if value == 1e7
        ));
        assert_eq!(
            parse_joints(" 1e6, -1e6,0,0,0 "),
            Ok([1e6, -1e6, 0.0, 0.0, 0.0])
        );
        assert_eq!(parse_tool_mm(&MAX_TOOL_MM.to_string()), Ok(MAX_TOOL_MM));
        for bad in ["0", "-5", "1000.0001"] {
            assert!(
                matches!(parse_tool_mm(bad), Err(ValueError::OutOfRange { .. })),
                "{bad}"
            );
        }
        assert_eq!(
            parse_tool_mm("5,6"),
            Err(ValueError::WrongCount {
                expected: 1,
                found: 2
            })
        );
        assert_eq!(
            parse_tool_mm("abc").map_err(|e| e.to_string()),
            Err("'abc' is not a number".to_owned())
        );
        assert_eq!(parse_delta_mm("-10000"), Ok(-MAX_DELTA_MM));
        assert!(matches!(
            parse_delta_mm("10000.5"),
            Err(ValueError::OutOfRange { .. })
        ));
        assert_eq!(parse_axis(" Z "), Ok(JogAxis::Base(Axis::Z)));
        assert_eq!(parse_axis("P"), Ok(JogAxis::Pose(PoseKey::Pitch)));
        assert_eq!(parse_axis("r"), Ok(JogAxis::Pose(PoseKey::Roll)));
        assert_eq!(parse_axis(" Tool"), Ok(JogAxis::Pose(PoseKey::Tool)));
        assert_eq!(
            parse_axis("t"),
            Err(ValueError::BadAxis { text: "t".into() })
        );
        assert_eq!(parse_delta_deg("-360"), Ok(-MAX_DELTA_DEG));
        assert!(matches!(
            parse_delta_deg("360.5"),
            Err(ValueError::OutOfRange { .. })
        ));
        assert_eq!(
            parse_axis("w"),
            Err(ValueError::BadAxis { text: "w".into() })
        );
    }

    #[test]
    fn usage_errors_name_the_flag_and_the_fault() {
        let cases: &[(&[&str], &[&str])] = &[
            (&[], &["requires a subcommand", "fk, ik, jog"]),
            (&["move"], &["unrecognized subcommand 'move'"]),
            (&["fk"], &["required arguments", "--joints"]),
            (&["fk", "--joints"], &["'--joints", "a value is required"]),
            (
                &["fk", "--joints", "--tool-mm=5"],
                &["'--joints", "'--tool-mm=5'", "missing value"],
            ),
            (
                &["fk", "--joints=1,2,3,4,5", "--joints=1,2,3,4,5"],
                &["'--joints", "cannot be used multiple times"],
            ),
            (
                &["fk", "--joints=1,2,3"],
                &[
                    "invalid value '1,2,3' for '--joints",
                    "expected 5 comma-separated numbers, got 3",
                ],
            ),
            (
                &["fk", "--joints=1,2,3,4,5", "--pretty=1"],
                &["unexpected value '1' for '--pretty'"],
            ),
            (
                &["fk", "--joints=1,2,3,4,5", "--angles=1"],
                &["unexpected argument '--angles'"],
            ),
            (
                &["ik", "--frame=0 0 1 595 0 -1 0 0 1 0 0 x"],
                &["'--frame", "entry 12 'x' is not a number"],
            ),
            (
                &["ik", "--frame=[[0,0,1,595]]", "--current=1,2"],
                &["'--frame", "1 rows, expected 3"],
            ),
            (
                &["jog", "--from=0,0,0,0,0", "--axis=w", "--delta-mm=1"],
                &["'--axis", "'w' is not an axis"],
            ),
            (
                &["jog", "--from=0,0,0,0,0", "--axis=x", "--delta-mm=2e4"],
                &["'--delta-mm", "20000.0 is out of range"],
            ),
            (
                &["jog", "--from=0,0,0,0,0", "--axis=p", "--delta-deg=400"],
                &["'--delta-deg", "400.0 is out of range"],
            ),
            (
                &["jog", "--from=0,0,0,0,0", "--axis=p", "--delta-mm=1"],
                &[
                    "--axis=p",
                    "--delta-deg, not --delta-mm",
                    "Usage: rm501 jog",
                ],
            ),
            (
                &["jog", "--from=0,0,0,0,0", "--axis=r", "--delta-mm=1"],
                &["--axis=r", "--delta-deg, not --delta-mm"],
            ),
            (
                &["jog", "--from=0,0,0,0,0", "--axis=tool", "--delta-deg=1"],
                &["--axis=tool", "--delta-mm, not --delta-deg"],
            ),
            (
                &["jog", "--from=0,0,0,0,0", "--axis=z", "--delta-deg=1"],
                &["--axis=z", "--delta-mm, not --delta-deg"],
            ),
            (
                &["jog", "--from=0,0,0,0,0", "--axis=p"],
                &["required arguments", "--delta-mm", "--delta-deg"],
            ),
            (
                &[
                    "jog",
                    "--from=0,0,0,0,0",
                    "--axis=p",
                    "--delta-deg=1",
                    "--delta-mm=1",
                ],
                &["'--delta-deg <D>' cannot be used with '--delta-mm <D>'"],
            ),
        ];
        for (words, needles) in cases {
            let text = usage(words);
            assert!(text.starts_with("error: "), "{words:?}: {text}");
            for needle in *needles {
                assert!(text.contains(needle), "{words:?}: {needle:?} not in {text}");
            }
        }
    }

    #[cfg(unix)]
    #[test]
    fn a_value_that_is_not_utf8_names_its_flag() {
        use std::os::unix::ffi::OsStringExt;
        let words = [
            OsString::from("rm501"),
            OsString::from("fk"),
            OsString::from_vec(b"--joints=\xff,0,0,0,0".to_vec()),
        ];
        match parse(words) {
            Err(Early::Usage(text)) => {
                assert!(
                    text.contains("'--joints") && text.contains("UTF-8"),
                    "{text}"
                );
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn help_and_version_are_printed() {
        for words in [
            &["--help"][..],
            &["-h"],
            &["help"],
            &["fk", "--help"],
            &["ik", "-h"],
            &["help", "jog"],
            // Help wins over a bad value before it, and over a value taken for a flag.
            &["fk", "--joints=1,2", "-h"],
            &["jog", "--from", "--help"],
        ] {
            assert!(
                matches!(parse_words(words), Err(Early::Print(text)) if text.contains("Usage: rm501")),
                "{words:?}"
            );
        }
        assert_eq!(
            parse_words(&["--version"]),
            Err(Early::Print(format!(
                "rm501 {}\n",
                env!("CARGO_PKG_VERSION")
            )))
        );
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
            // The whole output of `rm501 fk`.
            "{\"joints_deg\":[0,0,0,0,0],\"frame\":[[0,0,1,371.7649],[-4.371139e-8,-1,0,0],[1,-4.371139e-8,0,250]]}",
        ] {
            assert_eq!(parse_frame(text), Ok(expected), "{text:?}");
        }
        // A value starting with '-' after `--frame VALUE`.
        let words = [
            "ik",
            "--frame",
            "-4.371139e-8 -1 0 0  0 0 1 371.7649  1 0 0 250",
        ];
        assert!(
            matches!(parse_words(&words), Ok(Command::Ik(_))),
            "{words:?}"
        );
        assert_eq!(
            parse_frame("1 2 3"),
            Err(ValueError::FrameCount { found: 3 })
        );
        assert_eq!(
            parse_frame("0 0 1 595 0 -1 0 0 1 0 0 x"),
            Err(ValueError::NotANumber {
                index: Some(12),
                text: "x".into()
            })
        );
        assert!(matches!(
            parse_frame("0 0 1 595 0 -1 0 0 1 0 0 250 0 0 1 1"),
            Err(ValueError::FrameShape { .. })
        ));
        assert!(matches!(
            parse_frame("0 0 1 595 0 -1 0 0 1 0 0 NaN"),
            Err(ValueError::NotFinite {
                index: Some(12),
                ..
            })
        ));
        assert!(matches!(
            parse_frame("[[0,0,1,1e7],[0,-1,0,0],[1,0,0,250]]"),
            Err(ValueError::OutOfRange { .. })
        ));
        assert!(matches!(
            parse_frame("[[0,0,1,595],[0,-1,0,0]"),
            Err(ValueError::FrameJson { .. })
        ));
    }
}
