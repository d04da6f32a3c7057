// Helpers for the page's end-to-end tests: open the page with an error log, read the handle's
// state, wait for moves, and ask the CLI (`rm501 jog`) for the core's own numbers.

import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { join, resolve } from 'node:path';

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
  const response = await page.goto(url, { waitUntil: 'load' });
  if (response?.status() !== 200) throw new Error(`GET ${url} gave ${response?.status()}`);
  try {
    await page.waitForFunction(() => window.teachbox && typeof window.rm501FirstFrameMs === 'number', null, { timeout: 60_000 });
  } catch (error) {
    const shown = await page.evaluate(() => document.querySelector('#gpu-error-detail')?.textContent ?? '').catch(() => '');
    throw new Error(`window.teachbox did not appear: ${error.message}\n${shown}\n${problems.join('\n')}`);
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

/** Path of the CLI: env RM501_CLI, else target/debug/rm501 (built when missing). */
export function cliPath() {
  if (process.env.RM501_CLI) return process.env.RM501_CLI;
  const path = join(REPO_ROOT, 'target', 'debug', 'rm501');
  if (!existsSync(path)) {
    execFileSync('cargo', ['build', '--bin', 'rm501'], { cwd: REPO_ROOT, stdio: ['ignore', 'ignore', 'inherit'] });
  }
  return path;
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
