//! `tmf fmu`: builds the FMI 2.0 co-simulation FMU of a layout (see `tmf::fmi::package`), or
//! prints only its `modelDescription.xml` (`--model-description-only`, used to keep the
//! repository's top-level `modelDescription.xml` for `ref24` up to date).

use std::path::{Path, PathBuf};
use tmf::fmi::{model_description, package};
use tmf::Layout;

/// Arguments of `tmf fmu`.
#[derive(Debug, clap::Args)]
pub struct FmuArgs {
    /// Built-in layout name (ref24, line2, ...) or the path of a layout JSON file.
    #[arg(long, default_value = "ref24")]
    pub layout: String,
    /// Output file: the .fmu archive (default tmf.fmu), or with --model-description-only the
    /// XML file (default: standard output).
    #[arg(long)]
    pub output: Option<PathBuf>,
    /// The cdylib to ship as binaries/linux64/tmf.so (default: libtmf.so next to this
    /// executable, e.g. target/debug/libtmf.so).
    #[arg(long)]
    pub library: Option<PathBuf>,
    /// Write only modelDescription.xml instead of the whole FMU.
    #[arg(long)]
    pub model_description_only: bool,
}

/// Runs `tmf fmu`.
pub fn run(args: FmuArgs) -> Result<(), String> {
    let layout =
        Layout::load(&args.layout).map_err(|e| format!("layout '{}': {e}", args.layout))?;
    if args.model_description_only {
        return write_model_description(&layout, args.output.as_deref());
    }
    let library = match args.library {
        Some(path) => path,
        None => default_library()?,
    };
    let output = args.output.unwrap_or_else(|| PathBuf::from("tmf.fmu"));
    let description = package::write_fmu(&layout, &library, &output).map_err(|e| e.to_string())?;
    eprintln!(
        "wrote {} (layout '{}', {} thrusters, GUID {})",
        output.display(),
        layout.name,
        layout.len(),
        description.guid
    );
    Ok(())
}

fn write_model_description(layout: &Layout, output: Option<&Path>) -> Result<(), String> {
    let description = model_description::for_layout(layout)
        .map_err(|e| format!("layout '{}': {e}", layout.name))?;
    match output {
        Some(path) => std::fs::write(path, &description.xml)
            .map_err(|e| format!("cannot write '{}': {e}", path.display())),
        None => {
            print!("{}", description.xml);
            Ok(())
        }
    }
}

/// `libtmf.so` in the directory of the running executable.
fn default_library() -> Result<PathBuf, String> {
    let exe = std::env::current_exe()
        .map_err(|e| format!("cannot locate the tmf executable ({e}); pass --library PATH"))?;
    let dir = exe
        .parent()
        .ok_or_else(|| "the tmf executable has no directory; pass --library PATH".to_string())?;
    Ok(dir.join(package::cdylib_name()))
}
