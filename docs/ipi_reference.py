"""An independent implementation of the thesis' Algorithm 1 (adapted iterative pseudoinverse,
IPI) with numpy, for the IPI cells of scenario 1 (Tables 2.1, 2.5, 2.7: tmf's IPI is below
the thesis by 5-10 %). It runs Algorithm 1 line by line (MATLAB's `pinv` default tolerance,
columns zeroed for thrusters above u_max first, below 0 only when none is above), then clips to
[0, u_max] and cuts thrusts below u_dead (the assignment step of section 2.5.3), and prints the
error after assignment, its standard deviation, the overactuation after assignment and the
fuel, with standard errors, next to the thesis.

Two readings of line 19 are compared: `B_clip == 0` checked after the bound flags of the same
iteration (as printed) and the loop also stopping when an iteration zeroes no column (it cannot
change afterwards). Usage (a few seconds per 10,000 wrenches):

    .venv/bin/python docs/ipi_reference.py [--samples 20000] [--scenario 1] [--column 1]
"""
import argparse
import json

import numpy as np

from qp_sign_constraints import B, F_CTRL, T_MIB, U_MAX, sample


def pinv(matrix):
    """MATLAB's pinv: singular values below max(size) * eps(norm) count as zero."""
    u, s, vt = np.linalg.svd(matrix, full_matrices=False)
    tol = max(matrix.shape) * np.spacing(s.max()) if s.size and s.max() > 0 else 0.0
    inv = np.where(s > tol, 1.0 / np.where(s > tol, s, 1.0), 0.0)
    return (vt.T * inv) @ u.T


def ipi(t, u_max=U_MAX, max_iterations=100):
    """Algorithm 1 of the thesis, returning u_full + u_run."""
    b_clip = B.copy()
    u_full = np.zeros(B.shape[1])
    u_run = np.zeros(B.shape[1])
    for _ in range(max_iterations):
        u_run = pinv(b_clip) @ (t - B @ u_full)
        i_max = u_run > u_max
        b_clip[:, i_max] = 0.0
        u_full[i_max] = u_max
        converged = False
        if not i_max.any():
            i_min = u_run < 0.0
            b_clip[:, i_min] = 0.0
            converged = not i_min.any()
        if not b_clip.any():
            converged = True
        if converged:
            break
    return u_full + u_run


def overactuation(command, applied):
    flipped = command * applied < 0
    return np.where(flipped, np.abs(applied), np.maximum(np.abs(applied) - np.abs(command), 0.0))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, default=20000)
    parser.add_argument("--scenario", type=int, default=1, choices=[1, 2, 3, 4])
    parser.add_argument("--column", type=int, default=1, help="f_ctrl index 0-3 (1 = 3.33 Hz)")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    wrenches = sample(args.scenario, args.samples, rng)
    f_ctrl = F_CTRL[args.column]
    u_dead = f_ctrl * T_MIB * U_MAX
    rows = []
    for t in wrenches:
        u = np.clip(np.round(ipi(t), 6), 0.0, U_MAX)
        u = np.where(u < u_dead, 0.0, u)
        applied = B @ u
        e = np.abs(t - applied)
        over = overactuation(t, applied)
        rows.append([e[:3].sum(), e[3:].sum(), over[:3].sum(), over[3:].sum(), u.sum(),
                     int((u > 0).sum())])
    rows = np.array(rows)
    mean = rows.mean(axis=0)
    se = rows.std(axis=0, ddof=1) / np.sqrt(len(rows))
    std = rows[:, 0].std(ddof=1)
    thesis = json.load(open("tests/data/thesis_tables.json"))["tables"]
    column = 2 * args.column + 1
    names = ["force error (2.1)", "torque error (B.1)", "overactuated force (2.7)",
             "overactuated torque (2.8)", "fuel (2.9)", "actuated (2.11)"]
    tables = ["2.1", "B.1", "2.7", "2.8", "2.9", "2.11"]
    print(f"scenario {args.scenario}, {len(rows)} wrenches, f_ctrl = {f_ctrl:.2f} Hz, IPI after "
          "assignment (= after modulation at 33.3 kHz up to the PWM resolution)\n")
    print("| measure | Algorithm 1 (numpy) | thesis (33.3 kHz) |")
    print("|---|---:|---:|")
    for name, table, m, s in zip(names, tables, mean, se):
        print(f"| {name} | {m:.3f} ({s:.3f}) | {thesis[table]['rows']['IPI'][column]:g} |")
    print(f"| std of force error (2.5) | {std:.3f} ({std / np.sqrt(2 * len(rows)):.3f}) | "
          f"{thesis['2.5']['rows']['IPI'][column]:g} |")


if __name__ == "__main__":
    main()
