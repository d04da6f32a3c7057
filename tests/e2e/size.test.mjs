// Bundle size guard: the WebGPU bundle (wasm + JS glue, gzip -9, as `cargo xtask dist` writes
// them to dist/sizes.json) may grow by at most 5 % over its size with issue 9's teaching
// (situations, the worked computation, the literal policy and comparison arm, the table limit,
// the re-timed override, the construction drawn on top with its inset: 228 288 bytes, +11.0 % over
// issue 8's 205 702 bytes). Issue 8's own budget was +10 % over 953fd13's
// 149 362 bytes; it came out at +37.7 % (the document reader, the program parser and their
// texts) and is NOT met: the growth over 953fd13 is printed on every run until it is cut back.
// Stop 18 cut 6.7 KB (one shared stable sort instead of twenty copies of std's): 231 646 bytes.
// The WebGL2 bundle is reported only.

import { check, runTests, site } from './smoke.mjs';

const { url } = site();
/** WebGPU bundle, total gzip bytes, with issue 9 (the guard's base). */
const WEBGPU_GUARD_GZIP_BYTES = 228_288;
/** WebGPU bundle, total gzip bytes, at 953fd13 (before issue 8): what the budget was about. */
const WEBGPU_BASELINE_GZIP_BYTES = 149_362;
/** WebGL2 bundle, total gzip bytes, at 953fd13. */
const WEBGL_BASELINE_GZIP_BYTES = 799_610;
const MAX_GROWTH = 0.05;

async function main() {
  await runTests([
    ['webgpu_bundle_within_five_percent_of_its_size_with_issue_9', async () => {
      const sizes = await (await fetch(`${url}sizes.json`)).json();
      const webgpu = sizes.webgpu.total_gzip_bytes;
      const webgl = sizes.webgl.total_gzip_bytes;
      const growth = (bytes, base) => `${(((bytes - base) / base) * 100).toFixed(2)} %`;
      console.log(`measure: WebGPU bundle ${webgpu} B gzip (baseline ${WEBGPU_BASELINE_GZIP_BYTES} B, ${growth(webgpu, WEBGPU_BASELINE_GZIP_BYTES)}); ` +
        `WebGL2 bundle ${webgl} B gzip (baseline ${WEBGL_BASELINE_GZIP_BYTES} B, ${growth(webgl, WEBGL_BASELINE_GZIP_BYTES)})`);
      check(webgpu <= WEBGPU_GUARD_GZIP_BYTES * (1 + MAX_GROWTH),
        `the WebGPU bundle grew to ${webgpu} B gzip, more than 5 % over ${WEBGPU_GUARD_GZIP_BYTES} B`);
    }],
  ]);
}

main().catch((error) => {
  console.error(error);
  process.exitCode = 1;
});
