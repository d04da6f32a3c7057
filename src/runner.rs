//! The program runner's state: where a Movemaster program is, its loops, what it waits for,
//! what it reported. The teachbox ([`crate::teachbox::Teachbox`]) drives it: it executes a line
//! when the runner asks for one and the arm is at rest, and tells it when a wait is over.
//!
//! Pure data and the control flow of `RC`/`NX`/`GT`/`ED`; motion, positions and the gripper are
//! the teachbox's.

use crate::movemaster::{Gripper, MovemasterPose};
use crate::program::{Instruction, Program};
use crate::refusal::Refusal;
use serde::Serialize;

/// A program run ends with an error after this many executed lines (a runaway `GT` loop never
/// hangs the pendant or the CLI).
pub const MAX_EXECUTED_LINES: u32 = 10_000;
/// Lines executed within one [`crate::teachbox::Teachbox::step`] at most (lines that take no
/// time run back to back; a frame never runs unbounded work).
pub const MAX_LINES_PER_STEP: u32 = 1_000;

named_enum! {
    /// Where a program run is.
    #[derive(Default)]
    pub enum ProgramStatus {
        /// Not started (or the program was changed).
        #[default]
        Idle = "idle",
        Running = "running",
        /// Paused by the user or after a single step; `resume` goes on.
        Paused = "paused",
        /// Stopped by the user or the emergency stop.
        Stopped = "stopped",
        /// Ran to `ED` or past its last line.
        Finished = "finished",
        /// A line could not be carried out: the error names it.
        Failed = "failed",
    }
}

/// What the running line waits for before the next line starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Wait {
    /// Nothing: the next line can start.
    Ready,
    /// The arm's move (then, for `MO n,O|C`, the gripper).
    Motion { then_gripper: Option<Gripper> },
    /// `TI n`: seconds left.
    Timer { left_secs: f64 },
    /// `GO`/`GC`: the fingers moving.
    Gripper,
}

/// An open `RC n` loop: its line index and how many more passes follow.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct LoopFrame {
    /// Index (0-based, in the program's lines) of the `RC` line.
    pub repeat_index: usize,
    /// Passes of the body still to run after the present one.
    pub remaining: u32,
}

/// One `WH` report: the pose in Movemaster coordinates and the line that asked.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct WhereReport {
    pub line: u32,
    pub pose: MovemasterPose,
}

/// One executed line, for the CLI's `steps` and tests.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExecutedLine {
    /// The program's own line number.
    pub line: u32,
    /// The command as written (without the line number).
    pub command: String,
    /// For a motion line: the joint target, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub target_deg: Option<[f64; 5]>,
    /// How long the line took: the move's duration, the timer, the gripper stroke; 0 else.
    pub duration_secs: f64,
    /// For `DW`: the Δ correction applied, degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub delta_deg: Option<f64>,
    /// For `DW`: the correction's case.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub case: Option<crate::correction::CorrectionCase>,
}

/// A program and where its run is.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Runner {
    pub program: std::sync::Arc<Program>,
    pub status: ProgramStatus,
    /// Index of the next line to execute.
    pub next: usize,
    /// Index of the line executing now (while it waits) or executed last.
    pub current: Option<usize>,
    pub wait: Option<Wait>,
    pub loops: Vec<LoopFrame>,
    /// Pause when the present line is done (single step).
    pub single_step: bool,
    /// Lines executed in this run.
    pub executed: u32,
    pub output: Vec<WhereReport>,
    /// The line that stopped the program and why.
    pub error: Option<(u32, Refusal)>,
    /// Every executed line of this run (at most [`MAX_EXECUTED_LINES`]).
    pub log: Vec<ExecutedLine>,
}

/// What the runner asks of the teachbox.
#[derive(Debug, Clone, PartialEq)]
pub enum Next {
    /// Execute this line (index) now.
    Execute(usize),
    /// Nothing now (waiting, paused, not running).
    Wait,
}

impl Runner {
    /// A runner for `program`, idle.
    pub fn new(program: Program) -> Self {
        Self {
            program: std::sync::Arc::new(program),
            ..Self::default()
        }
    }

    /// Starts from the first line (a fresh run: loops, output, log and error cleared).
    pub fn start(&mut self, single_step: bool) {
        *self = Self {
            program: self.program.clone(),
            status: ProgramStatus::Running,
            single_step,
            ..Self::default()
        };
    }

    /// Whether the program is running or paused (a run is under way).
    pub fn is_active(&self) -> bool {
        matches!(self.status, ProgramStatus::Running | ProgramStatus::Paused)
    }

    /// The program's own number of the current line.
    pub fn current_line(&self) -> Option<u32> {
        self.current
            .and_then(|i| self.program.lines.get(i))
            .map(|l| l.number)
    }

    /// The line to execute next, if the run may go on now.
    pub fn next(&self) -> Next {
        if self.status != ProgramStatus::Running || self.wait.is_some_and(|w| w != Wait::Ready) {
            return Next::Wait;
        }
        Next::Execute(self.next)
    }

    /// The present line's wait is over: the run goes on (or pauses after a single step).
    pub fn wait_over(&mut self) {
        self.wait = None;
        if self.single_step && self.status == ProgramStatus::Running {
            self.status = ProgramStatus::Paused;
        }
    }

    /// Control flow after executing line `index` (not `GT`/`RC`/`NX`/`ED`, which [`Runner::flow`]
    /// handles): the next line follows.
    pub fn advance(&mut self, index: usize) {
        self.next = index + 1;
    }

    /// The control flow of `RC`, `NX`, `GT`, `ED` at line `index`.
    ///
    /// # Errors
    /// [`Refusal::NextWithoutRepeat`] for an `NX` reached without its `RC` (a `GT` into a loop).
    pub fn flow(&mut self, index: usize, instruction: &Instruction) -> Result<(), Refusal> {
        match instruction {
            Instruction::Repeat { count } => {
                // Entering a loop again (a GT back to its RC) starts it afresh.
                self.loops.retain(|f| f.repeat_index < index);
                if *count == 0 {
                    let after = self
                        .program
                        .matching_next(index)
                        .map_or(index + 1, |n| n + 1);
                    self.next = after;
                } else {
                    self.loops.push(LoopFrame {
                        repeat_index: index,
                        remaining: count - 1,
                    });
                    self.next = index + 1;
                }
            }
            Instruction::Next => {
                let open = self.program.matching_repeat(index);
                let top = self.loops.last_mut();
                match (open, top) {
                    (Some(repeat), Some(frame)) if frame.repeat_index == repeat => {
                        if frame.remaining > 0 {
                            frame.remaining -= 1;
                            self.next = repeat + 1;
                        } else {
                            self.loops.pop();
                            self.next = index + 1;
                        }
                    }
                    _ => {
                        return Err(Refusal::NextWithoutRepeat {
                            line: self.program.lines[index].number,
                        });
                    }
                }
            }
            Instruction::GoToLine { line } => {
                // Checked when the program was read; a missing target ends the program.
                self.next = self
                    .program
                    .index_of(*line)
                    .unwrap_or(self.program.lines.len());
            }
            Instruction::End => {
                self.next = self.program.lines.len();
                self.status = ProgramStatus::Finished;
            }
            _ => self.next = index + 1,
        }
        Ok(())
    }
}
