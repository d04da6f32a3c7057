// @ts-check
// The joint-angle plot: θ1…θ5 over time for the current or last move (`state().plan.samples`,
// rows [t_secs, θ1…θ5 in degrees]) with a cursor at `plan.elapsed_secs`. "Normalised" draws
// (θᵢ − θᵢ,start)/Δθᵢ, which for a synchronous move is the one shared path s(t): every curve
// lies on top of the others, starting and stopping at the same instant. "Change" draws
// θᵢ − θᵢ,start: every curve starts at 0 and reaches its own Δθᵢ at the same time T.

/** @typedef {import('./types/teachbox').PlanReport} PlanReport */
/**
 * What the curves show: θᵢ, θᵢ − θᵢ,start, or (θᵢ − θᵢ,start)/Δθᵢ.
 * @typedef {'angle' | 'change' | 'normalised'} PlotMode
 */
/** @type {readonly PlotMode[]} */
export const PLOT_MODES = ['change', 'normalised', 'angle'];

/**
 * @param {unknown} value
 * @returns {value is PlotMode}
 */
export function isPlotMode(value) {
  return PLOT_MODES.some((mode) => mode === value);
}

/** Per joint θ1…θ5. */
export const JOINT_COLORS = ['#d62728', '#1f77b4', '#2ca02c', '#9467bd', '#ff7f0e'];

const PAD = { left: 46, right: 10, top: 10, bottom: 24 };
/**
 * Rows drawn at most: a long hold's trace (up to 256 rows) is thinned evenly to this, so a frame
 * of the plot costs the same after 5 s and after minutes of holding (issue 10 §2).
 */
const MAX_PLOT_ROWS = 49; // a move's own plot has PATH_SAMPLES + 1 = 49 rows: drawn as it is

/**
 * `rows` thinned evenly to at most `max` rows, the first and the last kept.
 * @template T
 * @param {readonly T[]} rows
 * @param {number} max
 * @returns {readonly T[]}
 */
function thinned(rows, max) {
  if (rows.length <= max) return rows;
  const step = (rows.length - 1) / (max - 1);
  return Array.from({ length: max }, (_, k) => rows[Math.round(k * step)]);
}

// Draws into a 2D canvas, resizing its backing store to CSS size × devicePixelRatio.
export class JointPlot {
  /** @param {HTMLCanvasElement} canvas */
  constructor(canvas) {
    const context = canvas.getContext('2d');
    if (!context) throw new Error('the plot canvas has no 2D context');
    this.canvas = canvas;
    this.context = context;
    this.cssWidth = 0;
    this.cssHeight = 0;
    this.dpr = 0;
  }

  // Matches the backing store to the element size; returns whether it changed.
  fit() {
    const rect = this.canvas.getBoundingClientRect();
    const dpr = window.devicePixelRatio || 1;
    const width = Math.max(1, Math.round(rect.width));
    const height = Math.max(1, Math.round(rect.height));
    if (width === this.cssWidth && height === this.cssHeight && this.dpr === dpr) return false;
    this.cssWidth = width;
    this.cssHeight = height;
    this.dpr = dpr;
    this.canvas.width = Math.round(width * dpr);
    this.canvas.height = Math.round(height * dpr);
    return true;
  }

  /**
   * Draws `plan.samples`: rows `[t_secs, θ1, θ2, θ3, θ4, θ5]` (degrees), so column `i` (1…5) is
   * joint `i` — the same 1-based numbering as `leadingJoint` (`plan.leading_joint`).
   * @param {PlanReport | null} plan `state().plan`
   * @param {{ mode: PlotMode, texts: { empty: string, unmoved: string, stopped?: string, still?: string }, leadingJoint: number | null,
   *   decimal?: string }} options `decimal`: the tick labels' decimal separator ("," in German)
   *   `leadingJoint`: 1-based joint number (`plan.leading_joint`), drawn thicker and starred. After an
   *   emergency stop (`plan.stopped`) the time after the stop is greyed and crossed out, and any
   *   planned part of a curve beyond it is drawn grey: it will not happen.
   */
  draw(plan, { mode, texts, leadingJoint, decimal = '.' }) {
    const normalised = mode === 'normalised';
    const change = mode === 'change';
    this.fit();
    const g = this.context;
    const { cssWidth: w, cssHeight: h, dpr } = this;
    g.setTransform(dpr, 0, 0, dpr, 0, 0);
    g.clearRect(0, 0, w, h);
    g.font = '11px system-ui, sans-serif';
    if (!plan || plan.samples.length < 2) {
      g.fillStyle = '#5d6670';
      g.fillText(texts.empty, PAD.left, h / 2);
      return;
    }
    const samples = thinned(plan.samples, MAX_PLOT_ROWS);
    const start = samples[0];
    const end = samples[samples.length - 1];
    const spans = [1, 2, 3, 4, 5].map((i) => end[i] - start[i]);
    const moved = spans.map((d) => Math.abs(d) > 1e-9);
    // A move of no length (a target the arm is at, e.g. NT at home): no curves to draw, and axes
    // of "2e-7 s" and "−0,04°" would only puzzle. Said in words instead.
    if (!moved.some(Boolean) && plan.duration_secs < 1e-3) {
      g.fillStyle = '#5d6670';
      g.fillText(texts.still ?? texts.empty, PAD.left, h / 2);
      return;
    }
    /** @type {(row: readonly number[], i: number) => number} */
    const value = (row, i) => {
      if (normalised) return (row[i] - start[i]) / spans[i - 1];
      return change ? row[i] - start[i] : row[i];
    };

    const t0 = samples[0][0];
    const t1 = Math.max(samples[samples.length - 1][0], plan.duration_secs, t0 + 1e-6);
    let lo = Infinity;
    let hi = -Infinity;
    if (normalised) {
      lo = 0;
      hi = 1;
    } else {
      for (const row of samples) {
        for (let i = 1; i <= 5; i += 1) {
          lo = Math.min(lo, value(row, i));
          hi = Math.max(hi, value(row, i));
        }
      }
      const margin = Math.max((hi - lo) * 0.08, change ? 0.05 : 1);
      lo -= margin;
      hi += margin;
    }
    /** @param {number} t */
    const x = (t) => PAD.left + ((t - t0) / (t1 - t0)) * (w - PAD.left - PAD.right);
    /** @param {number} v */
    const y = (v) => h - PAD.bottom - ((v - lo) / (hi - lo)) * (h - PAD.top - PAD.bottom);

    // Axes and grid.
    g.strokeStyle = '#d5dbe2';
    g.fillStyle = '#5d6670';
    g.lineWidth = 1;
    const ticks = niceTicks(lo, hi, 5);
    g.textAlign = 'right';
    for (const v of ticks) {
      g.beginPath();
      g.moveTo(PAD.left, y(v));
      g.lineTo(w - PAD.right, y(v));
      g.stroke();
      const label = normalised ? v.toFixed(1) : `${change && v > 0 ? '+' : ''}${formatTick(v)}°`;
      g.fillText(label.replace('.', decimal), PAD.left - 4, y(v) + 3);
    }
    g.textAlign = 'center';
    for (const v of niceTicks(t0, t1, 6)) {
      g.fillText(`${formatTick(v).replace('.', decimal)} s`, x(v), h - PAD.bottom + 14);
    }
    g.strokeStyle = '#8a939d';
    g.strokeRect(PAD.left, PAD.top, w - PAD.left - PAD.right, h - PAD.top - PAD.bottom);

    const stopped = Boolean(plan.stopped);
    const stopAt = Math.min(Math.max(plan.elapsed_secs, t0), t1);
    if (stopped) {
      // What the stop cut off: grey, hatched.
      g.save();
      g.fillStyle = 'rgba(120, 128, 138, 0.18)';
      g.fillRect(x(stopAt), PAD.top, x(t1) - x(stopAt), h - PAD.top - PAD.bottom);
      g.beginPath();
      g.rect(x(stopAt), PAD.top, x(t1) - x(stopAt), h - PAD.top - PAD.bottom);
      g.clip();
      g.strokeStyle = 'rgba(120, 128, 138, 0.35)';
      g.lineWidth = 1;
      const bottom = h - PAD.bottom;
      const height = bottom - PAD.top;
      for (let d = -height; d < w; d += 8) {
        g.beginPath();
        g.moveTo(x(stopAt) + d, bottom);
        g.lineTo(x(stopAt) + d + height, PAD.top);
        g.stroke();
      }
      g.restore();
    }

    // The curves (the leading joint a bit thicker); after a stop only up to the stop in colour.
    for (let i = 1; i <= 5; i += 1) {
      if (normalised && !moved[i - 1]) continue;
      g.lineWidth = leadingJoint === i ? 3 : 1.8;
      g.setLineDash(normalised && i > 1 ? [6 + i, 3] : []);
      for (const part of stopped ? ['done', 'cut'] : ['all']) {
        const rows = part === 'all' ? samples
          : part === 'done' ? samples.filter((row) => row[0] <= stopAt + 1e-9)
            : samples.filter((row, k) => row[0] >= stopAt - 1e-9 || samples[k + 1]?.[0] > stopAt);
        if (rows.length < 2) continue;
        g.strokeStyle = part === 'cut' ? '#b3b9c0' : JOINT_COLORS[i - 1];
        g.beginPath();
        rows.forEach((row, k) => {
          const px = x(row[0]);
          const py = y(value(row, i));
          if (k === 0) g.moveTo(px, py);
          else g.lineTo(px, py);
        });
        g.stroke();
      }
    }
    g.setLineDash([]);

    // Cursor at the elapsed time (after an emergency stop: the stop, red and labelled).
    const elapsed = stopAt;
    g.strokeStyle = stopped ? '#d01818' : '#20262e';
    g.lineWidth = stopped ? 2.5 : 1;
    g.beginPath();
    g.moveTo(x(elapsed), PAD.top);
    g.lineTo(x(elapsed), h - PAD.bottom);
    g.stroke();
    if (stopped && texts.stopped) {
      g.font = 'bold 11px system-ui, sans-serif';
      const label = `■ ${texts.stopped}`;
      const width = g.measureText(label).width;
      const lx = Math.min(x(elapsed) + 4, w - PAD.right - width - 4);
      g.fillStyle = '#d01818';
      g.fillRect(lx - 2, h - PAD.bottom - 18, width + 4, 15);
      g.fillStyle = '#fff';
      g.textAlign = 'left';
      g.fillText(label, lx, h - PAD.bottom - 7);
      g.font = '11px system-ui, sans-serif';
    }

    // Legend (top left inside the frame).
    g.textAlign = 'left';
    let lx = PAD.left + 6;
    for (let i = 1; i <= 5; i += 1) {
      const label = normalised && !moved[i - 1] ? `J${i} (${texts.unmoved})` : `J${i}${leadingJoint === i ? ' ★' : ''}`;
      g.fillStyle = JOINT_COLORS[i - 1];
      g.fillRect(lx, PAD.top + 5, 12, 3);
      g.fillStyle = '#1b1f24';
      g.fillText(label, lx + 15, PAD.top + 10);
      lx += g.measureText(label).width + 28;
    }
  }
}

/**
 * @param {number} lo
 * @param {number} hi
 * @param {number} count
 * @returns {number[]}
 */
function niceTicks(lo, hi, count) {
  const span = hi - lo;
  if (!(span > 0)) return [lo];
  const raw = span / count;
  const magnitude = 10 ** Math.floor(Math.log10(raw));
  const step = [1, 2, 2.5, 5, 10].map((m) => m * magnitude).find((s) => s >= raw) ?? raw;
  const ticks = [];
  for (let v = Math.ceil(lo / step) * step; v <= hi + step * 1e-9; v += step) ticks.push(Math.abs(v) < step * 1e-9 ? 0 : v);
  return ticks;
}

/** @param {number} v */
function formatTick(v) {
  if (Math.abs(v) >= 10 || Number.isInteger(v)) return String(Math.round(v * 100) / 100);
  return String(Number(v.toPrecision(3)));
}
