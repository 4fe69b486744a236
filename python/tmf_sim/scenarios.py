"""The closed-loop scenarios of thesis chapters 4 and 5, ready to run on any actuator factory.

An *actuator factory* maps a :class:`~tmf_sim.actuators.TmfConfig` to an actuator: use
:func:`fmu_factory` for the FMU and :func:`reference_factory` for the pure-Python reference.

- :func:`run_d_control`: section 4.1, ``line2``, m = 170 kg, v(0) = 2/30 m/s, K_d from eq. 4.8;
- :func:`run_pd_hold` / :func:`run_pd_trajectory`: section 4.2, PD with eq. 4.22 damping;
- :func:`run_pwpf_d_control`: section 4.3.1, r_min from eq. 4.50;
- :func:`run_pose_hold`: the section 5.3-style 6-DoF hold with ``ref24`` (see :class:`HoldCase`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import bounds
from .actuators import FmuActuator, TmfConfig
from .controllers import DController, PDController, PoseHoldController, Trajectory
from .cosim import Record, run_closed_loop
from .layout import load_layout, minimal_axis_impulse_per_newton_second
from .plants import PointMass1D, RigidBody6DoF, cube_inertia, quat_error_angle, quat_to_matrix

F_PWM = 1000.0 / 3.0  # 333.3 Hz of chapters 4 and 5
# Section 4.1.3 control frequencies 1.11 ... 66.67 Hz, each an integer divisor of f_pwm (eq. 2.52).
F_CTRL_GRID = tuple(F_PWM / n_disc for n_disc in (300, 100, 50, 25, 20, 10, 5))
C_SAMP_GRID = (10.0, 5.0, 1.0)
LINE_MASS = 170.0  # kg, sections 4.1-4.2
LINE_V0 = 2.0 / 30.0  # m/s, section 4.1.3


def fmu_factory(fmu_path: str | Path):
    """Factory building :class:`FmuActuator` instances of one FMU file."""

    def build(config: TmfConfig):
        return FmuActuator(fmu_path, config)

    return build


def reference_factory(layout_name: str):
    """Factory building :class:`~tmf_sim.reference.ReferenceTmf` instances of one layout."""
    from .reference import ReferenceTmf

    layout = load_layout(layout_name)

    def build(config: TmfConfig):
        return ReferenceTmf(layout, config)

    return build


def _run(factory, config: TmfConfig, plant, controller, duration, master_step, meta,
         available=None) -> Record:
    actuator = factory(config)
    try:
        return run_closed_loop(actuator, plant, controller, duration, master_step, meta=meta,
                               available=available)
    finally:
        actuator.close()


# --- section 4.1: D-control ---------------------------------------------------------------------


@dataclass(frozen=True)
class DControlCase:
    """One run of the section 4.1.3 D-control experiment."""

    f_ctrl: float
    c_samp: float
    allocator: str = "lp"
    modulator: str = "pwm"
    mass: float = LINE_MASS
    v0: float = LINE_V0
    duration: float = 60.0
    f_pwm: float = F_PWM
    extra: tuple = ()

    def config(self) -> TmfConfig:
        """TMF settings of this case (10 N, 15 ms thrusters)."""
        return TmfConfig(
            f_ctrl=self.f_ctrl,
            f_pwm=self.f_pwm,
            allocator=self.allocator,
            modulator=self.modulator,
            extra=dict(self.extra),
        )

    def k_d(self) -> float:
        """``K_d = f_ctrl m / c_samp`` (eq. 4.8)."""
        return bounds.k_d_from_c_samp(self.f_ctrl, self.mass, self.c_samp)


def run_d_control(factory, case: DControlCase, master_step=None) -> Record:
    """Section 4.1.3: damp v(0) with ``F = -K_d v`` for ``case.duration`` seconds."""
    plant = PointMass1D(case.mass, v0=case.v0)
    controller = DController(k_d=case.k_d())
    return _run(factory, case.config(), plant, controller, case.duration, master_step,
                {"case": case})


def run_pwpf_d_control(factory, f_ctrl: float, c_fac: float = 1.0, duration: float = 60.0,
                       master_step=None) -> Record:
    """Section 4.3.1: D-control through the PWPF modulator with the simple assignment (LP1).

    ``f_ctrl = 10 K_d / m`` (eq. 4.49) fixes ``K_d = f_ctrl m / 10``; ``r_min`` follows from
    eq. 4.50 with ``c_fac``.
    """
    k_d = f_ctrl * LINE_MASS / 10.0
    r_min = bounds.pwpf_r_min(k_d, bounds.dv_mib(10.0, 0.015, LINE_MASS), 10.0, c_fac)
    case = DControlCase(f_ctrl=f_ctrl, c_samp=10.0, allocator="lp", modulator="pwpf",
                        duration=duration, extra=(("r_min", r_min),))
    record = run_d_control(factory, case, master_step)
    record.meta["r_min"] = r_min
    return record


# --- section 4.2: PD-control --------------------------------------------------------------------


def run_pd(factory, f_ctrl: float, k_p: float, trajectory: Trajectory, duration: float,
           x0: float = 0.0, v0: float = 0.0, master_step=None) -> Record:
    """Section 4.2.3: critically damped PD (eqs. 4.22, 4.38) on ``line2`` with LP1 and PWM."""
    config = TmfConfig(f_ctrl=f_ctrl, f_pwm=F_PWM, allocator="lp", modulator="pwm")
    plant = PointMass1D(LINE_MASS, x0=x0, v0=v0)
    controller = PDController.critically_damped(k_p, LINE_MASS, trajectory)
    meta = {"f_ctrl": f_ctrl, "k_p": k_p, "k_d": controller.k_d, "trajectory": trajectory,
            "mass": LINE_MASS}
    return _run(factory, config, plant, controller, duration, master_step, meta)


def run_pd_hold(factory, f_ctrl: float, k_p: float, duration: float, x_d: float = 1.0,
                v0_fraction: float = 0.75, master_step=None) -> Record:
    """Fig. 4.11 setup: hold ``x_d`` starting there with ``v(0) = v0_fraction dv_mib``."""
    v0 = v0_fraction * bounds.dv_mib(10.0, 0.015, LINE_MASS)
    return run_pd(factory, f_ctrl, k_p, Trajectory(x_hold=x_d), duration, x0=x_d, v0=v0,
                  master_step=master_step)


def firing_tick_positions(record: Record, t_from: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Positions at the control ticks that start a negative (upper bound x1) and a positive
    (lower bound x2) firing, for ticks at or after ``t_from`` (section 4.2.3, Fig. 4.11)."""
    step_tick = np.searchsorted(record.tick_t, record.t[:-1] + 1e-12, side="right") - 1
    tick_impulse = np.zeros(len(record.tick_t))
    np.add.at(tick_impulse, step_tick, record.wrench_impulse[:, 0])
    late = record.tick_t >= t_from
    x = record.tick_state[:, 0]
    return x[late & (tick_impulse < 0)], x[late & (tick_impulse > 0)]


def measured_limit_cycle_width(record: Record, t_from: float) -> float:
    """``x1 - x2`` from the firing positions: mean upper minus mean lower firing position."""
    upper, lower = firing_tick_positions(record, t_from)
    if len(upper) == 0 or len(lower) == 0:
        return float("nan")
    return float(upper.mean() - lower.mean())


# --- section 5.3: 6-DoF hold ----------------------------------------------------------------------


@dataclass
class HoldCase:
    """The section 5.3-style 6-DoF hold with ``ref24``.

    The base is a homogeneous 300 kg cube of side 1 m (the ref24 cube, 2d = 1 m), inertia
    ``m a^2 / 6 = 50 kg m^2`` about every axis; the thesis gives no inertia (section 5.2).
    Both loops use the chapter-4 tuning with ``c_samp = 4`` (eqs. 4.34 and 4.22), which keeps
    ``K_p`` below ``m f_ctrl^2 / 4`` (eq. 4.47) by a factor of four.
    """

    allocator: str = "milp_band"
    modulator: str = "pwm"
    mass: float = 300.0
    side: float = 1.0
    v0: tuple = (2e-3, 0.0, 2e-3)
    omega0_deg: tuple = (0.0, 2.0, 0.0)
    f_ctrl: float = 10.0 / 3.0
    f_pwm: float = F_PWM
    duration: float = 40.0
    c_samp_position: float = 4.0
    c_samp_attitude: float = 4.0
    hold_attitude: bool = True
    hold_position: bool = True
    extra: dict = field(default_factory=dict)

    def inertia(self) -> np.ndarray:
        """Homogeneous cube inertia [kg m^2]."""
        return cube_inertia(self.mass, self.side)

    def config(self) -> TmfConfig:
        """TMF settings (10 N, 15 ms thrusters, section 5.2)."""
        return TmfConfig(f_ctrl=self.f_ctrl, f_pwm=self.f_pwm, allocator=self.allocator,
                         modulator=self.modulator, extra=dict(self.extra))

    def controller(self) -> PoseHoldController:
        """Position and attitude hold of the initial pose."""
        return PoseHoldController.from_c_samp(
            self.f_ctrl, self.mass, self.inertia(), self.c_samp_position,
            self.c_samp_attitude, self.hold_attitude, self.hold_position)


def run_pose_hold(factory, case: HoldCase, master_step=None, available=None) -> Record:
    """Runs the 6-DoF hold and returns the record (state columns: r, v, q, omega);
    ``available``: failed thrusters as in :func:`tmf_sim.cosim.run_closed_loop`."""
    plant = RigidBody6DoF(case.mass, case.inertia(), velocity=np.array(case.v0),
                          omega=np.radians(np.array(case.omega0_deg)))
    return _run(factory, case.config(), plant, case.controller(), case.duration, master_step,
                {"case": case}, available)


def hold_bounds(case: HoldCase) -> dict:
    """Bounds of the 6-DoF hold derived from the chapter-4 relations (see the test module).

    Per translational axis the minimal pure-force set of ``ref24`` has ``k`` thrusters (k = 2),
    so the axis' minimal change in velocity is ``dv_min = k u_max t_mib / m`` (eq. 4.9 with k
    thrusters, section 4.4) and the smallest force the simple assignment actuates is
    ``F_dead = k u_dead`` (eq. 2.50). The hold bound on each position error is

        |e| <= |v0| tau / e  +  F_dead / K_p  +  2 dv_min / f_ctrl

    i.e. the peak of the ideal critically damped transient (eq. 4.24, ``tau = sqrt(m/K_p)``,
    eq. 4.33), plus the firing threshold of eqs. 4.39-4.42 (a thruster fires at the latest when
    ``K_p |e| >= F_dead``), plus the drift during the sampling delay and the pulse itself with a
    limit-cycle speed of at most ``dv_min`` (eq. 4.35).
    """
    cfg = case.config()
    layout = load_layout("ref24")
    k, force_per_newton = minimal_axis_impulse_per_newton_second(layout, 0)
    dv_min = force_per_newton * cfg.u_max * cfg.t_mib / case.mass
    f_dead = force_per_newton * bounds.u_dead(cfg.f_ctrl, cfg.t_mib, cfg.u_max)
    controller = case.controller()
    k_p = float(controller.k_p[0])
    transient = np.array([bounds.pd_peak_excursion(v, case.mass, k_p) for v in case.v0])
    hold = f_dead / k_p + 2.0 * dv_min / cfg.f_ctrl
    _, torque_per_newton = minimal_axis_impulse_per_newton_second(layout, 4)
    domega_min = torque_per_newton * cfg.u_max * cfg.t_mib / float(case.inertia()[1, 1])
    return {
        "dv_min": dv_min,
        "domega_min": domega_min,
        "f_dead": f_dead,
        "position_bound": transient + hold,
        "thrusters_per_axis": k,
    }


def hold_summary(record: Record, case: HoldCase) -> dict:
    """Fuel, final errors, momenta and valve statistics of a 6-DoF hold run."""
    states = record.states
    inertia = case.inertia()
    p = case.mass * states[:, 3:6]
    h = np.array([quat_to_matrix(s[6:10]) @ (inertia @ s[10:13]) for s in states])
    q_ref = np.array([1.0, 0.0, 0.0, 0.0])
    pulses = record.pulses()
    first_steps = np.searchsorted(record.t[:-1], record.tick_t - 1e-12)  # one step per tick
    return {
        "allocator": case.allocator,
        "fuel": record.total_fuel(),
        "final_position_error": float(np.linalg.norm(states[-1, 0:3])),
        "max_position_error": float(np.linalg.norm(states[:, 0:3], axis=1).max()),
        "final_attitude_error_deg": math.degrees(quat_error_angle(states[-1, 6:10], q_ref)),
        "final_speed": float(np.linalg.norm(states[-1, 3:6])),
        "final_rate_deg": math.degrees(float(np.linalg.norm(states[-1, 10:13]))),
        "linear_momentum_ratio": float(np.linalg.norm(p[-1]) / np.linalg.norm(p[0])),
        "angular_momentum_ratio": float(np.linalg.norm(h[-1]) / np.linalg.norm(h[0])),
        "valve_openings": len(pulses),
        "shortest_pulse": min((on for _, _, on in pulses), default=float("nan")),
        "solve_time_us_mean": float(np.nanmean(record.solve_time_us[first_steps])),
    }


def hold_verdicts(record: Record, case: HoldCase, settle_time: float = 30.0) -> dict:
    """The section 5.3 acceptance checks of ``test_closed_loop_6dof.py``, as booleans. The two
    checks of the hold after ``settle_time`` are left out of a run that ends before it."""
    limits = hold_bounds(case)
    states = record.states
    inertia = case.inertia()
    linear = np.linalg.norm(case.mass * states[:, 3:6], axis=1)
    angular = np.array([np.linalg.norm(quat_to_matrix(s[6:10]) @ inertia @ s[10:13])
                        for s in states])
    early, late = record.t <= settle_time, record.t >= settle_time
    pulses = record.pulses()
    verdicts = {
        "linear momentum -95 % within 30 s": bool(linear[early].min() <= 0.05 * linear[0]),
        "angular momentum -95 % within 30 s": bool(angular[early].min() <= 0.05 * angular[0]),
    }
    if late.any():
        verdicts["|v| <= dv_min after 30 s"] = bool(
            np.abs(states[late, 3:6]).max() <= limits["dv_min"])
        verdicts["|omega| <= domega_min after 30 s"] = bool(
            np.abs(states[late, 10:13]).max() <= limits["domega_min"])
    return verdicts | {
        "position within derived bound": bool(
            np.all(np.abs(states[:, 0:3]).max(axis=0) <= limits["position_bound"])),
        "no pulse shorter than t_mib": bool(
            all(on >= record.t_mib * (1 - 1e-9) for _, _, on in pulses)),
    }
