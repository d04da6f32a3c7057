//! `cargo xtask setup`: make a fresh machine of this kind (Debian, Rust via rustup, no GPU)
//! ready to build and test. Every step checks first and only installs what is missing.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::process::{self, find_on_path};
use crate::{Result, repo_root};

/// The wasm target everything browser-side builds for.
pub const WASM_TARGET: &str = "wasm32-unknown-unknown";

/// Debian packages: headless Chromium + its WebDriver (wasm tests, e2e) and lavapipe (native
/// golden images on the CPU).
const APT_PACKAGES: [&str; 3] = ["chromium", "chromium-driver", "mesa-vulkan-drivers"];

/// npm packages pinned in `tests/e2e/package.json`: binaryen (wasm-opt; Debian's binaryen 108
/// writes modules that fail to load), playwright-core (drives the system Chromium) and
/// typescript (`tsc`, the type check of the page's JavaScript in the lint suite).
const NPM_PACKAGES: [&str; 4] = ["axe-core", "binaryen", "playwright-core", "typescript"];

/// Runs every setup step.
pub fn run() -> Result<()> {
    println!("== setup");
    wasm_target()?;
    lint_components()?;
    wasm_bindgen_cli()?;
    apt_packages()?;
    npm_packages()?;
    println!("== setup: ready");
    Ok(())
}

fn wasm_target() -> Result<()> {
    let installed = process::output(Command::new("rustup").args(["target", "list", "--installed"]));
    match installed {
        Some(list) if list.lines().any(|line| line.trim() == WASM_TARGET) => {
            println!("setup: rust target {WASM_TARGET}: installed");
            Ok(())
        }
        Some(_) => {
            println!("setup: rust target {WASM_TARGET}: adding");
            process::run(Command::new("rustup").args(["target", "add", WASM_TARGET]))
        }
        None => {
            // No rustup: accept a toolchain that ships the target's standard library.
            let sysroot = process::output(Command::new("rustc").args(["--print", "sysroot"]))
                .ok_or("neither rustup nor rustc answered")?;
            let std_dir = Path::new(sysroot.trim())
                .join("lib/rustlib")
                .join(WASM_TARGET);
            if std_dir.is_dir() {
                println!("setup: rust target {WASM_TARGET}: present (no rustup)");
                Ok(())
            } else {
                Err(format!(
                    "no rustup and no {WASM_TARGET} std in {}",
                    std_dir.display()
                )
                .into())
            }
        }
    }
}

/// rustfmt and clippy for the lint suite (rustup components; a toolchain without rustup must
/// bring them).
fn lint_components() -> Result<()> {
    let have = |tool: &str| process::output(crate::cargo().args([tool, "--version"])).is_some();
    if have("fmt") && have("clippy") {
        println!("setup: rustfmt, clippy: installed");
        return Ok(());
    }
    println!("setup: rustfmt, clippy: adding");
    process::run(Command::new("rustup").args(["component", "add", "rustfmt", "clippy"]))
}

/// `cargo metadata` of the workspace (packages as `Cargo.lock` resolves them, target directory).
///
/// # Errors
/// When cargo cannot read the workspace.
pub fn metadata() -> Result<cargo_metadata::Metadata> {
    let metadata = cargo_metadata::MetadataCommand::new()
        .cargo_path(crate::cargo_path())
        .current_dir(repo_root())
        .exec()
        .map_err(|error| format!("cargo metadata: {error}"))?;
    Ok(metadata)
}

/// The wasm-bindgen version that `Cargo.lock` resolves (the CLI must match it exactly).
///
/// # Errors
/// When cargo cannot read the workspace or it resolves no single wasm-bindgen.
pub fn locked_wasm_bindgen_version() -> Result<String> {
    locked_version(&metadata()?, "wasm-bindgen")
}

/// The one version of package `name` in the resolved workspace.
fn locked_version(metadata: &cargo_metadata::Metadata, name: &str) -> Result<String> {
    let mut versions: Vec<String> = metadata
        .packages
        .iter()
        .filter(|package| package.name.as_str() == name)
        .map(|package| package.version.to_string())
        .collect();
    versions.sort();
    versions.dedup();
    match versions.as_slice() {
        [version] => Ok(version.clone()),
        [] => Err(format!("the workspace resolves no {name} package").into()),
        several => Err(format!(
            "the workspace resolves several {name} versions: {}",
            several.join(", ")
        )
        .into()),
    }
}

/// `$CARGO_HOME/bin` (default `~/.cargo/bin`), where `cargo install` puts binaries.
fn cargo_bin_dir() -> Option<PathBuf> {
    let home = std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|home| PathBuf::from(home).join(".cargo")))?;
    Some(home.join("bin"))
}

/// Path of a tool on `PATH` or in `$CARGO_HOME/bin`.
pub fn tool(program: &str) -> Option<PathBuf> {
    find_on_path(program).or_else(|| {
        cargo_bin_dir()
            .map(|dir| dir.join(program))
            .filter(|path| path.is_file())
    })
}

/// `wasm-bindgen`, failing with a hint when it is missing.
pub fn wasm_bindgen() -> Result<PathBuf> {
    tool("wasm-bindgen").ok_or_else(|| "wasm-bindgen not found: run `cargo xtask setup`".into())
}

/// `wasm-bindgen-test-runner`, failing with a hint when it is missing.
pub fn wasm_bindgen_test_runner() -> Result<PathBuf> {
    tool("wasm-bindgen-test-runner")
        .ok_or_else(|| "wasm-bindgen-test-runner not found: run `cargo xtask setup`".into())
}

/// The npm binaryen `wasm-opt` in `tests/e2e/node_modules`.
pub fn wasm_opt() -> Result<PathBuf> {
    npm_bin("wasm-opt")
}

/// The npm TypeScript compiler `tsc` in `tests/e2e/node_modules`.
pub fn tsc() -> Result<PathBuf> {
    npm_bin("tsc")
}

/// A program that `npm ci` put in `tests/e2e/node_modules/.bin`.
fn npm_bin(program: &str) -> Result<PathBuf> {
    let path = e2e_dir().join("node_modules/.bin").join(program);
    if path.is_file() {
        Ok(path)
    } else {
        Err(format!("{} not found: run `cargo xtask setup`", path.display()).into())
    }
}

/// `tests/e2e`, home of the npm packages and the browser scripts.
pub fn e2e_dir() -> PathBuf {
    repo_root().join("tests/e2e")
}

fn wasm_bindgen_cli() -> Result<()> {
    let version = locked_wasm_bindgen_version()?;
    // Each prints `<program> <version>`.
    let have = |program: &str| {
        tool(program)
            .and_then(|path| process::output(Command::new(path).arg("--version")))
            .is_some_and(|output| output.trim() == format!("{program} {version}"))
    };
    if have("wasm-bindgen") && have("wasm-bindgen-test-runner") {
        println!("setup: wasm-bindgen-cli {version}: installed");
        return Ok(());
    }
    println!("setup: wasm-bindgen-cli {version}: installing (takes a few minutes)");
    // Not `--locked`: the CLI's lock file names a crate version this registry does not serve.
    process::run(crate::cargo().args(["install", "wasm-bindgen-cli", "--version", &version]))
}

fn is_root() -> bool {
    process::output(Command::new("id").arg("-u")).is_some_and(|uid| uid.trim() == "0")
}

fn dpkg_installed(package: &str) -> bool {
    process::output(Command::new("dpkg-query").args(["-W", "-f=${Status}", package]))
        .is_some_and(|status| status.contains("install ok installed"))
}

fn apt_packages() -> Result<()> {
    let mut missing: Vec<&str> = APT_PACKAGES
        .into_iter()
        .filter(|package| !dpkg_installed(package))
        .collect();
    if find_on_path("npm").is_none() {
        missing.extend(["nodejs", "npm"]);
    }
    if missing.is_empty() {
        println!("setup: apt {}: installed", APT_PACKAGES.join(" "));
        return Ok(());
    }
    if find_on_path("apt-get").is_none() {
        return Err(format!(
            "missing {} and no apt-get to install them",
            missing.join(" ")
        )
        .into());
    }
    println!("setup: apt: installing {}", missing.join(" "));
    let apt = |args: &[&str]| {
        let mut command = if is_root() || find_on_path("sudo").is_none() {
            Command::new("apt-get")
        } else {
            let mut sudo = Command::new("sudo");
            sudo.arg("apt-get");
            sudo
        };
        command.env("DEBIAN_FRONTEND", "noninteractive").args(args);
        command
    };
    process::run(&mut apt(&["update"]))?;
    let mut install = apt(&["install", "-y", "--no-install-recommends"]);
    install.args(&missing);
    process::run(&mut install)
}

/// Reads a JSON file, `None` when it is missing or not JSON.
fn read_json(path: &Path) -> Option<serde_json::Value> {
    let text = std::fs::read_to_string(path).ok()?;
    serde_json::from_str(&text).ok()
}

/// The exact version `package.json` pins `package` to (devDependencies or dependencies).
fn pinned_version(manifest: &serde_json::Value, package: &str) -> Option<String> {
    ["devDependencies", "dependencies"]
        .iter()
        .find_map(|section| manifest.get(section)?.get(package)?.as_str())
        .map(str::to_owned)
}

/// The `version` of an installed npm package (its own `package.json`).
fn installed_version(dir: &Path, package: &str) -> Option<String> {
    let manifest = read_json(&dir.join("node_modules").join(package).join("package.json"))?;
    manifest.get("version")?.as_str().map(str::to_owned)
}

fn npm_packages() -> Result<()> {
    let dir = e2e_dir();
    let manifest =
        read_json(&dir.join("package.json")).ok_or("cannot read tests/e2e/package.json as JSON")?;
    let stale: Vec<&str> = NPM_PACKAGES
        .into_iter()
        .filter(|package| {
            let pinned = pinned_version(&manifest, package);
            pinned.is_none() || pinned != installed_version(&dir, package)
        })
        .collect();
    if stale.is_empty() {
        println!(
            "setup: npm {} (tests/e2e/node_modules): installed",
            NPM_PACKAGES.join(" ")
        );
        return Ok(());
    }
    let npm = find_on_path("npm").ok_or("npm not found")?;
    let verb = if dir.join("package-lock.json").is_file() {
        "ci"
    } else {
        "install"
    };
    println!("setup: npm {}: {verb} in tests/e2e", stale.join(" "));
    process::run(
        Command::new(npm)
            .current_dir(&dir)
            .args([verb, "--no-audit", "--no-fund"]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_workspace_resolves_one_wasm_bindgen() {
        let version = locked_wasm_bindgen_version().expect("the workspace uses wasm-bindgen");
        assert!(version.starts_with("0.2."), "{version}");
    }

    #[test]
    fn a_missing_package_is_an_error() {
        let metadata = metadata().expect("cargo metadata");
        assert!(locked_version(&metadata, "no-such-package-here").is_err());
    }

    #[test]
    fn reads_package_json_pins() {
        let manifest: serde_json::Value = serde_json::from_str(
            r#"{ "version": "0.0.0", "dependencies": { "typescript": "5.9.3" },
                 "devDependencies": { "binaryen": "132.0.0", "playwright-core" : "1.65.2" } }"#,
        )
        .expect("JSON");
        assert_eq!(
            pinned_version(&manifest, "binaryen").as_deref(),
            Some("132.0.0")
        );
        assert_eq!(
            pinned_version(&manifest, "playwright-core").as_deref(),
            Some("1.65.2")
        );
        assert_eq!(
            pinned_version(&manifest, "typescript").as_deref(),
            Some("5.9.3")
        );
        assert_eq!(pinned_version(&manifest, "version"), None);
    }

    #[test]
    fn the_e2e_manifest_pins_every_npm_tool() {
        let manifest = read_json(&e2e_dir().join("package.json")).expect("tests/e2e/package.json");
        for package in NPM_PACKAGES {
            let pinned = pinned_version(&manifest, package)
                .unwrap_or_else(|| panic!("{package} is not in tests/e2e/package.json"));
            assert!(
                pinned.chars().all(|c| c.is_ascii_digit() || c == '.'),
                "{package} is pinned to `{pinned}`, not an exact version"
            );
        }
    }
}
