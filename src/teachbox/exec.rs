//! Running a Movemaster program: the teachbox executes the runner's lines when the arm is at rest.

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
        let target = if self.gripper == Gripper::Open {
            1.0
        } else {
            0.0
        };
        (self.gripper_opening - target).abs() <= 1e-12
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
                let stroke =
                    (self.gripper_opening - if g == Gripper::Open { 1.0 } else { 0.0 }).abs();
                record.duration_secs = stroke * GRIPPER_SECS;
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
