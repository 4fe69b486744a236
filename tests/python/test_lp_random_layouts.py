"""The LP and QP allocators (thesis section 2.3.2: `lp` = LP1 eq. 2.12, `lp_round` = LP2 eq.
2.13, `lp_counter` = LP3 eqs. 2.34-2.37; section 2.3.4: `qp` = eqs. 2.41-2.42) on the random
layouts, settings and wrenches of `milp_fuzz.py` (built-in and random layouts with 4 to 16
thrusters, degenerate families, rotated/offset frames, centres of mass, m < 6 axes; u_dead up to
0.99 u_max; k1 including 0; wrenches from 1e-3 to beyond the envelope edge).

`tmf allocate --modulator ideal` runs all of a case's wrenches in one call, so the warm-started
dual simplex carries its basis from one wrench to the next. Every wrench is checked against
HiGHS (scipy's `linprog`) on LP1 built here from the layout file:

- the CLI exits with 0 and prints no panic (`lp_counter` on a layout where some thruster has no
  antagonist: refused with a message naming the method and the thruster);
- LP1 feasible: status ok or dead_zone_corrected; for `lp` the raw thrusts lie in
  [0, u_max], reproduce the wrench and cost k1 1^T u equal to HiGHS' optimum within 1e-6
  relative; the final thrusts are the raw ones with the dead-zone thrust cut (eq. 2.12 and the
  plain cut), and the status is dead_zone_corrected exactly when the cut changed a thrust
  visibly (a wrench made of u_dead thrusts must not lose them to round-off); for `lp_round` the
  raw thrusts are semi-continuous (eq. 2.13);
- LP1 infeasible (HiGHS proves it): status outside_envelope, and the final thrusts keep the
  sign constraints of eq. 2.42 (each commanded axis between 0 and its command);
- every method, every wrench: final thrusts finite, in {0} u [u_dead, u_max];
- `qp`: the final thrusts keep eq. 2.42 on every wrench;
- the pseudoinverse family (`pinv`, `pinv_shift`, `pinv_double`, `ipi`) and Basilisk's
  `thr_force_mapping`: a clean run with a known status (`pinv_double` refuses layouts without
  antagonists like `lp_counter`, `pinv_shift` asymmetric layouts, each with a message naming
  the method and the layout; `thr_force_mapping`, which maps torques, layouts without torque
  axes).
"""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache

import numpy as np
import pytest
from scipy.optimize import linprog

from milp_fuzz import (
    ROOT,
    Case,
    body_matrix,
    controlled_axes,
    generate_case,
    run_tmf,
)

METHODS = ["lp", "lp_round", "lp_counter", "qp", "pinv", "pinv_shift", "pinv_double", "ipi",
           "thr_force_mapping"]
#: Methods that need an antagonist for every thruster (PI2 eq. 2.11, LP3 eq. 2.34).
NEED_ANTAGONISTS = {"lp_counter", "pinv_double"}
SEED, CASES, WRENCHES = 3131, 144, 12
#: Absolute slack of thrust bounds and of the dead-zone limit (the CLI prints 9 decimals).
THRUST_SLACK = 1e-7
RELATIVE_TOLERANCE = 1e-6


@pytest.fixture(scope="session")
def tmf_binary(tmf_built):
    """target/debug/tmf after the session's `cargo build` (conftest.py)."""
    return ROOT / "target" / "debug" / "tmf"


@lru_cache(maxsize=None)
def lp_case(index: int) -> Case:
    """Case `index` of milp_fuzz's generator with one of the LP/QP methods (cycling)."""
    case = generate_case(SEED, index, WRENCHES)
    method = METHODS[index % len(METHODS)]
    return replace(case, method=method, name=f"{index:04d}_{case.family}_{method}")


def lp1_optimum(b: np.ndarray, t: np.ndarray, k1: float, u_max: float):
    """HiGHS' LP1 (eq. 2.12): optimal cost, or None when no 0 <= u <= u_max gives B u = t."""
    n = b.shape[1]
    result = linprog(np.full(n, k1), A_eq=b, b_eq=t, bounds=[(0.0, u_max)] * n, method="highs")
    if result.status == 2:
        return None
    assert result.status == 0, f"HiGHS status {result.status}: {result.message}"
    return float(result.fun)


def has_antagonists(b: np.ndarray) -> bool:
    """Every column pairs one-to-one with an opposite one (eq. 2.34's antagonists), greedily in
    column order."""
    n = b.shape[1]
    partner = [None] * n
    for i in range(n):
        if partner[i] is not None:
            continue
        tolerance = 1e-9 * np.linalg.norm(b[:, i])
        for j in range(n):
            if j != i and partner[j] is None and np.abs(b[:, j] + b[:, i]).max() <= tolerance:
                partner[i], partner[j] = j, i
                break
    return all(p is not None for p in partner)


def keeps_signs(produced: np.ndarray, t: np.ndarray, slack: float) -> bool:
    """Eq. 2.42: each commanded axis between 0 and its command."""
    low, high = np.minimum(0.0, t), np.maximum(0.0, t)
    return bool(np.all(produced >= low - slack) and np.all(produced <= high + slack))


def wrench_failures(case: Case, b: np.ndarray, t: np.ndarray, row) -> list[str]:
    """Failures of one wrench (empty when every check holds)."""
    status, u, raw = row
    s = case.settings.reference()
    label = f"{case.name} T = {t.tolist()}"
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(raw))):
        return [f"{label}: non-finite thrusts u = {u}, raw = {raw}"]
    failures = []
    slack = THRUST_SLACK * max(1.0, s.u_max)
    semi = (u == 0.0) | ((u >= s.u_dead - slack) & (u <= s.u_max + slack))
    if not semi.all():
        failures.append(f"{label}: final u {u[~semi].tolist()} not in {{0}} u [u_dead, u_max]")
    wrench_slack = 1e-6 * max(1.0, s.u_max) * max(1.0, np.abs(b).max())
    if case.method == "qp":
        if not keeps_signs(b @ u, t, wrench_slack):
            failures.append(f"{label}: qp B u = {(b @ u).tolist()} breaks eq. 2.42")
        return failures
    if case.method == "thr_force_mapping":
        # Basilisk's module has no dead-zone cut (the modulators handle short pulses).
        return [f for f in failures if "not in {0}" not in f] + thr_force_mapping_failures(label, u, s)
    if case.method not in ("lp", "lp_round", "lp_counter"):
        if status not in ("ok", "dead_zone_corrected", "outside_envelope"):
            failures.append(f"{label}: status {status}")
        return failures
    optimum = lp1_optimum(b, t, s.k1, s.u_max)
    if optimum is None:
        if status != "outside_envelope":
            failures.append(f"{label}: HiGHS proves LP1 infeasible, tmf status {status}")
        elif not keeps_signs(b @ u, t, wrench_slack):
            failures.append(f"{label}: fallback B u = {(b @ u).tolist()} breaks eq. 2.42")
        return failures
    if status not in ("ok", "dead_zone_corrected"):
        return failures + [f"{label}: HiGHS optimum {optimum:.9g}, tmf status {status}"]
    if case.method == "lp":
        failures += lp1_vertex_failures(label, b, t, row, optimum, s)
    if case.method == "lp_round":
        rounded = (raw == 0.0) | ((raw >= s.u_dead - slack) & (raw <= s.u_max + slack))
        if not rounded.all():
            failures.append(f"{label}: lp_round raw {raw[~rounded].tolist()} not rounded (eq. 2.13)")
    return failures


def thr_force_mapping_failures(label, u, s) -> list[str]:
    slack = THRUST_SLACK * max(1.0, s.u_max)
    if np.any(u < 0.0) or np.any(u > s.u_max + slack):
        return [f"{label}: thr_force_mapping u {u.tolist()} outside [0, u_max]"]
    return []


def is_symmetric(b: np.ndarray) -> bool:
    """All-ones in the null space of B (what PI1, eq. 2.10, needs)."""
    return bool(np.abs(b.sum(axis=1)).max() <= 1e-9 * max(1.0, np.abs(b).max()))


def lp1_vertex_failures(label, b, t, row, optimum, s) -> list[str]:
    """`lp`: raw is an LP1 optimum, u its plain dead-zone cut, and the status says whether the
    cut changed something."""
    status, u, raw = row
    failures = []
    slack = THRUST_SLACK * max(1.0, s.u_max)
    if np.any(raw < -slack) or np.any(raw > s.u_max + slack):
        failures.append(f"{label}: raw {raw.tolist()} outside [0, u_max]")
    residual = np.abs(b @ raw - t).max()
    if residual > 1e-6 * max(1.0, s.u_max) * max(1.0, np.abs(b).max()):
        failures.append(f"{label}: |B raw - T| = {residual:.3g}")
    ours = s.k1 * raw.sum()
    if abs(ours - optimum) > RELATIVE_TOLERANCE * max(1.0, abs(optimum)):
        failures.append(f"{label}: k1 1^T raw = {ours:.10g}, HiGHS {optimum:.10g}")
    expected = np.where(raw < s.u_dead - slack, 0.0, raw)
    if np.abs(u - expected).max() > slack:
        failures.append(f"{label}: final u {u.tolist()} is not the cut of raw {raw.tolist()}")
    changed = np.abs(u - raw) > 1e-9
    if status != ("dead_zone_corrected" if changed.any() else "ok"):
        failures.append(f"{label}: status {status} for final u {u.tolist()}, raw {raw.tolist()}")
    return failures


@pytest.mark.parametrize("index", range(CASES), ids=lambda index: lp_case(index).name)
def test_random_case_matches_highs(tmf_binary, tmp_path, index):
    case = lp_case(index)
    b = body_matrix(case.layout)[controlled_axes(case.layout)]
    returncode, stderr, rows, command = run_tmf(tmf_binary, case, tmp_path)
    assert "panick" not in stderr, stderr
    if case.method in NEED_ANTAGONISTS and not has_antagonists(b):
        assert returncode != 0, f"{case.method} accepted a layout without antagonists: {command}"
        assert case.method in stderr and "antagonist" in stderr, stderr
        return
    if case.method == "thr_force_mapping" and not set(controlled_axes(case.layout)) & {3, 4, 5}:
        assert returncode != 0 and "torque" in stderr and case.layout["name"] in stderr, stderr
        return
    if case.method == "pinv_shift" and not is_symmetric(b):
        assert returncode != 0, f"pinv_shift accepted an asymmetric layout: {command}"
        assert stderr.count("pinv_shift") and "symmetric" in stderr, stderr
        assert case.layout["name"] in stderr, stderr
        return
    assert returncode == 0, f"{' '.join(command)}\n{stderr}"
    assert len(rows) == len(case.wrenches)
    failures = []
    for t, row in zip(case.wrenches, rows):
        failures += wrench_failures(case, b, t, row)
    assert not failures, f"{len(failures)} failures:\n" + "\n".join(failures[:8])


def test_the_sample_covers_every_method_degenerate_family_and_outside_wrenches():
    """The sample is not vacuous: every method meets random and built-in layouts, m < 6
    layouts, and wrenches HiGHS proves outside the envelope."""
    cases = [lp_case(index) for index in range(CASES)]
    assert {c.method for c in cases} == set(METHODS)
    assert any(len(controlled_axes(c.layout)) < 6 for c in cases)
    assert {"generic", "coplanar", "parallel", "antagonist", "duplicated", "framed"} <= {
        c.family for c in cases
    }
    outside = 0
    for case in cases:
        b = body_matrix(case.layout)[controlled_axes(case.layout)]
        s = case.settings.reference()
        outside += sum(lp1_optimum(b, t, 1.0, s.u_max) is None for t in case.wrenches)
    assert outside >= CASES // 2


def test_lp_counter_refusal_names_the_setting(tmf_binary, tmp_path):
    """A layout with a thruster without antagonist is refused for lp_counter with exit != 0."""
    case = next(
        lp_case(i) for i in range(CASES)
        if lp_case(i).method in NEED_ANTAGONISTS
        and not has_antagonists(body_matrix(lp_case(i).layout)[controlled_axes(lp_case(i).layout)])
    )
    returncode, stderr, _, _ = run_tmf(tmf_binary, case, tmp_path)
    assert returncode != 0 and "antagonist" in stderr and "panick" not in stderr
