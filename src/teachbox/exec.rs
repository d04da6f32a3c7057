//! Running a Movemaster program: the teachbox executes the runner's lines when the arm is at rest.
//!
//! Each executed line's `duration_secs` is the time the line takes here: a move's duration, for
//! `MO n,O|C` the move and then the gripper's stroke, for `GO`/`GC` the stroke (0 when the
//! fingers are already there), for `TI n` the wait; every other line takes none. Stepped at `dt`,
//! the runner ends each wait within a step of that.

use super::{GRIPPER_SECS, Motion, MoveOrigin, PlannedMove, Status, Teachbox};
use crate::correction::plan_tcp_move;
use crate::kinematics::Joints;
use crate::movemaster::{Gripper, joints_from_pose, pose_of};
use crate::program::Instruction;
use crate::refusal::{Quantity, Refusal};
use crate::runner::{
    ExecutedLine, MAX_EXECUTED_LINES, MAX_LINES_PER_STEP, Next, ProgramStatus, Wait, WhereReport,
};
use glam::DVec3;
use std::sync::Arc;

/// The override of `SP n`: SP 9 = 100 %, SP n = 10·(n + 1) %.
pub fn speed_percent(level: u8) -> f64 {
    10.0 * (f64::from(level.min(9)) + 1.0)
}

/// How far open fingers told `g` end: 1 open, 0 closed.
fn opening_of(g: Gripper) -> f64 {
    match g {
        Gripper::Open => 1.0,
        Gripper::Closed => 0.0,
    }
}

/// The time of the fingers' stroke from `opening` to `to` ([`GRIPPER_SECS`] for the whole one).
fn stroke_secs(opening: f64, to: Gripper) -> f64 {
    (opening - opening_of(to)).abs() * GRIPPER_SECS
}

impl Teachbox {
    /// Advances the program by `dt_secs` (after the motion stepped): ends waits, executes lines.
    pub(super) fn step_program(&mut self, dt_secs: f64) {
        let mut budget = dt_secs;
        for _ in 0..MAX_LINES_PER_STEP {
            if !self.runner.is_active() {
                return;
            }
            // The present line's wait.
            match self.runner.wait {
                Some(Wait::Motion { then_gripper }) => {
                    if !matches!(self.motion, Motion::Idle { .. }) {
                        return;
                    }
                    match then_gripper {
                        Some(g) => {
                            self.gripper = g;
                            self.runner.wait = Some(Wait::Gripper);
                            continue;
                        }
                        None => self.runner.wait_over(),
                    }
                }
                Some(Wait::Timer { left_secs }) => {
                    if self.runner.status != ProgramStatus::Running {
                        return;
                    }
                    let left = left_secs - budget;
                    budget = 0.0;
                    if left > 1e-12 {
                        self.runner.wait = Some(Wait::Timer { left_secs: left });
                        return;
                    }
                    self.runner.wait_over();
                }
                Some(Wait::Gripper) => {
                    if !self.gripper_at_rest() {
                        return;
                    }
                    self.runner.wait_over();
                }
                Some(Wait::Ready) | None => {}
            }
            let Next::Execute(index) = self.runner.next() else {
                return;
            };
            if index >= self.runner.program.lines.len() {
                self.runner.status = ProgramStatus::Finished;
                return;
            }
            if self.runner.executed >= MAX_EXECUTED_LINES {
                let line = self.runner.program.lines[index].number;
                self.fail(
                    line,
                    Refusal::RunawayProgram {
                        executed: MAX_EXECUTED_LINES,
                    },
                );
                return;
            }
            self.execute(index);
        }
    }

    /// Whether the fingers have reached what they were told.
    pub(super) fn gripper_at_rest(&self) -> bool {
        (self.gripper_opening - opening_of(self.gripper)).abs() <= 1e-12
    }

    /// How far open the fingers are `secs` from now: they go on towards what they were told (the
    /// full stroke in [`GRIPPER_SECS`]); at rest they are exactly there.
    fn gripper_opening_after(&self, secs: f64) -> f64 {
        let target = opening_of(self.gripper);
        let gap = target - self.gripper_opening;
        if self.gripper_at_rest() || gap.abs() <= secs / GRIPPER_SECS {
            target
        } else {
            self.gripper_opening + (secs / GRIPPER_SECS).copysign(gap)
        }
    }

    /// The program stops at `line` with `refusal`; the arm stays where it is.
    fn fail(&mut self, line: u32, refusal: Refusal) {
        self.runner.status = ProgramStatus::Failed;
        self.runner.wait = None;
        self.status = Some(Status::Refused {
            refusal: Refusal::AtLine {
                line,
                refusal: Box::new(refusal.clone()),
            },
        });
        self.runner.error = Some((line, refusal));
    }

    /// Executes line `index`.
    fn execute(&mut self, index: usize) {
        let program = self.runner.program.clone();
        let line = &program.lines[index];
        self.runner.current = Some(index);
        self.runner.executed += 1;
        let mut record = ExecutedLine {
            line: line.number,
            command: line.command_text().to_string(),
            target_deg: None,
            duration_secs: 0.0,
            delta_deg: None,
            case: None,
        };
        match self.carry_out(&line.instruction, line.number, &mut record) {
            Ok(wait) => {
                if let Err(refusal) = self.runner.flow(index, &line.instruction) {
                    self.fail(line.number, refusal);
                    return;
                }
                self.runner.log.push(record);
                match wait {
                    Some(wait) => self.runner.wait = Some(wait),
                    None => self.runner.wait_over(),
                }
            }
            Err(refusal) => self.fail(line.number, refusal),
        }
    }

    /// What line `instruction` does; the wait it starts.
    fn carry_out(
        &mut self,
        instruction: &Instruction,
        line: u32,
        record: &mut ExecutedLine,
    ) -> Result<Option<Wait>, Refusal> {
        let robot = self.config.robot;
        let origin = MoveOrigin::Program { line };
        let moved = |tb: &mut Self, planned: PlannedMove, record: &mut ExecutedLine| {
            record.target_deg = Some(planned.plan.target().deg());
            record.duration_secs = planned.plan.duration_secs();
            tb.motion = tb.start(planned, false);
        };
        let wait_motion = Some(Wait::Motion { then_gripper: None });
        Ok(match instruction {
            Instruction::Nest => {
                let planned = self.plan_joint_move(self.config.home, origin)?;
                moved(self, planned, record);
                wait_motion
            }
            Instruction::MoveTo { position, gripper } => {
                let target = self
                    .position_at(*position)
                    .map(|p| p.joints)
                    .ok_or(Refusal::UndefinedPosition { number: *position })?;
                let planned = self.plan_joint_move(target, origin)?;
                moved(self, planned, record);
                // The move, then the gripper's stroke from where the fingers are when it ends.
                if let Some(g) = gripper {
                    let opening = self.gripper_opening_after(record.duration_secs);
                    record.duration_secs += stroke_secs(opening, *g);
                }
                Some(Wait::Motion {
                    then_gripper: *gripper,
                })
            }
            Instruction::MoveJoints { deg } => {
                let now = self.joints.deg();
                let target =
                    Joints::from_deg(std::array::from_fn(|i| now[i] + deg[i])).map_err(|e| {
                        Refusal::NotFinite {
                            what: Quantity::Joint(e.joint),
                        }
                    })?;
                let planned = self.plan_joint_move(target, origin)?;
                moved(self, planned, record);
                wait_motion
            }
            Instruction::Draw { mm } => {
                let from = self.joints;
                let jog = plan_tcp_move(&robot, &from, DVec3::from_array(*mm))?;
                record.delta_deg = Some(jog.correction.delta_rad.to_degrees());
                record.case = Some(jog.correction.case);
                let planned = self.planned(
                    &from,
                    jog.target,
                    origin,
                    Some(jog.correction),
                    Some(jog.ik),
                )?;
                moved(self, planned, record);
                wait_motion
            }
            Instruction::MovePose { pose } => {
                let target = joints_from_pose(&robot, pose, &self.joints)?;
                let planned = self.plan_joint_move(target, origin)?;
                moved(self, planned, record);
                wait_motion
            }
            Instruction::DefinePosition { position, pose } => {
                let joints = joints_from_pose(&robot, pose, &self.joints)?;
                self.put_position(*position, None, false, joints)?;
                None
            }
            Instruction::Here { position } => {
                self.put_position(*position, None, false, self.joints)?;
                None
            }
            Instruction::ClearPosition { position } => {
                if let Ok(i) = self.positions.binary_search_by_key(position, |p| p.number) {
                    Arc::make_mut(&mut self.positions).remove(i);
                }
                None
            }
            Instruction::Speed { level } => {
                self.override_percent = speed_percent(*level);
                None
            }
            Instruction::Timer { tenths } => {
                let secs = f64::from(*tenths) / 10.0;
                record.duration_secs = secs;
                Some(Wait::Timer { left_secs: secs })
            }
            Instruction::GripperOpen | Instruction::GripperClose => {
                let g = if matches!(instruction, Instruction::GripperOpen) {
                    Gripper::Open
                } else {
                    Gripper::Closed
                };
                record.duration_secs = stroke_secs(self.gripper_opening_after(0.0), g);
                self.gripper = g;
                Some(Wait::Gripper)
            }
            Instruction::ToolLength { mm } => {
                self.set_tool(*mm);
                None
            }
            Instruction::Where => {
                self.runner.output.push(WhereReport {
                    line,
                    pose: pose_of(&robot.geometry, &self.joints),
                });
                None
            }
            Instruction::Repeat { .. }
            | Instruction::Next
            | Instruction::GoToLine { .. }
            | Instruction::End => None,
        })
    }
}
