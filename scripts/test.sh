#!/usr/bin/env bash
# The whole test suite, on a fresh machine too: installs the Python venv (fmpy, fmutool, scipy,
# pytest), checks formatting and lints, runs the Rust tests, builds the FMU and runs the Python
# tests through fmpy. Slow grids stay behind the pytest marker `slow` (run them with
# `scripts/test.sh --slow`).
set -euo pipefail
cd "$(dirname "$0")/.."
export CARGO_TERM_COLOR=never
bash scripts/setup.sh
marker="not slow"
if [ "${1:-}" = "--slow" ]; then marker=""; fi

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy --all-targets -- -D warnings"
cargo clippy --quiet --all-targets -- -D warnings
echo "== cargo doc (no broken or private intra-doc links)"
RUSTDOCFLAGS="-D warnings" cargo doc --quiet --no-deps
echo "== cargo build (CLI + FMU library)"
cargo build --quiet
echo "== cargo test"
cargo test --quiet 2>&1 | tee target/cargo-test.log | grep -E "^(test result|running|error|failures|---- )" || true
if grep -qE "^test result: FAILED|^error" target/cargo-test.log; then
  echo "cargo test failed:"; tail -n 80 target/cargo-test.log; exit 1
fi
echo "== pytest (through fmpy)"
.venv/bin/python -m pytest tests/python -q -m "$marker" -p no:cacheprovider
