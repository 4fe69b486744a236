//! The static input-output comparison of thesis section 2.5: sample wrenches inside the
//! controllability envelope, allocate and modulate each one for every method and every pair
//! `(f_ctrl, f_pwm)`, and average the measures of [`crate::metrics`] into the thesis' tables
//! (Tables 2.1-2.12 and appendix B).
//!
//! Scenarios (section 2.5.1): 1 = components uniform in +/-40 N, +/-40 N m; 2 = uniform in
//! +/-1; 3 = pure forces of 10 N on the sphere; 4 = pure torques of 10 N m on the sphere. The
//! thesis triangulates the sphere from an icosahedron; here directions are drawn uniformly at
//! random (seeded), which samples the same sphere without a preferred subdivision. Only wrenches
//! inside the envelope are kept (the LP1 feasibility of eq. 2.12 decides, which is what the
//! thesis' zero QP reconstruction error tests); `samples` counts kept wrenches.
//!
//! Each wrench is one independent control interval: the modulator starts from its initial state
//! for every sample, as in the thesis' per-interval comparison.
//!
//! Every measure is averaged over all samples, the mean thrust of actuated thrusters too (0 for
//! a sample in which nothing fires, as the thesis' Tables B.15, B.29 and B.43 count it). Each
//! cell carries standard errors (of the means, of the standard deviations and of the relative
//! errors) so that docs/static_compare.py and tests/static_comparison.rs can compare it with the
//! thesis' tables cell by cell.

use crate::alloc::{self, AllocContext, Allocation, Method};
use crate::analysis::report::fixed;
use crate::geometry::{Geometry, Wrench};
use crate::metrics::{self, WrenchMetrics};
use crate::modulate::{self, SlotPlan};
use crate::settings::{SettingsError, TmfSettings};
use crate::solver::dual_simplex::DualSimplex;
use crate::solver::{LpProblem, LpSolver, LpStatus};
use nalgebra::DVector;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// The four scenarios of section 2.5.1.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Scenario {
    /// Scenario 1: every component uniform in [-40, 40].
    Uniform40,
    /// Scenario 2: every component uniform in [-1, 1].
    Uniform1,
    /// Scenario 3: pure forces of 10 N, directions uniform on the sphere.
    ForceSphere,
    /// Scenario 4: pure torques of 10 N m, directions uniform on the sphere.
    TorqueSphere,
}

impl Scenario {
    /// Scenario by its thesis number 1-4.
    pub fn from_number(n: u32) -> Option<Scenario> {
        Some(match n {
            1 => Scenario::Uniform40,
            2 => Scenario::Uniform1,
            3 => Scenario::ForceSphere,
            4 => Scenario::TorqueSphere,
            _ => return None,
        })
    }

    /// Thesis number 1-4.
    pub fn number(self) -> u32 {
        match self {
            Scenario::Uniform40 => 1,
            Scenario::Uniform1 => 2,
            Scenario::ForceSphere => 3,
            Scenario::TorqueSphere => 4,
        }
    }

    fn draw(self, rng: &mut ChaCha8Rng) -> Wrench {
        match self {
            Scenario::Uniform40 => Wrench::from_fn(|_, _| rng.gen_range(-40.0..=40.0)),
            Scenario::Uniform1 => Wrench::from_fn(|_, _| rng.gen_range(-1.0..=1.0)),
            Scenario::ForceSphere => {
                let d = unit_vector3(rng) * 10.0;
                Wrench::new(d[0], d[1], d[2], 0.0, 0.0, 0.0)
            }
            Scenario::TorqueSphere => {
                let d = unit_vector3(rng) * 10.0;
                Wrench::new(0.0, 0.0, 0.0, d[0], d[1], d[2])
            }
        }
    }
}

/// A unit vector uniform on the sphere (shared with the chapter-3 sampling).
fn unit_vector3(rng: &mut ChaCha8Rng) -> nalgebra::Vector3<f64> {
    let mut v = [0.0; 3];
    crate::analysis::sampling::unit_vector(rng, &mut v);
    nalgebra::Vector3::from(v)
}

/// One row of the tables: a method with its settings variant (QP1 and QP2 differ in k).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Variant {
    /// Row label (thesis label, e.g. `LP1`, `QP2`).
    pub label: String,
    pub method: Method,
    /// QP fuel weight override (eq. 2.41).
    pub qp_k: Option<f64>,
}

impl Variant {
    fn new(label: &str, method: Method, qp_k: Option<f64>) -> Variant {
        Variant {
            label: label.to_string(),
            method,
            qp_k,
        }
    }

    /// Parses `lp`, `qp` (QP1), `qp:0.001`, or a thesis label such as `QP2` or `MILP3`.
    pub fn parse(text: &str) -> Result<Variant, String> {
        if let Some(v) = thesis_variants()
            .into_iter()
            .find(|v| v.label.eq_ignore_ascii_case(text))
        {
            return Ok(v);
        }
        let (name, k) = match text.split_once(':') {
            Some((name, k)) => (
                name,
                Some(k.parse::<f64>().map_err(|e| format!("{text}: {e}"))?),
            ),
            None => (text, None),
        };
        let method: Method = name.parse().map_err(|e| {
            let labels: Vec<String> = thesis_variants().into_iter().map(|v| v.label).collect();
            format!("{e}, or a thesis label ({})", labels.join(", "))
        })?;
        if k.is_some() && method != Method::Qp {
            return Err(format!(
                "{text}: a fuel weight ':k' is only for qp (eq. 2.41), not for {method}"
            ));
        }
        let label = match (method, k) {
            (Method::Qp, Some(k)) => format!("QP(k={k})"),
            (Method::Qp, None) => "QP1".to_string(),
            _ => method.thesis_label().to_string(),
        };
        Ok(Variant::new(
            &label,
            method,
            k.or((method == Method::Qp).then_some(0.01)),
        ))
    }
}

/// The eleven rows of the thesis' tables in their order (section 2.5.1's list).
pub fn thesis_variants() -> Vec<Variant> {
    vec![
        Variant::new("LP1", Method::Lp, None),
        Variant::new("LP2", Method::LpRound, None),
        Variant::new("LP3", Method::LpCounter, None),
        Variant::new("MILP1", Method::Milp, None),
        Variant::new("MILP2", Method::MilpBand, None),
        Variant::new("MILP3", Method::MilpTol, None),
        Variant::new("QP1", Method::Qp, Some(0.01)),
        Variant::new("QP2", Method::Qp, Some(0.001)),
        Variant::new("PI1", Method::PinvShift, None),
        Variant::new("PI2", Method::PinvDouble, None),
        Variant::new("IPI", Method::Ipi, None),
    ]
}

/// Control frequencies of section 2.5.1: 1/(60, 20, 10, 5 t_mib).
pub fn thesis_control_frequencies(t_mib: f64) -> Vec<f64> {
    [60.0, 20.0, 10.0, 5.0]
        .iter()
        .map(|k| 1.0 / (k * t_mib))
        .collect()
}

/// PWM frequencies of section 2.5.1: 5/t_mib and 500/t_mib.
pub fn thesis_pwm_frequencies(t_mib: f64) -> Vec<f64> {
    vec![5.0 / t_mib, 500.0 / t_mib]
}

/// What to sweep.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepConfig {
    pub scenario: Scenario,
    /// Wrenches inside the envelope to evaluate.
    pub samples: usize,
    pub seed: u64,
    pub variants: Vec<Variant>,
    pub f_ctrl: Vec<f64>,
    pub f_pwm: Vec<f64>,
    /// Base settings (u_max, t_mib, weights, modulator); f_ctrl, f_pwm, method are swept.
    pub base: TmfSettings,
}

/// Mean and standard deviation of one measure over the samples.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Stat {
    pub mean: f64,
    pub std: f64,
    /// Standard error of `std` itself (delta method on the fourth central moment:
    /// `sqrt((m4 - s^4) / n) / (2 s)`); what the standard-deviation tables (Tables 2.5, B.9,
    /// B.23, B.37) are compared with.
    #[serde(default)]
    pub std_se: f64,
}

impl Stat {
    fn of(values: impl Iterator<Item = f64> + Clone) -> Stat {
        let n = values.clone().count().max(1) as f64;
        let mean = values.clone().sum::<f64>() / n;
        let var = values.clone().map(|v| (v - mean) * (v - mean)).sum::<f64>() / (n - 1.0).max(1.0);
        let m4 = values.map(|v| (v - mean).powi(4)).sum::<f64>() / n;
        let std = var.sqrt();
        let std_se = if std > 0.0 {
            ((m4 - var * var).max(0.0) / n).sqrt() / (2.0 * std)
        } else {
            0.0
        };
        Stat { mean, std, std_se }
    }

    /// Standard error of the mean for `n` samples.
    pub fn standard_error(&self, n: usize) -> f64 {
        self.std / (n.max(1) as f64).sqrt()
    }
}

/// Averages of every measure for one (variant, f_ctrl, f_pwm) cell.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct CellResult {
    pub label: String,
    pub f_ctrl: f64,
    pub f_pwm: f64,
    pub samples: usize,
    pub force_error_assigned: Stat,
    pub torque_error_assigned: Stat,
    pub force_error_modulated: Stat,
    pub torque_error_modulated: Stat,
    /// Mean relative force error after modulation [%] (Table 2.3): the sum of `|e_j| / |T_j|`
    /// over all samples and non-zero commanded force components, divided by their count.
    pub relative_force_error_pct: f64,
    /// Mean relative torque error after modulation [%] (Table 2.4).
    pub relative_torque_error_pct: f64,
    /// Standard errors of the two ratios above [%] (delta method over samples).
    #[serde(default)]
    pub relative_force_error_se_pct: f64,
    #[serde(default)]
    pub relative_torque_error_se_pct: f64,
    pub corrected_thrust: Stat,
    pub overactuated_force: Stat,
    pub overactuated_torque: Stat,
    pub fuel: Stat,
    pub assigned_thrusters: Stat,
    pub actuated_thrusters: Stat,
    /// Mean delivered thrust of the actuated thrusters \[N\] (Tables B.15, B.29, B.43), averaged
    /// over **all** samples with 0 for a sample in which nothing fires, as the thesis' tables do
    /// (scenario 2, LP1 at 13.33 Hz: 0.00 with 0.00 thrusters; LP2: 0.14 = its fuel with 0.07
    /// thrusters, i.e. one thruster of 2 N in 7 % of the samples).
    pub mean_actuated_thrust: Stat,
    /// The same mean over the samples in which something fires only (tmf's definition before
    /// issue 9, item 13; kept for the comparison in docs/static_comparison.md).
    #[serde(default)]
    pub mean_actuated_thrust_firing_only: Stat,
    /// Allocation time \[ms\]: median and 99th percentile.
    pub solve_ms_median: f64,
    pub solve_ms_p99: f64,
    /// Samples per status (ok, dead-zone corrected, outside envelope, invalid, fallback).
    pub status_counts: [usize; 6],
}

/// Full sweep result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepResult {
    pub layout: String,
    pub config: SweepConfig,
    /// Wrenches drawn to obtain `samples` inside the envelope.
    pub drawn: usize,
    pub cells: Vec<CellResult>,
}

/// LP1 feasibility (eq. 2.12b-c) of a wrench over the controlled axes (command frame, the
/// right-hand side of `Geometry::b`): is it inside the envelope?
pub struct EnvelopeTest {
    solver: DualSimplex,
    b: nalgebra::DMatrix<f64>,
    cost: Vec<f64>,
    lo: Vec<f64>,
    hi: Vec<f64>,
    x: Vec<f64>,
    rhs: DVector<f64>,
}

impl EnvelopeTest {
    /// Envelope test for thrusts in [0, u_max].
    pub fn new(geometry: &Geometry, u_max: f64) -> EnvelopeTest {
        let n = geometry.n_thrusters();
        EnvelopeTest {
            solver: DualSimplex::new(geometry.n_axes(), n),
            b: geometry.b.clone(),
            cost: vec![1.0; n],
            lo: vec![0.0; n],
            hi: vec![u_max; n],
            x: vec![0.0; n],
            rhs: DVector::zeros(geometry.n_axes()),
        }
    }

    /// True when the body-frame wrench can be produced exactly by continuous thrusts.
    pub fn contains(&mut self, geometry: &Geometry, body: &Wrench) -> bool {
        geometry.command_to_allocation(body, &mut self.rhs);
        let problem = LpProblem {
            a: &self.b,
            b: self.rhs.as_slice(),
            c: &self.cost,
            lo: &self.lo,
            hi: &self.hi,
        };
        self.solver.solve(&problem, &mut self.x).status == LpStatus::Optimal
    }
}

/// Draws `samples` wrenches inside the envelope; returns them and the number drawn. Gives up
/// after `1000 samples` draws (a layout whose envelope the scenario rarely hits), and keeps at
/// most [`MAX_SAMPLES`] wrenches whatever `samples` asks for, so that memory stays bounded.
pub fn sample_wrenches(
    geometry: &Geometry,
    scenario: Scenario,
    samples: usize,
    seed: u64,
    u_max: f64,
) -> (Vec<Wrench>, usize) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut test = EnvelopeTest::new(geometry, u_max);
    let samples = samples.min(MAX_SAMPLES);
    let mut kept = Vec::with_capacity(samples);
    let mut drawn = 0usize;
    let max_draws = samples.saturating_mul(1000).max(1000);
    while kept.len() < samples && drawn < max_draws {
        drawn += 1;
        let w = scenario.draw(&mut rng);
        if test.contains(geometry, &w) {
            kept.push(w);
        }
    }
    (kept, drawn)
}

/// Per-thread evaluation state: allocator, modulator and buffers for one cell.
struct Evaluator {
    allocator: Box<dyn alloc::Allocator>,
    modulator: Box<dyn modulate::Modulator>,
    plan: SlotPlan,
    allocation: Allocation,
    rhs: DVector<f64>,
    ubar: Vec<f64>,
    available: Vec<bool>,
    u_max: f64,
}

impl Evaluator {
    fn new(geometry: &Geometry, settings: &TmfSettings) -> Result<Evaluator, SettingsError> {
        let n = geometry.n_thrusters();
        let ctx = AllocContext::new(geometry, settings);
        Ok(Evaluator {
            allocator: alloc::build(settings.method, &ctx)?,
            modulator: modulate::build(settings.modulator, settings, n)?,
            plan: SlotPlan::new(n, settings.n_disc() as usize),
            allocation: Allocation::new(n),
            rhs: DVector::zeros(geometry.n_axes()),
            ubar: vec![0.0; n],
            available: vec![true; n],
            u_max: settings.u_max,
        })
    }

    /// Allocates and modulates one wrench from a fresh modulator; returns metrics and time [ms].
    fn evaluate(&mut self, geometry: &Geometry, w: &Wrench) -> (WrenchMetrics, f64, usize) {
        geometry.command_to_allocation(w, &mut self.rhs);
        // Every wrench is an independent case: no warm start from whichever wrench this worker
        // thread happened to see before, so results do not depend on the thread schedule.
        self.allocator.reset();
        let start = Instant::now();
        self.allocator
            .allocate(&self.rhs, &self.available, &mut self.allocation);
        let ms = start.elapsed().as_secs_f64() * 1e3;
        self.modulator.reset();
        self.modulator.plan(&self.allocation.u, &mut self.plan);
        for (i, ubar) in self.ubar.iter_mut().enumerate() {
            *ubar = self.plan.mean_level(i) * self.u_max;
        }
        let m = metrics::evaluate(geometry, w, &self.allocation, &self.ubar);
        (m, ms, self.allocation.status as usize)
    }
}

/// Settings of one cell.
fn cell_settings(base: &TmfSettings, variant: &Variant, f_ctrl: f64, f_pwm: f64) -> TmfSettings {
    let mut s = base.clone();
    s.f_ctrl = f_ctrl;
    s.f_pwm = f_pwm;
    s.method = variant.method;
    if let Some(k) = variant.qp_k {
        s.alloc.qp_k = k;
    }
    s
}

fn percentile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = (p * (sorted.len() - 1) as f64).round() as usize;
    sorted[rank.min(sorted.len() - 1)]
}

/// Standard error [%] of the pooled ratio `R = sum s_i / sum c_i` over samples `(s_i, c_i)`
/// (delta method: `sqrt(sum (s_i - R c_i)^2) / sum c_i`); NaN without components.
fn ratio_standard_error(samples: impl Iterator<Item = (f64, u32)> + Clone) -> f64 {
    let sum: f64 = samples.clone().map(|(s, _)| s).sum();
    let count: f64 = samples.clone().map(|(_, c)| c as f64).sum();
    if count == 0.0 {
        return f64::NAN;
    }
    let ratio = sum / count;
    let residual: f64 = samples.map(|(s, c)| (s - ratio * c as f64).powi(2)).sum();
    100.0 * residual.sqrt() / count
}

fn summarize(label: &str, s: &TmfSettings, rows: &[(WrenchMetrics, f64, usize)]) -> CellResult {
    let stat = |f: fn(&WrenchMetrics) -> f64| Stat::of(rows.iter().map(move |r| f(&r.0)));
    let ratio = |sum: f64, count: u64| {
        if count == 0 {
            f64::NAN
        } else {
            100.0 * sum / count as f64
        }
    };
    let rel_force: f64 = rows.iter().map(|r| r.0.relative_force_error_sum).sum();
    let rel_force_n: u64 = rows.iter().map(|r| r.0.relative_force_count as u64).sum();
    let rel_torque: f64 = rows.iter().map(|r| r.0.relative_torque_error_sum).sum();
    let rel_torque_n: u64 = rows.iter().map(|r| r.0.relative_torque_count as u64).sum();
    let mut times: Vec<f64> = rows.iter().map(|r| r.1).collect();
    times.sort_by(f64::total_cmp);
    let mut status_counts = [0usize; 6];
    for r in rows {
        status_counts[r.2.min(5)] += 1;
    }
    let firing: Vec<f64> = rows
        .iter()
        .filter(|r| r.0.actuated_thrusters > 0)
        .map(|r| r.0.mean_actuated_thrust)
        .collect();
    CellResult {
        label: label.to_string(),
        f_ctrl: s.f_ctrl,
        f_pwm: s.f_pwm,
        samples: rows.len(),
        force_error_assigned: stat(|m| m.force_error_assigned),
        torque_error_assigned: stat(|m| m.torque_error_assigned),
        force_error_modulated: stat(|m| m.force_error_modulated),
        torque_error_modulated: stat(|m| m.torque_error_modulated),
        relative_force_error_pct: ratio(rel_force, rel_force_n),
        relative_torque_error_pct: ratio(rel_torque, rel_torque_n),
        relative_force_error_se_pct: ratio_standard_error(
            rows.iter()
                .map(|r| (r.0.relative_force_error_sum, r.0.relative_force_count)),
        ),
        relative_torque_error_se_pct: ratio_standard_error(
            rows.iter()
                .map(|r| (r.0.relative_torque_error_sum, r.0.relative_torque_count)),
        ),
        corrected_thrust: stat(|m| m.corrected_thrust),
        overactuated_force: stat(|m| m.overactuated_force),
        overactuated_torque: stat(|m| m.overactuated_torque),
        fuel: stat(|m| m.fuel),
        assigned_thrusters: stat(|m| m.assigned_thrusters as f64),
        actuated_thrusters: stat(|m| m.actuated_thrusters as f64),
        mean_actuated_thrust: stat(|m| m.mean_actuated_thrust),
        mean_actuated_thrust_firing_only: Stat::of(firing.iter().copied()),
        solve_ms_median: percentile(&times, 0.5),
        solve_ms_p99: percentile(&times, 0.99),
        status_counts,
    }
}

/// Validates the settings of every cell (ranges, slot-plan size, the method on this layout)
/// before anything is computed.
/// Most wrenches a sweep evaluates (each cell keeps one row of metrics per wrench, and the drawn
/// wrenches are held in memory): beyond it [`run`] refuses the configuration.
pub const MAX_SAMPLES: usize = 10_000_000;

/// Refuses a sample count outside `1..=MAX_SAMPLES`, naming `samples`.
fn check_samples(samples: usize) -> Result<(), SettingsError> {
    if (1..=MAX_SAMPLES).contains(&samples) {
        return Ok(());
    }
    Err(SettingsError::Invalid {
        name: "samples",
        value: samples as f64,
        reason: format!("evaluate between 1 and {MAX_SAMPLES} wrenches"),
    })
}

fn check_cells(geometry: &Geometry, config: &SweepConfig) -> Result<(), SettingsError> {
    check_samples(config.samples)?;
    for variant in &config.variants {
        for &f_ctrl in &config.f_ctrl {
            for &f_pwm in &config.f_pwm {
                let settings = cell_settings(&config.base, variant, f_ctrl, f_pwm);
                settings.validate()?;
                settings.check_plan_size(geometry.n_thrusters())?;
                Evaluator::new(geometry, &settings)?;
            }
        }
    }
    Ok(())
}

/// Runs the sweep over all cells, in parallel over samples. `progress` is called with the
/// number of evaluated samples as they complete (from worker threads). Refuses `samples`
/// outside `1..=MAX_SAMPLES` and any cell whose settings do not validate, naming the setting,
/// and a scenario none of whose drawn wrenches lies inside the envelope
/// ([`SettingsError::EmptyEnvelope`]).
pub fn run(
    geometry: &Geometry,
    config: &SweepConfig,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<SweepResult, SettingsError> {
    check_cells(geometry, config)?;
    let (wrenches, drawn) = sample_wrenches(
        geometry,
        config.scenario,
        config.samples,
        config.seed,
        config.base.u_max,
    );
    if wrenches.is_empty() {
        return Err(SettingsError::EmptyEnvelope {
            layout: geometry.name.clone(),
            scenario: config.scenario.number(),
            drawn,
            u_max: config.base.u_max,
        });
    }
    let mut cells = Vec::new();
    for variant in &config.variants {
        for &f_ctrl in &config.f_ctrl {
            for &f_pwm in &config.f_pwm {
                let settings = cell_settings(&config.base, variant, f_ctrl, f_pwm);
                let rows: Vec<_> = wrenches
                    .par_iter()
                    .map_init(
                        || Evaluator::new(geometry, &settings).expect("validated above"),
                        |ev, w| {
                            let r = ev.evaluate(geometry, w);
                            progress(1);
                            r
                        },
                    )
                    .collect();
                cells.push(summarize(&variant.label, &settings, &rows));
            }
        }
    }
    Ok(SweepResult {
        layout: geometry.name.clone(),
        config: config.clone(),
        drawn,
        cells,
    })
}

/// One table of the markdown report: a title and how to read a cell.
struct TableSpec {
    title: &'static str,
    value: fn(&CellResult) -> f64,
    decimals: usize,
}

const TABLES: [TableSpec; 16] = [
    TableSpec {
        title: "Sum of absolute force errors after assignment [N] (Table 2.1)",
        value: |c| c.force_error_assigned.mean,
        decimals: 3,
    },
    TableSpec {
        title: "Sum of absolute force errors after modulation [N] (Table 2.2)",
        value: |c| c.force_error_modulated.mean,
        decimals: 3,
    },
    TableSpec {
        title: "Sum of absolute torque errors after assignment [N m] (Table B.1)",
        value: |c| c.torque_error_assigned.mean,
        decimals: 3,
    },
    TableSpec {
        title: "Sum of absolute torque errors after modulation [N m] (Table B.2)",
        value: |c| c.torque_error_modulated.mean,
        decimals: 3,
    },
    TableSpec {
        title: "Relative force errors after modulation [%] (Table 2.3)",
        value: |c| c.relative_force_error_pct,
        decimals: 2,
    },
    TableSpec {
        title: "Relative torque errors after modulation [%] (Table 2.4)",
        value: |c| c.relative_torque_error_pct,
        decimals: 2,
    },
    TableSpec {
        title:
            "Standard deviation of sum of absolute force errors after modulation [N] (Table 2.5)",
        value: |c| c.force_error_modulated.std,
        decimals: 3,
    },
    TableSpec {
        title: "Amount of corrected thrust after the assignment [N] (Table 2.6)",
        value: |c| c.corrected_thrust.mean,
        decimals: 3,
    },
    TableSpec {
        title: "Average sum of overactuated forces after modulation [N] (Table 2.7)",
        value: |c| c.overactuated_force.mean,
        decimals: 3,
    },
    TableSpec {
        title: "Average sum of overactuated torques after modulation [N m] (Table 2.8)",
        value: |c| c.overactuated_torque.mean,
        decimals: 3,
    },
    TableSpec {
        title: "Average fuel consumption [N] (Table 2.9)",
        value: |c| c.fuel.mean,
        decimals: 2,
    },
    TableSpec {
        title: "Average number of assigned thrusters (Table 2.10)",
        value: |c| c.assigned_thrusters.mean,
        decimals: 2,
    },
    TableSpec {
        title: "Average number of actuated thrusters (Table 2.11)",
        value: |c| c.actuated_thrusters.mean,
        decimals: 2,
    },
    TableSpec {
        title: "Average assigned thrust of actuated thrusters [N] (Tables B.15, B.29, B.43; 0 when nothing fires)",
        value: |c| c.mean_actuated_thrust.mean,
        decimals: 2,
    },
    TableSpec {
        title: "Computation time, median [ms] (Table 2.12)",
        value: |c| c.solve_ms_median,
        decimals: 4,
    },
    TableSpec {
        title: "Computation time, 99th percentile [ms]",
        value: |c| c.solve_ms_p99,
        decimals: 4,
    },
];

fn frequency_label(f: f64) -> String {
    if f >= 1000.0 {
        format!("{:.1}k", f / 1000.0)
    } else if f >= 100.0 {
        format!("{f:.0}")
    } else {
        format!("{f:.2}")
    }
}

/// The result as markdown tables in the thesis' layout (rows = methods, columns = f_ctrl x f_pwm).
pub fn markdown(result: &SweepResult) -> String {
    let c = &result.config;
    let mut out = format!(
        "Layout `{}`, scenario {}, {} wrenches inside the envelope ({} drawn), seed {}, modulator {}.\n\n",
        result.layout,
        c.scenario.number(),
        c.samples.min(result.cells.first().map_or(0, |x| x.samples)),
        result.drawn,
        c.seed,
        c.base.modulator
    );
    let mut columns = Vec::new();
    for &fc in &c.f_ctrl {
        for &fp in &c.f_pwm {
            columns.push((fc, fp));
        }
    }
    let header_ctrl: Vec<String> = columns.iter().map(|(fc, _)| frequency_label(*fc)).collect();
    let header_pwm: Vec<String> = columns.iter().map(|(_, fp)| frequency_label(*fp)).collect();
    for TableSpec {
        title,
        value,
        decimals,
    } in &TABLES
    {
        out.push_str(&format!(
            "### {title}\n\n| f_ctrl [Hz] | {} |\n",
            header_ctrl.join(" | ")
        ));
        out.push_str(&format!(
            "| **f_pwm [Hz]** | {} |\n",
            header_pwm.join(" | ")
        ));
        out.push_str(&format!("|---|{}\n", "---:|".repeat(columns.len())));
        for variant in &c.variants {
            let cells: Vec<String> = columns
                .iter()
                .map(|(fc, fp)| {
                    result
                        .cells
                        .iter()
                        .find(|x| x.label == variant.label && x.f_ctrl == *fc && x.f_pwm == *fp)
                        .map_or("-".to_string(), |x| fixed(value(x), *decimals))
                })
                .collect();
            out.push_str(&format!("| {} | {} |\n", variant.label, cells.join(" | ")));
        }
        out.push('\n');
    }
    out
}
