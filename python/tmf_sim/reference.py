"""A small pure-Python TMF with the FMU's interface, for harness tests without a built FMU.

It implements, independently of the Rust crate and with scipy's HiGHS solvers:

- allocation ``lp`` (LP1, eq. 2.12; for ``line2`` this is the simple assignment eq. 4.11),
  ``lp_counter`` (LP3: LP1 plus the antagonist null-space shift, eqs. 2.34-2.37, which for
  ``line2`` is eq. 4.14), ``milp`` / ``milp_band`` (MILP1/MILP2, eqs. 2.14-2.33) and ``ideal``
  (LP1 with no dead zone); a command outside the envelope is scaled down along its direction;
- modulation ``pwm`` (centred pulse of ``floor(n_disc u / u_max)`` slots, nothing below
  ``u_dead``, eqs. 2.50-2.54) and ``ideal`` (the assignment itself, constant over the interval).

Control ticks are at ``t_start + k / f_ctrl`` and use the command in effect at that instant, as
in the FMU. A communication step must not cross a tick (the master in :mod:`tmf_sim.cosim`
never does). Impulses are integrated exactly for any step length.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import Bounds, LinearConstraint, linprog, milp

from .actuators import StepOutputs, TmfConfig
from .layout import Layout

TICK_TOLERANCE = 1e-9


class ReferenceTmf:
    """Pure-Python stand-in for the ``tmf`` FMU (see module doc for what it implements)."""

    METHODS = ("ideal", "lp", "lp_counter", "milp", "milp_band")
    MODULATORS = ("ideal", "pwm")

    def __init__(self, layout: Layout, config: TmfConfig):
        if config.allocator not in self.METHODS:
            raise ValueError(f"allocator '{config.allocator}' is not one of {self.METHODS}")
        if config.modulator not in self.MODULATORS:
            raise ValueError(f"modulator '{config.modulator}' is not one of {self.MODULATORS}")
        self.layout = layout
        self.config = config
        self.n = layout.n
        self.b = layout.b_body[list(layout.axes), :]
        self.u_dead = config.f_ctrl * config.t_mib * config.u_max
        self.u_disc = config.u_max / config.n_disc
        self.antagonist = self._find_antagonists()
        self.start()

    def _find_antagonists(self) -> list[int | None]:
        """Index of the thruster whose column is the negative of each one (eq. 2.34)."""
        columns = self.layout.b_body.T
        result: list[int | None] = []
        for column in columns:
            match = [j for j, other in enumerate(columns) if np.allclose(other, -column, atol=1e-12)]
            result.append(match[0] if match else None)
        return result

    # -- interface -----------------------------------------------------------------------------

    def start(self, t_start: float = 0.0) -> None:
        """Resets to ``t_start`` with all thrusters off."""
        self.t_start = t_start
        self.command = np.zeros(6)
        self.available = np.ones(self.n, dtype=bool)
        self.impulse = np.zeros(self.n)
        self.levels = np.zeros((self.config.n_disc, self.n))
        self.assigned = np.zeros(self.n)
        self.tick_index = -1
        self.valve_openings = 0
        self.last_level = np.zeros(self.n)

    def set_command(self, wrench: np.ndarray) -> None:
        """Body wrench command in effect from now on."""
        self.command = np.array(wrench, dtype=float)

    def set_available(self, available: np.ndarray) -> None:
        """Availability mask (unavailable thrusters get no thrust)."""
        self.available = np.array(available, dtype=bool)

    def close(self) -> None:
        """Nothing to free."""

    # -- stepping ------------------------------------------------------------------------------

    def _tick_at(self, t: float) -> int | None:
        k = round((t - self.t_start) * self.config.f_ctrl)
        if abs(self.t_start + k / self.config.f_ctrl - t) <= TICK_TOLERANCE:
            return k
        return None

    def step(self, t: float, h: float) -> StepOutputs:
        """Advances ``[t, t + h]``, planning a new interval if ``t`` is a tick."""
        tick = self._tick_at(t)
        if tick is not None and tick != self.tick_index:
            self._plan_interval(tick)
        t_interval = self.t_start + self.tick_index / self.config.f_ctrl
        slot_length = 1.0 / self.config.f_pwm
        begin, end = (t - t_interval) / slot_length, (t + h - t_interval) / slot_length
        if end > self.config.n_disc + 1e-6:
            raise ValueError(f"step [{t}, {t + h}] crosses the control tick after {t_interval}")
        increment = self._impulse_between(begin, end) * slot_length * self.config.u_max
        self.impulse += increment
        wrench_impulse = self.layout.b_body @ increment
        last_slot = min(int(np.ceil(end - 1e-9)) - 1, self.config.n_disc - 1)
        on = self.levels[max(last_slot, 0)] > 0.0
        return StepOutputs(
            impulse=self.impulse.copy(),
            on=on,
            applied=wrench_impulse / h,
            planned=self.layout.b_body @ (self.levels.mean(axis=0) * self.config.u_max),
            fuel=float(self.impulse.sum()),
            n_on=int(on.sum()),
            valve_openings=self.valve_openings,
            status=0,
            solve_time_us=0.0,
        )

    def _impulse_between(self, begin: float, end: float) -> np.ndarray:
        """Integral of the slot levels over ``[begin, end]`` in slot units."""
        total = np.zeros(self.n)
        first, last = int(np.floor(begin + 1e-12)), int(np.ceil(end - 1e-12))
        for slot in range(max(first, 0), min(last, self.config.n_disc)):
            overlap = min(end, slot + 1) - max(begin, slot)
            if overlap > 0.0:
                total += self.levels[slot] * overlap
        return total

    def _plan_interval(self, tick: int) -> None:
        self.tick_index = tick
        target = self.command[list(self.layout.axes)]
        self.assigned = self._allocate(target) * self.available
        self.levels = self._modulate(self.assigned)
        opened = (self.levels > 0.0) & (np.vstack([self.last_level, self.levels[:-1]]) == 0.0)
        self.valve_openings += int(opened.sum())
        self.last_level = self.levels[-1].copy()

    # -- allocation (section 2.3) ----------------------------------------------------------------

    def _allocate(self, target: np.ndarray) -> np.ndarray:
        method = self.config.allocator
        if method in ("milp", "milp_band"):
            u = self._milp(target, band=(method == "milp_band"))
            if u is not None:
                return np.where(u < self.u_disc, 0.0, u) if method == "milp_band" else u
        u = self._lp1(target)
        if method == "lp_counter":
            u = self._counter_thrust(u)
        return u

    def _lp1(self, target: np.ndarray) -> np.ndarray:
        """LP1 (eq. 2.12): minimal fuel with ``B u = T``; outside the envelope the command is
        scaled down along its direction (largest feasible ``s`` with ``B u = s T``)."""
        n, u_max = self.n, self.config.u_max
        upper = np.where(self.available, u_max, 0.0)
        bounds = list(zip(np.zeros(n), upper))
        result = linprog(np.ones(n), A_eq=self.b, b_eq=target, bounds=bounds, method="highs")
        if result.status == 0:
            return np.clip(result.x, 0.0, u_max)
        a_eq = np.hstack([self.b, -target[:, None]])
        cost = np.concatenate([1e-6 * np.ones(n), [-1.0]])
        result = linprog(cost, A_eq=a_eq, b_eq=np.zeros(len(target)), bounds=bounds + [(0, 1)])
        return np.clip(result.x[:n], 0.0, u_max) if result.status == 0 else np.zeros(n)

    def _counter_thrust(self, u_old: np.ndarray) -> np.ndarray:
        """LP3 dead-zone shift (eqs. 2.35-2.37): ``u_new = u_old + B_count u_add``."""
        u_max = self.config.u_max
        u_add = np.where((u_old > self.u_disc) & (u_old < self.u_dead), self.u_dead, 0.0)
        for i, j in enumerate(self.antagonist):
            # Outside eq. 4.16 the pair is clipped to u_max; one whose clipped net thrust is
            # below u_disc (all of them at f_ctrl = 1/t_mib) is not fired.
            if u_add[i] and u_old[i] + self.u_dead > u_max and j is not None:
                if u_max - min(u_old[j] + self.u_dead, u_max) < self.u_disc:
                    u_add[i] = 0.0
        u_new = u_old + u_add
        for i, j in enumerate(self.antagonist):
            if j is not None:
                u_new[j] += u_add[i]
        return np.minimum(u_new, u_max)

    def _milp(self, target: np.ndarray, band: bool) -> np.ndarray | None:
        """MILP1 (eqs. 2.14-2.32) or MILP2 (eq. 2.33) on ``x = [u, z, y, w]``."""
        n, u_max, u_dead = self.n, self.config.u_max, self.u_dead
        c_num = 0.01 * self.u_disc
        big_m = u_max + c_num
        eye, zero = np.eye(n), np.zeros((n, n))
        cost = np.concatenate([np.ones(n), np.zeros(n), 0.01 * np.ones(n), n * u_dead * np.ones(n)])
        y_lower = -self.u_disc if band else 0.0
        constraints = [
            LinearConstraint(np.hstack([self.b, np.zeros((len(target), 3 * n))]), target, target),
            LinearConstraint(np.hstack([eye, big_m * eye, zero, zero]), u_dead, u_dead + u_max),
            LinearConstraint(np.hstack([-eye, zero, big_m * eye, zero]), y_lower, u_max),
            LinearConstraint(np.hstack([zero, eye, eye, -2 * eye]), 0.0, 1.0),
        ]
        upper = np.concatenate([np.where(self.available, u_max, 0.0), np.ones(3 * n)])
        integrality = np.concatenate([np.zeros(n), np.ones(3 * n)])
        result = milp(cost, constraints=constraints, integrality=integrality, bounds=Bounds(0, upper))
        if result.status != 0 or result.x is None:
            return None
        return np.clip(result.x[:n], 0.0, u_max)

    # -- modulation (section 2.4) ----------------------------------------------------------------

    def _modulate(self, u: np.ndarray) -> np.ndarray:
        cfg = self.config
        levels = np.zeros((cfg.n_disc, self.n))
        if cfg.modulator == "ideal":
            levels[:] = u / cfg.u_max
            return levels
        for i, thrust in enumerate(u):
            n_on = int(np.floor(cfg.n_disc * thrust / cfg.u_max + 1e-9))
            if n_on < cfg.n_mib:
                continue
            first = (cfg.n_disc - n_on) // 2
            levels[first : first + n_on, i] = 1.0
        return levels
