"""Plants driven by the impulse the TMF delivers in each communication step.

The FMU reports the cumulative impulse of every thruster (``thruster[i].impulse``); the master
takes the increment over one communication step, maps it through the body-frame ``B``
(:mod:`tmf_sim.layout`) and hands the resulting body wrench impulse ``J`` (force and torque
impulse) to :meth:`apply_impulse` together with the step length ``h``.

Within a PWM slot every thrust is constant, so with the default master step ``h = 1/f_pwm`` the
wrench ``J / h`` is exactly the constant wrench of the step:

- :class:`PointMass1D` (chapter 4) then integrates exactly: ``v += J/m``, ``x += v h + J h/(2m)``.
  The velocity stays exact for any ``h``; the position carries the (small) error of spreading
  an impulse evenly over a longer step, zero for pulses centred in the step.
- :class:`RigidBody6DoF` (section 5.3) integrates translation in the inertial frame and the
  attitude with a scalar-first unit quaternion (body to inertial) and Euler's equations, using
  classical RK4 on sub-steps of at most ``max_substep``. Momentum changes are exact for an
  isotropic inertia (the gyroscopic term vanishes and RK4 is exact for constant torque); the
  remaining error is the RK4 truncation of the attitude kinematics, ``O(h^5 |omega|^5)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# ---------------------------------------------------------------------------------------------
# Quaternions: scalar first, q = [w, x, y, z], rotating body vectors into the inertial frame.


def quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product ``a (x) b``."""
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    )


def quat_conjugate(q: np.ndarray) -> np.ndarray:
    """Inverse of a unit quaternion."""
    return np.array([q[0], -q[1], -q[2], -q[3]])


def quat_to_matrix(q: np.ndarray) -> np.ndarray:
    """Rotation matrix ``R`` with ``v_inertial = R v_body``."""
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def quat_from_rotation_vector(phi: np.ndarray) -> np.ndarray:
    """Unit quaternion of a rotation by ``|phi|`` about ``phi / |phi|``."""
    angle = float(np.linalg.norm(phi))
    if angle < 1e-300:
        return np.array([1.0, 0.0, 0.0, 0.0])
    axis = np.asarray(phi) / angle
    return np.concatenate([[math.cos(angle / 2)], math.sin(angle / 2) * axis])


def quat_error_angle(q: np.ndarray, q_ref: np.ndarray) -> float:
    """Rotation angle [rad] between two attitudes, in [0, pi]."""
    dq = quat_multiply(quat_conjugate(q_ref), q)
    return 2.0 * math.atan2(float(np.linalg.norm(dq[1:])), abs(float(dq[0])))


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """3-D cross product (``np.cross`` is an order of magnitude slower on tiny arrays)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def _check_mass(mass) -> None:
    if not (mass > 0.0 and math.isfinite(mass)):
        raise ValueError(f"mass = {mass} must be a finite number > 0 [kg]")


def _checked_inertia(inertia) -> np.ndarray:
    """The inertia as a float 3x3 array, refused unless finite, symmetric (to 1e-9 of its
    largest entry: ``eigvalsh`` would silently use one triangle) and positive definite."""
    matrix = np.asarray(inertia, dtype=float)
    if matrix.shape != (3, 3) or not np.all(np.isfinite(matrix)):
        raise ValueError(f"inertia must be a finite 3x3 matrix [kg m^2], got {inertia!r}")
    if np.abs(matrix - matrix.T).max() > 1e-9 * np.abs(matrix).max():
        raise ValueError(f"inertia must be symmetric, got {matrix.tolist()}")
    if np.any(np.linalg.eigvalsh(matrix) <= 0.0):
        raise ValueError(f"inertia must be positive definite, got {matrix.tolist()}")
    return matrix


# ---------------------------------------------------------------------------------------------


@dataclass
class PointMassState:
    """Position [m] and velocity [m/s] of the 1-D point mass."""

    x: float
    v: float


class PointMass1D:
    """The 1-D point mass of chapter 4, pushed along one body wrench axis (``Fx`` by default)."""

    def __init__(self, mass: float, x0: float = 0.0, v0: float = 0.0, axis: int = 0):
        _check_mass(mass)
        self.mass = float(mass)
        self.axis = axis
        self.x = float(x0)
        self.v = float(v0)

    def state(self) -> PointMassState:
        """Current state."""
        return PointMassState(self.x, self.v)

    def apply_impulse(self, wrench_impulse: np.ndarray, h: float) -> None:
        """Advances by ``h`` under the body wrench impulse ``wrench_impulse`` [N s]."""
        impulse = float(wrench_impulse[self.axis])
        self.x += self.v * h + impulse * h / (2.0 * self.mass)
        self.v += impulse / self.mass

    def momentum(self) -> float:
        """Linear momentum [N s]."""
        return self.mass * self.v


@dataclass
class RigidBodyState:
    """Inertial position/velocity, attitude quaternion (body to inertial), body angular rate."""

    position: np.ndarray
    velocity: np.ndarray
    quaternion: np.ndarray
    omega: np.ndarray


def cube_inertia(mass: float, side: float) -> np.ndarray:
    """Inertia of a homogeneous cube about its centre: ``m a^2 / 6`` on every axis."""
    return np.eye(3) * mass * side**2 / 6.0


class RigidBody6DoF:
    """A free rigid body (no gravity) whose centre of mass is the torque reference of ``B``."""

    def __init__(
        self,
        mass: float,
        inertia: np.ndarray,
        position: np.ndarray | None = None,
        velocity: np.ndarray | None = None,
        quaternion: np.ndarray | None = None,
        omega: np.ndarray | None = None,
        max_substep: float = 0.005,
    ):
        _check_mass(mass)
        inertia = _checked_inertia(inertia)
        self.mass = float(mass)
        self.inertia = inertia
        self.inertia_inv = np.linalg.inv(inertia)
        self.max_substep = max_substep
        self.position = np.zeros(3) if position is None else np.array(position, dtype=float)
        self.velocity = np.zeros(3) if velocity is None else np.array(velocity, dtype=float)
        q = np.array([1.0, 0, 0, 0]) if quaternion is None else np.array(quaternion, float)
        if q.shape != (4,) or not np.all(np.isfinite(q)) or np.linalg.norm(q) == 0.0:
            raise ValueError(f"quaternion = {quaternion!r} must be four finite numbers, not all "
                             "zero [w, x, y, z]")
        self.quaternion = q / np.linalg.norm(q)
        self.omega = np.zeros(3) if omega is None else np.array(omega, dtype=float)

    def state(self) -> RigidBodyState:
        """A copy of the current state."""
        return RigidBodyState(
            self.position.copy(), self.velocity.copy(), self.quaternion.copy(), self.omega.copy()
        )

    def linear_momentum(self) -> np.ndarray:
        """Inertial linear momentum [N s]."""
        return self.mass * self.velocity

    def angular_momentum(self) -> np.ndarray:
        """Inertial angular momentum about the centre of mass [N m s]."""
        return quat_to_matrix(self.quaternion) @ (self.inertia @ self.omega)

    def _derivative(self, y: np.ndarray, force: np.ndarray, torque: np.ndarray) -> np.ndarray:
        q, omega = y[6:10], y[10:13]
        acceleration = quat_to_matrix(q) @ force / self.mass
        q_dot = 0.5 * quat_multiply(q, np.array([0.0, omega[0], omega[1], omega[2]]))
        omega_dot = self.inertia_inv @ (torque - _cross(omega, self.inertia @ omega))
        return np.concatenate([y[3:6], acceleration, q_dot, omega_dot])

    def apply_impulse(self, wrench_impulse: np.ndarray, h: float) -> None:
        """Advances by ``h`` under the constant body wrench ``wrench_impulse / h``."""
        if h <= 0.0:
            return
        wrench = np.asarray(wrench_impulse, dtype=float) / h
        force, torque = wrench[:3], wrench[3:]
        y = np.concatenate([self.position, self.velocity, self.quaternion, self.omega])
        substeps = max(1, math.ceil(h / self.max_substep - 1e-9))
        dt = h / substeps
        for _ in range(substeps):
            k1 = self._derivative(y, force, torque)
            k2 = self._derivative(y + 0.5 * dt * k1, force, torque)
            k3 = self._derivative(y + 0.5 * dt * k2, force, torque)
            k4 = self._derivative(y + dt * k3, force, torque)
            y = y + dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
            y[6:10] /= np.linalg.norm(y[6:10])
        self.position, self.velocity = y[0:3], y[3:6]
        self.quaternion, self.omega = y[6:10], y[10:13]
