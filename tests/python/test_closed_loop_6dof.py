"""Thesis section 5.3-style 6-DoF hold with the ``ref24`` FMU (MILP2 + PWM, 3.33 / 333.3 Hz).

Plant: a homogeneous 300 kg cube of side 1 m (I = m a^2 / 6 = 50 kg m^2 on every axis; the
thesis states no inertia), v(0) = [2, 0, 2] mm/s, omega(0) = [0, 2, 0] deg/s. Controller:
position and attitude hold of the initial pose, chapter-4 tuning with c_samp = 4 (eqs. 4.34,
4.22). Every check runs for the master steps 1/f_pwm (exact integration, slot-resolved
pulses), 1/f_ctrl and seeded random steps. Asserted:

- rest: linear and angular momentum each fall to at most 5 % of their initial values within
  the first 30 s;
- hold (t >= 30 s): every velocity component stays below the axis' minimal change in velocity
  (eq. 4.35: in a limit cycle |v1| + |v2| = dv_min, with dv_min = 2 u_max t_mib / m for the two
  thrusters of a pure force, eq. 4.9 and section 4.4; likewise for the rates), and every
  position error stays within :func:`tmf_sim.scenarios.hold_bounds` (transient of eq. 4.24 plus
  the dead-zone envelope of eqs. 4.39-4.42);
- no pulse shorter than t_mib (with coarse steps a pulse's on-time is its impulse over u_max;
  centred PWM pulses of consecutive intervals only touch when both fill their interval);
- bookkeeping: the FMU's ``applied_*`` (mean wrench over the step) and ``fuel`` agree with the
  impulses mapped through the independently computed ``B``.
"""

from __future__ import annotations

import numpy as np
import pytest
from closed_loop_fixtures import ref24_factory, ref24_fmu  # noqa: F401
from tmf_sim.cosim import RandomStep
from tmf_sim.plants import quat_to_matrix
from tmf_sim.scenarios import F_PWM, HoldCase, hold_bounds, hold_summary, run_pose_hold

ALLOCATORS = ["pinv", "pinv_shift", "pinv_double", "ipi", "lp", "lp_round", "lp_counter",
              "milp", "milp_band", "milp_tol", "qp"]


MASTER_STEPS = {
    "1/f_pwm": 1.0 / F_PWM,
    "1/f_ctrl": 1.0 / HoldCase().f_ctrl,
    "random": RandomStep(low=0.3 / F_PWM, high=0.12, seed=5),
}


@pytest.fixture(scope="module", params=list(MASTER_STEPS))
def hold_run(ref24_factory, request):
    """The hold, once per master step: the verdicts must not depend on it."""
    case = HoldCase(duration=40.0)
    return case, run_pose_hold(ref24_factory, case, MASTER_STEPS[request.param])


def _momenta(case, record):
    states = record.states
    linear = np.linalg.norm(case.mass * states[:, 3:6], axis=1)
    inertia = case.inertia()
    angular = np.array([np.linalg.norm(quat_to_matrix(s[6:10]) @ inertia @ s[10:13]) for s in states])
    return linear, angular


def test_body_is_brought_to_rest_within_30_s(hold_run):
    case, record = hold_run
    linear, angular = _momenta(case, record)
    early = record.t <= 30.0
    assert linear[early].min() <= 0.05 * linear[0], linear[early].min() / linear[0]
    assert angular[early].min() <= 0.05 * angular[0], angular[early].min() / angular[0]


def test_hold_stays_within_the_dv_min_limit_cycle(hold_run):
    case, record = hold_run
    limits = hold_bounds(case)
    late = record.t >= 30.0
    velocity, rate = record.states[late, 3:6], record.states[late, 10:13]
    assert np.abs(velocity).max() <= limits["dv_min"], np.abs(velocity).max(axis=0)
    assert np.abs(rate).max() <= limits["domega_min"], np.abs(rate).max(axis=0)


def test_position_error_stays_within_the_derived_bound(hold_run):
    case, record = hold_run
    bound = hold_bounds(case)["position_bound"]
    worst = np.abs(record.states[:, 0:3]).max(axis=0)
    assert np.all(worst <= bound), (worst, bound)


def test_no_pulse_is_shorter_than_t_mib(hold_run):
    _, record = hold_run
    pulses = record.pulses()
    assert pulses
    assert min(on_time for _, _, on_time in pulses) >= record.t_mib * (1 - 1e-9)


def test_reported_wrench_and_fuel_match_the_impulses(hold_run):
    _, record = hold_run
    np.testing.assert_allclose(record.applied * record.h[:, None], record.wrench_impulse, atol=1e-9)
    np.testing.assert_allclose(record.fuel_reported, record.fuel()[1:], atol=1e-9)
    assert np.all(record.impulse_increment >= -1e-12), "cumulative impulse decreased"


@pytest.mark.slow
@pytest.mark.parametrize("allocator", ALLOCATORS)
def test_every_allocator_respects_t_mib_in_the_hold(ref24_factory, allocator):
    case = HoldCase(allocator=allocator, duration=30.0)
    record = run_pose_hold(ref24_factory, case)
    summary = hold_summary(record, case)
    if summary["valve_openings"]:
        assert summary["shortest_pulse"] >= record.t_mib * (1 - 1e-9)
    np.testing.assert_allclose(record.fuel_reported, record.fuel()[1:], atol=1e-9)


def test_demo_runs_shorter_than_the_settle_time(ref24_fmu, tmp_path):
    """A quick demo run (below the 30 s of the hold checks) prints the checks it can evaluate
    instead of failing on an empty hold window."""
    import subprocess
    import sys

    from closed_loop_fixtures import REPO_ROOT

    result = subprocess.run(
        [sys.executable, "-m", "tmf_sim.demo", "--fmu", str(ref24_fmu), "--out", str(tmp_path),
         "--duration", "3"],
        cwd=REPO_ROOT, env={"PYTHONPATH": str(REPO_ROOT / "python"), "PATH": "/usr/bin:/bin"},
        capture_output=True, text=True, timeout=300)
    assert result.returncode in (0, 1), result.stderr
    assert "need a run of at least 30 s" in result.stdout, result.stdout
    assert "Traceback" not in result.stderr, result.stderr
