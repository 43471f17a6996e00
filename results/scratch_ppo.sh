#!/usr/bin/env bash
# PPO from scratch with the recipe that stopped the divergence (results/README.md, "Why agents
# trained from scratch diverged"): reward normalisation while training, tanh-squashed actions,
# 1 s decisions (action repeat 10), zero-initialised action head (the untrained agent is zero
# control), quiet gSDE exploration (log std -3) resampled every 4 decisions. 64 envs;
# STEPS decisions per run (default 200000 = 2M env steps of 0.1 s; 2-3 min alone on the
# 2-core machine). Resumable: a run directory that exists is continued to its own budget.
# On the random task the observations are normalised too (--normalize): its initial slope rates
# reach 40 observation units, and without it the recipe degrades there (119 to 212).
# Usage: [STEPS=n] bash results/scratch_ppo.sh <env id> <seed> [<seed> ...]
set -euo pipefail
env="$1"; shift
extra=()
case "$env" in *Random*) extra=(--normalize) ;; esac
for seed in "$@"; do
  out="runs/scratch_ppo/${env}_ppo_scratch_s${seed}"
  if [ -f "$out/config.json" ]; then
    python train.py --resume "$out" --no-progress
  else
    python train.py --algo ppo --no-residual --env "$env" --n-envs 64 --timesteps "${STEPS:-200000}" \
      --eval-freq 25000 --eval-episodes 4 --checkpoint-freq 50000 --seed "$seed" \
      --normalize-reward "${extra[@]}" --action-repeat 10 --zero-init \
      --hp squash_output=true log_std_init=-3 sde_sample_freq=4 --out "$out" --no-progress
  fi
done
