#!/usr/bin/env bash
# Installs everything the project needs on a fresh machine of this kind: the Python venv with the
# FMI importers (fmpy, fmu-manipulation-toolbox), scipy (independent HiGHS solver for tests),
# pytest and matplotlib, highspy and daqp (the peers of scripts/bench.sh). Idempotent: a second run only checks.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=.venv
STAMP=$VENV/.tmf-setup-v4
if [ ! -f "$STAMP" ]; then
  python3 -m venv "$VENV"
  "$VENV/bin/pip" install --quiet --upgrade pip
  "$VENV/bin/pip" install --quiet -r python/requirements.txt
  touch "$STAMP"
fi
