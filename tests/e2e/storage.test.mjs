// End-to-end tests of the page's storage (web/storage.js, docs/STORAGE.md; issue 10 §3 "Never lose
// a student's work") against the served `dist/`: a reload keeps 150 and 629 positions, a saved
// "home" and the program; two tabs (two pages of one browser context) changing positions and the
// program at the same time merge, say so and keep the replaced version aside, and the other tab
// updates without a reload — not while a move or a program runs there; a full localStorage is said,
// the page goes on in memory, offers a download and saves once there is room; a blocked one works in
// memory and says so once; corrupt or foreign data is kept aside, every copy under its own key, and
// named; data too big to be kept aside is not written over (read-only); every write is a whole
// document; the page's keys start with `rm501`.
//
// A tab whose frames stand still (a background tab) is made with `stallFrames`: the page saves and
// takes other tabs' changes at its frames, so changes made there meet another tab's write only
// when its frames run again — the "same time" of two students, made exact.
//
// Environment: RM501_URL (the site), RM501_ONLY (run the tests whose names contain it).
// Prints `test result: ok. N passed; M failed` (libtest style) for `cargo xtask test --e2e`.

import { readFileSync } from 'node:fs';
import { check, launchChromium, runTests, site } from './smoke.mjs';
import { LAPTOP, assertClose, assertNoProblems, waitIdle } from './lib/harness.mjs';

const { url } = site();
const DOC = 'rm501.document.v1';
const UNRESTORED = `${DOC}.unrestored`;
const CONFLICT = `${DOC}.conflict`;
const HOME_DEG = [0, 60, -60, -60, 0];

/** Five joint angles within the ranges, different for each `i`. */
function joints(i, salt = 0) {
  return [((i * 7 + salt * 13) % 280) - 140, 20 + ((i + salt) % 70), -10 - ((i * 3) % 70), -80 + ((i * 5 + salt) % 160), ((i * 11) % 340) - 170];
}

/** A document of the core's format. */
function documentText(positions, program = [], tool = 215) {
  return JSON.stringify({ format: 'rm501-teachbox-document', version: 1, tool_mm: tool, positions, program });
}

// ---------------------------------------------------------------------------------------------
// Pages

/** The contexts the running test opened (closed after it, passed or failed). */
const openContexts = [];

/** A fresh browser context (its own localStorage), with `init(arg)` before the page's scripts on every load. */
async function newContext(browser, init = null, arg = null) {
  const context = await browser.newContext({ viewport: LAPTOP, acceptDownloads: true });
  openContexts.push(context);
  // A tab of an origin whose storage holds megabytes opens slowly on a busy 2-core CI machine
  // (one such load took over 30 s, Playwright's default).
  context.setDefaultNavigationTimeout(90_000);
  if (init) await context.addInitScript(init, arg);
  return context;
}

async function waitLoaded(page) {
  await page.waitForFunction(() => window.teachbox && typeof window.rm501FirstFrameMs === 'number' && window.rm501Storage, null, { timeout: 60_000 });
}

/** A page (a tab) of `context` with an error log (`page.problems`), loaded and drawing. */
async function openTab(context, lang = 'de', query = '') {
  const page = await context.newPage();
  const problems = [];
  page.problems = problems;
  page.on('pageerror', (error) => problems.push(`pageerror: ${error.message}`));
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console.error: ${message.text()}`);
  });
  page.on('response', (response) => {
    if (response.status() >= 400) problems.push(`HTTP ${response.status()}: ${response.url()}`);
  });
  await page.goto(`${url}?lang=${lang}${query}`, { waitUntil: 'load' });
  await waitLoaded(page);
  return page;
}

async function reload(page) {
  await page.reload({ waitUntil: 'load' });
  await waitLoaded(page);
}

/** Waits until `predicate(arg)` holds in the page. */
function waitFor(page, predicate, arg, timeout = 15_000) {
  return page.waitForFunction(predicate, arg, { timeout, polling: 20 });
}

/** Runs `fn(handle, arg)` in the page (`window.teachbox`). */
function call(page, fn, arg) {
  return page.evaluate(([source, value]) => new Function('h', 'arg', `return (${source})(h, arg);`)(window.teachbox, value), [fn.toString(), arg]);
}

/** The stored document (parsed), or `null`. */
async function storedDoc(page) {
  const raw = await page.evaluate((key) => localStorage.getItem(key), DOC);
  return raw === null ? null : JSON.parse(raw);
}

/** `[number, name]` of the handle's positions. */
async function positionList(page) {
  return call(page, (h) => h.state().positions.map((p) => [p.number, p.name]));
}

/** What the store said: `[{code, text, kind}]`. */
function messages(page) {
  return page.evaluate(() => window.rm501Storage.messages);
}

/** The codes the store said. */
async function codes(page) {
  return (await messages(page)).map((m) => m.code);
}

/** Waits until the store said `code`; returns that message. */
async function waitMessage(page, code, timeout = 15_000) {
  await waitFor(page, (c) => window.rm501Storage.messages.some((m) => m.code === c), code, timeout);
  return (await messages(page)).findLast((m) => m.code === code);
}

/** Waits until the handle has position `number` (with angles `deg`, when given). */
function waitPosition(page, number, deg = null, timeout = 15_000) {
  return waitFor(page, ([n, d]) => window.teachbox.state().positions.some((p) => p.number === n
    && (d === null || p.joints_deg.every((v, i) => Math.abs(v - d[i]) < 1e-9))), [number, deg], timeout);
}

/** Waits until the stored document has position `number` (with angles `deg`, when given). */
function waitStored(page, number, deg = null, timeout = 15_000) {
  return waitFor(page, ([key, n, d]) => {
    try {
      const doc = JSON.parse(localStorage.getItem(key) ?? 'null');
      return doc?.positions?.some((p) => p.number === n && (d === null || p.joints_deg.every((v, i) => Math.abs(v - d[i]) < 1e-9)));
    } catch {
      return false;
    }
  }, [DOC, number, deg], timeout);
}

/**
 * Stops the page's frames (as in a background tab): `requestAnimationFrame` holds its callbacks
 * until `releaseFrames`. The store saves and takes other tabs' changes only at frames.
 */
async function stallFrames(page) {
  await page.evaluate(() => {
    const raf = window.requestAnimationFrame.bind(window);
    const held = [];
    window.e2eReleaseFrames = () => {
      window.requestAnimationFrame = raf;
      for (const callback of held.splice(0)) raf(callback);
    };
    window.e2eFramesStand = false;
    window.requestAnimationFrame = (callback) => {
      held.push(callback);
      window.e2eFramesStand = true;
      return 0;
    };
  });
  // The frame already asked for runs once more (saving what changed before), then the loop stands.
  await page.waitForFunction(() => window.e2eFramesStand, null, { timeout: 30_000, polling: 20 });
}

async function releaseFrames(page) {
  await page.evaluate(() => window.e2eReleaseFrames());
}

/** Fills localStorage up to its quota with keys `e2e-filler.N` (the test's, not the page's). */
function fillQuota(page) {
  return page.evaluate(() => {
    let size = 1 << 21;
    let n = 0;
    while (size >= 1) {
      try {
        localStorage.setItem(`e2e-filler.${n}`, 'f'.repeat(size));
        n += 1;
      } catch {
        size = Math.floor(size / 2);
      }
    }
    return n;
  });
}

function freeQuota(page) {
  return page.evaluate(() => {
    for (const key of Object.keys(localStorage)) if (key.startsWith('e2e-filler.')) localStorage.removeItem(key);
  });
}

function storageKeys(page) {
  return page.evaluate(() => Object.keys(localStorage).sort());
}

// ---------------------------------------------------------------------------------------------

async function main() {
  const browser = await launchChromium();
  const tests = [
    ['reload_keeps_150_and_629_positions_a_saved_home_and_the_program', async () => {
      const context = await newContext(browser);
      const page = await openTab(context);
      // 150 positions through the handle, one by one (each a change the store saves).
      const refused = await call(page, (h, list) => list.map(([n, deg]) => h.definePositionAt(n, deg, n % 3 ? `P${n}` : null)).filter((r) => r !== null),
        Array.from({ length: 150 }, (_, i) => [i + 1, joints(i + 1)]));
      check(refused.length === 0, `positions defined: ${refused[0]}`);
      await call(page, (h) => h.setProgram(['10 MO 1', '20 MO 150', '30 ED']));
      await waitFor(page, (key) => (JSON.parse(localStorage.getItem(key) ?? '{}').positions ?? []).length === 150 && localStorage.getItem(key).includes('20 MO 150'), DOC);
      await reload(page);
      let s = await call(page, (h) => h.state());
      check(s.positions.length === 150, `after a reload: ${s.positions.length} positions, not 150`);
      s.positions.forEach((p, i) => {
        check(p.number === i + 1 && p.name === ((i + 1) % 3 ? `P${i + 1}` : null), `position ${i + 1}: ${JSON.stringify([p.number, p.name])}`);
        assertClose(p.joints_deg, joints(i + 1), `position ${i + 1} after a reload`);
      });
      check(s.program.lines.map((l) => l.text).join('|') === '10 MO 1|20 MO 150|30 ED', 'the program survives a reload');
      // 629 positions, one named "home" with other angles than the built-in one (the core takes it
      // in a document), a tool length and a program: all of it survives a reload.
      const all = Array.from({ length: 629 }, (_, i) => ({ number: i + 1, name: i + 1 === 3 ? 'home' : `Q${i + 1}`, joints_deg: joints(i + 1, 1) }));
      const loaded = await call(page, (h, text) => h.loadDocument(text), documentText(all, ['10 MO 3', '20 MO 629'], 180));
      check(loaded === null, `the 629-position document loads: ${loaded}`);
      await waitFor(page, (key) => (JSON.parse(localStorage.getItem(key) ?? '{}').positions ?? []).length === 629, DOC);
      await reload(page);
      s = await call(page, (h) => h.state());
      check(s.positions.length === 629, `after a reload: ${s.positions.length} positions, not 629`);
      s.positions.forEach((p, i) => {
        check(p.number === all[i].number && p.name === all[i].name, `position ${i + 1}: ${JSON.stringify([p.number, p.name])}`);
        assertClose(p.joints_deg, all[i].joints_deg, `position ${i + 1} after a reload`);
      });
      check(s.positions[2].name === 'home' && Math.abs(s.positions[2].joints_deg[0] - HOME_DEG[0]) > 1, 'the saved "home" (other angles) is kept');
      check(s.tool_mm === 180, `tool length ${s.tool_mm}`);
      check(s.program.lines.map((l) => l.text).join('|') === '10 MO 3|20 MO 629', 'the program survives');
      await waitFor(page, () => document.querySelectorAll('#position-list tr[data-position]').length >= 629);
      check((await messages(page)).length === 0, `nothing to say: ${JSON.stringify(await messages(page))}`);
      check((await page.evaluate(() => window.rm501Storage.mode)) === 'ok', 'mode ok');
      assertNoProblems(page);
      await context.close();
    }],

    ['two_tabs_adding_positions_at_the_same_time_keep_both_and_update_without_a_reload', async () => {
      const context = await newContext(browser);
      const a = await openTab(context);
      const b = await openTab(context, 'en');
      // One after the other: the other tab takes it over at its next frame.
      await call(a, (h, deg) => h.definePositionAt(1, deg, 'from-a'), joints(1));
      await waitPosition(b, 1, joints(1));
      await call(b, (h, deg) => h.definePositionAt(2, deg, 'from-b'), joints(2));
      await waitPosition(a, 2, joints(2));
      check((await messages(b)).some((m) => m.code === 'storage_merged'), 'the other tab says it took the change over');
      // At the same time: B's frames stand while both change; then B merges, A takes B's.
      await stallFrames(b);
      await call(b, (h, deg) => h.definePositionAt(3, deg, 'b-three'), joints(3));
      await call(a, (h, deg) => h.definePositionAt(4, deg, 'a-four'), joints(4));
      await waitStored(a, 4);
      check(!(await storedDoc(a)).positions.some((p) => p.number === 3), 'B has not saved yet (its frames stand)');
      await releaseFrames(b);
      await waitPosition(b, 4, joints(4));
      await waitPosition(a, 3, joints(3));
      await waitStored(a, 3);
      const want = JSON.stringify([[1, 'from-a'], [2, 'from-b'], [3, 'b-three'], [4, 'a-four']]);
      check(JSON.stringify(await positionList(a)) === want, `tab A: ${JSON.stringify(await positionList(a))}`);
      check(JSON.stringify(await positionList(b)) === want, `tab B: ${JSON.stringify(await positionList(b))}`);
      for (const page of [a, b]) {
        const said = await codes(page);
        check(!said.some((c) => c.startsWith('storage_conflict')), `no conflict where none was: ${said}`);
      }
      // A reload of the tab that was behind does not write its old copy back.
      await stallFrames(a);
      await call(b, (h, deg) => h.definePositionAt(5, deg, 'b-five'), joints(5));
      await waitStored(b, 5);
      await reload(a);
      await reload(b);
      const after = JSON.stringify([...JSON.parse(want), [5, 'b-five']]);
      check(JSON.stringify(await positionList(a)) === after, `after reloads, A: ${JSON.stringify(await positionList(a))}`);
      check(JSON.stringify(await positionList(b)) === after, `after reloads, B: ${JSON.stringify(await positionList(b))}`);
      // A deletion in one tab is a deletion in the other (not brought back by its next write).
      check(await call(a, (h) => h.delete(2)) === null, 'A deletes 2');
      await waitFor(b, () => !window.teachbox.state().positions.some((p) => p.number === 2));
      await call(b, (h, deg) => h.definePositionAt(6, deg, 'b-six'), joints(6));
      await waitPosition(a, 6);
      await reload(a);
      const last = JSON.stringify([[1, 'from-a'], [3, 'b-three'], [4, 'a-four'], [5, 'b-five'], [6, 'b-six']]);
      check(JSON.stringify(await positionList(a)) === last, `after the deletion and a reload, A: ${JSON.stringify(await positionList(a))}`);
      check(JSON.stringify(await positionList(b)) === last, `after the deletion, B: ${JSON.stringify(await positionList(b))}`);
      assertNoProblems(a);
      assertNoProblems(b);
      await context.close();
    }],

    ['two_tabs_changing_the_same_position_or_the_program_keep_the_replaced_version_and_say_so', async () => {
      const context = await newContext(browser);
      const a = await openTab(context);
      const b = await openTab(context, 'en');
      await call(a, (h, deg) => h.definePositionAt(5, deg, 'five'), joints(5));
      await waitPosition(b, 5, joints(5));
      // Both redefine 5 at the same time: B writes later and wins; A's version is kept aside whole.
      await stallFrames(b);
      await call(b, (h, deg) => h.definePositionAt(5, deg, 'five-b'), joints(5, 2));
      await call(a, (h, deg) => h.definePositionAt(5, deg, 'five-a'), joints(5, 1));
      await waitStored(a, 5, joints(5, 1));
      await releaseFrames(b);
      const mine = await waitMessage(b, 'storage_conflict_mine');
      check(mine.text.includes(CONFLICT) && /position 5\b/.test(mine.text), `B names the position and the key: ${mine.text}`);
      const theirs = await waitMessage(a, 'storage_conflict_theirs');
      check(theirs.text.includes(CONFLICT) && /Position 5\b/.test(theirs.text), `A names the position and the key: ${theirs.text}`);
      await waitPosition(a, 5, joints(5, 2));
      const record = JSON.parse(await a.evaluate((key) => localStorage.getItem(key), CONFLICT));
      check(record.format === 'rm501-teachbox-conflict' && JSON.stringify(record.positions) === '[5]', `conflict record: ${JSON.stringify(record).slice(0, 300)}`);
      const kept = JSON.parse(record.document).positions.find((p) => p.number === 5);
      check(kept.name === 'five-a', `A's version is kept: ${JSON.stringify(kept)}`);
      assertClose(kept.joints_deg, joints(5, 1), "A's angles kept aside");
      // The status line and the card's note say it.
      await waitFor(b, (key) => (document.querySelector('#status-text')?.textContent ?? '').includes(key), CONFLICT);
      check((await b.locator('#file-note').innerText()).includes(CONFLICT), 'the note names the key');
      // Both change the program at the same time: A writes later and keeps its own; B's is kept aside.
      await stallFrames(a);
      await call(a, (h) => h.setProgram(['10 MO 5', '20 ED']));
      await call(b, (h) => h.setProgram(['10 MO 5', '20 MO 5', '30 ED']));
      await waitFor(b, (key) => (localStorage.getItem(key) ?? '').includes('30 ED'), DOC);
      await releaseFrames(a);
      const program = await waitMessage(a, 'storage_conflict_mine');
      check(program.text.includes('Programm') && program.text.includes(`${CONFLICT}.2`), `A names the program and the second key: ${program.text}`);
      await waitMessage(b, 'storage_conflict_theirs');
      await waitFor(b, () => window.teachbox.state().program.lines.map((l) => l.text).join('|') === '10 MO 5|20 ED');
      const second = JSON.parse(await a.evaluate((key) => localStorage.getItem(key), `${CONFLICT}.2`));
      check(second.program === true && JSON.parse(second.document).program.join('|') === '10 MO 5|20 MO 5|30 ED', "B's program is kept aside");
      const first = JSON.parse(await a.evaluate((key) => localStorage.getItem(key), CONFLICT));
      check(JSON.stringify(first) === JSON.stringify(record), 'the first conflict copy is untouched');
      // A name given in both tabs to different numbers: the writer keeps it, the other's is renamed.
      await stallFrames(b);
      await call(b, (h, deg) => h.definePositionAt(7, deg, 'pick'), joints(7));
      await call(a, (h, deg) => h.definePositionAt(8, deg, 'pick'), joints(8));
      await waitStored(a, 8);
      await releaseFrames(b);
      const renamed = await waitFor(b, () => window.rm501Storage.messages.filter((m) => m.code === 'storage_conflict_mine').length >= 2)
        .then(() => messages(b)).then((list) => list.findLast((m) => m.code === 'storage_conflict_mine'));
      check(renamed.text.includes('pick (2)'), `the renaming is said: ${renamed.text}`);
      await waitPosition(a, 7);
      for (const page of [a, b]) {
        const names = Object.fromEntries(await positionList(page));
        check(names[7] === 'pick' && names[8] === 'pick (2)', `names: ${JSON.stringify(names)}`);
      }
      // After reloads both tabs show the merged document; the copies aside stay.
      await reload(a);
      await reload(b);
      for (const page of [a, b]) {
        const s = await call(page, (h) => h.state());
        const five = s.positions.find((p) => p.number === 5);
        check(five.name === 'five-b', `after a reload position 5 is B's: ${five.name}`);
        check(s.program.lines.map((l) => l.text).join('|') === '10 MO 5|20 ED', 'after a reload the program is A\'s');
      }
      const keys = await storageKeys(a);
      check(keys.includes(CONFLICT) && keys.includes(`${CONFLICT}.2`) && keys.includes(`${CONFLICT}.3`), `copies kept: ${keys}`);
      assertNoProblems(a);
      assertNoProblems(b);
      await context.close();
    }],

    ['a_busy_tab_takes_the_other_tabs_changes_only_when_its_move_or_program_has_ended', async () => {
      const context = await newContext(browser);
      const a = await openTab(context);
      const b = await openTab(context);
      // B moves (J1 by 50° at 30 %, 3.6 s); A and B change positions meanwhile.
      const start = await call(b, (h) => {
        h.setMode('joint');
        h.setStep(50);
        h.setOverride(30);
        const joints0 = h.state().joints_deg;
        h.jog('j1+');
        return joints0;
      });
      check(await call(b, (h) => h.state().moving), 'B moves');
      check(await call(b, (h, deg) => h.definePositionAt(10, deg, 'b-ten'), joints(10)) === null, 'B defines 10 during its move');
      await waitStored(b, 10);
      await call(a, (h, deg) => h.definePositionAt(11, deg, 'a-eleven'), joints(11));
      await waitStored(a, 11);
      await waitPosition(a, 10);
      await b.waitForTimeout(500);
      let s = await call(b, (h) => h.state());
      check(s.moving, 'B still moves (nothing interrupted it)');
      check(!s.positions.some((p) => p.number === 11), 'B does not load a document during its move');
      s = await waitIdle(b);
      assertClose(s.joints_deg[0], start[0] + 50, 'B\'s move ended where it was going');
      await waitPosition(b, 11, joints(11));
      check(JSON.stringify(await positionList(b)) === JSON.stringify([[10, 'b-ten'], [11, 'a-eleven']]), `B after its move: ${JSON.stringify(await positionList(b))}`);
      // A program runs in B (a 3 s wait): A's change waits for its end.
      await call(b, (h) => h.setProgram(['10 TI 30', '20 MO 10', '30 ED']));
      await waitFor(a, () => window.teachbox.state().program.lines.length === 3);
      check(await call(b, (h) => h.run()) === null, 'B runs its program');
      await call(a, (h, deg) => h.definePositionAt(12, deg, 'a-twelve'), joints(12));
      await waitStored(a, 12);
      await b.waitForTimeout(400);
      s = await call(b, (h) => h.state());
      check(s.program.status === 'running', `B's program still runs: ${s.program.status}`);
      check(!s.positions.some((p) => p.number === 12), 'B does not load a document while its program runs');
      await waitFor(b, () => window.teachbox.state().program.status !== 'running', null, 60_000);
      await waitPosition(b, 12, joints(12));
      // It ran to its end (MO 10 went there); loading the merged document then resets the run's report.
      assertClose((await waitIdle(b)).joints_deg, joints(10), 'the program ran to its end', 1e-6);
      await reload(b);
      check(JSON.stringify((await positionList(b)).map(([n]) => n)) === '[10,11,12]', `after a reload: ${JSON.stringify(await positionList(b))}`);
      assertNoProblems(a);
      assertNoProblems(b);
      await context.close();
    }],

    ['a_full_storage_is_said_the_page_goes_on_offers_a_download_and_saves_once_there_is_room', async () => {
      const context = await newContext(browser);
      const page = await openTab(context);
      await call(page, (h, deg) => h.definePositionAt(1, deg, 'one'), joints(1));
      await waitStored(page, 1);
      const fillers = await fillQuota(page);
      check(fillers > 0, 'the quota is filled');
      await call(page, (h, deg) => h.definePositionAt(2, deg, 'two'), joints(2));
      const full = await waitMessage(page, 'storage_full');
      check(full.kind === 'error' && full.text.includes('localStorage'), `said: ${JSON.stringify(full)}`);
      check((await page.evaluate(() => window.rm501Storage.mode)) === 'full', 'mode full');
      await waitFor(page, () => (document.querySelector('#status-text')?.textContent ?? '').includes('localStorage'));
      check((await page.locator('#file-note').innerText()).includes('localStorage'), 'the card\'s note says it');
      check(await page.locator('#storage-note').isVisible(), 'the lasting note is shown');
      // The download has the whole document, the unsaved position too.
      const [download] = await Promise.all([page.waitForEvent('download'), page.click('[data-action="storage-download"]')]);
      check(download.suggestedFilename() === 'rm501-document.json', `file name ${download.suggestedFilename()}`);
      const offered = JSON.parse(readFileSync(await download.path(), 'utf8'));
      check(offered.positions.map((p) => p.name).join(',') === 'one,two', `downloaded: ${JSON.stringify(offered.positions)}`);
      // The page goes on in memory; said once, tried again at each change.
      await call(page, (h, deg) => h.definePositionAt(3, deg, 'three'), joints(3));
      await page.click('[data-jog="j1+"]');
      check((await call(page, (h) => h.state())).moving, 'the pendant still works');
      await waitIdle(page);
      check((await codes(page)).filter((c) => c === 'storage_full').length === 1, `said once: ${await codes(page)}`);
      check(!(await storedDoc(page)).positions.some((p) => p.number === 3), 'nothing half-written');
      // Room again: the next change is saved, and says so.
      await freeQuota(page);
      await call(page, (h, deg) => h.definePositionAt(4, deg, 'four'), joints(4));
      await waitMessage(page, 'storage_saved_again');
      check((await page.evaluate(() => window.rm501Storage.mode)) === 'ok', 'mode ok again');
      check(!(await page.locator('#storage-note').isVisible()), 'the lasting note is gone');
      await reload(page);
      check(JSON.stringify(await positionList(page)) === JSON.stringify([[1, 'one'], [2, 'two'], [3, 'three'], [4, 'four']]), `after a reload: ${JSON.stringify(await positionList(page))}`);
      assertNoProblems(page);
      await context.close();
      // A storage that refuses every write from the start (setItem throws the quota error).
      const refusing = await newContext(browser, () => {
        Storage.prototype.setItem = function setItem() { throw new DOMException('quota exceeded', 'QuotaExceededError'); };
      });
      const tab = await openTab(refusing, 'en');
      await call(tab, (h, deg) => h.definePositionAt(1, deg, 'one'), joints(1));
      const said = await waitMessage(tab, 'storage_full');
      check(said.text.includes('localStorage') && said.text.includes('full'), `said in English: ${said.text}`);
      check(await tab.locator('[data-action="storage-download"]').isVisible(), 'a download is offered');
      assertNoProblems(tab);
      await refusing.close();
    }],

    ['a_blocked_storage_works_in_memory_and_says_so_once', async () => {
      const context = await newContext(browser, () => {
        Object.defineProperty(window, 'localStorage', {
          configurable: true,
          get() { throw new DOMException('The operation is insecure.', 'SecurityError'); },
        });
      });
      const page = await openTab(context);
      const said = await waitMessage(page, 'storage_blocked');
      check(said.text.includes('nur bis zum Neuladen'), `said: ${said.text}`);
      check((await page.evaluate(() => window.rm501Storage.mode)) === 'blocked', 'mode blocked');
      check(await page.locator('#storage-note').isVisible(), 'the lasting note with a download is shown');
      for (let n = 1; n <= 5; n += 1) check(await call(page, (h, [i, deg]) => h.definePositionAt(i, deg, `P${i}`), [n, joints(n)]) === null, `position ${n}`);
      await call(page, (h) => h.setProgram(['10 MO 1']));
      await page.click('[data-jog="j1+"]');
      await waitIdle(page);
      await page.waitForTimeout(300);
      check((await positionList(page)).length === 5, 'the positions are kept in memory');
      check((await codes(page)).filter((c) => c === 'storage_blocked').length === 1, `said once: ${await codes(page)}`);
      check((await codes(page)).length === 1, `nothing else said: ${await codes(page)}`);
      const [download] = await Promise.all([page.waitForEvent('download'), page.click('[data-action="storage-download"]')]);
      check(JSON.parse(readFileSync(await download.path(), 'utf8')).positions.length === 5, 'the download has the positions');
      await reload(page);
      check((await codes(page)).join() === 'storage_blocked', `said once after a reload: ${await codes(page)}`);
      assertNoProblems(page);
      await context.close();
    }],

    ['corrupt_or_foreign_data_is_kept_aside_every_copy_under_its_own_key_and_named', async () => {
      const bad = [
        'not JSON {',
        JSON.stringify({ hello: 'a foreign value' }),
        JSON.stringify(['a', 'list']),
        documentText([{ number: 1, name: 'too low', joints_deg: [0, 0, 10, 0, 0] }]),
        JSON.stringify({ format: 'rm501-teachbox-document', version: 2, tool_mm: 215, positions: [], program: [] }),
      ];
      // Load n (1…5) of the tab opened with `e2e=corrupt` finds bad[n-1] under the document key,
      // written before the page's scripts run.
      const context = await newContext(browser, (list) => {
        if (!location.search.includes('e2e=corrupt')) return;
        const loads = Number(sessionStorage.getItem('e2e.loads') ?? '0') + 1;
        sessionStorage.setItem('e2e.loads', String(loads));
        if (loads <= list.length) localStorage.setItem('rm501.document.v1', list[loads - 1]);
      }, bad);
      const page = await openTab(context, 'de', '&e2e=corrupt');
      for (let n = 1; n <= bad.length; n += 1) {
        if (n > 1) await reload(page);
        const key = n === 1 ? UNRESTORED : `${UNRESTORED}.${n}`;
        const said = await waitMessage(page, 'storage_restore_failed');
        check(said.text.includes(`„${key}“`), `load ${n}: the message names ${key}: ${said.text}`);
        check(await page.evaluate((k) => localStorage.getItem(k), key) === bad[n - 1], `load ${n}: kept as it was under ${key}`);
        for (let m = 1; m < n; m += 1) {
          const earlier = m === 1 ? UNRESTORED : `${UNRESTORED}.${m}`;
          check(await page.evaluate((k) => localStorage.getItem(k), earlier) === bad[m - 1], `load ${n}: the copy ${earlier} is untouched`);
        }
        // Then the page's own document goes in (the original is kept).
        await call(page, (h, [i, deg]) => h.definePositionAt(i, deg, `P${i}`), [n, joints(n)]);
        await waitStored(page, n);
        check(await page.locator('#file-note').isVisible(), 'the note is shown');
      }
      // The sixth load finds the page's own document: nothing to say, all copies stay.
      await reload(page);
      check((await messages(page)).length === 0, `nothing said: ${await codes(page)}`);
      check((await positionList(page)).map(([n]) => n).join() === '5', `the last session's position: ${JSON.stringify(await positionList(page))}`);
      const keys = await storageKeys(page);
      check(JSON.stringify(keys) === JSON.stringify([DOC, `${DOC}.rev`, UNRESTORED, `${UNRESTORED}.2`, `${UNRESTORED}.3`, `${UNRESTORED}.4`, `${UNRESTORED}.5`]), `keys: ${keys}`);
      // Something else writes junk while the page runs: the other tab keeps it aside before writing.
      const other = await openTab(context, 'en');
      await page.evaluate((key) => localStorage.setItem(key, '{"written by": "another program"}'), DOC);
      const foreign = await waitMessage(other, 'storage_foreign_kept');
      check(foreign.text.includes(`${UNRESTORED}.6`), `named: ${foreign.text}`);
      check(await other.evaluate((k) => localStorage.getItem(k), `${UNRESTORED}.6`) === '{"written by": "another program"}', 'kept as it was');
      await waitStored(other, 5);
      assertNoProblems(page);
      assertNoProblems(other);
      await context.close();
    }],

    ['huge_corrupt_data_that_cannot_be_kept_aside_is_never_written_over', async () => {
      // A cut-off document of 2 M characters and a filler of 2.9 M: a copy of it does not fit.
      const context = await newContext(browser, () => {
        const loads = Number(sessionStorage.getItem('e2e.loads') ?? '0') + 1;
        sessionStorage.setItem('e2e.loads', String(loads));
        if (loads > 1) return;
        const entry = '{"number": 1, "name": null, "joints_deg": [0.0, 60.0, -60.0, -60.0, 0.0]},';
        const huge = `{"format": "rm501-teachbox-document", "version": 1, "tool_mm": 215.0, "positions": [${entry.repeat(Math.ceil(2_000_000 / entry.length))}`;
        localStorage.setItem('rm501.document.v1', huge);
        localStorage.setItem('e2e-filler.0', 'f'.repeat(2_900_000));
      });
      const page = await openTab(context);
      const digest = () => page.evaluate((key) => {
        const v = localStorage.getItem(key) ?? '';
        let h = 0;
        for (let i = 0; i < v.length; i += 1) h = (h * 31 + v.charCodeAt(i)) | 0;
        return `${v.length}:${h}`;
      }, DOC);
      const original = await digest();
      check(Number(original.split(':')[0]) > 1_900_000, `the huge text is there: ${original}`);
      const said = await waitMessage(page, 'storage_read_only');
      check(said.text.includes(`„${DOC}“`) && said.text.length < 2000, `named, short: ${said.text.slice(0, 400)}`);
      check((await page.evaluate(() => window.rm501Storage.mode)) === 'read-only', 'read-only');
      check(await page.locator('[data-action="storage-download"]').isVisible(), 'a download is offered');
      // Changes stay in memory; the original is not written over, not even by a reload.
      await call(page, (h, deg) => h.definePositionAt(1, deg, 'one'), joints(1));
      await page.waitForTimeout(300);
      check(await digest() === original, 'the original is untouched after a change');
      await reload(page);
      await waitMessage(page, 'storage_read_only');
      check(await digest() === original, 'the original is untouched after a reload');
      // Room again: the next change keeps the original aside, whole, then saves.
      await freeQuota(page);
      await call(page, (h, deg) => h.definePositionAt(2, deg, 'two'), joints(2));
      const kept = await waitMessage(page, 'storage_kept_now');
      check(kept.text.includes(UNRESTORED), `named: ${kept.text}`);
      await waitStored(page, 2);
      const aside = await page.evaluate((key) => {
        const v = localStorage.getItem(key) ?? '';
        let h = 0;
        for (let i = 0; i < v.length; i += 1) h = (h * 31 + v.charCodeAt(i)) | 0;
        return `${v.length}:${h}`;
      }, UNRESTORED);
      check(aside === original, `kept aside whole: ${aside} vs ${original}`);
      check((await page.evaluate(() => window.rm501Storage.mode)) === 'ok', 'saving again');
      await reload(page);
      check((await positionList(page)).map(([n]) => n).join() === '2', `after a reload: ${JSON.stringify(await positionList(page))}`);
      assertNoProblems(page);
      await context.close();
    }],

    ['positions_of_the_older_page_that_are_refused_are_kept_next_to_an_earlier_copy', async () => {
      const context = await newContext(browser, () => {
        if (sessionStorage.getItem('e2e.done')) return;
        sessionStorage.setItem('e2e.done', '1');
        localStorage.setItem('rm501.positions.v1', JSON.stringify([
          { name: 'P1', joints_deg: [10, 50, -60, -60, 0] },
          { name: 'home', joints_deg: [5, 50, -60, -60, 0] },
          { name: 'bad', joints_deg: [0, 0, 10, 0, 0] },
          { name: 'not five', joints_deg: [1, 2] },
        ]));
        localStorage.setItem('rm501.positions.v1.unrestored', '[{"name":"from an earlier page","joints_deg":[]}]');
      });
      const page = await openTab(context);
      const said = await waitMessage(page, 'storage_migrated_some');
      check(said.text.includes('rm501.positions.v1.unrestored.2') && said.text.startsWith('2 Positionen übernommen, 2 abgelehnt'), `named: ${said.text}`);
      const kept = JSON.parse(await page.evaluate(() => localStorage.getItem('rm501.positions.v1.unrestored.2')));
      check(kept.map((p) => p.name).join() === 'bad,not five', `kept: ${JSON.stringify(kept)}`);
      check(await page.evaluate(() => localStorage.getItem('rm501.positions.v1.unrestored')) === '[{"name":"from an earlier page","joints_deg":[]}]', 'the earlier copy is untouched');
      await waitStored(page, 1);
      await reload(page);
      const restored = await call(page, (h) => h.state().positions);
      check(JSON.stringify(restored.map((p) => [p.number, p.name])) === '[[1,"P1"],[2,"home (saved)"]]', `after a reload: ${JSON.stringify(restored.map((p) => [p.number, p.name]))}`);
      assertClose(restored[1].joints_deg, [5, 50, -60, -60, 0], 'a saved "home" that differs from the built-in one is kept under another name');
      assertNoProblems(page);
      await context.close();
    }],

    ['every_write_is_a_whole_document_and_every_key_starts_with_rm501', async () => {
      // Every setItem of the page and every value another tab sees are logged and checked.
      const context = await newContext(browser, () => {
        const writes = [];
        window.e2eWrites = writes;
        const setItem = Storage.prototype.setItem;
        Storage.prototype.setItem = function logged(key, value) {
          writes.push([String(key), String(value)]);
          return setItem.call(this, key, value);
        };
        window.e2eSeen = [];
        window.addEventListener('storage', (event) => window.e2eSeen.push([event.key, event.newValue]));
      });
      const a = await openTab(context);
      const b = await openTab(context);
      const burst = (page, from) => call(page, async (h, [start, list]) => {
        for (let k = 0; k < list.length; k += 1) {
          h.definePositionAt(start + k, list[k], null);
          if (k % 10 === 0) await new Promise((resolve) => requestAnimationFrame(resolve));
        }
      }, [from, Array.from({ length: 60 }, (_, k) => joints(from + k))]);
      await Promise.all([burst(a, 1), burst(b, 101)]);
      await waitPosition(a, 160).catch(async (error) => {
        const nums = (list) => list.map((p) => p[0] ?? p.number).join(',');
        throw new Error(`${error.message}\nA ${nums(await positionList(a))}\nB ${nums(await positionList(b))}\nstored ${nums((await storedDoc(a)).positions)}\nA said ${await codes(a)}\nB said ${await codes(b)}`);
      });
      await waitPosition(b, 60);
      await waitStored(a, 160);
      await waitStored(a, 60);
      // A clash too: the conflict copy is written before the document.
      await stallFrames(b);
      await call(b, (h, deg) => h.definePositionAt(1, deg, 'b'), joints(1, 5));
      await call(a, (h, deg) => h.definePositionAt(1, deg, 'a'), joints(1, 6));
      await waitStored(a, 1, joints(1, 6));
      await releaseFrames(b);
      await waitMessage(b, 'storage_conflict_mine');
      await waitPosition(a, 1, joints(1, 5));
      for (const page of [a, b]) {
        const { writes, seen } = await page.evaluate(() => ({ writes: window.e2eWrites, seen: window.e2eSeen }));
        check(writes.length > 0 && seen.length > 0, 'writes and events were logged');
        for (const [key, value] of [...writes, ...seen]) {
          check(key === null || key.startsWith('rm501'), `a key of the page: ${key}`);
          if (key !== DOC || value === null) continue;
          const doc = JSON.parse(value);
          check(doc.format === 'rm501-teachbox-document' && Array.isArray(doc.positions) && Array.isArray(doc.program), `a whole document: ${value.slice(0, 200)}`);
        }
        const count = (await storedDoc(page)).positions.length;
        const nums = (list) => list.map((p) => p[0] ?? p.number).join(',');
        check(count === 120, `all 120 positions are stored: ${count}\nA ${nums(await positionList(a))}\nB ${nums(await positionList(b))}\nstored ${nums((await storedDoc(a)).positions)}\nA said ${await codes(a)}\nB said ${await codes(b)}\nA wrote ${(await a.evaluate(() => window.e2eWrites)).map(([k, v]) => k === 'rm501.document.v1' ? JSON.parse(v).positions.length : k)}\nB wrote ${(await b.evaluate(() => window.e2eWrites)).map(([k, v]) => k === 'rm501.document.v1' ? JSON.parse(v).positions.length : k)}`);
      }
      const log = (await b.evaluate(() => window.e2eWrites)).map(([key]) => key);
      const conflictAt = log.indexOf(CONFLICT);
      check(conflictAt >= 0 && log.indexOf(DOC, conflictAt) > conflictAt, `the conflict copy comes before the document: ${log.slice(-5)}`);
      check((await storageKeys(a)).every((key) => key.startsWith('rm501')), `keys: ${await storageKeys(a)}`);
      assertNoProblems(a);
      assertNoProblems(b);
      await context.close();
    }],
  ];
  const only = process.env.RM501_ONLY;
  const chosen = (only ? tests.filter(([name]) => name.includes(only)) : tests).map(([name, body]) => [name, async () => {
    try {
      await body();
    } catch (error) {
      // What each open tab said and holds, for the failure's report.
      const lines = [];
      for (const context of openContexts) {
        for (const page of context.pages()) {
          const seen = await page.evaluate(() => ({
            said: window.rm501Storage?.messages.map((m) => m.code),
            positions: window.teachbox?.state().positions.map((p) => `${p.number}:${p.name}`).join(' '),
            program: window.teachbox?.state().program.lines.map((l) => l.text).join('|'),
          })).catch((e) => ({ unreadable: e.message }));
          lines.push(`${page.url()}: ${JSON.stringify(seen)}`);
        }
      }
      error.stack = `${error.stack ?? error.message}\n${lines.join("\n")}`;
      throw error;
    } finally {
      for (const context of openContexts.splice(0)) await context.close().catch(() => {});
    }
  }]);
  try {
    await runTests(chosen, { timeoutMs: 300_000 });
  } finally {
    await browser.close();
  }
}

main().catch((error) => {
  console.error(error);
  process.exitCode = 1;
});
