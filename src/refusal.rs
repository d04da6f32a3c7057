//! Why a command was refused, with the message in English and German.
//!
//! Every refusal leaves the robot exactly where it was. The message says which joint, which
//! limit and by how much, or why; the UI shows it once in its status line.

use crate::kinematics::{reach_gap_mm, small_mm_text, FrameInvalid, JointOutOfLimit, NoSolution};
use serde::Serialize;
use std::fmt;

/// The UI language (*Sprache*).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Lang {
    #[default]
    En,
    De,
}

/// A refused command.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Refusal {
    /// The target violates a joint range.
    JointOutOfLimit { limit: JointOutOfLimit },
    /// The start of a jog is already outside a joint range.
    StartOutOfLimit { limit: JointOutOfLimit },
    /// The wrist point is out of the arm's reach.
    Unreachable { wrist_distance_mm: f64, min_reach_mm: f64, max_reach_mm: f64 },
    /// The target frame is not a pose of a 5-axis arm (*FRAMEINVALID*).
    InvalidFrame { reason: FrameInvalid },
    /// The same-branch solution of an XYZ jog violates `limit`; the only in-limit solution turns the
    /// waist to `other_waist_deg`, 180° round: refused rather than swinging the arm.
    OtherWaistBranchOnly { limit: JointOutOfLimit, other_waist_deg: f64 },
    /// A number given was NaN or infinite.
    NotFinite { what: String },
    /// A setting outside its allowed range.
    OutOfRange { what: String, value: f64, min: f64, max: f64 },
    /// No stored position has that name.
    UnknownPosition { name: String },
    /// A position name that cannot be stored.
    InvalidName { name: String },
    /// The command needs the robot at rest.
    Busy { what: String },
}

impl From<NoSolution> for Refusal {
    fn from(reason: NoSolution) -> Self {
        match reason {
            NoSolution::Unreachable { wrist_distance_mm, min_reach_mm, max_reach_mm } => {
                Self::Unreachable { wrist_distance_mm, min_reach_mm, max_reach_mm }
            }
            NoSolution::JointOutOfLimit(limit) => Self::JointOutOfLimit { limit },
        }
    }
}

impl From<FrameInvalid> for Refusal {
    fn from(reason: FrameInvalid) -> Self {
        Self::InvalidFrame { reason }
    }
}

fn limit_text(limit: &JointOutOfLimit, lang: Lang) -> String {
    let above = limit.value_deg > limit.max_deg;
    let bound = if above { limit.max_deg } else { limit.min_deg };
    match (lang, above) {
        (Lang::En, _) => limit.to_string(),
        (Lang::De, true) => format!(
            "J{} käme auf {:.3}°, {:.3}° über dem Maximum {:.1}° (Bereich {:.1}° … {:.1}°)",
            limit.joint, limit.value_deg, limit.excess_deg(), bound, limit.min_deg, limit.max_deg
        ),
        (Lang::De, false) => format!(
            "J{} käme auf {:.3}°, {:.3}° unter dem Minimum {:.1}° (Bereich {:.1}° … {:.1}°)",
            limit.joint, limit.value_deg, limit.excess_deg(), bound, limit.min_deg, limit.max_deg
        ),
    }
}

fn frame_text(reason: &FrameInvalid, lang: Lang) -> String {
    match (lang, reason) {
        (Lang::En, r) => r.to_string(),
        (Lang::De, FrameInvalid::NotFinite) => "ungültige Stellung: ein Element ist NaN oder unendlich".into(),
        (Lang::De, FrameInvalid::NotOrthonormal { deviation }) => format!(
            "ungültige Stellung: n, o, a sind keine orthonormale Rechtsbasis (Abweichung {deviation:.3e})"
        ),
        (Lang::De, FrameInvalid::Degenerate { residual_mm }) => format!(
            "für 5 Achsen ungültige Stellung: a⁰ und p⁰ sind nicht parallel, S(2,3)·S(1,4) − S(1,3)·S(2,4) = {residual_mm:.6} mm"
        ),
    }
}

impl Refusal {
    /// The message in the given language; the robot did not move.
    pub fn message(&self, lang: Lang) -> String {
        let de = lang == Lang::De;
        match self {
            Self::JointOutOfLimit { limit } => {
                if de {
                    format!("Abgelehnt: {}", limit_text(limit, lang))
                } else {
                    format!("Refused: {}", limit_text(limit, lang))
                }
            }
            Self::StartOutOfLimit { limit } => {
                if de {
                    format!("Abgelehnt: die Startstellung liegt außerhalb des Bereichs: {}", limit_text(limit, lang))
                } else {
                    format!("Refused: the start lies outside the joint ranges: {}", limit_text(limit, lang))
                }
            }
            Self::Unreachable { wrist_distance_mm, min_reach_mm, max_reach_mm } => {
                let (gap_mm, side) = reach_gap_mm(*wrist_distance_mm, *min_reach_mm, *max_reach_mm);
                let gap = small_mm_text(gap_mm);
                if de {
                    let side = if side > 0 { "über der Reichweite" } else { "innerhalb der Mindestreichweite" };
                    format!(
                        "Abgelehnt: nicht erreichbar — der Handpunkt wäre {wrist_distance_mm:.4} mm von der Schulter entfernt, {gap} mm {side} (der Arm reicht {min_reach_mm:.1} … {max_reach_mm:.1} mm)"
                    )
                } else {
                    let side = if side > 0 { "beyond the arm's reach" } else { "inside its minimum reach" };
                    format!(
                        "Refused: unreachable — the wrist point would be {wrist_distance_mm:.4} mm from the shoulder, {gap} mm {side} (the arm reaches {min_reach_mm:.1} … {max_reach_mm:.1} mm)"
                    )
                }
            }
            Self::InvalidFrame { reason } => {
                if de {
                    format!("Abgelehnt: {}", frame_text(reason, lang))
                } else {
                    format!("Refused: {}", frame_text(reason, lang))
                }
            }
            Self::OtherWaistBranchOnly { limit, other_waist_deg } => {
                if de {
                    format!(
                        "Abgelehnt: auf dem aktuellen Ast gilt: {}; die einzige Lösung im Bereich läge auf dem anderen Ast (θ1 = {other_waist_deg:.1}°, 180° herum)",
                        limit_text(limit, lang)
                    )
                } else {
                    format!(
                        "Refused: on the current waist branch {}; the only in-range solution is on the other branch (θ1 = {other_waist_deg:.1}°, 180° round)",
                        limit_text(limit, lang)
                    )
                }
            }
            Self::NotFinite { what } => {
                if de {
                    format!("Abgelehnt: {what} ist keine endliche Zahl")
                } else {
                    format!("Refused: {what} is not a finite number")
                }
            }
            Self::OutOfRange { what, value, min, max } => {
                if de {
                    format!("Abgelehnt: {what} = {value} liegt außerhalb von {min} … {max}")
                } else {
                    format!("Refused: {what} = {value} is outside {min} … {max}")
                }
            }
            Self::UnknownPosition { name } => {
                if de {
                    format!("Abgelehnt: keine gespeicherte Position „{name}“")
                } else {
                    format!("Refused: no stored position named “{name}”")
                }
            }
            Self::InvalidName { name } => {
                if de {
                    format!("Abgelehnt: „{name}“ ist kein gültiger Name (1–32 Zeichen, nicht nur Leerzeichen)")
                } else {
                    format!("Refused: “{name}” is not a valid name (1–32 characters, not only spaces)")
                }
            }
            Self::Busy { what } => {
                if de {
                    format!("Abgelehnt: {what} nur im Stillstand")
                } else {
                    format!("Refused: {what} only while the robot is at rest")
                }
            }
        }
    }
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message(Lang::En))
    }
}

impl std::error::Error for Refusal {}
