//! `rm501`: the command-line twin of the teachbox — forward kinematics, inverse kinematics and one
//! jog (a Δ-corrected XYZ jog, or a pose key P, R, TOOL), as JSON on stdout (the reference is
//! docs/CLI.md).
//!
//! Exit status: 0 success, 1 a refused request (`{"error": …, "refusal": …}` on stdout, the
//! message on stderr), 2 bad usage (clap's message on stderr, naming the flag), 3 an internal
//! failure (a bug: the message on stderr), 4 the output could not be written (a full disk,
//! `> /dev/full`, a closed pipe: the reason on stderr). Degrees and millimetres at this edge,
//! radians inside.
//! The command line and its help are declared in `args` (clap).

mod args;
mod program;

use args::{Command, Common, Early, FkArgs, IkArgs, JogArgs, JogAxis, JogRequest};
use rm501_teachbox::correction::{Axis, CorrectionPolicy, CorrectionReport, plan_xyz_jog_with};
use rm501_teachbox::kinematics::{
    Elbow, IkKind, IkKindTask, JOINT_COUNT, Joints, Robot, WaistBranch, affine_from_rows, forward,
    frame_rows, max_abs_difference,
};
use rm501_teachbox::motion::{JointMove, MotionLimits};
use rm501_teachbox::movemaster::{MovemasterPose, pose_of};
use rm501_teachbox::pose_jog::{PoseKey, plan_pose_jog};
use rm501_teachbox::refusal::{Lang, Quantity, Refusal};
use rm501_teachbox::teachbox::{IkReport, ProjectionReport};
use rm501_teachbox::workspace::TableLimit;
use serde::Serialize;
use std::io::Write;
use std::process::ExitCode;

/// Exit status when stdout could not be written (whatever the command's own status was).
const EXIT_OUTPUT_FAILED: u8 = 4;

fn main() -> ExitCode {
    let code = match args::parse(std::env::args_os()) {
        Ok(command) => run(&command),
        Err(Early::Print(text)) => {
            print_stdout(text.trim_end());
            ExitCode::SUCCESS
        }
        Err(Early::Usage(text)) => {
            // clap's message starts with "error:"; the prefix names the tool as refusals do.
            print_stderr(&format!("rm501: {}", text.trim_end()));
            ExitCode::from(2)
        }
    };
    match OUTPUT_FAILURE.with(std::cell::Cell::take) {
        Some(kind) => {
            print_stderr(&format!(
                "rm501: cannot write the output to stdout: {}",
                std::io::Error::from(kind)
            ));
            ExitCode::from(EXIT_OUTPUT_FAILED)
        }
        None => code,
    }
}

thread_local! {
    /// The first failure to write stdout (the exit status becomes [`EXIT_OUTPUT_FAILED`]).
    static OUTPUT_FAILURE: std::cell::Cell<Option<std::io::ErrorKind>> =
        const { std::cell::Cell::new(None) };
}

/// Runs one subcommand and prints its JSON (or its refusal).
fn run(command: &Command) -> ExitCode {
    match command {
        Command::Fk(FkArgs { joints, common }) => emit(fk(joints, common), common.pretty),
        Command::Ik(IkArgs {
            frame,
            current,
            common,
        }) => emit(ik(frame, current.as_ref(), common), common.pretty),
        Command::Jog(args @ JogArgs { from, common, .. }) => match args.request() {
            Ok(JogRequest::Xyz { axis, delta_mm }) => emit(
                jog(from, axis, delta_mm, args.correction, args.table(), common),
                common.pretty,
            ),
            Ok(JogRequest::Pose { key, amount }) => emit(
                pose_jog(from, key, amount, args.table(), common),
                common.pretty,
            ),
            // `args::parse` refused this already (a usage error).
            Err(message) => emit::<JogOutput>(Err(Failure::Internal(message)), common.pretty),
        },
        Command::Run(args) => match read_file(&args.file) {
            Ok(text) => finish(program::run(&text, args.dt, args.pretty)),
            Err(code) => code,
        },
        Command::Convert(args) => match read_file(&args.file) {
            Ok(text) => finish(program::convert(&text, args.to == "json", args.pretty)),
            Err(code) => code,
        },
    }
}

/// The file's text; a file that cannot be read is a usage error (exit 2) naming the path.
fn read_file(path: &std::path::Path) -> Result<String, ExitCode> {
    std::fs::read(path)
        .map_err(|e| {
            print_stderr(&format!("rm501: error: cannot read {}: {e}", path.display()));
            ExitCode::from(2)
        })
        .and_then(|bytes| {
            String::from_utf8(bytes).map_err(|_| {
                print_stderr(&format!(
                    "rm501: error: {} is not UTF-8 text (a document is JSON or a Movemaster listing)",
                    path.display()
                ));
                ExitCode::from(2)
            })
        })
}

/// Prints what a run or a conversion produced.
fn finish(outcome: program::Outcome) -> ExitCode {
    print_stdout(&outcome.stdout);
    if let Some(message) = &outcome.stderr {
        print_stderr(message);
    }
    ExitCode::from(outcome.code)
}

/// Why a subcommand produced no output.
enum Failure {
    /// The request was refused (exit 1).
    Refused(Refusal),
    /// Cannot happen with valid inputs; reported (exit 3) rather than panicking.
    Internal(String),
}

/// Prints the output (exit 0) or the refusal (exit 1). Fields keep their declaration order.
fn emit<T: Serialize>(outcome: Result<T, Failure>, pretty: bool) -> ExitCode {
    match outcome {
        Ok(output) => match to_json(&output, pretty) {
            Ok(text) => {
                print_stdout(&text);
                ExitCode::SUCCESS
            }
            Err(message) => internal_failure(&message),
        },
        Err(Failure::Internal(message)) => internal_failure(&message),
        Err(Failure::Refused(refusal)) => {
            let message = refusal.message(Lang::En);
            let body = RefusalOutput {
                error: &message,
                refusal: &refusal,
            };
            match to_json(&body, pretty) {
                Ok(text) => print_stdout(&text),
                Err(e) => return internal_failure(&e),
            }
            print_stderr(&format!("rm501: {message}"));
            ExitCode::from(1)
        }
    }
}

/// Output of a refused request.
#[derive(Serialize)]
struct RefusalOutput<'a> {
    /// The message, as on stderr.
    error: &'a str,
    /// The same refusal as structured data (`kind` plus its fields).
    refusal: &'a Refusal,
}

fn to_json<T: Serialize>(value: &T, pretty: bool) -> Result<String, String> {
    let text = if pretty {
        serde_json::to_string_pretty(value)
    } else {
        serde_json::to_string(value)
    };
    text.map_err(|e| e.to_string())
}

fn internal_failure(message: &str) -> ExitCode {
    print_stderr(&format!("rm501: internal error: {message}"));
    ExitCode::from(3)
}

/// Writes a line to stdout. A write that fails (a full disk, a closed pipe) is not a panic: it is
/// remembered, and the exit status is [`EXIT_OUTPUT_FAILED`] with the reason on stderr.
fn print_stdout(text: &str) {
    let mut out = std::io::stdout().lock();
    let written = writeln!(out, "{text}").and_then(|()| out.flush());
    if let Err(error) = written {
        OUTPUT_FAILURE.with(|failure| {
            if failure.get().is_none() {
                failure.set(Some(error.kind()));
            }
        });
    }
}

fn print_stderr(text: &str) {
    let _ = writeln!(std::io::stderr().lock(), "{text}");
}

fn robot_for(common: &Common) -> Robot {
    let mut robot = Robot::default();
    if let Some(tool_mm) = common.tool_mm {
        robot.geometry.tool_mm = tool_mm;
    }
    robot
}

/// Degrees from the command line → [`Joints`] (the parser already rejected NaN/∞).
fn joints_from_deg(deg: &[f64; JOINT_COUNT]) -> Result<Joints, Failure> {
    Joints::from_deg(*deg).map_err(|e| {
        Failure::Refused(Refusal::NotFinite {
            what: Quantity::Joint(e.joint),
        })
    })
}

/// Output of `rm501 fk`.
#[derive(Serialize)]
struct FkOutput {
    joints_deg: [f64; JOINT_COUNT],
    frame: [[f64; 4]; 3],
    tool_mm: f64,
    within_limits: bool,
    violation: Option<String>,
}

fn fk(joints_deg: &[f64; JOINT_COUNT], common: &Common) -> Result<FkOutput, Failure> {
    let robot = robot_for(common);
    let joints = joints_from_deg(joints_deg)?;
    let violation = robot.limits.violation(&joints);
    Ok(FkOutput {
        joints_deg: *joints_deg,
        frame: frame_rows(&forward(&robot.geometry, &joints)),
        tool_mm: robot.geometry.tool_mm,
        within_limits: violation.is_none(),
        violation: violation.map(|v| v.to_string()),
    })
}

/// Output of `rm501 ik`. The per-solution fields are arrays in the order of `solutions_deg`.
#[derive(Serialize)]
struct IkOutput {
    kind: IkKind,
    /// The kind as the task's Ada type spells it: KEINE_LOESUNG, EINE_LOESUNG, ZWEI_LOESUNGEN,
    /// REDUKTIONSLUESUNG (the task's spelling of REDUKTIONSLÖSUNG).
    kind_task: IkKindTask,
    solutions_deg: Vec<[f64; JOINT_COUNT]>,
    within_limits: Vec<bool>,
    /// Out of range by a rounding amount only and moved onto the bound.
    settled: Vec<bool>,
    reason: Option<String>,
    branches: Vec<WaistBranch>,
    elbows: Vec<Elbow>,
    violations: Vec<Option<String>>,
    /// |p(FK of the solution) − p(input frame)|, mm.
    position_error_mm: Vec<f64>,
    /// Largest |element| of R(FK of the solution) − R(input frame).
    rotation_error: Vec<f64>,
    /// How far the input frame was from the nearest 5-axis frame, which was solved.
    projection: ProjectionReport,
    tool_mm: f64,
}

fn ik(
    rows: &[[f64; 4]; 3],
    current_deg: Option<&[f64; JOINT_COUNT]>,
    common: &Common,
) -> Result<IkOutput, Failure> {
    let robot = robot_for(common);
    let current = current_deg.map(joints_from_deg).transpose()?;
    let base_from_tool = affine_from_rows(rows);
    let result = robot
        .inverse(&base_from_tool, current.as_ref())
        .map_err(|reason| Failure::Refused(Refusal::InvalidFrame { reason }))?;
    let report = IkReport::from(&result);
    let s = &result.solutions;
    let reached: Vec<_> = s
        .iter()
        .map(|x| forward(&robot.geometry, &x.joints))
        .collect();
    Ok(IkOutput {
        kind: result.kind,
        kind_task: result.kind.task(),
        solutions_deg: report.solutions_deg,
        within_limits: report.within_limits,
        settled: report.settled,
        reason: report.reason,
        branches: s.iter().map(|x| x.branch).collect(),
        elbows: s.iter().map(|x| x.elbow).collect(),
        violations: report.violations,
        position_error_mm: reached
            .iter()
            .map(|f| (f.translation - base_from_tool.translation).length())
            .collect(),
        rotation_error: reached
            .iter()
            .map(|f| max_abs_difference(&f.matrix3, &base_from_tool.matrix3))
            .collect(),
        projection: ProjectionReport::from(&result.projection),
        tool_mm: robot.geometry.tool_mm,
    })
}

/// Output of `rm501 jog`: the correction report (flattened) plus the move.
#[derive(Serialize)]
struct JogOutput {
    from_deg: [f64; JOINT_COUNT],
    axis: Axis,
    delta_mm: f64,
    tool_mm: f64,
    #[serde(flatten)]
    correction: CorrectionReport,
    ik_kind: IkKind,
    target_deg: [f64; JOINT_COUNT],
    /// FK of the target joints: equals `frame_target` up to rounding.
    frame_reached: [[f64; 4]; 3],
    /// |p(target) − p_new| in mm.
    reached_position_error_mm: f64,
    /// Largest |element| of R(target) − RS'.
    reached_orientation_error: f64,
    duration_secs: f64,
    leading_joint: Option<usize>,
}

fn jog(
    from_deg: &[f64; JOINT_COUNT],
    axis: Axis,
    delta_mm: f64,
    policy: CorrectionPolicy,
    table: TableLimit,
    common: &Common,
) -> Result<JogOutput, Failure> {
    let robot = robot_for(common);
    let from = joints_from_deg(from_deg)?;
    let plan =
        plan_xyz_jog_with(&robot, &from, axis, delta_mm, policy).map_err(Failure::Refused)?;
    table
        .check(&robot.geometry, &from, &plan.target)
        .map_err(Failure::Refused)?;
    let reached = forward(&robot.geometry, &plan.target);
    let target_frame = plan.correction.frame_target;
    let orientation_error = max_abs_difference(&reached.matrix3, &target_frame.matrix3);
    let motion = joint_move(&from, &plan.target)?;
    Ok(JogOutput {
        from_deg: *from_deg,
        axis,
        delta_mm,
        tool_mm: robot.geometry.tool_mm,
        correction: plan.correction.report(),
        ik_kind: plan.ik.kind,
        target_deg: plan.target.deg(),
        frame_reached: frame_rows(&reached),
        reached_position_error_mm: (reached.translation - target_frame.translation).length(),
        reached_orientation_error: orientation_error,
        duration_secs: motion.duration_secs(),
        leading_joint: motion.leading_joint(),
    })
}

/// The synchronous move from `from` to `target` with the default limits.
fn joint_move(from: &Joints, target: &Joints) -> Result<JointMove, Failure> {
    let motion = JointMove::plan(from, target, &MotionLimits::default());
    if motion.duration_secs().is_finite() {
        Ok(motion)
    } else {
        Err(Failure::Internal(format!(
            "non-finite move duration {}",
            motion.duration_secs()
        )))
    }
}

/// Output of `rm501 jog --axis=p|r|tool`: the XYZ jog's fields without the Δ correction
/// (`correction` is null), plus the Movemaster coordinates before and after.
#[derive(Serialize)]
struct PoseJogOutput {
    from_deg: [f64; JOINT_COUNT],
    /// "p", "r" or "tool".
    axis: &'static str,
    /// The step of `tool`, mm.
    #[serde(skip_serializing_if = "Option::is_none")]
    delta_mm: Option<f64>,
    /// The step of `p` or `r`, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    delta_deg: Option<f64>,
    tool_mm: f64,
    /// A pose jog needs no Δ correction: always null.
    correction: Option<CorrectionReport>,
    /// S, the start pose.
    frame_from: [[f64; 4]; 3],
    /// The pose asked for: S with the TCP moved along a, or turned about the TCP.
    frame_target: [[f64; 4]; 3],
    ik_kind: IkKind,
    target_deg: [f64; JOINT_COUNT],
    /// FK of the target joints: equals `frame_target` up to rounding.
    frame_reached: [[f64; 4]; 3],
    reached_position_error_mm: f64,
    reached_orientation_error: f64,
    /// x, y, z (mm), p = θ2+θ3+θ4 and r = θ5 (degrees) of the start and of the target.
    pose_from: MovemasterPose,
    pose_target: MovemasterPose,
    duration_secs: f64,
    leading_joint: Option<usize>,
}

fn pose_jog(
    from_deg: &[f64; JOINT_COUNT],
    key: PoseKey,
    amount: f64,
    table: TableLimit,
    common: &Common,
) -> Result<PoseJogOutput, Failure> {
    let robot = robot_for(common);
    let from = joints_from_deg(from_deg)?;
    let plan = plan_pose_jog(&robot, &from, key, amount).map_err(Failure::Refused)?;
    table
        .check(&robot.geometry, &from, &plan.target)
        .map_err(Failure::Refused)?;
    let reached = forward(&robot.geometry, &plan.target);
    let motion = joint_move(&from, &plan.target)?;
    let (delta_mm, delta_deg) = if key.step_unit_is_mm() {
        (Some(amount), None)
    } else {
        (None, Some(amount))
    };
    Ok(PoseJogOutput {
        from_deg: *from_deg,
        axis: JogAxis::Pose(key).name(),
        delta_mm,
        delta_deg,
        tool_mm: robot.geometry.tool_mm,
        correction: None,
        frame_from: frame_rows(&forward(&robot.geometry, &from)),
        frame_target: frame_rows(&plan.frame_target),
        ik_kind: plan.ik.kind,
        target_deg: plan.target.deg(),
        frame_reached: frame_rows(&reached),
        reached_position_error_mm: (reached.translation - plan.frame_target.translation).length(),
        reached_orientation_error: max_abs_difference(&reached.matrix3, &plan.frame_target.matrix3),
        pose_from: pose_of(&robot.geometry, &from),
        pose_target: pose_of(&robot.geometry, &plan.target),
        duration_secs: motion.duration_secs(),
        leading_joint: motion.leading_joint(),
    })
}
