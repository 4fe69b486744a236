"""Helpers for the FMU tests: building the FMU with the `tmf` CLI and driving it through fmpy's
low-level FMI 2.0 API (`fmpy.fmi2.FMU2Slave`), exactly as an importer does, with a logger that
collects the FMU's messages (fmpy's native proxy formats the "%s" varargs)."""

from __future__ import annotations

import ctypes
import itertools
import math
import subprocess
from dataclasses import dataclass, field
from pathlib import Path

import fmpy
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
    fmi2OK,
)
from fmpy.logging import addLoggerProxy

ROOT = Path(__file__).resolve().parents[2]
TMF = ROOT / "target" / "debug" / "tmf"
LIBRARY = ROOT / "target" / "debug" / "libtmf.so"

#: Defaults of the interface: u_max 10 N, t_mib 15 ms, f_ctrl 10/3 Hz, f_pwm 1000/3 Hz.
U_MAX = 10.0
T_MIB = 0.015
F_CTRL = 10.0 / 3.0
F_PWM = 1000.0 / 3.0
N_DISC = 100  # f_pwm / f_ctrl, eq. 2.52
N_MIB = 5  # ceil(t_mib f_pwm)

#: Enumeration values (1-based, in interface order).
ALLOCATORS = [
    "pinv", "pinv_shift", "pinv_double", "ipi", "lp", "lp_round", "lp_counter",
    "milp", "milp_band", "milp_tol", "qp", "thr_force_mapping",
]
MODULATORS = ["ideal", "bang_bang", "pwm", "pwpf", "sigma_delta"]
AXES = ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz"]


def cargo_build() -> None:
    """Builds the `tmf` CLI and the cdylib (debug)."""
    subprocess.run(["cargo", "build", "--quiet"], cwd=ROOT, check=True)
    assert TMF.exists() and LIBRARY.exists()


def build_fmu(layout: str, output: Path, *options: str) -> Path:
    """`tmf fmu --layout LAYOUT --output OUTPUT [OPTIONS]`, as a user runs it (options such as
    `--fmi-version 3` or `--enumerations integer`)."""
    subprocess.run(
        [str(TMF), "fmu", "--layout", layout, "--output", str(output), *options],
        cwd=ROOT, check=True, capture_output=True, text=True,
    )
    return output


@dataclass
class LogRecord:
    instance: str
    status: int
    category: str
    message: str


# fmpy's native logger proxy keeps ONE Python logger for the whole process, so every instance
# logs through this dispatcher, which routes by the componentEnvironment pointer.
_LOGS: dict[int, list[LogRecord]] = {}
_KEYS = itertools.count(1)


def _dispatch(env, name, status, category, message):
    records = _LOGS.get(env or 0)
    if records is not None:
        records.append(LogRecord(name.decode(), status, category.decode(), message.decode()))


_LOGGER = fmi2CallbackLoggerTYPE(_dispatch)


@dataclass
class Fmu:
    """One FMU instance driven through fmpy's FMU2Slave, with value references by name."""

    unzip_dir: Path
    instance_name: str = "tmf"
    logging_on: bool = False
    messages: list[LogRecord] = field(default_factory=list)

    def __post_init__(self):
        self.md = fmpy.read_model_description(str(self.unzip_dir))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.n = sum(1 for name in self.vr if name.endswith(".available"))
        self.slave = FMU2Slave(
            guid=self.md.guid,
            unzipDirectory=str(self.unzip_dir),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=self.instance_name,
        )
        key = next(_KEYS)
        _LOGS[key] = self.messages
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = _LOGGER
        self.callbacks.componentEnvironment = key
        addLoggerProxy(ctypes.byref(self.callbacks))
        self.time = 0.0

    # -- life cycle ---------------------------------------------------------------------------

    def instantiate(self):
        self.slave.instantiate(callbacks=self.callbacks, loggingOn=self.logging_on)
        return self

    def initialize(self, start_time: float = 0.0, **parameters):
        """setupExperiment, parameters (names -> values), enter/exit initialization mode."""
        self.slave.setupExperiment(startTime=start_time)
        self.slave.enterInitializationMode()
        for name, value in parameters.items():
            self.set(name, value)
        self.slave.exitInitializationMode()
        self.time = start_time
        return self

    def free(self):
        """fmi2FreeInstance once (a second call would pass a dangling pointer)."""
        if not getattr(self, "freed", False):
            self.freed = True
            self.slave.freeInstance()

    # -- values -------------------------------------------------------------------------------

    def set(self, name: str, value):
        v = self.variables[name]
        if v.type == "Real":
            self.slave.setReal([v.valueReference], [float(value)])
        elif v.type == "Boolean":
            self.slave.setBoolean([v.valueReference], [bool(value)])
        elif v.type == "Enumeration" and isinstance(value, str):
            items = ALLOCATORS if v.declaredType.name == "Allocator" else MODULATORS
            self.slave.setInteger([v.valueReference], [items.index(value) + 1])
        else:
            self.slave.setInteger([v.valueReference], [int(value)])

    def set_wrench(self, wrench):
        self.slave.setReal([self.vr[a] for a in AXES], [float(x) for x in wrench])

    def get(self, name: str):
        v = self.variables[name]
        if v.type == "Real":
            return self.slave.getReal([v.valueReference])[0]
        if v.type == "Boolean":
            return self.slave.getBoolean([v.valueReference])[0]
        return self.slave.getInteger([v.valueReference])[0]

    def thrusters(self, suffix: str) -> list:
        names = [f"thruster[{i + 1}].{suffix}" for i in range(self.n)]
        vrs = [self.vr[name] for name in names]
        if suffix in ("on", "available"):
            return self.slave.getBoolean(vrs)
        return self.slave.getReal(vrs)

    # -- stepping -----------------------------------------------------------------------------

    def do_step(self, current: float, h: float) -> int:
        """Raw fmi2DoStep; returns the status (warnings do not raise, errors do)."""
        status = self.slave.fmi2DoStep(self.slave.component, current, h, 1)
        if status > 1:
            raise fmpy.fmi1.FMICallException(function="fmi2DoStep", status=status)
        return status

    def step(self, h: float) -> int:
        """Steps by h from `time` and sums the time like many importers (`t += h`)."""
        status = self.do_step(self.time, h)
        self.time += h
        return status

    def step_to(self, t: float) -> int:
        """Steps from `time` to exactly t."""
        status = self.do_step(self.time, t - self.time)
        self.time = t
        return status

    def outputs(self) -> dict:
        """Every output except the non-deterministic solve_time_us."""
        values = {}
        for name, v in self.variables.items():
            if v.causality == "output" and name != "solve_time_us":
                values[name] = self.get(name)
        return values

    def errors(self) -> list[str]:
        return [m.message for m in self.messages if m.status >= 3]

    def warnings(self) -> list[str]:
        return [m.message for m in self.messages if m.status == 1]


def pulses(on_history: list[bool]) -> list[tuple[int, int]]:
    """(first slot, length) of every run of True in a per-slot history."""
    runs, start = [], None
    for k, on in enumerate(list(on_history) + [False]):
        if on and start is None:
            start = k
        elif not on and start is not None:
            runs.append((start, k - start))
            start = None
    return runs


def expected_pwm_slots(u: float, u_max: float = U_MAX, n_disc: int = N_DISC, n_mib: int = N_MIB,
                       u_dead: float = F_CTRL * T_MIB * U_MAX) -> int:
    """Eq. 2.54 with the dead zone of eq. 2.50 and the t_mib lengthening, computed here
    independently of the Rust modulator."""
    if not u > 0.0 or u < u_dead * (1 - 1e-12):
        return 0
    floored = math.floor(n_disc * u / u_max * (1 + 1e-12))
    if floored == 0:  # eq. 2.54 rounds down to no pulse (t_mib shorter than a slot)
        return 0
    return min(n_disc, max(n_mib, floored))


OK = fmi2OK
