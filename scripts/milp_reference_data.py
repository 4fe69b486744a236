"""Generates tests/data/milp_reference.json: MILP optima by HiGHS (an independent solver) for the
Rust test `tests/milp_reference.rs`, which compares every case (like a golden file).

Three wrench sets of 2,000 each, every one solved for milp, milp_band and milp_tol at the thesis
defaults (u_max 10 N, t_mib 15 ms, f_ctrl 10/3 Hz, f_pwm 1000/3 Hz):

- ``ref24_scenario1``: ref24, body components uniform in +-40 N / N m inside the envelope, drawn
  exactly as ``tmf sweep --scenario 1`` draws them (seed 11);
- ``ref24_uniform1``: ref24, uniform +-1 (scenario 2, small wrenches, seed 12);
- ``canted16_uniform8``: tests/data/canted16.json (16 canted thrusters without antagonistic
  pairs, geometry frame rotated by 20 deg and offset), thrusters 3 and 11 failed, uniform +-8
  inside the envelope of the remaining ones (seed 13).

The wrenches and the allocation matrix come from the Rust side
(``cargo run --release --example bench_solve -- generate ...``, in the allocator's frame), the
optima from the thesis' own formulation x = [u, z, y, w] in ``tests/python/milp_reference.py``
solved by ``scipy.optimize.milp`` (HiGHS, relative gap 1e-10). Regenerate (about an hour on two
cores; the ref24 uniform +-1 set dominates) with

    bash scripts/milp_reference_data.sh

which builds the example, writes the CSV inputs to a temporary folder and runs this script.
"""

from __future__ import annotations

import argparse
import json
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "python"))

from milp_reference import MilpSettings, highs_optimum  # noqa: E402

METHODS = ["milp", "milp_band", "milp_tol"]
SETS = [
    # name, layout (as given to tmf), 1-based failed thrusters
    ("ref24_scenario1", "ref24", []),
    ("ref24_uniform1", "ref24", []),
    ("canted16_uniform8", "tests/data/canted16.json", [3, 11]),
]


def _solve(job):
    method, b, t, settings, available = job
    return highs_optimum(method, b, t, settings, available)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("inputs", type=Path, help="folder with <set>.csv and <layout>_B.csv")
    parser.add_argument("--output-dir", type=Path, default=ROOT / "tests" / "data")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--sets", nargs="*", default=[name for name, _, _ in SETS])
    args = parser.parse_args()
    settings = MilpSettings(f_ctrl=10.0 / 3.0, f_pwm=1000.0 / 3.0)
    for name, layout, failed in SETS:
        if name not in args.sets:
            continue
        stem = name.split("_")[0]
        b = np.loadtxt(args.inputs / f"{stem}_B.csv", delimiter=",", ndmin=2)
        wrenches = np.loadtxt(args.inputs / f"{name}.csv", delimiter=",", skiprows=1, ndmin=2)
        available = np.ones(b.shape[1], dtype=bool)
        available[[i - 1 for i in failed]] = False
        entry = {
            "generator": "scripts/milp_reference_data.py (HiGHS via scipy.optimize.milp, gap 1e-10)",
            "settings": {"u_max": 10.0, "t_mib": 0.015, "f_ctrl": 10.0 / 3.0, "f_pwm": 1000.0 / 3.0},
            "name": name,
            "layout": layout,
            "failed": failed,
            "matrix": b.tolist(),
            "wrenches": [[float(f"{v:.15g}") for v in t] for t in wrenches],
            "objectives": {},
        }
        output = args.output_dir / f"milp_reference_{name}.json"
        # Methods interleaved per block of wrenches, the file rewritten after every block: an
        # interrupted run leaves a consistent prefix (the Rust test checks what is there).
        for method in METHODS:
            entry["objectives"][method] = []
        done = 0
        if output.exists():  # resume an interrupted run on the same wrenches
            previous = json.loads(output.read_text())
            if previous.get("wrenches") == entry["wrenches"]:
                done = min(len(previous["objectives"][method]) for method in METHODS)
                for method in METHODS:
                    entry["objectives"][method] = previous["objectives"][method][:done]
        block = 100
        with ProcessPoolExecutor(max_workers=args.workers) as pool:
            for start in range(done, len(wrenches), block):
                for method in METHODS:
                    jobs = [(method, b, t, settings, available) for t in wrenches[start : start + block]]
                    optima = list(pool.map(_solve, jobs, chunksize=5))
                    entry["objectives"][method] += [
                        None if v is None else float(f"{v:.13g}") for v in optima
                    ]
                output.write_text(json.dumps(entry, separators=(",", ":")) + "\n")
                print(f"{name}: {start + block} wrenches", flush=True)
        print(f"wrote {output}")


if __name__ == "__main__":
    main()
