"""Monte-Carlo uncertainty campaigns of thesis section 5.4 on Dask, on one machine or a cluster.

    python -m tmf_sim.campaign --fmu FMU --scenarios 0,1,2,5,6,11 --samples 200 --seed 1 --out DIR
                               [--workers N | --scheduler tcp://HOST:PORT] [--t-end 20]
                               [--allocator milp_band]

Each sample is the 6-DoF hold of the main job (:class:`tmf_sim.scenarios.HoldCase`: 300 kg
body, ``ref24``, MILP2 + PWM) run against the uncertain real system of
:mod:`tmf_sim.uncertainty` (scenarios of section 5.4.3 with the distributions of Table 5.1,
plus the thruster-level errors of scenarios 12 and 13). Without ``--scheduler`` a Dask
``LocalCluster`` with ``--workers`` processes (default: the machine's cores) runs the samples;
with ``--scheduler`` the campaign connects to a running cluster (``dask scheduler`` /
``dask worker``) and ships the FMU (as bytes, each worker writes it to its temp dir) and the
``tmf_sim`` package to the workers. Samples are grouped in tasks of ``--chunk`` samples that
share one FMU instance through ``fmi2Reset``. Every sample's random numbers come from
``(seed, scenario, sample)`` alone, so the rows are bit-identical for any worker count and
completion order; a scenario without uncertainty is simulated once and its row repeated.

Written to ``--out``: ``runs.parquet`` (one row per sample), ``traces.parquet`` (down-sampled
time histories of sample ``--trace-sample`` of each scenario), ``summary.md``,
``campaign.json`` (settings, FMU hash, wall time) and the figures of
:mod:`tmf_sim.campaign_report`. Errors in the arguments, the FMU or the scheduler address are
reported before any work starts (exit status 2); failed samples are kept as rows with an
``error`` message (exit status 1).
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import os
import platform
import sys
import tempfile
import time
import zipfile
from dataclasses import asdict, dataclass
from pathlib import Path

from fmpy.fmi1 import FMICallException

from .actuators import FmuActuator, FmuError, _enumeration_values
from .layout import LayoutError
from .scenarios import HoldCase
from .uncertainty import (
    COUNT_COLUMNS,
    METRIC_COLUMNS,
    NOT_APPLICABLE,
    SCENARIOS,
    TRACE_COLUMNS,
    SampleResult,
    Scenario,
    TrueSystem,
    run_sample,
    sample_parameters,
)

DEFAULT_SCENARIOS = "0,1,2,5,6,7,8,11,12,13"


class CampaignError(Exception):
    """A problem found before any work starts; the message says what to fix."""


@dataclass(frozen=True)
class Settings:
    """Everything that determines the rows of a campaign (the cluster does not)."""

    scenarios: tuple[int, ...]
    samples: int
    seed: int = 1
    t_end: float = 20.0
    t_conv: float = 10.0
    allocator: str = "milp_band"
    modulator: str = "pwm"
    chunk: int = 10
    trace_sample: int = 0

    def case(self) -> HoldCase:
        """The nominal hold every sample starts from."""
        return HoldCase(allocator=self.allocator, modulator=self.modulator, duration=self.t_end)

    def scenario(self, number: int) -> Scenario:
        """The scenario of a number in ``scenarios``."""
        return SCENARIOS[number]


# ---------------------------------------------------------------------------------------------
# Checks before any work starts


def parse_scenarios(text: str) -> tuple[int, ...]:
    """``"0,1,2"`` -> ``(0, 1, 2)``; unknown or arm-only scenarios are errors."""
    numbers = []
    for part in (p.strip() for p in text.split(",")):
        if not part:
            continue
        try:
            number = int(part)
        except ValueError:
            raise CampaignError(f"--scenarios: '{part}' is not a scenario number") from None
        if number in NOT_APPLICABLE:
            raise CampaignError(
                f"--scenarios: scenario {number} ({NOT_APPLICABLE[number]}) needs the robot arm "
                "of the thesis, which this plant does not have (see docs/campaign.md)")
        if number not in SCENARIOS:
            raise CampaignError(f"--scenarios: unknown scenario {number}; known: "
                                f"{', '.join(map(str, SCENARIOS))}")
        if number not in numbers:
            numbers.append(number)
    if not numbers:
        raise CampaignError("--scenarios: no scenario given")
    return tuple(numbers)


def check_settings(settings: Settings) -> None:
    """Range checks of the numeric settings."""
    if settings.samples < 1:
        raise CampaignError(f"--samples = {settings.samples} must be at least 1")
    if settings.seed < 0:
        raise CampaignError(f"--seed = {settings.seed} must be >= 0")
    if not (settings.t_end > 0.0 and math.isfinite(settings.t_end)):
        raise CampaignError(f"--t-end = {settings.t_end} must be a finite time > 0 s")
    if not 0.0 <= settings.t_conv < settings.t_end:
        raise CampaignError(f"--t-conv = {settings.t_conv} must be in [0, t_end = "
                            f"{settings.t_end}) s (eq. 5.7 needs samples after convergence)")
    if settings.chunk < 1:
        raise CampaignError(f"--chunk = {settings.chunk} must be at least 1")
    if not 0 <= settings.trace_sample < settings.samples:
        raise CampaignError(f"--trace-sample = {settings.trace_sample} must be in [0, "
                            f"{settings.samples})")


def check_fmu(path: str | Path, settings: Settings) -> bytes:
    """Reads the FMU and checks everything the samples need; returns its bytes."""
    path = Path(path)
    if not path.is_file():
        raise CampaignError(f"--fmu: '{path}' does not exist or is not a file "
                            "(build it with `tmf fmu --layout ref24 --output FILE`)")
    if not zipfile.is_zipfile(path):
        raise CampaignError(f"--fmu: '{path}' is not an FMU (not a zip archive)")
    try:
        actuator = FmuActuator(path, settings.case().config())
        for name, value in (("allocator", settings.allocator), ("modulator", settings.modulator)):
            items = _enumeration_values(actuator.variables.get(name))
            if items and value not in items:
                raise CampaignError(f"--{name} '{value}' is not offered by the FMU "
                                    f"(one of {', '.join(items)})")
        if actuator.layout_data is None:
            raise CampaignError(f"--fmu: '{path}' ships no layout JSON to perturb")
        _check_layout_perturbable(actuator, settings)
        _check_instantiation(actuator)
    except (FmuError, LayoutError, FMICallException, OSError, ValueError, KeyError) as error:
        raise CampaignError(f"--fmu: '{path}' cannot be used: {error}") from None
    return path.read_bytes()


def _check_instantiation(actuator) -> None:
    """Loads the binary, instantiates and initialises the FMU with the campaign's parameters
    once, so that a missing or broken binary or a refused parameter stops the campaign here
    instead of failing every sample on the cluster."""
    try:
        actuator.start()
    finally:
        actuator.close()


def _check_layout_perturbable(actuator, settings: Settings) -> None:
    """Builds sample 0's true system of every scenario (raw-column layouts cannot be
    misaligned, for example)."""
    for number in settings.scenarios:
        scenario = settings.scenario(number)
        params = sample_parameters(scenario, actuator.layout.thruster_names, settings.seed, 0)
        TrueSystem.build(settings.case(), actuator.layout_data, params)


# ---------------------------------------------------------------------------------------------
# Work on the workers


def plan_tasks(settings: Settings) -> list[list[tuple[int, int]]]:
    """Lists of ``(scenario, sample)`` per task; a deterministic scenario runs sample 0 only."""
    tasks = []
    for number in settings.scenarios:
        count = 1 if settings.scenario(number).deterministic else settings.samples
        for start in range(0, count, settings.chunk):
            tasks.append([(number, s) for s in range(start, min(count, start + settings.chunk))])
    return tasks


_LOCAL_FMUS: dict[str, Path] = {}


def local_fmu(fmu: bytes) -> Path:
    """The shipped FMU as a file in this process' temp dir (written once per content)."""
    digest = hashlib.sha256(fmu).hexdigest()[:20]
    if digest not in _LOCAL_FMUS:
        directory = Path(tempfile.gettempdir(), "tmf_campaign")
        directory.mkdir(parents=True, exist_ok=True)
        path = directory / f"tmf_{digest}.fmu"
        if not path.exists() or path.stat().st_size != len(fmu):
            partial = directory / f".tmf_{digest}.{os.getpid()}.part"
            partial.write_bytes(fmu)
            os.replace(partial, path)
        _LOCAL_FMUS[digest] = path
    return _LOCAL_FMUS[digest]


def _failed(number: int, sample: int, error: BaseException, parameters: dict) -> SampleResult:
    """The row of a failed sample: its error and its sampled parameters (to reproduce it)."""
    return SampleResult({"scenario": number, "sample": sample,
                         "error": f"{type(error).__name__}: {error}", **parameters})


def _parameters_or_none(scenario: Scenario, names, seed: int, sample: int) -> dict:
    try:
        return sample_parameters(scenario, names, seed, sample)
    except Exception:  # noqa: BLE001 - the error row is written without them
        return {}


def run_task(fmu: bytes, settings: Settings, items: list[tuple[int, int]]) -> list[SampleResult]:
    """Runs a task's samples on one FMU instance (``fmi2Reset`` between samples). A failing
    sample becomes a row with an ``error`` message; the instance is then replaced."""
    case = settings.case()
    path = local_fmu(fmu)
    actuator = FmuActuator(path, case.config())
    results = []
    try:
        for number, sample in items:
            scenario = settings.scenario(number)
            # A deterministic scenario's one run stands for every sample, --trace-sample too.
            with_trace = sample == settings.trace_sample or scenario.deterministic
            try:
                result = run_sample(actuator, case, scenario, settings.seed, sample,
                                    settings.t_conv, with_trace)
                result.row["error"] = ""
            except Exception as error:  # noqa: BLE001 - the row records it, the campaign goes on
                parameters = _parameters_or_none(scenario, actuator.layout.thruster_names,
                                                 settings.seed, sample)
                result = _failed(number, sample, error, parameters)
                try:
                    actuator.close()
                except Exception:  # noqa: BLE001
                    pass
                actuator = FmuActuator(path, case.config())
            results.append(result)
    finally:
        try:
            actuator.close()
        except Exception:  # noqa: BLE001
            pass
    return results


# ---------------------------------------------------------------------------------------------
# The cluster


def package_zip() -> Path:
    """The ``tmf_sim`` package as a zip for ``Client.upload_file`` (pure Python)."""
    root = Path(__file__).resolve().parent
    target = Path(tempfile.mkdtemp(prefix="tmf_sim_pkg_")) / "tmf_sim_package.zip"
    with zipfile.ZipFile(target, "w") as archive:
        for source in sorted(root.glob("*.py")):
            archive.write(source, f"tmf_sim/{source.name}")
    return target


def probe_scheduler(address: str, timeout: float) -> None:
    """Opens and closes one Dask connection to ``address`` within ``timeout`` seconds.

    ``distributed.Client`` bounds only the TCP connect by its timeout, not the handshake that
    follows: a server that accepts connections and never answers (a firewall, a stopped
    process' port reused by another program) would hang the campaign for ever, and one that
    answers something else than the Dask protocol fails deep inside ``distributed``. The probe
    bounds the whole exchange and turns every failure into a :class:`CampaignError`."""
    import asyncio

    from distributed.comm import connect as dask_connect

    async def handshake():
        comm = await dask_connect(address, timeout=timeout)
        await comm.close()

    try:
        asyncio.run(asyncio.wait_for(handshake(), timeout))
    except (TimeoutError, asyncio.TimeoutError):
        raise CampaignError(f"--scheduler: cannot reach the Dask scheduler at '{address}' "
                            f"within {timeout:g} s (--connect-timeout): no connection or no "
                            "answer to the Dask handshake") from None
    except (OSError, ValueError) as error:  # refused, unresolvable, malformed
        raise CampaignError(f"--scheduler: cannot reach the Dask scheduler at '{address}' "
                            f"within {timeout:g} s ({type(error).__name__}: {error})") from None
    except Exception as error:  # noqa: BLE001 - what answered does not speak the Dask protocol
        raise CampaignError(f"--scheduler: '{address}' answered, but not as a Dask scheduler "
                            f"({type(error).__name__}: {error})") from None


def connect(scheduler: str | None, workers: int, timeout: float):
    """A client of a new ``LocalCluster`` (``scheduler`` None) or of a running scheduler."""
    import logging

    from distributed import Client, LocalCluster

    if scheduler is None:
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                               dashboard_address=":0", silence_logs=logging.ERROR)
        return Client(cluster), cluster
    probe_scheduler(scheduler, timeout)
    try:
        client = Client(scheduler, timeout=f"{timeout}s")
    except Exception as error:  # noqa: BLE001 - whatever fails here, the address is the cause
        raise CampaignError(f"--scheduler: cannot reach the Dask scheduler at '{scheduler}' "
                            f"within {timeout:g} s ({type(error).__name__}: {error})") from None
    try:
        client.wait_for_workers(1, timeout=timeout)
    except (OSError, TimeoutError) as error:
        client.close()
        raise CampaignError(f"--scheduler: no worker joined '{scheduler}' within {timeout:g} s "
                            f"({type(error).__name__})") from None
    client.upload_file(str(package_zip()))
    return client, None


def execute(client, fmu: bytes, settings: Settings, progress: bool = True) -> list[SampleResult]:
    """Runs all tasks on the cluster; results in (scenario, sample) order, deterministic
    scenarios expanded to ``settings.samples`` rows."""
    from distributed import as_completed
    from tqdm import tqdm

    tasks = plan_tasks(settings)
    shipped = client.scatter(fmu, broadcast=True)
    futures = [client.submit(run_task, shipped, settings, items, pure=False) for items in tasks]
    sizes = {future.key: len(items) for future, items in zip(futures, tasks)}
    results: list[SampleResult] = []
    with tqdm(total=sum(sizes.values()), unit="sample", disable=not progress,
              file=sys.stderr, mininterval=1.0, desc="campaign") as bar:
        for future in as_completed(futures):
            results.extend(future.result())
            bar.update(sizes[future.key])
    return expand_deterministic(results, settings)


def expand_deterministic(results: list[SampleResult], settings: Settings) -> list[SampleResult]:
    """Repeats the single run of each deterministic scenario for every sample; sorts."""
    expanded = []
    for result in results:
        number = result.row["scenario"]
        if settings.scenario(number).deterministic:
            for sample in range(settings.samples):
                row = dict(result.row, sample=sample)
                keep_trace = sample == settings.trace_sample
                expanded.append(SampleResult(row, result.trace if keep_trace else None))
        else:
            expanded.append(result)
    order = {n: k for k, n in enumerate(settings.scenarios)}
    return sorted(expanded, key=lambda r: (order[r.row["scenario"]], r.row["sample"]))


# ---------------------------------------------------------------------------------------------
# Output


def runs_frame(results: list[SampleResult]):
    """One row per sample: scenario, sample, every metric of :data:`METRIC_COLUMNS`, error,
    then the ``p_*`` parameters. The schema does not depend on failures: a failed sample's
    metrics are missing values (NaN, or <NA> in the integer counts, nullable ``Int64``)."""
    import pandas as pd

    frame = pd.DataFrame.from_records([r.row for r in results])
    first = ["scenario", "sample"]
    params = [c for c in frame.columns if c.startswith("p_")]
    frame = frame.reindex(columns=first + list(METRIC_COLUMNS) + ["error"] + params)
    for column in METRIC_COLUMNS:
        frame[column] = frame[column].astype("Int64" if column in COUNT_COLUMNS else "float64")
    frame["error"] = frame["error"].fillna("").astype(str)
    return frame.astype({"scenario": "int64", "sample": "int64"})


def traces_frame(results: list[SampleResult]):
    """The down-sampled histories, long format with ``scenario`` and ``sample`` columns; the
    columns are the same when no trace was kept (every traced sample failed)."""
    import pandas as pd

    columns = ["scenario", "sample", *TRACE_COLUMNS]
    parts = [pd.DataFrame({"scenario": r.row["scenario"], "sample": r.row["sample"], **r.trace})
             for r in results if r.trace is not None]
    if not parts:
        empty = {name: pd.Series(dtype="int64" if name in ("scenario", "sample") else "float64")
                 for name in columns}
        return pd.DataFrame(empty)
    return pd.concat(parts, ignore_index=True)[columns]


def write_outputs(out: Path, results: list[SampleResult], settings: Settings, info: dict) -> dict:
    """Writes the parquet files, the summary, the figures and ``campaign.json``."""
    from . import campaign_report

    out.mkdir(parents=True, exist_ok=True)
    runs = runs_frame(results)
    traces = traces_frame(results)
    runs.to_parquet(out / "runs.parquet", index=False)
    traces.to_parquet(out / "traces.parquet", index=False)
    (out / "summary.md").write_text(campaign_report.summary_markdown(runs, settings, info))
    figures = campaign_report.write_figures(runs, traces, settings, out)
    info = dict(info, figures=[p.name for p in figures], settings=asdict(settings))
    (out / "campaign.json").write_text(json.dumps(info, indent=2) + "\n")
    return {"runs": runs, "traces": traces, "figures": figures}


# ---------------------------------------------------------------------------------------------
# Command line


def _arguments(argv):
    parser = argparse.ArgumentParser(
        prog="python -m tmf_sim.campaign",
        description="Monte-Carlo uncertainty campaign of thesis section 5.4 (6-DoF hold, "
                    "ref24 FMU) on Dask. Scenarios: " + "; ".join(
                        f"{n} {s.title}" for n, s in SCENARIOS.items())
                    + ". Scenarios 3, 4, 9, 10 need the robot arm and do not apply.")
    parser.add_argument("--fmu", required=True, help="the tmf FMU (nominal layout, e.g. ref24)")
    parser.add_argument("--scenarios", default=DEFAULT_SCENARIOS,
                        help=f"comma-separated scenario numbers (default {DEFAULT_SCENARIOS})")
    parser.add_argument("--samples", type=int, default=200, help="samples per scenario (200)")
    parser.add_argument("--seed", type=int, default=1, help="campaign seed (1)")
    parser.add_argument("--out", required=True, help="output directory")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=None,
                       help="LocalCluster worker processes (default: the machine's cores)")
    where.add_argument("--scheduler", default=None,
                       help="address of a running Dask scheduler, e.g. tcp://HOST:8786")
    parser.add_argument("--t-end", type=float, default=20.0, help="simulated time [s] (20)")
    parser.add_argument("--t-conv", type=float, default=None,
                        help="convergence time of eq. 5.7 [s]: metrics use t >= t_conv "
                             "(10, or t_end / 2 for t_end <= 10 s)")
    parser.add_argument("--allocator", default="milp_band", help="TMF allocator (milp_band)")
    parser.add_argument("--modulator", default="pwm", help="TMF modulator (pwm)")
    parser.add_argument("--chunk", type=int, default=10,
                        help="samples per Dask task, sharing one FMU instance (10)")
    parser.add_argument("--trace-sample", type=int, default=0,
                        help="sample whose time histories are kept for the figures (0)")
    parser.add_argument("--connect-timeout", type=float, default=5.0,
                        help="seconds to reach the scheduler and its first worker (5)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    return parser.parse_args(argv)


def default_t_conv(t_end: float) -> float:
    """10 s as in section 5.4.3 (of 20 s), or half the run when that is 10 s or shorter."""
    return 10.0 if t_end > 10.0 else 0.5 * t_end


def _settings(args) -> Settings:
    settings = Settings(
        scenarios=parse_scenarios(args.scenarios), samples=args.samples, seed=args.seed,
        t_end=args.t_end, t_conv=default_t_conv(args.t_end) if args.t_conv is None
        else args.t_conv, allocator=args.allocator,
        modulator=args.modulator, chunk=args.chunk, trace_sample=args.trace_sample)
    check_settings(settings)
    if args.workers is not None and args.workers < 1:
        raise CampaignError(f"--workers = {args.workers} must be at least 1")
    if not (args.connect_timeout > 0.0 and math.isfinite(args.connect_timeout)):
        raise CampaignError(f"--connect-timeout = {args.connect_timeout} must be a finite "
                            "number of seconds > 0")
    return settings


def _prepare(args):
    settings = _settings(args)
    fmu = check_fmu(args.fmu, settings)
    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise CampaignError(f"--out: cannot create '{out}': {error}") from None
    return settings, fmu, out


def main(argv=None) -> int:
    args = _arguments(argv)
    try:
        settings, fmu, out = _prepare(args)
        workers = args.workers or os.cpu_count() or 1
        client, cluster = connect(args.scheduler, workers, args.connect_timeout)
    except CampaignError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    load_before = os.getloadavg()
    started = time.perf_counter()
    try:
        n_workers = len(client.scheduler_info()["workers"])
        results = execute(client, fmu, settings, progress=not args.no_progress)
    except Exception as error:  # noqa: BLE001 - a lost worker or connection, reported plainly
        print(f"error: the campaign failed on the cluster: {type(error).__name__}: {error}",
              file=sys.stderr)
        return 1
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    wall = time.perf_counter() - started
    info = {
        "wall_time_s": wall,
        "workers": n_workers,
        "scheduler": args.scheduler or "LocalCluster",
        "fmu": str(args.fmu),
        "fmu_sha256": hashlib.sha256(fmu).hexdigest(),
        "load_average_before": load_before,
        "load_average_after": os.getloadavg(),
        "host": platform.node(),
        "cpu_count": os.cpu_count(),
    }
    write_outputs(out, results, settings, info)
    failed = [r.row for r in results if r.row.get("error")]
    print(f"{len(results)} samples of scenarios {', '.join(map(str, settings.scenarios))} in "
          f"{wall:.1f} s on {n_workers} worker(s); results in {out}/")
    if failed:
        first = failed[0]
        print(f"error: {len(failed)} sample(s) failed, e.g. scenario {first['scenario']} "
              f"sample {first['sample']}: {first['error']}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
