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
/** @typedef {import('./types/teachbox').PageConfig} PageConfig */
/** @typedef {import('./types/teachbox').Backend} Backend */
/** @typedef {import('./types/teachbox').Lang} Lang */
/** @typedef {import('./types/teachbox').JogKey} JogKey */
/** @typedef {import('./types/teachbox').MoveOrigin} MoveOrigin */
/** @typedef {import('./types/teachbox').MotionPhase} MotionPhase */
/** @typedef {import('./types/teachbox').PositionReport} PositionReport */
/** @typedef {import('./types/teachbox').ProjectionReport} ProjectionReport */
/** @typedef {import('./i18n.js').TextKey} TextKey */

import { applyLanguage, isLang, LANGS, t } from './i18n.js';
import { isPlotMode, JointPlot } from './plot.js';

/** Press longer than this and a jog key jogs continuously (hold-to-jog). */
const HOLD_DELAY_MS = 300;
/** Wheel zoom per pixel of wheel delta. */
const WHEEL_ZOOM_PER_PX = 0.0015;

const params = new URLSearchParams(location.search);
const forcedBackend = params.get('backend');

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

/**
 * A caught value as text (wasm-bindgen rejects with strings, the browser with Errors).
 * @param {unknown} error
 * @returns {string}
 */
function errorText(error) {
  if (typeof error === 'object' && error !== null && 'message' in error) return String(error.message);
  return String(error);
}

let lang = initialLanguage();
applyLanguage(document, lang);
applyJointNames();

/** @returns {Lang} */
function initialLanguage() {
  const fromUrl = params.get('lang');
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
  for (const button of $$('[data-lang-set]')) button.setAttribute('aria-pressed', String(button.dataset.langSet === lang));
}

// ---------------------------------------------------------------------------------------------
// Loading: WebGPU bundle when an adapter exists, else (or when it fails) the WebGL2 bundle.

async function webgpuAdapterAvailable() {
  if (!navigator.gpu) return false;
  try {
    return (await navigator.gpu.requestAdapter()) !== null;
  } catch {
    return false;
  }
}

/**
 * A canvas that had a context of one kind cannot get another: swap in a fresh one.
 * @param {HTMLCanvasElement} old
 * @returns {HTMLCanvasElement}
 */
function freshCanvas(old) {
  const canvas = /** @type {HTMLCanvasElement} */ (old.cloneNode(false));
  old.replaceWith(canvas);
  return canvas;
}

/** @param {HTMLCanvasElement} canvas */
function sizeCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  canvas.width = Math.max(1, Math.round(canvas.clientWidth * dpr));
  canvas.height = Math.max(1, Math.round(canvas.clientHeight * dpr));
}

/** @returns {Promise<{ handle: TeachboxHandle, canvas: HTMLCanvasElement }>} */
async function createHandle() {
  let canvas = $as('#scene', HTMLCanvasElement);
  sizeCanvas(canvas);
  const bundles = [];
  if (forcedBackend === 'webgl2') {
    // wgpu picks WebGPU whenever navigator.gpu offers an adapter; hide it to force WebGL2.
    Object.defineProperty(navigator, 'gpu', { value: undefined, configurable: true });
  } else if (await webgpuAdapterAvailable()) {
    bundles.push('webgpu');
  }
  if (forcedBackend !== 'webgpu') bundles.push('webgl');
  const errors = [];
  for (const bundle of bundles) {
    try {
      /** @type {TeachboxModule} */
      const module = await import(`./pkg/${bundle}/rm501_teachbox.js`);
      await module.default();
      const handle = await module.Teachbox.create(canvas);
      return { handle, canvas };
    } catch (error) {
      errors.push(`pkg/${bundle}: ${errorText(error)}`);
      canvas = freshCanvas(canvas);
      sizeCanvas(canvas);
    }
  }
  if (bundles.length === 0) errors.push(`no bundle fits ?backend=${forcedBackend}`);
  throw new Error(errors.join('\n'));
}

// ---------------------------------------------------------------------------------------------
// Formatting

/**
 * @param {number | null | undefined} value
 * @param {number} digits
 * @returns {string}
 */
function fmt(value, digits) {
  if (value === null || value === undefined || Number.isNaN(value)) return '—';
  const rounded = Math.abs(value) < 0.5 * 10 ** -digits ? 0 : value;
  return rounded.toFixed(digits).replace('-', '−');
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
  return `${mantissa.replace('-', '−')}·10${power}`;
}

/**
 * `class` and `text` set className and textContent; the others are attributes.
 * @typedef {{ class?: string, text?: string, title?: string, type?: string, [data: `data-${string}`]: string }} ElProps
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
 * "X" or "J2". A move's key (`plan.origin.key`) is `{axis}` or `{joint}` with `joint` 0-based
 * (J1 is `{joint: 0}`), unlike `plan.leading_joint`, which is 1-based.
 * @param {JogKey} key
 * @returns {string}
 */
function jogKeyLabel(key) {
  return 'axis' in key ? key.axis.toUpperCase() : `J${key.joint + 1}`;
}

/**
 * @param {MoveOrigin} origin `plan.origin`
 * @returns {string}
 */
function originText(origin) {
  switch (origin.kind) {
    case 'jog': {
      const unit = 'axis' in origin.key ? ' mm' : '°';
      return `${t(lang, 'origin_jog')} ${jogKeyLabel(origin.key)}${origin.sign < 0 ? '−' : '+'} ${fmt(origin.step, origin.step < 1 ? 1 : 0)}${unit}`;
    }
    case 'hold':
      return `${t(lang, 'origin_hold')} ${jogKeyLabel(origin.key)}${origin.sign < 0 ? '−' : '+'}`;
    case 'home':
      return t(lang, 'origin_home');
    case 'move_to':
      return t(lang, 'origin_move_to');
    case 'go_to':
      return `${t(lang, 'origin_go_to')} „${origin.name}“`;
    default:
      // A kind newer than this page (the switch covers every kind the types know).
      return String(/** @type {{ kind?: unknown }} */ (origin).kind ?? '');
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

// ---------------------------------------------------------------------------------------------
// Readouts: each section redraws only when its signature changed.

class Readouts {
  /**
   * @param {HTMLCanvasElement} canvas
   * @param {PageConfig} config
   */
  constructor(canvas, config) {
    this.canvas = canvas;
    this.config = config;
    /** @type {Map<string, string>} */
    this.signatures = new Map();
    this.plot = new JointPlot($as('#plot', HTMLCanvasElement));
    this.plotMode = $as('#plot-mode', HTMLSelectElement);
    this.deltaLabel = $('#delta-label');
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
    this.ik(state);
    this.motion(state);
    this.plotView(state);
    this.positions(state);
    this.settings(state);
  }

  /** @param {PageState} state */
  status(state) {
    const text = state.error ?? state.message ?? null;
    if (this.changed('status', `${lang}|${state.error}|${state.message}`)) {
      const box = $('#status');
      box.classList.toggle('error', Boolean(state.error));
      box.classList.toggle('note', !state.error && Boolean(state.message));
      $('#status-text').textContent = state.error
        ? `${state.error} ${t(lang, 'robot_stays')}`
        : text ?? t(lang, 'ready');
      $('#status-clear').hidden = !text;
    }
    // The core's motion phase (a released hold brakes within the joints' acceleration limits
    // before it is at rest: "braking").
    const motionKey = MOTION_TEXT[state.motion_phase] ?? 'moving';
    if (this.changed('motion-flag', `${lang}|${motionKey}|${state.waiting}`)) {
      const flag = $('#status-motion');
      flag.textContent = `● ${t(lang, motionKey)}${state.waiting ? ` · ${t(lang, 'waiting')}` : ''}`;
      flag.classList.toggle('moving', motionKey !== 'at_rest');
    }
  }

  /** @param {PageState} state */
  modeAndStep(state) {
    if (this.changed('mode', `${state.mode}|${state.step}|${state.step_unit}`)) {
      for (const button of $$('[data-mode]')) button.setAttribute('aria-pressed', String(button.dataset.mode === state.mode));
      $('#jog-xyz').hidden = state.mode !== 'xyz';
      $('#jog-joint').hidden = state.mode !== 'joint';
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
          el('td', { class: 'limit', text: `${Math.round(state.limits_deg[i][0])}…${Math.round(state.limits_deg[i][1])}` }))),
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
    const c = state.correction;
    // The core says whether the correction belongs to the running or last move.
    const stale = Boolean(c) && !state.correction_current;
    if (!this.changed('correction', `${lang}|${stale}|${JSON.stringify(c)}`)) return;
    $('#correction-none').hidden = Boolean(c);
    $('#correction-body').hidden = !c;
    $('#correction-stale').hidden = !stale;
    $('#correction-box').classList.toggle('is-stale', stale);
    if (!c) return;
    const [title, explanation] = t(lang, 'cases')[c.case] ?? [c.case, ''];
    const caseBox = $('#correction-case');
    caseBox.classList.toggle('warn', c.case !== 'normal');
    caseBox.replaceChildren(el('b', { text: `${t(lang, 'case')}: ${title}` }), explanation);
    const undefinedText = lang === 'de' ? 'undefiniert (ATAN2_ERROR)' : 'undefined (ATAN2_ERROR)';
    /** @param {number | null} v */
    const angle = (v) => (v === null || v === undefined ? undefinedText : `${fmt(v, 4)}°`);
    /** @type {[TextKey & ('alpha' | 'alpha_prime' | 'delta_literal' | 'delta_applied' | 'residual_before' | 'residual_after'), string, string?][]} */
    const rows = [
      ['alpha', angle(c.alpha_deg)],
      ['alpha_prime', angle(c.alpha_prime_deg)],
      ['delta_literal', angle(c.delta_literal_deg)],
      ['delta_applied', `${fmt(c.delta_deg, 4)}°`, 'applied'],
      ['residual_before', `${fmtExp(c.residual_uncorrected_mm)} mm`],
      ['residual_after', `${fmtExp(c.residual_target_mm)} mm`],
    ];
    $('#correction-angles tbody').replaceChildren(
      ...rows.map(([key, value, cls]) => el('tr', { class: cls ?? '' }, el('th', { text: t(lang, key) }), el('td', { text: value }))),
    );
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
    if (!this.changed('delta-label', show ? `${x},${y},${c.delta_deg}` : 'hidden')) return;
    this.deltaLabel.hidden = !show;
    if (show) {
      this.deltaLabel.textContent = `Δ = ${fmt(c.delta_deg, 3)}°`;
      this.deltaLabel.style.left = `${x}px`;
      this.deltaLabel.style.top = `${y}px`;
    }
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
        `(${solution.map((v) => fmt(v, 2)).join(', ')})° `,
        el('span', inLimits
          ? { class: 'ok', text: `✓ ${t(lang, 'in_limits')}` }
          : { class: 'bad', text: `✗ ${t(lang, 'out_of_limits')}${joint ? ` (${joint})` : ''}`, title: violation ?? '' }),
        settled ? el('span', { class: 'settled-mark', text: ` ◆ ${t(lang, 'ik_settled')}`, title: t(lang, 'ik_settled_title') }) : null,
        chosen ? el('span', { class: 'ok', text: ` → ${t(lang, 'chosen')}` }) : null,
        where ? el('small', { class: 'where', text: ` ${where}` }) : null,
        hidden ? el('div', { class: 'violation', text: violation }) : null);
    });
    box.replaceChildren(...[
      el('div', { class: `kind ${ik.kind}` },
        el('code', { class: 'kind-task', text: ik.kind_task ?? '' }),
        ` – ${t(lang, 'ik_kinds')[ik.kind] ?? ik.kind}`),
      ik.kind === 'reduction' ? el('p', { class: 'note', text: t(lang, 'ik_reduction_note') }) : null,
      ik.reason ? el('div', { class: 'reason', text: ik.reason }) : null,
      items.length ? el('ol', {}, ...items) : null,
      ik.projection ? projectionLine(ik.projection) : null,
    ].filter((node) => node !== null));
  }

  /** @param {PageState} state */
  motion(state) {
    const plan = state.plan;
    if (!this.changed('plan', plan ? `${lang}|${plan.elapsed_secs}|${plan.duration_secs}|${plan.finished}|${plan.leading_joint}` : `${lang}|none`)) return;
    const box = $('#motion-readout');
    if (!plan) {
      box.replaceChildren(el('span', { class: 'muted', text: t(lang, 'no_move') }));
      return;
    }
    /** @type {(key: 'leading' | 'duration' | 'elapsed' | 'progress', value: string) => HTMLElement} */
    const line = (key, value) => el('div', {}, `${t(lang, key)}: `, el('b', { text: value }));
    box.replaceChildren(
      el('div', { text: originText(plan.origin) }),
      // `plan.leading_joint` is 1-based (J1 is 1), unlike `plan.origin.key.joint`.
      line('leading', plan.leading_joint ? `J${plan.leading_joint}` : '—'),
      line('duration', `${fmt(plan.duration_secs, 3)} s`),
      line('elapsed', `${fmt(Math.min(plan.elapsed_secs, plan.duration_secs || plan.elapsed_secs), 3)} s`),
      line('progress', fmt(plan.progress, 3)),
    );
  }

  /** @param {PageState} state */
  plotView(state) {
    const plan = state.plan;
    const mode = isPlotMode(this.plotMode.value) ? this.plotMode.value : 'change';
    const rect = this.plot.canvas.getBoundingClientRect();
    const signature = plan
      ? `${lang}|${mode}|${rect.width}x${rect.height}|${plan.samples.length}|${plan.start_deg}|${plan.target_deg}|${plan.elapsed_secs}`
      : `${lang}|${rect.width}x${rect.height}|none`;
    if (!this.changed('plot', signature)) return;
    this.plot.draw(plan, {
      mode,
      // 1-based, as the plot's columns θ1…θ5 of `plan.samples` rows [t_secs, θ1…θ5].
      leadingJoint: plan?.leading_joint ?? null,
      texts: { empty: t(lang, 'plot_empty'), unmoved: t(lang, 'plot_unmoved') },
    });
  }

  /** @param {PageState} state */
  positions(state) {
    const signature = JSON.stringify(state.positions);
    const homeName = this.config.home_name;
    if (this.changed('positions-saved', signature)) savePositions(state.positions, homeName);
    // Storing needs the arm at rest (during a move it would be an intermediate pose).
    if (this.changed('store-enabled', `${lang}|${state.moving}`)) {
      const store = $as('[data-action="store"]', HTMLButtonElement);
      store.disabled = state.moving;
      store.title = state.moving ? t(lang, 'store_at_rest') : '';
    }
    if (!this.changed('positions', `${lang}|${signature}`)) return;
    $('#position-list').replaceChildren(
      ...state.positions.map((position) => {
        // The home position (`config.home_name`) is built in: it can be gone to, not stored over
        // or deleted.
        const builtIn = position.name === homeName;
        return el('li', { class: builtIn ? 'builtin' : '' },
          el('span', { text: position.name }),
          el('button', { type: 'button', 'data-goto': position.name, text: t(lang, 'goto') }),
          builtIn
            ? el('small', { class: 'builtin-tag', text: t(lang, 'home_builtin') })
            : el('button', { type: 'button', 'data-delete': position.name, text: t(lang, 'delete'), title: t(lang, 'delete') }),
          el('small', { text: `(${position.joints_deg.map((v) => fmt(v, 1)).join(', ')})°` }));
      }),
    );
  }

  /** @param {PageState} state */
  settings(state) {
    const slider = $as('#override', HTMLInputElement);
    if (this.changed('override', String(state.override_percent))) {
      if (document.activeElement !== slider) slider.value = String(state.override_percent);
      $('#override-value').textContent = `${fmt(state.override_percent, 0)} %`;
    }
    const tool = $as('#tool-mm', HTMLInputElement);
    if (this.changed('tool', String(state.tool_mm)) && document.activeElement !== tool) tool.value = String(state.tool_mm);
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
  targetJointInputs(config).forEach((input, i) => {
    const range = config.joint_ranges_deg[i];
    if (!range) return;
    input.min = String(range.min);
    input.max = String(range.max);
  });

  // Any length > 0 up to the maximum: `min` 0 and `step` "any" let every positive value through
  // and the core refuses 0 with its own message.
  const tool = $as('#tool-mm', HTMLInputElement);
  tool.min = '0';
  tool.step = 'any';
  tool.max = String(config.tool_max_mm);
  tool.placeholder = String(config.tool_default_mm);

  const slider = $as('#override', HTMLInputElement);
  slider.min = String(config.override_percent.min);
  slider.max = String(config.override_percent.max);

  $as('#position-name', HTMLInputElement).maxLength = config.name_max_chars;

  // The step buttons (mm in XYZ mode, degrees in joint mode); `data-step` is the number as JS
  // writes it ("0.1", "10"), which the tests select by.
  $('#step-choices').replaceChildren(
    ...config.step_choices.map((step) => el('button', { type: 'button', 'data-step': String(step), text: String(step) })),
  );

  /** @type {(what: string, page: readonly (string | undefined)[], core: readonly string[]) => void} */
  const same = (what, page, core) => {
    const missing = core.filter((name) => !page.includes(name));
    const unknown = page.filter((name) => name === undefined || !core.includes(name));
    if (missing.length || unknown.length) {
      console.error(`rm501: the page's ${what} differ from the core's config(): missing ${JSON.stringify(missing)}, unknown ${JSON.stringify(unknown)}`);
    }
  };
  same('jog keys', $$('[data-jog]').map((b) => b.dataset.jog), config.jog_keys);
  same('modes', $$('[data-mode]').map((b) => b.dataset.mode), config.modes);
  same('views', $$('[data-view]').map((b) => b.dataset.view), config.views);
  same('languages', $$('[data-lang-set]').map((b) => b.dataset.langSet), config.languages);
  same('texts', LANGS, config.languages);
}

// ---------------------------------------------------------------------------------------------
// Input: jog keys (click = one step, hold = continuous), pendant buttons, keyboard, camera.

/**
 * A jog key pressed: a short press jogs one step, a long one holds.
 * @typedef {{ name: string, source: string, button: HTMLElement | null, holding: boolean,
 *   timer: ReturnType<typeof setTimeout> | null }} Press
 */

class JogPress {
  /** @param {TeachboxHandle} handle */
  constructor(handle) {
    this.handle = handle;
    /** @type {Press | null} */
    this.active = null;
  }

  /**
   * @param {string} name a jog key, one of `config().jog_keys`
   * @param {string} source what pressed it (a button or a keyboard key), to release it again
   * @param {HTMLElement | null} [button]
   */
  press(name, source, button = null) {
    this.release(false);
    /** @type {Press} */
    const press = { name, source, button, holding: false, timer: null };
    press.timer = setTimeout(() => {
      press.timer = null;
      press.holding = true;
      this.handle.holdStart(name);
    }, HOLD_DELAY_MS);
    button?.classList.add('pressed');
    this.active = press;
  }

  /** @param {boolean} [commit] a short press jogs one step; false (pointer left, blur) cancels it */
  release(commit = true) {
    const press = this.active;
    if (!press) return;
    this.active = null;
    press.button?.classList.remove('pressed');
    if (press.timer !== null) {
      clearTimeout(press.timer);
      if (commit) this.handle.jog(press.name);
    } else if (press.holding) {
      this.handle.holdStop();
    }
  }

  /**
   * @param {string} source
   * @param {boolean} [commit]
   */
  releaseSource(source, commit = true) {
    if (this.active?.source === source) this.release(commit);
  }
}

/**
 * @param {TeachboxHandle} handle
 * @param {PageConfig} config
 * @param {Readouts} readouts
 * @param {JogPress} jogPress
 */
function wirePendant(handle, config, readouts, jogPress) {
  for (const button of $$('[data-jog]')) {
    const name = button.dataset.jog ?? '';
    const source = `button:${name}`;
    button.addEventListener('pointerdown', (event) => {
      if (event.button !== 0) return;
      event.preventDefault();
      // Touch captures the pointer implicitly; release it so sliding off the key stops the jog.
      if (button.hasPointerCapture?.(event.pointerId)) button.releasePointerCapture(event.pointerId);
      jogPress.press(name, source, button);
    });
    button.addEventListener('pointerup', () => jogPress.releaseSource(source, true));
    button.addEventListener('pointercancel', () => jogPress.releaseSource(source, false));
    button.addEventListener('pointerleave', () => jogPress.releaseSource(source, false));
    button.addEventListener('contextmenu', (event) => event.preventDefault());
    // Keyboard activation (Enter on a focused key) has no pointer events: one step.
    button.addEventListener('click', (event) => {
      if (event.detail === 0) handle.jog(name);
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
    if (oneOf(config.views, view)) button.addEventListener('click', () => handle.setView(view));
  }
  const slider = $as('#override', HTMLInputElement);
  slider.addEventListener('input', () => handle.setOverride(Number(slider.value)));
  $('[data-action="home"]').addEventListener('click', () => handle.home());
  $('#status-clear').addEventListener('click', () => handle.clearMessage());

  const targetInputs = targetJointInputs(config);
  const takeCurrent = () => {
    const joints = handle.state().joints_deg;
    targetInputs.forEach((input, i) => {
      input.value = String(Math.round(joints[i] * 1000) / 1000);
    });
  };
  takeCurrent();
  $('[data-action="take-current"]').addEventListener('click', takeCurrent);
  $('[data-action="move-to"]').addEventListener('click', () => {
    handle.moveToJoints(targetInputs.map((input) => input.valueAsNumber));
  });
  for (const input of targetInputs) {
    input.addEventListener('keydown', (event) => {
      if (event.key === 'Enter') handle.moveToJoints(targetInputs.map((field) => field.valueAsNumber));
    });
  }

  $('#store-form').addEventListener('submit', (event) => {
    event.preventDefault();
    const name = $as('#position-name', HTMLInputElement);
    if (handle.store(name.value) === null) name.value = '';
  });
  $('#position-list').addEventListener('click', (event) => {
    if (!(event.target instanceof Element)) return;
    const goto = event.target.closest('[data-goto]')?.getAttribute('data-goto');
    const remove = event.target.closest('[data-delete]')?.getAttribute('data-delete');
    if (goto != null) handle.goTo(goto);
    if (remove != null) handle.delete(remove);
  });
  $('#tool-form').addEventListener('submit', (event) => {
    event.preventDefault();
    const tool = $as('#tool-mm', HTMLInputElement);
    handle.setTool(tool.valueAsNumber);
    tool.blur();
  });

  for (const button of $$('[data-lang-set]')) {
    const chosen = button.dataset.langSet;
    if (!isLang(chosen)) continue;
    button.addEventListener('click', () => {
      lang = chosen;
      try {
        localStorage.setItem('rm501.lang', lang);
      } catch {
        // storage blocked: the choice lasts for this page only
      }
      applyLanguage(document, lang);
      applyJointNames();
      handle.setLanguage(lang);
      readouts.invalidate();
    });
  }
  $('#plot-mode').addEventListener('change', () => readouts.invalidate());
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
 */
function wireKeyboard(handle, jogPress) {
  document.addEventListener('keydown', (event) => {
    if (event.ctrlKey || event.metaKey || event.altKey) return;
    if (event.key === 'Escape') {
      handle.stop();
      jogPress.release(false);
      return;
    }
    if (isTyping(event.target)) return;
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
    const key = event.key.toLowerCase();
    if (key === 'h') handle.home();
    if (key === 'm') handle.setMode(handle.state().mode === 'xyz' ? 'joint' : 'xyz');
  });
  document.addEventListener('keyup', (event) => {
    if (event.code === 'Space' && !isTyping(event.target)) event.preventDefault();
    jogPress.releaseSource(`key:${event.code}`, true);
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
      return;
    }
    const before = centroid();
    pointers.set(event.pointerId, { x: event.clientX, y: event.clientY });
    const after = centroid();
    if (after.x !== before.x || after.y !== before.y) handle.pan((after.x - before.x) * dpr(), (after.y - before.y) * dpr());
    if (before.spread > 0 && after.spread > 0 && after.spread !== before.spread) handle.zoom(after.spread / before.spread);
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
  }, { passive: false });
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

/** @param {unknown} error */
function showFatal(error) {
  $('#gpu-error').hidden = false;
  $('#gpu-error-detail').textContent = errorText(error);
  $('#backend-badge').textContent = '—';
  const status = $('#status');
  status.classList.add('error');
  $('#status-text').textContent = t(lang, 'no_gpu_title');
}

// ---------------------------------------------------------------------------------------------
// Stored positions survive a reload: they are kept in localStorage and restored through
// `definePosition` (checked by the core like any target; `config.home_name` is built in).

const POSITIONS_KEY = 'rm501.positions.v1';
/** Saved positions the core refused to restore (out of range, bad name, …), kept, never dropped. */
const UNRESTORED_KEY = `${POSITIONS_KEY}.unrestored`;
/**
 * @param {readonly PositionReport[]} positions
 * @param {string} homeName the built-in home position (`config.home_name`), not saved
 */
function savePositions(positions, homeName) {
  try {
    localStorage.setItem(POSITIONS_KEY, JSON.stringify(positions.filter((p) => p.name !== homeName)));
  } catch {
    // Storage full or disabled (private mode): the positions stay in memory for this visit.
  }
}

/**
 * A free name for a saved "home" that differs from the built-in one: "home (saved)", "home (saved 2)", …
 * @param {TeachboxHandle} handle
 * @param {string} homeName
 */
function migratedHomeName(handle, homeName) {
  const taken = new Set(handle.state().positions.map((p) => p.name));
  for (let n = 1; ; n += 1) {
    const name = n === 1 ? `${homeName} (saved)` : `${homeName} (saved ${n})`;
    if (!taken.has(name)) return name;
  }
}

/** @param {readonly unknown[]} entries */
function keepUnrestored(entries) {
  if (entries.length === 0) return;
  try {
    const before = JSON.parse(localStorage.getItem(UNRESTORED_KEY) ?? '[]');
    localStorage.setItem(UNRESTORED_KEY, JSON.stringify([...(Array.isArray(before) ? before : []), ...entries]));
  } catch {
    // nothing more to do: the warning below names them
  }
}

/**
 * Restores saved positions; unreadable data is kept aside under a second key, never dropped.
 * @param {TeachboxHandle} handle
 * @param {string} homeName the built-in home position (`config.home_name`)
 */
function restorePositions(handle, homeName) {
  let raw = null;
  try {
    raw = localStorage.getItem(POSITIONS_KEY);
  } catch {
    return;
  }
  if (raw === null) return;
  /** @type {unknown} */
  let saved = null;
  try {
    saved = JSON.parse(raw);
  } catch {
    saved = null;
  }
  if (!Array.isArray(saved)) {
    try { localStorage.setItem(`${POSITIONS_KEY}.unreadable`, raw); } catch { /* nothing more to do */ }
    console.warn(`rm501: stored positions in localStorage["${POSITIONS_KEY}"] are not a JSON array; kept as "${POSITIONS_KEY}.unreadable"`);
    return;
  }
  /** @type {unknown[]} */
  const unrestored = [];
  for (const p of /** @type {unknown[]} */ (saved)) {
    // Whatever was saved goes to the core as it is: the core checks the angles (five numbers).
    const entry = typeof p === 'object' && p !== null ? /** @type {{ name?: unknown, joints_deg?: unknown }} */ (p) : null;
    const name = typeof entry?.name === 'string' ? entry.name : null;
    const joints = /** @type {readonly number[]} */ (entry?.joints_deg);
    let refused = name !== null ? handle.definePosition(name, joints) : 'not a position';
    // Before "home" was reserved it could be stored over. The built-in one restores as a no-op; a
    // different saved "home" is kept under another name rather than lost.
    if (refused !== null && name?.trim() === homeName) {
      const renamed = migratedHomeName(handle, homeName);
      refused = handle.definePosition(renamed, joints);
      if (refused === null) console.info(`rm501: the saved position "${homeName}" differs from the built-in one; restored as "${renamed}"`);
    }
    if (refused !== null) {
      unrestored.push(p);
      console.warn(`rm501: saved position ${JSON.stringify(p)} not restored (kept in localStorage["${UNRESTORED_KEY}"]): ${refused}`);
    }
  }
  keepUnrestored(unrestored);
  handle.clearMessage();
}

/** @type {Record<Backend, string>} */
const BACKEND_NAMES = { webgpu: 'WebGPU', webgl2: 'WebGL2' };

async function main() {
  let created;
  try {
    created = await createHandle();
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

  restorePositions(handle, config.home_name);
  // The readouts save on every change; a reload can come before the next frame, so save then too.
  window.addEventListener('pagehide', () => {
    if (!handle.hasPanicked()) savePositions(handle.state().positions, config.home_name);
  });
  const readouts = new Readouts(canvas, config);
  const jogPress = new JogPress(handle);
  wireResize(handle, canvas);
  wireCamera(handle, canvas);
  wirePendant(handle, config, readouts, jogPress);
  wireKeyboard(handle, jogPress);

  let firstFrame = true;
  let panicShown = false;
  /** @param {DOMHighResTimeStamp} time */
  const loop = (time) => {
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
    readouts.update(handle.state());
    requestAnimationFrame(loop);
  };
  requestAnimationFrame(loop);
}

main();
