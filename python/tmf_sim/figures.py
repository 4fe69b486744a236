"""PNG figures of closed-loop runs (matplotlib, Agg backend).

6-DoF hold (the quick-start demo): :func:`firing_timeline`, :func:`wrench_tracking`,
:func:`velocity_and_rate`, :func:`cumulative_fuel`, :func:`position_error`.
Thesis relations: :func:`d_control_curves` (Figs. 4.3-4.5, 4.7), :func:`limit_cycle`
(Fig. 4.11), :func:`contouring_error` (Figs. 4.10/4.15-4.16).
"""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import bounds  # noqa: E402
from .cosim import Record  # noqa: E402
from .layout import WRENCH_AXES  # noqa: E402

AXIS_COLORS = ("tab:blue", "tab:red", "tab:green")  # x, y, z as in the thesis' figures


def _save(fig, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def firing_timeline(record: Record, path, zoom: float = 2.0) -> Path:
    """Which valve is open when: one row per thruster, a bar per pulse; the right panel
    zooms on the first ``zoom`` seconds, where the initial momentum is dumped."""
    n = len(record.thruster_names)
    pulses = record.pulses()
    fig, axes = plt.subplots(1, 2, figsize=(12, 0.22 * n + 1.5), sharey=True,
                             gridspec_kw={"width_ratios": [3, 1]})
    for ax, (t_from, t_to) in zip(axes, [(record.t[0], record.t[-1]),
                                         (record.t[0], record.t[0] + zoom)]):
        for thruster, start, on_time in pulses:
            ax.broken_barh([(start, on_time)], (thruster + 0.6, 0.8), color="tab:orange")
        ax.set_xlim(t_from, t_to)
        ax.set_xlabel("time [s]")
        ax.grid(axis="x", alpha=0.3)
    axes[0].set_yticks(np.arange(1, n + 1))
    axes[0].set_yticklabels(record.thruster_names, fontsize=7)
    axes[0].set_ylim(0.4, n + 0.6)
    axes[0].set_title(f"Thruster firings ({len(pulses)} pulses, t_mib = {record.t_mib * 1e3:g} ms)")
    axes[1].set_title(f"first {zoom:g} s")
    return _save(fig, path)


def _interval_mean_wrench(record: Record) -> np.ndarray:
    """Applied wrench averaged over each control interval (eq. 2.46), body frame."""
    step_tick = np.searchsorted(record.tick_t, record.t[:-1] + 1e-12, side="right") - 1
    impulse = np.zeros((len(record.tick_t), 6))
    np.add.at(impulse, step_tick, record.wrench_impulse)
    return impulse * record.f_ctrl


def wrench_tracking(record: Record, path) -> Path:
    """Commanded body wrench (held over each interval) against the applied interval mean."""
    applied = _interval_mean_wrench(record)
    t_end = np.append(record.tick_t[1:], record.tick_t[-1] + 1.0 / record.f_ctrl)
    fig, axes = plt.subplots(3, 2, figsize=(11, 7), sharex=True)
    for axis, ax in zip(range(6), axes.T.flat):
        unit = "N" if axis < 3 else "N m"
        ax.step(record.tick_t, record.tick_command[:, axis], where="post", color="k", lw=1,
                label="commanded")
        ax.hlines(applied[:, axis], record.tick_t, t_end, color="tab:orange", lw=2, alpha=0.8,
                  label="applied (interval mean)")
        ax.set_ylabel(f"{WRENCH_AXES[axis]} [{unit}]")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    fig.suptitle("Commanded vs applied wrench (body frame)")
    return _save(fig, path)


def velocity_and_rate(record: Record, path, dv_min: float | None = None,
                      domega_min: float | None = None) -> Path:
    """Velocity and angular-rate decay, with the limit-cycle bounds when given."""
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    for k, color in enumerate(AXIS_COLORS):
        top.plot(record.t, record.states[:, 3 + k] * 1e3, color=color, label="xyz"[k])
        bottom.plot(record.t, np.degrees(record.states[:, 10 + k]), color=color, label="xyz"[k])
    if dv_min:
        for sign in (-1, 1):
            top.axhline(sign * dv_min * 1e3, color="gray", ls=":", lw=1)
    if domega_min:
        for sign in (-1, 1):
            bottom.axhline(sign * np.degrees(domega_min), color="gray", ls=":", lw=1)
    top.set_ylabel("velocity [mm/s]")
    bottom.set_ylabel("angular rate [deg/s]")
    bottom.set_xlabel("time [s]")
    top.legend(fontsize=8, ncol=3)
    top.set_title("Velocity and rate decay (dotted: minimal change dv_min, eq. 4.9 / section 4.4)")
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    return _save(fig, path)


def position_error(record: Record, path, bound: np.ndarray | None = None) -> Path:
    """Position error of the hold, with the derived bound when given."""
    fig, ax = plt.subplots(figsize=(10, 3.5))
    for k, color in enumerate(AXIS_COLORS):
        ax.plot(record.t, record.states[:, k] * 1e3, color=color, label="xyz"[k])
        if bound is not None:
            ax.axhline(bound[k] * 1e3, color=color, ls=":", lw=1)
            ax.axhline(-bound[k] * 1e3, color=color, ls=":", lw=1)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("position error [mm]")
    ax.set_title("Position hold (dotted: derived bound)")
    ax.legend(fontsize=8, ncol=3)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def cumulative_fuel(records: dict[str, Record], path) -> Path:
    """Cumulative fuel (integral of all thrusts) of one or more runs."""
    fig, ax = plt.subplots(figsize=(10, 3.5))
    for label, record in records.items():
        ax.plot(record.t, record.fuel(), label=label)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("fuel [N s]")
    ax.set_title("Accumulated fuel")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return _save(fig, path)


def d_control_curves(runs: dict[float, Record], path, title: str, v0: float, mass: float,
                     c_samp: float, bound: float) -> Path:
    """Velocity of D-control runs keyed by f_ctrl, with the ideal eq. 4.3 curves (dotted)
    and the final-velocity bound (dashed), as Figs. 4.3-4.5 and 4.7."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    colors = plt.cm.viridis(np.linspace(0, 0.9, len(runs)))
    for (f_ctrl, record), color in zip(sorted(runs.items()), colors):
        ax.plot(record.t, record.states[:, 1], color=color, label=f"{f_ctrl:.2f} Hz")
        k_d = bounds.k_d_from_c_samp(f_ctrl, mass, c_samp)
        ax.plot(record.t, bounds.d_control_velocity(record.t, v0, k_d, mass), ":", color=color)
    ax.axhline(bound, color="k", ls="--", lw=1, label="v_fin bound")
    ax.set_yscale("log")
    ax.set_ylim(bound / 20, v0 * 1.5)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("velocity [m/s]")
    ax.set_title(title)
    ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3, which="both")
    return _save(fig, path)


def limit_cycle(record: Record, path, x_d: float, width_predicted: float) -> Path:
    """Position, velocity and state space of a PD hold (Fig. 4.11)."""
    fig, (ax_x, ax_v, ax_s) = plt.subplots(1, 3, figsize=(13, 3.8))
    dx = (record.states[:, 0] - x_d) * 1e3
    v = record.states[:, 1] * 1e3
    ax_x.plot(record.t, dx)
    for sign in (-0.5, 0.5):
        ax_x.axhline(sign * width_predicted * 1e3, color="gray", ls=":")
    ax_x.set_xlabel("time [s]")
    ax_x.set_ylabel("x - x_d [mm]")
    ax_x.set_title("position (dotted: eq. 4.43 width)")
    ax_v.plot(record.t, v)
    ax_v.set_xlabel("time [s]")
    ax_v.set_ylabel("v [mm/s]")
    ax_v.set_title("velocity")
    ax_s.plot(dx, v, lw=0.8)
    ax_s.set_xlabel("x - x_d [mm]")
    ax_s.set_ylabel("v [mm/s]")
    ax_s.set_title("state space")
    for ax in (ax_x, ax_v, ax_s):
        ax.grid(alpha=0.3)
    return _save(fig, path)


def contouring_error(runs: dict[float, tuple[Record, np.ndarray]], path) -> Path:
    """Contouring error x_des - x of PD trajectory runs keyed by K_p, with the continuous
    PD prediction of eq. 4.24 (dotted). Values are (record, desired positions)."""
    fig, ax = plt.subplots(figsize=(8, 4))
    colors = plt.cm.plasma(np.linspace(0.1, 0.8, len(runs)))
    for (k_p, (record, x_des)), color in zip(sorted(runs.items()), colors):
        ax.plot(record.t, (x_des - record.states[:, 0]) * 1e3, color=color, label=f"K_p = {k_p:g}")
        continuous = bounds.continuous_pd_response(
            record.t, x_des, record.meta["mass"], k_p, record.meta["k_d"])
        ax.plot(record.t, (x_des - continuous) * 1e3, ":", color=color)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("x_des - x [mm]")
    ax.set_title("PD contouring error (dotted: continuous PD, eq. 4.24)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return _save(fig, path)
