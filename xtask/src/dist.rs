//! `cargo xtask dist`: build the browser site into `dist/`.
//!
//! Two bundles of the web adapter `rm501-web`, each `cargo rustc --crate-type cdylib` (so the
//! profile's `lto` applies) → `wasm-bindgen --target web` → binaryen `wasm-opt -Oz`:
//! - `dist/pkg/webgpu/` — no features (WebGPU only, small);
//! - `dist/pkg/webgl/`  — feature `webgl` (WebGPU + wgpu's WebGL2 fallback, large).
//!
//! wasm-bindgen names both `rm501_teachbox.js` / `rm501_teachbox_bg.wasm`; the page's loader
//! picks one. `web/*` is copied to `dist/`; then (see `assets.rs` and docs/DEPLOY.md) every
//! script, style sheet and wasm gets a content-hashed name, leaves first, with the references to
//! it rewritten; `sw.js` gets the precache list and the deploy's version; every text and wasm
//! asset gets `.gz` and `.br` copies beside it. The bundles' file names and raw and gzip -9
//! sizes, and the whole site's raw / gzip / brotli bytes, go to `dist/sizes.json`.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::assets::{self, Files};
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
pub(crate) const WASM_OPT_FEATURES: [&str; 6] = [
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
#[derive(Clone, Debug, Default)]
pub struct BundleSizes {
    /// The wasm's path below `dist/`, with its content hash (`pkg/webgpu/rm501_teachbox_bg-….wasm`).
    pub wasm_file: String,
    /// The glue's path below `dist/`, with its content hash.
    pub js_file: String,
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
    let wasm = cargo_output(&PathBuf::from(setup::metadata()?.target_directory));

    // wasm-opt of one bundle runs while cargo compiles the next: both are mostly one core long
    // (lto, codegen-units 1), and CI has two.
    // A scope joins every wasm-opt before it returns, also when a later bundle fails to build.
    std::thread::scope(|scope| -> Result<()> {
        let mut optimising = Vec::new();
        for variant in VARIANTS {
            let out_dir = dist.join("pkg").join(variant.name);
            let bg_wasm = build_variant(variant, &wasm_bindgen, &wasm, &out_dir)?;
            let wasm_opt = &wasm_opt;
            optimising
                .push(scope.spawn(move || {
                    optimise(wasm_opt, &bg_wasm).map_err(|error| error.to_string())
                }));
        }
        for thread in optimising {
            thread
                .join()
                .map_err(|_| "dist: the wasm-opt thread panicked".to_owned())??;
        }
        Ok(())
    })?;

    let web = root.join("web");
    if web.is_dir() {
        copy_dir(&web, &dist)?;
    } else {
        println!("dist: no web/ folder yet, only the bundles are in dist/");
    }

    let renamed = hash_and_precache(&dist)?;
    let mut sizes = Vec::new();
    for variant in VARIANTS {
        let name = |file: &str| {
            let path = format!("pkg/{}/{file}", variant.name);
            renamed.get(&path).cloned().unwrap_or(path)
        };
        let wasm_file = name(&format!("{OUT_NAME}_bg.wasm"));
        let js_file = name(&format!("{OUT_NAME}.js"));
        sizes.push((variant, measure(&dist, wasm_file, js_file)?));
    }
    let site = compress_site(&dist)?;
    let json = serde_json::to_string_pretty(&sizes_json(&sizes, &site))?;
    std::fs::write(dist.join("sizes.json"), json + "\n")?;
    write_compressed(&dist, "sizes.json")?;
    print_sizes(&sizes, &site);
    Ok(sizes)
}

/// Every file below `dir`, by its `/`-separated path below `dir`.
fn read_site(dir: &Path) -> Result<Files> {
    fn walk(dir: &Path, prefix: &str, files: &mut Files) -> Result<()> {
        for entry in std::fs::read_dir(dir)? {
            let entry = entry?;
            let name = entry.file_name().to_string_lossy().into_owned();
            let path = format!("{prefix}{name}");
            if entry.file_type()?.is_dir() {
                walk(&entry.path(), &format!("{path}/"), files)?;
            } else {
                files.insert(path, std::fs::read(entry.path())?);
            }
        }
        Ok(())
    }
    let mut files = Files::new();
    walk(dir, "", &mut files)?;
    Ok(files)
}

/// Renames `dist/`'s assets to their content-hashed names (rewriting the references), fills in
/// `sw.js`, and returns each renamed file's old path → new path.
fn hash_and_precache(dist: &Path) -> Result<std::collections::BTreeMap<String, String>> {
    let files = read_site(dist)?;
    let hashed = assets::hash_site(&files)?;
    println!("dist: hashed, leaves first: {}", hashed.order.join(", "));
    let mut out = hashed.files;
    if let Some(worker) = out.get(assets::SERVICE_WORKER) {
        let (urls, version) = assets::precache(&out);
        let source = String::from_utf8_lossy(worker).into_owned();
        let filled = assets::fill_service_worker(&source, &version, &urls)?;
        out.insert(assets::SERVICE_WORKER.to_owned(), filled.into_bytes());
        println!(
            "dist: {} files hashed, sw.js precaches {} URLs, version {version}",
            hashed.renamed.len(),
            urls.len()
        );
    } else {
        println!("dist: no sw.js, {} files hashed", hashed.renamed.len());
    }
    for old in hashed.renamed.keys() {
        std::fs::remove_file(dist.join(old))?;
    }
    for (path, content) in &out {
        if files.get(path) != Some(content) {
            std::fs::write(dist.join(path), content)?;
        }
    }
    Ok(hashed.renamed)
}

/// Bytes of the whole site: the served files as they are and as their `.gz` / `.br` copies.
#[derive(Clone, Copy, Debug, Default)]
pub struct SiteSizes {
    /// Files served (the precompressed copies not counted).
    pub files: u64,
    /// Their bytes.
    pub bytes: u64,
    /// Their bytes, each file as its `.gz` where it has one.
    pub gzip_bytes: u64,
    /// Their bytes, each file as its `.br` where it has one.
    pub brotli_bytes: u64,
}

/// Writes `path.gz` and `path.br` beside `dist/path`, checks both decompress to its bytes, and
/// returns their lengths.
fn write_compressed(dist: &Path, path: &str) -> Result<(u64, u64)> {
    let file = dist.join(path);
    let bytes = std::fs::read(&file)?;
    let gz = assets::gzip(&bytes)?;
    let br = assets::brotli(&bytes)?;
    if assets::gunzip(&gz)? != bytes || assets::unbrotli(&br)? != bytes {
        return Err(format!("{path}: a compressed copy does not decompress to the file").into());
    }
    std::fs::write(dist.join(format!("{path}.gz")), &gz)?;
    std::fs::write(dist.join(format!("{path}.br")), &br)?;
    Ok((gz.len() as u64, br.len() as u64))
}

/// A file's path and the lengths of its `.gz` and `.br` copies.
type Compressed = (String, u64, u64);

/// Writes the `.gz` and `.br` copies of every asset of `dist/` (two threads: brotli at quality
/// 11 takes seconds on the WebGL2 wasm) and sums the site's sizes.
fn compress_site(dist: &Path) -> Result<SiteSizes> {
    let files = read_site(dist)?;
    let wanted: Vec<&String> = files
        .keys()
        .filter(|path| assets::is_compressed(path) && path.as_str() != "sizes.json")
        .collect();
    let halves: Vec<Vec<&String>> = (0..2)
        .map(|half| wanted.iter().copied().skip(half).step_by(2).collect())
        .collect();
    let compressed: Vec<Result<Vec<Compressed>, String>> = std::thread::scope(|scope| {
        let workers: Vec<_> = halves
            .iter()
            .map(|paths| {
                scope.spawn(move || {
                    paths
                        .iter()
                        .map(|path| {
                            write_compressed(dist, path)
                                .map(|(gz, br)| ((*path).clone(), gz, br))
                                .map_err(|error| error.to_string())
                        })
                        .collect()
                })
            })
            .collect();
        workers
            .into_iter()
            .map(|worker| {
                worker
                    .join()
                    .unwrap_or_else(|_| Err("a compressing thread panicked".to_owned()))
            })
            .collect()
    });
    let mut lengths = std::collections::BTreeMap::new();
    for part in compressed {
        for (path, gz, br) in part? {
            lengths.insert(path, (gz, br));
        }
    }
    let mut site = SiteSizes::default();
    for (path, content) in &files {
        let raw = content.len() as u64;
        let (gz, br) = lengths.get(path).copied().unwrap_or((raw, raw));
        site.files += 1;
        site.bytes += raw;
        site.gzip_bytes += gz;
        site.brotli_bytes += br;
    }
    Ok(site)
}

/// The module `cargo rustc` writes for a bundle, below the target directory.
pub(crate) fn cargo_output(target_directory: &Path) -> PathBuf {
    target_directory
        .join(WASM_TARGET)
        .join(PROFILE)
        .join(format!("{LIB_NAME}.wasm"))
}

/// `cargo rustc` → `wasm-bindgen` for one bundle; `wasm` is what cargo writes. Returns the
/// bindgen'd module, for [`optimise`] (and `cargo xtask size`).
pub(crate) fn build_variant(
    variant: Variant,
    wasm_bindgen: &Path,
    wasm: &Path,
    out_dir: &Path,
) -> Result<PathBuf> {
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
    Ok(out_dir.join(format!("{OUT_NAME}_bg.wasm")))
}

/// `wasm-opt -Oz` of a bundle in place, then [`validate`].
fn optimise(wasm_opt: &Path, bg_wasm: &Path) -> Result<()> {
    process::run(
        Command::new(wasm_opt)
            .arg("-Oz")
            .args(WASM_OPT_FEATURES)
            .arg(bg_wasm)
            .arg("-o")
            .arg(bg_wasm),
    )?;
    validate(bg_wasm)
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

fn measure(dist: &Path, wasm_file: String, js_file: String) -> Result<BundleSizes> {
    let wasm = dist.join(&wasm_file);
    let js = dist.join(&js_file);
    Ok(BundleSizes {
        wasm_file,
        js_file,
        wasm_bytes: std::fs::metadata(&wasm)?.len(),
        wasm_gzip_bytes: gzip_len(&wasm)?,
        js_bytes: std::fs::metadata(&js)?.len(),
        js_gzip_bytes: gzip_len(&js)?,
    })
}

fn sizes_json(sizes: &[(Variant, BundleSizes)], site: &SiteSizes) -> serde_json::Value {
    let entries = sizes.iter().map(|(variant, size)| {
        let entry = serde_json::json!({
            "features": variant.features,
            "wasm_file": size.wasm_file,
            "js_file": size.js_file,
            "wasm_bytes": size.wasm_bytes,
            "wasm_gzip_bytes": size.wasm_gzip_bytes,
            "js_bytes": size.js_bytes,
            "js_gzip_bytes": size.js_gzip_bytes,
            "total_gzip_bytes": size.wasm_gzip_bytes + size.js_gzip_bytes,
        });
        (variant.name.to_owned(), entry)
    });
    let mut json: serde_json::Map<String, serde_json::Value> = entries.collect();
    json.insert(
        "site".to_owned(),
        serde_json::json!({
            "files": site.files,
            "bytes": site.bytes,
            "gzip_bytes": site.gzip_bytes,
            "brotli_bytes": site.brotli_bytes,
        }),
    );
    serde_json::Value::Object(json)
}

fn kib(bytes: u64) -> String {
    format!("{:.1} KiB", bytes as f64 / 1024.0)
}

fn print_sizes(sizes: &[(Variant, BundleSizes)], site: &SiteSizes) {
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
    println!(
        "  site    {} files: {} raw, {} as .gz, {} as .br (sizes.json and the .gz/.br not counted)",
        site.files,
        kib(site.bytes),
        kib(site.gzip_bytes),
        kib(site.brotli_bytes)
    );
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
            wasm_file: "pkg/webgpu/rm501_teachbox_bg-0123456789.wasm".to_owned(),
            js_file: "pkg/webgpu/rm501_teachbox-0123456789.js".to_owned(),
            wasm_bytes: 100,
            wasm_gzip_bytes: 40,
            js_bytes: 20,
            js_gzip_bytes: 5,
        };
        let site = SiteSizes {
            files: 3,
            bytes: 300,
            gzip_bytes: 100,
            brotli_bytes: 80,
        };
        let json = sizes_json(&[(VARIANTS[0], size.clone()), (VARIANTS[1], size)], &site);
        assert_eq!(json["webgpu"]["features"], serde_json::json!([]));
        assert_eq!(json["webgpu"]["wasm_bytes"], 100);
        assert_eq!(json["webgl"]["features"], serde_json::json!(["webgl"]));
        assert_eq!(json["webgl"]["total_gzip_bytes"], 45);
        assert_eq!(
            json["webgpu"]["wasm_file"],
            "pkg/webgpu/rm501_teachbox_bg-0123456789.wasm"
        );
        assert_eq!(json["site"]["brotli_bytes"], 80);
    }

    #[test]
    fn hashes_fills_the_worker_and_compresses_a_site_folder() {
        let dist = std::env::temp_dir().join(format!("xtask-dist-test-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dist);
        std::fs::create_dir_all(dist.join("pkg/webgpu")).expect("mkdir");
        let write = |path: &str, text: &str| std::fs::write(dist.join(path), text).expect("write");
        write(
            "index.html",
            r#"<script type="module" src="app.js"></script>"#,
        );
        write("app.js", "import { a } from './loader.js';");
        write(
            "loader.js",
            "new URL('./pkg/webgpu/rm501_teachbox.js', import.meta.url);",
        );
        write(
            "pkg/webgpu/rm501_teachbox.js",
            "new URL('rm501_teachbox_bg.wasm', import.meta.url);",
        );
        write("pkg/webgpu/rm501_teachbox_bg.wasm", "\0asm");
        write(
            "sw.js",
            "const VERSION = 'dev'; // __RM501_VERSION__\nconst PRECACHE = []; // __RM501_PRECACHE__\n",
        );

        let renamed = hash_and_precache(&dist).expect("hash");
        let site = compress_site(&dist).expect("compress");
        let files = read_site(&dist).expect("read");
        assert!(!files.contains_key("app.js") && files.contains_key(&renamed["app.js"]));
        let worker = String::from_utf8(files["sw.js"].clone()).expect("utf-8");
        let wasm = &renamed["pkg/webgpu/rm501_teachbox_bg.wasm"];
        assert!(worker.contains(&format!("\"./{wasm}\"")), "{worker}");
        assert!(!worker.contains("'dev'"), "{worker}");
        for path in [
            "index.html",
            "sw.js",
            wasm.as_str(),
            renamed["app.js"].as_str(),
        ] {
            let gz = assets::gunzip(&files[&format!("{path}.gz")]).expect("gunzip");
            let br = assets::unbrotli(&files[&format!("{path}.br")]).expect("unbrotli");
            assert_eq!(gz, files[path], "{path}.gz");
            assert_eq!(br, files[path], "{path}.br");
        }
        assert_eq!(site.files, 6);
        let _ = std::fs::remove_dir_all(&dist);
    }
}
