// Helpers for the page's end-to-end tests: open the page with an error log, read the handle's
// state, wait for moves, and ask the CLI (`rm501 jog`) for the core's own numbers.

import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { resolve } from 'node:path';

/** Repository root (tests/e2e/lib → ../../..). */
export const REPO_ROOT = resolve(import.meta.dirname, '..', '..', '..');

/** Comparison tolerance between the page and the CLI (same core, same f64 inputs). */
export const CORE_TOLERANCE = 1e-9;

/** Laptop and tablet (portrait) viewports. */
export const LAPTOP = { width: 1366, height: 768 };
export const TABLET = { width: 768, height: 1024 };

/**
 * Opens `url` in a new page and records every console error, page error, failed request and
 * HTTP error response in `page.problems`. Waits for `window.teachbox` and the first frame.
 */
export async function openPage(browser, url, { viewport = LAPTOP } = {}) {
  const page = await browser.newPage({ viewport });
  const problems = [];
  page.problems = problems;
  page.on('pageerror', (error) => problems.push(`pageerror: ${error.message}`));
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console.error: ${message.text()}`);
  });
  page.on('requestfailed', (request) => problems.push(`request failed: ${request.url()} (${request.failure()?.errorText})`));
  page.on('response', (response) => {
    if (response.status() >= 400) problems.push(`HTTP ${response.status()}: ${response.url()}`);
  });
  // Requests still open when the page fails to come up are named in the error (a stalled
  // request and a stalled page thread look alike from outside).
  const pending = new Set();
  const track = (request) => pending.add(request.url());
  const untrack = (request) => pending.delete(request.url());
  page.on('request', track);
  page.on('requestfinished', untrack);
  page.on('requestfailed', untrack);
  const stalled = () => (pending.size === 0 ? 'no request open' : `requests still open: ${[...pending].join(', ')}`);
  // The tests need the handle and a first frame, which come after DOMContentLoaded; waiting for
  // `load` as well would only add the favicon and such to what can hold a test up.
  let response;
  try {
    response = await page.goto(url, { waitUntil: 'domcontentloaded', timeout: 60_000 });
  } catch (error) {
    throw new Error(`GET ${url} did not load: ${error.message}\n${stalled()}\n${problems.join('\n')}`);
  }
  if (response?.status() !== 200) throw new Error(`GET ${url} gave ${response?.status()}`);
  try {
    await page.waitForFunction(() => window.teachbox && typeof window.rm501FirstFrameMs === 'number', null, { timeout: 60_000 });
  } catch (error) {
    const shown = await page.evaluate(() => document.querySelector('#gpu-error-detail')?.textContent ?? '').catch(() => '');
    throw new Error(`window.teachbox did not appear: ${error.message}\n${shown}\n${stalled()}\n${problems.join('\n')}`);
  } finally {
    page.off('request', track);
    page.off('requestfinished', untrack);
    page.off('requestfailed', untrack);
  }
  return page;
}

/** Throws when the page logged a problem. */
export function assertNoProblems(page) {
  if (page.problems.length > 0) throw new Error(`the page reported problems:\n${page.problems.join('\n')}`);
}

/** `window.teachbox.state()` as a plain object. */
export function state(page) {
  return page.evaluate(() => window.teachbox.state());
}

/** Waits until no move runs, waits or holds. */
export async function waitIdle(page, timeoutMs = 60_000) {
  await page.waitForFunction(() => {
    const s = window.teachbox.state();
    return !s.moving && !s.waiting && !s.holding;
  }, null, { timeout: timeoutMs, polling: 20 });
  return state(page);
}

/** The CLI built by `cliPath()` in this process (built once). */
let builtCli = null;

/**
 * Path of the CLI: env RM501_CLI (which must exist), else `cargo build -p rm501-cli --bin rm501`
 * in the repository, run once per process (a no-op when it is up to date, so the binary is never
 * stale) and the executable taken from cargo's own report (so `CARGO_TARGET_DIR` is honoured, as
 * under `cargo xtask test`). Throws with a clear message when there is no CLI: the comparisons
 * with the core fail then, they are never skipped.
 */
export function cliPath() {
  const given = process.env.RM501_CLI;
  if (given) {
    if (!existsSync(given)) throw new Error(`RM501_CLI=${given}: no such file (build it with \`cargo build -p rm501-cli\`, or unset RM501_CLI to build it here)`);
    return given;
  }
  if (builtCli) return builtCli;
  const args = ['build', '-q', '-p', 'rm501-cli', '--bin', 'rm501', '--message-format=json-render-diagnostics'];
  let report;
  try {
    report = execFileSync('cargo', args, { cwd: REPO_ROOT, encoding: 'utf8', stdio: ['ignore', 'pipe', 'inherit'], maxBuffer: 256 << 20 });
  } catch (error) {
    throw new Error(`the CLI rm501 is needed to compare the page with the core, and \`cargo ${args.join(' ')}\` in ${REPO_ROOT} failed (${error.status !== undefined && error.status !== null ? `exit ${error.status}` : error.message}; its errors are above). Fix the build, or set RM501_CLI to a built rm501.`);
  }
  const executable = report.split('\n')
    .filter((line) => line.startsWith('{'))
    .map((line) => JSON.parse(line))
    .find((message) => message.reason === 'compiler-artifact' && message.target?.name === 'rm501' && message.executable)?.executable;
  if (!executable || !existsSync(executable)) {
    throw new Error(`\`cargo ${args.join(' ')}\` reported no rm501 executable (${executable ?? 'none'}): set RM501_CLI to a built rm501`);
  }
  builtCli = executable;
  return executable;
}

/** `rm501 jog --from=… --axis=… --delta-mm=…` parsed (throws on a refusal). */
export function cliJog(fromDeg, axis, deltaMm) {
  const args = ['jog', `--from=${fromDeg.map(String).join(',')}`, `--axis=${axis}`, `--delta-mm=${deltaMm}`];
  try {
    return JSON.parse(execFileSync(cliPath(), args, { encoding: 'utf8' }));
  } catch (error) {
    throw new Error(`rm501 ${args.join(' ')} failed: ${error.stdout ?? ''}${error.stderr ?? error.message}`);
  }
}

/** Throws unless |a − b| ≤ tolerance (element-wise for arrays, nested too). */
export function assertClose(actual, expected, what, tolerance = CORE_TOLERANCE) {
  const flat = (value) => (Array.isArray(value) ? value.flat(Infinity) : [value]);
  const a = flat(actual);
  const b = flat(expected);
  if (a.length !== b.length) throw new Error(`${what}: length ${a.length} ≠ ${b.length}`);
  a.forEach((value, i) => {
    if (!(Math.abs(value - b[i]) <= tolerance)) {
      throw new Error(`${what}: page ${JSON.stringify(actual)} vs core ${JSON.stringify(expected)} (element ${i} differs by ${Math.abs(value - b[i])})`);
    }
  });
}

/** Text of an element. */
export function text(page, selector) {
  return page.locator(selector).innerText();
}
