#!/bin/sh
# from the repository root
target/release/tmf allocate --layout tests/data/milp_fuzz_repro/milp_tol_carried_state_suboptimal_pyth12/layout.json --method milp_tol --u-max 100.0 --t-mib 0.05 --f-ctrl 19.799999999999997 --f-pwm 59.39999999999999 --k1 1.0 --k2 0.1 --milp-tol-force 10.0 --milp-tol-torque 1.0 --modulator ideal --input tests/data/milp_fuzz_repro/milp_tol_carried_state_suboptimal_pyth12/W.csv --output /tmp/OUT.csv
