// @ts-check
// The embeddable element `<rm501-teachbox>` (docs/EMBED.md): one tag with attributes, the
// handle's methods on the element, and DOM events. Each element gets its own handle (its own arm
// and canvas) from the page's one wasm module (web/loader.js); its panels live in a shadow root
// styled by one constructed stylesheet (no inline styles: pages may have a strict CSP).
//
//   <script type="module" src="rm501-teachbox.js"></script>
//   <rm501-teachbox joints="0,60,-60,-60,15" mode="xyz" lang="en"></rm501-teachbox>
//
// The element renders with its own requestAnimationFrame loop only while it is connected, on
// screen (IntersectionObserver) and its tab is visible; removing it frees its wasm object and
// releases its GPU context.

import { createHandle, errorText, freshCanvas } from './loader.js';
import { JointPlot } from './plot.js';
import { registerOffline } from './offline.js';
import { JogPress } from './jog_press.js';
import { formatNumber } from './format.js';

/** @typedef {import('./types/handle').TeachboxHandle} TeachboxHandle */
/** @typedef {import('./types/handle').Refusal} Refusal */
/** @typedef {import('./types/teachbox').FrameState} FrameState */
/** @typedef {import('./types/teachbox').PageState} PageState */
/** @typedef {import('./types/teachbox').PageConfig} PageConfig */
/** @typedef {import('./types/teachbox').Lang} Lang */
/** @typedef {import('./types/teachbox').Mode} Mode */
/** @typedef {import('./types/teachbox').View} View */
/** @typedef {import('./types/teachbox').Gripper} Gripper */
/** @typedef {import('./types/teachbox').CorrectionPolicy} CorrectionPolicy */
/** @typedef {import('./types/teachbox').SituationName} SituationName */
/** @typedef {import('./types/teachbox').SituationInfo} SituationInfo */
/** @typedef {import('./types/teachbox').ComputationReport} ComputationReport */
/** @typedef {import('./types/teachbox').FrameStatsReport} FrameStatsReport */
/**
 * The handle with `placeAt` where the core has it (sets the arm at joints without a move).
 * @typedef {TeachboxHandle & { placeAt?: (jointsDeg: readonly number[]) => Refusal }} Handle
 */
/** @typedef {'view' | 'pendant' | 'readouts' | 'plot' | 'computation'} Panel */

/** Every panel, in the order they are laid out. */
export const PANELS = /** @type {const} */ (['view', 'pendant', 'readouts', 'plot', 'computation']);
/** The panels shown without a `panels` attribute. */
export const DEFAULT_PANELS = /** @type {readonly Panel[]} */ (['view', 'pendant', 'readouts']);

/** The element's texts; `{name}` is filled in by `fill`. */
const TEXTS = {
  de: {
    loading: 'Der Roboter wird geladen …',
    not_ready: 'Das Element <rm501-teachbox> ist noch nicht bereit: die Anweisung wurde nicht ausgeführt.',
    failed: 'Die 3D-Ansicht konnte nicht starten: {reason}',
    bad_joints: 'joints="{value}" wurde nicht übernommen: es braucht fünf Gelenkwinkel in Grad, durch Kommas getrennt.',
    bad_mode: 'mode="{value}" wurde nicht übernommen: erlaubt sind joint und xyz.',
    bad_step: 'step="{value}" wurde nicht übernommen: es braucht eine Zahl.',
    bad_correction: 'correction="{value}" wurde nicht übernommen: erlaubt sind literal und corrected.',
    bad_situation: 'situation="{value}" wurde nicht übernommen: bekannt sind {names}.',
    bad_lang: 'lang="{value}" wurde nicht übernommen: erlaubt sind de und en.',
    bad_panels: 'panels="{value}": unbekannt sind {names} (bekannt: view, pendant, readouts, plot, computation).',
    bad_document: 'Das Programmdokument {value} wurde nicht geladen: {reason}',
    arm: 'Roboterarm RM-501',
    mode_joint: 'Gelenke',
    mode_xyz: 'XYZ',
    mode_label: 'Betriebsart',
    mode_name_joint: 'Gelenkbetrieb',
    mode_name_xyz: 'XYZ-Betrieb',
    step_label: 'Schrittweite',
    jog_label: 'Tippen (klicken: ein Schritt, halten: fahren)',
    jog_minus: '{axis} minus',
    jog_plus: '{axis} plus',
    home: 'Grundstellung',
    stop: 'Halt',
    stop_name: 'Not-Halt',
    pendant: 'Bediengerät',
    readouts: 'Anzeigen',
    joints: 'Gelenke',
    tcp: 'TCP',
    projection_p: 'p⁰ (x, y)',
    projection_a: 'a⁰ vor → nach Δ',
    delta: 'Δ',
    none: '—',
    plot: 'Gelenkwinkel über der Zeit',
    plot_empty: 'Noch keine Bewegung – jede Bewegung erscheint hier.',
    plot_unmoved: 'unbewegt',
    plot_stopped: 'NOT-HALT',
    computation: 'Rechnung des letzten XYZ-Tippschritts',
    computation_empty: 'Noch kein XYZ-Tippschritt.',
    pose: '{arm}, {mode}: J1 {j1}°, J2 {j2}°, J3 {j3}°, J4 {j4}°, J5 {j5}°; TCP x {x} mm, y {y} mm, z {z} mm',
  },
  en: {
    loading: 'Loading the robot …',
    not_ready: 'The <rm501-teachbox> element is not ready yet: the command was not carried out.',
    failed: 'The 3D view could not start: {reason}',
    bad_joints: 'joints="{value}" was not applied: it takes five joint angles in degrees, separated by commas.',
    bad_mode: 'mode="{value}" was not applied: it takes joint or xyz.',
    bad_step: 'step="{value}" was not applied: it takes a number.',
    bad_correction: 'correction="{value}" was not applied: it takes literal or corrected.',
    bad_situation: 'situation="{value}" was not applied: the situations are {names}.',
    bad_lang: 'lang="{value}" was not applied: it takes de or en.',
    bad_panels: 'panels="{value}": {names} unknown (known: view, pendant, readouts, plot, computation).',
    bad_document: 'The program document {value} was not loaded: {reason}',
    arm: 'RM-501 robot arm',
    mode_joint: 'Joints',
    mode_xyz: 'XYZ',
    mode_label: 'Mode',
    mode_name_joint: 'joint mode',
    mode_name_xyz: 'XYZ mode',
    step_label: 'Step',
    jog_label: 'Jog (click: one step, hold: keep moving)',
    jog_minus: '{axis} minus',
    jog_plus: '{axis} plus',
    home: 'Home',
    stop: 'Stop',
    stop_name: 'Emergency stop',
    pendant: 'Pendant',
    readouts: 'Readouts',
    joints: 'Joints',
    tcp: 'TCP',
    projection_p: 'p⁰ (x, y)',
    projection_a: 'a⁰ before → after Δ',
    delta: 'Δ',
    none: '—',
    plot: 'Joint angles over time',
    plot_empty: 'No move yet – every move is plotted here.',
    plot_unmoved: 'not moved',
    plot_stopped: 'E-STOP',
    computation: 'Computation of the last XYZ jog',
    computation_empty: 'No XYZ jog yet.',
    pose: '{arm}, {mode}: J1 {j1}°, J2 {j2}°, J3 {j3}°, J4 {j4}°, J5 {j5}°; TCP x {x} mm, y {y} mm, z {z} mm',
  },
};

/** @typedef {keyof typeof TEXTS.en} TextKey */

/**
 * The text `key` in `lang` with `{name}` placeholders filled from `values`.
 * @param {Lang} lang
 * @param {TextKey} key
 * @param {Record<string, string | number>} [values]
 */
function fill(lang, key, values = {}) {
  return TEXTS[lang][key].replace(/\{(\w+)\}/g, (whole, name) => (name in values ? String(values[name]) : whole));
}


/**
 * The five joint angles of a `joints` attribute, or null when it is not five finite numbers.
 * @param {string} value
 * @returns {number[] | null}
 */
export function parseJoints(value) {
  const parts = value.split(',').map((part) => part.trim());
  if (parts.length !== 5 || parts.some((part) => part === '')) return null;
  const joints = parts.map(Number);
  return joints.every(Number.isFinite) ? joints : null;
}

/**
 * The panels of a `panels` attribute (known names in layout order) and the unknown names.
 * @param {string | null} value
 * @returns {{ panels: Set<Panel>, unknown: string[] }}
 */
export function parsePanels(value) {
  if (value === null || value.trim() === '') return { panels: new Set(DEFAULT_PANELS), unknown: [] };
  const names = value.split(',').map((name) => name.trim()).filter((name) => name !== '');
  /** @type {Set<Panel>} */
  const panels = new Set(PANELS.filter((panel) => names.includes(panel)));
  return { panels, unknown: names.filter((name) => !PANELS.some((panel) => panel === name)) };
}

/**
 * @param {string | null} value
 * @returns {value is Lang}
 */
function isLang(value) {
  return value === 'de' || value === 'en';
}

/**
 * The element's language: its `lang` attribute, else the page's, else the browser's (German or English).
 * @param {string | null} attribute
 * @returns {Lang}
 */
function defaultLang(attribute) {
  if (isLang(attribute)) return attribute;
  const page = document.documentElement.lang || navigator.language || 'en';
  return page.toLowerCase().startsWith('de') ? 'de' : 'en';
}

/** The element's styles, shared by every instance (adoptedStyleSheets). */
const SHEET = new CSSStyleSheet();
SHEET.replaceSync(`
:host { display: block; container-type: inline-size; font: 15px/1.35 system-ui, sans-serif; color: #1d232a;
  --rm501-accent: #0b5cad; }
:host([hidden]) { display: none; }
[hidden] { display: none !important; }
.box { display: grid; gap: 10px; grid-template-columns: minmax(0, 1fr); }
@container (min-width: 900px) {
  .box.has-side { grid-template-columns: minmax(0, 1fr) minmax(300px, 34%); }
  .box.has-side .view { grid-row: span 4; }
}
.view { position: relative; aspect-ratio: var(--rm501-view-aspect, 4 / 3); min-height: 160px; background: #1c2129;
  border-radius: 6px; overflow: hidden; }
.view canvas { display: block; width: 100%; height: 100%; touch-action: none; outline-offset: -3px; }
.view canvas:focus-visible { outline: 3px solid #fff; }
.status { position: absolute; left: 8px; right: 8px; bottom: 8px; margin: 0; padding: 6px 10px; border-radius: 5px;
  background: rgb(255 255 255 / 0.92); font-size: 14px; }
.status:empty { display: none; }
.status.refused { background: #fdecea; color: #8a1c12; border: 1px solid #e8a39b; }
section { border: 1px solid #cfd6de; border-radius: 6px; padding: 8px 10px; background: #fff; min-width: 0; }
h2 { font-size: 13px; font-weight: 600; text-transform: uppercase; letter-spacing: 0.04em; margin: 0 0 6px; color: #47515c; }
.row { display: flex; flex-wrap: wrap; gap: 6px; margin-bottom: 8px; align-items: center; }
.label { font-size: 13px; color: #47515c; min-width: 6em; }
button { min-width: 44px; min-height: 44px; padding: 4px 10px; font: inherit; border: 1px solid #9aa6b2; border-radius: 6px;
  background: #f7f9fb; color: inherit; cursor: pointer; touch-action: none; user-select: none; -webkit-user-select: none; }
button:hover { background: #e8eef5; }
button:focus-visible { outline: 3px solid var(--rm501-accent); outline-offset: 2px; }
button[aria-pressed="true"] { background: var(--rm501-accent); border-color: var(--rm501-accent); color: #fff; }
button.pressed { background: #d3e3f5; }
.jogs { display: grid; grid-template-columns: auto 1fr 1fr; gap: 6px; align-items: center; margin-bottom: 8px; }
.jogs .axis { font-weight: 600; text-align: center; min-width: 2.5em; }
.stop { background: #c62828; border-color: #8e1b1b; color: #fff; font-weight: 700; }
.stop:hover { background: #a91f1f; }
dl { display: grid; grid-template-columns: auto 1fr; gap: 2px 10px; margin: 0; font-variant-numeric: tabular-nums; }
dt { color: #47515c; }
dd { margin: 0; white-space: pre-wrap; }
.plot canvas { display: block; width: 100%; height: 160px; }
.computation ol { margin: 0; padding-left: 0; list-style: none; font-size: 13px; max-height: 240px; overflow: auto; }
.computation li b { display: block; }
.computation .lines { display: block; font-family: ui-monospace, monospace; white-space: pre; overflow-x: auto; }
`);

/**
 * An element with `props` (attributes; `text` sets the text) and `children`.
 * @template {keyof HTMLElementTagNameMap} K
 * @param {K} tag
 * @param {Record<string, string>} [props]
 * @param {(Node | string)[]} [children]
 * @returns {HTMLElementTagNameMap[K]}
 */
function el(tag, props = {}, children = []) {
  const node = document.createElement(tag);
  for (const [name, value] of Object.entries(props)) {
    if (name === 'text') node.textContent = value;
    else node.setAttribute(name, value);
  }
  node.append(...children);
  return node;
}

/** The attributes the element reads. */
const ATTRIBUTES = ['joints', 'mode', 'step', 'lang', 'correction', 'panels', 'situation', 'document', 'backend'];

export class Rm501Teachbox extends HTMLElement {
  /** The attributes whose changes `attributeChangedCallback` applies. */
  static get observedAttributes() {
    return ATTRIBUTES;
  }

  /** Builds the shadow root and its panels; the handle comes when the element is connected. */
  constructor() {
    super();
    const root = this.attachShadow({ mode: 'open' });
    root.adoptedStyleSheets = [SHEET];
    /** @type {Handle | null} */
    this.handle = null;
    /** @type {PageConfig | null} */
    this.pageConfig = null;
    this.starting = false;
    /** Whether the canvas was handed to `createHandle` (a new start then takes a fresh one). */
    this.canvasUsed = false;
    this.canvas = el('canvas', { role: 'img', tabindex: '0', part: 'canvas' });
    this.status = el('p', { class: 'status', role: 'status', 'aria-live': 'polite' });
    this.viewPanel = el('div', { class: 'view', part: 'view' }, [this.canvas, this.status]);
    this.pendantPanel = el('section', { class: 'pendant', part: 'pendant' });
    this.readoutsPanel = el('section', { class: 'readouts', part: 'readouts', 'aria-live': 'off' });
    this.plotCanvas = el('canvas', { role: 'img' });
    this.plotPanel = el('section', { class: 'plot', part: 'plot' });
    this.computationPanel = el('section', { class: 'computation', part: 'computation' });
    this.box = el('div', { class: 'box' }, [this.viewPanel, this.pendantPanel, this.readoutsPanel, this.plotPanel, this.computationPanel]);
    root.append(this.box);
    /** @type {JointPlot | null} */
    this.plot = null;

    /** Bumped by each start and release: a handle created for an older one is freed at once. */
    this.generation = 0;
    /** @type {number} the pending animation frame (0: none) */
    this.rafId = 0;
    this.onScreen = true;
    this.loopRunning = false;
    /** @type {Lang} the element's language (`lang`, or the handle's after `setLanguage`) */
    this.language = defaultLang(this.getAttribute('lang'));
    /** @type {string | null} a refusal of the element itself (an attribute, the document), shown until a command is taken */
    this.ownRefusal = null;
    /** @type {string | null} the last refusal an event was fired for (the state's error that follows is the same) */
    this.lastError = null;
    this.wasMoving = false;
    this.planSignature = '';
    /** @type {Record<string, string>} what each part last showed, to update only what changed */
    this.shown = {};
    /** The jog key held down (web/jog_press.js, as on the app page); through the element's own calls. */
    this.jogPress = new JogPress({
      jog: (key) => this.jog(key),
      holdStart: (key) => this.holdStart(key),
      holdStop: () => this.holdStop(),
    });
    /** @type {FrameState | null} */
    this.lastFrame = null;
    this.documentRequest = 0;
    /** Calls of `handle.frame()` by the element's loop (for pages and tests: it stops off screen). */
    this.frameCount = 0;

    this.tick = this.tick.bind(this);
    this.resizeObserver = new ResizeObserver((entries) => this.onResize(entries));
    this.intersectionObserver = new IntersectionObserver((entries) => {
      this.onScreen = entries[entries.length - 1].isIntersecting;
      this.updateLoop();
    });
    this.onVisibility = () => this.updateLoop();
    this.wireCanvas();
    this.applyPanels();
  }

  /** Starts the handle (first time, or after a removal) and the loop. */
  connectedCallback() {
    document.addEventListener('visibilitychange', this.onVisibility);
    this.intersectionObserver.observe(this);
    this.observeCanvas();
    if (!this.handle && !this.starting) this.start();
    this.updateLoop();
  }

  /** Stops the loop; frees the handle unless the element is back after a microtask. */
  disconnectedCallback() {
    document.removeEventListener('visibilitychange', this.onVisibility);
    this.intersectionObserver.disconnect();
    this.resizeObserver.disconnect();
    this.jogPress.release(false);
    this.updateLoop();
    // A move within the DOM disconnects and connects again in one task: keep the handle then.
    queueMicrotask(() => {
      if (!this.isConnected) this.release();
    });
  }

  /**
   * @param {string} name
   * @param {string | null} old
   * @param {string | null} value
   */
  attributeChangedCallback(name, old, value) {
    if (old === value) return;
    if (name === 'panels') {
      this.applyPanels();
      return;
    }
    if (name === 'lang' && !this.handle) {
      if (isLang(value)) this.language = value;
      this.render();
      return;
    }
    if (name === 'backend') {
      if (this.handle || this.starting) {
        this.release();
        if (this.isConnected) this.start();
      }
      return;
    }
    if (this.handle) this.applyAttribute(name);
  }

  // -------------------------------------------------------------------------------------------
  // Life cycle: the handle, the loop, the GPU.

  /** Creates the handle on the canvas, then applies the attributes and fires `rm501-ready`. */
  async start() {
    const generation = ++this.generation;
    this.starting = true;
    this.showStatus(fill(this.language, 'loading'), false);
    // A canvas given to an earlier creation (one still running, failed, or released) may hold its context.
    if (this.canvasUsed) this.useCanvas(freshCanvas(this.canvas));
    this.canvasUsed = true;
    try {
      const { handle, canvas } = await createHandle(this.canvas, this.getAttribute('backend'));
      if (generation !== this.generation) {
        handle.free();
        this.releaseCanvas(canvas, handle.backend);
        return;
      }
      this.starting = false;
      this.useCanvas(canvas);
      this.handle = handle;
      this.pageConfig = handle.config();
      this.shown = {};
      this.wasMoving = false;
      this.planSignature = '';
      this.lastError = null;
      this.buildPendant();
      this.showStatus('', false);
      if (!this.hasAttribute('lang')) this.intent('lang', (h) => h.setLanguage(this.language), false);
      for (const name of ['lang', 'correction', 'situation', 'joints', 'mode', 'step', 'document']) {
        if (this.hasAttribute(name)) this.applyAttribute(name);
      }
      this.updateLoop();
      const s = handle.state();
      this.fire('rm501-ready', { backend: s.backend, joints_deg: s.joints_deg, tcp_mm: s.tcp_mm, mode: s.mode, step: s.step, lang: s.lang });
    } catch (error) {
      // The loader swapped in a fresh canvas after each failed bundle: keep the one in the view.
      const shown = this.viewPanel.querySelector('canvas');
      if (shown) this.useCanvas(shown);
      if (generation !== this.generation) return;
      this.starting = false;
      this.refuse(fill(this.language, 'failed', { reason: errorText(error) }));
    }
  }

  /** Stops the loop, frees the handle and releases the canvas' GPU context. */
  release() {
    this.generation += 1;
    this.starting = false;
    const handle = this.handle;
    this.handle = null;
    this.pageConfig = null;
    this.updateLoop();
    if (!handle) return;
    const backend = handle.backend;
    handle.free();
    this.releaseCanvas(this.canvas, backend);
    this.useCanvas(freshCanvas(this.canvas));
    this.canvasUsed = false;
  }

  /**
   * Gives the canvas' GPU context back to the browser. wgpu 30 drops its WebGPU device without
   * `destroy()` (its `Drop for WebDevice` is a no-op) and its WebGL2 context lives until the
   * garbage collector takes the canvas: without this, the 17th WebGL2 element drops the oldest
   * context ("Too many active WebGL contexts").
   * @param {HTMLCanvasElement} canvas
   * @param {string} backend `handle.backend`
   */
  releaseCanvas(canvas, backend) {
    // The handle's context-loss listeners died with it: keep the event from reaching them.
    canvas.addEventListener('webglcontextlost', (event) => event.stopImmediatePropagation(), { capture: true });
    if (backend === 'webgl2') {
      const gl = canvas.getContext('webgl2');
      gl?.getExtension('WEBGL_lose_context')?.loseContext();
    } else {
      const context = /** @type {{ getConfiguration?: () => { device?: { destroy(): void } } | null, unconfigure(): void } | null} */ (
        /** @type {unknown} */ (canvas.getContext('webgpu')));
      const device = context?.getConfiguration?.()?.device;
      context?.unconfigure();
      device?.destroy();
    }
  }

  /**
   * Makes `canvas` (the loader's, or a fresh one) the element's view canvas.
   * @param {HTMLCanvasElement} canvas
   */
  useCanvas(canvas) {
    if (canvas === this.canvas) return;
    this.resizeObserver.disconnect();
    this.canvas = canvas;
    this.wireCanvas();
    if (this.isConnected) this.observeCanvas();
  }

  /** Watches the canvas' size in device pixels. */
  observeCanvas() {
    try {
      this.resizeObserver.observe(this.canvas, { box: 'device-pixel-content-box' });
    } catch {
      this.resizeObserver.observe(this.canvas);
    }
  }

  /** @param {ResizeObserverEntry[]} entries */
  onResize(entries) {
    for (const entry of entries) {
      const device = entry.devicePixelContentBoxSize?.[0];
      const dpr = window.devicePixelRatio || 1;
      const w = Math.max(1, Math.round(device ? device.inlineSize : entry.contentRect.width * dpr));
      const h = Math.max(1, Math.round(device ? device.blockSize : entry.contentRect.height * dpr));
      if (this.canvas.width !== w || this.canvas.height !== h) {
        this.canvas.width = w;
        this.canvas.height = h;
      }
      this.handle?.resize(w, h);
    }
  }

  /** Runs the loop exactly while the element has a handle, is connected, on screen and its tab visible. */
  updateLoop() {
    const run = Boolean(this.handle) && this.isConnected && this.onScreen && !document.hidden;
    if (run === this.loopRunning) return;
    this.loopRunning = run;
    if (run) {
      this.rafId = requestAnimationFrame(this.tick);
    } else {
      if (this.rafId) cancelAnimationFrame(this.rafId);
      this.rafId = 0;
      // The next frame counts from its own time: the arm does not jump on return.
      this.handle?.pauseClock();
    }
  }

  /** @param {DOMHighResTimeStamp} time */
  tick(time) {
    this.rafId = 0;
    const handle = this.handle;
    if (!handle || !this.loopRunning) return;
    const started = performance.now();
    handle.frame(time);
    this.frameCount += 1;
    if (handle.hasPanicked()) {
      this.refuse(String(handle.state()));
      this.loopRunning = false;
      return;
    }
    const frame = handle.frameState();
    this.lastFrame = frame;
    this.watch(frame);
    this.render();
    // The element's whole frame (frame(), the state read, the panels): frameStats().page_*.
    handle.recordPageFrame(performance.now() - started);
    this.rafId = requestAnimationFrame(this.tick);
  }

  // -------------------------------------------------------------------------------------------
  // Events.

  /**
   * @param {string} type
   * @param {object} detail
   */
  fire(type, detail) {
    this.dispatchEvent(new CustomEvent(type, { detail, bubbles: true, composed: true }));
  }

  /**
   * Shows `refusal` and fires `rm501-refused`.
   * @param {string} refusal
   * @param {string} [intent] the method or attribute refused
   */
  refuse(refusal, intent) {
    this.lastError = refusal;
    this.showStatus(refusal, true);
    const s = this.lastFrame;
    this.fire('rm501-refused', { error: refusal, intent: intent ?? null, joints_deg: s?.joints_deg ?? null, mode: s?.mode ?? null });
  }

  /**
   * Fires the move events and a refusal the state reports (a hold that ran into a limit) from one frame.
   * @param {FrameState} frame
   */
  watch(frame) {
    const plan = frame.plan;
    const signature = plan ? JSON.stringify([plan.origin, plan.start_deg, plan.target_deg, plan.duration_secs]) : '';
    const newPlan = signature !== '' && signature !== this.planSignature;
    this.planSignature = signature;
    /** @param {boolean} start a move-start reports where the move began */
    const detail = (start) => ({ joints_deg: start && plan ? plan.start_deg : frame.joints_deg, tcp_mm: frame.tcp_mm, mode: frame.mode, motion_phase: frame.motion_phase,
      target_deg: plan?.target_deg ?? null, origin: plan?.origin ?? null, error: frame.error });
    // A move that began and ended between two frames still gets both events.
    if ((frame.moving && !this.wasMoving) || (newPlan && !frame.moving && !this.wasMoving)) this.fire('rm501-move-start', detail(true));
    if (!frame.moving && (this.wasMoving || newPlan)) this.fire('rm501-move-end', detail(false));
    this.wasMoving = frame.moving;
    if (frame.error === null) {
      this.lastError = null;
    } else if (frame.error !== this.lastError) {
      this.refuse(frame.error);
    }
  }

  /**
   * Runs an intent on the handle: before ready it is refused; a refusal is shown and fired.
   * @param {string} intent
   * @param {(handle: Handle) => Refusal} call
   * @param {boolean} [clears] a taken command clears the element's own refusal (not so an attribute's)
   * @returns {Refusal}
   */
  intent(intent, call, clears = true) {
    const handle = this.handle;
    if (!handle) {
      const refusal = fill(this.language, 'not_ready');
      this.fire('rm501-refused', { error: refusal, intent, joints_deg: null, mode: null });
      return refusal;
    }
    const refusal = call(handle);
    if (refusal === null) {
      if (clears) this.ownRefusal = null;
    } else {
      this.refuse(refusal, intent);
    }
    return refusal;
  }

  /**
   * A query on the handle, `fallback` before ready.
   * @template T
   * @param {(handle: Handle) => T} call
   * @param {T} fallback
   * @returns {T}
   */
  query(call, fallback) {
    return this.handle ? call(this.handle) : fallback;
  }

  // -------------------------------------------------------------------------------------------
  // Attributes.

  /**
   * Applies attribute `name` to the handle; a bad value is shown and fired, never thrown.
   * @param {string} name
   */
  applyAttribute(name) {
    const value = this.getAttribute(name);
    const handle = this.handle;
    if (value === null || !handle) return;
    /** @param {TextKey} key @param {Record<string, string>} [more] */
    const bad = (key, more = {}) => {
      this.ownRefusal = fill(this.language, key, { value, ...more });
      this.refuse(this.ownRefusal, name);
    };
    switch (name) {
      case 'lang':
        if (!isLang(value)) return bad('bad_lang');
        this.language = value;
        this.intent(name, (h) => h.setLanguage(value), false);
        this.shown = {};
        this.buildPendant();
        return;
      case 'correction':
        if (value !== 'literal' && value !== 'corrected') return bad('bad_correction');
        this.intent(name, (h) => h.setCorrection(value), false);
        return;
      case 'situation': {
        const found = handle.situations().find((s) => s.name === value);
        if (!found) return bad('bad_situation', { names: handle.situations().map((s) => s.name).join(', ') });
        this.intent(name, (h) => h.situation(found.name), false);
        return;
      }
      case 'joints': {
        const joints = parseJoints(value);
        if (!joints) return bad('bad_joints');
        this.intent(name, (h) => (typeof h.placeAt === 'function' ? h.placeAt(joints) : h.moveToJoints(joints)), false);
        return;
      }
      case 'mode':
        if (value !== 'joint' && value !== 'xyz') return bad('bad_mode');
        this.intent(name, (h) => h.setMode(value), false);
        return;
      case 'step': {
        const step = Number(value.replace(',', '.'));
        if (value.trim() === '' || !Number.isFinite(step)) return bad('bad_step');
        this.intent(name, (h) => h.setStep(step), false);
        return;
      }
      case 'document':
        this.loadDocumentFrom(value);
        return;
      default:
    }
  }

  /**
   * Fetches the program document at `url` (relative to the page) and loads it.
   * @param {string} url
   */
  async loadDocumentFrom(url) {
    const request = ++this.documentRequest;
    const generation = this.generation;
    let text;
    try {
      const response = await fetch(new URL(url, document.baseURI));
      if (!response.ok) throw new Error(`HTTP ${response.status}`);
      text = await response.text();
    } catch (error) {
      if (request !== this.documentRequest || generation !== this.generation) return;
      this.ownRefusal = fill(this.language, 'bad_document', { value: url, reason: errorText(error) });
      this.refuse(this.ownRefusal, 'document');
      return;
    }
    if (request !== this.documentRequest || generation !== this.generation) return;
    this.intent('document', (h) => h.loadDocument(text));
  }

  /** Shows the panels the `panels` attribute names; unknown names are shown and fired. */
  applyPanels() {
    const value = this.getAttribute('panels');
    const { panels, unknown } = parsePanels(value);
    this.viewPanel.hidden = !panels.has('view');
    this.pendantPanel.hidden = !panels.has('pendant');
    this.readoutsPanel.hidden = !panels.has('readouts');
    this.plotPanel.hidden = !panels.has('plot');
    this.computationPanel.hidden = !panels.has('computation');
    this.box.classList.toggle('has-side', panels.has('view') && panels.size > 1);
    if (panels.has('plot') && !this.plot) this.plot = new JointPlot(this.plotCanvas);
    this.shown = {};
    if (unknown.length > 0) {
      this.ownRefusal = fill(this.language, 'bad_panels', { value: value ?? '', names: unknown.join(', ') });
      this.refuse(this.ownRefusal, 'panels');
    }
    this.render();
  }

  // -------------------------------------------------------------------------------------------
  // Panels.

  /** Builds the pendant, readouts, plot and computation panels in the element's language. */
  buildPendant() {
    const lang = this.language;
    const config = this.pageConfig;
    this.pendantPanel.replaceChildren();
    this.pendantPanel.setAttribute('aria-label', fill(lang, 'pendant'));
    if (config) {
      const modes = el('div', { class: 'row', role: 'group', 'aria-label': fill(lang, 'mode_label') }, [
        el('span', { class: 'label', text: fill(lang, 'mode_label') }),
        ...(/** @type {const} */ (['joint', 'xyz'])).map((mode) => {
          const button = el('button', { type: 'button', 'data-mode': mode, 'aria-pressed': 'false', text: fill(lang, mode === 'joint' ? 'mode_joint' : 'mode_xyz') });
          button.addEventListener('click', () => this.setMode(mode));
          return button;
        }),
      ]);
      const steps = el('div', { class: 'row', role: 'group', 'aria-label': fill(lang, 'step_label') }, [
        el('span', { class: 'label', text: fill(lang, 'step_label') }),
        ...config.step_choices.map((step) => {
          const button = el('button', { type: 'button', 'data-step': String(step), 'aria-pressed': 'false', text: formatNumber(lang, step, step % 1 === 0 ? 0 : 1) });
          button.addEventListener('click', () => this.setStep(step));
          return button;
        }),
      ]);
      const jogs = el('div', { class: 'jogs', role: 'group', 'aria-label': fill(lang, 'jog_label') });
      const actions = el('div', { class: 'row' });
      const home = el('button', { type: 'button', 'data-action': 'home', text: fill(lang, 'home') });
      home.addEventListener('click', () => this.home());
      const stop = el('button', { type: 'button', class: 'stop', 'data-action': 'stop', 'aria-label': fill(lang, 'stop_name'), text: fill(lang, 'stop') });
      stop.addEventListener('pointerdown', () => this.stop());
      stop.addEventListener('click', (event) => {
        if (event.detail === 0) this.stop();
      });
      actions.append(home, stop);
      this.pendantPanel.append(el('h2', { text: fill(lang, 'pendant') }), modes, steps, jogs, actions);
    }
    this.readoutsPanel.replaceChildren(el('h2', { text: fill(lang, 'readouts') }), el('dl'));
    this.readoutsPanel.setAttribute('aria-label', fill(lang, 'readouts'));
    this.plotCanvas.setAttribute('aria-label', fill(lang, 'plot'));
    this.plotPanel.replaceChildren(el('h2', { text: fill(lang, 'plot') }), this.plotCanvas);
    this.computationPanel.replaceChildren(el('h2', { text: fill(lang, 'computation') }), el('ol'));
    this.shown = {};
    this.render();
  }

  /**
   * The jog keys of `mode`: J1…J5 in joint mode, X/Y/Z in XYZ mode.
   * @param {Mode} mode
   */
  buildJogs(mode) {
    const jogs = this.pendantPanel.querySelector('.jogs');
    if (!jogs) return;
    const axes = mode === 'joint' ? ['j1', 'j2', 'j3', 'j4', 'j5'] : ['x', 'y', 'z'];
    jogs.replaceChildren(...axes.flatMap((axis) => {
      const label = axis.toUpperCase();
      return [
        el('span', { class: 'axis', text: label, 'aria-hidden': 'true' }),
        ...(/** @type {const} */ (['-', '+'])).map((sign) => this.jogButton(`${axis}${sign}`, `${label} ${sign === '-' ? '−' : '+'}`,
          fill(this.language, sign === '-' ? 'jog_minus' : 'jog_plus', { axis: label }))),
      ];
    }));
  }

  /**
   * A jog key: a click jogs one step, a press held longer than HOLD_DELAY_MS (web/jog_press.js)
   * moves until released; Enter, Space or a screen reader's activation is one step.
   * @param {string} key as `jog()` takes it
   * @param {string} text
   * @param {string} name the accessible name
   */
  jogButton(key, text, name) {
    const button = el('button', { type: 'button', 'data-jog': key, 'aria-label': name, text });
    this.jogPress.wireButton(button, key);
    return button;
  }

  /** The view's camera: drag to orbit, wheel to zoom, arrow keys orbit when the view has the focus. */
  wireCanvas() {
    const canvas = this.canvas;
    canvas.setAttribute('role', 'img');
    canvas.setAttribute('tabindex', '0');
    /** @type {{ id: number, x: number, y: number } | null} */
    let drag = null;
    canvas.addEventListener('pointerdown', (event) => {
      drag = { id: event.pointerId, x: event.clientX, y: event.clientY };
      canvas.setPointerCapture(event.pointerId);
    });
    canvas.addEventListener('pointermove', (event) => {
      if (!drag || drag.id !== event.pointerId || !this.handle) return;
      const dpr = window.devicePixelRatio || 1;
      this.handle.orbit((event.clientX - drag.x) * dpr, (event.clientY - drag.y) * dpr);
      drag = { id: event.pointerId, x: event.clientX, y: event.clientY };
    });
    const end = () => {
      drag = null;
    };
    canvas.addEventListener('pointerup', end);
    canvas.addEventListener('pointercancel', end);
    canvas.addEventListener('wheel', (event) => {
      if (!this.handle || !event.ctrlKey && !event.altKey && document.activeElement !== this) return;
      event.preventDefault();
      this.handle.zoom(Math.exp(-event.deltaY * 0.002));
    }, { passive: false });
    canvas.addEventListener('keydown', (event) => {
      /** @type {Record<string, [number, number]>} */
      const steps = { ArrowLeft: [-40, 0], ArrowRight: [40, 0], ArrowUp: [0, -40], ArrowDown: [0, 40] };
      const step = steps[event.key];
      if (!step || !this.handle) return;
      event.preventDefault();
      this.handle.orbit(step[0], step[1]);
    });
  }

  /**
   * @param {string} text
   * @param {boolean} refused
   */
  showStatus(text, refused) {
    this.status.textContent = text;
    this.status.classList.toggle('refused', refused);
  }

  /**
   * Sets `part`'s shown signature; true when it changed (the part must be redrawn).
   * @param {string} part
   * @param {string} signature
   */
  changed(part, signature) {
    if (this.shown[part] === signature) return false;
    this.shown[part] = signature;
    return true;
  }

  /** Updates the panels from the last frame's state, touching only what changed. */
  render() {
    const frame = this.lastFrame;
    const lang = this.language;
    if (!frame || !this.handle) {
      this.canvas.setAttribute('aria-label', fill(lang, 'arm'));
      return;
    }
    if (isLang(frame.lang) && frame.lang !== lang) {
      this.language = frame.lang;
      this.buildPendant();
      return;
    }
    const mode = frame.mode === 'joint' ? 'joint' : 'xyz';
    const j = frame.joints_deg.map((v) => formatNumber(lang, v, 1));
    const p = frame.tcp_mm.map((v) => formatNumber(lang, v, 1));
    const pose = fill(lang, 'pose', { arm: fill(lang, 'arm'), mode: fill(lang, mode === 'joint' ? 'mode_name_joint' : 'mode_name_xyz'),
      j1: j[0], j2: j[1], j3: j[2], j4: j[3], j5: j[4], x: p[0], y: p[1], z: p[2] });
    if (!frame.moving && this.changed('pose', pose)) this.canvas.setAttribute('aria-label', pose);

    const message = this.ownRefusal ?? frame.message ?? '';
    if (this.changed('status', `${message}|${frame.error}`)) this.showStatus(message, this.ownRefusal !== null || (frame.error !== null && frame.error === frame.message));

    if (!this.pendantPanel.hidden) {
      if (this.changed('jogs', mode)) this.buildJogs(mode);
      if (this.changed('pressed', `${frame.mode}|${frame.step}`)) {
        for (const button of this.pendantPanel.querySelectorAll('button[data-mode]')) {
          button.setAttribute('aria-pressed', String(button.getAttribute('data-mode') === frame.mode));
        }
        for (const button of this.pendantPanel.querySelectorAll('button[data-step]')) {
          button.setAttribute('aria-pressed', String(Number(button.getAttribute('data-step')) === frame.step));
        }
      }
    }
    if (!this.readoutsPanel.hidden) this.renderReadouts(frame, j, p);
    if (!this.plotPanel.hidden && this.plot) {
      const plan = frame.plan;
      const signature = `${lang}|${this.planSignature}|${plan?.elapsed_secs ?? ''}|${plan?.stopped ?? ''}|${this.plotCanvas.clientWidth}`;
      if (this.changed('plot', signature)) {
        this.plot.draw(plan, { mode: 'change', leadingJoint: plan?.leading_joint ?? null, decimal: lang === 'de' ? ',' : '.',
          texts: { empty: fill(lang, 'plot_empty'), unmoved: fill(lang, 'plot_unmoved'), stopped: fill(lang, 'plot_stopped') } });
      }
    }
    if (!this.computationPanel.hidden && this.changed('computation', `${lang}|${JSON.stringify(frame.correction?.frame_target ?? null)}|${frame.correction?.refused}`)) {
      this.renderComputation(this.handle.computation());
    }
  }

  /**
   * @param {FrameState} frame
   * @param {string[]} joints formatted
   * @param {string[]} tcp formatted
   */
  renderReadouts(frame, joints, tcp) {
    const lang = this.language;
    const c = frame.correction;
    const pair = (/** @type {[number, number]} */ v) => `${formatNumber(lang, v[0], 1)}; ${formatNumber(lang, v[1], 1)}`;
    const unit = (/** @type {[number, number]} */ v) => `${formatNumber(lang, v[0], 4)}; ${formatNumber(lang, v[1], 4)}`;
    const rows = [
      [fill(lang, 'joints'), joints.map((v) => `${v}°`).join('  ')],
      [fill(lang, 'tcp'), `${tcp.join(' | ')} mm`],
      [fill(lang, 'projection_p'), c ? `${pair(c.p0_new_mm)} mm` : fill(lang, 'none')],
      [fill(lang, 'projection_a'), c ? `${unit(c.a0_uncorrected)} → ${unit(c.a0_corrected)}` : fill(lang, 'none')],
      [fill(lang, 'delta'), c ? `${formatNumber(lang, c.delta_deg, 4)}°` : fill(lang, 'none')],
    ];
    if (!this.changed('readouts', JSON.stringify(rows))) return;
    const list = this.readoutsPanel.querySelector('dl');
    list?.replaceChildren(...rows.flatMap(([term, value], i) => [el('dt', { text: term }), el('dd', { 'data-readout': ['joints', 'tcp', 'p0', 'a0', 'delta'][i], text: value })]));
  }

  /** @param {ComputationReport | null} report */
  renderComputation(report) {
    const list = this.computationPanel.querySelector('ol');
    if (!list) return;
    if (!report) {
      list.replaceChildren(el('li', { text: fill(this.language, 'computation_empty') }));
      return;
    }
    list.replaceChildren(...report.steps.map((step) => el('li', {}, [el('b', { text: step.title }), el('span', { class: 'lines', text: step.lines.join('\n') })])));
  }

  // -------------------------------------------------------------------------------------------
  // The handle's methods (web/types/handle.d.ts): intents return null or the refusal.

  /** Whether the element has its handle (after `rm501-ready`). */
  get ready() {
    return this.handle !== null;
  }

  /** @returns {PageState | null} the whole state, `null` before ready */
  state() {
    return this.query((h) => h.state(), null);
  }

  /** @returns {PageConfig | null} */
  config() {
    return this.query((h) => h.config(), null);
  }

  /** @returns {SituationInfo[]} */
  situations() {
    return this.query((h) => h.situations(), []);
  }

  /** @returns {ComputationReport | null} */
  computation() {
    return this.query((h) => h.computation(), null);
  }

  /** @returns {string | null} the document as JSON, `null` before ready */
  documentJson() {
    return this.query((h) => h.documentJson(), null);
  }

  /** @returns {string | { error: string } | null} */
  listing() {
    return this.query((h) => h.listing(), null);
  }

  /** @returns {FrameStatsReport | null} */
  frameStats() {
    return this.query((h) => h.frameStats(), null);
  }

  /** Whether the core panicked (every method is then a no-op); `false` before ready. */
  hasPanicked() {
    return this.query((h) => h.hasPanicked(), false);
  }

  /** @returns {string | null} `webgpu` or `webgl2`, `null` before ready */
  get backend() {
    return this.query((h) => h.backend, null);
  }

  /** @param {Mode} mode */
  setMode(mode) { return this.intent('setMode', (h) => h.setMode(mode)); }
  /** @param {number} step */
  setStep(step) { return this.intent('setStep', (h) => h.setStep(step)); }
  /** @param {number} percent */
  setOverride(percent) { return this.intent('setOverride', (h) => h.setOverride(percent)); }
  /** @param {Lang} lang */
  setLanguage(lang) { return this.intent('setLanguage', (h) => h.setLanguage(lang)); }
  /** @param {number} toolMm */
  setTool(toolMm) { return this.intent('setTool', (h) => h.setTool(toolMm)); }
  /** @param {string} key */
  jog(key) { return this.intent('jog', (h) => h.jog(key)); }
  /** @param {string} key */
  holdStart(key) { return this.intent('holdStart', (h) => h.holdStart(key)); }
  /** Releases the held jog key. */
  holdStop() { return this.intent('holdStop', (h) => h.holdStop()); }
  /** Emergency stop. */
  stop() { return this.intent('stop', (h) => h.stop()); }
  /** Synchronous move to `config().home_deg`. */
  home() { return this.intent('home', (h) => h.home()); }
  /** @param {readonly number[]} jointsDeg */
  moveToJoints(jointsDeg) { return this.intent('moveToJoints', (h) => h.moveToJoints(jointsDeg)); }
  /**
   * Sets the arm at `jointsDeg` without a move (`placeAt`; a move where the core lacks it).
   * @param {readonly number[]} jointsDeg
   */
  placeAt(jointsDeg) { return this.intent('placeAt', (h) => (typeof h.placeAt === 'function' ? h.placeAt(jointsDeg) : h.moveToJoints(jointsDeg))); }
  /** @param {string} name */
  store(name) { return this.intent('store', (h) => h.store(name)); }
  /** @param {string} name @param {readonly number[]} jointsDeg */
  definePosition(name, jointsDeg) { return this.intent('definePosition', (h) => h.definePosition(name, jointsDeg)); }
  /** @param {number} number @param {string | null} [name] */
  storeAt(number, name) { return this.intent('storeAt', (h) => h.storeAt(number, name)); }
  /** @param {number} number @param {readonly number[]} jointsDeg @param {string | null} [name] */
  definePositionAt(number, jointsDeg, name) { return this.intent('definePositionAt', (h) => h.definePositionAt(number, jointsDeg, name)); }
  /** @param {number} number @param {string | null} name */
  renamePosition(number, name) { return this.intent('renamePosition', (h) => h.renamePosition(number, name)); }
  /** @param {string | number} name */
  goTo(name) { return this.intent('goTo', (h) => h.goTo(name)); }
  /** @param {string | number} name */
  delete(name) { return this.intent('delete', (h) => h.delete(name)); }
  /** @param {Gripper} state */
  gripper(state) { return this.intent('gripper', (h) => h.gripper(state)); }
  /** @param {readonly string[] | string} lines */
  setProgram(lines) { return this.intent('setProgram', (h) => h.setProgram(lines)); }
  /**
   * Checks one program line (changes nothing; its answer is no refusal of a command, so no event).
   * @param {string} text
   */
  checkLine(text) { return this.query((h) => h.checkLine(text), fill(this.language, 'not_ready')); }
  /** @param {string} text */
  loadDocument(text) { return this.intent('loadDocument', (h) => h.loadDocument(text)); }
  /** Runs the program (or goes on when paused). */
  run() { return this.intent('run', (h) => h.run()); }
  /** Executes one program line, then pauses. */
  stepLine() { return this.intent('stepLine', (h) => h.stepLine()); }
  /** Pauses the program after the present line. */
  pause() { return this.intent('pause', (h) => h.pause()); }
  /** Resumes the paused program. */
  resume() { return this.intent('resume', (h) => h.resume()); }
  /** Ends the program run. */
  stopProgram() { return this.intent('stopProgram', (h) => h.stopProgram()); }
  /** Undoes the last program edit or position change. */
  undo() { return this.intent('undo', (h) => h.undo()); }
  /** Redoes what `undo` undid. */
  redo() { return this.intent('redo', (h) => h.redo()); }
  /** Clears the status message (and the error). */
  clearMessage() {
    const refusal = this.intent('clearMessage', (h) => h.clearMessage());
    if (refusal === null) this.shown.status = '';
    return refusal;
  }
  /** @param {CorrectionPolicy} policy */
  setCorrection(policy) { return this.intent('setCorrection', (h) => h.setCorrection(policy)); }
  /** @param {boolean} on */
  setComparison(on) { return this.intent('setComparison', (h) => h.setComparison(on)); }
  /** @param {number} mm */
  setTableClearance(mm) { return this.intent('setTableClearance', (h) => h.setTableClearance(mm)); }
  /** @param {number} scale */
  setTimeScale(scale) { return this.intent('setTimeScale', (h) => h.setTimeScale(scale)); }
  /** @param {SituationName} name */
  situation(name) { return this.intent('situation', (h) => h.situation(name)); }
  /** @param {View} view */
  setView(view) { return this.intent('setView', (h) => h.setView(view)); }
  /** @param {number} dxPx @param {number} dyPx */
  orbit(dxPx, dyPx) { return this.intent('orbit', (h) => h.orbit(dxPx, dyPx)); }
  /** @param {number} factor */
  zoom(factor) { return this.intent('zoom', (h) => h.zoom(factor)); }
  /** @param {number} dxPx @param {number} dyPx */
  pan(dxPx, dyPx) { return this.intent('pan', (h) => h.pan(dxPx, dyPx)); }
  /** Forgets the recorded frame times. */
  resetFrameStats() { return this.intent('resetFrameStats', (h) => h.resetFrameStats()); }
  /** Loses the GPU as a browser would (tests of the recovery). */
  loseDeviceForTest() { return this.intent('loseDeviceForTest', (h) => h.loseDeviceForTest()); }
}

if (!customElements.get('rm501-teachbox')) {
  customElements.define('rm501-teachbox', Rm501Teachbox);
  // A page on the site's own origin works offline once visited (a no-op for a page elsewhere).
  registerOffline();
}

