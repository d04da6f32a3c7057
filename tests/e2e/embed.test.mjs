// End-to-end tests of the embeddable element <rm501-teachbox> (issue 11 §1, docs/EMBED.md) against
// the served `dist/`: the example pages load without a console error; the attributes do what they
// say (before and after the element is ready); the handle's methods and state() work on the
// element; the four rm501-* events fire with their detail; two elements move independently from
// one wasm module; an element off screen does not render; 20 WebGL2 elements (17 with
// RM501_E2E_QUICK=1) created and removed one after another all get ready and free their contexts
// (no "Too many active WebGL contexts"), and an element removed before it was ready, put back,
// gets ready on a fresh canvas. Each example page passes axe (WCAG 2.1 A/AA).
//
// The tests that build their own elements run on a bare page (`examples/__embed-test.html`,
// served by the test with the example pages' CSP) that loads only the element's module.
//
// Environment: RM501_URL (the site), RM501_OUT (screenshots; default tests/e2e/out). Prints
// `test result: ok. N passed; M failed` (libtest style).

import { readFileSync } from 'node:fs';
import { createRequire } from 'node:module';
import { join } from 'node:path';
import { check, launchChromium, runTests, site } from './smoke.mjs';

const { url, outDir } = site();
const CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self'; img-src 'self' data: blob:; connect-src 'self'; object-src 'none'; base-uri 'self'; form-action 'self'";
const BARE_PAGE = `${url}examples/__embed-test.html`;
const BARE_HTML = `<!doctype html><html lang="en"><head><meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="${CSP}"><title>rm501-teachbox test</title>
<script type="module" src="../rm501-teachbox.js"></script></head><body></body></html>`;
const DOCUMENT_URL = `${url}examples/__pick-place.json`;
const DOCUMENT_TEXT = readFileSync(join(import.meta.dirname, 'fixtures', 'pick-place.json'), 'utf8');
const EVENTS = ['rm501-ready', 'rm501-move-start', 'rm501-move-end', 'rm501-refused'];
// More than Chromium's 16 live WebGL contexts; RM501_E2E_QUICK=1 (CI) runs just past that limit.
const AXE_SOURCE = readFileSync(createRequire(import.meta.url).resolve('axe-core/axe.min.js'), 'utf8');
const AXE_TAGS = ['wcag2a', 'wcag2aa', 'wcag21a', 'wcag21aa'];
const CYCLES = process.env.RM501_E2E_QUICK ? 17 : 20;

const browser = await launchChromium();

/**
 * Opens `target` (a page URL) in a fresh context that records console errors, page errors,
 * every console message, and every rm501-* event that reaches the document (`window.rm501Events`).
 */
async function open(target, { viewport = { width: 1280, height: 800 }, locale = 'en-US' } = {}) {
  const context = await browser.newContext({ viewport, locale });
  await context.route(BARE_PAGE, (route) => route.fulfill({ contentType: 'text/html', body: BARE_HTML }));
  await context.route(DOCUMENT_URL, (route) => route.fulfill({ contentType: 'application/json', body: DOCUMENT_TEXT }));
  await context.addInitScript((types) => {
    window.rm501Events = [];
    for (const type of types) {
      document.addEventListener(type, (event) => {
        window.rm501Events.push({ type, id: event.target.id, t: performance.now(), detail: JSON.parse(JSON.stringify(event.detail)) });
      });
    }
  }, EVENTS);
  const page = await context.newPage();
  page.problems = [];
  page.messages = [];
  page.on('pageerror', (error) => page.problems.push(`pageerror: ${error.message}`));
  page.on('console', (message) => {
    page.messages.push(message.text());
    if (message.type() === 'error') page.problems.push(`console.error: ${message.text()}`);
  });
  page.on('response', (response) => {
    if (response.status() >= 400) page.problems.push(`HTTP ${response.status()}: ${response.url()}`);
  });
  const response = await page.goto(target, { waitUntil: 'load' });
  check(response?.status() === 200, `GET ${target} gave ${response?.status()}`);
  page.closeAll = () => context.close();
  return page;
}

/** Throws when the page logged a problem. */
function assertNoProblems(page) {
  check(page.problems.length === 0, `the page reported problems:\n${page.problems.join('\n')}`);
}

/** Waits until every <rm501-teachbox> matching `selector` is ready. */
function waitReady(page, selector = 'rm501-teachbox', timeout = 60_000) {
  return page.waitForFunction((s) => {
    const all = [...document.querySelectorAll(s)];
    return all.length > 0 && all.every((e) => e.ready);
  }, selector, { timeout, polling: 50 });
}

/**
 * `open(target)` until its elements are ready, opened a second time (once, said in the log) when
 * they are not within 40 s: on a loaded 2-core machine SwiftShader has, rarely, left a page's
 * adapter request unanswered for minutes. What a test checks after that is unchanged.
 */
async function openReady(target, options) {
  const page = await open(target, options);
  try {
    await waitReady(page, 'rm501-teachbox', 40_000);
    return page;
  } catch (error) {
    const said = await page.evaluate(() => [...document.querySelectorAll('rm501-teachbox')]
      .map((e) => `#${e.id}: ${e.shadowRoot?.querySelector('.status')?.textContent ?? '?'}`).join('; ')).catch(() => '?');
    console.log(`    note: ${target} not ready after 40 s (${said}); opened once more`);
    await page.closeAll();
  }
  const again = await open(target, options);
  await waitReady(again);
  return again;
}

/**
 * Adds an element with `attributes` (and `id`) to the bare page and waits for its rm501-ready.
 * Returns the ready event's detail.
 */
function addElement(page, id, attributes) {
  return page.evaluate(({ id, attributes }) => new Promise((resolve, reject) => {
    const element = document.createElement('rm501-teachbox');
    element.id = id;
    for (const [name, value] of Object.entries(attributes)) element.setAttribute(name, value);
    element.addEventListener('rm501-ready', (event) => resolve(event.detail), { once: true });
    setTimeout(() => reject(new Error(`#${id} not ready after 60 s: ${element.shadowRoot.querySelector('.status').textContent}`)), 60_000);
    document.body.append(element);
  }), { id, attributes });
}

/** `state()` of element `#id`. */
function stateOf(page, id) {
  return page.evaluate((id) => document.getElementById(id).state(), id);
}

/** Waits until element `#id` is at rest. */
function waitIdle(page, id) {
  return page.waitForFunction((id) => {
    const s = document.getElementById(id).state();
    return s && !s.moving && !s.waiting && !s.holding;
  }, id, { timeout: 30_000, polling: 30 });
}

/** The recorded rm501-* events of element `#id` (all elements when `id` is null), then cleared. */
async function takeEvents(page, id = null) {
  return page.evaluate((id) => {
    const events = window.rm501Events.filter((e) => id === null || e.id === id);
    window.rm501Events = window.rm501Events.filter((e) => !(id === null || e.id === id));
    return events;
  }, id);
}

/** Which of the element's panels are displayed (laid out with a size). */
function shownPanels(page, id) {
  return page.evaluate((id) => {
    const root = document.getElementById(id).shadowRoot;
    return ['view', 'pendant', 'readouts', 'plot', 'computation']
      .filter((name) => root.querySelector(`.${name}`).getClientRects().length > 0);
  }, id);
}

/**
 * Throws when axe (WCAG 2.1 A/AA; it looks into the elements' shadow roots) finds a violation.
 * The CSP refuses inline scripts, so axe is injected with `page.evaluate(source)`.
 */
async function assertAccessible(page, what) {
  await page.evaluate(AXE_SOURCE);
  const violations = await page.evaluate((tags) => window.axe.run(document, { runOnly: { type: 'tag', values: tags }, resultTypes: ['violations'] })
    .then((r) => r.violations.map((v) => `${v.id}: ${v.help} (${v.nodes.slice(0, 4).map((n) => n.target.join(' ')).join('; ')})`)), AXE_TAGS);
  check(violations.length === 0, `${what}: axe found\n${violations.join('\n')}`);
}

/** Throws unless |a − b| ≤ tolerance element-wise. */
function close(actual, expected, what, tolerance = 1e-6) {
  check(actual.length === expected.length && actual.every((v, i) => Math.abs(v - expected[i]) <= tolerance),
    `${what}: ${JSON.stringify(actual)}, expected ${JSON.stringify(expected)}`);
}

const tests = [
  ['slide_page_plays_its_script_view_only', async () => {
    const page = await open(`${url}examples/slide.html?lang=de`);
    await waitReady(page);
    check(JSON.stringify(await page.evaluate(() => {
      const root = document.querySelector('rm501-teachbox').shadowRoot;
      return ['view', 'pendant', 'readouts', 'plot', 'computation'].filter((n) => root.querySelector(`.${n}`).getClientRects().length > 0);
    })) === '["view"]', 'panels="view" shows more than the view');
    // The script runs through the element's methods and waits for its events: two moves ended.
    await page.waitForFunction(() => window.rm501Events.filter((e) => e.type === 'rm501-move-end').length >= 2, null, { timeout: 30_000 });
    const events = await takeEvents(page);
    check(events[0].type === 'rm501-ready', `first event ${events[0].type}`);
    console.log(`    figure: slide.html (one element, ${events[0].detail.backend}) ready ${events[0].t.toFixed(0)} ms after navigation`);
    const starts = events.filter((e) => e.type === 'rm501-move-start').length;
    check(starts >= 2, `only ${starts} move starts`);
    const label = await page.evaluate(() => document.querySelector('rm501-teachbox').shadowRoot.querySelector('canvas').getAttribute('aria-label'));
    check(/^Roboterarm RM-501, Gelenkbetrieb: J1 /.test(label ?? ''), `canvas aria-label ${label}`);
    await page.screenshot({ path: join(outDir, 'embed-slide.png') });
    await assertAccessible(page, 'slide.html');
    assertNoProblems(page);
    await page.closeAll();
  }],

  ['compare_page_two_elements_start_at_their_attributes_and_jog_independently', async () => {
    const page = await openReady(`${url}examples/compare.html?lang=en`);
    await waitIdle(page, 'literal');
    await waitIdle(page, 'corrected');
    const literal = await stateOf(page, 'literal');
    const corrected = await stateOf(page, 'corrected');
    close(literal.joints_deg, corrected.joints_deg, 'both arms set up alike');
    for (const s of [literal, corrected]) check(s.situation?.name === 'antiparallel' && s.mode === 'xyz', `situation ${JSON.stringify(s.situation)}, mode ${s.mode}`);
    check(literal.correction_policy === 'literal' && corrected.correction_policy === 'corrected',
      `policies ${literal.correction_policy}, ${corrected.correction_policy}`);
    const wasm = await page.evaluate(() => performance.getEntriesByType('resource').filter((e) => e.name.includes('_bg')).map((e) => e.name));
    check(wasm.length === 1, `the page fetched ${wasm.length} wasm modules: ${wasm.join(', ')}`);
    // The page's "armed step" jogs both: the literal Δ flips the wrist, the corrected one does not.
    await takeEvents(page);
    await page.click('#armed');
    await waitIdle(page, 'literal');
    await waitIdle(page, 'corrected');
    const [a, b] = [await stateOf(page, 'literal'), await stateOf(page, 'corrected')];
    check(a.correction && b.correction && a.correction.policy === 'literal' && b.correction.policy === 'corrected', 'the correction policies of the jog');
    check(Math.abs(a.correction.delta_deg - b.correction.delta_deg) > 90, `Δ literal ${a.correction.delta_deg}, corrected ${b.correction.delta_deg}`);
    for (const id of ['literal', 'corrected']) {
      const types = (await takeEvents(page, id)).map((e) => e.type);
      check(types.join() === 'rm501-move-start,rm501-move-end', `#${id} fired ${types.join()}`);
    }
    const delta = await page.evaluate(() => document.getElementById('corrected').shadowRoot.querySelector('[data-readout="delta"]').textContent);
    check(delta === `${b.correction.delta_deg.toFixed(4).replace('-', '\u2212')}°`, `Δ readout ${delta} vs ${b.correction.delta_deg}`);
    // One element alone: the other stays.
    const jogJ1 = (id) => page.evaluate((id) => {
      const e = document.getElementById(id);
      return e.setMode('joint') ?? e.setStep(10) ?? e.jog('j1-');
    }, id);
    check(await jogJ1('literal') === null, 'j1- refused');
    await waitIdle(page, 'literal');
    close((await stateOf(page, 'corrected')).joints_deg, b.joints_deg, 'the other arm after a jog of one');
    close((await stateOf(page, 'literal')).joints_deg, [a.joints_deg[0] - 10, ...a.joints_deg.slice(1)], 'the literal arm after J1 −');
    // Removing one leaves the other working.
    await page.evaluate(() => document.getElementById('literal').remove());
    check(await jogJ1('corrected') === null, 'j1- refused after the removal');
    await waitIdle(page, 'corrected');
    close((await stateOf(page, 'corrected')).joints_deg, [b.joints_deg[0] - 10, ...b.joints_deg.slice(1)], 'the remaining arm after J1 −');
    await assertAccessible(page, 'compare.html');
    assertNoProblems(page);
    await page.closeAll();
  }],

  ['situations_page_has_one_element_per_situation', async () => {
    const page = await open(`${url}examples/situations.html?lang=en`, { viewport: { width: 1280, height: 2400 } });
    await page.waitForFunction(() => document.querySelectorAll('rm501-teachbox').length >= 7, null, { timeout: 60_000 });
    await waitReady(page);
    const readyAt = (await takeEvents(page)).filter((e) => e.type === 'rm501-ready').map((e) => e.t);
    console.log(`    figure: situations.html: the first element ready at ${readyAt[0].toFixed(0)} ms, all ${readyAt.length} at ${Math.max(...readyAt).toFixed(0)} ms after navigation`);
    const names = await page.evaluate(() => [...document.querySelectorAll('rm501-teachbox')].map((e) => e.situations().length));
    check(names.length === names[0] && names.length === 7, `${names.length} elements for ${names[0]} situations`);
    await page.waitForFunction(() => [...document.querySelectorAll('rm501-teachbox')].every((e) => {
      const s = e.state();
      return s.situation && s.situation.name === e.getAttribute('situation') && !s.moving;
    }), null, { timeout: 60_000, polling: 100 });
    await assertAccessible(page, 'situations.html');
    assertNoProblems(page);
    await page.closeAll();
  }],

  ['attributes_apply_before_and_after_ready', async () => {
    const page = await open(BARE_PAGE);
    const ready = await addElement(page, 'a', { joints: '10,50,-70,-40,5', mode: 'xyz', step: '5', lang: 'de', correction: 'literal', panels: 'view' });
    check(ready.lang === 'de' && ready.mode === 'xyz' && ready.step === 5, `ready detail ${JSON.stringify(ready)}`);
    await waitIdle(page, 'a');
    let s = await stateOf(page, 'a');
    close(s.joints_deg, [10, 50, -70, -40, 5], 'joints attribute');
    check(s.mode === 'xyz' && s.step === 5 && s.lang === 'de' && s.correction_policy === 'literal',
      `mode ${s.mode}, step ${s.step}, lang ${s.lang}, correction ${s.correction_policy}`);
    check(JSON.stringify(await shownPanels(page, 'a')) === '["view"]', 'panels="view"');
    // Changes after load.
    await page.evaluate(() => {
      const e = document.getElementById('a');
      e.setAttribute('mode', 'joint');
      e.setAttribute('step', '2');
      e.setAttribute('lang', 'en');
      e.setAttribute('correction', 'corrected');
      e.setAttribute('joints', '-20,40,-50,-30,0');
      e.setAttribute('panels', 'view,pendant,readouts,plot,computation');
    });
    await waitIdle(page, 'a');
    s = await stateOf(page, 'a');
    close(s.joints_deg, [-20, 40, -50, -30, 0], 'joints after a change');
    check(s.mode === 'joint' && s.step === 2 && s.lang === 'en' && s.correction_policy === 'corrected',
      `after changes: mode ${s.mode}, step ${s.step}, lang ${s.lang}, correction ${s.correction_policy}`);
    check((await shownPanels(page, 'a')).length === 5, `panels shown ${await shownPanels(page, 'a')}`);
    await page.waitForFunction(() => document.getElementById('a').shadowRoot.querySelectorAll('[data-jog]').length === 10, null, { timeout: 5000 });
    const names = await page.evaluate(() => [...document.getElementById('a').shadowRoot.querySelectorAll('.pendant button')].map((b) => {
      const r = b.getBoundingClientRect();
      return { name: b.getAttribute('aria-label') ?? b.textContent, w: r.width, h: r.height };
    }));
    check(names.some((b) => b.name === 'J1 plus') && names.some((b) => b.name === 'Emergency stop'), `accessible names ${JSON.stringify(names.map((b) => b.name))}`);
    const small = names.filter((b) => b.w < 44 || b.h < 44);
    check(small.length === 0, `buttons under 44×44 px: ${JSON.stringify(small)}`);
    await assertAccessible(page, 'every panel');
    // situation and document.
    await page.evaluate(() => document.getElementById('a').setAttribute('situation', 'worked-example'));
    await waitIdle(page, 'a');
    s = await stateOf(page, 'a');
    check(s.situation?.name === 'worked-example' && s.mode === 'xyz', `situation ${JSON.stringify(s.situation)}`);
    await page.evaluate((href) => document.getElementById('a').setAttribute('document', href), DOCUMENT_URL);
    await page.waitForFunction(() => document.getElementById('a').state().program.lines.length > 0, null, { timeout: 10_000 });
    s = await stateOf(page, 'a');
    const expected = JSON.parse(DOCUMENT_TEXT);
    check(s.positions.length === expected.positions.length && s.program.lines[0].text === expected.program[0], `document: ${s.positions.length} positions, first line ${s.program.lines[0]?.text}`);
    check(s.tool_mm === expected.tool_mm, `tool ${s.tool_mm}`);
    // Bad values: shown and fired, never thrown; the arm stays.
    await takeEvents(page);
    const before = s.joints_deg;
    await page.evaluate(() => {
      const e = document.getElementById('a');
      e.setAttribute('joints', '1,2,3');
      e.setAttribute('mode', 'sideways');
      e.setAttribute('situation', 'nowhere');
      e.setAttribute('document', 'no-such-document.json');
    });
    await page.waitForFunction(() => window.rm501Events.filter((e) => e.type === 'rm501-refused').length >= 4, null, { timeout: 10_000 });
    const refused = (await takeEvents(page, 'a')).filter((e) => e.type === 'rm501-refused');
    check(refused.map((e) => e.detail.intent).join() === 'joints,mode,situation,document', `refused intents ${refused.map((e) => e.detail.intent)}`);
    check(refused.every((e) => typeof e.detail.error === 'string' && e.detail.error.length > 10), 'a refusal without its sentence');
    const status = await page.evaluate(() => document.getElementById('a').shadowRoot.querySelector('.status').textContent);
    check(status.includes('no-such-document.json'), `status shows ${status}`);
    close((await stateOf(page, 'a')).joints_deg, before, 'joints after bad attributes');
    // The view's text alternative names the pose and the mode.
    const label = await page.evaluate(() => document.getElementById('a').shadowRoot.querySelector('canvas[role="img"]').getAttribute('aria-label'));
    check(/^RM-501 robot arm, XYZ mode: J1 /.test(label ?? ''), `aria-label ${label}`);
    // The missing document's 404 is expected (the browser logs it as a failed resource).
    page.problems = page.problems.filter((p) => !p.includes('no-such-document.json') && !p.includes('status of 404'));
    assertNoProblems(page);
    await page.closeAll();
  }],

  ['methods_and_events', async () => {
    const page = await open(BARE_PAGE);
    // Before ready: a refusal string, no throw; state() is null.
    const early = await page.evaluate(() => {
      const e = document.createElement('rm501-teachbox');
      e.id = 'm';
      document.body.append(e);
      return { jog: e.jog('j1+'), home: e.home(), state: e.state(), ready: e.ready };
    });
    check(typeof early.jog === 'string' && typeof early.home === 'string' && early.state === null && !early.ready, `before ready: ${JSON.stringify(early)}`);
    await waitReady(page, '#m');
    await waitIdle(page, 'm');
    await takeEvents(page);
    check(await page.evaluate(() => document.getElementById('m').setMode('joint') ?? document.getElementById('m').setStep(10)) === null, 'setMode/setStep refused');
    const from = (await stateOf(page, 'm')).joints_deg;
    check(await page.evaluate(() => document.getElementById('m').jog('j1+')) === null, 'j1+ refused');
    await page.waitForFunction(() => window.rm501Events.some((e) => e.type === 'rm501-move-end'), null, { timeout: 20_000 });
    const events = await takeEvents(page, 'm');
    check(events.map((e) => e.type).join() === 'rm501-move-start,rm501-move-end', `events ${events.map((e) => e.type)}`);
    close(events[0].detail.joints_deg, from, 'move-start detail');
    close(events[1].detail.joints_deg, [from[0] + 10, ...from.slice(1)], 'move-end detail');
    check(events[1].detail.mode === 'joint', 'move-end detail mode');
    // A jog into a limit: refused, returned and fired.
    const limits = (await stateOf(page, 'm')).limits_deg;
    check(await page.evaluate((j) => document.getElementById('m').placeAt(j), [limits[0][1], ...from.slice(1)]) === null, 'placeAt refused');
    await waitIdle(page, 'm');
    await takeEvents(page);
    const refusal = await page.evaluate(() => document.getElementById('m').jog('j1+'));
    check(typeof refusal === 'string' && refusal.length > 0, `jog past the limit gave ${refusal}`);
    const fired = (await takeEvents(page, 'm')).filter((e) => e.type === 'rm501-refused');
    check(fired.length === 1 && fired[0].detail.error === refusal && fired[0].detail.intent === 'jog', `refused events ${JSON.stringify(fired)}`);
    check((await page.evaluate(() => document.getElementById('m').shadowRoot.querySelector('.status').textContent)) === refusal, 'the refusal is not shown');
    // Queries and the remaining methods forward.
    const q = await page.evaluate(() => {
      const e = document.getElementById('m');
      return { situations: e.situations().length, config: e.config().joint_count, backend: e.backend, doc: JSON.parse(e.documentJson()).format,
        store: e.store('here'), home: e.home(), view: e.setView('top'), stats: e.frameStats().frames };
    });
    check(q.situations === 7 && q.config === 5 && ['webgpu', 'webgl2'].includes(q.backend) && q.doc === 'rm501-teachbox-document', `queries ${JSON.stringify(q)}`);
    check(q.store === null && q.home === null && q.view === null && q.stats > 0, `methods ${JSON.stringify(q)}`);
    await waitIdle(page, 'm');
    close((await stateOf(page, 'm')).joints_deg, (await page.evaluate(() => document.getElementById('m').config().home_deg)), 'home()');
    // The pendant: a click on a jog key jogs one step; the keyboard too.
    await page.evaluate(() => document.getElementById('m').setAttribute('panels', 'view,pendant'));
    await page.waitForFunction(() => document.getElementById('m').shadowRoot.querySelector('[data-jog="j2-"]'), null, { timeout: 5000 });
    const j2 = (await stateOf(page, 'm')).joints_deg[1];
    await page.locator('#m').locator('[data-jog="j2-"]').click();
    await page.waitForFunction(() => document.getElementById('m').state().moving, null, { timeout: 5000, polling: 10 }).catch(() => {});
    await waitIdle(page, 'm');
    check(Math.abs((await stateOf(page, 'm')).joints_deg[1] - (j2 - 10)) < 1e-6, 'a click on J2 − did not jog 10°');
    await page.locator('#m').locator('[data-jog="j2+"]').focus();
    await page.keyboard.press('Enter');
    await waitIdle(page, 'm');
    check(Math.abs((await stateOf(page, 'm')).joints_deg[1] - j2) < 1e-6, 'Enter on J2 + did not jog back');
    // Press and hold: the arm moves while the key is held (holdStart), then brakes (holdStop).
    const j1 = (await stateOf(page, 'm')).joints_deg[0];
    await page.locator('#m').locator('[data-jog="j1-"]').hover();
    await page.mouse.down();
    await page.waitForFunction(() => document.getElementById('m').state().holding, null, { timeout: 5000, polling: 20 });
    await page.waitForTimeout(600);
    await page.mouse.up();
    const released = await stateOf(page, 'm');
    check(!released.holding, 'still holding after the release');
    await waitIdle(page, 'm');
    const held = (await stateOf(page, 'm')).joints_deg[0];
    check(held < j1 - 0.5 && Math.abs(held - (j1 - 10)) > 1e-6, `a hold moved J1 from ${j1} to ${held}`);
    assertNoProblems(page);
    await page.closeAll();
  }],

  ['off_screen_does_not_render', async () => {
    const page = await open(BARE_PAGE, { viewport: { width: 900, height: 700 } });
    await addElement(page, 'o', { panels: 'view' });
    await page.evaluate(() => {
      const spacer = document.createElement('div');
      spacer.style.height = '4000px';
      document.body.append(spacer);
    });
    const frames = () => page.evaluate(() => document.getElementById('o').frameCount);
    /** Waits until the element's loop has run `n` more frames (throws after 10 s). */
    const moreFrames = (n, what) => frames().then((from) => page.waitForFunction(({ from, n }) => document.getElementById('o').frameCount >= from + n, { from, n }, { timeout: 10_000, polling: 20 })
      .catch(() => { throw new Error(what); }));
    await moreFrames(5, 'the element on screen does not render');
    await page.evaluate(() => window.scrollTo(0, 4000));
    await page.waitForFunction(() => !document.getElementById('o').loopRunning, null, { timeout: 5000 });
    const away = await frames();
    await page.waitForTimeout(1000);
    const still = await frames();
    check(still === away, `off screen it rendered ${still - away} frames`);
    await page.evaluate(() => window.scrollTo(0, 0));
    await moreFrames(5, 'it did not render again on return');
    // A hidden tab stops it too (headless Chromium never hides the page: the state is faked).
    const setHidden = (hidden) => page.evaluate((hidden) => {
      Object.defineProperty(document, 'hidden', { value: hidden, configurable: true });
      document.dispatchEvent(new Event('visibilitychange'));
    }, hidden);
    await setHidden(true);
    const hidden = await frames();
    await page.waitForTimeout(800);
    check(await frames() === hidden, 'a hidden tab went on rendering');
    await setHidden(false);
    await moreFrames(5, 'it did not render again when the tab showed');
    assertNoProblems(page);
    await page.closeAll();
  }],

  ['twenty_webgl2_elements_created_and_removed_free_their_contexts', async () => {
    const page = await open(BARE_PAGE, { viewport: { width: 800, height: 600 } });
    for (let i = 0; i < CYCLES; i += 1) {
      await addElement(page, `c${i}`, { backend: 'webgl2', panels: 'view' });
      const result = await page.evaluate(async (id) => {
        const e = document.getElementById(id);
        await new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve)));
        const frames = e.frameCount;
        const backend = e.backend;
        const canvas = e.shadowRoot.querySelector('canvas');
        e.remove();
        await new Promise((resolve) => setTimeout(resolve, 0));
        const gl = canvas.getContext('webgl2');
        return { frames, backend, lost: gl?.isContextLost() ?? null, ready: e.ready, fresh: e.shadowRoot.querySelector('canvas') !== canvas };
      }, `c${i}`);
      check(result.backend === 'webgl2' && result.frames > 0, `cycle ${i}: ${JSON.stringify(result)}`);
      check(result.lost === true && !result.ready && result.fresh, `cycle ${i}: the context was not released: ${JSON.stringify(result)}`);
    }
    // Removed before it was ready and put back: it gets ready on a fresh canvas.
    const back = await page.evaluate(() => new Promise((resolve, reject) => {
      const e = document.createElement('rm501-teachbox');
      e.setAttribute('backend', 'webgl2');
      document.body.append(e);
      e.remove();
      e.addEventListener('rm501-ready', () => resolve({ ready: e.ready, jog: e.jog('j1-') }), { once: true });
      setTimeout(() => {
        document.body.append(e);
        setTimeout(() => reject(new Error(`not ready again: ${e.shadowRoot.querySelector('.status').textContent}`)), 30_000);
      }, 1500);
    }));
    check(back.ready && back.jog === null, `put back: ${JSON.stringify(back)}`);
    // A move within the DOM keeps the handle.
    await addElement(page, 'kept', { backend: 'webgl2', panels: 'view' });
    const kept = await page.evaluate(async () => {
      const e = document.getElementById('kept');
      const holder = document.createElement('div');
      document.body.append(holder);
      holder.append(e);
      await new Promise((resolve) => setTimeout(resolve, 50));
      return { ready: e.ready, jog: e.jog('j1+') };
    });
    check(kept.ready && kept.jog === null, `moved within the DOM: ${JSON.stringify(kept)}`);
    const warnings = page.messages.filter((m) => /too many active webgl contexts/i.test(m));
    check(warnings.length === 0, `warnings: ${warnings.join('\n')}`);
    assertNoProblems(page);
    await page.closeAll();
  }],

  ['webgpu_elements_release_their_device', async () => {
    const page = await open(BARE_PAGE, { viewport: { width: 800, height: 600 } });
    for (let i = 0; i < 3; i += 1) {
      await addElement(page, `g${i}`, { backend: 'webgpu', panels: 'view' });
      const result = await page.evaluate(async (id) => {
        const e = document.getElementById(id);
        const canvas = e.shadowRoot.querySelector('canvas');
        const device = canvas.getContext('webgpu')?.getConfiguration?.()?.device ?? null;
        const backend = e.backend;
        e.remove();
        await new Promise((resolve) => setTimeout(resolve, 0));
        const lost = device ? await Promise.race([device.lost.then((info) => info.reason), new Promise((resolve) => setTimeout(() => resolve('not lost'), 3000))]) : 'no device';
        return { backend, lost };
      }, `g${i}`);
      check(result.backend === 'webgpu' && result.lost === 'destroyed', `cycle ${i}: ${JSON.stringify(result)}`);
    }
    assertNoProblems(page);
    await page.closeAll();
  }],
];

await runTests(tests);
await browser.close();
