//! `tmf sweep` (PLACEHOLDER, being implemented).

/// Arguments of `tmf sweep`.
#[derive(Debug, clap::Args)]
pub struct SweepArgs {}

/// Runs `tmf sweep`.
pub fn run(_args: SweepArgs) -> Result<(), String> {
    Err("not implemented yet".into())
}
