"""The FMU as a file: what `tmf fmu` writes, checked with the importers' own validators
(fmpy.validation.validate_fmu, fmutool -check), the exported symbols, the GUID, and the
repository's top-level modelDescription.xml for ref24."""

from __future__ import annotations

import json
import re
import subprocess
import zipfile
from pathlib import Path

import fmpy
import pytest
from fmpy.validation import validate_fmu

from fmu_support import LIBRARY, ROOT, TMF, build_fmu

FMI2_CO_SIMULATION_FUNCTIONS = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal", "fmi2GetInteger",
    "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean",
    "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus",
    "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus", "fmi2GetStringStatus",
}


def test_validate_fmu_finds_no_problem(fmu_path):
    assert validate_fmu(str(fmu_path)) == []


def test_fmutool_check_passes(fmu_path):
    result = subprocess.run(
        [str(ROOT / ".venv" / "bin" / "fmutool"), "-input", str(fmu_path), "-check"],
        capture_output=True, text=True,
    )
    log = result.stdout + result.stderr
    assert result.returncode == 0, log
    assert "compliant with FMI-2.0" in log, log
    assert "No semantic error" in log, log
    assert "ERROR" not in log, log


def test_archive_layout(fmu_path):
    with zipfile.ZipFile(fmu_path) as archive:
        names = set(archive.namelist())
        layout = json.loads(archive.read("resources/layout.json"))
        html = archive.read("documentation/index.html").decode()
    assert names == {
        "modelDescription.xml", "binaries/linux64/tmf.so", "resources/layout.json",
        "documentation/index.html",
    }
    assert layout["name"] == "ref24" and len(layout["thrusters"]) == 24
    assert "thruster[1].impulse" in html and "Timing" in html


def test_model_description_interface(fmu_path):
    md = fmpy.read_model_description(str(fmu_path))
    cs = md.coSimulation
    assert cs.modelIdentifier == "tmf"
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert not cs.needsExecutionTool
    assert float(md.defaultExperiment.stepSize) == pytest.approx(0.003)  # 1 / f_pwm
    variables = {v.name: v for v in md.modelVariables}
    for axis, unit in zip(["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"], ["N"] * 3 + ["N.m"] * 3):
        assert variables[axis].causality == "input" and variables[axis].unit == unit
        assert variables[f"applied_{axis}"].causality == "output"
        assert variables[f"planned_{axis}"].causality == "output"
    for i in range(1, 25):
        assert variables[f"thruster[{i}].available"].type == "Boolean"
        assert variables[f"thruster[{i}].available"].start == "true"
        assert variables[f"thruster[{i}].on"].variability == "discrete"
        assert variables[f"thruster[{i}].thrust"].unit == "N"
        assert variables[f"thruster[{i}].assigned"].unit == "N"
        assert variables[f"thruster[{i}].impulse"].unit == "N.s"
    assert "thruster[25].on" not in variables
    assert variables["fuel"].unit == "N.s"
    for name in ["n_on", "valve_openings", "status"]:
        assert variables[name].type == "Integer"
    allocator = variables["allocator"]
    assert [item.name for item in allocator.declaredType.items] == [
        "pinv", "pinv_shift", "pinv_double", "ipi", "lp", "lp_round", "lp_counter", "milp",
        "milp_band", "milp_tol", "qp", "thr_force_mapping",
    ]
    assert allocator.start == "8"  # milp
    modulator = variables["modulator"]
    assert [item.name for item in modulator.declaredType.items] == [
        "ideal", "bang_bang", "pwm", "pwpf", "sigma_delta",
    ]
    assert modulator.start == "3"  # pwm
    defaults = {"u_max": 10.0, "t_mib": 0.015, "f_ctrl": 10 / 3, "f_pwm": 1000 / 3}
    for name, value in defaults.items():
        assert float(variables[name].start) == pytest.approx(value, rel=1e-15)
        assert variables[name].causality == "parameter"
        assert variables[name].variability == "fixed"
    categories = {c.name if hasattr(c, "name") else c for c in md.logCategories}
    assert {"logEvents", "logStatusWarning", "logStatusError", "logAll"} <= categories


def fmi3_functions() -> set[str]:
    """Every function `fmi3Functions.h` (fmpy's copy of the official header) declares."""
    header = Path(fmpy.__file__).parent / "c-code" / "fmi3Functions.h"
    return set(re.findall(r"^FMI3_Export\s+\w+TYPE\s+(fmi3\w+);", header.read_text(), re.M))


def test_exactly_the_fmi2_and_fmi3_functions_are_exported(fmu_path, tmp_path):
    """One binary serves both FMUs: the 34 FMI 2.0 co-simulation functions and every function
    of fmi3Functions.h (importers such as fmpy load all of them)."""
    with zipfile.ZipFile(fmu_path) as archive:
        archive.extract("binaries/linux64/tmf.so", tmp_path)
    nm = subprocess.run(
        ["nm", "-D", "--defined-only", str(tmp_path / "binaries/linux64/tmf.so")],
        capture_output=True, text=True, check=True,
    )
    exported = {line.split()[-1] for line in nm.stdout.splitlines() if line.split()[1].isupper()}
    assert len(fmi3_functions()) == 75
    assert exported == FMI2_CO_SIMULATION_FUNCTIONS | fmi3_functions()


def test_committed_model_description_is_the_generated_one(tmf_built, tmp_path):
    generated = tmp_path / "modelDescription.xml"
    subprocess.run(
        [str(TMF), "fmu", "--layout", "ref24", "--model-description-only", "--output",
         str(generated)], check=True,
    )
    committed = (ROOT / "modelDescription.xml").read_text()
    assert generated.read_text() == committed, (
        "modelDescription.xml is out of date: run `target/debug/tmf fmu --layout ref24 "
        "--model-description-only --output modelDescription.xml`"
    )


def test_guid_depends_on_the_layout(tmf_built, tmp_path):
    ref24 = fmpy.read_model_description(str(build_fmu("ref24", tmp_path / "a.fmu")))
    again = fmpy.read_model_description(str(build_fmu("ref24", tmp_path / "b.fmu")))
    line2 = fmpy.read_model_description(str(build_fmu("line2", tmp_path / "c.fmu")))
    assert ref24.guid == again.guid
    assert ref24.guid != line2.guid
    names = {v.name for v in line2.modelVariables}
    assert "thruster[2].impulse" in names and "thruster[3].on" not in names
    # The same layout with one thruster moved is another FMU.
    layout = json.loads((ROOT / "layouts" / "ref24.json").read_text())
    layout["thrusters"][0]["position"] = [0.5, 0.5, 0.4]
    moved_file = tmp_path / "moved.json"
    moved_file.write_text(json.dumps(layout))
    moved = fmpy.read_model_description(str(build_fmu(str(moved_file), tmp_path / "d.fmu")))
    assert moved.guid != ref24.guid


def test_cli_names_a_missing_library_and_a_bad_layout(tmf_built, tmp_path):
    missing = subprocess.run(
        [str(TMF), "fmu", "--layout", "ref24", "--output", str(tmp_path / "x.fmu"),
         "--library", str(tmp_path / "nope.so")], capture_output=True, text=True,
    )
    assert missing.returncode != 0 and "nope.so" in missing.stderr
    bad = subprocess.run(
        [str(TMF), "fmu", "--layout", "no_such_layout", "--output", str(tmp_path / "y.fmu")],
        capture_output=True, text=True,
    )
    assert bad.returncode != 0 and "no_such_layout" in bad.stderr
    assert LIBRARY.exists()
