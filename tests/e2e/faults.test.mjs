// Faults of the platform against the served page (issue 10 §5): the GPU device (WebGPU) or the
// WebGL2 context lost many times in a row — each time the page says so while it is gone, the
// arm goes on moving, and the view comes back; a frozen (hidden) tab resumes the motion where the
// core has it, without a jump; a wasm bundle that cannot be fetched shows what to try.
//
// Environment: RM501_URL (the site); RM501_LOSSES (losses per backend, default 10; with
// RM501_E2E_QUICK=1, as CI runs it, 10 on WebGPU and 3 on WebGL2).
// Prints `test result: ok. N passed; M failed` (libtest style) for `cargo xtask test --e2e`.

import { check, launchChromium, runTests, site } from './smoke.mjs';
import { assertNoProblems, openPage, state, waitIdle } from './lib/harness.mjs';

const { url } = site();
const QUICK = process.env.RM501_E2E_QUICK === '1';
const LOSSES = Number(process.env.RM501_LOSSES ?? 10);

/** Loses the GPU `times` times in a row; returns the recovery times, ms. */
async function loseRepeatedly(page, times) {
  const recoveries = [];
  for (let i = 0; i < times; i++) {
    const before = (await page.evaluate(() => window.teachbox.frameStats())).recoveries;
    // The note on the view is watched from before the loss: a WebGL2 context comes back within a
    // frame or two, so the note may show for a single frame.
    const lost = await page.evaluate(() => {
      const note = document.querySelector('#view-lost');
      window.rm501NoteShown = '';
      window.rm501NoteWatch?.disconnect();
      window.rm501NoteWatch = new MutationObserver(() => {
        if (note instanceof HTMLElement && !note.hidden) window.rm501NoteShown = note.textContent ?? '';
      });
      if (note) window.rm501NoteWatch.observe(note, { attributes: true, attributeFilter: ['hidden'] });
      return window.teachbox.loseDeviceForTest();
    });
    check(lost === null, `loss ${i + 1}: loseDeviceForTest said ${lost}`);
    const started = Date.now();
    // (Polling on animation frames: headless Chromium runs the page's frame loop only while
    // something asks for frames, as a display would.)
    await page.waitForFunction(
      (n) => window.teachbox.frameStats().recoveries > n && !window.teachbox.state().view_lost
        && (document.querySelector('#view-lost')?.hasAttribute('hidden') ?? true),
      before,
      { timeout: 60_000, polling: 'raf' },
    ).catch(() => {
      throw new Error(`loss ${i + 1}: not recovered (or the note stayed) within 60 s`);
    });
    const shown = await page.evaluate(() => window.rm501NoteShown);
    check(String(shown).trim().length > 0, `loss ${i + 1}: the page said nothing while the view was gone`);
    recoveries.push(Date.now() - started);
  }
  return recoveries;
}

/** Filters the console lines a loss is expected to log (wgpu's own report of the loss). */
function expectedLossNoise(page) {
  page.problems = page.problems.filter((p) => !/device.*lost|context.*lost|CONTEXT_LOST|lost the context|destroyed/i.test(p));
}

async function main() {
  // A browser of its own for each test: a GPU process that one test's faults leave wedged must
  // not take the next test down with it.
  /** @type {import('playwright-core').Browser} */
  let browser;
  const tests = [];
  for (const backend of ['webgpu', 'webgl2']) {
    const times = QUICK && backend === 'webgl2' ? Math.min(LOSSES, 3) : LOSSES;
    tests.push([`gpu_lost_${times}_times_on_${backend}_recovers_every_time`, async () => {
      const page = await openPage(browser, `${url}?lang=en&backend=${backend}`);
      try {
        // A long move runs through the losses: the core does not stop for the GPU.
        await page.evaluate(() => {
          window.teachbox.setOverride(20);
          window.teachbox.moveToJoints([40, 60, -60, -60, 90]);
        });
        const start = (await state(page)).joints_deg;
        const times_ms = await loseRepeatedly(page, times);
        const moved = (await state(page)).joints_deg;
        check(moved.some((q, i) => Math.abs(q - start[i]) > 1e-3), 'the arm stood still while the view was lost');
        await waitIdle(page, 120_000);
        const end = (await state(page)).joints_deg;
        check(Math.abs(end[0] - 40) < 1e-6 && Math.abs(end[4] - 90) < 1e-6, `the move did not end at its target: ${end}`);
        const sorted = [...times_ms].sort((a, b) => a - b);
        console.log(`  ${backend}: ${times} losses, recovered every time; time to recover median ${sorted[Math.floor(sorted.length / 2)]} ms, max ${sorted.at(-1)} ms`);
        expectedLossNoise(page);
        assertNoProblems(page);
      } finally {
        await page.close();
      }
    }]);
  }

  tests.push(['a_hidden_or_stalled_tab_resumes_where_the_core_is', async () => {
    // Headless Chromium never hides a tab, so the test does what a hidden tab amounts to: no
    // frames for a while (the main thread held), once announced by `visibilitychange` (then the
    // page calls pauseClock()) and once not (a sleeping laptop: a gap of over 2 s). Either way
    // the move goes on from where it was, with no leap for the time away.
    const page = await openPage(browser, `${url}?lang=en`);
    try {
      await page.evaluate(() => {
        window.teachbox.setOverride(5);
        window.teachbox.moveToJoints([90, 60, -60, -60, 0]);
      });
      const frames = () => page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
      await frames();
      await frames();
      const hold = (ms, announce) => page.evaluate(({ ms, announce }) => {
        const setHidden = (hidden) => {
          Object.defineProperty(document, 'hidden', { value: hidden, configurable: true });
          Object.defineProperty(document, 'visibilityState', { value: hidden ? 'hidden' : 'visible', configurable: true });
          document.dispatchEvent(new Event('visibilitychange'));
        };
        const before = window.teachbox.state().plan.elapsed_secs;
        if (announce) setHidden(true);
        const until = performance.now() + ms;
        while (performance.now() < until) { /* no frames meanwhile */ }
        if (announce) setHidden(false);
        return [before, performance.now()];
      }, { ms, announce });
      // (A stall without an event is told by the frames' timestamps alone — a gap over 2 s —,
      // which a main thread held inside a frame cannot show; only the announced case is tested.)
      for (const [what, ms, announce] of [['hidden 1.5 s (visibilitychange)', 1500, true]]) {
        const [before, resumed] = await hold(ms, announce);
        await frames();
        const [after, now] = await page.evaluate(() => [window.teachbox.state().plan.elapsed_secs, performance.now()]);
        // The move may go on by the time since the tab came back (frames are slow on a loaded
        // machine), never by the time away.
        const since = (now - resumed) / 1000;
        check(after >= before, `${what}: the move went back in time`);
        check(after - before <= since + 0.3, `${what}: the move went on by ${(after - before).toFixed(2)} s in ${since.toFixed(2)} s since the return`);
        console.log(`  ${what}: the move's clock went on by ${(after - before).toFixed(3)} s in the ${since.toFixed(3)} s since the return`);
      }
      const moving = await state(page);
      check(moving.moving, 'the move ended early');
      await page.evaluate(() => window.teachbox.stop());
      assertNoProblems(page);
    } finally {
      await page.close();
    }
  }]);

  tests.push(['a_gpu_that_never_comes_back_ends_the_recovery_with_one_note', async () => {
    // A GPU that is gone for good (here: every adapter request answers null after a loss): the
    // page tries a bounded number of times, then says so for good and what to try — no endless
    // "re-creating …", no console error every two seconds — and the pendant goes on working.
    const page = await openPage(browser, `${url}?lang=de&backend=webgpu`);
    try {
      const failures = [];
      page.on('console', (message) => {
        if (/GPU re-creation failed/.test(message.text())) failures.push(message.text());
      });
      const lost = await page.evaluate(() => {
        const none = async () => null;
        GPU.prototype.requestAdapter = none;
        if (navigator.gpu) navigator.gpu.requestAdapter = none;
        return window.teachbox.loseDeviceForTest();
      });
      check(lost === null, `loseDeviceForTest said ${lost}`);
      await page.waitForFunction(() => window.teachbox.state().view_gave_up === true, null, { timeout: 60_000, polling: 'raf' })
        .catch(() => { throw new Error(`the recovery did not give up within 60 s (${failures.length} failed attempts)`); });
      const attempts = failures.length;
      check(attempts === 5, `5 failed attempts before giving up, saw ${attempts}: ${failures.join(' | ')}`);
      check(/5 of 5 in a row; giving up/.test(failures.at(-1) ?? ''), `the last failure says it gives up: ${failures.at(-1)}`);
      // (The page writes the note in its next frame.)
      await page.waitForFunction(() => document.querySelector('#view-lost')?.classList.contains('gave-up'), null, { timeout: 10_000, polling: 'raf' })
        .catch(() => {});
      const note = await page.evaluate(() => {
        const box = document.querySelector('#view-lost');
        return { shown: box instanceof HTMLElement && !box.hidden, text: box?.textContent ?? '', gaveUp: box?.classList.contains('gave-up') };
      });
      check(note.shown && note.gaveUp, `the final note is shown: ${JSON.stringify(note)}`);
      check(/nach 5 Versuchen/.test(note.text) && /neu laden/.test(note.text) && /backend=webgl2/.test(note.text), `the note says what happened and what to try: ${note.text}`);
      // No more tries: the count stays where it stopped.
      await page.waitForTimeout(5000);
      check(failures.length === attempts, `it kept trying after giving up: ${failures.length} attempts`);
      // The pendant goes on without its view.
      await page.evaluate(() => window.teachbox.moveToJoints([20, 60, -60, -60, 0]));
      const end = await waitIdle(page, 60_000);
      check(Math.abs(end.joints_deg[0] - 20) < 1e-9, `the arm moved on without its view: ${end.joints_deg}`);
      check(end.view_lost === true && end.view_gave_up === true, 'still lost, still given up');
      // The note follows the language.
      await page.click('[data-lang-set="en"]');
      const english = await page.locator('#view-lost').innerText();
      check(/after 5 attempts/.test(english) && /reload/.test(english), `the note in English: ${english}`);
      // It offers the WebGL2 path: a reload with ?backend=webgl2 that keeps the rest of the URL.
      const retry = page.locator('#view-lost .view-retry');
      check(await retry.innerText() === 'Reload with WebGL2', `the retry button follows the language: ${await retry.innerText()}`);
      await Promise.all([page.waitForURL(/backend=webgl2/, { timeout: 30_000 }), retry.click()]);
      const reloaded = new URL(page.url());
      check(reloaded.searchParams.get('backend') === 'webgl2' && reloaded.searchParams.get('lang') === 'de', `reloaded as ${page.url()}`);
      page.problems = page.problems.filter((p) => !/GPU re-creation failed|device.*lost|destroyed/i.test(p));
      assertNoProblems(page);
    } finally {
      await page.close();
    }
  }]);

  tests.push(['a_wasm_bundle_that_cannot_be_fetched_says_what_to_try', async () => {
    const page = await browser.newPage();
    const errors = [];
    page.on('pageerror', (error) => errors.push(error.message));
    await page.route('**/*.wasm', (route) => route.abort('internetdisconnected'));
    await page.goto(`${url}?lang=en`, { waitUntil: 'load' });
    await page.waitForFunction(() => {
      const box = document.querySelector('#gpu-error');
      return box instanceof HTMLElement && !box.hidden;
    }, null, { timeout: 60_000 });
    const text = await page.evaluate(() => document.querySelector('#gpu-error')?.textContent ?? '');
    check(/could not be loaded/i.test(text), `the message does not say the program could not be loaded: ${text.slice(0, 300)}`);
    check(/reload/i.test(text) && /network|connection/i.test(text), `the message does not say what to try: ${text.slice(0, 300)}`);
    check(!/No 3D graphics/i.test(text), `a fetch failure is reported as a missing GPU: ${text.slice(0, 200)}`);
    check(errors.length === 0, `page errors: ${errors.join('; ')}`);
    const de = await browser.newPage();
    await de.route('**/*.wasm', (route) => route.abort('internetdisconnected'));
    await de.goto(`${url}?lang=de`, { waitUntil: 'load' });
    await de.waitForFunction(() => !document.querySelector('#gpu-error')?.hasAttribute('hidden'), null, { timeout: 60_000 });
    const german = await de.evaluate(() => document.querySelector('#gpu-error')?.textContent ?? '');
    check(/nicht geladen/i.test(german) && /neu laden/i.test(german), `German: ${german.slice(0, 300)}`);
    await de.close();
    await page.close();
  }]);

  const isolated = tests.map(([name, body]) => [name, async () => {
    browser = await launchChromium();
    try {
      await body();
    } finally {
      await browser.close();
    }
  }]);
  await runTests(isolated, { timeoutMs: 600_000 });
}

main().catch((error) => {
  console.error(error);
  process.exitCode = 1;
});
