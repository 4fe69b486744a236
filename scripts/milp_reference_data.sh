#!/usr/bin/env bash
# Regenerates tests/data/milp_reference.json (HiGHS optima of the MILP methods on 3 x 2,000
# wrenches; see scripts/milp_reference_data.py). About an hour on two cores.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
cargo build --release --example bench_solve
BENCH=target/release/examples/bench_solve
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
"$BENCH" generate --set scenario1 --count 2000 --seed 11 --output "$WORK/ref24_scenario1.csv" --matrix "$WORK/ref24_B.csv"
"$BENCH" generate --set uniform1 --count 2000 --seed 12 --output "$WORK/ref24_uniform1.csv"
"$BENCH" generate --layout tests/data/canted16.json --set uniform:8 --mask 3,11 --count 2000 --seed 13 \
  --output "$WORK/canted16_uniform8.csv" --matrix "$WORK/canted16_B.csv"
.venv/bin/python scripts/milp_reference_data.py "$WORK" "$@"
