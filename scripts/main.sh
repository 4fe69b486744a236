#!/usr/bin/env bash
# The main job on the built-in default configuration: builds the FMUs (FMI 2.0 and FMI 3.0) for
# the reference layout ref24, runs the section 5.3-style 6-DoF station keeping through fmpy (MILP2 + PWM, 3.33 Hz /
# 333.3 Hz), prints a summary and writes PNG figures to out/demo/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo build --quiet
mkdir -p out
target/debug/tmf fmu --layout ref24 --output out/tmf_ref24.fmu
target/debug/tmf fmu --fmi-version 3 --layout ref24 --output out/tmf3_ref24.fmu  # FMI 3.0, same binary
PYTHONPATH=python .venv/bin/python -m tmf_sim.demo --fmu out/tmf_ref24.fmu --out out/demo "$@"
