"""Monte-Carlo campaigns of thesis section 5.4 (issue 10): ``python -m tmf_sim.campaign``.

- one small campaign (scenarios 0, 11 and 13 x 4 samples, 3 s) on a LocalCluster with two
  workers gives exactly the same rows with one worker and on a scheduler and worker started
  here as separate processes on 127.0.0.1 (``--scheduler``; the worker has no ``tmf_sim`` on
  its path, so the campaign must ship package and FMU itself);
- scenario 0 reproduces the main job's code path (:func:`run_pose_hold`, :func:`hold_summary`)
  for the same t_end exactly: fuel, valve openings, final speed;
- every error group switched on with all deviations zero gives the baseline bit for bit,
  through ``fmi2Reset`` of one FMU instance;
- the sampled parameters, the sensor noise and the thruster-level errors follow the
  distributions of the table in ``docs/campaign.md`` (means and standard deviations within
  4.5 standard errors on thousands of draws, without the plant), and the valve model keeps
  the impulse of long pulses and delivers ``u T^2 / t_tr`` for short ones;
- a bad FMU, an unknown or arm-only scenario and an unreachable, silent or non-Dask scheduler
  address fail with a clear
  message (exit status 2) before any work starts.
"""

from __future__ import annotations

import json
import math
import os
import socket
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pandas as pd
import pytest
from closed_loop_fixtures import _fmu_or_fail, ref24_fmu  # noqa: F401
from tmf_sim import campaign
from tmf_sim.actuators import FmuActuator
from tmf_sim.plants import RigidBodyState
from tmf_sim.scenarios import HoldCase, fmu_factory, hold_summary, run_pose_hold
from tmf_sim.uncertainty import (
    SCENARIOS,
    BaseUncertainty,
    Misalignment,
    Scenario,
    Sensor,
    SensorNoise,
    ThrusterErrors,
    TrueThrusters,
    misaligned_direction,
    run_sample,
    sample_parameters,
    sample_streams,
)

T_END, T_CONV, SAMPLES = 3.0, 1.5, 4
SMALL = ["--scenarios", "0,11,13", "--samples", str(SAMPLES), "--seed", "7", "--t-end",
         str(T_END), "--t-conv", str(T_CONV), "--chunk", "2", "--no-progress"]
Z = 4.5  # standard errors allowed for sampled statistics (seeded, so never flaky)


def _run_cli(fmu, out: Path, *extra) -> pd.DataFrame:
    assert campaign.main(["--fmu", str(fmu), "--out", str(out), *SMALL, *extra]) == 0
    return pd.read_parquet(out / "runs.parquet")


@pytest.fixture(scope="module")
def two_workers(ref24_fmu, tmp_path_factory):  # noqa: F811
    out = tmp_path_factory.mktemp("campaign_2")
    return out, _run_cli(ref24_fmu, out, "--workers", "2")


def test_campaign_writes_rows_summary_and_figures(two_workers):
    out, runs = two_workers
    assert len(runs) == 3 * SAMPLES
    assert list(runs[["scenario", "sample"]].itertuples(index=False, name=None)) == [
        (s, k) for s in (0, 11, 13) for k in range(SAMPLES)]
    assert (runs["error"] == "").all()
    for column in ("fuel", "valve_openings", "pos_err_min_x_mm", "pos_err_max_z_mm",
                   "att_err_max_y_deg", "final_speed_mm_s", "final_rate_deg_s", "peak_h_Nms"):
        assert runs[column].notna().all(), column
    # scenario 11: 24 x 5 misalignment parameters + 3 frame offsets (the thesis' 123) + 7 base
    p11 = [c for c in runs.columns if c.startswith("p_")
           and runs.loc[runs.scenario == 11, c].notna().all()]
    assert len(p11) == 123 + 7
    assert (runs.loc[runs.scenario == 0, "fuel"].nunique()) == 1
    assert runs.loc[runs.scenario == 11, "fuel"].nunique() > 1
    summary = (out / "summary.md").read_text()
    assert "## Scenario 13" in summary and "| fuel (commanded) [N s] |" in summary
    for name in ("fig_position_error.png", "fig_attitude_error.png", "fig_com_error.png",
                 "fig_angular_momentum.png", "fig_fuel.png"):
        assert (out / name).stat().st_size > 10_000, name
    traces = pd.read_parquet(out / "traces.parquet")
    assert set(traces["scenario"]) == {0, 11, 13}
    assert json.loads((out / "campaign.json").read_text())["workers"] == 2


def test_one_worker_gives_the_same_rows(two_workers, ref24_fmu, tmp_path):  # noqa: F811
    _, runs = two_workers
    pd.testing.assert_frame_equal(_run_cli(ref24_fmu, tmp_path, "--workers", "1"), runs,
                                  check_exact=True)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture
def scheduler_and_worker(tmp_path):
    """``dask scheduler`` and one ``dask worker`` as separate processes on 127.0.0.1; the
    worker runs outside the repository without PYTHONPATH."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    scheduler_file = tmp_path / "scheduler.json"
    processes = [subprocess.Popen(
        [sys.executable, "-m", "dask", "scheduler", "--host", "127.0.0.1", "--port", "0",
         "--no-dashboard", "--scheduler-file", str(scheduler_file)],
        cwd=tmp_path, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        deadline = time.monotonic() + 60.0
        while not scheduler_file.exists() and time.monotonic() < deadline:
            time.sleep(0.2)
        time.sleep(0.2)
        address = json.loads(scheduler_file.read_text())["address"]
        processes.append(subprocess.Popen(
            [sys.executable, "-m", "dask", "worker", address, "--nworkers", "1", "--nthreads",
             "1", "--no-dashboard", "--host", "127.0.0.1"],
            cwd=tmp_path, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        yield address
    finally:
        for process in reversed(processes):
            process.terminate()
        for process in processes:
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()


def test_external_scheduler_gives_the_same_rows(two_workers, ref24_fmu, scheduler_and_worker,  # noqa: F811
                                                tmp_path):
    _, runs = two_workers
    remote = _run_cli(ref24_fmu, tmp_path / "out", "--scheduler", scheduler_and_worker,
                      "--connect-timeout", "60")
    pd.testing.assert_frame_equal(remote, runs, check_exact=True)
    assert json.loads((tmp_path / "out" / "campaign.json").read_text())["scheduler"] == \
        scheduler_and_worker


def test_scenario_0_reproduces_the_main_job(two_workers, ref24_fmu):  # noqa: F811
    _, runs = two_workers
    case = HoldCase(duration=T_END)
    record = run_pose_hold(fmu_factory(ref24_fmu), case)
    main_job = hold_summary(record, case)
    baseline = runs[runs.scenario == 0]
    assert (baseline["fuel"] == main_job["fuel"]).all()
    assert (baseline["valve_openings"] == main_job["valve_openings"]).all()
    assert (baseline["final_speed_mm_s"] == main_job["final_speed"] * 1e3).all()
    assert main_job["valve_openings"] > 5  # the hold really fires


@pytest.mark.parametrize("layout", ["ref24", "cube24"])  # unit directions / azimuth-elevation
def test_zero_deviations_give_the_baseline_bit_for_bit(layout):
    fmu = _fmu_or_fail(layout)
    everything = Scenario(99, "all groups", Misalignment(), BaseUncertainty(), SensorNoise(),
                          ThrusterErrors()).scaled(0.0)
    settings = campaign.Settings(scenarios=(0,), samples=3, t_end=T_END, t_conv=T_CONV)
    case = settings.case()
    actuator = FmuActuator(fmu, case.config())
    try:
        baseline = run_sample(actuator, case, SCENARIOS[0], 7, 0, T_CONV, with_trace=True)
        zeroed = [run_sample(actuator, case, everything, 7, k, T_CONV, with_trace=True)
                  for k in range(3)]  # the same instance, fmi2Reset between runs
    finally:
        actuator.close()
    for result in zeroed:
        params = {k: v for k, v in result.row.items() if k.startswith("p_")}
        assert len(params) == actuator.n * 7 + 3 + 7 and all(v == 0.0 for v in params.values())
        metrics = {k: v for k, v in result.row.items()
                   if not k.startswith("p_") and k not in ("scenario", "sample")}
        assert metrics == {k: baseline.row[k] for k in metrics}
        for key, values in baseline.trace.items():
            assert np.array_equal(result.trace[key], values), key


def test_every_scenario_keeps_the_trace_of_the_trace_sample(ref24_fmu):  # noqa: F811
    """``traces.parquet`` holds sample ``--trace-sample`` of *each* scenario (module doc). The
    baseline runs once, as sample 0; with ``--trace-sample 1`` its trace used to be dropped,
    so the baseline was missing from traces.parquet and the time-history figures."""
    settings = campaign.Settings(scenarios=(0, 1), samples=2, t_end=1.0, t_conv=0.5,
                                 trace_sample=1)
    fmu = Path(ref24_fmu).read_bytes()
    results = [r for items in campaign.plan_tasks(settings)
               for r in campaign.run_task(fmu, settings, items)]
    expanded = campaign.expand_deterministic(results, settings)
    traced = [(r.row["scenario"], r.row["sample"]) for r in expanded if r.trace is not None]
    assert traced == [(0, 1), (1, 1)]
    traces = campaign.traces_frame(expanded)
    assert set(traces["scenario"]) == {0, 1} and set(traces["sample"]) == {1}


def test_a_sample_ends_at_t_end_and_eq_5_7_uses_t_conv_to_t_end(ref24_fmu):  # noqa: F811
    """Eq. 5.7: e_min,x = min(e_x[t_conv .. t_end]), and the final values are those at t_end.
    The run used to cover ceil(t_end f_ctrl) whole control intervals, 1.2 s for t_end = 1.05 s
    at 3.33 Hz (20.1 s for the default 20 s), so the window and the final values reached
    past t_end. Scenario 0 is the main job's hold, whose record cut at t_end is the oracle
    (t_end = 1.05 s lies on the 3 ms slot grid and inside the fourth control interval)."""
    t_end, t_conv = 1.05, 0.5
    case = HoldCase(duration=t_end)
    actuator = FmuActuator(ref24_fmu, case.config())
    try:
        result = run_sample(actuator, case, SCENARIOS[0], 7, 0, t_conv, with_trace=True)
    finally:
        actuator.close()
    assert result.trace["t"][-1] == pytest.approx(t_end, abs=1e-12)
    record = run_pose_hold(fmu_factory(ref24_fmu), HoldCase(duration=1.2))
    up_to_t_end = record.t <= t_end + 1e-9
    window = up_to_t_end & (record.t >= t_conv - 1e-9)
    position_mm = record.states[:, 0:3] * 1e3
    for k, axis in enumerate("xyz"):
        assert result.row[f"pos_err_min_{axis}_mm"] == pytest.approx(
            position_mm[window, k].min(), abs=1e-9)
        assert result.row[f"pos_err_max_{axis}_mm"] == pytest.approx(
            position_mm[window, k].max(), abs=1e-9)
    at_t_end = np.flatnonzero(up_to_t_end)[-1]
    assert record.t[at_t_end] == pytest.approx(t_end, abs=1e-9)
    assert result.row["fuel"] == pytest.approx(record.fuel()[at_t_end], abs=1e-12)
    assert result.row["final_speed_mm_s"] == pytest.approx(
        np.linalg.norm(record.states[at_t_end, 3:6]) * 1e3, abs=1e-9)


def test_rows_do_not_depend_on_the_chunk_size(ref24_fmu):  # noqa: F811
    """Module doc: rows are bit-identical for any task split. Three samples of scenario 13
    (every random stream: misalignment-free thruster errors, misfires, jitter, noise) in one
    task (one instance, fmi2Reset between samples) equal three tasks of one sample each."""
    settings = campaign.Settings(scenarios=(13,), samples=3, t_end=1.0, t_conv=0.5, chunk=3)
    fmu = Path(ref24_fmu).read_bytes()
    items = [(13, k) for k in range(3)]
    together = campaign.run_task(fmu, settings, items)
    apart = [campaign.run_task(fmu, settings, [item])[0] for item in items]
    for one, other in zip(together, apart):
        assert one.row == other.row


def test_a_failing_sample_becomes_an_error_row(ref24_fmu):  # noqa: F811
    # t_conv after t_end leaves eq. 5.7 without samples: both rows fail, the task goes on
    settings = campaign.Settings(scenarios=(1,), samples=2, t_end=0.6, t_conv=5.0)
    results = campaign.run_task(Path(ref24_fmu).read_bytes(), settings, [(1, 0), (1, 1)])
    assert [r.row["sample"] for r in results] == [0, 1]
    assert all(r.row["error"].startswith("ValueError") for r in results)
    frame = campaign.runs_frame(results)
    assert list(frame.columns[:2]) == ["scenario", "sample"] and "error" in frame


def _parquet_schema(frame, path):
    import pyarrow.parquet as pq

    frame.to_parquet(path, index=False)
    text = {"large_string": "string"}  # pandas' string dtype is written as either
    return {field.name: text.get(str(field.type), str(field.type))
            for field in pq.read_schema(path) if not field.name.startswith("p_")}


def test_the_schema_of_runs_parquet_does_not_depend_on_failures(ref24_fmu, tmp_path):  # noqa: F811
    """docs/campaign.md: every metric column is there, a failed sample's metrics are missing.
    The counts used to turn from int64 into double as soon as one sample failed, and a
    campaign whose samples all failed wrote no metric columns at all (and a traces.parquet
    without any column)."""
    good_settings = campaign.Settings(scenarios=(1,), samples=1, t_end=0.6, t_conv=0.3)
    bad_settings = campaign.Settings(scenarios=(1,), samples=2, t_end=0.6, t_conv=5.0)
    fmu = Path(ref24_fmu).read_bytes()
    good = campaign.run_task(fmu, good_settings, [(1, 0)])
    bad = campaign.run_task(fmu, bad_settings, [(1, 1)])
    assert good[0].row["error"] == "" and bad[0].row["error"]
    documented = {"fuel", "fuel_delivered", "valve_openings", "misfires", "final_speed_mm_s",
                  "final_rate_deg_s", "peak_h_Nms"} | {
        f"{kind}_{ext}_{axis}_{unit}" for kind, unit in (("pos_err", "mm"), ("att_err", "deg"),
                                                         ("com_err", "mm"))
        for ext in ("min", "max") for axis in "xyz"}
    expected = {"scenario": "int64", "sample": "int64", "error": "string",
                **{name: "double" for name in documented},
                "valve_openings": "int64", "misfires": "int64"}
    for results in (good, good + bad, bad):
        assert _parquet_schema(campaign.runs_frame(results), tmp_path / "runs.parquet") == \
            expected
    mixed = campaign.runs_frame(good + bad)
    assert mixed["valve_openings"].isna().tolist() == [False, True]
    assert mixed["fuel"].isna().tolist() == [False, True]
    # traces.parquet too: the same columns when no traced sample succeeded
    assert good[0].trace is not None and bad[0].trace is None
    traced = _parquet_schema(campaign.traces_frame(good), tmp_path / "traces.parquet")
    assert traced["t"] == "double" and traced["scenario"] == "int64" and "h_norm" in traced
    assert _parquet_schema(campaign.traces_frame(bad), tmp_path / "none.parquet") == traced
    # the failed sample keeps its draws (docs: p_* are missing only where not drawn)
    drawn = sample_parameters(SCENARIOS[1], [f"T{i}" for i in range(1, 25)], 1, 1)
    assert {k: v for k, v in bad[0].row.items() if k.startswith("p_")} == drawn


# --- distributions, without the plant -------------------------------------------------------


def _check_normal(values, sigma, name):
    values = np.asarray(values, dtype=float)
    n = len(values)
    assert abs(values.mean()) < Z * sigma / math.sqrt(n), name
    assert abs(values.std(ddof=1) / sigma - 1.0) < Z / math.sqrt(2 * n), name


def _check_uniform(values, low, high, name):
    values = np.asarray(values, dtype=float)
    n, width = len(values), high - low
    assert low <= values.min() and values.max() <= high, name
    assert abs(values.mean() - (low + high) / 2) < Z * width / math.sqrt(12 * n), name
    # the variance of a uniform sample has relative standard error sqrt(0.8 / n)
    assert abs(values.var(ddof=1) / (width**2 / 12) - 1.0) < Z * math.sqrt(0.8 / n), name


def test_sampled_parameters_follow_table_5_1():
    names = [f"T{i}" for i in range(1, 25)]
    draws = pd.DataFrame([sample_parameters(SCENARIOS[5], names, 3, k) for k in range(3000)])
    mis, base = Misalignment(), BaseUncertainty()
    for i in (1, 13, 24):
        for axis in "xyz":
            _check_normal(draws[f"p_T{i}_d{axis}"], mis.position_sigma, f"T{i} d{axis}")
        _check_normal(draws[f"p_T{i}_daz"], mis.angle_sigma, f"T{i} azimuth")
        _check_normal(draws[f"p_T{i}_del"], mis.angle_sigma, f"T{i} elevation")
    for axis in "xyz":
        _check_normal(draws[f"p_frame_d{axis}"], mis.frame_offset_sigma, f"frame {axis}")
        _check_normal(draws[f"p_inertia_rel_{axis}"], base.inertia_sigma, f"inertia {axis}")
        _check_normal(draws[f"p_com_{axis}"], base.com_sigma, f"CoM {axis}")
    _check_uniform(draws["p_mass_rel"], -0.05, 0.05, "mass")
    correlation = np.corrcoef(draws[["p_T1_dx", "p_T1_dy", "p_mass_rel", "p_com_x"]].T)
    assert np.abs(correlation - np.eye(4)).max() < Z / math.sqrt(len(draws))
    all_dx = draws[[f"p_T{i}_dx" for i in range(1, 25)]].to_numpy().ravel()
    _check_normal(all_dx, mis.position_sigma, "all dx")


def test_thruster_parameters_and_seeding():
    names = [f"T{i}" for i in range(1, 25)]
    errors = ThrusterErrors()
    draws = pd.DataFrame([sample_parameters(SCENARIOS[12], names, 3, k) for k in range(2000)])
    _check_normal(draws[[f"p_T{i}_bias" for i in range(1, 25)]].to_numpy().ravel(),
                  errors.bias_sigma, "bias")
    _check_uniform(draws["p_T5_t_tr"], errors.transition_min, errors.transition_max, "t_tr")
    # (seed, scenario, sample) alone: repeatable, and different for each of the three
    again = sample_parameters(SCENARIOS[12], names, 3, 17)
    assert again == draws.iloc[17].to_dict()
    assert sample_parameters(SCENARIOS[12], names, 4, 17) != again
    assert sample_parameters(SCENARIOS[13], names, 3, 17) != again
    assert sample_parameters(SCENARIOS[12], names, 3, 18) != again


def test_sensor_noise_follows_its_sigmas():
    noise = SensorNoise()
    sensor = Sensor(np.zeros(3), noise, sample_streams(1, 6, 0)["noise"])
    truth = RigidBodyState(np.array([0.1, 0.2, 0.3]), np.array([1e-3, 0.0, -1e-3]),
                           np.array([1.0, 0.0, 0.0, 0.0]), np.array([0.0, 0.01, 0.0]))
    measured = [sensor.measure(truth) for _ in range(3000)]
    for k in range(3):
        _check_normal([m.position[k] - truth.position[k] for m in measured],
                      noise.position_sigma, "position")
        _check_normal([m.velocity[k] - truth.velocity[k] for m in measured],
                      noise.velocity_sigma, "velocity")
        _check_normal([m.omega[k] - truth.omega[k] for m in measured], noise.rate_sigma, "rate")
        # a small rotation: the vector part of the measured quaternion is half its angle
        _check_normal([2.0 * m.quaternion[1 + k] for m in measured], noise.attitude_sigma,
                      "attitude")


def test_misaligned_direction_is_a_unit_tilt_everywhere():
    rng = np.random.default_rng(0)
    for direction in ([0.0, 0.0, 1.0], [0.0, 0.0, -1.0], [1.0, 0.0, 0.0], [0.6, 0.0, 0.8]):
        d = np.array(direction)
        assert np.array_equal(misaligned_direction(d, 0.0, 0.0), d)
        for d_az, d_el in rng.normal(0.0, 0.01, (20, 2)):
            tilted = misaligned_direction(d, d_az, d_el)
            assert abs(np.linalg.norm(tilted) - 1.0) < 1e-14
            angle = math.acos(min(1.0, float(tilted @ d)))
            assert angle == pytest.approx(math.hypot(d_az, d_el), rel=1e-3)


# --- thruster-level errors on a single thruster ---------------------------------------------

U_MAX, H = 10.0, 3e-3  # N, one PWM slot [s]


def _deliver(thrusters, pattern):
    """Feeds a per-slot on/off pattern of one thruster; returns the delivered impulses."""
    out = []
    for on in pattern:
        outputs = SimpleNamespace(on=np.array([bool(on)]))
        before = thrusters.delivered.copy()
        thrusters.wrench_impulse(np.array([U_MAX * H * on]), outputs, H)
        out.append(float((thrusters.delivered - before)[0]))
    return np.array(out)


def _one_thruster(errors, bias=0.0, transition=0.0, seed=0):
    streams = sample_streams(seed, 12, 0)
    return TrueThrusters(np.eye(6)[:, :1], U_MAX, errors, bias=[bias], transition=[transition],
                         jitter_rng=streams["jitter"], misfire_rng=streams["misfire"])


def test_valve_transition_delays_long_pulses_and_cuts_short_ones():
    errors = ThrusterErrors(bias_sigma=0.0, jitter_sigma=0.0, misfire_probability=0.0)
    t_tr = 2e-3
    delivered = _deliver(_one_thruster(errors, transition=t_tr), [1] * 5 + [0] * 4)
    # trapezoid: 2 ms rise in the first slot (2/3 of its impulse), 2 ms fall after the last
    expected = np.array([2 / 3, 1, 1, 1, 1, 1 / 3, 0, 0, 0]) * U_MAX * H
    np.testing.assert_allclose(delivered, expected, rtol=1e-12, atol=1e-15)
    slow = 2 * H  # the valve never opens fully within a one-slot pulse
    short = _deliver(_one_thruster(errors, transition=slow), [1, 0, 0, 0])
    assert short.sum() == pytest.approx(U_MAX * H**2 / slow, rel=1e-12)


def test_bias_jitter_and_misfires_follow_their_distributions():
    errors = ThrusterErrors(transition_min=0.0, transition_max=0.0, misfire_probability=0.0)
    steady = _deliver(_one_thruster(errors, bias=0.03), [1] * 4000) / (U_MAX * H)
    _check_normal(steady - 1.03, errors.jitter_sigma, "jitter around the bias")
    pulses = [1, 1, 0] * 4000  # 4000 openings
    thrusters = _one_thruster(ThrusterErrors(bias_sigma=0.0, jitter_sigma=0.0,
                                             misfire_probability=0.2), seed=5)
    delivered = _deliver(thrusters, pulses).reshape(-1, 3)
    fired = delivered[:, :2].sum(axis=1)
    assert set(np.round(fired / (U_MAX * H), 12)) <= {0.0, 2.0}  # a misfire loses its opening
    p = thrusters.misfires / 4000
    assert thrusters.misfires == int((fired == 0.0).sum())
    assert abs(p - 0.2) < Z * math.sqrt(0.2 * 0.8 / 4000)


# --- errors before any work starts ----------------------------------------------------------


def _fails(capsys, args, *expected):
    assert campaign.main(args) == 2
    message = capsys.readouterr().err
    for text in expected:
        assert text in message, message
    return message


def test_bad_fmu_path(tmp_path, capsys):
    _fails(capsys, ["--fmu", str(tmp_path / "missing.fmu"), "--out", str(tmp_path / "o")],
           "--fmu", "missing.fmu", "does not exist")
    not_zip = tmp_path / "broken.fmu"
    not_zip.write_text("not an FMU")
    _fails(capsys, ["--fmu", str(not_zip), "--out", str(tmp_path / "o")], "not an FMU")
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("damage,expected", [
    (lambda name, data: None if name.startswith("binaries/") else data, "binary"),
    (lambda name, data: b"\x7fELF broken" if name.endswith(".so") else data, "binary"),
    (lambda name, data: data[: len(data) // 2] if name == "modelDescription.xml" else data,
     "modelDescription.xml"),
], ids=["no binary", "corrupt binary", "truncated model description"])
def test_a_damaged_fmu_stops_the_campaign_before_any_work(ref24_fmu, tmp_path, capsys,  # noqa: F811
                                                          damage, expected):
    """A missing or corrupt binary used to pass the checks: the cluster started and every
    sample failed (exit 1); a broken model description was an lxml traceback."""
    import zipfile

    broken = tmp_path / "broken.fmu"
    with zipfile.ZipFile(ref24_fmu) as original, zipfile.ZipFile(broken, "w") as copy:
        for info in original.infolist():
            data = damage(info.filename, original.read(info))
            if data is not None:
                copy.writestr(info, data)
    message = _fails(capsys, ["--fmu", str(broken), "--out", str(tmp_path / "o"), "--samples",
                              "1", "--t-end", "1", "--workers", "1"], "--fmu", str(broken),
                     expected)
    assert "Traceback" not in message
    assert not (tmp_path / "o").exists()


def test_unknown_and_arm_only_scenarios(ref24_fmu, tmp_path, capsys):  # noqa: F811
    base = ["--fmu", str(ref24_fmu), "--out", str(tmp_path / "o")]
    _fails(capsys, base + ["--scenarios", "0,42"], "unknown scenario 42")
    _fails(capsys, base + ["--scenarios", "1,3"], "scenario 3", "robot arm")
    _fails(capsys, base + ["--scenarios", "x"], "'x' is not a scenario number")
    _fails(capsys, base + ["--allocator", "simplex"], "--allocator 'simplex'")
    _fails(capsys, base + ["--modulator", "foo"], "--modulator 'foo'", "pwpf")
    _fails(capsys, base + ["--t-conv", "30"], "--t-conv")
    assert not (tmp_path / "o").exists()


def test_unreachable_scheduler(ref24_fmu, tmp_path, capsys):  # noqa: F811
    address = f"tcp://127.0.0.1:{_free_port()}"
    _fails(capsys, ["--fmu", str(ref24_fmu), "--out", str(tmp_path / "o"), "--scheduler",
                    address, "--connect-timeout", "1"], "cannot reach", address)
    assert not (tmp_path / "o" / "runs.parquet").exists()


@pytest.fixture
def fake_server():
    """A TCP server on 127.0.0.1 that accepts connections and then either never answers
    (``"silent"``: a firewall, a port reused by a stopped program) or answers HTTP
    (``"http"``: some other service); yields a function starting one, returns its address."""
    import threading

    sockets = []

    def start(mode: str) -> str:
        server = socket.socket()
        server.bind(("127.0.0.1", 0))
        server.listen(8)
        sockets.append(server)

        def serve():
            while True:
                try:
                    conn, _ = server.accept()
                except OSError:
                    return
                sockets.append(conn)
                if mode == "http":
                    conn.sendall(b"HTTP/1.1 400 Bad Request\r\nContent-Length: 0\r\n\r\n")

        threading.Thread(target=serve, daemon=True).start()
        return f"tcp://127.0.0.1:{server.getsockname()[1]}"

    yield start
    for sock in sockets:
        sock.close()


def test_a_silent_scheduler_address_fails_within_the_timeout(ref24_fmu, tmp_path, capsys,  # noqa: F811
                                                             fake_server):
    """distributed.Client bounds only the TCP connect, not the handshake: this hung for ever."""
    address = fake_server("silent")
    started = time.monotonic()
    _fails(capsys, ["--fmu", str(ref24_fmu), "--out", str(tmp_path / "o"), "--scheduler",
                    address, "--connect-timeout", "1"], "cannot reach", "no answer", address)
    assert time.monotonic() - started < 60.0  # 1 s asked; generous for a loaded machine


def test_a_scheduler_address_of_another_service_is_a_clean_error(ref24_fmu, tmp_path,  # noqa: F811
                                                                  capsys, fake_server):
    """An HTTP answer used to end in a MemoryError traceback from distributed's reader."""
    address = fake_server("http")
    message = _fails(capsys, ["--fmu", str(ref24_fmu), "--out", str(tmp_path / "o"),
                              "--scheduler", address, "--connect-timeout", "2"], address)
    assert "Traceback" not in message


@pytest.mark.parametrize("value", ["nan", "inf", "0", "-1"])
def test_connect_timeout_must_be_positive_and_finite(ref24_fmu, tmp_path, capsys, value):  # noqa: F811
    _fails(capsys, ["--fmu", str(ref24_fmu), "--out", str(tmp_path / "o"), "--scheduler",
                    "tcp://127.0.0.1:1", "--connect-timeout", value], "--connect-timeout")


def test_help_lists_the_options(capsys):
    with pytest.raises(SystemExit) as exit_info:
        campaign.main(["--help"])
    assert exit_info.value.code == 0
    text = capsys.readouterr().out
    for option in ("--fmu", "--scenarios", "--samples", "--seed", "--out", "--workers",
                   "--scheduler", "--t-end", "--allocator", "need the robot arm"):
        assert option in text, option
