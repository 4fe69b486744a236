"""Evidence for the MILP2 cells (e.g. scenario 4, Table B.38 at 1.11 Hz / 333 Hz: corrected
thrust tmf 0.057 N vs thesis 0.020 N, and the errors after assignment that follow from it):
MILP2 (eq. 2.33) lets thrusts in [0, u_disc] go without the activity flag y_i, i.e. they cost
only k1 u_i, and they are cut before modulation. Many optima of the same objective differ in how
much thrust sits in that band, so the corrected thrust after assignment is not determined by
the MILP. This solves the thesis' formulation (tests/python/milp_reference.py) with HiGHS and
then, with the objective held at its optimum (+1e-9 relative), minimises and maximises the band
thrust sum_i v_i with v_i = u_i (1 - y_i) linearised (v_i <= u_i, v_i <= u_disc (1 - y_i) for
the maximum; v_i >= u_i - u_max y_i, v_i >= 0 for the minimum), and prints the range next to
HiGHS' own choice and the thesis. Usage (about a second per wrench):

    .venv/bin/python docs/milp2_band_ties.py [--samples 100] [--scenario 4] [--column 0]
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

OPTIONS = {"mip_rel_gap": 1e-9, "presolve": True}


def band_range(b, t, s):
    f, a, rhs, lb, ub, integrality = ref.thesis_formulation("milp_band", b, t, s)
    best = milp(f, constraints=LinearConstraint(a, -np.inf, rhs), bounds=Bounds(lb, ub),
                integrality=integrality, options=OPTIONS)
    if best.status != 0:
        raise RuntimeError(best.message)
    n = b.shape[1]
    u = best.x[:n]
    own = float(np.where(u < s.u_dead, u, 0.0).sum())
    # x = [u, z, y, w, v]; y at offset 2n.
    width = 5 * n
    f_ext = np.concatenate([f, np.zeros(n)])
    a_ext = np.hstack([a, np.zeros((a.shape[0], n))])
    cap = LinearConstraint(f_ext[None, :], -np.inf, best.fun + 1e-9 * max(1.0, abs(best.fun)))
    eye = np.eye(n)

    def block(cu, cy, cv):
        m = np.zeros((n, width))
        m[:, :n], m[:, 2 * n:3 * n], m[:, 4 * n:] = cu * eye, cy * eye, cv * eye
        return m

    lb_ext = np.concatenate([lb, np.zeros(n)])
    ub_ext = np.concatenate([ub, np.full(n, s.u_max)])
    integ = np.concatenate([integrality, np.zeros(n)])
    base = [LinearConstraint(a_ext, -np.inf, rhs), cap]
    upper = base + [LinearConstraint(block(-1, 0, 1), -np.inf, 0.0),           # v <= u
                    LinearConstraint(block(0, s.u_disc, 1), -np.inf, s.u_disc)]  # v <= u_disc(1-y)
    lower = base + [LinearConstraint(block(-1, s.u_max, 1), 0.0, np.inf)]     # v >= u - u_max y
    objective = np.zeros(width)
    objective[4 * n:] = 1.0
    hi = milp(-objective, constraints=upper, bounds=Bounds(lb_ext, ub_ext), integrality=integ,
              options=OPTIONS)
    lo = milp(objective, constraints=lower, bounds=Bounds(lb_ext, ub_ext), integrality=integ,
              options=OPTIONS)
    if hi.status != 0 or lo.status != 0:
        raise RuntimeError(f"{hi.message} / {lo.message}")
    return [own, float(objective @ lo.x), float(objective @ hi.x)]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, default=100)
    parser.add_argument("--scenario", type=int, default=4, choices=[2, 3, 4])
    parser.add_argument("--column", type=int, default=0, help="f_ctrl index 0-3")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    b = ref.ref24_matrix()
    wrenches = sample(args.scenario, args.samples, np.random.default_rng(args.seed))
    s = ref.MilpSettings(f_ctrl=F_CTRL[args.column], f_pwm=5 / 0.015)
    rows = np.array([band_range(b, t, s) for t in wrenches])
    mean, se = rows.mean(axis=0), rows.std(axis=0, ddof=1) / np.sqrt(len(rows))
    table = {2: "B.10", 3: "B.24", 4: "B.38"}[args.scenario]
    thesis = json.load(open(ROOT / "tests" / "data" / "thesis_tables.json"))["tables"][table]
    print(f"scenario {args.scenario}, {len(rows)} wrenches, f_ctrl = {F_CTRL[args.column]:.2f} Hz, "
          f"f_pwm = 333 Hz: MILP2 thrust in the band [0, u_disc] cut after assignment "
          f"({table}, corrected thrust) [N], mean (standard error)\n")
    print("| HiGHS' optimum | smallest over the optimal set | largest over the optimal set | thesis |")
    print("|---:|---:|---:|---:|")
    cells = " | ".join(f"{m:.3f} ({e:.3f})" for m, e in zip(mean, se))
    print(f"| {cells} | {thesis['rows']['MILP2'][2 * args.column]:g} |")


if __name__ == "__main__":
    main()
