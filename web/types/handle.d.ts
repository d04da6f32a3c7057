// The page's handle on the wasm module (`window.teachbox`, class `Teachbox` of
// `pkg/{webgpu,webgl}/rm501_teachbox.js`), written by hand from crates/web/src/lib.rs
// (`#[wasm_bindgen(js_name = …)]`). The data it returns is typed in ./teachbox.d.ts, which is
// generated from the Rust types: a field renamed there fails the type check of web/*.js.
//
// Every intent method returns `null` when the command was taken and otherwise the refusal, a
// sentence in the language set by `setLanguage` (the same text as `state().error`); it never
// throws. After a Rust panic (`hasPanicked()`) every method is a no-op that returns the panic
// sentence, `state()` and `config()` included: check `hasPanicked()` before reading them.

import type { Backend, ComputationReport, CorrectionPolicy, FrameState, FrameStatsReport, Gripper, Lang, Mode, PageConfig, PageState, ProgramErrorReport, SituationInfo, SituationName, View } from './teachbox';

/** `null`: done; a string: refused (the robot stays where it was), or why nothing was done. */
export type Refusal = string | null;

export interface TeachboxHandle {
  /** Advances the teachbox by the time since the last call (a gap over 2 s, or the first frame after `pauseClock()`, counts as a pause) and draws when the picture changed. */
  frame(timeMs: DOMHighResTimeStamp): Refusal;
  /** The drawing buffer's size in physical pixels (CSS size × devicePixelRatio). */
  resize(widthPx: number, heightPx: number): Refusal;

  setMode(mode: Mode): Refusal;
  /** mm in XYZ mode, degrees in joint mode; 0 < step ≤ `config().step_max`. */
  setStep(step: number): Refusal;
  /** Percent, within `config().override_percent`. */
  setOverride(percent: number): Refusal;
  setLanguage(lang: Lang): Refusal;
  /** Tool length d5 in mm, 0 < mm ≤ `config().tool_max_mm`; at rest only. */
  setTool(toolMm: number): Refusal;

  /** One step of a jog key, one of `config().jog_keys`: `x+ x- y+ y- z+ z- j1+ … j5-`. */
  jog(key: string): Refusal;
  /** Press and hold a jog key: moves until `holdStop()`. */
  holdStart(key: string): Refusal;
  /** Release the held key (the arm brakes, `motion_phase` "braking"). */
  holdStop(): Refusal;
  /** Emergency stop: halts at once and drops the waiting command. */
  stop(): Refusal;
  /** Synchronous move to `config().home_deg`. */
  home(): Refusal;
  /** Synchronous move to five joint angles, degrees (the core refuses anything else). */
  moveToJoints(jointsDeg: readonly number[]): Refusal;
  /** Sets the arm at five joint angles, degrees, without a move (at rest; limits and table checked). */
  placeAt(jointsDeg: readonly number[]): Refusal;

  /**
   * Stores the present position under `name` (a new name takes the lowest free number 1…629) or
   * as a number (`"12"`, keeping its name); at rest; at most `config().name_max_chars`.
   */
  store(name: string): Refusal;
  /** Defines a stored position from five joint angles (degrees) without moving. */
  definePosition(name: string, jointsDeg: readonly number[]): Refusal;
  /** Stores the present position as number 1…629 (`HE n`), naming it when `name` is a text. */
  storeAt(number: number, name?: string | null): Refusal;
  /** Defines position `number` from five joint angles (degrees), without moving. */
  definePositionAt(number: number, jointsDeg: readonly number[], name?: string | null): Refusal;
  /** Names position `number`; `null` or `""` removes the name. */
  renamePosition(number: number, name: string | null): Refusal;
  /** Synchronous move to a stored position: its number or its name (`"home"` is built in). */
  goTo(name: string | number): Refusal;
  /** Deletes a stored position (its number or its name). */
  delete(name: string | number): Refusal;

  /** Opens or closes the gripper (animated at the tool's tip). */
  gripper(state: Gripper): Refusal;
  /** Replaces the program (lines like `"20 MO 1"`); nothing changes when a line has an error. */
  setProgram(lines: readonly string[] | string): Refusal;
  /** Checks one program line as it is typed (line, column, what was expected); changes nothing. */
  checkLine(text: string): Refusal;
  /** One program line as typed, like `checkLine` but with its place as numbers (null: it reads); changes nothing. */
  lineError(text: string): ProgramErrorReport | string | null;
  /** Every error of these lines as a program, at its line (null: the core would take them); changes nothing. */
  programErrors(lines: readonly string[] | string): ProgramErrorReport[] | string | null;
  /** Loads a document (JSON or Movemaster listing, told apart by content); nothing changes on error. */
  loadDocument(text: string): Refusal;
  /** The document (tool length, positions, program) as JSON. */
  documentJson(): string;
  /** The Movemaster listing, or `{error}` naming the positions `PD` cannot express. */
  listing(): string | { error: string };
  /** Runs the program from its first line (or goes on when paused). */
  run(): Refusal;
  /** Executes one line, then pauses. */
  stepLine(): Refusal;
  /** Pauses after the present line (a running move finishes). */
  pause(): Refusal;
  resume(): Refusal;
  /** Ends the run (the running move finishes; `stop()` halts at once). */
  stopProgram(): Refusal;
  /** Undoes the last program edit or position change. */
  undo(): Refusal;
  redo(): Refusal;
  /** Clears the status message (and the error). */
  clearMessage(): Refusal;
  /** Which Δ XYZ step jogs apply: "corrected" (default) or "literal" (the task's formula as written). */
  setCorrection(policy: CorrectionPolicy): Refusal;
  /** Shows or hides the second arm that carries out the same XYZ step jogs with the other policy (`state().comparison`). */
  setComparison(on: boolean): Refusal;
  /** The table clearance, mm (0…500): no move takes the TCP or the wrist below it (refusal kind `below_table`). */
  setTableClearance(mm: number): Refusal;
  /** Slow motion: simulated seconds per real second, 0.05…1 (`state().time_scale`). */
  setTimeScale(scale: number): Refusal;
  /** The teaching situations, in menu order. */
  situations(): SituationInfo[];
  /** Sets up a situation: moves there, selects XYZ mode and its step, arms its jog (`state().situation.jog`). */
  situation(name: SituationName): Refusal;
  /** The task's computation with the numbers of the last XYZ jog (or refused jog); `null` before any. */
  computation(): ComputationReport | null;

  setView(view: View): Refusal;
  /** Orbit by a drag of (dx, dy) physical pixels. */
  orbit(dxPx: number, dyPx: number): Refusal;
  /** factor > 1 brings the camera closer. */
  zoom(factor: number): Refusal;
  /** Pan by a drag of (dx, dy) physical pixels. */
  pan(dxPx: number, dyPx: number): Refusal;

  /** The fixed facts the page builds its controls and input bounds from. */
  config(): PageConfig;
  /** The whole pendant state, a fresh plain object on every call. */
  state(): PageState;
  /**
   * What the page reads every frame: `state()`, but `positions` and `program.lines` only when
   * they changed since the last call (`positions_changed`, `program_changed`; else empty).
   */
  frameState(): FrameState;
  /** The page is hidden or frozen: the next `frame()` advances nothing (no catch-up burst). */
  pauseClock(): Refusal;
  /** The page's whole frame callback took `ms` milliseconds (counted as `frameStats().page_*`). */
  recordPageFrame(ms: number): Refusal;
  /** CPU time per frame over the last 600 frames: `frame()`, the state reads, the page's callback. */
  frameStats(): FrameStatsReport;
  /** Forgets the recorded frame times. */
  resetFrameStats(): Refusal;
  /** Loses the GPU as a browser would, to exercise the recovery (tests). */
  loseDeviceForTest(): Refusal;

  /** Whether a Rust panic happened (every method is then a no-op). */
  hasPanicked(): boolean;
  readonly backend: Backend;
  /** Frees the wasm object (wasm-bindgen). */
  free(): void;
}

/** What `import('./pkg/<bundle>/rm501_teachbox.js')` gives (built with `--no-typescript`). */
export interface TeachboxModule {
  /** Fetches and instantiates the .wasm next to the module. */
  default(): Promise<unknown>;
  Teachbox: {
    /** Sets up the GPU on `canvas`; rejects with a sentence when no backend can be used. */
    create(canvas: HTMLCanvasElement): Promise<TeachboxHandle>;
  };
}

declare global {
  interface Window {
    /** The page's one handle, set once it is created (README "Scripting the page"). */
    teachbox?: TeachboxHandle;
    /** Milliseconds from navigation to the first rendered frame. */
    rm501FirstFrameMs?: number;
  }

  interface Navigator {
    /** WebGPU, where the browser offers it (TypeScript's DOM library does not declare it). */
    readonly gpu?: { requestAdapter(): Promise<object | null> };
  }
}
