//! `tmf allocate`: allocate and modulate every wrench of a CSV file.
//!
//! Each input row is one control interval (rows follow each other in time, so stateful
//! modulators such as PWPF carry their state from row to row). The header names the columns
//! `Fx,Fy,Fz,Tx,Ty,Tz` (body frame, N and N m, any order, other columns ignored) and optionally
//! `com_x,com_y,com_z`: the centre of mass (body frame, m) that row's torques are about, from
//! that row on (default: the layout's `center_of_mass`). A UTF-8 byte-order mark before the
//! header, blank lines (also before the header), comment lines (first non-blank character `#`;
//! a comment holding the header, `# Fx,Fy,Fz,Tx,Ty,Tz` as `numpy.savetxt` writes it, is the
//! header) and CRLF line ends are accepted; a row may not
//! hold more values than the header has columns (empty trailing fields aside); every error
//! names the file and the line, and shows a bad field with its control characters escaped.
//!
//! `--unavailable` takes thrusters out of the allocation for the whole file (the mask every
//! allocator takes; an unavailable thruster gets no thrust and never fires). A row with a NaN or
//! infinite component is an all-off interval (status `invalid_input`, `ubar` 0) that puts every
//! modulator channel back to rest, as the FMU does.
//!
//! The output has one row per wrench: `status`, `u1..un` (assignment after dead-zone handling),
//! `ubar1..ubarn` (mean thrust delivered over the interval after modulation, eq. 2.46), `fuel`
//! (sum of `ubar`), `solve_us` (allocation time) and `raw1..rawn` (the method's assignment
//! before the final dead-zone cut; for `thr_force_mapping` Basilisk's signed thrForce, negative
//! for off-pulsing).

use super::common::{check_input_file, check_output_path, LayoutArg, SettingsArgs};
use clap::Args;
use nalgebra::DVector;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::time::Instant;
use tmf::alloc::{self, AllocContext, AllocStatus, Allocation, Method};
use tmf::config::WRENCH_AXES;
use tmf::modulate::{self, SlotPlan};
use tmf::tmf::{CENTER_OF_MASS_NAMES, MAX_CENTER_OF_MASS};
use tmf::Wrench;

/// Arguments of `tmf allocate`.
#[derive(Debug, Args)]
pub struct AllocateArgs {
    #[command(flatten)]
    pub layout: LayoutArg,
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Input CSV with the header `Fx,Fy,Fz,Tx,Ty,Tz` (body frame, N and N m) and optionally
    /// `com_x,com_y,com_z` (centre of mass per row, body frame, m); blank and `#` comment lines
    /// are skipped.
    #[arg(long)]
    pub input: PathBuf,
    /// Output CSV.
    #[arg(long)]
    pub output: PathBuf,
    /// Thrusters out of service in every row (failed or isolated), by name or 1-based index,
    /// comma-separated (`--unavailable T3,7`; a name wins over an index): they get no thrust and
    /// never fire.
    #[arg(long, value_delimiter = ',')]
    pub unavailable: Vec<String>,
}

/// The availability mask of `--unavailable`: each entry is a thruster name of the layout or a
/// 1-based index, else an error naming the entry and what it may be.
pub fn availability_mask(
    names: &[String],
    layout: &str,
    unavailable: &[String],
) -> Result<Vec<bool>, String> {
    let mut available = vec![true; names.len()];
    for entry in unavailable.iter().map(|e| e.trim()) {
        let index = names
            .iter()
            .position(|name| name == entry)
            .or_else(|| {
                entry
                    .parse::<usize>()
                    .ok()
                    .filter(|i| (1..=names.len()).contains(i))
                    .map(|i| i - 1)
            })
            .ok_or_else(|| {
                format!(
                    "--unavailable '{}': not a thruster of layout '{layout}' (give its name or its index 1..={})",
                    entry.escape_debug(),
                    names.len()
                )
            })?;
        available[index] = false;
    }
    Ok(available)
}

/// One row of the wrench file.
#[derive(Debug, Clone, PartialEq)]
pub struct WrenchRow {
    pub wrench: Wrench,
    /// The centre of mass of this row, when the file has `com_*` columns.
    pub center_of_mass: Option<[f64; 3]>,
}

/// Reads the wrench CSV; returns the rows or a message naming the file and the bad line.
pub fn read_wrenches(path: &Path) -> Result<Vec<WrenchRow>, String> {
    check_input_file(path)?;
    let shown = path.display();
    let bytes = std::fs::read(path).map_err(|e| format!("{shown}: cannot read: {e}"))?;
    let mut lines = bytes.split(|&b| b == b'\n').enumerate().map(|(index, raw)| {
        let number = index + 1;
        std::str::from_utf8(raw)
            .map(|text| (number, text.strip_suffix('\r').unwrap_or(text)))
            .map_err(|e| {
                format!(
                    "{shown}: line {number}: not valid UTF-8 (byte 0x{:02x} at column {}); save the file as UTF-8",
                    raw[e.valid_up_to()],
                    e.valid_up_to() + 1
                )
            })
    });
    // The header is the first line that is neither blank nor a comment; a comment that holds the
    // header (`# Fx,Fy,Fz,Tx,Ty,Tz`, as numpy.savetxt writes it by default) is the header. A
    // comment that names a column but does not parse as a header is remembered: should no header
    // follow, its mistake is what the error shows (not only the data row taken for the header).
    let mut near_miss: Option<(usize, String)> = None;
    let near_miss_note = |near_miss: &Option<(usize, String)>| match near_miss {
        Some((number, error)) => format!(
            "; line {number} is a comment that looks like the header but is not one: {error}"
        ),
        None => String::new(),
    };
    let (header_line, header) = loop {
        match lines.next().transpose()? {
            None => {
                return Err(format!(
                    "{shown}: no header line (empty file, or only blank and comment lines), expected the header Fx,Fy,Fz,Tx,Ty,Tz{}",
                    near_miss_note(&near_miss)
                ))
            }
            Some((number, text)) => {
                let text = text.strip_prefix('\u{feff}').unwrap_or(text);
                if text.contains('\r') {
                    return Err(format!(
                        "{shown}: line {number}: the lines end with a bare carriage return (CR, classic Mac OS); save the file with LF or CRLF line ends"
                    ));
                }
                match comment(text) {
                    Some(rest) => match Columns::parse(rest) {
                        Ok(_) => break (number, rest),
                        Err(error) if names_a_column(rest) => near_miss = Some((number, error)),
                        Err(_) => {}
                    },
                    None if text.trim().is_empty() => {}
                    None => break (number, text),
                }
            }
        }
    };
    let columns = Columns::parse(header).map_err(|e| {
        format!(
            "{shown}: line {header_line}: {e}{}",
            near_miss_note(&near_miss)
        )
    })?;
    let mut rows = Vec::new();
    for line in lines {
        let (number, text) = line?;
        if text.trim().is_empty() || comment(text).is_some() {
            continue;
        }
        rows.push(
            columns
                .row(text)
                .map_err(|e| format!("{shown}: line {number}: {e}"))?,
        );
    }
    Ok(rows)
}

/// Decimals of the thrust columns: 9, plus one per decade of `u_max` below 1 N, so that a thrust
/// keeps at least 9 digits after the first of `u_max` (`u_max` = 1e-9 N gives 18: 9 fixed
/// decimals printed every thrust of such thrusters as 0.000000000 or 0.000000001).
fn thrust_decimals(u_max: f64) -> usize {
    let decades = (-u_max.log10()).floor();
    if decades.is_finite() && decades > 0.0 {
        9 + decades.min(300.0) as usize
    } else {
        9
    }
}

/// Whether a comma-separated field of `text` is a column name of the input (`Fx`..`Tz`, `com_*`).
fn names_a_column(text: &str) -> bool {
    text.split(',')
        .map(str::trim)
        .any(|field| WRENCH_AXES.contains(&field) || CENTER_OF_MASS_NAMES.contains(&field))
}

/// The text after the `#` of a comment line (first non-blank character `#`), else `None`.
fn comment(line: &str) -> Option<&str> {
    line.trim_start().strip_prefix('#')
}

/// Positions of the wrench and centre-of-mass columns in the header.
struct Columns {
    /// Number of columns the header names; a row may not hold more non-empty fields.
    width: usize,
    wrench: [usize; 6],
    center_of_mass: Option<[usize; 3]>,
}

impl Columns {
    fn parse(header: &str) -> Result<Columns, String> {
        let names: Vec<&str> = header.split(',').map(str::trim).collect();
        for (k, name) in names.iter().enumerate() {
            if !name.is_empty() && names[..k].contains(name) {
                return Err(format!("column '{name}' appears twice in the header"));
            }
        }
        let find = |name: &str| names.iter().position(|n| *n == name);
        let mut wrench = [0; 6];
        for (slot, axis) in wrench.iter_mut().zip(WRENCH_AXES) {
            *slot = find(axis).ok_or_else(|| {
                format!(
                    "the header must contain Fx,Fy,Fz,Tx,Ty,Tz (missing {axis}; found '{header}')"
                )
            })?;
        }
        let com: Vec<Option<usize>> = CENTER_OF_MASS_NAMES.iter().map(|n| find(n)).collect();
        let center_of_mass = match com.as_slice() {
            [Some(x), Some(y), Some(z)] => Some([*x, *y, *z]),
            [None, None, None] => None,
            _ => {
                let missing: Vec<&str> = CENTER_OF_MASS_NAMES
                    .iter()
                    .zip(&com)
                    .filter(|(_, c)| c.is_none())
                    .map(|(n, _)| *n)
                    .collect();
                return Err(format!(
                    "the centre-of-mass columns go together: com_x,com_y,com_z (missing {})",
                    missing.join(", ")
                ));
            }
        };
        Ok(Columns {
            width: names.len(),
            wrench,
            center_of_mass,
        })
    }

    fn row(&self, line: &str) -> Result<WrenchRow, String> {
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        // Empty trailing fields (a spreadsheet's trailing commas) are harmless; more values than
        // the header has columns mean the fields are shifted, most often by a decimal comma
        // (`1,5` for 1.5), and would be read into the wrong components.
        let used = fields.len() - fields.iter().rev().take_while(|f| f.is_empty()).count();
        if used > self.width {
            return Err(format!(
                "{used} values but the header has {} columns (a decimal comma? write 1.5, not 1,5)",
                self.width
            ));
        }
        let value = |column: usize, name: &str| -> Result<f64, String> {
            let text = fields
                .get(column)
                .ok_or_else(|| format!("missing column {name}"))?;
            text.parse::<f64>()
                .map_err(|e| format!("{name} = '{}': {e}", text.escape_debug()))
        };
        let mut wrench = Wrench::zeros();
        for (axis, (&column, name)) in self.wrench.iter().zip(WRENCH_AXES).enumerate() {
            // NaN and inf are accepted on purpose: the allocator reports them as invalid input.
            wrench[axis] = value(column, name)?;
        }
        let center_of_mass = match self.center_of_mass {
            None => None,
            Some(columns) => {
                let mut c = [0.0; 3];
                for ((v, &column), name) in c.iter_mut().zip(&columns).zip(CENTER_OF_MASS_NAMES) {
                    *v = value(column, name)?;
                    if !(v.is_finite() && v.abs() <= MAX_CENTER_OF_MASS) {
                        return Err(format!(
                            "{name} = {v}: the centre of mass must be finite and within {MAX_CENTER_OF_MASS} m of the body origin"
                        ));
                    }
                }
                Some(c)
            }
        };
        Ok(WrenchRow {
            wrench,
            center_of_mass,
        })
    }
}

/// Runs `tmf allocate`.
pub fn run(args: AllocateArgs) -> Result<(), String> {
    let mut geometry = args.layout.geometry()?;
    let settings = args.settings.to_settings()?;
    let n = geometry.n_thrusters();
    settings.check_plan_size(n).map_err(|e| e.to_string())?;
    let available = availability_mask(&geometry.thruster_names, &geometry.name, &args.unavailable)?;
    check_output_path(&args.output)?;
    let rows = read_wrenches(&args.input)?;
    let ctx = AllocContext::new(&geometry, &settings);
    let mut allocator = alloc::build(settings.method, &ctx).map_err(|e| e.to_string())?;
    let mut modulator =
        modulate::build(settings.modulator, &settings, n).map_err(|e| e.to_string())?;
    let mut plan = SlotPlan::new(n, settings.n_disc() as usize);
    let mut allocation = Allocation::new(n);
    let mut rhs = DVector::zeros(geometry.n_axes());

    let file = std::fs::File::create(&args.output)
        .map_err(|e| format!("{}: {e}", args.output.display()))?;
    let mut out = BufWriter::new(file);
    let header: Vec<String> = std::iter::once("status".to_string())
        .chain((1..=n).map(|i| format!("u{i}")))
        .chain((1..=n).map(|i| format!("ubar{i}")))
        .chain(["fuel".to_string(), "solve_us".to_string()])
        .chain((1..=n).map(|i| format!("raw{i}")))
        .collect();
    let write_err = |e: std::io::Error| format!("{}: {e}", args.output.display());
    writeln!(out, "{}", header.join(",")).map_err(write_err)?;
    let decimals = thrust_decimals(settings.u_max);
    for row in &rows {
        if let Some(c) = row
            .center_of_mass
            .filter(|&c| c != geometry.center_of_mass())
        {
            geometry.set_center_of_mass(c);
            allocator.update_geometry(&geometry);
        }
        let start = Instant::now();
        // As the pipeline (`Tmf`) and the FMU do: a non-finite component anywhere in the command,
        // also one the layout does not control, is invalid input and every thruster stays off.
        let valid = row.wrench.iter().all(|v| v.is_finite());
        if valid {
            geometry.command_to_allocation(&row.wrench, &mut rhs);
            allocator.allocate(&rhs, &available, &mut allocation);
        } else {
            allocation.set_zero(AllocStatus::InvalidInput);
        }
        let solve_us = start.elapsed().as_secs_f64() * 1e6;
        // As the FMU: a NaN/inf row is an all-off interval with every channel at rest.
        modulate::plan_interval(
            modulator.as_mut(),
            &allocation.u,
            &available,
            valid,
            &mut plan,
        );
        let ubar: Vec<f64> = (0..n)
            .map(|i| plan.mean_level(i) * settings.u_max)
            .collect();
        let mut row = vec![allocation.status.name().to_string()];
        row.extend(allocation.u.iter().map(|v| format!("{v:.decimals$}")));
        row.extend(ubar.iter().map(|v| format!("{v:.decimals$}")));
        row.push(format!("{:.decimals$}", ubar.iter().sum::<f64>()));
        row.push(format!("{solve_us:.2}"));
        if settings.method == Method::ThrForceMapping {
            // The module's thrForce itself: shortest round-trip digits, so that tiny forces
            // (a 1e-10 N m request gives 5e-11 N) are not printed as 0.000000000.
            row.extend(allocation.signed_raw.iter().map(|v| format!("{v:?}")));
        } else {
            row.extend(allocation.u_raw.iter().map(|v| format!("{v:.decimals$}")));
        }
        writeln!(out, "{}", row.join(",")).map_err(write_err)?;
    }
    out.flush().map_err(write_err)?;
    eprintln!(
        "tmf: {} wrenches allocated with {} + {} on layout {} ({}) -> {}",
        rows.len(),
        settings.method,
        settings.modulator,
        geometry.name,
        super::fmu::thrusters(n),
        args.output.display()
    );
    Ok(())
}
