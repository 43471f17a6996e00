#!/usr/bin/env bash
# Residual SAC or TD3 on a base law (default: the paper's adaptive law) with the residual recipe of
# agents/hyperparams/<algo>.yml (the residual ids' entries, read by train.py --recipe): the
# residual is 10 % of the force limits (at 20 % both made the law worse from their first
# evaluations: results/studies/residual_offpolicy.md); TD3 observes its previous action and
# updates its actor every 8 critic updates (else its actor runs to the residual's bounds);
# agents/config.py's other defaults, 16 envs, 300k env steps (no action repeat: the base law acts
# every 0.1 s period), a validation score every 20k. Resumable: a run directory that exists is
# continued to its own budget.
# Usage: [BASE=adaptive|pd] bash results/residual_offpolicy.sh <sac|td3> <env id> <seed> [<seed> ...]
set -euo pipefail
algo="$1"; env="$2"; shift 2
case "$algo" in sac|td3) ;; *) echo "algo must be sac or td3" >&2; exit 2 ;; esac
base="${BASE:-adaptive}"
for seed in "$@"; do
  out="runs/residual_offpolicy/${env}_${algo}_residual_${base}_s${seed}"
  if [ -f "$out/config.json" ]; then
    python train.py --resume "$out" --no-progress
  else
    python train.py --algo "$algo" --residual --base "$base" --env "$env" --recipe \
      --eval-freq 20000 --eval-episodes 4 --checkpoint-freq 20000 --seed "$seed" --out "$out" --no-progress
  fi
done
