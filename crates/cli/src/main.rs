//! `xwind`: crosswind safety boundaries of high-speed railway vehicles.
//!
//! `main` parses arguments and hands over to [`run`]; errors are printed as one line (a mistyped
//! flag or subcommand adds clap's hint and usage lines) and give exit code 2 for bad input, 1 for
//! other failures.

/// `println!` that never panics: once standard output has been closed (`xwind … | head`: the
/// reader has gone) further output is dropped and the command finishes its work normally (locks
/// released, files written); any other write error is reported once on stderr.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::stdout_line(format_args!($($arg)*))
    };
}

mod alignments_cmd;
mod args;
mod bench;
mod compare_cmd;
mod cwc_cmd;
mod error;
mod export_cmd;
mod model_io;
mod output;
mod plot_cmd;
mod report_cmd;
mod reproduce_cmd;
mod restrict_cmd;
mod results_dir;
mod seeds_cmd;
mod simulate_cmd;
mod sweep_check;
mod sweep_cmd;

use std::process::ExitCode;

/// Source revision of this build (`git describe` at build time, `unknown` outside git; see
/// `build.rs`), recorded in `manifest.json`.
pub const REVISION: &str = env!("XWIND_REVISION");

use clap::Parser;

use crate::error::BadInput;

fn main() -> ExitCode {
    let cli = match args::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => return parse_error(&e),
    };
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            let bad = e.downcast_ref::<BadInput>().is_some();
            eprintln!("xwind: {}", one_line(&e));
            ExitCode::from(if bad { 2 } else { 1 })
        }
    }
}

/// Report an argument error of clap's: help and version on stdout (exit 0), as is the help that
/// `xwind` alone prints; anything else on stderr with exit code 2. The first line is the error
/// without clap's "error: " prefix; for a mistyped flag or subcommand clap's hint ("a similar
/// argument exists") and the usage line follow it, other errors stay on one line.
fn parse_error(e: &clap::Error) -> ExitCode {
    use clap::error::ErrorKind;
    let text = e.to_string();
    if matches!(
        e.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    ) {
        outln!("{}", text.trim_end_matches('\n'));
        return ExitCode::SUCCESS;
    }
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    let first = lines.next().unwrap_or("invalid arguments");
    eprintln!("xwind: {}", first.trim_start_matches("error: "));
    if matches!(
        e.kind(),
        ErrorKind::UnknownArgument | ErrorKind::InvalidSubcommand
    ) {
        for l in lines {
            eprintln!("{l}");
        }
    }
    ExitCode::from(2)
}

/// Set once a write to standard output has failed: later lines are dropped.
static STDOUT_GONE: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Write one line to standard output (see [`outln`]).
pub(crate) fn stdout_line(args: std::fmt::Arguments) {
    use std::io::Write;
    use std::sync::atomic::Ordering;
    if STDOUT_GONE.load(Ordering::Relaxed) {
        return;
    }
    let mut out = std::io::stdout().lock();
    if let Err(e) = out.write_fmt(args).and_then(|()| out.write_all(b"\n")) {
        STDOUT_GONE.store(true, Ordering::Relaxed);
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("xwind: writing to standard output: {e} (further output dropped)");
        }
    }
}

/// The error and its causes on one line, each cause once: errors that already print their
/// source (an I/O error after its path) are not followed by it again.
fn one_line(e: &anyhow::Error) -> String {
    let mut text = String::new();
    for cause in e.chain() {
        let c = cause.to_string();
        if text.contains(&c) {
            continue;
        }
        if !text.is_empty() {
            text.push_str(": ");
        }
        text.push_str(&c);
    }
    text.replace('\n', " ")
}

fn run(cli: args::Cli) -> anyhow::Result<()> {
    match cli.command {
        args::Command::Simulate(a) => simulate_cmd::run(a),
        args::Command::Model(args::ModelCmd::Show(a)) => model_io::show(a),
        args::Command::Bench(a) => bench::run(a),
        args::Command::Sweep(a) => sweep_cmd::run(a),
        args::Command::Merge(a) => sweep_cmd::merge(a),
        args::Command::Compare(a) => compare_cmd::run(a),
        args::Command::Plot(a) => plot_cmd::run(a),
        args::Command::Reproduce(a) => reproduce_cmd::run(a),
        args::Command::Completions(a) => {
            use clap::CommandFactory;
            let mut out = Vec::new();
            clap_complete::generate(a.shell, &mut args::Cli::command(), "xwind", &mut out);
            outln!("{}", String::from_utf8_lossy(&out).trim_end_matches('\n'));
            Ok(())
        }
        args::Command::Cwc(a) => cwc_cmd::run(a),
        args::Command::Restrict(a) => restrict_cmd::run(a),
        args::Command::Report(a) => report_cmd::run(a),
        args::Command::Export(args::ExportCmd::Boundaries(a)) => export_cmd::boundaries(a),
        args::Command::Export(args::ExportCmd::Cwc(a)) => export_cmd::cwc(a),
    }
}
