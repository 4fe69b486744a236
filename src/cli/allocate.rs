//! `tmf allocate`: allocate and modulate every wrench of a CSV file.
//!
//! Each input row is one control interval (rows follow each other in time, so stateful
//! modulators such as PWPF carry their state from row to row). The output has one row per
//! wrench: `status`, `u1..un` (assignment after dead-zone handling), `ubar1..ubarn` (mean thrust
//! delivered over the interval after modulation, eq. 2.46), `fuel` (sum of `ubar`), `solve_us`
//! (allocation time) and `raw1..rawn` (the method's assignment before the final dead-zone cut;
//! for `thr_force_mapping` Basilisk's signed thrForce, negative for off-pulsing).

use super::common::{LayoutArg, SettingsArgs};
use clap::Args;
use nalgebra::DVector;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::path::PathBuf;
use std::time::Instant;
use tmf::alloc::{self, AllocContext, Allocation, Method};
use tmf::modulate::{self, SlotPlan};
use tmf::Wrench;

/// Arguments of `tmf allocate`.
#[derive(Debug, Args)]
pub struct AllocateArgs {
    #[command(flatten)]
    pub layout: LayoutArg,
    #[command(flatten)]
    pub settings: SettingsArgs,
    /// Input CSV with the header `Fx,Fy,Fz,Tx,Ty,Tz` (body frame, N and N m).
    #[arg(long)]
    pub input: PathBuf,
    /// Output CSV.
    #[arg(long)]
    pub output: PathBuf,
}

/// Reads the wrench CSV; returns the wrenches or a message naming the bad line.
pub fn read_wrenches(path: &PathBuf) -> Result<Vec<Wrench>, String> {
    let file = std::fs::File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = BufReader::new(file).lines();
    let header = lines
        .next()
        .ok_or_else(|| format!("{}: empty file", path.display()))?
        .map_err(|e| e.to_string())?;
    let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
    let columns: Vec<usize> = tmf::config::WRENCH_AXES
        .iter()
        .map(|axis| {
            names.iter().position(|n| n == axis).ok_or_else(|| {
                format!(
                    "{}: header must contain Fx,Fy,Fz,Tx,Ty,Tz (missing {axis})",
                    path.display()
                )
            })
        })
        .collect::<Result<_, _>>()?;
    let mut wrenches = Vec::new();
    for (index, line) in lines.enumerate() {
        let line = line.map_err(|e| e.to_string())?;
        if line.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = line.split(',').map(str::trim).collect();
        let mut w = Wrench::zeros();
        for (axis, &col) in columns.iter().enumerate() {
            let text = fields.get(col).ok_or_else(|| {
                format!(
                    "{}: line {}: missing column {}",
                    path.display(),
                    index + 2,
                    tmf::config::WRENCH_AXES[axis]
                )
            })?;
            // NaN and inf are accepted on purpose: the allocator reports them as invalid input.
            w[axis] = text
                .parse::<f64>()
                .map_err(|e| format!("{}: line {}: '{text}': {e}", path.display(), index + 2))?;
        }
        wrenches.push(w);
    }
    Ok(wrenches)
}

/// Runs `tmf allocate`.
pub fn run(args: AllocateArgs) -> Result<(), String> {
    let geometry = args.layout.geometry()?;
    let settings = args.settings.to_settings()?;
    let n = geometry.n_thrusters();
    let wrenches = read_wrenches(&args.input)?;
    let ctx = AllocContext::new(&geometry, &settings);
    let mut allocator = alloc::build(settings.method, &ctx).map_err(|e| e.to_string())?;
    let mut modulator =
        modulate::build(settings.modulator, &settings, n).map_err(|e| e.to_string())?;
    let mut plan = SlotPlan::new(n, settings.n_disc() as usize);
    let mut allocation = Allocation::new(n);
    let mut rhs = DVector::zeros(geometry.n_axes());
    let available = vec![true; n];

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
    for w in &wrenches {
        geometry.command_to_allocation(w, &mut rhs);
        let start = Instant::now();
        allocator.allocate(&rhs, &available, &mut allocation);
        let solve_us = start.elapsed().as_secs_f64() * 1e6;
        modulator.plan(&allocation.u, &mut plan);
        let ubar: Vec<f64> = (0..n)
            .map(|i| plan.mean_level(i) * settings.u_max)
            .collect();
        let mut row = vec![allocation.status.name().to_string()];
        row.extend(allocation.u.iter().map(|v| format!("{v:.9}")));
        row.extend(ubar.iter().map(|v| format!("{v:.9}")));
        row.push(format!("{:.9}", ubar.iter().sum::<f64>()));
        row.push(format!("{solve_us:.2}"));
        let raw = if settings.method == Method::ThrForceMapping {
            &allocation.signed_raw
        } else {
            &allocation.u_raw
        };
        row.extend(raw.iter().map(|v| format!("{v:.9}")));
        writeln!(out, "{}", row.join(",")).map_err(write_err)?;
    }
    out.flush().map_err(write_err)?;
    eprintln!(
        "tmf: {} wrenches allocated with {} + {} on layout {} ({} thrusters) -> {}",
        wrenches.len(),
        settings.method,
        settings.modulator,
        geometry.name,
        n,
        args.output.display()
    );
    Ok(())
}
