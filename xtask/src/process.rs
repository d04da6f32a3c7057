//! Running child processes: echo the command, stream its output, count libtest result lines.

use std::io::{BufRead, BufReader, Read, Write};
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use crate::Result;

/// Passed and failed test counts, summed over `test result:` lines.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Tests that passed.
    pub passed: u64,
    /// Tests that failed (a suite that crashed or failed to build counts as one).
    pub failed: u64,
}

impl Tally {
    /// Adds another tally to this one.
    pub fn add(&mut self, other: Tally) {
        self.passed += other.passed;
        self.failed += other.failed;
    }
}

/// What a streamed, counted child process did.
#[derive(Clone, Debug, Default)]
pub struct Counted {
    /// Counts from its `test result:` lines.
    pub tally: Tally,
    /// How many `test result:` lines it printed.
    pub result_lines: u32,
    /// How many output lines contained the watched marker.
    pub marker_lines: u32,
    /// Cargo's `warning: `crate` (target) generated N warning(s)` lines: a crate of ours compiled
    /// with warnings (rustc's, or clippy's when clippy-driver is the workspace wrapper).
    pub warning_summaries: Vec<String>,
    /// `None` when it exited with status 0, else why not.
    pub failure: Option<String>,
}

/// Renders a command as a shell-like line for the log.
pub fn display(command: &Command) -> String {
    let mut line = String::new();
    for (key, value) in command.get_envs() {
        if let Some(value) = value {
            line.push_str(&format!(
                "{}={} ",
                key.to_string_lossy(),
                value.to_string_lossy()
            ));
        }
    }
    line.push_str(&command.get_program().to_string_lossy());
    for arg in command.get_args() {
        let arg = arg.to_string_lossy();
        if arg.is_empty() || arg.contains([' ', '"', '\'', '*']) {
            line.push_str(&format!(" '{arg}'"));
        } else {
            line.push(' ');
            line.push_str(&arg);
        }
    }
    line
}

/// Prints the command, runs it with inherited stdio and fails unless it exits with 0.
pub fn run(command: &mut Command) -> Result<()> {
    println!("$ {}", display(command));
    flush();
    let status = command
        .status()
        .map_err(|error| format!("cannot start `{}`: {error}", display(command)))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`{}` failed: {status}", display(command)).into())
    }
}

/// Runs the command quietly and returns its stdout when it exits with 0.
pub fn output(command: &mut Command) -> Option<String> {
    let output = command
        .stdin(Stdio::null())
        .stderr(Stdio::null())
        .output()
        .ok()?;
    output
        .status
        .success()
        .then(|| String::from_utf8_lossy(&output.stdout).into_owned())
}

/// Finds an executable on `PATH`.
pub fn find_on_path(program: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path)
        .map(|dir| dir.join(program))
        .find(|candidate| candidate.is_file())
}

/// Flushes stdout so our lines stay in order with the children's.
pub fn flush() {
    let _ = std::io::stdout().flush();
}

/// Runs the command, streams its stdout and stderr line by line to ours and sums its
/// `test result:` lines; also counts the lines that contain `marker`, if one is given. A
/// `timeout` kills it when it runs longer.
pub fn run_counted(
    command: &mut Command,
    timeout: Option<Duration>,
    marker: Option<&'static str>,
) -> Counted {
    println!("$ {}", display(command));
    flush();
    let spawned = command
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn();
    let mut child = match spawned {
        Ok(child) => child,
        Err(error) => {
            return Counted {
                failure: Some(format!("cannot start: {error}")),
                ..Counted::default()
            };
        }
    };
    let counts = Arc::new(Mutex::new(Counted::default()));
    let mut readers = Vec::new();
    if let Some(stdout) = child.stdout.take() {
        readers.push(spawn_reader(stdout, false, marker, Arc::clone(&counts)));
    }
    if let Some(stderr) = child.stderr.take() {
        readers.push(spawn_reader(stderr, true, marker, Arc::clone(&counts)));
    }

    let started = Instant::now();
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break Ok(status),
            Ok(None) => {}
            Err(error) => break Err(format!("cannot wait: {error}")),
        }
        if timeout.is_some_and(|limit| started.elapsed() > limit) {
            let _ = child.kill();
            let _ = child.wait();
            break Err(format!("killed after {} s", started.elapsed().as_secs()));
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    for reader in readers {
        let _ = reader.join();
    }
    let mut counted = counts
        .lock()
        .map_or_else(|_| Counted::default(), |counts| counts.clone());
    counted.failure = match status {
        Ok(status) if status.success() => None,
        Ok(status) => Some(format!("exited with {status}")),
        Err(reason) => Some(reason),
    };
    counted
}

fn spawn_reader(
    stream: impl Read + Send + 'static,
    is_stderr: bool,
    marker: Option<&'static str>,
    counts: Arc<Mutex<Counted>>,
) -> std::thread::JoinHandle<()> {
    std::thread::spawn(move || {
        let mut reader = BufReader::new(stream);
        let mut raw = Vec::new();
        loop {
            raw.clear();
            match reader.read_until(b'\n', &mut raw) {
                Ok(0) | Err(_) => break,
                Ok(_) => {}
            }
            let line = String::from_utf8_lossy(&raw);
            let line = line.trim_end_matches(['\n', '\r']);
            if let Ok(mut counts) = counts.lock() {
                if let Some(tally) = parse_test_result(line) {
                    counts.tally.add(tally);
                    counts.result_lines += 1;
                }
                if marker.is_some_and(|marker| line.contains(marker)) {
                    counts.marker_lines += 1;
                }
                if is_warning_summary(line) {
                    counts.warning_summaries.push(strip_ansi(line));
                }
            }
            // The macros (not `stdout().lock()`), so libtest captures them in our own tests.
            if is_stderr {
                eprintln!("{line}");
            } else {
                println!("{line}");
            }
        }
    })
}

/// Whether `line` is cargo's summary of a crate's warnings, e.g.
/// ``warning: `rm501-render` (test "golden") generated 2 warnings``.
pub fn is_warning_summary(line: &str) -> bool {
    let line = strip_ansi(line);
    line.starts_with("warning: `")
        && line
            .split_once(") generated ")
            .is_some_and(|(_, rest)| rest.contains(" warning"))
}

/// Parses a libtest summary line such as
/// `test result: FAILED. 3 passed; 1 failed; 0 ignored; 0 measured; 0 filtered out; ...`
/// (also what wasm-bindgen-test-runner and our e2e scripts print).
pub fn parse_test_result(line: &str) -> Option<Tally> {
    let line = strip_ansi(line);
    let (_, summary) = line.split_once("test result:")?;
    let mut tally = Tally::default();
    let mut seen = false;
    for part in summary.split([';', ',', '.']) {
        let mut words = part.split_whitespace();
        let (Some(number), Some(word)) = (words.next(), words.next()) else {
            continue;
        };
        let Ok(number) = number.parse::<u64>() else {
            continue;
        };
        match word {
            "passed" => {
                tally.passed = number;
                seen = true;
            }
            "failed" => {
                tally.failed = number;
                seen = true;
            }
            _ => {}
        }
    }
    seen.then_some(tally)
}

/// Removes ANSI colour escapes (`ESC [ ... letter`).
fn strip_ansi(line: &str) -> String {
    let mut plain = String::with_capacity(line.len());
    let mut chars = line.chars();
    while let Some(c) = chars.next() {
        if c == '\u{1b}' {
            for escaped in chars.by_ref() {
                if escaped.is_ascii_alphabetic() {
                    break;
                }
            }
        } else {
            plain.push(c);
        }
    }
    plain
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cargo_warning_summaries_are_told_apart_from_other_lines() {
        for line in [
            "warning: `rm501-render` (test \"golden\") generated 2 warnings",
            "warning: `xtask` (bin \"xtask\") generated 1 warning (run `cargo clippy --fix --bin \"xtask\"` to apply 1 suggestion)",
            "\u{1b}[33mwarning\u{1b}[0m: `rm501-teachbox` (lib) generated 1 warning",
        ] {
            assert!(is_warning_summary(line), "{line}");
        }
        for line in [
            "warning: unused variable: `x`",
            "WARNING: lavapipe is not a conformant vulkan implementation, testing use only.",
            "test generated_warnings_are_counted ... ok",
            "warning: `rm501-web` (lib) generated",
        ] {
            assert!(!is_warning_summary(line), "{line}");
        }
    }

    #[track_caller]
    fn check(line: &str, expected: Option<(u64, u64)>) {
        let parsed = parse_test_result(line).map(|tally| (tally.passed, tally.failed));
        assert_eq!(parsed, expected, "line: {line:?}");
    }

    #[test]
    fn parses_libtest_and_runner_lines() {
        check(
            "test result: ok. 12 passed; 0 failed; 0 ignored; 0 measured; 0 filtered out; finished in 0.01s",
            Some((12, 0)),
        );
        check(
            "test result: FAILED. 3 passed; 2 failed; 0 ignored; 0 measured; 0 filtered out",
            Some((3, 2)),
        );
        check(
            "\u{1b}[32mtest result: ok.\u{1b}[0m 5 passed; 0 failed",
            Some((5, 0)),
        );
        check(
            "test result: ok. 0 passed; 0 failed; 0 ignored",
            Some((0, 0)),
        );
        check("test result: ok. 4 passed; 1 failed", Some((4, 1)));
    }

    #[test]
    fn ignores_other_lines() {
        check("test kinematics::tests::round_trip ... ok", None);
        check("running 12 tests", None);
        check("12 passed, 0 failed", None);
        check("test result: nothing here", None);
    }

    #[test]
    fn counts_both_streams_and_kills_after_the_timeout() {
        // No `test result:` line here: this runs inside `cargo test --workspace`, whose own
        // tally must not see it (parse_test_result has its own tests).
        let script = "echo 'marker on stdout'; echo 'marker on stderr' >&2; echo other";
        let counted = run_counted(
            Command::new("sh").args(["-c", script]),
            None,
            Some("marker"),
        );
        assert_eq!(counted.tally, Tally::default());
        assert_eq!((counted.result_lines, counted.marker_lines), (0, 2));
        assert_eq!(counted.failure, None);

        let failed = run_counted(Command::new("sh").args(["-c", "exit 3"]), None, None);
        assert!(failed.failure.is_some_and(|reason| reason.contains('3')));

        let started = Instant::now();
        let slow = run_counted(
            Command::new("sleep").arg("30"),
            Some(Duration::from_millis(200)),
            None,
        );
        assert!(started.elapsed() < Duration::from_secs(10));
        assert!(
            slow.failure
                .as_deref()
                .is_some_and(|reason| reason.starts_with("killed")),
            "{slow:?}"
        );

        let missing = run_counted(&mut Command::new("/nonexistent/program"), None, None);
        assert!(
            missing
                .failure
                .is_some_and(|reason| reason.starts_with("cannot start"))
        );
    }

    #[test]
    fn tallies_add_up() {
        let mut total = Tally {
            passed: 1,
            failed: 2,
        };
        total.add(Tally {
            passed: 10,
            failed: 20,
        });
        assert_eq!(
            total,
            Tally {
                passed: 11,
                failed: 22
            }
        );
    }
}
