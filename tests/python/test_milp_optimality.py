"""Optimality of the MILP allocation methods (thesis section 2.3.3) against HiGHS.

For scenario-1 wrenches of the reference layout ref24 (section 2.5.3: components uniform in
+-40 N / N m, kept when an LP proves them inside the controllability envelope) at f_ctrl = 3.33 Hz
and 13.33 Hz, `tmf allocate` runs MILP1 (`milp`), MILP2 (`milp_band`) and MILP3 (`milp_tol`). The
objective f^T x of eq. 2.16, evaluated from the returned raw thrusts (flags derived from u), must
equal the optimum HiGHS finds for the thesis' own formulation (x = [u, z, y, w], rows A1..A8 of
eqs. 2.20-2.33) within 1e-6 relative, and the thrusts must satisfy the semi-continuous
constraints.
"""

from __future__ import annotations

import csv
import multiprocessing
import subprocess
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

from milp_reference import (
    FLAG_TOLERANCE,
    ROOT,
    MilpSettings,
    flags_of,
    highs_optimum,
    inside_envelope,
    objective_of,
    ref24_matrix,
    scenario1_wrenches,
    wrench_tolerances,
)

WRENCHES_PER_CASE = 200
SEED = 2020
RELATIVE_TOLERANCE = 1e-6
#: CLI arguments as strings (exactly what the reference computes with): f_ctrl = 1/(0.015 * 20)
#: and 1/(0.015 * 5), f_pwm = 1/(0.015 * 0.2).
FREQUENCIES = {
    "3.33Hz": ("3.3333333333", "333.333333333"),
    "13.33Hz": ("13.3333333333", "333.333333333"),
}
METHODS = ["milp", "milp_band", "milp_tol"]


@pytest.fixture(scope="session")
def tmf_binary(tmf_built):
    """target/debug/tmf after the session's `cargo build` (conftest.py)."""
    return ROOT / "target" / "debug" / "tmf"


@pytest.fixture(scope="module")
def ref24():
    return ref24_matrix()


@pytest.fixture(scope="module")
def wrenches(ref24):
    return scenario1_wrenches(ref24, WRENCHES_PER_CASE, SEED)


def start_cli(binary, tmp_path, method, f_ctrl, f_pwm, wrenches):
    """Starts `tmf allocate` on the wrenches; returns the process and the output path."""
    w_csv, out_csv = tmp_path / "W.csv", tmp_path / "OUT.csv"
    np.savetxt(w_csv, wrenches, delimiter=",", header="Fx,Fy,Fz,Tx,Ty,Tz", comments="", fmt="%.17g")
    command = [
        str(binary), "allocate", "--layout", "ref24", "--method", method,
        "--f-ctrl", f_ctrl, "--f-pwm", f_pwm, "--u-max", "10", "--t-mib", "0.015",
        "--modulator", "pwm", "--input", str(w_csv), "--output", str(out_csv),
    ]
    return subprocess.Popen(command, cwd=ROOT, stderr=subprocess.PIPE, text=True), out_csv


def cli_results(process, out_csv, n=24):
    """Rust results of a finished run: list of (status, u, raw) per wrench."""
    _, stderr = process.communicate()
    assert process.returncode == 0, stderr
    with open(out_csv, newline="") as handle:
        rows = list(csv.DictReader(handle))
    return [
        (
            row["status"],
            np.array([float(row[f"u{i}"]) for i in range(1, n + 1)]),
            np.array([float(row[f"raw{i}"]) for i in range(1, n + 1)]),
        )
        for row in rows
    ]


def _highs_case(args):
    method, b, t, settings = args
    return highs_optimum(method, b, t, settings)


def highs_optima(method, b, wrenches, settings):
    jobs = [(method, b, t, settings) for t in wrenches]
    # Spawned, not forked: a worker forked after HiGHS ran in the parent (another test module
    # of the same session) spins forever.
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=2, mp_context=context) as pool:
        return list(pool.map(_highs_case, jobs, chunksize=10))


def check_wrench_rows(method, b, t, raw, settings):
    """eq. 2.20 (equality) or eq. 2.19 with the MILP3 tolerances toward smaller magnitude."""
    produced = b @ raw
    p_upper, p_lower = wrench_tolerances(method, t, settings)
    slack = 1e-6
    assert np.all(produced <= t + p_upper + slack) and np.all(produced >= t - p_lower - slack), (
        f"{method}: B u = {produced} not within [{t - p_lower}, {t + p_upper}]"
    )


def check_dead_zone_handling(method, status, u, raw, settings):
    """Final thrusts in {0} u [u_dead, u_max]; only dead-zone or MILP2 band thrust is zeroed."""
    tol = FLAG_TOLERANCE
    semi = (u == 0.0) | ((u >= settings.u_dead - tol) & (u <= settings.u_max + tol))
    assert semi.all(), f"{method}: final u {u[~semi]} violates {{0}} u [u_dead, u_max]"
    changed = np.abs(u - raw) > 1e-9
    band = settings.u_disc if method == "milp_band" else 0.0
    cut_ok = (u == 0.0) & ((raw < settings.u_dead - tol) | (raw <= band + tol))
    assert np.all(cut_ok[changed]), f"{method}: raw {raw[changed]} changed to {u[changed]}"
    expected = "dead_zone_corrected" if changed.any() else "ok"
    assert status == expected, f"{method}: status {status}, expected {expected}"


@pytest.mark.parametrize("frequency", list(FREQUENCIES))
@pytest.mark.parametrize("method", METHODS)
def test_milp_objective_equals_highs(tmf_binary, tmp_path, ref24, wrenches, method, frequency):
    f_ctrl, f_pwm = FREQUENCIES[frequency]
    settings = MilpSettings(f_ctrl=float(f_ctrl), f_pwm=float(f_pwm))
    process, out_csv = start_cli(tmf_binary, tmp_path, method, f_ctrl, f_pwm, wrenches)
    optima = highs_optima(method, ref24, wrenches, settings)  # while the CLI runs
    results = cli_results(process, out_csv)
    assert len(results) == len(wrenches)
    compared = 0
    for t, (status, u, raw), optimum in zip(wrenches, results, optima):
        if optimum is None:
            # HiGHS proves the semi-continuous set cannot realise T: the QP fallback is expected.
            assert status == "outside_envelope", f"{method} T = {t}: HiGHS infeasible, {status}"
            continue
        assert status in ("ok", "dead_zone_corrected"), f"{method} T = {t}: {status}"
        assert flags_of(method, raw, settings) is not None, (
            f"{method} T = {t}: raw {raw} leaves the feasible set of eqs. 2.25-2.31"
        )
        ours = objective_of(method, raw, settings)
        assert abs(ours - optimum) <= RELATIVE_TOLERANCE * max(1.0, abs(optimum)), (
            f"{method} {frequency} T = {t}: f^T x = {ours:.9f}, HiGHS optimum {optimum:.9f}"
        )
        check_wrench_rows(method, ref24, t, raw, settings)
        check_dead_zone_handling(method, status, u, raw, settings)
        compared += 1
    assert compared >= 0.95 * len(wrenches), f"only {compared} wrenches had a MILP optimum"


def test_reference_formulation_reproduces_a_hand_case():
    """The reference itself: line2 (B = [1 -1]), T = 0.45 N at 3.33 Hz. MILP1: u1 = 0.45 would be
    a dead-zone thrust, weighted n u_dead + n (k1 u_max + k2) = 21.02 (0.45 + k2 + 21.02 = 21.48),
    so counter-thrust (0.95, 0.5) at 1.45 + 2 k2 = 1.47 is the optimum (with the thesis' bare
    n u_dead = 1 the two tied at 1.46 against 1.47, issue 9.2); MILP2 may put 0.05 N in the band:
    (0.5, 0.05) costs 0.55 + k2 = 0.56."""
    b = np.array([[1.0, -1.0]])
    settings = MilpSettings(f_ctrl=10.0 / 3.0, f_pwm=1000.0 / 3.0)
    t = np.array([0.45])
    assert settings.dead_zone_weight(2) == pytest.approx(21.02)
    assert highs_optimum("milp", b, t, settings) == pytest.approx(1.47, abs=1e-6)
    assert objective_of("milp", np.array([0.45, 0.0]), settings) == pytest.approx(21.48)
    assert highs_optimum("milp_band", b, t, settings) == pytest.approx(0.56, abs=1e-6)
    assert objective_of("milp_band", np.array([0.5, 0.05]), settings) == pytest.approx(0.56)
    assert objective_of("milp", np.array([0.4995, 0.0]), settings) is None  # in the c_num gap


def uniform1_wrenches(b, count, seed, u_max=10.0):
    """Scenario 2 (section 2.5.3): components uniform in [-1, 1] inside the envelope."""
    rng = np.random.default_rng(seed)
    kept = []
    while len(kept) < count:
        t = rng.uniform(-1.0, 1.0, size=6)
        if inside_envelope(b, t, u_max):
            kept.append(t)
    return np.array(kept)


def _check_small_wrenches(tmf_binary, tmp_path, ref24, method, count, seed):
    f_ctrl, f_pwm = FREQUENCIES["3.33Hz"]
    settings = MilpSettings(f_ctrl=float(f_ctrl), f_pwm=float(f_pwm))
    wrenches = uniform1_wrenches(ref24, count, seed)
    process, out_csv = start_cli(tmf_binary, tmp_path, method, f_ctrl, f_pwm, wrenches)
    optima = highs_optima(method, ref24, wrenches, settings)
    results = cli_results(process, out_csv)
    for t, (status, u, raw), optimum in zip(wrenches, results, optima):
        assert optimum is not None, f"{method} T = {t}: HiGHS found no optimum"
        assert status in ("ok", "dead_zone_corrected"), f"{method} T = {t}: {status}"
        ours = objective_of(method, raw, settings)
        assert ours is not None, f"{method} T = {t}: raw {raw} is not semi-continuous"
        assert abs(ours - optimum) <= RELATIVE_TOLERANCE * max(1.0, abs(optimum)), (
            f"{method} T = {t}: f^T x = {ours:.9f}, HiGHS optimum {optimum:.9f}"
        )
        check_wrench_rows(method, ref24, t, raw, settings)
        check_dead_zone_handling(method, status, u, raw, settings)


@pytest.mark.parametrize("method", METHODS)
def test_small_wrench_milp_objective_equals_highs(tmf_binary, tmp_path, ref24, method):
    """Uniform +-1 wrenches (the hard small-wrench MILPs; HiGHS needs about a second each, so a
    few here, the full set behind the slow marker and 2,000 per method in the stored reference
    data of tests/milp_reference.rs)."""
    _check_small_wrenches(tmf_binary, tmp_path, ref24, method, 6, 77)


@pytest.mark.slow
@pytest.mark.parametrize("method", METHODS)
def test_small_wrench_milp_objective_equals_highs_full(tmf_binary, tmp_path, ref24, method):
    _check_small_wrenches(tmf_binary, tmp_path, ref24, method, 200, 78)
