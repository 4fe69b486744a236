//! `tmf fmu` (PLACEHOLDER, being implemented).

/// Arguments of `tmf fmu`.
#[derive(Debug, clap::Args)]
pub struct FmuArgs {}

/// Runs `tmf fmu`.
pub fn run(_args: FmuArgs) -> Result<(), String> {
    Err("not implemented yet".into())
}
