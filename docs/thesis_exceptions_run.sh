#!/usr/bin/env bash
# Rebuilds tests/data/thesis_exceptions.json from the sweeps of docs/static_comparison.md (in
# out/) and the test-sized runs (fast rows, 1,000 wrenches, seed 1, as tests/static_comparison.rs).
set -euo pipefail
cd "$(dirname "$0")/.."
T=target/release/tmf
FAST=LP1,LP2,LP3,QP1,QP2,PI1,PI2,IPI
for s in 2 3 4; do
  [ -f out/small_s$s.json ] || $T sweep --layout ref24 --seed 1 --scenario $s --samples 1000 \
      --methods $FAST --json out/small_s$s.json > /dev/null
done
full=(); small=()
for s in 2 3 4; do
  for run in out/s${s}_*.json; do
    [ -f "$run" ] || continue
    name=$(basename "$run" .json)
    python3 docs/static_compare.py --scenario $s "$run" --json out/cmp_$name.json > /dev/null
    full+=(out/cmp_$name.json)
    # the ignored MILP tests run these very sweeps: their MILP rows at 4.5 standard errors
    python3 docs/static_compare.py --scenario $s "$run" --sigmas 4.5 --rows MILP1 MILP2 MILP3 \
        --json out/cmp45_$name.json > /dev/null
    small+=(out/cmp45_$name.json)
  done
  python3 docs/static_compare.py --scenario $s out/small_s$s.json --sigmas 4.5 \
      --json out/cmp45_small_s$s.json > /dev/null
  small+=(out/cmp45_small_s$s.json)
done
python3 docs/thesis_exceptions_build.py "${full[@]}" --small "${small[@]}"
