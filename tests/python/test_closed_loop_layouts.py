"""The closed loop beyond the nominal ``ref24`` hold: a centre of mass given to the TMF, failed
thrusters, and layouts with rotated and offset frames.

Oracle: the body-frame wrench of each thruster from its position and direction in the layout
JSON (force ``R f``, torque ``(R (r - p) - c) x R f``, eqs. 2.2-2.4 written out with numpy),
never the harness' own ``B``. The FMU's ``applied_*`` outputs (its own mean wrench over each
step) must agree with it as well, so plant and TMF refer their torques to the same point.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
from closed_loop_fixtures import REPO_ROOT, _fmu_or_fail, ref24_fmu  # noqa: F401
import fmu_support
from tmf_sim.actuators import FmuActuator, FmuError, TmfConfig
from tmf_sim.cosim import run_closed_loop
from tmf_sim.plants import RigidBody6DoF
from tmf_sim.scenarios import HoldCase, fmu_factory, run_pose_hold


def build_fmu(layout: str, output, *options: str):
    """``tmf fmu`` as a user runs it, after the session's one ``cargo build``."""
    _fmu_or_fail("ref24")
    return fmu_support.build_fmu(layout, output, *options)


def _geometry_b(layout: dict, center_of_mass=None) -> np.ndarray:
    """Body-frame wrench per newton of every thruster, torques about ``center_of_mass`` (body
    frame; default the layout's own, else the body origin)."""
    frame = layout.get("frame") or {}
    rotation = np.asarray(frame.get("rotation", np.eye(3)), dtype=float)
    origin = np.asarray(frame.get("body_origin", np.zeros(3)), dtype=float)
    if center_of_mass is None:
        center_of_mass = layout.get("center_of_mass") or np.zeros(3)
    columns = []
    for spec in layout["thrusters"]:
        force = rotation @ np.asarray(spec["direction"], dtype=float)
        arm = rotation @ (np.asarray(spec["position"], dtype=float) - origin) - center_of_mass
        columns.append(np.concatenate([force, np.cross(arm, force)]))
    return np.array(columns).T


class RandomWrench:
    """A seeded random wrench command at every tick (exercises every thruster)."""

    def __init__(self, seed: int = 0, scale: float = 3.0):
        self.rng, self.scale = np.random.default_rng(seed), scale

    def command(self, t, state):
        return self.scale * self.rng.standard_normal(6)


def _run_random(fmu, config: TmfConfig, duration: float = 2.0):
    with FmuActuator(fmu, config) as actuator:
        plant = RigidBody6DoF(100.0, np.diag([10.0, 12.0, 8.0]))
        return run_closed_loop(actuator, plant, RandomWrench(), duration)


def _assert_wrench_impulses_match(record, b_oracle):
    expected = record.impulse_increment @ b_oracle.T
    np.testing.assert_allclose(record.wrench_impulse, expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(record.applied * record.h[:, None], expected, rtol=0, atol=1e-12)


def test_a_centre_of_mass_given_to_the_tmf_is_the_plant_torque_reference(ref24_fmu):  # noqa: F811
    """``com_x/y/z`` in ``TmfConfig.extra`` make the TMF allocate torques about that point
    (README: the FMU's centre-of-mass inputs). The plant used to keep the layout's ``B`` about
    the body origin, so the torques it integrated differed from the TMF's by ``c x F``
    (7.5e-3 N m s per step here) without any message."""
    com = {"com_x": 0.1, "com_y": -0.05, "com_z": 0.02}
    record = _run_random(ref24_fmu, TmfConfig(allocator="lp", extra=com))
    layout = json.loads((REPO_ROOT / "layouts" / "ref24.json").read_text())
    _assert_wrench_impulses_match(record, _geometry_b(layout, list(com.values())))
    assert record.total_fuel() > 1.0  # the thrusters really fired


def test_a_non_finite_centre_of_mass_is_refused_by_name(ref24_fmu):  # noqa: F811
    with pytest.raises(FmuError, match="com_y"):
        FmuActuator(ref24_fmu, TmfConfig(extra={"com_y": float("nan")}))


def _rotated_offset_layout(tmp_path):
    """``cube8``'s thrusters as unit directions in a rotated, offset geometry frame with a
    centre of mass off the body origin."""
    from scipy.spatial.transform import Rotation

    cube8 = json.loads((REPO_ROOT / "layouts" / "cube8.json").read_text())
    thrusters = []
    for spec in cube8["thrusters"]:
        chi, gamma = np.radians([spec["azimuth_deg"], spec["elevation_deg"]])
        direction = [np.cos(chi) * np.cos(gamma), np.sin(chi) * np.cos(gamma), np.sin(gamma)]
        thrusters.append({"name": spec["name"], "position": spec["position"],
                          "direction": direction})
    rotation = Rotation.from_euler("zyx", [30, -20, 50], degrees=True).as_matrix()
    layout = {"name": "cube8_rotated", "thrusters": thrusters,
              "frame": {"rotation": rotation.tolist(), "body_origin": [0.1, -0.2, 0.05]},
              "center_of_mass": [0.03, 0.02, -0.04]}
    path = tmp_path / "cube8_rotated.json"
    path.write_text(json.dumps(layout))
    return layout, path


@pytest.mark.parametrize("allocator", ["lp", "milp_band"])
def test_rotated_offset_frame_with_centre_of_mass(tmp_path, allocator):
    layout, path = _rotated_offset_layout(tmp_path)
    fmu = build_fmu(str(path), tmp_path / "cube8_rotated.fmu")
    record = _run_random(fmu, TmfConfig(allocator=allocator))
    _assert_wrench_impulses_match(record, _geometry_b(layout))
    # moving the centre of mass at start-up moves the plant's torque reference with it
    com = [-0.05, 0.04, 0.01]
    moved = _run_random(fmu, TmfConfig(allocator=allocator, extra={"com_x": com[0],
                                                                    "com_y": com[1],
                                                                    "com_z": com[2]}))
    _assert_wrench_impulses_match(moved, _geometry_b(layout, com))


# --- failed thrusters -----------------------------------------------------------------------


def _hold_with_failures(fmu, available, duration=6.0):
    case = HoldCase(duration=duration)
    with FmuActuator(fmu, case.config()) as actuator:
        plant = RigidBody6DoF(case.mass, case.inertia(), velocity=np.array(case.v0),
                              omega=np.radians(np.array(case.omega0_deg)))
        return case, run_closed_loop(actuator, plant, case.controller(), duration,
                                     available=available)


def _positively_spanning(b: np.ndarray) -> bool:
    """Every body axis is reachable in both signs with non-negative thrusts (scipy's LP)."""
    from scipy.optimize import linprog

    for row in range(6):
        for sign in (1.0, -1.0):
            target = np.zeros(6)
            target[row] = sign
            if linprog(np.ones(b.shape[1]), A_eq=b, b_eq=target).status != 0:
                return False
    return True


def _step_masks(record) -> np.ndarray:
    step_tick = np.searchsorted(record.tick_t, record.t[:-1] + 1e-12, side="right") - 1
    return record.tick_available[step_tick]


@pytest.mark.parametrize("fmi_version", ["2", "3"])
def test_failed_thrusters_stay_off_from_the_tick_they_fail(tmp_path, fmi_version):
    """A thruster that fails at a tick gets no impulse from that tick on (README: ``available``
    takes effect at the next control tick), the run before that tick is the nominal one, the
    hold goes on with the others, and every step's wrench is the geometry's of the thrusters
    that fired. The thruster failing at the second tick (0.3 s) is one that fires in the
    nominal hold's first interval."""
    fmu = build_fmu("ref24", tmp_path / "ref24.fmu", "--fmi-version", fmi_version)
    _, nominal = _hold_with_failures(fmu, None, duration=0.3)
    failing = np.flatnonzero(nominal.impulse_increment.sum(axis=0) > 0.0)[0]
    fired_first = np.arange(24) == failing
    layout = json.loads((REPO_ROOT / "layouts" / "ref24.json").read_text())
    assert _positively_spanning(_geometry_b(layout)[:, ~fired_first])

    def mask(t):
        return ~fired_first if t >= 0.3 - 1e-9 else np.ones(24, dtype=bool)

    case, record = _hold_with_failures(fmu, mask)
    failed = ~_step_masks(record)
    first_interval = record.t[1:] <= 0.3 + 1e-9
    assert not failed[first_interval].any() and (failed[~first_interval] == fired_first).all()
    np.testing.assert_array_equal(record.impulse_increment[first_interval],
                                  nominal.impulse_increment)
    assert np.abs(record.impulse_increment[failed]).max(initial=0.0) == 0.0
    _assert_wrench_impulses_match(record, _geometry_b(layout))
    # the remaining thrusters still span all six axes: the hold damps the initial momenta
    speed = np.linalg.norm(record.states[:, 3:6], axis=1)
    rate = np.linalg.norm(record.states[:, 10:13], axis=1)
    assert speed[-1] < 0.25 * speed[0] and rate[-1] < 0.25 * rate[0]


def test_a_fixed_mask_and_bad_masks(ref24_fmu):  # noqa: F811
    available = [True] * 24
    available[6] = False  # T7 fires in the nominal hold's first interval
    _, record = _hold_with_failures(ref24_fmu, available, duration=1.5)
    assert not record.tick_available[:, 6].any() and record.tick_available[:, 7].all()
    assert record.impulse_increment[:, 6].sum() == 0.0
    hold = run_pose_hold(fmu_factory(ref24_fmu), HoldCase(duration=1.5), available=available)
    np.testing.assert_array_equal(hold.impulse_increment, record.impulse_increment)
    for bad in ([True] * 23, [1.5] * 24, lambda t: "all"):
        with pytest.raises(ValueError, match="available"):
            _hold_with_failures(ref24_fmu, bad, duration=0.5)
