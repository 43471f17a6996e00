#!/usr/bin/env bash
# Train an experiment family of results/experiments.yaml on one env, one run per seed: the family's
# trainer (experiments.yaml, trainers:) filled with its train: fields. A run directory that exists
# is resumed; each model is copied into results/models/<env>_<family>_s<seed>/. results/train.py
# does it; --dry-run prints the commands.
# Usage: bash results/train.sh <family> <env id> <seed> [<seed> ...] [--dry-run]
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHONPATH="$PWD${PYTHONPATH:+:$PYTHONPATH}" exec python -m results.train "$@"
