"""Evidence for LP1/LP2 cells that differ from the thesis in scenario 2 (small wrenches, e.g.
Table B.3 LP1 at 3.33 Hz: tmf 0.78 vs thesis 0.744): LP1 (eq. 2.12) is degenerate on ref24,
its optimal face holds many vertices of the same fuel, and the dead-zone cut that follows
(thrusts below u_dead = f_ctrl t_mib u_max become 0) makes the error after assignment depend on
which optimal vertex a simplex returns. This solves the same LPs with HiGHS (scipy's `highs-ds`
dual simplex and `highs-ipm` with crossover) for the thesis' column order and for random
permutations of the thrusters (which only changes the simplex's tie-breaking), and prints the
spread of the table cells over these equally optimal choices next to the thesis' values.

The layout is ref24 as printed in section 2.5.2 (the Tx typo of columns 9-12 fixed as in
src/geometry.rs), written out from the thesis, not read from tmf. Usage (a minute or two):

    .venv/bin/python docs/lp_vertex_choice.py [--samples 2000] [--scenario 2] [--json out.json]
"""
import argparse
import json

import numpy as np
from scipy.optimize import linprog

from qp_sign_constraints import B, F_CTRL, T_MIB, U_MAX, sample


def lp1(t, order, method):
    res = linprog(np.ones(24), A_eq=B[:, order], b_eq=t, bounds=[(0, U_MAX)] * 24, method=method)
    if res.status != 0:
        raise RuntimeError(res.message)
    u = np.empty(24)
    u[order] = np.round(res.x, 6)
    return u


def cells(t, u, f_ctrl):
    """Force error (B.3), torque error (B.5) after the cut, fuel before the cut (B.13's LP)."""
    u_dead = f_ctrl * T_MIB * U_MAX
    lp2 = np.where(u < u_dead / 2, 0.0, np.maximum(u, u_dead) * (u >= u_dead / 2))
    cut = np.where(u < u_dead, 0.0, u)
    e1, e2 = np.abs(t - B @ cut), np.abs(t - B @ lp2)
    return [e1[:3].sum(), e1[3:].sum(), e2[:3].sum(), e2[3:].sum(), int((cut > 0).sum())]


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--samples", type=int, default=2000)
    parser.add_argument("--scenario", type=int, default=2, choices=[2, 3, 4])
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--permutations", type=int, default=4)
    parser.add_argument("--json")
    parser.add_argument("--icosahedron", type=int, default=0,
                        help="scenarios 3/4: use the vertices of the k-fold subdivided icosahedron "
                             "(the thesis' sampling) instead of uniform random directions")
    args = parser.parse_args()
    rng = np.random.default_rng(args.seed)
    if args.icosahedron:
        from relative_error_tail import icosahedron_vertices
        v = 10 * icosahedron_vertices(args.icosahedron)
        zeros = np.zeros_like(v)
        wrenches = list(np.hstack([v, zeros] if args.scenario == 3 else [zeros, v]))
    else:
        wrenches = sample(args.scenario, args.samples, rng)
    identity = np.arange(24)
    choices = [("highs-ds, thesis order", identity, "highs-ds"),
               ("highs-ipm + crossover", identity, "highs-ipm"),
               ("highs-ds, reversed order", identity[::-1].copy(), "highs-ds")]
    for k in range(args.permutations):
        choices.append((f"highs-ds, permutation {k + 1}", rng.permutation(24), "highs-ds"))
    thesis = json.load(open("tests/data/thesis_tables.json"))["tables"]
    first = {2: 3, 3: 17, 4: 31}[args.scenario]
    names = [("LP1 force", f"B.{first}", "LP1"), ("LP1 torque", f"B.{first + 2}", "LP1"),
             ("LP2 force", f"B.{first}", "LP2"), ("LP2 torque", f"B.{first + 2}", "LP2"),
             ("LP1 actuated", f"B.{first + 11}", "LP1")]
    solutions = {name: [lp1(t, order, method) for t in wrenches] for name, order, method in choices}
    out = []
    how = f"icosahedron k = {args.icosahedron}" if args.icosahedron else f"seed {args.seed}"
    print(f"scenario {args.scenario}, {len(wrenches)} wrenches, {how}; "
          "cells after the dead-zone cut; thesis at f_pwm = 33.3 kHz\n")
    print("| f_ctrl [Hz] | cell | " + " | ".join(name for name, _, _ in choices) +
          " | spread (min-max) | 3 SE | thesis |")
    print("|---:|---|" + "---:|" * (len(choices) + 3))
    for column, f_ctrl in enumerate(F_CTRL):
        means = []
        ses = []
        for name, _, _ in choices:
            values = np.array([cells(t, u, f_ctrl) for t, u in zip(wrenches, solutions[name])])
            means.append(values.mean(axis=0))
            ses.append(values.std(axis=0, ddof=1) / np.sqrt(len(values)))
        means, ses = np.array(means), np.array(ses)
        for index, (cell, table, label) in enumerate(names):
            theirs = thesis[table]["rows"][label][2 * column + 1]
            row = " | ".join(f"{m:.3f}" for m in means[:, index])
            lo, hi = means[:, index].min(), means[:, index].max()
            print(f"| {f_ctrl:.2f} | {cell} ({table}) | {row} | {lo:.3f}-{hi:.3f} | "
                  f"{3 * ses[:, index].max():.3f} | {theirs:g} |")
            out.append({"f_ctrl": f_ctrl, "cell": cell, "table": table, "thesis": theirs,
                        "means": dict(zip([c[0] for c in choices], means[:, index].tolist()))})
    if args.json:
        json.dump(out, open(args.json, "w"), indent=1)


if __name__ == "__main__":
    main()
