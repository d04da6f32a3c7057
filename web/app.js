// @ts-check
// RM-501 Teachbox page: loads the wasm handle (WebGPU bundle, else the WebGL2 one), wires the
// pendant, the 3D view's pointer/keyboard input and the readouts, and runs the frame loop.
//
// URL parameters: `?backend=webgl2` forces the WebGL2 path (hides navigator.gpu from wgpu),
// `?backend=webgpu` allows only WebGPU; `?lang=de|en` picks the language.
// After load: `window.teachbox` is the handle (see README "Scripting the page"),
// `window.rm501FirstFrameMs` the time from navigation to the first rendered frame.

// The handle's data is typed by web/types/teachbox.d.ts (generated from the Rust types) and the
// handle itself by web/types/handle.d.ts; `cargo xtask test --lint` type-checks this file.
/** @typedef {import('./types/handle').TeachboxHandle} TeachboxHandle */
/** @typedef {import('./types/handle').TeachboxModule} TeachboxModule */
/** @typedef {import('./types/teachbox').PageState} PageState */
/** @typedef {import('./types/teachbox').ProgramErrorReport} ProgramErrorReport */
/** @typedef {import('./types/teachbox').PageConfig} PageConfig */
/** @typedef {import('./types/teachbox').Backend} Backend */
/** @typedef {import('./types/teachbox').View} View */
/** @typedef {import('./types/teachbox').Lang} Lang */
/** @typedef {import('./types/teachbox').JogKey} JogKey */
/** @typedef {import('./types/teachbox').MoveOrigin} MoveOrigin */
/** @typedef {import('./types/teachbox').MotionPhase} MotionPhase */
/** @typedef {import('./types/teachbox').PositionReport} PositionReport */
/** @typedef {import('./types/teachbox').ProjectionReport} ProjectionReport */
/** @typedef {import('./types/teachbox').ProgramReport} ProgramReport */
/** @typedef {import('./types/teachbox').ProgramLineReport} ProgramLineReport */
/** @typedef {import('./types/teachbox').MovemasterPose} MovemasterPose */
/** @typedef {import('./types/teachbox').Gripper} Gripper */
/** @typedef {import('./i18n.js').TextKey} TextKey */
/** @typedef {import('./i18n.js').Texts} Texts */

import { applyLanguage, fill, isLang, LANGS, t } from './i18n.js';
import { isPlotMode, JointPlot } from './plot.js';
import { DocumentStore } from './storage.js';
import { createHandle, errorText } from './loader.js';
import { compressDocument, decompressDocument, formatFragment, parseFragment } from './link.js';
import { registerOffline } from './offline.js';
import { JogPress } from './jog_press.js';
import { formatNumber } from './format.js';

/** Wheel zoom per pixel of wheel delta. */
const WHEEL_ZOOM_PER_PX = 0.0015;

const params = new URLSearchParams(location.search);
/** The deep link the page was opened with (web/link.js); where it and the query name the same thing, it wins. */
const openedLink = parseFragment(location.hash);
const forcedBackend = openedLink.state.backend ?? params.get('backend');
/** `?embed=1`: the 3D view alone, without the page around it (a slide, an iframe). */
const embedded = params.get('embed') === '1';
if (embedded) document.body.classList.add('embed');

/**
 * The one element `selector` names, of type `type` (a missing or different element is a bug of
 * index.html: it throws with the selector).
 * @template {Element} T
 * @param {string} selector
 * @param {new (...args: never[]) => T} type
 * @returns {T}
 */
function $as(selector, type) {
  const element = document.querySelector(selector);
  if (!(element instanceof type)) throw new Error(`index.html: no ${type.name} ${selector}`);
  return element;
}

/**
 * @param {string} selector
 * @returns {HTMLElement}
 */
const $ = (selector) => $as(selector, HTMLElement);

/**
 * @param {string} selector
 * @returns {HTMLElement[]}
 */
const $$ = (selector) => [...document.querySelectorAll(selector)].filter((e) => e instanceof HTMLElement);

/**
 * Whether `value` is one of `list` (the names the core's `config()` lists).
 * @template {string} T
 * @param {readonly T[]} list
 * @param {unknown} value
 * @returns {value is T}
 */
function oneOf(list, value) {
  return list.some((item) => item === value);
}

// ---------------------------------------------------------------------------------------------
// The handle's newer parts (issue 9: situations, the correction policy and the comparison, the
// worked computation, the table clearance, slow motion). Each is used behind a `typeof` guard, so
// the page also runs on a core without them (the controls are then hidden or disabled).

/**
 * @typedef {{ name: string, title_de: string, title_en: string }} SituationInfo
 * @typedef {{ name: string, jog: string, title?: string, explanation?: string }} SituationState
 * @typedef {{ title: string, lines: string[] }} ComputationStep
 * @typedef {{ markdown: string, steps: ComputationStep[] }} Computation
 * @typedef {{ situations?: () => SituationInfo[], situation?: (name: string) => string | null,
 *   setCorrection?: (policy: string) => string | null, setComparison?: (on: boolean) => string | null,
 *   computation?: () => Computation | null, setTableClearance?: (mm: number) => string | null,
 *   setTimeScale?: (scale: number) => string | null }} HandleExtras
 * @typedef {{ policy: string, joints_deg: number[], correction: CorrectionExtras | null, refusal: string | null }} ComparisonState
 * @typedef {{ situation?: SituationState | null, correction_policy?: string, comparison?: ComparisonState | null,
 *   table_clearance_mm?: number, time_scale?: number }} StateExtras
 * @typedef {import('./types/teachbox').CorrectionReport & { refused?: boolean, refusal?: string | null, reason?: string | null, explanation?: string }} CorrectionExtras
 */

/** @type {Map<string, SituationInfo>} the situations' titles by name (filled once the handle is there) */
const SITUATION_TITLES = new Map();

/**
 * The handle with its newer methods typed as optional.
 * @param {TeachboxHandle} handle
 * @returns {HandleExtras}
 */
function extras(handle) {
  return /** @type {HandleExtras} */ (/** @type {unknown} */ (handle));
}

/**
 * The state's newer fields, typed as optional.
 * @param {PageState} state
 * @returns {StateExtras}
 */
function stateExtras(state) {
  return /** @type {StateExtras} */ (/** @type {unknown} */ (state));
}

/**
 * The correction with its newer fields (`refused`, `refusal`).
 * @param {PageState} state
 * @returns {CorrectionExtras | null}
 */
function correctionOf(state) {
  return /** @type {CorrectionExtras | null} */ (state.correction);
}

// ---------------------------------------------------------------------------------------------
// Numbers typed by hand: the page language's decimal separator ("12,5" in German), also a point;
// anything else is refused with a message that names the field (never read as something else).

/**
 * The number `text` says, or `null`. German takes "12,5" and "12.5"; English only "12.5" (a comma
 * could be a thousands separator there). A leading + or − (also U+2212) and spaces around are fine.
 * @param {string} text
 * @param {Lang} language
 * @returns {number | null}
 */
function parseDecimal(text, language) {
  const trimmed = text.trim().replace(/\u2212/g, '-');
  if (!/^[+-]?(\d+([.,]\d*)?|[.,]\d+)$/.test(trimmed)) return null;
  if (trimmed.includes(',') && language !== 'de') return null;
  const value = Number(trimmed.replace(',', '.'));
  return Number.isFinite(value) ? value : null;
}

/**
 * A number for an input field in the page language: at most `digits` decimals and the readouts'
 * typographic minus ("−60", as beside it; `parseDecimal` reads it back, and a typed "-" too).
 * @param {number} value
 * @param {number} [digits]
 */
function fieldText(value, digits = 3) {
  const factor = 10 ** digits;
  const rounded = Math.round(value * factor) / factor;
  const text = String(Object.is(rounded, -0) ? 0 : rounded).replace('-', '\u2212');
  return lang === 'de' ? text.replace('.', ',') : text;
}

/** The field errors and the page's own refusal shown now (cleared by the next action). */
const shownFieldErrors = new Set();
/** @type {string | null} a refusal of the page itself (a field that is no number), in the status line */
let pageError = null;

/**
 * Shows (or, with `null`, hides) a field's error under it and marks the input.
 * @param {string} boxSelector
 * @param {HTMLInputElement | null} input
 * @param {string | null} message
 */
function showFieldError(boxSelector, input, message) {
  const box = $(boxSelector);
  box.hidden = message === null;
  box.textContent = message ?? '';
  if (input) input.setAttribute('aria-invalid', String(message !== null));
  if (message !== null) {
    shownFieldErrors.add(boxSelector);
    pageError = message;
  }
}

/** Hides every field error (a new action began: none of them is current any more). */
function clearFieldErrors() {
  for (const selector of shownFieldErrors) {
    const box = $(selector);
    box.hidden = true;
    box.textContent = '';
  }
  shownFieldErrors.clear();
  for (const input of $$('input[aria-invalid="true"]')) input.setAttribute('aria-invalid', 'false');
  pageError = null;
}

/**
 * Reads a typed number; on failure shows the error under the field and returns `null`.
 * @param {HTMLInputElement} input
 * @param {string} field the field's name in the message
 * @param {string} boxSelector
 * @returns {number | null}
 */
function readNumber(input, field, boxSelector) {
  const text = input.value;
  const value = parseDecimal(text, lang);
  if (value !== null) return value;
  showFieldError(boxSelector, input, text.trim() === '' ? tf('number_empty', { field }) : tf('number_invalid', { field, text: text.trim() }));
  return null;
}

let lang = initialLanguage();
applyLanguage(document, lang);
applyJointNames();

/** @returns {Lang} */
function initialLanguage() {
  const fromUrl = openedLink.state.lang ?? params.get('lang');
  if (isLang(fromUrl)) return fromUrl;
  try {
    const stored = localStorage.getItem('rm501.lang');
    if (isLang(stored)) return stored;
  } catch {
    // storage blocked: fine
  }
  return (navigator.language ?? '').toLowerCase().startsWith('en') ? 'en' : 'de';
}

function applyJointNames() {
  const names = t(lang, 'joint_names');
  for (const element of $$('[data-joint-name]')) element.textContent = names[Number(element.dataset.jointName)];
  // The joint keys show only "−" / "+": their names say the joint ("J2 Schulter minus").
  for (const button of $$('[data-jog]')) {
    const joint = /^j(\d)([+-])$/.exec(button.dataset.jog ?? '');
    if (joint) {
      button.setAttribute('aria-label', fill(t(lang, 'jog_joint_label'), {
        joint: `J${joint[1]}`, name: names[Number(joint[1]) - 1] ?? '', sign: t(lang, joint[2] === '+' ? 'jog_plus' : 'jog_minus'),
      }));
    }
    const shortcut = button.getAttribute('title');
    if (shortcut && /^(Shift\+)?[a-z0-9]$/.test(shortcut)) button.setAttribute('aria-keyshortcuts', shortcut.toUpperCase().replace('SHIFT', 'Shift'));
  }
  for (const button of $$('[data-lang-set]')) button.setAttribute('aria-pressed', String(button.dataset.langSet === lang));
  // shown while a file is dragged over the page (style.css, body.dropping::after)
  document.body.dataset.dropText = t(lang, 'drop_here');
}

// ---------------------------------------------------------------------------------------------
// Loading: WebGPU bundle when an adapter exists, else (or when it fails) the WebGL2 bundle.

/** @returns {Promise<{ handle: TeachboxHandle, canvas: HTMLCanvasElement }>} */
function createPageHandle() {
  return createHandle($as('#scene', HTMLCanvasElement), forcedBackend);
}

// ---------------------------------------------------------------------------------------------
// Formatting

/**
 * `value` with `digits` decimals in the page's language: "12,5" in German, "12.5" in English, a
 * typographic minus; "—" for no value. Shown and spoken alike.
 * @param {number | null | undefined} value
 * @param {number} digits
 * @returns {string}
 */
function fmt(value, digits) {
  return formatNumber(lang, value, digits);
}

/**
 * The inset's compass: arrows along the base's +x and +y as the inset shows them (`axes`: unit
 * vectors in screen pixels, y down), on a dark disc, 56 × 56 px with the origin in the middle.
 * @param {[[number, number], [number, number]]} axes
 * @returns {SVGSVGElement}
 */
function compassSvg(axes) {
  const ns = 'http://www.w3.org/2000/svg';
  /** @type {(tag: string, attrs: Record<string, string | number>, text?: string) => SVGElement} */
  const svgEl = (tag, attrs, text) => {
    const node = document.createElementNS(ns, tag);
    for (const [key, value] of Object.entries(attrs)) node.setAttribute(key, String(value));
    if (text !== undefined) node.textContent = text;
    return node;
  };
  const svg = /** @type {SVGSVGElement} */ (svgEl('svg', { viewBox: '-28 -28 56 56' }));
  svg.append(svgEl('circle', { class: 'disc', r: 27 }));
  const round = (/** @type {number} */ v) => Math.round(v * 10) / 10;
  axes.forEach(([dx, dy], i) => {
    const name = i === 0 ? 'x' : 'y';
    const [tipX, tipY] = [dx * 15, dy * 15];
    // The arrowhead: a triangle at the tip, 6 px long, 7 px wide.
    const [baseX, baseY] = [dx * 9, dy * 9];
    const [nx, ny] = [-dy * 3.5, dx * 3.5];
    svg.append(
      svgEl('line', { class: name, x1: 0, y1: 0, x2: round(baseX), y2: round(baseY) }),
      svgEl('polygon', { class: name, points: [[tipX, tipY], [baseX + nx, baseY + ny], [baseX - nx, baseY - ny]].map((p) => p.map(round).join(',')).join(' ') }),
      svgEl('text', { class: name, x: round(dx * 21), y: round(dy * 21) }, name));
  });
  return svg;
}

/**
 * The IK's own reason under the refusal band, unless the band says it already (a reach or
 * limit refusal is the IK's reason itself: one sentence, not two in a row).
 * @param {string | null} reason
 * @param {string} band
 */
function reasonUnlessSaid(reason, band) {
  return reason && !band.includes(reason) ? el('div', { class: 'reason', text: reason }) : null;
}

/** The step buttons' numbers in the page's language ("0,1" in German); `data-step` stays as JS writes it. */
function labelStepButtons() {
  for (const button of $$('#step-choices [data-step]')) {
    const text = button.dataset.step ?? '';
    button.textContent = lang === 'de' ? text.replace('.', ',') : text;
  }
}

/** The separator of a list of numbers: "; " in German, where the comma is the decimal separator. */
function listSeparator() {
  return lang === 'de' ? '; ' : ', ';
}

/** @type {Record<string, string | undefined>} */
const SUPERSCRIPT = { '-': '⁻', 0: '⁰', 1: '¹', 2: '²', 3: '³', 4: '⁴', 5: '⁵', 6: '⁶', 7: '⁷', 8: '⁸', 9: '⁹' };

/**
 * A small figure: 0 below 1e-12 (f64 rounding), 4 decimals from 0.01, else m·10ⁿ.
 * @param {number | null | undefined} value
 * @returns {string}
 */
function fmtExp(value) {
  if (value === null || value === undefined) return '—';
  if (Math.abs(value) < 1e-12) return '0';
  if (Math.abs(value) >= 0.01) return fmt(value, 4);
  const [mantissa, exponent] = value.toExponential(1).split('e');
  const power = String(Number(exponent)).replace(/./g, (c) => SUPERSCRIPT[c] ?? c);
  const digits = lang === 'de' ? mantissa.replace('.', ',') : mantissa;
  return `${digits.replace('-', '−')}·10${power}`;
}

/**
 * `class` and `text` set className and textContent; the others are attributes.
 * @typedef {{ class?: string, text?: string, title?: string, type?: string, role?: string, placeholder?: string,
 *   spellcheck?: string, autocomplete?: string, disabled?: string, [data: `data-${string}`]: string, [aria: `aria-${string}`]: string }} ElProps
 */

/**
 * @template {keyof HTMLElementTagNameMap} K
 * @param {K} tag
 * @param {ElProps} [props]
 * @param {...(Node | string | null | undefined)} children
 * @returns {HTMLElementTagNameMap[K]}
 */
function el(tag, props = {}, ...children) {
  const element = document.createElement(tag);
  for (const [key, value] of Object.entries(props)) {
    if (value === undefined) continue;
    if (key === 'class') element.className = value;
    else if (key === 'text') element.textContent = value;
    else element.setAttribute(key, value);
  }
  for (const child of children) if (child !== null && child !== undefined) element.append(child);
  return element;
}

/**
 * The nodes of a list without its gaps (`replaceChildren` takes no `null`).
 * @param {...(Node | string | null | undefined)} items
 * @returns {(Node | string)[]}
 */
function nodes(...items) {
  return items.filter((item) => item !== null && item !== undefined);
}

/**
 * A 3×4 frame as a 4×4 matrix S with column heads n o a p.
 * @param {HTMLElement} container
 * @param {readonly (readonly number[])[]} rows
 * @param {{ changed?: readonly (readonly [number, number])[], mark?: string }} [options]
 *   `changed`: (row, column), 0-based, marked with the class `mark`.
 */
function renderMatrix(container, rows, { changed = [], mark = 'changed' } = {}) {
  const isChanged = new Set(changed.map(([r, c]) => `${r},${c}`));
  /** @type {HTMLElement[]} */
  const cells = [];
  for (const head of ['n', 'o', 'a', 'p']) cells.push(el('span', { class: 'h', text: head }));
  rows.forEach((row, r) => {
    row.forEach((value, c) => {
      const classes = ['c'];
      if (c === 3) classes.push('p');
      if (isChanged.has(`${r},${c}`)) classes.push(mark);
      cells.push(el('span', { class: classes.join(' '), text: c === 3 ? fmt(value, 2) : fmt(value, 4) }));
    });
  });
  for (const value of ['0', '0', '0', '1']) cells.push(el('span', { class: 'c zero', text: value }));
  container.replaceChildren(...cells);
}

/**
 * A text of `i18n.js` with `{name}` placeholders filled in.
 * @param {{ [K in TextKey]: Texts[K] extends string ? K : never }[TextKey]} key
 * @param {Record<string, string | number>} values
 * @returns {string}
 */
function tf(key, values) {
  return fill(t(lang, key), values);
}

/**
 * "X", "J2", "P", "R" or "T". A move's key (`plan.origin.key`) is `{axis}`, `{joint}` with
 * `joint` 0-based (J1 is `{joint: 0}`, unlike `plan.leading_joint`, which is 1-based), or a
 * Movemaster pose key `{pose: "p" | "r" | "t"}`.
 * @param {JogKey} key
 * @returns {string}
 */
function jogKeyLabel(key) {
  if ('axis' in key) return key.axis.toUpperCase();
  if ('joint' in key) return `J${key.joint + 1}`;
  return String(/** @type {{ pose?: unknown }} */ (key).pose ?? '?').toUpperCase();
}

/**
 * The unit of a jog key's step: mm for the base axes and TOOL, degrees for joints, P and R.
 * @param {JogKey} key
 * @returns {string}
 */
function jogKeyUnit(key) {
  if ('axis' in key) return ' mm';
  if ('joint' in key) return '°';
  return /** @type {{ pose?: unknown }} */ (key).pose === 't' ? ' mm' : '°';
}

/**
 * A stored position for a sentence: "3 „pick“" or "3".
 * @param {{ number: number, name: string | null }} position
 */
function positionLabel(position) {
  const quoted = lang === 'de' ? `„${position.name}“` : `“${position.name}”`;
  return position.name ? `${position.number} ${quoted}` : String(position.number);
}

/**
 * @param {MoveOrigin} origin `plan.origin`
 * @returns {string}
 */
function originText(origin) {
  switch (origin.kind) {
    case 'jog': {
      const unit = jogKeyUnit(origin.key);
      return `${t(lang, 'origin_jog')} ${jogKeyLabel(origin.key)}${origin.sign < 0 ? '−' : '+'} ${fmt(origin.step, origin.step < 1 ? 1 : 0)}${unit}`;
    }
    case 'hold':
      return `${t(lang, 'origin_hold')} ${jogKeyLabel(origin.key)}${origin.sign < 0 ? '−' : '+'}`;
    case 'home':
      return t(lang, 'origin_home');
    case 'move_to':
      return t(lang, 'origin_move_to');
    case 'go_to':
      // number 0 is the built-in home position (it has a name, no number)
      return `${t(lang, 'origin_go_to')} ${origin.number > 0 ? `${t(lang, 'origin_position')} ` : ''}${origin.number > 0 ? positionLabel(origin) : `„${origin.name}“`}`;
    case 'program':
      return `${t(lang, 'origin_program')} ${origin.line}`;
    default: {
      // A situation set up from the menu (issue 9), or a kind newer than this page.
      const other = /** @type {{ kind?: unknown, name?: unknown }} */ (origin);
      if (other.kind === 'situation') {
        const info = SITUATION_TITLES.get(String(other.name));
        return `${t(lang, 'origin_situation')}: ${info ? (lang === 'de' ? info.title_de : info.title_en) : String(other.name)}`;
      }
      return String(other.kind ?? '');
    }
  }
}

/**
 * How far the frame solved is from the frame given (`state().ik.projection`), on one line.
 * @param {ProjectionReport} projection
 */
function projectionLine(projection) {
  /** @type {(key: 'ik_orthonormality' | 'ik_angle' | 'ik_tcp_moved' | 'ik_reach_gap', value: string) => HTMLElement} */
  const part = (key, value) => el('span', { class: 'part' }, `${t(lang, key)} `, el('b', { text: value }));
  const off = projection.position_change_mm > 1e-6 || projection.reach_gap_mm > 0 || projection.rotation_change > 1e-9;
  return el('p', { class: `projection${off ? ' off' : ''}`, title: t(lang, 'ik_frame_title') },
    `${t(lang, 'ik_frame')} ${fmtExp(projection.rotation_precision)}: `,
    part('ik_orthonormality', fmtExp(projection.orthonormality_deviation)), ' · ',
    part('ik_angle', `${fmtExp(projection.degeneracy_angle_deg)}°`), ' · ',
    part('ik_tcp_moved', `${fmtExp(projection.position_change_mm)} mm`), ' · ',
    part('ik_reach_gap', `${fmtExp(projection.reach_gap_mm)} mm`));
}

/**
 * The status flag's text per motion phase (`state().motion_phase`, the core's state machine).
 * @type {Record<MotionPhase, 'at_rest' | 'moving' | 'holding' | 'braking'>}
 */
const MOTION_TEXT = { idle: 'at_rest', moving: 'moving', holding: 'holding', braking: 'braking' };

/** @type {WeakMap<object, number>} */
const IDENTITIES = new WeakMap();
let nextIdentity = 0;

/**
 * A number that names `value` (an object) for as long as it lives: the same list handed again is
 * the same number, a new list a new one. Signatures of the large parts use it instead of their
 * JSON, so a frame does not walk 629 positions or a long program.
 * @param {object} value
 */
function identity(value) {
  let id = IDENTITIES.get(value);
  if (id === undefined) {
    id = ++nextIdentity;
    IDENTITIES.set(value, id);
  }
  return id;
}

/**
 * The page's per-frame read: `frameState()` with the positions and program lines it left out
 * (unchanged) put back from the last ones, as the same arrays.
 */
class FrameReader {
  /** @param {TeachboxHandle} handle */
  constructor(handle) {
    this.handle = handle;
    /** @type {PageState['positions']} */
    this.positions = [];
    /** @type {PageState['program']['lines']} */
    this.lines = [];
  }

  /** @returns {PageState} */
  read() {
    const frame = this.handle.frameState();
    if (frame.positions_changed) this.positions = frame.positions;
    else frame.positions = this.positions;
    if (frame.program_changed) this.lines = frame.program.lines;
    else frame.program.lines = this.lines;
    return frame;
  }
}

// ---------------------------------------------------------------------------------------------
// Readouts: each section redraws only when its signature changed.

class Readouts {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {PageConfig} config
   * @param {ProgramEditor} editor
   * @param {DocumentStore} store
   */
  constructor(canvas, config, editor, store) {
    this.canvas = canvas;
    this.config = config;
    this.editor = editor;
    this.store = store;
    /** @type {Map<string, string>} */
    this.signatures = new Map();
    this.plot = new JointPlot($as('#plot', HTMLCanvasElement));
    this.plotMode = $as('#plot-mode', HTMLSelectElement);
    this.deltaLabel = $('#delta-label');
    this.insetLabel = $('#inset-label');
    this.insetCompass = $('#inset-compass');
    /** @type {{ width: number, height: number } | null} the label's size for its text (deltaOverlay) */
    this.deltaLabelSize = null;
    /** @type {string | null} the stopped plan whose stop message is shown */
    this.stopKey = null;
    /** @type {string | null | undefined} the status message the emergency stop left */
    this.stopMessage = null;
    /** @type {TargetFields | null} the "move to" fields (set by wirePendant) */
    this.targets = null;
    /** @type {((state: PageState) => void)[]} further sections (issue 9 panels), each keeps its own signature */
    this.extra = [];
  }

  /**
   * Whether `signature` differs from the last one for `name` (then the section redraws).
   * @param {string} name
   * @param {string} signature
   */
  changed(name, signature) {
    if (this.signatures.get(name) === signature) return false;
    this.signatures.set(name, signature);
    return true;
  }

  invalidate() {
    this.signatures.clear();
  }

  /** @param {PageState} state */
  update(state) {
    this.status(state);
    this.modeAndStep(state);
    this.joints(state);
    this.pose(state);
    this.correction(state);
    this.deltaOverlay(state);
    this.insetCaption(state);
    this.axisLabels(state);
    this.ik(state);
    this.motion(state);
    this.plotView(state);
    this.positions(state);
    this.settings(state);
    this.gripper(state);
    this.movemaster(state);
    this.editor.update(state);
    this.undoRedo(state);
    this.caseChip(state);
    this.targets?.update(state);
    for (const section of this.extra) section(state);
    this.store.save(state);
  }

  /**
   * The case in force, always named at the readouts' head (the last XYZ jog's; marked when refused).
   * @param {PageState} state
   */
  caseChip(state) {
    const c = correctionOf(state);
    const refused = Boolean(c?.refused);
    if (!this.changed('case-chip', `${lang}|${c?.case}|${refused}|${state.correction_current}`)) return;
    const chip = $('#case-chip');
    chip.hidden = false;
    if (!c) {
      chip.textContent = t(lang, 'case_none');
      chip.className = 'case-chip';
      return;
    }
    const [title] = t(lang, 'cases')[c.case] ?? [c.case];
    chip.textContent = `${tf('case_chip', { case: title })}${refused ? ` · ${t(lang, 'refused_word')}` : ''}`;
    chip.className = `case-chip${c.case !== 'normal' ? ' warn' : ''}${refused ? ' refused' : ''}${state.correction_current ? '' : ' stale'}`;
    chip.title = state.correction_current ? '' : t(lang, 'correction_stale');
  }

  /**
   * Whether the arm stands after an emergency stop and nothing has happened since: the stop's
   * message is still the status (a later command replaces it).
   * @param {PageState} state
   */
  stopShown(state) {
    const plan = state.plan;
    if (!plan || !plan.stopped || state.moving) {
      this.stopMessage = null;
      return false;
    }
    const key = `${plan.start_deg}|${plan.target_deg}|${plan.duration_secs}`;
    if (this.stopKey !== key) {
      this.stopKey = key;
      this.stopMessage = state.message;
    }
    return this.stopMessage !== null && this.stopMessage !== undefined && state.message === this.stopMessage;
  }

  /** @param {PageState} state */
  status(state) {
    // The core's one status (every successful command replaces it), or the page's own refusal of a
    // field that is no number (cleared by the next action); never a copy of an older message.
    const stopped = this.stopShown(state);
    const text = pageError ?? state.error ?? state.message ?? null;
    const program = state.program;
    // Without a message, a running (or paused) program is what the pendant is doing: said so,
    // not "ready" (a TI wait or a gripper line moves no joint).
    /** @type {Partial<Record<string, 'status_program_running' | 'status_program_pausing' | 'status_program_paused' | 'status_program_finished' | 'status_program_stopped'>>} */
    const programKeys = {
      running: 'status_program_running',
      // (A pause lets the line's move finish: "hält … an" until the arm is at rest.)
      paused: state.moving && state.plan?.origin.kind === 'program' ? 'status_program_pausing' : 'status_program_paused',
      finished: 'status_program_finished',
      stopped: 'status_program_stopped',
    };
    const programKey = program.current_line !== null ? programKeys[program.status] : undefined;
    const fallback = programKey ? tf(programKey, { n: program.current_line ?? 0 }) : t(lang, 'ready');
    if (this.changed('status', `${lang}|${pageError}|${state.error}|${state.message}|${stopped}|${fallback}`)) {
      const box = $('#status');
      const error = pageError !== null || Boolean(state.error);
      box.classList.toggle('error', error);
      box.classList.toggle('estop-shown', stopped && !error);
      box.classList.toggle('note', !error && !stopped && Boolean(state.message));
      $('#status-text').textContent = text ?? fallback;
      $('#status-clear').hidden = !text;
      $('#stop-badge').hidden = !stopped;
      // A page note of a failed file stays only until the next command's outcome.
      const note = $('#file-note');
      if (!error && note.dataset.kind === 'error' && this.signatures.has('status-seen')) note.hidden = true;
      this.signatures.set('status-seen', '1');
    }
    // The core's motion phase (a released hold brakes within the joints' acceleration limits
    // before it is at rest: "braking").
    const motionKey = MOTION_TEXT[state.motion_phase] ?? 'moving';
    const running = program.status === 'running';
    if (this.changed('motion-flag', `${lang}|${motionKey}|${state.waiting}|${running}`)) {
      const flag = $('#status-motion');
      flag.textContent = `● ${t(lang, motionKey)}${state.waiting ? ` · ${t(lang, 'waiting')}` : ''}${running ? ` · ${t(lang, 'flag_program')}` : ''}`;
      flag.classList.toggle('moving', motionKey !== 'at_rest' || running);
    }
  }

  /** @param {PageState} state */
  modeAndStep(state) {
    if (this.changed('mode', `${state.mode}|${state.step}|${state.step_unit}`)) {
      for (const button of $$('[data-mode]')) button.setAttribute('aria-pressed', String(button.dataset.mode === state.mode));
      // The pose pad (X, Y, Z, P, R and TOOL) serves the XYZ and the TOOL mode.
      $('#jog-xyz').hidden = state.mode === 'joint';
      $('#jog-joint').hidden = state.mode !== 'joint';
      for (const row of $$('.tool-row')) row.classList.toggle('active', String(state.mode) === 'tool');
      $('#step-unit').textContent = state.step_unit === 'mm' ? 'mm' : '°';
      for (const button of $$('[data-step]')) {
        button.setAttribute('aria-pressed', String(Math.abs(Number(button.dataset.step) - state.step) < 1e-12));
      }
    }
  }

  /** @param {PageState} state */
  joints(state) {
    const j = state.joints_deg;
    if (this.changed('joints', j.join(','))) {
      const body = $('#joints-table tbody');
      body.replaceChildren(
        ...j.map((value, i) => el('tr', {},
          el('th', { text: `θ${i + 1}` }),
          el('td', { text: `${fmt(value, 3)}°` }),
          el('td', { class: 'limit', text: `${fmt(state.limits_deg[i][0], 0)}…${fmt(state.limits_deg[i][1], 0)}` }))),
      );
      for (const output of $$('[data-joint-angle]')) output.textContent = `${fmt(j[Number(output.dataset.jointAngle)], 2)}°`;
    }
    const p = state.tcp_mm;
    if (this.changed('tcp', p.join(','))) {
      $('#tcp-table tbody').replaceChildren(
        ...['x', 'y', 'z'].map((axis, i) => el('tr', {}, el('th', { text: `p${axis}` }), el('td', { text: `${fmt(p[i], 2)} mm` }))),
      );
    }
  }

  /** @param {PageState} state */
  pose(state) {
    if (this.changed('pose', JSON.stringify(state.frame))) {
      renderMatrix($('#matrix-now'), state.frame);
      $('#residual-now').textContent = `${fmtExp(state.degeneracy_residual_mm)} mm`;
    }
  }

  /** @param {PageState} state */
  correction(state) {
    const c = correctionOf(state);
    const extra = stateExtras(state);
    const comparison = extra.comparison ?? null;
    const policy = extra.correction_policy ?? null;
    // The core says whether the correction belongs to the running or last move.
    const stale = Boolean(c) && !state.correction_current;
    const refused = Boolean(c?.refused);
    const ik = refused ? state.ik : null;
    if (!this.changed('correction', `${lang}|${stale}|${policy}|${JSON.stringify(c)}|${JSON.stringify(comparison)}|${JSON.stringify(ik)}`)) return;
    $('#correction-none').hidden = Boolean(c);
    $('#correction-body').hidden = !c;
    $('#correction-stale').hidden = !stale;
    $('#correction-box').classList.toggle('is-stale', stale);
    $('#correction-box').classList.toggle('is-refused', refused);
    for (const button of $$('[data-correction]')) button.setAttribute('aria-pressed', String(button.dataset.correction === (policy ?? 'corrected')));
    const toggle = $as('#comparison-toggle', HTMLInputElement);
    if (document.activeElement !== toggle) toggle.checked = comparison !== null;
    const policyName = (/** @type {string | null | undefined} */ name) =>
      name === 'literal' ? t(lang, 'policy_literal') : t(lang, 'policy_corrected');
    const legend = $('#comparison-legend');
    legend.hidden = comparison === null;
    legend.textContent = comparison
      ? tf('comparison_legend', { main: policyName(policy), other: policyName(comparison.policy) })
      : '';
    const refusedBand = $('#correction-refused');
    refusedBand.hidden = !refused;
    refusedBand.replaceChildren(...(refused ? [el('b', { text: t(lang, 'refused_band') }), ' ', c?.reason ?? ''] : []));
    const failure = $('#correction-ik-failure');
    failure.hidden = !refused || !ik;
    if (refused && ik) {
      const violated = ik.violations.filter((v) => v !== null);
      const joints = [...new Set(violated.map((v) => /^J\d/.exec(v ?? '')?.[0]).filter(Boolean))];
      failure.replaceChildren(...nodes(
        el('span', {}, tf('ik_failure', { kind: `${t(lang, 'ik_kinds')[ik.kind] ?? ik.kind} (${t(lang, 'task_constant')}: ${ik.kind_task})` })),
        joints.length ? el('span', { text: ` · ${tf('ik_failure_joint', { joint: joints.join(', ') })}` }) : null,
        reasonUnlessSaid(ik.reason ?? violated[0] ?? null, c?.reason ?? '')));
    }
    if (!c) return;
    const [title, explanation] = t(lang, 'cases')[c.case] ?? [c.case, ''];
    const caseBox = $('#correction-case');
    caseBox.classList.toggle('warn', c.case !== 'normal');
    const numbers = {
      lit: c.delta_literal_deg === null ? '—' : fmt(c.delta_literal_deg, 2),
      applied: fmt(c.delta_deg, 2),
    };
    // The core's sentence for the case with the numbers of this jog, where it gives one.
    caseBox.replaceChildren(...nodes(el('b', { text: `${t(lang, 'case')}: ${title}${refused ? ` (${t(lang, 'refused_word')})` : ''}` }),
      c.explanation ?? fill(String(explanation), numbers),
      policy === 'literal' && c.case !== 'normal' && !c.explanation ? el('span', { class: 'policy-note', text: ` ${fill(t(lang, 'literal_policy_note'), numbers)}` }) : null));
    const undefinedText = lang === 'de' ? 'undefiniert (ATAN2_ERROR)' : 'undefined (ATAN2_ERROR)';
    /** @param {number | null | undefined} v */
    const angle = (v) => (v === null || v === undefined ? undefinedText : `${fmt(v, 4)}°`);
    /** @type {(k: CorrectionExtras | null) => string[]} */
    const column = (k) => (k ? [
      angle(k.alpha_deg), angle(k.alpha_prime_deg), angle(k.delta_literal_deg), `${fmt(k.delta_deg, 4)}°`,
      `${fmtExp(k.residual_uncorrected_mm)} mm`, `${fmtExp(k.residual_target_mm)} mm`,
    ] : ['—', '—', '—', '—', '—', '—']);
    /** @type {[TextKey & ('alpha' | 'alpha_prime' | 'delta_literal' | 'delta_applied' | 'delta_would' | 'residual_before' | 'residual_after'), string?][]} */
    const rows = [['alpha'], ['alpha_prime'], ['delta_literal'], [refused ? 'delta_would' : 'delta_applied', 'applied'], ['residual_before'], ['residual_after']];
    const mine = column(c);
    const theirs = comparison ? column(comparison.correction) : null;
    $('#correction-angles thead').replaceChildren(...(theirs
      ? [el('tr', {}, el('th', {}), el('th', { text: tf('main_head', { policy: policyName(policy) }) }),
        el('th', { class: 'compare', text: tf('comparison_head', { policy: policyName(comparison?.policy) }) }))]
      : []));
    $('#correction-angles tbody').replaceChildren(
      ...rows.map(([key, cls], i) => el('tr', { class: cls ?? '' },
        el('th', { text: t(lang, key) }),
        el('td', { text: mine[i] }),
        theirs ? el('td', { class: 'compare', text: theirs[i] }) : null)),
      ...(comparison?.refusal ? [el('tr', { class: 'compare-refused' },
        el('td', { text: tf('comparison_refused', { error: comparison.refusal }) }))] : []),
    );
    const refusalRow = $('#correction-angles tbody').querySelector('.compare-refused td');
    if (refusalRow instanceof HTMLTableCellElement) refusalRow.colSpan = 3;
    renderMatrix($('#matrix-from'), c.frame_from, { changed: c.changed_elements, mark: 'was-changed' });
    renderMatrix($('#matrix-target'), c.frame_target, { changed: c.changed_elements });
    renderMatrix($('#matrix-uncorrected'), c.frame_uncorrected, { changed: [[0, 3], [1, 3], [2, 3]], mark: 'was-changed' });
  }

  /** @param {PageState} state */
  deltaOverlay(state) {
    const c = state.correction;
    const at = state.overlay?.delta_label_px;
    const show = c !== null && at != null && state.correction_current;
    const scale = this.canvas.width > 0 ? this.canvas.clientWidth / this.canvas.width : 1;
    const x = show ? Math.round(at[0] * scale) : 0;
    const y = show ? Math.round(at[1] * scale) : 0;
    const refused = Boolean(correctionOf(state)?.refused);
    const inset = state.overlay?.inset_px?.map((v) => v * scale) ?? null;
    if (!this.changed('delta-label', show ? `${lang}|${x},${y},${c.delta_deg}|${c.case}|${refused}|${inset}` : 'hidden')) return;
    this.deltaLabel.hidden = !show;
    if (show) {
      const [title] = t(lang, 'cases')[c.case] ?? [c.case];
      const text = `Δ = ${fmt(c.delta_deg, 3)}° · ${title}${refused ? ` · ${t(lang, 'refused_word')}` : ''}`;
      // Measured only when the text changes: while the wedge moves with the arm, only the
      // position is written each frame, so a frame forces no layout of its own.
      if (this.deltaLabel.textContent !== text || this.deltaLabelSize === null) {
        this.deltaLabel.textContent = text;
        this.deltaLabel.classList.toggle('refused', refused);
        this.deltaLabelSize = { width: this.deltaLabel.offsetWidth, height: this.deltaLabel.offsetHeight };
      }
      // Kept inside the view: centred over the wedge where it fits, pushed in at the edges.
      const margin = 4;
      const half = this.deltaLabelSize.width / 2;
      const right = Math.max(half + margin, this.canvas.clientWidth - half - margin);
      // The label sits above its anchor (CSS translate −130 %): keep its top and bottom in view.
      const height = this.deltaLabelSize.height;
      const bottom = Math.max(height * 1.3 + margin, this.canvas.clientHeight + height * 0.3 - margin);
      const left = Math.min(Math.max(x, half + margin), right);
      let top = Math.min(Math.max(y, height * 1.3 + margin), bottom);
      // Not over the top-view inset (a student walk found it covering the inset's picture):
      // below it, at the same x.
      if (inset) {
        const overlaps = left + half > inset[0] && left - half < inset[0] + inset[2]
          && top - 0.3 * height > inset[1] && top - 1.3 * height < inset[1] + inset[3];
        if (overlaps) top = Math.min(inset[1] + inset[3] + 1.3 * height + margin, bottom);
      }
      this.deltaLabel.style.left = `${Math.round(left)}px`;
      this.deltaLabel.style.top = `${Math.round(top)}px`;
    }
  }

  /**
   * The BKS axes' letters x, y, z just past their drawn tips (the tool's n, o, a arrows share
   * their colours: in the top view a student could not tell which is which). Hidden off the
   * view and under the inset.
   * @param {PageState} state
   */
  axisLabels(state) {
    const tips = state.view_lost ? null : state.overlay?.base_axes_px ?? null;
    const scale = this.canvas.width > 0 ? this.canvas.clientWidth / this.canvas.width : 1;
    const width = this.canvas.clientWidth;
    const height = this.canvas.clientHeight;
    const inset = state.overlay?.inset_px?.map((v) => v * scale) ?? null;
    const at = (tips ?? [null, null, null]).map((px) => {
      if (!px) return null;
      // Just past the tip: a little up and to the right of it.
      const [x, y] = [px[0] * scale + 9, px[1] * scale - 9];
      const inside = x >= 8 && y >= 8 && x <= width - 8 && y <= height - 8;
      const underInset = inset !== null && x >= inset[0] && x <= inset[0] + inset[2] && y >= inset[1] && y <= inset[1] + inset[3];
      return inside && !underInset ? [Math.round(x), Math.round(y)] : null;
    });
    if (!this.changed('axis-labels', JSON.stringify(at))) return;
    for (const label of $$('[data-axis-label]')) {
      const where = at[Number(label.dataset.axisLabel)] ?? null;
      label.hidden = where === null;
      if (!(label instanceof HTMLElement) || where === null) continue;
      label.style.left = `${where[0]}px`;
      label.style.top = `${where[1]}px`;
    }
  }

  /**
   * Names the top-view inset (the small view from above that the renderer draws in a corner):
   * the caption sits on its top edge while it is drawn.
   * @param {PageState} state
   */
  insetCaption(state) {
    const rect = state.view_lost ? null : state.overlay?.inset_px ?? null;
    const scale = this.canvas.width > 0 ? this.canvas.clientWidth / this.canvas.width : 1;
    const at = rect ? rect.map((v) => Math.round(v * scale)) : null;
    const axes = at ? state.overlay?.inset_axes ?? null : null;
    if (!this.changed('inset-label', at ? `${at.join(',')}|${axes ? axes.flat().map((v) => v.toFixed(3)).join(',') : ''}` : 'hidden')) return;
    this.insetLabel.hidden = at === null;
    // The compass needs room: not in an inset under 120 CSS px.
    this.insetCompass.hidden = !at || !axes || at[2] < 120;
    if (!at) return;
    this.insetLabel.style.left = `${at[0]}px`;
    this.insetLabel.style.top = `${at[1]}px`;
    this.insetLabel.style.maxWidth = `${at[2]}px`;
    if (this.insetCompass.hidden || !axes) return;
    const size = 56;
    this.insetCompass.style.left = `${at[0] + 4}px`;
    this.insetCompass.style.top = `${at[1] + at[3] - size - 4}px`;
    this.insetCompass.replaceChildren(compassSvg(axes));
  }

  /** @param {PageState} state */
  ik(state) {
    const ik = state.ik;
    // The core solves the IK of every move's target, so this readout always belongs to the plan;
    // `ik.chosen` (in the signature) is the solution the move took.
    if (!this.changed('ik', `${lang}|${JSON.stringify(ik)}`)) return;
    const box = $('#ik-readout');
    if (!ik) {
      box.replaceChildren(el('p', { class: 'muted', text: t(lang, 'ik_none') }));
      return;
    }
    const items = ik.solutions_deg.map((solution, i) => {
      const inLimits = ik.within_limits[i];
      const settled = Boolean(ik.settled?.[i]);
      const chosen = ik.chosen === i;
      const violation = ik.violations?.[i] ?? null;
      const joint = violation ? /^J\d/.exec(violation)?.[0] : null;
      const branch = ik.branches[i];
      const elbow = ik.elbows[i];
      const where = [branch && t(lang, 'ik_branch')[branch], elbow && t(lang, 'ik_elbow')[elbow]].filter(Boolean).join(', ');
      // Out of range by less than the two decimals shown (e.g. an elbow up by 10⁻⁶° at a straight
      // arm): the row would look in range, so the core's sentence says by how much.
      const excess = Math.max(0, ...solution.map((v, k) => {
        const [min, max] = state.limits_deg[k];
        return Math.max(min - v, v - max);
      }));
      const hidden = !inLimits && violation && excess < 0.005;
      return el('li', { class: settled ? 'settled' : '' },
        `(${solution.map((v) => fmt(v, 2)).join(listSeparator())})° `,
        el('span', inLimits
          ? { class: 'ok', text: `✓ ${t(lang, 'in_limits')}` }
          : { class: 'bad', text: `✗ ${t(lang, 'out_of_limits')}${joint ? ` (${joint})` : ''}`, title: violation ?? '' }),
        settled ? el('span', { class: 'settled-mark', text: ` ◆ ${t(lang, 'ik_settled')}`, title: t(lang, 'ik_settled_title') }) : null,
        chosen ? el('span', { class: 'ok', text: ` → ${t(lang, 'chosen')}` }) : null,
        where ? el('small', { class: 'where', text: ` ${where}` }) : null,
        hidden ? el('div', { class: 'violation', text: violation }) : null);
    });
    box.replaceChildren(...[
      // The kind in words first; the task's constant (EINE_LOESUNG …) after it, named as such.
      el('div', { class: `kind ${ik.kind}` },
        el('strong', { text: t(lang, 'ik_kinds')[ik.kind] ?? ik.kind }),
        ik.kind_task ? ` (${t(lang, 'task_constant')}: ` : null,
        ik.kind_task ? el('code', { class: 'kind-task', text: ik.kind_task }) : null,
        ik.kind_task ? ')' : null),
      ik.kind === 'reduction' ? el('p', { class: 'note', text: t(lang, 'ik_reduction_note') }) : null,
      ik.reason ? el('div', { class: 'reason', text: ik.reason }) : null,
      items.length ? el('ol', {}, ...items) : null,
      ik.projection ? projectionLine(ik.projection) : null,
    ].filter((node) => node !== null));
  }

  /** @param {PageState} state */
  motion(state) {
    const plan = state.plan;
    if (!this.changed('plan', plan ? `${lang}|${plan.elapsed_secs}|${plan.duration_secs}|${plan.finished}|${plan.stopped}|${plan.leading_joint}` : `${lang}|none`)) return;
    const box = $('#motion-readout');
    if (!plan) {
      box.replaceChildren(el('span', { class: 'muted', text: t(lang, 'no_move') }));
      return;
    }
    /** @type {(key: 'leading' | 'duration' | 'elapsed' | 'progress', value: string) => HTMLElement} */
    const line = (key, value) => el('div', {}, `${t(lang, key)}: `, el('b', { text: value }));
    const leading = line('leading', plan.leading_joint ? `J${plan.leading_joint} ★` : '—');
    leading.title = t(lang, 'leading_title');
    box.classList.toggle('stopped', plan.stopped);
    box.replaceChildren(...nodes(
      plan.stopped ? el('div', { class: 'stopped-line', text: `■ ${t(lang, 'stopped')}` }) : null,
      plan.stopped ? el('div', { class: 'stopped-when', text: tf('stopped_at', { t: fmt(plan.elapsed_secs, 3), T: fmt(plan.duration_secs, 3) }) }) : null,
      el('div', { text: originText(plan.origin) }),
      // `plan.leading_joint` is 1-based (J1 is 1), unlike `plan.origin.key.joint`.
      leading,
      line('duration', `${fmt(plan.duration_secs, 3)} s`),
      line('elapsed', `${fmt(Math.min(plan.elapsed_secs, plan.duration_secs || plan.elapsed_secs), 3)} s`),
      line('progress', fmt(plan.progress, 3)),
    ));
  }

  /** @param {PageState} state */
  plotView(state) {
    const plan = state.plan;
    const mode = isPlotMode(this.plotMode.value) ? this.plotMode.value : 'change';
    const rect = this.plot.canvas.getBoundingClientRect();
    const signature = plan
      ? `${lang}|${mode}|${rect.width}x${rect.height}|${plan.samples.length}|${plan.start_deg}|${plan.target_deg}|${plan.elapsed_secs}|${plan.stopped}`
      : `${lang}|${rect.width}x${rect.height}|none`;
    if (!this.changed('plot', signature)) return;
    this.plot.draw(plan, {
      mode,
      // 1-based, as the plot's columns θ1…θ5 of `plan.samples` rows [t_secs, θ1…θ5].
      leadingJoint: plan?.leading_joint ?? null,
      decimal: lang === 'de' ? ',' : '.',
      texts: { empty: t(lang, 'plot_empty'), unmoved: t(lang, 'plot_unmoved'), stopped: t(lang, 'plot_stopped'), still: t(lang, 'plot_still') },
    });
    const st = $('#plot-st');
    st.setAttribute('aria-pressed', String(mode === 'normalised'));
  }

  /** @param {PageState} state */
  positions(state) {
    // By identity: frameState() hands the same list while it is unchanged (no per-frame walk).
    const signature = String(identity(state.positions));
    const homeName = this.config.home_name;
    // Storing needs the arm at rest (during a move it would be an intermediate pose); while a
    // program runs the core refuses position changes and moves.
    const running = state.program.status === 'running';
    if (this.changed('store-enabled', `${lang}|${state.moving}|${running}`)) {
      const store = $as('[data-action="store"]', HTMLButtonElement);
      store.disabled = state.moving || running;
      store.title = state.moving ? t(lang, 'store_at_rest') : running ? t(lang, 'program_is_running') : '';
    }
    const body = $('#position-list');
    // A name being typed into the table is not thrown away by a redraw: it waits for the blur.
    if (body.contains(document.activeElement) && document.activeElement instanceof HTMLInputElement) return;
    if (!this.changed('positions', `${lang}|${running}|${signature}`)) return;
    $('#positions-count').textContent = `(${tf('positions_count', { n: state.positions.length, max: this.config.max_positions })})`;
    /** @type {(value: number) => HTMLElement} */
    const cell = (value) => el('td', { class: 'n', text: fmt(value, 1) });
    /** @type {(key: 'goto_position' | 'rename_position' | 'delete_position', label: string) => string} */
    const named = (key, label) => tf(key, { p: label });
    // The home position (`config.home_name`) is built in: it can be gone to, not stored over or
    // deleted, and it has no number.
    const home = el('tr', { class: 'builtin' },
      el('td', { class: 'no', text: '—' }),
      el('td', { class: 'name', text: homeName }),
      el('td', { class: 'home-note', text: t(lang, 'home_row') }),
      el('td', { class: 'actions' },
        el('button', { type: 'button', 'data-goto': homeName, text: '→', title: named('goto_position', homeName), 'aria-label': named('goto_position', homeName), ...(running ? { disabled: '' } : {}) })));
    /** @type {HTMLTableCellElement} */ (home.children[2]).colSpan = 5;
    body.replaceChildren(home, ...state.positions.map((position) => {
      const disabled = running ? { disabled: '' } : {};
      const label = positionLabel(position);
      // A named position keeps its name as the buttons' key (`data-goto="P1"`), else its number.
      const key = position.name ?? String(position.number);
      const p = position.pose;
      return el('tr', { class: position.reach_over ? 'reach-over' : '', 'data-position': String(position.number) },
        el('td', { class: 'no', text: String(position.number) }),
        el('td', { class: 'name' },
          position.name ?? '',
          position.reach_over
            ? el('span', { class: 'reach-over-mark', text: ' ⚠', title: t(lang, 'reach_over_title'), 'aria-label': t(lang, 'reach_over'), role: 'img' })
            : null),
        cell(p.x_mm), cell(p.y_mm), cell(p.z_mm), cell(p.p_deg), cell(p.r_deg),
        el('td', { class: 'actions' },
          el('button', { type: 'button', 'data-goto': key, text: '→', title: named('goto_position', label), 'aria-label': named('goto_position', label), ...disabled }),
          el('button', { type: 'button', 'data-rename': String(position.number), text: '✎', title: named('rename_position', label), 'aria-label': named('rename_position', label), ...disabled }),
          el('button', { type: 'button', 'data-delete': key, text: '✕', title: named('delete_position', label), 'aria-label': named('delete_position', label), ...disabled })));
    }));
  }

  /** @param {PageState} state */
  gripper(state) {
    const opening = state.gripper_opening;
    const moving = state.gripper === 'open' ? opening < 1 : opening > 0;
    if (!this.changed('gripper', `${lang}|${state.gripper}|${moving}`)) return;
    const states = t(lang, 'gripper_states');
    const word = moving ? (state.gripper === 'open' ? states.opening : states.closing) : states[state.gripper];
    $('#gripper-state').textContent = word ?? state.gripper;
    for (const button of $$('[data-gripper]')) button.setAttribute('aria-pressed', String(button.dataset.gripper === state.gripper));
  }

  /**
   * The present pose in Movemaster coordinates (x, y, z = the TCP; p = θ2 + θ3 + θ4; r = θ5) and
   * what an XYZ jog does to them in the case of the correction shown.
   * @param {PageState} state
   */
  movemaster(state) {
    const j = state.joints_deg;
    const [x, y, z] = state.tcp_mm;
    const pitch = j[1] + j[2] + j[3];
    const roll = j[4];
    const c = state.correction;
    // The literal formula in a trap changes p and r too (the wrist turns or flips).
    const which = !c ? 'none' : (c.policy === 'literal' && c.case !== 'normal' ? 'literal_trap' : c.case);
    if (!this.changed('movemaster', `${lang}|${which}|${x},${y},${z},${pitch},${roll}`)) return;
    /** @type {[string, number, string][]} */
    const rows = [['x', x, ' mm'], ['y', y, ' mm'], ['z', z, ' mm'], ['p', pitch, '°'], ['r', roll, '°']];
    /** @type {(part: [string, number, string][]) => HTMLElement} */
    const line = (part) => el('tr', {}, ...part.flatMap(([name, value, unit]) => [
      el('th', { text: name }), el('td', { text: `${fmt(value, 2)}${unit}` }),
    ]));
    $('#movemaster-table tbody').replaceChildren(line(rows.slice(0, 3)), line(rows.slice(3)));
    const sentences = t(lang, 'movemaster_cases');
    $('#movemaster-note').textContent = `${t(lang, 'movemaster_definition')} ${sentences[which] ?? sentences.none}`;
  }

  /** @param {PageState} state */
  undoRedo(state) {
    const running = state.program.status === 'running';
    const dirty = this.editor.dirty();
    if (!this.changed('undo-redo', `${state.undo_depth}|${state.redo_depth}|${running}|${dirty}`)) return;
    $as('[data-action="undo"]', HTMLButtonElement).disabled = running || (state.undo_depth === 0 && !dirty);
    $as('[data-action="redo"]', HTMLButtonElement).disabled = running || state.redo_depth === 0;
  }

  /** @param {PageState} state */
  settings(state) {
    const slider = $as('#override', HTMLInputElement);
    if (this.changed('override', String(state.override_percent))) {
      if (document.activeElement !== slider) slider.value = String(state.override_percent);
      $('#override-value').textContent = `${fmt(state.override_percent, 0)} %`;
    }
    const tool = $as('#tool-mm', HTMLInputElement);
    if (this.changed('tool', `${lang}|${state.tool_mm}`) && document.activeElement !== tool) tool.value = fieldText(state.tool_mm, 3);
  }
}

// ---------------------------------------------------------------------------------------------
// The program panel: the core's program, an editor draft of it, and the run.
//
// The page edits a draft of the program (line numbers it assigns, a command per line). Every
// line is checked as it is typed (`checkLine`); an edit is handed to the core (`setProgram`) as
// soon as the draft has no line error, and the core refuses a program whose structure is wrong
// (an RC without NX, a GT to a missing line …) without changing anything. Until the draft is
// right it is shown with its errors and is "not taken": the core keeps (and runs) the last
// correct program. A draft line left empty is pending and not sent. When the core's program
// changes by itself (undo, redo, a file), the draft follows it.

/** @typedef {{ number: number, command: string, text?: string }} DraftLine  `text`: as the core has it, while unedited */

/** The step between line numbers of a new or renumbered line. */
const LINE_STEP = 10;
/** The highest program line number (the core's MAX_LINE). */
const MAX_LINE_NUMBER = 9999;

/**
 * The command of a line as written (`"20 MO 1"` → `"MO 1"`).
 * @param {string} text
 */
function commandOf(text) {
  return text.trim().replace(/^\d+\s*/, '');
}

/**
 * The line as the core reads it: its number, a space, its command.
 * @param {DraftLine} row
 */
function lineText(row) {
  return row.text ?? `${row.number} ${row.command.trim()}`;
}

/**
 * Renumbers `rows` in tens (10, 20, …) in their present order; every `GT n` whose target is one of
 * the rows' old numbers jumps to that row's new number, so a jump still goes to the same line.
 * @param {readonly DraftLine[]} rows
 * @returns {DraftLine[]}
 */
function renumber(rows) {
  const step = rows.length * LINE_STEP <= MAX_LINE_NUMBER ? LINE_STEP : 1;
  /** @type {Map<number, number>} */
  const renamed = new Map(rows.map((row, i) => [row.number, (i + 1) * step]));
  return rows.map((row, i) => {
    const jump = /^(\s*GT\s+)(\d+)(\s*)$/i.exec(row.command);
    const target = jump ? renamed.get(Number(jump[2])) : undefined;
    const command = jump && target !== undefined ? `${jump[1]}${target}${jump[3]}` : row.command;
    return { number: (i + 1) * step, command };
  });
}

/**
 * The errors of a refused program by line number, from the core (`programErrors`: every error
 * with its line, not only the three the refusal's sentence names).
 * @param {TeachboxHandle} handle
 * @param {string[]} texts
 * @returns {Map<number, ProgramErrorReport>}
 */
function programErrorsByLine(handle, texts) {
  /** @type {Map<number, ProgramErrorReport>} */
  const errors = new Map();
  const found = handle.programErrors(texts);
  if (!Array.isArray(found)) return errors;
  for (const error of found) {
    if (error.line !== null && !errors.has(error.line)) errors.set(error.line, error);
  }
  return errors;
}

/**
 * The typed error of one line as typed (`lineError`), or `null` when it reads.
 * @param {TeachboxHandle} handle
 * @param {string} text the whole line, its number first
 * @returns {ProgramErrorReport | null}
 */
function typedLineError(handle, text) {
  const found = handle.lineError(text);
  return found !== null && typeof found === 'object' ? found : null;
}

/**
 * The line with the character at `column` (1-based) marked, as the error shows it.
 * @param {string} text
 * @param {number | null} column
 */
function markedLine(text, column) {
  const chars = [...text];
  if (column === null || column < 1) return el('code', { text });
  const at = Math.min(column - 1, chars.length);
  return el('code', {},
    chars.slice(0, at).join(''),
    el('mark', { text: chars[at] ?? ' ' }),
    chars.slice(at + 1).join(''));
}

class ProgramEditor {
  /** @param {TeachboxHandle} handle */
  constructor(handle) {
    this.handle = handle;
    /** @type {DraftLine[]} */
    this.draft = [];
    /** The core's line texts (JSON) the draft was last taken from or handed to. */
    this.coreTexts = '';
    /** @type {PageState['program']['lines'] | null} the core's lines last compared (by identity) */
    this.coreLines = null;
    /** @type {number | null} index of the selected draft line */
    this.selected = null;
    /** @type {{ index: number, value: string } | null} a line typed and not yet committed */
    this.typed = null;
    /** @type {Map<number, ProgramErrorReport>} structure errors of the last refused draft, by line number */
    this.structureErrors = new Map();
    /** @type {string | null} the core's refusal of the draft */
    this.refusal = null;
    this.list = $('#program-lines');
    /** Rows to rebuild at the next frame (edits, the language, the core's program). */
    this.stale = true;
    /** @type {number | null} the draft line to focus after the next rebuild */
    this.focusIndex = null;
    this.decorSignature = '';
    this.editable = true;
    this.lang = lang;
    this.wire();
  }

  /** Whether the draft differs from the core's program (edits not taken). */
  dirty() {
    // A line being typed counts too: Start must not run the old program while the field shows
    // another line (a student walk pressed Start with "MOV 3" in red on screen).
    const typed = this.typed;
    const typing = typed !== null && this.draft[typed.index] !== undefined && this.draft[typed.index].command !== typed.value;
    return typing || JSON.stringify(this.sendable().map(lineText)) !== this.coreTexts;
  }

  /**
   * Whether the draft has an error (a line that does not read, typed or not, or the core's
   * refusal); a draft can also only be not committed yet (a line typed, Enter not pressed).
   */
  draftHasErrors() {
    if (this.refusal !== null) return true;
    const typed = this.typed;
    if (typed !== null && this.draft[typed.index] !== undefined && typed.value !== ''
      && typedLineError(this.handle, `${this.draft[typed.index].number} ${typed.value}`) !== null) return true;
    return this.draft.some((row) => this.lineError(row) !== null);
  }

  /** The "not taken" note above the lines, while the draft is not the core's program. */
  draftNote() {
    $('#program-draft').hidden = !this.dirty();
    $('#program-draft-text').textContent = this.refusal ? tf('draft_refused', { error: this.refusal })
      : this.draftHasErrors() ? t(lang, 'draft_errors') : t(lang, 'draft_pending');
  }

  /** The draft lines with a command (an empty line is pending). */
  sendable() {
    return this.draft.filter((row) => row.command.trim() !== '');
  }

  /**
   * The error of one draft line: as typed (`lineError`), else from the core's refusal.
   * @param {DraftLine} row
   * @returns {ProgramErrorReport | null}
   */
  lineError(row) {
    if (row.command.trim() === '') return null;
    return typedLineError(this.handle, lineText(row)) ?? this.structureErrors.get(row.number) ?? null;
  }

  /**
   * Replaces the draft and hands it to the core when every line reads; `true` when it was taken.
   * @param {DraftLine[]} draft
   * @param {{ focus?: number | null }} [options] a draft line to focus afterwards
   */
  edit(draft, { focus = null } = {}) {
    this.draft = draft;
    this.typed = null;
    this.structureErrors = new Map();
    this.refusal = null;
    this.focusIndex = focus;
    this.stale = true;
    const rows = this.sendable();
    if (rows.some((row) => this.handle.checkLine(lineText(row)) !== null)) return false;
    const texts = rows.map(lineText);
    if (JSON.stringify(texts) === this.coreTexts) return true;
    const refused = this.handle.setProgram(texts);
    if (refused !== null) {
      this.refusal = refused;
      this.structureErrors = programErrorsByLine(this.handle, texts);
      return false;
    }
    // Taken: the draft is the core's program now (its lines as the core keeps them).
    const lines = this.handle.state().program.lines;
    this.coreTexts = JSON.stringify(lines.map((line) => line.text));
    let k = 0;
    for (const row of this.draft) {
      if (row.command.trim() === '') continue;
      const line = lines[k];
      k += 1;
      if (line && line.line === row.number) row.text = line.text;
    }
    return true;
  }

  /** Forgets the edits not taken: the draft is the core's program again. */
  discard() {
    this.coreTexts = '';
    // The next frame compares the core's lines again (frameState() hands the same list).
    this.coreLines = null;
    this.stale = true;
  }

  /** The index a new line goes after: the selected line, else the last. */
  insertAfter() {
    return this.selected !== null && this.selected < this.draft.length ? this.selected : this.draft.length - 1;
  }

  /**
   * A copy of the draft with a new line after index `after` (−1: first): its number is the one
   * before + 10, or halfway to the next line, or every line is renumbered to make room.
   * @param {number} after
   * @param {string} command
   * @returns {{ draft: DraftLine[], index: number }}
   */
  withLine(after, command) {
    let rows = this.draft.map((row) => ({ ...row }));
    /** @type {(rows: DraftLine[]) => number | null} */
    const numberFor = (list) => {
      const before = after >= 0 ? list[after].number : 0;
      const next = list[after + 1]?.number ?? MAX_LINE_NUMBER + 1;
      if (before + LINE_STEP < next) return before + LINE_STEP;
      if (next - before >= 2) return Math.floor((before + next) / 2);
      return null;
    };
    let number = numberFor(rows);
    if (number === null) {
      rows = renumber(rows);
      number = numberFor(rows) ?? (after >= 0 ? rows[after].number + 1 : 1);
    }
    rows.splice(after + 1, 0, { number, command });
    return { draft: rows, index: after + 1 };
  }

  insert() {
    const { draft, index } = this.withLine(this.insertAfter(), '');
    this.selected = index;
    this.edit(draft, { focus: index });
  }

  /** @param {-1 | 1} by */
  move(by) {
    const from = this.selected;
    if (from === null || from + by < 0 || from + by >= this.draft.length) return;
    const rows = this.draft.map((row) => ({ ...row }));
    [rows[from], rows[from + by]] = [rows[from + by], rows[from]];
    this.selected = from + by;
    this.edit(renumber(rows), { focus: from + by });
  }

  remove() {
    const at = this.selected;
    if (at === null || at >= this.draft.length) return;
    const rows = this.draft.filter((_, i) => i !== at);
    this.selected = rows.length === 0 ? null : Math.min(at, rows.length - 1);
    this.edit(rows);
  }

  /**
   * Teach: stores the present pose as the lowest free position number n (`HE n`), then adds
   * `MO n` after the selected line (else at the end).
   */
  teach() {
    const taken = new Set(this.handle.state().positions.map((p) => p.number));
    let number = 1;
    while (taken.has(number)) number += 1;
    if (this.handle.storeAt(number, null) !== null) return;
    const { draft, index } = this.withLine(this.insertAfter(), `MO ${number}`);
    this.selected = index;
    // The program's edit replaces the core's "stored" status: the card says what teaching did.
    if (this.edit(draft)) pageNote(tf('taught', { n: number, line: draft[index]?.number ?? '' }), 'ok');
  }

  /**
   * A line's command was typed and committed (change, Enter).
   * @param {number} index
   * @param {string} command
   */
  commit(index, command) {
    const row = this.draft[index];
    if (!row || row.command === command) return;
    const rows = this.draft.map((r, i) => (i === index ? { number: r.number, command } : { ...r }));
    this.edit(rows);
  }

  wire() {
    this.list.addEventListener('focusin', (event) => {
      const index = this.rowIndex(event.target);
      if (index !== null) this.select(index);
    });
    this.list.addEventListener('click', (event) => {
      const index = this.rowIndex(event.target);
      if (index !== null) this.select(index);
    });
    this.list.addEventListener('input', (event) => {
      const input = event.target;
      const index = this.rowIndex(input);
      if (!(input instanceof HTMLInputElement) || index === null) return;
      const row = this.draft[index];
      // Check as you type: the error at the line, with its column; nothing is taken yet.
      const text = `${row.number} ${input.value.trim()}`;
      this.showError(index, input.value.trim() === '' ? null : typedLineError(this.handle, text), text, input.value.trim());
      this.typed = { index, value: input.value.trim() };
      this.draftNote();
      this.decorSignature = '';
    });
    this.list.addEventListener('change', (event) => {
      const input = event.target;
      const index = this.rowIndex(input);
      if (input instanceof HTMLInputElement && index !== null) this.commit(index, input.value.trim());
    });
    this.list.addEventListener('keydown', (event) => {
      const input = event.target;
      const index = this.rowIndex(input);
      if (!(input instanceof HTMLInputElement) || index === null) return;
      if (event.key === 'Enter') {
        event.preventDefault();
        const command = input.value.trim();
        this.commit(index, command);
        // Enter goes on to the line below, and after the last one to a new line: a program is
        // typed line after line. A line with an error keeps the focus, to be mended.
        if (command === '' || event.shiftKey || event.ctrlKey || event.metaKey || event.altKey) return;
        const row = this.draft[index];
        if (!row || this.handle.checkLine(`${row.number} ${command}`) !== null) return;
        if (index + 1 < this.draft.length) {
          const below = this.list.querySelector(`[data-index="${index + 1}"] input`);
          if (below instanceof HTMLInputElement) below.focus();
          return;
        }
        const { draft, index: added } = this.withLine(index, '');
        this.selected = added;
        this.edit(draft, { focus: added });
        // At once, not at the next frame: what is typed next goes into the new line.
        this.stale = false;
        this.rebuild();
      } else if ((event.key === 'ArrowUp' || event.key === 'ArrowDown') && !event.altKey) {
        const next = index + (event.key === 'ArrowUp' ? -1 : 1);
        const target = this.list.querySelector(`[data-index="${next}"] input`);
        if (target instanceof HTMLInputElement) {
          event.preventDefault();
          target.focus();
        }
      }
    });
    for (const button of $$('[data-edit]')) {
      button.addEventListener('click', () => {
        switch (button.dataset.edit) {
          case 'insert': this.insert(); break;
          case 'up': this.move(-1); break;
          case 'down': this.move(1); break;
          case 'delete': this.remove(); break;
          case 'teach': this.teach(); break;
          case 'discard': this.discard(); break;
          default: break;
        }
      });
    }
    /** @type {Record<string, () => unknown>} */
    const run = {
      run: () => this.handle.run(),
      // The pendant's ▶: run, or resume a paused run.
      go: () => (this.handle.state().program.status === 'paused' ? this.handle.resume() : this.handle.run()),
      step: () => this.handle.stepLine(),
      pause: () => this.handle.pause(),
      resume: () => this.handle.resume(),
      stop: () => this.handle.stopProgram(),
    };
    for (const button of $$('[data-program]')) {
      button.addEventListener('click', () => run[button.dataset.program ?? '']?.());
    }
  }

  /**
   * The draft index of the row holding `target`.
   * @param {EventTarget | null} target
   * @returns {number | null}
   */
  rowIndex(target) {
    if (!(target instanceof Element)) return null;
    const row = target.closest('[data-index]');
    return row ? Number(row.getAttribute('data-index')) : null;
  }

  /** @param {number} index */
  select(index) {
    if (this.selected === index) return;
    this.selected = index;
    for (const row of this.list.children) row.classList.toggle('selected', row.getAttribute('data-index') === String(index));
    this.editButtons();
  }

  /**
   * The error under a line, placed in the field's own text: the field holds the command without
   * the line number, so the column is counted from the command ("Zeile 35, Spalte 1" for "MOV 3"
   * in line 35, not the core's 4 of "35 MOV 3"), and the command is shown with it marked.
   * @param {number} index
   * @param {ProgramErrorReport | null} error
   * @param {string} text the line as checked (its number first)
   * @param {string} command the command as the field shows it
   */
  showError(index, error, text, command) {
    const row = this.list.querySelector(`[data-index="${index}"]`);
    const box = row?.querySelector('.pline-error');
    if (!row || !(box instanceof HTMLElement)) return;
    row.classList.toggle('has-error', error !== null);
    const input = row.querySelector('input');
    input?.setAttribute('aria-invalid', String(error !== null));
    box.hidden = error === null;
    if (error === null) {
      box.replaceChildren();
      return;
    }
    const prefix = text.endsWith(command) ? text.length - command.length : 0;
    const column = error.column > prefix ? error.column - prefix : null;
    const line = error.line ?? Number(row.getAttribute('data-line'));
    const place = column === null ? tf('line_place', { n: line }) : tf('line_column_place', { n: line, c: column });
    box.replaceChildren(markedLine(command, column), ' ', el('span', { text: `${place}: ${error.reason}` }));
  }

  /** Rebuilds the rows from the draft, keeping the focus and the caret of a line being typed. */
  rebuild() {
    const active = document.activeElement;
    const focused = active instanceof HTMLInputElement && this.list.contains(active) ? this.rowIndex(active) : null;
    const caret = active instanceof HTMLInputElement ? [active.selectionStart, active.selectionEnd] : [null, null];
    const typed = focused !== null && active instanceof HTMLInputElement ? active.value : null;
    this.list.replaceChildren(...this.draft.map((row, i) => {
      const input = el('input', {
        type: 'text', class: 'pline-cmd', spellcheck: 'false', autocomplete: 'off',
        'aria-label': tf('line_label', { n: row.number }), placeholder: t(lang, 'line_placeholder'),
      });
      input.value = row.command;
      input.readOnly = !this.editable;
      return el('li', { class: `pline${this.selected === i ? ' selected' : ''}`, 'data-index': String(i), 'data-line': String(row.number) },
        el('span', { class: 'pline-marker', 'aria-hidden': 'true' }),
        el('span', { class: 'pline-no', text: String(row.number) }),
        input,
        el('span', { class: 'pline-badge' }),
        el('div', { class: 'pline-error' }),
        el('div', { class: 'pline-runtime' }));
    }));
    this.draft.forEach((row, i) => {
      // A line being typed keeps the error of what is typed (a redraw, e.g. a language switch).
      const typedHere = this.typed !== null && this.typed.index === i && this.typed.value !== row.command ? this.typed.value : null;
      if (typedHere === null) {
        this.showError(i, this.lineError(row), lineText(row), row.command.trim());
      } else {
        const text = `${row.number} ${typedHere}`;
        this.showError(i, typedHere === '' ? null : typedLineError(this.handle, text), text, typedHere);
      }
    });
    const target = this.focusIndex ?? focused;
    this.focusIndex = null;
    if (target !== null) {
      const input = this.list.querySelector(`[data-index="${target}"] input`);
      if (input instanceof HTMLInputElement) {
        input.focus();
        if (typed !== null && target === focused && this.draft[target]?.command !== typed) {
          // typed but not committed yet (a redraw while typing): keep what was typed
          input.value = typed;
        }
        if (target === focused && caret[0] !== null) input.setSelectionRange(caret[0], caret[1]);
      }
    }
    $('#program-empty').hidden = this.draft.length > 0;
    this.draftNote();
    this.decorSignature = '';
    this.editButtons();
  }

  editButtons() {
    const none = this.selected === null || this.selected >= this.draft.length;
    /** @type {(name: string, disabled: boolean) => void} */
    const set = (name, disabled) => {
      const button = document.querySelector(`[data-edit="${name}"]`);
      if (button instanceof HTMLButtonElement) button.disabled = disabled;
    };
    set('insert', !this.editable);
    set('teach', !this.editable);
    set('up', !this.editable || none || this.selected === 0);
    set('down', !this.editable || none || this.selected === this.draft.length - 1);
    set('delete', !this.editable || none);
  }

  /** @param {PageState} state */
  update(state) {
    const program = state.program;
    // The same list as last frame (frameState() keeps it when unchanged): nothing to compare.
    const sameLines = program.lines === this.coreLines;
    this.coreLines = program.lines;
    const texts = sameLines ? this.coreTexts : JSON.stringify(program.lines.map((line) => line.text));
    if (texts !== this.coreTexts) {
      // The core's program changed by itself (undo, redo, a file, the first frame): take it.
      this.coreTexts = texts;
      this.typed = null;
      this.draft = program.lines.map((line) => ({ number: line.line, command: commandOf(line.text), text: line.text }));
      this.structureErrors = new Map();
      this.refusal = null;
      if (this.selected !== null && this.selected >= this.draft.length) this.selected = this.draft.length ? this.draft.length - 1 : null;
      this.stale = true;
    }
    const editable = program.status !== 'running';
    if (editable !== this.editable || this.lang !== lang) {
      this.editable = editable;
      this.lang = lang;
      this.stale = true;
    }
    if (this.stale) {
      this.stale = false;
      this.rebuild();
    }
    this.decorate(state);
  }

  /**
   * The run on the rows: the current line, the error line, loop counters, the TI timer; the run
   * buttons per status; the WH output.
   * @param {PageState} state
   */
  decorate(state) {
    const program = state.program;
    const dirty = this.dirty();
    const signature = JSON.stringify([lang, dirty, program.status, program.current_line, program.error_line, program.error,
      program.loops, program.timer_secs === null ? null : Math.ceil(program.timer_secs * 10), program.executed, program.output.length,
      program.lines.length, state.moving]);
    if (signature === this.decorSignature) return;
    this.decorSignature = signature;
    const status = program.status;
    const active = status === 'running' || status === 'paused';
    const states = t(lang, 'program_states');
    const chip = $('#program-status');
    // A draft the core has not taken (an error, or an edit not yet committed) is what Start
    // waits for: the chip says so rather than "ready".
    chip.textContent = dirty && !active ? t(lang, 'draft_chip') : states[status] ?? status;
    chip.dataset.status = dirty && !active ? 'draft' : status;
    /** @type {Map<number, number>} */
    const loops = new Map(program.loops.map((loop) => [loop.line, loop.remaining]));
    for (const row of this.list.children) {
      const line = Number(row.getAttribute('data-line'));
      const current = program.current_line === line;
      row.classList.toggle('current', current && active);
      row.classList.toggle('last', current && !active && status !== 'idle');
      const failed = status === 'failed' && program.error_line === line;
      row.classList.toggle('failed', failed);
      const marker = row.querySelector('.pline-marker');
      if (marker instanceof HTMLElement) {
        // ▶ the line running now; ‖ the line a pause (or a single step) came after.
        const paused = current && status === 'paused';
        marker.textContent = failed ? '✗' : paused ? '‖' : current && active ? '▶' : '';
        marker.title = failed ? t(lang, 'marker_failed') : paused ? t(lang, 'marker_paused') : current && active ? t(lang, 'marker_running') : '';
      }
      const badge = row.querySelector('.pline-badge');
      if (badge instanceof HTMLElement) {
        const parts = [];
        const remaining = loops.get(line);
        if (remaining !== undefined) parts.push(tf('loop_remaining', { n: remaining }));
        if (current && active && program.timer_secs !== null) parts.push(tf('timer_left', { s: fmt(program.timer_secs, 1) }));
        badge.textContent = parts.join(' · ');
        badge.title = remaining !== undefined ? tf('loop_remaining_title', { n: remaining }) : '';
      }
      const runtime = row.querySelector('.pline-runtime');
      if (runtime instanceof HTMLElement) {
        runtime.hidden = !failed;
        runtime.textContent = failed ? program.error_reason ?? '' : '';
      }
    }
    // The line running now (or the one the program stopped at), kept in view inside the list
    // (not the whole page).
    const current = this.list.querySelector('.pline.current, .pline.failed');
    if (current instanceof HTMLElement) {
      const top = current.offsetTop;
      if (top < this.list.scrollTop || top + current.offsetHeight > this.list.scrollTop + this.list.clientHeight) {
        this.list.scrollTop = Math.max(0, top - this.list.clientHeight / 3);
      }
    }
    const info = [];
    // While it runs, the current line is not done yet: "▶ Zeile 20 läuft · Schritt 2 dieses
    // Laufs" (`executed` counts the lines begun); afterwards "Zeile 20 · 2 Zeilen ausgeführt".
    const lineKey = status === 'running' ? 'current_running' : status === 'paused' ? 'current_paused' : 'current_line';
    if (program.current_line !== null && status !== 'idle') info.push(tf(lineKey, { n: program.current_line }));
    for (const loop of program.loops) info.push(`RC ${loop.line}: ${tf('loop_remaining', { n: loop.remaining })}`);
    if (program.timer_secs !== null && active) info.push(tf('timer_left', { s: fmt(program.timer_secs, 1) }));
    if (active) info.push(tf('executed_active', { n: program.executed }));
    else if (status !== 'idle') info.push(tf(program.executed === 1 ? 'executed_one' : 'executed', { n: program.executed }));
    const infoBox = $('#program-info');
    infoBox.replaceChildren(
      ...(info.length ? [el('span', { text: info.join(' · ') })] : []),
      // The reason is written at the line (✗); here only where, so it is not read twice.
      ...(status === 'failed' && program.error_line !== null
        ? [el('div', { class: 'program-error', text: tf('program_stopped_at', { n: program.error_line }) })]
        : []));
    /** @type {(name: string, enabled: boolean, title?: string) => void} */
    const enable = (name, enabled, title) => {
      // (The panel's keys, and the pendant's beside the view.)
      for (const button of $$(`[data-program="${name}"]`)) {
        if (!(button instanceof HTMLButtonElement)) continue;
        button.disabled = !enabled;
        if (title !== undefined) button.title = title;
      }
    };
    const hasLines = program.lines.length > 0;
    const startable = hasLines && !dirty && status !== 'running';
    const blocked = dirty ? t(lang, this.draftHasErrors() ? 'run_blocked_draft' : 'run_blocked_pending') : undefined;
    enable('run', startable && status !== 'paused', blocked ?? t(lang, 'run_title'));
    enable('step', startable, blocked ?? t(lang, 'step_title'));
    enable('pause', status === 'running');
    // (Resuming runs the old program too: it waits for the draft like Start.)
    enable('resume', status === 'paused' && !dirty, blocked ?? t(lang, 'resume_title'));
    enable('stop', active);
    enable('go', startable, blocked ?? t(lang, status === 'paused' ? 'resume_title' : 'run_title'));
    $('#pendant-program').hidden = !hasLines;
    const output = program.output;
    $('#program-output-box').hidden = output.length === 0;
    $('#program-output').replaceChildren(...output.map((where) => el('li', {},
      el('span', { class: 'pline-no', text: String(where.line) }),
      ` x ${fmt(where.pose.x_mm, 1)}  y ${fmt(where.pose.y_mm, 1)}  z ${fmt(where.pose.z_mm, 1)}  p ${fmt(where.pose.p_deg, 1)}  r ${fmt(where.pose.r_deg, 1)}`)));
  }
}

// ---------------------------------------------------------------------------------------------
// The core's fixed facts (`handle.config()`, read once): input bounds and the step buttons.

/**
 * The "move to" inputs θ1…θ5 (`#target-j1` …), one per joint of `config.joint_count`.
 * @param {PageConfig} config
 * @returns {HTMLInputElement[]}
 */
function targetJointInputs(config) {
  return Array.from({ length: config.joint_count }, (_, i) => $as(`#target-j${i + 1}`, HTMLInputElement));
}

/**
 * Sets the controls' bounds from the core's config and builds the step buttons; checks that the
 * pendant's keys, modes, views and languages are the ones the core knows (a mismatch is a bug of
 * the page: logged as an error, which the e2e tests fail on).
 * @param {PageConfig} config
 */
function applyConfig(config) {
  // The typed numbers are text fields (a number field would swallow the German decimal comma):
  // the page reads them (parseDecimal) and the core checks the ranges with its own messages.
  targetJointInputs(config).forEach((input, i) => {
    const range = config.joint_ranges_deg[i];
    if (range) input.title = `${fmt(range.min, 0)}° … ${fmt(range.max, 0)}°`;
  });
  const tool = $as('#tool-mm', HTMLInputElement);
  tool.placeholder = String(config.tool_default_mm);

  const slider = $as('#override', HTMLInputElement);
  slider.min = String(config.override_percent.min);
  slider.max = String(config.override_percent.max);

  $as('#position-name', HTMLInputElement).maxLength = config.name_max_chars;
  $as('#position-number', HTMLInputElement).maxLength = String(config.max_positions).length;

  // The step buttons (mm in XYZ mode, degrees in joint mode); `data-step` is the number as JS
  // writes it ("0.1", "10"), which the tests select by.
  $('#step-choices').replaceChildren(
    ...config.step_choices.map((step) => el('button', { type: 'button', 'data-step': String(step), text: String(step) })),
  );
  labelStepButtons();

  /** @type {(what: string, page: readonly (string | undefined)[], core: readonly string[]) => void} */
  const same = (what, page, core) => {
    const missing = core.filter((name) => !page.includes(name));
    const unknown = page.filter((name) => name === undefined || !core.includes(name));
    if (missing.length || unknown.length) {
      console.error(`rm501: the page's ${what} differ from the core's config(): missing ${JSON.stringify(missing)}, unknown ${JSON.stringify(unknown)}`);
    }
  };
  // The TOOL mode button is shown when the core has the mode. The Movemaster pose keys (P, R,
  // TOOL: `jog("p+")` …) are always offered; a config() that does not list them yet is no mismatch.
  for (const button of $$('[data-mode]')) button.hidden = !config.modes.some((mode) => mode === button.dataset.mode);
  const poseKeys = $$('[data-pose-row] [data-jog]').map((b) => b.dataset.jog);
  const listed = (/** @type {string | undefined} */ key) => !poseKeys.includes(key) || config.jog_keys.some((k) => k === key);
  same('jog keys', $$('[data-jog]').map((b) => b.dataset.jog).filter(listed), config.jog_keys);
  same('modes', $$('[data-mode]').filter((b) => !b.hidden).map((b) => b.dataset.mode), config.modes);
  same('views', $$('[data-view]').map((b) => b.dataset.view), config.views);
  same('languages', $$('[data-lang-set]').map((b) => b.dataset.langSet), config.languages);
  same('texts', LANGS, config.languages);
}

// ---------------------------------------------------------------------------------------------
// Input: jog keys (click = one step, hold = continuous), pendant buttons, keyboard, camera.

/**
 * @param {TeachboxHandle} handle
 * @param {PageConfig} config
 * @param {Readouts} readouts
 * @param {JogPress} jogPress
 * @param {{ undo: () => unknown, redo: () => unknown }} undoRedo
 */
function wirePendant(handle, config, readouts, jogPress, undoRedo) {
  for (const button of $$('[data-jog]')) {
    // Space and Enter on the focused key press and hold it (wireKeyboard); the focus leaving it
    // lets go without a step.
    jogPress.wireButton(button, button.dataset.jog ?? '');
    button.addEventListener('blur', () => {
      if (jogPress.active?.button === button) jogPress.release(false);
    });
  }
  window.addEventListener('blur', () => jogPress.release(false));
  document.addEventListener('visibilitychange', () => {
    if (document.hidden) jogPress.release(false);
  });

  const stop = $('[data-action="stop"]');
  stop.addEventListener('pointerdown', () => handle.stop());
  stop.addEventListener('click', (event) => {
    if (event.detail === 0) handle.stop();
  });

  for (const button of $$('[data-mode]')) {
    const mode = button.dataset.mode;
    if (oneOf(config.modes, mode)) button.addEventListener('click', () => handle.setMode(mode));
  }
  for (const button of $$('[data-step]')) button.addEventListener('click', () => handle.setStep(Number(button.dataset.step)));
  for (const button of $$('[data-view]')) {
    const view = button.dataset.view;
    if (oneOf(config.views, view)) {
      button.addEventListener('click', () => {
        if (handle.setView(view) === null) showView(view);
      });
    }
  }
  const slider = $as('#override', HTMLInputElement);
  slider.addEventListener('input', () => handle.setOverride(Number(slider.value)));
  $('[data-action="home"]').addEventListener('click', () => handle.home());
  $('#status-clear').addEventListener('click', () => handle.clearMessage());

  const targets = new TargetFields(handle, config);
  readouts.targets = targets;
  targets.follow(handle.state());
  $('[data-action="take-current"]').addEventListener('click', () => targets.reset());
  $('[data-action="move-to"]').addEventListener('click', () => targets.go());
  for (const input of targets.inputs) {
    input.addEventListener('keydown', (event) => {
      if (event.key === 'Enter') targets.go();
    });
  }

  readouts.extra.push(wireStep(handle, config));
  wireTimeScale(handle, readouts);
  wireAccessibility(readouts);

  $('#store-form').addEventListener('submit', async (event) => {
    event.preventDefault();
    const name = $as('#position-name', HTMLInputElement);
    const number = $as('#position-number', HTMLInputElement);
    const text = name.value.trim();
    /** @type {number | null} */
    let asNumber = null;
    if (number.value.trim() !== '') {
      const n = number.value.trim();
      if (!/^\d+$/.test(n)) {
        showFieldError('#store-error', number, tf('number_not_integer', { field: t(lang, 'field_number'), text: n, max: config.max_positions }));
        return;
      }
      asNumber = Number(n);
    }
    // Storing over a position that exists asks first (in the page, keyboard operable).
    const positions = handle.state().positions;
    const existing = asNumber !== null
      ? positions.find((p) => p.number === asNumber)
      : /^\d+$/.test(text) ? positions.find((p) => p.number === Number(text))
        : text !== '' ? positions.find((p) => p.name === text) : undefined;
    if (existing) {
      const now = handle.state().joints_deg;
      const ok = await confirmDialog(
        tf('confirm_overwrite_title', { p: positionLabel(existing) }),
        tf('confirm_overwrite_text', {
          old: existing.joints_deg.map((v) => fmt(v, 2)).join('; '),
          now: now.map((v) => fmt(v, 2)).join('; '),
        }));
      if (!ok) return;
    }
    let refused;
    if (asNumber !== null) {
      // "as number n": `storeAt` (the name, if any, goes with it; else an old name stays).
      refused = handle.storeAt(asNumber, text === '' ? null : text);
    } else if (text === '') {
      // Neither: the lowest free number, without a name.
      const taken = new Set(handle.state().positions.map((p) => p.number));
      let free = 1;
      while (taken.has(free)) free += 1;
      refused = handle.storeAt(free, null);
    } else {
      // A new name takes the lowest free number; digits only ("12") mean number 12.
      refused = handle.store(text);
    }
    if (refused === null) {
      name.value = '';
      number.value = '';
    }
  });
  const positionList = $('#position-list');
  positionList.addEventListener('click', (event) => {
    if (!(event.target instanceof Element)) return;
    const goto = event.target.closest('[data-goto]')?.getAttribute('data-goto');
    const remove = event.target.closest('[data-delete]')?.getAttribute('data-delete');
    const rename = event.target.closest('[data-rename]')?.getAttribute('data-rename');
    if (goto != null) handle.goTo(goto);
    if (remove != null) handle.delete(remove);
    if (rename != null) startRename(handle, Number(rename), readouts);
  });

  for (const button of $$('[data-gripper]')) {
    const state = button.dataset.gripper;
    if (state === 'open' || state === 'closed') button.addEventListener('click', () => handle.gripper(state));
  }
  $('[data-action="undo"]').addEventListener('click', () => undoRedo.undo());
  $('[data-action="redo"]').addEventListener('click', () => undoRedo.redo());
  $('#tool-form').addEventListener('submit', (event) => {
    event.preventDefault();
    const tool = $as('#tool-mm', HTMLInputElement);
    const mm = readNumber(tool, t(lang, 'field_tool'), '#tool-error');
    if (mm === null) return;
    handle.setTool(mm);
    tool.blur();
  });
  wireTeaching(handle, readouts);

  for (const button of $$('[data-lang-set]')) {
    const chosen = button.dataset.langSet;
    if (!isLang(chosen)) continue;
    button.addEventListener('click', () => {
      targets.relabel(lang, chosen);
      lang = chosen;
      try {
        localStorage.setItem('rm501.lang', lang);
      } catch {
        // storage blocked: the choice lasts for this page only
      }
      applyLanguage(document, lang);
      applyJointNames();
      labelStepButtons();
      handle.setLanguage(lang);
      readouts.invalidate();
    });
  }
  const plotMode = $as('#plot-mode', HTMLSelectElement);
  plotMode.addEventListener('change', () => readouts.invalidate());
  // The s(t) picture ("start and stop together") one click away.
  $('#plot-st').addEventListener('click', () => {
    plotMode.value = plotMode.value === 'normalised' ? 'change' : 'normalised';
    readouts.invalidate();
  });
}

// ---------------------------------------------------------------------------------------------
// The "move to joint angles" fields: they follow the arm until one is edited; an edited field
// keeps its text and is marked where it differs from the arm; Go sends the edited values and the
// arm's own for the rest; "↺" drops the edits.

class TargetFields {
  /**
   * @param {TeachboxHandle} handle
   * @param {PageConfig} config
   */
  constructor(handle, config) {
    this.handle = handle;
    this.inputs = targetJointInputs(config);
    /** @type {boolean[]} */
    this.edited = this.inputs.map(() => false);
    this.signature = '';
    this.inputs.forEach((input, i) => {
      input.addEventListener('input', () => {
        this.edited[i] = true;
        input.setAttribute('aria-invalid', 'false');
        this.signature = '';
      });
    });
  }

  /** Drops the edits: every field shows the arm again. */
  reset() {
    this.edited = this.edited.map(() => false);
    this.signature = '';
    this.follow(this.handle.state());
    showFieldError('#target-error', null, null);
  }

  /**
   * Before the language changes: edited texts are re-written with the new decimal separator.
   * @param {Lang} from
   * @param {Lang} to
   */
  relabel(from, to) {
    this.inputs.forEach((input, i) => {
      if (!this.edited[i]) return;
      const value = parseDecimal(input.value, from);
      if (value === null) return;
      const text = String(value).replace('-', '\u2212');
      input.value = to === 'de' ? text.replace('.', ',') : text;
    });
    this.signature = '';
  }

  /** @param {PageState} state */
  follow(state) {
    this.inputs.forEach((input, i) => {
      if (this.edited[i]) return;
      const text = fieldText(state.joints_deg[i]);
      if (input.value !== text) input.value = text;
    });
  }

  /** @param {PageState} state */
  update(state) {
    const signature = `${lang}|${state.joints_deg.join(',')}|${this.edited.join(',')}|${this.inputs.map((input) => input.value).join('|')}`;
    if (signature === this.signature) return;
    this.signature = signature;
    this.follow(state);
    /** @type {string[]} */
    const differs = [];
    this.inputs.forEach((input, i) => {
      const value = this.edited[i] ? parseDecimal(input.value, lang) : null;
      const off = this.edited[i] && (value === null || Math.abs(value - state.joints_deg[i]) > 5e-4);
      input.classList.toggle('differs', off);
      input.closest('label')?.classList.toggle('differs', off);
      if (off) {
        differs.push(fill(t(lang, 'target_differs_item'), {
          joint: `θ${i + 1}`, value: value === null ? `„${input.value.trim()}“` : fmt(value, 3), arm: fmt(state.joints_deg[i], 3),
        }));
      }
    });
    const note = $('#target-diff');
    note.hidden = differs.length === 0;
    note.textContent = differs.length ? tf('target_differs', { list: differs.join(', ') }) : '';
  }

  /** Go: the edited values, the arm's own for the fields not edited. */
  go() {
    const joints = this.handle.state().joints_deg;
    /** @type {number[]} */
    const target = [];
    for (let i = 0; i < this.inputs.length; i += 1) {
      if (!this.edited[i]) {
        target.push(joints[i]);
        continue;
      }
      const value = readNumber(this.inputs[i], `θ${i + 1}`, '#target-error');
      if (value === null) {
        this.inputs[i].focus();
        return;
      }
      target.push(value);
    }
    if (this.handle.moveToJoints(target) === null) {
      // Taken: the fields follow the arm again (it is on its way to these values).
      this.edited = this.edited.map(() => false);
      this.signature = '';
    }
  }
}

/**
 * The free step entry beside the presets: Enter (or leaving the field) sets it; it shows the
 * step while that is none of the presets.
 * @param {TeachboxHandle} handle
 * @param {PageConfig} config
 */
function wireStep(handle, config) {
  const input = $as('#step-free', HTMLInputElement);
  const apply = () => {
    if (input.value.trim() === '' || input.dataset.shown === input.value) return;
    // A text is judged once (leaving the field after Enter does not judge it again).
    input.dataset.shown = input.value;
    const step = readNumber(input, t(lang, 'field_step'), '#step-error');
    if (step === null) return;
    if (handle.setStep(step) === null) input.dataset.shown = input.value;
  };
  input.addEventListener('keydown', (event) => {
    if (event.key === 'Enter') {
      event.preventDefault();
      input.dataset.shown = '';
      apply();
    }
  });
  input.addEventListener('change', apply);
  input.addEventListener('input', () => input.setAttribute('aria-invalid', 'false'));
  /** @param {PageState} state */
  const show = (state) => {
    const preset = config.step_choices.some((step) => Math.abs(step - state.step) < 1e-12);
    input.classList.toggle('active', !preset);
    input.title = tf('step_free_title', { max: fmt(config.step_max, 0) });
    if (document.activeElement === input) return;
    const text = preset ? '' : fieldText(state.step, 4);
    input.value = text;
    input.dataset.shown = text;
  };
  let signature = '';
  return /** @param {PageState} state */ (state) => {
    const now = `${lang}|${state.step}|${document.activeElement === input}`;
    if (now === signature) return;
    signature = now;
    show(state);
  };
}

/** The slow-motion choices (`handle.setTimeScale`, 0.05 … 1). */
const TIME_SCALE_TEXT = { 1: '1×', 0.25: '¼×', 0.1: '1/10×' };

/**
 * @param {TeachboxHandle} handle
 * @param {Readouts} readouts
 */
function wireTimeScale(handle, readouts) {
  const setTimeScale = extras(handle).setTimeScale;
  const available = typeof setTimeScale === 'function';
  let chosen = 1;
  for (const button of $$('[data-time-scale]')) {
    const scale = Number(button.dataset.timeScale);
    button.addEventListener('click', () => {
      const set = extras(handle).setTimeScale;
      if (typeof set !== 'function') return;
      if (set.call(handle, scale) === null) chosen = scale;
      readouts.invalidate();
    });
  }
  let signature = '';
  readouts.extra.push((state) => {
    const scale = stateExtras(state).time_scale ?? chosen;
    const now = `${lang}|${available}|${scale}`;
    if (now === signature) return;
    signature = now;
    for (const button of $$('[data-time-scale]')) {
      const b = /** @type {HTMLButtonElement} */ (button);
      b.disabled = !available;
      b.title = available ? t(lang, 'slow_motion_title') : t(lang, 'slow_motion_unavailable');
      b.setAttribute('aria-pressed', String(Math.abs(Number(b.dataset.timeScale) - scale) < 1e-9));
    }
    const badge = $('#slow-badge');
    badge.hidden = !(scale < 1);
    const label = /** @type {Record<string, string>} */ (TIME_SCALE_TEXT)[String(scale)] ?? `${fmt(scale, 2)}×`;
    badge.textContent = `${tf('slow_badge', { x: label })}`;
  });
}

/**
 * Asks in the page (a modal `<dialog>`: Tab between the buttons, Enter chooses, Esc cancels).
 * @param {string} title
 * @param {string} text
 * @returns {Promise<boolean>} whether "overwrite" was chosen
 */
function confirmDialog(title, text) {
  const dialog = $as('#confirm-dialog', HTMLDialogElement);
  $('#confirm-title').textContent = title;
  $('#confirm-text').textContent = text;
  const form = dialog.querySelector('form');
  return new Promise((resolve) => {
    // The answer is taken when it is given: the button's submit (a click or Enter) and Esc's
    // `cancel` come at once, while `close` is a task that a busy page may run much later, when
    // a question asked since would already have reset `returnValue` (and an "Overwrite" would
    // store a pose the arm had moved on from). `close` stays the answer for any other way out.
    let answered = false;
    /** @param {boolean} ok */
    const answer = (ok) => {
      if (answered) return;
      answered = true;
      form?.removeEventListener('submit', onSubmit);
      dialog.removeEventListener('cancel', onCancel);
      dialog.removeEventListener('close', onClose);
      resolve(ok);
    };
    /** @param {SubmitEvent} event */
    const onSubmit = (event) => answer(event.submitter instanceof HTMLButtonElement && event.submitter.value === 'ok');
    const onCancel = () => answer(false);
    // A `close` that arrives while the dialog is open again is the previous question's late
    // task (CI: it came after this question was asked and answered it "no" before the user did).
    const onClose = () => {
      if (!dialog.open) answer(dialog.returnValue === 'ok');
    };
    dialog.returnValue = '';
    form?.addEventListener('submit', onSubmit);
    dialog.addEventListener('cancel', onCancel);
    dialog.addEventListener('close', onClose);
    dialog.showModal();
    $('#confirm-cancel').focus();
  });
}

/**
 * A jog key for the eye: "y+" → "Y+", "j2-" → "J2−".
 * @param {string} key
 */
function jogKeyText(key) {
  return key.toUpperCase().replace('-', '−');
}

/**
 * The teaching parts (issue 9): the situations menu, the Δ policy and the comparison, the worked
 * computation, the table clearance. Each part needs its handle method and stays hidden without it.
 * @param {TeachboxHandle} handle
 * @param {Readouts} readouts
 */
function wireTeaching(handle, readouts) {
  const x = extras(handle);

  // Situations: one click sets the task's situation up; the box says what will happen and why,
  // and "Run the jog" runs the armed key.
  const list = $('#situation-list');
  /** @type {SituationInfo[]} */
  const situations = typeof x.situations === 'function' ? x.situations.call(handle) ?? [] : [];
  for (const info of situations) SITUATION_TITLES.set(info.name, info);
  $('#situation-unavailable').hidden = situations.length > 0;
  list.hidden = situations.length === 0;
  const buildSituations = () => {
    list.replaceChildren(...situations.map((info) => el('button', {
      type: 'button', 'data-situation': info.name, text: lang === 'de' ? info.title_de : info.title_en,
    })));
  };
  buildSituations();
  list.addEventListener('click', (event) => {
    const button = event.target instanceof Element ? event.target.closest('[data-situation]') : null;
    const name = button?.getAttribute('data-situation');
    if (!name || typeof x.situation !== 'function') return;
    x.situation.call(handle, name);
    readouts.invalidate();
  });
  const run = $as('[data-action="run-situation"]', HTMLButtonElement);
  run.addEventListener('click', () => {
    const armed = stateExtras(handle.state()).situation;
    if (armed) handle.jog(armed.jog);
  });
  let situationSignature = '';
  readouts.extra.push((state) => {
    const armed = stateExtras(state).situation ?? null;
    const now = `${lang}|${JSON.stringify(armed)}|${state.moving}`;
    if (now === situationSignature) return;
    if (!situationSignature.startsWith(`${lang}|`)) buildSituations();
    situationSignature = now;
    for (const button of $$('[data-situation]')) button.setAttribute('aria-pressed', String(button.dataset.situation === armed?.name));
    const box = $('#situation-box');
    box.hidden = armed === null;
    if (!armed) return;
    const info = situations.find((s) => s.name === armed.name);
    // A live region: written only when its text changes (not when the arm starts or stops).
    setText($('#situation-title'), armed.title ?? (info ? (lang === 'de' ? info.title_de : info.title_en) : armed.name));
    setText($('#situation-text'), armed.explanation ?? '');
    setText($('#situation-key'), jogKeyText(armed.jog));
    run.disabled = state.moving;
    run.title = tf('run_jog_title', { key: jogKeyText(armed.jog) });
  });

  // The Δ policy (the task's literal Δ or the corrected one) and the literal ↔ corrected comparison.
  const hasPolicy = typeof x.setCorrection === 'function';
  $('#policy-row').hidden = !hasPolicy;
  for (const button of $$('[data-correction]')) {
    button.addEventListener('click', () => {
      if (typeof x.setCorrection === 'function') x.setCorrection.call(handle, button.dataset.correction ?? 'corrected');
      readouts.invalidate();
    });
  }
  const toggle = $as('#comparison-toggle', HTMLInputElement);
  $('#comparison-label').hidden = typeof x.setComparison !== 'function';
  toggle.addEventListener('change', () => {
    if (typeof x.setComparison === 'function') x.setComparison.call(handle, toggle.checked);
    readouts.invalidate();
  });

  // The worked computation: asked for when a new jog starts or the language changes, not per frame.
  const steps = $('#computation-steps');
  const textBox = $as('#computation-text', HTMLTextAreaElement);
  /** @type {Computation | null} */
  let computation = null;
  let computationSignature = '';
  const hasComputation = typeof x.computation === 'function';
  readouts.extra.push((state) => {
    const c = state.correction;
    const plan = state.plan;
    const now = [lang, stateExtras(state).correction_policy, c ? `${c.frame_from}|${c.frame_target}|${c.delta_deg}|${correctionOf(state)?.refused}` : 'none',
      plan ? `${plan.start_deg}|${plan.target_deg}|${plan.duration_secs}` : 'none', state.tool_mm].join('#');
    if (now === computationSignature) return;
    computationSignature = now;
    computation = hasComputation && typeof x.computation === 'function' ? x.computation.call(handle) ?? null : null;
    const none = $('#computation-none');
    none.hidden = computation !== null;
    // (The steps' box has a fixed height: hidden while there is nothing in it.)
    steps.hidden = computation === null;
    none.textContent = hasComputation ? t(lang, 'computation_none') : t(lang, 'computation_unavailable');
    $as('[data-action="copy-computation"]', HTMLButtonElement).disabled = computation === null;
    steps.replaceChildren(...(computation?.steps ?? []).map((step) => el('li', {},
      el('h3', { text: step.title }),
      el('pre', { text: step.lines.join('\n') }))));
    textBox.value = computation?.markdown ?? '';
    if (!computation) textBox.hidden = true;
  });
  $('[data-action="copy-computation"]').addEventListener('click', async () => {
    if (!computation) return;
    const note = $('#computation-note');
    note.hidden = false;
    try {
      await navigator.clipboard.writeText(computation.markdown);
      note.dataset.kind = 'ok';
      note.textContent = t(lang, 'copied');
      textBox.hidden = true;
    } catch {
      // No clipboard (permission, http): the text, selected, for Ctrl+C.
      textBox.hidden = false;
      textBox.value = computation.markdown;
      textBox.focus();
      textBox.select();
      note.dataset.kind = 'warn';
      note.textContent = t(lang, 'copy_selected');
    }
  });

  // The table clearance (a workspace limit for motion).
  const tableForm = $('#table-form');
  const table = $as('#table-mm', HTMLInputElement);
  tableForm.hidden = typeof x.setTableClearance !== 'function';
  tableForm.addEventListener('submit', (event) => {
    event.preventDefault();
    const mm = readNumber(table, t(lang, 'field_table'), '#table-error');
    if (mm === null || typeof x.setTableClearance !== 'function') return;
    x.setTableClearance.call(handle, mm);
    table.blur();
  });
  let tableSignature = '';
  readouts.extra.push((state) => {
    const mm = stateExtras(state).table_clearance_mm;
    const now = `${lang}|${mm}|${document.activeElement === table}`;
    if (now === tableSignature || mm === undefined) return;
    tableSignature = now;
    if (document.activeElement !== table) table.value = fieldText(mm, 2);
  });
}

/**
 * Turns the name cell of position `number` into an input: Enter or leaving it renames
 * (`renamePosition`; empty removes the name; the same name again changes nothing). Escape stays
 * the emergency stop everywhere on the page, so it does not cancel here.
 * @param {TeachboxHandle} handle
 * @param {number} number
 * @param {Readouts} readouts
 */
function startRename(handle, number, readouts) {
  const row = document.querySelector(`#position-list [data-position="${number}"]`);
  const cell = row?.querySelector('.name');
  if (!(cell instanceof HTMLElement)) return;
  const position = handle.state().positions.find((p) => p.number === number);
  const input = el('input', { type: 'text', class: 'rename-input', 'aria-label': tf('rename_input', { p: number }) });
  input.value = position?.name ?? '';
  input.maxLength = readouts.config.name_max_chars;
  let done = false;
  const finish = () => {
    if (done) return;
    done = true;
    const name = input.value.trim();
    if (name !== (position?.name ?? '')) handle.renamePosition(number, name === '' ? null : name);
    input.blur();
    readouts.invalidate();
  };
  input.addEventListener('keydown', (event) => {
    if (event.key === 'Enter') {
      event.preventDefault();
      finish();
    }
  });
  input.addEventListener('blur', finish);
  cell.replaceChildren(input);
  input.focus();
  input.select();
}

/** @type {Record<string, string | undefined>} */
const LETTER_JOGS = { q: 'x+', a: 'x-', w: 'y+', s: 'y-', e: 'z+', d: 'z-' };

/** @param {EventTarget | null} target */
function isTyping(target) {
  return target instanceof HTMLElement && (target.isContentEditable || ['INPUT', 'TEXTAREA', 'SELECT'].includes(target.tagName));
}

/**
 * @param {TeachboxHandle} handle
 * @param {JogPress} jogPress
 * @param {{ undo: () => unknown, redo: () => unknown }} undoRedo
 */
function wireKeyboard(handle, jogPress, undoRedo) {
  document.addEventListener('keydown', (event) => {
    // Ctrl+Z / Ctrl+Shift+Z (and Ctrl+Y): the document's undo and redo; in a text field the
    // field's own undo.
    const key = event.key.toLowerCase();
    if ((event.ctrlKey || event.metaKey) && !event.altKey && (key === 'z' || key === 'y')) {
      if (isTyping(event.target) || event.repeat) return;
      event.preventDefault();
      if (key === 'y' || event.shiftKey) undoRedo.redo();
      else undoRedo.undo();
      return;
    }
    if (event.ctrlKey || event.metaKey || event.altKey) return;
    if (event.key === 'Escape') {
      handle.stop();
      jogPress.release(false);
      return;
    }
    // An open dialog (the overwrite question) takes the keys: no jogs behind it.
    if (document.querySelector('dialog[open]')) return;
    if (isTyping(event.target)) return;
    // Space or Enter on a focused jog key works like its mouse button: a short press jogs one
    // step, a longer one holds (hold-to-jog) until the key is let go. While the arm moves, Space
    // stays the emergency stop, on a jog key too.
    const jogKey = event.target instanceof Element ? event.target.closest('[data-jog]') : null;
    if (jogKey instanceof HTMLButtonElement && (event.key === ' ' || event.key === 'Enter')) {
      event.preventDefault();
      if (event.repeat) return;
      const now = handle.state();
      if (event.key === ' ' && (now.moving || now.waiting || now.holding)) {
        handle.stop();
        jogPress.release(false);
        return;
      }
      if (!jogKey.disabled && jogKey.dataset.jog) jogPress.press(jogKey.dataset.jog, `key:${event.code}`, jogKey);
      return;
    }
    if (event.key === ' ' || event.code === 'Space') {
      event.preventDefault();
      handle.stop();
      jogPress.release(false);
      return;
    }
    const digit = /^Digit([1-5])$/.exec(event.code);
    const jog = digit ? `j${digit[1]}${event.shiftKey ? '-' : '+'}` : LETTER_JOGS[event.key.toLowerCase()];
    if (jog) {
      event.preventDefault();
      if (!event.repeat) jogPress.press(jog, `key:${event.code}`);
      return;
    }
    if (event.repeat) return;
    if (key === 'h') handle.home();
    if (key === 'm') handle.setMode(handle.state().mode === 'xyz' ? 'joint' : 'xyz');
  });
  document.addEventListener('keyup', (event) => {
    if (event.code === 'Space' && !isTyping(event.target)) event.preventDefault();
    jogPress.releaseSource(`key:${event.code}`, true);
  });
}

// ---------------------------------------------------------------------------------------------
// Accessibility (issue 10 §1): what a screen reader hears. The visible readouts change every
// frame and are no live regions; the announcer speaks only when something happened (a move
// ended, a refusal or the stop appeared, a program run changed its state), and the 3D view's
// and the plot's text alternatives are rewritten only when what they say changed.

/**
 * Writes `text` into `element` only when it differs (a live region would re-announce it).
 * @param {HTMLElement} element
 * @param {string} text
 */
function setText(element, text) {
  if (element.textContent !== text) element.textContent = text;
}

/**
 * Joint angles for the ear: "0,0°; 60,0°; …" (German: the comma is the decimal separator).
 * @param {readonly number[]} joints
 */
function spokenJoints(joints) {
  return joints.map((value) => `${fmt(value, 1)}°`).join(listSeparator());
}

/** The name of the view shown (`#scene` data-view-shown: a preset, or "custom" after a drag or key). */
function viewName() {
  const view = $('#scene').dataset.viewShown ?? 'perspective';
  /** @type {Record<string, 'view_perspective' | 'view_top' | 'view_front' | 'view_side'>} */
  const keys = { perspective: 'view_perspective', top: 'view_top', front: 'view_front', side: 'view_side' };
  const key = keys[view];
  return key ? t(lang, key) : t(lang, 'view_custom');
}

/**
 * Records the view shown: a preset (its button pressed) or "custom" (none pressed).
 * @param {string} view
 */
function showView(view) {
  const canvas = $('#scene');
  if (canvas.dataset.viewShown === view) return;
  canvas.dataset.viewShown = view;
  for (const button of $$('[data-view]')) button.setAttribute('aria-pressed', String(button.dataset.view === view));
}

/**
 * The mode's name as its button says it.
 * @param {string} mode
 */
function modeName(mode) {
  if (mode === 'joint') return t(lang, 'mode_joint');
  if (mode === 'tool') return t(lang, 'mode_tool');
  return t(lang, 'mode_xyz');
}

/**
 * The visually hidden live region `#announcer`: one sentence per event, never per frame.
 */
class Announcer {
  constructor() {
    this.box = $('#announcer');
    this.primed = false;
    /** @type {string | null} */
    this.error = null;
    /** @type {string | null} */
    this.message = null;
    this.active = false;
    this.program = '';
    /** Alternates a trailing no-break space, so the same sentence twice is announced twice. */
    this.flip = false;
  }

  /** @param {PageState} state */
  update(state) {
    const active = state.moving || state.waiting || state.holding || state.motion_phase !== 'idle';
    const program = state.program.status;
    const running = program === 'running';
    /** @type {string[]} */
    const parts = [];
    if (this.primed) {
      // A refusal: at once, also during a move (it is why nothing or less happens).
      if (state.error && state.error !== this.error) parts.push(state.error);
      const messageNew = state.message !== null && state.message !== this.message && state.message !== state.error;
      if (this.active && !active && !running) {
        // The end of a move (or of a hold, after its braking), or the emergency stop.
        if (state.plan?.stopped) parts.push(messageNew && state.message ? state.message : t(lang, 'stopped'));
        else {
          parts.push(tf('announce_move_end', { joints: spokenJoints(state.joints_deg) }));
          if (messageNew && state.message) parts.push(state.message);
        }
      } else if (messageNew && state.message && !active) {
        // A note at rest (stored, deleted, stopped while standing …).
        parts.push(state.message);
      }
      if (program !== this.program) {
        const states = t(lang, 'program_states');
        const status = /** @type {Record<string, string | undefined>} */ (states)[program] ?? program;
        const failed = program === 'failed' && state.program.error ? ` ${state.program.error}` : '';
        parts.push(`${tf('announce_program', { status })}${failed}`);
      }
    }
    this.primed = true;
    this.error = state.error;
    this.message = state.message;
    this.active = active;
    this.program = program;
    if (parts.length === 0) return;
    this.flip = !this.flip;
    this.box.textContent = `${parts.join(' ')}${this.flip ? '\u00a0' : ''}`;
  }
}

/**
 * The 3D view's text alternative (`#scene-desc`, the canvas' aria-describedby): the view, whether
 * the arm moves, its pose at rest, the mode, the correction case and the gripper. Rewritten when
 * one of them changes; during a move only when the move starts and ends.
 * @returns {(state: PageState) => void}
 */
function sceneDescription() {
  const box = $('#scene-desc');
  let signature = '';
  return (state) => {
    const moving = state.moving || state.holding || state.motion_phase !== 'idle';
    const c = correctionOf(state);
    const origin = moving && state.plan ? originText(state.plan.origin) : '';
    const pose = moving ? '' : `${state.joints_deg.map((v) => v.toFixed(1)).join(',')}|${state.tcp_mm.map((v) => v.toFixed(1)).join(',')}`;
    const now = [lang, $('#scene').dataset.viewShown, state.mode, moving, origin, pose,
      c ? `${c.case}|${c.delta_deg.toFixed(2)}|${Boolean(c.refused)}` : 'none', state.gripper].join('#');
    if (now === signature) return;
    signature = now;
    const [title] = c ? t(lang, 'cases')[c.case] ?? [c.case] : [''];
    const caseText = c
      ? tf('scene_case', { case: title, delta: fmt(c.delta_deg, 2), refused: c.refused ? ` (${t(lang, 'refused_word')})` : '' })
      : t(lang, 'scene_case_none');
    const [x, y, z] = state.tcp_mm;
    setText(box, tf('scene_desc', {
      view: viewName(),
      motion: moving ? tf('scene_moving', { origin }) : t(lang, 'scene_at_rest'),
      pose: moving ? '' : tf('scene_pose', { joints: spokenJoints(state.joints_deg), x: fmt(x, 1), y: fmt(y, 1), z: fmt(z, 1) }),
      mode: modeName(state.mode),
      case: caseText,
      gripper: t(lang, 'gripper_states')[state.gripper] ?? state.gripper,
    }).replace(/\s+/g, ' '));
  };
}

/**
 * The joint plot's text alternative (its canvas is role="img"): the move it shows.
 * @returns {(state: PageState) => void}
 */
function plotDescription() {
  const plot = $('#plot');
  let signature = '';
  return (state) => {
    const plan = state.plan;
    const now = plan ? `${lang}|${plan.start_deg}|${plan.target_deg}|${plan.duration_secs}|${plan.stopped}|${plan.leading_joint}` : `${lang}|none`;
    if (now === signature) return;
    signature = now;
    plot.setAttribute('aria-label', plan
      ? tf('plot_desc', {
        origin: originText(plan.origin),
        T: fmt(plan.duration_secs, 2),
        leading: plan.leading_joint ? `J${plan.leading_joint}` : '—',
        stopped: plan.stopped ? ` (${t(lang, 'stopped')})` : '',
      })
      : t(lang, 'plot_desc_none'));
  };
}

/**
 * The announcer and the text alternatives, run with the readouts each frame (each writes only
 * when its signature changed).
 * @param {Readouts} readouts
 */
function wireAccessibility(readouts) {
  const announcer = new Announcer();
  readouts.extra.push((state) => announcer.update(state));
  readouts.extra.push(sceneDescription());
  readouts.extra.push(plotDescription());
}

/** Orbit step of an arrow key on the 3D view, degrees. */
const KEY_ORBIT_DEG = 10;
/** Pan step of Shift + an arrow key, as a fraction of the canvas height. */
const KEY_PAN_FRACTION = 0.05;
/** Zoom factor of + (− zooms back by its inverse). */
const KEY_ZOOM_FACTOR = 1.2;

/**
 * The 3D view by keys while it has the focus: arrows orbit, Shift + arrows pan, + and − zoom,
 * V / Shift+V the next / previous preset view, Home the perspective. The global keys (jogs, Esc,
 * Space) keep working there.
 * @param {TeachboxHandle} handle
 * @param {HTMLCanvasElement} canvas
 * @param {readonly View[]} views `config().views`, in the buttons' order
 */
function wireCameraKeys(handle, canvas, views) {
  // The key hint shown while the view has the focus goes with Esc (which also stops the arm)
  // and comes back with the next focus (WCAG 1.4.13: dismissible).
  canvas.addEventListener('blur', () => canvas.parentElement?.classList.remove('keys-hint-dismissed'));
  canvas.addEventListener('keydown', (event) => {
    if (event.key === 'Escape') canvas.parentElement?.classList.add('keys-hint-dismissed');
    if (event.ctrlKey || event.metaKey || event.altKey) return;
    // π rad per canvas height (crates/web camera.rs ORBIT_RAD_PER_CANVAS_HEIGHT)
    const orbitPx = (canvas.height * KEY_ORBIT_DEG) / 180;
    const panPx = canvas.height * KEY_PAN_FRACTION;
    /** @type {Record<string, [number, number] | undefined>} */
    const arrows = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };
    const arrow = arrows[event.key];
    let custom = true;
    if (arrow) {
      if (event.shiftKey) handle.pan(arrow[0] * panPx, -arrow[1] * panPx);
      else handle.orbit(arrow[0] * orbitPx, arrow[1] * orbitPx);
    } else if (event.key === '+' || event.key === '=' || event.code === 'NumpadAdd') {
      handle.zoom(KEY_ZOOM_FACTOR);
    } else if (event.key === '-' || event.key === '_' || event.key === '−' || event.code === 'NumpadSubtract') {
      handle.zoom(1 / KEY_ZOOM_FACTOR);
    } else if ((event.code === 'KeyV' || event.key === 'Home') && views.length > 0) {
      // From a custom view V goes to the first preset and Shift+V to the last.
      const at = views.findIndex((v) => v === canvas.dataset.viewShown);
      const back = event.shiftKey;
      const next = event.key === 'Home' ? views[0]
        : at < 0 ? views[back ? views.length - 1 : 0]
          : views[(at + (back ? views.length - 1 : 1)) % views.length];
      if (handle.setView(next) === null) showView(next);
      custom = false;
    } else {
      return;
    }
    event.preventDefault();
    if (custom) showView('custom');
    canvas.dataset.cameraKeys = String(Number(canvas.dataset.cameraKeys ?? 0) + 1);
  });
}

/**
 * @param {TeachboxHandle} handle
 * @param {HTMLCanvasElement} canvas
 */
function wireCamera(handle, canvas) {
  /** @type {Map<number, { x: number, y: number }>} */
  const pointers = new Map();
  let panning = false;
  const dpr = () => window.devicePixelRatio || 1;
  const centroid = () => {
    const list = [...pointers.values()];
    return {
      x: list.reduce((sum, p) => sum + p.x, 0) / list.length,
      y: list.reduce((sum, p) => sum + p.y, 0) / list.length,
      spread: list.length === 2 ? Math.hypot(list[0].x - list[1].x, list[0].y - list[1].y) : 0,
    };
  };
  canvas.addEventListener('pointerdown', (event) => {
    canvas.setPointerCapture(event.pointerId);
    pointers.set(event.pointerId, { x: event.clientX, y: event.clientY });
    panning = event.button === 1 || event.button === 2 || event.shiftKey;
    canvas.classList.add('dragging');
    event.preventDefault();
  });
  canvas.addEventListener('pointermove', (event) => {
    const previous = pointers.get(event.pointerId);
    if (!previous) return;
    if (pointers.size === 1) {
      const dx = (event.clientX - previous.x) * dpr();
      const dy = (event.clientY - previous.y) * dpr();
      pointers.set(event.pointerId, { x: event.clientX, y: event.clientY });
      if (dx === 0 && dy === 0) return;
      if (panning || event.shiftKey) handle.pan(dx, dy);
      else handle.orbit(dx, dy);
      showView('custom');
      return;
    }
    const before = centroid();
    pointers.set(event.pointerId, { x: event.clientX, y: event.clientY });
    const after = centroid();
    if (after.x !== before.x || after.y !== before.y) handle.pan((after.x - before.x) * dpr(), (after.y - before.y) * dpr());
    if (before.spread > 0 && after.spread > 0 && after.spread !== before.spread) handle.zoom(after.spread / before.spread);
    showView('custom');
  });
  /** @param {PointerEvent} event */
  const end = (event) => {
    pointers.delete(event.pointerId);
    if (pointers.size === 0) canvas.classList.remove('dragging');
  };
  canvas.addEventListener('pointerup', end);
  canvas.addEventListener('pointercancel', end);
  canvas.addEventListener('contextmenu', (event) => event.preventDefault());
  canvas.addEventListener('wheel', (event) => {
    event.preventDefault();
    const pixels = event.deltaMode === 1 ? event.deltaY * 16 : event.deltaMode === 2 ? event.deltaY * 400 : event.deltaY;
    handle.zoom(Math.exp(-pixels * WHEEL_ZOOM_PER_PX));
    showView('custom');
  }, { passive: false });
  wireCameraKeys(handle, canvas, handle.config().views);
}

/**
 * @param {TeachboxHandle} handle
 * @param {HTMLCanvasElement} canvas
 */
function wireResize(handle, canvas) {
  /** @type {(width: number, height: number) => void} */
  const apply = (width, height) => {
    const w = Math.max(1, Math.round(width));
    const h = Math.max(1, Math.round(height));
    if (canvas.width !== w || canvas.height !== h) {
      canvas.width = w;
      canvas.height = h;
    }
    handle.resize(w, h);
  };
  const observer = new ResizeObserver((entries) => {
    for (const entry of entries) {
      const device = entry.devicePixelContentBoxSize?.[0];
      if (device) {
        apply(device.inlineSize, device.blockSize);
      } else {
        const dpr = window.devicePixelRatio || 1;
        apply(entry.contentRect.width * dpr, entry.contentRect.height * dpr);
      }
    }
  });
  try {
    observer.observe(canvas, { box: 'device-pixel-content-box' });
  } catch {
    observer.observe(canvas);
  }
}

// ---------------------------------------------------------------------------------------------

/**
 * Whether a start-up error is a bundle that could not be fetched or compiled (network, server,
 * cache) rather than a missing GPU.
 * @param {string} text
 */
function isLoadFailure(text) {
  return /Failed to fetch|NetworkError|Importing a module script failed|dynamically imported module|WebAssembly|wasm|Load failed|HTTP \d{3}/i.test(text)
    && !/adapter|no GPU|requestAdapter|WebGPU is not|webgl2? context/i.test(text);
}

/** @param {unknown} error */
function showFatal(error) {
  const detail = errorText(error);
  const load = isLoadFailure(detail);
  $('#gpu-error').hidden = false;
  $('#gpu-error-title').textContent = t(lang, load ? 'load_failed_title' : 'no_gpu_title');
  $('#gpu-error-text').textContent = t(lang, load ? 'load_failed_text' : 'no_gpu_text');
  $('#gpu-error-detail').textContent = detail;
  $('#backend-badge').textContent = '—';
  const status = $('#status');
  status.classList.add('error');
  $('#status-text').textContent = t(lang, load ? 'load_failed_title' : 'no_gpu_title');
}

// ---------------------------------------------------------------------------------------------
// Notes of the page (files; the document's storage is web/storage.js).

/**
 * A page-side note (files, storage) in the teach-in card: `kind` "ok" fades, "error" stays until
 * the next note.
 * @param {string} text
 * @param {'ok' | 'error' | 'warn'} kind
 */
function pageNote(text, kind) {
  const note = $('#file-note');
  note.hidden = false;
  note.textContent = text;
  note.dataset.kind = kind;
  clearTimeout(Number(note.dataset.timer ?? 0));
  if (kind === 'ok') {
    note.dataset.timer = String(setTimeout(() => {
      if (note.textContent === text) note.hidden = true;
    }, 8000));
  }
}

// ---------------------------------------------------------------------------------------------
// Deep links (web/link.js): the state in the URL fragment, the copy button, `link()`, and the
// postMessage bridge for a page that embeds this one in a cross-origin iframe.

/**
 * The page's state as a link: joints, mode, step, language, view, the situation, the correction
 * policy and the document (compressed). A `backend` the page was opened with stays in it.
 * @param {TeachboxHandle} handle
 * @returns {string} a whole URL
 */
function pageLink(handle) {
  const state = handle.state();
  const view = $('#scene').dataset.viewShown;
  /** @type {import('./link.js').LinkState} */
  const link = {
    joints: state.joints_deg,
    mode: state.mode,
    step: state.step,
    lang,
    view: view && view !== 'custom' ? view : undefined,
    situation: state.situation?.name ?? undefined,
    correction: state.correction_policy,
    backend: openedLink.state.backend,
  };
  if (state.positions.length > 0 || state.program.lines.length > 0) {
    const json = handle.documentJson();
    if (typeof json === 'string') link.doc = compressDocument(json);
  }
  const url = new URL(location.href);
  // The fragment carries the language and the backend: the query's copies would only repeat them.
  url.searchParams.delete('lang');
  url.searchParams.delete('backend');
  url.hash = formatFragment(link);
  return url.href;
}

/**
 * Applies a deep link: each part through the handle (so the core checks it like a typed
 * value); the parts not used are said in #link-note with why. Without joints or a situation the
 * arm stays where it is (at home on a fresh page).
 * @param {TeachboxHandle} handle
 * @param {{ state: import('./link.js').LinkState, ignored: import('./link.js').IgnoredPart[] }} link
 */
function applyLink(handle, link) {
  const { state } = link;
  /** @type {{ part: string, value: string, reason: string }[]} */
  const ignored = link.ignored.map((i) => ({ ...i, reason: t(lang, /** @type {'link_unknown'} */ (i.reason)) }));
  /** @type {(part: string, value: unknown, refusal: string | null) => void} */
  const took = (part, value, refusal) => {
    if (refusal !== null) ignored.push({ part, value: String(value), reason: refusal });
  };
  if (state.lang !== undefined && state.lang !== lang) $(`[data-lang-set="${state.lang}"]`).click();
  let docOpened = false;
  if (state.doc !== undefined) {
    let text = null;
    try {
      text = decompressDocument(state.doc);
    } catch (error) {
      ignored.push({ part: 'doc', value: `${state.doc.slice(0, 20)}…`, reason: errorText(error) });
    }
    if (text !== null) {
      const refused = handle.loadDocument(text);
      took('doc', `${state.doc.slice(0, 20)}…`, refused);
      docOpened = refused === null;
    }
  }
  // A situation sets the pose (it moves there); the joints apply when there is none, or it was refused.
  let situated = false;
  if (state.situation !== undefined) {
    const refused = handle.situation(/** @type {import('./types/teachbox').SituationName} */ (state.situation));
    took('situation', state.situation, refused);
    situated = refused === null;
  }
  if (state.joints !== undefined) {
    if (situated) ignored.push({ part: 'joints', value: state.joints.join(','), reason: t(lang, 'link_situation_sets_pose') });
    else took('joints', state.joints.join(','), handle.placeAt(state.joints));
  }
  if (state.mode !== undefined) took('mode', state.mode, handle.setMode(/** @type {import('./types/teachbox').Mode} */ (state.mode)));
  if (state.step !== undefined) took('step', state.step, handle.setStep(state.step));
  if (state.correction !== undefined && typeof handle.setCorrection === 'function') {
    took('correction', state.correction, handle.setCorrection(/** @type {import('./types/teachbox').CorrectionPolicy} */ (state.correction)));
  }
  if (state.view !== undefined) {
    const view = /** @type {View} */ (state.view);
    const refused = handle.setView(view);
    took('view', view, refused);
    if (refused === null) showView(view);
  }
  // A refused part is a page message, not the core's error of an action the user took.
  if (ignored.length > 0) handle.clearMessage();
  const note = $('#link-note');
  const lines = ignored.map((i) => `${i.part}=${i.value} (${i.reason})`);
  if (lines.length > 0) showLinkNote(tf('link_ignored', { parts: lines.join('; ') }), 'warn');
  else if (docOpened) showLinkNote(t(lang, 'link_doc_opened'), 'ok');
  else note.hidden = true;
}

/**
 * Shows `text` in #link-note (an `ok` note goes after 8 s), optionally with the link to copy.
 * @param {string} text
 * @param {'ok' | 'warn' | 'error'} kind
 * @param {string | null} [field] a link to show selected in the field
 */
function showLinkNote(text, kind, field = null) {
  const note = $('#link-note');
  $('#link-note-text').textContent = text;
  note.dataset.kind = kind;
  note.hidden = false;
  const input = $as('#link-field', HTMLInputElement);
  input.hidden = field === null;
  if (field !== null) {
    input.value = field;
    input.focus();
    input.select();
  }
  clearTimeout(Number(note.dataset.timer ?? 0));
  if (kind === 'ok') {
    note.dataset.timer = String(setTimeout(() => {
      if ($('#link-note-text').textContent === text) note.hidden = true;
    }, 8000));
  }
}

/** The handle's intent methods a cross-origin embedding page may call through postMessage. */
const BRIDGE_METHODS = new Set(['setMode', 'setStep', 'setOverride', 'setLanguage', 'setTool', 'jog', 'holdStart', 'holdStop', 'stop',
  'home', 'moveToJoints', 'placeAt', 'store', 'definePosition', 'goTo', 'delete', 'storeAt', 'renamePosition', 'definePositionAt', 'gripper',
  'setProgram', 'checkLine', 'programErrors', 'loadDocument', 'documentJson', 'listing', 'run', 'stepLine', 'pause', 'resume', 'stopProgram', 'undo', 'redo',
  'setCorrection', 'setComparison', 'setTableClearance', 'setTimeScale', 'situations', 'situation', 'computation', 'clearMessage', 'setView',
  'config', 'state', 'link']);

/**
 * The origins allowed to drive the page through postMessage: its own, and those listed in
 * `?parent=` (comma-separated, e.g. `?embed=1&parent=https://kurs.example.org`).
 * @returns {Set<string>}
 */
function bridgeOrigins() {
  const origins = new Set([location.origin]);
  for (const entry of (params.get('parent') ?? '').split(',')) {
    try {
      if (entry.trim() !== '') origins.add(new URL(entry.trim()).origin);
    } catch {
      // not a URL: ignored (and so never allowed)
    }
  }
  return origins;
}

/**
 * Wires the deep links: applies the one the page was opened with, follows a changed fragment,
 * the copy button, `handle.link()`, and the postMessage bridge.
 * @param {TeachboxHandle} handle
 * @param {ReturnType<typeof parseFragment>} opened
 */
function wireLinks(handle, opened) {
  /** @type {TeachboxHandle & { link?: () => string }} */ (handle).link = () => pageLink(handle);
  applyLink(handle, opened);
  window.addEventListener('hashchange', () => {
    if (location.hash !== '') applyLink(handle, parseFragment(location.hash));
  });
  $('#copy-link').addEventListener('click', async () => {
    const link = pageLink(handle);
    try {
      await navigator.clipboard.writeText(link);
      showLinkNote(t(lang, 'link_copied'), 'ok');
    } catch {
      showLinkNote(t(lang, 'link_copy_failed'), 'warn', link);
    }
  });
  const origins = bridgeOrigins();
  window.addEventListener('message', (event) => {
    const data = event.data;
    if (typeof data !== 'object' || data === null || data.rm501 !== 'call') return;
    const source = /** @type {Window | null} */ (event.source);
    if (!source) return;
    /** @type {(answer: object) => void} */
    const answer = (body) => source.postMessage({ rm501: 'answer', id: data.id ?? null, ...body }, event.origin === 'null' ? '*' : event.origin);
    if (!origins.has(event.origin)) {
      answer({ error: `origin ${event.origin} may not drive this page (the page obeys only the origins listed in its ?parent=)` });
      return;
    }
    const method = data.method;
    if (typeof method !== 'string' || !BRIDGE_METHODS.has(method)) {
      answer({ error: `unknown method: ${String(method).slice(0, 40)}` });
      return;
    }
    const args = Array.isArray(data.args) ? data.args : [];
    const target = /** @type {Record<string, unknown>} */ (/** @type {unknown} */ (handle))[method];
    if (typeof target !== 'function') {
      answer({ error: `not in this version: ${method}` });
      return;
    }
    try {
      answer({ result: target.apply(handle, args) });
    } catch (error) {
      answer({ error: errorText(error) });
    }
  });
}

// ---------------------------------------------------------------------------------------------
// Files: open (picker or drop), save the document, export the listing.

/**
 * Offers `text` as a download named `name`.
 * @param {string} name
 * @param {string} text
 * @param {string} type
 */
function download(name, text, type) {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const link = document.createElement('a');
  link.href = url;
  link.download = name;
  link.hidden = true;
  document.body.append(link);
  link.click();
  link.remove();
  setTimeout(() => URL.revokeObjectURL(url), 10_000);
}

/**
 * @param {TeachboxHandle} handle
 */
function wireFiles(handle) {
  const input = $as('#file-input', HTMLInputElement);
  /** @param {File} file */
  const open = async (file) => {
    let text;
    try {
      text = await file.text();
    } catch (error) {
      pageNote(tf('file_unreadable', { name: file.name, error: errorText(error) }), 'error');
      return;
    }
    // The core reads JSON or a Movemaster listing; a bad file changes nothing and says why.
    const refused = handle.loadDocument(text);
    if (refused === null) pageNote(tf('file_opened', { name: file.name }), 'ok');
    else pageNote(tf('file_not_opened', { name: file.name, error: refused }), 'error');
  };
  $('[data-action="open-file"]').addEventListener('click', () => input.click());
  input.addEventListener('change', () => {
    const file = input.files?.[0];
    if (file) open(file).finally(() => { input.value = ''; });
  });
  $('[data-action="save-file"]').addEventListener('click', () => {
    download('rm501-document.json', handle.documentJson(), 'application/json');
    pageNote(tf('file_saved', { name: 'rm501-document.json' }), 'ok');
  });
  $('[data-action="export-listing"]').addEventListener('click', () => {
    const listing = handle.listing();
    if (typeof listing === 'string') {
      download('rm501-program.txt', listing, 'text/plain');
      pageNote(tf('file_saved', { name: 'rm501-program.txt' }), 'ok');
    } else {
      pageNote(tf('listing_refused', { error: listing.error }), 'error');
    }
  });

  // Drag and drop anywhere on the page.
  /** @param {DragEvent} event */
  const hasFiles = (event) => [...(event.dataTransfer?.types ?? [])].includes('Files');
  let depth = 0;
  document.addEventListener('dragenter', (event) => {
    if (!hasFiles(event)) return;
    depth += 1;
    document.body.classList.add('dropping');
  });
  document.addEventListener('dragover', (event) => {
    if (!hasFiles(event)) return;
    event.preventDefault();
    if (event.dataTransfer) event.dataTransfer.dropEffect = 'copy';
  });
  document.addEventListener('dragleave', (event) => {
    if (!hasFiles(event)) return;
    depth = Math.max(0, depth - 1);
    if (depth === 0) document.body.classList.remove('dropping');
  });
  document.addEventListener('drop', (event) => {
    if (!hasFiles(event)) return;
    event.preventDefault();
    depth = 0;
    document.body.classList.remove('dropping');
    const file = event.dataTransfer?.files[0];
    if (file) open(file);
  });
}

/** @type {Record<Backend, string>} */
const BACKEND_NAMES = { webgpu: 'WebGPU', webgl2: 'WebGL2' };

async function main() {
  registerOffline();
  let created;
  try {
    created = await createPageHandle();
  } catch (error) {
    showFatal(error);
    return;
  }
  const { handle, canvas } = created;
  const config = handle.config();
  applyConfig(config);
  window.teachbox = handle;
  handle.setLanguage(lang);
  const backend = handle.backend;
  $('#backend-badge').textContent = BACKEND_NAMES[backend] ?? String(backend);
  document.body.dataset.backend = backend;

  // The document survives a reload, a second tab, a full or blocked storage (web/storage.js); a
  // merged program waits while the editor holds a draft the core has not taken.
  const store = new DocumentStore(handle, config.home_name, { note: pageNote, download, draftPending: () => editor.dirty() });
  store.restore();
  wireLinks(handle, openedLink);
  // The readouts save on every change; a reload can come before the next frame, so save then too.
  window.addEventListener('pagehide', () => {
    if (!handle.hasPanicked()) store.save(handle.state(), true);
  });
  const editor = new ProgramEditor(handle);
  const readouts = new Readouts(canvas, config, editor, store);
  const jogPress = new JogPress(handle);
  /** Undo: edits the core has not taken are discarded first, then the core's history. */
  const undoRedo = {
    undo: () => (editor.dirty() ? editor.discard() : handle.undo()),
    redo: () => handle.redo(),
  };
  wireResize(handle, canvas);
  wireCamera(handle, canvas);
  wirePendant(handle, config, readouts, jogPress, undoRedo);
  wireFiles(handle);
  wireKeyboard(handle, jogPress, undoRedo);
  // A new action begins: a field error and the page's own refusal of an earlier one are no longer
  // current (the action's own check shows it again if it still holds).
  document.addEventListener('pointerdown', (event) => {
    if (event.target instanceof Element && event.target.closest('button, input, select, summary') && !event.target.closest('dialog')) clearFieldErrors();
  }, true);
  document.addEventListener('keydown', (event) => {
    if (event.key === 'Enter' || !isTyping(event.target)) clearFieldErrors();
  }, true);
  // The status line stays on screen (sticky); the 3D view sticks below it on a tablet or phone.
  const status = $('#status');
  new ResizeObserver(() => {
    document.documentElement.style.setProperty('--status-h', `${status.offsetHeight}px`);
  }).observe(status);

  let firstFrame = true;
  let panicShown = false;
  const reader = new FrameReader(handle);
  // A hidden or frozen tab gets no frames: on its return the arm goes on from where the core has
  // it, not with a burst that catches up on the time away.
  document.addEventListener('visibilitychange', () => {
    if (document.hidden) handle.pauseClock();
  });
  document.addEventListener('freeze', () => handle.pauseClock());
  const viewLost = $('#view-lost');
  /** @param {DOMHighResTimeStamp} time */
  const loop = (time) => {
    const started = performance.now();
    handle.frame(time);
    if (firstFrame) {
      firstFrame = false;
      window.rm501FirstFrameMs = performance.now();
    }
    if (handle.hasPanicked()) {
      if (!panicShown) {
        panicShown = true;
        $('#status').classList.add('error');
        $('#status-text').textContent =
          lang === 'de' ? 'Interner Fehler (panic) – bitte die Seite neu laden.' : 'Internal error (panic) – please reload the page.';
      }
      return;
    }
    const state = reader.read();
    readouts.update(state);
    // While the GPU is being re-created nothing is drawn: say so (the arm goes on).
    if (viewLost.hidden === state.view_lost) viewLost.hidden = !state.view_lost;
    // After repeated failures the recovery stops: the note says so for good, and what to try.
    const gaveUp = state.view_gave_up === true;
    if (viewLost.classList.contains('gave-up') !== gaveUp) {
      viewLost.classList.toggle('gave-up', gaveUp);
      // (data-i18n on the text, so that a language switch writes the same note in the other
      // language and leaves the button.) On WebGPU the note offers the WebGL2 path at once: a
      // reload with ?backend=webgl2 (the document is in localStorage; nothing is lost).
      const key = gaveUp ? 'view_gave_up' : 'view_lost';
      delete viewLost.dataset.i18n;
      const retry = gaveUp && state.backend === 'webgpu'
        ? el('button', { type: 'button', class: 'view-retry', 'data-i18n': 'view_retry_webgl2', text: t(lang, 'view_retry_webgl2') })
        : null;
      retry?.addEventListener('click', () => {
        const target = new URL(location.href);
        target.searchParams.set('backend', 'webgl2');
        location.assign(target.toString());
      });
      viewLost.replaceChildren(...nodes(el('span', { 'data-i18n': key, text: t(lang, key) }), retry));
    }
    // Everything the page did this frame, counted in frameStats().page_*.
    handle.recordPageFrame(performance.now() - started);
    requestAnimationFrame(loop);
  };
  requestAnimationFrame(loop);
}

main();
