//! Subcommands of the `tmf` tool, one file each.

pub mod allocate;
pub mod analyze;
pub mod common;
pub mod fmu;
pub mod sweep;

use clap::{Parser, Subcommand};

/// Spacecraft Thruster Management Function: wrench allocation and pulse modulation.
#[derive(Debug, Parser)]
#[command(name = "tmf", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

#[derive(Debug, Subcommand)]
pub enum Command {
    /// Allocate every wrench of a CSV file and modulate it (one control interval per row).
    Allocate(allocate::AllocateArgs),
    /// Reproduce the static comparison of thesis section 2.5 (Tables 2.1-2.12, appendix B).
    Sweep(sweep::SweepArgs),
    /// Configuration quality measures of thesis chapter 3 for one or more layouts.
    Analyze(analyze::AnalyzeArgs),
    /// Build an FMI 2.0 (default) or FMI 3.0 co-simulation FMU for a layout.
    Fmu(fmu::FmuArgs),
}

/// Runs a parsed command line; errors come back as a message for stderr.
pub fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Allocate(args) => allocate::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Analyze(args) => analyze::run(args),
        Command::Fmu(args) => fmu::run(args),
    }
}
