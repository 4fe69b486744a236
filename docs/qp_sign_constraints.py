"""Evidence for the QP rows of the thesis' scenario-4 tables (pure torques, Table B.31 and
friends): the thesis' QP1/QP2 numbers are reproduced by the QP of eq. 2.40 *without* the sign
constraints of eq. 2.42, while with eq. 2.42 (what tmf solves) a pure-torque command can get
no force at all before the dead-zone cut.

For each sampled wrench this solves, with an independent solver (daqp), both
  (a) eq. 2.40:  min 1/2 |B u - T|^2 + k 1^T u,  0 <= u <= u_max
  (b) eqs. 2.41-2.42: the same with 0 <= B_j u <= T_j (T_j >= 0), T_j <= B_j u <= 0 (T_j < 0)
then rounds to 1e-6 N (section 2.5.1), cuts thrusts below u_dead = f_ctrl t_mib u_max to zero
(the assignment step of the static comparison) and averages the sum of absolute force errors
after assignment (Tables B.31 / B.3 / B.17), the torque error and the fuel of the assignment.
The QP's optimal face is not a point (B has rank 6 for 24 thrusters); an interior-point solver
(the thesis: quadprog interior-point-convex; tmf: clarabel) returns a point in its middle. To
approximate that, both problems get the same small proximal term eps/2 |u|^2 (min-norm point of
the optimal face), so only eq. 2.42 differs between (a) and (b).

The layout is ref24 as printed in section 2.5.2 (B_1, d = 0.5 m), written out here from the
thesis rather than read from tmf. Usage (about a minute):

    .venv/bin/python docs/qp_sign_constraints.py [--samples 2000] [--scenario 4]
"""
import argparse
import json

import daqp
import numpy as np
from scipy.optimize import linprog

D = 0.5
B_1_12 = [
    [-1, -1, 1, 1, -1, -1, 1, 1, 0, 0, 0, 0],
    [0, 0, 0, 0, 0, 0, 0, 0, -1, 1, 1, -1],
    [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
    [0, 0, 0, 0, 0, 0, 0, 0, D, -D, -D, D],
    [-D, -D, D, D, D, D, -D, -D, 0, 0, 0, 0],
    [D, -D, D, -D, D, -D, D, -D, -D, D, -D, D],
]
B_13_24 = [
    [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0],
    [-1, 1, 1, -1, 0, 0, 0, 0, 0, 0, 0, 0],
    [0, 0, 0, 0, -1, -1, -1, -1, 1, 1, 1, 1],
    [-D, D, D, -D, -D, D, D, -D, D, -D, -D, D],
    [0, 0, 0, 0, D, D, -D, -D, -D, -D, D, D],
    [-D, D, -D, D, 0, 0, 0, 0, 0, 0, 0, 0],
]
B = np.hstack([np.array(B_1_12, float), np.array(B_13_24, float)])
# Tx of columns 9-12 is printed "0 d -d -d"; it must read "d -d -d d" (r x d of these thrusters;
# the printed row breaks the symmetry B 1 = 0), as in src/geometry.rs.
U_MAX, T_MIB = 10.0, 0.015
F_CTRL = [1 / (60 * T_MIB), 1 / (20 * T_MIB), 1 / (10 * T_MIB), 1 / (5 * T_MIB)]
EPS = 1e-7


def inside_envelope(t):
    res = linprog(np.ones(24), A_eq=B, b_eq=t, bounds=[(0, U_MAX)] * 24, method="highs")
    return res.status == 0


def sample(scenario, n, rng):
    out = []
    while len(out) < n:
        if scenario in (1, 2):
            t = rng.uniform(-1, 1, 6) * (40.0 if scenario == 1 else 1.0)
        else:
            v = rng.normal(size=3)
            v = 10 * v / np.linalg.norm(v)
            t = np.concatenate([v, np.zeros(3)] if scenario == 3 else [np.zeros(3), v])
        if inside_envelope(t):
            out.append(t)
    return out


def solve_qp(t, k, sign_constraints):
    h = B.T @ B + EPS * np.eye(24)
    f = k * np.ones(24) - B.T @ t
    if sign_constraints:
        upper = np.concatenate([np.full(24, U_MAX), np.maximum(t, 0.0)])
        lower = np.concatenate([np.zeros(24), np.minimum(t, 0.0)])
        a = B
    else:
        upper, lower, a = np.full(24, U_MAX), np.zeros(24), np.zeros((0, 24))
    x, _, flag, _ = daqp.solve(h, f, a, upper, lower, primal_tol=1e-9)
    if flag < 1:
        raise RuntimeError(f"daqp exit flag {flag}")
    return np.clip(np.round(x, 6), 0.0, U_MAX)


def solve_qp_highs(t, k):
    """Eqs. 2.41-2.42 with HiGHS' active-set QP, no proximal term: a vertex of the optimal face."""
    import highspy

    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    lp = highspy.HighsLp()
    lp.num_col_, lp.num_row_ = 24, 6
    lp.col_cost_ = k * np.ones(24) - B.T @ t
    lp.col_lower_, lp.col_upper_ = np.zeros(24), np.full(24, U_MAX)
    lp.row_lower_, lp.row_upper_ = np.minimum(t, 0.0), np.maximum(t, 0.0)
    matrix = lp.a_matrix_
    matrix.format_ = highspy.MatrixFormat.kColwise
    starts, index, value = [0], [], []
    for j in range(24):
        for i in range(6):
            if B[i, j] != 0.0:
                index.append(i)
                value.append(B[i, j])
        starts.append(len(index))
    matrix.start_, matrix.index_, matrix.value_ = starts, index, value
    matrix.num_col_, matrix.num_row_ = 24, 6
    h.passModel(lp)
    q = B.T @ B
    q_start, q_index, q_value = [0], [], []
    for j in range(24):
        for i in range(j, 24):
            if q[i, j] != 0.0:
                q_index.append(i)
                q_value.append(q[i, j])
        q_start.append(len(q_index))
    hessian = highspy.HighsHessian()
    hessian.dim_, hessian.format_ = 24, highspy.HessianFormat.kTriangular
    hessian.start_, hessian.index_, hessian.value_ = q_start, q_index, q_value
    h.passHessian(hessian)
    h.run()
    x = np.array(h.getSolution().col_value)
    return np.clip(np.round(x, 6), 0.0, U_MAX)


def measures(t, u, u_dead):
    """Force and torque error after the dead-zone cut, fuel and count of the cut assignment."""
    cut = np.where(u < u_dead, 0.0, u)
    e = np.abs(t - B @ cut)
    return e[:3].sum(), e[3:].sum(), cut.sum(), int((cut > 1e-9).sum())


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--scenario", type=int, default=4, choices=[2, 3, 4])
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--json")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    wrenches = sample(args.scenario, args.samples, rng)
    thesis = json.load(open("tests/data/thesis_tables.json"))["tables"]
    first = {2: 3, 3: 17, 4: 31}[args.scenario]
    tables = {"force": f"B.{first}", "torque": f"B.{first + 2}", "fuel": f"B.{first + 10}",
              "actuated": f"B.{first + 11}"}
    result = []
    print(f"scenario {args.scenario}, {len(wrenches)} wrenches, seed {args.seed}; "
          f"mean (standard error); thesis at f_pwm = 33.3 kHz\n")
    print("| row | f_ctrl [Hz] | measure | eq. 2.40, centre | eq. 2.42, centre "
          "| eq. 2.42, vertex (HiGHS) | thesis |")
    print("|---|---:|---|---:|---:|---:|---:|")
    for label, k in (("QP1", 0.01), ("QP2", 0.001)):
        for column, f_ctrl in enumerate(F_CTRL):
            u_dead = f_ctrl * T_MIB * U_MAX
            rows = {}
            solvers = {
                "eq_2_40": lambda t: solve_qp(t, k, False),
                "eq_2_42": lambda t: solve_qp(t, k, True),
                "eq_2_42_vertex": lambda t: solve_qp_highs(t, k),
            }
            for key, solve in solvers.items():
                values = np.array([measures(t, solve(t), u_dead) for t in wrenches])
                rows[key] = (values.mean(axis=0), values.std(axis=0, ddof=1) / np.sqrt(len(values)))
            for index, name in enumerate(["force", "torque", "fuel", "actuated"]):
                theirs = thesis[tables[name]]["rows"][label][2 * column + 1]
                cells = " | ".join(f"{rows[key][0][index]:.3f} ({rows[key][1][index]:.3f})"
                                   for key in solvers)
                print(f"| {label} | {f_ctrl:.2f} | {name} ({tables[name]}) | {cells} | {theirs:g} |")
                entry = {"label": label, "f_ctrl": f_ctrl, "measure": name,
                         "table": tables[name], "thesis": theirs}
                entry.update({key: [rows[key][0][index], rows[key][1][index]] for key in solvers})
                result.append(entry)
    if args.json:
        json.dump(result, open(args.json, "w"), indent=1)


if __name__ == "__main__":
    main()
