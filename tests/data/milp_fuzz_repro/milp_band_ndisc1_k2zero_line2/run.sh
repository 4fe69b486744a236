#!/bin/sh
# from the repository root
target/release/tmf allocate --layout tests/data/milp_fuzz_repro/milp_band_ndisc1_k2zero_line2/layout.json --method milp_band --u-max 3 --t-mib 0.05 --f-ctrl 10 --f-pwm 10 --k1 1 --k2 0 --milp-tol-force 0.1 --milp-tol-torque 0.1 --modulator ideal --input tests/data/milp_fuzz_repro/milp_band_ndisc1_k2zero_line2/W.csv --output /tmp/OUT.csv
