//! `rm501 run` and `rm501 convert`: documents (JSON or a Movemaster listing) run in the same
//! teachbox as the page, from home, and converted between the two forms.

use rm501_teachbox::document::Document;
use rm501_teachbox::kinematics::JOINT_COUNT;
use rm501_teachbox::movemaster::Gripper;
use rm501_teachbox::refusal::{Lang, Refusal};
use rm501_teachbox::runner::{ExecutedLine, ProgramStatus, Wait, WhereReport};
use rm501_teachbox::teachbox::{Command, Teachbox};
use serde::Serialize;

/// What a run or a conversion printed: the JSON (or text) for stdout, a message for stderr, and
/// the exit status.
pub struct Outcome {
    pub stdout: String,
    pub stderr: Option<String>,
    pub code: u8,
}

/// Output of `rm501 run`.
#[derive(Serialize)]
struct RunOutput<'a> {
    steps: &'a [ExecutedLine],
    output: &'a [WhereReport],
    final_deg: [f64; JOINT_COUNT],
    total_secs: f64,
    gripper: Gripper,
}

/// Output of a run that a line stopped.
#[derive(Serialize)]
struct RunError<'a> {
    error: String,
    line: u32,
    refusal: &'a Refusal,
    steps: &'a [ExecutedLine],
    output: &'a [WhereReport],
}

/// Output of a document that does not load.
#[derive(Serialize)]
struct LoadError {
    error: String,
    /// Where the first error is (`program[3]`, `positions[2].joints_deg[1]`, `row 4, column 7`).
    place: String,
}

fn json<T: Serialize>(value: &T, pretty: bool) -> String {
    let text = if pretty {
        serde_json::to_string_pretty(value)
    } else {
        serde_json::to_string(value)
    };
    text.unwrap_or_else(|e| format!("{{\"error\": \"cannot write JSON: {e}\"}}"))
}

/// Reads a document; a failure is the exit-1 outcome.
fn load(text: &str, pretty: bool) -> Result<(Teachbox, Document), Outcome> {
    let teachbox = Teachbox::default();
    let robot = teachbox.config().robot;
    let home = teachbox.config().home;
    Document::parse(text, &robot, &home)
        .map(|document| (teachbox, document))
        .map_err(|errors| {
            let message = errors.message(Lang::En);
            let place = errors
                .errors
                .first()
                .map(|e| e.place.text(Lang::En))
                .unwrap_or_default();
            Outcome {
                stdout: json(
                    &LoadError {
                        error: message.clone(),
                        place,
                    },
                    pretty,
                ),
                stderr: Some(format!("rm501: {message}")),
                code: 1,
            }
        })
}

/// Runs a document's program from home with time steps of `dt_secs` until it ends.
pub fn run(text: &str, dt_secs: f64, pretty: bool) -> Outcome {
    let (mut tb, document) = match load(text, pretty) {
        Ok(loaded) => loaded,
        Err(outcome) => return outcome,
    };
    let refused = |refusal: Refusal| Outcome {
        stdout: json(
            &serde_json::json!({ "error": refusal.message(Lang::En), "refusal": refusal }),
            pretty,
        ),
        stderr: Some(format!("rm501: {}", refusal.message(Lang::En))),
        code: 1,
    };
    if let Err(refusal) = tb
        .handle(Command::LoadDocument(Box::new(document)))
        .and_then(|()| tb.handle(Command::RunProgram))
    {
        return refused(refusal);
    }
    // Each step reads only the runner's state (no snapshot: it would copy the positions and the
    // whole WH output every step, quadratic in a long run).
    while tb.program().status == ProgramStatus::Running {
        // A TI wait with the arm at rest is skipped over in one step (a long timer is no hang).
        let timer_left = match tb.program().wait {
            Some(Wait::Timer { left_secs }) if !tb.is_moving() => Some(left_secs),
            _ => None,
        };
        tb.step(timer_left.map_or(dt_secs, |left| left.max(dt_secs)));
    }
    let runner = tb.program();
    if let Some((line, refusal)) = &runner.error {
        let message = Refusal::AtLine {
            line: *line,
            refusal: Box::new(refusal.clone()),
        }
        .message(Lang::En);
        return Outcome {
            stdout: json(
                &RunError {
                    error: message.clone(),
                    line: *line,
                    refusal,
                    steps: &runner.log,
                    output: &runner.output,
                },
                pretty,
            ),
            stderr: Some(format!("rm501: {message}")),
            code: 1,
        };
    }
    let output = RunOutput {
        steps: &runner.log,
        output: &runner.output,
        final_deg: tb.joints().deg(),
        // Each line's duration is the time it takes in the runner (a move, `MO n,O|C` then the
        // gripper's stroke, `GO`/`GC` the stroke, `TI` the wait).
        total_secs: runner.log.iter().map(|s| s.duration_secs).sum(),
        gripper: tb.snapshot().gripper,
    };
    Outcome {
        stdout: json(&output, pretty),
        stderr: None,
        code: 0,
    }
}

/// The other form of a document: `to_json` gives JSON, else the Movemaster listing.
pub fn convert(text: &str, to_json: bool, pretty: bool) -> Outcome {
    let (tb, document) = match load(text, pretty) {
        Ok(loaded) => loaded,
        Err(outcome) => return outcome,
    };
    if to_json {
        return Outcome {
            stdout: document.to_json(),
            stderr: None,
            code: 0,
        };
    }
    match document.to_listing(&tb.config().robot) {
        Ok(listing) => Outcome {
            stdout: listing.trim_end().to_string(),
            stderr: None,
            code: 0,
        },
        Err(error) => {
            let message = error.message(Lang::En);
            Outcome {
                stdout: json(
                    &serde_json::json!({ "error": message, "positions": error.numbers }),
                    pretty,
                ),
                stderr: Some(format!("rm501: {message}")),
                code: 1,
            }
        }
    }
}
