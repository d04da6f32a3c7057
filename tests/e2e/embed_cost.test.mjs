// Figures of the embeddable element (issue 11 "Tests and figures"), on both backends: the time
// from navigation to the first frame of a page with one element and with three; the transfer
// size of an element page; the CPU per frame with three elements visible while all three move
// (each element's whole rAF callback, `frameStats().page_*`, and its `frame()` call). Three
// elements on WebGL2 also jog independently and fire their events, like the WebGPU ones in
// embed.test.mjs.
//
// Run: RM501_URL=http://127.0.0.1:8799/ node tests/e2e/embed_cost.test.mjs (dist/ served there).

import { check, launchChromium, runTests, site } from './smoke.mjs';

const { url } = site();
const CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self'; img-src 'self' data: blob:; connect-src 'self'; object-src 'none'; base-uri 'self'; form-action 'self'";
const PAGE = `${url}examples/__embed-cost.html`;

/** A page with `count` elements of `backend`, laid out so all are visible at 1280 × 800. */
function pageWith(count, backend) {
  const elements = Array.from({ length: count }, (_, k) =>
    `<rm501-teachbox id="e${k}" backend="${backend}" panels="view" joints="${-20 + 20 * k},60,-60,-60,0"></rm501-teachbox>`).join('\n');
  return `<!doctype html><html lang="en"><head><meta charset="utf-8">
<meta http-equiv="Content-Security-Policy" content="${CSP}"><title>cost</title>
<link rel="stylesheet" href="examples.css">
<script type="module" src="../rm501-teachbox.js"></script></head>
<body><main class="pair">${elements}</main></body></html>`;
}

/** Opens the page with `count` elements; resolves with the page and the ms until all are ready and drew a frame. */
async function open(browser, count, backend) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 } });
  await context.route(PAGE, (route) => route.fulfill({ contentType: 'text/html', body: pageWith(count, backend) }));
  const page = await context.newPage();
  const problems = [];
  page.on('pageerror', (error) => problems.push(`pageerror: ${error.message}`));
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console.error: ${message.text()}`);
  });
  await page.goto(PAGE, { waitUntil: 'load' });
  await page.waitForFunction((n) => {
    const all = [...document.querySelectorAll('rm501-teachbox')];
    return all.length === n && all.every((e) => e.ready && e.frameCount > 0);
  }, count, { timeout: 90_000, polling: 'raf' });
  const readyMs = await page.evaluate(() => performance.now());
  return { context, page, readyMs, problems };
}

const browser = await launchChromium();
const figures = [];
try {
  await runTests(['webgpu', 'webgl2'].map((backend) => [`${backend}_one_and_three_elements`, async () => {
    const one = await open(browser, 1, backend);
    // Transfer size: every response of the page (the HTML, the module, the bundle).
    const transfer = await one.page.evaluate(() => {
      const entries = performance.getEntriesByType('resource');
      return {
        bytes: entries.reduce((sum, e) => sum + e.transferSize, 0),
        decoded: entries.reduce((sum, e) => sum + e.decodedBodySize, 0),
        files: entries.length,
      };
    });
    check(one.problems.length === 0, one.problems.join('\n'));
    await one.context.close();
    const three = await open(browser, 3, backend);
    const { page } = three;
    const states = await page.evaluate(() => [...document.querySelectorAll('rm501-teachbox')].map((e) => e.state().joints_deg[0]));
    check(states.every((j, k) => Math.abs(j - (-20 + 20 * k)) < 1e-9), `each starts at its own joints: ${states}`);
    // All three move (a slow J5 turn each, so every frame draws): the CPU of each element's frame.
    const started = await page.evaluate(() => [...document.querySelectorAll('rm501-teachbox')].map((e) => {
      e.resetFrameStats();
      e.setOverride(5);
      e.setMode('joint');
      e.setStep(90);
      return e.jog('j5+');
    }));
    check(started.every((r) => r === null), `jogs: ${started}`);
    await page.waitForTimeout(4000);
    const stats = await page.evaluate(() => [...document.querySelectorAll('rm501-teachbox')].map((e) => ({ ...e.frameStats(), moving: e.state().moving })));
    check(stats.every((s) => s.moving && s.page_frames >= 5), `all three render while moving: ${JSON.stringify(stats.map((s) => [s.page_frames, s.moving]))}`);
    // One element stopped: the others go on.
    await page.evaluate(() => document.getElementById('e1').stop());
    const after = await page.evaluate(() => [...document.querySelectorAll('rm501-teachbox')].map((e) => e.state().moving));
    check(after.join() === 'true,false,true', `stop on one leaves the others moving: ${after}`);
    const median = (key) => stats.map((s) => s[key]);
    const line = `${backend}: first frame, 1 element ${one.readyMs.toFixed(0)} ms, 3 elements ${three.readyMs.toFixed(0)} ms after navigation; `
      + `transfer ${(transfer.bytes / 1024).toFixed(1)} KiB over the wire (${(transfer.decoded / 1024).toFixed(1)} KiB decoded, ${transfer.files} files); `
      + `3 visible elements moving: per element and frame, whole callback median ${median('page_median_ms').map((v) => v.toFixed(2)).join('/')} ms, `
      + `p99 ${median('page_p99_ms').map((v) => v.toFixed(2)).join('/')} ms; frame() median ${median('median_ms').map((v) => v.toFixed(2)).join('/')} ms `
      + `(${stats[0].page_frames} frames in 4 s; headless SwiftShader)`;
    figures.push(line);
    console.log(`measure: ${line}`);
    check(three.problems.length === 0, three.problems.join('\n'));
    await three.context.close();
  }]), { timeoutMs: 240_000 });
} finally {
  await browser.close();
}
