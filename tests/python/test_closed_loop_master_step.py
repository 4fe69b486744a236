"""The closed loop does not depend on the co-simulation master step.

The master cuts communication steps at the control ticks (the FMU samples its inputs there),
and the plants integrate the impulse the FMU reports, so changing the step from 1/f_pwm to
1/f_ctrl or to seeded random lengths must leave the result unchanged:

- velocities, rates and fuel: exactly (up to float round-off), because impulse is additive;
- positions: up to the error of spreading each step's impulse evenly over the step, at most
  ``sum_k |J_k| h_k / (2 m)`` over the steps k with impulse J_k (see :mod:`tmf_sim.plants`),
  computed from the coarse run itself as the tolerance.

A controller with position feedback on ``ref24`` can still switch one MILP decision when a
position differs by that much (the redundant layout has many equally cheap assignments), so
for the 6-DoF pose hold the section 5.3 verdicts are checked for every master step in
``test_closed_loop_6dof.py`` instead of the trajectories.
"""

from __future__ import annotations

import numpy as np
import pytest
from closed_loop_fixtures import line2_factory, line2_fmu, ref24_factory, ref24_fmu  # noqa: F401
from tmf_sim import bounds
from tmf_sim.cosim import RandomStep
from tmf_sim.scenarios import (
    F_CTRL_GRID,
    F_PWM,
    LINE_MASS,
    DControlCase,
    HoldCase,
    measured_limit_cycle_width,
    run_d_control,
    run_pd_hold,
    run_pose_hold,
)


def _master_steps(f_ctrl):
    return {
        "1/f_pwm": 1.0 / F_PWM,
        "1/f_ctrl": 1.0 / f_ctrl,
        "random": RandomStep(low=0.3 / F_PWM, high=0.4 / f_ctrl, seed=20240611),
    }


def _spreading_bound(record, mass, axes):
    """Largest position error from spreading impulses evenly over their steps."""
    return (np.abs(record.wrench_impulse[:, axes]) * record.h[:, None]).sum(axis=0).max() / (2 * mass)


def _turning_bound(record, mass):
    """Largest inertial velocity error from applying each step's force impulse at the mean
    attitude of the step: sum_k |J_k| / m |omega|_max h_k / 2."""
    omega_max = np.linalg.norm(record.states[:, 10:13], axis=1).max()
    force_impulse = np.linalg.norm(record.wrench_impulse[:, 0:3], axis=1)
    return (force_impulse * record.h).sum() * omega_max / (2 * mass)


def test_d_control_is_independent_of_the_master_step(line2_factory):
    case = DControlCase(f_ctrl=F_CTRL_GRID[2], c_samp=5.0, allocator="lp_counter", duration=15.0)
    records = {name: run_d_control(line2_factory, case, step)
               for name, step in _master_steps(case.f_ctrl).items()}
    reference = records["1/f_pwm"]
    for name, record in records.items():
        np.testing.assert_allclose(record.tick_state[:, 1], reference.tick_state[:, 1], atol=1e-12,
                                   err_msg=name)
        assert record.total_fuel() == pytest.approx(reference.total_fuel(), abs=1e-9), name


def test_pd_limit_cycle_is_independent_of_the_master_step(line2_factory):
    """Positions differ by at most the spreading bound P, so a firing threshold may be crossed
    one tick earlier or later: each firing position moves by at most P + dv_mib / f_ctrl and
    the limit-cycle width (eq. 4.43 measure) by at most twice that."""
    f_ctrl = F_CTRL_GRID[2]
    dv = bounds.dv_mib(10.0, 0.015, LINE_MASS)
    k_p = bounds.k_p_for_limit_cycle_width(2e-3, LINE_MASS, bounds.u_dead(f_ctrl, 0.015, 10.0), dv)
    records = {name: run_pd_hold(line2_factory, f_ctrl, k_p, 60.0, master_step=step)
               for name, step in _master_steps(f_ctrl).items()}
    reference = records["1/f_pwm"]
    width = measured_limit_cycle_width(reference, t_from=0.0)
    for name, record in records.items():
        shift = _spreading_bound(record, LINE_MASS, [0]) + dv / f_ctrl
        assert measured_limit_cycle_width(record, t_from=0.0) == pytest.approx(width, abs=2 * shift), name
        worst = np.abs(record.states[:, 0] - 1.0).max()
        assert worst == pytest.approx(np.abs(reference.states[:, 0] - 1.0).max(), abs=shift), name


def _assert_same_6dof_run(record, reference, mass, name):
    tolerance = _spreading_bound(record, mass, [0, 1, 2]) + 1e-12
    np.testing.assert_allclose(record.tick_state[:, 0:3], reference.tick_state[:, 0:3],
                               atol=tolerance, err_msg=name)
    # rates are exact (isotropic inertia); inertial velocities up to the turn of the force
    # direction within a step, |omega| h / 2 per unit of velocity change
    np.testing.assert_allclose(record.tick_state[:, 10:13], reference.tick_state[:, 10:13],
                               atol=1e-12, err_msg=name)
    np.testing.assert_allclose(record.tick_state[:, 3:6], reference.tick_state[:, 3:6],
                               atol=_turning_bound(record, mass) + 1e-12, err_msg=name)
    assert record.total_fuel() == pytest.approx(reference.total_fuel(), abs=1e-9), name


def test_6dof_momentum_damping_is_independent_of_the_master_step(ref24_factory):
    """With random steps a pulse may be spread over a longer step, so positions (and attitudes)
    are only approximate and a position-feedback MILP may switch a decision; the momentum
    dampers (eq. 5.6 and its translational twin) feed back only velocities and rates, which the
    impulse integration keeps exact, so every master step gives the same run."""
    case = HoldCase(duration=8.0, hold_attitude=False, hold_position=False)
    records = {name: run_pose_hold(ref24_factory, case, step)
               for name, step in _master_steps(case.f_ctrl).items()}
    for name, record in records.items():
        _assert_same_6dof_run(record, records["1/f_pwm"], case.mass, name)
