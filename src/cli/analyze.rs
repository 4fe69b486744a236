//! `tmf analyze` (PLACEHOLDER, being implemented).

/// Arguments of `tmf analyze`.
#[derive(Debug, clap::Args)]
pub struct AnalyzeArgs {}

/// Runs `tmf analyze`.
pub fn run(_args: AnalyzeArgs) -> Result<(), String> {
    Err("not implemented yet".into())
}
