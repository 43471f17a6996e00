#!/usr/bin/env bash
# Rebuild every table and plot of results/ and the README's headline from the committed models
# (deterministic on one machine; on another CPU the 8th significant digit of an episode's
# metrics can differ, the tables' 4 digits not). results/experiments.yaml says what is
# evaluated and how each row is named; results/reproduce.py does it. About 12 minutes on the
# 2-core machine; --no-evaluate rebuilds the tables from the committed episodes.csv in seconds.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHONPATH="$PWD${PYTHONPATH:+:$PYTHONPATH}" exec python -m results.reproduce "$@"
