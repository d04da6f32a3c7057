//! The teaching parts of the pendant: the literal ↔ corrected comparison arm, the refused XYZ
//! jog's would-be correction, the situations and the large-turn note.

use super::{Command, JogKey, Mode, MoveOrigin, Status, Teachbox};
use crate::correction::{Correction, CorrectionPolicy, corrected_target, plan_xyz_jog_with};
use crate::kinematics::{JOINT_COUNT, Joints};
use crate::motion::{JointMove, MotionLimits};
use crate::pose_jog::PoseKey;
use crate::refusal::{AtRestOnly, Refusal};
use crate::situations::{SituationName, situation};

/// A jog of s mm "suggests" joint turns of about s / this many mm per radian (a lever of 10 cm).
pub const LARGE_TURN_MM_PER_RAD: f64 = 100.0;
/// A joint turn smaller than this never counts as large, degrees.
pub const LARGE_TURN_MIN_DEG: f64 = 10.0;
/// A turn counts as large beyond this many times the suggested one.
pub const LARGE_TURN_FACTOR: f64 = 5.0;

/// The second arm: the same XYZ step jogs under the other correction policy.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Comparison {
    joints: Joints,
    run: Option<(JointMove, f64)>,
    correction: Option<Correction>,
    refusal: Option<Refusal>,
    /// Sitting on the main arm (after any move that is not an XYZ step jog).
    following: bool,
}

impl Comparison {
    pub(super) fn following(joints: Joints) -> Self {
        Self {
            joints,
            run: None,
            correction: None,
            refusal: None,
            following: true,
        }
    }

    pub(super) fn halt(&mut self) {
        self.run = None;
    }

    pub(super) fn step(&mut self, dt_secs: f64) {
        if let Some((plan, t)) = &mut self.run {
            *t += dt_secs;
            self.joints = plan.sample(*t);
            if *t >= plan.duration_secs() {
                self.run = None;
            }
        }
    }

    pub(super) fn retime(&mut self, limits: &MotionLimits) {
        if let Some((plan, t)) = &mut self.run {
            *plan = plan.continued(*t, limits);
            *t = 0.0;
        }
    }
}

/// The comparison arm as a frame shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct ComparisonView {
    /// The policy the second arm applies (the other one than the pendant's).
    pub policy: CorrectionPolicy,
    /// Where it is (the main arm's joints while it follows).
    pub joints: Joints,
    /// Its last correction, if it jogged.
    pub correction: Option<Correction>,
    /// Why its last jog was refused (it stayed).
    pub refusal: Option<Refusal>,
    /// It sits on the main arm (no XYZ step jog since the last other move).
    pub following: bool,
    pub moving: bool,
}

/// The situation set up last and the jog it armed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct ArmedSituation {
    pub(super) name: SituationName,
    pub(super) key: JogKey,
    pub(super) sign: f64,
}

/// The armed situation as a frame shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct SituationView {
    pub name: SituationName,
    /// The armed jog, e.g. `"y+"`.
    pub jog: String,
    /// The step it set, mm.
    pub step_mm: f64,
}

/// The other policy.
fn other(policy: CorrectionPolicy) -> CorrectionPolicy {
    match policy {
        CorrectionPolicy::Corrected => CorrectionPolicy::Literal,
        CorrectionPolicy::Literal => CorrectionPolicy::Corrected,
    }
}

/// The note for a jog by `amount` (mm: XYZ or TOOL) that turns a joint far more than the step
/// suggests: beyond [`LARGE_TURN_FACTOR`] × step / [`LARGE_TURN_MM_PER_RAD`] and at least
/// [`LARGE_TURN_MIN_DEG`].
pub(super) fn large_turn(from: &Joints, to: &Joints, key: JogKey, amount: f64) -> Option<Status> {
    if !matches!(key, JogKey::Axis(_) | JogKey::Pose(PoseKey::Tool)) {
        return None;
    }
    let step_mm = amount.abs();
    let suggested_deg = (step_mm / LARGE_TURN_MM_PER_RAD).to_degrees();
    let threshold = LARGE_TURN_MIN_DEG.max(LARGE_TURN_FACTOR * suggested_deg);
    let (a, b) = (from.deg(), to.deg());
    let (joint, turn_deg) = (0..JOINT_COUNT)
        .map(|i| (i + 1, b[i] - a[i]))
        .max_by(|x, y| x.1.abs().total_cmp(&y.1.abs()))?;
    (turn_deg.abs() > threshold).then_some(Status::LargeTurn {
        joint,
        turn_deg,
        step_mm,
    })
}

impl Teachbox {
    /// The comparison arm carries out the same XYZ step jog under the other policy.
    pub(super) fn compare_jog(&mut self, from: &Joints, key: JogKey, amount: f64) {
        let JogKey::Axis(axis) = key else { return };
        let Some(c) = &self.comparison else { return };
        let start = if c.following {
            *from
        } else {
            c.run.as_ref().map_or(c.joints, |(plan, _)| *plan.target())
        };
        let robot = self.config.robot;
        let policy = other(self.correction_policy);
        let planned = plan_xyz_jog_with(&robot, &start, axis, amount, policy).and_then(|jog| {
            self.config
                .table
                .check(&robot.geometry, &start, &jog.target)
                .map(|()| jog)
        });
        let limits = self.limits();
        let Some(c) = &mut self.comparison else {
            return;
        };
        c.following = false;
        c.joints = start;
        match planned {
            Ok(jog) => {
                c.run = Some((JointMove::plan(&start, &jog.target, &limits), 0.0));
                c.correction = Some(jog.correction);
                c.refusal = None;
            }
            Err(refusal) => {
                c.run = None;
                c.correction = corrected_target(&robot, &start, axis.unit() * amount, policy).ok();
                c.refusal = Some(refusal);
            }
        }
    }

    /// After a move that is not an XYZ step jog the comparison arm sits on the main arm again.
    pub(super) fn comparison_follow(&mut self) {
        if let Some(c) = &mut self.comparison {
            *c = Comparison::following(self.joints);
        }
    }

    /// A refused XYZ jog keeps what it would have applied: the correction (marked refused, with
    /// the refusal) and the IK of its target, so the student sees why it failed.
    pub(super) fn keep_refused_correction(
        &mut self,
        from: &Joints,
        key: JogKey,
        amount: f64,
        refusal: &Refusal,
    ) {
        let JogKey::Axis(axis) = key else { return };
        let robot = self.config.robot;
        let Ok(c) = corrected_target(&robot, from, axis.unit() * amount, self.correction_policy)
        else {
            return;
        };
        self.last_ik = robot.inverse_computed(&c.frame_target, Some(from)).ok();
        self.last_correction = Some(c);
        self.correction_refusal = Some(refusal.clone());
    }

    /// The armed situation stays while its own jog is run; any other jog disarms it.
    pub(super) fn keep_situation_if_armed(&mut self, key: JogKey, sign: f64) {
        if self
            .situation
            .is_some_and(|s| s.key != key || s.sign != sign)
        {
            self.situation = None;
        }
    }

    /// Moves to a situation's start (synchronously), selects XYZ mode and its step, arms its jog.
    pub(super) fn set_up_situation(&mut self, name: SituationName) -> Result<(), Refusal> {
        self.at_rest(AtRestOnly::Situation)?;
        let s = situation(name);
        let step = s.step_mm(&self.config.robot.geometry);
        let planned = self.plan_joint_move(s.start(), MoveOrigin::Situation { name })?;
        // The step is checked like a typed one (the on-axis step is the TCP's distance).
        self.apply(Command::SetStep(step))?;
        self.mode = Mode::Xyz;
        self.enqueue(planned);
        self.situation = Some(ArmedSituation {
            name,
            key: JogKey::Axis(s.axis),
            sign: s.sign,
        });
        Ok(())
    }

    pub(super) fn comparison_view(&self) -> Option<ComparisonView> {
        let c = self.comparison.as_ref()?;
        Some(ComparisonView {
            policy: other(self.correction_policy),
            joints: if c.following { self.joints } else { c.joints },
            correction: c.correction,
            refusal: c.refusal.clone(),
            following: c.following,
            moving: c.run.is_some(),
        })
    }

    pub(super) fn situation_view(&self) -> Option<SituationView> {
        let armed = self.situation?;
        let s = situation(armed.name);
        Some(SituationView {
            name: armed.name,
            jog: s.jog_name(),
            step_mm: s.step_mm(&self.config.robot.geometry),
        })
    }
}
