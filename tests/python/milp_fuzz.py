"""Randomized comparison of the MILP allocators (thesis section 2.3.3: `milp` = MILP1 eqs.
2.14-2.32, `milp_band` = MILP2 eq. 2.33, `milp_tol` = MILP3 eq. 2.19) against HiGHS on layouts
and settings the ref24 tests do not cover.

Each *case* is a layout JSON file (random, degenerate or built-in, with rotated/offset geometry
frames, centres of mass and m < 6 controlled axes), a set of CLI settings (u_max, t_mib,
f_ctrl, f_pwm, k1, k2, MILP3 tolerances) and a method; `tmf allocate --modulator ideal` runs all
its wrenches in one call, and every wrench is checked against the optimum HiGHS finds for the
thesis' own formulation (`milp_reference.thesis_formulation`):

- the CLI exits with 0 and prints no panic;
- HiGHS optimal: status ok/dead_zone_corrected, raw thrusts semi-continuous (eqs. 2.25-2.31),
  f^T x (eq. 2.16) within 1e-6 relative of the optimum (tmf better: re-checked with HiGHS' tight
  feasibility tolerances), wrench rows of eq. 2.20 (MILP3: eq. 2.19), final thrusts in
  {0} u [u_dead, u_max] with only dead-zone or MILP2-band thrust zeroed;
- HiGHS infeasible: status outside_envelope (the documented sign-preserving QP fallback), final
  thrusts finite and within [0, u_max].

The allocation matrix is built here from the layout file (eqs. 2.1-2.4: columns [d; r x d],
rotated into the body frame, torques about the centre of mass), independently of the Rust code.
Uncontrolled axes of an m < 6 layout are padded as zero rows with a zero target, which leaves
the thesis formulation unchanged and keeps eq. 2.19's force/torque tolerances per axis.

The failed-thruster mask is not an input of `tmf allocate` (it always passes all available), so
masks are not exercised here.

Run as a script for a large campaign:
    .venv/bin/python tests/python/milp_fuzz.py --cases 200 --seed 1 --binary target/release/tmf
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import multiprocessing
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.optimize import linprog

sys.path.insert(0, str(Path(__file__).resolve().parent))

from milp_reference import (  # noqa: E402
    FLAG_TOLERANCE,
    ROOT,
    MilpSettings,
    flags_of,
    highs_optimum,
    objective_of,
    run_highs,
    thesis_formulation,
    wrench_tolerances,
)

AXES = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"]
METHODS = ["milp", "milp_band", "milp_tol"]
BUILTINS = ["cube8", "cube8b", "pyth12", "cube16", "cube16b", "cube24", "cube24b", "line2"]
RANDOM_FAMILIES = ["generic", "coplanar", "parallel", "antagonist", "duplicated", "framed"]
RELATIVE_TOLERANCE = 1e-6


# --------------------------------------------------------------------------------------------
# Allocation matrix from a layout file (independent of the Rust code)


def direction_of(spec: dict) -> np.ndarray:
    if "direction" in spec:
        return np.array(spec["direction"], dtype=float)
    chi, gamma = math.radians(spec["azimuth_deg"]), math.radians(spec["elevation_deg"])
    return np.array([math.cos(chi) * math.cos(gamma), math.sin(chi) * math.cos(gamma), math.sin(gamma)])


def geometry_columns(layout: dict) -> np.ndarray:
    """6 x n wrench columns in the geometry frame G (eqs. 2.1-2.3, torques about the G origin)."""
    columns = []
    for spec in layout["thrusters"]:
        if "column" in spec:
            columns.append(np.array(spec["column"], dtype=float))
            continue
        r, d = np.array(spec["position"], dtype=float), direction_of(spec)
        columns.append(np.concatenate([d, np.cross(r, d)]))
    return np.array(columns).T


def body_matrix(layout: dict) -> np.ndarray:
    """6 x n columns in the command frame: body axes, torques about the centre of mass.
    Force F_B = R F_G; torque about the body origin R (tau_G - p x F_G) (eq. 2.4 with R = R_G^B,
    p = p_B^G); about the centre of mass c: tau_B - c x F_B."""
    b_g = geometry_columns(layout)
    frame = layout.get("frame", {})
    rotation = np.array(frame.get("rotation", np.eye(3)), dtype=float)
    origin = np.array(frame.get("body_origin", [0.0, 0.0, 0.0]), dtype=float)
    com = np.array(layout.get("center_of_mass", [0.0, 0.0, 0.0]), dtype=float)
    force = rotation @ b_g[:3]
    torque = rotation @ (b_g[3:] - np.cross(origin, b_g[:3].T).T)
    torque = torque - np.cross(com, force.T).T
    return np.vstack([force, torque])


def controlled_axes(layout: dict) -> list[int]:
    names = layout.get("axes")
    if names is None:
        return list(range(6))
    return sorted(AXES.index(a) for a in names)


def padded_matrix(layout: dict) -> np.ndarray:
    """6 x n: the controlled rows of the command-frame matrix, zero rows elsewhere."""
    b = body_matrix(layout)
    keep = controlled_axes(layout)
    padded = np.zeros_like(b)
    padded[keep] = b[keep]
    return padded


# --------------------------------------------------------------------------------------------
# Random layouts


def unit(rng, size=3) -> np.ndarray:
    v = rng.normal(size=size)
    return v / np.linalg.norm(v)


def random_rotation(rng) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def thruster(name, position, direction) -> dict:
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    return {"name": name, "position": [float(v) for v in position], "direction": [float(v) for v in d]}


def random_thrusters(rng, family: str, n: int) -> list[dict]:
    """Positions in [-1.5, 1.5]^3 and unit directions of one degenerate or generic family."""
    specs = []
    if family in ("generic", "framed"):
        for i in range(n):
            specs.append(thruster(f"T{i + 1}", rng.uniform(-1.5, 1.5, 3), unit(rng)))
    elif family == "coplanar":  # positions and directions in z = 0: Fz, Tx, Ty uncontrollable
        for i in range(n):
            p = np.append(rng.uniform(-1.5, 1.5, 2), 0.0)
            specs.append(thruster(f"T{i + 1}", p, np.append(unit(rng, 2), 0.0)))
    elif family == "parallel":  # all along +-x: Fx, Ty, Tz
        for i in range(n):
            sign = 1.0 if i % 2 == 0 else -1.0
            specs.append(thruster(f"T{i + 1}", rng.uniform(-1.5, 1.5, 3), [sign, 0.0, 0.0]))
    elif family == "antagonist":  # exact pairs d, -d at the same point
        for i in range(0, n - n % 2, 2):
            p, d = rng.uniform(-1.5, 1.5, 3), unit(rng)
            specs.append(thruster(f"T{i + 1}", p, d))
            specs.append({"name": f"T{i + 2}", "position": specs[-1]["position"],
                          "direction": [-v for v in specs[-1]["direction"]]})
        if n % 2:
            specs.append(thruster(f"T{n}", rng.uniform(-1.5, 1.5, 3), unit(rng)))
    elif family == "duplicated":  # half the thrusters repeated exactly
        base = [thruster(f"T{i + 1}", rng.uniform(-1.5, 1.5, 3), unit(rng)) for i in range(n - n // 2)]
        specs = list(base)
        for k in range(n // 2):
            copy = dict(base[k % len(base)])
            copy["name"] = f"T{len(base) + k + 1}"
            specs.append(copy)
    else:
        raise ValueError(family)
    return specs


def choose_axes(b6: np.ndarray, rng, prefer_subset: bool) -> list[int] | None:
    """Controlled axes over which b6 has full row rank (well conditioned): all six when possible
    (unless `prefer_subset`), else a random maximal independent set of rows."""
    scale = max(1.0, np.abs(b6).max())
    if not prefer_subset and np.linalg.matrix_rank(b6, tol=1e-6 * scale) == 6:
        return list(range(6))
    order = list(rng.permutation(6))
    chosen: list[int] = []
    for axis in order:
        trial = sorted(chosen + [axis])
        if len(trial) > b6.shape[1]:
            break
        if np.linalg.svd(b6[trial], compute_uv=False).min() > 1e-3 * scale:
            chosen = trial
    if prefer_subset and len(chosen) == 6:
        chosen = sorted(rng.choice(chosen, size=int(rng.integers(1, 6)), replace=False).tolist())
    return chosen or None


def random_layout(rng, family: str, n: int) -> dict:
    layout = {"name": f"fuzz_{family}_{n}", "description": f"milp_fuzz {family} layout",
              "thrusters": random_thrusters(rng, family, n)}
    if family == "framed" or rng.random() < 0.25:
        layout["frame"] = {"rotation": random_rotation(rng).tolist(),
                           "body_origin": rng.uniform(-0.5, 0.5, 3).tolist()}
    if family == "framed" or rng.random() < 0.25:
        layout["center_of_mass"] = rng.uniform(-0.3, 0.3, 3).tolist()
    axes = choose_axes(body_matrix(layout), rng, prefer_subset=(n < 7 or rng.random() < 0.15))
    if axes != list(range(6)):
        layout["axes"] = [AXES[a] for a in axes]
    return layout


def builtin_layout(name: str) -> dict:
    return json.loads((ROOT / "layouts" / f"{name}.json").read_text())


# --------------------------------------------------------------------------------------------
# Settings


@dataclass
class CliSettings:
    u_max: str = "10"
    t_mib: str = "0.015"
    f_ctrl: str = repr(10.0 / 3.0)
    f_pwm: str = repr(1000.0 / 3.0)
    k1: str = "1"
    k2: str = "0.01"
    tol_force: str = "0.1"
    tol_torque: str = "0.1"

    def args(self) -> list[str]:
        return ["--u-max", self.u_max, "--t-mib", self.t_mib, "--f-ctrl", self.f_ctrl,
                "--f-pwm", self.f_pwm, "--k1", self.k1, "--k2", self.k2,
                "--milp-tol-force", self.tol_force, "--milp-tol-torque", self.tol_torque]

    def reference(self) -> MilpSettings:
        return MilpSettings(f_ctrl=float(self.f_ctrl), f_pwm=float(self.f_pwm),
                            u_max=float(self.u_max), t_mib=float(self.t_mib), k1=float(self.k1),
                            k2=float(self.k2), tol_force=float(self.tol_force),
                            tol_torque=float(self.tol_torque))


def random_settings(rng) -> CliSettings:
    """Thesis defaults one time in four, else random u_max, dead-zone fraction u_dead / u_max =
    f_ctrl t_mib (up to 1), n_disc = f_pwm / f_ctrl (1 makes MILP2's band all of [0, u_max]),
    k1, k2 (zero allowed) and MILP3 tolerances."""
    if rng.random() < 0.25:
        return CliSettings()
    u_max = rng.choice([10.0, 1.0, 100.0, 0.5, 3.0])
    t_mib = rng.choice([0.015, 0.05, 0.2])
    fraction = rng.choice([0.05, 0.2, 0.5, 0.8, 0.95, 0.99])
    f_ctrl = fraction / t_mib
    n_disc = int(rng.choice([1, 2, 3, 7, 10, 100]))
    return CliSettings(
        u_max=repr(float(u_max)), t_mib=repr(float(t_mib)), f_ctrl=repr(float(f_ctrl)),
        f_pwm=repr(float(f_ctrl * n_disc)),
        k1=repr(float(rng.choice([1.0, 0.5, 0.0, 2.0]))),
        k2=repr(float(rng.choice([0.01, 0.0, 1.0, 0.1, 5.0]))),
        tol_force=repr(float(rng.choice([0.1, 0.0, 1.0, 5.0]) * u_max / 10.0)),
        tol_torque=repr(float(rng.choice([0.1, 0.0, 1.0, 5.0]) * u_max / 10.0)),
    )


# --------------------------------------------------------------------------------------------
# Wrenches


def envelope_scale(b: np.ndarray, direction: np.ndarray, u_max: float) -> float:
    """Largest alpha with alpha * direction = B u, 0 <= u <= u_max (LP)."""
    m, n = b.shape
    a_eq = np.hstack([b, -direction[:, None]])
    cost = np.zeros(n + 1)
    cost[-1] = -1.0
    result = linprog(cost, A_eq=a_eq, b_eq=np.zeros(m), bounds=[(0, u_max)] * n + [(0, None)],
                     method="highs")
    return float(result.x[-1]) if result.status == 0 else 0.0


def random_wrenches(rng, b_ctrl: np.ndarray, s: MilpSettings, count: int) -> tuple[np.ndarray, list[str]]:
    """`count` wrenches over the controlled axes (m components) of several kinds, with labels."""
    m, n = b_ctrl.shape
    kinds = ["tiny", "edge", "fraction", "zeros", "dead", "dead_max", "outside", "zero", "small"]
    wrenches, labels = [], []
    for k in range(count):
        kind = kinds[k % len(kinds)] if k < len(kinds) else str(rng.choice(kinds))
        if kind == "zero" and "zero" in labels:
            kind = "fraction"
        d = unit(rng, m) if m > 1 else np.array([rng.choice([-1.0, 1.0])])
        if kind == "zeros" and m > 1:
            zeroed = rng.choice(m, size=int(rng.integers(1, m)), replace=False)
            d[zeroed] = 0.0
            d /= np.linalg.norm(d)
        if kind in ("dead", "dead_max"):
            u = np.zeros(n)
            on = rng.random(n) < 0.4
            if not on.any():
                on[rng.integers(n)] = True
            u[on] = s.u_dead
            if kind == "dead_max":
                u[on & (rng.random(n) < 0.5)] = s.u_max
            t = b_ctrl @ u
        elif kind == "zero":
            t = np.zeros(m)
        else:
            alpha = envelope_scale(b_ctrl, d, s.u_max)
            factor = {"tiny": None, "small": rng.uniform(0.001, 0.05), "edge": rng.uniform(0.97, 1.0),
                      "fraction": rng.uniform(0.05, 0.97), "zeros": rng.uniform(0.01, 1.0),
                      "outside": rng.uniform(1.001, 1.5)}[kind]
            if factor is None:
                t = d * 1e-3 * s.u_max / 10.0
            elif alpha == 0.0:
                t = d * factor * s.u_max
            else:
                t = d * factor * alpha
        wrenches.append(t)
        labels.append(kind)
    return np.array(wrenches), labels


# --------------------------------------------------------------------------------------------
# Running tmf and checking


@dataclass
class Case:
    name: str
    family: str
    layout: dict
    method: str
    settings: CliSettings
    wrenches: np.ndarray  # count x m (controlled components)
    labels: list[str]

    @property
    def axes(self) -> list[int]:
        return controlled_axes(self.layout)


FAMILY_CYCLE = BUILTINS + RANDOM_FAMILIES + RANDOM_FAMILIES


def case_family_method(index: int) -> tuple[str, str]:
    """Family and method of case `index`: the families cycle (built-ins once, random twice),
    the methods rotate against them so every family meets every method."""
    position, cycle = index % len(FAMILY_CYCLE), index // len(FAMILY_CYCLE)
    family = FAMILY_CYCLE[position]
    method = METHODS[(position + cycle) % len(METHODS)]
    return family, method


def case_name(index: int) -> str:
    family, method = case_family_method(index)
    return f"{index:04d}_{family}_{method}"


def generate_case(seed: int, index: int, wrenches_per_case: int) -> Case:
    """Case `index` of the campaign `seed` (its own random stream: any case can be made alone)."""
    rng = np.random.default_rng([seed, index])
    family, method = case_family_method(index)
    settings = random_settings(rng)
    if family in BUILTINS:
        layout = builtin_layout(family)
    else:
        layout = random_layout(rng, family, int(rng.integers(4, 17)))
    b_ctrl = body_matrix(layout)[controlled_axes(layout)]
    wrenches, labels = random_wrenches(rng, b_ctrl, settings.reference(), wrenches_per_case)
    return Case(case_name(index), family, layout, method, settings, wrenches, labels)


def generate_cases(seed: int, count: int, wrenches_per_case: int) -> list[Case]:
    return [generate_case(seed, index, wrenches_per_case) for index in range(count)]


def write_inputs(case: Case, directory: Path, rng_seed: int = 0) -> tuple[Path, Path, Path]:
    """Layout JSON and the 6-column wrench CSV (uncontrolled components: junk tmf must ignore)."""
    layout_path, w_csv, out_csv = directory / "layout.json", directory / "W.csv", directory / "OUT.csv"
    layout_path.write_text(json.dumps(case.layout, indent=1))
    full = np.random.default_rng(rng_seed).uniform(-5, 5, size=(len(case.wrenches), 6))
    full[:, case.axes] = case.wrenches
    np.savetxt(w_csv, full, delimiter=",", header=",".join(AXES), comments="", fmt="%.17g")
    return layout_path, w_csv, out_csv


def run_tmf(binary: Path, case: Case, directory: Path):
    """Runs `tmf allocate`; returns (returncode, stderr, rows) with rows (status, u, raw)."""
    layout_path, w_csv, out_csv = write_inputs(case, directory)
    command = [str(binary), "allocate", "--layout", str(layout_path), "--method", case.method,
               *case.settings.args(), "--modulator", "ideal", "--input", str(w_csv),
               "--output", str(out_csv)]
    process = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    rows = []
    if process.returncode == 0:
        n = len(case.layout["thrusters"])
        with open(out_csv, newline="") as handle:
            for row in csv.DictReader(handle):
                rows.append((row["status"],
                             np.array([float(row[f"u{i}"]) for i in range(1, n + 1)]),
                             np.array([float(row[f"raw{i}"]) for i in range(1, n + 1)])))
    return process.returncode, process.stderr, rows, command


def padded_target(case: Case, t_ctrl: np.ndarray) -> np.ndarray:
    t = np.zeros(6)
    t[case.axes] = t_ctrl
    return t


#: Seconds HiGHS may spend on one wrench before the wrench is left out (counted as a HiGHS
#: error, never as a tmf failure): a few cube24b MILPs with u_dead near u_max take minutes.
HIGHS_TIME_LIMIT = 30.0


def _highs_job(args):
    """`highs_optimum` with a time limit; a HiGHS failure is returned, not raised."""
    method, b, t, s = args
    try:
        return highs_optimum(method, b, t, s, time_limit=HIGHS_TIME_LIMIT)
    except RuntimeError as error:
        return error


_POOL: ProcessPoolExecutor | None = None


def highs_pool(workers: int = 2) -> ProcessPoolExecutor:
    """One pool of HiGHS workers for the whole process, started with `spawn`: a worker forked
    from a process in which HiGHS has already run (the tight re-checks) inherits its thread
    pool in a broken state and spins forever."""
    global _POOL
    if _POOL is None:
        _POOL = ProcessPoolExecutor(max_workers=workers,
                                    mp_context=multiprocessing.get_context("spawn"))
    return _POOL


def reference_optima(case: Case, workers: int = 2):
    b = padded_matrix(case.layout)
    s = case.settings.reference()
    jobs = [(case.method, b, padded_target(case, t), s) for t in case.wrenches]
    if workers <= 1:
        return [_highs_job(j) for j in jobs]
    return list(highs_pool(workers).map(_highs_job, jobs, chunksize=2))


def tight_formulation_optimum(method: str, b: np.ndarray, t6: np.ndarray, s: MilpSettings):
    """The MILP through highspy with the flags held to 1e-10 and the rows to 1e-9 (HiGHS'
    default primal tolerance 1e-7 lets wrenches of 1e-4 N be met by an assignment that misses
    them by 7e-8 N: seen on pyth12 with T ~ 1e-4, 8.50 instead of the exact 10.20). Returns
    (status, objective, thrusts); status "optimal", "infeasible" or HiGHS' status text."""
    import highspy

    f, a, rhs, lb, ub, integrality = thesis_formulation(method, b, t6, s)
    options = {
        "mip_feasibility_tolerance": 1e-10,
        "primal_feasibility_tolerance": 1e-9,
        "time_limit": 2 * HIGHS_TIME_LIMIT,
    }
    highs = run_highs(f, a, rhs, lb, ub, integrality, options)
    status = highs.getModelStatus()
    if status == highspy.HighsModelStatus.kInfeasible:
        return "infeasible", None, None
    if status != highspy.HighsModelStatus.kOptimal:
        return highs.modelStatusToString(status), None, None
    x = np.array(highs.getSolution().col_value[: b.shape[1]])
    return "optimal", float(highs.getInfo().objective_function_value), x


def tight_highs(case: Case, t6: np.ndarray):
    """`tight_formulation_optimum` of a case's wrench (6 padded components)."""
    return tight_formulation_optimum(case.method, padded_matrix(case.layout), t6,
                                     case.settings.reference())


def check_wrench(case: Case, t_ctrl, status, u, raw, optimum) -> list[str]:
    """Failures of one wrench (empty when every check holds)."""
    s = case.settings.reference()
    b6 = padded_matrix(case.layout)
    t6 = padded_target(case, t_ctrl)
    label = f"{case.name} T = {t_ctrl.tolist()}"
    failures = []
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(raw))):
        return [f"{label}: non-finite thrusts u = {u}, raw = {raw}"]
    if isinstance(optimum, Exception):
        return []  # HiGHS gave no usable answer: not a verdict on tmf
    if np.any(u < -FLAG_TOLERANCE) or np.any(u > s.u_max * (1 + 1e-9) + FLAG_TOLERANCE):
        failures.append(f"{label}: final u {u} outside [0, u_max]")
    if optimum is None:
        if status != "outside_envelope":
            failures.append(f"{label}: HiGHS infeasible, tmf status {status}")
        return failures
    if status not in ("ok", "dead_zone_corrected"):
        failures.append(f"{label}: HiGHS optimum {optimum:.9g}, tmf status {status}")
        return failures
    ours = objective_of(case.method, raw, s)
    if ours is None:
        failures.append(f"{label}: raw {raw.tolist()} violates eqs. 2.25-2.31 (not semi-continuous)")
        return failures
    scale = RELATIVE_TOLERANCE * max(1.0, abs(optimum))
    if abs(ours - optimum) > scale:
        # Re-checked with tight tolerances before it counts, in either direction.
        status_tight, tight, _ = tight_highs(case, t6)
        if status_tight == "optimal" and abs(ours - tight) > RELATIVE_TOLERANCE * max(1.0, abs(tight)):
            side = "worse than" if ours > tight else "below"
            failures.append(f"{label}: tmf f^T x = {ours:.10g} {side} HiGHS {tight:.10g} "
                            f"(default tolerances: {optimum:.10g})")
    produced = b6 @ raw
    p_upper, p_lower = wrench_tolerances(case.method, t6, s)
    slack = 1e-6 * max(1.0, s.u_max)
    if not (np.all(produced <= t6 + p_upper + slack) and np.all(produced >= t6 - p_lower - slack)):
        failures.append(f"{label}: B raw = {produced[case.axes].tolist()} not within "
                        f"[{(t6 - p_lower)[case.axes].tolist()}, {(t6 + p_upper)[case.axes].tolist()}]")
    tol = FLAG_TOLERANCE
    semi = (u == 0.0) | ((u >= s.u_dead - tol) & (u <= s.u_max + tol))
    if not semi.all():
        failures.append(f"{label}: final u {u[~semi].tolist()} not in {{0}} u [u_dead, u_max]")
    changed = np.abs(u - raw) > 1e-9
    band = s.u_disc if case.method == "milp_band" else 0.0
    cut_ok = (u == 0.0) & ((raw < s.u_dead - tol) | (raw <= band + tol))
    if not np.all(cut_ok[changed]):
        failures.append(f"{label}: raw {raw[changed].tolist()} changed to {u[changed].tolist()}")
    expected = "dead_zone_corrected" if changed.any() else "ok"
    # MILP2 zeroes every positive band thrust, LP round-off of 1e-15 N included, and reports
    # dead_zone_corrected for it: with 9 printed decimals that is no visible change.
    round_off_band = case.method == "milp_band" and status == "dead_zone_corrected"
    if status != expected and not round_off_band:
        failures.append(f"{label}: status {status}, expected {expected}")
    return failures


@dataclass
class CaseResult:
    case: Case
    failures: list[str] = field(default_factory=list)
    infeasible: int = 0
    compared: int = 0
    highs_errors: int = 0
    command: list[str] = field(default_factory=list)


def run_case(binary: Path, case: Case, directory: Path, workers: int = 2) -> CaseResult:
    """Runs tmf on the case while HiGHS solves its wrenches; every failure as a message."""
    result = CaseResult(case)
    returncode, stderr, rows, command = run_tmf(binary, case, directory)
    result.command = command
    if returncode != 0 or "panick" in stderr:
        result.failures.append(f"{case.name}: tmf exit {returncode}: {stderr.strip()}")
        return result
    if len(rows) != len(case.wrenches):
        result.failures.append(f"{case.name}: {len(rows)} output rows for {len(case.wrenches)} wrenches")
        return result
    optima = reference_optima(case, workers)
    for t, (status, u, raw), optimum in zip(case.wrenches, rows, optima):
        result.failures += check_wrench(case, t, status, u, raw, optimum)
        if isinstance(optimum, Exception):
            result.highs_errors += 1
        elif optimum is None:
            result.infeasible += 1
        else:
            result.compared += 1
    return result


def highs_solution(case: Case, t_ctrl: np.ndarray):
    """HiGHS' optimal thrusts u (tight tolerances) for one wrench, or None."""
    status, _, u = tight_highs(case, padded_target(case, t_ctrl))
    return u if status == "optimal" else None


def write_repro(case: Case, t_ctrl: np.ndarray, directory: Path, binary: Path,
                previous: np.ndarray | None = None) -> str:
    """Minimal reproduction of one failing wrench: layout.json, W.csv (the `previous` wrench
    first when the failure needs the state it leaves), run.sh, expected.txt (last row)."""
    directory.mkdir(parents=True, exist_ok=True)
    rows_in = [t_ctrl] if previous is None else [previous, t_ctrl]
    single = Case(case.name, case.family, case.layout, case.method, case.settings,
                  np.array(rows_in), ["repro"] * len(rows_in))
    layout_path, w_csv, _ = write_inputs(single, directory)
    returncode, stderr, rows, _ = run_tmf(binary, single, directory)
    rows = rows[-1:]
    s = case.settings.reference()
    u_ref = highs_solution(case, t_ctrl)
    here = directory.relative_to(ROOT) if directory.is_relative_to(ROOT) else directory
    command = (f"target/release/tmf allocate --layout {here}/layout.json --method {case.method} "
               + " ".join(case.settings.args())
               + f" --modulator ideal --input {here}/W.csv --output /tmp/OUT.csv")
    (directory / "run.sh").write_text("#!/bin/sh\n# from the repository root\n" + command + "\n")
    lines = [f"case {case.name} (milp_fuzz.py), method {case.method}",
             f"settings {case.settings}", f"u_dead = {s.u_dead!r}, u_disc = {s.u_disc!r}, "
             f"c_num = {s.c_num!r}, P = {s.dead_zone_weight(len(case.layout['thrusters']))!r}",
             f"controlled axes {[AXES[a] for a in case.axes]}, T = {t_ctrl.tolist()}"]
    if previous is not None:
        lines.append(f"after the wrench {previous.tolist()} (row 1 of W.csv; T is row 2)")
    if u_ref is not None:
        lines += [f"HiGHS optimum f^T x = {objective_of(case.method, u_ref, s)!r}",
                  f"HiGHS thrusts u = {u_ref.tolist()}",
                  f"B u (controlled rows) = {(padded_matrix(case.layout) @ u_ref)[case.axes].tolist()}"]
    else:
        lines.append("HiGHS: infeasible")
    if rows:
        status, u, raw = rows[0]
        lines += [f"tmf status {status}, f^T x of raw = {objective_of(case.method, raw, s)!r}",
                  f"tmf raw = {raw.tolist()}", f"tmf u = {u.tolist()}"]
    else:
        lines.append(f"tmf exit {returncode}: {stderr}")
    text = "\n".join(lines) + "\n"
    (directory / "expected.txt").write_text(text)
    return text


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", type=int, default=60)
    parser.add_argument("--wrenches", type=int, default=20)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--binary", type=Path, default=ROOT / "target" / "release" / "tmf")
    parser.add_argument("--only", default=None, help="run only cases whose name contains this")
    parser.add_argument("--keep", type=Path, default=None, help="keep case files under this dir")
    args = parser.parse_args()
    cases = generate_cases(args.seed, args.cases, args.wrenches)
    totals: dict[tuple[str, str], list[int]] = {}
    failed = 0
    started = time.time()
    for case in cases:
        if args.only and args.only not in case.name:
            continue
        with tempfile.TemporaryDirectory() as tmp:
            directory = Path(tmp)
            if args.keep:
                directory = args.keep / case.name
                directory.mkdir(parents=True, exist_ok=True)
            t0 = time.time()
            result = run_case(args.binary, case, directory)
        key = (case.family, case.method)
        entry = totals.setdefault(key, [0, 0, 0, 0, 0])
        entry[0] += 1
        entry[1] += result.compared
        entry[2] += result.infeasible
        entry[3] += result.highs_errors
        entry[4] += len(result.failures)
        status = "FAIL" if result.failures else "ok"
        print(f"{case.name}: n={len(case.layout['thrusters'])} axes={len(case.axes)} "
              f"{case.settings} compared={result.compared} infeasible={result.infeasible} "
              f"highs_err={result.highs_errors} {status} ({time.time() - t0:.1f} s)", flush=True)
        for failure in result.failures[:5]:
            print("    " + failure, flush=True)
        failed += bool(result.failures)
    print(f"\n{len(cases)} cases, {failed} failing, {time.time() - started:.0f} s")
    print("family method cases compared infeasible highs_errors failures")
    for (family, method), entry in sorted(totals.items()):
        print(family, method, *entry)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
