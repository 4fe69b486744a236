#!/bin/sh
# from the repository root
target/release/tmf allocate --layout tests/data/milp_fuzz_repro/milp_band_ndisc1_k2zero_outside_envelope/layout.json --method milp_band --u-max 3.0 --t-mib 0.05 --f-ctrl 10.0 --f-pwm 10.0 --k1 0.0 --k2 0.0 --milp-tol-force 1.5 --milp-tol-torque 0.3 --modulator ideal --input tests/data/milp_fuzz_repro/milp_band_ndisc1_k2zero_outside_envelope/W.csv --output /tmp/OUT.csv
