//! The teach pendant as an explicit, sans-IO state machine.
//!
//! [`Teachbox::handle`] takes a [`Command`], [`Teachbox::step`] advances time by `dt_secs`,
//! [`Teachbox::snapshot`] reads everything a UI needs. Nothing here reads a clock or the DOM.
//!
//! **Policy for commands during a move**: the running move always finishes (no jumps, no blending).
//! A motion command given meanwhile is planned at once from the running move's target and waits;
//! at most one waits — a newer one replaces it — so clicks never pile up into a queue that keeps
//! the arm moving after the user stopped. A refused command sets its message at once and changes
//! nothing. The emergency stop halts at the present position immediately and drops the waiting
//! command and any hold-to-jog.
//!
//! **Hold-to-jog** (press and hold, [`crate::hold`]): moves at the jog speed (scaled by the
//! override) in increments of a fixed control period, each one an XYZ jog (Δ-corrected) or a joint
//! increment, within every joint's speed *and* acceleration limit: on [`Command::HoldStop`] it
//! brakes to rest, and it brakes early enough to stop before a joint limit or the edge of the
//! reach. A command given during a hold waits until the arm has braked, and is planned from the
//! predicted stop.
//!
//! **The motion state** is one enum, `Motion`, with what waits held inside it:
//!
//! - `Idle { last }`: at rest, with the move or hold that ended last (for the plot);
//! - `Moving { run, waiting }`: a planned move runs to its target;
//! - `Holding { hold }`: a hold-to-jog runs with its key held; nothing waits (a motion command
//!   releases the hold and waits in `Braking`);
//! - `Braking { hold, waiting }`: a released hold brakes to rest under the joint limits (the
//!   same key pressed again holds on: back to `Holding`, dropping what waited).
//!
//! `waiting` is at most one command (`Waiting::Move`, planned at once, or `Waiting::Hold`), in
//! the one place the state has for it; a newer command replaces it, and it starts when the move
//! or the braking ends. A hold is its own variant (the controller, its clock and its trace), not
//! a plan; whether its key is held is the variant, not a flag. The emergency stop turns any
//! state into `Idle`, keeping what ran as halted and dropping what waited.
//! [`Snapshot::motion_phase`] names the state; [`Snapshot::motion`] is a view of the running or
//! last move or hold, built from it.

use crate::correction::{Axis, Correction, CorrectionPolicy, plan_xyz_jog_with};
use crate::document::Document;
use crate::hold::{HOLD_PERIOD_SECS, HoldEnd, HoldJog, HoldPath, HoldSettings, HoldStep};
use crate::kinematics::{
    Elbow, IkKind, IkKindTask, IkResult, JOINT_COUNT, JointOutOfLimit, Joints, Robot, WaistBranch,
    forward, frame_rows,
};
use crate::motion::{JointMove, MAX_OVERRIDE_PERCENT, MIN_OVERRIDE_PERCENT, MotionLimits};
use crate::movemaster::{Gripper, MovemasterPose, StoredPosition, pose_of};
use crate::pose_jog::{PoseKey, plan_pose_jog};
use crate::program::Program;
use crate::refusal::{AtRestOnly, Lang, Quantity, Refusal};
use crate::runner::{LoopFrame, ProgramStatus, Runner, Wait, WhereReport};
use crate::workspace::{MAX_TABLE_CLEARANCE_MM, TableLimit};
use glam::{DAffine3, DVec3};
use serde::Serialize;
use std::sync::Arc;

mod exec;
mod positions;
mod teaching;
use teaching::{ArmedSituation, Comparison};
pub use teaching::{ComparisonView, LARGE_TURN_MIN_DEG, LARGE_TURN_MM_PER_RAD, SituationView};

pub use exec::speed_percent;
use positions::PositionRef;

named_enum! {
    /// Jog mode of the pendant.
    pub enum Mode {
        /// Jog single joints (the earlier teachbox).
        Joint = "joint",
        /// Jog the TCP along the base-frame (BKS) axes with the orientation kept (*xyz-Modus*);
        /// also the tool's pitch and roll (P, R) with the TCP held.
        Xyz = "xyz",
        /// Jog the TCP along the tool's approach vector a (the Movemaster's TOOL mode).
        Tool = "tool",
    }
}

named_enum! {
    /// The unit of the step: degrees in joint mode, millimetres in XYZ mode.
    pub enum StepUnit {
        Deg = "deg",
        Mm = "mm",
    }
}

impl Mode {
    /// The unit of a step in this mode.
    pub fn step_unit(self) -> StepUnit {
        match self {
            Self::Joint => StepUnit::Deg,
            Self::Xyz | Self::Tool => StepUnit::Mm,
        }
    }
}

/// A jog key: a joint (0-based index: `{"joint": 0}` is J1), a base axis (`{"axis": "x"}`), or
/// a pose key of the Movemaster teaching box (`{"pose": "p"}`: pitch, `"r"`: roll — degrees —,
/// `"t"`: along the approach vector a, mm).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub enum JogKey {
    Joint(usize),
    Axis(Axis),
    Pose(PoseKey),
}

impl JogKey {
    /// Parses "x+", "y-", "j1+", … "j5-", "p+", "r-", "t+" (the page's `data-jog` names) into a
    /// key and a sign.
    pub fn parse(name: &str) -> Option<(Self, f64)> {
        let name = name.trim().to_ascii_lowercase();
        let (body, sign) = if let Some(b) = name.strip_suffix('+') {
            (b, 1.0)
        } else if let Some(b) = name.strip_suffix('-') {
            (b, -1.0)
        } else {
            return None;
        };
        let key = match (Axis::from_name(body), PoseKey::from_name(body)) {
            (Some(axis), _) => Self::Axis(axis),
            (None, Some(pose)) => Self::Pose(pose),
            (None, None) => {
                let n: usize = body.strip_prefix('j')?.parse().ok()?;
                if !(1..=JOINT_COUNT).contains(&n) {
                    return None;
                }
                Self::Joint(n - 1)
            }
        };
        Some((key, sign))
    }

    /// The mode this key belongs to.
    pub fn mode(self) -> Mode {
        match self {
            Self::Joint(_) => Mode::Joint,
            Self::Axis(_) | Self::Pose(PoseKey::Pitch | PoseKey::Roll) => Mode::Xyz,
            Self::Pose(PoseKey::Tool) => Mode::Tool,
        }
    }
}

/// Step sizes the pendant offers (mm in XYZ mode, degrees in joint mode).
pub const STEP_CHOICES: [f64; 4] = [0.1, 1.0, 10.0, 50.0];
/// Largest step accepted (mm or degrees).
pub const MAX_STEP: f64 = 100.0;
/// Longest stored position name, in characters.
pub const MAX_NAME_CHARS: usize = 32;
/// Most stored positions.
pub const MAX_POSITIONS: usize = crate::movemaster::MAX_POSITION as usize;
/// Program edits and position changes that can be undone.
pub const MAX_HISTORY: usize = 100;
/// Most `WH` reports a snapshot (and `state().program.output`) carries: the last ones of the run.
/// A runaway loop reports up to 10 000; a frame must not copy them all.
pub const MAX_SHOWN_OUTPUT: usize = 100;
/// Points sampled along a planned move's TCP path (for drawing).
pub const PATH_SAMPLES: usize = 48;
/// Points per planned move in the UI's joint-angle plot.
pub const PLOT_SAMPLES: usize = 64;
/// An IK solution is the one a move took when it is this close to the move's target in every
/// joint, radians: 10⁻⁶° (the jog's θ5 choice moves a solution's roll by whole turns only; a
/// settled solution may differ from a re-solved one by rounding near a straight elbow).
pub const CHOSEN_TOL_RAD: f64 = 1e-6 * std::f64::consts::PI / 180.0;
/// Most points kept of a hold-to-jog's trace (TCP path and joints): at the cap every other point
/// is dropped, so a hold of any length keeps its whole history at a coarser spacing. The bound
/// keeps a frame's cost constant however long a hold runs: the snapshot copies the trace, the
/// scene draws it and `state()` sends it every frame (256 rows ≈ 25 KB of JSON; the plot is a few
/// hundred pixels wide).
pub const MAX_HOLD_PATH_POINTS: usize = 256;
/// A hold records one trace point per this many control periods (at most).
pub const HOLD_TRACE_EVERY: usize = 2;
/// Most simulated time one [`Teachbox::step`] catches up on for a hold (a stalled tab must not
/// leap): beyond it the hold falls behind the clock.
pub const MAX_HOLD_CATCHUP_SECS: f64 = 2.0;
/// Time for the gripper's full stroke (open ↔ closed), s.
pub const GRIPPER_SECS: f64 = 0.3;
/// Longest tool length accepted, mm.
pub const MAX_TOOL_MM: f64 = 1000.0;
/// The name of the configured home position among the stored positions (reserved).
pub const HOME_NAME: &str = "home";

/// Settings of a teachbox.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct TeachboxConfig {
    pub robot: Robot,
    pub motion: MotionLimits,
    /// The home position: from it ±10 mm jogs along every axis are reachable.
    pub home: Joints,
    /// TCP speed of an XYZ hold-to-jog at 100 % override, mm/s.
    pub hold_speed_mm_s: f64,
    /// TCP acceleration of an XYZ hold-to-jog at 100 %, mm/s².
    pub hold_accel_mm_s2: f64,
    /// Fraction of each joint's speed limit used by a joint hold-to-jog.
    pub hold_joint_speed_fraction: f64,
    /// The table top as a workspace limit of motion.
    pub table: TableLimit,
}

impl Default for TeachboxConfig {
    fn default() -> Self {
        Self {
            robot: Robot::default(),
            motion: MotionLimits::default(),
            home: HOME,
            hold_speed_mm_s: 50.0,
            hold_accel_mm_s2: 200.0,
            hold_joint_speed_fraction: 0.5,
            table: TableLimit::default(),
        }
    }
}

/// θ = (0, 60, −60, −60, 0)°: TCP at (377.5, 0, 254.3) mm with the tool pointing 60° down.
pub const HOME: Joints = {
    // const-evaluable degrees → radians
    const D: f64 = std::f64::consts::PI / 180.0;
    match Joints::from_rad_const([0.0, 60.0 * D, -60.0 * D, -60.0 * D, 0.0]) {
        Some(j) => j,
        None => Joints::ZERO,
    }
};

/// A command to the pendant (the web adapter and tests send these).
#[derive(Debug, Clone, PartialEq)]
pub enum Command {
    SetMode(Mode),
    /// Step size, mm in XYZ mode and degrees in joint mode (the same number serves both).
    SetStep(f64),
    /// Speed override, percent (1…100).
    SetOverride(f64),
    SetLanguage(Lang),
    /// Tool length d5 in mm (only at rest).
    SetToolLength(f64),
    /// One step of `key` in the direction of `sign` (switches to the key's mode).
    Jog {
        key: JogKey,
        sign: f64,
    },
    /// Press and hold: jog continuously until [`Command::HoldStop`].
    HoldStart {
        key: JogKey,
        sign: f64,
    },
    HoldStop,
    /// Emergency stop: halt at once, drop what waits.
    EmergencyStop,
    /// Synchronous move to the home position.
    Home,
    /// Synchronous move to typed joint angles (degrees).
    MoveToDeg([f64; JOINT_COUNT]),
    /// Set the arm at joint angles (degrees) without a move: a deep link, an embedded element's
    /// `joints`. At rest only; checked like a position (limits, NaN) and against the table as a
    /// move from where the arm is.
    PlaceAtDeg([f64; JOINT_COUNT]),
    /// Store the current position under a name (replaces one of the same name; a new name takes
    /// the lowest free number) or a number ("12": keeps that position's name).
    Store(String),
    /// Store the current position as `number` (the pendant's P.S, the program's `HE n`), with a
    /// name if given (else the old name stays).
    StoreAt {
        number: u16,
        name: Option<String>,
    },
    /// Define position `number` from typed angles (degrees) without moving; the page restores
    /// the positions it saved with it.
    DefineAt {
        number: u16,
        name: Option<String>,
        joints_deg: [f64; JOINT_COUNT],
    },
    /// Give position `number` a name (`None` removes the name).
    Rename {
        number: u16,
        name: Option<String>,
    },
    /// Define a stored position from typed angles (degrees) without moving (RV-M1's `PD`); the
    /// page uses it to restore the positions it saved in the browser.
    DefinePosition {
        name: String,
        joints_deg: [f64; JOINT_COUNT],
    },
    /// Synchronous move to a stored position (a number "12" or a name; "home").
    GoTo(String),
    /// Delete a stored position (a number or a name).
    Delete(String),
    /// Open or close the gripper (animated, [`GRIPPER_SECS`]).
    SetGripper(Gripper),
    /// Replace the program by these lines (each `<number> <command>`); nothing changes when a
    /// line does not parse. Stops a paused run.
    SetProgram(Vec<String>),
    /// Replace tool length, positions and program by a document's (at rest, no program running).
    LoadDocument(Box<Document>),
    /// Run the program from its first line (or go on when paused).
    RunProgram,
    /// Execute one line, then pause (from the first line when no run is under way).
    StepLine,
    /// Pause after the present line (a running move finishes).
    PauseProgram,
    /// Go on after a pause.
    ResumeProgram,
    /// End the run (a running move finishes; the emergency stop halts at once).
    StopProgram,
    /// Undo the last program edit or position change.
    Undo,
    /// Redo what was undone.
    Redo,
    /// Which Δ an XYZ step jog applies (the task's literal formula, to compare; holds and `DW`
    /// always use the corrected one).
    SetCorrection(CorrectionPolicy),
    /// Show (or hide) the second arm that carries out the same XYZ step jogs with the other
    /// policy.
    SetComparison(bool),
    /// The table clearance, mm (0 … [`MAX_TABLE_CLEARANCE_MM`]).
    SetTableClearance(f64),
    /// Set up a teaching situation: move there, select its mode and step, arm its jog.
    Situation(crate::situations::SituationName),
    /// Clear the status message.
    ClearMessage,
}

impl Command {
    /// Whether the command may be given while a program runs (settings, the stops and the
    /// program's own controls); everything that moves the arm or changes the document waits for
    /// a pause.
    pub fn allowed_while_running(&self) -> bool {
        matches!(
            self,
            Self::SetMode(_)
                | Self::SetStep(_)
                | Self::SetOverride(_)
                | Self::SetLanguage(_)
                | Self::SetCorrection(_)
                | Self::SetComparison(_)
                | Self::SetTableClearance(_)
                | Self::HoldStop
                | Self::EmergencyStop
                | Self::ClearMessage
                | Self::PauseProgram
                | Self::ResumeProgram
                | Self::StopProgram
                | Self::RunProgram
                | Self::StepLine
        )
    }
}

/// The document part of the pendant (what a file holds), kept for undo.
#[derive(Debug, Clone, PartialEq)]
struct DocState {
    positions: Arc<Vec<StoredPosition>>,
    program: Arc<Program>,
    tool_mm: f64,
}

/// What started a move (shown in the UI and the plot).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub enum MoveOrigin {
    Jog {
        key: JogKey,
        sign: f64,
        step: f64,
    },
    Hold {
        key: JogKey,
        sign: f64,
    },
    Home,
    MoveTo,
    GoTo {
        number: u16,
        name: Option<String>,
    },
    /// A line of the running program (its own line number).
    Program {
        line: u32,
    },
    /// The move to a teaching situation's start.
    Situation {
        name: crate::situations::SituationName,
    },
}

/// A planned move with everything drawn about it.
#[derive(Debug, Clone, PartialEq)]
pub struct PlannedMove {
    pub plan: JointMove,
    pub origin: MoveOrigin,
    /// The Δ correction, for XYZ jogs.
    pub correction: Option<Correction>,
    pub ik: Option<IkResult>,
    /// TCP positions along the move (joint-interpolated: not a straight line).
    pub tcp_path_mm: Vec<DVec3>,
}

/// The running (or last) move or hold-to-jog and how far it got: the snapshot's view of the
/// teachbox's motion state (built by [`Teachbox::snapshot`], never stored).
#[derive(Debug, Clone, PartialEq)]
pub struct MoveState {
    /// The move. A hold-to-jog has no plan: its `plan` is the zero-length move at the hold's
    /// start, and `tcp_path_mm` is the TCP path it traced so far.
    pub planned: PlannedMove,
    pub elapsed_secs: f64,
    pub finished: bool,
    /// For a hold-to-jog (which has no plan): the joints as they went, (seconds, joints), at most
    /// [`MAX_HOLD_PATH_POINTS`] (thinned evenly as the hold goes on); empty for a planned move.
    pub hold_trace: Vec<(f64, Joints)>,
    /// For a hold-to-jog: the joints now (or where it ended); `None` for a planned move.
    pub hold_last: Option<Joints>,
    /// Halted by the emergency stop at `elapsed_secs`.
    pub stopped: bool,
}

impl MoveState {
    /// Whether this is a hold-to-jog (the one test for it: its origin).
    pub fn is_hold(&self) -> bool {
        matches!(self.planned.origin, MoveOrigin::Hold { .. })
    }

    /// Where the move goes: the plan's target, or for a hold-to-jog (which has no plan) the
    /// joints it has reached.
    pub fn target(&self) -> Joints {
        let plan = &self.planned.plan;
        if self.is_hold() {
            self.hold_last.unwrap_or(*plan.start())
        } else {
            *plan.target()
        }
    }

    /// Joint angles over time for a plot: `samples + 1` points of the plan, or a hold's trace.
    pub fn joint_samples(&self, samples: usize) -> Vec<(f64, Joints)> {
        if self.is_hold() {
            return self.hold_trace.clone();
        }
        let plan = &self.planned.plan;
        let samples = samples.max(1);
        let end_secs = if self.stopped {
            self.elapsed_secs
        } else {
            plan.duration_secs()
        };
        (0..=samples)
            .map(|k| {
                let t = end_secs * k as f64 / samples as f64;
                (t, plan.sample(t))
            })
            .collect()
    }
}

named_enum! {
    /// Where the motion state machine is (see [`Teachbox`]'s state, [`Snapshot::motion_phase`]).
    pub enum MotionPhase {
        /// At rest; nothing waits.
        Idle = "idle",
        /// A planned move runs; a command may wait behind it.
        Moving = "moving",
        /// A hold-to-jog key is held; nothing waits.
        Holding = "holding",
        /// A released hold-to-jog brakes to rest; a command may wait for it.
        Braking = "braking",
    }
}

/// A command that waits for the running motion to end: at most one, held by the state
/// ([`Motion::Moving`] or [`Motion::Braking`]) and replaced by a newer one.
// A planned move is some 700 bytes, a waiting hold two words; there is one per teachbox.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
enum Waiting {
    /// A move, planned at once from where the running motion ends (re-timed when it starts).
    Move(PlannedMove),
    /// A hold-to-jog, started when the arm is at rest.
    Hold { key: JogKey, sign: f64 },
}

/// A planned move and how far it got.
#[derive(Debug, Clone, PartialEq)]
struct PlanRun {
    planned: PlannedMove,
    elapsed_secs: f64,
}

impl PlanRun {
    fn view(&self, finished: bool, stopped: bool) -> MoveState {
        MoveState {
            planned: self.planned.clone(),
            elapsed_secs: self.elapsed_secs,
            finished,
            hold_trace: Vec::new(),
            hold_last: None,
            stopped,
        }
    }
}

/// What a hold-to-jog did: its key, where it started, and the joints and TCP as they went.
#[derive(Debug, Clone, PartialEq)]
struct HoldTrace {
    key: JogKey,
    /// +1 or −1.
    sign: f64,
    start: Joints,
    /// Time of the control periods run so far, s.
    elapsed_secs: f64,
    /// (seconds, joints), at most [`MAX_HOLD_PATH_POINTS`]; the first is the start.
    points: Vec<(f64, Joints)>,
    /// The TCP at each of `points`.
    tcp_path_mm: Vec<DVec3>,
    /// The joints now (or where the hold ended), whatever `points` kept.
    last: Joints,
    /// Control periods since the last point, and the spacing of points (periods).
    periods: (usize, usize),
}

impl HoldTrace {
    fn new(key: JogKey, sign: f64, start: Joints, tcp_mm: DVec3) -> Self {
        Self {
            key,
            sign,
            start,
            elapsed_secs: 0.0,
            points: vec![(0.0, start)],
            tcp_path_mm: vec![tcp_mm],
            last: start,
            periods: (0, HOLD_TRACE_EVERY),
        }
    }

    /// One control period: the time, the joints now, and (every few periods) a point; at the
    /// cap, every other point is dropped and the spacing doubles.
    fn record(&mut self, dt_secs: f64, joints: Joints, tcp_mm: DVec3) {
        self.elapsed_secs += dt_secs;
        self.last = joints;
        let (count, every) = &mut self.periods;
        *count += 1;
        if *count < *every {
            return;
        }
        *count = 0;
        if self.points.len() >= MAX_HOLD_PATH_POINTS {
            thin_out(&mut self.points);
            thin_out(&mut self.tcp_path_mm);
            *every *= 2;
        }
        self.points.push((self.elapsed_secs, joints));
        self.tcp_path_mm.push(tcp_mm);
    }

    fn view(&self, finished: bool, stopped: bool) -> MoveState {
        MoveState {
            planned: PlannedMove {
                // Only the view has a plan (of zero length, at the start): a hold has none.
                plan: JointMove::plan(&self.start, &self.start, &MotionLimits::default()),
                origin: MoveOrigin::Hold {
                    key: self.key,
                    sign: self.sign,
                },
                correction: None,
                ik: None,
                tcp_path_mm: self.tcp_path_mm.clone(),
            },
            elapsed_secs: self.elapsed_secs,
            finished,
            hold_trace: self.points.clone(),
            hold_last: Some(self.last),
            stopped,
        }
    }
}

/// A running hold-to-jog: the controller, the simulated time owed to its control periods, and
/// its trace.
#[derive(Debug, Clone, PartialEq)]
struct HoldRun {
    /// The controller. Its `releasing` flag is not state: it is set from the [`Motion`] variant
    /// (`Braking`) before every control period.
    jog: HoldJog,
    /// Simulated time owed to the control periods, s.
    clock_secs: f64,
    trace: HoldTrace,
}

impl HoldRun {
    /// Whether this hold is of `key` in the direction of `sign` (±1).
    fn is(&self, key: JogKey, sign: f64) -> bool {
        self.jog.path == hold_path(key) && self.jog.sign == sign
    }
}

/// The move or hold that ended last (kept for the plot and the readouts).
// One per teachbox, like the state it is part of: boxing would save nothing worth an allocation.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
enum Finished {
    /// A planned move: at its target (`elapsed_secs` is its duration), or halted by the
    /// emergency stop (`stopped`) at `elapsed_secs`.
    Move { run: PlanRun, stopped: bool },
    /// A hold-to-jog: braked to rest or onto a bound, or halted by the emergency stop.
    Hold { trace: HoldTrace, stopped: bool },
}

impl Finished {
    fn view(&self) -> MoveState {
        match self {
            Self::Move { run, stopped } => run.view(true, *stopped),
            Self::Hold { trace, stopped } => trace.view(true, *stopped),
        }
    }
}

/// The teachbox's motion: exactly one of these. A waiting command has one place (`Moving` and
/// `Braking` hold at most one); a held hold has none (any command releases it into `Braking`).
// A moving state with a waiting move is two planned moves; there is one state per teachbox.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
enum Motion {
    /// At rest, with the move or hold that ended last (none yet after the start).
    Idle { last: Option<Finished> },
    /// A planned move runs to its target; `waiting` starts when it is there.
    Moving {
        run: PlanRun,
        waiting: Option<Waiting>,
    },
    /// A hold-to-jog runs with its key held.
    Holding { hold: HoldRun },
    /// A released hold-to-jog brakes to rest under the joint limits; `waiting` starts when the
    /// arm is at rest.
    Braking {
        hold: HoldRun,
        waiting: Option<Waiting>,
    },
}

impl Motion {
    fn phase(&self) -> MotionPhase {
        match self {
            Self::Idle { .. } => MotionPhase::Idle,
            Self::Moving { .. } => MotionPhase::Moving,
            Self::Holding { .. } => MotionPhase::Holding,
            Self::Braking { .. } => MotionPhase::Braking,
        }
    }

    fn waiting(&self) -> Option<&Waiting> {
        match self {
            Self::Moving { waiting, .. } | Self::Braking { waiting, .. } => waiting.as_ref(),
            Self::Idle { .. } | Self::Holding { .. } => None,
        }
    }

    /// The snapshot's view: the running move or hold, or the last one.
    fn view(&self) -> Option<MoveState> {
        match self {
            Self::Idle { last } => last.as_ref().map(Finished::view),
            Self::Moving { run, .. } => Some(run.view(false, false)),
            Self::Holding { hold } | Self::Braking { hold, .. } => {
                Some(hold.trace.view(false, false))
            }
        }
    }
}

/// Drops every other element, keeping the first.
fn thin_out<T>(v: &mut Vec<T>) {
    let mut i = 0;
    v.retain(|_| {
        i += 1;
        i % 2 == 1
    });
}

/// A message in the status line: a refusal, or a note.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Status {
    Refused {
        refusal: Refusal,
    },
    Stopped {
        joints_deg: [f64; JOINT_COUNT],
    },
    /// A hold braked and stopped before a pose that is refused.
    HoldEnded {
        refusal: Refusal,
    },
    /// A joint hold braked and stopped on the joint's bound (`limit.value_deg` is the bound).
    HoldAtLimit {
        limit: JointOutOfLimit,
    },
    /// A jog turns a joint far more than its step suggests (near the waist axis a millimetre can
    /// swing the waist by tens of degrees): the move runs, the student is told.
    LargeTurn {
        joint: usize,
        turn_deg: f64,
        step_mm: f64,
    },
    /// `Store` made a new position: where it went (its number, its name) and what it holds.
    Stored {
        number: u16,
        name: Option<String>,
        joints_deg: [f64; JOINT_COUNT],
    },
    /// `Store` replaced a stored position of that name; its old angles, so nothing is lost unseen.
    Overwritten {
        number: u16,
        name: Option<String>,
        previous_deg: [f64; JOINT_COUNT],
    },
}

/// (The status texts are in the catalogue: `Status::message` in `src/refusal.rs`.)
impl Status {
    /// Whether this is an error (a refused command: the robot stayed where it was) rather than a
    /// note (an emergency stop, a hold that braked to rest before a refused pose or on a bound).
    pub fn is_error(&self) -> bool {
        matches!(self, Self::Refused { .. })
    }
}

/// The pendant state machine.
#[derive(Debug, Clone)]
pub struct Teachbox {
    config: TeachboxConfig,
    mode: Mode,
    step: f64,
    override_percent: f64,
    lang: Lang,
    joints: Joints,
    /// The one motion state (idle, moving, holding, braking) with what waits.
    motion: Motion,
    last_correction: Option<Correction>,
    /// `last_correction` is the would-be correction of a refused XYZ jog: why it was refused.
    correction_refusal: Option<Refusal>,
    correction_policy: CorrectionPolicy,
    /// The second arm of the literal ↔ corrected comparison, when shown.
    comparison: Option<Comparison>,
    /// The teaching situation set up last and its armed jog.
    situation: Option<ArmedSituation>,
    last_ik: Option<IkResult>,
    status: Option<Status>,
    /// Counts every status set: a successful command that set none clears the old one.
    status_serial: u64,
    /// Sorted by number, numbers unique. Shared with snapshots and the undo history (a snapshot
    /// per frame copies a pointer, not 629 positions); changed through `Arc::make_mut`, so a
    /// changed list is a new allocation ([`Snapshot::positions`] tells a change by `Arc::ptr_eq`).
    positions: Arc<Vec<StoredPosition>>,
    /// The program and where its run is.
    runner: Runner,
    /// Document states before the last changes, and the undone ones.
    undo: Vec<DocState>,
    redo: Vec<DocState>,
    /// The gripper: what it was told, and how far open it is (1 open … 0 closed, animated).
    gripper: Gripper,
    gripper_opening: f64,
}

impl Default for Teachbox {
    fn default() -> Self {
        Self::new(TeachboxConfig::default())
    }
}

impl Teachbox {
    /// A pendant at the home position, joint mode, step 10, override 100 %.
    pub fn new(config: TeachboxConfig) -> Self {
        Self {
            joints: config.home,
            config,
            mode: Mode::Joint,
            step: 10.0,
            override_percent: MAX_OVERRIDE_PERCENT,
            lang: Lang::En,
            motion: Motion::Idle { last: None },
            last_correction: None,
            correction_refusal: None,
            correction_policy: CorrectionPolicy::Corrected,
            comparison: None,
            situation: None,
            last_ik: None,
            status: None,
            status_serial: 0,
            positions: Arc::new(Vec::new()),
            runner: Runner::default(),
            undo: Vec::new(),
            redo: Vec::new(),
            gripper: Gripper::Open,
            gripper_opening: 1.0,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &TeachboxConfig {
        &self.config
    }

    /// The language of messages.
    pub fn lang(&self) -> Lang {
        self.lang
    }

    /// The present joint angles.
    pub fn joints(&self) -> Joints {
        self.joints
    }

    /// A move is running or a hold-to-jog is active (held or braking); what waits waits behind
    /// one of them.
    pub fn is_moving(&self) -> bool {
        self.motion_phase() != MotionPhase::Idle
    }

    /// Where the motion state machine is.
    pub fn motion_phase(&self) -> MotionPhase {
        self.motion.phase()
    }

    /// Takes the motion state out to move it into its next state (idle in the meantime).
    fn take_motion(&mut self) -> Motion {
        std::mem::replace(&mut self.motion, Motion::Idle { last: None })
    }

    /// The joints the robot will be at when the running move ends.
    fn plan_origin(&self) -> Joints {
        match &self.motion {
            // A hold-to-jog has no target: it ends where it brakes to rest if released now.
            Motion::Holding { hold } | Motion::Braking { hold, .. } => {
                hold.jog.predicted_stop(&self.config.robot, &self.joints)
            }
            Motion::Moving { run, .. } => *run.planned.plan.target(),
            Motion::Idle { .. } => self.joints,
        }
    }

    fn hold_settings(&self) -> HoldSettings {
        let k = self.override_percent / 100.0;
        HoldSettings {
            limits: self.limits(),
            tcp_speed_mm_s: self.config.hold_speed_mm_s * k,
            tcp_accel_mm_s2: self.config.hold_accel_mm_s2 * k * k,
            joint_speed_fraction: self.config.hold_joint_speed_fraction,
            table: self.config.table,
        }
    }

    /// Applies a command. A refusal is also kept as the status message; nothing else changes.
    ///
    /// # Errors
    /// The [`Refusal`] that says why the command was not carried out.
    /// A successful command replaces the status: it sets its own note, or clears what was shown
    /// (a refusal never outlives the next thing that worked). Switching the language, releasing a
    /// hold key and clearing keep it.
    pub fn handle(&mut self, command: Command) -> Result<(), Refusal> {
        let keeps_status = matches!(
            command,
            Command::SetLanguage(_) | Command::HoldStop | Command::ClearMessage
        );
        let serial = self.status_serial;
        let result = self.apply(command);
        match &result {
            Err(refusal) => self.set_status(Status::Refused {
                refusal: refusal.clone(),
            }),
            Ok(()) if !keeps_status && self.status_serial == serial => self.status = None,
            Ok(()) => {}
        }
        result
    }

    fn set_status(&mut self, status: Status) {
        self.status = Some(status);
        self.status_serial += 1;
    }

    fn apply(&mut self, command: Command) -> Result<(), Refusal> {
        if self.runner.status == ProgramStatus::Running && !command.allowed_while_running() {
            return Err(Refusal::ProgramRunning);
        }
        match command {
            Command::SetMode(mode) => self.mode = mode,
            Command::SetStep(step) => {
                self.step = checked_positive(Quantity::Step, step, MAX_STEP)?;
            }
            Command::SetOverride(percent) => {
                self.override_percent = checked_range(
                    Quantity::Override,
                    percent,
                    MIN_OVERRIDE_PERCENT,
                    MAX_OVERRIDE_PERCENT,
                )?;
                // As on a real pendant, the override acts on the running move at once: the rest
                // is re-timed from where the arm is, at its present speed.
                let limits = self.limits();
                if let Motion::Moving { run, .. } = &mut self.motion {
                    run.planned.plan = run.planned.plan.continued(run.elapsed_secs, &limits);
                    run.elapsed_secs = 0.0;
                }
                if let Some(c) = &mut self.comparison {
                    c.retime(&limits);
                }
            }
            Command::SetLanguage(lang) => self.lang = lang,
            Command::SetToolLength(mm) => {
                let mm = checked_positive(Quantity::ToolLength, mm, MAX_TOOL_MM)?;
                self.at_rest(AtRestOnly::SetToolLength)?;
                if mm != self.config.robot.geometry.tool_mm {
                    self.remember();
                    self.set_tool(mm);
                }
            }
            Command::Jog { key, sign } => {
                let sign = checked_sign(sign)?;
                checked_key(key)?;
                let from = self.plan_origin();
                let amount = sign * self.step;
                self.compare_jog(&from, key, amount);
                let planned = match self.plan_jog(&from, key, amount) {
                    Ok(planned) => planned,
                    Err(refusal) => {
                        self.keep_refused_correction(&from, key, amount, &refusal);
                        return Err(refusal);
                    }
                };
                self.mode = key.mode();
                self.keep_situation_if_armed(key, sign);
                // The literal formula's flip in a trap is the case's own sentence, not this note
                // (whose reason, a TCP near the waist axis, would not be true).
                let literal_trap = planned.correction.is_some_and(|c| {
                    c.policy == CorrectionPolicy::Literal
                        && c.case != crate::correction::CorrectionCase::Normal
                });
                let note = (!literal_trap)
                    .then(|| teaching::large_turn(&from, planned.plan.target(), key, amount))
                    .flatten();
                self.enqueue(planned);
                if let Some(note) = note {
                    self.set_status(note);
                }
            }
            Command::HoldStart { key, sign } => {
                let sign = checked_sign(sign)?;
                checked_key(key)?;
                self.mode = key.mode();
                self.situation = None;
                self.comparison_follow();
                let waiting = Some(Waiting::Hold { key, sign });
                self.motion = match self.take_motion() {
                    // The same key pressed again while braking: hold on (what waited is dropped).
                    Motion::Holding { hold } | Motion::Braking { hold, .. }
                        if hold.is(key, sign) =>
                    {
                        Motion::Holding { hold }
                    }
                    // Another hold: brake this one first.
                    Motion::Holding { hold } | Motion::Braking { hold, .. } => {
                        Motion::Braking { hold, waiting }
                    }
                    Motion::Moving { run, .. } => Motion::Moving { run, waiting },
                    Motion::Idle { .. } => self.start_hold(key, sign),
                };
            }
            Command::HoldStop => {
                // Releases the hold; a hold that waits is dropped (its key is up), a move stays.
                let unless_hold =
                    |w: Option<Waiting>| w.filter(|w| !matches!(w, Waiting::Hold { .. }));
                self.motion = match self.take_motion() {
                    Motion::Holding { hold } => Motion::Braking {
                        hold,
                        waiting: None,
                    },
                    Motion::Braking { hold, waiting } => Motion::Braking {
                        hold,
                        waiting: unless_hold(waiting),
                    },
                    Motion::Moving { run, waiting } => Motion::Moving {
                        run,
                        waiting: unless_hold(waiting),
                    },
                    idle @ Motion::Idle { .. } => idle,
                };
            }
            Command::EmergencyStop => {
                // Halts at once, without braking: the one command allowed to break the limits.
                // What waited is dropped with the running state.
                let last = match self.take_motion() {
                    Motion::Idle { last } => last,
                    Motion::Moving { run, .. } => Some(Finished::Move { run, stopped: true }),
                    Motion::Holding { hold } | Motion::Braking { hold, .. } => {
                        Some(Finished::Hold {
                            trace: hold.trace,
                            stopped: true,
                        })
                    }
                };
                self.motion = Motion::Idle { last };
                if self.runner.is_active() {
                    self.runner.status = ProgramStatus::Stopped;
                    self.runner.wait = None;
                }
                self.set_status(Status::Stopped {
                    joints_deg: self.joints.deg(),
                });
                if let Some(c) = &mut self.comparison {
                    c.halt();
                }
            }
            Command::Home => {
                let target = self.config.home;
                let planned = self.plan_joint_move(target, MoveOrigin::Home)?;
                self.enqueue(planned);
            }
            Command::MoveToDeg(deg) => {
                let target = Joints::from_deg(deg).map_err(|e| Refusal::NotFinite {
                    what: Quantity::Joint(e.joint),
                })?;
                let planned = self.plan_joint_move(target, MoveOrigin::MoveTo)?;
                self.enqueue(planned);
            }
            Command::PlaceAtDeg(deg) => {
                self.at_rest(AtRestOnly::Place)?;
                let target = self.checked_position(deg)?;
                // The table as for a move from here: a pose below it is refused.
                let geometry = &self.config.robot.geometry;
                self.config.table.check(geometry, &self.joints, &target)?;
                self.joints = target;
                // Nothing of the last move belongs to this pose: no ghost, path, correction or IK.
                self.motion = Motion::Idle { last: None };
                self.last_correction = None;
                self.correction_refusal = None;
                self.last_ik = None;
                self.situation = None;
                self.status = None;
            }
            Command::Store(name) => {
                self.at_rest(AtRestOnly::Store)?;
                let reference = PositionRef::parse(&name)?;
                let previous = self.put_by_ref(&reference, self.joints)?;
                // Overwriting is what a pendant's store key does; say so, with the old angles.
                // A new position says where it went.
                let status = self.stored_status(&reference, previous);
                self.set_status(status);
            }
            Command::StoreAt { number, name } => {
                self.at_rest(AtRestOnly::Store)?;
                let set_name = name.is_some();
                let previous = self.put_position(number, name, set_name, self.joints)?;
                let status = self.stored_status(&PositionRef::Number(number), previous);
                self.set_status(status);
            }
            Command::DefinePosition { name, joints_deg } => {
                let joints = self.checked_position(joints_deg)?;
                // Restoring "home" as it is configured is a no-op (older pages saved it too).
                let same_as_home = joints.distance_sq(&self.config.home) <= 1e-18;
                if !(name.trim() == HOME_NAME && same_as_home) {
                    self.put_by_ref(&PositionRef::parse(&name)?, joints)?;
                }
            }
            Command::DefineAt {
                number,
                name,
                joints_deg,
            } => {
                let joints = self.checked_position(joints_deg)?;
                let set_name = name.is_some();
                self.put_position(number, name, set_name, joints)?;
            }
            Command::Rename { number, name } => self.rename_position(number, name)?,
            Command::GoTo(name) => {
                let (target, number, name) = if name.trim() == HOME_NAME {
                    (self.config.home, 0, Some(HOME_NAME.to_string()))
                } else {
                    let reference = PositionRef::parse(&name)?;
                    let p = self
                        .resolve(&reference)
                        .and_then(|n| self.position_at(n))
                        .ok_or_else(|| match &reference {
                            PositionRef::Number(number) => {
                                Refusal::UndefinedPosition { number: *number }
                            }
                            PositionRef::Name(name) => {
                                Refusal::UnknownPosition { name: name.clone() }
                            }
                        })?;
                    (p.joints, p.number, p.name.clone())
                };
                let planned = self.plan_joint_move(target, MoveOrigin::GoTo { number, name })?;
                self.enqueue(planned);
            }
            Command::Delete(name) => {
                self.delete_position(&name)?;
            }
            Command::SetGripper(gripper) => self.gripper = gripper,
            Command::SetProgram(lines) => {
                let program = Program::from_lines(&lines)
                    .map_err(|errors| Refusal::InvalidProgram { errors })?;
                if *self.runner.program != program {
                    self.remember();
                    self.set_program_unchecked(Arc::new(program));
                }
            }
            Command::LoadDocument(document) => {
                self.at_rest(AtRestOnly::LoadDocument)?;
                self.remember();
                let Document {
                    tool_mm,
                    positions,
                    program,
                } = *document;
                self.set_tool(tool_mm);
                self.positions = Arc::new(positions);
                self.set_program_unchecked(Arc::new(program));
            }
            Command::RunProgram | Command::StepLine
                if self.runner.status == ProgramStatus::Running =>
            {
                return Err(Refusal::ProgramRunning);
            }
            Command::RunProgram => {
                if self.runner.status == ProgramStatus::Paused {
                    self.runner.single_step = false;
                    self.runner.status = ProgramStatus::Running;
                } else {
                    self.start_run(false)?;
                }
            }
            Command::StepLine => {
                if self.runner.status == ProgramStatus::Paused {
                    self.runner.single_step = true;
                    self.runner.status = ProgramStatus::Running;
                } else {
                    self.start_run(true)?;
                }
            }
            Command::PauseProgram => {
                if self.runner.status != ProgramStatus::Running {
                    return Err(Refusal::ProgramNotRunning);
                }
                self.runner.status = ProgramStatus::Paused;
            }
            Command::ResumeProgram => {
                if self.runner.status != ProgramStatus::Paused {
                    return Err(Refusal::ProgramNotPaused);
                }
                self.runner.single_step = false;
                self.runner.status = ProgramStatus::Running;
            }
            Command::StopProgram => {
                if !self.runner.is_active() {
                    return Err(Refusal::ProgramNotRunning);
                }
                self.runner.status = ProgramStatus::Stopped;
                self.runner.wait = None;
            }
            Command::Undo => self.undo()?,
            Command::Redo => self.redo()?,
            Command::SetCorrection(policy) => {
                if policy != self.correction_policy {
                    self.correction_policy = policy;
                    self.comparison_follow();
                }
            }
            Command::SetComparison(on) => {
                self.comparison = on.then(|| Comparison::following(self.joints));
            }
            Command::SetTableClearance(mm) => {
                self.config.table.clearance_mm =
                    checked_range(Quantity::TableClearance, mm, 0.0, MAX_TABLE_CLEARANCE_MM)?;
            }
            Command::Situation(name) => self.set_up_situation(name)?,
            Command::ClearMessage => self.status = None,
        }
        Ok(())
    }
    /// Refused while the arm moves (what needs rest) or a program runs.
    fn at_rest(&self, what: AtRestOnly) -> Result<(), Refusal> {
        if self.is_moving() || self.runner.status == ProgramStatus::Running {
            return Err(Refusal::Busy { what });
        }
        Ok(())
    }

    /// Typed angles of a position: finite and in range.
    fn checked_position(&self, joints_deg: [f64; JOINT_COUNT]) -> Result<Joints, Refusal> {
        let joints = Joints::from_deg(joints_deg).map_err(|e| Refusal::NotFinite {
            what: Quantity::Joint(e.joint),
        })?;
        self.config
            .robot
            .limits
            .check(&joints)
            .map_err(|limit| Refusal::JointOutOfLimit { limit })?;
        Ok(joints)
    }

    /// Sets the tool length (checked by the caller); the last correction and IK no longer apply.
    fn set_tool(&mut self, tool_mm: f64) {
        if self.config.robot.geometry.tool_mm != tool_mm {
            self.config.robot.geometry.tool_mm = tool_mm;
            self.last_correction = None;
            self.last_ik = None;
        }
    }

    /// Replaces the program; a run under way ends (its lines are gone).
    fn set_program_unchecked(&mut self, program: Arc<Program>) {
        self.runner = Runner {
            program,
            ..Runner::default()
        };
    }

    /// Starts a run of the program from its first line.
    fn start_run(&mut self, single_step: bool) -> Result<(), Refusal> {
        if self.runner.program.lines.is_empty() {
            return Err(Refusal::NoProgram);
        }
        if self.is_moving() {
            return Err(Refusal::Busy {
                what: AtRestOnly::RunProgram,
            });
        }
        self.status = None;
        self.runner.start(single_step);
        Ok(())
    }

    /// The program, its run, and what its lines did.
    pub fn program(&self) -> &Runner {
        &self.runner
    }

    /// The stored positions, by number.
    pub fn positions(&self) -> &[StoredPosition] {
        &self.positions
    }

    /// The document now: tool length, positions, program (what a file holds).
    pub fn document(&self) -> Document {
        Document {
            tool_mm: self.config.robot.geometry.tool_mm,
            positions: (*self.positions).clone(),
            program: (*self.runner.program).clone(),
        }
    }

    fn limits(&self) -> MotionLimits {
        self.config.motion.scaled(self.override_percent)
    }

    fn plan_jog(&self, from: &Joints, key: JogKey, amount: f64) -> Result<PlannedMove, Refusal> {
        let robot = &self.config.robot;
        let (target, correction, ik) = match key {
            JogKey::Axis(axis) => {
                let jog = plan_xyz_jog_with(robot, from, axis, amount, self.correction_policy)?;
                (jog.target, Some(jog.correction), Some(jog.ik))
            }
            JogKey::Joint(i) => {
                let mut rad = from.rad();
                rad[i] += amount.to_radians();
                let target = crate::correction::checked_target(robot, rad)?;
                (target, None, ik_near(robot, &target, from))
            }
            JogKey::Pose(pose) => {
                let jog = plan_pose_jog(robot, from, pose, amount)?;
                (jog.target, None, Some(jog.ik))
            }
        };
        let origin = MoveOrigin::Jog {
            key,
            sign: amount.signum(),
            step: amount.abs(),
        };
        self.planned(from, target, origin, correction, ik)
    }

    fn plan_joint_move(&self, target: Joints, origin: MoveOrigin) -> Result<PlannedMove, Refusal> {
        let from = self.plan_origin();
        self.config
            .robot
            .limits
            .check(&target)
            .map_err(|limit| Refusal::JointOutOfLimit { limit })?;
        let ik = ik_near(&self.config.robot, &target, &target);
        self.planned(&from, target, origin, None, ik)
    }

    fn planned(
        &self,
        from: &Joints,
        target: Joints,
        origin: MoveOrigin,
        correction: Option<Correction>,
        ik: Option<IkResult>,
    ) -> Result<PlannedMove, Refusal> {
        self.config
            .table
            .check(&self.config.robot.geometry, from, &target)?;
        let plan = JointMove::plan(from, &target, &self.limits());
        let geometry = &self.config.robot.geometry;
        let tcp_path_mm = (0..=PATH_SAMPLES)
            .map(|k| {
                let t = plan.duration_secs() * k as f64 / PATH_SAMPLES as f64;
                forward(geometry, &plan.sample(t)).translation
            })
            .collect();
        Ok(PlannedMove {
            plan,
            origin,
            correction,
            ik,
            tcp_path_mm,
        })
    }

    /// Starts a planned move now, or lets it wait (replacing what waited) behind the running move
    /// or the hold, which it releases.
    fn enqueue(&mut self, planned: PlannedMove) {
        let waiting = Some(Waiting::Move(planned));
        self.motion = match self.take_motion() {
            Motion::Holding { hold } | Motion::Braking { hold, .. } => {
                Motion::Braking { hold, waiting }
            }
            Motion::Moving { run, .. } => Motion::Moving { run, waiting },
            Motion::Idle { .. } => {
                let Some(Waiting::Move(planned)) = waiting else {
                    unreachable!("a move was just put there")
                };
                self.start(planned, true)
            }
        };
    }

    /// The state after starting a planned move from where the arm is: moving, or (a move of
    /// zero length) at rest on its target.
    fn start(&mut self, mut planned: PlannedMove, clear_status: bool) -> Motion {
        // Re-timed with the override of now (it may have changed while the move waited); the
        // joint path, and so the drawn TCP path, stay the same. A move that waited behind a hold
        // starts where the hold braked to (its prediction, up to rounding).
        planned.plan = JointMove::plan(&self.joints, planned.plan.target(), &self.limits());
        if let Some(c) = planned.correction {
            self.last_correction = Some(c);
            self.correction_refusal = None;
        } else {
            self.comparison_follow();
        }
        // Any other move disarms the situation (its own start and its own jog keep it).
        let keeps_situation = match (&planned.origin, self.situation) {
            (MoveOrigin::Situation { .. }, _) => true,
            (MoveOrigin::Jog { key, sign, .. }, Some(armed)) => {
                armed.key == *key && armed.sign == *sign
            }
            _ => false,
        };
        if !keeps_situation {
            self.situation = None;
        }
        if let Some(ik) = &planned.ik {
            self.last_ik = Some(ik.clone());
        }
        if clear_status {
            self.status = None;
        }
        let run = PlanRun {
            planned,
            elapsed_secs: 0.0,
        };
        if run.planned.plan.duration_secs() <= 0.0 {
            self.joints = *run.planned.plan.target();
            Motion::Idle {
                last: Some(Finished::Move {
                    run,
                    stopped: false,
                }),
            }
        } else {
            Motion::Moving { run, waiting: None }
        }
    }

    /// The state after starting a hold-to-jog from where the arm is.
    fn start_hold(&mut self, key: JogKey, sign: f64) -> Motion {
        self.status = None;
        let tcp = forward(&self.config.robot.geometry, &self.joints).translation;
        Motion::Holding {
            hold: HoldRun {
                jog: HoldJog::new(hold_path(key), sign, self.hold_settings()),
                clock_secs: 0.0,
                trace: HoldTrace::new(key, sign, self.joints, tcp),
            },
        }
    }

    /// The state after a move or hold ended (`last`): the waiting move or hold, if any.
    fn start_next(&mut self, last: Finished, waiting: Option<Waiting>) -> Motion {
        match waiting {
            Some(Waiting::Move(next)) => self.start(next, false),
            Some(Waiting::Hold { key, sign }) => self.start_hold(key, sign),
            None => Motion::Idle { last: Some(last) },
        }
    }

    /// Advances time by `dt_secs` (negative, NaN or infinite steps are ignored).
    pub fn step(&mut self, dt_secs: f64) {
        if !(dt_secs.is_finite() && dt_secs > 0.0) {
            return;
        }
        self.step_motion(dt_secs);
        if let Some(c) = &mut self.comparison {
            c.step(dt_secs);
        }
        self.step_gripper(dt_secs);
        self.step_program(dt_secs);
    }

    /// The fingers move towards what they were told, the full stroke in [`GRIPPER_SECS`].
    fn step_gripper(&mut self, dt_secs: f64) {
        let target = if self.gripper == Gripper::Open {
            1.0
        } else {
            0.0
        };
        let reach = dt_secs / GRIPPER_SECS;
        let gap = target - self.gripper_opening;
        self.gripper_opening = if gap.abs() <= reach {
            target
        } else {
            self.gripper_opening + reach.copysign(gap)
        };
    }

    fn step_motion(&mut self, dt_secs: f64) {
        match &mut self.motion {
            Motion::Idle { .. } => {}
            Motion::Holding { .. } | Motion::Braking { .. } => {
                self.step_hold(dt_secs.min(MAX_HOLD_CATCHUP_SECS));
            }
            Motion::Moving { run, .. } => {
                run.elapsed_secs += dt_secs;
                let plan = &run.planned.plan;
                self.joints = plan.sample(run.elapsed_secs);
                if run.elapsed_secs >= plan.duration_secs() {
                    run.elapsed_secs = plan.duration_secs();
                    self.joints = *plan.target();
                    let Motion::Moving { run, waiting } = self.take_motion() else {
                        unreachable!("matched as moving")
                    };
                    let last = Finished::Move {
                        run,
                        stopped: false,
                    };
                    self.motion = self.start_next(last, waiting);
                }
            }
        }
    }

    /// Runs the hold's control periods that fit into the time owed.
    fn step_hold(&mut self, dt_secs: f64) {
        let (hold, braking) = match &mut self.motion {
            Motion::Holding { hold } => (hold, false),
            Motion::Braking { hold, .. } => (hold, true),
            Motion::Idle { .. } | Motion::Moving { .. } => return,
        };
        let robot = &self.config.robot;
        hold.clock_secs += dt_secs;
        // (A hair of slack so that 0.25 s is 25 periods, not 24 and a remainder.)
        let why = loop {
            if hold.clock_secs < HOLD_PERIOD_SECS * (1.0 - 1e-9) {
                return;
            }
            hold.clock_secs = (hold.clock_secs - HOLD_PERIOD_SECS).max(0.0);
            // The state says whether the key is held; the controller only reads it.
            hold.jog.releasing = braking;
            match hold.jog.advance(robot, &self.joints) {
                HoldStep::Moved {
                    joints,
                    correction,
                    ik,
                } => {
                    self.joints = joints;
                    if let Some(c) = correction {
                        self.last_correction = Some(c);
                        self.correction_refusal = None;
                    }
                    if let Some(ik) = ik {
                        self.last_ik = Some(ik);
                    } else if matches!(hold.jog.path, HoldPath::Joint(_)) {
                        self.last_ik = ik_near(robot, &joints, &joints);
                    }
                    let tcp = forward(&robot.geometry, &joints).translation;
                    hold.trace.record(HOLD_PERIOD_SECS, joints, tcp);
                }
                HoldStep::Ended(why) => break why,
            }
        };
        // The arm rests at the joints of the last period; the rest of the time owed is dropped.
        let (mut trace, waiting) = match self.take_motion() {
            Motion::Holding { hold } => (hold.trace, None),
            Motion::Braking { hold, waiting } => (hold.trace, waiting),
            Motion::Idle { .. } | Motion::Moving { .. } => unreachable!("matched as a hold"),
        };
        trace.last = self.joints;
        match why {
            HoldEnd::Released => {}
            HoldEnd::AtLimit(limit) => self.set_status(Status::HoldAtLimit { limit }),
            HoldEnd::Blocked(refusal) => self.set_status(Status::HoldEnded { refusal }),
        }
        let last = Finished::Hold {
            trace,
            stopped: false,
        };
        self.motion = self.start_next(last, waiting);
    }

    /// Everything a UI needs for one frame.
    pub fn snapshot(&self) -> Snapshot {
        let base_from_tool = forward(&self.config.robot.geometry, &self.joints);
        let motion_phase = self.motion_phase();
        Snapshot {
            mode: self.mode,
            step: self.step,
            override_percent: self.override_percent,
            lang: self.lang,
            robot: self.config.robot,
            joints: self.joints,
            base_from_tool,
            moving: motion_phase != MotionPhase::Idle,
            // The key is held; after the release the hold brakes with `moving` still set.
            holding: motion_phase == MotionPhase::Holding,
            waiting: self.motion.waiting().is_some(),
            motion_phase,
            motion: self.motion.view(),
            correction: self.last_correction,
            correction_refusal: self.correction_refusal.clone(),
            correction_policy: self.correction_policy,
            comparison: self.comparison_view(),
            situation: self.situation_view(),
            table_clearance_mm: self.config.table.clearance_mm,
            motion_limits: self.limits(),
            ik: self.last_ik.clone(),
            status: self.status.clone(),
            positions: self.positions.clone(),
            program: ProgramView::of(&self.runner),
            gripper: self.gripper,
            gripper_opening: self.gripper_opening,
            undo_depth: self.undo.len(),
            redo_depth: self.redo.len(),
        }
    }
}

/// The Rückwärtsrechnung of a joint target's pose (for the readout), solved near `near`.
fn ik_near(robot: &Robot, target: &Joints, near: &Joints) -> Option<IkResult> {
    robot
        .inverse_computed(&forward(&robot.geometry, target), Some(near))
        .ok()
}

fn checked_range(what: Quantity, value: f64, min: f64, max: f64) -> Result<f64, Refusal> {
    if !value.is_finite() {
        return Err(Refusal::NotFinite { what });
    }
    if !(min..=max).contains(&value) {
        return Err(Refusal::OutOfRange {
            what,
            value,
            min,
            max,
        });
    }
    Ok(value)
}

/// A setting in (0, max].
fn checked_positive(what: Quantity, value: f64, max: f64) -> Result<f64, Refusal> {
    if !value.is_finite() {
        return Err(Refusal::NotFinite { what });
    }
    if !(value > 0.0 && value <= max) {
        return Err(Refusal::NotPositive { what, value, max });
    }
    Ok(value)
}

fn checked_sign(sign: f64) -> Result<f64, Refusal> {
    if !sign.is_finite() {
        return Err(Refusal::NotFinite {
            what: Quantity::JogDirection,
        });
    }
    if sign == 0.0 {
        return Err(Refusal::ZeroDirection);
    }
    Ok(sign.signum())
}

fn hold_path(key: JogKey) -> HoldPath {
    match key {
        JogKey::Joint(i) => HoldPath::Joint(i),
        JogKey::Axis(axis) => HoldPath::Axis(axis),
        JogKey::Pose(pose) => HoldPath::Pose(pose),
    }
}

fn checked_key(key: JogKey) -> Result<(), Refusal> {
    match key {
        JogKey::Joint(i) if i >= JOINT_COUNT => Err(Refusal::OutOfRange {
            what: Quantity::JointNumber,
            value: (i + 1) as f64,
            min: 1.0,
            max: JOINT_COUNT as f64,
        }),
        _ => Ok(()),
    }
}

/// Which of the large parts of a [`UiState`] that rarely change it carries
/// ([`Snapshot::ui_state_with`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct UiParts {
    /// `positions` (629 at most, each with its Movemaster pose).
    pub positions: bool,
    /// `program.lines`.
    pub program_lines: bool,
}

impl UiParts {
    /// Everything (`state()`).
    pub const ALL: Self = Self {
        positions: true,
        program_lines: true,
    };
}

/// One frame's view of the pendant: the web layer renders this and never reaches inside.
#[derive(Debug, Clone, PartialEq)]
pub struct Snapshot {
    pub mode: Mode,
    pub step: f64,
    pub override_percent: f64,
    pub lang: Lang,
    pub robot: Robot,
    pub joints: Joints,
    pub base_from_tool: DAffine3,
    /// A move or hold-to-jog is running.
    pub moving: bool,
    /// A hold-to-jog key is held (after the release the arm brakes with `moving` still set).
    pub holding: bool,
    /// A command waits behind the running move or the braking hold.
    pub waiting: bool,
    /// Where the motion state machine is (`moving`, `holding` and `waiting` follow from it and
    /// the one waiting command).
    pub motion_phase: MotionPhase,
    /// The running or last move or hold-to-jog.
    pub motion: Option<MoveState>,
    /// The Δ correction of the last XYZ jog (or the would-be one of a refused XYZ jog).
    pub correction: Option<Correction>,
    /// `correction` belongs to a refused XYZ jog: why it was refused.
    pub correction_refusal: Option<Refusal>,
    /// Which Δ XYZ step jogs apply.
    pub correction_policy: CorrectionPolicy,
    /// The second arm of the literal ↔ corrected comparison, when shown.
    pub comparison: Option<ComparisonView>,
    /// The teaching situation set up last, with its armed jog.
    pub situation: Option<SituationView>,
    /// The table clearance in force, mm.
    pub table_clearance_mm: f64,
    /// The joints' speed and acceleration limits at the present override.
    pub motion_limits: MotionLimits,
    /// The IK result of the running or last move's target (every move has one).
    pub ik: Option<IkResult>,
    pub status: Option<Status>,
    /// The stored positions, by number (shared with the teachbox: a new `Arc` whenever they
    /// changed, so `Arc::ptr_eq` with an earlier snapshot's says "unchanged").
    pub positions: Arc<Vec<StoredPosition>>,
    /// The program and its run.
    pub program: ProgramView,
    /// What the gripper was told (`GO`/`GC`, the pendant's buttons).
    pub gripper: Gripper,
    /// How far the fingers are open: 1 = open, 0 = closed; between the two while they move
    /// ([`GRIPPER_SECS`] for the full stroke).
    pub gripper_opening: f64,
    /// Changes that can be undone and redone.
    pub undo_depth: usize,
    pub redo_depth: usize,
}

/// The program and where its run is, as the snapshot shows it (no log: see
/// [`Teachbox::program`]).
#[derive(Debug, Clone, PartialEq)]
pub struct ProgramView {
    pub program: Arc<Program>,
    pub status: ProgramStatus,
    /// The program's own number of the line executing now (or executed last).
    pub current_line: Option<u32>,
    /// The loops open now.
    pub loops: Vec<LoopFrame>,
    /// Seconds left of a `TI` wait.
    pub timer_left_secs: Option<f64>,
    pub executed: u32,
    /// The last [`MAX_SHOWN_OUTPUT`] `WH` reports of the run (all of them:
    /// [`Teachbox::program`]`.output`).
    pub output: Vec<WhereReport>,
    /// How many `WH` reports the run has made.
    pub output_total: usize,
    /// The line that stopped the program, and why.
    pub error: Option<(u32, Refusal)>,
}

impl ProgramView {
    fn of(runner: &Runner) -> Self {
        Self {
            program: runner.program.clone(),
            status: runner.status,
            current_line: runner.current_line(),
            loops: runner.loops.clone(),
            timer_left_secs: match runner.wait {
                Some(Wait::Timer { left_secs }) => Some(left_secs),
                _ => None,
            },
            executed: runner.executed,
            output: runner.output[runner.output.len().saturating_sub(MAX_SHOWN_OUTPUT)..].to_vec(),
            output_total: runner.output.len(),
            error: runner.error.clone(),
        }
    }
}

impl Snapshot {
    /// The target of the running move (drawn as a ghost), if one runs.
    pub fn ghost(&self) -> Option<Joints> {
        // A hold has no target.
        self.motion
            .as_ref()
            .filter(|_| self.motion_phase == MotionPhase::Moving)
            .map(|m| *m.planned.plan.target())
    }

    /// Whether [`Snapshot::correction`] belongs to the running or last move: it was an XYZ jog
    /// or an XYZ hold (then the Δ overlay is drawn and the readout is current).
    pub fn correction_is_current(&self) -> bool {
        if self.correction.is_some() && self.correction_refusal.is_some() {
            return true; // a refused XYZ jog's would-be correction, shown as refused
        }
        self.correction.is_some()
            && self.motion.as_ref().is_some_and(|m| {
                matches!(
                    m.planned.origin,
                    MoveOrigin::Jog {
                        key: JogKey::Axis(_),
                        ..
                    } | MoveOrigin::Hold {
                        key: JogKey::Axis(_),
                        ..
                    }
                )
            })
    }

    /// Which of the IK solutions the running or last move took (its target; a hold's: where it
    /// is), if any: the solution within [`CHOSEN_TOL_RAD`] of the target in every joint (θ5
    /// modulo a turn).
    pub fn chosen_solution(&self) -> Option<usize> {
        let target = self.motion.as_ref()?.target();
        let ik = self.ik.as_ref()?;
        let gap = |joints: &Joints| {
            joints
                .rad()
                .iter()
                .zip(target.rad())
                .enumerate()
                .map(|(i, (a, b))| {
                    let d = a - b;
                    if i == JOINT_COUNT - 1 {
                        crate::math::wrap_pi(d).abs()
                    } else {
                        d.abs()
                    }
                })
                .fold(0.0, f64::max)
        };
        ik.solutions
            .iter()
            .enumerate()
            .map(|(i, s)| (i, gap(&s.joints)))
            .filter(|&(_, g)| g <= CHOSEN_TOL_RAD)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i)
    }

    /// The program at the UI edge, its texts in the snapshot's language.
    pub fn program_report(&self) -> ProgramReport {
        self.program_report_with(true)
    }

    /// [`Snapshot::program_report`], with the lines only when `lines` (else empty).
    fn program_report_with(&self, lines: bool) -> ProgramReport {
        let view = &self.program;
        ProgramReport {
            lines: if lines {
                view.program
                    .lines
                    .iter()
                    .map(|l| ProgramLineReport {
                        line: l.number,
                        text: l.text.clone(),
                    })
                    .collect()
            } else {
                Vec::new()
            },
            current_line: view.current_line,
            status: view.status,
            error: view.error.as_ref().map(|(line, refusal)| {
                Refusal::AtLine {
                    line: *line,
                    refusal: Box::new(refusal.clone()),
                }
                .message(self.lang)
            }),
            error_reason: view
                .error
                .as_ref()
                .map(|(_, refusal)| refusal.reason(self.lang)),
            error_line: view.error.as_ref().map(|(line, _)| *line),
            output: view.output.clone(),
            output_total: view.output_total,
            loops: view
                .loops
                .iter()
                .map(|f| LoopReport {
                    line: view.program.lines[f.repeat_index].number,
                    remaining: f.remaining,
                })
                .collect(),
            timer_secs: view.timer_left_secs,
            executed: view.executed,
        }
    }

    /// The state at the UI edge: degrees, public names (the page's `state()` object), every
    /// text in the snapshot's language.
    pub fn ui_state(&self) -> UiState {
        self.ui_state_with(UiParts::ALL)
    }

    /// [`Snapshot::ui_state`] with only the large parts `parts` names (the others empty): the
    /// page's per-frame read leaves out what did not change (`frameState()`).
    pub fn ui_state_with(&self, parts: UiParts) -> UiState {
        let error = self
            .status
            .as_ref()
            .filter(|s| s.is_error())
            .map(|s| s.message(self.lang));
        let message = self.status.as_ref().map(|s| s.message(self.lang));
        UiState {
            mode: self.mode,
            joints_deg: self.joints.deg(),
            tcp_mm: self.base_from_tool.translation.to_array(),
            frame: frame_rows(&self.base_from_tool),
            degeneracy_residual_mm: crate::kinematics::degeneracy_residual_mm(&self.base_from_tool),
            moving: self.moving,
            holding: self.holding,
            waiting: self.waiting,
            step: self.step,
            step_unit: self.mode.step_unit(),
            override_percent: self.override_percent,
            lang: self.lang,
            tool_mm: self.robot.geometry.tool_mm,
            limits_deg: std::array::from_fn(|i| self.robot.limits.range_deg(i)),
            correction: self.correction.as_ref().map(|c| CorrectionState {
                report: c.report(),
                refused: self.correction_refusal.is_some(),
                refusal: self
                    .correction_refusal
                    .as_ref()
                    .map(|r| r.message(self.lang)),
                reason: self
                    .correction_refusal
                    .as_ref()
                    .map(|r| r.reason(self.lang)),
                explanation: crate::refusal::case_sentence(c, self.lang),
            }),
            correction_policy: self.correction_policy,
            comparison: self.comparison.as_ref().map(|c| ComparisonReport {
                policy: c.policy,
                joints_deg: c.joints.deg(),
                following: c.following,
                moving: c.moving,
                correction: c.correction.as_ref().map(|k| CorrectionState {
                    report: k.report(),
                    refused: c.refusal.is_some(),
                    refusal: c.refusal.as_ref().map(|r| r.message(self.lang)),
                    reason: c.refusal.as_ref().map(|r| r.reason(self.lang)),
                    explanation: crate::refusal::case_sentence(k, self.lang),
                }),
                refusal: c.refusal.as_ref().map(|r| r.message(self.lang)),
            }),
            situation: self.situation.as_ref().map(|v| {
                let s = crate::situations::situation(v.name);
                SituationReport {
                    name: v.name,
                    jog: v.jog.clone(),
                    step_mm: v.step_mm,
                    title: s.title(self.lang).to_string(),
                    explanation: s.explanation(self.lang).to_string(),
                }
            }),
            table_clearance_mm: self.table_clearance_mm,
            ik: self.ik.as_ref().map(|ik| IkReport {
                chosen: self.chosen_solution(),
                ..IkReport::new(ik, self.lang)
            }),
            correction_current: self.correction_is_current(),
            motion_phase: self.motion_phase,
            plan: self.motion.as_ref().map(PlanReport::from),
            error,
            message,
            positions: if parts.positions {
                self.positions
                    .iter()
                    .map(|p| PositionReport::new(p, &self.robot))
                    .collect()
            } else {
                Vec::new()
            },
            program: self.program_report_with(parts.program_lines),
            gripper: self.gripper,
            gripper_opening: self.gripper_opening,
            undo_depth: self.undo_depth,
            redo_depth: self.redo_depth,
        }
    }
}

/// A correction as the page shows it: the numbers, whether it was a refused jog's, and the
/// sentence that says what the case did with these numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct CorrectionState {
    #[serde(flatten)]
    #[cfg_attr(all(test, not(target_arch = "wasm32")), ts(flatten))]
    pub report: crate::correction::CorrectionReport,
    /// The jog was refused: these are the numbers it would have used.
    pub refused: bool,
    /// Why it was refused (the status message of then).
    pub refusal: Option<String>,
    /// `refusal` without its lead ("Abgelehnt: "), for a place whose heading says "refused".
    pub reason: Option<String>,
    /// What the case did, with the numbers (in the page's language).
    pub explanation: String,
}

/// The comparison arm at the edge.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct ComparisonReport {
    pub policy: CorrectionPolicy,
    pub joints_deg: [f64; JOINT_COUNT],
    pub following: bool,
    pub moving: bool,
    pub correction: Option<CorrectionState>,
    pub refusal: Option<String>,
}

/// The armed teaching situation at the edge.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct SituationReport {
    pub name: crate::situations::SituationName,
    /// The armed jog key, e.g. `"y+"`.
    pub jog: String,
    pub step_mm: f64,
    pub title: String,
    /// Two or three sentences on what the jog will show and why.
    pub explanation: String,
}

/// The IK result at the edge (the CLI's `ik` names).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct IkReport {
    pub kind: IkKind,
    /// The kind as the task's Ada type spells it (`REDUKTIONSLUESUNG` is the task's spelling of
    /// REDUKTIONSLÖSUNG, i.e. REDUKTIONSLOESUNG).
    pub kind_task: IkKindTask,
    pub solutions_deg: Vec<[f64; JOINT_COUNT]>,
    pub within_limits: Vec<bool>,
    /// Per solution: out of range by a rounding amount and moved onto the bound.
    pub settled: Vec<bool>,
    /// Per solution: the waist branch and the elbow.
    pub branches: Vec<WaistBranch>,
    pub elbows: Vec<Elbow>,
    /// Per solution: the first limit it violates, as a sentence in the report's language.
    pub violations: Vec<Option<String>>,
    /// Why there is no in-range solution, a sentence in the report's language.
    pub reason: Option<String>,
    /// How far the solved frame is from the frame asked for.
    pub projection: ProjectionReport,
    /// The index in `solutions_deg` of the solution the running or last move took, `null` when
    /// none is (the CLI prints no move, and no `chosen`).
    pub chosen: Option<usize>,
}

/// [`FrameProjection`](crate::kinematics::FrameProjection) at the edge (degrees).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct ProjectionReport {
    pub orthonormality_deviation: f64,
    pub degeneracy_residual_mm: f64,
    pub degeneracy_angle_deg: f64,
    pub position_change_mm: f64,
    pub rotation_change: f64,
    pub reach_gap_mm: f64,
    pub reduced: bool,
    pub position_precision_mm: f64,
    pub rotation_precision: f64,
}

impl From<&crate::kinematics::FrameProjection> for ProjectionReport {
    fn from(p: &crate::kinematics::FrameProjection) -> Self {
        Self {
            orthonormality_deviation: p.orthonormality_deviation,
            degeneracy_residual_mm: p.degeneracy_residual_mm,
            degeneracy_angle_deg: p.degeneracy_angle_rad.to_degrees(),
            position_change_mm: p.position_change_mm,
            rotation_change: p.rotation_change,
            reach_gap_mm: p.reach_gap_mm,
            reduced: p.reduced,
            position_precision_mm: p.position_precision_mm,
            rotation_precision: p.rotation_precision,
        }
    }
}

impl IkReport {
    /// The report with its sentences in `lang` (the CLI prints English: [`From`]).
    pub fn new(ik: &IkResult, lang: Lang) -> Self {
        Self {
            kind: ik.kind,
            kind_task: ik.kind.task(),
            solutions_deg: ik.solutions.iter().map(|s| s.joints.deg()).collect(),
            within_limits: ik.solutions.iter().map(|s| s.within_limits()).collect(),
            settled: ik.solutions.iter().map(|s| s.settled).collect(),
            branches: ik.solutions.iter().map(|s| s.branch).collect(),
            elbows: ik.solutions.iter().map(|s| s.elbow).collect(),
            violations: ik
                .solutions
                .iter()
                .map(|s| {
                    s.violation.map(|v| {
                        crate::refusal::number_notation(
                            &crate::refusal::limit_sentence(&v, lang),
                            lang,
                        )
                    })
                })
                .collect(),
            reason: ik.reason.map(|r| {
                crate::refusal::number_notation(
                    &crate::refusal::no_solution_sentence(&r, lang),
                    lang,
                )
            }),
            projection: ProjectionReport::from(&ik.projection),
            chosen: None,
        }
    }
}

impl From<&IkResult> for IkReport {
    fn from(ik: &IkResult) -> Self {
        Self::new(ik, Lang::En)
    }
}

/// The running or last move at the edge.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct PlanReport {
    pub origin: MoveOrigin,
    pub start_deg: [f64; JOINT_COUNT],
    pub target_deg: [f64; JOINT_COUNT],
    pub duration_secs: f64,
    pub elapsed_secs: f64,
    /// s(t) ∈ [0, 1].
    pub progress: f64,
    pub leading_joint: Option<usize>,
    pub finished: bool,
    /// Halted by the emergency stop (then `samples` end at `elapsed_secs`).
    pub stopped: bool,
    /// Joint angles over time for the plot: [t_secs, θ1…θ5 in degrees] rows.
    pub samples: Vec<[f64; 6]>,
}

impl From<&MoveState> for PlanReport {
    fn from(m: &MoveState) -> Self {
        let plan = &m.planned.plan;
        // A hold-to-jog has no plan: report what it did so far.
        let target = m.target();
        let duration_secs = if m.is_hold() {
            m.elapsed_secs
        } else {
            plan.duration_secs()
        };
        Self {
            origin: m.planned.origin.clone(),
            start_deg: plan.start().deg(),
            target_deg: target.deg(),
            duration_secs,
            elapsed_secs: m.elapsed_secs,
            progress: if m.finished && !m.stopped {
                1.0
            } else {
                plan.progress(m.elapsed_secs)
            },
            stopped: m.stopped,
            leading_joint: plan.leading_joint(),
            finished: m.finished,
            samples: m
                .joint_samples(PLOT_SAMPLES)
                .into_iter()
                .map(|(t, j)| {
                    let d = j.deg();
                    [t, d[0], d[1], d[2], d[3], d[4]]
                })
                .collect(),
        }
    }
}

/// A stored position at the edge: its number, name, the joints taught, and its Movemaster
/// coordinates x, y, z (mm), p = θ2 + θ3 + θ4, r = θ5 (degrees).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct PositionReport {
    pub number: u16,
    pub name: Option<String>,
    pub joints_deg: [f64; JOINT_COUNT],
    pub pose: MovemasterPose,
    /// On the back waist branch (reach-over: the TCP lies behind the waist axis as θ1 faces):
    /// `PD n,x,y,z,p,r` cannot express it (x, y, z, p, r take θ1 = atan2(y, x)).
    pub reach_over: bool,
}

impl PositionReport {
    fn new(p: &StoredPosition, robot: &Robot) -> Self {
        let pose = pose_of(&robot.geometry, &p.joints);
        let (s1, c1) = p.joints.get(0).sin_cos();
        Self {
            number: p.number,
            name: p.name.clone(),
            joints_deg: p.joints.deg(),
            pose,
            reach_over: c1 * pose.x_mm + s1 * pose.y_mm < -crate::movemaster::ON_AXIS_MM,
        }
    }
}

/// A program line at the edge.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct ProgramLineReport {
    /// The program's own line number.
    pub line: u32,
    /// The line as written.
    pub text: String,
}

/// An open `RC` loop at the edge.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct LoopReport {
    /// The `RC` line's number.
    pub line: u32,
    /// Passes still to run after the present one.
    pub remaining: u32,
}

/// The program and its run at the edge (`state().program`).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct ProgramReport {
    pub lines: Vec<ProgramLineReport>,
    /// The line executing now or executed last.
    pub current_line: Option<u32>,
    pub status: ProgramStatus,
    /// Why the program stopped at `error_line`, in the state's language.
    pub error: Option<String>,
    /// Why the line `error_line` could not be carried out, without a lead or the line (the
    /// program panel writes it at that line): `error` is "Abgelehnt: Programm in Zeile 30
    /// gestoppt: " + this.
    pub error_reason: Option<String>,
    pub error_line: Option<u32>,
    /// What `WH` reported: the last 100 reports of the run (`output_total` counts them all).
    pub output: Vec<WhereReport>,
    /// How many `WH` reports the run has made.
    pub output_total: usize,
    pub loops: Vec<LoopReport>,
    /// Seconds left of a `TI` wait.
    pub timer_secs: Option<f64>,
    /// Lines executed in this run.
    pub executed: u32,
}

/// The whole pendant state in degrees with public names (serialised for `window.teachbox.state()`,
/// with what only the adapter knows added: [`crate::page::PageState`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct UiState {
    pub mode: Mode,
    pub joints_deg: [f64; JOINT_COUNT],
    pub tcp_mm: [f64; 3],
    /// The pose as 3×4 rows `[[nx,ox,ax,px],[ny,oy,ay,py],[nz,oz,az,pz]]`.
    pub frame: [[f64; 4]; 3],
    pub degeneracy_residual_mm: f64,
    pub moving: bool,
    /// A hold-to-jog key is held (after the release the arm brakes with `moving` still set).
    pub holding: bool,
    /// A command waits behind the running move or the braking hold.
    pub waiting: bool,
    /// Where the motion state machine is.
    pub motion_phase: MotionPhase,
    pub step: f64,
    pub step_unit: StepUnit,
    pub override_percent: f64,
    pub lang: Lang,
    pub tool_mm: f64,
    /// Joint ranges, [min, max] in degrees per joint.
    pub limits_deg: [[f64; 2]; JOINT_COUNT],
    /// The Δ correction of the last XYZ jog (kept after later moves: see `correction_current`),
    /// or the would-be one of a refused XYZ jog (`refused: true`).
    pub correction: Option<CorrectionState>,
    /// Which Δ XYZ step jogs apply (`setCorrection`).
    pub correction_policy: CorrectionPolicy,
    /// The second arm of the literal ↔ corrected comparison (`setComparison(true)`).
    pub comparison: Option<ComparisonReport>,
    /// The teaching situation set up last, with its armed jog (`jog(state().situation.jog)`).
    pub situation: Option<SituationReport>,
    /// The table clearance, mm: the TCP and the wrist keep z ≥ this in every move.
    pub table_clearance_mm: f64,
    /// `correction` belongs to the running or last move (an XYZ jog or hold): the Δ overlay is
    /// drawn; otherwise it is the last XYZ jog's, shown as such.
    pub correction_current: bool,
    pub ik: Option<IkReport>,
    pub plan: Option<PlanReport>,
    /// The status message when it is a refusal.
    pub error: Option<String>,
    /// The status message (a refusal, a note, or the end of a move).
    pub message: Option<String>,
    pub positions: Vec<PositionReport>,
    pub program: ProgramReport,
    pub gripper: Gripper,
    /// 1 = open … 0 = closed (animated).
    pub gripper_opening: f64,
    /// Program edits and position changes that can be undone, and redone.
    pub undo_depth: usize,
    pub redo_depth: usize,
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    const DT_SECS: f64 = 1.0 / 60.0;

    fn hold(key: JogKey) -> Command {
        Command::HoldStart { key, sign: 1.0 }
    }

    fn jog(key: JogKey) -> Command {
        Command::Jog { key, sign: 1.0 }
    }

    /// A teachbox holding J1+ for half a second.
    fn holding_j1() -> Teachbox {
        let mut tb = Teachbox::default();
        tb.handle(hold(JogKey::Joint(0))).unwrap();
        for _ in 0..30 {
            tb.step(DT_SECS);
        }
        assert!(
            matches!(tb.motion, Motion::Holding { .. }),
            "{:?}",
            tb.motion
        );
        tb
    }

    #[test]
    fn a_command_during_a_hold_waits_in_the_one_place_and_replaces_what_waited() {
        let mut tb = holding_j1();
        // A jog releases the hold and waits for the braking.
        tb.handle(jog(JogKey::Joint(1))).unwrap();
        let Motion::Braking {
            waiting: Some(Waiting::Move(planned)),
            ..
        } = &tb.motion
        else {
            panic!("{:?}", tb.motion)
        };
        assert!(matches!(planned.origin, MoveOrigin::Jog { .. }));
        // Another hold replaces the jog; Home replaces that hold.
        tb.handle(hold(JogKey::Joint(4))).unwrap();
        assert!(matches!(
            tb.motion.waiting(),
            Some(Waiting::Hold {
                key: JogKey::Joint(4),
                ..
            })
        ));
        tb.handle(Command::Home).unwrap();
        assert!(matches!(
            tb.motion.waiting(),
            Some(Waiting::Move(PlannedMove {
                origin: MoveOrigin::Home,
                ..
            }))
        ));
        // Releasing keeps a waiting move (only a waiting hold's key is up).
        tb.handle(Command::HoldStop).unwrap();
        assert!(matches!(
            tb.motion,
            Motion::Braking {
                waiting: Some(Waiting::Move(_)),
                ..
            }
        ));
        let snap = tb.snapshot();
        assert_eq!(snap.motion_phase, MotionPhase::Braking);
        assert!(snap.moving && !snap.holding && snap.waiting);
        assert_eq!(snap.ghost(), None, "a braking hold has no target");
        // The same key again holds on and drops what waited.
        tb.handle(hold(JogKey::Joint(0))).unwrap();
        assert!(
            matches!(tb.motion, Motion::Holding { .. }),
            "{:?}",
            tb.motion
        );
        assert!(!tb.snapshot().waiting);
    }

    #[test]
    fn what_waits_starts_when_the_braking_ends() {
        let mut tb = holding_j1();
        tb.handle(Command::Home).unwrap();
        let mut phases = vec![tb.motion_phase()];
        while tb.is_moving() {
            tb.step(DT_SECS);
            if phases.last() != Some(&tb.motion_phase()) {
                phases.push(tb.motion_phase());
            }
        }
        use MotionPhase::*;
        assert_eq!(phases, [Braking, Moving, Idle]);
        assert_eq!(tb.joints(), HOME);
        let Motion::Idle {
            last:
                Some(Finished::Move {
                    run,
                    stopped: false,
                }),
        } = &tb.motion
        else {
            panic!("{:?}", tb.motion)
        };
        assert_eq!(run.planned.origin, MoveOrigin::Home);
    }

    #[test]
    fn a_hold_waiting_behind_a_move_is_dropped_by_its_release_and_replaced_by_a_jog() {
        let mut tb = Teachbox::default();
        tb.handle(jog(JogKey::Joint(0))).unwrap();
        tb.handle(hold(JogKey::Joint(4))).unwrap();
        assert!(matches!(
            tb.motion,
            Motion::Moving {
                waiting: Some(Waiting::Hold { .. }),
                ..
            }
        ));
        tb.handle(Command::HoldStop).unwrap();
        assert!(matches!(tb.motion, Motion::Moving { waiting: None, .. }));
        tb.handle(hold(JogKey::Joint(4))).unwrap();
        tb.handle(jog(JogKey::Joint(0))).unwrap();
        assert!(matches!(
            tb.motion,
            Motion::Moving {
                waiting: Some(Waiting::Move(_)),
                ..
            }
        ));
    }

    #[test]
    fn the_emergency_stop_clears_everything_and_keeps_what_ran_as_halted() {
        // During a braking hold with a waiting move.
        let mut tb = holding_j1();
        tb.handle(jog(JogKey::Joint(1))).unwrap();
        tb.step(DT_SECS);
        tb.handle(Command::EmergencyStop).unwrap();
        let Motion::Idle {
            last:
                Some(Finished::Hold {
                    trace,
                    stopped: true,
                }),
        } = &tb.motion
        else {
            panic!("{:?}", tb.motion)
        };
        assert_eq!(trace.last, tb.joints());
        let snap = tb.snapshot();
        assert_eq!(snap.motion_phase, MotionPhase::Idle);
        assert!(!snap.moving && !snap.holding && !snap.waiting);
        let view = snap.motion.unwrap();
        assert!(view.is_hold() && view.finished && view.stopped);
        // During a move with a waiting hold.
        let mut tb = Teachbox::default();
        tb.handle(jog(JogKey::Joint(0))).unwrap();
        tb.handle(hold(JogKey::Joint(4))).unwrap();
        tb.step(DT_SECS);
        tb.handle(Command::EmergencyStop).unwrap();
        assert!(matches!(
            tb.motion,
            Motion::Idle {
                last: Some(Finished::Move { stopped: true, .. })
            }
        ));
        let halted = tb.joints();
        tb.step(1.0);
        assert_eq!(tb.joints(), halted);
        // At rest it changes nothing but the message: a finished move stays finished.
        tb.handle(Command::Jog {
            key: JogKey::Joint(0),
            sign: -1.0,
        })
        .unwrap();
        tb.step(1e6);
        let before = tb.motion.clone();
        tb.handle(Command::EmergencyStop).unwrap();
        assert_eq!(tb.motion, before);
    }
}
