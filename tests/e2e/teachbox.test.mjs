// End-to-end tests of the Teachbox page (`web/`) against the served `dist/`: real clicks on the
// pendant in both modes, the page's numbers compared with the core's CLI (`rm501 jog`), refusals,
// hold-to-jog, both GPU paths (WebGPU, and WebGL2 forced by `?backend=webgl2`), screenshots,
// time to first frame and frame times.
//
// Environment: RM501_URL (the site), RM501_OUT (screenshots; default tests/e2e/out),
// RM501_CLI (the `rm501` binary; default target/debug/rm501, built when missing).
// Prints `test result: ok. N passed; M failed` (libtest style) for `cargo xtask test --e2e`.

import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { CHROMIUM_ARGS, check, launchChromium, runTests, site } from './smoke.mjs';
import {
  LAPTOP, TABLET, assertClose, assertNoProblems, cliJog, openPage, state, text, waitIdle,
} from './lib/harness.mjs';

const { url, outDir } = site();
const BACKENDS = [
  { name: 'webgpu', url },
  { name: 'webgl2', url: `${url}?backend=webgl2` },
];
const HOME_DEG = [0, 60, -60, -60, 0];
// RM501_E2E_QUICK=1 (what .ci/run sets): the WebGL2 path runs only these of its page tests (the
// load, the core's numbers, a refusal); `cargo xtask test` without it runs them all on both paths.
const QUICK = Boolean(process.env.RM501_E2E_QUICK);
const QUICK_WEBGL2 = ['_page_loads_without_errors', '_xyz_jogs_match_the_core', '_refused_jog_names_the_joint_and_the_robot_stays'];
// … and WebGPU leaves out the screenshot-only tests (the full run takes them for people to look at).
const QUICK_SKIP = ['_xyz_screenshots_mid_move_and_after', '_tablet_layout'];
// Measured numbers are printed as they come (before the closing `test result:` line).
const measurements = { push: (line) => console.log(`measure: ${line}`) };

// Back to a known state: at rest at home, step 10, override 100 %, no message, joint mode.
async function reset(page) {
  await page.evaluate(() => window.teachbox.stop());
  await page.click('[data-action="home"]');
  await waitIdle(page);
  await page.click('[data-step="10"]');
  await page.evaluate(() => {
    window.teachbox.setOverride(100);
    window.teachbox.clearMessage();
  });
  await page.click('[data-mode="joint"]');
  const s = await state(page);
  assertClose(s.joints_deg, HOME_DEG, 'home position');
}

// Types joint angles into the "move to" inputs and presses Go; waits for the move.
async function moveToTyped(page, joints) {
  for (let i = 0; i < 5; i += 1) await page.fill(`#target-j${i + 1}`, String(joints[i]));
  await page.click('[data-action="move-to"]');
  const s = await waitIdle(page);
  check(s.error === null, `move to ${joints}: ${s.error}`);
  assertClose(s.joints_deg, joints, 'typed joint target reached');
}

/**
 * Runs `act` (a real click or release) and returns `state()` as it was in the task of the page's
 * `type` event, read by a window listener after the page's own handlers: "right after" the
 * event, without a race against the next frame (on a slow machine one frame can carry a short
 * move or a braking to its end before a later `state()` call arrives).
 */
async function stateAtEvent(page, type, act) {
  await page.evaluate((t) => {
    window.e2eStateAtEvent = null;
    window.addEventListener(t, () => { window.e2eStateAtEvent = window.teachbox.state(); }, { once: true });
  }, type);
  await act();
  const at = await page.evaluate(() => window.e2eStateAtEvent);
  check(at !== null, `no ${type} event reached the page`);
  return at;
}

// One XYZ jog by a real click, checked against `rm501 jog` from the same start.
async function clickXyzJogAndCompare(page, jog, expectedCase) {
  const before = await state(page);
  check(!before.moving, 'the robot should be at rest before the jog');
  const right = await stateAtEvent(page, 'click', () => page.click(`[data-jog="${jog}"]`));
  check(right.moving || right.error !== null, `right after clicking ${jog}: neither moving nor an error (${right.motion_phase})`);
  check(right.error === null, `jog ${jog} refused: ${right.error}`);
  const after = await waitIdle(page);
  const axis = jog[0];
  const delta = (jog[1] === '+' ? 1 : -1) * before.step;
  const core = cliJog(before.joints_deg, axis, delta);
  const c = after.correction;
  check(c !== null, 'state().correction is null after an XYZ jog');
  check(c.case === core.case, `case: page ${c.case}, core ${core.case}`);
  if (expectedCase) check(c.case === expectedCase, `expected case ${expectedCase}, got ${c.case}`);
  assertClose(c.delta_deg, core.delta_deg, 'Δ (delta_deg)');
  if (core.delta_literal_deg === null) check(c.delta_literal_deg === null, 'literal Δ should be undefined');
  else assertClose(c.delta_literal_deg, core.delta_literal_deg, 'literal Δ');
  assertClose(c.frame_target, core.frame_target, "S' (frame_target)");
  assertClose(after.joints_deg, core.target_deg, 'joints after the jog vs target_deg');
  return { before, after, core };
}

async function screenshot(page, name) {
  const path = join(outDir, name);
  await page.screenshot({ path });
  return path;
}

function backendTests(browser, backend) {
  let page;
  const tag = backend.name;
  return [
    [`${tag}_page_loads_without_errors`, async () => {
      page = await openPage(browser, backend.url, { viewport: LAPTOP });
      const s = await state(page);
      check(s.backend === backend.name, `state().backend is ${s.backend}, wanted ${backend.name}`);
      check((await page.evaluate(() => window.teachbox.backend)) === backend.name, 'teachbox.backend getter');
      const badge = await text(page, '#backend-badge');
      check(badge.toLowerCase() === backend.name, `backend badge shows ${badge}`);
      assertClose(s.joints_deg, HOME_DEG, 'starts at home');
      const firstFrameMs = await page.evaluate(() => window.rm501FirstFrameMs);
      check(firstFrameMs > 0, 'rm501FirstFrameMs not set');
      measurements.push(`${tag}: first frame ${firstFrameMs.toFixed(0)} ms after navigation`);
      // The canvas got a drawing buffer of its CSS size × devicePixelRatio.
      const size = await page.evaluate(() => {
        const c = document.querySelector('#scene');
        return { w: c.width, h: c.height, cw: c.clientWidth, ch: c.clientHeight, dpr: devicePixelRatio };
      });
      check(Math.abs(size.w - size.cw * size.dpr) <= 1 && Math.abs(size.h - size.ch * size.dpr) <= 1, `canvas size ${JSON.stringify(size)}`);
      const favicon = await page.evaluate(async () => (await fetch('favicon.svg')).status);
      check(favicon === 200, `favicon.svg gave ${favicon}`);
      assertNoProblems(page);
    }],

    [`${tag}_joint_jog_click_moves_exactly_one_step`, async () => {
      await reset(page);
      await page.click('[data-step="10"]');
      for (const [jog, joint, sign] of [['j1+', 0, 1], ['j5-', 4, -1], ['j4+', 3, 1]]) {
        const before = await state(page);
        const right = await stateAtEvent(page, 'click', () => page.click(`[data-jog="${jog}"]`));
        check(right.moving, `right after clicking ${jog}: not moving (${right.error})`);
        check(right.plan && !right.plan.finished, 'plan should be running');
        const after = await waitIdle(page);
        const expected = [...before.joints_deg];
        expected[joint] += sign * 10;
        assertClose(after.joints_deg, expected, `after one click on ${jog}`);
        check(after.plan.finished && after.plan.elapsed_secs >= after.plan.duration_secs - 1e-9, 'the move ran to its end');
      }
      await page.waitForFunction(() => document.querySelector('#joints-table').textContent.includes('10.000°'), null, { timeout: 5000 })
        .catch(() => {});
      const shown = await text(page, '#joints-table');
      check(shown.includes('10.000°'), `joint readout shows θ1 = 10.000°: ${shown}`);
      await screenshot(page, `${tag}-joint-mode.png`);
      assertNoProblems(page);
    }],

    [`${tag}_xyz_jogs_match_the_core`, async () => {
      await reset(page);
      await page.click('[data-mode="xyz"]');
      check((await state(page)).mode === 'xyz', 'mode should be xyz after clicking [data-mode="xyz"]');
      await page.waitForSelector('[data-jog="y+"]', { state: 'visible', timeout: 2000 });
      check(await page.isHidden('[data-jog="j1+"]'), 'joint jog keys hidden in XYZ mode');
      await page.waitForFunction(() => document.querySelector('#step-unit').textContent === 'mm', null, { timeout: 2000 })
        .catch(() => {});
      check((await text(page, '#step-unit')) === 'mm', 'step unit label should say mm in XYZ mode');
      for (const jog of ['y+', 'y+', 'x-', 'z+', 'y-']) await clickXyzJogAndCompare(page, jog, 'normal');
      // The literal-formula traps, from typed joint angles.
      await moveToTyped(page, [0, 60, -80, -80, 0]); // φ = −100°: tool points back to the axis
      await page.click('[data-mode="xyz"]');
      const anti = await clickXyzJogAndCompare(page, 'y+', 'antiparallel');
      check(Math.abs(anti.after.correction.delta_literal_deg) > 90, 'antiparallel: literal Δ should exceed 90°');
      check((await text(page, '#correction-case')).length > 20, 'case explanation shown');
      await moveToTyped(page, [0, 40, -60, -70, 0]); // φ = −90°: tool vertical
      await page.click('[data-mode="xyz"]');
      const vertical = await clickXyzJogAndCompare(page, 'y+', 'tool_vertical');
      check(vertical.after.correction.delta_deg === 0, 'tool vertical: Δ = 0');
      check(Math.abs(vertical.after.joints_deg[4] - vertical.before.joints_deg[4]) > 1e-6, 'tool vertical: θ5 absorbs the waist turn');
      assertNoProblems(page);
    }],

    [`${tag}_xyz_screenshots_mid_move_and_after`, async () => {
      await reset(page);
      await page.click('[data-mode="xyz"]');
      await page.click('[data-step="50"]');
      await page.evaluate(() => window.teachbox.setOverride(25));
      await page.click('[data-jog="y+"]');
      await page.waitForTimeout(400);
      const during = await state(page);
      check(during.moving, `should still move 0.4 s into a 50 mm jog at 25 % (${during.error})`);
      check(during.correction && during.overlay.delta_label_px, 'correction overlay and Δ label position during the move');
      await page.waitForSelector('#delta-label', { state: 'visible', timeout: 3000 });
      const label = await text(page, '#delta-label');
      check(label.startsWith('Δ = '), `Δ label: ${label}`);
      await screenshot(page, `${tag}-xyz-mid-move.png`);
      const after = await waitIdle(page);
      check(after.plan.samples.length > 10, 'plot samples');
      await page.waitForFunction(() => document.querySelectorAll('#matrix-target .changed').length === 6, null, { timeout: 5000 })
        .catch(() => {});
      const changed = await page.locator('#matrix-target .changed').count();
      check(changed === 6, `six highlighted elements in S', found ${changed}`);
      await screenshot(page, `${tag}-xyz-after-move.png`);
      await page.selectOption('#plot-mode', 'normalised');
      await page.waitForTimeout(100);
      await screenshot(page, `${tag}-xyz-after-move-normalised.png`);
      await page.selectOption('#plot-mode', 'change');
      assertNoProblems(page);
    }],

    [`${tag}_refused_jog_names_the_joint_and_the_robot_stays`, async () => {
      await reset(page);
      await page.click('[data-step="50"]');
      await page.click('[data-jog="j2+"]'); // 60° + 50° > 100°
      const s = await state(page);
      check(s.error !== null && s.error.includes('J2'), `error should name J2: ${s.error}`);
      check(!s.moving, 'a refused jog must not move');
      assertClose(s.joints_deg, HOME_DEG, 'the robot stays at home');
      // The DOM follows on the next frame (a few per second on headless SwiftShader).
      await page.waitForFunction(() => document.querySelector('#status-text').textContent.includes('J2'), null, { timeout: 5000 })
        .catch(() => {});
      const status = await text(page, '#status-text');
      check(status.includes('J2'), `status line should name J2: ${status}`);
      check(await page.locator('#status.error').count() === 1, 'status line is marked as an error');
      assertClose((await state(page)).joints_deg, HOME_DEG, 'still at home');
      // German: the same refusal in German from the core.
      await page.click('[data-lang-set="de"]');
      await page.click('[data-jog="j2+"]');
      const de = await state(page);
      check(de.lang === 'de' && de.error.includes('J2') && de.error.startsWith('Abgelehnt'), `German refusal: ${de.error}`);
      await page.click('[data-lang-set="en"]');
      assertNoProblems(page);
    }],

    [`${tag}_hold_to_jog_moves_and_stops_on_release`, async () => {
      await reset(page);
      await page.click('[data-mode="xyz"]');
      const before = await state(page);
      await page.hover('[data-jog="x+"]');
      await page.mouse.down();
      await page.waitForTimeout(1000);
      const during = await state(page);
      // pointerup → holdStop: the arm brakes within its joint limits
      const released = await stateAtEvent(page, 'pointerup', () => page.mouse.up());
      check(during.holding && during.moving, `holding should be active after 1 s (${during.error})`);
      check(released.moving, 'right after the release the arm still brakes (no dead stop)');
      await page.waitForFunction(() => !window.teachbox.state().moving, null, { timeout: 3000, polling: 20 });
      const after = await state(page);
      check(!after.holding, 'hold ended');
      check(after.error === null, `a released hold ends without a message: ${after.error}`);
      check(after.tcp_mm[0] > released.tcp_mm[0], `the TCP moves on while braking: ${released.tcp_mm[0]} → ${after.tcp_mm[0]}`);
      const dx = after.tcp_mm[0] - before.tcp_mm[0];
      check(dx > 1, `TCP should have moved in +x, moved ${dx} mm`);
      check(Math.abs(after.tcp_mm[1] - before.tcp_mm[1]) < 1e-6 && Math.abs(after.tcp_mm[2] - before.tcp_mm[2]) < 1e-6,
        `XYZ hold along x keeps y and z: ${after.tcp_mm} vs ${before.tcp_mm}`);
      await page.waitForTimeout(300);
      assertClose((await state(page)).joints_deg, after.joints_deg, 'no motion after release');
      // The same with a touch-like cancel: pointer leaves the key while holding.
      await page.click('[data-mode="joint"]');
      await page.hover('[data-jog="j1+"]');
      await page.mouse.down();
      await page.waitForTimeout(700);
      check((await state(page)).holding, 'joint hold active');
      await page.mouse.move(5, 5); // leave the button (pointerleave)
      await page.waitForFunction(() => !window.teachbox.state().moving, null, { timeout: 3000, polling: 20 });
      await page.mouse.up();
      check(!(await state(page)).holding, 'pointerleave ends the hold');
      assertNoProblems(page);
    }],

    [`${tag}_hold_into_a_limit_brakes_and_says_so`, async () => {
      await reset(page);
      // Joint mode: J2 held up from 60° brakes and stops on its maximum of 100° (HoldAtLimit).
      await page.click('[data-lang-set="de"]');
      await page.hover('[data-jog="j2+"]');
      await page.mouse.down();
      await page.waitForFunction(() => !window.teachbox.state().holding && window.teachbox.state().message !== null,
        null, { timeout: 15_000, polling: 50 });
      await page.mouse.up();
      const atLimit = await state(page);
      check(Math.abs(atLimit.joints_deg[1] - 100) < 1e-6, `J2 stops on its maximum: ${atLimit.joints_deg[1]}`);
      check(atLimit.message.startsWith('Dauerfahrt angehalten') && atLimit.message.includes('J2'), `HoldAtLimit in German: ${atLimit.message}`);
      await page.waitForFunction(() => document.querySelector('#status-text').textContent.includes('Dauerfahrt angehalten'), null, { timeout: 5000 })
        .catch(() => {});
      const shown = await text(page, '#status-text');
      check(shown.includes('Dauerfahrt angehalten') && shown.includes('J2'), `status line shows the limit stop: ${shown}`);
      await page.click('[data-lang-set="en"]');
      // XYZ mode: +x held from home runs into the edge of the reach and brakes before it (HoldEnded).
      await reset(page);
      await page.click('[data-mode="xyz"]');
      await page.hover('[data-jog="x+"]');
      await page.mouse.down();
      await page.waitForFunction(() => !window.teachbox.state().holding && window.teachbox.state().message !== null,
        null, { timeout: 30_000, polling: 50 });
      await page.mouse.up();
      const ended = await state(page);
      check(ended.message.startsWith('Hold-to-jog braked') && ended.message.includes('reach'), `HoldEnded names the reach: ${ended.message}`);
      await page.waitForFunction(() => document.querySelector('#status-text').textContent.includes('Hold-to-jog braked'), null, { timeout: 5000 })
        .catch(() => {});
      check((await text(page, '#status-text')).includes('Hold-to-jog braked'), 'status line shows HoldEnded');
      await page.waitForTimeout(200);
      assertClose((await state(page)).joints_deg, ended.joints_deg, 'at rest after the blocked hold');
      assertNoProblems(page);
    }],

    [`${tag}_ik_readout_names_the_task_kind_settled_and_projection`, async () => {
      await reset(page);
      await page.click('[data-mode="xyz"]');
      await page.click('[data-jog="y+"]');
      const s = await waitIdle(page);
      check(s.ik.kind_task === 'EINE_LOESUNG', `state().ik.kind_task: ${s.ik.kind_task}`);
      await page.waitForFunction(() => document.querySelector('#ik-readout .kind-task')?.textContent === 'EINE_LOESUNG', null, { timeout: 5000 })
        .catch(() => {});
      const kind = await text(page, '#ik-readout .kind');
      check(kind.includes('EINE_LOESUNG') && kind.includes('one solution'), `kind line: ${kind}`);
      const projection = await text(page, '#ik-readout .projection');
      for (const word of ['orthonormality', '5-axis angle', 'TCP moved by', 'reach gap']) {
        check(projection.includes(word), `projection line lacks "${word}": ${projection}`);
      }
      // On a bound with a straight elbow: the solution is settled onto the bound and marked.
      await page.click('[data-lang-set="de"]');
      await moveToTyped(page, [0, 100, 0, -45, 0]);
      const bound = await state(page);
      check(bound.ik.settled.some(Boolean), `a settled solution at θ = (0, 100, 0, −45, 0): ${JSON.stringify(bound.ik)}`);
      await page.waitForFunction(() => document.querySelector('#ik-readout .settled-mark') !== null, null, { timeout: 5000 })
        .catch(() => {});
      const settledText = await text(page, '#ik-readout');
      check(settledText.includes('auf der Grenze – Rundung'), `settled mark in German: ${settledText}`);
      check(!/ would be | above | below /.test(settledText), `no English sentence in the German IK readout: ${settledText}`);
      await page.locator('.readouts').screenshot({ path: join(outDir, `${tag}-ik-settled-de.png`) });
      // The reduction: arm straight up, tool up, TCP on the waist axis.
      await moveToTyped(page, [0, 90, 0, 0, 0]);
      const reduction = await state(page);
      check(reduction.ik.kind === 'reduction' && reduction.ik.kind_task === 'REDUKTIONSLUESUNG', `reduction: ${JSON.stringify(reduction.ik)}`);
      await page.waitForFunction(() => document.querySelector('#ik-readout .note') !== null, null, { timeout: 5000 })
        .catch(() => {});
      const note = await text(page, '#ik-readout .note');
      check(note.includes('REDUKTIONSLUESUNG') && note.includes('REDUKTIONSLÖSUNG'), `spelling note: ${note}`);
      await page.locator('#ik-readout').screenshot({ path: join(outDir, `${tag}-ik-reduction-de.png`) });
      await page.click('[data-lang-set="en"]');
      assertNoProblems(page);
    }],

    [`${tag}_keyboard_positions_and_estop`, async () => {
      await reset(page);
      await page.click('[data-mode="xyz"]');
      const before = await state(page);
      await page.keyboard.press('w'); // +Y
      const moved = await waitIdle(page);
      check(Math.abs(moved.tcp_mm[1] - before.tcp_mm[1] - 10) < 1e-6, `key w should jog +Y 10 mm: ${moved.tcp_mm}`);
      await page.keyboard.press('Shift+Digit1'); // J1 −
      const j1 = await waitIdle(page);
      assertClose(j1.joints_deg[0], moved.joints_deg[0] - 10, 'Shift+1 jogs J1 by −10°');
      // Typing in an input must not jog.
      await page.click('#position-name');
      await page.keyboard.type('wasd1');
      check(!(await state(page)).moving, 'typing a name must not jog');
      await page.fill('#position-name', 'P1');
      await page.click('[data-action="store"]');
      check((await state(page)).positions.some((p) => p.name === 'P1'), 'P1 stored');
      // Taught positions survive a reload of the page (localStorage).
      await page.reload({ waitUntil: 'load' });
      await page.waitForFunction(() => window.teachbox && typeof window.rm501FirstFrameMs === 'number', null, { timeout: 60_000 });
      const restored = (await state(page)).positions.find((p) => p.name === 'P1');
      check(restored, 'P1 restored after a reload');
      assertClose(restored.joints_deg, j1.joints_deg, 'restored P1');
      await page.click('[data-action="home"]');
      await waitIdle(page);
      await page.click('[data-goto="P1"]');
      const back = await waitIdle(page);
      assertClose(back.joints_deg, j1.joints_deg, 'go to P1');
      await page.click('[data-delete="P1"]');
      check(!(await state(page)).positions.some((p) => p.name === 'P1'), 'P1 deleted');
      // "home" is built in: it can be gone to, but has no delete button and can't be stored over.
      check(await page.locator('[data-goto="home"]').count() === 1, 'home is listed with Go to');
      check(await page.locator('[data-delete="home"]').count() === 0, 'home has no delete button');
      check((await page.evaluate(() => window.teachbox.store('home'))) !== null, 'storing over home is refused');
      check((await page.evaluate(() => window.teachbox.delete('home'))) !== null, 'deleting home is refused');
      await page.evaluate(() => window.teachbox.clearMessage());
      // Storing needs the arm at rest: the button is disabled during a move, the call refused.
      await page.click('[data-step="50"]');
      await page.click('[data-mode="joint"]');
      await page.click('[data-jog="j1+"]');
      const midMove = await page.evaluate(() => window.teachbox.store('mid-move'));
      check(midMove !== null && /rest/.test(midMove), `store during a move is refused: ${midMove}`);
      await page.waitForFunction(() => document.querySelector('[data-action="store"]').disabled, null, { timeout: 5000 })
        .catch(() => {});
      check(await page.locator('[data-action="store"]').isDisabled(), 'Store button disabled while moving');
      await waitIdle(page);
      await page.waitForFunction(() => !document.querySelector('[data-action="store"]').disabled, null, { timeout: 5000 })
        .catch(() => {});
      check(await page.locator('[data-action="store"]').isEnabled(), 'Store button enabled again at rest');
      check(!(await state(page)).positions.some((p) => p.name === 'mid-move'), 'nothing stored during the move');
      await page.click('[data-action="home"]');
      await waitIdle(page);
      await page.click('[data-step="10"]');
      // Emergency stop mid-move (button), then Space.
      await page.click('[data-step="50"]');
      await page.click('[data-mode="joint"]');
      await page.click('[data-jog="j1+"]');
      await page.waitForTimeout(150);
      await page.click('[data-action="stop"]');
      const stopped = await state(page);
      check(!stopped.moving && stopped.message !== null, `E-stop halts at once: moving ${stopped.moving}, ${stopped.message}`);
      await page.waitForTimeout(200);
      assertClose((await state(page)).joints_deg, stopped.joints_deg, 'stays after E-stop');
      await page.click('[data-jog="j1-"]');
      await page.waitForTimeout(100);
      await page.keyboard.press('Space');
      check(!(await state(page)).moving, 'Space stops');
      assertNoProblems(page);
    }],

    // (The restore of positions an older page saved, its old "home" included, is
    // program.test.mjs's positions_of_the_older_page_come_back_numbered: home is built in now.)

    [`${tag}_tablet_layout`, async () => {
      const german = new URL(backend.url);
      german.searchParams.set('lang', 'de');
      const tablet = await openPage(browser, german.href, { viewport: TABLET });
      check((await state(tablet)).lang === 'de', '?lang=de sets the core language');
      await tablet.click('[data-mode="xyz"]');
      await tablet.click('[data-jog="y+"]');
      await waitIdle(tablet);
      const box = await tablet.locator('#scene').boundingBox();
      check(box.width > 700, `scene should span the tablet width, is ${box.width}px`);
      const overflow = await tablet.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
      check(overflow <= 0, `no horizontal scrolling on the tablet (${overflow}px too wide)`);
      await screenshot(tablet, `${tag}-tablet.png`);
      await tablet.waitForFunction(() => document.querySelector('#ik-readout .projection') !== null, null, { timeout: 5000 })
        .catch(() => {});
      const ik = await text(tablet, '#ik-readout');
      check(ik.includes('EINE_LOESUNG') && ik.includes('eine Lösung') && ik.includes('TCP verschoben um'), `German IK readout: ${ik}`);
      await tablet.locator('section.ik').screenshot({ path: join(outDir, `${tag}-tablet-ik.png`) });
      await tablet.screenshot({ path: join(outDir, `${tag}-tablet-full.png`), fullPage: true });
      assertNoProblems(tablet);
      await tablet.close();
    }],

    [`${tag}_a_tall_pose_stays_in_view_until_the_user_zooms`, async () => {
      // The arm stretched straight up (J2 at its maximum, J4 up): the camera backs off until
      // the TCP and the whole arm are in the view; a zoom by hand is the user's and stays.
      const fresh = await openPage(browser, backend.url, { viewport: { width: 1280, height: 640 } });
      try {
        const size = await fresh.evaluate(() => {
          const canvas = document.querySelector('#scene');
          return [canvas.width, canvas.height];
        });
        const inView = (px) => px && px[0] >= 0 && px[1] >= 0 && px[0] <= size[0] && px[1] <= size[1];
        const home = await state(fresh);
        await fresh.evaluate(() => window.teachbox.moveToJoints([0, 100, 0, 90, 0]));
        await waitIdle(fresh);
        await fresh.waitForFunction(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => resolve(true)))));
        const tall = await state(fresh);
        check(inView(tall.overlay.tcp_px), `the TCP of the tall pose is in view: ${tall.overlay.tcp_px} in ${size}`);
        check(tall.overlay.tcp_px[1] >= 0.04 * size[1], `with a margin at the top: ${tall.overlay.tcp_px}`);
        // Back home the camera comes back to the preset's distance: the TCP where it was at load.
        await fresh.evaluate(() => window.teachbox.home());
        await waitIdle(fresh);
        await fresh.waitForFunction((expected) => {
          const px = window.teachbox.state().overlay.tcp_px;
          return px && Math.abs(px[0] - expected[0]) < 1 && Math.abs(px[1] - expected[1]) < 1;
        }, home.overlay.tcp_px, { timeout: 20_000, polling: 'raf' })
          .catch(() => { throw new Error(`the camera did not come back: TCP at ${home.overlay.tcp_px} at load`); });
        // Zoomed in by hand: the camera stays where the user put it, and the tall arm leaves it.
        const box = await fresh.locator('#scene').boundingBox();
        await fresh.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
        for (let i = 0; i < 6; i += 1) await fresh.mouse.wheel(0, -400);
        await fresh.waitForTimeout(300);
        await fresh.evaluate(() => window.teachbox.moveToJoints([0, 100, 0, 90, 0]));
        await waitIdle(fresh);
        await fresh.waitForFunction(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(() => resolve(true)))));
        const after = (await state(fresh)).overlay.tcp_px;
        check(!inView(after), `after a zoom by hand the camera did not back off: TCP at ${after} in ${size}`);
        assertNoProblems(fresh);
      } finally {
        await fresh.close();
      }
    }],

    [`${tag}_frame_times_while_jogging`, async () => {
      const fresh = await openPage(browser, backend.url, { viewport: LAPTOP });
      await fresh.evaluate(() => window.teachbox.setOverride(30));
      await fresh.click('[data-step="50"]');
      // Measure the move only, not the page's first frames (pipeline and shader set-up).
      await fresh.evaluate(() => window.teachbox.resetFrameStats());
      await fresh.click('[data-jog="j1+"]');
      const s = await state(fresh);
      check(s.moving, 'long move started');
      // Page-side cost per frame: rAF rate and the time of one state() call while moving.
      const page_side = await fresh.evaluate(() => new Promise((resolve) => {
        let frames = 0;
        const started = performance.now();
        const tick = () => {
          frames += 1;
          if (performance.now() - started < 1500) requestAnimationFrame(tick);
          else {
            const t0 = performance.now();
            for (let i = 0; i < 20; i += 1) window.teachbox.state();
            resolve({ fps: frames / ((performance.now() - started) / 1000), stateMs: (performance.now() - t0) / 20 });
          }
        };
        requestAnimationFrame(tick);
      }));
      measurements.push(`${tag}: ${page_side.fps.toFixed(1)} frames/s while jogging (headless SwiftShader), state() ${page_side.stateMs.toFixed(2)} ms`);
      await waitIdle(fresh);
      const stats = await fresh.evaluate(() => window.teachbox.frameStats());
      check(stats.frames > 10, `frames recorded: ${JSON.stringify(stats)}`);
      measurements.push(`${tag}: frame() CPU time while a jog animates: median ${stats.median_ms.toFixed(2)} ms, ` +
        `p99 ${stats.p99_ms.toFixed(2)} ms, max ${stats.max_ms.toFixed(2)} ms over ${stats.frames} frames ` +
        `(move ${s.plan.duration_secs.toFixed(2)} s); of that the core + scene update: median ` +
        `${stats.update_median_ms.toFixed(3)} ms, p99 ${stats.update_p99_ms.toFixed(3)} ms; GPU encode/submit/present: ` +
        `median ${stats.draw_median_ms.toFixed(2)} ms, p99 ${stats.draw_p99_ms.toFixed(2)} ms`);
      // The typical frame's core + scene update must sit far inside the 2 ms budget. Its worst frame is
      // only reported: with ~40 frames the "p99" is the single slowest, and on 2 busy cores (SwiftShader
      // rasterises beside the page) one preempted frame can take a few ms.
      check(stats.update_median_ms <= 0.5, `core + scene update, median within a quarter of the 2 ms budget: ${JSON.stringify(stats)}`);
      assertNoProblems(fresh);
      await fresh.close();
      await page?.close();
    }],
  ];
}

async function main() {
  const browser = await launchChromium();
  // A browser without --enable-unsafe-webgpu: navigator.gpu gives no adapter, the loader must
  // fall back to the WebGL2 bundle by itself.
  const noWebgpu = await chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: CHROMIUM_ARGS.filter((arg) => arg !== '--enable-unsafe-webgpu'),
  });
  const tests = [
    ...BACKENDS.flatMap((backend) => backendTests(browser, backend).filter(([name]) => !QUICK
      || (backend.name === 'webgl2' ? QUICK_WEBGL2.some((part) => name.endsWith(part)) : !QUICK_SKIP.some((part) => name.endsWith(part))))),
    ['loader_falls_back_to_webgl2_without_webgpu', async () => {
      const page = await openPage(noWebgpu, url, { viewport: LAPTOP });
      const s = await state(page);
      check(s.backend === 'webgl2', `backend ${s.backend} in a browser without WebGPU`);
      await page.click('[data-jog="j1+"]');
      check((await state(page)).moving, 'jog works on the fallback');
      assertNoProblems(page);
      await page.close();
    }],
  ];
  console.log(`screenshots go to ${outDir}`);
  try {
    await runTests(tests, { timeoutMs: 180_000 });
  } finally {
    await noWebgpu.close();
    await browser.close();
  }
}

main().catch((error) => {
  console.error(error);
  process.exitCode = 1;
});
