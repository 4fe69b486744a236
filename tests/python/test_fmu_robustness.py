"""Robustness of the FMU as an importer experiences it: invalid inputs and parameters, wrong call
orders, bad value references, instantiation failures, resource URIs, FMU states, threads,
reset and logging. Every failure must be fmi2Error (fmpy raises FMICallException) with a logged
message, never a crash of the process."""

from __future__ import annotations

import ctypes
import math
import shutil
import threading
import urllib.parse

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2CallbackFunctions, fmi2CoSimulation, fmi2ModelExchange

from fmu_support import AXES, F_CTRL, F_PWM, N_DISC, Fmu

H = 1.0 / F_PWM
WRENCH = [5.0, 3.0, -4.0, 1.0, -1.0, 2.0]
ERROR = 3


def run_slots(fmu, slots, wrench=WRENCH):
    fmu.set_wrench(wrench)
    statuses = [fmu.step_to(fmu.time + H) for _ in range(slots)]
    return statuses


def initialized(new_fmu, **parameters):
    return new_fmu().initialize(**{"allocator": "pinv", **parameters})


# -------------------------------------------------------------------------------------------
# NaN input


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_non_finite_input_switches_all_thrusters_off_for_that_interval(new_fmu, bad):
    fmu = initialized(new_fmu)
    assert set(run_slots(fmu, N_DISC)) == {0}
    impulse_before = fmu.thrusters("impulse")
    assert fmu.get("fuel") > 0
    fmu.set_wrench([WRENCH[0], bad] + WRENCH[2:])
    statuses = [fmu.step_to(fmu.time + H)]  # the step that starts at tick 1
    assert statuses == [1], "fmi2Warning"
    assert fmu.get("status") == 3
    assert fmu.thrusters("assigned") == [0.0] * 24
    warning = fmu.warnings()[-1]
    assert "NaN or infinite" in warning and "the first at t = 0.3 s" in warning, warning
    statuses += [fmu.step_to(fmu.time + H) for _ in range(N_DISC - 1)]
    assert statuses[1:] == [0] * (N_DISC - 1), "one warning per invalid tick, then OK"
    assert fmu.thrusters("impulse") == impulse_before, "nothing fired in that interval"
    assert fmu.get("n_on") == 0
    # the simulation continues: a valid wrench fires again from the next tick
    assert set(run_slots(fmu, N_DISC)) == {0}
    assert fmu.get("status") != 3 and fmu.get("fuel") > sum(impulse_before)
    assert fmu.get("Fx") == WRENCH[0]


# -------------------------------------------------------------------------------------------
# invalid parameters


@pytest.mark.parametrize(
    "parameters, named",
    [
        ({"u_max": 0.0}, "u_max = 0"),
        ({"u_max": -2.5}, "u_max = -2.5"),
        ({"u_max": math.nan}, "u_max = NaN"),
        ({"t_mib": 0.0}, "t_mib = 0"),
        ({"t_mib": -0.01}, "t_mib = -0.01"),
        ({"f_ctrl": 100.0}, "f_ctrl = 100"),  # > 1 / t_mib = 66.7 Hz
        ({"f_ctrl": 10.0, "f_pwm": 5.0}, "f_pwm = 5"),  # f_pwm < f_ctrl
        ({"f_ctrl": 10.0, "f_pwm": 255.0}, "f_pwm = 255"),  # n_disc = 25.5 with pwm
        ({"f_pwm": math.nan}, "f_pwm = NaN"),
        ({"k1": -1.0}, "k1 = -1"),
        ({"r_min": 1.5}, "r_min = 1.5"),
        ({"u_cut": 20.0}, "u_cut = 20"),
        ({"qp_w_Tz": 0.0}, "qp_w_Tz) = 0"),
        ({"f_ctrl": 1e-300}, "f_ctrl = 1e-300"),  # issue 9 item 5: no "capacity overflow"
        ({"f_pwm": 1e308}, "f_pwm = 1e308"),
        ({"u_max": 1e300}, "u_max = 1e300"),
        ({"f_ctrl": 1.0, "f_pwm": 1e9}, "slot-plan cells"),  # item 4: no 192 GB allocation
    ],
)
def test_invalid_parameters_fail_exit_initialization_naming_them(new_fmu, parameters, named):
    fmu = new_fmu()
    fmu.slave.setupExperiment(startTime=0.0)
    fmu.slave.enterInitializationMode()
    for name, value in parameters.items():
        fmu.set(name, value)
    with pytest.raises(FMICallException) as raised:
        fmu.slave.exitInitializationMode()
    assert raised.value.status == ERROR
    message = fmu.errors()[-1]
    assert message.startswith("fmi2ExitInitializationMode: invalid parameters")
    assert named in message, message
    # only reset helps now; after it, valid parameters work
    with pytest.raises(FMICallException):
        fmu.do_step(0.0, H)
    fmu.slave.reset()
    fmu.initialize(allocator="pinv")
    assert fmu.step(H) == 0


EXTREMES = [math.nan, math.inf, -math.inf, 0.0, -1.0, 5e-324, 1e-300, 1e-7, 1e7, 1e12, 1e308]


def test_every_real_parameter_at_extreme_values_is_used_or_refused_by_name(fmu_dir, capfd):
    """Issue 9 items 4-5: each Real parameter at each extreme value either initializes (and
    steps) or fails fmi2ExitInitializationMode with a message naming it; nothing panics (a
    panic caught at the ABI would print to the host's stderr)."""
    probe = Fmu(fmu_dir)
    parameters = [name for name, v in probe.variables.items()
                  if v.causality == "parameter" and v.type == "Real"]
    assert {"u_max", "t_mib", "f_ctrl", "f_pwm", "qp_w_Fx", "r_min"} <= set(parameters)
    fmu = Fmu(fmu_dir).instantiate()
    for name in parameters:
        for value in EXTREMES:
            fmu.slave.reset()
            fmu.slave.setupExperiment(startTime=0.0)
            fmu.slave.enterInitializationMode()
            fmu.set("allocator", "lp")
            fmu.set(name, value)
            try:
                fmu.slave.exitInitializationMode()
            except FMICallException:
                message = fmu.errors()[-1]
                frequencies = name in ("f_ctrl", "f_pwm", "t_mib") and (
                    "f_ctrl" in message or "f_pwm" in message)
                # a control axis is checked as a row, which the message names element by element
                row = name.startswith("control_axes[") and name in message
                assert f"{name} = " in message or f"{name}) = " in message or frequencies or row, (
                    name, value, message)
                continue
            fmu.time = 0.0
            fmu.set_wrench(WRENCH)
            fmu.step(0.01)
    fmu.free()
    captured = capfd.readouterr()
    assert "panicked" not in captured.err and "overflow" not in captured.err, captured.err


def test_enumeration_values_outside_the_items_are_rejected_when_set(new_fmu):
    fmu = new_fmu()
    for name, value in [("allocator", 0), ("allocator", 13), ("modulator", 6)]:
        with pytest.raises(FMICallException):
            fmu.set(name, value)
        assert name in fmu.errors()[-1] and str(value) in fmu.errors()[-1]
    fmu.set("allocator", "qp")
    assert fmu.initialize().get("allocator") == 11


# -------------------------------------------------------------------------------------------
# call order, value references, types


def test_wrong_call_orders_are_errors_with_a_message(new_fmu):
    fmu = new_fmu()
    with pytest.raises(FMICallException):
        fmu.do_step(0.0, H)  # before initialization
    assert "illegal call sequence" in fmu.errors()[-1]
    assert "fmi2DoStep" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.slave.exitInitializationMode()  # without enterInitializationMode
    with pytest.raises(FMICallException):
        fmu.get("fuel")  # outputs exist from initialization mode on
    fmu.slave.setupExperiment(startTime=0.0)
    fmu.slave.enterInitializationMode()
    with pytest.raises(FMICallException):
        fmu.slave.setupExperiment(startTime=1.0)
    with pytest.raises(FMICallException):
        fmu.slave.enterInitializationMode()
    assert fmu.get("fuel") == 0.0
    fmu.slave.exitInitializationMode()
    with pytest.raises(FMICallException):
        fmu.slave.exitInitializationMode()
    with pytest.raises(FMICallException):
        fmu.set("u_max", 5.0)  # a fixed parameter after initialization
    assert "u_max" in fmu.errors()[-1] and "fixed parameter" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.set("fuel", 1.0)  # an output
    assert "fuel" in fmu.errors()[-1] and "output" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.set("thruster[3].on", True)
    assert fmu.step(H) == 0, "rejected calls leave the instance usable"
    fmu.slave.terminate()
    with pytest.raises(FMICallException):
        fmu.do_step(fmu.time, H)
    with pytest.raises(FMICallException):
        fmu.set("Fx", 1.0)
    assert fmu.get("fuel") >= 0.0, "outputs stay readable after terminate"


def test_bad_communication_points_are_rejected(new_fmu):
    fmu = initialized(new_fmu)
    fmu.step(H)
    with pytest.raises(FMICallException):
        fmu.do_step(fmu.time + 0.5, H)  # does not continue the last point
    assert "does not continue" in fmu.errors()[-1]
    for h in [0.0, -H, math.nan]:
        fmu2 = initialized(new_fmu)
        with pytest.raises(FMICallException):
            fmu2.do_step(0.0, h)
        assert "communicationStepSize" in fmu2.errors()[-1]


def test_no_step_ends_past_a_defined_stop_time(new_fmu):
    """FMI 2.0 section 2.1.6: "if the environment tries to compute past stopTime the FMU has to
    return fmi2Error"; a stop time before the start time is refused by fmi2SetupExperiment."""
    fmu = new_fmu()
    with pytest.raises(FMICallException):
        fmu.slave.setupExperiment(startTime=1.0, stopTime=0.5)
    assert "stopTime = 0.5 is invalid" in fmu.errors()[-1], fmu.errors()
    fmu.slave.setupExperiment(startTime=0.0, stopTime=0.9)
    fmu.slave.enterInitializationMode()
    fmu.slave.exitInitializationMode()
    for t in (0.3, 0.6, 0.9):  # 0.6 + 0.3 = 0.8999999999999999: the stop time, rounded
        assert fmu.step_to(t) == 0
    with pytest.raises(FMICallException):
        fmu.do_step(0.9, H)
    assert "past stopTime = 0.9 s" in fmu.errors()[-1], fmu.errors()


def test_unknown_value_references_and_wrong_types(new_fmu):
    fmu = initialized(new_fmu)
    unknown = len(fmu.vr) + 1000
    for call, values in [(fmu.slave.getReal, None), (fmu.slave.getInteger, None),
                         (fmu.slave.getBoolean, None), (fmu.slave.getString, None)]:
        with pytest.raises(FMICallException):
            call([unknown])
        assert f"unknown value reference {unknown}" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.slave.setReal([unknown], [1.0])
    assert f"unknown value reference {unknown}" in fmu.errors()[-1]
    wrong = [
        (fmu.slave.getBoolean, "Fx"), (fmu.slave.getReal, "thruster[1].on"),
        (fmu.slave.getInteger, "fuel"), (fmu.slave.getReal, "status"),
        (fmu.slave.getReal, "allocator"), (fmu.slave.getString, "Fx"),
    ]
    for call, name in wrong:
        with pytest.raises(FMICallException):
            call([fmu.vr[name]])
        assert f"'{name}'" in fmu.errors()[-1], fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.slave.setBoolean([fmu.vr["Fy"]], [True])
    assert fmu.step(H) == 0
    assert fmu.slave.getReal([]) == []


def test_unsupported_functions_are_errors_not_crashes(new_fmu):
    fmu = initialized(new_fmu)
    with pytest.raises(FMICallException):
        fmu.slave.getDirectionalDerivative([fmu.vr["fuel"]], [fmu.vr["Fx"]], [1.0])
    with pytest.raises(FMICallException):
        fmu.slave.setRealInputDerivatives([fmu.vr["Fx"]], [1], [1.0])
    with pytest.raises(FMICallException):
        fmu.slave.getRealOutputDerivatives([fmu.vr["fuel"]], [1])
    with pytest.raises(FMICallException):
        fmu.slave.cancelStep()
    fmu.step(H)
    assert fmu.slave.getRealStatus(2) == pytest.approx(H)  # fmi2LastSuccessfulTime
    assert fmu.slave.getBooleanStatus(3) is False  # fmi2Terminated
    get_status = fmu.slave._functions["fmi2GetStatus"]  # raw: fmpy raises on fmi2Discard
    assert get_status(fmu.slave.component, 0, ctypes.byref(ctypes.c_int())) == 2  # fmi2Discard


# -------------------------------------------------------------------------------------------
# instantiation


def raw_instantiate(fmu, resource_uri, guid=None, callbacks="default", kind=fmi2CoSimulation):
    """fmi2Instantiate called directly (fmpy's instantiate builds the URI itself)."""
    if callbacks == "default":
        callbacks = ctypes.byref(fmu.callbacks)
    component = fmu.slave.fmi2Instantiate(
        b"raw", kind, (guid or fmu.md.guid).encode(), resource_uri.encode(), callbacks, 0, 0,
    )
    if component:
        fmu.slave.fmi2FreeInstance(component)
    return component


def test_null_callbacks_and_null_logger_are_rejected(fmu_dir):
    fmu = Fmu(fmu_dir)
    uri = (fmu_dir / "resources").as_uri()
    assert raw_instantiate(fmu, uri) is not None
    assert raw_instantiate(fmu, uri, callbacks=None) is None
    no_logger = fmi2CallbackFunctions()
    assert raw_instantiate(fmu, uri, callbacks=ctypes.byref(no_logger)) is None


def test_guid_mismatch_and_model_exchange_are_refused_with_a_message(fmu_dir):
    fmu = Fmu(fmu_dir)
    uri = (fmu_dir / "resources").as_uri()
    assert raw_instantiate(fmu, uri, guid="{00000000-0000-0000-0000-000000000000}") is None
    assert "does not match this FMU's GUID" in fmu.errors()[-1]
    assert raw_instantiate(fmu, uri, kind=fmi2ModelExchange) is None
    assert "co-simulation" in fmu.errors()[-1]


def test_resource_location_uri_forms(fmu_dir, tmp_path):
    spaced = tmp_path / "my fmu dir"
    shutil.copytree(fmu_dir, spaced)
    resources = str(spaced / "resources")
    fmu = Fmu(spaced)
    encoded = urllib.parse.quote(resources)
    assert "%20" in encoded
    for uri in [f"file://{encoded}", f"file:{encoded}", f"file://localhost{encoded}",
                (spaced / "resources").as_uri(), f"file://{encoded}/"]:
        assert raw_instantiate(fmu, uri) is not None, uri
    # fmpy's own instantiate percent-encodes the unzip directory the same way
    slave = Fmu(spaced).instantiate().initialize(allocator="pinv")
    assert slave.step(H) == 0
    slave.free()


def test_missing_or_bad_resources_give_a_clear_error(fmu_dir, tmp_path):
    fmu = Fmu(fmu_dir)
    empty = tmp_path / "empty"
    empty.mkdir()
    assert raw_instantiate(fmu, empty.as_uri()) is None
    message = fmu.errors()[-1]
    assert "layout.json" in message and str(empty) in message, message
    assert raw_instantiate(fmu, "http://example.org/resources") is None
    assert "not a file: URI" in fmu.errors()[-1]
    assert raw_instantiate(fmu, "file:///tmp/%zz") is None
    assert "percent-encoding" in fmu.errors()[-1]
    broken = tmp_path / "broken"
    broken.mkdir()
    (broken / "layout.json").write_text('{"name": "x", "thrusters": [}')
    assert raw_instantiate(fmu, broken.as_uri()) is None
    assert "invalid" in fmu.errors()[-1]


# -------------------------------------------------------------------------------------------
# FMU state, threads, reset


def record(fmu, wrenches, slots_per_wrench=37):
    """Outputs after every step while applying `wrenches` (steps of 1.3 slots, crossing
    ticks), all but solve_time_us."""
    history = []
    for wrench in wrenches:
        fmu.set_wrench(wrench)
        for _ in range(slots_per_wrench):
            fmu.step(1.3 * H)
            history.append(fmu.outputs())
    return history


def same(a, b) -> bool:
    """Bit-identical lists of output dicts (NaN-safe)."""
    if len(a) != len(b):
        return False
    for x, y in zip(a, b):
        for name in x:
            u, v = x[name], y[name]
            if not (u == v or (isinstance(u, float) and math.isnan(u) and math.isnan(v))):
                return False
    return True


PHASES = [WRENCH, [-3.0, 4.0, 1.0, 0.5, 0.5, -1.0], [math.nan] * 6, [1.0, -1.0, 6.0, 0.0, 2.0, 0.0]]


@pytest.mark.parametrize("allocator, modulator", [("milp", "pwm"), ("qp", "pwpf"),
                                                  ("pinv_shift", "sigma_delta")])
def test_saved_state_restores_bit_identically(new_fmu, allocator, modulator):
    fmu = initialized(new_fmu, allocator=allocator, modulator=modulator)
    record(fmu, PHASES[:2])
    state = fmu.slave.getFMUstate()
    t_saved = fmu.time
    first = record(fmu, PHASES)
    fmu.slave.setFMUstate(state)
    fmu.time = t_saved
    second = record(fmu, PHASES)
    assert same(first, second)
    assert any(h["fuel"] > 0 for h in first)
    # serialized: into another, freshly instantiated instance
    serialized = fmu.slave.serializeFMUstate(state)
    fmu.slave.freeFMUstate(state)
    other = new_fmu()
    restored = other.slave.deSerializeFMUstate(serialized)
    other.slave.setFMUstate(restored)
    other.slave.freeFMUstate(restored)
    other.time = t_saved
    third = record(other, PHASES)
    assert same(first, third)
    assert other.get("allocator") == fmu.get("allocator")


def test_serialized_state_of_another_fmu_is_refused(new_fmu, fmu_dir, tmp_path):
    fmu = initialized(new_fmu)
    state = fmu.slave.getFMUstate()
    serialized = fmu.slave.serializeFMUstate(state)
    tampered = serialized.replace(fmu.md.guid.encode(), b"{11111111-1111-1111-1111-111111111111}")
    with pytest.raises(FMICallException):
        fmu.slave.deSerializeFMUstate(tampered)
    assert "GUID" in fmu.errors()[-1]
    with pytest.raises(FMICallException):
        fmu.slave.deSerializeFMUstate(b"garbage")
    fmu.slave.freeFMUstate(state)


def run_alone(fmu_dir, name, wrench, results):
    fmu = Fmu(fmu_dir, instance_name=name).instantiate().initialize(allocator="milp")
    results[name] = record(fmu, [wrench, [-x for x in wrench]], slots_per_wrench=150)
    fmu.free()


def test_two_instances_step_independently_on_two_threads(fmu_dir):
    wrenches = {"a": WRENCH, "b": [2.0, -5.0, 1.0, -1.0, 0.0, 1.5]}
    sequential = {}
    for name, wrench in wrenches.items():
        run_alone(fmu_dir, name, wrench, sequential)
    parallel = {}
    threads = [threading.Thread(target=run_alone, args=(fmu_dir, name, w, parallel))
               for name, w in wrenches.items()]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert set(parallel) == {"a", "b"}
    assert same(parallel["a"], sequential["a"]) and same(parallel["b"], sequential["b"])
    assert not same(parallel["a"], parallel["b"])


def test_each_instance_logs_under_its_own_name(new_fmu):
    alpha = new_fmu(instance_name="alpha")
    beta = new_fmu(instance_name="beta")
    with pytest.raises(FMICallException):
        alpha.do_step(0.0, H)
    assert [m.instance for m in alpha.messages] == ["alpha"] and beta.messages == []
    with pytest.raises(FMICallException):
        beta.get("fuel")
    assert [m.instance for m in beta.messages] == ["beta"] and len(alpha.messages) == 1


def test_reset_returns_to_the_freshly_instantiated_state(new_fmu):
    fresh = initialized(new_fmu)
    expected = record(fresh, PHASES[:2])
    fmu = new_fmu()
    fmu.initialize(allocator="qp", u_max=7.0)
    fmu.set("thruster[2].available", False)
    record(fmu, PHASES)
    fmu.slave.reset()
    fmu.slave.setupExperiment(startTime=0.0)
    fmu.slave.enterInitializationMode()
    assert fmu.get("u_max") == 10.0 and fmu.get("allocator") == 8
    assert fmu.get("thruster[2].available") == 1 and fmu.get("Fx") == 0.0
    assert fmu.get("fuel") == 0.0
    fmu.set("allocator", "pinv")
    fmu.slave.exitInitializationMode()
    fmu.time = 0.0
    assert same(record(fmu, PHASES[:2]), expected)


# -------------------------------------------------------------------------------------------
# availability, start time, logging


def test_unavailable_thruster_leaves_the_allocation_from_the_next_tick(new_fmu):
    fmu = initialized(new_fmu, allocator="milp")
    fmu.set_wrench(WRENCH)
    fmu.step_to(0.5 / F_CTRL)
    before = fmu.thrusters("assigned")
    firing = int(np.argmax(before))
    assert before[firing] > 0
    fmu.set(f"thruster[{firing + 1}].available", False)
    fmu.step_to(1.0 / F_CTRL)
    assert fmu.thrusters("assigned") == before, "the current interval is not re-planned"
    fmu.step_to(1.5 / F_CTRL)
    after = fmu.thrusters("assigned")
    assert after[firing] == 0.0 and sum(after) > 0
    assert np.allclose([fmu.get(f"planned_{a}") for a in AXES], WRENCH, atol=0.2)


def test_ticks_count_from_the_start_time(new_fmu):
    start = 12.345
    fmu = new_fmu().initialize(start_time=start, allocator="milp")
    fmu.set_wrench(WRENCH)
    fmu.step_to(start + 0.5 / F_CTRL)
    assert sum(fmu.thrusters("assigned")) > 0, "tick 0 at the start time"
    planned = [fmu.get(f"planned_{a}") for a in AXES]
    fmu.set_wrench([0.0] * 6)
    fmu.step_to(start + 0.99 / F_CTRL)
    assert [fmu.get(f"planned_{a}") for a in AXES] == planned
    fmu.step_to(start + 1.01 / F_CTRL)
    assert sum(fmu.thrusters("assigned")) == 0, "tick 1 at start + 1/f_ctrl"


def test_log_categories(new_fmu):
    fmu = initialized(new_fmu)
    fmu.step(H)
    assert not [m for m in fmu.messages if m.category == "logEvents"], "off by default"
    fmu.slave.setDebugLogging(True, ["logEvents"])
    fmu.step_to(1.0 / F_CTRL + H)  # crosses tick 1
    events = [m for m in fmu.messages if m.category == "logEvents"]
    assert events and "control tick" in events[-1].message
    with pytest.raises(FMICallException):
        fmu.slave.setDebugLogging(True, ["logNonsense"])
    assert "logNonsense" in fmu.errors()[-1]
    assert fmu.messages[-1].category == "logStatusError"
    fmu.slave.setDebugLogging(False, [])
    count = len(fmu.messages)
    with pytest.raises(FMICallException):
        fmu.slave.getReal([10**6])
    assert len(fmu.messages) == count, "all categories switched off"


@pytest.mark.parametrize("allocator", ["lp", "lp_round", "lp_counter", "milp_tol"])
def test_state_saved_before_the_first_solve_restores(new_fmu, allocator):
    """A state saved right after initialization, and one saved after a NaN command (no LP basis
    kept yet in either), restores and replays the same outputs as the uninterrupted run."""
    fmu = initialized(new_fmu, allocator=allocator, modulator="pwm")
    fresh = fmu.slave.getFMUstate()
    first = record(fmu, PHASES)
    fmu.slave.setFMUstate(fresh)
    fmu.time = 0.0
    assert same(first, record(fmu, PHASES))
    assert any(h["fuel"] > 0 for h in first)
    other = initialized(new_fmu, allocator=allocator, modulator="pwm")
    record(other, [[math.nan] * 6])
    after_nan, t_saved = other.slave.getFMUstate(), other.time
    tail = record(other, PHASES[:2])
    other.slave.setFMUstate(after_nan)
    other.time = t_saved
    assert same(tail, record(other, PHASES[:2]))
