// @ts-check
// Registers the service worker (sw.js, beside this module) so that a page visited once works
// offline and a new deploy arrives on the next visit (docs/DEPLOY.md). Shared by the page and the
// embeddable element; the scope is this module's own folder, so the site works from any sub-path.

/**
 * Registers `sw.js` for this module's folder, after the page has loaded (the worker's precache
 * does not compete with the first load). A no-op without `navigator.serviceWorker` (old
 * browsers, insecure origins), on `file:`, or when this module comes from another origin than the
 * page (an embedding page cannot register a worker for the site it loads from); never throws.
 * @returns {Promise<ServiceWorkerRegistration | null>} the registration, or null when there is none
 */
export function registerOffline() {
  try {
    const scope = new URL('./', import.meta.url);
    if (!('serviceWorker' in navigator) || location.protocol === 'file:' || scope.origin !== location.origin) {
      return Promise.resolve(null);
    }
    const worker = new URL('./sw.js', import.meta.url);
    const loaded = document.readyState === 'complete'
      ? Promise.resolve()
      : new Promise((resolve) => window.addEventListener('load', () => resolve(undefined), { once: true }));
    return loaded
      .then(() => navigator.serviceWorker.register(worker.href, { scope: scope.href, type: 'classic', updateViaCache: 'none' }))
      .catch(() => null);
  } catch {
    return Promise.resolve(null);
  }
}
