"""Quick-start demo: the section 5.3-style 6-DoF hold with the ``ref24`` FMU.

    PYTHONPATH=python .venv/bin/python -m tmf_sim.demo --fmu out/tmf_ref24.fmu --out out/demo

A 300 kg homogeneous cube of side 1 m (inertia 50 kg m^2 about every axis) starts with
v = [2, 0, 2] mm/s and omega = [0, 2, 0] deg/s; a pose-hold controller (chapter-4 tuning,
c_samp = 4) commands the TMF at 3.33 Hz, which allocates with MILP2 (``milp_band``) and
modulates with PWM at 333.3 Hz. The FMU is built first if the file does not exist. Prints a
summary with the section 5.3 checks and writes PNG figures (thruster firing timeline,
commanded vs applied wrench, velocity/rate decay, position error, cumulative fuel), the
summary as JSON and the whole record as ``record.npz``. ``--all-allocators`` repeats the run
for every allocation method and prints (and writes) the comparison table.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from fmpy.fmi1 import FMICallException

from . import figures
from .actuators import FmuActuator, FmuError
from .build import BuildError, ensure_fmu
from .layout import LayoutError
from .scenarios import (
    HoldCase,
    fmu_factory,
    hold_bounds,
    hold_summary,
    hold_verdicts,
    run_pose_hold,
)

ALLOCATORS = ("pinv", "pinv_shift", "pinv_double", "ipi", "lp", "lp_round", "lp_counter",
              "milp", "milp_band", "milp_tol", "qp")
MODULATORS = ("ideal", "bang_bang", "pwm", "pwpf", "sigma_delta")
LAYOUT = "ref24"  # the hold's bounds (hold_bounds) are derived for this layout


class DemoError(Exception):
    """A problem with the arguments or the FMU; the message says what to fix."""


def _arguments(argv):
    parser = argparse.ArgumentParser(prog="python -m tmf_sim.demo", description=__doc__.split("\n")[0])
    parser.add_argument("--fmu", default="out/tmf_ref24.fmu",
                        help="ref24 FMU, built if missing (default out/tmf_ref24.fmu)")
    parser.add_argument("--out", default="out/demo",
                        help="directory for figures and data (default out/demo)")
    parser.add_argument("--allocator", default="milp_band", choices=ALLOCATORS,
                        help="allocation method (default milp_band; thr_force_mapping ignores "
                             "the force command and cannot hold a position)")
    parser.add_argument("--modulator", default="pwm", choices=MODULATORS,
                        help="modulator (default pwm)")
    parser.add_argument("--duration", type=float, default=40.0,
                        help="simulated time [s] (default 40)")
    parser.add_argument("--master-step", type=float, default=None,
                        help="communication step [s] (default 1/f_pwm)")
    parser.add_argument("--all-allocators", action="store_true",
                        help="also run every allocator and print the comparison table")
    return parser.parse_args(argv)


def _print_summary(case: HoldCase, summary: dict, limits: dict, verdicts: dict, elapsed: float):
    inertia = case.inertia()[0, 0]
    print("tmf 6-DoF hold (thesis section 5.3 style), layout ref24")
    print(f"  body: {case.mass:g} kg cube of side {case.side:g} m, inertia {inertia:g} kg m^2 per axis")
    print(f"  v(0) = {[v * 1e3 for v in case.v0]} mm/s, omega(0) = {list(case.omega0_deg)} deg/s")
    print(f"  TMF: {case.allocator} + {case.modulator}, f_ctrl = {case.f_ctrl:.2f} Hz, "
          f"f_pwm = {case.f_pwm:.1f} Hz, u_max = 10 N, t_mib = 15 ms")
    print(f"  simulated {case.duration:g} s in {elapsed:.1f} s wall time")
    print("results:")
    print(f"  fuel                      {summary['fuel']:.3f} N s")
    print(f"  valve openings            {summary['valve_openings']}")
    print(f"  shortest pulse            {summary['shortest_pulse'] * 1e3:.1f} ms")
    print(f"  final position error      {summary['final_position_error'] * 1e3:.3f} mm "
          f"(max {summary['max_position_error'] * 1e3:.3f} mm; per-axis bound "
          f"{max(limits['position_bound']) * 1e3:.2f} mm)")
    print(f"  final attitude error      {summary['final_attitude_error_deg']:.3f} deg")
    print(f"  final speed / rate        {summary['final_speed'] * 1e3:.3f} mm/s / "
          f"{summary['final_rate_deg']:.4f} deg/s")
    print(f"  |p| / |p0|, |H| / |H0|    {summary['linear_momentum_ratio']:.3f} / "
          f"{summary['angular_momentum_ratio']:.3f} (at the end)")
    print(f"  mean allocation time      {summary['solve_time_us_mean']:.0f} us (FMU solve_time_us)")
    print("checks:")
    for name, ok in verdicts.items():
        print(f"  [{'ok' if ok else 'FAIL'}] {name}")
    if case.duration < 30.0:
        print(f"  (the two checks of the hold after 30 s need a run of at least 30 s, "
              f"this one is {case.duration:g} s)")


def allocator_table(fmu: Path, duration: float, master_step=None) -> list[dict]:
    """The same hold for every allocator: one summary row each."""
    rows = []
    for allocator in ALLOCATORS:
        case = HoldCase(allocator=allocator, duration=duration)
        record = run_pose_hold(fmu_factory(fmu), case, master_step)
        row = hold_summary(record, case)
        verdicts = hold_verdicts(record, case)
        row["checks passed"] = sum(verdicts.values())
        row["checks"] = len(verdicts)  # 4 in a run shorter than the 30 s of the hold checks
        rows.append(row)
    return rows


def table_markdown(rows: list[dict]) -> str:
    """Markdown table of :func:`allocator_table` rows."""
    checks = max((r.get("checks", 6) for r in rows), default=6)
    lines = [
        "| allocator | fuel [N s] | final pos. error [mm] | max pos. error [mm] | final att. error [deg] "
        f"| final speed [mm/s] | final rate [deg/s] | valve openings | checks passed (of {checks}) |",
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r['allocator']} | {r['fuel']:.2f} | {r['final_position_error'] * 1e3:.2f} "
            f"| {r['max_position_error'] * 1e3:.2f} | {r['final_attitude_error_deg']:.3f} "
            f"| {r['final_speed'] * 1e3:.3f} | {r['final_rate_deg']:.4f} | {r['valve_openings']} "
            f"| {r['checks passed']} |")
    return "\n".join(lines)


def _check_times(args) -> None:
    if not (args.duration > 0.0 and math.isfinite(args.duration)):
        raise DemoError(f"--duration = {args.duration} must be a finite time > 0 s")
    step = args.master_step
    if step is not None and not (step > 0.0 and math.isfinite(step)):
        raise DemoError(f"--master-step = {step} must be a finite time > 0 s")


def _prepare(args, case: HoldCase) -> tuple[Path, Path]:
    """Checks the arguments, builds the FMU if it is missing, checks that it is a ``ref24``
    FMI 2.0 FMU and creates the output directory."""
    _check_times(args)
    try:
        fmu = ensure_fmu(args.fmu, layout=LAYOUT)
        if not fmu.is_file():
            raise DemoError(f"--fmu: '{fmu}' is not a file")
        with FmuActuator(fmu, case.config()) as actuator:
            layout = actuator.layout
            actuator.start()  # loads the binary and applies the parameters once
    except (FmuError, FMICallException, BuildError, LayoutError, OSError) as error:
        raise DemoError(f"--fmu: '{args.fmu}' cannot be used: {error}") from None
    if layout.name != LAYOUT:
        raise DemoError(f"--fmu: '{fmu}' is an FMU of layout '{layout.name}'; the demo is the "
                        f"section 5.3 hold of '{LAYOUT}', whose bounds it checks (build it with "
                        f"`tmf fmu --layout {LAYOUT} --output FILE`)")
    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise DemoError(f"--out: cannot create '{out}': {error}") from None
    return fmu, out


def main(argv=None) -> int:
    args = _arguments(argv)
    case = HoldCase(allocator=args.allocator, modulator=args.modulator, duration=args.duration)
    try:
        fmu, out = _prepare(args, case)
    except DemoError as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    started = time.perf_counter()
    record = run_pose_hold(fmu_factory(fmu), case, args.master_step)
    elapsed = time.perf_counter() - started
    summary, limits = hold_summary(record, case), hold_bounds(case)
    verdicts = hold_verdicts(record, case)
    _print_summary(case, summary, limits, verdicts, elapsed)
    figures.firing_timeline(record, out / "firing_timeline.png")
    figures.wrench_tracking(record, out / "wrench.png")
    figures.velocity_and_rate(record, out / "velocity_rate.png", limits["dv_min"], limits["domega_min"])
    figures.position_error(record, out / "position.png", limits["position_bound"])
    figures.cumulative_fuel({case.allocator: record}, out / "fuel.png")
    record.save(out / "record.npz")
    clean = {k: (v if not isinstance(v, float) or math.isfinite(v) else None) for k, v in summary.items()}
    (out / "summary.json").write_text(json.dumps({"summary": clean, "checks": verdicts}, indent=2))
    print(f"figures and data written to {out}/")
    if args.all_allocators:
        table = table_markdown(allocator_table(fmu, args.duration, args.master_step))
        (out / "allocators.md").write_text(table + "\n")
        print(table)
    return 0 if all(verdicts.values()) else 1


if __name__ == "__main__":
    sys.exit(main())
