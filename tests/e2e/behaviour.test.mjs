// Behaviour record of the page's handle: a fixed script of commands through `window.teachbox`
// and the `state()` after each step, recorded before the typed edge of issue 7 replaced the
// hand-patched state object. Every field that exists in the record must come out identical
// (numbers bit for bit; new fields may be added). Only moves that run to their end are recorded,
// so frame timing cannot change a value; the few fields that depend on the frame rhythm at rest
// are listed in TIMING_FIELDS.
//
// `RM501_RECORD=1` (with the usual RM501_URL) rewrites tests/e2e/recorded/state-script.json.

import { readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { check, launchChromium, runTests, site } from './smoke.mjs';
import { LAPTOP, assertNoProblems, openPage, waitIdle } from './lib/harness.mjs';

const { url } = site();
const RECORD = join(import.meta.dirname, 'recorded', 'state-script.json');

// The script: each step is [label, body] where body runs in the page in one go (no frame in
// between) and returns the intent methods' answers; `wait` lets the move run to its end first.
const STEPS = [
  ['load', [], false],
  ['refused joint jog', [['setLanguage', 'en'], ['setStep', 50], ['jog', 'j2+']], false],
  ['xyz jog y+', [['clearMessage'], ['setMode', 'xyz'], ['setStep', 10], ['jog', 'y+']], true],
  ['xyz jog z-', [['jog', 'z-']], true],
  ['bad step, override, x+', [['setStep', 0], ['setOverride', 50], ['jog', 'x+']], true],
  ['to the worked example', [['setOverride', 100], ['moveToJoints', [0, 60, -60, -60, 15]]], true],
  ['worked example +20 mm in y', [['setStep', 20], ['jog', 'y+']], true],
  ['german, unknown key', [['setLanguage', 'de'], ['jog', 'bogus']], false],
  ['store and define', [['store', 'p1'], ['definePosition', 'p2', [10, 20, -30, 40, 50]]], false],
  ['go to p2', [['goTo', 'p2']], true],
  ['tool 150 at rest', [['setTool', 150]], false],
  ['joint jog with tool 150', [['setMode', 'joint'], ['setStep', 10], ['jog', 'j4-']], true],
  ['emergency stop at once', [['jog', 'j1+'], ['stop']], false],
  ['bad targets', [['moveToJoints', [0, 200, 0, 0, 0]], ['moveToJoints', 'abc'], ['definePosition', 'home', [0, 0, 0, 0, 0]]], false],
  ['vertical tool', [['clearMessage'], ['moveToJoints', [0, 70, -80, -80, 0]]], true],
  ['xyz jog with the tool vertical', [['setMode', 'xyz'], ['setStep', 10], ['jog', 'x+']], true],
  ['one waits behind another', [['jog', 'x+'], ['jog', 'y-']], false],
  ['after both', [], true],
  ['antiparallel start', [['moveToJoints', [0, 50, -20, 90, 0]]], true],
  ['antiparallel jog', [['setStep', 10], ['jog', 'y+']], true],
  ['jog out of reach', [['setStep', 50], ['jog', 'x+'], ['jog', 'x+'], ['jog', 'x+']], true],
  ['home, top view', [['setLanguage', 'en'], ['home'], ['setView', 'top']], true],
  ['delete and clear', [['delete', 'p1'], ['delete', 'nope'], ['clearMessage'], ['setView', 'perspective']], false],
];

// Depend on when the last frame fell, not on the commands (none at the moment).
const TIMING_FIELDS = new Set([]);

function strip(value, path = '') {
  if (Array.isArray(value)) return value.map((v, i) => strip(v, `${path}[${i}]`));
  if (value && typeof value === 'object') {
    const out = {};
    for (const [k, v] of Object.entries(value)) {
      if (!TIMING_FIELDS.has(`${path}.${k}`.replace(/\[\d+\]/g, '[]'))) out[k] = strip(v, `${path}.${k}`);
    }
    return out;
  }
  return value;
}

async function runScript(page) {
  const observed = [];
  for (const [label, calls, wait] of STEPS) {
    const answers = await page.evaluate((calls) => calls.map(([name, ...args]) => {
      const answer = window.teachbox[name](...args);
      return answer === undefined ? null : answer;
    }), calls);
    if (wait) await waitIdle(page);
    const state = await page.evaluate(() => window.teachbox.state());
    observed.push({ label, answers, state: strip(state) });
  }
  return observed;
}

// Every field of `recorded` is in `actual` with the same value.
function mismatch(recorded, actual, path) {
  if (Array.isArray(recorded)) {
    if (!Array.isArray(actual)) return `${path}: ${JSON.stringify(actual)}, recorded an array`;
    if (recorded.length !== actual.length) return `${path}: ${actual.length} entries, recorded ${recorded.length}`;
    for (let i = 0; i < recorded.length; i += 1) {
      const why = mismatch(recorded[i], actual[i], `${path}[${i}]`);
      if (why) return why;
    }
    return null;
  }
  if (recorded && typeof recorded === 'object') {
    if (!actual || typeof actual !== 'object') return `${path}: ${JSON.stringify(actual)}, recorded an object`;
    for (const [k, v] of Object.entries(recorded)) {
      if (!(k in actual)) return `${path}.${k}: missing`;
      const why = mismatch(v, actual[k], `${path}.${k}`);
      if (why) return why;
    }
    return null;
  }
  return Object.is(recorded, actual) || recorded === actual ? null : `${path}: ${JSON.stringify(actual)}, recorded ${JSON.stringify(recorded)}`;
}

async function main() {
  const browser = await launchChromium();
  const tests = [
    ['state_after_a_fixed_script_matches_the_record', async () => {
      const page = await openPage(browser, url, { viewport: LAPTOP });
      const observed = await runScript(page);
      assertNoProblems(page);
      await page.close();
      if (process.env.RM501_RECORD) {
        mkdirSync(join(import.meta.dirname, 'recorded'), { recursive: true });
        writeFileSync(RECORD, `${JSON.stringify(observed, null, 1)}\n`);
        console.log(`recorded ${observed.length} states to ${RECORD}`);
        return;
      }
      const recorded = JSON.parse(readFileSync(RECORD, 'utf8'));
      check(recorded.length === observed.length, `the script has ${observed.length} steps, the record ${recorded.length}: record it again`);
      const failures = recorded
        .map((step, i) => {
          check(step.label === observed[i].label, `step ${i}: the script changed (${step.label} → ${observed[i].label}): record it again`);
          const why = mismatch(step, observed[i], '');
          return why ? `step ${i} (${step.label}): ${why}` : null;
        })
        .filter(Boolean);
      check(failures.length === 0, `state() differs from the record:\n${failures.join('\n')}`);
    }],
  ];
  try {
    await runTests(tests, { timeoutMs: 300_000 });
  } finally {
    await browser.close();
  }
}

main().catch((error) => {
  console.error(error);
  process.exitCode = 1;
});
