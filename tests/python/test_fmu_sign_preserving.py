"""Issue 9, item 1, through the FMU: outside the envelope (status outside_envelope = 2) the
assignment keeps eq. 2.42 for every commanded body-frame component after dead-zone handling,
0 <= applied_i <= T_i (or T_i <= applied_i <= 0) within 1e-9, on a 14-thruster layout whose
geometry frame is rotated by 20 degrees and offset against the body frame.

`applied = B_body u` is computed here with numpy from the layout's positions and directions (the
frame change of eq. 2.4 and the moment shift to the centre of mass), not by tmf."""

from __future__ import annotations

import json
import math
from pathlib import Path

import fmpy
import numpy as np
import pytest

from fmu_support import F_CTRL, Fmu, build_fmu

T_CTRL = 1.0 / F_CTRL
U_DEAD = F_CTRL * 0.015 * 10.0


def rotation(axis, angle):
    k = np.asarray(axis, float) / np.linalg.norm(axis)
    skew = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return math.cos(angle) * np.eye(3) + math.sin(angle) * skew + (1 - math.cos(angle)) * np.outer(k, k)


def pairs14() -> dict:
    """Seven lines of action with an antagonistic pair each (as tests/sign_preserving_fallback.rs)."""
    s = 1.0 / math.sqrt(3.0)
    lines = [
        ([0.5, 0, 0], [0, 1, 0]), ([0, 0.5, 0], [0, 0, 1]), ([0, 0, 0.5], [1, 0, 0]),
        ([-0.5, 0.2, 0], [0, 0, 1]), ([0, -0.5, 0.3], [1, 0, 0]), ([0.3, 0, -0.5], [0, 1, 0]),
        ([0.4, 0.4, 0.4], [s, -s, s]),
    ]
    thrusters = []
    for k, (r, d) in enumerate(lines):
        r, d = np.array(r, float), np.array(d, float)
        thrusters.append({"name": f"P{k + 1}a", "position": r.tolist(), "direction": d.tolist()})
        thrusters.append({"name": f"P{k + 1}b", "position": (r + 0.3 * d).tolist(),
                          "direction": (-d).tolist()})
    return {
        "name": "pairs14_rotated",
        "center_of_mass": [0.04, 0.02, -0.06],
        "frame": {"rotation": rotation([1, -2, 0.5], math.radians(20)).tolist(),
                  "body_origin": [0.15, -0.1, 0.07]},
        "thrusters": thrusters,
    }


def body_matrix(layout: dict) -> np.ndarray:
    r_gb = np.array(layout["frame"]["rotation"])
    origin = np.array(layout["frame"]["body_origin"])
    com = np.array(layout["center_of_mass"])
    columns = []
    for t in layout["thrusters"]:
        d = r_gb @ np.array(t["direction"])
        r = r_gb @ (np.array(t["position"]) - origin)
        columns.append(np.concatenate([d, np.cross(r - com, d)]))
    return np.array(columns).T


@pytest.fixture(scope="module")
def pairs_fmu_dir(tmf_built, tmp_path_factory):
    folder = tmp_path_factory.mktemp("pairs14")
    layout = folder / "pairs14.json"
    layout.write_text(json.dumps(pairs14()))
    path = build_fmu(str(layout), folder / "pairs14.fmu")
    target = folder / "unzipped"
    fmpy.extract(str(path), str(target))
    return Path(target)


@pytest.mark.parametrize("allocator", ["lp", "lp_counter", "milp", "milp_tol", "qp"])
def test_outside_the_envelope_the_commanded_signs_hold(pairs_fmu_dir, allocator):
    b_body = body_matrix(pairs14())
    rng = np.random.default_rng(9)
    fmu = Fmu(pairs_fmu_dir).instantiate().initialize(allocator=allocator, modulator="ideal")
    try:
        for k in range(12):
            w = rng.uniform(-1, 1, 6)
            w *= rng.uniform(40, 150) / np.linalg.norm(w)
            if k % 4 == 0:
                w[k % 6] = 0.0
            fmu.set_wrench(w.tolist())
            fmu.step_to((k + 1) * T_CTRL)
            if allocator != "qp":
                assert fmu.get("status") == 2, (allocator, k)
            u = np.array(fmu.thrusters("assigned"))
            assert not np.any((u > 0) & (u < U_DEAD - 1e-12)), u
            applied = b_body @ u
            low, high = np.minimum(w, 0.0), np.maximum(w, 0.0)
            assert np.all(applied >= low - 1e-9) and np.all(applied <= high + 1e-9), \
                (allocator, k, w, applied)
    finally:
        fmu.free()
