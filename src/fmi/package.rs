//! Writing the `.fmu` archive: `modelDescription.xml` (generated), the cdylib as
//! `binaries/<platform>/tmf.so` (FMI 2: `linux64`, FMI 3: `x86_64-linux`), the layout as
//! `resources/layout.json` (the FMU reads it at instantiation), the export options as
//! `resources/interface.json` (when not the defaults), FMI 3's
//! `terminalsAndIcons/terminalsAndIcons.xml` and a short `documentation/index.html`. Entries
//! carry a fixed timestamp, so the same inputs give the same archive.

use super::model::{LAYOUT_RESOURCE, OPTIONS_RESOURCE};
use super::model_description::{self, escape, ModelDescription};
use super::variables::VariableTable;
use super::{ExportOptions, FmiVersion, MODEL_IDENTIFIER};
use crate::config::{ConfigError, Layout};
use crate::geometry::Geometry;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, ZipWriter};

/// Why an FMU could not be written.
#[derive(Debug, Error)]
pub enum PackageError {
    #[error("invalid layout: {0}")]
    Layout(#[from] ConfigError),
    #[error("FMU binary '{path}' not found: {message} (build it with `cargo build`, or pass --library PATH)")]
    Library { path: PathBuf, message: String },
    #[error("cannot write '{path}': {message}")]
    Io { path: PathBuf, message: String },
}

/// The FMI 2 platform folder of this build (`linux64` on x86-64 Linux).
pub fn platform() -> &'static str {
    match (std::env::consts::OS, std::mem::size_of::<usize>()) {
        ("windows", 8) => "win64",
        ("windows", _) => "win32",
        ("macos", _) => "darwin64",
        (_, 4) => "linux32",
        _ => "linux64",
    }
}

/// The platform folder of this build for `version`: FMI 3 uses the platform tuple
/// `<arch>-<os>` (`x86_64-linux`, FMI 3.0 section 2.5.1.1).
pub fn platform_folder(version: FmiVersion) -> String {
    match version {
        FmiVersion::Fmi2 => platform().to_string(),
        FmiVersion::Fmi3 => {
            let os = match std::env::consts::OS {
                "macos" => "darwin",
                other => other,
            };
            format!("{}-{os}", std::env::consts::ARCH)
        }
    }
}

/// File name of the FMU binary on this platform (`tmf.so`).
pub fn binary_name() -> String {
    format!("{MODEL_IDENTIFIER}{}", std::env::consts::DLL_SUFFIX)
}

/// File name of the cdylib cargo builds (`libtmf.so`).
pub fn cdylib_name() -> String {
    format!(
        "{}{MODEL_IDENTIFIER}{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    )
}

/// Writes the FMI 2 FMU for `layout` to `out` with default options, with `library` (the
/// cdylib) as its binary. Returns the model description it contains.
pub fn write_fmu(
    layout: &Layout,
    library: &Path,
    out: &Path,
) -> Result<ModelDescription, PackageError> {
    write_fmu_of(
        layout,
        library,
        out,
        FmiVersion::Fmi2,
        ExportOptions::default(),
    )
}

/// Writes the FMU of `version` with `options` for `layout` to `out`.
pub fn write_fmu_of(
    layout: &Layout,
    library: &Path,
    out: &Path,
    version: FmiVersion,
    options: ExportOptions,
) -> Result<ModelDescription, PackageError> {
    let description = model_description::for_export(layout, version, options)?;
    let geometry = Geometry::from_layout(layout)?;
    let binary = std::fs::read(library).map_err(|e| PackageError::Library {
        path: library.to_path_buf(),
        message: e.to_string(),
    })?;
    let table = VariableTable::build(&geometry.thruster_names, version, options);
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        (
            "modelDescription.xml".into(),
            description.xml.clone().into_bytes(),
        ),
        (
            format!("binaries/{}/{}", platform_folder(version), binary_name()),
            binary,
        ),
        (
            format!("resources/{LAYOUT_RESOURCE}"),
            layout.to_json_pretty().into_bytes(),
        ),
        (
            "documentation/index.html".into(),
            documentation(layout, &table, &description).into_bytes(),
        ),
    ];
    if options != ExportOptions::default() {
        let json = serde_json::to_string_pretty(&options).unwrap_or_default();
        entries.push((format!("resources/{OPTIONS_RESOURCE}"), json.into_bytes()));
    }
    if version == FmiVersion::Fmi3 {
        entries.push((
            "terminalsAndIcons/terminalsAndIcons.xml".into(),
            model_description::terminals_and_icons(&table).into_bytes(),
        ));
    }
    write_zip(out, &entries).map_err(|message| PackageError::Io {
        path: out.to_path_buf(),
        message,
    })?;
    Ok(description)
}

fn write_zip(out: &Path, entries: &[(String, Vec<u8>)]) -> Result<(), String> {
    let file = File::create(out).map_err(|e| e.to_string())?;
    let mut zip = ZipWriter::new(file);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), options)
            .map_err(|e| e.to_string())?;
        zip.write_all(bytes).map_err(|e| e.to_string())?;
    }
    zip.finish().map_err(|e| e.to_string())?;
    Ok(())
}

/// A short HTML page: what the FMU does, its timing, and its variables (from the table).
fn documentation(layout: &Layout, table: &VariableTable, md: &ModelDescription) -> String {
    let mut rows = String::new();
    for v in table.variables() {
        let later_thruster = v.name.starts_with("thruster[") && !v.name.starts_with("thruster[1].");
        let version = table.version();
        if later_thruster {
            continue;
        }
        rows.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&v.name),
            v.causality.name(),
            v.var_type.element(version),
            v.unit.unwrap_or(""),
            escape(&v.description)
        ));
    }
    format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>tmf FMU: {name}</title></head>
<body>
<h1>Thruster Management Function &mdash; layout <code>{name}</code></h1>
<p>{description}</p>
<p>{version} co-simulation FMU (modelIdentifier <code>{MODEL_IDENTIFIER}</code>, GUID <code>{guid}</code>) for
{n} thrusters. Every control tick at <code>t_start + k/f_ctrl</code> samples the commanded wrench
<code>Fx..Tz</code> (body frame, held between communication points), allocates it among the
available thrusters with the selected <code>allocator</code> and modulates the assignment into valve
pulses of whole PWM slots of <code>1/f_pwm</code> with the selected <code>modulator</code>.
Any communication step size works; the delivered impulse is exact.</p>
<h2>Timing</h2>
<pre>
 tick k                                    tick k+1
   | slot 0 | slot 1 | ...      | slot n_disc-1 |
   |_______ ######## ########___|_______________|   valve i (centred pulse)
   ^ inputs sampled, allocation, plan
       t0        t1           t2                   communication points
</pre>
<p><code>on</code>, <code>thrust</code> and <code>n_on</code> describe the valves just before the
communication point; <code>impulse</code>, <code>fuel</code> and <code>valve_openings</code> are cumulative;
<code>applied_*</code> is the mean wrench over the last communication step; <code>assigned</code>,
<code>planned_*</code>, <code>status</code> and <code>solve_time_us</code> belong to the current control interval.
A NaN or infinite command switches all thrusters off for that interval (status 3, Warning).
In FMI 3 the per-thruster quantities are arrays of dimension <code>n_thrusters</code> in layout
order, and with <code>earlyReturnAllowed</code> a step returns early at every valve edge.</p>
<h2>Variables</h2>
<p>FMI 2 thruster blocks <code>thruster[1]</code> .. <code>thruster[{n}]</code> are alike; the first is listed.</p>
<table border="1" cellspacing="0" cellpadding="3">
<tr><th>name</th><th>causality</th><th>type</th><th>unit</th><th>description</th></tr>
{rows}</table>
</body></html>
"#,
        name = escape(&layout.name),
        description = escape(&layout.description),
        guid = md.guid,
        n = layout.len(),
        version = table.version(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn archive_holds_the_four_parts_and_a_missing_library_is_named() {
        let dir = std::env::temp_dir().join(format!("tmf-package-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let library = dir.join("libfake.so");
        std::fs::write(&library, b"not really a library").unwrap();
        let out = dir.join("t.fmu");
        let layout = Layout::builtin("line2").unwrap();
        let md = write_fmu(&layout, &library, &out).unwrap();
        let bytes = std::fs::read(&out).unwrap();
        assert_eq!(&bytes[..4], b"PK\x03\x04", "a zip archive");
        let text = String::from_utf8_lossy(&bytes);
        let binary = format!("binaries/{}/{}", platform(), binary_name());
        for name in [
            "modelDescription.xml",
            binary.as_str(),
            "resources/layout.json",
            "documentation/index.html",
        ] {
            assert!(text.contains(name), "{name} missing");
        }
        assert!(md.xml.contains(r#"name="thruster[2].on""#));
        let missing = write_fmu(&layout, &dir.join("absent.so"), &out).unwrap_err();
        assert!(missing.to_string().contains("absent.so"), "{missing}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
