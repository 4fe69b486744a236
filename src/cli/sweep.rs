//! `tmf sweep`: the static comparison of thesis section 2.5 on any layout, printed as the thesis'
//! tables (markdown) and optionally written as JSON.

use super::common::{check_output_path, LayoutArg, PhysicalArgs};
use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::PathBuf;
use tmf::settings::Shown;
use tmf::sweep::{self, Scenario, SweepConfig, Variant, MAX_SAMPLES};
use tmf::{Method, SettingsError};

/// Arguments of `tmf sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    #[command(flatten)]
    pub layout: LayoutArg,
    /// Scenario of section 2.5.1: 1 = uniform +/-40, 2 = uniform +/-1, 3 = 10 N force sphere,
    /// 4 = 10 N m torque sphere.
    #[arg(long, allow_negative_numbers = true, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=4))]
    pub scenario: u32,
    /// Wrenches inside the controllability envelope to evaluate (1 to 10,000,000).
    #[arg(long, allow_negative_numbers = true, default_value_t = 2000)]
    pub samples: usize,
    /// Random seed (runs are reproducible).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1)]
    pub seed: u64,
    /// Table rows: method names (lp, qp, qp:0.001, ...) or thesis labels (LP1, QP2, MILP3, ...).
    /// Default: the eleven rows of the thesis.
    #[arg(long, num_args = 1.., value_delimiter = ',')]
    pub methods: Vec<String>,
    /// Control frequencies [Hz]. Default: 1/(60, 20, 10, 5 t_mib) = 1.11, 3.33, 6.67, 13.33 Hz.
    #[arg(long, allow_negative_numbers = true, num_args = 1.., value_delimiter = ',')]
    pub f_ctrl: Vec<f64>,
    /// PWM frequencies [Hz]. Default: 5/t_mib and 500/t_mib = 333.3 Hz and 33.3 kHz.
    #[arg(long, allow_negative_numbers = true, num_args = 1.., value_delimiter = ',')]
    pub f_pwm: Vec<f64>,
    /// Also write the full result as JSON.
    #[arg(long)]
    pub json: Option<PathBuf>,
    #[command(flatten)]
    pub physical: PhysicalArgs,
}

/// Runs `tmf sweep`.
pub fn run(args: SweepArgs) -> Result<(), String> {
    if !(1..=MAX_SAMPLES).contains(&args.samples) {
        return Err(format!(
            "--samples {} is invalid: evaluate between 1 and {MAX_SAMPLES} wrenches",
            args.samples
        ));
    }
    if let Some(path) = &args.json {
        check_output_path(path)?;
    }
    let geometry = args.layout.geometry()?;
    let t_mib = args.physical.t_mib;
    let f_ctrl = if args.f_ctrl.is_empty() {
        sweep::thesis_control_frequencies(t_mib)
    } else {
        args.f_ctrl.clone()
    };
    let f_pwm = if args.f_pwm.is_empty() {
        sweep::thesis_pwm_frequencies(t_mib)
    } else {
        args.f_pwm.clone()
    };
    // The base settings are checked at the first cell of the grid (sweep::run checks every
    // cell): at the FMU's default 10/3 Hz, any t_mib above 0.3 s was refused for a frequency
    // the user never chose.
    check_frequency_grid(&args.physical, &f_ctrl, &f_pwm)?;
    let base = args.physical.to_settings(
        Method::Lp,
        f_ctrl.first().copied().unwrap_or(10.0 / 3.0),
        f_pwm.first().copied().unwrap_or(1000.0 / 3.0),
    )?;
    let variants = if args.methods.is_empty() {
        sweep::thesis_variants()
    } else {
        args.methods
            .iter()
            .map(|m| Variant::parse(m))
            .collect::<Result<_, _>>()?
    };
    let config = SweepConfig {
        scenario: Scenario::from_number(args.scenario).expect("clap restricts the range"),
        samples: args.samples,
        seed: args.seed,
        variants,
        f_ctrl,
        f_pwm,
        base,
    };
    let total =
        (config.samples * config.variants.len() * config.f_ctrl.len() * config.f_pwm.len()) as u64;
    let bar = ProgressBar::new(total);
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} allocations ({eta} left)",
        )
        .expect("static template")
        .progress_chars("=> "),
    );
    let defaulted_rows = args.methods.is_empty();
    let result = sweep::run(&geometry, &config, &|k| bar.inc(k)).map_err(|e| {
        match e {
            // The eleven default rows include LP3 and PI2 (antagonistic pairs) and PI1/IPI
            // (a symmetric layout): say how to leave them out on other layouts.
            SettingsError::NoAntagonist { .. } | SettingsError::NotSymmetric { .. }
                if defaulted_rows =>
            {
                format!(
                    "{e} (the default rows are the thesis' eleven methods; choose the rows this \
                     layout supports with --methods, e.g. --methods LP1,LP2,MILP1,QP1)"
                )
            }
            _ => e.to_string(),
        }
    })?;
    bar.finish_and_clear();
    if result
        .cells
        .first()
        .is_some_and(|c| c.samples < config.samples)
    {
        eprintln!(
            "tmf: warning: only {} of {} requested wrenches were inside the envelope",
            result.cells[0].samples, config.samples
        );
    }
    print!("{}", sweep::markdown(&result));
    if let Some(path) = &args.json {
        let text = serde_json::to_string_pretty(&result).map_err(|e| e.to_string())?;
        std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))?;
        eprintln!("tmf: wrote {}", path.display());
    }
    Ok(())
}

/// Checks every `(f_ctrl, f_pwm)` pair of the grid, naming the pair when the frequencies are
/// what fails: the settings' own message ("n_disc = f_pwm / f_ctrl = 6.3 is not an integer")
/// does not say which of several `--f-ctrl` / `--f-pwm` values it is about. Other errors (e.g.
/// `u_max`) are left to the base settings' check.
fn check_frequency_grid(
    physical: &PhysicalArgs,
    f_ctrl: &[f64],
    f_pwm: &[f64],
) -> Result<(), String> {
    for &control in f_ctrl {
        for &pwm in f_pwm {
            let settings = physical.unchecked_settings(Method::Lp, control, pwm);
            match settings.validate() {
                Err(e) if is_frequency_error(&e) => {
                    return Err(format!(
                        "--f-ctrl {} with --f-pwm {}: {e}",
                        Shown(control),
                        Shown(pwm)
                    ))
                }
                _ => {}
            }
        }
    }
    Ok(())
}

/// True for the settings errors that are about the pair `(f_ctrl, f_pwm)`.
fn is_frequency_error(error: &SettingsError) -> bool {
    match error {
        SettingsError::Invalid { name, .. } => matches!(*name, "f_ctrl" | "f_pwm"),
        SettingsError::ControlTooFast { .. }
        | SettingsError::PwmSlowerThanControl { .. }
        | SettingsError::NonIntegerSlots { .. }
        | SettingsError::PlanTooLarge { .. } => true,
        _ => false,
    }
}
