#!/usr/bin/env bash
# Residual PPO on a base law (default: the paper's adaptive law) with the residual recipe
# (agents/hyperparams/ppo.yml, the residual ids' entries, read by train.py --recipe), which is the
# from-scratch recipe where it applies: reward normalisation while training, tanh-squashed
# actions, a zero-initialised action head (the untrained agent is the base law), quiet gSDE
# exploration (log std -3) resampled every 4 steps, 64 envs, 2M env steps; on the nominal plant a
# longer horizon (gamma 0.999, GAE lambda 0.99). No action repeat: the base law acts every 0.1 s
# period. Resumable: a run directory that exists is continued to its own budget.
# STEPS sets another budget, ALPHA the residual's size, HP other hyperparameters (train.py --hp,
# e.g. HP="gamma=0.99 gae_lambda=0.95", the nominal entry before the longer horizon); the run
# directory's name says which.
# Usage: [STEPS=n] [BASE=adaptive|pd] [ALPHA=a] [HP="k=v ..."] bash results/residual_ppo.sh <env id> <seed> [<seed> ...]
set -euo pipefail
env="$1"; shift
base="${BASE:-adaptive}"
extra=(); variant=""
if [ -n "${ALPHA:-}" ]; then extra+=(--alpha "$ALPHA"); variant="_alpha${ALPHA}"; fi
if [ -n "${STEPS:-}" ]; then extra+=(--timesteps "$STEPS"); variant="${variant}_steps${STEPS}"; fi
if [ -n "${HP:-}" ]; then
  read -r -a hp <<< "$HP"
  extra+=(--hp "${hp[@]}")
  for item in "${hp[@]}"; do variant="${variant}_${item/=/}"; done
fi
for seed in "$@"; do
  out="runs/residual_ppo/${env}_ppo_residual_${base}${variant}_s${seed}"
  if [ -f "$out/config.json" ]; then
    python train.py --resume "$out" --no-progress
  else
    python train.py --algo ppo --residual --base "$base" --env "$env" --recipe \
      --eval-freq 100000 --eval-episodes 4 --checkpoint-freq 100000 --seed "$seed" \
      "${extra[@]}" --out "$out" --no-progress
  fi
done
