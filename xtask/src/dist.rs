//! `cargo xtask dist`: build the browser site into `dist/`.
//!
//! Two bundles of the web adapter `rm501-web`, each `cargo rustc --crate-type cdylib` (so the
//! profile's `lto` applies) → `wasm-bindgen --target web` → binaryen `wasm-opt -Oz`:
//! - `dist/pkg/webgpu/` — no features (WebGPU only, small);
//! - `dist/pkg/webgl/`  — feature `webgl` (WebGPU + wgpu's WebGL2 fallback, large).
//!
//! Both are named `rm501_teachbox.js` / `rm501_teachbox_bg.wasm`; the page's loader picks one.
//! `web/*` is copied to `dist/`, and the raw and gzip -9 sizes go to `dist/sizes.json`.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::process;
use crate::setup::{self, WASM_TARGET};
use crate::{Result, repo_root};

/// The cargo profile of the browser bundles (Cargo.toml: opt-level "z", lto, panic abort).
const PROFILE: &str = "wasm-release";

/// The package of the browser adapter and the file name of its wasm (`lib` name `rm501_web`).
const PACKAGE: &str = "rm501-web";
const LIB_NAME: &str = "rm501_web";

/// Output name of both bundles (`rm501_teachbox.js`, `rm501_teachbox_bg.wasm`).
const OUT_NAME: &str = "rm501_teachbox";

/// wasm features rustc 1.95 enables by default for wasm32-unknown-unknown; wasm-opt must accept
/// all that the module uses, or it refuses it / writes a module that fails to load.
const WASM_OPT_FEATURES: [&str; 6] = [
    "--enable-bulk-memory",
    "--enable-nontrapping-float-to-int",
    "--enable-sign-ext",
    "--enable-mutable-globals",
    "--enable-reference-types",
    "--enable-multivalue",
];

/// One browser bundle: the features of `rm501-web` it is built with and its folder under
/// `dist/pkg/`.
#[derive(Clone, Copy, Debug)]
pub struct Variant {
    /// Folder name under `dist/pkg/`.
    pub name: &'static str,
    /// The features of `rm501-web` it is built with.
    pub features: &'static [&'static str],
}

/// The two bundles, small first.
pub const VARIANTS: [Variant; 2] = [
    Variant {
        name: "webgpu",
        features: &[],
    },
    Variant {
        name: "webgl",
        features: &["webgl"],
    },
];

/// Byte sizes of one bundle.
#[derive(Clone, Copy, Debug, Default)]
pub struct BundleSizes {
    /// `rm501_teachbox_bg.wasm` after wasm-opt.
    pub wasm_bytes: u64,
    /// The same, gzip -9.
    pub wasm_gzip_bytes: u64,
    /// `rm501_teachbox.js` (wasm-bindgen glue).
    pub js_bytes: u64,
    /// The same, gzip -9.
    pub js_gzip_bytes: u64,
}

/// Installs what is missing, then builds `dist/`.
pub fn run() -> Result<Vec<(Variant, BundleSizes)>> {
    setup::run()?;
    build()
}

/// Builds `dist/` (assumes `setup` has run) and returns the sizes it also writes to `sizes.json`.
pub fn build() -> Result<Vec<(Variant, BundleSizes)>> {
    println!("== dist");
    let root = repo_root();
    let dist = root.join("dist");
    if dist.exists() {
        std::fs::remove_dir_all(&dist)
            .map_err(|error| format!("cannot remove {}: {error}", dist.display()))?;
    }
    let wasm_bindgen = setup::wasm_bindgen()?;
    let wasm_opt = setup::wasm_opt()?;
    let wasm = PathBuf::from(setup::metadata()?.target_directory)
        .join(WASM_TARGET)
        .join(PROFILE)
        .join(format!("{LIB_NAME}.wasm"));

    let mut sizes = Vec::new();
    for variant in VARIANTS {
        let out_dir = dist.join("pkg").join(variant.name);
        build_variant(variant, &wasm_bindgen, &wasm_opt, &wasm, &out_dir)?;
        sizes.push((variant, measure(&out_dir)?));
    }

    let web = root.join("web");
    if web.is_dir() {
        copy_dir(&web, &dist)?;
    } else {
        println!("dist: no web/ folder yet, only the bundles are in dist/");
    }
    let json = serde_json::to_string_pretty(&sizes_json(&sizes))?;
    std::fs::write(dist.join("sizes.json"), json + "\n")?;
    print_sizes(&sizes);
    Ok(sizes)
}

/// `cargo rustc` → `wasm-bindgen` → `wasm-opt` for one bundle; `wasm` is what cargo writes.
fn build_variant(
    variant: Variant,
    wasm_bindgen: &Path,
    wasm_opt: &Path,
    wasm: &Path,
    out_dir: &Path,
) -> Result<()> {
    let features = variant.features.join(",");
    let described = if features.is_empty() {
        "no features".to_owned()
    } else {
        format!("features `{features}`")
    };
    println!(
        "dist: {} ({described}) → {}",
        variant.name,
        out_dir.display()
    );
    let mut rustc = crate::cargo();
    rustc.args([
        "rustc",
        "--package",
        PACKAGE,
        "--lib",
        "--profile",
        PROFILE,
        "--target",
        WASM_TARGET,
    ]);
    if !features.is_empty() {
        rustc.args(["--features", &features]);
    }
    process::run(rustc.args(["--crate-type", "cdylib"]))?;
    process::run(
        Command::new(wasm_bindgen)
            .args([
                "--target",
                "web",
                "--no-typescript",
                "--out-name",
                OUT_NAME,
                "--out-dir",
            ])
            .arg(out_dir)
            .arg(wasm),
    )?;
    let bg_wasm = out_dir.join(format!("{OUT_NAME}_bg.wasm"));
    process::run(
        Command::new(wasm_opt)
            .arg("-Oz")
            .args(WASM_OPT_FEATURES)
            .arg(&bg_wasm)
            .arg("-o")
            .arg(&bg_wasm),
    )?;
    validate(&bg_wasm)
}

/// Checks the optimised module with V8 (node), when node is there, so a wasm-opt feature
/// mismatch fails the build instead of the page. The e2e smoke test also instantiates it.
fn validate(wasm: &Path) -> Result<()> {
    let Some(node) = process::find_on_path("node") else {
        return Ok(());
    };
    let script = "const b=require('fs').readFileSync(process.argv[1]);\
                  if(!WebAssembly.validate(b)){console.error('invalid wasm');process.exit(1)}";
    let valid = Command::new(node)
        .args(["-e", script])
        .arg(wasm)
        .status()?
        .success();
    if valid {
        Ok(())
    } else {
        Err(format!("{} does not validate after wasm-opt", wasm.display()).into())
    }
}

fn gzip_len(path: &Path) -> Result<u64> {
    let output = Command::new("gzip")
        .args(["-9", "-c"])
        .arg(path)
        .output()
        .map_err(|error| format!("cannot run gzip: {error}"))?;
    if !output.status.success() {
        return Err(format!("gzip failed on {}", path.display()).into());
    }
    Ok(output.stdout.len() as u64)
}

fn measure(out_dir: &Path) -> Result<BundleSizes> {
    let wasm = out_dir.join(format!("{OUT_NAME}_bg.wasm"));
    let js = out_dir.join(format!("{OUT_NAME}.js"));
    Ok(BundleSizes {
        wasm_bytes: std::fs::metadata(&wasm)?.len(),
        wasm_gzip_bytes: gzip_len(&wasm)?,
        js_bytes: std::fs::metadata(&js)?.len(),
        js_gzip_bytes: gzip_len(&js)?,
    })
}

fn sizes_json(sizes: &[(Variant, BundleSizes)]) -> serde_json::Value {
    let entries = sizes.iter().map(|(variant, size)| {
        let entry = serde_json::json!({
            "features": variant.features,
            "wasm_bytes": size.wasm_bytes,
            "wasm_gzip_bytes": size.wasm_gzip_bytes,
            "js_bytes": size.js_bytes,
            "js_gzip_bytes": size.js_gzip_bytes,
            "total_gzip_bytes": size.wasm_gzip_bytes + size.js_gzip_bytes,
        });
        (variant.name.to_owned(), entry)
    });
    serde_json::Value::Object(entries.collect())
}

fn kib(bytes: u64) -> String {
    format!("{:.1} KiB", bytes as f64 / 1024.0)
}

fn print_sizes(sizes: &[(Variant, BundleSizes)]) {
    println!("dist: sizes (raw / gzip -9), also in dist/sizes.json");
    for (variant, size) in sizes {
        println!(
            "  {:<7} wasm {:>10} / {:>10}   js {:>9} / {:>9}   total gzip {}",
            variant.name,
            kib(size.wasm_bytes),
            kib(size.wasm_gzip_bytes),
            kib(size.js_bytes),
            kib(size.js_gzip_bytes),
            kib(size.wasm_gzip_bytes + size.js_gzip_bytes)
        );
    }
}

fn copy_dir(from: &Path, to: &Path) -> Result<()> {
    std::fs::create_dir_all(to)?;
    for entry in std::fs::read_dir(from)? {
        let entry = entry?;
        let target = to.join(entry.file_name());
        if entry.file_type()?.is_dir() {
            copy_dir(&entry.path(), &target)?;
        } else {
            std::fs::copy(entry.path(), &target)
                .map_err(|error| format!("cannot copy {}: {error}", entry.path().display()))?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_json_lists_both_variants_with_totals() {
        let size = BundleSizes {
            wasm_bytes: 100,
            wasm_gzip_bytes: 40,
            js_bytes: 20,
            js_gzip_bytes: 5,
        };
        let json = sizes_json(&[(VARIANTS[0], size), (VARIANTS[1], size)]);
        assert_eq!(json["webgpu"]["features"], serde_json::json!([]));
        assert_eq!(json["webgpu"]["wasm_bytes"], 100);
        assert_eq!(json["webgl"]["features"], serde_json::json!(["webgl"]));
        assert_eq!(json["webgl"]["total_gzip_bytes"], 45);
    }
}
