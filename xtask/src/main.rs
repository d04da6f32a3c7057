//! `cargo xtask`: every command a person or the CI runs on this repository.
//!
//! - `setup`  makes a fresh machine of this kind ready (wasm target, wasm-bindgen-cli, Chromium,
//!   lavapipe, npm tools); idempotent.
//! - `test`   runs every suite (native, wasm in headless Chromium, browser end-to-end, lint) and
//!   closes with one plain `N passed, N failed` line.
//! - `dist`   builds the browser site into `dist/` (a WebGPU-only and a WebGPU + WebGL2 bundle).
//! - `serve`  builds `dist/` and serves it on 127.0.0.1.
//! - `bench`  runs the kinematics benchmark.
//! - `size`   shows where the WebGPU bundle's bytes are (by crate, the largest functions).
//!
//! A few small crates do the generic parts (clap: arguments; cargo_metadata: the locked
//! wasm-bindgen version and the target directory; serde_json: package.json and sizes.json;
//! sha2, flate2, brotli: the content-hashed names and the
//! precompressed copies of `dist/`); processes and the static server (http.rs) are std's.

mod assets;
mod dist;
mod http;
mod process;
mod setup;
mod size;
mod test;

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Every xtask error ends up as a message printed once in `main`.
pub type Result<T, E = Box<dyn std::error::Error>> = std::result::Result<T, E>;

/// Build, test and serve the RM-501 Teachbox.
#[derive(Debug, Parser)]
#[command(name = "cargo xtask", bin_name = "cargo xtask")]
struct Cli {
    #[command(subcommand)]
    command: Task,
}

#[derive(Debug, Subcommand)]
enum Task {
    /// Install what the build and the tests need (idempotent).
    Setup,
    /// Run every test suite (or only the named ones); the last line printed is
    /// `N passed, N failed`.
    Test(test::Selection),
    /// Build the browser site into dist/ and print its sizes.
    Dist,
    /// Build dist/ and serve it on http://127.0.0.1:PORT/.
    Serve {
        /// Port on 127.0.0.1.
        #[arg(short, long, default_value_t = 8080)]
        port: u16,
        /// Serve dist/ as it is, without setup and building it first.
        #[arg(long)]
        no_build: bool,
    },
    /// `cargo bench -p rm501-bench --bench kinematics`; ARGS go to the benchmark (criterion).
    Bench {
        /// Arguments for the benchmark, e.g. a filter (`cargo xtask bench -- inverse`).
        #[arg(
            trailing_var_arg = true,
            allow_hyphen_values = true,
            value_name = "ARGS"
        )]
        args: Vec<String>,
    },
    /// Build the WebGPU bundle with its function names and print where its bytes are: code by
    /// crate, the largest functions, the data section (issue 8's size budget).
    Size {
        /// How many groups and functions to list.
        #[arg(long, default_value_t = 25)]
        top: usize,
    },
}

fn main() -> ExitCode {
    let outcome = match Cli::parse().command {
        Task::Setup => setup::run(),
        Task::Test(selection) => test::run(selection),
        Task::Dist => dist::run().map(|_sizes| ()),
        Task::Serve { port, no_build } => serve(port, no_build),
        Task::Bench { args } => bench(&args),
        Task::Size { top } => size::run(top),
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
pub fn cargo_path() -> PathBuf {
    std::env::var_os("CARGO").map_or_else(|| PathBuf::from("cargo"), PathBuf::from)
}

/// A `cargo` command in the repository root.
pub fn cargo() -> std::process::Command {
    let mut command = std::process::Command::new(cargo_path());
    command.current_dir(repo_root());
    // Its output reaches the terminal through our pipe: keep cargo's colours for a person.
    if std::io::IsTerminal::is_terminal(&std::io::stdout())
        && std::env::var_os("CARGO_TERM_COLOR").is_none()
    {
        command.env("CARGO_TERM_COLOR", "always");
    }
    command
}

fn serve(port: u16, no_build: bool) -> Result<()> {
    if !no_build {
        dist::run()?;
    }
    let root = repo_root().join("dist");
    if !root.join("index.html").is_file() {
        return Err(format!(
            "no {}: run `cargo xtask dist`",
            root.join("index.html").display()
        )
        .into());
    }
    let server = http::Site::bind(("127.0.0.1", port), root.clone())
        .map_err(|error| format!("cannot listen on 127.0.0.1:{port}: {error}"))?;
    println!(
        "\nserving {} on http://{}/  (Ctrl-C stops)",
        root.display(),
        server.address()
    );
    server.run();
    Ok(())
}

fn bench(args: &[String]) -> Result<()> {
    // `cargo xtask test` leaves the benchmarks' package out of its clippy run: lint it here.
    process::run(cargo().args([
        "clippy",
        "--package",
        test::BENCH_PACKAGE,
        "--all-targets",
        "--",
        "-D",
        "warnings",
    ]))?;
    let mut command = cargo();
    command.args([
        "bench",
        "--package",
        test::BENCH_PACKAGE,
        "--bench",
        "kinematics",
    ]);
    if !args.is_empty() {
        command.arg("--").args(args);
    }
    process::run(&mut command)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    fn parse(args: &[&str]) -> Result<Task, clap::Error> {
        Cli::try_parse_from(std::iter::once("xtask").chain(args.iter().copied()))
            .map(|cli| cli.command)
    }

    #[test]
    fn the_command_line_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn serve_takes_a_port() {
        for args in [
            &["serve", "--port", "9000"][..],
            &["serve", "--port=9000"],
            &["serve", "-p", "9000"],
        ] {
            assert!(
                matches!(parse(args), Ok(Task::Serve { port: 9000, .. })),
                "{args:?}"
            );
        }
        assert!(matches!(
            parse(&["serve"]),
            Ok(Task::Serve {
                port: 8080,
                no_build: false
            })
        ));
        assert!(matches!(
            parse(&["serve", "--no-build"]),
            Ok(Task::Serve { no_build: true, .. })
        ));
        assert!(parse(&["serve", "--port", "http"]).is_err());
        assert!(parse(&["serve", "--port", "70000"]).is_err());
    }

    #[test]
    fn bench_passes_its_arguments_on() {
        let args = |task| match task {
            Ok(Task::Bench { args }) => args,
            other => panic!("not a bench: {other:?}"),
        };
        assert_eq!(args(parse(&["bench"])), Vec::<String>::new());
        assert_eq!(args(parse(&["bench", "--", "inverse"])), ["inverse"]);
        assert_eq!(args(parse(&["bench", "inverse"])), ["inverse"]);
        assert_eq!(
            args(parse(&["bench", "--", "--save-baseline", "main"])),
            ["--save-baseline", "main"]
        );
    }

    #[test]
    fn unknown_commands_and_options_are_refused() {
        assert!(parse(&[]).is_err());
        assert!(parse(&["deploy"]).is_err());
        assert!(parse(&["setup", "--fast"]).is_err());
        assert!(parse(&["dist", "extra"]).is_err());
        assert!(parse(&["test", "--fast"]).is_err());
    }
}
