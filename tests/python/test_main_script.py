"""The main job (`scripts/main.sh`) builds and runs the release profile (issue 9 item 10): a
debug FMU reported allocation times several times too large. Checked on the script itself,
since running it takes minutes: the build command, the CLI and the FMU binary it packages."""

from __future__ import annotations

import shlex

from fmu_support import ROOT


def commands() -> list[list[str]]:
    lines = (ROOT / "scripts" / "main.sh").read_text().splitlines()
    return [shlex.split(line) for line in lines if line.strip() and not line.lstrip().startswith("#")]


def test_main_job_builds_and_packages_the_release_profile():
    cmds = commands()
    builds = [c for c in cmds if c[:2] == ["cargo", "build"]]
    assert builds and all("--release" in c for c in builds), builds
    fmus = [c for c in cmds if c and c[0].endswith("/tmf") and "fmu" in c]
    assert len(fmus) == 2, cmds  # FMI 2.0 and FMI 3.0
    assert ["--fmi-version", "3"] == fmus[1][fmus[1].index("--fmi-version"):][:2], fmus
    for fmu in fmus:
        assert fmu[0] == "target/release/tmf", fmu
        assert fmu[fmu.index("--library") + 1] == "target/release/libtmf.so", fmu
    assert not any("target/debug" in part for c in cmds for part in c), cmds
