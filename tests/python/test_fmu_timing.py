"""Pulses and time semantics of the FMU, observed through fmpy as an importer sees them.

References are computed here, independently of the Rust code: the PWM slot count of eq. 2.54
with the dead zone of eq. 2.50 (thesis section 2.4.2), the mapping matrix B of eqs. 2.1-2.3 from
the layout JSON, and impulses as counted valve slots times u_max / f_pwm. The control ticks lie
at t_start + k / f_ctrl (10/3 Hz, n_disc = 100 slots of 3 ms)."""

from __future__ import annotations

import json
import math
import random

import numpy as np
import pytest

from fmu_support import (
    AXES, F_CTRL, F_PWM, N_DISC, N_MIB, ROOT, T_MIB, U_MAX, expected_pwm_slots, pulses,
)

SLOT_IMPULSE = U_MAX / F_PWM  # N s delivered by one open slot
INTERVALS = 8
SEED = 7


def ref24_b() -> np.ndarray:
    """B of eq. 2.3 (6 x 24): column i = [d_i, r_i x d_i] from layouts/ref24.json."""
    layout = json.loads((ROOT / "layouts" / "ref24.json").read_text())
    columns = []
    for t in layout["thrusters"]:
        r, d = np.array(t["position"]), np.array(t["direction"])
        columns.append(np.concatenate([d, np.cross(r, d)]))
    return np.array(columns).T


def random_wrenches(count: int, seed: int = SEED) -> list[list[float]]:
    """Moderate wrenches (|F_j| <= 6 N, |T_j| <= 3 N m): inside the envelope of ref24."""
    rng = random.Random(seed)
    return [[rng.uniform(-6, 6) for _ in range(3)] + [rng.uniform(-3, 3) for _ in range(3)]
            for _ in range(count)]


def slot_time(slot: int) -> float:
    return slot / F_PWM


def run_by_slots(fmu, wrenches):
    """Steps one slot at a time to exact slot times; the wrench of interval j is set at its
    tick. Returns per-slot histories (valve state, impulses) and per-interval assignments."""
    on, impulse, thrust, n_on, openings, assigned, applied = [], [], [], [], [], [], []
    for j, wrench in enumerate(wrenches):
        fmu.set_wrench(wrench)
        for s in range(N_DISC):
            slot = j * N_DISC + s
            fmu.step_to(slot_time(slot + 1))
            on.append(fmu.thrusters("on"))
            thrust.append(fmu.thrusters("thrust"))
            impulse.append(fmu.thrusters("impulse"))
            n_on.append(fmu.get("n_on"))
            openings.append(fmu.get("valve_openings"))
            applied.append([fmu.get(f"applied_{a}") for a in AXES])
        assigned.append(fmu.thrusters("assigned"))
    return dict(on=np.array(on), impulse=np.array(impulse), thrust=np.array(thrust),
                n_on=np.array(n_on), openings=np.array(openings), assigned=np.array(assigned),
                applied=np.array(applied))


@pytest.fixture(scope="module")
def wrenches():
    return random_wrenches(INTERVALS)


@pytest.fixture(scope="module")
def slot_run(fmu_dir, wrenches):
    from fmu_support import Fmu

    fmu = Fmu(fmu_dir).instantiate().initialize(allocator="milp", modulator="pwm")
    history = run_by_slots(fmu, wrenches)
    fmu.free()
    return history


def test_pulses_are_centred_whole_slots_of_eq_2_54(slot_run):
    on, assigned = slot_run["on"], slot_run["assigned"]
    fired = 0
    for j in range(INTERVALS):
        interval = on[j * N_DISC:(j + 1) * N_DISC]
        for i in range(24):
            expected = expected_pwm_slots(assigned[j][i])
            runs = pulses(interval[:, i])
            if expected == 0:
                assert runs == [], (j, i, assigned[j][i])
                continue
            fired += 1
            # one pulse of floor(n_disc u / u_max) slots, centred (first slot (n_disc - n)/2)
            assert runs == [((N_DISC - expected) // 2, expected)], (j, i, assigned[j][i], runs)
    assert fired >= INTERVALS, "the test wrenches must fire thrusters"


def test_no_pulse_is_shorter_than_t_mib(slot_run):
    for i in range(24):
        for _, length in pulses(slot_run["on"][:, i]):
            assert length * (1 / F_PWM) >= T_MIB - 1e-12
            assert length >= N_MIB


def test_assignments_respect_the_dead_zone(slot_run):
    u_dead = F_CTRL * T_MIB * U_MAX  # eq. 2.50: 0.5 N
    a = slot_run["assigned"]
    assert np.all((a == 0) | (a >= u_dead * (1 - 1e-9)))
    assert np.all(a <= U_MAX * (1 + 1e-12))


def test_impulse_is_slot_count_times_u_max_over_f_pwm(slot_run):
    on, impulse, thrust = slot_run["on"], slot_run["impulse"], slot_run["thrust"]
    counted = np.cumsum(on, axis=0) * SLOT_IMPULSE
    assert np.allclose(impulse, counted, rtol=0, atol=1e-12)
    assert np.array_equal(thrust, on * U_MAX)
    assert np.array_equal(slot_run["n_on"], on.sum(axis=1))
    switches = np.diff(np.vstack([np.zeros((1, 24), bool), on]).astype(int), axis=0) == 1
    assert np.array_equal(slot_run["openings"], np.cumsum(switches.sum(axis=1)))


def test_applied_wrench_is_b_times_the_mean_thrust_of_the_step(slot_run):
    b = ref24_b()
    expected = slot_run["thrust"] @ b.T  # one-slot steps: mean thrust = thrust of the slot
    assert np.allclose(slot_run["applied"], expected, atol=1e-9)


def test_planned_wrench_is_the_mean_of_the_interval(fmu_dir, wrenches):
    from fmu_support import Fmu

    fmu = Fmu(fmu_dir).instantiate().initialize(allocator="milp")
    b = ref24_b()
    for j, wrench in enumerate(wrenches[:3]):
        fmu.set_wrench(wrench)
        fmu.step_to((j + 1) / F_CTRL)
        slots = [expected_pwm_slots(u) for u in fmu.thrusters("assigned")]
        mean_thrust = np.array(slots) * U_MAX / N_DISC  # eq. 2.46 / 2.53
        planned = [fmu.get(f"planned_{a}") for a in AXES]
        assert np.allclose(planned, b @ mean_thrust, atol=1e-9)
        # one step over the whole interval: applied = planned
        applied = [fmu.get(f"applied_{a}") for a in AXES]
        assert np.allclose(applied, planned, atol=1e-9)
    fmu.free()


def reference_impulse(slot_run, t: float) -> np.ndarray:
    """Exact reference impulse at time t: whole slots plus the open fraction of the current."""
    position = t * F_PWM
    whole = int(math.floor(position + 1e-9))
    fraction = max(0.0, position - whole)
    before = slot_run["impulse"][whole - 1] if whole > 0 else np.zeros(24)
    if fraction == 0.0 or whole >= len(slot_run["on"]):
        return before
    return before + slot_run["on"][whole] * SLOT_IMPULSE * fraction


def test_random_step_sizes_reach_the_same_impulses_at_every_tick(fmu_dir, wrenches, slot_run):
    """Communication points: every tick plus random points between them (steps from 0.01 to
    250 slots, most not aligned to slots); inputs change only at ticks."""
    from fmu_support import Fmu

    rng = random.Random(SEED + 1)
    fmu = Fmu(fmu_dir).instantiate().initialize(allocator="milp")
    end = INTERVALS / F_CTRL
    points = {k / F_CTRL for k in range(1, INTERVALS + 1)}
    t = 0.0
    while t < end:
        t += rng.choice([0.01, 0.3, 0.7, 1.5, 37.2, 250.0]) * rng.uniform(0.5, 1.0) / F_PWM
        points.add(min(t, end))
    steps = 0
    for t in sorted(points):
        tick = round(fmu.time * F_CTRL)
        if abs(fmu.time - tick / F_CTRL) < 1e-12 and tick < INTERVALS:
            fmu.set_wrench(wrenches[tick])
        fmu.step_to(t)
        steps += 1
        expected = reference_impulse(slot_run, t)
        assert np.allclose(fmu.thrusters("impulse"), expected, rtol=0, atol=1e-12), t
        if abs(t * F_CTRL - round(t * F_CTRL)) < 1e-12:
            k = round(t * F_CTRL)
            # at a tick: bit-identical to the slot-by-slot run
            assert fmu.thrusters("impulse") == list(slot_run["impulse"][k * N_DISC - 1]), t
    assert steps > 3 * INTERVALS
    fmu.free()


def test_steps_spanning_several_intervals_process_each_tick(fmu_dir):
    """A held wrench, steps of up to 2.6 control intervals ending anywhere in a slot: impulses
    and the instantaneous outputs agree with the slot-by-slot run."""
    from fmu_support import Fmu

    wrench = [3.0, -2.0, 1.0, 0.5, 0.8, -0.4]
    reference = Fmu(fmu_dir).instantiate().initialize(allocator="pinv")
    ref = run_by_slots(reference, [wrench] * INTERVALS)
    reference.free()
    assert ref["on"].any()

    rng = random.Random(SEED + 2)
    fmu = Fmu(fmu_dir).instantiate().initialize(allocator="pinv")
    fmu.set_wrench(wrench)
    slots_done = 0.0
    while True:
        slots_done += rng.randint(0, 260) + rng.choice([0.0, rng.uniform(0.05, 0.95)])
        if slots_done >= INTERVALS * N_DISC:
            break
        t = slots_done / F_PWM
        fmu.step_to(t)
        assert np.allclose(fmu.thrusters("impulse"), reference_impulse(ref, t), atol=1e-12)
        whole = math.floor(slots_done + 1e-9)
        last_slot = whole if slots_done - whole > 1e-6 else whole - 1
        assert fmu.thrusters("on") == list(ref["on"][last_slot]), slots_done
        assert fmu.get("n_on") == int(ref["on"][last_slot].sum())
    fmu.free()


def test_one_hour_at_f_pwm_without_drift_of_the_control_ticks(fmu_dir):
    """3600 s in 1.2 million steps of h = 1/f_pwm with the importer's summed time t += h (which
    drifts by 2e-5 slots over the hour), the wrench alternating between two values at every
    tick the importer believes in: the pulse patterns of the last two intervals are those of
    the first two (no slot lost or gained, no input applied to the wrong interval), and fuel and
    valve openings are exactly 6000 pairs of intervals' worth."""
    from fmu_support import Fmu

    fmu = Fmu(fmu_dir).instantiate().initialize(allocator="pinv")
    wrenches = ([5.0, 3.0, -4.0, 1.0, -1.0, 2.0], [-4.0, 2.0, 5.0, -1.0, 2.0, 0.5])
    set_real = fmu.slave.setReal
    axes = [fmu.vr[a] for a in AXES]
    do_step = fmu.slave._functions["fmi2DoStep"]
    component = fmu.slave.component
    h = 1.0 / F_PWM
    intervals = round(3600 * F_CTRL)
    t = 0.0

    def run_interval(k, record):
        nonlocal t
        set_real(axes, wrenches[k % 2])
        pattern = []
        for _ in range(N_DISC):
            if do_step(component, t, h, 1) != 0:
                pytest.fail(f"fmi2DoStep failed at t = {t}")
            t += h
            if record:
                pattern.append(fmu.thrusters("on"))
        return pattern

    first = [run_interval(0, True), run_interval(1, True)]
    fuel_per_pair = fmu.get("fuel")
    openings_per_pair = fmu.get("valve_openings")
    assert openings_per_pair > 0
    assert first[0] != first[1], "the two wrenches fire differently"
    for k in range(2, intervals - 2):
        run_interval(k, False)
    last = [run_interval(intervals - 2, True), run_interval(intervals - 1, True)]
    assert 1e-8 < abs(t - 3600.0) < 1e-6, "the importer's summed time drifted (by rounding only)"
    assert last == first
    pairs = intervals // 2
    assert fmu.get("fuel") == pytest.approx(pairs * fuel_per_pair, rel=1e-12)
    assert fmu.get("valve_openings") == pairs * openings_per_pair
    slots = np.array(fmu.thrusters("impulse")) / SLOT_IMPULSE
    assert np.allclose(slots, np.round(slots), rtol=0, atol=1e-6), "whole slots only"
    assert fmu.slave.getRealStatus(2) == t  # fmi2LastSuccessfulTime is the importer's time
    fmu.free()


def test_fmpy_simulate_fmu_as_a_user_runs_it(fmu_path):
    """fmpy.simulate_fmu with its defaults (DefaultExperiment stepSize = 1/f_pwm) and an input
    table: every sample lies on a slot boundary, so impulses are whole slots; fuel is their
    sum; n_on counts the open valves."""
    import fmpy

    available = [(f"thruster[{i}].available", np.bool_) for i in range(1, 25)]
    signals = np.array(
        [(t, fx, tz) + (True,) * 24
         for t, fx, tz in [(0.0, 4.0, 0.0), (0.9, 4.0, 0.0), (0.9, -2.0, 1.5), (2.0, -2.0, 1.5)]],
        dtype=[("time", np.float64), ("Fx", np.float64), ("Tz", np.float64)] + available,
    )
    outputs = ["fuel", "n_on", "status"] + [f"thruster[{i}].impulse" for i in range(1, 25)] + [
        f"thruster[{i}].on" for i in range(1, 25)]
    result = fmpy.simulate_fmu(str(fmu_path), stop_time=2.0, input=signals, output=outputs)
    assert len(result) == round(2.0 * F_PWM) + 1
    impulses = np.array([result[f"thruster[{i}].impulse"] for i in range(1, 25)]).T
    on = np.array([result[f"thruster[{i}].on"] for i in range(1, 25)]).T
    slots = impulses / SLOT_IMPULSE
    assert np.allclose(slots, np.round(slots), atol=1e-6)
    assert np.allclose(result["fuel"], impulses.sum(axis=1), atol=1e-12)
    assert np.array_equal(result["n_on"], on.sum(axis=1))
    assert result["fuel"][-1] > 0 and np.all(np.diff(result["fuel"]) >= 0)
    assert set(result["status"]) <= {0, 1, 2}


def run_from_start(fmu_dir, start, clock, intervals=20):
    """`intervals` control intervals of 100 one-slot steps from `start`, the master computing its
    points as `start + k h` or `t += h`; interval j's wrench is set at the step the master takes
    to be tick j. Returns per interval the assignments and the impulses at its end."""
    from fmu_support import Fmu

    fmu = Fmu(fmu_dir).instantiate().initialize(start_time=start, allocator="pinv")
    h = 1.0 / F_PWM
    do_step = fmu.slave._functions["fmi2DoStep"]
    commands = random_wrenches(intervals, seed=SEED + 3)
    t = start
    assigned, impulses = [], []
    for k in range(intervals * N_DISC):
        if k % N_DISC == 0:
            fmu.set_wrench(commands[k // N_DISC])
        current = start + k * h if clock == "start + k h" else t
        assert do_step(fmu.slave.component, current, h, 1) == 0, (start, clock, k)
        t = current + h
        if k % N_DISC == 0:
            assigned.append(fmu.thrusters("assigned"))
        if (k + 1) % N_DISC == 0:
            impulses.append(fmu.thrusters("impulse"))
    fmu.free()
    return assigned, impulses


@pytest.mark.parametrize("clock", ["start + k h", "t += h"])
@pytest.mark.parametrize("start", [1e7, 1e8])
def test_every_tick_uses_its_own_command_at_large_start_times(fmu_dir, start, clock):
    """Issue 9 item 6: at startTime = 1e8 an ulp of t is 5e-6 slots; every one of 20 ticks must
    still sample the wrench set for it, so assignments and impulses equal those of the same
    run started at t = 0 bit for bit."""
    reference = run_from_start(fmu_dir, 0.0, "start + k h")
    assert run_from_start(fmu_dir, start, clock) == reference


def test_a_communication_point_that_skips_time_is_an_error(fmu_dir):
    """Issue 9 item 7: after DoStep(1e9, 0.3), DoStep(1e9 + 1.2, 0.3) skips 0.9 s; it fails with
    a message naming both times (it was accepted, simulating 1.2 s more)."""
    from fmpy.fmi1 import FMICallException

    from fmu_support import Fmu

    fmu = Fmu(fmu_dir).instantiate().initialize(start_time=1e9, allocator="pinv")
    fmu.set_wrench([5.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    fmu.do_step(1e9, 0.3)
    fuel = fmu.get("fuel")
    with pytest.raises(FMICallException):
        fmu.do_step(1e9 + 1.2, 0.3)
    message = fmu.errors()[-1]
    assert "1000000001.2" in message and "1000000000.3" in message, message
    assert fmu.get("fuel") == fuel, "nothing was simulated"
    fmu.free()
