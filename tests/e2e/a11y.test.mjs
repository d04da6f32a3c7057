// Accessibility (issue 10 §1, WCAG 2.1 AA) and the content security policy (§4) of the served
// page, in headless Chromium:
// - axe-core (pinned in package.json; tags wcag2a, wcag2aa, wcag21a, wcag21aa) finds zero
//   violations on the main states of the page in German and in English: load, XYZ mode with a
//   correction shown, a refusal, the stored positions, every panel open, the overwrite dialog;
// - keyboard-only walks: Tab reaches every control in reading order, each with a visible focus
//   ring (≥ 3:1 against what is behind it) and a name; Space/Enter on a focused jog key jog one
//   step on a short press and continuously while held; the 3D view orbits, pans, zooms and
//   changes its preset by keys; the language is switched by keyboard and every name follows it;
// - the live region speaks when a move ends, a refusal or the stop appears, never per frame, and
//   no readout that changes per frame is a live region; the 3D view's text alternative says the
//   view, the pose, the mode and the case, and changes when they change;
// - contrast of the legend's swatches and of the overlays on the 3D view (every overlay colour of
//   the Rust palette ≥ 3:1 on the scene's background, table and inset); reduced motion; touch
//   targets ≥ 44 × 44 CSS px; no lost content at 320 × 640 and at 640 × 400 (1280 × 800 at 200 %);
// - the CSP meta is in force: no inline script, no eval, no inline style, no foreign script.
//
// axe is injected with `page.evaluate(source)`: the page's CSP refuses inline scripts, so
// `page.addScriptTag` (which inserts the file as an inline <script>) would be blocked; code the
// DevTools protocol evaluates is not subject to the page's CSP. So the audit runs on the page as
// it is served, policy in force (no `bypassCSP`).
//
// RM501_E2E_QUICK=1 (CI): the audits on the WebGPU page only; the WebGL2 page (`?backend=webgl2`)
// and the English overwrite dialog only in the full run.
// Environment: RM501_URL (the site). Prints `measure: …` lines (violations per state, the 3D
// palette's contrast) and `test result: ok. N passed; M failed` (libtest style).

import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join } from 'node:path';
import { check, launchChromium, runTests, site } from './smoke.mjs';
import { REPO_ROOT, state, waitIdle } from './lib/harness.mjs';

const require = createRequire(import.meta.url);
/** @param {string} file */
function axeFile(file) {
  try {
    return require.resolve(`axe-core/${file}`);
  } catch {
    throw new Error('axe-core is not installed in tests/e2e/node_modules: run `npm ci` in tests/e2e (it is pinned in package.json)');
  }
}
const AXE_SOURCE = readFileSync(axeFile('axe.min.js'), 'utf8');
const AXE_VERSION = JSON.parse(readFileSync(axeFile('package.json'), 'utf8')).version;
const AXE_TAGS = ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa'];
const QUICK = Boolean(process.env.RM501_E2E_QUICK);
const { url } = site();
const LAPTOP = { width: 1280, height: 800 };
const started = Date.now();

/** Violations per audited state, printed at the end (the figures of the closing note). */
const figures = [];
const measure = (line) => console.log(`measure: ${line}`);

// ---------------------------------------------------------------------------------------------
// Pages

/**
 * Opens the page in a fresh context; records console errors, page errors and every CSP
 * violation the page reports (`securitypolicyviolation`, listened to before any page script).
 */
async function open(browser, { lang = 'de', viewport = LAPTOP, backend = null, hasTouch = false } = {}) {
  const context = await browser.newContext({ viewport, locale: lang === 'de' ? 'de-DE' : 'en-GB', hasTouch });
  const page = await context.newPage();
  const problems = [];
  page.problems = problems;
  page.on('pageerror', (error) => problems.push(`pageerror: ${error.message}`));
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console.error: ${message.text()}`);
  });
  await page.addInitScript(() => {
    window.rm501CspViolations = [];
    document.addEventListener('securitypolicyviolation', (event) => {
      window.rm501CspViolations.push(`${event.effectiveDirective} ${event.blockedURI || '(inline)'}`);
    });
  });
  const target = new URL(url);
  target.searchParams.set('lang', lang);
  if (backend) target.searchParams.set('backend', backend);
  const response = await page.goto(target.href, { waitUntil: 'load' });
  check(response?.status() === 200, `GET ${target.href} gave ${response?.status()}`);
  await page.waitForFunction(() => window.teachbox && typeof window.rm501FirstFrameMs === 'number', null, { timeout: 60_000 });
  page.cdp = await context.newCDPSession(page);
  page.closeAll = () => context.close();
  return page;
}

/** Throws when the page logged an error or reported a CSP violation. */
async function assertClean(page) {
  const violations = await page.evaluate(() => window.rm501CspViolations);
  check(violations.length === 0, `CSP violations: ${violations.join('; ')}`);
  check(page.problems.length === 0, `the page reported problems:\n${page.problems.join('\n')}`);
}

/** Waits until the page's DOM satisfies `predicate` (run in the page). */
function waitDom(page, predicate, arg, timeout = 8000) {
  return page.waitForFunction(predicate, arg, { timeout, polling: 50 });
}

/** Two animation frames (the readouts follow `state()` once per frame). */
function frames(page) {
  return page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
}

/**
 * Waits until the page's CSS transitions (0.12 s colour fades of buttons) have ended, at most 2 s:
 * axe measures the colours of the moment, and a button caught half-way between pressed and not
 * (CI: #e1e1e2 on #3c74c7, 3.55:1) is no contrast the page ever rests at.
 */
function transitionsDone(page) {
  return page.evaluate(() => Promise.race([
    Promise.all(document.getAnimations()
      .filter((a) => typeof CSSTransition === 'function' && a instanceof CSSTransition)
      .map((a) => a.finished.catch(() => undefined))),
    new Promise((resolve) => setTimeout(resolve, 2000)),
  ]).then(() => undefined));
}

/**
 * At rest where the arm is, joint mode, step 10, full speed, no comparison, no message. (No move
 * home: on a slow machine every move costs seconds of wall time, as frames are slow.)
 */
async function reset(page) {
  await page.evaluate(() => {
    const h = window.teachbox;
    h.stop();
    h.setOverride(100);
    h.setTimeScale(1);
    h.setComparison(false);
  });
  await waitIdle(page);
  await page.evaluate(() => {
    window.teachbox.setMode('joint');
    window.teachbox.setStep(10);
    window.teachbox.clearMessage();
  });
  await frames(page);
}

// ---------------------------------------------------------------------------------------------
// axe

/** Runs axe on the whole document; records and prints the count; returns the violations. */
async function audit(page, label) {
  if (!(await page.evaluate(() => typeof window.axe === 'object'))) await page.evaluate(AXE_SOURCE);
  await frames(page);
  await transitionsDone(page);
  const t0 = Date.now();
  const result = await page.evaluate((tags) => window.axe.run(document, {
    runOnly: { type: 'tag', values: tags },
    resultTypes: ['violations'],
  }).then((r) => r.violations.map((v) => ({
    id: v.id, impact: v.impact, help: v.help,
    nodes: v.nodes.map((n) => `${n.target.join(' ')}: ${n.failureSummary?.replace(/\s+/g, ' ')}`),
  }))), AXE_TAGS);
  figures.push([label, result.length]);
  measure(`axe ${label}: ${result.length} violations (${Date.now() - t0} ms)`);
  for (const v of result) console.log(`    ${v.id} (${v.impact}): ${v.help}\n      ${v.nodes.slice(0, 8).join('\n      ')}`);
  return result;
}

/** Audits each state in turn (`[label, async setUp]`); fails with every state's violations. */
async function auditStates(page, states) {
  const failed = [];
  for (const [label, setUp] of states) {
    await setUp();
    const violations = await audit(page, label);
    if (violations.length) failed.push(`${label}: ${violations.map((v) => `${v.id} ×${v.nodes.length}`).join(', ')}`);
  }
  check(failed.length === 0, `axe violations:\n${failed.join('\n')}`);
}

/** The task's worked example: +20 mm in y from its pose, Δ = 3.03° (normal case). */
async function workedExample(page) {
  await page.evaluate(() => window.teachbox.situation('worked-example'));
  await waitIdle(page);
  await page.evaluate(() => window.teachbox.jog(window.teachbox.state().situation.jog));
  const s = await waitIdle(page);
  check(s.mode === 'xyz' && s.correction && !s.correction.refused, `an XYZ jog with its correction: ${JSON.stringify(s.correction?.case)}`);
  await waitDom(page, () => !document.querySelector('#correction-body').hidden && document.querySelector('#computation-steps').children.length > 0);
}

/** The pose of the task's worked example, degrees. */
const WORKED_DEG = [0, 60, -60, -60, 15];

/**
 * A refused XYZ jog (out of reach: +100 mm in x from near the worked example's pose), its
 * would-be correction shown.
 */
async function refusedJog(page) {
  const jog = () => page.evaluate(() => {
    const h = window.teachbox;
    h.setMode('xyz');
    h.setStep(h.config().step_max);
    return h.jog('x+');
  });
  if ((await jog()) === null) {
    // Taken from where the arm stood: go to the worked example's pose and refuse from there.
    await waitIdle(page);
    await page.evaluate((deg) => window.teachbox.moveToJoints(deg), WORKED_DEG);
    await waitIdle(page);
    await jog();
  }
  const s = await state(page);
  check(s.error !== null && s.correction?.refused, `the jog is refused: ${s.error}`);
  await waitDom(page, () => document.querySelector('#status').classList.contains('error') && !document.querySelector('#correction-refused').hidden);
  await page.evaluate(() => window.teachbox.setStep(20));
}

/** Stored positions (one at the present pose, two defined, one with a long name). */
async function storedPositions(page) {
  await page.evaluate(() => {
    const h = window.teachbox;
    h.store('pick');
    h.definePositionAt(7, [20, 50, -50, -60, 10], 'a-rather-long-position-name');
    h.definePositionAt(8, [-30, 70, -40, -70, 0]);
  });
  await waitDom(page, () => document.querySelectorAll('#position-list tr').length >= 4);
}

/**
 * Every panel and details open: the situations (one armed), the settings, the program with the
 * WH output of a run and a line typed wrong, the program help, the comparison (it shows with the
 * next XYZ jog), and the computation copied (the text box when the clipboard is refused).
 */
async function panelsOpen(page, { jog = true } = {}) {
  await page.evaluate(() => {
    const h = window.teachbox;
    h.setProgram(['10 WH', '20 ED']);
    h.run();
  });
  await page.waitForFunction(() => window.teachbox.state().program.status === 'finished', null, { timeout: 20_000 });
  await page.evaluate(() => {
    for (const details of document.querySelectorAll('details')) details.open = true;
    window.teachbox.setComparison(true);
  });
  if (jog) {
    await page.evaluate(() => { window.teachbox.setMode('xyz'); window.teachbox.setStep(20); window.teachbox.jog('y-'); });
    await waitIdle(page);
  }
  await page.fill('[data-line="10"] input', 'XX 1');
  await waitDom(page, () => !document.querySelector('.pline-error').hidden);
  await page.click('[data-action="copy-computation"]');
  await waitDom(page, () => !document.querySelector('#computation-note').hidden);
  await frames(page);
}

/** The overwrite question (storing "pick" again by the form). */
async function overwriteDialog(page) {
  await page.evaluate(() => document.querySelector('[data-edit="discard"]').click());
  await page.fill('#position-name', 'pick');
  await page.press('#position-name', 'Enter');
  await waitDom(page, () => document.querySelector('#confirm-dialog').open);
}

/** The main states of the page, each on its own (the German audit, the full English one). */
function mainStates(page, prefix) {
  return [
    [`${prefix}:load`, async () => {}],
    [`${prefix}:xyz-correction`, async () => workedExample(page)],
    [`${prefix}:refusal`, async () => refusedJog(page)],
    [`${prefix}:stored-positions`, async () => storedPositions(page)],
    [`${prefix}:panels-open`, async () => panelsOpen(page)],
    [`${prefix}:overwrite-dialog`, async () => overwriteDialog(page)],
  ];
}

/**
 * The same states, merged where they do not exclude each other (quick run, English): as left by
 * the language switch (the last XYZ jog's correction shown); a refused XYZ jog with the stored
 * positions and every panel open.
 */
function mergedStates(page, prefix) {
  return [
    [`${prefix}:load+xyz-correction`, async () => {}],
    [`${prefix}:refusal+stored-positions+panels-open`, async () => {
      await storedPositions(page);
      await panelsOpen(page, { jog: false });
      await refusedJog(page);
    }],
  ];
}

/** Closes the overwrite dialog (Esc = cancel) and the panels opened for the audit. */
async function closePanels(page) {
  await page.evaluate(() => {
    const dialog = document.querySelector('#confirm-dialog');
    if (dialog.open) dialog.close('cancel');
    for (const id of ['settings']) document.getElementById(id).open = false;
    document.querySelector('.teach .help').open = false;
    window.teachbox.setComparison(false);
  });
  await page.evaluate(() => {
    document.querySelector('[data-edit="discard"]').click();
    window.teachbox.setProgram([]);
  });
  await frames(page);
}

// ---------------------------------------------------------------------------------------------
// Colours

/** In-page helpers (installed once per page): colour parsing, contrast, the background behind. */
async function installColourHelpers(page) {
  await page.evaluate(() => {
    if (window.rm501Colour) return;
    const parse = (text) => {
      const m = /rgba?\(([^)]+)\)/.exec(text ?? '');
      if (!m) return null;
      const [r, g, b, a = 1] = m[1].split(/[\s,/]+/).filter(Boolean).map(Number);
      return [r, g, b, a];
    };
    const lin = (c) => { const v = c / 255; return v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4; };
    const luminance = ([r, g, b]) => 0.2126 * lin(r) + 0.7152 * lin(g) + 0.0722 * lin(b);
    const ratio = (a, b) => { const [x, y] = [luminance(a), luminance(b)].sort((p, q) => q - p); return (x + 0.05) / (y + 0.05); };
    const over = (top, below) => {
      const a = top[3];
      return [0, 1, 2].map((i) => top[i] * a + below[i] * (1 - a)).concat(1);
    };
    /** The opaque colour behind `element` (its and its ancestors' backgrounds over white). */
    const backdrop = (element) => {
      const layers = [];
      for (let e = element; e; e = e.parentElement) {
        const bg = parse(getComputedStyle(e).backgroundColor);
        if (bg && bg[3] > 0) layers.push(bg);
        if (bg && bg[3] >= 1) break;
      }
      return layers.reverse().reduce((below, top) => over(top, below), [255, 255, 255, 1]);
    };
    window.rm501Colour = { parse, ratio, over, backdrop };
  });
}

/** The sRGB palette of the 3D view (crates/render/src/scene.rs `mod palette`), 0…255. */
function renderPalette() {
  const source = readFileSync(join(REPO_ROOT, 'crates/render/src/scene.rs'), 'utf8');
  const block = source.slice(source.indexOf('pub mod palette'), source.indexOf('\n}\n', source.indexOf('pub mod palette')));
  const palette = {};
  for (const m of block.matchAll(/pub const (\w+): \[f32; [34]\] = \[([^\]]+)\];/g)) {
    palette[m[1]] = m[2].split(',').map((v) => Number(v.trim()));
  }
  return palette;
}

function contrast(a, b) {
  const lin = (c) => (c <= 0.04045 ? c / 12.92 : ((c + 0.055) / 1.055) ** 2.4);
  const lum = ([r, g, b]) => 0.2126 * lin(r) + 0.7152 * lin(g) + 0.0722 * lin(b);
  const [x, y] = [lum(a), lum(b)].sort((p, q) => q - p);
  return (x + 0.05) / (y + 0.05);
}

const hex = (c) => `#${c.slice(0, 3).map((v) => Math.round(v * 255).toString(16).padStart(2, '0')).join('')}`;

// ---------------------------------------------------------------------------------------------
// Focus, names, keyboard

/** Interactive elements shown now (the selector the walks and the size checks use). */
const FOCUSABLE = 'a[href], button, input:not([type="hidden"]), select, textarea, summary, [tabindex]:not([tabindex="-1"])';

/** The accessible name, role and description of the element `selector` names (Chromium's tree). */
async function axNode(page, selector) {
  const { root } = await page.cdp.send('DOM.getDocument', { depth: 0 });
  const { nodeId } = await page.cdp.send('DOM.querySelector', { nodeId: root.nodeId, selector });
  if (!nodeId) return null;
  const { nodes } = await page.cdp.send('Accessibility.getPartialAXTree', { nodeId, fetchRelatives: false });
  const node = nodes[0];
  const property = (name) => node?.properties?.find((p) => p.name === name)?.value?.value;
  return {
    name: String(node?.name?.value ?? '').trim(),
    role: String(node?.role?.value ?? ''),
    description: String(node?.description?.value ?? '').trim(),
    focusable: Boolean(property('focusable')),
  };
}

/**
 * What the focused element shows: its key (tag#id[data-…]), whether it is on screen and its focus
 * ring: outline ≥ 2 px, not `none`, ≥ 3:1 against what is behind the ring (the parent's backdrop
 * for an outer ring, the element's own for an inner one; for the 3D view the ring round its box).
 */
function focusProbe(n) {
  const { parse, ratio, backdrop } = window.rm501Colour;
  const element = document.activeElement;
  if (!element || element === document.body) return null;
  const data = [...element.attributes].filter((a) => a.name.startsWith('data-') && !a.name.startsWith('data-i18n') && a.name !== 'data-a11y-i')
    .map((a) => `[${a.name}="${a.value}"]`).join('');
  const key = `${element.tagName.toLowerCase()}${element.id ? `#${element.id}` : ''}${data}`;
  const rect = element.getBoundingClientRect();
  const style = getComputedStyle(element);
  let ring = { width: parseFloat(style.outlineWidth) || 0, style: style.outlineStyle, color: parse(style.outlineColor) };
  let behind = parseFloat(style.outlineOffset) < 0 ? backdrop(element) : backdrop(element.parentElement ?? element);
  if (element.id === 'scene') {
    // The canvas' own ring lies over the picture; the ring that counts is round its box.
    const wrap = element.parentElement;
    const shadow = getComputedStyle(wrap).boxShadow;
    const colours = [...shadow.matchAll(/rgba?\([^)]+\)/g)].map((m) => parse(m[0]));
    const spread = [...shadow.matchAll(/(\d+(?:\.\d+)?)px/g)].map((m) => Number(m[1]));
    ring = { width: Math.max(0, ...spread) - Math.min(...spread.filter((v) => v > 0), 0), style: shadow === 'none' ? 'none' : 'solid', color: colours[colours.length - 1] ?? null };
    behind = backdrop(wrap.parentElement);
  }
  const contrast = ring.color ? ratio(ring.color, behind) : 0;
  if (element.hasAttribute('data-a11y-i')) return { key, repeat: true };
  element.setAttribute('data-a11y-i', String(n));
  return {
    n: String(n),
    key,
    tag: element.tagName.toLowerCase(),
    visible: rect.width > 0 && rect.height > 0,
    onScreen: rect.bottom > 0 && rect.top < innerHeight && rect.right > 0 && rect.left < innerWidth,
    ring: { width: ring.width, style: ring.style, contrast: Math.round(contrast * 100) / 100 },
    ringOk: ring.style !== 'none' && ring.width >= 2 && contrast >= 3,
  };
}

/**
 * Names, roles and descriptions of the elements marked `data-a11y-i="n"`, by n, from Chromium's
 * accessibility tree (two DevTools calls however many elements).
 */
async function markedNames(page) {
  const { root } = await page.cdp.send('DOM.getDocument', { depth: -1 });
  const index = new Map();
  const visit = (node) => {
    const attributes = node.attributes ?? [];
    for (let i = 0; i < attributes.length; i += 2) {
      if (attributes[i] === 'data-a11y-i') index.set(node.backendNodeId, attributes[i + 1]);
    }
    for (const child of node.children ?? []) visit(child);
    if (node.contentDocument) visit(node.contentDocument);
  };
  visit(root);
  const { nodes } = await page.cdp.send('Accessibility.getFullAXTree');
  const names = new Map();
  for (const node of nodes) {
    const i = index.get(node.backendDOMNodeId);
    if (i === undefined || names.has(i)) continue;
    names.set(i, {
      name: String(node.name?.value ?? '').trim(),
      role: String(node.role?.value ?? ''),
      description: String(node.description?.value ?? '').trim(),
    });
  }
  await page.evaluate(() => { for (const e of document.querySelectorAll('[data-a11y-i]')) e.removeAttribute('data-a11y-i'); });
  return names;
}

/** Presses Tab once and describes the element that has the focus then (marked `n` for its name). */
async function tab(page, n) {
  await page.keyboard.press('Tab');
  return page.evaluate(focusProbe, n);
}

/**
 * Moves the start of Tab navigation to the top of the page (the body takes the focus for a
 * moment), as when the page has just loaded.
 */
async function focusTop(page) {
  await page.evaluate(() => {
    document.body.tabIndex = -1;
    document.body.focus();
    document.body.removeAttribute('tabindex');
    window.scrollTo(0, 0);
  });
}

/** Tabs until `selector` has the focus (keyboard only); throws after `max` presses. */
async function tabTo(page, selector, max = 400) {
  for (let i = 0; i < max; i += 1) {
    await page.keyboard.press('Tab');
    if (await page.evaluate((s) => document.activeElement?.matches(s) ?? false, selector)) return i + 1;
  }
  throw new Error(`Tab did not reach ${selector} in ${max} presses`);
}

/** Every interactive element shown now, described (for reachability and the names). */
function shownControls(selector) {
  return [...document.querySelectorAll(selector)].filter((e) => {
    if (e.disabled || e.closest('[inert]') || e.closest('.visually-hidden')) return false;
    if (e.tagName === 'SUMMARY' && e.parentElement?.tagName !== 'DETAILS') return false;
    return e.checkVisibility?.({ visibilityProperty: true }) ?? e.getClientRects().length > 0;
  }).map((e) => {
    const data = [...e.attributes].filter((a) => a.name.startsWith('data-') && !a.name.startsWith('data-i18n') && a.name !== 'data-a11y-i')
      .map((a) => `[${a.name}="${a.value}"]`).join('');
    return `${e.tagName.toLowerCase()}${e.id ? `#${e.id}` : ''}${data}`;
  });
}

/** The accessible names of every interactive element shown now, by key. */
async function controlNames(page) {
  const keys = await page.evaluate(([source, selector]) => {
    // shownControls' own text, compiled by the DevTools protocol with this function (no eval)
    const shown = new Set(source(selector));
    const keyed = [];
    for (const e of document.querySelectorAll(selector)) {
      const data = [...e.attributes].filter((a) => a.name.startsWith('data-') && !a.name.startsWith('data-i18n') && a.name !== 'data-a11y-i')
        .map((a) => `[${a.name}="${a.value}"]`).join('');
      const key = `${e.tagName.toLowerCase()}${e.id ? `#${e.id}` : ''}${data}`;
      if (!shown.has(key)) continue;
      e.setAttribute('data-a11y-i', String(keyed.length));
      keyed.push(key);
    }
    return keyed;
  }, [await page.evaluateHandle(`(${shownControls.toString()})`), FOCUSABLE]);
  const byIndex = await markedNames(page);
  return new Map(keys.map((key, i) => [key, byIndex.get(String(i)) ?? null]));
}

// ---------------------------------------------------------------------------------------------
// Layout

/** Interactive elements smaller than 44 × 44 CSS px (a checkbox counts with its label). */
function smallTargets(selector) {
  const small = [];
  for (const e of document.querySelectorAll(selector)) {
    if (e.disabled && e.tagName !== 'BUTTON') continue;
    if (!(e.checkVisibility?.({ visibilityProperty: true }) ?? e.getClientRects().length > 0)) continue;
    if (e.closest('.visually-hidden') || e.tagName === 'CANVAS' || e.matches('ol, ul, textarea')) continue;
    if (e.classList.contains('skip-link') && document.activeElement !== e) continue;
    const target = e.matches('input[type="checkbox"], input[type="radio"]') ? e.closest('label') ?? e : e;
    const r = target.getBoundingClientRect();
    if (r.width < 43.5 || r.height < 43.5) {
      small.push(`${e.tagName.toLowerCase()}${e.id ? `#${e.id}` : ''}${[...e.attributes].filter((a) => /^data-(jog|action|view|mode|step|edit|program|goto|rename|delete|lang-set|gripper|time-scale|correction|situation)$/.test(a.name)).map((a) => `[${a.name}="${a.value}"]`).join('')} ${Math.round(r.width)}×${Math.round(r.height)}`);
    }
  }
  return small;
}

/**
 * What is lost at this width: the page scrolling sideways, and any shown element that sticks out
 * of the window or is cut by a box that hides its overflow (a box that scrolls keeps it reachable).
 */
function lostContent() {
  const width = document.documentElement.clientWidth;
  const lost = [];
  if (document.documentElement.scrollWidth > width + 1) lost.push(`the page scrolls sideways: ${document.documentElement.scrollWidth} > ${width}`);
  // How each box treats its overflow, and its rectangle, read once per element.
  const boxes = new Map();
  const box = (a) => {
    let b = boxes.get(a);
    if (!b) {
      const s = getComputedStyle(a);
      b = { x: s.overflowX, y: s.overflowY, rect: null };
      boxes.set(a, b);
    }
    return b;
  };
  const rectOf = (a) => { const b = box(a); b.rect ??= a.getBoundingClientRect(); return b.rect; };
  for (const e of document.querySelectorAll('main *, header *, .status *')) {
    if (e.closest('.visually-hidden, #delta-label, svg, .gpu-error') || e.tagName === 'CANVAS' || e.tagName === 'OPTION') continue;
    const r = e.getBoundingClientRect();
    if (r.width === 0 || r.height === 0) continue;
    if (!(e.checkVisibility?.({ visibilityProperty: true }) ?? true)) continue;
    const own = box(e);
    if (/(hidden|clip)/.test(own.x) && e.scrollWidth > e.clientWidth + 1 && !e.classList.contains('scene-wrap')) {
      lost.push(`${e.tagName.toLowerCase()}#${e.id}.${e.className} "${(e.textContent || e.value || '').trim().slice(0, 30)}" cuts its own content (${e.scrollWidth} > ${e.clientWidth})`);
    }
    if (e.matches('button, summary') && (e.scrollWidth > e.clientWidth + 1 || e.scrollHeight > e.clientHeight + 1)) {
      lost.push(`${e.tagName.toLowerCase()} "${(e.textContent ?? '').trim().slice(0, 30)}" is too small for its text (${e.scrollWidth}×${e.scrollHeight} > ${e.clientWidth}×${e.clientHeight})`);
    }
    let inScroller = false;
    for (let a = e.parentElement; a && a !== document.body; a = a.parentElement) {
      const s = box(a);
      if (/(auto|scroll)/.test(s.x) || /(auto|scroll)/.test(s.y)) { inScroller = true; break; }
      if (/(hidden|clip)/.test(s.x) || /(hidden|clip)/.test(s.y)) {
        const b = rectOf(a);
        if (r.left < b.left - 1 || r.right > b.right + 1 || r.top < b.top - 1 || r.bottom > b.bottom + 1) {
          lost.push(`${e.tagName.toLowerCase()}.${e.className} "${(e.textContent ?? '').trim().slice(0, 30)}" cut by ${a.tagName.toLowerCase()}.${a.className}`);
        }
        break;
      }
    }
    if (!inScroller && (r.left < -1 || r.right > width + 1)) {
      lost.push(`${e.tagName.toLowerCase()}.${e.className} "${(e.textContent ?? '').trim().slice(0, 30)}" at x ${Math.round(r.left)}…${Math.round(r.right)} of ${width}`);
    }
  }
  // Nothing covers a control: no two controls overlap, no badge on the 3D view lies on one.
  const shown = (e) => e.getClientRects().length > 0 && (e.checkVisibility?.({ visibilityProperty: true }) ?? true);
  const controls = [...document.querySelectorAll('main button, main input:not([type="hidden"]), main select, main summary, header button')]
    .filter((e) => shown(e) && !e.closest('.visually-hidden'));
  const covers = [...document.querySelectorAll('.backend-badge, .slow-badge, .stop-badge')].filter(shown);
  /** The part of an element not clipped away by a box round it that hides or scrolls its overflow. */
  const visibleRect = (e) => {
    const r = e.getBoundingClientRect();
    let [left, top, right, bottom] = [r.left, r.top, r.right, r.bottom];
    for (let a = e.parentElement; a && a !== document.body; a = a.parentElement) {
      const s = box(a);
      if (s.x === 'visible' && s.y === 'visible') continue;
      const b = rectOf(a);
      [left, top, right, bottom] = [Math.max(left, b.left), Math.max(top, b.top), Math.min(right, b.right), Math.min(bottom, b.bottom)];
    }
    return { left, top, right, bottom };
  };
  const overlap = (a, b) => {
    const [r, q] = [visibleRect(a), visibleRect(b)];
    return Math.min(r.right, q.right) - Math.max(r.left, q.left) > 1 && Math.min(r.bottom, q.bottom) - Math.max(r.top, q.top) > 1;
  };
  const name = (e) => `${e.tagName.toLowerCase()}${e.id ? `#${e.id}` : ''} "${(e.textContent || e.getAttribute('aria-label') || '').trim().slice(0, 20)}"`;
  controls.forEach((a, i) => {
    for (const b of controls.slice(i + 1)) if (!a.contains(b) && !b.contains(a) && !a.closest('label')?.contains(b) && overlap(a, b)) lost.push(`${name(a)} overlaps ${name(b)}`);
    for (const c of covers) if (overlap(a, c)) lost.push(`${name(c)} covers ${name(a)}`);
  });
  return [...new Set(lost)].slice(0, 20);
}

/** A rich page (no move): stored positions, a program with output, every panel open, the comparison. */
async function richState(page) {
  await storedPositions(page);
  await panelsOpen(page, { jog: false });
  await page.evaluate(() => document.querySelector('[data-edit="discard"]').click());
  await frames(page);
}

// ---------------------------------------------------------------------------------------------
// Live regions

/** Counts the text changes of every live region from now on (and keeps the announcer's texts). */
async function watchLiveRegions(page) {
  await page.evaluate(() => {
    const live = '[aria-live]:not([aria-live="off"]), [role="status"], [role="alert"], [role="log"], [role="timer"], [role="marquee"], output';
    window.rm501Live?.observer.disconnect();
    const counts = new Map();
    const said = [];
    const observer = new MutationObserver((records) => {
      for (const record of records) {
        const node = record.target instanceof Element ? record.target : record.target.parentElement;
        const region = node?.closest(live);
        if (!region) continue;
        const key = region.id || region.className || region.tagName;
        counts.set(key, (counts.get(key) ?? 0) + 1);
        if (region.id === 'announcer' && record.type === 'childList') said.push(region.textContent);
      }
    });
    observer.observe(document.body, { subtree: true, childList: true, characterData: true });
    window.rm501Live = { observer, counts, said };
  });
}

function liveCounts(page) {
  return page.evaluate(() => ({ counts: Object.fromEntries(window.rm501Live.counts), said: [...window.rm501Live.said] }));
}

// ---------------------------------------------------------------------------------------------

function a11yTests(browser) {
  /** @type {import('playwright-core').Page} */
  let page;
  return [
    ['page_loads_under_its_csp_without_violations', async () => {
      page = await open(browser, { lang: 'de' });
      await installColourHelpers(page);
      const policy = await page.evaluate(() => document.querySelector('meta[http-equiv="Content-Security-Policy"]')?.getAttribute('content') ?? '');
      const directives = new Map(policy.split(';').map((d) => d.trim()).filter(Boolean).map((d) => {
        const [name, ...values] = d.split(/\s+/);
        return [name, values.join(' ')];
      }));
      check(directives.get('script-src') === "'self' 'wasm-unsafe-eval'", `script-src is exactly 'self' 'wasm-unsafe-eval': ${directives.get('script-src')}`);
      check(directives.get('default-src') === "'self'", `default-src 'self': ${policy}`);
      check(directives.get('object-src') === "'none'" && directives.get('base-uri') === "'self'", `object-src 'none', base-uri 'self': ${policy}`);
      check(!/unsafe-inline|unsafe-eval'|\*/.test(policy.replace("'wasm-unsafe-eval'", '')), `no unsafe-inline, unsafe-eval or wildcard: ${policy}`);
      // The meta comes before any script or stylesheet (a policy only covers what follows it).
      const first = await page.evaluate(() => [...document.head.children].findIndex((e) => e.matches('script, link[rel="stylesheet"], style')));
      const meta = await page.evaluate(() => [...document.head.children].findIndex((e) => e.matches('meta[http-equiv="Content-Security-Policy"]')));
      check(meta >= 0 && meta < first, `the CSP meta (${meta}) precedes the first script or stylesheet (${first})`);
      // The served page has no inline style attribute or <style>, no inline script or handler
      // (the styles app.js sets go through the CSSOM, which the policy allows).
      const html = await (await fetch(url)).text();
      check(!/\sstyle=|<style|<script(?![^>]*\ssrc=)|\son[a-z]+=/i.test(html), 'no inline style, script or handler in index.html');
      check(['webgpu', 'webgl2'].includes((await state(page)).backend), 'the page runs');
      await assertClean(page);
    }],

    ['axe_finds_no_violations_in_german', async () => {
      await auditStates(page, mainStates(page, 'de'));
      await closePanels(page);
      await assertClean(page);
    }],

    ['live_region_announces_the_end_of_a_move_and_refusals_not_every_frame', async () => {
      await reset(page);
      // The readouts that change every frame are no live regions (and no <output>, implicitly one).
      const liveReadouts = await page.evaluate(() => {
        const live = '[aria-live]:not([aria-live="off"]), [role="status"], [role="alert"], [role="log"], [role="timer"], [role="marquee"], output';
        return ['#joints-table', '#tcp-table', '#status-text', '#status-motion', '.jog-angle', '#matrix-now', '#motion-readout',
          '#movemaster-table', '#ik-readout', '#correction-box', '#plot', '#program-info', '#override-value', '#delta-label']
          .flatMap((s) => [...document.querySelectorAll(s)].filter((e) => e.closest(live)).map(() => s));
      });
      check(liveReadouts.length === 0, `per-frame readouts inside a live region: ${liveReadouts.join(', ')}`);
      const announcer = await page.evaluate(() => {
        const a = document.querySelector('#announcer');
        return { role: a.getAttribute('role'), live: a.getAttribute('aria-live'), hidden: getComputedStyle(a).clip, status: document.querySelector('#status').getAttribute('aria-live') };
      });
      check(announcer.role === 'status' && announcer.live === 'polite', `#announcer is a polite status region: ${JSON.stringify(announcer)}`);
      check(announcer.status === null, 'the visible status line is no live region');
      // A 2 s hold: nothing is said while it runs; one sentence when the arm is at rest again.
      await watchLiveRegions(page);
      await page.evaluate(() => window.teachbox.holdStart('j1-'));
      await page.waitForTimeout(2000);
      const during = await liveCounts(page);
      check((await state(page)).holding, 'the hold runs');
      check(Object.keys(during.counts).length === 0, `live regions changed during the hold: ${JSON.stringify(during.counts)}`);
      await page.evaluate(() => window.teachbox.holdStop());
      await waitIdle(page);
      await frames(page);
      const after = await liveCounts(page);
      check(after.said.length === 1 && /Bewegung beendet/.test(after.said[0]), `one sentence at the end of the hold: ${JSON.stringify(after.said)}`);
      check(Object.keys(after.counts).every((k) => k === 'announcer'), `only the announcer spoke: ${JSON.stringify(after.counts)}`);
      // A refusal is said at once, with the joint it names.
      await page.evaluate(() => window.teachbox.moveToJoints([0, 60, -60, -60, 400]));
      await frames(page);
      const refused = await liveCounts(page);
      check(refused.said.length === 2 && refused.said[1].includes('J5'), `the refusal is announced: ${JSON.stringify(refused.said)}`);
      // The emergency stop mid-move is said (once), then nothing more.
      await page.evaluate(() => { window.teachbox.setStep(50); window.teachbox.jog('j1+'); });
      await page.waitForTimeout(250);
      await page.keyboard.press('Escape');
      await frames(page);
      await page.waitForTimeout(300);
      const stopped = await liveCounts(page);
      const stopLine = stopped.said.slice(2);
      check(stopLine.length === 1 && /NOT-HALT|gestoppt/i.test(stopLine[0]), `the stop is announced once: ${JSON.stringify(stopLine)}`);
      measure(`announcer: ${stopped.said.length} sentences for a 2 s hold, a refusal and a stop: ${JSON.stringify(stopped.said)}`);
      await assertClean(page);
    }],

    ['the_3d_view_has_a_text_alternative_that_follows_the_arm', async () => {
      await reset(page);
      const rest = await axNode(page, '#scene');
      const at = await state(page);
      const angle = (v) => `${(Math.abs(v) < 0.05 ? 0 : v).toFixed(1).replace('.', ',').replace('-', '−')}°`;
      check(rest.name === '3D-Ansicht des RM-501', `the canvas' name: "${rest.name}"`);
      check(rest.role === 'application', `the canvas is a keyboard-operated application: ${rest.role}`);
      check(/Ansicht: (Perspektive|Draufsicht|Vorne|Seite|eigene)/.test(rest.description) && /Der Arm steht/.test(rest.description)
        && rest.description.includes(at.joints_deg.map(angle).join('; ')) && /Modus: Gelenke/.test(rest.description),
        `at rest it says the view, the pose ${at.joints_deg.map(angle).join('; ')} and the mode: ${rest.description}`);
      check(/Pfeiltasten drehen/.test(rest.description), `it says its keys: ${rest.description}`);
      // During a move it is written once (the start), not per frame; at the end the new pose.
      await page.evaluate(() => {
        const box = document.querySelector('#scene-desc');
        window.rm501DescWrites = 0;
        window.rm501DescObserver = new MutationObserver(() => { window.rm501DescWrites += 1; });
        window.rm501DescObserver.observe(box, { childList: true, characterData: true, subtree: true });
        window.teachbox.setMode('xyz');
      });
      await frames(page);
      await page.evaluate(() => { window.rm501DescWrites = 0; window.teachbox.setStep(20); window.teachbox.jog('y+'); });
      const s = await waitIdle(page);
      await frames(page);
      const writes = await page.evaluate(() => window.rm501DescWrites);
      check(writes >= 1 && writes <= 3, `the description was written ${writes} times for one jog (start and end)`);
      const moved = await axNode(page, '#scene');
      const caseTitle = { normal: 'Normalfall', antiparallel: 'Antiparallel', tool_vertical: 'Werkzeug senkrecht', on_axis: 'Ziel auf der Drehachse' }[s.correction.case];
      const delta = s.correction.delta_deg.toFixed(2).replace('.', ',').replace('-', '−');
      check(/Modus: XYZ/.test(moved.description) && moved.description.includes(caseTitle) && moved.description.includes(`Δ = ${delta}°`),
        `after an XYZ jog it says the mode, the case (${caseTitle}) and Δ = ${delta}°: ${moved.description}`);
      check(moved.description.includes(`${s.tcp_mm[1].toFixed(1).replace('.', ',').replace('-', '−')} mm`), `and the TCP's y: ${moved.description}`);
      const plot = await axNode(page, '#plot');
      check(plot.role === 'image' && /Y\+/.test(plot.name) && /führende Achse J/.test(plot.name), `the plot says its move: ${plot.role} "${plot.name}"`);
      await page.evaluate(() => window.rm501DescObserver.disconnect());
      await assertClean(page);
    }],

    ['keyboard_walk_reaches_every_control_with_a_visible_focus_and_a_name', async () => {
      await reset(page);
      await page.evaluate(() => {
        window.teachbox.store('pick');
        window.teachbox.setProgram(['10 WH', '20 ED']);
      });
      await focusTop(page);
      await frames(page);
      const expected = new Set(await page.evaluate(shownControls, FOCUSABLE));
      const walk = [];
      for (let i = 0; i < 400; i += 1) {
        const stop = await tab(page, i);
        if (!stop || stop.repeat) break;
        walk.push(stop);
      }
      const names = await markedNames(page);
      for (const stop of walk) Object.assign(stop, { name: names.get(stop.n)?.name ?? '', role: names.get(stop.n)?.role ?? '' });
      measure(`keyboard walk (DE, 1280×800): ${walk.length} Tab stops`);
      check(walk[0]?.key === 'a' && /Teachbox/.test(walk[0].name), `the first stop is the skip link: ${JSON.stringify(walk[0])}`);
      const noName = walk.filter((s) => s.name === '');
      check(noName.length === 0, `Tab stops without a name: ${noName.map((s) => s.key).join(', ')}`);
      const noRing = walk.filter((s) => !s.ringOk || !s.visible || !s.onScreen);
      check(noRing.length === 0, `Tab stops without a visible focus ring on screen: ${noRing.map((s) => `${s.key} ${JSON.stringify(s.ring)} on screen ${s.onScreen}`).join('\n')}`);
      const reached = new Set(walk.map((s) => s.key));
      const missed = [...expected].filter((k) => !reached.has(k));
      check(missed.length === 0, `controls Tab never reached: ${missed.join(', ')}`);
      // Reading order: language → 3D view → its buttons → pendant (E-stop first) → readouts → computation → teach-in.
      const at = (re) => walk.findIndex((s) => re.test(s.key));
      const order = [/data-lang-set="de"/, /canvas#scene/, /data-view="perspective"/, /data-action="stop"/, /data-jog="j1-"/,
        /data-correction="corrected"/, /data-action="copy-computation"/, /data-action="open-file"/, /#position-name/];
      const positions = order.map(at);
      check(positions.every((p, i) => p >= 0 && (i === 0 || p > positions[i - 1])), `Tab order: ${order.map((re, i) => `${re.source}@${positions[i]}`).join(' ')}`);
      // The skip link goes to the pendant: the next Tab is the E-stop.
      await focusTop(page);
      await page.keyboard.press('Tab');
      await page.keyboard.press('Enter');
      await page.keyboard.press('Tab');
      check(await page.evaluate(() => document.activeElement?.matches('[data-action="stop"]')), 'skip link → Tab → the E-stop');
      await assertClean(page);
    }],

    ['hold_to_jog_by_keyboard_on_a_focused_jog_key', async () => {
      await reset(page);
      await focusTop(page);
      await tabTo(page, '[data-jog="j1+"]');
      const start = (await state(page)).joints_deg[0];
      // A short Space press: one step of 10°.
      await page.keyboard.press('Space');
      let s = await waitIdle(page);
      check(Math.abs(s.joints_deg[0] - start - 10) < 1e-9 && s.plan?.origin.kind === 'jog', `Space: one step (${start} → ${s.joints_deg[0]}, ${s.plan?.origin.kind})`);
      // A short Enter press: one more.
      await page.keyboard.press('Enter');
      s = await waitIdle(page);
      check(Math.abs(s.joints_deg[0] - start - 20) < 1e-9, `Enter: one more step (${s.joints_deg[0]})`);
      // Space held (with the key's auto-repeat): it holds, and the arm keeps going until released.
      const before = s.joints_deg[0];
      // (Waits for the arm, not for fixed times: on a busy machine frames are slow.)
      const held = Date.now();
      await page.keyboard.down('Space');
      await page.waitForFunction((b) => { const n = window.teachbox.state(); return n.holding && n.joints_deg[0] > b + 0.5; }, before, { timeout: 20_000, polling: 20 });
      const early = await state(page);
      for (let i = 0; i < 5; i += 1) {
        await page.keyboard.down('Space'); // auto-repeat: repeat = true, ignored
        await page.waitForTimeout(100);
      }
      await page.waitForFunction((e) => window.teachbox.state().joints_deg[0] > e + 1, early.joints_deg[0], { timeout: 20_000, polling: 20 });
      const late = await state(page);
      check(early.holding && late.holding && late.motion_phase === 'holding', `Space held: hold-to-jog (${early.motion_phase}, ${late.motion_phase})`);
      check(late.joints_deg[0] > early.joints_deg[0] + 1 && early.joints_deg[0] > before, `the arm moves on while held: ${before} → ${early.joints_deg[0]} → ${late.joints_deg[0]}`);
      check(await page.evaluate(() => document.querySelector('[data-jog="j1+"]').classList.contains('pressed')), 'the key shows pressed');
      await page.keyboard.up('Space');
      s = await waitIdle(page);
      check(!s.holding && s.plan?.origin.kind === 'hold' && s.joints_deg[0] > late.joints_deg[0] - 1e-9, `released: the hold ends (${s.plan?.origin.kind}, ${s.joints_deg[0]})`);
      measure(`keyboard hold: J1 ${before.toFixed(2)}° → ${s.joints_deg[0].toFixed(2)}° with Space held ${((Date.now() - held) / 1000).toFixed(1)} s`);
      // Enter held does the same.
      await page.keyboard.down('Enter');
      await page.waitForFunction(() => window.teachbox.state().holding, null, { timeout: 20_000, polling: 20 });
      await page.keyboard.up('Enter');
      s = await waitIdle(page);
      check(s.plan?.origin.kind === 'hold', `Enter held: hold-to-jog (${s.plan?.origin.kind})`);
      // While the arm moves, Space on the focused jog key is the emergency stop.
      await page.evaluate(() => window.teachbox.setStep(50));
      await page.keyboard.press('Enter');
      await page.waitForFunction(() => window.teachbox.state().moving, null, { timeout: 5000, polling: 20 });
      await page.keyboard.press('Space');
      s = await state(page);
      check(!s.moving && s.plan?.stopped, `Space stops it (moving ${s.moving}, stopped ${s.plan?.stopped})`);
      // Focus leaving a key held by the keyboard lets it go.
      await page.evaluate(() => window.teachbox.clearMessage());
      await page.keyboard.down('Enter');
      await page.waitForFunction(() => window.teachbox.state().holding, null, { timeout: 20_000, polling: 20 });
      await page.keyboard.press('Tab');
      await page.keyboard.up('Enter');
      s = await waitIdle(page);
      check(!s.holding, 'Tab away from a held key ends the hold');
      await assertClean(page);
    }],

    ['the_3d_view_is_operated_by_keys', async () => {
      await reset(page);
      // At home the TCP is far from the orbit centre, so every camera change moves it on the canvas.
      await page.evaluate(() => window.teachbox.home());
      await waitIdle(page);
      await focusTop(page);
      await tabTo(page, '#scene');
      const tcp = async () => { await frames(page); return (await state(page)).overlay.tcp_px; };
      const view = () => page.evaluate(() => ({
        view: document.querySelector('#scene').dataset.viewShown,
        pressed: [...document.querySelectorAll('[data-view][aria-pressed="true"]')].map((b) => b.dataset.view),
      }));
      const home = await tcp();
      check(home !== null, 'the TCP is on the canvas');
      check((await view()).view === 'perspective', 'the page starts in the perspective view');
      // The key help shows while the view has the focus; Esc dismisses it (and stops the arm).
      const hint = () => page.evaluate(() => getComputedStyle(document.querySelector('.view-keys-hint')).display !== 'none');
      check(await hint(), 'the view keys are shown while it has the focus');
      await page.keyboard.press('Escape');
      check(!(await hint()), 'Esc dismisses the key hint');
      const moved = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1]);
      await page.keyboard.press('ArrowLeft');
      const orbited = await tcp();
      check(moved(orbited, home) > 2, `← orbits: the TCP moved on the canvas ${home} → ${orbited}`);
      check((await view()).view === 'custom' && (await view()).pressed.length === 0, 'an orbited view is no preset');
      await page.keyboard.press('ArrowUp');
      check(moved(await tcp(), orbited) > 2, '↑ orbits');
      const size = await page.evaluate(() => [document.querySelector('#scene').width, document.querySelector('#scene').height]);
      const centre = (p) => Math.hypot(p[0] - size[0] / 2, p[1] - size[1] / 2);
      const beforeZoom = await tcp();
      await page.keyboard.press('+');
      const zoomed = await tcp();
      check(moved(zoomed, beforeZoom) > 1 && centre(zoomed) <= centre(beforeZoom) + 1e-6, `+ zooms towards the TCP: ${beforeZoom} → ${zoomed}`);
      await page.keyboard.press('-');
      check(moved(await tcp(), zoomed) > 1, '− zooms out');
      const beforePan = await tcp();
      await page.keyboard.press('Shift+ArrowRight');
      check(moved(await tcp(), beforePan) > 2, 'Shift+→ pans');
      // V: from a custom view the first preset (perspective: the view the page started with).
      await page.keyboard.press('v');
      check(moved(await tcp(), home) < 1e-6 && (await view()).view === 'perspective', 'V back to the perspective preset');
      check((await view()).pressed.join() === 'perspective', 'its button shows pressed');
      await page.keyboard.press('v');
      check((await view()).view === 'top' && moved(await tcp(), home) > 2, 'V again: the top view');
      await page.keyboard.press('Shift+V');
      check((await view()).view === 'perspective', 'Shift+V: back to perspective');
      await page.keyboard.press('v');
      await page.keyboard.press('Home');
      check((await view()).view === 'perspective' && moved(await tcp(), home) < 1e-6, 'Home: perspective');
      const desc = await axNode(page, '#scene');
      check(/Perspektive/.test(desc.description), `the description names the view: ${desc.description.slice(0, 60)}`);
      // The page does not scroll by the arrow keys while the view has the focus.
      const keys = await page.evaluate(() => Number(document.querySelector('#scene').dataset.cameraKeys));
      check(keys >= 7, `${keys} camera keys counted`);
      await assertClean(page);
    }],

    ['language_switch_by_keyboard_and_every_name_follows', async () => {
      await reset(page);
      await richState(page);
      const german = await controlNames(page);
      await focusTop(page);
      await tabTo(page, '[data-lang-set="en"]');
      await page.keyboard.press('Enter');
      await waitDom(page, () => document.documentElement.lang === 'en' && document.body.dataset.lang === 'en');
      check(await page.evaluate(() => document.querySelector('[data-lang-set="en"]').getAttribute('aria-pressed')) === 'true', 'EN pressed');
      await frames(page);
      const english = await controlNames(page);
      const empty = [...english].filter(([, n]) => !n?.name).map(([k]) => k);
      check(empty.length === 0, `controls without a name in English: ${empty.join(', ')}`);
      // A name that reads the same in both languages must be language-neutral (symbols, axis and
      // joint names, numbers, the robot's own words); one that reads German in English is untranslated.
      const neutral = /^[\sA-Z0-9θ+−\-×¼/.,:;()°→✎✕↑↓↺▶⇥‖▷■·–…„“”"'_]*$|^(DE – Deutsch|EN – English|TCP|TOOL|Teachbox)$/u;
      const same = [...english].filter(([k, n]) => german.get(k)?.name === n.name && !neutral.test(n.name));
      check(same.length === 0, `names not translated: ${same.map(([k, n]) => `${k} "${n.name}"`).join(', ')}`);
      const germanWords = /\b(und|oder|der|die|das|Schritt|Gelenk|Speichern|Öffnen|Zeile|Anfahren|Grundstellung|löschen|umbenennen|anfahren)\b|[äöüß]/iu;
      const german_in_english = [...english].filter(([, n]) => germanWords.test(n.name) && !/pick|a-rather-long/.test(n.name));
      check(german_in_english.length === 0, `German names on the English page: ${german_in_english.map(([k, n]) => `${k} "${n.name}"`).join(', ')}`);
      const canvas = await axNode(page, '#scene');
      check(canvas.name === '3D view of the RM-501' && /View: /.test(canvas.description) && /Mode: /.test(canvas.description), `the view in English: ${canvas.name} / ${canvas.description.slice(0, 80)}`);
      measure(`names: ${english.size} controls named in DE and in EN`);
      await closePanels(page);
      await assertClean(page);
    }],

    ['axe_finds_no_violations_in_english', async () => {
      await auditStates(page, QUICK ? mergedStates(page, 'en') : mainStates(page, 'en'));
      await closePanels(page);
      // back to German for the rest
      await page.click('[data-lang-set="de"]');
      await assertClean(page);
    }],

    ['legend_swatches_and_view_overlays_have_contrast', async () => {
      await reset(page);
      // The legend: each swatch ≥ 3:1 against the card or against its ring, the ring ≥ 3:1 against the card.
      const legend = await page.evaluate(() => {
        const { parse, ratio, backdrop } = window.rm501Colour;
        return [...document.querySelectorAll('.legend-list .sw')].map((sw) => {
          const style = getComputedStyle(sw);
          const fill = parse(style.getPropertyValue('--c').trim().replace(/^#(..)(..)(..)$/, (_, r, g, b) => `rgb(${parseInt(r, 16)}, ${parseInt(g, 16)}, ${parseInt(b, 16)})`));
          const ring = parse(/rgba?\([^)]+\)/.exec(style.boxShadow)?.[0]);
          const card = backdrop(sw.parentElement);
          return { swatch: sw.className, colour: style.getPropertyValue('--c').trim(), opacity: style.opacity, fillCard: ratio(fill, card), fillRing: ring ? ratio(fill, ring) : 0, ringCard: ring ? ratio(ring, card) : 0 };
        });
      });
      check(legend.length >= 14, `${legend.length} swatches`);
      const weak = legend.filter((l) => l.opacity !== '1' || l.ringCard < 3 || Math.max(l.fillCard, l.fillRing) < 3);
      check(weak.length === 0, `legend swatches below 3:1: ${JSON.stringify(weak)}`);
      // The page's overlays on the 3D view: text ≥ 4.5:1 over any picture (their background over
      // black and over white), the view's buttons' text too.
      if (!(await page.evaluate(() => { const n = window.teachbox.state(); return n.correction !== null && n.correction_current; }))) {
        // the Δ label shows with the correction of the last move (the English audit's refused jog)
        await page.evaluate(() => { window.teachbox.setMode('xyz'); window.teachbox.setStep(20); window.teachbox.jog('y-'); });
        await waitIdle(page);
      }
      await page.evaluate(() => window.teachbox.setTimeScale(0.25));
      await waitDom(page, () => !document.querySelector('#delta-label').hidden && !document.querySelector('#slow-badge').hidden);
      const overlays = await page.evaluate(() => {
        const { parse, ratio, over } = window.rm501Colour;
        const worst = (e) => {
          const fg = parse(getComputedStyle(e).color);
          let bg = [0, 0, 0, 0];
          for (let a = e; a && !a.classList.contains('scene-wrap'); a = a.parentElement) {
            const c = parse(getComputedStyle(a).backgroundColor);
            if (c && c[3] > 0) { bg = c; break; }
          }
          return Math.min(ratio(fg, over(bg, [0, 0, 0, 1])), ratio(fg, over(bg, [255, 255, 255, 1])));
        };
        return ['.view-buttons button', '.view-hint span', '#backend-badge', '#slow-badge', '#delta-label', '.axis-label']
          .flatMap((s) => [...document.querySelectorAll(s)].filter((e) => e.getClientRects().length).map((e) => ({ s, ratio: Math.round(worst(e) * 100) / 100 })));
      });
      await page.evaluate(() => window.teachbox.setTimeScale(1));
      const low = overlays.filter((o) => o.ratio < 4.5);
      check(low.length === 0, `overlay text below 4.5:1 over the 3D picture: ${JSON.stringify(low)}`);
      measure(`view overlays, worst case over black or white: ${overlays.map((o) => `${o.s} ${o.ratio}`).join(', ')}`);
      // The 3D view's own colours (Rust, crates/render palette): each overlay ≥ 3:1 against the
      // scene's background, the table it is drawn on and the top-view inset (WCAG 1.4.11). A translucent one is
      // measured as blended in sRGB and in linear light (the surface blends in one of them), the
      // lower ratio counts.
      const palette = renderPalette();
      const grounds = { background: palette.BACKGROUND, table: palette.TABLE, inset: palette.INSET_BACKGROUND };
      // DELTA_WEDGE's alpha is its faintest (the renderer's wedge is stronger when narrower).
      const overlayNames = ['AXIS_X', 'AXIS_Y', 'AXIS_Z', 'P0', 'A0', 'A0_CORRECTED', 'A0_UNCORRECTED', 'DELTA_ARC', 'DELTA_WEDGE',
        'COMPARISON', 'COMPARISON_DARK', 'COMPARISON_A0', 'REFUSED', 'DROP_LINE', 'TCP_PATH', 'STRAIGHT_LINE', 'GHOST'];
      check(overlayNames.every((n) => palette[n]), `palette lacks ${overlayNames.filter((n) => !palette[n])}`);
      const lin = (v) => (v <= 0.04045 ? v / 12.92 : ((v + 0.055) / 1.055) ** 2.4);
      const enc = (l) => (l <= 0.0031308 ? 12.92 * l : 1.055 * l ** (1 / 2.4) - 0.055);
      const low3d = [];
      const rows = overlayNames.map((name) => {
        const c = palette[name];
        const on = (g) => {
          if (c.length !== 4) return contrast(c, g);
          const a = c[3];
          const srgb = g.map((v, i) => c[i] * a + v * (1 - a));
          const linear = g.map((v, i) => enc(lin(c[i]) * a + lin(v) * (1 - a)));
          return Math.min(contrast(srgb, g), contrast(linear, g));
        };
        const [bg, table, inset] = [on(grounds.background), on(grounds.table), on(grounds.inset)];
        const low = Math.min(bg, table, inset) < 3;
        if (low) low3d.push(name);
        return `${name} ${hex(c)}${c.length === 4 ? ` α${c[3]}` : ''}: ${bg.toFixed(2)} on the background ${hex(grounds.background)}, ${table.toFixed(2)} on the table ${hex(grounds.table)}, ${inset.toFixed(2)} in the top-view inset ${hex(grounds.inset)}${low ? ' (< 3:1)' : ''}`;
      });
      measure(`3D overlay colours (crates/render/src/scene.rs palette):\n    ${rows.join('\n    ')}`);
      check(low3d.length === 0, `3D overlay colours below 3:1 against the background, the table or the inset: ${low3d.join(', ')}`);
      // The legend shows the palette's colours (a changed palette needs the legend changed too).
      const legendOf = { 'sw-x': 'AXIS_X', 'sw-y': 'AXIS_Y', 'sw-z': 'AXIS_Z', 'sw-p0': 'P0', 'sw-a0': 'A0', 'sw-a0-uncorrected': 'A0_UNCORRECTED',
        'sw-a0-corrected': 'A0_CORRECTED', 'sw-delta': 'DELTA_ARC', 'sw-refused': 'REFUSED', 'sw-path': 'TCP_PATH', 'sw-straight': 'STRAIGHT_LINE', 'sw-tcp': 'DELTA_ARC',
        'sw-comparison': 'COMPARISON', 'sw-ghost': 'GHOST' };
      const differs = legend.flatMap((l) => {
        const cls = l.swatch.split(' ').find((c) => legendOf[c]);
        return cls && hex(palette[legendOf[cls]]) !== l.colour ? [`${cls} ${l.colour} ≠ ${legendOf[cls]} ${hex(palette[legendOf[cls]])}`] : [];
      });
      check(differs.length === 0, `legend colours differ from the 3D palette: ${differs.join(', ')}`);
      await assertClean(page);
    }],

    ['reduced_motion_removes_the_page_transitions', async () => {
      const duration = () => page.evaluate(() => ({
        button: getComputedStyle(document.querySelector('[data-action="home"]')).transitionDuration,
        jog: getComputedStyle(document.querySelector('[data-jog="j1+"]')).transitionDuration,
      }));
      await page.emulateMedia({ reducedMotion: 'no-preference' });
      const normal = await duration();
      await page.emulateMedia({ reducedMotion: 'reduce' });
      const reduced = await duration();
      await page.emulateMedia({ reducedMotion: null });
      const seconds = (text) => Math.max(...text.split(',').map((v) => parseFloat(v) * (v.trim().endsWith('ms') ? 0.001 : 1)));
      check(seconds(normal.button) >= 0.1 && seconds(normal.jog) >= 0.1, `transitions without the preference: ${JSON.stringify(normal)}`);
      check(seconds(reduced.button) <= 0.001 && seconds(reduced.jog) <= 0.001, `none with prefers-reduced-motion: ${JSON.stringify(reduced)}`);
      // The arm still moves (its motion is the content).
      await page.emulateMedia({ reducedMotion: 'reduce' });
      const refused = await page.evaluate(() => {
        const tb = window.teachbox;
        tb.setMode('joint');
        tb.setStep(10);
        // Away from the nearer bound of J1 (earlier tests may have left it anywhere).
        return tb.jog(tb.state().joints_deg[0] > 0 ? 'j1-' : 'j1+');
      });
      check(refused === null, `the jog was refused: ${refused}`);
      const moved = await state(page);
      check(moved.moving || moved.waiting, 'the arm moves with reduced motion');
      await waitIdle(page);
      await page.emulateMedia({ reducedMotion: null });
    }],

    ['touch_targets_are_44px_on_tablets_and_phones', async () => {
      await reset(page);
      await richState(page);
      const results = [];
      const viewports = [{ width: 768, height: 1024 }, { width: 1024, height: 768 }, { width: 320, height: 640 }];
      if (!QUICK) viewports.splice(2, 0, { width: 390, height: 844 });
      for (const viewport of viewports) {
        await page.setViewportSize(viewport);
        await frames(page);
        const small = await page.evaluate(smallTargets, FOCUSABLE);
        results.push([`${viewport.width}×${viewport.height}`, small]);
      }
      await page.setViewportSize(LAPTOP);
      // A touch screen as wide as a laptop's (pointer: coarse, wider than the tablet layouts):
      // the same sizes (full run only: the same CSS block as above).
      if (!QUICK) {
        const touch = await open(browser, { lang: 'de', viewport: { width: 1366, height: 1024 }, hasTouch: true });
        try {
          const coarse = await touch.evaluate(() => matchMedia('(pointer: coarse)').matches);
          if (coarse) results.push(['1366×1024 touch', await touch.evaluate(smallTargets, FOCUSABLE)]);
          else measure('1366×1024 touch: this Chromium reports no coarse pointer, not measured');
          await assertClean(touch);
        } finally {
          await touch.closeAll();
        }
      }
      for (const [where, small] of results) measure(`touch targets < 44×44 at ${where}: ${small.length}${small.length ? ` (${small.join(', ')})` : ''}`);
      const failing = results.filter(([, small]) => small.length);
      check(failing.length === 0, `targets below 44×44 CSS px: ${failing.map(([w, s]) => `${w}: ${s.join(', ')}`).join('\n')}`);
    }],

    ['nothing_is_lost_at_320px_and_at_200_percent_zoom', async () => {
      // 640 × 400 CSS px is a 1280 × 800 window at 200 % (the same layout; the pixel ratio only
      // changes the sharpness).
      const results = [];
      const viewports = [
        [{ width: 320, height: 640 }, ['de', 'en']],
        [{ width: 640, height: 400 }, QUICK ? ['de'] : ['de', 'en']],
        [{ width: 768, height: 1024 }, ['de']],
        ...(QUICK ? [] : [[{ width: 1024, height: 768 }, ['en']], [LAPTOP, ['de']]]),
      ];
      for (const [viewport, langs] of viewports) {
        await page.setViewportSize(viewport);
        await frames(page);
        for (const lang of langs) {
          await page.evaluate((l) => document.querySelector(`[data-lang-set="${l}"]`).click(), lang);
          await frames(page);
          results.push([`${viewport.width}×${viewport.height} ${lang}`, await page.evaluate(lostContent)]);
        }
        // The pendant and the status line can be reached: scroll to the E-stop and the jog keys.
        await page.locator('[data-action="stop"]').scrollIntoViewIfNeeded();
        check(await page.locator('[data-action="stop"]').isVisible(), 'the E-stop is reachable');
      }
      // Full run: the audit at the phone width too (scrolled boxes, sizes, contrast there).
      let narrow = [];
      if (!QUICK) {
        await page.setViewportSize({ width: 320, height: 640 });
        await page.evaluate(() => document.querySelector('[data-lang-set="de"]').click());
        narrow = await audit(page, 'de:320x640-panels-open');
      }
      await page.setViewportSize(LAPTOP);
      await page.evaluate(() => document.querySelector('[data-lang-set="de"]').click());
      check(narrow.length === 0, `axe at 320 × 640: ${narrow.map((v) => v.id).join(', ')}`);
      for (const [where, lost] of results) measure(`lost content at ${where}: ${lost.length}${lost.length ? ` (${lost.join('; ')})` : ''}`);
      const failing = results.filter(([, lost]) => lost.length);
      check(failing.length === 0, `content lost:\n${failing.map(([w, l]) => `${w}: ${l.join('\n  ')}`).join('\n')}`);
      await closePanels(page);
      await assertClean(page);
    }],

    ...(QUICK ? [] : [['webgl2_page_loads_under_the_csp_and_axe_finds_nothing', async () => {
      const gl = await open(browser, { lang: 'de', backend: 'webgl2' });
      try {
        check((await state(gl)).backend === 'webgl2', 'the WebGL2 backend');
        await auditStates(gl, mainStates(gl, 'webgl2').filter(([label]) => /load|xyz-correction|refusal/.test(label)));
        await assertClean(gl);
      } finally {
        await gl.closeAll();
      }
    }]]),

    ['csp_refuses_inline_script_eval_inline_style_and_foreign_scripts', async () => {
      const outcome = await page.evaluate(async () => {
        const out = {};
        const inline = document.createElement('script');
        inline.textContent = 'window.rm501Inline = 1;';
        document.head.append(inline);
        setTimeout('window.rm501StringTimer = 1', 0);
        const handler = document.createElement('button');
        handler.setAttribute('onclick', 'window.rm501Handler = 1');
        document.body.append(handler);
        handler.click();
        handler.remove();
        const styled = document.createElement('div');
        styled.setAttribute('style', 'color: rgb(1, 2, 3)');
        document.body.append(styled);
        const foreign = document.createElement('script');
        foreign.src = `${location.protocol}//localhost:${location.port}/plot.js?foreign`;
        const foreignDone = new Promise((resolve) => { foreign.onerror = () => resolve('blocked'); foreign.onload = () => resolve('loaded'); });
        document.head.append(foreign);
        // eval and new Function from a task of the page (not from the DevTools evaluation itself)
        out.eval = await new Promise((resolve) => {
          setTimeout(() => {
            const tried = {};
            try { tried.eval = String(window.eval('1 + 1')); } catch (error) { tried.eval = error.name; }
            try { tried.fn = String(new Function('return 2')()); } catch (error) { tried.fn = error.name; }
            resolve(tried);
          }, 0);
        });
        out.foreign = await Promise.race([foreignDone, new Promise((r) => setTimeout(() => r('timeout'), 2000))]);
        await new Promise((r) => setTimeout(r, 100));
        out.ran = { inline: window.rm501Inline ?? null, timer: window.rm501StringTimer ?? null, handler: window.rm501Handler ?? null };
        out.styleApplied = getComputedStyle(styled).color === 'rgb(1, 2, 3)';
        styled.remove();
        out.violations = [...new Set(window.rm501CspViolations.map((v) => v.split(' ')[0]))].sort();
        window.rm501CspViolations.length = 0;
        return out;
      });
      // the refusals are logged as console errors by Chromium: expected here, not problems
      await page.waitForTimeout(300);
      page.problems.length = 0;
      check(outcome.ran.inline === null && outcome.ran.timer === null && outcome.ran.handler === null, `no inline script ran: ${JSON.stringify(outcome.ran)}`);
      check(outcome.eval.eval === 'EvalError' && outcome.eval.fn === 'EvalError', `eval and new Function refused: ${JSON.stringify(outcome.eval)}`);
      check(!outcome.styleApplied, 'an inline style attribute is not applied');
      check(outcome.foreign === 'blocked', `a script of another origin is blocked: ${outcome.foreign}`);
      for (const directive of ['script-src-elem', 'script-src', 'script-src-attr', 'style-src-attr']) {
        check(outcome.violations.includes(directive), `a securitypolicyviolation for ${directive}: ${outcome.violations.join(', ')}`);
      }
      measure(`CSP: refused ${outcome.violations.join(', ')}`);
      // The page still works after the refusals.
      await page.evaluate(() => window.teachbox.jog('j1+'));
      await waitIdle(page);
      await assertClean(page);
      await page.closeAll();
    }],
  ];
}

/** Prints each test's run time after it (the budget of this file is ~120 s). */
function timed(tests) {
  return tests.map(([name, body]) => [name, async () => {
    const t0 = Date.now();
    try {
      await body();
    } finally {
      console.log(`    (${name}: ${((Date.now() - t0) / 1000).toFixed(1)} s)`);
    }
  }]);
}

async function main() {
  const browser = await launchChromium();
  console.log(`axe-core ${AXE_VERSION}, tags ${AXE_TAGS.join(', ')}${QUICK ? ' (quick: WebGPU page only)' : ''}`);
  try {
    await runTests(timed(a11yTests(browser)), { timeoutMs: 120_000 });
  } finally {
    await browser.close();
  }
  measure(`axe violations per state: ${figures.map(([label, n]) => `${label} ${n}`).join(', ')}`);
  measure(`a11y.test.mjs ran ${((Date.now() - started) / 1000).toFixed(1)} s`);
}

main().catch((error) => {
  console.error(error);
  console.log('\ntest result: FAILED. 0 passed; 1 failed; 0 ignored; finished in 0s');
  process.exitCode = 1;
});
