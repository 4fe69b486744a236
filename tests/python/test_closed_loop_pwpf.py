"""Thesis section 4.3.1: D-control through the PWPF modulator (``line2`` FMU, simple assignment).

``f_ctrl = 10 K_d / m`` (eq. 4.49) and ``u_max r_min = c_fac K_d dv_mib`` (eq. 4.50). The
modulator fires only for ``K_d v >= r_min u_max``, i.e. ``v >= c_fac dv_mib``, and a firing
removes about ``dv_mib``; with ``c_fac = 1`` the D-control therefore converges to
``|v_fin| <= dv_mib`` (plus one slot's ``dv_pwm`` for the slot-quantised pulse edges) and no
pulse is shorter than t_mib. A last pulse longer than t_mib may overshoot slightly: at
1.11 Hz the final 18 ms pulse leaves v = -0.04 dv_mib, still within the bound.
"""

from __future__ import annotations

import pytest
from closed_loop_fixtures import line2_factory, line2_fmu  # noqa: F401
from tmf_sim import bounds
from tmf_sim.scenarios import F_CTRL_GRID, F_PWM, LINE_MASS, run_pwpf_d_control

DV_MIB = bounds.dv_mib(10.0, 0.015, LINE_MASS)
DV_PWM = bounds.dv_pwm(10.0, F_PWM, LINE_MASS)


@pytest.mark.parametrize("f_ctrl", [F_CTRL_GRID[0], F_CTRL_GRID[1], F_CTRL_GRID[2]])
def test_pwpf_d_control_converges_within_dv_mib(line2_factory, f_ctrl):
    record = run_pwpf_d_control(line2_factory, f_ctrl, c_fac=1.0, duration=60.0,
                                master_step=1.0 / f_ctrl)
    assert abs(record.states[-1, 1]) <= DV_MIB + DV_PWM, record.states[-1, 1] / DV_MIB


@pytest.mark.parametrize("f_ctrl", [F_CTRL_GRID[1]])
def test_pwpf_pulses_respect_t_mib(line2_factory, f_ctrl):
    record = run_pwpf_d_control(line2_factory, f_ctrl, c_fac=1.0, duration=30.0,
                                master_step=1.0 / F_PWM)
    pulses = record.pulses()
    assert pulses, "the PWPF never fired"
    assert min(on_time for _, _, on_time in pulses) >= 0.015 * (1 - 1e-9)
    assert abs(record.states[-1, 1]) < 0.1 * record.states[0, 1]
