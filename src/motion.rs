//! Joint-interpolated (synchronous) point-to-point motion (*gelenkinterpolierte Bewegung*).
//!
//! All joints start and stop at the same instant: one normalised path s(t) ∈ [0, 1] drives every
//! joint, θ_i(t) = θ_i,start + Δθ_i·s(t) — a straight line in joint space (docs/ROBOT.md §6,
//! variant b). s(t) is a trapezoid (a triangle for short moves) whose limits come from every joint:
//! ṡ_max = min_i v_i/|Δθ_i|, s̈_max = min_i a_i/|Δθ_i|, so no joint exceeds its own speed or
//! acceleration. The joint ranges form a box, so a straight line between two in-range vectors stays
//! in range the whole way. Time is an input (`t_secs`); nothing here reads a clock.

use crate::kinematics::{JOINT_COUNT, Joints};
use serde::Serialize;

/// Smallest speed override, percent.
pub const MIN_OVERRIDE_PERCENT: f64 = 1.0;
/// Largest speed override, percent.
pub const MAX_OVERRIDE_PERCENT: f64 = 100.0;
/// Joint moves shorter than this (radians) count as not moving.
pub const STILL_TOL_RAD: f64 = 1e-12;

/// Per-joint speed and acceleration limits (radians per second, per second²).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MotionLimits {
    pub max_speed_rad_s: [f64; JOINT_COUNT],
    pub max_accel_rad_s2: [f64; JOINT_COUNT],
}

impl Default for MotionLimits {
    /// 60, 40, 55, 50, 80 °/s and four times that per second (an assumption: the RM-501's real
    /// figures were never published).
    fn default() -> Self {
        let speed_deg = [60.0, 40.0, 55.0, 50.0, 80.0];
        Self {
            max_speed_rad_s: speed_deg.map(|v: f64| v.to_radians()),
            max_accel_rad_s2: speed_deg.map(|v: f64| (4.0 * v).to_radians()),
        }
    }
}

impl MotionLimits {
    /// The limits at a speed override: speeds × k, accelerations × k² with k = percent/100, so the
    /// same motion is stretched in time by 1/k. `percent` is clamped to [1, 100].
    pub fn scaled(&self, override_percent: f64) -> Self {
        let k = override_percent.clamp(MIN_OVERRIDE_PERCENT, MAX_OVERRIDE_PERCENT) / 100.0;
        Self {
            max_speed_rad_s: self.max_speed_rad_s.map(|v| v * k),
            max_accel_rad_s2: self.max_accel_rad_s2.map(|a| a * k * k),
        }
    }
}

/// The fastest time (s) for one joint to move `distance_rad` from rest to rest (trapezoid or triangle).
pub fn min_time_secs(distance_rad: f64, max_speed_rad_s: f64, max_accel_rad_s2: f64) -> f64 {
    let d = distance_rad.abs();
    if d <= STILL_TOL_RAD {
        0.0
    } else if d >= max_speed_rad_s * max_speed_rad_s / max_accel_rad_s2 {
        d / max_speed_rad_s + max_speed_rad_s / max_accel_rad_s2
    } else {
        2.0 * (d / max_accel_rad_s2).sqrt()
    }
}

/// The path profile s(t) of a move: from path speed `v0`, change speed at `a1` (signed) for `t1`
/// to `vp`, cruise for `t2`, brake at `a3` for `t3` to rest at s = 1. A move from rest is the
/// symmetric trapezoid (or triangle); a move re-timed under way ([`JointMove::continued`]) starts
/// at its present speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
struct Profile {
    v0: f64,
    a1: f64,
    t1: f64,
    vp: f64,
    t2: f64,
    a3: f64,
    t3: f64,
}

impl Profile {
    const STILL: Self = Self {
        v0: 0.0,
        a1: 0.0,
        t1: 0.0,
        vp: 0.0,
        t2: 0.0,
        a3: 0.0,
        t3: 0.0,
    };

    /// The fastest profile over s ∈ [0, 1] from path speed `v0` under the path limits `vmax`,
    /// `amax`. Slowing down to a lower `vmax` may use `a_transition` (≥ `amax`: the deceleration
    /// the move was running under, which the arm can do); the final braking uses `amax` where the
    /// rest of the path allows it, else just as hard as needed (never beyond `a_transition`).
    fn from_speed(v0: f64, vmax: f64, amax: f64, a_transition: f64) -> Self {
        let v0 = v0.max(0.0);
        let at = a_transition.max(amax);
        // Braking all the way at the gentlest deceleration that still stops on the target.
        let brake_only = |v0: f64| {
            let a3 = v0 * v0 / 2.0;
            Self {
                v0,
                vp: v0,
                a3,
                t3: if a3 > 0.0 { v0 / a3 } else { 0.0 },
                ..Self::STILL
            }
        };
        if v0 > vmax {
            let d1 = (v0 * v0 - vmax * vmax) / (2.0 * at);
            let d3 = vmax * vmax / (2.0 * amax);
            if d1 + d3 <= 1.0 {
                return Self {
                    v0,
                    a1: -at,
                    t1: (v0 - vmax) / at,
                    vp: vmax,
                    t2: (1.0 - d1 - d3) / vmax,
                    a3: amax,
                    t3: vmax / amax,
                };
            }
            // No room to cruise: slow down at `at` to vp, then brake at `amax` (if that fits).
            let room = 1.0 - v0 * v0 / (2.0 * at);
            if room >= 0.0 && at > amax {
                let vp = (room / (1.0 / (2.0 * amax) - 1.0 / (2.0 * at)))
                    .sqrt()
                    .min(v0);
                return Self {
                    v0,
                    a1: -at,
                    t1: (v0 - vp) / at,
                    vp,
                    t2: 0.0,
                    a3: amax,
                    t3: vp / amax,
                };
            }
            return brake_only(v0);
        }
        if v0 * v0 / (2.0 * amax) >= 1.0 {
            return brake_only(v0);
        }
        let vp = vmax.min(((2.0 * amax + v0 * v0) / 2.0).sqrt());
        let d1 = (vp * vp - v0 * v0) / (2.0 * amax);
        let d3 = vp * vp / (2.0 * amax);
        Self {
            v0,
            a1: amax,
            t1: (vp - v0) / amax,
            vp,
            t2: ((1.0 - d1 - d3) / vp).max(0.0),
            a3: amax,
            t3: vp / amax,
        }
    }

    fn duration_secs(&self) -> f64 {
        self.t1 + self.t2 + self.t3
    }

    /// (s, ṡ) at τ ∈ [0, duration].
    fn at(&self, tau: f64) -> (f64, f64) {
        let s1 = self.v0 * self.t1 + 0.5 * self.a1 * self.t1 * self.t1;
        if tau < self.t1 {
            return (
                self.v0 * tau + 0.5 * self.a1 * tau * tau,
                self.v0 + self.a1 * tau,
            );
        }
        let s2 = s1 + self.vp * self.t2;
        if tau < self.t1 + self.t2 {
            return (s1 + self.vp * (tau - self.t1), self.vp);
        }
        let r = tau - self.t1 - self.t2;
        (
            s2 + self.vp * r - 0.5 * self.a3 * r * r,
            (self.vp - self.a3 * r).max(0.0),
        )
    }
}

/// A synchronous joint move, sampled at any time.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct JointMove {
    start: Joints,
    target: Joints,
    duration_secs: f64,
    /// Duration of the acceleration (= deceleration) phase of s(t).
    accel_secs: f64,
    /// Path acceleration s̈ (1/s²).
    path_accel: f64,
    /// Peak path speed ṡ (1/s).
    path_speed: f64,
    /// 1-based joint whose own fastest time is longest (it leads); `None` for a zero move.
    leading_joint: Option<usize>,
    /// The profile s(t) (from rest: the trapezoid of `accel_secs`, `path_accel`, `path_speed`).
    profile: Profile,
}

impl JointMove {
    /// Plans the move from `start` to `target` under `limits` (already scaled by the override).
    ///
    /// ```
    /// use rm501_teachbox::{kinematics::Joints, motion::{JointMove, MotionLimits}};
    /// let a = Joints::from_deg([0.0, 60.0, -60.0, -60.0, 0.0]).unwrap();
    /// let b = Joints::from_deg([30.0, 50.0, -40.0, -60.0, 10.0]).unwrap();
    /// let m = JointMove::plan(&a, &b, &MotionLimits::default());
    /// assert_eq!(m.sample(m.duration_secs()), b);
    /// assert_eq!(m.sample(0.0), a);
    /// ```
    pub fn plan(start: &Joints, target: &Joints, limits: &MotionLimits) -> Self {
        let (s, t) = (start.rad(), target.rad());
        let mut path_speed = f64::INFINITY;
        let mut path_accel = f64::INFINITY;
        let mut leading: Option<(usize, f64)> = None;
        for i in 0..JOINT_COUNT {
            let d = (t[i] - s[i]).abs();
            if d <= STILL_TOL_RAD {
                continue;
            }
            let (v, a) = (limits.max_speed_rad_s[i], limits.max_accel_rad_s2[i]);
            path_speed = path_speed.min(v / d);
            path_accel = path_accel.min(a / d);
            let own = min_time_secs(d, v, a);
            if leading.is_none_or(|(_, best)| own > best) {
                leading = Some((i + 1, own));
            }
        }
        let (duration_secs, accel_secs) = if leading.is_none() {
            path_speed = 0.0;
            path_accel = 0.0;
            (0.0, 0.0)
        } else if path_speed * path_speed / path_accel >= 1.0 {
            // Triangle: the cruise speed is never reached.
            let ta = (1.0 / path_accel).sqrt();
            path_speed = path_accel * ta;
            (2.0 * ta, ta)
        } else {
            let ta = path_speed / path_accel;
            (ta + 1.0 / path_speed, ta)
        };
        let profile = if leading.is_none() {
            Profile::STILL
        } else {
            Profile {
                v0: 0.0,
                a1: path_accel,
                t1: accel_secs,
                vp: path_speed,
                t2: (duration_secs - 2.0 * accel_secs).max(0.0),
                a3: path_accel,
                t3: accel_secs,
            }
        };
        Self {
            start: *start,
            target: *target,
            duration_secs,
            accel_secs,
            path_accel,
            path_speed,
            leading_joint: leading.map(|(j, _)| j),
            profile,
        }
    }

    /// The rest of this move from `t_secs` on, re-timed under new `limits` (the speed override
    /// changed while it runs): the same straight joint path from where the arm is at `t_secs` to
    /// the same target, starting at the present speed (no jump), then the fastest profile the new
    /// limits allow. Lowering the override brakes at the new limits; if the rest is too short to
    /// brake that gently, just as hard as needed (never harder than the limits the move was
    /// running under allowed). All joints still start and stop together; the leading joint is
    /// the one that binds the new limits.
    pub fn continued(&self, t_secs: f64, limits: &MotionLimits) -> Self {
        if t_secs.is_nan() || t_secs <= 0.0 || t_secs >= self.duration_secs {
            return if t_secs >= self.duration_secs {
                Self::plan(&self.target, &self.target, limits)
            } else {
                Self::plan(&self.start, &self.target, limits)
            };
        }
        let here = self.sample(t_secs);
        let rest = 1.0 - self.progress(t_secs);
        let mut next = Self::plan(&here, &self.target, limits);
        if next.leading_joint.is_none() || rest <= STILL_TOL_RAD {
            return next;
        }
        // In the new path units (s' = 0 here, 1 at the target) speeds and accelerations are
        // divided by the rest (1 − s). The speed cap is the new limits' (not the peak of a
        // triangle that `plan` reached from rest).
        let v0 = self.path_speed(t_secs) / rest;
        let (here_rad, target_rad) = (here.rad(), self.target.rad());
        let vmax = (0..JOINT_COUNT)
            .filter(|&i| (target_rad[i] - here_rad[i]).abs() > STILL_TOL_RAD)
            .map(|i| limits.max_speed_rad_s[i] / (target_rad[i] - here_rad[i]).abs())
            .fold(f64::INFINITY, f64::min);
        let a_running = self.path_accel / rest;
        next.profile = Profile::from_speed(v0, vmax, next.path_accel, a_running);
        next.duration_secs = next.profile.duration_secs();
        next.accel_secs = next.profile.t1.max(next.profile.t3);
        next.path_speed = next.profile.v0.max(next.profile.vp);
        next.path_accel = next.profile.a1.abs().max(next.profile.a3);
        next
    }

    /// Start joints.
    pub fn start(&self) -> &Joints {
        &self.start
    }

    /// Target joints.
    pub fn target(&self) -> &Joints {
        &self.target
    }

    /// Total duration (s); every joint starts at 0 and stops here.
    pub fn duration_secs(&self) -> f64 {
        self.duration_secs
    }

    /// The 1-based joint that leads (the slowest on its own); `None` for a zero move.
    pub fn leading_joint(&self) -> Option<usize> {
        self.leading_joint
    }

    /// Path parameter s(t) ∈ [0, 1]; 0 before the start, 1 from the end on.
    pub fn progress(&self, t_secs: f64) -> f64 {
        let total = self.duration_secs;
        if (t_secs.is_nan() || t_secs <= 0.0) || total <= 0.0 {
            return if total <= 0.0 && t_secs >= 0.0 {
                1.0
            } else {
                0.0
            };
        }
        if t_secs >= total {
            return 1.0;
        }
        let (s, _) = self.profile.at(t_secs);
        s.clamp(0.0, 1.0)
    }

    /// Path speed ṡ(t) (1/s); at t = 0 the speed the move starts with (0 from rest, the present
    /// speed of a re-timed move).
    pub fn path_speed(&self, t_secs: f64) -> f64 {
        let total = self.duration_secs;
        if (t_secs.is_nan() || t_secs < 0.0) || t_secs >= total {
            return 0.0;
        }
        self.profile.at(t_secs).1
    }

    /// The joints at time `t_secs` since the start; exactly the target from the end on.
    pub fn sample(&self, t_secs: f64) -> Joints {
        if t_secs >= self.duration_secs {
            return self.target;
        }
        let s = self.progress(t_secs);
        let (a, b) = (self.start.rad(), self.target.rad());
        let mut out = [0.0; JOINT_COUNT];
        for i in 0..JOINT_COUNT {
            out[i] = a[i] + (b[i] - a[i]) * s;
        }
        Joints::from_rad(out).unwrap_or(self.start)
    }

    /// Joint speeds (rad/s) at time `t_secs`.
    pub fn joint_speeds_rad_s(&self, t_secs: f64) -> [f64; JOINT_COUNT] {
        let v = self.path_speed(t_secs);
        let (a, b) = (self.start.rad(), self.target.rad());
        std::array::from_fn(|i| (b[i] - a[i]) * v)
    }

    /// Peak joint speeds (rad/s) and accelerations (rad/s²) of the whole move.
    pub fn peaks(&self) -> ([f64; JOINT_COUNT], [f64; JOINT_COUNT]) {
        let (a, b) = (self.start.rad(), self.target.rad());
        let d: [f64; JOINT_COUNT] = std::array::from_fn(|i| (b[i] - a[i]).abs());
        (
            d.map(|x| x * self.path_speed),
            d.map(|x| x * self.path_accel),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn slowest_joint_leads_and_limits_hold() {
        let limits = MotionLimits::default();
        let a = Joints::from_deg([0.0, 0.0, 0.0, 0.0, 0.0]).unwrap();
        // J2 (40 °/s) moving 80° is slower than J1 (60 °/s) moving 90°.
        let b = Joints::from_deg([90.0, 80.0, 0.0, 0.0, 5.0]).unwrap();
        let m = JointMove::plan(&a, &b, &limits);
        assert_eq!(m.leading_joint(), Some(2));
        let (v, acc) = m.peaks();
        for i in 0..JOINT_COUNT {
            assert!(v[i] <= limits.max_speed_rad_s[i] * (1.0 + 1e-12));
            assert!(acc[i] <= limits.max_accel_rad_s2[i] * (1.0 + 1e-12));
        }
        // J2's own time: 80/40 + 40/160 = 2.25 s; J2 binds both limits here.
        assert!(
            (m.duration_secs() - 2.25).abs() < 1e-9,
            "{}",
            m.duration_secs()
        );
        assert_eq!(m.sample(10.0), b);
        assert_eq!(m.sample(-1.0), a);
    }

    #[test]
    fn zero_move_is_instant() {
        let a = Joints::from_deg([10.0, 20.0, -30.0, 0.0, 0.0]).unwrap();
        let m = JointMove::plan(&a, &a, &MotionLimits::default());
        assert_eq!(m.duration_secs(), 0.0);
        assert_eq!(m.leading_joint(), None);
        assert_eq!(m.sample(0.0), a);
    }

    #[test]
    fn override_stretches_time() {
        let a = Joints::ZERO;
        let b = Joints::from_deg([20.0, 10.0, -10.0, 5.0, 0.0]).unwrap();
        let full = JointMove::plan(&a, &b, &MotionLimits::default());
        let half = JointMove::plan(&a, &b, &MotionLimits::default().scaled(50.0));
        assert!((half.duration_secs() - 2.0 * full.duration_secs()).abs() < 1e-9);
    }
}
