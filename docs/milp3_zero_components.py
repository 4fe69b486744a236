"""Evidence for the MILP3 rows on components commanded exactly zero (scenario 4's forces,
Table B.31: thesis about 0.22 N in every column; scenario 3's torques, Table B.19; tmf 0).

MILP3 is eq. 2.19 with a tolerance of 0.1 N / 0.1 N m; section 2.5.1 says the assignment "is
allowed to realize forces/torques which have an absolute value of up to 0.1 N/0.1 N m less",
and section 2.3.3 that the bounds are switched with the sign of the component. tmf (and the
HiGHS reference of tests/python/milp_reference.py) reads this literally: the band is
[T - min(0.1, T), T] for T >= 0 and mirrored for T < 0, so a component commanded 0 must be
exactly 0. The thesis' numbers instead fit a band that is also open on zero components. This
solves the thesis' own MILP formulation (x = [u, z, y, w], tests/python/milp_reference.py) with
HiGHS for three readings of the tolerance:

- `toward zero` (tmf): p_lower = min(0.1, T) for T >= 0, p_upper = min(0.1, -T) for T < 0;
- `sign switch, T = 0 as positive`: p_lower = 0.1 for T >= 0, p_upper = 0.1 for T < 0 (what a
  `T >= 0` test in MATLAB does; B u may go 0.1 below a zero command);
- `both sides on zero`: as tmf, and +-0.1 on components commanded exactly 0;

and prints the sums of absolute force and torque errors and the fuel next to the thesis.
Usage (HiGHS needs about a second per wrench, three readings):

    .venv/bin/python docs/milp3_zero_components.py [--samples 60] [--scenario 4]
"""
import argparse
import json
import sys
from pathlib import Path

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, milp

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))
import milp_reference as ref  # noqa: E402

from qp_sign_constraints import F_CTRL, sample  # noqa: E402


def toward_zero(t, tol):
    return np.where(t < 0, np.minimum(tol, -t), 0.0), np.where(t >= 0, np.minimum(tol, t), 0.0)


def sign_switch(t, tol):
    return np.where(t < 0, tol, 0.0), np.where(t >= 0, tol, 0.0)


def both_sides_on_zero(t, tol):
    upper, lower = toward_zero(t, tol)
    zero = t == 0.0
    return np.where(zero, tol, upper), np.where(zero, tol, lower)


READINGS = {"toward zero (tmf)": toward_zero, "sign switch, T = 0 as positive": sign_switch,
            "both sides on zero": both_sides_on_zero}


def solve(b, t, settings, reading, gap=1e-9):
    tol = np.array([settings.tol_force] * 3 + [settings.tol_torque] * 3)
    ref.wrench_tolerances = lambda method, t_, s: READINGS[reading](t_, tol)
    f, a, rhs, lb, ub, integrality = ref.thesis_formulation("milp_tol", b, t, settings)
    result = milp(f, constraints=LinearConstraint(a, -np.inf, rhs), bounds=Bounds(lb, ub),
                  integrality=integrality, options={"mip_rel_gap": gap, "presolve": True})
    if result.status != 0:
        raise RuntimeError(result.message)
    return np.round(result.x[: b.shape[1]], 6)


def tie_range(b, t, settings, reading, rows):
    """Smallest and largest sum of |T_j - B_j u| over `rows` among MILP3's optimal solutions.
    With the tolerance toward zero, T_j - B_j u has the sign of T_j, so the sum is linear:
    minimise / maximise it subject to f^T x <= optimum (+1e-9 relative)."""
    tol = np.array([settings.tol_force] * 3 + [settings.tol_torque] * 3)
    ref.wrench_tolerances = lambda method, t_, s: READINGS[reading](t_, tol)
    f, a, rhs, lb, ub, integrality = ref.thesis_formulation("milp_tol", b, t, settings)
    options = {"mip_rel_gap": 1e-9, "presolve": True}
    best = milp(f, constraints=LinearConstraint(a, -np.inf, rhs), bounds=Bounds(lb, ub),
                integrality=integrality, options=options)
    n = b.shape[1]
    sign = np.sign(t)
    # error sum = sum_j sign_j (T_j - B_j u) = const - (sign^T B_rows) u
    g = np.zeros_like(f)
    g[:n] = -(sign[rows] @ b[rows])
    const = float(sign[rows] @ t[rows])
    cap = LinearConstraint(f[None, :], -np.inf, best.fun + 1e-9 * max(1.0, abs(best.fun)))
    out = []
    for direction in (1.0, -1.0):
        r = milp(direction * g, constraints=[LinearConstraint(a, -np.inf, rhs), cap],
                 bounds=Bounds(lb, ub), integrality=integrality, options=options)
        if r.status != 0:
            raise RuntimeError(r.message)
        out.append(const + float(g @ r.x))
    return out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, default=60)
    parser.add_argument("--scenario", type=int, default=4, choices=[1, 2, 3, 4])
    parser.add_argument("--gap", type=float, nargs="+", default=[1e-9],
                        help="relative MIP gaps to compare (MATLAB intlinprog's default is 1e-4)")
    parser.add_argument("--readings", nargs="+", default=list(READINGS), choices=list(READINGS))
    parser.add_argument("--column", type=int, default=1, help="f_ctrl index 0-3 (1 = 3.33 Hz)")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--tie-range", action="store_true",
                        help="print the range of the force and torque errors over the optimal set")
    args = parser.parse_args()
    b = ref.ref24_matrix()
    rng = np.random.default_rng(args.seed)
    wrenches = sample(args.scenario, args.samples, rng)
    f_ctrl = F_CTRL[args.column]
    settings = ref.MilpSettings(f_ctrl=f_ctrl, f_pwm=500 / 0.015)
    thesis = json.load(open(ROOT / "tests" / "data" / "thesis_tables.json"))["tables"]
    if args.scenario == 1:
        tables = [("force error", "2.1"), ("torque error", "B.1"), ("fuel", "2.9"),
                  ("overactuated force", "2.7"), ("overactuated torque", "2.8")]
    else:
        first = {2: 3, 3: 17, 4: 31}[args.scenario]
        tables = [("force error", f"B.{first}"), ("torque error", f"B.{first + 2}"),
                  ("fuel", f"B.{first + 10}"), ("overactuated force", f"B.{first + 8}"),
                  ("overactuated torque", f"B.{first + 9}")]
    print(f"scenario {args.scenario}, {len(wrenches)} wrenches, f_ctrl = {f_ctrl:.2f} Hz, "
          "MILP3 after assignment; mean (standard error)\n")
    print("| reading of eq. 2.19 | MIP gap | " + " | ".join(f"{n} ({t})" for n, t in tables)
          + " |")
    print("|---|---:|" + "---:|" * len(tables))
    if args.tie_range:
        ranges = np.array([tie_range(b, t, settings, args.readings[0], [0, 1, 2]) +
                           tie_range(b, t, settings, args.readings[0], [3, 4, 5]) for t in wrenches])
        mean = ranges.mean(axis=0)
        se = ranges.std(axis=0, ddof=1) / np.sqrt(len(ranges))
        print(f"| {args.readings[0]}, range over the optimal set | 1e-9 | force error "
              f"{mean[0]:.3f} ({se[0]:.3f}) to {mean[1]:.3f} ({se[1]:.3f}) | torque error "
              f"{mean[2]:.3f} ({se[2]:.3f}) to {mean[3]:.3f} ({se[3]:.3f}) | |")
        sys.stdout.flush()
    first_values = None
    for reading in args.readings:
        for gap in args.gap:
            values = []
            for t in wrenches:
                u = solve(b, t, settings, reading, gap)
                applied = b @ u
                e = np.abs(t - applied)
                flipped = t * applied < 0
                over = np.where(flipped, np.abs(applied),
                                np.maximum(np.abs(applied) - np.abs(t), 0.0))
                values.append([e[:3].sum(), e[3:].sum(), u.sum(), over[:3].sum(), over[3:].sum()])
            values = np.array(values)
            mean, se = values.mean(axis=0), values.std(axis=0, ddof=1) / np.sqrt(len(values))
            cells = " | ".join(f"{m:.3f} ({s:.3f})" for m, s in zip(mean, se))
            print(f"| {reading} | {gap:g} | {cells} |")
            if first_values is None:
                first_values = values
            else:
                d = values - first_values
                paired = " | ".join(f"{m:+.4f} ({s:.4f})" for m, s in
                                    zip(d.mean(axis=0), d.std(axis=0, ddof=1) / np.sqrt(len(d))))
                print(f"| paired difference to the first line | | {paired} |")
    theirs = " | ".join(f"{thesis[t]['rows']['MILP3'][2 * args.column + 1]:g}" for _, t in tables)
    print(f"| thesis | | {theirs} |")


if __name__ == "__main__":
    main()
