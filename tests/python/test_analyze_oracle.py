"""`tmf analyze` on random layouts (rotated and offset frames, centres of mass, axis subsets,
duplicated thrusters) against measures computed here from the thesis' definitions (chapter 3)
with numpy and scipy's HiGHS, independently of the Rust code:

- the command-frame matrix: body columns `[R d; R ((r - p) x d) - c x R d]`;
- I_c: LP 3.6 (max d, B u = 0, d <= u_i, -1 <= u <= 1); I_m: singular values (eq. 3.8);
- I_b: eq. 3.10 in closed form (u_max times the positive / negative row sums);
- I_r: every failure combination with its own LP 3.6 (section 3.3.5);
- I_T_min / I_T_max: LP 3.12 along the reported wrench gives the reported distance;
- I_v_exact: Shephard's zonotope volume.
"""

from __future__ import annotations

import itertools
import json
import math
import subprocess

import numpy as np
import pytest
from scipy.optimize import linprog

from fmu_support import TMF

AXES = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"]
U_MAX = 10.0


def random_rotation(rng):
    q, r = np.linalg.qr(rng.standard_normal((3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] *= -1
    return q


def random_layout(seed, n, frame=False, com=False, axes=None, duplicates=0):
    rng = np.random.default_rng(seed)
    thrusters = []
    for i in range(n):
        d = rng.standard_normal(3)
        thrusters.append({"name": f"T{i}", "position": list(rng.uniform(-1, 1, 3)),
                          "direction": list(d / np.linalg.norm(d))})
    for k in range(duplicates):
        thrusters.append(dict(thrusters[k], name=f"D{k}"))
    layout = {"name": f"random{seed}", "thrusters": thrusters}
    if frame:
        layout["frame"] = {"rotation": random_rotation(rng).tolist(),
                           "body_origin": list(rng.uniform(-2, 2, 3))}
    if com:
        layout["center_of_mass"] = list(rng.uniform(-0.5, 0.5, 3))
    if axes:
        layout["axes"] = axes
    return layout


def command_matrix(layout):
    """6 x n body-frame columns about the centre of mass, and the controlled rows."""
    frame = layout.get("frame", {})
    rotation = np.array(frame.get("rotation", np.eye(3)), float)
    origin = np.array(frame.get("body_origin", [0, 0, 0]), float)
    com = np.array(layout.get("center_of_mass", [0, 0, 0]), float)
    columns = []
    for t in layout["thrusters"]:
        r, d = np.array(t["position"]), np.array(t["direction"])
        force = rotation @ d
        torque = rotation @ np.cross(r - origin, d) - np.cross(com, force)
        columns.append(np.concatenate([force, torque]))
    full = np.array(columns).T
    axes = sorted(AXES.index(a) for a in layout["axes"]) if "axes" in layout else list(range(6))
    return full, full[axes]


def form_closure_index(b):
    m, n = b.shape
    c = np.zeros(n + 1)
    c[-1] = -1
    result = linprog(c, A_ub=np.hstack([-np.eye(n), np.ones((n, 1))]), b_ub=np.zeros(n),
                     A_eq=np.hstack([b, np.zeros((m, 1))]), b_eq=np.zeros(m),
                     bounds=[(-1, 1)] * n + [(0, None)], method="highs")
    assert result.status == 0
    return -result.fun


def has_closure(b):
    m, n = b.shape
    return n > m and np.linalg.matrix_rank(b) == m and form_closure_index(b) > 1e-7


def redundancy(b):
    n = b.shape[1]
    if not has_closure(b):
        return None
    for k in range(1, n + 1):
        combos = list(itertools.combinations(range(n), k))
        failing = sum(not has_closure(np.delete(b, list(c), axis=1)) for c in combos)
        if failing:
            return (k - 1) + (len(combos) - failing) / len(combos)


def distance(b, direction):
    m, n = b.shape
    c = np.zeros(n + 1)
    c[-1] = -1
    result = linprog(c, A_eq=np.hstack([b, -np.reshape(direction, (-1, 1))]), b_eq=np.zeros(m),
                     bounds=[(0, U_MAX)] * n + [(0, None)], method="highs")
    assert result.status == 0
    return -result.fun


def shephard_volume(b):
    m, n = b.shape
    return U_MAX ** m * sum(abs(np.linalg.det(b[:, list(s)]))
                            for s in itertools.combinations(range(n), m))


def analyze(layout, tmp_path):
    path, out = tmp_path / "layout.json", tmp_path / "out.json"
    path.write_text(json.dumps(layout))
    run = subprocess.run([str(TMF), "analyze", "--layout", str(path), "--samples", "200",
                          "--json", str(out)], capture_output=True, text=True)
    assert run.returncode == 0, run.stderr
    document = json.loads(out.read_text())
    assert list(document) == [layout["name"]]
    return document[layout["name"]]


CASES = {
    "plain12": dict(n=12),
    "plain18": dict(n=18),
    "frame_com16": dict(n=16, frame=True, com=True),
    "frame14": dict(n=14, frame=True),
    "torques6": dict(n=6, com=True, axes=["Tx", "Ty", "Tz"]),
    "planar5": dict(n=5, frame=True, axes=["Fx", "Fy", "Tz"]),
    "duplicates13": dict(n=10, duplicates=3),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_measures_match_the_thesis_definitions(case, tmf_built, tmp_path):
    seed = sorted(CASES).index(case) + 40
    layout = random_layout(seed, **CASES[case])
    full, b = command_matrix(layout)
    report = analyze(layout, tmp_path)
    full_rank = np.linalg.matrix_rank(b) == b.shape[0]
    assert report["I_c"] == pytest.approx(form_closure_index(b) if full_rank else 0, abs=1e-6)
    sigma = np.linalg.svd(b, compute_uv=False)
    assert report["I_m"] == pytest.approx(sigma.min() / sigma.max(), rel=1e-9)
    assert report["I_b_Tmax"] == pytest.approx(U_MAX * full.clip(min=0).sum(axis=1), abs=1e-7)
    assert report["I_b_Tmin"] == pytest.approx(U_MAX * full.clip(max=0).sum(axis=1), abs=1e-7)
    expected = redundancy(b)
    assert (report["I_r"] is None) == (expected is None)
    if expected is not None:
        assert report["I_r"] == pytest.approx(expected, abs=1e-12)
    assert report["I_v_exact"] == pytest.approx(shephard_volume(b), rel=1e-9)
    for symbol, key in [("I_T_max", "I_d_max"), ("I_T_min", "I_d_min")]:
        wrench = np.array(report[symbol])
        if np.linalg.norm(wrench) > 1e-9:
            assert distance(b, wrench / np.linalg.norm(wrench)) == pytest.approx(
                report[key], rel=1e-6, abs=1e-9)
    assert report["I_d_min"] >= report["I_d_min_exact"] - 1e-9
    assert math.isfinite(report["I_d_avg"])
