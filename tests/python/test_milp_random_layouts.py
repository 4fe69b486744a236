"""The MILP allocators (thesis section 2.3.3: `milp` = MILP1, eqs. 2.14-2.32; `milp_band` =
MILP2, eq. 2.33; `milp_tol` = MILP3, eq. 2.19) against HiGHS on layouts and settings outside the
ref24 tests (test_milp_optimality.py).

Each case of `milp_fuzz.py` is a layout file -- a built-in one (cube8, cube8b, pyth12, cube16,
cube16b, cube24, cube24b, line2) or a random one with 4 to 16 thrusters (generic, coplanar,
parallel, exact antagonist pairs, duplicated thrusters, rotated/offset geometry frame and centre
of mass), m < 6 controlled axes where the layout cannot control all six -- with random settings
(u_max, u_dead / u_max = f_ctrl t_mib up to 0.99, n_disc = f_pwm / f_ctrl from 1, k1 and k2
including 0, MILP3 tolerances) and wrenches from 1e-3 to beyond the envelope edge, with exactly
zero components and exactly producible by thrusts at u_dead (and u_max). `tmf allocate
--modulator ideal` runs all of a case's wrenches in one call (rows in sequence, so the carried
state of one solve meets the next wrench); every wrench is checked against the optimum of the
thesis formulation solved by HiGHS (milp_reference.py): status, f^T x of the raw thrusts within
1e-6 relative, wrench rows (eq. 2.20 / 2.19), semi-continuous thrusts, and outside_envelope when
HiGHS proves the MILP infeasible.

The normal run has a small seeded sample; the slow marker runs a larger one. The sampling found
two tmf bugs, fixed in 977306f (stale combination cut rows after a dead-zone stage; MILP2 with
n_disc = 1 and k2 = 0 losing both coinciding pieces); their reproductions in
tests/data/milp_fuzz_repro/ (README.md there has the diagnosis) are regression cases now.
"""

from __future__ import annotations

import json
import math
import subprocess
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest

from milp_fuzz import (
    BUILTINS,
    ROOT,
    Case,
    CliSettings,
    body_matrix,
    builtin_layout,
    case_family_method,
    case_name,
    check_wrench,
    controlled_axes,
    generate_case,
    highs_optimum,
    padded_matrix,
    padded_target,
    random_layout,
    random_wrenches,
    run_case,
    run_tmf,
)

#: Normal suite: cases 0..NORMAL_CASES-1 of campaign NORMAL_SEED, NORMAL_WRENCHES wrenches
#: each, without the 24-thruster layouts (HiGHS needs up to minutes on some of their MILPs).
NORMAL_SEED, NORMAL_CASES, NORMAL_WRENCHES = 2021, 80, 10
NORMAL_SKIPPED_FAMILIES = {"cube24", "cube24b"}
#: Slow marker: a larger campaign, every family. Long: HiGHS spends up to its time limit
#: (milp_fuzz.HIGHS_TIME_LIMIT) on some cube24b wrenches, several minutes per such case.
SLOW_SEED, SLOW_CASES, SLOW_WRENCHES = 4242, 160, 16

REPRO = ROOT / "tests" / "data" / "milp_fuzz_repro"
#: The reproductions of the two fixed bugs (directory names under REPRO).
REPRODUCTIONS = [
    "milp_band_ndisc1_k2zero_outside_envelope",
    "milp_band_ndisc1_k2zero_line2",
    "milp_tol_carried_state_suboptimal_pyth12",
    "milp_tol_carried_state_suboptimal_cube24_k1zero",
    "milp_carried_state_suboptimal_duplicated_k1zero",
]


@pytest.fixture(scope="session")
def tmf_binary(tmf_built):
    """target/debug/tmf after the session's `cargo build` (conftest.py)."""
    return ROOT / "target" / "debug" / "tmf"


@lru_cache(maxsize=None)
def sample_case(seed: int, index: int, wrenches: int) -> Case:
    return generate_case(seed, index, wrenches)


def case_params(count: int, skipped=frozenset()):
    return [
        pytest.param(index, id=case_name(index))
        for index in range(count)
        if case_family_method(index)[0] not in skipped
    ]


def assert_case_matches_highs(binary: Path, case: Case, directory: Path) -> None:
    result = run_case(binary, case, directory)
    assert not result.failures, f"{len(result.failures)} failures:\n" + "\n".join(
        result.failures[:8]
    )
    assert result.compared + result.infeasible + result.highs_errors == len(case.wrenches)
    assert result.highs_errors == 0, f"{case.name}: HiGHS gave no status on some wrench"


@pytest.mark.parametrize(
    "index", case_params(NORMAL_CASES, NORMAL_SKIPPED_FAMILIES)
)
def test_random_case_matches_highs(tmf_binary, tmp_path, index):
    case = sample_case(NORMAL_SEED, index, NORMAL_WRENCHES)
    assert_case_matches_highs(tmf_binary, case, tmp_path)


@pytest.mark.slow
@pytest.mark.parametrize("index", case_params(SLOW_CASES))
def test_random_case_matches_highs_full(tmf_binary, tmp_path, index):
    """The larger campaign, every family (a wrench HiGHS times out on is skipped)."""
    case = sample_case(SLOW_SEED, index, SLOW_WRENCHES)
    result = run_case(tmf_binary, case, tmp_path)
    assert not result.failures, f"{len(result.failures)} failures:\n" + "\n".join(
        result.failures[:8]
    )
    assert result.compared + result.infeasible + result.highs_errors == len(case.wrenches)


def reproduction(name: str) -> Case:
    """A tests/data/milp_fuzz_repro/ directory as a case: layout.json, W.csv (6 columns) and case.json."""
    directory = REPRO / name
    layout = json.loads((directory / "layout.json").read_text())
    spec = json.loads((directory / "case.json").read_text())
    full = np.loadtxt(directory / "W.csv", delimiter=",", skiprows=1, ndmin=2)
    wrenches = full[:, controlled_axes(layout)]
    return Case(name, "repro", layout, spec["method"], CliSettings(**spec["settings"]),
                wrenches, ["repro"] * len(wrenches))


@pytest.mark.parametrize("name", REPRODUCTIONS)
def test_reproduction_matches_highs(tmf_binary, tmp_path, name):
    """The last wrench of each reproduction (after the earlier rows, whose carried state it
    needs) must reach HiGHS' optimum."""
    case = reproduction(name)
    returncode, stderr, rows, _ = run_tmf(tmf_binary, case, tmp_path)
    assert returncode == 0, stderr
    t = case.wrenches[-1]
    optimum = highs_optimum(case.method, padded_matrix(case.layout), padded_target(case, t),
                            case.settings.reference())
    status, u, raw = rows[-1]
    failures = check_wrench(case, t, status, u, raw, optimum)
    assert not failures, "\n".join(failures)


def test_reproduction_without_carried_state_reaches_the_optimum(tmf_binary, tmp_path):
    """The carried-state failures need the earlier row: the failing wrench alone is solved to
    HiGHS' optimum (which is what tells the bug from a search that cannot find it)."""
    for name in REPRODUCTIONS:
        if "carried_state" not in name:
            continue
        case = reproduction(name)
        case.wrenches = case.wrenches[-1:]
        case.labels = case.labels[-1:]
        directory = tmp_path / name
        directory.mkdir()
        assert_case_matches_highs(tmf_binary, case, directory)


def cli_error(binary, tmp_path, layout: dict, *settings: str):
    """Runs `tmf allocate` on one zero wrench; returns (exit code, stderr)."""
    layout_path, w_csv = tmp_path / "layout.json", tmp_path / "W.csv"
    layout_path.write_text(json.dumps(layout))
    w_csv.write_text("Fx,Fy,Fz,Tx,Ty,Tz\n0,0,0,0,0,0\n")
    command = [str(binary), "allocate", "--layout", str(layout_path), "--method", "milp",
               *settings, "--modulator", "ideal", "--input", str(w_csv),
               "--output", str(tmp_path / "OUT.csv")]
    process = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
    return process.returncode, process.stderr


def test_f_ctrl_above_one_over_t_mib_is_refused_cleanly(tmf_binary, tmp_path):
    """f_ctrl > 1 / t_mib (eq. 2.48: u_dead would exceed u_max) is refused naming f_ctrl, with
    exit code 1 and no panic; f_ctrl = 1 / t_mib itself is legal
    (test_full_dead_zone_matches_highs)."""
    layout = json.loads((ROOT / "layouts" / "cube8.json").read_text())
    code, stderr = cli_error(tmf_binary, tmp_path, layout, "--t-mib", "0.05", "--f-ctrl", "20.1",
                             "--f-pwm", "201")
    assert code == 1 and stderr.startswith("tmf: error:") and "f_ctrl" in stderr, stderr
    assert "panick" not in stderr


def test_rank_deficient_random_layouts_are_refused_cleanly(tmf_binary, tmp_path):
    """Coplanar and parallel layouts controlling all six axes cannot produce every wrench; the
    CLI names the rank and exits with 1."""
    rng = np.random.default_rng(5)
    for family in ["coplanar", "parallel"]:
        layout = random_layout(rng, family, 8)
        layout.pop("axes", None)
        assert np.linalg.matrix_rank(body_matrix(layout), tol=1e-9) < 6
        code, stderr = cli_error(tmf_binary, tmp_path, layout)
        assert code == 1 and "rank" in stderr and "panick" not in stderr, stderr


#: f_ctrl t_mib = 1 exactly in floating point (eq. 2.48's limit, legal): u_dead = u_max, so
#: every thruster is off or at full thrust, and the MILPs are pure 0/1 problems.
FULL_DEAD_ZONE_SETTINGS = [
    CliSettings(t_mib="0.05", f_ctrl="20.0", f_pwm="100.0"),
    CliSettings(u_max="3.0", t_mib="0.2", f_ctrl="5.0", f_pwm="5.0", k2="0.0"),
]
FULL_DEAD_ZONE_FAMILIES = ["cube8", "pyth12", "line2", "generic", "antagonist", "framed"]


def full_dead_zone_case(family: str, method: str, settings: CliSettings) -> Case:
    rng = np.random.default_rng([77, FULL_DEAD_ZONE_FAMILIES.index(family)])
    if family in BUILTINS:
        layout = builtin_layout(family)
    else:
        layout = random_layout(rng, family, int(rng.integers(4, 13)))
    b_ctrl = body_matrix(layout)[controlled_axes(layout)]
    wrenches, labels = random_wrenches(rng, b_ctrl, settings.reference(), 10)
    return Case(f"full_dead_zone_{family}_{method}", family, layout, method, settings,
                wrenches, labels)


@pytest.mark.parametrize("settings", FULL_DEAD_ZONE_SETTINGS, ids=["ndisc5", "ndisc1_k2zero"])
@pytest.mark.parametrize("family", FULL_DEAD_ZONE_FAMILIES)
@pytest.mark.parametrize("method", ["milp", "milp_band", "milp_tol"])
def test_full_dead_zone_matches_highs(tmf_binary, tmp_path, method, family, settings):
    """At f_ctrl = 1/t_mib (u_dead = u_max, the largest legal dead zone) every MILP method solves
    the 0/1 problem to HiGHS' optimum (it used to refuse the setting)."""
    case = full_dead_zone_case(family, method, settings)
    assert math.isclose(case.settings.reference().u_dead, float(settings.u_max))
    assert_case_matches_highs(tmf_binary, case, tmp_path)
