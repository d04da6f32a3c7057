//! Criterion benchmarks of the kinematics core, side by side with the `k` crate.
//!
//! Measured: closed-form FK, closed-form IK, one whole XYZ jog step (`plan_xyz_jog` +
//! `JointMove::plan`), and the IK of the same jog targets by ours and by `k::JacobianIkSolver` on
//! the same RM-501 chain. Before the timings a setup phase prints how often `k` fails on a set of
//! jogs (random in-limit starts × the six axis directions × 10 mm) and a rough ns-per-solve ratio.
//!
//! Run: `cargo xtask bench` (= `cargo bench -p rm501-bench --bench kinematics`) (criterion's own filters work: `-- ik_jog_target`).
//!
//! The `k` chain mirrors `kinematics::link_frames`: J1 about z; J2…J4 about −y (the "positive up"
//! pitch Ry(−θ)), 250 mm up, then 220 mm and 160 mm along x; J5 at the TCP, d5 = 215 mm along x,
//! with the tool axes (n = z, o = −y, a = x of the wrist) as its origin rotation, turning about
//! its own z = the approach axis a. So k's joint positions are exactly our θ in radians.
//!
//! A 5-axis arm cannot meet 6 pose constraints (k refuses: `PreconditionError`), so one is dropped:
//! the rotation about world z. That is the lost degree of freedom of this arm: a⁰ ∥ p⁰ ties the
//! tool's heading about the waist axis to the TCP's position, so once p is met the z-rotation
//! follows (for a target that satisfies the 5-axis condition, as the Δ-corrected target does). The
//! other two choices are singular in common poses: without rotation x, the roll θ5 only shows in
//! ω_x when the tool is horizontal along x (θ = 0), so the 5×5 Jacobian loses rank there. Dropping
//! rotation z is singular only with a vertical tool (then θ1 and θ5 both turn about z).

use criterion::{Criterion, criterion_group, criterion_main};
use glam::DAffine3;
use k::nalgebra as na;
use k::prelude::*;
use rm501_teachbox::correction::{Axis, plan_xyz_jog};
use rm501_teachbox::kinematics::{Geometry, JointLimits, Joints, Robot, forward, inverse};
use rm501_teachbox::motion::{JointMove, MotionLimits};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Random in-limit starts of the failure count.
const START_COUNT: usize = 200;
/// The jog step (mm) of the failure count.
const STEP_MM: f64 = 10.0;
/// k's convergence tolerance on the position, mm (our closed form is exact to ~1e-12 mm).
const K_POSITION_TOL_MM: f64 = 1e-3;
/// k's convergence tolerance on the (two constrained) rotation components, radians.
const K_ANGLE_TOL_RAD: f64 = 1e-5;
/// The seed of k's "from scratch" IK: a mid-range pose.
const COLD_SEED_DEG: [f64; 5] = [0.0, 45.0, -45.0, 0.0, 0.0];
/// A k solution that converged counts as wrong when a joint differs from ours by more than this.
const SAME_SOLUTION_TOL_RAD: f64 = 1e-3;
/// A k solution that converged counts as wrong when the full orientation (all three rotation
/// components, including the dropped one) misses by more than this (radians).
const FULL_ORIENTATION_TOL_RAD: f64 = 1e-3;

/// A tiny deterministic generator (xorshift64*): the bench needs no `rand`.
struct XorShift(u64);

impl XorShift {
    fn next_unit(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let bits = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        bits as f64 / (1u64 << 53) as f64
    }
}

fn random_start(rng: &mut XorShift, limits: &JointLimits) -> Joints {
    let rad = std::array::from_fn(|i| {
        limits.min_rad[i] + (limits.max_rad[i] - limits.min_rad[i]) * rng.next_unit()
    });
    Joints::from_rad(rad).unwrap_or(Joints::ZERO)
}

/// The RM-501 as a `k` serial chain (see the module header), with our joint limits.
fn k_chain(geometry: &Geometry, limits: &JointLimits) -> k::SerialChain<f64> {
    let minus_y = na::Unit::new_normalize(na::Vector3::new(0.0, -1.0, 0.0));
    let range = |i: usize| Some(k::joint::Range::new(limits.min_rad[i], limits.max_rad[i]));
    let revolute =
        |name: &str, i: usize, axis: na::Unit<na::Vector3<f64>>, origin: na::Isometry3<f64>| {
            k::NodeBuilder::new()
                .name(name)
                .joint_type(k::JointType::Rotational { axis })
                .limits(range(i))
                .origin(origin)
                .into_node()
        };
    let shift = |x: f64, z: f64| na::Isometry3::translation(x, 0.0, z);
    // The tool axes in the wrist frame: columns n = z, o = −y, a = x.
    let wrist_from_tool = na::Rotation3::from_matrix_unchecked(na::Matrix3::new(
        0.0, 0.0, 1.0, //
        0.0, -1.0, 0.0, //
        1.0, 0.0, 0.0,
    ));
    let tool_origin = na::Isometry3::from_parts(
        na::Translation3::new(geometry.tool_mm, 0.0, 0.0),
        na::UnitQuaternion::from_rotation_matrix(&wrist_from_tool),
    );
    let waist = revolute("waist", 0, na::Vector3::z_axis(), na::Isometry3::identity());
    let shoulder = revolute(
        "shoulder",
        1,
        minus_y,
        shift(0.0, geometry.base_to_shoulder_mm),
    );
    let elbow = revolute("elbow", 2, minus_y, shift(geometry.upper_arm_mm, 0.0));
    let pitch = revolute("wrist_pitch", 3, minus_y, shift(geometry.forearm_mm, 0.0));
    let roll = revolute("wrist_roll", 4, na::Vector3::z_axis(), tool_origin);
    k::connect![waist => shoulder => elbow => pitch => roll];
    k::SerialChain::new_unchecked(k::Chain::from_root(waist))
}

fn isometry(pose: &DAffine3) -> na::Isometry3<f64> {
    let m = pose.matrix3;
    let (n, o, a, p) = (m.x_axis, m.y_axis, m.z_axis, pose.translation);
    let rotation = na::Rotation3::from_matrix_unchecked(na::Matrix3::new(
        n.x, o.x, a.x, //
        n.y, o.y, a.y, //
        n.z, o.z, a.z,
    ));
    na::Isometry3::from_parts(
        na::Translation3::new(p.x, p.y, p.z),
        na::UnitQuaternion::from_rotation_matrix(&rotation),
    )
}

/// Only the rotation about world z dropped (see the module header).
fn k_constraints() -> k::Constraints {
    k::Constraints {
        rotation_z: false,
        ..Default::default()
    }
}

/// k's solver with tolerances suited to millimetres and full Newton steps.
fn k_solver_tuned() -> k::JacobianIkSolver<f64> {
    k::JacobianIkSolver::new(K_POSITION_TOL_MM, K_ANGLE_TOL_RAD, 1.0, 50)
}

/// k's defaults (0.001 distance, 0.005 rad, multiplier 0.5, 10 tries), made for metres.
fn k_solver_default() -> k::JacobianIkSolver<f64> {
    k::JacobianIkSolver::default()
}

/// Only the tuned solver's few failures are worth listing one by one.
fn failed_examples_wanted(label: &str) -> bool {
    label.starts_with("k tuned")
}

/// One jog that our planner accepted: start, target frame, our joint target.
#[derive(Clone, Copy)]
struct JogCase {
    from: Joints,
    axis: Axis,
    step_mm: f64,
    frame_target: DAffine3,
    target: Joints,
}

/// A jog that our planner refused: start, axis, step and the refusal message.
type RefusedJog = (Joints, Axis, f64, String);

/// How one k solve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum KOutcome {
    Same,
    /// `Err` from k (not converged, singular matrix, …).
    Error,
    /// Converged, but to other joints than ours.
    OtherJoints,
    /// Converged on the five constraints, but the full orientation misses.
    WrongOrientation,
}

fn k_solve(
    chain: &k::SerialChain<f64>,
    solver: &k::JacobianIkSolver<f64>,
    constraints: &k::Constraints,
    from: &Joints,
    target: &na::Isometry3<f64>,
) -> Result<Vec<f64>, k::Error> {
    chain.set_joint_positions_clamped(&from.rad());
    solver.solve_with_constraints(chain, target, constraints)?;
    Ok(chain.joint_positions())
}

fn classify(
    chain: &k::SerialChain<f64>,
    result: Result<Vec<f64>, k::Error>,
    case: &JogCase,
) -> KOutcome {
    let Ok(q) = result else {
        return KOutcome::Error;
    };
    let reached = chain.end_transform();
    let target = isometry(&case.frame_target);
    if reached.rotation.angle_to(&target.rotation) > FULL_ORIENTATION_TOL_RAD {
        return KOutcome::WrongOrientation;
    }
    let ours = case.target.rad();
    if q.iter()
        .zip(ours.iter())
        .any(|(a, b)| (a - b).abs() > SAME_SOLUTION_TOL_RAD)
    {
        return KOutcome::OtherJoints;
    }
    KOutcome::Same
}

/// The jog set: random in-limit starts × ±x, ±y, ±z × `STEP_MM`. Returns the accepted jogs and the
/// refused ones (start, axis, step, refusal message).
fn jog_set(robot: &Robot) -> (Vec<JogCase>, Vec<RefusedJog>) {
    let mut rng = XorShift(0x5EED_0501_u64);
    let mut accepted = Vec::new();
    let mut refused = Vec::new();
    for _ in 0..START_COUNT {
        let from = random_start(&mut rng, &robot.limits);
        for axis in [Axis::X, Axis::Y, Axis::Z] {
            for step_mm in [STEP_MM, -STEP_MM] {
                match plan_xyz_jog(robot, &from, axis, step_mm) {
                    Ok(jog) => accepted.push(JogCase {
                        from,
                        axis,
                        step_mm,
                        frame_target: jog.correction.frame_target,
                        target: jog.target,
                    }),
                    Err(refusal) => refused.push((from, axis, step_mm, refusal.to_string())),
                }
            }
        }
    }
    (accepted, refused)
}

/// Checks the k chain against our FK, prints the failure counts and a rough time ratio.
fn report_failures(robot: &Robot, cases: &[JogCase], refused: &[RefusedJog]) {
    let chain = k_chain(&robot.geometry, &robot.limits);
    let mut rng = XorShift(7);
    let mut worst_mm = 0.0_f64;
    for _ in 0..100 {
        let j = random_start(&mut rng, &robot.limits);
        chain.set_joint_positions_clamped(&j.rad());
        let theirs = chain.end_transform();
        let ours = isometry(&forward(&robot.geometry, &j));
        worst_mm = worst_mm.max((theirs.translation.vector - ours.translation.vector).norm());
        worst_mm = worst_mm.max(theirs.rotation.angle_to(&ours.rotation) * 1000.0);
    }
    println!(
        "k chain vs our FK over 100 random poses: worst difference {worst_mm:.3e} (mm, or mrad×1000)"
    );
    assert!(worst_mm < 1e-6, "the k chain does not match our kinematics");

    let total = cases.len() + refused.len();
    println!(
        "jog set: {START_COUNT} random in-limit starts × 6 directions × {STEP_MM} mm = {total} jogs; \
         ours planned {}, refused {} (unreachable or blocked by a limit — real refusals)",
        cases.len(),
        refused.len()
    );
    let mut refusal_kinds = std::collections::BTreeMap::<String, usize>::new();
    for (_, _, _, message) in refused {
        let kind = if message.contains("unreachable") {
            "unreachable".to_owned()
        } else if message.contains("other branch") {
            "other waist branch only".to_owned()
        } else {
            message
                .split_whitespace()
                .nth(1)
                .map_or("?".to_owned(), |j| format!("limit {j}"))
        };
        *refusal_kinds.entry(kind).or_default() += 1;
    }
    println!("  our refusals by reason: {refusal_kinds:?}");

    let constraints = k_constraints();
    for (label, solver) in [
        (
            "k tuned (1e-3 mm, 1e-5 rad, step 1.0, 50 tries)",
            k_solver_tuned(),
        ),
        (
            "k defaults (0.001, 0.005 rad, step 0.5, 10 tries)",
            k_solver_default(),
        ),
    ] {
        let mut counts = std::collections::BTreeMap::<&str, usize>::new();
        for case in cases {
            let target = isometry(&case.frame_target);
            let result = k_solve(&chain, &solver, &constraints, &case.from, &target);
            let outcome = classify(&chain, result, case);
            let key = match outcome {
                KOutcome::Same => "same as ours",
                KOutcome::Error => "error (not converged / singular)",
                KOutcome::OtherJoints => "converged to other joints",
                KOutcome::WrongOrientation => "orientation wrong",
            };
            *counts.entry(key).or_default() += 1;
        }
        if counts.len() > 1 && failed_examples_wanted(label) {
            for case in cases {
                let target = isometry(&case.frame_target);
                let result = k_solve(&chain, &solver, &constraints, &case.from, &target);
                if let Err(e) = &result {
                    let from_deg = case.from.deg().map(|x| (x * 100.0).round() / 100.0);
                    let target_deg = case.target.deg().map(|x| (x * 100.0).round() / 100.0);
                    let why = match e {
                        k::Error::NotConvergedError {
                            num_tried,
                            position_diff,
                            rotation_diff,
                        } => format!(
                            "not converged after {num_tried} tries, {:.2e} mm / {:.2e} rad left",
                            position_diff.norm(),
                            rotation_diff.norm()
                        ),
                        other => other.to_string(),
                    };
                    println!(
                        "  k failed: {:?} {:+} mm from {from_deg:?}° (ours: {target_deg:?}°): {why}",
                        case.axis, case.step_mm
                    );
                }
            }
        }
        let failed = cases.len() - counts.get("same as ours").copied().unwrap_or(0);
        println!(
            "{label}: failed {failed} of {} jogs ours planned (ours failed 0): {counts:?}",
            cases.len()
        );
    }
    // IK from scratch: k seeded with a fixed mid-range pose instead of the jog's start (our closed
    // form needs no seed).
    let seed = Joints::from_deg(COLD_SEED_DEG).unwrap_or(Joints::ZERO);
    let solver = k_solver_tuned();
    let mut cold_same = 0;
    for case in cases {
        let target = isometry(&case.frame_target);
        let result = k_solve(&chain, &solver, &constraints, &seed, &target);
        cold_same += usize::from(classify(&chain, result, case) == KOutcome::Same);
    }
    println!(
        "k tuned seeded at {COLD_SEED_DEG:?}° instead of the start: failed {} of {} (same solution as ours: {cold_same})",
        cases.len() - cold_same,
        cases.len()
    );
    // Where ours refused, a k "success" would point at a bug of ours (an in-limit solution we missed).
    let solver = k_solver_tuned();
    let mut k_found = 0;
    for (from, axis, step_mm, message) in refused {
        let frame_from = forward(&robot.geometry, from);
        let tcp = frame_from.translation + axis.unit() * *step_mm;
        let c = rm501_teachbox::correction::correct(&frame_from, tcp);
        let target = isometry(&c.frame_target);
        if let Ok(q) = k_solve(&chain, &solver, &constraints, from, &target) {
            let j = Joints::from_rad(std::array::from_fn(|i| q[i])).unwrap_or(Joints::ZERO);
            if robot.limits.check(&j).is_ok()
                && chain.end_transform().rotation.angle_to(&target.rotation)
                    < FULL_ORIENTATION_TOL_RAD
            {
                k_found += 1;
                let deg = |v: [f64; 5]| v.map(|x| (x.to_degrees() * 1e4).round() / 1e4);
                let miss_mm =
                    (chain.end_transform().translation.vector - target.translation.vector).norm();
                println!(
                    "  k claims {:?} (TCP {miss_mm:.1e} mm off, within its {K_POSITION_TOL_MM} mm tolerance) for the jog {:?} {step_mm:+} mm from {:?} that ours refused: {message}",
                    deg(j.rad()),
                    axis,
                    deg(from.rad())
                );
            }
        }
    }
    println!(
        "of our {} refusals, k (tuned) found an in-limit solution for {k_found}",
        refused.len()
    );

    // A rough ratio outside criterion (criterion's numbers below are the ones to quote).
    let rounds = 20;
    let t0 = Instant::now();
    for _ in 0..rounds {
        for case in cases {
            black_box(
                inverse(
                    &robot.geometry,
                    &robot.limits,
                    black_box(&case.frame_target),
                    Some(&case.from),
                )
                .ok(),
            );
        }
    }
    let ours_ns = t0.elapsed().as_nanos() as f64 / (rounds * cases.len()) as f64;
    let targets: Vec<na::Isometry3<f64>> =
        cases.iter().map(|c| isometry(&c.frame_target)).collect();
    let t0 = Instant::now();
    for _ in 0..rounds {
        for (case, target) in cases.iter().zip(&targets) {
            black_box(k_solve(&chain, &solver, &constraints, &case.from, target).ok());
        }
    }
    let k_ns = t0.elapsed().as_nanos() as f64 / (rounds * cases.len()) as f64;
    println!(
        "rough IK of the jog targets: ours {ours_ns:.0} ns, k tuned {k_ns:.0} ns, ratio {:.0}×",
        k_ns / ours_ns
    );
}

fn benches(c: &mut Criterion) {
    let robot = Robot::default();
    let (cases, refused) = jog_set(&robot);
    report_failures(&robot, &cases, &refused);
    let n = cases.len().max(1);
    let poses: Vec<DAffine3> = cases
        .iter()
        .map(|c| forward(&robot.geometry, &c.from))
        .collect();

    c.bench_function("fk", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % n;
            forward(&robot.geometry, black_box(&cases[i].from))
        })
    });
    c.bench_function("ik", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % n;
            inverse(
                &robot.geometry,
                &robot.limits,
                black_box(&poses[i]),
                Some(&cases[i].from),
            )
        })
    });
    c.bench_function("jog_step", |b| {
        let motion = MotionLimits::default();
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % n;
            let case = &cases[i];
            let jog = plan_xyz_jog(&robot, black_box(&case.from), case.axis, case.step_mm);
            jog.map(|j| JointMove::plan(&case.from, &j.target, &motion).duration_secs())
        })
    });

    let mut group = c.benchmark_group("ik_jog_target");
    group.bench_function("ours", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % n;
            let case = &cases[i];
            inverse(
                &robot.geometry,
                &robot.limits,
                black_box(&case.frame_target),
                Some(&case.from),
            )
        })
    });
    let chain = k_chain(&robot.geometry, &robot.limits);
    let targets: Vec<na::Isometry3<f64>> =
        cases.iter().map(|c| isometry(&c.frame_target)).collect();
    let constraints = k_constraints();
    for (name, solver) in [
        ("k_tuned", k_solver_tuned()),
        ("k_default", k_solver_default()),
    ] {
        group.bench_function(name, |b| {
            let mut i = 0;
            b.iter(|| {
                i = (i + 1) % n;
                k_solve(
                    &chain,
                    &solver,
                    &constraints,
                    &cases[i].from,
                    black_box(&targets[i]),
                )
                .is_ok()
            })
        });
    }
    let seed = Joints::from_deg(COLD_SEED_DEG).unwrap_or(Joints::ZERO);
    let solver = k_solver_tuned();
    group.bench_function("k_tuned_from_seed", |b| {
        let mut i = 0;
        b.iter(|| {
            i = (i + 1) % n;
            k_solve(&chain, &solver, &constraints, &seed, black_box(&targets[i])).is_ok()
        })
    });
    group.finish();
}

criterion_group! {
    name = kinematics;
    config = Criterion::default().warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    targets = benches
}
criterion_main!(kinematics);
