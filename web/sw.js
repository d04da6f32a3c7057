// @ts-check
// The service worker: a page visited once works offline (a lecture hall without network), and a
// new deploy replaces the cached one on the next visit (docs/DEPLOY.md).
//
// `cargo xtask dist` writes the two lines with the markers: the deploy's version (a hash over the
// whole site) and every URL to precache, relative to this script, whose folder is the scope.
// Served from web/ as it is, the worker caches nothing ahead and only keeps what was fetched.
//
// - install: caches every precache URL in `rm501-<version>` (fresh from the network, not the
//   HTTP cache), then takes over without waiting for old tabs to close;
// - fetch, content-hashed names (`name-<hex>.js|wasm|css`): cache first; such a file never
//   changes, a new content is a new name;
// - fetch, everything else (navigations, index.html, rm501-teachbox.js, examples/, icons):
//   network first, the answer kept in the cache, the cache when the network fails or is slower
//   than NETWORK_TIMEOUT_MS;
// - activate: deletes every other `rm501-` cache. It does not claim pages that opened without
//   a worker: the first visit stays on the network to its end (a page half served by each is
//   avoided, and a test's request routing keeps seeing its requests); the next visit is served
//   by the worker. A new worker replaces the old one at once (skipWaiting), also in open tabs.
//
// Type-checked with the page's DOM library (jsconfig.json), so the worker's own types are
// spelled out here.

const VERSION = 'dev'; // __RM501_VERSION__
/** @type {string[]} */
const PRECACHE = []; // __RM501_PRECACHE__

/** @typedef {Event & { waitUntil(promise: Promise<unknown>): void }} WaitingEvent */
/** @typedef {WaitingEvent & { request: Request, respondWith(response: Promise<Response>): void }} RequestEvent */
/**
 * The parts of the worker's global scope used here.
 * @typedef {object} WorkerScope
 * @property {{ href: string, origin: string }} location
 * @property {ServiceWorkerRegistration} registration
 * @property {() => Promise<void>} skipWaiting
 * @property {((type: 'install' | 'activate', listener: (event: WaitingEvent) => void) => void)
 *   & ((type: 'fetch', listener: (event: RequestEvent) => void) => void)} addEventListener
 */

const sw = /** @type {WorkerScope} */ (/** @type {unknown} */ (self));

const CACHE_PREFIX = 'rm501-';
const CACHE = `${CACHE_PREFIX}${VERSION}`;
/** How long a network-first request waits before a cached answer is used instead. */
const NETWORK_TIMEOUT_MS = 4000;
/** A content-hashed file name, as `cargo xtask dist` writes it. */
const HASHED = /-[0-9a-f]{8,}\.(?:js|mjs|wasm|css)$/;

sw.addEventListener('install', (event) => {
  event.waitUntil((async () => {
    const cache = await caches.open(CACHE);
    await cache.addAll(PRECACHE.map((url) => new Request(new URL(url, sw.location.href), { cache: 'reload' })));
    await sw.skipWaiting();
  })());
});

sw.addEventListener('activate', (event) => {
  event.waitUntil((async () => {
    const names = await caches.keys();
    await Promise.all(names
      .filter((name) => name.startsWith(CACHE_PREFIX) && name !== CACHE)
      .map((name) => caches.delete(name)));
  })());
});

sw.addEventListener('fetch', (event) => {
  const request = event.request;
  if (request.method !== 'GET') return;
  const url = new URL(request.url);
  if (url.origin !== sw.location.origin || !url.href.startsWith(sw.registration.scope)) return;
  event.respondWith(HASHED.test(url.pathname) ? cacheFirst(request) : networkFirst(request));
});

/**
 * The cached answer, else the network's (then cached).
 * @param {Request} request
 */
async function cacheFirst(request) {
  const cached = await caches.match(request, { ignoreSearch: true });
  if (cached) return cached;
  const response = await fetch(request);
  if (response.ok) await keep(request, response.clone());
  return response;
}

/**
 * The network's answer (then cached), else the cached one; a navigation falls back to the page.
 * @param {Request} request
 */
async function networkFirst(request) {
  const network = fetch(request).then(async (response) => {
    if (response.ok) await keep(request, response.clone());
    return response;
  });
  network.catch(() => {}); // a failure after the cached answer won is no error
  /** @type {Promise<Response | undefined>} */
  const late = new Promise((resolve) => setTimeout(() => resolve(cached(request)), NETWORK_TIMEOUT_MS));
  try {
    const answer = await Promise.race([network, late]);
    if (answer) return answer;
    return await network;
  } catch (error) {
    const fallback = await cached(request);
    if (fallback) return fallback;
    throw error;
  }
}

/**
 * The cached answer to `request`: the same URL (any query), or for a navigation the scope's page.
 * @param {Request} request
 * @returns {Promise<Response | undefined>}
 */
async function cached(request) {
  const cache = await caches.open(CACHE);
  const same = await cache.match(request, { ignoreSearch: true });
  if (same || request.mode !== 'navigate') return same;
  return cache.match(new URL('./', sw.registration.scope).href);
}

/**
 * Keeps `response` in this version's cache (a full answer only; no opaque or partial ones).
 * @param {Request} request
 * @param {Response} response
 */
async function keep(request, response) {
  if (response.status !== 200 || response.type !== 'basic') return;
  try {
    const cache = await caches.open(CACHE);
    await cache.put(request, response);
  } catch {
    // A full storage quota only means less works offline.
  }
}
