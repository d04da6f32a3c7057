// Smoke test of the served site (`cargo xtask test --e2e` runs it against `dist/`):
// the files are served with the right types, headless Chromium has WebGPU and WebGL2,
// both wasm bundles load, and the page opens without errors.
//
// Environment (set by xtask): RM501_URL (the site, ending in `/`), RM501_OUT (screenshots).
// Prints `test result: ok. N passed; M failed` like libtest; xtask sums that line.
//
// Other e2e scripts may reuse the helpers: `import { launchChromium, runTests, site } from './smoke.mjs'`.

import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

// The Chromium flags that make WebGPU *and* WebGL2 render headless on the CPU (SwiftShader)
// and make WebGPU frames show in screenshots. Playwright adds `--headless` and a fresh profile.
export const CHROMIUM_ARGS = [
  '--no-sandbox',
  '--enable-unsafe-webgpu',
  '--enable-features=Vulkan',
  '--use-vulkan=swiftshader',
  '--use-angle=swiftshader',
  '--enable-unsafe-swiftshader',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];

// Where the site is and where screenshots go.
export function site() {
  const url = process.env.RM501_URL ?? 'http://127.0.0.1:8080/';
  const outDir = process.env.RM501_OUT ?? join(import.meta.dirname, 'out');
  mkdirSync(outDir, { recursive: true });
  return { url: url.endsWith('/') ? url : `${url}/`, outDir };
}

// Launches the system Chromium (never a downloaded one).
export function launchChromium() {
  return chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: CHROMIUM_ARGS,
  });
}

// Runs `[name, async fn]` pairs one after another, prints libtest-style lines, and sets the
// exit code. Each test gets `timeoutMs`.
export async function runTests(tests, { timeoutMs = 120_000 } = {}) {
  const started = Date.now();
  // `RM501_E2E_ONLY=part` runs only the tests whose name contains `part` (for reruns by hand).
  const only = process.env.RM501_E2E_ONLY;
  if (only) tests = tests.filter(([name]) => name.includes(only));
  let passed = 0;
  let failed = 0;
  console.log(`\nrunning ${tests.length} tests`);
  for (const [name, body] of tests) {
    let timer;
    try {
      await Promise.race([
        body(),
        new Promise((_, reject) => {
          timer = setTimeout(() => reject(new Error(`timed out after ${timeoutMs} ms`)), timeoutMs);
        }),
      ]);
      passed += 1;
      console.log(`test ${name} ... ok`);
    } catch (error) {
      failed += 1;
      console.log(`test ${name} ... FAILED\n    ${String(error?.stack ?? error).replaceAll('\n', '\n    ')}`);
    } finally {
      clearTimeout(timer);
    }
  }
  const secs = ((Date.now() - started) / 1000).toFixed(2);
  const verdict = failed === 0 ? 'ok' : 'FAILED';
  console.log(`\ntest result: ${verdict}. ${passed} passed; ${failed} failed; 0 ignored; finished in ${secs}s`);
  process.exitCode = failed === 0 ? 0 : 1;
  return { passed, failed };
}

// Throws with `message` unless `condition` holds.
export function check(condition, message) {
  if (!condition) throw new Error(message);
}

const BUNDLES = ['webgpu', 'webgl'];

async function main() {
  const { url, outDir } = site();
  const browser = await launchChromium();
  const newPage = async () => {
    const page = await browser.newPage({ viewport: { width: 1024, height: 768 } });
    // Same origin as the site, so module imports need no CORS.
    await page.goto(`${url}sizes.json`);
    return page;
  };

  // The bundles' content-hashed file names (below the site), from dist/sizes.json.
  const bundleFiles = async () => (await fetch(`${url}sizes.json`)).json();

  const tests = [
    ['index_html_is_served', async () => {
      const response = await fetch(url);
      check(response.status === 200, `GET / gave ${response.status}: web/index.html missing?`);
      const type = response.headers.get('content-type') ?? '';
      check(type.startsWith('text/html'), `GET / has Content-Type ${type}`);
    }],
    ['bundles_are_served_with_their_mime_types', async () => {
      const sizes = await bundleFiles();
      for (const bundle of BUNDLES) {
        for (const [file, type] of [[sizes[bundle].wasm_file, 'application/wasm'], [sizes[bundle].js_file, 'text/javascript']]) {
          const response = await fetch(`${url}${file}`, { method: 'HEAD' });
          check(response.status === 200, `HEAD ${file} gave ${response.status}`);
          const got = response.headers.get('content-type') ?? '';
          check(got.startsWith(type), `${file} has Content-Type ${got}, wanted ${type}`);
          check(Number(response.headers.get('content-length')) > 0, `${file} is empty`);
        }
      }
    }],
    ['missing_files_are_404', async () => {
      const response = await fetch(`${url}no/such/file.js`);
      check(response.status === 404, `missing file gave ${response.status}`);
    }],
    ['sizes_json_lists_both_bundles', async () => {
      const sizes = await (await fetch(`${url}sizes.json`)).json();
      for (const bundle of BUNDLES) {
        check(sizes[bundle]?.wasm_gzip_bytes > 0, `sizes.json has no ${bundle} entry: ${JSON.stringify(sizes)}`);
        check(/-[0-9a-f]{8,}\.wasm$/.test(sizes[bundle].wasm_file) && /-[0-9a-f]{8,}\.js$/.test(sizes[bundle].js_file),
          `sizes.json names no content-hashed files for ${bundle}: ${JSON.stringify(sizes[bundle])}`);
      }
    }],
    ['chromium_offers_a_webgpu_adapter', async () => {
      const page = await newPage();
      const adapter = await page.evaluate(async () => {
        if (!navigator.gpu) return 'no navigator.gpu';
        const found = await navigator.gpu.requestAdapter();
        return found ? 'ok' : 'requestAdapter() gave null';
      });
      await page.close();
      check(adapter === 'ok', `WebGPU: ${adapter} (check the Chromium flags)`);
    }],
    ['chromium_offers_webgl2', async () => {
      const page = await newPage();
      const ok = await page.evaluate(() => !!document.createElement('canvas').getContext('webgl2'));
      await page.close();
      check(ok, 'no WebGL2 context');
    }],
    ...BUNDLES.map((bundle) => [`${bundle}_bundle_instantiates`, async () => {
      const moduleFile = (await bundleFiles())[bundle].js_file;
      const page = await newPage();
      const result = await page.evaluate(async (moduleUrl) => {
        try {
          const module = await import(moduleUrl);
          await module.default();
          return 'ok';
        } catch (error) {
          return String(error?.stack ?? error);
        }
      }, `${url}${moduleFile}`);
      await page.close();
      check(result === 'ok', `${moduleFile} failed to load: ${result}`);
    }]),
    ['page_opens_without_errors', async () => {
      const page = await browser.newPage({ viewport: { width: 1024, height: 768 } });
      const errors = [];
      page.on('pageerror', (error) => errors.push(`pageerror: ${error.message}`));
      page.on('console', (message) => {
        if (message.type() === 'error') errors.push(`console.error: ${message.text()}`);
      });
      const response = await page.goto(url, { waitUntil: 'load' });
      check(response?.status() === 200, `page gave ${response?.status()}`);
      await page.waitForTimeout(3000);
      await page.screenshot({ path: join(outDir, 'smoke-page.png') });
      await page.close();
      check(errors.length === 0, errors.join('\n'));
    }],
  ];

  try {
    await runTests(tests);
  } finally {
    await browser.close();
  }
}

if (import.meta.url === pathToFileURL(process.argv[1] ?? '').href) {
  main().catch((error) => {
    console.error(error);
    process.exitCode = 1;
  });
}
