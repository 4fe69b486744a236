"""The FMU and the CLI are two front ends of one allocator: for the same wrenches and settings,
the FMU's `thruster[i].assigned` and `status` over consecutive control intervals equal the
`u1..un` and `status` columns of `tmf allocate` (one control interval per CSV row), for all
eleven allocation methods and two sets of settings."""

from __future__ import annotations

import csv
import random
import subprocess

import numpy as np
import pytest

from fmu_support import ALLOCATORS, AXES, TMF, Fmu

STATUS_CODES = {
    "ok": 0, "dead_zone_corrected": 1, "outside_envelope": 2, "invalid_input": 3,
    "solver_fallback": 4,
}
#: (u_max, t_mib, f_ctrl, f_pwm): the defaults, and 8 N thrusters with 20 ms at 5 Hz / 500 Hz.
SETTINGS = {
    "defaults": (10.0, 0.015, 10.0 / 3.0, 1000.0 / 3.0),
    "fast": (8.0, 0.02, 5.0, 500.0),
}


def wrenches() -> list[list[float]]:
    rng = random.Random(42)
    rows = [[rng.uniform(-8, 8) for _ in range(3)] + [rng.uniform(-4, 4) for _ in range(3)]
            for _ in range(5)]
    rows.append([0.0] * 6)
    rows.append([90.0, 0.0, 0.0, 0.0, 0.0, 30.0])  # outside the envelope of ref24
    rows.append([0.3, -0.2, 0.1, 0.05, 0.0, 0.0])  # small: dead zone handling
    return rows


def cli_allocation(method, settings, rows, tmp_path):
    u_max, t_mib, f_ctrl, f_pwm = settings
    wrench_file, out_file = tmp_path / "w.csv", tmp_path / "out.csv"
    with wrench_file.open("w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(AXES)
        writer.writerows([[repr(x) for x in row] for row in rows])
    subprocess.run(
        [str(TMF), "allocate", "--layout", "ref24", "--method", method, "--f-ctrl", repr(f_ctrl),
         "--f-pwm", repr(f_pwm), "--u-max", repr(u_max), "--t-mib", repr(t_mib),
         "--modulator", "pwm", "--input", str(wrench_file), "--output", str(out_file)],
        check=True, capture_output=True, text=True,
    )
    with out_file.open() as f:
        records = list(csv.DictReader(f))
    status = [STATUS_CODES[r["status"]] for r in records]
    assigned = np.array([[float(r[f"u{i}"]) for i in range(1, 25)] for r in records])
    return status, assigned


def fmu_allocation(fmu_dir, method, settings, rows):
    u_max, t_mib, f_ctrl, f_pwm = settings
    fmu = Fmu(fmu_dir).instantiate().initialize(
        allocator=method, modulator="pwm", u_max=u_max, t_mib=t_mib, f_ctrl=f_ctrl, f_pwm=f_pwm,
    )
    status, assigned = [], []
    for k, row in enumerate(rows):
        fmu.set_wrench(row)
        fmu.step_to((k + 1) / f_ctrl)  # one step over the whole control interval
        status.append(fmu.get("status"))
        assigned.append(fmu.thrusters("assigned"))
    fmu.free()
    return status, np.array(assigned)


@pytest.mark.parametrize("settings_name", list(SETTINGS))
@pytest.mark.parametrize("method", ALLOCATORS)
def test_fmu_assignments_equal_the_cli(tmf_built, fmu_dir, tmp_path, method, settings_name):
    settings, rows = SETTINGS[settings_name], wrenches()
    cli_status, cli_assigned = cli_allocation(method, settings, rows, tmp_path)
    fmu_status, fmu_assigned = fmu_allocation(fmu_dir, method, settings, rows)
    assert fmu_status == cli_status
    # the CLI prints 9 decimals
    assert np.allclose(fmu_assigned, cli_assigned, rtol=0, atol=2e-9), (
        np.abs(fmu_assigned - cli_assigned).max()
    )
    assert fmu_assigned.any(), "the wrenches must fire thrusters"
