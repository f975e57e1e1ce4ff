//! `xwind`: crosswind safety boundaries of high-speed railway vehicles.
//!
//! `main` parses arguments and hands over to [`run`]; errors are printed as one line and give exit
//! code 2 for bad input, 1 for other failures.

mod args;
mod bench;
mod compare_cmd;
mod error;
mod model_io;
mod output;
mod plot_cmd;
mod reproduce_cmd;
mod results_dir;
mod simulate_cmd;
mod sweep_cmd;

use std::process::ExitCode;

use clap::Parser;

use crate::error::BadInput;

fn main() -> ExitCode {
    let cli = match args::Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(e.kind(), ErrorKind::DisplayHelp | ErrorKind::DisplayVersion) {
                print!("{e}");
                return ExitCode::SUCCESS;
            }
            // One line: clap's first line without its "error: " prefix.
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("invalid arguments");
            eprintln!("xwind: {}", first.trim_start_matches("error: "));
            return ExitCode::from(2);
        }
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
        args::Command::Compare(a) => compare_cmd::run(a),
        args::Command::Plot(a) => plot_cmd::run(a),
        args::Command::Reproduce(a) => reproduce_cmd::run(a),
    }
}
