//! `cargo xtask`: every command a person or the CI runs on this repository.
//!
//! - `setup`  makes a fresh machine of this kind ready (wasm target, wasm-bindgen-cli, Chromium,
//!   lavapipe, npm tools); idempotent.
//! - `test`   runs every suite (native, wasm in headless Chromium, browser end-to-end) and closes
//!   with one plain `N passed, N failed` line.
//! - `dist`   builds the browser site into `dist/` (a WebGPU-only and a WebGPU + WebGL2 bundle).
//! - `serve`  builds `dist/` and serves it on 127.0.0.1.
//! - `bench`  runs the kinematics benchmark.
//!
//! Std-only on purpose: it compiles in seconds on a fresh clone, before anything else is installed.

mod dist;
mod http;
mod process;
mod setup;
mod test;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Every xtask error ends up as a message printed once in `main`.
pub type Result<T, E = Box<dyn std::error::Error>> = std::result::Result<T, E>;

const USAGE: &str = "\
usage: cargo xtask <command> [options]

commands:
  setup                    install what the build and the tests need (idempotent)
  test [--native] [--wasm] [--e2e] [--lint]
                           run every test suite (or only the named ones); the last line
                           printed is `N passed, N failed`
  dist                     build the browser site into dist/ and print its sizes
  serve [--port 8080]      build dist/ and serve it on http://127.0.0.1:PORT/
  bench [-- ARGS...]       cargo bench --bench kinematics, ARGS go to the benchmark
";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((command, rest)) = args.split_first() else {
        eprint!("{USAGE}");
        return ExitCode::FAILURE;
    };
    let outcome = match command.as_str() {
        "setup" => no_options(rest).and_then(|()| setup::run()),
        "test" => test::Selection::from_args(rest).and_then(test::run),
        "dist" => no_options(rest).and_then(|()| dist::run().map(|_sizes| ())),
        "serve" => port_option(rest).and_then(serve),
        "bench" => bench(rest),
        "help" | "--help" | "-h" => {
            print!("{USAGE}");
            Ok(())
        }
        other => Err(format!("unknown command `{other}`\n{USAGE}").into()),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(error) => {
            // `test` has already printed its failures, and its closing line must stay last.
            if !error.is::<test::Silent>() {
                eprintln!("xtask: error: {error}");
            }
            ExitCode::FAILURE
        }
    }
}

/// The repository root (the parent of `xtask/`).
///
/// `cargo run` sets `CARGO_MANIFEST_DIR` for the process too; preferring that over the
/// compile-time value keeps a binary built in another checkout (shared `CARGO_TARGET_DIR`)
/// working on the checkout it is run from.
pub fn repo_root() -> PathBuf {
    let manifest_dir = std::env::var_os("CARGO_MANIFEST_DIR")
        .map_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")), PathBuf::from);
    manifest_dir
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf)
}

/// The `cargo` that runs us (cargo sets `CARGO`), so nested builds use the same toolchain.
pub fn cargo() -> std::process::Command {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut command = std::process::Command::new(cargo);
    command.current_dir(repo_root());
    // Its output reaches the terminal through our pipe: keep cargo's colours for a person.
    if std::io::IsTerminal::is_terminal(&std::io::stdout())
        && std::env::var_os("CARGO_TERM_COLOR").is_none()
    {
        command.env("CARGO_TERM_COLOR", "always");
    }
    command
}

fn no_options(rest: &[String]) -> Result<()> {
    match rest.first() {
        None => Ok(()),
        Some(option) => Err(format!("unexpected argument `{option}`").into()),
    }
}

fn port_option(rest: &[String]) -> Result<u16> {
    let mut port = 8080;
    let mut options = rest.iter();
    while let Some(option) = options.next() {
        let value = match option.as_str() {
            "--port" | "-p" => options.next().ok_or("`--port` needs a value")?.as_str(),
            other => match other.strip_prefix("--port=") {
                Some(value) => value,
                None => return Err(format!("unexpected argument `{other}`").into()),
            },
        };
        port = value
            .parse()
            .map_err(|_| format!("`{value}` is not a port number"))?;
    }
    Ok(port)
}

fn serve(port: u16) -> Result<()> {
    dist::run()?;
    let root = repo_root().join("dist");
    let listener = std::net::TcpListener::bind(("127.0.0.1", port))
        .map_err(|error| format!("cannot listen on 127.0.0.1:{port}: {error}"))?;
    println!(
        "\nserving {} on http://127.0.0.1:{port}/  (Ctrl-C stops)",
        root.display()
    );
    http::serve(listener, root)?;
    Ok(())
}

fn bench(rest: &[String]) -> Result<()> {
    let bench_args = match rest.split_first() {
        Some((first, tail)) if first == "--" => tail,
        _ => rest,
    };
    let mut command = cargo();
    command.args([
        "bench",
        "--package",
        "rm501-teachbox",
        "--bench",
        "kinematics",
    ]);
    if !bench_args.is_empty() {
        command.arg("--").args(bench_args);
    }
    process::run(&mut command)
}
