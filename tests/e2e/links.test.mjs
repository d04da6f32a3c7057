// Deep links and embedding in the browser (issue 11 §2): a fragment opens exactly its state; a
// malformed or out-of-range part leaves the page at home and is named; the fragment wins over
// the query; `link()` and the copy button give a URL that opens the same state (document
// included) in a fresh page; a changed fragment is followed; `?embed=1` shows the view alone; a
// cross-origin page drives the app in an iframe through postMessage, and only an origin the app
// lists in `?parent=` is obeyed.
//
// Run: RM501_URL=http://127.0.0.1:8799/ node tests/e2e/links.test.mjs (dist/ served there).

import { mkdirSync } from 'node:fs';
import { createServer } from 'node:http';
import { join } from 'node:path';
import { check, launchChromium, runTests } from './smoke.mjs';
import { assertClose, assertNoProblems, openPage, state, waitIdle } from './lib/harness.mjs';

const url = process.env.RM501_URL ?? 'http://127.0.0.1:8080/';
const outDir = process.env.RM501_OUT ?? join(import.meta.dirname, 'out');
mkdirSync(outDir, { recursive: true });
const HOME_DEG = [0, 60, -60, -60, 0];

const browser = await launchChromium();
try {
  await runTests([
    ['a_fragment_opens_exactly_its_state', async () => {
      const page = await openPage(browser, `${url}#joints=10,70,-80,-30,45&mode=xyz&step=5&lang=en&view=top&correction=literal`);
      const s = await state(page);
      assertClose(s.joints_deg, [10, 70, -80, -30, 45], 'joints from the link');
      check(!s.moving, 'placed, not moving');
      check(s.mode === 'xyz' && s.step === 5 && s.lang === 'en' && s.correction_policy === 'literal', `mode ${s.mode}, step ${s.step}, lang ${s.lang}, ${s.correction_policy}`);
      check(await page.evaluate(() => document.documentElement.lang) === 'en', 'the page speaks English');
      check(await page.evaluate(() => document.querySelector('#scene')?.getAttribute('data-view-shown')) === 'top', 'top view');
      check(await page.locator('#link-note').isHidden(), 'no note for a good link');
      assertNoProblems(page);
      await page.close();
    }],

    ['a_bad_fragment_opens_at_home_and_names_what_it_ignored', async () => {
      const page = await openPage(browser, `${url}#joints=0,200,0,0,0&mode=fly&colour=red&step=2&lang=en`);
      const s = await state(page);
      assertClose(s.joints_deg, HOME_DEG, 'at home');
      check(s.step === 2, 'the good part is used');
      check(s.error === null, `no core error left over: ${s.error}`);
      const note = await page.locator('#link-note').innerText();
      check(note.includes('joints=0,200,0,0,0') && note.includes('J2'), `the out-of-range joint is named: ${note}`);
      check(note.includes('mode=fly') && note.includes('not a valid value'), `the bad mode: ${note}`);
      check(note.includes('colour=red') && note.includes('unknown'), `the unknown part: ${note}`);
      const situated = await openPage(browser, `${url}#situation=nowhere&joints=5,60,-60,-60,0&lang=de`);
      const text = await situated.locator('#link-note').innerText();
      check(text.includes('situation=nowhere') && text.includes('worked-example'), `an unknown situation is named by the core, with the choices: ${text}`);
      assertClose((await state(situated)).joints_deg, [5, 60, -60, -60, 0], 'the joints apply when the situation was refused');
      assertNoProblems(page);
      await situated.close();
      await page.close();
    }],

    ['the_fragment_wins_over_the_query', async () => {
      const page = await openPage(browser, `${url}?lang=de&backend=webgpu#lang=en&backend=webgl2`);
      const s = await state(page);
      check(s.lang === 'en', `fragment language: ${s.lang}`);
      check(s.backend === 'webgl2', `fragment backend: ${s.backend}`);
      await page.close();
    }],

    ['link_opens_the_same_state_with_the_document_in_a_fresh_page', async () => {
      const page = await openPage(browser, `${url}?lang=en`);
      const api = (name, ...args) => page.evaluate(([n, a]) => window.teachbox[n](...a), [name, args]);
      check(await api('definePositionAt', 3, [20, 60, -60, -60, 10], 'Greifen ✓') === null, 'position 3');
      check(await api('setProgram', ['10 MO 3', '20 NT', '30 ED']) === null, 'program');
      check(await api('moveToJoints', [-15, 65, -70, -40, 30]) === null, 'move');
      await waitIdle(page);
      check(await api('setMode', 'xyz') === null && await api('setStep', 2.5) === null, 'mode, step');
      await page.click('[data-view="side"]');
      const before = await state(page);
      const link = await api('link');
      check(typeof link === 'string' && link.startsWith(url) && link.includes('#joints=') && link.includes('doc=1.'), `a whole URL: ${String(link).slice(0, 120)}`);
      // A fresh browser context: no stored document, the link alone carries it.
      const context = await browser.newContext({ viewport: { width: 1366, height: 768 } });
      const fresh = await context.newPage();
      await fresh.goto(link, { waitUntil: 'load' });
      await fresh.waitForFunction(() => window.teachbox && typeof window.rm501FirstFrameMs === 'number', null, { timeout: 60_000 });
      const after = await fresh.evaluate(() => window.teachbox.state());
      assertClose(after.joints_deg, before.joints_deg, 'joints through the link', 1e-9);
      check(after.mode === 'xyz' && after.step === 2.5 && after.lang === 'en', `mode ${after.mode}, step ${after.step}`);
      check(JSON.stringify(after.positions) === JSON.stringify(before.positions), `positions: ${JSON.stringify(after.positions)}`);
      check(JSON.stringify(after.program.lines) === JSON.stringify(before.program.lines), 'program lines');
      check(await fresh.evaluate(() => document.querySelector('#scene')?.getAttribute('data-view-shown')) === 'side', 'side view');
      const note = await fresh.locator('#link-note').innerText();
      check(note.includes('Undo'), `the document from the link is said, with Undo: ${note}`);
      // The copy button writes the same link (to the clipboard, or into the field to copy).
      await context.grantPermissions(['clipboard-read', 'clipboard-write'], { origin: new URL(url).origin });
      await fresh.click('#copy-link');
      await fresh.waitForFunction(() => !document.querySelector('#link-note')?.hidden && /copied|Copying/.test(document.querySelector('#link-note')?.textContent ?? ''));
      const copied = await fresh.evaluate(async () => {
        const field = /** @type {HTMLInputElement} */ (document.querySelector('#link-field'));
        return field.hidden ? navigator.clipboard.readText() : field.value;
      });
      check(copied === await fresh.evaluate(() => window.teachbox.link()), `copied the link: ${copied.slice(0, 80)}`);
      await context.close();
      await page.close();
    }],

    ['a_changed_fragment_is_followed', async () => {
      const page = await openPage(browser, `${url}?lang=en`);
      await page.evaluate(() => { location.hash = '#joints=30,50,-40,-70,0&mode=joint'; });
      await page.waitForFunction(() => Math.abs(window.teachbox.state().joints_deg[0] - 30) < 1e-9, null, { timeout: 10_000 });
      const s = await state(page);
      assertClose(s.joints_deg, [30, 50, -40, -70, 0], 'followed the new fragment');
      check(s.mode === 'joint', 'mode');
      assertNoProblems(page);
      await page.close();
    }],

    ['embed_shows_the_view_alone', async () => {
      const page = await openPage(browser, `${url}?embed=1#lang=en&view=front`, { viewport: { width: 800, height: 450 } });
      const layout = await page.evaluate(() => {
        const box = document.querySelector('#scene')?.getBoundingClientRect();
        const visible = (selector) => {
          const element = document.querySelector(selector);
          return element !== null && element.getClientRects().length > 0;
        };
        return { box: box && [box.width, box.height], pendant: visible('#pendant'), topbar: visible('.topbar'), scroll: document.documentElement.scrollHeight };
      });
      check(!layout.pendant && !layout.topbar, `no page chrome: ${JSON.stringify(layout)}`);
      check(layout.box && layout.box[0] >= 790 && layout.box[1] >= 440, `the view fills the frame: ${JSON.stringify(layout.box)}`);
      check(layout.scroll <= 452, `nothing below the view: ${layout.scroll}`);
      await page.screenshot({ path: join(outDir, 'embed-800x450.png'), timeout: 120_000 });
      await page.close();
    }],

    ['a_cross_origin_page_drives_the_app_through_post_message', async () => {
      // The course page: another port is another origin (both on the loopback, so Chromium's
      // local-network checks let the frames load).
      const app = new URL(url);
      let body = '';
      const course = createServer((request, response) => {
        response.writeHead(200, { 'content-type': 'text/html; charset=utf-8' });
        response.end(body);
      });
      await new Promise((resolve) => course.listen(0, '127.0.0.1', resolve));
      const parentOrigin = `http://127.0.0.1:${course.address().port}`;
      const page = await browser.newPage();
      const frameUrl = `${url}?embed=1&lang=en&parent=${encodeURIComponent(parentOrigin)}`;
      const strangerUrl = `${url}?embed=1&lang=en`;
      body = `<!doctype html><title>course</title><iframe id="allowed" src="${frameUrl}" width="480" height="320"></iframe>`
        + `<iframe id="stranger" src="${strangerUrl}" width="480" height="320"></iframe>`;
      await page.goto(`${parentOrigin}/course.html`, { waitUntil: 'load' });
      for (const frame of page.frames().filter((f) => f !== page.mainFrame())) {
        await frame.waitForFunction(() => window.teachbox && typeof window.rm501FirstFrameMs === 'number', null, { timeout: 60_000 });
      }
      /** Posts one call to the iframe `id` and waits for its answer. */
      const call = (id, method, args) => page.evaluate(([frameId, m, a]) => new Promise((resolve) => {
        const target = /** @type {HTMLIFrameElement} */ (document.getElementById(frameId)).contentWindow;
        const callId = Math.random();
        const listener = (event) => {
          if (event.data?.rm501 === 'answer' && event.data.id === callId) {
            window.removeEventListener('message', listener);
            resolve({ origin: event.origin, ...event.data });
          }
        };
        window.addEventListener('message', listener);
        target.postMessage({ rm501: 'call', id: callId, method: m, args: a }, '*');
      }), [id, method, args]);
      const placed = await call('allowed', 'placeAt', [[25, 60, -60, -60, 0]]);
      check(placed.result === null && placed.origin === app.origin, `placeAt through postMessage: ${JSON.stringify(placed)}`);
      const refused = await call('allowed', 'placeAt', [[0, 0, 0, 0, 500]]);
      check(typeof refused.result === 'string' && refused.result.includes('J5'), `a refusal comes back as the answer: ${JSON.stringify(refused)}`);
      const answered = await call('allowed', 'state', []);
      assertClose(answered.result.joints_deg, [25, 60, -60, -60, 0], 'state() through postMessage');
      const unknown = await call('allowed', 'loseDeviceForTest', []);
      check(typeof unknown.error === 'string' && unknown.error.includes('unknown method'), `only the intent methods: ${JSON.stringify(unknown)}`);
      const stranger = await call('stranger', 'placeAt', [[25, 60, -60, -60, 0]]);
      check(typeof stranger.error === 'string' && stranger.error.includes(parentOrigin), `an unlisted origin is refused: ${JSON.stringify(stranger)}`);
      const strangerFrame = page.frames().find((f) => f.url() === strangerUrl);
      assertClose((await strangerFrame.evaluate(() => window.teachbox.state())).joints_deg, HOME_DEG, 'the refused call changed nothing');
      await page.close();
      course.close();
    }],
  ], { timeoutMs: 180_000 });
} finally {
  await browser.close();
}
