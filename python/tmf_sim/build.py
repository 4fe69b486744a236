"""Locating or building the ``tmf`` FMU: ``cargo build`` then ``target/debug/tmf fmu``."""

from __future__ import annotations

import subprocess
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]
TMF_CLI = REPO_ROOT / "target" / "debug" / "tmf"


class BuildError(RuntimeError):
    """``cargo build`` or ``tmf fmu`` failed; the message carries their stderr."""


def run_command(command: list[str]) -> None:
    result = subprocess.run(command, cwd=REPO_ROOT, capture_output=True, text=True)
    if result.returncode != 0:
        raise BuildError(f"`{' '.join(command)}` failed:\n{result.stderr.strip()}")


def build_fmu(layout: str, output: str | Path, cargo_build: bool = True) -> Path:
    """Builds the FMU of ``layout`` (a built-in name or a layout file) at ``output``.

    Relative paths are the caller's (the current directory), not the repository's in which
    ``cargo`` and ``tmf fmu`` run; the returned path is absolute."""
    output = Path(output).absolute()
    output.parent.mkdir(parents=True, exist_ok=True)
    builtin = (REPO_ROOT / "layouts" / f"{layout}.json").is_file()  # a name wins, as in tmf
    if not builtin and Path(layout).exists():
        layout = str(Path(layout).absolute())
    if cargo_build:
        run_command(["cargo", "build", "--quiet"])
    run_command([str(TMF_CLI), "fmu", "--layout", str(layout), "--output", str(output)])
    return output


def ensure_fmu(path: str | Path, layout: str = "ref24") -> Path:
    """``path`` if the FMU exists, otherwise builds it there for ``layout``."""
    path = Path(path)
    if path.exists():
        return path
    return build_fmu(layout, path)
