#!/usr/bin/env bash
# Residual PPO on a base law (default: the paper's adaptive law) with the residual recipe
# (agents/hyperparams/ppo.yml, the residual ids' entries, read by train.py --recipe), which is the
# from-scratch recipe where it applies: reward normalisation while training, tanh-squashed
# actions, a zero-initialised action head (the untrained agent is the base law), quiet gSDE
# exploration (log std -3) resampled every 4 steps, 64 envs. No action repeat: the base law
# acts every 0.1 s period. STEPS env steps per run (default 1000000). Resumable: a run
# directory that exists is continued to its own budget.
# ALPHA sets the residual's size (default: PPO's 0.5; the run directory's name then says so).
# Usage: [STEPS=n] [BASE=adaptive] [ALPHA=a] bash results/residual_ppo.sh <env id> <seed> [<seed> ...]
set -euo pipefail
env="$1"; shift
base="${BASE:-adaptive}"
extra=(); variant=""
if [ -n "${ALPHA:-}" ]; then extra+=(--alpha "$ALPHA"); variant="_alpha${ALPHA}"; fi
# another budget than the default 1M: the run directory's name says so
if [ "${STEPS:-1000000}" != 1000000 ]; then variant="${variant}_steps${STEPS}"; fi
for seed in "$@"; do
  out="runs/residual_ppo/${env}_ppo_residual_${base}${variant}_s${seed}"
  if [ -f "$out/config.json" ]; then
    python train.py --resume "$out" --no-progress
  else
    python train.py --algo ppo --residual --base "$base" --env "$env" --recipe --timesteps "${STEPS:-1000000}" \
      --eval-freq 100000 --eval-episodes 4 --checkpoint-freq 100000 --seed "$seed" \
      "${extra[@]}" --out "$out" --no-progress
  fi
done
