"""The harness' FMU adapter (:class:`tmf_sim.actuators.FmuActuator`) on FMUs and settings it
cannot use: the error is an :class:`FmuError` that names the file or the parameter, raised
before any step, and never hidden behind a follow-up failure of the cleanup.

- a parameter the FMU refuses (an unknown modulator) is reported as such; the cleanup used to
  call ``fmi2Terminate`` on the instance that never left the instantiated state, and fmpy's
  "fmi2Terminate failed with status 3" replaced the message;
- an FMI 3.0 FMU (``tmf fmu --fmi-version 3``) runs through fmpy's ``FMU3Slave`` and gives the
  FMI 2.0 run bit for bit (it was refused: "FMU has no 'thruster[i].<field>' variables");
- a truncated ``modelDescription.xml``, a missing or corrupt binary and a file that is no zip
  archive each give an ``FmuError`` naming the FMU (they were lxml, fmpy and zipfile
  tracebacks);
- an FMU built with ``--enumerations integer`` takes allocator and modulator names (the items
  its description lists), as the Enumeration FMU does;
- a setting the FMU refuses (f_pwm no multiple of f_ctrl, NaN f_ctrl, ...) is an ``FmuError``
  carrying the FMU's own message, which names the setting.
"""

from __future__ import annotations

import zipfile
from pathlib import Path

import numpy as np
import pytest
from closed_loop_fixtures import ref24_fmu  # noqa: F401
from tmf_sim import build
from tmf_sim.actuators import FmuActuator, FmuError
from tmf_sim.cosim import run_closed_loop
from tmf_sim.plants import RigidBody6DoF
from tmf_sim.scenarios import HoldCase, fmu_factory, run_pose_hold


def rewritten(source: Path, target: Path, change) -> Path:
    """A copy of the FMU ``source`` with ``change(name, data)`` applied to each member
    (returning None drops the member)."""
    with zipfile.ZipFile(source) as original, zipfile.ZipFile(target, "w") as copy:
        for info in original.infolist():
            data = change(info.filename, original.read(info))
            if data is not None:
                copy.writestr(info, data)
    return target


def test_a_refused_parameter_is_reported_not_the_cleanup(ref24_fmu):  # noqa: F811
    with pytest.raises(FmuError) as error:
        run_pose_hold(fmu_factory(ref24_fmu), HoldCase(modulator="sine", duration=1.0))
    assert "modulator" in str(error.value) and "sine" in str(error.value)


def test_a_refused_parameter_leaves_the_actuator_reusable(ref24_fmu):  # noqa: F811
    actuator = FmuActuator(ref24_fmu, HoldCase(modulator="sine").config())
    with pytest.raises(FmuError):
        actuator.start()
    actuator.config = HoldCase().config()
    actuator.start()  # fmi2Reset of the instance that never initialised
    out = actuator.step(0.0, 0.003)
    assert out.fuel == 0.0 and out.status == 0
    actuator.close()


def _fmi3_fmu(tmp_path) -> Path:
    fmu3 = tmp_path / "tmf3.fmu"
    build.run_command([str(build.TMF_CLI), "fmu", "--fmi-version", "3", "--layout", "ref24",
                       "--output", str(fmu3)])
    return fmu3


@pytest.mark.parametrize("allocator,modulator", [("milp_band", "pwm"), ("lp_counter", "pwpf"),
                                                 ("qp", "sigma_delta")])
def test_an_fmi3_fmu_runs_the_same_hold_as_the_fmi2_one(ref24_fmu, tmp_path,  # noqa: F811
                                                        allocator, modulator):
    """README, "FMI 3.0": the FMI 3 FMU packs the same pipeline and binary and differs only
    where FMI 3 does, so the closed loop through it is the FMI 2 one bit for bit. It used to
    be refused with "FMU has no 'thruster[i].<field>' variables"."""
    fmu3 = _fmi3_fmu(tmp_path)
    assert type(FmuActuator(fmu3, HoldCase().config())).__name__ == "Fmu3Actuator"
    case = HoldCase(allocator=allocator, modulator=modulator, duration=2.0)
    fmi2, fmi3 = (run_pose_hold(fmu_factory(path), case) for path in (ref24_fmu, fmu3))
    assert fmi2.total_fuel() > 0.0
    for name in ("impulse_increment", "states", "applied", "status", "valve_openings",
                 "tick_planned", "fuel_reported"):
        assert (getattr(fmi2, name) == getattr(fmi3, name)).all(), name


def test_an_fmi3_fmu_takes_failed_thrusters(tmp_path):
    """``available`` is a Boolean array in FMI 3: thrusters marked failed deliver nothing."""
    actuator = FmuActuator(_fmi3_fmu(tmp_path), HoldCase(allocator="lp").config())
    actuator.start()
    available = np.ones(actuator.n, dtype=bool)
    available[[0, 5, 17]] = False
    actuator.set_available(available)
    actuator.set_command(np.array([4.0, -3.0, 2.0, 0.5, -0.5, 1.0]))
    t, h = 0.0, 0.003
    for _ in range(200):
        out = actuator.step(t, h)
        t += h
    actuator.close()
    assert out.fuel > 0.0
    assert (out.impulse[[0, 5, 17]] == 0.0).all()
    assert out.impulse.sum() == pytest.approx(out.fuel, rel=1e-12)


@pytest.mark.parametrize("damage,expected", [
    (lambda name, data: data[: len(data) // 2] if name == "modelDescription.xml" else data,
     "modelDescription.xml"),
    (lambda name, data: None if name.startswith("binaries/") else data, "binary"),
    (lambda name, data: b"\x7fELF broken" if name.endswith(".so") else data, "binary"),
], ids=["truncated model description", "no binary", "corrupt binary"])
def test_a_damaged_fmu_is_an_fmu_error_naming_it(ref24_fmu, tmp_path, damage, expected):  # noqa: F811
    broken = rewritten(ref24_fmu, tmp_path / "broken.fmu", damage)
    with pytest.raises(FmuError) as error:
        actuator = FmuActuator(broken, HoldCase().config())
        actuator.start()
    assert str(broken) in str(error.value) and expected in str(error.value)


def test_a_file_that_is_no_zip_archive(tmp_path):
    not_zip = tmp_path / "tmf.fmu"
    not_zip.write_bytes(b"PK not really")
    with pytest.raises(FmuError) as error:
        FmuActuator(not_zip, HoldCase().config())
    assert str(not_zip) in str(error.value)


def test_integer_enumerations_take_the_item_names(ref24_fmu, tmp_path):  # noqa: F811
    """``tmf fmu --enumerations integer`` declares allocator and modulator as Integer with the
    items in the description (README, "The FMU"). Names used to end in "invalid literal for
    int()"; now they map to the listed numbers, so the run equals the Enumeration FMU's."""
    integer_fmu = tmp_path / "tmf_int.fmu"
    build.run_command([str(build.TMF_CLI), "fmu", "--enumerations", "integer", "--layout",
                       "ref24", "--output", str(integer_fmu)])
    case = HoldCase(allocator="lp_counter", modulator="pwpf", duration=1.5)
    runs = [run_pose_hold(fmu_factory(path), case) for path in (ref24_fmu, integer_fmu)]
    assert runs[0].total_fuel() > 0.0
    assert (runs[0].impulse_increment == runs[1].impulse_increment).all()
    with pytest.raises(FmuError) as error:
        run_pose_hold(fmu_factory(integer_fmu), HoldCase(allocator="simplex", duration=1.0))
    assert "allocator" in str(error.value) and "simplex" in str(error.value)
    assert "lp_counter" in str(error.value)


@pytest.mark.parametrize("fmi_version", ["2", "3"])
@pytest.mark.parametrize("settings,named", [
    ({"f_ctrl": 3.0, "f_pwm": 100.0}, "n_disc = f_pwm / f_ctrl"),  # 33.3, no integer (2.52)
    ({"f_ctrl": float("nan")}, "f_ctrl = NaN is invalid"),
    ({"t_mib": 10.0}, "exceeds 1/t_mib"),  # eq. 2.48
    ({"u_max": -1.0}, "u_max = -1 is invalid"),
])
def test_settings_the_fmu_refuses_are_named_in_the_error(ref24_fmu, tmp_path, fmi_version,  # noqa: F811
                                                         settings, named):
    """The TMF's settings are checked by the FMU itself (the harness does not re-implement
    them); its message names the setting. The closed loop used to end in fmpy's bare
    "fmi2ExitInitializationMode failed with status 3 (error)" (and a NaN f_ctrl in "cannot
    convert float NaN to integer" before the FMU was even asked); the FmuError now carries the
    FMU's message."""
    fmu = ref24_fmu if fmi_version == "2" else _fmi3_fmu(tmp_path)
    case = HoldCase(duration=1.0)
    case.f_ctrl = settings.get("f_ctrl", case.f_ctrl)
    case.f_pwm = settings.get("f_pwm", case.f_pwm)
    config = case.config()
    config.u_max = settings.get("u_max", config.u_max)
    config.t_mib = settings.get("t_mib", config.t_mib)
    with pytest.raises(FmuError) as error:
        with FmuActuator(fmu, config) as actuator:
            plant = RigidBody6DoF(case.mass, case.inertia())
            run_closed_loop(actuator, plant, case.controller(), case.duration)
    message = str(error.value)
    assert named in message and "invalid TMF settings" in message, message


def test_a_refused_step_is_explained_after_many_warnings(ref24_fmu):  # noqa: F811
    """The message of a refused call is found however many messages came before it (only the
    last few are kept): 25 intervals of NaN commands (one warning each, the documented safe
    state: thrusters off) and then a step that skips a second. The instance then is in the
    Error state: leaving the ``with`` block or restarting used to call the illegal
    fmi2Terminate, whose failure hid the message; now it is reset and runs again."""
    from tmf_sim.actuators import KEPT_MESSAGES

    with FmuActuator(ref24_fmu, HoldCase().config()) as actuator:
        actuator.start()
        actuator.set_command([float("nan")] * 6)
        t, h = 0.0, 0.3
        for _ in range(KEPT_MESSAGES + 5):
            assert actuator.step(t, h).fuel == 0.0
            t += h
        assert actuator.log.total >= KEPT_MESSAGES + 5
        with pytest.raises(FmuError) as error:
            actuator.step(t + 1.0, h)
        assert "does not continue the last communication point" in str(error.value)
        actuator.start()  # fmi2Reset of the instance in the Error state
        out = actuator.step(0.0, 0.003)
    assert out.status == 0 and out.fuel == 0.0
    with FmuActuator(ref24_fmu, HoldCase().config()) as actuator:  # closing after the error
        actuator.start()
        actuator.step(0.0, 0.003)
        with pytest.raises(FmuError, match="does not continue"):
            actuator.step(1.0, 0.003)
