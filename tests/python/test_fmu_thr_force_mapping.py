"""`thr_force_mapping` in the FMU through fmpy, with every modulator, and in `tmf allocate`.

The assignments must equal the real Basilisk thrForceMapping module's thrForce (the committed
reference vectors of `scripts/basilisk_reference.py`) clipped as tmf commands them, and the valves
must deliver them as each modulator promises (thesis section 2.4). The CLI's `raw` columns must be
the thrForce itself."""

from __future__ import annotations

import csv
import json
import math
import subprocess
from pathlib import Path

import fmpy
import numpy as np
import pytest

from fmu_support import F_CTRL, MODULATORS, N_DISC, N_MIB, T_MIB, TMF, Fmu, build_fmu, expected_pwm_slots

DATA = Path(__file__).resolve().parents[1] / "data" / "thr_force_mapping"

#: Reference cases: DV off-pulsing with an offset centre of mass (unit-test case 30), RCS with a
#: dropped thruster and the second loop (51), RCS with rotated control axes and saturation
#: scaling (104), DV off-pulsing saturated with the second loop (a random case).
CASE_IDS = [30, 51, 104, 574]


def reference_cases() -> dict[int, dict]:
    with open(DATA / "cases.csv") as f:
        rows = {int(r["id"]): r for r in csv.DictReader(f)}
    cases = {}
    for k in CASE_IDS:
        r = rows[k]
        n = len(r["available"])
        cases[k] = {
            "layout": r["layout"],
            "com": [float(r[f"com_{a}"]) for a in "xyz"],
            "parameters": {
                "allocator": "thr_force_mapping",
                "u_max": float(r["f_max"]),
                **{f"control_axes[{j},{c}]": float(r[f"c{j}{c}"]) for j in (1, 2, 3) for c in (1, 2, 3)},
                "thr_force_sign": int(r["thr_force_sign"]),
                "use_2nd_loop": r["use_2nd_loop"] == "1",
                "ang_err_thresh": float(r["ang_err_thresh"]),
                "epsilon": float(r["epsilon"]),
            },
            "torque": [float(r[f"torque_{a}"]) for a in "xyz"],
            "available": [c == "1" for c in r["available"]],
            "thr_force": np.array([float(r[f"thr_force_{i + 1}"]) for i in range(n)]),
        }
    return cases


CASES = reference_cases()


def commanded(case: dict) -> np.ndarray:
    """What tmf commands from thrForce: clip(F) on-pulsing, clip(u_max + F) off-pulsing."""
    u_max = case["parameters"]["u_max"]
    f = case["thr_force"]
    u = f if case["parameters"]["thr_force_sign"] > 0 else u_max + f
    return np.where(case["available"], np.clip(u, 0.0, u_max), 0.0)


def key(case: dict) -> tuple:
    return case["layout"], tuple(case["com"])


@pytest.fixture(scope="module")
def layout_files(tmp_path_factory) -> dict[tuple, Path]:
    """One layout file per (layout, centre of mass) of the cases."""
    files = {}
    for case in CASES.values():
        if key(case) not in files:
            layout = json.loads((DATA / f"{case['layout']}.json").read_text())
            layout["center_of_mass"] = case["com"]
            path = tmp_path_factory.mktemp(case["layout"]) / "layout.json"
            path.write_text(json.dumps(layout))
            files[key(case)] = path
    return files


@pytest.fixture(scope="module")
def fmu_dirs(tmf_built, layout_files):
    """One unzipped FMU per layout file."""
    dirs = {}
    for k, path in layout_files.items():
        fmu = build_fmu(str(path), path.parent / "tmf.fmu")
        fmpy.extract(str(fmu), str(path.parent / "unzipped"))
        dirs[k] = path.parent / "unzipped"
    return dirs


def start(fmu_dirs, case: dict, modulator: str) -> Fmu:
    fmu = Fmu(fmu_dirs[key(case)]).instantiate()
    fmu.slave.setupExperiment(startTime=0.0)
    fmu.slave.enterInitializationMode()
    for name, value in dict(case["parameters"], modulator=modulator).items():
        fmu.set(name, value)
    for i, on in enumerate(case["available"]):
        fmu.set(f"thruster[{i + 1}].available", on)
    fmu.slave.exitInitializationMode()
    # A force the method must ignore, and the reference torque.
    fmu.set_wrench([0.3, -0.2, 0.1, *case["torque"]])
    return fmu


def interval_impulses(fmu: Fmu, intervals: int) -> np.ndarray:
    """Impulse per thruster over each of the next control intervals [N s]."""
    before = np.array(fmu.thrusters("impulse"))
    impulses = []
    for _ in range(intervals):
        assert fmu.step(1.0 / F_CTRL) == 0
        after = np.array(fmu.thrusters("impulse"))
        impulses.append(after - before)
        before = after
    return np.array(impulses)


@pytest.mark.parametrize("modulator", MODULATORS)
@pytest.mark.parametrize("case_id", CASE_IDS)
def test_assignments_are_basilisk_thrforce_and_every_modulator_delivers_them(fmu_dirs, case_id, modulator):
    case = CASES[case_id]
    u_max = case["parameters"]["u_max"]
    expected = commanded(case)
    fmu = start(fmu_dirs, case, modulator)
    intervals = 30
    impulses = interval_impulses(fmu, intervals)
    assert fmu.get("status") == 0
    assert np.allclose(fmu.thrusters("assigned"), expected, rtol=0, atol=1e-9), (
        np.array(fmu.thrusters("assigned")) - expected
    )
    mean = impulses * F_CTRL  # mean thrust per interval
    if modulator == "ideal":
        assert np.allclose(mean, expected, rtol=0, atol=1e-9)
    elif modulator == "pwm":
        u_dead = F_CTRL * T_MIB * u_max
        slots = [expected_pwm_slots(u, u_max, N_DISC, N_MIB, u_dead) for u in expected]
        assert np.allclose(mean, np.array(slots) * u_max / N_DISC, rtol=0, atol=1e-9)
    elif modulator == "bang_bang":
        assert np.allclose(mean, np.where(expected > 0.0, u_max, 0.0), rtol=0, atol=1e-9)
    else:
        # pwpf and sigma_delta deliver the assignment on average: sigma-delta to one t_mib
        # block over the run (eq. 2.66), PWPF above r_min = 0.1 u_max to its quasi-static duty
        # cycle (section 2.4.3; about 5 % of u_max off over 30 intervals here).
        average = mean.mean(axis=0)
        tolerance = N_MIB * u_max / (N_DISC * intervals) + 1e-9 if modulator == "sigma_delta" else 0.1 * u_max
        firing = expected >= 0.1 * u_max if modulator == "pwpf" else np.ones_like(expected, bool)
        assert np.all(np.abs(average - expected)[firing] <= tolerance), (average, expected)
    off = ~np.array(case["available"])
    assert np.all(impulses[:, off] == 0.0)
    fmu.free()


def test_bad_thr_force_mapping_parameters_fail_initialization_naming_them(fmu_dirs):
    case = CASES[51]
    for name, value, named in [
        ("thr_force_sign", 2, "thr_force_sign"),
        ("control_axes[1,1]", 0.5, "control_axes"),
        ("control_axes[2,1]", 1.0, "control_axes"),  # not orthogonal to axis 1
        ("epsilon", -1e-3, "epsilon"),
        ("ang_err_thresh", -0.1, "ang_err_thresh"),
    ]:
        fmu = Fmu(fmu_dirs[key(case)]).instantiate()
        fmu.slave.setupExperiment(startTime=0.0)
        fmu.slave.enterInitializationMode()
        fmu.set("allocator", "thr_force_mapping")
        fmu.set(name, value)
        with pytest.raises(fmpy.fmi1.FMICallException):
            fmu.slave.exitInitializationMode()
        assert named in fmu.errors()[-1], fmu.errors()
        fmu.free()


def test_parameter_start_values_are_the_memo_defaults(fmu_dirs):
    case = CASES[51]
    fmu = Fmu(fmu_dirs[key(case)])
    start_of = {name: v.start for name, v in fmu.variables.items()}
    axes = [[float(start_of[f"control_axes[{j},{k}]"]) for k in (1, 2, 3)] for j in (1, 2, 3)]
    assert axes == np.eye(3).tolist()
    assert int(start_of["thr_force_sign"]) == 1
    assert start_of["use_2nd_loop"] in ("false", False)
    assert float(start_of["ang_err_thresh"]) == 0.0
    # eq. 25 example: sin^2(1 deg) (1.3 m)^2 = 0.000515
    assert float(start_of["epsilon"]) == pytest.approx(math.sin(math.radians(1.0)) ** 2 * 1.3**2, abs=5e-7)
    assert fmu.variables["ang_err_thresh"].unit == "rad"


def cli_options(case: dict) -> list[str]:
    p = case["parameters"]
    axes = ";".join(",".join(repr(p[f"control_axes[{j},{k}]"]) for k in (1, 2, 3)) for j in (1, 2, 3)
                    if any(p[f"control_axes[{j},{k}]"] != 0.0 for k in (1, 2, 3)))
    options = ["--method", "thr_force_mapping", "--u-max", repr(p["u_max"]), "--modulator", "ideal",
               "--control-axes", axes, "--thr-force-sign", str(p["thr_force_sign"]),
               "--ang-err-thresh", repr(p["ang_err_thresh"]), "--epsilon", repr(p["epsilon"])]
    return options + (["--use-2nd-loop"] if p["use_2nd_loop"] else [])


@pytest.mark.parametrize("case_id", [k for k in CASE_IDS if all(CASES[k]["available"])])
def test_cli_raw_columns_are_basilisk_thrforce(tmf_built, layout_files, tmp_path, case_id):
    case = CASES[case_id]
    wrenches = tmp_path / "w.csv"
    wrenches.write_text("Fx,Fy,Fz,Tx,Ty,Tz\n" + ",".join(map(repr, [0.3, -0.2, 0.1, *case["torque"]])) + "\n")
    out = tmp_path / "out.csv"
    subprocess.run([str(TMF), "allocate", "--layout", str(layout_files[key(case)]), *cli_options(case),
                    "--input", str(wrenches), "--output", str(out)], check=True, capture_output=True)
    with open(out) as f:
        row = next(csv.DictReader(f))
    n = len(case["available"])
    raw = np.array([float(row[f"raw{i + 1}"]) for i in range(n)])
    u = np.array([float(row[f"u{i + 1}"]) for i in range(n)])
    assert row["status"] == "ok"
    # shortest round-trip digits: the module's thrForce to the last bits
    assert np.allclose(raw, case["thr_force"], rtol=1e-15, atol=0)
    assert np.allclose(u, commanded(case), rtol=0, atol=1e-9)


def test_cli_rejects_bad_settings_naming_them(tmf_built, layout_files, tmp_path):
    case = CASES[30]
    wrenches = tmp_path / "w.csv"
    wrenches.write_text("Fx,Fy,Fz,Tx,Ty,Tz\n0,0,0,1,2,3\n")
    for options, named in [(["--thr-force-sign", "0"], "thr_force_sign"),
                           (["--control-axes", "1,0,0;1,0,0"], "control_axes"),
                           (["--control-axes", "0,0,0"], "control_axes"),
                           (["--control-axes", "1,0"], "--control-axes"),
                           (["--epsilon", "-1"], "epsilon"),
                           (["--ang-err-thresh", "-0.5"], "ang_err_thresh")]:
        result = subprocess.run([str(TMF), "allocate", "--layout", str(layout_files[key(case)]),
                                 "--method", "thr_force_mapping", *options, "--input", str(wrenches),
                                 "--output", str(tmp_path / "out.csv")], capture_output=True, text=True)
        assert result.returncode != 0 and named in result.stderr, (options, result.stderr)


#: Cases of random_layouts.json (scripts/basilisk_reference.py): off-pulsing antagonistic pairs
#: with 9 of 36 thrusters out (4), pairs with outages and a centre of mass set through the
#: com_x/y/z inputs (1), 31 thrusters in a rotated frame (2), parallel DV-like thrusters (15),
#: thrusters on one line with outages and a 1e8 F_max request (5), a saturated second loop (26),
#: a six-axis layout (6), six off-pulsing pairs (13).
RANDOM_LAYOUT_IDS = [4, 1, 2, 15, 5, 26, 6, 13]


@pytest.fixture(scope="module")
def random_layout_fmus(tmf_built, tmp_path_factory):
    cases = json.loads((DATA / "random_layouts.json").read_text())
    fmus = {}
    for k in RANDOM_LAYOUT_IDS:
        directory = tmp_path_factory.mktemp(f"random_layout_{k}")
        (directory / "layout.json").write_text(json.dumps(cases[k]["layout"]))
        fmpy.extract(str(build_fmu(str(directory / "layout.json"), directory / "tmf.fmu")),
                     str(directory / "unzipped"))
        fmus[k] = (cases[k], directory / "unzipped")
    return fmus


@pytest.mark.parametrize("case_id", RANDOM_LAYOUT_IDS)
def test_random_layout_assignments_are_basilisk_thrforce(random_layout_fmus, case_id):
    case, unzipped = random_layout_fmus[case_id]
    fmu = Fmu(unzipped).instantiate()
    fmu.slave.setupExperiment(startTime=0.0)
    fmu.slave.enterInitializationMode()
    parameters = {"allocator": "thr_force_mapping", "modulator": "ideal", "u_max": case["f_max"],
                  "thr_force_sign": case["thr_force_sign"], "use_2nd_loop": case["use_2nd_loop"],
                  "ang_err_thresh": case["ang_err_thresh"], "epsilon": case["epsilon"]}
    parameters.update({f"control_axes[{j + 1},{k + 1}]": case["control_axes"][j][k]
                       for j in range(3) for k in range(3)})
    if case["com_at_run_time"]:
        parameters.update({f"com_{a}": v for a, v in zip("xyz", case["com"])})
    for name, value in parameters.items():
        fmu.set(name, value)
    for i, on in enumerate(case["available"]):
        fmu.set(f"thruster[{i + 1}].available", on)
    fmu.slave.exitInitializationMode()
    fmu.set_wrench([0.3, -0.2, 0.1, *case["torque"]])
    assert fmu.step(1.0 / F_CTRL) == 0
    assert fmu.get("status") == 0
    u_max, f = case["f_max"], np.array(case["thr_force"])
    expected = np.where(case["available"],
                        np.clip(f if case["thr_force_sign"] > 0 else u_max + f, 0.0, u_max), 0.0)
    assigned = np.array(fmu.thrusters("assigned"))
    assert np.allclose(assigned, expected, rtol=0, atol=1e-9 * u_max), assigned - expected
    fmu.free()
