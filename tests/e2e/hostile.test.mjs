// Hostile input against the served page (issue 10 §4): arguments whose getters throw, huge
// arguments, and a seeded fuzz of random intent calls on `window.teachbox` mixed with real
// clicks on the page's controls. After each part: no page error, no console error, no panic,
// every number of `state()` finite and the joints within their limits, the emergency stop
// answers, and the frame loop is alive.
//
// Environment: RM501_URL (the site); RM501_FUZZ_CALLS (intent calls, default 3000; 1200 with
// RM501_E2E_QUICK=1, as CI runs it), RM501_FUZZ_CLICKS (default 300; 60 quick), RM501_FUZZ_SEED.
// Prints `test result: ok. N passed; M failed` (libtest style) for `cargo xtask test --e2e`.

import { check, launchChromium, runTests, site } from './smoke.mjs';
import { assertNoProblems, openPage, state, waitIdle } from './lib/harness.mjs';

const { url } = site();
const QUICK = process.env.RM501_E2E_QUICK === '1';
const CALLS = Number(process.env.RM501_FUZZ_CALLS ?? (QUICK ? 1000 : 3000));
const CLICKS = Number(process.env.RM501_FUZZ_CLICKS ?? (QUICK ? 60 : 300));
const SEED = Number(process.env.RM501_FUZZ_SEED ?? 0x5eed501);

/** The page is healthy: no panic, a finite state within the limits, the e-stop answers, frames run. */
async function assertHealthy(page, what) {
  const report = await page.evaluate(async () => {
    const tb = window.teachbox;
    const out = { panicked: tb.hasPanicked(), bad: [], stop: null, framesBefore: 0, framesAfter: 0 };
    const walk = (value, path) => {
      if (typeof value === 'number') {
        if (!Number.isFinite(value)) out.bad.push(`${path} = ${value}`);
      } else if (Array.isArray(value)) {
        value.forEach((v, i) => walk(v, `${path}[${i}]`));
      } else if (value && typeof value === 'object') {
        for (const [k, v] of Object.entries(value)) walk(v, `${path}.${k}`);
      }
    };
    const s = tb.state();
    if (typeof s !== 'object') {
      out.bad.push(`state() is ${typeof s}: ${String(s).slice(0, 200)}`);
      return out;
    }
    walk(s, 'state');
    s.joints_deg.forEach((q, i) => {
      const [min, max] = s.limits_deg[i];
      if (!(q >= min - 1e-6 && q <= max + 1e-6)) out.bad.push(`J${i + 1} = ${q} outside ${min} … ${max}`);
    });
    out.stop = tb.stop();
    // Ten animation frames of our own (headless Chromium draws only while something asks for
    // frames): the page's loop, if alive, runs in each of them.
    out.framesBefore = tb.frameStats().frames;
    await new Promise((resolve) => {
      let n = 0;
      const tick = () => (++n < 10 ? requestAnimationFrame(tick) : resolve(null));
      requestAnimationFrame(tick);
      setTimeout(resolve, 5000);
    });
    out.framesAfter = tb.frameStats().frames;
    out.status = document.querySelector('#status-text')?.textContent ?? '';
    return out;
  });
  check(!report.panicked, `${what}: the handle panicked`);
  check(report.bad.length === 0, `${what}: ${report.bad.slice(0, 8).join('; ')}`);
  check(report.stop === null, `${what}: the emergency stop answered ${JSON.stringify(report.stop)}`);
  check(report.framesAfter > report.framesBefore, `${what}: the frame loop is dead (${report.framesBefore} → ${report.framesAfter} frames)`);
  assertNoProblems(page);
  return report;
}

async function main() {
  const browser = await launchChromium();
  let page = null;
  const tests = [
    ['throwing_getters_do_not_wedge_the_handle', async () => {
      page = await openPage(browser, `${url}?lang=en`);
      const answers = await page.evaluate(() => {
        const tb = window.teachbox;
        const evil = [0, 60];
        Object.defineProperty(evil, 2, { get() { throw new Error('getter says no'); }, enumerable: true });
        evil.length = 5;
        const proxy = new Proxy([0, 60, -60, -60, 0], { get(target, key) { if (key === 'length') throw new Error('length says no'); return Reflect.get(target, key); } });
        const lines = ['10 NT'];
        Object.defineProperty(lines, 0, { get() { throw new Error('line says no'); } });
        const out = {};
        const call = (name, f) => {
          try {
            out[name] = f();
          } catch (error) {
            out[name] = `THREW: ${error}`;
          }
        };
        call('moveToJoints', () => tb.moveToJoints(evil));
        call('moveToJointsProxy', () => tb.moveToJoints(proxy));
        call('definePosition', () => tb.definePosition('p', evil));
        call('setMode', () => tb.setMode(proxy));
        call('setProgram', () => tb.setProgram(lines));
        call('jogAfter', () => tb.jog('x+'));
        return out;
      });
      for (const [name, answer] of Object.entries(answers)) {
        check(!String(answer).startsWith('THREW'), `${name} threw out of the handle: ${answer}`);
        check(!/busy/.test(String(answer)), `${name}: the handle is wedged: ${answer}`);
      }
      for (const name of ['moveToJoints', 'moveToJointsProxy', 'definePosition', 'setMode', 'setProgram']) {
        check(typeof answers[name] === 'string' && answers[name].length > 0, `${name} was not refused: ${JSON.stringify(answers[name])}`);
      }
      check(answers.jogAfter === null, `a jog after the hostile calls was refused: ${answers.jogAfter}`);
      await waitIdle(page);
      await assertHealthy(page, 'after throwing getters');
      console.log(`  refusals: ${JSON.stringify(answers)}`);
    }],

    ['huge_arguments_are_cut_to_an_excerpt', async () => {
      const lengths = await page.evaluate(() => {
        const tb = window.teachbox;
        const big = 'x'.repeat(1_000_000);
        return {
          array: tb.moveToJoints(new Array(1e7)).length,
          name: tb.store(big).length,
          mode: tb.setMode(big).length,
          position: tb.goTo(big).length,
          object: tb.moveToJoints({ huge: big }).length,
          document: (tb.loadDocument(big) ?? '').length,
        };
      });
      for (const [what, length] of Object.entries(lengths)) {
        check(length > 0 && length < 600, `${what}: a message of ${length} characters`);
      }
      const shown = await page.evaluate(() => document.querySelector('#status-text')?.textContent?.length ?? 0);
      check(shown < 1000, `the status line shows ${shown} characters`);
      await assertHealthy(page, 'after huge arguments');
      console.log(`  message lengths: ${JSON.stringify(lengths)}`);
    }],

    ['fuzz_random_intent_calls_and_clicks', async () => {
      const started = Date.now();
      const result = await page.evaluate(async ({ calls, seed }) => {
        const tb = window.teachbox;
        let s = seed >>> 0;
        const rand = () => {
          // mulberry32
          s = (s + 0x6d2b79f5) >>> 0;
          let t = s;
          t = Math.imul(t ^ (t >>> 15), t | 1);
          t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
          return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
        };
        const pick = (list) => list[Math.floor(rand() * list.length)];
        const thrower = () => {
          const a = [1, 2, 3, 4, 5];
          Object.defineProperty(a, Math.floor(rand() * 5), { get() { throw new Error('no'); } });
          return a;
        };
        const values = () => pick([
          0, -0, 1, -1, 5, 10, 45, 90, 150, 181, 629, 630, 1e9, -1e9, 1e308, NaN, Infinity, -Infinity, 0.1, 2.5,
          '', ' ', 'x+', 'y-', 'z+', 'j1+', 'j5-', 'p+', 'r-', 't+', 'joint', 'xyz', 'de', 'en', 'top', 'front', 'home', '12', 'pick',
          'open', 'closed', 'literal', 'corrected', 'worked-example', 'antiparallel', 'out-of-reach', '<img src=x onerror=alert(1)>',
          '10 MJ 5,0,0,0,0\n20 GT 10', '10 NT\n20 ED', 'x'.repeat(5000), '\u0000', '🤖',
          null, undefined, true, false, {}, [], [0, 60, -60, -60, 0], [10, 50, -40, -60, 20], [0, 200, 0, 0, 0], [NaN, 0, 0, 0, 0],
          [1, 2, 3], ['a', 'b', 'c', 'd', 'e'], new Array(7), Symbol('s'), 10n, () => 1, new Proxy({}, { get() { throw new Error('p'); } }),
          thrower(),
        ]);
        const skip = new Set(['constructor', 'free', '__destroy_into_raw', 'loseDeviceForTest', 'frame']);
        const names = Object.getOwnPropertyNames(Object.getPrototypeOf(tb))
          .filter((n) => !skip.has(n) && typeof tb[n] === 'function');
        let threw = 0;
        let refused = 0;
        const errors = [];
        for (let i = 0; i < calls; i++) {
          const name = pick(names);
          const args = Array.from({ length: Math.floor(rand() * 3) }, values);
          try {
            const answer = tb[name](...args);
            if (typeof answer === 'string') refused += 1;
          } catch (error) {
            threw += 1;
            if (errors.length < 5) errors.push(`${name}(${args.map((a) => typeof a).join(', ')}): ${error}`);
          }
          if (tb.hasPanicked()) return { panicked: true, at: i, name, names: names.length };
          if (rand() < 0.05) await new Promise((resolve) => requestAnimationFrame(resolve));
          if (rand() < 0.02) tb.stop();
        }
        return { panicked: false, threw, refused, errors, names: names.length };
      }, { calls: CALLS, seed: SEED });
      check(!result.panicked, `the handle panicked at call ${result.at} (${result.name}); seed ${SEED}`);
      check(result.threw === 0, `${result.threw} calls threw out of the handle: ${result.errors.join(' | ')}`);
      await assertHealthy(page, 'after the intent fuzz');

      // Real clicks on visible controls (buttons, toggles, selects, summaries), seeded; dialogs
      // opened by a click are closed by Escape now and then.
      let rng = SEED ^ 0x9e3779b9;
      const next = () => {
        rng = (Math.imul(rng, 1103515245) + 12345) >>> 0;
        return rng / 4294967296;
      };
      let clicked = 0;
      for (let i = 0; i < CLICKS; i++) {
        const targets = page.locator('button:visible, summary:visible, [role="tab"]:visible, select:visible, input[type="checkbox"]:visible');
        const count = await targets.count();
        if (count === 0) break;
        const target = targets.nth(Math.floor(next() * count));
        try {
          await target.click({ timeout: 250 });
          clicked += 1;
        } catch {
          // Covered by a dialog or moved away: press Escape and go on.
          await page.keyboard.press('Escape');
        }
        if (next() < 0.1) await page.keyboard.press('Escape');
      }
      await page.keyboard.press('Escape');
      const report = await assertHealthy(page, 'after the click fuzz');
      const secs = (Date.now() - started) / 1000;
      console.log(`  fuzz (seed ${SEED}): ${CALLS} intent calls over ${result.names} methods, ${result.refused} refused, 0 threw; ${clicked} of ${CLICKS} clicks landed; ${secs.toFixed(1)} s; status "${report.status.slice(0, 80)}"`);
    }],

    ['no_input_is_ever_inserted_as_html', async () => {
      const injected = await page.evaluate(async () => {
        const tb = window.teachbox;
        window.rm501Injected = 0;
        const payload = '<img src=x onerror="window.rm501Injected++">';
        tb.stop();
        tb.setMode('joint');
        tb.home();
        await new Promise((resolve) => setTimeout(resolve, 100));
        tb.storeAt?.(7, payload);
        tb.store(payload);
        tb.setMode(payload);
        tb.goTo(payload);
        tb.setProgram([`10 ${payload}`]);
        await new Promise((resolve) => setTimeout(resolve, 500));
        return { count: window.rm501Injected, imgs: document.querySelectorAll('img[src="x"]').length };
      });
      check(injected.count === 0 && injected.imgs === 0, `an input became HTML: ${JSON.stringify(injected)}`);
      await assertHealthy(page, 'after the HTML payloads');
    }],
  ];
  try {
    await runTests(tests, { timeoutMs: 600_000 });
  } finally {
    await page?.close();
    await browser.close();
  }
}

main().catch((error) => {
  console.error(error);
  process.exitCode = 1;
});
