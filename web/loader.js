// @ts-check
// Loads the wasm handle: the WebGPU bundle when the browser offers an adapter, else the WebGL2
// one. Shared by the page (app.js) and the embeddable element (rm501-teachbox.js): each bundle's
// module is fetched and instantiated once per page, however many canvases get a handle from it.
//
// The bundle URLs are written as plain string literals, relative to this module: `cargo xtask
// dist` rewrites them to the content-hashed names it writes.

/** @typedef {import('./types/handle').TeachboxHandle} TeachboxHandle */
/** @typedef {import('./types/handle').TeachboxModule} TeachboxModule */

/** @typedef {'webgpu' | 'webgl'} Bundle */

/** The bundles' entry modules, by bundle (resolved against this module's URL). */
export const BUNDLE_URLS = {
  webgpu: new URL('./pkg/webgpu/rm501_teachbox.js', import.meta.url).href,
  webgl: new URL('./pkg/webgl/rm501_teachbox.js', import.meta.url).href,
};

/** @type {Map<Bundle, Promise<TeachboxModule>>} each bundle's module, instantiated once */
const modules = new Map();

/** @type {Promise<boolean> | null} whether WebGPU offers an adapter (asked once per page) */
let webgpuAnswer = null;

/** @param {unknown} error */
export function errorText(error) {
  if (typeof error === 'object' && error !== null && 'message' in error) return String(error.message);
  return String(error);
}

/** Whether `navigator.gpu` gives an adapter (asked once per page; a failure counts as no). */
export function webgpuAdapterAvailable() {
  webgpuAnswer ??= (async () => {
    if (!navigator.gpu) return false;
    try {
      return (await navigator.gpu.requestAdapter()) !== null;
    } catch {
      return false;
    }
  })();
  return webgpuAnswer;
}

/**
 * The module of `bundle`, fetched and instantiated on the first call (a failed load is tried
 * again on the next call).
 * @param {Bundle} bundle
 * @returns {Promise<TeachboxModule>}
 */
export function loadModule(bundle) {
  let module = modules.get(bundle);
  if (!module) {
    module = (async () => {
      /** @type {TeachboxModule} */
      const loaded = await import(BUNDLE_URLS[bundle]);
      await loaded.default();
      return loaded;
    })();
    module.catch(() => modules.delete(bundle));
    modules.set(bundle, module);
  }
  return module;
}

/**
 * The bundles to try for `backend` (`webgpu`, `webgl2`, or anything else for automatic), best
 * first. `webgl2` hides `navigator.gpu` from wgpu, which would otherwise pick WebGPU.
 * @param {string | null} backend
 * @returns {Promise<Bundle[]>}
 */
export async function bundlesFor(backend) {
  /** @type {Bundle[]} */
  const bundles = [];
  if (backend === 'webgl2') {
    Object.defineProperty(navigator, 'gpu', { value: undefined, configurable: true });
  } else if (await webgpuAdapterAvailable()) {
    bundles.push('webgpu');
  }
  if (backend !== 'webgpu') bundles.push('webgl');
  return bundles;
}

/**
 * A canvas that had a context of one kind cannot get another: swap in a fresh one.
 * @param {HTMLCanvasElement} old
 * @returns {HTMLCanvasElement}
 */
export function freshCanvas(old) {
  const canvas = /** @type {HTMLCanvasElement} */ (old.cloneNode(false));
  old.replaceWith(canvas);
  return canvas;
}

/**
 * Sizes the drawing buffer to the canvas' CSS size × devicePixelRatio.
 * @param {HTMLCanvasElement} canvas
 */
export function sizeCanvas(canvas) {
  const dpr = window.devicePixelRatio || 1;
  canvas.width = Math.max(1, Math.round(canvas.clientWidth * dpr));
  canvas.height = Math.max(1, Math.round(canvas.clientHeight * dpr));
}

/**
 * A handle on `canvas` from the best bundle `backend` allows. A bundle that fails swaps in a
 * fresh canvas before the next is tried; the canvas the handle draws on is returned with it.
 * @param {HTMLCanvasElement} canvas
 * @param {string | null} backend
 * @returns {Promise<{ handle: TeachboxHandle, canvas: HTMLCanvasElement }>}
 */
export async function createHandle(canvas, backend) {
  sizeCanvas(canvas);
  const bundles = await bundlesFor(backend);
  const errors = [];
  for (const bundle of bundles) {
    try {
      const module = await loadModule(bundle);
      const handle = await module.Teachbox.create(canvas);
      return { handle, canvas };
    } catch (error) {
      errors.push(`pkg/${bundle}: ${errorText(error)}`);
      canvas = freshCanvas(canvas);
      sizeCanvas(canvas);
    }
  }
  if (bundles.length === 0) errors.push(`no bundle fits ?backend=${backend}`);
  throw new Error(errors.join('\n'));
}
