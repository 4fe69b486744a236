"""Unit tests of the closed-loop harness itself, in pure Python (no FMU needed).

References: closed forms of rigid-body motion, scipy's ``solve_ivp`` at tight tolerances, the
thesis' matrices and equations (2.3, 4.10, 4.25-4.32, 4.43-4.47) and, for the master loop, the
pure-Python reference TMF against the chapter-4 bounds.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from closed_loop_fixtures import REPO_ROOT  # noqa: F401  (puts python/ on sys.path)
from scipy.integrate import solve_ivp
from tmf_sim import bounds, scenarios
from tmf_sim.actuators import TmfConfig
from tmf_sim.controllers import DController, QuinticSegment, Trajectory
from tmf_sim.cosim import RandomStep, _Schedule, run_closed_loop
from tmf_sim.layout import load_layout, minimal_pure_axis_set
from tmf_sim.plants import (
    PointMass1D,
    RigidBody6DoF,
    cube_inertia,
    quat_from_rotation_vector,
    quat_multiply,
    quat_to_matrix,
)
from tmf_sim.reference import ReferenceTmf

# --- layouts ------------------------------------------------------------------------------------


def test_line2_is_the_antagonistic_pair_of_eq_4_10():
    layout = load_layout("line2")
    assert layout.axes == (0,)
    np.testing.assert_array_equal(layout.b_body[0], [1.0, -1.0])


def test_ref24_matrix_has_the_thesis_structure():
    layout = load_layout("ref24")
    b = layout.b_body
    assert b.shape == (6, 24)
    np.testing.assert_allclose(b @ np.ones(24), 0.0, atol=1e-12)  # section 2.5.2: all-ones in null space
    np.testing.assert_allclose(b[3, 8:12], [0.5, -0.5, -0.5, 0.5])  # Tx of columns 9-12 (+d, -d, -d, +d)
    assert np.linalg.matrix_rank(b) == 6


def test_ref24_needs_two_thrusters_for_a_pure_force_or_torque():
    layout = load_layout("ref24")
    for axis in range(6):
        subset = minimal_pure_axis_set(layout, axis)
        assert len(subset) == 2, axis
        wrench = layout.b_body[:, list(subset)].sum(axis=1)
        assert np.count_nonzero(np.abs(wrench) > 1e-12) == 1


# --- plants ---------------------------------------------------------------------------------------


def test_point_mass_integrates_piecewise_constant_force_exactly():
    mass, x0, v0, h = 170.0, 0.3, -0.02, 0.003
    plant = PointMass1D(mass, x0, v0)
    forces = np.array([10.0, 10.0, 0.0, -10.0, 0.0, 10.0])
    for force in forces:
        plant.apply_impulse(np.array([force * h, 0, 0, 0, 0, 0]), h)
    # closed form: sum over the pieces of v t + F t^2 / (2 m)
    x, v = x0, v0
    for force in forces:
        x, v = x + v * h + force * h * h / (2 * mass), v + force * h / mass
    assert plant.x == pytest.approx(x, abs=1e-15)
    assert plant.v == pytest.approx(v, abs=1e-15)


def test_constant_torque_on_isotropic_body_changes_rate_linearly():
    inertia = cube_inertia(300.0, 1.0)
    assert inertia[0, 0] == pytest.approx(50.0)  # m a^2 / 6
    omega0 = np.radians([0.0, 2.0, 0.0])
    body = RigidBody6DoF(300.0, inertia, omega=omega0)
    torque, h = np.array([1.0, -2.0, 0.5]), 0.003
    for _ in range(100):
        body.apply_impulse(np.concatenate([np.zeros(3), torque * h]), h)
    np.testing.assert_allclose(body.omega, omega0 + torque * 0.3 / 50.0, atol=1e-14)


def _rigid_body_rhs(mass, inertia, force, torque):
    inverse = np.linalg.inv(inertia)

    def rhs(_t, y):
        q, omega = y[6:10] / np.linalg.norm(y[6:10]), y[10:13]
        q_dot = 0.5 * quat_multiply(q, np.concatenate([[0.0], omega]))
        omega_dot = inverse @ (torque - np.cross(omega, inertia @ omega))
        return np.concatenate([y[3:6], quat_to_matrix(q) @ force / mass, q_dot, omega_dot])

    return rhs


@pytest.mark.parametrize("step", [1.0 / 333.3, 0.3, 0.0173])
def test_rigid_body_matches_a_tight_ode_solution(step):
    mass = 300.0
    inertia = np.array([[50.0, 2.0, 0.0], [2.0, 40.0, -1.0], [0.0, -1.0, 60.0]])
    force, torque = np.array([1.0, -0.5, 2.0]), np.array([0.3, 0.1, -0.2])
    q0 = quat_from_rotation_vector(np.array([0.1, -0.2, 0.3]))
    omega0 = np.array([0.05, -0.03, 0.02])
    body = RigidBody6DoF(mass, inertia, velocity=[0.002, 0, 0.002], quaternion=q0, omega=omega0)
    duration = 3.0
    steps = round(duration / step)
    for _ in range(steps):
        body.apply_impulse(np.concatenate([force, torque]) * step, step)
    y0 = np.concatenate([np.zeros(3), [0.002, 0, 0.002], q0, omega0])
    solution = solve_ivp(_rigid_body_rhs(mass, inertia, force, torque), (0, steps * step), y0,
                         rtol=1e-12, atol=1e-14, method="DOP853")
    y = solution.y[:, -1]
    y[6:10] /= np.linalg.norm(y[6:10])
    np.testing.assert_allclose(body.position, y[0:3], atol=1e-10)
    np.testing.assert_allclose(body.velocity, y[3:6], atol=1e-10)
    np.testing.assert_allclose(body.quaternion, y[6:10], atol=1e-9)
    np.testing.assert_allclose(body.omega, y[10:13], atol=1e-10)


def test_torque_free_body_conserves_angular_momentum_and_energy():
    inertia = np.diag([30.0, 50.0, 70.0])
    body = RigidBody6DoF(300.0, inertia, omega=[0.2, 0.01, -0.1])
    h0 = body.angular_momentum()
    energy0 = 0.5 * body.omega @ inertia @ body.omega
    for _ in range(2000):
        body.apply_impulse(np.zeros(6), 0.01)
    np.testing.assert_allclose(body.angular_momentum(), h0, atol=1e-10)
    assert 0.5 * body.omega @ inertia @ body.omega == pytest.approx(energy0, rel=1e-10)


@pytest.mark.parametrize("mass, inertia, quaternion, names", [
    (300.0, [[50.0, 5.0, 0.0], [0.0, 50.0, 0.0], [0.0, 0.0, 50.0]], None, "symmetric"),
    (300.0, np.diag([50.0, np.nan, 50.0]), None, "finite 3x3"),
    (300.0, np.diag([50.0, -1.0, 50.0]), None, "positive definite"),
    (300.0, np.eye(2), None, "3x3"),
    (math.inf, np.eye(3), None, "mass"),
    (-1.0, np.eye(3), None, "mass"),
    (300.0, np.eye(3), [0.0, 0.0, 0.0, 0.0], "quaternion"),
    (300.0, np.eye(3), [1.0, np.nan, 0.0, 0.0], "quaternion"),
])
def test_a_rigid_body_refuses_impossible_mass_properties(mass, inertia, quaternion, names):
    """A non-symmetric inertia used to be accepted (``eigvalsh`` reads one triangle, the
    dynamics used the whole matrix), a NaN one failed with numpy's LinAlgError and an infinite
    mass or a zero quaternion gave NaN states later; each is now a ValueError naming it."""
    with pytest.raises(ValueError, match=names):
        RigidBody6DoF(mass, inertia, quaternion=quaternion)
    with pytest.raises(ValueError, match="mass"):
        PointMass1D(math.nan)


# --- trajectories and bounds ----------------------------------------------------------------------


def test_quintic_segment_meets_its_boundary_conditions_and_eq_4_32():
    segment = QuinticSegment(t_start=2.0, x_s=0.5, x_e=1.5, duration=10.0)
    for t, expected in [(2.0, 0.5), (12.0, 1.5)]:
        x, v, a = segment.evaluate(t)
        assert (x, v, a) == pytest.approx((expected, 0.0, 0.0), abs=1e-12)
    times = np.linspace(2.0, 12.0, 200001)
    accelerations = np.array([segment.evaluate(t)[2] for t in times[::10]])
    peak = bounds.quintic_peak_acceleration(1.0, 10.0)
    assert np.abs(accelerations).max() == pytest.approx(peak, rel=1e-6)
    # eq. 4.32: the shortest duration whose peak acceleration is exactly u_max / m
    t_min = bounds.min_trajectory_time(1.0, 170.0, 10.0)
    assert bounds.quintic_peak_acceleration(1.0, t_min) == pytest.approx(10.0 / 170.0, rel=1e-12)


def test_trajectory_holds_between_segments():
    trajectory = Trajectory(x_hold=0.0).then_move(1.0, 1.0, 10.0).then_move(20.0, 0.5, 5.0)
    assert trajectory.evaluate(0.5) == (0.0, 0.0, 0.0)
    assert trajectory.evaluate(15.0) == pytest.approx((1.0, 0.0, 0.0))
    assert trajectory.evaluate(30.0) == pytest.approx((0.5, 0.0, 0.0))


def test_limit_cycle_relations_are_consistent():
    m, f_ctrl = 170.0, 10.0 / 3.0
    u_dead = bounds.u_dead(f_ctrl, 0.015, 10.0)
    dv = bounds.dv_mib(10.0, 0.015, m)
    k_p = bounds.k_p_for_limit_cycle_width(2e-3, m, u_dead, dv)
    assert bounds.limit_cycle_width(k_p, m, u_dead, dv) == pytest.approx(2e-3, rel=1e-12)
    # eq. 4.45: zero width at K_p = f_ctrl^2 m
    width_at_max = bounds.limit_cycle_width(bounds.k_p_max_tight(f_ctrl, m), m, u_dead, dv)
    assert width_at_max == pytest.approx(0.0, abs=1e-15)
    # eq. 4.47: at K_p = m f^2 / 4 the velocity bound of eq. 4.46 is exactly dv_mib
    k_p_limit = bounds.k_p_max_no_overreaction(f_ctrl, m)
    assert u_dead / (2 * math.sqrt(k_p_limit * m)) == pytest.approx(dv, rel=1e-12)


def test_continuous_pd_response_matches_the_ode():
    m, k_p = 170.0, 300.0
    k_d = bounds.k_d_critical(m, k_p)
    trajectory = Trajectory(0.0).then_move(0.0, 1.0, 10.0)
    t = np.linspace(0.0, 20.0, 4001)
    x_lsim = bounds.continuous_pd_response(t, trajectory.positions(t), m, k_p, k_d)

    def rhs(time, y):
        x_d, v_d, _ = trajectory.evaluate(time)
        return [y[1], (k_p * (x_d - y[0]) + k_d * (v_d - y[1])) / m]

    ode = solve_ivp(rhs, (0, 20), [0.0, 0.0], t_eval=t, rtol=1e-10, atol=1e-12, max_step=0.01)
    np.testing.assert_allclose(x_lsim, ode.y[0], atol=2e-6)


# --- master loop ----------------------------------------------------------------------------------


def test_fixed_schedule_hits_every_tick_and_the_global_grid():
    schedule = _Schedule(0.07, t_start=0.0)
    points = schedule.points(0.3, 0.6)
    assert points[-1] == 0.6
    np.testing.assert_allclose(points[:-1], [0.35, 0.42, 0.49, 0.56])


def test_random_schedule_is_seeded_and_never_crosses_a_tick():
    first = _Schedule(RandomStep(0.01, 0.05, seed=7), 0.0).points(0.0, 0.3)
    second = _Schedule(RandomStep(0.01, 0.05, seed=7), 0.0).points(0.0, 0.3)
    assert first == second and first[-1] == 0.3
    assert all(b > a for a, b in zip([0.0] + first, first))


def test_reference_loop_reproduces_eq_4_13_for_the_simple_assignment():
    case = scenarios.DControlCase(f_ctrl=10.0 / 3.0, c_samp=5.0, allocator="lp", duration=40.0)
    record = scenarios.run_d_control(scenarios.reference_factory("line2"), case,
                                     master_step=1.0 / case.f_ctrl)
    v_final = record.states[-1, 1]
    bound = bounds.v_final_simple(case.c_samp, bounds.dv_mib(10.0, 0.015, case.mass))
    assert 0.0 < v_final <= bound
    # one thruster only: the fuel is the momentum removed (section 4.1.3)
    assert record.total_fuel() == pytest.approx(case.mass * (case.v0 - v_final), rel=1e-9)


def test_reference_impulse_does_not_depend_on_the_master_step():
    layout = load_layout("line2")
    config = TmfConfig(f_ctrl=1000.0 / 3.0 / 20, allocator="lp")
    finals = []
    for step in [1.0 / config.f_pwm, 1.0 / config.f_ctrl, RandomStep(0.001, 0.02, seed=3)]:
        plant = PointMass1D(170.0, v0=2.0 / 30.0)
        controller = DController(k_d=bounds.k_d_from_c_samp(config.f_ctrl, 170.0, 5.0))
        record = run_closed_loop(ReferenceTmf(layout, config), plant, controller, 6.0, step)
        finals.append((plant.v, record.total_fuel()))
    for v, fuel in finals[1:]:
        assert v == pytest.approx(finals[0][0], abs=1e-12)
        assert fuel == pytest.approx(finals[0][1], rel=1e-12)


@pytest.mark.parametrize("duration", [1e-12, 1e-3])
def test_a_run_shorter_than_an_interval_covers_one_interval(duration):
    """A positive duration below one control interval used to give ``ceil(d f - 1e-9) = 0``
    intervals for d f < 1e-9: an empty record that the metrics then failed on (AxisError)."""
    layout = load_layout("line2")
    config = TmfConfig(f_ctrl=10.0 / 3.0, allocator="lp")
    plant = PointMass1D(170.0, v0=2.0 / 30.0)
    controller = DController(k_d=bounds.k_d_from_c_samp(config.f_ctrl, 170.0, 5.0))
    record = run_closed_loop(ReferenceTmf(layout, config), plant, controller, duration)
    assert list(record.tick_t) == [0.0]
    assert record.t[-1] == pytest.approx(1.0 / config.f_ctrl, abs=1e-12)
    assert len(record.h) == config.n_disc  # one PWM slot per default step


@pytest.mark.parametrize("duration", [0.0, -1.0, float("nan"), float("inf")])
def test_a_duration_that_is_no_positive_time_is_refused(duration):
    layout = load_layout("line2")
    config = TmfConfig(allocator="lp")
    with pytest.raises(ValueError, match="duration"):
        run_closed_loop(ReferenceTmf(layout, config), PointMass1D(170.0), DController(k_d=1.0),
                        duration)
