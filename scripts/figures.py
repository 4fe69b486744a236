#!/usr/bin/env python3
"""Figures and the allocator table of the closed-loop documentation (docs/closed_loop.md).

    PYTHONPATH=python .venv/bin/python scripts/figures.py --out docs/img

Builds the ``line2`` and ``ref24`` FMUs under ``out/`` when they are missing, then writes:

- ``d_control_c10.png``, ``d_control_c5.png``, ``d_control_c1.png``: D-control with the simple
  assignment for every f_ctrl of section 4.1.3 (Figs. 4.3-4.5), eq. 4.3 dotted, eq. 4.13 dashed;
- ``d_control_counter_c10.png``: the same with counter-thrust (Fig. 4.7 right), eq. 4.18 dashed;
- ``pd_limit_cycle.png``: PD position hold with K_p from eq. 4.43 (Fig. 4.11 style);
- ``pd_contouring.png``: PD trajectory following for two K_p (Figs. 4.10, 4.15-4.16);
- ``pwpf_d_control.png``: D-control through the PWPF (section 4.3.1);
- ``hold_*.png``: the 6-DoF hold of the quick-start demo;
- ``allocators.md``: the 6-DoF hold for every allocator (printed as well).

``--skip-table`` leaves out the allocator runs (about 11 x 15 s with a debug FMU).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "python"))

from tmf_sim import bounds, figures  # noqa: E402
from tmf_sim.build import ensure_fmu  # noqa: E402
from tmf_sim.controllers import Trajectory  # noqa: E402
from tmf_sim.demo import allocator_table, table_markdown  # noqa: E402
from tmf_sim.scenarios import (  # noqa: E402
    C_SAMP_GRID,
    F_CTRL_GRID,
    F_PWM,
    LINE_MASS,
    LINE_V0,
    DControlCase,
    HoldCase,
    fmu_factory,
    hold_bounds,
    run_d_control,
    run_pd,
    run_pd_hold,
    run_pose_hold,
    run_pwpf_d_control,
)

DV_MIB = bounds.dv_mib(10.0, 0.015, LINE_MASS)
DV_PWM = bounds.dv_pwm(10.0, F_PWM, LINE_MASS)


def d_control_figures(factory, out: Path) -> None:
    for c_samp in C_SAMP_GRID:
        runs = {f: run_d_control(factory, DControlCase(f, c_samp, "lp"), 1.0 / f) for f in F_CTRL_GRID}
        figures.d_control_curves(
            runs, out / f"d_control_c{c_samp:g}.png",
            f"D-control, simple assignment (lp), c_samp = {c_samp:g}",
            LINE_V0, LINE_MASS, c_samp, bounds.v_final_simple(c_samp, DV_MIB))
    counter_f = [f for f in F_CTRL_GRID if f <= 1.0 / (2 * 0.015) * (1 + 1e-9)]  # eq. 4.16
    runs = {f: run_d_control(factory, DControlCase(f, 10.0, "lp_counter"), 1.0 / f) for f in counter_f}
    figures.d_control_curves(
        runs, out / "d_control_counter_c10.png",
        "D-control, counter-thrust (lp_counter), c_samp = 10",
        LINE_V0, LINE_MASS, 10.0, bounds.v_final_counter(10.0, DV_PWM))


def pd_figures(factory, out: Path) -> None:
    f_ctrl, width = F_CTRL_GRID[2], 2e-3
    k_p = bounds.k_p_for_limit_cycle_width(width, LINE_MASS, bounds.u_dead(f_ctrl, 0.015, 10.0), DV_MIB)
    record = run_pd_hold(factory, f_ctrl, k_p, 150.0, v0_fraction=0.75)
    figures.limit_cycle(record, out / "pd_limit_cycle.png", x_d=1.0, width_predicted=width)
    trajectory = Trajectory(x_hold=0.0).then_move(0.0, 1.0, 10.0)
    runs = {}
    for k_p in (50.0, 500.0):
        record = run_pd(factory, f_ctrl, k_p, trajectory, duration=20.0)
        runs[k_p] = (record, trajectory.positions(record.t))
    figures.contouring_error(runs, out / "pd_contouring.png")


def pwpf_figure(factory, out: Path) -> None:
    runs = {f: run_pwpf_d_control(factory, f, c_fac=1.0, duration=60.0, master_step=1.0 / f)
            for f in F_CTRL_GRID[:4]}
    figures.d_control_curves(runs, out / "pwpf_d_control.png",
                             "D-control through the PWPF, r_min from eq. 4.50 (c_fac = 1)",
                             LINE_V0, LINE_MASS, 10.0, DV_MIB)


def hold_figures(factory, out: Path) -> None:
    case = HoldCase()
    record = run_pose_hold(factory, case)
    limits = hold_bounds(case)
    figures.firing_timeline(record, out / "hold_firing_timeline.png")
    figures.wrench_tracking(record, out / "hold_wrench.png")
    figures.velocity_and_rate(record, out / "hold_velocity_rate.png", limits["dv_min"], limits["domega_min"])
    figures.position_error(record, out / "hold_position.png", limits["position_bound"])
    figures.cumulative_fuel({case.allocator: record}, out / "hold_fuel.png")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", default="docs/img")
    parser.add_argument("--line2-fmu", default="out/tmf_line2.fmu")
    parser.add_argument("--ref24-fmu", default="out/tmf_ref24.fmu")
    parser.add_argument("--skip-table", action="store_true")
    args = parser.parse_args(argv)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    line2 = fmu_factory(ensure_fmu(args.line2_fmu, layout="line2"))
    ref24_path = ensure_fmu(args.ref24_fmu, layout="ref24")
    d_control_figures(line2, out)
    pd_figures(line2, out)
    pwpf_figure(line2, out)
    hold_figures(fmu_factory(ref24_path), out)
    if not args.skip_table:
        table = table_markdown(allocator_table(ref24_path, HoldCase().duration))
        (out / "allocators.md").write_text(table + "\n")
        print(table)
    print(f"figures written to {out}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
