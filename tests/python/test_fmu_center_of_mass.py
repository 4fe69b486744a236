"""A centre of mass that moves at run time (issue 11), through fmpy: the inputs com_x, com_y,
com_z (start = the layout's center_of_mass) take effect at the next control tick, and torques,
the allocation, `applied` and `planned` then refer to the new point.

The reference is the allocation matrix about the new centre of mass built here with numpy from
the layout's geometry (`tmf_sim.layout`, columns [d_i, (r_i - c) x d_i]), not by the code under
test. With the `ideal` modulator the impulse of an interval is u t_ctrl, and MILP1/LP1 realise a
wrench inside the envelope exactly (equality rows) with every thrust 0 or >= u_dead, so the
impulses of every interval times B(c) / t_ctrl give the commanded wrench."""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

from fmu_support import AXES, F_CTRL, ROOT, Fmu

sys.path.insert(0, str(ROOT / "python"))
from tmf_sim.layout import layout_from_dict  # noqa: E402

T_CTRL = 1.0 / F_CTRL
COM_NAMES = ["com_x", "com_y", "com_z"]
MOVED = [0.03, -0.02, 0.05]
#: Inside the envelope of ref24 about both points; LP1's optimum has no thrust in the dead zone.
WRENCH = [6.0, -5.0, 4.0, -2.0, 1.5, -1.0]


def b_about(com) -> np.ndarray:
    """Body-frame 6 x 24 matrix of ref24 with torques about `com`."""
    data = json.loads((ROOT / "layouts" / "ref24.json").read_text())
    data["center_of_mass"] = list(com)
    return layout_from_dict(data).b_body


def run_intervals(fmu, centres):
    """One interval per centre of mass (set before the interval's tick); returns per interval
    the assignments and the mean thrust of the impulses delivered in it."""
    assigned, mean = [], []
    for k, com in enumerate(centres):
        for name, value in zip(COM_NAMES, com):
            fmu.set(name, value)
        before = np.array(fmu.thrusters("impulse"))
        fmu.step_to((k + 1) * T_CTRL)
        assigned.append(fmu.thrusters("assigned"))
        mean.append((np.array(fmu.thrusters("impulse")) - before) / T_CTRL)
        assert fmu.get("status") == 0, (k, com)
    return assigned, mean


@pytest.mark.parametrize("allocator", ["milp", "lp"])
def test_impulses_realise_the_command_about_the_moved_centre_of_mass(new_fmu, allocator):
    fmu = new_fmu().initialize(allocator=allocator, modulator="ideal")
    assert [fmu.get(n) for n in COM_NAMES] == [0.0, 0.0, 0.0], "start: ref24 has none"
    fmu.set_wrench(WRENCH)
    centres = [[0.0] * 3, MOVED, MOVED, [0.0] * 3]
    assigned, mean = run_intervals(fmu, centres)
    for k, com in enumerate(centres):
        delivered = b_about(com) @ mean[k]
        assert np.allclose(delivered, WRENCH, atol=1e-9), (k, com, delivered)
    # the torque about the old point differs: the move matters
    assert not np.allclose(b_about([0.0] * 3) @ mean[1], WRENCH, atol=1e-3)
    assert assigned[1] != assigned[0]
    assert assigned[2] == assigned[1]
    assert assigned[3] == assigned[0], "moving back restores the original assignment"
    fmu.set(COM_NAMES[0], MOVED[0])
    fmu.set(COM_NAMES[1], MOVED[1])
    fmu.set(COM_NAMES[2], MOVED[2])
    fmu.step_to(5 * T_CTRL)
    planned = [fmu.get(f"planned_{a}") for a in AXES]
    applied = [fmu.get(f"applied_{a}") for a in AXES]
    assert np.allclose(planned, WRENCH, atol=1e-9), planned
    assert np.allclose(applied, WRENCH, atol=1e-9), applied


def test_a_move_takes_effect_at_the_next_tick(new_fmu):
    fmu = new_fmu().initialize(allocator="lp", modulator="ideal")
    fmu.set_wrench(WRENCH)
    fmu.step_to(0.1)
    first = fmu.thrusters("assigned")
    for name, value in zip(COM_NAMES, MOVED):
        fmu.set(name, value)
    fmu.step_to(0.29)
    assert fmu.thrusters("assigned") == first, "same interval: same assignment"
    fmu.step_to(0.31)
    assert fmu.thrusters("assigned") != first


def test_a_non_finite_centre_of_mass_is_refused_naming_it(new_fmu):
    fmu = new_fmu().initialize(allocator="pinv")
    fmu.set("com_y", 0.02)
    for bad in [math.nan, math.inf, -1e7]:
        with pytest.raises(FMICallException):
            fmu.set("com_y", bad)
        assert "com_y" in fmu.errors()[-1], fmu.errors()[-1]
    assert fmu.get("com_y") == 0.02, "the last good value stays in effect"
    fmu.step_to(0.3)
    assert fmu.get("fuel") >= 0.0


def test_the_centre_of_mass_is_part_of_the_fmu_state(new_fmu):
    fmu = new_fmu().initialize(allocator="lp", modulator="pwm")
    fmu.set_wrench(WRENCH)
    for name, value in zip(COM_NAMES, MOVED):
        fmu.set(name, value)
    fmu.step_to(0.45)
    fmu.set("com_x", -0.01)  # pending at the save
    state = fmu.slave.getFMUstate()
    serialized = fmu.slave.serializeFMUstate(state)
    fmu.step_to(0.9)
    expected = (fmu.thrusters("assigned"), fmu.thrusters("impulse"), fmu.get("planned_Tx"))
    other = new_fmu()
    restored = other.slave.deSerializeFMUstate(serialized)
    other.slave.setFMUstate(restored)
    other.slave.freeFMUstate(restored)
    fmu.slave.freeFMUstate(state)
    assert other.get("com_x") == -0.01 and other.get("com_z") == MOVED[2]
    other.time = 0.45
    other.step_to(0.9)
    assert (other.thrusters("assigned"), other.thrusters("impulse"), other.get("planned_Tx")) \
        == expected


def test_the_layouts_centre_of_mass_is_the_start_value(tmf_built, tmp_path):
    """A layout with a centre of mass: com_* start there (modelDescription.xml and the inputs)."""
    import fmpy

    from fmu_support import build_fmu

    data = json.loads((ROOT / "layouts" / "ref24.json").read_text())
    data["name"] = "ref24_com"
    data["center_of_mass"] = [0.1, -0.05, 0.02]
    layout = tmp_path / "ref24_com.json"
    layout.write_text(json.dumps(data))
    path = build_fmu(str(layout), tmp_path / "com.fmu")
    md = fmpy.read_model_description(str(path), validate=True)
    starts = {v.name: float(v.start) for v in md.modelVariables if v.name in COM_NAMES}
    assert starts == dict(zip(COM_NAMES, data["center_of_mass"]))
    unzipped = tmp_path / "unzipped"
    fmpy.extract(str(path), str(unzipped))
    fmu = Fmu(Path(unzipped)).instantiate().initialize(allocator="milp", modulator="ideal")
    assert [fmu.get(n) for n in COM_NAMES] == data["center_of_mass"]
    fmu.set_wrench(WRENCH)
    fmu.step_to(T_CTRL)
    mean = np.array(fmu.thrusters("impulse")) / T_CTRL
    assert np.allclose(b_about(data["center_of_mass"]) @ mean, WRENCH, atol=1e-9)
    fmu.free()
