//! The active-set QP kernel (`tmf::solver::qp`) against Clarabel on the sign-preserving QP of
//! eqs. 2.41-2.42: same objective within 1e-7 (absolute, or relative to the objective when it
//! exceeds 1), rows of eq. 2.42 and the thrust bounds held to 1e-12, on thousands of wrenches
//! inside and outside the envelope, several layouts (rotated and offset geometry frames, m < 6
//! controlled axes, line2), failed-thruster masks and wrench weights; warm starts give the
//! objective of cold starts.
//!
//! The oracle is Clarabel called directly here (its own assembly of the problem), not the
//! crate's fallback wrapper.

mod qp_oracle;

use nalgebra::DMatrix;
use qp_oracle::clarabel_objective;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use tmf::config::{FrameSpec, Layout};
use tmf::solver::qp::{ActiveSetQp, QpData, QpStatus};
use tmf::Geometry;

const U_MAX: f64 = 10.0;

/// Bounds of eq. 2.42.
fn sign_rows(t: &[f64]) -> (Vec<f64>, Vec<f64>) {
    (
        t.iter().map(|&v| v.min(0.0)).collect(),
        t.iter().map(|&v| v.max(0.0)).collect(),
    )
}

/// The absolute-or-relative comparison used throughout: |a - b| <= 1e-7 max(1, |b|).
fn same_objective(ours: f64, reference: f64) -> bool {
    (ours - reference).abs() <= 1e-7 * reference.abs().max(1.0)
}

fn rotated(name: &str, angle_deg: f64, axes: Option<&[&str]>) -> Geometry {
    let mut layout = Layout::builtin(name).unwrap();
    let (s, c) = angle_deg.to_radians().sin_cos();
    // Rotation about (0, 0.6, 0.8) by `angle_deg`.
    let k = [0.0, 0.6, 0.8];
    let skew = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let id = if i == j { 1.0 } else { 0.0 };
            r[i][j] = c * id + s * skew[i][j] + (1.0 - c) * k[i] * k[j];
        }
    }
    layout.frame = Some(FrameSpec {
        rotation: r,
        body_origin: [0.11, -0.06, 0.04],
    });
    layout.center_of_mass = Some([0.02, 0.03, -0.05]);
    layout.axes = axes.map(|a| a.iter().map(|s| s.to_string()).collect());
    Geometry::from_layout(&layout).unwrap()
}

struct Case {
    label: String,
    b: DMatrix<f64>,
    weights: Vec<f64>,
    k: f64,
}

fn cases() -> Vec<Case> {
    let plain = |name: &str| Geometry::load(name).unwrap().b;
    let mut out = vec![];
    let mut push = |label: &str, b: DMatrix<f64>, weights: Vec<f64>, k: f64| {
        out.push(Case {
            label: label.into(),
            b,
            weights,
            k,
        })
    };
    push("ref24", plain("ref24"), vec![1.0; 6], 0.01);
    push("ref24 QP2", plain("ref24"), vec![1.0; 6], 0.001);
    push(
        "ref24 weighted",
        plain("ref24"),
        vec![2.0, 0.5, 1.0, 3.0, 1.0, 0.25],
        0.01,
    );
    push("cube8", plain("cube8"), vec![1.0; 6], 0.01);
    push("pyth12", plain("pyth12"), vec![1.0; 6], 0.01);
    push("cube16b", plain("cube16b"), vec![1.0; 6], 0.01);
    push("line2", plain("line2"), vec![1.0], 0.01);
    push(
        "ref24 rotated",
        rotated("ref24", 20.0, None).b,
        vec![1.0; 6],
        0.01,
    );
    push(
        "cube24 rotated Fx Fy Tz",
        rotated("cube24", 35.0, Some(&["Fx", "Fy", "Tz"])).b,
        vec![1.0, 2.0, 0.5],
        0.01,
    );
    push(
        "ref24 rotated torques",
        rotated("ref24", -15.0, Some(&["Tx", "Ty", "Tz"])).b,
        vec![1.0; 3],
        0.001,
    );
    out
}

/// Wrench components: inside (+-1, +-40), outside (+-200) and some exact zeros.
fn wrench(rng: &mut ChaCha8Rng, m: usize, scale: f64) -> Vec<f64> {
    (0..m)
        .map(|_| {
            if rng.gen_bool(0.1) {
                0.0
            } else {
                rng.gen_range(-scale..scale)
            }
        })
        .collect()
}

fn mask(rng: &mut ChaCha8Rng, n: usize, failures: usize) -> Vec<f64> {
    let mut upper = vec![U_MAX; n];
    for _ in 0..failures {
        upper[rng.gen_range(0..n)] = 0.0;
    }
    upper
}

#[test]
fn the_kernel_matches_clarabel_on_thousands_of_qps() {
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let mut solved = 0;
    let mut failed = 0;
    let mut worst = 0.0f64;
    for case in cases() {
        let (m, n) = case.b.shape();
        let mut qp = ActiveSetQp::new(&case.b, &case.weights, &vec![case.k; n]);
        let count = if n <= 2 { 100 } else { 330 };
        for sample in 0..count {
            let scale = [1.0, 40.0, 200.0][sample % 3];
            let t = wrench(&mut rng, m, scale);
            let failures = if n > 4 { sample % 4 } else { 0 };
            let upper = mask(&mut rng, n, failures);
            let (row_lo, row_hi) = sign_rows(&t);
            let data = QpData {
                target: &t,
                row_lo: &row_lo,
                row_hi: &row_hi,
                upper: &upper,
            };
            if sample % 2 == 0 {
                qp.reset();
            }
            let mut u = vec![0.0; n];
            let outcome = qp.solve(&data, &mut u);
            if outcome.status != QpStatus::Optimal {
                failed += 1;
                eprintln!("{}: kernel failed on {t:?} {upper:?}", case.label);
                continue;
            }
            // Exact feasibility: bounds exactly, rows to rounding.
            for (j, &uj) in u.iter().enumerate() {
                assert!(uj >= 0.0 && uj <= upper[j], "{}: u{j} = {uj}", case.label);
            }
            let applied = &case.b * nalgebra::DVector::from_column_slice(&u);
            for i in 0..m {
                let slack = 1e-12 * (1.0 + t[i].abs());
                assert!(
                    applied[i] >= row_lo[i] - slack && applied[i] <= row_hi[i] + slack,
                    "{}: row {i}: {} outside [{}, {}]",
                    case.label,
                    applied[i],
                    row_lo[i],
                    row_hi[i]
                );
            }
            let reference = clarabel_objective(&case.b, &case.weights, case.k, &t, &upper);
            worst = worst.max((outcome.objective - reference).abs() / reference.abs().max(1.0));
            assert!(
                same_objective(outcome.objective, reference),
                "{}: t = {t:?}, kernel {} vs clarabel {reference}",
                case.label,
                outcome.objective
            );
            solved += 1;
        }
    }
    eprintln!("{solved} QPs, {failed} kernel failures, worst objective difference {worst:e}");
    assert!(solved >= 3000, "{solved}");
    assert_eq!(failed, 0);
}

#[test]
fn warm_starts_give_the_objective_of_cold_starts() {
    let mut rng = ChaCha8Rng::seed_from_u64(9);
    for case in cases() {
        let (m, n) = case.b.shape();
        let cost = vec![case.k; n];
        let mut warm = ActiveSetQp::new(&case.b, &case.weights, &cost);
        let mut cold = ActiveSetQp::new(&case.b, &case.weights, &cost);
        // A slowly varying closed-loop-like sequence crossing the envelope boundary.
        let mut t = wrench(&mut rng, m, 20.0);
        let mut warm_starts = 0;
        for _ in 0..300 {
            for v in t.iter_mut() {
                *v = (*v + rng.gen_range(-2.0..2.0)).clamp(-60.0, 60.0);
            }
            let upper = vec![U_MAX; n];
            let (row_lo, row_hi) = sign_rows(&t);
            let data = QpData {
                target: &t,
                row_lo: &row_lo,
                row_hi: &row_hi,
                upper: &upper,
            };
            let (mut uw, mut uc) = (vec![0.0; n], vec![0.0; n]);
            let w = warm.solve(&data, &mut uw);
            cold.reset();
            let c = cold.solve(&data, &mut uc);
            assert_eq!(w.status, QpStatus::Optimal);
            assert_eq!(c.status, QpStatus::Optimal);
            assert!(!c.warm);
            warm_starts += usize::from(w.warm);
            assert!(
                (w.objective - c.objective).abs() <= 1e-9 * c.objective.abs().max(1.0),
                "{}: warm {} cold {}",
                case.label,
                w.objective,
                c.objective
            );
        }
        assert!(
            warm_starts > 100,
            "{}: {warm_starts} warm starts",
            case.label
        );
    }
}

#[test]
fn a_moved_matrix_is_used_by_the_next_solve() {
    let mut rng = ChaCha8Rng::seed_from_u64(10);
    let first = rotated("ref24", 20.0, None).b;
    let mut moved_layout = rotated("ref24", 20.0, None);
    moved_layout.set_center_of_mass([0.05, -0.04, 0.1]);
    let second = moved_layout.b.clone();
    let w = vec![1.0; 6];
    let mut qp = ActiveSetQp::new(&first, &w, &[0.01; 24]);
    for sample in 0..100 {
        let b = if sample % 2 == 0 { &second } else { &first };
        qp.set_matrix(b);
        let t = wrench(&mut rng, 6, 40.0);
        let (row_lo, row_hi) = sign_rows(&t);
        let upper = vec![U_MAX; 24];
        let data = QpData {
            target: &t,
            row_lo: &row_lo,
            row_hi: &row_hi,
            upper: &upper,
        };
        let mut u = vec![0.0; 24];
        let outcome = qp.solve(&data, &mut u);
        assert_eq!(outcome.status, QpStatus::Optimal);
        let reference = clarabel_objective(b, &w, 0.01, &t, &upper);
        assert!(same_objective(outcome.objective, reference));
    }
}

#[test]
fn dead_zone_re_solves_warm_start_without_fallback_and_stay_optimal() {
    // Small wrenches (uniform +-1, scenario 2) put most QP thrusts in the dead zone, so the
    // allocator re-solves several times per wrench from the previous working set with fewer
    // thrusters: every re-solve must succeed in the kernel, and the final assignment must be the
    // QP optimum over the thrusters it uses (Clarabel on that support).
    use nalgebra::DVector;
    use tmf::alloc::qp::SignPreservingQp;
    use tmf::alloc::AllocContext;
    use tmf::TmfSettings;
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for (label, geometry) in [
        ("ref24", Geometry::load("ref24").unwrap()),
        ("ref24 rotated", rotated("ref24", 20.0, None)),
    ] {
        let ctx = AllocContext::new(&geometry, &TmfSettings::default());
        let n = ctx.n();
        let mut qp = SignPreservingQp::new(&ctx, 0.01);
        for _ in 0..300 {
            let t = DVector::from_vec(wrench(&mut rng, 6, 1.5));
            let (mut first, mut u) = (vec![0.0; n], vec![0.0; n]);
            let corrected = qp
                .solve_clear_of_dead_zone(&t, &vec![true; n], ctx.u_dead, &mut first, &mut u)
                .unwrap();
            assert!(corrected >= 0.0);
            assert!(
                u.iter().all(|&v| v == 0.0 || v >= ctx.u_dead),
                "{label}: {u:?}"
            );
            let support: Vec<f64> = u
                .iter()
                .map(|&v| if v > 0.0 { U_MAX } else { 0.0 })
                .collect();
            let reference = clarabel_objective(&ctx.b, &[1.0; 6], 0.01, t.as_slice(), &support);
            let ours = qp.objective_of(&t, &u);
            assert!(
                same_objective(ours, reference),
                "{label}: {ours} vs {reference}"
            );
        }
        assert_eq!(qp.fallback_solves(), 0, "{label}");
    }
}
