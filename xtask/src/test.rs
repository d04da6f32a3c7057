//! `cargo xtask test`: setup, then every suite, then one plain closing line `N passed, N failed`
//! that sums all suites' `test result:` lines.
//!
//! 1. native — `cargo test --workspace --exclude rm501-bench` (unit, integration, doc tests; the
//!    renderer's golden images through lavapipe);
//! 2. wasm — the `wasm_bindgen_test`s of `rm501-teachbox`, `rm501-render` and `rm501-web`
//!    (feature `webgl`) in
//!    headless Chromium (wasm-bindgen-test-runner + chromedriver, flags in `webdriver.json`);
//! 3. e2e — `dist/` served on 127.0.0.1, then `tests/e2e/smoke.mjs` and every
//!    `tests/e2e/*.test.mjs` with node (playwright-core driving the system Chromium);
//! 4. lint — `cargo fmt --check`, `cargo clippy --all-targets -D warnings` natively (without
//!    the benchmarks' package) and for wasm32, and `tsc --noEmit -p jsconfig.json` (the page's typed JavaScript): one test each.
//!
//! A suite that fails to build, crashes or prints no result counts as one failed test.

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

use clap::Args;

use crate::process::{self, Counted, Tally};
use crate::setup::{self, WASM_TARGET};
use crate::{Result, dist, http, repo_root};

/// Longest a single e2e script may run.
const E2E_SCRIPT_TIMEOUT: Duration = Duration::from_secs(600);

/// Seconds one wasm test binary may run in the browser (the runner's default of 20 is too
/// short for a 95 MB debug module on two cores).
const WASM_TEST_TIMEOUT_SECS: &str = "300";

/// The TypeScript project of the page's JavaScript, in the repository root.
const JS_CONFIG: &str = "jsconfig.json";

/// Printed by wasm-bindgen-test-runner when it drives a browser (and not Node).
const BROWSER_MARKER: &str = "Running headless tests in";

/// The warnings of our crates seen while the native / the wasm32 tests were built with
/// clippy-driver as `RUSTC_WORKSPACE_WRAPPER` (so clippy's lints ran in that very build). The
/// lint suite reads them instead of building everything a second time in check mode (minutes of
/// a cold CI run); without them (`--lint` alone, or no clippy-driver) it runs `cargo clippy`.
static NATIVE_BUILD_WARNINGS: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();
static WASM_BUILD_WARNINGS: std::sync::OnceLock<Vec<String>> = std::sync::OnceLock::new();

/// `clippy-driver` beside the `cargo` that runs us (rustup installs them together), if there.
fn clippy_driver() -> Option<PathBuf> {
    let driver = crate::cargo_path()
        .parent()?
        .join(format!("clippy-driver{}", std::env::consts::EXE_SUFFIX));
    driver.is_file().then_some(driver)
}

/// Builds our crates with clippy's lints on (see [`NATIVE_BUILD_WARNINGS`]); `true` if it can.
fn with_clippy(command: &mut Command) -> bool {
    match clippy_driver() {
        Some(driver) => {
            command.env("RUSTC_WORKSPACE_WRAPPER", driver);
            true
        }
        None => false,
    }
}

/// Which suites to run (no flag: all of them).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Args)]
pub struct Selection {
    /// `cargo test --workspace --exclude rm501-bench` natively (golden images on lavapipe).
    #[arg(long)]
    pub native: bool,
    /// wasm tests in headless Chromium.
    #[arg(long)]
    pub wasm: bool,
    /// Browser end-to-end scripts against a freshly built `dist/`.
    #[arg(long)]
    pub e2e: bool,
    /// rustfmt, clippy (native and wasm32) and the TypeScript check of the page's JavaScript.
    #[arg(long)]
    pub lint: bool,
}

impl Selection {
    /// Every suite when none was named.
    fn or_all(self) -> Selection {
        if self == Selection::default() {
            Selection {
                native: true,
                wasm: true,
                e2e: true,
                lint: true,
            }
        } else {
            self
        }
    }
}

/// One finished suite for the summary.
struct SuiteResult {
    name: &'static str,
    tally: Tally,
    elapsed: Duration,
    notes: Vec<String>,
}

/// Runs the selected suites and prints the closing line.
///
/// # Errors
/// When anything failed (after the closing line has been printed).
pub fn run(selection: Selection) -> Result<()> {
    let selection = selection.or_all();
    let started = Instant::now();
    let mut results = Vec::new();

    let setup_started = Instant::now();
    if let Err(error) = setup::run() {
        println!("setup failed: {error}");
        results.push(SuiteResult {
            name: "setup",
            tally: Tally {
                passed: 0,
                failed: 1,
            },
            elapsed: setup_started.elapsed(),
            notes: vec![error.to_string()],
        });
    }
    if selection.native {
        results.push(timed("native", native));
    }
    if selection.wasm {
        results.push(timed("wasm", wasm));
    }
    if selection.e2e {
        results.push(timed("e2e", e2e));
    }
    if selection.lint {
        results.push(timed("lint", lint));
    }

    let mut total = Tally::default();
    println!("\n== summary ({:.0} s)", started.elapsed().as_secs_f64());
    for result in &results {
        total.add(result.tally);
        println!(
            "  {:<7} {:>5} passed {:>3} failed   {:>6.1} s{}",
            result.name,
            result.tally.passed,
            result.tally.failed,
            result.elapsed.as_secs_f64(),
            if result.notes.is_empty() {
                String::new()
            } else {
                format!("   ({})", result.notes.join("; "))
            }
        );
    }
    println!("{} passed, {} failed", total.passed, total.failed);
    process::flush();
    if total.failed == 0 {
        Ok(())
    } else {
        Err(Silent.into())
    }
}

/// An error whose message has already been printed (the closing line must stay last).
#[derive(Debug)]
pub struct Silent;

impl std::fmt::Display for Silent {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter.write_str("")
    }
}

impl std::error::Error for Silent {}

fn timed(name: &'static str, suite: fn() -> (Tally, Vec<String>)) -> SuiteResult {
    println!("\n== test: {name}");
    process::flush();
    let started = Instant::now();
    let (tally, notes) = suite();
    let elapsed = started.elapsed();
    println!(
        "== test: {name}: {} passed, {} failed in {:.1} s",
        tally.passed,
        tally.failed,
        elapsed.as_secs_f64()
    );
    SuiteResult {
        name,
        tally,
        elapsed,
        notes,
    }
}

/// Turns a counted run into a tally: a run that failed without a failed test, or printed no
/// result line at all, adds one failure.
fn judge(label: &str, counted: &Counted, notes: &mut Vec<String>) -> Tally {
    let mut tally = counted.tally;
    if let Some(reason) = &counted.failure {
        if tally.failed == 0 {
            tally.failed = 1;
        }
        notes.push(format!("{label}: {reason}"));
    } else if counted.result_lines == 0 {
        tally.failed += 1;
        notes.push(format!("{label}: printed no `test result:` line"));
    }
    tally
}

fn native() -> (Tally, Vec<String>) {
    let mut command = crate::cargo();
    // Not the benchmarks' package (criterion, k, nalgebra): `cargo xtask bench` builds it.
    command.args([
        "test",
        "--workspace",
        "--exclude",
        BENCH_PACKAGE,
        "--no-fail-fast",
    ]);
    let linted = with_clippy(&mut command);
    let counted = process::run_counted(&mut command, None, None);
    // Tests ran, so the whole build was done: its warnings are all there are.
    if linted && counted.result_lines > 0 {
        let _ = NATIVE_BUILD_WARNINGS.set(counted.warning_summaries.clone());
    }
    let mut notes = Vec::new();
    let tally = judge("cargo test", &counted, &mut notes);
    (tally, notes)
}

/// The benchmarks' package, left out of the test and lint builds (its dependencies cost minutes of
/// a cold build and test nothing); `cargo xtask bench` builds, runs and so checks it.
pub const BENCH_PACKAGE: &str = "rm501-bench";

/// `cargo` arguments of the wasm32 packages with tests, and the feature that adds wgpu's WebGL2
/// backend to them.
const WASM_PACKAGE_ARGS: [&str; 8] = [
    "--package",
    "rm501-teachbox",
    "--package",
    "rm501-render",
    "--package",
    "rm501-web",
    "--features",
    "rm501-web/webgl",
];

/// One lint check, passed when it returns `Ok`.
type LintStep = fn() -> Result<()>;

/// One test each: formatting, clippy natively, clippy for wasm32, the TypeScript check.
fn lint() -> (Tally, Vec<String>) {
    let mut tally = Tally::default();
    let mut notes = Vec::new();
    let steps: [(&str, LintStep); 4] = [
        ("cargo fmt --check", || {
            process::run(crate::cargo().args(["fmt", "--all", "--check"]))
        }),
        ("clippy (native)", || {
            if let Some(warnings) = NATIVE_BUILD_WARNINGS.get() {
                return built_without_warnings("native", warnings);
            }
            process::run(crate::cargo().args([
                "clippy",
                "--workspace",
                "--exclude",
                BENCH_PACKAGE,
                "--all-targets",
                "--",
                "-D",
                "warnings",
            ]))
        }),
        ("clippy (wasm32)", || {
            if let Some(warnings) = WASM_BUILD_WARNINGS.get() {
                return built_without_warnings("wasm32", warnings);
            }
            process::run(
                crate::cargo()
                    .args(["clippy", "--target", WASM_TARGET])
                    .args(WASM_PACKAGE_ARGS)
                    // `--lib --tests`: no doc tests or benches in wasm.
                    .args(["--lib", "--tests", "--", "-D", "warnings"]),
            )
        }),
        ("types (tsc)", types),
    ];
    for (label, step) in steps {
        match step() {
            Ok(()) => tally.passed += 1,
            Err(error) => {
                println!("lint: {label}: FAILED: {error}");
                tally.failed += 1;
                notes.push(format!("{label}: {error}"));
            }
        }
    }
    (tally, notes)
}

/// The clippy verdict of a test build that ran with clippy-driver: `-D warnings` means none.
fn built_without_warnings(build: &str, warnings: &[String]) -> Result<()> {
    println!(
        "lint: clippy ({build}) ran in the {build} test build (clippy-driver as the workspace wrapper)"
    );
    if warnings.is_empty() {
        Ok(())
    } else {
        Err(format!("warnings in the {build} build: {}", warnings.join("; ")).into())
    }
}

/// `tsc --noEmit -p jsconfig.json` in the repository root, with the TypeScript pinned in
/// `tests/e2e/package.json`.
fn types() -> Result<()> {
    let root = repo_root();
    if !root.join(JS_CONFIG).is_file() {
        return Err(format!(
            "no {JS_CONFIG} in {}: the type check of the page's JavaScript has nothing to \
             check (it must exist, with the files to check and `checkJs`)",
            root.display()
        )
        .into());
    }
    let tsc = setup::tsc()?;
    process::run(
        Command::new(tsc)
            .current_dir(&root)
            .args(["--noEmit", "--project", JS_CONFIG]),
    )
}

fn chromedriver() -> Option<PathBuf> {
    let debian = PathBuf::from("/usr/bin/chromedriver");
    if debian.is_file() {
        Some(debian)
    } else {
        process::find_on_path("chromedriver")
    }
}

fn wasm() -> (Tally, Vec<String>) {
    let mut notes = Vec::new();
    let runner = match setup::wasm_bindgen_test_runner() {
        Ok(runner) => runner,
        Err(error) => {
            return (
                Tally {
                    passed: 0,
                    failed: 1,
                },
                vec![error.to_string()],
            );
        }
    };
    let Some(chromedriver) = chromedriver() else {
        return (
            Tally {
                passed: 0,
                failed: 1,
            },
            vec!["chromedriver not found".into()],
        );
    };
    let mut command = crate::cargo();
    command
        .env("CARGO_TARGET_WASM32_UNKNOWN_UNKNOWN_RUNNER", &runner)
        .env("CHROMEDRIVER", &chromedriver)
        // Browser, not Node, for every test binary without its own `wasm_bindgen_test_configure!`.
        .env("WASM_BINDGEN_USE_BROWSER", "1")
        .env(
            "WASM_BINDGEN_TEST_WEBDRIVER_JSON",
            repo_root().join("webdriver.json"),
        )
        .env("WASM_BINDGEN_TEST_TIMEOUT", WASM_TEST_TIMEOUT_SECS)
        // `--lib --tests`: no doc tests and no benches in wasm; native-only integration tests
        // carry `#![cfg(not(target_arch = "wasm32"))]` and compile to nothing.
        .args(["test", "--target", WASM_TARGET])
        .args(WASM_PACKAGE_ARGS)
        .args(["--lib", "--tests", "--no-fail-fast"]);
    let linted = with_clippy(&mut command);
    let counted = process::run_counted(&mut command, None, Some(BROWSER_MARKER));
    if linted && counted.result_lines > 0 {
        let _ = WASM_BUILD_WARNINGS.set(counted.warning_summaries.clone());
    }
    let mut tally = judge("cargo test (wasm)", &counted, &mut notes);
    let ran = counted.tally.passed + counted.tally.failed;
    if ran > 0 && counted.marker_lines == 0 {
        tally.failed += 1;
        notes.push("the wasm tests ran outside a browser".into());
    }
    (tally, notes)
}

fn e2e() -> (Tally, Vec<String>) {
    let mut notes = Vec::new();
    if let Err(error) = dist::build() {
        return (
            Tally {
                passed: 0,
                failed: 1,
            },
            vec![format!("dist: {error}")],
        );
    }
    let root = repo_root();
    let address = match http::spawn(root.join("dist")) {
        Ok(address) => address,
        Err(error) => {
            return (
                Tally {
                    passed: 0,
                    failed: 1,
                },
                vec![format!("server: {error}")],
            );
        }
    };
    let url = format!("http://{address}/");
    println!("e2e: serving dist/ on {url}");
    let Some(node) = process::find_on_path("node") else {
        return (
            Tally {
                passed: 0,
                failed: 1,
            },
            vec!["node not found".into()],
        );
    };
    let out_dir = setup::e2e_dir().join("out");
    if let Err(error) = std::fs::create_dir_all(&out_dir) {
        return (
            Tally {
                passed: 0,
                failed: 1,
            },
            vec![format!("cannot create {}: {error}", out_dir.display())],
        );
    }

    let mut tally = Tally::default();
    for script in e2e_scripts() {
        let label = script.file_name().map_or_else(
            || script.display().to_string(),
            |name| name.to_string_lossy().into_owned(),
        );
        let mut command = Command::new(&node);
        // The harness builds the CLI with cargo: with the native suite's wrapper, that build is
        // the one the native tests left (fresh), not a second one.
        with_clippy(&mut command);
        command
            .current_dir(setup::e2e_dir())
            .env("RM501_URL", &url)
            .env("RM501_OUT", &out_dir)
            .arg(&script);
        let counted = process::run_counted(&mut command, Some(E2E_SCRIPT_TIMEOUT), None);
        tally.add(judge(&label, &counted, &mut notes));
    }
    (tally, notes)
}

/// `smoke.mjs` first, then every `*.test.mjs` in name order.
fn e2e_scripts() -> Vec<PathBuf> {
    let dir = setup::e2e_dir();
    let mut scripts: Vec<PathBuf> = std::fs::read_dir(&dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|entry| entry.path())
        .filter(|path| path.to_string_lossy().ends_with(".test.mjs") && path.is_file())
        .collect();
    scripts.sort();
    let smoke = dir.join("smoke.mjs");
    if smoke.is_file() {
        scripts.insert(0, smoke);
    }
    scripts
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_flag_selects_every_suite() {
        let all = Selection {
            native: true,
            wasm: true,
            e2e: true,
            lint: true,
        };
        assert_eq!(Selection::default().or_all(), all);
        let wasm_only = Selection {
            wasm: true,
            ..Selection::default()
        };
        assert_eq!(wasm_only.or_all(), wasm_only);
    }

    #[test]
    fn flags_pick_suites() {
        #[derive(clap::Parser)]
        struct Wrapper {
            #[command(flatten)]
            selection: Selection,
        }
        let parse = |args: &[&str]| {
            <Wrapper as clap::Parser>::try_parse_from(
                std::iter::once("test").chain(args.iter().copied()),
            )
            .map(|wrapper| wrapper.selection)
        };
        let picked = parse(&["--native", "--lint"]).expect("known flags");
        assert_eq!(
            picked,
            Selection {
                native: true,
                lint: true,
                ..Selection::default()
            }
        );
        assert!(parse(&["--fast"]).is_err());
    }

    #[test]
    fn without_jsconfig_the_type_check_fails_with_a_reason() {
        if repo_root().join(JS_CONFIG).is_file() {
            return;
        }
        let error = types().expect_err("no jsconfig.json").to_string();
        assert!(error.contains("no jsconfig.json"), "{error}");
    }

    #[test]
    fn a_crashed_suite_counts_as_one_failure() {
        let mut notes = Vec::new();
        let crashed = Counted {
            tally: Tally {
                passed: 7,
                failed: 0,
            },
            result_lines: 1,
            marker_lines: 0,
            failure: Some("exited with signal 11".into()),
            ..Counted::default()
        };
        assert_eq!(
            judge("x", &crashed, &mut notes),
            Tally {
                passed: 7,
                failed: 1
            }
        );
        let failed_tests = Counted {
            tally: Tally {
                passed: 7,
                failed: 2,
            },
            result_lines: 1,
            marker_lines: 0,
            failure: Some("exited with 101".into()),
            ..Counted::default()
        };
        assert_eq!(
            judge("x", &failed_tests, &mut notes),
            Tally {
                passed: 7,
                failed: 2
            }
        );
        let silent = Counted {
            tally: Tally::default(),
            result_lines: 0,
            marker_lines: 0,
            failure: None,
            ..Counted::default()
        };
        assert_eq!(
            judge("x", &silent, &mut notes),
            Tally {
                passed: 0,
                failed: 1
            }
        );
        assert_eq!(notes.len(), 3);
    }
}
