//! `tmf allocate` (PLACEHOLDER, being implemented).

/// Arguments of `tmf allocate`.
#[derive(Debug, clap::Args)]
pub struct AllocateArgs {}

/// Runs `tmf allocate`.
pub fn run(_args: AllocateArgs) -> Result<(), String> {
    Err("not implemented yet".into())
}
