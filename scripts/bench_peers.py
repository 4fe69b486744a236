"""Peer side of scripts/bench.sh: times HiGHS (highspy, model built once, only row bounds changed
per solve) and daqp on exactly the wrenches tmf was timed on, and prints the side-by-side table.

Inputs (written by bench.sh into one folder): ``<set>.csv`` (geometry-frame wrenches, header
t1..tm), ``B.csv`` (allocation matrix) and ``tmf_<method>_<set>_<mode>.csv`` (tmf's per-solve
times in ns, node counts and objectives from ``examples/bench_solve.rs``).

- LP1 (``lp``): min 1'u s.t. B u = T, 0 <= u <= u_max; HiGHS keeps its basis between solves (its
  own warm start).
- MILPs: the thesis' formulation x = [u, z, y, w] (eqs. 2.15-2.33) built by
  ``tests/python/milp_reference.py``; only the bounds of the wrench rows change; relative gap
  1e-9 (tmf's pruning tolerance), one thread.
- ``qp``: eqs. 2.41-2.42 (H = B^T W B, f = k 1 - B^T W T, 0 <= u <= u_max, the sign rows) by
  daqp. tmf's ``qp_kernel`` rows time one solve of that QP (the active-set kernel); ``qp`` rows
  time the whole allocator (the QP plus the dead-zone re-solves that keep eq. 2.42).
"""

from __future__ import annotations

import csv
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))

from milp_reference import MilpSettings, thesis_formulation  # noqa: E402

U_MAX = 10.0


def stats(values):
    values = np.sort(np.asarray(values, dtype=float))
    if len(values) == 0:
        return float("nan"), float("nan"), float("nan")
    p99 = values[min(len(values) - 1, int(round(0.99 * (len(values) - 1))))]
    return float(np.median(values)), float(p99), float(values[-1])


def tmf_rows(folder: Path, method: str, wrench_set: str, mode: str):
    path = folder / f"tmf_{method}_{wrench_set}_{mode}.csv"
    if not path.exists():
        return None
    with open(path, newline="") as handle:
        rows = list(csv.DictReader(handle))
    return {
        "us": [float(r["ns"]) / 1e3 for r in rows],
        "nodes": [int(r["nodes"]) for r in rows],
        "objective": [float(r["objective"]) for r in rows],
    }


def highs_lp(b: np.ndarray):
    import highspy

    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("threads", 1)
    m, n = b.shape
    inf = highspy.kHighsInf
    h.addVars(n, np.zeros(n), np.full(n, U_MAX))
    h.changeColsCost(n, np.arange(n, dtype=np.int32), np.ones(n))
    for r in range(m):
        h.addRow(0.0, 0.0, n, np.arange(n, dtype=np.int32), b[r])
    _ = inf
    return h


def time_highs_lp(b: np.ndarray, wrenches: np.ndarray):
    h = highs_lp(b)
    m = b.shape[0]
    rows = np.arange(m, dtype=np.int32)
    times, objectives = [], []
    for t in wrenches:
        start = time.perf_counter()
        h.changeRowsBounds(m, rows, t, t)
        h.run()
        times.append((time.perf_counter() - start) * 1e6)
        objectives.append(h.getInfo().objective_function_value)
    return times, objectives


def time_highs_milp(method: str, b: np.ndarray, wrenches: np.ndarray, settings: MilpSettings):
    import highspy

    f, a, rhs, lb, ub, integrality = thesis_formulation(method, b, wrenches[0], settings)
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("threads", 1)
    h.setOptionValue("mip_rel_gap", 1e-9)
    inf = highspy.kHighsInf
    count = len(f)
    h.addVars(count, lb, ub)
    h.changeColsCost(count, np.arange(count, dtype=np.int32), f)
    h.changeColsIntegrality(
        count,
        np.arange(count, dtype=np.int32),
        np.array([highspy.HighsVarType.kInteger if v else highspy.HighsVarType.kContinuous for v in integrality]),
    )
    for r in range(a.shape[0]):
        nz = np.nonzero(a[r])[0].astype(np.int32)
        h.addRow(-inf, rhs[r], len(nz), nz, a[r, nz])
    m = b.shape[0]
    wrench_rows = np.arange(2 * m, dtype=np.int32)
    times, objectives = [], []
    for t in wrenches:
        _, _, rhs_t, _, _, _ = thesis_formulation(method, b, t, settings)
        start = time.perf_counter()
        h.changeRowsBounds(2 * m, wrench_rows, np.full(2 * m, -inf), rhs_t[: 2 * m])
        h.run()
        times.append((time.perf_counter() - start) * 1e6)
        feasible = h.getModelStatus() == highspy.HighsModelStatus.kOptimal
        objectives.append(h.getInfo().objective_function_value if feasible else float("nan"))
    return times, objectives


def time_daqp_qp(b: np.ndarray, wrenches: np.ndarray, k: float = 0.01):
    """daqp on eqs. 2.41-2.42 (W = I): per-solve times [us] and objectives 1/2 |Bu - T|^2 + k 1'u
    (NaN when daqp reports no solution). H = B^T B is singular (rank m): daqp's proximal-point
    iterations (its default) handle it."""
    import daqp
    from ctypes import c_int

    m, n = b.shape
    hessian = b.T @ b
    times, objectives = [], []
    for t in wrenches:
        f = k * np.ones(n) - b.T @ t
        upper = np.concatenate([np.full(n, U_MAX), np.where(t >= 0, t, 0.0)])
        lower = np.concatenate([np.zeros(n), np.where(t >= 0, 0.0, t)])
        sense = np.zeros(n + m, dtype=c_int)
        start = time.perf_counter()
        x, _, exitflag, _ = daqp.solve(hessian, f, b, upper, lower, sense)
        times.append((time.perf_counter() - start) * 1e6)
        if exitflag >= 1:
            r = b @ x - t
            objectives.append(0.5 * r @ r + k * np.sum(x))
        else:
            objectives.append(float("nan"))
    return times, objectives


def fmt(value: float) -> str:
    if value != value:
        return "-"
    if value >= 1000:
        return f"{value / 1000:.2f} ms"
    return f"{value:.2f} us"


def ratio(value: float) -> str:
    return f"{value:.0f}x" if value >= 10 else f"{value:.2f}x"


def main() -> None:
    folder = Path(sys.argv[1])
    peer_counts = {"scenario1": 200, "uniform1": 15, "closed_loop": 100}
    if len(sys.argv) > 2:
        for item in sys.argv[2:]:
            key, value = item.split("=")
            peer_counts[key] = int(value)
    b = np.loadtxt(folder / "B.csv", delimiter=",", ndmin=2)
    settings = MilpSettings(f_ctrl=10.0 / 3.0, f_pwm=1000.0 / 3.0)
    lines = [
        "| method | wrenches | tmf mode | tmf median / p99 / max | nodes median / p99 / max | peer | peer median (n) | ratio of medians | peer median / tmf p99 |",
        "|---|---|---|---:|---:|---|---:|---:|---:|",
    ]
    notes = []
    for wrench_set in ["scenario1", "uniform1", "closed_loop"]:
        wrenches = np.loadtxt(folder / f"{wrench_set}.csv", delimiter=",", skiprows=1, ndmin=2)
        count = min(peer_counts[wrench_set], len(wrenches))
        subset = wrenches[:count]
        peers = {}
        peers["lp"] = ("HiGHS, reused model", time_highs_lp(b, subset)[0])
        for method in ["milp", "milp_band", "milp_tol"]:
            if tmf_rows(folder, method, wrench_set, "cold") or tmf_rows(folder, method, wrench_set, "warm"):
                peers[method] = (
                    "HiGHS, reused model",
                    time_highs_milp(method, b, subset, settings)[0],
                )
        daqp_times, daqp_objectives = time_daqp_qp(b, subset)
        peers["qp"] = ("daqp", daqp_times)
        peers["qp_kernel"] = ("daqp", daqp_times)
        kernel = tmf_rows(folder, "qp_kernel", wrench_set, "cold")
        if kernel is not None:
            ours = np.asarray(kernel["objective"][: len(daqp_objectives)])
            theirs = np.asarray(daqp_objectives)
            ok = np.isfinite(theirs)
            gap = np.abs(ours[ok] - theirs[ok]) / np.maximum(1.0, np.abs(theirs[ok]))
            notes.append(
                f"- {wrench_set}: qp_kernel objective - daqp objective: max {np.max(gap, initial=0):.1e} "
                f"(relative, floor 1), mean of tmf - daqp {np.mean(ours[ok] - theirs[ok]):.1e}, "
                f"daqp without a solution {int(np.sum(~ok))} of {len(theirs)}"
            )
        for method in ["lp", "milp", "milp_band", "milp_tol", "qp", "qp_kernel"]:
            for mode in ["cold", "warm"]:
                rows = tmf_rows(folder, method, wrench_set, mode)
                if rows is None or method not in peers:
                    continue
                median, p99, worst = stats(rows["us"])
                if method.startswith("milp"):
                    nm, n99, nmax = stats(rows["nodes"])
                    nodes = f"{nm:.0f} / {n99:.0f} / {nmax:.0f}"
                else:
                    nodes = "-"
                peer_name, peer_times = peers[method]
                peer_median = stats(peer_times)[0]
                lines.append(
                    f"| `{method}` | {wrench_set} ({len(rows['us'])}) | {mode} | "
                    f"{fmt(median)} / {fmt(p99)} / {fmt(worst)} | {nodes} | {peer_name} | "
                    f"{fmt(peer_median)} ({len(peer_times)}) | {ratio(peer_median / median)} | "
                    f"{ratio(peer_median / p99)} |"
                )
    print("\n".join(lines + [""] + notes))


if __name__ == "__main__":
    main()
