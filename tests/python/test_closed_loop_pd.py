"""Thesis section 4.2: PD position hold and trajectory following through the ``line2`` FMU.

m = 170 kg, simple assignment (``lp``, eq. 4.11), PWM at 333.3 Hz, critically damped gains
``K_d = 2 sqrt(m K_p)`` (eq. 4.22). References:

- eq. 4.43: limit-cycle width ``x1 - x2 = 2 u_dead / K_p - 2 sqrt(m / K_p) dv_mib``; the tests
  pick K_p from a desired width (the inverse of eq. 4.43) and require K_p <= m f_ctrl^2 / 4
  (eq. 4.47). Setup of Fig. 4.11: hold x_d starting at x_d with v(0) = d dv_mib. The measured
  x1 (x2) is the mean position at the control ticks that start a negative (positive) firing;
- section 4.2.3: at f_ctrl = 66.67 Hz every pulse lasts one interval = t_mib, velocities stay
  multiples of dv_mib and the body stops: no limit cycle;
- eq. 4.24: the ideal continuous PD loop (scipy ``lsim``), against which the section compares
  the contouring error x_des - x.

These runs use the default master step 1/f_pwm, which integrates the position exactly.
"""

from __future__ import annotations

import numpy as np
import pytest
from closed_loop_fixtures import line2_factory, line2_fmu  # noqa: F401
from tmf_sim import bounds
from tmf_sim.controllers import Trajectory
from tmf_sim.scenarios import (
    F_CTRL_GRID,
    LINE_MASS,
    firing_tick_positions,
    measured_limit_cycle_width,
    run_pd,
    run_pd_hold,
)

DV_MIB = bounds.dv_mib(10.0, 0.015, LINE_MASS)
HOLD_DURATION = 150.0

LIMIT_CYCLE_FAST = [(F_CTRL_GRID[1], 3e-3, 0.75), (F_CTRL_GRID[2], 2e-3, 0.5)]
LIMIT_CYCLE_FULL = [
    (f_ctrl, width, d)
    for f_ctrl, width in [(F_CTRL_GRID[1], 2e-3), (F_CTRL_GRID[2], 1e-3),
                          (F_CTRL_GRID[3], 1e-3), (F_CTRL_GRID[4], 1e-3), (F_CTRL_GRID[3], 0.5e-3)]
    for d in (0.25, 0.5, 0.75)
]


def _check_limit_cycle(factory, f_ctrl, width, d):
    u_dead = bounds.u_dead(f_ctrl, 0.015, 10.0)
    k_p = bounds.k_p_for_limit_cycle_width(width, LINE_MASS, u_dead, DV_MIB)
    assert k_p <= bounds.k_p_max_no_overreaction(f_ctrl, LINE_MASS), "eq. 4.47 violated by the setup"
    period = bounds.limit_cycle_period(k_p, LINE_MASS, u_dead, DV_MIB, d, 0.015)  # eq. 4.44
    assert period < HOLD_DURATION / 2, "setup: the run must hold two predicted cycles"
    record = run_pd_hold(factory, f_ctrl, k_p, HOLD_DURATION, v0_fraction=d)
    upper, lower = firing_tick_positions(record)
    assert len(upper) >= 2 and len(lower) >= 2, "no repeated limit cycle"
    measured = measured_limit_cycle_width(record, t_from=0.0)
    assert measured == pytest.approx(width, rel=0.25), (measured, width)


@pytest.mark.parametrize("f_ctrl,width,d", LIMIT_CYCLE_FAST)
def test_limit_cycle_width_follows_eq_4_43(line2_factory, f_ctrl, width, d):
    _check_limit_cycle(line2_factory, f_ctrl, width, d)


@pytest.mark.slow
@pytest.mark.parametrize("f_ctrl,width,d", LIMIT_CYCLE_FULL)
def test_limit_cycle_width_full_grid(line2_factory, f_ctrl, width, d):
    _check_limit_cycle(line2_factory, f_ctrl, width, d)


def test_no_limit_cycle_when_the_control_interval_equals_t_mib(line2_factory):
    f_ctrl = F_CTRL_GRID[-1]  # 66.67 Hz: 1 / f_ctrl = t_mib
    k_p = bounds.k_p_from_c_samp(f_ctrl, LINE_MASS, 10.0)  # eq. 4.34
    trajectory = Trajectory(x_hold=0.0).then_move(1.0, 0.1, 5.0)
    record = run_pd(line2_factory, f_ctrl, k_p, trajectory, duration=40.0)
    velocity_in_dv_mib = record.tick_state[:, 1] / DV_MIB  # at the ticks, between pulses
    np.testing.assert_allclose(velocity_in_dv_mib, np.round(velocity_in_dv_mib), atol=1e-9)
    late = record.t[1:] > 25.0
    assert not np.any(record.impulse_increment[late] > 0.0), "thrusters still fire: limit cycle"
    assert abs(record.states[-1, 1]) <= 1e-9 * DV_MIB
    assert record.total_fuel() > 0.0


def test_contouring_error_shrinks_with_larger_k_p(line2_factory):
    """Fig. 4.10/4.15: x_s = 0, x_e = 1 m, t_e = 10 s (eq. 4.32 needs t_e >= 9.9 s)."""
    f_ctrl = F_CTRL_GRID[2]
    assert bounds.min_trajectory_time(1.0, LINE_MASS, 10.0) <= 10.0
    trajectory = Trajectory(x_hold=0.0).then_move(0.0, 1.0, 10.0)
    errors, continuous_errors = [], []
    for k_p in (50.0, 500.0):
        assert k_p <= bounds.k_p_max_no_overreaction(f_ctrl, LINE_MASS)
        record = run_pd(line2_factory, f_ctrl, k_p, trajectory, duration=20.0)
        x_des = trajectory.positions(record.t)
        x_continuous = bounds.continuous_pd_response(
            record.t, x_des, LINE_MASS, k_p, bounds.k_d_critical(LINE_MASS, k_p))
        error = np.abs(x_des - record.states[:, 0]).max()
        continuous = np.abs(x_des - x_continuous).max()
        # section 4.2.3: very similar to the continuous loop; the dead zone may add up to
        # u_dead / K_p (the static deflection of the virtual spring under the unactuated force)
        allowance = 0.25 * continuous + bounds.u_dead(f_ctrl, 0.015, 10.0) / k_p
        assert abs(error - continuous) <= allowance, (k_p, error, continuous)
        errors.append(error)
        continuous_errors.append(continuous)
    assert errors[1] < errors[0]
    assert errors[0] / errors[1] >= 0.5 * continuous_errors[0] / continuous_errors[1]
