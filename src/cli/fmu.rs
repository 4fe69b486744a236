//! `tmf fmu`: builds the FMI 2.0 (default) or FMI 3.0 co-simulation FMU of a layout (see
//! `tmf::fmi::package`), or prints only its `modelDescription.xml` (`--model-description-only`,
//! used to keep the repository's top-level `modelDescription.xml` for `ref24` up to date).

use super::common::check_output_path;
use std::path::{Path, PathBuf};
use tmf::fmi::{model_description, package, EnumerationStyle, ExportOptions, FmiVersion};
use tmf::{Geometry, Layout};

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
    /// The cdylib to ship as binaries/<platform>/tmf.so (default: libtmf.so next to this
    /// executable, e.g. target/debug/libtmf.so). It holds both the FMI 2 and the FMI 3 ABI.
    #[arg(long)]
    pub library: Option<PathBuf>,
    /// Write only modelDescription.xml instead of the whole FMU.
    #[arg(long)]
    pub model_description_only: bool,
    /// FMI version of the FMU: 2 (FMI 2.0) or 3 (FMI 3.0: per-thruster arrays, early return at
    /// valve edges, terminals).
    #[arg(long, default_value_t = 2, value_parser = clap::value_parser!(u32).range(2..=3))]
    pub fmi_version: u32,
    /// How `allocator` and `modulator` are declared: `enumeration` (Enumeration variables) or
    /// `integer` (Integer / Int32 parameters with min, max and the items in the description,
    /// for importers such as libcosim that ignore enumerations).
    #[arg(long, default_value = "enumeration", value_parser = parse_style)]
    pub enumerations: EnumerationStyle,
}

fn parse_style(text: &str) -> Result<EnumerationStyle, String> {
    [EnumerationStyle::Enumeration, EnumerationStyle::Integer]
        .into_iter()
        .find(|style| style.name() == text)
        .ok_or_else(|| format!("'{text}' is not one of: enumeration, integer"))
}

/// Runs `tmf fmu`.
pub fn run(args: FmuArgs) -> Result<(), String> {
    let layout =
        Layout::load(&args.layout).map_err(|e| format!("layout '{}': {e}", args.layout))?;
    // The geometry checks (axes, columns, frames) before anything else, naming the file as
    // `analyze` and `allocate` do.
    Geometry::from_layout(&layout).map_err(|e| format!("layout '{}': {e}", args.layout))?;
    let version = FmiVersion::from_major(args.fmi_version)
        .ok_or_else(|| format!("--fmi-version {} is not 2 or 3", args.fmi_version))?;
    let options = ExportOptions {
        enumerations: args.enumerations,
    };
    if let Some(path) = &args.output {
        check_output_path(path)?;
    }
    if args.model_description_only {
        return write_model_description(&layout, version, options, args.output.as_deref());
    }
    let library = match args.library {
        Some(path) => path,
        None => default_library()?,
    };
    check_library(&library, version)?;
    let output = args.output.unwrap_or_else(|| PathBuf::from("tmf.fmu"));
    check_output_path(&output)?;
    let description = package::write_fmu_of(&layout, &library, &output, version, options)
        .map_err(|e| e.to_string())?;
    eprintln!(
        "wrote {} ({version}, layout '{}', {}, GUID {})",
        output.display(),
        layout.name,
        thrusters(layout.len()),
        description.guid
    );
    Ok(())
}

fn write_model_description(
    layout: &Layout,
    version: FmiVersion,
    options: ExportOptions,
    output: Option<&Path>,
) -> Result<(), String> {
    let description = model_description::for_export(layout, version, options)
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

/// Refuses a `--library` that an importer could not load as this FMU's binary: a directory, or
/// (on Linux, the platform the FMU is built for) a file that is not an ELF shared library
/// exporting the FMI entry points of `version` (`tmf`, `libtmf.rlib` or a stale build).
fn check_library(library: &Path, version: FmiVersion) -> Result<(), String> {
    let shown = library.display();
    if library.is_dir() {
        return Err(format!(
            "--library '{shown}' is a directory; pass the cdylib file ({})",
            package::cdylib_name()
        ));
    }
    if !cfg!(target_os = "linux") || !library.exists() {
        // The package step names a missing file.
        return Ok(());
    }
    let bytes = std::fs::read(library).map_err(|e| format!("--library '{shown}': {e}"))?;
    let entry = match version {
        FmiVersion::Fmi2 => "fmi2DoStep",
        FmiVersion::Fmi3 => "fmi3DoStep",
    };
    match elf_dynamic_symbols(&bytes) {
        None => Err(format!(
            "--library '{shown}' is not a 64-bit ELF shared library; pass the cdylib `cargo build` writes ({})",
            package::cdylib_name()
        )),
        Some(symbols) if !symbols.contains(&entry.as_bytes()) => Err(format!(
            "--library '{shown}' does not export {entry}, so it is not the tmf cdylib of {version}; pass the {} that `cargo build` writes",
            package::cdylib_name()
        )),
        Some(_) => Ok(()),
    }
}

/// Names of the defined symbols in the dynamic symbol table (`.dynsym`) of a little-endian
/// 64-bit ELF file, or `None` when `bytes` is not one (bounds-checked, never panics).
fn elf_dynamic_symbols(bytes: &[u8]) -> Option<Vec<&[u8]>> {
    let u16_at = |at: usize| Some(u16::from_le_bytes(bytes.get(at..at + 2)?.try_into().ok()?));
    let u32_at = |at: usize| Some(u32::from_le_bytes(bytes.get(at..at + 4)?.try_into().ok()?));
    let u64_at = |at: usize| {
        let value = u64::from_le_bytes(bytes.get(at..at + 8)?.try_into().ok()?);
        usize::try_from(value).ok()
    };
    const SHT_DYNSYM: u32 = 11;
    if bytes.get(..6)? != b"\x7fELF\x02\x01" {
        return None;
    }
    let section_table = u64_at(0x28)?;
    let entry_size = usize::from(u16_at(0x3a)?);
    let count = usize::from(u16_at(0x3c)?);
    let section = |k: usize| section_table.checked_add(k.checked_mul(entry_size)?);
    let dynsym = (0..count).find_map(|k| {
        let at = section(k)?;
        (u32_at(at + 4)? == SHT_DYNSYM).then_some(at)
    })?;
    let (offset, size) = (u64_at(dynsym + 0x18)?, u64_at(dynsym + 0x20)?);
    let strings_at = section(usize::try_from(u32_at(dynsym + 0x28)?).ok()?)?;
    let strings = bytes.get(u64_at(strings_at + 0x18)?..)?;
    let strings = strings.get(..u64_at(strings_at + 0x20)?.min(strings.len()))?;
    let symbols = bytes.get(offset..offset.checked_add(size)?)?;
    let names = symbols
        .chunks_exact(24)
        .filter(|symbol| symbol[6..8] != [0, 0]) // st_shndx 0: undefined (imported)
        .filter_map(|symbol| {
            let name = usize::try_from(u32::from_le_bytes(symbol[..4].try_into().ok()?)).ok()?;
            let tail = strings.get(name..)?;
            Some(&tail[..tail.iter().position(|&b| b == 0)?])
        })
        .collect();
    Some(names)
}

/// "1 thruster", "24 thrusters".
pub(crate) fn thrusters(n: usize) -> String {
    if n == 1 {
        "1 thruster".to_string()
    } else {
        format!("{n} thrusters")
    }
}
