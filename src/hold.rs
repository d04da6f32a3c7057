//! Hold-to-jog (press and hold, *Dauerfahrt*) under every joint's speed and acceleration limit.
//!
//! A hold runs at a fixed control period ([`HOLD_PERIOD_SECS`]); the teachbox calls
//! [`HoldJog::advance`] once per period, however long its frames are. Each period moves the arm
//! along one path — a single joint; or a path of jogs ([`HoldPath::Axis`]: the TCP along a base
//! axis with the Δ correction, each increment an XYZ jog; [`HoldPath::Pose`]: the tool's pitch or
//! roll about the TCP, or the TCP along the approach vector, each increment a pose jog) — at a path
//! speed `s` that obeys, sampled at the period:
//!
//! - every joint's speed limit: |Δθ_i| ≤ v_i·h;
//! - every joint's acceleration limit: |Δθ_i,k − Δθ_i,k−1| ≤ a_i·h², also when the key is released
//!   (the arm brakes instead of stopping within one period) and when it reaches a joint limit or
//!   the edge of the reach: a look-ahead finds how far the path is free, and the arm brakes early
//!   enough to stop there.
//!
//! A path of jogs is one function of its length u (mm for XYZ and TOOL, radians for P and R): the
//! jog by u from the present joints. Its joint rates per unit, g = dθ/du, and their change along
//! it, κ = d²θ/du², come from two probe increments; a joint then accelerates at g_i·s̈ + κ_i·ṡ², so
//! the path limits are ṡ ≤ v_i/|g_i|, s̈ ≤ a_i/|g_i| (times [`PATH_ACCEL_MARGIN`]) and
//! ṡ² ≤ a_i/|κ_i| (times 1 − `PATH_ACCEL_MARGIN` while braking for a block ahead: the rest is the
//! braking's), and the look-ahead also checks the speed limit ahead, where g may be larger (near a
//! stretched elbow it grows without bound). These caps plan the period; its real joint increments
//! are then checked against both limits and the path increment re-chosen until they obey them.
//! That check is what holds at and near a straight elbow (θ3 = 0), where θ3 ~ √(distance from the
//! stretch) and no cap from rates bounds θ3: a hold starting from the stretch creeps out of it
//! (its first increments far shorter than the ramp plans), and braking may keep the path going
//! almost as fast as before while θ3 slows down. XYZ and TOOL holds run at the TCP speed of
//! [`HoldSettings`]; P and R holds turn the tool at `joint_speed_fraction` of the slowest joint
//! they move (J2…J4 for P, J5 for R), with that joint's acceleration.

use crate::correction::{Axis, Correction, plan_xyz_jog};
use crate::kinematics::{IkResult, JOINT_COUNT, JointOutOfLimit, Joints, Robot};
use crate::motion::MotionLimits;
use crate::pose_jog::{self, PoseKey};
use crate::refusal::Refusal;
use crate::workspace::TableLimit;

/// The control period of a hold, seconds (100 Hz).
pub const HOLD_PERIOD_SECS: f64 = 0.01;
/// Share of each joint's acceleration a hold plans with; the rest absorbs the change of the joint
/// rates along an XYZ path between two periods.
pub const PATH_ACCEL_MARGIN: f64 = 0.5;
/// TCP increment (mm) used to measure the joint rates per millimetre of an XYZ or TOOL hold.
pub const PROBE_MM: f64 = 0.01;
/// Pitch or roll increment (radians) used to measure the joint rates per radian of a P or R hold:
/// it swings the wrist point of the standard 215 mm tool by about [`PROBE_MM`].
pub const PROBE_RAD: f64 = 5e-5;
/// A hold that must stop and has less than this much free path left (mm, or radians for a joint)
/// ends where it is.
pub const STOP_EPS: f64 = 1e-6;
/// The look-ahead reckons the braking distance with this share of the path's deceleration cap, so
/// braking starts before it must.
pub const LOOKAHEAD_ACCEL_SHARE: f64 = 0.6;
/// Bisection steps of the look-ahead for the free length of a path of jogs.
const LOOKAHEAD_STEPS: usize = 24;

/// Speeds of a hold at the present override.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HoldSettings {
    /// Joint limits, already scaled by the override.
    pub limits: MotionLimits,
    /// TCP speed and acceleration of an XYZ or TOOL hold (mm/s, mm/s²), scaled by the override.
    pub tcp_speed_mm_s: f64,
    pub tcp_accel_mm_s2: f64,
    /// Fraction of the joint's speed limit a joint hold runs at; a P or R hold turns the tool at
    /// this fraction of the slowest speed limit of the joints it moves (J2…J4, or J5).
    pub joint_speed_fraction: f64,
    /// The table top: a hold brakes before the TCP or the wrist would go below it.
    pub table: TableLimit,
}

/// What a hold moves along.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum HoldPath {
    /// One joint, 0-based.
    Joint(usize),
    /// The TCP along a base axis, Δ-corrected.
    Axis(Axis),
    /// A pose key: the tool's pitch or roll about the TCP, or the TCP along the approach vector.
    Pose(PoseKey),
}

/// A path of jogs: the jog by a length u (mm, or radians for P and R) from the present joints.
/// XYZ and pose holds share their controller ([`HoldJog::advance_along`]) through it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Along {
    Axis(Axis),
    Pose(PoseKey),
}

/// The joint rates of a path of jogs at one point, per unit of path: g_i = |dθ_i/du| and
/// κ_i = |d²θ_i/du²|.
struct PathRates {
    g: [f64; JOINT_COUNT],
    curvature: [f64; JOINT_COUNT],
}

/// One jog along a path: the target and, for the readouts, the Δ correction (XYZ) and the IK.
struct PathJog {
    target: Joints,
    correction: Option<Correction>,
    ik: IkResult,
}

impl Along {
    /// The jog by `u` (signed; mm, or radians for P and R) from `from`.
    fn jog(
        self,
        robot: &Robot,
        table: &TableLimit,
        from: &Joints,
        u: f64,
    ) -> Result<PathJog, Refusal> {
        let jog = self.jog_in_limits(robot, from, u)?;
        table.check(&robot.geometry, from, &jog.target)?;
        Ok(jog)
    }

    fn jog_in_limits(self, robot: &Robot, from: &Joints, u: f64) -> Result<PathJog, Refusal> {
        match self {
            Self::Axis(axis) => plan_xyz_jog(robot, from, axis, u).map(|jog| PathJog {
                target: jog.target,
                correction: Some(jog.correction),
                ik: jog.ik,
            }),
            Self::Pose(key) => pose_jog::plan_internal(robot, from, key, u).map(|jog| PathJog {
                target: jog.target,
                correction: None,
                ik: jog.ik,
            }),
        }
    }

    /// The probe increment that measures the joint rates per unit of path.
    fn probe(self) -> f64 {
        match self {
            Self::Axis(_) | Self::Pose(PoseKey::Tool) => PROBE_MM,
            Self::Pose(PoseKey::Pitch | PoseKey::Roll) => PROBE_RAD,
        }
    }

    /// The path's own speed and acceleration (per unit of path), before the joints' caps.
    fn nominal(self, settings: &HoldSettings) -> (f64, f64) {
        match self {
            Self::Axis(_) | Self::Pose(PoseKey::Tool) => {
                (settings.tcp_speed_mm_s, settings.tcp_accel_mm_s2)
            }
            Self::Pose(key) => {
                key.moving_joints()
                    .iter()
                    .fold((f64::INFINITY, f64::INFINITY), |(v, a), &i| {
                        (
                            v.min(
                                settings.limits.max_speed_rad_s[i] * settings.joint_speed_fraction,
                            ),
                            a.min(settings.limits.max_accel_rad_s2[i]),
                        )
                    })
            }
        }
    }
}

/// Why a hold ended.
#[derive(Debug, Clone, PartialEq)]
pub enum HoldEnd {
    /// The key was released and the arm has braked to rest.
    Released,
    /// A joint hold reached the joint's bound (the value is the bound).
    AtLimit(JointOutOfLimit),
    /// The path ahead is refused (a joint limit of the XYZ or pose target, the reach, …): the arm
    /// braked and stopped before it.
    Blocked(Refusal),
}

/// One control period of a hold.
// `Moved` carries the increment's correction and IK for the readouts; boxing them would allocate
// every period of every hold to save a move of a few hundred bytes.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, PartialEq)]
pub enum HoldStep {
    /// The arm moved to `joints` (for a hold along a path of jogs: with the IK of the increment,
    /// and for an XYZ hold its Δ correction).
    Moved {
        joints: Joints,
        correction: Option<Correction>,
        ik: Option<IkResult>,
    },
    /// The hold is over; the arm rests at the joints of the last `Moved`.
    Ended(HoldEnd),
}

/// A running hold-to-jog.
#[derive(Debug, Clone, PartialEq)]
pub struct HoldJog {
    pub path: HoldPath,
    /// +1 or −1.
    pub sign: f64,
    /// Released: braking to rest.
    pub releasing: bool,
    /// Path speed: mm/s (XYZ, TOOL) or rad/s (joint, P, R), ≥ 0.
    speed: f64,
    /// The joint increments of the last period, radians.
    last_delta: [f64; JOINT_COUNT],
    /// Set once the path ahead was found blocked: the reason, shown when the arm has stopped.
    blocked: Option<HoldEnd>,
    /// Time since the hold started, s.
    pub held_secs: f64,
    /// The speeds of the override at the hold's start: a hold keeps them to its end, as a planned
    /// move keeps the timing it started with (a lower override mid-hold would otherwise brake
    /// with a lower deceleration than the speed was reached with).
    settings: HoldSettings,
}

impl HoldJog {
    /// A hold starting from rest, at the speeds of `settings` (the override of now).
    pub fn new(path: HoldPath, sign: f64, settings: HoldSettings) -> Self {
        Self {
            path,
            sign: sign.signum(),
            releasing: false,
            speed: 0.0,
            last_delta: [0.0; JOINT_COUNT],
            blocked: None,
            held_secs: 0.0,
            settings,
        }
    }

    /// Advances one control period from `joints`.
    pub fn advance(&mut self, robot: &Robot, joints: &Joints) -> HoldStep {
        let h = HOLD_PERIOD_SECS;
        let settings = self.settings;
        let settings = &settings;
        self.held_secs += h;
        let step = match self.path {
            HoldPath::Joint(i) => self.advance_joint(i, robot, joints, settings),
            HoldPath::Axis(axis) => self.advance_along(Along::Axis(axis), robot, joints, settings),
            HoldPath::Pose(key) => self.advance_along(Along::Pose(key), robot, joints, settings),
        };
        match &step {
            HoldStep::Moved { joints: next, .. } => {
                let (a, b) = (joints.rad(), next.rad());
                self.last_delta = std::array::from_fn(|i| b[i] - a[i]);
            }
            HoldStep::Ended(_) => {
                self.last_delta = [0.0; JOINT_COUNT];
                self.speed = 0.0;
            }
        }
        step
    }

    /// Where the arm comes to rest if the key is released now (the hold is simulated to its end;
    /// at most a few seconds of periods).
    pub fn predicted_stop(&self, robot: &Robot, joints: &Joints) -> Joints {
        let mut hold = self.clone();
        hold.releasing = true;
        let mut at = *joints;
        for _ in 0..100_000 {
            match hold.advance(robot, &at) {
                HoldStep::Moved { joints, .. } => at = joints,
                HoldStep::Ended(_) => break,
            }
        }
        at
    }

    /// Whether the last period's motion is small enough to stop within one period.
    fn can_stop_now(&self, settings: &HoldSettings) -> bool {
        let h2 = HOLD_PERIOD_SECS * HOLD_PERIOD_SECS;
        (0..JOINT_COUNT).all(|i| {
            self.last_delta[i].abs() <= settings.limits.max_accel_rad_s2[i] * h2 * (1.0 + 1e-9)
        })
    }

    fn end(&mut self, why: HoldEnd) -> HoldStep {
        HoldStep::Ended(self.blocked.take().unwrap_or(why))
    }

    fn advance_joint(
        &mut self,
        i: usize,
        robot: &Robot,
        joints: &Joints,
        settings: &HoldSettings,
    ) -> HoldStep {
        let h = HOLD_PERIOD_SECS;
        let a = settings.limits.max_accel_rad_s2[i];
        let v_max = settings.limits.max_speed_rad_s[i] * settings.joint_speed_fraction;
        let q = joints.get(i);
        let bound = if self.sign > 0.0 {
            robot.limits.max_rad[i]
        } else {
            robot.limits.min_rad[i]
        };
        let mut free = ((bound - q) * self.sign).max(0.0);
        // The table top: look as far ahead as braking takes (with a lower deceleration, as the
        // path holds do) and stop before the TCP or the wrist would go below it.
        let turned = |by: f64| {
            let mut rad = joints.rad();
            rad[i] += self.sign * by;
            Joints::from_rad(rad).unwrap_or(*joints)
        };
        let reach = (self.speed * h
            + self.speed * self.speed / (2.0 * LOOKAHEAD_ACCEL_SHARE * a)
            + PROBE_RAD)
            .min(free);
        let mut table_blocked = None;
        if let Err(refusal) = settings
            .table
            .check(&robot.geometry, joints, &turned(reach))
        {
            let (mut lo, mut hi) = (0.0, reach);
            for _ in 0..LOOKAHEAD_STEPS {
                let mid = 0.5 * (lo + hi);
                if settings
                    .table
                    .check(&robot.geometry, joints, &turned(mid))
                    .is_ok()
                {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            free = free.min(lo);
            table_blocked = Some(refusal);
        }
        if let Some(refusal) = table_blocked {
            self.blocked.get_or_insert(HoldEnd::Blocked(refusal));
        } else if matches!(
            self.blocked,
            Some(HoldEnd::Blocked(Refusal::BelowTable { .. }))
        ) {
            self.blocked = None;
        }
        let v_brake = brake_speed(a, free);
        let wanted = if self.releasing { 0.0 } else { v_max };
        let v = wanted
            .clamp(self.speed - a * h, self.speed + a * h)
            .min(v_brake)
            .max(0.0);
        if v * h <= STOP_EPS * 1e-3
            && (self.releasing || free <= STOP_EPS || self.blocked.is_some() && free <= PROBE_RAD)
            && self.can_stop_now(settings)
        {
            let [min_deg, max_deg] = robot.limits.range_deg(i);
            let bound_deg = if self.sign > 0.0 { max_deg } else { min_deg };
            let why = if self.releasing || self.blocked.is_some() {
                HoldEnd::Released
            } else {
                HoldEnd::AtLimit(JointOutOfLimit {
                    joint: i + 1,
                    value_deg: bound_deg,
                    min_deg,
                    max_deg,
                })
            };
            return self.end(why);
        }
        self.speed = v;
        let mut rad = joints.rad();
        rad[i] += self.sign * v * h;
        if (rad[i] - bound) * self.sign > 0.0 {
            rad[i] = bound; // rounding of the last braking period
        }
        let next = Joints::from_rad(rad).unwrap_or(*joints);
        HoldStep::Moved {
            joints: next,
            correction: None,
            ik: None,
        }
    }

    /// One period along a path of jogs (XYZ, P, R, TOOL).
    fn advance_along(
        &mut self,
        along: Along,
        robot: &Robot,
        joints: &Joints,
        settings: &HoldSettings,
    ) -> HoldStep {
        let h = HOLD_PERIOD_SECS;
        let s = self.speed;
        let probe_len = along.probe();
        let (nominal_speed, nominal_accel) = along.nominal(settings);
        // The joint rates per unit of path g_i = |dθ_i/du| (over one probe) and their change along
        // the path κ_i = |d²θ_i/du²| (over two).
        let rates = |from: &Joints| -> Result<PathRates, Refusal> {
            let probe = along.jog(robot, &settings.table, from, self.sign * probe_len)?;
            let (a, b) = (from.rad(), probe.target.rad());
            let first: [f64; JOINT_COUNT] = std::array::from_fn(|i| b[i] - a[i]);
            // Refused between one probe and two: the look-ahead brakes for that; no curvature.
            let curvature =
                match along.jog(robot, &settings.table, from, 2.0 * self.sign * probe_len) {
                    Ok(second) => {
                        let c = second.target.rad();
                        std::array::from_fn(|i| {
                            ((c[i] - b[i]) - first[i]).abs() / (probe_len * probe_len)
                        })
                    }
                    Err(_) => [0.0; JOINT_COUNT],
                };
            Ok(PathRates {
                g: first.map(|d| d.abs() / probe_len),
                curvature,
            })
        };
        // The path's speed and acceleration caps from every joint's limits, its rate g_i and its
        // curvature κ_i: a joint accelerates at g_i·s̈ + κ_i·ṡ², so s̈ ≤ margin·a_i/g_i, and
        // ṡ² ≤ share·a_i/κ_i. Where a joint's rate grows fast along the path (into a straight
        // elbow, θ3 ~ √(distance from the stretch)) the curvature cap is what slows the path
        // down: above ṡ² = a_i/κ_i no path acceleration keeps joint i within its limit.
        let caps = |r: &PathRates, share: f64| -> (f64, f64) {
            (0..JOINT_COUNT).fold((nominal_speed, nominal_accel), |(v, a), i| {
                let (limit_v, limit_a) = (
                    settings.limits.max_speed_rad_s[i],
                    settings.limits.max_accel_rad_s2[i],
                );
                let v = if r.curvature[i] > 0.0 {
                    v.min((share * limit_a / r.curvature[i]).sqrt())
                } else {
                    v
                };
                if r.g[i] <= 0.0 {
                    (v, a)
                } else {
                    (
                        v.min(limit_v / r.g[i]),
                        a.min(PATH_ACCEL_MARGIN * limit_a / r.g[i]),
                    )
                }
            })
        };
        let here = match rates(joints) {
            Ok(r) => r,
            Err(refusal) => {
                // Blocked within the probe's length: stop here (the look-ahead braked for this; a
                // hold never moves into a refused pose).
                self.blocked.get_or_insert(HoldEnd::Blocked(refusal));
                return self.end(HoldEnd::Released);
            }
        };
        // Running, a joint's curvature may take all of its acceleration (share 1); braking for a
        // block ahead (seen last period) the path's deceleration needs its margin, so κ_i·ṡ² gets
        // the rest (1 − PATH_ACCEL_MARGIN) — else a hold into a straightening elbow arrives above
        // the speed from which its joints can still brake.
        let share = if self.blocked.is_some() {
            1.0 - PATH_ACCEL_MARGIN
        } else {
            1.0
        };
        let (v_cap, a_cap) = caps(&here, share);
        // Look-ahead: the path must be free for this period plus the braking distance, reckoned
        // with a lower deceleration than the one braked with, because the caps shrink where g grows
        // along the path.
        let reach = s * h + s * s / (2.0 * LOOKAHEAD_ACCEL_SHARE * a_cap) + probe_len;
        let v_brake;
        match along.jog(robot, &settings.table, joints, self.sign * reach) {
            Ok(ahead) => {
                self.blocked = None; // the path ahead is free (again: the look-ahead shortened)
                // The speed limit ahead (g may grow, e.g. towards a stretched elbow).
                let room = (reach - probe_len).max(0.0);
                v_brake = match rates(&ahead.target) {
                    Ok(ahead_rates) => {
                        let (v_ahead, _) = caps(&ahead_rates, share);
                        (v_ahead * v_ahead + 2.0 * a_cap * room).sqrt()
                    }
                    Err(_) => brake_speed(a_cap, room),
                };
            }
            Err(refusal) => {
                let free = free_length(robot, &settings.table, joints, along, self.sign, reach);
                v_brake = brake_speed(a_cap, (free - probe_len).max(0.0));
                if self.blocked.is_none() {
                    self.blocked = Some(HoldEnd::Blocked(refusal));
                }
                if free <= probe_len + STOP_EPS && self.can_stop_now(settings) {
                    return self.end(HoldEnd::Released);
                }
            }
        }
        let wanted = if self.releasing { 0.0 } else { nominal_speed };
        let v = wanted
            .clamp(s - a_cap * h, s + a_cap * h)
            .min(v_cap)
            .min(v_brake)
            .max(0.0);
        if v * h <= STOP_EPS
            && self.can_stop_now(settings)
            && (self.releasing || self.blocked.is_some())
        {
            return self.end(HoldEnd::Released);
        }
        // The caps came from g here; g changes over the period (fast near a stretched elbow), so
        // check the real increment: shorten it while a joint exceeds its speed or speeds up too
        // much; if a joint then still breaks its acceleration (it slows down or turns too fast),
        // try speeds between this one and the present one and take the first that obeys every
        // limit. These guesses settle almost every period in a jog or two; where they do not (at
        // and near a straight elbow), `fit_increment` searches the increments that obey every
        // limit, and only if there is none the one that breaks them least is taken.
        let mut v = v;
        let mut jog = along.jog(robot, &settings.table, joints, self.sign * v * h);
        for _ in 0..8 {
            let Ok(planned) = &jog else { break };
            let (from, to) = (joints.rad(), planned.target.rad());
            let mut ratio: f64 = 0.0;
            for i in 0..JOINT_COUNT {
                let delta = to[i] - from[i];
                ratio = ratio.max(delta.abs() / (settings.limits.max_speed_rad_s[i] * h));
                let speed_up = delta.abs() - self.last_delta[i].abs();
                let allowed = settings.limits.max_accel_rad_s2[i] * h * h;
                if speed_up > 0.0 && (delta - self.last_delta[i]).abs() > allowed {
                    // |Δ| may grow to |last| + allowed at most.
                    ratio = ratio.max(delta.abs() / (self.last_delta[i].abs() + allowed));
                }
            }
            if ratio <= 1.0 {
                break;
            }
            v /= ratio * (1.0 + 1e-6);
            jog = along.jog(robot, &settings.table, joints, self.sign * v * h);
        }
        let breach = |jog: &Result<PathJog, Refusal>| -> f64 {
            let Ok(planned) = jog else {
                return f64::INFINITY;
            };
            let (from, to) = (joints.rad(), planned.target.rad());
            (0..JOINT_COUNT).fold(0.0, |worst: f64, i| {
                let delta = to[i] - from[i];
                worst
                    .max(delta.abs() / (settings.limits.max_speed_rad_s[i] * h))
                    .max(
                        (delta - self.last_delta[i]).abs()
                            / (settings.limits.max_accel_rad_s2[i] * h * h),
                    )
            })
        };
        let mut worst = breach(&jog);
        if worst > 1.0 {
            const TRIES: usize = 8;
            for k in 1..=TRIES {
                let candidate = v + (s - v) * k as f64 / TRIES as f64;
                let tried = along.jog(robot, &settings.table, joints, self.sign * candidate * h);
                let b = breach(&tried);
                if b < worst {
                    (v, jog, worst) = (candidate, tried, b);
                }
                if worst <= 1.0 {
                    break;
                }
            }
        }
        if worst > 1.0
            && let Some((u, fitted)) = fit_increment(
                |u| along.jog(robot, &settings.table, joints, self.sign * u),
                joints,
                &self.last_delta,
                &settings.limits,
                v * h,
                s * h,
            )
        {
            (v, jog) = (u / h, Ok(fitted));
        }
        match jog {
            Ok(jog) => {
                self.speed = v;
                HoldStep::Moved {
                    joints: jog.target,
                    correction: jog.correction,
                    ik: Some(jog.ik),
                }
            }
            Err(refusal) => {
                self.blocked.get_or_insert(HoldEnd::Blocked(refusal));
                self.end(HoldEnd::Released)
            }
        }
    }
}

/// The highest speed from which a path can still stop within `free` (braking at `accel`, sampled
/// at the period): v·h + v²/(2a) ≤ free.
fn brake_speed(accel: f64, free: f64) -> f64 {
    let ah = accel * HOLD_PERIOD_SECS;
    (-ah + (ah * ah + 2.0 * accel * free).sqrt()).max(0.0)
}

/// Bisection steps of [`fit_increment`] (each halves an interval of the path increment).
const FIT_STEPS: usize = 48;
/// Doublings [`fit_increment`] tries for an increment long enough that no joint slows down too much.
const FIT_DOUBLINGS: usize = 40;

/// Where the joint increments of one period lie against their limits (each joint within its speed,
/// and within its acceleration of the last period's increment `last`): `short` if a joint must
/// still move further in the direction it moves (it would slow down too much), `long` if a joint
/// moves too far (or the jog is refused).
fn increment_side(
    jog: &Result<PathJog, Refusal>,
    joints: &Joints,
    last: &[f64; JOINT_COUNT],
    limits: &MotionLimits,
) -> (bool, bool) {
    let Ok(planned) = jog else {
        return (false, true);
    };
    let h = HOLD_PERIOD_SECS;
    let (from, to) = (joints.rad(), planned.target.rad());
    (0..JOINT_COUNT).fold((false, false), |(short, long), i| {
        let delta = to[i] - from[i];
        let (dv, da) = (
            limits.max_speed_rad_s[i] * h,
            limits.max_accel_rad_s2[i] * h * h,
        );
        let (lo, hi) = ((-dv).max(last[i] - da), dv.min(last[i] + da));
        // An increment starts at 0 (path increment 0) and moves away from it as the path increment
        // grows: past the bound on the far side of 0 it went too far, short of a bound on the
        // same side as 0 not far enough.
        if delta > hi {
            if hi >= 0.0 {
                (short, true)
            } else {
                (true, long)
            }
        } else if delta < lo {
            if lo <= 0.0 {
                (short, true)
            } else {
                (true, long)
            }
        } else {
            (short, long)
        }
    })
}

/// The path increment nearest `planned` (mm or radians) whose joint increments obey every joint's
/// speed and acceleration limit for this period, with its jog; `None` if there is none (the
/// caller then keeps the increment that breaks them least). `last_step` is the last period's path
/// increment.
///
/// Near a stretched elbow θ3 ~ √(distance from the stretch), so its rate per unit of path changes
/// by a large factor within one period and no path acceleration computed from rates bounds it:
/// starting from the stretch the first increments must be far shorter than planned, and when
/// braking θ3 may need the path to go on almost as fast as before (slowing down the path slows θ3
/// down much faster). Within one period each joint's increment moves monotonically away from 0 as
/// the path increment grows, so the increments that obey every limit form one interval: too short
/// below it, too long above it. It is bracketed (between 0 or a too-short increment and a too-long
/// one), its inside found by bisection, then its bound nearest `planned`. The result is checked
/// again, so a joint that reverses within the period (where that order fails) gives `None`.
fn fit_increment(
    jog: impl Fn(f64) -> Result<PathJog, Refusal>,
    joints: &Joints,
    last: &[f64; JOINT_COUNT],
    limits: &MotionLimits,
    planned: f64,
    last_step: f64,
) -> Option<(f64, PathJog)> {
    let side = |u: f64| increment_side(&jog(u), joints, last, limits);
    // A point inside the interval, by bisection of a bracket (too short or 0, too long).
    let inside_of = |mut below: f64, mut above: f64| -> Option<f64> {
        for _ in 0..FIT_STEPS {
            let mid = 0.5 * (below + above);
            match side(mid) {
                (false, false) => return Some(mid),
                (true, false) => below = mid,
                (false, true) => above = mid,
                (true, true) => return None,
            }
        }
        None
    };
    let inside = match side(planned) {
        // Too long: u = 0 is never too long (no joint moves).
        (false, true) => inside_of(0.0, planned)?,
        // Too short: double until no joint is short any more.
        (true, false) => {
            let (mut short_at, mut u) = (planned, planned.max(last_step));
            if u <= 0.0 {
                return None;
            }
            let mut found = None;
            for _ in 0..FIT_DOUBLINGS {
                match side(u) {
                    (true, false) => (short_at, u) = (u, 2.0 * u),
                    (false, false) => {
                        found = Some(u);
                        break;
                    }
                    (false, true) => {
                        found = Some(inside_of(short_at, u)?);
                        break;
                    }
                    (true, true) => return None,
                }
            }
            found?
        }
        // No increment obeys every limit, or `planned` already does.
        _ => return None,
    };
    // The bound of the interval nearest `planned`: the longest increment that is not too long, or
    // the shortest that is not too short.
    let (mut ok, mut bad) = (inside, planned);
    for _ in 0..FIT_STEPS {
        let mid = 0.5 * (ok + bad);
        let (short, long) = side(mid);
        if (bad > ok && long) || (bad < ok && short) {
            bad = mid;
        } else {
            ok = mid;
        }
    }
    let fitted = jog(ok);
    match increment_side(&fitted, joints, last, limits) {
        (false, false) => fitted.ok().map(|f| (ok, f)),
        _ => None,
    }
}

/// How far (mm or radians, up to `reach`) the path of jogs from `joints` is free: the longest jog
/// that is not refused, by bisection.
fn free_length(
    robot: &Robot,
    table: &TableLimit,
    joints: &Joints,
    along: Along,
    sign: f64,
    reach: f64,
) -> f64 {
    let (mut lo, mut hi) = (0.0, reach);
    for _ in 0..LOOKAHEAD_STEPS {
        let mid = 0.5 * (lo + hi);
        if along.jog(robot, table, joints, sign * mid).is_ok() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}
