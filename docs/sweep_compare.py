"""Side-by-side table of a `tmf sweep --json` result and the thesis' scenario-1 numbers at
f_ctrl = 3.33 Hz (Tables 2.1, 2.2, 2.9, 2.10, 2.11, 2.12). Usage:

    target/release/tmf sweep --layout ref24 --scenario 1 --samples 20000 --seed 1 \
        --f-ctrl 3.3333333333333335 --json out/sweep_s1_3hz.json
    python3 docs/sweep_compare.py out/sweep_s1_3hz.json
"""
import json
import sys

# Thesis values at f_ctrl = 3.33 Hz: (f_pwm = 333 Hz, f_pwm = 33.3 kHz).
THESIS = {
    "force_error_assigned": {"LP1": (.074, .074), "LP2": (.037, .037), "LP3": (.003, .000), "MILP1": (0, 0), "MILP2": (.107, .001), "MILP3": (.246, .246), "QP1": (.227, .227), "QP2": (.224, .224), "PI1": (4.118, 4.118), "PI2": (2.796, 2.796), "IPI": (.169, .169)},
    "force_error_modulated": {"LP1": (.253, .076), "LP2": (.217, .039), "LP3": (.198, .002), "MILP1": (.201, .002), "MILP2": (.255, .003), "MILP3": (.406, .248), "QP1": (.436, .229), "QP2": (.429, .226), "PI1": (4.108, 4.118), "PI2": (3.023, 2.798), "IPI": (.402, .171)},
    "fuel": {"LP1": (68.17, 68.45), "LP2": (68.25, 68.53), "LP3": (68.47, 68.83), "MILP1": (68.27, 68.57), "MILP2": (68.13, 68.57), "MILP3": (67.71, 68.00), "QP1": (67.78, 68.23), "QP2": (67.83, 68.28), "PI1": (135.94, 136.90), "PI2": (62.01, 62.50), "IPI": (68.98, 69.42)},
    "assigned_thrusters": {"LP1": (9.86, 9.86), "LP2": (9.71, 9.71), "LP3": (10.10, 10.16), "MILP1": (9.24, 9.24), "MILP2": (10.40, 10.39), "MILP3": (9.16, 9.16), "QP1": (11.96, 11.96), "QP2": (11.97, 11.97), "PI1": (23.0, 23.0), "PI2": (12.0, 12.0), "IPI": (11.70, 11.70)},
    "actuated_thrusters": {"LP1": (9.56, 9.56), "LP2": (9.71, 9.71), "LP3": (10.04, 10.16), "MILP1": (9.24, 9.24), "MILP2": (9.13, 9.24), "MILP3": (9.16, 9.16), "QP1": (10.90, 10.90), "QP2": (10.85, 10.85), "PI1": (22.55, 22.55), "PI2": (11.40, 11.40), "IPI": (11.32, 11.32)},
    "solve_ms_median": {"LP1": (8.55, 8.55), "LP2": (8.63, 8.63), "LP3": (8.47, 8.46), "MILP1": (40.29, 40.31), "MILP2": (40.93, 40.69), "MILP3": (42.62, 42.64), "QP1": (2.36, 2.36), "QP2": (2.02, 2.02), "PI1": (.02, .02), "PI2": (.01, .01), "IPI": (.25, .25)},
}
COLUMNS = [
    ("force_error_assigned", 1, "force error after assignment [N], 33.3k (T2.1)", 3),
    ("force_error_modulated", 0, "force error after PWM [N], 333 Hz (T2.2)", 3),
    ("fuel", 1, "fuel [N], 33.3k (T2.9)", 2),
    ("assigned_thrusters", 1, "assigned thrusters (T2.10)", 2),
    ("actuated_thrusters", 0, "actuated thrusters, 333 Hz (T2.11)", 2),
    ("solve_ms_median", 1, "median time [ms] (T2.12, thesis: MATLAB)", 4),
]


def value(cell, key):
    v = cell[key]
    return v["mean"] if isinstance(v, dict) else v


def main(path):
    result = json.load(open(path))
    cells = result["cells"]
    pwms = sorted({c["f_pwm"] for c in cells})
    print(f"ref24, scenario 1, {cells[0]['samples']} wrenches inside the envelope, f_ctrl = 3.33 Hz; "
          "each cell: **tmf** / thesis\n")
    print("| method | " + " | ".join(title for _, _, title, _ in COLUMNS) + " |")
    print("|---|" + "---:|" * len(COLUMNS))
    for label in THESIS["fuel"]:
        row = []
        for key, pwm_index, _, decimals in COLUMNS:
            cell = next(c for c in cells if c["label"] == label and c["f_pwm"] == pwms[pwm_index])
            ours = value(cell, key)
            theirs = THESIS[key][label][pwm_index]
            row.append(f"**{ours:.{decimals}f}** / {theirs:g}")
        print(f"| {label} | " + " | ".join(row) + " |")


if __name__ == "__main__":
    main(sys.argv[1])
