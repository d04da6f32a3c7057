// End-to-end tests of the page's teaching parts (issue 9) against the served `dist/`, in a German
// (de-DE) and an English browser: typed numbers with the decimal comma, the free step and the
// task's worked example (+20 mm in y: Δ = 3.0327°), the "move to" fields that follow the arm, the
// emergency stop shown as such, the overwrite question, a status line that is never stale, the
// situations menu (each situation reaches its case), a refused XYZ jog with its would-be
// correction, the literal ↔ corrected policy and comparison, the worked computation against
// state(), slow motion; screenshots at 1280×800, 1024×768, 768×1024 and 390×844 in German.
//
// Environment: RM501_URL (the site), RM501_OUT (screenshots; default tests/e2e/out), RM501_SHOTS
// (a second copy of the screenshots). Prints `test result: ok. N passed; M failed` (libtest style).

import { copyFileSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { check, launchChromium, runTests, site } from './smoke.mjs';
import { assertClose, assertNoProblems, state, waitIdle } from './lib/harness.mjs';

const { url, outDir } = site();
const shotsDir = process.env.RM501_SHOTS ?? null;
// RM501_E2E_QUICK=1 (what .ci/run sets) leaves out the layout screenshots and the WebGL2 repeat
// (teachbox.test.mjs runs the WebGL2 path's core checks); `cargo xtask test` runs everything.
const QUICK_SKIP = process.env.RM501_E2E_QUICK ? ['layouts_keep_the_view_and_the_pad_together', 'webgl2_reads_the_comma_and_runs_the_worked_example'] : [];
const HOME_DEG = [0, 60, -60, -60, 0];
const WORKED_DEG = [0, 60, -60, -60, 15];
/** README: `rm501 jog --from=0,60,-60,-60,15 --axis=y --delta-mm=20`. */
const WORKED_DELTA_DEG = 3.0327026161769752;
const WORKED_TARGET_DEG = [3.0327026161769752, 59.84057048322608, -59.73069863445781, -60.10987184876828, 14.999999999999998];
const LAPTOP = { width: 1280, height: 800 };
/** What each situation's armed jog shows (issue 9 §1). */
const SITUATION_CASES = {
  'worked-example': { case: 'normal' },
  antiparallel: { case: 'antiparallel' },
  'vertical-tool': { case: 'tool_vertical' },
  'on-axis': { case: 'on_axis' },
  'reach-over': {},
  'joint-limit': { refused: true },
  'out-of-reach': { refused: true },
};

/** Opens the page in a fresh context with the browser `locale` and `?lang=`. */
async function open(browser, { locale = 'de-DE', lang = 'de', viewport = LAPTOP, backend = null } = {}) {
  const context = await browser.newContext({ viewport, locale });
  const page = await context.newPage();
  const problems = [];
  page.problems = problems;
  page.on('pageerror', (error) => problems.push(`pageerror: ${error.message}`));
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console.error: ${message.text()}`);
  });
  const target = new URL(url);
  target.searchParams.set('lang', lang);
  if (backend) target.searchParams.set('backend', backend);
  await page.goto(target.href, { waitUntil: 'load' });
  await page.waitForFunction(() => window.teachbox && typeof window.rm501FirstFrameMs === 'number', null, { timeout: 60_000 });
  page.closeAll = () => context.close();
  return page;
}

/** Waits until the page's DOM satisfies `predicate` (run in the page). */
function waitDom(page, predicate, arg, timeout = 8000) {
  return page.waitForFunction(predicate, arg, { timeout, polling: 50 });
}

async function shot(page, name) {
  const path = join(outDir, name);
  await page.screenshot({ path, timeout: 120_000 });
  if (shotsDir) {
    mkdirSync(shotsDir, { recursive: true });
    copyFileSync(path, join(shotsDir, name));
  }
  return path;
}

/** Back to rest at home, step 10, override 100 %, no message, joint mode, corrected Δ. */
async function reset(page) {
  await page.evaluate(() => {
    const h = window.teachbox;
    h.stop();
    h.setOverride(100);
    if (typeof h.setTimeScale === 'function') h.setTimeScale(1);
    if (typeof h.setCorrection === 'function') h.setCorrection('corrected');
    if (typeof h.setComparison === 'function') h.setComparison(false);
    h.home();
  });
  await waitIdle(page);
  await page.evaluate(() => {
    window.teachbox.setStep(10);
    window.teachbox.setMode('joint');
    window.teachbox.clearMessage();
  });
  // The "move to" fields follow the arm again (edits of an earlier test dropped).
  await page.click('[data-action="take-current"]');
}

/**
 * The status line's text once it satisfies `predicate`. The page's CSP has no 'unsafe-eval': the
 * DevTools protocol compiles the predicate (evaluateHandle), the poll calls it.
 */
async function statusText(page, predicate) {
  const compiled = await page.evaluateHandle(`(${predicate.toString()})`);
  await waitDom(page, (f) => f(document.querySelector('#status-text').textContent), compiled).catch(() => {});
  await compiled.dispose();
  return page.locator('#status-text').innerText();
}

function teachingTests(browser) {
  let page;
  const has = (name) => page.evaluate((n) => typeof window.teachbox[n] === 'function', name);
  return [
    ['decimal_comma_is_read_right_in_german_and_refused_clearly_otherwise', async () => {
      page = await open(browser, { locale: 'de-DE', lang: 'de' });
      check(await page.evaluate(() => navigator.language) === 'de-DE', 'the browser speaks de-DE');
      for (let i = 1; i <= 5; i += 1) {
        const type = await page.getAttribute(`#target-j${i}`, 'type');
        const mode = await page.getAttribute(`#target-j${i}`, 'inputmode');
        check(type === 'text' && mode === 'decimal', `#target-j${i} is a decimal text field (${type}, ${mode})`);
      }
      // "12,5" in θ1 is 12.5°, not 125°; the fields not edited keep the arm's angles.
      await page.fill('#target-j1', '12,5');
      await page.click('[data-action="move-to"]');
      let s = await waitIdle(page);
      check(s.error === null, `12,5 refused: ${s.error}`);
      assertClose(s.joints_deg, [12.5, ...HOME_DEG.slice(1)], '"12,5" in German moves θ1 to 12.5°');
      // A point is fine too, and a Unicode minus.
      await page.fill('#target-j4', '−45.5');
      await page.click('[data-action="move-to"]');
      s = await waitIdle(page);
      assertClose(s.joints_deg, [12.5, 60, -60, -45.5, 0], '"−45.5" in German');
      // The fields follow the arm again, in German notation.
      await waitDom(page, () => document.querySelector('#target-j1').value === '12,5');
      // Garbage is refused with a message naming the field; nothing moves.
      await page.fill('#target-j2', '4,5,6');
      await page.click('[data-action="move-to"]');
      await waitDom(page, () => !document.querySelector('#target-error').hidden);
      const message = await page.locator('#target-error').innerText();
      check(message.includes('θ2') && message.includes('4,5,6'), `the refusal names the field and the text: ${message}`);
      check(await page.getAttribute('#target-j2', 'aria-invalid') === 'true', 'θ2 marked invalid');
      const status = await statusText(page, (t) => t.includes('θ2'));
      check(status.includes('θ2'), `the status line says it too: ${status}`);
      s = await state(page);
      check(!s.moving, 'garbage does not move the arm');
      assertClose(s.joints_deg, [12.5, 60, -60, -45.5, 0], 'the arm stayed');
      // Tool length: "215,5" is 215.5 mm; "2l5" is refused.
      await page.evaluate(() => { document.querySelector('#settings').open = true; });
      await page.fill('#tool-mm', '215,5');
      await page.press('#tool-mm', 'Enter');
      check((await state(page)).tool_mm === 215.5, `tool 215,5 → ${(await state(page)).tool_mm}`);
      await page.fill('#tool-mm', '2l5');
      await page.press('#tool-mm', 'Enter');
      await waitDom(page, () => !document.querySelector('#tool-error').hidden);
      check((await page.locator('#tool-error').innerText()).includes('Werkzeuglänge'), 'tool error names the field');
      check((await state(page)).tool_mm === 215.5, 'tool unchanged by garbage');
      await page.evaluate(() => window.teachbox.setTool(window.teachbox.config().tool_default_mm));
      await page.evaluate(() => { document.querySelector('#settings').open = false; });
      // English: a comma is refused (it could be a thousands separator), a point is read.
      await page.click('[data-lang-set="en"]');
      await reset(page);
      await page.fill('#target-j1', '12,5');
      await page.click('[data-action="move-to"]');
      await waitDom(page, () => !document.querySelector('#target-error').hidden);
      const english = await page.locator('#target-error').innerText();
      check(english.includes('θ1') && english.includes('12,5') && english.includes('12.5'), `English refusal: ${english}`);
      check(!(await state(page)).moving, 'English: the comma did not move the arm');
      await page.fill('#target-j1', '12.5');
      await page.click('[data-action="move-to"]');
      s = await waitIdle(page);
      assertClose(s.joints_deg[0], 12.5, 'English 12.5');
      check(await page.locator('#target-error').isHidden(), 'the field error is gone after the next action');
      await page.click('[data-lang-set="de"]');
      assertNoProblems(page);
    }],

    ['free_step_20_mm_runs_the_worked_example', async () => {
      await reset(page);
      for (let i = 0; i < 5; i += 1) await page.fill(`#target-j${i + 1}`, String(WORKED_DEG[i]));
      await page.click('[data-action="move-to"]');
      await waitIdle(page);
      await page.click('[data-mode="xyz"]');
      await page.fill('#step-free', '20');
      await page.press('#step-free', 'Enter');
      let s = await state(page);
      check(s.step === 20 && s.step_unit === 'mm', `free step 20 mm: ${s.step} ${s.step_unit}`);
      await page.click('[data-jog="y+"]');
      s = await waitIdle(page);
      check(s.error === null, `worked example refused: ${s.error}`);
      assertClose(s.correction.delta_deg, WORKED_DELTA_DEG, 'Δ of the worked example');
      assertClose(s.joints_deg, WORKED_TARGET_DEG, "the worked example's target");
      check(s.correction.case === 'normal', `case ${s.correction.case}`);
      await page.locator('#step-free').blur();
      await waitDom(page, () => document.querySelector('#step-free').classList.contains('active'));
      check(await page.inputValue('#step-free') === '20', 'the free field shows the step');
      const chip = await page.locator('#case-chip').innerText();
      check(chip.includes('Normalfall'), `case chip: ${chip}`);
      // A German decimal step, then garbage (refused, the step stays).
      await page.fill('#step-free', '2,5');
      await page.press('#step-free', 'Enter');
      check((await state(page)).step === 2.5, `step 2,5 → ${(await state(page)).step}`);
      await page.fill('#step-free', 'zwanzig');
      await page.press('#step-free', 'Enter');
      await waitDom(page, () => !document.querySelector('#step-error').hidden);
      check((await page.locator('#step-error').innerText()).includes('Schrittweite'), 'step error names the field');
      check((await state(page)).step === 2.5, 'garbage leaves the step');
      await page.click('[data-step="10"]');
      check((await state(page)).step === 10, 'a preset still works');
      check(await page.locator('#step-error').isHidden(), 'the step error went with the next action');
      assertNoProblems(page);
    }],

    ['move_to_fields_follow_the_arm_until_edited', async () => {
      await reset(page);
      await page.click('[data-jog="j1+"]');
      await waitIdle(page);
      await waitDom(page, () => document.querySelector('#target-j1').value === '10').catch(async (error) => {
        throw new Error(`θ1 field ${await page.inputValue('#target-j1')} with the arm at ${(await state(page)).joints_deg}: ${error.message}`);
      });
      // Edit θ2 only: marked as differing; the others still follow the arm.
      await page.fill('#target-j2', '45');
      await waitDom(page, () => !document.querySelector('#target-diff').hidden);
      check((await page.locator('#target-diff').innerText()).includes('θ2'), 'the note names θ2');
      check(await page.locator('#target-j2.differs').count() === 1, 'θ2 marked');
      await page.click('[data-jog="j1+"]');
      await waitIdle(page);
      await waitDom(page, () => document.querySelector('#target-j1').value === '20');
      check(await page.inputValue('#target-j2') === '45', 'the edited θ2 stays');
      // Go: the edited θ2 and the arm's present others (θ1 = 20, not the 10 of before).
      await page.click('[data-action="move-to"]');
      const s = await waitIdle(page);
      assertClose(s.joints_deg, [20, 45, -60, -60, 0], 'Go sends the edit and the present pose');
      await waitDom(page, () => document.querySelector('#target-diff').hidden);
      // ↺ drops an edit.
      await page.fill('#target-j3', '-10');
      await waitDom(page, () => !document.querySelector('#target-diff').hidden);
      await page.click('[data-action="take-current"]');
      await waitDom(page, () => document.querySelector('#target-diff').hidden && document.querySelector('#target-j3').value === '\u221260');
      assertNoProblems(page);
    }],

    ['emergency_stop_is_unmistakable', async () => {
      await reset(page);
      await page.evaluate(() => window.teachbox.setOverride(15));
      await page.click('[data-step="50"]');
      await page.click('[data-jog="j1+"]');
      await page.waitForTimeout(300);
      await page.click('[data-action="stop"]');
      const s = await state(page);
      check(!s.moving && s.plan.stopped, `stopped plan: ${JSON.stringify({ moving: s.moving, stopped: s.plan?.stopped })}`);
      await waitDom(page, () => document.querySelector('#status').classList.contains('estop-shown'));
      const bg = await page.evaluate(() => getComputedStyle(document.querySelector('#status')).backgroundColor);
      check(bg === 'rgb(200, 16, 16)', `the bar is red: ${bg}`);
      const motion = await page.locator('#motion-readout').innerText();
      check(motion.includes('gestoppt'), `the move readout says gestoppt: ${motion}`);
      check(await page.locator('#stop-badge').isVisible(), 'the view says NOT-HALT');
      await shot(page, 'teaching-estop-de-1280x800.png');
      // The next command ends the stop display.
      await page.evaluate(() => window.teachbox.setOverride(100));
      await page.click('[data-step="10"]');
      await page.click('[data-jog="j1-"]');
      await waitIdle(page);
      await waitDom(page, () => !document.querySelector('#status').classList.contains('estop-shown'));
      check(await page.locator('#stop-badge').isHidden(), 'stop badge gone after the next move');
      assertNoProblems(page);
    }],

    ['storing_over_a_position_asks_first', async () => {
      await reset(page);
      await page.fill('#position-name', 'pick');
      await page.click('[data-action="store"]');
      const first = (await state(page)).positions.find((p) => p.name === 'pick');
      check(first, 'pick stored');
      await page.click('[data-jog="j1+"]');
      await waitIdle(page);
      // Same name again: the dialog; Cancel keeps the old one.
      await page.fill('#position-name', 'pick');
      await page.click('[data-action="store"]');
      await waitDom(page, () => document.querySelector('#confirm-dialog').open);
      check((await page.locator('#confirm-title').innerText()).includes('pick'), 'the question names the position');
      check(await page.evaluate(() => document.activeElement?.id) === 'confirm-cancel', 'Cancel has the focus');
      await page.keyboard.press('Enter');
      await waitDom(page, () => !document.querySelector('#confirm-dialog').open);
      assertClose((await state(page)).positions.find((p) => p.name === 'pick').joints_deg, first.joints_deg, 'cancel keeps the old');
      // Keyboard: Tab to "Overwrite", Enter.
      await page.fill('#position-name', 'pick');
      await page.press('#position-name', 'Enter');
      await waitDom(page, () => document.querySelector('#confirm-dialog').open);
      await page.keyboard.press('Tab');
      check(await page.evaluate(() => document.activeElement?.id) === 'confirm-ok', 'Tab reaches Overwrite');
      await page.keyboard.press('Enter');
      await waitDom(page, () => !document.querySelector('#confirm-dialog').open);
      // The answer is taken when it is given (the form's submit), not when the dialog's late
      // `close` task runs: the store is done by the time the dialog is seen closed.
      const s = await state(page);
      assertClose(s.positions.find((p) => p.name === 'pick').joints_deg, s.joints_deg, 'overwritten with the present pose');
      check(s.positions.filter((p) => p.name === 'pick').length === 1, 'still one "pick"');
      // As number: the same question for a taken number.
      const number = s.positions.find((p) => p.name === 'pick').number;
      await page.fill('#position-number', String(number));
      await page.click('[data-action="store"]');
      await waitDom(page, () => document.querySelector('#confirm-dialog').open);
      await page.click('#confirm-cancel');
      await page.fill('#position-number', '');
      await page.click(`[data-delete="pick"]`);
      assertNoProblems(page);
    }],

    ['the_status_line_never_shows_a_stale_refusal', async () => {
      await reset(page);
      await page.click('[data-step="50"]');
      await page.click('[data-jog="j2+"]'); // 60° + 50° > 100°: refused
      const refused = await statusText(page, (t) => t.includes('J2'));
      check(refused.includes('J2'), `refusal shown: ${refused}`);
      check(!refused.includes('bleibt stehen'), `no "robot stays" tacked on: ${refused}`);
      // A later successful action from the panel: the refusal is gone.
      await page.click('[data-step="10"]');
      await page.click('[data-jog="j1+"]');
      await waitIdle(page);
      const after = await statusText(page, (t) => !t.includes('J2'));
      check(!after.includes('J2'), `a successful jog replaces the refusal: ${after}`);
      check(await page.locator('#status.error').count() === 0, 'no error style after a success');
      // A refusal, then a successful store: the store replaces it too.
      await page.click('[data-step="50"]');
      await page.click('[data-jog="j2+"]');
      await statusText(page, (t) => t.includes('J2'));
      await page.fill('#position-name', 'stale-check');
      await page.click('[data-action="store"]');
      const stored = await statusText(page, (t) => !t.includes('J2'));
      check(!stored.includes('J2'), `a store replaces the refusal: ${stored}`);
      await page.click('[data-delete="stale-check"]');
      // The page's own refusal (a field) goes with the next action as well.
      await page.fill('#target-j1', 'x');
      await page.click('[data-action="move-to"]');
      await statusText(page, (t) => t.includes('θ1'));
      await page.click('[data-action="take-current"]');
      await page.click('[data-step="10"]');
      await page.click('[data-jog="j1-"]');
      await waitIdle(page);
      const last = await statusText(page, (t) => !t.includes('θ1'));
      check(!last.includes('θ1') && !last.includes('„x“'), `the field refusal is gone: ${last}`);
      assertNoProblems(page);
    }],

    ['situations_reach_their_cases', async () => {
      if (!(await has('situations')) || !(await has('situation'))) {
        console.log('note: situations() not in this core yet: skipped');
        return;
      }
      const list = await page.evaluate(() => window.teachbox.situations());
      const names = list.map((s) => s.name);
      for (const name of Object.keys(SITUATION_CASES)) check(names.includes(name), `situation ${name} listed: ${names}`);
      check(await page.locator('[data-situation]').count() === list.length, 'one button per situation');
      const started = Date.now();
      await reset(page);
      for (const name of Object.keys(SITUATION_CASES)) {
        // Each situation sets itself up from wherever the arm is (no trip home in between).
        await page.evaluate(() => { window.teachbox.stop(); window.teachbox.clearMessage(); });
        await page.click(`[data-situation="${name}"]`);
        let s = await waitIdle(page);
        check(s.error === null, `${name}: setting it up was refused: ${s.error}`);
        check(s.situation?.name === name && typeof s.situation.jog === 'string', `${name}: state().situation ${JSON.stringify(s.situation)}`);
        check(s.mode === 'xyz', `${name}: the situation selects XYZ mode (${s.mode})`);
        await waitDom(page, () => !document.querySelector('#situation-box').hidden && !document.querySelector('[data-action="run-situation"]').disabled);
        const explanation = await page.locator('#situation-text').innerText();
        check(explanation.length > 40, `${name}: an explanation is shown: ${explanation}`);
        await page.click('[data-action="run-situation"]');
        s = await waitIdle(page);
        const expected = SITUATION_CASES[name];
        const c = s.correction;
        check(c !== null, `${name}: a correction after the jog`);
        if (expected.case) check(c.case === expected.case, `${name}: case ${c.case}, wanted ${expected.case}`);
        if (expected.refused) {
          check(c.refused === true && s.error !== null, `${name}: refused (${c.refused}, ${s.error})`);
          await waitDom(page, () => !document.querySelector('#correction-refused').hidden);
          const band = await page.locator('#correction-refused').innerText();
          check(band.includes('ABGELEHNT'), `${name}: the would-be correction is marked refused: ${band}`);
          const angles = await page.locator('#correction-angles').innerText();
          check(angles.includes('α') && !angles.includes('undefiniert') || c.alpha_deg === null, `${name}: α shown: ${angles}`);
        } else {
          check(s.error === null && !c.refused, `${name}: jog accepted (${s.error})`);
        }
        if (name === 'worked-example') assertClose(c.delta_deg, WORKED_DELTA_DEG, 'worked example Δ');
        const chip = await page.locator('#case-chip').innerText();
        check(chip.startsWith('Fall:'), `${name}: the case is named: ${chip}`);
        await shot(page, `teaching-situation-${name}-de-1280x800.png`);
        console.log(`note: situation ${name}: case ${c.case}, Δ ${c.delta_deg.toFixed(4)}°${c.refused ? ', refused' : ''} (${((Date.now() - started) / 1000).toFixed(1)} s)`);
      }
      assertNoProblems(page);
    }],

    ['literal_and_corrected_differ_where_they_should', async () => {
      if (!(await has('setCorrection')) || !(await has('situation'))) {
        console.log('note: setCorrection() not in this core yet: skipped');
        return;
      }
      await reset(page);
      // Normal case: literal and corrected are the same Δ.
      await page.click('[data-situation="worked-example"]');
      await waitIdle(page);
      await page.click('[data-correction="literal"]');
      check((await state(page)).correction_policy === 'literal', 'policy literal');
      await page.click('[data-action="run-situation"]');
      let s = await waitIdle(page);
      assertClose(s.correction.delta_deg, WORKED_DELTA_DEG, 'literal Δ = corrected Δ in the normal case');
      // Antiparallel: the literal Δ is applied (> 90°), the corrected one is within ±90°.
      await reset(page);
      await page.click('[data-situation="antiparallel"]');
      await waitIdle(page);
      await page.click('[data-correction="literal"]');
      if (await has('setComparison')) await page.check('#comparison-toggle');
      await page.click('[data-action="run-situation"]');
      s = await waitIdle(page);
      check(s.correction.case === 'antiparallel', `case ${s.correction.case}`);
      check(Math.abs(s.correction.delta_deg) > 90, `literal policy applies the literal Δ: ${s.correction.delta_deg}`);
      if (s.comparison) {
        check(s.comparison.policy === 'corrected', `the second arm is corrected: ${s.comparison.policy}`);
        check(s.comparison.correction && Math.abs(s.comparison.correction.delta_deg) <= 90, 'corrected Δ within ±90°');
        await waitDom(page, () => document.querySelectorAll('#correction-angles td.compare').length >= 4);
        check(await page.locator('#comparison-legend').isVisible(), 'the comparison legend says which arm is which');
        await shot(page, 'teaching-comparison-antiparallel-de-1280x800.png');
      }
      await reset(page);
      assertNoProblems(page);
    }],

    ['the_computation_panel_shows_the_numbers_of_state', async () => {
      if (!(await has('computation'))) {
        console.log('note: computation() not in this core yet: skipped');
        return;
      }
      await reset(page);
      for (let i = 0; i < 5; i += 1) await page.fill(`#target-j${i + 1}`, String(WORKED_DEG[i]));
      await page.click('[data-action="move-to"]');
      await waitIdle(page);
      await page.evaluate(() => { window.teachbox.setStep(20); window.teachbox.jog('y+'); });
      const s = await waitIdle(page);
      const computation = await page.evaluate(() => window.teachbox.computation());
      check(computation && computation.steps.length >= 5, `computation(): ${JSON.stringify(computation)?.slice(0, 200)}`);
      await waitDom(page, (n) => document.querySelectorAll('#computation-steps li').length === n, computation.steps.length);
      const shown = await page.locator('#computation-steps').innerText();
      for (const step of computation.steps) {
        check(shown.includes(step.title), `panel shows step "${step.title}"`);
        for (const line of step.lines) check(shown.includes(line.trim()), `panel shows "${line}"`);
      }
      // The numbers are state()'s: Δ and the joint targets.
      const text = computation.markdown.replaceAll(',', '.');
      check(text.includes(s.correction.delta_deg.toFixed(4)), `Δ ${s.correction.delta_deg.toFixed(4)} in the computation`);
      check(text.includes(s.plan.target_deg[0].toFixed(4)) || text.includes(s.plan.target_deg[0].toFixed(3)), 'θ1 target in the computation');
      // Copy: the clipboard (granted) or the selected text.
      await page.context().grantPermissions(['clipboard-read', 'clipboard-write'], { origin: new URL(url).origin }).catch(() => {});
      await page.click('[data-action="copy-computation"]');
      await waitDom(page, () => !document.querySelector('#computation-note').hidden);
      await page.locator('#computation').screenshot({ path: join(outDir, 'teaching-computation-de.png') });
      assertNoProblems(page);
    }],

    ['slow_motion_slows_the_move', async () => {
      await reset(page);
      const available = await has('setTimeScale');
      check(await page.locator('[data-time-scale]').count() === 3, 'three slow-motion choices');
      if (!available) {
        check(await page.locator('[data-time-scale="0.1"]').isDisabled(), 'disabled without setTimeScale');
        console.log('note: setTimeScale() not in this core yet: only the disabled choice checked');
        return;
      }
      await page.click('[data-time-scale="0.1"]');
      await page.click('[data-jog="j1+"]');
      await page.waitForTimeout(500);
      const s = await state(page);
      check(s.moving && s.plan.elapsed_secs < 0.15, `1/10×: 0.5 s of wall time is ≈ 0.05 s of motion (${s.plan.elapsed_secs})`);
      check(await page.locator('#slow-badge').isVisible(), 'the view says slow motion');
      await page.click('[data-time-scale="1"]');
      await waitIdle(page);
      // The s(t) picture is one click away, and ★ is explained.
      await page.click('#plot-st');
      check(await page.inputValue('#plot-mode') === 'normalised', 's(t) toggle');
      check((await page.locator('.plot-legend').innerText()).includes('führende Achse'), '★ explained');
      await page.click('#plot-st');
      assertNoProblems(page);
    }],

    ['layouts_keep_the_view_and_the_pad_together', async () => {
      await reset(page);
      await page.evaluate(() => { window.teachbox.setMode('xyz'); });
      for (const [width, height] of [[1280, 800], [1024, 768], [768, 1024], [390, 844]]) {
        await page.setViewportSize({ width, height });
        await page.evaluate(() => window.scrollTo(0, 0));
        await page.waitForTimeout(400);
        // Scroll so the pad's last XYZ key is in view; the 3D view must still be on screen.
        await page.locator('[data-jog="z+"]').scrollIntoViewIfNeeded();
        await page.waitForTimeout(300);
        const boxes = await page.evaluate(() => {
          const r = (sel) => { const b = document.querySelector(sel).getBoundingClientRect(); return { top: b.top, bottom: b.bottom, left: b.left, right: b.right }; };
          return { scene: r('#scene'), x: r('[data-jog="x-"]'), z: r('[data-jog="z+"]'), vh: innerHeight, vw: innerWidth, overflow: document.documentElement.scrollWidth - innerWidth };
        });
        const visible = (b) => b.bottom > 0 && b.top < boxes.vh && b.right > 0 && b.left < boxes.vw;
        const sceneShown = Math.min(boxes.scene.bottom, boxes.vh) - Math.max(boxes.scene.top, 0);
        check(sceneShown > 150, `${width}×${height}: at least 150 px of the 3D view on screen with the pad (${JSON.stringify(boxes)})`);
        check(visible(boxes.x) && visible(boxes.z), `${width}×${height}: the jog keys on screen`);
        check(boxes.z.top >= boxes.scene.bottom - 1 || boxes.z.left >= boxes.scene.right - 1, `${width}×${height}: the view does not cover the keys`);
        check(boxes.overflow <= 0, `${width}×${height}: no horizontal scrolling (${boxes.overflow})`);
        await shot(page, `teaching-layout-de-${width}x${height}.png`);
      }
      await page.setViewportSize(LAPTOP);
      assertNoProblems(page);
      await page.closeAll();
    }],

    ['webgl2_reads_the_comma_and_runs_the_worked_example', async () => {
      const p = await open(browser, { backend: 'webgl2' });
      check((await state(p)).backend === 'webgl2', 'webgl2 backend');
      for (let i = 0; i < 5; i += 1) await p.fill(`#target-j${i + 1}`, i === 4 ? '15,0' : String(WORKED_DEG[i]));
      await p.click('[data-action="move-to"]');
      await waitIdle(p);
      await p.click('[data-mode="xyz"]');
      await p.fill('#step-free', '20,0');
      await p.press('#step-free', 'Enter');
      await p.click('[data-jog="y+"]');
      const s = await waitIdle(p);
      assertClose(s.correction.delta_deg, WORKED_DELTA_DEG, 'webgl2: Δ of the worked example');
      assertNoProblems(p);
      await p.closeAll();
    }],
  ];
}

async function main() {
  const browser = await launchChromium();
  console.log(`screenshots go to ${outDir}`);
  try {
    const only = process.env.RM501_ONLY;
    const chosen = teachingTests(browser).filter(([name]) => !QUICK_SKIP.includes(name));
    await runTests(chosen.filter(([name], i) => !only || i === 0 || name.includes(only)), { timeoutMs: 180_000 });
  } finally {
    await browser.close();
  }
}

main().catch((error) => {
  console.error(error);
  process.exitCode = 1;
});
