//! The page edge: every value `window.teachbox` hands to the page is one of these Rust types,
//! serialised once per call (`state()`, `config()`, `frameStats()`); the TypeScript declarations
//! in `web/types/teachbox.d.ts` are generated from them (ts-rs, in this crate's unit tests; a test
//! fails when the committed file is stale) and the page's JavaScript is type-checked against them.
//!
//! Everything the page must know to offer valid input comes from here as data — joint ranges,
//! step choices and bounds, override and tool-length ranges, the longest position name, the
//! jog keys, modes, languages and views — so no limit is written twice.

use crate::kinematics::{JOINT_COUNT, JointLimits};
use crate::motion::{MAX_OVERRIDE_PERCENT, MIN_OVERRIDE_PERCENT};
use crate::refusal::Lang;
use crate::teachbox::{
    HOME_NAME, MAX_NAME_CHARS, MAX_POSITIONS, MAX_STEP, MAX_TOOL_MM, Mode, STEP_CHOICES,
    TeachboxConfig, UiState,
};
use serde::Serialize;

named_enum! {
    /// The 3D view's camera presets (the renderer's `ViewPreset`).
    pub enum View {
        /// Oblique view from front-right and above: the default.
        Perspective = "perspective",
        /// Looking down −z: where p⁰ and a⁰ read best.
        Top = "top",
        /// Looking along +y: the x–z plane.
        Front = "front",
        /// Looking along −x: the y–z plane.
        Side = "side",
    }
}

named_enum! {
    /// The GPU path the page runs on.
    pub enum Backend {
        Webgpu = "webgpu",
        Webgl2 = "webgl2",
    }
}

/// Screen positions of the HTML overlay, canvas pixels; `None` when behind the camera (or, for
/// the Δ label, when no Δ overlay is shown). The renderer projects in f32; the values are the
/// f32 results widened to f64 (so JSON carries them as the page always saw them).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct Overlay {
    pub delta_label_px: Option<[f64; 2]>,
    pub tcp_px: Option<[f64; 2]>,
    /// The top-view inset (x, y, width, height; `None` when there is none), for its caption.
    pub inset_px: Option<[f64; 4]>,
    /// Where the base's +x and +y point in that inset: unit vectors in screen pixels (x right,
    /// y down), for the compass the page draws in its corner (the inset is a close-up around p⁰
    /// without the base's own axes).
    pub inset_axes: Option<[[f64; 2]; 2]>,
    /// Where the tips of the BKS axes x, y, z are drawn (each `None` when behind the camera),
    /// for their letters: in the top view the tool's n, o, a arrows share the axes' colours.
    pub base_axes_px: [Option<[f64; 2]>; 3],
}

/// `state()`: the pendant state plus what only the adapter knows.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct PageState {
    #[serde(flatten)]
    #[cfg_attr(all(test, not(target_arch = "wasm32")), ts(flatten))]
    pub ui: UiState,
    pub backend: Backend,
    /// The 3D view's GPU device (or WebGL2 context) is lost and being re-created: nothing is
    /// drawn meanwhile; the pendant and the arm go on (the page says so while it lasts).
    pub view_lost: bool,
    /// The recovery of a lost view stopped after repeated failures (`view_lost` stays true):
    /// the page says so once, and that a reload tries again.
    pub view_gave_up: bool,
    pub overlay: Overlay,
    /// Slow motion: simulated seconds per real second (1 = real time; `setTimeScale`).
    pub time_scale: f64,
}

/// `frameState()`: what the page reads every frame — `state()`, except that the two large parts
/// that rarely change are sent only when they changed since the previous `frameState()` call
/// (the first call sends them): `positions` (up to 629, each with its Movemaster pose) and
/// `program.lines`. When a flag is false its list is empty and the page keeps the one it has. So
/// a frame's cost does not grow with the stored positions or the program's length.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct FrameState {
    #[serde(flatten)]
    #[cfg_attr(all(test, not(target_arch = "wasm32")), ts(flatten))]
    pub page: PageState,
    /// `positions` is the present list (else empty: unchanged).
    pub positions_changed: bool,
    /// `program.lines` is the present program (else empty: unchanged).
    pub program_changed: bool,
}

/// One entry of `situations()`: a teaching situation's script name and its titles.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct SituationInfo {
    pub name: crate::situations::SituationName,
    pub title_de: String,
    pub title_en: String,
}

impl SituationInfo {
    /// Every situation, in menu order.
    pub fn all() -> Vec<Self> {
        crate::situations::SITUATIONS
            .iter()
            .map(|s| Self {
                name: s.name,
                title_de: s.title_de.to_string(),
                title_en: s.title_en.to_string(),
            })
            .collect()
    }
}

/// An inclusive range `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct Range {
    pub min: f64,
    pub max: f64,
}

/// `config()`: the fixed facts the page builds its controls from.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct PageConfig {
    /// Number of joints (θ1…θ5).
    pub joint_count: usize,
    /// Per joint, the range in degrees as configured.
    pub joint_ranges_deg: Vec<Range>,
    /// The built-in home position, degrees, and its reserved name.
    pub home_deg: [f64; JOINT_COUNT],
    pub home_name: String,
    /// The step buttons (mm in XYZ mode, degrees in joint mode).
    pub step_choices: Vec<f64>,
    /// A step is greater than 0 and at most this (mm or degrees).
    pub step_max: f64,
    /// The speed override, percent.
    pub override_percent: Range,
    /// The tool length d5 is greater than 0 and at most this, mm.
    pub tool_max_mm: f64,
    /// The RM-501's own tool length (the pendant starts with it), mm.
    pub tool_default_mm: f64,
    /// The longest position name, characters.
    pub name_max_chars: usize,
    /// The most stored positions: their numbers are 1 … max_positions (home is built in, no number).
    pub max_positions: usize,
    /// Every jog key as `jog()` takes it: `x+ x- y+ y- z+ z-`, `j1+ j1- … j5+ j5-`, then the
    /// pose keys `p+ p- r+ r- t+ t-`.
    pub jog_keys: Vec<String>,
    pub modes: Vec<Mode>,
    pub languages: Vec<Lang>,
    pub views: Vec<View>,
    /// `setCorrection`'s choices.
    pub correction_policies: Vec<crate::correction::CorrectionPolicy>,
    /// `setTableClearance`'s range, mm.
    pub table_clearance_mm: Range,
    /// `setTimeScale`'s range (slow motion: 1 = real time).
    pub time_scale: Range,
}

/// The slowest slow motion the page offers (1/20 of real time).
pub const MIN_TIME_SCALE: f64 = 0.05;

impl PageConfig {
    /// The page's facts of a teachbox configured with `config`.
    pub fn new(config: &TeachboxConfig) -> Self {
        let limits: &JointLimits = &config.robot.limits;
        let axes = crate::correction::Axis::ALL
            .iter()
            .map(|a| a.name().to_string());
        let joints = (1..=JOINT_COUNT).map(|j| format!("j{j}"));
        let poses = crate::pose_jog::PoseKey::ALL
            .iter()
            .map(|p| p.name().to_string());
        let jog_keys = axes
            .chain(joints)
            .chain(poses)
            .flat_map(|key| [format!("{key}+"), format!("{key}-")])
            .collect();
        Self {
            joint_count: JOINT_COUNT,
            joint_ranges_deg: (0..JOINT_COUNT)
                .map(|i| {
                    let [min, max] = limits.range_deg(i);
                    Range { min, max }
                })
                .collect(),
            home_deg: config.home.deg(),
            home_name: HOME_NAME.to_string(),
            step_choices: STEP_CHOICES.to_vec(),
            step_max: MAX_STEP,
            override_percent: Range {
                min: MIN_OVERRIDE_PERCENT,
                max: MAX_OVERRIDE_PERCENT,
            },
            tool_max_mm: MAX_TOOL_MM,
            tool_default_mm: crate::kinematics::Geometry::default().tool_mm,
            name_max_chars: MAX_NAME_CHARS,
            max_positions: MAX_POSITIONS,
            jog_keys,
            modes: Mode::ALL.to_vec(),
            languages: Lang::ALL.to_vec(),
            views: View::ALL.to_vec(),
            correction_policies: crate::correction::CorrectionPolicy::ALL.to_vec(),
            table_clearance_mm: Range {
                min: 0.0,
                max: crate::workspace::MAX_TABLE_CLEARANCE_MM,
            },
            time_scale: Range {
                min: MIN_TIME_SCALE,
                max: 1.0,
            },
        }
    }
}

/// One error of a program the core would refuse (`programErrors(lines)`), for the program panel
/// to write at its line: every error, not only the three a refusal's sentence names.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct ProgramErrorReport {
    /// The program's own line number, when the row has one that reads.
    pub line: Option<u32>,
    /// 0-based row of the lines given.
    pub row: usize,
    /// 1-based column, in characters of the row.
    pub column: usize,
    /// The whole message in the page's language ("Zeile 30, Spalte 4: …").
    pub message: String,
    /// What is wrong, without the place ("unbekannter Befehl „MOV“ …"): for a page that writes
    /// the place itself (its field holds the command without the line number).
    pub reason: String,
}

impl ProgramErrorReport {
    /// Every error of `lines` as a program (line and structure errors, in row order, at most
    /// [`crate::program::MAX_LINE_ERRORS`]); empty when the core would take it.
    pub fn of_lines<S: AsRef<str>>(lines: &[S], lang: Lang) -> Vec<Self> {
        match crate::program::Program::from_lines(lines) {
            Ok(_) => Vec::new(),
            Err(errors) => errors.iter().map(|error| Self::of(error, lang)).collect(),
        }
    }

    /// The error of one line as it is typed (its commands and arguments; the program's
    /// structure is not checked), or `None` when it reads.
    pub fn of_line(text: &str, lang: Lang) -> Option<Self> {
        crate::program::parse_line(text)
            .err()
            .map(|error| Self::of(&error, lang))
    }

    fn of(error: &crate::program::LineError, lang: Lang) -> Self {
        Self {
            line: error.line,
            row: error.row,
            column: error.column,
            message: error.message(lang),
            reason: error.kind.sentence(lang),
        }
    }
}

/// `frameStats()`: CPU time per frame over the last 600 frames, milliseconds: the whole `frame()`
/// call (`median_ms`, `p99_ms`, `max_ms`), its core share (`update_*`: step, snapshot, scene
/// input) and its GPU share (`draw_*`: instances, encode, submit, present); the handle's time in
/// `state()`/`frameState()` (`state_*`: building, serialising and parsing the object); and what
/// the page reports of its whole frame callback with `recordPageFrame(ms)` (`page_*`: `frame()`,
/// the state read and every readout redraw — everything the page does per frame).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Default)]
#[cfg_attr(all(test, not(target_arch = "wasm32")), derive(ts_rs::TS))]
pub struct FrameStatsReport {
    /// Frames measured since the handle was created (or the last reset).
    #[cfg_attr(all(test, not(target_arch = "wasm32")), ts(type = "number"))]
    pub frames: u64,
    pub median_ms: f64,
    pub p99_ms: f64,
    pub max_ms: f64,
    pub update_median_ms: f64,
    pub update_p99_ms: f64,
    pub draw_median_ms: f64,
    pub draw_p99_ms: f64,
    pub state_median_ms: f64,
    pub state_p99_ms: f64,
    /// Page frames reported with `recordPageFrame` (0: the page reports none).
    #[cfg_attr(all(test, not(target_arch = "wasm32")), ts(type = "number"))]
    pub page_frames: u64,
    pub page_median_ms: f64,
    pub page_p99_ms: f64,
    pub page_max_ms: f64,
    /// Frames that drew nothing (surface timeout/outdated, or no GPU during a recovery).
    #[cfg_attr(all(test, not(target_arch = "wasm32")), ts(type = "number"))]
    pub skipped_frames: u64,
    /// GPU re-creations after a device or context loss.
    pub recoveries: u32,
}

#[cfg(test)]
mod tests {
    use super::*;
    #[cfg(target_arch = "wasm32")]
    use wasm_bindgen_test::wasm_bindgen_test as test;

    #[test]
    fn program_errors_name_every_line_with_its_place() {
        assert!(ProgramErrorReport::of_lines(&["10 NT", "20 MO 1", "30 ED"], Lang::En).is_empty());
        let errors = ProgramErrorReport::of_lines(
            &[
                "10 MO x",
                "20 GT 999",
                "30 XX",
                "40 MO 1",
                "50 MJ 1,2",
                "60 ED",
            ],
            Lang::De,
        );
        let places: Vec<_> = errors.iter().map(|e| (e.line, e.row)).collect();
        assert_eq!(
            places,
            [(Some(10), 0), (Some(20), 1), (Some(30), 2), (Some(50), 4)],
            "{errors:?}"
        );
        assert_eq!(errors[0].column, 7);
        assert!(
            errors[0].message.starts_with("Zeile 10, Spalte 7: "),
            "{errors:?}"
        );
        assert!(errors[1].message.contains("999"), "{errors:?}");
        // More than the three a refusal's sentence names.
        assert!(errors.len() > 3);
        for error in &errors {
            assert!(
                error.message.ends_with(&format!(": {}", error.reason)),
                "{error:?}"
            );
        }
        // One line as typed: its own error, and no structure check (a GT alone is fine).
        let typed = ProgramErrorReport::of_line("35 MOV 3", Lang::De).expect("an error");
        assert_eq!((typed.line, typed.column), (Some(35), 4));
        assert!(typed.reason.contains("MOV"), "{typed:?}");
        assert_eq!(ProgramErrorReport::of_line("20 GT 999", Lang::En), None);
    }
}

/// The TypeScript declarations of the page edge, generated from the types above.
#[cfg(all(test, not(target_arch = "wasm32")))]
mod typescript {
    use super::*;
    use crate::correction::{Axis, CorrectionCase, CorrectionReport};
    use crate::kinematics::{Elbow, IkKind, IkKindTask, WaistBranch};
    use crate::movemaster::{Gripper, MovemasterPose};
    use crate::runner::{ProgramStatus, WhereReport};
    use crate::teachbox::{
        IkReport, JogKey, LoopReport, MotionPhase, MoveOrigin, PlanReport, PositionReport,
        ProgramLineReport, ProgramReport, ProjectionReport, StepUnit,
    };
    use ts_rs::{Config, TS};

    /// Where the declarations live, relative to this crate.
    const PATH: &str = "web/types/teachbox.d.ts";

    fn declarations() -> String {
        let cfg = Config::new();
        let decls = [
            PageState::decl(&cfg),
            FrameState::decl(&cfg),
            UiState::decl(&cfg),
            Overlay::decl(&cfg),
            Backend::decl(&cfg),
            PageConfig::decl(&cfg),
            Range::decl(&cfg),
            FrameStatsReport::decl(&cfg),
            View::decl(&cfg),
            Mode::decl(&cfg),
            StepUnit::decl(&cfg),
            Lang::decl(&cfg),
            MotionPhase::decl(&cfg),
            CorrectionReport::decl(&cfg),
            CorrectionCase::decl(&cfg),
            IkReport::decl(&cfg),
            IkKind::decl(&cfg),
            IkKindTask::decl(&cfg),
            WaistBranch::decl(&cfg),
            Elbow::decl(&cfg),
            ProjectionReport::decl(&cfg),
            PlanReport::decl(&cfg),
            MoveOrigin::decl(&cfg),
            JogKey::decl(&cfg),
            Axis::decl(&cfg),
            PositionReport::decl(&cfg),
            MovemasterPose::decl(&cfg),
            ProgramReport::decl(&cfg),
            ProgramLineReport::decl(&cfg),
            LoopReport::decl(&cfg),
            ProgramStatus::decl(&cfg),
            WhereReport::decl(&cfg),
            Gripper::decl(&cfg),
            crate::pose_jog::PoseKey::decl(&cfg),
            crate::teachbox::CorrectionState::decl(&cfg),
            crate::teachbox::ComparisonReport::decl(&cfg),
            crate::teachbox::SituationReport::decl(&cfg),
            crate::correction::CorrectionPolicy::decl(&cfg),
            crate::situations::SituationName::decl(&cfg),
            SituationInfo::decl(&cfg),
            crate::computation::ComputationReport::decl(&cfg),
            crate::computation::ComputationStep::decl(&cfg),
            ProgramErrorReport::decl(&cfg),
        ];
        let mut out = String::from(
            "// Generated from the Rust types of the page edge (rm501_teachbox::page, ts-rs) by\n\
             // `cargo test -p rm501-teachbox --lib typescript` with RM501_BLESS_TYPES=1. Do not edit.\n\n",
        );
        for decl in decls {
            out.push_str("export ");
            out.push_str(&decl);
            out.push_str("\n\n");
        }
        out.truncate(out.trim_end().len());
        out.push('\n');
        out
    }

    /// The committed declarations are what the types say (`RM501_BLESS_TYPES=1` rewrites them).
    #[test]
    fn typescript_declarations_are_current() {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(PATH);
        let generated = declarations();
        if std::env::var_os("RM501_BLESS_TYPES").is_some() {
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(&path, &generated).unwrap();
            return;
        }
        let committed = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            committed == generated,
            "{PATH} is stale: run RM501_BLESS_TYPES=1 cargo test -p rm501-teachbox --lib typescript"
        );
    }
}
