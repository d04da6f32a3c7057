// End-to-end tests of the page's teach-in parts (`web/`, the "Teach-in" card and the pendant's
// gripper and pose keys) against the served `dist/`: a document opened through the file picker
// and run to its end, its final joints compared with the CLI (`rm501 run`) on the same file; a
// program edit with an error (shown at the line, nothing changed); undo and redo (buttons and
// keys); positions saved by the older page (`rm501.positions.v1`) taken over with numbers; the
// gripper buttons; the pose keys through the jog buttons' code path; save, export and a bad file;
// screenshots at 1280×800 and 820×1180 in German and English.
//
// Environment: RM501_URL (the site), RM501_OUT (screenshots; default tests/e2e/out), RM501_SHOTS
// (a second copy of the layout screenshots, e.g. /tmp/shots), RM501_CLI (a built `rm501`; else it
// is built with `cargo build -p rm501-cli`, CARGO_TARGET_DIR honoured: lib/harness.mjs `cliPath`).
// Prints `test result: ok. N passed; M failed` (libtest style) for `cargo xtask test --e2e`.

import { execFile } from 'node:child_process';
import { copyFileSync, mkdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { check, launchChromium, runTests, site } from './smoke.mjs';
import { CORE_TOLERANCE, assertClose, assertNoProblems, cliPath, openPage, state, waitIdle } from './lib/harness.mjs';

const { url, outDir } = site();
const shotsDir = process.env.RM501_SHOTS ?? null;
const FIXTURE = join(import.meta.dirname, 'fixtures', 'pick-place.json');
const FIXTURE_DOC = JSON.parse(readFileSync(FIXTURE, 'utf8'));
const HOME_DEG = [0, 60, -60, -60, 0];
const LAPTOP_1280 = { width: 1280, height: 800 };
const TABLET_820 = { width: 820, height: 1180 };

// ---------------------------------------------------------------------------------------------
// The CLI's run of the same file: started at once, awaited by the test.

/**
 * `rm501 run --file=<file>` with the harness's CLI (`cliPath()`: RM501_CLI, else built with
 * `cargo build -p rm501-cli`): `{ final_deg, out }`, or `{ error }` — when the CLI cannot be
 * built or found, refuses the file, or prints no final joints. An error fails the comparison
 * (the page ran the same file); it is never skipped.
 */
function cliRun(file) {
  let cli;
  try {
    cli = cliPath();
  } catch (error) {
    return Promise.resolve({ error: `no CLI to compare with: ${error.message}` });
  }
  const args = ['run', `--file=${file}`];
  return new Promise((resolve) => {
    execFile(cli, args, { encoding: 'utf8', timeout: 120_000, maxBuffer: 64 << 20 }, (error, stdout, stderr) => {
      const command = `${cli} ${args.join(' ')}`;
      if (error) {
        resolve({ error: `${command} failed (exit ${error.code}): ${`${stdout ?? ''}${stderr ?? ''}`.slice(0, 800)}` });
        return;
      }
      try {
        const out = JSON.parse(stdout);
        if (Array.isArray(out.final_deg) && out.final_deg.length === 5) resolve({ final_deg: out.final_deg, out });
        else resolve({ error: `${command}: no final_deg of 5 numbers in ${stdout.slice(0, 400)}` });
      } catch (parse) {
        resolve({ error: `${command}: output is not JSON (${parse.message}): ${stdout.slice(0, 400)}` });
      }
    });
  });
}

// ---------------------------------------------------------------------------------------------
// Helpers

/**
 * Waits for `predicate(state)` in the page (polled each 20 ms). The page's CSP has no
 * 'unsafe-eval', so the page cannot compile the predicate's text itself: the DevTools protocol
 * compiles it once (evaluateHandle) and the poll calls it.
 */
async function waitState(page, predicate, arg, timeout = 10_000) {
  const compiled = await page.evaluateHandle(`(${predicate.toString()})`);
  try {
    await page.waitForFunction(([f, value]) => f(window.teachbox.state(), value), [compiled, arg], { timeout, polling: 20 });
  } finally {
    await compiled.dispose();
  }
}

/** Waits until the page's DOM satisfies `predicate` (a function run in the page). */
function waitDom(page, predicate, arg, timeout = 10_000) {
  return page.waitForFunction(predicate, arg, { timeout, polling: 50 });
}

/** Opens the fixture through the file picker (the real `<input type="file">`). */
async function openFixture(page) {
  await page.setInputFiles('#file-input', FIXTURE);
  await waitState(page, (s, n) => s.program.lines.length === n, FIXTURE_DOC.program.length);
  await waitDom(page, (n) => document.querySelectorAll('#program-lines .pline').length === n, FIXTURE_DOC.program.length);
}

/** The input of the program line numbered `line`. */
function lineInput(page, line) {
  return page.locator(`#program-lines .pline[data-line="${line}"] input`);
}

async function shot(page, name, options = {}) {
  const path = join(outDir, name);
  // SwiftShader draws a large WebGPU canvas slowly on a busy machine: give the shot time.
  await page.screenshot({ path, timeout: 120_000, ...options });
  if (shotsDir) {
    mkdirSync(shotsDir, { recursive: true });
    copyFileSync(path, join(shotsDir, name));
  }
  return path;
}

/** Opens the page with `init(arg)` run before its scripts on every load (storage set-up). */
async function openWithInit(browser, pageUrl, init, arg, viewport = LAPTOP_1280) {
  const context = await browser.newContext({ viewport });
  await context.addInitScript(init, arg);
  const page = await context.newPage();
  const problems = [];
  page.problems = problems;
  page.on('pageerror', (error) => problems.push(`pageerror: ${error.message}`));
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console.error: ${message.text()}`);
  });
  await page.goto(pageUrl, { waitUntil: 'load' });
  await page.waitForFunction(() => window.teachbox && typeof window.rm501FirstFrameMs === 'number', null, { timeout: 60_000 });
  return { context, page };
}

async function reload(page) {
  await page.reload({ waitUntil: 'load' });
  await page.waitForFunction(() => window.teachbox && typeof window.rm501FirstFrameMs === 'number', null, { timeout: 60_000 });
}

// ---------------------------------------------------------------------------------------------

async function main() {
  const cli = cliRun(FIXTURE);
  const browser = await launchChromium();
  let page;
  const tests = [
    ['file_picker_opens_a_document_and_it_runs_to_the_end', async () => {
      page = await openPage(browser, `${url}?lang=en`, { viewport: LAPTOP_1280 });
      await openFixture(page);
      const loaded = await state(page);
      check(loaded.positions.length === FIXTURE_DOC.positions.length, `positions loaded: ${JSON.stringify(loaded.positions)}`);
      check(loaded.positions.every((p, i) => p.number === FIXTURE_DOC.positions[i].number && p.name === FIXTURE_DOC.positions[i].name),
        `numbers and names as in the file: ${JSON.stringify(loaded.positions.map((p) => [p.number, p.name]))}`);
      check(loaded.program.lines.map((l) => l.text).join('|') === FIXTURE_DOC.program.join('|'), 'program lines as in the file');
      check(loaded.error === null, `opening the file left an error: ${loaded.error}`);
      await waitDom(page, () => document.querySelector('#file-note')?.textContent?.includes('pick-place.json'));
      // The table: numbered rows with names and Movemaster coordinates.
      const rows = await page.locator('#position-list tr[data-position]').allInnerTexts();
      check(rows.length === 5 && rows[1].includes('pick') && rows[4].startsWith('7'), `positions table: ${JSON.stringify(rows)}`);
      const pick = loaded.positions.find((p) => p.number === 2);
      check(rows[1].includes(pick.pose.x_mm.toFixed(1)), `x of position 2 with one decimal in ${rows[1]}`);
      // Run it: the current line is highlighted while it runs, then it finishes.
      await page.click('#program-panel [data-program="run"]');
      await waitState(page, (s) => s.program.status === 'running');
      await waitDom(page, () => document.querySelector('#program-lines .pline.current') !== null, null, 20_000);
      check(await page.locator('#program-panel [data-program="pause"]').isEnabled(), 'Pause is enabled while running');
      check(await page.locator('#program-panel [data-program="run"]').isDisabled(), 'Run is disabled while running');
      check(await page.locator('[data-action="undo"]').isDisabled(), 'Undo is disabled while running');
      // The loop counter of RC 40 shows while the loop runs.
      await waitDom(page, () => document.querySelector('#program-lines .pline[data-line="40"] .pline-badge')?.textContent?.includes('more'), null, 60_000);
      await shot(page, 'program-running-1280x800-en.png');
      await waitState(page, (s) => s.program.status === 'finished' || s.program.status === 'failed', null, 240_000);
      const done = await waitIdle(page);
      check(done.program.status === 'finished', `program ended ${done.program.status}: line ${done.program.error_line}: ${done.program.error}`);
      check(done.program.output.length === 3, `three WH reports (2 in the loop, 1 at the end): ${JSON.stringify(done.program.output)}`);
      await waitDom(page, () => document.querySelectorAll('#program-output li').length === 3);
      check(done.gripper === 'open', `GO last: ${done.gripper}`);
      const last = done.program.output[2];
      assertClose([last.pose.p_deg, last.pose.r_deg], [done.joints_deg[1] + done.joints_deg[2] + done.joints_deg[3], done.joints_deg[4]],
        'WH p = θ2+θ3+θ4, r = θ5', 1e-9);
      // The Movemaster readout beside the pose: x, y, z = TCP, p, r from the joints.
      const readout = await page.locator('#movemaster-table').innerText();
      check(readout.includes(done.tcp_mm[0].toFixed(2).replace('-', '−')), `Movemaster readout x: ${readout}`);
      // The CLI on the same file: a CLI that is missing or fails is a failure, not a skip.
      const core = await cli;
      check(!core.error, core.error);
      assertClose(done.joints_deg, core.final_deg, 'final joints: page vs rm501 run', CORE_TOLERANCE);
      check(JSON.stringify(core.out.output.map((w) => w.line)) === JSON.stringify(done.program.output.map((w) => w.line)),
        `the same WH lines: page ${JSON.stringify(done.program.output.map((w) => w.line))}, CLI ${JSON.stringify(core.out.output.map((w) => w.line))}`);
      check(core.out.gripper === done.gripper, `the same gripper: page ${done.gripper}, CLI ${core.out.gripper}`);
      console.log(`compared: page joints ${JSON.stringify(done.joints_deg)} = rm501 run final_deg within ${CORE_TOLERANCE}`);
      assertNoProblems(page);
    }],

    ['a_program_edit_with_an_error_shows_it_at_the_line_and_changes_nothing', async () => {
      await page.click('[data-action="home"]');
      await waitIdle(page);
      const before = await state(page);
      // A syntax error, checked as it is typed: the error at the line, with its column.
      const input = lineInput(page, 50);
      await input.click();
      // A correct line only typed is "not taken yet", not "errors"; Start waits for it too.
      await input.fill('MO 3');
      await waitDom(page, () => /^Not taken yet/.test(document.querySelector('#program-draft-text')?.textContent ?? '')
        && document.querySelector('#program-panel [data-program="run"]')?.disabled === true);
      await input.fill('MO x');
      await waitDom(page, () => {
        const box = document.querySelector('#program-lines .pline[data-line="50"] .pline-error');
        return box && !box.hidden && /column \d+/.test(box.textContent ?? '') && box.querySelector('mark')?.textContent === 'x';
      });
      // While the wrong line is only typed (not committed), Start already waits: it must not run
      // the old program with another line on screen; the note says it is not taken.
      await waitDom(page, () => document.querySelector('#program-panel [data-program="run"]')?.disabled === true
        && !document.querySelector('#program-draft')?.hidden);
      check(await page.locator('#pendant-program [data-program="go"]').isDisabled(), 'the pendant\'s ▶ waits too');
      await input.press('Enter');
      let after = await state(page);
      check(JSON.stringify(after.program.lines) === JSON.stringify(before.program.lines), 'a line with an error is not taken');
      check(after.undo_depth === before.undo_depth, `nothing to undo was added: ${before.undo_depth} → ${after.undo_depth}`);
      const shown = await page.locator('#program-lines .pline[data-line="50"] .pline-error').innerText();
      // The column of the field's own text ("MO x": x is its 4th character), not of "50 MO x".
      check(shown.includes('line 50, column 4'), `error at the line with its column in the field: ${shown}`);
      await waitDom(page, () => !document.querySelector('#program-draft')?.hidden);
      check(await page.locator('#program-draft').isVisible(), 'the draft says it is not taken');
      check(await page.locator('#program-panel [data-program="run"]').isDisabled(), 'Run waits for a correct program');
      await page.click('[data-edit="discard"]');
      await waitDom(page, () => document.querySelector('#program-lines .pline[data-line="50"] input')?.value === 'MO 2');
      // A structure error (a GT to a missing line): the core refuses the program, nothing changes.
      await lineInput(page, 150).fill('GT 999');
      await lineInput(page, 150).press('Enter');
      after = await state(page);
      check(after.error !== null && after.error.includes('999'), `the core's refusal names the target: ${after.error}`);
      check(JSON.stringify(after.program.lines) === JSON.stringify(before.program.lines), 'the refused program changed nothing');
      check(after.undo_depth === before.undo_depth, 'no undo step for a refused program');
      await waitDom(page, () => /999/.test(document.querySelector('#program-lines .pline[data-line="150"] .pline-error')?.textContent ?? ''));
      await shot(page, 'program-error-1280x800-en.png');
      // Undo first drops the edit not taken.
      await page.click('[data-action="undo"]');
      await waitDom(page, () => document.querySelector('#program-lines .pline[data-line="150"] input')?.value === 'MO 7');
      check((await state(page)).undo_depth === before.undo_depth, 'undo of an edit not taken leaves the core history alone');
      await page.evaluate(() => window.teachbox.clearMessage());
      assertNoProblems(page);
    }],

    ['undo_and_redo_of_program_edits_and_positions', async () => {
      const before = await state(page);
      // An edit taken: SP 9 → SP 5.
      await lineInput(page, 20).fill('SP 5');
      await lineInput(page, 20).press('Enter');
      let s = await state(page);
      check(s.program.lines[1].text === '20 SP 5', `edit taken: ${s.program.lines[1].text}`);
      check(s.undo_depth === before.undo_depth + 1 && s.redo_depth === 0, `one undo step: ${s.undo_depth}`);
      // Insert after the selected line, move it up (renumbered in tens, GT targets follow).
      await lineInput(page, 20).click();
      await page.click('[data-edit="insert"]');
      await waitDom(page, () => document.querySelector('#program-lines .pline[data-line="25"] input') === document.activeElement);
      await page.keyboard.type('GT 30');
      await page.keyboard.press('Enter');
      s = await state(page);
      check(s.program.lines.some((l) => l.text === '25 GT 30'), `inserted as 25: ${s.program.lines.map((l) => l.text)}`);
      // Enter went on to the line below.
      await waitDom(page, () => document.querySelector('#program-lines .pline[data-line="30"] input') === document.activeElement);
      // After the last line, Enter goes on to a new, empty line, which is not a program line.
      const last = s.program.lines.at(-1).line;
      await lineInput(page, last).click();
      await lineInput(page, last).press('Enter');
      await waitDom(page, (n) => {
        const input = document.activeElement;
        const row = input?.closest('.pline');
        return input instanceof HTMLInputElement && input.value === '' && row && Number(row.getAttribute('data-line')) > n;
      }, last);
      check((await state(page)).program.lines.length === s.program.lines.length, 'the empty line is not sent');
      check(await page.locator('#program-draft').isHidden(), 'an empty line waiting for its command is not an edit left untaken');
      // It is the selected one: "delete" drops it again.
      await page.click('[data-edit="delete"]');
      await waitDom(page, (n) => document.querySelectorAll('#program-lines .pline').length === n, s.program.lines.length);
      await lineInput(page, 25).click();
      await page.click('[data-edit="up"]');
      s = await state(page);
      const texts = s.program.lines.map((l) => l.text);
      check(texts[0] === '10 NT' && texts[1] === '20 GT 40' && texts[2] === '30 SP 5' && texts[3] === '40 MO 1,O',
        `moved up, renumbered in tens, the GT target follows its line: ${texts}`);
      await page.click('[data-edit="delete"]');
      s = await state(page);
      check(s.program.lines[1].text === '30 SP 5' && !s.program.lines.some((l) => l.text.includes('GT')), `deleted: ${s.program.lines.map((l) => l.text)}`);
      // Buttons: back three steps, forward one.
      const depth = s.undo_depth;
      for (let i = 0; i < 3; i += 1) await page.click('[data-action="undo"]');
      s = await state(page);
      check(s.undo_depth === depth - 3 && s.program.lines[1].text === '20 SP 5', `undone three: ${s.program.lines.map((l) => l.text)}`);
      await page.click('[data-action="redo"]');
      s = await state(page);
      check(s.program.lines.some((l) => l.text === '25 GT 30'), 'redo brings the inserted line back');
      // Keys, with the focus outside a text field: Ctrl+Z, Ctrl+Shift+Z.
      await page.locator('#teach-title').click();
      await page.keyboard.press('Control+z');
      s = await state(page);
      check(!s.program.lines.some((l) => l.text.includes('GT')), 'Ctrl+Z undoes');
      await page.keyboard.press('Control+Shift+z');
      s = await state(page);
      check(s.program.lines.some((l) => l.text === '25 GT 30'), 'Ctrl+Shift+Z redoes');
      // Ctrl+Z in a text field is the field's own undo, not the document's.
      const typing = await state(page);
      await lineInput(page, 30).click();
      await page.keyboard.press('Control+z');
      check((await state(page)).undo_depth === typing.undo_depth, 'Ctrl+Z while typing leaves the document alone');
      // Positions: delete, undo, rename, teach.
      await page.locator('#teach-title').click();
      await page.click('#position-list tr[data-position="7"] [data-delete]');
      check(!(await state(page)).positions.some((p) => p.number === 7), 'position 7 deleted');
      await page.keyboard.press('Control+z');
      check((await state(page)).positions.some((p) => p.number === 7), 'Ctrl+Z brings position 7 back');
      await page.click('#position-list tr[data-position="7"] [data-rename]');
      await page.keyboard.type('park');
      await page.keyboard.press('Enter');
      check((await state(page)).positions.find((p) => p.number === 7)?.name === 'park', 'renamed 7 to park');
      await waitDom(page, () => document.querySelector('#position-list tr[data-position="7"] .name')?.textContent === 'park');
      // Teach: store the present pose at the lowest free number (5) and add MO 5.
      await page.click('[data-action="home"]');
      await waitIdle(page);
      await lineInput(page, 180).click();
      await page.click('[data-edit="teach"]');
      s = await state(page);
      const taught = s.positions.find((p) => p.number === 5);
      check(taught, `teach stored position 5: ${JSON.stringify(s.positions.map((p) => p.number))}`);
      assertClose(taught.joints_deg, HOME_DEG, 'taught position 5 is the present pose');
      check(s.program.lines.at(-1).text === '190 MO 5', `teach added 190 MO 5: ${s.program.lines.at(-1).text}`);
      // "store as number": position 12 with a name.
      await page.fill('#position-name', 'spare');
      await page.fill('#position-number', '12');
      await page.click('[data-action="store"]');
      check((await state(page)).positions.some((p) => p.number === 12 && p.name === 'spare'), 'stored as number 12 "spare"');
      assertNoProblems(page);
    }],

    ['files_save_export_and_a_bad_file_changes_nothing', async () => {
      const before = await state(page);
      const [saved] = await Promise.all([page.waitForEvent('download'), page.click('[data-action="save-file"]')]);
      check(saved.suggestedFilename() === 'rm501-document.json', `save name: ${saved.suggestedFilename()}`);
      const json = readFileSync(await saved.path(), 'utf8');
      check(json === (await page.evaluate(() => window.teachbox.documentJson())), 'the saved file is documentJson()');
      const [listing] = await Promise.all([page.waitForEvent('download'), page.click('[data-action="export-listing"]')]);
      check(listing.suggestedFilename() === 'rm501-program.txt', `listing name: ${listing.suggestedFilename()}`);
      const text = readFileSync(await listing.path(), 'utf8');
      check(/^PD 1,/m.test(text) && /^10 NT$/m.test(text), `listing has PD lines and the program: ${text.slice(0, 200)}`);
      // A reach-over position cannot be written as PD: the export says so and downloads nothing.
      const defined = await page.evaluate(() => window.teachbox.definePositionAt(20, [0, 100, -10, 0, 0], 'over'));
      check(defined === null, `reach-over position defined: ${defined}`);
      const over = (await state(page)).positions.find((p) => p.number === 20);
      check(over?.reach_over === true, `position 20 is reach-over: ${JSON.stringify(over)}`);
      await waitDom(page, () => document.querySelector('#position-list tr[data-position="20"] .reach-over-mark') !== null);
      await page.click('[data-action="export-listing"]');
      await waitDom(page, () => document.querySelector('#file-note')?.dataset.kind === 'error');
      const note = await page.locator('#file-note').innerText();
      check(note.startsWith('No listing:'), `the listing's error is shown: ${note}`);
      await page.evaluate(() => window.teachbox.delete(20));
      // A bad file: nothing changes, the error is shown.
      const state1 = await state(page);
      await page.setInputFiles('#file-input', { name: 'broken.json', mimeType: 'application/json', buffer: Buffer.from('{"format": "rm501-teachbox-document", "version": 1, "tool_mm": 215, "positions": [], "program": ["10 MO"]}') });
      await waitDom(page, () => document.querySelector('#file-note')?.textContent?.includes('broken.json'));
      const after = await state(page);
      check(after.error !== null, 'the refusal is the status');
      check(JSON.stringify(after.positions) === JSON.stringify(state1.positions) && JSON.stringify(after.program.lines) === JSON.stringify(state1.program.lines),
        'a bad file changes nothing');
      check((await page.locator('#file-note').innerText()).includes('not opened'), 'the note says the file was not opened');
      check(before.positions.length > 0, 'positions were there');
      // A file dropped on the page opens like a picked one: the exported listing (no names).
      await page.evaluate(({ name, content }) => {
        const data = new DataTransfer();
        data.items.add(new File([content], name, { type: 'text/plain' }));
        for (const type of ['dragenter', 'dragover', 'drop']) {
          document.body.dispatchEvent(new DragEvent(type, { dataTransfer: data, bubbles: true, cancelable: true }));
        }
      }, { name: 'rm501-program.txt', content: text });
      await waitDom(page, () => document.querySelector('#file-note')?.textContent?.includes('rm501-program.txt'));
      const dropped = await state(page);
      check(dropped.error === null, `the dropped listing was refused: ${dropped.error}`);
      check(dropped.positions.length === state1.positions.length && dropped.positions.every((p) => p.name === null),
        `the listing's positions came back without names: ${JSON.stringify(dropped.positions.map((p) => [p.number, p.name]))}`);
      check(JSON.stringify(dropped.program.lines) === JSON.stringify(state1.program.lines), 'the listing has the same program');
      check(!(await page.evaluate(() => document.body.classList.contains('dropping'))), 'the drop overlay is gone');
      // Opening a file is one undo step: the names come back.
      await page.locator('#teach-title').click();
      await page.keyboard.press('Control+z');
      const undone = await state(page);
      check(JSON.stringify(undone.positions) === JSON.stringify(state1.positions), 'undo after opening a file restores the document');
      await page.evaluate(() => window.teachbox.clearMessage());
      assertNoProblems(page);
    }],

    ['gripper_buttons_and_pose_keys', async () => {
      await page.click('[data-gripper="closed"]');
      check((await state(page)).gripper === 'closed', 'Close → state().gripper closed');
      await waitDom(page, () => document.querySelector('[data-gripper="closed"]')?.getAttribute('aria-pressed') === 'true');
      await waitDom(page, () => document.querySelector('#gripper-state')?.textContent === 'closed', null, 10_000);
      await page.click('[data-gripper="open"]');
      check((await state(page)).gripper === 'open', 'Open → state().gripper open');
      // The pose keys go through the jog buttons' code path (click = one step, `jog("r+")`).
      await page.click('[data-action="home"]');
      await waitIdle(page);
      await page.click('[data-mode="xyz"]');
      await page.click('[data-step="10"]');
      const before = await state(page);
      await page.click('[data-jog="r+"]');
      const after = await waitIdle(page);
      check(after.error === null, `R+ refused: ${after.error}`);
      assertClose(after.joints_deg[4], before.joints_deg[4] + 10, 'R+ turns θ5 by one step');
      assertClose(after.tcp_mm, before.tcp_mm, 'R+ holds the TCP', 1e-6);
      await page.click('[data-jog="p-"]');
      const pitched = await waitIdle(page);
      check(pitched.error === null, `P− refused: ${pitched.error}`);
      const p = (j) => j[1] + j[2] + j[3];
      assertClose(p(pitched.joints_deg), p(after.joints_deg) - 10, 'P− lowers p by one step', 1e-6);
      assertClose(pitched.tcp_mm, after.tcp_mm, 'P− holds the TCP', 1e-6);
      await page.click('[data-jog="t+"]');
      const tooled = await waitIdle(page);
      check(tooled.error === null, `T+ refused: ${tooled.error}`);
      const moved = Math.hypot(...tooled.tcp_mm.map((v, i) => v - pitched.tcp_mm[i]));
      assertClose(moved, 10, 'T+ moves the TCP one step along a', 1e-6);
      await page.click('[data-action="home"]');
      await waitIdle(page);
      assertNoProblems(page);
    }],

    ['page_api_loads_steps_pauses_resumes_stops_grips_and_jogs', async () => {
      /** `window.teachbox[name](...args)` in the page. */
      const api = (name, ...args) => page.evaluate(([n, a]) => window.teachbox[n](...a), [name, args]);
      const documentOf = (s) => JSON.stringify({ positions: s.positions, lines: s.program.lines, tool: s.tool_mm, undo: s.undo_depth, redo: s.redo_depth });
      // From a known state, whatever the tests before left: no run, no edit draft, at home.
      await api('stopProgram');
      await page.evaluate(() => document.querySelector('[data-edit="discard"]')?.click());
      await api('home');
      await waitIdle(page);
      const before = await state(page);
      check(before.program.status !== 'running', `no program runs: ${before.program.status}`);
      // loadDocument: a bad file, a newer version and a listing that does not parse are refused
      // with the reason, and change nothing.
      const badFile = JSON.stringify({ format: 'rm501-teachbox-document', version: 1, tool_mm: 215, positions: [{ number: 0, name: null, joints_deg: HOME_DEG }], program: [] });
      const bad = await api('loadDocument', badFile);
      check(typeof bad === 'string' && bad.includes('positions[0].number') && bad.includes('1…629'), `a bad file is refused with its place: ${bad}`);
      check(documentOf(await state(page)) === documentOf(before), 'a bad file changed the document');
      const newer = await api('loadDocument', JSON.stringify({ format: 'rm501-teachbox-document', version: 7, tool_mm: 215, positions: [], program: [] }));
      check(typeof newer === 'string' && newer.includes('version 7') && newer.includes('newer'), `a newer version is refused by name: ${newer}`);
      check(documentOf(await state(page)) === documentOf(before), 'a newer file changed the document');
      const garbage = await api('loadDocument', 'PD 1,367.7,0.0,271.8,-60.0,0.0\n10 MOVE 1\n');
      check(typeof garbage === 'string' && garbage.includes('line 10'), `a listing that does not parse is refused at its line: ${garbage}`);
      check(documentOf(await state(page)) === documentOf(before), 'a bad listing changed the document');
      // programErrors: every error of a program at its line (setProgram's sentence names three),
      // and nothing changes.
      const errors = await api('programErrors', ['10 MO x', '20 GT 999', '30 XX', '40 MO 1', '50 MJ 1,2', '60 ED']);
      check(Array.isArray(errors) && errors.map((e) => e.line).join(',') === '10,20,30,50', `every error at its line: ${JSON.stringify(errors)}`);
      check(errors[0].column === 7 && /^line 10, column 7: /.test(errors[0].message), `the place in the message: ${errors[0].message}`);
      check(await api('programErrors', ['10 NT', '20 ED']) === null, 'a program that reads has none');
      check(documentOf(await state(page)) === documentOf(before), 'programErrors changed the document');
      // A listing that reads: slow joint moves to step, pause, resume and stop in.
      const listing = 'PD 1,367.7,0.0,271.8,-60.0,0.0\n10 SP 3\n20 MJ 20,0,0,0,0\n30 MJ -20,0,0,0,0\n40 MJ 20,0,0,0,0\n50 MO 1\n60 ED\n';
      check(await api('loadDocument', listing) === null, 'the listing loads');
      let s = await state(page);
      check(s.program.lines.map((l) => l.text).join('|') === '10 SP 3|20 MJ 20,0,0,0,0|30 MJ -20,0,0,0,0|40 MJ 20,0,0,0,0|50 MO 1|60 ED', `program: ${s.program.lines.map((l) => l.text)}`);
      check(s.positions.length === 1 && s.positions[0].number === 1 && s.positions[0].name === null, `positions: ${JSON.stringify(s.positions)}`);
      // stepLine: one line, then paused (SP takes no time; MJ moves and then pauses).
      check(await api('stepLine') === null, 'stepLine');
      s = await waitState(page, (t) => t.program.status === 'paused' && !t.moving).then(() => state(page));
      check(s.program.current_line === 10, `stepped line 10: ${s.program.current_line}`);
      check(await api('stepLine') === null, 'stepLine again');
      await waitState(page, (t) => t.program.status === 'paused' && t.program.current_line === 20 && !t.moving, null, 20_000);
      s = await state(page);
      assertClose(s.joints_deg[0], 20, 'after stepping line 20 θ1', 1e-9);
      check(typeof await api('pause') === 'string', 'pause while paused is refused');
      // resume, then pause while line 30 moves: it finishes, line 40 does not start.
      check(await api('resume') === null, 'resume');
      await waitState(page, (t) => t.program.status === 'running' && t.program.current_line === 30 && t.moving, null, 20_000);
      check(await api('pause') === null, 'pause');
      await waitState(page, (t) => t.program.status === 'paused' && !t.moving, null, 20_000);
      s = await state(page);
      check(s.program.current_line === 30, `paused after line 30: ${s.program.current_line}`);
      assertClose(s.joints_deg[0], 0, 'line 30 finished: θ1', 1e-9);
      // resume, then stopProgram while line 40 moves: the run ends, the move finishes, line 50 never runs.
      check(await api('resume') === null, 'resume again');
      await waitState(page, (t) => t.program.current_line === 40 && t.moving, null, 20_000);
      check(await api('stopProgram') === null, 'stopProgram');
      check((await state(page)).program.status === 'stopped', 'stopped at once');
      s = await waitIdle(page);
      check(s.program.status === 'stopped' && s.program.current_line === 40, `stopped at line 40: ${s.program.status} ${s.program.current_line}`);
      assertClose(s.joints_deg[0], 20, 'the running move finished: θ1', 1e-9);
      check(typeof await api('resume') === 'string', 'resume after a stop is refused');
      // gripper: closed, a bad word refused (nothing changes), open.
      check(await api('gripper', 'closed') === null, 'gripper("closed")');
      s = await waitState(page, (t) => t.gripper === 'closed' && t.gripper_opening === 0).then(() => state(page));
      check(typeof await api('gripper', 'half') === 'string' && (await state(page)).gripper === 'closed', 'gripper("half") is refused');
      check(await api('gripper', 'open') === null && (await state(page)).gripper === 'open', 'gripper("open")');
      // jog("p+"): one step of pitch with the TCP held.
      check(await api('setMode', 'xyz') === null && await api('setStep', 10) === null, 'XYZ mode, step 10');
      const pitch = (j) => j[1] + j[2] + j[3];
      const from = await waitIdle(page);
      check(await api('jog', 'p+') === null, 'jog("p+")');
      const to = await waitIdle(page);
      check(to.error === null, `p+ refused: ${to.error}`);
      assertClose(pitch(to.joints_deg), pitch(from.joints_deg) + 10, 'jog("p+") raises p by the step', 1e-6);
      assertClose(to.tcp_mm, from.tcp_mm, 'jog("p+") holds the TCP', 1e-6);
      check(typeof await api('jog', 'q+') === 'string', 'an unknown key is refused');
      // The page's buttons: Step, Resume, Pause, Stop.
      check(await api('home') === null, 'home');
      await waitIdle(page);
      await page.click('#program-panel [data-program="step"]');
      await waitState(page, (t) => t.program.status === 'paused' && t.program.current_line === 10 && !t.moving);
      check(await page.locator('#program-panel [data-program="resume"]').isEnabled() && await page.locator('#program-panel [data-program="pause"]').isDisabled(), 'paused: Resume on, Pause off');
      await page.click('#program-panel [data-program="step"]');
      await waitState(page, (t) => t.program.status === 'paused' && t.program.current_line === 20 && !t.moving, null, 20_000);
      assertClose((await state(page)).joints_deg[0], 20, 'the Step button ran line 20: θ1', 1e-9);
      // The pendant's own keys beside the view: its ▶ resumes a paused run.
      check(await page.locator('#pendant-program').isVisible(), 'the pendant shows the run keys with a program');
      check(await page.locator('#pendant-program [data-program="pause"]').isDisabled(), 'the pendant\'s Pause is off while paused');
      await page.click('#pendant-program [data-program="go"]');
      await waitState(page, (t) => t.program.status === 'running' && t.program.current_line === 30 && t.moving, null, 20_000);
      check(await page.locator('#pendant-program [data-program="pause"]').isEnabled(), 'the pendant\'s Pause is on while running');
      await waitDom(page, () => !document.querySelector('#program-panel [data-program="pause"]')?.disabled);
      await page.click('#program-panel [data-program="pause"]');
      await waitState(page, (t) => t.program.status === 'paused' && !t.moving, null, 20_000);
      check((await state(page)).program.current_line === 30, 'the Pause button paused after line 30');
      await waitDom(page, () => !document.querySelector('#program-panel [data-program="stop"]')?.disabled);
      await page.click('#program-panel [data-program="stop"]');
      s = await waitState(page, (t) => t.program.status === 'stopped').then(() => waitIdle(page));
      check(s.program.current_line === 30, `the Stop button ended the run at line 30: ${s.program.current_line}`);
      await waitDom(page, () => document.querySelector('#program-panel [data-program="stop"]')?.disabled && document.querySelector('#program-panel [data-program="resume"]')?.disabled);
      await api('setMode', 'joint');
      await api('clearMessage');
      assertNoProblems(page);
    }],

    ['positions_of_the_older_page_come_back_numbered', async () => {
      const old = [
        { name: 'P1', joints_deg: [10, 50, -60, -60, 0] },
        { name: 'home', joints_deg: HOME_DEG },
        { name: 'place it', joints_deg: [-20, 40, -50, -70, 30] },
        { name: 'bad', joints_deg: [0, 0, 10, 0, 0] },
      ];
      // Written before the page's scripts run; on the second load the old key gets another entry,
      // which must not be read again (the document key exists by then).
      const { context, page: fresh } = await openWithInit(browser, `${url}?lang=de`, (positions) => {
        const loads = Number(sessionStorage.getItem('e2e.loads') ?? '0') + 1;
        sessionStorage.setItem('e2e.loads', String(loads));
        const list = loads === 1 ? positions : [...positions, { name: 'late', joints_deg: [0, 60, -60, -60, 0] }];
        localStorage.setItem('rm501.positions.v1', JSON.stringify(list));
      }, old);
      let s = await state(fresh);
      const names = s.positions.map((p) => [p.number, p.name]);
      check(JSON.stringify(names) === JSON.stringify([[1, 'P1'], [2, 'place it']]), `restored, numbered: ${JSON.stringify(names)}`);
      assertClose(s.positions[0].joints_deg, old[0].joints_deg, 'P1 restored without loss');
      assertClose(s.positions[1].joints_deg, old[2].joints_deg, '"place it" restored without loss');
      check(s.error === null && s.message === null, `no message after restoring: ${s.error ?? s.message}`);
      const aside = await fresh.evaluate(() => JSON.parse(localStorage.getItem('rm501.positions.v1.unrestored') ?? '[]'));
      check(aside.length === 1 && aside[0].name === 'bad', `the refused one is kept aside: ${JSON.stringify(aside)}`);
      await waitDom(fresh, () => document.querySelectorAll('#position-list tr[data-position]').length === 2);
      const rows = await fresh.locator('#position-list tr[data-position]').allInnerTexts();
      check(rows[0].startsWith('1') && rows[0].includes('P1') && rows[1].startsWith('2') && rows[1].includes('place it'), `table: ${JSON.stringify(rows)}`);
      await waitDom(fresh, () => /2 Positionen/.test(document.querySelector('#file-note')?.textContent ?? ''));
      await fresh.locator('#positions-panel').scrollIntoViewIfNeeded();
      await shot(fresh, 'positions-migrated-1280x800-de.png');
      // From now on the whole document is kept under the new key; the old key stays as it was.
      await waitDom(fresh, () => localStorage.getItem('rm501.document.v1') !== null);
      const doc = JSON.parse(await fresh.evaluate(() => localStorage.getItem('rm501.document.v1')));
      check(doc.format === 'rm501-teachbox-document' && doc.positions.length === 2, `document saved: ${JSON.stringify(doc)}`);
      check(JSON.parse(await fresh.evaluate(() => localStorage.getItem('rm501.positions.v1'))).length === 4, 'the old key is left in place');
      // A change is saved, and a reload restores the document, not the old key.
      await fresh.evaluate(() => window.teachbox.setProgram(['10 MO 1', '20 MO 2']));
      await waitDom(fresh, () => (localStorage.getItem('rm501.document.v1') ?? '').includes('20 MO 2'));
      await reload(fresh);
      s = await state(fresh);
      check(JSON.stringify(s.positions.map((p) => p.name)) === JSON.stringify(['P1', 'place it']), `after reload: ${JSON.stringify(s.positions.map((p) => p.name))}`);
      check(s.program.lines.map((l) => l.text).join('|') === '10 MO 1|20 MO 2', 'the program survives a reload');
      check(JSON.parse(await fresh.evaluate(() => localStorage.getItem('rm501.positions.v1'))).length === 5, 'the old key (rewritten by the test) is still there, unread');
      // A full storage does not break the page: a note, and the page goes on.
      await fresh.evaluate(() => {
        Storage.prototype.setItem = () => { throw new DOMException('quota exceeded', 'QuotaExceededError'); };
        window.teachbox.setProgram(['10 MO 2']);
      });
      await waitDom(fresh, () => document.querySelector('#file-note')?.dataset.kind === 'error');
      check((await fresh.locator('#file-note').innerText()).includes('localStorage'), 'storage failure is said');
      await fresh.click('[data-jog="j1+"]');
      check((await state(fresh)).moving, 'the pendant still works');
      assertNoProblems(fresh);
      await context.close();
    }],

    ['layout_screenshots_with_a_program', async () => {
      // RM501_E2E_QUICK=1 (CI): the tablet in German only (the narrowest layout, the longer words).
      const quick = Boolean(process.env.RM501_E2E_QUICK);
      for (const [viewport, size] of quick ? [[TABLET_820, '820x1180']] : [[LAPTOP_1280, '1280x800'], [TABLET_820, '820x1180']]) {
        for (const language of quick ? ['de'] : ['de', 'en']) {
          const view = await openPage(browser, `${url}?lang=${language}`, { viewport });
          await view.setInputFiles('#file-input', FIXTURE);
          await waitState(view, (s, n) => s.program.lines.length === n, FIXTURE_DOC.program.length);
          // Mid-run at line 50 … so the current line, a loop counter and WH output show.
          await view.click('#program-panel [data-program="run"]');
          await waitState(view, (s) => s.program.output.length >= 1 || s.program.status === 'finished', null, 120_000);
          await view.click('#program-panel [data-program="pause"]');
          await waitIdle(view);
          // The XYZ pad with the pose keys (P, R, TOOL) for the pendant's picture.
          await view.click('[data-mode="xyz"]');
          await view.evaluate(() => window.scrollTo(0, 0));
          await view.waitForTimeout(300);
          const overflow = await view.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
          check(overflow <= 0, `${size} ${language}: no horizontal scrolling (${overflow}px too wide)`);
          // Nothing in the pendant and the teach card spills out of its box.
          const spill = await view.evaluate(() => {
            const out = [];
            for (const box of document.querySelectorAll('.pendant, .teach, .readouts')) {
              const r = box.getBoundingClientRect();
              for (const child of box.querySelectorAll('button, input, table, .pline')) {
                const c = child.getBoundingClientRect();
                if (c.width > 0 && (c.right > r.right + 1 || c.left < r.left - 1)) out.push(`${child.tagName}.${child.className} ${child.textContent?.slice(0, 20)}`);
              }
            }
            return out;
          });
          check(spill.length === 0, `${size} ${language}: elements outside their card: ${spill.slice(0, 5).join('; ')}`);
          await shot(view, `page-${size}-${language}.png`);
          await view.locator('#teach').scrollIntoViewIfNeeded();
          await shot(view, `page-${size}-${language}-teach-in-view.png`);
          await shot(view, `page-${size}-${language}-full.png`, { fullPage: true });
          await view.locator('#teach').screenshot({ path: join(outDir, `teach-${size}-${language}.png`), timeout: 120_000 });
          if (shotsDir) copyFileSync(join(outDir, `teach-${size}-${language}.png`), join(shotsDir, `teach-${size}-${language}.png`));
          await view.locator('.pendant').screenshot({ path: join(outDir, `pendant-${size}-${language}.png`), timeout: 120_000 });
          if (shotsDir) copyFileSync(join(outDir, `pendant-${size}-${language}.png`), join(shotsDir, `pendant-${size}-${language}.png`));
          // Every button has an accessible name.
          const unnamed = await view.evaluate(() => [...document.querySelectorAll('button')]
            .filter((b) => !(b.getAttribute('aria-label') || b.textContent?.trim() || b.title))
            .map((b) => b.outerHTML.slice(0, 80)));
          check(unnamed.length === 0, `buttons without a name: ${unnamed.join(' ')}`);
          assertNoProblems(view);
          await view.close();
        }
      }
    }],
  ];
  console.log(`screenshots go to ${outDir}${shotsDir ? ` and ${shotsDir}` : ''}`);
  // RM501_ONLY=<part of a name> runs the tests whose names contain it (the later ones need the
  // first one's page: it always runs).
  const only = process.env.RM501_ONLY;
  const chosen = only ? tests.filter(([name], i) => i === 0 || name.includes(only)) : tests;
  try {
    await runTests(chosen, { timeoutMs: 900_000 });
  } finally {
    await page?.close();
    await browser.close();
  }
}

main().catch((error) => {
  console.error(error);
  process.exitCode = 1;
});
