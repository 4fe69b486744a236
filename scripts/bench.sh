#!/usr/bin/env bash
# Side-by-side benchmark of the allocation kernels against peers timed in the same run on the same
# inputs (HiGHS via highspy with the model built once, daqp), ratios with median/p99/max:
#
#   bash scripts/bench.sh [SCENARIO1_COUNT] [UNIFORM1_COUNT] [CLOSED_LOOP_COUNT]
#   METHODS="qp qp_kernel" bash scripts/bench.sh ...   # only these tmf methods (default: all)
#
# Wrench sets (ref24, thesis defaults: u_max 10 N, t_mib 15 ms, f_ctrl 10/3 Hz, f_pwm 1000/3 Hz):
# scenario 1 (uniform +-40 N / N m inside the envelope, drawn as `tmf sweep` draws them),
# uniform +-1 (scenario 2, small wrenches) and a slowly varying closed-loop-like sequence (the
# warm start across control ticks). tmf's side is examples/bench_solve.rs (release build): cold
# = allocator reset before every solve, warm = the wrenches are consecutive control ticks. The
# peers (scripts/bench_peers.py) time only the first few hundred (HiGHS' small-wrench MILPs take
# seconds, only the first 20) of the same wrenches. Speed is never asserted in tests.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
N1=${1:-1000}
N2=${2:-200}
N3=${3:-2000}
METHODS=${METHODS:-lp milp milp_band milp_tol qp qp_kernel}
selected() { [[ " $METHODS " == *" $1 "* ]]; }
cargo build --release --example bench_solve
BENCH=target/release/examples/bench_solve
WORK=$(mktemp -d)
trap 'rm -rf "$WORK"' EXIT
"$BENCH" generate --set scenario1 --count "$N1" --seed 1 --output "$WORK/scenario1.csv" --matrix "$WORK/B.csv"
"$BENCH" generate --set uniform1 --count "$N2" --seed 2 --output "$WORK/uniform1.csv"
"$BENCH" generate --set closed_loop --count "$N3" --seed 3 --output "$WORK/closed_loop.csv"
for set in scenario1 uniform1 closed_loop; do
  for method in lp milp milp_band milp_tol qp qp_kernel; do
    selected "$method" || continue
    "$BENCH" solve --method "$method" --wrenches "$WORK/$set.csv" --mode cold --output "$WORK/tmf_${method}_${set}_cold.csv"
  done
done
for method in lp milp milp_tol qp_kernel; do
  selected "$method" || continue
  "$BENCH" solve --method "$method" --wrenches "$WORK/closed_loop.csv" --mode warm --output "$WORK/tmf_${method}_closed_loop_warm.csv"
done
echo "# $(date -u +%Y-%m-%d), $(nproc) cores, load average $(cut -d' ' -f1-3 /proc/loadavg), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
.venv/bin/python scripts/bench_peers.py "$WORK"
