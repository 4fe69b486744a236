//! Arguments shared by several subcommands (the layout and the TMF settings) and the checks of
//! input and output paths every subcommand makes before it computes anything.

use clap::Args;
use std::path::Path;
use tmf::settings::ThrForceMappingSettings;
use tmf::{Geometry, Method, ModulatorKind, TmfSettings};

/// `--layout NAME|FILE`.
#[derive(Debug, Args)]
pub struct LayoutArg {
    /// Built-in layout name (ref24, cube8, cube8b, pyth12, cube16, cube16b, cube24, cube24b,
    /// line2) or the path of a layout JSON file.
    #[arg(long, default_value = "ref24")]
    pub layout: String,
}

impl LayoutArg {
    /// Loads and validates the layout.
    pub fn geometry(&self) -> Result<Geometry, String> {
        Geometry::load(&self.layout).map_err(|e| format!("layout '{}': {e}", self.layout))
    }
}

/// Thruster properties, modulator and method tuning (defaults as `TmfSettings::default()`).
#[derive(Debug, Args)]
pub struct PhysicalArgs {
    /// Nominal thrust u_max [N].
    #[arg(long, allow_negative_numbers = true, default_value_t = 10.0)]
    pub u_max: f64,
    /// Minimal valve-open time t_mib [s].
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.015)]
    pub t_mib: f64,
    /// Modulator: ideal, bang_bang, pwm, pwpf, sigma_delta.
    #[arg(long, default_value = "pwm")]
    pub modulator: ModulatorKind,
    /// Fuel weight k1 per newton (eqs. 2.12, 2.16).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1.0)]
    pub k1: f64,
    /// MILP weight k2 per active thruster (eq. 2.16).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.01)]
    pub k2: f64,
    /// QP fuel weight k (eq. 2.41): 0.01 is QP1, 0.001 is QP2.
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.01)]
    pub qp_k: f64,
    /// MILP3 tolerated force deviation toward smaller magnitude [N] (eq. 2.19).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.1)]
    pub milp_tol_force: f64,
    /// MILP3 tolerated torque deviation toward smaller magnitude [N m] (eq. 2.19).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.1)]
    pub milp_tol_torque: f64,
    /// Bang-bang cut-off u_cut [N] (eq. 2.49).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.0)]
    pub u_cut: f64,
    /// PWPF minimal input r_min as a fraction of u_max (eq. 2.64).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0.1)]
    pub r_min: f64,
    /// MILP work bound in node LPs per solve; 0 = unlimited (exact). When reached, the best
    /// assignment found so far is used (status suboptimal).
    #[arg(long, allow_negative_numbers = true, default_value_t = 0)]
    pub milp_node_limit: u64,
    #[command(flatten)]
    pub thr_force_mapping: ThrForceMappingArgs,
}

/// Settings of `--method thr_force_mapping` (Basilisk's thrForceMapping, memo 000); an option
/// left out keeps the memo's default.
#[derive(Debug, Args)]
pub struct ThrForceMappingArgs {
    /// thr_force_mapping control axes [C] (body frame): 1 to 3 orthonormal rows "x,y,z;x,y,z"
    /// [default: 1,0,0;0,1,0;0,0,1].
    #[arg(long, value_parser = parse_control_axes, allow_hyphen_values = true)]
    pub control_axes: Option<[[f64; 3]; 3]>,
    /// thr_force_mapping thrForceSign: +1 on-pulsing, -1 off-pulsing (DV thrusters) [default: 1].
    #[arg(long, allow_negative_numbers = true)]
    pub thr_force_sign: Option<i32>,
    /// thr_force_mapping: run the second mapping loop on the used thrusters (use2ndLoop).
    #[arg(long)]
    pub use_2nd_loop: bool,
    /// thr_force_mapping angErrThresh [rad]: scale saturated forces above this torque angle
    /// error (0: whenever saturation turns the torque; above pi: never) [default: 0].
    #[arg(long, allow_negative_numbers = true)]
    pub ang_err_thresh: Option<f64>,
    /// thr_force_mapping epsilon: smallest det([CD][CD]^T) that is inverted [default: 0.000515].
    #[arg(long, allow_negative_numbers = true)]
    pub epsilon: Option<f64>,
}

impl ThrForceMappingArgs {
    /// The default settings with the given options applied (validated with the others).
    pub fn to_settings(&self) -> ThrForceMappingSettings {
        let mut s = ThrForceMappingSettings::default();
        if let Some(axes) = self.control_axes {
            s.control_axes = axes;
        }
        if let Some(sign) = self.thr_force_sign {
            s.thr_force_sign = sign;
        }
        s.use_2nd_loop = self.use_2nd_loop;
        if let Some(angle) = self.ang_err_thresh {
            s.ang_err_thresh = angle;
        }
        if let Some(epsilon) = self.epsilon {
            s.epsilon = epsilon;
        }
        s
    }
}

/// Parses `--control-axes "1,0,0;0,1,0"`: 1 to 3 rows of 3 numbers; missing rows are zero.
fn parse_control_axes(text: &str) -> Result<[[f64; 3]; 3], String> {
    let rows: Vec<&str> = text.split(';').map(str::trim).collect();
    if rows.len() > 3 {
        return Err(format!("'{text}': give 1 to 3 axes separated by ';'"));
    }
    let mut axes = [[0.0; 3]; 3];
    for (j, row) in rows.iter().enumerate() {
        let values: Vec<&str> = row.split(',').map(str::trim).collect();
        if values.len() != 3 {
            return Err(format!(
                "'{text}': axis {} '{row}' needs 3 components x,y,z",
                j + 1
            ));
        }
        for (k, value) in values.iter().enumerate() {
            axes[j][k] = value
                .parse()
                .map_err(|e| format!("'{text}': axis {} component '{value}': {e}", j + 1))?;
        }
    }
    Ok(axes)
}

impl PhysicalArgs {
    /// Settings with the given method and frequencies, validated.
    pub fn to_settings(
        &self,
        method: Method,
        f_ctrl: f64,
        f_pwm: f64,
    ) -> Result<TmfSettings, String> {
        let s = self.unchecked_settings(method, f_ctrl, f_pwm);
        s.validate().map_err(|e| e.to_string())?;
        Ok(s)
    }

    /// Settings with the given method and frequencies, not yet validated.
    pub fn unchecked_settings(&self, method: Method, f_ctrl: f64, f_pwm: f64) -> TmfSettings {
        let mut s = TmfSettings {
            u_max: self.u_max,
            t_mib: self.t_mib,
            f_ctrl,
            f_pwm,
            method,
            modulator: self.modulator,
            ..TmfSettings::default()
        };
        s.alloc.k1 = self.k1;
        s.alloc.k2 = self.k2;
        s.alloc.qp_k = self.qp_k;
        s.alloc.milp_tol_force = self.milp_tol_force;
        s.alloc.milp_tol_torque = self.milp_tol_torque;
        s.modulation.u_cut = self.u_cut;
        s.modulation.r_min = self.r_min;
        s.alloc.milp_node_limit = self.milp_node_limit;
        s.alloc.thr_force_mapping = self.thr_force_mapping.to_settings();
        s
    }
}

/// Settings of `tmf allocate`: physical arguments plus method and frequencies.
#[derive(Debug, Args)]
pub struct SettingsArgs {
    /// Allocation method: pinv, pinv_shift, pinv_double, ipi, lp, lp_round, lp_counter, milp,
    /// milp_band, milp_tol, qp, thr_force_mapping.
    #[arg(long)]
    pub method: Method,
    /// Control frequency f_ctrl [Hz] (default 10/3).
    #[arg(long, allow_negative_numbers = true, default_value_t = 10.0 / 3.0)]
    pub f_ctrl: f64,
    /// PWM slot frequency f_pwm [Hz], a whole multiple of f_ctrl (default 1000/3).
    #[arg(long, allow_negative_numbers = true, default_value_t = 1000.0 / 3.0)]
    pub f_pwm: f64,
    #[command(flatten)]
    pub physical: PhysicalArgs,
}

impl SettingsArgs {
    /// Validated settings.
    pub fn to_settings(&self) -> Result<TmfSettings, String> {
        self.physical
            .to_settings(self.method, self.f_ctrl, self.f_pwm)
    }
}

/// An input file that exists and is a regular file (not a directory), else a message naming it.
pub fn check_input_file(path: &Path) -> Result<(), String> {
    let shown = path.display();
    let metadata = std::fs::metadata(path).map_err(|e| format!("{shown}: cannot open: {e}"))?;
    if metadata.is_dir() {
        return Err(format!("{shown}: is a directory, expected a file"));
    }
    Ok(())
}

/// Checks, before any work, that a file can be written at `path`: its directory exists, the
/// path is not a directory, and the file can be opened for writing (a file created only for
/// the check is removed again).
pub fn check_output_path(path: &Path) -> Result<(), String> {
    let shown = path.display();
    if path.is_dir() {
        return Err(format!("cannot write '{shown}': it is a directory"));
    }
    let parent = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !parent.is_dir() {
        return Err(format!(
            "cannot write '{shown}': directory '{}' does not exist",
            parent.display()
        ));
    }
    let existed = path.exists();
    std::fs::OpenOptions::new()
        .append(true)
        .create(true)
        .open(path)
        .map_err(|e| format!("cannot write '{shown}': {e}"))?;
    if !existed {
        let _ = std::fs::remove_file(path);
    }
    Ok(())
}

/// Checks an output directory: it exists or can be created, and is not a file.
pub fn check_output_dir(dir: &Path) -> Result<(), String> {
    let shown = dir.display();
    if dir.exists() && !dir.is_dir() {
        return Err(format!(
            "cannot write into '{shown}': it is not a directory"
        ));
    }
    std::fs::create_dir_all(dir).map_err(|e| format!("cannot create directory '{shown}': {e}"))
}
