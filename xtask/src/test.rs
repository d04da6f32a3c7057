//! `cargo xtask test`: setup, then every suite, then one plain closing line `N passed, N failed`
//! that sums all suites' `test result:` lines.
//!
//! 1. native — `cargo test --workspace --features render` (unit, integration, doc tests;
//!    golden images through lavapipe);
//! 2. wasm — the lib's and integration tests' `wasm_bindgen_test`s in headless Chromium
//!    (wasm-bindgen-test-runner + chromedriver, flags in `webdriver.json`);
//! 3. e2e — `dist/` served on 127.0.0.1, then `tests/e2e/smoke.mjs` and every
//!    `tests/e2e/*.test.mjs` with node (playwright-core driving the system Chromium);
//! 4. lint — `cargo fmt --check`, and `cargo clippy --all-targets -D warnings` natively (feature
//!    `render`) and for wasm32 (feature `webgl`): one test each.
//!
//! A suite that fails to build, crashes or prints no result counts as one failed test.

use std::path::PathBuf;
use std::process::Command;
use std::time::{Duration, Instant};

use crate::process::{self, Counted, Tally};
use crate::setup::{self, WASM_TARGET};
use crate::{Result, dist, http, repo_root};

/// Longest a single e2e script may run.
const E2E_SCRIPT_TIMEOUT: Duration = Duration::from_secs(600);

/// Seconds one wasm test binary may run in the browser (the runner's default of 20 is too
/// short for a 95 MB debug module on two cores).
const WASM_TEST_TIMEOUT_SECS: &str = "300";

/// Printed by wasm-bindgen-test-runner when it drives a browser (and not Node).
const BROWSER_MARKER: &str = "Running headless tests in";

/// Which suites to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Selection {
    /// `cargo test` natively.
    pub native: bool,
    /// wasm tests in headless Chromium.
    pub wasm: bool,
    /// Browser end-to-end scripts against `dist/`.
    pub e2e: bool,
    /// rustfmt and clippy.
    pub lint: bool,
}

impl Selection {
    /// `--native`, `--wasm`, `--e2e` pick suites; none of them means all.
    ///
    /// # Errors
    /// On an unknown argument.
    pub fn from_args(args: &[String]) -> Result<Selection> {
        let none = Selection {
            native: false,
            wasm: false,
            e2e: false,
            lint: false,
        };
        let mut selection = none;
        for arg in args {
            match arg.as_str() {
                "--native" => selection.native = true,
                "--wasm" => selection.wasm = true,
                "--e2e" => selection.e2e = true,
                "--lint" => selection.lint = true,
                other => {
                    return Err(format!(
                        "unexpected argument `{other}` (use --native, --wasm, --e2e, --lint)"
                    )
                    .into());
                }
            }
        }
        if selection == none {
            selection = Selection {
                native: true,
                wasm: true,
                e2e: true,
                lint: true,
            };
        }
        Ok(selection)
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
    command.args([
        "test",
        "--workspace",
        "--features",
        "rm501-teachbox/render",
        "--no-fail-fast",
    ]);
    let counted = process::run_counted(&mut command, None);
    let mut notes = Vec::new();
    let tally = judge("cargo test", &counted, &mut notes);
    (tally, notes)
}

/// rustfmt and clippy, one test each: formatting, clippy natively, clippy for wasm32.
fn lint() -> (Tally, Vec<String>) {
    let mut tally = Tally::default();
    let mut notes = Vec::new();
    let mut fmt = crate::cargo();
    fmt.args(["fmt", "--all", "--", "--check"]);
    let mut native = crate::cargo();
    native.args([
        "clippy",
        "--workspace",
        "--all-targets",
        "--features",
        "rm501-teachbox/render",
        "--",
        "-D",
        "warnings",
    ]);
    let mut wasm = crate::cargo();
    wasm.args([
        "clippy",
        "--package",
        "rm501-teachbox",
        "--lib",
        "--tests",
        "--target",
        WASM_TARGET,
        "--features",
        "webgl",
        "--",
        "-D",
        "warnings",
    ]);
    for (label, command) in [
        ("cargo fmt --check", &mut fmt),
        ("clippy (native)", &mut native),
        ("clippy (wasm32)", &mut wasm),
    ] {
        match process::run(command) {
            Ok(()) => tally.passed += 1,
            Err(error) => {
                tally.failed += 1;
                notes.push(format!("{label}: {error}"));
            }
        }
    }
    (tally, notes)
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
        .args([
            "test",
            "--package",
            "rm501-teachbox",
            "--target",
            WASM_TARGET,
        ])
        .args(["--features", "webgl", "--lib", "--tests", "--no-fail-fast"]);
    let counted = process::run_counted_watching(&mut command, None, BROWSER_MARKER);
    let mut tally = judge("cargo test (wasm)", &counted.0, &mut notes);
    let ran = counted.0.tally.passed + counted.0.tally.failed;
    if ran > 0 && counted.1 == 0 {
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
        command
            .current_dir(setup::e2e_dir())
            .env("RM501_URL", &url)
            .env("RM501_OUT", &out_dir)
            .arg(&script);
        let counted = process::run_counted(&mut command, Some(E2E_SCRIPT_TIMEOUT));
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

    fn args(list: &[&str]) -> Vec<String> {
        list.iter().map(|arg| (*arg).to_owned()).collect()
    }

    #[test]
    fn no_flag_selects_every_suite() {
        let all = Selection {
            native: true,
            wasm: true,
            e2e: true,
            lint: true,
        };
        assert_eq!(Selection::from_args(&[]).ok(), Some(all));
        let wasm_only = Selection {
            native: false,
            wasm: true,
            e2e: false,
            lint: false,
        };
        assert_eq!(
            Selection::from_args(&args(&["--wasm"])).ok(),
            Some(wasm_only)
        );
        assert!(Selection::from_args(&args(&["--fast"])).is_err());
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
            failure: Some("exited with signal 11".into()),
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
            failure: Some("exited with 101".into()),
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
            failure: None,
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
