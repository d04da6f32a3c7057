// Bundle size budget: the WebGPU bundle (wasm + JS glue, gzip -9, as `cargo xtask dist` writes
// them to dist/sizes.json) may grow by at most 10 % over its size before issue 8's programs,
// documents and pose keys (commit 953fd13: 149 362 bytes; issue 7 had held it within 5 % of
// a29bba4's 149 610). The WebGL2 bundle is reported only.

import { check, runTests, site } from './smoke.mjs';

const { url } = site();
/** WebGPU bundle, total gzip bytes, at 953fd13 (before issue 8). */
const WEBGPU_BASELINE_GZIP_BYTES = 149_362;
/** WebGL2 bundle, total gzip bytes, at 953fd13. */
const WEBGL_BASELINE_GZIP_BYTES = 799_610;
const MAX_GROWTH = 0.10;

async function main() {
  await runTests([
    ['webgpu_bundle_within_ten_percent_of_its_size_before_issue_8', async () => {
      const sizes = await (await fetch(`${url}sizes.json`)).json();
      const webgpu = sizes.webgpu.total_gzip_bytes;
      const webgl = sizes.webgl.total_gzip_bytes;
      const growth = (bytes, base) => `${(((bytes - base) / base) * 100).toFixed(2)} %`;
      console.log(`measure: WebGPU bundle ${webgpu} B gzip (baseline ${WEBGPU_BASELINE_GZIP_BYTES} B, ${growth(webgpu, WEBGPU_BASELINE_GZIP_BYTES)}); ` +
        `WebGL2 bundle ${webgl} B gzip (baseline ${WEBGL_BASELINE_GZIP_BYTES} B, ${growth(webgl, WEBGL_BASELINE_GZIP_BYTES)})`);
      check(webgpu <= WEBGPU_BASELINE_GZIP_BYTES * (1 + MAX_GROWTH),
        `the WebGPU bundle grew to ${webgpu} B gzip, more than 10 % over ${WEBGPU_BASELINE_GZIP_BYTES} B`);
    }],
  ]);
}

main().catch((error) => {
  console.error(error);
  process.exitCode = 1;
});
