#!/bin/sh
# from the repository root
target/release/tmf allocate --layout tests/data/milp_fuzz_repro/milp_tol_carried_state_suboptimal_cube24_k1zero/layout.json --method milp_tol --u-max 100.0 --t-mib 0.015 --f-ctrl 66.0 --f-pwm 660.0 --k1 0.0 --k2 0.1 --milp-tol-force 1.0 --milp-tol-torque 1.0 --modulator ideal --input tests/data/milp_fuzz_repro/milp_tol_carried_state_suboptimal_cube24_k1zero/W.csv --output /tmp/OUT.csv
