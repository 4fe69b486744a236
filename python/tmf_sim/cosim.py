"""The co-simulation master: controller, TMF (FMU or reference) and plant in one loop.

Timing (the contract of the FMU): control ticks are at ``t_k = t_start + k / f_ctrl`` and the
TMF plans each interval from the inputs in effect at ``t_k``. The master therefore

1. at every tick samples the plant, asks the controller for a body wrench and sets it as the
   FMU input (the controller is sampled at the ticks only, see :mod:`tmf_sim.controllers`);
2. advances the FMU with ``doStep`` over communication steps that never cross a tick: the
   configured master step (default ``1 / f_pwm``; a fixed step is laid on a global grid, a
   :class:`RandomStep` draws seeded step lengths), cut at the next tick;
3. after each step maps the increment of the cumulative ``thruster[i].impulse`` outputs
   through the body-frame ``B`` and lets the plant integrate that wrench impulse (or hands the
   increment to a ``thrusters`` model of the real thrusters, see :func:`run_closed_loop`).

Because the plant integrates the delivered impulse, the closed loop does not depend on the
master step beyond the plant's own integration error (see :mod:`tmf_sim.plants`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .plants import PointMass1D, RigidBody6DoF

POINT_TOLERANCE = 1e-9  # s: communication points closer than this to a tick are merged with it


@dataclass(frozen=True)
class RandomStep:
    """Seeded random communication steps, uniform in ``[low, high]`` seconds."""

    low: float
    high: float
    seed: int = 0


def _state_vector(plant) -> np.ndarray:
    if isinstance(plant, PointMass1D):
        return np.array([plant.x, plant.v])
    if isinstance(plant, RigidBody6DoF):
        return np.concatenate([plant.position, plant.velocity, plant.quaternion, plant.omega])
    raise TypeError(f"unknown plant type {type(plant).__name__}")


class _Schedule:
    """Communication points inside one control interval for the chosen master step."""

    def __init__(self, master_step, t_start: float):
        self.t_start = t_start
        self.fixed = None
        self.rng = None
        if isinstance(master_step, RandomStep):
            if not 0.0 < master_step.low <= master_step.high:
                raise ValueError(f"RandomStep needs 0 < low <= high, got {master_step}")
            self.random = master_step
            self.rng = np.random.default_rng(master_step.seed)
        else:
            if not (master_step > 0.0 and math.isfinite(master_step)):
                raise ValueError(f"master step = {master_step} must be a finite number > 0")
            self.fixed = float(master_step)

    def points(self, t_begin: float, t_end: float) -> list[float]:
        """Communication points in ``(t_begin, t_end]``, ending exactly at ``t_end``."""
        if self.fixed is not None:
            h = self.fixed
            j = math.floor((t_begin - self.t_start) / h + POINT_TOLERANCE / h) + 1
            inner = []
            while True:
                t = self.t_start + j * h
                if t >= t_end - POINT_TOLERANCE:
                    break
                if t > t_begin + POINT_TOLERANCE:
                    inner.append(t)
                j += 1
            return inner + [t_end]
        points, t = [], t_begin
        while True:
            t += float(self.rng.uniform(self.random.low, self.random.high))
            if t >= t_end - POINT_TOLERANCE:
                return points + [t_end]
            points.append(t)


@dataclass
class Record:
    """Everything one closed-loop run produced. Step arrays have one row per communication
    step; ``t`` and ``states`` have one more row (the initial state)."""

    thruster_names: tuple
    b_body: np.ndarray
    u_max: float
    t_mib: float
    f_ctrl: float
    f_pwm: float
    t: np.ndarray
    h: np.ndarray
    states: np.ndarray
    impulse_increment: np.ndarray
    wrench_impulse: np.ndarray
    on: np.ndarray
    applied: np.ndarray
    fuel_reported: np.ndarray
    valve_openings: np.ndarray
    n_on: np.ndarray
    status: np.ndarray
    solve_time_us: np.ndarray
    tick_t: np.ndarray
    tick_command: np.ndarray
    tick_planned: np.ndarray
    tick_state: np.ndarray
    tick_available: np.ndarray  # failed-thruster mask in effect at each tick (True: usable)
    meta: dict = field(default_factory=dict)

    def fuel(self) -> np.ndarray:
        """Cumulative fuel [N s] at ``t``: the integral of all thrusts (section 4.1.3)."""
        return np.concatenate([[0.0], np.cumsum(self.impulse_increment.sum(axis=1))])

    def total_fuel(self) -> float:
        """Fuel of the whole run [N s]."""
        return float(self.impulse_increment.sum())

    def pulses(self) -> list[tuple[int, float, float]]:
        """``(thruster, start time, on-time)`` of every pulse. A pulse is a run of steps with
        impulse; its on-time is its impulse over ``u_max`` (exact for any step length as long
        as two pulses are separated by at least one step without impulse)."""
        found = []
        firing = self.impulse_increment > 1e-12 * self.u_max
        for i in range(firing.shape[1]):
            column = np.concatenate([[False], firing[:, i], [False]])
            edges = np.flatnonzero(np.diff(column.astype(int)))
            for begin, end in zip(edges[::2], edges[1::2]):
                on_time = self.impulse_increment[begin:end, i].sum() / self.u_max
                found.append((i, float(self.t[begin]), float(on_time)))
        return found

    def save(self, path: str | Path) -> None:
        """Writes all arrays to a compressed ``.npz``."""
        arrays = {k: v for k, v in self.__dict__.items() if isinstance(v, np.ndarray)}
        np.savez_compressed(path, thruster_names=np.array(self.thruster_names), **arrays)


class _Recorder:
    """Collects per-step and per-tick rows, then stacks them into a :class:`Record`."""

    def __init__(self, plant):
        self.steps: dict[str, list] = {k: [] for k in (
            "t", "h", "states", "impulse_increment", "wrench_impulse", "on", "applied",
            "fuel_reported", "valve_openings", "n_on", "status", "solve_time_us")}
        self.ticks: dict[str, list] = {k: [] for k in ("t", "command", "planned", "state",
                                                       "available")}
        self.steps["t"].append(0.0)
        self.steps["states"].append(_state_vector(plant))

    def tick(self, t: float, command: np.ndarray, plant, available: np.ndarray) -> None:
        self.ticks["t"].append(t)
        self.ticks["available"].append(available)
        self.ticks["command"].append(np.array(command, dtype=float))
        self.ticks["state"].append(_state_vector(plant))

    def step(self, t_end, h, increment, wrench_impulse, outputs, plant, first_in_interval):
        s = self.steps
        s["t"].append(t_end)
        s["h"].append(h)
        s["states"].append(_state_vector(plant))
        s["impulse_increment"].append(increment)
        s["wrench_impulse"].append(wrench_impulse)
        s["on"].append(outputs.on)
        s["applied"].append(outputs.applied)
        s["fuel_reported"].append(outputs.fuel)
        s["valve_openings"].append(outputs.valve_openings)
        s["n_on"].append(outputs.n_on)
        s["status"].append(outputs.status)
        s["solve_time_us"].append(outputs.solve_time_us)
        if first_in_interval:
            self.ticks["planned"].append(outputs.planned)

    def finish(self, actuator, t_start: float, meta: dict) -> Record:
        s, k = self.steps, self.ticks
        s["t"][0] = t_start
        cfg = actuator.config
        return Record(
            thruster_names=tuple(actuator.layout.thruster_names),
            b_body=actuator.layout.b_body,
            u_max=cfg.u_max,
            t_mib=cfg.t_mib,
            f_ctrl=cfg.f_ctrl,
            f_pwm=cfg.f_pwm,
            t=np.array(s["t"]),
            h=np.array(s["h"]),
            states=np.array(s["states"]),
            impulse_increment=np.array(s["impulse_increment"]),
            wrench_impulse=np.array(s["wrench_impulse"]),
            on=np.array(s["on"], dtype=bool),
            applied=np.array(s["applied"]),
            fuel_reported=np.array(s["fuel_reported"]),
            valve_openings=np.array(s["valve_openings"]),
            n_on=np.array(s["n_on"]),
            status=np.array(s["status"]),
            solve_time_us=np.array(s["solve_time_us"]),
            tick_t=np.array(k["t"]),
            tick_command=np.array(k["command"]),
            tick_planned=np.array(k["planned"]),
            tick_state=np.array(k["state"]),
            tick_available=np.array(k["available"], dtype=bool),
            meta=meta,
        )


def _availability(available, n: int):
    """The mask function of ``run_closed_loop(available=...)``, checking every mask it gives."""

    def checked(mask, t: float) -> np.ndarray:
        values = np.asarray(mask)
        boolean = values.dtype.kind in "bi" and np.isin(values, (0, 1)).all()
        if values.shape != (n,) or not boolean:
            raise ValueError(f"available at t = {t:g} s must be {n} booleans (one per "
                             f"thruster, False: failed), got {mask!r}")
        return values.astype(bool)

    if available is None:
        everything = np.ones(n, dtype=bool)
        return lambda t: everything
    if callable(available):
        return lambda t: checked(available(t), t)
    fixed = checked(available, 0.0)
    return lambda t: fixed


def run_closed_loop(
    actuator,
    plant,
    controller,
    duration: float,
    master_step=None,
    t_start: float = 0.0,
    meta: dict | None = None,
    thrusters=None,
    available=None,
    stop_at_duration: bool = False,
) -> Record:
    """Runs ``ceil(duration f_ctrl)`` control intervals (at least one: a run shorter than an
    interval still covers it) and returns the :class:`Record`; ``duration`` must be a finite
    time > 0 s. With ``stop_at_duration`` the last interval is cut at ``t_start + duration``
    instead, so the record ends exactly there (the campaign's ``t_end`` of eq. 5.7).

    ``master_step``: communication step [s] (default ``1 / f_pwm``) or a :class:`RandomStep`.
    The actuator is started at ``t_start``; the plant starts from its current state.
    ``thrusters``: the thrusters that really act on the plant, an object with
    ``wrench_impulse(increment, outputs, h)`` returning the body wrench impulse delivered in a
    step from the TMF's per-thruster impulse increment and step outputs (see
    :mod:`tmf_sim.uncertainty`); default: ideal thrusters of the actuator's own layout.
    ``available``: the failed-thruster mask, ``n`` booleans (False: failed) for the whole run,
    or a function of the tick time returning them; it is set before every tick's first step,
    so the TMF leaves a failed thruster out of that interval's plan (``Record.tick_available``).
    """
    if not (duration > 0.0 and math.isfinite(duration)):
        raise ValueError(f"duration = {duration} must be a finite time > 0 s")
    # Starting first lets the TMF check its settings (and name a bad one) before they are used.
    actuator.start(t_start)
    cfg = actuator.config
    schedule = _Schedule(master_step if master_step is not None else 1.0 / cfg.f_pwm, t_start)
    # The tolerance keeps a duration of whole intervals from gaining one by rounding.
    intervals = max(1, math.ceil(duration * cfg.f_ctrl - 1e-9))
    layout = actuator.layout
    mask_at = _availability(available, layout.n)
    recorder = _Recorder(plant)
    previous_impulse = np.zeros(layout.n)
    for k in range(intervals):
        t_tick = t_start + k / cfg.f_ctrl
        command = controller.command(t_tick, plant.state())
        actuator.set_command(command)
        mask = mask_at(t_tick)
        if available is not None:
            actuator.set_available(mask)
        recorder.tick(t_tick, command, plant, mask)
        t = t_tick
        t_interval_end = t_start + (k + 1) / cfg.f_ctrl
        if stop_at_duration and t_start + duration < t_interval_end - POINT_TOLERANCE:
            t_interval_end = t_start + duration
        for index, t_next in enumerate(schedule.points(t_tick, t_interval_end)):
            h = t_next - t
            outputs = actuator.step(t, h)
            increment = outputs.impulse - previous_impulse
            previous_impulse = outputs.impulse
            if thrusters is None:
                wrench_impulse = layout.b_body @ increment
            else:
                wrench_impulse = thrusters.wrench_impulse(increment, outputs, h)
            plant.apply_impulse(wrench_impulse, h)
            recorder.step(t_next, h, increment, wrench_impulse, outputs, plant, index == 0)
            t = t_next
    return recorder.finish(actuator, t_start, dict(meta or {}))
