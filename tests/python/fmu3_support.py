"""Driving the FMI 3.0 FMU through fmpy's low-level API (`fmpy.fmi3.FMU3Slave`), as an importer
does, with a logMessage callback that keeps the FMU's messages, and values by name (arrays as
lists)."""

from __future__ import annotations

import ctypes
import itertools
from dataclasses import dataclass, field
from pathlib import Path

import fmpy
from fmpy.fmi3 import FMU3Slave, fmi3LogMessageCallback

from fmu_support import ALLOCATORS, AXES, MODULATORS, LogRecord

_LOGS: dict[int, list[LogRecord]] = {}
_KEYS = itertools.count(1)


def _log_message(env, status, category, message):
    records = _LOGS.get(env or 0)
    if records is not None:
        records.append(LogRecord("", status, category.decode(), message.decode()))


_LOGGER = fmi3LogMessageCallback(_log_message)


@dataclass
class Fmu3:
    """One FMI 3 instance; `early_return` is fmi3InstantiateCoSimulation's earlyReturnAllowed."""

    unzip_dir: Path
    early_return: bool = False
    instance_name: str = "tmf3"
    messages: list[LogRecord] = field(default_factory=list)

    def __post_init__(self):
        self.md = fmpy.read_model_description(str(self.unzip_dir))
        self.variables = {v.name: v for v in self.md.modelVariables}
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.n = int(self.variables["n_thrusters"].start)
        self.slave = FMU3Slave(
            guid=self.md.guid,
            unzipDirectory=str(self.unzip_dir),
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=self.instance_name,
        )
        self.key = next(_KEYS)
        _LOGS[self.key] = self.messages
        self.time = 0.0

    def instantiate(self, event_mode: bool = False):
        self.slave.logMessage = _LOGGER
        self.slave.intermediateUpdate = fmpy.fmi3.fmi3IntermediateUpdateCallback()
        resources = str(self.unzip_dir / "resources") + "/"
        self.slave.component = self.slave.fmi3InstantiateCoSimulation(
            self.instance_name.encode(), self.md.guid.encode(), resources.encode(),
            False, False, event_mode, self.early_return, None, 0,
            ctypes.c_void_p(self.key), _LOGGER, self.slave.intermediateUpdate,
        )
        assert self.slave.component, self.messages
        return self

    def initialize(self, start_time: float = 0.0, **parameters):
        self.slave.enterInitializationMode(startTime=start_time)
        for name, value in parameters.items():
            self.set(name, value)
        self.slave.exitInitializationMode()
        self.time = start_time
        return self

    def free(self):
        if not getattr(self, "freed", False):
            self.freed = True
            self.slave.freeInstance()

    def set(self, name: str, value):
        v = self.variables[name]
        vr = [v.valueReference]
        if v.type == "Float64":
            self.slave.setFloat64(vr, [float(x) for x in _list(value)])
        elif v.type == "Boolean":
            self.slave.setBoolean(vr, [bool(x) for x in _list(value)])
        elif v.type == "Enumeration":
            items = ALLOCATORS if v.declaredType.name == "Allocator" else MODULATORS
            item = items.index(value) + 1 if isinstance(value, str) else int(value)
            self.slave.setInt64(vr, [item])
        elif v.type == "UInt64":
            self.slave.setUInt64(vr, [int(value)])
        else:
            self.slave.setInt32(vr, [int(value)])

    def set_wrench(self, wrench):
        self.slave.setFloat64([self.vr[a] for a in AXES], [float(x) for x in wrench])

    def get(self, name: str):
        v = self.variables[name]
        vr, n = [v.valueReference], (self.n if v.dimensions else 1)
        values = {
            "Float64": self.slave.getFloat64, "Boolean": self.slave.getBoolean,
            "Int32": self.slave.getInt32, "Enumeration": self.slave.getInt64,
            "UInt64": self.slave.getUInt64,
        }[v.type](vr, n)
        return list(values) if v.dimensions else values[0]

    def do_step(self, current: float, h: float):
        """fmi3DoStep; returns (status, earlyReturn, lastSuccessfulTime)."""
        event, terminate, early, last = (fmpy.fmi3.fmi3Boolean(), fmpy.fmi3.fmi3Boolean(),
                                         fmpy.fmi3.fmi3Boolean(), fmpy.fmi3.fmi3Float64())
        status = self.slave.fmi3DoStep(self.slave.component, current, h, True,
                                       ctypes.byref(event), ctypes.byref(terminate),
                                       ctypes.byref(early), ctypes.byref(last))
        assert not event.value and not terminate.value
        return status, early.value, last.value

    def step_to(self, t: float):
        """Steps from `time` towards t; with early return `time` becomes lastSuccessfulTime."""
        status, early, last = self.do_step(self.time, t - self.time)
        self.time = last if early else t
        return status, early

    def errors(self) -> list[str]:
        return [m.message for m in self.messages if m.status >= 3]


def _list(value):
    return value if isinstance(value, (list, tuple)) else [value]
