// Generated from the Rust types of the page edge (rm501_teachbox::page, ts-rs) by
// `cargo test -p rm501-teachbox --lib typescript` with RM501_BLESS_TYPES=1. Do not edit.

export type PageState = { backend: Backend, 
/**
 * The 3D view's GPU device (or WebGL2 context) is lost and being re-created: nothing is
 * drawn meanwhile; the pendant and the arm go on (the page says so while it lasts).
 */
view_lost: boolean, 
/**
 * The recovery of a lost view stopped after repeated failures (`view_lost` stays true):
 * the page says so once, and that a reload tries again.
 */
view_gave_up: boolean, overlay: Overlay, 
/**
 * Slow motion: simulated seconds per real second (1 = real time; `setTimeScale`).
 */
time_scale: number, mode: Mode, joints_deg: [number, number, number, number, number], tcp_mm: [number, number, number], 
/**
 * The pose as 3×4 rows `[[nx,ox,ax,px],[ny,oy,ay,py],[nz,oz,az,pz]]`.
 */
frame: [[number, number, number, number], [number, number, number, number], [number, number, number, number]], degeneracy_residual_mm: number, moving: boolean, 
/**
 * A hold-to-jog key is held (after the release the arm brakes with `moving` still set).
 */
holding: boolean, 
/**
 * A command waits behind the running move or the braking hold.
 */
waiting: boolean, 
/**
 * Where the motion state machine is.
 */
motion_phase: MotionPhase, step: number, step_unit: StepUnit, override_percent: number, lang: Lang, tool_mm: number, 
/**
 * Joint ranges, [min, max] in degrees per joint.
 */
limits_deg: [[number, number], [number, number], [number, number], [number, number], [number, number]], 
/**
 * The Δ correction of the last XYZ jog (kept after later moves: see `correction_current`),
 * or the would-be one of a refused XYZ jog (`refused: true`).
 */
correction: CorrectionState | null, 
/**
 * Which Δ XYZ step jogs apply (`setCorrection`).
 */
correction_policy: CorrectionPolicy, 
/**
 * The second arm of the literal ↔ corrected comparison (`setComparison(true)`).
 */
comparison: ComparisonReport | null, 
/**
 * The teaching situation set up last, with its armed jog (`jog(state().situation.jog)`).
 */
situation: SituationReport | null, 
/**
 * The table clearance, mm: the TCP and the wrist keep z ≥ this in every move.
 */
table_clearance_mm: number, 
/**
 * `correction` belongs to the running or last move (an XYZ jog or hold): the Δ overlay is
 * drawn; otherwise it is the last XYZ jog's, shown as such.
 */
correction_current: boolean, ik: IkReport | null, plan: PlanReport | null, 
/**
 * The status message when it is a refusal.
 */
error: string | null, 
/**
 * The status message (a refusal, a note, or the end of a move).
 */
message: string | null, positions: Array<PositionReport>, program: ProgramReport, gripper: Gripper, 
/**
 * 1 = open … 0 = closed (animated).
 */
gripper_opening: number, 
/**
 * Program edits and position changes that can be undone, and redone.
 */
undo_depth: number, redo_depth: number, };

export type FrameState = { 
/**
 * `positions` is the present list (else empty: unchanged).
 */
positions_changed: boolean, 
/**
 * `program.lines` is the present program (else empty: unchanged).
 */
program_changed: boolean, backend: Backend, 
/**
 * The 3D view's GPU device (or WebGL2 context) is lost and being re-created: nothing is
 * drawn meanwhile; the pendant and the arm go on (the page says so while it lasts).
 */
view_lost: boolean, 
/**
 * The recovery of a lost view stopped after repeated failures (`view_lost` stays true):
 * the page says so once, and that a reload tries again.
 */
view_gave_up: boolean, overlay: Overlay, 
/**
 * Slow motion: simulated seconds per real second (1 = real time; `setTimeScale`).
 */
time_scale: number, mode: Mode, joints_deg: [number, number, number, number, number], tcp_mm: [number, number, number], 
/**
 * The pose as 3×4 rows `[[nx,ox,ax,px],[ny,oy,ay,py],[nz,oz,az,pz]]`.
 */
frame: [[number, number, number, number], [number, number, number, number], [number, number, number, number]], degeneracy_residual_mm: number, moving: boolean, 
/**
 * A hold-to-jog key is held (after the release the arm brakes with `moving` still set).
 */
holding: boolean, 
/**
 * A command waits behind the running move or the braking hold.
 */
waiting: boolean, 
/**
 * Where the motion state machine is.
 */
motion_phase: MotionPhase, step: number, step_unit: StepUnit, override_percent: number, lang: Lang, tool_mm: number, 
/**
 * Joint ranges, [min, max] in degrees per joint.
 */
limits_deg: [[number, number], [number, number], [number, number], [number, number], [number, number]], 
/**
 * The Δ correction of the last XYZ jog (kept after later moves: see `correction_current`),
 * or the would-be one of a refused XYZ jog (`refused: true`).
 */
correction: CorrectionState | null, 
/**
 * Which Δ XYZ step jogs apply (`setCorrection`).
 */
correction_policy: CorrectionPolicy, 
/**
 * The second arm of the literal ↔ corrected comparison (`setComparison(true)`).
 */
comparison: ComparisonReport | null, 
/**
 * The teaching situation set up last, with its armed jog (`jog(state().situation.jog)`).
 */
situation: SituationReport | null, 
/**
 * The table clearance, mm: the TCP and the wrist keep z ≥ this in every move.
 */
table_clearance_mm: number, 
/**
 * `correction` belongs to the running or last move (an XYZ jog or hold): the Δ overlay is
 * drawn; otherwise it is the last XYZ jog's, shown as such.
 */
correction_current: boolean, ik: IkReport | null, plan: PlanReport | null, 
/**
 * The status message when it is a refusal.
 */
error: string | null, 
/**
 * The status message (a refusal, a note, or the end of a move).
 */
message: string | null, positions: Array<PositionReport>, program: ProgramReport, gripper: Gripper, 
/**
 * 1 = open … 0 = closed (animated).
 */
gripper_opening: number, 
/**
 * Program edits and position changes that can be undone, and redone.
 */
undo_depth: number, redo_depth: number, };

export type UiState = { mode: Mode, joints_deg: [number, number, number, number, number], tcp_mm: [number, number, number], 
/**
 * The pose as 3×4 rows `[[nx,ox,ax,px],[ny,oy,ay,py],[nz,oz,az,pz]]`.
 */
frame: [[number, number, number, number], [number, number, number, number], [number, number, number, number]], degeneracy_residual_mm: number, moving: boolean, 
/**
 * A hold-to-jog key is held (after the release the arm brakes with `moving` still set).
 */
holding: boolean, 
/**
 * A command waits behind the running move or the braking hold.
 */
waiting: boolean, 
/**
 * Where the motion state machine is.
 */
motion_phase: MotionPhase, step: number, step_unit: StepUnit, override_percent: number, lang: Lang, tool_mm: number, 
/**
 * Joint ranges, [min, max] in degrees per joint.
 */
limits_deg: [[number, number], [number, number], [number, number], [number, number], [number, number]], 
/**
 * The Δ correction of the last XYZ jog (kept after later moves: see `correction_current`),
 * or the would-be one of a refused XYZ jog (`refused: true`).
 */
correction: CorrectionState | null, 
/**
 * Which Δ XYZ step jogs apply (`setCorrection`).
 */
correction_policy: CorrectionPolicy, 
/**
 * The second arm of the literal ↔ corrected comparison (`setComparison(true)`).
 */
comparison: ComparisonReport | null, 
/**
 * The teaching situation set up last, with its armed jog (`jog(state().situation.jog)`).
 */
situation: SituationReport | null, 
/**
 * The table clearance, mm: the TCP and the wrist keep z ≥ this in every move.
 */
table_clearance_mm: number, 
/**
 * `correction` belongs to the running or last move (an XYZ jog or hold): the Δ overlay is
 * drawn; otherwise it is the last XYZ jog's, shown as such.
 */
correction_current: boolean, ik: IkReport | null, plan: PlanReport | null, 
/**
 * The status message when it is a refusal.
 */
error: string | null, 
/**
 * The status message (a refusal, a note, or the end of a move).
 */
message: string | null, positions: Array<PositionReport>, program: ProgramReport, gripper: Gripper, 
/**
 * 1 = open … 0 = closed (animated).
 */
gripper_opening: number, 
/**
 * Program edits and position changes that can be undone, and redone.
 */
undo_depth: number, redo_depth: number, };

export type Overlay = { delta_label_px: [number, number] | null, tcp_px: [number, number] | null, 
/**
 * The top-view inset (x, y, width, height; `None` when there is none), for its caption.
 */
inset_px: [number, number, number, number] | null, 
/**
 * Where the base's +x and +y point in that inset: unit vectors in screen pixels (x right,
 * y down), for the compass the page draws in its corner (the inset is a close-up around p⁰
 * without the base's own axes).
 */
inset_axes: [[number, number], [number, number]] | null, 
/**
 * Where the tips of the BKS axes x, y, z are drawn (each `None` when behind the camera),
 * for their letters: in the top view the tool's n, o, a arrows share the axes' colours.
 */
base_axes_px: [[number, number] | null, [number, number] | null, [number, number] | null], };

export type Backend = "webgpu" | "webgl2";

export type PageConfig = { 
/**
 * Number of joints (θ1…θ5).
 */
joint_count: number, 
/**
 * Per joint, the range in degrees as configured.
 */
joint_ranges_deg: Array<Range>, 
/**
 * The built-in home position, degrees, and its reserved name.
 */
home_deg: [number, number, number, number, number], home_name: string, 
/**
 * The step buttons (mm in XYZ mode, degrees in joint mode).
 */
step_choices: Array<number>, 
/**
 * A step is greater than 0 and at most this (mm or degrees).
 */
step_max: number, 
/**
 * The speed override, percent.
 */
override_percent: Range, 
/**
 * The tool length d5 is greater than 0 and at most this, mm.
 */
tool_max_mm: number, 
/**
 * The RM-501's own tool length (the pendant starts with it), mm.
 */
tool_default_mm: number, 
/**
 * The longest position name, characters.
 */
name_max_chars: number, 
/**
 * The most stored positions: their numbers are 1 … max_positions (home is built in, no number).
 */
max_positions: number, 
/**
 * Every jog key as `jog()` takes it: `x+ x- y+ y- z+ z-`, `j1+ j1- … j5+ j5-`, then the
 * pose keys `p+ p- r+ r- t+ t-`.
 */
jog_keys: Array<string>, modes: Array<Mode>, languages: Array<Lang>, views: Array<View>, 
/**
 * `setCorrection`'s choices.
 */
correction_policies: Array<CorrectionPolicy>, 
/**
 * `setTableClearance`'s range, mm.
 */
table_clearance_mm: Range, 
/**
 * `setTimeScale`'s range (slow motion: 1 = real time).
 */
time_scale: Range, };

export type Range = { min: number, max: number, };

export type FrameStatsReport = { 
/**
 * Frames measured since the handle was created (or the last reset).
 */
frames: number, median_ms: number, p99_ms: number, max_ms: number, update_median_ms: number, update_p99_ms: number, draw_median_ms: number, draw_p99_ms: number, state_median_ms: number, state_p99_ms: number, 
/**
 * Page frames reported with `recordPageFrame` (0: the page reports none).
 */
page_frames: number, page_median_ms: number, page_p99_ms: number, page_max_ms: number, 
/**
 * Frames that drew nothing (surface timeout/outdated, or no GPU during a recovery).
 */
skipped_frames: number, 
/**
 * GPU re-creations after a device or context loss.
 */
recoveries: number, };

export type View = "perspective" | "top" | "front" | "side";

export type Mode = "joint" | "xyz" | "tool";

export type StepUnit = "deg" | "mm";

export type Lang = "de" | "en";

export type MotionPhase = "idle" | "moving" | "holding" | "braking";

export type CorrectionReport = { alpha_deg: number | null, alpha_prime_deg: number | null, delta_literal_deg: number | null, delta_deg: number, case: CorrectionCase, policy: CorrectionPolicy, p0_new_mm: [number, number], a0_uncorrected: [number, number], a0_corrected: [number, number], frame_from: [[number, number, number, number], [number, number, number, number], [number, number, number, number]], frame_uncorrected: [[number, number, number, number], [number, number, number, number], [number, number, number, number]], frame_target: [[number, number, number, number], [number, number, number, number], [number, number, number, number]], 
/**
 * (row, column), 0-based, of the six elements that Rz(Δ) changes.
 */
changed_elements: [[number, number], [number, number], [number, number], [number, number], [number, number], [number, number]], residual_uncorrected_mm: number, residual_target_mm: number, };

export type CorrectionCase = "normal" | "antiparallel" | "tool_vertical" | "on_axis";

export type IkReport = { kind: IkKind, 
/**
 * The kind as the task's Ada type spells it (`REDUKTIONSLUESUNG` is the task's spelling of
 * REDUKTIONSLÖSUNG, i.e. REDUKTIONSLOESUNG).
 */
kind_task: IkKindTask, solutions_deg: Array<[number, number, number, number, number]>, within_limits: Array<boolean>, 
/**
 * Per solution: out of range by a rounding amount and moved onto the bound.
 */
settled: Array<boolean>, 
/**
 * Per solution: the waist branch and the elbow.
 */
branches: Array<WaistBranch>, elbows: Array<Elbow>, 
/**
 * Per solution: the first limit it violates, as a sentence in the report's language.
 */
violations: Array<string | null>, 
/**
 * Why there is no in-range solution, a sentence in the report's language.
 */
reason: string | null, 
/**
 * How far the solved frame is from the frame asked for.
 */
projection: ProjectionReport, 
/**
 * The index in `solutions_deg` of the solution the running or last move took, `null` when
 * none is (the CLI prints no move, and no `chosen`).
 */
chosen: number | null, };

export type IkKind = "none" | "one" | "two" | "reduction";

export type IkKindTask = "KEINE_LOESUNG" | "EINE_LOESUNG" | "ZWEI_LOESUNGEN" | "REDUKTIONSLUESUNG";

export type WaistBranch = "front" | "back";

export type Elbow = "down" | "up";

export type ProjectionReport = { orthonormality_deviation: number, degeneracy_residual_mm: number, degeneracy_angle_deg: number, position_change_mm: number, rotation_change: number, reach_gap_mm: number, reduced: boolean, position_precision_mm: number, rotation_precision: number, };

export type PlanReport = { origin: MoveOrigin, start_deg: [number, number, number, number, number], target_deg: [number, number, number, number, number], duration_secs: number, elapsed_secs: number, 
/**
 * s(t) ∈ [0, 1].
 */
progress: number, leading_joint: number | null, finished: boolean, 
/**
 * Halted by the emergency stop (then `samples` end at `elapsed_secs`).
 */
stopped: boolean, 
/**
 * Joint angles over time for the plot: [t_secs, θ1…θ5 in degrees] rows.
 */
samples: Array<[number, number, number, number, number, number]>, };

export type MoveOrigin = { "kind": "jog", key: JogKey, sign: number, step: number, } | { "kind": "hold", key: JogKey, sign: number, } | { "kind": "home" } | { "kind": "move_to" } | { "kind": "go_to", number: number, name: string | null, } | { "kind": "program", line: number, } | { "kind": "situation", name: SituationName, };

export type JogKey = { "joint": number } | { "axis": Axis } | { "pose": PoseKey };

export type Axis = "x" | "y" | "z";

export type PositionReport = { number: number, name: string | null, joints_deg: [number, number, number, number, number], pose: MovemasterPose, 
/**
 * On the back waist branch (reach-over: the TCP lies behind the waist axis as θ1 faces):
 * `PD n,x,y,z,p,r` cannot express it (x, y, z, p, r take θ1 = atan2(y, x)).
 */
reach_over: boolean, };

export type MovemasterPose = { x_mm: number, y_mm: number, z_mm: number, p_deg: number, r_deg: number, };

export type ProgramReport = { lines: Array<ProgramLineReport>, 
/**
 * The line executing now or executed last.
 */
current_line: number | null, status: ProgramStatus, 
/**
 * Why the program stopped at `error_line`, in the state's language.
 */
error: string | null, 
/**
 * Why the line `error_line` could not be carried out, without a lead or the line (the
 * program panel writes it at that line): `error` is "Abgelehnt: Programm in Zeile 30
 * gestoppt: " + this.
 */
error_reason: string | null, error_line: number | null, 
/**
 * What `WH` reported: the last 100 reports of the run (`output_total` counts them all).
 */
output: Array<WhereReport>, 
/**
 * How many `WH` reports the run has made.
 */
output_total: number, loops: Array<LoopReport>, 
/**
 * Seconds left of a `TI` wait.
 */
timer_secs: number | null, 
/**
 * Lines executed in this run.
 */
executed: number, };

export type ProgramLineReport = { 
/**
 * The program's own line number.
 */
line: number, 
/**
 * The line as written.
 */
text: string, };

export type LoopReport = { 
/**
 * The `RC` line's number.
 */
line: number, 
/**
 * Passes still to run after the present one.
 */
remaining: number, };

export type ProgramStatus = "idle" | "running" | "paused" | "stopped" | "finished" | "failed";

export type WhereReport = { line: number, pose: MovemasterPose, };

export type Gripper = "open" | "closed";

export type PoseKey = "p" | "r" | "t";

export type CorrectionState = { 
/**
 * The jog was refused: these are the numbers it would have used.
 */
refused: boolean, 
/**
 * Why it was refused (the status message of then).
 */
refusal: string | null, 
/**
 * `refusal` without its lead ("Abgelehnt: "), for a place whose heading says "refused".
 */
reason: string | null, 
/**
 * What the case did, with the numbers (in the page's language).
 */
explanation: string, alpha_deg: number | null, alpha_prime_deg: number | null, delta_literal_deg: number | null, delta_deg: number, case: CorrectionCase, policy: CorrectionPolicy, p0_new_mm: [number, number], a0_uncorrected: [number, number], a0_corrected: [number, number], frame_from: [[number, number, number, number], [number, number, number, number], [number, number, number, number]], frame_uncorrected: [[number, number, number, number], [number, number, number, number], [number, number, number, number]], frame_target: [[number, number, number, number], [number, number, number, number], [number, number, number, number]], 
/**
 * (row, column), 0-based, of the six elements that Rz(Δ) changes.
 */
changed_elements: [[number, number], [number, number], [number, number], [number, number], [number, number], [number, number]], residual_uncorrected_mm: number, residual_target_mm: number, };

export type ComparisonReport = { policy: CorrectionPolicy, joints_deg: [number, number, number, number, number], following: boolean, moving: boolean, correction: CorrectionState | null, refusal: string | null, };

export type SituationReport = { name: SituationName, 
/**
 * The armed jog key, e.g. `"y+"`.
 */
jog: string, step_mm: number, title: string, 
/**
 * Two or three sentences on what the jog will show and why.
 */
explanation: string, };

export type CorrectionPolicy = "corrected" | "literal";

export type SituationName = "worked-example" | "antiparallel" | "vertical-tool" | "on-axis" | "reach-over" | "joint-limit" | "out-of-reach";

export type SituationInfo = { name: SituationName, title_de: string, title_en: string, };

export type ComputationReport = { steps: Array<ComputationStep>, markdown: string, };

export type ComputationStep = { title: string, lines: Array<string>, };

export type ProgramErrorReport = { 
/**
 * The program's own line number, when the row has one that reads.
 */
line: number | null, 
/**
 * 0-based row of the lines given.
 */
row: number, 
/**
 * 1-based column, in characters of the row.
 */
column: number, 
/**
 * The whole message in the page's language ("Zeile 30, Spalte 4: …").
 */
message: string, 
/**
 * What is wrong, without the place ("unbekannter Befehl „MOV“ …"): for a page that writes
 * the place itself (its field holds the command without the line number).
 */
reason: string, };
