// The cost of a frame in headless Chromium does not grow with the session (issue 10 §2): with 629
// stored positions and a 1000-line program loaded, J5 is held at 3 % override; the CPU per frame
// (`frameStats()`: the `frame()` call, the state reads and the page's whole frame callback) is
// measured over a stretch after 5 s of the hold and again after the long hold. The later median
// must be within 1.2× of the earlier (plus 1 ms of timer noise); and the arm must have moved in
// real time (the simulated hold time equals the wall time, sub-stepped however slow the frames).
//
// Environment: RM501_URL (the site); RM501_HOLD_SECS (the long hold, default 120 s — the figure for
// the closing note; 25 s with RM501_E2E_QUICK=1, as CI runs it).
// `RM501_HOLD_SECS=120 RM501_URL=… node tests/e2e/cost.test.mjs` is the benchmark command.
// Prints `test result: ok. N passed; M failed` (libtest style) for `cargo xtask test --e2e`.

import { check, launchChromium, runTests, site } from './smoke.mjs';
import { assertNoProblems, openPage } from './lib/harness.mjs';

const { url } = site();
const QUICK = process.env.RM501_E2E_QUICK === '1';
const HOLD_SECS = Number(process.env.RM501_HOLD_SECS ?? (QUICK ? 25 : 120));
const MEASURE_SECS = 6;

/** A document of 629 positions and a 1000-line program, as JSON text (the document format). */
function bigDocument() {
  const positions = [];
  for (let n = 1; n <= 629; n++) {
    const f = n / 629;
    positions.push({ number: n, name: n % 3 === 0 ? `p${n}` : null, joints_deg: [-60 + 120 * f, 40 + 30 * f, -70 + 20 * f, -50 + 10 * f, -170 + 340 * f] });
  }
  const body = ['MJ 1,0,0,0,0', 'MJ -1,0,0,0,0', 'WH', 'SP 9', 'TI 0', 'MO 1'];
  const program = Array.from({ length: 1000 }, (_, i) => `${5 * (i + 1)} ${body[i % body.length]}`);
  return { positions, program };
}

async function measure(page) {
  await page.evaluate(() => window.teachbox.resetFrameStats());
  await page.waitForTimeout(MEASURE_SECS * 1000);
  return page.evaluate(() => window.teachbox.frameStats());
}

async function main() {
  const browser = await launchChromium();
  const tests = [
    [`a_frame_costs_the_same_after_${HOLD_SECS}_s_of_hold_with_629_positions`, async () => {
      const page = await openPage(browser, `${url}?lang=en`);
      try {
        const { positions, program } = bigDocument();
        const refused = await page.evaluate((doc) => window.teachbox.loadDocument(JSON.stringify(doc)), {
          format: 'rm501-teachbox-document', version: 1, tool_mm: 215, positions, program,
        });
        check(refused === null, `the document of 629 positions and 1000 lines was refused: ${refused}`);
        const counts = await page.evaluate(() => ({ positions: window.teachbox.state().positions.length, lines: window.teachbox.state().program.lines.length }));
        check(counts.positions === 629 && counts.lines === 1000, `${counts.positions} positions and ${counts.lines} lines loaded`);
        await page.evaluate(() => {
          const tb = window.teachbox;
          tb.moveToJoints([0, 60, -60, -60, -175]);
        });
        await page.waitForFunction(() => !window.teachbox.state().moving, null, { timeout: 60_000 });
        const start = await page.evaluate(() => {
          const tb = window.teachbox;
          tb.setOverride(3);
          const refused = tb.holdStart('j5+');
          return { refused, t: performance.now(), q5: tb.state().joints_deg[4] };
        });
        check(start.refused === null, `the hold was refused: ${start.refused}`);
        await page.waitForTimeout(5000);
        const early = await measure(page);
        const elapsed = await page.evaluate((t0) => (performance.now() - t0) / 1000, start.t);
        await page.waitForTimeout(Math.max(0, (HOLD_SECS - elapsed - MEASURE_SECS) * 1000));
        const late = await measure(page);
        const end = await page.evaluate((t0) => {
          const s = window.teachbox.state();
          return { wall: (performance.now() - t0) / 1000, holding: s.holding, held: s.plan?.elapsed_secs ?? 0, q5: s.joints_deg[4], bytes: JSON.stringify(window.teachbox.frameState()).length };
        }, start.t);
        await page.evaluate(() => window.teachbox.holdStop());
        const line = (name, s) => `${name}: frame() median ${s.median_ms.toFixed(2)} ms p99 ${s.p99_ms.toFixed(2)} ms; state reads median ${s.state_median_ms.toFixed(2)} ms; page callback median ${s.page_median_ms.toFixed(2)} ms p99 ${s.page_p99_ms.toFixed(2)} ms over ${s.page_frames} frames`;
        console.log(`  ${line('after 5 s', early)}`);
        console.log(`  ${line(`after ${HOLD_SECS} s`, late)}`);
        console.log(`  hold: ${end.held.toFixed(1)} s simulated in ${end.wall.toFixed(1)} s wall time, θ5 ${start.q5.toFixed(1)}° → ${end.q5.toFixed(1)}°, frameState ${end.bytes} B`);
        check(end.holding, 'the hold ended early');
        check(early.page_frames > 0 && late.page_frames > 0, 'the page reports no frame callbacks (recordPageFrame)');
        // The benchmark's bound is 1.2× (plus 1 ms of timer resolution) on both figures. CI's
        // shorter run on a shared machine (a few frames per second on SwiftShader) checks the
        // page's whole frame at 2× plus 5 ms: it catches growth (the old page fell from 30 to
        // 2.4 frames/s), not the noise of a dozen frames.
        if (QUICK) {
          check(late.page_median_ms <= 2 * early.page_median_ms + 5, `the page's frame took ${early.page_median_ms.toFixed(2)} ms after 5 s and ${late.page_median_ms.toFixed(2)} ms after ${HOLD_SECS} s`);
        } else {
          check(late.page_median_ms <= 1.2 * early.page_median_ms + 1, `the page's frame took ${early.page_median_ms.toFixed(2)} ms after 5 s and ${late.page_median_ms.toFixed(2)} ms after ${HOLD_SECS} s`);
          check(late.median_ms <= 1.2 * early.median_ms + 1, `frame() took ${early.median_ms.toFixed(2)} ms after 5 s and ${late.median_ms.toFixed(2)} ms after ${HOLD_SECS} s`);
        }
        // Real time: the hold's own clock keeps up with the wall clock (within a second or two of
        // page start-up, the measuring and the reads).
        check(end.held >= end.wall - 2.5, `the hold ran ${end.held.toFixed(1)} s in ${end.wall.toFixed(1)} s of wall time`);
        check(end.bytes < 60_000, `frameState() is ${end.bytes} B`);
        assertNoProblems(page);
      } finally {
        await page.close();
      }
    }],
  ];
  try {
    await runTests(tests, { timeoutMs: (HOLD_SECS + 120) * 1000 });
  } finally {
    await browser.close();
  }
}

main().catch((error) => {
  console.error(error);
  process.exitCode = 1;
});
