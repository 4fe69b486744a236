"""Thesis section 4.1: D-control of the 1-D point mass through the ``line2`` FMU.

Setup of section 4.1.3: m = 170 kg, u_max = 10 N, t_mib = 15 ms, v(0) = 2/30 m/s,
f_pwm = 333.3 Hz, K_d = f_ctrl m / c_samp (eq. 4.8), 60 s runs. References:

- eq. 4.13: simple assignment (``lp``, eq. 4.11): ``0 <= v_fin <= c_samp dv_mib`` and the sign
  of v(0) is kept for ``c_samp >= 1``;
- eq. 4.18: counter-thrust (``lp_counter``, eq. 4.14 with the eq. 2.37 gate): ``|v_fin| <=
  c_samp dv_pwm``, five times smaller than eq. 4.13 (``dv_mib / dv_pwm = t_mib f_pwm = 5``);
  counter-thrust needs ``f_ctrl <= 1 / (2 t_mib)`` (eq. 4.16), so the grid stops at 33.33 Hz;
- :func:`tmf_sim.bounds.discrete_d_control`: the thesis' own interval-by-interval model of
  this experiment (eqs. 4.8, 4.11, 4.14, 2.37, 2.50-2.54) in plain arithmetic.

The velocity of the point mass is exact for any master step (it integrates the delivered
impulse), so these runs use one communication step per control interval;
``test_closed_loop_master_step.py`` shows that the step does not matter.
"""

from __future__ import annotations

import numpy as np
import pytest
from closed_loop_fixtures import line2_factory, line2_fmu  # noqa: F401
from tmf_sim import bounds
from tmf_sim.scenarios import C_SAMP_GRID, F_CTRL_GRID, F_PWM, LINE_MASS, DControlCase, run_d_control

DV_MIB = bounds.dv_mib(10.0, 0.015, LINE_MASS)
DV_PWM = bounds.dv_pwm(10.0, F_PWM, LINE_MASS)
COUNTER_F_CTRL = tuple(f for f in F_CTRL_GRID if f <= 1.0 / (2 * 0.015) * (1 + 1e-9))  # eq. 4.16

SIMPLE_FAST = [(F_CTRL_GRID[0], 10.0), (F_CTRL_GRID[2], 1.0), (F_CTRL_GRID[6], 10.0)]
COUNTER_FAST = [(F_CTRL_GRID[1], 10.0), (F_CTRL_GRID[5], 5.0)]
SIMPLE_FULL = [(f, c) for f in F_CTRL_GRID for c in C_SAMP_GRID]
COUNTER_FULL = [(f, c) for f in COUNTER_F_CTRL for c in C_SAMP_GRID]


def _run(factory, f_ctrl, c_samp, allocator, extra=(), f_pwm=F_PWM):
    case = DControlCase(f_ctrl=f_ctrl, c_samp=c_samp, allocator=allocator, extra=extra, f_pwm=f_pwm)
    record = run_d_control(factory, case, master_step=1.0 / f_ctrl)
    return case, record


def _assert_matches_discrete_model(case, record, counter_thrust):
    v_model, fuel_model, _ = bounds.discrete_d_control(
        case.v0, case.mass, case.f_ctrl, case.f_pwm, case.c_samp, case.duration, counter_thrust)
    assert record.states[-1, 1] == pytest.approx(v_model, abs=1e-9)
    assert record.total_fuel() == pytest.approx(fuel_model, abs=1e-6)


def _check_simple_assignment(factory, f_ctrl, c_samp):
    case, record = _run(factory, f_ctrl, c_samp, "lp")
    velocity = record.states[:, 1]
    v_final = velocity[-1]
    assert 0.0 <= v_final <= bounds.v_final_simple(c_samp, DV_MIB) * (1 + 1e-9), v_final  # eq. 4.13
    assert velocity.min() >= 0.0, "the simple assignment must not reverse the velocity (c_samp >= 1)"
    # only the braking thruster fires: the fuel is the momentum removed (section 4.1.3)
    assert record.total_fuel() == pytest.approx(case.mass * (case.v0 - v_final), rel=1e-9)
    _assert_matches_discrete_model(case, record, counter_thrust=False)


def _check_counter_thrust(factory, f_ctrl, c_samp):
    case, record = _run(factory, f_ctrl, c_samp, "lp_counter")
    v_final = record.states[-1, 1]
    assert abs(v_final) <= bounds.v_final_counter(c_samp, DV_PWM) * (1 + 1e-9), v_final  # eq. 4.18
    _assert_matches_discrete_model(case, record, counter_thrust=True)


@pytest.mark.parametrize("f_ctrl,c_samp", SIMPLE_FAST)
def test_simple_assignment_stops_within_eq_4_13(line2_factory, f_ctrl, c_samp):
    _check_simple_assignment(line2_factory, f_ctrl, c_samp)


@pytest.mark.parametrize("f_ctrl,c_samp", COUNTER_FAST)
def test_counter_thrust_stops_within_eq_4_18(line2_factory, f_ctrl, c_samp):
    _check_counter_thrust(line2_factory, f_ctrl, c_samp)


@pytest.mark.slow
@pytest.mark.parametrize("f_ctrl,c_samp", SIMPLE_FULL)
def test_simple_assignment_full_grid(line2_factory, f_ctrl, c_samp):
    _check_simple_assignment(line2_factory, f_ctrl, c_samp)


@pytest.mark.slow
@pytest.mark.parametrize("f_ctrl,c_samp", COUNTER_FULL)
def test_counter_thrust_full_grid(line2_factory, f_ctrl, c_samp):
    _check_counter_thrust(line2_factory, f_ctrl, c_samp)


def test_counter_thrust_ends_markedly_slower_than_the_simple_assignment(line2_factory):
    """Over a reduced grid the counter-thrust final speeds are at least twice smaller: the
    bounds differ by t_mib f_pwm = 5 (eqs. 4.13/4.18); 2 leaves room for where in its band a
    run happens to stop."""
    grid = [(F_CTRL_GRID[1], 10.0), (F_CTRL_GRID[2], 5.0), (F_CTRL_GRID[4], 10.0)]
    simple = [abs(_run(line2_factory, f, c, "lp")[1].states[-1, 1]) for f, c in grid]
    counter = [abs(_run(line2_factory, f, c, "lp_counter")[1].states[-1, 1]) for f, c in grid]
    assert np.mean(counter) * 2.0 <= np.mean(simple)


@pytest.mark.parametrize("f_ctrl,c_samp", [(F_CTRL_GRID[2], 10.0), (F_CTRL_GRID[1], 5.0)])
def test_milp_on_the_pair_is_counter_thrust_and_stops_within_eq_4_18(line2_factory, f_ctrl, c_samp):
    """Section 4.1: for this configuration the counter-thrust assignment equals the MILP solution.
    MILP1 with the thesis weights (k1 = 1, k2 = 0.01) never takes the dead-zone piece while
    counter-thrust realises the command (issue 9.2: with the bare n u_dead of eq. 2.16 the two
    tied on line2 and the dead-zone thrust was cut), so the final velocity obeys eq. 4.18 and
    equals the thesis' interval model with counter-thrust. Below u_disc MILP1 still counter-fires
    (eq. 2.37's gate is LP3's, not the MILP's), which the PWM floors to no net impulse: the
    velocity is the model's, the fuel is higher."""
    case, record = _run(line2_factory, f_ctrl, c_samp, "milp")
    v_final = record.states[-1, 1]
    assert abs(v_final) <= bounds.v_final_counter(c_samp, DV_PWM) * (1 + 1e-9), v_final  # eq. 4.18
    v_model, fuel_model, _ = bounds.discrete_d_control(
        case.v0, case.mass, case.f_ctrl, case.f_pwm, case.c_samp, case.duration, True)
    assert v_final == pytest.approx(v_model, abs=1e-9)
    assert record.total_fuel() >= fuel_model - 1e-6


@pytest.mark.parametrize("allocator", ["milp", "milp_band"])
def test_milp_with_a_dominant_dead_zone_penalty_is_counter_thrust(line2_factory, allocator):
    """With k1 = 0.5 the penalty n u_dead is twice the counter-thrust fuel, as section 2.3.3
    intends ('never considered as the optimal option'); then the MILP realises eq. 4.14 and
    the final velocity obeys eq. 4.18."""
    _, record = _run(line2_factory, F_CTRL_GRID[2], 5.0, allocator, extra=(("k1", 0.5),))
    assert abs(record.states[-1, 1]) <= bounds.v_final_counter(5.0, DV_PWM) * (1 + 1e-9)


def test_fuel_of_the_two_assignments_matches_section_4_1_3(line2_factory):
    """Section 4.1.3, f_ctrl = 6.67 Hz, c_samp = 10, 60 s: about 10 N s (simple) and 28 N s
    (counter-thrust), ratio 2.8. The ratio depends on f_pwm (the counter-thrust phase lasts
    until K_d v < u_disc); the thesis' numbers are those of f_pwm = 10 kHz, where
    :func:`bounds.discrete_d_control` gives 9.95 and 27.2 N s. At 333.3 Hz the same model gives
    9.84 and 17.04 N s (checked in ``test_fuel_at_333_hz_follows_the_discrete_model``)."""
    f_ctrl, f_pwm = F_CTRL_GRID[2], 10000.0
    _, simple = _run(line2_factory, f_ctrl, 10.0, "lp", f_pwm=f_pwm)
    _, counter = _run(line2_factory, f_ctrl, 10.0, "lp_counter", f_pwm=f_pwm)
    assert simple.total_fuel() == pytest.approx(10.0, rel=0.2)
    assert counter.total_fuel() == pytest.approx(28.0, rel=0.2)
    assert counter.total_fuel() / simple.total_fuel() == pytest.approx(2.8, rel=0.2)


def test_fuel_at_333_hz_follows_the_discrete_model(line2_factory):
    f_ctrl = F_CTRL_GRID[2]
    fuel = {}
    for allocator, counter_thrust in [("lp", False), ("lp_counter", True)]:
        case, record = _run(line2_factory, f_ctrl, 10.0, allocator)
        _assert_matches_discrete_model(case, record, counter_thrust)
        fuel[allocator] = record.total_fuel()
    # eq. 4.19: stopping v(0) completely with one thruster costs m v(0) = 11.3 N s; the simple
    # assignment stops early and needs less, counter-thrust wastes fuel and needs more
    assert fuel["lp"] < bounds.braking_fuel(case.v0, case.mass) < fuel["lp_counter"]
