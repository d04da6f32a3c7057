// Bundle size budget: the WebGPU bundle (wasm + JS glue, gzip -9, as `cargo xtask dist` writes
// them to dist/sizes.json) may grow by at most 5 % over its size before issue 7's restructuring
// (commit a29bba4: 149 610 bytes). The WebGL2 bundle is reported only.

import { check, runTests, site } from './smoke.mjs';

const { url } = site();
/** WebGPU bundle, total gzip bytes, at a29bba4 (before the crate split and the typed edge). */
const WEBGPU_BASELINE_GZIP_BYTES = 149_610;
/** WebGL2 bundle, total gzip bytes, at a29bba4. */
const WEBGL_BASELINE_GZIP_BYTES = 799_043;
const MAX_GROWTH = 0.05;

async function main() {
  await runTests([
    ['webgpu_bundle_within_five_percent_of_its_size_before_issue_7', async () => {
      const sizes = await (await fetch(`${url}sizes.json`)).json();
      const webgpu = sizes.webgpu.total_gzip_bytes;
      const webgl = sizes.webgl.total_gzip_bytes;
      const growth = (bytes, base) => `${(((bytes - base) / base) * 100).toFixed(2)} %`;
      console.log(`measure: WebGPU bundle ${webgpu} B gzip (baseline ${WEBGPU_BASELINE_GZIP_BYTES} B, ${growth(webgpu, WEBGPU_BASELINE_GZIP_BYTES)}); ` +
        `WebGL2 bundle ${webgl} B gzip (baseline ${WEBGL_BASELINE_GZIP_BYTES} B, ${growth(webgl, WEBGL_BASELINE_GZIP_BYTES)})`);
      check(webgpu <= WEBGPU_BASELINE_GZIP_BYTES * (1 + MAX_GROWTH),
        `the WebGPU bundle grew to ${webgpu} B gzip, more than 5 % over ${WEBGPU_BASELINE_GZIP_BYTES} B`);
    }],
  ]);
}

main().catch((error) => {
  console.error(error);
  process.exitCode = 1;
});
