"""Fixtures of the closed-loop tests (``test_closed_loop_*.py``): the ``line2`` and ``ref24``
FMUs, built once per session with ``cargo build`` and ``target/debug/tmf fmu`` (the FMU
engineer's ``conftest.py`` keeps its own fixtures; these live here to stay independent).

Import the fixtures into a test module with ``from closed_loop_fixtures import ...``.
"""

from __future__ import annotations

import functools
import sys
import tempfile
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO_ROOT / "python"))

from tmf_sim import scenarios  # noqa: E402
from tmf_sim.build import BuildError, build_fmu, run_command  # noqa: E402


@functools.lru_cache(maxsize=None)
def _cargo_build_once() -> None:
    run_command(["cargo", "build", "--quiet"])


@functools.lru_cache(maxsize=None)
def _built_fmu(layout: str) -> Path:
    _cargo_build_once()
    directory = Path(tempfile.mkdtemp(prefix="tmf_closed_loop_"))
    return build_fmu(layout, directory / f"tmf_{layout}.fmu", cargo_build=False)


def _fmu_or_fail(layout: str) -> Path:
    try:
        return _built_fmu(layout)
    except BuildError as error:
        pytest.fail(f"cannot build the {layout} FMU: {error}")


@pytest.fixture(scope="session")
def line2_fmu() -> Path:
    """FMU of the 1-D antagonistic pair ``line2`` (chapter 4)."""
    return _fmu_or_fail("line2")


@pytest.fixture(scope="session")
def ref24_fmu() -> Path:
    """FMU of the 24-thruster reference configuration (section 2.5.2)."""
    return _fmu_or_fail("ref24")


@pytest.fixture(scope="session")
def line2_factory(line2_fmu):
    """Actuator factory over the ``line2`` FMU."""
    return scenarios.fmu_factory(line2_fmu)


@pytest.fixture(scope="session")
def ref24_factory(ref24_fmu):
    """Actuator factory over the ``ref24`` FMU."""
    return scenarios.fmu_factory(ref24_fmu)
