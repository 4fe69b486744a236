"""Summary table and figures of a Monte-Carlo campaign (:mod:`tmf_sim.campaign`).

- :func:`summary_markdown`: per scenario the mean, standard deviation, minimum and maximum of
  every metric of ``runs.parquet``, and one overview table of the main metrics;
- :func:`write_figures`: PNGs in the style of thesis Figures 5.7 (position error), 5.8
  (attitude error), 5.10 (centre-of-mass error), 5.11 (angular momentum) and 5.12 (fuel):
  histograms of the eq. 5.7 minima and maxima with 25 bins per scenario (each scenario spans
  its own range, as in the thesis), baseline included, and time histories of one sample per
  scenario. Colours follow the thesis: baseline blue, 1 red, 5 green, 6 orange, 11 purple.
"""

from __future__ import annotations

import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .uncertainty import SCENARIOS  # noqa: E402

BINS = 25
COLORS = {0: "tab:blue", 1: "tab:red", 5: "tab:green", 6: "tab:orange", 11: "tab:purple",
          2: "tab:brown", 7: "tab:pink", 8: "tab:gray", 12: "tab:olive", 13: "tab:cyan"}

METRICS = {
    "fuel": "fuel (commanded) [N s]",
    "fuel_delivered": "fuel delivered [N s]",
    "valve_openings": "valve openings",
    "misfires": "misfires",
    **{f"{kind}_{ext}_{a}_{unit}": f"{label} {ext} {a} [{unit}]"
       for kind, label, unit in (("pos_err", "position error", "mm"),
                                 ("att_err", "attitude error", "deg"),
                                 ("com_err", "CoM error", "mm"))
       for a in "xyz" for ext in ("min", "max")},
    "final_speed_mm_s": "final speed [mm/s]",
    "final_rate_deg_s": "final rate [deg/s]",
    "peak_h_Nms": "peak angular momentum [N m s]",
}

OVERVIEW = ("fuel", "valve_openings", "pos_err_max_x_mm", "att_err_max_y_deg", "com_err_max_x_mm",
            "peak_h_Nms", "final_speed_mm_s")


def _color(number: int) -> str:
    return COLORS.get(number, f"C{number % 10}")


def _label(number: int) -> str:
    return f"{number}: {SCENARIOS[number].title}" if number in SCENARIOS else str(number)


def _fmt(value: float) -> str:
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "–"
    if value != 0.0 and (abs(value) >= 1e4 or abs(value) < 1e-3):
        return f"{value:.3e}"
    return f"{value:.4g}"


def summary_markdown(runs, settings, info: dict) -> str:
    """The campaign summary as markdown."""
    ok = runs[runs["error"] == ""] if "error" in runs else runs
    lines = [
        "# Monte-Carlo campaign (thesis section 5.4)",
        "",
        f"Scenarios {', '.join(map(str, settings.scenarios))}, {settings.samples} samples each, "
        f"seed {settings.seed}, t_end {settings.t_end:g} s, metrics after t_conv "
        f"{settings.t_conv:g} s (eq. 5.7), allocator {settings.allocator}, modulator "
        f"{settings.modulator}. Wall time {info.get('wall_time_s', float('nan')):.1f} s on "
        f"{info.get('workers', '?')} worker(s) ({info.get('scheduler', '?')}).",
        "",
        "## Overview (mean, with min - max in brackets)",
        "",
        "| scenario | " + " | ".join(METRICS[m] for m in OVERVIEW) + " |",
        "|---|" + "---:|" * len(OVERVIEW),
    ]
    for number in settings.scenarios:
        part = ok[ok["scenario"] == number]
        cells = [f"{_fmt(part[m].mean())} ({_fmt(part[m].min())} - {_fmt(part[m].max())})"
                 if m in part and len(part) else "–" for m in OVERVIEW]
        lines.append(f"| {_label(number)} | " + " | ".join(cells) + " |")
    failed = len(runs) - len(ok)
    if failed:
        lines += ["", f"**{failed} sample(s) failed**; see the `error` column of runs.parquet."]
    for number in settings.scenarios:
        part = ok[ok["scenario"] == number]
        lines += ["", f"## Scenario {_label(number)} ({len(part)} samples)", "",
                  "| metric | mean | std | min | max |", "|---|---:|---:|---:|---:|"]
        for column, label in METRICS.items():
            if column not in part or part[column].isna().all():
                continue
            values = part[column].astype(float)
            std = values.std(ddof=1) if len(values) > 1 else float("nan")
            lines.append(f"| {label} | {_fmt(values.mean())} | {_fmt(std)} | "
                         f"{_fmt(values.min())} | {_fmt(values.max())} |")
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------------------------
# Figures


def _histogram(ax, values: np.ndarray, number: int) -> None:
    values = values[np.isfinite(values)]
    if len(values) == 0:
        return
    color, label = _color(number), _label(number)
    if np.ptp(values) == 0.0:  # every sample alike (the baseline): one bar
        ax.vlines(values[0], 0, len(values), color=color, lw=2, label=label)
        return
    ax.hist(values, bins=BINS, histtype="step", lw=1.4, color=color, label=label)


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _min_max_histograms(runs, settings, kind: str, unit: str, title: str, path: Path,
                        scenarios=None) -> Path:
    fig, axes = plt.subplots(2, 3, figsize=(13, 6.5))
    for row, ext in enumerate(("min", "max")):
        for col, axis in enumerate("xyz"):
            ax = axes[row, col]
            for number in scenarios or settings.scenarios:
                part = runs[(runs["scenario"] == number) & (runs["error"] == "")]
                column = f"{kind}_{ext}_{axis}_{unit}"
                if column in part:
                    _histogram(ax, part[column].to_numpy(dtype=float), number)
            ax.set_xlabel(f"e_{ext},{axis} [{unit}]")
            ax.set_ylabel("samples")
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(f"{title}: {settings.samples} samples per scenario, t >= {settings.t_conv:g} s "
                 f"(eq. 5.7), {BINS} bins per scenario")
    return _save(fig, path)


def _time_and_histogram(runs, traces, settings, trace_column: str, metric: str, ylabel: str,
                        title: str, path: Path) -> Path:
    fig, (left, right) = plt.subplots(1, 2, figsize=(13, 4.2),
                                      gridspec_kw={"width_ratios": [3, 2]})
    for number in settings.scenarios:
        part = traces[traces["scenario"] == number] if len(traces) else traces
        if len(part):
            left.plot(part["t"], part[trace_column], color=_color(number), lw=1,
                      label=_label(number))
        samples = runs[(runs["scenario"] == number) & (runs["error"] == "")]
        if metric in samples:
            _histogram(right, samples[metric].to_numpy(dtype=float), number)
    left.axvline(settings.t_conv, color="k", ls=":", lw=1)
    left.set_xlabel("time [s]")
    left.set_ylabel(ylabel)
    left.set_title(f"sample {settings.trace_sample} of each scenario")
    left.legend(fontsize=7)
    right.set_xlabel(METRICS.get(metric, metric))
    right.set_ylabel("samples")
    right.set_title(f"all samples ({BINS} bins per scenario)")
    for ax in (left, right):
        ax.grid(alpha=0.3)
    fig.suptitle(title)
    return _save(fig, path)


def write_figures(runs, traces, settings, out: Path) -> list[Path]:
    """All campaign figures as PNG files in ``out``."""
    out = Path(out)
    return [
        _min_max_histograms(runs, settings, "pos_err", "mm",
                            "Position error of the held body (cf. Fig. 5.7)",
                            out / "fig_position_error.png"),
        _min_max_histograms(runs, settings, "att_err", "deg",
                            "Attitude error of the held body (cf. Fig. 5.8)",
                            out / "fig_attitude_error.png"),
        _min_max_histograms(runs, settings, "com_err", "mm",
                            "Position error of the true centre of mass (cf. Fig. 5.10)",
                            out / "fig_com_error.png"),
        _time_and_histogram(runs, traces, settings, "h_norm", "peak_h_Nms",
                            "|H| [N m s]", "Angular momentum about the centre of mass "
                            "(cf. Fig. 5.11)", out / "fig_angular_momentum.png"),
        _time_and_histogram(runs, traces, settings, "fuel", "fuel", "fuel [N s]",
                            "Accumulated fuel (cf. Fig. 5.12)", out / "fig_fuel.png"),
    ]
