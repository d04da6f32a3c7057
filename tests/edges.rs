//! Correct at the edges (issue 6, items 1–5 and 7): property tests over whole classes — poses on
//! every joint bound and with a straight elbow, single-precision and 7-digit frames, frames a hair
//! off the waist axis or off vertical, limit refusals, independence of `current` — and one named
//! regression test per defect example. No proptest: a deterministic sampler, so the same bodies run
//! natively and as wasm in headless Chromium (fewer samples there).

#[path = "support/sample.rs"]
mod sample;
mod support;

use glam::{DAffine3, DMat3, DQuat, DVec3};
use rm501_teachbox::correction::{Axis, correct, plan_xyz_jog};
use rm501_teachbox::kinematics::{
    FrameInvalid, IkKind, IkResult, JOINT_COUNT, JointOutOfLimit, Joints, LIMIT_SLACK_DEG,
    NoSolution, Robot, affine_from_rows, frame_rows, nearest_roll,
};
use rm501_teachbox::math::wrap_pi;
use rm501_teachbox::refusal::{Lang, Refusal};
use rm501_teachbox::teachbox::{Command, JogKey, Status, Teachbox};
use sample::Sampler;
use support::{deg, joint_gap};
#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;
#[cfg(target_arch = "wasm32")]
wasm_bindgen_test::wasm_bindgen_test_configure!(run_in_browser);

/// Samples per property natively and in the browser.
#[cfg(not(target_arch = "wasm32"))]
const N: usize = 50_000;
#[cfg(target_arch = "wasm32")]
const N: usize = 500;

/// FK → IK recovery: TCP (mm) and rotation elements.
const RECOVER_MM: f64 = 1e-9;
const RECOVER_ROT: f64 = 1e-9;
/// A zero-length jog may change the joints by rounding only (radians).
const NOOP_JOINT_RAD: f64 = 1e-6;

const AXES: [Axis; 3] = [Axis::X, Axis::Y, Axis::Z];

/// Failures of a property, by category: every sample is checked (no stop at the first), and the
/// test fails at the end with the count and the first examples of each category.
#[derive(Default)]
struct Failures(std::collections::BTreeMap<&'static str, (usize, Vec<String>)>);

impl Failures {
    fn check(
        &mut self,
        ok: bool,
        category: &'static str,
        message: impl FnOnce() -> String,
    ) -> bool {
        if !ok {
            let entry = self.0.entry(category).or_default();
            entry.0 += 1;
            if entry.1.len() < 3 {
                entry.1.push(message());
            }
        }
        ok
    }

    #[track_caller]
    fn finish(self, samples: usize) {
        if self.0.is_empty() {
            return;
        }
        let mut text = String::new();
        for (category, (count, first)) in &self.0 {
            text +=
                &format!("\n== {category}: {count} failed checks in {samples} samples; first:\n");
            for m in first {
                text += &format!("  - {m}\n");
            }
        }
        panic!("{text}");
    }
}

// ---------------------------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------------------------

/// Largest |element| difference of two rotation parts.
fn rot_gap(a: &DMat3, b: &DMat3) -> f64 {
    (*a - *b)
        .to_cols_array()
        .iter()
        .fold(0.0_f64, |m, v| m.max(v.abs()))
}

fn pos_gap(a: &DAffine3, b: &DAffine3) -> f64 {
    (a.translation - b.translation).length()
}

/// Largest |element| difference of two vectors.
fn vec_gap(a: DVec3, b: DVec3) -> f64 {
    (a - b).abs().max_element()
}

/// Max joint difference in radians, θ5 compared modulo 360°.
fn joint_gap_mod_roll(a: &Joints, b: &Joints) -> f64 {
    let (a, b) = (a.rad(), b.rad());
    (0..JOINT_COUNT)
        .map(|i| {
            if i == 4 {
                wrap_pi(a[i] - b[i]).abs()
            } else {
                (a[i] - b[i]).abs()
            }
        })
        .fold(0.0, f64::max)
}

/// Every joint (1-based) that `j` puts outside its range (with the limit slack).
fn violated_joints(robot: &Robot, j: &Joints) -> Vec<usize> {
    let slack = LIMIT_SLACK_DEG.to_radians();
    let l = &robot.limits;
    (0..JOINT_COUNT)
        .filter(|&i| {
            let v = j.get(i);
            !(v >= l.min_rad[i] - slack && v <= l.max_rad[i] + slack)
        })
        .map(|i| i + 1)
        .collect()
}

fn in_range_solutions(ik: &IkResult) -> Vec<Joints> {
    ik.solutions
        .iter()
        .filter(|s| s.within_limits())
        .map(|s| s.joints)
        .collect()
}

/// A short description of an IK result for assertion messages.
fn ik_text(ik: &IkResult) -> String {
    let sols: Vec<String> = ik
        .solutions
        .iter()
        .map(|s| {
            format!(
                "{:?} {:?}/{:?}{}{}",
                s.joints.deg(),
                s.branch,
                s.elbow,
                if s.settled { " settled" } else { "" },
                s.violation.map(|v| format!(" ✗ {v}")).unwrap_or_default()
            )
        })
        .collect();
    format!(
        "kind {:?}, reason {:?}, projection {:?}, solutions [{}]",
        ik.kind,
        ik.reason.map(|r| r.to_string()),
        ik.projection,
        sols.join("; ")
    )
}

/// Joints with the TCP exactly on the waist axis (r = 0): θ1, θ2, θ3, θ5 from the bound sampler,
/// φ solved from a2·cos θ2 + a3·cos(θ2 + θ3) + d5·cos φ = 0 (either sign), θ4 = φ − θ2 − θ3.
/// `None` when no φ does it. θ4 may be out of range.
fn on_axis_joints(s: &mut Sampler, robot: &Robot) -> Option<Joints> {
    let g = &robot.geometry;
    let mut j = s.joints_on_bounds(&robot.limits).rad();
    let c = -(g.upper_arm_mm * j[1].cos() + g.forearm_mm * (j[1] + j[2]).cos()) / g.tool_mm;
    if c.abs() > 1.0 {
        return None;
    }
    let phi = s.sign() * c.acos();
    j[3] = wrap_pi(phi - j[1] - j[2]);
    Joints::from_rad(j).ok()
}

/// Joints with the tool vertical (φ = ±90°), the others from the bound sampler. θ4 may be out of range.
fn tool_vertical_joints(s: &mut Sampler, robot: &Robot) -> Joints {
    let mut j = s.joints_on_bounds(&robot.limits).rad();
    j[3] = wrap_pi(s.sign() * std::f64::consts::FRAC_PI_2 - j[1] - j[2]);
    Joints::from_rad(j).unwrap()
}

/// Joints with the TCP on the axis *and* the tool vertical: θ3 ∈ [−25°, 0] (often exactly 0),
/// θ2 = atan2(a2 + a3·cos θ3, a3·sin θ3) puts the wrist on the axis, φ = ±90°.
fn axis_and_vertical_joints(s: &mut Sampler, robot: &Robot) -> Joints {
    let g = &robot.geometry;
    let t3 = if s.chance(0.3) {
        0.0
    } else {
        -s.range(0.0, 25.0).to_radians()
    };
    let t2 = (g.upper_arm_mm + g.forearm_mm * t3.cos()).atan2(g.forearm_mm * t3.sin());
    let t4 = s.sign() * std::f64::consts::FRAC_PI_2 - t2 - t3;
    let t1 = s.joint_on_bounds(&robot.limits, 0);
    let t5 = s.joint_on_bounds(&robot.limits, 4);
    Joints::from_rad([t1, t2, t3, wrap_pi(t4), t5]).unwrap()
}

/// An in-limit pose: mostly every joint from the bound sampler, sometimes on the axis, with a
/// vertical tool, or both.
fn in_limit_sample(s: &mut Sampler, robot: &Robot) -> Joints {
    loop {
        let j = match s.below(10) {
            0 => on_axis_joints(s, robot),
            1 => Some(tool_vertical_joints(s, robot)),
            2 => Some(axis_and_vertical_joints(s, robot)),
            _ => Some(s.joints_on_bounds(&robot.limits)),
        };
        if let Some(j) = j.filter(|j| robot.limits.check(j).is_ok()) {
            return j;
        }
    }
}

/// A frame with every one of its 12 elements mapped by `f`.
fn map_frame(frame: &DAffine3, f: impl Fn(f64) -> f64) -> DAffine3 {
    affine_from_rows(&frame_rows(frame).map(|row| row.map(&f)))
}

fn to_f32(x: f64) -> f64 {
    x as f32 as f64
}

/// Seven significant decimal digits, as Ada's `FLOAT'Image` prints them.
fn to_7_digits(x: f64) -> f64 {
    format!("{x:.6e}").parse().unwrap()
}

/// `frame` turned by the smallest rotation that takes its approach vector to `a_new`. (Not
/// `DQuat::from_rotation_arc`: it returns the identity for angles below ~3e-8 rad.)
fn tilted(frame: &DAffine3, a_new: DVec3) -> DAffine3 {
    let (a, a_new) = (frame.matrix3.z_axis, a_new.normalize());
    let axis = a.cross(a_new);
    let q = if axis.length() > 0.0 {
        DQuat::from_axis_angle(axis.normalize(), axis.length().atan2(a.dot(a_new)))
    } else {
        DQuat::IDENTITY
    };
    DAffine3 {
        matrix3: DMat3::from_quat(q) * frame.matrix3,
        translation: frame.translation,
    }
}

// ---------------------------------------------------------------------------------------------
// a) every in-limit pose is recovered; a zero-length jog is a no-op
// ---------------------------------------------------------------------------------------------

#[test]
fn every_in_limit_pose_is_recovered_and_a_zero_jog_is_a_no_op() {
    let robot = Robot::default();
    let mut s = Sampler::new(0xA11_B0DE5);
    let mut f = Failures::default();
    for _ in 0..N {
        let start = in_limit_sample(&mut s, &robot);
        let pose = robot.forward(&start);
        let at = start.deg();
        for (name, result) in [
            ("inverse", robot.inverse(&pose, Some(&start))),
            (
                "inverse_computed",
                robot.inverse_computed(&pose, Some(&start)),
            ),
        ] {
            let Ok(ik) = result else {
                f.check(false, "FK frame rejected", || {
                    format!("{name}: θ = {at:?}°: {}", result.unwrap_err())
                });
                continue;
            };
            let category = if name == "inverse" {
                "inverse: kind none"
            } else {
                "inverse_computed: kind none"
            };
            if !f.check(ik.kind != IkKind::None, category, || {
                format!("θ = {at:?}°: {}", ik_text(&ik))
            }) {
                continue;
            }
            let Some(best) = ik.best() else { continue };
            let again = robot.forward(&best.joints);
            let category = if name == "inverse" {
                "inverse: best misses the pose"
            } else {
                "inverse_computed: best misses the pose"
            };
            // Exact, up to what the IK reports: the projection onto the nearest 5-axis frame (a
            // reduction within the precision, say) and a settled solution's own miss.
            let (pos_tol, rot_tol) = (
                RECOVER_MM + ik.projection.position_change_mm + best.miss_position_mm,
                RECOVER_ROT + ik.projection.rotation_change + best.miss_rotation,
            );
            f.check(
                pos_gap(&again, &pose) <= pos_tol
                    && rot_gap(&again.matrix3, &pose.matrix3) <= rot_tol,
                category,
                || {
                    format!(
                        "θ = {at:?}°: best {:?}° misses the pose by {:.3e} mm / {:.3e}: {}",
                        best.joints.deg(),
                        pos_gap(&again, &pose),
                        rot_gap(&again.matrix3, &pose.matrix3),
                        ik_text(&ik)
                    )
                },
            );
            if name == "inverse_computed" {
                // At f64 precision every in-range solution is the pose itself.
                for sol in in_range_solutions(&ik) {
                    let g = robot.forward(&sol);
                    f.check(
                        pos_gap(&g, &pose) <= RECOVER_MM
                            && rot_gap(&g.matrix3, &pose.matrix3) <= RECOVER_ROT,
                        "inverse_computed: an in-range solution misses the pose",
                        || {
                            format!(
                                "θ = {at:?}°: in-range {:?}° misses the pose by {:.3e} mm / {:.3e}",
                                sol.deg(),
                                pos_gap(&g, &pose),
                                rot_gap(&g.matrix3, &pose.matrix3)
                            )
                        },
                    );
                }
            }
        }
        if let Ok(ik) = robot.inverse(&pose, None) {
            f.check(
                ik.kind != IkKind::None,
                "inverse without current: kind none",
                || format!("θ = {at:?}°: {}", ik_text(&ik)),
            );
        }

        for axis in AXES {
            match plan_xyz_jog(&robot, &start, axis, 0.0) {
                Err(e) => {
                    f.check(false, "zero jog refused", || {
                        format!("{axis:?} from θ = {at:?}°: {e}")
                    });
                }
                Ok(jog) => {
                    let after = robot.forward(&jog.target);
                    f.check(
                        joint_gap(&jog.target, &start) <= NOOP_JOINT_RAD
                            && pos_gap(&after, &pose) <= RECOVER_MM
                            && rot_gap(&after.matrix3, &pose.matrix3) <= RECOVER_ROT,
                        "zero jog is not a no-op",
                        || {
                            format!(
                                "{axis:?} from θ = {at:?}° goes to {:?}° ({:.3e} rad, {:.3e} mm, {:.3e})",
                                jog.target.deg(),
                                joint_gap(&jog.target, &start),
                                pos_gap(&after, &pose),
                                rot_gap(&after.matrix3, &pose.matrix3)
                            )
                        },
                    );
                }
            }
        }
    }
    f.finish(N);
}

// ---------------------------------------------------------------------------------------------
// b) single-precision and 7-digit frames are accepted and solved within the projection
// ---------------------------------------------------------------------------------------------

#[test]
fn single_precision_and_seven_digit_frames_are_solved_within_the_projection() {
    let robot = Robot::default();
    let mut s = Sampler::new(0x0F10_A732);
    let mut f = Failures::default();
    for _ in 0..N {
        let start = in_limit_sample(&mut s, &robot);
        let at = start.deg();
        let pose = robot.forward(&start);
        for (name, frame) in [
            ("f32", map_frame(&pose, to_f32)),
            ("7 digits", map_frame(&pose, to_7_digits)),
        ] {
            // The sampled joints are in range and reproduce the rounded frame this closely.
            let own = format!(
                "(θ itself is {:.1e} mm / {:.1e} from it)",
                pos_gap(&pose, &frame),
                rot_gap(&pose.matrix3, &frame.matrix3)
            );
            let ik = match robot.inverse(&frame, Some(&start)) {
                Ok(ik) => ik,
                Err(e) => {
                    let category = if name == "f32" {
                        "f32 frame rejected"
                    } else {
                        "7-digit frame rejected"
                    };
                    f.check(false, category, || format!("θ = {at:?}° {own}: {e}"));
                    continue;
                }
            };
            let category = if name == "f32" {
                "f32 frame: kind none"
            } else {
                "7-digit frame: kind none"
            };
            if !f.check(ik.kind != IkKind::None, category, || {
                format!("θ = {at:?}° {own}: {}", ik_text(&ik))
            }) {
                continue;
            }
            let p = ik.projection;
            let pos_tol = p.position_change_mm + p.reach_gap_mm + p.position_precision_mm + 1e-12;
            let rot_tol = p.rotation_change + 3.0 * p.rotation_precision;
            for sol in in_range_solutions(&ik) {
                let g = robot.forward(&sol);
                f.check(
                    pos_gap(&g, &frame) <= pos_tol && rot_gap(&g.matrix3, &frame.matrix3) <= rot_tol,
                    "solution farther than the projection",
                    || {
                        format!(
                            "{name} frame of θ = {at:?}°: in-range {:?}° is {:.3e} mm (allowed {pos_tol:.3e}) / {:.3e} (allowed {rot_tol:.3e}) off: {}",
                            sol.deg(),
                            pos_gap(&g, &frame),
                            rot_gap(&g.matrix3, &frame.matrix3),
                            ik_text(&ik)
                        )
                    },
                );
            }
        }
    }
    f.finish(N);
}

// ---------------------------------------------------------------------------------------------
// c) frames a hair off the axis / off vertical: a solution keeps the requested a, or a typed error
// ---------------------------------------------------------------------------------------------

/// A frame near the thresholds, and how it was made (for the message).
fn near_threshold_frame(s: &mut Sampler, robot: &Robot) -> (DAffine3, String) {
    let flavor = s.below(3);
    let joints = match flavor {
        0 => loop {
            if let Some(j) = on_axis_joints(s, robot) {
                break j;
            }
        },
        1 => tool_vertical_joints(s, robot),
        _ => axis_and_vertical_joints(s, robot),
    };
    let mut frame = robot.forward(&joints);
    let mut how = format!("fk({:?}°)", joints.deg());
    if flavor != 1 {
        // Move the TCP sideways off the axis.
        let (m, dir) = (s.log_uniform(1e-12, 1e-3), s.angle());
        frame.translation.x = m * dir.cos();
        frame.translation.y = m * dir.sin();
        how += &format!(" with p⁰ set to {m:.3e} mm at {:.3}°", dir.to_degrees());
    }
    if flavor != 0 {
        // Tilt the tool off vertical.
        let (m, dir) = (s.log_uniform(1e-12, 1e-3), s.angle());
        let z = frame.matrix3.z_axis.z.signum() * (1.0 - m * m).sqrt();
        frame = tilted(&frame, DVec3::new(m * dir.cos(), m * dir.sin(), z));
        how += &format!(" with a⁰ set to {m:.3e} at {:.3}°", dir.to_degrees());
    }
    (frame, how)
}

/// Returns how many in-range solutions were checked.
fn check_approach_kept(f: &mut Failures, robot: &Robot, frame: &DAffine3, how: &str) -> usize {
    let mut checked = 0;
    for (name, result) in [
        ("inverse", robot.inverse(frame, None)),
        ("inverse_computed", robot.inverse_computed(frame, None)),
    ] {
        let Ok(ik) = result else { continue }; // a typed FrameInvalid is a right answer
        let p = ik.projection;
        for solution in ik.solutions.iter().filter(|s| s.within_limits()) {
            // What the IK reports: the projection, and a settled solution's own miss (a pose
            // beyond a bound by a rounding amount is taken on the bound).
            let a_tol = p.rotation_change + solution.miss_rotation + 1e-9;
            let sol = solution.joints;
            let pos_tol = p.position_change_mm
                + p.reach_gap_mm
                + solution.miss_position_mm
                + p.position_precision_mm
                + 1e-12;
            checked += 1;
            let g = robot.forward(&sol);
            let miss = vec_gap(g.matrix3.z_axis, frame.matrix3.z_axis);
            // Split by size: beyond the frame's own precision (an item-1 answer), or within it.
            let gross = miss > p.rotation_change + p.rotation_precision;
            let category = match (name == "inverse", gross) {
                (true, true) => "inverse: approach a off by more than the frame precision",
                (true, false) => {
                    "inverse: approach a off by more than rotation_change + 1e-9 (within the precision)"
                }
                (false, true) => {
                    "inverse_computed: approach a off by more than the frame precision"
                }
                (false, false) => {
                    "inverse_computed: approach a off by more than rotation_change + 1e-9 (within the precision)"
                }
            };
            f.check(miss <= a_tol, category, || {
                format!(
                    "{how}: in-range {:?}° has a = {} for a = {} ({miss:.3e} off, allowed {a_tol:.3e}): {}",
                    sol.deg(),
                    g.matrix3.z_axis,
                    frame.matrix3.z_axis,
                    ik_text(&ik)
                )
            });
            let category = if name == "inverse" {
                "inverse: wrong TCP"
            } else {
                "inverse_computed: wrong TCP"
            };
            f.check(pos_gap(&g, frame) <= pos_tol, category, || {
                format!(
                    "{how}: in-range {:?}° misses the TCP by {:.3e} mm (allowed {pos_tol:.3e}): {}",
                    sol.deg(),
                    pos_gap(&g, frame),
                    ik_text(&ik)
                )
            });
        }
    }
    checked
}

#[test]
fn frames_near_the_axis_or_vertical_never_give_a_wrong_approach() {
    let robot = Robot::default();
    let mut f = Failures::default();
    // The issue's example first.
    let mut example = robot.forward(&deg([0.0, 84.0, 0.0, 16.646, 0.0]));
    example.translation = DVec3::new(0.0, 1e-7, 839.2176);
    assert!(
        check_approach_kept(&mut f, &robot, &example, "the issue's example") > 0,
        "the issue's example is solved"
    );
    // p⁰ just above the f64 frame precision (8.45e-10 mm at 845 mm) and below P0_ZERO_TOL_MM.
    for (py, a0) in [(9e-10, 0.0), (9e-10, 1e-11), (5e-10, 1e-11)] {
        let mut frame = tilted(
            &robot.forward(&deg([0.0, 90.0, 0.0, 0.0, 0.0])),
            DVec3::new(a0, 0.0, 1.0),
        );
        frame.translation = DVec3::new(0.0, py, 845.0);
        check_approach_kept(
            &mut f,
            &robot,
            &frame,
            &format!("fk(0, 90, 0, 0, 0) with p = (0, {py:e}, 845) and a⁰ = ({a0:e}, 0)"),
        );
    }
    let mut s = Sampler::new(0xA0_0A15);
    let mut checked = 0;
    for _ in 0..N {
        let (frame, how) = near_threshold_frame(&mut s, &robot);
        checked += check_approach_kept(&mut f, &robot, &frame, &how);
    }
    f.finish(N);
    assert!(
        checked >= N / 4,
        "only {checked} in-range solutions checked in {N} frames: the sampler misses the class"
    );
}

// ---------------------------------------------------------------------------------------------
// d) a limit refusal names a joint that the in-range elbow of the branch violates
// ---------------------------------------------------------------------------------------------

/// Checks a refused XYZ jog against an IK of the correction's target recomputed here: the joint
/// named must be one that the θ3 ≤ 0 elbow of the same waist branch (θ1 nearest θ1 + Δ, θ5 nearest
/// the current roll) violates, at the value reported. `true` when it was a limit refusal.
fn check_refusal_names_real_cause(
    f: &mut Failures,
    robot: &Robot,
    start: &Joints,
    axis: Axis,
    step_mm: f64,
    refusal: &Refusal,
) -> bool {
    let (limit, other_waist) = match refusal {
        Refusal::JointOutOfLimit { limit } => (*limit, None),
        Refusal::OtherWaistBranchOnly {
            limit,
            other_waist_deg,
        } => (*limit, Some(*other_waist_deg)),
        _ => return false,
    };
    let at = start.deg();
    let from = robot.forward(start);
    let c = correct(&from, from.translation + axis.unit() * step_mm);
    let ik = robot
        .inverse_computed(&c.frame_target, Some(start))
        .expect("a jog's target is a valid frame");
    let waist = start.get(0) + c.delta_rad;
    let candidates: Vec<Joints> = ik
        .solutions
        .iter()
        .map(|sol| {
            let mut rad = sol.joints.rad();
            rad[4] = nearest_roll(rad[4], start.get(4), &robot.limits);
            Joints::from_rad(rad).unwrap()
        })
        .collect();
    let down: Vec<Joints> = candidates
        .iter()
        .filter(|j| {
            wrap_pi(j.get(0) - waist).abs() < std::f64::consts::FRAC_PI_2
                && j.get(2) <= LIMIT_SLACK_DEG.to_radians()
        })
        .copied()
        .collect();
    let context = || {
        format!(
            "{axis:?} jog of {step_mm} mm from θ = {at:?}° refused with “{refusal}”; recomputed: {}",
            ik_text(&ik)
        )
    };
    if !f.check(
        !down.is_empty(),
        "no θ3 ≤ 0 solution on the branch",
        context,
    ) {
        return true;
    }
    let named = down.iter().any(|j| {
        violated_joints(robot, j).contains(&limit.joint)
            && (j.deg()[limit.joint - 1] - limit.value_deg).abs() < 1e-6
    });
    f.check(
        named,
        "the joint named is not violated by the θ3 ≤ 0 elbow",
        || {
            format!(
                "J{} at {}° named, but the θ3 ≤ 0 elbow {:?} violates {:?}: {}",
                limit.joint,
                limit.value_deg,
                down.iter().map(|j| j.deg()).collect::<Vec<_>>(),
                down.iter()
                    .map(|j| violated_joints(robot, j))
                    .collect::<Vec<_>>(),
                context()
            )
        },
    );
    if let Some(other) = other_waist {
        f.check(
            candidates
                .iter()
                .any(|j| violated_joints(robot, j).is_empty() && (j.deg()[0] - other).abs() < 1e-6),
            "no in-range solution on the other branch",
            || format!("θ1 = {other}°: {}", context()),
        );
    }
    true
}

#[test]
fn limit_refusals_name_a_joint_the_in_range_elbow_violates() {
    let robot = Robot::default();
    let mut f = Failures::default();
    let issue_start = deg([0.0, -20.0, 0.0, 80.0, 0.0]);
    let r = plan_xyz_jog(&robot, &issue_start, Axis::X, -10.0).expect_err("refused");
    check_refusal_names_real_cause(&mut f, &robot, &issue_start, Axis::X, -10.0, &r);
    let mut s = Sampler::new(0xD0_4E5);
    let mut refusals = 0;
    for _ in 0..N {
        let start = in_limit_sample(&mut s, &robot);
        let axis = s.pick(&AXES);
        let step_mm = s.sign() * s.log_uniform(1e-3, 100.0);
        if let Err(r) = plan_xyz_jog(&robot, &start, axis, step_mm)
            && check_refusal_names_real_cause(&mut f, &robot, &start, axis, step_mm, &r)
        {
            refusals += 1;
        }
    }
    f.finish(N);
    assert!(
        refusals >= N / 50,
        "only {refusals} limit refusals in {N} jogs: the sampler misses the class"
    );
}

// ---------------------------------------------------------------------------------------------
// e) the kind and the in-range solutions do not depend on `current`
// ---------------------------------------------------------------------------------------------

#[test]
fn kind_and_in_range_solutions_do_not_depend_on_current() {
    let robot = Robot::default();
    let mut s = Sampler::new(0xC044_1E47);
    let mut f = Failures::default();
    let issue = robot.forward(&deg([0.0, 60.0, -60.0, -60.0, -175.0]));
    for k in 0..N {
        let (frame, how) = match (k, s.below(4)) {
            (0, _) => (issue, "fk(0, 60, −60, −60, −175)".to_string()),
            (_, 0 | 1) => {
                let j = in_limit_sample(&mut s, &robot);
                (robot.forward(&j), format!("fk({:?}°)", j.deg()))
            }
            (_, 2) => {
                let j = s.joints_around(&robot.limits, 30f64.to_radians());
                (robot.forward(&j), format!("fk({:?}°)", j.deg()))
            }
            _ => {
                let j = in_limit_sample(&mut s, &robot);
                (
                    map_frame(&robot.forward(&j), to_f32),
                    format!("f32 fk({:?}°)", j.deg()),
                )
            }
        };
        let Ok(reference) = robot.inverse(&frame, None) else {
            continue;
        };
        let expected = in_range_solutions(&reference);
        // Currents: random ones, and rolls near ±180° and half a turn away from each solution's roll.
        let mut currents: Vec<Joints> = (0..3).map(|_| s.joints_on_bounds(&robot.limits)).collect();
        let base = s.joints_on_bounds(&robot.limits).rad();
        for roll_deg in [180.0, -180.0, 179.999_999_9, -179.999_999_9, 179.9, -179.9] {
            currents.push(
                Joints::from_rad([
                    base[0],
                    base[1],
                    base[2],
                    base[3],
                    f64::to_radians(roll_deg),
                ])
                .unwrap(),
            );
        }
        for sol in reference.solutions.iter().take(2) {
            let mut rad = sol.joints.rad();
            for off_deg in [180.1_f64, 179.9, 180.0] {
                rad[4] = wrap_pi(sol.joints.get(4) + off_deg.to_radians());
                currents.push(Joints::from_rad(rad).unwrap());
            }
        }
        for current in &currents {
            let ik = robot
                .inverse(&frame, Some(current))
                .expect("the same frame");
            let context = || {
                format!(
                    "{how}, current {:?}°: without current {}; with it {}",
                    current.deg(),
                    ik_text(&reference),
                    ik_text(&ik)
                )
            };
            if !f.check(
                ik.kind == reference.kind,
                "kind depends on current",
                context,
            ) || ik.kind == IkKind::Reduction
            {
                continue; // (a reduction keeps θ1 from `current`)
            }
            let got = in_range_solutions(&ik);
            let same = got.len() == expected.len()
                && expected
                    .iter()
                    .all(|e| got.iter().any(|g| joint_gap_mod_roll(g, e) <= 1e-9));
            f.check(same, "in-range solutions depend on current", context);
        }
    }
    f.finish(N);
}

// ---------------------------------------------------------------------------------------------
// Named regressions, one per defect example of issue 6
// ---------------------------------------------------------------------------------------------

/// Item 1: a hair off the axis, θ1 came from rounding noise and the sideways part of a was dropped
/// (kind two, a 10.65° off).
#[test]
fn item1_a_hair_off_the_axis_keeps_the_requested_approach() {
    let robot = Robot::default();
    let mut frame = robot.forward(&deg([0.0, 84.0, 0.0, 16.646, 0.0]));
    frame.translation = DVec3::new(0.0, 1e-7, 839.2176);
    let ik = robot
        .inverse(&frame, None)
        .expect("p⁰ is 1e-7 mm off the axis: within the frame's precision");
    // The TCP is on the axis within its precision and a⁰ points to −x: θ1 = 0 reaches it leaning
    // back, θ1 = 180° is out of J1's range.
    assert_eq!(ik.kind, IkKind::One, "{}", ik_text(&ik));
    for sol in in_range_solutions(&ik) {
        let a = robot.forward(&sol).matrix3.z_axis;
        assert!(
            vec_gap(a, frame.matrix3.z_axis) <= ik.projection.rotation_change + 1e-9,
            "{:?}°: a = {a} for {}",
            sol.deg(),
            frame.matrix3.z_axis
        );
        assert!(sol.deg()[0].abs() < 1e-6, "{:?}°", sol.deg());
    }
}

/// Item 2: an in-range pose at a bound with a straight elbow had "no solution".
#[test]
fn item2_poses_on_a_bound_with_a_straight_elbow_are_solved() {
    let robot = Robot::default();
    let j = deg([0.0, 100.0, 0.0, -45.0, 0.0]);
    let pose = robot.forward(&j);
    let ik = robot.inverse(&pose, Some(&j)).unwrap();
    assert_eq!(ik.kind, IkKind::One, "{}", ik_text(&ik));
    let best = robot.forward(&ik.best().unwrap().joints);
    assert!(
        pos_gap(&best, &pose) <= RECOVER_MM && rot_gap(&best.matrix3, &pose.matrix3) <= RECOVER_ROT
    );

    let jog = plan_xyz_jog(&robot, &j, Axis::X, 0.0).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        joint_gap(&jog.target, &j) <= NOOP_JOINT_RAD,
        "{:?}",
        jog.target.deg()
    );

    let from = deg([33.0, 0.0, -0.001, -90.0, 0.0]);
    let jog = plan_xyz_jog(&robot, &from, Axis::Z, 0.0).unwrap_or_else(|e| panic!("{e}"));
    assert!(
        joint_gap(&jog.target, &from) <= NOOP_JOINT_RAD,
        "{:?}",
        jog.target.deg()
    );

    let j = deg([-150.0, 100.0, 0.0, 90.0, -180.0]);
    let ik = robot.inverse(&robot.forward(&j), None).unwrap();
    assert_eq!(ik.kind, IkKind::Two, "{}", ik_text(&ik));
    assert!(
        in_range_solutions(&ik)
            .iter()
            .any(|s| (s.deg()[0] + 150.0).abs() < 1e-9),
        "no in-range solution at θ1 = −150°: {}",
        ik_text(&ik)
    );
}

/// Item 3: the refusal named J2 of the (never valid) elbow-up solution; the reachable elbow-down
/// solution is blocked by J4 at 95.53°.
#[test]
fn item3_a_refusal_names_the_joint_of_the_reachable_elbow() {
    let robot = Robot::default();
    let from = deg([0.0, -20.0, 0.0, 80.0, 0.0]);
    let refusal = plan_xyz_jog(&robot, &from, Axis::X, -10.0).expect_err("refused");
    let (Refusal::JointOutOfLimit { limit } | Refusal::OtherWaistBranchOnly { limit, .. }) =
        refusal
    else {
        panic!("{refusal}")
    };
    assert_eq!(limit.joint, 4, "{refusal}");
    assert!((limit.value_deg - 95.53).abs() < 0.005, "{refusal}");
    assert_eq!((limit.min_deg, limit.max_deg), (-90.0, 90.0), "{limit:?}");
    // The same ranking feeds the IK reason.
    let pose = robot.forward(&from);
    let c = correct(&pose, pose.translation - DVec3::X * 10.0);
    let ik = robot
        .inverse_computed(&c.frame_target, Some(&from))
        .unwrap();
    assert_eq!(ik.kind, IkKind::None, "{}", ik_text(&ik));
    assert!(
        matches!(ik.reason, Some(NoSolution::JointOutOfLimit(v)) if v.joint == 4),
        "{}",
        ik_text(&ik)
    );
}

/// Item 4: the kind depended on `current` through θ5's representative.
#[test]
fn item4_the_kind_does_not_depend_on_the_current_roll() {
    let robot = Robot::default();
    let frame = robot.forward(&deg([0.0, 60.0, -60.0, -60.0, -175.0]));
    for current in [
        Some(deg([0.0, 60.0, -60.0, -60.0, 5.1])),
        Some(deg([0.0, 60.0, -60.0, -60.0, 4.9])),
        None,
    ] {
        let ik = robot.inverse(&frame, current.as_ref()).unwrap();
        assert_eq!(
            ik.kind,
            IkKind::One,
            "current {:?}: {}",
            current.map(|c| c.deg()),
            ik_text(&ik)
        );
        let best = ik.best().unwrap().joints.deg();
        assert!(
            (best[4] + 175.0).abs() < 1e-9,
            "current {:?}: {best:?}",
            current.map(|c| c.deg())
        );
    }
}

/// Item 5: frames at Ada `FLOAT` precision were rejected; a frame clearly off stays invalid.
#[test]
fn item5_seven_digit_frames_are_accepted_and_clearly_off_ones_are_not() {
    let robot = Robot::default();
    let j = deg([10.0, 60.0, -60.0, -60.0, 15.0]);
    let exact = robot.forward(&j);
    let frame = map_frame(&exact, to_7_digits);
    let ik = robot
        .inverse(&frame, None)
        .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(ik.kind, IkKind::One, "{}", ik_text(&ik));
    let p = ik.projection;
    assert!(p.position_change_mm <= p.position_precision_mm, "{p:?}");
    assert!(p.position_precision_mm < 1e-3, "{p:?}");
    assert!(
        p.rotation_change <= 2.0 * p.rotation_precision && p.rotation_precision <= 1e-6,
        "{p:?}"
    );
    assert!(
        p.orthonormality_deviation <= 1e-5 && p.reach_gap_mm == 0.0 && !p.reduced,
        "{p:?}"
    );
    let best = ik.best().unwrap().joints;
    assert!(
        joint_gap(&best, &j) < 1e-3f64.to_radians(),
        "{:?}",
        best.deg()
    );

    let mut off = frame;
    off.translation.y += 1.0;
    let err = robot.inverse(&off, None).err();
    assert!(
        matches!(err, Some(FrameInvalid::Degenerate { .. })),
        "{err:?}"
    );
}

// ---------------------------------------------------------------------------------------------
// Item 7: messages
// ---------------------------------------------------------------------------------------------

fn refused(tb: &mut Teachbox, command: Command) -> Refusal {
    let c = format!("{command:?}");
    tb.handle(command)
        .err()
        .unwrap_or_else(|| panic!("{c} accepted"))
}

#[test]
fn item7_zero_step_and_tool_length_say_greater_than_zero() {
    let mut tb = Teachbox::default();
    let mut f = Failures::default();
    for value in [0.0, -0.0] {
        for command in [Command::SetStep(value), Command::SetToolLength(value)] {
            let r = refused(&mut tb, command.clone());
            let (en, de) = (r.message(Lang::En), r.message(Lang::De));
            f.check(
                en.contains("greater than 0"),
                "no “greater than 0”",
                || format!("{command:?}: {en}"),
            );
            f.check(
                de.contains("größer als 0"),
                "no “größer als 0”",
                || format!("{command:?}: {de}"),
            );
            for m in [&en, &de] {
                f.check(
                    m.chars().count() <= 120 && !m.contains("e-308") && !m.contains("00000000"),
                    "long message",
                    || format!("{command:?}: {} characters: {m}", m.chars().count()),
                );
            }
        }
    }
    f.finish(4);
}

/// The class of item 7's 361-character message: any refused setting prints a short message, not
/// its value in full (`{}` of 1e300 or −1e-310 has hundreds of digits).
#[test]
fn item7_out_of_range_settings_give_short_messages() {
    let mut tb = Teachbox::default();
    let mut f = Failures::default();
    let mut messages = 0;
    for value in [-1.0, -1e-310, -1e-300, 1e300, 5000.0, 1e-310] {
        let mut commands = vec![Command::SetOverride(value)];
        if value <= 0.0 || value > 1000.0 {
            commands.extend([Command::SetStep(value), Command::SetToolLength(value)]);
        }
        for command in commands {
            let r = refused(&mut tb, command.clone());
            for lang in [Lang::En, Lang::De] {
                let m = r.message(lang);
                messages += 1;
                f.check(m.chars().count() <= 160, "long message", || {
                    format!("{command:?}: {} characters: {m}", m.chars().count())
                });
            }
        }
    }
    f.finish(messages);
}

/// English words and identifiers that a German message must not contain.
const ENGLISH_IN_GERMAN: [&str; 12] = [
    "tool length",
    "tool",
    "length",
    "override_percent",
    "step_mm",
    "tool_mm",
    "Refused",
    "the ",
    " must ",
    "finite",
    "direction",
    "step",
];

#[test]
fn item7_german_messages_have_no_english_identifiers() {
    let mut tb = Teachbox::default();
    let mut refusals = Vec::new();
    for command in [
        Command::SetStep(0.0),
        Command::SetStep(f64::NAN),
        Command::SetStep(1000.0),
        Command::SetToolLength(0.0),
        Command::SetToolLength(-5.0),
        Command::SetToolLength(f64::INFINITY),
        Command::SetOverride(0.0),
        Command::SetOverride(150.0),
        Command::SetOverride(f64::NAN),
        Command::Jog {
            key: JogKey::Axis(Axis::X),
            sign: 0.0,
        },
        Command::Jog {
            key: JogKey::Axis(Axis::X),
            sign: f64::NAN,
        },
        Command::Jog {
            key: JogKey::Joint(7),
            sign: 1.0,
        },
        Command::HoldStart {
            key: JogKey::Joint(0),
            sign: 0.0,
        },
        Command::MoveToDeg([0.0, -40.0, 0.0, 0.0, 0.0]),
        Command::MoveToDeg([0.0, f64::NAN, 0.0, 0.0, 0.0]),
    ] {
        refusals.push((format!("{command:?}"), refused(&mut tb, command)));
    }
    // At-rest-only commands during a move.
    tb.handle(Command::MoveToDeg([40.0, 30.0, -80.0, 20.0, 90.0]))
        .unwrap();
    tb.step(0.05);
    assert!(tb.is_moving());
    for command in [Command::SetToolLength(100.0), Command::Store("p1".into())] {
        refusals.push((
            format!("{command:?} while moving"),
            refused(&mut tb, command),
        ));
    }
    for (what, r) in &refusals {
        let de = r.message(Lang::De);
        for word in ENGLISH_IN_GERMAN {
            assert!(
                !de.contains(word),
                "{what}: German message contains “{word}”: {de}"
            );
        }
        for lang in [Lang::En, Lang::De] {
            let m = r.message(lang);
            assert!(
                !m.contains('_'),
                "{what}: an identifier in the message: {m}"
            );
        }
    }
}

#[test]
fn item7_a_zero_jog_direction_is_not_called_not_finite() {
    for command in [
        Command::Jog {
            key: JogKey::Axis(Axis::Y),
            sign: 0.0,
        },
        Command::Jog {
            key: JogKey::Joint(2),
            sign: -0.0,
        },
        Command::HoldStart {
            key: JogKey::Axis(Axis::Z),
            sign: 0.0,
        },
    ] {
        let mut tb = Teachbox::default();
        let r = refused(&mut tb, command.clone());
        let (en, de) = (r.message(Lang::En), r.message(Lang::De));
        assert!(
            en.contains("+ or −") && !en.contains("finite"),
            "{command:?}: {en}"
        );
        assert!(
            de.contains("+ oder −") && !de.contains("endlich"),
            "{command:?}: {de}"
        );
        assert!(!tb.is_moving());
    }
}

#[test]
fn item7_an_emergency_stop_during_a_hold_marks_the_move_stopped() {
    for key in [JogKey::Axis(Axis::Y), JogKey::Joint(0)] {
        let mut tb = Teachbox::default();
        tb.handle(Command::HoldStart { key, sign: 1.0 }).unwrap();
        for _ in 0..30 {
            tb.step(1.0 / 60.0);
        }
        assert!(tb.snapshot().holding, "{key:?}");
        let joints = tb.joints();
        tb.handle(Command::EmergencyStop).unwrap();
        let snap = tb.snapshot();
        assert!(!snap.moving && !snap.holding, "{key:?}");
        let plan = snap.ui_state().plan.expect("the hold is the last move");
        assert!(plan.stopped && plan.finished, "{key:?}: {plan:?}");
        assert!(
            matches!(snap.status, Some(Status::Stopped { .. })),
            "{key:?}: {:?}",
            snap.status
        );
        tb.step(0.5);
        assert_eq!(tb.joints(), joints, "{key:?}: the arm moved after the stop");
    }
}

#[test]
fn item7_refusal_limits_are_the_configured_degrees() {
    let configured = [
        [-150.0, 150.0],
        [-30.0, 100.0],
        [-90.0, 0.0],
        [-90.0, 90.0],
        [-180.0, 180.0],
    ];
    let mut tb = Teachbox::default();
    for (i, [min, max]) in configured.into_iter().enumerate() {
        for value in [min - 5.0, max + 5.0] {
            let mut target = [0.0, 60.0, -60.0, -60.0, 0.0];
            target[i] = value;
            let r = refused(&mut tb, Command::MoveToDeg(target));
            let Refusal::JointOutOfLimit { limit } = r else {
                panic!("{target:?}: {r}")
            };
            assert_eq!(limit.joint, i + 1, "{limit:?}");
            assert_eq!(
                (limit.min_deg, limit.max_deg),
                (min, max),
                "J{}: {limit:?}",
                i + 1
            );
            let json = serde_json::to_string(&r).unwrap();
            assert!(
                json.contains(&format!("\"min_deg\":{min:?}"))
                    && json.contains(&format!("\"max_deg\":{max:?}")),
                "{json}"
            );
        }
    }
    // The exact figure the issue names.
    let r = refused(&mut tb, Command::MoveToDeg([0.0, -31.0, 0.0, 0.0, 0.0]));
    let Refusal::JointOutOfLimit { limit } = r else {
        panic!("{r}")
    };
    assert_eq!(limit.min_deg, -30.0);
    assert_eq!(Robot::default().limits.range_deg(1), [-30.0, 100.0]);
}

#[test]
fn item7_no_message_says_zero_excess() {
    let issue = JointOutOfLimit {
        joint: 2,
        value_deg: 100.000_000_3,
        min_deg: -30.0,
        max_deg: 100.0,
    };
    let text = issue.to_string();
    assert!(
        !text.contains("0.000° above") && !text.contains("100.000°"),
        "{text}"
    );
    let ranges = [
        [-150.0, 150.0],
        [-30.0, 100.0],
        [-90.0, 0.0],
        [-90.0, 90.0],
        [-180.0, 180.0],
    ];
    for (i, [min, max]) in ranges.into_iter().enumerate() {
        for k in 0..=15 {
            for (bound, side) in [(max, 1.0), (min, -1.0)] {
                let value = bound + side * 10f64.powi(-k);
                if value == bound {
                    continue; // rounds onto the bound: in range
                }
                let limit = JointOutOfLimit {
                    joint: i + 1,
                    value_deg: value,
                    min_deg: min,
                    max_deg: max,
                };
                let refusals = [
                    Refusal::JointOutOfLimit { limit },
                    Refusal::StartOutOfLimit { limit },
                    Refusal::OtherWaistBranchOnly {
                        limit,
                        other_waist_deg: 30.0,
                    },
                ];
                for r in &refusals {
                    for lang in [Lang::En, Lang::De] {
                        let m = r.message(lang);
                        for zero in [
                            "0.000° above",
                            "0.000° below",
                            "0.000° über",
                            "0.000° unter",
                            "0,000° über",
                            "0,000° unter",
                        ] {
                            assert!(!m.contains(zero), "{value}: {m}");
                        }
                    }
                }
                let shown: f64 = limit.value_text().parse().unwrap();
                assert!(
                    if side > 0.0 { shown > max } else { shown < min },
                    "{value} shown as {}",
                    limit.value_text()
                );
            }
        }
    }
    // Through the pendant: beyond by a hair is refused and says by how much; within the slack is in range.
    let mut tb = Teachbox::default();
    let r = refused(
        &mut tb,
        Command::MoveToDeg([0.0, 100.000_000_3, -60.0, -60.0, 0.0]),
    );
    for lang in [Lang::En, Lang::De] {
        let m = r.message(lang);
        assert!(
            !m.contains("0.000° ")
                && !m.contains("100.000°")
                && !m.contains("0,000° ")
                && !m.contains("100,000°"),
            "{m}"
        );
    }
    tb.handle(Command::MoveToDeg([0.0, 100.0 + 1e-10, -60.0, -60.0, 0.0]))
        .expect("within the limit slack");
}

/// Review finding: a tool turned about the base z axis away from the arm plane (a⁰ at an angle to
/// p⁰, up to 90° with a horizontal tool) is a frame clearly off. It must be FRAMEINVALID, never
/// solved as if the tool were vertical.
#[test]
fn frames_turned_out_of_the_arm_plane_are_invalid_not_solved_wrongly() {
    let robot = Robot::default();
    // The reviewer's frame: a = (0, 0.968, −0.25) ⟂ p⁰ = (300, 0).
    let rows = [
        [-1.0, 0.0, 0.0, 300.0],
        [0.0, 0.25, 0.968245836552, 0.0],
        [0.0, 0.968245836552, -0.25, 60.0],
    ];
    let result = robot.inverse(&affine_from_rows(&rows), None);
    assert!(
        matches!(result, Err(FrameInvalid::Degenerate { .. })),
        "{result:?}"
    );
    // The whole class: an FK pose turned about z by 0.01°…179.99° at the TCP (p kept).
    let mut s = Sampler::new(0x0FF_91A7E);
    let mut f = Failures::default();
    for _ in 0..N / 5 {
        let start = s.joints_on_bounds(&robot.limits);
        let pose = robot.forward(&start);
        let (p0, a0) = (
            pose.translation.truncate().length(),
            pose.matrix3.z_axis.truncate().length(),
        );
        if p0 < 1.0 || a0 < 1e-3 {
            continue; // a frame with p⁰ or a⁰ ≈ 0 stays valid when turned about z
        }
        let turn = s.range(0.01, 179.99).to_radians() * if s.below(2) == 0 { 1.0 } else { -1.0 };
        let frame = DAffine3 {
            matrix3: DMat3::from_rotation_z(turn) * pose.matrix3,
            translation: pose.translation,
        };
        let at = start.deg();
        match robot.inverse(&frame, None) {
            Err(_) => {}
            Ok(ik) => {
                let wrong = ik.solutions.iter().filter(|x| x.within_limits()).find(|x| {
                    let g = robot.forward(&x.joints);
                    vec_gap(g.matrix3.z_axis, frame.matrix3.z_axis) > 1e-6
                });
                f.check(
                    wrong.is_none(),
                    "turned frame solved with a wrong approach",
                    || {
                        format!(
                            "fk({at:?}°) turned by {:.3}°: {}",
                            turn.to_degrees(),
                            ik_text(&ik)
                        )
                    },
                );
            }
        }
    }
    f.finish(N / 5);
}

/// Review finding: a 7-digit frame of a pose with the TCP near the base origin and J4 on its bound
/// was refused — the TCP's precision must not fall below the arm's scale.
#[test]
fn seven_digit_frames_near_the_base_origin_on_a_bound_are_solved() {
    let robot = Robot::default();
    let pose = robot.forward(&deg([33.0, -20.0, -67.0, -90.0, 40.0]));
    assert!(pose.translation.length() < 10.0, "{}", pose.translation);
    let ik = robot
        .inverse(&map_frame(&pose, to_7_digits), None)
        .expect("accepted");
    assert_ne!(ik.kind, IkKind::None, "{}", ik_text(&ik));
    // The class: on-bound poses with |p| < 50 mm, rounded to 7 digits and to f32.
    let mut s = Sampler::new(0xBA5E_0817);
    let (mut f, mut seen) = (Failures::default(), 0);
    for _ in 0..N * 2 {
        let start = s.joints_on_bounds(&robot.limits);
        let pose = robot.forward(&start);
        if pose.translation.length() >= 50.0 {
            continue;
        }
        seen += 1;
        for (how, round) in [("7-digit", to_7_digits as fn(f64) -> f64), ("f32", to_f32)] {
            let at = start.deg();
            match robot.inverse(&map_frame(&pose, round), None) {
                Ok(ik) => f.check(ik.kind != IkKind::None, "kind none near the origin", || {
                    format!("{how} frame of θ = {at:?}°: {}", ik_text(&ik))
                }),
                Err(e) => f.check(false, "rejected near the origin", || {
                    format!("{how} frame of θ = {at:?}°: {e}")
                }),
            };
        }
    }
    assert!(seen > 0, "the sampler reaches the base origin");
    f.finish(seen);
}
