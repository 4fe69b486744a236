"""Session fixtures of the FMU tests: one `cargo build` (CLI + cdylib), then FMUs built with
`target/debug/tmf fmu` as a user does, and unzipped once for fmpy's low-level API."""

from __future__ import annotations

import sys
from pathlib import Path

import fmpy
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))

from fmu_support import Fmu, build_fmu, cargo_build  # noqa: E402


@pytest.fixture(scope="session")
def tmf_built():
    """`cargo build` once per session (the CLI and target/debug/libtmf.so)."""
    cargo_build()


@pytest.fixture(scope="session")
def fmu_path(tmf_built, tmp_path_factory):
    """Path of the ref24 FMU built by `tmf fmu --layout ref24`."""
    return build_fmu("ref24", tmp_path_factory.mktemp("fmu") / "tmf.fmu")


@pytest.fixture(scope="session")
def fmu_dir(fmu_path, tmp_path_factory):
    """The ref24 FMU unzipped (fmpy.extract)."""
    target = tmp_path_factory.mktemp("unzipped")
    fmpy.extract(str(fmu_path), str(target))
    return target


@pytest.fixture
def new_fmu(fmu_dir):
    """Factory of instantiated ref24 FMU instances, freed after the test."""
    created = []

    def make(**kwargs) -> Fmu:
        fmu = Fmu(fmu_dir, **kwargs).instantiate()
        created.append(fmu)
        return fmu

    yield make
    for fmu in created:
        try:
            fmu.free()
        except Exception:
            pass
