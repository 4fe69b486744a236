#!/usr/bin/env python3
"""Reference vectors of Basilisk's thrForceMapping module for tmf's `thr_force_mapping` (issue 12).

Runs the real module (`pip install bsk==2.12.1`; Basilisk is not a tmf requirement, CI only
reads the committed vectors) on the layouts and cases below and writes

    tests/data/thr_force_mapping/rcs8.json        8-thruster RCS layout of the module's unit test
    tests/data/thr_force_mapping/dv6.json         6-thruster DV layout of the module's unit test
    tests/data/thr_force_mapping/dv6_canted.json  the DV layout canted by 1 deg (weak Tz)
    tests/data/thr_force_mapping/cases.csv        one case per row: settings, request, thrForce
    tests/data/thr_force_mapping/random_layouts.json  random layouts of 4-36 thrusters with their
                                                  cases and thrForce (random_layout_case)

`tests/thr_force_mapping.rs` feeds every case through tmf (layout file -> Geometry ->
allocator) and compares every thrust to 1e-9 N. Groups of cases:

- `unit_test`: the grid of the module's own unit test (test_thrForceMapping.py: DV/RCS, centre
  of mass offset, dropped thrusters with the second loop, 1-3 control axes, saturation with
  angErrThresh 0 and 10 deg; epsilon 0.0005);
- `random`: random settings on all layouts (body-axis and rotated control axes, 1-3 axes, second
  loop on and off, angErrThresh 0 / 10 deg / 40 deg / 4 rad, offset centre of mass, saturating
  requests, unavailable thrusters, on- and off-pulsing);
- `near_singular`: control axes tilted towards the DV thrust axis and epsilon around
  det([CD][CD]^T), on both sides of the guard (cases within 1 % of it are skipped);
- `symmetric`: centres of mass on a symmetry axis of the layout and requests along body axes,
  with the second loop, where forces that are equal in exact arithmetic meet the discontinuous
  steps (the minimum, the sign test of the second loop, the saturation angle);
- `com_rounding`: centres of mass off the symmetry axes with epsilon 0, where torque arms that
  round differently from the module's `(r - c) x g` give other forces.

tmf passes the method only the torque components the layout controls (`axes`); the generator
zeroes the others before calling the module (DV layouts cannot control Tz), except in the
`unit_test` group, which keeps the unit test's request (its Tz only matters with 3 control axes,
where the determinant guard zeroes every force anyway).

Usage: .venv/bin/python scripts/basilisk_reference.py [--out DIR]
"""

from __future__ import annotations

import argparse
import csv
import json
import math
from pathlib import Path

import numpy as np

from Basilisk.architecture import messaging
from Basilisk.fswAlgorithms import thrForceMapping

ROOT = Path(__file__).resolve().parents[1]
MAX_THRUSTERS = 8
#: Cases of random_layouts.json (4-36 thrusters each).
RANDOM_LAYOUT_CASES = 200
D2R = math.pi / 180.0

RCS8_POSITIONS = [
    [-0.86360, -0.82550, 1.79070],
    [-0.82550, -0.86360, 1.79070],
    [0.82550, 0.86360, 1.79070],
    [0.86360, 0.82550, 1.79070],
    [-0.86360, -0.82550, -1.79070],
    [-0.82550, -0.86360, -1.79070],
    [0.82550, 0.86360, -1.79070],
    [0.86360, 0.82550, -1.79070],
]
RCS8_DIRECTIONS = [
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, -1.0, 0.0],
    [-1.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.0, -1.0, 0.0],
    [-1.0, 0.0, 0.0],
]
DV6_POSITIONS = [
    [0, 0.413, -0.1671],
    [0, -0.413, -0.1671],
    [0.35766849176297305, 0.20650000000000013, -0.1671],
    [0.3576684917629732, -0.20649999999999988, -0.1671],
    [-0.35766849176297333, 0.20649999999999968, -0.1671],
    [-0.35766849176297305, -0.20650000000000018, -0.1671],
]
CANT = 1.0 * D2R


def canted_directions() -> list[list[float]]:
    """DV thrust axes tilted by CANT towards the tangent, alternating, so all-on gives no Tz."""
    directions = []
    for i, r in enumerate(DV6_POSITIONS):
        tangent = np.array([-r[1], r[0], 0.0]) / math.hypot(r[0], r[1])
        sign = 1.0 if i % 2 == 0 else -1.0
        d = math.cos(CANT) * np.array([0.0, 0.0, 1.0]) + sign * math.sin(CANT) * tangent
        directions.append([float(v) for v in d / np.linalg.norm(d)])
    return directions


LAYOUTS = {
    "rcs8": {
        "description": "8-thruster RCS layout of Basilisk's thrForceMapping unit test",
        "axes": ["Tx", "Ty", "Tz"],
        "positions": RCS8_POSITIONS,
        "directions": RCS8_DIRECTIONS,
    },
    "dv6": {
        "description": "6-thruster DV layout of Basilisk's thrForceMapping unit test (all +z)",
        "axes": ["Fz", "Tx", "Ty"],
        "positions": DV6_POSITIONS,
        "directions": [[0.0, 0.0, 1.0]] * 6,
    },
    "dv6_canted": {
        "description": "The DV layout with its thrust axes canted by 1 deg (weak Tz authority)",
        "axes": ["Fz", "Tx", "Ty", "Tz"],
        "positions": DV6_POSITIONS,
        "directions": canted_directions(),
    },
}
TORQUE_AXES = ["Tx", "Ty", "Tz"]


def layout_json(name: str) -> dict:
    spec = LAYOUTS[name]
    return {
        "name": name,
        "description": spec["description"],
        "axes": spec["axes"],
        "thrusters": [
            {"name": f"T{i + 1}", "position": list(map(float, r)), "direction": list(map(float, g))}
            for i, (r, g) in enumerate(zip(spec["positions"], spec["directions"]))
        ],
    }


def run_module(layout: str, case: dict) -> tuple[list[float], float]:
    """thrForce (length n, zero for unavailable thrusters) and outTorqAngErr of the real module."""
    spec = LAYOUTS[layout]
    return run_module_on(spec["positions"], spec["directions"], case)


def run_module_on(positions, directions, case: dict) -> tuple[list[float], float]:
    """run_module for body-frame thruster positions and directions given as lists."""
    spec = {"positions": positions, "directions": directions}
    n = len(spec["positions"])
    installed = [i for i in range(n) if case["available"][i]]
    module = thrForceMapping.thrForceMapping()
    module.ModelTag = "thrForceMapping"
    module.SelfInit()
    module.controlAxes_B = [float(v) for row in case["control_axes"] for v in row]
    module.thrForceSign = int(case["thr_force_sign"])
    module.use2ndLoop = int(case["use_2nd_loop"])
    module.angErrThresh = float(case["ang_err_thresh"])
    module.epsilon = float(case["epsilon"])

    config = messaging.THRArrayConfigMsgPayload()
    for k, i in enumerate(installed):
        thruster = messaging.THRConfigMsgPayload()
        thruster.rThrust_B = list(map(float, spec["positions"][i]))
        thruster.tHatThrust_B = list(map(float, spec["directions"][i]))
        thruster.maxThrust = float(case["f_max"])
        messaging.ThrustConfigArray_setitem(config.thrusters, k, thruster)
    config.numThrusters = len(installed)
    vehicle = messaging.VehicleConfigMsgPayload()
    vehicle.CoM_B = list(map(float, case["com"]))
    torque = messaging.CmdTorqueBodyMsgPayload()
    torque.torqueRequestBody = list(map(float, case["torque"]))
    # Keep the message objects alive until the update has run.
    messages = (
        messaging.THRArrayConfigMsg().write(config),
        messaging.VehicleConfigMsg().write(vehicle),
        messaging.CmdTorqueBodyMsg().write(torque),
    )
    module.thrConfigInMsg.subscribeTo(messages[0])
    module.vehConfigInMsg.subscribeTo(messages[1])
    module.cmdTorqueInMsg.subscribeTo(messages[2])
    module.Reset(0)
    module.UpdateState(0)
    packed = module.thrForceCmdOutMsg.read().thrForce
    thr_force = [0.0] * n
    for k, i in enumerate(installed):
        thr_force[i] = float(packed[k])
    return thr_force, float(module.outTorqAngErr)


def axes_matrix(rows) -> list[list[float]]:
    """The 3 x 3 [C]: the given rows, then zero rows."""
    rows = [list(map(float, r)) for r in rows]
    return rows + [[0.0, 0.0, 0.0]] * (3 - len(rows))


def unit_test_cases() -> list[dict]:
    """test_thrForceMapping.py's parametrisation."""
    cases = []
    for dv in (True, False):
        for com_offset, drop, use_2nd_loop in [(False, 0, False), (False, 1, True),
                                                (False, 2, True), (True, 0, False)]:
            for n_axes in (1, 2, 3):
                for saturate in (0, 1, 2):
                    layout = "dv6" if dv else "rcs8"
                    n = 6 if dv else 8
                    cases.append({
                        "group": "unit_test",
                        "layout": layout,
                        "f_max": 10.0 if dv else 0.95,
                        "com": [0.03, 0.001, 0.02] if com_offset else [0.0, 0.0, 0.0],
                        "control_axes": axes_matrix(np.eye(3)[:n_axes]),
                        "thr_force_sign": -1 if dv else 1,
                        "use_2nd_loop": use_2nd_loop,
                        "ang_err_thresh": 10.0 * D2R if saturate == 2 else 0.0,
                        "epsilon": 0.0005,
                        "torque": [10.0, -5.0, 7.0] if saturate else [1.0, -0.5, 0.7],
                        "available": [i < n - drop for i in range(n)],
                    })
    return cases


def controlled_torque(layout: str, torque) -> list[float]:
    axes = LAYOUTS[layout]["axes"]
    return [float(t) if name in axes else 0.0 for t, name in zip(torque, TORQUE_AXES)]


def random_axes(rng, n_axes: int, rotated: bool) -> list[list[float]]:
    if rotated:
        q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        return axes_matrix(q[:n_axes])
    order = rng.permutation(3)[:n_axes]
    return axes_matrix(np.eye(3)[order])


def random_cases(rng, layout: str, sign: int, count: int) -> list[dict]:
    n = len(LAYOUTS[layout]["positions"])
    f_max_choices = [0.95, 2.0] if layout == "rcs8" else [10.0, 1.0]
    cases = []
    for _ in range(count):
        n_axes = int(rng.integers(1, 4))
        if layout.startswith("dv6") and rng.random() < 0.7:
            n_axes = min(n_axes, 2)
        f_max = float(rng.choice(f_max_choices))
        direction = rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        # RCS arms are about 1.8 m, DV arms about 0.4 m: "large" requests saturate.
        arm = 1.8 if layout == "rcs8" else 0.4
        magnitude = f_max * arm * (rng.uniform(0.05, 0.8) if rng.random() < 0.5 else rng.uniform(2, 12))
        available = [True] * n
        if rng.random() < 0.3:
            for i in rng.choice(n, size=int(rng.integers(1, 3)), replace=False):
                available[int(i)] = False
        cases.append({
            "group": "random",
            "layout": layout,
            "f_max": f_max,
            "com": [0.0, 0.0, 0.0] if rng.random() < 0.4 else [float(v) for v in rng.normal(scale=0.03, size=3)],
            "control_axes": random_axes(rng, n_axes, rotated=rng.random() < 0.4),
            "thr_force_sign": sign,
            "use_2nd_loop": bool(rng.random() < 0.5),
            "ang_err_thresh": float(rng.choice([0.0, 10.0 * D2R, 40.0 * D2R, 4.0])),
            "epsilon": float(rng.choice([0.0005, 0.000515, 0.0])),
            "torque": controlled_torque(layout, magnitude * direction),
            "available": available,
        })
    return cases


def block_determinant(layout: str, case: dict) -> float:
    """det([CD][CD]^T) over the control axes, all available thrusters (the first loop's guard)."""
    spec = LAYOUTS[layout]
    r = np.array(spec["positions"], float)[np.array(case["available"])]
    g = np.array(spec["directions"], float)[np.array(case["available"])]
    d = np.cross(r - np.array(case["com"]), g).T
    c = np.array([row for row in case["control_axes"] if any(row)])
    c = c / np.linalg.norm(c, axis=1, keepdims=True)
    cd = c @ d
    return float(np.linalg.det(cd @ cd.T))


def near_singular_cases(rng) -> list[dict]:
    cases = []
    base = {
        "group": "near_singular",
        "com": [0.0, 0.0, 0.0],
        "use_2nd_loop": False,
        "ang_err_thresh": 0.0,
    }
    # Axes tilted by delta from the DV thrust axis: det ~ sin^2(delta) |D_x|^2 crosses epsilon.
    for layout in ("dv6", "dv6_canted"):
        for two_axes in (False, True):
            for delta in np.geomspace(1e-4, 0.5, 16):
                axis = [math.sin(delta), 0.0, math.cos(delta)]
                rows = [axis, [0.0, 1.0, 0.0]] if two_axes else [axis]
                torque = rng.normal(size=3) * 2.0
                case = dict(base, layout=layout, f_max=10.0, control_axes=axes_matrix(rows),
                            thr_force_sign=-1, epsilon=0.0005,
                            torque=controlled_torque(layout, torque),
                            available=[True] * 6)
                cases.append(case)
    # Epsilon around the determinant of 3-axis control of the canted DV layout (weak Tz) and of
    # 2-axis control of the DV layout. (Epsilon >= 1 drops every unit control axis; the module
    # then refuses to run: "not setup to control any axes".)
    for layout, n_axes, sign, f_max in (("dv6_canted", 3, -1, 10.0), ("dv6", 2, -1, 10.0),
                                        ("dv6", 1, 1, 10.0)):
        n = len(LAYOUTS[layout]["positions"])
        probe = dict(base, layout=layout, control_axes=axes_matrix(np.eye(3)[:n_axes]),
                     available=[True] * n)
        det = block_determinant(layout, probe)
        for factor in (0.1, 0.5, 0.9, 1.1, 2.0, 10.0):
            torque = rng.normal(size=3) * 0.5
            cases.append(dict(probe, f_max=f_max, thr_force_sign=sign, epsilon=det * factor,
                              torque=controlled_torque(layout, torque)))
    kept = []
    for case in cases:
        det = block_determinant(case["layout"], case)
        if abs(det - case["epsilon"]) > 0.01 * case["epsilon"] and case["epsilon"] < 1.0:
            kept.append(case)
    return kept


def symmetric_cases(rng) -> list[dict]:
    cases = []
    for layout, sign, f_max in (("rcs8", 1, 0.95), ("dv6", -1, 10.0), ("dv6_canted", -1, 10.0)):
        n = len(LAYOUTS[layout]["positions"])
        for _ in range(40):
            n_axes = int(rng.integers(1, 4 if layout != "dv6" else 3))
            torque = np.zeros(3)
            for axis in rng.choice(3, size=int(rng.integers(1, 3)), replace=False):
                torque[axis] = float(rng.choice([-1.0, 1.0]) * rng.choice([0.5, 1.0, 4.0, 20.0]))
            cases.append({
                "group": "symmetric",
                "layout": layout,
                "f_max": f_max,
                "com": [0.0, 0.0, float(rng.choice([0.0, 0.02, -0.1, 0.25]))],
                "control_axes": axes_matrix(np.eye(3)[:n_axes]),
                "thr_force_sign": sign,
                "use_2nd_loop": bool(rng.random() < 0.8),
                "ang_err_thresh": float(rng.choice([0.0, 10.0 * D2R])),
                "epsilon": 0.0005,
                "torque": controlled_torque(layout, torque),
                "available": [True] * n,
            })
    return cases


def com_rounding_cases() -> list[dict]:
    """Centres of mass off the symmetry axes of the unit-test layouts, epsilon 0 or 0.0005.

    Draws 2000 cases and keeps the first 40 and the five (700, 951, 1073, 1114, 1826) where torque
    arms formed as `r x g - c x g` instead of the module's `(r - c) x g` gave other forces (an
    off-pulsing second loop on two thrusters with three control axes: a singular [CD][CD]^T whose
    determinant is rounding noise against epsilon 0, or a torque norm at rounding level).
    """
    rng = np.random.default_rng(1)
    flipped = {700, 951, 1073, 1114, 1826}
    cases = []
    for k in range(2000):
        name = str(rng.choice(["rcs8", "dv6", "dv6_canted"]))
        n = len(LAYOUTS[name]["positions"])
        com = [float(rng.choice([0, 0.01, -0.02, 0.1])) for _ in range(3)]
        rng.random()  # (the probe's choice between the layout's and a run-time centre of mass)
        n_axes = int(rng.integers(1, 4))
        rows = np.eye(3)[rng.permutation(3)[:n_axes]]
        torque = np.zeros(3)
        for a in rng.choice(3, size=int(rng.integers(1, 4)), replace=False):
            torque[a] = float(rng.choice([-1, 1]) * rng.choice([0.5, 1, 4, 20]))
        case = {
            "group": "com_rounding",
            "layout": name,
            "control_axes": axes_matrix(rows),
            "thr_force_sign": int(rng.choice([1, -1])),
            "use_2nd_loop": bool(rng.random() < 0.7),
            "ang_err_thresh": float(rng.choice([0, 0.17])),
            "epsilon": float(rng.choice([0.0, 0.0005])),
            "f_max": float(rng.choice([0.95, 10.0])),
            "com": com,
            "torque": controlled_torque(name, torque),
            "available": [True] * n,
        }
        if rng.random() < 0.3:
            case["available"][int(rng.integers(n))] = False
        if k < 40 or k in flipped:
            cases.append(case)
    return cases


def body_vector(rotation, v) -> list[float]:
    """R v with the sums in index order, as tmf (nalgebra) forms the body-frame vectors."""
    return [(rotation[i][0] * v[0] + rotation[i][1] * v[1]) + rotation[i][2] * v[2] for i in range(3)]


def random_orthonormal(rng) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] *= -1
    return q


def random_layout_case(rng) -> dict | None:
    """A random layout of 4-36 thrusters (Basilisk's MAX_EFF_CNT is 36) and random settings.

    Kinds: random positions and directions, antagonistic pairs, all thrust axes parallel (DV-like,
    no torque about them) and all thrusters on one line through the origin (no torque about it);
    the last two declare only the torque axes they can produce. Layouts in a rotated and shifted
    geometry frame (Basilisk gets the body-frame vectors R (r - p), R g), centres of mass in the
    layout or moved at run time, 1-3 body or rotated control axes, both signs, the second loop,
    angErrThresh 0 to 4 rad, epsilon 0 to 0.5, unavailable thrusters, torques 0 to 1e8 F_max.
    None when the layout is rank-deficient over its declared axes (tmf refuses such a layout).
    """
    kind = str(rng.choice(["random", "random", "pairs", "parallel", "on_axis"]))
    n = int(rng.integers(4, 37))
    if kind == "pairs":
        n = min(n + n % 2, 36)
    positions, directions = [], []
    for i in range(n):
        if kind == "random" or (kind == "pairs" and i % 2 == 0):
            r = rng.normal(size=3) * float(rng.choice([0.3, 1.0, 3.0]))
            g = rng.normal(size=3)
        elif kind == "pairs":
            r, g = -positions[-1], -directions[-1]
        elif kind == "parallel":
            r, g = np.array([rng.normal(), rng.normal(), -0.2]), np.array([0.0, 0.0, 1.0])
        else:
            r, g = np.array([0.0, 0.0, rng.normal()]), rng.normal(size=3)
        positions.append(np.array(r, float))
        directions.append(np.array(g, float) / np.linalg.norm(g))
    rotation, origin = np.eye(3), np.zeros(3)
    layout = {"name": f"random_{kind}", "axes": ["Tx", "Ty", "Tz"]}
    if rng.random() < 0.4:
        rotation, origin = random_orthonormal(rng), rng.normal(size=3) * 0.2
        layout["frame"] = {"rotation": rotation.tolist(), "body_origin": origin.tolist()}
    layout["thrusters"] = [
        {"name": f"T{i + 1}", "position": r.tolist(), "direction": g.tolist()}
        for i, (r, g) in enumerate(zip(positions, directions))
    ]
    r_body = [body_vector(rotation, [float(r[k] - origin[k]) for k in range(3)]) for r in positions]
    g_body = [body_vector(rotation, [float(v) for v in g]) for g in directions]
    arms = np.array([np.cross(r, g) for r, g in zip(r_body, g_body)]).T
    tolerance = 1e-9 * max(1.0, float(np.abs(np.vstack([np.array(g_body).T, arms])).max()))
    if kind in ("parallel", "on_axis"):
        rows = []
        for k in range(3):
            if np.linalg.matrix_rank(arms[rows + [k], :], tol=tolerance) == len(rows) + 1:
                rows.append(k)
        layout["axes"] = [TORQUE_AXES[k] for k in rows]
    elif n >= 6 and rng.random() < 0.3:
        layout["axes"] = ["Fx", "Fy", "Fz"] + TORQUE_AXES
    full = np.vstack([np.array(g_body).T, arms])
    declared = [["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"].index(a) for a in layout["axes"]]
    if np.linalg.matrix_rank(full[declared, :], tol=tolerance) < len(declared):
        return None
    com = None
    if rng.random() < 0.5:
        com = (rng.normal(size=3) * float(rng.choice([0.01, 0.1]))).tolist()
        if rng.random() < 0.5:
            layout["center_of_mass"] = com
    n_axes = int(rng.integers(1, 4))
    rows = np.eye(3)[rng.permutation(3)[:n_axes]] if rng.random() < 0.5 else random_orthonormal(rng)[:n_axes]
    f_max = float(rng.choice([0.5, 1.0, 10.0]))
    direction = rng.normal(size=3)
    magnitude = float(rng.choice([0.0, 1e-12, 1e-6, 0.1, 1.0, 10.0, 1e3, 1e8])) * f_max
    available = [True] * n
    if rng.random() < 0.4:
        for i in rng.choice(n, size=int(rng.integers(1, max(2, n // 3))), replace=False):
            available[int(i)] = False
    case = {
        "layout": layout,
        "control_axes": axes_matrix(rows),
        "thr_force_sign": int(rng.choice([1, 1, -1])),
        "use_2nd_loop": bool(rng.random() < 0.5),
        "ang_err_thresh": float(rng.choice([0.0, 10 * D2R, 40 * D2R, math.pi / 2, 2.0, math.pi, 4.0])),
        "epsilon": float(rng.choice([0.0, 1e-12, 0.0005, 0.000515, 0.01, 0.5])),
        "f_max": f_max,
        "com": com if com is not None else [0.0, 0.0, 0.0],
        "com_at_run_time": com is not None and "center_of_mass" not in layout,
        "torque": [float(v) if a in layout["axes"] else 0.0
                   for v, a in zip(magnitude * direction / np.linalg.norm(direction), TORQUE_AXES)],
        "available": available,
    }
    case["thr_force"], case["torque_angle_error"] = run_module_on(r_body, g_body, case)
    return case


def random_layout_cases(count: int) -> list[dict]:
    rng = np.random.default_rng(36)
    cases = []
    while len(cases) < count:
        case = random_layout_case(rng)
        if case is not None:
            cases.append(case)
    return cases


def fmt(x: float) -> str:
    return repr(float(x))


def write_outputs(out: Path, cases: list[dict]) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for name in LAYOUTS:
        (out / f"{name}.json").write_text(json.dumps(layout_json(name), indent=2) + "\n")
    header = (["id", "group", "layout", "f_max", "com_x", "com_y", "com_z"]
              + [f"c{j}{k}" for j in range(1, 4) for k in range(1, 4)]
              + ["thr_force_sign", "use_2nd_loop", "ang_err_thresh", "epsilon",
                 "torque_x", "torque_y", "torque_z", "available"]
              + [f"thr_force_{i}" for i in range(1, MAX_THRUSTERS + 1)]
              + ["torque_angle_error"])
    with open(out / "cases.csv", "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(header)
        for k, case in enumerate(cases):
            n = len(case["available"])
            thr_force = case["thr_force"] + [None] * (MAX_THRUSTERS - n)
            w.writerow([k, case["group"], case["layout"], fmt(case["f_max"])]
                       + [fmt(v) for v in case["com"]]
                       + [fmt(v) for row in case["control_axes"] for v in row]
                       + [case["thr_force_sign"], int(case["use_2nd_loop"]),
                          fmt(case["ang_err_thresh"]), fmt(case["epsilon"])]
                       + [fmt(v) for v in case["torque"]]
                       + ["".join("1" if a else "0" for a in case["available"])]
                       + ["" if v is None else fmt(v) for v in thr_force]
                       + [fmt(case["torque_angle_error"])])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=ROOT / "tests" / "data" / "thr_force_mapping")
    args = parser.parse_args()
    rng = np.random.default_rng(12)
    cases = unit_test_cases()
    cases += random_cases(rng, "rcs8", +1, 320)
    cases += random_cases(rng, "dv6", -1, 200)
    cases += random_cases(rng, "dv6_canted", -1, 60)
    cases += random_cases(rng, "rcs8", -1, 20)
    cases += random_cases(rng, "dv6", +1, 20)
    cases += near_singular_cases(rng)
    cases += symmetric_cases(rng)
    cases += com_rounding_cases()
    for case in cases:
        case["thr_force"], case["torque_angle_error"] = run_module(case["layout"], case)
    write_outputs(args.out, cases)
    groups = {g: sum(c["group"] == g for c in cases)
              for g in ("unit_test", "random", "near_singular", "symmetric", "com_rounding")}
    print(f"{len(cases)} cases {groups} -> {args.out}")
    layouts = random_layout_cases(RANDOM_LAYOUT_CASES)
    with open(args.out / "random_layouts.json", "w") as f:
        json.dump(layouts, f, separators=(",", ":"))
        f.write("\n")
    print(f"{len(layouts)} random-layout cases -> {args.out / 'random_layouts.json'}")


if __name__ == "__main__":
    main()
