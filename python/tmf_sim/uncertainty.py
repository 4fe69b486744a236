"""The uncertain real system of thesis section 5.4 around the 6-DoF hold, one sample at a time.

The TMF (the FMU) always plans with the *nominal* layout and the controller always uses the
*nominal* mass properties (:class:`tmf_sim.scenarios.HoldCase`); what differs per sample is the
real system the plant integrates:

- :class:`Misalignment` (scenario 1, Table 5.1): every thruster's position and pointing, and
  the offset between the geometry frame and the base frame (eq. 2.4), give the *true* ``B``;
- :class:`BaseUncertainty` (scenario 2): true mass, inertia and centre of mass of the base;
  the body's reference point (the nominal centre of mass, which the TMF's torques refer to
  and the controller holds) is then off the true centre of mass;
- :class:`SensorNoise` (scenario 6): white Gaussian noise on the measured position, attitude,
  velocity and rate of the reference point, drawn at every control tick;
- :class:`ThrusterErrors` (scenario 12, beyond the thesis; the error sources of section
  5.4.1 it lists but never simulates): thrust bias and jitter, a valve transition time and a
  misfire probability per valve opening, acting on what each valve delivers
  (:class:`TrueThrusters`).

Every sample's random numbers come from ``SeedSequence([seed, scenario, sample])`` alone
(one spawned stream per use, :func:`sample_streams`), so a sample is reproduced bit for bit
wherever and whenever it runs. :func:`run_sample` runs one sample through
:func:`tmf_sim.cosim.run_closed_loop` and returns its metrics (eq. 5.7: minimum and maximum
errors after convergence). All deviations are exact no-ops at zero: a scenario scaled to zero
gives the baseline to the last bit. See ``docs/campaign.md`` for the table of distributions.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, fields, replace

import numpy as np

from .cosim import Record, run_closed_loop
from .layout import LayoutError, layout_from_dict
from .layout import _direction as thruster_direction
from .plants import (
    RigidBody6DoF,
    RigidBodyState,
    _cross,
    quat_from_rotation_vector,
    quat_multiply,
    quat_to_matrix,
)
from .scenarios import HoldCase

# ---------------------------------------------------------------------------------------------
# Distributions (Table 5.1 and the thruster-level errors of scenario 12)


@dataclass(frozen=True)
class Misalignment:
    """Thruster misalignment (scenario 1): Gaussian, per thruster and axis / angle."""

    position_sigma: float = 0.5e-3  # m, thruster displacement x, y, z
    angle_sigma: float = math.radians(0.5)  # rad, azimuth and elevation (pointing)
    frame_offset_sigma: float = 0.025  # m, geometry frame to base frame x, y, z


@dataclass(frozen=True)
class BaseUncertainty:
    """Base mass properties (scenario 2)."""

    mass_half_width: float = 0.05  # relative, uniform in [-w, w] (300 kg +- 15 kg)
    inertia_sigma: float = 0.025  # relative, Gaussian per body axis, on top of the mass scaling
    com_sigma: float = 0.025  # m, Gaussian per axis


@dataclass(frozen=True)
class SensorNoise:
    """Measurement noise of the reference point's state (scenario 6), Gaussian per axis."""

    position_sigma: float = 3e-3  # m
    attitude_sigma: float = math.radians(0.3)  # rad, small rotation about each body axis
    velocity_sigma: float = 2e-3  # m/s
    rate_sigma: float = math.radians(0.3)  # rad/s


@dataclass(frozen=True)
class ThrusterErrors:
    """Thruster-level errors (scenario 12, section 5.4.1 items 3 and 4)."""

    bias_sigma: float = 0.02  # relative thrust, Gaussian, constant per thruster and sample
    jitter_sigma: float = 0.01  # relative thrust, Gaussian, new in every PWM slot
    transition_min: float = 1e-3  # s, valve transition time uniform in [min, max] per thruster
    transition_max: float = 3e-3  # s
    misfire_probability: float = 0.01  # per valve opening: the whole opening delivers nothing


def _scaled(group, factor: float):
    if group is None:
        return None
    return replace(group, **{f.name: getattr(group, f.name) * factor for f in fields(group)})


@dataclass(frozen=True)
class Scenario:
    """A numbered set of active error groups (``None`` = absent)."""

    number: int
    title: str
    misalignment: Misalignment | None = None
    base: BaseUncertainty | None = None
    noise: SensorNoise | None = None
    thruster: ThrusterErrors | None = None

    @property
    def deterministic(self) -> bool:
        """True when nothing is random: every sample is the same run."""
        return not (self.misalignment or self.base or self.noise or self.thruster)

    def scaled(self, factor: float) -> "Scenario":
        """The same scenario with every deviation (sigma, half width, transition times,
        misfire probability) multiplied by ``factor``; ``0`` switches them off in place."""
        return replace(self, misalignment=_scaled(self.misalignment, factor),
                       base=_scaled(self.base, factor), noise=_scaled(self.noise, factor),
                       thruster=_scaled(self.thruster, factor))


_MIS, _BASE, _NOISE, _THR = Misalignment(), BaseUncertainty(), SensorNoise(), ThrusterErrors()

#: The scenarios of section 5.4.3 that apply to a plant without an arm, plus 12 and 13.
SCENARIOS: dict[int, Scenario] = {s.number: s for s in (
    Scenario(0, "baseline (no uncertainty)"),
    Scenario(1, "thruster misalignment", misalignment=_MIS),
    Scenario(2, "base uncertainties", base=_BASE),
    Scenario(5, "combination of 1 and 2", misalignment=_MIS, base=_BASE),
    Scenario(6, "sensor noise", noise=_NOISE),
    Scenario(7, "1 + sensor noise", misalignment=_MIS, noise=_NOISE),
    Scenario(8, "2 + sensor noise", base=_BASE, noise=_NOISE),
    Scenario(11, "5 + sensor noise", misalignment=_MIS, base=_BASE, noise=_NOISE),
    Scenario(12, "thruster-level errors", thruster=_THR),
    Scenario(13, "12 + sensor noise", thruster=_THR, noise=_NOISE),
)}

#: Thesis scenarios that need the robot arm, which this plant does not have.
NOT_APPLICABLE: dict[int, str] = {
    3: "uncertainties of the 7 robot-arm links",
    4: "uncertainties of the gripper",
    9: "scenario 3 (robot-arm links) + sensor noise",
    10: "scenario 4 (gripper) + sensor noise",
}

STREAMS = ("misalignment", "base", "thruster", "noise", "jitter", "misfire")


def sample_streams(seed: int, scenario: int, sample: int) -> dict[str, np.random.Generator]:
    """Independent generators of one sample, spawned from ``SeedSequence([seed, scenario,
    sample])`` in the fixed order of :data:`STREAMS`."""
    children = np.random.SeedSequence([seed, scenario, sample]).spawn(len(STREAMS))
    return {name: np.random.default_rng(child) for name, child in zip(STREAMS, children)}


# ---------------------------------------------------------------------------------------------
# Sampling the parameters (the ``p_*`` columns)


def sample_parameters(scenario: Scenario, thruster_names, seed: int, sample: int,
                      streams: dict | None = None) -> dict[str, float]:
    """The sampled parameters of one sample, in SI units (m, rad, s) or relative (1)."""
    streams = streams or sample_streams(seed, scenario.number, sample)
    names = list(thruster_names)
    params: dict[str, float] = {}
    if scenario.misalignment:
        m, rng = scenario.misalignment, streams["misalignment"]
        position = m.position_sigma * rng.standard_normal((len(names), 3))
        angles = m.angle_sigma * rng.standard_normal((len(names), 2))
        for name, dr, (d_az, d_el) in zip(names, position, angles):
            params.update({f"p_{name}_dx": dr[0], f"p_{name}_dy": dr[1], f"p_{name}_dz": dr[2],
                           f"p_{name}_daz": d_az, f"p_{name}_del": d_el})
        offset = m.frame_offset_sigma * rng.standard_normal(3)
        params.update({f"p_frame_d{a}": v for a, v in zip("xyz", offset)})
    if scenario.base:
        b, rng = scenario.base, streams["base"]
        params["p_mass_rel"] = rng.uniform(-b.mass_half_width, b.mass_half_width)
        inertia = b.inertia_sigma * rng.standard_normal(3)
        params.update({f"p_inertia_rel_{a}": v for a, v in zip("xyz", inertia)})
        com = b.com_sigma * rng.standard_normal(3)
        params.update({f"p_com_{a}": v for a, v in zip("xyz", com)})
    if scenario.thruster:
        e, rng = scenario.thruster, streams["thruster"]
        bias = e.bias_sigma * rng.standard_normal(len(names))
        transition = rng.uniform(e.transition_min, e.transition_max, len(names))
        for name, b_i, t_i in zip(names, bias, transition):
            params.update({f"p_{name}_bias": b_i, f"p_{name}_t_tr": t_i})
    return {k: float(v) for k, v in params.items()}


# ---------------------------------------------------------------------------------------------
# The true system of one sample


def tangent_frame(direction: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Unit vectors of increasing azimuth and elevation at ``direction`` (eq. 2.1's angles);
    along +-z, where the azimuth is undefined, the frame of azimuth 0 is used."""
    d = np.asarray(direction, dtype=float)
    horizontal = math.hypot(d[0], d[1])
    if horizontal < 1e-12:
        east = np.array([0.0, 1.0, 0.0])
    else:
        east = np.array([-d[1] / horizontal, d[0] / horizontal, 0.0])
    return east, _cross(d, east)


def misaligned_direction(direction, d_azimuth: float, d_elevation: float) -> np.ndarray:
    """``direction`` turned by ``d_azimuth`` towards increasing azimuth and then by
    ``d_elevation`` towards increasing elevation, both in its tangent frame: the isotropic
    pointing error, defined for every direction (unlike eq. 2.1's angles at the poles) and
    exactly ``direction`` for zero angles."""
    d = np.asarray(direction, dtype=float)
    east, north = tangent_frame(d)
    turned = math.cos(d_azimuth) * d + math.sin(d_azimuth) * east
    return math.cos(d_elevation) * turned + math.sin(d_elevation) * north


def true_layout_b(layout_data: dict, params: dict) -> np.ndarray:
    """Body-frame ``B`` (about the nominal centre of mass) of the misaligned thrusters."""
    data = copy.deepcopy(layout_data)
    for spec in data["thrusters"]:
        name = spec.get("name", "?")
        if f"p_{name}_dx" not in params:
            continue
        if "position" not in spec or not ("direction" in spec or "azimuth_deg" in spec):
            raise LayoutError(f"thruster '{name}': misalignment needs 'position' and a "
                              "direction, not a raw 'column'")
        dr = np.array([params[f"p_{name}_d{a}"] for a in "xyz"])
        spec["position"] = list(np.asarray(spec["position"], dtype=float) + dr)
        spec["direction"] = list(misaligned_direction(
            thruster_direction(spec), params[f"p_{name}_daz"], params[f"p_{name}_del"]))
        spec.pop("azimuth_deg", None)
        spec.pop("elevation_deg", None)
    if "p_frame_dx" in params:
        frame = dict(data.get("frame") or {})
        origin = np.asarray(frame.get("body_origin", np.zeros(3)), dtype=float)
        frame["body_origin"] = list(origin + np.array([params[f"p_frame_d{a}"] for a in "xyz"]))
        data["frame"] = frame
    return layout_from_dict(data).b_body


@dataclass
class TrueSystem:
    """The real body of one sample: ``B`` about its true centre of mass, mass properties,
    and the centre-of-mass offset from the reference point (body frame)."""

    b_body: np.ndarray
    mass: float
    inertia: np.ndarray
    com_offset: np.ndarray

    @classmethod
    def build(cls, case: HoldCase, layout_data: dict, params: dict) -> "TrueSystem":
        """The true body of ``params`` around the nominal ``case`` and layout."""
        mass_scale = 1.0 + params.get("p_mass_rel", 0.0)
        mass = case.mass * mass_scale
        axis_scale = np.sqrt(1.0 + np.array([params.get(f"p_inertia_rel_{a}", 0.0)
                                             for a in "xyz"]))
        # Congruence keeps the inertia symmetric positive definite: each body-axis moment
        # changes by (1 + eps_k), the products of inertia by the geometric means.
        inertia = mass_scale * (axis_scale[:, None] * case.inertia() * axis_scale[None, :])
        com = np.array([params.get(f"p_com_{a}", 0.0) for a in "xyz"])
        b = true_layout_b(layout_data, params)
        # Torques about the true centre of mass: tau - c x F (eq. 2.4 with p = c).
        about_com = b.copy()
        about_com[3:] = b[3:] - np.stack([_cross(com, column) for column in b[:3].T], axis=1)
        return cls(about_com, mass, inertia, com)

    def plant(self, case: HoldCase) -> RigidBody6DoF:
        """The rigid body at its true centre of mass, starting where the reference point has
        the nominal initial state (at rest at the origin, ``case.v0``, ``case.omega0_deg``)."""
        omega = np.radians(np.array(case.omega0_deg))
        velocity = np.array(case.v0) + _cross(omega, self.com_offset)
        return RigidBody6DoF(self.mass, self.inertia, position=self.com_offset.copy(),
                             velocity=velocity, omega=omega)


class Sensor:
    """Measures the reference point (the nominal centre of mass) of the true body."""

    def __init__(self, com_offset: np.ndarray, noise: SensorNoise | None, rng):
        self.com_offset = com_offset
        self.noise = noise
        self.rng = rng

    def measure(self, state: RigidBodyState) -> RigidBodyState:
        """The reference point's measured state from the true centre-of-mass state."""
        rotation = quat_to_matrix(state.quaternion)
        position = state.position - rotation @ self.com_offset
        velocity = state.velocity - rotation @ _cross(state.omega, self.com_offset)
        quaternion, omega = state.quaternion, state.omega
        if self.noise is not None:
            n, z = self.noise, self.rng.standard_normal(12)
            position = position + n.position_sigma * z[0:3]
            velocity = velocity + n.velocity_sigma * z[3:6]
            quaternion = quat_multiply(quaternion,
                                       quat_from_rotation_vector(n.attitude_sigma * z[6:9]))
            omega = omega + n.rate_sigma * z[9:12]
        return RigidBodyState(position, velocity, quaternion, omega)


@dataclass
class SensedController:
    """A controller fed with measured instead of true states."""

    controller: object
    sensor: Sensor

    def command(self, t: float, state: RigidBodyState) -> np.ndarray:
        return self.controller.command(t, self.sensor.measure(state))


class TrueThrusters:
    """What the valves really deliver, from the TMF's per-thruster impulses (the ``thrusters``
    model of :func:`tmf_sim.cosim.run_closed_loop`).

    Per communication step of length ``h`` (the campaign uses one PWM slot) and thruster:

    1. *misfire*: an opening is a step with commanded impulse after a step that ended with
       the valve closed (``thruster[i].on`` false), as the FMU counts ``valve_openings``; it
       misfires with probability ``p``, and then the thruster delivers nothing until a step
       ends with the valve commanded closed;
    2. *valve transition*: the valve opening ``x`` in [0, 1] follows the commanded level
       ``c = impulse / (u_max h)`` (constant over the step: exact for slot steps) at the rate
       ``1 / t_tr``; the step delivers ``u_max h mean(x)``. A pulse longer than ``t_tr``
       keeps its impulse and is delayed by ``t_tr / 2``; a shorter one never opens fully and
       delivers ``u_max T^2 / t_tr``. ``t_tr = 0`` is the ideal valve;
    3. *thrust*: the delivered impulse is scaled by ``1 + bias_i + jitter``, with the bias
       constant per thruster and the jitter drawn anew in every step.

    Without :class:`ThrusterErrors` the commanded impulses act unchanged through ``b_body``.
    """

    def __init__(self, b_body: np.ndarray, u_max: float, errors: ThrusterErrors | None = None,
                 bias=None, transition=None, jitter_rng=None, misfire_rng=None):
        self.b_body = b_body
        self.u_max = u_max
        self.errors = errors
        n = b_body.shape[1]
        self.bias = np.zeros(n) if bias is None else np.asarray(bias, dtype=float)
        self.transition = np.zeros(n) if transition is None else np.asarray(transition, float)
        self.jitter_rng, self.misfire_rng = jitter_rng, misfire_rng
        self.opening = np.zeros(n)  # valve opening x at the end of the last step
        self.was_on = np.zeros(n, dtype=bool)
        self.misfiring = np.zeros(n, dtype=bool)
        self.misfires = 0
        self.delivered = np.zeros(n)

    def wrench_impulse(self, increment: np.ndarray, outputs, h: float) -> np.ndarray:
        """Body wrench impulse [N s, N m s] the true thrusters deliver in one step."""
        delivered = increment if self.errors is None else self._deliver(increment, outputs, h)
        self.delivered += delivered
        return self.b_body @ delivered

    def _deliver(self, commanded: np.ndarray, outputs, h: float) -> np.ndarray:
        e = self.errors
        on = np.asarray(outputs.on, dtype=bool)
        opening = (commanded > 0.0) & ~self.was_on
        fails = opening & (self.misfire_rng.random(len(commanded)) < e.misfire_probability)
        self.misfires += int(fails.sum())
        self.misfiring |= fails
        commanded = np.where(self.misfiring, 0.0, commanded)
        self.misfiring &= on
        self.was_on = on
        through_valve = self._valve(commanded, h)
        factor = 1.0 + self.bias + e.jitter_sigma * self.jitter_rng.standard_normal(len(commanded))
        return through_valve * factor

    def _valve(self, commanded: np.ndarray, h: float) -> np.ndarray:
        t_tr = self.transition
        ideal = t_tr <= 0.0
        if ideal.all():
            return commanded
        level = np.clip(commanded / (self.u_max * h), 0.0, 1.0)
        x0 = self.opening
        gap = level - x0
        safe_t = np.where(ideal, 1.0, t_tr)
        reach = np.abs(gap) * safe_t  # time the valve needs to reach the commanded level
        ramping = (reach >= h) & ~ideal
        x1 = np.where(ramping, x0 + np.sign(gap) * h / safe_t, level)
        mean_ramp = 0.5 * (x0 + x1)
        mean_reach = (0.5 * (x0 + level) * reach + level * (h - reach)) / h
        mean = np.where(ramping, mean_ramp, mean_reach)
        self.opening = x1
        return np.where(ideal, commanded, self.u_max * h * mean)


# ---------------------------------------------------------------------------------------------
# One sample and its metrics (eq. 5.7)


def _rotations(quaternions: np.ndarray) -> np.ndarray:
    w, x, y, z = quaternions.T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], axis=1)


def rotation_vectors(quaternions: np.ndarray) -> np.ndarray:
    """Rotation vectors [rad] (axis times angle, short way) of unit quaternions; for small
    errors their components are the roll, pitch and yaw errors."""
    sign = np.where(quaternions[:, 0] < 0.0, -1.0, 1.0)
    vector = quaternions[:, 1:] * sign[:, None]
    norm = np.linalg.norm(vector, axis=1)
    angle = 2.0 * np.arctan2(norm, np.abs(quaternions[:, 0]))
    scale = np.divide(angle, norm, out=np.full_like(norm, 2.0), where=norm > 1e-300)
    return vector * scale[:, None]


@dataclass(frozen=True)
class Histories:
    """Time histories of one run derived from the true states."""

    t: np.ndarray
    position_error: np.ndarray  # reference point [m]
    attitude_error: np.ndarray  # rotation vector [rad]
    com_error: np.ndarray  # true centre of mass [m]
    velocity: np.ndarray  # reference point [m/s]
    rate: np.ndarray  # body rate [rad/s]
    angular_momentum: np.ndarray  # inertial, about the true centre of mass [N m s]
    fuel: np.ndarray  # commanded (the TMF's), cumulative [N s]

    @classmethod
    def of(cls, record: Record, system: TrueSystem) -> "Histories":
        s = record.states
        rotation = _rotations(s[:, 6:10])
        omega = s[:, 10:13]
        c = system.com_offset
        offset = rotation @ c
        lever = np.cross(omega, c)
        body_h = omega @ system.inertia.T
        return cls(
            t=record.t,
            position_error=s[:, 0:3] - offset,
            attitude_error=rotation_vectors(s[:, 6:10]),
            com_error=s[:, 0:3],
            velocity=s[:, 3:6] - np.einsum("nij,nj->ni", rotation, lever),
            rate=omega,
            angular_momentum=np.einsum("nij,nj->ni", rotation, body_h),
            fuel=record.fuel(),
        )


#: Every metric column of :func:`metrics`, in its order; the counts are integers.
METRIC_COLUMNS: tuple[str, ...] = (
    "fuel", "fuel_delivered", "valve_openings", "misfires",
    *(f"{label}_{ext}_{axis}_{unit}" for label, unit in (("pos_err", "mm"), ("att_err", "deg"),
                                                        ("com_err", "mm"))
      for axis in "xyz" for ext in ("min", "max")),
    "final_speed_mm_s", "final_rate_deg_s", "peak_h_Nms",
)
COUNT_COLUMNS = ("valve_openings", "misfires")


def metrics(record: Record, system: TrueSystem, thrusters: TrueThrusters, t_conv: float) -> dict:
    """Fuel, openings and the eq. 5.7 errors after ``t_conv`` (min and max per axis)."""
    hist = Histories.of(record, system)
    late = hist.t >= t_conv - 1e-9
    row = {
        "fuel": record.total_fuel(),
        "fuel_delivered": float(thrusters.delivered.sum()),
        "valve_openings": int(record.valve_openings[-1]),
        "misfires": thrusters.misfires,
    }
    for label, values, unit in (("pos_err", hist.position_error, 1e3),
                                ("att_err", hist.attitude_error, math.degrees(1.0)),
                                ("com_err", hist.com_error, 1e3)):
        suffix = "mm" if unit == 1e3 else "deg"
        for k, axis in enumerate("xyz"):
            row[f"{label}_min_{axis}_{suffix}"] = float(values[late, k].min() * unit)
            row[f"{label}_max_{axis}_{suffix}"] = float(values[late, k].max() * unit)
    row["final_speed_mm_s"] = float(np.linalg.norm(hist.velocity[-1]) * 1e3)
    row["final_rate_deg_s"] = float(math.degrees(np.linalg.norm(hist.rate[-1])))
    row["peak_h_Nms"] = float(np.linalg.norm(hist.angular_momentum[late], axis=1).max())
    return row


#: The columns of :func:`trace`, in its order (``traces.parquet`` adds scenario and sample).
TRACE_COLUMNS: tuple[str, ...] = (
    "t", "fuel", *(f"{label}_{axis}" for label in ("pos_err", "att_err", "com_err", "h")
                   for axis in "xyz"), "h_norm")


def trace(record: Record, system: TrueSystem, stride: int = 10) -> dict[str, np.ndarray]:
    """Down-sampled time histories (every ``stride``-th step and the last) for the figures."""
    hist = Histories.of(record, system)
    keep = np.unique(np.append(np.arange(0, len(hist.t), stride), len(hist.t) - 1))
    out = {"t": hist.t[keep], "fuel": hist.fuel[keep]}
    for label, values, unit in (("pos_err", hist.position_error, 1e3),
                                ("att_err", hist.attitude_error, math.degrees(1.0)),
                                ("com_err", hist.com_error, 1e3),
                                ("h", hist.angular_momentum, 1.0)):
        for k, axis in enumerate("xyz"):
            out[f"{label}_{axis}"] = values[keep, k] * unit
    out["h_norm"] = np.linalg.norm(hist.angular_momentum[keep], axis=1)
    return out


@dataclass(frozen=True)
class SampleResult:
    """One sample: the row of ``runs.parquet`` and, if asked for, its down-sampled trace."""

    row: dict
    trace: dict | None = None


def run_sample(actuator, case: HoldCase, scenario: Scenario, seed: int, sample: int,
               t_conv: float, with_trace: bool = False) -> SampleResult:
    """Samples the true system, runs the hold for ``case.duration`` and evaluates it."""
    if actuator.layout_data is None:
        raise LayoutError("the FMU ships no layout JSON in resources/ to perturb")
    streams = sample_streams(seed, scenario.number, sample)
    params = sample_parameters(scenario, actuator.layout.thruster_names, seed, sample, streams)
    system = TrueSystem.build(case, actuator.layout_data, params)
    names = actuator.layout.thruster_names
    thrusters = TrueThrusters(
        system.b_body, actuator.config.u_max, scenario.thruster,
        bias=[params.get(f"p_{n}_bias", 0.0) for n in names],
        transition=[params.get(f"p_{n}_t_tr", 0.0) for n in names],
        jitter_rng=streams["jitter"], misfire_rng=streams["misfire"])
    controller = SensedController(case.controller(),
                                  Sensor(system.com_offset, scenario.noise, streams["noise"]))
    # The run ends at t_end exactly: eq. 5.7 takes the errors over [t_conv, t_end] and the
    # final values are those at t_end (ceil(t_end f_ctrl) whole intervals would overshoot).
    record = run_closed_loop(actuator, system.plant(case), controller, case.duration,
                             thrusters=thrusters, stop_at_duration=True)
    row = {"scenario": scenario.number, "sample": sample, **params,
           **metrics(record, system, thrusters, t_conv)}
    return SampleResult(row, trace(record, system) if with_trace else None)
