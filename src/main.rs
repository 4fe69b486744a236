//! `tmf` command-line tool: allocate wrench files, reproduce the thesis' sweeps, analyse layouts
//! and build FMUs. `tmf --help` and `tmf COMMAND --help` describe every option.

mod cli;

use clap::Parser;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse();
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("tmf: error: {message}");
            ExitCode::FAILURE
        }
    }
}
