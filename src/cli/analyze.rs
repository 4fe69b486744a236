//! `tmf analyze`: the configuration quality measures of thesis chapter 3 (section 3.3) for one or
//! more layouts, printed side by side as Tables 3.3-3.5, optionally as JSON and PNG plots.

use super::common::{check_output_dir, check_output_path};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use tmf::analysis::{self, report, AnalysisOptions, LayoutReport, LpBackend};
use tmf::Geometry;

/// Arguments of `tmf analyze`.
#[derive(Debug, Args)]
#[command(
    after_help = "Measures (thesis chapter 3): I_c form-closure index (LP 3.6); I_m, I_m_f, \
I_m_tau manipulability (eqs. 3.8, 3.9; n/a unless B B^T is diagonal); I_b_Tmax/I_b_Tmin wrench \
bounds (eq. 3.10); I_d_min/max/avg/std boundary distances of LP 3.12 along N random unit \
directions (eqs. 3.11, 3.13), I_T_min/max (eq. 3.14), I_v envelope volume (Monte-Carlo, \
V_ball * mean d^6); I_f1/I_f2/I_f3 minimum fuel of LP1 on the wrench sphere / clean-force sphere \
/ clean-torque sphere of radius u_max (eq. 3.16; wrenches outside the envelope are counted); \
I_r redundancy level (section 3.3.5). *_exact: exact zonotope references.\n\n\
Example: tmf analyze --layout cube8 --layout cube24 --samples 20000 --thesis --json out.json"
)]
pub struct AnalyzeArgs {
    /// Built-in layout name (cube8, cube8b, pyth12, cube16, cube16b, cube24, cube24b, ref24,
    /// line2) or a layout JSON file; repeat to compare layouts side by side.
    #[arg(long, required = true)]
    pub layout: Vec<String>,
    /// Sampled directions N per sampled index (LP 3.12 and each fuel surface).
    #[arg(long, allow_negative_numbers = true, default_value_t = 10_000)]
    pub samples: usize,
    /// Seed of the random directions (runs are reproducible for any thread count).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
    pub seed: u64,
    /// Write the results as JSON: one object per layout, keyed by layout name.
    #[arg(long, value_name = "OUT.json")]
    pub json: Option<PathBuf>,
    /// Write PNG plots into this directory: fuel over the clean-force and clean-torque spheres
    /// and the distribution of I_d, per layout.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<PathBuf>,
    /// Grid step of the fuel sphere plots [deg].
    #[arg(long, allow_negative_numbers = true, default_value_t = 3.0)]
    pub plot_step: f64,
    /// Thrust bound u_max of every thruster [N].
    #[arg(long, allow_negative_numbers = true, default_value_t = 10.0)]
    pub u_max: f64,
    /// Radius of the fuel spheres (default: u_max) [N or N m].
    #[arg(long, allow_negative_numbers = true)]
    pub fuel_radius: Option<f64>,
    /// Weight of the force components in the distance measure (section 3.3.3).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub force_weight: f64,
    /// Weight of the torque components in the distance measure (section 3.3.3).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub torque_weight: f64,
    /// LP solver: simplex (default) or clarabel (interior-point reference).
    #[arg(long, default_value = "simplex")]
    pub solver: LpBackend,
    /// Print the thesis' row (Tables 3.3-3.5) under each layout it tabulates: the built-in matrix
    /// of that name with the thesis' settings (u_max = 10 N, unit weights, fuel radius u_max);
    /// otherwise say why the row does not apply.
    #[arg(long)]
    pub thesis: bool,
    /// Skip the redundancy level (it enumerates thruster failure combinations).
    #[arg(long)]
    pub no_redundancy: bool,
    /// Skip the exact envelope references (they enumerate thruster subsets and box vertices).
    #[arg(long)]
    pub no_exact: bool,
}

impl AnalyzeArgs {
    fn options(&self) -> AnalysisOptions {
        AnalysisOptions {
            u_max: self.u_max,
            samples: self.samples,
            seed: self.seed,
            fuel_radius: self.fuel_radius,
            force_weight: self.force_weight,
            torque_weight: self.torque_weight,
            backend: self.solver,
            redundancy: !self.no_redundancy,
            exact: !self.no_exact,
        }
    }
}

fn progress_bar(layout: &str) -> ProgressBar {
    let bar = ProgressBar::new(0).with_prefix(layout.to_string());
    bar.set_style(
        ProgressStyle::with_template(
            "{prefix:>8} {elapsed_precise} [{bar:40}] {pos}/{len} LPs ({eta} left) {msg}",
        )
        .expect("static template"),
    );
    bar
}

/// Finest grid of the fuel sphere plots [deg] (3600 x 1800 LPs per sphere).
const MIN_PLOT_STEP: f64 = 0.1;

/// Runs `tmf analyze`.
pub fn run(args: AnalyzeArgs) -> Result<(), String> {
    if !(args.plot_step.is_finite() && (MIN_PLOT_STEP..=90.0).contains(&args.plot_step)) {
        return Err(format!(
            "--plot-step = {} is invalid: must lie in [{MIN_PLOT_STEP}, 90] degrees",
            tmf::settings::Shown(args.plot_step)
        ));
    }
    if let Some(path) = &args.json {
        check_output_path(path)?;
    }
    if let Some(dir) = &args.plot {
        check_output_dir(dir)?;
    }
    let options = args.options();
    options.validate().map_err(|e| e.to_string())?;
    let geometries = args
        .layout
        .iter()
        .map(|name| Geometry::load(name).map_err(|e| format!("layout '{name}': {e}")))
        .collect::<Result<Vec<_>, _>>()?;
    let mut reports: Vec<LayoutReport> = Vec::with_capacity(geometries.len());
    // Plots go under the JSON keys: two layouts of one name must not overwrite each other.
    let keys = report::unique_names(geometries.iter().map(|g| g.name.as_str()));
    for (geometry, key) in geometries.iter().zip(&keys) {
        let bar = progress_bar(&geometry.name);
        let report = analysis::analyze(geometry, &options, &bar).map_err(|e| e.to_string())?;
        if let Some(dir) = &args.plot {
            bar.set_message("plots");
            let named = LayoutReport {
                layout: key.clone(),
                ..report.clone()
            };
            let written = analysis::plot::write_plots(geometry, &named, dir, args.plot_step, &bar)
                .map_err(|e| e.to_string())?;
            for path in written {
                eprintln!("wrote {}", path.display());
            }
        }
        bar.finish_and_clear();
        reports.push(report);
    }
    println!(
        "Configuration quality measures (thesis chapter 3): u_max = {} N, N = {} samples, seed {}, \
         fuel radius {}, weights force {} / torque {}, solver {}",
        options.u_max,
        options.samples,
        options.seed,
        options.radius(),
        options.force_weight,
        options.torque_weight,
        options.backend
    );
    println!();
    print!("{}", report::tables(&reports, args.thesis));
    if let Some(path) = &args.json {
        std::fs::write(path, report::to_json(&reports))
            .map_err(|e| format!("cannot write '{}': {e}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}
