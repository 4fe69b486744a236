"""Extracts the thesis' static-comparison tables (section 2.5, Tables 2.1-2.12 for scenario 1,
appendix B Tables B.1-B.44 for scenarios 1-4) from the seed text into a machine-readable JSON
file, so the comparison in docs/static_comparison.md and tests/static_comparison.rs starts from a
reproducible transcription. Usage:

    python3 docs/thesis_tables_extract.py /work/shared/seeds/001_aa691f98e4033f68.txt \
        tests/data/thesis_tables.json

In the seed text every table is a block of tab-separated lines: a header with f_ctrl, one with
f_pwm, then one line per method (label and eight numbers), followed by the caption line
"Table X.Y: Scenario N: ...". The script reads each caption, takes the method lines just above
it, and maps the caption to the field of `tmf sweep --json` it corresponds to (see METRICS).
Transcription notes (kept in the JSON as `notes`):
- Tables 2.5, 2.10, B.11, B.12 and B.15 label the last row `IPI2`; it is the IPI row (the list of section
  2.5.1 has no IPI2, and the row repeats PI2's numbers as IPI does everywhere in scenario 2).
- Table B.37 (scenario 4) is the standard deviation of the *torque* error after modulation,
  where Tables 2.5, B.9 and B.23 give the force error's.
- Sample counts (section 2.5.3, appendix B): scenario 1 150,000 drawn; scenario 2 6,000;
  scenarios 3 and 4 "over 160,000" points of an icosahedron triangulation of the sphere.
"""
import json
import math
import re
import sys

LABELS = ["LP1", "LP2", "LP3", "MILP1", "MILP2", "MILP3", "QP1", "QP2", "PI1", "PI2", "IPI"]
F_CTRL = [1.11, 1.11, 3.33, 3.33, 6.67, 6.67, 13.33, 13.33]
F_PWM = [333.3, 33333.3] * 4

# (caption pattern, sweep JSON field, statistic) in the order tried; the first match wins.
METRICS = [
    (r"standard deviation of sum of absolute force errors", "force_error_modulated", "std"),
    (r"standard deviation of sum of absolute torque errors", "torque_error_modulated", "std"),
    (r"absolute force errors after assignment", "force_error_assigned", "mean"),
    (r"absolute force errors after modulation", "force_error_modulated", "mean"),
    (r"absolute torque errors after assignment", "torque_error_assigned", "mean"),
    (r"absolute torque errors after modulation", "torque_error_modulated", "mean"),
    (r"relative (average )?force errors", "relative_force_error_pct", "value"),
    (r"relative torque errors", "relative_torque_error_pct", "value"),
    (r"corrected thrust", "corrected_thrust", "mean"),
    (r"overacted forces", "overactuated_force", "mean"),
    (r"overacted torques", "overactuated_torque", "mean"),
    (r"fuel consumption", "fuel", "mean"),
    # Scenario 1's Table 2.10 counts assignments before the dead-zone cut (LP1: 9.86 in every
    # column); the appendix's "assigned" Tables B.14, B.28, B.42 fall with f_ctrl for LP1
    # (B.14: 4.19, 1.64, 0.07, 0.00), whose assignment (eq. 2.12) does not depend on f_ctrl, and
    # drop for MILP2 at 333 Hz only: they count after the cut, i.e. Table 2.11's measure.
    (r"scenario [234]: (average )?number of assigned thrusters", "actuated_thrusters", "mean"),
    (r"number of assigned thrusters", "assigned_thrusters", "mean"),
    (r"number of actuated thrusters", "actuated_thrusters", "mean"),
    (r"assigned thrust of actuated thrusters", "mean_actuated_thrust", "mean"),
    (r"computation time", "solve_ms_median", "value"),
]

SAMPLES = {1: 150000, 2: 6000, 3: 160000, 4: 160000}

CAPTION = re.compile(r"^Table ([2B]\.\d+): Scenario (\d): (.*)$")


def metric_of(caption):
    for pattern, field, statistic in METRICS:
        if re.search(pattern, caption, re.IGNORECASE):
            return field, statistic
    raise ValueError(f"no metric for caption {caption!r}")


def number_or_none(text):
    """A table entry; the thesis' `Inf` (division by a zero command, see notes) becomes null."""
    value = float(text)
    return value if math.isfinite(value) else None


def rows_above(lines, index):
    """The method rows of the block ending just above line `index`."""
    rows = {}
    decimals = 0
    k = index - 1
    while k >= 0 and not lines[k].strip():
        k -= 1
    while k >= 0 and lines[k].strip() and not lines[k].startswith("$f_"):
        parts = lines[k].rstrip("\n").split("\t")
        label = "IPI" if parts[0] == "IPI2" else parts[0]
        if label not in LABELS or len(parts) != 9:
            raise ValueError(f"line {k + 1}: unexpected table row {lines[k]!r}")
        rows[label] = [number_or_none(x) for x in parts[1:]]
        decimals = max(decimals, max(len(x.split(".")[1]) if "." in x else 0 for x in parts[1:]))
        k -= 1
    if sorted(rows) != sorted(LABELS):
        raise ValueError(f"line {index + 1}: rows {sorted(rows)}")
    return {label: rows[label] for label in LABELS}, decimals


def extract(text):
    lines = text.splitlines()
    tables = {}
    for index, line in enumerate(lines):
        match = CAPTION.match(line.strip())
        if not match:
            continue
        number, scenario, caption = match.group(1), int(match.group(2)), match.group(3)
        field, statistic = metric_of(line.strip())
        tables[number] = {
            "scenario": scenario,
            "caption": caption,
            "source_line": index + 1,
            "field": field,
            "statistic": statistic,
        }
        tables[number]["rows"], tables[number]["decimals"] = rows_above(lines, index)
    return tables


def main(seed_path, out_path):
    tables = extract(open(seed_path, encoding="utf-8").read())
    document = {
        "source": "master's thesis, seed 001_aa691f98e4033f68.txt, Tables 2.1-2.12 and B.1-B.44",
        "columns": {"f_ctrl_hz": F_CTRL, "f_pwm_hz": F_PWM},
        "thesis_samples": SAMPLES,
        "notes": [
            "Tables 2.5, 2.10, B.11, B.12, B.15 label the IPI row 'IPI2'; stored as IPI.",
            "Table B.37 is the standard deviation of the torque error after modulation.",
            "Tables B.14, B.28, B.42 ('assigned thrusters') count after the dead-zone cut: "
            "compared with actuated_thrusters (see METRICS in docs/thesis_tables_extract.py).",
            "Inf entries (relative errors, Tables B.21, B.22, B.35, B.36) are stored as null: the "
            "thesis averages |e_j|/|T_j| over all components, so an error on a component "
            "commanded exactly 0 gives Inf (its icosahedron points have exact zeros); tmf "
            "averages over non-zero commands only.",
            "Computation times (Tables 2.12, B.16, B.30, B.44) are MATLAB times, not compared.",
        ],
        "tables": tables,
    }
    with open(out_path, "w", encoding="utf-8") as out:
        json.dump(document, out, indent=1)
        out.write("\n")
    counts = {}
    for table in tables.values():
        counts[table["scenario"]] = counts.get(table["scenario"], 0) + 1
    print(f"{len(tables)} tables ({counts}) -> {out_path}")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
