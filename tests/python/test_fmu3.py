"""The FMI 3.0 FMU (`tmf fmu --fmi-version 3`) through fmpy, as its users run it: validation of
the archive, the description and the terminals; bit-identical outputs with the FMI 2.0 FMU for
the same inputs (fixed and random steps); early return exactly at every valve edge of a 10 s
run; call order, array sizes, the structural parameter, FMU states and reset."""

from __future__ import annotations

import ctypes
import os
import subprocess
import zipfile

import fmpy
import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu
from lxml import etree

import fmu3_support
from fmu3_support import Fmu3
from fmu_support import AXES, F_CTRL, F_PWM, ROOT, Fmu, build_fmu

H = 1.0 / F_PWM


@pytest.fixture(scope="session")
def fmu3_path(tmf_built, tmp_path_factory):
    return build_fmu("ref24", tmp_path_factory.mktemp("fmu3") / "tmf3.fmu", "--fmi-version", "3")


@pytest.fixture(scope="session")
def fmu3_dir(fmu3_path, tmp_path_factory):
    target = tmp_path_factory.mktemp("unzipped3")
    fmpy.extract(str(fmu3_path), str(target))
    return target


@pytest.fixture
def new_fmu3(fmu3_dir):
    created = []

    def make(**kwargs) -> Fmu3:
        fmu = Fmu3(fmu3_dir, **kwargs).instantiate()
        created.append(fmu)
        return fmu

    yield make
    for fmu in created:
        fmu.free()


# -------------------------------------------------------------------------------------------
# the FMU as a file


def test_fmu3_validates_and_has_the_fmi3_layout(fmu3_path):
    assert validate_fmu(str(fmu3_path)) == []
    with zipfile.ZipFile(fmu3_path) as archive:
        names = set(archive.namelist())
        terminals = archive.read("terminalsAndIcons/terminalsAndIcons.xml")
    assert names == {
        "modelDescription.xml", "binaries/x86_64-linux/tmf.so", "resources/layout.json",
        "documentation/index.html", "terminalsAndIcons/terminalsAndIcons.xml",
    }
    schema_dir = os.path.join(os.path.dirname(fmpy.__file__), "schema", "fmi3")
    schema = etree.XMLSchema(file=os.path.join(schema_dir, "fmi3TerminalsAndIcons.xsd"))
    document = etree.fromstring(terminals)
    assert schema.validate(document), schema.error_log
    members = {t.get("name"): [m.get("variableName") for m in t] for t in document.iter("Terminal")}
    assert members == {"wrenchCommand": AXES,
                       "thrusters": ["available", "on", "thrust", "assigned", "impulse"]}


def test_fmutool_finds_the_fmu3_compliant(fmu3_path):
    result = subprocess.run(
        [str(ROOT / ".venv" / "bin" / "fmutool"), "-input", str(fmu3_path), "-check"],
        capture_output=True, text=True,
    )
    log = result.stdout + result.stderr
    assert result.returncode == 0 and "compliant with FMI-3.0" in log, log
    assert "No semantic error" in log and "ERROR" not in log, log


def test_fmi3_interface_keeps_the_fmi2_scalars_and_sizes_arrays_by_n_thrusters(fmu3_path, fmu_path):
    md3 = fmpy.read_model_description(str(fmu3_path))
    md2 = fmpy.read_model_description(str(fmu_path))
    v3 = {v.name: v for v in md3.modelVariables}
    cs = md3.coSimulation
    assert cs.mightReturnEarlyFromDoStep and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.canHandleVariableCommunicationStepSize and cs.hasEventMode
    n = v3["n_thrusters"]
    assert (n.type, n.causality, n.variability, n.start) == ("UInt64", "structuralParameter",
                                                             "fixed", "24")
    for name in ["available", "on", "thrust", "assigned", "impulse"]:
        array = v3[name]
        assert array.shape == (24,) and array.dimensions[0].valueReference == n.valueReference
    assert v3["available"].type == "Boolean" and v3["available"].causality == "input"
    assert v3["thrust"].type == "Float64" and v3["impulse"].unit == "N.s"
    for v in md2.modelVariables:
        if not v.name.startswith("thruster["):
            same = v3[v.name]
            assert same.valueReference == v.valueReference, v.name
            assert same.causality == v.causality and same.unit == v.unit, v.name
    assert v3["allocator"].type == "Enumeration" and v3["n_on"].type == "Int32"
    assert v3["time"].causality == "independent"


# -------------------------------------------------------------------------------------------
# the same inputs through FMI 2 and FMI 3


def wrench_schedule(seed: int, n_blocks: int, block: float, scale: float = 1.0):
    """Random wrenches, each held for `block` seconds."""
    rng = np.random.default_rng(seed)
    wrenches = rng.uniform(-1, 1, size=(n_blocks, 6)) * np.multiply([8, 8, 8, 2, 2, 2], scale)
    return lambda t: wrenches[min(int(t / block + 1e-9), n_blocks - 1)]


def com_schedule(seed: int, n_blocks: int, block: float):
    """Centre-of-mass positions (a few cm), each held for `block` seconds."""
    rng = np.random.default_rng(seed)
    positions = rng.uniform(-0.05, 0.05, size=(n_blocks, 3))
    return lambda t: positions[min(int(t / block + 1e-9), n_blocks - 1)]


def set_com(fmu, com_at):
    if com_at is not None:
        for axis, value in zip("xyz", com_at(fmu.time)):
            fmu.set(f"com_{axis}", float(value))


def run_fmi2(fmu_dir, points, wrench_at, com_at=None, **parameters):
    fmu = Fmu(fmu_dir).instantiate().initialize(**parameters)
    rows = []
    for t in points[1:]:
        fmu.set_wrench(wrench_at(fmu.time))
        set_com(fmu, com_at)
        fmu.step_to(t)
        rows.append(
            (fmu.thrusters("impulse"), fmu.get("fuel"), [fmu.get(f"applied_{a}") for a in AXES],
             [fmu.get(f"planned_{a}") for a in AXES], fmu.thrusters("on")))
    fmu.free()
    return rows


def run_fmi3(fmu3_dir, points, wrench_at, com_at=None, **parameters):
    fmu = Fmu3(fmu3_dir).instantiate().initialize(**parameters)
    rows = []
    for t in points[1:]:
        fmu.set_wrench(wrench_at(fmu.time))
        set_com(fmu, com_at)
        assert fmu.step_to(t) == (0, False)
        rows.append(
            (fmu.get("impulse"), fmu.get("fuel"), [fmu.get(f"applied_{a}") for a in AXES],
             [fmu.get(f"planned_{a}") for a in AXES], fmu.get("on")))
    fmu.free()
    return rows


@pytest.mark.parametrize("steps, allocator, modulator, moving_com", [
    ("fixed", "milp", "pwm", False), ("random", "qp", "pwpf", False),
    ("random", "lp", "sigma_delta", False), ("random", "ipi", "pwm", True),
])
def test_fmi2_and_fmi3_give_bit_identical_outputs(fmu_dir, fmu3_dir, steps, allocator, modulator,
                                                  moving_com):
    rng = np.random.default_rng(7)
    if steps == "fixed":
        points = [k * H for k in range(0, 600)]
    else:
        points = list(np.cumsum(np.concatenate([[0.0], rng.uniform(0.2, 12.0, 400) * H])))
    wrench_at = wrench_schedule(3, 20, 0.1)
    com_at = com_schedule(5, 12, 0.17) if moving_com else None
    parameters = {"allocator": allocator, "modulator": modulator}
    fmi2 = run_fmi2(fmu_dir, points, wrench_at, com_at, **parameters)
    fmi3 = run_fmi3(fmu3_dir, points, wrench_at, com_at, **parameters)
    if moving_com:  # the centre of mass input reaches the allocation in both versions
        assert run_fmi2(fmu_dir, points, wrench_at, **parameters) != fmi2
    assert fmi2 == fmi3  # floats compare exactly
    assert fmi2[-1][1] > 0, "the run fired thrusters"


# -------------------------------------------------------------------------------------------
# early return at valve edges


def slot_reference(fmu3_dir, wrench_at, t_end):
    """Slot-by-slot run without early return: `on` of every slot that begins before t_end."""
    fmu = Fmu3(fmu3_dir).instantiate().initialize(allocator="milp")
    on = []
    for k in range(int(t_end * F_PWM) + 1):
        fmu.set_wrench(wrench_at(fmu.time))
        fmu.step_to((k + 1) / F_PWM)
        on.append(tuple(fmu.get("on")))
    fmu.free()
    return on


def grid_run(fmu3_dir, wrench_at, points, early_return):
    """Steps to each of `points`; returns the early-return times and the final impulses, and
    checks that the thrust is constant between two communication points."""
    fmu = Fmu3(fmu3_dir, early_return=early_return).instantiate().initialize(allocator="milp")
    returns, k = [], 1
    while k < len(points):
        before, t0 = fmu.get("impulse"), fmu.time
        fmu.set_wrench(wrench_at(fmu.time))
        status, early = fmu.step_to(points[k])
        assert status == 0
        if early:
            returns.append(fmu.time)
            thrust, after = fmu.get("thrust"), fmu.get("impulse")
            assert np.allclose(np.subtract(after, before), np.multiply(thrust, fmu.time - t0),
                               rtol=0, atol=1e-12), "thrust constant during the step"
        else:
            k += 1
    impulse = fmu.get("impulse")
    fmu.free()
    return returns, impulse


def test_early_return_hits_every_valve_edge_of_a_10_s_run(fmu3_dir):
    t_end = 10.0
    points = [0.2 * k for k in range(51)]  # master steps of 0.2 s cross every other tick
    # changes on master points that are ticks; strong enough to keep valves open across ticks
    wrench_at = wrench_schedule(11, 17, 0.6, scale=3.0)
    on = slot_reference(fmu3_dir, wrench_at, t_end)
    edges = {b for b in range(1, len(on)) if on[b] != on[b - 1] and b < t_end * F_PWM}
    on_points = {round(p * F_PWM) for p in points if abs(p * F_PWM - round(p * F_PWM)) < 1e-6}
    assert len(edges) > 50

    returns, impulse = grid_run(fmu3_dir, wrench_at, points, early_return=True)
    boundaries = [round(t * F_PWM) for t in returns]
    assert all(t == b / F_PWM for t, b in zip(returns, boundaries)), "exactly the slot boundary"
    assert set(boundaries) == edges - on_points, "every edge inside a step, and only those"
    assert len(boundaries) == len(set(boundaries)) == len(edges - on_points)
    assert any(b % 100 == 0 for b in boundaries), "some edges fall on control ticks"
    no_returns, plain_impulse = grid_run(fmu3_dir, wrench_at, points, early_return=False)
    assert no_returns == [] and impulse == plain_impulse


def test_without_early_return_steps_are_those_of_fmi2(new_fmu3):
    fmu = new_fmu3(early_return=False).initialize(allocator="pinv")
    fmu.set_wrench([6.0, 0, 0, 0, 0, 0])
    assert fmu.step_to(1.0) == (0, False)
    assert fmu.time == 1.0 and fmu.get("fuel") > 0


def test_fmpy_simulate_fmu_with_early_return(fmu3_path):
    plain = fmpy.simulate_fmu(str(fmu3_path), stop_time=0.9, output_interval=0.3,
                              start_values={"Fx": 8.0, "allocator": 1}, output=["fuel"])
    early = fmpy.simulate_fmu(str(fmu3_path), stop_time=0.9, output_interval=0.3,
                              start_values={"Fx": 8.0, "allocator": 1}, output=["fuel"],
                              early_return_allowed=True)
    events = fmpy.simulate_fmu(str(fmu3_path), stop_time=0.9, output_interval=0.3,
                               start_values={"Fx": 8.0, "allocator": 1}, output=["fuel"],
                               use_event_mode=True)
    assert len(early) > len(plain)
    assert early["fuel"][-1] == plain["fuel"][-1] == events["fuel"][-1] > 0


# -------------------------------------------------------------------------------------------
# robustness of the FMI 3 ABI


def test_fmi3_call_order_array_sizes_and_structural_parameter_errors(new_fmu3):
    fmu = new_fmu3()
    with pytest.raises(FMICallException):
        fmu.do_step(0.0, H)
    assert fmu.errors()[-1] == (
        "fmi3DoStep: illegal call sequence: not allowed in state Instantiated "
        "(allowed in: StepMode)")
    with pytest.raises(FMICallException):
        fmu.set("n_thrusters", 25)
    assert "n_thrusters" in fmu.errors()[-1] and "24 thrusters" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.set("allocator", 13)
    assert "allocator" in fmu.errors()[-1] and "13" in fmu.errors()[-1]
    fmu.initialize(allocator="pinv")
    with pytest.raises(FMICallException):
        fmu.slave.getFloat64([fmu.vr["thrust"]], 23)
    assert "nValues = 23 is too small" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.slave.getFloat64([fmu.vr["thrust"], fmu.vr["fuel"]], 26)
    assert "nValues = 26 does not match the 25 value(s)" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.slave.getInt32([fmu.vr["allocator"]])
    assert "fmi3GetInt64/fmi3SetInt64" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.set("u_max", 5.0)
    assert "fixed parameter" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.slave.getFloat32([fmu.vr["fuel"]])
    assert "'fuel'" in fmu.errors()[-1] and "is a Float64" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.do_step(0.5, H)
    assert "does not continue" in fmu.errors()[-1]


def test_configuration_mode_sets_only_the_structural_parameter_and_it_is_fixed_later(new_fmu3):
    """FMI 3.0 section 3.2.2: Configuration Mode is for structural parameters only; after
    initialization a fixed structural parameter is not settable (like every fixed parameter)."""
    fmu = new_fmu3()
    fmu.slave.enterConfigurationMode()
    fmu.set("n_thrusters", 24)
    for name, value in [("u_max", 5.0), ("Fx", 1.0), ("available", [False] * 24)]:
        with pytest.raises(FMICallException):
            fmu.set(name, value)
        assert f"'{name}'" in fmu.errors()[-1], fmu.errors()
        assert "Configuration Mode admits only structural parameters" in fmu.errors()[-1]
    fmu.slave.exitConfigurationMode()
    fmu.initialize(u_max=5.0)
    assert fmu.get("u_max") == 5.0 and fmu.get("Fx") == 0.0
    assert fmu.get("available") == [True] * 24, "the refused values were not stored"
    with pytest.raises(FMICallException):
        fmu.set("n_thrusters", 24)
    assert "'n_thrusters'" in fmu.errors()[-1]
    assert "structural parameter and initialization has ended" in fmu.errors()[-1]
    assert fmu.step_to(0.3) == (0, False), "the refusals leave the instance usable"


@pytest.mark.parametrize("path, says", [
    ("", "resourcePath is empty"),
    ("resources/", "resourcePath 'resources/' is not an absolute path"),
    ("file://server/fmu/resources/", "resourcePath 'file://server/fmu/resources/' names the remote host"),
])
def test_a_resource_path_that_is_not_an_absolute_path_is_refused_naming_resource_path(fmu3_dir, path, says):
    fmu = Fmu3(fmu3_dir)
    fmu.slave.logMessage = fmu3_support._LOGGER
    instance = fmu.slave.fmi3InstantiateCoSimulation(
        b"tmf3", fmu.md.guid.encode(), path.encode(), False, False, False, False, None, 0,
        ctypes.c_void_p(fmu.key), fmu3_support._LOGGER, fmpy.fmi3.fmi3IntermediateUpdateCallback(),
    )
    assert not instance
    assert fmu.errors()[-1].startswith(f"fmi3InstantiateCoSimulation: {says}"), fmu.errors()
    assert "fmuResourceLocation" not in fmu.errors()[-1]


def test_fmi3_no_step_ends_past_a_defined_stop_time(new_fmu3):
    """FMI 3.0 section 2.3.4: stepping past the stopTime of fmi3EnterInitializationMode is an
    error, and so is a stop time before the start time."""
    fmu = new_fmu3()
    with pytest.raises(FMICallException):
        fmu.slave.enterInitializationMode(startTime=1.0, stopTime=0.5)
    assert "stopTime = 0.5 is invalid" in fmu.errors()[-1], fmu.errors()
    fmu.slave.enterInitializationMode(startTime=0.0, stopTime=0.6)
    fmu.slave.exitInitializationMode()
    assert fmu.step_to(0.3) == (0, False) and fmu.step_to(0.6) == (0, False)
    with pytest.raises(FMICallException):
        fmu.do_step(0.6, H)
    assert "past stopTime = 0.6 s" in fmu.errors()[-1], fmu.errors()


def test_fmi3_states_restore_bit_identically_and_reset(new_fmu3):
    fmu = new_fmu3().initialize(allocator="qp", modulator="pwpf")
    fmu.set("available", [i != 3 for i in range(24)])
    fmu.set_wrench([5.0, 3.0, -4.0, 1.0, -1.0, 2.0])
    fmu.step_to(0.4)
    state = fmu.slave.getFMUState()
    serialized = fmu.slave.serializeFMUState(state)
    fmu.step_to(0.9)
    first = (fmu.get("impulse"), fmu.get("assigned"))
    fmu.slave.setFMUState(state)
    fmu.time = 0.4
    fmu.step_to(0.9)
    assert (fmu.get("impulse"), fmu.get("assigned")) == first
    other = new_fmu3()
    restored = other.slave.deserializeFMUState(serialized)
    other.slave.setFMUState(restored)
    other.time = 0.4
    other.step_to(0.9)
    assert (other.get("impulse"), other.get("assigned")) == first
    assert first[1][3] == 0.0, "thruster 4 unavailable"
    fmu.slave.freeFMUState(state)
    fmu.slave.reset()
    fmu.slave.enterInitializationMode(startTime=0.0)
    assert fmu.get("allocator") == 8 and fmu.get("available") == [True] * 24
    assert fmu.get("fuel") == 0.0


def start_values(fmu):
    """The start value of every variable that has one, parsed from modelDescription.xml by
    fmpy (arrays as lists), in the Python type its Get function returns."""
    values = {}
    for name, v in fmu.variables.items():
        if v.start is None:
            continue
        items = str(v.start).split()
        if v.type == "Boolean":
            parsed = [item in ("true", "1") for item in items]
        elif v.type == "Float64":
            parsed = [float(item) for item in items]
        else:
            parsed = [int(item) for item in items]
        values[name] = parsed if v.dimensions else parsed[0]
    return values


def test_fmi3_get_reads_the_start_values_in_instantiated_and_configuration_mode(new_fmu3):
    """FMI 3.0 section 2.3.3 (State: Instantiated, "Get variable start values as defined in
    modelDescription.xml": fmi3Get{VariableType}); FMI 2.0 did not allow it, FMI 3.0 does
    (modelica/fmi-standard#1278)."""
    fmu = new_fmu3()
    starts = start_values(fmu)
    assert {"u_max", "allocator", "n_thrusters", "available", "Fx", "com_x"} <= set(starts)
    for name, start in starts.items():
        assert fmu.get(name) == start, name
    assert fmu.errors() == []
    fmu.set("u_max", 6.5)
    fmu.set("available", [i % 2 == 0 for i in range(24)])
    assert fmu.get("u_max") == 6.5 and fmu.get("available") == [i % 2 == 0 for i in range(24)]
    fmu.slave.enterConfigurationMode()
    assert fmu.get("n_thrusters") == 24
    fmu.slave.exitConfigurationMode()
    with pytest.raises(FMICallException):
        fmu.slave.getInt32([fmu.vr["u_max"]])
    assert "'u_max'" in fmu.errors()[-1] and "is a Float64" in fmu.errors()[-1], fmu.errors()
    fmu.initialize()
    assert fmu.get("u_max") == 6.5, "a value set in Instantiated is the one initialized"


def test_fmi2_get_stays_refused_before_initialization(new_fmu):
    """FMI 2.0 section 4.2.4: fmi2GetXXX is not allowed in state instantiated."""
    fmu = new_fmu()
    with pytest.raises(FMICallException):
        fmu.get("u_max")
    assert "not allowed in state Instantiated" in fmu.errors()[-1], fmu.errors()



def test_a_corrupted_serialized_state_is_refused_not_restored(new_fmu3):
    """A blob with any one digit changed (a bit flip in storage or transfer) must not restore
    silently: before the checksum, 1 in 9 such blobs restored and went on with other thrust
    levels, impulses or counters (the plan levels are float bit patterns, any digit is valid)."""
    fmu = new_fmu3().initialize(allocator="lp", modulator="pwpf")
    fmu.set_wrench([5.0, 3.0, -4.0, 1.0, -1.0, 2.0])
    fmu.step_to(0.45)
    state = fmu.slave.getFMUState()
    blob = bytes(fmu.slave.serializeFMUState(state))
    fmu.slave.freeFMUState(state)
    other = new_fmu3()
    text = blob.decode()
    digits = [i for i, c in enumerate(text) if c.isdigit()]
    assert len(digits) > 2000
    refused = 0
    for i in digits[::23]:
        corrupted = text[:i] + str((int(text[i]) + 1) % 10) + text[i + 1:]
        with pytest.raises(FMICallException):
            other.slave.deserializeFMUState(corrupted.encode())
        message = other.errors()[-1]
        assert message.startswith("fmi3DeserializeFMUState: "), message
        assert any(why in message for why in ("checksum", "format", "instantiation token",
                                               "GUID", "not a serialized state")), message
        refused += 1
    assert refused > 90
    errors = len(other.errors())
    restored = other.slave.deserializeFMUState(blob)
    other.slave.setFMUState(restored)
    other.time = 0.45
    fmu.step_to(0.9)
    other.step_to(0.9)
    assert other.get("impulse") == fmu.get("impulse") and len(other.errors()) == errors


def test_a_state_saved_in_event_mode_is_refused_by_an_instance_without_event_mode(new_fmu3,
                                                                                  fmu3_dir):
    """FMI 3.0 section 2.3.1: with eventModeUsed = false the FMU never is in Event Mode; a
    deserialized state of an instance that used it put the instance there, and its next
    fmi3DoStep failed as an illegal call sequence the importer never made."""
    events = Fmu3(fmu3_dir).instantiate(event_mode=True)
    try:
        events.slave.enterInitializationMode(startTime=0.0)
        events.slave.exitInitializationMode()
        in_event_mode = events.slave.getFMUState()
        event_blob = events.slave.serializeFMUState(in_event_mode)
        events.slave.enterStepMode()
        in_step_mode = events.slave.getFMUState()
        step_blob = events.slave.serializeFMUState(in_step_mode)
    finally:
        events.free()
    plain = new_fmu3()
    with pytest.raises(FMICallException):
        plain.slave.deserializeFMUState(event_blob)
    message = plain.errors()[-1]
    assert "Event Mode" in message and "eventModeUsed = false" in message, message
    restored = plain.slave.deserializeFMUState(step_blob)
    plain.slave.setFMUState(restored)
    plain.set_wrench([4.0, 0, 0, 0, 0, 0])
    assert plain.step_to(0.3) == (0, False)


def test_a_refused_set_call_writes_none_of_its_values(new_fmu3):
    """A set call refused for one of its variables wrote the ones before it: Fx took effect
    from fmi3SetFloat64([Fx, u_max]) after initialization, com_x from a call whose com_y was
    NaN (its message says the previous value stays in effect), allocator from a call with an
    invalid modulator item."""
    fmu = new_fmu3()
    with pytest.raises(FMICallException):
        fmu.slave.setInt64([fmu.vr["allocator"], fmu.vr["modulator"]], [5, 9])
    assert "'modulator'" in fmu.errors()[-1]
    fmu.initialize()
    assert (fmu.get("allocator"), fmu.get("modulator")) == (8, 3)
    with pytest.raises(FMICallException):
        fmu.slave.setFloat64([fmu.vr["Fx"], fmu.vr["u_max"]], [4.0, 5.0])
    assert "'u_max'" in fmu.errors()[-1] and "fixed parameter" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.slave.setFloat64([fmu.vr["com_x"], fmu.vr["com_y"]], [0.01, float("nan")])
    assert "'com_y'" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.slave.setBoolean([fmu.vr["available"], fmu.vr["on"]], [False] * 48)
    assert "'on'" in fmu.errors()[-1] and "output" in fmu.errors()[-1]
    assert fmu.get("Fx") == 0.0 and fmu.get("com_x") == 0.0
    assert fmu.get("available") == [True] * 24
    assert fmu.step_to(0.3) == (0, False) and fmu.get("fuel") == 0.0, "no command took effect"
    fmu.slave.setFloat64([fmu.vr["Fx"], fmu.vr["com_x"]], [4.0, 0.01])
    assert fmu.get("Fx") == 4.0 and fmu.get("com_x") == 0.01


def test_fmi3_evaluate_discrete_states_is_ignored_in_event_mode(fmu3_dir):
    """FMI 3.0 section 2.3.5 (State: Event Mode): with providesEvaluateDiscreteStates = false
    fmi3EvaluateDiscreteStates "is ignored"; it returned fmi3Error. Outside Event Mode it is
    still an illegal call."""
    fmu = Fmu3(fmu3_dir).instantiate(event_mode=True)
    try:
        evaluate = fmu.slave.fmi3EvaluateDiscreteStates
        with pytest.raises(FMICallException):
            evaluate(fmu.slave.component)
        assert "illegal call sequence" in fmu.errors()[-1]
        fmu.initialize()
        fmu.set_wrench([4.0, 0, 0, 0, 0, 0])
        errors = len(fmu.errors())
        assert evaluate(fmu.slave.component) == 0 and len(fmu.errors()) == errors
        fmu.slave.updateDiscreteStates()
        fmu.slave.enterStepMode()
        assert fmu.step_to(0.3) == (0, False) and fmu.get("fuel") > 0
    finally:
        fmu.free()
