"""Analytic closed-loop relations of thesis chapter 4 (1-D point mass with two thrusters).

Every function cites its equation in ``001_aa691f98e4033f68.txt``. Symbols: ``m`` mass [kg],
``u_max`` nominal thrust [N], ``t_mib`` minimal valve-open time [s], ``f_ctrl`` control
frequency [Hz], ``f_pwm`` PWM slot frequency [Hz], ``c_samp`` sampling coefficient (eq. 4.8).
The tests derive every asserted bound from these functions, never from simulation output.
"""

from __future__ import annotations

import math

import numpy as np


def u_dead(f_ctrl: float, t_mib: float, u_max: float) -> float:
    """Smallest assignment a PWM fires for ``t_mib`` (eq. 2.50): ``f_ctrl t_mib u_max``."""
    return f_ctrl * t_mib * u_max


def u_disc(f_ctrl: float, f_pwm: float, u_max: float) -> float:
    """PWM thrust resolution (eqs. 2.53 and 4.15): ``u_max f_ctrl / f_pwm``."""
    return u_max * f_ctrl / f_pwm


def dv_mib(u_max: float, t_mib: float, m: float) -> float:
    """Minimal change in velocity of one ``t_mib`` pulse (eq. 4.9)."""
    return u_max * t_mib / m


def dv_pwm(u_max: float, f_pwm: float, m: float) -> float:
    """Minimal change in velocity of one PWM slot with counter-thrust (eq. 4.17)."""
    return u_max / (m * f_pwm)


def k_d_from_c_samp(f_ctrl: float, m: float, c_samp: float) -> float:
    """D gain of the sampling coefficient (eq. 4.8): ``K_d = f_ctrl m / c_samp``."""
    return f_ctrl * m / c_samp




def v_final_simple(c_samp: float, dv_mib_value: float) -> float:
    """Final-velocity bound of the simple assignment (eq. 4.13): ``c_samp dv_mib``."""
    return c_samp * dv_mib_value


def v_final_counter(c_samp: float, dv_pwm_value: float) -> float:
    """Final-velocity bound with counter-thrust (eq. 4.18): ``c_samp dv_pwm``."""
    return c_samp * dv_pwm_value


def d_control_velocity(t: np.ndarray, v0: float, k_d: float, m: float) -> np.ndarray:
    """Ideal continuous D-control velocity (eq. 4.3): ``v0 exp(-K_d t / m)``."""
    return v0 * np.exp(-k_d * np.asarray(t) / m)




def braking_fuel(v0: float, m: float) -> float:
    """Fuel [N s] to stop ``v0`` with one thruster (eq. 4.19 times ``u_max``): ``m |v0|``."""
    return m * abs(v0)


def _pwm_slots(u: float, n_disc: int, n_mib: int, u_max: float) -> int:
    """Eq. 2.54 with the dead-zone cut of eq. 2.50: ``floor(n_disc u / u_max)`` or nothing."""
    slots = math.floor(n_disc * min(u, u_max) / u_max + 1e-9)
    return slots if slots >= n_mib else 0


def discrete_d_control(
    v0: float,
    m: float,
    f_ctrl: float,
    f_pwm: float,
    c_samp: float,
    duration: float,
    counter_thrust: bool,
    u_max: float = 10.0,
    t_mib: float = 0.015,
) -> tuple[float, float, int]:
    """The section 4.1.3 experiment as the thesis models it, interval by interval.

    Each interval commands ``F = -K_d v`` (eq. 4.8), assigns it with the simple rule (eq. 4.11)
    or with counter-thrust (eq. 4.14, only for ``u_disc < |F| < u_dead`` as eq. 2.37 refines it)
    and fires centred PWM pulses of ``floor(n_disc u / u_max)`` slots, none below ``t_mib``
    (eqs. 2.50-2.54). Returns the final velocity, the fuel (integral of all thrusts, section
    4.1.3) and the number of intervals that used counter-thrust. Pure arithmetic: an
    independent reference for the FMU runs.
    """
    n_disc = round(f_pwm / f_ctrl)
    n_mib = max(1, math.ceil(t_mib * f_pwm - 1e-9))
    k_d = k_d_from_c_samp(f_ctrl, m, c_samp)
    dead, disc = u_dead(f_ctrl, t_mib, u_max), u_disc(f_ctrl, f_pwm, u_max)
    slot_impulse = u_max / f_pwm
    v, fuel, counter_intervals = v0, 0.0, 0
    for _ in range(math.ceil(duration * f_ctrl - 1e-9)):
        force = -k_d * v
        magnitude = min(abs(force), u_max)
        extra = dead if counter_thrust and disc < magnitude < dead else 0.0
        counter_intervals += extra > 0.0
        pushing = _pwm_slots(magnitude + extra, n_disc, n_mib, u_max)
        opposing = _pwm_slots(extra, n_disc, n_mib, u_max)
        v += math.copysign(1.0, force) * (pushing - opposing) * slot_impulse / m
        fuel += (pushing + opposing) * slot_impulse
    return v, fuel, counter_intervals


def k_d_critical(m: float, k_p: float, zeta: float = 1.0) -> float:
    """Critically damped D gain of a PD controller (eq. 4.22): ``2 zeta sqrt(m K_p)``."""
    return 2.0 * zeta * math.sqrt(m * k_p)


def k_p_from_c_samp(f_ctrl: float, m: float, c_samp: float) -> float:
    """P gain of the sampling coefficient (eq. 4.34): ``(f_ctrl / c_samp)^2 m``."""
    return (f_ctrl / c_samp) ** 2 * m


def tau_pd(m: float, k_p: float) -> float:
    """Time constant of the critically damped PD loop (eq. 4.33): ``sqrt(m / K_p)``."""
    return math.sqrt(m / k_p)


def k_p_max_tight(f_ctrl: float, m: float) -> float:
    """P gain of the tightest limit cycle, zero width (eq. 4.45): ``f_ctrl^2 m``."""
    return f_ctrl**2 * m


def k_p_max_no_overreaction(f_ctrl: float, m: float) -> float:
    """Largest P gain that does not fire for velocities below ``dv_mib`` (eq. 4.47)."""
    return m * f_ctrl**2 / 4.0


def limit_cycle_width(k_p: float, m: float, u_dead_value: float, dv_mib_value: float) -> float:
    """Position interval ``x1 - x2`` of the PD limit cycle (eq. 4.43)."""
    return 2.0 * u_dead_value / k_p - 2.0 * math.sqrt(m / k_p) * dv_mib_value


def k_p_for_limit_cycle_width(
    width: float, m: float, u_dead_value: float, dv_mib_value: float
) -> float:
    """Inverse of eq. 4.43: the P gain whose limit cycle is ``width`` wide.

    With ``s = 1 / sqrt(K_p)`` eq. 4.43 reads ``2 u_dead s^2 - 2 sqrt(m) dv_mib s - width = 0``;
    the positive root gives ``K_p = 1 / s^2``.
    """
    a, b = 2.0 * u_dead_value, -2.0 * math.sqrt(m) * dv_mib_value
    s = (-b + math.sqrt(b * b + 4.0 * a * width)) / (2.0 * a)
    return 1.0 / (s * s)


def limit_cycle_period(
    k_p: float, m: float, u_dead_value: float, dv_mib_value: float, d: float, t_mib: float
) -> float:
    """Limit-cycle period for ``|v1| = d dv_mib`` (eq. 4.44)."""
    width = limit_cycle_width(k_p, m, u_dead_value, dv_mib_value)
    return width / (dv_mib_value * (d - d * d)) + 2.0 * t_mib


def min_trajectory_time(distance: float, m: float, u_max: float) -> float:
    """Shortest quintic segment that needs no more than ``u_max`` (eq. 4.32)."""
    return math.sqrt(10.0 * math.sqrt(3.0) * abs(distance) * m / (3.0 * u_max))


def quintic_peak_acceleration(distance: float, duration: float) -> float:
    """Peak acceleration of the rest-to-rest quintic (eqs. 4.29-4.31, behind eq. 4.32)."""
    return 10.0 * math.sqrt(3.0) / 3.0 * abs(distance) / duration**2


def pd_peak_excursion(v0: float, m: float, k_p: float) -> float:
    """Peak |x| of the critically damped PD loop from x(0) = 0, v(0) = v0 (eq. 4.24 with
    X_des = 0): ``x(t) = v0 t exp(-t / tau)`` peaks at ``t = tau`` with ``v0 tau / e``."""
    return abs(v0) * tau_pd(m, k_p) / math.e


def pwpf_r_min(k_d: float, dv_mib_value: float, u_max: float, c_fac: float = 1.0) -> float:
    """PWPF minimal input for D-control (eq. 4.50): ``c_fac K_d dv_mib / u_max``."""
    return c_fac * k_d * dv_mib_value / u_max




def continuous_pd_response(
    t: np.ndarray, x_des: np.ndarray, m: float, k_p: float, k_d: float
) -> np.ndarray:
    """Position of the ideal continuous PD loop for a desired trajectory (eq. 4.24).

    With ``V_des = s X_des`` (zero initial conditions) eq. 4.24 is the transfer function
    ``(K_d s + K_p) / (m s^2 + K_d s + K_p)`` from ``x_des`` to ``x``; scipy's ``lsim`` evaluates
    it (first-order hold between samples), independently of the thruster-actuated simulation.
    """
    from scipy import signal

    system = signal.lti([k_d, k_p], [m, k_d, k_p])
    _, x, _ = signal.lsim(system, U=np.asarray(x_des), T=np.asarray(t), interp=True)
    return x
