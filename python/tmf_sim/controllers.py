"""Controllers and reference trajectories of thesis chapters 4 and 5.

All controllers are sampled: the master calls :meth:`command` at every control tick
``t_k = t_start + k / f_ctrl`` with the plant state at that instant and holds the returned
body-frame wrench ``[Fx, Fy, Fz, Tx, Ty, Tz]`` until the next tick (the FMU uses the inputs in
effect at its ticks, so sampling anywhere else would only add a delay).

- :class:`DController`: ``F = K_d (v_des - v)`` (section 4.1.1), gain from eq. 4.8;
- :class:`PDController`: ``F = K_p (x_d - x) + K_d (v_d - v)`` (eq. 4.38), critically damped
  with eq. 4.22, following a :class:`Trajectory` of quintic segments (eqs. 4.25-4.31);
- :class:`PoseHoldController`: 6-DoF hold of an inertial position (PD, eq. 5.5) and of an
  attitude (quaternion-vector PD, eqs. 5.3-5.4); with ``k_q = 0`` the attitude part is the pure
  angular-momentum damper of eq. 5.6.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import bounds
from .plants import PointMassState, RigidBodyState, quat_conjugate, quat_multiply, quat_to_matrix


def _axis_wrench(axis: int, value: float) -> np.ndarray:
    wrench = np.zeros(6)
    wrench[axis] = value
    return wrench


@dataclass
class DController:
    """1-D velocity damper ``F = K_d (v_des - v)`` on wrench axis ``axis``."""

    k_d: float
    v_des: float = 0.0
    axis: int = 0

    @classmethod
    def from_c_samp(cls, f_ctrl: float, mass: float, c_samp: float, axis: int = 0):
        """``K_d = f_ctrl m / c_samp`` (eq. 4.8)."""
        return cls(k_d=bounds.k_d_from_c_samp(f_ctrl, mass, c_samp), axis=axis)

    def command(self, t: float, state: PointMassState) -> np.ndarray:
        """Body wrench for the sampled state."""
        return _axis_wrench(self.axis, self.k_d * (self.v_des - state.v))


@dataclass(frozen=True)
class QuinticSegment:
    """Rest-to-rest quintic from ``x_s`` at ``t_start`` to ``x_e`` after ``duration``."""

    t_start: float
    x_s: float
    x_e: float
    duration: float

    def coefficients(self) -> tuple[float, ...]:
        """``a_0 .. a_5`` of eqs. 4.26-4.31 (time measured from ``t_start``)."""
        dx, te = self.x_e - self.x_s, self.duration
        return (self.x_s, 0.0, 0.0, 10.0 * dx / te**3, -15.0 * dx / te**4, 6.0 * dx / te**5)

    def evaluate(self, t: float) -> tuple[float, float, float]:
        """Desired position, velocity, acceleration (eq. 4.25 and its derivatives)."""
        tau = min(max(t - self.t_start, 0.0), self.duration)
        a0, a1, a2, a3, a4, a5 = self.coefficients()
        x = a0 + a1 * tau + a2 * tau**2 + a3 * tau**3 + a4 * tau**4 + a5 * tau**5
        if t - self.t_start >= self.duration or t < self.t_start:
            return x, 0.0, 0.0
        v = a1 + 2 * a2 * tau + 3 * a3 * tau**2 + 4 * a4 * tau**3 + 5 * a5 * tau**4
        a = 2 * a2 + 6 * a3 * tau + 12 * a4 * tau**2 + 20 * a5 * tau**3
        return x, v, a


@dataclass
class Trajectory:
    """A position hold at ``x_hold`` interrupted by quintic segments (Fig. 4.9 style)."""

    x_hold: float = 0.0
    segments: list[QuinticSegment] = field(default_factory=list)

    def then_move(self, t_start: float, x_e: float, duration: float) -> "Trajectory":
        """Appends a move from the current end position to ``x_e``."""
        x_s = self.segments[-1].x_e if self.segments else self.x_hold
        self.segments.append(QuinticSegment(t_start, x_s, x_e, duration))
        return self

    def evaluate(self, t: float) -> tuple[float, float, float]:
        """Desired position, velocity and acceleration at ``t``."""
        active = None
        for segment in self.segments:
            if t >= segment.t_start:
                active = segment
        if active is None:
            return self.x_hold, 0.0, 0.0
        return active.evaluate(t)

    def positions(self, t: np.ndarray) -> np.ndarray:
        """Desired positions at many times."""
        return np.array([self.evaluate(float(ti))[0] for ti in t])


@dataclass
class PDController:
    """1-D PD ``F = K_p (x_d - x) + K_d (v_d - v)`` (eq. 4.38) following a trajectory."""

    k_p: float
    k_d: float
    trajectory: Trajectory = field(default_factory=Trajectory)
    axis: int = 0

    @classmethod
    def critically_damped(cls, k_p: float, mass: float, trajectory: Trajectory, axis: int = 0):
        """``K_d = 2 sqrt(m K_p)`` (eq. 4.22)."""
        return cls(k_p, bounds.k_d_critical(mass, k_p), trajectory, axis)

    def command(self, t: float, state: PointMassState) -> np.ndarray:
        """Body wrench for the sampled state."""
        x_d, v_d, _ = self.trajectory.evaluate(t)
        return _axis_wrench(self.axis, self.k_p * (x_d - state.x) + self.k_d * (v_d - state.v))


@dataclass
class PoseHoldController:
    """6-DoF hold: inertial position PD (eq. 5.5) and attitude PD on the quaternion vector part
    (eqs. 5.3-5.4), both output as one body-frame wrench. Gains are per axis (3-vectors)."""

    k_p: np.ndarray
    k_d: np.ndarray
    k_q: np.ndarray
    k_w: np.ndarray
    position_ref: np.ndarray = field(default_factory=lambda: np.zeros(3))
    quaternion_ref: np.ndarray = field(default_factory=lambda: np.array([1.0, 0, 0, 0]))

    @classmethod
    def from_c_samp(
        cls,
        f_ctrl: float,
        mass: float,
        inertia: np.ndarray,
        c_samp_position: float,
        c_samp_attitude: float,
        hold_attitude: bool = True,
        hold_position: bool = True,
    ) -> "PoseHoldController":
        """Chapter-4 tuning per axis: ``K_p = (f_ctrl / c)^2 m`` (eq. 4.34) with the critically
        damped ``K_d = 2 sqrt(m K_p)`` (eq. 4.22); the same for each principal inertia. The
        quaternion vector part is half the rotation angle, so ``k_q = 2 K_theta``. Without
        ``hold_attitude`` the attitude loop is the angular-momentum damper of eq. 5.6 with
        ``K_w = f_ctrl J / c`` (eq. 4.8); without ``hold_position`` the translation is the
        momentum damper ``K_d = f_ctrl m / c`` (eq. 4.8) with no position feedback."""
        inertia_diag = np.diag(np.asarray(inertia, dtype=float))
        k_p = bounds.k_p_from_c_samp(f_ctrl, mass, c_samp_position)
        k_theta = (f_ctrl / c_samp_attitude) ** 2 * inertia_diag
        if hold_attitude:
            k_q = 2.0 * k_theta
            k_w = 2.0 * np.sqrt(inertia_diag * k_theta)
        else:
            k_q = np.zeros(3)
            k_w = f_ctrl * inertia_diag / c_samp_attitude
        k_d = bounds.k_d_critical(mass, k_p)
        if not hold_position:
            k_p, k_d = 0.0, bounds.k_d_from_c_samp(f_ctrl, mass, c_samp_position)
        return cls(
            k_p=np.full(3, k_p),
            k_d=np.full(3, k_d),
            k_q=k_q,
            k_w=k_w,
        )

    def attitude_error_vector(self, quaternion: np.ndarray) -> np.ndarray:
        """Vector part of ``q_ref^-1 (x) q`` with the sign that gives the short rotation."""
        q_err = quat_multiply(quat_conjugate(self.quaternion_ref), quaternion)
        return q_err[1:] * (1.0 if q_err[0] >= 0.0 else -1.0)

    def command(self, t: float, state: RigidBodyState) -> np.ndarray:
        """Body wrench for the sampled state."""
        force_inertial = self.k_p * (self.position_ref - state.position) - self.k_d * state.velocity
        force_body = quat_to_matrix(state.quaternion).T @ force_inertial
        torque = -self.k_q * self.attitude_error_vector(state.quaternion) - self.k_w * state.omega
        return np.concatenate([force_body, torque])
