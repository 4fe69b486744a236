"""The FMU under two more importers next to fmpy: libcosim (pip `libcosimpy`, the Open
Simulation Platform's library) and Ecos (pip `ecospy`). libcosim ignores FMI 2 Enumeration
variables, so the FMU is built with `tmf fmu --enumerations integer` (issue 9 item 12): the
allocator and modulator are Integer parameters with min/max and their items in the
description, and a non-default allocator and modulator are chosen through them. For the same
inputs, every importer gives the same outputs, bit for bit (all communication points lie on
slot boundaries)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import fmpy
import pytest

from fmu_support import AXES, ROOT, Fmu, build_fmu

WRENCH = [5.0, 3.0, -4.0, 1.0, -1.0, 2.0]
STEP, STEPS = 0.03, 30  # 10 PWM slots per step, 0.9 s = three control intervals
ALLOCATOR, MODULATOR = 5, 4  # lp, pwpf (defaults: milp, pwm)
REALS = ["fuel", "applied_Fx", "planned_Tz"] + [f"thruster[{i}].impulse" for i in range(1, 25)]
INTEGERS = ["allocator", "modulator", "status", "valve_openings"]


@pytest.fixture(scope="session")
def integer_fmu(tmf_built, tmp_path_factory):
    return build_fmu("ref24", tmp_path_factory.mktemp("integer") / "tmf.fmu",
                     "--enumerations", "integer")


@pytest.fixture(scope="session")
def fmpy_reference(integer_fmu, tmp_path_factory):
    unzipped = tmp_path_factory.mktemp("integer_unzipped")
    fmpy.extract(str(integer_fmu), str(unzipped))
    fmu = Fmu(unzipped).instantiate()
    fmu.slave.setupExperiment(startTime=0.0)
    fmu.slave.enterInitializationMode()
    fmu.set("allocator", ALLOCATOR)
    fmu.set("modulator", MODULATOR)
    fmu.set_wrench(WRENCH)
    fmu.slave.exitInitializationMode()
    for _ in range(STEPS):
        fmu.step(STEP)
    reals = {name: fmu.get(name) for name in REALS}
    integers = {name: fmu.get(name) for name in INTEGERS}
    fmu.free()
    assert reals["fuel"] > 0 and integers["allocator"] == ALLOCATOR
    return reals, integers


def test_integer_style_declares_the_parameters_with_range_and_items(integer_fmu):
    md = fmpy.read_model_description(str(integer_fmu), validate=True)
    variables = {v.name: v for v in md.modelVariables}
    allocator, modulator = variables["allocator"], variables["modulator"]
    assert (allocator.type, allocator.min, allocator.max, allocator.start) == (
        "Integer", "1", "12", "8")
    assert (modulator.type, modulator.min, modulator.max, modulator.start) == (
        "Integer", "1", "5", "3")
    assert "5 = lp" in allocator.description and "4 = pwpf" in modulator.description
    assert not any(v.type == "Enumeration" for v in md.modelVariables)
    md3 = fmpy.read_model_description(str(build_fmu(
        "line2", integer_fmu.parent / "tmf3.fmu", "--fmi-version", "3",
        "--enumerations", "integer")))
    assert {v.name: v.type for v in md3.modelVariables}["allocator"] == "Int32"


def test_libcosim_gives_the_outputs_of_fmpy(integer_fmu, fmpy_reference):
    from libcosimpy.CosimEnums import CosimVariableType  # noqa: F401 (loads the library)
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    md = fmpy.read_model_description(str(integer_fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    nanoseconds = round(STEP * 1e9)
    execution = CosimExecution.from_step_size(nanoseconds)
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer)
    slave = execution.add_local_slave(CosimLocalSlave(fmu_path=str(integer_fmu),
                                                      instance_name="tmf"))
    assert execution.integer_initial_value(slave, vr["allocator"], ALLOCATOR)
    assert execution.integer_initial_value(slave, vr["modulator"], MODULATOR)
    for axis, value in zip(AXES, WRENCH):
        assert execution.real_initial_value(slave, vr[axis], value)
    assert execution.simulate_until(STEPS * nanoseconds)
    reals = dict(zip(REALS, observer.last_real_values(slave, [vr[n] for n in REALS])))
    integers = dict(zip(INTEGERS, observer.last_integer_values(slave, [vr[n] for n in INTEGERS])))
    assert (reals, integers) == fmpy_reference


def tbb_library_dir() -> str:
    """The directory of pip `tbb`'s libtbb.so.12 (the venv's lib/)."""
    for directory in [os.path.join(sys.prefix, "lib"), str(ROOT / ".venv" / "lib")]:
        if os.path.exists(os.path.join(directory, "libtbb.so.12")):
            return directory
    pytest.fail("libtbb.so.12 not found: pip install tbb (python/requirements.txt)")


def test_ecos_gives_the_outputs_of_fmpy(integer_fmu, fmpy_reference):
    spec = {
        "parameters": {"allocator": ALLOCATOR, "modulator": MODULATOR, **dict(zip(AXES, WRENCH))},
        "step": STEP, "steps": STEPS, "reals": REALS, "integers": INTEGERS,
    }
    env = dict(os.environ)
    env["LD_LIBRARY_PATH"] = os.pathsep.join(filter(None, [tbb_library_dir(),
                                                           env.get("LD_LIBRARY_PATH")]))
    run = subprocess.run(
        [sys.executable, str(ROOT / "tests" / "python" / "hosts" / "ecos_run.py"),
         str(integer_fmu), json.dumps(spec)],
        capture_output=True, text=True, env=env, timeout=300,
    )
    lines = [line for line in run.stdout.splitlines() if line.startswith("RESULT ")]
    assert run.returncode == 0 and lines, run.stdout + run.stderr
    result = json.loads(lines[-1][len("RESULT "):])
    assert result["time"] == pytest.approx(STEPS * STEP, abs=1e-9)
    assert (result["reals"], result["integers"]) == fmpy_reference
