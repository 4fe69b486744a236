"""The TMF as seen by the co-simulation master: settings, one step's outputs and the FMU adapter.

:class:`FmuActuator` drives the ``tmf`` FMI 2.0 co-simulation FMU through fmpy's ``FMU2Slave``,
and an FMI 3.0 one (``tmf fmu --fmi-version 3``) as :class:`Fmu3Actuator` through ``FMU3Slave``.
Every value reference is looked up by name in the FMU's ``modelDescription.xml``; per-thruster
variables follow the ``thruster[i].<field>`` pattern (i = 1..n) in FMI 2 and are arrays of
``n_thrusters`` elements in FMI 3. The body-frame mapping matrix
used to turn impulses into wrenches comes from the layout JSON the FMU ships in ``resources/``.

:class:`tmf_sim.reference.ReferenceTmf` implements the same small interface in pure Python, so
the harness can be unit-tested without a built FMU.
"""

from __future__ import annotations

import atexit
import contextlib
import re
import shutil
import tempfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .layout import WRENCH_AXES, Layout, layout_from_dict

THRUSTER_VARIABLE = re.compile(r"^thruster\[(\d+)\]\.(\w+)$")


@dataclass
class TmfConfig:
    """TMF parameters shared by the FMU and the reference. ``extra`` holds further FMU
    parameters by name (``k1``, ``k2``, ``qp_k``, ``milp_tol_force``, ``u_cut``, ``r_min``...)
    and may set the start values of the inputs ``com_x/y/z`` (the centre of mass the TMF's
    torques refer to; :class:`FmuActuator` then maps impulses about the same point)."""

    u_max: float = 10.0
    t_mib: float = 0.015
    f_ctrl: float = 10.0 / 3.0
    f_pwm: float = 1000.0 / 3.0
    allocator: str = "milp"
    modulator: str = "pwm"
    extra: dict = field(default_factory=dict)

    @property
    def n_disc(self) -> int:
        """PWM slots per control interval (eq. 2.52)."""
        return int(round(self.f_pwm / self.f_ctrl))

    @property
    def n_mib(self) -> int:
        """Slots of the shortest pulse: ``ceil(t_mib f_pwm)``, robust to rounding."""
        slots = self.t_mib * self.f_pwm
        return max(1, int(np.ceil(slots - 1e-9 * max(slots, 1.0))))

    def parameters(self) -> dict:
        """All parameters by FMU variable name."""
        return {
            "u_max": self.u_max,
            "t_mib": self.t_mib,
            "f_ctrl": self.f_ctrl,
            "f_pwm": self.f_pwm,
            "allocator": self.allocator,
            "modulator": self.modulator,
            **self.extra,
        }


@dataclass
class StepOutputs:
    """What the TMF reports at the end of one communication step."""

    impulse: np.ndarray  # cumulative impulse per thruster [N s]
    on: np.ndarray  # valve state per thruster at the end of the step
    applied: np.ndarray  # mean body wrench over the step [N, N m]
    planned: np.ndarray  # body wrench the current interval's plan delivers on average
    fuel: float  # cumulative fuel [N s]
    n_on: int
    valve_openings: int
    status: int
    solve_time_us: float


class FmuError(RuntimeError):
    """The FMU does not offer what the harness needs, or refused a call; the message names the
    variable, or carries the FMU's own error message (which names the setting)."""


STATUS_LABELS = ("OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING")
KEPT_MESSAGES = 20  # per instance: the messages an error report can quote


class _InstanceLog:
    """The last :data:`KEPT_MESSAGES` messages of one FMU instance, numbered from 1."""

    def __init__(self):
        self.total = 0
        self.items: list[tuple[int, int, str]] = []  # (number, status, text)

    def add(self, status: int, text: str) -> None:
        self.total += 1
        self.items.append((self.total, status, text))
        del self.items[:-KEPT_MESSAGES]

    def errors_after(self, number: int) -> list[str]:
        """Texts of the messages after message ``number`` with status Discard or worse."""
        return [text for n, status, text in self.items if n > number and status >= 2]


class _FmuLog:
    """The messages of every FMU instance this module created, by instance.

    fmpy's native FMI 2 logger proxy (it formats the "%s" arguments) forwards to one Python
    function per process, the last one registered; :func:`_fmi2_logger` is that function for
    the harness' instances and routes by ``componentEnvironment``. Every message is also
    printed as fmpy's default logger does, so nothing that was visible before is hidden."""

    def __init__(self):
        self.instances: dict[int, _InstanceLog] = {}
        self.next_key = 1 << 40  # far from the small keys other users of the proxy may pick

    def register(self) -> tuple[int, _InstanceLog]:
        key, self.next_key = self.next_key, self.next_key + 1
        self.instances[key] = _InstanceLog()
        return key, self.instances[key]

    def forget(self, key) -> None:
        self.instances.pop(key, None)

    def add(self, key, status: int, message: bytes) -> None:
        text = message.decode("utf-8", errors="replace")
        label = STATUS_LABELS[status] if 0 <= status < len(STATUS_LABELS) else str(status)
        print(f"[{label}] {text}")
        log = self.instances.get(key)
        if log is not None:
            log.add(status, text)


_LOG = _FmuLog()


def _fmi2_logger(env, instance_name, status, category, message):
    _LOG.add(env, status, message or b"")


def _fmi2_callbacks(key: int):
    """Fresh FMI 2 callbacks logging into ``_LOG`` under ``key`` (a fresh structure, so that
    fmpy's proxy makes :func:`_fmi2_logger` its Python logger again)."""
    from ctypes import byref

    from fmpy.fmi2 import (
        defaultCallbacks,
        fmi2CallbackFunctions,
        fmi2CallbackLoggerTYPE,
    )
    from fmpy.logging import addLoggerProxy

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(_fmi2_logger)
    callbacks.allocateMemory = defaultCallbacks.allocateMemory
    callbacks.freeMemory = defaultCallbacks.freeMemory
    callbacks.componentEnvironment = key
    addLoggerProxy(byref(callbacks))
    return callbacks


ITEM_IN_DESCRIPTION = re.compile(r"(?<![\w.])(\d+) = (\w+)")


def _enumeration_values(variable) -> dict[str, int]:
    """Item names and values of an Enumeration variable, or of an Integer one that lists its
    items in its description (``tmf fmu --enumerations integer``: "1 = pinv, 2 = ...")."""
    declared = getattr(variable, "declaredType", None)
    items = getattr(declared, "items", None) or []
    if items:
        return {item.name: int(item.value) for item in items}
    if getattr(variable, "type", None) in ("Integer", "Int32"):
        pairs = ITEM_IN_DESCRIPTION.findall(getattr(variable, "description", None) or "")
        return {name: int(value) for value, name in pairs}
    return {}


def _item_value(variable, name: str, value):
    """The number behind an item name given for parameter ``name`` (numbers pass unchanged)."""
    if not isinstance(value, str):
        return value
    items = _enumeration_values(variable)
    if value not in items:
        raise FmuError(f"parameter '{name}' = '{value}' is not one of "
                       f"{sorted(items) or 'its values'}")
    return items[value]


_EXTRACTED: dict = {}


def _extracted(fmu_path: Path):
    """Unzipped directory and model description of an FMU file, extracted once per process
    (and per modification time) and removed at exit."""
    from fmpy import extract, read_model_description

    key = (fmu_path.resolve(), fmu_path.stat().st_mtime_ns)
    if key not in _EXTRACTED:
        directory = tempfile.mkdtemp(prefix="tmf_sim_")
        atexit.register(shutil.rmtree, directory, True)
        try:
            unzip_dir = extract(str(fmu_path), unzipdir=directory)
        except (zipfile.BadZipFile, OSError) as error:
            raise FmuError(f"FMU '{fmu_path}' cannot be unpacked (not a zip archive?): "
                           f"{error}") from None
        try:
            model_description = read_model_description(unzip_dir)
        except Exception as error:  # noqa: BLE001 - fmpy raises plain Exception, lxml its own
            raise FmuError(f"FMU '{fmu_path}': its modelDescription.xml cannot be read: "
                           f"{error}") from None
        if not str(model_description.fmiVersion).startswith(("2.", "3.")):
            raise FmuError(
                f"FMU '{fmu_path}' is an FMI {model_description.fmiVersion} FMU; tmf_sim drives "
                "FMI 2.0 and 3.0 co-simulation FMUs (`tmf fmu [--fmi-version 3]`)")
        _EXTRACTED[key] = (unzip_dir, model_description)
    return _EXTRACTED[key]


class FmuActuator:
    """The ``tmf`` FMU behind the actuator interface (instantiate, parameters, doStep).

    ``FmuActuator(path, config)`` of an FMI 3.0 FMU (``tmf fmu --fmi-version 3``) gives an
    :class:`Fmu3Actuator`, which drives the same pipeline through fmpy's ``FMU3Slave``."""

    def __new__(cls, fmu_path: str | Path, config: TmfConfig, layout: Layout | None = None):
        path = Path(fmu_path)
        if cls is FmuActuator and path.is_file():
            _, model_description = _extracted(path)
            if str(model_description.fmiVersion).startswith("3."):
                cls = Fmu3Actuator
        return super().__new__(cls)

    def __init__(self, fmu_path: str | Path, config: TmfConfig, layout: Layout | None = None):
        self.fmu_path = Path(fmu_path)
        if not self.fmu_path.exists():
            raise FmuError(f"FMU '{self.fmu_path}' does not exist (build it with `tmf fmu`)")
        self.config = config
        self.layout_data: dict | None = None  # the layout JSON shipped in resources/, if used
        self.unzip_dir, self.model_description = _extracted(self.fmu_path)
        self.variables = {v.name: v for v in self.model_description.modelVariables}
        self.nominal_layout = layout or self._layout_from_resources()
        self.layout = self._layout_about_configured_center_of_mass()
        self.n = self._thruster_count()
        if self.n != self.layout.n:
            raise FmuError(f"FMU has {self.n} thrusters, layout '{self.layout.name}' has {self.layout.n}")
        self._resolve_value_references()
        self._fmu = None
        self._initialized = False  # between exitInitializationMode and terminate
        self._log_key, self.log = None, _InstanceLog()  # the FMU's last messages

    # -- model description ---------------------------------------------------------------------

    def _layout_from_resources(self) -> Layout:
        import json

        candidates = sorted(Path(self.unzip_dir, "resources").glob("**/*.json"))
        for path in candidates:
            data = json.loads(path.read_text())
            if isinstance(data, dict) and "thrusters" in data:
                self.layout_data = data
                return layout_from_dict(data)
        raise FmuError(f"FMU '{self.fmu_path}' ships no layout JSON in resources/; pass layout=")

    def _layout_about_configured_center_of_mass(self) -> Layout:
        """The layout with torques about the centre of mass the TMF uses: ``com_x/y/z`` given
        in ``config.extra`` replace the layout's ``center_of_mass`` (the FMU's start values),
        so that the plant's ``B`` refers its torques to the same point as the TMF's."""
        given = {axis: self.config.extra[f"com_{axis}"] for axis in "xyz"
                 if f"com_{axis}" in self.config.extra}
        for axis, value in given.items():
            try:
                finite = bool(np.isfinite(float(value)))
            except (TypeError, ValueError):
                finite = False
            if not finite:
                raise FmuError(f"parameter 'com_{axis}' = {value!r} must be a finite number [m]")
        if not given:
            return self.nominal_layout
        center = [float(given.get(axis, nominal))
                  for axis, nominal in zip("xyz", self.nominal_layout.center_of_mass)]
        return self.nominal_layout.about(center)

    def _thruster_count(self) -> int:
        indices = [int(m.group(1)) for m in map(THRUSTER_VARIABLE.match, self.variables) if m]
        if not indices:
            raise FmuError("FMU has no 'thruster[i].<field>' variables")
        return max(indices)

    def _variable(self, name: str):
        try:
            return self.variables[name]
        except KeyError:
            raise FmuError(f"FMU variable '{name}' is missing from modelDescription.xml") from None

    def _thruster_refs(self, field_name: str) -> list[int]:
        return [self._variable(f"thruster[{i}].{field_name}").valueReference for i in range(1, self.n + 1)]

    def _resolve_value_references(self) -> None:
        self._input_refs = [self._variable(axis).valueReference for axis in WRENCH_AXES]
        self._available_refs = self._thruster_refs("available")
        self._impulse_refs = self._thruster_refs("impulse")
        self._on_refs = self._thruster_refs("on")
        self._applied_refs = [self._variable(f"applied_{a}").valueReference for a in WRENCH_AXES]
        planned = [self.variables.get(f"planned_{a}") for a in WRENCH_AXES]
        self._planned_refs = [v.valueReference for v in planned] if all(planned) else None
        self._real_refs = self._impulse_refs + self._applied_refs + (self._planned_refs or [])
        self._scalar_refs = {}
        for name in ("fuel", "n_on", "valve_openings", "status", "solve_time_us"):
            variable = self.variables.get(name)
            if variable is not None:
                family = "Real" if variable.type == "Real" else "Integer"
                self._scalar_refs[name] = (family, variable.valueReference)
        self._scalar_real = [n for n, (f, _) in self._scalar_refs.items() if f == "Real"]
        self._scalar_int = [n for n, (f, _) in self._scalar_refs.items() if f == "Integer"]
        self._real_refs += [self._scalar_refs[n][1] for n in self._scalar_real]
        self._int_refs = [self._scalar_refs[n][1] for n in self._scalar_int]

    # -- simulation ------------------------------------------------------------------------------

    def start(self, t_start: float = 0.0) -> None:
        """Applies the parameters and initialises at ``t_start``. The first call instantiates
        the FMU; later calls terminate the run and ``fmi2Reset`` the same instance (fmpy's
        pattern for parameter variations), so many runs share one instance."""
        self.layout = self._layout_about_configured_center_of_mass()
        self._fresh_instance()
        with self._explained("start"):
            self._fmu.setupExperiment(startTime=t_start)
            for name, value in self.config.parameters().items():
                self._set_parameter(name, value)
            self._fmu.enterInitializationMode()
            self._fmu.setReal(self._input_refs, [0.0] * 6)
            self._fmu.exitInitializationMode()
        self._initialized = True

    @contextlib.contextmanager
    def _explained(self, what: str):
        """Turns fmpy's bare "fmi2X failed with status 3" into an :class:`FmuError` carrying
        the FMU's own error messages of the failed call (which name the setting)."""
        from fmpy.fmi1 import FMICallException

        seen = self.log.total
        try:
            yield
        except FMICallException as error:
            # A refused call leaves the instance in the Error state, where fmi2Terminate is
            # illegal: close() and the next start() go straight to freeInstance / reset.
            self._initialized = False
            new = self.log.errors_after(seen)
            reason = "; ".join(new) if new else "the FMU gave no message"
            raise FmuError(f"FMU '{self.fmu_path}' refused {what}: {error} ({reason})") from None

    def _fresh_instance(self) -> None:
        """Instantiates the FMU on the first run; later runs terminate the last one (if it was
        initialised) and reset the same instance."""
        if self._fmu is None:
            self._instantiate()
            return
        if self._initialized:
            self._initialized = False
            self._fmu.terminate()
        self._fmu.reset()

    def _set_parameter(self, name: str, value) -> None:
        variable = self._variable(name)
        vr = [variable.valueReference]
        if variable.type in ("Enumeration", "Integer"):
            self._fmu.setInteger(vr, [int(_item_value(variable, name, value))])
        elif variable.type == "Boolean":
            self._fmu.setBoolean(vr, [bool(value)])
        else:
            self._fmu.setReal(vr, [float(value)])

    def set_command(self, wrench: np.ndarray) -> None:
        """Sets the body-frame wrench command ``[Fx, Fy, Fz, Tx, Ty, Tz]``."""
        with self._explained("the wrench command"):
            self._fmu.setReal(self._input_refs, [float(w) for w in wrench])

    def set_available(self, available: np.ndarray) -> None:
        """Marks thrusters available (True) or failed (False)."""
        with self._explained("the availability mask"):
            self._fmu.setBoolean(self._available_refs, [bool(a) for a in available])

    def step(self, t: float, h: float) -> StepOutputs:
        """``fmi2DoStep(t, h)`` and the outputs at ``t + h`` (three get calls)."""
        fmu = self._fmu
        with self._explained(f"the step from t = {t:g} s by h = {h:g} s"):
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        reals = fmu.getReal(self._real_refs)
        scalars = dict(zip(self._scalar_real, reals[len(reals) - len(self._scalar_real):]))
        if self._int_refs:
            scalars.update(zip(self._scalar_int, fmu.getInteger(self._int_refs)))
        n = self.n
        planned = reals[n + 6 : n + 12] if self._planned_refs else [np.nan] * 6
        return StepOutputs(
            impulse=np.array(reals[:n]),
            on=np.array(fmu.getBoolean(self._on_refs), dtype=bool),
            applied=np.array(reals[n : n + 6]),
            planned=np.array(planned),
            fuel=float(scalars.get("fuel", np.nan)),
            n_on=int(scalars.get("n_on", -1)),
            valve_openings=int(scalars.get("valve_openings", -1)),
            status=int(scalars.get("status", -1)),
            solve_time_us=float(scalars.get("solve_time_us", np.nan)),
        )

    def _instantiate(self) -> None:
        from fmpy.fmi2 import FMU2Slave

        md = self.model_description
        if md.coSimulation is None:
            raise FmuError(f"FMU '{self.fmu_path}' offers no co-simulation interface")
        try:
            fmu = FMU2Slave(
                guid=md.guid,
                unzipDirectory=self.unzip_dir,
                modelIdentifier=md.coSimulation.modelIdentifier,
                instanceName="tmf_sim",
            )
        except Exception as error:  # noqa: BLE001 - fmpy raises plain Exception
            raise FmuError(f"FMU '{self.fmu_path}': its binary cannot be loaded: {error}") from None
        self._log_key, self.log = _LOG.register()
        self._callbacks = _fmi2_callbacks(self._log_key)  # kept alive with the instance
        fmu.instantiate(callbacks=self._callbacks)
        self._fmu = fmu

    def close_instance(self) -> None:
        """Terminates and frees the current instance, if any."""
        if self._fmu is not None:
            try:
                if self._initialized:
                    self._initialized = False
                    self._fmu.terminate()
            finally:
                self._fmu.freeInstance()
                self._fmu = None
                _LOG.forget(self._log_key)

    def close(self) -> None:
        """Frees the instance (the extracted FMU is shared and removed at exit)."""
        self.close_instance()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class Fmu3Actuator(FmuActuator):
    """The FMI 3.0 ``tmf`` FMU behind the same interface: per-thruster quantities are the
    arrays ``available``, ``on`` and ``impulse`` of ``n_thrusters`` elements, every scalar
    keeps its FMI 2 name (README, "FMI 3.0"); no early return, so each ``fmi3DoStep`` ends
    at the requested point as ``fmi2DoStep`` does."""

    _SETTERS = {"Float64": "setFloat64", "Boolean": "setBoolean", "Enumeration": "setInt64",
                "Int32": "setInt32", "Int64": "setInt64", "UInt64": "setUInt64"}

    def _thruster_count(self) -> int:
        return int(self._variable("n_thrusters").start)

    def _resolve_value_references(self) -> None:
        vr = lambda name: self._variable(name).valueReference  # noqa: E731
        self._input_refs = [vr(axis) for axis in WRENCH_AXES]
        self._available_ref, self._impulse_ref, self._on_ref = (
            vr("available"), vr("impulse"), vr("on"))
        self._applied_refs = [vr(f"applied_{a}") for a in WRENCH_AXES]
        self._planned_refs = [vr(f"planned_{a}") for a in WRENCH_AXES]
        self._real_refs = self._applied_refs + self._planned_refs + [vr("fuel"),
                                                                     vr("solve_time_us")]
        self._int_refs = [vr(name) for name in ("n_on", "valve_openings", "status")]

    def start(self, t_start: float = 0.0) -> None:
        """As :meth:`FmuActuator.start`: instantiate once, later ``fmi3Reset``."""
        self.layout = self._layout_about_configured_center_of_mass()
        self._fresh_instance()
        with self._explained("start"):
            self._fmu.enterInitializationMode(startTime=t_start)
            for name, value in self.config.parameters().items():
                self._set_parameter(name, value)
            self._fmu.setFloat64(self._input_refs, [0.0] * 6)
            self._fmu.exitInitializationMode()
        self._initialized = True

    def _set_parameter(self, name: str, value) -> None:
        variable = self._variable(name)
        value = _item_value(variable, name, value)
        setter = self._SETTERS.get(variable.type)
        if setter is None:
            raise FmuError(f"parameter '{name}' has the unsupported type {variable.type}")
        convert = {"Float64": float, "Boolean": bool}.get(variable.type, int)
        getattr(self._fmu, setter)([variable.valueReference], [convert(value)])

    def set_command(self, wrench: np.ndarray) -> None:
        with self._explained("the wrench command"):
            self._fmu.setFloat64(self._input_refs, [float(w) for w in wrench])

    def set_available(self, available: np.ndarray) -> None:
        with self._explained("the availability mask"):
            self._fmu.setBoolean([self._available_ref], [bool(a) for a in available])

    def step(self, t: float, h: float) -> StepOutputs:
        """``fmi3DoStep(t, h)`` and the outputs at ``t + h``."""
        fmu, n = self._fmu, self.n
        with self._explained(f"the step from t = {t:g} s by h = {h:g} s"):
            fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        reals = fmu.getFloat64(self._real_refs)
        n_on, openings, status = fmu.getInt32(self._int_refs)
        return StepOutputs(
            impulse=np.array(fmu.getFloat64([self._impulse_ref], n)),
            on=np.array(fmu.getBoolean([self._on_ref], n), dtype=bool),
            applied=np.array(reals[0:6]),
            planned=np.array(reals[6:12]),
            fuel=float(reals[12]),
            n_on=int(n_on),
            valve_openings=int(openings),
            status=int(status),
            solve_time_us=float(reals[13]),
        )

    def _instantiate(self) -> None:
        from fmpy.fmi3 import FMU3Slave

        md = self.model_description
        if md.coSimulation is None:
            raise FmuError(f"FMU '{self.fmu_path}' offers no co-simulation interface")
        try:
            fmu = FMU3Slave(guid=md.guid, unzipDirectory=self.unzip_dir,
                            modelIdentifier=md.coSimulation.modelIdentifier,
                            instanceName="tmf_sim")
        except Exception as error:  # noqa: BLE001 - fmpy raises plain Exception
            raise FmuError(f"FMU '{self.fmu_path}': its binary cannot be loaded: {error}") from None
        self._log_key, self.log = _LOG.register()
        key = self._log_key
        fmu.instantiate(logMessage=lambda env, status, category, message:
                        _LOG.add(key, status, message or b""))
        self._fmu = fmu
