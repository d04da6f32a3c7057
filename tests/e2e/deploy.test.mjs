// `dist/` deploys anywhere (issue 11 §3): served from a sub-path by a plain static server it
// loads with every request inside the sub-path; every script, style sheet and wasm it loads has
// a content-hashed name (except the names that are kept); each `.gz` / `.br` decompresses to
// its asset; after one visit the service worker serves the page with the network gone; a new
// deploy (one asset and the worker's version changed) arrives on the next visit. When dist/ has
// the element's demo pages (examples/), one of them loads offline as well.
//
// Serves dist/ itself (RM501_DIST, default the repository's dist/) with node's http module
// under SUB_PATH on a free port, so it ignores RM501_URL. Run after `cargo xtask dist`:
// `cd tests/e2e && node deploy.test.mjs`.

import { createHash } from 'node:crypto';
import { cpSync, existsSync, mkdtempSync, readdirSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { createServer } from 'node:http';
import { tmpdir } from 'node:os';
import { extname, join, relative, resolve, sep } from 'node:path';
import { brotliDecompressSync, gunzipSync } from 'node:zlib';
import { check, launchChromium, runTests } from './smoke.mjs';

const DIST = resolve(process.env.RM501_DIST ?? join(import.meta.dirname, '..', '..', 'dist'));
const SUB_PATH = '/kurs/robotik/rm501/';
/** A content-hashed name as `cargo xtask dist` writes it. */
const HASHED = /-[0-9a-f]{8,}\.(?:js|mjs|wasm|css)$/;
/** Files that keep their names (relative to the site). */
const KEPT = (path) => ['rm501-teachbox.js', 'sw.js'].includes(path) || path.startsWith('examples/');
/** A demo page of the element, when dist/ has them (the first in name order). */
const EXAMPLE = existsSync(join(DIST, 'examples'))
  ? readdirSync(join(DIST, 'examples')).filter((name) => name.endsWith('.html')).sort().map((name) => `examples/${name}`)[0]
  : undefined;
const COMPRESSED = new Set(['.js', '.mjs', '.wasm', '.css', '.html', '.svg', '.json']);
const TYPES = {
  '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8', '.wasm': 'application/wasm', '.json': 'application/json', '.svg': 'image/svg+xml',
};

/** Every file below `dir`, as paths relative to it with `/`. */
function walk(dir, base = dir) {
  return readdirSync(dir).flatMap((name) => {
    const path = join(dir, name);
    return statSync(path).isDirectory() ? walk(path, base) : [relative(base, path).split(sep).join('/')];
  });
}

/**
 * A static server for `site.root` under SUB_PATH: anything else is 404, every request path is
 * logged, and with `site.down` every connection is dropped (the network is gone).
 */
function startServer(site) {
  const server = createServer((request, response) => {
    const path = decodeURIComponent(new URL(request.url ?? '/', 'http://x').pathname);
    site.log.push(path);
    if (site.down) {
      request.socket.destroy();
      return;
    }
    if (!path.startsWith(SUB_PATH)) {
      response.writeHead(404).end();
      return;
    }
    let file = resolve(site.root, `.${path.slice(SUB_PATH.length - 1)}`);
    if (existsSync(file) && statSync(file).isDirectory()) file = join(file, 'index.html');
    if (!file.startsWith(site.root + sep) || !existsSync(file)) {
      response.writeHead(404).end();
      return;
    }
    response.writeHead(200, {
      'Content-Type': TYPES[extname(file)] ?? 'application/octet-stream',
      'Cache-Control': HASHED.test(file) ? 'public, max-age=31536000, immutable' : 'no-cache',
    });
    response.end(request.method === 'HEAD' ? undefined : readFileSync(file));
  });
  return new Promise((done) => server.listen(0, '127.0.0.1', () => done(server)));
}

/** The next deploy: a copy of `root` whose style sheet has one rule more (so a new hashed name)
 * and whose worker has that name and a new version. Returns the folder and the new version. */
function nextDeploy(root) {
  const next = mkdtempSync(join(tmpdir(), 'rm501-deploy-'));
  cpSync(root, next, { recursive: true });
  const index = readFileSync(join(next, 'index.html'), 'utf8');
  const style = /href="(style-[0-9a-f]{8,}\.css)"/.exec(index)?.[1];
  check(style, 'index.html links no hashed style sheet');
  const css = `${readFileSync(join(next, style), 'utf8')}\n:root { --rm501-deploy: 2; }\n`;
  const newStyle = `style-${createHash('sha256').update(css).digest('hex').slice(0, 10)}.css`;
  writeFileSync(join(next, newStyle), css);
  writeFileSync(join(next, 'index.html'), index.replace(style, newStyle));
  const version = 'next-deploy-2';
  const worker = readFileSync(join(next, 'sw.js'), 'utf8');
  check(/^const VERSION = "[0-9a-f]{16}";$/m.test(worker), 'dist/sw.js has no version written by xtask');
  writeFileSync(join(next, 'sw.js'), worker.replaceAll(style, newStyle).replace(/^const VERSION = ".*";$/m, `const VERSION = "${version}";`));
  return { next, version };
}

/** Waits until the page has its handle and drew its first frame. */
async function waitForPage(page, problems) {
  try {
    await page.waitForFunction(() => window.teachbox && typeof window.rm501FirstFrameMs === 'number', null, { timeout: 60_000 });
  } catch (error) {
    throw new Error(`the page did not load: ${error.message}\n${problems.join('\n')}`);
  }
}

async function main() {
  check(existsSync(join(DIST, 'index.html')), `no ${DIST}/index.html: run \`cargo xtask dist\``);
  const site = { root: DIST, down: false, log: [] };
  const server = await startServer(site);
  const url = `http://127.0.0.1:${server.address().port}${SUB_PATH}`;
  const browser = await launchChromium();
  const context = await browser.newContext({ viewport: { width: 1024, height: 768 } });
  const page = await context.newPage();
  const problems = [];
  const loaded = [];
  page.on('pageerror', (error) => problems.push(`pageerror: ${error.message}`));
  page.on('console', (message) => {
    if (message.type() === 'error') problems.push(`console.error: ${message.text()}`);
  });
  page.on('request', (request) => loaded.push(request.url()));
  const cleanups = [];

  try {
    await runTests([
      ['precompressed_copies_decompress_to_their_assets', async () => {
        const files = walk(DIST);
        const assets = files.filter((path) => COMPRESSED.has(extname(path)));
        check(assets.length >= 10, `only ${assets.length} assets in dist/`);
        for (const path of assets) {
          const bytes = readFileSync(join(DIST, path));
          for (const [suffix, decompress] of [['.gz', gunzipSync], ['.br', brotliDecompressSync]]) {
            check(files.includes(path + suffix), `dist/${path}${suffix} is missing`);
            const back = decompress(readFileSync(join(DIST, path + suffix)));
            check(back.equals(bytes), `dist/${path}${suffix} does not decompress to dist/${path}`);
          }
        }
        console.log(`measure: ${assets.length} assets, each with .gz and .br`);
      }],
      ['the_page_loads_under_a_sub_path_with_hashed_names', async () => {
        const response = await page.goto(url, { waitUntil: 'load' });
        check(response?.status() === 200, `GET ${url} gave ${response?.status()}`);
        await waitForPage(page, problems);
        const outside = site.log.filter((path) => !path.startsWith(SUB_PATH));
        check(outside.length === 0, `requests left ${SUB_PATH}: ${outside.join(', ')}`);
        const names = loaded.filter((href) => href.startsWith('http')).map((href) => new URL(href).pathname);
        const leaving = names.filter((path) => !path.startsWith(SUB_PATH));
        check(leaving.length === 0, `the page asked outside ${SUB_PATH}: ${leaving.join(', ')}`);
        const assets = names.map((path) => path.slice(SUB_PATH.length)).filter((path) => /\.(?:js|mjs|wasm|css)$/.test(path));
        const unhashed = assets.filter((path) => !KEPT(path) && !HASHED.test(path));
        check(unhashed.length === 0, `loaded without a content hash: ${unhashed.join(', ')}`);
        check(assets.some((path) => path.endsWith('.wasm')) && assets.some((path) => path.endsWith('.css')),
          `no wasm or style sheet among ${assets.join(', ')}`);
        check(problems.length === 0, problems.join('\n'));
        console.log(`measure: ${assets.length} scripts, style sheets and wasm loaded, all hashed; first frame ${await page.evaluate(() => window.rm501FirstFrameMs.toFixed(0))} ms`);
      }],
      ['a_page_visited_once_loads_offline', async () => {
        // The first visit stays uncontrolled (sw.js claims no page); the worker is ready once active.
        await page.waitForFunction(async () => {
          const registration = await navigator.serviceWorker.getRegistration();
          return registration?.active?.state === 'activated';
        }, null, { timeout: 60_000, polling: 250 });
        const scope = await page.evaluate(async () => (await navigator.serviceWorker.getRegistration())?.scope);
        check(scope === url, `the worker's scope is ${scope}, wanted ${url}`);
        await context.setOffline(true);
        site.down = true;
        const served = site.log.length;
        try {
          await page.reload({ waitUntil: 'load' });
          await waitForPage(page, problems);
          check(await page.evaluate(() => navigator.serviceWorker.controller !== null), 'the offline page has no worker');
          check(problems.length === 0, problems.join('\n'));
        } finally {
          await context.setOffline(false);
          site.down = false;
        }
        console.log(`measure: offline reload, ${site.log.length - served} connection attempts reached the (dropped) server`);
      }],
      // With the embeddable element's demo pages in dist/ (issue 11 §1): one loads offline too.
      ...(EXAMPLE ? [['an_element_page_loads_offline', async () => {
        await context.setOffline(true);
        site.down = true;
        const example = await context.newPage();
        const errors = [];
        example.on('pageerror', (error) => errors.push(`pageerror: ${error.message}`));
        try {
          await example.goto(`${url}${EXAMPLE}`, { waitUntil: 'load' });
          await example.waitForFunction(() => {
            const elements = [...document.querySelectorAll('rm501-teachbox')];
            return elements.length > 0 && elements.every((element) => /** @type {any} */ (element).ready === true);
          }, null, { timeout: 60_000 });
        } finally {
          await example.close();
          await context.setOffline(false);
          site.down = false;
        }
        check(errors.length === 0, errors.join('\n'));
      }]] : []),
      ['a_new_deploy_arrives_on_the_next_visit', async () => {
        const { next, version } = nextDeploy(DIST);
        cleanups.push(() => rmSync(next, { recursive: true, force: true }));
        site.root = next;
        await page.goto(url, { waitUntil: 'load' });
        await waitForPage(page, problems);
        const marker = () => page.evaluate(() => getComputedStyle(document.documentElement).getPropertyValue('--rm501-deploy').trim());
        check(await marker() === '2', 'the next visit still shows the old deploy');
        await page.waitForFunction(async (wanted) => {
          const names = (await caches.keys()).filter((name) => name.startsWith('rm501-'));
          return names.length === 1 && names[0] === wanted;
        }, `rm501-${version}`, { timeout: 60_000, polling: 250 });
        // The new deploy is what now works offline.
        await context.setOffline(true);
        site.down = true;
        try {
          await page.reload({ waitUntil: 'load' });
          await waitForPage(page, problems);
          check(await marker() === '2', 'offline, the old deploy came back');
        } finally {
          await context.setOffline(false);
          site.down = false;
        }
        check(problems.length === 0, problems.join('\n'));
      }],
    ], { timeoutMs: 90_000 });
  } finally {
    for (const cleanup of cleanups) cleanup();
    await browser.close();
    server.close();
  }
}

main().catch((error) => {
  console.error(error);
  process.exitCode = 1;
});
