//! Why a command was refused, with the message in English and German.
//!
//! Every refusal leaves the robot exactly where it was. The message says which joint, which
//! limit and by how much, or why; the UI shows it once in its status line. Quantities are typed
//! ([`Quantity`]) so that each language names them in its own words.

use crate::document::DocumentErrors;
use crate::kinematics::{
    FrameInvalid, JointOutOfLimit, NoSolution, deg_text, reach_gap_mm, sci_text, small_mm_text,
};
use crate::program::LineError;
use crate::teachbox::MAX_NAME_CHARS;
use crate::teachbox::Status;
use serde::Serialize;
use std::fmt;

named_enum! {
    /// The UI language (*Sprache*).
    #[derive(Default)]
    pub enum Lang {
        De = "de",
        #[default]
        En = "en",
    }
}

/// A quantity a refusal is about, named in each language.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// The jog step (mm in XYZ mode, degrees in joint mode).
    Step,
    /// The speed override, percent.
    Override,
    /// The tool length d5, mm.
    ToolLength,
    /// The sign of a jog.
    JogDirection,
    /// A joint angle, 1-based joint number.
    Joint(usize),
    /// A joint number.
    JointNumber,
    /// The number of stored positions.
    StoredPositions,
    /// One of the Movemaster coordinates x, y, z, p, r (0-based: 0 = x … 4 = r).
    PoseCoordinate(usize),
    /// A position number (1…629).
    PositionNumber,
    /// The speed level of `SP` (0…9).
    SpeedLevel,
    /// The table clearance, mm.
    TableClearance,
    /// The slow-motion time scale of the page.
    TimeScale,
    /// A camera move or the canvas size given to the 3D view (pixels, a zoom factor).
    ViewInput,
}

impl Quantity {
    /// The quantity's name in a language, as used inside a sentence.
    pub fn name(self, lang: Lang) -> String {
        match (self, lang) {
            (Self::Step, Lang::En) => "the step".into(),
            (Self::Step, Lang::De) => "die Schrittweite".into(),
            (Self::Override, Lang::En) => "the speed override (%)".into(),
            (Self::Override, Lang::De) => "der Geschwindigkeits-Override (%)".into(),
            (Self::ToolLength, Lang::En) => "the tool length (mm)".into(),
            (Self::ToolLength, Lang::De) => "die Werkzeuglänge (mm)".into(),
            (Self::JogDirection, Lang::En) => "the jog direction".into(),
            (Self::JogDirection, Lang::De) => "die Tipprichtung".into(),
            (Self::Joint(n), _) => format!("J{n}"),
            (Self::JointNumber, Lang::En) => "the joint number".into(),
            (Self::JointNumber, Lang::De) => "die Achsnummer".into(),
            (Self::StoredPositions, Lang::En) => "the number of stored positions".into(),
            (Self::StoredPositions, Lang::De) => "die Anzahl gespeicherter Positionen".into(),
            (Self::PoseCoordinate(i), _) => match i {
                0 => "x (mm)".into(),
                1 => "y (mm)".into(),
                2 => "z (mm)".into(),
                3 => "p (°)".into(),
                _ => "r (°)".into(),
            },
            (Self::PositionNumber, Lang::En) => "the position number".into(),
            (Self::PositionNumber, Lang::De) => "die Positionsnummer".into(),
            (Self::SpeedLevel, Lang::En) => "the speed level (SP)".into(),
            (Self::SpeedLevel, Lang::De) => "die Geschwindigkeitsstufe (SP)".into(),
            (Self::TableClearance, Lang::En) => "the table clearance (mm)".into(),
            (Self::TableClearance, Lang::De) => "der Tischabstand (mm)".into(),
            (Self::TimeScale, Lang::En) => "the slow-motion factor".into(),
            (Self::TimeScale, Lang::De) => "der Zeitlupenfaktor".into(),
            (Self::ViewInput, Lang::En) => "the 3D view's input (pixels or zoom factor)".into(),
            (Self::ViewInput, Lang::De) => {
                "die Eingabe der 3D-Ansicht (Pixel oder Zoomfaktor)".into()
            }
        }
    }
}

/// What can only be done at rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum AtRestOnly {
    /// Changing the tool length (the kinematics of the running move would change under it).
    SetToolLength,
    /// Storing the current position (during a move it is an intermediate pose).
    Store,
    /// Loading a document (tool, positions and program change at once).
    LoadDocument,
    /// Starting a program (it starts where the arm rests).
    RunProgram,
    /// Setting up a teaching situation (it moves the arm to its start).
    Situation,
    /// Setting the arm at joint angles without a move (`placeAt`, a deep link).
    Place,
}

/// A named choice of the page's API (the names come from the core's enums).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Choice {
    /// `setMode`: [`crate::teachbox::Mode`].
    Mode,
    /// `setLanguage`: [`Lang`].
    Language,
    /// `setView`: [`crate::page::View`].
    View,
    /// `jog`, `holdStart`: `x+` … `z-`, `j1+` … `j5-`.
    JogKey,
    /// `gripper`: [`crate::movemaster::Gripper`].
    Gripper,
    /// `setCorrection`: [`crate::correction::CorrectionPolicy`].
    CorrectionPolicy,
    /// `situation`: [`crate::situations::SituationName`].
    Situation,
    /// `setComparison`: `true` or `false`.
    Comparison,
}

/// Longest echo of a caller's text in a message, in characters: a huge input (a name of a
/// million characters, an array of 10⁷ entries) is cut, with its length said.
pub const MAX_ECHO_CHARS: usize = 60;

/// `text` as a message in `lang` echoes it: whole when short, else its first [`MAX_ECHO_CHARS`]
/// characters and "… (N characters)" / "… (N Zeichen)".
pub fn excerpt(text: &str, lang: Lang) -> std::borrow::Cow<'_, str> {
    match text.char_indices().nth(MAX_ECHO_CHARS) {
        None => std::borrow::Cow::Borrowed(text),
        Some((cut, _)) => {
            let count = text.chars().count();
            let unit = match lang {
                Lang::De => "Zeichen",
                Lang::En => "characters",
            };
            std::borrow::Cow::Owned(format!("{}… ({count} {unit})", &text[..cut]))
        }
    }
}

/// What a text was given for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum TextFor {
    /// `setProgram`, `checkLine`: program lines.
    Program,
    /// `loadDocument`: a document (JSON or listing).
    Document,
}

/// What an array of joint angles was given for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JointAnglesFor {
    /// `moveToJoints`: the target of a move.
    Target,
    /// `definePosition`: a stored position.
    Position,
}

/// A refused command.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Refusal {
    /// The target violates a joint range.
    JointOutOfLimit {
        limit: JointOutOfLimit,
    },
    /// The start of a jog is already outside a joint range.
    StartOutOfLimit {
        limit: JointOutOfLimit,
    },
    /// The wrist point is out of the arm's reach.
    Unreachable {
        wrist_distance_mm: f64,
        min_reach_mm: f64,
        max_reach_mm: f64,
    },
    /// The target frame is not a pose of a 5-axis arm (*FRAMEINVALID*).
    InvalidFrame {
        reason: FrameInvalid,
    },
    /// The same-branch solution of an XYZ jog violates `limit`; the only in-limit solution turns the
    /// waist to `other_waist_deg`, 180° round: refused rather than swinging the arm.
    OtherWaistBranchOnly {
        limit: JointOutOfLimit,
        other_waist_deg: f64,
    },
    /// A number given was NaN or infinite.
    NotFinite {
        what: Quantity,
    },
    /// A setting outside its allowed range `min … max`.
    OutOfRange {
        what: Quantity,
        value: f64,
        min: f64,
        max: f64,
    },
    /// A setting that must be greater than 0 (and at most `max`).
    NotPositive {
        what: Quantity,
        value: f64,
        max: f64,
    },
    /// A jog direction of 0: a jog goes + or −.
    ZeroDirection,
    /// No stored position has that name.
    UnknownPosition {
        name: String,
    },
    /// A position name that cannot be stored.
    InvalidName {
        name: String,
    },
    /// "home" is the configured home position: it can be gone to, not redefined or deleted.
    ReservedName {
        name: String,
    },
    /// The command needs the robot at rest.
    Busy {
        what: AtRestOnly,
    },
    /// The page named a choice that does not exist; `given` as the caller wrote it.
    UnknownChoice {
        what: Choice,
        given: String,
    },
    /// Something other than a number where a number belongs; `given` as the caller wrote it.
    NotANumber {
        what: Quantity,
        given: String,
    },
    /// Not an array of the five joint angles (degrees); `given` as the caller wrote it.
    NotJointAngles {
        what: JointAnglesFor,
        given: String,
    },
    /// A position name that is not a text; `given` as the caller wrote it.
    NameNotText {
        given: String,
    },
    /// Not a text (or an array of texts) where one belongs; `given` as the caller wrote it.
    NotText {
        what: TextFor,
        given: String,
    },
    /// A name of digits only: it would read as a position number.
    NameIsNumber {
        name: String,
    },
    /// Another position (`number`) has that name already.
    NameTaken {
        name: String,
        number: u16,
    },
    /// No position with that number is stored (`MO n`, `goTo("12")`).
    UndefinedPosition {
        number: u16,
    },
    /// A program line that does not parse (the first errors, each with its place).
    InvalidProgram {
        errors: Vec<LineError>,
    },
    /// A document that cannot be loaded: nothing was changed.
    InvalidDocument {
        errors: DocumentErrors,
    },
    /// There is no program to run.
    NoProgram,
    /// A program is running: pause or stop it first.
    ProgramRunning,
    /// Pause / stop: no program is running.
    ProgramNotRunning,
    /// Resume: the program is not paused.
    ProgramNotPaused,
    /// A program ran this many lines without ending (a `GT` loop): stopped.
    RunawayProgram {
        executed: u32,
    },
    /// An `NX` reached without its `RC` (a `GT` jumped into a loop).
    NextWithoutRepeat {
        line: u32,
    },
    /// A program line could not be carried out: why, and which line (the program stopped there).
    AtLine {
        line: u32,
        refusal: Box<Refusal>,
    },
    NothingToUndo,
    NothingToRedo,
    /// The move's target puts the TCP or the wrist below the table top (z = 0 of the BKS plus
    /// the clearance), lower than where it starts: a workspace limit of motion (a pose already
    /// below may always be left upwards).
    BelowTable {
        point: crate::workspace::TablePoint,
        z_mm: f64,
        clearance_mm: f64,
    },
}

impl From<NoSolution> for Refusal {
    fn from(reason: NoSolution) -> Self {
        match reason {
            NoSolution::Unreachable {
                wrist_distance_mm,
                min_reach_mm,
                max_reach_mm,
            } => Self::Unreachable {
                wrist_distance_mm,
                min_reach_mm,
                max_reach_mm,
            },
            NoSolution::JointOutOfLimit(limit) => Self::JointOutOfLimit { limit },
        }
    }
}

impl From<FrameInvalid> for Refusal {
    fn from(reason: FrameInvalid) -> Self {
        Self::InvalidFrame { reason }
    }
}

/// A joint-limit violation as a sentence (no "Refused:" lead; also the IK panel's per-solution
/// note).
pub fn limit_sentence(limit: &JointOutOfLimit, lang: Lang) -> String {
    match lang {
        Lang::En => format!(
            "J{} would be at {}°, {}° {} of {}° (range {}° … {}°)",
            limit.joint,
            limit.value_text(),
            limit.excess_text(),
            if limit.above() {
                "above its maximum"
            } else {
                "below its minimum"
            },
            deg_text(limit.bound_deg()),
            deg_text(limit.min_deg),
            deg_text(limit.max_deg)
        ),
        Lang::De => format!(
            "J{} käme auf {}°, {}° {} {}° (Bereich {}° … {}°)",
            limit.joint,
            limit.value_text(),
            limit.excess_text(),
            if limit.above() {
                "über dem Maximum"
            } else {
                "unter dem Minimum"
            },
            deg_text(limit.bound_deg()),
            deg_text(limit.min_deg),
            deg_text(limit.max_deg)
        ),
    }
}

/// Why a frame is invalid, as a sentence (no "Refused:" lead).
pub fn frame_sentence(reason: &FrameInvalid, lang: Lang) -> String {
    match (lang, reason) {
        (Lang::En, FrameInvalid::NotFinite) => {
            "invalid frame: an element is NaN or infinite".into()
        }
        (Lang::En, FrameInvalid::NotOrthonormal { deviation }) => format!(
            "invalid frame: n, o, a are not an orthonormal right-handed basis (deviation {deviation:.3e}, allowed {:.0e})",
            crate::kinematics::ORTHONORMAL_TOL
        ),
        (
            Lang::En,
            FrameInvalid::Degenerate {
                residual_mm,
                angle_rad,
                position_change_mm,
                rotation_change_rad,
                position_precision_mm,
                rotation_precision,
            },
        ) => format!(
            "invalid frame for a 5-axis arm: a⁰ and p⁰ are not parallel ({:.6}° apart, S(2,3)·S(1,4) − S(1,3)·S(2,4) = {} mm); the nearest 5-axis frame moves the TCP by {} mm and tilts the tool by {}°, more than the frame's precision ({} mm, {:.0e})",
            angle_rad.to_degrees(),
            sci_text(*residual_mm),
            sci_text(*position_change_mm),
            sci_text(rotation_change_rad.to_degrees()),
            sci_text(*position_precision_mm),
            rotation_precision
        ),
        (Lang::De, FrameInvalid::NotFinite) => {
            "ungültige Stellung: ein Element ist NaN oder unendlich".into()
        }
        (Lang::De, FrameInvalid::NotOrthonormal { deviation }) => format!(
            "ungültige Stellung: n, o, a sind keine orthonormale Rechtsbasis (Abweichung {deviation:.3e}, erlaubt {:.0e})",
            crate::kinematics::ORTHONORMAL_TOL
        ),
        (
            Lang::De,
            FrameInvalid::Degenerate {
                residual_mm,
                angle_rad,
                position_change_mm,
                rotation_change_rad,
                position_precision_mm,
                rotation_precision,
            },
        ) => format!(
            "für 5 Achsen ungültige Stellung: a⁰ und p⁰ sind nicht parallel ({:.6}° auseinander, S(2,3)·S(1,4) − S(1,3)·S(2,4) = {} mm); die nächste 5-Achs-Stellung verschiebt den TCP um {} mm und kippt das Werkzeug um {}°, mehr als die Genauigkeit der Stellung ({} mm, {:.0e})",
            angle_rad.to_degrees(),
            sci_text(*residual_mm),
            sci_text(*position_change_mm),
            sci_text(rotation_change_rad.to_degrees()),
            sci_text(*position_precision_mm),
            rotation_precision
        ),
    }
}

/// Why a pose has no in-range solution, as a readout sentence (no "Refused:" lead).
pub fn no_solution_sentence(reason: &NoSolution, lang: Lang) -> String {
    match (lang, reason) {
        (
            Lang::En,
            NoSolution::Unreachable {
                wrist_distance_mm,
                min_reach_mm,
                max_reach_mm,
            },
        ) => {
            let (gap_mm, side) = reach_gap_mm(*wrist_distance_mm, *min_reach_mm, *max_reach_mm);
            let (distance, gap) = reach_texts(*wrist_distance_mm, gap_mm);
            format!(
                "unreachable: the wrist point (the centre of the wrist, where J4 turns) is {distance} mm from the shoulder (J2's axis), {gap} mm {} the arm's reach of {min_reach_mm:.1} … {max_reach_mm:.1} mm",
                if side > 0 { "beyond" } else { "inside" }
            )
        }
        (Lang::En, NoSolution::JointOutOfLimit(limit)) => {
            format!("out of range: {}", limit_sentence(limit, lang))
        }
        (Lang::De, NoSolution::Unreachable { .. }) => {
            let text = Refusal::from(*reason).message(lang);
            text.strip_prefix(DE_LEAD)
                .map_or(text.clone(), str::to_owned)
        }
        (Lang::De, NoSolution::JointOutOfLimit(limit)) => {
            format!("außerhalb des Bereichs: {}", limit_sentence(limit, lang))
        }
    }
}

/// The wrist point's distance and its gap to the reach, as a message writes them: a tenth of a
/// millimetre, like the reach itself, when the gap shows at that resolution; four decimals (and
/// a gap of nanometres in scientific notation) when it would not ("470.0 mm" beside a reach of
/// 470.0 mm would read as no gap at all).
fn reach_texts(wrist_distance_mm: f64, gap_mm: f64) -> (String, String) {
    if gap_mm >= 0.1 {
        (format!("{wrist_distance_mm:.1}"), format!("{gap_mm:.1}"))
    } else {
        (format!("{wrist_distance_mm:.4}"), small_mm_text(gap_mm))
    }
}

/// Above this |Δ| (degrees) the normal case's sentence says why Δ is so large.
pub const LARGE_DELTA_DEG: f64 = 45.0;

/// The lead of every refusal.
const EN_LEAD: &str = "Refused: ";
const DE_LEAD: &str = "Abgelehnt: ";

/// `"a", "b" or "c"` / `"a" (A), "b" oder "c"`: the names of a choice, with German glosses.
fn choice_list(choice: Choice, lang: Lang) -> String {
    let quoted: Vec<(String, Option<&str>)> = match choice {
        Choice::Mode => crate::teachbox::Mode::ALL
            .iter()
            .map(|m| {
                let gloss = match m {
                    crate::teachbox::Mode::Joint => Some("Gelenke"),
                    crate::teachbox::Mode::Xyz => None,
                    crate::teachbox::Mode::Tool => Some("Werkzeug"),
                };
                (format!("\"{}\"", m.name()), gloss)
            })
            .collect(),
        Choice::Language => Lang::names().map(|n| (format!("\"{n}\""), None)).collect(),
        Choice::View => crate::page::View::ALL
            .iter()
            .map(|v| {
                let gloss = match v {
                    crate::page::View::Perspective => "Perspektive",
                    crate::page::View::Top => "Draufsicht",
                    crate::page::View::Front => "vorne",
                    crate::page::View::Side => "Seite",
                };
                (format!("\"{}\"", v.name()), Some(gloss))
            })
            .collect(),
        Choice::Gripper => crate::movemaster::Gripper::ALL
            .iter()
            .map(|g| {
                let gloss = match g {
                    crate::movemaster::Gripper::Open => "offen",
                    crate::movemaster::Gripper::Closed => "geschlossen",
                };
                (format!("\"{}\"", g.name()), Some(gloss))
            })
            .collect(),
        Choice::CorrectionPolicy => crate::correction::CorrectionPolicy::ALL
            .iter()
            .map(|p| {
                let gloss = match p {
                    crate::correction::CorrectionPolicy::Corrected => "korrigiert",
                    crate::correction::CorrectionPolicy::Literal => "wörtlich",
                };
                (format!("\"{}\"", p.name()), Some(gloss))
            })
            .collect(),
        Choice::Comparison => vec![("true".to_string(), None), ("false".to_string(), None)],
        Choice::Situation => crate::situations::SituationName::names()
            .map(|n| (format!("\"{n}\""), None))
            .collect(),
        Choice::JogKey => {
            let mut keys: Vec<(String, Option<&str>)> = crate::correction::Axis::names()
                .flat_map(|a| [format!("{a}+"), format!("{a}-")])
                .map(|k| (k, None))
                .collect();
            keys.push((format!("j1+ … j{}-", crate::kinematics::JOINT_COUNT), None));
            keys.extend(
                crate::pose_jog::PoseKey::names()
                    .flat_map(|k| [format!("{k}+"), format!("{k}-")])
                    .map(|k| (k, None)),
            );
            keys
        }
    };
    let items: Vec<String> = quoted
        .into_iter()
        .map(|(name, gloss)| match (lang, gloss) {
            (Lang::De, Some(gloss)) => format!("{name} ({gloss})"),
            _ => name,
        })
        .collect();
    let last_word = match lang {
        Lang::En => " or ",
        Lang::De => " oder ",
    };
    match items.split_last() {
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{}{last_word}{last}", rest.join(", ")),
        None => String::new(),
    }
}

/// A number a user gave, for a message: as typed when short, else rounded (never 300 digits).
fn given_text(value: f64) -> String {
    let plain = format!("{value}");
    if plain.len() <= 12 {
        plain
    } else if (1e-3..1e6).contains(&value.abs()) {
        let fixed = format!("{value:.6}");
        fixed
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    } else {
        format!("{value:.3e}")
    }
}

impl Refusal {
    /// The message in the given language; the robot did not move. Numbers are written as the
    /// readouts write them ([`number_notation`]: "−", and in German the decimal comma).
    pub fn message(&self, lang: Lang) -> String {
        number_notation(&self.message_ascii(lang), lang)
    }

    /// [`Refusal::message`] without its lead ("Abgelehnt: ", "Refused: "), for a place whose
    /// heading already says it was refused (the correction's band, the Rechenweg's step 9, a
    /// program's panel, a position named before it).
    pub fn reason(&self, lang: Lang) -> String {
        let text = self.message(lang);
        let lead = match lang {
            Lang::De => DE_LEAD,
            Lang::En => EN_LEAD,
        };
        match text.strip_prefix(lead) {
            Some(reason) => reason.to_owned(),
            None => text,
        }
    }

    fn message_ascii(&self, lang: Lang) -> String {
        let de = lang == Lang::De;
        match self {
            Self::JointOutOfLimit { limit } => {
                if de {
                    format!("Abgelehnt: {}", limit_sentence(limit, lang))
                } else {
                    format!("Refused: {}", limit_sentence(limit, lang))
                }
            }
            Self::StartOutOfLimit { limit } => {
                if de {
                    format!("Abgelehnt: die Startstellung liegt außerhalb des Bereichs: {}", limit_sentence(limit, lang))
                } else {
                    format!("Refused: the start lies outside the joint ranges: {}", limit_sentence(limit, lang))
                }
            }
            Self::Unreachable { wrist_distance_mm, min_reach_mm, max_reach_mm } => {
                let (gap_mm, side) = reach_gap_mm(*wrist_distance_mm, *min_reach_mm, *max_reach_mm);
                let (distance, gap) = reach_texts(*wrist_distance_mm, gap_mm);
                if de {
                    let side = if side > 0 { "über der Reichweite" } else { "innerhalb der Mindestreichweite" };
                    format!(
                        "Abgelehnt: nicht erreichbar — der Handpunkt (die Mitte des Handgelenks, wo J4 dreht) wäre {distance} mm von der Schulter (der Achse von J2) entfernt, {gap} mm {side} (der Arm reicht {min_reach_mm:.1} … {max_reach_mm:.1} mm)"
                    )
                } else {
                    let side = if side > 0 { "beyond the arm's reach" } else { "inside its minimum reach" };
                    format!(
                        "Refused: unreachable — the wrist point (the centre of the wrist, where J4 turns) would be {distance} mm from the shoulder (J2's axis), {gap} mm {side} (the arm reaches {min_reach_mm:.1} … {max_reach_mm:.1} mm)"
                    )
                }
            }
            Self::InvalidFrame { reason } => {
                if de {
                    format!("Abgelehnt: {}", frame_sentence(reason, lang))
                } else {
                    format!("Refused: {}", frame_sentence(reason, lang))
                }
            }
            Self::OtherWaistBranchOnly { limit, other_waist_deg } => {
                if de {
                    format!(
                        "Abgelehnt: auf dem aktuellen Ast gilt: {}; die einzige Lösung im Bereich läge auf dem anderen Ast (θ1 = {other_waist_deg:.1}°, 180° herum)",
                        limit_sentence(limit, lang)
                    )
                } else {
                    format!(
                        "Refused: on the current waist branch {}; the only in-range solution is on the other branch (θ1 = {other_waist_deg:.1}°, 180° round)",
                        limit_sentence(limit, lang)
                    )
                }
            }
            Self::NotFinite { what } => {
                let name = what.name(lang);
                if de {
                    format!("Abgelehnt: {name} ist keine endliche Zahl")
                } else {
                    format!("Refused: {name} is not a finite number")
                }
            }
            Self::OutOfRange { what, value, min, max } => {
                let name = what.name(lang);
                let (value, min, max) = (given_text(*value), given_text(*min), given_text(*max));
                if de {
                    format!("Abgelehnt: {name} = {value} liegt außerhalb von {min} … {max}")
                } else {
                    format!("Refused: {name} = {value} is outside {min} … {max}")
                }
            }
            Self::NotPositive { what, value, max } => {
                let name = what.name(lang);
                let (value, max) = (given_text(*value), given_text(*max));
                if de {
                    format!("Abgelehnt: {name} muss größer als 0 und höchstens {max} sein (eingegeben: {value})")
                } else {
                    format!("Refused: {name} must be greater than 0 and at most {max} (given: {value})")
                }
            }
            Self::ZeroDirection => {
                if de {
                    "Abgelehnt: die Tipprichtung muss + oder − sein, nicht 0".into()
                } else {
                    "Refused: the jog direction must be + or −, not 0".into()
                }
            }
            Self::ReservedName { name } => {
                let name = excerpt(name, lang);
                if de {
                    format!("Abgelehnt: „{name}“ ist die Grundstellung; sie lässt sich anfahren, aber nicht neu speichern oder löschen")
                } else {
                    format!("Refused: “{name}” is the home position; it can be gone to, not stored over or deleted")
                }
            }
            Self::UnknownPosition { name } => {
                let name = excerpt(name, lang);
                if de {
                    format!("Abgelehnt: keine gespeicherte Position „{name}“")
                } else {
                    format!("Refused: no stored position named “{name}”")
                }
            }
            Self::InvalidName { name } => {
                let name = excerpt(name, lang);
                if de {
                    format!("Abgelehnt: „{name}“ ist kein gültiger Name (1–{MAX_NAME_CHARS} Zeichen, nicht nur Leerzeichen)")
                } else {
                    format!("Refused: “{name}” is not a valid name (1–{MAX_NAME_CHARS} characters, not only spaces)")
                }
            }
            Self::Busy { what } => match (what, lang) {
                (AtRestOnly::SetToolLength, Lang::En) => {
                    "Refused: the tool length can only be changed while the robot is at rest".into()
                }
                (AtRestOnly::SetToolLength, Lang::De) => {
                    "Abgelehnt: die Werkzeuglänge lässt sich nur im Stillstand ändern".into()
                }
                (AtRestOnly::Store, Lang::En) => {
                    "Refused: a position can only be stored while the robot is at rest (during a move it would be an intermediate pose)".into()
                }
                (AtRestOnly::Store, Lang::De) => {
                    "Abgelehnt: eine Position lässt sich nur im Stillstand speichern (während einer Bewegung wäre es eine Zwischenstellung)".into()
                }
                (AtRestOnly::LoadDocument, Lang::En) => {
                    "Refused: a file can only be loaded while the robot is at rest and no program runs".into()
                }
                (AtRestOnly::LoadDocument, Lang::De) => {
                    "Abgelehnt: eine Datei lässt sich nur im Stillstand laden, wenn kein Programm läuft".into()
                }
                (AtRestOnly::RunProgram, Lang::En) => {
                    "Refused: a program starts only while the robot is at rest".into()
                }
                (AtRestOnly::RunProgram, Lang::De) => {
                    "Abgelehnt: ein Programm startet nur im Stillstand".into()
                }
                (AtRestOnly::Situation, Lang::En) => {
                    "Refused: a situation can only be set up while the robot is at rest and no program runs".into()
                }
                (AtRestOnly::Situation, Lang::De) => {
                    "Abgelehnt: eine Situation lässt sich nur im Stillstand einrichten, wenn kein Programm läuft".into()
                }
                (AtRestOnly::Place, Lang::En) => {
                    "Refused: the arm can only be set at joint angles while it is at rest and no program runs".into()
                }
                (AtRestOnly::Place, Lang::De) => {
                    "Abgelehnt: der Arm lässt sich nur im Stillstand auf Gelenkwinkel setzen, wenn kein Programm läuft".into()
                }
            },
            Self::UnknownChoice { what, given } => {
                let given = excerpt(given, lang);
                let list = choice_list(*what, lang);
                let noun = match (what, lang) {
                    (Choice::Mode, Lang::En) => "unknown mode",
                    (Choice::Mode, Lang::De) => "unbekannter Modus",
                    (Choice::Language, Lang::En) => "unknown language",
                    (Choice::Language, Lang::De) => "unbekannte Sprache",
                    (Choice::View, Lang::En) => "unknown view",
                    (Choice::View, Lang::De) => "unbekannte Ansicht",
                    (Choice::JogKey, Lang::En) => "unknown jog key",
                    (Choice::JogKey, Lang::De) => "unbekannte Tipptaste",
                    (Choice::Gripper, Lang::En) => "unknown gripper state",
                    (Choice::Gripper, Lang::De) => "unbekannter Greiferzustand",
                    (Choice::CorrectionPolicy, Lang::En) => "unknown correction policy",
                    (Choice::CorrectionPolicy, Lang::De) => "unbekannte Korrekturart",
                    (Choice::Situation, Lang::En) => "unknown situation",
                    (Choice::Situation, Lang::De) => "unbekannte Situation",
                    (Choice::Comparison, Lang::En) => "not a switch",
                    (Choice::Comparison, Lang::De) => "kein Schalter",
                };
                if de {
                    format!("{DE_LEAD}{noun} {given}: erwartet {list}")
                } else {
                    format!("{EN_LEAD}{noun} {given}: expected {list}")
                }
            }
            Self::NotANumber { what, given } => {
                let given = excerpt(given, lang);
                let name = what.name(lang);
                if de {
                    format!("{DE_LEAD}{name} muss eine Zahl sein, erhalten: {given}")
                } else {
                    format!("{EN_LEAD}{name} must be a number, got {given}")
                }
            }
            Self::NotJointAngles { what, given } => {
                let given = excerpt(given, lang);
                let n = crate::kinematics::JOINT_COUNT;
                match (what, lang) {
                    (JointAnglesFor::Target, Lang::En) => format!("{EN_LEAD}the target needs an array of {n} numbers (joint angles in degrees), got {given}"),
                    (JointAnglesFor::Target, Lang::De) => format!("{DE_LEAD}die Zielstellung braucht ein Feld aus {n} Zahlen (Gelenkwinkel in Grad), erhalten: {given}"),
                    (JointAnglesFor::Position, Lang::En) => format!("{EN_LEAD}a position needs an array of {n} numbers (joint angles in degrees), got {given}"),
                    (JointAnglesFor::Position, Lang::De) => format!("{DE_LEAD}eine Position braucht ein Feld aus {n} Zahlen (Gelenkwinkel in Grad), erhalten: {given}"),
                }
            }
            Self::NameNotText { given } => {
                let given = excerpt(given, lang);
                if de {
                    format!("{DE_LEAD}ein Positionsname muss ein Text sein, erhalten: {given}")
                } else {
                    format!("{EN_LEAD}a position name must be a text (string), got {given}")
                }
            }
            Self::NotText { what, given } => {
                let given = excerpt(given, lang);
                match (what, lang) {
                (TextFor::Program, Lang::En) => format!("{EN_LEAD}program lines must be a text or an array of texts, got {given}"),
                (TextFor::Program, Lang::De) => format!("{DE_LEAD}Programmzeilen müssen ein Text oder ein Feld aus Texten sein, erhalten: {given}"),
                (TextFor::Document, Lang::En) => format!("{EN_LEAD}a document must be a text (JSON or a Movemaster listing), got {given}"),
                (TextFor::Document, Lang::De) => format!("{DE_LEAD}eine Datei muss ein Text sein (JSON oder Movemaster-Listing), erhalten: {given}"),
                }
            }
            Self::NameIsNumber { name } => {
                let name = excerpt(name, lang);
                if de {
                    format!("{DE_LEAD}„{name}“ besteht nur aus Ziffern und wäre eine Positionsnummer; ein Name braucht mindestens einen Buchstaben oder ein Zeichen")
                } else {
                    format!("{EN_LEAD}“{name}” is all digits and would read as a position number; a name needs at least one letter or sign")
                }
            }
            Self::NameTaken { name, number } => {
                let name = excerpt(name, lang);
                if de {
                    format!("{DE_LEAD}der Name „{name}“ gehört schon Position {number}")
                } else {
                    format!("{EN_LEAD}the name “{name}” already belongs to position {number}")
                }
            }
            Self::UndefinedPosition { number } => {
                if de {
                    format!("{DE_LEAD}Position {number} ist nicht definiert (mit HE oder PD festlegen)")
                } else {
                    format!("{EN_LEAD}position {number} is not defined (define it with HE or PD)")
                }
            }
            Self::InvalidProgram { errors } => {
                let list: Vec<String> = errors.iter().take(3).map(|e| e.message(lang)).collect();
                let more = errors.len().saturating_sub(3);
                let tail = match (more, lang) {
                    (0, _) => String::new(),
                    (n, Lang::En) => format!(" (and {n} more)"),
                    (n, Lang::De) => format!(" (und {n} weitere)"),
                };
                if de {
                    format!("{DE_LEAD}Programm fehlerhaft: {}{tail}", list.join("; "))
                } else {
                    format!("{EN_LEAD}the program has errors: {}{tail}", list.join("; "))
                }
            }
            Self::InvalidDocument { errors } => {
                if de {
                    format!("{DE_LEAD}Datei nicht geladen, nichts geändert: {}", errors.message(lang))
                } else {
                    format!("{EN_LEAD}file not loaded, nothing changed: {}", errors.message(lang))
                }
            }
            Self::NoProgram => {
                if de {
                    format!("{DE_LEAD}es gibt kein Programm (erst Zeilen schreiben oder eine Datei öffnen)")
                } else {
                    format!("{EN_LEAD}there is no program (write lines or open a file first)")
                }
            }
            Self::ProgramRunning => {
                if de {
                    format!("{DE_LEAD}ein Programm läuft; erst anhalten (Pause) oder beenden")
                } else {
                    format!("{EN_LEAD}a program is running; pause or stop it first")
                }
            }
            Self::ProgramNotRunning => {
                if de {
                    format!("{DE_LEAD}es läuft kein Programm")
                } else {
                    format!("{EN_LEAD}no program is running")
                }
            }
            Self::ProgramNotPaused => {
                if de {
                    format!("{DE_LEAD}das Programm ist nicht angehalten")
                } else {
                    format!("{EN_LEAD}the program is not paused")
                }
            }
            Self::RunawayProgram { executed } => {
                if de {
                    format!("{DE_LEAD}das Programm hat {executed} Zeilen ausgeführt, ohne zu enden (eine GT-Schleife?); beendet")
                } else {
                    format!("{EN_LEAD}the program executed {executed} lines without ending (a GT loop?); stopped")
                }
            }
            Self::NextWithoutRepeat { line } => {
                if de {
                    format!("{DE_LEAD}NX in Zeile {line} ohne sein RC erreicht (ein GT in die Schleife hinein?)")
                } else {
                    format!("{EN_LEAD}NX in line {line} reached without its RC (a GT into the loop?)")
                }
            }
            Self::AtLine { line, refusal } => {
                let why = refusal.reason(lang);
                if de {
                    format!("{DE_LEAD}Programm in Zeile {line} gestoppt: {why}")
                } else {
                    format!("{EN_LEAD}program stopped at line {line}: {why}")
                }
            }
            Self::NothingToUndo => {
                if de {
                    format!("{DE_LEAD}nichts rückgängig zu machen")
                } else {
                    format!("{EN_LEAD}nothing to undo")
                }
            }
            Self::NothingToRedo => {
                if de {
                    format!("{DE_LEAD}nichts wiederherzustellen")
                } else {
                    format!("{EN_LEAD}nothing to redo")
                }
            }
            Self::BelowTable {
                point,
                z_mm,
                clearance_mm,
            } => {
                let z = small_mm_text(*z_mm);
                let table = deg_text(*clearance_mm);
                if de {
                    let point = match point {
                        crate::workspace::TablePoint::Tcp => "der TCP",
                        crate::workspace::TablePoint::Wrist => "der Handpunkt",
                    };
                    format!(
                        "{DE_LEAD}{point} läge bei z = {z} mm, unter der Tischplatte (z ≥ {table} mm) und tiefer als am Start"
                    )
                } else {
                    let point = match point {
                        crate::workspace::TablePoint::Tcp => "the TCP",
                        crate::workspace::TablePoint::Wrist => "the wrist point",
                    };
                    format!(
                        "{EN_LEAD}{point} would be at z = {z} mm, below the table top (z ≥ {table} mm) and lower than at the start"
                    )
                }
            }
        }
    }
}

/// What the correction's case did, with its numbers, in a language (the readout's sentence; true
/// for the policy in force: the literal formula's trap is named as such).
pub fn case_sentence(c: &crate::correction::Correction, lang: Lang) -> String {
    use crate::correction::{CorrectionCase, CorrectionPolicy};
    let d = |rad: f64| format!("{:.4}°", rad.to_degrees());
    let de = lang == Lang::De;
    let literal = c.policy == CorrectionPolicy::Literal;
    let delta = d(c.delta_rad);
    let text = match c.case {
        CorrectionCase::Normal => {
            let (al, alp) = (d(c.alpha_rad.unwrap_or(0.0)), d(c.alpha_prime_rad.unwrap_or(0.0)));
            // A large Δ in the normal case is no other case: p⁰ is short, so the step turns its
            // direction a lot (a student walk read "Normalfall" beside −72.6° as a contradiction).
            let large = c.delta_rad.abs() > LARGE_DELTA_DEG.to_radians();
            match (de, large) {
                (true, false) => format!("Normalfall: Δ = α − α' = {al} − {alp} = {delta}."),
                (false, false) => format!("Normal case: Δ = α − α' = {al} − {alp} = {delta}."),
                (true, true) => format!("Normalfall: Δ = α − α' = {al} − {alp} = {delta}. So groß, weil p⁰ kurz ist: der TCP steht nahe der Drehachse von J1, und ein kleiner Schritt dreht die Richtung von p⁰ stark."),
                (false, true) => format!("Normal case: Δ = α − α' = {al} − {alp} = {delta}. This large because p⁰ is short: the TCP is near J1's axis, and a small step turns p⁰'s direction a lot."),
            }
        }
        CorrectionCase::Antiparallel => {
            let lit = d(c.delta_literal_rad.unwrap_or(c.delta_rad));
            match (de, literal) {
                (true, false) => format!("Antiparallel: das Werkzeug zeigt zur Achse zurück. Das wörtliche Δ = α − α' = {lit} ist dem Betrag nach größer als 90° und würde die Hand so weit drehen; angewandt wird Δ modulo 180° = {delta}, p und r bleiben."),
                (false, false) => format!("Antiparallel: the tool points back towards the axis. The literal Δ = α − α' = {lit} is more than 90° in size and would turn the wrist that far; Δ modulo 180° = {delta} is applied, p and r are kept."),
                (true, true) => format!("Antiparallel, wörtlich gerechnet: Δ = α − α' = {lit} wird so angewandt — die Hand schlägt um (korrigiert wäre Δ = {lit} ± 180° in (−90°, 90°])."),
                (false, true) => format!("Antiparallel, computed literally: Δ = α − α' = {lit} is applied as it is — the wrist flips (corrected, Δ would be {lit} ± 180° into (−90°, 90°])."),
            }
        }
        CorrectionCase::ToolVertical => match (de, literal) {
            (true, false) => "Werkzeug senkrecht: a⁰ = 0, α' = ATAN2(0, 0) ist undefiniert. Keine Korrektur nötig: Δ = 0, θ5 dreht mit θ1, die Orientierung bleibt exakt.".to_string(),
            (false, false) => "Tool vertical: a⁰ = 0, α' = ATAN2(0, 0) is undefined. No correction is needed: Δ = 0, θ5 turns with θ1 and the orientation stays exactly.".to_string(),
            (true, true) => format!("Werkzeug senkrecht, wörtlich gerechnet: α' = ATAN2(0, 0) wird als 0 genommen, Δ = α = {delta} — die Hand dreht sich, obwohl keine Korrektur nötig wäre."),
            (false, true) => format!("Tool vertical, computed literally: α' = ATAN2(0, 0) is taken as 0, Δ = α = {delta} — the hand turns although no correction was needed."),
        },
        CorrectionCase::OnAxis => match (de, literal) {
            (true, false) => "Ziel auf der Drehachse: p⁰ = 0, α = ATAN2(0, 0) ist undefiniert und a⁰ ∥ p⁰ gilt von selbst: Δ = 0, θ1 ergibt sich aus a⁰.".to_string(),
            (false, false) => "Target on the waist axis: p⁰ = 0, α = ATAN2(0, 0) is undefined and a⁰ ∥ p⁰ holds by itself: Δ = 0, θ1 follows from a⁰.".to_string(),
            (true, true) => format!("Ziel auf der Drehachse, wörtlich gerechnet: α = ATAN2(0, 0) wird als 0 genommen, Δ = −α' = {delta}."),
            (false, true) => format!("Target on the waist axis, computed literally: α = ATAN2(0, 0) is taken as 0, Δ = −α' = {delta}."),
        },
    };
    number_notation(&text, lang)
}

/// Numbers of a text as the page's readouts write them in `lang`: the typographic minus
/// ([`typographic_minus`]) and, in German, the decimal comma ([`german_decimals`]).
pub fn number_notation(text: &str, lang: Lang) -> String {
    let minus = typographic_minus(text);
    match lang {
        Lang::De => german_decimals(&minus),
        Lang::En => minus,
    }
}

/// German number notation for a text the core wrote with English decimals: "12.5" → "12,5";
/// in brackets a list of numbers "(1,5, 2,0)" would be ambiguous, so its separator ", " between
/// numbers becomes "; " ("(1,5; 2,0)", as German calculators and spreadsheets write argument
/// lists). Left as they are: text in quotation marks („…“, “…”, "…"), in curly brackets and in
/// square brackets that open without a space ("[0.5,60]"), which quote the user's own input (a
/// listing line, a program's number, the value a page script passed) in the notation it was
/// written in. A matrix row "[ 0.8365 −0.2241 … ]" opens with a space and is converted.
pub fn german_decimals(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len() + 4);
    let (mut quoted, mut ascii_quoted, mut verbatim, mut round) = (false, false, 0usize, 0usize);
    for (i, &c) in chars.iter().enumerate() {
        match c {
            '„' => quoted = true,
            '“' => quoted = !quoted,
            '”' => quoted = false,
            '"' => ascii_quoted = !ascii_quoted,
            '{' => verbatim += 1,
            '[' if chars.get(i + 1) != Some(&' ') => verbatim += 1,
            ']' | '}' => verbatim = verbatim.saturating_sub(1),
            '(' => round += 1,
            ')' => round = round.saturating_sub(1),
            _ => {}
        }
        let as_written = quoted || ascii_quoted || verbatim > 0;
        let before = i.checked_sub(1).map(|k| chars[k]);
        let after = chars.get(i + 1).copied();
        let number_before = before.is_some_and(|b| b.is_ascii_digit() || b == '°');
        if !as_written
            && c == '.'
            && before.is_some_and(|b| b.is_ascii_digit())
            && after.is_some_and(|a| a.is_ascii_digit())
        {
            out.push(',');
        } else if !as_written
            && round > 0
            && c == ','
            && number_before
            && after == Some(' ')
            && chars
                .get(i + 2)
                .is_some_and(|a| a.is_ascii_digit() || matches!(a, '−' | '-'))
        {
            out.push(';');
        } else {
            out.push(c);
        }
    }
    out
}

/// "−" (U+2212, as the readouts print it) for the ASCII minus of a negative number: a "-" before a
/// digit that starts a number (after a space, an opening bracket, "=", "," or at the start), not
/// the one of an exponent ("1e-7") or a range ("J1-J3").
pub fn typographic_minus(text: &str) -> String {
    let mut out = String::with_capacity(text.len() + 8);
    let mut previous: Option<char> = None;
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        let starts_number = c == '-'
            && chars.peek().is_some_and(|n| n.is_ascii_digit())
            && previous.is_none_or(|p| matches!(p, ' ' | '(' | '[' | '=' | ',' | '…' | '/'));
        if starts_number && rounds_to_zero(chars.clone()) {
            // "-0.0000" (a value a hair below zero, or −0.0, written to four decimals) is 0:
            // "= −0,0000°" would read as a sign that means something.
            previous = Some(c);
            continue;
        }
        out.push(if starts_number { '−' } else { c });
        previous = Some(c);
    }
    out
}

/// Whether the number these characters begin with (digits and at most one point) has no digit
/// but 0: `0`, `0.0000`.
fn rounds_to_zero(chars: impl Iterator<Item = char>) -> bool {
    let mut points = 0;
    for c in chars {
        match c {
            '0' => {}
            '.' if points == 0 => points += 1,
            c if c.is_ascii_digit() => return false,
            _ => break,
        }
    }
    true
}

impl Status {
    /// The status text in a language (numbers as the readouts print them: [`number_notation`]).
    pub fn message(&self, lang: Lang) -> String {
        number_notation(&self.message_ascii(lang), lang)
    }

    fn message_ascii(&self, lang: Lang) -> String {
        match (self, lang) {
            (Self::Refused { refusal }, _) => refusal.message(lang),
            (Self::HoldEnded { refusal }, Lang::En) => {
                format!(
                    "Hold-to-jog braked and stopped before a refused pose. {}",
                    refusal.message(lang)
                )
            }
            (Self::HoldEnded { refusal }, Lang::De) => {
                format!(
                    "Dauerfahrt vor einer abgelehnten Stellung abgebremst. {}",
                    refusal.message(lang)
                )
            }
            (Self::HoldAtLimit { limit }, Lang::En) => format!(
                "Hold-to-jog stopped: J{} is at its {} of {}° (range {}° … {}°)",
                limit.joint,
                if limit.value_deg >= limit.max_deg {
                    "maximum"
                } else {
                    "minimum"
                },
                deg_text(limit.value_deg),
                deg_text(limit.min_deg),
                deg_text(limit.max_deg)
            ),
            (Self::HoldAtLimit { limit }, Lang::De) => format!(
                "Dauerfahrt angehalten: J{} steht auf {} {}° (Bereich {}° … {}°)",
                limit.joint,
                if limit.value_deg >= limit.max_deg {
                    "dem Maximum"
                } else {
                    "dem Minimum"
                },
                deg_text(limit.value_deg),
                deg_text(limit.min_deg),
                deg_text(limit.max_deg)
            ),
            (
                Self::LargeTurn {
                    joint,
                    turn_deg,
                    step_mm,
                },
                Lang::En,
            ) => format!(
                "Note: this {} mm jog turns J{joint} by {turn_deg:.1}°, far more than the step suggests — near the waist axis a small move of the TCP needs a large turn of the arm",
                deg_text(*step_mm)
            ),
            (
                Self::LargeTurn {
                    joint,
                    turn_deg,
                    step_mm,
                },
                Lang::De,
            ) => format!(
                "Hinweis: dieser Schritt von {} mm dreht J{joint} um {turn_deg:.1}°, weit mehr als der Schritt erwarten lässt — nahe der Drehachse braucht eine kleine TCP-Bewegung eine große Drehung des Arms",
                deg_text(*step_mm)
            ),
            (Self::Stopped { joints_deg: j }, Lang::En) => format!(
                "Emergency stop: halted at θ = ({:.2}, {:.2}, {:.2}, {:.2}, {:.2})°",
                j[0], j[1], j[2], j[3], j[4]
            ),
            (Self::Stopped { joints_deg: j }, Lang::De) => format!(
                "Not-Halt: angehalten bei θ = ({:.2}, {:.2}, {:.2}, {:.2}, {:.2})°",
                j[0], j[1], j[2], j[3], j[4]
            ),
            (
                Self::Stored {
                    number,
                    name,
                    joints_deg: j,
                },
                Lang::En,
            ) => format!(
                "Stored as position {number}{}: θ = ({:.2}, {:.2}, {:.2}, {:.2}, {:.2})°",
                name.as_ref().map(|n| format!(" “{n}”")).unwrap_or_default(),
                j[0],
                j[1],
                j[2],
                j[3],
                j[4]
            ),
            (
                Self::Stored {
                    number,
                    name,
                    joints_deg: j,
                },
                Lang::De,
            ) => format!(
                "Als Position {number}{} gespeichert: θ = ({:.2}, {:.2}, {:.2}, {:.2}, {:.2})°",
                name.as_ref().map(|n| format!(" „{n}“")).unwrap_or_default(),
                j[0],
                j[1],
                j[2],
                j[3],
                j[4]
            ),
            (
                Self::Overwritten {
                    number,
                    name,
                    previous_deg: j,
                },
                Lang::En,
            ) => format!(
                "Position {number}{} overwritten (it was θ = ({:.2}, {:.2}, {:.2}, {:.2}, {:.2})°)",
                name.as_ref().map(|n| format!(" “{n}”")).unwrap_or_default(),
                j[0],
                j[1],
                j[2],
                j[3],
                j[4]
            ),
            (
                Self::Overwritten {
                    number,
                    name,
                    previous_deg: j,
                },
                Lang::De,
            ) => format!(
                "Position {number}{} überschrieben (vorher θ = ({:.2}, {:.2}, {:.2}, {:.2}, {:.2})°)",
                name.as_ref().map(|n| format!(" „{n}“")).unwrap_or_default(),
                j[0],
                j[1],
                j[2],
                j[3],
                j[4]
            ),
        }
    }
}

impl fmt::Display for Refusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message(Lang::En))
    }
}

impl std::error::Error for Refusal {}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn german_decimals_use_the_comma_and_separate_lists_with_semicolons() {
        let cases = [
            (
                "J2 steht auf 150.0° (Bereich -30.0° … 100.0°)",
                "J2 steht auf 150,0° (Bereich −30,0° … 100,0°)",
            ),
            ("(367.7, 133.8, -271.8)", "(367,7; 133,8; −271,8)"),
            (
                "Δ = 0.0000° - 0.0000° = -0.0000°",
                "Δ = 0,0000° - 0,0000° = 0,0000°",
            ),
            ("[ -0.0000 -0.0001 -0 -0.5 ]", "[ 0,0000 −0,0001 0 −0,5 ]"),
            ("(10.0°, -20.5°)", "(10,0°; −20,5°)"),
            ("ATAN2(0, 0) = 0", "ATAN2(0; 0) = 0"),
            ("Zeile 20, Spalte 5", "Zeile 20, Spalte 5"),
            ("(θ1, θ2)", "(θ1, θ2)"),
            ("z. B. 1.5e-5 mm", "z. B. 1,5e-5 mm"),
            ("10. Synchrone Bewegung", "10. Synchrone Bewegung"),
            ("ATAN2(p_y,new, p_x,new)", "ATAN2(p_y,new, p_x,new)"),
            ("auf 150.000°, 50.000° über", "auf 150,000°, 50,000° über"),
            ("erhalten: [0.5,60,-60]", "erhalten: [0.5,60,−60]"),
            ("S = [   0.8365   -0.2241 ]", "S = [   0,8365   −0,2241 ]"),
            ("[ 0.5 ] und [0.5]", "[ 0,5 ] und [0.5]"),
            (
                "erhalten: \"2.5\" und {\"a\":1.5}",
                "erhalten: \"2.5\" und {\"a\":1.5}",
            ),
            ("„a“ (1.5, 2.5)", "„a“ (1,5; 2,5)"),
            ("gefunden „12.5.3“ statt 1.0", "gefunden „12.5.3“ statt 1,0"),
            (
                "nach “PD 1,367.7, 2” kommt 2.5",
                "nach “PD 1,367.7, 2” kommt 2,5",
            ),
            ("", ""),
            ("1.", "1."),
            (".5", ".5"),
        ];
        for (english, german) in cases {
            assert_eq!(number_notation(english, Lang::De), german, "from {english}");
        }
        assert_eq!(
            number_notation("(367.7, -1.5)", Lang::En),
            "(367.7, −1.5)",
            "English keeps the point and the comma"
        );
    }

    #[test]
    fn german_decimals_is_idempotent_on_its_own_output() {
        for text in ["(367,7; 133,8)", "Δ = 12,5°, gefunden 3", "−30,0° … 100,0°"] {
            assert_eq!(german_decimals(text), text);
        }
    }

    #[test]
    fn a_german_refusal_writes_its_numbers_with_the_decimal_comma() {
        let refusal = Refusal::Unreachable {
            wrist_distance_mm: 512.25,
            min_reach_mm: 40.5,
            max_reach_mm: 470.0,
        };
        let de = refusal.message(Lang::De);
        let en = refusal.message(Lang::En);
        // (512.25 and 42.25 are exact in binary: a tenth rounds them half to even.)
        assert!(
            de.contains("512,2 mm")
                && de.contains("42,2 mm über")
                && de.contains("40,5 … 470,0 mm"),
            "{de}"
        );
        assert!(
            en.contains("512.2 mm")
                && en.contains("42.2 mm beyond")
                && en.contains("40.5 … 470.0 mm"),
            "{en}"
        );
    }

    #[test]
    fn a_reach_gap_too_small_for_a_tenth_is_written_finer() {
        let message = |wrist_distance_mm: f64| {
            Refusal::Unreachable {
                wrist_distance_mm,
                min_reach_mm: 60.0,
                max_reach_mm: 380.0,
            }
            .message(Lang::En)
        };
        for (wrist_distance_mm, expected) in [
            (
                380.1,
                "380.1 mm from the shoulder (J2's axis), 0.1 mm beyond",
            ),
            (
                380.04,
                "380.0400 mm from the shoulder (J2's axis), 0.0400 mm beyond",
            ),
            (
                380.000_000_02,
                "380.0000 mm from the shoulder (J2's axis), 2.0e-8 mm beyond",
            ),
            (
                59.95,
                "59.9500 mm from the shoulder (J2's axis), 0.0500 mm inside",
            ),
            (
                12.0,
                "12.0 mm from the shoulder (J2's axis), 48.0 mm inside its minimum reach",
            ),
        ] {
            let text = message(wrist_distance_mm);
            assert!(text.contains(expected), "{wrist_distance_mm}: {text}");
        }
    }
}
