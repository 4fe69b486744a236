//! Configuration quality measures of thesis chapter 3: what a thruster layout allows before any
//! allocation or modulation is chosen. Thrusters are bounded linear actuators `0 <= u_i <= u_max`.
//!
//! | measure | equation | module |
//! |---|---|---|
//! | form-closure index I_c, positive-span test | LP 3.6, eqs. 3.3-3.5 | `closure` |
//! | manipulability I_m, I_m,f, I_m,tau | eqs. 3.8, 3.9 | `manipulability` |
//! | wrench bounds I_b,Tmax, I_b,Tmin | eq. 3.10 | `capability` |
//! | control capability I_d,min/max/avg/std, I_T,min/max, volume I_v | eqs. 3.11-3.14 | `capability` |
//! | fuel indices I_f1, I_f2, I_f3 (min/max/avg/std) | LP1 eq. 2.12, eq. 3.16 | `fuel` |
//! | redundancy level I_r | section 3.3.5 | `closure` |
//! | exact envelope inradius / circumradius / volume (references) | zonotope formulas | `zonotope` |
//!
//! All LPs go through [`crate::solver::LpSolver`] (simplex by default, clarabel as reference and
//! fallback). Sampling is seeded (ChaCha8) and reproducible; the solves run in parallel on the
//! rayon pool; progress goes to an indicatif bar.

mod capability;
mod closure;
mod fuel;
mod lp;
mod manipulability;
pub mod plot;
pub mod report;
pub(crate) mod sampling;
mod stats;
pub mod thesis;
mod zonotope;

pub use capability::{unit_ball_volume, Capability, WrenchBounds};
pub use closure::{Closure, Redundancy, CLOSURE_TOLERANCE, REDUNDANCY_COMBINATION_LIMIT};
pub use fuel::{FuelIndex, FuelSurface};
pub use lp::LpBackend;
pub use manipulability::Manipulability;
pub use sampling::{unit_directions, SampleSet};
pub use stats::Summary;
pub use zonotope::{exact_envelope, ExactEnvelope};

use crate::config::{ConfigError, WRENCH_AXES};
use crate::geometry::Geometry;
use crate::settings::{Range, FORCE_RANGE, POSITIVE_WEIGHT_RANGE};
use indicatif::ProgressBar;
use nalgebra::DMatrix;
use serde::Serialize;
use thiserror::Error;

/// Errors of an analysis run; each names the offending option or input.
#[derive(Debug, Error)]
pub enum AnalysisError {
    #[error(transparent)]
    Layout(#[from] ConfigError),
    #[error("{name} = {} is invalid: {reason}", crate::settings::Shown(*value))]
    InvalidOption {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
    #[error("cannot write '{path}': {message}")]
    Write { path: String, message: String },
}

/// Settings of an analysis. Defaults: u_max = 10 N (the thesis' nominal thrust), 10 000 samples
/// per sampled index, seed 1, fuel radius u_max, unit weights, simplex backend.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AnalysisOptions {
    /// Thrust bound of every thruster \[N\].
    pub u_max: f64,
    /// Sampled directions N per sampled index (eqs. 3.11, 3.16).
    pub samples: usize,
    /// Seed of the ChaCha8 streams.
    pub seed: u64,
    /// Radius of the fuel spheres (default u_max, as in section 3.6).
    pub fuel_radius: Option<f64>,
    /// Weight of the force components in the distance measure (section 3.3.3).
    pub force_weight: f64,
    /// Weight of the torque components in the distance measure (section 3.3.3).
    pub torque_weight: f64,
    /// LP solver.
    pub backend: LpBackend,
    /// Compute the redundancy level (enumerates failure combinations).
    pub redundancy: bool,
    /// Compute the exact envelope references (enumerates thruster subsets and box vertices).
    pub exact: bool,
}

impl Default for AnalysisOptions {
    fn default() -> Self {
        AnalysisOptions {
            u_max: 10.0,
            samples: 10_000,
            seed: 1,
            fuel_radius: None,
            force_weight: 1.0,
            torque_weight: 1.0,
            backend: LpBackend::Simplex,
            redundancy: true,
            exact: true,
        }
    }
}

/// Most sampled directions an analysis accepts.
pub const MAX_SAMPLES: usize = 10_000_000;

/// `Ok` when `value` lies in the documented range of the TMF settings of the same kind
/// ([`crate::settings`]: thrusts and weights within `[1e-9, 1e9]`).
fn in_range(name: &'static str, value: f64, range: Range) -> Result<(), AnalysisError> {
    if range.contains(value) {
        Ok(())
    } else {
        Err(AnalysisError::InvalidOption {
            name,
            value,
            reason: "must be a finite number in [1e-9, 1e9]",
        })
    }
}

impl AnalysisOptions {
    /// Checks every option; the error names the offending one.
    pub fn validate(&self) -> Result<(), AnalysisError> {
        in_range("u_max", self.u_max, FORCE_RANGE)?;
        in_range("force_weight", self.force_weight, POSITIVE_WEIGHT_RANGE)?;
        in_range("torque_weight", self.torque_weight, POSITIVE_WEIGHT_RANGE)?;
        if let Some(radius) = self.fuel_radius {
            in_range("fuel_radius", radius, FORCE_RANGE)?;
        }
        if self.samples < 2 {
            return Err(AnalysisError::InvalidOption {
                name: "samples",
                value: self.samples as f64,
                reason: "needs at least 2 samples (eq. 3.13 divides by N-1)",
            });
        }
        if self.samples > MAX_SAMPLES {
            return Err(AnalysisError::InvalidOption {
                name: "samples",
                value: self.samples as f64,
                reason: "at most 10,000,000 sampled directions (one LP and one stored result each)",
            });
        }
        Ok(())
    }

    /// The fuel radius in effect.
    pub fn radius(&self) -> f64 {
        self.fuel_radius.unwrap_or(self.u_max)
    }

    /// Weight of each controlled axis.
    pub fn axis_weights(&self, axes: &[usize]) -> Vec<f64> {
        axes.iter()
            .map(|&a| {
                if a < 3 {
                    self.force_weight
                } else {
                    self.torque_weight
                }
            })
            .collect()
    }
}

/// Every measure of one layout.
#[derive(Debug, Clone, PartialEq)]
pub struct LayoutReport {
    pub layout: String,
    pub n_thrusters: usize,
    /// Controlled axes (indices into Fx..Tz).
    pub axes: Vec<usize>,
    pub options: AnalysisOptions,
    pub closure: Closure,
    pub manipulability: Manipulability,
    pub bounds: WrenchBounds,
    pub capability: Capability,
    pub fuel_sphere: Option<FuelIndex>,
    pub fuel_forces: Option<FuelIndex>,
    pub fuel_torques: Option<FuelIndex>,
    /// None when the intact layout has no form-closure, when a failure count has more than
    /// [`REDUNDANCY_COMBINATION_LIMIT`] combinations, or when redundancy was not
    /// requested.
    pub redundancy: Option<Redundancy>,
    /// Exact envelope references in the weighted norm (empty when not requested).
    pub exact: ExactEnvelope,
    /// Exact minimum of I_f1 (`r / max |W b_i|`).
    pub exact_fuel_sphere_min: Option<f64>,
    /// Whether the thesis' row of Tables 3.3-3.5 applies (same matrix as the built-in layout
    /// of this name, thesis settings).
    pub thesis: thesis::ThesisComparison,
}

impl LayoutReport {
    /// Names of the controlled axes.
    pub fn axis_names(&self) -> Vec<&'static str> {
        self.axes.iter().map(|&a| WRENCH_AXES[a]).collect()
    }
}

/// `W B`: the rows of `b` scaled by their weights.
fn weighted(b: &DMatrix<f64>, weights: &[f64]) -> DMatrix<f64> {
    DMatrix::from_fn(b.nrows(), b.ncols(), |r, c| weights[r] * b[(r, c)])
}

/// Runs every measure of chapter 3 on `geometry`, reporting progress on `progress` (pass
/// `ProgressBar::hidden()` for none). Uses the current rayon pool.
pub fn analyze(
    geometry: &Geometry,
    options: &AnalysisOptions,
    progress: &ProgressBar,
) -> Result<LayoutReport, AnalysisError> {
    options.validate()?;
    let b = &geometry.b;
    let axes = geometry.axes.clone();
    let weights = options.axis_weights(&axes);
    let weighted_b = weighted(b, &weights);
    let backend = options.backend;
    progress.set_length((4 * options.samples) as u64);
    progress.set_message(format!("{}: closure", geometry.name));
    let closure = closure::closure(b, backend);
    let manipulability = manipulability::manipulability(b, &axes);
    // Eq. 3.10 in the frame of every other measure: body axes, torques about the centre of
    // mass (all six rows, controlled or not).
    let bounds = capability::wrench_bounds(&geometry.b_body, options.u_max, backend);
    progress.set_message(format!("{}: capability (LP 3.12)", geometry.name));
    let capability = capability::capability(
        &weighted_b,
        &weights,
        options.u_max,
        options.samples,
        options.seed,
        backend,
        progress,
    );
    let setup = fuel::FuelSetup {
        b,
        axes: &axes,
        weights: &weights,
        u_max: options.u_max,
        radius: options.radius(),
        samples: options.samples,
        seed: options.seed,
        backend,
    };
    progress.set_message(format!("{}: fuel (eq. 3.16)", geometry.name));
    let fuel_sphere = fuel::fuel_index(&setup, FuelSurface::Sphere, progress);
    let fuel_forces = fuel::fuel_index(&setup, FuelSurface::CleanForces, progress);
    let fuel_torques = fuel::fuel_index(&setup, FuelSurface::CleanTorques, progress);
    let redundancy = if options.redundancy {
        progress.set_message(format!("{}: redundancy", geometry.name));
        closure::redundancy(
            b,
            backend,
            &|count| progress.inc_length(count as u64),
            &|| progress.inc(1),
        )
    } else {
        None
    };
    let exact = if options.exact {
        progress.set_message(format!("{}: exact envelope", geometry.name));
        zonotope::exact_envelope(&weighted_b, options.u_max)
    } else {
        ExactEnvelope::default()
    };
    Ok(LayoutReport {
        thesis: thesis::comparison(geometry, options),
        layout: geometry.name.clone(),
        n_thrusters: geometry.n_thrusters(),
        axes,
        options: options.clone(),
        exact_fuel_sphere_min: fuel::sphere_fuel_min_exact(
            &weighted_b,
            options.u_max,
            options.radius(),
        ),
        closure,
        manipulability,
        bounds,
        capability,
        fuel_sphere,
        fuel_forces,
        fuel_torques,
        redundancy,
        exact,
    })
}
