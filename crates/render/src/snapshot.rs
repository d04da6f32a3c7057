//! Snapshot → scene: what the renderer draws for one core [`Snapshot`]. Pure and native-testable
//! (the web adapter calls it once per frame; the golden images are drawn from real snapshots).

use crate::{CorrectionOverlay, SceneInput};
use rm501_teachbox::teachbox::Snapshot;

/// The Δ overlay of a snapshot: shown while the last move was an XYZ jog (single step or hold),
/// the core's rule ([`Snapshot::correction_is_current`]).
pub fn correction_overlay(snapshot: &Snapshot) -> Option<CorrectionOverlay> {
    let correction = snapshot
        .correction
        .as_ref()
        .filter(|_| snapshot.correction_is_current())?;
    Some(CorrectionOverlay {
        p0_new_mm: correction.p0_new_mm,
        a0_uncorrected: correction.a0_uncorrected,
        a0_corrected: correction.a0_corrected,
        delta_rad: correction.delta_rad,
    })
}

/// Everything the renderer draws for one snapshot: the pose, the ghost at the running move's
/// target, the Δ overlay of an XYZ jog, the planned TCP path and its straight start → end line,
/// and the gripper's opening ([`gripper_opening`]).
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
    SceneInput {
        geometry: snapshot.robot.geometry,
        joints: snapshot.joints,
        ghost_joints: snapshot.ghost(),
        correction: correction_overlay(snapshot),
        comparison_joints: None,
        comparison_correction: None,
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
