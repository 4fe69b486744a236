#!/bin/sh
# from the repository root
target/release/tmf allocate --layout tests/data/milp_fuzz_repro/milp_carried_state_suboptimal_duplicated_k1zero/layout.json --method milp --u-max 1.0 --t-mib 0.05 --f-ctrl 4.0 --f-pwm 8.0 --k1 0.0 --k2 5.0 --milp-tol-force 0.5 --milp-tol-torque 0.01 --modulator ideal --input tests/data/milp_fuzz_repro/milp_carried_state_suboptimal_duplicated_k1zero/W.csv --output /tmp/OUT.csv
