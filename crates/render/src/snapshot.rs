//! Snapshot → scene: what the renderer draws for one core [`Snapshot`]. Pure and native-testable
//! (the web adapter calls it once per frame; the golden images are drawn from real snapshots).

use crate::{CorrectionOverlay, SceneInput};
use rm501_teachbox::correction::Correction;
use rm501_teachbox::kinematics::Joints;
use rm501_teachbox::teachbox::Snapshot;

/// Two Δ corrections this close (radians, and per unit of a⁰) draw as one.
const SAME_CORRECTION: f64 = 1e-9;

/// The Δ overlay of a snapshot: shown while the last move was an XYZ jog (single step or hold),
/// the core's rule ([`Snapshot::correction_is_current`]).
pub fn correction_overlay(snapshot: &Snapshot) -> Option<CorrectionOverlay> {
    let correction = snapshot
        .correction
        .as_ref()
        .filter(|_| snapshot.correction_is_current())?;
    Some(CorrectionOverlay {
        refused: snapshot.correction_refusal.is_some(),
        ..overlay_of(correction)
    })
}

fn overlay_of(correction: &Correction) -> CorrectionOverlay {
    CorrectionOverlay {
        p0_new_mm: correction.p0_new_mm,
        a0_uncorrected: correction.a0_uncorrected,
        a0_corrected: correction.a0_corrected,
        delta_rad: correction.delta_rad,
        refused: false,
    }
}

/// The comparison arm of a snapshot (`Snapshot::comparison`: the same XYZ step jogs under the
/// other Δ policy) as the scene draws it: its joints while it stands apart from the main arm —
/// not while it follows it, nor where its pose equals the main arm's (within
/// [`crate::COMPARISON_SAME_JOINT_RAD`]) — and its last correction where that differs from the
/// main arm's Δ overlay (in the normal case literal and corrected Δ agree, and the main
/// construction says it all). A refused comparison jog leaves the arm where it was, with the
/// would-be correction.
pub fn comparison(snapshot: &Snapshot) -> (Option<Joints>, Option<CorrectionOverlay>) {
    let Some(view) = snapshot.comparison.as_ref().filter(|view| !view.following) else {
        return (None, None);
    };
    let apart = SceneInput {
        comparison_joints: Some(view.joints),
        ..SceneInput::new(snapshot.robot.geometry, snapshot.joints)
    }
    .comparison_arm()
    .is_some();
    let main = correction_overlay(snapshot);
    let correction = view
        .correction
        .as_ref()
        .map(|correction| CorrectionOverlay {
            refused: view.refusal.is_some(),
            ..overlay_of(correction)
        })
        .filter(|other| {
            main.is_none_or(|main| {
                (main.delta_rad - other.delta_rad).abs() > SAME_CORRECTION
                    || main.a0_uncorrected.distance(other.a0_uncorrected) > SAME_CORRECTION
                    || main.p0_new_mm.distance(other.p0_new_mm) > SAME_CORRECTION
            })
        });
    (apart.then_some(view.joints), correction)
}

/// Everything the renderer draws for one snapshot: the pose, the ghost at the running move's
/// target, the Δ overlay of an XYZ jog, the comparison arm and its correction ([`comparison`]),
/// the planned TCP path and its straight start → end line, and the gripper's opening
/// ([`gripper_opening`]).
pub fn scene_input(snapshot: &Snapshot) -> SceneInput {
    let tcp_path_mm = snapshot
        .motion
        .as_ref()
        .map(|m| m.planned.tcp_path_mm.clone())
        .unwrap_or_default();
    let straight_line_mm = match (tcp_path_mm.first(), tcp_path_mm.last()) {
        (Some(&first), Some(&last)) if tcp_path_mm.len() >= 2 => Some((first, last)),
        _ => None,
    };
    let (comparison_joints, comparison_correction) = comparison(snapshot);
    SceneInput {
        geometry: snapshot.robot.geometry,
        joints: snapshot.joints,
        ghost_joints: snapshot.ghost(),
        correction: correction_overlay(snapshot),
        comparison_joints,
        comparison_correction,
        tcp_path_mm,
        straight_line_mm,
        gripper_opening: gripper_opening(snapshot),
    }
}

/// The snapshot's animated `gripper_opening` (1 open … 0 closed) as the scene draws it: clamped
/// to 0…1, NaN as open (what the gripper is told, `Snapshot::gripper`, is the core's; the
/// picture follows the animation).
pub fn gripper_opening(snapshot: &Snapshot) -> f32 {
    let opening = snapshot.gripper_opening;
    if opening.is_nan() {
        1.0
    } else {
        opening.clamp(0.0, 1.0) as f32
    }
}
