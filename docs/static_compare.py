"""Cell-by-cell comparison of `tmf sweep --json` results with the thesis' tables
(tests/data/thesis_tables.json, made by docs/thesis_tables_extract.py). Usage:

    python3 docs/static_compare.py --scenario 2 out/s2_fast.json out/s2_milp.json \
        [--exceptions tests/data/thesis_exceptions.json] [--before] [--list] [--json out.json]

Several JSON files of one scenario are merged (e.g. fast methods and MILP rows run apart).

A cell deviates when the difference exceeds all of
- 3 standard errors of the difference (`--sigmas`; tests/static_comparison.rs uses 4.5 so that
  noise alone over its ~2,000 compared cells sets off no failure): the tmf cell's standard error (std / sqrt(N), the
  delta-method error for the relative errors and for standard deviations) times
  sqrt(1 + N / N_thesis), i.e. the thesis' sample (6,000 in scenario 2, 160,000 in 3 and 4) is
  assumed to have the same spread;
- 2 % of the thesis' value;
- half a unit of the thesis' last printed digit (its rounding).
Computation times are not compared (MATLAB vs Rust), nor cells where either side is not finite
(the thesis' `Inf` relative errors, tmf's NaN where no component is commanded).

`--before` uses tmf's definitions before issue 9 item 13 (mean thrust of actuated thrusters over
firing samples only; Tables B.14/B.28/B.42 against the count before the dead-zone cut) to show
what the definitional fixes change. `--exceptions` marks the listed cells and reports listed
entries none of whose cells deviates.
"""
import argparse
import json
import math
from collections import defaultdict

ROOT_TABLES = "tests/data/thesis_tables.json"
BEFORE_FIELDS = {"mean_actuated_thrust": "mean_actuated_thrust_firing_only",
                 "actuated_thrusters@appendix": "assigned_thrusters"}


def load_cells(paths):
    cells = {}
    for path in paths:
        result = json.load(open(path))
        f_ctrl = sorted({c["f_ctrl"] for c in result["cells"]})
        f_pwm = sorted({c["f_pwm"] for c in result["cells"]})
        for c in result["cells"]:
            column = 2 * thesis_column(c["f_ctrl"]) + (1 if c["f_pwm"] > 1000 else 0)
            cells[(c["label"], column)] = c
        del f_ctrl, f_pwm
    return cells


def thesis_column(f_ctrl):
    """Index 0-3 of a control frequency among 1/(60, 20, 10, 5 t_mib)."""
    for index, f in enumerate([1.11, 3.33, 6.67, 13.33]):
        if abs(f_ctrl - f) < 0.01:
            return index
    raise ValueError(f"f_ctrl {f_ctrl} is not one of the thesis' control frequencies")


def ours(cell, table, before):
    """(value, standard error) of the tmf cell for a thesis table."""
    field = table["field"]
    if before:
        if field == "mean_actuated_thrust":
            field = BEFORE_FIELDS[field]
        elif field == "actuated_thrusters" and table["scenario"] > 1:
            field = BEFORE_FIELDS["actuated_thrusters@appendix"]
    n = cell["samples"]
    value = cell[field]
    if table["statistic"] == "mean":
        if before and field == "mean_actuated_thrust_firing_only":
            # the firing-only mean had its own sample; its std over those samples is stored
            return value["mean"], value["std"] / math.sqrt(n)
        return value["mean"], value["std"] / math.sqrt(n)
    if table["statistic"] == "std":
        return value["std"], value.get("std_se", value["std"] / math.sqrt(2 * n))
    se = cell.get(field.replace("_pct", "_se_pct"), float("nan"))
    return value, se


def compare(scenario, cells, before=False, exceptions=(), sigmas=3.0, rows=None):
    tables = json.load(open(ROOT_TABLES))
    n_thesis = tables["thesis_samples"][str(scenario)]
    listed = {}
    for entry in exceptions:
        if entry["scenario"] != scenario:
            continue
        for label in entry["rows"]:
            for column in entry["columns"]:
                listed[(entry["table"], label, column)] = entry["id"]
    out = []
    for number, table in tables["tables"].items():
        if table["scenario"] != scenario or table["field"] == "solve_ms_median":
            continue
        half_digit = 0.5 * 10 ** -table["decimals"]
        for label, values in table["rows"].items():
            for column, theirs in enumerate(values):
                cell = cells.get((label, column))
                if cell is None or (rows and label not in rows):
                    continue
                value, se = ours(cell, table, before)
                record = {"table": number, "label": label, "column": column,
                          "field": table["field"], "thesis": theirs, "tmf": value, "se": se,
                          "exception": listed.get((number, label, column))}
                if theirs is None or value is None or not math.isfinite(value):
                    record["status"] = "not comparable"
                else:
                    n = cell["samples"]
                    se_diff = se * math.sqrt(1 + n / n_thesis) if math.isfinite(se) else 0.0
                    diff = abs(value - theirs)
                    record["sigmas"] = diff / se_diff if se_diff > 0 else (math.inf if diff > 0 else 0.0)
                    deviates = diff > sigmas * se_diff and diff > 0.02 * abs(theirs) and diff > half_digit
                    record["status"] = "deviates" if deviates else "agrees"
                out.append(record)
    return out


def summary(records):
    counts = defaultdict(int)
    for r in records:
        counts[r["status"]] += 1
        if r["status"] == "deviates":
            counts["deviates, listed" if r["exception"] else "deviates, unlisted"] += 1
    return dict(counts)


def column_name(column):
    return f"{[1.11, 3.33, 6.67, 13.33][column // 2]} Hz/{['333', '33.3k'][column % 2]}"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--scenario", type=int, required=True)
    parser.add_argument("results", nargs="+")
    parser.add_argument("--exceptions")
    parser.add_argument("--before", action="store_true")
    parser.add_argument("--list", action="store_true", help="print every deviating cell")
    parser.add_argument("--json")
    parser.add_argument("--sigmas", type=float, default=3.0,
                        help="standard errors a deviation must exceed (the test uses 4.5)")
    parser.add_argument("--rows", nargs="*", help="compare only these rows")
    args = parser.parse_args()
    exceptions = json.load(open(args.exceptions))["exceptions"] if args.exceptions else []
    cells = load_cells(args.results)
    records = compare(args.scenario, cells, args.before, exceptions, args.sigmas, args.rows)
    n = next(iter(cells.values()))["samples"]
    print(f"scenario {args.scenario}, N = {n}, rows {sorted({k[0] for k in cells})}, "
          f"{'definitions before item 13' if args.before else 'current definitions'}: "
          f"{summary(records)}")
    groups = defaultdict(list)
    for r in records:
        if r["status"] == "deviates":
            groups[(r["table"], r["label"])].append(r)
    if args.list:
        for (table, label), rs in sorted(groups.items()):
            tag = rs[0]["exception"] or "UNLISTED"
            cells_text = "; ".join(f"{column_name(r['column'])}: {r['tmf']:.3f} vs {r['thesis']:g} "
                                   f"({r['sigmas']:.1f} SE)" for r in rs)
            print(f"  {table} {label} [{tag}] {cells_text}")
    if exceptions:
        for entry in exceptions:
            if entry["scenario"] != args.scenario:
                continue
            mine = [r for r in records if r["exception"] == entry["id"]]
            if mine and not any(r["status"] == "deviates" for r in mine):
                print(f"  exception {entry['id']} no longer deviates")
    if args.json:
        json.dump(records, open(args.json, "w"), indent=1)


if __name__ == "__main__":
    main()
